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
from ...limits import current, read_file_bytes, read_stream, read_text_file
from .. import _store_kernels as K
from ..orbit_type import OrbitType
from ..store import GMap

PathLike = str | os.PathLike[str]

_TOKEN = re.compile(r"\S+")


def read_text(source: PathLike | Any) -> tuple[str, str]:
    """``(text, shown path)`` from a path or a text stream (at most
    ``limits.max_file_bytes``, checked before reading)."""
    if hasattr(source, "read"):
        name = str(getattr(source, "name", "<stream>"))
        return read_stream(source, name), name
    p = Path(source)
    return read_text_file(p), str(p)


def read_bytes(source: PathLike | Any) -> tuple[bytes, str]:
    """``(bytes, shown path)`` from a path or a stream (text streams are encoded; at
    most ``limits.max_file_bytes``, checked before reading)."""
    if hasattr(source, "read"):
        name = str(getattr(source, "name", "<stream>"))
        data = read_stream(source, name)
        if isinstance(data, str):
            data = data.encode("utf-8", "surrogateescape")
        return data, name
    p = Path(source)
    return read_file_bytes(p), str(p)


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


#: the longest piece of a culprit quoted in a message (a 10 MB bad token is not echoed)
SHOWN = 200


def shown(tok: str) -> str:
    """``repr(tok)``, cut to :data:`SHOWN` characters with the length said.

    Examples
    --------
    >>> shown("x" * 1000)[-25:]
    "xxxxx'… (1000 characters)"
    """
    if len(tok) <= SHOWN:
        return repr(tok)
    return f"{tok[:SHOWN]!r}… ({len(tok)} characters)"


# ASCII only: Python's float() and int() also take '1_0' and other scripts' digits
_FLOAT_TEXT = re.compile(r"[+-]?(?:[0-9]+\.?[0-9]*|\.[0-9]+)(?:[eE][+-]?[0-9]+)?\Z")
_NONFINITE = re.compile(r"[+-]?(?:nan|inf|infinity)\Z", re.IGNORECASE)
_INT_TEXT = re.compile(r"[+-]?[0-9]+\Z")


def _ascii_hint(tok: str, example: str = "1.5 or -2e3") -> str:
    """Why a token Python's float() would take is refused here."""
    if len(tok) > SHOWN:
        return ""
    try:
        float(tok)
    except ValueError:
        return ""
    return f" (ASCII digits only, e.g. {example})"


def parse_float(tok: str, path: str, line: int, col: int, what: str) -> float:
    """A finite number written with ASCII digits (``1.5``, ``-2e3``), or a located
    :class:`~gmaprewrite.errors.FileFormatError`; ``nan``, ``inf`` and overflowing
    numbers only with ``limits(allow_nonfinite=True)`` (``--allow-nonfinite``).

    Examples
    --------
    >>> parse_float("1_0", "f.off", 3, 1, "vertex 0")
    Traceback (most recent call last):
    ...
    gmaprewrite.errors.FileFormatError: f.off:3:1: vertex 0: '1_0' is not a number (ASCII digits only, e.g. 1.5 or -2e3)
    >>> parse_float("-inf", "f.off", 3, 1, "vertex 0")
    Traceback (most recent call last):
    ...
    gmaprewrite.errors.FileFormatError: f.off:3:1: vertex 0: '-inf' is not a finite number
    >>> from gmaprewrite.limits import limits
    >>> with limits(allow_nonfinite=True):
    ...     parse_float("-inf", "f.off", 3, 1, "vertex 0"), parse_float("1e999", "f.off", 3, 1, "x")
    (-inf, inf)
    """
    allow = current().allow_nonfinite
    if not _FLOAT_TEXT.match(tok):
        if _NONFINITE.match(tok) and allow:
            return float(tok)
        if _NONFINITE.match(tok):
            raise FileFormatError(
                f"{what}: {shown(tok)} is not a finite number", path=path, line=line, column=col
            )
        raise FileFormatError(
            f"{what}: {shown(tok)} is not a number{_ascii_hint(tok)}",
            path=path,
            line=line,
            column=col,
        )
    v = float(tok)
    if not np.isfinite(v) and not allow:
        raise FileFormatError(
            f"{what}: {shown(tok)} is not a finite number", path=path, line=line, column=col
        )
    return v


def parse_int(tok: str, path: str, line: int, col: int, what: str) -> int:
    """An integer written with ASCII digits, or a located error.

    Examples
    --------
    >>> parse_int("\u0661", "f.off", 9, 3, "face 0")
    Traceback (most recent call last):
    ...
    gmaprewrite.errors.FileFormatError: f.off:9:3: face 0: '١' is not an integer (ASCII digits only, e.g. 12)
    """
    if not _INT_TEXT.match(tok):
        raise FileFormatError(
            f"{what}: {shown(tok)} is not an integer{_ascii_hint(tok, '12')}",
            path=path,
            line=line,
            column=col,
        )
    lim = current().max_digits
    if len(tok.lstrip("+-")) > lim:
        raise FileFormatError(
            f"{what}: {shown(tok)} has {len(tok.lstrip('+-'))} digits, above the limit {lim}"
            " (gmaprewrite.limits)",
            path=path,
            line=line,
            column=col,
        )
    return int(tok)


class Tokens:
    """The whitespace-separated tokens of a text, found with numpy (private).

    ``start``/``end`` are byte offsets into ``data`` (comments blanked); ``first`` the
    index of the first token of each significant line and ``count`` its number of
    tokens.  Line numbers are computed on demand (:meth:`line_of`, :meth:`lines_of`);
    columns are 1-based byte columns (characters for ASCII lines).
    """

    def __init__(self, data: bytes, comment: bytes = b"#") -> None:
        arr = np.frombuffer(data, dtype=np.uint8)
        nl = np.flatnonzero(arr == 10)
        if comment and comment in data:
            # blank each line from its first '#' to its end
            hp = np.flatnonzero(arr == comment[0])
            hl = np.searchsorted(nl, hp)
            firsts = np.concatenate(([True], hl[1:] != hl[:-1]))
            hp, hl = hp[firsts], hl[firsts]
            ends = np.concatenate((nl, [arr.size]))
            stop = ends[hl]
            arr = arr.copy()
            if hp.size < 4096:
                for x, y in zip(hp.tolist(), stop.tolist()):
                    arr[x:y] = 32
            else:
                diff = np.zeros(arr.size + 1, dtype=np.int32)
                np.add.at(diff, hp, 1)
                np.add.at(diff, stop, -1)
                arr[np.cumsum(diff[:-1]) > 0] = 32
            data = arr.tobytes()
        self.data = data
        self.arr = arr
        self.nl = nl
        ws = arr <= 32
        if arr.size:
            edge = np.flatnonzero(ws[1:] != ws[:-1]) + 1  # where runs change
            starts = edge[~ws[edge]]
            ends = edge[ws[edge]]
            if not ws[0]:
                starts = np.concatenate(([0], starts))
            if not ws[-1]:
                ends = np.concatenate((ends, [arr.size]))
            self.start, self.end = starts, ends
        else:
            self.start = self.end = np.zeros(0, dtype=np.int64)
        T = self.start.size
        if T:
            if T > 1:
                # a token starts a line when the gap before it holds a newline
                bounds = np.empty(2 * (T - 1), dtype=np.int64)
                bounds[0::2] = self.end[:-1]
                bounds[1::2] = self.start[1:]
                gaps = np.logical_or.reduceat(arr == 10, bounds)[0::2]
                self.first = np.concatenate(([0], np.flatnonzero(gaps) + 1))
            else:
                self.first = np.zeros(1, dtype=np.int64)
            self.count = np.diff(np.concatenate((self.first, [T])))
        else:
            self.first = self.count = np.zeros(0, dtype=np.int64)
        self.lines_total = nl.size + (1 if data and not data.endswith(b"\n") else 0)

    def line_of(self, k: int) -> int:
        """The 1-based line of token *k*."""
        return int(np.searchsorted(self.nl, self.start[k])) + 1

    def lines_of(self, ks: np.ndarray) -> np.ndarray:
        """The 1-based lines of the tokens *ks*."""
        return np.searchsorted(self.nl, self.start[ks]) + 1

    def __len__(self) -> int:
        return int(self.start.size)

    def text(self, k: int) -> str:
        """Token *k* as text (bytes that are not UTF-8 are shown escaped)."""
        return self.data[self.start[k] : self.end[k]].decode("utf-8", "backslashreplace")

    def column(self, k: int) -> int:
        li = int(np.searchsorted(self.nl, self.start[k]))
        line_start = 0 if li == 0 else int(self.nl[li - 1]) + 1
        return int(self.start[k]) - line_start + 1

    def where(self, k: int) -> tuple[int, int]:
        """``(line, column)`` of token *k*."""
        return self.line_of(k), self.column(k)

    def line_tokens(self, j: int, at_most: int | None = None) -> list[tuple[str, int]]:
        """``[(token, column), …]`` of significant line *j* (small lines only), its
        first *at_most* tokens when given (a header read from a long line)."""
        a = int(self.first[j])
        n = int(self.count[j]) if at_most is None else min(int(self.count[j]), at_most)
        return [(self.text(k), self.column(k)) for k in range(a, a + n)]

    def bad_bytes(self, a: int, b: int, allowed: bytes) -> int | None:
        """The first token index in ``[a, b)`` holding a byte not in *allowed*."""
        if a >= b:
            return None
        lo, hi = int(self.start[a]), int(self.end[b - 1])
        lut = np.ones(256, dtype=bool)
        lut[np.frombuffer(allowed, dtype=np.uint8)] = False
        lut[:33] = False  # whitespace between the tokens
        bad = np.flatnonzero(lut[self.arr[lo:hi]])
        if not bad.size:
            return None
        pos = lo + int(bad[0])
        return int(np.searchsorted(self.start, pos, side="right")) - 1

    def ints(self, idx: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """``(values, ok)`` of the tokens *idx* read as ASCII integers of at most 15
        digits (``ok`` False where a token is not one)."""
        s = self.start[idx]
        e = self.end[idx]
        n = idx.size
        if not n:
            return np.zeros(0, dtype=np.int64), np.zeros(0, dtype=bool)
        sign = self.arr[s]
        signed = (sign == 43) | (sign == 45)
        ds = s + signed
        dl = e - ds
        ok = (dl >= 1) & (dl <= 15)
        # every digit byte of every token, vectorised
        total = int(dl[ok].sum()) if ok.any() else 0
        vals = np.zeros(n, dtype=np.int64)
        if total:
            which = np.flatnonzero(ok)
            rep = np.repeat(which, dl[which])
            offs = np.arange(total) - np.repeat(np.cumsum(dl[which]) - dl[which], dl[which])
            pos = ds[rep] + offs
            digit = self.arr[pos].astype(np.int64) - 48
            isdig = (digit >= 0) & (digit <= 9)
            badtok = np.zeros(n, dtype=bool)
            badtok[rep[~isdig]] = True
            ok &= ~badtok
            power = (dl[rep] - 1 - offs).astype(np.int64)
            contrib = np.where(isdig, digit, 0) * (10**power)
            # float sums are exact here: at most 15 digits < 2**53
            vals = np.bincount(rep, weights=contrib, minlength=n).astype(np.int64)
        vals = np.where(sign == 45, -vals, vals)
        return vals, ok

    def int_range(self, a: int, b: int) -> np.ndarray | None:
        """Tokens ``[a, b)`` as int64 when every one is an ASCII integer (else ``None``)."""
        if a >= b:
            return np.zeros(0, dtype=np.int64)
        if self.bad_bytes(a, b, b"0123456789+-") is not None:
            return None
        lo, hi = int(self.start[a]), int(self.end[b - 1])
        parts = self.data[lo:hi].split()
        if max(map(len, parts)) > 18:
            return None
        try:
            return np.array(parts).astype(np.int64)
        except ValueError:
            return None

    def floats(self, a: int, b: int) -> np.ndarray | None:
        """Tokens ``[a, b)`` as float64 (``None`` when one is not a number, or not
        finite without ``limits(allow_nonfinite=True)``)."""
        if a >= b:
            return np.zeros(0, dtype=np.float64)
        lo, hi = int(self.start[a]), int(self.end[b - 1])
        parts = self.data[lo:hi].split()
        if len(parts) != b - a:  # pragma: no cover - tokens are whitespace-separated
            return None
        try:
            out = np.array(parts, dtype=np.float64)
        except ValueError:
            return None
        return out if current().allow_nonfinite or bool(np.isfinite(out).all()) else None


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
    P = np.asarray(P, dtype=np.float64)
    if P.ndim == 2 and P.shape[1] == 2:
        P = np.column_stack([P, np.zeros(P.shape[0])])
    # repr: the shortest text that reads back to the same float (exact round trip)
    return [" ".join(map(repr, row)) for row in P.tolist()]


def face_lines(flat: np.ndarray, sizes: np.ndarray, base: int, lead: str | None) -> list[str]:
    """One text per face: its vertex numbers (+ *base*), after its size (OFF, *lead*
    ``None``) or after *lead* (OBJ ``"f"``)."""
    F = len(sizes)
    if not F:
        return []
    vals = (np.asarray(flat, dtype=np.int64) + base).tolist()
    if bool((sizes == sizes[0]).all()):
        k = int(sizes[0])
        head = str(k) if lead is None else lead
        return [
            head + " " + " ".join(map(str, vals[i : i + k])) for i in range(0, len(vals), k)
        ]
    out = []
    at = 0
    for k in sizes.tolist():
        head = str(k) if lead is None else lead
        out.append(head + " " + " ".join(map(str, vals[at : at + k])))
        at += k
    return out


def mesh_to_gmap(
    path: str,
    positions: np.ndarray,
    faces: list[list[int]] | tuple[np.ndarray, np.ndarray],
    vertex_lines: Any,
    face_lines: Any,
    *,
    orientable: bool,
    pos_sort: str,
    cell_numbers: list[int] | None = None,
) -> GMap:
    """Build the 2-G-map of a polygon mesh; mesh errors become FileFormatError with lines
    (OFF, OBJ), or, with *cell_numbers* (the file's 0-based cell number of each face, as
    meshio numbers them; *vertex_lines* and *face_lines* are then unused), with the
    file's cell numbers."""
    from ..build import from_faces

    if pos_sort not in ("point2D", "point3D", "auto"):
        raise EmbeddingError(f"pos_sort must be 'point2D', 'point3D' or 'auto', not {pos_sort!r}")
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
                    line=None if cell_numbers is not None else vertex_lines[v],
                )
        positions = positions[:, :2]
    try:
        if isinstance(faces, tuple):  # (flat vertex indices, face sizes)
            return from_faces(faces[0], positions, orientable=orientable, sizes=faces[1])
        return from_faces(faces, positions, orientable=orientable)
    except NotAGMapError as exc:
        det = dict(exc.violations[0].details) if exc.violations else {}
        msg = exc.message.removeprefix("not a manifold mesh: ")
        if cell_numbers is not None:  # no lines: the file's cells, numbered from 0
            fs = [int(f) for f in det["faces"]] if "faces" in det else []
            fs = fs or ([int(det["face"])] if "face" in det else [])
            if len(fs) == 1:
                msg += f" (face {fs[0]} is cell {cell_numbers[fs[0]]} of the file"
            elif fs:
                cs = ", ".join(str(cell_numbers[f]) for f in fs)
                msg += f" (faces {', '.join(map(str, fs))} are cells {cs} of the file"
            else:
                msg += " (vertices are the file's points"
            msg += "; points and cells numbered from 0)"
            raise FileFormatError(f"not a manifold mesh: {msg}", path=path) from None
        line = None
        if "face" in det:
            line = face_lines[int(det["face"])]
        elif "vertex" in det:
            line = vertex_lines[int(det["vertex"])]
        if "faces" in det:
            others = ", ".join(str(face_lines[f]) for f in det["faces"])
            msg += f" (faces on lines {others})"
        raise FileFormatError(f"not a manifold mesh: {msg}", path=path, line=line) from None


def gmap_to_mesh_flat(M: GMap, pos: str = "pos") -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """:func:`gmap_to_mesh` as ``(positions, every face's vertices one face after the
    other, face sizes)`` (what the writers use: no per-face arrays)."""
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
    flat = vnum[ds].astype(np.int64)
    if not ds.size:
        return P, flat, np.zeros(0, np.int64)
    sizes = np.diff(np.concatenate(([0], cut, [ds.size]))).astype(np.int64)
    return P, flat, sizes


def gmap_to_mesh(M: GMap, pos: str = "pos") -> tuple[np.ndarray, list[np.ndarray]]:
    """``(positions (V, c), faces)`` of a 2-G-map whose faces are closed polygons.

    Vertices are the ⟨1 2⟩-orbits (numbered by smallest dart), faces the ⟨0 1⟩-orbits;
    each face is listed along one of its two φ-cycles (φ = α1∘α0), the consistent
    orientation when the map is orientable.
    """
    P, flat, sizes = gmap_to_mesh_flat(M, pos)
    return P, (np.split(flat, np.cumsum(sizes)[:-1]) if sizes.size else [])
