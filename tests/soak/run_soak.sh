#!/bin/sh
# Runs the console's soak under a private X server and reports:
#   run_soak.sh WAYMARK MINUTES OUT [--calm] [--check]
# (the soak command and the short shares in ctest). --calm: the calm script (no fault injected;
# the log must stay clean), recorded as JPEG. Exit 77 = skipped (no xvfb-run).
set -u
waymark=$1 minutes=$2 out=$3
shift 3
script="--soak-script faults"
for a in "$@"; do [ "$a" = --calm ] && script="--soak-script calm --record-images jpeg:85"; done
if ! command -v xvfb-run >/dev/null 2>&1; then
  echo "SKIPPED: xvfb-run is not installed (apt install xvfb xauth)"
  exit 77
fi
rm -rf "$out"
mkdir -p "$out"
home=$(mktemp -d)  # its own settings and last-good files: the soak's edits stay out of the user's
unset QT_QPA_PLATFORM
XDG_CONFIG_HOME="$home/config" XDG_DATA_HOME="$home/data" HOME="$home" \
  xvfb-run -a -s "-screen 0 1600x1000x24" "$waymark" --simulator --soak "$minutes" --soak-out "$out" $script \
  >"$out/stdout.json" 2>"$out/console.log"
rc=$?
rm -rf "$home"
exec python3 "$(dirname "$0")/soak_report.py" "$out" "$rc" "$@"
