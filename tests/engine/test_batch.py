"""Issue 7: batches — sequential and simultaneous semantics, the vectorised path equal to
the per-match path, conflicts, accumulations (one mass–spring force pass), strategies."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from gmaprewrite.data import Vector, spring_force_numpy
from gmaprewrite.engine import (
    ConflictError,
    Engine,
    EngineError,
    apply_all,
    apply_batch,
    apply_once_everywhere,
)
from gmaprewrite.gmap.build import grid_quads, grid_triangles, polygon, torus
from gmaprewrite.schemes.library import load_library

from ._kit import (
    PALETTE_EXACT,
    PALETTE_FLOAT,
    colour_faces,
    isomorphic,
    jitter_positions,
    same_snapshot,
    snapshot,
    spring_map,
)

LIB = load_library()
PARAMS = {"v": Vector(0.5, -0.25), "w": Vector(0, 0.5)}


def both(M0, rule, hooks, mode, params=None):
    """The batch run vectorised ("auto") and per match, on copies."""
    out = []
    for vec in ("auto", False):
        M = M0.copy()
        eng = Engine(M)
        try:
            r = apply_batch(eng, rule, hooks, params, mode=mode, vectorise=vec)
        except EngineError as exc:
            out.append((M, exc))
            continue
        out.append((M, r))
    return out


RULES = [
    "translate_vertex",
    "red_face",
    "propagate_color",
    "fold_edge",
    "remove_edge",
    "remove_edge_same_color",
    "enlarge_triangle",
    "triangulate",
    "triangulate_4",
    "triangulate_bary_4",
    "triangulate_5",
]


@given(
    st.sampled_from(RULES),
    st.sampled_from(["<1 2>", "<0 1>", "<0 2>", None]),
    st.sampled_from(["sequential", "simultaneous"]),
    st.integers(0, 4),
    st.booleans(),
)
def test_vectorised_batches_equal_per_match_batches(name, orbit, mode, seed, exact):
    pal = PALETTE_EXACT if exact else PALETTE_FLOAT
    maps = [grid_quads(3, 2), grid_triangles(2, 2), polygon(5), torus(2, 2)]
    M0 = maps[seed % len(maps)]
    if "col" in M0._cols:
        M0.remove_embedding("col")
    M0 = colour_faces(jitter_positions(M0, seed), pal, seed)
    rule = LIB[name]
    hooks = M0.representatives(orbit) if orbit else M0.darts()
    hooks = np.random.default_rng(seed).permutation(hooks)
    P = {p: PARAMS[p] for p in rule.params}
    (Ma, ra), (Mb, rb) = both(M0, rule, hooks, mode, P)
    assert type(ra) is type(rb)
    if isinstance(ra, EngineError):
        assert ra.reason == rb.reason
        assert same_snapshot(snapshot(M0), snapshot(Ma)) and same_snapshot(
            snapshot(M0), snapshot(Mb)
        )
        return
    assert (ra.applied, ra.skipped) == (rb.applied, rb.skipped)
    assert isomorphic(Ma, Mb) and Ma.is_valid()
    if not ra.created and not ra.deleted:
        # pure relabelling: dart for dart, bit for bit
        assert same_snapshot(snapshot(Ma), snapshot(Mb))


def test_one_mass_spring_force_pass_matches_numpy_and_the_per_match_pass():
    M0 = spring_map(grid_quads(12, 9), 5)
    edges = M0.representatives("<0 2>")
    (Ma, ra), (Mb, rb) = both(M0, LIB["stretch_spring"], edges, "sequential")
    assert ra.vectorised and not rb.vectorised and ra.applied == len(edges)
    assert same_snapshot(snapshot(Ma), snapshot(Mb))  # bit-identical: same additions, same order
    # against a direct numpy computation (paper §9.2)
    ids = M0.orbit_ids("<1 2>")
    data = M0.values("pos")[0]
    expected = np.zeros((2, M0.high_water))
    for d in edges.tolist():
        e = M0.alpha(d, 0)
        k, l0 = M0.label(d, "k"), M0.label(d, "l0")
        fa = spring_force_numpy(data[:, d], 1, data[:, e], 1, k, l0)
        expected[:, ids[d]] += fa
        expected[:, ids[e]] -= fa
    got = Ma.values("F")[0]
    live = M0.darts()
    assert np.allclose(got[:, live], expected[:, ids[live]])


def test_simultaneous_refuses_overlapping_matches_with_a_conflict_report():
    M = spring_map(grid_quads(3, 3), 1)
    eng = Engine(M)
    before = snapshot(M)
    with pytest.raises(ConflictError) as info:
        apply_batch(eng, LIB["stretch_spring"], M.representatives("<0 2>"), mode="simultaneous")
    assert info.value.conflicts and "F orbit" in info.value.conflicts[0][2]
    assert same_snapshot(before, snapshot(M))
    with pytest.raises(ConflictError):
        apply_batch(
            eng,
            LIB["translate_vertex"],
            [1, 2],
            {"v": Vector(1, 0)},
            mode="simultaneous",
            vectorise=False,
        )
    # the neighbouring triangulations share vertices, but only add darts to them
    M = colour_faces(grid_quads(3, 3), PALETTE_FLOAT)
    r = apply_batch(
        Engine(M), LIB["triangulate_bary_4"], M.representatives("<0 1>"), mode="simultaneous"
    )
    assert r.applied == 9 and M.cell_counts() == (25, 60, 36) and M.is_valid()


def test_sequential_semantics_reads_the_current_map():
    # colour propagation along a row of faces: sequential follows the given order
    M = colour_faces(grid_quads(3, 1), PALETTE_FLOAT)
    cols = [M.label(8 * f, "col") for f in range(3)]
    # dart 8f + 2 is face f's right edge; its α2 is face f+1: face f takes f+1's colour
    hooks = [2, 10]
    r = apply_batch(Engine(M), LIB["propagate_color"], hooks)
    assert r.applied == 2 and not r.vectorised  # face 1 is read after being rewritten
    assert [M.label(8 * f, "col") for f in range(3)] == [cols[2], cols[2], cols[2]]
    M2 = colour_faces(grid_quads(3, 1), PALETTE_FLOAT)
    r = apply_batch(Engine(M2), LIB["propagate_color"], hooks, mode="simultaneous")
    assert [M2.label(8 * f, "col") for f in range(3)] == [cols[1], cols[2], cols[2]]


def test_skipped_hooks_are_reported_and_batch_failures_roll_back():
    M = colour_faces(grid_quads(2, 2), PALETTE_FLOAT)
    eng = Engine(M)
    r = apply_batch(eng, LIB["remove_edge"], M.darts())
    assert r.applied >= 1 and {why for _, why in r.skipped} <= {"non-injective", "no-match"}
    assert M.is_valid()
    before = snapshot(M)
    with pytest.raises(EngineError, match="not in skip"):
        apply_batch(eng, LIB["remove_edge"], M.darts(), skip=())
    assert same_snapshot(before, snapshot(M))


def test_progress_callback_and_vectorise_true():
    M = grid_quads(10, 10)
    seen = []
    r = apply_batch(
        Engine(M),
        LIB["translate_vertex"],
        M.darts(),
        {"v": Vector(0, 1)},
        vectorise=False,
        progress=lambda d, t: seen.append((d, t)),
        progress_every=100,
    )
    assert r.applied == 800 and seen[-1] == (800, 800) and len(seen) == 9
    # several hooks are vectorised too (here: one non-injective match, skipped)
    r = apply_batch(Engine(M), LIB["sew_edges"], np.zeros((1, 2), dtype=int), vectorise=True)
    assert r.vectorised and r.skipped == [(0, "non-injective")]
    # without the non-overlap check a class that is not walked needs the per-match path
    with pytest.raises(EngineError, match="vectorised path does not apply"):
        apply_batch(
            Engine(M, check_overlap=False),
            LIB["fold_edge"],
            [0],
            {"w": Vector(0, 1)},
            vectorise=True,
        )


def test_remove_marked_edges_vectorised():
    M = colour_faces(grid_quads(8, 1), PALETTE_FLOAT)
    # the vertical edges between faces 0|1, 2|3, 4|5, 6|7: disjoint faces
    hooks = np.array([8 * f + 1 for f in (0, 2, 4, 6)])
    (Ma, ra), (Mb, _) = both(M, LIB["remove_edge"], hooks, "simultaneous")
    assert ra.vectorised and ra.applied == 4 and Ma.cell_counts() == (18, 21, 4)
    assert isomorphic(Ma, Mb)


def test_strategies_apply_all_and_everywhere():
    M = polygon(3)
    eng = Engine(M, history=3)
    r = apply_all(eng, LIB["fold_edge"], {"w": Vector(0, 0)}, max_steps=9)
    assert (r.steps, r.exhausted) == (9, False) and M.cell_counts() == (12, 12, 1)
    M2 = colour_faces(grid_quads(2, 2), PALETTE_FLOAT)
    eng2 = Engine(M2)
    r = apply_all(eng2, LIB["remove_edge"])  # until no inner edge is left
    assert r.exhausted and M2.cell_counts()[2] == 1 and M2.is_valid()
    M3 = spring_map(grid_quads(4, 4), 2)
    a = apply_once_everywhere(Engine(M3), LIB["stretch_spring"], orbit="<0 2>")
    assert a.applied == 40 and a.vectorised
    # seeded random orders are reproducible
    outs = []
    for _ in range(2):
        M4 = colour_faces(grid_quads(3, 3), PALETTE_FLOAT)
        apply_once_everywhere(
            Engine(M4), LIB["propagate_color"], orbit="<0 2>", order="random", seed=11
        )
        outs.append(snapshot(M4))
    assert same_snapshot(*outs)
    eng.undo()
    assert M.cell_counts() == (3, 3, 1)


def test_groups_are_simultaneous_and_refuse_conflicts_across_groups():
    """apply_groups: independent groups = the plans one after the other, bit for bit;
    a match touching an orbit another group's match rewrites is refused (nothing
    written), as in a simultaneous batch of one rule."""
    from gmaprewrite.engine.batch import apply_groups

    from ._kit import same_snapshot, snapshot

    quad, move, v = LIB["triangulate_bary_4"], LIB["translate_vertex"], {"v": Vector(0, 1)}
    M = grid_quads(4, 1)
    far = next(x for x in range(24, 32) if min(M.orbit(x, "<1 2>").tolist()) >= 16)
    G, S = M.copy(), M.copy()
    r = apply_groups(Engine(G), [(quad, [0, 8]), (move, [far])], v)
    assert [x.vectorised for x in r] == [True, True] and r[0].darts.shape[0] == 2
    eng = Engine(S)
    eng.apply(quad, 0)
    eng.apply(quad, 8)
    eng.apply(move, far, v)
    assert same_snapshot(snapshot(G), snapshot(S))
    # a dart of face 1 on a vertex of face 0, which the triangulation reads: refused
    d = next(x for x in range(8, 16) if min(M.orbit(x, "<1 2>").tolist()) < 8)
    B = M.copy()
    with pytest.raises(EngineError, match="touch one pos orbit"):
        apply_groups(Engine(B), [(quad, [0]), (move, [d])], v)
    assert same_snapshot(snapshot(B), snapshot(M))
