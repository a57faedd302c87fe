"""``verify`` writes the witness of a harmful Lemma 2 overlap like a counterexample,
and only counts the harmless ones (issue 15 item 3)."""

from __future__ import annotations

from gmaprewrite.gmap import io as gio


def test_verify_writes_the_witness_of_a_harmful_overlap(run, tmp_path) -> None:
    _code, out, _ = run("verify", "paper.rules", "face_stretch", "--max-darts", "8", "--out", "w")
    assert "Lemma 2 pos: 4 of 6 pair(s) of orbits can overlap harmfully" in out
    files = sorted(p.name for p in (tmp_path / "w").iterdir())
    gm = [f for f in files if f.startswith("face_stretch-overlap-pos-") and f.endswith(".gmap")]
    assert len(gm) == 1 and gm[0].replace(".gmap", ".png") in files
    M = gio.read(tmp_path / "w" / gm[0])
    assert M.n == 2 and len(M) == 4


def test_harmless_overlaps_are_counted_without_files(run, tmp_path) -> None:
    code, out, _ = run("verify", "paper.rules", "remove_edge", "--max-darts", "8", "--out", "w")
    assert code == 0 and "Lemma 2 col: 1 pair(s) of orbits can overlap, all harmless" in out
    assert not any("overlap" in p.name for p in (tmp_path / "w").glob("*"))
