"""The census at small bounds: the solver's verdicts against an independent brute force,
the reductions (counted never-applicable rules, 0↔2 mirrors, K variants) against the
unreduced run, and the store-backed command line."""

from __future__ import annotations

import json
from collections import Counter

import pytest

from gmaprewrite.smt.campaign import Checkpoint, run_campaign

from . import census as c


def _rules(fams):
    for k, a, b in fams:
        for L, stab in c.l_orbits(k, a):
            for R in c._r_canonical(k, b, stab):
                yield c.encode(k, a, b, L, R)


def test_counts_of_the_enumeration():
    assert [sum(1 for _ in _rules([f])) for f in c.families(1)] == [1, 8, 8, 64, 64]
    # one rule per isomorphism class: the classes of every labelled (L, R), counted apart
    for k, a, b in [(2, 0, 0), (1, 1, 1), (0, 2, 1)]:
        classes = {
            c.canonical(k, a, b, L, R) for L in c.structures(k + a) for R in c.structures(k + b)
        }
        listed = [c.decode(code)[3:] for code in _rules([(k, a, b)])]
        assert len(listed) == len(set(listed)) == len(classes)
        assert set(listed) == classes


def test_solver_verdicts_equal_an_independent_brute_force():
    verdicts = Counter()
    sample = [*_rules(c.families(1)), *list(_rules([(2, 0, 0), (1, 1, 0)]))[::40]]
    for code in sample:
        accepted, _clauses, verdict, _m = c.check_rule(code, 4, 30.0)
        brute = c.brute_force_consistent(code, 4)
        assert (verdict == "proved") == brute, code
        assert brute or not accepted, f"Thm 1 accepts the inconsistent {code}"
        verdicts[verdict, accepted] += 1
    # every kind occurs: the comparison can fail
    assert verdicts["counterexample", False] and verdicts["proved", True]
    assert verdicts["proved", False]


def _per_family(fams, **kw):
    jobs = c.census_jobs(2, 4, fams=fams, **kw)
    rows = run_campaign(jobs, scheduler="serial")
    return {
        f: (
            dict(acc["counts"]),
            sum(acc["counted"].values()) + sum(map(len, acc["stricter"].values())),
        )
        for f, acc in c.census_rows(rows).items()
    }


def test_the_reductions_change_no_count():
    fams = [(0, 1, 1), (1, 1, 0), (0, 2, 0)]
    assert _per_family(fams) == _per_family(fams, shortcut=False, mirror=False, reduce=False)


def _differing(rows) -> set[str]:
    """Every rule the conditions reject although it is consistent, the counted ones
    expanded: every R breaking the adjacent-arcs clause of each witness's L."""
    out: set[str] = set()
    for acc in c.census_rows(rows).values():
        for codes in acc["stricter"].values():
            out.update(codes)
        for why, codes in acc["witnesses"].items():
            assert why in c.NO_DERIVATION.values()
            for code in codes:
                k, a, b, L, _R = c.decode(code)
                stab = dict(c.l_orbits(k, a))[L]
                out.update(
                    c.encode(k, a, b, L, R)
                    for R in c._r_canonical(k, b, stab)
                    if not c.adjacent_arcs_hold(k, b, L, R)
                )
    return out


def test_the_reduced_census_lists_the_same_differing_rules_as_the_full_run(monkeypatch):
    import gmaprewrite.smt as smt

    calls = Counter()
    solve = smt.find_counterexample

    def counted(*args, **kwargs):
        calls[run] += 1
        return solve(*args, **kwargs)

    monkeypatch.setattr(smt, "find_counterexample", counted)  # census jobs look it up at run time
    fams = [(1, 2, 0), (0, 2, 1)]
    run = "full"
    full = run_campaign(
        c.census_jobs(2, 4, fams=fams, mirror=False, reduce=False), scheduler="serial"
    )
    run = "reduced"
    reduced = run_campaign(c.census_jobs(2, 4, fams=fams, mirror=False), scheduler="serial")
    assert _differing(reduced) == _differing(full) != set()
    counted = Counter()
    for acc in c.census_rows(reduced).values():
        counted.update(acc["counted"])
    assert counted[c.NO_DERIVATION["bounded"]] > 0  # the reduction did count rules
    # and it ran the solver on fewer rules: counted calls, not job times (a load burst
    # during one run flipped the wall-clock comparison of these millisecond jobs)
    assert 0 < calls["reduced"] < calls["full"], calls


def test_mirrors_have_the_same_verdicts_and_k_variants_the_same_checker_verdict():
    for code in list(_rules([(2, 0, 0), (1, 1, 1)]))[::97]:
        m = c.mirror_code(code)
        assert c.check_rule(code, 6, 30.0)[::2] == c.check_rule(m, 6, 30.0)[::2], code
        assert c.k_variants_agree(code), code
    assert c.mirror_code(c.mirror_code("2,0,0|1,0;-1,1;-1,1|0,1;-1,1;-1,1")) == (
        "2,0,0|1,0;-1,1;-1,1|0,1;-1,1;-1,1"
    )


def test_the_command_line_resumes_from_its_store_and_writes_table_and_plot(tmp_path, capsys):
    db, md, png = tmp_path / "c.sqlite", tmp_path / "census.md", tmp_path / "census.png"
    args = ["--max-nodes", "1", "--max-darts", "6", "--scheduler", "serial", "--store", str(db)]
    assert c.main([*args, "--table", str(md), "--plot", str(png)]) == 0
    out = capsys.readouterr().out
    assert "| **all** | | **145** |" in out and "jobs done" in out
    assert (
        png.stat().st_size > 1000
        and "Accepted by the conditions but inconsistent: none" in md.read_text()
    )
    from gmaprewrite.smt.store import ResultStore

    with ResultStore(db) as st:
        n = len(st.rows())
        assert c.main([*args, "--report-only"]) == 0
        assert c.main(args) == 0  # nothing left to run
        assert len(st.rows()) == n and st.runs()[-1][3] == n


def test_dimension_3_enumerates_checks_and_reduces_the_same_way():
    fams = c.families(1)
    rules = [
        c.encode(k, a, b, L, R)
        for k, a, b in fams
        for L, stab in c.l_orbits(k, a, 3)
        for R in c._r_canonical(k, b, stab, 3)
    ]
    assert len(rules) == 1 + 16 + 16 + 256 + 256 and all(c.code_dimension(x) == 3 for x in rules)
    assert c.decode(rules[-1])[3:] and c.rule_of(rules[-1]).L.nodes
    for code in rules[::23]:
        _ok, _cl, verdict, _m = c.check_rule(code, 4, 30.0)
        assert (verdict == "proved") == c.brute_force_consistent(code, 4), code
    reduced = run_campaign(c.census_jobs(1, 4, dim=3), scheduler="serial")
    full = run_campaign(
        c.census_jobs(1, 4, dim=3, shortcut=False, mirror=False, reduce=False), scheduler="serial"
    )
    per_r, per_f = c.census_rows(reduced), c.census_rows(full)
    assert {f: dict(a["counts"]) for f, a in per_r.items()} == {
        f: dict(a["counts"]) for f, a in per_f.items()
    }
    assert sum(a["counts"]["rules"] for a in per_r.values()) == len(rules)
    assert all(a["counts"]["unknown"] == 0 and not a["unsound"] for a in per_r.values())


def test_the_page_keeps_a_dimension_3_section_and_the_cross_check(tmp_path, capsys):
    md = tmp_path / "census.md"
    old, new, new3 = tmp_path / "old.sqlite", tmp_path / "c.sqlite", tmp_path / "c3.sqlite"
    run_campaign(c.census_jobs(1, 4, reduce=False), scheduler="serial", store=old)
    args = ["--max-nodes", "1", "--max-darts", "4", "--scheduler", "serial"]
    assert c.main([*args, "--store", str(new), "--against-unreduced", str(old)]) == 0
    assert "the same counts and the same differing rules" in capsys.readouterr().out
    assert c.main([*args, "--store", str(new), "--report-only", "--table", str(md)]) == 0
    assert c.main([*args, "--dim", "3", "--store", str(new3), "--table", str(md)]) == 0
    text = md.read_text()
    assert text.startswith("# The census") and "Cross-check" in text
    assert "## Dimension 3" in text and "**Covered**: 5 of 5 families completely" in text
    assert (tmp_path / "census-differences-dim3.txt").exists()
    assert c.main([*args, "--store", str(new), "--report-only", "--table", str(md)]) == 0
    again = md.read_text()
    assert again.count("## Dimension 3") == 1 and again == text  # the section kept


def test_a_compact_copy_keeps_every_row_and_resumes(tmp_path):
    from gmaprewrite.smt.store import ResultStore

    db, small = tmp_path / "c.sqlite", tmp_path / "small.sqlite"
    jobs = c.census_jobs(1, 4)
    rows = run_campaign(jobs, scheduler="serial", store=db)
    c.compact_copy(str(db), str(small))
    with ResultStore(db) as a, ResultStore(small) as b:
        ra, rb = {r.key: r for r in a.rows()}, {r.key: r for r in b.rows()}
        assert ra.keys() == rb.keys() and len(rb) == len(jobs)
        assert all((ra[k].verdict, ra[k].payload) == (rb[k].verdict, rb[k].payload) for k in ra)
        assert b.attempts() == []  # every job finished at its first start
    again = run_campaign(jobs, scheduler="serial", store=small)  # nothing left to run
    assert [r.outcome() for r in again] == [r.outcome() for r in rows]
    with ResultStore(small) as b:
        assert b.runs()[-1][3] == len(jobs)


def _states(k, a, b, index, **kw):
    """The unbroken job and every state it offers to its checkpoint (one before each R)."""
    saved = []
    cp = Checkpoint(None, lambda state, _s: saved.append(json.loads(json.dumps(state))), every=0.0)
    return c.check_family_l(k, a, b, index, checkpoint=cp, **kw), saved


def test_a_census_job_resumed_from_any_checkpoint_equals_the_unbroken_job():
    # resume granularity: a killed job continues from its last state, with the same result
    resumed = probes = 0
    jobs = [(1, 1, 0, i) for i, (L, _st) in enumerate(c.l_orbits(1, 1)) if c.applicable_l(1, 1, L)]
    for k, a, b, index in [*jobs[:6], (0, 1, 1, 7)]:
        for reduce in (False, True):
            kw = {"max_darts": 4, "timeout": 30.0, "reduce": reduce}
            whole, states = _states(k, a, b, index, **kw)
            assert whole == c.check_family_l(k, a, b, index, **kw)  # a checkpoint changes nothing
            assert [s["next"] for s in states] == list(range(len(states)))
            for state in states[1:]:
                again = c.check_family_l(k, a, b, index, checkpoint=Checkpoint(state), **kw)
                assert again == whole, (k, a, b, index, reduce, state["next"])
                resumed += 1
                probes += state["probe"] is not None
    assert resumed > 50 and probes > 5  # the comparison ran, also with the reduction's probe


def test_the_report_reads_a_census_kept_in_several_stores(tmp_path, capsys):
    # a census whose later families went to a store of their own (each file < 1 MB)
    args = ["--max-nodes", "1", "--max-darts", "4", "--scheduler", "serial"]
    one, two, both = tmp_path / "a.sqlite", tmp_path / "b.sqlite", tmp_path / "ab.sqlite"
    assert c.main([*args, "--families", "0,0,0;0,0,1;0,1,0", "--store", str(one)]) == 0
    assert c.main([*args, "--families", "0,1,1;1,0,0", "--store", str(two)]) == 0
    assert c.main([*args, "--store", str(both)]) == 0  # the whole census in one store
    capsys.readouterr()
    split = [*args, "--store", str(one), "--extra-store", str(two), "--report-only"]
    assert c.main(split) == 0
    merged = capsys.readouterr().out
    assert c.main([*args, "--store", str(both), "--report-only"]) == 0
    whole = capsys.readouterr().out
    table = [x for x in merged.splitlines() if x.startswith("|")]
    assert table == [x for x in whole.splitlines() if x.startswith("|")] and len(table) > 5
    assert "20/20 jobs done" in merged
    assert c.main([*args, "--store", str(one), "--report-only"]) == 1  # one part: jobs missing
    with pytest.raises(SystemExit):
        c.main([*args, "--store", str(one), "--extra-store", str(two)])  # a run writes one
    assert c.store_names(3)[0] == c.store_name(3)
