"""The census: Theorem 1's conditions against the solver on *every* small topological rule.

Claim checked: the conditions of Theorem 1 (:func:`gmaprewrite.checks.theorem1_violations`)
are sufficient — no rule they accept transforms a 2-G-map into a non-G-map — and the
census measures how far from necessary they are: every rule where the conditions and
the actual behaviour differ is listed.

**The rules.**  Every topological rule ``L ← K → R`` of dimension 2 (or ``--dim n``; node labels play no
role) with at most ``M`` nodes in L and in R (``M = 3`` by default), up to isomorphism:

- K, L and R are undirected (the symmetry clause holds by construction) and each node
  has at most one arc of each label 0, 1, 2 in L and in R — each label is a *partial
  involution* (no arc, a loop, or a link to another node).  Left out: a node with two
  i-arcs in L never matches (a G-map dart has one i-arc; matches are injective), and a
  node with two i-arcs in R leaves two i-arcs at its image whenever the rule applies;
- a family ``(k, a, b)`` has k preserved nodes (K), a removed (L − K), b added (R − K),
  ``k + a ≤ M``, ``k + b ≤ M``; L's arcs are any partial involutions on its k + a nodes,
  R's on its k + b nodes, independently;
- K has the links L and R have in common between preserved nodes (a link in L and in R
  but not in K is deleted and added again: the same derivations, and the checker
  compares arc ends, so the same verdict — :func:`k_variants_agree` checks that on
  the small census);
- one rule per isomorphism class (renaming preserved, removed and added nodes).

**The verdicts.**  The checker's (conditions hold or which clauses fail) and the
bounded solver's (:func:`gmaprewrite.smt.find_counterexample`, ``check="topology"``,
``method="bounded"``: every injective match into every 2-G-map of at most N darts,
N = 8): ``proved`` (consistent up to N), ``counterexample`` (replayed through the
literal derivation), or ``unknown`` (time-out; counted apart, never a pass).  The
solver is used rather than enumerating the maps: one Z3 call covers every map of at
most 8 darts in a few milliseconds, where the enumeration of every 2-G-map of at most
8 darts around a 3-node pattern takes seconds per rule (the test suite's brute force
does that at small bounds, :func:`brute_force_consistent`).

**The reduction.**  A rule whose R breaks the adjacent-arcs clause at a preserved or
added node (:func:`adjacent_arcs_hold`) is rejected by the checker and gives a non-G-map
at every derivation; whether a derivation exists depends on L alone.  So one solver
call per L, on the first such R, decides every such R of that L
(:func:`check_family_l` with ``reduce``): 8.4 million rules of dimension 2 need about
25 000 solver calls.  The test suite compares the reduced and the full run rule by
rule at small bounds; ``--against-unreduced`` compares a census store with one of the
full run (the previous session's, for dimension 2).

**Other dimensions.**  ``--dim n``: labels 0..n, the mirror exchanges i and n − i, the
same checks against n-G-maps; the page gets a section per dimension.

**Running.**  One job per (family, L up to isomorphism), all the R of that L in the job,
run by :func:`gmaprewrite.smt.campaign.run_campaign` (Dask, a results store: a killed
census resumes; a lost cluster is resumed ``--rounds`` times)::

    python -m proofs.census --workers 2 --store census.sqlite
    python -m proofs.census --store census.sqlite --report-only --table docs/census.md --plot docs/pictures/census.png

``--max-nodes M``, ``--max-darts N``, ``--families k,a,b;…``, ``--dim n`` choose the part
run.  The committed stores are ``proofs/results/census-dim<n>.sqlite.xz`` (xz keeps them
under 1 MB; ``--report-only`` reads them as they are, a run needs ``xz -dk`` first).
"""

from __future__ import annotations

import argparse
import itertools
import json
import time
from collections import Counter
from collections.abc import Iterable, Iterator, Sequence
from functools import cache
from pathlib import Path
from typing import Any

from gmaprewrite.smt.campaign import Checkpoint
from gmaprewrite.smt.store import read_rows

__all__ = [
    "brute_force_consistent",
    "census_jobs",
    "census_rows",
    "check_family_l",
    "decode",
    "describe",
    "families",
    "involutions",
    "k_variants_agree",
    "main",
    "page",
    "rule_of",
    "summarise",
]

LABELS = (0, 1, 2)  # dimension 2; a dimension-n census has the labels 0..n
Struct = tuple[tuple[int, ...], ...]  # per label, partner of each node (-1: no arc)


# -- enumeration ----------------------------------------------------------------------------
@cache
def involutions(m: int) -> tuple[tuple[int, ...], ...]:
    """Every partial involution of ``0..m-1``: ``p[x]`` is x's partner, ``x`` for a
    loop, ``-1`` for no arc.

    Examples
    --------
    >>> [len(involutions(m)) for m in range(4)]
    [1, 2, 5, 14]
    """
    out: list[tuple[int, ...]] = []

    def go(p: list[int], x: int) -> None:
        if x == m:
            out.append(tuple(p))
            return
        if p[x] != -2:
            go(p, x + 1)
            return
        for choice in (-1, x):
            p[x] = choice
            go(p, x + 1)
        for y in range(x + 1, m):
            if p[y] == -2:
                p[x], p[y] = y, x
                go(p, x + 1)
                p[y] = -2
        p[x] = -2

    go([-2] * m, 0)
    return tuple(out)


@cache
def structures(m: int, dim: int = 2) -> tuple[Struct, ...]:
    """Every arc structure of an m-node graph of dimension *dim* (one partial
    involution per label 0..dim).

    Examples
    --------
    >>> len(structures(2)), len(structures(2, 3))
    (125, 625)
    """
    inv = involutions(m)
    return tuple(itertools.product(inv, repeat=dim + 1))


def families(max_nodes: int) -> list[tuple[int, int, int]]:
    """``(k, a, b)``: k preserved, a removed, b added nodes, L and R of at most
    *max_nodes* nodes.

    Examples
    --------
    >>> len(families(2)), families(1)
    (14, [(0, 0, 0), (0, 0, 1), (0, 1, 0), (0, 1, 1), (1, 0, 0)])
    """
    return [
        (k, a, b)
        for k in range(max_nodes + 1)
        for a in range(max_nodes - k + 1)
        for b in range(max_nodes - k + 1)
    ]


def _apply(s: Struct, perm: Sequence[int]) -> Struct:
    out = []
    for p in s:
        q = [-1] * len(p)
        for x, y in enumerate(p):
            if y >= 0:
                q[perm[x]] = perm[y]
        out.append(tuple(q))
    return tuple(out)


def _perms(k: int, m: int) -> list[tuple[int, ...]]:
    """Permutations of ``0..k+m-1`` that map ``0..k-1`` and ``k..k+m-1`` to themselves."""
    return [
        (*sk, *(k + x for x in sm))
        for sk in itertools.permutations(range(k))
        for sm in itertools.permutations(range(m))
    ]


@cache
def l_orbits(
    k: int, a: int, dim: int = 2
) -> tuple[tuple[Struct, tuple[tuple[int, ...], ...]], ...]:
    """One L per isomorphism class (renaming preserved and removed nodes), with the
    K-parts of its stabiliser (the renamings of K that some automorphism of L induces)."""
    perms = _perms(k, a)
    out = []
    for s in structures(k + a, dim):
        images = [_apply(s, p) for p in perms]
        if s == min(images):
            stab = sorted({p[:k] for p, im in zip(perms, images) if im == s})
            out.append((s, tuple(stab)))
    return tuple(out)


def _r_canonical(
    k: int, b: int, stab_k: Sequence[tuple[int, ...]], dim: int = 2
) -> Iterator[Struct]:
    """The R of one L, one per orbit of (stabiliser of L on K) × (renamings of added)."""
    perms = [
        (*sk, *(k + x for x in sb)) for sk in stab_k for sb in itertools.permutations(range(b))
    ]
    for s in structures(k + b, dim):
        if all(s <= _apply(s, p) for p in perms):
            yield s


@cache
def r_count(k: int, b: int, stab_k: tuple[tuple[int, ...], ...], dim: int = 2) -> int:
    """How many R :func:`_r_canonical` gives (it depends on the stabiliser only: many
    L share one, e.g. every L without preserved nodes).

    Examples
    --------
    >>> r_count(0, 1, ((),)), r_count(1, 0, ((0,),), 3)
    (8, 16)
    """
    return sum(1 for _R in _r_canonical(k, b, stab_k, dim))


def _swap(s: Struct) -> Struct:
    """Labels i and n − i exchanged (a symmetry of n-G-maps: αiαj is an involution iff
    α(n−j)α(n−i) is, for the reversed map; in dimension 2, 0 ↔ 2)."""
    return tuple(reversed(s))


def canonical(k: int, a: int, b: int, L: Struct, R: Struct) -> tuple[Struct, Struct]:
    """The representative of a rule's isomorphism class that the census enumerates."""
    perms_l = _perms(k, a)
    images = [(_apply(L, p), p) for p in perms_l]
    best = min(im for im, _p in images)
    cands = []
    for im, p in images:
        if im == best:
            for sb in itertools.permutations(range(b)):
                cands.append(_apply(R, (*p[:k], *(k + x for x in sb))))
    return best, min(cands)


@cache
def mirrors(k: int, a: int, dim: int = 2) -> tuple[int, ...]:
    """For each L of :func:`l_orbits`, the index of its mirror (labels i ↔ dim − i)."""
    orbits = l_orbits(k, a, dim)
    where = {L: i for i, (L, _s) in enumerate(orbits)}
    perms = _perms(k, a)
    return tuple(where[min(_apply(_swap(L), p) for p in perms)] for L, _s in orbits)


def mirror_code(code: str) -> str:
    """The census code of a rule's 0↔2 mirror."""
    k, a, b, L, R = decode(code)
    return encode(k, a, b, *canonical(k, a, b, _swap(L), _swap(R)))


def applicable_l(k: int, a: int, L: Struct) -> bool:
    """Whether every removed node has an arc of each label in L (otherwise the dangling
    condition fails on every G-map: the rule never applies, and the removed-node clause
    of Thm 1 fails)."""
    return all(p[x] >= 0 for p in L for x in range(k, k + a))


def encode(k: int, a: int, b: int, L: Struct, R: Struct) -> str:
    """A rule's code: ``k,a,b|L|R`` with each side's partners per label."""

    def side(s: Struct) -> str:
        return ";".join(",".join(map(str, p)) for p in s)

    return f"{k},{a},{b}|{side(L)}|{side(R)}"


def code_dimension(code: str) -> int:
    """The dimension of a census code (one part per label 0..n on each side).

    Examples
    --------
    >>> code_dimension("1,0,0|-1;0;-1|-1;-1;-1"), code_dimension("0,0,0|;;;|;;;")
    (2, 3)
    """
    return code.split("|")[1].count(";")


def decode(code: str) -> tuple[int, int, int, Struct, Struct]:
    """The inverse of :func:`encode`."""
    head, ls, rs = code.split("|")
    k, a, b = map(int, head.split(","))
    n = code_dimension(code)

    def side(text: str, m: int) -> Struct:
        if m == 0:
            return tuple(() for _ in range(n + 1))
        return tuple(tuple(int(x) for x in part.split(",")) for part in text.split(";"))

    return k, a, b, side(ls, k + a), side(rs, k + b)


def _names(k: int, m: int, extra: str) -> list[str]:
    return [f"k{x}" for x in range(k)] + [f"{extra}{x}" for x in range(m)]


def _edges(s: Struct, names: Sequence[str]) -> list[tuple[str, str, int]]:
    return [
        (names[x], names[y], i) for i, p in enumerate(s) for x, y in enumerate(p) if 0 <= x <= y
    ]


def rule_of(code: str) -> Any:
    """The :class:`~gmaprewrite.checks.topological.TopologicalRule` of a code.

    Examples
    --------
    >>> r = rule_of("1,0,0|-1;0;-1|-1;-1;-1")       # K = L = {k0} with a 1-loop; R drops it
    >>> sorted(r.L.arcs), sorted(r.R.arcs)
    ([('k0', 1, 'k0')], [])
    """
    from gmaprewrite.category import Graph
    from gmaprewrite.checks.topological import TopologicalRule

    k, a, b, Ls, Rs = decode(code)
    ln, rn = _names(k, a, "d"), _names(k, b, "n")
    le, re_ = _edges(Ls, ln), _edges(Rs, rn)
    common = [e for e in le if e in re_ and e[0] in rn[:k] and e[1] in rn[:k]]
    L = Graph.undirected(ln, le)
    R = Graph.undirected(rn, re_)
    K = Graph.undirected(rn[:k], common)
    return TopologicalRule(L, K, R, code)


def k_variants_agree(code: str) -> bool:
    """Whether the checker gives every variant of a rule's K the same verdict: each
    link L and R share between preserved nodes kept in K or left out (deleted and
    added again — the same derivations).

    Examples
    --------
    >>> k_variants_agree("2,0,0|1,0;-1,-1;-1,-1|1,0;-1,-1;-1,-1")   # k0–0–k1 kept or re-added
    True
    """
    from gmaprewrite.category import Graph
    from gmaprewrite.checks import theorem1_violations
    from gmaprewrite.checks.topological import TopologicalRule

    rule = rule_of(code)
    n = code_dimension(code)
    K = rule.K
    links = [(s, t, lab) for _e, s, t, lab in K.arc_items() if str(s) <= str(t)]
    verdicts = set()
    for keep in itertools.product((False, True), repeat=len(links)):
        Kv = Graph.undirected(list(K.nodes), [e for e, x in zip(links, keep) if x])
        verdicts.add(not theorem1_violations(TopologicalRule(rule.L, Kv, rule.R), n))
    return len(verdicts) == 1


def describe(code: str) -> str:
    """A rule in words: ``K {k0} | L: k0–0–d0, … | R: …``.

    Examples
    --------
    >>> describe("1,0,0|-1;0;-1|-1;-1;-1")
    'K {k0}; L: k0 1-loop; R: no arc'
    """
    k, a, b, Ls, Rs = decode(code)
    ln, rn = _names(k, a, "d"), _names(k, b, "n")

    def arcs(s: Struct, names: Sequence[str]) -> str:
        parts = [f"{u} {i}-loop" if u == v else f"{u}–{i}–{v}" for u, v, i in _edges(s, names)]
        return ", ".join(parts) if parts else "no arc"

    head = [f"K {{{', '.join(ln[:k])}}}" if k else "K ∅"]
    if a:
        head.append(f"removed {{{', '.join(ln[k:])}}}")
    if b:
        head.append(f"added {{{', '.join(rn[k:])}}}")
    return f"{' '.join(head)}; L: {arcs(Ls, ln)}; R: {arcs(Rs, rn)}"


# -- one job: a family and one L ------------------------------------------------------------
def _clauses(vs: Iterable[Any]) -> str:
    return " + ".join(
        sorted({f"{v.condition.removeprefix('Thm 1 ')}/{v.clause or '-'}" for v in vs})
    )


def check_rule(code: str, max_darts: int, timeout: float) -> tuple[bool, str, str, str]:
    """``(accepted, failed clauses, solver verdict, solver method)`` of one rule."""
    from gmaprewrite.checks import theorem1_violations
    from gmaprewrite.smt import find_counterexample

    rule = rule_of(code)
    n = code_dimension(code)
    vs = theorem1_violations(rule, n)
    v = find_counterexample(
        rule, max_darts, n, check="topology", method="bounded", minimise=False, timeout=timeout
    )
    return (not vs, _clauses(vs), v.kind, getattr(v, "method", ""))


#: the group of rules counted, not run, when ``shortcut`` is on
NEVER = "never applicable: a removed node lacks an arc label in L (counted, not run)"
#: the groups of rules counted, not run, when ``reduce`` is on: an L that admits no
#: derivation, every R breaking the adjacent-arcs clause (``static``: decided without
#: the solver; ``bounded``: the solver found no derivation on any map up to the bound)
NO_DERIVATION = {
    "static": "never applicable: L admits no derivation (static), R breaks the adjacent-arcs clause (counted)",
    "bounded": "solver, no counterexample: L admits no derivation up to the bound, R breaks the adjacent-arcs clause (counted)",
}
#: the short names of the counted groups in a job's payload (a store stays small)
COUNTED = {"removed": NEVER, **NO_DERIVATION}


def adjacent_arcs_hold(k: int, b: int, L: Struct, R: Struct) -> bool:
    """Whether R keeps the adjacent-arcs clauses of Thm 1 for preserved and added nodes:
    each preserved node has an arc of the same labels in L and in R, each added node an
    arc of every label (the removed-node clause is :func:`applicable_l`).

    When it fails, the checker rejects the rule (its ``preserved node`` / ``added
    node`` clause reads exactly that), and *every* derivation gives a non-G-map: a
    preserved node loses its matched i-arc or gets a second one next to its own, an
    added node lacks an i-arc.  So for one L, the rules breaking it are all
    inconsistent as soon as one of them derives (applicability depends on L alone:
    the match is injective and the dangling condition reads L's removed nodes), and
    all consistent — never applicable — otherwise: :func:`check_family_l` runs the
    solver on one of them and counts the others (``reduce``).

    Examples
    --------
    >>> L = ((-1,), (0,), (-1,))                   # k0 with a 1-loop
    >>> adjacent_arcs_hold(1, 0, L, ((-1,), (0,), (-1,))), adjacent_arcs_hold(1, 0, L, ((0,), (0,), (-1,)))
    (True, False)
    """
    for p, q in zip(L, R):
        for v in range(k):
            if (p[v] >= 0) != (q[v] >= 0):
                return False
        for v in range(k, k + b):
            if q[v] < 0:
                return False
    return True


def check_family_l(
    k: int,
    a: int,
    b: int,
    index: int,
    max_darts: int = 8,
    timeout: float = 60.0,
    shortcut: bool = True,
    weight: int = 1,
    dim: int = 2,
    reduce: bool = False,
    checkpoint: Checkpoint | None = None,
) -> dict:
    """The census job of family ``(k, a, b)`` and the *index*-th L of
    :func:`l_orbits`: every R, checker against solver.  Returns the campaign's
    ``call`` mapping (``verdict``, ``detail``, ``payload``).

    *checkpoint* (given by the campaign runner, :class:`~gmaprewrite.smt.campaign.Checkpoint`):
    before each R the counts so far and the index of the next R are offered as the
    job's state, and a job given a saved state continues from that R — a killed
    census redoes at most about a second of a job, not the job (the R are enumerated
    in a fixed order; the test suite compares resumed jobs with unbroken ones).

    With *shortcut*, an L with a removed node lacking an arc label is not run: each of
    its rules is counted rejected (the removed-node clause reads exactly that) and
    consistent (never applicable: the solver's static analysis says the same); the
    small census runs both ways and compares.  *weight* 2 says the job stands for its
    mirror L too (counted twice).

    With *reduce*, the rules breaking :func:`adjacent_arcs_hold` are decided by one
    solver call on the first of them (a counterexample: every one is inconsistent and
    rejected; proved: L admits no derivation up to the bound, so every rule of L is
    consistent and the solver is not run on any other R of it); the others run as
    without.  The test suite compares both ways; the census of dimension 2 by the
    unreduced run (the previous session's store) agrees family by family."""
    L, stab = l_orbits(k, a, dim)[index]
    counts: Counter[str] = Counter()
    unsound: list[str] = []
    unknown: list[str] = []
    stricter: dict[str, list[str]] = {}
    counted: Counter[str] = Counter()
    witnesses: dict[str, str] = {}

    def result(verdict: str, detail: str) -> dict:
        return {
            "verdict": verdict,
            "detail": detail,
            "payload": {  # the empty parts left out: a store stays small
                "family": [k, a, b],
                "counts": dict(counts),
                **{
                    name: part
                    for name, part in (
                        ("unsound", unsound),
                        ("unknown", unknown),
                        ("stricter", stricter),
                        ("counted", dict(counted)),
                        ("witnesses", witnesses),
                    )
                    if part
                },
                **({"weight": weight} if weight != 1 else {}),
                **({"dim": dim} if dim != 2 else {}),
            },
        }

    if shortcut and not applicable_l(k, a, L):
        n = r_count(k, b, stab, dim)
        counts.update(rules=n, accepted=0, consistent=n, unknown=0)
        counted["removed"] = n
        return result("proved", f"{n} rules, never applicable (counted)")
    probe: tuple[str, str] | None = None  # (verdict, method) of the first rule breaking the clause
    start = 0
    saved = checkpoint.state if checkpoint is not None else None
    if saved:  # continue a killed start of this job from its last checkpoint
        start = saved["next"]
        counts.update(saved["counts"])
        counted.update(saved["counted"])
        unsound, unknown = list(saved["unsound"]), list(saved["unknown"])
        stricter = {why: list(codes) for why, codes in saved["stricter"].items()}
        witnesses = dict(saved["witnesses"])
        probe = tuple(saved["probe"]) if saved["probe"] else None  # type: ignore[assignment]

    def state(i: int) -> dict:
        return {
            "next": i,
            "counts": dict(counts),
            "counted": dict(counted),
            "unsound": unsound,
            "unknown": unknown,
            "stricter": stricter,
            "witnesses": witnesses,
            "probe": list(probe) if probe else None,
        }

    rs = itertools.islice(_r_canonical(k, b, stab, dim), start, None)
    for i, R in enumerate(rs, start):
        if checkpoint is not None:
            checkpoint(lambda i=i: state(i))  # R 0..i-1 done
        code = encode(k, a, b, L, R)
        counts["rules"] += 1
        if reduce and probe is not None and probe[0] in ("proved", "counterexample"):
            holds = adjacent_arcs_hold(k, b, L, R)
            if probe[0] == "counterexample" and not holds:
                continue  # rejected and inconsistent: the same match derives a non-G-map
            if probe[0] == "proved":
                counts["consistent"] += 1  # L admits no derivation: every rule of it is consistent
                if not holds:
                    counted[probe[1]] += 1
                    continue
                from gmaprewrite.checks import theorem1_violations

                vs = theorem1_violations(rule_of(code), dim)
                counts["accepted"] += not vs
                if vs:
                    why = "never applicable" if probe[1] == "static" else "applicable"
                    stricter.setdefault(f"{why}: {_clauses(vs)}", []).append(code)
                continue
        ok, clauses, verdict, method = check_rule(code, max_darts, timeout)
        counts["accepted"] += ok
        counts["consistent"] += verdict == "proved"
        counts["unknown"] += verdict == "unknown"
        if reduce and probe is None and not adjacent_arcs_hold(k, b, L, R):
            probe = (verdict, "static" if method == "static" else "bounded")
            if verdict == "proved":
                counted[probe[1]] += 1
                witnesses[probe[1]] = code
                continue
        if verdict == "unknown":
            unknown.append(code)
        elif ok and verdict == "counterexample":
            unsound.append(code)
        elif not ok and verdict == "proved":
            why = "never applicable" if method == "static" else "applicable"
            stricter.setdefault(f"{why}: {clauses}", []).append(code)
    counts.setdefault("accepted", 0)
    counts.setdefault("consistent", 0)
    counts.setdefault("unknown", 0)
    verdict = "counterexample" if unsound else ("unknown" if unknown else "proved")
    return result(
        verdict,
        f"{counts['rules']} rules, {counts['accepted']} accepted, {counts['consistent']} consistent",
    )


def _work(k: int, a: int, b: int, dim: int = 2) -> int:
    """The solver work of a family, roughly: the R of each L that is run (not counted)."""
    runs = sum(applicable_l(k, a, L) for L, _st in l_orbits(k, a, dim))
    return runs * len(structures(k + b, dim))


def census_jobs(
    max_nodes: int = 3,
    max_darts: int = 8,
    *,
    fams: Iterable[tuple[int, int, int]] | None = None,
    timeout: float = 60.0,
    shortcut: bool = True,
    mirror: bool = True,
    dim: int = 2,
    reduce: bool = True,
) -> list[Any]:
    """The campaign jobs of the census (the families of least solver work first, so
    that a run stopped early has finished as many families as it could).

    With *mirror*, one job per pair {L, its mirror}: exchanging labels i and dim − i
    maps n-G-maps to n-G-maps, derivations to derivations and Thm 1's conditions to
    themselves (in dimension 2 the 0202 cycle read backwards is the 2020 cycle), so a
    rule and its mirror have the same two verdicts; the small census checks it by
    running both.  *reduce*: :func:`check_family_l`.  The options of a job (and so its
    key in a results store) name ``dim`` and ``reduce`` only when they are not the
    defaults of :func:`check_family_l` (dimension 2, unreduced), so that a store of
    unreduced dimension-2 jobs is resumed as it is."""
    from gmaprewrite.smt.campaign import Job

    chosen = list(fams) if fams is not None else families(max_nodes)
    chosen.sort(key=lambda f: (_work(*f, dim), f))  # the cheapest families finish first
    jobs = []
    for k, a, b in chosen:
        for i, m in enumerate(mirrors(k, a, dim)):
            if mirror and m < i:
                continue  # its mirror's job counts it
            w = 2 if mirror and m > i else 1
            opts = (("k", k), ("a", a), ("b", b), ("index", i), ("max_darts", max_darts))
            opts += (("timeout", timeout), ("shortcut", shortcut), ("weight", w))
            if dim != 2:
                opts += (("dim", dim),)
            if reduce:
                opts += (("reduce", True),)
            jobs.append(
                Job("py:proofs.census:check_family_l", "call", max_darts, timeout * 100, opts)
            )
    return jobs


# -- tables ---------------------------------------------------------------------------------
def census_rows(rows: Iterable[Any]) -> dict[tuple[int, int, int], dict]:
    """Per family, the merged payloads of finished census rows."""
    out: dict[tuple[int, int, int], dict] = {}
    for r in rows:
        data = r.data() if hasattr(r, "data") else json.loads(r.payload)
        if not data or "family" not in data:
            continue
        fam = tuple(data["family"])
        acc = out.setdefault(
            fam,
            {
                "counts": Counter(),
                "unsound": [],
                "unknown": [],
                "stricter": {},
                "counted": Counter(),
                "witnesses": {},
                "jobs": 0,
            },
        )
        w = int(data.get("weight", 1))
        acc["jobs"] += 1
        acc["counts"].update({c: w * n for c, n in data["counts"].items()})
        acc["counted"].update(
            {COUNTED.get(c, c): w * n for c, n in data.get("counted", {}).items()}
        )

        def both(codes: list[str], w: int = w) -> list[str]:
            return codes if w == 1 else [*codes, *map(mirror_code, codes)]

        acc["unsound"] += both(data.get("unsound", []))
        acc["unknown"] += both(data.get("unknown", []))
        for why, codes in data.get("stricter", {}).items():
            acc["stricter"].setdefault(why, []).extend(both(codes))
        for why, code in data.get("witnesses", {}).items():
            acc["witnesses"].setdefault(COUNTED.get(why, why), []).extend(both([code]))
    return out


def summarise(
    per_family: dict[tuple[int, int, int], dict],
    expected_jobs: dict[tuple[int, int, int], int] | None = None,
) -> str:
    """The census table (Markdown): per family and in all, rules, accepted by the
    conditions, consistent up to the bound, and the differences."""
    head = "| family (k, a, b) | jobs | rules | accepted | consistent | accepted but inconsistent | consistent but rejected (static: never applicable / solver: no counterexample) | unknown |"
    lines = [head, "|" + "---|" * 8]
    tot: Counter[str] = Counter()
    for fam in sorted(per_family):
        acc = per_family[fam]
        c = acc["counts"]
        never = sum(len(v) for k, v in acc["stricter"].items() if k.startswith("never"))
        never += sum(n for k, n in acc["counted"].items() if k.startswith("never"))
        appl = sum(len(v) for k, v in acc["stricter"].items() if k.startswith("applicable"))
        appl += sum(n for k, n in acc["counted"].items() if not k.startswith("never"))
        jobs = f"{acc['jobs']}" + (f"/{expected_jobs[fam]}" if expected_jobs else "")
        lines.append(
            f"| {fam} | {jobs} | {c['rules']} | {c['accepted']} | {c['consistent']} | {len(acc['unsound'])} | {never} / {appl} | {c['unknown']} |"
        )
        tot.update(c)
        tot["never"] += never
        tot["appl"] += appl
        tot["unsound"] += len(acc["unsound"])
    lines.append(
        f"| **all** | | **{tot['rules']}** | **{tot['accepted']}** | **{tot['consistent']}** | **{tot['unsound']}** | **{tot['never']} / {tot['appl']}** | **{tot['unknown']}** |"
    )
    return "\n".join(lines)


def differences(
    per_family: dict[tuple[int, int, int], dict],
    *,
    listed: int | None = None,
    level: str = "###",
    described: bool = True,
) -> str:
    """The rules where the conditions and the solver differ, grouped by the clauses
    that reject them (Markdown); ``listed`` caps the examples per group; without
    *described* the codes only (:func:`describe` reads one)."""

    def say(code: str) -> str:
        return f" — {describe(code)}" if described else ""

    groups: dict[str, list[str]] = {}
    unsound: list[str] = []
    counted: Counter[str] = Counter()
    witnesses: dict[str, list[str]] = {}
    for acc in per_family.values():
        counted.update(acc["counted"])
        for why, codes in acc["witnesses"].items():
            witnesses.setdefault(why, []).extend(codes)
        unsound += acc["unsound"]
        for why, codes in acc["stricter"].items():
            groups.setdefault(why, []).extend(codes)
    out = []
    if unsound:
        out.append(f"{level} Accepted by the conditions but inconsistent: {len(unsound)}\n")
        out += [f"- `{c}` — {describe(c)}" for c in sorted(unsound)]  # always described
    else:
        out.append(f"{level} Accepted by the conditions but inconsistent: none\n")
    out.append("")
    for why, n in sorted(counted.items()):
        out.append(f"{level} Consistent but rejected — {why}: {n}\n")
        if why == NEVER:
            out.append(
                "- every rule with a removed node that has no arc of some label in L: the "
                "dangling condition fails on every G-map, and the removed-node clause rejects it"
            )
        else:
            ws = sorted(witnesses.get(why, []))
            out.append(
                "- for each L below, every R that breaks the adjacent-arcs clause of a "
                "preserved or added node (`proofs.census.adjacent_arcs_hold`): the checker "
                "rejects it, and the solver found that L admits no derivation (on the rule "
                f"shown, the first such R); {len(ws)} L's:"
            )
            shown = ws if listed is None else ws[:listed]
            out += [f"  - `{c}`{say(c)}" for c in shown]
            if len(shown) < len(ws):
                out.append(f"  - … {len(ws) - len(shown)} more (every one is in the results store)")
        out.append("")
    for why in sorted(groups, key=lambda w: (not w.startswith("applicable"), -len(groups[w]), w)):
        codes = sorted(groups[why])
        shown_why = (
            why.replace("applicable:", "solver, no counterexample:", 1)
            if why.startswith("applicable")
            else why
        )
        out.append(f"{level} Consistent but rejected — {shown_why}: {len(codes)}\n")
        shown = codes if listed is None else codes[:listed]
        out += [f"- `{c}`{say(c)}" for c in shown]
        if len(shown) < len(codes):
            out.append(f"- … {len(codes) - len(shown)} more (every one is in the results store)")
        out.append("")
    return "\n".join(out)


def family_size(k: int, a: int, b: int, dim: int = 2) -> int:
    """How many rules (isomorphism classes) family ``(k, a, b)`` has."""
    return sum(r_count(k, b, st, dim) for _L, st in l_orbits(k, a, dim))


#: the families of the census of a dimension run into a store of their own, after the
#: main store (``census-dimN.sqlite``) was stopped: each committed file stays under 1 MB
STORE_PARTS: dict[int, tuple[str, ...]] = {3: ("1,2,2;2,1,1;3,0,0",)}


def store_name(dim: int, part: int = 1) -> str:
    """The committed results store of the census of dimension *dim* (its *part*-th file:
    :data:`STORE_PARTS`)."""
    return f"proofs/results/census-dim{dim}{'' if part == 1 else f'-part{part}'}.sqlite.xz"


def store_names(dim: int) -> list[str]:
    """Every committed store of the census of dimension *dim*, the main one first.

    Examples
    --------
    >>> store_names(2)
    ['proofs/results/census-dim2.sqlite.xz']
    >>> store_names(3)[1]
    'proofs/results/census-dim3-part2.sqlite.xz'
    """
    return [store_name(dim, p) for p in range(1, 2 + len(STORE_PARTS.get(dim, ())))]


def page(
    per_family: dict[tuple[int, int, int], dict],
    expected_jobs: dict[tuple[int, int, int], int],
    *,
    max_nodes: int,
    max_darts: int,
    plot_path: str | None = None,
    listed: int = 30,
    dim: int = 2,
    crosscheck: str = "",
) -> tuple[str, str]:
    """``(docs page, full list of differences)`` of a census store's rows; for a
    dimension other than 2 the "page" is a section of the dimension-2 page
    (:func:`splice`)."""
    done = {f for f, acc in per_family.items() if acc["jobs"] == expected_jobs.get(f)}
    partial = sorted(f for f in expected_jobs if f not in done)
    covered = sum(per_family[f]["counts"]["rules"] for f in done)
    stores = store_names(dim)
    plain = [st.removesuffix(".xz") for st in stores]
    extra = "" if dim == 2 else f" --dim {dim}"
    diffs = f"census-differences{'' if dim == 2 else f'-dim{dim}'}.txt"
    if len(stores) == 1:
        run = [f"    xz -dk {stores[0]}      # the committed store, compressed (< 1 MB)"]
    else:
        run = [f"    xz -dk {' '.join(stores)}   # the committed stores, < 1 MB each"]
    parts = ["", *STORE_PARTS.get(dim, ())]
    for fams, st in zip(parts, plain):
        only = f" --families '{fams}'" if fams else ""
        note = "" if len(stores) == 1 else ("" if fams else "   # stopped; the rest: next line")
        run.append(f"    python -m proofs.census{extra} --workers 2{only} --store {st}{note}")
    more = "".join(f" --extra-store {st}" for st in plain[1:])
    run += [
        f"    python -m proofs.census{extra} --store {plain[0]}{more} --report-only \\",
        f"        --table docs/census.md --plot docs/pictures/{Path(plot_path or 'census.png').name}",
    ]
    if dim == 2:
        lines = [
            "# The census of small topological rules",
            "",
            "Theorem 1's conditions (`gmaprewrite.checks.theorem1_violations`) against the bounded",
            "solver (`gmaprewrite.smt.find_counterexample`, topology, every injective match into",
            f"every 2-G-map of at most {max_darts} darts) on every topological rule of dimension 2",
            f"with at most {max_nodes} nodes in L and in R, up to isomorphism — how the rules are",
            "enumerated, the reductions and why they are sound: the docstring of `proofs/census.py`.",
            "Generated from the results store by",
            "",
            *run,
            "",
        ]
    else:
        lines = [
            f"<!-- census dim {dim} -->",
            f"## Dimension {dim}",
            "",
            f"The same census for the rules of dimension {dim} (labels 0..{dim}, every {dim}-G-map",
            f"of at most {max_darts} darts), at most {max_nodes} nodes in L and in R, the cheapest",
            "families first, as far as the run reached.  Generated by",
            "",
            *run,
            "",
        ]
    lines.append(
        f"**Covered**: {len(done)} of {len(expected_jobs)} families completely "
        f"({sum(acc['jobs'] for acc in per_family.values())} of "
        f"{sum(expected_jobs.values())} jobs), {covered} rules."
    )
    if partial:
        lines.append(
            "**Not finished** (the run stopped before; the store resumes them): "
            + ", ".join(
                f"{f} {per_family.get(f, {'jobs': 0})['jobs']}/{expected_jobs[f]} jobs"
                for f in partial
            )
            + ".  The table counts the finished families; the second one what the jobs done "
            "so far of the others found."
        )
    if crosscheck:
        lines += ["", crosscheck]
    if dim == 2:
        lines += [
            "",
            "A family (k, a, b) has k preserved, a removed and b added nodes.  *Accepted*: the",
            "conditions hold; *consistent*: the solver proves every derivation from a 2-G-map of",
            f"at most {max_darts} darts gives a 2-G-map.  The conditions are sufficient, so",
            "*accepted but inconsistent* must be 0 (it would refute Theorem 1 or the checker);",
            "*consistent but rejected* shows how far from necessary they are: *static* — no",
            "G-map admits a derivation (dangling: a removed node lacks an arc label), decided",
            "without the solver — and *solver* — the solver found no counterexample.  The",
            "solver group holds rules that do derive and always give G-maps (e.g. unsewing a",
            "0-link whose darts' 2-loops the G-map constraints force, `2,0,0|1,0;-1,1;-1,1|…`)",
            "and rules whose L no 2-G-map of at most N darts admits a derivation at (e.g. an L",
            "breaking the 0202 cycle), which the static analysis does not exclude.",
            "",
            "**The reduction** (`proofs.census.adjacent_arcs_hold`): a rule whose R breaks the",
            "adjacent-arcs clause at a preserved or added node is rejected by the checker and",
            "inconsistent at *every* derivation (a node loses its i-arc, gets a second one, or",
            "has none), and whether a derivation exists depends on L alone.  So one solver call",
            "per L, on the first such R, decides all of them: a counterexample — every one is",
            "inconsistent; proved — L admits no derivation up to the bound, every rule of L is",
            "consistent (counted, with that L listed).  The solver runs on the other R only:",
            "about 25 000 calls instead of 8.4 million.",
            "",
        ]
    lines += [
        "",
        summarise({f: per_family[f] for f in done}, expected_jobs),
        "",
    ]
    if partial and any(f in per_family for f in partial):
        lines += [
            "Families not finished (jobs done / jobs):",
            "",
            summarise({f: per_family[f] for f in partial if f in per_family}, expected_jobs),
            "",
        ]
    if plot_path:
        lines += [f"![census per family](pictures/{Path(plot_path).name})", ""]
    if dim == 2:
        lines += [
            "The small census runs in the test suite against an independent brute force "
            "(`proofs/test_census.py`, dimensions 2 and 3); here the census of one-node sides, "
            "on the same runner:",
            "",
            "```python",
            "from gmaprewrite.smt.campaign import run_campaign",
            "from proofs.census import census_jobs, census_rows, summarise",
            "",
            "rows = run_campaign(census_jobs(1, 6), scheduler='serial')",
            "table = summarise(census_rows(rows))",
            "assert '| **all** | | **145** | **12** | **75** | **0** |' in table",
            "```",
            "",
        ]
    h = "##" if dim == 2 else "###"
    lines += [
        f"{h} The differences{'' if dim == 2 else f' (dimension {dim})'}",
        "",
        "Over every job done, in the finished families and the others.  "
        f"At most {listed} rules per group here; every one is in "
        f"[{diffs}]({diffs}) (by code).",
        f"A code `k,a,b|L|R` gives, per label {';'.join(map(str, range(dim + 1)))}, each node's "
        "partner (−1: no arc; itself: a loop); nodes are `k0…` preserved, `d0…` removed, "
        "`n0…` added.",
        "",
        differences(per_family, listed=listed, level=h + "#"),
    ]
    if dim != 2:
        lines.append(f"<!-- end census dim {dim} -->")
    full = (
        "Every rule where Theorem 1's conditions and the solver differ, by code (the format:\n"
        "docs/census.md; `python -c \"from proofs.census import describe; print(describe('CODE'))\"`\n"
        "reads one).\n\n"
        + differences(per_family, described=False, listed=None if dim == 2 else 1500)
    )
    return "\n".join(lines) + "\n", full + "\n"


def splice(text: str, section: str, dim: int) -> str:
    r"""*text* (the census page) with its dimension-*dim* section replaced by *section*
    (or *section* appended).

    Examples
    --------
    >>> page = "# census\n<!-- census dim 3 -->\nold\n<!-- end census dim 3 -->\n"
    >>> splice(page, "<!-- census dim 3 -->\nnew\n<!-- end census dim 3 -->\n", 3)
    '# census\n<!-- census dim 3 -->\nnew\n<!-- end census dim 3 -->\n'
    >>> splice("# census\n", "S\n", 3)
    '# census\n\nS\n'
    """
    start, end = f"<!-- census dim {dim} -->", f"<!-- end census dim {dim} -->"
    if start in text and end in text:
        i, j = text.index(start), text.index(end) + len(end)
        return text[:i] + section.rstrip("\n") + text[j:]
    return text.rstrip("\n") + "\n\n" + section


def sections(text: str) -> list[tuple[int, str]]:
    """The dimension sections of a census page, ``(dim, text)`` (kept when the
    dimension-2 page is written again)."""
    import re

    out = []
    for m in re.finditer(r"<!-- census dim (\d+) -->.*?<!-- end census dim \1 -->", text, re.S):
        out.append((int(m.group(1)), m.group(0) + "\n"))
    return out


def plot(per_family: dict[tuple[int, int, int], dict], path: str) -> None:
    """A bar chart per family: rules, consistent, accepted (log scale; the command line
    plots the finished families)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fams = sorted(per_family)
    xs = range(len(fams))
    series = [
        ("rules", [per_family[f]["counts"]["rules"] for f in fams]),
        ("consistent up to N darts", [per_family[f]["counts"]["consistent"] for f in fams]),
        ("accepted by Thm 1's conditions", [per_family[f]["counts"]["accepted"] for f in fams]),
    ]
    fig, ax = plt.subplots(figsize=(max(6, 0.45 * len(fams)), 4))
    w = 0.28
    for j, (label, ys) in enumerate(series):
        ax.bar([x + (j - 1) * w for x in xs], [max(y, 0.8) for y in ys], w, label=label)
    ax.set_yscale("log")
    ax.set_xticks(list(xs))
    ax.set_xticklabels([f"{k},{a},{b}" for k, a, b in fams], rotation=70, fontsize=7)
    ax.set_xlabel("family (preserved, removed, added nodes)")
    ax.set_ylabel("rules (log)")
    ax.set_title("Census of 2D topological rules: Theorem 1's conditions vs the solver")
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=110, metadata={"Software": None})
    plt.close(fig)


# -- the independent brute force (test suite, small bounds) --------------------------------
def brute_force_consistent(code: str, max_darts: int) -> bool:
    """Consistency of a census rule by enumeration, without the solver: every 2-G-map
    of at most *max_darts* darts (every component meeting the match, up to
    isomorphism fixing it — :func:`proofs._common.completions`), every injective match
    at the identity, the rule applied by hand (delete, then add; dangling checked) and
    the result checked with :func:`gmaprewrite.gmap.constraints.is_gmap`."""
    from gmaprewrite.category import Graph
    from gmaprewrite.gmap.constraints import is_gmap

    from ._common import completions

    rule = rule_of(code)
    n = code_dimension(code)
    L, K, R = rule.L, rule.K, rule.R
    # a node of L with two arcs of one label never matches (not possible here: involutions)
    for G in completions(L, n, max(max_darts, len(L.nodes))):
        removed = [x for x in L.nodes if not K.has_node(x)]
        # dangling: every G-arc at a removed node must be an L-arc
        l_arcs = {(s, lab, t) for _e, s, t, lab in L.arc_items()}
        g_arcs = [(s, lab, t) for _e, s, t, lab in G.arc_items()]
        if any(
            (s in removed or t in removed) and (s, lab, t) not in l_arcs for s, lab, t in g_arcs
        ):
            continue
        deleted = l_arcs - {(s, lab, t) for _e, s, t, lab in K.arc_items()}
        kept = [
            (s, t, lab)
            for s, lab, t in g_arcs
            if (s, lab, t) not in deleted and s not in removed and t not in removed
        ]
        added_arcs = {(s, t, lab) for _e, s, t, lab in R.arc_items()} - {
            (s, t, lab) for _e, s, t, lab in K.arc_items()
        }
        nodes = [x for x in G.nodes if x not in removed] + [x for x in R.nodes if not K.has_node(x)]
        arcs = {}
        for j, (s, t, lab) in enumerate([*kept, *sorted(added_arcs)]):
            arcs[(s, lab, t, j)] = (s, t)
        labels = {e: e[1] for e in arcs}
        H = Graph(nodes, arcs, None, labels)
        if not is_gmap(H, n):
            return False
    return True


# -- command line ---------------------------------------------------------------------------
def _parse_families(text: str) -> list[tuple[int, int, int]]:
    return [tuple(int(x) for x in part.split(",")) for part in text.split(";") if part.strip()]  # type: ignore[misc]


def stored_rows(path: str, jobs: Sequence[Any]) -> list[Any]:
    """The rows of *jobs* in the store at *path* (also ``.xz``-compressed:
    :func:`gmaprewrite.smt.store.read_rows`)."""
    keys = {j.key for j in jobs}
    return [r for r in read_rows(path) if r.key in keys]


def compact_copy(src: str, dest: str) -> None:
    """A copy of the store *src* at *dest* made small for committing: the rows and
    their verdicts, counts, seconds and payloads unchanged (a run resumes from it as
    from *src*); ``seconds`` rounded to 10 ms; for the jobs that finished at
    their first start, the starts, the worker and the finishing time dropped (nothing
    happened to them worth keeping; a retried job keeps all three); then ``VACUUM``.
    The dimension-3 store of 46 637 rows is 16.5 MB plain, under 1 MB with ``xz -9e``."""
    import sqlite3

    s = sqlite3.connect(f"file:{src}?mode=ro", uri=True)
    d = sqlite3.connect(dest)
    try:
        s.backup(d)
        d.execute("PRAGMA journal_mode=DELETE")
        d.execute("UPDATE rows SET seconds = round(seconds, 2)")
        d.execute("UPDATE rows SET finished = 0, worker = '' WHERE attempt = 1")
        d.execute("DELETE FROM attempts WHERE key IN (SELECT key FROM rows WHERE attempt = 1)")
        d.commit()
        d.execute("VACUUM")
    finally:
        s.close()
        d.close()


def differing_rules(acc: dict) -> set[str]:
    """Every rule of a family's merged rows that the conditions reject although it is
    consistent, the counted groups of :func:`check_family_l` expanded (every R breaking
    the adjacent-arcs clause of each listed L); the removed-node group is left out (it
    is counted the same way by both runs)."""
    out: set[str] = set()
    for codes in acc["stricter"].values():
        out.update(codes)
    for codes in acc["witnesses"].values():
        for code in codes:
            k, a, b, L, _R = decode(code)
            dim = code_dimension(code)
            stab = dict(l_orbits(k, a, dim))[L]
            out.update(
                encode(k, a, b, L, R)
                for R in _r_canonical(k, b, stab, dim)
                if not adjacent_arcs_hold(k, b, L, R)
            )
    return out


def compare_unreduced(
    old: dict[tuple[int, int, int], dict],
    new: dict[tuple[int, int, int], dict],
    expected_jobs: dict[tuple[int, int, int], int],
) -> str:
    """One sentence: the families finished in both the unreduced census (*old*, its
    own job layout) and the reduced one (*new*) agree or not, counts and differing
    rules."""
    both = [  # the two layouts have the same jobs per family (one per L or mirror pair)
        f
        for f in sorted(new)
        if new[f]["jobs"] == expected_jobs.get(f) == old.get(f, {}).get("jobs")
    ]
    bad = [
        f
        for f in both
        if dict(old[f]["counts"]) != dict(new[f]["counts"])
        or differing_rules(old[f]) != differing_rules(new[f])
    ]
    rules = sum(new[f]["counts"]["rules"] for f in both)
    if bad:
        return (
            f"**Cross-check against the unreduced run: DIFFERS** in {len(bad)} of "
            f"{len(both)} families: {', '.join(map(str, bad))}."
        )
    return (
        f"**Cross-check**: the unreduced run (every rule through the solver; the previous "
        f"session's store, commit ee28525) finished {len(both)} of these families, "
        f"{rules} rules: the same counts and the same differing rules in every one "
        "(`--against-unreduced`)."
    )


def main(argv: Sequence[str] | None = None) -> int:
    from gmaprewrite.smt.campaign import add_runner_arguments, run_campaign, runner_errors
    from gmaprewrite.smt.progress import progress_printer

    ap = argparse.ArgumentParser(
        description=(__doc__ or "").splitlines()[0],
        epilog=__doc__,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    ap.add_argument("--max-nodes", type=int, default=3, help="nodes of L and of R (default 3)")
    ap.add_argument("--max-darts", type=int, default=8, help="bound of the solver (default 8)")
    ap.add_argument("--timeout", type=float, default=60.0, help="seconds per solver call")
    ap.add_argument("--families", default=None, help="'k,a,b;k,a,b' (default: every family)")
    ap.add_argument("--table", default=None, help="write the Markdown table and differences here")
    ap.add_argument("--plot", default=None, help="write the plot (PNG) here")
    ap.add_argument("--report-only", action="store_true", help="read the store, run nothing")
    ap.add_argument(
        "--extra-store",
        action="append",
        default=[],
        metavar="STORE",
        help="with --report-only: read this store too (a census kept in several files)",
    )
    ap.add_argument(
        "--rounds",
        type=int,
        default=10,
        help="with --store: resume up to this many times when the cluster is lost (default 10)",
    )
    ap.add_argument("--dim", type=int, default=2, help="dimension of the rules (default 2)")
    ap.add_argument(
        "--against-unreduced",
        default=None,
        metavar="STORE",
        help="compare the finished families with a store of the unreduced census (counts and "
        "differing rules) and keep the verdict beside the store for the page",
    )
    ap.add_argument(
        "--compact-into",
        default=None,
        metavar="PATH",
        help="write a small copy of --store here (compact_copy: for committing) and stop",
    )
    add_runner_arguments(ap)
    args = ap.parse_args(argv)
    if args.compact_into:
        if not args.store:
            ap.error("--compact-into copies a --store")
        compact_copy(args.store, args.compact_into)
        return 0
    fams = _parse_families(args.families) if args.families else None
    jobs = census_jobs(
        args.max_nodes, args.max_darts, fams=fams, timeout=args.timeout, dim=args.dim
    )
    t0 = time.perf_counter()
    if args.store and args.store.endswith(".xz") and not args.report_only:
        ap.error(f"--store {args.store}: run on the plain store (xz -dk {args.store})")
    if args.extra_store and not args.report_only:
        ap.error("--extra-store is read by --report-only (a run writes one --store)")
    if args.report_only:
        if not args.store:
            ap.error("--report-only reads a --store")
        for path in [args.store, *args.extra_store]:
            if not Path(path).exists():
                ap.error(f"{path}: no such store")
        rows = stored_rows(args.store, jobs)
        keys = {r.key for r in rows}
        for more in args.extra_store:  # a job in two stores counts once (the first's row)
            rows += [r for r in stored_rows(more, jobs) if r.key not in keys]
            keys = {r.key for r in rows}
    else:
        with runner_errors(ap), progress_printer("census") as bar:
            for _round in range(args.rounds if args.store else 1):
                rows = run_campaign(
                    jobs,
                    scheduler=args.scheduler,
                    workers=args.workers,
                    store=args.store,
                    progress=bar,
                    batch=args.batch,
                )
                if not any(r.verdict == "lost" for r in rows):
                    break  # else the cluster was lost (e.g. under heavy load): resume
    expected = Counter(
        (dict(j.options)["k"], dict(j.options)["a"], dict(j.options)["b"]) for j in jobs
    )
    per = census_rows(r for r in rows if r.verdict != "lost")
    table = summarise(per, dict(expected))
    missing = len(jobs) - sum(acc["jobs"] for acc in per.values())
    print(table)
    print(f"\n{len(jobs) - missing}/{len(jobs)} jobs done ({time.perf_counter() - t0:.1f} s)")
    note = None
    if args.store:  # the cross-check's verdict lives beside the store
        note = Path(args.store.removesuffix(".xz").removesuffix(".sqlite") + "-crosscheck.md")
    if args.against_unreduced:
        old = stored_rows(
            args.against_unreduced, census_jobs(args.max_nodes, args.max_darts, reduce=False)
        )
        verdict = compare_unreduced(census_rows(old), per, dict(expected))
        print(verdict)
        if note is not None:
            note.write_text(verdict + "\n", encoding="utf-8")
    if args.table:
        text, full = page(
            per,
            dict(expected),
            max_nodes=args.max_nodes,
            max_darts=args.max_darts,
            plot_path=args.plot,
            dim=args.dim,
            crosscheck=note.read_text(encoding="utf-8").strip() if note and note.exists() else "",
        )
        target = Path(args.table)
        before = target.read_text(encoding="utf-8") if target.exists() else ""
        if args.dim == 2:  # the page, keeping the sections of the other dimensions
            for d, sec in sections(before):
                text = splice(text, sec, d)
        else:
            text = splice(before, text, args.dim)
        target.write_text(text, encoding="utf-8")
        diffs = f"census-differences{'' if args.dim == 2 else f'-dim{args.dim}'}.txt"
        target.with_name(diffs).write_text(full, encoding="utf-8")
    if args.plot and per:
        finished = {f: acc for f, acc in per.items() if acc["jobs"] == expected[f]}
        plot(finished or per, args.plot)
    unsound = sum(len(acc["unsound"]) for acc in per.values())
    unknown = sum(acc["counts"]["unknown"] for acc in per.values())
    return 1 if unsound or unknown or missing else 0


if __name__ == "__main__":  # pragma: no cover
    raise SystemExit(main())
