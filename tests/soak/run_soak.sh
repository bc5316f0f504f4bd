#!/bin/sh
# Runs the console's soak under a private X server and reports: run_soak.sh WAYMARK MINUTES OUT [--check]
# (the soak command and the short share in ctest). Exit 77 = skipped (no xvfb-run).
set -u
waymark=$1 minutes=$2 out=$3
shift 3
if ! command -v xvfb-run >/dev/null 2>&1; then
  echo "SKIPPED: xvfb-run is not installed (apt install xvfb xauth)"
  exit 77
fi
rm -rf "$out"
mkdir -p "$out"
home=$(mktemp -d)  # its own settings and last-good files: the soak's edits stay out of the user's
unset QT_QPA_PLATFORM
XDG_CONFIG_HOME="$home/config" XDG_DATA_HOME="$home/data" HOME="$home" \
  xvfb-run -a -s "-screen 0 1600x1000x24" "$waymark" --simulator --soak "$minutes" --soak-out "$out" \
  >"$out/stdout.json" 2>"$out/console.log"
rc=$?
rm -rf "$home"
exec python3 "$(dirname "$0")/soak_report.py" "$out" "$rc" "$@"
