// What the agent's interop clients share: a check that prints and counts, and waiting for an
// event (never a fixed sleep where an event can be waited for).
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
