// Judges the runs of run_live_check.sh; prints the figures, exits 1 on a failed check.
import { readFileSync } from "node:fs";

const [dir, recordedJson] = process.argv.slice(2);
const read = (f) => JSON.parse(readFileSync(`${dir}/${f}`, "utf8"));
const report = (name) => read(`${name}/report.json`);
const bad = [];
const check = (ok, what) => { if (!ok) bad.push(what); };

// 1. Decoding and rates.
const live = read("client_live.json");
const recorded = JSON.parse(recordedJson);
check(live.errors.length === 0, `client errors: ${live.errors.join("; ")}`);
check(live.server_info?.name === "robotd", "no serverInfo from robotd");
check((live.counts["/odom"] ?? 0) > 1000, `only ${live.counts["/odom"]} /odom messages in 20 s`);
check((live.counts["/camera/mono/image"] ?? 0) > 20, `only ${live.counts["/camera/mono/image"]} camera images`);
const img = live.decoded["/camera/mono/image"];
check(img && img.width === 640 && img.height === 480 && img.encoding === "mono8" && img.bytes === 640 * 480, `image decoded as ${JSON.stringify(img)}`);
check(live.decoded["/odom"]?.frame === "odom", `odom decoded as ${JSON.stringify(live.decoded["/odom"])}`);
const recOdom = recorded.channels.find((c) => c.topic === "/odom");
const liveRate = live.rate_hz["/odom"];
const rateErr = Math.abs(liveRate - recOdom.rate_hz) / recOdom.rate_hz;
check(rateErr <= 0.05, `/odom live ${liveRate.toFixed(2)} Hz vs recorded ${recOdom.rate_hz} Hz`);
// Thinned to image_rate_hz (10) per client, or what the camera delivered if less (a loaded
// machine renders fewer frames in real time): the recording of the same run says how many.
const imgRate = live.rate_hz["/camera/mono/image"];
const camRate = recorded.channels.find((c) => c.topic === "/camera/mono/image").rate_hz;
const imgExpected = Math.min(10, camRate);
check(imgRate > 0.8 * imgExpected && imgRate < 10.5, `camera thinned to ${imgRate.toFixed(2)} Hz (image_rate_hz 10, camera ${camRate} Hz)`);

// 2./3. A client that stops reading.
const stall = report("stall"), alone = report("alone"), liveRep = report("live");
const fx = stall.network.foxglove;
check(fx.dropped_slow_client + stall.network.messages_dropped > 0, "a client that stopped reading lost nothing: no back-pressure seen");
for (const [name, r] of [["live", liveRep], ["stall", stall], ["alone", alone]]) {
  check(r.allocation_counting.active && r.allocation_counting.counts_malloc, `${name}: allocation counting off`);
  check(r.control_loop.allocations_after_warmup === 0, `${name}: control loop allocated ${r.control_loop.allocations_after_warmup} times`);
  check(r.base_io_loop.allocations_after_warmup === 0, `${name}: base I/O loop allocated`);
}
check(alone.network === null, "network section present without a server");

// 4. Teleoperation.
const tele = report("teleop"), teleClient = read("client_teleop.json");
check(teleClient.teleop_started === true, "the server did not offer clientPublish with teleop on");
check(tele.mission.steered_by === "teleop", `steered by ${tele.mission.steered_by}`);
check(tele.network.foxglove.teleop_commands >= 40, `${tele.network.foxglove.teleop_commands} teleop commands taken`);
check(tele.mission.steering_timeouts >= 1, "the silent client did not time out");
// 6 s of 0.3 m/s commands, then silence: ~1.7 m. Without the timeout the base would go on (~3.5 m).
check(tele.distance_travelled_m > 0.8 && tele.distance_travelled_m < 2.4, `teleop drove ${tele.distance_travelled_m} m`);
const refused = report("refused"), refusedClient = read("client_refused.json");
check(refusedClient.teleop_started !== true, "clientPublish offered with teleop off");
check(refused.network.foxglove.teleop_commands === 0 && refused.network.teleop_commands === null, "teleop commands taken with teleop off");
check(refused.mission.steered_by === "waypoints", `teleop off, yet steered by ${refused.mission.steered_by}`);

const lat = (r) => `late p50 ${r.control_loop.late_p50_us} us, p99 ${r.control_loop.late_p99_us} us, max ${r.control_loop.late_max_us} us, skipped ${r.control_loop.skipped_periods}`;
console.log(`live view: /odom ${live.counts["/odom"]} msgs at ${liveRate.toFixed(2)} Hz (recorded ${recOdom.rate_hz} Hz, ${(rateErr * 100).toFixed(2)} %), ` +
            `camera ${live.counts["/camera/mono/image"]} at ${imgRate.toFixed(2)} Hz (recorded ${camRate} Hz); sent ${liveRep.network.foxglove.messages_queued} msgs ${liveRep.network.foxglove.bytes_queued} B`);
console.log(`stalled client: dropped ${fx.dropped_slow_client} at the client, ${stall.network.messages_dropped} at the queue, queued ${fx.messages_queued}; control ${lat(stall)}, allocations ${stall.control_loop.allocations_after_warmup}`);
console.log(`no client:      control ${lat(alone)}, allocations ${alone.control_loop.allocations_after_warmup}`);
console.log(`teleop: ${tele.network.foxglove.teleop_commands} commands, drove ${tele.distance_travelled_m} m, steering timeouts ${tele.mission.steering_timeouts}; refused when off: ${refused.network.foxglove.teleop_rejected} rejected`);
if (bad.length) { console.error("FAILED:\n  " + bad.join("\n  ")); process.exit(1); }
