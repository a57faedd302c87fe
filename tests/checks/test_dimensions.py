"""Every application path refuses a rule of another dimension first (issue 15 item 2):
one :class:`~gmaprewrite.errors.DimensionError` naming both dimensions, the map untouched."""

from __future__ import annotations

import pytest

from gmaprewrite.checks import apply_checked
from gmaprewrite.data import Vector
from gmaprewrite.engine import Engine, apply_once_everywhere
from gmaprewrite.engine import apply_batch as engine_batch
from gmaprewrite.errors import ApplicationError, DimensionError
from gmaprewrite.examples.objects import COL, POS, two_faces
from gmaprewrite.gmap import GMap, GMapGraph
from gmaprewrite.gmap.build import cube
from gmaprewrite.orbitrules import apply as orbit_apply
from gmaprewrite.orbitrules import apply_batch as orbit_apply_batch
from gmaprewrite.orbitrules.library import load_orbit_library
from gmaprewrite.orbitrules.unfold import apply_unfolded
from gmaprewrite.schemes.instantiate import apply_scheme, instantiate
from gmaprewrite.schemes.library import load_library

LIB = load_library()
ORB = load_orbit_library()


def _cube_literal() -> GMapGraph:
    M = cube()
    return GMapGraph(M.to_graph(), 3, M.embeddings)


def _both(exc: DimensionError, r: int, m: int) -> None:
    assert isinstance(exc, ApplicationError)
    assert (exc.rule_dimension, exc.map_dimension) == (r, m)
    text = str(exc)
    assert f"dimension {r}" in text and f"dimension {m}" in text
    assert "added darts" not in text and "Def 1" not in text


@pytest.mark.parametrize(
    "path",
    [
        lambda G: apply_checked(LIB["red_face"], G, {"a": 0}),
        lambda G: apply_checked(LIB["red_face"], G, {"a": 0}, unchecked=True),
        lambda G: apply_scheme(LIB["red_face"], G, {"a": 0}),
        lambda G: instantiate(LIB["red_face"], G, {"a": 0}),
    ],
    ids=["apply_checked", "apply_checked unchecked", "apply_scheme", "instantiate"],
)
def test_literal_paths_refuse_a_2d_scheme_on_a_3_gmap(path) -> None:
    G = _cube_literal()
    with pytest.raises(DimensionError) as info:
        path(G)
    _both(info.value, 2, 3)


def test_literal_path_refuses_a_3d_scheme_on_a_2_gmap() -> None:
    G = GMapGraph(two_faces(), 2, (POS, COL))
    with pytest.raises(DimensionError) as info:
        apply_checked(LIB["stretch_spring_3d"], G, {h: "a" for h in LIB["stretch_spring_3d"].hooks})
    _both(info.value, 3, 2)


def test_engine_refuses_a_scheme_and_a_compiled_plan_of_another_dimension() -> None:
    M = cube()
    before = M.to_graph()
    with pytest.raises(DimensionError) as info:
        Engine(M).apply(LIB["red_face"], 0)
    _both(info.value, 2, 3)
    plan = Engine(GMap.from_graph(two_faces(), 2, [POS, COL])).compile(LIB["red_face"])
    with pytest.raises(DimensionError):
        Engine(M).apply(plan, 0)
    assert M.to_graph() == before


def test_orbit_rule_paths_refuse_another_dimension() -> None:
    M = cube()
    before = M.to_graph()
    with pytest.raises(DimensionError) as info:
        orbit_apply(ORB["triangulate"], M, 0)
    _both(info.value, 2, 3)
    with pytest.raises(DimensionError):
        orbit_apply_batch(ORB["triangulate"], M, [0])
    assert M.to_graph() == before
    with pytest.raises(DimensionError) as info:
        apply_unfolded(ORB["triangulate"], _cube_literal(), 0)
    _both(info.value, 2, 3)
    T = GMap.from_graph(two_faces(), 2, [POS, COL])
    with pytest.raises(DimensionError) as info:
        orbit_apply(ORB["sew_a3_3d"], T, [0, 1])
    _both(info.value, 3, 2)


# -- batches, the vectorised path and the front door (each refuses before anything else) ----
_TV = LIB["translate_vertex"]
_V = {"v": Vector(0, 1)}
_TRI = ORB["triangulate"]


def _gr():
    import gmaprewrite as gr

    return gr


@pytest.mark.parametrize(
    "path",
    [
        lambda M: engine_batch(Engine(M), _TV, M.representatives("<1 2>")[:3], _V, vectorise=True),
        lambda M: engine_batch(Engine(M), _TV, [0, 1], _V),
        lambda M: engine_batch(Engine(M), _TV, [0, 1], _V, vectorise=False),
        lambda M: engine_batch(Engine(M), _TV, [0, 1], _V, mode="simultaneous"),
        lambda M: Engine(M).apply_batch(_TV, [0, 1], _V),
        lambda M: apply_once_everywhere(Engine(M), _TV, _V),
        lambda M: _gr().apply_batch(_TV, M, [0, 1], _V),
        lambda M: _gr().apply_batch(_TV, M, [0, 1], _V, check=False, mode="simultaneous"),
        lambda M: _gr().apply_batch(_TRI, M, [0]),
        lambda M: _gr().apply_everywhere(_TV, M, _V),
        lambda M: _gr().apply_everywhere(_TV, M, _V, orbit="<1 2>"),
        lambda M: _gr().apply_everywhere(_TRI, M),
        lambda M: _gr().apply_everywhere(_TRI, M, check=False),
        # first: before the places, the hook names and the parameters are looked at
        lambda M: _gr().apply(_TV, M, 10**6, _V),
        lambda M: _gr().apply_batch(_TV, M, [10**6], _V),
        lambda M: _gr().apply_batch(_TV, M, [{"zz": 0}], _V),
        lambda M: _gr().apply_batch(_TRI, M, [10**6]),
        lambda M: _gr().apply_everywhere(_TV, M),
        lambda M: _gr().apply_everywhere(ORB["extrude_face"], M),
        lambda M: _gr().apply(_TV, M, 0, _V, literal=True),
        lambda M: _gr().apply(_TRI, M, 0),
        lambda M: _gr().apply(_TRI, M, 0, literal=True),
    ],
    ids=[
        "engine batch vectorised",
        "engine batch auto",
        "engine batch per match",
        "engine batch simultaneous",
        "Engine.apply_batch",
        "apply_once_everywhere",
        "gr.apply_batch scheme",
        "gr.apply_batch unchecked simultaneous",
        "gr.apply_batch orbit rule",
        "gr.apply_everywhere scheme",
        "gr.apply_everywhere scheme orbit=",
        "gr.apply_everywhere orbit rule",
        "gr.apply_everywhere orbit rule unchecked",
        "gr.apply missing dart",
        "gr.apply_batch missing dart",
        "gr.apply_batch unknown hook",
        "gr.apply_batch orbit rule missing dart",
        "gr.apply_everywhere missing parameter",
        "gr.apply_everywhere orbit rule missing parameter",
        "gr.apply literal",
        "gr.apply orbit rule",
        "gr.apply orbit rule literal",
    ],
)
def test_batch_paths_refuse_a_2d_rule_on_a_3_gmap_first(path) -> None:
    M = cube()
    before = M.to_graph()
    with pytest.raises(DimensionError) as info:
        path(M)
    _both(info.value, 2, 3)
    assert M.to_graph() == before


def test_batch_paths_refuse_a_3d_rule_on_a_2_gmap() -> None:
    s = LIB["stretch_spring_3d"]
    M = GMap.from_graph(two_faces(), 2, [POS, COL])
    before = M.to_graph()
    rows = [[0] * len(s.hooks)]
    for path in (
        lambda: engine_batch(Engine(M), s, rows, vectorise=True),
        lambda: engine_batch(Engine(M), s, rows, vectorise=False),
        lambda: _gr().apply_batch(s, M, rows),
        lambda: _gr().apply_everywhere(s, M),
        lambda: _gr().apply_batch(ORB["sew_a3_3d"], M, [[0, 1]]),
    ):
        with pytest.raises(DimensionError) as info:
            path()
        _both(info.value, 3, 2)
    assert M.to_graph() == before
