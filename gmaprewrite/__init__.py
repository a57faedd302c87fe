"""gmaprewrite — constraint-preserving graph transformation of generalized maps.

The front door (:mod:`gmaprewrite.api`): ``import gmaprewrite as gr`` gives the
user's verbs, for rule schemes (``.rules``) and orbit rules (``.orules``) alike —
:func:`read`, :func:`write`, :func:`example`, :func:`load_rules`, :func:`apply`,
:func:`apply_batch`, :func:`apply_everywhere`, :func:`check`, :func:`verify`,
:func:`find_counterexample`, :func:`find_overlap`, :func:`draw`,
:func:`precondition_violations` — with one argument
order (rule, map, where), one flag ``check=`` and one result type
:class:`Application`.  They are loaded on first use: ``import gmaprewrite`` imports
neither numpy, sympy, matplotlib nor z3, and introspection (``hasattr(gr, "draw")``,
``dir(gr)``, ``help(gr)``) imports none of sympy, matplotlib or z3 either: ``gr.draw``
is the :mod:`gmaprewrite.draw` package, whose picture functions (and matplotlib) load
on first use.

Layers, bottom up: :mod:`gmaprewrite.category` (partially labelled graphs, morphisms,
pushouts, pullbacks, DPO), :mod:`gmaprewrite.data` (signatures, terms, multisets,
algebras), :mod:`gmaprewrite.gmap` (orbits, G-maps, embeddings, quotients, the fast
store), :mod:`gmaprewrite.schemes` (rule schemes with node variables and their
instantiation), :mod:`gmaprewrite.checks` (Theorems 1–4), :mod:`gmaprewrite.smt`
(Z3), :mod:`gmaprewrite.engine` (compiled in-place application),
:mod:`gmaprewrite.orbitrules` (orbit variables).

Examples
--------
>>> import gmaprewrite as gr
>>> M = gr.example("two_faces")
>>> gr.apply(gr.load_rules("paper")["red_face"], M, "h").relabelled
8
"""

from __future__ import annotations

from typing import Any

__version__ = "0.1.0"

#: the front door's names, loaded from :mod:`gmaprewrite.api` on first use
_API = (
    "Application",
    "Color",
    "GMap",
    "Point",
    "Vector",
    "apply",
    "apply_batch",
    "apply_everywhere",
    "check",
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
)

__all__ = [*_API, "__version__", "draw"]


def __getattr__(name: str) -> Any:
    """The front door's names on first use (PEP 562), so that ``import gmaprewrite``
    stays cheap; sub-packages are imported as usual."""
    if name in ("draw", "errors"):  # draw: the pictures package, callable as a verb;
        import importlib  # errors: the exception types (gr.errors.PreconditionError …)

        return importlib.import_module(f".{name}", __name__)
    if name in _API:
        from . import api

        value = getattr(api, name)
        globals()[name] = value
        return value
    raise AttributeError(f"module 'gmaprewrite' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted({*globals(), *_API, "draw", "errors"})
