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


class _Terminal:
    """A standard error that says it is a terminal (and keeps what is written)."""

    def __init__(self) -> None:
        import io

        self.buf = io.StringIO()

    def isatty(self) -> bool:
        return True

    def write(self, text: str) -> int:
        return self.buf.write(text)

    def flush(self) -> None:
        pass


_TWO_RULES = """\
dimension 2
embedding col: <0 1> -> color

rule red_face
  embedding col: <0 1> -> color
  L:
    a [col = a.col]
  R:
    a [col = red]
end

rule propagate_color
  embedding col: <0 1> -> color
  L:
    a [col = a.col]
  R:
    a [col = a.α2.col]
end
"""


def test_verify_of_several_rules_shows_a_bar_on_a_terminal_only(tmp_path, monkeypatch, capsys):
    import sys

    from gmaprewrite.cli import main

    monkeypatch.chdir(tmp_path)
    (tmp_path / "two.rules").write_text(_TWO_RULES, encoding="utf-8")
    argv = ["verify", "two.rules", "--max-darts", "4", "--out", "cex"]
    assert main(argv) == 0
    out, err = capsys.readouterr()
    assert "red_face: Proved" in out and "propagate_color: Proved" in out
    assert "verify" not in err and "2/2" not in err  # not a terminal: no bar
    term = _Terminal()
    monkeypatch.setattr(sys, "stderr", term)
    assert main(argv) == 0
    out2 = capsys.readouterr().out
    shown = term.buf.getvalue()
    assert "verify" in shown and "2/2" in shown and "<" in shown  # count and ETA
    assert "red_face: Proved" in out2 and "propagate_color: Proved" in out2  # not in the bar
    assert "Proved" not in shown


def test_text_written_through_the_bar_comes_out_whole_and_in_order():
    import io

    from gmaprewrite.smt.progress import each_with_progress, progress_printer

    term, out = io.StringIO(), io.StringIO()
    with progress_printer("rules", stream=term, enabled=True) as bar:
        for x in each_with_progress(["a", "b"], bar):
            bar.write(f"{x} done\n", out)
    assert out.getvalue() == "a done\nb done\n"
    assert "2/2" in term.getvalue() and (bar.done, bar.total) == (2, 2)
