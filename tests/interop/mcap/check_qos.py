#!/usr/bin/env python3
"""Every channel's offered_qos_profiles, as the reference MCAP reader found it (JSON lines from
read_recording.mjs qos), parsed as YAML (PyYAML) and checked for the whole profile rosbag2 writes
and reads back: a list of profiles, each with history, depth, reliability, durability, deadline,
lifespan, liveliness, liveliness_lease_duration (durations as sec/nsec) and
avoid_ros_namespace_conventions. /tf_static must be transient local (durability 1).

  node read_recording.mjs qos FILE... | check_qos.py
"""
import json
import sys

import yaml

KEYS = ["history", "depth", "reliability", "durability", "deadline", "lifespan", "liveliness",
        "liveliness_lease_duration", "avoid_ros_namespace_conventions"]
DURATIONS = ["deadline", "lifespan", "liveliness_lease_duration"]

failures, channels = 0, 0


def fail(what):
    global failures
    failures += 1
    print("FAIL: " + what, file=sys.stderr)


for line in sys.stdin:
    if not line.strip():
        continue
    ch = json.loads(line)
    channels += 1
    where = "%s %s" % (ch["file"], ch["topic"])
    text = ch["offered_qos_profiles"]
    if text is None:
        fail(where + ": no offered_qos_profiles")
        continue
    try:
        profiles = yaml.safe_load(text)
    except yaml.YAMLError as e:
        fail("%s: not YAML: %s" % (where, e))
        continue
    if not isinstance(profiles, list) or not profiles:
        fail(where + ": offered_qos_profiles is not a list of profiles")
        continue
    for p in profiles:
        missing = [k for k in KEYS if k not in p]
        if missing:
            fail("%s: missing %s" % (where, ", ".join(missing)))
            continue
        for k in ["history", "depth", "reliability", "durability", "liveliness"]:
            if not isinstance(p[k], int) or p[k] < 0:
                fail("%s: %s is %r" % (where, k, p[k]))
        for k in DURATIONS:
            d = p[k]
            if not isinstance(d, dict) or sorted(d) != ["nsec", "sec"] or not all(isinstance(d[x], int) for x in d):
                fail("%s: %s is not sec/nsec: %r" % (where, k, d))
            elif not 0 <= d["nsec"] < 1000000000:
                fail("%s: %s nsec %d" % (where, k, d["nsec"]))
        if not isinstance(p["avoid_ros_namespace_conventions"], bool):
            fail(where + ": avoid_ros_namespace_conventions is not a boolean")
        if ch["topic"] == "/tf_static" and p["durability"] != 1:
            fail(where + ": /tf_static is not transient local")

if channels == 0:
    fail("no channels read")
if failures:
    print("%d QoS check(s) failed" % failures, file=sys.stderr)
    sys.exit(1)
print("offered_qos_profiles: %d channels, every key present, parsed as YAML" % channels)
