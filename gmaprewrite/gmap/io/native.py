"""The native text format ``.gmap`` for any embedded n-G-map (partial maps included).

Grammar
-------
Line oriented; ``#`` starts a comment outside quotes; blank lines are ignored::

    file       := header embedding* darts values* ["end"]
    header     := "gmap" N                          dimension n ≥ 0
    embedding  := "embedding" NAME ":" ORBIT "->" SORT
                                                    e.g. embedding pos: <1 2> -> point2D
    darts      := "darts" COUNT ["named"]  NEWLINE  dartline{COUNT}
    dartline   := DART REF{n+1}                     αi(DART) for i = 0..n; "-" = no i-arc
    values     := "values" NAME NEWLINE valueline*  one section per embedding (optional)
    valueline  := DART+ ":" VALUE                   the listed darts carry VALUE
    DART, REF  := bare word (no blanks, '"', ':' or '#') | JSON "quoted string"

Without ``named`` the darts are numbered by their line (0, 1, …) and each dart line
must start with its number; with ``named`` the first token is the dart's name (a
string) and references are names.  ``VALUE`` is the rest of the line after the colon:
the ``repr`` of the value, read back by a safe evaluator (Python literals and the
registered value classes ``Point``, ``Vector``, ``Color``, ``Fraction``, ``Multiset``
…, see :func:`gmaprewrite.gmap.codecs.register_value_class`).  The writer emits one
value line per embedding orbit (the darts of the orbit that carry the value), orbits by
smallest dart; darts listed in no value line are ⊥ for that embedding.

Reading errors raise :class:`~gmaprewrite.errors.FileFormatError` with line and column.
Plain lines (no quote, no comment: what the writer emits for unnamed maps and bare
names) take a fast path — dart lines read as words into one list, each distinct value
text parsed and checked once, each distinct value written once — that declines on
anything unusual, and the literal path (every token with its column) then raises the
error; both give the same map or the same error on every file (property-tested).
About 1.7 µs per dart line and 5 µs per line with two embeddings, 3–4.5× faster than
tokenising every line.
With ``check=True`` (default) the result must also be a valid embedded n-G-map (Def 4,
Def 5, embeddings total); pass ``check=False`` for partial graphs such as rule sides.

Examples
--------
>>> import io
>>> from gmaprewrite.gmap.build import polygon
>>> buf = io.StringIO(); write_gmap(polygon(3), buf)
>>> print(buf.getvalue().splitlines()[2:5])
['gmap 2', 'embedding pos: <1 2> -> point2D', 'darts 6']
>>> M = read_gmap(io.StringIO(buf.getvalue()))
>>> M == polygon(3)
True
>>> read_gmap(io.StringIO("gmap 1\\ndarts 2\\n0 1 0\\n1 0 7\\n"))
Traceback (most recent call last):
...
gmaprewrite.errors.FileFormatError: <stream>:4:5: α1 of dart 1 refers to '7', which is not a dart
"""

from __future__ import annotations

import contextlib
import json
import re
from collections.abc import Hashable
from typing import Any

import numpy as np

from ...errors import EmbeddingError, FileFormatError
from ...limits import clip, natural, refuse_long_lines
from ...limits import current as current_limits
from ..codecs import sort_problem, text_to_value, value_to_text
from ..orbit_type import Embedding
from ..store import GMap
from ._common import PathLike, read_text, write_text

__all__ = ["read_gmap", "write_gmap"]

_LEX = re.compile(r'\s+|"(?:[^"\\]|\\.)*"|:|#.*|[^\s":#]+')
_BARE = re.compile(r'[^\s":#]+\Z')


def _tokens(line: str, path: str, ln: int) -> list[tuple[str, int, bool]]:
    """``(text, column, quoted)`` tokens; stops at a comment."""
    out = []
    pos = 0
    while pos < len(line):
        m = _LEX.match(line, pos)
        if m is None:
            raise FileFormatError("unterminated quoted string", path=path, line=ln, column=pos + 1)
        tok = m.group(0)
        if tok.startswith("#"):
            break
        if not tok.isspace():
            if tok.startswith('"'):
                try:
                    out.append((json.loads(tok), pos + 1, True))
                except json.JSONDecodeError as exc:
                    raise FileFormatError(
                        f"bad quoted string ({exc.msg})", path=path, line=ln, column=pos + 1
                    ) from None
            else:
                out.append((tok, pos + 1, False))
        pos = m.end()
    return out


def _plain(raw: str) -> bool:
    """Whether *raw* has no quote and no comment: its tokens are then its words and
    colons (``raw.split()`` when it has no colon: what :func:`_tokens` gives, without
    the columns), and it is significant when it is not blank."""
    return '"' not in raw and "#" not in raw


class _Items:
    """The significant lines of a text as ``(line number, raw line, tokens)``,
    tokenised on demand (private): the reader asks for line *k* when it needs it, so a
    file whose 6th line is wrong is refused after 6 lines, however long it is.  A plain
    line (:func:`_plain`: most dart lines) is only known significant at first; its
    ``(text, column, quoted)`` tokens are made when asked for (:meth:`tokens`), which
    the fast paths of :func:`read_gmap` do only to report an error at its column."""

    def __init__(self, raw_lines: list[str], path: str) -> None:
        self.raw = raw_lines
        self.path = path
        self.lines: list[int] = []  # line number (1-based) of each significant line
        self.toks: list[list[tuple[str, int, bool]] | None] = []  # None: plain, not yet
        self.next = 0  # the next raw line to look at

    def has(self, k: int) -> bool:
        """Whether there is a significant line *k* (looking up to it)."""
        raw_lines, lines, toks = self.raw, self.lines, self.toks
        while len(lines) <= k and self.next < len(raw_lines):
            raw = raw_lines[self.next]
            self.next += 1
            if not raw or raw.isspace():
                continue
            if _plain(raw):
                lines.append(self.next)
                toks.append(None)
                continue
            t = _tokens(raw, self.path, self.next)
            if t:
                lines.append(self.next)
                toks.append(t)
        return k < len(lines)

    def tokens(self, k: int) -> list[tuple[str, int, bool]]:
        """The tokens of significant line *k* (known to exist)."""
        t = self.toks[k]
        if t is None:
            ln = self.lines[k]
            t = self.toks[k] = _tokens(self.raw[ln - 1], self.path, ln)
        return t

    def __getitem__(self, k: int) -> tuple[int, str, list[tuple[str, int, bool]]]:
        if not self.has(k):  # pragma: no cover - callers ask has() first
            raise IndexError(k)
        ln = self.lines[k]
        return ln, self.raw[ln - 1], self.tokens(k)

    def __len__(self) -> int:
        """The number of significant lines (looking at them all)."""
        self.has(len(self.raw))
        return len(self.lines)


def _fast_darts(
    items: _Items, first: int, count: int, n: int, named: bool
) -> tuple[dict[Any, int], list[int]] | None:
    """The fast path of the dart lines (significant lines *first* …): the name → dart
    index and the α references dart by dart (``-1`` for none), or ``None`` as soon as
    anything is unusual — a quote or a comment on a dart line, a wrong name, a name
    twice, a wrong count of references, an unknown reference — and the literal path
    then reads the lines again and says where.  A plain line's tokens are its words
    (:func:`_plain`; a word with a colon is no dart's name, so it declines too).  No
    list per line is kept: the cyclic garbage collector would walk them all, again
    and again, as the file grows (it took half the time)."""
    raw_of, lines, toks = items.raw, items.lines, items.toks
    last = first + count
    if any(toks[j] is not None for j in range(first, last)):
        return None
    if named:
        index: dict[Any, int] = {}
        for j in range(first, last):
            name = raw_of[lines[j] - 1].split(None, 1)[0]
            if ":" in name or name in index:
                return None
            index[name] = j - first
    else:
        index = {str(d): d for d in range(count)}
    lookup = {**index, "-": -1}  # an unquoted '-' is no i-arc (a dart named "-" is quoted)
    get = lookup.__getitem__
    width = n + 2
    flat: list[int] = []
    names = list(index) if named else None
    for d in range(count):
        w = raw_of[lines[first + d] - 1].split()
        if len(w) != width or w[0] != (names[d] if names is not None else str(d)):
            return None
        try:
            flat += map(get, w[1:])
        except KeyError:
            return None
    return index, flat


def _dart_row(
    items: _Items, k: int, d: int, n: int, index: dict[Any, int], err: Any
) -> list[int]:
    """The α references of dart *d* (significant line *k*), ``-1`` for none, from its
    tokens (the literal path: every error located at its column)."""
    ln, _raw, toks = items[k]
    if len(toks) != n + 2:
        raise err(
            f"dart {clip(toks[0][0])!r}: expected {n + 1} α references, found {len(toks) - 1}",
            ln,
            toks[-1][1],
        )
    row = [-1] * (n + 1)
    for i, (ref, col, quoted) in enumerate(toks[1:]):
        if ref == "-" and not quoted:
            continue
        e = index.get(ref)
        if e is None:
            raise err(
                f"α{i} of dart {clip(toks[0][0])} refers to {clip(ref)!r}, which is not a dart",
                ln,
                col,
            )
        row[i] = e
    return row


_MISSING = object()


def _checked_value(text: str, sort: str) -> Any:
    """The value *text* reads as when it is a value of *sort*, else ``_MISSING`` (the
    literal path then says why, at its column)."""
    try:
        value = text_to_value(text)
    except ValueError:
        return _MISSING
    return _MISSING if sort_problem(sort, value) else value


def _width(sort: str) -> int:
    """Float components per dart of an embedding of *sort* (for the memory estimate)."""
    return {"real": 1, "point2D": 2, "vector2D": 2, "point3D": 3, "vector3D": 3, "color": 3}.get(
        sort, 1
    )


def _dart_token(name: Hashable) -> str:
    s = str(name)
    if _BARE.match(s) and s != "-":
        return s
    return json.dumps(s, ensure_ascii=False)


def _dart_names(C: GMap, N: int) -> list[str]:
    """Distinct texts for the darts of a compacted named map (see :func:`write_gmap`)."""
    given = [C.name(d) for d in range(N)]
    taken = {str(x) for x in given if x is not None}
    out: list[str] = []
    seen: set[str] = set()
    for d, x in enumerate(given):
        t = str(x) if x is not None else str(d)
        if t in seen or (x is None and t in taken):
            k = d
            t = f"#{k}"
            while t in seen or t in taken:
                k += N
                t = f"#{k}"
        seen.add(t)
        out.append(t)
    return out


def write_gmap(M: GMap, dest: PathLike | Any) -> None:
    """Write *M* in the native format (see module).

    Darts are written in index order.  A map with names is written ``named``: string
    names as they are, other names (ints, tuples) as their text, and darts without a name
    (e.g. created by a rule) as their index, ``"#k"`` when that text is already taken —
    so a partly named map keeps every name it has.  A map without names is numbered
    0, 1, ….

    Examples
    --------
    >>> import io
    >>> from gmaprewrite.examples.objects import COL, POS, two_faces
    >>> from gmaprewrite.gmap.store import GMap
    >>> buf = io.StringIO()
    >>> write_gmap(GMap.from_graph(two_faces(), 2, [POS, COL]), buf)
    >>> buf.getvalue().splitlines()[2:7]
    ['gmap 2', 'embedding pos: <1 2> -> point2D', 'embedding col: <0 1> -> color', 'darts 14 named', 'a c b a']
    """
    C, _ = M.compacted()
    N = len(C)
    named = M.named
    tok = [_dart_token(t) for t in _dart_names(C, N)] if named else [str(d) for d in range(N)]
    out = ["# gmaprewrite native G-map (see gmaprewrite.gmap.io.native)", "", f"gmap {C.n}"]
    for e in C.embeddings:
        out.append(f"embedding {e.name}: {e.orbit.ascii()} -> {e.sort}")
    out.append(f"darts {N}" + (" named" if named else ""))
    A = C._alpha[:, :N].T.tolist()
    for d in range(N):
        out.append(" ".join([tok[d], *("-" if e < 0 else tok[e] for e in A[d])]))
    for e in C.embeddings:
        out.append(f"values {e.name}")
        col = C._col(e.name)
        darts, starts = C.orbit_groups(e.orbit)
        mask = col.mask
        for k in range(len(starts) - 1):
            ds = darts[starts[k] : starts[k + 1]]
            ds = ds[mask[ds]]
            if ds.size == 0:
                continue
            by_value: dict[Any, list[int]] = {}
            texts: dict[Any, str] = {}
            for d in ds.tolist():
                v = col.get(d)
                key = (type(v).__name__, repr(v))
                by_value.setdefault(key, []).append(d)
                if key not in texts:
                    texts[key] = value_to_text(v)
            for key, members in by_value.items():
                out.append(" ".join(tok[d] for d in members) + " : " + texts[key])
    out.append("end")
    write_text(dest, "\n".join(out) + "\n")


def read_gmap(source: PathLike | Any, *, check: bool = True) -> GMap:
    """Read a native ``.gmap`` file (path or text stream); see the module for the grammar.

    Examples
    --------
    >>> import io
    >>> text = '''gmap 1
    ... embedding v: <> -> real
    ... darts 2 named
    ... a b a
    ... b a b
    ... values v
    ... a : 1
    ... b : 2
    ... end'''
    >>> M = read_gmap(io.StringIO(text))
    >>> M.cell_counts(), M.name(M.alpha(M.dart("a"), 0)), M.label(M.dart("b"), "v")
    ((2, 1), 'b', 2)
    """
    return _read_gmap(source, check=check, fast=True)


def _read_gmap(source: PathLike | Any, *, check: bool, fast: bool) -> GMap:
    """:func:`read_gmap`; ``fast=False`` reads every line literally, token by token
    with its column (the reference the fast paths are tested against: the same map or
    the same error on every file, ``tests/gmap/test_io_native_fast.py``)."""
    text, path = read_text(source)
    refuse_long_lines(text, path)
    raw_lines = text.splitlines()
    items = _Items(raw_lines, path)  # tokenised on demand: an error is found where it is
    k = 0

    def err(msg: str, ln: int, col: int | None = None) -> FileFormatError:
        return FileFormatError(msg, path=path, line=ln, column=col)

    if not items.has(0):
        raise err("empty file: expected 'gmap N'", 1)
    ln, raw, toks = items[0]
    if toks[0][0] != "gmap" or len(toks) != 2 or natural(toks[1][0]) is None:
        raise err("expected the header 'gmap N' (N the dimension)", ln, toks[0][1])
    n = int(toks[1][0])
    lim = current_limits()
    problem = lim.dimension_problem(n)
    if problem:
        raise err(problem, ln, toks[1][1])
    k = 1
    embs: list[Embedding] = []
    while items.has(k) and items[k][2][0][0] == "embedding":
        ln, raw, toks = items[k]
        body = raw[raw.index("embedding") + len("embedding") :]
        try:
            e = Embedding.parse(body.split("#", 1)[0])
        except EmbeddingError as exc:
            raise err(exc.message, ln, toks[0][1]) from None
        if any(i > n for i in e.orbit):
            raise err(f"embedding {e.name} uses a dimension above {n}", ln, toks[1][1])
        if any(x.name == e.name for x in embs):
            raise err(f"embedding {e.name!r} is declared twice", ln, toks[1][1])
        embs.append(e)
        k += 1
    if not items.has(k):
        raise err("expected 'darts COUNT [named]'", len(raw_lines) + 1)
    ln, raw, toks = items[k]
    if (
        toks[0][0] != "darts"
        or len(toks) not in (2, 3)
        or natural(toks[1][0]) is None
        or (len(toks) == 3 and toks[2][0] != "named")
    ):
        raise err("expected 'darts COUNT [named]'", ln, toks[0][1])
    count = int(toks[1][0])
    named = len(toks) == 3
    k += 1
    if count > len(raw_lines) - ln:  # before tokenising anything more
        raise err(
            f"expected {count} dart lines after 'darts {count}', the file has "
            f"{len(raw_lines) - ln} more lines",
            ln,
            toks[1][1],
        )
    if count and not items.has(k + count - 1):
        raise err(
            f"expected {count} dart lines after 'darts {count}', the file has {len(items) - k}",
            ln,
            toks[1][1],
        )
    problem = lim.darts_problem(count, n, sum(_width(e.sort) for e in embs))
    if problem:
        raise err(problem, ln, toks[1][1])
    first = k
    k += count
    raw_of = items.raw
    lines = items.lines
    quick = _fast_darts(items, first, count, n, named) if fast else None
    if quick is not None:
        index, flat = quick
    else:  # the literal path: every error located at its line and column
        index = {}
        for d in range(count):
            ln, _raw, toks = items[first + d]
            name, col, _q = toks[0]
            if not named and name != str(d):
                raise err(
                    f"dart line {d} must start with its number {d}, not {clip(name)!r}", ln, col
                )
            if name in index:
                raise err(f"dart {clip(name)!r} is defined twice", ln, col)
            index[name] = d
        flat = [e for d in range(count) for e in _dart_row(items, first + d, d, n, index, err)]
    M = GMap(n, count, embeddings=embs)
    A = np.array(flat, dtype=np.int32).reshape(count, n + 1).T
    M._alpha[:, :count] = A
    if named:
        for name, d in index.items():
            M.set_name(d, name)
    M._touch()
    declared = {e.name for e in embs}
    done: set[str] = set()
    current: str | None = None
    parsed: dict[tuple[str, str], Any] = {}  # (sort, text) → a value read and checked
    # the fast path's writes, one per distinct value (a colour on every face is encoded
    # once, not once per line); written before any other line is looked at, and before
    # a dart is given a second value, so the result is that of the lines in order
    pending: dict[int, tuple[Any, list[int]]] = {}
    pending_darts: set[int] = set()

    def flush() -> None:
        if pending:
            col = M._col(current)
            for value, ds in pending.values():
                col.set(np.array(ds, dtype=np.int64), value)
            pending.clear()
            pending_darts.clear()

    while items.has(k):
        if fast and current is not None and items.toks[k] is None:
            # fast path: a plain value line 'DART … : VALUE'; anything unusual goes to
            # the literal path below, which raises the located error
            raw = raw_of[lines[k] - 1]
            before, colon, vtext = raw.partition(":")
            if colon:
                try:
                    ds = [index[t] for t in before.split()]
                except KeyError:
                    ds = []
                sort = M._col(current).emb.sort
                value = parsed.get((sort, vtext), _MISSING)
                if value is _MISSING and ds:
                    value = _checked_value(vtext, sort)
                    if value is not _MISSING:
                        with contextlib.suppress(TypeError):  # unhashable: not kept
                            parsed[(sort, vtext)] = value
                if ds and value is not _MISSING:
                    if not pending_darts.isdisjoint(ds):
                        flush()
                    pending_darts.update(ds)
                    pending.setdefault(id(value), (value, []))[1].extend(ds)
                    k += 1
                    continue
        flush()
        ln, raw, toks = items[k]
        k += 1
        head = toks[0]
        if head[0] == "end" and not head[2] and len(toks) == 1:
            if items.has(k):
                raise err("content after 'end'", items[k][0], items[k][2][0][1])
            break
        if head[0] == "values" and not head[2] and len(toks) == 2:
            name = toks[1][0]
            if name not in declared:
                raise err(f"values for undeclared embedding {clip(name)!r}", ln, toks[1][1])
            if name in done:
                raise err(f"a second values section for {clip(name)!r}", ln, toks[1][1])
            done.add(name)
            current = name
            continue
        if current is None:
            raise err(f"unexpected {clip(head[0])!r}: expected 'values NAME' or 'end'", ln, head[1])
        sep = next((t for t in toks if t[0] == ":" and not t[2]), None)
        if sep is None:
            raise err("a value line is 'DART … : VALUE'", ln, head[1])
        ds = []
        for t, col, _q in toks:
            if t == ":" and not _q:
                break
            d = index.get(t)
            if d is None:
                raise err(f"{clip(t)!r} is not a dart", ln, col)
            ds.append(d)
        vcol = sep[1] + 1
        vtext = raw[sep[1] :]
        try:
            value = text_to_value(vtext)
        except ValueError as exc:
            raise err(str(exc), ln, vcol) from None
        if not ds:
            raise err("a value line needs at least one dart before ':'", ln, sep[1])
        vcol_of = M._col(current)
        problem = sort_problem(vcol_of.emb.sort, value)
        if problem:
            raise err(f"a {current} value must be a {vcol_of.emb.sort}: {problem}", ln, vcol)
        vcol_of.set(np.array(ds, dtype=np.int64), value)
    flush()
    if check:
        problems = M.validate()
        if problems:
            raise FileFormatError(
                f"the file describes no valid embedded {n}-G-map ({len(problems)} violations); "
                "pass check=False to read partial maps",
                path=path,
                violations=problems[:20],
            )
    return M
