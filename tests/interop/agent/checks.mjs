// What the agent's interop clients share: a check that prints and counts, waiting for an event
// (never a fixed sleep where an event can be waited for), ROS 2's own Twist, and the finding of
// an ARCOS command in the robot's wire bytes (/robot/link).
import { parse } from "@foxglove/rosmsg";
import { MessageWriter } from "@foxglove/rosmsg2-serialization";

let failed = 0;
export function check(cond, what) {
  if (!cond) {
    failed++;
    console.error(`FAIL: ${what}`);
  } else {
    console.log(`ok   ${what}`);
  }
}
export const failures = () => failed;
export const sleep = (ms) => new Promise((r) => setTimeout(r, ms));
export async function waitFor(pred, ms) {
  const end = Date.now() + ms;
  while (Date.now() < end) {
    if (pred()) return true;
    await sleep(20);
  }
  return pred();
}

// geometry_msgs/msg/Twist as ROS 2 defines it, encoded by the reference CDR writer.
const twistDef =
  "geometry_msgs/Vector3 linear\ngeometry_msgs/Vector3 angular\n" +
  "================================================================================\n" +
  "MSG: geometry_msgs/Vector3\nfloat64 x\nfloat64 y\nfloat64 z\n";
const twistWriter = new MessageWriter(parse(twistDef, { ros2: true }));
export const twist = (v, w) => twistWriter.writeMessage({ linear: { x: v, y: 0, z: 0 }, angular: { x: 0, y: 0, z: w } });

/// True when a /robot/link message (waymark_msgs/LinkBytes) sent to the robot holds the ARCOS
/// command `cmd` with no argument (0xFA 0xFB, length 3, the command).
export function sentToRobot(msg, cmd) {
  if (msg.direction !== 1) return false;
  for (let i = 0; i + 3 < msg.data.length; i++)
    if (msg.data[i] === 0xfa && msg.data[i + 1] === 0xfb && msg.data[i + 2] === 3 && msg.data[i + 3] === cmd) return true;
  return false;
}
