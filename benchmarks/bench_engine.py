"""Timing of the fast engine (issue 7): local application cost and whole-map operations.

Run alone: ``python benchmarks/bench_engine.py [--sizes 1000 10000 100000 1000000]``;
``benchmarks/run.py`` runs it with the peers side by side.

Maps are quad grids (``grid_quads``, 8 darts per square) with a float position on
vertices and a float colour on faces (the paper's two embeddings); the spring pass adds
the mass–spring embeddings of paper §9.2.

- **local**: per application, µs, at hooks spread over the map (the engine walks from
  the hook; nothing is proportional to the map), the fastest mean over chunks of 100
  consecutive applications (on a shared machine the minimum filters out the other
  processes; the peers are timed the same way): vertex translation, edge removal
  (between two squares, each square used once), edge folding (a bottom-border edge,
  folded again and again), face triangulation (a square into 4 triangles, barycentre
  and mixed colours).  Each rule is timed on the numbering the library offers for it
  (:data:`LOCAL_ORDERS`): the face rules on the builder's face-by-face numbering (a
  face's darts consecutive), vertex translation on a map numbered vertex by vertex
  with the public ``M.compacted(order="<1 2>")`` (the call a user makes to lay out a
  large map for vertex rewriting at scattered hooks; the hooks are the same darts,
  renumbered).  Information rows (:data:`OTHER_ROWS`) time translation on the
  builder's numbering (a vertex's 8 darts then lie in 4 faces, 4 cache lines per
  value row: the cost grows with the map as the lines stop fitting in the caches) and
  edge removal on the vertex numbering (its two faces then spread over 6 vertices);
- **whole map**: one batch over every vertex / face / edge, darts of the map per second:
  translate every vertex, recolour every face, one mass–spring force pass (stretch
  springs at every edge: an accumulation), triangulate every face, remove every marked
  edge (one in two vertical edges of every row).
"""

from __future__ import annotations

import argparse
import math
import os
import sys
import time
from collections.abc import Callable
from functools import partial
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from gmaprewrite.data import BLUE, GREY, RED, YELLOW, Color, Vector
from gmaprewrite.engine import Engine, apply_batch
from gmaprewrite.gmap.build import grid_quads, polygon
from gmaprewrite.gmap.orbit_type import Embedding
from gmaprewrite.gmap.store import GMap
from gmaprewrite.schemes.library import load_library

LIB = load_library()

CLOCK = time.process_time
"""The clock of every timing: CPU time of this process (the machine is shared, and CPU
time does not count the time other processes hold the cores); ``use_clock("wall")``
switches to ``time.perf_counter``."""


_NEVER = ("never", "off", "none")
JIT: int | None = None if os.environ.get("GMAPREWRITE_JIT_AFTER", "").strip().lower() in _NEVER else 0
"""``Engine(jit=JIT)`` for the single-application timings (the local table, edge cutting,
the subdivision sequence one application at a time): a rule the compiled tier (numba)
compiles runs compiled from its first timed application — the steady state a long run
reaches after ``engine.core.JIT_AFTER`` applications, and the same tier at every size (a
row with fewer hooks than ``JIT_AFTER`` would otherwise stay on the Python tier) — its
compile time outside the timing; without numba, or for a plan the kernel declines, the
generated Python applier runs (``GMAPREWRITE_JIT_AFTER=never`` forces it: ``JIT`` is
then ``None``)."""


def use_clock(name: str) -> str:
    """Time with ``"cpu"`` (``time.process_time``, the default) or ``"wall"``
    (``time.perf_counter``); a label for the table headers."""
    global CLOCK
    CLOCK = time.perf_counter if name == "wall" else time.process_time
    return "wall-clock time" if name == "wall" else "CPU time"
FLOAT_COLOURS = [Color(1.0, 1.0, 0.0), Color(0.0, 0.0, 1.0), Color(0.25, 0.5, 0.75)]


def side_for(darts: int) -> int:
    """The side of the square grid with about *darts* darts."""
    return max(2, round(math.sqrt(darts / 8)))


def colour_grid(M: GMap, w: int, colours=FLOAT_COLOURS) -> GMap:
    """One colour per face, vectorised (face f owns darts 8f … 8f+7)."""
    M.add_embedding(
        Embedding.parse("col: <0 1> -> color"),
        storage="color/float" if isinstance(colours[0].r, float) else "color/int",
    )
    col = M._cols["col"]
    n = len(M) // 8
    rows = np.array([[c.r, c.g, c.b] for c in colours], dtype=np.float64)
    pick = np.arange(n) % len(colours)
    col.data[:, : 8 * n] = np.repeat(rows[pick].T, 8, axis=1)
    col.mask[: 8 * n] = True
    M._touch()
    return M


def paper_grid(darts: int, exact_colours: bool = False) -> tuple[GMap, int]:
    w = side_for(darts)
    M = grid_quads(w, w)
    colour_grid(M, w, [YELLOW, BLUE, RED] if exact_colours else FLOAT_COLOURS)
    return M, w


def spring_grid(darts: int, seed: int = 0) -> GMap:
    w = side_for(darts)
    M = grid_quads(w, w)
    rng = np.random.default_rng(seed)
    pos = M._cols["pos"]
    vid = M.orbit_ids("<1 2>")
    N = len(M)
    jitter = rng.uniform(-0.1, 0.1, size=(2, N))
    pos.data[:, :N] += jitter[:, vid[:N]]
    for text, storage in (
        ("m: <1 2> -> real", "real/float"),
        ("F: <1 2> -> vector2D", "vector2D/float"),
        ("k: <0 2> -> real", "real/float"),
        ("l0: <0 2> -> real", "real/float"),
    ):
        M.add_embedding(Embedding.parse(text), storage=storage)
    c = M._cols
    c["m"].data[0, :N] = 1.0
    c["F"].data[:, :N] = 0.0
    eid = M.orbit_ids("<0 2>")
    c["k"].data[0, :N] = 2.0 + (eid[:N] % 3)
    c["l0"].data[0, :N] = 0.9 + 0.1 * (eid[:N] % 2)
    for name in ("m", "F", "k", "l0"):
        c[name].mask[:N] = True
    M._touch()
    return M


def best_of(repeat: int, fn: Callable[[], float]) -> float:
    return min(fn() for _ in range(repeat))


CHUNK = 100


def chunked(fn: Callable[[int], object], items: list) -> float:
    """Seconds per call: the fastest mean over chunks of CHUNK consecutive calls (fewer
    when there are few calls; the machine is shared: the minimum filters out other
    processes' interference)."""
    best = math.inf
    size = max(10, min(CHUNK, len(items) // 5))
    for a in range(0, max(1, len(items) - size + 1), size):
        part = items[a : a + size]
        t = CLOCK()
        for h in part:
            fn(h)
        best = min(best, (CLOCK() - t) / len(part))
    return best


# -- local application cost --------------------------------------------------------------------------
def local_hooks(op: str, M: GMap, w: int, k: int, rng: np.random.Generator) -> tuple[list, dict]:
    F = w * w
    if op == "translate_vertex":
        return rng.integers(0, len(M), size=k).tolist(), {"v": Vector(0.25, -0.125)}
    if op == "remove_edge":
        # the right edge of face f (x even, x < w − 1) between squares f and f + 1
        xs = np.arange(F) % w
        cand = np.flatnonzero((xs % 2 == 0) & (xs < w - 1))
        pick = rng.permutation(cand)[:k]
        return (8 * pick + 1).tolist(), {}
    if op == "fold_edge":
        bottom = 8 * np.arange(w)  # dart 8f of the bottom row: a border edge
        return rng.choice(bottom, size=k).tolist(), {"w": Vector(0.0, -0.05)}
    if op == "triangulate_4":
        pick = rng.permutation(F)[:k]
        return (8 * pick).tolist(), {}
    raise ValueError(op)


LOCAL_OPS = {
    "translate_vertex": "vertex translation",
    "remove_edge": "edge removal",
    "fold_edge": "edge folding",
    "triangulate_4": "face triangulation",
}

LOCAL_ORDERS: dict[str, str | None] = {"translate_vertex": "<1 2>"}
"""The numbering each rule of the local table is timed on: an orbit type for
``GMap.compacted(order=...)`` after the builder, ``None`` (or absent) for the builder's
face-by-face numbering."""

OTHER_ROWS: tuple[tuple[str, str | None], ...] = (
    ("translate_vertex", None),
    ("remove_edge", "<1 2>"),
)
"""(rule, numbering) also timed, as information rows (keys ``rule@numbering``)."""


def _order_name(order: str | None) -> str:
    return "builder's numbering" if order is None else f"numbered by {order}"


def local_map(
    op: str, n: int, k: int, rng: np.random.Generator, order: str | None = None
) -> tuple[GMap, list, dict]:
    """The map of about *n* darts, the hooks (renumbered with the map) and parameters of
    *k* applications of *op*."""
    M, w = paper_grid(n)
    kk = min(k, w * w // 4) if op in ("remove_edge", "triangulate_4") else k
    hooks, P = local_hooks(op, M, w, kk, rng)
    if order is not None:
        M, new = M.compacted(order=order)
        hooks = new[np.asarray(hooks)].tolist()
    return M, hooks, P


def local_costs(
    sizes: list[int],
    k: int = 2000,
    repeat: int = 3,
    history: int = 0,
    orders: dict[str, str | None] | None = None,
    other_rows: tuple[tuple[str, str | None], ...] = OTHER_ROWS,
    tiers: dict[str, str] | None = None,
) -> dict[str, dict[int, float]]:
    """µs per application, ``{op: {darts: µs}}`` (each rule on the numbering *orders*
    gives it, default :data:`LOCAL_ORDERS`; the rows *other_rows* too, keys
    ``op@numbering``).  The R
    rounds are the outer loop (every size and rule once per round, best kept), so that
    a burst of load on a shared machine spoils one round of a measurement, not all of
    its R.  *tiers* receives, per row, the tier that ran the applications at the end
    (``Engine.tier``: the compiled tier takes over after ``JIT_AFTER`` applications
    when numba is installed and the rule compiles)."""
    orders = LOCAL_ORDERS if orders is None else orders
    rows = [(op, op, orders.get(op)) for op in LOCAL_OPS]
    rows += [(f"{op}@{o}", op, o) for op, o in other_rows]
    out: dict[str, dict[int, float]] = {key: {} for key, _op, _o in rows}
    for rep in range(repeat):
        for n in sizes:
            for key, op, o in rows:
                rule = LIB[op]
                M, hooks, P = local_map(op, n, k, np.random.default_rng(rep), o)
                N0 = len(M)
                M.reserve(len(M) + 16 * k)
                eng = Engine(M, history=history, jit=JIT)
                eng.apply(rule, hooks[0], P)  # compile and bind outside the timing
                t = chunked(partial(eng.apply, rule, params=P), hooks[1:]) * 1e6
                out[key][N0] = min(out[key].get(N0, math.inf), t)
                if tiers is not None:
                    tiers[key] = eng.tier(rule)
    return out


def local_label(key: str) -> str:
    """The row label of a key of :func:`local_costs`."""
    op, at, o = key.partition("@")
    order = (None if o == "None" else o) if at else LOCAL_ORDERS.get(op)
    return f"{LOCAL_OPS[op]} ({_order_name(order)})"


# -- whole-map operations ------------------------------------------------------------------------------
def whole_map(sizes: list[int], repeat: int = 3) -> dict[str, dict[int, tuple[float, bool]]]:
    """darts per second and whether the vectorised path ran, ``{op: {darts: (rate, vec)}}``."""

    def translate(n):
        M, _ = paper_grid(n)
        eng = Engine(M, history=0)
        t = CLOCK()
        r = apply_batch(
            eng, LIB["translate_vertex"], M.representatives("<1 2>"), {"v": Vector(0.5, 0.25)}
        )
        return len(M), CLOCK() - t, r

    def recolour(n):
        M, _ = paper_grid(n, exact_colours=True)
        eng = Engine(M, history=0)
        t = CLOCK()
        r = apply_batch(eng, LIB["red_face"], M.representatives("<0 1>"))
        return len(M), CLOCK() - t, r

    def springs(n):
        M = spring_grid(n)
        eng = Engine(M, history=0)
        t = CLOCK()
        r = apply_batch(eng, LIB["stretch_spring"], M.representatives("<0 2>"))
        return len(M), CLOCK() - t, r

    def triangulate(n):
        M, _ = paper_grid(n)
        eng = Engine(M, history=0)
        N = len(M)
        t = CLOCK()
        r = apply_batch(eng, LIB["triangulate_4"], M.representatives("<0 1>"), mode="simultaneous")
        return N, CLOCK() - t, r

    def remove_marked(n):
        M, w = paper_grid(n)
        eng = Engine(M, history=0)
        N = len(M)
        xs = np.arange(w * w) % w
        marked = 8 * np.flatnonzero((xs % 2 == 0) & (xs < w - 1)) + 1
        t = CLOCK()
        r = apply_batch(eng, LIB["remove_edge"], marked)
        return N, CLOCK() - t, r

    ops = {
        "translate every vertex": translate,
        "recolour every face": recolour,
        "mass–spring force pass": springs,
        "triangulate every face": triangulate,
        "remove marked edges": remove_marked,
    }
    out: dict[str, dict[int, tuple[float, bool]]] = {k: {} for k in ops}
    for n in sizes:
        for name, fn in ops.items():
            # R runs in a row, best kept: after the first, the allocator reuses the
            # memory of the previous run's map (a first run also pays the operating
            # system's first touch of fresh pages, which dominates at 10⁶ darts on a
            # fresh machine: up to half of the time, as system time)
            best = math.inf
            vec = False
            N = 0
            for _ in range(repeat):
                N, dt, r = fn(n)
                best = min(best, dt)
                vec = r.vectorised
            out[name][N] = (N / best, vec)
    return out


def per_match_rate(n: int) -> float:
    """darts/s of 'translate every vertex' through the per-match path (for comparison)."""
    M, _ = paper_grid(n)
    eng = Engine(M, history=0)
    t = CLOCK()
    apply_batch(
        eng,
        LIB["translate_vertex"],
        M.representatives("<1 2>"),
        {"v": Vector(0.5, 0.25)},
        vectorise=False,
    )
    return len(M) / (CLOCK() - t)


# -- the peer-equivalent workloads ---------------------------------------------------------------------------
def cut_edges_on_polygon(n_sides: int, k: int, repeat: int = 3) -> float:
    """µs per edge cut (fold_edge at known hooks) on one n-sided face — jerboapy's CutEdge."""
    rule = LIB["fold_edge"]
    P = {"w": Vector(0.0, 0.0)}

    def once() -> float:
        M = polygon(n_sides)
        M.reserve(len(M) + 2 * k + 8)
        eng = Engine(M, history=0, jit=JIT)
        eng.apply(rule, 0, P)
        return chunked(lambda h: eng.apply(rule, h, P), [2 * j for j in range(1, k)])

    return best_of(repeat, once) * 1e6


def translate_component(n: int, repeat: int = 3) -> tuple[int, float]:
    """(darts, seconds) to translate every vertex of a quad grid (the whole component)."""
    best = math.inf
    N = 0
    for _ in range(repeat):
        w = side_for(n)
        M = grid_quads(w, w)
        N = len(M)
        eng = Engine(M, history=0)
        t = CLOCK()
        apply_batch(
            eng, LIB["translate_vertex"], M.representatives("<1 2>"), {"v": Vector(0.5, 0.25)}
        )
        best = min(best, CLOCK() - t)
    return N, best


def subdivide_cycle(n: int, k: int, repeat: int = 3) -> float:
    """µs per edge subdivision on a cycle — the G-map version of ReGraph's sequence: the
    mean over the whole sequence of k cuts, best of *repeat* (as the peer is timed)."""
    rule = LIB["fold_edge"]
    P = {"w": Vector(0.0, 0.0)}

    def once() -> float:
        M = polygon(n)
        eng = Engine(M, history=0, jit=JIT)
        eng.bind(rule)
        t = CLOCK()
        for j in range(k):
            eng.apply(rule, 2 * j, P)
        return (CLOCK() - t) / k

    return best_of(repeat, once) * 1e6


def subdivide_cycle_batch(n: int, k: int, repeat: int = 3) -> tuple[float, bool]:
    """The same sequence as one sequential batch (µs per rewrite, vectorised?)."""
    rule = LIB["fold_edge"]
    P = {"w": Vector(0.0, 0.0)}
    best = math.inf
    vec = False
    for _ in range(repeat):
        M = polygon(n)
        eng = Engine(M, history=0)
        eng.bind(rule)
        hooks = np.arange(k) * 2
        t = CLOCK()
        r = apply_batch(eng, rule, hooks, P)
        best = min(best, (CLOCK() - t) / k)
        vec = r.vectorised
    return best * 1e6, vec


def _fmt_table(title: str, header: list[str], rows: list[list[str]]) -> str:
    widths = [max(len(h), *(len(r[i]) for r in rows)) for i, h in enumerate(header)]
    line = "  ".join(
        h.rjust(w) if i else h.ljust(w) for i, (h, w) in enumerate(zip(header, widths))
    )
    out = [title, line, "-" * len(line)]
    for r in rows:
        out.append(
            "  ".join(c.rjust(w) if i else c.ljust(w) for i, (c, w) in enumerate(zip(r, widths)))
        )
    return "\n".join(out)


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", type=int, nargs="*", default=[1000, 10_000, 100_000, 1_000_000])
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args(argv)
    loc = local_costs(args.sizes, repeat=args.repeat)
    print(render_local(loc))
    print()
    print(
        render_whole(
            whole_map([s for s in args.sizes if s >= 10_000] or args.sizes, repeat=args.repeat)
        )
    )


def render_local(loc: dict[str, dict[int, float]]) -> str:
    sizes = sorted({n for d in loc.values() for n in d})
    rows = []
    for op, d in loc.items():
        ratio = d[sizes[-1]] / d[sizes[0]] if len(sizes) > 1 else 1.0
        rows.append([local_label(op)] + [f"{d[n]:.1f}" for n in sizes] + [f"{ratio:.2f}"])
    header = (
        ["µs per application"]
        + [f"{n:,} darts" for n in sizes]
        + [f"t({sizes[-1]:,})/t({sizes[0]:,})"]
    )
    return _fmt_table(
        "Local application cost (engine, per match, checks on; 'numbered by <1 2>': the grid "
        'after M.compacted(order="<1 2>"))',
        header,
        rows,
    )


def render_whole(whole: dict[str, dict[int, tuple[float, bool]]]) -> str:
    sizes = sorted({n for d in whole.values() for n in d})
    rows = []
    for op, d in whole.items():
        rows.append([op] + [f"{d[n][0] / 1e6:.2f}M" + ("" if d[n][1] else "*") for n in sizes])
    header = ["darts per second"] + [f"{n:,} darts" for n in sizes]
    return _fmt_table(
        "Whole-map operations on quad grids (batch; * = per-match path)", header, rows
    )


_ = (GREY,)

if __name__ == "__main__":
    main()
