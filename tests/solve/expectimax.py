#!/usr/bin/env python3
"""Independent reference values for solve (LANGUAGE.md §8), in exact fractions.
Shares no code with pgolog: the decision problems are written out here by hand.

  expectimax.py tiger H        the tiger POMDP of programs/tiger_solve.pg:
                               expectimax over beliefs, horizon H seconds
  expectimax.py corridor H     the fully observable corridor MDP of
                               tests/data/corridor_mdp.pg: value iteration,
                               averaged over the three starting cells

Each prints one fraction (the optimal value from the initial belief).

Tiger, as the program models it: decisions at t = 0, 1, ..., H. b = P(tiger
behind the left door). Opening door D gains 10, or loses 100 if the tiger is
behind D, and ends the plan. Listening costs 1 at once; its reply (right with
probability 0.85) comes a second later, so a listen begun at t = H only costs.
  V(b, 0) = max(-1, open(b, left), open(b, right))
  V(b, k) = max(-1 + sum_o P(o | b) V(b_o, k - 1), open(b, left), open(b, right))

Corridor: cells 0..4; 0 is a pit (-20) and 4 the goal (+10), both end the
plan. A move takes a second; it goes the intended way with probability 0.7,
stays with 0.2, goes the other way with 0.1; it costs 1 on arrival, and the
robot's sensor then reports the cell (the state is sensed every step). A move
begun at t = H arrives after the horizon and counts nothing, so
  V_0(s) = 0,  V_k(s) = max_a sum_s' P(s' | s, a) (-1 + R(s') + [s' not terminal] V_{k-1}(s')).
The start cell is 1, 2 or 3 with probability 1/3 each and is sensed at t = 0.
"""
import sys
from fractions import Fraction as F
from functools import lru_cache

ACC = F(85, 100)


def open_value(b, door):
    p_tiger = b if door == "left" else 1 - b
    return p_tiger * (-100) + (1 - p_tiger) * 10


@lru_cache(maxsize=None)
def tiger(b, k):
    listen = F(-1)
    if k > 0:
        p_left = b * ACC + (1 - b) * (1 - ACC)  # P(hear left)
        for p_o, like_left in ((p_left, ACC), (1 - p_left, 1 - ACC)):
            if p_o:
                b_o = b * like_left / p_o
                listen += p_o * tiger(b_o, k - 1)
    return max(listen, open_value(b, "left"), open_value(b, "right"))


TERMINAL = {0: F(-20), 4: F(10)}


def moves(s, direction):
    fwd = s + direction
    return [(F(7, 10), fwd), (F(2, 10), s), (F(1, 10), s - direction)]


@lru_cache(maxsize=None)
def corridor(s, k):
    if k == 0:
        return F(0)
    best = None
    for direction in (-1, 1):
        v = F(0)
        for p, s2 in moves(s, direction):
            r = F(-1) + TERMINAL.get(s2, F(0))
            v += p * (r + (0 if s2 in TERMINAL else corridor(s2, k - 1)))
        best = v if best is None or v > best else best
    return best


def main():
    if len(sys.argv) != 3 or sys.argv[1] not in ("tiger", "corridor"):
        sys.exit("usage: expectimax.py tiger|corridor H")
    h = int(sys.argv[2])
    if sys.argv[1] == "tiger":
        print(tiger(F(1, 2), h))
    else:
        print(sum(F(1, 3) * corridor(s, h) for s in (1, 2, 3)))


if __name__ == "__main__":
    main()
