#!/usr/bin/env bash
# The console's fleet view against two VDA 5050 vehicles written apart from ours: a mosquitto
# broker on a free port, tests/interop/vda5050/fake_fleet.py on it (it checks what the console
# sends), then the console's test (offscreen). Both must pass.
#   run_fleet_console.sh TEST_BINARY FAKE_FLEET SCHEMA_DIR
set -euo pipefail
test_bin=$1 fake=$2 schemas=$3
command -v mosquitto >/dev/null || [ -x /usr/sbin/mosquitto ] || {
  echo "mosquitto is not installed (scripts/packages.txt installs it)" >&2; exit 1; }
work=$(mktemp -d)
broker= fleet=
trap '[ -n "$fleet" ] && kill $fleet 2>/dev/null; [ -n "$broker" ] && kill $broker 2>/dev/null; wait 2>/dev/null; rm -rf "$work"' EXIT
port=$(/usr/bin/python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
printf 'listener %s 127.0.0.1\nallow_anonymous true\npersistence false\n' "$port" > "$work/mosquitto.conf"
/usr/sbin/mosquitto -c "$work/mosquitto.conf" > "$work/broker.log" 2>&1 &
broker=$!
for _ in $(seq 100); do
  /usr/bin/python3 -c "import socket; socket.create_connection(('127.0.0.1', $port), 1)" 2>/dev/null && break
  sleep 0.1
done
/usr/bin/python3 "$fake" "$port" "$schemas" > "$work/fleet.log" 2>&1 &
fleet=$!
for _ in $(seq 100); do grep -q "2 vehicles" "$work/fleet.log" && break; sleep 0.1; done
rc=0
MQTT_URL="mqtt://127.0.0.1:$port" QT_QPA_PLATFORM=offscreen WAYMARK_MAP_VIEW=painter "$test_bin" || rc=$?
kill -TERM $fleet
wait $fleet || { echo "FAIL: the fake vehicles found what the console sent against the standard" >&2; rc=1; }
fleet=
cat "$work/fleet.log"
exit $rc
