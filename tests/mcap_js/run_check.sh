#!/usr/bin/env bash
# Records a short patrol (every sensor) and a follow run (people) with `robot sim`, and robotd's
# scene reconstruction on corridor_blocked (its obstacle map and reconstructed points), then reads
# each with the independent @mcap/core reader (tests/mcap_js/check_mcap.mjs) and compares with
# `robot info`.
set -euo pipefail
robot="$1"
robotd="$(dirname "$robot")/robotd"
here="$(cd "$(dirname "$0")" && pwd)"
if [ ! -d "$here/node_modules/@mcap/core" ]; then
  echo "check_mcap: node modules missing; run ./scripts/dev setup" >&2
  exit 1
fi
[ -x "$robotd" ] || { echo "check_mcap: $robotd missing (build robotd)" >&2; exit 1; }
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
for scenario in patrol follow corridor_blocked; do
  if [ "$scenario" = corridor_blocked ]; then
    "$robotd" --sim corridor_blocked --duration 4 --seed 2 --record "$tmp/$scenario.mcap" --quiet > /dev/null
  else
    "$robot" sim "$scenario" --seconds 3 --seed 2 --out "$tmp/$scenario.mcap" > /dev/null
  fi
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
    if (ours.undecodable_messages !== 0) bad.push(`robot info: ${ours.undecodable_messages} undecodable messages`);
    if (process.argv[3] === "corridor_blocked") {
      // The reconstructed points as Foxglove shows them: PointCloud2 in odom, x y z float32.
      const pc = theirs.decoded["/scene_reconstruction/points"];
      if (!pc || pc.schema !== "sensor_msgs/msg/PointCloud2") bad.push("no decoded /scene_reconstruction/points (sensor_msgs/msg/PointCloud2)");
      else {
        const s = pc.sample;
        if (s.frame_id !== "odom") bad.push(`points in frame ${s.frame_id}, not odom`);
        for (const [name, offset] of [["x", 0], ["y", 4], ["z", 8]])
          if (!s.fields.some((f) => f.name === name && f.offset === offset && f.datatype === 7 && f.count === 1))
            bad.push(`points: no float32 field ${name} at ${offset}`);
        if (!(s.width > 0) || s.height !== 1 || s.finite_points !== s.width) bad.push(`points: ${s.width} x ${s.height}, ${s.finite_points} finite`);
        if (!(s.first_point.z > -0.5 && s.first_point.z < 3.0)) bad.push(`points: first z ${s.first_point.z} outside the corridor`);
        // Bounded rate: at most 2 Hz of the 4 s run.
        const n = theirs.counts["/scene_reconstruction/points"];
        if (!(n >= 2 && n <= 9)) bad.push(`points: ${n} messages in 4 s (expected 2 Hz once points converge)`);
      }
      const map = theirs.decoded["/scene_reconstruction/obstacle_map"];
      if (!map || map.schema !== "nav_msgs/msg/OccupancyGrid" || map.sample.frame_id !== "odom") bad.push("no decoded /scene_reconstruction/obstacle_map in odom");
    }
    if (bad.length) { console.error(bad.join("\n")); process.exit(1); }
    console.log(`${process.argv[3]}: ${theirs.message_count} messages in ${Object.keys(theirs.counts).length} channels agree; CRCs valid; decoded ${Object.keys(theirs.decoded).length} channels`);
  ' "$tmp/$scenario.json" "$ours" "$scenario"
done
