"""Pre-conditions of orbit rules: what the matched map must be for the rule to mean
what it says (Loop subdivision: a triangle mesh).

An orbit rule matches *any* orbit of its orbit type, so a rule written for some maps
(Loop's weights are those of a triangle mesh) also matches others, where it gives a
G-map that is not what its name says (Loop on a quad mesh: faces split the wrong way).
A rule states such a domain with ``requires`` (``OrbitRule(requires=…)``, a
``requires`` line of a ``.orules`` rule); every application path checks it on the
matched orbits **before any write** and refuses with
:class:`~gmaprewrite.errors.PreconditionError` (the rule, the condition, and one
:class:`~gmaprewrite.errors.Violation` per offending face or dart).
:func:`precondition_violations` returns those violations without applying.

========================== ==================================================================
condition                  holds when
========================== ==================================================================
``faces K``                every face (⟨0 1⟩-orbit) meeting the matched orbits is a closed
                           K-gon: 2K darts, none of them 0-free or 1-free
``triangles``, ``quads``   ``faces 3``, ``faces 4``
``closed``                 no dart of the matched orbits is i-free, for every i in 0 … n
``closed I J …``           the same for the dimensions listed only
========================== ==================================================================

"The matched orbits" are the hook orbits of one application, of every application of a
batch, and the whole map for ``apply_everywhere``.  Pre-conditions are not the safety
conditions of Theorem 1 (a rule that meets those gives a G-map everywhere): they are
checked whatever the safety flag (``check=False``, ``unsafe=True``) says.

Examples
--------
>>> from gmaprewrite.gmap.build import grid_quads, polygon
>>> from gmaprewrite.orbitrules import load_orbit_library
>>> loop = load_orbit_library()["loop_subdivision"]
>>> loop.requires
(Precondition(kind='faces', values=(3,)),)
>>> precondition_violations(loop, polygon(3), [0])
[]
>>> [str(v) for v in precondition_violations(loop, grid_quads(2, 1), [0])]
['[pre-condition / triangles] the face of dart 0 has 4 sides, not 3', '[pre-condition / triangles] the face of dart 8 has 4 sides, not 3']
>>> require_preconditions(loop, grid_quads(2, 1), [0])
Traceback (most recent call last):
...
gmaprewrite.errors.PreconditionError: orbit rule 'loop_subdivision' requires triangles (every face it meets is a closed triangle); 2 faces are not, e.g. the face of dart 0 has 4 sides, not 3; nothing was applied
  - [pre-condition / triangles] the face of dart 0 has 4 sides, not 3
  - [pre-condition / triangles] the face of dart 8 has 4 sides, not 3
"""

from __future__ import annotations

import re
from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..errors import PreconditionError, RuleError, Violation

__all__ = [
    "LIMIT",
    "Precondition",
    "meets_preconditions",
    "precondition_violations",
    "require_preconditions",
]

#: violations kept (the message gives the total)
LIMIT = 20

#: the names of ``faces K`` for small K
_FACE_NAMES = {3: "triangles", 4: "quads"}
_KINDS = ("faces", "closed")
#: matched darts beyond which a map (:class:`~gmaprewrite.gmap.GMap`) is checked with
#: its vectorised orbit labels instead of orbit by orbit
_VECTOR_FROM = 4096


@dataclass(frozen=True)
class Precondition:
    """One pre-condition: ``kind`` ``"faces"`` (``values = (K,)``) or ``"closed"``
    (``values`` = the dimensions, empty for all).

    Examples
    --------
    >>> Precondition.parse("triangles"), Precondition.parse("closed 0 1").text()
    (Precondition(kind='faces', values=(3,)), 'closed 0 1')
    >>> Precondition.parse("faces 5").describe(2)
    'every face it meets is a closed pentagon (5 sides)'
    >>> Precondition.parse("convex")
    Traceback (most recent call last):
    ...
    gmaprewrite.errors.RuleError: unknown pre-condition 'convex'; write 'triangles', 'quads', 'faces K' or 'closed' (optionally with dimensions, 'closed 2')
    """

    kind: str
    values: tuple[int, ...] = ()

    @classmethod
    def parse(cls, text: str) -> Precondition:
        """The pre-condition written *text* (as after ``requires`` in ``.orules``)."""
        words = str(text).split()
        head, rest = (words[0], words[1:]) if words else ("", [])
        for k, name in _FACE_NAMES.items():
            if head == name:
                if rest:
                    raise RuleError(f"'{name}' takes no number (it is 'faces {k}')")
                return cls("faces", (k,))
        if head not in _KINDS:
            raise RuleError(
                f"unknown pre-condition {str(text).strip()!r}; write 'triangles', 'quads', "
                "'faces K' or 'closed' (optionally with dimensions, 'closed 2')"
            )
        nums = []
        for w in rest:
            if not re.fullmatch(r"[0-9]{1,6}", w):
                raise RuleError(f"pre-condition {head}: {w!r} is not a natural number")
            nums.append(int(w))
        if head == "faces" and (len(nums) != 1 or nums[0] < 1):
            raise RuleError("write 'faces K' with the number of sides K ≥ 1, e.g. 'faces 3'")
        if head == "closed" and len(set(nums)) != len(nums):
            raise RuleError(f"pre-condition closed: a dimension is listed twice in {text!r}")
        return cls(head, tuple(nums) if head == "faces" else tuple(sorted(nums)))

    def text(self) -> str:
        """The ``.orules`` spelling (``parse`` reads it back)."""
        if self.kind == "faces":
            return _FACE_NAMES.get(self.values[0], f"faces {self.values[0]}")
        return " ".join(["closed", *map(str, self.values)])

    def describe(self, dimension: int) -> str:
        """What the condition asks, in words."""
        if self.kind == "faces":
            k = self.values[0]
            poly = {1: "1-gon", 2: "2-gon", 3: "triangle", 4: "quad", 5: "pentagon"}
            return f"every face it meets is a closed {poly.get(k, f'{k}-gon')}" + (
                f" ({k} sides)" if k >= 5 else ""
            )
        dims = self.values or tuple(range(dimension + 1))
        return f"no dart it matches is free in dimension {', '.join(map(str, dims))}"

    def problems(self, dimension: int) -> list[str]:
        """Why the condition makes no sense for a rule of *dimension* (empty: fine)."""
        if self.kind == "faces" and dimension < 1:
            return ["faces are ⟨0 1⟩-orbits: a rule of dimension 0 has none"]
        bad = [i for i in self.values if self.kind == "closed" and i > dimension]
        if bad:
            return [f"closed {' '.join(map(str, bad))}: the dimensions are 0..{dimension}"]
        return []


def as_precondition(p: Precondition | str) -> Precondition:
    """*p* itself, or its text parsed."""
    return p if isinstance(p, Precondition) else Precondition.parse(p)


# -- where: the matched darts -------------------------------------------------------------------
def _is_store(view: Any) -> bool:
    return hasattr(view, "lowlevel")


def _hook_darts(hooks: Any) -> list[Any]:
    """The hook darts of one application (``{hook: dart}`` or a sequence), of a batch
    (``{hook: array}``) or ``None`` (every orbit)."""
    if hooks is None:
        return []
    vals = list(hooks.values()) if isinstance(hooks, Mapping) else hooks
    if isinstance(vals, np.ndarray) or not isinstance(vals, Iterable) or isinstance(vals, str):
        vals = [vals]
    out: list[Any] = []
    for v in vals:
        if isinstance(v, np.ndarray):
            out += v.ravel().tolist()
        elif isinstance(v, (list, tuple)):
            out += list(v)
        else:
            out.append(v)
    return out


def _name(view: Any, d: Any) -> Any:
    return view.name(d) if _is_store(view) else d


# -- the checks -----------------------------------------------------------------------------------
def _faces_violation(view: Any, p: Precondition, d: Any, size: int, free: Any) -> Violation:
    k = p.values[0]
    nm = _name(view, d)
    if free is not None:
        x, i = free
        msg = f"the face of dart {nm} is open: dart {_name(view, x)} is {i}-free"
    else:
        msg = f"the face of dart {nm} has {size // 2} sides, not {k}"
    details: tuple[tuple[str, Any], ...] = (("dart", nm), ("darts", size))
    if free is None:
        details += (("sides", size // 2),)
    return Violation("pre-condition", msg, (nm,), clause=p.text(), details=details)


def _closed_violation(view: Any, p: Precondition, d: Any, i: int) -> Violation:
    nm = _name(view, d)
    return Violation(
        "pre-condition",
        f"dart {nm} is {i}-free",
        (nm,),
        clause=p.text(),
        details=(("dart", nm), ("dimension", i)),
    )


def _local(rule: Any, view: Any, p: Precondition, darts: list[Any]) -> tuple[list[Violation], int]:
    """Orbit by orbit (small matches; literal graphs); the same violations, in the same
    order (by dart), as :func:`_vectorised`."""
    matched: set[Any] = set()
    for h in darts:
        matched.update(view.orbit(h, rule.orbit))
    found: list[tuple[Any, Violation]] = []
    if p.kind == "faces":
        seen: set[Any] = set()
        for d in matched:
            if d in seen:
                continue
            face = sorted(view.orbit(d, (0, 1)), key=_order)
            seen.update(face)
            free = next(((x, i) for x in face for i in (0, 1) if view.alpha(x, i) == x), None)
            if free is not None or len(face) != 2 * p.values[0]:
                found.append((_order(face[0]), _faces_violation(view, p, face[0], len(face), free)))
    else:
        dims = p.values or tuple(range(rule.dimension + 1))
        for d in matched:
            for i in dims:
                if view.alpha(d, i) == d:
                    found.append(((_order(d), i), _closed_violation(view, p, d, i)))
    found.sort(key=lambda kv: kv[0])
    return [v for _k, v in found[:LIMIT]], len(found)


def _order(d: Any) -> Any:
    return (0, int(d), "") if isinstance(d, (int, np.integer)) else (1, 0, repr(d))


def _vectorised(
    rule: Any, M: Any, p: Precondition, darts: list[Any] | None
) -> tuple[list[Violation], int]:
    """On the store's orbit labels, for the whole map (``darts=None``) or many hooks."""
    live = M.darts().astype(np.int64)
    A = M.alphas()
    if darts is None:
        region = live
    else:
        ids = M.orbit_ids(rule.orbit)
        keep = np.zeros(M.high_water, dtype=bool)
        keep[ids[np.asarray(darts, dtype=np.int64)]] = True
        region = live[keep[ids[live]]]
    out: list[Violation] = []
    if p.kind == "faces":
        fid = M.orbit_ids((0, 1)).astype(np.int64)
        sizes = np.bincount(fid[live], minlength=M.high_water)
        # per face, its smallest dart that is 0- or 1-free (0 first), as _local finds it
        loose0 = (A[0, live] == live) | (A[0, live] < 0)
        loose = loose0 | (A[1, live] == live) | (A[1, live] < 0)
        cand, cdim = live[loose], np.where(loose0[loose], 0, 1)
        of, first = np.unique(fid[cand], return_index=True)  # first: the smallest dart
        free = np.full(M.high_water, -1, dtype=np.int64)
        free_dim = np.full(M.high_water, -1, dtype=np.int64)
        free[of] = cand[first]
        free_dim[of] = cdim[first]
        faces = np.unique(fid[region])
        bad = faces[(sizes[faces] != 2 * p.values[0]) | (free[faces] >= 0)]
        for f in bad[:LIMIT].tolist():
            fr = (int(free[f]), int(free_dim[f])) if free[f] >= 0 else None
            out.append(_faces_violation(M, p, f, int(sizes[f]), fr))
        return out, len(bad)
    dims = p.values or tuple(range(rule.dimension + 1))
    hits = [(region[(A[i, region] == region) | (A[i, region] < 0)], i) for i in dims]
    total = sum(len(h) for h, _ in hits)
    pairs = sorted((int(d), i) for h, i in hits for d in h[:LIMIT].tolist())
    out = [_closed_violation(M, p, d, i) for d, i in pairs[:LIMIT]]
    return out, total


def _check(rule: Any, view: Any, hooks: Any) -> list[tuple[Precondition, list[Violation], int]]:
    requires = getattr(rule, "requires", ())
    if not requires:
        return []
    darts = None if hooks is None else _hook_darts(hooks)
    store = _is_store(view)
    if not store and darts is None:
        darts = list(view.darts)  # a literal GMapGraph: its darts (a property)
    whole = darts is None or (store and len(rule.orbit) == rule.dimension + 1 and len(darts) > 0)
    out = []
    for p in requires:
        if store and (whole or len(darts or ()) > _VECTOR_FROM):
            vs, total = _vectorised(rule, view, p, darts)
        else:
            vs, total = _local(rule, view, p, darts or [])
        if total:
            out.append((p, vs, total))
    return out


def precondition_violations(rule: Any, M: Any, hooks: Any = None) -> list[Violation]:
    """Every violation of *rule*'s pre-conditions (``rule.requires``) on the orbits it
    would match: at *hooks* (``{hook: dart}`` or darts of one application, ``{hook:
    array}`` of a batch) or, with ``None``, everywhere.  At most :data:`LIMIT` per
    condition; empty when the rule may be applied.  *M* is a
    :class:`~gmaprewrite.gmap.GMap` (darts are indices) or a literal
    :class:`~gmaprewrite.gmap.GMapGraph` (darts are names)."""
    return [v for _p, vs, _n in _check(rule, M, hooks) for v in vs]


def meets_preconditions(rule: Any, M: Any, hooks: Any = None) -> bool:
    """True when :func:`precondition_violations` is empty."""
    return not _check(rule, M, hooks)


def require_preconditions(rule: Any, M: Any, hooks: Any = None) -> None:
    """Raise :class:`~gmaprewrite.errors.PreconditionError` unless *rule*'s
    pre-conditions hold where it would be applied (see :func:`precondition_violations`);
    every application path calls it before any write."""
    failed = _check(rule, M, hooks)
    if not failed:
        return
    p, vs, total = failed[0]
    what = "faces are" if p.kind == "faces" else "darts are"
    if total == 1:
        what = "face is" if p.kind == "faces" else "dart is"
    violations = [v for _p, ws, _n in failed for v in ws]
    raise PreconditionError(
        f"orbit rule {rule.name!r} requires {p.text()} ({p.describe(rule.dimension)}); "
        f"{total} {what} not, e.g. {vs[0].message}; nothing was applied",
        violations,
        rule=rule.name,
        condition=p.text(),
    )
