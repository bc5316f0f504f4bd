#!/usr/bin/env bash
# Waymark's recordings read by the reference MCAP reader (@mcap/core) and decoded by the ROS 2 CDR
# decoder (@foxglove/rosmsg2-serialization): fixtures with known values in every compression, a
# recorded simulator session, and the same session cut short.
#   run_mcap_reader.sh FIXTURE_EXE WAYMARK_CLI NPM_DIR SCRIPT
set -euo pipefail
fixture=$1 cli=$2 npm_dir=$3 script=$4
if [ ! -d "$npm_dir/node_modules/@mcap/core" ]; then
  echo "the reference MCAP reader is not installed in $npm_dir: run scripts/waymark-dev test (its set-up installs it)" >&2
  exit 1
fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$fixture" "$work" >/dev/null
"$cli" record --duration 4 --fps 15 --out "$work/session.mcap"
"$cli" record --duration 2 --fps 10 --compression lz4 --out "$work/session_lz4.mcap"
size=$(stat -c %s "$work/session.mcap")
head -c $((size * 2 / 3)) "$work/session.mcap" > "$work/cut.mcap"
# The script is run from a copy beside the installed packages, so that Node resolves them.
cp "$script" "$npm_dir/read_recording.mjs"
node "$npm_dir/read_recording.mjs" fixture "$work"/fixture_*.mcap
node "$npm_dir/read_recording.mjs" session "$work/session.mcap" "$work/session_lz4.mcap"
node "$npm_dir/read_recording.mjs" truncated "$work/cut.mcap"
# And Waymark's own reader says what was lost (info exits 1 on a damaged file).
info=$("$cli" info "$work/cut.mcap" || true)
echo "$info" | grep "^lost: " || { echo "waymark-cli info did not report the cut:" >&2; echo "$info" >&2; exit 1; }
