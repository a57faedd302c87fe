"""benchmarks/bench_engine.py's local table times the same work in either numbering: the
maps renumbered vertex by vertex (``GMap.compacted(order="<1 2>")``) with their hooks
renumbered give the same results as the builder's maps, up to the numbering."""

from __future__ import annotations

import importlib.util
import sys
from itertools import pairwise
from pathlib import Path

import numpy as np
import pytest

from gmaprewrite.engine import Engine
from gmaprewrite.gmap.store import is_isomorphic

_DIR = Path(__file__).resolve().parents[2] / "benchmarks"


def _bench():
    sys.path.insert(0, str(_DIR))
    try:
        spec = importlib.util.spec_from_file_location("bench_engine", _DIR / "bench_engine.py")
        mod = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(mod)
    finally:
        sys.path.remove(str(_DIR))
    return mod


@pytest.mark.parametrize("op", ["translate_vertex", "remove_edge", "fold_edge", "triangulate_4"])
def test_local_maps_in_vertex_order_get_the_same_applications(op):
    be = _bench()
    runs = []
    for order in ("<1 2>", None):
        M, hooks, P = be.local_map(op, 200, 12, np.random.default_rng(1), order)
        eng = Engine(M, history=0)
        for h in hooks:
            eng.apply(be.LIB[op], h, P)
        runs.append(M)
    V, B = runs
    assert V != B and is_isomorphic(V, B)
    assert be.LOCAL_ORDERS == {"translate_vertex": "<1 2>"}
    # each vertex of the renumbered grid sits on consecutive darts
    darts, starts = be.paper_grid(200)[0].compacted(order="<1 2>")[0].orbit_groups("<1 2>")
    assert all(sorted(darts[a:b].tolist()) == list(range(a, b)) for a, b in pairwise(starts))
