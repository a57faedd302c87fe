"""Orbit rules on engine plans (one plan per hook-orbit shape, :mod:`gmaprewrite.orbitrules.plans`)
against the literal unfolding and the numpy path.

On random maps and hooks every library rule is applied literally (unfold + DPO), through
its shape plan by the engine (generated applier or generic path; ``vectorise`` False
and "auto") and by the numpy path (forced with ``plans.LIMIT = 0``): all fail or all
succeed with isomorphic results (values compared exactly); sequences on one map give
equal maps (``==``: darts, α, names, values) on the plan and numpy paths.  A failed
application — on the match, on a value, or on a clash found in the result — leaves the
map equal to what it was.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from gmaprewrite.data.paper import Color, Point
from gmaprewrite.errors import EmbeddingError, GmapRewriteError, MatchError
from gmaprewrite.gmap.build import cube, disjoint_union, grid_quads, polygon
from gmaprewrite.orbitrules import apply, engine
from gmaprewrite.orbitrules import plans as plans_mod
from gmaprewrite.strategies import embedded_gmaps, gmaps, surfaces

from ._kit import (
    EMB,
    LIB,
    LOCAL_2D,
    WHOLE_2D,
    both,
    cubes_row,
    inconsistent_rule,
    jittered,
    numpy_path,
    params_for,
    same_map,
    sewing_pairs,
)

LOCAL_3D = ["extrude_3d", "cone_3d", "insert_vertex_3d", "triangulate_3d", "unsew_a3_3d"]


def run(rule, M, hooks, params=None, **kw):
    """The result of applying on a copy, or the exception; and the copy."""
    D = M.copy()
    try:
        apply(rule, D, hooks, params, **kw)
    except GmapRewriteError as exc:
        return exc, D
    return D, D


def failed(x):
    return isinstance(x, GmapRewriteError)


def check_all_paths(rule, M, hooks, dim="2D", exact=True):
    params = params_for(rule, dim, exact)
    lit, _ = both(rule, M, hooks, params)
    loc, after_loc = run(rule, M, hooks, params, vectorise=False)
    rows, after_rows = run(rule, M, hooks, params)
    with numpy_path():
        num, _ = run(rule, M, hooks, params, vectorise=False)
    assert failed(lit) == failed(loc) == failed(num) == failed(rows), (
        rule.name,
        hooks,
        lit,
        loc,
        num,
        rows,
    )
    if failed(loc):
        # transactional: nothing changed
        assert after_loc == M and after_rows == M, (rule.name, hooks)
        return False
    assert same_map(lit, loc), (rule.name, hooks)
    assert same_map(num, loc), (rule.name, hooks)
    assert same_map(rows, loc), (rule.name, hooks)
    assert not loc.validate()
    return True


# -- the three paths agree ------------------------------------------------------------------------
@settings(max_examples=60)
@given(st.data())
def test_plan_numpy_and_literal_agree_on_random_maps(data):
    M = data.draw(embedded_gmaps(EMB, maps=gmaps(dim=2, max_darts=8)))
    rule = LIB[data.draw(st.sampled_from(LOCAL_2D + WHOLE_2D))]
    ds = M.darts().tolist()
    hooks = [data.draw(st.sampled_from(ds)) for _ in rule.hooks]
    check_all_paths(rule, M, hooks)


@settings(max_examples=30)
@given(st.data())
def test_plan_numpy_and_literal_agree_on_partial_maps(data):
    """Some orbits unlabelled: the engine refuses (an evaluation of ⊥) where the
    orbit semantics inherits ⊥, and the numpy path decides."""
    M = data.draw(embedded_gmaps(EMB, maps=gmaps(dim=2, max_darts=8), total=False))
    rule = LIB[data.draw(st.sampled_from(LOCAL_2D))]
    ds = M.darts().tolist()
    hooks = [data.draw(st.sampled_from(ds)) for _ in rule.hooks]
    params = params_for(rule)
    loc, after = run(rule, M, hooks, params)
    with numpy_path():
        num, _ = run(rule, M, hooks, params)
    assert failed(loc) == failed(num), (rule.name, hooks, loc, num)
    if failed(loc):
        assert after == M
    else:
        assert same_map(loc, num)


@settings(max_examples=40)
@given(st.data())
def test_float_evaluation_is_the_algebra_on_float_surfaces(data):
    """Float positions (jittered): the engine's float kernels on the plan path give the
    algebra's floats exactly; the literal and numpy paths agree."""
    M = jittered(data.draw(surfaces(max_size=3)), data.draw(st.integers(0, 99)))
    name = data.draw(
        st.sampled_from(
            [
                "triangulate",
                "cone_face",
                "extrude_face",
                "insert_vertex",
                "collapse_edge",
                "sew_a2",
                "unsew_a2",
                "sew_a0",
            ]
        )
    )
    rule = LIB[name]
    dim = M.embedding("pos").sort[-2:]
    ds = M.darts().tolist()
    hooks = [data.draw(st.sampled_from(ds)) for _ in rule.hooks]
    exact = data.draw(st.booleans())
    check_all_paths(rule, M, hooks, dim, exact)


@settings(max_examples=30)
@given(st.data())
def test_sewing_two_float_polygons_all_paths(data):
    """Sewings merge vertices at their middle (the modeller's ``center``, the engine's
    ``midpoint`` kernel): float values, exact."""
    ks = data.draw(st.tuples(st.integers(1, 5), st.integers(1, 5)))
    A = jittered(polygon(ks[0]), data.draw(st.integers(0, 99)))
    B = jittered(polygon(ks[1]), data.draw(st.integers(0, 99)))
    M = disjoint_union(A, B)
    rule = LIB[data.draw(st.sampled_from(["sew_a0", "sew_a1", "sew_a2"]))]
    a = data.draw(st.integers(0, len(A) - 1))
    b = len(A) + data.draw(st.integers(0, len(B) - 1))
    if rule.name != "sew_a2":
        # sew_a0/a1 need free darts: open the polygons at the chosen darts first
        for d in (a, b):
            i = 0 if rule.name == "sew_a0" else 1
            M.unsew(i, d) if M.alpha(d, i) != d else None
    check_all_paths(rule, M, [a, b], exact=False)


def test_3d_rules_on_the_cube_all_paths():
    for name in LOCAL_3D:
        for d in (0, 7, 30):
            check_all_paths(LIB[name], jittered(cube(dim=3), d), d, "3D", exact=False)


def test_sewing_a_row_of_cubes_all_paths():
    """The benchmark's workload: SewA3 of the shared faces one by one, then UnSewA3;
    also with the second cube moved (the sewn vertices move to the middle)."""
    M = cubes_row(4)
    pairs = sewing_pairs(M, 4)
    moved = M.copy()
    for d in range(48, 96):
        p = moved.label(d, "pos")
        moved.set_label(d, "pos", Point(p.x + 0.25, p.y, p.z - 0.125))
    for G in (M, moved):
        seq, ref = G.copy(), G.copy()
        for a, b in pairs:
            assert check_all_paths(LIB["sew_a3_3d"], seq, [a, b], "3D")
            apply(LIB["sew_a3_3d"], seq, [a, b])
            with numpy_path():
                apply(LIB["sew_a3_3d"], ref, [a, b])
            assert seq == ref
        for a, _b in pairs:
            assert check_all_paths(LIB["unsew_a3_3d"], seq, a, "3D")
            apply(LIB["unsew_a3_3d"], seq, a)
            with numpy_path():
                apply(LIB["unsew_a3_3d"], ref, a)
            assert seq == ref
        if G is M:  # the cubes touch: the middle of each pair is the old vertex
            assert same_map(seq, G)


# -- failures leave the map as it was -------------------------------------------------------------
def test_a_clash_after_the_relinks_is_undone():
    """sew_a2 of two edges of one square sharing a vertex: the two merged vertices meet
    outside the rule with two values (Lemma 2) — found after the relinks, undone."""
    for M, hooks in ((polygon(4), [0, 2]), (grid_quads(2, 1), [0, 6])):
        before = M.copy()
        with pytest.raises(EmbeddingError, match="Lemma 2"):
            apply(LIB["sew_a2"], M, hooks)
        assert before == M
        with numpy_path(), pytest.raises(EmbeddingError):
            apply(LIB["sew_a2"], M, hooks)
        assert same_map(M, before)


@settings(max_examples=60)
@given(st.data())
def test_failed_applications_leave_the_map_equal(data):
    M = data.draw(
        st.one_of(
            embedded_gmaps(EMB, maps=gmaps(dim=2, max_darts=8)),
            surfaces(max_size=2),
        )
    )
    rule = LIB[data.draw(st.sampled_from(LOCAL_2D))]
    ds = M.darts().tolist()
    hooks = [data.draw(st.sampled_from(ds)) for _ in rule.hooks]
    before = M.copy()
    dim = M.embedding("pos").sort[-2:]
    try:
        apply(rule, M, hooks, params_for(rule, dim))
    except GmapRewriteError:
        assert before == M
    else:
        assert not M.validate()


def test_an_inconsistent_rule_applied_unsafely_is_undone():
    bad = inconsistent_rule()
    M = grid_quads(2, 2)
    before = M.copy()
    with pytest.raises(GmapRewriteError):
        apply(bad, M, 2, unsafe=True)
    assert before == M


# -- the row evaluation only mirrors the stock algebra ----------------------------------------------
def test_a_user_function_is_evaluated_by_its_algebra():
    """An algebra overriding ``center``: the plan path must call it, not the float
    kernel of the stock one."""
    from gmaprewrite.orbitrules import OrbitRule

    base = LIB["sew_a2"]
    alg = base.algebra.extend(functions={"center": lambda p, q: p})
    rule = OrbitRule(
        "sew_first",
        base.dimension,
        base.orbit,
        left=base.left,
        right=base.right,
        left_arcs=base.left_arcs,
        right_arcs=base.right_arcs,
        hooks=base.hooks,
        expressions=base.expressions,
        embeddings=base.embeddings,
        algebra=alg,
    )
    M = disjoint_union(polygon(4), polygon(4))
    M.set_values(np.arange(8, 16), "pos", M.values("pos")[0].T[8:16] + np.array([0.5, 7.0]))
    a, b = 0, 8
    got = M.copy()
    apply(rule, got, [a, b])
    assert got.label(a, "pos") == M.label(a, "pos")  # the first point, not the middle
    lit, _ = both(rule, M, [a, b])
    assert same_map(lit, got)
    with numpy_path():  # the numpy versions are the stock functions' too
        forced = M.copy()
        apply(rule, forced, [a, b], vectorise=True)
    assert same_map(forced, got)


def test_plans_are_cached_per_rule_and_embeddings():
    M = polygon(5)
    apply(LIB["triangulate"], M, 0)
    C = engine._prepare(LIB["triangulate"], M, False)
    assert engine._prepare(LIB["triangulate"], M, False) is C
    P = plans_mod.plans_of(C, M.embeddings)
    assert plans_mod.plans_of(C, M.embeddings) is P
    n = len(P.shapes)
    apply(LIB["triangulate"], polygon(5), 0)
    assert len(P.shapes) == n  # the same face shape
    apply(LIB["triangulate"], polygon(7), 0)
    assert len(P.shapes) == n + 1
    Q = grid_quads(1, 1)
    Q.add_embedding(EMB[1])  # other embeddings: other plans
    assert plans_mod.plans_of(C, Q.embeddings) is not P


def test_the_plan_path_is_taken_for_small_orbits_only(monkeypatch):
    calls = []
    real = engine._instances
    monkeypatch.setattr(engine, "_instances", lambda *a: calls.append(1) or real(*a))
    apply(LIB["triangulate"], polygon(6), 0)
    assert not calls
    big = polygon(plans_mod.LIMIT)  # 2 * LIMIT darts in the face
    apply(LIB["triangulate"], big, 0)
    assert calls and not big.validate()


def test_a_shape_plan_is_replayed_and_a_new_shape_traversed(monkeypatch):
    """The last shape's plan is tried first (its match proves the shape); a face of
    another size fails it, is traversed and gets its own plan; results equal the numpy
    path's bit for bit."""
    traversals = []
    real = plans_mod._shape
    monkeypatch.setattr(plans_mod, "_shape", lambda *a: traversals.append(1) or real(*a))
    M = disjoint_union(polygon(4), polygon(4), polygon(3), polygon(4))
    ref = M.copy()
    for h in (0, 8, 16, 22):
        apply(LIB["triangulate"], M, h)
        with numpy_path():
            apply(LIB["triangulate"], ref, h)
        assert ref == M
    assert len(traversals) <= 3  # first quad (unless cached), the triangle, the quad again


@settings(max_examples=25)
@given(st.data())
def test_verify_evaluates_every_slot_and_changes_nothing_else(data):
    """``verify=True`` evaluates each expression at every slot with the algebra (the
    library's rules are consistent: the same result as without)."""
    M = jittered(data.draw(surfaces(max_size=2)), data.draw(st.integers(0, 99)))
    rule = LIB[data.draw(st.sampled_from(["triangulate", "cone_face", "insert_vertex"]))]
    dim = M.embedding("pos").sort[-2:]
    hooks = [data.draw(st.sampled_from(M.darts().tolist())) for _ in rule.hooks]
    params = params_for(rule, dim, exact=False)
    plain, _ = run(rule, M, hooks, params)
    checked, _ = run(rule, M, hooks, params, verify=True)
    assert failed(plain) == failed(checked)
    if not failed(plain):
        assert plain == checked


def _unsafe_sew():
    """sew_a2 without L's 2-loop on n1: a rule with a violation (n1 gains dimension 2),
    applied unsafely (the numpy path: rules with violations have no plans)."""
    base = LIB["sew_a2"]
    from gmaprewrite.orbitrules import OrbitRule, rule_violations

    rule = OrbitRule(
        "sew_a2_unsafe",
        base.dimension,
        base.orbit,
        left=base.left,
        right=base.right,
        left_arcs=[a for a in base.left_arcs if a[0] != "n1"],
        right_arcs=base.right_arcs,
        hooks=base.hooks,
        expressions=base.expressions,
        embeddings=base.embeddings,
    )
    assert rule_violations(rule)
    return rule


@settings(max_examples=30)
@given(st.data())
def test_an_unsafe_rule_spreads_like_the_numpy_path(data):
    rule = _unsafe_sew()
    ks = data.draw(st.tuples(st.integers(1, 4), st.integers(1, 4)))
    A = jittered(polygon(ks[0]), data.draw(st.integers(0, 99)))
    B = jittered(polygon(ks[1]), data.draw(st.integers(0, 99)))
    M = disjoint_union(A, B) if data.draw(st.booleans()) else A
    ds = M.darts().tolist()
    hooks = [data.draw(st.sampled_from(ds)), data.draw(st.sampled_from(ds))]
    loc, after = run(rule, M, hooks, unsafe=True)
    with numpy_path():
        num, _ = run(rule, M, hooks, unsafe=True)
    assert failed(loc) == failed(num), (hooks, loc, num)
    if failed(loc):
        assert after == M
    else:
        assert same_map(loc, num)


def test_the_generated_applier_declines_and_the_errors_stay_precise():
    """The shape plan runs as the engine's generated applier; a hook pair that does not
    match gets the numpy path's precise error, and the map is untouched."""
    M = cubes_row(3)
    (a, b), (c, _d) = sewing_pairs(M, 3)
    apply(LIB["sew_a3_3d"], M.copy(), [a, b])
    P = plans_mod.plans_of(engine._prepare(LIB["sew_a3_3d"], M, False), M.embeddings)
    assert P.last is not None
    assert plans_mod.engine_of(M, P.last.overlap).bind(P.last.plan).fast is not None
    before = M.copy()
    with pytest.raises(MatchError, match="injectively"):
        apply(LIB["sew_a3_3d"], M, [a, M.alpha(a, 0)])  # one face twice
    assert before == M
    apply(LIB["sew_a3_3d"], M, [a, b])
    after = M.copy()
    with pytest.raises(MatchError, match="L arc n0–3–n0 has no image"):  # a is 3-sewn now
        apply(LIB["sew_a3_3d"], M, [a, c])
    assert after == M


def test_a_topological_batch_runs_match_by_match_on_its_plan(monkeypatch):
    """UnSewA3 (no values) at many disjoint faces: the batch runs its shape plan match
    by match — the same map, bit for bit, as the single applications one after another,
    isomorphic to the numpy batch; overlapping matches are refused (MatchError), the map
    untouched."""
    M = cubes_row(5)
    pairs = sewing_pairs(M, 5)
    for a, b in pairs:
        apply(LIB["sew_a3_3d"], M, [a, b])
    hooks = [a for a, _b in pairs]
    calls = []
    real = engine._aligned
    monkeypatch.setattr(engine, "_aligned", lambda *a: calls.append(1) or real(*a))
    batch, seq = M.copy(), M.copy()
    r = engine.apply_batch(LIB["unsew_a3_3d"], batch, hooks)
    for h in hooks:
        apply(LIB["unsew_a3_3d"], seq, h)
    assert not calls and r.instances == len(hooks)
    assert batch == seq and not batch.validate()
    with numpy_path():
        num = M.copy()
        engine.apply_batch(LIB["unsew_a3_3d"], num, hooks)
    assert calls and same_map(num, batch)
    before = M.copy()
    with pytest.raises(MatchError):
        engine.apply_batch(LIB["unsew_a3_3d"], M, [hooks[0], M.alpha(hooks[0], 0)])
    assert before == M


def test_an_embedding_added_after_an_application_is_planned_for():
    """The compiled rule and its plans are remembered per map while its layout holds;
    an embedding added to the map moves it, so the next application plans with it."""
    M, ref = polygon(4), polygon(4)
    apply(LIB["triangulate_color"], M, 0)
    with numpy_path():
        apply(LIB["triangulate_color"], ref, 0)
    for G in (M, ref):
        G.add_embedding(EMB[1])
        for d in G.representatives("<0 1>").tolist():
            G.set_orbit_label(d, "col", Color(0.5, 0.25, 1.0))
    apply(LIB["triangulate_color"], M, 1)
    with numpy_path():
        apply(LIB["triangulate_color"], ref, 1)
    assert ref == M and not M.validate()
