"""Hypothesis strategies for G-maps: fast stores, literal graphs, embeddings, meshes.

- :func:`gmaps` — n-G-maps (n drawn from 0..3 by default) built by *legal sewing* of
  isolated darts (:meth:`GMap.sew` with its CGAL-style check), so every result is a
  valid G-map; Hypothesis shrinks towards fewer darts and fewer sewings;
- :func:`surfaces` and :func:`closed_surfaces` — targeted 2-G-maps with positions:
  polygons, grids of quads and triangles, Möbius bands, pillows (spheres), tori,
  prisms, cubes, tetrahedra;
- :func:`embedded_gmaps` — G-maps with several consistent embeddings (one value per
  orbit, drawn per sort; optionally partial);
- :func:`literal_gmaps` — the same as literal :class:`~gmaprewrite.category.Graph`\\ s
  (``GMap.to_graph``);
- :func:`broken_gmaps` — valid maps with a few random α edits (to test validators);
- :func:`values_for` — a strategy of values of a sort (``point2D``, ``color`` …).

Examples
--------
>>> from hypothesis import given, settings
>>> @settings(max_examples=5, database=None)
... @given(gmaps())
... def check(M):
...     assert M.is_valid()
>>> check()
"""

from __future__ import annotations

from collections.abc import Iterable
from fractions import Fraction
from typing import Any

import numpy as np
from hypothesis import strategies as st

from ..gmap import build
from ..gmap.orbit_type import Embedding, OrbitType
from ..gmap.store import GMap

__all__ = [
    "broken_gmaps",
    "closed_surfaces",
    "default_embeddings",
    "embedded_gmaps",
    "gmaps",
    "literal_gmaps",
    "surfaces",
    "values_for",
]


_DIMS = st.integers(0, 3)


def _draw_int(draw: Any, x: int | st.SearchStrategy[int]) -> int:
    return draw(x) if isinstance(x, st.SearchStrategy) else int(x)


@st.composite
def gmaps(
    draw: Any,
    dim: int | st.SearchStrategy[int] = _DIMS,
    max_darts: int = 12,
    *,
    min_darts: int = 1,
    max_sewings: int | None = None,
) -> GMap:
    """An n-G-map made by legal i-sewings of isolated darts (always valid).

    Parameters
    ----------
    dim
        n, or a strategy for it.
    max_darts, min_darts
        Bounds on the number of darts.
    max_sewings
        Bound on the attempted sewings (default 3 × darts); illegal ones are skipped.
    """
    n = _draw_int(draw, dim)
    k = draw(st.integers(min_darts, max(min_darts, max_darts)))
    M = GMap(n, k)
    if k < 2:
        return M
    ops = draw(
        st.lists(
            st.tuples(st.integers(0, n), st.integers(0, k - 1), st.integers(0, k - 1)),
            max_size=3 * k if max_sewings is None else max_sewings,
        )
    )
    for i, d, e in ops:
        if d != e and M.can_sew(i, d, e):
            M.sew(i, d, e)
    return M


def surfaces(*, max_size: int = 4, closed: bool | None = None) -> st.SearchStrategy[GMap]:
    """Targeted 2-G-maps with a float ``pos`` (``point2D`` or ``point3D``).

    ``closed=True`` only closed surfaces (pillows, tori, cubes, prisms, tetrahedra),
    ``False`` only open ones (polygons, grids, Möbius bands), ``None`` both.
    """
    s = st.integers(1, max_size)
    k = st.integers(3, max_size + 3)
    opened = [
        st.builds(lambda k: build.polygon(k), st.integers(1, max_size + 3)),
        st.builds(lambda w, h: build.grid_quads(w, h), s, s),
        st.builds(lambda w, h: build.grid_triangles(w, h), s, s),
        st.builds(lambda k: build.mobius(k), st.integers(3, max_size + 3)),
    ]
    shut = [
        st.builds(
            lambda k: build.from_faces([list(range(k)), list(range(k))[::-1]], _circle(k)), k
        ),
        st.builds(lambda w, h: build.torus(w, h), s, s),
        st.just(None).map(lambda _: build.cube(dim=2)),
        st.just(None).map(lambda _: build.tetrahedron(dim=2)),
        st.builds(lambda k: build.prism(k, dim=2), k),
    ]
    choices = opened if closed is False else shut if closed else opened + shut
    return st.one_of(*choices)


def closed_surfaces(*, max_size: int = 4) -> st.SearchStrategy[GMap]:
    """Closed 2-G-maps (no border): pillows (spheres), tori, cubes, prisms, tetrahedra."""
    return surfaces(max_size=max_size, closed=True)


def _circle(k: int) -> np.ndarray:
    ang = 2 * np.pi * np.arange(k) / k
    return np.stack((np.cos(ang), np.sin(ang)), axis=1)


def values_for(sort: str) -> st.SearchStrategy[Any]:
    """Values of a sort of the paper's signature (exact small ints and halves for
    points/vectors; named and exact colours; small reals); other sorts: small ints.

    >>> values_for("point2D")
    tuples(one_of(integers(min_value=-3, max_value=3), ...
    """
    from ..data import paper

    coord = st.one_of(st.integers(-3, 3), st.sampled_from([Fraction(1, 2), Fraction(-3, 2)]))
    if sort in ("point2D", "vector2D", "point3D", "vector3D"):
        cls = paper.Point if sort.startswith("point") else paper.Vector
        k = 2 if sort.endswith("2D") else 3
        return st.tuples(*([coord] * k)).map(lambda c: cls(*c))
    if sort == "color":
        named = st.sampled_from(list(paper.COLOR_NAMES.values()))
        exact = st.tuples(*[st.sampled_from([0, Fraction(1, 4), Fraction(1, 2), 1])] * 3).map(
            lambda c: paper.Color(*c)
        )
        return st.one_of(named, exact)
    if sort == "real":
        return st.one_of(st.integers(-5, 5), st.sampled_from([0.5, 1.25, -2.0]))
    return st.integers(0, 9)


def default_embeddings(n: int) -> tuple[Embedding, ...]:
    """``pos: ⟨1 … n⟩ → point2D`` and, when n ≥ 1, ``col: ⟨0 1⟩ → color``, plus for n ≥ 1
    an edge embedding ``k: ⟨0 2 … n⟩ → real`` (a stiffness, as in Fig 46).

    >>> [str(e) for e in default_embeddings(2)]
    ['pos: ⟨1 2⟩ → point2D', 'col: ⟨0 1⟩ → color', 'k: ⟨0 2⟩ → real']
    """
    out = [Embedding("pos", OrbitType(range(1, n + 1)), "point2D")]
    if n >= 1:
        out.append(Embedding("col", OrbitType((0, 1)), "color"))
        out.append(Embedding("k", OrbitType([0, *range(2, n + 1)]), "real"))
    return tuple(out)


@st.composite
def embedded_gmaps(
    draw: Any,
    embeddings: Iterable[Embedding | str] | None = None,
    *,
    maps: st.SearchStrategy[GMap] | None = None,
    total: bool = True,
    values: dict[str, st.SearchStrategy[Any]] | None = None,
) -> GMap:
    """A G-map with consistent values for several embeddings (one value per orbit).

    Parameters
    ----------
    embeddings
        The embeddings (default :func:`default_embeddings` of the drawn dimension);
        orbit dimensions above n are dropped.
    maps
        The strategy of the underlying maps (default :func:`gmaps`).
    total
        When false, each orbit is left unlabelled (⊥) with some probability, and
        inside a labelled orbit some darts may be unlabelled too (still consistent).
    values
        ``{sort: strategy}`` overriding :func:`values_for`.
    """
    M = draw(maps if maps is not None else gmaps())
    n = M.n
    if embeddings is None:
        embs = list(default_embeddings(n))
    else:
        embs = []
        for e in embeddings:
            e = e if isinstance(e, Embedding) else Embedding.parse(e)
            embs.append(Embedding(e.name, OrbitType(i for i in e.orbit if i <= n), e.sort))
    for e in embs:
        if e.name in {x.name for x in M.embeddings}:
            M.remove_embedding(e.name)
        M.add_embedding(e)
        strat = (values or {}).get(e.sort)
        if strat is None:  # (a strategy's truth value is a Hypothesis warning)
            strat = values_for(e.sort)
        for r in M.representatives(e.orbit).tolist():
            if not total and draw(st.booleans()):
                continue
            v = draw(strat)
            ds = M.orbit(r, e.orbit)
            if total:
                M.set_labels(ds, e.name, v)
            else:
                keep = [d for d in ds.tolist() if draw(st.integers(0, 3)) > 0] or [r]
                M.set_labels(keep, e.name, v)
    return M


def literal_gmaps(
    maps: st.SearchStrategy[GMap] | None = None, *, embedded: bool = False
) -> st.SearchStrategy[Any]:
    """Literal G-maps (``category.Graph``) from :func:`gmaps` (or *maps*), via ``to_graph``;
    with ``embedded=True`` from :func:`embedded_gmaps`."""
    base = maps if maps is not None else (embedded_gmaps() if embedded else gmaps())
    return base.map(lambda M: M.to_graph())


@st.composite
def broken_gmaps(
    draw: Any,
    maps: st.SearchStrategy[GMap] | None = None,
    max_edits: int = 3,
) -> GMap:
    """A valid map with up to *max_edits* random directed α edits (an arc retargeted,
    or removed with −1): a test input for validators.  May happen to stay valid."""
    M = draw(maps if maps is not None else gmaps())
    k = len(M)
    edits = draw(
        st.lists(
            st.tuples(st.integers(0, M.n), st.integers(0, k - 1), st.integers(-1, k - 1)),
            max_size=max_edits,
        )
    )
    for i, d, e in edits:
        M.set_alpha(i, d, e)
    return M
