#!/usr/bin/env bash
# waymark-cli record / info / replay --bench: a session recorded with the paper's settings and
# replayed under today's defaults gains codes; replayed with the settings it was recorded with, it
# reproduces the recording exactly (the same pixels, the same codes); damage is reported.
set -u
cli=$1
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
field() { python3 -c "import json,sys; print(json.loads(sys.argv[1])[sys.argv[2]])" "$1" "$2"; }
"$cli" record --duration 3 --fps 15 --paper --out "$tmp/paper.mcap" >/dev/null || fail "record --paper"
"$cli" record --duration 3 --fps 15 --out "$tmp/today.mcap" >/dev/null || fail "record"
"$cli" info "$tmp/paper.mcap" > "$tmp/info" || fail "info on a whole file: $(cat "$tmp/info")"
grep -q "/ceiling_camera/codes .*waymark_msgs/msg/DecodedCodes" "$tmp/info" || fail "info lists the codes: $(cat "$tmp/info")"
# The same settings: nothing gained, nothing lost, every frame read.
out=$("$cli" replay "$tmp/today.mcap" --bench --json) || fail "replay with the recorded settings: $out"
[ "$(field "$out" gained)" = 0 ] && [ "$(field "$out" lost)" = 0 ] || fail "same settings changed the codes: $out"
[ "$(field "$out" codes_then)" = "$(field "$out" codes_now)" ] || fail "codes then/now: $out"
[ "$(field "$out" frames)" -ge 40 ] || fail "frames replayed: $out"
[ "$(field "$out" codes_now)" -gt 0 ] || fail "today's defaults decode the ceiling: $out"
[ "$(field "$out" undecodable_messages)" = 0 ] || fail "undecodable messages: $out"
[ "$(field "$out" disagreement_cm_mean)" = 0 ] || fail "the same pose: $out"
# The paper's settings then, today's now: codes gained; and the other way round: codes lost.
out=$("$cli" replay "$tmp/paper.mcap" --bench --json) || fail "replay: $out"
[ "$(field "$out" settings_then)" = paper ] || fail "settings then: $out"
[ "$(field "$out" gained)" -gt 0 ] || fail "no gain over the paper's settings: $out"
out=$("$cli" replay "$tmp/today.mcap" --bench --paper --json) || fail "replay --paper: $out"
[ "$(field "$out" lost)" -gt 0 ] || fail "the paper's settings lose codes: $out"
# The wall mission's route: its events and commands are recorded with the frames.
"$cli" record --route mission --duration 6 --fps 10 --out "$tmp/mission.mcap" > "$tmp/m" || fail "record --route mission: $(cat "$tmp/m")"
grep -q "wall-mission trial" "$tmp/m" || fail "record --route mission says what it did: $(cat "$tmp/m")"
"$cli" info "$tmp/mission.mcap" > "$tmp/info" || fail "info on a mission recording"
grep -q "/mission/events .*waymark_msgs/msg/MissionEvent" "$tmp/info" || fail "mission events recorded: $(cat "$tmp/info")"
grep -q "/operator/commands .*waymark_msgs/msg/OperatorCommand" "$tmp/info" || fail "mission commands recorded: $(cat "$tmp/info")"
grep -q "/front_camera/image_raw" "$tmp/info" || fail "the forward camera recorded: $(cat "$tmp/info")"
"$cli" record --route circle --duration 1 --out "$tmp/x.mcap" 2>/dev/null; [ $? -eq 2 ] || fail "an unknown route is a usage error"
# A flipped byte in the middle: info and replay say so, and exit 1.
size=$(stat -c %s "$tmp/today.mcap")
python3 - "$tmp/today.mcap" $((size / 2)) <<'PY'
import sys
p, off = sys.argv[1], int(sys.argv[2])
with open(p, "r+b") as f:
    f.seek(off); b = f.read(1); f.seek(off); f.write(bytes([b[0] ^ 0x40]))
PY
"$cli" info --verify "$tmp/today.mcap" > "$tmp/info2"; [ $? -eq 1 ] || fail "info --verify on a damaged file exits 1"
grep -q "problem: .*chunk at byte" "$tmp/info2" || fail "info names the damaged chunk: $(cat "$tmp/info2")"
"$cli" replay "$tmp/today.mcap" --bench --json > "$tmp/r" 2> "$tmp/e"; [ $? -eq 1 ] || fail "replay of a damaged file exits 1"
grep -q "chunk at byte" "$tmp/e" || fail "replay names the damaged chunk: $(cat "$tmp/e")"
# Usage errors.
"$cli" record --compression rar --out "$tmp/x.mcap" >/dev/null 2>&1; [ $? -eq 2 ] || fail "bad compression is a usage error"
"$cli" info "$tmp/none.mcap" >/dev/null 2>&1; [ $? -eq 1 ] || fail "a missing file fails"
echo "notmcap" > "$tmp/t.mcap"; "$cli" info "$tmp/t.mcap" 2>&1 | grep -q "not an MCAP file" || fail "not an MCAP file"
echo "1 passed, 0 failed"
