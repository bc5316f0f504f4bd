#!/usr/bin/env bash
# Starts waymark-sim on a pty and drives it with the independent Python ARCOS client.
set -u
sim=$1; probe=$2; model=${3:-}
link=$(mktemp -u /tmp/waymark-probe-XXXXXX)
"$sim" --robot-pty "$link" ${model:+--robot-model "$model"} > "$link.log" 2>&1 &
pid=$!
trap 'kill $pid 2>/dev/null; wait $pid 2>/dev/null; rm -f "$link.log"' EXIT
for _ in $(seq 50); do [ -e "$link" ] && break; sleep 0.1; done
[ -e "$link" ] || { echo "waymark-sim did not create $link"; cat "$link.log"; exit 1; }
python3 "$probe" "$link" $model
rc=$?
kill -INT $pid; wait $pid
[ -e "$link" ] && { echo "FAIL: waymark-sim left $link behind"; exit 1; }
exit $rc
