// waymark-agent attacked as an untrusted network would attack it, with a raw WebSocket client (the
// `ws` package, not our code), while a second client (the Foxglove protocol's reference client)
// watches the robot throughout and must go on being served.
//
//   node hostile_client.mjs URL TOKEN    (AGENT_PID: the agent's process, for its RSS)
//
// 1. Amplification: 30,000 getParameters from a client without the token that never reads.
//    Its replies are bounded (the agent's --reply-bytes): RSS grows by at most 20 MB, and comes
//    back once the client is gone.
// 2. Channel flood: 200,000 client channels advertised; past the cap they are refused, and RSS
//    stays bounded and comes back.
// 3. Twists out of range, not finite, or with bytes after them are refused with a status, and the
//    robot does not move; a Twist within bounds drives it.
// 4. Against TLS (TLS_CA, TLS_WRONG_CA set: the URL is wss://): the right CA attaches, a client
//    that trusts another CA is refused at the handshake.
import { readFileSync } from "node:fs";
import WebSocket from "ws";
import { check, failures, sleep, twist, waitFor } from "./checks.mjs";
import wsProtocol from "@foxglove/ws-protocol";
import { parse } from "@foxglove/rosmsg";
import { MessageReader } from "@foxglove/rosmsg2-serialization";

const { FoxgloveClient } = wsProtocol;
const [url, token] = process.argv.slice(2);
const subprotocol = FoxgloveClient.SUPPORTED_SUBPROTOCOL;
const tlsCa = process.env.TLS_CA ? readFileSync(process.env.TLS_CA) : undefined;
const rssMB = () => Number(/VmRSS:\s+(\d+)/.exec(readFileSync(`/proc/${process.env.AGENT_PID}/status`, "utf8"))[1]) / 1024;

function open(withToken, ca = tlsCa) {
  const ws = new WebSocket(withToken ? `${url}/?token=${token}` : url, [subprotocol], ca ? { ca } : {});
  const c = { ws, texts: [], opened: false, closed: false, error: null };
  ws.on("open", () => (c.opened = true));
  ws.on("close", () => (c.closed = true));
  ws.on("error", (e) => (c.error = e));
  ws.on("message", (data, binary) => {
    if (!binary) c.texts.push(JSON.parse(data.toString()));
  });
  return c;
}

// The watcher: the reference client, subscribed to /odom, counting what it gets.
const watcherWs = new WebSocket(url, [subprotocol], tlsCa ? { ca: tlsCa } : {});
const watcher = new FoxgloveClient({ ws: watcherWs });
let odomCount = 0, odomV = 0, odomReader = null, odomSub = -1;
watcher.on("advertise", (chs) => {
  for (const ch of chs)
    if (ch.topic === "/odom" && odomSub < 0) {
      odomReader = new MessageReader(parse(ch.schema, { ros2: true }));
      odomSub = watcher.subscribe(ch.id);
    }
});
watcher.on("message", ({ subscriptionId, data }) => {
  if (subscriptionId !== odomSub) return;
  const m = odomReader.readMessage(new Uint8Array(data.buffer, data.byteOffset, data.byteLength));
  odomCount++;
  odomV = m.twist.twist.linear.x;
});
check(await waitFor(() => odomCount > 5, 15000), `the watcher is served (/odom: ${odomCount} messages)`);
/// True when the watcher got more /odom while `during` ran.
async function stillServed(during) {
  const n0 = odomCount;
  await during();
  return waitFor(() => odomCount > n0 + 3, 5000);
}
/// Waits until the agent's RSS is back within `slackMB` of `baseMB`; the seconds it took, or -1.
async function rssBack(baseMB, slackMB, guardS) {
  const t0 = Date.now();
  const ok = await waitFor(() => rssMB() <= baseMB + slackMB, guardS * 1000);
  return ok ? (Date.now() - t0) / 1000 : -1;
}

// Over TLS the attack on the queues is the same as over TCP: the TLS run checks the control path
// and the certificates only.
const floods = !process.env.TLS_WRONG_CA;

// --- 1. Amplification: requests whose replies are never read ---
if (floods) {
  const flood = open(false);
  await waitFor(() => flood.opened, 5000);
  await sleep(500);
  const rss0 = rssMB();
  let peak = rss0;
  flood.ws._socket.pause();  // it never reads again
  const req = JSON.stringify({ op: "getParameters", parameterNames: [], id: "a" });
  const served = await stillServed(async () => {
    for (let i = 0; i < 30000; i++) flood.ws.send(req);
    // Until every request has left this side, and a while after, for the agent to read them.
    const end = Date.now() + 20000;
    while (Date.now() < end && flood.ws.bufferedAmount > 0) {
      peak = Math.max(peak, rssMB());
      await sleep(50);
    }
    // Past the agent's over-budget time (5 s), so that it has read every request it will.
    for (let i = 0; i < 160; i++) {
      peak = Math.max(peak, rssMB());
      await sleep(50);
    }
  });
  check(served, "the watcher is served during the flood");
  // It stayed over budget: the agent has disconnected it (seen once it reads again).
  flood.ws._socket.resume();
  check(await waitFor(() => flood.closed, 10000), "the agent disconnected the client that stayed over its budget");

  console.log(`amplification: RSS ${rss0.toFixed(1)} MB before, ${peak.toFixed(1)} MB at most during (+${(peak - rss0).toFixed(1)} MB)`);
  check(peak - rss0 <= 20, `30,000 getParameters never read: RSS grew ${(peak - rss0).toFixed(1)} MB (at most 20)`);
  flood.ws.terminate();
  const back = await rssBack(rss0, 5, 20);
  console.log(`amplification: RSS back within 5 MB of before ${back.toFixed(1)} s after the client closed (now ${rssMB().toFixed(1)} MB)`);
  check(back >= 0, "the flood's memory is returned after the client closes");
}

// --- 2. Channel flood ---
if (floods) {
  const flood = open(false);
  await waitFor(() => flood.opened, 5000);
  await sleep(300);
  const rss0 = rssMB();
  let peak = rss0;
  const served = await stillServed(async () => {
    for (let base = 0; base < 200000; base += 1000) {
      const channels = [];
      for (let k = 0; k < 1000; k++)
        channels.push({ id: base + k + 1, topic: `/flood/${base + k}`, encoding: "cdr", schemaName: "std_msgs/msg/String" });
      flood.ws.send(JSON.stringify({ op: "advertise", channels }));
      if (base % 20000 === 0) peak = Math.max(peak, rssMB());
      while (flood.ws.bufferedAmount > (1 << 20)) await sleep(5);
    }
    await waitFor(() => flood.ws.bufferedAmount === 0, 20000);
    for (let i = 0; i < 20; i++) {
      peak = Math.max(peak, rssMB());
      await sleep(50);
    }
  });
  check(served, "the watcher is served during the channel flood");
  const refusals = flood.texts.filter((t) => t.op === "status" && /at most \d+ channels/.test(t.message));
  check(refusals.length > 0, `advertising 200,000 channels is refused past the cap: "${refusals[0]?.message}"`);
  console.log(`channel flood: RSS ${rss0.toFixed(1)} MB before, ${peak.toFixed(1)} MB at most during (+${(peak - rss0).toFixed(1)} MB)`);
  check(peak - rss0 <= 20, `200,000 client channels: RSS grew ${(peak - rss0).toFixed(1)} MB (at most 20)`);
  flood.ws.terminate();
  const back = await rssBack(rss0, 5, 20);
  console.log(`channel flood: RSS back within 5 MB ${back.toFixed(1)} s after the client closed`);
  check(back >= 0, "the channels' memory is returned after the client closes");
}

// --- 3. Twists checked ---
{
  const driver = open(true);
  await waitFor(() => driver.opened, 5000);
  driver.ws.send(JSON.stringify({ op: "advertise", channels: [{ id: 7, topic: "/cmd_vel", encoding: "cdr", schemaName: "geometry_msgs/msg/Twist" }] }));
  await sleep(100);
  const sendCdr = (bytes) => {
    const m = new Uint8Array(5 + bytes.length);
    m[0] = 1;
    new DataView(m.buffer).setUint32(1, 7, true);
    m.set(bytes, 5);
    driver.ws.send(m);
  };
  const bad = [
    ["1e9 m/s", twist(1e9, 0)],
    ["-1e300 m/s", twist(-1e300, 0)],
    ["NaN m/s", twist(NaN, 0)],
    ["1e9 rad/s", twist(0, 1e9)],
  ];
  const withTrailing = new Uint8Array(twist(0.2, 0).length + 200);
  withTrailing.set(twist(0.2, 0));
  for (let i = 0; i < 200; i++) withTrailing[twist(0.2, 0).length + i] = (i * 37) & 255;
  bad.push(["a Twist and 200 bytes after it", withTrailing]);
  for (const [, bytes] of bad) sendCdr(bytes);
  const refused = () => driver.texts.filter((t) => t.op === "status" && /teleop refused/.test(t.message));
  check(await waitFor(() => refused().length >= bad.length, 5000),
        `every bad Twist is refused (${refused().length} of ${bad.length}): ${refused().map((t) => `"${t.message}"`).join("; ")}`);
  check(Math.abs(odomV) < 0.02, `the robot did not move for them (v ${odomV.toFixed(3)} m/s)`);
  // Within bounds, it drives (and the deadman stops it after).
  for (let i = 0; i < 20; i++) {
    sendCdr(twist(0.3, 0));
    await sleep(50);
  }
  check(await waitFor(() => odomV > 0.1, 3000), `a Twist within bounds drives it (v ${odomV.toFixed(3)} m/s)`);
  check(await waitFor(() => Math.abs(odomV) < 0.02, 5000), "and the deadman stops it");
  driver.ws.close();
}

// --- 4. TLS ---
if (process.env.TLS_WRONG_CA) {
  const right = open(false);
  check(await waitFor(() => right.opened || right.error, 5000) && right.opened, "wss://: a client trusting the agent's CA attaches");
  right.ws.close();
  const wrong = open(false, readFileSync(process.env.TLS_WRONG_CA));
  await waitFor(() => wrong.opened || wrong.error, 5000);
  check(!wrong.opened && wrong.error, `wss://: a client trusting another CA is refused (${wrong.error?.code ?? wrong.error?.message})`);
  const plain = open(false, null);
  await waitFor(() => plain.opened || plain.error || plain.closed, 5000);
  check(!plain.opened, "wss://: a client that trusts nothing given is refused too");
}

check(await stillServed(async () => {}), "the watcher is still served at the end");
watcher.close();
console.log(failures() ? `${failures()} checks failed` : "all checks passed");
process.exit(failures() ? 1 : 0);
