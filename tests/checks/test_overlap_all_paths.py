"""Overlap enforcement on every application path (issue 15 item 3): the literal
``apply_checked``, the engine (``Engine.apply``, its generated appliers and generic
path, and the per-match batch path) and the front door (``gr.apply``, checked and
literal) refuse exactly the same overlapping matches — the harmful ones, decided once
(:func:`gmaprewrite.checks.enforce.engine_overlap_is_harmful`).

On random maps, every overlapping match of the library rules is counted: each refused
one fails under ``unchecked=True`` or, failing that, is proven harmful in the free
algebra at the same match (different terms for some values); each accepted one gives an
embedded G-map on every path, the engine's equal to the literal one up to dart names.
"""

from __future__ import annotations

import random

import numpy as np
import pytest

import gmaprewrite as gr
from gmaprewrite.category import find_matches, is_isomorphic
from gmaprewrite.checks import apply_checked, match_violations, rule_report_for
from gmaprewrite.checks.overlap import match_overlap_violations
from gmaprewrite.checks.schemes import completed_scheme, labelled_embeddings
from gmaprewrite.data import Vector
from gmaprewrite.engine import Engine, OverlapError
from gmaprewrite.engine import apply_batch as engine_batch
from gmaprewrite.errors import GmapRewriteError, UnsafeRuleError
from gmaprewrite.gmap.store import GMap

from .test_overlap_enforcement import (
    SCHEMES,
    _fails,
    _fails_free,
    _params,
    _pillow,
    _random_map,
)


def _store(G) -> GMap:
    return GMap.from_graph(G.graph, G.dimension, G.embeddings)


def _hooks(s, M: GMap, m) -> dict:
    return {h: M.dart(m.node(h)) for h in s.hooks}


def _engine(s, G, m) -> tuple[str, GMap]:
    """``"applied"`` / ``"refused"`` / ``"failed"`` by ``Engine.apply`` on a fresh store
    (fast appliers on), and the store."""
    M = _store(G)
    try:
        Engine(M).apply(s, _hooks(s, M, m), _params(s))
    except OverlapError:
        return "refused", M
    except GmapRewriteError:
        return "failed", M
    return "applied", M


def _generic(s, G, m) -> str:
    """The same through the generic path only (no generated applier)."""
    M = _store(G)
    try:
        Engine(M, fast=False).apply(s, _hooks(s, M, m), _params(s))
    except OverlapError:
        return "refused"
    except GmapRewriteError:
        return "failed"
    return "applied"


def _batch(s, G, m) -> str:
    """One match as a batch (the numpy path falls back to the per-match decision)."""
    M = _store(G)
    hooks = _hooks(s, M, m)
    rows = np.array([[hooks[h] for h in s.hooks]], dtype=np.int64)
    at = rows[:, 0] if len(s.hooks) == 1 else rows
    try:
        r = engine_batch(Engine(M), s, at, _params(s), skip=frozenset())
    except OverlapError:
        return "refused"
    except GmapRewriteError:
        return "failed"
    return "applied" if r.applied == 1 else f"skipped {r.skipped}"


def _front_door(s, G, m) -> str:
    M = _store(G)
    at = {h: M.name(d) for h, d in _hooks(s, M, m).items()}
    try:
        gr.apply(s, M, at, _params(s))
    except (UnsafeRuleError, OverlapError):
        return "refused"
    except GmapRewriteError:
        return "failed"
    assert M.validate() == []
    return "applied"


def _literal(s, G, m) -> str:
    try:
        apply_checked(s, G, m, _params(s))
    except UnsafeRuleError:
        return "refused"
    except GmapRewriteError:
        return "failed"
    return "applied"


def test_the_pillow_edge_flip_applies_on_every_path() -> None:
    G = _pillow()
    s = next(x for x in SCHEMES if x.name == "flip_flap")
    ms = list(find_matches(s.L.unlabelled(), G.graph))
    assert ms
    for m in ms:
        assert match_overlap_violations(s, G, m)
        verdict, M = _engine(s, G, m)
        assert verdict == "applied" and M.validate() == []
        assert _generic(s, G, m) == _batch(s, G, m) == _front_door(s, G, m) == "applied"
        H = apply_checked(s, G, m).H
        assert is_isomorphic(M.to_graph().unlabelled(), H.unlabelled())


def test_overlaps_are_refused_alike_on_every_path() -> None:
    rng = random.Random(1515)
    counts = dict.fromkeys(
        [
            "refused, fails unchecked",
            "refused, harmful in the free algebra",
            "accepted",
            "accepted, a labelled embedding overlaps",
        ],
        0,
    )
    for _ in range(20):
        G = _random_map(rng)
        for s in SCHEMES:
            if not rule_report_for(s, G).safe:
                continue  # refused whatever the match (Thm 4): not an overlap question
            for m in find_matches(s.L.unlabelled(), G.graph, limit=30):
                if not match_overlap_violations(s, G, m):
                    continue
                mv = match_violations(s, G, m)
                if any(v.condition == "dangling" for v in mv):
                    continue
                literal = _literal(s, G, m)
                engine, M = _engine(s, G, m)
                paths = {
                    "engine": engine,
                    "generic": _generic(s, G, m),
                    "batch": _batch(s, G, m),
                    "front door": _front_door(s, G, m),
                }
                if literal == "failed":
                    # no extended match m* (Fig 37): every path fails, none writes
                    assert set(paths.values()) == {"failed"}, (s.name, m, paths)
                    continue
                assert set(paths.values()) == {literal}, (s.name, m.node_map, literal, paths)
                if literal == "refused":
                    assert mv
                    if _fails(s, G, m):
                        counts["refused, fails unchecked"] += 1
                    else:
                        assert _fails_free(s, G, m), (s.name, m)
                        counts["refused, harmful in the free algebra"] += 1
                    continue
                counts["accepted"] += 1
                embs = labelled_embeddings(completed_scheme(s, G.embeddings)[0])
                if match_overlap_violations(s, G, m, embs):
                    counts["accepted, a labelled embedding overlaps"] += 1
                assert M.validate() == [], (s.name, m)
                H = apply_checked(s, G, m, _params(s)).H
                assert is_isomorphic(M.to_graph().unlabelled(), H.unlabelled()), (s.name, m)
    print(counts)
    assert counts["refused, fails unchecked"] > 0
    assert counts["accepted, a labelled embedding overlaps"] > 0


def test_a_harmful_overlap_is_refused_by_the_engine_before_any_write() -> None:
    from gmaprewrite.examples.negative import fig40

    ex = fig40()  # face stretching on a triangle: p.pos - $v and q.pos + $v meet
    s, G = ex.rule, ex.gmap()
    M = _store(G)
    before = M.to_graph()
    hooks = {h: M.dart(d) for h, d in ex.match.items()}
    with pytest.raises(OverlapError):
        Engine(M).apply(s, hooks, {"v": Vector(1, 0)})
    assert M.to_graph() == before
    assert not Engine(M).can_apply(s, hooks, {"v": Vector(1, 0)})
    assert Engine(M).why_not(s, hooks, {"v": Vector(1, 0)}).reason == "overlap"
