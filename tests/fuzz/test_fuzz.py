"""Fuzzing the file formats through the command line (issue 19, "a fuzz suite").

Per format, Hypothesis mutates the valid seed files of :mod:`tests.fuzz.harness` (one to
three mutations: byte flips, truncation, duplicated / deleted / swapped lines, huge
numbers, Unicode digits, deep nesting, non-finite values, binary garbage, long lines)
and runs ``info`` (objects) or ``check`` (rule files) on the result, asserting the
properties of the issue: never exit 3, never a hang (> 10 s of CPU time), never an ill-typed value
accepted silently.  Bounded for CI: :data:`EXAMPLES` cases per format under the
derandomised ``ci`` profile (about 30 s in all on two loaded cores); the longer campaign
is ``benchmarks/fuzz.py``, whose crashers are kept in ``tests/fuzz/regressions`` and
replayed here.
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from .harness import COMMANDS, MUTATORS, from_recipe, mutate, parse_recipe, run_case, seeds

REGRESSIONS = Path(__file__).parent / "regressions"

#: cases per format in CI (the ci profile's derandomised examples)
EXAMPLES = {".gmap": 80, ".jba": 80, ".off": 50, ".obj": 50, ".rules": 60, ".orules": 50}

_ops = st.lists(
    st.tuples(st.sampled_from(sorted(MUTATORS)), st.integers(0, 2**32 - 1)),
    min_size=1,
    max_size=3,
)


@pytest.mark.parametrize("ext", sorted(COMMANDS))
def test_mutated_files_are_refused_or_read_never_crash(ext, tmp_path):
    items = seeds()[ext]

    @settings(
        max_examples=EXAMPLES[ext],
        derandomize=True,
        deadline=None,
        database=None,
        suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow],
    )
    @given(k=st.integers(0, len(items) - 1), ops=_ops)
    def case(k, ops):
        name, data = items[k]
        out = run_case(ext, mutate(data, ops), tmp_path)
        assert out.bad is None, f"{name} mutated by {ops}: {out.bad}"

    case()


@pytest.mark.parametrize("ext", sorted(COMMANDS))
def test_seed_files_are_accepted(ext, tmp_path):
    """The seeds are valid (so the mutations start from files the tool reads)."""
    for name, data in seeds()[ext]:
        out = run_case(ext, data, tmp_path)
        assert out.code in (0, 1) and out.bad is None, (name, out)


def _regression_files() -> list[Path]:
    if not REGRESSIONS.is_dir():
        return []
    return sorted(p for p in REGRESSIONS.iterdir() if p.suffix in COMMANDS)


def recorded_command(path: Path) -> str | None:
    """The command a crasher was found with (``command X`` on the first line of its
    ``.txt``, as ``benchmarks/fuzz.py`` writes it; ``read`` = the format's default)."""
    for txt in (path.with_name(path.name + ".txt"), path.with_suffix(".txt")):
        if txt.is_file():
            m = re.search(r"command (\w+)\s*$", txt.read_text(encoding="utf-8").split("\n")[0])
            if m and m.group(1) != "read":
                return m.group(1)
    return None


@pytest.mark.parametrize("path", _regression_files(), ids=lambda p: p.name)
def test_kept_crashers_stay_fixed(path, tmp_path):
    """Every crasher a campaign found (``benchmarks/fuzz.py``) is replayed, with the
    format's read command and with the command it was found with."""
    for command in dict.fromkeys([None, recorded_command(path)]):
        out = run_case(path.suffix, path.read_bytes(), tmp_path, command=command)
        assert out.bad is None, f"{path.name} ({command or 'read'}): {out.bad}"


def _recipes_only() -> list[Path]:
    """The ``.txt`` of crashers too large to keep: no case file beside them."""
    if not REGRESSIONS.is_dir():
        return []
    cases = {p.name for p in REGRESSIONS.iterdir() if p.suffix in COMMANDS}
    stems = [p.name[: -len(".txt")] for p in REGRESSIONS.glob("*.txt")]
    return sorted(
        REGRESSIONS / f"{stem}.txt"
        for stem in stems
        if stem not in cases and not any(stem + ext in cases for ext in COMMANDS)
    )


@pytest.mark.parametrize("path", _recipes_only(), ids=lambda p: p.name)
def test_recipes_of_huge_crashers_can_be_replayed(path):
    """A crasher above 50 kB is kept as its recipe (``benchmarks/fuzz.py --replay``
    makes it again: too large for CI; its shape has a small test of its own)."""
    ext, name, ops, command = parse_recipe(path.read_text(encoding="utf-8").split("\n")[0])
    assert name in dict(seeds()[ext]) and ops and command in ("read", "apply", "draw")


def test_the_draw_crasher_is_replayed_with_draw():
    assert recorded_command(REGRESSIONS / "fuzz-draw-inf.gmap") == "draw"


def test_off_long_header_line_is_refused_not_hung(tmp_path):
    """Found by benchmarks/fuzz.py: a 1 MB OFF count line took ~10 s to refuse with the
    old OFF reader (frontdoor's vectorised reader of a31b3d4 refuses it quickly)."""
    out = run_case(".off", b"OFF\n" + b"4 64 " * 200_000 + b"\n", tmp_path)
    assert out.code == 2 and out.bad is None, out


@pytest.mark.parametrize("name", ["fuzz-slow-gmap-vt.txt", "fuzz-slow-gmap-vt2.txt"])
def test_a_gmap_error_is_found_where_it_is_not_after_tokenising_everything(name, tmp_path):
    """Found with the line_endings mutator: 1.6–2.4 MB of lines cut by vertical tabs,
    wrong at line 6 or 31; the reader tokenised all 400 000–600 000 lines first
    (1.2–2.3 s of CPU, 10 s of wall time under load)."""
    ext, case, command = from_recipe((REGRESSIONS / name).read_text(encoding="utf-8").split("\n")[0])
    out = run_case(ext, case, tmp_path, command=command)
    assert out.code == 2 and out.bad is None, out
    assert out.cpu < 0.6, out
