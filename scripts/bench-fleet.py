#!/usr/bin/python3
"""Fleet scale on one machine: N simulated VDA 5050 vehicles (waymark-agent --vda5050) and one
subscriber on one mosquitto broker, each vehicle's cameras at --fps (5 by default, to leave the
machine to the fleet). For each N it prints the message rate, the latency from a vehicle's
timestamp to the subscriber (visualization and state, p50 and p99), the broker's CPU and RSS, and
the vehicles' mean CPU. A benchmark, not a test.

With --console WAYMARK, the console watches the fleet too (waymark --fleet, under Xvfb, on its own
simulator): its CPU and RSS, and the state latency from each vehicle to the console (p50, p99, from
its --measure line).

usage: scripts/bench-fleet.py WAYMARK_AGENT [N ...] [--seconds S] [--fps F] [--console WAYMARK]
       (e.g. scripts/bench-fleet.py build/app/waymark-agent 5 10 20 --console build/app/waymark)
"""
import argparse
import datetime
import json
import os
import socket
import subprocess
import tempfile
import threading
import time

import paho.mqtt.client as mqtt

CLK = os.sysconf("SC_CLK_TCK")


def cpu_s(pid):
    with open(f"/proc/{pid}/stat") as f:
        parts = f.read().rsplit(")", 1)[1].split()
    return (int(parts[11]) + int(parts[12])) / CLK


def rss_mb(pid):
    with open(f"/proc/{pid}/status") as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return int(line.split()[1]) / 1024
    return 0


def pct(xs, p):
    xs = sorted(xs)
    return xs[min(len(xs) - 1, int(p / 100 * len(xs)))] if xs else float("nan")


def run(agent, n, seconds, fps, console=None):
    work = tempfile.mkdtemp(prefix="bench-fleet-")
    s = socket.socket()
    s.bind(("127.0.0.1", 0))
    port = s.getsockname()[1]
    s.close()
    conf = os.path.join(work, "mosquitto.conf")
    with open(conf, "w") as f:
        f.write(f"listener {port} 127.0.0.1\nallow_anonymous true\npersistence false\n")
    broker = subprocess.Popen(["/usr/sbin/mosquitto", "-c", conf], stdout=subprocess.DEVNULL,
                              stderr=subprocess.DEVNULL)
    time.sleep(0.5)
    token = os.path.join(work, "token")
    with open(os.open(token, os.O_WRONLY | os.O_CREAT, 0o600), "w") as f:
        f.write("bench-fleet-token\n")
    agents = [subprocess.Popen([agent, "--listen", "127.0.0.1:0", "--token-file", token, "--fps", str(fps),
                                "--record-dir", os.path.join(work, "rec"), "--vda5050",
                                f"mqtt://127.0.0.1:{port}", "--serial-number", f"bench-{i:02d}"],
                               stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL) for i in range(n)]
    lock = threading.Lock()
    lat = {"visualization": [], "state": []}
    sizes = {"visualization": [], "state": []}
    online = set()
    counting = threading.Event()
    count = [0]

    def on_message(_c, _u, m):
        now = time.time()
        parts = m.topic.split("/")
        topic = parts[-1]
        msg = json.loads(m.payload)
        with lock:
            if topic == "connection" and msg["connectionState"] == "ONLINE":
                online.add(parts[3])
            if counting.is_set():
                count[0] += 1
                if topic in lat:
                    t = datetime.datetime.strptime(msg["timestamp"], "%Y-%m-%dT%H:%M:%S.%fZ").replace(
                        tzinfo=datetime.timezone.utc).timestamp()
                    lat[topic].append((now - t) * 1000)
                    sizes[topic].append(len(m.payload))

    sub = mqtt.Client(client_id="bench-master")
    sub.on_message = on_message
    sub.on_connect = lambda c, *_: c.subscribe("uagv/v2/+/+/#", qos=0)
    sub.connect("127.0.0.1", port)
    sub.loop_start()
    end = time.time() + 120
    while len(online) < n and time.time() < end:  # (0 vehicles: the console's own baseline)
        time.sleep(0.2)
    console_proc, console_pid = None, None
    if console:
        env = dict(os.environ, XDG_CONFIG_HOME=os.path.join(work, "xdg"))
        console_proc = subprocess.Popen(
            ["xvfb-run", "-a", "-s", "-screen 0 1600x1000x24", console, "--fleet",
             f"mqtt://127.0.0.1:{port}", "--measure", str(seconds + 2)],
            stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, env=env, text=True)
        for _ in range(200):
            out = subprocess.run(["pgrep", "-f", f"^{console} --fleet mqtt://127.0.0.1:{port}"],
                                 capture_output=True, text=True).stdout.split()
            if out:
                console_pid = int(out[0])
                break
            time.sleep(0.1)
    time.sleep(3)  # the simulators settle
    watched = agents + [broker]
    c0 = {p.pid: cpu_s(p.pid) for p in watched}
    if console_pid:
        c0[console_pid] = cpu_s(console_pid)
    counting.set()
    t0 = time.time()
    # A stateRequest to each vehicle in turn, one a second each, for states to time (an idle
    # vehicle sends one only every 30 s).
    k = 0
    while time.time() - t0 < seconds:
        for i in range(n):
            req = {"headerId": k, "timestamp": datetime.datetime.utcnow().isoformat()[:22] + "Z",
                   "version": "2.1.0", "manufacturer": "waymark", "serialNumber": f"bench-{i:02d}",
                   "actions": [{"actionType": "stateRequest", "actionId": f"s{k}", "blockingType": "NONE"}]}
            sub.publish(f"uagv/v2/waymark/bench-{i:02d}/instantActions", json.dumps(req))
            time.sleep(1.0 / n)
        k += 1
    counting.clear()
    dt = time.time() - t0
    c1 = {p.pid: cpu_s(p.pid) for p in watched}
    console_line = ""
    if console_pid:
        console_cpu = (cpu_s(console_pid) - c0[console_pid]) / dt * 100
        console_rss = rss_mb(console_pid)
        m = json.loads(console_proc.communicate(timeout=60)[0].strip().splitlines()[-1])
        console_line = (f"; console: CPU {console_cpu:.0f} % RSS {console_rss:.0f} MB, "
                        f"{m['fleet_vehicles']} vehicles, {m['fleet_messages_per_s']:.0f} msg/s, "
                        f"state latency p50 {m['fleet_state_latency_p50_ms']:.1f} ms "
                        f"p99 {m['fleet_state_latency_p99_ms']:.1f} ms ({m['fleet_states']}), "
                        f"UI stall max {m['ui_max_stall_ms']:.0f} ms")
    broker_cpu = (c1[broker.pid] - c0[broker.pid]) / dt * 100
    agent_cpu = sum(c1[p.pid] - c0[p.pid] for p in agents) / dt / max(n, 1) * 100
    broker_rss = rss_mb(broker.pid)
    sub.loop_stop()
    for p in agents:
        p.terminate()
    for p in agents:
        p.wait(30)
    broker.terminate()
    broker.wait(10)
    with lock:
        v, st = lat["visualization"], lat["state"]
        print(f"{n:3d} vehicles ({len(online)} online): {count[0] / dt:7.1f} msg/s; "
              f"visualization latency p50 {pct(v, 50):.1f} ms p99 {pct(v, 99):.1f} ms ({len(v)}); "
              f"state p50 {pct(st, 50):.1f} ms p99 {pct(st, 99):.1f} ms ({len(st)}); "
              f"size visualization {pct(sizes['visualization'], 50)} B, state {pct(sizes['state'], 50)} B; "
              f"broker CPU {broker_cpu:.1f} % RSS {broker_rss:.1f} MB; vehicle CPU {agent_cpu:.0f} % each"
              f"{console_line}",
              flush=True)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("agent")
    ap.add_argument("n", nargs="*", type=int, default=[5, 10, 20])
    ap.add_argument("--seconds", type=float, default=30)
    ap.add_argument("--fps", type=int, default=5)
    ap.add_argument("--console")
    a = ap.parse_args()
    print(f"{os.cpu_count()} cores; each vehicle a waymark-agent on the simulator, cameras at {a.fps} fps; "
          f"{a.seconds:.0f} s measured per fleet", flush=True)
    for n in a.n:
        run(a.agent, n, a.seconds, a.fps, a.console)


if __name__ == "__main__":
    main()
