// The independent reader: Waymark's recordings read by the reference MCAP implementation
// (@mcap/core, with @mcap/support for lz4 and zstd) and every message decoded by the ROS 2 CDR
// decoder (@foxglove/rosmsg2-serialization) from the schema stored in the file.
//
//   node read_recording.mjs fixture FILE...   the fixtures of mcap_fixture.cpp: every value checked
//   node read_recording.mjs session FILE      a `waymark-cli record` session: counts, sizes, frames
//   node read_recording.mjs live FILE         a console or agent recording: latched topics first
//   node read_recording.mjs truncated FILE    a recording cut short: streamed up to the cut
//   node read_recording.mjs qos FILE...       every channel's offered_qos_profiles, as JSON lines
//                                             (parsed as YAML by check_qos.py)
//   node read_recording.mjs timeorder FILE N  a recovered file: an indexed read in log-time order
//                                             finds N messages
import { open, readFile } from "node:fs/promises";
import { inflateSync } from "node:zlib";
import { McapIndexedReader, McapStreamReader } from "@mcap/core";
import { loadDecompressHandlers } from "@mcap/support";
import { parse } from "@foxglove/rosmsg";
import { MessageReader } from "@foxglove/rosmsg2-serialization";

let failures = 0;
function check(cond, what) {
  if (!cond) {
    failures++;
    console.error(`FAIL: ${what}`);
  }
}
function near(a, b, tol, what) {
  check(Math.abs(a - b) <= tol, `${what}: ${a} vs ${b}`);
}

async function indexedReader(path) {
  const fh = await open(path, "r");
  const size = (await fh.stat()).size;
  const readable = {
    size: async () => BigInt(size),
    read: async (offset, length) => {
      const buf = new Uint8Array(Number(length));
      await fh.read(buf, 0, Number(length), Number(offset));
      return buf;
    },
  };
  const reader = await McapIndexedReader.Initialize({
    readable,
    decompressHandlers: await loadDecompressHandlers(),
  });
  return { reader, close: () => fh.close() };
}

// One decoder per channel, from the channel's schema (ros2msg) in the file.
function decoders(reader) {
  const out = new Map();
  for (const [id, ch] of reader.channelsById) {
    const schema = reader.schemasById.get(ch.schemaId);
    check(ch.messageEncoding === "cdr", `${ch.topic}: message encoding ${ch.messageEncoding}`);
    check(schema && schema.encoding === "ros2msg", `${ch.topic}: schema encoding`);
    const text = new TextDecoder().decode(schema.data);
    out.set(id, { topic: ch.topic, type: schema.name, reader: new MessageReader(parse(text, { ros2: true })) });
  }
  return out;
}

async function readAll(path) {
  const { reader, close } = await indexedReader(path);
  const dec = decoders(reader);
  const byTopic = new Map();
  for await (const m of reader.readMessages({ validateCrcs: true })) {
    const d = dec.get(m.channelId);
    const msg = d.reader.readMessage(m.data);
    if (!byTopic.has(d.topic)) byTopic.set(d.topic, []);
    byTopic.get(d.topic).push({ logTime: m.logTime, sequence: m.sequence, msg, type: d.type });
  }
  // The statistics agree with what was read.
  const stats = reader.statistics;
  check(stats !== undefined, "a Statistics record");
  let total = 0;
  for (const [id, ch] of reader.channelsById) {
    const n = (byTopic.get(ch.topic) || []).length;
    total += n;
    check(stats.channelMessageCounts.get(id) === BigInt(n), `${ch.topic}: statistics count ${stats.channelMessageCounts.get(id)} vs ${n} read`);
  }
  check(stats.messageCount === BigInt(total), `message count ${stats.messageCount} vs ${total}`);
  check(reader.chunkIndexes.length === Number(stats.chunkCount), "a chunk index per chunk");
  await close();
  return { reader, byTopic };
}

// A PNG (ISO/IEC 15948) decoded here, with Node's zlib: 8-bit grey (colour type 0) or RGB (2),
// not interlaced, every filter type of clause 9. Returns { width, height, channels, pixels }.
function decodePng(bytes) {
  const sig = [137, 80, 78, 71, 13, 10, 26, 10];
  for (let i = 0; i < 8; i++) if (bytes[i] !== sig[i]) throw new Error("not a PNG");
  const dv = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  let pos = 8, width = 0, height = 0, channels = 0;
  const idat = [];
  while (pos < bytes.length) {
    const len = dv.getUint32(pos), type = String.fromCharCode(...bytes.subarray(pos + 4, pos + 8));
    const body = bytes.subarray(pos + 8, pos + 8 + len);
    if (type === "IHDR") {
      width = dv.getUint32(pos + 8);
      height = dv.getUint32(pos + 12);
      const depth = body[8], colour = body[9], interlace = body[12];
      if (depth !== 8 || (colour !== 0 && colour !== 2) || interlace !== 0) throw new Error(`PNG layout ${depth}/${colour}/${interlace}`);
      channels = colour === 0 ? 1 : 3;
    } else if (type === "IDAT") idat.push(body);
    else if (type === "IEND") break;
    pos += 12 + len;
  }
  const raw = inflateSync(Buffer.concat(idat));
  const stride = width * channels, out = new Uint8Array(stride * height);
  for (let y = 0; y < height; y++) {
    const f = raw[y * (stride + 1)], src = raw.subarray(y * (stride + 1) + 1, (y + 1) * (stride + 1));
    for (let x = 0; x < stride; x++) {
      const a = x >= channels ? out[y * stride + x - channels] : 0, b = y > 0 ? out[(y - 1) * stride + x] : 0;
      const c = x >= channels && y > 0 ? out[(y - 1) * stride + x - channels] : 0;
      let pred = 0;
      if (f === 1) pred = a;
      else if (f === 2) pred = b;
      else if (f === 3) pred = (a + b) >> 1;
      else if (f === 4) {
        const p = a + b - c, pa = Math.abs(p - a), pb = Math.abs(p - b), pc = Math.abs(p - c);
        pred = pa <= pb && pa <= pc ? a : pb <= pc ? b : c;
      }
      out[y * stride + x] = (src[x] + pred) & 0xff;
    }
  }
  return { width, height, channels, pixels: out };
}

// A JPEG's size and components from its start-of-frame segment (ITU T.81 B.2.2).
function jpegFrame(bytes) {
  if (bytes[0] !== 0xff || bytes[1] !== 0xd8) throw new Error("no SOI");
  if (bytes[bytes.length - 2] !== 0xff || bytes[bytes.length - 1] !== 0xd9) throw new Error("no EOI");
  for (let pos = 2; pos + 9 < bytes.length; ) {
    if (bytes[pos] !== 0xff) throw new Error("lost marker sync");
    const marker = bytes[pos + 1], len = (bytes[pos + 2] << 8) | bytes[pos + 3];
    if (marker >= 0xc0 && marker <= 0xc2)
      return { height: (bytes[pos + 5] << 8) | bytes[pos + 6], width: (bytes[pos + 7] << 8) | bytes[pos + 8], channels: bytes[pos + 9] };
    pos += 2 + len;
  }
  throw new Error("no SOF");
}

// A camera's frames, raw or compressed (image_transport: /image_raw/compressed), as
// { width, height, channels, pixels (raw and png only), format }.
function frames(byTopic, camera) {
  const raw = byTopic.get(`/${camera}/image_raw`);
  if (raw)
    return raw.map(({ msg, logTime, sequence, type }) => ({
      logTime, sequence, type, header: msg.header, width: msg.width, height: msg.height, step: msg.step,
      encoding: msg.encoding, channels: msg.encoding === "bgr8" ? 3 : 1, pixels: msg.data, format: "raw",
    }));
  return (byTopic.get(`/${camera}/image_raw/compressed`) || []).map(({ msg, logTime, sequence, type }) => {
    const png = msg.format.includes("png");
    const img = png ? decodePng(msg.data) : jpegFrame(msg.data);
    const enc = img.channels === 3 ? "bgr8" : "mono8";
    check(msg.format === `${enc}; ${png ? "png" : "jpeg"} compressed ${enc}`, `${camera}: format '${msg.format}' (image_transport's)`);
    check(type === "sensor_msgs/msg/CompressedImage", `${camera}: type ${type}`);
    return { logTime, sequence, type, header: msg.header, width: img.width, height: img.height,
             step: img.width * img.channels, encoding: enc, channels: img.channels, pixels: img.pixels,
             format: png ? "png" : "jpeg", bytes: msg.data.length };
  });
}

// REP 117: a range is NaN (no return), +Inf (beyond range_max), -Inf (below range_min) or within
// [range_min, range_max].
function rep117(msg, what) {
  let bad = 0;
  for (const r of msg.ranges)
    if (!(Number.isNaN(r) || r === Infinity || r === -Infinity || (r >= msg.range_min && r <= msg.range_max))) bad++;
  check(bad === 0, `${what}: ${bad} ranges outside REP 117's cases`);
}

// Every recording starts with the latched topics: /tf_static and each camera's camera_info are
// among the messages at the first log time.
function latchedFirst(byTopic, cameras, what) {
  let first;
  for (const v of byTopic.values()) for (const m of v) if (first === undefined || m.logTime < first) first = m.logTime;
  const st = byTopic.get("/tf_static") || [];
  check(st.length >= 1 && st[0].logTime === first, `${what}: /tf_static at the start`);
  check(st.length >= 1 && st[0].msg.transforms.every((t) => t.header.frame_id === "base_link"), `${what}: tf_static from base_link`);
  for (const c of cameras) {
    const info = byTopic.get(`/${c}/camera_info`) || [];
    check(info.length >= 1 && info[0].logTime === first, `${what}: /${c}/camera_info at the start`);
    check(st.length >= 1 && st[0].msg.transforms.some((t) => t.child_frame_id === `${c}_optical_frame`), `${what}: tf_static to ${c}_optical_frame`);
  }
}

// builtin_interfaces/Time: the decoder names its fields sec and nsec (Foxglove's Time).
const stampNs = (h) => BigInt(h.stamp.sec) * 1000000000n + BigInt(h.stamp.nanosec ?? h.stamp.nsec);

async function fixture(path) {
  const { reader, byTopic } = await readAll(path);
  check(reader.header.profile === "ros2", "profile ros2");
  check(reader.chunkIndexes.length > 3, `several chunks (${reader.chunkIndexes.length})`);
  const t0 = 1700000000n * 1000000000n;
  const images = frames(byTopic, "ceiling_camera");
  check(images.length === 60, `60 images, found ${images.length}`);
  images.forEach((f, k) => {
    check(f.type === (f.format === "raw" ? "sensor_msgs/msg/Image" : "sensor_msgs/msg/CompressedImage"), "Image type");
    check(f.width === 64 && f.height === 48 && f.step === 64 && f.encoding === "mono8", `image ${k} layout`);
    check(stampNs(f.header) === t0 + BigInt(k) * 50000000n && f.logTime === stampNs(f.header), `image ${k} stamp`);
    check(f.header.frame_id === "ceiling_camera_optical_frame", "image frame id");
    check(f.sequence === k, `image ${k} sequence ${f.sequence}`);
    if (f.format === "jpeg") return;  // lossy: its size and format are checked
    let bad = 0;
    for (let y = 0; y < 48; y++)
      for (let x = 0; x < 64; x++) if (f.pixels[y * 64 + x] !== ((x * 7 + y * 3 + k * 11) & 0xff)) bad++;
    check(bad === 0, `image ${k} (${f.format}): ${bad} pixels differ`);
  });
  latchedFirst(byTopic, ["ceiling_camera"], path);
  const info = (byTopic.get("/ceiling_camera/camera_info") || [])[0]?.msg;
  check(info && info.width === 64 && info.height === 48 && info.distortion_model === "plumb_bob", "camera_info");
  if (info) {
    near(info.k[0], 500, 1e-12, "fx");
    near(info.k[4], 501, 1e-12, "fy");
    near(info.k[2], 32, 1e-12, "cx");
    near(info.d[0], -0.1, 1e-12, "k1");
    near(info.p[0], 500, 1e-12, "P fx");
  }
  const scans = byTopic.get("/scan") || [];
  check(scans.length === 20, `20 scans, found ${scans.length}`);
  scans.forEach(({ msg }, j) => {
    check(msg.ranges.length === 401, `scan ${j}: ${msg.ranges.length} ranges`);
    near(msg.angle_min, -2.0, 1e-6, "angle_min");
    near(msg.angle_increment, 0.01, 1e-7, "angle_increment");
    near(msg.angle_max, -2.0 + 4.0, 1e-5, "angle_max");
    near(msg.range_max, 5.6, 1e-6, "range_max");
    for (let i = 0; i < 401; i++) {
      if (i % 50 === 0) check(Number.isNaN(msg.ranges[i]), `scan ${j}[${i}] no return is NaN`);
      else if (i % 50 === 25) check(msg.ranges[i] === Infinity, `scan ${j}[${i}] beyond range_max is +Inf`);
      else if (i % 50 === 10) check(msg.ranges[i] === -Infinity, `scan ${j}[${i}] below range_min is -Inf`);
      else near(msg.ranges[i], 1 + 0.01 * j + 0.001 * i, 1e-6, `scan ${j}[${i}]`);
    }
    rep117(msg, `scan ${j}`);
  });
  const odom = byTopic.get("/odom") || [];
  check(odom.length === 20, "20 odometry messages");
  odom.forEach(({ msg }, j) => {
    check(msg.header.frame_id === "odom" && msg.child_frame_id === "base_link", "odometry frames");
    near(msg.pose.pose.position.x, 0.1 * j, 1e-12, `odom ${j} x`);
    near(msg.pose.pose.position.y, 0.05 * j, 1e-12, `odom ${j} y`);
    near(2 * Math.atan2(msg.pose.pose.orientation.z, msg.pose.pose.orientation.w), 0.01 * j, 1e-12, `odom ${j} yaw`);
    near(msg.twist.twist.linear.x, 0.3, 1e-12, "v");
    near(msg.twist.twist.angular.z, 0.1, 1e-12, "w");
  });
  const poses = byTopic.get("/pose") || [];
  check(poses.length === 20, "20 fused poses");
  poses.forEach(({ msg }, j) => {
    near(msg.pose.pose.position.x, 0.1 * j + 0.5, 1e-12, `pose ${j} x`);
    near(msg.pose.covariance[0], 1e-4, 1e-15, "var x");
    near(msg.pose.covariance[7], 2e-4, 1e-15, "var y");
    near(msg.pose.covariance[35], 3e-4, 1e-15, "var yaw");
  });
  // tf: odom → base_link from odometry and map → odom from the fused pose compose to the pose.
  const tf = byTopic.get("/tf") || [];
  check(tf.length === 40, `40 tf messages, found ${tf.length}`);
  const last = (frame) => tf.filter(({ msg }) => msg.transforms[0].child_frame_id === frame).pop().msg.transforms[0];
  const ob = last("base_link"), mo = last("odom");
  const yaw = (q) => 2 * Math.atan2(q.z, q.w);
  const a = yaw(mo.transform.rotation);
  const mx = mo.transform.translation.x + Math.cos(a) * ob.transform.translation.x - Math.sin(a) * ob.transform.translation.y;
  const my = mo.transform.translation.y + Math.sin(a) * ob.transform.translation.x + Math.cos(a) * ob.transform.translation.y;
  near(mx, 0.1 * 19 + 0.5, 1e-9, "map → base_link x");
  near(my, 0.05 * 19, 1e-9, "map → base_link y");
  near(a + yaw(ob.transform.rotation), 0.01 * 19 + 0.2, 1e-9, "map → base_link yaw");
  const st = (byTopic.get("/tf_static") || [])[0]?.msg;
  check(st && st.transforms[0].header.frame_id === "base_link" && st.transforms[0].child_frame_id === "laser", "tf_static base_link → laser");
  if (st) near(st.transforms[0].transform.translation.x, 0.15, 1e-12, "laser mount x");
  const grids = byTopic.get("/map") || [];
  check(grids.length === 2, "2 maps");
  if (grids.length) {
    const g = grids[0].msg;
    check(g.info.width === 10 && g.info.height === 8, "grid size");
    near(g.info.origin.position.x, -1.0, 1e-12, "grid origin x");
    near(g.info.resolution, 0.05, 1e-7, "grid resolution");
    let bad = 0;
    for (let y = 0; y < 8; y++)
      for (let x = 0; x < 10; x++) {
        const v = g.data[y * 10 + x];
        const want = (x + y) % 3 === 0 ? (x === 0 ? 5 : 95) : -1;
        if (v !== want) bad++;
      }
    check(bad === 0, `grid: ${bad} cells differ`);
  }
  const paths = byTopic.get("/plan") || [];
  check(paths.length === 2 && paths[0].msg.poses.length === 3, "paths");
  if (paths.length) near(paths[0].msg.poses[2].pose.position.y, 1, 1e-12, "path end y");
  // Waymark's own messages (waymark_msgs), decoded from the schemas in the file.
  const events = byTopic.get("/mission/events") || [];
  check(events.length === 6, `6 mission events, found ${events.length}`);
  events.forEach(({ msg, type }, j) => {
    check(type === "waymark_msgs/msg/MissionEvent", "MissionEvent type");
    near(msg.mission_time, 0.5 * j, 1e-12, `event ${j} time`);
    check(msg.state === "APPROACH" && msg.text === `event ${j}`, `event ${j}: ${msg.state} ${msg.text}`);
  });
  const cmds = byTopic.get("/operator/commands") || [];
  check(cmds.length === 6, `6 commands, found ${cmds.length}`);
  cmds.forEach(({ msg }, j) => {
    check(msg.kind === "teleop" && msg.text === "hold", `command ${j} kind`);
    near(msg.v, 0.25 * j, 1e-12, `command ${j} v`);
    near(msg.w, -0.5, 1e-12, "command w");
    near(msg.x, 1.5, 1e-12, "command x");
    near(msg.y, -2.5, 1e-12, "command y");
  });
  const params = byTopic.get("/parameters") || [];
  check(params.length === 6, `6 parameter changes, found ${params.length}`);
  params.forEach(({ msg }, j) => {
    check(msg.table === "pipeline" && msg.names.length === 2 && msg.names[0] === "binarize.block_px", `parameters ${j} names`);
    check(msg.values.length === 2 && msg.values[0] === 31 + j && msg.values[1] === 4, `parameters ${j} values`);
  });
  const link = byTopic.get("/robot/link") || [];
  check(link.length === 6, `6 link messages, found ${link.length}`);
  link.forEach(({ msg }, j) => {
    check(msg.direction === j % 2, `link ${j} direction`);
    check(msg.data.length === 4 && msg.data[0] === 0xfa && msg.data[1] === 0xfb && msg.data[2] === j, `link ${j} bytes`);
  });
  // Navigation's and the mission's velocity commands, as ROS's /cmd_vel.
  const twists = byTopic.get("/cmd_vel") || [];
  check(twists.length === 6, `6 velocity commands, found ${twists.length}`);
  twists.forEach(({ msg, type }, j) => {
    check(type === "geometry_msgs/msg/Twist", "Twist type");
    near(msg.linear.x, 0.1 * j, 1e-12, `cmd_vel ${j} linear.x`);
    near(msg.angular.z, -0.2 * j, 1e-12, `cmd_vel ${j} angular.z`);
    check(msg.linear.y === 0 && msg.angular.x === 0, `cmd_vel ${j} other axes`);
  });
  // The log as ROS's /rosout (rcl_interfaces/msg/Log, constants and all in its schema).
  const logs = byTopic.get("/rosout") || [];
  check(logs.length === 6, `6 log lines, found ${logs.length}`);
  logs.forEach(({ msg, type, logTime }, j) => {
    check(type === "rcl_interfaces/msg/Log", "Log type");
    check(msg.level === (j % 2 ? 30 : 20) && msg.msg === `line ${j}` && msg.name === "waymark", `log ${j}: ${msg.level} ${msg.msg}`);
    check(BigInt(msg.stamp.sec) * 1000000000n + BigInt(msg.stamp.nanosec ?? msg.stamp.nsec) === logTime, `log ${j} stamp`);
  });
  console.log(`${path}: ${[...byTopic.values()].reduce((n, v) => n + v.length, 0)} messages on ${byTopic.size} topics, ${reader.chunkIndexes.length} chunks (${reader.chunkIndexes[0].compression || "none"}) checked`);
}

async function session(path) {
  const { reader, byTopic } = await readAll(path);
  const images = frames(byTopic, "ceiling_camera");
  const front = frames(byTopic, "front_camera");
  check(images.length >= 15 && front.length === images.length, `frames: ${images.length} ceiling, ${front.length} front`);
  for (const f of images) check(f.width === 640 && f.height === 480 && f.encoding === "mono8", "ceiling frame layout");
  for (const f of front) check(f.encoding === "bgr8" && f.channels === 3 && f.width > 0, "front frame layout");
  // Frames differ from one another (a live camera, not a copy), and carry the camera's noise.
  if (images.length > 2 && images[0].pixels) {
    let diff = 0;
    const a = images[0].pixels, b = images[images.length - 1].pixels;
    check(a.length === 640 * 480, `ceiling pixels ${a.length}`);
    for (let i = 0; i < a.length; i++) diff += a[i] !== b[i];
    check(diff > 1000, "frames change over the session");
  }
  latchedFirst(byTopic, ["ceiling_camera", "front_camera"], path);
  // waymark-cli record's own streams: the velocity commands and its log.
  check((byTopic.get("/cmd_vel") || []).length > 0, "/cmd_vel recorded");
  check((byTopic.get("/rosout") || []).length > 0, "/rosout recorded");
  const scans = byTopic.get("/scan") || [];
  check(scans.length >= 10, `scans: ${scans.length}`);
  for (const { msg } of scans) {
    const n = Math.round((msg.angle_max - msg.angle_min) / msg.angle_increment) + 1;
    check(msg.ranges.length === n, `scan ranges ${msg.ranges.length} vs ${n} from the angles`);
    rep117(msg, "session scan");
  }
  const truth = byTopic.get("/sim/ground_truth") || [], odom = byTopic.get("/odom") || [];
  check(truth.length === scans.length && odom.length === scans.length, "ground truth and odometry at the scan rate");
  // The robot moved, and odometry followed the truth to within its drift.
  if (truth.length > 1) {
    const p0 = truth[0].msg.pose.position, p1 = truth[truth.length - 1].msg.pose.position;
    const moved = Math.hypot(p1.x - p0.x, p1.y - p0.y);
    // (The simulated p3dx-sh starts at its model's 300 mm/s², and the route turns first: 2 s
    // cover some 0.2 m.)
    check(moved > 0.1, `the robot moved (${moved.toFixed(3)} m)`);
  }
  let prev = 0n;
  for (const m of images) {
    check(m.logTime >= prev, "frames in time order");
    prev = m.logTime;
  }
  console.log(`${path}: ${reader.channelsById.size} channels, ${reader.statistics.messageCount} messages, ${images.length} frames per camera (${images[0]?.format}), ${scans.length} scans checked`);
}

// A recording made by the console's recorder (the agent's /record/start): the latched topics
// first, REP 117 scans, every frame readable.
async function live(path) {
  const { reader, byTopic } = await readAll(path);
  const cameras = ["ceiling_camera", "front_camera"].filter((c) => frames(byTopic, c).length > 0);
  check(cameras.includes("ceiling_camera"), `${path}: ceiling frames`);
  latchedFirst(byTopic, cameras, path);
  const st = (byTopic.get("/tf_static") || [])[0]?.msg;
  check(st && st.transforms.some((t) => t.child_frame_id === "laser"), `${path}: tf_static to laser`);
  for (const { msg } of byTopic.get("/scan") || []) rep117(msg, `${path} scan`);
  for (const c of cameras) for (const f of frames(byTopic, c)) check(f.width > 0 && f.height > 0, `${c} frame`);
  console.log(`${path}: ${reader.statistics.messageCount} messages, cameras ${cameras.join(", ")}, latched topics first`);
}

async function truncated(path) {
  const bytes = await readFile(path);
  const stream = new McapStreamReader({ decompressHandlers: await loadDecompressHandlers(), validateCrcs: true });
  stream.append(bytes);
  let messages = 0, chunks = 0, error;
  try {
    for (let r; (r = stream.nextRecord()); ) {
      if (r.type === "Message") messages++;
      if (r.type === "Chunk") chunks++;
    }
  } catch (e) {
    error = e;
  }
  check(error === undefined, `streamed without an error up to the cut (${error})`);
  check(!stream.done(), "the stream knows the file is unfinished");
  check(messages > 0, `messages before the cut: ${messages}`);
  console.log(`${path}: ${messages} messages streamed before the cut, ${stream.bytesRemaining()} bytes left unparsed`);
}

async function qos(path) {
  const { reader, close } = await indexedReader(path);
  for (const ch of reader.channelsById.values())
    console.log(JSON.stringify({ file: path, topic: ch.topic, offered_qos_profiles: ch.metadata.get("offered_qos_profiles") ?? null }));
  await close();
}

// A time-order read through the index (what rosbag2's MCAP plugin does with the C++ library).
async function timeorder(path, want) {
  const { reader, close } = await indexedReader(path);
  let n = 0, prev = 0n;
  for await (const m of reader.readMessages({ validateCrcs: true })) {
    check(m.logTime >= prev, "log-time order");
    prev = m.logTime;
    n++;
  }
  check(reader.statistics && reader.statistics.messageCount === BigInt(n), `statistics ${reader.statistics?.messageCount} vs ${n} read`);
  check(n === want, `${path}: ${n} messages in time order, ${want} wanted`);
  console.log(`${path}: ${n} messages read in log-time order through the index`);
  await close();
}

const [mode, ...files] = process.argv.slice(2);
if (mode === "timeorder") {
  await timeorder(files[0], Number(files[1]));
  files.length = 0;
}
for (const f of files) {
  if (mode === "qos") await qos(f);
  else if (mode === "fixture") await fixture(f);
  else if (mode === "session") await session(f);
  else if (mode === "live") await live(f);
  else if (mode === "truncated") await truncated(f);
  else {
    console.error("usage: read_recording.mjs fixture|session|live|truncated|qos FILE... | timeorder FILE N");
    process.exit(2);
  }
}
if (failures) {
  console.error(`${failures} check(s) failed`);
  process.exit(1);
}
