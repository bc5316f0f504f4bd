#!/usr/bin/env python3
"""An ARCOS client written apart from Waymark's C++ one, straight from docs/arcos.md (and the
config-packet, sonar and gripper-switch layouts of docs/arcos-notes.md), used to check that the
simulated robot can be driven by software that is not ours. Prints a transcript; exits 1 when a
check failed. It never imports Waymark code.

It sends OPEN once. Everything after OPEN is written as a client on a noisy line must be:
packets are found by their checksum and the hunt resumes two bytes after a bad header, and
every command whose effect the SIPs show is sent again until the effect shows (ENABLE, VEL,
MOVE, GRIPPER, CONFIG, CLOSE), each within a deadline of its own.

Checks (--checks, comma-separated; default "basic"):
  basic    connect, SIPs, drive, turn, MOVE 500 mm in the subtype's units, gripper, CLOSE
  limits   the config packet's speeds and accelerations against the model's row
  sonar    every transducer's range against the probe's own cone cast in the probe's room
           (tests/interop/sonar_world.yaml), the config packet's sonar flags, SONAR 0 / 1
  estop    ESTOP from 500 mm/s stops within v^2 / (2 TransAccTop) plus one SIP of travel
  gripper  open, closed, lifted, lowered read from the SIP's gripper switch byte and GRIPSTATE
  wander   2 minutes (simulated) of the classic sonar wander: stop and turn when a front
           transducer reads under 0.5 m; the runner counts contacts from the simulator's truth

usage: arcos_probe.py PTY_OR_LINK [EXPECTED_SUBTYPE] [--checks LIST]
"""
import math, os, select, struct, sys, time, tty

# mm per XPOS/YPOS unit, by SYNC2 subtype (docs/robot-models.md, DistConvFactor).
MM_PER_UNIT = {'p3dx-sh': 1, 'p3dx': 0.485, 'p3at-sh': 1, 'p3at': 0.465, 'peoplebot-sh': 1,
               'powerbot-sh': 1, 'powerbot': 0.5813, 'amigo-sh': 1, 'amigo': 0.5083,
               'patrolbot-sh': 1, 'seekurjr': 1, 'p2dx': 0.84, 'p2de': 0.969, 'p2at': 1.32}
# mm/s per L VEL / R VEL unit (VelConvFactor); every other subtype of the notes has 1.
MMPS_PER_VEL_UNIT = {'amigo': 0.6154}
# mm per sonar unit (RangeConvFactor).
MM_PER_RANGE_UNIT = {'p2dx': 0.268, 'p2de': 0.268, 'p2at': 0.268}
# MaxVelocity (mm/s), MaxRVelocity (deg/s) by subtype (docs/robot-models.md).
MAX_VEL = {'p3dx-sh': (2200, 500), 'p3dx': (2200, 500), 'p3at-sh': (1200, 300),
           'p3at': (1200, 300), 'peoplebot-sh': (2200, 500), 'powerbot-sh': (2000, 360),
           'powerbot': (2000, 360), 'amigo-sh': (1000, 300), 'amigo': (1000, 300),
           'patrolbot-sh': (2200, 500), 'seekurjr': (1200, 80), 'p2dx': (2200, 500),
           'p2de': (2200, 500), 'p2at': (1200, 300)}
# Accelerations the simulated drive applies by default and its tops, by subtype
# (docs/arcos-notes.md "Each model's limits"): TransAccel, TransDecel, RotAccel, RotDecel,
# TransAccTop, RotAccTop.
DRIVE = {'pioneer': (300, 600, 200, 200, 2000, 500), 'at': (300, 600, 100, 100, 1500, 300),
         'powerbot': (300, 600, 100, 100, 1500, 300), 'amigo': (300, 750, 50, 143, 1000, 300),
         'seekurjr': (500, 500, 115, 115, 1000, 200)}
DRIVE_OF = {'p3dx-sh': 'pioneer', 'p3dx': 'pioneer', 'peoplebot-sh': 'pioneer',
            'patrolbot-sh': 'pioneer', 'p2dx': 'pioneer', 'p2de': 'pioneer', 'p3at-sh': 'at',
            'p3at': 'at', 'p2at': 'at', 'powerbot-sh': 'powerbot', 'powerbot': 'powerbot',
            'amigo-sh': 'amigo', 'amigo': 'amigo', 'seekurjr': 'seekurjr'}

# Sonar rings in the standard parameter files' own lines: SonarUnit <n> <x mm> <y mm> <deg>.
P3DX_RING = """SonarUnit 0 69 136 90
SonarUnit 1 114 119 50
SonarUnit 2 148 78 30
SonarUnit 3 166 27 10
SonarUnit 4 166 -27 -10
SonarUnit 5 148 -78 -30
SonarUnit 6 114 -119 -50
SonarUnit 7 69 -136 -90
SonarUnit 8 -157 -136 -90
SonarUnit 9 -203 -119 -130
SonarUnit 10 -237 -78 -150
SonarUnit 11 -255 -27 -170
SonarUnit 12 -255 27 170
SonarUnit 13 -237 78 150
SonarUnit 14 -203 119 130
SonarUnit 15 -157 136 90
"""
P3AT_RING = """SonarUnit 0 147 136 90
SonarUnit 1 193 119 50
SonarUnit 2 227 79 30
SonarUnit 3 245 27 10
SonarUnit 4 245 -27 -10
SonarUnit 5 227 -79 -30
SonarUnit 6 193 -119 -50
SonarUnit 7 147 -136 -90
SonarUnit 8 -144 -136 -90
SonarUnit 9 -189 -119 -130
SonarUnit 10 -223 -79 -150
SonarUnit 11 -241 -27 -170
SonarUnit 12 -241 27 170
SonarUnit 13 -223 79 150
SonarUnit 14 -189 119 130
SonarUnit 15 -144 136 90
"""
PEOPLEBOT_UPPER = """SonarUnit 16 -20 136 90
SonarUnit 17 24 119 50
SonarUnit 18 58 78 30
SonarUnit 19 77 27 10
SonarUnit 20 77 -27 -10
SonarUnit 21 58 -78 -30
SonarUnit 22 24 -119 -50
SonarUnit 23 -20 -136 -90
SonarUnit 24 -191 -136 -90
SonarUnit 25 -237 -119 -130
SonarUnit 26 -271 -78 -150
SonarUnit 27 -290 -27 -170
SonarUnit 28 -290 27 170
SonarUnit 29 -271 78 150
SonarUnit 30 -237 119 130
SonarUnit 31 -191 136 90
"""
RINGS = {'p3dx-sh': P3DX_RING, 'p3dx': P3DX_RING, 'p3at-sh': P3AT_RING, 'p3at': P3AT_RING,
         'peoplebot-sh': P3DX_RING + PEOPLEBOT_UPPER}
SONAR_BEAM_DEG = 30      # full cone (docs/arcos-notes.md "Sonar")
SONAR_MAX_MM = 5000      # no echo: the reading is this range

# The sonar room (tests/interop/sonar_world.yaml), metres: walls and a box, the robot still.
SONAR_ROOM = [[(0, 0), (5, 0), (5, 4), (0, 4), (0, 0)],
              [(2.8, 1.4), (3.2, 1.4), (3.2, 1.8), (2.8, 1.8), (2.8, 1.4)]]
SONAR_ROBOT = (1.6, 2.0, math.radians(20))

failures = []


def check(ok, what):
    print(('ok   ' if ok else 'FAIL ') + what)
    if not ok:
        failures.append(what)
    return ok


def checksum(body):
    c, i = 0, 0
    while i + 1 < len(body):
        c = (c + ((body[i] << 8) | body[i + 1])) & 0xFFFF
        i += 2
    if i < len(body):
        c ^= body[i]
    return c


def packet(cmd, arg=None):
    body = bytes([cmd])
    if arg is not None:
        body += bytes([0x3B if arg >= 0 else 0x1B]) + struct.pack('<H', abs(arg))
    c = checksum(body)
    return bytes([0xFA, 0xFB, len(body) + 2]) + body + bytes([c >> 8, c & 0xFF])


class Link:
    def __init__(self, path):
        self.fd = os.open(path, os.O_RDWR | os.O_NOCTTY)
        tty.setraw(self.fd)
        self.buf = b''
        self.bad = 0

    def send(self, cmd, arg=None, note=''):
        p = packet(cmd, arg)
        os.write(self.fd, p)
        print('-> %-12s %s %s' % (note or cmd, p.hex(' '), '' if arg is None else '(arg %d)' % arg))

    def packets(self, timeout):
        """Checksum-valid packet bodies arriving within `timeout` s."""
        end = time.time() + timeout
        while True:
            while True:
                i = self.buf.find(b'\xfa\xfb')
                if i < 0:
                    self.buf = self.buf[-1:]
                    break
                if len(self.buf) < i + 3:
                    self.buf = self.buf[i:]
                    break
                n = self.buf[i + 2]
                if n < 3 or n > 202:  # no packet is that long: noise, hunt on
                    self.buf = self.buf[i + 2:]
                    self.bad += 1
                    continue
                if len(self.buf) < i + 3 + n:
                    self.buf = self.buf[i:]
                    break
                body, ck = self.buf[i + 3:i + 1 + n], self.buf[i + 1 + n:i + 3 + n]
                if checksum(body) == (ck[0] << 8 | ck[1]):
                    self.buf = self.buf[i + 3 + n:]
                    yield body
                else:  # a damaged packet, or a false header: resume just after its FA FB
                    self.buf = self.buf[i + 2:]
                    self.bad += 1
            left = end - time.time()
            if left <= 0:
                return
            r, _, _ = select.select([self.fd], [], [], left)
            if r:
                self.buf += os.read(self.fd, 4096)

    def sips(self, timeout):
        return [b for b in self.packets(timeout) if b[0] in (0x32, 0x33) and len(b) >= 20]


def sip_fields(body, vel_unit=1.0):
    x, y, th, l, r, batt = struct.unpack_from('<HHhhhB', body, 1)
    flags = struct.unpack_from('<H', body, 1 + 11 + 2 + 2)[0]
    nson = body[1 + 11 + 2 + 2 + 2 + 1]
    sonars = {}
    for k in range(nson):
        o = 20 + 3 * k
        if o + 3 <= len(body):
            sonars[body[o]] = struct.unpack_from('<H', body, o + 1)[0]
    rest = body[20 + 3 * nson:]  # after ID(1) + 19 bytes of fixed fields + sonar readings
    return dict(x=x & 0x7FFF, y=y & 0x7FFF, th=th, l=round(l * vel_unit), r=round(r * vel_unit),
                batt=batt / 10, enabled=flags & 1, banks=(flags >> 1) & 0xF, estop=flags & 0x20,
                sonars=sonars, grip=rest[0] if len(rest) >= 1 else None,
                switches=rest[2] if len(rest) >= 3 else None,
                digin=rest[3] if len(rest) >= 4 else None)


def config_fields(body):
    """The config packet (docs/arcos-notes.md "Config packet"): three strings, then fields."""
    parts, pos = [], 1
    for _ in range(3):
        end = body.index(0, pos)
        parts.append(body[pos:end].decode(errors='replace'))
        pos = end + 1
    c = dict(type=parts[0], subtype=parts[1], serial=parts[2])

    def take(fmt, *names):
        nonlocal pos
        vals = struct.unpack_from('<' + fmt, body, pos)
        pos += struct.calcsize('<' + fmt)
        c.update(zip(names, vals))
    take('BHHHHH', 'four_mots', 'rotvel_top', 'transvel_top', 'rotacc_top', 'transacc_top', 'pwm_max')
    end = body.index(0, pos)
    c['name'] = body[pos:end].decode(errors='replace')
    pos = end + 1
    take('BBBHHB', 'sip_cycle', 'host_baud', 'aux_baud', 'has_gripper', 'front_sonar', 'rear_sonar')
    take('HHHB', 'low_battery', 'rev_count', 'watchdog', 'normal_mpacs')
    take('HHHH', 'stall_val', 'stall_count', 'joy_vel', 'joy_rvel')
    take('HHHHHHH', 'rotvel_max', 'transvel_max', 'rot_accel', 'rot_decel', 'rot_kp', 'rot_kv', 'rot_ki')
    take('HHHHH', 'trans_accel', 'trans_decel', 'trans_kp', 'trans_kv', 'trans_ki')
    take('BBBB', 'front_bumps', 'rear_bumps', 'has_charger', 'sonar_cycle')
    return c


class Robot:
    """The session after OPEN: SIPs in, commands re-sent until their effect shows."""

    def __init__(self, link, sub):
        self.link, self.sub = link, sub
        self.vel = MMPS_PER_VEL_UNIT.get(sub, 1.0)
        self.last = None
        self.config = None

    def pump(self, seconds, on_sip=None):
        for b in self.link.packets(seconds):
            if b[0] in (0x32, 0x33) and len(b) >= 20:
                self.last = sip_fields(b, self.vel)
                if on_sip:
                    on_sip(self.last)
            elif b[0] == 0x20:
                try:
                    self.config = config_fields(b)
                except (ValueError, struct.error):
                    pass  # a short config packet: ask again

    def until(self, cond, resend, deadline_s, period_s=0.25):
        """Calls resend() every period until cond(sip) holds; False after deadline_s."""
        end = time.time() + deadline_s
        while time.time() < end:
            resend()
            self.pump(period_s)
            if self.last is not None and cond(self.last):
                return True
        return False

    def get_config(self):
        self.config = None
        end = time.time() + 5
        while self.config is None and time.time() < end:
            self.link.send(18, 0, note='CONFIG')
            self.pump(0.3)
        return self.config


def cast_cone(o, th, half):
    """Nearest wall point seen within +/-half of heading th from o: the rays along both cone
    edges, towards every corner and every perpendicular foot in the cone, and a fan of rays."""
    def ray(a):
        d = (math.cos(a), math.sin(a))
        best = math.inf
        for poly in SONAR_ROOM:
            for (ax, ay), (bx, by) in zip(poly, poly[1:]):
                ex, ey = bx - ax, by - ay
                den = d[0] * ey - d[1] * ex
                if abs(den) < 1e-12:
                    continue
                fx, fy = ax - o[0], ay - o[1]
                t = (fx * ey - fy * ex) / den
                u = (fx * d[1] - fy * d[0]) / den
                if t > 1e-9 and -1e-9 <= u <= 1 + 1e-9:
                    best = min(best, t)
        return best

    def inside(a):
        return abs(math.remainder(a - th, 2 * math.pi)) <= half + 1e-12
    angles = [th - half, th + half] + [th - half + 2 * half * k / 600 for k in range(601)]
    for poly in SONAR_ROOM:
        for (ax, ay), (bx, by) in zip(poly, poly[1:]):
            angles.append(math.atan2(ay - o[1], ax - o[0]))
            ex, ey = bx - ax, by - ay
            u = -((ax - o[0]) * ex + (ay - o[1]) * ey) / (ex * ex + ey * ey)
            if 0 <= u <= 1:
                angles.append(math.atan2(ay + u * ey - o[1], ax + u * ex - o[0]))
    return min(ray(a) for a in angles if inside(a))


def expected_sonar(sub):
    units = {}
    for line in RINGS[sub].splitlines():
        _, n, x, y, h = line.split()
        units[int(n)] = (float(x) / 1000, float(y) / 1000, math.radians(float(h)))
    rx, ry, rth = SONAR_ROBOT
    out = {}
    for n, (x, y, h) in units.items():
        o = (rx + x * math.cos(rth) - y * math.sin(rth), ry + x * math.sin(rth) + y * math.cos(rth))
        r_mm = cast_cone(o, rth + h, math.radians(SONAR_BEAM_DEG) / 2) * 1000
        out[n] = min(r_mm, SONAR_MAX_MM)
    return out


def run_sonar(robot):
    sub = robot.sub
    if not check(sub in RINGS, 'the probe knows the sonar ring of %s' % sub):
        return
    want = expected_sonar(sub)
    unit = MM_PER_RANGE_UNIT.get(sub, 1.0)
    got = {}
    end = time.time() + 6
    while time.time() < end and len(got) < len(want):
        robot.link.send(0, note='PULSE')
        robot.pump(0.25, lambda s: got.update(s['sonars']))
    check(set(got) == set(want), 'every transducer reported: %d of %d (%s)' %
          (len(set(got) & set(want)), len(want), sorted(set(got) ^ set(want)) or 'none missing'))
    worst = 0
    for n in sorted(want):
        if n in got:
            err = abs(got[n] * unit - want[n])
            worst = max(worst, err)
            ok = err <= max(1.0, unit) + 0.5
            print('   sonar %2d: %6.0f mm, cast %7.1f mm %s' % (n, got[n] * unit, want[n], '' if ok else '<--'))
            if not ok:
                failures.append('sonar %d' % n)
    check(worst <= max(1.0, unit) + 0.5, 'readings match the cone cast within the range resolution '
          '(worst %.1f mm)' % worst)
    c = robot.get_config()
    if check(c is not None, 'config packet received'):
        front = any(n < 8 for n in want)
        rear = any(8 <= n < 16 for n in want)
        check(bool(c['front_sonar']) == front and bool(c['rear_sonar']) == rear,
              'config packet: front sonar %d, rear sonar %d' % (c['front_sonar'], c['rear_sonar']))
        check(c['sonar_cycle'] > 0, 'config packet: sonar cycle %d ms' % c['sonar_cycle'])
    banks = (1 << ((max(want) // 8) + 1)) - 1
    check(robot.until(lambda s: s['banks'] == banks, lambda: None, 2),
          'SIP flags show %d banks on' % bin(banks).count('1'))
    ok = robot.until(lambda s: s['banks'] == 0, lambda: robot.link.send(28, 0, note='SONAR 0'), 3)
    quiet = []
    robot.pump(0.5, lambda s: quiet.append(len(s['sonars'])))
    check(ok and sum(quiet) == 0, 'SONAR 0: banks off, no readings in %d SIPs' % len(quiet))
    ok = robot.until(lambda s: s['banks'] == banks and s['sonars'], lambda: robot.link.send(28, 1, note='SONAR 1'), 3)
    check(ok, 'SONAR 1: readings again')


def run_limits(robot):
    sub = robot.sub
    c = robot.get_config()
    if not check(c is not None, 'config packet received'):
        return
    print('   config: %s' % {k: c[k] for k in ('transvel_top', 'rotvel_top', 'transacc_top', 'rotacc_top',
                                              'transvel_max', 'rotvel_max', 'trans_accel', 'trans_decel',
                                              'rot_accel', 'rot_decel')})
    vmax, rvmax = MAX_VEL[sub]
    check(c['transvel_top'] == vmax and c['rotvel_top'] == rvmax,
          'TransVelTop %d, RotVelTop %d: the model\'s %d mm/s, %d deg/s' % (c['transvel_top'], c['rotvel_top'], vmax, rvmax))
    check(c['transvel_max'] == vmax and c['rotvel_max'] == rvmax, 'TransVelMax, RotVelMax in force are the model\'s')
    acc, dec, racc, rdec, top, rtop = DRIVE[DRIVE_OF[sub]]
    got = (c['trans_accel'], c['trans_decel'], c['rot_accel'], c['rot_decel'], c['transacc_top'], c['rotacc_top'])
    check(got == (acc, dec, racc, rdec, top, rtop), 'accelerations and tops %s: the model\'s %s' %
          (got, (acc, dec, racc, rdec, top, rtop)))
    check(c['transacc_top'] >= max(c['trans_accel'], c['trans_decel']) and
          c['rotacc_top'] >= max(c['rot_accel'], c['rot_decel']), 'no acceleration above its top')


def run_estop(robot):
    c = robot.get_config()
    if not check(c is not None, 'config packet received'):
        return
    top = c['transacc_top']
    mm = MM_PER_UNIT[robot.sub]
    enable = lambda: (robot.link.send(4, 1, note='ENABLE 1'), robot.link.send(11, 500, note='VEL 500'))
    if not check(robot.until(lambda s: s['l'] >= 495 and s['r'] >= 495, enable, 10), 'driving at 500 mm/s'):
        return
    robot.link.send(55, note='ESTOP')
    robot.link.send(55, note='ESTOP')  # twice: one copy may be spoiled on a noisy line
    stopped = robot.until(lambda s: s['l'] == 0 and s['r'] == 0, lambda: None, 5, 0.1)
    robot.pump(0.3)
    # Distance from the last SIP at full speed to rest, on raw 15-bit positions.
    hist = robot.history
    check(stopped, 'stopped after ESTOP')
    full = [k for k, s in enumerate(hist) if s['l'] >= 495 and s['r'] >= 495]
    if not check(bool(full), 'a SIP at full speed before the stop'):
        return
    a, b = hist[full[-1]], hist[-1]
    dx = ((b['x'] - a['x'] + 0x4000) % 0x8000) - 0x4000
    dy = ((b['y'] - a['y'] + 0x4000) % 0x8000) - 0x4000
    dist = math.hypot(dx, dy) * mm
    bound = 500 ** 2 / (2 * top) + 500 * 0.1 + 5  # the stop, one SIP period of travel, rounding
    check(dist <= bound, 'ESTOP from 500 mm/s stopped in %.0f mm (bound %.0f mm at TransAccTop %d)' % (dist, bound, top))


def run_gripper(robot):
    sw = lambda s: s['switches'] if s['switches'] is not None else 0xFF
    grip = lambda s: s['grip'] or 0
    states = [
        ('closed', 2, lambda s: not (sw(s) & 0x30) and grip(s) & 0x02),
        ('lifted', 4, lambda s: not (sw(s) & 0x02) and not (sw(s) & 0x40) and grip(s) & 0x10),
        ('lowered', 5, lambda s: not (sw(s) & 0x02) and not (sw(s) & 0x40) and grip(s) & 0x20),
        ('open', 1, lambda s: not (sw(s) & 0x01) and (sw(s) & 0x30) == 0x30 and grip(s) & 0x01),
    ]
    for name, cmd, cond in states:
        sent = []
        ok = robot.until(cond, lambda: sent or (robot.link.send(33, cmd, note='GRIPPER %d' % cmd), sent.append(1)), 8)
        if not ok:  # the command may have been lost on the line: once more
            ok = robot.until(cond, lambda: robot.link.send(33, cmd, note='GRIPPER %d' % cmd), 8, 1.0)
        s = robot.last or {}
        check(ok, 'gripper %s: switches 0x%02x, GRIPSTATE 0x%02x' % (name, sw(s) if s else 0, grip(s) if s else 0))


# The classic wander behaviour on sonar alone: ahead at 300 mm/s; when a front transducer reads
# under 0.5 m, stop and turn away from the nearer side until the front is clear (0.7 m).
WANDER_FRONT = {'p3dx-sh': (1, 2, 3, 4, 5, 6), 'p3at': (1, 2, 3, 4, 5, 6)}


def run_wander(robot, seconds=120):
    front = WANDER_FRONT.get(robot.sub, (1, 2, 3, 4, 5, 6))
    link, ranges = robot.link, {}
    state = {'turning': 0, 'sips': 0, 'stops': 0}
    unit = MM_PER_RANGE_UNIT.get(robot.sub, 1.0)
    def on_sip(s):
        state['sips'] += 1
        for n, r in s['sonars'].items():
            ranges[n] = r * unit
    link.send(4, 1, note='ENABLE 1')
    while state['sips'] < seconds * 10:  # SIPs come every 100 ms of simulated time
        robot.pump(0.05, on_sip)
        near = min(ranges.get(n, 5000) for n in front)
        left = min(ranges.get(n, 5000) for n in front[:len(front) // 2])
        right = min(ranges.get(n, 5000) for n in front[len(front) // 2:])
        if state['turning'] and near > 700:
            state['turning'] = 0
        elif not state['turning'] and near < 500:
            state['turning'] = -1 if left < right else 1
            state['stops'] += 1
        if state['turning']:
            link.send(11, 0, note='VEL 0')
            link.send(21, 40 * state['turning'], note='RVEL')
        else:
            link.send(21, 0, note='RVEL 0')
            link.send(11, 300, note='VEL 300')
        link.send(4, 1, note='ENABLE 1')
    link.send(29, note='STOP')
    check(state['sips'] >= seconds * 10, 'wandered %d s of simulated time on sonar alone, %d stops for obstacles'
          % (state['sips'] // 10, state['stops']))
    check(state['stops'] > 0, 'the wander met obstacles and turned away')


def run_basic(robot):
    link, sub = robot.link, robot.sub
    robot.get_config()
    robot.pump(0.5)
    check(robot.last is not None, 'SIPs stream after OPEN')
    if robot.last is None:
        return
    s0 = robot.last
    print('   SIP: x=%(x)d y=%(y)d units th=%(th)d battery=%(batt).1f V' % s0)
    go = lambda: (link.send(4, 1, note='ENABLE 1'), link.send(11, 300, note='VEL 300'))
    ok = robot.until(lambda s: s['x'] - s0['x'] > 150 and s['enabled'] and abs(s['l'] - 300) < 15
                     and abs(s['r'] - 300) < 15, go, 6, 0.2)
    last = robot.last
    check(ok, 'robot drove forward: x %d -> %d units, wheels %d/%d mm/s' % (s0['x'], last['x'], last['l'], last['r']))
    ok = robot.until(lambda s: s['l'] > s['r'] + 50, lambda: link.send(21, -40, note='RVEL -40'), 3, 0.2)
    check(ok, 'turning clockwise: left wheel %d > right %d mm/s' % (robot.last['l'], robot.last['r']))
    ok = robot.until(lambda s: s['l'] == 0 and s['r'] == 0, lambda: link.send(29, note='STOP'), 4, 0.2)
    robot.pump(0.3)
    before = robot.last
    # MOVE is in millimetres on the wire; the SIPs report the distance in the subtype's units.
    moved = lambda s: math.hypot(((s['x'] - before['x'] + 0x4000) % 0x8000) - 0x4000,
                                 ((s['y'] - before['y'] + 0x4000) % 0x8000) - 0x4000) * MM_PER_UNIT[sub]
    sent = []
    def move():
        # Sent again only when the robot shows no motion 0.75 s after it: a lost MOVE.
        if not sent or (len(sent) >= 3 and moved(robot.last) < 5):
            link.send(8, 500, note='MOVE 500')
            sent.clear()
        sent.append(1)
        link.send(0, note='PULSE')
    robot.until(lambda s: moved(s) > 490 and s['l'] == 0 and s['r'] == 0, move, 8)
    robot.pump(0.5)
    d = moved(robot.last)
    check(abs(d - 500) < 25, 'MOVE 500 mm reported as %.1f mm (units of %s mm)' % (d, MM_PER_UNIT[sub]))
    ok = robot.until(lambda s: s['grip'] is not None and s['grip'] & 0x02,
                     lambda: link.send(33, 2, note='GRIPPER 2'), 6, 1.0)
    check(ok, 'gripper reports closed (GRIPSTATE 0x%02x)' % (robot.last['grip'] or 0))
    check(abs(robot.last['l']) < 5 and abs(robot.last['r']) < 5, 'stopped')


def close(robot):
    link = robot.link
    link.send(4, 0, note='ENABLE 0')
    quiet = False
    for _ in range(5):  # CLOSE again while SIPs still come: the first may have been lost
        link.send(2, note='CLOSE')
        link.sips(0.4)
        time.sleep(0.2)
        if not link.sips(0.4):
            quiet = True
            break
    check(quiet, 'SIPs stop after CLOSE')


def handshake(link):
    reply = None
    for sync in (0, 1, 2):
        link.send(sync, note='SYNC%d' % sync)
        reply = next(link.packets(1.0), None)
        if not check(reply is not None and reply[0] == sync, 'SYNC%d echoed' % sync):
            return None
    parts = reply[1:].split(b'\0')
    if not check(len(parts) >= 3, 'SYNC2 reply names the robot'):
        return None
    print('   robot identity: %s / %s / %s' % (parts[0].decode(), parts[1].decode(), parts[2].decode()))
    return parts[2].decode()


def main():
    args = [a for a in sys.argv[1:]]
    checks = ['basic']
    if '--checks' in args:
        k = args.index('--checks')
        checks = args[k + 1].split(',')
        del args[k:k + 2]
    link = Link(args[0])
    sub = handshake(link)
    if sub is None:
        print('%d failed' % len(failures))
        sys.exit(1)
    if len(args) > 1:
        check(sub == args[1], 'subtype is %s' % args[1])
    if not check(sub in MM_PER_UNIT, 'subtype %s has known units (%s mm per unit)' % (sub, MM_PER_UNIT.get(sub))):
        sys.exit(1)
    link.send(1, note='OPEN')  # once
    robot = Robot(link, sub)
    robot.history = []
    orig = robot.pump
    def pump(seconds, on_sip=None):
        def both(s):
            robot.history.append(s)
            if on_sip:
                on_sip(s)
        orig(seconds, both)
    robot.pump = pump
    for name in checks:
        print('== %s' % name)
        {'basic': run_basic, 'limits': run_limits, 'sonar': run_sonar, 'estop': run_estop,
         'gripper': run_gripper, 'wander': run_wander}[name](robot)
    close(robot)
    print('   %d damaged or false packet headers skipped' % link.bad)
    print('%d failed' % len(failures) if failures else 'all passed')
    sys.exit(1 if failures else 0)


if __name__ == '__main__':
    main()
