#!/usr/bin/env bash
# Starts waymark-sim in the probe's room with its laser on a pty and reads it with the
# independent Python SCIP 2.0 client.
set -u
sim=$1; probe=$2; world=$3
dir=$(mktemp -d /tmp/waymark-scip-probe-XXXXXX)
link=$dir/laser
"$sim" --world "$world" --laser-pty "$link" > "$dir/sim.log" 2>&1 &
pid=$!
trap 'kill $pid 2>/dev/null; wait $pid 2>/dev/null; rm -rf "$dir"' EXIT
for _ in $(seq 50); do [ -e "$link" ] && break; sleep 0.1; done
[ -e "$link" ] || { echo "waymark-sim did not create $link"; cat "$dir/sim.log"; exit 1; }
python3 "$probe" "$link"
