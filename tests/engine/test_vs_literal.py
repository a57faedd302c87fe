"""Issue 7, must show: the engine's result is isomorphic (structure and every embedding)
to the literal instantiation's H (Defs 9–12), and a failed application leaves the map
bit-identical — on random embedded maps, the library's rules and random hooks."""

from __future__ import annotations

import functools

from hypothesis import given
from hypothesis import strategies as st

from gmaprewrite.checks import match_overlap_violations
from gmaprewrite.data import Vector
from gmaprewrite.engine import Engine, EngineError, OverlapError
from gmaprewrite.errors import GmapRewriteError
from gmaprewrite.gmap.store import GMap
from gmaprewrite.schemes.library import load_library
from gmaprewrite.strategies.gmaps import surfaces

from ._kit import (
    PALETTE_EXACT,
    PALETTE_FLOAT,
    colour_faces,
    flatten_positions,
    isomorphic,
    jitter_positions,
    literal,
    literal_result,
    same_snapshot,
    snapshot,
    spring_map,
)

LIB = load_library()
PARAMS = {"v": Vector(0.5, -0.25), "w": Vector(0, 1)}


@functools.cache
def usable(kind: str) -> tuple[str, ...]:
    """Library rules the engine compiles for maps with pos + col (or the spring embeddings)."""
    from gmaprewrite.gmap.build import grid_quads

    M = (
        colour_faces(grid_quads(1, 1), PALETTE_FLOAT)
        if kind == "paper"
        else spring_map(grid_quads(1, 1))
    )
    out = []
    for name, rule in LIB.items():
        spring = name.startswith(("stretch", "shear", "bending"))
        if spring != (kind == "springs") or rule.dimension != 2:
            continue
        try:
            Engine(M, checks=False).compile(rule)
        except GmapRewriteError:
            continue
        out.append(name)
    return tuple(out)


@st.composite
def paper_maps(draw) -> GMap:
    M = draw(surfaces(max_size=3))
    exact = draw(st.booleans())
    seed = draw(st.integers(0, 5))
    if "col" in M._cols:
        M.remove_embedding("col")
    M = flatten_positions(M)
    return colour_faces(jitter_positions(M, seed), PALETTE_EXACT if exact else PALETTE_FLOAT, seed)


def draw_hooks(data, eng: Engine, rule, M: GMap):
    """Hooks where the rule applies (mostly), or arbitrary darts (failure paths)."""
    darts = M.darts().tolist()
    h = len(rule.hooks)
    P = {p: PARAMS[p] for p in rule.params}
    if data.draw(st.integers(0, 3), label="arbitrary?") == 0:
        return [data.draw(st.sampled_from(darts)) for _ in range(h)]
    if h == 1:
        cands = [[d] for d in darts if eng.can_apply(rule, [d], P)]
    else:
        few = darts[:: max(1, len(darts) // 12)]
        cands = [[a, b] for a in few for b in few if a != b and eng.can_apply(rule, [a, b], P)]
    if not cands:
        return [data.draw(st.sampled_from(darts)) for _ in range(h)]
    return data.draw(st.sampled_from(cands), label="hooks")


def compare(M: GMap, rule, hooks, check_overlap: bool) -> str:
    P = {p: PARAMS[p] for p in rule.params}
    M0 = M.copy()
    match = dict(zip(rule.hooks, [M0.name(d) for d in hooks]))
    lit = literal_result(rule, M0, match, P)
    eng = Engine(M, checks=False, check_overlap=check_overlap)
    before = snapshot(M)
    try:
        eng.apply(rule, hooks, P)
    except EngineError as exc:
        assert same_snapshot(before, snapshot(M)), f"{rule.name}: failure changed the map"
        if isinstance(lit, GMap):
            # only the engine's (default) non-overlap check may refuse what the literal does
            assert check_overlap and isinstance(exc, OverlapError), (rule.name, hooks, exc)
            assert match_overlap_violations(rule, literal(M0), match)
        return "both fail" if not isinstance(lit, GMap) else "engine overlap"
    assert isinstance(lit, GMap), f"{rule.name} at {hooks}: literal fails: {lit}"
    assert isomorphic(M, lit), f"{rule.name} at {hooks}: results differ"
    assert M.is_valid()
    return "both apply"


@given(st.data())
def test_engine_equals_literal_on_the_paper_rules(data):
    M = data.draw(paper_maps(), label="map")
    name = data.draw(st.sampled_from(usable("paper")), label="rule")
    rule = LIB[name]
    hooks = draw_hooks(data, Engine(M.copy(), checks=False), rule, M)
    compare(M, rule, hooks, data.draw(st.booleans(), label="check_overlap"))


@given(st.data())
def test_engine_equals_literal_on_the_spring_rules(data):
    M0 = data.draw(surfaces(max_size=2, closed=False), label="map")
    M = spring_map(M0, data.draw(st.integers(0, 3)))
    name = data.draw(st.sampled_from(usable("springs")), label="rule")
    rule = LIB[name]
    hooks = draw_hooks(data, Engine(M.copy(), checks=False), rule, M)
    compare(M, rule, hooks, True)


@given(st.data())
def test_a_sequence_of_applications_equals_the_literal_sequence(data):
    M = data.draw(paper_maps(), label="map")
    G = M.copy()
    eng = Engine(M, checks=False, check_overlap=False)
    for _ in range(3):
        name = data.draw(st.sampled_from(usable("paper")), label="rule")
        rule = LIB[name]
        hooks = draw_hooks(data, Engine(M.copy(), checks=False), rule, M)
        P = {p: PARAMS[p] for p in rule.params}
        lit = literal_result(rule, G, dict(zip(rule.hooks, [G.name(d) for d in hooks])), P)
        try:
            eng.apply(rule, hooks, P)
        except EngineError:
            assert not isinstance(lit, GMap)
            continue
        assert isinstance(lit, GMap)
        assert isomorphic(M, lit)
        G = M.copy()  # literal and engine maps stay dart-for-dart comparable


def test_every_usable_rule_is_covered():
    assert {
        "translate_vertex",
        "remove_edge",
        "fold_edge",
        "triangulate_4",
        "face_stretch",
        "sew_edges",
        "remove_edge_inconsistent",
    } <= set(usable("paper"))
    assert {"stretch_spring", "bending_spring"} <= set(usable("springs"))


def fixed_maps() -> list[GMap]:
    from gmaprewrite.gmap.build import grid_quads, grid_triangles, polygon, torus

    out = []
    for k, (M, pal) in enumerate(
        [
            (grid_quads(2, 2), PALETTE_EXACT),
            (grid_triangles(2, 1), PALETTE_FLOAT),
            (polygon(5), PALETTE_FLOAT),
            (polygon(6), PALETTE_EXACT),
            (torus(2, 3), PALETTE_FLOAT),
        ]
    ):
        if "col" in M._cols:
            M.remove_embedding("col")
        out.append(colour_faces(jitter_positions(M, k), pal, k))
    return out


def test_every_paper_rule_at_applicable_and_failing_hooks():
    applied = set()
    for M0 in fixed_maps():
        for name in usable("paper"):
            rule = LIB[name]
            probe = Engine(M0.copy(), checks=False)
            P = {p: PARAMS[p] for p in rule.params}
            darts = M0.darts().tolist()
            if len(rule.hooks) == 1:
                cands = [[d] for d in darts]
            else:
                few = darts[:: max(1, len(darts) // 10)]
                cands = [[a, b] for a in few for b in few if a != b]
            good = [h for h in cands if probe.can_apply(rule, h, P)]
            bad = [h for h in cands if h not in good]
            for hooks in good[:: max(1, len(good) // 3)][:3] + bad[:: max(1, len(bad) // 2)][:2]:
                if compare(M0.copy(), rule, hooks, check_overlap=False) == "both apply":
                    applied.add(name)
    assert applied == set(usable("paper"))


def test_loop_subdivision_and_barycentric_triangulation_on_position_only_maps():
    from gmaprewrite.gmap.build import grid_triangles

    M0 = jitter_positions(grid_triangles(2, 2), 4)
    for name in ("loop_subdivision", "triangulate_bary", "enlarge_triangle"):
        rule = LIB[name]
        probe = Engine(M0.copy())
        good = [d for d in M0.darts().tolist() if probe.can_apply(rule, d)]
        assert good, name
        for d in good[:2]:
            assert compare(M0.copy(), rule, [d], check_overlap=True) == "both apply"
