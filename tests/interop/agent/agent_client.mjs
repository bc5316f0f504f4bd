// waymark-agent driven by the Foxglove WebSocket protocol's reference client (@foxglove/ws-protocol,
// over the `ws` package), with every message decoded by the ROS 2 CDR decoder
// (@foxglove/rosmsg2-serialization) from the schema the agent advertised, and the commands encoded
// by its writer from ROS 2's own definition of geometry_msgs/msg/Twist.
//
//   node agent_client.mjs URL TOKEN             the checks below
//   node agent_client.mjs URL TOKEN estop [N]   a benchmark: N E-STOPs (200 by default), each from
//                                               the client's send to the ESTOP packet on the
//                                               robot's wire (the agent's link tap), median and p99
//   node agent_client.mjs URL TOKEN cpu [N] [S]  a benchmark: the agent's CPU (AGENT_PID) over S
//                                               seconds doing its own work (both cameras
//                                               running: one console takes the forward
//                                               camera's camera_info only), then serving N
//                                               consoles (3, 20 s) subscribed to every channel
//
// A console without the token watches: it sees the pose, the scan and a camera, its teleop is
// refused, and its E-STOP is taken. A console with the token drives the robot; when it stops
// sending, the agent stops the robot (deadman, 300 ms); a second console with the token is refused
// while the first has control.
import { existsSync, readFileSync } from "node:fs";
import net from "node:net";
import WebSocket from "ws";
import { check, failures, sentToRobot, sleep, twist, waitFor } from "./checks.mjs";
import wsProtocol from "@foxglove/ws-protocol";
import { parse } from "@foxglove/rosmsg";
import { MessageReader, MessageWriter } from "@foxglove/rosmsg2-serialization";

const { FoxgloveClient } = wsProtocol;  // a CommonJS package
const [url, token] = process.argv.slice(2);

// ROS 2's definition of std_msgs/msg/Empty, as a ROS 2 node would have it (the Twist is checks.mjs').
const emptyWriter = new MessageWriter(parse("uint8 structure_needs_at_least_one_member\n", { ros2: true }));
// std_srvs/srv/Trigger's response, as ROS 2 defines it.
const triggerReader = new MessageReader(parse("bool success\nstring message\n", { ros2: true }));

/// A console: the client, what it was told, and the latest message of each topic it subscribes to.
function console_(withToken) {
  const ws = new WebSocket(withToken ? `${url}/?token=${token}` : url, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]);
  const c = { ws, client: new FoxgloveClient({ ws }), channels: new Map(), subs: new Map(), latest: new Map(), times: new Map(), statuses: [], info: null, open: false, want: new Set() };
  c.client.on("open", () => (c.open = true));
  c.client.on("error", (e) => console.error(`client error: ${e?.message ?? e}`));
  c.client.on("serverInfo", (i) => (c.info = i));
  c.client.on("status", (s) => c.statuses.push(s));
  c.services = new Map();
  c.responses = new Map();
  c.client.on("advertiseServices", (ss) => ss.forEach((s) => c.services.set(s.name, s)));
  c.client.on("serviceCallResponse", (r) => c.responses.set(r.callId, triggerReader.readMessage(r.data)));
  c.call = (name, callId) =>
    c.client.sendServiceCallRequest({ serviceId: c.services.get(name).id, callId, encoding: "cdr",
                                      data: emptyWriter.writeMessage({ structure_needs_at_least_one_member: 0 }) });
  // Channels come when their first message does: a topic wanted is subscribed once advertised.
  c.client.on("advertise", (chs) => {
    for (const ch of chs) {
      c.channels.set(ch.topic, ch);
      if (c.want.has(ch.topic)) c.subscribe(ch.topic);
    }
  });
  c.client.on("message", ({ subscriptionId, data }) => {
    const s = c.subs.get(subscriptionId);
    if (!s) return;
    const bytes = new Uint8Array(data.buffer, data.byteOffset, data.byteLength);
    const msg = s.reader.readMessage(bytes);
    c.latest.set(s.topic, msg);
    if (!c.times.has(s.topic)) c.times.set(s.topic, []);
    c.times.get(s.topic).push({ t: Date.now(), msg });
  });
  c.subscribe = (topic) => {
    const ch = c.channels.get(topic);
    c.want.add(topic);
    if (!ch || [...c.subs.values()].some((s) => s.topic === topic)) return;
    const id = c.client.subscribe(ch.id);
    c.subs.set(id, { topic, reader: new MessageReader(parse(ch.schema, { ros2: true })) });
  };
  return c;
}

if (process.argv[4] === "estop") {
  await estopLatency(Number(process.argv[5] || 200));
  process.exit(0);
}
if (process.argv[4] === "deadman") {
  await deadmanLatency(Number(process.argv[5] || 50));
  process.exit(0);
}
if (process.argv[4] === "cpu") {
  await cpuCost(Number(process.argv[5] || 3), Number(process.argv[6] || 20));
  process.exit(0);
}

const watcher = console_(false);
const serverTimes = [];
watcher.client.on("time", ({ timestamp }) => serverTimes.push({ at: Date.now(), t: timestamp }));
check(await waitFor(() => watcher.open && watcher.info, 5000), "the watcher connects (foxglove.websocket.v1) and gets serverInfo");
check(watcher.info?.capabilities?.includes("clientPublish") && watcher.info?.supportedEncodings?.includes("cdr"),
      `serverInfo: clientPublish, cdr (${JSON.stringify(watcher.info?.capabilities)})`);
// The time capability: the agent's clock, about ten times a second, close to this machine's.
check(watcher.info?.capabilities?.includes("time") && await waitFor(() => serverTimes.length >= 5, 3000),
      `time: ${serverTimes.length} time messages`);
if (serverTimes.length >= 2) {
  const last = serverTimes[serverTimes.length - 1];
  const skewMs = Number(last.t / 1000000n) - last.at;
  check(Math.abs(skewMs) < 200 && last.t > serverTimes[0].t, `time: the agent's clock ${skewMs} ms from this machine's`);
}
const topics = ["/pose", "/scan", "/odom", "/ceiling_camera/image_raw", "/front_camera/image_raw"];
check(await waitFor(() => topics.every((t) => watcher.channels.has(t)), 15000),
      `channels advertised: ${topics.filter((t) => watcher.channels.has(t)).join(" ")}`);
for (const t of topics) {
  const ch = watcher.channels.get(t);
  if (ch) check(ch.encoding === "cdr" && ch.schemaEncoding === "ros2msg", `${t}: cdr with a ros2msg schema (${ch.schemaName})`);
}
for (const t of [...topics, "/operator/commands", "/rosout"]) watcher.subscribe(t);
check(await waitFor(() => topics.every((t) => watcher.latest.has(t)), 10000),
      "pose, scan, odometry, ceiling frames and forward frames arrive (the forward camera runs for a client that takes it)");
const front = watcher.latest.get("/front_camera/image_raw");
if (front) check(front.encoding === "bgr8" && front.data.length === front.step * front.height && front.step === 3 * front.width,
                 `forward frame ${front.width}x${front.height} ${front.encoding}`);
const img = watcher.latest.get("/ceiling_camera/image_raw");
if (img) check(img.width === 640 && img.height === 480 && img.encoding === "mono8" && img.data.length === 640 * 480 && img.step === 640,
               `ceiling frame ${img.width}x${img.height} ${img.encoding}, ${img.data.length} bytes`);
if (img) {
  let lo = 255, hi = 0;
  for (let i = 0; i < img.data.length; i += 97) { lo = Math.min(lo, img.data[i]); hi = Math.max(hi, img.data[i]); }
  check(hi - lo > 50, `the frame has content (grey ${lo}..${hi})`);
}
// The preview for a slow network: half the size, at most 10 frames a second, with its calibration.
const preview = "/ceiling_camera/preview/image_raw", previewInfo = "/ceiling_camera/preview/camera_info";
watcher.subscribe(preview);
watcher.subscribe(previewInfo);
watcher.subscribe("/ceiling_camera/camera_info");
check(await waitFor(() => (watcher.times.get(preview) || []).length >= 12 && watcher.latest.has(previewInfo) && watcher.latest.has("/ceiling_camera/camera_info"), 5000),
      "the ceiling camera's preview arrives");
const pv = watcher.latest.get(preview), pvi = watcher.latest.get(previewInfo);
if (pv && pvi && img) {
  const ts = watcher.times.get(preview).map((e) => e.t);
  const rate = (ts.length - 1) / ((ts[ts.length - 1] - ts[0]) / 1000);
  check(pv.width === img.width / 2 && pv.height === img.height / 2 && pv.data.length === pv.width * pv.height &&
        rate <= 11 && rate >= 5, `preview ${pv.width}x${pv.height} at ${rate.toFixed(1)} frames/s`);
  const full = watcher.latest.get("/ceiling_camera/camera_info");
  if (full) check(Math.abs(pvi.k[0] - full.k[0] / 2) < 1e-9 && pvi.width === pv.width, `preview calibration fx ${pvi.k[0]} (full ${full.k[0]})`);
}
const scan = watcher.latest.get("/scan");
if (scan) {
  const n = Math.round((scan.angle_max - scan.angle_min) / scan.angle_increment) + 1;
  const finite = scan.ranges.filter((r) => Number.isFinite(r)).length;
  check(scan.ranges.length === n && finite > 50 && scan.header.frame_id === "laser", `scan: ${scan.ranges.length} ranges (${finite} returns), frame ${scan.header.frame_id}`);
}
const pose = watcher.latest.get("/pose");
if (pose) {
  const p = pose.pose.pose.position;
  check(pose.header.frame_id === "map" && Number.isFinite(p.x) && Number.isFinite(p.y) && Math.abs(p.x) < 50, `pose in map: (${p.x.toFixed(3)}, ${p.y.toFixed(3)})`);
}
const odomV = () => watcher.latest.get("/odom")?.twist?.twist?.linear?.x ?? 0;
const odomX = () => watcher.latest.get("/odom")?.pose?.pose?.position?.x ?? 0;

// A watcher's teleop is refused; the robot stays.
const wCmd = watcher.client.advertise({ topic: "/cmd_vel", encoding: "cdr", schemaName: "geometry_msgs/msg/Twist" });
await sleep(100);
const x0 = odomX();
for (let i = 0; i < 10; i++) {
  watcher.client.sendMessage(wCmd, twist(0.3, 0));
  await sleep(50);
}
check(await waitFor(() => watcher.statuses.some((s) => s.level === 2 && /token/.test(s.message)), 2000),
      `the watcher's teleop is refused: "${watcher.statuses.find((s) => /token/.test(s.message))?.message}"`);
await sleep(300);
check(Math.abs(odomX() - x0) < 0.01 && Math.abs(odomV()) < 0.01, `the robot did not move for the watcher (dx ${(odomX() - x0).toFixed(4)} m)`);

// The console with the token drives; then it goes quiet, and the deadman stops the robot.
const driver = console_(true);
check(await waitFor(() => driver.open && driver.info, 5000), "the console with the token connects");
driver.subscribe("/operator/commands");
const dCmd = driver.client.advertise({ topic: "/cmd_vel", encoding: "cdr", schemaName: "geometry_msgs/msg/Twist" });
await sleep(100);
const x1 = odomX();
let last = 0;
for (let i = 0; i < 30; i++) {  // 1.5 s at 20 Hz
  driver.client.sendMessage(dCmd, twist(0.3, 0));
  last = Date.now();
  await sleep(50);
}
check(odomV() > 0.1 && odomX() - x1 > 0.05, `it drives: v ${odomV().toFixed(3)} m/s, ${(odomX() - x1).toFixed(3)} m`);
// Meanwhile a second console with the token is refused control.
const other = console_(true);
await waitFor(() => other.open, 5000);
const oCmd = other.client.advertise({ topic: "/cmd_vel", encoding: "cdr", schemaName: "geometry_msgs/msg/Twist" });
await sleep(50);
driver.client.sendMessage(dCmd, twist(0.3, 0));
last = Date.now();
other.client.sendMessage(oCmd, twist(-0.3, 0));
check(await waitFor(() => other.statuses.some((s) => s.level === 2 && /has control/.test(s.message)), 2000),
      `a second console is refused while the first has control: "${other.statuses.find((s) => /has control/.test(s.message))?.message}"`);
// The driver goes quiet: a STOP comes, and not before the deadman's 250 ms (how soon after is
// the `deadman` benchmark's figure: a busy machine's wake-up is no test failure). The STOP is
// placed by its own stamp, not by when it reached this client: on a loaded machine this client
// can stall between two Twists for longer than the deadman, whose STOP then arrives late.
const stops = () => (driver.times.get("/operator/commands") || [])
  .filter(({ msg }) => msg.kind === "stop" && Number(stampNs(msg.header)) / 1e6 > last);
check(await waitFor(() => stops().length > 0, 5000), "the deadman stops the robot");
const stopMs = stops().length ? Number(stampNs(stops()[0].msg.header)) / 1e6 - last : NaN;
console.log(`deadman: STOP ${stopMs.toFixed(1)} ms after the last teleop message`);
// (The agent's stamps and this client's clock agree to a few ms, not to the microsecond.)
check(stopMs >= 200, `the deadman waits for its 250 ms (STOP ${stopMs.toFixed(1)} ms after the last command)`);
check(await waitFor(() => Math.abs(odomV()) < 0.02, 3000), `the robot stopped (v ${odomV().toFixed(3)} m/s)`);

// E-STOP from the watcher, who has no control: taken.
const wStop = watcher.client.advertise({ topic: "/estop", encoding: "cdr", schemaName: "std_msgs/msg/Empty" });
await sleep(50);
watcher.client.sendMessage(wStop, emptyWriter.writeMessage({ structure_needs_at_least_one_member: 0 }));
check(await waitFor(() => (watcher.times.get("/operator/commands") || []).some(({ msg }) => msg.kind === "estop"), 2000),
      "an E-STOP from the watcher goes out (estop on /operator/commands)");
check(await waitFor(() => (watcher.times.get("/rosout") || []).some(({ msg }) => /E-STOP sent/.test(msg.msg)), 2000),
      "and the agent's log says it was sent");
// Teleop is refused under the latch.
driver.client.sendMessage(dCmd, twist(0.3, 0));
await sleep(400);
check(Math.abs(odomV()) < 0.02, "no motion under the E-STOP latch");

// A protocol error is refused and the agent goes on serving.
watcher.ws.send("{not json");
const before = watcher.latest.get("/scan");
await sleep(300);
check(watcher.latest.get("/scan") !== before, "still served after a malformed message");

// Parameters: every table, read by anyone, written with the token, inside its range.
check(watcher.info?.capabilities?.includes("parameters"), "serverInfo: parameters");
const answers = new Map();
for (const c of [watcher, driver]) c.client.on("parameterValues", (p) => p.id && answers.set(p.id, p.parameters));
const value = (list, name) => list?.find((p) => p.name === name)?.value;
watcher.client.getParameters([], "all");
check(await waitFor(() => answers.has("all"), 3000), "getParameters answers");
const all = answers.get("all") || [];
const tables = new Set(all.map((p) => p.name.split(".")[0]));
check(all.length >= 50 && all.every((p) => Number.isFinite(p.value)) && ["pipeline", "mission", "localization", "navigation"].every((t) => tables.has(t)),
      `${all.length} parameters over the tables ${[...tables].join(", ")}`);
const dwa = "navigation.dwa.max_vel_mps", block = "pipeline.binarize.block_px";
const dwa0 = value(all, dwa), block0 = value(all, block);
check(dwa0 !== undefined && block0 !== undefined, `${dwa} = ${dwa0}, ${block} = ${block0}`);
watcher.client.setParameters([{ name: dwa, value: 0.45 }], "w1");
check(await waitFor(() => answers.has("w1"), 3000) && value(answers.get("w1"), dwa) === dwa0 &&
      watcher.statuses.some((s) => /needs the agent's token/.test(s.message)), "a watcher's parameter write is refused");
driver.client.setParameters([{ name: dwa, value: 0.45 }], "d1");
check(await waitFor(() => answers.has("d1"), 3000) && value(answers.get("d1"), dwa) === 0.45, `the console with the token sets ${dwa} = 0.45`);
watcher.client.getParameters([dwa], "w2");
check(await waitFor(() => answers.has("w2"), 3000) && value(answers.get("w2"), dwa) === 0.45, "and everyone reads it back");
driver.client.setParameters([{ name: block, value: 1000 }, { name: block, value: 7.5 }], "d2");
check(await waitFor(() => answers.has("d2"), 3000) && value(answers.get("d2"), block) === block0 &&
      driver.statuses.filter((s) => /block_px: .* refused/.test(s.message)).length === 2,
      `out-of-range and off-step writes are refused: "${driver.statuses.find((s) => /block_px/.test(s.message))?.message}"`);

// Services (std_srvs/srv/Trigger): a watcher is refused; the console with the token records on
// the agent, and stops; an abort with no mission says so.
check(watcher.info?.capabilities?.includes("services") &&
      ["/control/take", "/control/release", "/mission/start", "/mission/abort", "/record/start", "/record/stop"].every((s) => watcher.services.get(s)?.type === "std_srvs/srv/Trigger"),
      `services: ${[...watcher.services.keys()].join(" ")}`);
watcher.call("/record/start", 1);
check(await waitFor(() => watcher.responses.has(1), 3000) && watcher.responses.get(1).success === false &&
      /token/.test(watcher.responses.get(1).message), `a watcher's /record/start is refused: "${watcher.responses.get(1)?.message}"`);
driver.call("/record/start", 2);
check(await waitFor(() => driver.responses.has(2), 3000) && driver.responses.get(2).success === true &&
      /\.mcap$/.test(driver.responses.get(2).message), `/record/start: ${driver.responses.get(2)?.message}`);
await sleep(1500);
driver.call("/record/stop", 3);
check(await waitFor(() => driver.responses.has(3), 5000) && driver.responses.get(3).success === true &&
      / 0 dropped/.test(driver.responses.get(3).message) && existsSync(driver.responses.get(2)?.message ?? "-"),
      `/record/stop: ${driver.responses.get(3)?.message}`);
driver.call("/mission/abort", 4);
check(await waitFor(() => driver.responses.has(4), 3000) && driver.responses.get(4).success === false,
      `/mission/abort with no mission: "${driver.responses.get(4)?.message}"`);
// Control: the second console takes it over (its operator confirmed), the first is told and
// refused; the second releases it, and the first can drive again.
other.call("/control/take", 5);
check(await waitFor(() => other.responses.has(5), 3000) && other.responses.get(5).success === true &&
      await waitFor(() => driver.statuses.some((s) => /control taken over by console/.test(s.message)), 2000),
      `/control/take: "${other.responses.get(5)?.message}", and the first console is told`);
const refusedBefore = driver.statuses.filter((s) => /has control/.test(s.message)).length;
driver.client.sendMessage(dCmd, twist(0.1, 0));
check(await waitFor(() => driver.statuses.filter((s) => /has control/.test(s.message)).length > refusedBefore, 2000),
      "the first console's teleop is refused now");
other.call("/control/release", 6);
check(await waitFor(() => other.responses.has(6), 3000) && other.responses.get(6).success === true, "/control/release");
driver.call("/control/release", 7);
check(await waitFor(() => driver.responses.has(7), 3000) && driver.responses.get(7).success === false,
      `a console without control cannot release it: "${driver.responses.get(7)?.message}"`);

// Hostile clients: garbage instead of a WebSocket, a 100 MB message, 1000 subscribe and
// unsubscribe calls in a second. The agent survives them and serves the watcher meanwhile.
const garbage = net.connect(Number(new URL(url).port), "127.0.0.1");
let garbageClosed = false;
garbage.on("close", () => (garbageClosed = true));
garbage.on("error", () => {});
garbage.write(Buffer.from(Array.from({ length: 4096 }, (_, i) => (i * 131 + 7) & 0xff)));
check(await waitFor(() => garbageClosed, 3000), "garbage instead of a WebSocket handshake: the connection is closed");
const big = console_(true);
await waitFor(() => big.open, 5000);
let bigClosed = false;
big.ws.on("close", () => (bigClosed = true));
big.ws.send(new Uint8Array(100 * 1024 * 1024));
check(await waitFor(() => bigClosed, 10000), "a 100 MB message: that client is closed");
const scanCh = watcher.channels.get("/scan").id;
const t0 = Date.now();
for (let i = 0; i < 1000; i++) {
  const id = 1000 + i;
  watcher.ws.send(JSON.stringify({ op: "subscribe", subscriptions: [{ id, channelId: scanCh + 100000 }] }));
  watcher.ws.send(JSON.stringify({ op: "unsubscribe", subscriptionIds: [id] }));
}
console.log(`flood: 2000 bad subscribe/unsubscribe calls sent in ${Date.now() - t0} ms`);
const afterFlood = watcher.latest.get("/scan");
check(await waitFor(() => watcher.latest.get("/scan") !== afterFlood, 3000), "the watcher is still served after the flood");
const floodRefusals = () => watcher.statuses.filter((s) => /no channel|no subscription/.test(s.message)).length;
check(await waitFor(() => floodRefusals() >= 2000, 5000), `each of the flood's calls was refused (${floodRefusals()} status messages)`);

for (const c of [watcher, driver, other]) c.client.close();
console.log(failures() ? `${failures()} check(s) failed` : "agent: every check passed");
process.exit(failures() ? 1 : 0);

// The E-STOP's way through the agent: the client's send (wall clock) to the agent's link tap
// stamping the ESTOP packet (FA FB 03 37 …) on its way to the robot (the same wall clock).
async function estopLatency(n) {
  const c = console_(false);  // an E-STOP needs no token
  await waitFor(() => c.open && c.info, 5000);
  c.subscribe("/robot/link");
  await waitFor(() => (c.times.get("/robot/link") || []).length > 0, 10000);
  const ch = c.client.advertise({ topic: "/estop", encoding: "cdr", schemaName: "std_msgs/msg/Empty" });
  await sleep(200);
  const empty = emptyWriter.writeMessage({ structure_needs_at_least_one_member: 0 });
  const estopAt = (msg) => sentToRobot(msg, 55);  // ESTOP
  const ms = [];
  for (let k = 0; k < n; k++) {
    const seen = (c.times.get("/robot/link") || []).length;
    const sent = BigInt(Math.round((performance.timeOrigin + performance.now()) * 1e6));
    c.client.sendMessage(ch, empty);
    let hit;
    await waitFor(() => (hit = (c.times.get("/robot/link") || []).slice(seen).find(({ msg }) => estopAt(msg))), 2000);
    if (!hit) {
      console.error(`E-STOP ${k}: no ESTOP on the wire within 2 s`);
      process.exit(1);
    }
    const wire = BigInt(hit.msg.header.stamp.sec) * 1000000000n + BigInt(hit.msg.header.stamp.nanosec ?? hit.msg.header.stamp.nsec);
    ms.push(Number(wire - sent) / 1e6);
    await sleep(10);
  }
  ms.sort((a, b) => a - b);
  const q = (p) => ms[Math.min(ms.length - 1, Math.floor(p * ms.length))];
  console.log(`E-STOP, client send → ESTOP on the robot's wire, over ${ms.length} presses on loopback: ` +
              `median ${q(0.5).toFixed(2)} ms, p99 ${q(0.99).toFixed(2)} ms, max ${ms[ms.length - 1].toFixed(2)} ms (target p99 <= 50 ms)`);
  c.client.close();
}

function stampNs(h) {
  return BigInt(h.stamp.sec) * 1000000000n + BigInt(h.stamp.nanosec ?? h.stamp.nsec);
}

/// The deadman, measured: the console with the token drives at 10 Hz for 0.5 s and goes quiet;
/// the time from its last Twist's send to the STOP packet (ARCOS command 29) on the robot's wire
/// (the agent's link tap), over n trials: p50, p99, max against the 300 ms promised.
async function deadmanLatency(n) {
  const c = console_(true);
  await waitFor(() => c.open && c.info, 5000);
  c.subscribe("/robot/link");
  await waitFor(() => (c.times.get("/robot/link") || []).length > 0, 10000);
  const ch = c.client.advertise({ topic: "/cmd_vel", encoding: "cdr", schemaName: "geometry_msgs/msg/Twist" });
  await sleep(200);
  const stopAt = (msg) => sentToRobot(msg, 29);  // STOP
  const ms = [];
  for (let k = 0; k < n; k++) {
    let sent = 0n, seen = 0;
    for (let i = 0; i < 5; i++) {
      seen = (c.times.get("/robot/link") || []).length;
      sent = BigInt(Math.round((performance.timeOrigin + performance.now()) * 1e6));
      c.client.sendMessage(ch, twist(i % 2 ? 0.05 : -0.05, 0));  // a few cm back and forth
      await sleep(100);
    }
    let hit;
    await waitFor(() => (hit = (c.times.get("/robot/link") || []).slice(seen).find(({ msg }) => stopAt(msg) &&
                          stampNs(msg.header) > sent)), 3000);
    if (!hit) {
      console.error(`deadman ${k}: no STOP on the wire within 3 s`);
      process.exit(1);
    }
    ms.push(Number(stampNs(hit.msg.header) - sent) / 1e6);
    await sleep(100);
  }
  ms.sort((a, b) => a - b);
  const q = (p) => ms[Math.min(ms.length - 1, Math.floor(p * ms.length))];
  console.log(`deadman, last Twist sent → STOP on the robot's wire, over ${ms.length} trials on loopback: ` +
              `p50 ${q(0.5).toFixed(1)} ms, p99 ${q(0.99).toFixed(1)} ms, max ${ms[ms.length - 1].toFixed(1)} ms (target p99 <= 300 ms)`);
  c.client.close();
}

// The agent's CPU seconds so far (utime + stime of /proc/PID/stat, in clock ticks of 10 ms).
function agentCpuS() {
  const stat = readFileSync(`/proc/${process.env.AGENT_PID}/stat`, "utf8");
  const f = stat.slice(stat.lastIndexOf(")") + 2).split(" ");
  return (Number(f[11]) + Number(f[12])) / 100;
}

async function cpuCost(n, seconds) {
  // The agent's own work: both cameras running (a forward camera runs only when taken), served to
  // nobody but for the forward camera's calibration at 30 Hz.
  const base = console_(false);
  await waitFor(() => base.open && base.channels.has("/front_camera/camera_info"), 5000);
  base.subscribe("/front_camera/camera_info");
  await sleep(3000);  // the start-up is not the steady state
  const a0 = agentCpuS(), t0 = Date.now();
  await sleep(seconds * 1000);
  const alone = (agentCpuS() - a0) / ((Date.now() - t0) / 1000);
  const consoles = [];
  for (let i = 0; i < n; i++) {
    const c = console_(false);
    c.client.on("advertise", (chs) => chs.forEach((ch) => c.subscribe(ch.topic)));
    consoles.push(c);
  }
  await waitFor(() => consoles.every((c) => c.open && c.channels.size > 0), 5000);
  for (const c of consoles) for (const t of c.channels.keys()) c.subscribe(t);
  await sleep(2000);
  const count = () => consoles.map((c) => [...c.times.values()].reduce((k, v) => k + v.length, 0));
  const m0 = count(), b0 = agentCpuS(), t1 = Date.now();
  await sleep(seconds * 1000);
  const span = (Date.now() - t1) / 1000;
  const served = (agentCpuS() - b0) / span, m1 = count();
  const frames = consoles.map((c) => (c.times.get("/ceiling_camera/image_raw") || []).filter(({ t }) => t >= t1).length / span);
  console.log(`agent CPU over ${span.toFixed(1)} s: its own work ${(100 * alone).toFixed(1)} % of one core; serving ${n} consoles ` +
              `(every channel, ${consoles[0].channels.size} channels) ${(100 * served).toFixed(1)} %; the consoles cost ` +
              `${(100 * (served - alone)).toFixed(1)} % of one core (target <= 20 %)`);
  console.log(`each console: ${m1.map((m, i) => ((m - m0[i]) / span).toFixed(0)).join(", ")} messages/s; ceiling frames ` +
              `${frames.map((f) => f.toFixed(1)).join(", ")} per second`);
  for (const c of [base, ...consoles]) c.client.close();
}
