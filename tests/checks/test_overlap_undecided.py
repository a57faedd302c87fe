"""Below the front door no Z3 overlap decider is registered unless something imports
:mod:`gmaprewrite.smt` (the checks layer cannot import it): a pair of orbits the witness
search leaves open is then reported ``"undecided"``, and the report says why and what
that means — the conservative answer (issue 15)."""

from __future__ import annotations

import pytest

from gmaprewrite.checks import overlap as ov
from gmaprewrite.checks.report import lemma2_verdict
from gmaprewrite.schemes.library import load_library


@pytest.fixture
def no_decider(monkeypatch):
    monkeypatch.setattr(ov, "OVERLAP_DECIDERS", [])


def test_undecided_without_a_decider_says_so_and_is_counted_as_possible(no_decider) -> None:
    risks = ov.overlap_risks(load_library()["face_stretch"], witnesses=False)
    undecided = [r for r in risks if r.status == "undecided"]
    assert undecided and all(ov.NO_DECIDER in r.reason for r in undecided)
    assert all("counted as possible: each match is checked" in r.message() for r in undecided)
    v = lemma2_verdict(risks, "pos")
    assert v.status == "warn"  # never "pass": an open pair is not assumed apart
    assert "undecided without a decider" in v.note and "gr.check registers" in v.note
    assert "a harmful one refused" in v.note


def test_a_decider_that_cannot_tell_is_named_as_such(monkeypatch) -> None:
    monkeypatch.setattr(ov, "OVERLAP_DECIDERS", [lambda *a: None])
    risks = ov.overlap_risks(load_library()["face_stretch"], witnesses=False)
    undecided = [r for r in risks if r.status == "undecided"]
    assert undecided and all("the registered deciders cannot tell" in r.reason for r in undecided)
    v = lemma2_verdict(risks, "pos")
    assert "without a decider" not in v.note and "counted as possible overlaps" in v.note
