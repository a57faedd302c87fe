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

Results agree with the per-class evaluation bit for bit: a multiset is folded from 0 in
its canonical order (:class:`~gmaprewrite.data.multiset.Multiset` iterates sorted; here
the elements are sorted per multiset before a sequential accumulation), and every
function does the per-class version's operations in its order — so the result does not
depend on the dart numbering.  A NaN among collected values has no canonical place:
:class:`Unsupported`.  ``tests/test_all_paths.py`` compares the two bit for bit.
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
    """A batch of multisets of vectors as (sums (k, w), counts (k,)), and the elements:
    rows (n, w) sorted canonically per multiset, multiset i's at ``rows[starts[i]:][:counts[i]]``
    (for the functions that fold something else than the elements, as ``loop_vertex``)."""

    __slots__ = ("counts", "rows", "starts", "sums")

    def __init__(self, sums: np.ndarray, counts: np.ndarray, rows: np.ndarray, starts: np.ndarray):
        self.sums = sums
        self.counts = counts
        self.rows = rows
        self.starts = starts

    def elements(self) -> tuple[np.ndarray, np.ndarray]:
        """``(which, rows)``: every element of every multiset, multiset by multiset in
        canonical order, and the multiset (0..k-1) each belongs to."""
        n = self.counts.astype(np.int64)
        which = np.repeat(np.arange(len(n)), n)
        first = np.cumsum(n) - n
        at = self.starts[which] + (np.arange(int(n.sum())) - first[which])
        return which, self.rows[at]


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
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(sums, counts, sorted rows, starts) per outer orbit id over the ⟨outer ∩ e⟩-classes
    (:func:`_canonical_sums`)."""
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
    hit = _canonical_sums(ido[reps], values(reps), M.high_water)
    ctx.cache[key] = hit
    return hit


def _canonical_sums(
    owner: np.ndarray, vals: np.ndarray, size: int
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Per owner id, the sum of its rows of *vals* taken from 0 in the multiset's
    canonical order and their count; the rows sorted by (owner, canonical order) and
    where each owner's start in them.

    A :class:`~gmaprewrite.data.multiset.Multiset` of points, vectors, colours or
    numbers iterates its elements sorted (lexicographically on the coordinates, ties
    together), and the per-class evaluation folds it from 0 in that order; so the rows
    are sorted by (owner, coordinate 0, coordinate 1, …) and accumulated sequentially
    (``np.add.at`` adds in index order): the same additions in the same order, bit for
    bit, whatever the dart numbering.  Equal elements (0.0 and -0.0 among them) are
    adjacent in both orders, and a sum from +0 never is -0, so which of two equal zeros
    a multiset keeps does not matter.  NaN has no place in that order (Python's sort
    leaves it where the traversal put it): :class:`Unsupported`, and the engine
    evaluates per class.

    Examples
    --------
    >>> owner = np.array([1, 0, 1, 1])
    >>> vals = np.array([[0.3, 0.0], [5.0, 1.0], [0.1, 2.0], [0.2, 1.0]])
    >>> sums, counts, rows, starts = _canonical_sums(owner, vals, 2)
    >>> sums[1].tolist() == [0.1 + 0.2 + 0.3, 3.0], counts.tolist()
    (True, [1.0, 3.0])
    >>> rows[:, 0].tolist(), starts.tolist()
    ([5.0, 0.1, 0.2, 0.3], [0, 1])
    >>> _canonical_sums(owner, np.where(vals == 5.0, np.nan, vals), 2)
    Traceback (most recent call last):
    ...
    gmaprewrite.orbitrules.vector.Unsupported: a collected value is NaN: the multiset has no canonical order
    """
    if np.isnan(vals).any():
        raise Unsupported("a collected value is NaN: the multiset has no canonical order")
    w = vals.shape[1]
    n = np.bincount(owner, minlength=size)
    if len(n) and n.max() > 2:
        order = np.lexsort((*(vals[:, j] for j in reversed(range(w))), owner))
    else:  # (0 + a) + b = (0 + b) + a exactly: grouping by owner is enough
        order = np.argsort(owner, kind="stable")
    rows = vals[order]
    sums = np.zeros((size, w), dtype=np.float64)
    np.add.at(sums, owner[order], rows)
    return sums, n.astype(np.float64), rows, np.cumsum(n) - n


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
        sums, counts, rows, starts = _collect_table(ctx, t.embedding, outer, _LabelReader(data))
        g = ctx.ids(outer)[d]
        return _MS(sums[g], counts[g], rows, starts[g])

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
        sums, counts, rows, starts = _canonical_sums(ido[reps], vals, M.high_water)
        g = ido[d]
        return _MS(sums[g], counts[g], rows, starts[g])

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
        # Σ (q − S) over the neighbours q in canonical order, then S + Σ·β (the
        # per-class loop_vertex's very operations)
        S, N = args
        kk = N.counts
        beta = np.where(kk == 3, 3 / 16, 3 / (8 * np.maximum(kk, 1)))[:, None]
        S = np.broadcast_to(S, (len(kk), S.shape[1]))
        which, q = N.elements()
        total = np.zeros(S.shape, dtype=np.float64)
        np.add.at(total, which, q - S[which])
        return S + total * beta
    raise Unsupported(f"no vectorised {name}")
