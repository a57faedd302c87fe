"""Critical pairs of G-map rule schemes: each is a real conflict (replayed from scratch),
and on maps of at most N darts no conflict lies outside the pairs found."""

import contextlib
import json
from functools import cache

import pytest
from hypothesis import given
from hypothesis import strategies as st

from gmaprewrite.category import is_isomorphic
from gmaprewrite.checks.critical_pairs import (
    CriticalPair,
    conflict_matrix,
    critical_pairs,
    essential_pairs,
    label_map,
    overlap_graph,
    restriction,
)
from gmaprewrite.checks.critical_pairs import _relevant as relevant
from gmaprewrite.errors import GmapRewriteError
from gmaprewrite.examples.objects import COL, POS
from gmaprewrite.gmap.constraints import is_gmap
from gmaprewrite.gmap.enumeration import completions
from gmaprewrite.schemes.independence import independence_violations, replay, scheme_step
from gmaprewrite.schemes.instantiate import find_kernel_matches
from gmaprewrite.schemes.library import load_library
from gmaprewrite.strategies import gmaps

PAIRS = [
    ("translate_vertex", "translate_vertex"),
    ("translate_vertex", "red_face"),
    ("translate_vertex", "fold_edge"),
    ("red_face", "propagate_color"),
    ("fold_edge", "fold_edge"),
]
BOUND = 4


@cache
def cps(a: str, b: str, bound: int = BOUND):
    lib = load_library()
    return tuple(critical_pairs(lib[a], lib[b], bound))


@pytest.mark.parametrize("a,b", PAIRS)
def test_every_critical_pair_is_a_conflict_replayed_from_scratch(a, b):
    lib = load_library()
    for cp in cps(a, b):
        W = cp.witness
        assert is_gmap(W.graph, 2)
        x = scheme_step(lib[a], W, cp.first.node_map, cp.first.params)
        y = scheme_step(lib[b], W, cp.second.node_map, cp.second.params)
        viol = independence_violations(x, y)
        assert viol and {v.clause for v in viol} == set(cp.clauses)
        assert replay(x, y).outcome == cp.outcome
        assert is_isomorphic(overlap_graph(x, y, relevant(W, viol)), cp.overlap)


def _conflicts_on(G, a, b, steps_too=False):
    lib = load_library()
    s1, s2 = lib[a], lib[b]
    steps = []
    for s in (s1, s2):
        out = []
        for m in find_kernel_matches(s, G):
            with contextlib.suppress(GmapRewriteError):  # does not apply there
                out.append(scheme_step(s, G, m, cps_params(s)))
        steps.append(out)
    for x in steps[0]:
        for y in steps[1]:
            viol = independence_violations(x, y)
            if viol:
                ov = overlap_graph(x, y, relevant(G, viol))
                yield CriticalPair(x, y, tuple(viol), ov, "generic") if steps_too else ov


def cps_params(s):
    from gmaprewrite.checks.critical_pairs import _params

    return _params(s, None)


@given(gmaps(dim=2, max_darts=BOUND), st.sampled_from(PAIRS))
def test_no_conflict_outside_the_critical_pairs(M, pair):
    """Random maps (made by sewing, not by the enumeration) of at most N darts: every
    conflicting pair of applications has the overlap of a critical pair found."""
    a, b = pair
    G = label_map(M.to_graph().unlabelled(), 2, (POS, COL), "generic")
    found = [cp.overlap for cp in cps(a, b)]
    for ov in _conflicts_on(G, a, b):
        assert any(is_isomorphic(ov, f) for f in found), (a, b, ov)


@cache
def essential(a: str, b: str):
    return tuple(essential_pairs(cps(a, b)))


@given(gmaps(dim=2, max_darts=BOUND), st.sampled_from(PAIRS))
def test_every_conflict_extends_an_essential_pair(M, pair):
    """Random maps of at most N darts: every conflicting pair of applications is an
    essential critical pair or extends one (more darts identified, more orbits shared,
    the same reasons or more)."""
    a, b = pair
    G = label_map(M.to_graph().unlabelled(), 2, (POS, COL), "generic")
    ess = essential(a, b)
    for c in _conflicts_on(G, a, b, steps_too=True):
        assert any(
            is_isomorphic(c.overlap, q.overlap) or restriction(q, c) is not None for q in ess
        ), (a, b, c.describe())


@pytest.mark.parametrize("a,b", [*PAIRS, ("remove_edge", "remove_edge")])
def test_essential_pairs_cover_the_critical_pairs(a, b):
    bound = 8 if a == "remove_edge" else BOUND
    every = cps(a, b, bound)
    ess = essential_pairs(every)
    assert set(map(id, ess)) <= set(map(id, every))
    for p in every:
        assert p in ess or any(restriction(q, p) is not None for q in ess), p.describe()
        for q in ess:  # an essential pair extends no other essential one
            assert q is p or p not in ess or restriction(q, p) is None


def test_essential_reduction_is_not_vacuous():
    # two translations: sharing the dart only adds an identification to sharing the vertex
    ess = essential("translate_vertex", "translate_vertex")
    assert [cp.kind for cp in ess] == ["orbit overlap"]
    assert len(cps("translate_vertex", "translate_vertex")) == 2
    lib = load_library()
    got = critical_pairs(lib["translate_vertex"], lib["translate_vertex"], BOUND, essential=True)
    assert [cp.kind for cp in got] == ["orbit overlap"]


def test_completeness_is_not_vacuous():
    """The random maps above do produce conflicts, of both kinds."""
    kinds = {cp.kind for cp in cps("translate_vertex", "translate_vertex")}
    assert kinds == {"kernel overlap", "orbit overlap"}
    G = label_map(
        next(iter(completions(load_library()["fold_edge"].L.unlabelled(), 2, 4))),
        2,
        (POS, COL),
        "generic",
    )
    assert list(_conflicts_on(G, "translate_vertex", "fold_edge"))


def test_the_library_examples():
    assert cps("translate_vertex", "red_face") == ()
    tf = cps("translate_vertex", "fold_edge")
    assert tf and {cp.outcome for cp in tf} == {"diverge"}  # the new vertex reads the moved one
    ff = cps("fold_edge", "fold_edge")
    assert ff and {cp.outcome for cp in ff} == {"disable"}  # one border edge split twice


def test_edge_removal_with_itself_on_one_edge():
    lib = load_library()
    pairs = critical_pairs(lib["remove_edge"], lib["remove_edge"], 8)
    same = [
        cp
        for cp in pairs
        if all(cp.first.node_map[x] == cp.second.node_map[x] for x in cp.first.node_map)
    ]
    assert same and all(cp.outcome == "disable" for cp in same)
    assert {"delete–use"} <= set(same[0].clauses)


def test_translation_against_barycentric_triangulation_conflicts_through_the_barycentre():
    lib = load_library()
    pairs = critical_pairs(lib["translate_vertex"], lib["triangulate_bary"], 6)
    assert pairs and {cp.outcome for cp in pairs} == {"diverge"}
    assert all("change–use" in cp.clauses for cp in pairs)


def test_matrix_text_and_json():
    lib = load_library()
    cm = conflict_matrix(lib, 3, names=["translate_vertex", "red_face", "fold_edge"])
    assert cm.cell("translate_vertex", "red_face") == "·"
    assert cm.cell("red_face", "translate_vertex") == "·"
    assert "V" in cm.cell("translate_vertex", "fold_edge")
    import json

    data = json.loads(cm.to_json())
    assert data["names"] == ["translate_vertex", "red_face", "fold_edge"]
    assert any(p["critical_pairs"] for p in data["pairs"])
    assert ("translate_vertex", "red_face") in cm.independent_pairs()
    with pytest.raises(GmapRewriteError, match="no rule"):
        conflict_matrix(lib, 3, names=["nope"])


def test_dimension_mismatch_is_refused():
    from gmaprewrite.schemes.library import load_library_file

    s3 = load_library_file("springs3d.rules")
    s2 = load_library()["red_face"]
    with pytest.raises(GmapRewriteError, match="dimension"):
        critical_pairs(s2, next(iter(s3.values())), 3)


CHEAP = [
    "translate_vertex",
    "red_face",
    "propagate_color",
    "fold_edge",
    "sew_edges",
    "face_stretch",
]


def _same_result(fast, lit):
    assert len(fast) == len(lit)
    for f, g in zip(fast, lit):
        assert (f.first.name, f.second.name) == (g.first.name, g.second.name)
        assert f.first.node_map == g.first.node_map and f.second.node_map == g.second.node_map
        assert f.witness.graph == g.witness.graph and f.labelling == g.labelling
        assert f.clauses == g.clauses and f.kind == g.kind
        assert is_isomorphic(f.overlap, g.overlap)


@given(st.sampled_from(CHEAP), st.sampled_from(CHEAP), st.integers(1, 4))
def test_fast_path_equals_the_literal_enumeration(a, b, bound):
    """The fast path (overlap keys, orbit numbers per map) gives the pairs of the literal
    one (isomorphism search, orbits per dart): same witnesses, matches, reasons."""
    lib = load_library()
    fast = critical_pairs(lib[a], lib[b], bound)
    lit = critical_pairs(lib[a], lib[b], bound, method="literal")
    _same_result(fast, lit)


def test_fast_path_equals_the_literal_one_on_larger_patterns():
    lib = load_library()
    for a, b, n in [("red_face", "remove_edge", 8), ("remove_edge", "remove_edge", 8)]:
        fast = critical_pairs(lib[a], lib[b], n)
        assert fast
        _same_result(fast, critical_pairs(lib[a], lib[b], n, method="literal"))
    with pytest.raises(GmapRewriteError, match="method"):
        critical_pairs(lib["red_face"], lib["red_face"], 2, method="quick")


@pytest.fixture
def no_enumeration(monkeypatch):
    import gmaprewrite.checks.critical_pairs as cp

    def refuse(*args, **kwargs):
        raise AssertionError("the maps were enumerated before the bound was checked")

    monkeypatch.setattr(cp, "completions", refuse)


def test_absurd_bounds_are_refused_before_any_work(no_enumeration):
    from gmaprewrite.checks.critical_pairs import MAX_EXTRA_DARTS, max_darts_limit
    from gmaprewrite.errors import LimitError

    lib = load_library()
    tv, fe = lib["translate_vertex"], lib["fold_edge"]
    assert max_darts_limit(tv, fe) == 2 + MAX_EXTRA_DARTS  # the larger pattern + the margin
    with pytest.raises(LimitError, match=r"max_darts 100000 is above the limit of 10 darts"):
        critical_pairs(tv, fe, 100000)
    with pytest.raises(LimitError, match=r"max_darts 11 is above the limit of 10 darts"):
        critical_pairs(fe, tv, 11)
    with pytest.raises(LimitError, match=r"margin 100000 is above the limit"):
        critical_pairs(tv, fe, margin=100000)
    for bad in (0, -3, 2.5, True, "3"):
        with pytest.raises(LimitError, match="must be a positive integer"):
            critical_pairs(tv, tv, bad)
    # the matrix checks every pair before the first enumeration
    with pytest.raises(LimitError, match="limit of 10 darts for fold_edge × fold_edge"):
        conflict_matrix(lib, 11, names=["fold_edge"])
    # … and names the pair of the lowest limit (not the first), with its parts
    with pytest.raises(LimitError, match="limit of 9 darts for translate_vertex × tr") as e:
        conflict_matrix(lib, 11, names=["fold_edge", "translate_vertex"])
    assert (e.value.bound, e.value.limit) == (11, 9)
    assert e.value.subject == "translate_vertex × translate_vertex"
    assert "grows about 3–5 times per dart" in e.value.reason
    # an independence certificate asks the same
    from gmaprewrite.checks.critical_pairs import independence_certificate

    with pytest.raises(LimitError):
        independence_certificate(fe, 10**6)


def test_max_extra_raises_the_limit(monkeypatch):
    import gmaprewrite.checks.critical_pairs as cp

    lib = load_library()
    calls = []
    monkeypatch.setattr(cp, "completions", lambda L, n, N: calls.append(N) or iter(()))
    assert critical_pairs(lib["red_face"], lib["red_face"], 20, max_extra=19) == []
    import numpy as np

    assert critical_pairs(lib["red_face"], lib["red_face"], np.int64(9)) == []  # any integer
    assert calls == [20, 9]


def test_conflict_matrix_progress_counts_pairs():
    lib = load_library()
    seen = []
    conflict_matrix(lib, 2, names=["translate_vertex", "red_face"], progress=seen.append)
    starts = [s for s in seen if not s.endswith("maps")]
    assert starts == [
        "[0/3] translate_vertex × translate_vertex",
        "[1/3] translate_vertex × red_face",
        "[2/3] red_face × red_face",
        "[3/3] red_face × red_face",
    ]


def test_reprs_are_short_summaries_naming_the_schemes_and_the_bound():
    """A pair holds two applications on a witness map: its dataclass repr dumped them
    (22 kB for one pair of paper.rules); the summary names what a reader needs."""
    lib = load_library()
    cps = critical_pairs(lib["remove_edge"], lib["remove_edge"], max_darts=6)
    assert cps
    for cp in cps:
        text = repr(cp)
        assert len(text) < 300, text
        assert text.startswith("<CriticalPair remove_edge × remove_edge: ")
        assert cp.kind in text and all(c in text for c in cp.clauses)
        assert f"map of {len(cp.witness.graph.nodes)} darts" in text
    m = conflict_matrix({k: lib[k] for k in ("translate_vertex", "red_face")}, max_darts=4)
    conflicting = sum(1 for c in m.pairs.values() if c)
    assert repr(m) == (
        "<ConflictMatrix of 2 scheme(s) translate_vertex, red_face: "
        f"{conflicting} of {len(m.pairs)} pair(s) with critical pairs on maps of at most 4 darts>"
    )


# -- time-outs of the matrix (the whole-file work is quadratic in the rules) -----------------
SMALL = ["translate_vertex", "red_face", "fold_edge"]


def _outcomes(cps):
    return sorted((cp.kind, cp.clauses, cp.outcome) for cp in cps)


def _map_clock(monkeypatch):
    """A clock that moves one second per map enumerated (deterministic: no real time)."""
    import gmaprewrite.checks.critical_pairs as cp

    now = [0.0]
    real = cp.completions

    def ticking(*args, **kwargs):
        for G in real(*args, **kwargs):
            now[0] += 1.0
            yield G

    monkeypatch.setattr(cp, "completions", ticking)
    monkeypatch.setattr(cp, "_clock", lambda: now[0])
    return now


def test_a_pair_stopped_at_its_timeout_is_undecided_never_independent(monkeypatch):
    lib = load_library()
    full = conflict_matrix(lib, 2, names=SMALL)
    assert ("translate_vertex", "red_face") in full.independent_pairs()
    _map_clock(monkeypatch)
    # every pair stops at its first map: one second has passed, the time-out is half of it
    cut = conflict_matrix(lib, 2, names=SMALL, timeout=0.5)
    assert cut.undecided == frozenset(full.pairs)
    assert cut.independent_pairs() == []
    assert cut.cell("translate_vertex", "red_face") == "?"  # "·" would be a false verdict
    assert "? undecided: 6 of 6 pair(s) stopped at the time-out of 0.5 s per pair" in cut.text()
    doc = json.loads(cut.to_json())
    assert doc["timeout"] == 0.5 and len(doc["undecided"]) == 6
    assert {p["decided"] for p in doc["pairs"]} == {False}
    assert "6 undecided (time-out)" in repr(cut)


def test_a_budget_decides_a_prefix_of_the_pairs_and_leaves_the_rest_undecided(monkeypatch):
    """For every budget: a decided pair is exactly the unbounded one, an undecided pair
    holds only real critical pairs of it and is never independent; some budget splits."""
    lib = load_library()
    full = conflict_matrix(lib, 2, names=SMALL)
    now = _map_clock(monkeypatch)
    conflict_matrix(lib, 2, names=SMALL)
    total = int(now[0])  # maps enumerated by the whole matrix
    split = False
    for budget in range(1, total + 2):
        now[0] = 0.0
        cut = conflict_matrix(lib, 2, names=SMALL, budget=budget - 0.5)
        for ab, cps in cut.pairs.items():
            got, want = _outcomes(cps), _outcomes(full.pairs[ab])
            if cut.decided(*ab):
                assert got == want, (budget, ab)
            else:
                assert all(x in want for x in got), (budget, ab)
                assert ab not in cut.independent_pairs()
        split |= 0 < len(cut.undecided) < len(cut.pairs)
        if budget == total + 1:
            assert cut.undecided == frozenset()
            assert cut.text() == full.text()
    assert split


def test_bad_time_limits_are_refused_before_any_work(no_enumeration):
    from gmaprewrite.errors import LimitError

    lib = load_library()
    for what in ("timeout", "budget"):
        for bad in (0, -1, float("nan"), float("inf"), True, "5"):
            with pytest.raises(LimitError, match=f"{what} .*positive finite number of seconds"):
                conflict_matrix(lib, 2, names=SMALL, **{what: bad})


def test_the_picture_greys_an_undecided_pair_instead_of_colouring_it_independent(monkeypatch):
    from gmaprewrite.draw.conflicts import _COLOURS, draw_conflict_matrix

    lib = load_library()
    names = ["translate_vertex", "red_face"]
    full = conflict_matrix(lib, 2, names=names)
    _map_clock(monkeypatch)
    cut = conflict_matrix(lib, 2, names=names, timeout=0.5)

    def colours(cm):
        ax = draw_conflict_matrix(cm).axes[0]
        return {tuple(round(c, 2) for c in p.get_facecolor()[:3]) for p in ax.patches}

    assert _COLOURS["independent"] in colours(full)  # translate_vertex × red_face
    assert colours(cut) == {_COLOURS["undecided"]}
