"""F1 / F2 of the scheme encoding (:meth:`SchemeEncoding._differ`) against their literal
reading: "two labelled nodes in one class of the full closure have different values",
one disjunct per pair.  Z3 proves the two formulas equivalent under the encoding's
constraints for every library scheme (and for the paper's negative ones)."""

from __future__ import annotations

import pytest
import z3

from gmaprewrite.examples.negative import NEGATIVE_EXAMPLES, lemma3_gap
from gmaprewrite.schemes.library import load_library
from gmaprewrite.schemes.scheme import complete_scheme
from gmaprewrite.smt.encoding import BoundedGMap
from gmaprewrite.smt.schemes import SchemeEncoding, _disj
from gmaprewrite.smt.shape import RuleShape
from gmaprewrite.smt.topology import TopologyEncoding

LIB = load_library()
SCHEMES = {**LIB, "fig35": NEGATIVE_EXAMPLES["35"]().rule, "gap": lemma3_gap().rule}


def _encoding(scheme, extra_darts: int = 2):
    c = complete_scheme(scheme, scheme.embeddings)
    shape = RuleShape.of(c.L, c.K, c.R, scheme.dimension)
    M = BoundedGMap(len(shape.order) + extra_darts, scheme.dimension, extra=len(shape.added))
    topo = TopologyEncoding(shape, M)
    return SchemeEncoding(c, M, shape, topo), M, topo, shape


def _pairwise(enc: SchemeEncoding, which: str) -> z3.BoolRef:
    """The literal F1 (which="L") or F2 ("R"): every pair on the full closure."""
    out = []
    for emb in enc.embeddings:
        V = (enc.VL if which == "L" else enc.VR)[emb.name]
        S = (enc.SG if which == "L" else enc.SR)[emb.name]
        xs = list(V)
        for a in range(len(xs)):
            for b in range(a + 1, len(xs)):
                x, y = xs[a], xs[b]
                if S[x, y] is not False and not V[x].eq(V[y]):
                    joined = z3.BoolVal(True) if S[x, y] is True else S[x, y]
                    out.append(z3.And(joined, V[x] != V[y]))
    return _disj(out)


@pytest.mark.parametrize("name", sorted(SCHEMES))
def test_f1_f2_equal_their_pairwise_reading(name: str) -> None:
    enc, M, topo, _shape = _encoding(SCHEMES[name])
    parts = enc.parts()
    s = z3.Solver()
    s.set("timeout", 60_000)
    s.add(M.axioms())
    s.add(topo.match_constraints())
    s.add(enc.constraints())
    for which, key in (("L", "F1"), ("R", "F2")):
        s.push()
        s.add(parts[key] != _pairwise(enc, which))
        assert s.check() == z3.unsat, (name, key)
        s.pop()


def test_the_comparison_is_not_vacuous() -> None:
    """F2 of the inconsistent rule (Fig 35's remove_edge) is satisfiable under the
    constraints: the equivalence above compares formulas that can hold."""
    enc, M, topo, _shape = _encoding(LIB["remove_edge_inconsistent"])
    s = z3.Solver()
    s.add(*M.axioms(), *topo.match_constraints(), *enc.constraints())
    assert s.check(enc.parts()["F2"]) == z3.sat
