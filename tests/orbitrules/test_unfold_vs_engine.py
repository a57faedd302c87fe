"""Unfold-then-literal and the direct engine agree (issue 9, must-show 1).

On random maps (legal sewings of isolated darts, with random consistent positions and
colours; and targeted surfaces) and random hook darts, every library rule is applied
twice: unfolded into a rule scheme and applied by the literal Defs 9–12 and DPO, and
directly on the store.  Both fail, or both succeed with isomorphic embedded results.
"""

from hypothesis import given, settings
from hypothesis import strategies as st

from gmaprewrite.errors import GmapRewriteError
from gmaprewrite.gmap.build import cube, grid_quads, grid_triangles, polygon
from gmaprewrite.orbitrules import apply, apply_batch, apply_everywhere
from gmaprewrite.orbitrules.preconditions import meets_preconditions
from gmaprewrite.strategies import embedded_gmaps, gmaps, surfaces

from ._kit import (
    EMB,
    LIB,
    LOCAL_2D,
    WHOLE_2D,
    both,
    inconsistent_rule,
    jittered,
    params_for,
    same_map,
)


def agree(rule, M, hooks, dim="2D"):
    lit, direct = both(rule, M, hooks, params_for(rule, dim))
    lit_fail = isinstance(lit, GmapRewriteError)
    dir_fail = isinstance(direct, GmapRewriteError)
    assert lit_fail == dir_fail, (rule.name, hooks, lit, direct)
    if not lit_fail:
        assert same_map(lit, direct), (rule.name, hooks)
        assert not direct.validate()
    return not lit_fail


@settings(max_examples=60)
@given(st.data())
def test_random_maps_and_hooks(data):
    M = data.draw(embedded_gmaps(EMB, maps=gmaps(dim=2, max_darts=8)))
    rule = LIB[data.draw(st.sampled_from(LOCAL_2D + WHOLE_2D))]
    ds = M.darts().tolist()
    hooks = [data.draw(st.sampled_from(ds)) for _ in rule.hooks]
    agree(rule, M, hooks)


@settings(max_examples=25)
@given(st.data())
def test_surfaces_and_hooks(data):
    M = data.draw(surfaces(max_size=2))
    rule = LIB[
        data.draw(
            st.sampled_from(
                [
                    "triangulate",
                    "cone_face",
                    "extrude_face",
                    "insert_vertex",
                    "collapse_edge",
                    "unsew_a2",
                ]
            )
        )
    ]
    dim = M.embedding("pos").sort[-2:]
    hooks = [data.draw(st.sampled_from(M.darts().tolist())) for _ in rule.hooks]
    agree(rule, M, hooks, dim)


def test_whole_map_rules_on_small_surfaces():
    """Both apply, unless the rule's pre-condition fails (Loop on a non-triangle face):
    then both refuse."""
    for name in WHOLE_2D:
        for M in (polygon(3), polygon(5), grid_quads(2, 1), grid_triangles(1, 1)):
            assert agree(LIB[name], M, 0) == meets_preconditions(LIB[name], M, [0]), name


def test_whole_map_rules_on_the_cube():
    for name in ["catmull_clark", "loop_subdivision", "dual"]:
        expected = name != "loop_subdivision"  # the cube's faces are quads
        assert agree(LIB[name], cube(dim=2), 5) == expected, name


def test_3d_rules_on_the_cube():
    for name in ["extrude_3d", "cone_3d", "insert_vertex_3d", "triangulate_3d", "unsew_a3_3d"]:
        M = cube(dim=3)
        agree(LIB[name], M, 0, "3D")


@settings(max_examples=20)
@given(st.data())
def test_batch_equals_sequential(data):
    """apply_everywhere on all orbits at once = one application per orbit, in turn."""
    M = data.draw(surfaces(max_size=3))
    name = data.draw(st.sampled_from(["triangulate", "insert_vertex", "triangulate_color"]))
    rule = LIB[name]
    if name == "triangulate_color":
        M.add_embedding("col: <0 1> -> color")
        from gmaprewrite.data.paper import BLUE, RED

        for k, r in enumerate(M.representatives((0, 1)).tolist()):
            M.set_orbit_label(r, "col", [RED, BLUE][k % 2])
    seq = M.copy()
    reps = M.representatives(rule.orbit).tolist()
    for r in reps:
        apply(rule, seq, r, vectorise=False) if name != "triangulate_color" else None
    if name == "triangulate_color":
        # colours read the map before the change: the batch reads every neighbour's old
        # colour, so compare with one batch of all hooks instead
        seq = M.copy()
        apply_batch(rule, seq, reps, vectorise=False)
    batch = M.copy()
    apply_everywhere(rule, batch, vectorise=False)
    assert same_map(seq, batch)
    assert not batch.validate()


def test_failed_application_leaves_the_map_unchanged():
    """A clash found after the rewrite (here an inconsistent rule applied unsafely)
    is undone: the engine is transactional."""
    bad = inconsistent_rule()
    M = grid_quads(2, 2)
    before = M.copy()
    try:
        apply(bad, M, 2, unsafe=True)
    except GmapRewriteError:
        pass
    else:  # pragma: no cover
        raise AssertionError("the inconsistent rule was applied")
    assert same_map(M, before) and len(M) == len(before)


def test_vectorised_expressions_agree_with_per_orbit_evaluation():
    """The numpy path (:mod:`gmaprewrite.orbitrules.vector`) gives the per-orbit
    values up to rounding, with gathers (Catmull–Clark, Loop) and collects."""
    import numpy as np

    cases = [
        ("catmull_clark", cube(dim=2)),
        ("loop_subdivision", grid_triangles(3, 3)),
        ("doo_sabin", grid_quads(4, 4)),
        ("dual", cube(dim=2)),
    ]
    for name, M in cases:
        a = jittered(M)
        b = a.copy()
        apply(LIB[name], a, 0, vectorise=True)
        apply(LIB[name], b, 0, vectorise=False)
        A, B = a.compacted()[0], b.compacted()[0]
        assert np.allclose(A.values("pos")[0], B.values("pos")[0], atol=1e-12), name
        for e in [x.name for x in A.embeddings]:
            A.remove_embedding(e)
            B.remove_embedding(e)
        assert same_map(A, B)


def test_vectorised_menger_level_two():
    import numpy as np

    a = cube(dim=3)
    apply(LIB["menger"], a, 0)
    b = a.copy()
    apply(LIB["menger"], a, 0, vectorise=True)
    apply(LIB["menger"], b, 0, vectorise=False)
    assert np.allclose(a.values("pos")[0], b.values("pos")[0])
