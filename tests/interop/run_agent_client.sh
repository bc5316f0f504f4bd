#!/usr/bin/env bash
# waymark-agent on the simulator, on a free loopback port, driven by the Foxglove WebSocket
# protocol's reference client (tests/interop/agent/agent_client.mjs).
#   run_agent_client.sh WAYMARK_AGENT NPM_DIR SCRIPT [estop N | cpu N S]   (the benchmarks)
set -euo pipefail
agent=$1 npm_dir=$2 script=$3
shift 3
if [ ! -d "$npm_dir/node_modules/@foxglove/ws-protocol" ]; then
  echo "the Foxglove protocol's reference client is not installed in $npm_dir: run scripts/waymark-dev test (its set-up installs it)" >&2
  exit 1
fi
work=$(mktemp -d)
token=interop-$$-$RANDOM
"$agent" --listen 127.0.0.1:0 --token "$token" --record-dir "$work" > "$work/agent.out" 2> "$work/agent.err" &
pid=$!
trap 'kill $pid 2>/dev/null || true; wait $pid 2>/dev/null || true; rm -rf "$work"' EXIT
for _ in $(seq 100); do
  grep -q "serving ws://" "$work/agent.out" && break
  kill -0 $pid 2>/dev/null || { cat "$work/agent.err" >&2; exit 1; }
  sleep 0.1
done
url=$(grep -o "ws://[0-9.:]*" "$work/agent.out" | head -1)
[ -n "$url" ] || { echo "the agent did not say where it serves" >&2; cat "$work/agent.out" "$work/agent.err" >&2; exit 1; }
cp "$script" "$npm_dir/agent_client.mjs"
rc=0
AGENT_PID=$pid node "$npm_dir/agent_client.mjs" "$url" "$token" "$@" || rc=$?
kill -TERM $pid
wait $pid || { echo "the agent did not stop cleanly" >&2; rc=1; }
cat "$work/agent.out"
# The recording /record/start made on the agent, read by the reference MCAP reader: /tf_static
# and camera_info first, REP 117, and rosbag2's whole QoS profile on every channel.
if [ $# -eq 0 ] && [ $rc -eq 0 ]; then
  here=$(dirname "$0")
  cp "$here/mcap/read_recording.mjs" "$npm_dir/read_recording.mjs"
  node "$npm_dir/read_recording.mjs" live "$work"/*.mcap || rc=1
  node "$npm_dir/read_recording.mjs" qos "$work"/*.mcap | python3 "$here/mcap/check_qos.py" || rc=1
fi
exit $rc
