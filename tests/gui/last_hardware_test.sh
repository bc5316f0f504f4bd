#!/bin/sh
# Remembered hardware is offered, not applied (issue 27): after a run that names a robot port, a
# plain `waymark` starts on the simulator and says what `--last` would use; `--last` uses it;
# `--last` with nothing remembered is refused with status 2. Offscreen, each run for a second of
# --measure (its JSON says whether it ran on the simulator). Usage: last_hardware_test.sh WAYMARK
set -u
waymark=$1
config=$(mktemp -d)
trap 'rm -rf "$config"' EXIT
export XDG_CONFIG_HOME="$config" XDG_DATA_HOME="$config/data" QT_QPA_PLATFORM=offscreen
fail() { echo "FAIL: $*"; exit 1; }

out=$("$waymark" --last --measure 1 2>&1); rc=$?
echo "--last, nothing remembered: rc=$rc: $out"
[ $rc -eq 2 ] || fail "--last with nothing remembered: rc $rc, not 2"
echo "$out" | grep -q "no hardware is remembered" || fail "--last did not say why"

port="$config/no-such-robot"
out=$("$waymark" --robot "$port" --measure 1 2>/dev/null); rc=$?
echo "--robot $port: rc=$rc: $out"
echo "$out" | grep -q '"simulator": false' || fail "--robot did not run on the hardware"

err=$("$waymark" --measure 1 2>&1 >"$config/plain.json"); rc=$?
echo "plain: rc=$rc: $(cat "$config/plain.json") / $err"
grep -q '"simulator": true' "$config/plain.json" || fail "plain waymark did not start the simulator"
echo "$err" | grep -q "robot $port) is remembered: waymark --last starts on it" ||
  fail "plain waymark did not offer the remembered hardware"

out=$("$waymark" --last --measure 1 2>/dev/null); rc=$?
echo "--last: rc=$rc: $out"
echo "$out" | grep -q '"simulator": false' || fail "--last did not start on the remembered hardware"

"$waymark" --forget-hardware --measure 1 >/dev/null 2>&1
"$waymark" --last --measure 1 >/dev/null 2>&1; rc=$?
[ $rc -eq 2 ] || fail "--last after --forget-hardware: rc $rc, not 2"
echo "ok"
