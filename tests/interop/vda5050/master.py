#!/usr/bin/python3
"""A VDA 5050 (2.1) master control written apart from Waymark's vehicle, from the standard's text
(../shared/vda5050/VDA5050_EN.md), with Debian's paho-mqtt. It starts its own mosquitto broker on a
free port, a waymark-agent on the simulator as the vehicle (connected through a TCP relay this
script can cut, to break the vehicle's link), and tasks it:

  1. factsheetRequest; a malformed order (validationError); an order with an action the vehicle
     lacks (orderError);
  2. a 6-node order across the default world (base of 4 nodes, horizon of 2); startPause and
     stopPause on the way; an update that releases the horizon and extends it; an older update
     (orderUpdateError); `pick` at the node before the wall target (a HARD action); a last
     update to the end;
  3. a new order, cancelled mid-edge (cancelOrder), then cancelOrder again (noOrderToCancel);
  4. an order whose base ends before its horizon: the vehicle's link to the broker is cut
     (the broker publishes its last will CONNECTIONBROKEN), restored (ONLINE), then the broker
     itself is killed and started again; the vehicle reports again, and stands at the end of its
     released base, its horizon untouched;
  5. SIGTERM: connection OFFLINE;
  6. over TLS: a second broker with a certificate from a CA of this script's, a second vehicle
     with --vda5050 mqtts://… --vda-ca: ONLINE and a valid state, read over TLS.

Every message the vehicle publishes is validated against the standard's own JSON schemas
(python3-jsonschema, draft 2020-12), and so is every message this master sends. The states are
checked against the standard's rules: headerIds per topic, node and edge states (what is left,
in sequence, the base before the horizon), action status transitions, lastNodeId and its
sequence, `driving` and `paused`.

usage: master.py WAYMARK_AGENT SCHEMA_DIR
"""
import getpass
import json
import math
import os
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import threading
import time
import uuid

import jsonschema
import paho.mqtt.client as mqtt

AGENT, SCHEMAS = sys.argv[1], sys.argv[2]
MANUFACTURER, SERIAL = "waymark", "interop-01"
BASE = f"uagv/v2/{MANUFACTURER}/{SERIAL}"
LIMIT_S = float(os.environ.get("VDA_STEP_LIMIT_S", "400"))  # one step's cap: a hang, not a timing
failures = []


def fail(why):
    failures.append(why)
    print("FAIL:", why, flush=True)


def free_port():
    s = socket.socket()
    s.bind(("127.0.0.1", 0))
    p = s.getsockname()[1]
    s.close()
    return p


def stamp():
    t = time.time()
    return time.strftime("%Y-%m-%dT%H:%M:%S", time.gmtime(t)) + ".%02dZ" % int((t % 1) * 100)


# --- The schemas ---
validators = {}
for name in ["order", "instantActions", "state", "visualization", "connection", "factsheet"]:
    with open(os.path.join(SCHEMAS, name + ".schema")) as f:
        schema = json.load(f)
    jsonschema.Draft202012Validator.check_schema(schema)
    validators[name] = jsonschema.Draft202012Validator(schema)


def validate(topic, msg):
    errs = sorted(validators[topic].iter_errors(msg), key=lambda e: list(e.path))
    for e in errs[:3]:
        fail(f"{topic} #{msg.get('headerId')}: {'/'.join(map(str, e.path))}: {e.message}")
    return not errs


# --- The broker, and a relay between it and the vehicle that this script can cut ---
work = tempfile.mkdtemp(prefix="vda-master-")
broker_port, relay_port = free_port(), free_port()
conf = os.path.join(work, "mosquitto.conf")
with open(conf, "w") as f:
    f.write(f"listener {broker_port} 127.0.0.1\nallow_anonymous true\npersistence false\n")
broker = None


def wait_port(port):
    for _ in range(100):
        try:
            socket.create_connection(("127.0.0.1", port), timeout=1).close()
            return
        except OSError:
            time.sleep(0.1)
    raise SystemExit(f"mosquitto did not start on port {port}")


def start_broker():
    global broker
    if not shutil.which("mosquitto"):
        raise SystemExit("mosquitto is not installed (scripts/packages.txt installs it)")
    broker = subprocess.Popen(["mosquitto", "-c", conf], stdout=open(os.path.join(work, "broker.log"), "a"),
                              stderr=subprocess.STDOUT)
    wait_port(broker_port)


class Relay(threading.Thread):
    """TCP relay vehicle -> broker. cut() closes every connection and refuses new ones."""

    def __init__(self):
        super().__init__(daemon=True)
        self.lsock = socket.socket()
        self.lsock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        self.lsock.bind(("127.0.0.1", relay_port))
        self.lsock.listen(8)
        self.open = True
        self.pairs = []
        self.lock = threading.Lock()

    def run(self):
        while True:
            c, _ = self.lsock.accept()
            with self.lock:
                if not self.open:
                    c.close()
                    continue
                try:
                    b = socket.create_connection(("127.0.0.1", broker_port))
                except OSError:
                    c.close()
                    continue
                self.pairs.append((c, b))
            for s, d in ((c, b), (b, c)):
                threading.Thread(target=self.pump, args=(s, d), daemon=True).start()

    @staticmethod
    def pump(s, d):
        try:
            while True:
                data = s.recv(65536)
                if not data:
                    break
                d.sendall(data)
        except OSError:
            pass
        for x in (s, d):
            try:
                x.shutdown(socket.SHUT_RDWR)
            except OSError:
                pass

    def cut(self, refuse=True):
        with self.lock:
            self.open = not refuse
            for c, b in self.pairs:
                for x in (c, b):
                    try:
                        x.shutdown(socket.SHUT_RDWR)
                        x.close()
                    except OSError:
                        pass
            self.pairs = []

    def restore(self):
        with self.lock:
            self.open = True


# --- What the vehicle says, checked as it comes ---
class Watch:
    def __init__(self):
        self.cv = threading.Condition()
        self.msgs = {t: [] for t in ["state", "visualization", "connection", "factsheet"]}
        self.last_header = {}
        self.action_status = {}
        self.last_state = None
        self.order_seq = {}  # orderId -> highest lastNodeSequenceId seen

    def on_message(self, _c, _u, m):
        topic = m.topic.rsplit("/", 1)[-1]
        if topic not in self.msgs:
            return
        try:
            msg = json.loads(m.payload)
        except ValueError:
            fail(f"{topic}: not JSON")
            return
        validate(topic, msg)
        if msg.get("manufacturer") != MANUFACTURER or msg.get("serialNumber") != SERIAL:
            fail(f"{topic}: header names {msg.get('manufacturer')}/{msg.get('serialNumber')}")
        hid = msg.get("headerId", -1)
        prev = self.last_header.get(topic)
        # Retained messages come again at every (re)subscription; the others only move on. The
        # last will was made at connect time: its headerId is old by design (6.14).
        will = topic == "connection" and msg.get("connectionState") == "CONNECTIONBROKEN"
        # connection is QoS 1, at least once: a message the broker did not acknowledge before it
        # died comes again after the reconnect, with its own headerId.
        again = topic == "connection" and hid == prev
        if will or again:
            pass
        elif prev is not None and hid <= prev and not m.retain:
            fail(f"{topic}: headerId {hid} after {prev}")
        if not will and (not m.retain or prev is None or hid > prev):
            self.last_header[topic] = max(hid, prev if prev is not None else -1)
        if topic == "state":
            self.check_state(msg)
        with self.cv:
            self.msgs[topic].append((time.monotonic(), msg))
            if topic == "state":
                self.last_state = msg
            self.cv.notify_all()

    def check_state(self, s):
        # Node and edge states: what is left, after lastNodeSequenceId, alternating node/edge, base
        # before horizon.
        last = s["lastNodeSequenceId"]
        seqs = sorted([(n["sequenceId"], "n", n["released"]) for n in s["nodeStates"]] +
                      [(e["sequenceId"], "e", e["released"]) for e in s["edgeStates"]])
        for i, (q, kind, rel) in enumerate(seqs):
            if q <= last and kind == "n":
                fail(f"state #{s['headerId']}: node state {q} at or before lastNodeSequenceId {last}")
            if i > 0 and q != seqs[i - 1][0] + 1:
                fail(f"state #{s['headerId']}: node/edge sequence has a gap at {q}")
            if i > 0 and rel and not seqs[i - 1][2]:
                fail(f"state #{s['headerId']}: released {kind} {q} after the horizon began")
            if q % 2 != (0 if kind == "n" else 1):
                fail(f"state #{s['headerId']}: {kind} with sequenceId {q}")
        if s["orderId"]:
            hi = self.order_seq.get(s["orderId"], -1)
            if last < hi:
                fail(f"state #{s['headerId']}: lastNodeSequenceId went back {hi} -> {last}")
            self.order_seq[s["orderId"]] = max(hi, last)
        # Action states only move forward: WAITING -> INITIALIZING -> RUNNING -> FINISHED|FAILED.
        rank = {"WAITING": 0, "INITIALIZING": 1, "RUNNING": 2, "PAUSED": 2, "FINISHED": 3, "FAILED": 3}
        for a in s["actionStates"]:
            old = self.action_status.get(a["actionId"])
            if old and (rank[a["actionStatus"]] < rank[old] or (rank[old] == 3 and a["actionStatus"] != old)):
                fail(f"state #{s['headerId']}: action {a['actionId']} went {old} -> {a['actionStatus']}")
            self.action_status[a["actionId"]] = a["actionStatus"]
        # Paused, with the pause done: the vehicle does not drive.
        pause_done = any(a["actionType"] == "startPause" and a["actionStatus"] == "FINISHED"
                         and self.pausing == a["actionId"] for a in s["actionStates"])
        if s.get("paused") and pause_done and s["driving"]:
            fail(f"state #{s['headerId']}: driving while paused")

    pausing = None

    def wait(self, what, pred, limit=LIMIT_S):
        """Waits for a state (or any message, pred gets the Watch) that makes pred true."""
        end = time.monotonic() + limit
        with self.cv:
            while True:
                r = pred(self)
                if r:
                    return r
                left = end - time.monotonic()
                if left <= 0:
                    fail(f"never saw: {what}; last state: {json.dumps(self.last_state)[:1500]}")
                    raise SystemExit(finish(1))
                self.cv.wait(min(left, 1.0))

    def count(self, topic):
        return len(self.msgs[topic])


watch = Watch()
headers = {"order": 0, "instantActions": 0}


def send(topic, body):
    msg = {"headerId": headers[topic], "timestamp": stamp(), "version": "2.1.0",
           "manufacturer": MANUFACTURER, "serialNumber": SERIAL}
    headers[topic] += 1
    raw = body.pop("_raw", False)
    msg.update(body)
    if topic in validators and not raw:
        validate(topic, msg)  # this master's own messages follow the schema too
    master.publish(f"{BASE}/{topic}", json.dumps(msg), qos=0)
    return msg


def instant(action_type, params=None, blocking="NONE"):
    aid = f"{action_type}-{uuid.uuid4().hex[:8]}"
    a = {"actionType": action_type, "actionId": aid, "blockingType": blocking}
    if params:
        a["actionParameters"] = [{"key": k, "value": v} for k, v in params.items()]
    send("instantActions", {"actions": [a]})
    return aid


def node(nid, seq, x, y, released, actions=(), theta=None, dev=None):
    pos = {"x": x, "y": y, "mapId": "default"}
    if theta is not None:
        pos["theta"] = theta
    if dev is not None:
        pos["allowedDeviationXY"] = dev
    return {"nodeId": nid, "sequenceId": seq, "released": released, "nodePosition": pos,
            "actions": list(actions)}


def edge(a, b, released):
    return {"edgeId": f"e-{a['nodeId']}-{b['nodeId']}", "sequenceId": a["sequenceId"] + 1,
            "released": released, "startNodeId": a["nodeId"], "endNodeId": b["nodeId"], "actions": []}


def order(order_id, update_id, nodes):
    edges = [edge(nodes[i], nodes[i + 1], nodes[i + 1]["released"]) for i in range(len(nodes) - 1)]
    return send("order", {"orderId": order_id, "orderUpdateId": update_id, "nodes": nodes, "edges": edges})


def state():
    return watch.last_state


def action(s, aid):
    for a in s["actionStates"]:
        if a["actionId"] == aid:
            return a
    return None


def status_is(aid, *statuses):
    return lambda w: w.last_state and action(w.last_state, aid) and \
        action(w.last_state, aid)["actionStatus"] in statuses and w.last_state


def error_of(kind):
    return lambda w: w.last_state and any(e["errorType"] == kind for e in w.last_state["errors"]) and w.last_state


def here():
    """The vehicle's position from its latest visualization (the state comes on events only)."""
    with watch.cv:
        p = watch.msgs["visualization"][-1][1]["agvPosition"] if watch.msgs["visualization"] \
            else state()["agvPosition"]
    return p["x"], p["y"]


def moved_from(x0, y0, d):
    def pred(w):
        if not w.msgs["visualization"]:
            return False
        p = w.msgs["visualization"][-1][1]["agvPosition"]
        return math.hypot(p["x"] - x0, p["y"] - y0) > d
    return pred


agent = None


def finish(rc):
    if agent and agent.poll() is None:
        agent.send_signal(signal.SIGTERM)
        try:
            agent.wait(20)
        except subprocess.TimeoutExpired:
            agent.kill()
    if broker and broker.poll() is None:
        broker.terminate()
    if failures:
        print(f"{len(failures)} failures", flush=True)
        for p in ["agent.err"]:
            try:
                print(open(os.path.join(work, p)).read()[-3000:])
            except OSError:
                pass
        return 1
    return rc


# --- Start: the broker, the relay, the master's client, the vehicle ---
start_broker()
relay = Relay()
relay.start()
master = mqtt.Client(client_id="independent-master", clean_session=True)
master.on_message = watch.on_message
master.on_connect = lambda c, *_: c.subscribe(f"{BASE}/#", qos=1)
master.reconnect_delay_set(0.2, 1)
master.connect("127.0.0.1", broker_port, keepalive=10)
master.loop_start()

token = os.path.join(work, "token")
with open(os.open(token, os.O_WRONLY | os.O_CREAT, 0o600), "w") as f:
    f.write("vda-" + uuid.uuid4().hex + "\n")
agent = subprocess.Popen([AGENT, "--listen", "127.0.0.1:0", "--token-file", token, "--record-dir",
                          os.path.join(work, "rec"), "--vda5050", f"mqtt://127.0.0.1:{relay_port}",
                          "--manufacturer", MANUFACTURER, "--serial-number", SERIAL],
                         stdout=open(os.path.join(work, "agent.out"), "w"),
                         stderr=open(os.path.join(work, "agent.err"), "w"))

print("1. connection, factsheet, a localized state", flush=True)
watch.wait("connection ONLINE", lambda w: w.msgs["connection"] and
           w.msgs["connection"][-1][1]["connectionState"] == "ONLINE")
watch.wait("a factsheet", lambda w: w.count("factsheet") > 0)
watch.wait("a state with positionInitialized", lambda w: w.last_state and
           w.last_state["agvPosition"]["positionInitialized"])
facts = watch.msgs["factsheet"][-1][1]
kinds = {a["actionType"] for a in facts["protocolFeatures"]["agvActions"]}
for k in ["pick", "drop", "cancelOrder", "startPause", "stopPause", "initPosition", "stateRequest", "factsheetRequest"]:
    if k not in kinds:
        fail(f"factsheet lacks {k}")
n_facts = watch.count("factsheet")
aid = instant("factsheetRequest")
watch.wait("factsheetRequest FINISHED", status_is(aid, "FINISHED"))
watch.wait("a factsheet after factsheetRequest", lambda w: w.count("factsheet") > n_facts)
aid = instant("stateRequest")
watch.wait("stateRequest FINISHED", status_is(aid, "FINISHED"))
vis0 = watch.count("visualization")
watch.wait("visualization messages", lambda w: w.count("visualization") >= vis0 + 5)

# A malformed order: two nodes, no edge.
x0, y0 = here()
send("order", {"orderId": "bad", "orderUpdateId": 0, "_raw": True,
               "nodes": [node("a", 0, x0, y0, True), node("b", 2, 2.0, 1.0, True)], "edges": []})
watch.wait("validationError", error_of("validationError"))
# An action the vehicle does not have.
order("lacks", 0, [node("a", 0, x0, y0, True),
                   node("b", 2, 2.0, 1.0, True, [{"actionType": "startCharging", "actionId": "c1",
                                                  "blockingType": "HARD"}])])
watch.wait("orderError", error_of("orderError"))
if state()["orderId"] in ("bad", "lacks"):
    fail("a refused order was taken")

print("2. a 6-node order: base of 4, horizon of 2", flush=True)
x0, y0 = here()
o1 = [node("start", 0, x0, y0, True), node("n1", 2, 2.4, 1.0, True), node("n2", 4, 3.8, 1.0, True),
      node("n3", 6, 3.8, 2.2, True), node("n4", 8, 4.8, 2.2, False), node("n5", 10, 5.3, 1.5, False)]
order("o1", 0, o1)
s = watch.wait("order o1 taken", lambda w: w.last_state and w.last_state["orderId"] == "o1" and w.last_state)
if s["lastNodeId"] != "start" or [n["nodeId"] for n in s["nodeStates"]] != ["n1", "n2", "n3", "n4", "n5"]:
    fail(f"after o1: lastNodeId {s['lastNodeId']}, nodeStates {[n['nodeId'] for n in s['nodeStates']]}")
if s["errors"]:
    fail(f"errors stayed after an order was accepted: {s['errors']}")
watch.wait("driving towards n1", lambda w: w.last_state["driving"])
pause = instant("startPause")
watch.pausing = pause
watch.wait("startPause FINISHED, paused, not driving",
           lambda w: action(w.last_state, pause) and action(w.last_state, pause)["actionStatus"] == "FINISHED"
           and w.last_state["paused"] and not w.last_state["driving"])
vis = watch.count("visualization")
watch.wait("10 visualizations while paused", lambda w: w.count("visualization") >= vis + 10)
for _, v in watch.msgs["visualization"][vis:vis + 10]:
    if abs(v["velocity"]["vx"]) > 0.02:
        fail(f"moving while paused: vx {v['velocity']['vx']}")
resume = instant("stopPause")
watch.wait("stopPause FINISHED and driving again",
           lambda w: action(w.last_state, resume) and action(w.last_state, resume)["actionStatus"] == "FINISHED"
           and not w.last_state["paused"] and w.last_state["driving"])
watch.wait("n2 traversed", lambda w: w.last_state["lastNodeId"] == "n2")
# The update: stitched at the decision point n3, the horizon released, a pick before the wall
# target, and a new horizon.
pick = {"actionType": "pick", "actionId": "pick-cup", "blockingType": "HARD",
        "actionParameters": [{"key": "loadId", "value": "cup"}, {"key": "stationType", "value": "wall"}]}
o1u = [node("n3", 6, 3.8, 2.2, True), node("n4", 8, 4.8, 2.2, True),
       node("n5", 10, 5.3, 1.5, True, [pick], theta=0.0), node("n6", 12, 4.2, 1.5, False)]
order("o1", 1, o1u)
s = watch.wait("update 1 stitched", lambda w: w.last_state["orderUpdateId"] == 1 and w.last_state)
if [n["nodeId"] for n in s["nodeStates"] if n["released"]][-1:] != ["n5"]:
    fail(f"after update 1 the base ends at {[n['nodeId'] for n in s['nodeStates']]}")
if action(s, "pick-cup") is None or action(s, "pick-cup")["actionStatus"] != "WAITING":
    fail("pick-cup is not WAITING after update 1")
order("o1", 0, o1[:4])  # an older update
watch.wait("orderUpdateError for the older update", error_of("orderUpdateError"))
if state()["orderUpdateId"] != 1:
    fail("the older update was taken")
watch.wait("n5 traversed", lambda w: w.last_state["lastNodeId"] == "n5")
watch.wait("pick RUNNING", status_is("pick-cup", "RUNNING", "FINISHED", "FAILED"))
s = watch.wait("pick ended", status_is("pick-cup", "FINISHED", "FAILED"))
if action(s, "pick-cup")["actionStatus"] != "FINISHED":
    fail(f"pick: {action(s, 'pick-cup')}")
elif not s.get("loads"):
    fail("pick FINISHED with no load in the state")
print("   pick:", action(s, "pick-cup").get("resultDescription"), flush=True)
# The last update: stitched at n5 (the base is done, the horizon waits), a drop at n6.
drop = {"actionType": "drop", "actionId": "drop-cup", "blockingType": "HARD", "actionParameters": []}
order("o1", 2, [node("n5", 10, 5.3, 1.5, True, [pick], theta=0.0), node("n6", 12, 4.2, 1.5, True, [drop])])
s = watch.wait("o1 done at n6, the drop ended", lambda w: w.last_state["orderUpdateId"] == 2 and
               w.last_state["lastNodeId"] == "n6" and not w.last_state["nodeStates"] and
               action(w.last_state, "drop-cup") and
               action(w.last_state, "drop-cup")["actionStatus"] in ("FINISHED", "FAILED") and w.last_state)
if s["edgeStates"]:
    fail("edge states left after the order ended")
if action(s, "drop-cup")["actionStatus"] != "FINISHED" or s.get("loads"):
    fail(f"drop: {action(s, 'drop-cup')}, loads {s.get('loads')}")
if action(s, "pick-cup")["actionStatus"] != "FINISHED":
    fail("the stitching node's pick ran again, or changed")
# initPosition: the pose is the ceiling codes'; one where they put the vehicle is taken, one 2 m
# off is refused with where they put it.
x0, y0 = here()
ok = instant("initPosition", {"x": x0, "y": y0, "theta": state()["agvPosition"]["theta"],
                              "mapId": "default", "lastNodeId": "n6"})
watch.wait("initPosition where the codes put it FINISHED", status_is(ok, "FINISHED", "FAILED"))
if action(state(), ok)["actionStatus"] != "FINISHED":
    fail(f"initPosition at the vehicle's own pose: {action(state(), ok)}")
off = instant("initPosition", {"x": x0 + 2.0, "y": y0, "theta": 0.0, "mapId": "default", "lastNodeId": "n6"})
watch.wait("initPosition 2 m off FAILED", status_is(off, "FAILED", "FINISHED"))
if action(state(), off)["actionStatus"] != "FAILED":
    fail("initPosition 2 m from the codes' pose was taken")

print("3. a new order, cancelled mid-edge", flush=True)
x0, y0 = here()
o2 = [node("m0", 0, x0, y0, True), node("m1", 2, 1.2, 1.5, True), node("m2", 4, 1.2, 3.6, True)]
order("o2", 0, o2)
watch.wait("o2 driving", lambda w: w.last_state["orderId"] == "o2" and w.last_state["driving"])
watch.wait("0.5 m along the first edge", moved_from(x0, y0, 0.5))
cancel = instant("cancelOrder")
s = watch.wait("cancelOrder FINISHED", status_is(cancel, "FINISHED", "FAILED"))
if action(s, cancel)["actionStatus"] != "FINISHED":
    fail(f"cancelOrder FAILED with an order running: {action(s, cancel)}")
if s["nodeStates"] or s["edgeStates"] or s["driving"] or s["orderId"] != "o2":
    fail(f"after cancelOrder: nodes {s['nodeStates']}, edges {s['edgeStates']}, driving {s['driving']}, order {s['orderId']}")
if s["lastNodeId"] != "m0" or math.hypot(here()[0] - 1.2, here()[1] - 1.5) < 0.3:
    fail("the vehicle was at m1 already: not cancelled mid-edge")
again = instant("cancelOrder")
watch.wait("a second cancelOrder FAILED", status_is(again, "FAILED"))
watch.wait("noOrderToCancel", error_of("noOrderToCancel"))

print("4. the broker lost: the link cut, then the broker killed", flush=True)
x0, y0 = here()
o3 = [node("k0", 0, x0, y0, True), node("k1", 2, 2.6, 2.0, True), node("k2", 4, 2.6, 1.2, True),
      node("k3", 6, 4.6, 1.2, False)]
order("o3", 0, o3)
watch.wait("o3 driving", lambda w: w.last_state["orderId"] == "o3" and w.last_state["driving"])
n_conn = watch.count("connection")
relay.cut()
watch.wait("the last will: CONNECTIONBROKEN",
           lambda w: any(m["connectionState"] == "CONNECTIONBROKEN" for _, m in w.msgs["connection"][n_conn:]))
n_conn = watch.count("connection")
relay.restore()
watch.wait("ONLINE again", lambda w: any(m["connectionState"] == "ONLINE" for _, m in w.msgs["connection"][n_conn:]))
broker.kill()
broker.wait()
n_states = watch.count("state")
start_broker()
watch.wait("states again after the broker came back", lambda w: w.count("state") > n_states + 1)
s = watch.wait("standing at the end of the base, k2",
               lambda w: w.last_state["lastNodeId"] == "k2" and not w.last_state["driving"] and w.last_state)
if [n["nodeId"] for n in s["nodeStates"]] != ["k3"] or s["nodeStates"][0]["released"]:
    fail(f"at the end of the base: nodeStates {s['nodeStates']}")
vis = watch.count("visualization")
watch.wait("20 more visualizations", lambda w: w.count("visualization") >= vis + 20)
for _, v in watch.msgs["visualization"][vis:]:
    p = v["agvPosition"]
    if math.hypot(p["x"] - 2.6, p["y"] - 1.2) > 0.5:
        fail(f"the vehicle left the end of its base: ({p['x']:.2f}, {p['y']:.2f})")
        break

print("5. SIGTERM: OFFLINE", flush=True)
n_conn = watch.count("connection")
agent.send_signal(signal.SIGTERM)
watch.wait("OFFLINE", lambda w: any(m["connectionState"] == "OFFLINE" for _, m in w.msgs["connection"][n_conn:]))
agent.wait(30)
print("6. over TLS (mqtts://, the broker's certificate from a CA of the test's own)", flush=True)
ssl_dir = os.path.join(work, "tls")
os.makedirs(ssl_dir)
def openssl(*args):
    subprocess.run(["openssl", *args], check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
openssl("req", "-x509", "-newkey", "rsa:2048", "-nodes", "-days", "2", "-subj", "/CN=vda test ca",
        "-keyout", f"{ssl_dir}/ca.key", "-out", f"{ssl_dir}/ca.pem")
openssl("req", "-newkey", "rsa:2048", "-nodes", "-subj", "/CN=127.0.0.1", "-keyout", f"{ssl_dir}/broker.key",
        "-out", f"{ssl_dir}/broker.csr")
with open(f"{ssl_dir}/ext.cnf", "w") as f:
    f.write("subjectAltName=IP:127.0.0.1\n")
openssl("x509", "-req", "-in", f"{ssl_dir}/broker.csr", "-CA", f"{ssl_dir}/ca.pem", "-CAkey", f"{ssl_dir}/ca.key",
        "-CAcreateserial", "-days", "2", "-extfile", f"{ssl_dir}/ext.cnf", "-out", f"{ssl_dir}/broker.pem")
tls_port = free_port()
with open(f"{ssl_dir}/mosquitto.conf", "w") as f:
    # mosquitto started as root reads its certificates as the user "mosquitto" unless told to stay.
    f.write(f"listener {tls_port} 127.0.0.1\nallow_anonymous true\npersistence false\n"
            f"user {getpass.getuser()}\n"
            f"cafile {ssl_dir}/ca.pem\ncertfile {ssl_dir}/broker.pem\nkeyfile {ssl_dir}/broker.key\n")
tls_broker = subprocess.Popen(["mosquitto", "-c", f"{ssl_dir}/mosquitto.conf"],
                              stdout=open(os.path.join(work, "tls-broker.log"), "w"), stderr=subprocess.STDOUT)
wait_port(tls_port)
TLS_BASE = f"uagv/v2/{MANUFACTURER}/tls-01"
tls_msgs = []
tls_cv = threading.Condition()
def on_tls(_c, _u, m):
    msg = json.loads(m.payload)
    topic = m.topic.rsplit("/", 1)[-1]
    if topic in validators:
        validate(topic, msg)
    with tls_cv:
        tls_msgs.append((topic, msg))
        tls_cv.notify_all()
tls_master = mqtt.Client(client_id="independent-master-tls")
tls_master.tls_set(ca_certs=f"{ssl_dir}/ca.pem")
tls_master.on_message = on_tls
tls_master.on_connect = lambda c, *_: c.subscribe(f"{TLS_BASE}/#", qos=1)
tls_master.connect("127.0.0.1", tls_port)
tls_master.loop_start()
tls_agent = subprocess.Popen([AGENT, "--listen", "127.0.0.1:0", "--token-file", token, "--record-dir",
                              os.path.join(work, "rec"), "--fps", "5", "--vda5050", f"mqtts://127.0.0.1:{tls_port}",
                              "--vda-ca", f"{ssl_dir}/ca.pem", "--manufacturer", MANUFACTURER,
                              "--serial-number", "tls-01"],
                             stdout=open(os.path.join(work, "tls-agent.out"), "w"),
                             stderr=open(os.path.join(work, "tls-agent.err"), "w"))
end = time.monotonic() + LIMIT_S
with tls_cv:
    while not (any(t == "connection" and m["connectionState"] == "ONLINE" for t, m in tls_msgs)
               and any(t == "state" for t, m in tls_msgs)):
        if time.monotonic() > end:
            fail("over TLS: no ONLINE and state from the vehicle")
            break
        tls_cv.wait(1.0)
tls_agent.send_signal(signal.SIGTERM)
tls_agent.wait(30)
tls_master.loop_stop()
tls_broker.terminate()
print(f"   over TLS: {len(tls_msgs)} messages from tls-01", flush=True)

print(f"messages: {', '.join(f'{t} {len(v)}' for t, v in watch.msgs.items())}; "
      f"every one valid against the VDA 5050 schemas: {'yes' if not failures else 'no'}", flush=True)
rc = finish(0)
print("PASS" if rc == 0 else "FAIL", flush=True)
sys.exit(rc)
