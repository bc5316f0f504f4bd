#!/bin/sh
# The Debian package: cpack builds it, it carries the binaries, desktop entry, icon, AppStream
# metadata and man pages, and its dependencies are Debian runtime packages.
set -eu
build=$1
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
(cd "$build" && cpack -G DEB -B "$out" >/dev/null)
deb=$(ls "$out"/waymark_*_amd64.deb 2>/dev/null | head -1)
[ -n "$deb" ] || { echo "FAIL: no .deb produced"; exit 1; }
list=$(dpkg-deb -c "$deb" | awk '{print $6}')
for f in ./usr/bin/waymark ./usr/bin/waymark-cli ./usr/bin/waymark-sim ./usr/bin/waymark-agent \
         ./usr/share/applications/io.github.waymark.Waymark.desktop \
         ./usr/share/metainfo/io.github.waymark.Waymark.metainfo.xml \
         ./usr/share/icons/hicolor/scalable/apps/io.github.waymark.Waymark.svg \
         ./usr/share/man/man1/waymark.1.gz ./usr/share/man/man1/waymark-cli.1.gz \
         ./usr/share/man/man1/waymark-sim.1.gz ./usr/share/man/man1/waymark-agent.1.gz \
         ./usr/share/doc/waymark/copyright ./usr/share/doc/waymark/changelog.gz \
         ./lib/systemd/system/waymark-agent.service ./usr/share/waymark/worlds/default.yaml; do
  echo "$list" | grep -qx "$f" || { echo "FAIL: $f missing from the package"; exit 1; }
done
deps=$(dpkg-deb -f "$deb" Depends)
for d in libqt5widgets5 libqt5charts5 libvtk9.1-qt libopencv-core406 libserialport0 libzbar0 libqt5svg5; do
  echo "$deps" | grep -q "$d" || { echo "FAIL: Depends lacks $d: $deps"; exit 1; }
done
# The desktop entry and metadata validate where the validators are installed.
dpkg-deb -x "$deb" "$out/root"
if command -v desktop-file-validate >/dev/null; then
  desktop-file-validate "$out/root/usr/share/applications/io.github.waymark.Waymark.desktop"
fi
if command -v appstreamcli >/dev/null; then
  appstreamcli validate --no-net --pedantic "$out/root/usr/share/metainfo/io.github.waymark.Waymark.metainfo.xml" >/dev/null || \
    appstreamcli validate --no-net "$out/root/usr/share/metainfo/io.github.waymark.Waymark.metainfo.xml"
fi
# The agent's unit is one systemd takes (where systemd-analyze is installed): its syntax, and its
# ExecStart pointed at the packaged binary.
if command -v systemd-analyze >/dev/null; then
  mkdir -p "$out/unit"
  sed "s#/usr/bin/waymark-agent#$out/root/usr/bin/waymark-agent#" "$out/root/lib/systemd/system/waymark-agent.service" \
    > "$out/unit/waymark-agent.service"
  systemd-analyze verify --man=no "$out/unit/waymark-agent.service" || { echo "FAIL: the agent's unit"; exit 1; }
  # Locked down: systemd's own exposure score at most 3.0 (0 is the best, 10 the worst).
  score=$(systemd-analyze security --offline=true --no-pager "$out/unit/waymark-agent.service" 2>/dev/null |
          sed -n 's/.*Overall exposure level for [^:]*: \([0-9.]*\).*/\1/p')
  [ -n "$score" ] || { echo "FAIL: systemd-analyze security gave no score"; exit 1; }
  echo "systemd-analyze security: exposure $score"
  awk -v s="$score" 'BEGIN { exit !(s <= 3.0) }' || { echo "FAIL: the agent's unit is exposed ($score > 3.0)"; exit 1; }
  for key in StateDirectory=waymark UMask=0077 CapabilityBoundingSet= SystemCallFilter=@system-service DevicePolicy=closed; do
    grep -q "^$key" "$out/unit/waymark-agent.service" || { echo "FAIL: the agent's unit lacks $key"; exit 1; }
  done
  if grep -q -- "--token " "$out/unit/waymark-agent.service"; then echo "FAIL: the unit shows a bare --token"; exit 1; fi
fi
# Every binary answers --version.
for b in waymark waymark-cli waymark-sim waymark-agent; do
  v=$(QT_QPA_PLATFORM=offscreen "$out/root/usr/bin/$b" --version 2>&1) || { echo "FAIL: $b --version: $v"; exit 1; }
  echo "$v" | grep -q "^$b [0-9]" || { echo "FAIL: $b --version says: $v"; exit 1; }
done
# The man pages are well-formed roff.
for m in waymark waymark-cli waymark-sim waymark-agent; do
  zcat "$out/root/usr/share/man/man1/$m.1.gz" | grep -q "^\.TH" || { echo "FAIL: $m.1 has no .TH"; exit 1; }
done
# What a Debian developer would check first: lintian, where it is installed (the set-up installs
# it). Errors fail; warnings are shown.
if command -v lintian >/dev/null; then
  report=$(lintian --allow-root --pedantic -I --tag-display-limit 0 "$deb" 2>&1 || true)
  [ -n "$report" ] && echo "$report"
  if echo "$report" | grep -q "^E: "; then echo "FAIL: lintian reports errors"; exit 1; fi
  # Built with Debian's hardening flags (dpkg-buildflags): fortified, bound now, stack-protected.
  if echo "$report" | grep -q "hardening-"; then echo "FAIL: lintian finds binaries without hardening"; exit 1; fi
  echo "lintian: no errors ($(echo "$report" | grep -c "^W: " || true) warnings)"
fi
echo "package ok: $(basename "$deb"), Depends: $deps"
