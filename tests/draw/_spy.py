"""Measure every picture gmaprewrite.draw writes (the legibility tests of the tour and docs)."""

from __future__ import annotations

import contextlib
from pathlib import Path


@contextlib.contextmanager
def spy_on_pictures(found: dict):
    """While active, every picture written through gmaprewrite.draw is measured:
    ``found[file name] = text_violations(figure)`` (measured as it is written)."""
    import gmaprewrite.draw._common as common
    import gmaprewrite.draw.display as display
    from gmaprewrite.draw import text_violations

    original = common.save_figure

    def save_figure(fig, dest, fmt=None, dpi=100):
        original(fig, dest, fmt, dpi)
        found[Path(str(getattr(dest, "name", dest))).name] = text_violations(fig)

    common.save_figure = display.save_figure = save_figure
    try:
        yield found
    finally:
        common.save_figure = display.save_figure = original
