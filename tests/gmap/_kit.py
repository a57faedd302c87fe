"""Helpers shared by the store tests (private)."""

from __future__ import annotations

from typing import Any


def unseen_value(sort: str) -> Any:
    """A value of *sort* that no generated map carries (of the sort: the store refuses
    values of another sort, e.g. a string as a point)."""
    from gmaprewrite.data.paper import Color, Point, Vector

    odd = (12345.5, -6789.25, 0.125)
    return {
        "point2D": Point(*odd[:2]),
        "point3D": Point(*odd),
        "vector2D": Vector(*odd[:2]),
        "vector3D": Vector(*odd),
        "color": Color(0.123, 0.456, 0.789),
        "real": odd[0],
    }.get(sort, "odd one out")
