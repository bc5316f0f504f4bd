#!/usr/bin/env bash
# waymark-cli survey, bench-loc --map and bench-mapcheck: the ceiling survey's short share of the
# benchmarks (issue 32's targets on the default world's 3-minute drive), a map printed from the
# survey, a recording surveyed, and bad input refused with a reason.
set -u
cli=$1; src=$2
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
num() { echo "$1" | sed "s/.*\"$2\": \([-0-9.e]*\).*/\1/"; }
# The survey: 3 minutes of lawnmower, code 1 given.
out=$("$cli" survey --route lawnmower --duration 180 --anchor 1=0.2,0.1,0 --out "$tmp/map.yaml" --report "$tmp/report.txt" --json) \
  || fail "survey: $out"
echo "survey: $out"
[ "$(num "$out" codes)" -eq 20 ] || fail "every code of the default world"
awk -v m="$(num "$out" mean_cm)" -v x="$(num "$out" max_cm)" -v y="$(num "$out" max_yaw_deg)" \
  'BEGIN { exit !(m <= 1.0 && x <= 3.0 && y <= 0.5) }' || fail "accuracy beyond the targets"
awk -v a="$(num "$out" nrms_xy)" -v b="$(num "$out" nrms_yaw)" 'BEGIN { exit !(a > 0.6 && a < 1.6 && b > 0.6 && b < 1.6) }' \
  || fail "the sigma are not honest"
awk -v s="$(num "$out" odo_scale)" 'BEGIN { exit !(s > 0.004 && s < 0.006) }' || fail "the odometry's 0.5 % scale error"
grep -q 'sigma_x' "$tmp/map.yaml" || fail "the map keeps the sigma"
grep -q 'against the world' "$tmp/report.txt" || fail "the report"
# Localization on it, against the world's own map (the same frames), in the map's frame.
true_map=$("$cli" bench-loc --frames 600 --json) || fail "bench-loc"
surveyed=$("$cli" bench-loc --frames 600 --map "$tmp/map.yaml" --map-frame --json) || fail "bench-loc --map"
taped=$("$cli" bench-loc --frames 600 --map tape:2 --json) || fail "bench-loc --map tape:2"
full() { echo "$1" | sed 's/.*"full": {\([^}]*\)}.*/\1/' | sed 's/.*"mean_cm": \([0-9.]*\).*/\1/'; }
t=$(full "$true_map"); s=$(full "$surveyed"); p=$(full "$taped")
echo "localization mean: true map $t cm, surveyed $s cm, tape measure $p cm"
awk -v t="$t" -v s="$s" 'BEGIN { exit !(s <= 1.3 * t) }' || fail "the surveyed map localizes $s against $t"
awk -v p="$p" -v s="$s" 'BEGIN { exit !(p > s) }' || fail "a 2 cm tape measure localizes better than the survey"
"$cli" bench-loc --frames 10 --map tape:x >/dev/null 2>&1; [ $? -eq 2 ] || fail "bad tape spec"
# Sheets with the surveyed positions in their payloads.
"$cli" landmarks --map "$tmp/map.yaml" --out "$tmp/sheets" >/dev/null || fail "landmarks --map"
[ "$(wc -l < "$tmp/sheets/payloads.txt")" -eq 20 ] || fail "20 payloads"
grep -q '^WM:7:160:150$' "$tmp/sheets/payloads.txt" || fail "code 7's surveyed payload: $(sed -n 7p "$tmp/sheets/payloads.txt")"
"$cli" landmarks --rows 1 --cols 2 --id-only --out "$tmp/plain" >/dev/null || fail "landmarks --id-only"
grep -qx 'WM:2' "$tmp/plain/payloads.txt" || fail "plain codes"
# The map check: a code moved, one turned; both flagged, no other.
mc=$("$cli" bench-mapcheck --duration 120 --move 7=0.08,0 --turn 13=10 --json) || fail "bench-mapcheck: $mc"
echo "map check: $mc"
[ "$(num "$mc" caught)" -eq 2 ] && [ "$(num "$mc" false_alarms)" -eq 0 ] || fail "map check: $mc"
awk -v d="$(num "$mc" worst_delay_s)" 'BEGIN { exit !(d <= 10) }' || fail "flagged too late"
# A recording of the simulator, surveyed (and checked against the truth it holds).
"$cli" record --route lawnmower --duration 30 --fps 10 --out "$tmp/rec.mcap" >/dev/null || fail "record"
rs=$("$cli" survey "$tmp/rec.mcap" --json) || fail "survey of a recording: $rs"
echo "recording: $rs"
echo "$rs" | grep -q '"truth": true' || fail "the recording's truth"
[ "$(num "$rs" codes)" -ge 3 ] || fail "codes from the recording"
awk -v x="$(num "$rs" max_cm)" 'BEGIN { exit !(x <= 3.0) }' || fail "recording survey max"
# Bad input: a clear error, the right exit status.
"$cli" survey >/dev/null 2>&1; [ $? -eq 2 ] || fail "no input is a usage error"
"$cli" survey --route lawnmower --anchor 1=0,0 >/dev/null 2>"$tmp/err"; [ $? -eq 2 ] || fail "bad anchor"
grep -q 'ID=x,y,yaw' "$tmp/err" || fail "the anchor's form is said: $(cat "$tmp/err")"
head -c 5000 /dev/urandom > "$tmp/junk.mcap"
"$cli" survey "$tmp/junk.mcap" >/dev/null 2>"$tmp/err"; [ $? -eq 1 ] || fail "a corrupt recording"
[ -s "$tmp/err" ] || fail "a corrupt recording says why"
"$cli" bench-mapcheck --move 7=oops >/dev/null 2>&1; [ $? -eq 2 ] || fail "bad --move"
echo "1 passed, 0 failed"
