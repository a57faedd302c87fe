"""The literal evaluation of orbit-rule expressions (``ExpressionEvaluation``: Def 8 plus
gathers) against the unfolding of their gathers into Ω_Map terms (``expand_gathers``,
then the literal evaluation of Def 8): the same value at every dart."""

from __future__ import annotations

import pytest
from hypothesis import given
from hypothesis import strategies as st

from gmaprewrite.errors import GmapRewriteError
from gmaprewrite.gmap.build import grid_quads
from gmaprewrite.orbitrules import load_orbit_library
from gmaprewrite.orbitrules.terms import Gather, evaluate_expression, expand_gathers
from gmaprewrite.schemes.terms import evaluate_node_term

from ..engine._kit import jitter_positions

LIB = load_orbit_library()
MAPS = [jitter_positions(grid_quads(2, 2), seed=s, exact=True) for s in range(2)]
GATHERING = [
    (name, node, emb, t)
    for name, r in LIB.items()
    for node, exprs in r.expressions.items()
    for emb, t in exprs.items()
    if any(isinstance(s, Gather) for s in t.subterms())
]


def test_the_library_has_gathering_expressions() -> None:
    assert {name for name, *_ in GATHERING} >= {"catmull_clark", "loop_subdivision"}


@pytest.mark.parametrize(("name", "node", "emb", "t"), GATHERING, ids=[g[0] for g in GATHERING])
@given(k=st.integers(0, 1), data=st.data())
def test_gathers_evaluate_as_their_unfolding(name, node, emb, t, k, data) -> None:
    M = MAPS[k]
    rule = LIB[name]
    d = data.draw(st.sampled_from(M.darts().tolist()), label="dart")
    asg = {h: d for h in rule.hooks}
    try:
        want = evaluate_node_term(
            expand_gathers(t, assignment=asg, view=M, algebra=rule.algebra),
            assignment=asg,
            view=M,
            algebra=rule.algebra,
        )
    except GmapRewriteError as exc:
        with pytest.raises(type(exc)):
            evaluate_expression(t, assignment=asg, view=M, algebra=rule.algebra)
        return
    assert evaluate_expression(t, assignment=asg, view=M, algebra=rule.algebra) == want
