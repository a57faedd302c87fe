"""Theorem 4 (embedding consistency preservation of instantiation), checked with Z3.

Claim: if a rule scheme satisfies embedding consistency and labelling of extended
orbits (with Theorem 1) and the kernel match is non-overlapping, the instantiated rule
exists and satisfies Theorem 2 — so the application gives an embedded G-map.

What is checked (``python -m proofs.theorem4 --max-darts N``), with the scheme search
of :mod:`gmaprewrite.smt.schemes` (sorts and functions uninterpreted: every algebra)
restricted to non-overlapping kernel matches, replayed with ``apply_scheme``:

1. **Conditions ⇒ conclusion** for every library scheme the checker accepts
   (:func:`gmaprewrite.checks.theorem4_violations`, the corrected conditions):
   ``Proved`` up to N darts.
2. **The paper's conditions are not enough**: ``split_colours``
   (:func:`gmaprewrite.examples.negative.lemma3_gap`) passes the paper's syntactic
   conditions (``refine=False, extension=False``) and Z3 finds a non-overlapping
   counterexample — the gap in Lemma 3 (see :mod:`proofs.lemma3`).
3. **No hypothesis can be dropped**: embedding consistency (Fig 35), labelling of
   extended orbits (``sew_half_labelled``: a 2-sewing that joins an unlabelled vertex
   to a labelled one), non-overlap (Fig 38/40: the overlap search finds the triangle;
   without overlap face stretching is ``Proved``).
4. **Semantic consistency**: the edge removal with ``mix(e.col, g.col)`` on one side and
   ``mix(g.col, e.col)`` on the other fails the syntactic check, is ``Proved`` with the
   law "mix is commutative", and has a replayed counterexample without it.
5. **Exhaustive**: on every small map, the instance of a scheme passing the corrected
   conditions exists on every non-overlapping kernel match (:mod:`proofs._exhaustive`).
"""

from __future__ import annotations

import time
from collections.abc import Callable
from typing import Any

from gmaprewrite.checks import theorem1_violations, theorem4_violations
from gmaprewrite.gmap.topological import cell_counts
from gmaprewrite.schemes.library import load_library
from gmaprewrite.schemes.rulefile import load_rules
from gmaprewrite.smt import commutative, find_counterexample, find_overlap

from ._common import Report, main_for, verdict_text
from ._exhaustive import exhaustive_report

EXTRA = """
dimension 2
embedding pos: <1 2> -> point2D
embedding col: <0 1> -> color

rule sew_half_labelled
  doc "2-sew the free edges a-b and c-d; only the vertices of a and b are read."
  embedding pos: <1 2> -> point2D
  L:
    a [pos = a.pos]
    b [pos = b.pos]
    a -0- b
    c -0- d
    a -2- a
    b -2- b
    c -2- c
    d -2- d
  R:
    a [pos = a.pos]
    b [pos = b.pos]
    a -0- b
    c -0- d
    a -2- c
    b -2- d
end
"""


def extra_schemes() -> dict[str, Any]:
    """The schemes of this module (one per dropped hypothesis, the semantic case)."""
    return load_rules(EXTRA)


def run(
    max_darts: int = 16,
    *,
    timeout: float = 120.0,
    limit: int | None = None,
    exhaustive_darts: int = 4,
    names: tuple[str, ...] | None = None,
    budget: float | None = None,
    progress: Callable[[str], None] | None = None,
    runner: dict[str, Any] | None = None,
) -> Report:
    rep = Report(
        f"Theorem 4 — embedding consistency preservation of instantiation (N = {max_darts})"
    )
    lib = load_library()
    from gmaprewrite.examples.negative import fig35, lemma3_gap, swapped_mix

    subjects = [(f"lib:{k}", s) for k, s in lib.items() if names is None or k in names]
    subjects.append(("gap:split_colours", lemma3_gap().rule))
    for name, s in subjects:
        t1 = not theorem1_violations(s)
        t4 = not theorem4_violations(s)
        t4p = not theorem4_violations(s, refine=False, extension=False)
        t = time.perf_counter()
        v = find_counterexample(s, max_darts, nonoverlap=True, timeout=timeout)
        if t1 and t4:
            rep.add(
                name,
                "conditions ∧ non-overlap ⇒ embedded",
                "proved",
                verdict_text(v),
                v.proved,
                time.perf_counter() - t,
                getattr(v, "method", ""),
            )
        elif t1 and t4p:
            rep.add(
                name,
                "paper's conditions only (gap)",
                "counterexample",
                verdict_text(v),
                v.kind == "counterexample",
                time.perf_counter() - t,
                v.violations[0].message[:90] if v.kind == "counterexample" else "",
            )
        else:
            rep.add(
                name,
                "(conditions fail)",
                "any",
                verdict_text(v),
                v.kind != "unknown",
                time.perf_counter() - t,
                v.violations[0].condition if v.kind == "counterexample" else "",
            )
    extra = extra_schemes()
    cases = [
        ("Fig 35", fig35().rule, "Thm 4 embedding consistency"),
        ("sew_half_labelled", extra["sew_half_labelled"], "Thm 4 labelling of extended orbits"),
    ]
    for label, s, clause in cases:
        vs = {x.condition for x in theorem4_violations(s)}
        only = vs == {clause}
        t = time.perf_counter()
        v = find_counterexample(s, max_darts, nonoverlap=True, timeout=timeout)
        rep.add(
            label,
            f"only «{clause}» fails",
            "counterexample",
            verdict_text(v) + ("" if only else f"; checker {sorted(vs)}"),
            only and v.kind == "counterexample",
            time.perf_counter() - t,
            v.violations[0].condition if v.kind == "counterexample" else "",
        )
    fs = lib["face_stretch"]
    t = time.perf_counter()
    v = find_overlap(fs, max_darts, timeout=timeout)
    tri = v.kind == "counterexample" and v.darts == 6 and cell_counts(v.G, 2) == (3, 3, 1)
    rep.add(
        "Fig 40",
        "only non-overlap fails: triangle",
        "counterexample",
        verdict_text(v),
        tri,
        time.perf_counter() - t,
    )
    sw = swapped_mix()
    syntactic = bool(theorem4_violations(sw, refine=False, extension=False))
    t = time.perf_counter()
    v = find_counterexample(sw, max_darts, laws=[commutative("mix")], timeout=timeout)
    rep.add(
        "mix swapped + commutativity",
        "semantic: safe",
        "proved",
        verdict_text(v) + ("" if syntactic else "; syntactic check accepts it?"),
        v.proved and syntactic,
        time.perf_counter() - t,
    )
    t = time.perf_counter()
    v = find_counterexample(sw, max_darts, timeout=timeout)
    rep.add(
        "mix swapped, no law",
        "unsafe",
        "counterexample",
        verdict_text(v),
        v.kind == "counterexample",
        time.perf_counter() - t,
        v.violations[0].message[:90] if v.kind == "counterexample" else "",
    )
    ex = exhaustive_report(
        "",
        {"Thm 4 (instance exists)": "holds"},
        exhaustive_darts,
        limit=limit,
        budget=budget,
        progress=progress,
        runner=runner,
    )
    for line in ex.lines:
        line.subject = "exhaustive: " + line.subject
        rep.lines.append(line)
    return rep


main = main_for(run, __doc__ or "", 16)

if __name__ == "__main__":  # pragma: no cover
    raise SystemExit(main())
