"""Straight-line appliers generated once per bound rule: the fast path of one application.

:meth:`Engine.apply <gmaprewrite.engine.core.Engine.apply>` interprets a plan in two
phases (:meth:`~gmaprewrite.engine.core.Engine.prepare`, then
:meth:`~gmaprewrite.engine.core.Engine.commit`): loops over the walk, the evaluators, the
classes, journal snapshots built by generic helpers.  For a rule whose every value is a
raw float (the paper's small rules on float columns) this module generates, once per
bound rule, Python source doing the same work *unrolled*: the walk as assignments, the
close and injectivity checks as comparisons, the raw terms inlined component-wise (the
same floating-point operations in the same order as the kernels of :mod:`.terms`, so the
values are bit-identical; other raw terms call their compiled closure), m*, non-overlap
(Lemma 2), the result orbits, and the journalled writes of ``commit`` (undone to the
same bytes; compact entries: the static writes' preserved darts in one ``rawf`` entry,
the walked orbits of an embedding in one ``rawc`` entry).

The applier ``fast(hooks, params, entries)`` returns the
:class:`~gmaprewrite.engine.core.Application`, or ``None`` *before writing anything*
whenever anything is not the plain case — a failed check, an evaluation error, a value
that is not a finite float, too little capacity — and the engine then runs the generic
path, which reports the precise error (or handles the case) exactly as before.  So
failures keep the map bit-identical, and the generic path stays the reference: the
tests compare the two bit for bit (``tests/engine/test_fast.py``), and both with the
literal instantiation.

Not generated (the generic path runs): safe plans, engines without the non-overlap
check unless every class of the rule is walked anyway (then the applier skips the
check and its walks compare the values meeting in a result orbit, as the generic path
does without it), rules that always fail the dangling condition, rules writing or checking an
embedding stored as objects or exact numbers, terms without a raw evaluator.

Examples
--------
>>> from gmaprewrite.data import Vector
>>> from gmaprewrite.gmap.build import polygon
>>> from gmaprewrite.schemes.library import load_library
>>> from gmaprewrite.engine import Engine
>>> eng = Engine(polygon(4))
>>> b = eng.bind(load_library()["fold_edge"])
>>> b.fast is not None
True
>>> eng.apply(load_library()["fold_edge"], 0, {"w": Vector(0, 1)}).created
[8, 9]
>>> b.fast([0], {}, []) is None                  # no $w: the generic path reports it
True
"""

from __future__ import annotations

import re
from collections.abc import Callable
from operator import itemgetter
from typing import Any

from ..data.paper import Point, Vector
from ..data.terms import App, Const, Term, TermVisitor
from ..schemes.terms import MAP_CASES, Collect, LabelOf, Neighbour, NodeVar, Param
from .terms import POINT_SORTS, VECTOR_SORTS, raw_of

__all__ = ["build_fast"]

_NO = -1

_ALIAS = re.compile(r"(d\d+) = (m\d+)$")
_MASK_TEST = re.compile(r"if not (?:nm|mk)\d+\[(\w+)\]:$")


def _width(sort: str) -> int:
    """Components of a raw value of *sort* (0: a scalar; −1: not a raw float sort)."""
    if sort == "real":
        return 0
    if sort in POINT_SORTS:
        return POINT_SORTS[sort]
    if sort in VECTOR_SORTS:
        return VECTOR_SORTS[sort]
    if sort == "color":
        return 3
    return -1


def _meets2(Ai, Aj, d: int, other: tuple | set) -> bool:
    """Whether the ⟨i j⟩-orbit of d (two involutions) holds a dart of *other* (the walk
    unrolled by two: no swapping of the rows)."""
    x = d
    while True:
        y = Ai[x]
        if y == x:
            break
        if y == d:
            return False
        if y in other:
            return True
        x = Aj[y]
        if x == y:
            break
        if x == d:
            return False
        if x in other:
            return True
    x = d
    while True:
        y = Aj[x]
        if y == x:
            return False
        if y in other:
            return True
        x = Ai[y]
        if x == y:
            return False
        if x in other:
            return True


def _meets_own(A, dims: tuple[int, ...], starts: tuple, own: dict) -> bool:
    """Whether two classes lie in one ⟨dims⟩-orbit: *starts* holds one dart per class,
    *own* maps every dart of every class to its class.  The orbits are walked once each
    (their union, the last class's excepted: an earlier walk would have met it), not
    once per class against the others' darts."""
    rows = [A[i] for i in dims]
    seen: set[int] = set()
    last = len(starts) - 1
    for ci, d in enumerate(starts):
        if d in seen:  # an earlier class's orbit holds it
            return True
        if ci == last:
            return False
        seen.add(d)
        out = [d]
        for x in out:
            for r in rows:
                y = r[x]
                if y not in seen:
                    o = own.get(y)
                    if o is not None and o != ci:
                        return True
                    seen.add(y)
                    out.append(y)
    return False


def _walk2(Ai, Aj, d: int):
    """The darts of the ⟨i j⟩-orbit of d after d (a path or a cycle of two involutions),
    both ways from d, lazily."""
    x = d
    a, b = Ai, Aj
    while True:
        y = a[x]
        if y == x:
            break
        if y == d:
            return
        yield y
        x = y
        a, b = b, a
    x = d
    a, b = Aj, Ai
    while True:
        y = a[x]
        if y == x:
            return
        yield y
        x = y
        a, b = b, a


def _walk(A, d: int, dims: tuple[int, ...]):
    """The darts of the ⟨dims⟩-orbit of d after d, breadth first, lazily."""
    out = [d]
    seen = {d}
    rows = [A[i] for i in dims]
    for x in out:
        for r in rows:
            y = r[x]
            if y not in seen and y >= 0:
                seen.add(y)
                out.append(y)
                yield y


def _meet_pair(wa, mine: tuple, wb, other: tuple) -> bool:
    """Whether two orbits, walked in lockstep by *wa* (from a dart of *mine*) and *wb*
    (from a dart of *other*), are one: a walk reaches the other's darts.  Orbits are
    equal or disjoint, so the first walk to end without meeting proves them apart:
    O(the smaller orbit, or the distance between the two) instead of O(the orbit of
    the first), which is what keeps a growing face cheap (``apply_all(remove_edge)``)."""
    for x in wa:
        if x in other:
            return True
        y = next(wb, None)
        if y is None:
            return False
        if y in mine:
            return True
    return False


def _meets2_pair(Ai, Aj, d: int, mine: tuple, e: int, other: tuple) -> bool:
    """:func:`_meet_pair` on ⟨i j⟩-orbits; an orbit of d of at most 32 darts (the common
    case: a face, an edge, a vertex) is walked directly."""
    x = d
    a, b = Ai, Aj
    n = 0
    while n < 32:
        y = a[x]
        if y == x:
            break
        if y == d:
            return False
        if y in other:
            return True
        x = y
        a, b = b, a
        n += 1
    else:
        return _meet_pair(_walk2(Ai, Aj, d), mine, _walk2(Ai, Aj, e), other)
    x = d
    a, b = Aj, Ai
    while n < 32:
        y = a[x]
        if y == x:
            return False
        if y in other:
            return True
        x = y
        a, b = b, a
        n += 1
    return _meet_pair(_walk2(Ai, Aj, d), mine, _walk2(Ai, Aj, e), other)


def _meets_pair(A, dims: tuple[int, ...], d: int, mine: tuple, e: int, other: tuple) -> bool:
    """:func:`_meet_pair` on ⟨dims⟩-orbits."""
    return _meet_pair(_walk(A, d, dims), mine, _walk(A, e, dims), other)


def _gather(ds: list[int]) -> Callable[[Any], tuple]:
    """``seq ↦ tuple(seq[d] for d in ds)`` in one C call (``itemgetter``; a 1-tuple for
    one dart too): the generated appliers journal a walked orbit's old values with it."""
    if len(ds) == 1:
        d = ds[0]
        return lambda seq: (seq[d],)
    return itemgetter(*ds)


class _NoInline(Exception):
    pass


class _InlineDart(TermVisitor):
    """The source of the dart of a node term (``m3``, ``A1[A0[m0]]``)."""

    cases = frozenset({"node_var", "neighbour"})

    def __init__(self, g: _Gen) -> None:
        self.g = g

    def visit_node_var(self, t: NodeVar) -> str:
        return f"m{self.g.plan.index[t.name]}"

    def visit_neighbour(self, t: Neighbour) -> str:
        root = t.root()
        d = f"m{self.g.plan.index[root.name]}"
        for i in t.path():
            d = f"A{i}[{d}]"
        return d

    def visit_other(self, t: Term) -> str:
        raise _NoInline


class _Inline(TermVisitor):
    """Inline source of a raw term of width *w* (*n* components) at indent *ind*: the
    component locals; :class:`_NoInline` for what the generated code does not inline
    (the applier then calls the term's compiled raw closure, or declines)."""

    cases = MAP_CASES

    def __init__(self, g: _Gen) -> None:
        self.g = g

    def visit_label_of(self, t: LabelOf, w: int, n: int, ind: int) -> list[str]:
        g = self.g
        k = g.emb(t.embedding)
        d = g.tmp("d")
        g.emit(f"{d} = {g.node(t.node)}", ind)
        g.emit(f"if not mk{k}[{d}]:", ind)
        g.emit("return None", ind + 1)
        out = [g.tmp("x") for _ in range(n)]
        for c, x in enumerate(out):
            g.emit(f"{x} = rw{k}_{c}[{d}]", ind)
        g.floats.update(out)  # read from a float64 view
        return out

    def visit_param(self, t: Param, w: int, n: int, ind: int) -> list[str]:
        return self.g.param(t, w, n, ind)

    def visit_const(self, t: Const, w: int, n: int, ind: int) -> list[str]:
        r = raw_of(t.value)
        if r is None or (type(r) is tuple) != (w > 0) or (w and len(r) != w):
            raise _NoInline
        out = [self.g.const(x) for x in (r if w else (r,))]
        self.g.floats.update(k for k, x in zip(out, r if w else (r,)) if type(x) is float)
        return out

    def visit_app(self, t: App, w: int, n: int, ind: int) -> list[str]:
        return self.g.app(t, w, ind)

    def visit_collect(self, t: Term, w: int, n: int, ind: int) -> list[str]:
        raise _NoInline  # a collect is inlined under bary only (_Gen.bary)

    def visit_node_var(self, t: Term, w: int, n: int, ind: int) -> list[str]:
        raise _NoInline  # node terms are no values; data variables have none

    visit_neighbour = visit_var = visit_node_var

    def visit_other(self, t: Term, w: int, n: int, ind: int) -> list[str]:
        raise _NoInline  # constructors beyond Ω_Map (gathers: unfolded before)


class _Gen:
    """Source of one applier (see the module docstring)."""

    def __init__(self, b: Any, M: Any) -> None:
        self.b = b
        self.plan = b.plan
        self.M = M
        self.lines: list[str] = []
        self.ns: dict[str, Any] = {}
        self.k = 0
        self.cache: dict[Term, tuple[int, list[str]]] = {}
        self.emb_ix: dict[str, int] = {}
        self.float_cols = b.raw_cols
        self.sorts: dict[Term, str] = {}
        self.floats: set[str] = set()
        """Locals that are Python floats whatever the map and parameters: read from a
        float64 view, a float constant, or float arithmetic (``+ - * /``, ``sum``) of
        such locals only (a numpy scalar or an int parameter would change the type)."""

    # -- helpers -------------------------------------------------------------------------------
    def tmp(self, p: str = "t") -> str:
        self.k += 1
        return f"{p}{self.k}"

    def const(self, v: Any) -> str:
        name = self.tmp("K")
        self.ns[name] = v
        return name

    def emb(self, name: str) -> int:
        """Index of a raw float column (views mk{k}, rw{k}_{c} are bound by the factory)."""
        if name not in self.float_cols:
            raise _NoInline
        k = self.emb_ix.get(name)
        if k is None:
            k = self.emb_ix[name] = len(self.emb_ix)
        return k

    def emit(self, line: str, ind: int = 2) -> None:
        self.lines.append("    " * ind + line)

    def D(self, r: int) -> str:
        nl = self.plan.n_left
        return f"m{r}" if r < nl else f"c{r - nl}"

    def V(self, r: int) -> str:
        """D[r] on the virtual result (placeholders −2, −3, … for created darts)."""
        nl = self.plan.n_left
        return f"m{r}" if r < nl else str(-2 - (r - nl))

    def sort(self, t: Term) -> str:
        return self.comp.sort(t)

    # -- terms ------------------------------------------------------------------------------------
    def param(self, t: Param, w: int, n: int, ind: int) -> list[str]:
        """Inline read of parameter *t* (a tuple of *w* components, or a scalar)."""
        g = self
        r = g.tmp("p")
        g.emit(f"{r} = P[{t.name!r}]", ind)
        g.emit(
            f"{r} = {r}.coords if type({r}) is _Vector or type({r}) is _Point else _raw_of({r})",
            ind,
        )
        if w == 0:
            g.emit(f"if {r} is None or type({r}) is tuple:", ind)
            g.emit("return None", ind + 1)
            return [r]
        g.emit(f"if type({r}) is not tuple or len({r}) != {w}:", ind)
        g.emit("return None", ind + 1)
        out = [g.tmp("x") for _ in range(n)]
        g.emit(f"{', '.join(out)}, = {r}", ind)
        return out

    def node(self, t: Term) -> str:
        return _InlineDart(self).visit(t)

    def term(self, t: Term, ind: int) -> tuple[int, list[str]]:
        """Inline code for raw term *t*: (width, component locals); raises _NoInline."""
        hit = self.cache.get(t)
        if hit is not None:
            return hit
        w = _width(self.sort(t))
        if w < 0:
            raise _NoInline
        out = _Inline(self).visit(t, w, max(w, 1), ind)
        res = (w, out)
        self.cache[t] = res
        return res

    def reads_float(self, t: Term) -> bool:
        return any(
            isinstance(s, (LabelOf, Collect)) and s.embedding in self.float_cols
            for s in t.subterms()
        )

    def bary(self, t: App, w: int, ind: int) -> list[str]:
        """``bary(π⟨o′⟩(u))`` over a closed L-class: the first labelled dart of each
        π-class, sorted, summed by ``sum(…, 0)`` in that order, divided by their number
        (the kernel's operations)."""
        c = t.args[0]
        if not isinstance(c, Collect) or not w or not self.comp._paper_impl(t):
            raise _NoInline
        classes = self.comp.closed_collect(c)
        if not classes or _width(self.embs_sort(c.embedding)) != w:
            raise _NoInline
        e = self.emb(c.embedding)
        names = {k: nm for nm, k in self.plan.index.items()}
        pts = []
        certain = True  # the points' components are floats (else read from float64 views)
        for cls in classes:
            q = self.tmp("q")
            # the class's first dart read already (``u.π`` inlined above: labelled, or
            # the applier declined there): its values, no second read
            hit = self.cache.get(LabelOf(NodeVar(names[cls[0]]), c.embedding))
            if hit is not None and hit[0] == w:
                self.emit(f"{q} = ({', '.join(hit[1])},)", ind)
                pts.append(q)
                certain = certain and all(x in self.floats for x in hit[1])
                continue
            for z, k in enumerate(cls):
                self.emit(f"{'el' if z else ''}if mk{e}[m{k}]:", ind)
                comps = ", ".join(f"rw{e}_{cc}[m{k}]" for cc in range(w))
                self.emit(f"{q} = ({comps},)", ind + 1)
            self.emit("else:", ind)
            self.emit("return None", ind + 1)
            pts.append(q)
        srt = [self.tmp("q") for _ in pts]
        self.emit(f"{', '.join(srt)}, = sorted([{', '.join(pts)}])", ind)
        out = [self.tmp("x") for _ in range(w)]
        for cc, x in enumerate(out):
            items = ", ".join(f"{q}[{cc}]" for q in srt)
            # sum() as the kernel (Python ≥ 3.12 sums floats compensated)
            self.emit(f"{x} = sum(({items},), 0) / {len(srt)}", ind)
        if certain:
            self.floats.update(out)
        return out

    def embs_sort(self, emb: str) -> str:
        return self.b.sorts[emb]

    def app(self, t: App, w: int, ind: int) -> list[str]:
        if t.name == "bary" and len(t.args) == 1:
            return self.bary(t, w, ind)
        name = self.comp.kernel(t)  # the float kernel of the algebra's implementation
        if name not in ("+", "-", "*", "/", "vec", "center", "midpoint", "mix"):
            raise _NoInline
        if not self.reads_float(t):
            raise _NoInline  # exact or object arithmetic: not the raw kernels
        args = []
        for a in t.args:
            if isinstance(a, App) and not self.reads_float(a):
                raise _NoInline
            args.append(self.term(a, ind))
        n = max(w, 1)
        out = [self.tmp("x") for _ in range(n)]
        if name in ("+", "-") and len(args) == 2:
            (wa, a), (wb, b) = args
            if wa != wb or wa != w:
                raise _NoInline
            for x, p, q in zip(out, a, b):
                self.emit(f"{x} = {p} {name} {q}", ind)
        elif name == "-" and len(args) == 1:
            (wa, a) = args[0]
            if wa != w:
                raise _NoInline
            for x, p in zip(out, a):
                self.emit(f"{x} = -{p}", ind)
        elif name == "*" and len(args) == 2:
            (wa, a), (wb, b) = args
            if wa and not wb and wa == w:  # tuple(x * b for x in a)
                for x, p in zip(out, a):
                    self.emit(f"{x} = {p} * {b[0]}", ind)
            elif wb and not wa and wb == w:  # tuple(x * a for x in b)
                for x, q in zip(out, b):
                    self.emit(f"{x} = {q} * {a[0]}", ind)
            elif not wa and not wb and not w:
                self.emit(f"{out[0]} = {a[0]} * {b[0]}", ind)
            else:
                raise _NoInline
        elif name == "/" and len(args) == 2:
            (wa, a), (wb, b) = args
            if wb or wa != w:
                raise _NoInline
            self.emit(f"if {b[0]} == 0:", ind)
            self.emit("return None", ind + 1)
            for x, p in zip(out, a):
                self.emit(f"{x} = {p} / {b[0]}", ind)
        elif name in ("vec", "center", "midpoint", "mix") and len(args) == 2:
            (wa, a), (wb, b) = args
            if not wa or wa != wb or wa != w:
                raise _NoInline
            for x, p, q in zip(out, a, b):
                if name == "vec":
                    self.emit(f"{x} = {q} - {p}", ind)
                elif name == "center":
                    self.emit(f"{x} = {p} + ({q} - {p}) / 2", ind)
                else:  # mix, midpoint
                    self.emit(f"{x} = ({p} + {q}) / 2", ind)
            if name == "mix":
                self.emit(f"if not ({' and '.join(f'0 <= {x} <= 1' for x in out)}):", ind)
                self.emit("return None", ind + 1)
        else:
            raise _NoInline
        if all(x in self.floats for _w, comps in args for x in comps):
            self.floats.update(out)  # float arithmetic of floats
        return out

    def closure_term(self, j: int, ind: int) -> tuple[int, list[str]]:
        """Term j through its compiled raw closure (unpacked by sort)."""
        t = self.plan.terms[j]
        raw = self.b.cterms[j].raw
        w = _width(self.sort(t))
        if raw is None or w < 0:
            raise _NoInline
        f = self.const(raw)
        r = self.tmp("v")
        self.emit(f"{r} = {f}(R, m, P)", ind)
        if w == 0:
            self.emit(f"if type({r}) is tuple:", ind)
            self.emit("return None", ind + 1)
            out = [r]
        else:
            self.emit(f"if type({r}) is not tuple or len({r}) != {w}:", ind)
            self.emit("return None", ind + 1)
            out = [self.tmp("x") for _ in range(w)]
            self.emit(f"{', '.join(out)}, = {r}", ind)
        res = (w, out)
        self.cache[t] = res
        return res

    def orbit_inline(self, o: str, dims: tuple[int, ...], s: str, ov: set[int], ind: int):
        """``o`` = the ⟨dims⟩-orbit of *s* (on the virtual result for the dimensions in
        *ov*: overlay dicts ``ov{i}`` first, −1 is "no arc"), ``o + "s"`` its set: the
        walk of :meth:`Engine._orbit <gmaprewrite.engine.core.Engine._orbit>` written
        out, in the same order."""
        E = self.emit
        plain = [i for i in dims if i not in ov]
        if len(dims) > 2 and len(plain) >= 2:
            self.orbit_pieces(o, dims, plain[:2], s, ov, ind)
            return
        E(f"{o} = [{s}]", ind)
        E(f"{o}s = {{{s}}}", ind)
        E(f"for x in {o}:", ind)
        for i in dims:
            if i in ov:
                E(f"y = ov{i}.get(x)", ind + 1)
                E("if y is None:", ind + 1)
                E(f"y = A{i}[x]", ind + 2)
                E(f"if y != -1 and y not in {o}s:", ind + 1)
            else:
                E(f"y = A{i}[x]", ind + 1)
                E(f"if y not in {o}s:", ind + 1)
            E(f"{o}s.add(y)", ind + 2)
            E(f"{o}.append(y)", ind + 2)

    def orbit_pieces(
        self, o: str, dims: tuple[int, ...], pair: list[int], s: str, ov: set[int], ind: int
    ) -> None:
        """:meth:`orbit_inline` for three or more dimensions, two of which (*pair*) are
        not relinked: the orbit is a union of ⟨pair⟩-orbits (paths or cycles of two
        involutions of the map, walked both ways like :func:`~.core._orbit2`, no visited
        set) joined by the other dimensions' arcs, followed as each dart is reached and
        looked up in the set ``o + "s"`` of the earlier pieces only (a piece's own darts
        are skipped when their start comes up).  The same darts as the walk of
        :meth:`Engine._orbit <gmaprewrite.engine.core.Engine._orbit>`, in another order
        (only the set matters: it is written and journalled dart by dart); a 12-dart
        vertex orbit of a 3-map: 1.45 µs against 1.71 breadth first."""
        E = self.emit
        i0, i1 = pair
        jumps = [i for i in dims if i not in pair]

        def jump(d: str, k: int) -> None:
            # the other arcs of dart d: a new piece's start
            for i in jumps:
                if i in ov:
                    E(f"w = ov{i}[{d}] if {d} in ov{i} else A{i}[{d}]", k)
                    E(f"if w != {d} and w != -1 and w not in {o}s:", k)
                else:
                    E(f"w = A{i}[{d}]", k)
                    E(f"if w != {d} and w not in {o}s:", k)
                E("st.append(w)", k + 1)

        E(f"{o} = []", ind)
        E(f"{o}s = set()", ind)
        E(f"st = [{s}]", ind)
        E("for z in st:", ind)
        k = ind + 1
        E(f"if z in {o}s:", k)
        E("continue", k + 1)
        E("c = [z]", k)
        jump("z", k)
        E("x = z", k)
        E("cyc = False", k)
        E("while True:", k)
        for i in (i0, i1):
            E(f"y = A{i}[x]", k + 1)
            E("if y == x:", k + 1)
            E("break", k + 2)
            E("if y == z:", k + 1)
            E("cyc = True", k + 2)
            E("break", k + 2)
            E("c.append(y)", k + 1)
            E("x = y", k + 1)
            jump("x", k + 1)
        E("if not cyc:", k)
        E("x = z", k + 1)
        E("while True:", k + 1)
        for i in (i1, i0):
            E(f"y = A{i}[x]", k + 2)
            E("if y == x:", k + 2)
            E("break", k + 3)
            E("c.append(y)", k + 2)
            E("x = y", k + 2)
            jump("x", k + 2)
        E(f"{o}s.update(c)", k)
        E(f"{o} += c", k)

    def orbit2(self, o: str, dims: tuple[int, ...], s: str, ov: set[int] | None, ind: int):
        """``o = _orbit2(...)`` (or ``_orbit2_ov`` on the virtual result) inlined: the
        orbit of two involutions walked both ways from *s*, in the same order."""
        E = self.emit
        i0, i1 = dims

        def step(i: int, k: int) -> None:
            if ov is not None and i in ov:
                E(f"y = ov{i}.get(x)", k)
                E("if y is None:", k)
                E(f"y = A{i}[x]", k + 1)
            else:
                E(f"y = A{i}[x]", k)

        stop = "y == x or y == -1" if ov is not None else "y == x"
        E(f"{o} = [{s}]", ind)
        E(f"x = {s}", ind)
        E("cyc = False", ind)
        E("while True:", ind)
        for i in (i0, i1):
            step(i, ind + 1)
            E(f"if {stop}:", ind + 1)
            E("break", ind + 2)
            E(f"if y == {s}:", ind + 1)
            E("cyc = True", ind + 2)
            E("break", ind + 2)
            E(f"{o}.append(y)", ind + 1)
            E("x = y", ind + 1)
        E("if not cyc:", ind)
        E(f"x = {s}", ind + 1)
        E("while True:", ind + 1)
        for i in (i1, i0):
            step(i, ind + 2)
            E(f"if {stop}:", ind + 2)
            E("break", ind + 3)
            E(f"{o}.append(y)", ind + 2)
            E("x = y", ind + 2)

    def _implied_liveness(self, hook_lines: dict[int, int]) -> None:
        """Drop the liveness test of a hook whose label the evaluation tests: a slot that
        is not a live dart carries no label (the store keeps it so: deleting clears the
        labels, ``set_labels``/``set_values`` refuse such slots, fresh slots are
        pristine), so that test fails for it, before any write — one array fewer read
        per application.  Only tests at the evaluation's top level count (run
        unconditionally unless an earlier one declines)."""
        top = " " * 12  # inside ``try:`` of ``fast``
        alias: dict[str, str] = {}
        tested: set[str] = set()
        for line in self.lines[min(hook_lines.values(), default=0) :]:
            if not line.startswith(top) or line[12] == " ":
                continue
            m = _ALIAS.match(line[12:])
            if m:
                alias[m.group(1)] = m.group(2)
                continue
            m = _MASK_TEST.match(line[12:])
            if m:
                tested.add(alias.get(m.group(1), m.group(1)))
        for k, at in hook_lines.items():
            if f"m{k}" in tested:
                self.lines[at] = self.lines[at].replace(f" and alive[m{k}])", ")")

    def emit_pattern_walk(self) -> None:
        """The match's darts read from the hooks along L's spanning arcs (``plan.walk``),
        then L's other arcs checked (``plan.closes``: a missing one declines before any
        write) — the same lines in the Python tier and in the compiled tier's kernel."""
        E = self.emit
        for s, i, t in self.plan.walk:
            E(f"m{t} = A{i}[m{s}]")
        for s, i, t in self.plan.closes:
            E(f"if A{i}[m{s}] != m{t}:")
            E("return None", 3)

    # -- the applier ----------------------------------------------------------------------------------
    def build(self) -> str:
        from .terms import TermCompiler

        b, plan = self.b, self.plan
        self.comp = TermCompiler(plan.scheme, self.M, plan.index)
        nl, n = plan.n_left, plan.n
        E = self.emit
        cols = [name for name, _raw in b.signature]
        col_ix = {name: k for k, name in enumerate(cols)}

        E("def fast(hl, P, E):", 1)
        E("size = V.size")
        hook_lines = {}
        for k in range(len(plan.hooks)):
            E(f"m{k} = hl[{k}]")
            hook_lines[k] = len(self.lines)
            E(f"if not (0 <= m{k} < size and alive[m{k}]):")
            E("return None", 3)
        self.emit_pattern_walk()
        if nl == 2:
            E("if m0 == m1:")
            E("return None", 3)
        elif nl > 2:
            E(f"if len({{{', '.join(f'm{k}' for k in range(nl))}}}) != {nl}:")
            E("return None", 3)
        for p in b.params:
            E(f"if {p!r} not in P:")
            E("return None", 3)
        E(f"m = [{', '.join(f'm{k}' for k in range(nl))}]")

        # evaluation (Def 9): every term, in the generic order
        used = {j for _k, _e, j in plan.mstar}
        for c in plan.classes:
            if c.mode != "none":
                used.update(j for _r, j in c.labelled)
        needed: set[int] = set()
        E("try:")
        E("pass", 3)  # a rule without terms
        for j, (raw, _obj) in enumerate(b.evals):
            t = plan.terms[j]
            if raw is None:
                if j in used or not (isinstance(t, LabelOf) and isinstance(t.node, NodeVar)):
                    raise _NoInline  # an object-valued term
                d = f"m{plan.index[t.node.name]}"
                E(f"if not nm{col_ix[t.embedding]}[{d}]:", 3)
                E("return None", 4)
                continue
            needed.add(j)
            try:
                mark = len(self.lines)
                snap = (dict(self.cache), dict(self.ns), dict(self.emb_ix))
                self.term(t, 3)
            except _NoInline:
                del self.lines[mark:]
                self.cache, self.ns, self.emb_ix = snap
                self.closure_term(j, 3)
        E("except Exception:")
        E("return None", 3)
        self._implied_liveness(hook_lines)
        vals = {j: self.cache[plan.terms[j]] for j in needed}
        # a value to write must be finite (x - x != 0 exactly for NaN and ±inf): else
        # decline, and the generic path raises the precise error (issue 20 item 4)
        written = {j for c in plan.classes for _r, j in c.labelled}
        comps = [x for j in sorted(written & needed) for x in vals[j][1]]
        finite = set(comps)  # (x == x below is implied for these)
        if len(comps) > 2 and all(x in self.floats for x in comps):
            # floats: their sum is finite when each is (a NaN or an infinity propagates;
            # an overflow to ±inf only declines: the generic path then decides)
            E(f"fin = {' + '.join(comps)}")
            E("if fin - fin != 0:")
            E("return None", 3)
        elif comps:
            E(f"if {' or '.join(f'{x} - {x} != 0' for x in comps)}:")
            E("return None", 3)

        # m* (Def 12)
        for k, emb, j in plan.mstar:
            if j not in vals:
                raise _NoInline
            e = self.emb(emb)
            w, comps = vals[j]
            if w != _width(b.sorts[emb]):
                raise _NoInline
            conds = [f"mk{e}[m{k}]"] + [f"rw{e}_{c}[m{k}] == {x}" for c, x in enumerate(comps)]
            E(f"if not ({' and '.join(conds)}):")
            E("return None", 3)

        # non-overlap (Lemma 2); without it (an engine not checking it) every class is
        # walked and the walks compare the values meeting in one result orbit (Def 11)
        for dims, classes, _embs in plan.overlap if b.overlap else ():
            if len(classes) == 2:  # both orbits walked in lockstep
                c1, c2 = classes
                t1 = f"({', '.join(f'm{k}' for k in c1)},)"
                t2 = f"({', '.join(f'm{k}' for k in c2)},)"
                if len(dims) == 2:
                    E(f"if _meets2_pair(A{dims[0]}, A{dims[1]}, m{c1[0]}, {t1}, m{c2[0]}, {t2}):")
                else:
                    E(f"if _meets_pair(A, {dims!r}, m{c1[0]}, {t1}, m{c2[0]}, {t2}):")
                E("return None", 3)
                continue
            if len(dims) == 2:
                # orbits are equal or disjoint: class ci is tested against the later ones
                # only (an earlier class's walk already tested the pair)
                for ci, cl in enumerate(classes[:-1]):
                    other = [f"m{k}" for cj, c2 in enumerate(classes) if cj > ci for k in c2]
                    # a set from three darts on (each step of the walk tests one)
                    tup = f"{{{', '.join(other)}}}" if len(other) > 2 else f"({', '.join(other)},)"
                    E(f"if _meets2(A{dims[0]}, A{dims[1]}, m{cl[0]}, {tup}):")
                    E("return None", 3)
                continue
            own = ", ".join(f"m{k}: {ci}" for ci, cl in enumerate(classes) for k in cl)
            starts = ", ".join(f"m{cl[0]}" for cl in classes)
            E(f"if _meets_own(A, {dims!r}, ({starts},), {{{own}}}):")
            E("return None", 3)

        # capacity: the generic path grows the arrays
        k_add, n_del = plan.n_added, len(plan.deleted)
        if k_add:
            E(f"fresh = {k_add} - len(V.free) - {n_del}")
            E("if fresh > 0 and size + fresh > CAP:")
            E("return None", 3)

        # the virtual result and the result orbits of the relabelled classes
        ov_needed = bool(plan.relinks) and b.walks
        if ov_needed:
            per: dict[int, list[str]] = {}
            for i, r, t in plan.relinks:
                per.setdefault(i, []).append(f"{self.V(r)}: {self.V(t) if t >= 0 else _NO}")
            for i in range(n + 1):
                E(f"ov{i} = {{{', '.join(per.get(i, []))}}}")
            ov_dims = set(per)
        else:
            ov_dims = set()
        writes: list[tuple] = []  # (emb index, kind, class, term id, orbit local)
        for emb, classes in b.active:
            e = self.emb(emb)
            ew = _width(b.sorts[emb])
            first_walk: list[tuple[str, int]] = []  # (orbit local, term id) of earlier walks
            for ci, c in enumerate(classes):
                j = c.term
                if j not in vals or vals[j][0] != ew:
                    raise _NoInline
                if not c.uniform:
                    for _r, j2 in c.labelled:
                        if j2 != j:
                            if j2 not in vals:
                                raise _NoInline
                            a = ", ".join(vals[j][1])
                            bb = ", ".join(vals[j2][1])
                            E(f"if ({a},) != ({bb},):")
                            E("return None", 3)
                if c.mode == "new":
                    writes.append((e, "static", [self.D(r) for r in c.added], [], j, None))
                    continue
                if c.closed:
                    darts = [self.D(r) for r in c.nodes]
                    olds = [self.D(r) for r in c.nodes if r < nl]
                    writes.append((e, "static", darts, olds, j, None))
                    continue
                start = self.V(c.nodes[0])
                o = self.tmp("o")
                if first_walk:
                    # an earlier walk of this embedding may already hold the orbit (then
                    # the values must agree, Def 11)
                    E(f"{o} = None")
                    E(f"{o}s = ()")
                    for q, (ol, j0) in enumerate(first_walk):
                        E(f"{'el' if q else ''}if {start} in {ol}s:")
                        if j0 != j:
                            a = ", ".join(vals[j0][1])
                            bb = ", ".join(vals[j][1])
                            E(f"if ({a},) != ({bb},):", 3)
                            E("return None", 4)
                        else:
                            E("pass", 3)
                    E("else:")
                    ind = 3
                else:
                    ind = 2
                if len(c.dims) == 2:
                    self.orbit2(o, c.dims, start, ov_dims if ov_needed else None, ind)
                    if ci < len(classes) - 1:  # (a later class of the embedding may meet it)
                        E(f"{o}s = set({o})", ind)
                else:
                    self.orbit_inline(o, c.dims, start, ov_dims if ov_needed else set(), ind)
                first_walk.append((o, j))
                writes.append((e, "walk", None, None, j, o))
        # values written must be floats a float64 column stores exactly
        checked: set[int] = set()
        for _e, _kind, _d, _o, j, _ol in writes:
            if j in checked:
                continue
            checked.add(j)
            conds = " and ".join(
                f"type({x}) is float" + ("" if x in finite else f" and {x} == {x}")
                for x in vals[j][1]
                if x not in self.floats or x not in finite
            )
            if conds:  # (nothing to test: floats already tested finite)
                E(f"if not ({conds}):")
                E("return None", 3)

        # -- commit: the generic commit, unrolled (the same undo) -------------------------------
        A_all = [f"A{i}" for i in range(n + 1)]
        ncols = len(cols)
        if n_del:
            E(f"dl = sorted([{', '.join(f'm{k}' for k in plan.deleted)}])")
            E("V.release_slots(dl, E)")
        else:
            E("dl = []")
        cs = [f"c{t}" for t in range(k_add)]
        if k_add:
            # free slots first, like GMap.add_darts; the capacity was checked above
            E(f"created = V.take_slots({k_add}, E)")
            E(f"{', '.join(cs)}, = created")
        else:
            E("created = []")
        # relinks (preserved darts journalled; created ones are restored with their slots)
        pres = [(i, r, t) for i, r, t in plan.relinks if r < nl]
        if pres:
            # the old αi(m_r) read by the match walk or a close check (a read in that
            # direction; none assumes an involution) is m_t: no second read.  (Only
            # release_slots wrote before, and its own entry restores what it wrote.)
            known = {(i, s_): f"m{t_}" for s_, i, t_ in [*plan.walk, *plan.closes]}
            E(
                "E.append(('alpha_many', ("
                + ", ".join(
                    f"{i}, {self.D(r)}, {known.get((i, r)) or f'A{i}[{self.D(r)}]'}"
                    for i, r, _t in pres
                )
                + ")))"
            )
        for i, r, t in plan.relinks:
            E(f"A{i}[{self.D(r)}] = {self.D(t) if t >= 0 else _NO}")
        # relabelling; the preserved darts of an embedding's static writes are journalled
        # in one flat entry, before the first of them (an entry earlier than its write
        # is as good: undo restores in reverse order)
        static_count = 0
        dyn: list[str] = []
        walk_journalled: set[int] = set()
        static_olds: dict[int, list[str]] = {}
        for e, kind, _darts, olds, _j, _o in writes:
            if kind == "static":
                got = static_olds.setdefault(e, [])
                got.extend(x for x in olds if x not in got)
        for e, kind, darts, _olds, j, o in writes:
            comps = vals[j][1]
            emb = next(nm for nm, k in self.emb_ix.items() if k == e)
            if kind == "static":
                static_count += len(darts)
                allold = static_olds.pop(e, None)
                if allold:
                    E(
                        f"E.append(('rawf', {emb!r}, ({', '.join(allold)},), "
                        f"({', '.join(f'mk{e}[{x}]' for x in allold)},), ("
                        + ", ".join(f"rw{e}_{c}[{x}]" for x in allold for c in range(len(comps)))
                        + ",)))"
                    )
                for x in darts:
                    for c, v in enumerate(comps):
                        E(f"rw{e}_{c}[{x}] = {v}")
                    E(f"mk{e}[{x}] = True")
                continue
            if e not in walk_journalled:
                # the first walked orbit of this embedding: the old values of all its
                # walked orbits (disjoint: a later walk runs only outside the earlier
                # ones) in one entry, before the first of their writes
                walk_journalled.add(e)
                mine = [ow for ke, kk, _d, _o, _j, ow in writes if ke == e and kk == "walk"]
                for ow in mine:
                    if k_add:
                        E(f"if {ow} is not None:")
                        E(f"{ow}n = [x if x >= 0 else created[-2 - x] for x in {ow}]", 3)
                        E(f"{ow} = [x for x in {ow} if x >= 0]", 3)
                    else:
                        E(f"{ow}n = {ow}")
                if len(mine) == 1:
                    E(f"J = {mine[0]}")
                else:
                    E("J = " + " + ".join(f"({ow} if {ow} is not None else [])" for ow in mine))
                E("if J:")
                E("g = _gather(J)", 3)
                E(
                    f"E.append(('rawc', {emb!r}, J, g(mk{e}), "
                    f"({', '.join(f'g(rw{e}_{c})' for c in range(len(comps)))},)))",
                    3,
                )
            E(f"if {o} is not None:")
            E(f"for x in {o}n:", 3)
            for c, v in enumerate(comps):
                E(f"rw{e}_{c}[x] = {v}", 4)
            E(f"mk{e}[x] = True", 4)
            dyn.append(f"len({o}n)")
        E("V.touch()")
        if dyn:
            terms = " + ".join(f"(len({o}n) if {o} is not None else 0)" for *_x, o in writes if o)
            E(f"rel = {static_count} + {terms}")
        else:
            E(f"rel = {static_count}")
        E("return _App(NAME, PLAN, m + created, created, dl, rel)")

        # -- the factory: binds the views of one reader -------------------------------------------
        head = ["def factory(R, M):"]
        head.append(f"    {', '.join(A_all)}, = R.A")
        head.append("    A = R.A")
        head.append("    V = M.lowlevel()")
        head.append("    alive = R.alive")
        head.append("    CAP = len(R.alive)")
        if ncols:
            head.append(
                f"    {', '.join(f'nm{c}' for c in range(ncols))}, = "
                "[mask for mask, _rows in R.num.values()]"
            )
        head.append("    OBJ = [rows for _m, rows in R.num.values() if type(rows) is not tuple]")
        head.append(
            "    OBJ_NAMES = [nm for nm, (_m, rows) in R.num.items() if type(rows) is not tuple]"
        )
        for name, e in self.emb_ix.items():
            w = max(_width(b.sorts[name]), 1)
            head.append(
                f"    mk{e}, ({', '.join(f'rw{e}_{c}' for c in range(w))},) = R.raw[{name!r}]"
            )
        return "\n".join(head + self.lines + ["    return fast"])


def build_fast(b: Any, M: Any, helpers: dict[str, Any]) -> Callable | None:
    """The factory ``factory(reader, M) → fast`` of bound rule *b*, or ``None`` when the
    rule is not one the generator handles (the generic path then always runs).

    *helpers* supplies the engine's ``_App`` (Application); the walks of result
    orbits (``_orbit2``/``_orbit2_ov``, ``Engine._orbit``) are written out inline.
    """
    plan = b.plan
    if plan.safe or plan.dangling:
        return None
    g = _Gen(b, M)
    try:
        src = g.build()
    except _NoInline:
        return None
    ns: dict[str, Any] = dict(helpers)
    ns.update(g.ns)
    ns.update(
        _gather=_gather,
        _meets2=_meets2,
        _meets2_pair=_meets2_pair,
        _meets_pair=_meets_pair,
        _meets_own=_meets_own,
        _raw_of=raw_of,
        _Vector=Vector,
        _Point=Point,
        NAME=plan.name,
        PLAN=plan,
    )
    code = compile(src, f"<engine fast path of {plan.name!r}>", "exec")
    exec(code, ns)  # the source is generated above from the plan (no user text)
    factory = ns["factory"]
    factory.source = src  # type: ignore[attr-defined]
    return factory
