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
"$cli" record --duration 4 --fps 15 --out "$work/session.mcap"   # png frames, the default
"$cli" record --duration 2 --fps 10 --compression lz4 --record-images raw --out "$work/session_lz4.mcap"
"$cli" record --duration 2 --fps 10 --record-images jpeg:90 --out "$work/session_jpeg.mcap"
size=$(stat -c %s "$work/session.mcap")
head -c $((size * 2 / 3)) "$work/session.mcap" > "$work/cut.mcap"
# The script is run from a copy beside the installed packages, so that Node resolves them.
cp "$script" "$npm_dir/read_recording.mjs"
node "$npm_dir/read_recording.mjs" fixture "$work"/fixture_*.mcap
node "$npm_dir/read_recording.mjs" session "$work/session.mcap" "$work/session_lz4.mcap" "$work/session_jpeg.mcap"
node "$npm_dir/read_recording.mjs" truncated "$work/cut.mcap"
# rosbag2's whole QoS profile on every channel, parsed as YAML by PyYAML.
node "$npm_dir/read_recording.mjs" qos "$work"/fixture_*.mcap "$work"/session*.mcap | python3 "$(dirname "$script")/check_qos.py"
# The cut file recovered: an indexed read in log-time order (rosbag2's way) finds every message
# of every complete chunk, as many as a streaming read of the cut file found.
"$cli" recover "$work/cut.mcap" "$work/recovered.mcap"
streamed=$(node "$npm_dir/read_recording.mjs" truncated "$work/cut.mcap" | sed -n 's/.*: \([0-9]*\) messages streamed.*/\1/p')
node "$npm_dir/read_recording.mjs" timeorder "$work/recovered.mcap" "$streamed"
# And Waymark's own reader says what was lost (info exits 1 on a damaged file).
info=$("$cli" info "$work/cut.mcap" || true)
echo "$info" | grep "^lost: " || { echo "waymark-cli info did not report the cut:" >&2; echo "$info" >&2; exit 1; }
