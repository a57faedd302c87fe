"""What a new user reads first: ``gmaprewrite --help`` names every library file and
built-in object (written into the CLI so that --help imports nothing; compared here
with the real lists), and ``apply`` says it takes both kinds of rules."""

from __future__ import annotations

import contextlib
import io

from gmaprewrite import cli
from gmaprewrite.orbitrules.library import library_files as orbit_files
from gmaprewrite.schemes.library import library_files
from gmaprewrite.tour import EXAMPLE_OBJECTS


def _help(*argv: str) -> str:
    out = io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.suppress(SystemExit):
        cli.main([*argv, "--help"])
    return out.getvalue()


def test_the_listed_names_are_the_real_ones():
    assert sorted(cli.LIBRARY_NAMES) == sorted(n.removesuffix(".rules") for n in library_files())
    assert sorted(cli.ORBIT_LIBRARY_NAMES) == sorted(
        n.removesuffix(".orules") for n in orbit_files()
    )
    assert list(cli.EXAMPLE_NAMES) == list(EXAMPLE_OBJECTS)


def test_main_help_lists_libraries_and_objects():
    text = " ".join(_help().split())  # argparse wraps lines
    for name in (*cli.LIBRARY_NAMES, *cli.ORBIT_LIBRARY_NAMES, *cli.EXAMPLE_NAMES):
        assert name in text, name
    assert "apply a rule (a rule scheme or an orbit rule)" in text


def test_apply_help_names_its_arguments():
    text = " ".join(_help("apply").split())
    assert "RULE the rule's name in RULES_FILE" in text
    assert "example:NAME" in text and "modeller2d" in text
    assert "requires triangles" in text


def test_every_listed_name_loads(run):
    for name in (*cli.LIBRARY_NAMES, *cli.ORBIT_LIBRARY_NAMES):
        code, out, _err = run("check", name, "--json")
        assert code in (cli.EXIT_OK, cli.EXIT_VIOLATION) and out.startswith("{"), name
    for name in cli.EXAMPLE_NAMES:
        code, _out, err = run("info", f"example:{name}")
        assert code == cli.EXIT_OK, (name, err)
