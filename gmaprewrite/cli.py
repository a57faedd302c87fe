"""The ``gmaprewrite`` command line (also ``python -m gmaprewrite``).

Commands
--------
``tour``
    Build the paper's objects, check every rule of the example library, apply the rules
    where the paper applies them, search counterexamples for the unsafe ones, and write
    a report with pictures into a folder (``report.md`` and ``report.html``).
``check RULES_FILE [--json]``
    The consistency report of Theorems 1, 2, 4 for every rule of a file.
``apply RULES_FILE RULE OBJECT_FILE --at DART [--param NAME=VALUE] [-o OUT]``
    Apply one rule (a rule scheme or an orbit rule) to an object at the given hook dart(s).
``verify RULES_FILE [RULE] --max-darts N [--dim n]``
    Z3: prove a rule safe on maps up to N darts, or find a counterexample (written as
    an object file and a picture).
``draw OBJECT_FILE|RULES_FILE [RULE] -o FILE.svg|png``
    A picture of an object, of a rule (L ← K → R), or of a quotient.
``info OBJECT_FILE [--json]``
    Darts, cells per dimension, Euler characteristic, components, border, validity
    report and embeddings of an object.

``RULES_FILE`` is a ``.rules`` file or the name of a library file (``paper.rules``,
``triangulation.rules``, ``springs.rules``, ``springs3d.rules``; ``library`` for all),
or an orbit-rule file: a ``.orules`` file or a file of the orbit-rule library
(``modeller2d.orules``, ``modeller3d.orules``, ``menger.orules``; ``orbit-library`` for
all). ``check``, ``apply``, ``verify`` and ``draw`` dispatch on the kind.
``OBJECT_FILE`` is an ``.off``, ``.obj``, ``.gmap`` or ``.jba`` file, any format meshio
reads (with the ``mesh`` extra), or a built-in object ``example:NAME``
(:data:`EXAMPLE_NAMES`: ``two_faces``, ``four_faces``, ``two_triangles``, ``hexagon``,
``springs`` … and their ``_pos`` / ``_col`` variants); ``--help`` lists them all.

Every command takes ``--json`` (real JSON values: numbers, lists, dart names) except
``verify``, whose report is text.  Output files (``-o``, ``verify --out``) are written to
a temporary file beside the target and renamed over it when complete: a failure leaves
the previous file intact; replacing an existing file is said on stdout; an empty ``-o``
is refused; a symbolic link is written through (its target replaced, the link kept).  A closed pipe (``gmaprewrite … | head -1``) ends the command quietly.
Meshes are read as they are: non-orientable and bordered surfaces are G-maps
(``info --orientable`` requires orientability).

Exit codes
----------
0
    ok (the rules are safe, the application succeeded, the map is valid);
1
    a condition is violated: a check fails, a counterexample was found, the rule does
    not match at the darts given (the message says why: e.g. two nodes would be one
    dart, a dart is on a border) or cannot be applied there, the result or the object
    is not a valid embedded G-map;
2
    bad input: unreadable file (the message names file, line and column), unknown rule,
    dart or parameter, bad option;
3
    internal error (a bug in gmaprewrite: the message says where);
130
    interrupted (Ctrl-C): one line on stderr, no traceback; output files are written
    atomically, so an interrupted command leaves none half-written.

Examples
--------
>>> main(["apply", "paper.rules", "red_face", "example:two_faces", "--at", "h"])
red_face applied at h: 14 darts, cells (5, 6, 2), 8 darts relabelled
0
"""

from __future__ import annotations

import argparse
import contextlib
import difflib
import json
import sys
from collections.abc import Callable, Hashable, Mapping, Sequence
from fractions import Fraction
from pathlib import Path
from typing import Any

from . import limits as _limits
from ._files import check_output_path
from .errors import DataError, GmapRewriteError, LimitError, MixedDimensionsError, json_value

__all__ = [
    "EXIT_BAD_INPUT",
    "EXIT_INTERNAL",
    "EXIT_INTERRUPTED",
    "EXIT_OK",
    "EXIT_VIOLATION",
    "CommandError",
    "build_parser",
    "load_object",
    "load_rules_arg",
    "main",
    "parse_param",
]

EXIT_OK = 0
EXIT_VIOLATION = 1
EXIT_BAD_INPUT = 2
EXIT_INTERNAL = 3
EXIT_INTERRUPTED = 130  # 128 + SIGINT, as shells report a command ended by Ctrl-C

RULE_SUFFIX = ".rules"
ORULE_SUFFIX = ".orules"
ORBIT_LIBRARY = "orbit-library"


class CommandError(Exception):
    """A failure of a command, with its exit code and the message for stderr.

    Examples
    --------
    >>> err = CommandError("--at z: the object has no dart 'z'")
    >>> err.code == EXIT_BAD_INPUT, err.message
    (True, "--at z: the object has no dart 'z'")
    >>> try:
    ...     load_rules_arg("nosuch.rules")
    ... except CommandError as exc:
    ...     print(exc.code, exc.message)
    2 nosuch.rules: no such rule file (nor a library file: paper.rules, ...)
    """

    def __init__(self, message: str, code: int = EXIT_BAD_INPUT) -> None:
        super().__init__(message)
        self.message = message
        self.code = code


# -- inputs ----------------------------------------------------------------------------------
def load_rules_arg(spec: str) -> tuple[dict[str, Any], str]:
    """The rules of *spec* — a ``.rules`` or ``.orules`` path, or a library file name —
    and its label (:func:`gmaprewrite.load_rules`: both kinds of rules alike).

    Examples
    --------
    >>> rules, label = load_rules_arg("springs")            # a library file, suffix optional
    >>> label, list(rules)[:2]
    ('library springs.rules', ['stretch_spring', 'shear_spring_isotropic'])
    >>> rules, label = load_rules_arg("modeller2d")
    >>> label, list(rules)[:2]
    ('library modeller2d.orules', ['triangulate', 'triangulate_color'])
    >>> len(load_rules_arg("library")[0]), len(load_rules_arg("orbit-library")[0])
    (32, 33)
    """
    from . import api
    from .errors import UnknownNameError

    p = Path(spec)
    if spec and p.exists():
        return api.load_rules(spec), str(p)
    try:
        rules = api.load_rules(spec)
    except UnknownNameError as exc:
        raise CommandError(exc.message) from None
    if spec in (api.LIBRARY, api.ORBIT_LIBRARY):
        return rules, spec
    from .orbitrules.library import library_files as orbit_files
    from .schemes.library import library_files

    for name in (spec, spec + RULE_SUFFIX, spec + ORULE_SUFFIX):
        if name in library_files() or name in orbit_files():
            return rules, f"library {name}"
    return rules, spec  # pragma: no cover - load_rules refused anything else


def is_orules_arg(spec: str) -> bool:
    """True when *spec* names an orbit-rule file: a ``.orules`` path, a file of the
    orbit-rule library (suffix optional) or ``orbit-library``.

    Examples
    --------
    >>> is_orules_arg("modeller2d"), is_orules_arg("x.orules"), is_orules_arg("paper.rules")
    (True, True, False)
    """
    from . import api

    return api._is_orules_spec(spec)


def load_any_rules_arg(spec: str) -> tuple[dict[str, Any], str, bool]:
    """``(rules, label, orbit)``: :func:`load_rules_arg` and whether they are orbit rules."""
    rules, label = load_rules_arg(spec)
    from . import api

    return rules, label, any(api.is_orbit_rule(r) for r in rules.values())


def pick_rule(rules: Mapping[str, Any], name: str | None, where: str) -> Any:
    """The rule called *name* (the only one when *name* is None and there is one)."""
    if name is None:
        if len(rules) == 1:
            return next(iter(rules.values()))
        raise CommandError(f"{where} has {len(rules)} rules; name one: {', '.join(rules)}")
    if name not in rules:
        close = difflib.get_close_matches(name, list(rules), n=3)
        hint = (
            f"; did you mean {', '.join(close)}?"
            if close
            else f"; the rules are {', '.join(rules)}"
        )
        raise CommandError(f"{where} has no rule {name!r}{hint}")
    return rules[name]


def _examples() -> dict[str, Callable[[], Any]]:
    from . import tour

    return tour.EXAMPLE_OBJECTS


def load_object(spec: str, *, check: bool = False) -> Any:
    """The object of *spec* as a fast :class:`~gmaprewrite.gmap.store.GMap`.

    *spec* is a file (``.off .obj .gmap .jba``, or a meshio format) or
    ``example:NAME``.  With ``check=False`` invalid maps are read anyway (to report on
    them).

    Examples
    --------
    >>> M = load_object("example:two_faces")
    >>> M.cell_counts(), M.name(M.alpha(M.dart("e"), 2)), M.storage()
    ((5, 6, 2), 'g', {'pos': 'point2D/int', 'col': 'color/int'})
    >>> load_object("example:three_faces")
    Traceback (most recent call last):
    ...
    gmaprewrite.cli.CommandError: no built-in object 'three_faces'; known: example:two_faces, ...
    """
    from .gmap.store import GMap

    if spec.startswith("example:"):
        name = spec.removeprefix("example:")
        examples = _examples()
        if name not in examples:
            raise CommandError(
                f"no built-in object {name!r}; known: "
                + ", ".join(f"example:{k}" for k in examples)
            )
        obj = examples[name]()
        return GMap.from_graph(obj.graph, obj.dimension, obj.embeddings)
    p = Path(spec)
    if not p.exists():
        raise CommandError(f"{spec}: no such file")
    from .gmap import io as gio

    ext = p.suffix.lower()
    if ext in (".gmap", ".jba"):
        from .smt import model as _model  # noqa: F401  (reads counterexample values Sym(...))

        return gio.read(p, check=check)
    if ext in (".off", ".obj"):  # point2D when every z is 0 (one parse)
        return gio.read(p, pos_sort="auto")
    from .interop import mesh_formats, read_mesh

    try:
        known = bool(mesh_formats(p))
    except GmapRewriteError as exc:  # no meshio
        known, why = False, f": {exc.message}"
    else:
        why = ""
    if not known:
        raise CommandError(
            f"{spec}: unknown object format {ext!r} (use .off .obj .gmap .jba, or a mesh "
            f"format with the 'mesh' extra){why}"
        )
    return read_mesh(p)  # a known format with bad content: the file's error


def literal_map(M: Any) -> Any:
    """The validated literal :class:`~gmaprewrite.gmap.GMapGraph` of a store."""
    from .gmap import GMapGraph

    return GMapGraph(M.to_graph(), M.n, M.embeddings)


def _number(text: str) -> int | Fraction:
    try:  # ASCII only, within the digit and exponent limits (Fraction("1e50000000") hangs)
        return _limits.exact_number(text.strip())
    except (ValueError, ZeroDivisionError) as exc:
        raise DataError(f"{_limits.clip(text.strip())!r} is not a number ({exc})") from None


def parse_param(text: str, sort: str) -> Any:
    """A parameter value from the command line, in the rule's parameter *sort*.

    ``real``: a number (``2``, ``0.5``, ``1/3``; kept exact); ``point2D`` / ``vector2D`` /
    ``point3D`` / ``vector3D``: comma-separated coordinates (``1,0``); ``color``: a name
    (``red``), ``r,g,b`` in [0, 1] or ``#rrggbb``; any other sort: a Python literal or a
    value constructor read by the safe evaluator of the ``.gmap`` format.

    Examples
    --------
    >>> parse_param("1,-1/2", "vector2D")
    Vector(1, Fraction(-1, 2))
    >>> parse_param("red", "color"), parse_param("0.25", "real")
    (Color(1, 0, 0), Fraction(1, 4))
    """
    from .data import COLOR_NAMES, Color, Point, Vector

    t = text.strip()
    if sort == "real":
        return _number(t)
    if sort in ("point2D", "vector2D", "point3D", "vector3D"):
        parts = [p for p in t.strip("()").split(",")]
        want = 2 if sort.endswith("2D") else 3
        if len(parts) != want:
            raise DataError(f"a {sort} has {want} coordinates, e.g. {','.join(['1'] * want)}")
        nums = [_number(p) for p in parts]
        return (Point if sort.startswith("point") else Vector)(*nums)
    if sort == "color":
        if t.lower() in COLOR_NAMES:
            return COLOR_NAMES[t.lower()]
        if t.startswith("#") and len(t) == 7:
            try:
                return Color(*(Fraction(int(t[k : k + 2], 16), 255) for k in (1, 3, 5)))
            except ValueError:
                pass
        parts = t.strip("()").split(",")
        if len(parts) == 3:
            return Color(*(_number(p) for p in parts))
        raise DataError(f"a color is a name ({', '.join(COLOR_NAMES)}), r,g,b in [0, 1] or #rrggbb")
    from .gmap.codecs import text_to_value

    return text_to_value(t)


def _params(scheme: Any, given: Sequence[str]) -> dict[str, Any]:
    out: dict[str, Any] = {}
    for item in given:
        name, eq, value = item.partition("=")
        name = name.strip().lstrip("$")
        if not eq or not name:
            raise CommandError(f"--param {item!r}: write NAME=VALUE, e.g. --param v=1,0")
        if name in out:
            raise CommandError(
                f"--param {name} is given twice; give each parameter of {scheme.name!r} once"
            )
        if name not in scheme.params:
            known = ", ".join(scheme.params) or "none"
            raise CommandError(
                f"--param {name}: rule {scheme.name!r} has no parameter {name!r} (its parameters: {known})"
            )
        sort = scheme.params[name]
        try:
            out[name] = parse_param(value, sort)
        except (ValueError, GmapRewriteError) as exc:
            msg = exc.message if isinstance(exc, GmapRewriteError) else str(exc)
            raise CommandError(f"--param {name}={value}: not a {sort}: {msg}") from None
    missing = [p for p in scheme.params if p not in out]
    if missing:
        hint = " ".join(f"--param {p}=..." for p in missing)
        sorts = ", ".join(f"{p}: {scheme.params[p]}" for p in missing)
        raise CommandError(f"rule {scheme.name!r} needs {sorts}; add {hint}")
    return out


def _dart(M: Any, text: str) -> int:
    """The dart of ``--at``: a dart name of the object, else a dart index."""
    try:
        return M.dart(text)
    except GmapRewriteError:
        pass
    if text.isdigit() and M.is_dart(int(text)):
        return int(text)
    sample = ", ".join(str(M.name(d)) for d in M.darts()[:8].tolist())
    raise CommandError(f"--at {text}: the object has no dart {text!r} (its darts: {sample}, …)")


def _hooks(rule: Any, M: Any, given: Sequence[str]) -> dict[Hashable, int]:
    """The hook darts of ``--at`` as ``{hook node: dart index}``, for both kinds of rules
    (``NODE=DART`` names a node of the rule's left-hand side)."""
    from . import api

    left = rule.left if api.is_orbit_rule(rule) else rule.L.nodes
    hooks = list(rule.hooks)
    named: dict[Hashable, int] = {}
    plain: list[str] = []
    for item in given:
        for piece in item.split(","):
            piece = piece.strip()
            if not piece:
                continue
            node, eq, dart = piece.partition("=")
            if eq:
                if node not in left:
                    raise CommandError(
                        f"--at {piece}: {node!r} is not a node of L of {rule.name!r}"
                    )
                named[node] = _dart(M, dart)
            else:
                plain.append(piece)
    free = [h for h in hooks if h not in named]
    if plain and len(plain) != len(free):
        raise CommandError(
            f"rule {rule.name!r} has hook(s) {', '.join(map(str, hooks))}: give one dart per "
            f"hook with --at (or NODE=DART); {len(plain)} given"
        )
    for h, d in zip(free, plain):
        named[h] = _dart(M, d)
    if not named:
        raise CommandError(
            f"say where to apply {rule.name!r}: --at DART for its hook(s) "
            f"{', '.join(map(str, hooks))}"
        )
    return named


# -- commands ------------------------------------------------------------------------------------
def _cmd_tour(args: argparse.Namespace) -> int:
    from .tour import run_tour

    report = run_tour(args.out)
    if args.json:
        print(
            json.dumps(
                {
                    "verdicts": dict(report.verdicts),
                    "failures": list(report.failures()),
                    "report": str(report.report),
                    "html": str(report.html),
                },
                indent=2,
                ensure_ascii=False,
            )
        )
        return EXIT_OK if not report.failures() else EXIT_VIOLATION
    width = max((len(k) for k in report.verdicts), default=10)
    for item, verdict in report.verdicts.items():
        print(f"{item:{width}s}  {verdict}")
    print(f"report written to {report.report}")
    print(f"(HTML version: {report.html})")
    return EXIT_OK if not report.failures() else EXIT_VIOLATION


def _cmd_check(args: argparse.Namespace) -> int:
    from . import api

    # file errors first: exit 2 with file:line:col
    rules, where = load_rules_arg(args.rules)
    if args.rule:
        rules = {name: pick_rule(rules, name, where) for name in args.rule}
    report = api.check(rules)
    out = Path(args.out) if args.out is not None else None
    if out is not None and (not args.out.strip() or out.is_file()):
        raise CommandError(f"--out {args.out}: give a folder for the Lemma 2 witness maps")
    # the Lemma 2 warnings' witness maps (.gmap and a picture), as verify writes them
    witnesses = {
        rr.name: lemma2_witnesses(rr.name, rr.overlap, out, pictures=args.pictures)
        for rr in report
        if getattr(rr, "overlap", ())
    }
    written = [f for recs in witnesses.values() for rec in recs for f in rec["files"]]
    if args.json:
        doc = json.loads(report.to_json())
        doc["lemma2_witnesses"] = witnesses
        print(json.dumps(doc, indent=2, ensure_ascii=False))
        return EXIT_OK if report.safe else EXIT_VIOLATION
    print(str(report))
    for f in written:
        print(f"written {f}")
    harmful = sum(rec["harmful"] for recs in witnesses.values() for rec in recs)
    if out is None and harmful:
        print("(the witness maps of the harmful overlaps: check --out DIR writes them)")
    return EXIT_OK if report.safe else EXIT_VIOLATION


def _cmd_apply(args: argparse.Namespace) -> int:
    """``apply``: :func:`gmaprewrite.apply` for both kinds of rules (``--unchecked`` is
    ``check=False``), in place on the object's store; the input is validated once."""
    from . import api
    from .errors import MatchError, NotAGMapError, UnsafeRuleError

    out = _output_path(args.output)  # a bad -o is bad input: exit 2 before any work
    rules, where, _orbit = load_any_rules_arg(args.rules)
    rule = pick_rule(rules, args.rule, where)
    orbit = api.is_orbit_rule(rule)
    M = load_object(args.object)
    _same_dimension(args, rule, M.n, "orbit rule" if orbit else "rule")
    broken = M.validate(limit=20)
    if broken:
        raise CommandError(
            f"{args.object}: not a valid embedded G-map: "
            + str(NotAGMapError("Def 4 / Def 5 fail", broken))
        )
    if orbit:
        from .orbitrules import for_map

        typed = for_map(rule, M.embeddings)  # parameters in the map's sorts (point3D on 3D maps)
    else:
        typed = rule
    params = _params(typed, args.param)
    hooks = _hooks(rule, M, args.at)
    at = _at({h: M.name(d) for h, d in hooks.items()})
    squares = None
    darts_before = len(M)
    try:
        if out is not None and args.squares and output_kind(out) == "picture":
            # the two DPO squares exist only for the literal construction: built first
            squares = _squares(rule, M, hooks, params)
        app = api.apply(rule, M, hooks, params, check=not args.unchecked)
    except MatchError as exc:
        message = f"{rule.name} does not match at {at}: {exc}"
        print(f"gmaprewrite: {message}", file=sys.stderr)
        return _json_failure(args, EXIT_VIOLATION, message, exc)
    except UnsafeRuleError as exc:  # refused by the checks: the option that skips them
        message = f"{rule.name} cannot be applied at {at}: {exc}"
        print(f"gmaprewrite: {message}\n(use --unchecked to apply it anyway)", file=sys.stderr)
        return _json_failure(args, EXIT_VIOLATION, message, exc)
    except GmapRewriteError as exc:
        message = f"{rule.name} cannot be applied at {at}: {exc}"
        print(f"gmaprewrite: {message}", file=sys.stderr)
        return _json_failure(args, EXIT_VIOLATION, message, exc)
    facts = {
        "rule": rule.name,
        "at": {str(h): _jsonable(M.name(d)) for h, d in hooks.items()},
        "darts": len(M),
        "cells": [int(c) for c in M.cell_counts()],
        "added": len(app.created),
        "removed": len(app.deleted),
        "relabelled": app.relabelled,
    }
    if not args.json:
        parts = [f"{facts['darts']} darts", f"cells {tuple(facts['cells'])}"]
        if app.created:
            parts.append(f"{len(app.created)} added")
        if app.deleted:
            parts.append(f"{len(app.deleted)} removed")
        if app.relabelled is not None:
            parts.append(f"{app.relabelled} darts relabelled")
        print(f"{rule.name} applied at {at}: " + ", ".join(parts))
    del darts_before
    if out is not None:
        facts["written"] = _write_output(args, M if squares is None else squares, out)
    if args.json:
        print(json.dumps(facts, indent=2, ensure_ascii=False))
    return EXIT_OK


def _jsonable(x: Any) -> Any:
    """A dart name as JSON: ints and strings as they are, anything else as its text."""
    if isinstance(x, (int, str)) and not isinstance(x, bool):
        return x
    return str(x)


def _squares(rule: Any, M: Any, hooks: Mapping[Hashable, int], params: Mapping[str, Any]) -> Any:
    """The literal derivation (two DPO squares) of *rule* at *hooks* on *M* (unchanged)."""
    from . import api
    from .gmap import GMapGraph

    G = GMapGraph(M.to_graph(), M.n, M.embeddings)
    named = {h: M.name(d) for h, d in hooks.items()}
    if api.is_orbit_rule(rule):
        from .orbitrules import apply_unfolded

        return apply_unfolded(rule, G, named, params).derivation
    from .checks import apply_checked

    return apply_checked(rule, G, named, params, unchecked=True).application.derivation


def _output_path(text: str | None) -> Path | None:
    """``-o``: ``None`` when absent; the empty name and unknown formats are bad input."""
    if text is None:
        return None
    if not text.strip():
        raise CommandError("-o '': the output file name is empty")
    out = Path(text)
    output_kind(out)
    if out.is_dir():
        raise CommandError(f"-o {text}: is a folder, not a file to write")
    try:  # a missing folder is bad input before any work, not after it
        check_output_path(out)
    except GmapRewriteError as exc:
        raise CommandError(f"-o {exc.message}") from None
    return out


def _write_output(args: argparse.Namespace, obj: Any, out: Path) -> str:
    """Write *obj* (the map, or a derivation for ``--squares``) to *out* atomically —
    an object file or a picture by the extension; say so, and say when an existing file
    was replaced."""
    from . import api

    existed = out.exists()
    if output_kind(out) == "picture":
        from . import draw

        draw.save(obj, out, dpi=args.dpi, width=args.size)
    else:
        api.write(obj, out)
    note = " (replaced the previous file)" if existed else ""
    if not getattr(args, "json", False):
        print(f"written to {out}{note}")
    return str(out)


def _same_dimension(args: argparse.Namespace, rule: Any, n: int, kind: str) -> None:
    """``apply`` refuses a rule of another dimension than the object's, first."""
    from .errors import DimensionError, check_dimension

    try:
        check_dimension(rule.name, rule.dimension, n, kind=kind)
    except DimensionError as exc:
        raise CommandError(f"{args.object}: {exc.message}") from None


def _at(hooks: Mapping[Hashable, Hashable]) -> str:
    if len(hooks) == 1:
        return str(next(iter(hooks.values())))
    return ", ".join(f"{k}={v}" for k, v in hooks.items())


OBJECT_OUTPUTS = (".gmap", ".off", ".obj", ".jba")
PICTURE_OUTPUTS = (".svg", ".png", ".pdf")


def _mesh_outputs() -> tuple[str, ...]:
    """The extensions meshio writes (none when meshio is not installed)."""
    try:
        import meshio
    except ImportError:  # pragma: no cover - depends on the installation
        return ()
    ours = OBJECT_OUTPUTS + PICTURE_OUTPUTS  # written by gmaprewrite itself
    return tuple(sorted(e for e in meshio.extension_to_filetypes if e not in ours))


def output_kind(out: Path) -> str:
    """``"picture"``, ``"object"`` or ``"mesh"`` for ``apply -o OUT``, from its extension;
    a :class:`CommandError` listing the accepted formats otherwise (checked before any
    work is done).

    Examples
    --------
    >>> output_kind(Path("x.png")), output_kind(Path("x.gmap"))
    ('picture', 'object')
    >>> output_kind(Path("x.weird"))
    Traceback (most recent call last):
    ...
    gmaprewrite.cli.CommandError: -o x.weird: unknown output format '.weird'; accepted: .gmap .off .obj .jba (objects), .svg .png .pdf (pictures), ...
    """
    ext = out.suffix.lower()
    if ext in PICTURE_OUTPUTS:
        return "picture"
    if ext in OBJECT_OUTPUTS:
        return "object"
    meshes = _mesh_outputs()
    name = out.name.lower()
    if ext and any(name.endswith(m) for m in meshes):
        return "mesh"
    mesh_text = (
        f"{' '.join(meshes)} (meshes, via meshio)"
        if meshes
        else "other mesh formats with the 'mesh' extra (meshio)"
    )
    what = f"unknown output format {ext!r}" if ext else "no extension"
    raise CommandError(
        f"-o {out}: {what}; accepted: {' '.join(OBJECT_OUTPUTS)} (objects), "
        f"{' '.join(PICTURE_OUTPUTS)} (pictures), {mesh_text}"
    )


def _cmd_verify(args: argparse.Namespace) -> int:
    if args.max_darts < 1:
        raise CommandError(
            f"--max-darts {args.max_darts}: the bound on the darts of the maps must be a "
            "positive integer, e.g. --max-darts 16"
        )
    _refuse_absurd_bounds(args)
    if not args.out.strip() or Path(args.out).is_file():
        raise CommandError(  # before the search, as check --out (it used to fail after it)
            f"--out {args.out}: give a folder for the counterexamples (not an existing file)"
        )
    if (
        args.scheduler is not None
        and args.scheduler not in ("threads", "processes")
        and ("://" not in args.scheduler)
    ):
        raise CommandError(
            f"--scheduler {args.scheduler}: accepted: 'threads', 'processes' (a local Dask "
            "cluster) or the address of a Dask cluster such as tcp://host:8786"
        )
    if args.timeout is not None and not 0 < args.timeout <= VERIFY_MAX_TIMEOUT:
        raise CommandError(  # inf or 1e308 overflowed the process pool's wait (exit 3)
            f"--timeout {args.timeout:g}: give a positive number of seconds per rule, at most "
            f"{VERIFY_MAX_TIMEOUT:g} (omit --timeout for the default of 60 s)"
        )
    rules, where, orbit = load_any_rules_arg(args.rules)
    chosen = [pick_rule(rules, args.rule, where)] if args.rule else list(rules.values())
    if args.max_orbit is not None and not orbit:
        raise CommandError(
            f"--max-orbit {args.max_orbit}: only for orbit-rule files (.orules); a rule scheme "
            "has a fixed pattern, bounded by --max-darts alone"
        )
    if args.max_orbit is not None and args.max_orbit < 1:
        raise CommandError(
            f"--max-orbit {args.max_orbit}: the bound on the hook orbit must be a positive "
            "integer, e.g. --max-orbit 4"
        )
    if args.dim is not None:
        # a rule scheme of dimension n applies to n-G-maps only: another --dim is bad input
        wrong = [s for s in chosen if getattr(s, "dimension", args.dim) != args.dim]
        if wrong:
            by_dim: dict[int, list[str]] = {}
            for s in wrong:
                by_dim.setdefault(s.dimension, []).append(repr(s.name))
            parts = []
            for k, names in sorted(by_dim.items()):
                shown = ", ".join(names[:5]) + (
                    f" and {len(names) - 5} more" if len(names) > 5 else ""
                )
                word = "rule" if len(names) == 1 else "rules"
                verb = "has" if len(names) == 1 else "have"
                parts.append(f"{word} {shown} {verb} dimension {k}")
            dims = {s.dimension for s in chosen}
            fix = (
                f"use --dim {dims.pop()} or omit --dim"
                if len(dims) == 1
                else "omit --dim: each rule is verified in its own dimension"
            )
            raise CommandError(
                f"--dim {args.dim}: "
                + "; ".join(parts)
                + f" (a rule scheme applies to G-maps of its own dimension only); {fix}"
            )
    _refuse_memory(args, chosen, orbit)
    if orbit and args.max_orbit is not None and args.max_orbit > 4:
        t = args.timeout if args.timeout is not None else VERIFY_TIMEOUT
        print(
            f"note: --max-orbit {args.max_orbit}: the hook-orbit shapes to unfold grow "
            "exponentially with the bound (every map of up to that many darts for a ⟨0 1 2⟩ "
            f"hook); each rule is stopped after {t:g} s (--timeout)",
            file=sys.stderr,
        )
    if getattr(args, "workers", None) or getattr(args, "scheduler", None):
        return _verify_on_dask(args, chosen, orbit)
    if orbit:
        return _verify_in_worker(args, chosen, lambda rule: _verify_orbit_rule(args, rule))
    return _verify_in_worker(args, chosen, lambda scheme: _verify_scheme(args, scheme))


def _verify_task(
    spec: dict[str, Any], name: str, orbit: bool
) -> tuple[str, str, int, float, dict[str, Any]]:
    """One rule's ``verify`` as a Dask task: the rule travels by file and name (re-read
    here), what it prints and its ``--json`` record are returned."""
    import io
    from contextlib import redirect_stderr, redirect_stdout

    args = argparse.Namespace(**spec)
    rule = load_any_rules_arg(args.rules)[0][name]
    out, err = io.StringIO(), io.StringIO()
    with redirect_stdout(out), redirect_stderr(err):
        one = _verify_orbit_rule if orbit else _verify_scheme
        code, seconds, rec = one(args, rule)
    return out.getvalue(), err.getvalue(), code, seconds, rec


def _verify_on_dask(args: argparse.Namespace, chosen: Sequence[Any], orbit: bool) -> int:
    """``--workers`` / ``--scheduler``: each rule a task of the campaign runner's Dask
    cluster (:func:`gmaprewrite.smt.campaign.run_campaign`'s schedulers); the output in
    rule order.  The time-out is the solver's (a task is not killed at ``--timeout`` as
    in the one-worker path).  The rules file and ``--out`` are read and written by the
    workers: on a remote cluster they are paths of its (shared) file system."""
    from .smt.campaign import _client
    from .smt.progress import each_with_progress, progress_printer

    spec = {k: v for k, v in vars(args).items() if k != "func"}
    client, close = _client(args.scheduler, args.workers)
    worst = EXIT_OK
    records: list[dict[str, Any]] = []
    checking = 0.0
    try:
        futs = [client.submit(_verify_task, spec, r.name, orbit, pure=False) for r in chosen]
        with progress_printer("verify", enabled=None if len(chosen) > 1 else False) as bar:
            pairs = list(zip(futs, chosen))
            for fut, _rule in each_with_progress(pairs, bar, name=lambda p: p[1].name):
                text, err, code, seconds, rec = fut.result()
                fut.release()
                seconds = round(seconds, 2)
                checking += seconds
                rec["checking_seconds"] = seconds
                records.append(rec)
                bar.write(err, sys.stderr)
                worst = max(worst, code)
                if not args.json:
                    bar.write(text)
                    bar.write(f"  time: {seconds:.2f} s checking\n")
    finally:
        close()
    if args.json:
        _print_verify_json(args, records, worst, checking=checking)
    return worst


def _print_verify_json(
    args: argparse.Namespace,
    records: list[dict[str, Any]],
    worst: int,
    *,
    checking: float,
    wall: float | None = None,
) -> None:
    """``verify --json``: one document, the rules' records (:func:`verdict_record`,
    with their checking and wall seconds as the text prints them) and the totals."""
    doc: dict[str, Any] = {
        "rules_file": args.rules,
        "max_darts": args.max_darts,
        "timeout": args.timeout if args.timeout is not None else VERIFY_TIMEOUT,
        "rules": records,
        "total": {
            "rules": len(records),
            "checking_seconds": round(checking, 2),
            "wall_seconds": None if wall is None else round(wall, 2),
        },
        "exit": worst,
    }
    print(json.dumps(doc, indent=2, ensure_ascii=False))


#: ``verify``'s time-out per rule when ``--timeout`` is not given (seconds).
VERIFY_TIMEOUT = 60.0
#: the largest ``--timeout`` (seconds, about 11 days): the OS waits at most 2³¹ ms.
VERIFY_MAX_TIMEOUT = 1e6
#: the largest ``--max-orbit`` (:data:`gmaprewrite.orbitrules.bounded.MAX_ORBIT`).
VERIFY_MAX_ORBIT = 16
#: the largest ``--max-memory`` (MB, 10 TB): the operating system's memory limit of the
#: worker is a C long of bytes (1e300 overflowed it: the worker died without an answer).
VERIFY_MAX_MEMORY_MB = 1e7
#: the most ``--workers`` of a local Dask cluster (a larger cluster: ``--scheduler ADDR``).
VERIFY_MAX_WORKERS = 64


def _refuse_absurd_bounds(args: argparse.Namespace) -> None:
    """Refuse up front (exit 2) the bounds of ``verify`` that could never finish or
    overflow the operating system's limits, naming the option, its limit and the fix
    (``--max-darts`` is bounded by its memory estimate, :func:`_refuse_memory`)."""
    k = args.max_orbit
    if k is not None and k > VERIFY_MAX_ORBIT:
        raise CommandError(
            f"--max-orbit {k}: at most {VERIFY_MAX_ORBIT} (the hook-orbit shapes grow "
            "exponentially with the bound: a ⟨0 1 2⟩ hook already has 2796 shapes of at most "
            "8 darts); give --max-orbit 4 (the default) to 8"
        )
    mem = args.max_memory
    if not 0 < mem <= VERIFY_MAX_MEMORY_MB:  # also NaN
        raise CommandError(
            f"--max-memory {mem:g}: give a positive number of MB, at most "
            f"{VERIFY_MAX_MEMORY_MB:g} (omit --max-memory for the default of 4096 MB)"
        )
    w = getattr(args, "workers", None)
    if w is not None and w > VERIFY_MAX_WORKERS:
        raise CommandError(
            f"--workers {w}: at most {VERIFY_MAX_WORKERS} workers on a local Dask cluster; "
            "give fewer (one per core is enough), or run a cluster and pass --scheduler ADDR"
        )


def _refuse_memory(args: argparse.Namespace, chosen: Sequence[Any], orbit: bool) -> None:
    """Refuse, before any work, a bound whose estimated memory exceeds ``--max-memory``."""
    from .errors import SolverError
    from .smt.limits import check_memory

    for rule in chosen:
        n = rule.dimension if args.dim is None or orbit else args.dim
        L = getattr(rule, "L", None)
        size = max(args.max_darts, len(L.nodes) if L is not None else 0)
        try:
            check_memory(size, n, len(getattr(rule, "embeddings", ())), args.max_memory)
        except SolverError as exc:
            raise CommandError(
                f"--max-darts {args.max_darts}: {rule.name}: {exc.message}"
            ) from None


def _verify_in_worker(
    args: argparse.Namespace, chosen: Sequence[Any], one: Callable[[Any], tuple[int, float]]
) -> int:
    """Run ``one(rule)`` for each rule in one worker process (shared caches: the
    axioms are built once per bound), each stopped at ``--timeout`` seconds whatever
    it is doing (encoding included); print what each printed, its checking and wall
    time, and the total."""
    import gc
    import io
    from contextlib import redirect_stderr, redirect_stdout

    from .smt.limits import Stopped, run_each
    from .smt.progress import progress_printer

    timeout = args.timeout if args.timeout is not None else VERIFY_TIMEOUT

    def job(rule: Any) -> Callable[[], tuple[str, str, int, float, dict[str, Any]]]:
        def run() -> tuple[str, str, int, float, dict[str, Any]]:
            out, err = io.StringIO(), io.StringIO()
            with redirect_stdout(out), redirect_stderr(err):
                code, seconds, rec = one(rule)
            # the previous rule's solvers and encodings sit in reference cycles: left to
            # the cyclic collector they slow Z3 down on the next rules (3× on a whole
            # library file), so they are collected now (~0.05 s)
            gc.collect()
            return out.getvalue(), err.getvalue(), code, seconds, rec

        return run

    worst = EXIT_OK
    wall = checking = 0.0
    records: list[dict[str, Any]] = []
    say = not args.json
    # a bar with ETA on a terminal for several rules (smt.progress), silent otherwise
    with progress_printer("verify", enabled=None if len(chosen) > 1 else False) as bar:
        for k, res, took in run_each(
            [job(r) for r in chosen], timeout=timeout, memory_mb=args.max_memory
        ):
            rule = chosen[k]
            bar(f"[{k + 1}/{len(chosen)}] {rule.name}")
            took = round(took, 2)  # the text and --json print the same figures
            wall += took
            if isinstance(res, Stopped):
                records.append(
                    {
                        "rule": rule.name,
                        "verdict": "stopped",
                        "summary": str(res),
                        "reason": res.reason,
                        "exit": EXIT_VIOLATION,
                        "checking_seconds": None,
                        "wall_seconds": took,
                    }
                )
                if say:
                    bar.write(f"{rule.name}: {res}\n  time: stopped, {took:.2f} s wall\n")
                worst = max(worst, EXIT_VIOLATION)  # inconclusive is never a pass
                continue
            text, err, code, seconds, rec = res
            seconds = round(seconds, 2)
            rec.update(checking_seconds=seconds, wall_seconds=took)
            records.append(rec)
            bar.write(err, sys.stderr)
            checking += seconds
            worst = max(worst, code)
            if say:
                bar.write(text)
                bar.write(f"  time: {seconds:.2f} s checking, {took:.2f} s wall\n")
    if args.json:
        _print_verify_json(args, records, worst, checking=checking, wall=wall)
    elif len(chosen) > 1:
        print(
            f"{len(chosen)} rules verified in {wall:.2f} s wall ({checking:.2f} s checking; "
            f"each rule stopped at {timeout:g} s)"
        )
    return worst


def _verify_scheme(args: argparse.Namespace, scheme: Any) -> tuple[int, float, dict[str, Any]]:
    """``verify`` of one rule scheme (in the worker): the verdict, the counterexample's
    files, the Lemma 2 warnings; ``(exit code, checking seconds, record)`` — the record
    is what ``--json`` prints for the rule (:func:`verdict_record`)."""
    from .smt import Counterexample, Unknown, find_counterexample

    out = Path(args.out)
    # the rule as applied: a match apply refuses (a harmful Lemma 2 overlap) is the
    # Lemma 2 warning below, not a failure (smt.schemes.scheme_counterexample)
    kw: dict[str, Any] = {
        "max_darts": args.max_darts,
        "max_memory_mb": args.max_memory,
        "applied": True,
    }
    if args.dim is not None:
        kw["dim"] = args.dim
    if args.timeout is not None:
        kw["timeout"] = args.timeout
    result = find_counterexample(scheme, **kw)
    print(f"{scheme.name}: {result}")
    code = EXIT_OK
    rec = verdict_record(scheme.name, result)
    if isinstance(result, Counterexample):
        code = EXIT_VIOLATION
        files = save_counterexample(result, out, scheme.name, pictures=args.pictures)
        rec["files"] = [str(f) for f in files]
        for f in files:
            print(f"  written {f}")
    elif isinstance(result, Unknown):
        code = EXIT_VIOLATION  # inconclusive is never a pass
    rec["lemma2"] = _overlap_warnings(scheme, out, pictures=args.pictures)
    rec["exit"] = code
    return code, float(getattr(result, "seconds", 0.0)), rec


_json_value = json_value  # dart names, arcs (tuples), numbers as JSON values


def _json_map(G: Any) -> dict[str, Any]:
    """A counterexample's G-map as JSON: its darts and its links ``[i, u, v]`` (each
    i-link once, ``u = v`` for a loop), dart names as they are."""
    links = []
    seen = set()
    for _a, u, v, i in G.arc_items():
        key = (i, *sorted((u, v), key=repr))
        if key not in seen:
            seen.add(key)
            links.append([_json_value(i), _json_value(key[1]), _json_value(key[2])])
    return {"darts": [_json_value(d) for d in G.nodes], "links": links}


def verdict_record(name: str, result: Any) -> dict[str, Any]:
    """A verdict of :mod:`gmaprewrite.smt` as JSON values (``verify --json``): numbers,
    lists and dart names (:func:`_json_value`), never reprs; ``summary`` is the line the
    text prints.

    Examples
    --------
    >>> from gmaprewrite.smt import Proved
    >>> verdict_record("red_face", Proved(32, 0.123, "bounded"))
    {'rule': 'red_face', 'verdict': 'proved', 'summary': 'Proved up to 32 darts (bounded, 0.12 s)', 'seconds': 0.12, 'bound': 32, 'method': 'bounded', 'note': ''}
    """
    kind = getattr(result, "kind", "unknown")
    rec: dict[str, Any] = {
        "rule": name,
        "verdict": kind,
        "summary": str(result).splitlines()[0],
        "seconds": round(float(getattr(result, "seconds", 0.0)), 2),
    }
    if kind == "proved":
        rec.update(bound=result.bound, method=result.method, note=result.note)
    elif kind == "unknown":
        rec["reason"] = result.reason
    else:
        rec.update(
            check=result.check,
            stage=result.stage,
            darts=result.darts,
            bound=result.bound,
            match={str(k): _json_value(v) for k, v in result.match.node_map.items()},
            G=_json_map(result.G),
            H=None if result.H is None else _json_map(result.H),
            violations=[
                {
                    "condition": v.condition,
                    "clause": v.clause,
                    "message": v.message,
                    "elements": [_json_value(e) for e in v.elements],
                }
                for v in result.violations
            ],
            files=[],
        )
    return rec


def _overlap_warnings(
    scheme: Any, out: Path, *, pictures: bool = True, max_orbit: int | None = None
) -> list[dict[str, Any]]:
    """The Lemma 2 warnings of ``verify``, one line per embedding whose L-orbits can
    overlap.  A harmful overlap (different terms meet in one orbit: ``apply`` refuses
    such matches, and the verdict above does not count them: it searched the rule as
    applied) is a warning, and its witness map is written like a counterexample
    (``.gmap`` and a picture); harmless ones (``apply`` accepts them, Theorem 4 still
    holds, the verdict covers them) are only counted.  A warning is not a failure.
    An orbit rule (*max_orbit* given): the risks of its unfoldings on every hook orbit
    of at most that many darts, as ``check`` lists them.  Returns one record per
    embedding (``verify --json``)."""
    from .checks.overlap import overlap_risks
    from .orbitrules.bounded import orbit_overlap_risks

    risks = overlap_risks(scheme) if max_orbit is None else orbit_overlap_risks(scheme, max_orbit)
    records = lemma2_witnesses(scheme.name, risks, out, pictures=pictures)
    for rec in records:
        name, pairs, bad = rec["embedding"], rec["pairs"], rec["harmful"]
        if not bad:
            print(
                f"  Lemma 2 {name}: {pairs} pair(s) of orbits can overlap, all harmless "
                "(the merged orbit keeps one term): apply accepts those matches"
            )
            continue
        print(
            f"  Lemma 2 {name}: {bad} of {pairs} pair(s) of orbits can overlap "
            f"harmfully (apply refuses those matches), e.g. {rec['example']}"
        )
        for f in rec["files"]:
            print(f"  written {f}")
    return records


def lemma2_witnesses(
    rule_name: str, risks: Sequence[Any], out: Path | None, *, pictures: bool = True
) -> list[dict[str, Any]]:
    """Per embedding of *risks* (:class:`~gmaprewrite.checks.overlap.OverlapRisk`): how
    many pairs of L-orbits can overlap, how many harmfully, one harmful example, and —
    when *out* is a folder — the files of the first harmful witness map written there
    (``RULE-overlap-EMB-V-W.gmap`` and ``.png``, :func:`save_witness`).  Shared by
    ``verify`` and ``check --out``; ``pictures=False`` (``--no-pictures``) writes the
    ``.gmap`` only."""
    by_emb: dict[str, list[Any]] = {}
    for r in risks:
        by_emb.setdefault(r.embedding.name, []).append(r)
    records = []
    for name, mine in by_emb.items():
        bad = [r for r in mine if r.harmful]
        rec: dict[str, Any] = {
            "embedding": name,
            "pairs": len(mine),
            "harmful": len(bad),
            "example": bad[0].message() if bad else None,
            "files": [],
        }
        W = next((r for r in bad if r.witness is not None), None)
        if W is not None and out is not None:
            tag = "-".join(str(x) for x in (name, *W.nodes))
            files = save_witness(W.witness, out, f"{rule_name}-overlap-{tag}", pictures=pictures)
            rec["files"] = [str(f) for f in files]
        records.append(rec)
    return records


def save_witness(W: Any, out: Path, name: str, *, pictures: bool = True) -> list[Path]:
    """Write an overlap witness (a :class:`~gmaprewrite.gmap.GMapGraph`) into *out* as
    ``NAME.gmap`` and (unless ``pictures=False``) ``NAME.png``, as counterexamples are
    written."""
    from .gmap import io as gio
    from .gmap.store import GMap

    out.mkdir(parents=True, exist_ok=True)
    p = out / f"{name}.gmap"
    gio.write(GMap.from_graph(W.graph, W.dimension, W.embeddings), p)
    if not pictures:
        return [p]
    from . import draw  # matplotlib: only when a picture is written

    pic = out / f"{name}.png"
    draw.save(W.graph, pic, title=f"{name}: overlap witness")
    return [p, pic]


def _verify_orbit_rule(args: argparse.Namespace, rule: Any) -> tuple[int, float, dict[str, Any]]:
    """``verify`` for one orbit rule: :func:`gmaprewrite.orbitrules.bounded.bounded_check`
    (Theorem 1 on the unfolding of every hook-orbit shape up to ``--max-orbit`` darts,
    and Z3 on maps of at most ``--max-darts`` darts); a counterexample is replayed
    literally and written as for rule schemes, with the picture of its derivation.

    The number of hook-orbit shapes grows exponentially with ``--max-orbit`` (for a
    ⟨0 1 2⟩ hook, every 2-G-map of up to that many darts); like everything else the
    rule is stopped at ``--timeout``."""
    import time
    from types import SimpleNamespace

    from .orbitrules.bounded import bounded_check

    t0 = time.perf_counter()
    out = Path(args.out)
    worst = EXIT_OK
    k = args.max_orbit if args.max_orbit is not None else 4
    kw: dict[str, Any] = {"max_darts": args.max_darts}
    if args.timeout is not None:
        kw["timeout"] = args.timeout
    rep = bounded_check(rule, k, smt=True, **kw)
    unknown = [r for r in rep.results if getattr(r.verdict, "kind", "") == "unknown"]
    print(str(rep))
    rec: dict[str, Any] = {
        "rule": rule.name,
        "verdict": (
            ("counterexample" if rep.counterexample is not None else "failed")
            if not rep.ok
            else ("unknown" if unknown else "proved")
        ),
        "summary": str(rep).splitlines()[0],
        "max_orbit": k,
        "shapes": len(rep.results),
        "undecided": len(unknown),
        "files": [],
    }
    if unknown and rep.ok:
        print(f"  {len(unknown)} shape(s) undecided by Z3 (time-out): not proved")
    cex = rep.counterexample
    if not rep.ok:
        worst = EXIT_VIOLATION
    elif unknown and worst == EXIT_OK:
        worst = EXIT_VIOLATION  # inconclusive is never a pass
    if cex is not None:
        G = cex.G
        flat = SimpleNamespace(G=G.graph, embeddings=G.embeddings, dimension=G.dimension)
        flat.H = cex.H.graph if hasattr(cex.H, "graph") else cex.H
        files = save_counterexample(flat, out, rule.name, pictures=args.pictures)
        hooks = out / f"{rule.name}-counterexample-hooks.txt"
        hooks.write_text("".join(f"{h} {d!r}\n" for h, d in cex.hooks.items()), encoding="utf-8")
        files.append(hooks)
        if args.pictures:
            files.append(cex.draw(out / f"{rule.name}-counterexample-derivation.png"))
        rec["files"] = [str(f) for f in files]
        for f in files:
            print(f"  written {f}")
    if rule.embeddings:
        consistent = _verify_orbit_consistency(args, rule, k, out)
        rec["embedding"] = "proved" if consistent == EXIT_OK else "not proved"
        worst = max(worst, consistent)
    rec["lemma2"] = _overlap_warnings(rule, out, pictures=args.pictures, max_orbit=k)
    rec["exit"] = worst
    return worst, time.perf_counter() - t0, rec


def _verify_orbit_consistency(args: argparse.Namespace, rule: Any, k: int, out: Path) -> int:
    """The embedding half of ``verify`` for an orbit rule:
    :func:`gmaprewrite.orbitrules.bounded.verify_consistency` with Z3 on the unfolding of
    every hook-orbit shape; shapes that cannot be unfolded without a match (gathers) and
    time-outs are reported as not proved (exit 1), never as a pass."""
    from .orbitrules.bounded import verify_consistency

    kw: dict[str, Any] = {"max_darts": args.max_darts}
    if args.timeout is not None:
        kw["timeout"] = args.timeout
    # the rule as applied: harmful overlaps are refused (the Lemma 2 lines), not failures
    rep = verify_consistency(rule, k, smt=True, applied=True, **kw)
    print(str(rep))
    code = EXIT_OK if rep.ok else EXIT_VIOLATION
    open_ = [r for r in rep.results if getattr(r.verdict, "kind", "") == "unknown"]
    if open_:
        reasons = sorted({str(getattr(r.verdict, "reason", "")) for r in open_})
        print(f"  {len(open_)} shape(s) not proved: " + "; ".join(reasons)[:300])
        code = EXIT_VIOLATION
    for r in rep.results:
        if getattr(r.verdict, "kind", "") == "counterexample":
            print("  " + str(r.verdict).replace("\n", "\n  "))
            name = f"{rule.name}-embedding-{r.size}"
            for f in save_counterexample(r.verdict, out, name, pictures=args.pictures):
                print(f"  written {f}")
            break
    return code


def save_counterexample(result: Any, out: Path, name: str, *, pictures: bool = True) -> list[Path]:
    """Write a :class:`~gmaprewrite.smt.Counterexample` into *out*: its map G as a
    ``.gmap`` file, with its embeddings, and (unless ``pictures=False``:
    ``--no-pictures``) pictures of G and of the replayed result H (when the replay
    produced one).

    Values of the solver's uninterpreted sorts are written as
    ``Sym(sort='color', index=0)`` (read back by gmaprewrite once
    :mod:`gmaprewrite.smt` is imported, as the command line does), so the file keeps the
    labels that make the counterexample — e.g. the two colours of Fig 35.  An embedding
    with a value that has no text form is left out of the file, and a line on stderr
    says which one and why.
    """
    from .category.labels import Labels
    from .errors import DataError, EmbeddingError
    from .gmap import io as gio
    from .gmap.codecs import value_to_text
    from .gmap.store import GMap

    out.mkdir(parents=True, exist_ok=True)
    files: list[Path] = []
    p = out / f"{name}-counterexample.gmap"
    G = result.G
    kept, dropped = [], []
    for e in result.embeddings:
        try:
            for _d, lab in G.node_items():
                if isinstance(lab, Labels) and lab.get(e.name) is not None:
                    value_to_text(lab[e.name])
        except (DataError, EmbeddingError) as exc:
            dropped.append((e, exc.message))
        else:
            kept.append(e)
    if dropped:
        names = [e.name for e, _ in dropped]
        G = G.with_node_labels(
            {d: lab.drop(*names) for d, lab in G.node_items() if isinstance(lab, Labels)}
        )
    gio.write(GMap.from_graph(G, result.dimension, kept), p)
    rest = (
        f"the file keeps {', '.join(e.name for e in kept)}"
        if kept
        else "the file keeps the topology only"
    )
    for e, why in dropped:
        print(
            f"gmaprewrite: {p}: the counterexample's {e.name} values cannot be written "
            f"({why}); {rest}",
            file=sys.stderr,
        )
    files.append(p)
    if not pictures:
        return files
    from . import draw  # matplotlib: only when a picture is written

    for tag, graph in (("G", result.G), ("H", result.H)):
        if graph is None:
            continue
        pic = out / f"{name}-counterexample-{tag}.png"
        draw.save(graph, pic, title=f"{name}: counterexample {tag}")
        files.append(pic)
    return files


def _pictures_flag(p: argparse.ArgumentParser, what: str) -> None:
    """``--no-pictures``: write the ``.gmap`` files of *what* without their ``.png``
    (drawing loads matplotlib and costs about a second per run; a campaign hunting
    counterexamples in bulk does not need it)."""
    p.add_argument(
        "--no-pictures",
        dest="pictures",
        action="store_false",
        help=f"write the .gmap files of {what} without their .png pictures (faster)",
    )


def _picture_options(p: argparse.ArgumentParser) -> None:
    """``--dpi`` and ``--size`` of the commands that write pictures."""
    p.add_argument(
        "--dpi", type=_positive_int, default=100, help="pixels per inch of a .png (default 100)"
    )
    p.add_argument(
        "--size",
        type=_positive_float,
        metavar="INCHES",
        help="the picture's width in inches (texts keep their size: larger reads easier)",
    )


def _positive_int(text: str) -> int:
    value = int(text)
    if value <= 0:
        raise argparse.ArgumentTypeError(f"must be a positive number, not {text}")
    return value


def _positive_float(text: str) -> float:
    value = float(text)
    if not value > 0:
        raise argparse.ArgumentTypeError(f"must be a positive number, not {text}")
    return value


def _cmd_draw(args: argparse.Namespace) -> int:
    from . import api, draw

    out = _output_path(args.output)
    assert out is not None
    draw._common.picture_format(out)  # bad extension: exit 2 before any work
    target = args.file
    is_rules = target.endswith((RULE_SUFFIX, ORULE_SUFFIX)) or (
        not Path(target).exists() and not target.startswith("example:")
    )
    opts: dict[str, Any] = {}
    if is_rules:
        rules, where = load_rules_arg(target)
        rule = pick_rule(rules, args.rule, where)
        if not api.is_orbit_rule(rule):
            if args.on or args.at:
                raise CommandError("--on and --at only go with an orbit-rule file (.orules)")
            fig = api.draw(rule, names=not args.no_names)
        else:
            if not args.on:
                raise CommandError(
                    f"{rule.name!r} is an orbit rule: its nodes stand for whole orbits, so it "
                    "is drawn through its unfolding at a match — add --on OBJECT_FILE --at DART "
                    f"(e.g. draw {target} {rule.name} --on example:two_faces --at a -o x.svg); "
                    "objects and rule schemes (.rules) are drawn as they are"
                )
            M = load_object(args.on)
            hooks = _hooks(rule, M, args.at)
            fig = api.draw(rule, on=M, at=hooks, names=not args.no_names)
    else:
        if args.rule:
            raise CommandError(f"{target} is an object: RULE only goes with a rule file")
        if args.on or args.at:
            raise CommandError("--on and --at only go with an orbit-rule file (.orules)")
        M = load_object(target)
        G = M.to_graph()
        if args.quotient:
            try:
                emb = M.embedding(args.quotient)
            except GmapRewriteError:
                known = ", ".join(e.name for e in M.embeddings) or "none"
                raise CommandError(
                    f"--quotient {args.quotient}: the object has no such embedding (it has: {known})"
                ) from None
            fig = draw.draw_quotient(G, emb, names=not args.no_names)
        elif args.style == "graph":
            fig = draw.draw_graph(G, names=not args.no_names, topological=True)
        else:
            fig = draw.draw_gmap(G, names=not args.no_names, **opts)
    if args.size is not None:
        draw.display.resize(fig, args.size)
    existed = out.exists()
    draw._common.save_figure(fig, out, dpi=args.dpi)
    if args.json:
        print(json.dumps({"written": str(out), "replaced": existed}))
    else:
        print(f"written to {out}" + (" (replaced the previous file)" if existed else ""))
    return EXIT_OK


def _distinct_values(M: Any, name: str) -> tuple[int, int]:
    """``(labelled darts, distinct values)`` of one embedding, on the raw columns
    (numeric storage: ``numpy.unique`` on the columns; objects: a set of the values)."""
    import numpy as np

    data, defined = M.values(name)
    live = np.zeros(defined.shape[0], dtype=bool)
    live[M.darts()] = True
    sel = defined & live
    labelled = int(sel.sum())
    if data.ndim == 2:
        cols = data[:, sel]
        if labelled:  # sort the columns (lexsort: much faster than unique(axis=0))
            srt = cols[:, np.lexsort(cols[::-1])]
            distinct = 1 + int(np.any(srt[:, 1:] != srt[:, :-1], axis=0).sum())
        else:
            distinct = 0
    else:
        distinct = len({repr(v) for v in data[sel].tolist()})
    return labelled, distinct


def map_info(M: Any) -> dict[str, Any]:
    """The facts ``info`` prints, as a JSON-friendly dict (numbers, lists, booleans).

    Examples
    --------
    >>> from gmaprewrite.gmap.build import mobius
    >>> info = map_info(mobius(5))
    >>> info["euler characteristic"], info["orientable"], info["border edges"], info["valid"]
    (0, False, 10, True)
    """
    import numpy as np

    n = M.n
    counts = M.cell_counts()
    names = ["vertices", "edges", "faces", "volumes"]
    cells = {names[i] if i < len(names) else f"{i}-cells": int(c) for i, c in enumerate(counts)}
    violations = M.validate(total=False)
    embs = []
    storage = M.storage()
    for e in M.embeddings:
        labelled, distinct = _distinct_values(M, e.name)
        embs.append(
            {
                "name": e.name,
                "orbit": str(e.orbit),
                "sort": e.sort,
                "storage": storage.get(e.name),
                "labelled darts": labelled,
                "total": labelled == len(M),
                "distinct values": distinct,
            }
        )
    try:
        orientable: bool | None = bool(M.is_orientable())
    except GmapRewriteError:
        orientable = None
    border = M.border_darts(n) if n >= 1 else np.zeros(0, dtype=np.int64)
    if n >= 1 and border.size:
        ids = M.orbit_ids((*range(n - 1), n))  # the (n-1)-cells: ⟨0 … n−2, n⟩
        border_cells = int(np.unique(ids[border]).size)
    else:
        border_cells = 0
    key = f"border {names[n - 1] if 1 <= n <= len(names) else f'{n - 1}-cells'}"
    return {
        "dimension": n,
        "darts": len(M),
        "cells": cells,
        "euler characteristic": int(M.euler_characteristic()) if n >= 2 else None,
        "components": int(M.component_count()),
        "border darts": {f"α{i}": int(M.border_darts(i).size) for i in range(n + 1)},
        key: border_cells,
        "closed": bool(M.is_closed()),
        "orientable": orientable,
        "valid": not violations,
        "violations": [str(v) for v in violations],
        "embeddings": embs,
    }


def _cmd_info(args: argparse.Namespace) -> int:
    M = load_object(args.object)
    info = map_info(M)
    if args.orientable and info["orientable"] is False:
        print(
            f"gmaprewrite info: {args.object} is not orientable (--orientable requires it)",
            file=sys.stderr,
        )
        return EXIT_VIOLATION
    if args.json:
        print(json.dumps({"object": args.object, **info}, indent=2, ensure_ascii=False))
    else:
        cells = ", ".join(f"{v} {k}" for k, v in info["cells"].items())
        print(f"{args.object}: {info['dimension']}-G-map, {info['darts']} darts")
        print(f"  cells: {cells}")
        if info["euler characteristic"] is not None:
            print(f"  Euler characteristic: {info['euler characteristic']}")
        print(f"  connected components: {info['components']}")
        border = ", ".join(f"{k}: {v}" for k, v in info["border darts"].items())
        print(f"  border darts: {border}{' (closed)' if info['closed'] else ''}")
        for k, v in info.items():
            if k.startswith("border ") and k != "border darts" and v:
                print(f"  {k}: {v}")
        if info["orientable"] is not None:
            print(f"  orientable: {'yes' if info['orientable'] else 'no'}")
        if info["embeddings"]:
            print("  embeddings:")
            for e in info["embeddings"]:
                tot = "total" if e["total"] else f"{e['labelled darts']} of {info['darts']} darts"
                print(
                    f"    {e['name']}: {e['orbit']} → {e['sort']} ({tot}, "
                    f"{e['distinct values']} distinct values, storage {e['storage']})"
                )
        else:
            print("  embeddings: none")
        if info["valid"]:
            print("  valid: yes (Def 4, Def 5)")
        else:
            print(f"  valid: no, {len(info['violations'])} violation(s):")
            for v in info["violations"][:50]:
                print(f"    - {v}")
    return EXIT_OK if info["valid"] else EXIT_VIOLATION


# -- the parser ----------------------------------------------------------------------------------
class _Formatter(argparse.RawDescriptionHelpFormatter):
    pass


_EXIT_TEXT = (
    "exit codes: 0 ok, 1 a condition is violated or a counterexample was found, "
    "2 bad input, 3 internal error"
)

#: the names --help lists (written here so that --help imports nothing; a test compares
#: them with the libraries and the built-in objects)
LIBRARY_NAMES = ("paper", "triangulation", "springs", "springs3d")
ORBIT_LIBRARY_NAMES = ("modeller2d", "modeller3d", "menger")
EXAMPLE_NAMES = (
    "two_faces",
    "two_faces_pos",
    "two_faces_col",
    "four_faces",
    "four_faces_pos",
    "four_faces_col",
    "two_triangles",
    "hexagon",
    "hexagon_pos",
    "hexagon_col",
    "springs",
    "springs3d",
)
_NAMES_TEXT = (
    "RULES_FILE: a .rules or .orules file, or a library name: "
    + ", ".join(LIBRARY_NAMES)
    + " (rule schemes), "
    + ", ".join(ORBIT_LIBRARY_NAMES)
    + " (orbit rules); library / orbit-library for all "
    "(`gmaprewrite check NAME` lists the rules)\n"
    "OBJECT_FILE: .off .obj .gmap .jba (or a meshio format), or example:NAME with NAME one "
    "of " + ", ".join(EXAMPLE_NAMES)
)


_RULES_HELP = (
    "a .rules/.orules file, or a library name ("
    + ", ".join(LIBRARY_NAMES + ORBIT_LIBRARY_NAMES)
    + "; library, orbit-library)"
)
_OBJECT_HELP = ".off .obj .gmap .jba (or a meshio format), or example:NAME (example:two_faces …)"


def build_parser() -> argparse.ArgumentParser:
    """The :mod:`argparse` parser of the command line, one sub-command per command.

    Examples
    --------
    >>> argv = ["apply", "paper.rules", "red_face", "example:two_faces", "--at", "h"]
    >>> args = build_parser().parse_args(argv)
    >>> args.command, args.rule, args.object, args.at
    ('apply', 'red_face', 'example:two_faces', ['h'])
    >>> build_parser().parse_args(["check", "paper.rules", "--json"]).json
    True
    """
    parser = argparse.ArgumentParser(
        prog="gmaprewrite",
        description="Constraint-preserving graph transformation of generalized maps "
        "(Bellet, Arnould, Le Gall 2017).",
        formatter_class=_Formatter,
        epilog="examples:\n"
        "  gmaprewrite tour\n"
        "  gmaprewrite check paper.rules\n"
        "  gmaprewrite check modeller2d.orules\n"
        "  gmaprewrite apply paper.rules translate_vertex example:two_faces --at e "
        "--param v=1,0 -o moved.gmap\n"
        "  gmaprewrite draw example:two_faces -o two_faces.svg\n"
        "  gmaprewrite info mesh.off\n\n" + _NAMES_TEXT + "\n\n" + _EXIT_TEXT,
    )
    from . import __version__

    parser.add_argument("--version", action="version", version=f"gmaprewrite {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")

    def add(name: str, help: str, description: str, examples: list[str]) -> argparse.ArgumentParser:
        p = sub.add_parser(
            name,
            help=help,
            description=description,
            formatter_class=_Formatter,
            epilog="examples:\n" + "\n".join(f"  {e}" for e in examples) + "\n\n" + _EXIT_TEXT,
        )
        if name in ("apply", "draw", "info"):  # they read object files
            _limits.add_arguments(p)  # --max-darts, --max-memory, --max-file-size …
        elif name in ("check", "verify", "conflicts"):  # rule files only
            _limits.add_file_size_argument(p)
        return p

    tour = add(
        "tour",
        "run the paper's examples and write a report with pictures",
        "Build the paper's objects, check every rule of the example library, apply the "
        "rules where the paper does, search counterexamples for the unsafe ones, and write "
        "report.md and report.html with their pictures into a folder.",
        ["gmaprewrite tour", "gmaprewrite tour --out /tmp/tour"],
    )
    tour.add_argument("--out", default="tour-report", help="output folder (default: tour-report)")
    tour.add_argument("--json", action="store_true", help="print the verdicts as JSON")
    tour.set_defaults(func=_cmd_tour)

    check = add(
        "check",
        "consistency report of a rule file, .rules or .orules (Theorems 1, 2, 4)",
        "Check every rule of a rule file against the syntactic conditions of Theorems 1, 2 "
        "and 4 and print one verdict per rule with each violation.",
        [
            "gmaprewrite check paper.rules",
            "gmaprewrite check my.rules --json",
            "gmaprewrite check paper.rules --rule face_stretch",
            "gmaprewrite check modeller2d.orules   # orbit rules: Thm 1 conditions, E1-E4",
        ],
    )
    check.add_argument("rules", metavar="RULES_FILE", help=_RULES_HELP)
    check.add_argument("--json", action="store_true", help="print the report as JSON")
    check.add_argument(
        "--out",
        default=None,
        metavar="DIR",
        help="write the witness map of each harmful Lemma 2 overlap there (.gmap and a "
        ".png, as verify writes them)",
    )
    _pictures_flag(check, "Lemma 2 witnesses")
    check.add_argument(
        "--rule",
        action="append",
        default=[],
        metavar="RULE",
        help="check only this rule (repeatable)",
    )
    check.set_defaults(func=_cmd_check)

    apply = add(
        "apply",
        "apply a rule (a rule scheme or an orbit rule) to an object",
        "Apply RULE of RULES_FILE to OBJECT_FILE at the hook dart(s) given by --at (rule "
        "schemes: Defs 9-12; orbit rules: the orbit-rule engine); print what changed and "
        "write the result with -o (an object file by its extension, or a picture "
        ".svg/.png). The rule is checked (Theorems 1, 4; orbit rules: their conditions) "
        "and the match too (Lemma 2): an unsafe rule or an overlapping match is refused "
        "unless --unchecked. A rule's stated pre-condition (requires triangles …) is "
        "always checked: exit 1 with the faces that fail it.",
        [
            "gmaprewrite apply paper.rules translate_vertex example:two_faces --at e --param v=1,0",
            "gmaprewrite apply paper.rules remove_edge example:two_faces --at c -o merged.gmap",
            "gmaprewrite apply paper.rules face_stretch example:two_faces --at o=g --at q=m "
            "--param v=1,0 -o stretched.png",
            "gmaprewrite apply modeller2d.orules triangulate example:two_faces --at a -o tri.gmap",
        ],
    )
    apply.add_argument("rules", metavar="RULES_FILE", help=_RULES_HELP)
    apply.add_argument("rule", metavar="RULE", help="the rule's name in RULES_FILE")
    apply.add_argument("object", metavar="OBJECT_FILE", help=_OBJECT_HELP)
    apply.add_argument(
        "--at",
        action="append",
        default=[],
        metavar="DART",
        help="the dart of a hook (in hook order), or HOOK=DART; repeatable",
    )
    apply.add_argument(
        "--param",
        action="append",
        default=[],
        metavar="NAME=VALUE",
        help="a rule parameter, e.g. v=1,0 (vector), c=red (colour), k=0.5",
    )
    apply.add_argument(
        "-o",
        "--output",
        metavar="OUT",
        help="write the result: .gmap .off .obj .jba (or a meshio format), .svg/.png for a picture",
    )
    apply.add_argument(
        "--unchecked",
        action="store_true",
        help="apply even an unsafe rule or an overlapping match (the result is validated "
        "and what broke is reported)",
    )
    apply.add_argument(
        "--squares",
        action="store_true",
        help="with a picture output, draw the two DPO squares instead of H",
    )
    _picture_options(apply)
    apply.add_argument(
        "--json", action="store_true", help="print what changed as JSON (and no other text)"
    )
    apply.set_defaults(func=_cmd_apply)

    verify = add(
        "verify",
        "Z3: prove rules safe up to N darts or find a counterexample",
        "Search, with Z3, a G-map of at most N darts and a match on which RULE (every rule "
        "of the file when RULE is omitted) produces something that is not an embedded "
        "G-map; write each counterexample as a .gmap file and a picture.",
        [
            "gmaprewrite verify paper.rules remove_edge --max-darts 16",
            "gmaprewrite verify my.rules --max-darts 8 --dim 2 --out cex",
            "gmaprewrite verify modeller2d.orules sew_a2 --max-darts 8 --max-orbit 4",
        ],
    )
    verify.add_argument("rules", metavar="RULES_FILE")
    verify.add_argument("rule", metavar="RULE", nargs="?")
    verify.add_argument(
        "--max-darts",
        type=int,
        required=True,
        metavar="N",
        help="the bound on the darts of the maps searched (N ≥ 1; a bound below the darts "
        "of the rule's L is raised to that number, and the verdict says so)",
    )
    verify.add_argument(
        "--dim",
        type=int,
        default=None,
        metavar="n",
        help="dimension of the maps; a rule scheme is verified in its own dimension only, "
        "so --dim must be the rule's (or be omitted)",
    )
    verify.add_argument(
        "--timeout",
        type=float,
        default=None,
        metavar="SECONDS",
        help="seconds for each rule, everything included (encoding, solving, replay; positive; default 60): the rule is stopped then and gives Unknown (exit 1)",
    )
    verify.add_argument(
        "--max-orbit",
        type=int,
        default=None,
        metavar="K",
        help="orbit rules (.orules) only: check every hook-orbit shape of at most K darts "
        f"(default 4, at most {VERIFY_MAX_ORBIT}); --max-darts bounds the maps Z3 searches "
        "around each unfolding",
    )
    verify.add_argument("--out", default="verify-out", help="folder for counterexamples")
    _pictures_flag(verify, "counterexamples and Lemma 2 witnesses")
    verify.add_argument(
        "--json",
        action="store_true",
        help="print one JSON document: per rule the verdict, bound, counterexample (darts, "
        "match, violations, files), Lemma 2 warnings, checking and wall seconds; the totals",
    )
    verify.add_argument(
        "--max-memory",
        type=float,
        default=4096,
        metavar="MB",
        help="refuse, before building anything, a bound whose estimated memory exceeds "
        f"this (default 4096 MB, at most {VERIFY_MAX_MEMORY_MB:g}); a check that still grows "
        "past it is stopped",
    )
    verify.add_argument(
        "--workers",
        type=_positive_int,
        default=None,
        metavar="N",
        help="verify the rules in parallel on a local Dask cluster of N workers (at most "
        f"{VERIFY_MAX_WORKERS})",
    )
    verify.add_argument(
        "--scheduler",
        default=None,
        metavar="ADDR",
        help="verify the rules on the Dask cluster at ADDR (tcp://host:8786), or 'threads'",
    )
    verify.set_defaults(func=_cmd_verify)

    drw = add(
        "draw",
        "draw an object, a rule or a quotient",
        "Draw an object the paper's way (darts as segments, α0 black, α1 red dashed, α2 "
        "blue double, faces filled with their colour), a rule as L ← K → R, or the "
        "quotient of an object along an embedding.",
        [
            "gmaprewrite draw example:two_faces -o two_faces.svg",
            "gmaprewrite draw paper.rules remove_edge -o remove_edge.png",
            "gmaprewrite draw example:two_faces --quotient pos -o vertices.png",
            "gmaprewrite draw modeller2d.orules triangulate --on example:two_faces --at a "
            "-o tri.svg",
        ],
    )
    drw.add_argument("file", metavar="OBJECT_FILE|RULES_FILE")
    drw.add_argument("rule", metavar="RULE", nargs="?")
    drw.add_argument("-o", "--output", required=True, metavar="FILE.svg|png")
    drw.add_argument(
        "--on",
        metavar="OBJECT_FILE",
        help="orbit rules: draw the rule unfolded at a match on this object (with --at)",
    )
    drw.add_argument(
        "--at",
        action="append",
        default=[],
        metavar="DART",
        help="with --on: the hook dart(s), as for apply",
    )
    drw.add_argument("--no-names", action="store_true", help="do not write dart names")
    drw.add_argument("--quotient", metavar="EMBEDDING", help="draw G and G/π for this embedding")
    drw.add_argument(
        "--style",
        choices=("darts", "graph"),
        default="darts",
        help="darts as segments (default) or darts as nodes",
    )
    _picture_options(drw)
    drw.add_argument("--json", action="store_true", help="print the file written as JSON")
    drw.set_defaults(func=_cmd_draw)

    info = add(
        "info",
        "facts about an object: cells, Euler characteristic, border, validity",
        "Print the dimension, darts, cells per dimension, Euler characteristic, connected "
        "components, border darts, orientability, embeddings and the validity report "
        "(Def 4, Def 5) of an object.",
        ["gmaprewrite info mesh.off", "gmaprewrite info example:four_faces --json"],
    )
    info.add_argument("object", metavar="OBJECT_FILE")
    info.add_argument("--json", action="store_true", help="print the facts as JSON")
    info.add_argument(
        "--orientable",
        action="store_true",
        help="require an orientable object (exit 1 otherwise); non-orientable surfaces "
        "such as a Möbius strip are G-maps too and are accepted without it",
    )
    info.set_defaults(func=_cmd_info)
    _add_conflicts(add)
    return parser


# -- conflicts (issue 18): one self-contained command ------------------------------------------
def _add_conflicts(add: Callable[..., argparse.ArgumentParser]) -> None:
    p = add(
        "conflicts",
        "critical pairs and conflict matrix of a rule file",
        "Enumerate every map of at most N darts around each pair of rules, apply both rules "
        "literally, and print the conflict matrix: '·' when the two rules are independent "
        "at the bound, else their critical pairs by outcome (D disable: one order is "
        "impossible, V diverge: the orders give different maps, C commute: a conflict by "
        "the independence conditions whose orders still agree). With two rules, every "
        "critical pair is printed with its witness and reasons.",
        [
            "gmaprewrite conflicts paper.rules translate_vertex red_face fold_edge",
            "gmaprewrite conflicts paper.rules translate_vertex fold_edge --max-darts 3",
            "gmaprewrite conflicts my.rules --json -o matrix.svg",
        ],
    )
    p.add_argument("rules", metavar="RULES_FILE", help="a .rules file or a library file name")
    p.add_argument("names", nargs="*", metavar="RULE", help="the rules to compare (default: all)")
    p.add_argument(
        "--max-darts",
        type=_positive_int,
        default=None,
        help="bound on the witness maps (default: largest pattern + 2)",
    )
    p.add_argument(
        "--dim",
        type=_positive_int,
        default=None,
        help="only the rules of this dimension (a file mixing dimensions needs it: rules "
        "of different dimensions never run on one map)",
    )
    p.add_argument(
        "--timeout",
        type=float,
        default=None,
        metavar="SECONDS",
        help="seconds for each pair (positive; default: none): a pair stopped then is "
        "undecided ('?', never independent) and the command exits 1",
    )
    p.add_argument(
        "--budget",
        type=float,
        default=None,
        metavar="SECONDS",
        help="seconds for the whole matrix (positive; default: none): the pairs not "
        "finished by then are undecided ('?') and the command exits 1",
    )
    p.add_argument("--json", action="store_true", help="print the matrix and pairs as JSON")
    p.add_argument(
        "--essential",
        action="store_true",
        help="only the essential critical pairs (those no other pair restricts)",
    )
    p.add_argument(
        "-o", "--out", default=None, help="also draw the matrix (two rules: each pair) to this file"
    )
    p.set_defaults(func=_cmd_conflicts)


def _cmd_conflicts(args: argparse.Namespace) -> int:
    from .checks.critical_pairs import conflict_matrix
    from .smt.progress import progress_printer

    rules, where, orbit = load_any_rules_arg(args.rules)
    if orbit:
        raise CommandError(
            f"{where}: orbit rules are analysed on an unfolding, not directly: unfold each "
            "rule on a hook-orbit shape into a rule scheme "
            "(gmaprewrite.orbitrules.unfold.unfold_shape(rule, shape), shapes from "
            "gmaprewrite.orbitrules.bounded.hook_orbit_shapes) and pass the schemes to "
            "gmaprewrite.checks.critical_pairs.conflict_matrix or critical_pairs"
        )
    names = [pick_rule(rules, n, where).name for n in args.names] if args.names else list(rules)
    names = _conflicts_dimension(rules, names, args, where)
    out = _output_path(args.out)  # bad names and missing folders before any work
    if out is not None and output_kind(out) != "picture":
        raise CommandError(
            f"-o {args.out}: conflicts draws the matrix as a picture; give a "
            f"{' '.join(sorted(PICTURE_OUTPUTS))} file name"
        )
    # progress only on a terminal (a bar), nothing in a log or a pipe
    try:
        with progress_printer("conflicts") as bar:
            cm = conflict_matrix(
                rules,
                args.max_darts,
                names=names,
                progress=bar,
                essential=args.essential,
                timeout=args.timeout,
                budget=args.budget,
            )
    except MixedDimensionsError as exc:  # refused by the library before any work
        raise CommandError(
            _mixed_dimensions_message(where, exc.groups, chosen=bool(args.names))
        ) from exc
    except LimitError as exc:
        # the library decides the limits (before any work); worded here with the option
        if exc.subject in ("timeout", "budget"):
            raise CommandError(
                f"--{exc.subject} {exc.bound:g}: give a positive finite number of seconds "
                f"({'per pair' if exc.subject == 'timeout' else 'for the whole matrix'}), or "
                "omit it for no time limit"
            ) from exc
        raise CommandError(
            f"--max-darts {exc.bound}: above the limit of {exc.limit} darts for "
            f"{exc.subject}: {exc.reason}; give --max-darts {exc.limit} or less, or omit "
            "it (default: the larger pattern + 2)"
        ) from exc
    if args.json:
        print(cm.to_json())
    else:
        print(cm.text())
        if len(names) <= 2:
            for cps in cm.pairs.values():
                for k, cp in enumerate(cps, 1):
                    print(f"\n#{k} {cp.describe()}")
    if out is not None:
        from .draw.conflicts import draw_conflict_matrix, draw_critical_pair, save_picture

        save_picture(draw_conflict_matrix(cm), out)
        written = [out]
        if len(names) <= 2:
            for (a, b), cps in cm.pairs.items():
                for k, cp in enumerate(cps, 1):
                    q = out.with_name(f"{out.stem}-{a}-{b}-{k}{out.suffix}")
                    save_picture(draw_critical_pair(cp), q)
                    written.append(q)
        print(f"wrote {', '.join(map(str, written))}", file=sys.stderr)
    if cm.undecided:  # stopped at --timeout / --budget: not a verdict on those pairs
        print(
            f"{len(cm.undecided)} of {len(cm.pairs)} pair(s) undecided (stopped at "
            f"{'--timeout' if args.timeout is not None else ''}"
            f"{' or ' if args.timeout is not None and args.budget is not None else ''}"
            f"{'--budget' if args.budget is not None else ''}): "
            + _first([f"{a} × {b}" for a, b in cm.pairs if not cm.decided(a, b)])
            + " ('?' in the matrix: not independent, not decided)",
            file=sys.stderr,
        )
        return EXIT_VIOLATION
    return EXIT_OK


def _first(items: Sequence[str], shown: int = 5) -> str:
    more = f" and {len(items) - shown} more" if len(items) > shown else ""
    return ", ".join(items[:shown]) + more


def _count(k: int, word: str) -> str:
    return f"{k} {word}{'s' if k != 1 else ''}"


def _mixed_dimensions_message(
    where: str, groups: Mapping[int, Sequence[str]], *, chosen: bool
) -> str:
    """The refusal of a conflict matrix across dimensions: the groups and how to pick one."""

    def some(g: Sequence[str]) -> str:
        return ", ".join(g[:3]) + (", …" if len(g) > 3 else "")

    what = "the rules named" if chosen else where
    listing = "; ".join(
        f"{_count(len(g), 'rule')} of dimension {n} ({some(g)})" for n, g in groups.items()
    )
    if chosen:
        fix = "name rules of one dimension, or give --dim N for all the file's rules of N"
    else:
        fix = "choose a group: " + " or ".join(
            f"--dim {n} ({_count(len(g), 'rule')}, {_count(len(g) * (len(g) + 1) // 2, 'pair')})"
            for n, g in groups.items()
        )
        fix += ", or name rules of one dimension"
    return (
        f"{what} {'mix' if chosen else 'mixes'} dimensions: {listing}; a rule of dimension "
        "n applies to n-G-maps only, so rules of different dimensions never run on one map "
        f"and have no conflict; {fix}"
    )


def _conflicts_dimension(
    rules: Mapping[str, Any], names: list[str], args: argparse.Namespace, where: str
) -> list[str]:
    """The rules ``conflicts`` compares: with ``--dim``, the file's rules of that
    dimension (named rules must be of it: another is bad input); without, *names* —
    rules across dimensions are refused by the library's ``conflict_matrix`` (one place
    decides), worded by :func:`_mixed_dimensions_message`."""
    from .checks.critical_pairs import dimension_groups

    if args.dim is None:
        return names
    groups = dimension_groups(rules, names)
    if args.names:
        wrong = [x for n, g in groups.items() if n != args.dim for x in g]
        if wrong:
            raise CommandError(
                f"--dim {args.dim}: {', '.join(wrong)} "
                f"{'is a rule' if len(wrong) == 1 else 'are rules'} of another dimension "
                f"({', '.join(f'{rules[x].dimension}' for x in wrong)}); name rules of "
                f"dimension {args.dim}, or omit the names for all of them"
            )
        return names
    if groups and args.dim not in groups:  # (a file without rules: nothing to compare)
        have = ", ".join(f"{n} ({_count(len(g), 'rule')})" for n, g in groups.items())
        raise CommandError(
            f"--dim {args.dim}: {where} has no rule of dimension {args.dim} (its "
            f"dimensions: {have}); give one of them"
        )
    return list(groups.get(args.dim, ()))


def _quiet_stdout() -> None:
    """Point stdout at /dev/null so that the interpreter's final flush does not fail
    again on the closed pipe."""
    import os

    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
    except (OSError, ValueError, AttributeError):  # pragma: no cover - stdout replaced
        pass


def _printable_streams() -> None:
    """Let stdout and stderr write any text: an ASCII terminal (``LANG=C`` on some
    systems, ``PYTHONIOENCODING=ascii``) or a file name that is not UTF-8 (a lone
    surrogate) gets ``\\u27e8``-style escapes instead of a ``UnicodeEncodeError``; a
    stream with a lenient policy (``surrogateescape``) keeps it."""
    for stream in (sys.stdout, sys.stderr):
        if getattr(stream, "errors", None) == "strict" and hasattr(stream, "reconfigure"):
            with contextlib.suppress(OSError, ValueError):  # a closed or odd stream
                stream.reconfigure(errors="backslashreplace")


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; return the exit code.

    Examples
    --------
    >>> import contextlib, io, sys
    >>> out = io.StringIO()
    >>> with contextlib.redirect_stdout(out):
    ...     code = main(["info", "example:two_faces"])
    >>> code, out.getvalue().splitlines()[1]
    (0, '  cells: 5 vertices, 6 edges, 2 faces')
    >>> with contextlib.redirect_stderr(sys.stdout):               # errors go to stderr
    ...     main(["apply", "paper.rules", "red_face", "example:two_faces", "--at", "z"])
    gmaprewrite apply: error: --at z: the object has no dart 'z' (its darts: a, b, c, d, e, f, g, h, …)
    2
    """
    _printable_streams()
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as exc:  # --help (0) or a usage error (2)
        return int(exc.code or 0)
    try:
        with _limits.using(_limits.from_args(args)):
            code = int(args.func(args))
        sys.stdout.flush()
        return code
    except KeyboardInterrupt as exc:  # Ctrl-C: one line, no traceback wall
        return _fail(args, EXIT_INTERRUPTED, "interrupted", exc)
    except BrokenPipeError:
        # the reader went away (``gmaprewrite … | head -1``): end quietly, as cat does
        _quiet_stdout()
        return EXIT_OK
    except CommandError as exc:
        return _fail(args, exc.code, exc.message, exc)
    except GmapRewriteError as exc:
        return _fail(args, EXIT_BAD_INPUT, str(exc), exc)
    except OSError as exc:
        name = getattr(exc, "filename", None)
        where = f"{name}: " if name else ""
        return _fail(args, EXIT_BAD_INPUT, f"{where}{exc.strerror or exc}", exc)
    except MemoryError as exc:
        return _fail(
            args,
            EXIT_BAD_INPUT,
            "out of memory; the input is too large for this machine (lower --max-darts / "
            "--max-memory to refuse such files early)",
            exc,
        )
    except Exception as exc:  # a bug: say so plainly, without a traceback wall
        import traceback

        last = traceback.extract_tb(exc.__traceback__)[-1]
        message = (
            f"{type(exc).__name__}: {exc} (at {Path(last.filename).name}:{last.lineno}); "
            "please report it"
        )
        return _fail(args, EXIT_INTERNAL, message, exc, internal=True)


def _fail(
    args: argparse.Namespace,
    code: int,
    message: str,
    exc: BaseException,
    *,
    internal: bool = False,
) -> int:
    """End a failed command: its message on stderr and, with ``--json``, one JSON
    document on stdout too (``{"command", "exit", "error": {"type", "message",
    "violations"}}``), so that a script reading stdout gets a document for every exit
    code; return *code*.

    Examples
    --------
    >>> import contextlib, io, json
    >>> out, err = io.StringIO(), io.StringIO()
    >>> with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
    ...     code = main(["apply", "paper.rules", "red_face", "example:two_faces", "--at", "z",
    ...                  "--json"])
    >>> doc = json.loads(out.getvalue())
    >>> code, doc["exit"], doc["error"]["type"], doc["error"]["message"][:35]
    (2, 2, 'CommandError', "--at z: the object has no dart 'z' ")
    >>> err.getvalue().startswith("gmaprewrite apply: error: --at z")
    True
    """
    kind = "internal error" if internal else "error"
    print(f"gmaprewrite {args.command}: {kind}: {message}", file=sys.stderr)
    return _json_failure(args, code, message, exc, internal=internal)


def _json_failure(
    args: argparse.Namespace,
    code: int,
    message: str,
    exc: BaseException,
    *,
    internal: bool = False,
) -> int:
    """With ``--json``, the failure's JSON document on stdout (:func:`_fail`); the
    commands that word their own stderr line for a refusal (``apply``: exit 1) call it
    directly.  Returns *code*."""
    if getattr(args, "json", False):
        violations = getattr(exc, "violations", ()) or ()
        doc = {
            "command": args.command,
            "exit": code,
            "error": {
                "type": type(exc).__name__,
                "internal": internal,
                "message": message,
                "violations": [v.to_dict() for v in violations if hasattr(v, "to_dict")],
            },
        }
        with contextlib.suppress(BrokenPipeError):
            print(json.dumps(doc, ensure_ascii=False))
            sys.stdout.flush()
    return code


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
