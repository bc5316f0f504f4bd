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
echo "1 passed, 0 failed"
