"""networkx and meshio interop."""

import networkx as nx
import pytest

from gmaprewrite.category import Graph, Labels
from gmaprewrite.examples.objects import two_faces
from gmaprewrite.interop import from_networkx, read_mesh, to_networkx, write_mesh


def test_networkx_round_trip_keeps_ids_labels_and_bottom():
    G = two_faces()
    back = from_networkx(to_networkx(G))
    assert back == G
    H = Graph(["a", "b"], {"e": ("a", "b")}, {"a": Labels(pos=(0, 0))}, {"e": None})
    assert from_networkx(to_networkx(H)) == H


def test_undirected_and_simple_digraphs():
    U = nx.Graph()
    U.add_node("a", label=1)
    U.add_edge("a", "b", label=0)
    U.add_edge("b", "b", label=1)
    G = from_networkx(U)
    assert G.is_symmetric() and len(G.arcs) == 3 and G.node_label("a") == 1
    D = nx.DiGraph([("x", "y")])
    G = from_networkx(D)
    assert list(G.arcs) == [("x", "y")] and not G.is_symmetric()


def test_meshio_round_trip(tmp_path):
    pytest.importorskip("meshio")
    from gmaprewrite.gmap.build import cube, grid_quads

    for M, name in ((grid_quads(2, 1), "g.vtk"), (cube(dim=2), "c.vtu")):
        write_mesh(M, tmp_path / name)
        R = read_mesh(tmp_path / name)
        assert R.cell_counts() == M.cell_counts() and R.is_valid()


def test_meshio_errors(tmp_path):
    pytest.importorskip("meshio")
    from gmaprewrite.errors import FileFormatError

    bad = tmp_path / "x.vtk"
    bad.write_text("not a mesh")
    with pytest.raises(FileFormatError, match=r"x\.vtk"):
        read_mesh(bad)


_BAD_VTK = """# vtk DataFile Version 4.2
bad
ASCII
DATASET UNSTRUCTURED_GRID
POINTS 3 double
0 0 0 1 0 0 0 1 0
CELLS 1 4
3 0 1 7
CELL_TYPES 1
5
"""


def test_meshio_bad_content_names_cells_and_points(tmp_path):
    meshio = pytest.importorskip("meshio")
    import numpy as np

    from gmaprewrite.errors import FileFormatError

    bad = tmp_path / "bad.vtk"
    bad.write_text(_BAD_VTK)
    with pytest.raises(FileFormatError) as ei:
        read_mesh(bad)
    e = ei.value
    assert e.line is None and "uses vertex 7" in e.message, e
    assert "cell 0 of the file" in e.message and "line" not in e.message, e
    # a non-manifold mesh after a non-polygon cell: faces 0, 1, 2 are the file's cells 1, 2, 3
    pts = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1]], dtype=float)
    tris = np.array([[0, 1, 2], [0, 1, 3], [0, 1, 4]])
    meshio.write_points_cells(
        tmp_path / "nm.vtu", pts, [("line", np.array([[0, 1]])), ("triangle", tris)]
    )
    with pytest.raises(FileFormatError) as ei:
        read_mesh(tmp_path / "nm.vtu")
    e = ei.value
    assert e.line is None and "line" not in e.message, e
    assert "faces 0, 1, 2 are cells 1, 2, 3 of the file" in e.message, e


def test_meshio_own_reason_is_in_the_message(tmp_path, capfd):
    pytest.importorskip("meshio")
    from gmaprewrite.errors import FileFormatError

    junk = tmp_path / "junk.ply"
    junk.write_text("ply\njunk\n")
    with pytest.raises(FileFormatError) as ei:
        read_mesh(junk)
    assert "Couldn't read file" in ei.value.message and "junk.ply" in ei.value.message, ei.value
    out, err = capfd.readouterr()
    assert out == "" and err == ""  # meshio's prints are in the message, not on the terminal
    (tmp_path / "x.foo").write_text("x")
    with pytest.raises(FileFormatError, match=r"unknown mesh format '\.foo'"):
        read_mesh(tmp_path / "x.foo")
