"""Resource limits for untrusted input, and the strict readers of numbers and text.

Every file reader (``.gmap``, ``.jba``, ``.rules``, ``.orules``, the value texts) checks
what a file *declares* against these limits **before** it allocates or computes, so a
file of a few bytes can neither hang the tool nor exhaust the memory:

=================== ======== ================================================================
limit               default  what it bounds
=================== ======== ================================================================
max_dimension       32       the dimension n of a map (``gmap N``, ``dimension N``) or a rule
max_nesting         100      the depth of a term (brackets, unary minus, operator chains,
                             ``.αi`` steps) and of a value text
max_digits          1000     the digits of one number literal (ints, Fractions, decimals)
max_exponent        1000     the exponent of a decimal literal read exactly (``1e50``)
max_value_chars     100000   the characters of one value text (``.gmap`` values, params)
max_rule_size       1000     node names written in the sides of one rule (a rule is a
                             small pattern; its checks grow with its size)
max_line_chars      100000   the characters of one line of a ``.rules`` / ``.orules`` /
                             ``.gmap`` / ``.jba`` / ``.obj`` / ``.off`` file
max_file_bytes      256 MB   the bytes of one input file, checked before it is read or
                             tokenised (a regular file's size; a pipe, a device or a
                             stream is read up to the limit and no further)
max_rule_file_bytes 1 MB     the bytes of one ``.rules`` / ``.orules`` file (checking rules
                             costs ~5 µs per byte: a 256 MB rule file would take half an
                             hour; the library's largest is 15 kB)
max_darts           None     darts a file may declare (``None``: only the file-size bound:
                             a count no file of this size can hold is refused anyway)
max_memory          None     bytes the store of a read map may take (estimated before
                             allocating; ``None``: unbounded)
allow_nonfinite     False    accept NaN / ±inf in the exact numeric sorts (``real``,
                             ``point2D`` …) and in OFF / OBJ coordinates; refused by default, at their line
=================== ======== ================================================================

The limits in force are a context (:func:`current`); :func:`limits` overrides some of
them for a block, e.g. ``with limits(max_dimension=64): read_gmap(...)``.  The command
line sets ``max_darts``, ``max_memory``, ``max_file_bytes`` and ``max_rule_file_bytes``
from ``--max-darts`` / ``--max-memory`` / ``--max-file-size`` / ``--max-rule-file-size``
(safe defaults there) and ``allow_nonfinite`` from ``--allow-nonfinite``.

Only ASCII digits are digits here (``²`` or ``٣`` are not numbers), and numbers never
contain ``_``: :func:`natural`, :func:`exact_number` and :func:`finite_float` are the
strict readers every format uses.

Examples
--------
>>> current().max_dimension
32
>>> with limits(max_dimension=64):
...     current().max_dimension
64
>>> natural("12"), natural("²"), natural("1_0")
(12, None, None)
>>> exact_number("1/3"), exact_number("2.5"), exact_number("-7")
(Fraction(1, 3), Fraction(5, 2), -7)
>>> exact_number("1e50000000")
Traceback (most recent call last):
...
ValueError: '1e50000000': exponent 50000000 is above the limit 1000 (gmaprewrite.limits)
"""

from __future__ import annotations

import argparse
import math
import os
import re
import stat
from collections.abc import Iterator
from contextlib import contextmanager
from contextvars import ContextVar
from dataclasses import dataclass, replace
from fractions import Fraction
from pathlib import Path
from typing import Any

from .errors import FileFormatError

__all__ = [
    "Limits",
    "add_arguments",
    "add_file_size_argument",
    "clip",
    "current",
    "decode_text",
    "exact_number",
    "file_size_problem",
    "finite_float",
    "from_args",
    "limits",
    "natural",
    "read_file_bytes",
    "read_stream",
    "read_text_file",
    "refuse_long_lines",
    "size_limit",
    "using",
]


@dataclass(frozen=True)
class Limits:
    """The resource limits applied to untrusted input (see the module table).

    Examples
    --------
    >>> Limits().max_nesting, Limits(max_darts=10).max_darts
    (100, 10)
    """

    max_dimension: int = 32
    max_nesting: int = 100
    max_digits: int = 1000
    max_exponent: int = 1000
    max_value_chars: int = 100_000
    max_line_chars: int = 100_000
    max_rule_size: int = 1000
    max_file_bytes: int | None = 256_000_000
    max_rule_file_bytes: int | None = 1_000_000
    max_darts: int | None = None
    max_memory: int | None = None
    allow_nonfinite: bool = False

    def dimension_problem(self, n: int) -> str | None:
        """Why the dimension *n* is refused, or ``None``.

        Examples
        --------
        >>> Limits().dimension_problem(3) is None, Limits().dimension_problem(10000)
        (True, 'dimension 10000 is above the limit 32 (gmaprewrite.limits.limits(max_dimension=...) raises it)')
        """
        if n > self.max_dimension:
            return (
                f"dimension {n} is above the limit {self.max_dimension} "
                "(gmaprewrite.limits.limits(max_dimension=...) raises it)"
            )
        return None

    def darts_problem(self, count: int, n: int, widths: int = 0) -> str | None:
        """Why a map of *count* darts, dimension *n* and *widths* numeric embedding
        components is refused (``max_darts``, ``max_memory``), or ``None``.

        Examples
        --------
        >>> Limits(max_darts=10).darts_problem(11, 2)
        '11 darts are above the limit of 10 darts (--max-darts)'
        >>> Limits(max_memory=10**6).darts_problem(10**6, 2, 2)
        'a map of 1000000 darts needs about 58 MB, above the limit of 1 MB (--max-memory)'
        """
        if self.max_darts is not None and count > self.max_darts:
            return f"{count} darts are above the limit of {self.max_darts} darts (--max-darts)"
        if self.max_memory is not None:
            need = store_bytes(count, n, widths)
            if need > self.max_memory:
                return (
                    f"a map of {count} darts needs about {need // 10**6} MB, above the limit "
                    f"of {self.max_memory // 10**6} MB (--max-memory)"
                )
        return None


def long_line(text: str | bytes) -> tuple[int, int] | None:
    """``(line number, length)`` of the first line of *text* longer than
    ``max_line_chars``, or ``None``.

    A linear scan before any parsing that copies nothing: from the start of a line it
    looks for the last newline among the next ``max_line_chars + 1`` characters (every
    line starting before it is short enough) and jumps past it; each character is
    looked at once at most.  Line numbers are those of ``str.splitlines`` for a text;
    for *bytes* (a format read as bytes, like OFF) lines end at ``\\n`` only and
    lengths are in bytes.

    Examples
    --------
    >>> with limits(max_line_chars=5):
    ...     long_line("ok\\nabcdefgh\\n"), long_line("abcde\\n\\nabcde\\nab")
    ((2, 8), None)
    >>> with limits(max_line_chars=5):
    ...     long_line("abcd\\rabcd\\n"), long_line("ab\\x0babcdefg")   # other line breaks
    (None, (2, 7))
    >>> with limits(max_line_chars=5):
    ...     long_line(b"OFF\\n4 64 4 64\\n")
    (2, 9)
    """
    lim = current().max_line_chars
    n = len(text)
    newline: Any = b"\n" if isinstance(text, bytes) else "\n"
    p = 0  # the start of a line ('\n'-separated)
    while p + lim < n:
        q = text.rfind(newline, p, p + lim + 1)
        if q >= 0:
            p = q + 1
            continue
        # the '\n'-line at p is longer than lim; in a text other line breaks may cut it
        e = text.find(newline, p)
        e = n if e < 0 else e
        if isinstance(text, bytes):
            return text.count(newline, 0, p) + 1, e - p
        for k, piece in enumerate(text[p:e].splitlines()):
            if len(piece) > lim:
                return len(text[:p].splitlines()) + k + 1, len(piece)
        p = e + 1
    return None


def refuse_long_lines(text: str | bytes, path: str | None) -> None:
    """Raise a :class:`~gmaprewrite.errors.FileFormatError` at the first line of *text*
    longer than ``max_line_chars`` (see :func:`long_line`).

    Examples
    --------
    >>> with limits(max_line_chars=5):
    ...     refuse_long_lines("ok\\nabcdefgh\\n", "a.rules")
    Traceback (most recent call last):
    ...
    gmaprewrite.errors.FileFormatError: a.rules:2:6: line 2 has 8 characters, above the limit 5 (gmaprewrite.limits: max_line_chars)
    """
    found = long_line(text)
    if found:
        lim = current().max_line_chars
        raise FileFormatError(
            f"line {found[0]} has {found[1]} characters, above the limit {lim} "
            "(gmaprewrite.limits: max_line_chars)",
            path=path,
            line=found[0],
            column=lim + 1,
        )


def store_bytes(count: int, n: int, widths: int = 0) -> int:
    """An estimate of the bytes the fast store takes for *count* darts: the α table
    (int32), the alive and label masks, float64 components, and the construction's
    temporaries (counted twice).

    Examples
    --------
    >>> store_bytes(1000, 2, 2)
    58000
    """
    return 2 * count * (4 * (n + 1) + 1 + 8 * widths)


_CURRENT: ContextVar[Limits] = ContextVar("gmaprewrite_limits", default=Limits())  # noqa: B039


def current() -> Limits:
    """The limits in force (the defaults unless :func:`limits` changed them).

    Examples
    --------
    >>> current() == Limits()
    True
    """
    return _CURRENT.get()


@contextmanager
def limits(**changes: Any) -> Iterator[Limits]:
    """Override some limits inside a ``with`` block (fields of :class:`Limits`).

    Examples
    --------
    >>> with limits(allow_nonfinite=True) as lim:
    ...     lim.allow_nonfinite, current().allow_nonfinite
    (True, True)
    >>> current().allow_nonfinite
    False
    """
    token = _CURRENT.set(replace(_CURRENT.get(), **changes))
    try:
        yield _CURRENT.get()
    finally:
        _CURRENT.reset(token)


# -- the command line -------------------------------------------------------------------------

#: Defaults of the command line, meant for untrusted files (the library has none).
CLI_MAX_DARTS = 10_000_000
CLI_MAX_MEMORY_MB = 4096
CLI_MAX_FILE_MB = 256
CLI_MAX_RULE_FILE_MB = 1


def _count_argument(text: str) -> int:
    """A command-line limit: a natural number in ASCII digits (a negative limit would
    refuse every file with a puzzling message).

    Examples
    --------
    >>> _count_argument("12")
    12
    >>> _count_argument("-5")
    Traceback (most recent call last):
    ...
    argparse.ArgumentTypeError: '-5' is not a natural number (ASCII digits, e.g. 1000)
    """
    n = natural(text.strip())
    if n is None:
        raise argparse.ArgumentTypeError(
            f"{clip(text)!r} is not a natural number (ASCII digits, e.g. 1000)"
        )
    return n


def add_arguments(parser: Any) -> None:
    """Add ``--max-darts``, ``--max-memory``, ``--max-file-size`` and
    ``--allow-nonfinite`` to an :mod:`argparse` parser (the commands of
    :mod:`gmaprewrite.cli` that read object files have them; commands without them run
    with :data:`CLI_MAX_DARTS`, :data:`CLI_MAX_MEMORY_MB` and :data:`CLI_MAX_FILE_MB`).

    Examples
    --------
    >>> import argparse
    >>> p = argparse.ArgumentParser(); add_arguments(p)
    >>> from_args(p.parse_args(["--max-darts", "5"])).max_darts
    5
    >>> from_args(p.parse_args([])).max_memory, from_args(p.parse_args([])).max_file_bytes
    (4096000000, 256000000)
    >>> from_args(p.parse_args(["--max-file-size", "1"])).max_file_bytes
    1000000
    """
    parser.add_argument(
        "--max-darts",
        dest="limit_max_darts",
        type=_count_argument,
        default=CLI_MAX_DARTS,
        metavar="N",
        help=f"refuse object files declaring more than N darts (default {CLI_MAX_DARTS})",
    )
    parser.add_argument(
        "--max-memory",
        dest="limit_max_memory",
        type=_count_argument,
        default=CLI_MAX_MEMORY_MB,
        metavar="MB",
        help="refuse object files whose map would take more than MB megabytes "
        f"(estimated before reading; default {CLI_MAX_MEMORY_MB})",
    )
    add_file_size_argument(parser)
    parser.add_argument(
        "--allow-nonfinite",
        dest="limit_allow_nonfinite",
        action="store_true",
        help="accept NaN and ±inf in numeric embeddings (refused by default)",
    )


def add_file_size_argument(parser: Any) -> None:
    """Add ``--max-file-size MB`` and ``--max-rule-file-size MB`` alone (for the
    commands that read rule files only).

    Examples
    --------
    >>> import argparse
    >>> p = argparse.ArgumentParser(); add_file_size_argument(p)
    >>> p.parse_args(["--max-file-size", "3"]).limit_max_file_mb
    3
    """
    parser.add_argument(
        "--max-file-size",
        dest="limit_max_file_mb",
        type=_count_argument,
        default=CLI_MAX_FILE_MB,
        metavar="MB",
        help="refuse input files of more than MB megabytes, before reading them "
        f"(default {CLI_MAX_FILE_MB})",
    )
    parser.add_argument(
        "--max-rule-file-size",
        dest="limit_max_rule_file_mb",
        type=_count_argument,
        default=CLI_MAX_RULE_FILE_MB,
        metavar="MB",
        help="refuse rule files (.rules, .orules) of more than MB megabytes, before reading "
        f"them (default {CLI_MAX_RULE_FILE_MB})",
    )


def from_args(args: Any) -> Limits:
    """The :class:`Limits` of parsed command-line *args* (see :func:`add_arguments`).

    Examples
    --------
    >>> import argparse
    >>> from_args(argparse.Namespace(limit_max_darts=10, limit_max_memory=1,
    ...                              limit_max_file_mb=2, limit_allow_nonfinite=True))
    Limits(max_dimension=32, max_nesting=100, max_digits=1000, max_exponent=1000, max_value_chars=100000, max_line_chars=100000, max_rule_size=1000, max_file_bytes=2000000, max_rule_file_bytes=1000000, max_darts=10, max_memory=1000000, allow_nonfinite=True)
    """
    return replace(
        current(),
        max_darts=getattr(args, "limit_max_darts", CLI_MAX_DARTS),
        max_memory=getattr(args, "limit_max_memory", CLI_MAX_MEMORY_MB) * 10**6,
        max_file_bytes=getattr(args, "limit_max_file_mb", CLI_MAX_FILE_MB) * 10**6,
        max_rule_file_bytes=getattr(args, "limit_max_rule_file_mb", CLI_MAX_RULE_FILE_MB)
        * 10**6,
        allow_nonfinite=bool(getattr(args, "limit_allow_nonfinite", False)),
    )


@contextmanager
def using(lim: Limits) -> Iterator[Limits]:
    """Make *lim* the limits in force inside a ``with`` block.

    Examples
    --------
    >>> with using(Limits(max_nesting=3)):
    ...     current().max_nesting
    3
    """
    token = _CURRENT.set(lim)
    try:
        yield lim
    finally:
        _CURRENT.reset(token)


# -- strict numbers ---------------------------------------------------------------------------

_NATURAL = re.compile(r"[0-9]+\Z")
_DECIMAL = re.compile(
    r"([+-]?)([0-9]+)(?:\.([0-9]*))?(?:[eE]([+-]?[0-9]+))?\Z|([+-]?)\.([0-9]+)(?:[eE]([+-]?[0-9]+))?\Z"
)
_RATIO = re.compile(r"([+-]?[0-9]+)/([0-9]+)\Z")


def natural(text: str) -> int | None:
    """The natural number written in ASCII digits *text* (at most ``max_digits``), or
    ``None`` — never an exception.

    Examples
    --------
    >>> natural("007"), natural("-1"), natural("١"), natural("9" * 5000)
    (7, None, None, None)
    """
    if not _NATURAL.match(text) or len(text) > current().max_digits:
        return None
    return int(text)


def _digits_ok(text: str, digits: int) -> None:
    lim = current().max_digits
    if digits > lim:
        raise ValueError(
            f"{clip(text)!r} has {digits} digits, above the limit {lim} (gmaprewrite.limits)"
        )


def exact_number(text: str) -> int | Fraction:
    """An exact number from ASCII text: ``3``, ``-1/2``, ``2.5``, ``1e-3`` (an int when
    integral); ``ValueError`` on anything else or above the digit / exponent limits.

    Examples
    --------
    >>> exact_number("1e3"), exact_number("0.125"), exact_number("4/2")
    (1000, Fraction(1, 8), 2)
    >>> exact_number("1_0")
    Traceback (most recent call last):
    ...
    ValueError: '1_0' is not a number (ASCII digits, '.', 'e', '/')
    """
    t = text.strip()
    m = _RATIO.match(t)
    if m:
        _digits_ok(t, len(m.group(1)) + len(m.group(2)))
        q = Fraction(int(m.group(1)), int(m.group(2)))
        return q.numerator if q.denominator == 1 else q
    m = _DECIMAL.match(t)
    if not m:
        raise ValueError(f"{clip(t)!r} is not a number (ASCII digits, '.', 'e', '/')")
    if m.group(2) is not None:
        sign, whole, frac, exp = m.group(1), m.group(2), m.group(3) or "", m.group(4)
    else:
        sign, whole, frac, exp = m.group(5), "0", m.group(6), m.group(7)
    _digits_ok(t, len(whole) + len(frac))
    e = 0
    if exp is not None:
        if len(exp.lstrip("+-")) > 6 or abs(int(exp)) > current().max_exponent:
            raise ValueError(
                f"{clip(t)!r}: exponent {exp.lstrip('+')} is above the limit "
                f"{current().max_exponent} (gmaprewrite.limits)"
            )
        e = int(exp)
    q = Fraction(int(whole + frac) * (-1 if sign == "-" else 1)) * Fraction(10) ** (e - len(frac))
    return q.numerator if q.denominator == 1 else q


def finite_float(text: str) -> float:
    """A finite float from ASCII decimal text (``ValueError`` otherwise, e.g. ``nan``,
    ``1e999``, ``1_0``, non-ASCII digits); non-finite only with ``allow_nonfinite``.

    Examples
    --------
    >>> finite_float("-2.5e1")
    -25.0
    >>> finite_float("1e999")
    Traceback (most recent call last):
    ...
    ValueError: '1e999' is not a finite number
    """
    t = text.strip()
    if not _DECIMAL.match(t):
        if current().allow_nonfinite and t.lower().lstrip("+-") in ("inf", "nan", "infinity"):
            return float(t)
        raise ValueError(f"{clip(t)!r} is not a number (ASCII digits, '.', 'e')")
    if len(t) > current().max_digits + 16:
        raise ValueError(
            f"{clip(t)!r} has more than {current().max_digits} digits (gmaprewrite.limits)"
        )
    v = float(t)
    if not math.isfinite(v) and not current().allow_nonfinite:
        raise ValueError(f"{clip(t)!r} is not a finite number")
    return v


# -- text ---------------------------------------------------------------------------------------


def clip(text: str, width: int = 200) -> str:
    """*text* cut to about *width* characters (for culprits quoted in messages).

    Examples
    --------
    >>> clip("x" * 500)[-20:]
    'xx… (500 characters)'
    """
    if len(text) <= width:
        return text
    return text[:width] + f"… ({len(text)} characters)"


def decode_text(data: bytes, path: str) -> str:
    """*data* decoded as UTF-8; a :class:`~gmaprewrite.errors.FileFormatError` at the
    line and column of the first undecodable byte otherwise (a leading byte-order mark
    is dropped).

    Examples
    --------
    >>> decode_text(b"rule r\\n  doc \\xff", "x.rules")
    Traceback (most recent call last):
    ...
    gmaprewrite.errors.FileFormatError: x.rules:2:7: byte 0xff is not UTF-8 (invalid start byte); the file must be UTF-8 text
    """
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as exc:
        start = exc.start
        nl = data.rfind(b"\n", 0, start)
        line = data.count(b"\n", 0, start) + 1
        column = len(data[nl + 1 : start].decode("utf-8", errors="replace")) + 1
        raise FileFormatError(
            f"byte 0x{data[start]:02x} is not UTF-8 ({exc.reason}); the file must be UTF-8 text",
            path=path,
            line=line,
            column=column,
        ) from None
    return text.removeprefix("\ufeff")


def size_limit(rule_file: bool = False) -> tuple[int | None, str, str]:
    """``(bytes, limit's name, command-line option)`` bounding one input file:
    ``max_file_bytes``, or for a rule file the smaller of it and
    ``max_rule_file_bytes`` (checking a rule costs far more per byte than reading a
    map: ~5 µs, so 256 MB of rules would take half an hour).

    Examples
    --------
    >>> size_limit(), size_limit(rule_file=True)
    ((256000000, 'max_file_bytes', '--max-file-size'), (1000000, 'max_rule_file_bytes', '--max-rule-file-size'))
    """
    lim = current()
    best = (lim.max_file_bytes, "max_file_bytes", "--max-file-size")
    rules = lim.max_rule_file_bytes
    if rule_file and rules is not None and (best[0] is None or rules < best[0]):
        best = (rules, "max_rule_file_bytes", "--max-rule-file-size")
    return best


def file_size_problem(size: int, exact: bool = True, rule_file: bool = False) -> str | None:
    """Why an input of *size* bytes (``exact``: its whole size; else "more than") is
    refused (:func:`size_limit`), or ``None``.

    Examples
    --------
    >>> file_size_problem(10) is None
    True
    >>> with limits(max_file_bytes=1000):
    ...     file_size_problem(1601618103)
    'the file has 1601618103 bytes, above the limit of 1000 bytes (gmaprewrite.limits: max_file_bytes; --max-file-size raises it)'
    >>> file_size_problem(1601618103, rule_file=True)
    'the rule file has 1601618103 bytes, above the limit of 1000000 bytes (gmaprewrite.limits: max_rule_file_bytes; --max-rule-file-size raises it)'
    """
    lim, name, option = size_limit(rule_file)
    if lim is None or size <= lim:
        return None
    has = f"has {size} bytes" if exact else f"has more than {lim} bytes"
    return (
        f"the {'rule ' if rule_file else ''}file {has}, above the limit of {lim} bytes "
        f"(gmaprewrite.limits: {name}; {option} raises it)"
    )


def _where_byte(head: bytes, offset: int) -> tuple[int, int]:
    """``(line, column)`` (1-based, columns in bytes) of byte *offset* of a file whose
    first bytes are *head* (``len(head) >= offset``)."""
    nl = head.rfind(b"\n", 0, offset)
    return head.count(b"\n", 0, offset) + 1, offset - nl


def read_file_bytes(path: str | Path, *, rule_file: bool = False) -> bytes:
    """The bytes of the file *path*, at most :func:`size_limit` of them
    (``max_file_bytes``; ``max_rule_file_bytes`` too for a *rule_file*).

    A regular file's size is checked before anything is read (a
    :class:`~gmaprewrite.errors.FileFormatError` naming the file and its size); a pipe
    or a device (``/dev/zero``) is read up to the limit and no further (the error is
    then at the line and column where the limit is crossed).  ``OSError`` (a missing
    file, a directory …) as is.

    Examples
    --------
    >>> import os, tempfile
    >>> with tempfile.TemporaryDirectory() as tmp:
    ...     p = os.path.join(tmp, "a.rules")
    ...     _ = open(p, "wb").write(b"ab\\ncdef\\n")
    ...     with limits(max_file_bytes=5):
    ...         read_file_bytes(p)
    Traceback (most recent call last):
    ...
    gmaprewrite.errors.FileFormatError: ...a.rules: the file has 8 bytes, above the limit of 5 bytes (gmaprewrite.limits: max_file_bytes; --max-file-size raises it)
    """
    p = Path(path)
    lim = size_limit(rule_file)[0]
    with open(p, "rb") as f:
        if lim is None:
            return f.read()
        st = os.fstat(f.fileno())
        if stat.S_ISREG(st.st_mode) and st.st_size > lim:
            raise FileFormatError(
                file_size_problem(st.st_size, rule_file=rule_file) or "", path=str(p)
            )
        data = f.read(lim + 1)
    if len(data) > lim:
        line, column = _where_byte(data, lim)
        raise FileFormatError(
            file_size_problem(len(data), exact=False, rule_file=rule_file) or "",
            path=str(p),
            line=line,
            column=column,
        )
    return data


def read_stream(stream: Any, path: str, *, rule_file: bool = False) -> Any:
    """What ``stream.read()`` gives (text or bytes), at most :func:`size_limit`
    characters or bytes of it (a :class:`~gmaprewrite.errors.FileFormatError` above).

    Examples
    --------
    >>> import io
    >>> with limits(max_file_bytes=4):
    ...     read_stream(io.StringIO("abcd"), "<stream>")
    ...     read_stream(io.StringIO("ab\\ncde"), "<stream>")
    Traceback (most recent call last):
    ...
    gmaprewrite.errors.FileFormatError: <stream>:2:2: the file has more than 4 bytes, above the limit of 4 bytes (gmaprewrite.limits: max_file_bytes; --max-file-size raises it)
    """
    lim = size_limit(rule_file)[0]
    if lim is None:
        return stream.read()
    data = stream.read(lim + 1)
    if len(data) > lim:
        newline = "\n" if isinstance(data, str) else b"\n"
        line = data.count(newline, 0, lim) + 1
        column = lim - data.rfind(newline, 0, lim)
        raise FileFormatError(
            file_size_problem(len(data), exact=False, rule_file=rule_file) or "",
            path=path,
            line=line,
            column=column,
        )
    return data


def read_text_file(path: str | Path, *, rule_file: bool = False) -> str:
    """The UTF-8 text of the file *path* (see :func:`decode_text`), at most
    :func:`size_limit` bytes (see :func:`read_file_bytes`); ``OSError`` as is.

    Examples
    --------
    >>> import os, tempfile
    >>> with tempfile.TemporaryDirectory() as tmp:
    ...     p = os.path.join(tmp, "a.txt")
    ...     _ = open(p, "wb").write(b"ok\\n")
    ...     read_text_file(p)
    'ok\\n'
    """
    p = Path(path)
    return decode_text(read_file_bytes(p, rule_file=rule_file), str(p))
