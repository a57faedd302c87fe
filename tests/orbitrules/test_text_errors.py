"""Every error of the ``.orules`` reader names ``file:line:column`` of its culprit.

The expected positions are counted by hand from the file texts below (columns are
1-based; the comments show the count), not taken from the reader.
"""

import pytest

from gmaprewrite.errors import FileFormatError
from gmaprewrite.orbitrules import load_orules, parse_expression
from gmaprewrite.orbitrules.library import library_files
from gmaprewrite.orbitrules.text import _expression_located, _ORulesLexer

BASE = [
    "rule r",  # 1
    "  dimension 2",  # 2
    "  embedding pos: <1 2> -> point2D",  # 3
    "  orbit <0 1>",  # 4
    "  L:",  # 5
    "    n0 <0 1>",  # 6
    "  R:",  # 7
    "    n0 <0 _>",  # 8
    "    n1 <_ 2>",  # 9
    "    n2 <1 2> [pos = bary(pos<0 1>(n0))]",  # 10
    "    n0 -1- n1 -0- n2",  # 11
    "end",  # 12
]

# line 10: 4 spaces, 'n2' 5-6, '<1 2>' 8-12, '[' 14, 'pos' 15-17, ' = ' 18-20: the
# expression starts at column 21


def text(**lines):
    """BASE with line N replaced by ``lN=...`` (a replacement may hold several lines)."""
    out = list(BASE)
    for key, value in lines.items():
        out[int(key[1:]) - 1] = value
    return "\n".join(out) + "\n"


def error(txt):
    with pytest.raises(FileFormatError) as info:
        load_orules(txt, source="t.orules")
    return info.value


def assert_at(err, line, column, *fragments):
    assert (err.path, err.line, err.column) == ("t.orules", line, column), str(err)
    assert str(err).startswith(f"t.orules:{line}:{column}: "), str(err)
    for f in fragments:
        assert f in str(err), str(err)


def assert_violation_at(err, condition, line, column, fragment=""):
    """The error is at its first violation, of ``condition``, located at line:column."""
    assert_at(err, line, column, "not a valid orbit rule", fragment)
    v = err.violations[0]
    assert v.condition == condition, str(err)
    assert (dict(v.details)["line"], dict(v.details)["column"]) == (line, column)
    assert f"  - t.orules:{line}:{column}: [{condition}" in str(err)


def test_the_base_text_is_a_rule():
    assert list(load_orules(text())) == ["r"]


# -- terms: syntax, gathers ------------------------------------------------------------


def test_a_syntax_error_after_a_gather_is_at_its_file_column():
    # 'gather<1 2 | 1>' 21-35, '(n0, n0.pos)' 36-47, ' + ' 48-50, ')' at 51
    err = error(text(l10="    n2 <1 2> [pos = gather<1 2 | 1>(n0, n0.pos) + )]"))
    assert_at(err, 10, 51, "expected a term, but found ')'")
    assert "$__" not in str(err)  # the snippet shows the file's line, not a rewritten one
    assert "gather<1 2 | 1>(n0, n0.pos) + )]" in str(err)


def test_a_syntax_error_inside_a_gather_template_is_at_its_file_column():
    # 'bary(' 21-25, 'gather<1 2 | 1>' 26-40, '(' 41, 'n0' 42-43, ', ' 44-45,
    # 'bary(pos<0 1>(n0))' 46-63, ' + ' 64-66: the term that should follow '+' is
    # missing at the ')' of column 67
    err = error(text(l10="    n2 <1 2> [pos = bary(gather<1 2 | 1>(n0, bary(pos<0 1>(n0)) + ))]"))
    assert_at(err, 10, 67, "where a term was expected")


def test_a_syntax_error_in_a_gather_node_is_at_its_file_column():
    # 'gather<1 2 | 1>' 21-35, '(' 36, 'n0' 37-38, '.' 39, '.' 40 (expected αi after 'n0.')
    err = error(text(l10="    n2 <1 2> [pos = gather<1 2 | 1>(n0.., n0.pos)]"))
    assert_at(err, 10, 40, "expected αi or an embedding name")


def test_a_gather_without_classes_is_at_its_orbit():
    # 'bary(' 21-25, 'gather' 26-31, '<' 32
    err = error(text(l10="    n2 <1 2> [pos = bary(gather<1 2>(n0, n0.pos))]"))
    assert_at(err, 10, 32, "write a gather as gather<o | s>(node, term)")


def test_located_parse_equals_parse_expression_on_the_library():
    from importlib.resources import files

    n = 0
    for name in library_files():
        src = files("gmaprewrite.orbitrules.library").joinpath(name).read_text()
        for rt in _ORulesLexer(name).parse(src)[2]:
            for kinds in rt.sides["R"].labels.values():
                for t, _, _ in kinds.values():
                    assert _expression_located(t, rt.params)[0] == parse_expression(
                        t, params=rt.params
                    ), t
                    n += 1
    assert n >= 30


# -- terms: types ------------------------------------------------------------------------


def test_an_expression_of_the_wrong_sort_is_at_its_start():
    err = error(text(l10="    n2 <1 2> [pos = 1]"))  # '1' at 21
    assert_violation_at(err, "expressions", 10, 21, "the term has sort real, but point2D")


def test_an_unknown_function_is_at_its_name():
    # 'bary(' 21-25, 'blend' at 26
    err = error(text(l10="    n2 <1 2> [pos = bary(blend(pos<0 1>(n0)))]"))
    assert_violation_at(err, "expressions", 10, 26, "unknown function 'blend'")


def test_a_type_error_inside_a_gather_is_at_the_subterm():
    # 'bary(' 21-25, 'gather<1 2 | 1>' 26-40, '(' 41, 'n0' 42-43, ', ' 44-45, 'n0' 46-47,
    # '.' 48, 'col' 49 (a label read is located at its embedding name)
    err = error(text(l10="    n2 <1 2> [pos = bary(gather<1 2 | 1>(n0, n0.col))]"))
    assert_violation_at(err, "expressions", 10, 49, "unknown embedding 'col'")


def test_a_gather_argument_of_the_wrong_sort_is_at_its_operator():
    # as in .rules, the ill-typed application is located at its operator: 'n0.pos' 21-26,
    # ' ' 27, '+' at 28 (its argument 2, the gather at 30, is a multiset, not a vector)
    err = error(text(l10="    n2 <1 2> [pos = n0.pos + gather<1 2 | 1>(n0, n0.pos)]"))
    assert_violation_at(err, "expressions", 10, 28, "argument 2 of '+'")


def test_an_expression_for_an_undeclared_embedding_is_at_its_name():
    # '[' 14, 'col' at 15
    err = error(text(l10="    n2 <1 2> [col = bary(pos<0 1>(n0))]"))
    assert_violation_at(err, "expressions", 10, 15, "not a declared embedding")


def test_a_second_label_for_one_embedding_is_at_its_name():
    # '[pos = bary(pos<0 1>(n0))' 14-38, ';' 39, ' ' 40, 'pos' at 41
    err = error(text(l10="    n2 <1 2> [pos = bary(pos<0 1>(n0)); pos = n0.pos]"))
    assert_at(err, 10, 41, "node n2 already has a pos label", "write one label per embedding")


def test_an_expression_on_l_is_at_its_bracket():
    # 4 spaces, 'n0' 5-6, '<0 1>' 8-12, '[' at 14
    err = error(text(l6="    n0 <0 1> [pos = n0.pos]"))
    assert_at(err, 6, 14, "expressions label R nodes", "move [pos = n0.pos] to R")


def test_a_parameter_of_an_unknown_sort_is_at_its_sort():
    # '  param v: ' is 1-11: 'vektor' at 12
    err = error(text(l4="  orbit <0 1>\n  param v: vektor"))
    assert_at(err, 5, 12, "parameter $v has the sort 'vektor'", "use one of its sorts")


def test_an_embedding_of_an_unknown_sort_is_at_its_declaration():
    # '  embedding ' is 1-12: 'pos: ...' at 13
    err = error(text(l3="  embedding pos: <1 2> -> pointXD"))
    assert_at(err, 3, 13, "has the sort 'pointXD'", "use one of its sorts")


# -- orbit type and words ----------------------------------------------------------------


def test_an_orbit_type_with_an_underscore_is_at_the_underscore():
    # '  orbit <' is 1-9: '0' 10, '_' 12
    err = error(text(l4="  orbit <0 _>"))
    assert_at(err, 4, 12, "may not contain '_'", "e.g. 'orbit <0 1>'")


def test_an_orbit_type_letter_beyond_the_dimension_is_at_the_letter():
    err = error(text(l4="  orbit <0 3>"))  # '3' at 12
    assert_violation_at(err, "orbit type", 4, 12, "distinct dimensions of [0, 2]")


def test_a_repeated_orbit_type_letter_is_at_its_second_occurrence():
    err = error(text(l4="  orbit <1 1>"))  # '1' at 10 and 12
    assert_violation_at(err, "orbit type", 4, 12)


def test_a_second_orbit_type_is_at_its_word():
    # line 5 '  orbit <0>': 'orbit' 3-7, '<0>' at 9
    err = error(text(l4="  orbit <0 1>\n  orbit <0>"))
    assert_at(err, 5, 9, "two orbit types (first at line 4)", "keep one")


def test_a_missing_orbit_type_is_at_the_rule_name():
    err = error(text(l4="  doc 'no orbit'"))  # 'rule ' 1-5: 'r' at 6
    assert_at(err, 1, 6, "has no orbit type", "write e.g. 'orbit <0 1>'")


def test_an_unreadable_letter_is_at_the_letter():
    # 4 spaces, 'n0' 5-6, '<' 8, '0' 9, 'x' 11
    err = error(text(l6="    n0 <0 x>"))
    assert_at(err, 6, 11, "cannot read 'x'", "dimensions or '_'")


def test_an_unclosed_word_is_at_its_bracket():
    err = error(text(l9="    n1 <_ 2"))  # '<' at 8
    assert_at(err, 9, 8, "orbit word opened here is not closed", "end it with >")


def test_a_word_too_long_is_at_its_first_extra_letter():
    # '<' 8, '_' 9, '2' 11, '1' 13 (the third letter; the orbit type has two)
    err = error(text(l9="    n1 <_ 2 1>"))
    assert_violation_at(err, "orbit words", 9, 13, "of length 3")
    assert err.violations[0].clause == "length"


def test_a_word_too_short_is_at_its_closing_bracket():
    err = error(text(l9="    n1 <_>"))  # '<' 8, '_' 9, '>' 10
    assert_violation_at(err, "orbit words", 9, 10, "of length 1")


def test_a_letter_beyond_the_dimension_is_at_the_letter():
    err = error(text(l9="    n1 <_ 5>"))  # '_' 9, '5' 11
    assert_violation_at(err, "orbit words", 9, 11, "letters are dimensions 0..2")
    assert err.violations[0].clause == "range"


def test_a_repeated_letter_is_at_its_second_occurrence():
    err = error(text(l9="    n1 <2 2>"))  # '2' 9 and 11
    assert_violation_at(err, "orbit words", 9, 11, "a dimension appears twice")


def test_a_word_of_l_is_located_on_l():
    # a node of both sides: the fault of L's word is on line 6, not on R's line 8
    err = error(text(l6="    n0 <0 1 2>"))  # '<' 8, '0' 9, '1' 11, '2' 13
    assert_violation_at(err, "orbit words", 6, 13, "node n0 of L")


# -- nodes and arcs ----------------------------------------------------------------------


def test_an_arc_label_beyond_the_dimension_is_at_the_label():
    # 4 spaces, 'n0' 5-6, ' -' 7-8, '1' 9, '- ' 10-11, 'n1' 12-13, ' -' 14-15, '3' 16
    err = error(text(l11="    n0 -1- n1 -3- n2"))
    assert_violation_at(err, "arcs", 11, 16, "labels are 0..2")


def test_an_arc_to_an_undeclared_node_is_at_that_node():
    # 'n0' 5-6, '-1-' 8-10, 'n1' 12-13, '-0-' 15-17, 'n3' 19
    err = error(text(l11="    n0 -1- n1 -0- n3"))
    assert_at(err, 11, 19, "node n3 is not declared in R", "declare it first")


def test_a_node_declared_twice_is_at_its_second_name():
    err = error(text(l10="    n1 <1 2>"))  # 'n1' at 5 of line 10
    assert_at(err, 10, 5, "node n1 is declared twice in R (first at line 9)")


def test_a_node_without_word_is_at_its_name():
    # 'n2, ' 5-8: 'n3' at 9 (n2 is declared, n3 is not)
    err = error(text(l11="    n0 -1- n1 -0- n2\n    n2, n3 [pos = n0.pos]"))
    assert_at(err, 12, 9, "node n3 of R has no orbit word", "'n3 <0 _>'")


def test_a_reserved_node_name_is_at_the_name():
    err = error(text(l9="    n__1 <_ 2>", l11="    n0 -1- n__1 -0- n2"))  # 'n__1' at 5
    assert_violation_at(err, "node names", 9, 5, "without '__'")


def test_an_unreadable_item_is_at_its_start():
    err = error(text(l9="    n1 <_ 2> junk"))
    assert_at(err, 9, 5, "cannot read 'n1 <_ 2> junk'", "write a node")


# -- hooks -------------------------------------------------------------------------------


def test_a_hook_not_in_l_is_at_the_hook():
    # line 5 '  hook m': 'hook' 3-6, 'm' at 8
    err = error(text(l4="  orbit <0 1>\n  hook m"))
    assert_violation_at(err, "hooks", 5, 8, "hook m is not a node of L")


def test_two_hooks_of_one_component_are_at_the_second():
    # line 5 '  hook n0 m': 'n0' 8-9, 'm' at 11
    err = error(text(l4="  orbit <0 1>\n  hook n0 m", l6="    n0 <0 1>\n    m <0 1>\n    n0 -2- m"))
    assert_violation_at(err, "hooks", 5, 11, "one connected component")


def test_a_component_without_hook_is_at_its_first_node():
    # line 5 '  hook n0'; L: n0 on line 7, m on line 8 ('m' at 5)
    err = error(text(l4="  orbit <0 1>\n  hook n0", l6="    n0 <0 1>\n    m <0 1>"))
    assert_violation_at(err, "hooks", 8, 5, "the component of L with m has no hook")


def test_every_violation_keeps_its_own_position():
    # two faults: the word of n1 (line 9, '5' at 11) and the arc label (line 11, '3' at 16)
    err = error(text(l9="    n1 <_ 5>", l11="    n0 -1- n1 -3- n2"))
    where = {
        (v.condition, dict(v.details)["line"], dict(v.details)["column"]) for v in err.violations
    }
    assert where == {("orbit words", 9, 11), ("arcs", 11, 16)}
    assert_at(err, 9, 11)


def test_a_type_error_around_a_gather_shows_the_gather_not_its_placeholder():
    src = """dimension 2
embedding pos: <1 2> -> point2D

rule t
  orbit <0 1>
  L:
    n0 <0 1>
  R:
    n0 <0 _>
    n1 <_ 2>
    n2 <1 2> [pos = n0.pos + gather<0 1 | 1>(n0, n0.pos)]
    n0 -1- n1 -0- n2
end
"""
    with pytest.raises(FileFormatError) as e:
        load_orules(src)
    text = str(e.value)
    assert "$__g" not in text
    assert "gather⟨0 1 | 1⟩(n0, n0.pos)" in text
