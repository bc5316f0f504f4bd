#!/usr/bin/env bash
# waymark-cli decode: exit codes 0/1/2, --json lines in input order, errors for bad files.
set -u
cli=$1; writer=$2
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
"$writer" "$tmp/a.png" "HELLO CLI" || fail "sample writer"
: > "$tmp/empty.png"
head -c 40 "$tmp/a.png" > "$tmp/cut.png"

"$cli" decode --json "$tmp/a.png" > "$tmp/out1"; rc=$?
[ $rc -eq 0 ] || fail "exit $rc for a good image"
grep -q '"ok": true' "$tmp/out1" && grep -q '"text": "HELLO CLI"' "$tmp/out1" || fail "json: $(cat "$tmp/out1")"
grep -q '"ec_level": "M"' "$tmp/out1" || fail "ec level missing"

"$cli" decode --json "$tmp/a.png" "$tmp/missing.png" "$tmp/empty.png" "$tmp/cut.png" > "$tmp/out2"; rc=$?
[ $rc -eq 1 ] || fail "exit $rc when some images fail"
[ "$(wc -l < "$tmp/out2")" -eq 4 ] || fail "expected 4 lines: $(cat "$tmp/out2")"
sed -n 1p "$tmp/out2" | grep -q "\"image\": \"$tmp/a.png\", \"ok\": true" || fail "line 1 order"
sed -n 2p "$tmp/out2" | grep -q '"ok": false, .*"error": "file not found"' || fail "line 2: $(sed -n 2p "$tmp/out2")"
sed -n 3p "$tmp/out2" | grep -q '"error": "file is empty"' || fail "line 3: $(sed -n 3p "$tmp/out2")"
sed -n 4p "$tmp/out2" | grep -q '"ok": false' || fail "line 4"

"$cli" decode --backend nope "$tmp/a.png" >/dev/null 2>&1; [ $? -eq 2 ] || fail "usage exit for bad backend"
"$cli" decode >/dev/null 2>&1; [ $? -eq 2 ] || fail "usage exit with no images"
"$cli" decode --repeat x "$tmp/a.png" >/dev/null 2>&1; [ $? -eq 2 ] || fail "usage exit for bad repeat"
for b in seed zbar zxing auto; do
  "$cli" decode --backend $b --repeat 3 "$tmp/a.png" | grep -q 'HELLO CLI' || fail "backend $b"
done
# Every command answers --help with its own synopsis.
for c in decode bench bench-loc survey record sheet; do
  "$cli" $c --help > "$tmp/help" || fail "$c --help exit $?"
  grep -q "^  $c " "$tmp/help" || fail "$c --help: $(cat "$tmp/help")"
done

# sheet: pages of many codes with known texts, a corpus bench scores code by code. The flat page
# is read whole by ZBar, a decoder not ours: the symbols are real.
"$cli" sheet --codes 12 --versions 1-5 --images 1 --flat --out "$tmp/flat" > "$tmp/sheet.out" ||
  fail "sheet --flat: $(cat "$tmp/sheet.out")"
[ "$(wc -l < "$tmp/flat/sheet-000.txt")" -eq 12 ] || fail "12 texts expected, one a line"
[ "$(wc -l < "$tmp/flat/manifest.jsonl")" -eq 1 ] || fail "one manifest row per image"
"$cli" bench --corpus "$tmp/flat" --repeat 1 --backends seed,zbar > "$tmp/bench.out" ||
  fail "bench on a sheet: $(cat "$tmp/bench.out")"
grep -Eq '^seed +12/12 .* 0 +0 ' "$tmp/bench.out" || fail "seed on the flat sheet: $(cat "$tmp/bench.out")"
grep -Eq '^zbar +12/12 ' "$tmp/bench.out" || fail "zbar on the flat sheet: $(cat "$tmp/bench.out")"
"$cli" sheet --codes 20 --images 2 --out "$tmp/photo" > /dev/null || fail "sheet (photographed)"
ls "$tmp/photo"/sheet-001.jpg > /dev/null || fail "photographed sheets are JPEG"
"$cli" bench --corpus "$tmp/photo" --repeat 1 --backends seed > "$tmp/bench2.out" || fail "bench photo"
grep -Eq '^seed +(39|40)/40 .* 0 +0 ' "$tmp/bench2.out" || fail "seed on photographed sheets: $(cat "$tmp/bench2.out")"
"$cli" sheet --codes 3 --images 1 --flat --out "$tmp/flat" > /dev/null 2> "$tmp/again.err"
[ $? -eq 2 ] && grep -q "holds a corpus already" "$tmp/again.err" || fail "sheet over a corpus: $(cat "$tmp/again.err")"
"$cli" sheet --versions 9-3 --out "$tmp/bad" > /dev/null 2>&1; [ $? -eq 2 ] || fail "usage exit for bad versions"
"$cli" sheet --codes 5 > /dev/null 2>&1; [ $? -eq 2 ] || fail "usage exit without --out"
echo "1 passed, 0 failed"
