#!/bin/sh
# Every tool refuses a value it cannot read (issue 27): status 2, and a message that names the
# option, before anything starts. Usage: bad_values_test.sh WAYMARK WAYMARK_AGENT WAYMARK_SIM
set -u
waymark=$1 agent=$2 sim=$3
export QT_QPA_PLATFORM=offscreen XDG_CONFIG_HOME=$(mktemp -d)
trap 'rm -rf "$XDG_CONFIG_HOME"' EXIT
fail=0
check() {  # check OPTION TOOL ARGS...: TOOL ARGS exits 2 and names OPTION
  opt=$1; shift
  out=$(timeout 20 "$@" 2>&1 </dev/null); rc=$?
  if [ $rc -eq 2 ] && echo "$out" | grep -q -- "$opt"; then
    echo "ok: $(basename "$1") refuses $opt: $(echo "$out" | head -1)"
  else
    echo "FAIL: $* -> rc $rc: $out"; fail=1
  fi
}
check --fps "$waymark" --fps 30fps --measure 1
check --sim-speed "$waymark" --sim-speed fast --measure 1
check --ceiling-height-m "$waymark" --ceiling-height-m 2,45 --measure 1
check --record-min-free "$waymark" --record-min-free -5 --measure 1
check --measure "$waymark" --measure soon
check --soak "$waymark" --soak 0
check --baud "$waymark" --robot /dev/null --baud 96OO --measure 1
check --record-images "$waymark" --record-images gif --measure 1
check --mount "$waymark" --mount 1,2,3 --measure 1
check --laser-mount "$waymark" --laser-mount 0,0,0,0,0,0,0 --measure 1
check --agent "$waymark" --agent notaurl --measure 1
check bogus "$waymark" --bogus --measure 1
check stray "$waymark" stray --measure 1
check --fps "$agent" --fps 0
check --listen "$agent" --listen 127.0.0.1:99999
check --queue-bytes "$agent" --queue-bytes 12Q
check --nonsense "$agent" --nonsense
check --delay-ms "$sim" --delay-ms 5s
check --line-noise "$sim" --line-noise 2
check --robot-tcp "$sim" --robot-tcp 127.0.0.1:18301:1
check --world "$sim" --world
exit $fail
