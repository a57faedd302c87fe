"""ReGraph's (and plain networkx's) side of the engine benchmarks; runs inside the
ReGraph venv (see _venv.py).

Task ``subdivide {"n": N, "k": K, "repeat": R}``: a cycle of N nodes with a position
(x, y) each; K times, the edge (j, j + 1) is subdivided by a new node placed at the
midpoint of its ends — the plain-graph form of cutting an edge of an N-sided face (what
gmaprewrite's fold_edge does on a G-map, position included).  With ReGraph: a rule
(a –– b) ⇒ (a –– c –– b) applied in place at the known match {a: j, b: j + 1}
(``NXGraph.rewrite``, no search), then the new node's attributes set from its
neighbours'; with networkx: the same edit by hand.  Prints µs per rewrite for both: the
mean over the whole sequence, best of R.
"""

import json
import math
import sys
import time

import networkx as nx

# networkx ≥ 2.4 removed Graph.node (ReGraph 2.0.1 still reads it)
for _cls in (nx.Graph, nx.DiGraph):
    if not hasattr(_cls, "node"):
        _cls.node = property(lambda self: self.nodes)

from regraph import NXGraph, Rule  # noqa: E402

CLOCK = time.process_time
"""The clock of every timing: CPU time (``"clock": "wall"`` in the task's arguments:
``time.perf_counter``), as on gmaprewrite's side."""


def position(i, n):
    return math.cos(2 * math.pi * i / n), math.sin(2 * math.pi * i / n)


def subdivide(n, k, repeat=3):
    pattern = NXGraph()
    pattern.add_nodes_from(["a", "b"])
    pattern.add_edge("a", "b")
    interface = NXGraph()
    interface.add_nodes_from(["a", "b"])
    rhs = NXGraph()
    rhs.add_nodes_from(["a", "b", "c"])
    rhs.add_edges_from([("a", "c"), ("c", "b")])
    rule = Rule(interface, pattern, rhs)
    best_rg = math.inf
    for _ in range(repeat):
        G = NXGraph()
        G.add_nodes_from([(i, dict(zip("xy", position(i, n)))) for i in range(n)])
        G.add_edges_from([(i, (i + 1) % n) for i in range(n)])
        t = CLOCK()
        for j in range(k):
            c = G.rewrite(rule, {"a": j, "b": j + 1})["c"]
            pa, pb = G.get_node(j), G.get_node(j + 1)
            G.add_node_attrs(
                c,
                {
                    "x": (next(iter(pa["x"])) + next(iter(pb["x"]))) / 2,
                    "y": (next(iter(pa["y"])) + next(iter(pb["y"]))) / 2,
                },
            )
        best_rg = min(best_rg, (CLOCK() - t) / k)
        assert len(G.nodes()) == n + k
    best_nx = math.inf
    for _ in range(repeat):
        H = nx.DiGraph()
        H.add_nodes_from([(i, dict(zip("xy", position(i, n)))) for i in range(n)])
        H.add_edges_from([(i, (i + 1) % n) for i in range(n)])
        t = CLOCK()
        for j in range(k):
            c = ("new", j)
            a, b = H.nodes[j], H.nodes[j + 1]
            H.remove_edge(j, j + 1)
            H.add_node(c, x=(a["x"] + b["x"]) / 2, y=(a["y"] + b["y"]) / 2)
            H.add_edge(j, c)
            H.add_edge(c, j + 1)
        best_nx = min(best_nx, (CLOCK() - t) / k)
    return {"regraph_us": best_rg * 1e6, "networkx_us": best_nx * 1e6}


if __name__ == "__main__":
    task, args = sys.argv[1], json.loads(sys.argv[2])
    if args.pop("clock", "cpu") == "wall":
        CLOCK = time.perf_counter
    print(json.dumps({"subdivide": subdivide}[task](**args)))
