"""In-place, transactional application of compiled rules on the fast store (SPEC §11).

An application at hook darts runs in two phases:

1. **prepare** (pure, reads only): the pattern walk from the hooks (Def 9 kernel
   match), injectivity, the dangling condition, evaluation of every term of L and R on
   the map before the change (Def 9), the m* condition (Def 12), non-overlap (Lemma 2:
   an overlapping match is refused only when the overlap is harmful — the decision of
   the literal ``checks.apply_checked`` — and a harmless one runs in safe mode),
   and the darts of every result orbit to relabel — computed on a *virtual* result (the
   α arrays overlaid with the rule's relinks and placeholder darts), which is also where
   propagation clashes (Def 11) are found.  Any failure raises an
   :class:`~.errors.EngineError` and nothing has been written;
2. **commit**: delete, create (recycling free slots like :meth:`GMap.add_darts`),
   relink, relabel — inside a store transaction (:meth:`GMap.transaction`), every
   write journalled in the store's one undo log
   (:class:`~gmaprewrite.gmap.transaction.Journal`), so that any exception
   (``BaseException`` included) or :meth:`Engine.undo` restores the map
   bit-identically: α, liveness, free list, counts, names, every column's mask, data
   and storage.  The raw arrays come from the store's one low-level view
   (:meth:`GMap.lowlevel`); no private attribute of the store is read here.

Cost: O(|rule| + the orbits the rule touches); no full-map scan, no array copy (the
arrays grow geometrically, as :meth:`GMap.add_darts` does).

:meth:`Engine.apply` (and the per-match batch path) first runs the rule's generated
applier (:mod:`.fast`: both phases unrolled, same checks, the same undo); it
returns ``None`` before any write when the case is not plain, and the two phases
below then decide — they are the reference the generated code is tested against.
After :data:`JIT_AFTER` applications of a rule (or at once: ``Engine(M, jit=0)``) its
applier gets its compiled tier (:mod:`.jit`: the same generator's numba kernel, the
same results and undo), when numba is installed and the plan is one it handles
(:meth:`Engine.tier`).  A promotion reached by counting is *measured*: the next
2 × :data:`TRIAL` applications alternate the two tiers and the faster one (median time
per application) is kept — the compiled tier's call costs about a microsecond, which a
rule with little work per application (an unsewing, an edge fold) does not win back.
``jit=0`` asks for the compiled tier itself and is not measured.

Examples
--------
>>> from gmaprewrite.gmap.build import grid_quads
>>> from gmaprewrite.schemes.library import load_library
>>> from gmaprewrite.data import Vector
>>> lib = load_library()
>>> M = grid_quads(3, 3)
>>> eng = Engine(M, history=4)
>>> a = eng.apply(lib["translate_vertex"], 0, params={"v": Vector(0.5, 0)})
>>> M.label(0, "pos"), a.relabelled
(Point(0.5, 0.0), 2)
>>> eng.undo(), M.label(0, "pos")
(1, Point(0.0, 0.0))
>>> b = eng.apply(lib["fold_edge"], 0, params={"w": Vector(0, -1)})
>>> len(M), M.is_valid(), b.created
(74, True, [72, 73])
>>> eng.undo(), len(M)
(1, 72)
"""

from __future__ import annotations

import importlib
import importlib.util
import os
import time
from collections import deque
from collections.abc import Hashable, Iterator, Mapping
from contextlib import contextmanager
from typing import Any

import numpy as np

from ..category.notation import fmt_element as _fmt
from ..checks.enforce import engine_overlap_is_harmful
from ..errors import (
    ArgumentTypeError,
    EmbeddingError,
    EvaluationError,
    GmapRewriteError,
    InstantiationError,
    Violation,
    check_dimension,
)
from ..gmap.codecs import sort_problem
from ..gmap.store import GMap
from ..gmap.transaction import Journal, Transaction, TransactionError
from ..limits import current as current_limits
from ..schemes.scheme import RuleScheme
from ..schemes.terms import LabelOf, NodeVar
from .errors import (
    DanglingError,
    EngineError,
    EvaluationFailed,
    MStarError,
    NoMatchError,
    NonInjectiveError,
    OverlapError,
    ParameterError,
    PropagationClash,
)
from .fast import _meets2_pair, _meets_pair, build_fast
from .plan import CompiledRule, compile_rule
from .terms import CompiledTerm, Reader, TermCompiler, _NotRawValue, to_value

__all__ = ["Application", "BoundRule", "Engine", "Journal", "apply_rule"]

_NO = -1  # "no i-arc" in the store; placeholders for created darts are −2, −3, …


def _orbit2(Ai, Aj, d: int) -> list[int]:
    """The ⟨i j⟩-orbit of d for two involutions (a path or a cycle alternating i and j):
    walked both ways without a visited set."""
    out = [d]
    x = d
    a, b = Ai, Aj
    while True:
        y = a[x]
        if y == x:
            break
        if y == d:
            return out
        out.append(y)
        x = y
        a, b = b, a
    x = d
    a, b = Aj, Ai
    while True:
        y = a[x]
        if y == x:
            return out
        out.append(y)
        x = y
        a, b = b, a


def _orbit2_ov(Ai, oi, Aj, oj, d: int) -> list[int]:
    """:func:`_orbit2` on the virtual result: α read from the overlay dicts first
    (placeholders of created darts are negative; −1 is "no arc")."""
    out = [d]
    x = d
    a, oa, b, ob = Ai, oi, Aj, oj
    while True:
        y = oa.get(x)
        if y is None:
            y = a[x]
        if y in (x, _NO):
            break
        if y == d:
            return out
        out.append(y)
        x = y
        a, oa, b, ob = b, ob, a, oa
    x = d
    a, oa, b, ob = Aj, oj, Ai, oi
    while True:
        y = oa.get(x)
        if y is None:
            y = a[x]
        if y in (x, _NO):
            return out
        out.append(y)
        x = y
        a, oa, b, ob = b, ob, a, oa


def _label_check(t: Any, k: int):
    emb = t.embedding

    def check(R: Reader, m: list[int], P: Any) -> None:
        d = m[k]
        if not R.num[emb][0][d]:
            raise EvaluationError(
                f"in {t}: {t} reads the {emb} label of dart {R.M.name(d)!r}, which has none (⊥)"
            )

    return check


def _raw_ok(v: Any) -> bool:
    """A raw value that a float64 column stores exactly (floats, no NaN)."""
    if type(v) is float:
        return v == v
    if type(v) is tuple:
        for x in v:  # noqa: SIM110 (hot path)
            if type(x) is not float or x != x:
                return False
        return True
    return False


def _value_ok(v: Any, israw: bool, sort: str) -> bool:
    """A value to write is one of its sort: raw floats finite (x − x == 0 fails exactly
    for NaN and ±inf), an object value passing :func:`~gmaprewrite.gmap.codecs.sort_problem`."""
    if israw:
        if type(v) is tuple:
            for x in v:  # noqa: SIM110 (hot path)
                if x - x != 0:
                    return False
            return True
        return v - v == 0
    return sort_problem(sort, v) is None


# -- bound rules ----------------------------------------------------------------------------------
class BoundRule:
    """A compiled rule with its terms compiled for one map's storage (which columns are
    float64); rebuilt by the engine when the storage changes.

    Examples
    --------
    >>> from gmaprewrite.gmap.build import grid_quads
    >>> from gmaprewrite.schemes.library import load_library
    >>> eng, move = Engine(grid_quads(2, 1)), load_library()["translate_vertex"]
    >>> b = eng.bind(move)
    >>> b.plan.name, b.params, sorted(b.raw_cols), eng.bind(move) is b
    ('translate_vertex', ('v',), ['pos'], True)
    """

    __slots__ = (
        "active",
        "all_classes",
        "countdown",
        "cterms",
        "evals",
        "evals_safe",
        "extra",
        "fast",
        "fast_factory",
        "jit",
        "overlap",
        "params",
        "plan",
        "raw_cols",
        "reader",
        "rule",
        "signature",
        "sorts",
        "tier",
        "trial",
        "walks",
    )

    def __init__(
        self,
        rule: Any,
        plan: CompiledRule,
        M: GMap,
        reader: Reader,
        *,
        fast: bool = False,
        overlap: bool = True,
    ) -> None:
        self.rule = rule
        self.plan = plan
        self.overlap = overlap
        """Whether the engine checks Lemma 2's non-overlap (else its applier does not)."""
        self.reader = reader
        self.signature = reader.storage_signature()
        comp = TermCompiler(plan.scheme, M, plan.index)
        self.cterms: list[CompiledTerm] = [comp.compile(t) for t in plan.terms]

        def evaluators(all_classes: bool) -> list:
            needed = {j for _k, _e, j in plan.mstar}
            for c in plan.classes:
                if all_classes or c.mode != "none":
                    needed.update(j for _r, j in c.labelled)
            out = []
            for j, ct in enumerate(self.cterms):
                t = ct.term
                if j not in needed and isinstance(t, LabelOf) and isinstance(t.node, NodeVar):
                    # a term whose value is not used (a trivially matched L term, or the
                    # value of an unchanged orbit): only its evaluability matters (Def 9:
                    # the dart must be labelled) — a mask read
                    out.append((None, _label_check(t, plan.index[t.node.name])))
                else:
                    out.append((ct.raw, ct.object))
            return out

        self.evals = evaluators(False)
        self.evals_safe = evaluators(True)
        self.extra: list[CompiledTerm] = [comp.compile(t) for t in plan.extra_terms]
        self.sorts = {e.name: e.sort for e in plan.embeddings}
        self.raw_cols = set(comp.float_cols)
        self.params = tuple(plan.scheme.params)

        def group(keep) -> list[tuple[str, list]]:
            by: dict[str, list] = {}
            for c in plan.classes:
                if keep(c):
                    by.setdefault(c.emb, []).append(c)
            return list(by.items())

        self.active = group(lambda c: c.mode != "none")
        self.all_classes = group(lambda c: True)
        self.walks = any(c.mode == "traverse" and not c.closed for c in plan.classes)
        """Whether some class needs the result's orbit (the virtual overlay)."""
        self.fast_factory = build_fast(self, M, _FAST_HELPERS) if fast else None
        """``factory(reader, M) → applier`` generated for this rule (:mod:`.fast`), or None."""
        self.fast = None
        """The generated applier bound to :attr:`reader` (None: the generic path only)."""
        self.jit: Any = None
        """The compiled tier (:class:`.jit.Kernel`) once promoted, else None."""
        self.tier = "python" if self.fast_factory is not None else "generic"
        """Which tier runs single applications: ``"compiled"``, ``"python"`` (the
        generated Python applier; ``"python (why)"`` when the compiled tier declined the
        plan or numba is missing) or ``"generic"`` (prepare/commit only)."""
        self.countdown = 0
        """Applications left before the compiled tier is built (0: not counting)."""
        self.trial: _Trial | None = None
        """The measured promotion under way (:class:`_Trial`), else None."""
        self.rebind(reader)

    def rebind(self, reader: Reader) -> None:
        """Point the bound rule (and its generated applier) at *reader*'s views."""
        self.reader = reader
        f = self.fast_factory
        self.fast = f(reader, reader.M) if f is not None else None
        if self.jit is not None:
            py = self.fast
            self.fast = self.jit.factory(reader, reader.M, py)
            tr = self.trial
            if tr is not None:  # measuring: both appliers, re-pointed at the new views
                tr.py, tr.cc = py, self.fast
                self.fast = tr

    def promote(self, measured: bool = False) -> None:
        """Build (or reuse) the compiled tier of this rule's generated applier
        (:mod:`.jit`); a plan it does not handle, or no numba, keeps the Python tier and
        :attr:`tier` says why.  The kernel is kept with the generated factory, so every
        copy bound to another map shares it.  *measured*: the next 2 × :data:`TRIAL`
        applications alternate the two tiers and the faster is kept (:class:`_Trial`)."""
        self.countdown = 0
        f = self.fast_factory
        if f is None or self.jit is not None:
            return
        k = getattr(f, "kernel", None)
        if k is None:
            if importlib.util.find_spec("numba") is None:
                k = "numba is not installed"
            else:
                # the compiled tier imports numba (~0.3 s): only here, on first use; a
                # numba that fails to import (e.g. built for another NumPy) keeps the
                # Python tier, as a missing one does
                try:
                    jit = importlib.import_module(".jit", __package__)
                except ImportError as exc:
                    k = f"numba cannot be imported: {exc}"
                else:
                    k = jit.build_kernel(self, self.reader.M, _FAST_HELPERS)
            f.kernel = k  # type: ignore[attr-defined]
        if isinstance(k, str):
            self.tier = f"python ({k})"
            return
        self.jit = k
        self.tier = "compiled"
        if measured:
            self.trial = _Trial(self)
            self.tier = "compiled (measuring against the Python tier)"
        self.rebind(self.reader)

    def decide(self, py_ns: float, cc_ns: float) -> None:
        """End of the measured promotion: keep the compiled tier when its median time per
        application *cc_ns* is at most the Python tier's *py_ns*, else drop it (and say
        so in :attr:`tier`)."""
        self.trial = None
        if cc_ns <= py_ns:
            self.tier = "compiled"
        else:
            self.jit = None
            self.tier = (
                f"python (measured faster: {py_ns / 1000:.2f} µs per application against "
                f"{cc_ns / 1000:.2f} compiled)"
            )
        self.rebind(self.reader)

    def for_reader(self, reader: Reader) -> BoundRule:
        """A copy bound to *reader* — another map with the same storage signature (its
        compiled terms and generated factory are shared: they read the map through the
        reader passed at each call)."""
        new = object.__new__(BoundRule)
        for k in BoundRule.__slots__:
            setattr(new, k, getattr(self, k))
        if self.trial is not None:  # a copy measures on its own
            new.trial = _Trial(new)
        new.rebind(reader)
        return new


TRIAL = 16
"""Applications per tier in a measured promotion (:meth:`BoundRule.promote`)."""

_CLOCK = time.perf_counter_ns
"""The clock of measured promotions (a module attribute: tests replace it)."""


class _Trial:
    """A measured promotion: an applier (same signature as the generated ones) that
    alternates the Python tier's applier *py* and the compiled one *cc*, times each
    call with :data:`_CLOCK`, and after :data:`TRIAL` calls of each hands the medians
    to :meth:`BoundRule.decide`.  Both tiers give the same results bit for bit (the
    compiled tier's tests), so which one ran changes no map — only the time."""

    __slots__ = ("b", "cc", "clock", "n", "py", "times")

    def __init__(self, b: BoundRule) -> None:
        self.b = b
        self.py: Any = None
        self.cc: Any = None
        self.clock = _CLOCK
        self.n = 0
        self.times: tuple[list[int], list[int]] = ([], [])

    def __call__(self, hl: Any, P: Any, E: Any) -> Any:
        k = self.n & 1
        self.n += 1
        clock = self.clock
        t0 = clock()
        app = (self.cc if k else self.py)(hl, P, E)
        self.times[k].append(clock() - t0)
        py, cc = self.times
        if len(cc) >= TRIAL and self.b.trial is self:
            self.b.decide(float(np.median(py)), float(np.median(cc)))
        return app


JIT_AFTER = 200
"""Applications of a bound rule through its generated applier after which its compiled
tier (:mod:`.jit`, numba) is built — compiling costs ~0.5–2 s, repaid only by a plan
that is used; the environment variable ``GMAPREWRITE_JIT_AFTER`` (a number, or
``never``) replaces it for the process, :func:`jit_after` for a block,
``Engine(M, jit=N)`` per engine.  (The test suite runs with ``never``, so that no
test's path or cost depends on how many applications earlier tests made; the compiled
tier's own tests ask for it.)"""


def _jit_default() -> int | None:
    v = os.environ.get("GMAPREWRITE_JIT_AFTER", "").strip().lower()
    if v in ("never", "off", "none"):
        return None
    return int(v) if v.isdigit() else JIT_AFTER


_JIT: list[int | None] = [_jit_default()]


@contextmanager
def jit_after(n: int | None) -> Iterator[None]:
    """Within the block, rules bound by engines with ``jit="auto"`` (the default, the
    orbit rules' engines included) get their compiled tier after *n* applications
    (``0``: at once, ``None``: never).

    Examples
    --------
    >>> from gmaprewrite.gmap.build import polygon
    >>> from gmaprewrite.schemes.library import load_library
    >>> with jit_after(None):
    ...     eng = Engine(polygon(4))
    ...     eng.tier(load_library()["translate_vertex"])
    'python'
    """
    old = _JIT[0]
    _JIT[0] = n
    try:
        yield
    finally:
        _JIT[0] = old


#: Bound compiled plans shared by every engine (``(id(plan), storage signature)`` →
#: bound rule): a plan compiled once outside an engine — the shape plans of orbit rules
#: (:mod:`gmaprewrite.orbitrules.plans`) — is bound and its applier generated once, not
#: once per map.
_SHARED: dict[tuple[int, tuple, bool], BoundRule] = {}
_SHARED_MAX = 512


# -- application records ----------------------------------------------------------------------------
class Application:
    """What one application did: the match (dart per rule node, in ``plan.names``
    order), the created and deleted darts, and how many darts were relabelled.

    Examples
    --------
    >>> from gmaprewrite.data import Vector
    >>> from gmaprewrite.gmap.build import grid_quads
    >>> from gmaprewrite.schemes.library import load_library
    >>> eng = Engine(grid_quads(2, 1))
    >>> a = eng.apply(load_library()["fold_edge"], 0, {"w": Vector(0, -1)})
    >>> a
    <Application 'fold_edge': 2 created, 0 deleted, 2 relabelled>
    >>> a.match, a.comatch, a.created
    ({'i': 0, 'k': 1}, {'i': 0, 'k': 1, 'u': 16, 'v': 17}, [16, 17])
    """

    __slots__ = ("created", "darts", "deleted", "plan", "relabelled", "rule")

    def __init__(
        self,
        rule: str,
        plan: CompiledRule,
        darts: list[int],
        created: list[int],
        deleted: list[int],
        relabelled: int,
    ) -> None:
        self.rule = rule
        self.plan = plan
        self.darts = darts
        self.created = created
        self.deleted = deleted
        self.relabelled = relabelled

    def __repr__(self) -> str:
        return (
            f"<Application {self.rule!r}: {len(self.created)} created, {len(self.deleted)} "
            f"deleted, {self.relabelled} relabelled>"
        )

    @property
    def match(self) -> dict[Hashable, int]:
        """``{L node: dart}`` (the kernel match, Def 9)."""
        return {self.plan.names[k]: d for k, d in enumerate(self.darts[: self.plan.n_left])}

    @property
    def comatch(self) -> dict[Hashable, int]:
        """``{R node: dart of the result}``."""
        plan = self.plan
        out = {}
        dl = set(plan.deleted)
        for k in range(plan.n_left):
            if k not in dl:
                out[plan.names[k]] = self.darts[k]
        for t, k in enumerate(plan.added):
            out[plan.names[k]] = self.created[t]
        return out


class Prepared:
    """The outcome of phase 1 for one match (private to the engine): the match, the
    values of the terms (raw or not) and the writes ``(embedding, darts or
    placeholders, term id)``."""

    __slots__ = ("bound", "israw", "m", "values", "writes")

    def __init__(self, bound, m, values, israw, writes) -> None:
        self.bound = bound
        self.m = m
        self.values = values
        self.israw = israw
        self.writes = writes


# -- the engine ------------------------------------------------------------------------------------------
class Engine:
    """Applies rule schemes in place on a :class:`~gmaprewrite.gmap.store.GMap`.

    Parameters
    ----------
    M
        The embedded G-map (modified in place).
    history
        How many applications (or batches) :meth:`undo` can revert (0: none; failures
        are rolled back regardless).
    checks
        Require Theorem 4 when compiling (Theorem 1 is always required); with ``False``
        failing rules run in safe mode.
    check_overlap
        Check Lemma 2's non-overlap per match (default): a harmful overlap (different
        terms meet in one orbit, :func:`~gmaprewrite.checks.enforce.engine_overlap_is_harmful`)
        is an :class:`~.errors.OverlapError`, a harmless one is applied in safe mode.
        Without it every labelled class is propagated over its whole result orbit with
        clash detection — what the literal Def 10 + 11 do on overlapping matches.
    validate
        Validate the map once (Def 4 + Def 5) before the first application.
    fast
        Run single applications through the applier generated for the rule
        (:mod:`.fast`) when it has one (default); the generic path runs whenever the
        generated one declines, and always with ``False``.  Results are identical.
    jit
        When the generated applier gets its compiled tier (:mod:`.jit`, numba): after
        that many applications of the rule (``0``: at once), never (``None``), or
        ``"auto"`` (default): after :data:`JIT_AFTER`, or what :func:`jit_after` says
        when the rule is bound.  Results are identical to the Python tier's.

    Examples
    --------
    >>> from gmaprewrite.gmap.build import polygon
    >>> from gmaprewrite.schemes.library import load_library
    >>> from gmaprewrite.data import Vector
    >>> eng = Engine(polygon(3))
    >>> fold = load_library()["fold_edge"]
    >>> eng.can_apply(fold, 0, {"w": Vector(0, 1)}), eng.can_apply(fold, 0, {})
    (True, False)
    >>> eng.why_not(fold, 0, {}).reason
    'parameters'
    """

    def __init__(
        self,
        M: GMap,
        *,
        history: int = 1,
        checks: bool = True,
        check_overlap: bool = True,
        validate: bool = False,
        fast: bool = True,
        jit: int | str | None = "auto",
    ) -> None:
        self.M = M
        self._fast = fast
        if jit != "auto" and jit is not None and (type(jit) is not int or jit < 0):
            raise ArgumentTypeError(
                f"Engine(jit={jit!r}): give a number of applications >= 0, None or 'auto'"
            )
        self._jit = jit
        self.checks = checks
        self.check_overlap = check_overlap
        self._reader = Reader(M)
        self._plans: dict[int, tuple[RuleScheme, CompiledRule]] = {}
        self._bound: dict[int, BoundRule] = {}
        self._history: deque[Transaction] = deque(maxlen=max(0, int(history)) or None)
        self._keep = int(history) > 0
        if validate:
            problems = M.validate(limit=5)
            if problems:
                raise EngineError(
                    "the map is not an embedded G-map (Def 4, Def 5); fix it first", problems
                )

    # -- compilation ------------------------------------------------------------------------------
    def compile(self, rule: RuleScheme | CompiledRule) -> CompiledRule:
        """The compiled plan of *rule* for this map's embeddings (cached).

        Examples
        --------
        >>> from gmaprewrite.examples.objects import COL, POS, two_faces
        >>> from gmaprewrite.schemes.library import load_library
        >>> eng = Engine(GMap.from_graph(two_faces(), 2, [POS, COL]))
        >>> plan = eng.compile(load_library()["fold_edge"])      # completed with col: u, v get i.col
        >>> [e.name for e in plan.embeddings], eng.compile(load_library()["fold_edge"]) is plan
        (['pos', 'col'], True)
        """
        if isinstance(rule, CompiledRule):
            check_dimension(rule.name, rule.n, self.M.n)
            return rule
        hit = self._plans.get(id(rule))
        if hit is not None and hit[0] is rule:
            return hit[1]
        check_dimension(rule.name, rule.dimension, self.M.n)
        ours = {e.name: e for e in self.M.embeddings}
        for e in rule.embeddings:
            m = ours.get(e.name)
            if m is not None and (m.sort != e.sort or m.orbit != e.orbit):
                raise EmbeddingError(
                    f"rule {rule.name!r} declares the embedding {e} but this map's {e.name} is "
                    f"{m}: a rule applies only to maps whose embeddings have its sorts and orbit "
                    f"types (read or build the map with {e.name} of sort {e.sort}, or write the "
                    f"rule for {m.sort})"
                )
        plan = compile_rule(rule, self.M.embeddings, checks=self.checks)
        declared = [e.name for e in self.M.embeddings]
        missing = [e.name for e in plan.embeddings if e.name not in declared]
        if missing:
            raise InstantiationError(
                f"rule {plan.name!r} uses the embedding(s) {', '.join(missing)}, which this map "
                f"does not declare (it has {', '.join(declared) or 'none'})"
            )
        self._plans[id(rule)] = (rule, plan)
        return plan

    def reader(self) -> Reader:
        r = self._reader
        if not r.valid():
            r = self._reader = Reader(self.M)
        return r

    def bind(self, rule: RuleScheme | CompiledRule, R: Reader | None = None) -> BoundRule:
        """*rule* compiled and bound to this map's current storage (cached)."""
        if R is None:
            R = self.reader()
        b = self._bound.get(id(rule))
        if b is not None and b.rule is rule:
            if b.reader is R:
                return b
            if b.signature == R.storage_signature():
                b.rebind(R)
                return b
        plan = self.compile(rule)
        # without the non-overlap check every labelled class is walked with clash
        # detection (Def 11): the generated applier does exactly that when every class
        # is walked anyway ("traverse")
        fast = self._fast and (
            self.check_overlap or all(c.mode == "traverse" for c in plan.classes)
        )
        if isinstance(rule, CompiledRule):
            key = (id(plan), R.storage_signature(), self.check_overlap)
            t = _SHARED.get(key)
            if t is not None and t.plan is plan and (t.fast_factory is not None) == fast:
                b = self._bound[id(rule)] = t.for_reader(R)
                self._tiering(b)
                return b
        b = self._bound[id(rule)] = BoundRule(
            rule, plan, self.M, R, fast=fast, overlap=self.check_overlap
        )
        self._tiering(b)
        if isinstance(rule, CompiledRule):
            if len(_SHARED) >= _SHARED_MAX:
                _SHARED.clear()
            _SHARED[key] = b
        return b

    def _tiering(self, b: BoundRule) -> None:
        """Start counting *b*'s applications towards its compiled tier (or build it)."""
        after = _JIT[0] if self._jit == "auto" else self._jit
        if after is None and b.jit is not None:  # a copy of a compiled rule: not here
            b.jit = None
            b.trial = None
            b.tier = "python"
            b.rebind(b.reader)
        if b.jit is not None or b.fast_factory is None or after is None:
            b.countdown = 0
        elif after == 0:
            b.promote()
        else:
            b.countdown = after

    def tier(self, rule: RuleScheme | CompiledRule) -> str:
        """Which tier runs single applications of *rule* here (:attr:`BoundRule.tier`:
        ``"compiled"``, ``"python"``, ``"python (why not compiled)"``, ``"generic"``).

        Examples
        --------
        >>> from gmaprewrite.gmap.build import polygon
        >>> from gmaprewrite.schemes.library import load_library
        >>> Engine(polygon(4), jit=None).tier(load_library()["fold_edge"])
        'python'
        >>> Engine(polygon(4), fast=False).tier(load_library()["fold_edge"])
        'generic'
        """
        return self.bind(rule).tier

    # -- public API ---------------------------------------------------------------------------------
    def apply(
        self,
        rule: RuleScheme | CompiledRule,
        hooks: Any,
        params: Mapping[str, Any] | None = None,
    ) -> Application:
        """Apply *rule* at *hooks* (a dart, darts in ``rule.hooks`` order, or
        ``{hook node: dart}``); raises an :class:`~.errors.EngineError` and leaves the
        map unchanged when it cannot.

        Examples
        --------
        >>> from gmaprewrite.examples.objects import COL, POS, two_faces
        >>> from gmaprewrite.schemes.library import load_library
        >>> T = GMap.from_graph(two_faces(), 2, [POS, COL])
        >>> a = Engine(T).apply(load_library()["remove_edge"], T.dart("c"))
        >>> len(T), sorted(T.name(d) for d in a.comatch.values()), str(T.label(T.dart("a"), "col"))
        (10, ['c', 'd', 'i', 'j'], 'grey')
        """
        R = self._reader
        if not R.valid():
            R = self._reader = Reader(self.M)
        b = self._bound.get(id(rule))
        if b is None or b.rule is not rule or b.reader is not R:
            b = self.bind(rule, R)
        plan = b.plan
        if type(hooks) is int and len(plan.hooks) == 1:
            hl = [hooks]
        elif type(hooks) is list and len(hooks) == len(plan.hooks):
            hl = list(map(int, hooks))  # what _hook_darts does, without its type tests
        else:
            hl = self._hook_darts(plan, hooks)
        P = params if params is not None else {}
        fast = b.fast
        tx = self.M.transaction(plan.name)
        try:
            app = fast(hl, P, tx.journal.entries) if fast is not None else None
            if app is None:
                # declined before writing anything: the generic path decides
                prep = self.prepare(b, hl, P, R)
                app = self.commit(prep, tx.journal, R)
        except BaseException:
            self._rollback(tx)
            raise
        tx.commit()
        if self._keep:
            self._history.append(tx)
        n = b.countdown
        if n:
            b.countdown = n - 1
            if n == 1:
                b.promote(measured=True)
        return app

    def _rollback(self, tx: Transaction) -> None:
        """Roll *tx* back (the arrays' reader is rebuilt when something was written)."""
        wrote = len(tx.journal.entries) > 0
        tx.rollback()
        if wrote:
            self._reader = Reader(self.M)

    def can_apply(
        self, rule: RuleScheme | CompiledRule, hooks: Any, params: Mapping[str, Any] | None = None
    ) -> bool:
        """Whether :meth:`apply` would succeed (nothing is written).

        Examples
        --------
        >>> from gmaprewrite.examples.objects import COL, POS, two_faces
        >>> from gmaprewrite.schemes.library import load_library
        >>> T = GMap.from_graph(two_faces(), 2, [POS, COL])
        >>> rm = load_library()["remove_edge"]
        >>> Engine(T).can_apply(rm, T.dart("c")), Engine(T).can_apply(rm, T.dart("a"))
        (True, False)
        """
        try:
            b = self.bind(rule)
            self.prepare(b, self._hook_darts(b.plan, hooks), params or {}, self.reader())
        except EngineError:
            return False
        return True

    def why_not(
        self, rule: RuleScheme | CompiledRule, hooks: Any, params: Mapping[str, Any] | None = None
    ) -> EngineError | None:
        """The error :meth:`apply` would raise, or ``None`` (nothing is written).

        Examples
        --------
        >>> from gmaprewrite.examples.objects import COL, POS, two_faces
        >>> from gmaprewrite.schemes.library import load_library
        >>> T = GMap.from_graph(two_faces(), 2, [POS, COL])
        >>> rm, eng = load_library()["remove_edge"], Engine(T)
        >>> eng.why_not(rm, T.dart("c")) is None, eng.why_not(rm, T.dart("a")).reason
        (True, 'non-injective')
        """
        try:
            b = self.bind(rule)
            self.prepare(b, self._hook_darts(b.plan, hooks), params or {}, self.reader())
        except EngineError as exc:
            return exc
        return None

    def undo(self, k: int = 1) -> int:
        """Revert the last *k* applications (or batches); the number reverted.

        Examples
        --------
        >>> from gmaprewrite.data import BLUE
        >>> from gmaprewrite.gmap.build import grid_quads
        >>> from gmaprewrite.schemes.library import load_library
        >>> M = grid_quads(2, 1, col=BLUE); eng = Engine(M, history=2)
        >>> _ = eng.apply(load_library()["remove_edge"], 1)     # c = 1, e = 2: the inner edge
        >>> M.cell_counts(), eng.undo_depth
        ((6, 6, 1), 1)
        >>> eng.undo(), M.cell_counts(), eng.undo()
        (1, (6, 7, 2), 0)
        """
        if self.M.journal is not None:
            raise TransactionError("cannot undo while a transaction of this map is open")
        done = 0
        while done < k and self._history:
            self._history.pop().undo()
            done += 1
        self._reader = Reader(self.M)
        return done

    @property
    def undo_depth(self) -> int:
        """How many applications :meth:`undo` can still revert."""
        return len(self._history)

    # -- many applications (see .batch and .strategies) --------------------------------------
    def apply_batch(
        self, rule: Any, hooks: Any, params: Mapping[str, Any] | None = None, **kw: Any
    ):
        """:func:`gmaprewrite.engine.batch.apply_batch` on this engine."""
        from .batch import apply_batch

        return apply_batch(self, rule, hooks, params, **kw)

    def apply_once_everywhere(self, rule: Any, params: Mapping[str, Any] | None = None, **kw: Any):
        """:func:`gmaprewrite.engine.strategies.apply_once_everywhere` on this engine."""
        from .strategies import apply_once_everywhere

        return apply_once_everywhere(self, rule, params, **kw)

    def apply_all(self, rule: Any, params: Mapping[str, Any] | None = None, **kw: Any):
        """:func:`gmaprewrite.engine.strategies.apply_all` on this engine."""
        from .strategies import apply_all

        return apply_all(self, rule, params, **kw)

    def _record(self, tx: Transaction) -> None:
        if self._keep:
            self._history.append(tx)

    # -- hooks ------------------------------------------------------------------------------------------
    @staticmethod
    def _hook_darts(plan: CompiledRule, hooks: Any) -> list[int]:
        hs = plan.hooks
        if isinstance(hooks, Mapping):
            extra = [h for h in hooks if h not in hs]
            if extra:
                raise NoMatchError(
                    f"{_fmt(extra[0])} is not a hook of {plan.name!r} (hooks: "
                    f"{', '.join(map(_fmt, hs))})",
                    rule=plan.name,
                    hooks=hooks,
                )
            try:
                return [int(hooks[h]) for h in hs]
            except KeyError as exc:
                raise NoMatchError(
                    f"hook {_fmt(exc.args[0])} of {plan.name!r} has no dart",
                    rule=plan.name,
                    hooks=hooks,
                ) from None
        if isinstance(hooks, (list, tuple, np.ndarray)):
            if len(hooks) != len(hs):
                raise NoMatchError(
                    f"{plan.name!r} has {len(hs)} hook(s) ({', '.join(map(_fmt, hs))}); "
                    f"{len(hooks)} dart(s) given",
                    rule=plan.name,
                    hooks=hooks,
                )
            return [int(d) for d in hooks]
        if len(hs) != 1:
            raise NoMatchError(
                f"{plan.name!r} has {len(hs)} hooks; give one dart per hook",
                rule=plan.name,
                hooks=hooks,
            )
        return [int(hooks)]

    # -- phase 1 ------------------------------------------------------------------------------------------
    def prepare(
        self,
        b: BoundRule,
        hooks: list[int],
        P: Mapping[str, Any],
        R: Reader,
        *,
        harmless: bool = False,
    ) -> Prepared:
        """Match, check and evaluate; compute the darts to relabel.  Writes nothing.

        An overlapping match (Lemma 2) is refused only when the overlap is harmful —
        the decision of the literal ``apply_checked``
        (:func:`~gmaprewrite.checks.enforce.engine_overlap_is_harmful`); a harmless one
        is prepared again with *harmless* set: in safe mode, every labelled class
        propagated over its result orbit with clash detection (Defs 10–11)."""
        plan = b.plan
        A = R.A
        alive = R.alive
        size = self.M.high_water
        nl = plan.n_left
        m = hooks + [0] * (nl - len(hooks)) if nl > len(hooks) else hooks
        for d in hooks:
            if not (0 <= d < size and alive[d]):
                raise NoMatchError(
                    f"{plan.name!r}: hook dart {d!r} is not a live dart of the map",
                    rule=plan.name,
                    hooks=hooks,
                )
        for s, i, t in plan.walk:
            m[t] = A[i][m[s]]
        for s, i, t in plan.closes:
            if A[i][m[s]] != m[t]:
                raise self._no_match(plan, A, m, s, i, t, hooks)
        if nl > 1 and len(set(m)) != nl:
            raise self._non_injective(plan, m, hooks)
        if plan.dangling:
            raise DanglingError(
                f"{plan.name!r} cannot be applied: {plan.dangling[0].message}",
                plan.dangling,
                rule=plan.name,
                hooks=hooks,
            )
        for p in b.params:
            if p not in P:
                raise ParameterError(
                    f"rule {plan.name!r} needs the parameter ${p}; pass params={{{p!r}: ...}}",
                    rule=plan.name,
                    hooks=hooks,
                )
        # evaluation (Def 9): every term of L and R on the map before the change
        values: list[Any] = []
        israw: list[bool] = []
        safe = plan.safe or not self.check_overlap or harmless
        try:
            for raw, obj in b.evals_safe if safe else b.evals:
                if raw is not None:
                    try:
                        values.append(raw(R, m, P))
                        israw.append(True)
                        continue
                    except _NotRawValue:
                        pass
                values.append(obj(R, m, P))
                israw.append(False)
        except (GmapRewriteError, ArithmeticError, ValueError, TypeError) as exc:
            raise self._evaluation_failed(plan, exc, hooks) from exc
        # m* (Def 12): each L term equals the map's label at the matched dart
        for k, emb, j in plan.mstar:
            if not self._label_equals(R, emb, m[k], values[j], israw[j], b.sorts[emb]):
                raise self._no_mstar(plan, b, k, emb, values[j], israw[j], m, hooks)
        # non-overlap (Lemma 2): a harmful overlap raises, a harmless one runs safe
        if plan.overlap and self.check_overlap and not harmless:
            met = [
                self._check_overlap(b, R, m, dims, classes, embs, hooks)
                for dims, classes, embs in plan.overlap
            ]
            if any(met):
                return self.prepare(b, hooks, P, R, harmless=True)
        # the virtual result: relinks over the α arrays, placeholders for new darts
        if plan.n_added:
            D = m + [-2 - t for t in range(plan.n_added)]
        else:
            D = m
        ov: list[dict[int, int]] | None = None
        if plan.relinks and (safe or b.walks):
            ov = [{} for _ in range(plan.n + 1)]
            for i, r, t in plan.relinks:
                ov[i][D[r]] = D[t] if t >= 0 else _NO
        writes: list[tuple[str, list[int], int]] = []
        finite_only = not current_limits().allow_nonfinite
        for emb, classes in b.all_classes if safe else b.active:
            done: dict[int, int] | None = None
            sort = b.sorts[emb]
            for c in classes:
                j = c.term
                if finite_only and not _value_ok(values[j], israw[j], sort):
                    raise self._not_a_value(plan, c, emb, values[j], israw[j], sort, hooks)
                if not c.uniform:
                    for r, j2 in c.labelled:
                        if j2 != j and not self._values_equal(values, israw, j, j2, sort):
                            raise self._clash(plan, emb, c.labelled[0][0], r, hooks)
                if c.mode == "new" and not safe:
                    writes.append((emb, [D[r] for r in c.added], j))
                    continue
                start = D[c.nodes[0]]
                if done is not None and start in done:
                    if not self._values_equal(values, israw, done[start], j, sort):
                        raise self._clash(plan, emb, c.nodes[0], c.nodes[0], hooks)
                    continue
                if c.closed:
                    darts = [D[r] for r in c.nodes]
                elif len(c.dims) == 2:
                    i0, i1 = c.dims
                    if ov is None:
                        darts = _orbit2(A[i0], A[i1], start)
                    else:
                        darts = _orbit2_ov(A[i0], ov[i0], A[i1], ov[i1], start)
                else:
                    darts = self._orbit(A, ov, start, c.dims)
                if safe:
                    # every R node met must carry the same value (Def 11)
                    labelled_r = {D[r]: (r, jj) for cc in classes for r, jj in cc.labelled}
                    for x in darts:
                        hit = labelled_r.get(x)
                        if (
                            hit is not None
                            and hit[1] != j
                            and not self._values_equal(values, israw, hit[1], j, sort)
                        ):
                            raise self._clash(plan, emb, c.labelled[0][0], hit[0], hooks)
                if done is None:
                    done = dict.fromkeys(darts, j)
                else:
                    for x in darts:
                        done[x] = j
                writes.append((emb, darts, j))
        return Prepared(b, m, values, israw, writes)

    # failure reports -------------------------------------------------------------------------------
    def _no_match(self, plan, A, m, s, i, t, hooks) -> NoMatchError:
        M = self.M
        u, v = plan.names[s], plan.names[t]
        return NoMatchError(
            f"{plan.name!r} does not match at these hooks: following {_fmt(u)} –{i}– "
            f"{_fmt(v)} reaches dart {_fmt(M.name(A[i][m[s]]))}, but {_fmt(v)} is "
            f"matched to {_fmt(M.name(m[t]))}",
            rule=plan.name,
            hooks=hooks,
        )

    def _non_injective(self, plan, m, hooks) -> NonInjectiveError:
        seen: dict[int, int] = {}
        for k, d in enumerate(m):
            if d in seen:
                return NonInjectiveError(
                    f"{plan.name!r} does not match at these hooks: nodes "
                    f"{_fmt(plan.names[seen[d]])} and {_fmt(plan.names[k])} would both be "
                    f"dart {_fmt(self.M.name(d))} (matches are injective)",
                    rule=plan.name,
                    hooks=hooks,
                )
            seen[d] = k
        raise AssertionError("injective")  # pragma: no cover

    def _not_a_value(self, plan, c, emb, v, israw, sort, hooks) -> EvaluationFailed:
        """A written value that is no value of its sort: NaN / ±inf (or ill-typed)."""
        r, j = c.labelled[0]
        node, term = plan.names[r], plan.terms[j]
        shown = self._show(v, israw, sort)
        why = "it is not finite" if israw else sort_problem(sort, v)
        return EvaluationFailed(
            f"{plan.name!r}: the {emb} value of node {_fmt(node)} in R, {term} = {shown}, is "
            f"not a {sort} value ({why}); nothing was changed "
            "(gmaprewrite.limits.limits(allow_nonfinite=True) allows NaN and ±inf)",
            [Violation("value sort", f"{term} = {shown}", (node,), clause=emb)],
            rule=plan.name,
            hooks=hooks,
        )

    @staticmethod
    def _evaluation_failed(plan, exc: BaseException, hooks) -> EngineError:
        if isinstance(exc, EngineError):
            return exc
        msg = exc.message if isinstance(exc, GmapRewriteError) else f"{type(exc).__name__}: {exc}"
        return EvaluationFailed(
            f"{plan.name!r}: a term cannot be evaluated at these hooks (Def 9): {msg}",
            getattr(exc, "violations", ()),
            rule=plan.name,
            hooks=hooks,
        )

    def _no_mstar(self, plan, b, k, emb, v, israw, m, hooks) -> MStarError:
        M = self.M
        node = plan.names[k]
        d = m[k]
        return MStarError(
            f"{plan.name!r} is instantiated at these hooks but cannot be applied (Def 12, "
            f"Fig 37): node {_fmt(node)} requires {emb} = "
            f"{self._show(v, israw, b.sorts[emb])} but its dart {_fmt(M.name(d))} carries "
            f"{M.label(d, emb)!r}",
            [
                Violation(
                    "Def 12 m*", "instantiated label differs from the map's", (node, M.name(d))
                )
            ],
            rule=plan.name,
            hooks=hooks,
        )

    @staticmethod
    def _orbit(A, ov, start: int, dims: tuple[int, ...]) -> list[int]:
        out = [start]
        seen = {start}
        if ov is None:
            rows = [A[i] for i in dims]
            for x in out:
                for r in rows:
                    y = r[x]
                    if y not in seen and y >= 0:
                        seen.add(y)
                        out.append(y)
            return out
        pairs = [(A[i], ov[i]) for i in dims]
        for x in out:
            for r, o in pairs:
                y = o.get(x)
                if y is None:
                    y = r[x]
                if y != _NO and y not in seen:
                    seen.add(y)
                    out.append(y)
        return out

    def _map_orbit(self, A, start: int, dims: tuple[int, ...]) -> list[int]:
        """The <dims>-orbit of *start* in the map's α arrays *A* (no overlay)."""
        if len(dims) == 2:
            return _orbit2(A[dims[0]], A[dims[1]], start)
        return self._orbit(A, None, start, dims)

    def _check_overlap(self, b, R, m, dims, classes, embs, hooks) -> bool:
        """False when the L-classes hit distinct map orbits; True when they overlap
        harmlessly; an :class:`~.errors.OverlapError` when the overlap is harmful."""
        plan = b.plan
        A = R.A
        if len(classes) == 2:
            # both orbits walked in lockstep: O(the smaller one) when they are apart,
            # O(the distance between them) when they are one
            c1, c2 = classes
            mine, other = tuple(m[k] for k in c1), tuple(m[k] for k in c2)
            if len(dims) == 2:
                meet = _meets2_pair(A[dims[0]], A[dims[1]], mine[0], mine, other[0], other)
            else:
                meet = _meets_pair(A, dims, mine[0], mine, other[0], other)
            if meet:
                u, v = plan.names[c1[0]], plan.names[c2[0]]
                return self._overlap_decision(b, R, m, dims, classes, embs, hooks, u, v)
            return False
        cls_of = {}
        for ci, cl in enumerate(classes):
            for k in cl:
                cls_of[m[k]] = ci
        for ci, cl in enumerate(classes[:-1]):
            for x in self._map_orbit(A, m[cl[0]], dims):
                cj = cls_of.get(x)
                if cj is not None and cj != ci:
                    v = next(plan.names[k] for k in classes[cj] if m[k] == x)
                    u = plan.names[cl[0]]
                    return self._overlap_decision(b, R, m, dims, classes, embs, hooks, u, v)
        return False

    def _overlap_decision(self, b, R, m, dims, classes, embs, hooks, u, v) -> bool:
        """An overlap was met (nodes u and v): True when it is harmless, else the
        :class:`~.errors.OverlapError`.  The pairs of L nodes are listed as the literal
        :func:`~gmaprewrite.schemes.instantiate.overlap_violations` lists them (L's node
        order, each node against the first one of its map orbit), so that the decision
        is the literal one, cached (:func:`~gmaprewrite.checks.enforce.engine_overlap_is_harmful`).
        Runs only on an overlapping match."""
        plan = b.plan
        A = R.A
        scheme = b.rule if isinstance(b.rule, RuleScheme) else plan.scheme
        at = {m[k]: k for k in range(plan.n_left)}
        cls_of = {k: ci for ci, cl in enumerate(classes) for k in cl}
        orbit_of: dict[int, int] = {}
        for cl in classes:
            if cl[0] in orbit_of:
                continue
            for x in self._map_orbit(A, m[cl[0]], dims):
                k = at.get(x)
                if k is not None:
                    orbit_of[k] = cl[0]
        index = plan.index
        seen: dict[int, int] = {}
        pairs = []
        for node in scheme.L.nodes:
            k = index[str(node)]
            g = orbit_of[k]
            w = seen.get(g)
            if w is not None and cls_of[w] != cls_of[k]:
                pairs.append((plan.names[w], plan.names[k]))
            else:
                seen.setdefault(g, k)
        if engine_overlap_is_harmful(scheme, tuple(self.M.embeddings), embs, tuple(pairs)):
            raise self._overlap(plan, u, v, dims, embs, hooks)
        return True

    @staticmethod
    def _overlap(plan, u, v, dims, embs, hooks) -> OverlapError:
        o = "⟨" + " ".join(map(str, dims)) + "⟩"
        return OverlapError(
            f"{plan.name!r} overlaps at these hooks (Lemma 2): nodes {_fmt(u)} and "
            f"{_fmt(v)} are in different {o}-orbits of L but their darts are in one "
            f"{o}-orbit of the map, so the extension would merge them "
            f"({', '.join(embs)})",
            [Violation("Lemma 2 non-overlap", "two L-orbits hit one map orbit", (u, v))],
            rule=plan.name,
            hooks=hooks,
        )

    @staticmethod
    def _values_equal(values, israw, j1: int, j2: int, sort: str = "") -> bool:
        a, b = values[j1], values[j2]
        if israw[j1] == israw[j2]:
            return a == b
        if israw[j1]:
            a = to_value(sort, a)
        else:
            b = to_value(sort, b)
        return a == b

    def _clash(self, plan, emb, r1, r2, hooks) -> PropagationClash:
        u, v = plan.names[r1], plan.names[r2]
        return PropagationClash(
            f"{plan.name!r} cannot be instantiated at these hooks (Def 11): nodes {_fmt(u)} and "
            f"{_fmt(v)} of R end up in one {emb}-orbit of the result with different values, so "
            "the propagation does not exist (paper Figs 35, 40)",
            [Violation("Def 11 propagation", f"two {emb} values in one orbit", (u, v), clause=emb)],
            rule=plan.name,
            hooks=hooks,
        )

    @staticmethod
    def _show(v, israw, sort):
        return repr(to_value(sort, v)) if israw else repr(v)

    def _label_equals(self, R: Reader, emb: str, d: int, v: Any, israw: bool, sort: str) -> bool:
        raw = R.raw.get(emb)
        if raw is not None and israw:
            mask, rows = raw
            if not mask[d]:
                return False
            if len(rows) == 1 and sort == "real":
                return rows[0][d] == v
            return tuple(r[d] for r in rows) == tuple(v)
        lab = R.cols[emb].get(d)
        if lab is None:
            return False
        return lab == (to_value(sort, v) if israw else v)

    # -- phase 2 ------------------------------------------------------------------------------------------
    def commit(self, prep: Prepared, journal: Journal, R: Reader) -> Application:
        """Write a prepared application (journalled)."""
        b = prep.bound
        plan = b.plan
        M = self.M
        m = prep.m
        E = journal.entries
        deleted: list[int] = []
        if plan.deleted:
            deleted = sorted(m[k] for k in plan.deleted)
            self._delete(deleted, journal, R)
        created: list[int] = []
        if plan.n_added:
            created, R = self._allocate(plan.n_added, journal, R)
        A = R.A
        D = m + created
        if plan.relinks:
            nl = plan.n_left
            for i, r, t in plan.relinks:
                d = D[r]
                if r < nl:  # created darts are restored with their slots
                    E.append(("alpha", i, d, A[i][d]))
                A[i][d] = D[t] if t >= 0 else _NO
        relabelled = 0
        values, israw = prep.values, prep.israw
        for emb, darts, j in prep.writes:
            olds = darts
            if created:
                olds = [x for x in darts if x >= 0]
                darts = [x if x >= 0 else created[-2 - x] for x in darts]
            relabelled += len(darts)
            R = self._write(R, emb, darts, values[j], israw[j], b.sorts[emb], journal, olds)
        M.clear_caches()
        return Application(plan.name, plan, D, created, deleted, relabelled)

    def _write(
        self,
        R: Reader,
        emb: str,
        darts: list[int],
        v: Any,
        israw: bool,
        sort: str,
        journal: Journal,
        olds: list[int] | None = None,
    ) -> Reader:
        """Set *emb* to *v* at *darts*, journalling the old values of *olds* (default: all;
        darts created by this application are restored with their slots)."""
        if olds is None:
            olds = darts
        raw = R.raw.get(emb)
        if raw is not None and israw and _raw_ok(v):
            mask, rows = raw
            if olds:  # journalled before the write
                journal.entries.append(
                    (
                        "raw",
                        emb,
                        olds,
                        [mask[x] for x in olds],
                        [tuple([r[x] for r in rows]) for x in olds],
                    )
                )
            if len(rows) == 1:
                r0 = rows[0]
                for x in darts:
                    r0[x] = v
                    mask[x] = True
            elif len(rows) == 2:
                r0, r1 = rows
                v0, v1 = v
                for x in darts:
                    r0[x] = v0
                    r1[x] = v1
                    mask[x] = True
            elif len(rows) == 3:
                r0, r1, r2 = rows
                v0, v1, v2 = v
                for x in darts:
                    r0[x] = v0
                    r1[x] = v1
                    r2[x] = v2
                    mask[x] = True
            else:
                for x in darts:
                    for r, c in zip(rows, v):
                        r[x] = c
                    mask[x] = True
            return R
        col = self.M.lowlevel().column(emb)
        obj = to_value(sort, v) if israw else v
        arr = np.asarray(darts, dtype=np.int64)
        journal.entries.append(Journal.cells_entry(self.M, emb, olds))
        col.set(arr, obj)
        if not R.valid():
            R = self._reader = Reader(self.M)
        return R

    def _delete(self, darts: list[int], journal: Journal, R: Reader) -> None:
        """Delete *darts* like :meth:`GMap.delete_darts` (journalled)."""
        self.M.lowlevel().release_slots(darts, journal.entries)

    def _allocate(self, k: int, journal: Journal, R: Reader) -> tuple[list[int], Reader]:
        """Create *k* darts like :meth:`GMap.add_darts` (free slots first; journalled)."""
        ds = self.M.lowlevel().take_slots(k, journal.entries)
        if not R.valid():  # the arrays grew
            R = self._reader = Reader(self.M)
        return ds, R


_FAST_HELPERS = {
    "_App": Application,
}


def apply_rule(
    M: GMap,
    rule: RuleScheme | CompiledRule,
    hooks: Any,
    params: Mapping[str, Any] | None = None,
    **engine_options: Any,
) -> Application:
    """One application of *rule* to *M* at *hooks*, in place (a one-shot :class:`Engine`).

    Examples
    --------
    >>> from gmaprewrite.gmap.build import polygon
    >>> from gmaprewrite.schemes.library import load_library
    >>> from gmaprewrite.data import Vector
    >>> M = polygon(4)
    >>> apply_rule(M, load_library()["fold_edge"], 0, {"w": Vector(0, 1)}).created
    [8, 9]
    >>> M.cell_counts()
    (5, 5, 1)
    """
    return Engine(M, history=0, **engine_options).apply(rule, hooks, params)
