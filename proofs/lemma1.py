"""Lemma 1 (topological consistency preservation of the topological extension).

Claim: if a rule satisfies Theorem 1's conditions, so does its topological extension
r⊕m (Def 10) along every kernel match.  Checked by **exhaustive enumeration** of every
kernel match into every G-map up to the bound, with the project's literal extension
and Theorem 1 checker (why enumeration and not the solver: :mod:`proofs._exhaustive`).

``python -m proofs.lemma1 --max-darts N``
"""

from __future__ import annotations

from ._exhaustive import exhaustive_proof

run, main = exhaustive_proof(
    "Lemma 1", {"Lemma 1": "holds", "Def 10 (extension exists)": "holds"}, __doc__ or ""
)

if __name__ == "__main__":  # pragma: no cover
    raise SystemExit(main())
