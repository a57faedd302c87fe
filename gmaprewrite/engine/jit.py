"""The compiled tier of the generated straight-line appliers (numba).

:mod:`.fast` generates, per bound rule, Python source doing one application unrolled.
This module is its second back end: the same generator (:class:`~.fast._Gen`: the same
match walk, checks, inlined terms and result orbits of the same plan) emits a *kernel*
compiled by numba to machine code, and a small Python wrapper that drives it:

- the kernel reads and writes the store's raw numpy arrays, handed out by the store's
  one low-level view (:meth:`GMap.lowlevel <gmaprewrite.gmap.store.GMap.lowlevel>`);
- it declines *before any write* exactly where the Python tier declines (status 0:
  the engine's generic path then decides and reports the precise error); a parameter
  component that is not a float hands the application to the Python tier;
- a plan that deletes or creates darts runs as two kernels: the first checks,
  evaluates and walks (nothing written), the store then releases and hands out the
  slots (:meth:`StoreView.release_slots <gmaprewrite.gmap.transaction.StoreView.release_slots>`,
  :meth:`~gmaprewrite.gmap.transaction.StoreView.take_slots`, journalled by the store as
  for the Python tier), and the second writes;
- before writing, it records the old value of everything it is about to write in an
  undo buffer whose journal entry (``("rawbuf", targets, buffer)``, see
  :meth:`Journal.undo <gmaprewrite.gmap.transaction.Journal.undo>`) the wrapper has
  appended to the open transaction *before* the call: a rollback on any exception, a
  fault at any position, and :meth:`Engine.undo <.core.Engine.undo>` restore the map
  bit for bit, and the store stays the only owner of its state;
- values are the same floating-point operations in the same order as the Python tier
  (no fast-math, no contraction): the results are bit-identical (tested).

The result orbits are walked breadth first with a per-binding mark array (an epoch
per orbit: no set), so a walk costs a few ns per dart.

**Tiering.**  A kernel costs ~0.5–2 s to compile, so it is built only for a plan that
is used: after :data:`~.core.JIT_AFTER` applications of a bound rule through its
generated applier in the process (or at once, ``Engine(M, jit=0)``, or within
``with jit_after(0):``).  Kernels are cached per generated source for the process, so
another engine or map with the same plan reuses it.  When numba is not importable the
Python tier runs and :meth:`Engine.tier <.core.Engine.tier>` says so.

Lemma 2's non-overlap walks are compiled too (:func:`_same_orbit2`, :func:`_meets2_nb`
on ⟨i j⟩-orbits, :func:`_same_orbit_n`, :func:`_meets_own_nb` on larger ones: the
decisions of the Python tier's ``_meets2_pair``, ``_meets2``, ``_meets_pair``,
``_meets_own``).

**What the kernel does not handle** (the plan keeps the Python tier, and the reason is
given by :meth:`Engine.tier <.core.Engine.tier>`): result orbits walked through created
darts (no library rule has one), terms without an inline float form (a compiled
closure), values that are not floats by construction, ``bary`` on Python ≥ 3.12 (its
``sum`` is compensated there).  Compiled: SewA3, UnSewA3, the sewings and unsewings
α0–α2, triangulate, cone_face, extrude_face, insert_vertex, collapse_edge and their 3D
forms (orbit rules' shape plans), translate_vertex, remove_edge, fold_edge,
triangulate_4 and the other triangulations, face_stretch, sew_edges, propagate_color
(rule schemes).

Examples
--------
>>> from gmaprewrite.data import Vector
>>> from gmaprewrite.gmap.build import grid_quads
>>> from gmaprewrite.schemes.library import load_library
>>> from gmaprewrite.engine import Engine
>>> M = grid_quads(2, 2)
>>> eng = Engine(M, jit=0)                     # compile at once
>>> move = load_library()["translate_vertex"]
>>> a = eng.apply(move, 0, {"v": Vector(0.5, 0.0)})
>>> eng.tier(move), M.label(0, "pos"), a.relabelled
('compiled', Point(0.5, 0.0), 2)
"""

from __future__ import annotations

import sys
import time
from typing import Any

import numba
import numpy as np

from ..data.paper import Point, Vector
from ..schemes.terms import Collect, LabelOf, NodeVar
from .fast import _Gen, _NoInline, _width
from .terms import TermCompiler, raw_of

__all__ = ["Kernel", "build_kernel", "compile_seconds"]

#: Compiled kernels by generated source (and constants), for the process.
_CACHE: dict[tuple, Any] = {}

#: Seconds spent compiling kernels in this process, per plan name (the benchmark prints
#: them).
_SECONDS: dict[str, float] = {}

#: The undo buffer's initial size in records (it grows on demand).
_BUF_RECORDS = 256


def compile_seconds() -> dict[str, float]:
    """Seconds spent compiling kernels in this process, per plan name.

    Examples
    --------
    >>> from gmaprewrite.engine import Engine
    >>> from gmaprewrite.gmap.build import grid_quads
    >>> from gmaprewrite.schemes.library import load_library
    >>> Engine(grid_quads(2, 2), jit=0).tier(load_library()["fold_edge"])
    'compiled'
    >>> compile_seconds()["fold_edge"] > 0
    True
    """
    return dict(_SECONDS)


class Kernel:
    """A plan's compiled kernel and the factory of its wrappers.

    ``factory(reader, M, python_applier) → applier`` binds the kernel to one map's
    arrays; the applier has the Python tier's signature ``fast(hooks, params, entries)``
    and result (the :class:`~.core.Application` or ``None`` before any write).

    Examples
    --------
    >>> from gmaprewrite.engine import Engine
    >>> from gmaprewrite.gmap.build import grid_quads
    >>> from gmaprewrite.schemes.library import load_library
    >>> eng = Engine(grid_quads(2, 2), jit=0)
    >>> k = eng.bind(load_library()["fold_edge"]).jit
    >>> isinstance(k, Kernel), "def kernel" in k.kernel_source
    (True, True)
    """

    __slots__ = ("dispatcher", "factory", "kernel_source", "seconds", "source")

    def __init__(self, dispatcher: Any, factory: Any, source: str, kernel_source: str) -> None:
        self.dispatcher = dispatcher
        self.factory = factory
        self.source = source
        self.kernel_source = kernel_source
        self.seconds = 0.0


class _KernelGen(_Gen):
    """:class:`~.fast._Gen` with a numba back end (see the module docstring)."""

    def __init__(self, b: Any, M: Any) -> None:
        super().__init__(b, M)
        self.pre: list[str] = []
        """Lines of the Python wrapper run before the kernel (parameter reads)."""
        self.pargs: list[str] = []
        """Kernel arguments computed by the wrapper (parameter components)."""
        self._to_pre = False

    def emit(self, line: str, ind: int = 2) -> None:
        if self._to_pre:
            self.pre.append("    " * ind + line)
            return
        if line == "return None":
            line = "return 0"
        self.lines.append("    " * ind + line)

    # what the kernel inlines its own way ----------------------------------------------------
    def bary(self, t: Any, w: int, ind: int) -> list[str]:
        """``bary(π⟨o′⟩(u))`` as the Python tier computes it (:meth:`~.fast._Gen.bary`):
        the first labelled dart of each π-class, the points sorted as tuples
        (:func:`_sort_points`), summed from 0 in that order, divided by their number.
        The points go through the float scratch ``FX``."""
        c = t.args[0]
        if sys.version_info >= (3, 12):  # pragma: no cover (the CI's Python is 3.11)
            raise _NoInline("bary: Python >= 3.12 sums floats compensated")
        if not isinstance(c, Collect) or not w or not self.comp._paper_impl(t):
            raise _NoInline("a bary the Python tier does not inline")
        classes = self.comp.closed_collect(c)
        if not classes or _width(self.embs_sort(c.embedding)) != w:
            raise _NoInline("a bary the Python tier does not inline")
        e = self.emb(c.embedding)
        names = {k: nm for nm, k in self.plan.index.items()}
        base = self.n_fx
        self.n_fx += len(classes) * w
        for p, cls in enumerate(classes):
            at = base + p * w
            hit = self.cache.get(LabelOf(NodeVar(names[cls[0]]), c.embedding))
            if hit is not None and hit[0] == w:
                if not all(x in self.floats for x in hit[1]):
                    raise _NoInline("a bary of values that are not floats by construction")
                for cc, x in enumerate(hit[1]):
                    self.emit(f"FX[{at + cc}] = {x}", ind)
                continue
            for z, k in enumerate(cls):
                self.emit(f"{'el' if z else ''}if mk{e}[m{k}]:", ind)
                for cc in range(w):
                    self.emit(f"FX[{at + cc}] = rw{e}_{cc}[m{k}]", ind + 1)
            self.emit("else:", ind)
            self.emit("return None", ind + 1)
        n = len(classes)
        self.emit(f"_sort_points(FX, {base}, {n}, {w})", ind)
        out = [self.tmp("x") for _ in range(w)]
        for cc, x in enumerate(out):
            self.emit(f"{x} = 0.0", ind)
            for p in range(n):
                self.emit(f"{x} += FX[{base + p * w + cc}]", ind)
            self.emit(f"{x} = {x} / {n}", ind)
        self.floats.update(out)
        return out

    # what the kernel does not inline ---------------------------------------------------------

    def closure_term(self, j: int, ind: int) -> tuple[int, list[str]]:
        raise _NoInline(f"term {self.plan.terms[j]} has no inline float form")

    def param(self, t: Any, w: int, n: int, ind: int) -> list[str]:
        """The Python tier's parameter read, in the wrapper; its float components are
        kernel arguments (a component that is not a float: the Python tier runs)."""
        self._to_pre = True
        try:
            out = super().param(t, w, n, 2)
            self.emit(f"if {' or '.join(f'type({x}) is not float' for x in out)}:", 2)
            self.emit("return PY(hl, P, E)", 3)
        finally:
            self._to_pre = False
        self.pargs.extend(out)
        self.floats.update(out)
        return out

    # the kernel ------------------------------------------------------------------------------
    def scratch(self, n: int) -> int:
        """Offset of *n* fresh cells of the kernel's small int scratch ``sc``."""
        off = self.n_scratch
        self.n_scratch += n
        return off

    def build(self) -> str:
        b, plan = self.b, self.plan
        self.comp = TermCompiler(plan.scheme, self.M, plan.index)
        nl, n = plan.n_left, plan.n
        k_add, n_del = plan.n_added, len(plan.deleted)
        two = bool(k_add or n_del)  # the store hands out / takes back slots between phases
        E = self.emit
        cols = [name for name, _raw in b.signature]
        col_ix = {name: k for k, name in enumerate(cols)}
        nh = len(plan.hooks)
        self.n_scratch = 0
        self.n_fx = 0

        for k in range(nh):
            E(f"if not alive[m{k}]:")
            E("return None", 3)
        self.emit_pattern_walk()
        if nl == 2:
            E("if m0 == m1:")
            E("return None", 3)
        elif nl > 2:
            off = self.scratch(nl)
            for k in range(nl):
                E(f"sc[{off + k}] = m{k}")
            E(f"for i in range({off + 1}, {off + nl}):")
            E(f"for j in range({off}, i):", 3)
            E("if sc[i] == sc[j]:", 4)
            E("return None", 5)

        # evaluation (Def 9): every term, in the generic order
        used = {j for _k, _e, j in plan.mstar}
        for c in plan.classes:
            if c.mode != "none":
                used.update(j for _r, j in c.labelled)
        needed: set[int] = set()
        for j, (raw, _obj) in enumerate(b.evals):
            t = plan.terms[j]
            if raw is None:
                if j in used:
                    raise _NoInline("an object-valued term")
                E(f"if not nm{col_ix[t.embedding]}[m{plan.index[t.node.name]}]:")
                E("return None", 3)
                continue
            needed.add(j)
            self.term(t, 2)
        vals = {j: self.cache[plan.terms[j]] for j in needed}
        written = {j for c in plan.classes for _r, j in c.labelled}
        comps = [x for j in sorted(written & needed) for x in vals[j][1]]
        if any(x not in self.floats for x in comps):
            raise _NoInline("a written value is not a float by construction")
        if len(comps) > 2:
            E(f"fin = {' + '.join(comps)}")
            E("if fin - fin != 0:")
            E("return None", 3)
        elif comps:
            E(f"if {' or '.join(f'{x} - {x} != 0' for x in comps)}:")
            E("return None", 3)

        # m* (Def 12)
        for k, emb, j in plan.mstar:
            if j not in vals:
                raise _NoInline("an m* term without a value")
            e = self.emb(emb)
            w, cs = vals[j]
            if w != _width(b.sorts[emb]):
                raise _NoInline("an m* term of another width")
            conds = [f"mk{e}[m{k}]"] + [f"rw{e}_{c}[m{k}] == {x}" for c, x in enumerate(cs)]
            E(f"if not ({' and '.join(conds)}):")
            E("return None", 3)

        E("ep = epa[0]")
        E("if ep > 4000000000000000000:")
        E("mark[:] = 0", 3)
        E("ep = 0", 3)
        # every epoch this call may use is taken at once, before any mark: a decline
        # after some walks leaves marks that no later call's epochs can meet
        E("epa[0] = ep + EPOCHS")
        # non-overlap (Lemma 2): the same decisions as the Python tier's _meets2 /
        # _meets2_pair on ⟨i j⟩-orbits, _meets_pair / _meets_own on larger ones (orbits
        # are equal or disjoint); the larger ones walk with marks (epochs ep + 1 …)
        n_ep = 0
        self.wide = False
        for dims, classes, _embs in plan.overlap if b.overlap else ():
            if len(dims) != 2:
                if len(classes) == 2:
                    c1, c2 = classes
                    E(
                        f"if _same_orbit_n(AL, {dims!r}, m{c1[0]}, m{c2[0]}, mark, wk, CAP, "
                        f"ep + {n_ep + 1}, ep + {n_ep + 2}):"
                    )
                    E("return None", 3)
                    n_ep += 2
                    self.wide = True
                    continue
                so = self.scratch(len(classes))
                for q, cl in enumerate(classes):
                    E(f"sc[{so + q}] = m{cl[0]}")
                own = [(k, ci) for ci, cl in enumerate(classes) for k in cl]
                oo = self.scratch(2 * len(own))
                for q, (k, ci) in enumerate(own):
                    E(f"sc[{oo + q}] = m{k}")
                    E(f"sc[{oo + len(own) + q}] = {ci}")
                E(
                    f"if _meets_own_nb(AL, {dims!r}, sc, {so}, {len(classes)}, {oo}, "
                    f"{len(own)}, mark, wk, ep + {n_ep + 1}):"
                )
                E("return None", 3)
                n_ep += 1
                continue
            i, j = dims
            if len(classes) == 2:
                c1, c2 = classes
                E(f"if _same_orbit2(A{i}, A{j}, m{c1[0]}, m{c2[0]}):")
                E("return None", 3)
                continue
            for ci, cl in enumerate(classes[:-1]):
                other = [k for cj, c2 in enumerate(classes) if cj > ci for k in c2]
                off = self.scratch(len(other))
                for q, k in enumerate(other):
                    E(f"sc[{off + q}] = m{k}")
                E(f"if _meets2_nb(A{i}, A{j}, m{cl[0]}, sc, {off}, {off + len(other)}):")
                E("return None", 3)

        def differ(j1: int, j2: int) -> str:
            return " or ".join(f"{p} != {q}" for p, q in zip(vals[j1][1], vals[j2][1]))

        def V(r: int) -> str:  # D[r] on the virtual result (placeholders −2, −3, … )
            return f"m{r}" if r < nl else str(-2 - (r - nl))

        # the virtual result: per relinked dimension, keys then values in sc
        ov: dict[int, tuple[int, int]] = {}  # dim -> (offset, count)
        if plan.relinks and b.walks:
            per: dict[int, list[tuple[int, int]]] = {}
            for i, r, t in plan.relinks:
                per.setdefault(i, []).append((r, t))
            for i, pairs in per.items():
                off = self.scratch(2 * len(pairs))
                ov[i] = (off, len(pairs))
                for q, (r, t) in enumerate(pairs):
                    E(f"sc[{off + q}] = {V(r)}")
                    E(f"sc[{off + len(pairs) + q}] = {V(t) if t >= 0 else -1}")
        if k_add and b.walks:
            # a walk would meet placeholders of created darts: no library rule does
            # (their created darts are closed classes), so that code is not written
            raise _NoInline("result orbits walked through created darts are not compiled")

        # the result orbits (breadth first, marked with one epoch per orbit)
        writes: list[tuple] = []  # (emb index, kind, darts (R indices), term id, orbit)
        n_orbits = 0
        walked_embs: set[int] = set()
        if n_ep:
            E(f"ep = ep + {n_ep}")  # the result orbits' epochs after the checks' ones
        E("top = 0")
        for emb, classes in b.active:
            e = self.emb(emb)
            ew = _width(b.sorts[emb])
            first_walk: list[tuple[int, int]] = []  # (orbit number, term id)
            for c in classes:
                j = c.term
                if j not in vals or vals[j][0] != ew:
                    raise _NoInline("a class value of another width")
                if not c.uniform:
                    for _r, j2 in c.labelled:
                        if j2 != j:
                            if j2 not in vals:
                                raise _NoInline("a class term without a value")
                            E(f"if {differ(j, j2)}:")
                            E("return None", 3)
                if c.mode == "new":
                    writes.append((e, "static", list(c.added), j, None))
                    continue
                if c.closed:
                    writes.append((e, "static", list(c.nodes), j, None))
                    continue
                walked_embs.add(e)
                n_orbits += 1
                o = f"o{n_orbits}"
                E(f"{o}lo = top")
                E(f"{o}hi = top")
                start = V(c.nodes[0])
                ind = 2
                if first_walk:
                    for q, (on, j0) in enumerate(first_walk):
                        E(f"{'el' if q else ''}if mark[{start}] == ep + {on}:")
                        if j0 != j:
                            E(f"if {differ(j0, j)}:", 3)
                            E("return None", 4)
                        else:
                            E("pass", 3)
                    E("else:")
                    ind = 3
                ep_o = f"ep + {n_orbits}"
                E(f"mark[{start}] = {ep_o}", ind)
                E(f"wk[top] = {start}", ind)
                E("top += 1", ind)
                E(f"q = {o}lo", ind)
                E("while q < top:", ind)
                E("x = wk[q]", ind + 1)
                E("q += 1", ind + 1)
                for i in c.dims:
                    E(f"y = A{i}[x]", ind + 1)
                    if i in ov:
                        off, cnt = ov[i]
                        E(f"for t in range({off}, {off + cnt}):", ind + 1)
                        E("if sc[t] == x:", ind + 2)
                        E(f"y = sc[t + {cnt}]", ind + 3)
                        E("break", ind + 3)
                        E("if y == -1:", ind + 1)
                        E("continue", ind + 2)
                    E(f"if mark[y] != {ep_o}:", ind + 1)
                    E(f"mark[y] = {ep_o}", ind + 2)
                    E("wk[top] = y", ind + 2)
                    E("top += 1", ind + 2)
                E(f"{o}hi = top", ind)
                first_walk.append((n_orbits, j))
                writes.append((e, "walk", None, j, o))
        epochs = n_ep + n_orbits
        self.lines = [ln.replace("ep + EPOCHS", f"ep + {epochs}") for ln in self.lines]
        self.n_walk = max(2 if self.wide else 1, len(walked_embs))
        for k in range(nl):
            E(f"out[{k}] = m{k}")

        # -- commit: old values first (the undo buffer), then the writes ---------------------
        stash: list[str] = []  # what the second kernel reads back
        if two:
            # the first kernel ends here; the wrapper releases and takes the slots, then
            # the second kernel writes: it reads the matched darts, the values and the
            # walks' ranges back from the scratch arrays
            values = [x for _e, _k, _d, j, _o in writes for x in vals[j][1]]
            values = list(dict.fromkeys(values))
            for q, x in enumerate(values):
                E(f"FV[{q}] = {x}")
            ranges = [o for *_x, o in writes if o]
            roff = self.scratch(2 * len(ranges))
            for q, o in enumerate(ranges):
                E(f"sc[{roff + 2 * q}] = {o}lo")
                E(f"sc[{roff + 2 * q + 1}] = {o}hi")
            E("return 1")
            self.first = self.lines
            self.lines = []
            for k in range(nl):
                stash.append(f"m{k} = out[{k}]")
            for q, x in enumerate(values):
                stash.append(f"{x} = FV[{q}]")
            for q, o in enumerate(ranges):
                stash.append(f"{o}lo = sc[{roff + 2 * q}]")
                stash.append(f"{o}hi = sc[{roff + 2 * q + 1}]")
            cr = self.scratch(k_add) if k_add else 0
            for t in range(k_add):
                stash.append(f"c{t} = sc[{cr + t}]")
            self.n_values = len(values)
            self.cr = cr
        else:
            self.n_values = 0
            self.cr = 0

        def D(r: int) -> str:
            return f"m{r}" if r < nl else f"c{r - nl}"

        targets: list[tuple] = [("alpha", i) for i in range(n + 1)]
        code: dict[tuple, int] = {}
        for name, e in self.emb_ix.items():
            code[("mask", e)] = len(targets)
            targets.append(("mask", name))
            for c in range(max(_width(b.sorts[name]), 1)):
                code[("data", e, c)] = len(targets)
                targets.append(("data", name, c))
        self.targets = tuple(targets)
        pres = [(i, r, t) for i, r, t in plan.relinks if r < nl]
        n_static = 0
        for _e, kind, darts, j, _o in writes:
            if kind == "static":
                n_static += sum(r < nl for r in darts) * (1 + len(vals[j][1]))
        walks = [(e, j, o) for e, kind, _d, j, o in writes if kind == "walk"]
        count = " + ".join(
            [str(len(pres) + n_static)]
            + [f"({o}hi - {o}lo) * {1 + len(vals[j][1])}" for _e, j, o in walks]
        )
        E(f"nrec = {count}")
        E("if 1 + 3 * nrec > len(buf):")
        E(f"out[{nl}] = nrec", 3)
        E("return 3", 3)
        E("k = 1")

        def record(tcode: int, d: str, old: str, ind: int) -> None:
            E(f"buf[k] = {tcode}", ind)
            E(f"buf[k + 1] = {d}", ind)
            E(f"buf[k + 2] = {old}", ind)
            E("k += 3", ind)

        for i, r, _t in pres:
            record(i, f"m{r}", f"A{i}[m{r}]", 2)
        for e, kind, darts, j, o in writes:
            w = len(vals[j][1])
            if kind == "static":
                for r in darts:
                    if r < nl:
                        record(code[("mask", e)], f"m{r}", f"mk{e}[m{r}]", 2)
                        for c in range(w):
                            record(code[("data", e, c)], f"m{r}", f"rw{e}_{c}[m{r}]", 2)
                continue
            E(f"for q in range({o}lo, {o}hi):")
            E("x = wk[q]", 3)
            record(code[("mask", e)], "x", f"mk{e}[x]", 3)
            for c in range(w):
                record(code[("data", e, c)], "x", f"rw{e}_{c}[x]", 3)
        E("buf[0] = (k - 1) // 3")
        for i, r, t in plan.relinks:
            E(f"A{i}[{D(r)}] = {D(t) if t >= 0 else -1}")
        rel = [str(0)]
        for e, kind, darts, j, o in writes:
            cs = vals[j][1]
            if kind == "static":
                for r in darts:
                    for c, v in enumerate(cs):
                        E(f"rw{e}_{c}[{D(r)}] = {v}")
                    E(f"mk{e}[{D(r)}] = True")
                rel.append(str(len(darts)))
                continue
            E(f"for q in range({o}lo, {o}hi):")
            E("x = wk[q]", 3)
            for c, v in enumerate(cs):
                E(f"rw{e}_{c}[x] = {v}", 3)
            E(f"mk{e}[x] = True", 3)
            rel.append(f"({o}hi - {o}lo)")
        E(f"out[{nl}] = {' + '.join(rel)}")
        E("return 1")

        # -- the kernels' signatures and the wrapper -----------------------------------------
        # few arguments (each costs ~50 ns to pass): α as one 2-D array, every column's
        # mask, each float column's data as one 2-D array, one int64 scratch array S
        # (the epoch, the marks, the outputs, small scratch, the walk list)
        A_all = [f"A{i}" for i in range(n + 1)]
        masks = [f"nm{c}" for c in range(len(cols))]
        datas = [f"D{e}" for e in self.emb_ix.values()]
        hooks = [f"m{k}" for k in range(nh)]
        fv = ["FV"] if two else []
        fx = ["FX"] if self.n_fx else []
        args1 = [*hooks, "AL", "alive", *masks, *datas, *self.pargs, "S", *fx, *fv]
        if not two:
            args1.append("buf")
        args2 = ["AL", "alive", *masks, *datas, "S", "FV", "buf"]
        # S = [epoch | marks (CAP) | outputs | scratch | walk list]: the epoch and the
        # marks may be shared by the kernels bound to one map
        n_small = nl + 1 + self.n_scratch + 1
        head = [f"    {', '.join(A_all)}, = {', '.join(f'AL[{i}]' for i in range(n + 1))},"]
        for name, e in self.emb_ix.items():
            w = max(_width(b.sorts[name]), 1)
            head.append(f"    mk{e} = nm{col_ix[name]}")
            head.append(
                f"    {', '.join(f'rw{e}_{c}' for c in range(w))}, = "
                f"{', '.join(f'D{e}[{c}]' for c in range(w))},"
            )
        head.append("    CAP = len(alive)")
        head.append("    epa = S[0:1]")
        head.append("    mark = S[1 : 1 + CAP]")
        head.append(f"    out = S[1 + CAP : 2 + CAP + {nl}]")
        head.append(f"    sc = S[2 + CAP + {nl} : 1 + CAP + {n_small}]")
        head.append(f"    wk = S[1 + CAP + {n_small} :]")
        if two:
            src = ["def make():", f"    def kernel({', '.join(args1)}):"]
            src += ["    " + h for h in head] + self.first
            src += [f"    def kernel2({', '.join(args2)}):"] + ["    " + h for h in head]
            src += ["        " + s for s in stash] + self.lines
            src.append("    return kernel, kernel2")
        else:
            src = ["def make():", f"    def kernel({', '.join(args1)}):"]
            src += ["    " + h for h in head] + self.lines
            src.append("    return kernel, None")
        self.kernel_src = "\n".join(src)
        W: list[str] = ["def factory(R, M, PY):"]
        W.append("    V = M.lowlevel()")
        W.append("    AL = V.alpha")
        W.append("    alive = V.alive")
        W.append("    cols = V.columns")
        if cols:
            W.append(f"    {', '.join(masks)}, = [c.mask for c in cols.values()]")
        for name, e in self.emb_ix.items():
            W.append(f"    D{e} = cols[{name!r}].data")
        W.append("    CAP = len(alive)")
        W.append(f"    S = SCRATCH(V, CAP, 1 + CAP + {n_small} + CAP * {self.n_walk} + 64)")
        W.append("    OUT = 1 + CAP")
        W.append(f"    OV = S[OUT : OUT + {nl + 1}]")
        if self.n_fx:
            W.append(f"    FX = _empty({self.n_fx})")
        if two:
            W.append(f"    FV = _empty({max(self.n_values, 1)})")
            W.append(f"    CR = S[OUT + {nl + 1 + self.cr} : OUT + {nl + 1 + self.cr + k_add}]")
        W.append("    NEED = [BUF0]")
        sample = ["0"] * nh + ["AL", "alive", *masks, *datas] + ["0.0"] * len(self.pargs)
        sample += ["S", *fx, *fv] if two else ["S", *fx, "_empty(1)"]
        W.append(f"    K = ENTRY(({', '.join(sample)}), 0)")
        if two:
            W.append(
                f"    K2 = ENTRY(({', '.join(['AL', 'alive', *masks, *datas])}, S, FV, _empty(1)), 1)"
            )
        W.append("    def fast(hl, P, E):")
        W.append("        size = V.size")
        for k in range(nh):
            W.append(f"        m{k} = hl[{k}]")
            W.append(f"        if not 0 <= m{k} < size:")
            W.append("            return None")
        for p in b.params:
            W.append(f"        if {p!r} not in P:")
            W.append("            return None")
        W.extend(self.pre)
        if k_add:  # capacity: the generic path grows the arrays
            W.append(f"        fresh = {k_add} - len(V.free) - {n_del}")
            W.append("        if fresh > 0 and size + fresh > CAP:")
            W.append("            return None")

        def run(kern: str, args: list[str], ind: str) -> None:
            call = f"{kern}({', '.join(args)})"
            W.append(f"{ind}buf = _empty(NEED[0])")
            W.append(f"{ind}buf[0] = 0.0")
            W.append(f"{ind}E.append(('rawbuf', TARGETS, buf))")
            W.append(f"{ind}st = {call}")
            W.append(f"{ind}if st == 3:")
            W.append(f"{ind}    E.pop()")
            W.append(f"{ind}    NEED[0] = max(NEED[0], 1 + 3 * int(S[OUT + {nl}]))")
            W.append(f"{ind}    buf = _empty(NEED[0])")
            W.append(f"{ind}    buf[0] = 0.0")
            W.append(f"{ind}    E.append(('rawbuf', TARGETS, buf))")
            W.append(f"{ind}    st = {call}")

        if not two:
            run("K", args1, "        ")
            W.append("        if st == 1:")
            W.append("            V.touch()")
            W.append("            o = OV.tolist()")
            W.append(f"            return _App(NAME, PLAN, o[:{nl}], [], [], o[{nl}])")
            W.append("        E.pop()")
            W.append("        if st == 0:")
            W.append("            return None")
            W.append("        return PY(hl, P, E)")
        else:
            W.append(f"        if K({', '.join(args1)}) != 1:")
            W.append("            return None")
            W.append(f"        m = OV[:{nl}].tolist()")
            if n_del:
                W.append(f"        dl = sorted([{', '.join(f'm[{k}]' for k in plan.deleted)}])")
                W.append("        V.release_slots(dl, E)")
            else:
                W.append("        dl = []")
            if k_add:
                W.append(f"        created = V.take_slots({k_add}, E)")
                W.append("        CR[:] = created")
            else:
                W.append("        created = []")
            run("K2", args2, "        ")
            W.append("        V.touch()")
            W.append(f"        return _App(NAME, PLAN, m + created, created, dl, int(OV[{nl}]))")
        W.append("    return fast")
        return "\n".join(W)


@numba.njit(error_model="numpy", boundscheck=False)
def _step2(Ai: Any, Aj: Any, s: int, x: int, k: int, phase: int) -> tuple:
    """One step of the walk of the ⟨i j⟩-orbit of *s* (a path or a cycle of two
    involutions) from the state ``(x, k, phase)`` — the dart reached, whether the next
    arc is αj (k = 1), forward (0) or backward (1) from s — as ``_walk2`` goes: the next
    dart (−1: the walk is over) and the new state."""
    while phase < 2:
        y = Aj[x] if k else Ai[x]
        if y == x:
            if phase == 0:  # the end of a path: back to s, the other way
                x, k, phase = s, 1, 1
                continue
            return -1, x, k, 2
        if phase == 0 and y == s:  # a cycle: every dart seen
            return -1, x, k, 2
        return y, y, 1 - k, phase
    return -1, x, k, 2


@numba.njit(error_model="numpy", boundscheck=False)
def _same_orbit2(Ai: Any, Aj: Any, d: int, e: int) -> bool:
    """Whether d and e lie in one ⟨i j⟩-orbit: both orbits walked in lockstep (the first
    to end without meeting the other's start proves them apart), as ``_meets2_pair``."""
    xa, ka, pa = d, 0, 0
    xb, kb, pb = e, 0, 0
    while True:
        y, xa, ka, pa = _step2(Ai, Aj, d, xa, ka, pa)
        if y == -1:
            return False
        if y == e:
            return True
        z, xb, kb, pb = _step2(Ai, Aj, e, xb, kb, pb)
        if z == -1:
            return False
        if z == d:
            return True


@numba.njit(error_model="numpy", boundscheck=False)
def _meets2_nb(Ai: Any, Aj: Any, d: int, sc: Any, lo: int, hi: int) -> bool:
    """Whether the ⟨i j⟩-orbit of d holds one of the darts ``sc[lo:hi]`` (``_meets2``)."""
    x, k, p = d, 0, 0
    while True:
        y, x, k, p = _step2(Ai, Aj, d, x, k, p)
        if y == -1:
            return False
        for t in range(lo, hi):
            if sc[t] == y:
                return True


@numba.njit(error_model="numpy", boundscheck=False)
def _same_orbit_n(
    AL: Any, dims: Any, d: int, e: int, mark: Any, wk: Any, cap: int, ea: int, eb: int
) -> bool:
    """Whether d and e lie in one ⟨dims⟩-orbit: breadth-first walks of both, one dart
    expanded in turn (marks *ea*, *eb*; queues ``wk[0:]`` and ``wk[cap:]``), the first
    to end without meeting the other proves them apart (``_meets_pair``)."""
    mark[d] = ea
    wk[0] = d
    ha, ta = 0, 1
    mark[e] = eb
    wk[cap] = e
    hb, tb = cap, cap + 1
    while True:
        if ha == ta:
            return False
        x = wk[ha]
        ha += 1
        for k in range(len(dims)):
            y = AL[dims[k], x]
            if y >= 0 and mark[y] != ea:
                if mark[y] == eb:
                    return True
                mark[y] = ea
                wk[ta] = y
                ta += 1
        if hb == tb:
            return False
        x = wk[hb]
        hb += 1
        for k in range(len(dims)):
            y = AL[dims[k], x]
            if y >= 0 and mark[y] != eb:
                if mark[y] == ea:
                    return True
                mark[y] = eb
                wk[tb] = y
                tb += 1


@numba.njit(error_model="numpy", boundscheck=False)
def _meets_own_nb(
    AL: Any, dims: Any, sc: Any, so: int, ns: int, oo: int, no: int, mark: Any, wk: Any, ep: int
) -> bool:
    """``_meets_own``: whether two classes lie in one ⟨dims⟩-orbit — the classes' first
    darts at ``sc[so:so + ns]``, every class dart and its class at ``sc[oo:oo + no]``,
    ``sc[oo + no:oo + 2 no]``; the orbits walked once each (marks *ep*: their union)."""
    for ci in range(ns):
        d = sc[so + ci]
        if mark[d] == ep:  # an earlier class's orbit holds it
            return True
        if ci == ns - 1:
            return False
        mark[d] = ep
        wk[0] = d
        h, t = 0, 1
        while h < t:
            x = wk[h]
            h += 1
            for k in range(len(dims)):
                y = AL[dims[k], x]
                if mark[y] != ep:
                    for q in range(no):
                        if sc[oo + q] == y and sc[oo + no + q] != ci:
                            return True
                    mark[y] = ep
                    wk[t] = y
                    t += 1
    return False


@numba.njit(error_model="numpy", boundscheck=False)
def _sort_points(FX: Any, base: int, n: int, w: int) -> None:
    """Sort the *n* points of width *w* at ``FX[base:]`` as Python sorts tuples of
    floats: stable (an insertion sort), ``<`` on the first component that is not ``==``.
    (With a NaN the order may differ from Python's, but the mean is NaN and the
    application declines on the finiteness check of the written values.)"""
    for i in range(1, n):
        j = i
        while j > 0:
            a, b = base + j * w, base + (j - 1) * w
            less = False
            for c in range(w):
                if FX[a + c] == FX[b + c]:
                    continue
                less = FX[a + c] < FX[b + c]
                break
            if not less:
                break
            for c in range(w):
                FX[a + c], FX[b + c] = FX[b + c], FX[a + c]
            j -= 1


def _type_key(a: Any) -> tuple:
    """What decides an argument's numba type (cheaper than ``numba.typeof``)."""
    if type(a) is np.ndarray:
        f = a.flags
        return (a.dtype.num, a.ndim, f.c_contiguous, f.f_contiguous, f.writeable, f.aligned)
    return (type(a),)


def _scratch(V: Any, cap: int, need: int) -> np.ndarray:
    """An int64 scratch array of at least *need* cells for kernels on the map of view
    *V* with capacity *cap*: cell 0 an epoch, cells 1 … cap the marks of walked darts
    (shared by the kernels bound to the map: one epoch counter keeps their marks
    apart), the rest per call."""
    key = "compiled tier scratch"
    S = V.state.get(key)
    if S is None or S[1] != cap or len(S[0]) < need:
        S = V.state[key] = (np.zeros(max(need, 2 * cap + 64), dtype=np.int64), cap)
    return S[0]


def _cache_key(src: str, ns: dict[str, Any]) -> tuple:
    return (src, tuple(sorted((k, repr(v), type(v).__name__) for k, v in ns.items())))


def build_kernel(b: Any, M: Any, helpers: dict[str, Any]) -> Kernel | str:
    """The compiled tier of bound rule *b*: a :class:`Kernel`, or the reason (a string)
    why the plan keeps the Python tier.  The kernel is compiled for the arrays' types at
    its first binding (and cached for the process by its source).

    Examples
    --------
    The engine calls it at a promotion; a plan it does not handle keeps the Python tier
    with its reason:

    >>> from gmaprewrite.engine import Engine
    >>> from gmaprewrite.gmap.build import grid_quads
    >>> from gmaprewrite.schemes.library import load_library
    >>> Engine(grid_quads(2, 2), jit=0).tier(load_library()["enlarge_triangle"])
    'python (a written value is not a float by construction)'
    """
    plan = b.plan
    if plan.safe or plan.dangling:
        return "a safe or always-dangling plan (the generic path runs)"
    g = _KernelGen(b, M)
    try:
        src = g.build()
    except _NoInline as exc:
        return str(exc) or "a construct the kernel does not handle"
    key = _cache_key(g.kernel_src, g.ns)
    hit = _CACHE.get(key)
    if hit is None:
        kns: dict[str, Any] = dict(g.ns)
        kns.update(
            _same_orbit2=_same_orbit2,
            _meets2_nb=_meets2_nb,
            _same_orbit_n=_same_orbit_n,
            _meets_own_nb=_meets_own_nb,
            _sort_points=_sort_points,
        )
        exec(compile(g.kernel_src, f"<engine kernel of {plan.name!r}>", "exec"), kns)
        jit = numba.njit(error_model="numpy", boundscheck=False, fastmath=False)
        hit = tuple(jit(f) if f is not None else None for f in kns["make"]())
        if len(_CACHE) >= 128:
            _CACHE.clear()
        _CACHE[key] = hit
    kern = Kernel(hit, None, src, g.kernel_src)

    entries: dict[tuple, Any] = {}

    def entry(args: tuple, which: int) -> Any:
        # the compiled overload for these arrays' types, called directly (no dispatch
        # on every call: a binding's arrays keep their types, the scalars are checked)
        key = (which, *(_type_key(a) for a in args))
        hit = entries.get(key)
        if hit is not None:
            return hit
        disp = kern.dispatcher[which]
        sig = tuple(numba.typeof(a) for a in args)
        cres = disp.overloads.get(sig)
        if cres is None:
            t = time.perf_counter()
            disp.compile(sig)
            kern.seconds = time.perf_counter() - t
            _SECONDS[plan.name] = _SECONDS.get(plan.name, 0.0) + kern.seconds
            cres = disp.overloads[sig]
        hit = entries[key] = cres.entry_point
        return hit

    ns: dict[str, Any] = dict(helpers)
    ns.update(
        ENTRY=entry,
        SCRATCH=_scratch,
        TARGETS=g.targets,
        BUF0=1 + 3 * _BUF_RECORDS,
        NAME=plan.name,
        PLAN=plan,
        _zeros=np.zeros,
        _empty=np.empty,
        _i8=np.int64,
        _raw_of=raw_of,
        _Vector=Vector,
        _Point=Point,
    )
    ns.update(g.ns)
    exec(compile(src, f"<engine compiled tier of {plan.name!r}>", "exec"), ns)
    kern.factory = ns["factory"]
    try:
        kern.factory(b.reader, b.reader.M, None)  # binds once: compiles for these arrays
    except Exception as exc:  # a failed compile keeps the Python tier, and says why
        _CACHE.pop(key, None)
        return f"the kernel did not compile ({type(exc).__name__}: {str(exc)[:200]})"
    return kern
