"""Progress on the command line: a bar with ETA on a terminal, nothing otherwise.

The library reports progress through a callable (one line per finished job or step);
:func:`progress_printer` is the callable the command lines pass: on a terminal a
``tqdm`` bar (done / total, rate, ETA, the last line as its postfix), when standard
error is not a terminal (a log, CI, a pipe) it prints nothing.  A line that is a
:class:`~gmaprewrite.smt.campaign.Tick` carries ``done`` and ``total``; a plain line
starting ``[i/n]`` (the proofs modules) is read the same way.

Output of the run itself goes through :meth:`ProgressBar.write` (so that the bar
is redrawn below it); :func:`each_with_progress` wraps a loop over *n* items (what
``gmaprewrite verify`` does for the rules of a file).

Examples
--------
>>> import io
>>> with progress_printer("jobs", stream=io.StringIO()) as bar:  # not a terminal
...     bar("[1/2] first")
...     bar("[2/2] second")
>>> bar.done, bar.total
(2, 2)
>>> with progress_printer("rules", stream=io.StringIO()) as bar:
...     [x * x for x in each_with_progress([1, 2, 3], bar, name=str)]
[1, 4, 9]
>>> bar.done, bar.total
(3, 3)
"""

from __future__ import annotations

import re
import sys
from collections.abc import Callable, Iterable, Iterator, Sequence
from contextlib import contextmanager
from typing import Any, TextIO

__all__ = ["ProgressBar", "each_with_progress", "progress_printer"]

_COUNT = re.compile(r"^\[(\d+)/(\d+)")


class ProgressBar:
    """The callable: ``bar(line)``; keeps ``done`` and ``total`` even when quiet."""

    def __init__(self, desc: str, stream: TextIO, enabled: bool) -> None:
        self.desc = desc
        self.stream = stream
        self.enabled = enabled
        self.done = 0
        self.total: int | None = None
        self._bar: Any = None

    def __call__(self, line: str) -> None:
        done = getattr(line, "done", None)
        total = getattr(line, "total", None)
        if done is None:
            m = _COUNT.match(line)
            if m:
                done, total = int(m.group(1)), int(m.group(2))
        if done is not None:
            self.done = done
        if total is not None:
            self.total = total
        if not self.enabled:
            return
        if self._bar is None:
            try:
                from tqdm import tqdm
            except ImportError:  # no tqdm: one line per step on the terminal
                print(line, file=self.stream, flush=True)
                return
            self._bar = tqdm(total=self.total, desc=self.desc, file=self.stream, leave=True)
        if self.total is not None and self._bar.total != self.total:
            self._bar.total = self.total
        if done is not None:
            self._bar.n = done
        text = str(line)
        self._bar.set_postfix_str(text[text.find("]") + 1 :].strip()[:60], refresh=False)
        self._bar.refresh()

    def write(self, text: str, file: TextIO | None = None) -> None:
        """Write *text* to *file* (default standard output) without breaking the bar:
        the bar is cleared, the text written, the bar drawn again below it."""
        out = file if file is not None else sys.stdout
        if self._bar is not None:
            self._bar.clear()
        out.write(text)
        out.flush()
        if self._bar is not None:
            self._bar.refresh()

    def close(self) -> None:
        if self._bar is not None:
            self._bar.close()
            self._bar = None


@contextmanager
def progress_printer(
    desc: str, *, stream: TextIO | None = None, enabled: bool | None = None
) -> Iterator[ProgressBar]:
    """A :class:`ProgressBar` on *stream* (default standard error), shown only when
    it is a terminal (or *enabled* says so)."""
    out = stream if stream is not None else sys.stderr
    on = enabled if enabled is not None else bool(getattr(out, "isatty", lambda: False)())
    bar = ProgressBar(desc, out, on)
    try:
        yield bar
    finally:
        bar.close()


def each_with_progress(
    items: Sequence[Any] | Iterable[Any],
    bar: Callable[[str], None] | None,
    *,
    name: Callable[[Any], str] = str,
    total: int | None = None,
) -> Iterator[Any]:
    """Yield the items, telling *bar* ``[i/n] name`` as each one *finishes* (the bar
    counts finished items: its rate and ETA are over whole items); *bar* ``None``
    reports nothing."""
    n = total if total is not None else (len(items) if isinstance(items, Sequence) else None)
    for i, x in enumerate(items, 1):
        yield x
        if bar is not None:
            bar(f"[{i}/{n if n is not None else '?'}] {name(x)}")
