"""What ``gmaprewrite verify`` loads to prove a rule (issue 15 item 4: start-up is most
of a small rule's wall time): not networkx (isomorphisms), matplotlib (pictures, only
for counterexamples and harmful overlaps) or sympy."""

from __future__ import annotations

import json
import os
import subprocess
import sys


def test_verifying_a_rule_loads_no_heavy_module(tmp_path) -> None:
    # verify proves each rule in a forked worker (smt.limits.run_each): the modules are
    # looked at where the work happens -- in the worker, when the rule is done (a spy
    # around cli._verify_scheme writes them to a file) -- and in the parent afterwards
    code = (
        "import json, os, sys, contextlib, io\n"
        "import gmaprewrite.cli as cli\n"
        "HEAVY = ('networkx', 'matplotlib', 'sympy')\n"
        "real = cli._verify_scheme\n"
        "def spy(args, scheme):\n"
        "    result = real(args, scheme)\n"
        "    with open('worker.json', 'w') as f:\n"
        "        json.dump({'pid': os.getpid(),\n"
        "                   'heavy': sorted(k for k in HEAVY if k in sys.modules),\n"
        "                   'z3': 'z3' in sys.modules}, f)\n"
        "    return result\n"
        "cli._verify_scheme = spy\n"
        "with contextlib.redirect_stdout(io.StringIO()):\n"
        "    code = cli.main(['verify', 'paper.rules', 'red_face', '--max-darts', '4', '--out', 'w'])\n"
        "print(json.dumps({'code': code, 'pid': os.getpid(),\n"
        "                  'heavy': sorted(k for k in HEAVY if k in sys.modules)}))"
    )
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True, cwd=tmp_path
    )
    parent = json.loads(out.stdout)
    worker = json.loads((tmp_path / "worker.json").read_text())
    assert parent["code"] == 0, out.stdout + out.stderr
    assert worker["z3"]  # the spy saw the real work (Z3 was used there)
    if hasattr(os, "fork"):
        assert worker["pid"] != parent["pid"]  # the work ran in the worker process
    assert worker["heavy"] == [], worker
    assert parent["heavy"] == [], parent


def _verify(args: list[str], cwd) -> int:
    """Run ``gmaprewrite verify ARGS`` in a fresh interpreter: its exit code."""
    code = (
        "import contextlib, io\n"
        "from gmaprewrite.cli import main\n"
        "with contextlib.redirect_stdout(io.StringIO()):\n"
        f"    code = main({['verify', *args]!r})\n"
        "print(code)"
    )
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True, cwd=cwd
    )
    return int(out.stdout.strip())


def test_a_counterexample_without_pictures_writes_the_same_map_and_no_picture(tmp_path) -> None:
    args = ["paper.rules", "remove_edge_inconsistent", "--max-darts", "12"]
    assert _verify([*args, "--out", "bare", "--no-pictures"], tmp_path) == 1
    bare = sorted(p.name for p in (tmp_path / "bare").iterdir())
    assert bare == ["remove_edge_inconsistent-counterexample.gmap"]
    # with pictures (the default) the same run also draws G and H
    assert _verify([*args, "--out", "drawn"], tmp_path) == 1
    drawn = sorted(p.name for p in (tmp_path / "drawn").iterdir())
    assert [n for n in drawn if not n.endswith(".png")] == bare
    assert len(drawn) > len(bare)
    # the map is the same file either way
    assert (tmp_path / "bare" / bare[0]).read_bytes() == (tmp_path / "drawn" / bare[0]).read_bytes()
