#!/bin/sh
# The console fits the screens labs have (issue 27): on a fresh configuration at 1366x768,
# 1600x900 and 1920x1080, the main window lies inside the screen (so its status line is on it).
# Each size runs the console on the simulator under its own Xvfb and waits for the window to be
# mapped, then for its geometry to settle inside the screen (it is fitted once shown).
# Usage: fits_screen_test.sh WAYMARK
set -u
waymark=$1
fail=0
for size in 1366x768 1600x900 1920x1080; do
  config=$(mktemp -d)
  result=$(XDG_CONFIG_HOME=$config xvfb-run -a -s "-screen 0 ${size}x24" sh -c '
    "$1" --measure 60 >/dev/null 2>&1 & app=$!
    sw=${2%x*}; sh=${2#*x}; last=""
    for i in $(seq 1 600); do
      # The largest visible window named Waymark is the main one.
      for win in $(xdotool search --onlyvisible --name "^Waymark" 2>/dev/null); do
        geo=$(xdotool getwindowgeometry "$win" 2>/dev/null | sed -n "s/.*Geometry: //p")
        w=${geo%x*}; h=${geo#*x}
        [ -n "$geo" ] && [ "$w" -gt 300 ] && last=$geo
        if [ -n "$geo" ] && [ "$w" -gt 300 ] && [ "$w" -le "$sw" ] && [ "$h" -le "$sh" ]; then
          echo "fits $geo"; kill $app 2>/dev/null; exit 0
        fi
      done
      sleep 0.1
    done
    echo "does not fit: ${last:-no window}"; kill $app 2>/dev/null; exit 1' sh "$waymark" "$size")
  rc=$?
  rm -rf "$config"
  echo "$size: $result"
  [ $rc -eq 0 ] || fail=1
done
exit $fail
