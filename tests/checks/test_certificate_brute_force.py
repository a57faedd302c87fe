"""The batch-independence certificate (``checks.critical_pairs.independence_certificate``,
``engine.apply_batch(..., certificate=)``) brute-forced on random maps and batches.

1. Certified rules: on random maps, for random batches of dart-disjoint kernel matches
   (sometimes with one more arbitrary hook, which may share darts or not match), a
   simultaneous batch with the certificate (the orbit-sharing check of the certified
   embeddings skipped) and without it (the check run) give bit-identical maps and
   results, or the identical error with the map untouched.
2. Refused rules (an embedding the rule rewrites is not closed in L): on small maps there
   are batches of dart-disjoint matches that only the orbit check refuses, and applying
   them with that check skipped gives a map no sequential order of the same matches
   gives (or an invalid one): certifying the embedding would be unsound.  The one
   exception, ``red_face``, writes a constant: two writes into one face agree, so the
   skipped check never changes the result there (the refusal is structural and
   conservative), and the test says so.
"""

from __future__ import annotations

import contextlib
import functools
import itertools

import pytest
from hypothesis import event, given, settings
from hypothesis import strategies as st

from gmaprewrite.checks.critical_pairs import independence_certificate
from gmaprewrite.data import BLUE, Vector
from gmaprewrite.engine import Engine, apply_batch
from gmaprewrite.engine import batch as batch_module
from gmaprewrite.engine.errors import ConflictError, EngineError
from gmaprewrite.gmap.build import (
    cube,
    grid_quads,
    grid_triangles,
    mobius,
    polygon,
    prism,
    tetrahedron,
)
from gmaprewrite.gmap.store import is_isomorphic
from gmaprewrite.schemes.library import load_library
from gmaprewrite.strategies import embedded_gmaps, gmaps, surfaces

from ..engine._kit import PALETTE_EXACT, colour_faces, same_snapshot, snapshot, spring_map

LIB = load_library()
#: Library rules whose certificate covers an embedding they rewrite (col, a face closed in L).
CERTIFIED = ["triangulate", "triangulate_color", "triangulate_color_4"]
SIDES = {"triangulate": 3, "triangulate_color": 3, "triangulate_color_4": 4}
PARAMS = {"v": Vector(1, 2), "w": Vector(0, 1)}


@functools.cache
def certificate(name):
    return independence_certificate(LIB[name])


@contextlib.contextmanager
def orbit_checks(trust_all=False):
    """Record the embeddings whose orbit-sharing check each simultaneous batch runs;
    with *trust_all*, skip the check for every embedding (what a certificate of all of
    them would do)."""
    real = batch_module._footprints
    seen = []

    def spy(engine, b, preps, trusted=()):
        if trust_all:
            trusted = {e.name for e in b.plan.embeddings}
        got = real(engine, b, preps, trusted)
        seen.append(sorted(got))
        return got

    batch_module._footprints = spy
    try:
        yield seen
    finally:
        batch_module._footprints = real


def run(M, rule, hooks, *, mode="simultaneous", cert=None, trust_all=False, **kw):
    """Apply a batch on a copy of *M*: (the copy, the result summary or the error, the
    embeddings whose orbit check ran)."""
    D = M.copy()
    with orbit_checks(trust_all) as seen:
        try:
            r = apply_batch(
                Engine(D), rule, hooks, PARAMS, mode=mode, vectorise=False, certificate=cert, **kw
            )
        except EngineError as exc:
            return D, exc, seen
    return D, (r.applied, r.created, r.deleted, r.skipped), seen


def _bare(M):
    for e in list(M.embeddings):
        M.remove_embedding(e.name)
    return M


def _topologies(sides):
    """Maps with many faces of *sides* edges (the rule's face), and arbitrary ones."""
    s, wrap = st.integers(1, 3), st.tuples(st.booleans(), st.booleans())
    if sides == 3:
        many = [
            st.builds(lambda w, h, wr: grid_triangles(w, h, wrap=wr), s, s, wrap),
            st.just(None).map(lambda _: tetrahedron(dim=2)),
        ]
    else:
        many = [
            st.builds(lambda w, h, wr: grid_quads(w, h, wrap=wr), s, s, wrap),
            st.just(None).map(lambda _: cube(dim=2)),
            st.builds(lambda k: prism(k, dim=2), st.integers(3, 5)),
            st.builds(mobius, st.integers(3, 5)),
        ]
    faces = st.one_of(*many)
    other = st.one_of(surfaces(max_size=3), gmaps(dim=2, max_darts=16))
    return st.one_of(faces, faces, other).map(_bare)


def disjoint_hooks(M, rule, order, most):
    """Hooks (in *order*) whose kernel matches share no dart, at most *most* of them."""
    eng = Engine(M.copy())
    R = eng.reader()
    b = eng.bind(rule, R)
    kept, used = [], set()
    for h in order:
        try:
            m = set(eng.prepare(b, [h], PARAMS, R).m)
        except EngineError:
            continue
        if not m & used:
            kept.append(h)
            used |= m
            if len(kept) == most:
                break
    return kept


@settings(max_examples=80)
@given(st.data())
def test_certified_batches_are_bit_identical_with_and_without_the_check(data):
    name = data.draw(st.sampled_from(CERTIFIED))
    rule = LIB[name]
    total = data.draw(st.sampled_from([True, True, True, False]))  # False: some ⊥ labels
    M = data.draw(embedded_gmaps(rule.embeddings, maps=_topologies(SIDES[name]), total=total))
    ds = M.darts().tolist()
    hooks = disjoint_hooks(M, rule, data.draw(st.permutations(ds)), data.draw(st.integers(1, 8)))
    if data.draw(st.booleans()):  # one more hook: it may share darts, or not match
        hooks.insert(data.draw(st.integers(0, len(hooks))), data.draw(st.sampled_from(ds)))
    before = snapshot(M)
    D0, out0, ran0 = run(M, rule, hooks)
    D1, out1, ran1 = run(M, rule, hooks, cert=certificate(name))
    event(
        f"{type(out0).__name__}" if isinstance(out0, EngineError) else f"applied {min(out0[0], 3)}+"
    )
    if isinstance(out0, EngineError) or isinstance(out1, EngineError):
        assert type(out0) is type(out1) and str(out0) == str(out1), (name, hooks, out0, out1)
        if isinstance(out0, ConflictError):
            assert out0.conflicts == out1.conflicts
        assert same_snapshot(snapshot(D0), before) and same_snapshot(snapshot(D1), before)
        return
    assert out0 == out1, (name, hooks)
    assert same_snapshot(snapshot(D0), snapshot(D1)), (name, hooks)
    # the comparison is the one the certificate is about: the col orbit check ran
    # without it and was skipped with it
    assert ran0 == [["col"]] and ran1 == [[]], (ran0, ran1)


# -- rules the certificate refuses --------------------------------------------------------
def _coloured(M):
    return colour_faces(M, PALETTE_EXACT)


#: (rule, map): a small map on which a witness exists.
WITNESSED = [
    ("translate_vertex", lambda: grid_quads(2, 1)),
    ("face_stretch", lambda: grid_quads(2, 1)),
    ("enlarge_triangle", lambda: grid_triangles(1, 1)),
    ("sew_edges", lambda: polygon(4)),
    ("propagate_color", lambda: _coloured(grid_quads(2, 1, col=BLUE))),
    ("remove_edge", lambda: _coloured(grid_quads(3, 1, col=BLUE))),
    ("stretch_spring", lambda: spring_map(grid_quads(2, 1))),
    ("shear_spring_isotropic", lambda: spring_map(grid_quads(2, 1))),
    ("shear_spring_anisotropic", lambda: spring_map(grid_quads(2, 1))),
    ("bending_spring", lambda: spring_map(grid_quads(4, 1))),
]


def _iso(a, b):
    return is_isomorphic(a.compacted()[0], b.compacted()[0])


def orbit_only_conflicts(M, rule):
    """Pairs of hook rows whose kernel matches share no dart but which a simultaneous
    batch refuses: the orbit-sharing check (the one a certificate would skip) found them."""
    eng = Engine(M.copy())
    R = eng.reader()
    b = eng.bind(rule, R)
    matches = []
    for hooks in itertools.product(M.darts().tolist(), repeat=len(rule.hooks)):
        try:
            matches.append((list(hooks), set(eng.prepare(b, list(hooks), PARAMS, R).m)))
        except EngineError:
            continue
    for (ha, ma), (hb, mb) in itertools.combinations(matches, 2):
        if ma & mb:
            continue
        rows = [ha, hb] if len(rule.hooks) > 1 else [ha[0], hb[0]]
        _, out, _ = run(M, rule, rows, skip=())
        if isinstance(out, ConflictError):
            assert all("orbit" in what for _i, _j, what in out.conflicts), out.conflicts
            yield rows


def skipping_mattered(M, rule, rows):
    """With the orbit check skipped the batch applies, and its map is invalid or no
    sequential order of the same matches gives it (up to isomorphism, values exact)."""
    D, out, ran = run(M, rule, rows, trust_all=True, skip=())
    assert ran == [[]]
    if isinstance(out, EngineError):
        return False
    orders = [run(M, rule, r, mode="sequential", skip=()) for r in (rows, rows[::-1])]
    sequential = [S for S, o, _ in orders if not isinstance(o, EngineError)]
    return bool(D.validate()) or not any(_iso(D, S) for S in sequential)


@pytest.mark.parametrize(("name", "make"), WITNESSED, ids=[w[0] for w in WITNESSED])
def test_a_refused_rule_has_batches_where_the_check_matters(name, make):
    rule, M = LIB[name], make()
    cert = certificate(name)
    eng = Engine(M.copy())
    rewritten = {c.emb for c in eng.bind(rule, eng.reader()).plan.classes if c.mode == "traverse"}
    assert rewritten and not rewritten & cert.embeddings  # the check runs for them
    refused = 0
    for rows in orbit_only_conflicts(M, rule):
        refused += 1
        if skipping_mattered(M, rule, rows):
            return
    pytest.fail(f"{name}: {refused} batch(es) refused by the orbit check, none a witness")


def test_a_constant_write_never_needs_the_check():
    """red_face sets its face to red: two dart-disjoint matches in one face are refused
    (the certificate cannot prove col orbits apart: L is one dart), yet skipping the
    check would give the sequential result every time — no witness is expected."""
    rule, M = LIB["red_face"], _coloured(grid_quads(2, 1, col=BLUE))
    assert certificate("red_face").embeddings == frozenset()
    refused = list(orbit_only_conflicts(M, rule))
    assert refused  # two darts of one face
    assert not any(skipping_mattered(M, rule, rows) for rows in refused)
