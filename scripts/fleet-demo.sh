#!/usr/bin/env bash
# Several robots on one map: N waymark-agents on the simulator (each its own robot, started at its
# own place in the default world), one console attached to all of them. Every robot is also a
# VDA 5050 vehicle (uagv/v2/waymark/wm-0I/…) on a mosquitto broker this script starts on a free
# port, for a master control to task, and which the console watches (--fleet). The console runs for SECONDS under Xvfb, measuring its frame
# rate (--measure), with a screenshot of the shared map at the end.
#   scripts/fleet-demo.sh BUILD_DIR [N=4] [SECONDS=30] [OUT=fleet] [AGENT_FPS=30]
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=$1 n=${2:-4} seconds=${3:-30} out=${4:-fleet} fps=${5:-30}
mkdir -p "$out"
out=$(cd "$out" && pwd)
pids=()
trap 'for p in "${pids[@]}"; do kill $p 2>/dev/null || true; done; wait 2>/dev/null || true' EXIT
# Start poses inside the default world's room, clear of its obstacles.
starts=("1.0 1.0 0" "5.5 1.0 90" "5.5 3.2 180" "1.0 3.2 -90" "3.0 1.0 45" "3.0 3.4 -45")
urls=()
# The broker: mosquitto on a free loopback port.
broker_port=$(python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
printf 'listener %s 127.0.0.1\nallow_anonymous true\npersistence false\n' "$broker_port" > "$out/mosquitto.conf"
/usr/sbin/mosquitto -c "$out/mosquitto.conf" > "$out/mosquitto.log" 2>&1 &
pids+=($!)
for i in $(seq 0 $((n - 1))); do
  read -r x y yaw <<< "${starts[$((i % ${#starts[@]}))]}"
  world="$out/world$i.yaml"
  # The default world with this robot's start.
  awk -v x="$x" -v y="$y" -v yaw="$yaw" '
    /^robot:/ {robot=1; print; next}
    robot && /^  x:/ {print "  x: " x; next}
    robot && /^  y:/ {print "  y: " y; next}
    robot && /^  yaw_deg:/ {print "  yaw_deg: " yaw; robot=0; next}
    {print}' "$here/resources/worlds/default.yaml" |
    sed "s#\.\./calibration/#$here/resources/calibration/#g" > "$world"  # its files beside the original
  "$build/app/waymark-agent" --listen 127.0.0.1:0 --token fleet --world "$world" --fps "$fps" \
    --vda5050 "mqtt://127.0.0.1:$broker_port" --serial-number "wm-0$i" --map-id default > "$out/agent$i.log" 2>&1 &
  pids+=($!)
done
for i in $(seq 0 $((n - 1))); do
  for _ in $(seq 100); do grep -q "serving ws://" "$out/agent$i.log" && break; sleep 0.1; done
  grep -q "serving ws://" "$out/agent$i.log" || { echo "agent $i did not start:" >&2; cat "$out/agent$i.log" >&2; exit 1; }
  urls+=(--agent "$(grep -o 'ws://[0-9.:]*' "$out/agent$i.log" | head -1)")
done
echo "VDA 5050: $n vehicles on mqtt://127.0.0.1:$broker_port (uagv/v2/waymark/wm-00 … wm-0$((n - 1)), map default)"
export XDG_CONFIG_HOME="$out/xdg"
xvfb-run -a -s "-screen 0 1600x1000x24" bash -c "
  '$build/app/waymark' ${urls[*]} --token fleet --fleet mqtt://127.0.0.1:$broker_port --measure $seconds > '$out/measure.json' 2> '$out/console.log' &
  console=\$!
  sleep $((seconds - 2))
  import -window root '$out/fleet.png'
  wait \$console"
cat "$out/measure.json"
echo "screenshot: $out/fleet.png"
