"""The compiled tier (engine.jit, numba) against the Python tier and the generic path:
bit-identical maps, the same results, undo to the same bytes, a fault at every write
position and an exception right after the kernel's writes leave the map bit-identical,
declines write nothing.  Few plans (each kernel compiles in ~1 s): SewA3 and UnSewA3
(one hook-orbit shape each), translate_vertex, remove_edge (deleted darts, Lemma 2
walks) and fold_edge (created darts)."""

from __future__ import annotations

import importlib.machinery
import importlib.util
import itertools
import sys

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from gmaprewrite.data import Point, Vector
from gmaprewrite.engine import Engine, EngineError, jit
from gmaprewrite.engine import core as core_mod
from gmaprewrite.engine import fast as fast_mod
from gmaprewrite.engine.core import jit_after
from gmaprewrite.errors import GmapRewriteError
from gmaprewrite.gmap.build import from_faces, grid_quads, mobius, polygon, torus
from gmaprewrite.gmap.transaction import StoreView
from gmaprewrite.orbitrules import apply as orbit_apply
from gmaprewrite.orbitrules import load_orbit_library
from gmaprewrite.orbitrules.engine import _prepare
from gmaprewrite.orbitrules.plans import _plans_here, _shape
from gmaprewrite.schemes.library import load_library
from gmaprewrite.strategies import surfaces

from .._faults import check_every_position
from ..orbitrules._kit import cubes_row, sewing_pairs, unfolded_result
from ._kit import PALETTE_FLOAT, colour_faces, isomorphic, same_snapshot, snapshot
from .test_fast import _two_grids

LIB = load_library()
OLIB = load_orbit_library()
SEW, UNSEW = OLIB["sew_a3_3d"], OLIB["unsew_a3_3d"]


def _sew_plan(M, x):
    C = _prepare(SEW, M, False)
    return _plans_here(C, M).plan(_shape(M, x, tuple(C.rule.orbit), 512))


def _unsew_plan(M, x):
    C = _prepare(UNSEW, M, False)
    return _plans_here(C, M).plan(_shape(M, x, tuple(C.rule.orbit), 512))


def _jittered(M, seed=0):
    """*M* with every vertex moved by a random float (sums of such coordinates depend
    on their order: a barycentre summed in another order differs in the last bits)."""
    rng = np.random.default_rng(seed)
    for r in M.representatives("<1 2>").tolist():
        p = M.label(r, "pos")
        if p is not None:
            c = [x + float(rng.uniform(-0.3, 0.3)) for x in p.coords]
            M.set_orbit_label(r, "pos", Point(*c))
    return M


def _engines(M, overlap, history, tiers=("compiled", "python", "generic")):
    out = {}
    for t in tiers:
        out[t] = Engine(
            M[t],
            check_overlap=overlap,
            history=history,
            fast=t != "generic",
            jit=0 if t == "compiled" else None,
        )
    return out


def test_numba_is_installed_for_the_tests():
    """The compiled tier is tested, not skipped: numba is a test dependency."""
    assert importlib.util.find_spec("numba") is not None


@settings(max_examples=12)
@given(st.booleans(), st.integers(2, 4), st.randoms(use_true_random=False))
def test_sewing_and_unsewing_compiled_are_the_python_tier_bit_for_bit(cubes, k, rnd):
    """SewA3 then UnSewA3, pair after pair in a random order, on a row of cubes (⟨1 2⟩
    cycles) and on two open grids (paths): the compiled tier, the Python tier and the
    generic path give the same maps and results bit for bit, and undo to the map."""
    if cubes:
        M0 = cubes_row(k)
        pairs = sewing_pairs(M0, k)
    else:
        M0, pairs = _two_grids(k, 2)
    rnd.shuffle(pairs)
    pairs = pairs[: rnd.randint(1, len(pairs))]
    maps = {t: M0.copy() for t in ("compiled", "python", "generic")}
    sp = _sew_plan(maps["compiled"], pairs[0][0])
    eng = _engines(maps, sp.overlap, 2 * len(pairs))
    assert eng["compiled"].tier(sp.plan) == "compiled"
    assert eng["python"].tier(sp.plan) == "python"
    for x, y in pairs:
        res = {t: e.apply(sp.plan, [x, y]) for t, e in eng.items()}
        a = res["compiled"]
        for t, b in res.items():
            assert (a.darts, a.created, a.deleted, a.relabelled) == (
                b.darts,
                b.created,
                b.deleted,
                b.relabelled,
            ), t
            assert same_snapshot(snapshot(maps["compiled"]), snapshot(maps[t])), t
    up = _unsew_plan(maps["compiled"], pairs[0][0])
    assert eng["compiled"].tier(up.plan) == "compiled"
    for x, _y in reversed(pairs):
        res = {t: e.apply(up.plan, [x]) for t, e in eng.items()}
        for t in res:
            assert res[t].darts == res["compiled"].darts, t
            assert same_snapshot(snapshot(maps["compiled"]), snapshot(maps[t])), t
    for _ in range(2 * len(pairs)):
        for e in eng.values():
            e.undo()
    for t, M in maps.items():
        assert same_snapshot(snapshot(M), snapshot(M0)), t


def test_the_compiled_front_door_is_the_literal_unfolding():
    """Through the orbit rules' front door with the compiled tier on: SewA3 of two cubes
    is the literal unfolding (unfold + DPO) up to isomorphism, exactly, and the Python
    tier's map bit for bit."""
    M0 = cubes_row(2)
    ((x, y),) = sewing_pairs(M0, 2)
    lit = unfolded_result(SEW, M0, [x, y])
    with jit_after(0):
        A = M0.copy()
        orbit_apply(SEW, A, [x, y])
    with jit_after(None):
        B = M0.copy()
        orbit_apply(SEW, B, [x, y])
    assert isomorphic(lit, A)
    assert same_snapshot(snapshot(A), snapshot(B))


def test_a_fault_at_any_write_position_of_the_compiled_tier_changes_nothing(monkeypatch):
    """(Its one journal entry is the only write position: the kernel's writes are
    covered by the next test.)"""
    M0 = cubes_row(3)
    pairs = sewing_pairs(M0, 3)
    sp = _sew_plan(M0.copy(), pairs[0][0])

    def make():
        M = M0.copy()
        Engine(M, check_overlap=sp.overlap, jit=None).apply(sp.plan, list(pairs[0]))
        return (M,)

    def run(state):
        eng = Engine(state[0], check_overlap=sp.overlap, jit=0)
        assert eng.tier(sp.plan) == "compiled"
        eng.apply(sp.plan, list(pairs[1]))

    assert check_every_position(monkeypatch, make, run) >= 1


@pytest.mark.parametrize("when", ["after the kernel", "at the result"])
def test_an_exception_after_the_kernel_wrote_rolls_back_from_its_buffer(monkeypatch, when):
    """The kernel wrote (α relinks, 48 positions): a KeyboardInterrupt raised right
    after it (the wrapper telling the store, or building the result) rolls the
    transaction back through the kernel's undo buffer, bit for bit."""
    M0 = cubes_row(3)
    pairs = sewing_pairs(M0, 3)
    M = M0.copy()
    sp = _sew_plan(M, pairs[0][0])
    eng = Engine(M, check_overlap=sp.overlap, jit=0)
    eng.apply(sp.plan, list(pairs[0]))
    before = snapshot(M)

    def boom(*a, **k):
        raise KeyboardInterrupt

    if when == "after the kernel":
        monkeypatch.setattr(StoreView, "touch", boom)
    else:
        monkeypatch.setitem(core_mod._FAST_HELPERS, "_App", boom)
        eng = Engine(M, check_overlap=sp.overlap, jit=None)
        b = eng.bind(sp.plan)
        b.jit = jit.build_kernel(b, M, core_mod._FAST_HELPERS)  # a wrapper built on boom
        b.rebind(b.reader)
    with pytest.raises(KeyboardInterrupt):
        eng.apply(sp.plan, list(pairs[1]))
    assert same_snapshot(before, snapshot(M))


def test_declines_write_nothing_and_the_generic_path_reports():
    """At hooks the rule does not match (an already sewn face, two darts of one face)
    the kernel declines before any write: the generated applier returns None with no
    journal entry left, and the engine raises the generic path's error."""
    M0 = cubes_row(2)
    ((x, y),) = sewing_pairs(M0, 2)
    M = M0.copy()
    sp = _sew_plan(M, x)
    eng = Engine(M, check_overlap=sp.overlap, jit=0)
    b = eng.bind(sp.plan)
    assert b.tier == "compiled"
    eng.apply(sp.plan, [x, y])
    before = snapshot(M)
    for hooks in ([x, y], [x, M.alpha(x, 0)], [y, x]):
        E: list = []
        assert b.fast(hooks, {}, E) is None
        assert E == []
        with pytest.raises(EngineError):
            eng.apply(sp.plan, hooks)
        assert same_snapshot(before, snapshot(M))


@settings(max_examples=20)
@given(
    st.integers(1, 4),
    st.integers(1, 3),
    st.lists(st.integers(0, 10**6), min_size=1, max_size=6),
    st.sampled_from(
        [
            Vector(0.5, -0.25),
            Vector(1e300, 3.0),
            Vector(float("inf"), 0.0),
            Vector(1, 2),
            Vector(0.1, 0.7),
        ]
    ),
    st.booleans(),
)
def test_translation_compiled_is_the_python_tier_bit_for_bit(w, h, places, v, small):
    """translate_vertex (a parameter read by the wrapper; integer components hand over
    to the Python tier; an overflow to infinity declines and the generic path
    reports): compiled, Python tier and generic path alike, and undo; *small* starts
    the undo buffer at 1 record, so the kernel asks for a bigger one."""
    rule = LIB["translate_vertex"]
    M0 = grid_quads(w, h)
    maps = {t: M0.copy() for t in ("compiled", "python", "generic")}
    old = jit._BUF_RECORDS
    jit._BUF_RECORDS = 1 if small else old
    try:
        eng = _engines(maps, True, len(places))
        assert eng["compiled"].tier(rule) == "compiled"
    finally:
        jit._BUF_RECORDS = old
    n = 0
    for p in places:
        d = p % len(M0)
        out = {}
        for t, e in eng.items():
            try:
                a = e.apply(rule, d, {"v": v})
                out[t] = (a.darts, a.relabelled)
            except EngineError as exc:
                out[t] = (type(exc), str(exc))
        assert out["compiled"] == out["python"] == out["generic"]
        n += not isinstance(out["compiled"][0], type)
        for t in maps:
            assert same_snapshot(snapshot(maps["compiled"]), snapshot(maps[t])), t
    for _ in range(n):
        for e in eng.values():
            e.undo()
    for t, M in maps.items():
        assert same_snapshot(snapshot(M), snapshot(M0)), t


def test_the_tier_is_built_after_the_threshold_and_said():
    rule = LIB["translate_vertex"]
    M = grid_quads(2, 2)
    eng = Engine(M, jit=3)
    for k in range(3):
        assert eng.tier(rule) == "python", k
        eng.apply(rule, 0, {"v": Vector(0.5, 0.0)})
    # reached by counting: measured against the Python tier for 2 x TRIAL applications
    assert eng.tier(rule) == "compiled (measuring against the Python tier)"
    assert M.label(0, "pos") == Point(1.5, 0.0)
    assert "translate_vertex" in jit.compile_seconds()
    # a plan the kernel does not handle keeps the Python tier, and says why
    tri = Engine(grid_quads(2, 2), jit=0).tier(LIB["enlarge_triangle"])
    assert tri.startswith("python (") and tri.endswith(")")
    with pytest.raises(TypeError):
        Engine(M, jit=-1)


def test_without_numba_the_python_tier_runs_and_says_so(monkeypatch):
    real = importlib.util.find_spec
    monkeypatch.setattr(
        core_mod.importlib.util,
        "find_spec",
        lambda name, *a: None if name == "numba" else real(name, *a),
    )
    M = grid_quads(2, 2)
    eng = Engine(M, jit=0)  # a new engine: a new bound rule and factory
    rule = LIB["translate_vertex"]
    assert eng.tier(rule) == "python (numba is not installed)"
    eng.apply(rule, 0, {"v": Vector(0.5, 0.0)})
    assert M.label(0, "pos") == Point(0.5, 0.0)


class _BrokenNumba:
    """A finder of a numba whose import fails, as numba's does on a NumPy it was not
    built for."""

    def find_spec(self, name, path=None, target=None):
        return importlib.machinery.ModuleSpec(name, self) if name == "numba" else None

    def create_module(self, spec):
        raise ImportError("Numba needs NumPy 2.3 or less")

    def exec_module(self, module):  # pragma: no cover (never reached)
        pass


def test_a_numba_that_fails_to_import_keeps_the_python_tier(monkeypatch):
    """At the promotion (here the 3rd application) the compiled tier's import fails: the
    rule keeps the Python tier, says why, and the applications go on (they raised the
    ImportError)."""
    monkeypatch.delitem(sys.modules, "gmaprewrite.engine.jit")
    monkeypatch.delitem(sys.modules, "numba")
    monkeypatch.setattr(sys, "meta_path", [_BrokenNumba(), *sys.meta_path])
    M = grid_quads(2, 2)
    eng = Engine(M, jit=2)
    rule = LIB["translate_vertex"]
    for _ in range(4):
        eng.apply(rule, 0, {"v": Vector(0.5, 0.0)})
    assert eng.tier(rule) == "python (numba cannot be imported: Numba needs NumPy 2.3 or less)"
    assert M.label(0, "pos") == Point(2.0, 0.0)


def test_the_undo_buffer_entry_restores_its_records():
    """The journal entry ``rawbuf`` alone: records of α, a mask and a data row are put
    back (a record written twice holds the same old value)."""
    M = grid_quads(1, 1)
    before = snapshot(M)
    V = M.lowlevel()
    targets = (("alpha", 0), ("alpha", 1), ("alpha", 2), ("mask", "pos"), ("data", "pos", 1))
    recs = [(0, 3, V.alpha[0, 3]), (3, 5, 1.0), (4, 5, V.columns["pos"].data[1, 5])]
    recs.append(recs[0])
    buf = np.array([len(recs)] + [float(x) for r in recs for x in r])
    with M.transaction() as tx:
        tx.entries.append(("rawbuf", targets, buf))
        V.alpha[0, 3] = 3
        V.columns["pos"].mask[5] = False
        V.columns["pos"].data[1, 5] = 9.0
    tx.undo()
    assert same_snapshot(before, snapshot(M))


#: rule schemes that delete (remove_edge) or create (fold_edge) darts: two kernels, the
#: store releasing and handing out the slots between them; all three check Lemma 2 (two
#: classes: the lockstep walk; face_stretch's four: the walk against the later ones)
SLOT_RULES = {
    "remove_edge": {},
    "fold_edge": {"w": Vector(0.0, -0.5)},
    "face_stretch": {"v": Vector(0.25, 0.5)},
    "triangulate_4": {},  # created darts, bary of the corners, colour mixes
}


def _apply_all(eng, rule, hooks, P):
    out = []
    for d in hooks:
        try:
            a = eng.apply(rule, d, P)
            out.append((a.darts, a.created, a.deleted, a.relabelled))
        except EngineError as exc:
            out.append((type(exc), exc.reason))
    return out


@pytest.mark.parametrize("name", sorted(SLOT_RULES))
@settings(max_examples=16)
@given(
    M0=st.one_of(
        st.builds(grid_quads, st.integers(1, 4), st.integers(1, 3)),
        surfaces(max_size=2).filter(lambda M: M.embedding("pos").sort == "point2D"),
    ),
    places=st.lists(st.integers(0, 10**6), min_size=1, max_size=8),
)
def test_rules_with_slots_compiled_are_the_python_tier_bit_for_bit(name, M0, places):
    """remove_edge, fold_edge and face_stretch at random darts one after another, on grids and on
    closed and open surfaces (pillows, tori, Möbius bands: matches whose two vertices
    or faces are one, refused or run in safe mode after Lemma 2's walks; freed slots
    reused, faces merged and grown): compiled, Python tier and generic path give the
    same results and maps bit for bit, and undo to the map."""
    rule, P = LIB[name], SLOT_RULES[name]
    M0 = _jittered(colour_faces(M0, PALETTE_FLOAT))
    maps = {t: M0.copy() for t in ("compiled", "python", "generic")}
    eng = _engines(maps, True, len(places))
    assert eng["compiled"].tier(rule) == "compiled"
    k = len(rule.hooks)  # face_stretch: two hooks (o, q: opposite corners of a face)
    hooks = [[(p // len(M0) ** q) % len(M0) for q in range(k)] for p in places]
    res = {t: _apply_all(e, rule, hooks, P) for t, e in eng.items()}
    assert res["compiled"] == res["python"] == res["generic"]
    for t in maps:
        assert same_snapshot(snapshot(maps["compiled"]), snapshot(maps[t])), t
    n = sum(not isinstance(r[0], type) for r in res["compiled"])
    for _ in range(n):
        for e in eng.values():
            e.undo()
    for t, M in maps.items():
        assert same_snapshot(snapshot(M), snapshot(M0)), t


@pytest.mark.parametrize("name", ["fold_edge", "remove_edge"])
def test_a_fault_at_any_write_of_a_rule_with_slots_changes_nothing(monkeypatch, name):
    """Positions: the store's slot entries and writes between the two kernels, the undo
    buffer's entry; a fault at each leaves the map bit-identical."""
    rule, P = LIB[name], SLOT_RULES[name]
    M0 = colour_faces(grid_quads(3, 2), PALETTE_FLOAT)
    Engine(M0, jit=None).apply(rule, 1, P)  # a free slot (remove_edge) or two more darts

    def run(state):
        eng = Engine(state[0], jit=0)
        assert eng.tier(rule) == "compiled"
        eng.apply(rule, 9, P)

    assert check_every_position(monkeypatch, lambda: (M0.copy(),), run) >= 2


def _small_surfaces():
    """Surfaces whose matches overlap (Lemma 2): a torus of one quad (its four corners
    one vertex, its edges each a loop of the face), of two, a pillow of two triangles,
    a Möbius band, a 1-gon and a 2-gon; and one square, where they all apply."""
    pillow = from_faces([[0, 1, 2], [0, 2, 1]], [(0.0, 0.0), (2.0, 0.0), (1.0, 2.0)], dim=2)
    return [torus(1, 1), torus(2, 1), pillow, mobius(3), polygon(1), polygon(2), grid_quads(1, 1)]


@pytest.mark.parametrize("name", sorted(SLOT_RULES))
def test_the_kernel_declines_exactly_where_the_python_tier_does(name):
    """At every dart of small surfaces with overlapping matches, the compiled applier
    returns None (declines before any write) exactly when the Python tier's does, and
    otherwise the same result and map."""
    rule, P = LIB[name], SLOT_RULES[name]
    seen = set()
    for M0 in _small_surfaces():
        M0 = _jittered(colour_faces(M0, PALETTE_FLOAT))
        M0.reserve(len(M0) + 32)  # room for created darts (else both decline: capacity)
        n, k = len(M0), len(rule.hooks)
        for hl in itertools.product(range(n), repeat=k):
            out = []
            for jit_mode in (None, 0):
                M = M0.copy()
                b = Engine(M, jit=jit_mode).bind(rule)
                assert b.tier == ("compiled" if jit_mode == 0 else "python")
                a = b.fast(list(hl), P, [])
                out.append(None if a is None else (a.darts, a.created, a.deleted, a.relabelled))
                out.append(snapshot(M))
            assert out[0] == out[2], (name, hl)
            assert same_snapshot(out[1], out[3]), (name, hl)
            seen.add(out[0] is None)
    assert seen == {True, False}  # both cases met


@settings(max_examples=60)
@given(
    st.lists(
        st.tuples(
            st.sampled_from([0.0, -0.0, 1.0, 0.5, -2.0, 1e-300]),
            st.sampled_from([0.0, -0.0, 3.0, -1.0]),
        ),
        min_size=1,
        max_size=8,
    )
)
def test_the_kernels_sort_of_points_is_pythons(pts):
    """``_sort_points`` (bary's order) is ``sorted`` of tuples: stable, ties and ±0.0
    included (the sum then adds the same floats in the same order)."""
    FX = np.array([5.0] + [x for p in pts for x in p])
    jit._sort_points(FX, 1, len(pts), 2)
    want = sorted(pts)
    got = [(float(FX[1 + 2 * k]), float(FX[2 + 2 * k])) for k in range(len(pts))]
    assert [tuple(map(repr, p)) for p in got] == [tuple(map(repr, p)) for p in want]
    assert FX[0] == 5.0


@pytest.mark.parametrize(
    "name",
    [
        "triangulate",
        "insert_vertex",
        "collapse_edge",
        "cone_3d",
        "cone_face",
        "extrude_face",
        "unsew_a0",
        "unsew_a1",
        "unsew_a2",
    ],
)
@settings(max_examples=8)
@given(w=st.integers(1, 3), h=st.integers(1, 3), places=st.lists(st.integers(0, 10**6), max_size=6))
def test_orbit_rules_compiled_through_the_front_door_are_the_python_tier(name, w, h, places):
    """Orbit rules whose shape plans create darts, compute barycentres (sorted sums) or
    walk a result orbit, applied one after another at random darts of a grid through
    the orbit rules' front door: the compiled tier gives the Python tier's map bit for
    bit (and the same failures)."""
    rule = OLIB[name]
    if rule.dimension == 3:  # (Lemma 2 walks of <1 2 3>-orbits)
        M0 = _jittered(cubes_row(w + h - 1))
    else:
        M0 = _jittered(colour_faces(grid_quads(w, h), PALETTE_FLOAT))
    P = None
    if rule.params:
        P = {"v": Vector(0.5, 0.25, 0.125) if rule.dimension == 3 else Vector(0.5, 0.25)}
    got = []
    for mode in (0, None):
        with jit_after(mode):
            M = M0.copy()
            outcome = []
            for p in places:
                try:
                    orbit_apply(rule, M, p % len(M), P)
                    outcome.append("applied")
                except GmapRewriteError as exc:
                    outcome.append(type(exc).__name__)
            got.append((outcome, snapshot(M)))
            tiers = {b.tier for e in _engines_of(M) for b in e._bound.values()}
            assert tiers <= ({"compiled"} if mode == 0 else {"python"}), tiers
    assert got[0][0] == got[1][0]
    assert same_snapshot(got[0][1], got[1][1])


def test_the_front_door_comparison_applies_something():
    """The comparison above is not vacuous: each of its rules applies at dart 0 of its
    map with its parameter (a refusal everywhere would compare two unchanged maps)."""
    for name in ("cone_face", "extrude_face", "unsew_a1", "cone_3d"):
        rule = OLIB[name]
        M = cubes_row(2) if rule.dimension == 3 else colour_faces(grid_quads(2, 2), PALETTE_FLOAT)
        P = None
        if rule.params:
            P = {"v": Vector(0.5, 0.25, 0.125) if rule.dimension == 3 else Vector(0.5, 0.25)}
        with jit_after(None):
            before = len(M), M.alphas().tolist()
            orbit_apply(rule, M, 0, P)
            assert (len(M), M.alphas().tolist()) != before, name


def _engines_of(M):
    return [e for k, e in M.lowlevel().state.items() if isinstance(k, str) and "engine" in k]


@settings(max_examples=60)
@given(st.integers(2, 30), st.randoms(use_true_random=False))
def test_the_kernels_wide_overlap_walks_decide_as_the_python_tiers(n, rnd):
    """``_same_orbit_n`` / ``_meets_own_nb`` (Lemma 2 on orbits of three dimensions)
    against the Python tier's ``_meets_pair`` / ``_meets_own`` on random 3-maps of
    random involutions, classes of random darts (each in one orbit)."""
    from .test_fast import _matching

    A = np.array([_matching(rnd, n) for _ in range(4)], dtype=np.int32)
    dims = (1, 2, 3)
    rows = [memoryview(A[i]) for i in range(4)]
    ids = {}
    for d in range(n):  # the <1 2 3>-orbit of each dart
        if d not in ids:
            seen, out = {d}, [d]
            for x in out:
                for i in dims:
                    if A[i, x] not in seen:
                        seen.add(int(A[i, x]))
                        out.append(int(A[i, x]))
            for x in out:
                ids[x] = d
    darts = list(range(n))
    rnd.shuffle(darts)
    k = rnd.randint(2, min(4, n))
    classes = []
    for c in range(k):  # a class: 1-2 distinct darts of one orbit
        d = darts[c]
        mates = [x for x in range(n) if ids[x] == ids[d] and x != d and x not in darts[:k]]
        classes.append((d, *mates[:1]))
    S = np.zeros(3 * n + 8, dtype=np.int64)
    mark, wk = S[:n], S[n:]
    if k == 2:
        (d, *mine), (e, *other) = classes
        want = fast_mod._meets_pair(rows, dims, d, (d, *mine), e, (e, *other))
        assert jit._same_orbit_n(A, dims, d, e, mark, wk, n, 7, 8) == want
    own = {x: ci for ci, cl in enumerate(classes) for x in cl}
    want = fast_mod._meets_own(rows, dims, tuple(cl[0] for cl in classes), own)
    sc = np.array([cl[0] for cl in classes] + list(own) + list(own.values()), dtype=np.int64)
    got = jit._meets_own_nb(A, dims, sc, 0, k, k, len(own), mark, wk, 9)
    assert got == want


def test_a_kernel_that_does_not_compile_keeps_the_python_tier(monkeypatch):
    """A compile failure (here: numba refusing every signature) is no error of the
    application that triggered it: the tier says why and the Python tier runs."""

    def refuse(self, sig):
        raise jit.numba.core.errors.TypingError("refused by the test")

    monkeypatch.setattr(jit.numba.core.dispatcher.Dispatcher, "compile", refuse)
    monkeypatch.setattr(jit, "_CACHE", {})
    M = grid_quads(2, 2)
    eng = Engine(M, jit=1)
    rule = LIB["fold_edge"]
    eng.apply(rule, 0, {"w": Vector(0.0, -0.5)})  # promotes after this one: refused
    assert eng.tier(rule).startswith("python (the kernel did not compile (TypingError")
    eng.apply(rule, 8, {"w": Vector(0.0, -0.5)})
    assert M.is_valid()


def test_a_decline_after_the_walks_leaves_no_mark_for_the_next_call():
    """SewA3 hooked at two faces of one cube declines after walking result orbits (two
    corners of the hook face meet in one vertex with different centres).  The epochs of
    a call are taken before its first mark, so a later call never meets its marks: the
    epoch counter moved (this assertion is what fails when the epochs are taken at the
    end of the walks — no sequence of SewA3 applications on cube rows was found where
    the stale marks change a map, 96 × 96 hook pairs tried), and the next application
    gives the Python tier's map bit for bit."""
    M0 = cubes_row(2)
    ((x, y),) = sewing_pairs(M0, 2)
    sp = _sew_plan(M0.copy(), x)
    maps = {"compiled": M0.copy(), "python": M0.copy()}
    eng = {
        t: Engine(M, check_overlap=sp.overlap, jit=0 if t == "compiled" else None)
        for t, M in maps.items()
    }
    b = eng["compiled"].bind(sp.plan)
    S = maps["compiled"].lowlevel().state["compiled tier scratch"][0]
    before = int(S[0])
    assert b.fast([0, 16], {}, []) is None  # declined ...
    assert int(S[0]) > before  # ... after taking epochs (it had walked)
    for e in eng.values():
        e.apply(sp.plan, [x, y])
    assert same_snapshot(snapshot(maps["compiled"]), snapshot(maps["python"]))


def _tier_clock(py_ns: int, cc_ns: int):
    """A clock for measured promotions: each call of the trial reads it twice (start,
    end); the trial alternates the Python tier (even calls) and the compiled one."""
    reads = [0]

    def clock() -> int:
        c = reads[0]
        reads[0] += 1
        if c % 2 == 0:
            return 0
        return py_ns if (c // 2) % 2 == 0 else cc_ns

    return clock


@pytest.mark.parametrize(
    ("py_ns", "cc_ns", "kept"), [(1000, 5000, "python"), (5000, 1000, "compiled")]
)
def test_a_counted_promotion_keeps_the_faster_tier(monkeypatch, py_ns, cc_ns, kept):
    """After the threshold the two tiers alternate for 2 x TRIAL applications and the one
    with the smaller median time is kept (a fake clock decides here); the maps are the
    Python tier's bit for bit all along, whichever tier ran."""
    monkeypatch.setattr(core_mod, "_CLOCK", _tier_clock(py_ns, cc_ns))
    rule = LIB["translate_vertex"]
    maps = {t: grid_quads(4, 4) for t in ("measured", "python")}
    eng = {"measured": Engine(maps["measured"], jit=2), "python": Engine(maps["python"], jit=None)}
    hooks = [d for d in maps["python"].darts() if d % 3 == 0]
    for i in range(2 + 2 * core_mod.TRIAL):
        for e in eng.values():
            e.apply(rule, hooks[i % len(hooks)], {"v": Vector(0.25 * (i % 5), -0.5)})
    assert same_snapshot(snapshot(maps["measured"]), snapshot(maps["python"]))
    tier = eng["measured"].tier(rule)
    if kept == "compiled":
        assert tier == "compiled"
    else:
        assert tier == "python (measured faster: 1.00 µs per application against 5.00 compiled)"
    # after the decision the kept tier runs alone (the Python tier: no trial left)
    b = eng["measured"].bind(rule)
    assert b.trial is None and (b.jit is None) == (kept == "python")
    eng["measured"].apply(rule, hooks[0], {"v": Vector(1.0, 0.0)})
    eng["python"].apply(rule, hooks[0], {"v": Vector(1.0, 0.0)})
    assert same_snapshot(snapshot(maps["measured"]), snapshot(maps["python"]))


def test_an_explicit_promotion_is_not_measured():
    """``jit=0`` asks for the compiled tier itself: no trial."""
    eng = Engine(grid_quads(2, 2), jit=0)
    rule = LIB["translate_vertex"]
    assert eng.tier(rule) == "compiled"
    assert eng.bind(rule).trial is None
