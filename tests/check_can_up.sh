#!/usr/bin/env bash
# robotd-can.service's script (app/systemd/robotd-can-up) with a stand-in `ip` that logs its
# arguments: it sets the robot file's canopen.bitrate_bps and restart-ms, then brings the link up;
# the default bit rate without the key; a vcan only up; a bad bit rate or a missing file exit 2.
# Usage: check_can_up.sh CAN_UP_SCRIPT
set -uo pipefail
script="${1:?usage: check_can_up.sh CAN_UP_SCRIPT}"
tmp="$(mktemp -d "${TMPDIR:-/tmp}/robotd-can-up.XXXXXX")"
trap 'rm -rf "$tmp"' EXIT
fail=0
bad() { echo "FAIL: $*" >&2; fail=1; }
mkdir "$tmp/bin"
cat >"$tmp/bin/ip" <<'IP'
#!/bin/sh
echo "ip $*" >>"$IP_LOG"
case "$*" in "-details link show vcan0") echo "3: vcan0: <NOARP> mtu 72 ... vcan";; esac
exit 0
IP
chmod +x "$tmp/bin/ip"
export IP_LOG="$tmp/ip.log"

robot_file() {  # robot_file PATH [bitrate line]
  printf 'robot:\n  name: t\ncanopen:\n  interface: can0\n%b  left_node: 1\nimu:\n  bitrate_bps: 1\n' "${2:-}" >"$1"
}
run() { : >"$IP_LOG"; PATH="$tmp/bin:$PATH" sh "$script" "$@" >"$tmp/out" 2>&1; }

robot_file "$tmp/a.yaml" "  bitrate_bps: 250000    # the bus\n"
run can0 "$tmp/a.yaml" 100 || bad "can-up failed: $(cat "$tmp/out")"
grep -qx "ip link set can0 type can bitrate 250000 restart-ms 100" "$IP_LOG" || bad "not set to 250000 / restart-ms 100: $(cat "$IP_LOG")"
[ "$(tail -1 "$IP_LOG")" = "ip link set can0 up" ] || bad "the link is not brought up last: $(cat "$IP_LOG")"

robot_file "$tmp/b.yaml"
run can0 "$tmp/b.yaml" || bad "can-up without bitrate_bps failed: $(cat "$tmp/out")"
grep -q "bitrate 500000 restart-ms 100" "$IP_LOG" || bad "no default 500000 (another section's key must not count): $(cat "$IP_LOG")"

run vcan0 "$tmp/b.yaml" || bad "can-up on a vcan failed"
grep -q "type can" "$IP_LOG" && bad "a vcan got a bit rate: $(cat "$IP_LOG")"
grep -q "interface 'can0'" "$tmp/out" || bad "no warning that the robot file drives another interface"

robot_file "$tmp/c.yaml" "  bitrate_bps: 500k\n"
run can0 "$tmp/c.yaml"; [ $? -eq 2 ] || bad "a bit rate of '500k' is not exit 2"
run can0 "$tmp/missing.yaml"; [ $? -eq 2 ] || bad "a missing robot file is not exit 2"
[ -s "$IP_LOG" ] && bad "ip was run for a bad robot file: $(cat "$IP_LOG")"

[ "$fail" -eq 0 ] && echo "can-up: bit rate from the robot file, restart-ms, vcan, bad input exit 2"
exit "$fail"
