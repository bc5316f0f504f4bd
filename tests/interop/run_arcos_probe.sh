#!/usr/bin/env bash
# Starts waymark-sim on a pty and drives it with the independent Python ARCOS client.
# usage: run_arcos_probe.sh SIM PROBE [MODEL] [CHECKS] [SIM ARGS...]
# MODEL may be "" (the simulator's default robot); CHECKS is the probe's --checks list.
set -u
sim=$1; probe=$2; model=${3:-}; checks=${4:-basic}
shift $(( $# < 4 ? $# : 4 ))
link=$(mktemp -u /tmp/waymark-probe-XXXXXX)
"$sim" --robot-pty "$link" ${model:+--robot-model "$model"} "$@" > "$link.log" 2>&1 &
pid=$!
trap 'kill $pid 2>/dev/null; wait $pid 2>/dev/null; rm -f "$link.log"' EXIT
for _ in $(seq 100); do [ -e "$link" ] && break; sleep 0.1; done
[ -e "$link" ] || { echo "waymark-sim did not create $link"; cat "$link.log"; exit 1; }
grep -h "fault seed" "$link.log"
python3 "$probe" "$link" $model --checks "$checks"
rc=$?
kill -INT $pid; wait $pid
[ -e "$link" ] && { echo "FAIL: waymark-sim left $link behind"; exit 1; }
# The wander must never touch anything: the simulator's own count, printed at exit.
if [[ ",$checks," == *",wander,"* ]]; then
  contacts=$(sed -n 's/.*contacts: \([0-9]*\).*/\1/p' "$link.log")
  echo "contacts (simulator truth): ${contacts:-unknown}"
  [ "$contacts" = 0 ] || { echo "FAIL: the robot touched something"; exit 1; }
fi
exit $rc
