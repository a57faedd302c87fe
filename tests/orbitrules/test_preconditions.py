"""Pre-conditions of orbit rules (``requires triangles`` …): stated on the rule and in
``.orules``, checked on every application path before any write, refused with a typed
error naming the rule, the face or dart and the condition; the vectorised and the
orbit-by-orbit checks agree with a plain reading of the definition."""

from __future__ import annotations

import pytest
from hypothesis import given
from hypothesis import strategies as st

import gmaprewrite as gr
from gmaprewrite.errors import FileFormatError, PreconditionError, RuleError
from gmaprewrite.gmap import GMapGraph
from gmaprewrite.gmap.build import disjoint_union, grid_quads, grid_triangles, polygon
from gmaprewrite.orbitrules import (
    OrbitRule,
    apply,
    apply_batch,
    apply_everywhere,
    apply_unfolded,
    load_orbit_library,
    load_orules,
)
from gmaprewrite.orbitrules.preconditions import (
    LIMIT,
    Precondition,
    _local,
    _vectorised,
    precondition_violations,
    require_preconditions,
)
from gmaprewrite.strategies import gmaps

LOOP = load_orbit_library()["loop_subdivision"]
TRI = load_orbit_library()["triangulate"]


def _rule(requires: str, orbit: str = "<0 1>", dim: int = 2) -> OrbitRule:
    """A rule that changes nothing (every position kept), with a pre-condition."""
    dims = orbit.strip("<>").split()
    return load_orules(
        f"rule r\n  dimension {dim}\n  orbit {orbit}\n  requires {requires}\n"
        f"  L:\n    n0 {orbit}\n  R:\n    n0 <{' '.join(dims)}>\nend\n"
    )["r"]


# -- what a pre-condition is -----------------------------------------------------------------
def test_loop_subdivision_states_its_triangle_mesh():
    assert LOOP.requires == (Precondition("faces", (3,)),)
    assert "requires triangles" in LOOP.to_text()
    assert "requires triangles" in str(LOOP)
    assert eval(repr(LOOP), {"load_orules": load_orules}) == LOOP


@pytest.mark.parametrize(
    ("text", "value"),
    [
        ("triangles", Precondition("faces", (3,))),
        ("quads", Precondition("faces", (4,))),
        ("faces 6", Precondition("faces", (6,))),
        ("closed", Precondition("closed", ())),
        ("closed 2 0", Precondition("closed", (0, 2))),
    ],
)
def test_spellings_parse_and_print_back(text, value):
    p = Precondition.parse(text)
    assert p == value
    assert Precondition.parse(p.text()) == p
    assert _rule(text).requires == (p,)
    assert load_orules(_rule(text).to_text())["r"] == _rule(text)


def test_the_requirement_is_part_of_the_rule_value():
    assert _rule("triangles") != _rule("quads")
    assert hash(_rule("closed 2")) == hash(_rule("closed 2"))
    same = OrbitRule(
        "r", 2, (0, 1), left={"n0": "<0 1>"}, right={"n0": "<0 1>"}, requires=["triangles"]
    )
    assert same == _rule("triangles")


@pytest.mark.parametrize(
    ("line", "col", "message"),
    [
        ("  requires convex", 12, "unknown pre-condition 'convex'"),
        ("  requires faces x", 12, "'x' is not a natural number"),
        ("  requires faces", 12, "write 'faces K'"),
        ("  requires triangles 3", 12, "takes no number"),
        ("  requires", 3, "write what the rule requires"),
        ("  requires closed 5", 12, "the dimensions are 0..2"),
    ],
)
def test_errors_are_located(line, col, message):
    text = "\n".join(
        [
            "rule r",
            "  dimension 2",
            "  orbit <0 1>",
            line,
            "  L:",
            "    n0 <0 1>",
            "  R:",
            "    n0 <0 1>",
            "end",
        ]
    )
    with pytest.raises(FileFormatError, match=message) as info:
        load_orules(text, source="r.orules")
    assert str(info.value).startswith(f"r.orules:4:{col}:")


def test_a_rule_of_dimension_0_has_no_faces():
    with pytest.raises(RuleError, match="dimension 0 has none"):
        OrbitRule("r", 0, (0,), left={"n0": "<0>"}, right={"n0": "<0>"}, requires=["triangles"])


# -- checked on every application path ----------------------------------------------------------
def _paths(rule, M, hook):
    """Every way to apply *rule* at *hook* (a dart index) on *M*; each returns nothing."""
    G = GMapGraph(M.to_graph(), M.n, M.embeddings)
    return {
        "orbitrules.apply": lambda: apply(rule, M, hook),
        "orbitrules.apply unsafe": lambda: apply(rule, M, hook, unsafe=True),
        "orbitrules.apply_batch": lambda: apply_batch(rule, M, [hook]),
        "orbitrules.apply_everywhere": lambda: apply_everywhere(rule, M),
        "orbitrules.apply_unfolded": lambda: apply_unfolded(rule, G, M.name(hook)),
        "gr.apply": lambda: gr.apply(rule, M, hook),
        "gr.apply unchecked": lambda: gr.apply(rule, M, hook, check=False),
        "gr.apply literal": lambda: gr.apply(rule, M, hook, literal=True),
        "gr.apply_batch": lambda: gr.apply_batch(rule, M, [hook]),
        "gr.apply_everywhere": lambda: gr.apply_everywhere(rule, M),
    }


PATHS = sorted(_paths(LOOP, polygon(3), 0))


@pytest.mark.parametrize("path", PATHS)
def test_every_path_refuses_loop_on_quads_and_leaves_the_map(path):
    M = grid_quads(2, 1)
    before = M.copy()
    with pytest.raises(PreconditionError) as info:
        _paths(LOOP, M, 0)[path]()
    err = info.value
    assert err.rule == "loop_subdivision" and err.condition == "triangles"
    assert "'loop_subdivision' requires triangles" in err.message
    assert "nothing was applied" in err.message
    assert [dict(v.details)["dart"] for v in err.violations] == [0, 8]
    assert all(v.condition == "pre-condition" and v.clause == "triangles" for v in err.violations)
    assert before == M


@pytest.mark.parametrize("path", PATHS)
def test_every_path_applies_loop_on_triangles(path):
    M = grid_triangles(2, 1)
    _paths(LOOP, M, 0)[path]()  # no refusal


def test_a_triangle_component_beside_a_quad_one():
    """The condition reads the matched orbits only: Loop applies to the triangle
    component and is refused on the quad one (and everywhere)."""
    M = disjoint_union(grid_triangles(1, 1), grid_quads(1, 1))
    quad = M.darts().tolist()[-1]
    assert precondition_violations(LOOP, M, [0]) == []
    assert len(precondition_violations(LOOP, M, [quad])) == 1
    assert len(precondition_violations(LOOP, M, None)) == 1
    before = M.copy()
    with pytest.raises(PreconditionError):
        apply_everywhere(LOOP, M)
    assert before == M
    apply(LOOP, M, 0)
    assert M.is_valid()


def test_a_batch_is_refused_as_a_whole():
    rule = load_orules(TRI.to_text().replace("  hook n0", "  requires quads\n  hook n0"))[
        "triangulate"
    ]
    M = disjoint_union(grid_quads(2, 1), polygon(3))
    before = M.copy()
    faces = M.representatives("<0 1>").tolist()
    with pytest.raises(
        PreconditionError, match=r"1 face is not, e\.g\. the face of dart 16 has 3 sides"
    ):
        gr.apply_batch(rule, M, faces)
    assert before == M
    assert gr.apply_batch(rule, M, faces[:2]).applied == 2


def test_closed_names_the_free_darts():
    rule = _rule("closed 2", "<0 1>")
    M = grid_quads(2, 1)
    vs = precondition_violations(rule, M, [0])
    assert [str(v) for v in vs][:2] == [
        "[pre-condition / closed 2] dart 0 is 2-free",
        "[pre-condition / closed 2] dart 1 is 2-free",
    ]
    assert precondition_violations(_rule("closed 2", "<0 1>"), polygon(4).copy(), [0])
    with pytest.raises(PreconditionError, match="requires closed 2"):
        require_preconditions(rule, M, {"n0": 0})


def test_many_violations_are_counted_and_capped():
    M = grid_quads(6, 6)
    with pytest.raises(PreconditionError, match="36 faces are not") as info:
        apply_everywhere(LOOP, M)
    assert len(info.value.violations) == LIMIT


# -- the two checks against the definition -----------------------------------------------------
def _reference(rule, M, hooks):
    """The definition read plainly, on the literal graph: the darts of the matched
    orbits; for faces K every face meeting them has 2K darts and no 0- or 1-free dart;
    for closed, no matched dart is i-free."""
    G = GMapGraph(M.to_graph(), M.n, M.embeddings)
    darts = (
        set(G.darts) if hooks is None else set().union(*(G.orbit(h, rule.orbit) for h in hooks))
    )
    p = rule.requires[0]
    if p.kind == "faces":
        faces = {frozenset(G.orbit(d, (0, 1))) for d in darts}
        bad = [
            f for f in faces
            if len(f) != 2 * p.values[0] or any(G.alpha(x, i) == x for x in f for i in (0, 1))
        ]  # fmt: skip
        return sorted(min(f) for f in bad)
    dims = p.values or range(M.n + 1)
    return sorted((d, i) for d in darts for i in dims if G.alpha(d, i) == d)


def _found(rule, vs):
    if rule.requires[0].kind == "faces":
        return sorted(dict(v.details)["dart"] for v in vs)
    return sorted((dict(v.details)["dart"], dict(v.details)["dimension"]) for v in vs)


CONDITIONS = ["triangles", "quads", "faces 1", "closed", "closed 0", "closed 1 2"]


@given(
    M=gmaps(dim=2, max_darts=14),
    cond=st.sampled_from(CONDITIONS),
    orbit=st.sampled_from(["<0 1>", "<0 2>", "<1 2>", "<0 1 2>", "<0>"]),
    data=st.data(),
)
def test_local_and_vectorised_checks_agree_with_the_definition(M, cond, orbit, data):
    rule = _rule(cond, orbit)
    p = rule.requires[0]
    live = M.darts().tolist()
    hooks = data.draw(st.one_of(st.none(), st.lists(st.sampled_from(live), min_size=1, max_size=3)))
    want = _reference(rule, M, hooks)
    vec, n_vec = _vectorised(rule, M, p, hooks)
    loc, n_loc = _local(rule, M, p, live if hooks is None else hooks)
    assert n_vec == n_loc == len(want)
    assert _found(rule, vec) == _found(rule, loc) == want[:LIMIT]
    assert [str(v) for v in vec] == [str(v) for v in loc]
    # the literal graph (dart names) says the same
    G = GMapGraph(M.to_graph(), M.n, M.embeddings)
    lit, n_lit = _local(rule, G, p, live if hooks is None else hooks)
    assert n_lit == n_vec and [str(v) for v in lit] == [str(v) for v in vec]


def test_the_report_states_the_precondition():
    """gr.check (and `gmaprewrite check`) says what the rule requires: a verdict
    'requires' that is skipped statically (it is a property of the map, not of the rule)."""
    rep = gr.check(LOOP)["loop_subdivision"]
    v = rep.verdict("requires", None)
    assert v.status == "skip" and v.note.startswith("triangles:")
    assert rep.safe
    assert all(v.theorem != "requires" for v in gr.check(TRI)["triangulate"].verdicts)
