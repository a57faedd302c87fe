"""The campaign picture: verdicts × bound and seconds × bound per rule, from the rows
or from a results store (``--report-only --plot``), every text legible."""

from __future__ import annotations

import pytest

from gmaprewrite.draw.legible import text_violations
from gmaprewrite.smt.campaign import Row, main
from gmaprewrite.smt.report import VERDICT_LETTERS, grid, plot_campaign
from gmaprewrite.smt.store import ResultStore


def _rows() -> list[Row]:
    rows = [Row("lib:red_face", "topology", n, "proved", 0.004 * n) for n in (4, 8, 12)]
    rows += [Row("neg:15a", "topology", n, "counterexample", 0.3) for n in (4, 8)]
    rows.append(Row("lib:flip_flap", "embedding", 12, "unknown", 60.0))
    return rows


def test_each_job_is_one_cell_with_its_verdict_and_seconds():
    rows = _rows()
    (labels, bounds), cells = grid(rows)
    assert labels == ["red_face topology", "15a topology", "flip_flap embedding"]
    assert bounds == [4, 8, 12] and len(cells) == len(rows)
    fig = plot_campaign(rows)
    verdict_ax, time_ax = fig.axes[:2]
    letters = sorted(t.get_text() for t in verdict_ax.texts)
    assert letters == sorted(VERDICT_LETTERS[r.verdict][0] for r in rows)
    assert sorted(t.get_text() for t in time_ax.texts) == sorted(f"{r.seconds:.2g}" for r in rows)
    assert text_violations(fig) == []


def test_the_command_line_plots_a_store_without_running_anything(tmp_path, capsys):
    db, png = tmp_path / "c.sqlite", tmp_path / "c.png"
    args = ["--rules", "red_face", "--checks", "topology", "--bounds", "4", "6"]
    args += ["--scheduler", "serial", "--store", str(db)]
    assert main(args) == 0
    with ResultStore(db) as st:
        n = len(st.rows())
    assert n == 2
    assert main([*args, "--report-only", "--plot", str(png)]) == 0
    out = capsys.readouterr().out
    assert out.count("red_face") >= 4 and png.stat().st_size > 2000
    with ResultStore(db) as st:
        assert len(st.runs()) == 1  # the report ran nothing


def test_the_report_reads_a_compressed_store_and_refuses_a_missing_one(tmp_path, capsys):
    import lzma

    db = tmp_path / "c.sqlite"
    args = ["--rules", "red_face", "--checks", "topology", "--bounds", "4", "6"]
    assert main([*args, "--scheduler", "serial", "--store", str(db)]) == 0
    plain = capsys.readouterr().out
    xz = tmp_path / "c.sqlite.xz"
    xz.write_bytes(lzma.compress(db.read_bytes()))
    assert main([*args, "--store", str(xz), "--report-only"]) == 0
    assert capsys.readouterr().out == plain  # the same rows, the same table
    for bad in (["--store", str(tmp_path / "none.sqlite"), "--report-only"], ["--store", str(xz)]):
        with pytest.raises(SystemExit) as info:
            main([*args, *bad])
        assert info.value.code == 2
    err = capsys.readouterr().err
    assert "no such file" in err and "run on the plain store" in err
