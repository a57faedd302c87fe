"""Rule schemes (Defs 7–12) on a bounded G-map: instantiation and application, encoded.

The check asks: is there an embedded n-G-map G (at most N darts, every embedding of
the scheme) and a kernel match m (fixed to darts 0..|L|−1) such that **the
instantiation fails** (Def 11 propagation impossible, or the propagated rule is not a
rule, Def 1) or **it succeeds, m\\* exists and H is not an embedded G-map**?  That is
Theorem 4's conclusion (with Theorem 2's for the instance).  Only m\\* failing to
exist (Fig 37: the instance does not match the map) is not a failure.

The scheme is first completed with its implicit labels, as ``apply_scheme`` does
(:func:`~gmaprewrite.schemes.scheme.complete_scheme`).  Terms are evaluated in G
(:mod:`gmaprewrite.smt.terms`).  For each embedding π: ⟨o⟩ → τ the encoding uses

- **orbit identifiers**: ``cls[d]``, a dart number constant along the ⟨o⟩-edges, with a
  rank decreasing towards a dart d₀ with ``cls[d₀] = d₀`` (well-foundedness): then
  ``cls[d] = cls[e]`` iff d and e are in one ⟨o⟩-orbit — exactly, in O(N²) constraints
  for all orbits at once.  One for G (whose orbits are the ⟨o⟩-classes of L⊕m, Def 10)
  and one for the graph of R⊕m / H (G's kept arcs plus R's arcs; the class of a node
  of R in R⊕m is its orbit there);
- **F1** two L-labelled nodes with different values in one orbit of G (L⊕m is
  inconsistent; K⊕m's consistency follows from L⊕m's);
- **F2** two R-labelled nodes with different values in one orbit of R⊕m;
- **F3** a dart whose class is labelled in L⊕m but not in R⊕m or conversely (the
  propagated rule breaks Def 1), a deleted dart unlabelled in L⊕m, an added dart
  unlabelled in R⊕m;
- **m\\***: every L-labelled node's value is its dart's label (then m\\* exists);
- **F4** an ⟨o⟩-arc of R between two preserved darts whose merged orbit has no R label
  and whose G labels differ (H inconsistent; every other arc of H is consistent);
- Thm 1's conclusion for the topology (:mod:`gmaprewrite.smt.topology`).

The violation is ``F1 ∨ F2 ∨ F3 ∨ (m* ∧ (topology ∨ F4))``.  Lemma 2's non-overlap
condition (``v ≢L w ⇒ m(v) ≢G m(w)``) is ``cls[m v] ≠ cls[m w]``.

Every model is replayed with ``apply_scheme`` in the model's algebra
(:mod:`gmaprewrite.smt.model`).  There is no unbounded attempt for the embedding part
(orbits are transitive closures, not first-order).
"""

from __future__ import annotations

import dataclasses
import time
from collections.abc import Callable, Hashable, Iterable
from typing import Any

import z3

from ..category.graph import Graph
from ..category.labels import Labels
from ..category.morphism import Morphism
from ..checks.overlap import harmful_overlap_violations, overlap_is_harmful
from ..data.multiset import Multiset
from ..errors import GmapRewriteError, InstantiationError, SolverError, Violation
from ..gmap.constraints import GMapGraph
from ..gmap.embedding import embedded_gmap_violations
from ..gmap.orbit_type import Embedding
from ..gmap.quotient import collect as literal_collect
from ..gmap.topological import orbit_classes, orbit_representatives
from .encoding import (
    BoundedGMap,
    Values,
    _and_raw,
    _disj_raw,
    _not_raw,
    _or_raw,
    _raw_and,
    _raw_eq,
    _raw_implies,
    _raw_or,
    _raw_ult,
    _xor_raw,
    select,
)
from .laws import interpreted_sorts
from .limits import check_clock
from .results import Counterexample, Proved, Unknown, Verdict, with_note
from .shape import RuleShape
from .solve import check_bound, check_timeout, dart_namer, matchable_bound, solve_bounded
from .terms import TermEncoder

__all__ = ["SchemeEncoding", "nondegenerate", "scheme_counterexample"]

Node = Hashable


def _term(G: Graph, x: Node, name: str):
    lab = G.node_label(x)
    if lab is None:
        return None
    return lab.get(name)


class _Env:
    """Darts, neighbours, labels and collects of the bounded G for term encoding."""

    def __init__(self, enc: SchemeEncoding) -> None:
        self.e = enc

    def dart(self, name: str) -> Any:
        idx = self.e.shape.index
        for x in self.e.shape.order:
            if str(x) == name:
                return idx[x]
        raise SolverError(f"node variable {name} is not a node of L")

    def alpha(self, i: int, d: Any) -> Any:
        s, M = self.e.shape, self.e.M
        if isinstance(d, int):
            x = s.order[d] if d < len(s.order) else None
            if x is not None and (x, i) in s.L_out:
                return s.index[s.L_out[(x, i)]]
            return M.P(i, d)
        k = M.number(d)
        if k is not None:
            return self.alpha(i, k)
        return M.alpha(i, d)

    def label(self, d: Any, emb: str, sort: str) -> z3.ExprRef:
        p = self.e.p[emb]
        if isinstance(d, int):
            return p[d]
        return select(p, d)

    def collect(self, d: Any, emb: str, orbit, sort: str) -> z3.ExprRef:
        C = self.e.collect_vars(emb, orbit, sort)
        if isinstance(d, int):
            return C[d]
        return select(C, d)


class SchemeEncoding:
    """The encoding of one (completed) scheme on a bounded G (module docstring)."""

    def __init__(
        self,
        scheme: Any,
        M: BoundedGMap,
        shape: RuleShape,
        topo: Any,
        laws: Iterable[Any] = (),
        values: Values | None = None,
    ) -> None:
        self.scheme = scheme
        self.M = M
        self.shape = shape
        self.topo = topo
        self.laws = list(laws)
        self.values = values or Values()
        self.enc = TermEncoder(scheme.algebra.signature, self.values, interpreted_sorts(self.laws))
        self.embeddings: list[Embedding] = list(scheme.embeddings)
        self.emb_sorts = {e.name: e.sort for e in self.embeddings}
        self.p: dict[str, list[z3.ExprRef]] = {}
        self.C: dict[tuple[str, tuple[int, ...]], list[z3.ExprRef]] = {}
        self.cons: list[z3.BoolRef] = []
        self.h: dict[Node, int] = topo.h
        self.H_darts = [u for u in range(M.N) if u not in {shape.index[x] for x in shape.deleted}]
        self.H_darts += [M.N + k for k in range(len(shape.added))]
        self.exits: dict[str, dict[Node, list[tuple[z3.BoolRef, z3.ExprRef]]]] = {}
        self.cU: dict[tuple[int, ...], dict[int, z3.ExprRef]] = {}
        self._links: dict[tuple[str, Node, Node], Any] = {}
        self.SG: dict[str, dict[tuple[Node, Node], Any]] = {}
        self.SR: dict[str, dict[tuple[Node, Node], Any]] = {}
        # the edges the closures SG / SR are made of: (nodes, static, symbolic)
        self.GL: dict[str, tuple[list[Node], list[tuple[Node, Node]], dict]] = {}
        self.GR: dict[str, tuple[list[Node], list[tuple[Node, Node]], dict]] = {}
        for law in self.laws:
            self.cons += law.axioms(self.enc)
        env = _Env(self)
        for emb in self.embeddings:
            self._outside(emb)
            self._labels(emb)
        self.VL: dict[str, dict[Node, z3.ExprRef]] = {}
        self.VR: dict[str, dict[Node, z3.ExprRef]] = {}
        for emb in self.embeddings:
            name = emb.name
            self.VL[name] = {
                x: self._encode(_term(shape.L, x, name), env)
                for x in shape.L.nodes
                if _term(shape.L, x, name) is not None
            }
            self.VR[name] = {
                x: self._encode(_term(shape.R, x, name), env)
                for x in shape.R.nodes
                if _term(shape.R, x, name) is not None
            }
            self._classes(emb)
        self._lemmas()

    def _lemmas(self) -> None:
        """Implied facts that spare the solver an induction: two matched darts joined by
        a path through unmatched darts are in one orbit, so every value constant on
        that orbit type (labels, collects) is equal at both."""
        s = self.shape
        targets: list[tuple[frozenset[int], list[z3.ExprRef]]] = []
        for emb in self.embeddings:
            targets.append((frozenset(emb.orbit.dims), self.p[emb.name]))
        for (_e, dims), C in self.C.items():
            targets.append((frozenset(dims), C))
        done: set[frozenset[int]] = set()
        for emb in self.embeddings:
            dims = frozenset(i for i in emb.orbit.dims if i <= s.n)
            if dims in done:
                continue
            done.add(dims)
            L = s.order
            for a in range(len(L)):
                for b in range(a + 1, len(L)):
                    x, y = L[a], L[b]
                    lk = self.link(emb.name, x, y)
                    if lk is False:
                        continue
                    u, v = s.index[x], s.index[y]
                    eqs = [vals[u] == vals[v] for tdims, vals in targets if dims <= tdims]
                    if eqs:
                        self.cons.append(z3.Implies(lk, z3.And(eqs)))

    def _encode(self, t, env) -> z3.ExprRef:
        return self.enc.encode(t, env, self.emb_sorts, self.scheme.params)

    # -- G's labels and collects ------------------------------------------------------------
    def _orbit_values(self, tag: str, dims: tuple[int, ...], S: z3.SortRef) -> list[z3.ExprRef]:
        """Values constant on the ⟨dims⟩-orbits of G: a constant per matched dart, and
        ``λ(cU[u])`` for an unmatched dart u (λ uninterpreted, cU the orbit identifier of
        G without the matched darts) — constancy on unmatched paths is then congruence,
        not induction.  Exact: the real labels are constant on those (sub-)orbits."""
        M, s = self.M, self.shape
        k = len(s.order)
        cU = self.outside_ids(dims)
        lam = z3.Function(f"orbitval_{tag}", z3.BitVecSort(M.width), S)
        p = [z3.Const(f"{tag}_{u}", S) for u in range(k)]
        p += [lam(cU[u]) for u in range(k, M.N)]
        for i in dims:
            if i > s.n:
                continue
            for u in range(k):
                check_clock()
                for v in range(M.N):
                    if v != u:
                        self.cons.append(_raw_implies(M.E(i, u, v), _raw_eq(p[u], p[v])))
        return p

    def _labels(self, emb: Embedding) -> None:
        S = self.enc.sort(emb.sort)
        self.p[emb.name] = self._orbit_values(f"lab_{emb.name}", tuple(emb.orbit.dims), S)

    def collect_vars(self, emb: str, orbit, sort: str) -> list[z3.ExprRef]:
        key = (emb, tuple(orbit.dims))
        if key not in self.C:
            S = self.enc.sort(sort)
            tag = f"col_{emb}_{'_'.join(map(str, key[1]))}"
            self.C[key] = self._orbit_values(tag, key[1], S)
        return self.C[key]

    # -- orbits ---------------------------------------------------------------------------
    def _cls_constraints(
        self,
        darts: list[int],
        edges: dict[tuple[int, int], list[Any]],
        prefix: str,
    ) -> dict[int, z3.ExprRef]:
        """Exact orbit identifiers on *darts* for the given (conditional) edges."""
        M = self.M
        w = M.width
        cls = {d: z3.BitVec(f"{prefix}_cls_{d}", w) for d in darts}
        rank = {d: z3.BitVec(f"{prefix}_rank_{d}", w) for d in darts}
        inc: dict[int, list[tuple[int, Any]]] = {d: [] for d in darts}
        for (a, b), conds in edges.items():
            c = conds[0] if len(conds) == 1 else _raw_or(conds)
            self.cons.append(_raw_implies(c, _raw_eq(cls[a], cls[b])))
            inc[a].append((b, c))
            inc[b].append((a, c))
        for d in darts:
            check_clock()
            opts = [_raw_and([c, _raw_ult(rank[e], rank[d])]) for e, c in inc[d]]
            self.cons.append(_raw_or([_raw_eq(cls[d], M.val(d)), *opts]))
        return cls

    def outside_ids(self, dims: tuple[int, ...]) -> dict[int, z3.ExprRef]:
        """Exact orbit identifiers of G restricted to the unmatched darts (cached)."""
        dims = tuple(i for i in dims if i <= self.shape.n)
        if dims not in self.cU:
            s, M = self.shape, self.M
            k = len(s.order)
            edges: dict[tuple[int, int], list[Any]] = {}
            for i in dims:
                for u in range(k, M.N):
                    check_clock()
                    for v in range(u + 1, M.N):
                        edges.setdefault((u, v), []).append(M.E(i, u, v))
            tag = "U_" + "_".join(map(str, dims))
            self.cU[dims] = self._cls_constraints(list(range(k, M.N)), edges, tag)
        return self.cU[dims]

    def _outside(self, emb: Embedding) -> None:
        """The *exits*: the kept arcs from a matched dart to an unmatched one, with the
        identifier of the unmatched orbit they lead into."""
        s, M = self.shape, self.M
        k = len(s.order)
        dims = tuple(i for i in emb.orbit if i <= s.n)
        cU = self.outside_ids(dims)
        table = [cU.get(u, M.val(0)) for u in range(M.N)]
        exits: dict[Node, list[tuple[z3.BoolRef, z3.ExprRef]]] = {}
        for x in s.order:
            for i in dims:
                if (x, i) in s.L_out:
                    continue
                w = M.P(i, s.index[x])
                exits.setdefault(x, []).append((z3.UGE(w, M.val(k)), select(table, w)))
        self.exits[emb.name] = exits

    def link(self, name: str, x: Node, y: Node) -> Any:
        """x and y (matched) are joined by a path of G through unmatched darts only."""
        key = (name, x, y)
        if key in self._links:
            return self._links[key]
        ex = self.exits[name]
        terms = [z3.And(bx, by, cx == cy) for bx, cx in ex.get(x, ()) for by, cy in ex.get(y, ())]
        self._links[key] = _disj_raw(terms)
        return self._links[key]

    def _closure(
        self,
        nodes: list[Node],
        static: list[tuple[Node, Node]],
        symbolic: dict,
        avoid: set[Node] | None = None,
    ) -> dict[tuple[Node, Node], Any]:
        """The equivalence generated by static and symbolic edges, as formulas on pairs
        (union-find on the static edges, then Warshall on the classes).

        With *avoid*, only the paths whose inner classes (all but the two ends) hold no
        node of *avoid* are closed over (see :meth:`_differ`)."""
        find = _static_classes(nodes, static)
        reps = sorted({find(x) for x in nodes}, key=repr)
        T: dict[tuple[Node, Node], Any] = {}
        for a in reps:
            for b in reps:
                T[a, b] = a == b
        for (a, b), cond in symbolic.items():
            ra, rb = find(a), find(b)
            if ra != rb:
                T[ra, rb] = _or_raw(T[ra, rb], cond)
                T[rb, ra] = _or_raw(T[rb, ra], cond)
        active = [r for r in reps if any(T[r, q] is not False for q in reps if q != r)]
        inner = active
        if avoid is not None:
            blocked = {find(x) for x in avoid}
            inner = [z for z in active if z not in blocked]
        for z in inner:
            for a in active:
                if a == z or T[a, z] is False:
                    continue
                for b in active:
                    if b in (z, a) or T[z, b] is False:
                        continue
                    T[a, b] = _or_raw(T[a, b], _and_raw(T[a, z], T[z, b]))
        return {(x, y): T[find(x), find(y)] for x in nodes for y in nodes}

    def _classes(self, emb: Embedding) -> None:
        s, M = self.shape, self.M
        name = emb.name
        dims = [i for i in emb.orbit if i <= s.n]
        # L⊕m: G's orbits seen from the matched darts
        static = [(x, y) for (x, i), y in s.L_out.items() if i in dims]
        symbolic: dict[tuple[Node, Node], Any] = {}
        L = s.order
        for a in range(len(L)):
            for b in range(a + 1, len(L)):
                x, y = L[a], L[b]
                terms = [self.link(name, x, y)]
                for i in dims:
                    if (x, i) not in s.L_out and (y, i) not in s.L_out:
                        terms.append(M.E(i, s.index[x], s.index[y]))
                c = _disj_raw(terms)
                if c is not False:
                    symbolic[x, y] = c
        self.GL[name] = (list(L), static, symbolic)
        self.SG[name] = self._closure(list(L), static, symbolic)
        # R⊕m: H's orbits seen from the darts of R
        Rn = list(s.R.nodes)
        static = [(x, y) for (x, i), ys in s.R_out.items() if i in dims for y in ys]
        symbolic = {}
        P = s.preserved
        for a in range(len(P)):
            for b in range(a + 1, len(P)):
                x, y = P[a], P[b]
                terms = [self.link(name, x, y)]
                for i in dims:
                    if (x, i) in s.kept or (y, i) in s.kept:
                        terms.append(M.E(i, s.index[x], s.index[y]))
                c = _disj_raw(terms)
                if c is not False:
                    symbolic[x, y] = c
        self.GR[name] = (Rn, static, symbolic)
        self.SR[name] = self._closure(Rn, static, symbolic)

    # -- the failure -----------------------------------------------------------------------
    def parts(self) -> dict[str, z3.BoolRef]:
        """The formulas F1–F4, m* and the topology violation (module docstring)."""
        s = self.shape
        F1: list[Any] = []
        F2: list[Any] = []
        F3: list[Any] = []
        F4: list[Any] = []
        mstar: list[Any] = []
        for emb in self.embeddings:
            name = emb.name
            VL, VR = self.VL[name], self.VR[name]
            SG, SR = self.SG[name], self.SR[name]
            # two nodes of L labelled with their own labels (x.π, y.π) cannot differ in
            # one orbit of G: every step of a path of SG keeps the label (_orbit_values
            # on the arcs, _lemmas on the links); the solver need not rediscover that
            own = {x for x in VL if VL[x].eq(self.p[name][s.index[x]])}
            F1 += self._differ(self.GL[name], VL, own)
            F2 += self._differ(self.GR[name], VR, set())

            def inL(x: Node, SG=SG, VL=VL) -> Any:
                return _disj_raw([SG[x, z] for z in VL])

            def inR(x: Node, SR=SR, VR=VR) -> Any:
                return _disj_raw([SR[x, z] for z in VR])

            for x in s.deleted:
                F3.append(_not_raw(inL(x)))
            for x in s.preserved:
                F3.append(_xor_raw(inL(x), inR(x)))
            for x in s.added:
                F3.append(_not_raw(inR(x)))
            for x, v in VL.items():
                mstar.append(v == self.p[name][s.index[x]])
            for (x, lab), ts in s.R_out.items():
                if lab not in emb.orbit:
                    continue
                for y in ts:
                    if x == y or x not in s.preserved or y not in s.preserved:
                        continue
                    u, v = s.index[x], s.index[y]
                    F4.append(_and_raw(_not_raw(inR(x)), self.p[name][u] != self.p[name][v]))
        return {
            "F1": _disj(F1),
            "F2": _disj(F2),
            "F3": _disj(F3),
            "F4": _disj(F4),
            "mstar": z3.And(mstar) if mstar else z3.BoolVal(True),
            "topology": self.topo.violation(),
        }

    def _differ(
        self, graph: tuple[list[Node], list[tuple[Node, Node]], dict], V: dict, same: set[Node]
    ) -> list[Any]:
        """The disjuncts of "two labelled nodes of one class have different values"
        (F1 on L⊕m, F2 on R⊕m); pairs of nodes of *same* are known equal and skipped.

        Not one disjunct per pair on the full closure: values are all equal on a class
        iff they are equal (a) within each static class, against its first labelled
        node, and (b) between the first labelled nodes of two static classes joined by
        a path whose inner classes have no labelled node (on any path between two
        labelled nodes, consecutive labelled classes are joined that way, and equality
        is transitive).  Same formula, far smaller closures for the solver."""
        nodes, static, symbolic = graph
        labelled = [x for x in nodes if x in V]
        find = _static_classes(nodes, static)
        first: dict[Node, Node] = {}
        out: list[Any] = []
        for x in labelled:
            f = first.setdefault(find(x), x)
            if f != x and not V[f].eq(V[x]) and not (f in same and x in same):
                out.append(V[f] != V[x])
        T = self._closure(nodes, static, symbolic, avoid=set(labelled))
        heads = list(first.values())
        for a in range(len(heads)):
            for b in range(a + 1, len(heads)):
                x, y = heads[a], heads[b]
                if V[x].eq(V[y]) or (x in same and y in same):
                    continue
                out.append(_and_raw(T[x, y], V[x] != V[y]))
        return out

    def violation(self) -> z3.BoolRef:
        f = self.parts()
        return z3.Or(f["F1"], f["F2"], f["F3"], z3.And(f["mstar"], z3.Or(f["topology"], f["F4"])))

    def overlap_pairs(self) -> list[tuple[str, Node, Node]]:
        """Pairs of nodes of L in different ⟨o⟩-classes of L (one per pair of classes)."""
        out = []
        for emb in self.embeddings:
            classes = orbit_classes(self.shape.L, emb.orbit)
            reps = [next(x for x in self.shape.order if x in c) for c in classes]
            for a in range(len(reps)):
                for b in range(a + 1, len(reps)):
                    out.append((emb.name, reps[a], reps[b]))
        return out

    def overlap(self) -> z3.BoolRef:
        """Lemma 2's non-overlap condition fails for the kernel match."""
        return _disj([self.SG[e][a, b] for e, a, b in self.overlap_pairs()])

    def constraints(self) -> list[z3.BoolRef]:
        return list(self.cons)


def _static_classes(
    nodes: Iterable[Node], static: Iterable[tuple[Node, Node]]
) -> Callable[[Node], Node]:
    """``find``: the representative of each node's class under the *static* edges
    (union-find with path halving)."""
    uf: dict[Node, Node] = {x: x for x in nodes}

    def find(x: Node) -> Node:
        while uf[x] != x:
            uf[x] = uf[uf[x]]
            x = uf[x]
        return x

    for a, b in static:
        ra, rb = find(a), find(b)
        if ra != rb:
            uf[ra] = rb
    return find


def _disj(xs: list[Any]) -> z3.BoolRef:
    if any(x is True for x in xs):
        return z3.BoolVal(True)
    xs = [x for x in xs if x is not False]
    if not xs:
        return z3.BoolVal(False)
    return z3.Or(xs) if len(xs) > 1 else xs[0]


def nondegenerate(M: BoundedGMap) -> list[z3.BoolRef]:
    """Faces are closed polygons of at least 3 edges: no 0- or 1-border and no digon
    at a dart that is not isolated.  A *preference* of the overlap search (the paper's
    figures are such maps), never a hypothesis of a proof.

    With C = α1 α0 and D = α0 α1 (pointers defined through the Bool matrix, O(N²)),
    u lies on a digon iff (α1 α0)²(u) = u iff C(u) = D(u)."""
    if M.n < 1:
        return []
    out = []
    C = [z3.BitVec(f"__c10_{u}", M.width) for u in range(M.N)]
    D = [z3.BitVec(f"__c01_{u}", M.width) for u in range(M.N)]
    for u in range(M.N):
        check_clock()
        for v in range(M.N):
            out.append(z3.Implies(M.E(0, u, v), C[u] == M.P(1, v)))
            out.append(z3.Implies(M.E(1, u, v), D[u] == M.P(0, v)))
        out.append(
            z3.Or(M.isolated(u), z3.And(z3.Not(M.E(0, u, u)), z3.Not(M.E(1, u, u)), C[u] != D[u]))
        )
    return out


# -- the check -------------------------------------------------------------------------------
def scheme_counterexample(
    scheme: Any,
    max_darts: int,
    *,
    timeout: float | None = 60.0,
    minimise: bool = True,
    laws: Iterable[Any] = (),
    nonoverlap: bool = False,
    overlap: bool = False,
    method: str = "auto",
    prefer_nondegenerate: bool = False,
    refinements: int = 6,
    applied: bool = False,
    max_refused: int = 64,
) -> Verdict:
    """Thm 4's conclusion for a rule scheme (module docstring); see
    :func:`gmaprewrite.smt.find_counterexample`.

    The search is bounded: orbits, collects and the topological extension are not
    first-order, so there is no quantified attempt for a scheme's embeddings.
    ``method="bounded"`` and ``"auto"`` (which is the bounded search here) are
    accepted; ``method="unbounded"`` is refused rather than ignored (the topology of a
    scheme has one: ``find_counterexample(scheme, check="topology", method="unbounded")``).

    ``applied=True`` searches **the rule as applied**: only kernel matches that
    application accepts.  Theorem 4 promises an embedded G-map only on matches that
    satisfy Lemma 2's non-overlap condition; on the others the library decides per
    match (:func:`gmaprewrite.checks.overlap.harmful_overlap_violations`, the one
    decision of ``apply_checked``, ``gr.apply`` and the engine): a *harmless* overlap
    (the merged orbits keep one term) is applied — Theorem 4's argument holds with the
    orbits united — and a *harmful* one is refused before any write.  A counterexample
    at a refused match is therefore not a failure of the rule as applied (it is the
    overlap that ``check`` lists under Lemma 2): its overlap pattern — which pairs of
    L-orbits of that embedding the match joins, all that the decision depends on — is
    excluded and the search goes on, at most *max_refused* times (then
    :class:`Unknown`).  A ``Proved`` verdict then says how many patterns it excluded;
    harmless overlaps stay in the search, so a counterexample there is a real failure.

    Examples
    --------
    >>> from gmaprewrite.schemes.library import load_library
    >>> scheme_counterexample(load_library()["red_face"], 8, method="unbounded")
    Traceback (most recent call last):
    ...
    gmaprewrite.errors.SolverError: method='unbounded': the embedding check of a rule scheme is bounded only (orbits and collects are not first-order); use method='bounded' (or 'auto'), or check='topology' for the unbounded attempt on its topology
    """
    from ..schemes.scheme import complete_scheme

    if method == "unbounded":
        raise SolverError(
            "method='unbounded': the embedding check of a rule scheme is bounded only "
            "(orbits and collects are not first-order); use method='bounded' (or 'auto'), "
            "or check='topology' for the unbounded attempt on its topology"
        )
    if method not in ("auto", "bounded"):
        raise SolverError(f"unknown method {method!r}: use 'auto', 'bounded' or 'unbounded'")
    if applied and (nonoverlap or overlap):
        raise SolverError(
            "applied=True searches the matches application accepts; it cannot be combined "
            "with nonoverlap=True or overlap=True (they choose the matches themselves)"
        )
    t0 = time.perf_counter()
    max_darts = check_bound(max_darts)
    timeout = check_timeout(timeout)
    laws = list(laws)
    completed = complete_scheme(scheme, scheme.embeddings)
    n = scheme.dimension
    shape = RuleShape.of(completed.L, completed.K, completed.R, n)
    if shape.no_derivation:
        return Proved(None, time.perf_counter() - t0, "static", shape.no_derivation)
    max_darts, raised = matchable_bound(max_darts, len(shape.order))
    from .topology import TopologyEncoding

    M = BoundedGMap(max_darts, n, extra=len(shape.added))
    topo = TopologyEncoding(shape, M)
    enc = SchemeEncoding(completed, M, shape, topo, laws)
    goal = [*topo.match_constraints(), *enc.constraints(), enc.violation()]
    if nonoverlap:
        goal.append(z3.Not(enc.overlap()))
    if overlap:
        goal.append(enc.overlap())
    prefer: list[z3.BoolRef] = []
    if prefer_nondegenerate:
        flag = z3.Bool("__nondegenerate")
        goal.append(z3.Implies(flag, z3.And(nondegenerate(M))))
        poly = z3.Bool("__polygons")
        goal.append(
            z3.Implies(
                poly,
                z3.And(
                    [M.E(i, u, u) for u in range(M.N) for i in range(2, n + 1)]
                    or [z3.BoolVal(True)]
                ),
            )
        )
        prefer = [poly, flag]
    what = "bounded, collect abstracted" if enc.C else "bounded"
    refused: list[Violation] = []
    if applied:
        blocks, refused = _harmful_patterns(scheme, enc)
        goal += blocks
    # probing small maps first finds counterexamples fast; when the refused overlaps are
    # excluded the search is mostly a proof, which the probes slow down (measured)
    probe = not (applied and refused) or PROBE_REFUSED
    attempts = 0
    while attempts <= refinements:
        left = None if timeout is None else max(0.1, timeout - (time.perf_counter() - t0))
        out = solve_bounded(
            M,
            goal,
            fixed=len(shape.order),
            timeout=left,
            minimise=minimise,
            prefer=prefer,
            probe=probe,
        )
        if out.status == "unknown":
            return with_note(Unknown(f"solver: {out.reason}", time.perf_counter() - t0), raised)
        if out.status == "unsat":
            proved = Proved(max_darts, time.perf_counter() - t0, what)
            return with_note(with_note(proved, _refused_note(refused)), raised)
        verdict, refine = _replay(
            scheme, completed, enc, M, shape, out.model, t0, max_darts, overlap
        )
        if applied and isinstance(verdict, Counterexample):
            blocks, why = _refused_overlap_patterns(scheme, enc, verdict)
            if blocks:
                refused.append(why[0])
                if len(refused) > max_refused:
                    return with_note(
                        Unknown(
                            f"more than {max_refused} overlap patterns that apply refuses "
                            "(Lemma 2) came up; pass nonoverlap=True to search Theorem 4's "
                            "hypothesis only",
                            time.perf_counter() - t0,
                        ),
                        raised,
                    )
                goal += blocks
                continue
        if verdict is not None:
            every = isinstance(verdict, Counterexample) and not (applied or overlap)
            if every and _refused_overlap_patterns(scheme, enc, verdict)[0]:
                verdict = with_note(verdict, REFUSED_MATCH)
            return with_note(verdict, raised)
        if not refine:
            return with_note(
                Unknown(
                    "model not confirmed by the replay (encoding bug, please report)",
                    time.perf_counter() - t0,
                ),
                raised,
            )
        goal += refine
        attempts += 1
    return with_note(
        Unknown(
            "no confirmed model after refining the collect abstraction", time.perf_counter() - t0
        ),
        raised,
    )


def _refused_overlap_patterns(
    scheme: Any, enc: SchemeEncoding, cex: Counterexample
) -> tuple[list[z3.BoolRef], list[Violation]]:
    """The constraints that exclude *cex*'s overlap patterns that application refuses,
    and the refused overlaps: for each embedding whose Lemma 2 overlaps at the
    counterexample's match are harmful
    (:func:`gmaprewrite.checks.overlap.harmful_overlap_violations`, the decision
    ``apply_checked`` and the engine take), "not this partition of L's orbit classes"
    — which classes the match puts into one orbit of the map, read on the replayed map
    itself.  The decision depends on that partition only (the pairs it is asked about
    are listed from it in L's order), so every map with the same pattern is refused
    too.  Empty when the match is accepted."""
    embs = tuple(cex.embeddings)
    bad = harmful_overlap_violations(scheme, GMapGraph(cex.G, cex.dimension, embs), cex.match)
    names = {str(v.clause) for v in bad}
    out = []
    for emb in enc.embeddings:
        if emb.name not in names:
            continue
        rep = orbit_representatives(cex.G, emb.orbit)
        same = []
        for e, a, b in enc.overlap_pairs():
            if e != emb.name:
                continue
            x = enc.SG[e][a, b]
            x = x if isinstance(x, z3.BoolRef) else z3.BoolVal(bool(x))
            same.append(x if rep[cex.match.node(a)] == rep[cex.match.node(b)] else z3.Not(x))
        out.append(z3.Not(z3.And(same)) if same else z3.BoolVal(False))
    return out, list(bad)


def _set_partitions(items: list[Any]) -> Iterable[list[list[Any]]]:
    """Every partition of *items* into blocks (Bell(len(items)) of them)."""
    if not items:
        yield []
        return
    first, rest = items[0], items[1:]
    for part in _set_partitions(rest):
        yield [[first], *part]
        for i in range(len(part)):
            yield [*part[:i], [first, *part[i]], *part[i + 1 :]]


def _pairs_of(block: list[int]) -> Iterable[tuple[int, int]]:
    return ((block[i], block[j]) for i in range(len(block)) for j in range(i + 1, len(block)))


#: Up to this many L-orbit classes per embedding the harmful overlap patterns are
#: listed before the search (Bell(5) = 52 partitions); beyond, they are excluded as the
#: search finds them (listing the 203 partitions of 6 classes cost triangulate_6 0.15 s
#: CPU for no refused pattern at all).
PARTITION_CLASSES = 5
PROBE_REFUSED = False

#: The note of a counterexample of the every-match search at a match application
#: refuses: it refutes Theorem 4's conclusion outside its hypothesis, not the rule as
#: applied.
REFUSED_MATCH = (
    "apply refuses this match (a harmful Lemma 2 overlap): not a counterexample to the "
    "rule as applied (applied=True, what gr.verify and gmaprewrite verify check)"
)


def _harmful_patterns(scheme: Any, enc: SchemeEncoding) -> tuple[list[z3.BoolRef], list[Violation]]:
    """The overlap patterns application refuses, listed up front: per embedding with
    at most :data:`PARTITION_CLASSES` orbit classes in L, every partition of the classes
    (which ones a match puts into one orbit of the map) whose Lemma 2 pairs — listed
    from it in L's order, as :func:`gmaprewrite.schemes.instantiate.overlap_violations`
    lists them for a match — :func:`gmaprewrite.checks.overlap.overlap_is_harmful`
    finds harmful; one constraint "not this partition" each, and one violation per
    refused pattern (for the verdict's note).  The search's replay excludes any pattern
    left (:func:`_refused_overlap_patterns`): this only spares solver calls."""
    embs = tuple(enc.scheme.embeddings)
    out: list[z3.BoolRef] = []
    why: list[Violation] = []
    L = scheme.L
    for emb in enc.embeddings:
        classes = orbit_classes(enc.shape.L, emb.orbit)
        if not 2 <= len(classes) <= PARTITION_CLASSES:
            continue
        of = {x: i for i, c in enumerate(classes) for x in c}
        lit = {(a, b): enc.SG[e][a, b] for e, a, b in enc.overlap_pairs() if e == emb.name}
        never = {  # classes the encoding knows are never one orbit of G
            frozenset((of[a], of[b])) for (a, b), x in lit.items() if x is False
        }
        for part in _set_partitions(list(range(len(classes)))):
            if len(part) == len(classes):
                continue  # no overlap
            if any(frozenset(p) in never for bl in part for p in _pairs_of(bl)):
                continue  # no map has this pattern
            block = {i: k for k, bl in enumerate(part) for i in bl}
            seen: dict[int, Any] = {}
            pairs = []
            for v in L.nodes:
                g = block[of[v]]
                if g in seen and of[seen[g]] != of[v]:
                    pairs.append((seen[g], v))
                else:
                    seen.setdefault(g, v)
            if not overlap_is_harmful(scheme, emb.name, tuple(pairs), embs):
                continue
            same = []
            for (a, b), x in lit.items():
                x = x if isinstance(x, z3.BoolRef) else z3.BoolVal(bool(x))
                same.append(x if block[of[a]] == block[of[b]] else z3.Not(x))
            out.append(z3.Not(z3.And(same)))
            why.append(Violation("Lemma 2 non-overlap", "harmful", pairs[0], clause=emb.name))
    return out, why


def _refused_note(refused: list[Violation]) -> str:
    """The note of an ``applied=True`` verdict that excluded refused overlap patterns
    (*refused*: the first harmful overlap of each)."""
    if not refused:
        return ""
    k = len(refused)
    v = refused[0]
    a, b = (str(x) for x in v.elements[:2])
    return (
        f"{k} overlap pattern{'s' if k != 1 else ''} that apply refuses (harmful Lemma 2 "
        f"overlaps) excluded, e.g. {a} and {b} in one {v.clause} orbit"
    )


def _replay(
    scheme: Any,
    completed: Any,
    enc: SchemeEncoding,
    M: BoundedGMap,
    shape: RuleShape,
    model: z3.ModelRef,
    t0: float,
    bound: int,
    overlap: bool,
) -> tuple[Verdict | None, list[z3.BoolRef]]:
    """Decode and replay a model; ``(verdict, [])`` or ``(None, refinement constraints)``."""
    from ..schemes.instantiate import apply_scheme
    from .model import model_algebra

    n = scheme.dimension
    embs = list(completed.embeddings)
    namer = dart_namer(shape.order, list(completed.R.nodes) + list(completed.L.nodes))
    G0 = M.decode(model, keep=range(len(shape.order)), names=namer)
    kept_idx = [u for u in range(M.N) if namer(u) in set(G0.nodes)]

    def labelled(conv: Any) -> Graph:
        """G0 with the model's labels, read through the converter of the model algebra."""
        labels: dict[Hashable, Labels] = {}
        for u in kept_idx:
            rec = {}
            for e in embs:
                rec[e.name] = conv.to_py(
                    model.eval(enc.p[e.name][u], model_completion=True), e.sort
                )
            labels[namer(u)] = Labels(rec)
        return G0.with_node_labels(labels)

    alg, conv = model_algebra(enc.enc, model)
    G = labelled(conv)
    # collects: the real multisets and the abstract values the model gave them
    refine: list[z3.BoolRef] = []
    tables: dict[str, dict[Multiset, z3.ExprRef]] = {}
    seen: dict[tuple[str, Multiset], int] = {}
    for (ename, dims), C in enc.C.items():
        emb = next(e for e in embs if e.name == ename)
        sort = f"{emb.sort}•"
        table = tables.setdefault(sort, {})
        for u in kept_idx:
            ms = literal_collect(G, namer(u), dims, emb)
            val = model.eval(C[u], model_completion=True)
            key = (sort, ms)
            if ms in table and not table[ms].eq(val):
                refine.append(C[u] == C[seen[key]])
                continue
            table[ms] = val
            seen[key] = u
    if refine:
        return None, refine
    alg, conv = model_algebra(enc.enc, model, tables)
    # re-read labels with this converter (same model: same Sym numbering)
    G = labelled(conv)
    params = {
        k: conv.to_py(model.eval(enc.enc.param(k, s), model_completion=True), s)
        for k, s in scheme.params.items()
    }
    replayed = dataclasses.replace(scheme, algebra=alg)
    try:
        Gm = GMapGraph(G, n, embs)
    except GmapRewriteError as exc:
        return Unknown(
            f"decoded G is not an embedded G-map: {exc.message} (encoding bug)",
            time.perf_counter() - t0,
        ), []
    kernel = {x: x for x in shape.order}
    La = replayed.L.unlabelled()
    match = Morphism.infer(La, G, kernel)

    def counterexample(H: Graph | None, violations: Iterable, stage: str) -> Counterexample:
        return Counterexample(
            G,
            match,
            H,
            tuple(violations),
            time.perf_counter() - t0,
            rule=scheme,
            check="overlap" if overlap else "embedding",
            dimension=n,
            embeddings=tuple(embs),
            algebra=alg,
            params=params,
            bound=bound,
            stage=stage,
        )

    try:
        app = apply_scheme(replayed, Gm, kernel, params)
    except InstantiationError as exc:
        if any(v.condition == "Def 12 m*" for v in exc.violations):
            return None, []
        return counterexample(None, exc.violations, "instantiation"), []
    except GmapRewriteError as exc:
        return Unknown(f"the replay failed: {exc.message}", time.perf_counter() - t0), []
    viol = embedded_gmap_violations(app.H, n, embs)
    if not viol:
        return None, []
    return counterexample(app.H, viol, "derivation"), []
