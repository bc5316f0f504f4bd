#!/bin/sh
# Runs a test under a private X server (VTK renders only through GLX). Exit 77 = skipped.
if ! command -v xvfb-run >/dev/null 2>&1; then
  echo "SKIPPED: xvfb-run is not installed (apt install xvfb xauth)"
  exit 77
fi
unset QT_QPA_PLATFORM
exec xvfb-run -a -s "-screen 0 1280x1024x24" "$@"
