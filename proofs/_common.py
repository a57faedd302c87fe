"""Shared machinery of the proof modules: reports, the command line, the free algebra,
the exhaustive enumeration of small G-maps around a match, generated rules.

Every module ``proofs.<result>`` has ``run(max_darts, ...) -> Report`` and a ``main``;
``python -m proofs.theorem1 --max-darts 32`` prints the report and exits with status 0
iff every expectation holds.  The ``test_proofs.py`` beside them runs each module at a
small bound under pytest.
"""

from __future__ import annotations

import argparse
import inspect
import random
import sys
import time
from collections.abc import Callable, Hashable, Iterator, Sequence
from dataclasses import dataclass, field
from numbers import Number
from typing import Any

from gmaprewrite.category import Graph, Labels
from gmaprewrite.data.algebra import Algebra
from gmaprewrite.data.signature import as_sort
from gmaprewrite.gmap.enumeration import completions
from gmaprewrite.gmap.topological import orbit_classes
from gmaprewrite.smt.campaign import add_runner_arguments, runner_errors
from gmaprewrite.smt.progress import progress_printer

__all__ = [
    "Free",
    "Line",
    "Report",
    "completions",
    "free_algebra",
    "free_labels",
    "generated_rules",
    "main_for",
]


# -- reports --------------------------------------------------------------------------------
@dataclass
class Line:
    """One mechanical check: a subject, the claim, what was expected and what came."""

    subject: str
    claim: str
    expected: str
    got: str
    ok: bool
    seconds: float = 0.0
    detail: str = ""


@dataclass
class Report:
    """The lines of one result's check."""

    title: str
    lines: list[Line] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)

    def add(self, *a: Any, **k: Any) -> Line:
        line = Line(*a, **k)
        self.lines.append(line)
        return line

    @property
    def ok(self) -> bool:
        return all(x.ok for x in self.lines)

    def failures(self) -> list[Line]:
        return [x for x in self.lines if not x.ok]

    def table(self) -> str:
        head = ("subject", "claim", "expected", "got", "ok", "s", "detail")
        rows = [
            (
                x.subject,
                x.claim,
                x.expected,
                x.got,
                "yes" if x.ok else "NO",
                f"{x.seconds:.2f}",
                x.detail[:90],
            )
            for x in self.lines
        ]
        w = [max(len(r[c]) for r in [head, *rows]) for c in range(len(head))]
        out = [self.title, "=" * len(self.title)]
        out += [
            "  ".join(r[c].ljust(w[c]) for c in range(len(head))).rstrip() for r in [head, *rows]
        ]
        passed = sum(x.ok for x in self.lines)
        out.append(f"{passed}/{len(self.lines)} expectations hold")
        out += [f"note: {n}" for n in self.notes]
        return "\n".join(out)


def main_for(
    run: Callable[..., Report], doc: str, default: int
) -> Callable[[Sequence[str] | None], int]:
    """The ``main`` of a proof module.

    Options offered are those *run* accepts: ``--max-darts N`` always; ``--timeout S``
    (per solver call), ``--budget S`` (wall-clock budget of an exhaustive enumeration; a
    run that reaches it fails, it is not exhaustive), ``--limit K`` (maps per scheme: a
    sample, not a proof), ``--names A,B`` (schemes to run); ``--workers N``,
    ``--scheduler ADDR``, ``--store PATH`` (the exhaustive modules: one Dask job per
    scheme, :func:`gmaprewrite.smt.campaign.run_campaign`, resumable from the store).
    Progress is a bar on a terminal (:mod:`gmaprewrite.smt.progress`), nothing otherwise.
    """
    params = inspect.signature(run).parameters
    accepted = set(params)

    def default_of(name: str) -> Any:
        d = params[name].default
        return None if d is inspect.Parameter.empty else d

    def main(argv: Sequence[str] | None = None) -> int:
        ap = argparse.ArgumentParser(
            description=doc.strip().splitlines()[0],
            epilog=doc,
            formatter_class=argparse.RawDescriptionHelpFormatter,
        )
        ap.add_argument("--max-darts", type=int, default=default, help=f"bound (default {default})")
        if "timeout" in accepted:
            ap.add_argument(
                "--timeout",
                type=float,
                default=default_of("timeout"),
                help=f"seconds per solver call ({default_of('timeout')})",
            )
        if "budget" in accepted:
            ap.add_argument(
                "--budget",
                type=float,
                default=None,
                help="wall-clock seconds for the enumeration (default: none); reaching it fails",
            )
        if "limit" in accepted:
            ap.add_argument(
                "--limit",
                type=int,
                default=default_of("limit"),
                help="maps per scheme: a sample, not a proof (default: every map)",
            )
        if "names" in accepted:
            ap.add_argument("--names", default=None, help="comma-separated scheme names")
        if "runner" in accepted:
            add_runner_arguments(ap)
        args = ap.parse_args(argv)
        if args.max_darts < 1:
            ap.error(f"--max-darts must be at least 1, not {args.max_darts}")
        kw: dict[str, Any] = {}
        for opt in ("timeout", "budget", "limit"):
            if opt in accepted:
                kw[opt] = getattr(args, opt)
        if "names" in accepted and args.names:
            kw["names"] = tuple(x.strip() for x in args.names.split(",") if x.strip())
        if "runner" in accepted and (args.workers or args.scheduler or args.store):
            kw["runner"] = {
                "scheduler": args.scheduler,
                "workers": args.workers,
                "store": args.store,
            }
        t0 = time.perf_counter()
        title = doc.strip().split("(")[0][:30].strip() or "proof"

        with runner_errors(ap), progress_printer(title) as bar:
            if "progress" in accepted:
                kw["progress"] = bar
            rep = run(args.max_darts, **kw)
        print(rep.table())
        print(f"({time.perf_counter() - t0:.1f} s)")
        return 0 if rep.ok else 1

    return main


def verdict_text(v: Any) -> str:
    if v.kind == "counterexample":
        return f"counterexample ({v.darts} darts)"
    if v.kind == "proved":
        return "proved" if v.bound is not None else "proved (every size)"
    return v.kind


# -- the free algebra -------------------------------------------------------------------------
@dataclass(frozen=True)
class Free:
    """A value of the free (term) algebra: a generator or a function applied to values.

    Equal values are equal terms, so an equation that holds here holds in every
    algebra of the signature (the free algebra is initial)."""

    sort: str
    head: str
    args: tuple[Any, ...] = ()

    def __str__(self) -> str:
        if not self.args:
            return self.head
        return f"{self.head}({', '.join(map(str, self.args))})"


def free_algebra(signature: Any) -> Algebra:
    """The free algebra of *signature* (number literals are kept as reals)."""
    carriers = {}
    for s in signature.sorts:
        carriers[s] = lambda v, s=s: (
            (isinstance(v, Free) and v.sort == s)
            or (s == "real" and isinstance(v, Number) and not isinstance(v, bool))
        )
    functions: dict[Any, Any] = {}
    for sym in signature.functions:
        res = str(as_sort(sym.result_sort))
        if sym.arity == 0:
            functions[sym] = Free(res, sym.name)
        else:
            functions[sym] = lambda *a, sym=sym, res=res: Free(res, sym.name, tuple(a))
    return Algebra(signature, carriers, functions)


def free_labels(G: Graph, embeddings: Sequence[Any]) -> Graph:
    """G with one generator per ⟨o⟩-orbit and embedding (``pos3``, ``col0``…)."""
    recs: dict[Hashable, dict[str, Any]] = {v: {} for v in G.nodes}
    for e in embeddings:
        for k, cls in enumerate(orbit_classes(G, e.orbit)):
            val = Free(e.sort, f"{e.name}{k}")
            for v in cls:
                recs[v][e.name] = val
    return G.with_node_labels({v: Labels(r) for v, r in recs.items()})


# -- exhaustive enumeration: gmaprewrite.gmap.enumeration.completions (imported above) ---------


# -- generated rules ----------------------------------------------------------------------------
def try_sew(alpha: dict[int, dict[int, int]], n: int, i: int, u: int, v: int) -> bool:
    """i-sew u and v with their ⟨J⟩-orbits, J = {j : |i − j| ≥ 2}, when that keeps a
    G-map (the orbits are isomorphic by φ commuting with every αj, all i-free, and φ
    extends to a fixpoint-free involution); return whether it was done."""
    J = [j for j in range(n + 1) if abs(j - i) >= 2]
    phi: dict[int, int] = {}
    todo = [(u, v)]
    while todo:
        x, y = todo.pop()
        if x in phi:
            if phi[x] != y:
                return False
            continue
        phi[x] = y
        todo.extend((alpha[j][x], alpha[j][y]) for j in J)
    if len(set(phi.values())) != len(phi):
        return False
    for x, y in phi.items():
        if x == y or alpha[i][x] != x or alpha[i][y] != y or phi.get(y, x) != x:
            return False
    for x, y in phi.items():
        alpha[i][x] = y
        alpha[i][y] = x  # an involution: the reverse link too
    return True


def random_gmap_alpha(rng: random.Random, n: int, k: int, sews: int) -> list[dict[int, int]]:
    """A random n-G-map on k darts by legal sewing (α as dictionaries)."""
    alpha = {i: {d: d for d in range(k)} for i in range(n + 1)}
    for _ in range(sews):
        i = rng.randrange(n + 1)
        u, v = rng.randrange(k), rng.randrange(k)
        if u != v:
            try_sew(alpha, n, i, u, v)
    return [alpha[i] for i in range(n + 1)]


def generated_rules(count: int, *, n: int = 2, seed: int = 0) -> Iterator[tuple[str, Any]]:
    """Random topological rules: L is a random sub-pattern of a random small G-map, R is
    L after random edits (unsew an i-link, sew two i-free nodes, add an isolated dart,
    delete a fully matched isolated dart).  Rules of every kind come out; the
    checkers sort them."""
    from gmaprewrite.category import Rule

    rng = random.Random(seed)
    made = 0
    tries = 0
    while made < count and tries < 50 * count:
        tries += 1
        k = rng.randint(2, 6)
        alpha = random_gmap_alpha(rng, n, k, rng.randint(1, 8))
        keep = sorted(rng.sample(range(k), rng.randint(1, k)))
        names = {d: f"v{d}" for d in keep}
        full = rng.random() < 0.5
        edges = []
        for i in range(n + 1):
            for d in keep:
                e = alpha[i][d]
                if e in names and d <= e and (full or rng.random() < 0.8):
                    edges.append((names[d], names[e], i))
        mark = "•"
        L = Graph.undirected([names[d] for d in keep], edges, dict.fromkeys(names.values(), mark))
        R_edges = list(edges)
        R_nodes = [names[d] for d in keep]
        for _ in range(rng.randint(1, 3)):
            op = rng.random()
            if op < 0.35 and R_edges:
                u, v, i = R_edges.pop(rng.randrange(len(R_edges)))
                if u != v:
                    R_edges += [(u, u, i), (v, v, i)]
                else:
                    R_edges.append((u, v, i))
            elif op < 0.7:
                i = rng.randrange(n + 1)
                loops = [(u, v, j) for (u, v, j) in R_edges if u == v and j == i]
                if len(loops) >= 2:
                    a, b = rng.sample(loops, 2)
                    R_edges.remove(a)
                    R_edges.remove(b)
                    R_edges.append((a[0], b[0], i))
            elif op < 0.85:
                w = f"w{len(R_nodes)}"
                R_nodes.append(w)
                R_edges += [(w, w, i) for i in range(n + 1)]
            else:
                iso = [
                    x
                    for x in R_nodes
                    if x in L.nodes
                    and sorted(j for (u, v, j) in R_edges if u == v == x) == list(range(n + 1))
                    and not any(x in (u, v) and u != v for (u, v, _j) in R_edges)
                ]
                if iso:
                    x = rng.choice(iso)
                    R_nodes.remove(x)
                    R_edges = [(u, v, j) for (u, v, j) in R_edges if x not in (u, v)]
        R = Graph.undirected(R_nodes, R_edges, dict.fromkeys(R_nodes, mark))
        try:
            rule = Rule.from_sides(L, R, f"gen{made}")
        except Exception:
            continue
        yield f"gen{made}", rule
        made += 1


def eprint(*a: Any) -> None:
    print(*a, file=sys.stderr, flush=True)
