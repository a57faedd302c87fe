"""The vectorised batch walks the orbits it needs instead of labelling the whole map
(issue 13: a local application must not cost O(size of the map)).

``engine.batch._orbit_owners`` walks the orbits of groups of darts at once; the
vectorised batch uses it for the orbits its matches touch and for its classes' result
orbits (after the relinks).  Checked here: the walk is the whole map's labelling
(``GMap.orbit_ids``) on random maps, also past its round budget; on plans without
Lemma 2's check (every class walked: sew_a1, sew_a2, SewA3) the batch decides
"vectorised or per match" exactly as the whole-map labelling decided it before; and the
fallbacks of the walk (whole-map labelling, class by class) write the same map bit for
bit.
"""

from __future__ import annotations

import contextlib

import numpy as np
import pytest
from hypothesis import event, given, settings
from hypothesis import strategies as st

from gmaprewrite.data import Point, Vector
from gmaprewrite.engine import Engine, EngineError
from gmaprewrite.engine import batch as batch_mod
from gmaprewrite.engine.batch import _layout, _orbit_owners, apply_batch
from gmaprewrite.errors import GmapRewriteError
from gmaprewrite.gmap.build import grid_quads, polygon
from gmaprewrite.orbitrules import apply_batch as orbit_batch
from gmaprewrite.orbitrules import apply_everywhere, load_orbit_library
from gmaprewrite.orbitrules import plans as plans_mod
from gmaprewrite.orbitrules.engine import _prepare
from gmaprewrite.schemes.library import load_library
from gmaprewrite.strategies import embedded_gmaps, gmaps, surfaces

from .._faults import check_every_position
from ..orbitrules._kit import cubes_row, params_for, sewing_pairs
from ._kit import same_snapshot, snapshot

ORBIT = load_orbit_library()
SCHEMES = load_library()


def reference_owners(M, dims, seeds, rows):
    """What the walk must return, from the whole map's labelling: ``None`` when two
    groups share an orbit, else ``{group: darts of its orbits}``."""
    ids = M.orbit_ids(dims)
    group_of: dict[int, int] = {}
    for d, r in zip(seeds.tolist(), rows.tolist()):
        if group_of.setdefault(int(ids[d]), r) != r:
            return None
    live = M.darts().tolist()
    out: dict[int, set[int]] = {}
    for d in live:
        r = group_of.get(int(ids[d]))
        if r is not None:
            out.setdefault(r, set()).add(d)
    return out


def as_groups(got):
    if got is None:
        return None
    darts, owner = got
    assert len(set(darts.tolist())) == len(darts)  # every dart once
    out: dict[int, set[int]] = {}
    for d, r in zip(darts.tolist(), owner.tolist()):
        out.setdefault(r, set()).add(d)
    return out


@contextlib.contextmanager
def walking(rounds: bool = True):
    """The walk forced on maps of every size (no share of the map labels it whole);
    without *rounds*, no round either: the whole map labelled."""
    share, budget = batch_mod.WALK_SHARE, batch_mod.WALK_ROUNDS
    batch_mod.WALK_SHARE = 0
    if not rounds:
        batch_mod.WALK_ROUNDS = -(10**9)
    try:
        yield
    finally:
        batch_mod.WALK_SHARE, batch_mod.WALK_ROUNDS = share, budget


some_maps = st.one_of(
    gmaps(dim=st.integers(1, 3), max_darts=14),
    surfaces(max_size=3),
)


@settings(max_examples=150)
@given(st.data(), st.booleans())
def test_the_walk_is_the_whole_map_labelling(data, budget):
    """Random maps, orbit types and groups of darts (a group's darts may lie in several
    orbits; two groups may share an orbit or a dart): the walk gives every dart of the
    groups' orbits once with its group, or ``None`` exactly when two groups' orbits
    meet — by walking, and with no round budget (the whole map labelled instead)."""
    M = data.draw(some_maps)
    n = M.n
    dims = tuple(sorted(data.draw(st.sets(st.integers(0, n), min_size=1))))
    ds = M.darts().tolist()
    k = data.draw(st.integers(1, 4))
    seeds, rows = [], []
    for r in range(k):
        for d in data.draw(st.lists(st.sampled_from(ds), min_size=1, max_size=3, unique=True)):
            seeds.append(d)
            rows.append(r)
    seeds_a, rows_a = np.array(seeds, dtype=np.int64), np.array(rows, dtype=np.int64)
    expect = reference_owners(M, dims, seeds_a, rows_a)
    with walking(rounds=budget):
        got = as_groups(_orbit_owners(M, dims, seeds_a, rows_a))
    event("apart" if expect is not None else "meet")
    assert got == expect


# -- the decision of plans without Lemma 2's check -------------------------------------------------
def shape_plan(rule, M, hook):
    C = _prepare(rule, M, False)
    P = plans_mod.plans_of(C, M.embeddings)
    steps = plans_mod._shape(M, hook, tuple(rule.orbit), plans_mod.LIMIT)
    return P.plan(steps)


def matches_of(M, plan, rows):
    """Each row's match (darts in L-node order) by the plan's walk, or ``None`` when a
    row does not match or two matches share a dart (decided before the orbit checks,
    alike on both sides)."""
    A = M.lowlevel().alpha
    out = []
    for hooks in rows:
        m = list(hooks) + [None] * (plan.n_left - len(hooks))
        for s, i, t in plan.walk:
            m[t] = int(A[i, m[s]])
        if any(int(A[i, m[s]]) != m[t] for s, i, t in plan.closes) or len(set(m)) < len(m):
            return None
        out.append(m)
    flat = [d for m in out for d in m]
    return out if len(set(flat)) == len(flat) else None


def whole_map_decision(M, plan, matches) -> bool:
    """The decision before the walks (the whole map labelled twice): vectorised when
    the matches touch pairwise distinct orbits of each rewritten embedding and, after
    the relinks, no two classes of one embedding end in one orbit."""
    for e in plan.embeddings:
        if not any(c.emb == e.name and c.mode == "traverse" for c in plan.classes):
            continue
        ids = M.orbit_ids(e.orbit)
        seen: dict[int, int] = {}
        for n, m in enumerate(matches):
            for o in {int(ids[d]) for d in m}:
                if seen.setdefault(o, n) != n:
                    return False
    G = M.copy()
    A = G.lowlevel().alpha
    for m in matches:
        for i, r, t in plan.relinks:
            A[i, m[r]] = m[t] if t >= 0 else -1
    G.lowlevel().touch()
    for emb in {c.emb for c in plan.classes}:
        dims = next(c.dims for c in plan.classes if c.emb == emb)
        ids = G.orbit_ids(dims)
        firsts = [int(ids[m[c.nodes[0]]]) for m in matches for c in plan.classes if c.emb == emb]
        if len(set(firsts)) != len(firsts):
            return False
    return True


#: Why the vectorised path declines when its orbit checks refuse the batch.
ORBIT_REASONS = ("two walked classes meet", "two matches touch")


def walked_decision(M, plan, rows) -> str | None:
    """``None`` when the engine's batch runs vectorised (walking its orbits), else why
    it declines."""
    try:
        with walking():
            apply_batch(
                Engine(M.copy(), history=0, check_overlap=False),
                plan,
                np.asarray(rows, dtype=np.int64),
                mode="simultaneous",
                skip=(),
                vectorise=True,
            )
    except EngineError as exc:
        return str(exc).split("does not apply: ", 1)[-1]
    return None


def same_decision(M, plan, rows, matches) -> bool | None:
    """Whether the batch's decision is the whole-map one (``None``: it declined for a
    reason outside the orbit checks, which both sides meet alike before or after
    them)."""
    old = whole_map_decision(M, plan, matches)
    why = walked_decision(M, plan, rows)
    if why is None:
        return old
    if why.startswith(ORBIT_REASONS):
        return not old
    return None


def floats(k: int):
    c = st.sampled_from([0.0, 0.5, 1.0, -1.5])
    return st.tuples(*[c] * k).map(lambda xs: Point(*xs))


SEWS = {2: ["sew_a1", "sew_a2"], 3: ["sew_a3_3d"]}  # plans without Lemma 2's check
float_maps_2d = st.one_of(
    embedded_gmaps(
        ["pos: <1 2> -> point2D"],
        maps=gmaps(dim=2, max_darts=12),
        values={"point2D": floats(2)},
    ),
    surfaces(max_size=3),
)
float_maps = st.one_of(
    float_maps_2d,
    embedded_gmaps(
        ["pos: <1 2 3> -> point3D"],
        maps=gmaps(dim=3, max_darts=16),
        values={"point3D": floats(3)},
    ),
)


@settings(max_examples=500)
@given(st.data())
def test_the_walks_decide_as_the_whole_map_labelling(data):
    """sew_a1 / sew_a2 / SewA3 batches of 1–4 matches at random darts of random maps:
    the walk of the classes' result orbits (with the matches' orbits left to it: these
    rules only join orbits) decides "vectorised" exactly when the old whole-map test
    did."""
    M = data.draw(float_maps)
    name = data.draw(st.sampled_from(SEWS[M.n]))
    rule = ORBIT[name]
    i = 3 if name == "sew_a3_3d" else int(name[-1])
    free = [d for d in M.darts().tolist() if M.alpha(d, i) == d]  # where a sewing can match
    if len(free) < 2:
        event("fewer than two free darts")
        return
    k = data.draw(st.integers(1, 4))
    rows = [data.draw(st.lists(st.sampled_from(free), min_size=2, max_size=2)) for _ in range(k)]
    sp = shape_plan(rule, M, rows[0][0])
    if sp is None or sp.overlap:
        event("no plan without Lemma 2's check")
        return
    assert sp.plan.n_added == 0 and not sp.plan.deleted
    matches = matches_of(M, sp.plan, rows)
    if matches is None:
        event("no match, or two matches share a dart")
        return
    same = same_decision(M, sp.plan, rows, matches)
    event(f"whole-map decision: {whole_map_decision(M, sp.plan, matches)}, same: {same}")
    assert same is not False


def test_the_decisions_cover_every_case():
    """Batches for each outcome of the decision, on both sides: apart; result orbits
    coinciding (the matches apart); the matches' orbits shared."""
    sp_cases = []
    # sew_a2 of two edges of one square sharing a vertex: one result orbit, two classes
    P4 = polygon(4)
    sp_cases.append((P4, ORBIT["sew_a2"], [[0, 2]], False))
    # sew_a2 at two far edges of a 2x1 grid's border: apart
    G = grid_quads(3, 1)
    border = [d for d in G.darts().tolist() if G.alpha(d, 2) == d]
    a, b = border[0], border[-1]
    sp_cases.append((G, ORBIT["sew_a2"], [[a, b]], None))
    # SewA3 of a row of cubes: apart; two sewings of one face pair: shared orbits
    C = cubes_row(4)
    pairs = sewing_pairs(C, 4)
    sp_cases.append((C, ORBIT["sew_a3_3d"], [list(p) for p in pairs], True))
    seen = set()
    for M, rule, rows, expect in sp_cases:
        sp = shape_plan(rule, M, rows[0][0])
        matches = matches_of(M, sp.plan, rows)
        assert matches is not None
        old = whole_map_decision(M, sp.plan, matches)
        assert same_decision(M, sp.plan, rows, matches) is True
        if expect is not None:
            assert old == expect
        seen.add(old)
    assert seen == {True, False}
    # two sewings of a hexagon's edges 0|1 with 2|3 and 4|5 with 6|7: the matches
    # share the vertex of darts 3 and 4 before the relinks (refused by the whole-map
    # test before them, by the walk of the result orbits after them)
    P6 = polygon(6)
    rows = [[0, 2], [4, 6]]
    sp = shape_plan(ORBIT["sew_a2"], P6, 0)
    matches = matches_of(P6, sp.plan, rows)
    ids = P6.orbit_ids("<1 2>")
    assert {int(ids[d]) for d in matches[0]} & {int(ids[d]) for d in matches[1]}
    assert not whole_map_decision(P6, sp.plan, matches)
    assert same_decision(P6, sp.plan, rows, matches) is True


# -- the walk's fallbacks write the same map -------------------------------------------------------
def batches():
    """Vectorised batches of the library (checked and unchecked plans, created darts,
    accumulations, several walked classes): ``(name, map, run)``."""
    out = []
    G = grid_quads(4, 3)
    faces = G.representatives("<0 1>").tolist()
    for name in ("triangulate", "cone_face", "extrude_face"):
        p = {"v": Vector(1, 2)} if ORBIT[name].params else None
        out.append((name, G, lambda D, r=ORBIT[name], p=p: _orbit_batch(r, D, faces, p)))
    C = cubes_row(5)
    pairs = sewing_pairs(C, 5)
    out.append(("sew_a3_3d", C, lambda D: _orbit_batch(ORBIT["sew_a3_3d"], D, pairs, None)))
    V = G.representatives("<1 2>")
    out.append(
        (
            "translate_vertex",
            G,
            lambda D: apply_batch(
                Engine(D), SCHEMES["translate_vertex"], V, {"v": Vector(1, 0)}, vectorise=True
            ),
        )
    )
    out.append(
        (
            "triangulate_bary_4",
            G,
            lambda D: apply_batch(
                Engine(D), SCHEMES["triangulate_bary_4"], faces, mode="simultaneous", vectorise=True
            ),
        )
    )
    return out


def _orbit_batch(rule, D, hooks, params):

    app = orbit_batch(rule, D, hooks, params)
    assert app.path == "engine batch, vectorised", app.path
    return app


@pytest.mark.parametrize("force", ["whole-map labelling", "class by class"])
@pytest.mark.parametrize("name,M,run", batches(), ids=[b[0] for b in batches()])
def test_the_fallbacks_of_the_walk_write_the_same_map(monkeypatch, force, name, M, run):
    """The same vectorised batch walking its orbits, labelling the whole map instead,
    or writing class by class (as when two classes of one match, or a walked and a
    created part, end in one orbit): the same map bit for bit."""
    ref = M.copy()
    with walking():
        run(ref)
    D = M.copy()
    if force == "whole-map labelling":
        with walking(rounds=False):
            run(D)
    else:
        monkeypatch.setattr(batch_mod, "_hits", lambda *a: True)
        with walking():
            run(D)
    assert same_snapshot(snapshot(D), snapshot(ref)), (name, force)


ORBIT_NAMES = [
    "triangulate",
    "cone_face",
    "extrude_face",
    "insert_vertex",
    "sew_a1",
    "sew_a2",
    "collapse_edge",
    "triangulate_color",
    "unsew_a2",
]


@settings(max_examples=120)
@given(st.data())
def test_walking_or_labelling_the_whole_map_gives_the_same_batch(data):
    """Random orbit-rule batches (1–4 places, or every orbit) on random maps: walking the
    orbits and labelling the whole map give the same outcome and the same map bit for
    bit."""

    M = data.draw(float_maps_2d)
    rule = ORBIT[data.draw(st.sampled_from(ORBIT_NAMES))]
    params = params_for(rule, M.embedding("pos").sort[-2:])
    ds = M.darts().tolist()
    if len(rule.hooks) == 1 and data.draw(st.booleans()):

        def run(D):
            return apply_everywhere(rule, D, params)
    else:
        k = data.draw(st.integers(1, 4))
        places = [[data.draw(st.sampled_from(ds)) for _ in rule.hooks] for _ in range(k)]

        def run(D):
            return orbit_batch(rule, D, places, params)

    got = []
    for rounds in (True, False):
        D = M.copy()
        with walking(rounds=rounds):
            try:
                path = run(D).path
            except GmapRewriteError as exc:
                path = type(exc)
        got.append((path, snapshot(D)))
    event(str(got[0][0]))
    assert got[0][0] == got[1][0]
    assert same_snapshot(got[0][1], got[1][1])


def test_a_fault_at_any_write_of_a_walked_batch_changes_nothing(monkeypatch):
    """SewA3 of a row of cubes on the vectorised path (relinks, the walk of the result
    orbits, one write of the positions): a fault at any write leaves the map as it was."""
    C = cubes_row(4)
    pairs = sewing_pairs(C, 4)
    monkeypatch.setattr(batch_mod, "WALK_SHARE", 0)
    check_every_position(
        monkeypatch,
        lambda: (C.copy(),),
        lambda s: _orbit_batch(ORBIT["sew_a3_3d"], s[0], pairs, None),
    )


def test_which_embeddings_only_grow():
    """``_Layout.grows`` (a match's orbits lie in its classes' result orbits): the sewings
    replace loops of L and delete nothing; a triangulation relinks face darts (it splits
    the face) and collapse_edge deletes darts."""

    P4 = polygon(4)
    C = cubes_row(2)
    for name, M, hook, grows in (
        ("sew_a1", P4, 0, {"pos"}),
        ("sew_a2", P4, 0, {"pos"}),
        ("sew_a3_3d", C, 0, {"pos"}),
        ("triangulate", P4, 0, set()),
        ("collapse_edge", P4, 0, set()),
    ):
        sp = shape_plan(ORBIT[name], M, hook)
        assert set(_layout(sp.plan).grows) == grows, name
