"""``gr.check`` asks Lemma 2's Z3 decider by default (issue 15): in a fresh process it
registers a stand-in that imports :mod:`gmaprewrite.smt` only when a pair of orbits
needs it, and the risks it reports are those of a process that imported the SMT layer."""

from __future__ import annotations

import json
import subprocess
import sys

PROBE = """
import json, sys
{prelude}
import gmaprewrite as gr
from gmaprewrite.checks import OVERLAP_DECIDERS, overlap_risks
from gmaprewrite.schemes.library import load_library

paper = gr.check(gr.load_rules("paper")).to_dict()
after_check = ("z3" in sys.modules, len(OVERLAP_DECIDERS))
risks = overlap_risks(load_library()["face_stretch"], witnesses=False)  # pairs need a decider
print(json.dumps({{
    "after_check": after_check,
    "z3_after_risks": "z3" in sys.modules,
    "paper": paper,
    "risks": [[r.status, r.embedding.name, list(r.nodes), r.reason] for r in risks],
}}))
"""


def _probe(prelude: str) -> dict:
    out = subprocess.run(
        [sys.executable, "-c", PROBE.format(prelude=prelude)],
        capture_output=True,
        text=True,
        check=True,
        timeout=300,
    )
    return json.loads(out.stdout)


def test_gr_check_registers_a_lazy_z3_decider_with_the_smt_results():
    fresh = _probe("")
    assert fresh["after_check"] == [False, 1]  # registered, Z3 not started: no pair needed it
    assert fresh["z3_after_risks"] is True  # ... until a pair of orbits needed it
    with_smt = _probe("import gmaprewrite.smt")
    assert with_smt["after_check"] == [True, 2]  # the SMT layer's own decider, then ours
    assert fresh["risks"] and {r[0] for r in fresh["risks"]} == {"possible"}
    assert fresh["risks"] == with_smt["risks"] and fresh["paper"] == with_smt["paper"]
