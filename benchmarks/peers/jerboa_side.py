"""jerboapy's side of the engine benchmarks; runs inside the jerboapy venv (see _venv.py).

Tasks (argument: a JSON object):

- ``cut_edges {"n": N, "k": K, "repeat": R}`` — one N-sided face (2N darts, α0 α1 as
  a polygon, α2 α3 loops, a position per dart); a CutEdge rule written with jerboapy's
  API (left nodes n0 –0– n1 with the orbit [_, _, 2, 3]; right nodes n0 –0– n2 –1– n3
  –0– n1, n2 at the midpoint) applied K times at known hooks (darts 2, 4, …); prints
  µs per application (the fastest mean over chunks of 100, best of R);
- ``translate_all {"w": W, "repeat": R}`` — a W × W grid of squares (8 darts each,
  numbered as gmaprewrite's grid_quads), one application of a rule whose single node
  has the orbit [0, 1, 2, 3] (the whole component) and the expression pos + v; prints
  darts and seconds.

Only jerboapy's public API is called; an exception in an expression aborts jerboapy's
process, so the expressions catch everything.
"""

import json
import math
import sys
import time

from jerboapy import Ebd, Expr3DEbd123, Modeler3D, Rule3D

CLOCK = time.process_time
"""The clock of every timing: CPU time (``"clock": "wall"`` in the task's arguments:
``time.perf_counter``), as on gmaprewrite's side."""


def polygon(n):
    mod = Modeler3D("bench")
    g = mod.make_gmap()
    pos = Ebd("pos", [1, 2, 3])
    darts = g.make_darts(2 * n)
    for i in range(n):
        g.linkAlpha(0, darts[2 * i], darts[2 * i + 1])
        g.linkAlpha(1, darts[2 * i + 1], darts[(2 * i + 2) % (2 * n)])
    for d in range(2 * n):
        v = ((d + 1) // 2) % n
        darts[d].e(pos, (math.cos(2 * math.pi * v / n), math.sin(2 * math.pi * v / n), 0.0))
    return mod, g, pos


def cut_edge_rule(pos):
    def mid(ctx):
        try:
            lp = ctx.leftpattern
            p, q = lp[0].e(pos), lp[1].e(pos)
            return tuple((x + y) / 2 for x, y in zip(p, q))
        except BaseException:  # an escaping exception would abort the process
            return (0.0, 0.0, 0.0)

    rule = Rule3D("CutEdge", "bench")
    n0 = rule.make_leftnode("n0", [-1, -1, 2, 3], True)
    n1 = rule.make_leftnode("n1", [-1, -1, 2, 3])
    rule.linkLeftNodes(0, n0, n1)
    r0 = rule.make_rightnode("n0", [-1, -1, 2, 3])
    r1 = rule.make_rightnode("n1", [-1, -1, 2, 3])
    r2 = rule.make_rightnode("n2", [-1, -1, 2, 3], [Expr3DEbd123("pos", mid)])
    r3 = rule.make_rightnode("n3", [-1, -1, 2, 3])
    rule.linkRightNodes(0, r0, r2)
    rule.linkRightNodes(1, r2, r3)
    rule.linkRightNodes(0, r3, r1)
    rule.compile()
    return rule


def cut_edges(n, k, repeat=3):
    best = math.inf
    for _ in range(repeat):
        _mod, g, pos = polygon(n)
        rule = cut_edge_rule(pos)
        g.apply(rule, [0])
        for a in range(1, k - 99, 100):  # fastest chunk of 100, as gmaprewrite's side
            t = CLOCK()
            for j in range(a, a + 100):
                g.apply(rule, [2 * j])
            best = min(best, (CLOCK() - t) / 100)
        assert len(g) >= 2 * n + 2 * (k - 100)
    return {"us_per_application": best * 1e6, "darts": 2 * n + 2 * k}


def grid(w):
    mod = Modeler3D("bench")
    g = mod.make_gmap()
    pos = Ebd("pos", [1, 2, 3])
    F = w * w
    darts = g.make_darts(8 * F)
    dx = (0, 1, 1, 1, 1, 0, 0, 0)
    dy = (0, 0, 0, 1, 1, 1, 1, 0)
    for f in range(F):
        x, y = f % w, f // w
        b = 8 * f
        for j in range(0, 8, 2):
            g.linkAlpha(0, darts[b + j], darts[b + j + 1])
        for j in range(1, 8, 2):
            g.linkAlpha(1, darts[b + j], darts[b + (j + 1) % 8])
        if y > 0:
            nb = 8 * ((y - 1) * w + x)
            g.linkAlpha(2, darts[b + 0], darts[nb + 5])
            g.linkAlpha(2, darts[b + 1], darts[nb + 4])
        if x < w - 1:
            nb = 8 * (y * w + x + 1)
            g.linkAlpha(2, darts[b + 2], darts[nb + 7])
            g.linkAlpha(2, darts[b + 3], darts[nb + 6])
        for j in range(8):
            darts[b + j].e(pos, (float(x + dx[j]), float(y + dy[j]), 0.0))
    return mod, g, pos


def translate_all(w, repeat=3):
    best = math.inf
    n = 0
    for _ in range(repeat):
        _mod, g, pos = grid(w)
        n = len(g)

        def moved(ctx, pos=pos):
            try:
                p = ctx.leftdart.e(pos)
                return (p[0] + 0.5, p[1] + 0.25, p[2])
            except BaseException:
                return (0.0, 0.0, 0.0)

        rule = Rule3D("TranslateAll", "bench")
        rule.make_leftnode("n0", [0, 1, 2, 3], True)
        rule.make_rightnode("n0", [0, 1, 2, 3], [Expr3DEbd123("pos", moved)])
        rule.compile()
        t = CLOCK()
        g.apply(rule, [0])
        best = min(best, CLOCK() - t)
        p = g[0].e(pos)
        assert abs(p[0] - 0.5) < 1e-9, p
    return {"darts": n, "seconds": best}


if __name__ == "__main__":
    task, args = sys.argv[1], json.loads(sys.argv[2])
    if args.pop("clock", "cpu") == "wall":
        CLOCK = time.perf_counter
    fn = {"cut_edges": cut_edges, "translate_all": translate_all}[task]
    print(json.dumps(fn(**args)))
