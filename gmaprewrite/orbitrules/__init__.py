"""Rules with orbit variables: one rule for every cell size (issue 9).

The paper's rules have fixed patterns; its authors' earlier work and their tool Jerboa
label rule nodes by **orbit types**: a node stands for a whole orbit of the matched
map, and its copies in R rename or delete dimensions (⟨0 1⟩ → ⟨0 _⟩), so one rule
triangulates any face (Poudret, Arnould, Comet, Le Gall 2008; Belhaouari, Arnould,
Le Gall, Bellet 2014).  This package builds them on the rule-scheme layer:

========================= =====================================================
module                    what
========================= =====================================================
:mod:`.words`             orbit words; the Coxeter group of the α's
:mod:`.rule`              :class:`OrbitRule`: orbit-labelled nodes, arcs, hooks, expressions
:mod:`.terms`             expressions: Ω_Map terms (Def 7) plus gathers; canonical forms
:mod:`.text`              the ``.orules`` format
:mod:`.conditions`        the orbit-variable conditions implying Theorem 1
:mod:`.consistency`       embedding consistency of expressions (E1–E4)
:mod:`.preconditions`     stated pre-conditions on the matched map (``requires triangles``)
:mod:`.unfold`            unfolding into an ordinary :class:`~gmaprewrite.schemes.RuleScheme`
:mod:`.engine`            direct application on the fast store: numpy (batches, large orbits)
:mod:`.plans`             one engine plan per hook-orbit shape: single applications
:mod:`.bounded`           bounded checks and counterexamples, replayed literally
:mod:`.library`           the modeller's library (``*.orules``)
========================= =====================================================

Examples
--------
>>> from gmaprewrite.gmap.build import polygon
>>> lib = load_orbit_library()
>>> for k in (3, 5, 8):
...     M = polygon(k)
...     _ = apply(lib["triangulate"], M, 0)
...     print(k, M.cell_counts())
3 (4, 6, 3)
5 (6, 10, 5)
8 (9, 16, 8)
"""

from .conditions import is_valid, rule_violations, topological_violations
from .consistency import embedding_violations
from .engine import OrbitApplication, apply, apply_batch, apply_everywhere, for_map
from .library import load_orbit_library
from .preconditions import Precondition, precondition_violations, require_preconditions
from .rule import OrbitRule
from .terms import Gather, parse_expression
from .text import dump_orules, load_orules, load_orules_file
from .unfold import Unfolding, apply_unfolded, unfold
from .words import format_word, parse_word

__all__ = [
    "Gather",
    "OrbitApplication",
    "OrbitRule",
    "Precondition",
    "Unfolding",
    "apply",
    "apply_batch",
    "apply_everywhere",
    "apply_unfolded",
    "dump_orules",
    "embedding_violations",
    "for_map",
    "format_word",
    "is_valid",
    "load_orbit_library",
    "load_orules",
    "load_orules_file",
    "parse_expression",
    "parse_word",
    "precondition_violations",
    "require_preconditions",
    "rule_violations",
    "topological_violations",
    "unfold",
]
