"""Theorem 3 (topological consistency preservation of instantiation).

Claim: if a rule scheme satisfies Theorem 1's conditions, its instantiated rule
((r_mV)⊕m)π, when it exists, satisfies them too.  Checked by **exhaustive
enumeration** of every kernel match into every G-map up to the bound (see
:mod:`proofs._exhaustive`), with the project's literal instantiation and checker.

``python -m proofs.theorem3 --max-darts N``
"""

from __future__ import annotations

from ._exhaustive import exhaustive_proof

run, main = exhaustive_proof("Theorem 3", {"Thm 3": "holds"}, __doc__ or "")

if __name__ == "__main__":  # pragma: no cover
    raise SystemExit(main())
