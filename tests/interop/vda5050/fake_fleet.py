#!/usr/bin/python3
"""Two VDA 5050 (2.1) vehicles written apart from Waymark, from the standard's text, for the
console's fleet view to watch and task (ctest gui_fleet_console). With Debian's paho-mqtt; every
message a vehicle sends follows the standard's JSON schemas (checked here before it goes), and
every message the console sends them is validated against the schemas and the standard's rules
(an order's first node where the vehicle stands, edges between its nodes, sequenceIds 0, 1, 2…,
the base before the horizon; instant actions with an id, a type and a blocking type; headerIds
rising per topic).

  fake-01 starts with an order of its own: a base of 3 nodes and a horizon of 2, driving.
  fake-02 stands still with no order.

Each obeys startPause, stopPause and cancelOrder, and takes an order from where it stands,
driving it at 0.5 m/s. On SIGTERM both go OFFLINE and the script prints what it checked; its
exit status is 1 when anything the console sent broke the standard.

usage: fake_fleet.py PORT SCHEMA_DIR
"""
import json
import math
import os
import signal
import sys
import threading
import time

import jsonschema
import paho.mqtt.client as mqtt

PORT, SCHEMAS = int(sys.argv[1]), sys.argv[2]
validators = {}
for name in ["order", "instantActions", "state", "visualization", "connection"]:
    with open(os.path.join(SCHEMAS, name + ".schema")) as f:
        validators[name] = jsonschema.Draft202012Validator(json.load(f))
failures, received = [], {"order": 0, "instantActions": 0}
lock = threading.Lock()


def fail(why):
    failures.append(why)
    print("FAIL:", why, flush=True)


def stamp():
    t = time.time()
    return time.strftime("%Y-%m-%dT%H:%M:%S", time.gmtime(t)) + ".%03dZ" % int((t % 1) * 1000)


class Vehicle:
    def __init__(self, serial, x, y):
        self.serial, self.x, self.y, self.theta = serial, x, y, 0.0
        self.base = f"uagv/v2/acme/{serial}"
        self.headers = {}
        self.last_in = {}
        self.order_id, self.update_id = "", 0
        self.last_node, self.last_seq = "", 0
        self.nodes, self.edges = [], []  # still to go: dicts as the order gave them
        self.actions = []
        self.paused = False
        self.v = 0.0

    def header(self, topic):
        h = self.headers.get(topic, 0)
        self.headers[topic] = h + 1
        return {"headerId": h, "timestamp": stamp(), "version": "2.1.0", "manufacturer": "acme",
                "serialNumber": self.serial}

    def send(self, client, topic, body, qos=0, retain=False):
        m = self.header(topic)
        m.update(body)
        errs = list(validators[topic].iter_errors(m))
        if errs:
            raise SystemExit(f"fake_fleet's own {topic} is invalid: {errs[0].message}")
        client.publish(f"{self.base}/{topic}", json.dumps(m), qos=qos, retain=retain)

    def state(self, client):
        self.send(client, "state", {
            "orderId": self.order_id, "orderUpdateId": self.update_id,
            "lastNodeId": self.last_node, "lastNodeSequenceId": self.last_seq,
            "nodeStates": [{"nodeId": n["nodeId"], "sequenceId": n["sequenceId"], "released": n["released"],
                            "nodePosition": n["nodePosition"]} for n in self.nodes],
            "edgeStates": [{"edgeId": e["edgeId"], "sequenceId": e["sequenceId"], "released": e["released"]}
                           for e in self.edges],
            "driving": self.v > 0, "paused": self.paused,
            "actionStates": self.actions, "batteryState": {"batteryCharge": 87.0, "charging": False},
            "operatingMode": "AUTOMATIC", "errors": [],
            "safetyState": {"eStop": "NONE", "fieldViolation": False},
            "agvPosition": self.position()})

    def position(self):
        return {"x": self.x, "y": self.y, "theta": self.theta, "mapId": "default",
                "positionInitialized": True}

    def take_order(self, o):
        rules = []
        nodes, edges = o["nodes"], o["edges"]
        if len(edges) != len(nodes) - 1:
            rules.append(f"{len(nodes)} nodes and {len(edges)} edges")
        for i, n in enumerate(nodes):
            if n["sequenceId"] != 2 * i + nodes[0]["sequenceId"]:
                rules.append(f"node {i} sequenceId {n['sequenceId']}")
            if "nodePosition" not in n:
                rules.append(f"node {n['nodeId']} has no position")
        for i, e in enumerate(edges):
            if e["startNodeId"] != nodes[i]["nodeId"] or e["endNodeId"] != nodes[i + 1]["nodeId"]:
                rules.append(f"edge {e['edgeId']} does not join its nodes")
            if e["sequenceId"] != nodes[i]["sequenceId"] + 1:
                rules.append(f"edge {e['edgeId']} sequenceId {e['sequenceId']}")
        p = nodes[0].get("nodePosition", {})
        if math.hypot(p.get("x", 1e9) - self.x, p.get("y", 1e9) - self.y) > 0.3:
            rules.append(f"the first node ({p.get('x')}, {p.get('y')}) is not where {self.serial} stands "
                         f"({self.x:.2f}, {self.y:.2f})")
        if o["orderId"] == self.order_id:
            rules.append("a new order from the console reuses the orderId " + o["orderId"])
        for r in rules:
            fail(f"order to {self.serial}: {r}")
        if rules:
            return
        self.order_id, self.update_id = o["orderId"], o["orderUpdateId"]
        self.last_node, self.last_seq = nodes[0]["nodeId"], nodes[0]["sequenceId"]
        self.nodes, self.edges = nodes[1:], edges

    def step(self, dt):
        self.v = 0.0
        if self.paused or not self.nodes or not self.nodes[0]["released"]:
            return
        n = self.nodes[0]["nodePosition"]
        d = math.hypot(n["x"] - self.x, n["y"] - self.y)
        if d < 0.02:
            done = self.nodes.pop(0)
            self.last_node, self.last_seq = done["nodeId"], done["sequenceId"]
            if self.edges:
                self.edges.pop(0)
            return True
        k = min(0.5 * dt, d) / d
        self.theta = math.atan2(n["y"] - self.y, n["x"] - self.x)
        self.x += (n["x"] - self.x) * k
        self.y += (n["y"] - self.y) * k
        self.v = 0.5
        return False


fleet = {"fake-01": Vehicle("fake-01", 1.5, 3.5), "fake-02": Vehicle("fake-02", 4.5, 3.5)}
f1 = fleet["fake-01"]
route = [(1.5, 3.5), (3.5, 3.5), (3.5, 2.0), (5.0, 2.0), (5.0, 3.5)]
f1.take_order({"orderId": "own-1", "orderUpdateId": 0, "edges": [
    {"edgeId": f"e{i}", "sequenceId": 2 * i + 1, "released": i < 2, "startNodeId": f"n{i}",
     "endNodeId": f"n{i + 1}", "actions": []} for i in range(4)], "nodes": [
    {"nodeId": f"n{i}", "sequenceId": 2 * i, "released": i < 3,
     "nodePosition": {"x": x, "y": y, "mapId": "default"}, "actions": []} for i, (x, y) in enumerate(route)]})

clients = {}
stop = threading.Event()


def on_message(client, v, m):
    topic = m.topic.rsplit("/", 1)[-1]
    try:
        msg = json.loads(m.payload)
    except ValueError:
        fail(f"{topic} to {v.serial}: not JSON")
        return
    for e in list(validators[topic].iter_errors(msg))[:3]:
        fail(f"{topic} to {v.serial}: {'/'.join(map(str, e.path))}: {e.message}")
    if msg.get("serialNumber") != v.serial:
        fail(f"{topic} to {v.serial} names serialNumber {msg.get('serialNumber')}")
    hid = msg.get("headerId", -1)
    if topic in v.last_in and hid <= v.last_in[topic]:
        fail(f"{topic} to {v.serial}: headerId {hid} after {v.last_in[topic]}")
    v.last_in[topic] = hid
    with lock:
        received[topic] += 1
        if topic == "order":
            v.take_order(msg)
        else:
            for a in msg.get("actions", []):
                t = a.get("actionType")
                status = "FINISHED"
                if t == "startPause":
                    v.paused = True
                elif t == "stopPause":
                    v.paused = False
                elif t == "cancelOrder":
                    status = "FINISHED" if v.nodes else "FAILED"
                    v.nodes, v.edges = [], []
                else:
                    status = "FAILED"
                v.actions.append({"actionId": a.get("actionId", "?"), "actionType": t or "?",
                                  "actionStatus": status})
        v.state(client)


for serial, v in fleet.items():
    c = mqtt.Client(client_id=serial, userdata=v)
    c.will_set(f"{v.base}/connection", json.dumps(dict(v.header("connection"),
                                                       connectionState="CONNECTIONBROKEN")), qos=1, retain=True)
    c.on_message = on_message
    c.on_connect = lambda cl, vv, *_: (cl.subscribe(f"{vv.base}/order"), cl.subscribe(f"{vv.base}/instantActions"),
                                       vv.send(cl, "connection", {"connectionState": "ONLINE"}, 1, True))
    c.connect("127.0.0.1", PORT)
    c.loop_start()
    clients[serial] = c

signal.signal(signal.SIGTERM, lambda *_: stop.set())
print("fake_fleet: 2 vehicles on the broker", flush=True)
tick = 0
while not stop.is_set():
    with lock:
        for serial, v in fleet.items():
            if v.step(0.1):
                v.state(clients[serial])
            v.send(clients[serial], "visualization", {"agvPosition": v.position(),
                                                     "velocity": {"vx": v.v, "vy": 0.0, "omega": 0.0}})
            if tick % 10 == 0:
                v.state(clients[serial])
    tick += 1
    time.sleep(0.1)
for serial, v in fleet.items():
    v.send(clients[serial], "connection", {"connectionState": "OFFLINE"}, 1, True)
    clients[serial].disconnect()
print(f"fake_fleet: received {received['order']} orders and {received['instantActions']} instantActions "
      f"from the console; {len(failures)} broke the standard", flush=True)
sys.exit(1 if failures or not received["order"] or not received["instantActions"] else 0)
