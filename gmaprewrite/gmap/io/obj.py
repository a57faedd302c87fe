"""Wavefront OBJ polygon meshes ↔ 2-G-maps with a position embedding.

Reading
-------
Statements used (one per line, ``#`` starts a comment)::

    v x y z [w]            a vertex (a ``w`` and trailing vertex colours are ignored)
    f a b c …              a face of ≥ 3 vertices; each reference is ``i``, ``i/t``,
                           ``i//n`` or ``i/t/n`` with i 1-based, or negative (relative
                           to the vertices read so far)

Ignored: ``vt vn vp g o s usemtl mtllib``.  Any other statement (``l``, ``p``,
free-form curves…) is refused with its line, as are malformed numbers and references
(with the column); then a line longer than ``limits.max_line_chars`` is refused
before the numbers are tokenised (the whole file's ``max_file_bytes`` is checked before
it is read).  Faces are sewn along shared edges exactly as for OFF
(:mod:`gmaprewrite.gmap.io.off`), with the same non-manifold refusals and the same
``orientable`` and ``pos_sort`` options.

Writing
-------
``v`` lines for the ⟨1 2⟩-orbits, ``f`` lines (1-based) for the ⟨0 1⟩-orbits,
consistently oriented when the map is orientable.

Examples
--------
>>> import io
>>> text = "v 0 0 0\\nv 1 0 0\\nv 1 1 0\\nv 0 1 0\\nf 1 2 3 4\\n"
>>> M = read_obj(io.StringIO(text), pos_sort="point2D")
>>> M.cell_counts(), M.label(0, "pos")
((4, 4, 1), Point(0.0, 0.0))
>>> read_obj(io.StringIO("v 0 0 0\\nv 1 0 0\\nv 0 1 0\\nf 1 2 9\\n"))
Traceback (most recent call last):
...
gmaprewrite.errors.FileFormatError: <stream>:4:7: face 0 uses vertex 9, but only 3 vertices are defined
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ...errors import FileFormatError
from ...limits import refuse_long_lines
from ..store import GMap
from ._common import (
    _TOKEN,
    PathLike,
    Tokens,
    face_lines,
    gmap_to_mesh_flat,
    mesh_to_gmap,
    parse_float,
    parse_int,
    read_text,
    shown,
    write_text,
    xyz_lines,
)

__all__ = ["read_obj", "write_obj"]

_IGNORED = {"vt", "vn", "vp", "g", "o", "s", "usemtl", "mtllib"}


def read_obj(
    source: PathLike | Any, *, orientable: bool = False, pos_sort: str = "point3D"
) -> GMap:
    """Read an OBJ file (path or text stream) into a 2-G-map with ``pos`` (see module).

    Each line's statement is read before the rest of the line (an unknown statement is
    refused at once, however long its line); vertex and plain face lines are converted
    with numpy; texture and normal references (``i/t``, ``i//n``, ``i/t/n``) must be
    integers naming ``vt`` / ``vn`` lines of the file.

    Examples
    --------
    >>> from gmaprewrite.data.meshes import sample_path
    >>> M = read_obj(sample_path("cube.obj"))
    >>> M.cell_counts(), M.is_closed(), M.euler_characteristic()
    ((8, 12, 6), True, 2)
    >>> import io
    >>> read_obj(io.StringIO("v 0 0 0\\nv 1 0 0\\nv 0 1 0\\nf 1/9/9 2/x/ 3//zz\\n"))
    Traceback (most recent call last):
    ...
    gmaprewrite.errors.FileFormatError: <stream>:4:5: face 0: texture reference 9, but the file defines 0 texture coordinates (vt)
    """
    text, path = read_text(source)
    vrows: list[str] = []
    vlines: list[int] = []
    frows: list[str] = []
    flines: list[int] = []
    fbase: list[int] = []  # vertices read before each face (relative references)
    nvt = nvn = 0
    for ln, raw in enumerate(text.split("\n"), start=1):
        cut = raw.find("#")
        body = raw if cut < 0 else raw[:cut]
        parts = body.split(None, 1)
        if not parts:
            continue
        kw = parts[0]
        rest = parts[1] if len(parts) > 1 else ""
        if kw == "v":
            vrows.append(rest)
            vlines.append(ln)
        elif kw == "f":
            frows.append(rest)
            flines.append(ln)
            fbase.append(len(vrows))
        elif kw == "vt":
            nvt += 1
        elif kw == "vn":
            nvn += 1
        elif kw not in _IGNORED:
            raise FileFormatError(
                f"unsupported OBJ statement {shown(kw)}: only polygon meshes (v, f) are read",
                path=path,
                line=ln,
                column=body.find(kw) + 1,
            )
    # before tokenising (a 160 MB file of 160 kB vertex lines took > 10 s to refuse)
    refuse_long_lines(text, path)
    lines_ = _RawLines(text)
    P = _obj_vertices(vrows, vlines, lines_, path)
    flat, sizes = _obj_faces(frows, flines, fbase, len(vrows), nvt, nvn, lines_, path)
    return mesh_to_gmap(
        path, P, (flat, sizes), vlines, flines, orientable=orientable, pos_sort=pos_sort
    )


class _RawLines:
    """The text's lines, split once when an error needs one (private)."""

    def __init__(self, text: str) -> None:
        self.text = text
        self._lines: list[str] | None = None

    def __getitem__(self, ln: int) -> list[tuple[str, int]]:
        if self._lines is None:
            self._lines = self.text.split("\n")
        raw = self._lines[ln - 1]
        cut = raw.find("#")
        body = raw if cut < 0 else raw[:cut]
        return [(m.group(0), m.start() + 1) for m in _TOKEN.finditer(body)]


def _obj_vertices(vrows: list[str], vlines: list[int], raw: _RawLines, path: str) -> np.ndarray:
    nv = len(vrows)
    if not nv:
        return np.zeros((0, 3), dtype=np.float64)
    T = Tokens("\n".join(vrows).encode("utf-8", "surrogateescape"), comment=b"")
    vals = None
    shape_ok = len(T.first) == nv and bool(((T.count >= 3) & (T.count <= 7)).all())
    if shape_ok and T.bad_bytes(0, len(T), b"0123456789.eE+-") is None:
        vals = T.floats(0, len(T))
    if vals is None:  # the slow way: locate the culprit, or read nan/inf when allowed
        slow = []
        for v, ln in enumerate(vlines):
            toks = raw[ln]
            if len(toks) < 4 or len(toks) > 8:
                raise FileFormatError(
                    f"vertex {v + 1}: expected 'v x y z [w]', found {len(toks) - 1} values",
                    path=path,
                    line=ln,
                    column=toks[0][1],
                )
            slow.extend(parse_float(t, path, ln, c, f"vertex {v + 1}") for t, c in toks[1:])
        if not shape_ok:  # pragma: no cover - the loop above refuses every such row
            raise FileFormatError("unreadable vertex coordinates", path=path)
        vals = np.array(slow, dtype=np.float64)
        counts = np.array([len(raw[ln]) - 1 for ln in vlines], dtype=np.int64)
        if not np.array_equal(counts, T.count):  # Unicode spaces split the text's tokens
            first = np.concatenate(([0], np.cumsum(counts)[:-1]))
            cols = np.repeat(first, 3) + np.tile(np.arange(3), nv)
            return vals[cols].reshape(nv, 3)
    if bool((T.count == 3).all()):
        return vals.reshape(nv, 3)
    cols = np.repeat(T.first, 3) + np.tile(np.arange(3), nv)
    return vals[cols].reshape(nv, 3)


def _obj_faces(
    frows: list[str],
    flines: list[int],
    fbase: list[int],
    nv: int,
    nvt: int,
    nvn: int,
    raw: _RawLines,
    path: str,
) -> tuple[np.ndarray, np.ndarray]:
    nf = len(frows)
    if not nf:
        return np.zeros(0, np.int64), np.zeros(0, np.int64)
    joined = "\n".join(frows)
    if "/" not in joined:
        T = Tokens(joined.encode("utf-8", "surrogateescape"), comment=b"")
        if len(T.first) == nf and bool((T.count >= 3).all()):
            vals = T.int_range(0, len(T))
            if vals is not None:
                base = np.repeat(np.asarray(fbase, dtype=np.int64), T.count)
                idx = np.where(vals < 0, base + vals, vals - 1)
                if not bool((vals == 0).any()) and bool(((idx >= 0) & (idx < nv)).all()):
                    return idx, T.count.astype(np.int64)
    # the general path: references with texture / normal parts, and every error located
    flat: list[int] = []
    sizes: list[int] = []
    for fno, ln in enumerate(flines):
        toks = raw[ln]
        if len(toks) < 4:
            raise FileFormatError(
                f"face {fno} has {len(toks) - 1} vertices; a face needs at least 3",
                path=path,
                line=ln,
                column=toks[0][1],
            )
        for t, c in toks[1:]:
            flat.append(_reference(t, c, ln, fno, fbase[fno], nv, nvt, nvn, path))
        sizes.append(len(toks) - 1)
    return np.asarray(flat, dtype=np.int64), np.asarray(sizes, dtype=np.int64)


def _reference(
    t: str, c: int, ln: int, fno: int, base: int, nv: int, nvt: int, nvn: int, path: str
) -> int:
    """The 0-based vertex of one face reference ``i``, ``i/t``, ``i//n`` or ``i/t/n``;
    its texture and normal parts are checked against the ``vt`` / ``vn`` lines."""
    parts = t.split("/")
    if len(parts) > 3:
        raise FileFormatError(
            f"face {fno}: {shown(t)} is not a reference i, i/t, i//n or i/t/n",
            path=path,
            line=ln,
            column=c,
        )
    i = _index(parts[0], "vertex", base, nv, c, ln, fno, path, None)
    col = c + len(parts[0]) + 1
    for k, (what, count, stmt) in enumerate(
        (("texture", nvt, "texture coordinates (vt)"), ("normal", nvn, "normals (vn)")), 1
    ):
        if k >= len(parts):
            break
        piece = parts[k]
        if piece == "" and k == 1 and len(parts) == 3:
            col += 1  # i//n: no texture part
            continue
        _index(piece, what, count, count, col, ln, fno, path, stmt)
        col += len(piece) + 1
    return i


def _index(
    piece: str,
    what: str,
    base: int,
    total: int,
    col: int,
    ln: int,
    fno: int,
    path: str,
    stmt: str | None,
) -> int:
    """A 1-based (or negative, relative to *base* read so far) reference, 0-based."""
    if piece == "":
        raise FileFormatError(f"face {fno}: empty {what} reference", path=path, line=ln, column=col)
    i = parse_int(piece, path, ln, col, f"face {fno} {what} reference")
    if i == 0:
        raise FileFormatError(
            f"face {fno}: {what} references are 1-based (or negative); 0 is invalid",
            path=path,
            line=ln,
            column=col,
        )
    if i < 0:
        j = base + i + 1
        if j < 1:
            raise FileFormatError(
                f"face {fno}: relative reference {piece} goes before the first {what}",
                path=path,
                line=ln,
                column=col,
            )
        return j - 1
    if i > total:
        if stmt is None:
            msg = f"face {fno} uses vertex {i}, but only {total} vertices are defined"
        else:
            msg = f"face {fno}: {what} reference {i}, but the file defines {total} {stmt}"
        raise FileFormatError(msg, path=path, line=ln, column=col)
    return i - 1


def write_obj(M: GMap, dest: PathLike | Any, *, pos: str = "pos") -> None:
    """Write a 2-G-map with a position embedding as an OBJ file (see module).

    Examples
    --------
    >>> import io
    >>> from gmaprewrite.gmap.build import grid_quads
    >>> buf = io.StringIO()
    >>> write_obj(grid_quads(2, 1), buf)
    >>> [l for l in buf.getvalue().splitlines() if l.startswith("f")]
    ['f 1 2 3 4', 'f 2 5 6 3']
    >>> read_obj(io.StringIO(buf.getvalue())).cell_counts()
    (6, 7, 2)
    """
    P, flat, sizes = gmap_to_mesh_flat(M, pos)
    out = ["# written by gmaprewrite"]
    out.extend("v " + xyz for xyz in xyz_lines(P))
    out.extend(face_lines(flat, sizes, 1, "f"))
    write_text(dest, "\n".join(out) + "\n")
