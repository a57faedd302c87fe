"""The fuzzing harness shared by ``tests/fuzz`` (bounded, CI) and ``benchmarks/fuzz.py``
(a longer campaign): seed files per format, mutations, and the judge of one case.

A *case* is a file (bytes) of one format.  :func:`run_case` writes it and runs the
command line in-process on it — ``info`` for objects (``.gmap``, ``.jba``, ``.off``,
``.obj``), ``check`` for rule files (``.rules``, ``.orules``) — under a wall-clock alarm,
and returns an :class:`Outcome`: the exit code, the time, the first line of stderr and
whether the command *accepted a value of the wrong sort* (a read map with a value of an
exact sort that :func:`gmaprewrite.gmap.codecs.sort_problem` refuses, or a rule with a
non-finite constant).  The properties of the issue are:

- exit 3 ("internal error") is never reachable from file contents;
- no case runs longer than :data:`HANG_SECONDS` of CPU time (the work done, whatever
  the machine's load: a campaign shares two cores with other jobs at ``nice 19``, where
  a 0.3 s case can wait 10 s of wall time for the CPU); a case blocked for
  :data:`WALL_SECONDS` of wall time is a hang too;
- no ill-typed value is silently accepted.

Mutations (:data:`MUTATORS`) act on the bytes of a valid seed: byte flips, truncation,
duplicated / deleted / swapped lines, huge numbers, Unicode digits, deep nesting,
non-finite numbers, binary garbage, other line breaks, odd characters (NUL, BOM,
zero-width and Unicode spaces), pathological orbit types.  Each takes the data and a ``random.Random`` and is
deterministic given both, so a case is reproduced by ``(seed name, [(mutator, int)])``.
"""

from __future__ import annotations

import ast
import contextlib
import io
import math
import random
import re
import signal
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np

HANG_SECONDS = 10.0
#: wall-clock bound of one case (a case that blocks, e.g. on a pipe, uses no CPU)
WALL_SECONDS = 120.0

#: the formats, with the command the fuzzer runs on their files
COMMANDS = {
    ".gmap": "info",
    ".jba": "info",
    ".off": "info",
    ".obj": "info",
    ".rules": "check",
    ".orules": "check",
}


class Hang(BaseException):
    """Raised by the alarms: a case used more than :data:`HANG_SECONDS` of CPU time or
    :data:`WALL_SECONDS` of wall time (a ``BaseException``, so the command line's
    ``except Exception`` does not eat it)."""


# -- seeds ---------------------------------------------------------------------------------------


def _seed_texts() -> dict[str, list[tuple[str, str]]]:
    from gmaprewrite.examples.objects import COL, POS, two_faces
    from gmaprewrite.gmap import io as gio
    from gmaprewrite.gmap.build import cube, grid_quads, polygon, tetrahedron
    from gmaprewrite.gmap.store import GMap
    from gmaprewrite.orbitrules.library import load_orbit_library
    from gmaprewrite.orbitrules.text import dump_orules
    from gmaprewrite.schemes.library import load_library
    from gmaprewrite.schemes.rulefile import dump_rules

    def text(M: GMap, writer: Callable) -> str:
        buf = io.StringIO()
        writer(M, buf)
        return buf.getvalue()

    T = GMap.from_graph(two_faces(), 2, [POS, COL])
    lib = load_library()
    olib = load_orbit_library()
    return {
        ".gmap": [
            ("two_faces.gmap", text(T, gio.write_gmap)),
            ("triangle.gmap", text(polygon(3), gio.write_gmap)),
        ],
        ".jba": [
            ("grid.jba", text(grid_quads(2, 1), gio.write_jba)),
            ("cube.jba", text(cube(), gio.write_jba)),
        ],
        ".off": [("tetra.off", text(tetrahedron(dim=2), gio.write_off))],
        ".obj": [("grid.obj", text(grid_quads(2, 1), gio.write_obj))],
        ".rules": [
            ("paper2.rules", dump_rules([lib["translate_vertex"], lib["red_face"]])),
            ("fold.rules", dump_rules([lib["fold_edge"]])),
        ],
        ".orules": [
            ("tri.orules", dump_orules([olib["triangulate"], olib["cone_face"]])),
        ],
    }


_SEEDS: dict[str, list[tuple[str, bytes]]] | None = None


def seeds() -> dict[str, list[tuple[str, bytes]]]:
    """``{extension: [(file name, valid contents)]}`` — the valid files mutated.

    Examples
    --------
    >>> sorted(seeds())
    ['.gmap', '.jba', '.obj', '.off', '.orules', '.rules']
    """
    global _SEEDS
    if _SEEDS is None:
        _SEEDS = {
            ext: [(name, t.encode("utf-8")) for name, t in items]
            for ext, items in _seed_texts().items()
        }
    return _SEEDS


# -- mutations -------------------------------------------------------------------------------------

_UNICODE_DIGITS = ["²", "٣", "۷", "१", "０", "𝟗", "½", "Ⅻ", "⁴", "₃"]
_HUGE = [
    "9" * 5000,
    "1" + "0" * 400,
    "1e999",
    "-1e999",
    "1e50000000",
    "1000000000000",
    "4294967296",
    "2147483648",
    "nan",
    "inf",
    "-inf",
    "1_0",
    "0x10",
    "1/0",
    "-0",
]
_NEST = ["(", "-", "[", "(-", "a.α0.", "-(", "bary(", "Point(", "{"]


def _lines(data: bytes) -> list[bytes]:
    return data.split(b"\n")


def flip_byte(data: bytes, rnd: random.Random) -> bytes:
    if not data:
        return data
    k = rnd.randrange(len(data))
    return data[:k] + bytes([data[k] ^ (1 << rnd.randrange(8))]) + data[k + 1 :]


def truncate(data: bytes, rnd: random.Random) -> bytes:
    return data[: rnd.randrange(len(data) + 1)]


def duplicate_line(data: bytes, rnd: random.Random) -> bytes:
    ls = _lines(data)
    k = rnd.randrange(len(ls))
    times = rnd.choice([1, 2, 10, 1000])
    return b"\n".join(ls[:k] + [ls[k]] * (times + 1) + ls[k + 1 :])


def delete_line(data: bytes, rnd: random.Random) -> bytes:
    ls = _lines(data)
    k = rnd.randrange(len(ls))
    return b"\n".join(ls[:k] + ls[k + 1 :])


def swap_lines(data: bytes, rnd: random.Random) -> bytes:
    ls = _lines(data)
    i, j = rnd.randrange(len(ls)), rnd.randrange(len(ls))
    ls[i], ls[j] = ls[j], ls[i]
    return b"\n".join(ls)


class _DigitSpots:
    """The positions of the ASCII digits of *data* as a sequence, found chunk by chunk
    (a list of them took > 24 GB for a 3 GB case: the campaign was OOM-killed);
    ``rnd.choice`` on it draws exactly what it drew on the list."""

    def __init__(self, data: bytes) -> None:
        self.data = data
        self.n = sum(data.count(bytes([c])) for c in range(48, 58))

    def __len__(self) -> int:
        return self.n

    def __getitem__(self, i: int) -> int:
        step = 1 << 24
        for lo in range(0, len(self.data), step):
            count = min(step, len(self.data) - lo)
            arr = np.frombuffer(self.data, dtype=np.uint8, count=count, offset=lo)
            hits = np.flatnonzero((arr >= 48) & (arr <= 57))
            if i < hits.size:
                return lo + int(hits[i])
            i -= hits.size
        raise IndexError(i)


def _digit_spots(data: bytes) -> _DigitSpots:
    return _DigitSpots(data)


def huge_number(data: bytes, rnd: random.Random) -> bytes:
    """Replace a run of digits by a huge / non-finite / odd number."""
    spots = _digit_spots(data)
    if not spots:
        return data + rnd.choice(_HUGE).encode()
    k = rnd.choice(spots)
    j = k
    while j < len(data) and 48 <= data[j] <= 57:
        j += 1
    while k > 0 and 48 <= data[k - 1] <= 57:
        k -= 1
    return data[:k] + rnd.choice(_HUGE).encode() + data[j:]


def unicode_digit(data: bytes, rnd: random.Random) -> bytes:
    spots = _digit_spots(data)
    if not spots:
        return data
    k = rnd.choice(spots)
    return data[:k] + rnd.choice(_UNICODE_DIGITS).encode() + data[k + 1 :]


def deep_nesting(data: bytes, rnd: random.Random) -> bytes:
    """Insert a deep prefix (brackets, signs, steps) before a token, and maybe closers."""
    k = rnd.randrange(len(data) + 1)
    depth = rnd.choice([50, 101, 300, 1000, 5000])
    opener = rnd.choice(_NEST)
    closer = {"(": ")", "[": "]", "{": "}", "(-": ")", "-(": ")", "bary(": ")", "Point(": ")"}
    tail = closer.get(opener, "") * depth if rnd.random() < 0.5 else ""
    j = k
    while j < len(data) and data[j : j + 1] not in (b" ", b"\n", b"]", b",", b")"):
        j += 1
    return data[:k] + (opener * depth).encode() + data[k:j] + tail.encode() + data[j:]


def garbage(data: bytes, rnd: random.Random) -> bytes:
    k = rnd.randrange(len(data) + 1)
    junk = bytes(rnd.randrange(256) for _ in range(rnd.choice([1, 4, 64, 512])))
    return data[:k] + junk + data[k:]


def long_line(data: bytes, rnd: random.Random) -> bytes:
    """Repeat a short piece of a line into a very long line (quadratic corners)."""
    ls = _lines(data)
    k = rnd.randrange(len(ls))
    piece = ls[k][-8:] or b"x"
    ls[k] = ls[k] + piece * rnd.choice([1000, 20000, 200000])
    return b"\n".join(ls)


def nonfinite_value(data: bytes, rnd: random.Random) -> bytes:
    """Replace a number by a non-finite or ill-typed value text."""
    spots = _digit_spots(data)
    if not spots:
        return data
    k = rnd.choice(spots)
    j = k
    while j < len(data) and (48 <= data[j] <= 57 or data[j] in b"."):
        j += 1
    new = rnd.choice(["nan", "inf", "-inf", "float('nan')", "'hello'", "1e999", "Point(nan, 0)"])
    return data[:k] + new.encode() + data[j:]


def line_endings(data: bytes, rnd: random.Random) -> bytes:
    """Other line breaks: CRLF, a bare CR, U+2028 / U+0085 / form feed (some readers
    split on them, others do not: line numbers and tokens must still agree)."""
    sep = rnd.choice([b"\r\n", b"\r", "\u2028".encode(), "\x85".encode(), b"\x0c", b"\x0b"])
    if rnd.random() < 0.5:
        return data.replace(b"\n", sep)
    ls = _lines(data)
    k = rnd.randrange(len(ls))
    return b"\n".join(ls[:k]) + sep + b"\n".join(ls[k:])


_ODD_CHARS = ["\x00", "\ufeff", "\u200b", "\u202e", "\u00a0", "\u3000", "\ud7ff", "\U0001f600", "\t"]


def odd_char(data: bytes, rnd: random.Random) -> bytes:
    """Insert a NUL, a byte-order mark, a zero-width space, a right-to-left override, a
    non-breaking or ideographic space (whitespace to Python, not to every tokenizer)."""
    k = rnd.randrange(len(data) + 1)
    return data[:k] + rnd.choice(_ODD_CHARS).encode() * rnd.choice([1, 3, 100]) + data[k:]


_ORBITS = [
    "<0 0 0>",
    "<" + " ".join(map(str, range(40))) + ">",
    "<" + " ".join(["_"] * 40) + ">",
    "<" + " ".join(["0"] * 5000) + ">",
    "<>",
    "<0 1",
    "<-1>",
    "<1 0 1 0>",
    "<٣>",
    "<0,1>",
    "<99999999999999999999>",
    "<0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31>",
]


def orbit_type(data: bytes, rnd: random.Random) -> bytes:
    """Replace an orbit type ``<…>`` (rule files, ``.gmap`` headers) by a pathological
    one: repeated or out-of-range dimensions, 40 letters, 5 000 letters, empty,
    unclosed, negative, non-ASCII digits."""
    spots = [k for k, c in enumerate(data) if c == 60]  # '<'
    new = rnd.choice(_ORBITS).encode()
    if not spots:
        return data + b" " + new
    k = rnd.choice(spots)
    j = data.find(b">", k)
    j = len(data) if j < 0 else j + 1
    return data[:k] + new + data[j:]


MUTATORS: dict[str, Callable[[bytes, random.Random], bytes]] = {
    f.__name__: f
    for f in (
        flip_byte,
        truncate,
        duplicate_line,
        delete_line,
        swap_lines,
        huge_number,
        unicode_digit,
        deep_nesting,
        garbage,
        long_line,
        nonfinite_value,
        line_endings,
        odd_char,
        orbit_type,
    )
}


def mutate(data: bytes, ops: list[tuple[str, int]]) -> bytes:
    """Apply the mutations *ops* (``(mutator name, random seed)``) in order.

    Examples
    --------
    >>> mutate(b"gmap 1", [("unicode_digit", 0)]) != b"gmap 1"
    True
    """
    for name, seed in ops:
        data = MUTATORS[name](data, random.Random(seed))
    return data


# -- recipes ---------------------------------------------------------------------------------------

_RECIPE = re.compile(r"seed file (\S+), mutations (\[.*\]), command (\w+)\s*$")


def recipe_text(name: str, ops: list[tuple[str, int]], command: str) -> str:
    """The first line of a crasher's ``.txt``: how to make the case again.

    Examples
    --------
    >>> recipe_text("grid.obj", [("truncate", 5)], "apply")
    "seed file grid.obj, mutations [('truncate', 5)], command apply"
    """
    return f"seed file {name}, mutations {ops}, command {command}"


def parse_recipe(line: str) -> tuple[str, str, list[tuple[str, int]], str]:
    """``(extension, seed file name, mutations, command)`` of a recipe line
    (:func:`recipe_text`); ``ValueError`` when it is not one.

    Examples
    --------
    >>> parse_recipe("seed file grid.obj, mutations [('truncate', 5)], command apply")
    ('.obj', 'grid.obj', [('truncate', 5)], 'apply')
    """
    m = _RECIPE.match(line.strip())
    if not m:
        raise ValueError(f"not a recipe: {line[:200]!r}")
    name, ops_text, command = m.groups()
    ops = [(str(a), int(b)) for a, b in ast.literal_eval(ops_text)]
    ext = Path(name).suffix
    if name not in dict(seeds().get(ext, [])):
        raise ValueError(f"unknown seed file {name!r}")
    unknown = [a for a, _ in ops if a not in MUTATORS]
    if unknown or command not in ("read", "apply", "draw"):
        raise ValueError(f"unknown mutators {unknown} or command {command!r}")
    return ext, name, ops, command


def from_recipe(line: str) -> tuple[str, bytes, str | None]:
    """``(extension, case, command for run_case)`` made again from a recipe line."""
    ext, name, ops, command = parse_recipe(line)
    return ext, mutate(dict(seeds()[ext])[name], ops), None if command == "read" else command


# -- judging ---------------------------------------------------------------------------------------


@dataclass
class Outcome:
    """What the command line did with one case (``seconds`` of wall time, ``cpu``
    seconds of CPU time)."""

    code: int
    seconds: float
    message: str
    ill_typed: str | None = None
    cpu: float = 0.0

    @property
    def bad(self) -> str | None:
        """Why this outcome breaks a property of the issue, or ``None``."""
        if self.code == -1:
            return f"hang (> {HANG_SECONDS:g} s CPU or {WALL_SECONDS:g} s wall)"
        if self.code == 3:
            return f"internal error: {self.message}"
        if self.code not in (0, 1, 2):
            return f"exit {self.code}: {self.message}"
        if "out of memory" in self.message:  # the CLI's MemoryError net, not a refusal
            return f"memory exhausted: {self.message}"
        if self.ill_typed:
            return f"ill-typed value accepted: {self.ill_typed}"
        if self.cpu > HANG_SECONDS:
            return f"slow ({self.cpu:.1f} s CPU)"
        return None


@contextlib.contextmanager
def _alarm(cpu: float, wall: float):
    """Raise :class:`Hang` after *cpu* seconds of the process's CPU time (SIGPROF) or
    *wall* seconds (SIGALRM)."""

    def on_alarm(signum, frame):  # pragma: no cover - only on a hang
        raise Hang()

    old_prof = signal.signal(signal.SIGPROF, on_alarm)
    old_alrm = signal.signal(signal.SIGALRM, on_alarm)
    signal.setitimer(signal.ITIMER_PROF, cpu)
    signal.setitimer(signal.ITIMER_REAL, wall)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_PROF, 0)
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGPROF, old_prof)
        signal.signal(signal.SIGALRM, old_alrm)


def _ill_typed_map(path: Path) -> str | None:
    """A value of an exact sort that the read map should not hold, or ``None``."""
    from gmaprewrite.cli import load_object
    from gmaprewrite.gmap.codecs import sort_problem

    try:
        M = load_object(str(path), check=False)
    except Exception:
        return None  # the command accepted it; reading without checks may still refuse
    for e in M.embeddings:
        col = M._col(e.name)
        for d in M.darts().tolist():
            v = col.get(d)
            p = sort_problem(e.sort, v)
            if p:
                return f"{e.name} at dart {d}: {p}"
    return None


def _ill_typed_rules(path: Path) -> str | None:
    """A non-finite number constant in a term of an accepted rule file, or ``None``."""
    from gmaprewrite.data.terms import Const

    try:
        if path.suffix == ".orules":
            from gmaprewrite.orbitrules.text import load_orules_file

            rules = load_orules_file(path)
        else:
            from gmaprewrite.schemes.rulefile import load_rules_file

            rules = load_rules_file(path)
    except Exception:
        return None
    for name, rule in rules.items():
        for term in _terms_of(rule):
            for sub in term.subterms():
                v = sub.value if isinstance(sub, Const) else None
                if isinstance(v, float) and not math.isfinite(v):
                    return f"rule {name}: constant {v!r}"
    return None


def _terms_of(rule: object) -> list:
    """The terms written in a rule: the labels of a scheme's sides (flat or
    ``Labels`` records), the expressions of an orbit rule."""
    from gmaprewrite.data.terms import Term

    out: list = []

    def add(x: object) -> None:
        if isinstance(x, Term):
            out.append(x)
        elif isinstance(x, dict):
            for v in x.values():
                add(v)
        elif hasattr(x, "items") and callable(x.items):
            for _k, v in x.items():
                add(v)

    for side in ("L", "K", "R"):
        G = getattr(rule, side, None)
        if G is not None and hasattr(G, "node_items"):
            for _n, lab in G.node_items():
                add(lab)
    add(getattr(rule, "expressions", None))
    return out


def argv_for(ext: str, path: Path, command: str | None = None) -> list[str]:
    """The command line run on a case: ``info`` / ``check`` (default), ``apply`` (a rule
    file's ``translate_vertex`` on a built-in object; the paper's ``red_face`` on an
    object file) or ``draw`` (an SVG beside the case).

    Examples
    --------
    >>> argv_for(".rules", Path("c.rules"), "apply")[:3]
    ['apply', 'c.rules', 'translate_vertex']
    """
    command = command or COMMANDS[ext]
    p = str(path)
    if command == "apply":
        if ext in (".rules", ".orules"):
            rule = "translate_vertex" if ext == ".rules" else "cone_face"
            return ["apply", p, rule, "example:two_faces", "--at", "a", "--param", "v=1,0"]
        return ["apply", "paper.rules", "red_face", p, "--at", "0"]
    if command == "draw":
        return ["draw", p, "-o", str(path.with_suffix(".svg"))]
    return [command, p]


def run_case(
    ext: str, data: bytes, folder: Path, *, name: str = "case", command: str | None = None
) -> Outcome:
    """Write *data* as ``folder/name<ext>`` and run *command* on it (see
    :func:`argv_for`; by default the format's command of :data:`COMMANDS`).

    Examples
    --------
    >>> import tempfile
    >>> with tempfile.TemporaryDirectory() as tmp:
    ...     out = run_case(".gmap", b"gmap 1_0\\n", Path(tmp))
    >>> out.code, out.bad is None, "case.gmap:1:1" in out.message
    (2, True, True)
    """
    from gmaprewrite.cli import main

    path = folder / f"{name}{ext}"
    path.write_bytes(data)
    err = io.StringIO()
    t0, c0 = time.perf_counter(), time.process_time()
    try:
        with (
            _alarm(HANG_SECONDS, WALL_SECONDS),
            contextlib.redirect_stderr(err),
            contextlib.redirect_stdout(io.StringIO()),
        ):
            code = main(argv_for(ext, path, command))
    except Hang:
        return Outcome(-1, time.perf_counter() - t0, "hang", cpu=time.process_time() - c0)
    seconds, cpu = time.perf_counter() - t0, time.process_time() - c0
    text = err.getvalue().strip()
    message = text.splitlines()[0][:300] if text else ""
    ill = None
    if code in (0, 1) and (command or COMMANDS[ext]) in ("info", "check"):
        ill = _ill_typed_rules(path) if ext in (".rules", ".orules") else _ill_typed_map(path)
    return Outcome(code, seconds, message, ill, cpu)
