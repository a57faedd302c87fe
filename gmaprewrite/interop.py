"""Interoperability: networkx graphs, and more mesh formats through meshio.

- :func:`to_networkx` / :func:`from_networkx` — a :class:`~gmaprewrite.category.Graph`
  as a networkx ``MultiDiGraph`` (node and edge attribute ``label``, ⊥ = ``None``, arc
  ids as edge keys) and back; an undirected networkx graph becomes a symmetric graph
  (each edge two arcs, a self-loop one arc, SPEC §1).
- :func:`read_mesh` / :func:`write_mesh` — any polygon-mesh format meshio knows (VTK,
  VTU, STL, PLY, Gmsh, XDMF, …) to and from a 2-G-map with a ``pos`` embedding.  meshio
  is the optional extra ``mesh`` (``pip install 'gmaprewrite[mesh]'``); OFF and OBJ
  need nothing (:mod:`gmaprewrite.gmap.io`).

Examples
--------
>>> from gmaprewrite.category import Graph
>>> G = Graph.undirected("ab", [("a", "b", 0), ("a", "a", 1)], {"a": 7})
>>> nxg = to_networkx(G)
>>> nxg.number_of_nodes(), nxg.number_of_edges(), nxg.nodes["b"]["label"] is None
(2, 3, True)
>>> from_networkx(nxg) == G
True
>>> import networkx as nx
>>> H = from_networkx(nx.path_graph(3))
>>> len(H.arcs), H.is_symmetric()
(4, True)
"""

from __future__ import annotations

import contextlib
import io
from collections.abc import Hashable
from pathlib import Path
from typing import Any

from .category.graph import Graph
from .category.isomorphism import to_networkx as _to_networkx
from .errors import FileFormatError, GmapRewriteError
from .limits import clip

__all__ = ["from_networkx", "mesh_formats", "read_mesh", "to_networkx", "write_mesh"]


def to_networkx(G: Graph):  # -> nx.MultiDiGraph
    """The graph as a networkx ``MultiDiGraph``: attribute ``label`` on nodes and edges
    (``None`` for ⊥), arc ids as edge keys (:func:`gmaprewrite.category.to_networkx`).

    Examples
    --------
    >>> from gmaprewrite.examples.teaching import fig7
    >>> nxg = to_networkx(fig7().G)
    >>> dict(nxg.nodes(data="label")), sorted(nxg.edges(keys=True))[:2]
    ({'a': 1, 'b': 3, 'c': 5}, [('a', 'a', ('a', 2, 'a')), ('a', 'c', ('a', 4, 'c'))])
    """
    return _to_networkx(G)


def from_networkx(nxg: Any, *, label: str = "label") -> Graph:
    """A :class:`~gmaprewrite.category.Graph` from a networkx graph.

    Parameters
    ----------
    nxg
        A ``MultiDiGraph`` / ``DiGraph`` (each edge one arc; edge keys of a multigraph
        become arc ids, otherwise ``(u, v)``), or an undirected ``Graph`` / ``MultiGraph``
        (each edge the two arcs ``(u, label, v)`` and ``(v, label, u)``, a self-loop one
        arc, as :meth:`Graph.undirected` builds them).
    label
        The node / edge attribute holding the label; missing or ``None`` is ⊥.

    Examples
    --------
    >>> import networkx as nx
    >>> from gmaprewrite.examples.teaching import fig7
    >>> from_networkx(to_networkx(fig7().G)) == fig7().G              # a round trip
    True
    >>> D = nx.DiGraph(); D.add_edge("u", "v", label=0)
    >>> print(from_networkx(D))                                         # one arc per edge
    V = {u:⊥, v:⊥}; E = {u –0→ v}
    """
    nodes = list(nxg.nodes)
    node_labels = {v: d.get(label) for v, d in nxg.nodes(data=True) if d.get(label) is not None}
    if nxg.is_directed():
        arcs: dict[Hashable, tuple[Hashable, Hashable]] = {}
        arc_labels: dict[Hashable, Any] = {}
        if nxg.is_multigraph():
            items = ((k, u, v, d) for u, v, k, d in nxg.edges(keys=True, data=True))
        else:
            items = (((u, v), u, v, d) for u, v, d in nxg.edges(data=True))
        for k, u, v, d in items:
            if k in arcs:
                k = (u, v, k)
            arcs[k] = (u, v)
            if d.get(label) is not None:
                arc_labels[k] = d.get(label)
        return Graph(nodes, arcs, node_labels, arc_labels)
    edges = [(u, v, d.get(label)) for u, v, d in nxg.edges(data=True)]
    return Graph.undirected(nodes, edges, node_labels)


# -- meshes through meshio ------------------------------------------------------------------------
def _meshio() -> Any:
    try:
        import meshio
    except ImportError:  # pragma: no cover - depends on the installation
        raise GmapRewriteError(
            "reading and writing meshes other than OFF and OBJ needs meshio: "
            "pip install 'gmaprewrite[mesh]'"
        ) from None
    return meshio


_POLYGONS = {"triangle": 3, "quad": 4, "polygon": None}


def read_mesh(path: str | Path, *, pos_sort: str | None = None, orientable: bool = False):
    """Read a polygon mesh in any format meshio reads, as a 2-G-map with ``pos``.

    Surface cells (triangles, quads, polygons) become faces; other cells (lines,
    vertices, volumes) are ignored.  Non-orientable surfaces are read (G-maps represent
    them); ``orientable=True`` requires an orientable one.  ``pos_sort`` is ``"point2D"`` when every z is 0
    (default) or ``"point3D"``.

    Raises
    ------
    FileFormatError
        When meshio does not know the format, cannot read the file (what meshio said is
        part of the message) or the mesh is not a manifold surface (faces named by the
        file's cell numbers, points and cells numbered from 0).

    Examples
    --------
    >>> import os, tempfile
    >>> from gmaprewrite.gmap.build import grid_quads
    >>> with tempfile.TemporaryDirectory() as tmp:
    ...     write_mesh(grid_quads(2, 1), os.path.join(tmp, "grid.vtk"))
    ...     M = read_mesh(os.path.join(tmp, "grid.vtk"))
    >>> M.cell_counts(), M.storage()                         # z = 0 everywhere: 2D points
    ((6, 7, 2), {'pos': 'point2D/float'})
    """
    import numpy as np

    from .gmap.io._common import mesh_to_gmap

    meshio = _meshio()
    p = str(path)
    if not mesh_formats(p):
        raise FileFormatError(
            f"unknown mesh format {''.join(Path(p).suffixes)!r} (meshio reads "
            f"{' '.join(sorted(meshio.extension_to_filetypes))})",
            path=p,
        )
    said_out, said_err = io.StringIO(), io.StringIO()
    try:  # meshio prints its reasons and calls sys.exit on some bad files: keep them
        with contextlib.redirect_stdout(said_out), contextlib.redirect_stderr(said_err):
            mesh = meshio.read(p)
    except (Exception, SystemExit) as exc:
        said = (said_out.getvalue() + "\n" + said_err.getvalue()).splitlines()
        if not isinstance(exc, SystemExit):
            said.append(str(exc))
        why = "; ".join(" ".join(x.split()) for x in said if x.strip()) or "unreadable"
        raise FileFormatError(f"meshio cannot read this file: {clip(why)}", path=p) from None
    points = np.asarray(mesh.points, dtype=np.float64)
    faces: list[list[int]] = []
    cells: list[int] = []  # the file's (0-based) cell number of each face
    at = 0
    for block in mesh.cells:
        rows = np.asarray(block.data)
        if block.type in _POLYGONS or block.type.startswith("polygon"):
            faces += [[int(x) for x in row] for row in rows]
            cells += range(at, at + len(rows))
        at += len(rows)
    if not faces:
        raise FileFormatError("the mesh has no polygon cells (triangles, quads, polygons)", path=p)
    if pos_sort is None:
        flat = points.shape[1] < 3 or not np.any(points[:, 2] != 0)
        pos_sort = "point2D" if flat else "point3D"
    if points.shape[1] < 3:
        points = np.column_stack([points, np.zeros((points.shape[0], 3 - points.shape[1]))])
    return mesh_to_gmap(
        p, points, faces, None, None, orientable=orientable, pos_sort=pos_sort, cell_numbers=cells
    )


def mesh_formats(path: str | Path) -> list[str]:
    """The meshio formats the extension of *path* names (``[]``: none; meshio's own
    rule, the longest compound suffix last).

    Examples
    --------
    >>> mesh_formats("a.vtu"), mesh_formats("a.txt")
    (['vtu'], [])
    """
    table = _meshio().extension_to_filetypes
    ext, out = "", []
    for suffix in reversed(Path(path).suffixes):
        ext = (suffix + ext).lower()
        out += table.get(ext, [])
    return out


def write_mesh(
    M: Any, path: str | Path, *, file_format: str | None = None, pos: str = "pos"
) -> None:
    """Write a 2-G-map with closed polygon faces in any format meshio writes (by the
    extension, or *file_format*).  Triangles and quads are written as such, other faces
    as ``polygon`` cells when the format allows.

    Examples
    --------
    >>> import os, tempfile
    >>> from gmaprewrite.gmap.build import cube
    >>> with tempfile.TemporaryDirectory() as tmp:
    ...     write_mesh(cube(dim=2), os.path.join(tmp, "cube.vtu"))
    ...     M = read_mesh(os.path.join(tmp, "cube.vtu"))
    >>> M.cell_counts(), M.is_closed(), M.storage()
    ((8, 12, 6), True, {'pos': 'point3D/float'})
    """
    import numpy as np

    from .gmap.io._common import gmap_to_mesh

    meshio = _meshio()
    P, faces = gmap_to_mesh(M, pos)
    if P.shape[1] == 2:
        P = np.column_stack([P, np.zeros(P.shape[0])])
    by_size: dict[int, list[list[int]]] = {}
    for f in faces:
        by_size.setdefault(len(f), []).append([int(x) for x in f])
    cells = []
    for k, fs in sorted(by_size.items()):
        kind = {3: "triangle", 4: "quad"}.get(k, "polygon")
        cells.append((kind, np.array(fs, dtype=np.int64)))
    from ._files import atomic_path

    try:
        with atomic_path(path) as tmp:
            meshio.write_points_cells(str(tmp), P, cells, file_format=file_format)
    except GmapRewriteError:
        raise
    except (Exception, SystemExit) as exc:
        raise FileFormatError(f"meshio cannot write this mesh: {exc}", path=str(path)) from None
