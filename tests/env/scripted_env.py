#!/usr/bin/env python3
"""A scripted external environment for `pgolog run --env` tests.

It plays the real low-level processes with replies fixed in advance, so that
a run's beliefs are determined. Protocol (docs: CLI.md): pgolog writes
{"type":"send","id":ID,"value":V,"t":T} for every send(ID, V) of the plan;
this script answers {"type":"reply","id":...,"value":...} and
{"type":"time","t":...}.

On a send to fork with a known process name it acknowledges as the kernel
does (reply(fork, nil)), advances time by the process's duration and sends
the process's reply, taken from the --replies queue for that reply id:

  --process NAME:SECONDS:REPLYID   a process (REPLYID '-' = no reply, it only
                                   takes time, like paint); defaults: those
                                   of programs/shipreject.pg and tiger.pg
  --replies ID=V1,V2,...           values of the successive replies on ID
                                   (default for ids without a queue: t);
                                   once a queue is used up, no more replies
Fault injection:
  --bad-line TEXT --bad-after K    write TEXT after the K-th process reply
  --early-reply ID=V               send reply(ID, V) at once, before anything
  --say TEXT                       write TEXT to stderr at start
  --exit-when-done                 exit (closing stdout) once a queue is used up
  --linger                         keep running after stdin closes
  --pidfile FILE                   write this process's pid to FILE
  --log FILE                       append every received line to FILE
"""
import argparse
import json
import os
import sys
import time

ap = argparse.ArgumentParser()
ap.add_argument("--process", action="append", default=[])
ap.add_argument("--replies", action="append", default=[])
ap.add_argument("--bad-line")
ap.add_argument("--bad-after", type=int, default=1)
ap.add_argument("--early-reply")
ap.add_argument("--say")
ap.add_argument("--exit-when-done", action="store_true")
ap.add_argument("--linger", action="store_true")
ap.add_argument("--pidfile")
ap.add_argument("--log")
a = ap.parse_args()

procs = {"inspect": (10, "inspect"), "paint": (30, None), "ship": (10, "processed"),
         "reject": (10, "processed"), "listen": (1, "hear")}
for p in a.process:
    name, secs, rid = p.split(":")
    procs[name] = (float(secs), None if rid == "-" else rid)
queues = {}
for r in a.replies:
    rid, vals = r.split("=", 1)
    queues[rid] = vals.split(",")

if a.pidfile:
    with open(a.pidfile, "w") as f:
        f.write(str(os.getpid()))
if a.say:
    print(a.say, file=sys.stderr, flush=True)


def out(line):
    sys.stdout.write(line + "\n")
    sys.stdout.flush()


def msg(**kw):
    out(json.dumps(kw))


if a.early_reply:
    rid, v = a.early_reply.split("=", 1)
    msg(type="reply", id=rid, value=v)

now = 0.0
replies = 0
for line in sys.stdin:
    if a.log:
        with open(a.log, "a") as f:
            f.write(line)
    m = json.loads(line)
    if m.get("type") != "send" or m.get("id") != "fork" or m.get("value") not in procs:
        continue
    now = max(now, float(m["t"]))
    msg(type="reply", id="fork", value=None)
    secs, rid = procs[m["value"]]
    now += secs
    msg(type="time", t=now)
    if rid is None:
        continue
    q = queues.get(rid)
    if q is None:
        value = "t"
    elif q:
        value = q.pop(0)
    else:
        print(f"scripted_env: no more replies for {rid}", file=sys.stderr, flush=True)
        if a.exit_when_done:
            sys.exit(0)
        continue
    msg(type="reply", id=rid, value=value)
    replies += 1
    if a.bad_line is not None and replies == a.bad_after:
        out(a.bad_line)

if a.linger:
    print("scripted_env: stdin closed, lingering", file=sys.stderr, flush=True)
    time.sleep(3600)
