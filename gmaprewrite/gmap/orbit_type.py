"""Orbit types ⟨o⟩ and embedding operations π: ⟨o⟩ → τ (paper Def 3 and Def 5).

An orbit type of dimension n is a subset of [0, n], written as an ordered word in
brackets: ⟨1 2⟩ (vertex of a 2-G-map), ⟨0 2⟩ (edge), ⟨0 1⟩ (face), ⟨0⟩ (half-edge).
An embedding operation names a data type τ attached to the ⟨o⟩-orbits.

Examples
--------
>>> o = OrbitType.parse("<1 2>")
>>> o, str(o), 2 in o
(OrbitType((1, 2)), '⟨1 2⟩', True)
>>> OrbitType.cell(0, 2), OrbitType.cell(2, 2)
(OrbitType((1, 2)), OrbitType((0, 1)))
>>> pos = Embedding("pos", OrbitType((1, 2)), "point2D")
>>> print(pos)
pos: ⟨1 2⟩ → point2D
>>> Embedding.parse("col: <0 1> -> color")
Embedding(name='col', orbit=OrbitType((0, 1)), sort='color')
"""

from __future__ import annotations

import re
from collections.abc import Iterable, Iterator
from dataclasses import dataclass

from ..errors import EmbeddingError
from ..limits import clip, natural

__all__ = ["Embedding", "OrbitType"]


@dataclass(frozen=True, init=False)
class OrbitType:
    """An orbit type ⟨o⟩: a set of dimensions, kept sorted (Def 3).

    Examples
    --------
    >>> from gmaprewrite.examples.objects import COL, POS
    >>> POS.orbit, str(COL.orbit), 0 in COL.orbit, list(POS.orbit)
    (OrbitType((1, 2)), '⟨0 1⟩', True, [1, 2])
    >>> OrbitType.full(2), OrbitType((2, 0, 2)).ascii(), OrbitType(()).max_dim()
    (OrbitType((0, 1, 2)), '<0 2>', -1)
    """

    dims: tuple[int, ...]

    def __init__(self, dims: Iterable[int] = ()) -> None:
        ds = tuple(sorted(set(int(d) for d in dims)))
        if any(d < 0 for d in ds):
            raise EmbeddingError(f"orbit type {ds} has a negative dimension")
        object.__setattr__(self, "dims", ds)

    @classmethod
    def parse(cls, text: str) -> OrbitType:
        """Parse ``"<1 2>"``, ``"⟨1 2⟩"``, ``"<1,2>"`` or ``"1 2"``.

        Examples
        --------
        >>> OrbitType.parse("<0 2>") == OrbitType.parse("⟨0,2⟩") == OrbitType.parse("0 2")
        True
        >>> OrbitType.parse("<a b>")
        Traceback (most recent call last):
        ...
        gmaprewrite.errors.EmbeddingError: cannot read orbit type '<a b>': write dimensions between brackets, e.g. <1 2>
        """
        inner = text.strip()
        if inner[:1] in "<⟨" and inner[-1:] in ">⟩":
            inner = inner[1:-1]
        parts = [p for p in re.split(r"[\s,]+", inner) if p]
        if not all(natural(p) is not None for p in parts):
            raise EmbeddingError(
                f"cannot read orbit type {clip(text)!r}: write dimensions between brackets, "
                "e.g. <1 2>"
            )
        return cls(int(p) for p in parts)

    @classmethod
    def cell(cls, i: int, n: int) -> OrbitType:
        """The i-cell orbit type of an n-G-map: ⟨[0, n] − {i}⟩.

        Examples
        --------
        >>> [str(OrbitType.cell(i, 2)) for i in range(3)]      # vertex, edge, face of a 2-G-map
        ['⟨1 2⟩', '⟨0 2⟩', '⟨0 1⟩']
        """
        if not 0 <= i <= n:
            raise EmbeddingError(f"there is no {i}-cell in dimension {n}")
        return cls(d for d in range(n + 1) if d != i)

    @classmethod
    def full(cls, n: int) -> OrbitType:
        """⟨0 1 … n⟩, the connected component."""
        return cls(range(n + 1))

    def __contains__(self, i: object) -> bool:
        return i in self.dims

    def __iter__(self) -> Iterator[int]:
        return iter(self.dims)

    def __len__(self) -> int:
        return len(self.dims)

    def max_dim(self) -> int:
        """The largest dimension in the type (-1 for ⟨⟩)."""
        return self.dims[-1] if self.dims else -1

    def __str__(self) -> str:
        return "⟨" + " ".join(map(str, self.dims)) + "⟩"

    def ascii(self) -> str:
        """The ASCII form ``<1 2>`` used in rule files."""
        return "<" + " ".join(map(str, self.dims)) + ">"

    def __repr__(self) -> str:
        return f"OrbitType({self.dims!r})"


@dataclass(frozen=True)
class Embedding:
    """An embedding operation π: ⟨o⟩ → τ (Def 5): a name, an orbit type, a data type name.

    Parameters
    ----------
    name
        The operation name, used as ``v.name`` in terms and as the label kind.
    orbit
        The orbit type on which the values are constant.
    sort
        The name of the data type τ in the user signature.

    Examples
    --------
    >>> from gmaprewrite.examples.objects import COL, POS
    >>> POS
    Embedding(name='pos', orbit=OrbitType((1, 2)), sort='point2D')
    >>> str(COL), COL == Embedding.parse("col: <0 1> -> color")
    ('col: ⟨0 1⟩ → color', True)
    """

    name: str
    orbit: OrbitType
    sort: str

    def __post_init__(self) -> None:
        if not isinstance(self.orbit, OrbitType):
            object.__setattr__(self, "orbit", OrbitType(self.orbit))
        if not self.name.isidentifier():
            raise EmbeddingError(f"embedding name {self.name!r} must be an identifier")

    @classmethod
    def parse(cls, text: str) -> Embedding:
        """Parse ``"pos: <1 2> -> point2D"`` (``→`` and ``⟨⟩`` accepted too).

        Examples
        --------
        >>> Embedding.parse("m: ⟨0 1 2⟩ → real")
        Embedding(name='m', orbit=OrbitType((0, 1, 2)), sort='real')
        >>> Embedding.parse("pos <1 2> point2D")
        Traceback (most recent call last):
        ...
        gmaprewrite.errors.EmbeddingError: cannot read embedding 'pos <1 2> point2D': write it as 'name: <o> -> type'
        """
        m = re.fullmatch(r"\s*(\w+)\s*:\s*([<⟨][^>⟩]*[>⟩])\s*(?:->|→)\s*(\w+)\s*", text)
        if not m:
            raise EmbeddingError(
                f"cannot read embedding {clip(text)!r}: write it as 'name: <o> -> type'"
            )
        return cls(m.group(1), OrbitType.parse(m.group(2)), m.group(3))

    def __str__(self) -> str:
        return f"{self.name}: {self.orbit} → {self.sort}"


def _as_embedding(e: Embedding | str) -> Embedding:
    """*e* itself, or the embedding its text describes (:meth:`Embedding.parse`)."""
    if isinstance(e, Embedding):
        return e
    if isinstance(e, str):
        return Embedding.parse(e)
    raise EmbeddingError(
        f"{e!r} is not an embedding; give an Embedding or text like 'pos: <1 2> -> point2D'"
    )
