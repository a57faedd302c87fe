"""Every application path refuses a rule of another dimension first (issue 15 item 2):
one :class:`~gmaprewrite.errors.DimensionError` naming both dimensions, the map untouched."""

from __future__ import annotations

import pytest

from gmaprewrite.checks import apply_checked
from gmaprewrite.engine import Engine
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
