"""Jerboa's ``.jba`` text format ("Jerboa JBA Generic Format", version 1).

Layout, as observed in ``.jba`` files saved by Jerboa modelers (public examples of
the LIAS jerboa-rebuild project; the project notes describe it as "header with
dimension and embeddings, one line per dart ``id α0 … αn``, then embedding values
with their dart lists")::

    Jerboa JBA Generic Format
    version 1
    name <modeler class>
    dimension <n>
    nbebd <k>
    ebdid <id> <name> <orbit> <type>          k lines; orbit like <a1, a2, a3> or <>
    <nbdarts> <m>                             m: see "not confirmed" below
    <id> <α0> … <αn>                          nbdarts lines
    <name> <count>                            for each embedding:
    <dart> <dart> …                           count pairs of lines: the darts …
    <value>                                   … and their value, as text

Values seen: ``Point3``/``Vec3``/``Normal3`` as ``x y z`` floats, ``Color3`` and
``java.awt.Color`` as ``r g b a`` floats in [0, 1], ``java.lang.Boolean`` as
``true``/``false``.  Mapping to this library's sorts on reading: a type ending in
``Point3`` or ``Vec3`` → ``point3D`` (:class:`~gmaprewrite.data.paper.Point`),
``Normal3``/``Vector3`` → ``vector3D``, ``Color3``/``Color`` → ``color`` (alpha
dropped), ``Boolean`` → ``bool``; a type ``gmaprewrite.<sort>`` (what this writer uses
for other sorts) → ``<sort>`` with the value read by
:func:`~gmaprewrite.gmap.codecs.text_to_value` (or as numbers for numeric sorts); any
other type is kept as the sort name and its value lines as raw strings, so foreign
files survive a read/write round trip.  Writing maps ``point3D`` → ``…ebds.Point3``,
``color`` → ``…ebds.Color3`` (alpha 1.0), ``bool`` → ``java.lang.Boolean``.  Numbers
are written exactly (ints as ints, Fractions as ``p/q``, floats by ``repr``); Jerboa
reads floats, so prefer float coordinates for files meant for Jerboa.

Not confirmed (no format specification was available, only saved files):

- the meaning of the second number after the dart count (seen: ``48 2097151``,
  ``32 127``, ``130 255``); it is ignored on reading and written as the smallest
  2^k − 1 ≥ the dart count;
- whether Jerboa reads files of dimension other than 3 (every file seen has
  ``dimension 3`` and four α columns; the layout is written for any n here);
- whether dart ids must be 0 … N−1 in order (they always were; any distinct ints are
  accepted on reading, and the writer numbers darts 0 … N−1);
- the exact text of value types other than the ones listed above, and whether Jerboa
  requires every embedding orbit to be listed (this writer lists every labelled orbit;
  a partial embedding lists only its labelled darts).

Jerboa maps are total: writing a partial map (a dart without an αi) raises.

Examples
--------
>>> import io
>>> from gmaprewrite.gmap.build import cube
>>> buf = io.StringIO(); write_jba(cube(), buf)
>>> print("\\n".join(buf.getvalue().splitlines()[:8]))
Jerboa JBA Generic Format
version 1
name gmaprewrite
dimension 3
nbebd 1
ebdid 0 pos <a1, a2, a3> up.xlim.ig.jerboa.demo.ebds.Point3
48 63
0 1 7 39 0
>>> from gmaprewrite.gmap.store import is_isomorphic
>>> is_isomorphic(read_jba(io.StringIO(buf.getvalue())), cube())
True
"""

from __future__ import annotations

import re
from fractions import Fraction
from typing import Any

import numpy as np

from ...errors import DataError, FileFormatError, NotAGMapError
from ...limits import clip, current, exact_number, finite_float, natural, refuse_long_lines
from ..codecs import sort_problem, text_to_value, value_to_text
from ..orbit_type import Embedding, OrbitType
from ..store import GMap
from ._common import (
    PathLike,
    coords_of,
    format_number,
    read_text,
    write_text,
)

__all__ = ["read_jba", "write_jba"]

MAGIC = "Jerboa JBA Generic Format"
_INT_RE = re.compile(r"[+-]?[0-9]+\Z")
_ORBIT = re.compile(r"<\s*((?:a[0-9]{1,6}\s*,\s*)*a[0-9]{1,6})?\s*>")

_WRITE_TYPES = {
    "point3D": "up.xlim.ig.jerboa.demo.ebds.Point3",
    "color": "up.xlim.ig.jerboa.demo.ebds.Color3",
    "bool": "java.lang.Boolean",
}


def _sort_of(jtype: str) -> str:
    last = jtype.rsplit(".", 1)[-1]
    if jtype.startswith("gmaprewrite."):
        return jtype[len("gmaprewrite.") :]
    if last in ("Point3", "Vec3"):
        return "point3D"
    if last in ("Normal3", "Vector3"):
        return "vector3D"
    if last in ("Color3", "Color"):
        return "color"
    if last == "Boolean":
        return "bool"
    return jtype


def _type_of(sort: str) -> str:
    if sort in _WRITE_TYPES:
        return _WRITE_TYPES[sort]
    if "." in sort:
        return sort  # a foreign Java type read earlier
    return f"gmaprewrite.{sort}"


def _parse_value(sort: str, foreign: bool, text: str) -> Any:
    from ...data import paper

    if foreign:
        return text
    if sort == "bool":
        t = text.strip()
        if t not in ("true", "false"):
            raise ValueError(f"a Boolean is 'true' or 'false', not {t!r}")
        return t == "true"
    nums_sorts = {
        "point2D": (paper.Point, 2),
        "point3D": (paper.Point, 3),
        "vector2D": (paper.Vector, 2),
        "vector3D": (paper.Vector, 3),
    }
    if sort in nums_sorts:
        cls, k = nums_sorts[sort]
        nums = [_number(t) for t in text.split()]
        if len(nums) != k:
            raise ValueError(f"a {sort} has {k} numbers, found {len(nums)}")
        return cls(*nums)
    if sort == "color":
        nums = [_number(t) for t in text.split()]
        if len(nums) not in (3, 4):
            raise ValueError(f"a colour is 'r g b [a]', found {len(nums)} numbers")
        return paper.Color(*nums[:3])
    if sort == "real":
        return _number(text.strip())
    return text_to_value(text)


def _number(tok: str) -> int | float | Fraction:
    """A number of a value line: an int or ``p/q`` exactly, else a finite float (ASCII
    only, within :mod:`gmaprewrite.limits`)."""
    if "/" in tok or _INT_RE.match(tok):
        return exact_number(tok)
    return finite_float(tok)


def _int(tok: str) -> int | None:
    """An ASCII integer of a dart line (``None`` otherwise)."""
    neg = tok.startswith("-")
    v = natural(tok[1:] if neg else tok)
    return None if v is None else (-v if neg else v)


def _format_value(sort: str, foreign: bool, v: Any) -> str:
    if foreign:
        return str(v)
    if sort == "bool":
        return "true" if v else "false"
    if sort in ("point2D", "point3D", "vector2D", "vector3D"):
        return " ".join(format_number(x) for x in coords_of(v))
    if sort == "color":
        return " ".join(format_number(x) for x in (v.r, v.g, v.b)) + " 1.0"
    if sort == "real":
        return format_number(v)
    return value_to_text(v)


def read_jba(source: PathLike | Any, *, check: bool = True) -> GMap:
    """Read a Jerboa ``.jba`` file (path or text stream) into a :class:`GMap`.

    Raises :class:`FileFormatError` with line (and column) on malformed input; with
    *check*, also when the result is not a valid n-G-map (embeddings may be partial:
    Jerboa files often leave an embedding empty).

    Examples
    --------
    >>> import io
    >>> from gmaprewrite.gmap.build import grid_quads
    >>> buf = io.StringIO()
    >>> write_jba(grid_quads(2, 1), buf)
    >>> M = read_jba(io.StringIO(buf.getvalue()))
    >>> M.cell_counts(), M.storage(), M.is_isomorphic(grid_quads(2, 1))
    ((6, 7, 2), {'pos': 'point2D/float'}, True)
    """
    text, path = read_text(source)
    refuse_long_lines(text, path)
    raw = text.splitlines()
    pos = 0

    def err(msg: str, ln: int, col: int | None = None) -> FileFormatError:
        return FileFormatError(msg, path=path, line=ln, column=col)

    def nxt(what: str) -> tuple[int, str]:
        nonlocal pos
        while pos < len(raw) and not raw[pos].strip():
            pos += 1
        if pos >= len(raw):
            raise err(f"the file ends before {what}", len(raw) + 1)
        pos += 1
        return pos, raw[pos - 1].rstrip("\n")

    def keyed(key: str) -> tuple[int, list[str]]:
        ln, line = nxt(f"the '{key}' line")
        toks = line.split()
        if not toks or toks[0] != key:
            raise err(f"expected '{key} …', found {line.strip()[:40]!r}", ln, 1)
        return ln, toks

    ln, line = nxt("the magic line")
    if line.strip() != MAGIC:
        raise err(f"not a .jba file: the first line must be {MAGIC!r}", ln, 1)
    ln, toks = keyed("version")
    if toks[1:] != ["1"]:
        raise err(f"unsupported version {' '.join(toks[1:])!r} (only version 1 is known)", ln, 9)
    keyed("name")
    ln, toks = keyed("dimension")
    if len(toks) != 2 or natural(toks[1]) is None:
        raise err("expected 'dimension N'", ln, 11)
    n = int(toks[1])
    lim = current()
    problem = lim.dimension_problem(n)
    if problem:
        raise err(problem, ln, 11)
    ln, toks = keyed("nbebd")
    if len(toks) != 2 or natural(toks[1]) is None:
        raise err("expected 'nbebd K'", ln, 7)
    k = int(toks[1])
    if k > len(raw) - pos:
        raise err(f"'nbebd {k}' declares more embeddings than the file has lines", ln, 7)
    embs: list[Embedding] = []
    foreign: dict[str, bool] = {}
    for _ in range(k):
        ln, line = nxt("an 'ebdid' line")
        m = re.match(r"\s*ebdid\s+([0-9]{1,9})\s+(\S+)\s+(<[^>]*>)\s+(\S+)\s*$", line)
        if not m:
            raise err("expected 'ebdid ID NAME <a…> TYPE'", ln, 1)
        om = _ORBIT.fullmatch(m.group(3))
        if not om:
            raise err(f"cannot read the orbit {m.group(3)!r}", ln, m.start(3) + 1)
        dims = [int(x) for x in re.findall(r"a([0-9]{1,6})(?![0-9])", m.group(3))]
        if any(i > n for i in dims):
            raise err(f"orbit {m.group(3)} uses a dimension above {n}", ln, m.start(3) + 1)
        sort = _sort_of(m.group(4))
        name = m.group(2)
        if not name.isidentifier():
            raise err(f"embedding name {clip(name)!r} is not an identifier", ln, m.start(2) + 1)
        embs.append(Embedding(name, OrbitType(dims), sort))
        foreign[name] = "." in sort
    ln, line = nxt("the dart count line")
    toks = line.split()
    if len(toks) not in (1, 2) or not all(natural(t) is not None for t in toks):
        raise err("expected 'NBDARTS M'", ln, 1)
    N = int(toks[0])
    if len(raw) - pos < N:
        raise err(f"{N} darts declared, but the file has only {len(raw) - pos} more lines", ln, 1)
    problem = lim.darts_problem(N, n, 3 * len(embs))
    if problem:
        raise err(problem, ln, 1)
    M = GMap(n, N)
    for e in embs:
        M.add_embedding(e, storage="object" if foreign[e.name] else "auto")
    ids: dict[int, int] = {}
    rows: list[list[int]] = []
    lines_of: list[int] = []
    for d in range(N):
        ln, line = nxt(f"dart line {d + 1} of {N}")
        toks = line.split()
        if len(toks) != n + 2:
            raise err(
                f"a dart line is 'ID α0 … α{n}' ({n + 2} integers), found {len(toks)} values", ln, 1
            )
        vals = [_int(t) for t in toks]
        if None in vals:
            bad = toks[vals.index(None)]
            raise err(f"{clip(bad)!r} is not an integer", ln, line.index(bad) + 1)
        if vals[0] in ids:
            raise err(f"dart id {vals[0]} is given twice", ln, 1)
        ids[vals[0]] = d
        rows.append(vals[1:])
        lines_of.append(ln)
    A = np.empty((n + 1, N), dtype=np.int32)
    for d, r in enumerate(rows):
        for i, t in enumerate(r):
            e = ids.get(t)
            if e is None:
                raise err(
                    f"α{i} of dart {list(ids)[d]} is {t}, which is not a dart id", lines_of[d]
                )
            A[i, d] = e
    if N:
        M._alpha[:, :N] = A
    M._touch()
    by_name = {e.name: e for e in embs}
    seen: set[str] = set()
    while True:
        while pos < len(raw) and not raw[pos].strip():
            pos += 1
        if pos >= len(raw):
            break
        ln, line = nxt("an embedding section")
        toks = line.split()
        if len(toks) != 2 or toks[0] not in by_name or natural(toks[1]) is None:
            raise err(
                f"expected 'EMBEDDING COUNT' for a declared embedding, found {line.strip()[:40]!r}",
                ln,
                1,
            )
        name = toks[0]
        if name in seen:
            raise err(f"a second section for embedding {name!r}", ln, 1)
        seen.add(name)
        e = by_name[name]
        col = M._col(name)
        count = int(toks[1])
        if 2 * count > len(raw) - pos:
            raise err(f"{count} {name} values declared, but the file has fewer lines", ln, 1)
        for _ in range(count):
            ln, dline = nxt(f"the darts of a {name} value")
            dtoks = dline.split()
            dids = [ids.get(_int(t)) for t in dtoks]  # type: ignore[arg-type]
            if None in dids:
                bad = dtoks[dids.index(None)]
                raise err(f"{clip(bad)!r} is not a dart id", ln, dline.index(bad) + 1)
            ds = [d for d in dids if d is not None]
            if not ds:
                raise err(f"empty dart list for a {name} value", ln, 1)
            vln, vline = nxt(f"a {name} value")
            try:
                value = _parse_value(e.sort, foreign[name], vline.strip())
            except (ValueError, ArithmeticError, TypeError, DataError) as exc:
                raise err(f"cannot read the {name} value: {clip(str(exc))}", vln, 1) from None
            problem = None if foreign[name] else sort_problem(e.sort, value)
            if problem:
                raise err(f"a {name} value must be a {e.sort}: {problem}", vln, 1)
            col.set(np.array(ds, dtype=np.int64), value)
    if check:
        problems = M.validate(total=False)
        if problems:
            raise FileFormatError(
                f"the file describes no valid {n}-G-map ({len(problems)} violations)",
                path=path,
                violations=problems[:20],
            )
    return M


def write_jba(M: GMap, dest: PathLike | Any, *, modeler: str = "gmaprewrite") -> None:
    """Write *M* as a ``.jba`` file (see module); darts are numbered 0 … N−1.

    Examples
    --------
    >>> import io
    >>> from gmaprewrite.gmap.build import polygon
    >>> buf = io.StringIO()
    >>> write_jba(polygon(1), buf)
    >>> buf.getvalue().splitlines()[3:6]
    ['dimension 2', 'nbebd 1', 'ebdid 0 pos <a1, a2> gmaprewrite.point2D']
    """
    C, _ = M.compacted()
    N = len(C)
    if N and bool((C._alpha[:, :N] < 0).any()):
        raise NotAGMapError("a .jba map is total: some dart has no αi (a partial map)")
    out = [MAGIC, "version 1", f"name {modeler}", f"dimension {C.n}", f"nbebd {len(C.embeddings)}"]
    for k, e in enumerate(C.embeddings):
        orbit = "<" + ", ".join(f"a{i}" for i in e.orbit) + ">"
        out.append(f"ebdid {k} {e.name} {orbit} {_type_of(e.sort)}")
    out.append(f"{N} {(1 << max(N, 1).bit_length()) - 1}")
    for d, row in enumerate(C._alpha[:, :N].T.tolist()):
        out.append(" ".join(map(str, [d, *row])))
    for e in C.embeddings:
        col = C._col(e.name)
        fr = "." in e.sort
        darts, starts = C.orbit_groups(e.orbit)
        entries: list[tuple[list[int], str]] = []
        for k in range(len(starts) - 1):
            ds = darts[starts[k] : starts[k + 1]]
            ds = ds[col.mask[ds]]
            groups: dict[str, list[int]] = {}
            for d in ds.tolist():
                groups.setdefault(_format_value(e.sort, fr, col.get(d)), []).append(d)
            entries.extend((g, t) for t, g in groups.items())
        out.append(f"{e.name} {len(entries)}")
        for g, t in entries:
            out.append(" ".join(map(str, g)) + " ")
            out.append(t)
    write_text(dest, "\n".join(out) + "\n")
