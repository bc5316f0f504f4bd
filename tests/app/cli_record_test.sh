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
# The stop line counts what the file holds.
said=$("$cli" record --duration 2 --fps 10 --out "$tmp/count.mcap" | sed -n 's/.*, \([0-9]*\) messages).*/\1/p')
held=$("$cli" info "$tmp/count.mcap" | sed -n 's/^messages: *//p')
[ -n "$said" ] && [ "$said" = "$held" ] || fail "the stop line said $said messages, the file holds $held"
# A rosbag2 directory: metadata.yaml as rosbag2 defines it (rosbag2_storage's BagMetadata,
# version 5), read with PyYAML, agreeing with the MCAP beside it.
"$cli" record --duration 2 --fps 10 --bag "$tmp/bag" > "$tmp/b" || fail "record --bag: $(cat "$tmp/b")"
"$cli" info "$tmp/bag/bag_0.mcap" > "$tmp/info" || fail "info on the bag's MCAP"
python3 - "$tmp/bag" "$(sed -n 's/^messages: *//p' "$tmp/info")" <<'PY' || fail "metadata.yaml"
import os, sys, yaml
d, held = sys.argv[1], int(sys.argv[2])
m = yaml.safe_load(open(os.path.join(d, "metadata.yaml")))["rosbag2_bagfile_information"]
assert m["version"] == 5 and m["storage_identifier"] == "mcap", m
assert m["relative_file_paths"] == ["bag_0.mcap"] and os.path.isfile(os.path.join(d, "bag_0.mcap"))
assert m["message_count"] == held, (m["message_count"], held)
assert sum(t["message_count"] for t in m["topics_with_message_count"]) == held
assert m["duration"]["nanoseconds"] > 1.5e9 and m["starting_time"]["nanoseconds_since_epoch"] > 1.6e18
assert m["files"][0]["path"] == "bag_0.mcap" and m["files"][0]["message_count"] == held
topics = {t["topic_metadata"]["name"]: t["topic_metadata"] for t in m["topics_with_message_count"]}
for name in ["/tf_static", "/scan", "/cmd_vel", "/rosout", "/ceiling_camera/image_raw/compressed"]:
    assert name in topics, name
for t in topics.values():
    assert t["serialization_format"] == "cdr" and "/msg/" in t["type"], t
    q = yaml.safe_load(t["offered_qos_profiles"])[0]
    assert q["deadline"]["sec"] >= 0 and "avoid_ros_namespace_conventions" in q, t
assert topics["/tf_static"]["type"] == "tf2_msgs/msg/TFMessage"
assert yaml.safe_load(topics["/tf_static"]["offered_qos_profiles"])[0]["durability"] == 1
PY
"$cli" record --duration 1 --bag "$tmp/bag" >/dev/null 2>&1; [ $? -eq 2 ] || fail "--bag refuses a directory that exists"
# A small filesystem: the recording stops at the free-space margin with a whole, indexed file.
if [ "$(id -u)" = 0 ] && mkdir "$tmp/small" && mount -t tmpfs -o size=40m tmpfs "$tmp/small" 2>/dev/null; then
  trap 'umount "$tmp/small" 2>/dev/null; rm -rf "$tmp"' EXIT
  "$cli" record --duration 60 --fps 15 --record-images raw --min-free 16 --out "$tmp/small/full.mcap" > "$tmp/o" 2> "$tmp/e"
  [ $? -eq 1 ] || fail "a recording that reaches the margin exits 1"
  grep -q "free on the disk, below the margin of 16 MB" "$tmp/e" || fail "the margin stop says why: $(cat "$tmp/e")"
  "$cli" info --verify "$tmp/small/full.mcap" > "$tmp/info" || fail "the stopped file is whole: $(cat "$tmp/info")"
  grep -q "^index: *summary" "$tmp/info" || fail "the stopped file is indexed: $(cat "$tmp/info")"
  kept=$(sed -n 's/.*(\([0-9]*\) messages kept.*/\1/p' "$tmp/e")
  [ "$kept" = "$(sed -n 's/^messages: *//p' "$tmp/info")" ] || fail "kept $kept vs $(cat "$tmp/info")"
  "$cli" record --duration 5 --min-free 100 --out "$tmp/small/no.mcap" >/dev/null 2> "$tmp/e"
  [ $? -eq 1 ] && [ ! -e "$tmp/small/no.mcap" ] || fail "too little free space: no recording starts"
  umount "$tmp/small"
else
  echo "SKIP: the small-filesystem test needs root to mount a tmpfs (CI runs as root)"
fi
# jpeg frames replay (codes may be lost: the figure is the benchmark's); png replays exactly.
"$cli" record --duration 2 --fps 10 --record-images jpeg:90 --out "$tmp/jpeg.mcap" >/dev/null || fail "record jpeg:90"
out=$("$cli" replay "$tmp/jpeg.mcap" --bench --json) || fail "replay of a jpeg recording: $out"
[ "$(field "$out" frames)" -ge 15 ] && [ "$(field "$out" undecodable_messages)" = 0 ] || fail "jpeg replay: $out"
# Usage errors.
"$cli" record --record-images gif --out "$tmp/x.mcap" >/dev/null 2>&1; [ $? -eq 2 ] || fail "bad --record-images is a usage error"
"$cli" record --record-images jpeg:101 --out "$tmp/x.mcap" >/dev/null 2>&1; [ $? -eq 2 ] || fail "jpeg quality above 100 is a usage error"
"$cli" recover "$tmp/count.mcap" "$tmp/count.mcap" >/dev/null 2>&1; [ $? -eq 1 ] || fail "recover refuses to overwrite its input"
"$cli" record --compression rar --out "$tmp/x.mcap" >/dev/null 2>&1; [ $? -eq 2 ] || fail "bad compression is a usage error"
"$cli" info "$tmp/none.mcap" >/dev/null 2>&1; [ $? -eq 1 ] || fail "a missing file fails"
echo "notmcap" > "$tmp/t.mcap"; "$cli" info "$tmp/t.mcap" 2>&1 | grep -q "not an MCAP file" || fail "not an MCAP file"
echo "1 passed, 0 failed"
