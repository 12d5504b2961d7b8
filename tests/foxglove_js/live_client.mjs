// A Foxglove client on robotd's live view, built on Foxglove's own client library
// (@foxglove/ws-protocol) and ROS 2 CDR decoder (@foxglove/rosmsg2-serialization), as Foxglove
// itself connects. Usage:
//   node live_client.mjs URL MODE SECONDS [TOPIC...]
//   MODE read:  subscribe to TOPICs, decode every message from the advertised schema
//   MODE stall: subscribe to every channel, then stop reading the socket (a client that hangs)
//   MODE teleop: also advertise /cmd_vel and publish a Twist (CDR) at 10 Hz for SECONDS/2
// Prints one JSON line when the server closes the connection or SECONDS have passed.
import wsProtocol from "@foxglove/ws-protocol";
const { FoxgloveClient } = wsProtocol;
import { parse } from "@foxglove/rosmsg";
import { MessageReader, MessageWriter } from "@foxglove/rosmsg2-serialization";
import WebSocket from "ws";

const [url, mode, secondsArg, ...topics] = process.argv.slice(2);
const seconds = Number(secondsArg);
const out = { server_info: null, advertised: 0, counts: {}, first_stamp_s: {}, last_stamp_s: {}, decoded: {}, errors: [], status: [] };

function connect(attempt) {
  const ws = new WebSocket(url, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]);
  ws.on("error", (e) => {
    if (attempt < 100 && out.server_info === null) setTimeout(() => connect(attempt + 1), 100);  // robotd still starting
    else out.errors.push(String(e));
  });
  ws.on("open", () => run(ws));
}

function stampSeconds(msg) {
  const s = msg?.header?.stamp;
  return s ? s.sec + s.nanosec * 1e-9 : null;
}

function run(ws) {
  const client = new FoxgloveClient({ ws });
  const readers = new Map();  // channel id -> { topic, reader }
  client.on("serverInfo", (info) => (out.server_info = info));
  client.on("status", (s) => out.status.push(s));
  client.on("advertise", (channels) => {
    out.advertised += channels.length;
    for (const ch of channels) {
      const wanted = mode === "stall" || topics.includes(ch.topic);
      if (!wanted) continue;
      try {
        readers.set(client.subscribe(ch.id), { topic: ch.topic, reader: new MessageReader(parse(ch.schema, { ros2: true })) });
      } catch (e) {
        out.errors.push(`${ch.topic}: schema: ${e}`);
      }
    }
    if (mode === "stall") setTimeout(() => ws._socket.pause(), 200);  // then never read again
  });
  client.on("message", ({ subscriptionId, data }) => {
    const r = readers.get(subscriptionId);
    if (!r) return;
    out.counts[r.topic] = (out.counts[r.topic] ?? 0) + 1;
    try {
      const msg = r.reader.readMessage(data);
      const t = stampSeconds(msg);
      if (t !== null) {
        out.first_stamp_s[r.topic] ??= t;
        out.last_stamp_s[r.topic] = t;
      }
      if (out.decoded[r.topic] === undefined) {
        out.decoded[r.topic] = msg.pose ? { x: msg.pose.pose.position.x, y: msg.pose.pose.position.y, frame: msg.header.frame_id }
                             : msg.width ? { width: msg.width, height: msg.height, encoding: msg.encoding, bytes: msg.data.length }
                             : { keys: Object.keys(msg) };
      }
    } catch (e) {
      out.errors.push(`${r.topic}: decode: ${e}`);
    }
  });
  if (mode === "teleop") {
    const twist = "geometry_msgs/Vector3 linear\ngeometry_msgs/Vector3 angular\n================\nMSG: geometry_msgs/Vector3\nfloat64 x\nfloat64 y\nfloat64 z\n";
    const writer = new MessageWriter(parse(twist, { ros2: true }));
    client.on("serverInfo", (info) => {
      if (!info.capabilities.includes("clientPublish")) return;
      const ch = client.advertise({ topic: "/cmd_vel", encoding: "cdr", schemaName: "geometry_msgs/msg/Twist" });
      const payload = writer.writeMessage({ linear: { x: 0.3, y: 0, z: 0 }, angular: { x: 0, y: 0, z: 0.2 } });
      const timer = setInterval(() => client.sendMessage(ch, payload), 100);
      setTimeout(() => clearInterval(timer), (seconds / 2) * 1000);  // then fall silent
      out.teleop_started = true;
    });
  }
  const finish = () => {
    for (const t of Object.keys(out.counts)) {
      const span = out.last_stamp_s[t] - out.first_stamp_s[t];
      out.rate_hz ??= {};
      out.rate_hz[t] = span > 0 ? (out.counts[t] - 1) / span : 0;
    }
    console.log(JSON.stringify(out));
    process.exit(0);
  };
  ws.on("close", finish);
  setTimeout(finish, seconds * 1000);
}

connect(0);
