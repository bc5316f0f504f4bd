#!/bin/sh
# The experiment's contract: the JSON keys other tools read, both controllers in one table,
# tunables through --set, and usage errors with exit status 2.
set -eu
cli=$1
fail() { echo "FAIL: $*"; exit 1; }
out=$("$cli" experiment wall --trials 2 --seed 3 --controller proportional --json)
for k in trials identification_success_rate raw_module_error_rate data_error_rate ms_per_image \
         mission_success_rate median_time_to_align_s controllers; do
  echo "$out" | grep -q "\"$k\"" || fail "key $k missing: $out"
done
echo "$out" | grep -q '"trials": 2' || fail "trials: $out"
echo "$out" | grep -q '"mission_success_rate": 1,' || fail "the two short trials should succeed: $out"
table=$("$cli" experiment wall --trials 1 --seed 3 --set servo.gain_v=1.2)
echo "$table" | grep -q "paper (2012) *paper *proportional" || fail "both controllers in one table: $table"
echo "$table" | grep -q "identification successes *135 (75.4%)" || fail "the paper's figures beside: $table"
for bad in "experiment" "experiment lab" "experiment wall --trials 0" "experiment wall --controller pid" \
           "experiment wall --set servo.gain_v=99" "experiment wall --set nope.x=1" "experiment wall --set servo.gain_v=abc" \
           "experiment wall --world /nonexistent.yaml"; do
  set +e
  # shellcheck disable=SC2086
  "$cli" $bad >/dev/null 2>&1
  rc=$?
  set -e
  [ $rc -eq 2 ] || fail "'$bad' exited $rc, not 2"
done
echo "experiment contract ok"
