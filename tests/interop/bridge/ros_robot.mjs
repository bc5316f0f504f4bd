// A ROS 2 robot as its consoles see it through foxglove_bridge: the Foxglove WebSocket protocol's
// reference server (FoxgloveServer of @foxglove/ws-protocol, over the `ws` package) offering a
// camera, a laser and odometry under a ROS robot's usual names, in ROS 2 CDR, with clientPublish
// for the console's commands.
//
//   node ros_robot.mjs RECORDING
//
// The streams are a Waymark recording's (read by the reference MCAP reader, @mcap/core), each
// message decoded and encoded again by the ROS 2 CDR reader and writer
// (@foxglove/rosmsg2-serialization) from its ROS 2 definition, and played at the recorded pace,
// over and over:
//   /ceiling_camera/image_raw   -> /camera/image_raw    (sensor_msgs/msg/Image)
//   /ceiling_camera/camera_info -> /camera/camera_info  (sensor_msgs/msg/CameraInfo)
//   /odom                       -> /wheel/odom          (nav_msgs/msg/Odometry)
//   /scan                       -> /base_scan           (sensor_msgs/msg/LaserScan)
//   /sim/ground_truth           -> /ground_truth        (geometry_msgs/msg/PoseStamped)
// It prints "listening ws://127.0.0.1:PORT" first, then one line for each message a console
// publishes: "cmd_vel V W" for a geometry_msgs/msg/Twist on /cmd_vel (decoded with ROS 2's own
// definition), "message TOPIC" for any other.
import { open } from "node:fs/promises";
import { WebSocketServer } from "ws";
import wsProtocol from "@foxglove/ws-protocol";
import { McapIndexedReader } from "@mcap/core";
import { loadDecompressHandlers } from "@mcap/support";
import { parse } from "@foxglove/rosmsg";
import { MessageReader, MessageWriter } from "@foxglove/rosmsg2-serialization";

const { FoxgloveServer } = wsProtocol;  // a CommonJS package
const rename = {
  "/ceiling_camera/image_raw": "/camera/image_raw",
  "/ceiling_camera/camera_info": "/camera/camera_info",
  "/odom": "/wheel/odom",
  "/scan": "/base_scan",
  "/sim/ground_truth": "/ground_truth",
};

// The recording: each renamed topic's messages, decoded from the file's schema and encoded again.
const fh = await open(process.argv[2], "r");
const size = (await fh.stat()).size;
const reader = await McapIndexedReader.Initialize({
  readable: {
    size: async () => BigInt(size),
    read: async (offset, length) => {
      const buf = new Uint8Array(Number(length));
      await fh.read(buf, 0, Number(length), Number(offset));
      return buf;
    },
  },
  decompressHandlers: await loadDecompressHandlers(),
});
const topics = new Map();  // recorded channel id -> { topic, schemaName, definition, reader, writer }
for (const [id, ch] of reader.channelsById) {
  if (!(ch.topic in rename)) continue;
  const schema = reader.schemasById.get(ch.schemaId);
  const definition = new TextDecoder().decode(schema.data);
  const defs = parse(definition, { ros2: true });
  topics.set(id, { topic: rename[ch.topic], schemaName: schema.name, definition,
                   reader: new MessageReader(defs), writer: new MessageWriter(defs) });
}
const messages = [];
for await (const m of reader.readMessages({ topics: Object.keys(rename) })) {
  const t = topics.get(m.channelId);
  messages.push({ t: m.logTime, id: m.channelId, data: t.writer.writeMessage(t.reader.readMessage(m.data)) });
}
await fh.close();
if (messages.length === 0) {
  console.error("ros_robot: no messages to play in", process.argv[2]);
  process.exit(1);
}

const server = new FoxgloveServer({ name: "ros2-robot", capabilities: ["clientPublish"], supportedEncodings: ["cdr"] });
const channels = new Map();  // recorded channel id -> server channel id
for (const [id, t] of topics)
  channels.set(id, server.addChannel({ topic: t.topic, encoding: "cdr", schemaName: t.schemaName,
                                       schema: t.definition, schemaEncoding: "ros2msg" }));

// The console's commands, decoded with ROS 2's own definition of geometry_msgs/msg/Twist.
const twistReader = new MessageReader(parse(
  "geometry_msgs/Vector3 linear\ngeometry_msgs/Vector3 angular\n" +
  "================================================================================\n" +
  "MSG: geometry_msgs/Vector3\nfloat64 x\nfloat64 y\nfloat64 z\n", { ros2: true }));
server.on("message", ({ channel, data }) => {
  if (channel.topic === "/cmd_vel" && channel.encoding === "cdr") {
    const tw = twistReader.readMessage(new Uint8Array(data.buffer, data.byteOffset, data.byteLength));
    console.log(`cmd_vel ${tw.linear.x.toFixed(3)} ${tw.angular.z.toFixed(3)}`);
  } else {
    console.log(`message ${channel.topic}`);
  }
});
server.on("error", (e) => console.error("ros_robot: server error", e));

const wss = new WebSocketServer({ host: "127.0.0.1", port: 0, handleProtocols: (p) => server.handleProtocols(p) });
wss.on("listening", () => console.log(`listening ws://127.0.0.1:${wss.address().port}`));
wss.on("connection", (conn, req) => server.handleConnection(conn, `${req.socket.remoteAddress}:${req.socket.remotePort}`));

// Played at the recorded pace, looping, stamped with the wall clock.
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));
for (;;) {
  const t0 = messages[0].t, wall0 = Date.now();
  for (const m of messages) {
    const due = wall0 + Number(m.t - t0) / 1e6;
    const wait = due - Date.now();
    if (wait > 0) await sleep(wait);
    server.sendMessage(channels.get(m.id), BigInt(Date.now()) * 1000000n, m.data);
  }
}
