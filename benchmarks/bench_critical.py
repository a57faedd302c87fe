"""Time to compute the critical pairs of the paper's library at a given bound.

Run: ``python benchmarks/bench_critical.py [--file paper.rules] [--names a,b,...]
[--max-darts N | --margin M] [--repeat R] [--matrix]``.

For every unordered pair of rules of the file (or of ``--names``) it enumerates every
2-G-map of at most N darts around the larger pattern (``--max-darts``; by default
``max(|L1|, |L2|) + margin`` per pair) and applies both rules literally
(:func:`gmaprewrite.checks.critical_pairs.critical_pairs`).  Each pair is timed best of
R in CPU time (``--method both``: the literal and the fast method timed in one run and
their pairs compared); the table prints the number of critical pairs by outcome, how many are essential
(:func:`~gmaprewrite.checks.critical_pairs.essential_pairs`, with the time the reduction
took) and the time, then the total.  ``os.getloadavg()`` is printed before and after: the machine is shared, and a
loaded machine makes every row slower.  ``--matrix`` also prints the conflict matrix.

``--batch W`` instead measures what the analysis buys the batch engine: a simultaneous
batch of ``triangulate`` at every triangle of a W × W triangle grid on the per-match
path (``vectorise=False``), with and without the rule's
:func:`~gmaprewrite.checks.critical_pairs.independence_certificate` (which skips the
orbit-sharing check), CPU time best of R, the maps compared bit for bit.
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from collections import Counter
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import numpy as np

from gmaprewrite.checks.critical_pairs import (
    ConflictMatrix,
    critical_pairs,
    essential_pairs,
    independence_certificate,
)
from gmaprewrite.data import BLUE
from gmaprewrite.engine import Engine, apply_batch
from gmaprewrite.engine import batch as batch_module
from gmaprewrite.gmap.build import grid_triangles
from gmaprewrite.schemes.library import load_library_file


def _arrays(M):
    low = M.lowlevel()
    out = [np.asarray(low.alive), np.asarray(low.alpha)]
    for _k, c in sorted(low.columns.items()):
        out += [np.asarray(c.mask), np.asarray(c.data)]
    return out


def bench_batch(w: int, repeat: int) -> int:
    """Simultaneous per-match batches with and without the certificate."""
    rule = load_library_file("triangulation.rules")["triangulate"]
    t = time.process_time()
    cert = independence_certificate(rule)
    t_cert = time.process_time() - t
    print(f"load average before: {os.getloadavg()}")
    print(f"certificate of {rule.name!r}: {cert!r}, {t_cert:.2f} s CPU (once per rule)")
    print(f"{'batch (' + str(2 * w * w) + ' triangles)':40} {'total s':>9} {'check s':>9}")
    results = {}
    for label, c in (("without certificate", None), ("with certificate", cert)):
        best = best_fp = float("inf")
        for _ in range(repeat):
            M = grid_triangles(w, w, col=BLUE)
            hooks = M.representatives("<0 1>")
            spent = [0.0]
            real = batch_module._footprints

            def timed(*args, _real=real, _spent=spent):
                t0 = time.process_time()
                try:
                    return _real(*args)
                finally:
                    _spent[0] += time.process_time() - t0

            batch_module._footprints = timed
            try:
                t0 = time.process_time()
                apply_batch(Engine(M), rule, hooks, mode="simultaneous", vectorise=False,
                            certificate=c)  # fmt: skip
                best = min(best, time.process_time() - t0)
            finally:
                batch_module._footprints = real
            best_fp = min(best_fp, spent[0])
            results[label] = _arrays(M)
        print(f"{label:40} {best:>9.3f} {best_fp:>9.4f}", flush=True)
    same = all(np.array_equal(a, b, equal_nan=True) for a, b in zip(*results.values()))
    print(f"maps bit-identical: {same}")
    print(f"load average after: {os.getloadavg()}")
    return 0 if same else 1


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--file", default="paper.rules", help="a library rule file")
    ap.add_argument("--names", default=None, help="comma-separated rule names (default: all)")
    ap.add_argument("--max-darts", type=int, default=None, help="bound on the witness maps")
    ap.add_argument("--margin", type=int, default=0, help="darts beyond the larger pattern")
    ap.add_argument("--repeat", type=int, default=1, help="best of R runs per pair")
    ap.add_argument(
        "--method",
        default="fast",
        choices=["fast", "literal", "both"],
        help="critical_pairs' method; 'both' times the two in one run (CPU, the results compared)",
    )
    ap.add_argument("--matrix", action="store_true", help="print the conflict matrix too")
    ap.add_argument(
        "--batch",
        type=int,
        default=0,
        metavar="W",
        help="measure the certificate's saving on a W x W triangle grid instead",
    )
    args = ap.parse_args(argv)
    if args.batch:
        return bench_batch(args.batch, args.repeat)
    lib = load_library_file(args.file)
    names = args.names.split(",") if args.names else list(lib)
    print(f"load average before: {os.getloadavg()}")
    bound = (
        f"at most {args.max_darts} darts"
        if args.max_darts
        else f"max(|L1|, |L2|) + {args.margin} darts"
    )
    print(f"{args.file}: {len(names)} rules, maps of {bound}, best of {args.repeat}")
    print(
        f"{'pair':48} {'N':>3} {'pairs':>5} {'D':>4} {'V':>4} {'C':>4} {'ess':>4} {'s':>8} "
        f"{'ess s':>6}"
    )
    total = 0.0
    pairs = {}
    for i, a in enumerate(names):
        for b in names[i:]:
            best = float("inf")
            cps: list = []
            methods = ["literal", "fast"] if args.method == "both" else [args.method]
            per: dict[str, float] = {}
            got: dict[str, list] = {}
            for method in methods:
                per[method] = float("inf")
                for _ in range(args.repeat):
                    t = time.process_time()
                    cps = critical_pairs(
                        lib[a], lib[b], args.max_darts, margin=args.margin, method=method
                    )
                    per[method] = min(per[method], time.process_time() - t)
                got[method] = cps
            best = per[methods[-1]]
            if args.method == "both":
                same = [(f.first.node_map, f.second.node_map, f.clauses) for f in got["fast"]] == [
                    (g.first.node_map, g.second.node_map, g.clauses) for g in got["literal"]
                ]
                print(
                    f"  literal {per['literal']:.2f} s, fast {per['fast']:.2f} s CPU, "
                    f"same pairs: {same}, load {os.getloadavg()[0]:.1f}",
                    flush=True,
                )
            total += best
            pairs[(a, b)] = tuple(cps)
            n = args.max_darts or max(len(lib[a].L.nodes), len(lib[b].L.nodes)) + args.margin
            c = Counter(cp.outcome for cp in cps)
            t = time.perf_counter()
            ess = essential_pairs(cps)
            t_ess = time.perf_counter() - t
            print(
                f"{a + ' × ' + b:48} {n:>3} {len(cps):>5} {c['disable']:>4} {c['diverge']:>4} "
                f"{c['commute']:>4} {len(ess):>4} {best:>8.2f} {t_ess:>6.2f}",
                flush=True,
            )
    print(f"total: {total:.1f} s for {len(pairs)} pairs")
    print(f"load average after: {os.getloadavg()}")
    if args.matrix:
        print()
        print(ConflictMatrix(tuple(names), args.max_darts, pairs, args.margin).text())
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
