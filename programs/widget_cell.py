#!/usr/bin/env python3
"""widget_cell.py -- a simulated widget-inspection cell: an example external
environment for pgolog's shipreject.pg (the paper's savePaint plan).

    pgolog run programs/shipreject.pg --main savePaint \
        --env 'python3 programs/widget_cell.py --seed 3' --watch fl

The cell has one widget, flawed or not (drawn with probability --flaw-prob,
from --seed, or fixed by --flawed / --good), and four machines that behave as
shipreject.pg models them -- but here they are the "real" world, and the
controller only learns about them from their replies:

    inspect  10 s, then replies notok (flawed: 90%) or ok
    paint    10 s: undercoats (or, if already processed, damages the widget);
             20 s more: paints with 95% success
    ship     10 s, then replies processed = t (an error if the widget is
    reject   flawed / good, or already processed)

Protocol (pgolog's CLI.md): pgolog writes one JSON object per line on our
stdin for every send of the plan, e.g.
    {"type":"send","id":"fork","value":"inspect","t":0}
and we answer on stdout with
    {"type":"reply","id":"fork","value":null}       the kernel's acknowledgement
    {"type":"time","t":10}                          the cell's clock moved on
    {"type":"reply","id":"inspect","value":"ok"}    a machine's reply
Everything we do is logged to stderr (pgolog passes it through).

Time: the cell keeps a schedule of machine events. Whenever pgolog has been
quiet for --settle seconds (it has nothing more to do at the current time),
the cell jumps its clock to the next scheduled event, tells pgolog the time,
and sends the event's reply, if any. With nothing scheduled it just waits.

Edit the MACHINES section to change how the cell behaves (durations, error
rates); a reply the model in shipreject.pg cannot produce will be reported by
pgolog as an observation of probability 0.
"""
import argparse
import heapq
import json
import os
import random
import select
import sys

ap = argparse.ArgumentParser(description="a simulated widget-inspection cell for pgolog --env")
ap.add_argument("--seed", type=int, default=0, help="random seed (default 0)")
ap.add_argument("--flaw-prob", type=float, default=0.3, help="probability that the widget is flawed")
ap.add_argument("--flawed", action="store_true", help="the widget is flawed")
ap.add_argument("--good", action="store_true", help="the widget is not flawed")
ap.add_argument("--settle", type=float, default=0.05,
                help="seconds of silence from pgolog before the clock moves on")
args = ap.parse_args()

rng = random.Random(args.seed)
now = 0.0


def log(text):
    print(f"widget_cell: t={now:g}: {text}", file=sys.stderr, flush=True)


def send(**msg):
    sys.stdout.write(json.dumps(msg) + "\n")
    sys.stdout.flush()


def reply(rid, value):
    log(f"reply({rid}, {value})")
    send(type="reply", id=rid, value=value)


# --- the widget ---------------------------------------------------------------
widget = {
    "flawed": args.flawed or (not args.good and rng.random() < args.flaw_prob),
    "undercoated": False,
    "painted": False,
    "processed": False,
    "error": False,
}

# --- the schedule of machine events: (time, order, action) --------------------
schedule = []
order = 0


def at(delay, action):
    global order
    order += 1
    heapq.heappush(schedule, (now + delay, order, action))


# --- MACHINES -----------------------------------------------------------------
def inspect():
    def done():
        if widget["flawed"] and rng.random() < 0.9:
            reply("inspect", "notok")
        else:
            reply("inspect", "ok")
    at(10, done)


def paint():
    def undercoat():
        if widget["processed"]:
            widget["error"] = True
            log("paint: the widget was already processed -- damaged")
        else:
            widget["undercoated"] = True
            log("paint: undercoat done")

    def topcoat():
        if widget["processed"]:
            widget["error"] = True
            log("paint: the widget was already processed -- damaged")
        elif rng.random() < 0.95:
            widget["painted"] = True
            log("paint: painted")
        else:
            log("paint: the paint did not take")
    at(10, undercoat)
    at(30, topcoat)


def process(kind):
    def done():
        wrong = widget["processed"] or (widget["flawed"] if kind == "ship" else not widget["flawed"])
        if wrong:
            widget["error"] = True
            log(f"{kind}: ERROR (flawed={widget['flawed']}, processed={widget['processed']})")
        widget["processed"] = True
        log(f"{kind}: done")
        reply("processed", "t")
    at(10, done)


MACHINES = {"inspect": inspect, "paint": paint,
            "ship": lambda: process("ship"), "reject": lambda: process("reject")}


# --- the message loop -----------------------------------------------------------
def handle(line):
    global now
    msg = json.loads(line)
    if msg.get("type") != "send":
        return
    now = max(now, float(msg.get("t", now)))
    rid, value = msg.get("id"), msg.get("value")
    if rid == "fork":
        if value not in MACHINES:
            log(f"fork of an unknown machine {value!r}: ignored")
            return
        log(f"start {value}")
        send(type="reply", id="fork", value=None)   # the kernel's acknowledgement
        MACHINES[value]()
    else:
        log(f"register {rid} := {json.dumps(value)}")  # e.g. send(inspect, nil): nothing to do


log(f"the widget is {'flawed' if widget['flawed'] else 'good'} (seed {args.seed})")
fd = sys.stdin.fileno()
pending = b""                                        # input not yet split into lines
while True:
    if b"\n" in pending:
        line, pending = pending.split(b"\n", 1)
        if line.strip():
            handle(line.decode())
        continue
    ready, _, _ = select.select([fd], [], [], args.settle)
    if ready:
        chunk = os.read(fd, 65536)
        if not chunk:
            break                                    # pgolog is done
        pending += chunk
        continue
    if schedule:                                     # pgolog is quiet: next event
        t = schedule[0][0]
        if t > now:
            now = t
            send(type="time", t=now)
        while schedule and schedule[0][0] <= now:
            heapq.heappop(schedule)[2]()

log("pgolog closed the connection; final widget: "
    + ", ".join(f"{k}={v}" for k, v in widget.items()))
