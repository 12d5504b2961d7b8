#!/usr/bin/env bash
# robotd's live view through Foxglove's own client library (live_client.mjs):
#  1. patrol, 20 s real time, recorded: a client decodes /odom and a camera; /odom's live rate is
#     within 5 % of the recorded one.
#  2. a client that subscribes to everything and stops reading: messages to it are dropped and
#     counted; the control loop stays allocation-free (lateness printed beside run 3).
#  3. the same run without a client.
#  4. teleoperation (HIL robot file + network.foxglove.teleop): a client's /cmd_vel drives the base,
#     and when it falls silent the steering timeout stops it. Without teleop the server refuses it.
set -euo pipefail
robotd="$1"; robot="$2"; src="$3"
here="$(cd "$(dirname "$0")" && pwd)"
if [ ! -d "$here/node_modules/@foxglove/ws-protocol" ]; then
  echo "foxglove check: node modules missing; run ./scripts/dev setup" >&2
  exit 1
fi
tmp="$(mktemp -d)"
pids=()
trap 'for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done; rm -rf "$tmp"' EXIT

# start_robotd NAME ARGS...: starts robotd on an ephemeral port; sets URL once it serves.
start_robotd() {
  local name="$1"; shift
  "$robotd" "$@" --quiet --foxglove 127.0.0.1:0 --report "$tmp/$name" > "$tmp/$name.log" 2>&1 &
  pids+=($!); PID=$!
  URL=""
  for _ in $(seq 1 200); do
    URL="$(sed -n 's/^robotd: foxglove: serving on \(ws:.*\)$/\1/p' "$tmp/$name.log")"
    [ -n "$URL" ] && return 0
    kill -0 "$PID" 2>/dev/null || break
    sleep 0.05
  done
  echo "robotd ($name) did not start serving:" >&2; cat "$tmp/$name.log" >&2; exit 1
}
finish_robotd() { wait "$PID" || { echo "robotd exited $?:" >&2; cat "$tmp/$1.log" >&2; exit 1; }; }

start_robotd live --sim patrol --realtime --duration 20 --record "$tmp/live.mcap"
node "$here/live_client.mjs" "$URL" read 25 /odom /camera/mono/image > "$tmp/client_live.json"
finish_robotd live
recorded="$("$robot" info "$tmp/live.mcap" --json | tail -1)"

start_robotd stall --sim patrol --realtime --duration 10
node "$here/live_client.mjs" "$URL" stall 12 > "$tmp/client_stall.json"
finish_robotd stall

"$robotd" --sim patrol --realtime --duration 10 --quiet --report "$tmp/alone" > "$tmp/alone.log" 2>&1

# HIL: real drivers against the twins, so --config runs in real time; the robot file adds teleop.
cp "$src/app/config/hil.yaml" "$tmp/hil_teleop.yaml"
printf '\nnetwork:\n  foxglove: {teleop: true}\n' >> "$tmp/hil_teleop.yaml"
start_robotd teleop --config "$tmp/hil_teleop.yaml" --duration 12
node "$here/live_client.mjs" "$URL" teleop 12 > "$tmp/client_teleop.json"
finish_robotd teleop
start_robotd refused --sim patrol --realtime --duration 3
node "$here/live_client.mjs" "$URL" teleop 4 > "$tmp/client_refused.json"
finish_robotd refused

node "$here/judge.mjs" "$tmp" "$recorded"
