#!/usr/bin/env bash
# Records a short patrol (every sensor) and a follow run (people), then reads both with the
# independent @mcap/core reader (tests/mcap_js/check_mcap.mjs) and compares with `robot info`.
set -euo pipefail
robot="$1"
here="$(cd "$(dirname "$0")" && pwd)"
if [ ! -d "$here/node_modules/@mcap/core" ]; then
  echo "check_mcap: node modules missing; run ./scripts/dev setup" >&2
  exit 1
fi
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
for scenario in patrol follow; do
  "$robot" sim "$scenario" --seconds 3 --seed 2 --out "$tmp/$scenario.mcap" > /dev/null
  node "$here/check_mcap.mjs" "$tmp/$scenario.mcap" > "$tmp/$scenario.json"
  ours="$("$robot" info "$tmp/$scenario.mcap" --json | tail -1)"
  node -e '
    const theirs = JSON.parse(require("fs").readFileSync(process.argv[1], "utf8"));
    const ours = JSON.parse(process.argv[2]);
    const bad = [];
    if (ours.messages !== theirs.message_count) bad.push(`robot info says ${ours.messages}, @mcap/core ${theirs.message_count}`);
    for (const c of ours.channels) if (theirs.counts[c.topic] !== c.messages) bad.push(`${c.topic}: ${c.messages} vs ${theirs.counts[c.topic]}`);
    for (const need of ["sensor_msgs/msg/Image", "sensor_msgs/msg/Imu", "nav_msgs/msg/Odometry"])
      if (!Object.values(theirs.decoded).some((d) => d && d.schema === need)) bad.push(`no decoded ${need}`);
    if (bad.length) { console.error(bad.join("\n")); process.exit(1); }
    console.log(`${process.argv[3]}: ${theirs.message_count} messages in ${Object.keys(theirs.counts).length} channels agree; CRCs valid; decoded ${Object.keys(theirs.decoded).length} channels`);
  ' "$tmp/$scenario.json" "$ours" "$scenario"
done
