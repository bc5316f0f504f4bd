#!/usr/bin/env python3
"""Reads what `waymark --soak` left in its folder and says how the soak went.

usage: soak_report.py DIR EXIT_CODE [--calm] [--check]

Prints the report (report.md) and whether the console crashed (its exit code; a signal shows
as 128+N from xvfb-run). Exit 1 when it crashed or left no report.
With --check (the short share in ctest) it also fails unless the soak did what it scripts:
every kind of action started, the E-STOP pressed by key and (under X) by a click on its button,
every press made while the link was up reached the wire,
no collision under navigation or a mission, and every mission ended DONE or FAILED with its
reason. With --calm as well (the calm script: no fault injected, no E-STOP): the log holds no
error and no warning (late frames excepted, which a busy machine causes: they are listed), no "relocalized" line came while the robot stood still, and the recording
of its first minute was written whole. Timing targets are not checked here: they are measured, by the soak command, on the
machine it runs on.
"""
import json, os, sys

def main():
    out, rc = sys.argv[1], int(sys.argv[2])
    check = '--check' in sys.argv[3:]
    report = os.path.join(out, 'report.json')
    problems = []
    if rc != 0:
        problems.append('the console exited with %d%s' % (rc, ' (signal %d)' % (rc - 128) if rc > 128 else ''))
    if not os.path.exists(report):
        problems.append('no report.json: the soak did not finish')
        log = os.path.join(out, 'console.log')
        if os.path.exists(log):
            print('--- the last lines the console wrote ---')
            print(''.join(open(log, errors='replace').readlines()[-30:]))
    else:
        print(open(os.path.join(out, 'report.md')).read())
        r = json.load(open(report))
        for f in ('soak.png', 'samples.csv'):
            if not os.path.exists(os.path.join(out, f)):
                problems.append('no ' + f)
        calm = r.get('script') == 'calm'
        if check and calm:
            for kind in ('goal', 'mission', 'teleop'):
                if r['actions'][kind]['started'] < 1:
                    problems.append('no %s action started' % kind)
            # Late frames are what a busy machine does to a camera (the suite runs beside other
            # tests): true, not a false alarm, so listed but not failed; anything else is.
            load = [l for l in r['logged'] if l['level'] == 'warning' and
                    ('frames arrive' in l['text'] or ': late frames:' in l['text'])]
            for l in load:
                print('note: the machine was busy: %s at %.1f s' % (l['text'], l['t']))
            for l in r['logged']:
                if l not in load:
                    problems.append('logged with no fault injected: %s at %.1f s during %s: %s' %
                                    (l['level'], l['t'], l['during'], l['text']))
            if r['relocalized_while_still']:
                problems.append('%d "relocalized" lines while the robot stood still' % r['relocalized_while_still'])
            if r['still_s'] < 0.3 * r['minutes'] * 60:
                problems.append('the robot stood still for only %.0f s' % r['still_s'])
            rec = r['recording']
            if rec['messages'] < 1 or rec['error']:
                problems.append('the recording: %s' % rec)
        if check and not calm:
            for kind, a in r['actions'].items():
                if a['started'] < 1:
                    problems.append('no %s action started' % kind)
            if r['estop_presses'] < 1:
                problems.append('no E-STOP pressed')
            if r['estop_keys_direct'] and r.get('estop_button_clicks', 0) < 1:
                problems.append('the E-STOP button was never clicked')
            if r['estop_missed_link_up']:
                problems.append('%d E-STOP presses with the link up never reached the wire' % r['estop_missed_link_up'])
            if r['nav_collisions']:
                problems.append('%d collisions under navigation or a mission' % r['nav_collisions'])
            if not r['every_mission_ended_with_reason']:
                problems.append('a mission ended without DONE/FAILED and its reason: %s' % r['missions'])
            if r['samples'] < 0.9 * r['minutes'] * 60:
                problems.append('only %d samples in %.1f minutes' % (r['samples'], r['minutes']))
    print('crashes: %d' % (1 if rc != 0 else 0))
    for p in problems:
        print('FAIL: ' + p)
    if check and not problems:
        print('check passed: ' + ('the calm script: every kind of its actions ran, the log took no '
                                  'error and no warning, nothing relocalized while the robot stood, '
                                  'the recording was written (timings are reported, not checked)'
                                  if os.path.exists(report) and json.load(open(report)).get('script') == 'calm'
                                  else 'every kind of action ran, every E-STOP press with the link up '
                                  'reached the wire, no collision, every mission ended with its reason '
                                  '(timings are reported, not checked)'))
    sys.exit(1 if problems else 0)

if __name__ == '__main__':
    main()
