// Independent check of a robotd MCAP file: the official @mcap/core readers (indexed and streaming,
// CRCs validated) and a ROS 2 CDR decode of one message per channel from the file's own ros2msg
// schemas. Prints one JSON line; exits 1 if anything is wrong.
import { open, readFile } from "node:fs/promises";
import { McapIndexedReader, McapStreamReader } from "@mcap/core";
import { parse } from "@foxglove/rosmsg";
import { MessageReader } from "@foxglove/rosmsg2-serialization";

const file = process.argv[2];
const failures = [];
const fh = await open(file, "r");
const readable = {
  size: async () => BigInt((await fh.stat()).size),
  read: async (offset, length) => {
    const buf = Buffer.alloc(Number(length));
    await fh.read(buf, 0, Number(length), Number(offset));
    return new Uint8Array(buf.buffer, buf.byteOffset, buf.length);
  },
};

const indexed = await McapIndexedReader.Initialize({ readable });
const counts = {};
const decoded = {};
const readers = new Map();
for await (const msg of indexed.readMessages()) {
  const ch = indexed.channelsById.get(msg.channelId);
  counts[ch.topic] = (counts[ch.topic] ?? 0) + 1;
  if (decoded[ch.topic] === undefined) {
    const schema = indexed.schemasById.get(ch.schemaId);
    if (!readers.has(schema.id)) {
      readers.set(schema.id, new MessageReader(parse(new TextDecoder().decode(schema.data), { ros2: true })));
    }
    try {
      const m = readers.get(schema.id).readMessage(msg.data);
      decoded[ch.topic] = { schema: schema.name, sample: summarise(schema.name, m) };
    } catch (e) {
      failures.push(`${ch.topic}: CDR decode failed: ${e.message}`);
      decoded[ch.topic] = null;
    }
  }
}
await fh.close();

// Statistics in the summary must agree with what the index reads.
const stats = indexed.statistics;
let statTotal = 0n;
for (const [id, n] of stats.channelMessageCounts) {
  const topic = indexed.channelsById.get(id).topic;
  statTotal += n;
  if (Number(n) !== counts[topic]) failures.push(`${topic}: statistics say ${n}, index read ${counts[topic]}`);
}
if (statTotal !== stats.messageCount) failures.push(`statistics total ${stats.messageCount} != sum ${statTotal}`);

// Streaming reader over every record, CRCs validated (chunk, data section, summary).
const stream = new McapStreamReader({ validateCrcs: true });
stream.append(new Uint8Array(await readFile(file)));
let streamed = 0;
let sawFooter = false;
try {
  for (let rec; (rec = stream.nextRecord()); ) {
    if (rec.type === "Message") streamed++;
    if (rec.type === "Footer") sawFooter = true;
  }
} catch (e) {
  failures.push(`stream reader: ${e.message}`);
}
if (!sawFooter) failures.push("stream reader saw no footer");
if (BigInt(streamed) !== stats.messageCount) failures.push(`stream reader read ${streamed} messages, statistics say ${stats.messageCount}`);

function summarise(schema, m) {
  switch (schema) {
    case "sensor_msgs/msg/Image":
      if (m.data.length !== m.step * m.height) failures.push(`Image data ${m.data.length} != step*height`);
      return { width: m.width, height: m.height, encoding: m.encoding, stamp: m.header.stamp, frame_id: m.header.frame_id };
    case "sensor_msgs/msg/Imu":
      return { angular_velocity: m.angular_velocity, linear_acceleration: m.linear_acceleration };
    case "nav_msgs/msg/Odometry":
      return { position: m.pose.pose.position, orientation: m.pose.pose.orientation, twist: m.twist.twist.linear, child: m.child_frame_id };
    case "geometry_msgs/msg/PoseStamped":
      return { position: m.pose.position };
    case "sensor_msgs/msg/JointState":
      return { name: m.name, position: Array.from(m.position) };
    case "sensor_msgs/msg/PointCloud2": {
      if (m.data.length !== m.row_step * m.height) failures.push(`PointCloud2 data ${m.data.length} != row_step*height`);
      if (m.point_step * m.width > m.row_step) failures.push(`PointCloud2 point_step*width ${m.point_step * m.width} > row_step ${m.row_step}`);
      // The points as a viewer reads them: each field at its offset (FLOAT32 = 7, little-endian).
      const view = new DataView(m.data.buffer, m.data.byteOffset, m.data.byteLength);
      const fields = m.fields.map((f) => ({ name: f.name, offset: f.offset, datatype: f.datatype, count: f.count }));
      const first = {};
      let finite = 0;
      for (let i = 0; i < m.width * m.height; i++) {
        let ok = true;
        for (const f of fields) {
          if (f.datatype !== 7) continue;
          const v = view.getFloat32(i * m.point_step + f.offset, true);
          if (!Number.isFinite(v)) ok = false;
          if (i === 0) first[f.name] = v;
        }
        if (ok) finite++;
      }
      return { frame_id: m.header.frame_id, stamp: m.header.stamp, width: m.width, height: m.height, point_step: m.point_step,
               fields, finite_points: finite, first_point: first };
    }
    case "nav_msgs/msg/OccupancyGrid":
      if (m.data.length !== m.info.width * m.info.height) failures.push(`OccupancyGrid data ${m.data.length} != width*height`);
      return { frame_id: m.header.frame_id, width: m.info.width, height: m.info.height, resolution: m.info.resolution };
    default:
      return Object.keys(m);
  }
}

console.log(JSON.stringify({
  file, ok: failures.length === 0, failures,
  message_count: Number(stats.messageCount), chunk_count: stats.chunkCount, streamed, counts, decoded,
}, (k, v) => (typeof v === "bigint" ? Number(v) : v)));
process.exit(failures.length === 0 ? 0 : 1);
