"""benchmarks/bench_gmap.py's meshio rows measure what they say: meshio cannot read a quad
OFF (its reader takes triangles only: the row used to print "refused (1)", the 1 of its
SystemExit), so its OFF row reads a triangle OFF that our reader reads too."""

from __future__ import annotations

import importlib.util
import math
from pathlib import Path

import pytest

from gmaprewrite.gmap.build import grid_quads
from gmaprewrite.gmap.io import write_off

pytest.importorskip("meshio")

_PATH = Path(__file__).resolve().parents[2] / "benchmarks" / "bench_gmap.py"


def _bench():
    spec = importlib.util.spec_from_file_location("bench_gmap", _PATH)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_meshio_refusal_says_meshio_s_reason(tmp_path):
    bench = _bench()
    p = tmp_path / "q.off"
    write_off(grid_quads(3, 2), p)
    why = bench.meshio_refusal(str(p))
    assert why is not None and "triangular faces" in why  # meshio's own words, not "1"


def test_the_meshio_off_row_reads_a_file_both_readers_read(tmp_path):
    bench = _bench()
    M = grid_quads(3, 2)
    q = tmp_path / "q.off"
    write_off(M, q)
    rows = bench.meshio_off_rows(M, str(tmp_path), str(q), 1, lambda: "0 0 0")
    by = {what: t for what, t, _target, _load in rows}
    same = [w for w in by if w.startswith("meshio.read of the same triangle OFF")]
    assert same and math.isfinite(by[same[0]]) and by[same[0]] > 0
    ours = [w for w in by if w.startswith("read OFF, the grid as triangles")]
    assert ours and math.isfinite(by[ours[0]])
    assert not any("refused (1)" in w for w in by)
    quad = [w for w in by if w.startswith("meshio.read of the quad OFF")]
    assert quad and "triangular faces" in quad[0] and math.isnan(by[quad[0]])
