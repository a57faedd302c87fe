"""The engine benchmarks of issues 7 and 13, in one command, with the peers side by side.

Run: ``python benchmarks/run.py`` (about 10 minutes the first time: the peers' virtual
environments are created under ``~/.cache/gmaprewrite/peers``, or
``$GMAPREWRITE_PEERS_DIR``).  Options: ``--quick`` (small sizes, a smoke run),
``--no-peers``, ``--repeat R`` (best of R, default 3), ``--sizes …``.

Tables printed:

1. local application cost (µs per application, checks on) of vertex translation, edge
   removal, edge folding and face triangulation on quad grids of 10³ … 10⁶ darts, and
   t(10⁶)/t(10³) — flat means the cost does not grow with the map.  Each rule runs on
   the numbering the library offers for it (``bench_engine.LOCAL_ORDERS``): the face
   rules on the builders' face-by-face numbering, vertex translation on the grid
   renumbered vertex by vertex with the public ``M.compacted(order="<1 2>")`` (what a
   user does to lay out a large map for vertex rewriting at scattered hooks: the darts
   an application touches then share cache lines; ``GMap.compacted`` says what it
   changes); information rows (no target) time translation on the builders' numbering
   and edge removal on the vertex numbering.  The line under the table names the tier
   that ran each rule: with numba installed the single-application rows run a rule the
   compiled tier compiles on that tier from the first timed application
   (``bench_engine.JIT``: the steady state, the same tier at every size), else the
   generated Python applier (``GMAPREWRITE_JIT_AFTER=never`` keeps the Python ones);
2. whole-map operations on quad grids of 10⁴ … 10⁶ darts (darts per second);
3. jerboapy side by side (same run, same machine): repeated edge cutting at known hooks
   on a 10⁴-sided face, and translating a whole grid (jerboapy: one application of a
   rule whose node is the orbit ⟨0 1 2 3⟩; here: one batch over every vertex);
4. ReGraph and hand-written networkx on the plain-graph form of the edge-cutting
   sequence (subdividing edges of a 10⁴-node cycle at known matches);
5. scaling (issue 13 item 4): ``apply_all(remove_edge)`` without hooks on growing grids
   (ms per step, and µs per relabelled dart: the work done), and the reference
   matcher ``find_matches`` of a 2-node pattern on growing ladders without a hook;
6. the issue's targets, measured values and verdicts; for a missed target, where the
   time goes (cProfile).

Every table says the machine load (``os.getloadavg()``) when it was measured; every
time is the best of R runs (``--repeat``).  Times are CPU time of the timing process
(``time.process_time``, on the peers' side too) unless ``--clock wall``: the machine is
shared, and CPU time does not count the time other processes hold the cores (wall-clock
minima still do, a little).

A peer that cannot be installed is reported with the reason and skipped.
"""

from __future__ import annotations

import argparse
import cProfile
import io
import os
import pstats
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
sys.path.insert(0, str(HERE / "peers"))
sys.path.insert(0, str(HERE.parent))

import bench_engine as be  # noqa: E402

TARGET_LOCAL_US = 15.0
TARGET_FLAT = 1.3
TARGET_BATCH = 3e6
TARGET_REGRAPH = 10.0
SMALL_RULES = ("translate_vertex", "remove_edge", "fold_edge", "triangulate_4")


def load() -> str:
    """The machine load now (1, 5, 15 minutes), for the table headers."""
    a, b, c = os.getloadavg()
    return f"[load {a:.1f} / {b:.1f} / {c:.1f}]"


def apply_all_scaling(widths: list[int], repeat: int) -> list[tuple[int, int, float, int]]:
    """``apply_all(remove_edge)`` with no hooks on w × w coloured grids until exhausted:
    (darts, steps, best seconds, darts relabelled in all)."""
    from gmaprewrite.data import BLUE
    from gmaprewrite.engine import Engine
    from gmaprewrite.engine.core import Application
    from gmaprewrite.engine.strategies import apply_all
    from gmaprewrite.gmap.build import grid_quads

    out = []
    for w in widths:
        best_t, steps, rel = float("inf"), 0, 0
        for _ in range(repeat):
            M = grid_quads(w, w, col=BLUE)
            eng = Engine(M, history=0)
            counted = [0]
            real = Application.__init__

            def spy(self, *a, _real=real, _c=counted, **k):
                _real(self, *a, **k)
                _c[0] += self.relabelled

            Application.__init__ = spy  # type: ignore[method-assign]
            try:
                t = be.CLOCK()
                r = apply_all(eng, be.LIB["remove_edge"])
                dt = be.CLOCK() - t
            finally:
                Application.__init__ = real  # type: ignore[method-assign]
            if dt < best_t:
                best_t, steps, rel = dt, r.steps, counted[0]
        out.append((8 * w * w, steps, best_t, rel))
    return out


def matcher_scaling(sizes: list[int], repeat: int) -> list[tuple[int, int, float]]:
    """``find_matches`` of an α0 pair on a ladder of *n* nodes (no hook): (elements,
    matches, best seconds; the garbage collector off while timing, as ``timeit`` does)."""
    import gc

    from gmaprewrite.category import Graph
    from gmaprewrite.category.matching import find_matches

    out = []
    L = Graph.undirected("xy", [("x", "y", 0)])
    for n in sizes:
        arcs = [(i, i + 1, 0) for i in range(0, n - 1, 2)] + [(i, i + 2, 1) for i in range(n - 2)]
        G = Graph.undirected(list(range(n)), arcs)
        best_t, k = float("inf"), 0
        for _ in range(repeat):
            gc.collect()
            gc.disable()
            try:
                t = be.CLOCK()
                k = len(find_matches(L, G))
                best_t = min(best_t, be.CLOCK() - t)
            finally:
                gc.enable()
        out.append((len(G.nodes) + len(G.arcs), k, best_t))
    return out


def _print(*a: object) -> None:
    print(*a, flush=True)


CLOCK_NAME = "cpu"


def peer(name: str, task: str, **args):
    import _venv

    try:
        return _venv.run(name, task, clock=CLOCK_NAME, **args), None
    except Exception as exc:  # reported, never fatal
        return None, f"{type(exc).__name__}: {str(exc).strip()[:400]}"


def profile_local(op: str, n: int, k: int = 600) -> str:
    """The top of a cProfile of *k* applications of *op* on a map of about *n* darts."""
    import numpy as np

    from gmaprewrite.engine import Engine

    M, hooks, P = be.local_map(op, n, k, np.random.default_rng(0), be.LOCAL_ORDERS.get(op))
    M.reserve(len(M) + 16 * k)
    eng = Engine(M, history=0, jit=be.JIT)
    rule = be.LIB[op]
    eng.apply(rule, hooks[0], P)
    pr = cProfile.Profile()
    pr.enable()
    for h in hooks[1:]:
        eng.apply(rule, h, P)
    pr.disable()
    s = io.StringIO()
    pstats.Stats(pr, stream=s).sort_stats("tottime").print_stats(8)
    lines = [x for x in s.getvalue().splitlines() if x.strip()]
    start = next(i for i, x in enumerate(lines) if "ncalls" in x)
    return "\n".join("    " + x for x in lines[start : start + 9])


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description="issue 7 engine benchmarks")
    ap.add_argument("--quick", action="store_true", help="small sizes (a smoke run)")
    ap.add_argument("--no-peers", action="store_true", help="skip jerboapy and ReGraph")
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--sizes", type=int, nargs="*", default=None)
    ap.add_argument(
        "--clock",
        choices=["cpu", "wall"],
        default="cpu",
        help="CPU time (time.process_time, default) or wall-clock time (time.perf_counter)",
    )
    args = ap.parse_args(argv)
    global CLOCK_NAME
    CLOCK_NAME = args.clock
    clock_label = be.use_clock(args.clock)
    sizes = args.sizes or ([1000, 10_000] if args.quick else [1000, 10_000, 100_000, 1_000_000])
    whole_sizes = [s for s in sizes if s >= 10_000] or sizes
    k_local = 500 if args.quick else 2000
    n_face, k_cut = (2000, 500) if args.quick else (10_000, 2000)
    k_sub = 200
    t0 = time.time()
    _print(
        f"gmaprewrite engine benchmarks (Python {sys.version.split()[0]}); best of {args.repeat}; "
        f"{clock_label} (--clock); {load()}\n"
    )

    at: dict[str, str] = {}  # the load when each table was measured, for the verdicts
    tiers: dict[str, str] = {}
    loc = be.local_costs(sizes, k=k_local, repeat=args.repeat, tiers=tiers)
    at["local"] = load()
    _print(be.render_local(loc))
    _print(f"  {at['local']} best of {args.repeat}, {clock_label}")
    _print("  tiers: " + "; ".join(f"{be.local_label(k)}: {t}" for k, t in tiers.items()))
    _print()
    whole = be.whole_map(whole_sizes, repeat=args.repeat)
    at["whole"] = load()
    _print(be.render_whole(whole))
    _print(f"  {at['whole']} best of {args.repeat}, {clock_label}")
    n_mid = whole_sizes[min(1, len(whole_sizes) - 1)]
    per_match = be.per_match_rate(n_mid)
    vec_rate = whole["translate every vertex"][
        max(k for k in whole["translate every vertex"] if k <= 2 * n_mid)
    ][0]
    _print(
        f"(translate every vertex through the per-match path at ~{n_mid:,} darts: "
        f"{per_match / 1e6:.2f}M darts/s, i.e. the vectorised path is "
        f"{vec_rate / per_match:.0f}× faster)"
    )
    _print()

    # -- jerboapy ----------------------------------------------------------------------------------
    ours_cut = be.cut_edges_on_polygon(n_face, k_cut, args.repeat)
    jb_cut = jb_err = None
    if not args.no_peers:
        got, jb_err = peer("jerboapy", "cut_edges", n=n_face, k=k_cut, repeat=args.repeat)
        jb_cut = got["us_per_application"] if got else None
    at["jerboapy"] = load()
    _print(f"Side by side with jerboapy 0.5.396 (C++ core, called from Python) {at['jerboapy']}")
    if jb_err:
        _print(f"  jerboapy unavailable: {jb_err}")
    header = f"  {'operation':<52}{'gmaprewrite':>14}{'jerboapy':>14}{'jerboapy/ours':>15}"
    _print(header)
    _print("  " + "-" * (len(header) - 2))
    jb_s = f"{jb_cut:.1f} µs" if jb_cut else "—"
    ratio = f"{jb_cut / ours_cut:.2f}" if jb_cut else "—"
    _print(
        f"  {f'cut an edge of a {n_face:,}-sided face (×{k_cut})':<52}"
        f"{f'{ours_cut:.1f} µs':>14}{jb_s:>14}{ratio:>15}"
    )
    for n in whole_sizes[:2]:
        N, ours_t = be.translate_component(n, args.repeat)
        jb = None
        if not args.no_peers and not jb_err:
            got, err = peer("jerboapy", "translate_all", w=be.side_for(n), repeat=args.repeat)
            jb = got["seconds"] if got else None
            if err:
                _print(f"  jerboapy translate_all failed: {err}")
        jb_s = f"{N / jb / 1e6:.2f}M/s" if jb else "—"
        ratio = f"{jb / ours_t:.2f}" if jb else "—"
        _print(
            f"  {f'translate a whole grid of {N:,} darts (darts/s)':<52}"
            f"{f'{N / ours_t / 1e6:.2f}M/s':>14}{jb_s:>14}{ratio:>15}"
        )
    cut_tier = be.Engine(be.polygon(8), jit=be.JIT).tier(be.LIB["fold_edge"])
    _print(
        f"  (ratio > 1: gmaprewrite is faster; best of {args.repeat} on both sides; "
        f"ours: edge cutting on the {cut_tier} tier)\n"
    )

    # -- ReGraph / networkx ----------------------------------------------------------------------------
    ours_sub = be.subdivide_cycle(n_face, k_sub, args.repeat)
    ours_batch, batch_vec = be.subdivide_cycle_batch(n_face, k_sub, args.repeat)
    rg = rg_err = None
    if not args.no_peers:
        rg, rg_err = peer("regraph", "subdivide", n=n_face, k=k_sub, repeat=args.repeat)
    _print(
        f"Plain-graph rewrite sequence: subdivide {k_sub} edges of a {n_face:,}-node cycle at "
        "known matches, the new node at the midpoint (mean over the sequence)"
    )
    if rg_err:
        _print(f"  ReGraph unavailable: {rg_err}")
    _print(f"  {'system':<56}{'µs per rewrite':>16}{'÷ ours (1 by 1)':>17}")
    rows = [("gmaprewrite engine, one application at a time (fold_edge)", ours_sub)]
    tag = "vectorised" if batch_vec else "per match"
    rows.append((f"gmaprewrite engine, the sequence as one batch ({tag})", ours_batch))
    if rg:
        rows.append(("ReGraph 2.0.1 NXGraph.rewrite (SqPO) + attributes", rg["regraph_us"]))
        rows.append(("networkx 3, the edits by hand (no rule, no checks)", rg["networkx_us"]))
    for name, us in rows:
        _print(f"  {name:<56}{us:>16.2f}{us / ours_sub:>17.2f}")
    at["regraph"] = load()
    _print(f"  {at['regraph']} best of {args.repeat}, {clock_label}")
    _print()

    # -- scaling (issue 13 item 4) --------------------------------------------------------------------
    widths = [16, 32] if args.quick else [16, 32, 45]
    sc = apply_all_scaling(widths, max(1, min(args.repeat, 2)))
    at["apply_all"] = load()
    _print(f"apply_all(remove_edge), no hooks, until no match is left {at['apply_all']}")
    _print(
        f"  {'darts':>8}{'steps':>8}{'seconds':>10}{'ms/step':>10}{'relabelled':>12}{'µs/relabelled':>15}"
    )
    for n, st, t, rel in sc:
        _print(
            f"  {n:>8}{st:>8}{t:>10.2f}{t / st * 1e3:>10.3f}{rel:>12}{t / max(rel, 1) * 1e6:>15.2f}"
        )
    _print(
        "  (every step mixes the two face colours over the merged face, which grows to the whole\n"
        "  grid: the relabelled darts are the work done; µs per relabelled dart should stay flat)"
    )
    ms = matcher_scaling([1000, 4000] if args.quick else [1000, 4000, 16000], args.repeat)
    at["matcher"] = load()
    _print(f"find_matches of an α0 pair on a ladder, no hook {at['matcher']}")
    _print(f"  {'elements':>10}{'matches':>9}{'seconds':>10}{'µs/element':>12}")
    for n, k, t in ms:
        _print(f"  {n:>10}{k:>9}{t:>10.3f}{t / n * 1e6:>12.2f}")
    _print()

    # -- targets ------------------------------------------------------------------------------------------
    big = max(sizes)
    _print(f"Targets (issue 13) {load()} best of {args.repeat}, {clock_label}")
    verdicts = []

    def verdict(name: str, value: str, ok: bool | None, table: str) -> None:
        tag = "—" if ok is None else ("met" if ok else "MISSED")
        verdicts.append((name, ok))
        _print(f"  {name:<62}{value:>18}  {tag:<7}{at[table]} best of {args.repeat}")

    for op in SMALL_RULES:
        big_n = max(loc[op])
        v = loc[op][big_n]
        verdict(
            f"{be.local_label(op)} ≤ {TARGET_LOCAL_US:.0f} µs at {big_n:,} darts",
            f"{v:.1f} µs",
            v <= TARGET_LOCAL_US if big >= 1_000_000 else None,
            "local",
        )
    for op in loc:
        d = loc[op]
        r = d[max(d)] / d[min(d)]
        info = op not in be.LOCAL_OPS  # a builder's-numbering row
        verdict(
            f"{be.local_label(op)}: t({max(d):,})/t({min(d):,}) ≤ {TARGET_FLAT}"
            + (" (information)" if info else ""),
            f"{r:.2f}",
            None if info else r <= TARGET_FLAT,
            "local",
        )
    for op, d in whole.items():
        n = max(d)
        verdict(
            f"{op} ≥ {TARGET_BATCH / 1e6:.0f}M darts/s at {n:,} darts",
            f"{d[n][0] / 1e6:.2f}M/s",
            d[n][0] >= TARGET_BATCH,
            "whole",
        )
    if rg:
        r = rg["regraph_us"] / ours_batch
        verdict(
            f"≥ {TARGET_REGRAPH:.0f}× faster than ReGraph on the sequence (as a batch)",
            f"{r:.1f}×",
            r >= TARGET_REGRAPH,
            "regraph",
        )
        verdict(
            "  … one application at a time (information)",
            f"{rg['regraph_us'] / ours_sub:.1f}×",
            None,
            "regraph",
        )
    if jb_cut:
        verdict(
            "edge cutting faster than jerboapy (jerboapy/ours ≥ 1)",
            f"{jb_cut / ours_cut:.2f}",
            jb_cut >= ours_cut,
            "jerboapy",
        )
    per_rel = [t / max(rel, 1) for _n, _st, t, rel in sc]
    verdict(
        "apply_all(remove_edge): µs per relabelled dart flat (≤ 1.5×)",
        f"{per_rel[-1] / per_rel[0]:.2f}",
        per_rel[-1] / per_rel[0] <= 1.5,
        "apply_all",
    )
    per_el = [t / n for n, _k, t in ms]
    verdict(
        "find_matches without a hook: linear (µs/element ≤ 1.5×)",
        f"{per_el[-1] / per_el[0]:.2f}",
        per_el[-1] / per_el[0] <= 1.5,
        "matcher",
    )
    missed = [n for n, ok in verdicts if ok is False]
    for op in SMALL_RULES:
        if loc[op][max(loc[op])] > TARGET_LOCAL_US and big >= 1_000_000:
            _print(f"\n  where the time of {be.LOCAL_OPS[op]} goes (cProfile, ~{big:,} darts):")
            _print(profile_local(op, big))
    _print(
        f"\n{len(verdicts) - len(missed) - sum(ok is None for _, ok in verdicts)} targets met, "
        f"{len(missed)} missed; total {time.time() - t0:.0f} s"
    )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
