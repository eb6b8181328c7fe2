#!/usr/bin/env python3
"""The baseline of issue 10: pgolog's exact projection (docs/architecture.md,
"Exact projection") as a small plain-CPython dynamic program, with each
benchmark program compiled by hand into a Python `resolve` function.

  python3 bench/baseline.py coin N      [--no-merge] [--exact]
  python3 bench/baseline.py heads N     [--no-merge] [--exact]
  python3 bench/baseline.py widgets N   [--no-merge] [--exact]
  python3 bench/baseline.py --check     (the self-check against hand values)

It prints one JSON line: the masses, the queries of the .pg file, and
"stats" with configurations, transitions, merges, peak_configurations (counted
where pgolog counts them) and seconds (the projection alone, as pgolog's
--stats seconds).

The driver (`project_exact`) is the algorithm of pgolog's
interpreter/projection/exact.cpp: an agenda of buckets, one per time point,
each a dict configuration -> weight; the earliest bucket's configurations are
sorted (the roots), a depth-first search expands each configuration of that
time point once, children at the same time are merged through the time
point's node index (a child still on the search stack is a loop without
progress: an error), and the weights are propagated in reverse post-order:
final nodes add to the final mass and to the end states, jump nodes go into
the bucket of their wake time (merged there), step nodes pass weight x
probability to their children; a node of weight 0 is skipped.
`project_naive` is trace enumeration: every run is expanded on its own (a
stack of (time, configuration, weight)), like pgolog --no-merge.

A configuration is a tuple (program point, bound values..., state...): the
remaining program is a small int naming the point of the program plus the
values its variables are bound to (the T + 1 of waitTime's test, the index
of foreach), the state is the non-time fluents; `start` is the bucket's time.
A compiled `resolve(config, t)` makes every silent step of LANGUAGE.md's
turn() (procedure calls, while/if conditions, let, foreach, a finished head
dropped) and returns what pgolog's Stepper::resolve returns:
  (FINAL,)  (BLOCKED,)  (JUMP, wake_time, config)  (STEP, ((p, config), ...))
Weights are floats (pgolog's default double mode) or, with --exact,
fractions.Fraction (pgolog --exact)."""
import argparse
import heapq
import json
import math
import sys
import time
from fractions import Fraction

FINAL, BLOCKED, JUMP, STEP = 0, 1, 2, 3


class NoProgress(Exception):
    pass


# ------------------------------------------------------------------ drivers

def project_exact(resolve, starts, stats):
    """Exact projection with merging from the (weight, time, config) starts;
    returns (final mass, blocked mass, {(t, config): weight} of the final
    ends). `stats` (a dict) gets the counts added."""
    agenda = {}
    times = []
    live = 0
    for w, t, c in starts:
        b = agenda.get(t)
        if b is None:
            b = agenda[t] = {}
            heapq.heappush(times, t)
        if c in b:
            b[c] += w
            stats["merges"] += 1
        else:
            b[c] = w
            live += 1
    final = blocked = 0
    ends = {}
    nconf = ntrans = nmerge = 0
    peak = stats["peak_configurations"]
    while times:
        now = heapq.heappop(times)
        bucket = agenda.pop(now)
        live -= len(bucket)
        roots = sorted(bucket)
        index = {}                 # config -> node number (the merging)
        cfg, res, kids, weight, colour = [], [], [], [], []
        for c in roots:
            index[c] = len(cfg)
            cfg.append(c)
            res.append(None)
            kids.append(None)
            weight.append(bucket[c])
            colour.append(0)
        nconf += len(roots)
        order = []
        for r in range(len(roots)):
            if colour[r]:
                continue
            stack = [r]
            while stack:
                i = stack[-1]
                if colour[i] == 0:
                    colour[i] = 1
                    rr = resolve(cfg[i], now)
                    res[i] = rr
                    if rr[0] == STEP:
                        ks = []
                        for p, c in rr[1]:
                            ntrans += 1
                            j = index.get(c)
                            if j is None:
                                j = index[c] = len(cfg)
                                cfg.append(c)
                                res.append(None)
                                kids.append(None)
                                weight.append(0)
                                colour.append(0)
                                nconf += 1
                                stack.append(j)
                            else:
                                nmerge += 1
                                if colour[j] == 1:
                                    raise NoProgress(f"no progress: {c} recurs at time {now}")
                                if colour[j] == 0:
                                    stack.append(j)
                            ks.append((p, j))
                        kids[i] = ks
                else:
                    if colour[i] == 1:
                        colour[i] = 2
                        order.append(i)
                    stack.pop()
        if len(cfg) + live > peak:
            peak = len(cfg) + live
        for i in reversed(order):
            w = weight[i]
            if w == 0:
                continue
            rr = res[i]
            k = rr[0]
            if k == STEP:
                for p, j in kids[i]:
                    weight[j] += w * p
            elif k == JUMP:
                ntrans += 1
                t2, c2 = rr[1], rr[2]
                b = agenda.get(t2)
                if b is None:
                    b = agenda[t2] = {}
                    heapq.heappush(times, t2)
                if c2 in b:
                    b[c2] += w
                    nmerge += 1
                else:
                    b[c2] = w
                    live += 1
            elif k == FINAL:
                final += w
                key = (now, cfg[i][1:])     # the end state: time and fluents
                ends[key] = ends.get(key, 0) + w
            else:
                blocked += w
    stats["configurations"] += nconf
    stats["transitions"] += ntrans
    stats["merges"] += nmerge
    stats["peak_configurations"] = peak
    return final, blocked, ends


def project_naive(resolve, starts, stats):
    """Trace enumeration (pgolog --no-merge): every run on its own."""
    stack = [(t, c, w) for w, t, c in reversed(starts)]
    final = blocked = 0
    ends = {}
    nconf = ntrans = 0
    peak = stats["peak_configurations"]
    while stack:
        if len(stack) > peak:
            peak = len(stack)
        t, c, w = stack.pop()
        nconf += 1
        rr = resolve(c, t)
        k = rr[0]
        if k == STEP:
            for p, c2 in reversed(rr[1]):
                ntrans += 1
                stack.append((t, c2, w * p))
        elif k == JUMP:
            ntrans += 1
            stack.append((rr[1], rr[2], w))
        elif k == FINAL:
            final += w
            key = (t, c[1:])
            ends[key] = ends.get(key, 0) + w
        else:
            blocked += w
    stats["configurations"] += nconf
    stats["transitions"] += ntrans
    stats["peak_configurations"] = peak
    return final, blocked, ends


def project_fused(expand, starts, stats, merge=True):
    """The same agenda of buckets, but each time point of a root compiled by
    hand into one piece: `expand(config, t)` returns the root's runs to the
    end of its time point, ((JUMP or FINAL, probability, time, config), ...),
    so silent steps and same-time STEPs cost no node of their own; runs
    meeting at the next time point are merged in its bucket (the issue's
    "40-line" dynamic program). Without merging, a stack of runs."""
    final = 0
    ends = {}
    nconf = ntrans = nmerge = 0
    peak = stats["peak_configurations"]
    if not merge:
        stack = [(t, c, w) for w, t, c in reversed(starts)]
        while stack:
            if len(stack) > peak:
                peak = len(stack)
            now, c, w = stack.pop()
            nconf += 1
            for k, p, t2, c2 in reversed(expand(c, now)):
                ntrans += 1
                if k == JUMP:
                    stack.append((t2, c2, w * p))
                else:
                    final += w * p
                    key = (t2, c2[1:])
                    ends[key] = ends.get(key, 0) + w * p
    else:
        agenda = {}
        times = []
        for w, t, c in starts:
            b = agenda.get(t)
            if b is None:
                b = agenda[t] = {}
                heapq.heappush(times, t)
            b[c] = b.get(c, 0) + w
        while times:
            now = heapq.heappop(times)
            bucket = agenda.pop(now)
            nconf += len(bucket)
            if len(bucket) > peak:
                peak = len(bucket)
            for c in sorted(bucket):
                w = bucket[c]
                for k, p, t2, c2 in expand(c, now):
                    ntrans += 1
                    if k == JUMP:
                        b = agenda.get(t2)
                        if b is None:
                            b = agenda[t2] = {}
                            heapq.heappush(times, t2)
                        if c2 in b:
                            b[c2] += w * p
                            nmerge += 1
                        else:
                            b[c2] = w * p
                    else:
                        final += w * p
                        key = (t2, c2[1:])
                        ends[key] = ends.get(key, 0) + w * p
    stats["configurations"] += nconf
    stats["transitions"] += ntrans
    stats["merges"] += nmerge
    stats["peak_configurations"] = peak
    return final, 0, ends


# ------------------------------------------------------------------ programs
# Each program is compiled by hand: the program points are named after what
# remains to be done; the comment at each point is the pGOLOG program it
# stands for. `W` is the waitTime test's bound time T + 1.

def coin_program(n, one):
    """bench/coin.pg:  proc(main, while(start < N, [prob(0.5, up, down),
    waitTime(1)])).  up/down have no effects, so a configuration is
    (point, W) and the state holds only `start`."""
    half = one / 2
    MAIN, LOOP, UP, DOWN, WAIT, TEST = range(6)
    # main                               -> the while
    # LOOP  while(start < N, B)          -> [prob(...), waitTime(1), while] or nil
    # UP    [up, waitTime(1), while]     DOWN [down, waitTime(1), while]
    # WAIT  [waitTime(1), while]         -> let(T = start, ?(start >= T + 1)) -> W = t + 1
    # TEST  [?(start >= W), while]
    to_up, to_down, to_wait, to_loop = (UP, 0), (DOWN, 0), (WAIT, 0), (LOOP, 0)
    step_coin = (STEP, ((half, to_up), (half, to_down)))
    step_wait = (STEP, ((one, to_wait),))
    step_loop = (STEP, ((one, to_loop),))
    done = (FINAL,)

    def resolve(c, t):
        pc = c[0]
        if pc == TEST:
            return step_loop if t >= c[1] else (JUMP, c[1], c)
        if pc <= LOOP:                       # main, while: the condition now
            return step_coin if t < n else done
        if pc == WAIT:                       # waitTime(1): false now, true at t + 1
            return (JUMP, t + 1, (TEST, t + 1))
        return step_wait                     # up or down: Poss true, no effect

    def fused(c, t):
        # the time point of root c in one piece: [?(start >= W), while] ->
        # while -> prob -> up | down -> waitTime(1): two runs to t + 1
        if c[0] == TEST and t < c[1]:
            return ((JUMP, one, c[1], c),)
        if t >= n:
            return ((FINAL, one, t, c),)
        nxt = (TEST, t + 1)
        return ((JUMP, half, t + 1, nxt), (JUMP, half, t + 1, nxt))

    def queries(final, ends):
        dur = sum(w * t for (t, _), w in ends.items()) / final if final else None
        return {"duration": dur}

    return resolve, fused, [(one, 0, (MAIN, 0))], queries


def heads_program(n, one):
    """bench/coin_heads.pg: the coin loop with fluent(heads, number) and
    action(up, [heads := heads + 1]); a configuration is (point, W, heads)."""
    half = one / 2
    MAIN, LOOP, UP, DOWN, WAIT, TEST = range(6)
    done = (FINAL,)

    def resolve(c, t):
        pc, k = c[0], c[2]
        if pc == TEST:
            return (STEP, ((one, (LOOP, 0, k)),)) if t >= c[1] else (JUMP, c[1], c)
        if pc <= LOOP:
            return (STEP, ((half, (UP, 0, k)), (half, (DOWN, 0, k)))) if t < n else done
        if pc == WAIT:
            return (JUMP, t + 1, (TEST, t + 1, k))
        if pc == UP:                         # heads := heads + 1
            return (STEP, ((one, (WAIT, 0, k + 1)),))
        return (STEP, ((one, (WAIT, 0, k)),))

    def fused(c, t):
        k = c[2]
        if c[0] == TEST and t < c[1]:
            return ((JUMP, one, c[1], c),)
        if t >= n:
            return ((FINAL, one, t, c),)
        return ((JUMP, half, t + 1, (TEST, t + 1, k + 1)), (JUMP, half, t + 1, (TEST, t + 1, k)))

    def queries(final, ends):
        half_mass = sum(w for (_, s), w in ends.items() if s[1] * 2 == n)
        mean = sum(w * s[1] for (_, s), w in ends.items()) / final if final else None
        return {"half": half_mass, "meanHeads": mean}

    return resolve, fused, [(one, 0, (MAIN, 0, 0))], queries


def widgets_initial(n, one):
    """The 2^N initial situations of widgets: fl(w_i) true with 0.3, as the
    bit i of a mask; in the order pgolog enumerates them (the first widget's
    value varies slowest, true before false)."""
    p_true = one * 3 / 10
    p_false = one - p_true
    out = [(one, 0)]
    for i in range(n):
        out = [(w * p, m | (b << i)) for w, m in out for p, b in ((p_true, 1), (p_false, 0))]
    return out


def widgets_program(n, one):
    """bench/widgets20.pg with N widgets:
      proc(main, foreach(W : widget, [waitTime(1), if(fl(W), prob(0.9, detect(W)))])).
      action(detect(W), [detected(W) := true, ndetected := ndetected + 1]).
    A configuration is (point, W, i, fl, detected, ndetected): i the index
    of the widget being inspected (foreach's rest starts at i), fl and
    detected bit masks, ndetected a number. fl never changes, so every
    initial situation is a class of its own (docs/architecture.md,
    "Exploration order"): they are projected one after the other."""
    p_det = one * 9 / 10
    p_miss = one - p_det
    MAIN, TEST, IF, DETECT, REST = range(5)
    done = (FINAL,)
    # REST(i)   foreach(W : [w_i, ...], P)  -> nil, or [waitTime(1), if(...)] then foreach(i + 1)
    # TEST(W,i) [?(start >= W), if(fl(w_i), prob(0.9, detect(w_i))), foreach(i + 1)]
    # IF(i)     [if(fl(w_i), prob(0.9, detect(w_i))), foreach(i + 1)]
    # DETECT(i) [detect(w_i), foreach(i + 1)]

    def rest(i, fl, det, nd, t):
        if i == n:
            return done
        return (JUMP, t + 1, (TEST, t + 1, i, fl, det, nd))

    def resolve(c, t):
        pc, _, i, fl, det, nd = c
        if pc == TEST:
            return (STEP, ((one, (IF, 0, i, fl, det, nd)),)) if t >= c[1] else (JUMP, c[1], c)
        if pc == IF:
            if fl >> i & 1:                   # prob(0.9, detect(w_i)): tossTail leaves nil
                return (STEP, ((p_det, (DETECT, 0, i, fl, det, nd)), (p_miss, (REST, 0, i + 1, fl, det, nd))))
            return rest(i + 1, fl, det, nd, t)
        if pc == DETECT:
            return (STEP, ((one, (REST, 0, i + 1, fl, det | 1 << i, nd + 1)),))
        return rest(i, fl, det, nd, t)        # main (i = 0) or a foreach's rest

    def fused(c, t):
        # [?(start >= W), if(fl(w_i), prob(0.9, detect(w_i))), foreach(i + 1)]
        # in one piece: one or two runs to the next widget's test (or nil)
        pc, wake, i, fl, det, nd = c
        if pc == MAIN:
            return ((JUMP, one, t + 1, (TEST, t + 1, 0, fl, det, nd)),) if n else ((FINAL, one, t, c),)
        if t < wake:
            return ((JUMP, one, wake, c),)
        j = i + 1
        if j == n:
            if fl >> i & 1:
                return ((FINAL, p_det, t, (REST, 0, j, fl, det | 1 << i, nd + 1)),
                        (FINAL, p_miss, t, (REST, 0, j, fl, det, nd)))
            return ((FINAL, one, t, (REST, 0, j, fl, det, nd)),)
        if fl >> i & 1:
            return ((JUMP, p_det, t + 1, (TEST, t + 1, j, fl, det | 1 << i, nd + 1)),
                    (JUMP, p_miss, t + 1, (TEST, t + 1, j, fl, det, nd)))
        return ((JUMP, one, t + 1, (TEST, t + 1, j, fl, det, nd)),)

    def queries(final, ends):
        alld = sum(w for (_, s), w in ends.items() if s[2] & ~s[3] == 0)
        mean = sum(w * s[4] for (_, s), w in ends.items()) / final if final else None
        return {"allDetected": alld, "detectedCount": mean}

    starts = [[(w, 0, (MAIN, 0, 0, fl, 0, 0))] for w, fl in widgets_initial(n, one)]
    return resolve, fused, starts, queries


PROGRAMS = {"coin": coin_program, "heads": heads_program, "widgets": widgets_program}


def project(name, n, merge=True, exact=False, fused=False):
    """Projects benchmark `name` with size n; returns the JSON document."""
    one = Fraction(1) if exact else 1.0
    resolve, expand, starts, queries = PROGRAMS[name](n, one)
    # pgolog splits into classes only with merging (docs/architecture.md)
    if name != "widgets":
        classes = [starts]
    elif merge:
        classes = starts
    else:
        classes = [[s for cls in starts for s in cls]]
    stats = {"configurations": 0, "transitions": 0, "merges": 0, "peak_configurations": 0}
    if fused:
        def drive(_, cls, st):
            return project_fused(expand, cls, st, merge)
    else:
        drive = project_exact if merge else project_naive
    final = blocked = 0 * one
    ends = {}
    t0 = time.perf_counter()
    for cls in classes:
        peak = stats["peak_configurations"]
        stats["peak_configurations"] = 0
        f, b, e = drive(resolve, cls, stats)
        stats["peak_configurations"] = max(peak, stats["peak_configurations"])
        final += f
        blocked += b
        for k, w in e.items():
            ends[k] = ends.get(k, 0) + w
    qs = queries(final, ends)
    stats["seconds"] = time.perf_counter() - t0
    doc = {"program": name, "n": n, "merge": merge, "fused": fused, "final": float(final), "blocked": float(blocked),
           "queries": {k: (None if v is None else float(v)) for k, v in qs.items()}, "stats": stats}
    if exact:
        doc["exact"] = {k: (None if v is None else str(v)) for k, v in qs.items()}
        doc["final_exact"] = str(final)
    return doc


# ------------------------------------------------------------------ self-check

def hand_values(name, n):
    """The hand-computed values (bench/*.pg comments), as Fractions."""
    if name == "coin":
        return {"duration": Fraction(n)}
    if name == "heads":
        return {"half": Fraction(math.comb(n, n // 2), 2 ** n), "meanHeads": Fraction(n, 2)}
    return {"allDetected": Fraction(97, 100) ** n, "detectedCount": Fraction(27, 100) * n}


def agrees(doc, name, n, rel=1e-9):
    """Whether a baseline (or pgolog) document's values are the hand values:
    exactly under --exact, within `rel` in double."""
    for q, v in hand_values(name, n).items():
        if "exact" in doc:
            if Fraction(doc["exact"][q]) != v:
                return False
        elif not math.isclose(doc["queries"][q], float(v), rel_tol=rel):
            return False
    return True


def check():
    """Projects each program at small sizes, merged and not, double and
    exact, and compares with the hand values; prints one line per case."""
    ok = True
    for name, sizes in (("coin", (1, 2, 10, 20)), ("heads", (2, 4, 10, 30)), ("widgets", (1, 2, 3, 6))):
        for n in sizes:
            for merge in (True, False):
                if not merge and name != "widgets" and n > 16:
                    continue
                for exact in (False, True):
                    for fused in (False, True):
                        d = project(name, n, merge, exact, fused)
                        good = agrees(d, name, n) and (d["final_exact"] == "1" if exact
                                                       else abs(d["final"] - 1) < 1e-12)
                        ok &= good
                        print(f"{'ok ' if good else 'BAD'} {name} N={n} {'merge' if merge else 'no-merge'} "
                              f"{'exact' if exact else 'double'} {'fused' if fused else 'nodes'}: "
                              f"{d.get('exact', d['queries'])}")
    return ok


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("program", nargs="?", choices=sorted(PROGRAMS))
    ap.add_argument("n", nargs="?", type=int)
    ap.add_argument("--no-merge", action="store_true", help="trace enumeration, like pgolog --no-merge")
    ap.add_argument("--exact", action="store_true", help="Fraction weights, like pgolog --exact")
    ap.add_argument("--fused", action="store_true",
                    help="each time point of a root compiled into one piece (no node per silent step or STEP)")
    ap.add_argument("--check", action="store_true", help="compare with the hand values at small sizes")
    a = ap.parse_args()
    if a.check:
        sys.exit(0 if check() else 1)
    if a.program is None or a.n is None or a.n < 0:
        ap.error("give a program and a size N >= 0 (or --check)")
    print(json.dumps(project(a.program, a.n, not a.no_merge, a.exact, a.fused)))


if __name__ == "__main__":
    main()
