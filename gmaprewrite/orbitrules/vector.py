"""Vectorised evaluation of embedding expressions over many darts at once (the engine's
batch path for numeric embeddings).

An expression is compiled (:func:`compile_expression`) into a function of arrays: node
variables are arrays of darts (one per orbit class of the result), ``v.αi`` is an index
into the α row, ``v.π`` a gather from the float column, a collect ``π⟨o′⟩`` a
*(sum, count)* pair per dart computed for the whole map at once from two orbit
labellings (:meth:`~gmaprewrite.gmap.store.GMap.orbit_ids` of ⟨o′⟩ and of ⟨o′ ∩ o⟩:
one value per π-class inside the orbit, as Def 8 says), a gather the same with its
template evaluated at every class representative.  Functions have numpy versions
(``+ - * / vec center bary sum mix cc_vertex loop_vertex``, numbers, parameters,
named constants).  Anything else — object columns, Fractions, user functions without a
numpy version, unlabelled darts — raises :class:`Unsupported` and the engine evaluates
per class with :func:`~gmaprewrite.orbitrules.terms.evaluate_expression` instead.

Results agree with the per-class evaluation up to floating-point rounding (sums are
taken in another order); ``tests/orbitrules`` compares them.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from typing import Any

import numpy as np

from ..data.terms import App, Const, Term, TermVisitor
from ..gmap.store import GMap
from ..schemes.terms import Collect, LabelOf, NodeVar, Param
from .terms import Gather, dart_path

__all__ = ["Unsupported", "compile_expression", "numeric_columns"]


class Unsupported(Exception):
    """The expression or the storage has no vectorised evaluation."""


class _MS:
    """A batch of multisets of vectors as (sums (k, w), counts (k,))."""

    __slots__ = ("counts", "sums")

    def __init__(self, sums: np.ndarray, counts: np.ndarray):
        self.sums = sums
        self.counts = counts


def numeric_columns(M: GMap, names: Any = None) -> bool:
    """Whether the named columns (default all) are stored as floats."""
    allc = M.lowlevel().columns
    cols = allc if names is None else {k: allc[k] for k in names if k in allc}
    return all(c.codec is not None and c.codec.name.endswith("/float") for c in cols.values())


def _as_array(v: Any) -> np.ndarray:
    coords = getattr(v, "coords", None)
    if coords is None:
        comps = getattr(v, "r", None)
        if comps is None:
            raise Unsupported(f"no array form for {v!r}")
        coords = (v.r, v.g, v.b)
    return np.asarray([float(c) for c in coords], dtype=np.float64)[None, :]


def _scalar(v: Any) -> Any:
    if isinstance(v, np.ndarray):
        return v[:, None] if v.ndim == 1 else v
    return float(v)


class _Ctx:
    def __init__(self, M: GMap, algebra: Any, params: Mapping[str, Any]):
        self.M = M
        self.algebra = algebra
        self.params = params
        self.cache: dict[Any, Any] = {}

    def column(self, name: str) -> tuple[np.ndarray, np.ndarray]:
        col = self.M.lowlevel().column(name)
        if col.codec is None or not col.codec.name.endswith("/float"):
            raise Unsupported(f"column {name} is not a float column")
        return col.data, col.mask

    def ids(self, dims: tuple[int, ...]) -> np.ndarray:
        key = ("ids", dims)
        if key not in self.cache:
            self.cache[key] = np.asarray(self.M.orbit_ids(dims), dtype=np.int64)
        return self.cache[key]


def _chain(ctx: _Ctx, env: Mapping[str, np.ndarray], t: Term) -> np.ndarray:
    root, path = dart_path(t)
    if root not in env:
        raise Unsupported(f"unbound node variable {root}")
    d = env[root]
    A = ctx.M.lowlevel().alpha
    for i in path:
        d = A[i, d].astype(np.int64)
    return d


def _collect_table(
    ctx: _Ctx, emb: str, outer: tuple[int, ...], values: Callable[[np.ndarray], np.ndarray]
) -> tuple[np.ndarray, np.ndarray]:
    """(sums per outer orbit id, counts per outer orbit id) over the ⟨outer ∩ e⟩-classes."""
    key = ("collect", emb, outer)
    hit = ctx.cache.get(key)
    if hit is not None:
        return hit
    M = ctx.M
    e = M.embedding(emb).orbit.dims
    inner = tuple(i for i in outer if i in e)
    ido = ctx.ids(outer)
    idi = ctx.ids(inner)
    live = M.darts().astype(np.int64)
    reps = live[idi[live] == live]
    vals = values(reps)
    owner = ido[reps]
    size = M.high_water
    sums = np.zeros((size, vals.shape[1]), dtype=np.float64)
    np.add.at(sums, owner, vals)
    counts = np.bincount(owner, minlength=size).astype(np.float64)
    ctx.cache[key] = (sums, counts)
    return sums, counts


def compile_expression(
    term: Term,
) -> Callable[[GMap, Any, Mapping[str, Any], Mapping[str, np.ndarray]], np.ndarray]:
    """A function ``(M, algebra, params, env) -> array (k, w)`` evaluating *term* at the
    k darts of each node variable in *env*; raises :class:`Unsupported` (at call time)
    when something has no vectorised form."""

    def run(
        M: GMap, algebra: Any, params: Mapping[str, Any], env: Mapping[str, np.ndarray]
    ) -> np.ndarray:
        ctx = _Ctx(M, algebra, params)
        k = len(next(iter(env.values())))
        out = _eval(ctx, term, env, k)
        if isinstance(out, _MS):
            raise Unsupported("a multiset value cannot be stored")
        if not isinstance(out, np.ndarray):
            out = np.full((k, 1), float(out))
        if out.shape[0] == 1 and k != 1:
            out = np.repeat(out, k, axis=0)
        return out

    return run


def _eval(ctx: _Ctx, t: Term, env: Mapping[str, np.ndarray], k: int) -> Any:
    return _Vectorise(ctx).visit(t, env, k)


class _Vectorise(TermVisitor):
    """The value of a term at k darts per node variable of *env*, as arrays (``(k, w)``
    rows, a float, or a :class:`_MS` (sums, counts) for a multiset); :class:`Unsupported`
    for what has no vectorised form.  Every constructor has its case."""

    def __init__(self, ctx: _Ctx) -> None:
        self.ctx = ctx

    def visit_label_of(self, t: LabelOf, env: Mapping[str, np.ndarray], k: int) -> Any:
        ctx = self.ctx
        d = _chain(ctx, env, t.node)
        data, mask = ctx.column(t.embedding)
        if not mask[d].all():
            raise Unsupported("an unlabelled dart is read")
        return data[:, d].T

    def visit_collect(self, t: Collect, env: Mapping[str, np.ndarray], k: int) -> Any:
        ctx = self.ctx
        d = _chain(ctx, env, t.node)
        data, mask = ctx.column(t.embedding)
        if not mask[: ctx.M.high_water][ctx.M.darts()].all():
            raise Unsupported("a partial column is collected")
        outer = tuple(sorted(t.orbit.dims))
        sums, counts = _collect_table(ctx, t.embedding, outer, _LabelReader(data))
        ido = ctx.ids(outer)
        return _MS(sums[ido[d]], counts[ido[d]])

    def visit_gather(self, t: Gather, env: Mapping[str, np.ndarray], k: int) -> Any:
        ctx = self.ctx
        d = _chain(ctx, env, t.node)
        outer = tuple(sorted(t.orbit.dims))
        inner = tuple(i for i in outer if i in set(t.classes.dims))
        ido = ctx.ids(outer)
        idi = ctx.ids(inner)
        M = ctx.M
        live = M.darts().astype(np.int64)
        reps = live[idi[live] == live]
        sub = dict(env)
        sub[t.var] = reps
        # free variables other than the bound one are not supported in templates
        if any(isinstance(s, NodeVar) and s.name != t.var for s in t.template.subterms()):
            raise Unsupported("a gather template with free node variables")
        vals = self.visit(t.template, sub, len(reps))
        if isinstance(vals, _MS):
            raise Unsupported("a gather of multisets")
        if not isinstance(vals, np.ndarray):
            vals = np.full((len(reps), 1), float(vals))
        owner = ido[reps]
        size = M.high_water
        sums = np.zeros((size, vals.shape[1]), dtype=np.float64)
        np.add.at(sums, owner, vals)
        counts = np.bincount(owner, minlength=size).astype(np.float64)
        return _MS(sums[ido[d]], counts[ido[d]])

    def visit_const(self, t: Const, env: Mapping[str, np.ndarray], k: int) -> Any:
        try:
            return float(t.value)
        except (TypeError, ValueError):
            return _as_array(t.value)

    def visit_param(self, t: Param, env: Mapping[str, np.ndarray], k: int) -> Any:
        v = self.ctx.params.get(t.name)
        if v is None:
            raise Unsupported(f"parameter {t.name} has no value")
        if isinstance(v, (int, float)) or hasattr(v, "numerator"):
            return float(v)
        return _as_array(v)

    def visit_app(self, t: App, env: Mapping[str, np.ndarray], k: int) -> Any:
        if not t.args:
            return _as_array(self.ctx.algebra.apply(t.name, ()))
        args = [self.visit(a, env, k) for a in t.args]
        return _apply(t.name, args)

    def visit_node_var(self, t: Term, env: Mapping[str, np.ndarray], k: int) -> Any:
        raise Unsupported("a node term as a value")

    visit_neighbour = visit_node_var

    def visit_var(self, t: Term, env: Mapping[str, np.ndarray], k: int) -> Any:
        raise Unsupported("a data variable")


class _LabelReader:
    """Values of a column at given darts (hashable by identity for the cache)."""

    def __init__(self, data: np.ndarray):
        self.data = data

    def __call__(self, darts: np.ndarray) -> np.ndarray:
        return self.data[:, darts].T


def _is_arr(x: Any) -> bool:
    return isinstance(x, np.ndarray)


def _apply(name: str, args: list[Any]) -> Any:
    if name == "+" and len(args) == 2:
        a, b = args
        if _is_arr(a) and _is_arr(b):
            return a + b
        if not _is_arr(a) and not _is_arr(b) and not isinstance(a, _MS) and not isinstance(b, _MS):
            return a + b
    if name == "-":
        if len(args) == 1 and not isinstance(args[0], _MS):
            return -args[0]
        a, b = args
        same = _is_arr(a) == _is_arr(b)
        if same and not isinstance(a, _MS) and not isinstance(b, _MS):
            return a - b
    if name == "*" and len(args) == 2:
        a, b = args
        if _is_arr(a) and not _is_arr(b) and not isinstance(b, _MS):
            return a * _scalar(b)
        if _is_arr(b) and not _is_arr(a) and not isinstance(a, _MS):
            return b * _scalar(a)
        if not _is_arr(a) and not _is_arr(b) and not isinstance(a, _MS) and not isinstance(b, _MS):
            return a * b
    if name == "/" and len(args) == 2:
        a, b = args
        if not _is_arr(b) and not isinstance(b, _MS) and not isinstance(a, _MS):
            return a / _scalar(b) if _is_arr(a) else a / b
    if name == "vec" and all(_is_arr(a) for a in args):
        return args[1] - args[0]
    if name in ("center", "mix") and all(_is_arr(a) for a in args):
        return (args[0] + args[1]) / 2
    if name == "bary" and isinstance(args[0], _MS):
        ms = args[0]
        return ms.sums / ms.counts[:, None]
    if name == "sum" and isinstance(args[0], _MS):
        return args[0].sums
    if (
        name == "cc_vertex"
        and _is_arr(args[0])
        and isinstance(args[1], _MS)
        and isinstance(args[2], _MS)
    ):
        S, F, E = args
        kk = E.counts[:, None]
        Q = F.sums / F.counts[:, None]
        R = E.sums / kk
        return S + ((Q - S) + (R - S) * 2) / kk
    if name == "loop_vertex" and _is_arr(args[0]) and isinstance(args[1], _MS):
        S, N = args
        kk = N.counts
        beta = np.where(kk == 3, 3 / 16, 3 / (8 * np.maximum(kk, 1)))[:, None]
        return S + (N.sums - kk[:, None] * S) * beta
    raise Unsupported(f"no vectorised {name}")
