"""The front door: the user's verbs, for rule schemes and orbit rules alike.

``import gmaprewrite as gr`` gives these functions (re-exported lazily by
:mod:`gmaprewrite`); every verb takes its arguments in one order — the rule, the map,
where — has one safety flag ``check=`` and returns one result type,
:class:`Application`, whether the rule is a rule scheme (``.rules``, node variables,
SPEC §8) or an orbit rule (``.orules``, orbit variables, issue 9).

=============================== ==============================================================
verb                            what
=============================== ==============================================================
:func:`read`, :func:`write`     G-maps from and to ``.off .obj .gmap .jba`` (and meshio formats)
:func:`example`                 a built-in object of the paper (``"two_faces"`` …)
:func:`load_rules`              ``{name: rule}`` of a rule file or a library file
:func:`apply`                   one application in place (``literal=True``: Defs 9–12 on a copy)
:func:`apply_batch`             one rule at many places, all or nothing
:func:`apply_everywhere`        one rule once at every orbit / dart where it matches
:func:`check`                   the static report: Theorems 1, 2, 4 (orbit rules: their conditions)
:func:`precondition_violations` what a rule's pre-conditions (``requires triangles``) say of a map
:func:`verify`                  Z3: proved up to a bound, or a counterexample
:func:`find_counterexample`     Z3 search for a map on which the rule breaks the G-map
:func:`find_overlap`            Z3 search for an overlapping match that breaks it (Lemma 2)
:func:`draw`                    a picture (matplotlib figure, or a file)
:class:`GMap`                   the map type (the fast store; ``repr`` evaluates back, small maps)
:class:`Point` …                ``Point``, ``Vector``, ``Color``: the values of embeddings and parameters
=============================== ==============================================================

The layers' own functions stay where they are (:mod:`gmaprewrite.engine`,
:mod:`gmaprewrite.orbitrules`, :mod:`gmaprewrite.schemes` …); these verbs are built on
their public API and add no semantics of their own.  This module imports only the
G-map store: the solver, the symbolic algebra and matplotlib are imported by the verbs
that use them.

Examples
--------
>>> import gmaprewrite as gr
>>> M = gr.example("two_faces")
>>> rules = gr.load_rules("paper")
>>> app = gr.apply(rules["red_face"], M, "h")
>>> app
<Application red_face at {'a': 'h'}: 0 created, 0 deleted, 8 relabelled>
>>> str(M.label(M.dart("h"), "col"))
'red'
>>> app.undo(); str(M.label(M.dart("h"), "col"))
'blue'
>>> tri = gr.load_rules("modeller2d")["triangulate"]        # an orbit rule, same verbs
>>> gr.apply(tri, M, "a").created[:3], M.cell_counts()
((14, 15, 16), (6, 9, 4))
"""

from __future__ import annotations

import difflib
import functools
import os
import sys
from collections.abc import Callable, Hashable, Iterable, Mapping
from pathlib import Path
from typing import Any

import numpy as np

from .data.paper import Color, Point, Vector
from .errors import (
    ArgumentTypeError,
    GmapRewriteError,
    MatchError,
    UnknownNameError,
    UnsafeRuleError,
    check_dimension,
)
from .gmap.store import GMap

__all__ = [
    "Application",
    "Color",
    "GMap",
    "Point",
    "Vector",
    "apply",
    "apply_batch",
    "apply_everywhere",
    "check",
    "draw",
    "example",
    "find_counterexample",
    "find_overlap",
    "is_orbit_rule",
    "load_rules",
    "meets_preconditions",
    "precondition_violations",
    "read",
    "verify",
    "write",
]

RULE_SUFFIX = ".rules"
ORULE_SUFFIX = ".orules"
LIBRARY = "library"
ORBIT_LIBRARY = "orbit-library"


# -- objects -----------------------------------------------------------------------------------------
def read(path: str | os.PathLike[str], dim: int | None = None, *, orientable: bool = False) -> GMap:
    """Read a G-map from a file, choosing the format by the extension.

    Parameters
    ----------
    path
        ``.off`` / ``.obj`` (polygon meshes), ``.gmap`` (the native text),
        ``.jba`` (Jerboa), or any format meshio reads (``.vtk .ply .stl`` …, with
        the ``mesh`` extra).
    dim
        For meshes: the dimension of the positions, 2 (``pos : point2D``, every z
        must be 0) or 3 (``point3D``); by default 2 when every z is 0, else 3.
    orientable
        For meshes: require an orientable surface (non-orientable meshes such as a
        Möbius strip are read by default: G-maps represent them).

    Raises
    ------
    FileFormatError
        With the file, line and column of the first problem.

    Examples
    --------
    >>> import gmaprewrite as gr
    >>> from gmaprewrite.data.meshes import sample_path
    >>> M = gr.read(sample_path("grid.off"))
    >>> M.cell_counts(), M.storage()
    ((12, 17, 6), {'pos': 'point2D/float'})
    >>> gr.read(sample_path("cube.obj")).storage()
    {'pos': 'point3D/float'}
    """
    from .gmap import io as gio

    _require_path(path, "read")
    p = Path(path)
    if not p.exists():
        from .errors import FileFormatError

        hint = ""
        if os.fspath(path).startswith("example:"):
            hint = f" (a built-in object is gr.example({os.fspath(path)[8:]!r}))"
        raise FileFormatError("no such file" + hint, path=str(p))
    if dim not in (None, 2, 3):
        raise GmapRewriteError(f"dim must be 2, 3 or None (chosen by the file), not {dim!r}")
    pos_sort = "auto" if dim is None else f"point{dim}D"
    ext = p.suffix.lower()
    if ext in (".gmap", ".jba"):
        from .smt import model as _model  # noqa: F401  (reads counterexample values Sym(...))

        return gio.read(p)
    if ext in (".off", ".obj"):
        return gio.read(p, pos_sort=pos_sort, orientable=orientable)
    from .interop import read_mesh

    return read_mesh(p, pos_sort=None if dim is None else pos_sort, orientable=orientable)


def write(M: GMap, path: str | os.PathLike[str]) -> Path:
    """Write *M* to *path*, choosing the format by the extension (as :func:`read`); the
    file is replaced atomically (the previous one survives any failure).

    Examples
    --------
    >>> import os, tempfile
    >>> import gmaprewrite as gr
    >>> M = gr.example("two_faces")
    >>> with tempfile.TemporaryDirectory() as tmp:
    ...     p = gr.write(M, os.path.join(tmp, "two_faces.gmap"))
    ...     gr.read(p) == M
    True
    """
    from ._files import check_output_path
    from .gmap import io as gio

    _require_map(M, "write")
    _require_path(path, "write")
    p = check_output_path(path)
    ext = p.suffix.lower()
    if ext in (".gmap", ".jba", ".off", ".obj"):
        gio.write(M, p)
    else:
        from .interop import write_mesh

        write_mesh(M, p)
    return p


def example(name: str) -> GMap:
    """A built-in object of the paper as a G-map: ``two_faces`` (Fig 12), ``four_faces``,
    ``two_triangles``, ``springs`` … (``_pos`` / ``_col`` variants carry one embedding).

    Examples
    --------
    >>> import gmaprewrite as gr
    >>> M = gr.example("two_faces")
    >>> str(M), M.cell_counts()
    ('2-G-map, 14 darts; pos: ⟨1 2⟩ → point2D; col: ⟨0 1⟩ → color', (5, 6, 2))
    >>> eval(repr(M), {"GMap": gr.GMap}) == M
    True
    >>> gr.example("example:two_triangles").cell_counts()    # the command line's spelling too
    (6, 6, 2)
    >>> gr.example("two_face")
    Traceback (most recent call last):
    ...
    gmaprewrite.errors.UnknownNameError: no built-in object 'two_face' (did you mean 'two_faces'?); known: two_faces, ...
    """
    from .tour import EXAMPLE_OBJECTS

    if not isinstance(name, str):
        raise ArgumentTypeError(
            f"gr.example: name must be the name of a built-in object (a str such as "
            f"'two_faces'), not {_shown(name)}",
            argument="name",
        )
    name = name.removeprefix("example:")  # the command line's spelling
    if name not in EXAMPLE_OBJECTS:
        raise UnknownNameError(
            f"no built-in object {name!r}{_did_you_mean(name, EXAMPLE_OBJECTS)}; known: "
            f"{', '.join(EXAMPLE_OBJECTS)}"
        )
    obj = EXAMPLE_OBJECTS[name]()
    return GMap.from_graph(obj.graph, obj.dimension, obj.embeddings)


# -- rules --------------------------------------------------------------------------------------------
def _instance(x: Any, module: str, cls: str) -> bool:
    """``isinstance(x, module.cls)`` without importing *module*: an instance exists only
    once its module is loaded."""
    mod = sys.modules.get(module)
    return mod is not None and isinstance(x, getattr(mod, cls))


def is_orbit_rule(rule: Any) -> bool:
    """True for an orbit rule (:class:`~gmaprewrite.orbitrules.OrbitRule`), False for a
    rule scheme (or anything else).

    Examples
    --------
    >>> import gmaprewrite as gr
    >>> gr.is_orbit_rule(gr.load_rules("modeller2d")["triangulate"])
    True
    >>> gr.is_orbit_rule(gr.load_rules("paper")["red_face"])
    False
    """
    return _instance(rule, "gmaprewrite.orbitrules.rule", "OrbitRule")


def _shown(x: Any) -> str:
    text = repr(x)
    return f"{type(x).__name__} {text if len(text) <= 60 else text[:57] + '...'}"


def _is_plain_rule(rule: Any) -> bool:
    """A DPO rule of Def 1 (:class:`~gmaprewrite.category.Rule`) or a topological rule
    (:class:`~gmaprewrite.checks.topological.TopologicalRule`): checked and verified by
    the front door, applied by :func:`gmaprewrite.category.derive`."""
    return _instance(rule, "gmaprewrite.category.rule", "Rule") or _instance(
        rule, "gmaprewrite.checks.topological", "TopologicalRule"
    )


def _require_rule(rule: Any, verb: str, arg: str = "rule", *, plain: bool = False) -> None:
    """A typed error naming the argument and the fix unless *rule* is a rule scheme or
    an orbit rule (or, with *plain*, a Def 1 / topological rule: :func:`check` and the
    Z3 verbs take those too)."""
    if is_orbit_rule(rule) or _instance(rule, "gmaprewrite.schemes.scheme", "RuleScheme"):
        return
    if _is_plain_rule(rule):
        if plain:
            return
        fix = (
            "a DPO rule of Def 1 is applied by gmaprewrite.category.derive(G, rule, match); "
            f"gr.{verb} applies rule schemes (.rules) and orbit rules (.orules)"
        )
    elif isinstance(rule, GMap):
        fix = f"the rule comes first: gr.{verb}(rule, M, …)"
    elif isinstance(rule, str):
        fix = f"look it up by name: gr.load_rules(FILE)[{rule!r}] (e.g. gr.load_rules('paper'))"
    elif isinstance(rule, Mapping):
        names = ", ".join(map(str, list(rule)[:3]))
        fix = f"pick one rule of the mapping: rules[NAME] ({names}{' …' if len(rule) > 3 else ''})"
    else:
        fix = "rules come from gr.load_rules(FILE_OR_LIBRARY)[NAME]"
    raise ArgumentTypeError(
        f"gr.{verb}: {arg} must be a rule (a rule scheme or an orbit rule), not "
        f"{_shown(rule)}; {fix}",
        argument=arg,
    )


def _require_map(M: Any, verb: str, arg: str = "M") -> None:
    """A typed error naming the argument and the fix unless *M* is a
    :class:`~gmaprewrite.gmap.GMap`."""
    if isinstance(M, GMap):
        return
    if verb == "write" and isinstance(M, (str, os.PathLike)):
        fix = "the map comes first: gr.write(M, PATH)"
    elif isinstance(M, (str, os.PathLike)):
        fix = f"read the file first: gr.read({os.fspath(M)!r})"
    elif _instance(M, "gmaprewrite.gmap.constraints", "GMapGraph"):
        fix = "convert it: GMap.from_graph(G.graph, G.dimension, G.embeddings)"
    elif _instance(M, "gmaprewrite.category.graph", "Graph"):
        fix = "convert it: GMap.from_graph(G, n, embeddings)"
    else:
        fix = "maps come from gr.read(PATH), gr.example(NAME) or gmaprewrite.gmap.build"
    raise ArgumentTypeError(
        f"gr.{verb}: {arg} must be a G-map (gmaprewrite.gmap.GMap), not {_shown(M)}; {fix}",
        argument=arg,
    )


def _require_dimension(rule: Any, M: GMap) -> None:
    """The one :class:`~gmaprewrite.errors.DimensionError` (naming both dimensions) of a
    rule applied to a map of another dimension, *first*: before the places, the
    parameters or anything else are looked at (issue 15)."""
    n = getattr(rule, "dimension", None)
    if n is not None:
        kind = "orbit rule" if is_orbit_rule(rule) else "rule"
        check_dimension(getattr(rule, "name", rule), n, M.n, kind=kind)


def _did_you_mean(name: str, known: Iterable[str]) -> str:
    """`` (did you mean 'x'?)`` for the closest known name, or nothing."""
    close = difflib.get_close_matches(name, list(known), n=1, cutoff=0.75)
    return f" (did you mean {close[0]!r}?)" if close else ""


def _require_path(path: Any, verb: str, arg: str = "path") -> None:
    """A typed error unless *path* is a ``str`` or an ``os.PathLike``."""
    if not isinstance(path, (str, os.PathLike)):
        raise ArgumentTypeError(
            f"gr.{verb}: {arg} must be a file name (str or pathlib.Path), not {_shown(path)}",
            argument=arg,
        )


def _require_params(params: Any, verb: str) -> dict[str, Any]:
    """``dict(params)``, or a typed error unless *params* is ``None`` or a mapping."""
    if params is None:
        return {}
    if not isinstance(params, Mapping):
        raise ArgumentTypeError(
            f"gr.{verb}: params must be a mapping {{name: value}} of the rule's parameters "
            f"(e.g. {{'v': Vector(1, 0)}}), not {_shown(params)}",
            argument="params",
        )
    return dict(params)


def _is_orules_spec(spec: str) -> bool:
    if spec.endswith(ORULE_SUFFIX) or spec == ORBIT_LIBRARY:
        return True
    if Path(spec).exists():
        return False
    from .orbitrules.library import library_files

    files = library_files()
    return spec in files or spec + ORULE_SUFFIX in files


def load_rules(spec: str | os.PathLike[str]) -> dict[str, Any]:
    """``{name: rule}`` of a rule file or of a library file, for both kinds of rules.

    *spec* is a ``.rules`` path (rule schemes), a ``.orules`` path (orbit rules), the
    name of a library file with or without its suffix (``paper``, ``triangulation``,
    ``springs``, ``springs3d``; ``modeller2d``, ``modeller3d``, ``menger``), or
    ``library`` / ``orbit-library`` for every rule of each library.

    Raises
    ------
    FileFormatError
        A malformed file, with its line and column.
    UnknownNameError
        Neither a file nor a library name; the message lists the library files.

    Examples
    --------
    >>> import gmaprewrite as gr
    >>> list(gr.load_rules("paper"))[:3]
    ['translate_vertex', 'red_face', 'propagate_color']
    >>> list(gr.load_rules("modeller2d.orules"))[:2]
    ['triangulate', 'triangulate_color']
    >>> len(gr.load_rules("library")), len(gr.load_rules("orbit-library"))
    (32, 33)
    >>> gr.load_rules("modeler2d")
    Traceback (most recent call last):
    ...
    gmaprewrite.errors.UnknownNameError: modeler2d: no such rule file (did you mean 'modeller2d'?) ...
    """
    from .orbitrules.library import library_files as orbit_files
    from .orbitrules.library import load_orbit_library, load_orbit_library_file
    from .orbitrules.text import load_orules_file
    from .schemes.library import library_files, load_library, load_library_file
    from .schemes.rulefile import load_rules_file

    _require_path(spec, "load_rules", "spec")
    text = os.fspath(spec)
    p = Path(text)
    if text and p.exists():
        if p.is_dir():
            raise GmapRewriteError(f"{text}: is a folder, not a rule file")
        if _is_orules_spec(text):
            return dict(load_orules_file(p))
        return dict(load_rules_file(p))
    if text == LIBRARY:
        return dict(load_library())
    if text == ORBIT_LIBRARY:
        return dict(load_orbit_library())
    files, ofiles = library_files(), orbit_files()
    for name in (text, text + RULE_SUFFIX):
        if name in files:
            return dict(load_library_file(name))
    for name in (text, text + ORULE_SUFFIX):
        if name in ofiles:
            return dict(load_orbit_library_file(name))
    known = [n.removesuffix(RULE_SUFFIX) for n in files] + [
        n.removesuffix(ORULE_SUFFIX) for n in ofiles
    ]
    guess = _did_you_mean(text.removesuffix(ORULE_SUFFIX).removesuffix(RULE_SUFFIX), known)
    if text.endswith(ORULE_SUFFIX):
        raise UnknownNameError(
            f"{text}: no such orbit-rule file{guess} (nor a library file: {', '.join(ofiles)}, or "
            f"'{ORBIT_LIBRARY}' for all)"
        )
    raise UnknownNameError(
        f"{text}: no such rule file{guess} (nor a library file: {', '.join(files)}, or "
        f"'{LIBRARY}' for all; orbit-rule files: {', '.join(ofiles)}, or "
        f"'{ORBIT_LIBRARY}' for all)"
    )


# -- where: hook darts ------------------------------------------------------------------------------
def _dart(M: GMap, x: Any) -> int:
    """The dart index of *x*: an int is an index, anything else a dart name."""
    if isinstance(x, (int, np.integer)) and not isinstance(x, bool):
        d = int(x)
        if not M.is_dart(d):
            raise MatchError(f"the map has no dart {d} (it has {len(M)} darts)")
        return d
    try:
        return M.dart(x)
    except GmapRewriteError:
        raise MatchError(f"the map has no dart named {x!r}") from None


def _hook_names(rule: Any) -> tuple[Hashable, ...]:
    return tuple(rule.hooks)


def hooks_at(rule: Any, M: GMap, at: Any) -> dict[Hashable, int]:
    """``{hook node: dart index}`` from *at*: one dart (a dart index or a dart name)
    for a one-hook rule, a sequence in hook order, or ``{hook node: dart}``.

    Examples
    --------
    >>> import gmaprewrite as gr
    >>> M, rules = gr.example("two_faces"), gr.load_rules("paper")
    >>> hooks_at(rules["face_stretch"], M, ["g", "m"])
    {'o': 6, 'q': 12}
    >>> hooks_at(rules["red_face"], M, ["g", "m"])
    Traceback (most recent call last):
    ...
    gmaprewrite.errors.MatchError: rule 'red_face' has 1 hook (a); 2 darts given
    """
    hooks = _hook_names(rule)
    if isinstance(at, Mapping):
        unknown = [h for h in at if h not in hooks]
        if unknown:
            raise MatchError(
                f"rule {rule.name!r} has hook(s) {', '.join(map(str, hooks))}, not "
                f"{', '.join(map(str, unknown))}"
            )
        return {h: _dart(M, d) for h, d in at.items()}
    if isinstance(at, (list, tuple, np.ndarray)):
        given = list(at)
    else:
        given = [at]
    if len(given) != len(hooks):
        word = "hook" if len(hooks) == 1 else "hooks"
        raise MatchError(
            f"rule {rule.name!r} has {len(hooks)} {word} ({', '.join(map(str, hooks))}); "
            f"{len(given)} dart{'s' if len(given) != 1 else ''} given"
        )
    return {h: _dart(M, d) for h, d in zip(hooks, given)}


# -- the result ------------------------------------------------------------------------------------------
class Application:
    """What an application (or a batch) did, for both kinds of rules.

    Attributes
    ----------
    rule
        The rule applied.
    result
        The map after the application: the map given, changed in place (or, with
        ``literal=True``, a new map).
    at
        ``{hook node: dart name}`` of a single application (empty for a batch).
    created, deleted
        The dart indices created and deleted (in the result).
    applied
        How many matches were rewritten (1 for :func:`apply`).
    skipped
        ``[(hook index, reason), …]`` of a batch's hooks that were not applied.
    relabelled
        How many darts got a new value (rule schemes; ``None`` when not counted).

    Its ``repr`` is a summary, ``<Application RULE at {hook: dart}: … created, …
    deleted>``, and is deliberately not evaluable: an application is an *event* on a
    live map, not a value.  It holds that map (changed in place since, perhaps by
    other applications) and the undo of one store transaction, so no expression could
    rebuild it; evaluating ``gr.apply(rule, M, at)`` again would be a second
    application.  Its parts have evaluable reprs: the rule, ``.result`` (a small
    :class:`GMap`), ``.created``.

    Examples
    --------
    >>> import gmaprewrite as gr
    >>> M = gr.example("two_faces")
    >>> app = gr.apply(gr.load_rules("paper")["remove_edge"], M, "c")
    >>> app.applied, app.deleted, len(app.result)
    (1, (4, 5, 6, 7), 10)
    >>> app.undo(); len(M)
    14
    """

    __slots__ = (
        "_report",
        "_undo",
        "applied",
        "at",
        "created",
        "deleted",
        "relabelled",
        "result",
        "rule",
        "skipped",
    )

    def __init__(
        self,
        rule: Any,
        result: GMap,
        *,
        at: Mapping[Hashable, Hashable] | None = None,
        created: Iterable[int] = (),
        deleted: Iterable[int] = (),
        applied: int = 1,
        skipped: Iterable[tuple[int, str]] = (),
        relabelled: int | None = None,
        undo: Callable[[], Any] | None = None,
    ) -> None:
        self.rule = rule
        self.result = result
        self.at = dict(at or {})
        self.created = tuple(int(d) for d in created)
        self.deleted = tuple(int(d) for d in deleted)
        self.applied = int(applied)
        self.skipped = list(skipped)
        self.relabelled = relabelled
        self._undo = undo
        self._report: Any = None

    @property
    def report(self) -> Any:
        """The rule's :class:`~gmaprewrite.checks.report.RuleReport` (:func:`check`)."""
        if self._report is None:
            self._report = check(self.rule)[self.rule.name]
        return self._report

    def undo(self) -> None:
        """Revert the application on the map (once; a literal application changed
        nothing and has nothing to undo)."""
        if self._undo is None:
            raise GmapRewriteError(
                f"this application of {self.rule.name!r} cannot be undone (already undone, "
                "or literal: the map given was not changed)"
            )
        fn, self._undo = self._undo, None
        fn()

    def __repr__(self) -> str:
        where = f" at {self.at}" if self.at else f", {self.applied} applied"
        extra = f", {self.relabelled} relabelled" if self.relabelled is not None else ""
        if self.skipped:
            extra += f", {len(self.skipped)} skipped"
        return (
            f"<Application {self.rule.name}{where}: {len(self.created)} created, "
            f"{len(self.deleted)} deleted{extra}>"
        )


def _names(M: GMap, hooks: Mapping[Hashable, int]) -> dict[Hashable, Hashable]:
    return {h: M.name(d) for h, d in hooks.items()}


@functools.lru_cache(maxsize=256)
def _orbit_report(rule: Any) -> Any:
    return _orbit_rule_report(rule)


def _require_safe_orbit_rule(rule: Any) -> None:
    """``check=True`` on an orbit rule: its report (:func:`check`) must be safe, as a
    rule scheme must pass Theorems 1 and 4."""
    rep = _orbit_report(rule)
    if not rep.safe:
        failed = sorted({v.label for v in rep.verdicts if not v.ok})
        raise UnsafeRuleError(
            f"orbit rule {rule.name!r} fails {', '.join(failed)}; applied unchecked, its "
            "result is validated and refused if it is not a G-map",
            rep.violations,
        )


def _apply_orbit_rule(
    rule: Any,
    M: GMap,
    check: bool,
    run: Callable[[bool], Any],
    at: Mapping[Hashable, Hashable] | None = None,
) -> Application:
    """The one orbit-rule path of :func:`apply`, :func:`apply_batch` and
    :func:`apply_everywhere`: ``check=True`` requires the rule's report to be safe
    (so the engine's own refusal, :class:`~gmaprewrite.errors.UnsafeOrbitRuleError`,
    cannot arise); ``run(unsafe)`` applies in one store transaction (rolled back on any
    error, undone by :meth:`Application.undo`); ``check=False`` refuses and undoes a
    result that is not a G-map."""
    if check:
        _require_safe_orbit_rule(rule)
    with M.transaction(rule.name) as tx:
        a = run(not check)
    if not check:
        _refuse_broken(rule, M, tx.undo)
    return Application(
        rule, M, at=at, created=a.added.tolist(), deleted=a.deleted.tolist(),
        applied=a.instances, undo=tx.undo,
    )  # fmt: skip


# -- applying -----------------------------------------------------------------------------------------
def apply(
    rule: Any,
    M: GMap,
    at: Any,
    params: Mapping[str, Any] | None = None,
    *,
    check: bool = True,
    literal: bool = False,
) -> Application:
    """Apply *rule* to *M* at the hook dart(s) *at*, in place.

    Parameters
    ----------
    rule
        A rule scheme or an orbit rule (from :func:`load_rules`).
    M
        The G-map, changed in place (unchanged when the application fails).
    at
        Where: a dart (its index, or its name) for a one-hook rule, darts in hook
        order, or ``{hook node: dart}``.
    params
        The rule's parameters, ``{name: value}``.
    check
        Refuse a rule that fails its static conditions (Theorems 1 and 4; the orbit
        conditions for orbit rules) and a match that overlaps (Lemma 2).  With
        ``False`` the rule is applied anyway; a result that is not a G-map is then
        refused with what broke, and the map left unchanged.
    literal
        Apply the literal construction instead (Defs 9–12 on the
        :class:`~gmaprewrite.gmap.GMapGraph` of *M*; orbit rules through their
        unfolding): *M* is not changed, the result is a new map.  Slow; the
        reference the fast paths are tested against.

    Raises
    ------
    MatchError
        The rule does not match there (the message says why, e.g. a dart on a border).
    RuleError, UnsafeRuleError
        ``check=True`` and the rule or the match is refused, with the violations.
    EngineError
        Another failure of the engine (parameters, evaluation …), with its reason.

    Examples
    --------
    >>> import gmaprewrite as gr
    >>> from gmaprewrite.data import Vector
    >>> M = gr.example("two_faces")
    >>> move = gr.load_rules("paper")["translate_vertex"]
    >>> gr.apply(move, M, "e", {"v": Vector(1, 0)}).at
    {'a': 'e'}
    >>> M.label(M.dart("e"), "pos")
    Point(1, 1)
    >>> lit = gr.apply(move, M, "e", {"v": Vector(1, 0)}, literal=True)
    >>> lit.result.label(lit.result.dart("e"), "pos"), M.label(M.dart("e"), "pos")
    (Point(2, 1), Point(1, 1))
    """
    _require_rule(rule, "apply")
    _require_map(M, "apply")
    _require_dimension(rule, M)
    P = _require_params(params, "apply")
    hooks = hooks_at(rule, M, at)
    if literal:
        return _apply_literal(rule, M, hooks, P, check)
    if is_orbit_rule(rule):
        from .orbitrules import apply as orbit_apply

        return _apply_orbit_rule(
            rule, M, check, lambda unsafe: orbit_apply(rule, M, hooks, P, unsafe=unsafe),
            at=_names(M, hooks),
        )  # fmt: skip

    eng, a = _engine_apply(rule, M, hooks, P, check)
    if not check:
        _refuse_broken(rule, M, lambda: eng.undo(1))
    return Application(
        rule, M, at=_names(M, hooks), created=a.created, deleted=a.deleted,
        relabelled=a.relabelled, undo=lambda: eng.undo(1),
    )  # fmt: skip


def _engine_apply(
    rule: Any, M: GMap, hooks: Mapping[Hashable, int], P: Mapping[str, Any], check: bool
) -> tuple[Any, Any]:
    """One application of a rule scheme by the engine, with the front door's checks:
    the rule must pass Theorems 1 and 4, and an overlapping match is refused only when
    the overlap is harmful — the engine decides it as the literal
    :func:`~gmaprewrite.checks.apply_checked` does (an
    :class:`~gmaprewrite.engine.OverlapError`); a harmless overlap is applied with the
    literal propagation of Defs 10–11 (clashes detected)."""
    from .engine import Engine

    eng = Engine(M, history=1, checks=check, check_overlap=check)
    try:
        return eng, eng.apply(rule, hooks, P)
    except UnsafeRuleError as exc:
        raise UnsafeRuleError(
            f"{exc.message.split(';')[0]}; applied unchecked it runs in safe mode (a clash "
            "is refused per application)",
            exc.violations,
        ) from None


def _refuse_broken(rule: Any, M: GMap, undo: Callable[[], Any]) -> None:
    """After an unchecked application: undo it and raise when *M* is no G-map."""
    from .errors import NotAGMapError

    broken = M.validate(limit=20)
    if broken:
        undo()
        raise NotAGMapError(
            f"the unchecked application of {rule.name} does not give an embedded G-map "
            "(Def 4, Def 5); the map is left unchanged",
            broken,
        )


def _apply_literal(
    rule: Any, M: GMap, hooks: Mapping[Hashable, int], P: Mapping[str, Any], check: bool
) -> Application:
    from .gmap import GMapGraph

    G = GMapGraph(M.to_graph(), M.n, M.embeddings)
    named = _names(M, hooks)
    if is_orbit_rule(rule):
        from .orbitrules import apply_unfolded

        if check:
            _require_safe_orbit_rule(rule)
        H = apply_unfolded(rule, G, named, P).result()
    else:
        from .checks import apply_checked

        H = apply_checked(rule, G, named, P, unchecked=not check).application.result()
    out = GMap.from_graph(H.graph, H.dimension, H.embeddings)
    old = set(G.graph.nodes)
    new = set(H.graph.nodes)
    created = sorted(out.dart(d) for d in new - old)
    deleted = sorted(M.dart(d) for d in old - new)
    return Application(rule, out, at=named, created=created, deleted=deleted)


def apply_batch(
    rule: Any,
    M: GMap,
    at: Iterable[Any],
    params: Mapping[str, Any] | None = None,
    *,
    check: bool = True,
    mode: str = "sequential",
    certificate: Any = None,
) -> Application:
    """Apply *rule* at each place of *at* (as for :func:`apply`), all or nothing.

    Rule schemes: ``mode="sequential"`` applies in the given order on the current map,
    skipping places where the rule no longer matches (``.skipped`` says why);
    ``"simultaneous"`` takes every match on the initial map and refuses overlaps.  Orbit
    rules: the matches must be pairwise disjoint and are rewritten in one pass.
    *certificate* (rule schemes, from ``checks.critical_pairs.independence_certificate``)
    lets a simultaneous batch skip the orbit-sharing check it proves redundant.

    Examples
    --------
    >>> import gmaprewrite as gr
    >>> from gmaprewrite.gmap.build import grid_quads
    >>> M = grid_quads(2, 2)
    >>> tri = gr.load_rules("modeller2d")["triangulate"]
    >>> gr.apply_batch(tri, M, M.representatives("<0 1>")).applied, M.cell_counts()
    (4, (13, 28, 16))
    """
    _require_rule(rule, "apply_batch")
    _require_map(M, "apply_batch")
    _require_dimension(rule, M)
    P = _require_params(params, "apply_batch")
    if isinstance(at, (str, bytes)) or not isinstance(at, Iterable):
        raise ArgumentTypeError(
            f"gr.apply_batch: at must be a sequence of places (one per application: a dart, "
            f"darts in hook order or {{hook: dart}}), not {_shown(at)}; for one place use gr.apply",
            argument="at",
        )
    places = [hooks_at(rule, M, h) for h in at]
    if is_orbit_rule(rule) and certificate is not None:
        raise GmapRewriteError(f"{rule.name!r}: certificates are for rule schemes")
    if is_orbit_rule(rule):
        from .orbitrules import apply_batch as orbit_batch

        return _apply_orbit_rule(
            rule, M, check, lambda unsafe: orbit_batch(rule, M, places, P, unsafe=unsafe)
        )
    from .engine import Engine
    from .engine import apply_batch as engine_batch

    eng = Engine(M, history=1, checks=check, check_overlap=check)
    hooks = _hook_names(rule)
    rows = np.array([[p[h] for h in hooks] for p in places], dtype=np.int64).reshape(
        len(places), len(hooks)
    )
    before = M.darts()
    r = engine_batch(
        eng, rule, rows[:, 0] if len(hooks) == 1 else rows, P, mode=mode, certificate=certificate
    )
    return _batch_application(rule, M, eng, r, before, check)


def _batch_application(rule: Any, M: GMap, eng: Any, r: Any, before: Any, check: bool) -> Any:
    if not check:
        _refuse_broken(rule, M, lambda: eng.undo(1))
    after = M.darts()
    return Application(
        rule, M, created=np.setdiff1d(after, before).tolist(),
        deleted=np.setdiff1d(before, after).tolist(), applied=r.applied, skipped=r.skipped,
        undo=lambda: eng.undo(1),
    )  # fmt: skip


def apply_everywhere(
    rule: Any,
    M: GMap,
    params: Mapping[str, Any] | None = None,
    *,
    check: bool = True,
    orbit: str | None = None,
) -> Application:
    """Apply *rule* once at every place where it matches.

    Orbit rules (one hook): at every orbit of their orbit type at once (every face for
    ⟨0 1⟩).  Rule schemes: one attempt per dart, or per ⟨*orbit*⟩-orbit (its smallest
    dart), in order on the current map; places where it does not match are skipped.

    Examples
    --------
    >>> import gmaprewrite as gr
    >>> from gmaprewrite.data import Vector
    >>> from gmaprewrite.gmap.build import grid_quads
    >>> M = grid_quads(2, 1)
    >>> move = gr.load_rules("paper")["translate_vertex"]
    >>> gr.apply_everywhere(move, M, {"v": Vector(0, 1)}, orbit="<1 2>").applied
    6
    >>> gr.apply_everywhere(gr.load_rules("modeller2d")["triangulate"], M).applied
    2
    """
    _require_rule(rule, "apply_everywhere")
    _require_map(M, "apply_everywhere")
    _require_dimension(rule, M)
    P = _require_params(params, "apply_everywhere")
    if is_orbit_rule(rule):
        from .orbitrules import apply_everywhere as orbit_everywhere

        if orbit is not None:
            raise GmapRewriteError(
                f"orbit rule {rule.name!r} applies at every orbit of its own type "
                f"{rule.orbit}; orbit= is for rule schemes"
            )
        return _apply_orbit_rule(
            rule, M, check, lambda unsafe: orbit_everywhere(rule, M, P, unsafe=unsafe)
        )
    from .engine import Engine, apply_once_everywhere

    eng = Engine(M, history=1, checks=check, check_overlap=check)
    before = M.darts()
    r = apply_once_everywhere(eng, rule, P, orbit=orbit)
    return _batch_application(rule, M, eng, r, before, check)


# -- pre-conditions ------------------------------------------------------------------------------
def precondition_violations(rule: Any, M: GMap, at: Any = None) -> list[Any]:
    """What *rule*'s stated pre-conditions (``rule.requires``: ``triangles``,
    ``faces K``, ``closed`` …, :mod:`gmaprewrite.orbitrules.preconditions`) say of *M*
    where the rule would be applied: at *at* (as for :func:`apply`) or, with ``None``,
    everywhere (as :func:`apply_everywhere`).  One
    :class:`~gmaprewrite.errors.Violation` per offending face or dart; empty when
    :func:`apply` would not refuse for that reason.  Every application checks them
    first and raises :class:`~gmaprewrite.errors.PreconditionError` (whatever
    ``check=`` says).  Rule schemes state none: their L is a fixed pattern, which is
    their pre-condition.

    Examples
    --------
    >>> import gmaprewrite as gr
    >>> from gmaprewrite.gmap.build import grid_quads, grid_triangles
    >>> loop = gr.load_rules("modeller2d")["loop_subdivision"]
    >>> [p.text() for p in loop.requires]
    ['triangles']
    >>> gr.precondition_violations(loop, grid_triangles(2, 1))
    []
    >>> print(gr.precondition_violations(loop, grid_quads(2, 1), at=0)[0])
    [pre-condition / triangles] the face of dart 0 has 4 sides, not 3
    >>> gr.apply(loop, grid_quads(2, 1), 0)
    Traceback (most recent call last):
    ...
    gmaprewrite.errors.PreconditionError: orbit rule 'loop_subdivision' requires triangles (every face it meets is a closed triangle); 2 faces are not, e.g. the face of dart 0 has 4 sides, not 3; nothing was applied
      - [pre-condition / triangles] the face of dart 0 has 4 sides, not 3
      - [pre-condition / triangles] the face of dart 8 has 4 sides, not 3
    """
    _require_rule(rule, "precondition_violations")
    _require_map(M, "precondition_violations")
    if not is_orbit_rule(rule):
        return []
    from .orbitrules.preconditions import precondition_violations as violations

    return violations(rule, M, None if at is None else hooks_at(rule, M, at))


def meets_preconditions(rule: Any, M: GMap, at: Any = None) -> bool:
    """True when :func:`precondition_violations` is empty.

    Examples
    --------
    >>> import gmaprewrite as gr
    >>> from gmaprewrite.gmap.build import grid_triangles
    >>> gr.meets_preconditions(gr.load_rules("modeller2d")["loop_subdivision"], grid_triangles(1, 1))
    True
    """
    return not precondition_violations(rule, M, at)


# -- checking and verifying ----------------------------------------------------------------------
#: The hook orbits ``check`` examines for an orbit rule's Lemma 2 risks: every shape of
#: at most this many darts (``verify``'s default ``--max-orbit``).
ORBIT_OVERLAP_SHAPES = 4


def _orbit_rule_report(rule: Any) -> Any:
    """The :class:`~gmaprewrite.checks.report.RuleReport` of an orbit rule: the
    orbit-variable conditions implying Theorem 1 (symbolic walks), the
    expression-consistency conditions E1–E4 per embedding, Lemma 2's overlap risks per
    embedding on the unfoldings of every hook orbit of at most
    :data:`ORBIT_OVERLAP_SHAPES` darts — the note says whether that is every hook orbit
    the rule can match (:func:`~gmaprewrite.orbitrules.bounded.largest_hook_orbit`) or
    that larger ones are not listed — (:func:`~gmaprewrite.orbitrules.bounded.orbit_overlap_risks`:
    an application refuses a harmful overlap, so the rule is "safe, may overlap" as a
    scheme is; ``--out`` writes their witness maps), and a warning for explicit L arcs
    that only special orbits match.

    Examples
    --------
    >>> import gmaprewrite as gr
    >>> rep = _orbit_rule_report(gr.load_rules("modeller2d")["sew_a2"])
    >>> print(str(rep).splitlines()[0])
    sew_a2: safe, may overlap (each match is checked) (dimension 2; pos, col)
    >>> rep.verdict("Lemma 2", "pos").note
    'every hook orbit (at most 2 darts): 7 pairs of orbits can overlap (4 with conflicting terms)'
    >>> rep = _orbit_rule_report(gr.load_rules("modeller2d")["triangulate"])   # faces
    >>> print(rep.verdict("Lemma 2", "col").note)
    hook orbits of at most 4 darts (larger hook orbits not listed; each match is still checked when applied): no two orbits of L can overlap
    """
    from .checks.report import RuleReport, Verdict, lemma2_verdict
    from .orbitrules.bounded import largest_hook_orbit, orbit_overlap_risks
    from .orbitrules.conditions import matching_violations, topological_violations
    from .orbitrules.consistency import embedding_violations

    top = tuple(topological_violations(rule))
    verdicts = [Verdict("Thm 1 orbit words", None, "fail" if top else "pass", top)]
    emb = embedding_violations(rule)
    names = [e.name for e in rule.embeddings]
    for e in names:
        mine = tuple(v for v in emb if dict(v.details).get("embedding") == e)
        verdicts.append(Verdict("E1-E4", e, "fail" if mine else "pass", mine))
    rest = tuple(v for v in emb if dict(v.details).get("embedding") not in names)
    if rest:
        verdicts.append(Verdict("E1-E4", None, "fail", rest))
    if not names:
        verdicts.append(Verdict("E1-E4", None, "skip", note="no embedding"))
    risks = orbit_overlap_risks(rule, ORBIT_OVERLAP_SHAPES)
    largest = largest_hook_orbit(rule.orbit)
    if largest is not None and largest <= ORBIT_OVERLAP_SHAPES:
        scope = f"every hook orbit (at most {largest} dart{'s' if largest != 1 else ''})"
    else:  # never silently partial: the note says what is not listed
        scope = (
            f"hook orbits of at most {ORBIT_OVERLAP_SHAPES} darts (larger hook orbits not "
            "listed; each match is still checked when applied)"
        )
    for e in names:
        verdicts.append(lemma2_verdict(risks, e, scope))
    for p in getattr(rule, "requires", ()):
        verdicts.append(
            Verdict(
                "requires",
                None,
                "skip",
                note=f"{p.text()}: a pre-condition on the map, checked at every application",
            )
        )
    match = tuple(matching_violations(rule))
    if match:
        verdicts.append(
            Verdict("L matching", None, "warn", match, note="L matches special orbits only")
        )
    return RuleReport(
        rule.name, "orbit rule", rule.dimension, tuple(names), tuple(verdicts), tuple(risks)
    )


def _z3_overlap_decider(scheme: Any, embedding: Any, v: Any, w: Any) -> Any:
    """Lemma 2's Z3 decider (:func:`gmaprewrite.smt.overlap.overlap_decider`) for the
    pairs of orbits the witness search of :func:`gmaprewrite.checks.overlap_risks`
    leaves undecided, imported the first time such a pair comes (``gr.check``
    registers it: ``import gmaprewrite`` and the rules the witness search decides never
    start Z3).  Importing :mod:`gmaprewrite.smt` registers ``overlap_decider`` itself
    (after this one, or before it): then this one answers ``None`` and the registered
    one is asked, once.

    Examples
    --------
    >>> import gmaprewrite as gr
    >>> from gmaprewrite.checks import OVERLAP_DECIDERS
    >>> _ = gr.check(gr.load_rules("paper")["red_face"])
    >>> _z3_overlap_decider in OVERLAP_DECIDERS
    True
    """
    from .checks import OVERLAP_DECIDERS
    from .smt.overlap import overlap_decider  # Z3: only when a pair needs it

    if overlap_decider in OVERLAP_DECIDERS:  # gmaprewrite.smt registered it on import
        return None
    return overlap_decider(scheme, embedding, v, w)


def check(rules: Any, **options: Any) -> Any:
    """The static :class:`~gmaprewrite.checks.report.Report` of a rule or of
    ``{name: rule}``: Theorems 1, 2, 4 and Lemma 2's overlap risks for rule schemes (and
    DPO rules of Def 1); the orbit-variable conditions of Theorem 1 and E1–E4 for orbit
    rules.  *options* go to :func:`gmaprewrite.checks.check_rules` for the rules that are
    not orbit rules (``overlap=False``; ``dimension=n`` and ``embeddings=`` for a DPO
    rule, which does not know its dimension).

    Examples
    --------
    >>> import gmaprewrite as gr
    >>> rep = gr.check(gr.load_rules("paper"))
    >>> rep.safe, [r.name for r in rep if not r.safe]
    (False, ['remove_edge_inconsistent'])
    >>> rep = gr.check(gr.load_rules("modeller2d")["triangulate"])
    >>> rep.safe, str(rep["triangulate"]).splitlines()[1]
    (True, '  Thm 1 orbit words     pass')
    >>> from gmaprewrite.examples import negative
    >>> gr.check(negative.fig15a().rule, dimension=2).safe        # a DPO rule (Fig 15a)
    False
    """
    from .checks import check_rules, register_overlap_decider
    from .checks.report import Report

    register_overlap_decider(_z3_overlap_decider)  # idempotent; Z3 loads when a pair needs it
    if isinstance(rules, (str, os.PathLike)):
        raise ArgumentTypeError(
            f"gr.check: rules must be a rule or {{name: rule}}, not {_shown(rules)}; load "
            f"them first: gr.check(gr.load_rules({os.fspath(rules)!r}))",
            argument="rules",
        )
    if not isinstance(rules, Mapping):
        if not isinstance(getattr(rules, "name", None), str):
            _require_rule(rules, "check", "rules", plain=True)
        rules = {rules.name: rules}
    out = []
    schemes: dict[str, Any] = {}
    for name, r in rules.items():
        if is_orbit_rule(r):
            out.append(("o", name, r))
        else:
            schemes[name] = r
            out.append(("s", name, r))
    by_name = {rr.name: rr for rr in check_rules(schemes, **options)} if schemes else {}
    return Report(
        tuple(by_name[name] if kind == "s" else _orbit_rule_report(r) for kind, name, r in out)
    )


def find_counterexample(rule: Any, max_darts: int = 16, *, timeout: float = 60.0, **kw: Any) -> Any:
    """Z3: a map of at most *max_darts* darts and a match on which *rule* does not give
    an embedded G-map (a ``Counterexample``, falsy), ``Proved(bound)`` or ``Unknown``.

    The rule is checked **as applied**: a match that :func:`apply` refuses (a harmful
    Lemma 2 overlap — two terms in one orbit — which no application path writes) is not
    a counterexample; :func:`check` lists those risks under "Lemma 2".  Theorem 4
    promises an embedded G-map only on non-overlapping matches; harmless overlaps are
    applied and stay in the search.  ``applied=False`` searches every kernel match,
    ``nonoverlap=True`` only Theorem 4's hypothesis.

    Rule schemes: :func:`gmaprewrite.smt.find_counterexample` (*kw* passes its options).
    Orbit rules: every hook-orbit shape of at most ``max_orbit`` darts (default 4) is
    unfolded, its Theorem 1 conditions checked and Z3 run on maps of at most
    *max_darts* darts around it (:func:`gmaprewrite.orbitrules.bounded.bounded_check`),
    then the embedding consistency of each unfolding
    (:func:`~gmaprewrite.orbitrules.bounded.verify_consistency`).

    Examples
    --------
    >>> import gmaprewrite as gr
    >>> v = gr.find_counterexample(gr.load_rules("paper")["remove_edge_inconsistent"], 8, timeout=30)
    >>> v.kind, bool(v)
    ('counterexample', False)
    >>> sew = gr.load_rules("paper")["sew_edges"]       # refused overlaps only
    >>> gr.find_counterexample(sew, 6, timeout=30).kind
    'proved'
    >>> gr.find_counterexample(sew, 6, timeout=30, applied=False).kind
    'counterexample'
    """
    _require_rule(rule, "find_counterexample", plain=True)
    if is_orbit_rule(rule):
        return _verify_orbit_rule(rule, max_darts, timeout, **kw)
    from .smt import find_counterexample as smt_find

    if not kw.get("nonoverlap") and not kw.get("overlap"):
        kw.setdefault("applied", True)
    return smt_find(rule, max_darts, timeout=timeout, **kw)


def verify(rule: Any, max_darts: int = 16, *, timeout: float = 60.0, **kw: Any) -> Any:
    """The verdict of :func:`find_counterexample` (the same search): ``Proved`` is truthy,
    a counterexample and ``Unknown`` are falsy.

    Examples
    --------
    >>> import gmaprewrite as gr
    >>> v = gr.verify(gr.load_rules("paper")["red_face"], 8, timeout=30)
    >>> v.kind, v.bound
    ('proved', 8)
    >>> v = gr.verify(gr.load_rules("modeller2d")["triangulate"], 8, timeout=30, max_orbit=3)
    >>> v.kind
    'proved'
    """
    _require_rule(rule, "verify", plain=True)
    return find_counterexample(rule, max_darts, timeout=timeout, **kw)


def _verify_orbit_rule(
    rule: Any, max_darts: int, timeout: float, max_orbit: int = 4, applied: bool = True
) -> Any:
    import time

    from .orbitrules.bounded import MAX_ORBIT, bounded_check, verify_consistency
    from .smt import Proved, Unknown

    if (
        isinstance(max_orbit, bool)
        or not isinstance(max_orbit, int)
        or not 1 <= max_orbit <= MAX_ORBIT
    ):
        raise ArgumentTypeError(
            f"gr.verify: max_orbit={max_orbit!r}: give the bound on the hook orbit as an "
            f"integer from 1 to {MAX_ORBIT} (the hook-orbit shapes grow exponentially; "
            "the default is 4)",
            argument="max_orbit",
        )
    t0 = time.perf_counter()
    rep = bounded_check(rule, max_orbit, smt=True, max_darts=max_darts, timeout=timeout)
    if rep.counterexample is not None:
        return rep.counterexample
    if not rep.ok:
        bad = [r for r in rep.results if not r.ok]
        return Unknown(
            f"Theorem 1's conditions fail on {len(bad)} unfolding(s) without a replayed "
            "counterexample",
            time.perf_counter() - t0,
        )
    reports = [rep]
    if rule.embeddings:
        crep = verify_consistency(
            rule, max_orbit, smt=True, max_darts=max_darts, timeout=timeout, applied=applied
        )
        reports.append(crep)
        for r in crep.results:
            if getattr(r.verdict, "kind", "") == "counterexample":
                return r.verdict
    open_ = [r for rp in reports for r in rp.results if getattr(r.verdict, "kind", "") == "unknown"]
    if open_:
        reasons = sorted({str(getattr(r.verdict, "reason", "")) for r in open_})
        return Unknown(
            f"{len(open_)} hook-orbit shape(s) not proved: " + "; ".join(reasons)[:300],
            time.perf_counter() - t0,
        )
    if any(not rp.ok for rp in reports):
        return Unknown("an unfolding fails the static conditions", time.perf_counter() - t0)
    return Proved(
        max_darts,
        time.perf_counter() - t0,
        method=f"bounded, every hook orbit of at most {max_orbit} darts",
    )


def find_overlap(rule: Any, max_darts: int = 16, *, timeout: float = 60.0, **kw: Any) -> Any:
    """Z3: an overlapping kernel match on which a rule scheme fails (Lemma 2 / Thm 4),
    or ``Proved`` when there is none up to *max_darts* darts
    (:func:`gmaprewrite.smt.find_overlap`).  Orbit rules have no Lemma 2 overlaps:
    their matches are whole orbits, their conditions are checked by :func:`verify`.

    Examples
    --------
    >>> import gmaprewrite as gr
    >>> gr.find_overlap(gr.load_rules("paper")["translate_vertex"], 8, timeout=30).kind
    'proved'
    """
    _require_rule(rule, "find_overlap", plain=True)
    if is_orbit_rule(rule):
        raise GmapRewriteError(
            f"{rule.name!r} is an orbit rule: its matches are whole orbits and Lemma 2's "
            "overlaps do not arise; gr.verify checks its conditions"
        )
    from .smt import find_overlap as smt_overlap

    return smt_overlap(rule, max_darts, timeout=timeout, **kw)


# -- pictures ----------------------------------------------------------------------------------------------
def draw(obj: Any, path: str | os.PathLike[str] | None = None, **options: Any) -> Any:
    """A picture of a G-map, an :class:`Application`, a rule scheme or an orbit rule
    (with ``on=MAP, at=DART``): :func:`gmaprewrite.draw.picture`.  ``gr.draw`` is the
    package :mod:`gmaprewrite.draw` itself, callable as this function.

    Examples
    --------
    >>> import gmaprewrite as gr
    >>> [ax.get_title() for ax in gr.draw(gr.load_rules("paper")["red_face"]).axes]
    ['L', 'K', 'R']
    """
    from .draw.display import picture

    return picture(obj, path, **options)
