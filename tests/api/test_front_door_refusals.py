"""The front door's refusals: one orbit-rule path for apply / apply_batch /
apply_everywhere, typed errors, and the lazy export list."""

from __future__ import annotations

import pytest

import gmaprewrite as gr
from gmaprewrite import api
from gmaprewrite.errors import (
    ArgumentTypeError,
    NotAGMapError,
    RuleError,
    UnsafeOrbitRuleError,
    UnsafeRuleError,
)
from gmaprewrite.examples import negative
from gmaprewrite.gmap.build import grid_quads
from gmaprewrite.orbitrules import apply as orbit_apply
from gmaprewrite.orbitrules import load_orules

#: breaks the orbit-variable conditions of Theorem 1: it renames the 0-arc of an edge's
#: darts to a 1-arc, so the old 1-neighbours keep an arc without reverse
UNSAFE = load_orules(
    "dimension 2\nembedding pos: <1 2> -> point2D\n"
    "rule r\n orbit <0>\n L:\n  n0 <0>\n R:\n  n0 <1>\nend"
)["r"]

VERBS = {
    "apply": lambda rule, M, **kw: gr.apply(rule, M, 2, **kw),
    "apply_batch": lambda rule, M, **kw: gr.apply_batch(rule, M, [2, 8], **kw),
    "apply_everywhere": lambda rule, M, **kw: gr.apply_everywhere(rule, M, **kw),
}


def test_the_lazy_export_list_is_the_front_doors():
    """``gmaprewrite._API`` (names loaded lazily, so that ``import gmaprewrite`` stays
    cheap) lists exactly ``api.__all__`` (``draw`` is the pictures package, made callable)."""
    assert sorted([*gr._API, "draw"]) == sorted(api.__all__)
    assert sorted(gr.__all__) == sorted([*api.__all__, "__version__"])
    for name in api.__all__:
        assert getattr(gr, name) is not None


def test_the_engine_refuses_an_unsafe_orbit_rule_with_a_typed_error():
    M = grid_quads(2, 2)
    before = M.copy()
    with pytest.raises(UnsafeOrbitRuleError) as info:
        orbit_apply(UNSAFE, M, 2)
    err = info.value
    assert isinstance(err, UnsafeRuleError) and isinstance(err, RuleError)
    assert err.violations and "'r'" in err.message
    assert before == M


@pytest.mark.parametrize("verb", sorted(VERBS))
def test_every_orbit_verb_refuses_the_unsafe_rule_checked(verb):
    M = grid_quads(2, 2)
    before = M.copy()
    with pytest.raises(UnsafeRuleError, match="applied unchecked") as info:
        VERBS[verb](UNSAFE, M)
    assert info.value.violations
    assert before == M


@pytest.mark.parametrize("verb", sorted(VERBS))
def test_every_orbit_verb_refuses_a_broken_result_unchecked(verb):
    M = grid_quads(2, 2)
    before = M.copy()
    with pytest.raises(NotAGMapError, match="left unchanged") as info:
        VERBS[verb](UNSAFE, M, check=False)
    assert info.value.violations
    assert before == M


@pytest.mark.parametrize("verb", sorted(VERBS))
def test_every_orbit_verb_undoes(verb):
    tri = gr.load_rules("modeller2d")["triangulate"]
    M = grid_quads(3, 2)
    before = M.copy()
    hooks = {"apply": 2, "apply_batch": [0, 8]}.get(verb)
    if verb == "apply_everywhere":
        app = gr.apply_everywhere(tri, M)
    else:
        app = getattr(gr, verb)(tri, M, hooks)
    assert app.applied == {"apply": 1, "apply_batch": 2}.get(verb, 6)
    assert len(app.created) > 0 and before != M
    app.undo()
    assert before == M


# -- wrong argument types: typed, naming the argument and the fix -------------------------------
M0 = gr.example("two_faces")
RED = gr.load_rules("paper")["red_face"]
FIG15A = negative.fig15a().rule  # a DPO rule of Def 1: verified, not applied
WRONG = [
    (lambda: gr.apply("red_face", M0, "h"), "rule", "gr.load_rules(FILE)['red_face']"),
    (lambda: gr.apply(gr.load_rules("paper"), M0, "h"), "rule", "pick one rule of the mapping"),
    (lambda: gr.apply(M0, RED, "h"), "rule", "the rule comes first"),
    (lambda: gr.apply(RED, "x.off", "h"), "M", "gr.read('x.off')"),
    (lambda: gr.apply(RED, M0.to_graph(), "h"), "M", "GMap.from_graph(G, n, embeddings)"),
    (lambda: gr.apply(RED, M0, "h", [1]), "params", "{name: value}"),
    (lambda: gr.apply_batch(RED, M0, "h"), "at", "for one place use gr.apply"),
    (lambda: gr.apply_everywhere("triangulate", M0), "rule", "gr.load_rules"),
    (lambda: gr.check("paper"), "rules", "gr.check(gr.load_rules('paper'))"),
    (lambda: gr.verify("red_face"), "rule", "gr.load_rules"),
    (lambda: gr.find_overlap(3), "rule", "gr.load_rules"),
    (lambda: gr.read(3), "path", "str or pathlib.Path"),
    (lambda: gr.write("x.off", M0), "M", "the map comes first"),
    (lambda: gr.example(3), "name", "'two_faces'"),
    (lambda: gr.load_rules(None), "spec", "str or pathlib.Path"),
    (lambda: gr.precondition_violations(RED, "m.off"), "M", "gr.read('m.off')"),
    (lambda: gr.apply(FIG15A, M0, "a"), "rule", "gmaprewrite.category.derive(G, rule, match)"),
]


@pytest.mark.parametrize(("call", "argument", "fix"), WRONG)
def test_wrong_argument_types_are_typed_errors_with_the_fix(call, argument, fix):
    with pytest.raises(ArgumentTypeError) as info:
        call()
    err = info.value
    assert err.argument == argument
    assert isinstance(err, TypeError)
    assert err.message.startswith("gr.") and f"{argument} must be" in err.message
    assert fix in err.message


def test_dpo_rules_are_verified_at_the_front_door():
    found = gr.find_counterexample(FIG15A, 4, dim=2, check="topology", timeout=30)
    assert found.kind == "counterexample" and len(found.G.nodes) == 2


def test_unknown_names_suggest_the_closest():
    with pytest.raises(gr.errors.UnknownNameError, match=r"did you mean 'two_faces'\?"):
        gr.example("two_face")
    with pytest.raises(gr.errors.UnknownNameError, match=r"did you mean 'modeller2d'\?"):
        gr.load_rules("modeler2d")
    with pytest.raises(gr.errors.UnknownNameError, match=r"did you mean 'paper'\?"):
        gr.load_rules("papr.rules")
    with pytest.raises(gr.errors.UnknownNameError) as info:
        gr.load_rules("zzz")
    assert "did you mean" not in str(info.value)
    assert gr.example("example:two_faces") == gr.example("two_faces")
    with pytest.raises(gr.errors.FileFormatError, match=r"gr\.example\('two_faces'\)"):
        gr.read("example:two_faces")


def test_check_passes_the_layer_options():
    assert not gr.check(FIG15A, dimension=2).safe
    rep = gr.check(gr.load_rules("paper"), overlap=False)
    assert all(v.theorem != "Lemma 2" for r in rep for v in r.verdicts)
    assert any(v.theorem == "Lemma 2" for r in gr.check(gr.load_rules("paper")) for v in r.verdicts)
