"""Issue 7: in-place application on the fast store — the SPEC §10 facts, records, undo."""

import numpy as np
import pytest

from gmaprewrite.data import BLUE, YELLOW, Point, Vector, mix
from gmaprewrite.engine import Engine, NoMatchError, apply_rule, compile_rule
from gmaprewrite.errors import DimensionError, InstantiationError, UnsafeRuleError
from gmaprewrite.examples.objects import COL, POS, two_faces
from gmaprewrite.gmap.build import grid_quads, polygon
from gmaprewrite.gmap.store import GMap
from gmaprewrite.schemes.library import load_library

from ._kit import PALETTE_FLOAT, colour_faces, same_snapshot, snapshot

LIB = load_library()
B = Point(0, 1)


def fig12() -> GMap:
    return GMap.from_graph(two_faces(), 2, [POS, COL])


def names(M, darts):
    return sorted(M.name(d) for d in darts)


def test_translate_B_at_e_relabels_exactly_c_e_g_i():
    M = fig12()
    before = {M.name(d): M.label(d, "pos") for d in M.darts().tolist()}
    app = Engine(M).apply(LIB["translate_vertex"], M.dart("e"), {"v": Vector(3, -1)})
    changed = [d for d in M.darts().tolist() if M.label(d, "pos") != before[M.name(d)]]
    assert names(M, changed) == ["c", "e", "g", "i"]
    assert {M.label(d, "pos") for d in changed} == {B + Vector(3, -1)}
    assert app.relabelled == 4 and app.match == {"a": M.dart("e")}
    assert M.is_valid()


def test_remove_edge_gives_one_face_of_ten_darts_coloured_mix():
    M = fig12()
    hooks = {"c": M.dart("c")}
    efgh = sorted(M.dart(x) for x in "efgh")
    app = Engine(M).apply(LIB["remove_edge"], hooks)
    assert len(M) == 10 and M.cell_counts() == (5, 5, 1)
    assert {M.label(d, "col") for d in M.darts().tolist()} == {mix(YELLOW, BLUE)}
    assert app.deleted == efgh and not any(M.is_dart(d) for d in efgh)
    assert M.name(M.alpha(M.dart("c"), 1)) == "i" and M.is_valid()


def test_fold_border_edge_adds_two_darts_at_one_new_vertex():
    M = fig12()
    app = Engine(M).apply(LIB["fold_edge"], M.dart("i"), {"w": Vector(0, 0)})
    u, v = app.created
    assert M.alpha(M.dart("i"), 0) == u and M.alpha(u, 1) == v and M.alpha(v, 0) == M.dart("k")
    assert M.label(u, "pos") == M.label(v, "pos") == Point(0, Fraction_half())
    assert M.label(u, "col") == BLUE and M.cell_counts() == (6, 7, 2) and M.is_valid()
    assert app.comatch["u"] == u and app.comatch["i"] == M.dart("i")


def Fraction_half():
    from fractions import Fraction

    return Fraction(1, 2)


def test_apply_accepts_a_dart_a_list_or_a_mapping_of_hooks():
    stretch = LIB["face_stretch"]  # two hooks o, q
    M = grid_quads(1, 1)
    eng = Engine(M, history=3)
    eng.apply(stretch, [0, 4], {"v": Vector(0, 1)})
    eng.apply(stretch, {"o": 0, "q": 4}, {"v": Vector(0, -1)})
    assert M.label(0, "pos") == Point(0.0, 0.0)
    with pytest.raises(NoMatchError, match="2 hook"):
        eng.apply(stretch, 0, {"v": Vector(0, 1)})
    with pytest.raises(NoMatchError, match="not a hook"):
        eng.apply(stretch, {"zz": 0}, {"v": Vector(0, 1)})


def test_undo_k_restores_bit_identically_through_growth_and_codec_switches():
    M = colour_faces(grid_quads(3, 3), PALETTE_FLOAT)
    eng = Engine(M, history=10)
    snaps = [snapshot(M)]
    steps = [
        (LIB["fold_edge"], 0, {"w": Vector(0.0, -0.5)}),  # grows the arrays
        (LIB["translate_vertex"], 5, {"v": Vector(1, 2)}),
        (LIB["red_face"], 9, {}),  # int red into a float column: switches to objects
        (LIB["remove_edge"], 1, {}),
        (LIB["fold_edge"], 16, {"w": Vector(0.25, 0)}),  # reuses freed slots
    ]
    for rule, h, P in steps:
        eng.apply(rule, h, P)
        snaps.append(snapshot(M))
    assert M.storage()["col"] == "object" and M.is_valid()
    for k in range(len(steps), 0, -1):
        assert eng.undo() == 1
        assert same_snapshot(snaps[k - 1], snapshot(M))
    assert eng.undo() == 0


def test_history_is_bounded_and_zero_disables_it():
    M = grid_quads(2, 2)
    eng = Engine(M, history=2)
    for _ in range(4):
        eng.apply(LIB["translate_vertex"], 0, {"v": Vector(1, 0)})
    assert eng.undo_depth == 2 and eng.undo(5) == 2
    assert M.label(0, "pos") == Point(2.0, 0.0)
    eng0 = Engine(M, history=0)
    eng0.apply(LIB["translate_vertex"], 0, {"v": Vector(1, 0)})
    assert eng0.undo() == 0


def test_named_darts_keep_their_names_and_undo_restores_deleted_names():
    M = fig12()
    eng = Engine(M)
    before = snapshot(M)
    eng.apply(LIB["remove_edge"], M.dart("c"))
    assert "e" not in M._index and M.dart("c") >= 0
    eng.undo()
    assert same_snapshot(before, snapshot(M)) and M.dart("e") >= 0


def test_compile_refuses_rules_failing_theorem_1_and_maps_without_their_embeddings():
    lib = load_library()
    with pytest.raises(UnsafeRuleError, match="Theorem 4"):
        compile_rule(lib["remove_edge_inconsistent"], [COL])
    assert compile_rule(lib["remove_edge_inconsistent"], [COL], checks=False).safe
    with pytest.raises(InstantiationError, match="does not declare"):
        Engine(polygon(3)).apply(lib["remove_edge"], 0)  # no col on a bare polygon
    with pytest.raises(DimensionError, match=r"has dimension 2 .* 3-G-map"):
        from gmaprewrite.gmap.build import cube

        Engine(cube()).apply(lib["translate_vertex"], 0, {"v": Vector(1, 0)})


def test_apply_rule_one_shot_and_can_apply():
    M = colour_faces(polygon(5), PALETTE_FLOAT)
    assert apply_rule(M, LIB["fold_edge"], 0, {"w": Vector(0, 0)}).created == [10, 11]
    eng = Engine(M)
    assert eng.can_apply(LIB["fold_edge"], 2, {"w": Vector(0, 0)})
    assert not eng.can_apply(LIB["remove_edge"], 2)  # border edge: no match
    assert eng.why_not(LIB["remove_edge"], 2).reason == "non-injective"


def test_compiled_plan_structure():
    plan = compile_rule(LIB["loop_subdivision"], [POS])
    assert plan.n_left == 12 and plan.n_added == 24 and not plan.deleted
    assert plan.certified and plan.topological
    assert all(len(set(t for t in (s, d))) == 2 for s, _, d in plan.walk)
    cube_like = compile_rule(LIB["triangulate_4"], [POS, COL])
    assert {c.mode for c in cube_like.classes} == {"traverse", "new"}
    assert all(c.closed for c in cube_like.classes if c.emb == "col")


def test_relabel_cost_is_bounded_by_the_touched_orbits():
    # the darts written by one application are the touched orbit, whatever the map size
    for w in (3, 30):
        M = grid_quads(w, w)
        app = Engine(M).apply(LIB["translate_vertex"], 8 * (w + 1) + 2, {"v": Vector(0, 1)})
        assert app.relabelled == 8
    M = grid_quads(30, 30)
    n0 = len(M)
    app = Engine(M).apply(LIB["fold_edge"], 1, {"w": Vector(0, 0)})
    assert len(M) == n0 + 2 and app.relabelled == 2
    assert np.count_nonzero(M._alive) == len(M)


def test_a_rule_of_another_embedding_sort_is_refused_with_a_typed_error():
    """A point2D rule on a map whose pos is point3D used to fail inside the generated
    code with a bare ValueError ("too many values to unpack"); the engine refuses it at
    compile time, naming both sorts, and the map is untouched."""
    from gmaprewrite.errors import EmbeddingError
    from gmaprewrite.gmap.build import tetrahedron

    M = tetrahedron(dim=2)
    assert M.embedding("pos").sort == "point3D"
    before = snapshot(M)
    for fast in (True, False):
        eng = Engine(M, fast=fast)
        with pytest.raises(EmbeddingError) as ei:
            eng.apply(load_library()["translate_vertex"], [0], {"v": Vector(1, 0)})
        msg = str(ei.value)
        assert "point2D" in msg and "point3D" in msg and "translate_vertex" in msg
        assert same_snapshot(before, snapshot(M))
