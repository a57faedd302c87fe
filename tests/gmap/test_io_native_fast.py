"""The fast paths of the ``.gmap`` reader (plain dart lines read as words, plain value
lines parsed once per distinct text and written once per distinct value) against its
literal path (every line tokenised with columns): on valid files and on every mutation
of the fuzz harness, the same map (same darts, names, values and storage) or the same
error, message and location included."""

from __future__ import annotations

import io

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from gmaprewrite.data.paper import Color
from gmaprewrite.errors import GmapRewriteError
from gmaprewrite.gmap.build import grid_quads, polygon
from gmaprewrite.gmap.io import write_gmap
from gmaprewrite.gmap.io.native import _read_gmap

from ..fuzz.harness import MUTATORS, mutate, seeds


def _text(M) -> str:
    buf = io.StringIO()
    write_gmap(M, buf)
    return buf.getvalue()


EXTRA = [
    _text(grid_quads(2, 2, col=Color(0.25, 0.5, 1.0))),  # one colour on many lines
    # named, a quoted name, a comment, a dart given two values (the last one counts),
    # a value line with a dart twice, a dart named "-" (quoted) and '-' as no arc
    'gmap 1\nembedding v: <> -> real\ndarts 3 named\na b a\nb a b  # comment\n'
    '"-" - "-"\nvalues v\na : 1\nb a : 2\n"-" "-" : 3\nb : 4\nend\n',
    "gmap 0\nembedding v: <0> -> real\ndarts 2\n0 1\n1 0\nvalues v\n0 1 : Fraction(1, 2)\nend\n",
    _text(polygon(4)),
    # plain lines only: a partial map ('-': no arc), a dart given 1, 2 then 1 again (the
    # last line counts), reals that start exact and turn to floats
    "gmap 1\nembedding v: <> -> real\ndarts 4\n0 1 -\n1 0 -\n2 - 3\n3 - 2\nvalues v\n"
    "0 : 1\n0 : 2\n1 2 : 3\n0 : 1\n3 : 0.5\n2 : 3\nend\n",
]


def _outcome(data: bytes, fast: bool, check: bool):
    try:
        M = _read_gmap(io.StringIO(data.decode("utf-8", "replace")), check=check, fast=fast)
    except GmapRewriteError as exc:
        return ("error", type(exc).__name__, str(exc))
    labels = {e.name: [repr(M.label(d, e.name)) for d in range(len(M))] for e in M.embeddings}
    names = [M.name(d) for d in range(len(M))] if M.named else None
    return ("map", M.n, M.alphas().tolist(), names, labels, M.storage())


def _all_seeds() -> list[bytes]:
    return [data for _name, data in seeds()[".gmap"]] + [t.encode() for t in EXTRA]


@pytest.mark.parametrize("k", range(len(EXTRA) + 2))
def test_valid_files_read_the_same(k):
    data = _all_seeds()[k]
    for check in (False, True):
        fast = _outcome(data, True, check)
        assert fast[0] == "map" or check, fast  # the partial one is refused by check
        assert fast == _outcome(data, False, check)


@settings(max_examples=300, deadline=None, derandomize=True, database=None)
@given(
    k=st.integers(0, len(EXTRA) + 1),
    ops=st.lists(
        st.tuples(st.sampled_from(sorted(MUTATORS)), st.integers(0, 2**32 - 1)),
        min_size=1,
        max_size=3,
    ),
    check=st.booleans(),
)
def test_mutated_files_read_the_same_or_fail_the_same(k, ops, check):
    data = mutate(_all_seeds()[k], ops)
    if len(data) > 200_000:  # a long-line mutation: the same either way, and slow twice
        data = data[:200_000]
    assert _outcome(data, True, check) == _outcome(data, False, check)
