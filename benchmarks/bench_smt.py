"""Benchmark of the Z3 layer (gmaprewrite.smt): proofs and counterexamples by size.

Prints, for every library rule, the seconds to ``Proved`` of Thm 1's conclusion
(topology) and of Thm 4's (the scheme, on non-overlapping kernel matches) at
N = 8, 16, 32, 64 darts — bounded search only, warm caches: the shared G-map axioms of
each N and dimension are built once per process (0.6–1.7 s at N = 32 in 3D) and that
one-off cost is printed separately and *excluded* from the table (a first ``verify``
in a fresh process pays it; its printed seconds include it).  A bound below the darts
of a rule's L is raised to ``|L|`` by the search itself (``Proved`` says so).  Then the
seconds to find, minimise and replay each counterexample of the paper's negative
examples at N = 8, 16, 32, and the largest N (doubling from 8, up to 512 darts) each
check reaches within a budget.  Above 128 darts the axioms are rebuilt for each check
and building them in Python dominates (about 7 s at 128 darts in 2D, 27 s at 256, four
times more per doubling, outside the solver's time-out); so the doubling stops as soon
as a step takes more than a quarter of the budget (the next one would not fit): each
check costs at most about 1.3 × the budget, and the reported N is the largest reached
that way.  Each section prints how long it took.

    python benchmarks/bench_smt.py --no-largest    # the tables only
    python benchmarks/bench_smt.py                 # everything (about 20 minutes)
    python benchmarks/bench_smt.py --quick         # N = 8, 16 and a few rules
    python benchmarks/bench_smt.py --budget 60     # "largest N in 60 s" (the default)

Measured once (a machine shared with a parallel test run): 18.6 minutes in all — the
proof table 7.5 min, the counterexamples 15 s, the largest-N section at the default
budget of 60 s 11 min (5 rules × 2 checks; each reached N = 128 or 256).

Targets (issue 6): every library rule proved up to 32 darts in under 2 s;
counterexamples in under 1 s at N ≤ 32.

``--cli`` measures what a user waits for (issue 15 item 4): the wall time of
``gmaprewrite verify FILE RULE --max-darts 32`` from the command line, one fresh process
per rule (start-up, axioms, solving, the Lemma 2 warnings and the files included),
best of ``--repeat`` runs, with the verdict and the load average before and after;
then one ``verify FILE`` per library file (one process, the axioms shared), with its
total.  Target: ≤ 2 s per rule on an idle machine, counterexamples ≤ 1 s of checking.
``verify`` checks the rule as applied (``applied=True``): sew_edges, face_stretch and the
isotropic shear springs, whose only counterexamples are at harmful Lemma 2 overlaps that
apply refuses, are proof rows with their Lemma 2 warnings (their search is a proof
now: the 3D shear spring is the slowest row); remove_edge_inconsistent is the one
counterexample row.  Measured twice (load 7.9–11.5, best of 1, CPU = user + system of
the process and its worker; the two runs differ up to 2× on the same row): every proof
row ≤ 1.95 s CPU (slowest shear_spring_isotropic_3d 1.94–1.95, triangulate_bary_6
0.94–1.93, bending_spring_3d 1.03–1.69), remove_edge_inconsistent 0.97–1.08 s CPU with
pictures, 0.49–0.89 s with ``--no-pictures``; wall at that load is 2–5× the CPU.

    python benchmarks/bench_smt.py --cli                  # every library rule, best of 3 (and
    #                                                     each counterexample again with --no-pictures)
    python benchmarks/bench_smt.py --cli --cli-rules red_face flip_flap --repeat 5
"""

from __future__ import annotations

import argparse
import os
import re
import resource
import subprocess
import sys
import tempfile
import time

from gmaprewrite.examples.negative import NEGATIVE_EXAMPLES, lemma3_gap
from gmaprewrite.schemes.library import load_library
from gmaprewrite.smt import find_counterexample, find_overlap
from gmaprewrite.smt.encoding import BoundedGMap


def timed(f):
    t = time.perf_counter()
    v = f()
    return v, time.perf_counter() - t


def cell(v, s: float) -> str:
    mark = {"proved": "", "counterexample": "✗", "unknown": "?"}[v.kind]
    return f"{s:6.2f}{mark}"


def largest(check, budget: float, start: int = 8, cap: int = 512) -> tuple[int, float]:
    """The largest N (doubling) whose check finishes within *budget* seconds.

    Bounded: a step that takes more than a quarter of the budget is the last one (the
    next doubling costs about four times as much — the axioms are quadratic in N — and
    building them is not covered by the solver's time-out)."""
    best, t_best = 0, 0.0
    N = start
    while cap >= N:
        v, s = timed(lambda N=N: check(N, budget))
        if v.kind == "unknown" or s > budget:
            break
        best, t_best = N, s
        if 4 * s > budget:
            break
        N *= 2
    return best, t_best


#: the child processes' environment: Python's bytecode cache on (an installed package
#: has its .pyc files; PYTHONDONTWRITEBYTECODE=1 makes every start-up compile ~80
#: modules again, about 0.5 s), kept in a folder of its own outside the tree
_PYC = os.path.join(tempfile.gettempdir(), "gmaprewrite-bench-pyc")
_ENV = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}
_ENV["PYTHONPYCACHEPREFIX"] = _PYC


def _verify_cli(args: list[str]) -> tuple[float, float, str]:
    """Wall and CPU seconds (the child's user + system time: load-independent) of one
    ``gmaprewrite verify`` process, and its stdout."""
    with tempfile.TemporaryDirectory() as out:
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        t = time.perf_counter()
        p = subprocess.run(
            [sys.executable, "-m", "gmaprewrite", "verify", *args, "--out", out],
            capture_output=True,
            text=True,
            check=False,
            env=_ENV,
        )
        wall = time.perf_counter() - t
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
        cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
        return wall, cpu, p.stdout


def _verdict(text: str, name: str) -> tuple[str, str]:
    """(verdict word, checking seconds) of *name* in ``verify``'s output."""
    m = re.search(rf"^{re.escape(name)}: (\w+)", text, re.M)
    word = m.group(1) if m else "?"
    c = re.search(rf"^{re.escape(name)}: .*?\n  time: ([0-9.]+) s checking", text, re.M | re.S)
    return word, c.group(1) if c else "?"


def cli_section(names: list[str] | None, repeat: int, N: int = 32) -> None:
    """The ``--cli`` table (module docstring)."""
    from gmaprewrite.schemes.library import library_files, load_library_file

    files = {k: load_library_file(k) for k in library_files()}
    where = {nm: f for f, rules in files.items() for nm in rules}
    print(
        f"load average before: {' '.join(f'{x:.2f}' for x in os.getloadavg())} "
        f"({os.cpu_count()} cores)"
    )
    _verify_cli(["paper.rules", "red_face", "--max-darts", "8"])  # warm the bytecode cache
    print(
        f"gmaprewrite verify FILE RULE --max-darts {N}: seconds, best of {repeat} "
        f"(bytecode cached in {_PYC}); cpu = the process's user + system time"
    )
    print("rule".ljust(28) + "  verdict          best    worst  cpu best  checking")
    worst_best = 0.0
    cex: list[str] = []
    for nm in names or list(where):
        f = where[nm]
        runs = [_verify_cli([f, nm, "--max-darts", str(N)]) for _ in range(repeat)]
        best = min(t for t, _c, _ in runs)
        cpu = min(c for _t, c, _ in runs)
        word, checking = _verdict(runs[0][2], nm)
        worst_best = max(worst_best, best)
        if word == "Counterexample":
            cex.append(nm)
        print(
            f"{nm.ljust(28)}  {word:14s}  {best:6.2f}  {max(t for t, _c, _ in runs):6.2f}  "
            f"{cpu:8.2f}  {checking:>8s}",
            flush=True,
        )
    print(f"slowest rule (best of {repeat}): {worst_best:.2f} s")
    print(f"load average after: {' '.join(f'{x:.2f}' for x in os.getloadavg())}")
    if cex:
        print()
        print(
            f"counterexamples, verify FILE RULE --max-darts {N} --no-pictures (the .gmap only: "
            f"no matplotlib), best of {repeat}; target <= 1 s wall"
        )
        print("rule".ljust(28) + "  verdict          best  cpu best  verdict")
        for nm in cex:
            runs = [
                _verify_cli([where[nm], nm, "--max-darts", str(N), "--no-pictures"])
                for _ in range(repeat)
            ]
            best = min(t for t, _c, _ in runs)
            cpu = min(c for _t, c, _ in runs)
            word, _checking = _verdict(runs[0][2], nm)
            ok = "met" if best <= 1.0 else "MISSED"
            print(f"{nm.ljust(28)}  {word:14s}  {best:6.2f}  {cpu:8.2f}  {ok}", flush=True)
        print(f"load average after: {' '.join(f'{x:.2f}' for x in os.getloadavg())}")
    print()
    print(f"gmaprewrite verify FILE --max-darts {N} (one process per file, axioms shared)")
    for f, rules in files.items():
        if names and not set(names) & set(rules):
            continue
        t, cpu, text = _verify_cli([f, "--max-darts", str(N)])
        total = re.search(r"verified in ([0-9.]+) s wall \(([0-9.]+) s checking", text)
        extra = f" (in the worker {total.group(1)} s, {total.group(2)} s checking)" if total else ""
        print(f"  {f}: {len(rules)} rules, {t:.2f} s wall, {cpu:.2f} s cpu{extra}", flush=True)
    print(f"load average after: {' '.join(f'{x:.2f}' for x in os.getloadavg())}")


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--budget", type=float, default=60.0)
    ap.add_argument("--no-largest", action="store_true")
    ap.add_argument("--rules", nargs="*")
    ap.add_argument("--cli", action="store_true", help="only the command-line table")
    ap.add_argument("--cli-rules", nargs="*", help="rules of the --cli table (default all)")
    ap.add_argument("--repeat", type=int, default=3, help="runs per rule (--cli): best of R")
    ap.add_argument(
        "--largest-rules",
        nargs="*",
        default=["red_face", "remove_edge", "flip_flap", "triangulate_6", "bending_spring_3d"],
    )
    args = ap.parse_args()
    if args.cli:
        cli_section(args.cli_rules, args.repeat)
        return 0
    sizes = [8, 16] if args.quick else [8, 16, 32, 64]
    lib = load_library()
    names = args.rules or (
        ["translate_vertex", "remove_edge", "flip_flap", "loop_subdivision", "triangulate_6"]
        if args.quick
        else list(lib)
    )
    t_all = time.perf_counter()
    print("one-off construction of the shared G-map axioms (per process, per N and n):")
    for N in sizes:
        _, s2 = timed(lambda N=N: BoundedGMap(N, 2).axioms())
        _, s3 = timed(lambda N=N: BoundedGMap(N, 3).axioms())
        print(f"  N = {N:3d}: {s2:5.2f} s (2D), {s3:5.2f} s (3D)")
    print()
    print("seconds to Proved, bounded search (✗ counterexample, ? unknown)")
    head = (
        "rule".ljust(28)
        + "".join(f"  topo N={N:<3d}" for N in sizes)
        + "".join(f"  thm4 N={N:<3d}" for N in sizes)
    )
    print(head)
    worst32 = 0.0
    for nm in names:
        s = lib[nm]
        row = nm.ljust(28)
        for N in sizes:
            v, t = timed(
                lambda N=N, s=s: find_counterexample(s, N, check="topology", method="bounded")
            )
            row += f"  {cell(v, t):>10s}"
            if N <= 32 and v.proved:
                worst32 = max(worst32, t)
        for N in sizes:
            v, t = timed(
                lambda N=N, s=s: find_counterexample(s, N, nonoverlap=True, method="bounded")
            )
            row += f"  {cell(v, t):>10s}"
            if N <= 32 and v.proved:
                worst32 = max(worst32, t)
        print(row, flush=True)
    print(f"slowest proof at N ≤ 32: {worst32:.2f} s")
    print(f"(section: {time.perf_counter() - t_all:.0f} s)")
    t_section = time.perf_counter()
    print()
    print("seconds to a minimised, replayed counterexample")
    cases = []
    for fig, mk in NEGATIVE_EXAMPLES.items():
        ex = mk()
        if fig == "15b":
            continue  # never derives: proved statically
        if fig == "40":
            cases.append((f"Fig {fig} (overlap)", lambda N, ex=ex: find_overlap(ex.rule, N)))
        else:
            cases.append(
                (
                    f"Fig {fig}",
                    lambda N, ex=ex: find_counterexample(
                        ex.rule, N, ex.dimension, embeddings=ex.embeddings or None
                    ),
                )
            )
    gap = lemma3_gap()
    cases.append(("Lemma 3 gap", lambda N: find_counterexample(gap.rule, N, nonoverlap=True)))
    cex_sizes = [8, 16] if args.quick else [8, 16, 32]
    print("case".ljust(24) + "".join(f"  N={N:<4d}" for N in cex_sizes) + "  darts")
    worst = 0.0
    for label, f in cases:
        row = label.ljust(24)
        darts = ""
        for N in cex_sizes:
            v, t = timed(lambda N=N, f=f: f(N))
            row += f"  {cell(v, t):>7s}"
            worst = max(worst, t)
            if v.kind == "counterexample":
                darts = str(v.darts)
        print(row + f"  {darts:>5s}", flush=True)
    print(f"slowest counterexample at N ≤ {cex_sizes[-1]}: {worst:.2f} s")
    print(f"(section: {time.perf_counter() - t_section:.0f} s)")
    if args.no_largest:
        return 0
    print()
    t_section = time.perf_counter()
    print(f"largest N (doubling from 8) reached within {args.budget:.0f} s per check")
    print("rule".ljust(28) + "  topology          thm4")
    for nm in args.largest_rules if not args.quick else names[:2]:
        s = lib[nm]
        a = largest(
            lambda N, b, s=s: find_counterexample(
                s, N, check="topology", method="bounded", timeout=b
            ),
            args.budget,
        )
        b = largest(
            lambda N, bb, s=s: find_counterexample(
                s, N, nonoverlap=True, method="bounded", timeout=bb
            ),
            args.budget,
        )
        print(
            f"{nm.ljust(28)}  N={a[0]:<4d} ({a[1]:5.1f} s)  N={b[0]:<4d} ({b[1]:5.1f} s)",
            flush=True,
        )
    print(f"(section: {time.perf_counter() - t_section:.0f} s)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
