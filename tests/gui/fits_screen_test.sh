#!/bin/sh
# The console fits the screens labs have (issue 27): on a fresh configuration at 1366x768,
# 1600x900 and 1920x1080, in live mode (the simulator), replay mode (a recording made here by
# waymark-cli) and remote mode (attached to a waymark-agent on the simulator), the main window
# lies inside the screen (so its status line is on it). Each run has its own Xvfb; the test waits
# for the window to be mapped, then for its geometry to settle inside the screen (it is fitted
# once shown). Usage: fits_screen_test.sh WAYMARK [WAYMARK_AGENT WAYMARK_CLI] (without the two,
# live mode only). SHOTS=DIR keeps a screenshot of each run there.
set -u
waymark=$1 agent=${2:-} cli=${3:-}
work=$(mktemp -d)
agent_pid=""
trap '[ -n "$agent_pid" ] && kill $agent_pid 2>/dev/null; rm -rf "$work"' EXIT
modes="live"
if [ -n "$agent" ] && [ -n "$cli" ]; then
  "$cli" record --duration 4 --out "$work/rec.mcap" >"$work/record.log" 2>&1 ||
    { echo "FAIL: waymark-cli record: $(tail -3 "$work/record.log")"; exit 1; }
  HOME="$work" "$agent" --listen 127.0.0.1:0 --record-dir "$work/agent-rec" >"$work/agent.log" 2>&1 &
  agent_pid=$!
  port=""
  for i in $(seq 1 300); do
    port=$(sed -n 's/.*serving ws:\/\/127\.0\.0\.1:\([0-9]*\).*/\1/p' "$work/agent.log" | head -1)
    [ -n "$port" ] && break
    sleep 0.1
  done
  [ -n "$port" ] || { echo "FAIL: the agent did not start: $(tail -3 "$work/agent.log")"; exit 1; }
  modes="live replay remote"
fi
fail=0
for mode in $modes; do
  case $mode in
    live) args="--measure 60" ;;
    replay) args="--replay $work/rec.mcap --measure 60" ;;
    remote) args="--agent ws://127.0.0.1:$port --measure 60" ;;
  esac
  for size in 1366x768 1600x900 1920x1080; do
    # xvfb-run -a can hand out a display whose server is not there (a race between servers
    # starting and stopping on a loaded machine): the console then cannot open it, which says
    # nothing of the console; that run is made again, up to three times.
    for attempt in 1 2 3; do
    config=$(mktemp -d)
    result=$(XDG_CONFIG_HOME=$config xvfb-run -a -s "-screen 0 ${size}x24" sh -c '
      waymark=$1 size=$2 shot=$3; shift 3
      log=$(mktemp); "$waymark" "$@" >"$log" 2>&1 & app=$!
      sw=${size%x*}; sh=${size#*x}; last=""
      for i in $(seq 1 600); do
        # The largest visible window named Waymark is the main one.
        for win in $(xdotool search --onlyvisible --name "^Waymark" 2>/dev/null); do
          geo=$(xdotool getwindowgeometry "$win" 2>/dev/null | sed -n "s/.*Geometry: //p")
          w=${geo%x*}; h=${geo#*x}
          [ -n "$geo" ] && [ "$w" -gt 300 ] && last=$geo
          if [ -n "$geo" ] && [ "$w" -gt 300 ] && [ "$w" -le "$sw" ] && [ "$h" -le "$sh" ]; then
            if [ -n "$shot" ]; then sleep 3; import -window root "$shot" 2>/dev/null; fi
            echo "fits $geo"; kill $app 2>/dev/null; rm -f "$log"; exit 0
          fi
        done
        sleep 0.1
      done
      state=$(kill -0 $app 2>/dev/null && echo "still running" || echo "exited")
      echo "does not fit: ${last:-no window} (the console $state: $(tail -2 "$log" | tr "\n" " "))"
      kill $app 2>/dev/null; rm -f "$log"; exit 1' sh "$waymark" "$size" \
      "${SHOTS:+$SHOTS/$mode-$size.png}" $args)
    rc=$?
    rm -rf "$config"
    case $result in *"cannot open the X display"*) [ $attempt -lt 3 ] && continue ;; esac
    break
    done
    echo "$mode $size: $result"
    [ $rc -eq 0 ] || fail=1
  done
done
exit $fail
