"""Overlap search (Lemma 2, Theorem 4): kernel matches that merge embedding orbits.

:func:`find_overlap` looks for an embedded G-map and a kernel match that violates
Lemma 2's non-overlap condition (two nodes of L in different ⟨o⟩-orbits of L matched
into one ⟨o⟩-orbit of G) **and** makes the scheme go wrong (the instantiation fails, or
the application's result is not an embedded G-map) — the encoding of
:mod:`gmaprewrite.smt.schemes` with the overlap as an extra constraint, replayed with
``apply_scheme``.

The search *prefers* maps whose faces are closed polygons of at least three edges (no
0- or 1-border, no digon), first as separate polygons (every αi, i ≥ 2, a loop), the
maps of the paper's figures: on face stretching (Fig 38) the answer is then the
triangle of Fig 40 — six darts, the shared top vertex given two positions — rather
than a 4-dart digon or a triangle folded onto itself.  The preference is dropped when it
cannot be met, and never restricts a proof: ``Proved`` means no overlapping kernel
match on any map of at most N darts makes the scheme fail.

Examples
--------
>>> from gmaprewrite.schemes.library import load_library
>>> lib = load_library()
>>> cex = find_overlap(lib["face_stretch"], 12)
>>> cex.darts, cex.stage
(6, 'instantiation')
>>> find_overlap(lib["translate_vertex"], 12).proved      # one node: cannot overlap
True
"""

from __future__ import annotations

from collections.abc import Iterable
from typing import Any

from .results import Verdict
from .schemes import scheme_counterexample

__all__ = ["DECIDER_TIMEOUT", "find_overlap", "overlap_decider", "register_overlap_decider"]

#: Seconds the overlap decider may spend per undecided pair of orbits (a time-out
#: leaves the pair undecided: the conservative answer).
DECIDER_TIMEOUT = 5.0


def find_overlap(
    scheme: Any,
    max_darts: int = 16,
    *,
    laws: Iterable[Any] = (),
    timeout: float | None = 60.0,
    minimise: bool = True,
    nondegenerate: bool = True,
) -> Verdict:
    """An overlapping kernel match that makes *scheme* fail (Lemma 2 / Thm 4), or
    ``Proved`` when there is none on maps of at most *max_darts* darts."""
    return scheme_counterexample(
        scheme,
        max_darts,
        timeout=timeout,
        minimise=minimise,
        laws=laws,
        overlap=True,
        prefer_nondegenerate=nondegenerate,
    )


def overlap_decider(
    scheme: Any,
    embedding: Any,
    v: Any,
    w: Any,
    *,
    max_darts: int | None = None,
    timeout: float = DECIDER_TIMEOUT,
) -> Any:
    """A decider for :func:`gmaprewrite.checks.overlap_risks`: an embedded G-map and a
    kernel match putting the ⟨o⟩-orbits of v and w of L into one orbit of the map
    (``(GMapGraph, Morphism)``), or ``None`` (no witness up to the bound — a bounded
    search cannot prove impossibility for every size; a time-out, after *timeout*
    seconds, gives ``None`` too: the pair stays undecided, the conservative answer).

    Registered with :mod:`gmaprewrite.checks` when :mod:`gmaprewrite.smt` is imported,
    and, through a stand-in that imports it on first use, by ``gr.check`` (so by
    ``gmaprewrite check`` too), so ``overlap_risks`` asks it about the pairs its own
    witness search leaves undecided; :func:`register_overlap_decider` is idempotent.
    """
    import z3

    from ..category.morphism import Morphism
    from ..gmap.constraints import GMapGraph
    from ..schemes.scheme import complete_scheme
    from .encoding import BoundedGMap
    from .model import model_algebra
    from .schemes import SchemeEncoding
    from .shape import RuleShape
    from .solve import dart_namer, solve_bounded
    from .topology import TopologyEncoding

    sc = complete_scheme(scheme, scheme.embeddings)
    shape = RuleShape.of(sc.L, sc.K, sc.R, sc.dimension)
    N = max_darts or max(12, len(shape.order) + 6)
    M = BoundedGMap(N, sc.dimension, extra=len(shape.added))
    topo = TopologyEncoding(shape, M)
    enc = SchemeEncoding(sc, M, shape, topo)
    name = getattr(embedding, "name", embedding)
    together = enc.SG[name][v, w]
    if together is False:
        return None
    goal = [
        *topo.match_constraints(),
        *enc.constraints(),
        z3.BoolVal(True) if together is True else together,
    ]
    out = solve_bounded(M, goal, fixed=len(shape.order), timeout=timeout)
    if out.status != "sat":
        return None
    namer = dart_namer(shape.order, list(sc.R.nodes) + list(sc.L.nodes))
    G0 = M.decode(out.model, keep=range(len(shape.order)), names=namer)
    _alg, conv = model_algebra(enc.enc, out.model)
    from ..category.labels import Labels

    labels = {}
    for u in range(M.N):
        nm = namer(u)
        if nm in set(G0.nodes):
            labels[nm] = Labels(
                {
                    e.name: conv.to_py(
                        out.model.eval(enc.p[e.name][u], model_completion=True), e.sort
                    )
                    for e in sc.embeddings
                }
            )
    G = G0.with_node_labels(labels)
    Gm = GMapGraph(G, sc.dimension, sc.embeddings)
    m = Morphism.infer(sc.L.unlabelled(), G, {x: x for x in shape.order})
    return Gm, m


def register_overlap_decider() -> None:
    """Offer :func:`overlap_decider` to :mod:`gmaprewrite.checks` (idempotent)."""
    from ..checks.overlap import register_overlap_decider as register

    register(overlap_decider)
