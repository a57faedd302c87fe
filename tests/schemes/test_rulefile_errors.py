"""Every error of the rule-file reader names ``file:line:column`` of its culprit.

The expected positions are counted by hand from the file texts below (columns are
1-based; the comments show the count), not taken from the reader.
"""

import pytest

from gmaprewrite.errors import FileFormatError, ParseError
from gmaprewrite.schemes.parser import parse_term
from gmaprewrite.schemes.rulefile import load_rules


def error(text):
    with pytest.raises(FileFormatError) as info:
        load_rules(text, source="t.rules")
    return info.value


def assert_at(err, line, column, *fragments):
    assert (err.path, err.line, err.column) == ("t.rules", line, column), str(err)
    assert str(err).startswith(f"t.rules:{line}:{column}: "), str(err)
    for f in fragments:
        assert f in str(err), str(err)


def with_r_term(term):
    # line 7 is '    a [col = TERM]': 4 spaces and 'a [col = ' (9 characters) come
    # before the term, which starts at column 14
    return (
        "rule r\n"  # 1
        "  dimension 2\n"  # 2
        "  embedding col: <0 1> -> color\n"  # 3
        "  L:\n"  # 4
        "    a [col = a.col]\n"  # 5
        "  R:\n"  # 6
        f"    a [col = {term}]\n"  # 7
        "end\n"  # 8
    )


OK = with_r_term("red")


# -- type errors at the offending subterm ----------------------------------------------


@pytest.mark.parametrize(
    ("term", "column", "fragment"),
    [
        ("blend(a.col, a.col)", 14, "unknown function 'blend'"),  # the name, at 14
        ("a.col + a.col", 20, "argument 1 of '+' has sort color"),  # 'a.col ' is 14-19
        ("a.α3.col", 16, "α3 does not exist in dimension 2"),  # a 14, . 15, α3 16
        ("mix(a.col, b.col)", 25, "b is not a node of L"),  # 'mix(a.col, ' is 14-24
        ("mix(a.col, a.pos)", 27, "unknown embedding 'pos'"),  # a 25, . 26, pos 27
        ("mix(a.col, col<0 5>(a))", 25, "the orbit type ⟨0 5⟩ has dimension 5"),
        ("mix(red, 1)", 14, "argument 2 of 'mix' has sort real"),
        ("$w", 14, "parameter $w is not declared"),
        ("a", 14, "a is a node of L, not a value"),
        ("red + mix(a.col, 2)", 20, "argument 2 of 'mix'"),  # 'red + ' is 14-19
    ],
)
def test_type_error_is_located_at_the_subterm(term, column, fragment):
    err = error(with_r_term(term))
    assert_at(err, 7, column, "not a valid rule scheme", fragment)
    (v,) = err.violations
    assert v.condition == "Def 7 terms"
    assert (dict(v.details)["line"], dict(v.details)["column"]) == (7, column)
    assert f"  - t.rules:7:{column}: [Def 7 terms]" in str(err)


def test_type_error_of_a_whole_term_is_located_at_its_start():
    # a node term where a colour is expected: the whole term is at fault
    err = error(with_r_term("a.α1"))
    assert_at(err, 7, 14, "the term has sort Node, but color is expected")


def test_the_first_of_two_equal_faulty_subterms_is_named():
    # 'mix(a.col, ' is 14-24, 'b.col' 25-29, ', ' 30-31, 'b.col' again at 32
    err = error(with_r_term("mix(b.col, b.col)"))
    assert_at(err, 7, 18, "b is not a node of L")
    err = error(with_r_term("mix(a.col, b.col) + b.col"))
    assert_at(err, 7, 25)


def test_type_error_inside_a_let_is_located_at_the_let():
    text = OK.replace("  L:\n", "  let t = blend(a.col)\n  L:\n").replace("= red]", "= t]")
    # line 4 is '  let t = blend(a.col)': '  let t = ' is 10 characters
    assert_at(error(text), 4, 11, "unknown function 'blend'")


def test_misuse_of_a_let_is_located_where_it_is_used():
    text = OK.replace("  L:\n", "  let t = a.α1\n  L:\n").replace("= red]", "= t]")
    # R's item is now line 8, its term 't' at column 14
    assert_at(error(text), 8, 14, "the term has sort Node")


def test_every_violation_gets_its_own_position():
    text = OK.replace("= red]", "= blend(a.col)]").replace("  L:\n", "  hook a q\n  L:\n")
    err = error(text)
    # '  hook a q': a at 8, q at 10; the R term is on line 8 now, at column 14
    where = {
        v.condition: (dict(v.details)["line"], dict(v.details)["column"]) for v in err.violations
    }
    assert where == {"Def 7 terms": (8, 14), "hooks": (4, 10)}
    assert_at(err, 8, 14)
    assert "  - t.rules:4:10: [hooks] hook q is not a node of L" in str(err)


def test_label_for_an_undeclared_embedding_is_located_at_its_name():
    # line 7 '    a [col = red; pos = a.col]': '[' 7, 'col = red' 8-16, ';' 17, 'pos' 19
    err = error(OK.replace("[col = red]", "[col = red; pos = a.col]"))
    (v,) = [v for v in err.violations if v.condition == "Def 7 labels"]
    assert (dict(v.details)["line"], dict(v.details)["column"]) == (7, 19)
    assert "  - t.rules:7:19: [Def 7 labels]" in str(err)


def test_node_of_k_missing_from_l():
    text = OK.replace("  R:\n", "  K:\n    z\n  R:\n")  # line 7 is '    z'
    assert_at(error(text), 7, 5, "node 'z' of K is not a node of L")


def test_embedding_declarations():
    # '  embedding ' is 12 characters: the declaration starts at column 13
    assert_at(
        error(OK.replace("-> color", "-> colour")),
        3,
        13,
        "sort 'colour'",
        "did you mean 'color'?",
    )
    assert_at(error(OK.replace("<0 1>", "<0 5>")), 3, 13, "orbit beyond dimension 2")
    assert_at(error(OK.replace("<0 1> -> color", "<0 1> color")), 3, 13, "'name: <o> -> type'")
    twice = OK.replace("  L:\n", "  embedding col: <0> -> color\n  L:\n")
    assert_at(error(twice), 4, 13, "declared twice (first at line 3)")


def test_file_default_embedding_is_located_in_the_header():
    text = "dimension 2\nembedding col: <0 1> -> colour\n" + OK.replace(
        "  embedding col: <0 1> -> color\n", ""
    )
    # 'embedding ' is 10 characters
    assert_at(error(text), 2, 11, "sort 'colour'")


# -- parse errors: every position a file position ----------------------------------------


def test_parse_error_names_only_file_positions():
    err = error(with_r_term("mix(a.col, (a.col"))
    # '(' of '(a.col' at 25 ('mix(a.col, ' is 14-24); the text ends at the ']', 31
    assert_at(err, 7, 31, "the '(' opened at 7:25", "but the text ends")
    assert "1:12" not in str(err)
    snippet = str(err).splitlines()[-2:]
    assert snippet[0] == "      a [col = mix(a.col, (a.col]"
    assert snippet[1].index("^") == 2 + 30


def test_parse_error_in_a_let_and_in_an_orbit():
    text = OK.replace("  L:\n", "  let t = bary(pos<0 1(a))\n  L:\n")
    # line 4: '  let t = ' 1-10, 'bary(' 11-15, 'pos' 16-18, '<' 19, '0' 20, '1' 22, '(' 23
    assert_at(error(text), 4, 23, "orbit type opened at 4:19")


def test_term_from_a_string_keeps_string_positions():
    with pytest.raises(ParseError) as info:
        parse_term("mix(a.col, (a.col")
    assert (info.value.line, info.value.column) == (1, 18)
    assert "opened at 1:12" in str(info.value)


# -- structure ----------------------------------------------------------------------------


def test_duplicate_rule_names():
    err = error(OK + OK)  # the second 'rule r' is line 9; the name at column 6
    assert_at(err, 9, 6, "rule 'r' is defined twice (first at line 1)", "rename")


def test_missing_sections():
    assert_at(error("rule r\n  dimension 2\n  R:\n    a\nend\n"), 1, 6, "no L side", "'L:'")
    assert_at(error("rule r\n  dimension 2\n  L:\n    a\nend\n"), 1, 6, "no R side", "'R:'")
    assert_at(error("rule r\n  L:\n    a\n  R:\n    a\nend\n"), 1, 6, "'dimension N'")
    assert_at(error(OK.replace("end\n", "")), 1, 6, "no 'end'", "close it with 'end'")
    text = OK.replace("end\n", "") + OK  # the second 'rule' (line 8) comes before an 'end'
    assert_at(error(text), 8, 1, "rule 'r' (line 1) has no 'end'")


def test_a_side_given_twice():
    assert_at(error(OK.replace("  R:", "  L:")), 6, 3, "given twice (first at line 4)")


def test_links_with_bad_labels():
    # line 7 '    a -9- b': a 5, ' -' 6-7, '9' 8
    assert_at(error(OK.replace("a [col = red]", "a -9- b")), 7, 8, "labelled 0..2")
    # a chain: '    a -0- b -3- c': b 11, '-' 13, '3' 14
    assert_at(error(OK.replace("a [col = red]", "a -0- b -3- c")), 7, 14, "label 3")
    assert_at(error(OK.replace("a [col = red]", "a -7 b")), 7, 5, "links 'a -0- b'")


def test_parameter_declarations():
    def with_params(*lines):
        return OK.replace("  L:\n", "".join(f"  {x}\n" for x in lines) + "  L:\n")

    # '  param ' is 8 characters: the declaration starts at 9, after 'v: ' the sort at 12
    assert_at(error(with_params("param v vector2D")), 4, 9, "'param NAME: SORT'")
    assert_at(error(with_params("param v: vectr")), 4, 12, "sort 'vectr'", "vector")
    err = error(with_params("param v: real", "param v: real"))
    assert_at(err, 5, 9, "parameter 'v' of rule 'r' is declared twice (first at line 4)")


def test_unterminated_documentation_string():
    # '  doc "abc': the quote at column 7
    text = OK.replace("  L:\n", '  doc "abc\n  L:\n')
    assert_at(error(text), 4, 7, "not closed", 'end it with "')
    assert_at(error(OK.replace("  L:\n", "  doc abc\n  L:\n")), 4, 3, "between quotes")


def test_hooks():
    # '  hook ' is 7 characters
    assert_at(error(OK.replace("  L:\n", "  hook q\n  L:\n")), 4, 8, "hook q is not a node of L")
    two = OK.replace("  L:\n", "  hook a\n  L:\n").replace(
        "    a [col = a.col]\n", "    a [col = a.col]\n    b\n"
    )
    two = two.replace("    a [col = red]\n", "    a [col = red]\n    b\n")
    assert_at(error(two), 4, 8, "one hook per connected component")


def test_directives_and_labels():
    assert_at(error(OK.replace("  L:\n", "  frobnicate\n  L:\n")), 4, 3, "unknown directive")
    assert_at(error(OK.replace("  L:\n", "  complete maybe\n  L:\n")), 4, 12, "'complete no'")
    lets = OK.replace("  L:\n", "  let t = red\n  let t = blue\n  L:\n")
    assert_at(error(lets), 5, 7, "'t' is defined twice by 'let' (first at line 4)")
    # line 7 '    a [col = red; col = blue]': the second 'col' at 19
    err = error(OK.replace("[col = red]", "[col = red; col = blue]"))
    assert_at(err, 7, 19, "node a already has a col label", "one label per embedding")
    assert_at(error(OK.replace("[col = red]", "[col =]")), 7, 8, "'embedding = term'")
    assert_at(error("rule 1r\n"), 1, 6, "must be an identifier")
    assert_at(error("frob\n" + OK), 1, 1, "expected 'rule NAME'")
    assert_at(error(OK.replace("dimension 2", "dimension two")), 2, 13, "natural number")
