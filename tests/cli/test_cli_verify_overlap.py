"""``verify`` writes each Lemma 2 witness like a counterexample (issue 15 item 3)."""

from __future__ import annotations

from gmaprewrite.gmap import io as gio


def test_verify_writes_the_overlap_witnesses(run, tmp_path) -> None:
    code, out, _ = run("verify", "paper.rules", "remove_edge", "--max-darts", "10", "--out", "w")
    assert code == 0 and "Lemma 2 (harmless): remove_edge can overlap" in out
    files = sorted(p.name for p in (tmp_path / "w").iterdir())
    assert "remove_edge-overlap-col-c-g.gmap" in files
    assert "remove_edge-overlap-col-c-g.png" in files
    M = gio.read(tmp_path / "w" / "remove_edge-overlap-col-c-g.gmap")
    assert M.n == 2 and len(M) == 8
