#!/usr/bin/env bash
# waymark-agent on the simulator, on a free loopback port, driven by a client that is not ours:
# the Foxglove WebSocket protocol's reference client (agent_client.mjs) or a raw WebSocket attacker
# (hostile_client.mjs).
#   run_agent_client.sh [--tls] WAYMARK_AGENT NPM_DIR SCRIPT [ARGS…]   (ARGS: the script's, e.g. the
#                                                                      benchmarks `estop N`, `cpu N S`,
#                                                                      `deadman N`)
# --tls: the agent serves wss:// with a certificate made here by a CA of the test's own; the script
# gets TLS_CA (that CA) and TLS_WRONG_CA (another one). The token goes in a file (mode 0600),
# never on a command line, and the agent must never print it.
set -euo pipefail
tls=0
if [ "${1:-}" = --tls ]; then tls=1; shift; fi
agent=$1 npm_dir=$2 script=$3
shift 3
if [ ! -d "$npm_dir/node_modules/@foxglove/ws-protocol" ]; then
  echo "the Foxglove protocol's reference client is not installed in $npm_dir: run scripts/waymark-dev test (its set-up installs it)" >&2
  exit 1
fi
work=$(mktemp -d)
pid=
trap '[ -n "$pid" ] && { kill $pid 2>/dev/null || true; wait $pid 2>/dev/null || true; }; rm -rf "$work"' EXIT
token=interop-$$-$RANDOM-$RANDOM
(umask 077; echo "$token" > "$work/token")
args=(--listen 127.0.0.1:0 --token-file "$work/token" --record-dir "$work/recordings")
scheme=ws
if [ $tls = 1 ]; then
  # A CA, a server certificate for 127.0.0.1 signed by it, and a second CA that signed nothing.
  for ca in ca wrong-ca; do
    openssl req -x509 -newkey rsa:2048 -nodes -days 2 -subj "/CN=waymark test $ca" \
      -keyout "$work/$ca.key" -out "$work/$ca.pem" 2>/dev/null
  done
  openssl req -newkey rsa:2048 -nodes -subj "/CN=127.0.0.1" -keyout "$work/agent.key" -out "$work/agent.csr" 2>/dev/null
  printf 'subjectAltName=IP:127.0.0.1\n' > "$work/ext.cnf"
  openssl x509 -req -in "$work/agent.csr" -CA "$work/ca.pem" -CAkey "$work/ca.key" -CAcreateserial -days 2 \
    -extfile "$work/ext.cnf" -out "$work/agent.pem" 2>/dev/null
  args+=(--tls-cert "$work/agent.pem" --tls-key "$work/agent.key")
  export TLS_CA="$work/ca.pem" TLS_WRONG_CA="$work/wrong-ca.pem"
  scheme=wss
fi
"$agent" "${args[@]}" > "$work/agent.out" 2> "$work/agent.err" &
pid=$!
for _ in $(seq 300); do
  grep -q "serving $scheme://" "$work/agent.out" && break
  kill -0 $pid 2>/dev/null || { cat "$work/agent.err" >&2; exit 1; }
  sleep 0.1
done
url=$(grep -o "$scheme://[0-9.:]*" "$work/agent.out" | head -1)
[ -n "$url" ] || { echo "the agent did not say where it serves" >&2; cat "$work/agent.out" "$work/agent.err" >&2; exit 1; }
name=$(basename "$script")
cp "$script" "$(dirname "$script")/checks.mjs" "$npm_dir/"
rc=0
AGENT_PID=$pid node "$npm_dir/$name" "$url" "$token" "$@" || rc=$?
kill -TERM $pid
wait $pid || { echo "the agent did not stop cleanly" >&2; rc=1; }
pid=
cat "$work/agent.out"
# The token is a secret: it is in no line the agent wrote (what the journal would keep).
if grep -qF "$token" "$work/agent.out" "$work/agent.err"; then
  echo "FAIL: the agent printed its token" >&2
  rc=1
else
  echo "ok   the token is in none of the agent's output"
fi
# The recording /record/start made on the agent, read by the reference MCAP reader: /tf_static
# and camera_info first, REP 117, and rosbag2's whole QoS profile on every channel.
if [ "$name" = agent_client.mjs ] && [ $# -eq 0 ] && [ $rc -eq 0 ]; then
  here=$(dirname "$0")
  cp "$here/mcap/read_recording.mjs" "$npm_dir/read_recording.mjs"
  node "$npm_dir/read_recording.mjs" live "$work"/recordings/*.mcap || rc=1
  node "$npm_dir/read_recording.mjs" qos "$work"/recordings/*.mcap | python3 "$here/mcap/check_qos.py" || rc=1
fi
exit $rc
