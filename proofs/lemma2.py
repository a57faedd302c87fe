"""Lemma 2 (non-overlap).

Claim: if the kernel match satisfies the non-overlap condition (two nodes of L in
different ⟨o⟩-orbits of L have images in different ⟨o⟩-orbits of G), the topological
extension produces no overlap in L⊕m, K⊕m, R⊕m.  Checked two ways:

- **exhaustive enumeration** (:mod:`proofs._exhaustive`) with the literal extension:
  the statement **holds for L⊕m and fails for K⊕m and R⊕m as stated** ("the proof is
  similar" is wrong): an edge removal along a non-overlapping match leaves c and d in
  different K-orbits that the rest of the face joins again in K⊕m; the corrected
  statement of :func:`gmaprewrite.checks.overlap.extension_overlap_violations`
  (``joined=True``) holds;
- **Z3** (:func:`gmaprewrite.smt.find_overlap`): for every library scheme, an overlapping
  kernel match that makes the instantiation fail, or ``Proved`` when none exists up to
  N darts.  Face stretching (Fig 38) must give the triangle of Fig 40.

``python -m proofs.lemma2 --max-darts N``
"""

from __future__ import annotations

import time
from collections.abc import Callable
from typing import Any

from gmaprewrite.gmap.topological import cell_counts
from gmaprewrite.schemes.library import load_library
from gmaprewrite.smt import find_overlap

from ._common import Report, main_for, verdict_text
from ._exhaustive import exhaustive_report


def run(
    max_darts: int = 6,
    *,
    timeout: float = 120.0,
    limit: int | None = None,
    names: tuple[str, ...] | None = None,
    solver_bound: int | None = None,
    solver_names: tuple[str, ...] | None = None,
    budget: float | None = None,
    progress: Callable[[str], None] | None = None,
    runner: dict[str, Any] | None = None,
) -> Report:
    rep = exhaustive_report(
        "Lemma 2",
        {
            "Lemma 2 (L⊕m)": "holds",
            "Lemma 2 (K⊕m, R⊕m as stated)": "fails",
            "Lemma 2 (K⊕m, R⊕m corrected)": "holds",
        },
        max_darts,
        limit=limit,
        names=names,
        budget=budget,
        progress=progress,
        runner=runner,
    )
    bound = solver_bound or max(12, max_darts)
    lib = load_library()
    for name, s in lib.items():
        if solver_names is not None and name not in solver_names:
            continue
        t = time.perf_counter()
        v = find_overlap(s, max(bound, len(s.L.nodes) + 4), timeout=timeout)
        if name == "face_stretch":
            tri = v.kind == "counterexample" and v.darts == 6 and cell_counts(v.G, 2) == (3, 3, 1)
            rep.add(
                "Z3 " + name,
                "overlap breaks it: a triangle",
                "counterexample",
                verdict_text(v) + (" triangle" if tri else ""),
                tri,
                time.perf_counter() - t,
                v.violations[-1].message[:80] if v.kind == "counterexample" else "",
            )
        elif name in ("translate_vertex", "red_face", "propagate_color"):
            rep.add(
                "Z3 " + name,
                "one node: no overlap",
                "proved",
                verdict_text(v),
                v.proved,
                time.perf_counter() - t,
            )
        else:
            rep.add(
                "Z3 " + name,
                "overlap search",
                "any",
                verdict_text(v),
                v.kind != "unknown",
                time.perf_counter() - t,
                v.violations[-1].condition if v.kind == "counterexample" else "",
            )
    return rep


main = main_for(run, __doc__ or "", 6)

if __name__ == "__main__":  # pragma: no cover
    raise SystemExit(main())
