"""Shared helpers of the file formats (private): tokens with columns, numbers, meshes."""

from __future__ import annotations

import os
import re
from collections.abc import Iterator
from fractions import Fraction
from pathlib import Path
from typing import Any

import numpy as np

from ..._files import write_text_atomic
from ...errors import EmbeddingError, FileFormatError, NotAGMapError
from ...limits import read_text_file
from .. import _store_kernels as K
from ..orbit_type import OrbitType
from ..store import GMap

PathLike = str | os.PathLike[str]

_TOKEN = re.compile(r"\S+")


def read_text(source: PathLike | Any) -> tuple[str, str]:
    """``(text, shown path)`` from a path or a text stream."""
    if hasattr(source, "read"):
        return source.read(), getattr(source, "name", "<stream>")
    p = Path(source)
    return read_text_file(p), str(p)


def write_text(dest: PathLike | Any, text: str) -> None:
    """Write *text* to a stream, or to a path atomically (:mod:`gmaprewrite._files`:
    the previous file survives any failure)."""
    if hasattr(dest, "write"):
        dest.write(text)
    else:
        write_text_atomic(dest, text)


def lines(text: str, comment: str = "#") -> Iterator[tuple[int, list[tuple[str, int]]]]:
    """Significant lines as ``(line number, [(token, column), ...])``; comments dropped."""
    for k, raw in enumerate(text.splitlines(), start=1):
        cut = raw.find(comment) if comment else -1
        body = raw if cut < 0 else raw[:cut]
        toks = [(m.group(0), m.start() + 1) for m in _TOKEN.finditer(body)]
        if toks:
            yield k, toks


def parse_float(tok: str, path: str, line: int, col: int, what: str) -> float:
    try:
        v = float(tok)
    except ValueError:
        raise FileFormatError(
            f"{what}: {tok!r} is not a number", path=path, line=line, column=col
        ) from None
    if not np.isfinite(v):
        raise FileFormatError(
            f"{what}: {tok!r} is not a finite number", path=path, line=line, column=col
        )
    return v


def parse_int(tok: str, path: str, line: int, col: int, what: str) -> int:
    try:
        return int(tok)
    except ValueError:
        raise FileFormatError(
            f"{what}: {tok!r} is not an integer", path=path, line=line, column=col
        ) from None


_INT = re.compile(r"[+-]?\d+\Z")
_FRAC = re.compile(r"[+-]?\d+/\d+\Z")


def parse_exact_number(tok: str) -> int | float | Fraction:
    """``"3"`` → 3, ``"1/2"`` → Fraction(1, 2), otherwise a float (``ValueError`` if none)."""
    if _INT.match(tok):
        return int(tok)
    if _FRAC.match(tok):
        f = Fraction(tok)
        return f.numerator if f.denominator == 1 else f
    return float(tok)


def format_number(x: Any) -> str:
    """Exact text of a number: ints as ints, Fractions as p/q, floats by ``repr``."""
    if isinstance(x, bool):
        raise EmbeddingError(f"{x!r} is not a number")
    if isinstance(x, int):
        return str(x)
    if isinstance(x, Fraction):
        return f"{x.numerator}/{x.denominator}"
    return repr(float(x))


def coords_of(value: Any) -> tuple[Any, ...]:
    """The coordinates of a position value: a Point/Vector or a sequence of numbers."""
    if hasattr(value, "coords"):
        return tuple(value.coords)
    if isinstance(value, (tuple, list)):
        return tuple(value)
    raise EmbeddingError(f"position {value!r} has no coordinates")


def xyz_lines(P: np.ndarray) -> list[str]:
    """One ``x y z`` text per row of the positions *P* (planar rows get z = 0)."""
    out = []
    for row in P.tolist():
        xyz = [*row, 0.0][:3] if len(row) == 2 else row
        out.append(" ".join(format_number(x) for x in xyz))
    return out


def mesh_to_gmap(
    path: str,
    positions: np.ndarray,
    faces: list[list[int]],
    vertex_lines: list[int],
    face_lines: list[int],
    *,
    orientable: bool,
    pos_sort: str,
) -> GMap:
    """Build the 2-G-map of a polygon mesh; mesh errors become FileFormatError with lines."""
    from ..build import from_faces

    if pos_sort not in ("point2D", "point3D", "auto"):
        raise EmbeddingError(
            f"pos_sort must be 'point2D', 'point3D' or 'auto', not {pos_sort!r}"
        )
    if pos_sort == "auto":  # 2D when every z is 0: one parse, whatever the file
        flat = positions.shape[1] < 3 or not bool(np.any(positions[:, 2] != 0))
        pos_sort = "point2D" if flat else "point3D"
    if pos_sort == "point2D":
        if positions.shape[1] > 2 and positions.shape[0]:
            bad = np.flatnonzero(positions[:, 2] != 0)
            if bad.size:
                v = int(bad[0])
                raise FileFormatError(
                    f"vertex {v} has z = {positions[v, 2]!r}; pos_sort='point2D' needs z = 0",
                    path=path,
                    line=vertex_lines[v],
                )
        positions = positions[:, :2]
    try:
        return from_faces(faces, positions, orientable=orientable)
    except NotAGMapError as exc:
        det = dict(exc.violations[0].details) if exc.violations else {}
        line = None
        if "face" in det:
            line = face_lines[int(det["face"])]
        elif "vertex" in det:
            line = vertex_lines[int(det["vertex"])]
        msg = exc.message.removeprefix("not a manifold mesh: ")
        if "faces" in det:
            others = ", ".join(str(face_lines[f]) for f in det["faces"])
            msg += f" (faces on lines {others})"
        raise FileFormatError(f"not a manifold mesh: {msg}", path=path, line=line) from None


def gmap_to_mesh(M: GMap, pos: str = "pos") -> tuple[np.ndarray, list[np.ndarray]]:
    """``(positions (V, c), faces)`` of a 2-G-map whose faces are closed polygons.

    Vertices are the ⟨1 2⟩-orbits (numbered by smallest dart), faces the ⟨0 1⟩-orbits;
    each face is listed along one of its two φ-cycles (φ = α1∘α0), the consistent
    orientation when the map is orientable.
    """
    if M.n < 2:
        raise NotAGMapError(f"a polygon mesh is a 2-G-map; this map has dimension {M.n}")
    Mc, _ = M.compacted()
    N = len(Mc)
    A = Mc._alpha[:, :N]
    idx = np.arange(N, dtype=np.int32)
    for k in range(3, Mc.n + 1):
        if not np.array_equal(A[k], idx):
            raise NotAGMapError(f"only maps whose α{k} are loops can be written as a polygon mesh")
    for i in (0, 1):
        if bool((A[i] == idx).any()):
            d = int(np.flatnonzero(A[i] == idx)[0])
            raise NotAGMapError(
                f"dart {M._label_of_dart(int(M.darts()[d]))} is on the {i}-border: mesh faces "
                "must be closed polygons (no α0/α1 loops)"
            )
    if bool((A < 0).any()):
        raise NotAGMapError("the map is partial (a dart lacks an α); it cannot be written")
    col = Mc._col(pos)
    if not bool(col.mask[:N].all()):
        d = int(np.flatnonzero(~col.mask[:N])[0])
        raise EmbeddingError(f"dart {d} has no {pos} value; every vertex needs a position")
    vid = Mc.orbit_ids(OrbitType(range(1, Mc.n + 1)))
    reps, vnum = np.unique(vid, return_inverse=True)
    if col.codec is not None:
        P = col.data[:, reps].T.astype(np.float64)
        values = None
    else:
        values = [coords_of(col.data[r]) for r in reps.tolist()]
        width = {len(c) for c in values}
        if len(width) != 1:
            raise EmbeddingError("positions have different numbers of coordinates")
        P = np.array([[float(x) for x in c] for c in values], dtype=np.float64)
    phi = np.take(A[1], A[0])
    ori = Mc.orientation()
    cmin = K.cycle_min(phi)
    if ori is not None:
        chosen = ori == 0
    else:
        fid = Mc.orbit_ids((0, 1))
        chosen = cmin == np.take(cmin, fid)
    rank = K.cycle_rank(phi, cmin)
    ds = np.flatnonzero(chosen)
    order = np.lexsort((rank[ds], cmin[ds]))
    ds = ds[order]
    starts = cmin[ds]
    cut = np.flatnonzero(starts[1:] != starts[:-1]) + 1
    faces = np.split(vnum[ds], cut) if ds.size else []
    return P, faces
