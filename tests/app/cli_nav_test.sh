#!/usr/bin/env bash
# waymark-cli navigate / map: the paper's corridor with a box dropped on the path, and a map
# built by driving the default world, written as a map_server pair.
set -u
cli=$1; src=$2
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
out=$("$cli" navigate --world "$src/resources/worlds/corridor.yaml" --goal 11.0,1.2 --drop-box --json) || fail "corridor: $out"
echo "$out" | grep -q '"reached": true' || fail "not reached: $out"
echo "$out" | grep -q '"collisions": 0' || fail "collided: $out"
"$cli" navigate --goal 99,99 >/dev/null 2>&1; [ $? -eq 2 ] || fail "a goal outside the world is a usage error"
"$cli" navigate --goal 2.25,3.05 >/dev/null 2>&1; [ $? -eq 1 ] || fail "a goal inside an obstacle fails"
"$cli" map --out "$tmp/m" > "$tmp/log" || fail "map: $(cat "$tmp/log")"
grep -q '^image: map.pgm' "$tmp/m/map.yaml" || fail "map yaml"
head -c 2 "$tmp/m/map.pgm" | grep -q P5 || fail "map pgm"
echo "1 passed, 0 failed"
