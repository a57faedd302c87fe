"""The fast engine: compiled, in-place, transactional rule application (SPEC §11).

- :func:`compile_rule` — a rule scheme, completed to the map's embeddings, compiled once
  into a plan: the pattern walk from the hooks, darts to delete and create, α-relinks,
  terms (object / raw-float / numpy evaluators), m* checks, Lemma 2 classes, and the
  orbits to relabel (:mod:`.plan`);
- :class:`Engine` — application at hooks in O(|rule| + touched orbits): every check
  (match, injectivity, dangling, evaluation, m*, non-overlap, propagation clashes on a
  virtual result) before any write, then journalled writes; a failure leaves the map
  bit-identical on its used slots, :meth:`Engine.undo` reverts the last k applications
  (:mod:`.core`);
- :mod:`.fast` — per bound rule, a generated straight-line applier doing the same
  checks, evaluation and journalled writes unrolled (the paper's small rules on float
  columns: a few µs per application); it declines before writing anything whenever the
  case is not plain, and the generic path above — the reference — decides;
- :mod:`.jit` — the compiled tier of those appliers: the same generator emits a numba
  kernel on the store's raw arrays (same checks and declines, bit-identical values, one
  undo-buffer journal entry), built for a rule after :data:`~.core.JIT_AFTER`
  applications (``Engine(M, jit=0)``: at once; :func:`jit_after` for a block;
  :meth:`Engine.tier` says which tier runs); without numba the Python tier runs;
- :func:`apply_batch` — a rule at many hooks, ``sequential`` (given order, re-walked on
  the current map, vanished matches skipped) or ``simultaneous`` (matches and values from
  the initial map, refused on overlap), with a numpy path used when it provably gives
  the same result (:mod:`.batch`);
- :func:`apply_all`, :func:`apply_once_everywhere` — as long as possible / once per
  hook, given or seeded random order (:mod:`.strategies`).

Results are isomorphic (structure and every embedding) to the literal instantiation
:func:`gmaprewrite.schemes.apply_scheme` — property-tested in ``tests/engine``.

Orbit variables (issue 9) fit the same plan: a match is a matrix ``D`` with one column
per rule node and one *row* per dart of the hook orbit (the unfolding's node × dart
pairs), which is what the vectorised path already manipulates for a batch of matches —
the walk becomes a gather along the orbit's dimensions, relinks become per-row scatters
whose label follows the node's orbit word (αi of row r in node u = the dart of row
αj(r) in node u′ for the renamed dimension), terms are evaluated per row with the numpy
kernels, and the relabelling classes stay per embedding orbit.  Applying such a rule
directly is then one "batch" whose rows are not disjoint matches but the rows of one
match, so the disjointness conditions are replaced by the orbit rule's own syntactic
conditions.

Examples
--------
>>> from gmaprewrite.gmap.build import grid_quads
>>> from gmaprewrite.schemes.library import load_library
>>> from gmaprewrite.data import Vector
>>> lib = load_library()
>>> M = grid_quads(4, 4)
>>> eng = Engine(M, history=2)
>>> eng.apply(lib["fold_edge"], 0, {"w": Vector(0, -0.5)}).created
[128, 129]
>>> r = eng.apply_batch(lib["translate_vertex"], M.representatives("<1 2>"),
...                     {"v": Vector(1, 0)})
>>> r.applied, r.vectorised, M.is_valid()
(26, True, True)
>>> eng.undo(2), len(M)
(2, 128)
"""

from .batch import DEFAULT_SKIP, BatchResult, apply_batch
from .core import JIT_AFTER, Application, Engine, apply_rule, jit_after
from .errors import (
    ConflictError,
    DanglingError,
    EngineError,
    EvaluationFailed,
    MStarError,
    NoMatchError,
    NonInjectiveError,
    OverlapError,
    ParameterError,
    PropagationClash,
)
from .plan import CompiledRule, compile_rule
from .strategies import AllResult, apply_all, apply_once_everywhere, candidate_hooks

__all__ = [
    "DEFAULT_SKIP",
    "JIT_AFTER",
    "AllResult",
    "Application",
    "BatchResult",
    "CompiledRule",
    "ConflictError",
    "DanglingError",
    "Engine",
    "EngineError",
    "EvaluationFailed",
    "MStarError",
    "NoMatchError",
    "NonInjectiveError",
    "OverlapError",
    "ParameterError",
    "PropagationClash",
    "apply_all",
    "apply_batch",
    "apply_once_everywhere",
    "apply_rule",
    "candidate_hooks",
    "compile_rule",
    "jit_after",
]
