#!/usr/bin/env python3
"""An ARCOS client written apart from Waymark's C++ one, straight from docs/arcos.md, used to
check that the simulated robot can be driven by software that is not ours: connect, read SIPs,
drive, turn, use the gripper, disconnect. Prints a transcript; exits 1 on any failed check.

It converts with its own table of robot units (from docs/robot-models.md: mm per position unit
by subtype) and checks that a MOVE of 500 mm is reported as 500 mm in the units the robot's
SYNC2 subtype implies.

usage: arcos_probe.py PTY_OR_LINK [EXPECTED_SUBTYPE]
"""
import os, select, struct, sys, termios, time, tty

# mm per XPOS/YPOS unit, by SYNC2 subtype (docs/robot-models.md, DistConvFactor).
MM_PER_UNIT = {'p3dx-sh': 1, 'p3dx': 0.485, 'p3at-sh': 1, 'p3at': 0.465, 'peoplebot-sh': 1,
               'powerbot-sh': 1, 'powerbot': 0.5813, 'amigo-sh': 1, 'amigo': 0.5083,
               'pioneer-lx': 1, 'patrolbot-sh': 1, 'seekurjr': 1, 'p2dx': 0.84, 'p2de': 0.969,
               'p2at': 1.32}
# mm/s per L VEL / R VEL unit (VelConvFactor); every other subtype of the notes has 1.
MMPS_PER_VEL_UNIT = {'amigo': 0.6154}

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
    def send(self, cmd, arg=None, note=''):
        p = packet(cmd, arg)
        os.write(self.fd, p)
        print('-> %-12s %s %s' % (note or cmd, p.hex(' '), '' if arg is None else '(arg %d)' % arg))
    def packets(self, timeout):
        end = time.time() + timeout
        while time.time() < end:
            r, _, _ = select.select([self.fd], [], [], max(0, end - time.time()))
            if r:
                self.buf += os.read(self.fd, 4096)
            while True:
                i = self.buf.find(b'\xfa\xfb')
                if i < 0 or len(self.buf) < i + 3:
                    break
                n = self.buf[i + 2]
                if len(self.buf) < i + 3 + n:
                    break
                body, ck = self.buf[i + 3:i + 1 + n], self.buf[i + 1 + n:i + 3 + n]
                self.buf = self.buf[i + 3 + n:]
                if n >= 3 and checksum(body) == (ck[0] << 8 | ck[1]):
                    yield body

def sip_fields(body, vel_unit=1.0):
    x, y, th, l, r, batt = struct.unpack_from('<HHhhhB', body, 1)
    l, r = round(l * vel_unit), round(r * vel_unit)
    flags = struct.unpack_from('<H', body, 1 + 11 + 2 + 2)[0]
    nson = body[1 + 11 + 2 + 2 + 2 + 1]
    rest = body[20 + 3 * nson:]  # after ID(1) + 19 bytes of fixed fields + sonar readings
    grip = rest[0] if len(rest) >= 1 else None
    digin = rest[3] if len(rest) >= 4 else None
    return dict(x=x & 0x7FFF, y=y & 0x7FFF, th=th, l=l, r=r, batt=batt / 10, enabled=flags & 1,
                grip=grip, digin=digin)

def expect(ok, what):
    print(('ok   ' if ok else 'FAIL ') + what)
    if not ok:
        sys.exit(1)

def main():
    link = Link(sys.argv[1])
    for sync in (0, 1, 2):
        link.send(sync, note='SYNC%d' % sync)
        reply = next(link.packets(1.0), None)
        expect(reply is not None and reply[0] == sync, 'SYNC%d echoed' % sync)
    name, cls, sub = reply[1:].split(b'\0')[:3]
    sub = sub.decode()
    print('   robot identity: %s / %s / %s' % (name.decode(), cls.decode(), sub))
    if len(sys.argv) > 2:
        expect(sub == sys.argv[2], 'subtype is %s' % sys.argv[2])
    expect(sub in MM_PER_UNIT, 'subtype %s has known units (%s mm per unit)' % (sub, MM_PER_UNIT.get(sub)))
    vel = MMPS_PER_VEL_UNIT.get(sub, 1.0)
    link.send(1, note='OPEN')
    link.send(18, 0, note='CONFIG')
    sips = [b for b in link.packets(0.6) if b[0] in (0x32, 0x33)]
    expect(len(sips) >= 4, 'SIPs stream after OPEN (%d in 0.6 s)' % len(sips))
    s0 = sip_fields(sips[-1], vel)
    print('   SIP: x=%(x)d y=%(y)d units th=%(th)d battery=%(batt).1f V' % s0)
    link.send(4, 1, note='ENABLE 1')
    link.send(11, 300, note='VEL 300')
    last = None
    for t in range(6):  # drive 1.2 s, re-sending the motion state as clients do
        for b in link.packets(0.2):
            if b[0] in (0x32, 0x33):
                last = sip_fields(b, vel)
        link.send(11, 300, note='VEL 300')
    expect(last is not None and last['x'] - s0['x'] > 150 and last['enabled']
           and abs(last['l'] - 300) < 15 and abs(last['r'] - 300) < 15,
           'robot drove forward: x %d -> %d units, wheels %d/%d mm/s' % (s0['x'], last['x'], last['l'], last['r']))
    link.send(21, -40, note='RVEL -40')
    for b in link.packets(0.8):
        if b[0] in (0x32, 0x33):
            last = sip_fields(b, vel)
    expect(last['l'] > last['r'], 'turning clockwise: left wheel %d > right %d mm/s' % (last['l'], last['r']))
    link.send(29, note='STOP')
    for b in link.packets(0.6):
        if b[0] in (0x32, 0x33):
            last = sip_fields(b, vel)
    # MOVE is in millimetres on the wire; the SIPs report the distance in the subtype's units.
    before = last
    link.send(8, 500, note='MOVE 500')
    for k in range(12):  # 3 s, feeding the watchdog
        for b in link.packets(0.25):
            if b[0] in (0x32, 0x33):
                last = sip_fields(b, vel)
        link.send(0, note='PULSE')
    dx = ((last['x'] - before['x'] + 0x4000) % 0x8000) - 0x4000
    dy = ((last['y'] - before['y'] + 0x4000) % 0x8000) - 0x4000
    moved = (dx * dx + dy * dy) ** 0.5 * MM_PER_UNIT[sub]
    expect(abs(moved - 500) < 25, 'MOVE 500 mm reported as %.1f mm (%d units of %s mm)' %
           (moved, round((dx * dx + dy * dy) ** 0.5), MM_PER_UNIT[sub]))
    link.send(33, 2, note='GRIPPER 2')  # close
    for b in link.packets(2.6):
        if b[0] in (0x32, 0x33):
            last = sip_fields(b, vel)
    expect(last['grip'] is not None and last['grip'] & 0x02, 'gripper reports closed (GRIPSTATE 0x%02x)' % last['grip'])
    expect(abs(last['l']) < 5 and abs(last['r']) < 5, 'stopped')
    link.send(4, 0, note='ENABLE 0')
    link.send(2, note='CLOSE')
    quiet = [b for b in link.packets(0.5) if b[0] in (0x32, 0x33)]
    time.sleep(0.2)
    quiet = [b for b in link.packets(0.4) if b[0] in (0x32, 0x33)]
    expect(len(quiet) == 0, 'SIPs stop after CLOSE')
    print('1 passed, 0 failed')

if __name__ == '__main__':
    main()
