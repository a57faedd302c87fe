"""Issue 13, must show: every application path gives the same map, and a failure
injected at any write leaves the map bit-identical.

Random maps (:mod:`gmaprewrite.strategies`: legal sewings of isolated darts with
consistent random labels, and surfaces with float positions), random rules of the
libraries (the paper's rule schemes, the modeller's orbit rules) and random hook darts.

Rule schemes run by the engine's generic reference path (``Engine(fast=False)``), its
generated applier (``Engine()``) and that applier's compiled tier (``Engine(jit=0)``,
numba; the orbit rules' compiled shape plans are compared in tests/engine/test_jit.py:
compiling every shape's kernel here would cost ~90 s), as a batch of one (``sequential`` and
``simultaneous``, vectorised when it applies and not) and literally
(:func:`~gmaprewrite.schemes.apply_scheme` on the literal graph).  Orbit rules run
through their shape plan on the generated applier and on the generic path, by the numpy
path (single application, per-class evaluation, batch of one) and literally (the
unfolding by DPO).

The store paths are compared **bit for bit** (:func:`tests.engine._kit.snapshot`: α,
liveness, free list, high-water mark, counts, names, every column's mask, data and
storage): they all fail, or all succeed with the same arrays — except a batch, which
numbers a hook orbit in another traversal order (said at the comparison).  The literal
paths are compared **up to isomorphism** (structure and every value, exactly): the literal layer
rewrites graphs, whose created nodes get fresh names and which have no slot numbering,
free list or capacity, so there is nothing to compare bit for bit.  Then a fault
(``KeyboardInterrupt``, ``MemoryError``, ``ValueError``, a library error) is injected at
every write position of a store path (:func:`tests._faults.check_every_position`).
"""

from __future__ import annotations

import contextlib
import random

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from gmaprewrite.data import Point, Vector
from gmaprewrite.engine import Engine, apply_batch
from gmaprewrite.errors import GmapRewriteError
from gmaprewrite.gmap import build
from gmaprewrite.gmap.store import GMap
from gmaprewrite.orbitrules import apply as orbit_apply
from gmaprewrite.orbitrules import apply_batch as orbit_batch
from gmaprewrite.orbitrules import apply_everywhere as orbit_everywhere
from gmaprewrite.orbitrules import load_orbit_library
from gmaprewrite.orbitrules import plans as plans_mod
from gmaprewrite.schemes.library import load_library
from gmaprewrite.strategies import embedded_gmaps, gmaps, surfaces
from tests.orbitrules._kit import LOCAL_2D, WHOLE_2D

from ._faults import check_every_position
from .engine._kit import isomorphic, literal_result, same_snapshot, snapshot
from .orbitrules._kit import params_for, unfolded_result

SCHEMES = load_library()
ORBIT = load_orbit_library()
EMB = ["pos: <1 2> -> point2D", "col: <0 1> -> color"]
SCHEME_PARAMS = {"v": Vector(0.5, -0.25), "w": Vector(0, 1)}

#: The library's 2D rule schemes (spring rules need their own embeddings).
SCHEME_NAMES = sorted(
    n
    for n, r in SCHEMES.items()
    if r.dimension == 2 and not n.startswith(("stretch", "shear", "bending"))
)
#: The modeller's 2D orbit rules at one orbit (the orbit-rule tests' list), and two on
#: whole components.
ORBIT_NAMES = [*LOCAL_2D, "dual", "catmull_clark"]

maps = st.one_of(
    embedded_gmaps(EMB, maps=gmaps(dim=2, max_darts=8)),
    embedded_gmaps(EMB, maps=gmaps(dim=2, max_darts=8), total=False),
    surfaces(max_size=2),
)


def outcome(run, M: GMap):
    """``(snapshot after, None)`` or ``(snapshot after, the error type)`` of *run* on a
    copy of *M*; the copy."""
    D = M.copy()
    try:
        run(D)
    except GmapRewriteError as exc:
        return (snapshot(D), type(exc)), D
    return (snapshot(D), None), D


def same(a, b) -> bool:
    (sa, ea), (sb, eb) = a, b
    return (ea is None) == (eb is None) and same_snapshot(sa, sb)


# -- rule schemes --------------------------------------------------------------------------------
def scheme_paths(rule, hooks):
    """The store paths of a rule scheme at *hooks* (name → run)."""
    hl = list(hooks)
    row = [hl] if len(hl) > 1 else hl

    def single(fast, jit=None):
        return lambda D: Engine(D, fast=fast, jit=jit).apply(rule, hl, SCHEME_PARAMS)

    def batch(mode, vectorise):
        def run(D):
            r = apply_batch(Engine(D), rule, row, SCHEME_PARAMS, mode=mode, vectorise=vectorise)
            if r.applied != 1:  # the batch skipped the place: the single paths raise
                raise GmapRewriteError(f"skipped: {r.skipped}")

        return run

    return {
        "generic": single(False),
        "generated": single(True),
        "compiled": single(True, 0),  # the generated applier's numba tier (jit: at once)
        "sequential": batch("sequential", False),
        "simultaneous": batch("simultaneous", False),
        "vectorised sequential": batch("sequential", "auto"),
        "vectorised simultaneous": batch("simultaneous", "auto"),
    }


@settings(max_examples=60)
@given(st.data())
def test_without_the_overlap_check_generic_and_generated_agree(data):
    """An engine without Lemma 2's check propagates every class with clash detection
    (the literal Defs 10–11 on overlapping matches); its generated applier (rules whose
    every class is walked) and its generic path give the same map, and on a match the
    checking engine accepts, the same map as it."""
    M = data.draw(maps)
    rule = SCHEMES[data.draw(st.sampled_from(SCHEME_NAMES))]
    ds = M.darts().tolist()
    hooks = [data.draw(st.sampled_from(ds)) for _ in rule.hooks]
    paths = scheme_paths(rule, hooks)
    hl = list(hooks)

    def free(fast):
        return lambda D: Engine(D, fast=fast, check_overlap=False).apply(rule, hl, SCHEME_PARAMS)

    generic, _ = outcome(free(False), M)
    generated, _ = outcome(free(True), M)
    assert same(generic, generated), (rule.name, hooks, generic[1], generated[1])
    checked, _ = outcome(paths["generated"], M)
    if checked[1] is None:
        assert same(checked, generated), (rule.name, hooks)


@settings(max_examples=80)
@given(st.data())
def test_every_path_of_a_rule_scheme_gives_the_same_map(data):
    M = data.draw(maps)
    rule = SCHEMES[data.draw(st.sampled_from(SCHEME_NAMES))]
    ds = M.darts().tolist()
    hooks = [data.draw(st.sampled_from(ds)) for _ in rule.hooks]
    got = {name: outcome(run, M) for name, run in scheme_paths(rule, hooks).items()}
    ref, R = got["generic"]
    for name, (res, _D) in got.items():
        assert same(res, ref), (rule.name, hooks, name, res[1], ref[1])
    if ref[1] is not None:
        assert same_snapshot(ref[0], snapshot(M))  # a failure changed nothing
        return
    lit = literal_result(rule, M, dict(zip(rule.hooks, hooks)), SCHEME_PARAMS)
    # the literal layer may also succeed where the engine refuses (an overlap the
    # engine refuses per Lemma 2): only the engine's successes are compared with it
    assert not isinstance(lit, GmapRewriteError), (rule.name, hooks, lit)
    assert isomorphic(lit, R), (rule.name, hooks)


# -- orbit rules ----------------------------------------------------------------------------------
@contextlib.contextmanager
def plan_limit(limit):
    old = plans_mod.LIMIT
    plans_mod.LIMIT = limit
    try:
        yield
    finally:
        plans_mod.LIMIT = old


@contextlib.contextmanager
def generic_engine():
    """Shape plans run by the engine's generic path (no generated applier)."""
    real = plans_mod.engine_of
    plans_mod.engine_of = lambda M, overlap=True: Engine(
        M, history=0, fast=False, check_overlap=overlap
    )
    try:
        yield
    finally:
        plans_mod.engine_of = real


def orbit_paths(rule, hooks, params):
    def plan(D):
        orbit_apply(rule, D, hooks, params)

    def plan_generic(D):
        with generic_engine():
            orbit_apply(rule, D, hooks, params)

    def numpy(D):
        with plan_limit(0):
            orbit_apply(rule, D, hooks, params)

    def numpy_by_class(D):
        with plan_limit(0):
            orbit_apply(rule, D, hooks, params, vectorise=False)

    return {
        "plan, generated": plan,
        "plan, generic": plan_generic,
        "numpy": numpy,
        "numpy, per class": numpy_by_class,
    }


@contextlib.contextmanager
def per_match_batches():
    """Orbit-rule batches on the engine's per-match batch path (never vectorised)."""
    real = plans_mod.batch_executor

    def per_match(*args, **kw):
        return real(*args, **{**kw, "vectorise": False})

    plans_mod.batch_executor = per_match
    try:
        yield
    finally:
        plans_mod.batch_executor = real


def batch_paths(rule, places, params, everywhere=False):
    """The batch paths of an orbit rule at *places* (or at every orbit): the engine's
    batch executor (vectorised when it applies), its per-match path, the numpy batch."""

    def run(D):
        if everywhere:
            return orbit_everywhere(rule, D, params)
        return orbit_batch(rule, D, places, params)

    def per_match(D):
        with per_match_batches():
            return run(D)

    def numpy(D):
        with plan_limit(0):
            return run(D)

    return {"engine batch": run, "engine batch, per match": per_match, "numpy batch": numpy}


def batch_of_one(rule, hooks, params):
    """The orbit rule's batch at one match."""

    def run(D):
        orbit_batch(rule, D, [hooks], params)

    return run


def check_batch_paths(M, rule, paths):
    """Every batch path fails or succeeds alike; the engine's two paths give the same
    map bit for bit when both ran on the engine; the numpy batch an isomorphic one
    (it numbers the hook orbits by its own vectorised traversal)."""
    got, how = {}, {}
    for name, run in paths.items():
        D = M.copy()
        try:
            how[name] = run(D).path
            got[name] = (snapshot(D), None)
        except GmapRewriteError as exc:
            got[name] = (snapshot(D), type(exc))
            how[name] = "failed"
        if got[name][1] is not None:
            assert same_snapshot(got[name][0], snapshot(M)), name  # a failure changed nothing
        got[name] = (got[name], D)
    (ref, R) = got["numpy batch"]
    for name, (res, D) in got.items():
        assert (res[1] is None) == (ref[1] is None), (rule.name, name, res[1], ref[1])
        if res[1] is None:
            assert isomorphic(D, R), (rule.name, name)
    (a, _), (b, _) = got["engine batch"], got["engine batch, per match"]
    assert how["engine batch"].startswith("engine") == how["engine batch, per match"].startswith(
        "engine"
    ), how
    if how["engine batch"].startswith("engine"):
        assert not how["engine batch, per match"].endswith("vectorised"), how
        assert same_snapshot(a[0], b[0]), (rule.name, how)
    return how


@settings(max_examples=80)
@given(st.data())
def test_every_path_of_an_orbit_rule_gives_the_same_map(data):
    M = data.draw(maps)
    rule = ORBIT[data.draw(st.sampled_from(ORBIT_NAMES))]
    ds = M.darts().tolist()
    hooks = [data.draw(st.sampled_from(ds)) for _ in rule.hooks]
    dim = M.embedding("pos").sort[-2:]
    params = params_for(rule, dim)
    got = {name: outcome(run, M) for name, run in orbit_paths(rule, hooks, params).items()}
    ref, R = got["numpy"]
    for name, (res, _D) in got.items():
        assert same(res, ref), (rule.name, hooks, name, res[1], ref[1])
    if ref[1] is not None:
        assert same_snapshot(ref[0], snapshot(M))
    # the batch traverses all hook orbits at once, level by level and dimension by
    # dimension (vectorised), so it numbers a hook orbit — hence the created darts — in
    # another order than the single application's dart-by-dart traversal: the same map
    # up to that renumbering (isomorphic), and bit for bit when no dart is created or
    # deleted (the free list keeps the deletion order)
    (bres, berr), B = outcome(batch_of_one(rule, hooks, params), M)
    assert (berr is None) == (ref[1] is None), (rule.name, hooks, berr, ref[1])
    if berr is None:
        assert isomorphic(B, R), (rule.name, hooks)
        before = snapshot(M)
        if bres["size"] == before["size"] and bres["count"] == before["count"]:
            assert same_snapshot(bres, ref[0]), (rule.name, hooks)
    else:
        assert same_snapshot(bres, snapshot(M))
    if not M.is_valid():
        return  # the literal unfolding reads embedded G-maps (Def 5: every dart labelled)
    lit = unfolded_result(rule, M, hooks, params)
    assert isinstance(lit, GmapRewriteError) == (ref[1] is not None), (rule.name, hooks, lit)
    if ref[1] is None:
        assert isomorphic(lit, R), (rule.name, hooks)


@settings(max_examples=60)
@given(st.data())
def test_a_batch_of_one_is_the_single_application(data):
    """On the engine's batch executor, bit for bit; on the numpy batch, isomorphic (and
    bit for bit when nothing is created or deleted: see the test above)."""
    M = data.draw(maps)
    rule = ORBIT[data.draw(st.sampled_from(ORBIT_NAMES))]
    ds = M.darts().tolist()
    hooks = [data.draw(st.sampled_from(ds)) for _ in rule.hooks]
    params = params_for(rule, M.embedding("pos").sort[-2:])
    (ref, err), _R = outcome(lambda D: orbit_apply(rule, D, hooks, params), M)
    how = check_batch_paths(M, rule, batch_paths(rule, [hooks], params))
    (bres, berr), _B = outcome(batch_of_one(rule, hooks, params), M)
    assert (berr is None) == (err is None), (rule.name, hooks, berr, err)
    if berr is None and how["engine batch"].startswith("engine"):
        assert same_snapshot(bres, ref), (rule.name, hooks, how)


def test_numpy_vectorised_and_per_class_evaluation_agree_on_pentagons():
    """Catmull–Clark on pentagons: the vectorised barycentres fold each multiset in its
    canonical order, as the per-class evaluation does (they were 1 ulp apart when the
    vectorised sums went in dart order); the plan paths give the same map."""
    A = build.prism(5, dim=2)
    got = {
        name: outcome(run, A)[0]
        for name, run in orbit_paths(ORBIT["catmull_clark"], [0], None).items()
    }
    for name, res in got.items():
        assert res[1] is None and same(res, got["numpy, per class"]), name


#: The modeller's 2D orbit rules whose expressions fold multisets (bary, gathers).
FOLDING_2D = [n for n in [*LOCAL_2D, *WHOLE_2D] if "bary(" in str(ORBIT[n])]


def scrambled(data, M: GMap) -> GMap:
    """*M* with every vertex moved to a random float position (the same on its whole
    ⟨1 2⟩-orbit): sums of such values depend on their order (drawn from a seed: the
    floats Hypothesis prefers are too round to show it)."""
    rng = random.Random(data.draw(st.integers(0, 2**32 - 1), label="seed"))
    dim = len(M.label(int(M.darts()[0]), "pos").coords)
    for d in M.representatives("<1 2>").tolist():
        M.set_orbit_label(d, "pos", Point(*(rng.uniform(-4, 4) for _ in range(dim))))
    return M


@pytest.mark.parametrize("name", FOLDING_2D)
@settings(max_examples=15, deadline=None)
@given(data=st.data())
def test_numpy_vectorised_and_per_class_evaluation_agree_bit_for_bit(name, data):
    """On maps with faces and vertices of up to 9 darts' worth of random float
    positions, the numpy path's vectorised evaluation and its per-class evaluation
    (Def 8 on each class, multisets folded in their canonical order) give the same map
    bit for bit, for every library rule that folds a multiset — failures included."""
    rule = ORBIT[name]
    size = st.integers(2, 4)
    triangles = st.one_of(  # what loop_subdivision accepts
        st.builds(build.grid_triangles, size, size), st.builds(build.tetrahedron, dim=st.just(2))
    )
    pick = triangles if rule.name == "loop_subdivision" else surfaces(max_size=6)
    M = scrambled(data, data.draw(pick))
    hooks = [data.draw(st.sampled_from(M.darts().tolist())) for _ in rule.hooks]
    params = params_for(rule, M.embedding("pos").sort[-2:])

    def run(vectorise):
        def go(D):
            with plan_limit(0):
                orbit_apply(rule, D, hooks, params, vectorise=vectorise)

        return outcome(go, M)[0]

    vectorised, per_class = run("auto"), run(False)
    assert same(vectorised, per_class), (rule.name, hooks, vectorised[1], per_class[1])


@settings(max_examples=60)
@given(st.data())
def test_every_batch_path_of_an_orbit_rule_gives_the_same_map(data):
    """Batches at several places and at every orbit: the engine's batch executor
    (vectorised or per match) and the numpy batch agree (see check_batch_paths)."""
    M = data.draw(st.one_of(maps, surfaces(max_size=3)))
    rule = ORBIT[data.draw(st.sampled_from(ORBIT_NAMES))]
    params = params_for(rule, M.embedding("pos").sort[-2:])
    if len(rule.hooks) == 1 and data.draw(st.booleans()):
        check_batch_paths(M, rule, batch_paths(rule, None, params, everywhere=True))
        return
    ds = M.darts().tolist()
    k = data.draw(st.integers(1, 4))
    places = [[data.draw(st.sampled_from(ds)) for _ in rule.hooks] for _ in range(k)]
    check_batch_paths(M, rule, batch_paths(rule, places, params))


def test_the_batch_paths_are_taken():
    """The engine's batch executor runs orbit-rule batches and whole-map applications
    (vectorised on these), and a batch of one shape is the singles in hook order, bit
    for bit."""
    from gmaprewrite.gmap.build import grid_quads

    G = grid_quads(4, 3)
    faces = G.representatives("<0 1>").tolist()
    params = params_for(ORBIT["cone_face"], "2D")
    for name, p in (("triangulate", None), ("cone_face", params), ("extrude_face", params)):
        rule = ORBIT[name]
        B, S = G.copy(), G.copy()
        assert orbit_batch(rule, B, faces, p).path == "engine batch, vectorised"
        for f in faces:
            assert orbit_apply(rule, S, f, p).path == "plan"
        assert same_snapshot(snapshot(B), snapshot(S)), name
        E = G.copy()
        assert orbit_everywhere(rule, E, p).path == "engine batch, vectorised"
        assert same_snapshot(snapshot(E), snapshot(S)), name
    # several shapes: every shape's plan at once (engine.apply_groups), the same map as
    # the numpy batch bit for bit (one numbering of created darts: engine.arrays.created_slots)
    S = G.copy()
    orbit_apply(ORBIT["triangulate"], S, faces[0])  # face 0: now a triangle
    for name in ("triangulate", "cone_face"):
        B, N = S.copy(), S.copy()
        p = params_for(ORBIT[name], "2D")
        app = orbit_batch(ORBIT[name], B, [faces[0], *faces[2:]], p)
        assert app.path == "engine batch, vectorised, 2 shapes"
        with plan_limit(0):
            assert orbit_batch(ORBIT[name], N, [faces[0], *faces[2:]], p).path == "numpy"
        assert same_snapshot(snapshot(B), snapshot(N)) and B.is_valid(), name
        assert sorted(app.added.tolist()) == list(range(len(S), len(B)))
    E, N = G.copy(), G.copy()  # border and inner edges
    assert orbit_everywhere(ORBIT["insert_vertex"], E).path == "engine batch, vectorised, 2 shapes"
    with plan_limit(0):
        orbit_everywhere(ORBIT["insert_vertex"], N)
    assert same_snapshot(snapshot(E), snapshot(N))
    # more than plans.MAX_SHAPES shapes: the numpy batch
    from gmaprewrite.gmap.build import disjoint_union, polygon

    many = disjoint_union(*[polygon(k) for k in range(3, 4 + plans_mod.MAX_SHAPES)])
    assert orbit_everywhere(ORBIT["triangulate"], many).path == "numpy"
    # a gather: the numpy batch decides
    assert orbit_everywhere(ORBIT["catmull_clark"], G.copy()).path == "numpy"


def test_walked_classes_meeting_after_the_relinks_go_per_match(monkeypatch):
    """A plan without Lemma 2's check (sew_a2's: every class walked) on the vectorised
    path: two classes that end in one result orbit are found after the relinks, which
    are undone, and the per-match path decides — here equal values, so it applies,
    bit for bit as the single application; a fault at any write of that batch
    (the undone relinks included) leaves the map as it was."""
    import numpy as np

    from gmaprewrite.gmap.build import polygon

    M = polygon(4)
    M.set_values(M.darts(), "pos", np.zeros((len(M), 2)))  # every vertex at one place
    rule = ORBIT["sew_a2"]
    S, B = M.copy(), M.copy()
    assert orbit_apply(rule, S, [0, 2]).path == "plan"
    app = orbit_batch(rule, B, [[0, 2]])
    assert (
        app.path
        == "engine batch, per match: two walked classes meet in one pos orbit of the result"
    )
    assert same_snapshot(snapshot(B), snapshot(S))
    check_every_position(
        monkeypatch, lambda: (M.copy(),), lambda s: orbit_batch(rule, s[0], [[0, 2]])
    )


# -- faults at every write position ----------------------------------------------------------------
def succeeding(data, M, rule, paths_of, tries=24):
    """Hooks (drawn) at which the store paths of *rule* succeed, and those paths; or
    ``None`` when none of *tries* drawn places does."""
    ds = M.darts().tolist()
    for _ in range(tries):
        hooks = [data.draw(st.sampled_from(ds)) for _ in rule.hooks]
        paths = paths_of(hooks)
        if outcome(next(iter(paths.values())), M)[0][1] is None:
            return paths
    return None


@settings(max_examples=15)
@given(st.data())
def test_a_fault_at_any_write_of_a_scheme_path_changes_nothing(monkeypatch_module, data):
    M = data.draw(surfaces(max_size=2))
    rule = SCHEMES[data.draw(st.sampled_from(SCHEME_NAMES))]
    paths = succeeding(data, M, rule, lambda hooks: scheme_paths(rule, hooks))
    if paths is None:
        return  # the rule applies nowhere here: nothing is written
    name = data.draw(st.sampled_from(sorted(paths)))
    check_every_position(monkeypatch_module, lambda: (M.copy(),), lambda s: paths[name](s[0]))


@settings(max_examples=15)
@given(st.data())
def test_a_fault_at_any_write_of_an_orbit_path_changes_nothing(monkeypatch_module, data):
    M = data.draw(surfaces(max_size=2))
    rule = ORBIT[data.draw(st.sampled_from(ORBIT_NAMES))]
    params = params_for(rule, M.embedding("pos").sort[-2:])
    paths = succeeding(
        data,
        M,
        rule,
        lambda hooks: {
            **orbit_paths(rule, hooks, params),
            "batch": batch_of_one(rule, hooks, params),
            **batch_paths(rule, [hooks], params),
            **(
                {f"{k}, everywhere": v for k, v in batch_paths(rule, None, params, True).items()}
                if len(rule.hooks) == 1
                else {}
            ),
        },
    )
    if paths is None:
        return
    # the whole-map paths do not depend on the place: only those that succeed here
    paths = {k: run for k, run in paths.items() if outcome(run, M)[0][1] is None}
    name = data.draw(st.sampled_from(sorted(paths)))
    check_every_position(monkeypatch_module, lambda: (M.copy(),), lambda s: paths[name](s[0]))


@pytest.fixture(scope="module")
def monkeypatch_module():
    """One monkeypatch for a Hypothesis test (function-scoped fixtures are not reset
    between its examples; check_every_position undoes its own patches)."""
    mp = pytest.MonkeyPatch()
    yield mp
    mp.undo()
