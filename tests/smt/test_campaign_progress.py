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


def test_the_progress_bar_shows_count_and_eta_on_a_terminal_and_nothing_elsewhere():
    import io

    from gmaprewrite.smt.campaign import Row, Tick
    from gmaprewrite.smt.progress import progress_printer

    row = Row("lib:red_face", "topology", 4, "proved", 0.1)
    term = io.StringIO()
    with progress_printer("campaign", stream=term, enabled=True) as bar:
        bar(Tick("[1/2] red_face: proved", 1, 2, row))
        bar(Tick("[2/2] red_face: proved", 2, 2, row))
    shown = term.getvalue()
    assert "campaign" in shown and "2/2" in shown and "red_face: proved" in shown
    assert "<" in shown  # tqdm's elapsed<remaining: the ETA
    log = io.StringIO()  # not a terminal: quiet, still counting
    with progress_printer("campaign", stream=log) as bar:
        bar("[3/7] lemma step")
    assert log.getvalue() == "" and (bar.done, bar.total) == (3, 7)
