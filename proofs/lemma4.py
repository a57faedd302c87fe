"""Lemma 4 (embedding consistency preservation of the embedding propagation).

Claim: if r⊕m satisfies Thm 1 and Lemma 3's conclusions, the propagated rule exists
and satisfies Thm 1 and Thm 2 (full match included).  Checked by **exhaustive
enumeration** (:mod:`proofs._exhaustive`) on every extension the enumeration meets
whose hypotheses hold (whatever the scheme's own conditions), with the literal
propagation and the project's checkers.

``python -m proofs.lemma4 --max-darts N``
"""

from __future__ import annotations

from ._exhaustive import exhaustive_proof

run, main = exhaustive_proof("Lemma 4", {"Lemma 4": "holds"}, __doc__ or "")

if __name__ == "__main__":  # pragma: no cover
    raise SystemExit(main())
