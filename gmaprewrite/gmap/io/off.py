"""OFF polygon meshes ↔ 2-G-maps with a position embedding.

Reading
-------
Grammar (``#`` starts a comment; blank lines are ignored)::

    header   := "OFF" [nv nf ne]          (also COFF, NOFF, CNOFF, STOFF...: extra
                                           per-vertex columns are then ignored)
    counts   := nv nf [ne]                (unless given on the header line)
    vertex   := x y z                     (nv lines)
    face     := k i1 … ik [r g b [a]]     (nf lines, 0-based vertex indices, k ≥ 3;
                                           a trailing face colour is ignored)

The faces are sewn along the edges they share (α2), the other edges become 2-loops
(the border).  Refused with :class:`~gmaprewrite.errors.FileFormatError` (file, line,
column): malformed lines, wrong counts, indices out of range; and non-manifold input —
an edge shared by 3 or more faces, a vertex whose faces do not form one fan, a face
visiting a vertex twice, and (unless ``orientable=False``) faces that cannot be
oriented consistently.  Nothing is half-built: the map is returned complete or not at
all.  Vertices used by no face are dropped (a G-map has no isolated vertices).

The result has ``pos: ⟨1 2⟩ → point3D`` (float coordinates), or ``point2D`` with
``pos_sort="point2D"`` (then every z must be 0).

Writing
-------
:func:`write_off` lists the ⟨1 2⟩-orbits as vertices (by smallest dart) and each
⟨0 1⟩-orbit as a face, consistently oriented when the map is orientable.  The map must
be a 2-G-map whose faces are closed polygons, with a total position.  Coordinates are
written with ``repr`` (exact round trip of floats).

Examples
--------
>>> import io
>>> from gmaprewrite.gmap.build import cube
>>> buf = io.StringIO(); write_off(cube(dim=2), buf)
>>> M = read_off(io.StringIO(buf.getvalue()))
>>> M.cell_counts(), M.is_closed()
((8, 12, 6), True)
>>> read_off(io.StringIO("OFF\\n3 1 0\\n0 0 0\\n1 0 0\\n0 x 0\\n3 0 1 2\\n"))
Traceback (most recent call last):
...
gmaprewrite.errors.FileFormatError: <stream>:5:3: vertex 2: 'x' is not a number
"""

from __future__ import annotations

import re
from typing import Any

import numpy as np

from ...errors import FileFormatError
from ...limits import refuse_long_lines
from ..store import GMap
from ._common import (
    PathLike,
    Tokens,
    face_lines,
    gmap_to_mesh_flat,
    mesh_to_gmap,
    parse_float,
    parse_int,
    read_bytes,
    shown,
    write_text,
    xyz_lines,
)

__all__ = ["read_off", "write_off"]

_HEADER = re.compile(r"(ST)?(C)?(N)?(4)?OFF\Z")


def read_off(
    source: PathLike | Any, *, orientable: bool = False, pos_sort: str = "point3D"
) -> GMap:
    """Read an OFF file (path or text stream) into a 2-G-map with ``pos`` (see module).

    The text is tokenised and converted with numpy (one pass over the bytes); every
    error is located at its line and column.  Numbers are ASCII (``1_0`` and other
    scripts' digits are refused).  Declared counts are checked against the lines the
    file holds before anything is allocated.

    Examples
    --------
    >>> import io
    >>> square = '''OFF
    ... 4 1 4
    ... 0 0 0
    ... 1 0 0
    ... 1 1 0
    ... 0 1 0
    ... 4 0 1 2 3'''
    >>> M = read_off(io.StringIO(square))
    >>> M.cell_counts(), M.label(0, "pos")
    ((4, 4, 1), Point(0.0, 0.0, 0.0))
    >>> read_off(io.StringIO(square[:15]))
    Traceback (most recent call last):
    ...
    gmaprewrite.errors.FileFormatError: <stream>:4: the file ends before vertex 1 of 4
    >>> read_off(io.StringIO(square.replace("4 0 1 2 3", "4 0 1 2 \u0663")))
    Traceback (most recent call last):
    ...
    gmaprewrite.errors.FileFormatError: <stream>:7:9: face 0: '٣' is not an integer (ASCII digits only, e.g. 12)
    """
    data, path = read_bytes(source)
    refuse_long_lines(data, path)  # before tokenising (limits.max_line_chars)
    T = Tokens(data)
    nlines = len(T.first)

    def ends(what: str) -> FileFormatError:
        return FileFormatError(f"the file ends before {what}", path=path, line=T.lines_total + 1)

    if not nlines:
        raise ends("the OFF header")
    head = T.line_tokens(0, 5)  # a header line of 400 000 tokens is not read whole
    found = int(T.count[0]) - 1
    ln = T.line_of(int(T.first[0]))
    m = _HEADER.match(head[0][0])
    if not m:
        raise FileFormatError(
            f"expected the header 'OFF', found {shown(head[0][0])}",
            path=path,
            line=ln,
            column=head[0][1],
        )
    if m.group(4):
        raise FileFormatError("4OFF (4D vertices) is not supported", path=path, line=ln, column=1)
    extra_vertex_columns = any(m.group(k) for k in (1, 2, 3))
    rest, j = head[1:], 1
    if not rest:
        if nlines < 2:
            raise ends("the counts line 'nv nf ne'")
        rest, j = T.line_tokens(1, 4), 2
        found = int(T.count[1])
        ln = T.line_of(int(T.first[1]))
    if found not in (2, 3):
        raise FileFormatError(
            f"expected the counts 'nv nf ne', found {found} values",
            path=path,
            line=ln,
            column=rest[0][1],
        )
    nv = parse_int(rest[0][0], path, ln, rest[0][1], "vertex count")
    nf = parse_int(rest[1][0], path, ln, rest[1][1], "face count")
    if len(rest) == 3:
        parse_int(rest[2][0], path, ln, rest[2][1], "edge count")
    if nv < 0 or nf < 0:
        raise FileFormatError("negative count", path=path, line=ln, column=rest[0][1])
    # the declared counts against what the file holds: before any allocation
    avail = nlines - j
    if nv > avail:
        raise (
            ends(f"vertex {avail} of {nv}")
            if nv <= 10 * avail + 10
            else FileFormatError(
                f"the header declares {nv} vertices and {nf} faces, but the file has "
                f"{avail} more lines ({len(data)} bytes)",
                path=path,
                line=ln,
                column=rest[0][1],
            )
        )
    if nf > avail - nv:
        left = avail - nv
        raise (
            ends(f"face {left} of {nf}")
            if nf <= 10 * left + 10
            else FileFormatError(
                f"the header declares {nv} vertices and {nf} faces, but the file has "
                f"{avail} more lines ({len(data)} bytes)",
                path=path,
                line=ln,
                column=rest[1][1],
            )
        )
    P, vlines = _vertices(T, path, j, nv, extra_vertex_columns)
    flat, sizes, flines = _faces(T, path, j + nv, nf, nv)
    if j + nv + nf < nlines:
        k = int(T.first[j + nv + nf])
        raise FileFormatError(
            f"unexpected content after the last face: {shown(T.text(k))}",
            path=path,
            line=T.line_of(k),
            column=T.column(k),
        )
    return mesh_to_gmap(
        path, P, (flat, sizes), vlines, flines, orientable=orientable, pos_sort=pos_sort
    )


class _Lines:
    """The file lines of significant lines, computed when an error needs one."""

    def __init__(self, T: Tokens, first: np.ndarray) -> None:
        self.T, self.first = T, first

    def __getitem__(self, k: int) -> int:
        return self.T.line_of(int(self.first[k]))

    def __len__(self) -> int:
        return len(self.first)


def _vertices(T: Tokens, path: str, j: int, nv: int, extra: bool) -> tuple[np.ndarray, _Lines]:
    """The ``(nv, 3)`` positions of significant lines ``j … j+nv−1``, and their lines."""
    count = T.count[j : j + nv]
    first = T.first[j : j + nv]
    vlines = _Lines(T, first)
    bad = np.flatnonzero((count < 3) | ((count != 3) if not extra else False))
    if bad.size:
        v = int(bad[0])
        k = int(first[v])
        raise FileFormatError(
            f"vertex {v}: expected 3 coordinates 'x y z', found {int(count[v])} values",
            path=path,
            line=T.line_of(k),
            column=T.column(k),
        )
    if not nv:
        return np.zeros((0, 3), dtype=np.float64), vlines
    a, b = int(first[0]), int(first[-1] + count[-1])
    vals = None
    if T.bad_bytes(a, b, b"0123456789.eE+-") is None:
        vals = T.floats(a, b)
    if vals is None:  # the slow way: locate the culprit, or read nan/inf when allowed
        vals = np.array(
            [
                parse_float(T.text(k), path, *T.where(k), f"vertex {v}")
                for v in range(nv)
                for k in range(int(first[v]), int(first[v] + count[v]))
            ],
            dtype=np.float64,
        )
    if extra:  # keep x y z of each line
        cols = np.concatenate([np.arange(f, f + 3) for f in (first - a).tolist()])
        vals = vals[cols]
    return vals.reshape(nv, 3), vlines


def _faces(T: Tokens, path: str, j: int, nf: int, nv: int) -> tuple[np.ndarray, np.ndarray, _Lines]:
    """``(flat vertex indices, sizes, lines)`` of the faces on significant lines
    ``j … j+nf−1`` (a trailing colour of up to 4 numbers is checked and ignored)."""
    count = T.count[j : j + nf]
    first = T.first[j : j + nf]
    flines = _Lines(T, first)
    if not nf:
        return np.zeros(0, np.int64), np.zeros(0, np.int64), flines
    a, b = int(first[0]), int(first[-1] + count[-1])
    whole = T.int_range(a, b)
    if whole is not None:
        ksz = whole[first - a]
        kok = np.ones(nf, dtype=bool)
    else:
        ksz, kok = T.ints(first)
    for f in np.flatnonzero(~kok)[:1].tolist():
        parse_int(T.text(int(first[f])), path, *T.where(int(first[f])), f"face {f} size")
    small = np.flatnonzero(ksz < 3)
    if small.size:
        f = int(small[0])
        raise FileFormatError(
            f"face {f} has {int(ksz[f])} vertices; a face needs at least 3",
            path=path,
            line=flines[f],
            column=T.column(int(first[f])),
        )
    extra = count - 1 - ksz
    bad = np.flatnonzero((extra < 0) | (extra > 4))
    if bad.size:
        f = int(bad[0])
        k = int(first[f] + count[f] - 1)
        raise FileFormatError(
            f"face {f}: expected {int(ksz[f])} vertex indices (and at most a colour), found "
            f"{int(count[f]) - 1} values",
            path=path,
            line=flines[f],
            column=T.column(k),
        )
    total = int(ksz.sum())
    if whole is not None and not extra.any():
        keep = np.ones(whole.size, dtype=bool)
        keep[first - a] = False
        vals = whole[keep]
        idx = None
    elif not extra.any():
        idx = np.arange(a, b)
        keep = np.ones(idx.size, dtype=bool)
        keep[first - a] = False
        idx = idx[keep]
    else:
        starts = np.repeat(first + 1, ksz)
        offs = np.arange(total) - np.repeat(np.cumsum(ksz) - ksz, ksz)
        idx = starts + offs
        for f in np.flatnonzero(extra).tolist():  # colours: numbers, ignored
            for k in range(int(first[f] + 1 + ksz[f]), int(first[f] + count[f])):
                parse_float(T.text(k), path, *T.where(k), f"face {f} colour")
    if idx is not None:
        vals, ok = T.ints(idx)
        if not ok.all():
            t = int(np.flatnonzero(~ok)[0])
            k = int(idx[t])
            f = int(np.searchsorted(np.cumsum(ksz), t, side="right"))
            parse_int(T.text(k), path, *T.where(k), f"face {f}")
    out = np.flatnonzero((vals < 0) | (vals >= nv))
    if out.size:
        t = int(out[0])
        f = int(np.searchsorted(np.cumsum(ksz), t, side="right"))
        k = int(first[f]) + 1 + (t - int((np.cumsum(ksz) - ksz)[f]))
        raise FileFormatError(
            f"face {f} uses vertex {int(vals[t])}, but there are {nv} vertices (0..{nv - 1})",
            path=path,
            line=T.line_of(k),
            column=T.column(k),
        )
    return vals, ksz.astype(np.int64), flines


def write_off(M: GMap, dest: PathLike | Any, *, pos: str = "pos") -> None:
    """Write a 2-G-map with a position embedding as an OFF file (see module).

    Examples
    --------
    >>> import io
    >>> from gmaprewrite.gmap.build import grid_quads
    >>> buf = io.StringIO()
    >>> write_off(grid_quads(2, 1), buf)
    >>> lines = buf.getvalue().splitlines()
    >>> lines[2], lines[-2:]          # V F E, then one line per face
    ('6 2 7', ['4 0 1 2 3', '4 1 4 5 2'])
    >>> read_off(io.StringIO(buf.getvalue())).cell_counts()
    (6, 7, 2)
    """
    P, flat, sizes = gmap_to_mesh_flat(M, pos)
    out = ["OFF", "# written by gmaprewrite", f"{len(P)} {len(sizes)} {M.orbit_count((0, 2))}"]
    out.extend(xyz_lines(P))
    out.extend(face_lines(flat, sizes, 0, None))
    write_text(dest, "\n".join(out) + "\n")
