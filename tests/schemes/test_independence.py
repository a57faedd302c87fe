"""Independence of scheme applications against brute force: whenever two applications
are declared independent, both orders apply and give isomorphic G-maps (replayed)."""

import contextlib
from functools import cache

import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from gmaprewrite.data import BLUE, Vector
from gmaprewrite.errors import GmapRewriteError
from gmaprewrite.examples.objects import COL, POS, two_faces
from gmaprewrite.gmap import GMapGraph
from gmaprewrite.gmap.build import grid_quads, grid_triangles, polygon
from gmaprewrite.schemes.independence import (
    church_rosser,
    independence_violations,
    is_independent,
    read_footprint,
    recorded_reads,
    replay,
    scheme_step,
)
from gmaprewrite.schemes.instantiate import find_kernel_matches
from gmaprewrite.schemes.library import load_library, load_library_file
from gmaprewrite.strategies import embedded_gmaps

NAMES = (
    "translate_vertex",
    "red_face",
    "propagate_color",
    "fold_edge",
    "remove_edge",
    "sew_edges",
    "enlarge_triangle",
    "face_stretch",
)
PARAMS = {"v": Vector(1, 0), "w": Vector(0, 1)}


def steps_on(G: GMapGraph, name: str) -> list:
    s = load_library()[name]
    out = []
    for m in find_kernel_matches(s, G):
        with contextlib.suppress(GmapRewriteError):  # does not apply there
            out.append(scheme_step(s, G, m, {k: PARAMS[k] for k in s.params}))
    return out


@cache
def two_faces_steps() -> dict:
    G = GMapGraph(two_faces(), 2, (POS, COL))
    return {n: steps_on(G, n) for n in NAMES}


@st.composite
def step_pairs(draw, steps: dict):
    names = [n for n in NAMES if steps[n]]
    a, b = draw(st.sampled_from(names)), draw(st.sampled_from(names))
    return draw(st.sampled_from(steps[a])), draw(st.sampled_from(steps[b]))


@given(st.data())
def test_independent_applications_commute_on_the_two_face_object(data):
    x, y = data.draw(step_pairs(two_faces_steps()))
    rp = replay(x, y)
    if is_independent(x, y):
        assert rp.outcome == "commute", (x.name, x.node_map, y.name, y.node_map)
    else:  # the verdict is sufficient, not necessary: a conflict may still commute
        assert independence_violations(x, y)


small_maps = st.sampled_from(
    [lambda: polygon(3), lambda: polygon(4), lambda: grid_quads(1, 2), lambda: grid_quads(2, 1)]
).map(lambda f: f())


@given(embedded_gmaps([POS, COL], maps=small_maps), st.data())
def test_independent_applications_commute_on_small_maps(M, data):
    G = GMapGraph(M.to_graph(), 2, (POS, COL))
    a = data.draw(st.sampled_from(NAMES[:6]))
    b = data.draw(st.sampled_from(NAMES[:6]))
    sa, sb = steps_on(G, a), steps_on(G, b)
    assume(sa and sb)
    x, y = data.draw(st.sampled_from(sa)), data.draw(st.sampled_from(sb))
    if is_independent(x, y):
        assert replay(x, y).outcome == "commute"
    else:
        assert independence_violations(x, y)


def test_both_verdicts_occur_on_the_two_face_object():
    """The brute-force tests above are not vacuous: the library pairs give independent
    pairs and each kind of conflict outcome."""
    st_ = two_faces_steps()
    t, r, p = st_["translate_vertex"][0], st_["red_face"], st_["propagate_color"]
    assert any(is_independent(t, x) for x in r)
    assert any(not is_independent(t, x) for x in st_["remove_edge"])
    pe = [x for x in p if x.node_map["a"] in ("a", "e")]
    outcomes = {replay(x, y).outcome for x in pe for y in r}
    assert {"commute", "diverge"} <= outcomes


def test_translation_and_recolouring_are_independent():
    G = GMapGraph(two_faces(), 2, (POS, COL))
    lib = load_library()
    t = scheme_step(lib["translate_vertex"], G, {"a": "e"}, {"v": Vector(1, 0)})
    for d in "abcdefghijklmn":
        r = scheme_step(lib["red_face"], G, {"a": d})
        assert independence_violations(t, r) == []
        assert church_rosser(t, r).outcome == "commute"


def test_edge_removal_with_itself_on_one_edge_disables():
    G = GMapGraph(two_faces(), 2, (POS, COL))
    e = scheme_step(load_library()["remove_edge"], G, "c")
    clauses = {v.clause for v in independence_violations(e, e)}
    assert {"delete–use", "change–use"} <= clauses
    assert replay(e, e).outcome == "disable"
    with pytest.raises(GmapRewriteError, match="not independent"):
        church_rosser(e, e)


def test_reads_outside_the_instance_are_recorded():
    """propagate_color reads the colour of the neighbouring face through a.α2: a
    recolouring of that face is a change–read (the instances alone do not meet)."""
    G = GMapGraph(two_faces(), 2, (POS, COL))
    lib = load_library()
    p = scheme_step(lib["propagate_color"], G, {"a": "e"})
    assert ("g", "col") in recorded_reads(lib["propagate_color"], G, {"a": "e"}).labels
    r = scheme_step(lib["red_face"], G, {"a": "k"})
    (v,) = independence_violations(p, r)
    assert v.clause == "change–read" and dict(v.details)["by"] == "red_face"
    assert replay(p, r).outcome == "diverge"


@pytest.mark.parametrize("f", ["paper.rules", "triangulation.rules"])
def test_read_footprint_equals_the_recorded_reads(f):
    """The reads found from the terms' shape are those recorded while evaluating them,
    at every match where a scheme applies, on the two-face object and two meshes."""
    maps = [GMapGraph(two_faces(), 2, (POS, COL))]
    for M in (grid_quads(2, 1, col=BLUE), grid_triangles(1, 1, col=BLUE)):
        maps.append(GMapGraph(M.to_graph(), 2, M.embeddings))
    lib = load_library_file(f)
    applied = set()
    for name, s in lib.items():
        params = {k: PARAMS.get(k, Vector(1, 1)) for k in s.params}
        for G in maps:
            for m in find_kernel_matches(s, G):
                try:
                    st_ = scheme_step(s, G, m, params)
                except GmapRewriteError:
                    continue
                km = st_.application.instantiation.kernel_match
                assert read_footprint(s, G, km, params) == st_.reads
                assert st_.reads == recorded_reads(s, G, km, params)
                applied.add(name)
    assert len(applied) >= 4, applied  # the comparison is not vacuous


@settings(max_examples=12)
@given(embedded_gmaps([POS, COL], maps=small_maps), st.sampled_from(NAMES))
def test_read_footprint_equals_the_recorded_reads_on_random_maps(M, name):
    G = GMapGraph(M.to_graph(), 2, (POS, COL))
    s = load_library()[name]
    for st_ in steps_on(G, name):
        km = st_.application.instantiation.kernel_match
        assert read_footprint(s, G, km, st_.params) == st_.reads
        assert scheme_step(s, G, km, st_.params, reads="static").reads == st_.reads
