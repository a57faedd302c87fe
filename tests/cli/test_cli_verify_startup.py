"""What ``gmaprewrite verify`` loads to prove a rule (issue 15 item 4: start-up is most
of a small rule's wall time): not networkx (isomorphisms), matplotlib (pictures, only
for counterexamples and harmful overlaps) or sympy."""

from __future__ import annotations

import subprocess
import sys


def test_verifying_a_rule_loads_no_heavy_module(tmp_path) -> None:
    code = (
        "import sys, contextlib, io\n"
        "from gmaprewrite.cli import main\n"
        "with contextlib.redirect_stdout(io.StringIO()):\n"
        "    code = main(['verify', 'paper.rules', 'red_face', '--max-darts', '4', '--out', 'w'])\n"
        "print(code, sorted(k for k in ('networkx', 'matplotlib', 'sympy') if k in sys.modules))"
    )
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True, cwd=tmp_path
    )
    assert out.stdout.strip() == "0 []", out.stdout + out.stderr
