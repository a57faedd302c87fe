"""Lemma 3 (embedding consistency preservation of the topological extension).

Claim: if r satisfies Thm 1, embedding consistency and labelling of extended orbits,
and the kernel match is non-overlapping (Lemma 2), then r⊕m satisfies embedding
consistency, the weak full match and labelling of extended orbits.  Checked by
**exhaustive enumeration** (:mod:`proofs._exhaustive`) twice:

- with the paper's hypotheses (syntactic consistency of L, K, R:
  ``theorem4_violations(refine=False, extension=False)``) — **it fails**: the scheme
  ``split_colours`` (:func:`gmaprewrite.examples.negative.lemma3_gap`; an edge removal
  colouring the two halves of the new face differently) passes them on a
  non-overlapping match, yet R⊕m is inconsistent, because the extension joins two
  R-orbits through the rest of the face.  The enumeration finds it on its own
  (8 darts), and so does Z3 (:mod:`proofs.theorem4`);
- with the corrected hypotheses of :func:`gmaprewrite.checks.theorem4_violations`
  (the terms of K- and R-orbits the extension can join are compared too) — it holds.

``python -m proofs.lemma3 --max-darts N``
"""

from __future__ import annotations

from ._exhaustive import exhaustive_proof

run, main = exhaustive_proof(
    "Lemma 3",
    {"Lemma 3 (paper's hypotheses)": "fails", "Lemma 3 (corrected hypotheses)": "holds"},
    __doc__ or "",
)

if __name__ == "__main__":  # pragma: no cover
    raise SystemExit(main())
