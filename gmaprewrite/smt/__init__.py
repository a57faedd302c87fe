"""Z3 checks of the paper's theorems: counterexample search, proofs, overlaps, semantics.

No tool in the field gives a counterexample when a rule is unsafe; this package does,
and checks the theorems themselves mechanically (``proofs/`` at the top of the repo).

- :func:`find_counterexample` — Thm 1's conclusion (H is an n-G-map) on a rule or a
  scheme's topology, Thm 2's (H is an embedded G-map) on an embedded rule, Thm 4's
  (the instance exists and the result is an embedded G-map) on a rule scheme; bounded
  search beside an unbounded (quantified) attempt (:mod:`.search`, :mod:`.topology`,
  :mod:`.embedding`, :mod:`.schemes`, :mod:`.unbounded`);
- :func:`find_overlap` — Lemma 2 / Thm 4: an overlapping kernel match that makes the
  instantiation fail (Fig 38 gives the triangle of Fig 40) (:mod:`.overlap`);
- :func:`terms_equal`, :func:`semantic_consistency_violations` — term equality under
  user laws (:mod:`.laws`: :func:`commutative`, :func:`associative`, …) (:mod:`.semantic`);
- :func:`run_campaign` — many rules × bounds on Dask, resumable from a results store (:mod:`.campaign`, :mod:`.store`).

Verdicts are values (:mod:`.results`): :class:`Proved`, :class:`Counterexample`
(replayed through the project's literal derivation and checkers), :class:`Unknown`
(time-out; never a pass).  Data values are of uninterpreted sorts and user functions
uninterpreted, so a proof holds for every data type (:mod:`.terms`).

Examples
--------
>>> from gmaprewrite.schemes.library import load_library
>>> lib = load_library()
>>> find_counterexample(lib["remove_edge"], 12).proved
True
>>> cex = find_counterexample(lib["remove_edge_inconsistent"], 12)
>>> cex.darts, cex.stage
(8, 'instantiation')
"""

from typing import Any

from .encoding import BoundedGMap
from .laws import (
    Law,
    arithmetic,
    associative,
    commutative,
    equation,
    idempotent,
    identity,
)
from .model import Sym, model_algebra
from .overlap import find_overlap, register_overlap_decider
from .results import Counterexample, Proved, Unknown, Verdict
from .search import find_counterexample
from .semantic import Distinguished, semantic_consistency_violations, terms_equal

# the Z3 overlap decider answers the pairs of orbits the syntactic witness search of
# gmaprewrite.checks.overlap_risks leaves undecided (time-out: still undecided)
register_overlap_decider()

#: the campaign runner's names, imported on first use (PEP 562): ``python -m
#: gmaprewrite.smt.campaign`` runs that module as ``__main__``, and Python warns on
#: stderr when the package has imported it already
_CAMPAIGN = ("Job", "Row", "run_campaign", "summary_table")


def __getattr__(name: str) -> Any:
    if name in _CAMPAIGN:
        from . import campaign

        value = getattr(campaign, name)
        globals()[name] = value
        return value
    raise AttributeError(f"module 'gmaprewrite.smt' has no attribute {name!r}")


__all__ = [
    "BoundedGMap",
    "Counterexample",
    "Distinguished",
    "Job",
    "Law",
    "Proved",
    "Row",
    "Sym",
    "Unknown",
    "Verdict",
    "arithmetic",
    "associative",
    "commutative",
    "equation",
    "find_counterexample",
    "find_overlap",
    "idempotent",
    "identity",
    "model_algebra",
    "run_campaign",
    "semantic_consistency_violations",
    "summary_table",
    "terms_equal",
]
