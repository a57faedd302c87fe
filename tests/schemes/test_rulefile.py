"""The rule-file format: library round trip, generated files up to date, errors located."""

import pytest

from gmaprewrite.errors import FileFormatError
from gmaprewrite.schemes.library import LIBRARY_DIR, load_library
from gmaprewrite.schemes.library.generate import library_files
from gmaprewrite.schemes.rulefile import dump_rules, load_rules, scheme_to_text

LIB = load_library()


def test_library_is_complete():
    expected = {
        "translate_vertex",
        "red_face",
        "propagate_color",
        "fold_edge",
        "remove_edge",
        "remove_edge_same_color",
        "remove_edge_inconsistent",
        "sew_edges",
        "enlarge_triangle",
        "flip_flap",
        "face_stretch",
        "loop_subdivision",
        "triangulate",
        "triangulate_color",
        "triangulate_bary",
        "stretch_spring",
        "shear_spring_isotropic",
        "shear_spring_anisotropic",
        "bending_spring",
        "stretch_spring_3d",
    }
    assert expected <= set(LIB)
    assert all(s.doc for s in LIB.values())


def test_generated_files_are_up_to_date():
    for name, text in library_files().items():
        assert (LIBRARY_DIR / name).read_text(encoding="utf-8") == text, (
            f"{name} is stale: run python -m gmaprewrite.schemes.library.generate"
        )


@pytest.mark.parametrize("name", sorted(LIB))
def test_dump_load_round_trip(name):
    s = LIB[name]
    back = load_rules(scheme_to_text(s))[name]
    assert back == s


def test_dump_of_several_rules():
    some = [LIB["red_face"], LIB["remove_edge"]]
    assert list(load_rules(dump_rules(some))) == ["red_face", "remove_edge"]


RULE = """rule r
  dimension 2
  embedding col: <0 1> -> color
  L:
    a [col = a.col]
  R:
    a [col = {term}]
end
"""


def located(text, **kw):
    with pytest.raises(FileFormatError) as info:
        load_rules(text, source="t.rules", **kw)
    return info.value


def test_term_syntax_error_has_file_line_and_column():
    # line 7 '    a [col = mix(a.col,]': the term starts at 14, 'mix(a.col,' is 14-23, and
    # the text ends at the ']' (24)
    err = located(RULE.format(term="mix(a.col,"))
    assert (err.path, err.line, err.column) == ("t.rules", 7, 24)
    # 'mix(a.col, a.col' is 14-29: it ends at 30, its arguments were opened at 17
    err = located(RULE.format(term="mix(a.col, a.col"))
    assert (err.line, err.column) == (7, 30) and "opened at 7:17" in str(err)


def test_ill_typed_term_is_reported_at_the_term():
    # line 7 '    a [col = a.col + a.col]': the term starts at 14, its '+' is at 20
    err = located(RULE.format(term="a.col + a.col"))
    assert (err.line, err.column) == (7, 20) and "not a valid rule scheme" in str(err)
    assert str(err).startswith("t.rules:7:20: ")
    assert any(v.condition == "Def 7 terms" for v in err.violations)


def test_unknown_embedding_and_function():
    err = located(RULE.format(term="a.pos"))
    assert "pos" in str(err)
    err = located(RULE.format(term="blend(a.col, a.col)"))
    assert "blend" in str(err)


def test_alpha_beyond_dimension():
    err = located(RULE.format(term="a.α3.col"))
    assert "α3" in str(err) or "a3" in str(err)


def test_structural_errors():
    assert "no 'end'" in str(located("rule r\n  dimension 2\n  L:\n    a\n"))
    assert located("rule r\n  L:\n    a\n  R:\n    a\nend\n").line == 1  # no dimension
    assert "twice" in str(located(RULE.format(term="red") + RULE.format(term="red")))
    assert located("rule r\n  dimension 2\n  frobnicate\nend\n").line == 3
    err = located("rule r\n  dimension 2\n  L:\n    a -9- b\n  R:\n    a\nend\n")
    assert "0..2" in str(err)


def test_node_names_must_be_identifiers_and_hooks_cover_components():
    err = located("rule r\n  dimension 2\n  hook a\n  L:\n    a\n    b\n  R:\n    a\n    b\nend\n")
    assert "hook" in str(err)


def test_let_and_shared_labels():
    rules = load_rules(
        "rule r\n  dimension 2\n  embedding col: <0 1> -> color\n  let t = mix(a.col, b.col)\n"
        "  L:\n    a, b [col = a.col]\n    a -0- b\n  R:\n    a, b [col = t]\n    a -0- b\nend\n"
    )
    s = rules["r"]
    assert s.term("R", "a", "col") == s.term("R", "b", "col")
    assert str(s.term("R", "a", "col")) == "mix(a.col, b.col)"


def test_comments_and_quotes():
    rules = load_rules(
        '# header\nrule r  # trailing\n  dimension 2\n  doc "a # is not a comment"\n'
        "  embedding col: <0 1> -> color\n  L:\n    a [col = a.col]\n  R:\n    a [col = red]\nend\n"
    )
    assert rules["r"].doc == "a # is not a comment"


@pytest.mark.parametrize("name", ["red_face", "remove_edge", "stretch_spring_3d", "face_stretch"])
def test_scheme_repr_round_trips(name):
    s = LIB[name]
    assert eval(repr(s), {"load_rules": load_rules}) == s
