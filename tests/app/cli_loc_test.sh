#!/usr/bin/env bash
# waymark-cli locate / landmarks / calibrate: contracts, accuracy on a rendered frame, bad input.
set -u
cli=$1; writer=$2; src=$3
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
cam="$src/resources/calibration/ceiling_sim.yaml"
mount="0,0,0.60,0.6,-0.8,90"
"$writer" --ceiling "$tmp/c.png" 1.55 1.45 30 || fail "render"
"$cli" locate --camera "$cam" --mount "$mount" --json "$tmp/c.png" "$tmp/missing.png" > "$tmp/out"; rc=$?
[ $rc -eq 1 ] || fail "exit $rc with one missing image"
[ "$(wc -l < "$tmp/out")" -eq 2 ] || fail "two lines expected: $(cat "$tmp/out")"
line=$(sed -n 1p "$tmp/out")
echo "$line" | grep -q '"ok": true' || fail "no pose: $line"
x=$(echo "$line" | sed 's/.*"x_m": \([-0-9.]*\).*/\1/'); y=$(echo "$line" | sed 's/.*"y_m": \([-0-9.]*\).*/\1/')
awk -v x="$x" -v y="$y" 'BEGIN { d = sqrt((x-1.55)^2 + (y-1.45)^2); exit !(d < 0.01) }' || fail "pose $x,$y is not within 1 cm of 1.55,1.45"
echo "$line" | grep -q '"codes_used": 1' || fail "codes_used"
sed -n 2p "$tmp/out" | grep -q '"ok": false, "codes_used": 0, "error": "file not found"' || fail "missing: $(sed -n 2p "$tmp/out")"
"$cli" locate --camera "$cam" --mount "$mount" --method paper --json "$tmp/c.png" | grep -q '"ok": true' || fail "paper method"
"$cli" locate --camera "$cam" --mount 1,2 "$tmp/c.png" >/dev/null 2>&1; [ $? -eq 2 ] || fail "bad mount is a usage error"
"$cli" locate --camera /nonexistent.yaml --mount "$mount" "$tmp/c.png" >/dev/null 2>&1; [ $? -eq 2 ] || fail "missing calibration"
# Landmarks: 2 × 3 sheets, a map, payloads; every payload is a valid landmark payload.
"$cli" landmarks --rows 2 --cols 3 --spacing-m 1.40 --size-m 0.12 --origin -1,0.5 --out "$tmp/lm" > /dev/null || fail "landmarks"
[ "$(ls "$tmp/lm"/landmark_*.svg | wc -l)" -eq 6 ] || fail "six sheets"
grep -q 'width="210mm"' "$tmp/lm/landmark_1.svg" || fail "true-scale page"
grep -qx 'WM:6:180:190' "$tmp/lm/payloads.txt" || fail "payload of id 6: $(cat "$tmp/lm/payloads.txt")"
grep -q '{id: 4, x: -1.0000, y: 1.9000' "$tmp/lm/landmarks.yaml" || fail "map row"
"$cli" locate --camera "$cam" --mount "$mount" --landmarks "$tmp/lm/landmarks.yaml" --json "$tmp/c.png" | grep -q '"ok": true' \
  || fail "locate with a map"
"$cli" landmarks --rows 0 --cols 3 --out "$tmp/x" >/dev/null 2>&1; [ $? -eq 2 ] || fail "rows 0"
"$cli" calibrate --images "$tmp/lm" --board 9x6 --square-m 0.025 --out "$tmp/cam.yaml" >/dev/null 2>&1; [ $? -eq 2 ] \
  || fail "a folder without images is refused"
echo "1 passed, 0 failed"
