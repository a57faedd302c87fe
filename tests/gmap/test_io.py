"""File formats: round trips (up to isomorphism, embeddings included) and bad input."""

from __future__ import annotations

import io

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from gmaprewrite.data.meshes import SAMPLES, sample_path
from gmaprewrite.data.paper import Color, Point
from gmaprewrite.errors import DataError, FileFormatError, NotAGMapError
from gmaprewrite.gmap import build
from gmaprewrite.gmap.io import (
    read,
    read_gmap,
    read_jba,
    read_obj,
    read_off,
    write,
    write_gmap,
    write_jba,
    write_obj,
    write_off,
)
from gmaprewrite.gmap.store import GMap, is_isomorphic
from gmaprewrite.strategies.gmaps import embedded_gmaps, gmaps


def _round(write_fn, read_fn, M, **kw):
    buf = io.StringIO()
    write_fn(M, buf)
    return read_fn(io.StringIO(buf.getvalue()), **kw), buf.getvalue()


# meshes an OFF/OBJ file can represent: simple faces, edges determined by their ends
_s = st.integers(1, 4)
meshes = st.one_of(
    st.integers(3, 7).map(build.polygon),
    st.builds(build.grid_quads, _s, _s),
    st.builds(build.grid_triangles, _s, _s),
    st.builds(build.torus, st.integers(3, 4), st.integers(3, 4)),
    st.integers(3, 6).map(lambda k: build.prism(k, dim=2)),
    st.just(0).map(lambda _: build.cube(dim=2)),
    st.just(0).map(lambda _: build.tetrahedron(dim=2)),
)


def _sort_of(M):
    return M.embedding("pos").sort


@settings(max_examples=25)
@given(meshes)
def test_off_round_trip(M):
    back, _ = _round(write_off, read_off, M, pos_sort=_sort_of(M))
    assert is_isomorphic(back, M)


@settings(max_examples=25)
@given(meshes)
def test_obj_round_trip(M):
    back, _ = _round(write_obj, read_obj, M, pos_sort=_sort_of(M))
    assert is_isomorphic(back, M)


def test_written_faces_are_consistently_oriented():
    _, text = _round(write_off, read_off, build.grid_quads(3, 3), pos_sort="point2D")
    lines = text.splitlines()
    nv = int(lines[2].split()[0])
    faces = [list(map(int, ln.split()[1:])) for ln in lines[3 + nv :]]
    directed = [(f[k], f[(k + 1) % len(f)]) for f in faces for k in range(len(f))]
    assert len(set(directed)) == len(directed)  # no edge traversed twice the same way


def test_meshio_reads_what_we_write_and_we_read_what_it_writes(tmp_path):
    meshio = pytest.importorskip("meshio")
    M = build.grid_triangles(2, 2)
    write_off(M, tmp_path / "a.off")
    m = meshio.read(tmp_path / "a.off")
    assert len(m.points) == 9 and sum(len(c.data) for c in m.cells) == 8
    pts = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]], dtype=float)
    meshio.Mesh(pts, [("triangle", np.array([[0, 1, 2], [0, 2, 3]]))]).write(tmp_path / "b.off")
    meshio.Mesh(pts, [("quad", np.array([[0, 1, 2, 3]]))]).write(tmp_path / "b.obj")
    assert read_off(tmp_path / "b.off").cell_counts() == (4, 5, 2)
    assert read_obj(tmp_path / "b.obj").cell_counts() == (4, 4, 1)


@pytest.mark.parametrize("name", SAMPLES)
def test_sample_meshes(name):
    M = read(sample_path(name))
    assert M.validate() == [] and M.is_orientable()
    expected = {"tetrahedron.off": (4, 6, 4), "cube.obj": (8, 12, 6), "grid.off": (12, 17, 6)}
    assert M.cell_counts() == expected[name]


def test_extension_dispatch(tmp_path):
    M = build.cube()
    for ext in ("gmap", "jba"):
        write(M, tmp_path / f"c.{ext}")
        assert is_isomorphic(read(tmp_path / f"c.{ext}"), M)
    with pytest.raises(FileFormatError, match="unknown extension"):
        read(tmp_path / "c.stl")


# -- bad mesh files -----------------------------------------------------------------------------


def _err(reader, text, **kw):
    with pytest.raises(FileFormatError) as ei:
        reader(io.StringIO(text), **kw)
    return ei.value


SQUARE = "OFF\n4 1 4\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n"


def test_off_errors_give_line_and_column():
    e = _err(read_off, "COFFEE\n")
    assert (e.line, e.column) == (1, 1) and "header" in e.message
    e = _err(read_off, "OFF\n4 x 0\n")
    assert (e.line, e.column) == (2, 3)
    e = _err(read_off, SQUARE.replace("1 1 0", "1 1"))
    assert e.line == 5 and "3 coordinates" in e.message
    e = _err(read_off, SQUARE.replace("4 0 1 2 3", "4 0 1 2 9"))
    assert (e.line, e.column) == (7, 9) and "vertex 9" in e.message
    e = _err(read_off, SQUARE.replace("4 0 1 2 3", "2 0 1"))
    assert e.line == 7 and "at least 3" in e.message
    e = _err(read_off, SQUARE + "3 0 1 2\n")
    assert e.line == 8 and "after the last face" in e.message
    e = _err(read_off, "OFF\n4 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n")
    assert e.line == 8 and "ends before face 1" in e.message
    assert str(e).startswith("<stream>:8")


def test_off_refuses_non_manifold_meshes_with_the_line():
    three = "OFF\n5 3 0\n0 0 0\n1 0 0\n0 1 0\n0 -1 0\n0 0 1\n3 0 1 2\n3 0 1 3\n3 1 0 4\n"
    e = _err(read_off, three)
    assert e.line == 10 and "shared by 3 faces" in e.message and "lines 8, 9, 10" in e.message
    bowtie = "OFF\n5 2 0\n0 0 0\n1 0 0\n1 1 0\n-1 0 0\n-1 -1 0\n3 0 1 2\n3 0 3 4\n"
    e = _err(read_off, bowtie)
    assert e.line == 3 and "single fan" in e.message  # the line of vertex 0
    mobius = (
        "OFF\n6 3 0\n0 0 0\n1 0 0\n2 0 0\n0 1 0\n1 1 0\n2 1 0\n4 0 1 4 3\n4 1 2 5 4\n4 2 3 0 5\n"
    )
    e = _err(read_off, mobius, orientable=True)  # required: refused with its line
    assert e.line == 9 and "oriented" in e.message
    M = read_off(io.StringIO(mobius))  # accepted by default: G-maps represent it
    assert M.euler_characteristic() == 0 and not M.is_orientable()
    e = _err(read_off, SQUARE.replace("1 1 0", "1 1 2"), pos_sort="point2D")
    assert e.line == 5 and "z = 0" in e.message


def test_obj_errors():
    ok = "v 0 0 0\nv 1 0 0\nv 0 1 0\n"
    e = _err(read_obj, ok + "l 1 2\n")
    assert e.line == 4 and "unsupported OBJ statement 'l'" in e.message
    e = _err(read_obj, ok + "f 1 2 0\n")
    assert (e.line, e.column) == (4, 7)
    e = _err(read_obj, ok + "f 1 2 q/1\n")
    assert (e.line, e.column) == (4, 7) and "not an integer" in e.message
    e = _err(read_obj, "v 0 0\n")
    assert e.line == 1
    M = read_obj(io.StringIO(ok + "vt 0 0\nvn 0 0 1\ng x\nf -3/1/1 -2//1 -1\n"))
    assert M.cell_counts() == (3, 3, 1)


def test_writers_refuse_what_a_mesh_cannot_hold():
    with pytest.raises(NotAGMapError, match="border"):
        write_off(GMap(2, 2, embeddings=["pos: <1 2> -> point2D"]), io.StringIO())
    with pytest.raises(NotAGMapError, match="dimension 1"):
        write_obj(build.polygon(3, dim=1), io.StringIO())


# -- native format -------------------------------------------------------------------------------


@settings(max_examples=40)
@given(embedded_gmaps(maps=gmaps(st.integers(0, 3), max_darts=10), total=False))
def test_native_round_trip_is_literal(M):
    back, _ = _round(write_gmap, read_gmap, M, check=False)
    assert back == M


def test_a_map_renumbered_vertex_by_vertex_round_trips_literally():
    """GMap.compacted(order=...) gives an ordinary map: the native format keeps its
    numbering (== after the round trip), OFF the mesh (the same cells)."""
    M = build.grid_quads(3, 2, col=Color(0.25, 0.5, 1.0))
    V, _new = M.compacted(order="<1 2>")
    back, _ = _round(write_gmap, read_gmap, V)
    assert back == V and back != M and is_isomorphic(back, M)
    off, _ = _round(write_off, read_off, V)
    assert off.cell_counts() == M.cell_counts()


def test_native_keeps_names_and_paper_values():
    from gmaprewrite.examples.objects import COL, POS, two_faces

    M = GMap.from_graph(two_faces(), 2, (POS, COL))
    back, text = _round(write_gmap, read_gmap, M)
    assert back == M and back.to_graph() == two_faces()
    assert "darts 14 named" in text and "Color(1, 1, 0)" in text


def test_native_quotes_odd_names():
    M = GMap(0, names=["a b", "-", 'x"y'])
    M.link(0, 0, 1)
    back, text = _round(write_gmap, read_gmap, M)
    assert back == M and '"a b"' in text


def test_native_errors_give_line_and_column():
    e = _err(read_gmap, "gmap\n")
    assert e.line == 1
    e = _err(read_gmap, "gmap 1\nembedding pos <1> -> real\n")
    assert e.line == 2
    e = _err(read_gmap, "gmap 1\ndarts 2\n0 1 0\n")
    assert "expected 2 dart lines" in e.message
    e = _err(read_gmap, "gmap 1\ndarts 2\n0 1 0\n1 0\n")
    assert e.line == 4 and "expected 2 α references" in e.message
    base = "gmap 0\nembedding v: <> -> real\ndarts 2\n0 1\n1 0\n"
    e = _err(read_gmap, base + "values w\n")
    assert (e.line, e.column) == (6, 8)
    e = _err(read_gmap, base + "values v\n0 1 : Point(\n")
    assert (e.line, e.column) == (7, 6) and "cannot read value" in e.message
    e = _err(read_gmap, base + "values v\n0 7 : 1\n")
    assert (e.line, e.column) == (7, 3)
    e = _err(read_gmap, base + "values v\n0 : 1\n")
    assert "no valid embedded 0-G-map" in e.message and e.violations
    assert read_gmap(io.StringIO(base + "values v\n0 : 1\n"), check=False).label(0, "v") == 1
    e = _err(read_gmap, base + "values v\n0 1 : __import__('os')\n")
    assert "unknown constructor" in e.message


# -- Jerboa .jba ---------------------------------------------------------------------------------


@settings(max_examples=40)
@given(embedded_gmaps(maps=gmaps(st.integers(0, 3), max_darts=10)))
def test_jba_round_trip(M):
    back, _ = _round(write_jba, read_jba, M)
    assert is_isomorphic(back, M)


JBA = """Jerboa JBA Generic Format
version 1
name some.Modeler
dimension 3
nbebd 3
ebdid 0 point <a1, a2, a3> org.example.ebds.Point3
ebdid 1 orient <> java.lang.Boolean
ebdid 2 tag <a0, a1> org.example.Tag
4 127
0 1 3 0 0
1 0 2 1 1
2 3 1 2 2
3 2 0 3 3
point 2
0 3~
0.0 0.0 0.0
1 2~
1.0 0.5 0.0
orient 4
0~
true
1~
false
2~
true
3~
false
tag 1
0 1 2 3~
{1 - n0; 2 - n1}
""".replace("~\n", " \n")  # Jerboa ends dart lists with a blank


def test_jba_reads_a_jerboa_style_file_and_keeps_foreign_values():
    M = read_jba(io.StringIO(JBA))
    assert M.n == 3 and len(M) == 4 and M.cell_counts() == (2, 2, 1, 1)
    assert M.embedding("point").sort == "point3D"
    assert M.label(3, "point") == Point(0.0, 0.0, 0.0)
    assert [M.label(d, "orient") for d in range(4)] == [True, False, True, False]
    assert M.label(2, "tag") == "{1 - n0; 2 - n1}"
    back, text = _round(write_jba, read_jba, M)
    assert is_isomorphic(back, M)
    assert "ebdid 2 tag <a0, a1> org.example.Tag" in text
    assert "ebdid 1 orient <> java.lang.Boolean" in text


def test_jba_colours_drop_alpha_and_points_are_exact():
    M = build.polygon(
        3, pos=[Point(0, 0, 1), Point(1, 0, 1), Point(0, 1, 1)], col=Color(1, 0, 0), dim=3
    )
    back, text = _round(write_jba, read_jba, M)
    assert "up.xlim.ig.jerboa.demo.ebds.Color3" in text and "\n1 0 0 1.0\n" in text
    assert is_isomorphic(back, M)


def test_jba_errors():
    e = _err(read_jba, "hello\n")
    assert e.line == 1 and "not a .jba file" in e.message
    e = _err(read_jba, JBA.replace("1 0 2 1 1", "1 0 2 1"))
    assert e.line == 11 and "5 integers" in e.message
    e = _err(read_jba, JBA.replace("1 0 2 1 1", "1 0 9 1 1"))
    assert e.line == 11 and "not a dart id" in e.message
    e = _err(read_jba, JBA.replace("1.0 0.5 0.0", "1.0 zero 0.0"))
    assert e.line == 18 and "cannot read the point value" in e.message
    e = _err(read_jba, JBA.replace("version 1", "version 2"))
    assert e.line == 2
    with pytest.raises(NotAGMapError, match="total"):
        P = GMap(1, 1)
        P.set_alpha(0, 0, -1)
        write_jba(P, io.StringIO())


def test_a_value_class_of_an_upper_layer_names_the_module_to_import(monkeypatch):
    from gmaprewrite.gmap import codecs

    monkeypatch.delitem(codecs._CLASSES, "Sym", raising=False)
    with pytest.raises(DataError) as e:
        codecs.text_to_value("Sym(sort='color', index=1)")
    assert "import gmaprewrite.smt" in str(e.value)


def test_a_partly_named_map_keeps_every_name_it_has():
    M = GMap(1, names=["a", "3", 7])
    M.add_darts(2)  # darts 3 and 4, unnamed; "3" is taken by dart 1
    buf = io.StringIO()
    write_gmap(M, buf)
    back = read_gmap(io.StringIO(buf.getvalue()))
    names = [back.name(d) for d in range(len(back))]
    assert names[:3] == ["a", "3", "7"]
    assert names[3] != "3" and len(set(names)) == 5
    assert names[4] == "4"
