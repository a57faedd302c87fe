"""Independence certificates (checks.critical_pairs) and their use by the batch engine."""

from __future__ import annotations

import numpy as np
import pytest

import gmaprewrite as gr
from gmaprewrite.checks.critical_pairs import (
    IndependenceCertificate,
    critical_pairs,
    independence_certificate,
    orbit_closed,
)
from gmaprewrite.data import BLUE
from gmaprewrite.engine import Engine, apply_batch
from gmaprewrite.engine import batch as batch_module
from gmaprewrite.engine.errors import ConflictError, EngineError
from gmaprewrite.engine.plan import compile_rule
from gmaprewrite.errors import GmapRewriteError
from gmaprewrite.gmap.build import grid_quads, grid_triangles
from gmaprewrite.gmap.constraints import GMapGraph
from gmaprewrite.schemes.independence import scheme_step
from gmaprewrite.schemes.instantiate import find_kernel_matches
from gmaprewrite.schemes.library import load_library, load_library_file

TRI = load_library_file("triangulation.rules")


@pytest.fixture(scope="module")
def cert4():
    return independence_certificate(TRI["triangulate"])


def _state(M):
    """Everything the store holds, as plain arrays (bit-for-bit comparison)."""
    low = M.lowlevel()
    cols = {
        k: (np.array(c.mask, copy=True), np.array(c.data, copy=True))
        for k, c in sorted(low.columns.items())
    }
    return np.array(low.alive, copy=True), np.array(low.alpha, copy=True), cols


def _same(a, b):
    assert np.array_equal(a[0], b[0]) and np.array_equal(a[1], b[1])
    assert a[2].keys() == b[2].keys()
    for k in a[2]:
        assert np.array_equal(a[2][k][0], b[2][k][0]), k
        assert np.array_equal(a[2][k][1], b[2][k][1], equal_nan=True), k


def test_only_made_by_the_analysis():
    with pytest.raises(GmapRewriteError, match="cannot be constructed by hand"):
        IndependenceCertificate(TRI["triangulate_color"], frozenset({"col"}), 6, ())


def test_certified_embeddings_are_closed_and_every_pair_a_kernel_overlap(cert4):
    s = TRI["triangulate"]
    assert cert4.embeddings == {"col"} and cert4.max_darts == len(s.L.nodes)
    assert cert4.critical_pairs and {cp.kind for cp in cert4.critical_pairs} == {"kernel overlap"}
    assert orbit_closed(s.L, (0, 1)) and not orbit_closed(s.L, (1, 2))
    # orbits a single dart opens onto are never certified (two recolourings of one face)
    assert independence_certificate(load_library()["red_face"]).embeddings == frozenset()
    # and there the enumeration does find the orbit overlap the engine check guards against
    kinds = {
        cp.kind for cp in critical_pairs(load_library()["red_face"], load_library()["red_face"], 2)
    }
    assert "orbit overlap" in kinds


@pytest.mark.parametrize(
    "name, M",
    [
        ("triangulate_color", grid_triangles(1, 1, pos=False, col=BLUE, wrap=(True, True))),
        ("triangulate", grid_triangles(2, 1, col=BLUE)),
        ("triangulate_color_4", grid_quads(2, 1, pos=False, col=BLUE, wrap=(True, False))),
    ],
)
def test_claim_holds_on_maps_with_many_matches(name, M):
    """The certificate's claim checked directly, literally: two applications at
    dart-disjoint kernel matches touch disjoint orbits of each certified embedding
    (on maps with many faces: the enumeration's bound |L| holds only one pattern)."""
    s = TRI[name]
    proved = {e.name for e in s.embeddings if orbit_closed(s.L, e.orbit.dims)}
    assert proved == {"col"}  # what independence_certificate(s).embeddings holds
    G = GMapGraph(M.to_graph(), 2, s.embeddings)
    steps = []
    for m in find_kernel_matches(s, G):
        try:
            steps.append(scheme_step(s, G, m))
        except GmapRewriteError:
            continue
    disjoint = 0
    for i, x in enumerate(steps):
        for y in steps[i + 1 :]:
            if set(x.node_map.values()) & set(y.node_map.values()):
                continue
            disjoint += 1
            for e in s.embeddings:
                if e.name in proved:
                    ox = {frozenset(G.orbit(d, e.orbit)) for d in x.node_map.values()}
                    oy = {frozenset(G.orbit(d, e.orbit)) for d in y.node_map.values()}
                    assert not ox & oy
    assert disjoint > 0


def _batch(cert, mode="simultaneous", hooks=None, vectorise=False):
    M = grid_triangles(5, 3, col=BLUE)
    hooks = M.representatives("<0 1>") if hooks is None else hooks
    r = apply_batch(
        Engine(M), TRI["triangulate"], hooks, mode=mode, vectorise=vectorise,
        certificate=cert,
    )  # fmt: skip
    return M, r


def test_skip_gives_a_bit_identical_result(cert4, monkeypatch):
    checked = []
    real = batch_module._footprints

    def spy(*args):
        got = real(*args)
        checked.append(sorted(got))
        return got

    monkeypatch.setattr(batch_module, "_footprints", spy)
    M0, r0 = _batch(None)
    M1, r1 = _batch(cert4)
    assert checked == [["col"], []]  # the orbit check ran without, was skipped with
    assert r0.applied == r1.applied == 30 and not r1.vectorised
    _same(_state(M0), _state(M1))
    assert M1.is_valid()
    for mode, vec in [("sequential", False), ("simultaneous", "auto")]:
        Ma, _ = _batch(None, mode, vectorise=vec)
        Mb, _ = _batch(cert4, mode, vectorise=vec)
        _same(_state(Ma), _state(Mb))


def test_shared_darts_give_the_same_conflict_error(cert4):
    M = grid_triangles(5, 3, col=BLUE)
    reps = M.representatives("<0 1>").tolist()
    hooks = [*reps[:3], int(M.lowlevel().alpha[0, reps[0]])]  # two hooks in one face
    errs = []
    for cert in (None, cert4):
        with pytest.raises(ConflictError) as ei:
            _batch(cert, hooks=hooks)
        errs.append(ei.value.conflicts)
    assert errs[0] == errs[1] and len(errs[0]) > 1  # the dart and the col orbit


def test_a_certificate_of_another_rule_is_refused(cert4):
    M = grid_quads(2, 2, col=BLUE)
    before = _state(M)
    with pytest.raises(EngineError, match="about 'triangulate', not 'triangulate_4'"):
        apply_batch(
            Engine(M), TRI["triangulate_4"], M.representatives("<0 1>"),
            mode="simultaneous", certificate=cert4,
        )  # fmt: skip
    _same(before, _state(M))


def test_front_door(cert4):
    M0 = grid_triangles(3, 2, col=BLUE)
    M1 = grid_triangles(3, 2, col=BLUE)
    rule = TRI["triangulate"]
    a0 = gr.apply_batch(rule, M0, M0.representatives("<0 1>"), mode="simultaneous")
    a1 = gr.apply_batch(
        rule, M1, M1.representatives("<0 1>"), mode="simultaneous", certificate=cert4
    )
    assert a0.applied == a1.applied == 12
    _same(_state(M0), _state(M1))


def test_a_compiled_rule_keeps_its_certificate(cert4):
    """The engine compiles the scheme completed to the map's embeddings; the certificate
    of the scheme still applies to it (the proof reads L's arcs only)."""
    M = grid_triangles(3, 2, col=BLUE)
    plan = compile_rule(TRI["triangulate"], M.embeddings)
    assert cert4.violations(plan.scheme) == []
    r = apply_batch(
        Engine(M), plan, M.representatives("<0 1>"), mode="simultaneous", vectorise=False,
        certificate=cert4,
    )  # fmt: skip
    assert r.applied == 12 and M.is_valid()
