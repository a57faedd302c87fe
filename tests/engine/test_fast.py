"""The generated appliers (engine.fast) against the generic path: bit-identical maps,
journals that undo to the same bytes, and the same failures (the generated applier
declines, the generic path reports)."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from gmaprewrite.data import Point, Vector
from gmaprewrite.engine import Engine, EngineError
from gmaprewrite.engine.fast import _Gen, _meets2
from gmaprewrite.gmap.build import disjoint_union, grid_quads, polygon
from gmaprewrite.gmap.store import GMap
from gmaprewrite.orbitrules import load_orbit_library
from gmaprewrite.orbitrules.engine import _prepare
from gmaprewrite.orbitrules.plans import _plans_here, _shape
from gmaprewrite.schemes.library import load_library

from ..orbitrules._kit import cubes_row, sewing_pairs
from ._kit import PALETTE_FLOAT, colour_faces, same_snapshot, snapshot
from .test_vs_literal import PARAMS, fixed_maps, paper_maps, usable

LIB = load_library()
OLIB = load_orbit_library()

#: the paper's small rules on float columns: these must get a generated applier
FAST_RULES = ("translate_vertex", "remove_edge", "fold_edge", "triangulate_4", "face_stretch")


def run(M: GMap, rule, hooks, P, fast: bool, history: int = 1):
    eng = Engine(M, checks=False, fast=fast, history=history)
    try:
        app = eng.apply(rule, hooks, P)
    except EngineError as exc:
        return eng, (type(exc), exc.reason, str(exc))
    return eng, (app.darts, app.created, app.deleted, app.relabelled)


def same_both_ways(M0: GMap, rule, hooks, P) -> str:
    A, B = M0.copy(), M0.copy()
    ea, ra = run(A, rule, hooks, P, fast=True)
    eb, rb = run(B, rule, hooks, P, fast=False)
    assert ra == rb, (rule.name, hooks, ra, rb)
    assert same_snapshot(snapshot(A), snapshot(B)), (rule.name, hooks)
    ea.undo()
    eb.undo()
    assert same_snapshot(snapshot(A), snapshot(M0)), (rule.name, hooks, "fast undo")
    assert same_snapshot(snapshot(B), snapshot(M0)), (rule.name, hooks, "generic undo")
    return "fail" if isinstance(ra[0], type) else "apply"


def test_the_small_rules_get_a_generated_applier():
    M = colour_faces(grid_quads(3, 3), PALETTE_FLOAT)
    eng = Engine(M)
    for name in FAST_RULES:
        assert eng.bind(LIB[name]).fast is not None, name
    # safe mode and engines without the non-overlap check use the generic path only
    assert Engine(M, check_overlap=False).bind(LIB["fold_edge"]).fast is None
    assert Engine(M, checks=False).bind(LIB["remove_edge_inconsistent"]).fast is None
    assert Engine(M, fast=False).bind(LIB["fold_edge"]).fast is None


def test_fast_equals_generic_on_every_rule_and_many_hooks():
    outcomes = set()
    for M0 in fixed_maps():
        for name in usable("paper"):
            rule = LIB[name]
            P = {p: PARAMS[p] for p in rule.params}
            darts = M0.darts().tolist()
            if len(rule.hooks) == 1:
                cands = [[d] for d in darts[:: max(1, len(darts) // 10)]]
            else:
                few = darts[:: max(1, len(darts) // 5)]
                cands = [[a, b] for a in few for b in few if a != b]
            for hooks in cands:
                outcomes.add((name, same_both_ways(M0, rule, hooks, P)))
    for name in FAST_RULES:
        assert (name, "apply") in outcomes, name
        assert name == "translate_vertex" or (name, "fail") in outcomes, name


@given(st.data())
def test_fast_equals_generic_on_random_maps(data):
    M = data.draw(paper_maps(), label="map")
    name = data.draw(st.sampled_from(usable("paper")), label="rule")
    rule = LIB[name]
    darts = M.darts().tolist()
    hooks = [data.draw(st.sampled_from(darts)) for _ in rule.hooks]
    same_both_ways(M, rule, hooks, {p: PARAMS[p] for p in rule.params})


def test_declined_cases_fall_back_to_the_generic_path():
    fold = LIB["fold_edge"]
    M = polygon(4)
    # missing and non-float parameters, non-finite values, a dead hook
    for P, hook in (
        ({}, 0),
        ({"w": Vector(float("inf"), 0.0)}, 0),
        ({"w": Point(1, 2)}, 0),
        ({"w": 3}, 0),
        ({"w": Vector(0, 1)}, 99),
    ):
        same_both_ways(M, fold, [hook], P)
    # a NaN value is not stored raw: declined, nothing journalled or written
    before = snapshot(M)
    entries: list = []
    fast = Engine(M).bind(fold).fast
    assert fast([0], {"w": Vector(float("nan"), 0.0)}, entries) is None
    assert entries == [] and same_snapshot(before, snapshot(M))


def test_a_deleted_slot_as_hook_is_refused_alike():
    """The generated appliers skip the liveness test of a hook whose label they test
    (a deleted slot has none: deleting clears the labels, set_labels refuses such
    slots): a deleted slot as hook still declines before any write, and the generic
    path reports it, for every rule — hooks on the deleted component, beside live ones."""
    base = colour_faces(disjoint_union(grid_quads(2, 2), polygon(4)), PALETTE_FLOAT)
    gone = list(range(32, 40))  # the square's own component: no dangling link
    base.delete_darts(gone)
    assert all(not base.is_labelled(d, "col") for d in gone)
    skipped = 0
    for name in usable("paper"):
        rule = LIB[name]
        P = {p: PARAMS[p] for p in rule.params}
        src = Engine(base.copy(), checks=False).bind(rule).fast_factory
        skipped += src is not None and "alive[m0]" not in src.source
        for d in (32, 35, 39):
            hooks = [d] if len(rule.hooks) == 1 else [0, d]
            assert same_both_ways(base, rule, hooks, P) == "fail", (name, hooks)
            if len(rule.hooks) > 1:
                assert same_both_ways(base, rule, [d, 1], P) == "fail", (name, d)
    assert skipped >= len(FAST_RULES)  # the small rules test their hooks' labels


def test_growth_and_recycled_slots():
    """Applications that grow the arrays (generic path) and reuse free slots (fast)."""
    fold, rm = LIB["fold_edge"], LIB["remove_edge"]
    A = colour_faces(grid_quads(2, 2), PALETTE_FLOAT)
    B = A.copy()
    ea, eb = Engine(A, history=0), Engine(B, history=0, fast=False)
    P = {"w": Vector(0.0, -0.5)}
    for k in range(40):
        for eng in (ea, eb):
            eng.apply(fold, 0, P)
        assert same_snapshot(snapshot(A), snapshot(B)), k
    for eng in (ea, eb):
        eng.apply(rm, 1)
    for k in range(3):
        for eng in (ea, eb):
            eng.apply(fold, 0, P)  # takes the slots remove_edge freed
        assert same_snapshot(snapshot(A), snapshot(B)), k
    assert A.is_valid()


def test_named_maps():
    from gmaprewrite.examples.objects import COL, POS, two_faces

    T = GMap.from_graph(two_faces(), 2, [POS, COL])
    assert T._names is not None
    same_both_ways(T, LIB["remove_edge"], [T.dart("c")], {})
    same_both_ways(T, LIB["fold_edge"], [T.dart("a")], {"w": Vector(0, 1)})


def test_a_failure_inside_the_generated_commit_is_rolled_back(monkeypatch):
    """An exception after the generated applier started writing (here: the store's
    _touch, its last call) is undone from its journal: the map is bit-identical."""
    for name, hook, P in (
        ("fold_edge", 0, {"w": Vector(0.0, 1.0)}),
        ("remove_edge", 1, {}),
        ("triangulate_4", 0, {}),
        ("translate_vertex", 5, {"v": Vector(0.5, 0.0)}),
    ):
        M = colour_faces(grid_quads(2, 2), PALETTE_FLOAT)
        eng = Engine(M, history=0)
        rule = LIB[name]
        assert eng.bind(rule).fast is not None
        before = snapshot(M)
        calls = []
        real = GMap._touch

        def boom(self, real=real, calls=calls):
            calls.append(1)
            if len(calls) == 1:
                raise KeyboardInterrupt
            real(self)

        monkeypatch.setattr(GMap, "_touch", boom)
        try:
            eng.apply(rule, hook, P)
        except KeyboardInterrupt:
            pass
        else:  # pragma: no cover
            raise AssertionError("no failure injected")
        monkeypatch.setattr(GMap, "_touch", real)
        assert same_snapshot(before, snapshot(M)), name
        eng.apply(rule, hook, P)  # and the engine still works
        assert M.is_valid()


@given(
    st.integers(1, 4),
    st.integers(1, 3),
    st.lists(st.integers(0, 10**6), max_size=4),
    st.lists(st.tuples(st.integers(0, 10**6), st.lists(st.integers(0, 10**6), max_size=5))),
)
def test_meets2_is_orbit_membership(w, h, cuts, probes):
    """The generated appliers' overlap walk (unrolled by two) says whether a ⟨i j⟩-orbit
    holds one of the given darts, on closed and open orbits (unsewn edges)."""
    M = grid_quads(w, h)
    for r in cuts:
        d = r % len(M)
        if M.alpha(d, 2) != d:
            M.unsew(2, d)
    rows = M.lowlevel().rows
    for i, j in ((0, 1), (1, 2), (0, 2), (2, 1)):
        for r, others in probes:
            d = r % len(M)
            other = tuple(x % len(M) for x in others if x % len(M) != d)
            orbit = set(M.orbit(d, (i, j)).tolist())
            expect = any(x in orbit for x in other)
            assert _meets2(rows[i], rows[j], d, other) == expect
            assert _meets2(rows[i], rows[j], d, set(other)) == expect  # (from 3 darts on)


def _two_grids(w: int, h: int) -> tuple[GMap, list[tuple[int, int]]]:
    """Two w × h grids of a 3-map (open surfaces: ⟨1 2⟩-orbits are paths on their
    borders, cycles inside), the second shifted; the hook pairs sewing face f of the
    first to face f of the second."""
    A, B = grid_quads(w, h, dim=3), grid_quads(w, h, dim=3)
    d, _ = B.values("pos")
    B.set_values(np.arange(len(B)), "pos", d.T + np.array([0.25, 0.5]))
    return disjoint_union(A, B), [(8 * f, 8 * f + len(A)) for f in range(w * h)]


@given(st.booleans(), st.integers(2, 4), st.randoms(use_true_random=False))
def test_result_orbits_of_three_dimensions_are_walked_in_pieces(cubes, k, rnd):
    """The generated walk of a ⟨1 2 3⟩ result orbit (⟨1 2⟩ pieces — cycles on cubes,
    paths on open grids — joined by α3 arcs, ``_Gen.orbit_pieces``) writes and
    journals the darts of the generic walk: SewA3's shape plan applied by the generated
    applier and by the generic path gives the same map bit for bit, pair after pair
    in a random order (a vertex shared by sewn cells: several pieces), and both undo
    to the map before."""
    rule = OLIB["sew_a3_3d"]
    if cubes:
        M0 = cubes_row(k)
        pairs = sewing_pairs(M0, k)
    else:
        M0, pairs = _two_grids(k, 2)
    rnd.shuffle(pairs)
    pairs = pairs[: rnd.randint(1, len(pairs))]
    A, B = M0.copy(), M0.copy()
    C = _prepare(rule, A, False)
    plans = _plans_here(C, A)
    ea = eb = None
    for x, y in pairs:
        sp = plans.plan(_shape(A, x, tuple(C.rule.orbit), 512))
        ea = ea or Engine(A, check_overlap=sp.overlap, history=len(pairs))
        eb = eb or Engine(B, check_overlap=sp.overlap, history=len(pairs), fast=False)
        assert ea.bind(sp.plan).fast is not None
        a, b = ea.apply(sp.plan, [x, y]), eb.apply(sp.plan, [x, y])
        assert (a.darts, a.relabelled) == (b.darts, b.relabelled)
        assert same_snapshot(snapshot(A), snapshot(B))
    for _ in pairs:
        ea.undo()
        eb.undo()
    assert same_snapshot(snapshot(A), snapshot(M0))
    assert same_snapshot(snapshot(B), snapshot(M0))


def _matching(rnd, n: int) -> list[int]:
    """A random involution of range(n) (fixed points = free darts)."""
    a = list(range(n))
    free = list(range(n))
    rnd.shuffle(free)
    while len(free) > 1:
        x, y = free.pop(), free.pop()
        if rnd.random() < 0.8:
            a[x], a[y] = y, x
    return a


@given(st.integers(1, 40), st.randoms(use_true_random=False), st.booleans())
def test_the_generated_pieces_walk_reaches_the_orbit(n, rnd, overlaid):
    """``_Gen.orbit_pieces`` (the source it emits, run alone): from a start dart, the
    darts reachable by α1, α2 (involutions) and α3 read through an overlay dict
    (−1: no arc) — every one once, the same set as a breadth-first walk, on random
    maps and overlays (one dart alone may join two pieces)."""
    A1, A2, A3 = _matching(rnd, n), _matching(rnd, n), _matching(rnd, n)
    ov3 = {}
    if overlaid:
        for x in rnd.sample(range(n), rnd.randint(0, n)):
            ov3[x] = rnd.choice([-1, *range(n)])
    g = object.__new__(_Gen)
    g.lines = []
    g.orbit_pieces("o", (1, 2, 3), [1, 2], "s", {3} if overlaid else set(), 1)
    src = "def walk(A1, A2, A3, ov3, s):\n" + "\n".join(g.lines) + "\n    return o, os\n"
    ns: dict = {}
    exec(compile(src, "<pieces walk>", "exec"), ns)
    s = rnd.randrange(n)
    o, os_ = ns["walk"](A1, A2, A3, ov3, s)

    def a3(x: int) -> int:
        return ov3[x] if x in ov3 else A3[x]

    seen, todo = {s}, [s]
    for x in todo:
        for y in (A1[x], A2[x], a3(x)):
            if y != -1 and y not in seen:
                seen.add(y)
                todo.append(y)
    assert len(o) == len(set(o)) and set(o) == seen == os_


def test_an_unlabelled_dart_of_the_match_is_declined_like_the_generic_path():
    """L's labels must be defined at the match (Def 9): SewA3's plan with the position of
    one matched dart removed (⊥) — darts whose label no term reads included (there only
    the applier's test of L's labels declines) — fails on both paths alike, and the map
    is unchanged."""
    rule = OLIB["sew_a3_3d"]
    M0 = cubes_row(2)
    ((x, y),) = sewing_pairs(M0, 2)
    C = _prepare(rule, M0, False)
    sp = _plans_here(C, M0).plan(_shape(M0, x, tuple(C.rule.orbit), 512))
    face = M0.orbit(x, (0, 1)).tolist() + M0.orbit(y, (0, 1)).tolist()
    assert len(face) == 16
    for d in face:
        M = M0.copy()
        M.set_label(d, "pos", None)
        before = snapshot(M)
        outcomes = []
        for fast in (True, False):
            A = M.copy()
            eng = Engine(A, check_overlap=sp.overlap, fast=fast)
            assert (eng.bind(sp.plan).fast is not None) == fast
            with pytest.raises(EngineError) as exc:
                eng.apply(sp.plan, [x, y])
            outcomes.append((exc.value.reason, str(exc.value)))
            assert same_snapshot(snapshot(A), before)
        assert outcomes[0] == outcomes[1], d
