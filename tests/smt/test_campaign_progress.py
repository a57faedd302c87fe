"""The campaign reports progress through a callable only; the library prints nothing."""

from __future__ import annotations

from gmaprewrite.smt import Job, run_campaign


def test_campaign_progress_goes_to_the_callable_not_to_the_terminal(capsys):
    lines: list[str] = []
    rows = run_campaign([Job("lib:red_face", "topology", 4)], processes=1, progress=lines.append)
    assert rows[0].verdict == "proved"
    assert len(lines) == 1 and "red_face" in lines[0] and "proved" in lines[0]
    run_campaign([Job("lib:red_face", "topology", 4)], processes=1)
    out, err = capsys.readouterr()
    assert out == "" and err == ""
