"""Theorem 2's conclusion on π-embedded rules: "H is an embedded G-map".

A rule here is a :class:`~gmaprewrite.category.Rule` whose node labels are
:class:`~gmaprewrite.category.Labels` records of *values* (one kind per embedding),
as in the paper's §5 (Figs 19–22).  G's labels are constants of an uninterpreted sort
per data type, constant along the i-arcs, i ∈ o (Def 5).  The distinct values written in
the rule are distinct constants.  H's label at a dart of R is:

- the R label for an added node, and for a preserved node unlabelled in K (relabelled);
- G's label otherwise (K labelled: unchanged; ⊥ in K and R, hence in L: kept by the
  natural pushout complement);

and unmatched darts keep G's labels.  H is inconsistent iff an ⟨o⟩-arc of H leaving a
dart of R joins two different labels (arcs between unmatched darts are G's, hence
consistent) — O(|R|·N) terms, with the kept arcs read through G's Bool matrix.  H is not
total iff an added node has no label (static).

Examples
--------
Paper Fig 20: relabelling one dart of a vertex breaks consistency.

>>> from gmaprewrite.category import Graph, Labels, Rule
>>> L = Graph(["e"], node_labels={"e": Labels(pos="B")})
>>> R = Graph(["e"], node_labels={"e": Labels(pos="F")})
>>> cex = embedding_counterexample(Rule(L, Graph(["e"]), R), 8, 2, ["pos: <1 2> -> point2D"])
>>> cex.kind, cex.darts
('counterexample', 2)
>>> print(cex.violations[0].condition)
Def 5 consistency
"""

from __future__ import annotations

import time
from collections.abc import Hashable, Iterable
from typing import Any

import z3

from ..category.derivation import derive
from ..category.graph import Graph
from ..category.labels import Labels
from ..category.morphism import Morphism
from ..errors import GmapRewriteError, SolverError
from ..gmap.constraints import _as_embedding
from ..gmap.embedding import embedded_gmap_violations
from ..gmap.orbit_type import Embedding
from .encoding import BoundedGMap, Values, _raw_eq, _raw_implies
from .limits import check_clock
from .model import Sym
from .results import Counterexample, Proved, Unknown, Verdict, with_note
from .shape import RuleShape
from .solve import check_bound, check_timeout, dart_namer, matchable_bound, solve_bounded
from .topology import TopologyEncoding
from .unlabelled import (
    ArcLabelling,
    LabelledRule,
    arc_labellings,
    over_labellings,
    replay_lifted,
)

__all__ = ["EmbeddingEncoding", "Sym", "embedding_counterexample"]

Node = Hashable


def _kind(G: Graph, x: Node, name: str) -> Any:
    lab = G.node_label(x)
    if lab is None:
        return None
    if not isinstance(lab, Labels):
        raise SolverError(
            f"node {x!r} carries the flat label {lab!r}; embedded rules label nodes with "
            f"Labels records, e.g. Labels({name}={lab!r})"
        )
    return lab.get(name)


class EmbeddingEncoding:
    """The labels of G and H for one rule and its embeddings (module docstring)."""

    def __init__(
        self,
        shape: RuleShape,
        M: Any,
        topo: TopologyEncoding,
        embeddings: Iterable[Embedding],
        values: Values | None = None,
    ) -> None:
        self.shape = shape
        self.M = M
        self.topo = topo
        self.embeddings = list(embeddings)
        self.values = values or Values()
        self.bounded = isinstance(M, BoundedGMap)
        self.p: dict[str, Any] = {}
        self.consts: dict[str, dict[Any, z3.ExprRef]] = {}
        self.static: list[str] = []
        self._constraints: list[z3.BoolRef] = []
        for emb in self.embeddings:
            self._setup(emb)

    # -- G's labels ----------------------------------------------------------------------------
    def _setup(self, emb: Embedding) -> None:
        s, M = self.shape, self.M
        S = self.values.sort(emb.sort)
        name = emb.name
        if self.bounded:
            p = [z3.Const(f"lab_{name}_{u}", S) for u in range(M.N)]
            for i in emb.orbit:
                if i > s.n:
                    continue
                for u in range(M.N):
                    check_clock()
                    for v in range(u + 1, M.N):
                        self._constraints.append(_raw_implies(M.E(i, u, v), _raw_eq(p[u], p[v])))
        else:
            f = z3.Function(f"lab_{name}_{id(self)}", M.sort, S)
            d = z3.Const("d", M.sort)
            for i in emb.orbit:
                if i <= s.n:
                    a = M.alphas[i]
                    self._constraints.append(z3.ForAll([d], f(a(d)) == f(d), patterns=[f(a(d))]))
            p = f
        self.p[name] = p
        vals: dict[Any, z3.ExprRef] = {}
        for G in (s.L, s.K, s.R):
            for x in G.nodes:
                v = _kind(G, x, name)
                if v is not None and v not in vals:
                    vals[v] = z3.Const(f"val_{name}_{len(vals)}", S)
        self.consts[name] = vals
        if len(vals) > 1:
            self._constraints.append(z3.Distinct(*vals.values()))
        for x in s.order:
            v = _kind(s.L, x, name)
            if v is not None:
                self._constraints.append(self.g_label(name, s.index[x]) == vals[v])
        for x in s.added:
            if _kind(s.R, x, name) is None:
                self.static.append(f"added node {x!r} has no {name} label: H is not total")

    def g_label(self, name: str, u: int) -> z3.ExprRef:
        """G's label of embedding *name* at dart number u."""
        p = self.p[name]
        return p[u] if self.bounded else p(self.M.val(u))

    # -- H's labels ----------------------------------------------------------------------------
    def h_label(self, name: str, x: Node) -> z3.ExprRef:
        """H's label at the dart of the R node x."""
        s = self.shape
        vals = self.consts[name]
        if x in s.K.nodes:
            if _kind(s.K, x, name) is None and _kind(s.R, x, name) is not None:
                return vals[_kind(s.R, x, name)]
            return self.g_label(name, s.index[x])
        v = _kind(s.R, x, name)
        if v is None:  # static totality violation; any value
            return self.g_label(name, 0)
        return vals[v]

    def constraints(self) -> list[z3.BoolRef]:
        return list(self._constraints)

    def violation(self) -> z3.BoolRef:
        """H is not consistent or not total (for some embedding)."""
        if self.static:
            return z3.BoolVal(True)
        s, M = self.shape, self.M
        out: list[z3.BoolRef] = []
        pres = {s.index[x]: x for x in s.preserved}
        for emb in self.embeddings:
            name = emb.name
            for x in s.R.nodes:
                qx = self.h_label(name, x)
                for i in emb.orbit:
                    if i > s.n:
                        continue
                    y = s.beta_static(x, i)
                    if y is not None:
                        qy = self.h_label(name, y)
                        if not qx.eq(qy):
                            out.append(qx != qy)
                        continue
                    if (x, i) not in s.kept:
                        continue  # static adjacency violation, reported by the topology
                    u = s.index[x]
                    unchanged_x = qx.eq(self.g_label(name, u))
                    if self.bounded:
                        for v in range(M.N):
                            if v == u:
                                continue
                            if v in pres:
                                qv = self.h_label(name, pres[v])
                                same_v = qv.eq(self.g_label(name, v))
                            else:
                                qv = self.g_label(name, v)
                                same_v = True
                            if unchanged_x and same_v:
                                continue  # both keep G's labels: G is consistent
                            out.append(z3.And(M.E(i, u, v), qx != qv))
                    else:
                        w = M.P(i, u)
                        qw = self.g_label_sym(name, w)
                        for v, z in pres.items():
                            if v != u:
                                qw = z3.If(w == M.val(v), self.h_label(name, z), qw)
                        out.append(qx != qw)
        return z3.Or(out) if out else z3.BoolVal(False)

    def g_label_sym(self, name: str, w: z3.ExprRef) -> z3.ExprRef:
        return self.p[name](w)

    # -- decoding ----------------------------------------------------------------------------
    def decode_labels(self, model: z3.ModelRef) -> dict[int, Labels]:
        """G's labels: the rule's own values where the model says so, else Sym values."""
        out: dict[int, dict[str, Any]] = {u: {} for u in range(self.M.N)}
        for emb in self.embeddings:
            name = emb.name
            back: dict[str, Any] = {}
            for v, c in self.consts[name].items():
                back[str(model.eval(c, model_completion=True))] = v
            fresh: dict[str, Sym] = {}
            for u in range(self.M.N):
                key = str(model.eval(self.g_label(name, u), model_completion=True))
                if key in back:
                    out[u][name] = back[key]
                else:
                    if key not in fresh:
                        fresh[key] = Sym(emb.sort, len(fresh))
                    out[u][name] = fresh[key]
        return {u: Labels(d) for u, d in out.items()}


def embedding_counterexample(
    rule: Any,
    max_darts: int,
    n: int,
    embeddings: Iterable[Embedding | str],
    *,
    timeout: float | None = 60.0,
    minimise: bool = True,
    method: str = "auto",
) -> Verdict:
    """Thm 2's conclusion for a π-embedded rule with concrete labels."""
    t0 = time.perf_counter()
    max_darts = check_bound(max_darts)
    timeout = check_timeout(timeout)
    embs = [_as_embedding(e) for e in embeddings]
    names = {e.name for e in embs}
    for G in (rule.L, rule.K, rule.R):
        for _x, lab in G.node_items():
            if isinstance(lab, Labels):
                extra = set(lab) - names
                if extra:
                    raise SolverError(
                        f"the rule labels nodes with {', '.join(sorted(extra))}, which are not "
                        f"among the embeddings {', '.join(sorted(names))}"
                    )
    labellings = arc_labellings(rule.L, rule.K, rule.R, n)
    if len(labellings) != 1 or labellings[0].labels:
        return _over_labellings(rule, labellings, max_darts, n, embs, t0, timeout, minimise, method)
    shape = RuleShape.of(rule.L, rule.K, rule.R, n)
    if shape.no_derivation:
        return Proved(None, time.perf_counter() - t0, "static", shape.no_derivation)
    max_darts, raised = matchable_bound(max_darts, len(shape.order))
    values = Values()

    def attempt(budget: float | None) -> str:
        from .unbounded import QuantifiedGMap

        Mq = QuantifiedGMap(len(shape.order), n, extra=len(shape.added))
        topo_q = TopologyEncoding(shape, Mq)  # type: ignore[arg-type]
        enc_q = EmbeddingEncoding(shape, Mq, topo_q, embs, values)
        sq = z3.Solver()
        if budget is not None:
            sq.set("timeout", max(1, int(budget * 1000)))
        sq.add(Mq.axioms() + topo_q.match_constraints() + enc_q.constraints())
        sq.add(z3.Or(topo_q.violation(), enc_q.violation()))
        return str(sq.check())

    if method == "unbounded":
        r = attempt(timeout)
        if r == "unsat":
            return Proved(None, time.perf_counter() - t0, "unbounded")
        return Unknown(f"unbounded attempt: {r}", time.perf_counter() - t0)
    M = BoundedGMap(max_darts, n, extra=len(shape.added))
    topo = TopologyEncoding(shape, M)
    enc = EmbeddingEncoding(shape, M, topo, embs, values)
    left = None if timeout is None else max(0.1, timeout - (time.perf_counter() - t0))
    out = solve_bounded(
        M,
        [*topo.match_constraints(), *enc.constraints(), z3.Or(topo.violation(), enc.violation())],
        fixed=len(shape.order),
        timeout=left,
        minimise=minimise,
    )
    if out.status == "unknown":
        return with_note(Unknown(f"solver: {out.reason}", time.perf_counter() - t0), raised)
    if out.status == "unsat":
        from .search import UNBOUNDED_BUDGET

        if method == "auto" and not shape.static and attempt(UNBOUNDED_BUDGET) == "unsat":
            return with_note(
                Proved(
                    None,
                    time.perf_counter() - t0,
                    "unbounded",
                    f"the bounded search up to {max_darts} darts agrees",
                ),
                raised,
            )
        return with_note(Proved(max_darts, time.perf_counter() - t0, "bounded"), raised)
    labels = enc.decode_labels(out.model)
    namer = dart_namer(shape.order, list(rule.R.nodes) + list(rule.L.nodes))
    G = M.decode(out.model, keep=range(len(shape.order)), names=namer, labels=labels.__getitem__)
    try:
        match = Morphism.infer(rule.L, G, {x: x for x in shape.order})
        der = derive(G, rule, match)
    except GmapRewriteError as exc:
        return with_note(
            Unknown(
                f"model not confirmed by the replay (no derivation: {exc.message}); encoding bug",
                time.perf_counter() - t0,
            ),
            raised,
        )
    if embedded_gmap_violations(G, n, embs):
        return with_note(
            Unknown(
                "model not confirmed: the decoded G is not an embedded G-map",
                time.perf_counter() - t0,
            ),
            raised,
        )
    viol = embedded_gmap_violations(der.H, n, embs)
    if not viol:
        return with_note(
            Unknown(
                "model not confirmed by the replay: H is an embedded G-map (encoding bug)",
                time.perf_counter() - t0,
            ),
            raised,
        )
    return with_note(
        Counterexample(
            G,
            match,
            der.H,
            tuple(viol),
            time.perf_counter() - t0,
            rule=rule,
            check="embedding",
            dimension=n,
            embeddings=tuple(embs),
            bound=max_darts,
        ),
        raised,
    )


def _over_labellings(
    rule: Any,
    labellings: list[ArcLabelling],
    max_darts: int,
    n: int,
    embs: list[Embedding],
    t0: float,
    timeout: float | None,
    minimise: bool,
    method: str,
) -> Verdict:
    """:func:`embedding_counterexample` of a rule with unlabelled L arcs: each arc
    labelling (:mod:`gmaprewrite.smt.unlabelled`), a counterexample replayed through
    the rule itself."""

    def run(lab: ArcLabelling, bound: int, left: float | None) -> Verdict:
        return embedding_counterexample(
            LabelledRule(rule, lab), bound, n, embs, timeout=left, minimise=minimise, method=method
        )

    def lift(cex: Counterexample, lab: ArcLabelling) -> Verdict:
        def violations(H: Graph) -> list:
            return embedded_gmap_violations(H, n, embs)

        return replay_lifted(cex, lab, rule, rule, violations, "an embedded G-map", t0)

    return over_labellings(
        labellings, max_darts, len(rule.L.nodes), t0, timeout, minimise, run, lift
    )
