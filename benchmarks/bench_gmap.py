"""Timing and memory of the fast G-map store at 10⁴, 10⁵, 10⁶ darts.

Run: ``python benchmarks/bench_gmap.py [--sizes 10000 100000 1000000] [--repeat 3]
[--io-darts 1000000] [--no-store]``.

Workload: a square grid of quads (8 darts per quad) as a 2-G-map with a 2D position
``pos: ⟨1 2⟩ → point2D`` and a face colour ``col: ⟨0 1⟩ → color`` (float columns).
For each size it times (median of *repeat*, caches cleared before each run):

- ``build``: :func:`gmaprewrite.gmap.build.grid_quads` (α arrays and both embeddings);
- ``validate``: :meth:`GMap.validate` — involutions, 0202 cycles, Def 5 consistency of
  both embeddings, totality;
- ``cells``: :meth:`GMap.cell_counts` (vertex, edge, face orbits for every dart);
- ``vertex orbits``: :meth:`GMap.orbit_groups` ``("<1 2>")`` — every vertex orbit, as
  arrays of darts (vectorised labelling + grouping);
- ``vertex walk (py)``: one :meth:`GMap.orbit` call per vertex (Python BFS), the
  dart-at-a-time traversal an engine uses locally;

and prints darts/s, ns/dart and bytes/dart of the store (:meth:`GMap.nbytes`).  Targets
(issue 3): validation ≥ 10⁷ darts/s, all-vertex-orbit traversal ≥ 5·10⁶ darts/s,
≤ 64 bytes/dart.  CGAL's GMap<2> on this kind of machine (``shared/notes/peers.md``):
40 bytes/dart, is_valid 15 ns/dart, one-dart-per-vertex traversal 18 ns/dart.

Mesh input/output and start-up (issue 14), each the best of *repeat* runs, with the
load average printed beside it (the machine is shared): read a ~10⁶-dart OFF quad grid
(target ≤ 1.5 s), write it (≤ 1 s), meshio's read side by side (of the same OBJ; for
OFF of the grid cut into triangles, read by both: meshio's OFF reader takes triangles
only),
``gmaprewrite info`` on it as a command (≤ 3 s wall), ``python -c "import
gmaprewrite"`` (≤ 0.3 s) and ``gmaprewrite --help`` (≤ 0.5 s).  Each row ends with its
verdict.
"""

from __future__ import annotations

import argparse
import math
import os
import statistics
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from gmaprewrite.data.paper import Color
from gmaprewrite.gmap.build import grid_quads
from gmaprewrite.gmap.store import GMap

COLOUR = Color(0.25, 0.5, 1.0)


def timed(fn: Callable[[], object], repeat: int, before: Callable[[], None] | None = None) -> float:
    times = []
    for _ in range(repeat):
        if before is not None:
            before()
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def grid_for(darts: int) -> tuple[int, int]:
    quads = max(1, darts // 8)
    w = max(1, int(math.sqrt(quads)))
    return w, max(1, quads // w)


def vertex_walk(M: GMap) -> int:
    total = 0
    for r in M.representatives("<1 2>").tolist():
        total += len(M.orbit(r, "<1 2>"))
    return total


def run(sizes: list[int], repeat: int, walk_limit: int) -> list[dict[str, object]]:
    rows = []
    for target in sizes:
        w, h = grid_for(target)
        build_t = timed(lambda w=w, h=h: grid_quads(w, h, col=COLOUR), repeat)
        M = grid_quads(w, h, col=COLOUR)
        N = len(M)
        assert M.validate() == [], "the benchmark grid must be valid"
        clear = M.clear_caches
        res = {
            "darts": N,
            "grid": f"{w}×{h}",
            "build": build_t,
            "validate": timed(M.validate, repeat, clear),
            "cells": timed(M.cell_counts, repeat, clear),
            "vertex orbits": timed(lambda M=M: M.orbit_groups("<1 2>"), repeat, clear),
            "bytes/dart": M.nbytes(per_dart=True),
        }
        if walk_limit >= N:
            res["vertex walk (py)"] = timed(lambda M=M: vertex_walk(M), 1, clear)
        rows.append(res)
    return rows


def best(fn: Callable[[], object], repeat: int) -> float:
    """The best wall time of *repeat* runs of *fn*."""
    out = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        out.append(time.perf_counter() - t0)
    return min(out)


def _command(argv: list[str]) -> Callable[[], object]:
    def go() -> object:
        return subprocess.run(argv, check=True, capture_output=True)

    return go


def meshio_refusal(path: str) -> str | None:
    """Why ``meshio.read(path)`` refuses the file (its own message), or ``None`` when it
    reads it.  meshio prints its reason and exits (``SystemExit(1)``: the benchmark used
    to print that ``1`` as "refused (1)")."""
    import contextlib
    import io

    import meshio

    said = io.StringIO()
    try:
        with contextlib.redirect_stdout(said), contextlib.redirect_stderr(said):
            meshio.read(path)
    except (Exception, SystemExit) as exc:
        lines = [ln.strip() for ln in said.getvalue().splitlines() if ln.strip()]
        lines += [ln for ln in str(exc).splitlines() if ln.strip() and ln.strip() != "1"]
        return "; ".join(lines) or type(exc).__name__
    return None


def meshio_off_rows(
    M: GMap, tmp: str, quad_off: str, repeat: int, load: Callable[[], str]
) -> list[tuple[str, float, float | None, str]]:
    """meshio beside our OFF reader on a file both read.  meshio's OFF reader takes
    triangles only ("Can only read triangular faces"), so the quad grid's OFF is not
    such a file: the same grid cut into triangles (each quad along its diagonal, about
    1.5 × the darts) is written as OFF and read by both, on the same file."""
    from gmaprewrite.gmap.build import grid_triangles
    from gmaprewrite.gmap.io import read_off, write_off

    rows: list[tuple[str, float, float | None, str]] = []
    why = meshio_refusal(quad_off)
    if why is not None:
        rows.append(
            (
                f"meshio.read of the quad OFF: not readable by meshio ({why.split('; ')[0][:60]})",
                math.nan,
                None,
                load(),
            )
        )
    w, h = grid_for(len(M))
    T = grid_triangles(w, h)
    t_off = os.path.join(tmp, "triangles.off")
    write_off(T, t_off)
    t = best(lambda: read_off(t_off), repeat)
    rows.append((f"read OFF, the grid as triangles, {len(T):,} darts", t, None, load()))
    why = meshio_refusal(t_off)
    if why is not None:  # pragma: no cover - meshio reads triangle OFF
        rows.append(
            (f"meshio.read of the same triangle OFF: refused ({why[:70]})", math.nan, None, load())
        )
    else:
        import meshio

        t = best(lambda: meshio.read(t_off), repeat)
        rows.append(("meshio.read of the same triangle OFF (no G-map built)", t, None, load()))
    return rows


def io_rows(darts: int, repeat: int) -> list[tuple[str, float, float | None, str]]:
    """``(what, best seconds, target or None, load average when measured)`` rows."""
    from gmaprewrite.gmap.io import read_off, write_off

    w, h = grid_for(darts)
    M = grid_quads(w, h)
    rows: list[tuple[str, float, float | None, str]] = []

    def load() -> str:
        return "{:.2f} {:.2f} {:.2f}".format(*os.getloadavg())

    with tempfile.TemporaryDirectory() as tmp:
        p = os.path.join(tmp, "grid.off")
        t = best(lambda: write_off(M, p), repeat)
        rows.append((f"write OFF, {len(M):,} darts", t, 1.0, load()))
        t = best(lambda: read_off(p), repeat)
        rows.append((f"read OFF, {len(M):,} darts", t, 1.5, load()))
        try:
            import meshio
        except ImportError:  # pragma: no cover - the mesh extra is absent
            meshio = None
        if meshio is not None:
            rows.extend(meshio_off_rows(M, tmp, p, repeat, load))
        from gmaprewrite.gmap.io import read_obj, write_obj

        q = os.path.join(tmp, "grid.obj")
        write_obj(M, q)
        t = best(lambda: read_obj(q), repeat)
        rows.append((f"read OBJ, {len(M):,} darts", t, None, load()))
        if meshio is not None:
            t = best(lambda: meshio.read(q), repeat)
            rows.append(("meshio.read of the same OBJ (no G-map built)", t, None, load()))
        exe = [sys.executable, "-m", "gmaprewrite"]
        t = best(_command([*exe, "info", p]), repeat)
        rows.append((f"gmaprewrite info on it (wall, {len(M):,} darts)", t, 3.0, load()))
    t = best(_command([sys.executable, "-c", "import gmaprewrite"]), repeat)
    rows.append(('python -c "import gmaprewrite"', t, 0.3, load()))
    t = best(_command([sys.executable, "-m", "gmaprewrite", "--help"]), repeat)
    rows.append(("gmaprewrite --help", t, 0.5, load()))
    return rows


def print_io(rows: list[tuple[str, float, float | None, str]], repeat: int) -> None:
    print(f"\nmesh input/output and start-up (best of {repeat}; load average 1/5/15 min)\n")
    print("| what | best (s) | target (s) | verdict | load |")
    print("|---|---:|---:|---|---|")
    for what, t, target, load in rows:
        verdict = "—" if target is None else ("met" if t <= target else "MISSED")
        if math.isnan(t):
            print(f"| {what} | — | — | — | {load} |")
            continue
        tgt = "—" if target is None else f"{target:g}"
        print(f"| {what} | {t:.3f} | {tgt} | {verdict} | {load} |")


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", type=int, nargs="+", default=[10_000, 100_000, 1_000_000])
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument(
        "--walk-limit",
        type=int,
        default=1_000_000,
        help="largest map for the Python per-vertex walk",
    )
    ap.add_argument(
        "--io-darts", type=int, default=1_000_000, help="darts of the OFF grid (0: skip)"
    )
    ap.add_argument("--no-store", action="store_true", help="only the input/output rows")
    args = ap.parse_args(argv)
    if args.io_darts:
        print_io(io_rows(args.io_darts, args.repeat), args.repeat)
    if args.no_store:
        return
    rows = run(args.sizes, args.repeat, args.walk_limit)
    ops = ["build", "validate", "cells", "vertex orbits", "vertex walk (py)"]
    print("fast G-map store: quad grid, 2-G-map with pos (point2D) and col (color)\n")
    print("| darts | grid | operation | time (ms) | darts/s | ns/dart |")
    print("|---:|---|---|---:|---:|---:|")
    for r in rows:
        for op in ops:
            if op not in r:
                continue
            t = float(r[op])  # type: ignore[arg-type]
            n = int(r["darts"])  # type: ignore[arg-type]
            print(
                f"| {n:,} | {r['grid']} | {op} | {t * 1e3:.1f} | {n / t:,.3g} | {t / n * 1e9:.1f} |"
            )
    print("\n| darts | bytes/dart |")
    print("|---:|---:|")
    for r in rows:
        print(f"| {int(r['darts']):,} | {float(r['bytes/dart']):.1f} |")  # type: ignore[arg-type]
    big = rows[-1]
    n = int(big["darts"])  # type: ignore[arg-type]
    v = n / float(big["validate"])  # type: ignore[arg-type]
    t = n / float(big["vertex orbits"])  # type: ignore[arg-type]
    b = float(big["bytes/dart"])  # type: ignore[arg-type]
    print(
        f"\ntargets at {n:,} darts: validation {v:,.3g} darts/s (≥ 1e7: "
        f"{'met' if v >= 1e7 else 'MISSED'}), vertex orbits {t:,.3g} darts/s (≥ 5e6: "
        f"{'met' if t >= 5e6 else 'MISSED'}), {b:.1f} bytes/dart (≤ 64: "
        f"{'met' if b <= 64 else 'MISSED'})"
    )
    print(
        "CGAL GMap<2> reference (peers.md): 40 bytes/dart, is_valid 15 ns/dart, "
        "one-dart-per-vertex traversal 18 ns/dart"
    )


if __name__ == "__main__":
    main()
