"""Node terms compiled into closures over the fast store (Def 8 semantics, SPEC §11).

A term of a rule scheme is compiled once per rule into up to three evaluators, all
reading the map *before* the transformation (Def 9) and all giving the value that
:func:`gmaprewrite.schemes.terms.evaluate_node_term` gives on the literal map:

- **object** (always available): node variables are read from the match (a list of
  darts in the rule's node order), ``v.αi`` from the α rows, ``v.π`` with
  ``GMap.label``, ``π⟨o′⟩(v)`` with ``GMap.collect`` (one value per π-class of the
  orbit graph, exactly :func:`gmaprewrite.gmap.quotient.collect`), functions with
  ``Algebra.apply`` — the literal evaluator, minus the literal graph;
- **raw** (per match, fast): when every value the term reads comes from a ``float64``
  column and every function's implementation in the scheme's algebra has a rows kernel
  (:meth:`~gmaprewrite.data.algebra.Algebra.rows_kernel`: the paper's ``+ - * /``,
  ``vec``, ``center``, ``bary``, ``mix``, ``sprF``, ``norm``, ``dot``, ``sum``, the
  modeller's ``center`` …), the term is evaluated on plain Python floats and tuples by
  those kernels.  Each kernel is defined beside its implementation and performs the
  *same floating-point operations in the same order* (e.g. the paper's
  ``center(p, q) = p + (q − p)/2``, ``bary`` sums the canonically sorted multiset from
  0), so the results are bit-identical (``tests/data/test_kernels.py``); exact operands
  (ints, Fractions from parameters or constants) meet a float exactly as Python's mixed
  arithmetic does;
- **vector** (a batch of matches): the raw kernels on numpy arrays, one column per
  match, with the same operation order (numpy float64 arithmetic is IEEE, as Python's).

Each mode is a :class:`~gmaprewrite.data.terms.TermVisitor` (``_ObjectCompiler``,
``_RawCompiler``, ``_VectorCompiler``) run once per term at compile time: the closures
it builds do no dispatch per application.

Values in raw form: a ``float`` for ``real``, a tuple of floats for points, vectors
and colours.  :func:`to_value` turns them into the paper's values.

Examples
--------
>>> from gmaprewrite.schemes.library import load_library
>>> from gmaprewrite.gmap.build import polygon
>>> rule = load_library()["translate_vertex"]
>>> M = polygon(4)
>>> t = rule.term("R", "a", "pos")
>>> c = TermCompiler(rule, M)
>>> ev = c.compile(t)
>>> ev.raw is not None, ev.vector is not None
(True, True)
>>> from gmaprewrite.data import Vector
>>> ev.object(Reader(M), [0], {"v": Vector(1, 0)})
Point(2.0, 0.0)
>>> ev.raw(Reader(M), [0], {"v": Vector(1, 0)})
(2.0, 0.0)
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from fractions import Fraction
from typing import Any

import numpy as np

from ..data.multiset import Multiset
from ..data.paper import STOCK_KERNELS, Color, Point, Vector
from ..data.terms import App, Const, Term, TermVisitor, Var
from ..errors import DataError, EmbeddingError, EvaluationError, GmapRewriteError, Violation
from ..gmap.classes import class_values
from ..gmap.store import GMap
from ..schemes.terms import MAP_CASES, Collect, LabelOf, Neighbour, NodeVar, Param, check_term

__all__ = ["CompiledTerm", "Reader", "TermCompiler", "raw_of", "to_value"]

POINT_SORTS = {"point2D": 2, "point3D": 3}
VECTOR_SORTS = {"vector2D": 2, "vector3D": 3}
FLOAT_CODECS = {
    "point2D": "point2D/float",
    "point3D": "point3D/float",
    "vector2D": "vector2D/float",
    "vector3D": "vector3D/float",
    "color": "color/float",
    "real": "real/float",
}


def to_value(sort: str, raw: Any) -> Any:
    """The paper's value for a raw float form of sort *sort*.

    Examples
    --------
    >>> to_value("point2D", (1.0, 2.0)), to_value("real", 0.5)
    (Point(1.0, 2.0), 0.5)
    """
    if sort in POINT_SORTS:
        return Point(*raw)
    if sort in VECTOR_SORTS:
        return Vector(*raw)
    if sort == "color":
        return Color(*raw)
    return raw


def raw_of(value: Any) -> Any:
    """The raw form (components as they are) of a paper value; ``None`` if not one.

    Examples
    --------
    >>> raw_of(Point(1, 2)), raw_of(Fraction(1, 2)), raw_of("x") is None
    ((1, 2), Fraction(1, 2), True)
    """
    if isinstance(value, (Point, Vector)):
        return value.coords
    if isinstance(value, Color):
        return (value.r, value.g, value.b)
    if isinstance(value, (int, float, Fraction)) and not isinstance(value, bool):
        return value
    return None


class Reader:
    """Fast read access to a store for the compiled closures (α rows and float columns
    as memoryviews); rebuilt by the engine when the store's arrays are replaced.

    Examples
    --------
    >>> from gmaprewrite.gmap.build import polygon
    >>> M = polygon(3)
    >>> R = Reader(M)
    >>> R.valid(), R.A[0][0], R.storage_signature()
    (True, 1, (('pos', True),))
    >>> _ = M.add_darts(100)                # the arrays grow: the views are stale
    >>> R.valid()
    False
    """

    __slots__ = ("A", "M", "alive", "cols", "gen", "layout", "num", "raw")

    def __init__(self, M: GMap) -> None:
        self.M = M
        V = M.lowlevel()
        self.layout = V.layout
        self.gen = self.layout[0]
        self.A = [memoryview(V.alpha[i]) for i in range(M.n + 1)]
        self.alive = memoryview(V.alive)
        self.raw: dict[str, tuple[memoryview, tuple[memoryview, ...]] | None] = {}
        self.num: dict[str, tuple[memoryview, Any]] = {}
        """Every column: (mask view, tuple of row views) when numeric, (mask view, the
        object array) otherwise."""
        self.cols = V.columns
        for name, c in self.cols.items():
            if c.codec is not None:
                views = (
                    memoryview(c.mask),
                    tuple(memoryview(c.data[k]) for k in range(c.codec.width)),
                )
                self.num[name] = views
                self.raw[name] = views if c.codec.name == FLOAT_CODECS.get(c.emb.sort) else None
            else:
                self.num[name] = (memoryview(c.mask), c.data)
                self.raw[name] = None

    def valid(self) -> bool:
        """Whether the views still point into the store's arrays (they are replaced when
        the store grows or a column switches storage): the store's layout generation
        (:attr:`~gmaprewrite.gmap.transaction.StoreView.layout`) has not moved, O(1)."""
        return self.layout[0] == self.gen

    def storage_signature(self) -> tuple:
        return tuple((n, self.raw[n] is not None) for n in self.cols)


def _unlabelled(term: Term, sub: Term, d: int, emb: str, M: GMap) -> EvaluationError:
    nm = M.name(d)
    return EvaluationError(
        f"in {term}: {sub} reads the {emb} label of dart {nm!r}, which has none (⊥); "
        f"label the {emb}-orbit of {nm!r} or read another node",
        [Violation("Def 8", f"dart {nm!r} is unlabelled for {emb}", (nm,))],
    )


def _kernel_failed(term: Term, sub: Term, name: str, exc: Exception) -> EvaluationError:
    """The error of a float kernel (raw or numpy) that raised *exc* on the subterm *sub*."""
    return EvaluationError(f"in {term}, at {sub}: {name} failed: {type(exc).__name__}: {exc}")


#: The functions whose raw argument is a collect (a list of rows in canonical order).
_MULTISET_KERNELS = frozenset({"bary", "sum"})


# -- vector kernels (numpy, one column per match) ---------------------------------------------
def _v_add(a, b):
    return a + b


def _v_sub(a, b=None):
    return -a if b is None else a - b


def _v_mul(a, b):
    return a * b


def _v_div(a, b):
    if np.any(np.asarray(b) == 0):
        raise ZeroDivisionError("division by zero")
    return a / b


def _v_vec(p, q):
    return q - p


def _v_center(p, q):
    return p + (q - p) / 2


def _v_midpoint(p, q):
    return (p + q) / 2


def _v_mix(a, b):
    out = (a + b) / 2
    if np.any((out < 0) | (out > 1)):
        raise DataError("mix: a component lies outside [0, 1]")
    return out


def _v_dot(a, b):
    total = 0
    for k in range(a.shape[0]):
        total = total + a[k] * b[k]
    return total


def _v_norm(a):
    return np.sqrt(_v_dot(a, a))


def _v_sprF(pa, ma, pb, mb, k, l0):
    d = pb - pa
    length = _v_norm(d)
    if np.any(length == 0):
        raise ValueError("sprF: the particles coincide; the spring direction is undefined")
    scale = k * (length - l0) / length
    return d * scale


def _v_bary_fixed(vals: list[np.ndarray]):
    """bary of a multiset given as c arrays of shape (w, k): sorted per column, summed
    from 0 in that order, divided by c."""
    c = len(vals)
    stack = np.stack(vals)  # (c, w, k)
    w = stack.shape[1]
    keys = tuple(stack[:, j, :] for j in reversed(range(w)))
    order = np.lexsort(keys, axis=0)  # (c, k)
    srt = np.take_along_axis(stack, order[:, None, :], axis=0)
    total = np.zeros(stack.shape[1:], dtype=np.float64)
    for r in range(c):
        total = total + srt[r]
    return total / c


#: The stock rows kernels' names (their numpy versions in _VEC, inline ones in fast.py).
_KERNEL_NAMES = {k: name for name, k in STOCK_KERNELS.items()}

_VEC = {
    "+": _v_add,
    "-": _v_sub,
    "*": _v_mul,
    "/": _v_div,
    "vec": _v_vec,
    "center": _v_center,
    "midpoint": _v_midpoint,
    "mix": _v_mix,
    "sprF": _v_sprF,
    "norm": _v_norm,
    "dot": _v_dot,
}


@dataclass
class CompiledTerm:
    """The evaluators of one term (see the module docstring).

    ``object(reader, m, params)`` → value; ``raw(reader, m, params)`` → raw value or
    ``None`` (not available); ``vector(reader, M_arr, params)`` → array or ``None``,
    where ``M_arr`` has one row per match and one column per rule node.

    Examples
    --------
    >>> from gmaprewrite.gmap.build import grid_quads
    >>> from gmaprewrite.schemes.parser import parse_term
    >>> from gmaprewrite.schemes.library import load_library
    >>> M, rule = grid_quads(2, 1), load_library()["triangulate_bary_4"]
    >>> ct = TermCompiler(rule, M).compile(parse_term("bary(pos<0 1>(d0))"))
    >>> ct.sort, ct.raw(Reader(M), list(range(8)), {}), ct.object(Reader(M), list(range(8)), {})
    ('point2D', (0.5, 0.5), Point(0.5, 0.5))
    """

    term: Term
    sort: str
    object: Callable[[Reader, Sequence[int], Mapping[str, Any]], Any]
    raw: Callable[[Reader, Sequence[int], Mapping[str, Any]], Any] | None
    vector: Callable[[GMap, np.ndarray, Mapping[str, Any]], Any] | None
    reads: tuple[tuple[int, tuple[int, ...], str], ...]
    """(node index, α path, embedding) of every ``v.π`` read (for batch footprints)."""
    collects: tuple[Collect, ...]
    vkind: str = ""
    """``"F"``: the vector form reads the map; ``"X"``: a constant or parameter value."""


class _NotRaw(Exception):
    pass


class TermCompiler:
    """Compiles the terms of one rule scheme for one map's storage.

    Parameters
    ----------
    scheme
        The (completed) rule scheme: its signature, embeddings, dimension, node order.
    M
        The map the rule will run on (decides which columns are float64).
    node_index
        ``{node name: index}`` of the rule's L nodes (default: L's node order).

    Examples
    --------
    >>> import numpy as np
    >>> from gmaprewrite.data import Vector
    >>> from gmaprewrite.gmap.build import grid_quads
    >>> from gmaprewrite.schemes.library import load_library
    >>> M, rule = grid_quads(2, 1), load_library()["translate_vertex"]
    >>> c = TermCompiler(rule, M)
    >>> ev = c.compile(rule.term("R", "a", "pos"))
    >>> xs, ys = ev.vector(M, np.array([[0], [2]]), {"v": Vector(1, 0)})    # two matches
    >>> c.sort(ev.term), xs.tolist(), ys.tolist()
    ('point2D', [1.0, 2.0], [0.0, 0.0])
    """

    def __init__(self, scheme, M: GMap, node_index: Mapping[str, int] | None = None) -> None:
        self.scheme = scheme
        self.M = M
        self.algebra = scheme.algebra
        self.index = (
            dict(node_index)
            if node_index is not None
            else {str(v): k for k, v in enumerate(scheme.L.nodes)}
        )
        self.embs = {e.name: e for e in scheme.embeddings}
        self.float_cols = {
            name
            for name, c in M.lowlevel().columns.items()
            if c.codec is not None and c.codec.name == FLOAT_CODECS.get(c.emb.sort)
        }
        self._sorts: dict[Term, str] = {}
        self.L = scheme.L
        self._closed_cache: dict[tuple, Any] = {}

    # -- static information ------------------------------------------------------------------
    def sort(self, t: Term) -> str:
        s = self._sorts.get(t)
        if s is None:
            s = str(
                check_term(
                    t,
                    signature=self.algebra.signature,
                    embeddings=self.embs,
                    dimension=self.scheme.dimension,
                    nodes=self.index,
                    params=self.scheme.params,
                )
            )
            self._sorts[t] = s
        return s

    def _paper_impl(self, t: App) -> bool:
        return self.kernel(t) == t.name

    def kernel(self, t: App) -> str | None:
        """The name of the float kernel the vectorised path (``_VEC``) and the generated
        appliers (:mod:`.fast`) use for *t*'s function in this algebra: the name of its
        rows kernel among :data:`~gmaprewrite.data.paper.STOCK_KERNELS` (the paper's
        ``"center"`` is p + (q − p)/2, the modeller's exactly commutative ``center`` has
        the kernel ``"midpoint"``, (p + q)/2), else ``None`` (a user's implementation)."""
        return _KERNEL_NAMES.get(self.rows_kernel(t))

    def rows_kernel(self, t: App) -> Callable[..., Any] | None:
        """The rows kernel of the profile of *t* in the scheme's algebra, or ``None``."""
        try:
            arg_sorts = tuple(self.sort(a) for a in t.args)
        except GmapRewriteError:
            return None
        return self.algebra.rows_kernel(t.name, arg_sorts)

    def _node_path(self, node: Term) -> tuple[int, tuple[int, ...]]:
        if isinstance(node, NodeVar):
            return self.index[node.name], ()
        assert isinstance(node, Neighbour)
        root = node.root()
        return self.index[root.name], node.path()

    def closed_collect(self, c: Collect) -> list[list[int]] | None:
        """For ``π⟨o′⟩(u)`` with u a node variable whose L⟨o′⟩-class is closed (every
        node has all its o′-arcs in L), the π-classes inside it as lists of node
        indices (first node first): the collect then reads only matched darts."""
        if not isinstance(c.node, NodeVar):
            return None
        key = (c.embedding, c.orbit, c.node.name)
        if key in self._closed_cache:
            return self._closed_cache[key]
        L = self.L
        o = set(c.orbit.dims)
        inner = o & set(self.embs[c.embedding].orbit.dims)
        start = c.node.name
        nodes = [n for n in L.nodes if str(n) == start]
        res: list[list[int]] | None = None
        if nodes:
            seen = [nodes[0]]
            k = 0
            ok = True
            while k < len(seen):
                x = seen[k]
                k += 1
                labs = {}
                for e in L.out_arcs(x):
                    i = L.arc_label(e)
                    if i in o:
                        labs[i] = L.target(e)
                if set(labs) != o:
                    ok = False
                    break
                for y in labs.values():
                    if y not in seen:
                        seen.append(y)
            if ok:
                member = set(seen)
                done: set = set()
                classes = []
                order = [v for v in L.nodes if v in member]
                for v in order:
                    if v in done:
                        continue
                    cls = [v]
                    done.add(v)
                    j = 0
                    while j < len(cls):
                        x = cls[j]
                        j += 1
                        for e in L.out_arcs(x):
                            if L.arc_label(e) in inner:
                                y = L.target(e)
                                if y not in done:
                                    done.add(y)
                                    cls.append(y)
                    classes.append([self.index[str(x)] for x in cls])
                res = classes
        self._closed_cache[key] = res
        return res

    # -- compilation ----------------------------------------------------------------------------
    def compile(self, term: Term) -> CompiledTerm:
        reads: list[tuple[int, tuple[int, ...], str]] = []
        collects: list[Collect] = []
        for sub in term.subterms():
            if isinstance(sub, LabelOf):
                k, path = self._node_path(sub.node)
                reads.append((k, path, sub.embedding))
            elif isinstance(sub, Collect):
                collects.append(sub)
        obj = self._object(term, term)
        try:
            raw = self._raw(term, term)
            if raw[0] != "F":
                raw_fn = None
            else:
                raw_fn = raw[1]
        except _NotRaw:
            raw_fn = None
        vec = None
        vkind = ""
        try:
            vkind, vec = self._vector(term, term)
        except _NotRaw:
            vec = None
        return CompiledTerm(
            term, self.sort(term), obj, raw_fn, vec, tuple(reads), tuple(collects), vkind
        )

    # object mode: the literal evaluator on the store
    def _node_fn(self, node: Term) -> Callable[[Reader, Sequence[int]], int]:
        k, path = self._node_path(node)
        if not path:
            return lambda R, m: m[k]
        if len(path) == 1:
            (i,) = path

            def step1(R, m):
                return R.A[i][m[k]]

            return step1

        def steps(R, m):
            d = m[k]
            A = R.A
            for i in path:
                d = A[i][d]
            return d

        return steps

    def _object(self, term: Term, t: Term) -> Callable:
        """The object evaluator of *t* (a subterm of *term*, which errors name)."""
        return _ObjectCompiler(self, term).visit(t)

    def _raw(self, term: Term, t: Term) -> tuple[str, Callable]:
        """('F', fn) for a float-valued raw evaluator, ('X', fn) for an exact/object one,
        ('N', fn) for a node term; :class:`_NotRaw` when *t* has no raw form."""
        return _RawCompiler(self, term).visit(t)

    def _raw_collect(self, term: Term, t: Collect) -> Callable:
        emb = t.embedding
        classes = self.closed_collect(t)
        M = self.M
        w = M.lowlevel().columns[emb].codec.width
        scalar = self.embs[emb].sort == "real"
        if classes is not None:

            def closed(R, m, P):
                mask, rows = R.raw[emb]
                out = []
                for cls in classes:
                    for k in cls:
                        d = m[k]
                        if mask[d]:
                            out.append(rows[0][d] if scalar else tuple(r[d] for r in rows))
                            break
                    else:
                        raise EmbeddingError(
                            f"cannot collect {t}: the {emb}-class of dart "
                            f"{R.M.name(m[cls[0]])!r} inside it has no {emb} label "
                            "(Def 8 needs a total embedding)"
                        )
                out.sort()  # the multiset's canonical order
                return out

            return closed
        nf = self._node_fn(t.node)
        outer = tuple(t.orbit.dims)
        inner = tuple(i for i in outer if i in self.embs[emb].orbit.dims)
        del w

        def walk(R, m, P):
            d0 = nf(R, m)
            A = R.A
            rows_o = [A[i] for i in outer]
            rows_i = [A[i] for i in inner]
            darts = [d0]
            seen = {d0}
            k = 0
            while k < len(darts):
                x = darts[k]
                k += 1
                for r in rows_o:
                    y = r[x]
                    if y >= 0 and y not in seen:
                        seen.add(y)
                        darts.append(y)
            mask, rows = R.raw[emb]

            def clash(y: int, val: Any, v: Any) -> None:
                raise EmbeddingError(
                    f"the {emb} class of dart {R.M.name(y)!r} inside "
                    f"{t.orbit}({R.M.name(d0)!r}) carries two values: the "
                    "quotient does not exist (Def 6)"
                )

            if scalar:
                r0 = rows[0]
                read = r0.__getitem__
            else:

                def read(y: int) -> tuple[Any, ...]:
                    return tuple(r[y] for r in rows)

            out = []
            for x, val in class_values(darts, rows_i, mask, read, clash):
                if val is None:
                    raise EmbeddingError(
                        f"cannot collect {t}: the {emb}-orbit of {R.M.name(x)!r} inside it "
                        f"has no {emb} label (Def 8 needs a total embedding)"
                    )
                out.append(val)
            out.sort()  # the multiset's canonical order
            return out

        return walk

    # vector mode ------------------------------------------------------------------------------
    def _vnode(self, node: Term) -> Callable[[GMap, np.ndarray], np.ndarray]:
        k, path = self._node_path(node)

        def f(M, D):
            d = D[:, k]
            for i in path:
                d = np.take(M.lowlevel().alpha[i], d)
            return d

        return f

    def _vector(self, term: Term, t: Term) -> tuple[str, Callable]:
        return _VectorCompiler(self, term).visit(t)


class _Compile(TermVisitor):
    """A compile-time traversal of one term for a :class:`TermCompiler` (the closures
    it returns do no dispatch per application); errors name *term*."""

    cases = MAP_CASES
    abstract = True

    def __init__(self, comp: TermCompiler, term: Term) -> None:
        self.comp = comp
        self.term = term


class _ObjectCompiler(_Compile):
    """Object mode: the literal evaluator (Def 8) on the store."""

    def visit_label_of(self, t: LabelOf) -> Callable:
        term = self.term
        nf = self.comp._node_fn(t.node)
        emb = t.embedding

        def label(R, m, P):
            d = nf(R, m)
            col = R.cols[emb]
            if not col.mask[d]:
                raise _unlabelled(term, t, d, emb, R.M)
            return col.get(d)

        return label

    def visit_collect(self, t: Collect) -> Callable:
        nf = self.comp._node_fn(t.node)
        emb, orbit = t.embedding, t.orbit

        def collect(R, m, P):
            return R.M.collect(nf(R, m), orbit, emb)

        return collect

    def visit_node_var(self, t: NodeVar | Neighbour) -> Callable:
        nf = self.comp._node_fn(t)
        return lambda R, m, P: nf(R, m)

    visit_neighbour = visit_node_var

    def visit_param(self, t: Param) -> Callable:
        term = self.term
        name = t.name

        def param(R, m, P):
            try:
                return P[name]
            except KeyError:
                raise EvaluationError(
                    f"in {term}: parameter ${name} has no value; pass params="
                    f"{{{name!r}: ...}} when applying the rule"
                ) from None

        return param

    def visit_const(self, t: Const) -> Callable:
        v = t.value
        return lambda R, m, P: v

    def visit_var(self, t: Var) -> Callable:
        term = self.term

        def var(R, m, P):
            raise EvaluationError(f"in {term}: variable {t.name} : {t.sort} has no value")

        return var

    def visit_app(self, t: App) -> Callable:
        term = self.term
        algebra = self.comp.algebra
        args = [self.visit(a) for a in t.args]
        name = t.name

        def app(R, m, P):
            vals = tuple(f(R, m, P) for f in args)
            try:
                return algebra.apply(name, vals)
            except EvaluationError as exc:
                raise EvaluationError(f"in {term}, at {t}: {exc.message}") from exc

        return app

    def visit_other(self, t: Term) -> Callable:
        raise EvaluationError(f"in {self.term}: {type(t).__name__} is not a term of Ω_Map (Def 7)")


class _RawCompiler(_Compile):
    """Raw mode: ('F', fn) float-valued on the store's float rows, by the algebra's rows
    kernels (:meth:`~gmaprewrite.data.algebra.Algebra.rows_kernel`); ('X', fn) an
    exact value in raw form; ('N', fn) a node term; :class:`_NotRaw` otherwise."""

    def visit_label_of(self, t: LabelOf) -> tuple[str, Callable]:
        comp, term = self.comp, self.term
        if t.embedding not in comp.float_cols:
            return "X", _as_raw(comp._object(term, t))
        nf = comp._node_fn(t.node)
        emb = t.embedding
        w = comp.M.lowlevel().columns[emb].codec.width
        sort = comp.embs[emb].sort
        scalar = sort == "real"

        if scalar:

            def rlabel1(R, m, P):
                d = nf(R, m)
                mask, rows = R.raw[emb]
                if not mask[d]:
                    raise _unlabelled(term, t, d, emb, R.M)
                return rows[0][d]

            return "F", rlabel1
        if w == 2:

            def rlabel2(R, m, P):
                d = nf(R, m)
                mask, rows = R.raw[emb]
                if not mask[d]:
                    raise _unlabelled(term, t, d, emb, R.M)
                return (rows[0][d], rows[1][d])

            return "F", rlabel2

        if w == 3:

            def rlabel3(R, m, P):
                d = nf(R, m)
                mask, (r0, r1, r2) = R.raw[emb]
                if not mask[d]:
                    raise _unlabelled(term, t, d, emb, R.M)
                return (r0[d], r1[d], r2[d])

            return "F", rlabel3

        def rlabel(R, m, P):
            d = nf(R, m)
            mask, rows = R.raw[emb]
            if not mask[d]:
                raise _unlabelled(term, t, d, emb, R.M)
            return tuple(r[d] for r in rows)

        return "F", rlabel

    def visit_collect(self, t: Collect) -> tuple[str, Callable]:
        comp, term = self.comp, self.term
        if t.embedding not in comp.float_cols:
            return "X", _as_raw(comp._object(term, t))
        return "F", comp._raw_collect(term, t)

    def visit_node_var(self, t: NodeVar | Neighbour) -> tuple[str, Callable]:
        return "N", self.comp._object(self.term, t)

    visit_neighbour = visit_node_var

    def visit_param(self, t: Param | Var) -> tuple[str, Callable]:
        f = self.comp._object(self.term, t)

        def exact(R, m, P):
            v = f(R, m, P)
            r = raw_of(v)
            if r is None:
                raise _NotRawValue(v)
            return r

        return "X", exact

    visit_var = visit_param

    def visit_const(self, t: Const) -> tuple[str, Callable]:
        r = raw_of(t.value)
        if r is None:
            raise _NotRaw
        return "X", lambda R, m, P: r

    def visit_app(self, t: App) -> tuple[str, Callable]:
        comp, term = self.comp, self.term
        parts = [self.visit(a) for a in t.args]
        kinds = [p[0] for p in parts]
        if "N" in kinds:
            raise _NotRaw
        kern = comp.rows_kernel(t) if "F" in kinds else None
        if kern is None:
            if "F" in kinds:
                raise _NotRaw
            obj = comp._object(term, t)

            def exact_app(R, m, P):
                r = raw_of(obj(R, m, P))
                if r is None:
                    raise _NotRawValue(None)
                return r

            return "X", exact_app
        fns = [p[1] for p in parts]
        name = t.name
        if any(isinstance(a, Collect) for a in t.args) and name not in _MULTISET_KERNELS:
            raise _NotRaw  # a raw collect is a list of rows for bary and sum only
        if name in _MULTISET_KERNELS and not isinstance(t.args[0], Collect):
            raise _NotRaw

        def app(R, m, P):
            vals = [f(R, m, P) for f in fns]
            try:
                return kern(*vals)
            except GmapRewriteError:
                raise
            except Exception as exc:
                raise _kernel_failed(term, t, name, exc) from exc

        if len(fns) == 2:
            f0, f1 = fns

            def app2(R, m, P):
                a = f0(R, m, P)
                b = f1(R, m, P)
                try:
                    return kern(a, b)
                except GmapRewriteError:
                    raise
                except Exception as exc:
                    raise _kernel_failed(term, t, name, exc) from exc

            return "F", app2
        return "F", app

    def visit_other(self, t: Term) -> tuple[str, Callable]:
        raise _NotRaw


class _VectorCompiler(_Compile):
    """Vector mode: the raw kernels on numpy arrays, one column per match."""

    def visit_label_of(self, t: LabelOf) -> tuple[str, Callable]:
        comp, term = self.comp, self.term
        if t.embedding not in comp.float_cols:
            raise _NotRaw
        nf = comp._vnode(t.node)
        emb = t.embedding
        scalar = comp.embs[emb].sort == "real"

        def vlabel(M, D, P):
            d = nf(M, D)
            col = M.lowlevel().columns[emb]
            if not col.mask.take(d).all():
                raise EvaluationError(f"in {term}: {t} reads an unlabelled dart (⊥)")
            vals = col.data.take(d, axis=1)  # (faster than a [:, d] gather)
            return vals[0] if scalar else vals

        return "F", vlabel

    def visit_collect(self, t: Collect) -> tuple[str, Callable]:
        raise _NotRaw

    def visit_node_var(self, t: Term) -> tuple[str, Callable]:
        raise _NotRaw  # node terms are no values; variables have none

    visit_neighbour = visit_var = visit_node_var

    def visit_param(self, t: Param | Const) -> tuple[str, Callable]:
        return "X", _vector_constant(self.term, t, self.comp._object(self.term, t))

    visit_const = visit_param

    def visit_app(self, t: App) -> tuple[str, Callable]:
        comp, term = self.comp, self.term
        if t.name in ("bary",) and len(t.args) == 1 and isinstance(t.args[0], Collect):
            c = t.args[0]
            classes = comp.closed_collect(c)
            if classes is None or c.embedding not in comp.float_cols or not comp._paper_impl(t):
                raise _NotRaw
            emb = c.embedding
            if comp.embs[emb].sort == "real":
                raise _NotRaw

            def vbary(M, D, P):
                col = M.lowlevel().columns[emb]
                vals = []
                for cls in classes:
                    d = D[:, cls[0]]
                    if not np.all(np.take(col.mask, d)):
                        raise EvaluationError(f"in {term}: {c} reads an unlabelled dart")
                    vals.append(np.take(col.data, d, axis=1))
                return _v_bary_fixed(vals)

            return "F", vbary
        parts = [self.visit(a) for a in t.args]
        kinds = [p[0] for p in parts]
        if "F" not in kinds:
            obj = comp._object(term, t)
            if any(isinstance(s, (LabelOf, Collect, NodeVar, Neighbour)) for s in t.subterms()):
                raise _NotRaw
            return "X", _vector_constant(term, t, obj)
        kname = comp.kernel(t)
        if kname not in _VEC:
            raise _NotRaw
        kern = _VEC[kname]
        fns = [p[1] for p in parts]

        def vapp(M, D, P):
            # (numpy's floating-point warnings are silenced once by the caller, the
            # vectorised batch, around all its evaluations: an errstate here costs
            # ~2.7 µs per term and batch)
            vals = [f(M, D, P) for f in fns]
            try:
                return kern(*vals)
            except GmapRewriteError:
                raise
            except Exception as exc:
                raise _kernel_failed(term, t, t.name, exc) from exc

        return "F", vapp

    def visit_other(self, t: Term) -> tuple[str, Callable]:
        raise _NotRaw


def _vector_constant(term: Term, sub: Term, f: Callable) -> Callable:
    """The vector mode of *sub*, a subterm of *term* that reads no dart: its object
    evaluator *f*'s value as a float, or a point/vector as a (w, 1) float column (one value
    for every match)."""

    def constant(M, D, P):
        r = raw_of(f(None, None, P))
        if r is None:
            raise EvaluationError(f"in {term}: {sub} is not a numeric value")
        if isinstance(r, tuple):
            return np.array([float(x) for x in r], dtype=np.float64)[:, None]
        return float(r)

    return constant


def _as_raw(f: Callable) -> Callable:
    """Wrap an object evaluator so that it returns the raw form (multisets: a list)."""

    def g(R, m, P):
        v = f(R, m, P)
        if isinstance(v, Multiset):
            out = [raw_of(x) for x in v]
            if any(x is None for x in out):
                raise _NotRawValue(v)
            return out
        r = raw_of(v)
        if r is None:
            raise _NotRawValue(v)
        return r

    return g


class _NotRawValue(Exception):
    """A value met at run time has no raw form (the caller falls back to object mode)."""

    def __init__(self, value: Any) -> None:
        super().__init__(repr(value))
        self.value = value
