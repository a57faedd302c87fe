"""The resource limits of untrusted input (:mod:`gmaprewrite.limits`): the fast line
scan against its literal definition, and the whole-file limit on files, devices and
streams."""

from __future__ import annotations

import io
import os
import time

import pytest
from hypothesis import given
from hypothesis import strategies as st

from gmaprewrite.errors import FileFormatError
from gmaprewrite.gmap.io import read_obj, read_off
from gmaprewrite.limits import current, limits, long_line, read_file_bytes, read_text_file
from gmaprewrite.schemes.rulefile import load_rules, load_rules_file


def literal_long_line(text: str) -> tuple[int, int] | None:
    """The definition: the first line of ``str.splitlines`` longer than the limit."""
    lim = current().max_line_chars
    for k, line in enumerate(text.splitlines(), start=1):
        if len(line) > lim:
            return k, len(line)
    return None


@given(
    st.lists(
        st.tuples(st.integers(0, 12), st.sampled_from(["\n", "\r\n", "\r", "\x0b", "\u2028"])),
        max_size=30,
    ),
    st.integers(1, 8),
)
def test_long_line_is_the_literal_scan(lines, lim):
    text = "".join("x" * n + sep for n, sep in lines)
    with limits(max_line_chars=lim):
        assert long_line(text) == literal_long_line(text)
        assert long_line(text + "y" * (lim + 1)) == literal_long_line(text + "y" * (lim + 1))


def test_long_line_scans_a_big_text_of_short_lines_quickly():
    text = "v 0 0 0\n" * 2_000_000  # 16 MB of short lines: no copy, no per-line loop
    t0 = time.process_time()
    assert long_line(text) is None
    assert time.process_time() - t0 < 0.5


def test_a_file_above_max_file_bytes_is_refused_before_it_is_read(tmp_path):
    p = tmp_path / "big.rules"
    with open(p, "wb") as f:  # sparse: 1.6 GB declared, nothing written past the head
        f.write(b"rule r\n" + b"x" * 100 + b"\n")
        f.truncate(1_601_618_103)
    t0 = time.process_time()
    with pytest.raises(FileFormatError) as exc:
        load_rules_file(p)
    assert time.process_time() - t0 < 2.0
    e = exc.value
    assert e.path == str(p) and e.line is None  # the file itself: nothing was read
    assert "rule file has 1601618103 bytes, above the limit of 1000000 bytes" in str(e)
    assert "--max-rule-file-size" in str(e)
    with limits(max_rule_file_bytes=None), pytest.raises(FileFormatError) as exc:
        load_rules_file(p)
    assert "rule file has 1601618103 bytes, above the limit of 256000000 bytes" in str(exc.value)
    assert "--max-file-size" in str(exc.value)


def test_rule_files_have_their_own_smaller_limit(tmp_path):
    """Checking rules costs ~5 µs per byte (a 4.5 MB file of 40 000 small rules: 6 s of
    CPU), so rule files stop at 1 MB; texts given directly too."""
    rule = "rule r{k}\n  L:\n    a\n  R:\n    a\nend\n"
    text = "dimension 2\n" + "".join(rule.format(k=k) for k in range(30_000))  # 1.1 MB
    p = tmp_path / "many.rules"
    p.write_text(text, encoding="ascii")
    for load in (lambda: load_rules_file(p), lambda: load_rules(text, source="t")):
        t0 = time.process_time()
        with pytest.raises(FileFormatError, match="max_rule_file_bytes"):
            load()
        assert time.process_time() - t0 < 0.5
    small = tmp_path / "few.rules"
    head = text[: text.index("rule r11\n")]
    small.write_text(head, encoding="ascii")
    assert len(load_rules_file(small)) == 11
    with limits(max_rule_file_bytes=len(head) - 1), pytest.raises(FileFormatError, match="has"):
        load_rules_file(small)


def test_the_limit_is_overridable_and_counts_bytes_not_characters(tmp_path):
    p = tmp_path / "a.rules"
    p.write_bytes("é".encode() * 10)  # 20 bytes, 10 characters
    with limits(max_file_bytes=20):
        assert read_text_file(p) == "é" * 10
    with limits(max_file_bytes=19), pytest.raises(FileFormatError, match="has 20 bytes"):
        read_text_file(p)
    with limits(max_file_bytes=None):
        assert read_file_bytes(p) == "é".encode() * 10


def test_a_device_or_a_stream_is_read_up_to_the_limit_only():
    with limits(max_file_bytes=1000):
        with pytest.raises(FileFormatError, match=r"/dev/zero:1:1001: .*more than 1000 bytes"):
            read_file_bytes("/dev/zero")  # endless: read 1001 bytes, no more
        with pytest.raises(FileFormatError, match=r"<stream>:2:.*more than 1000 bytes"):
            read_obj(io.StringIO("v 0 0 0\n" + "#" * 2000))


def test_a_directory_is_an_os_error(tmp_path):
    with pytest.raises(IsADirectoryError):
        read_file_bytes(tmp_path)
    assert os.path.isdir(tmp_path)


def test_obj_lines_longer_than_the_limit_are_refused_before_tokenising(tmp_path):
    """The campaign's second hang (seed 7: grid.obj mutated by unicode_digit, truncate,
    long_line, duplicate_line; 1 005 lines of 160 kB, 160 MB): the vertex lines were
    tokenised whole before the reader saw that line 2 had 40 003 values."""
    p = tmp_path / "long.obj"
    p.write_text("# c\n" + ("v" + " 0.0" * 40_000 + "\n") * 100, encoding="ascii")  # 16 MB
    t0 = time.process_time()
    with pytest.raises(FileFormatError, match=r"long.obj:2:100001: line 2 has 160001"):
        read_obj(p)
    assert time.process_time() - t0 < 1.0


def test_off_long_lines_are_refused_before_tokenising_and_headers_never_read_whole(tmp_path):
    """The campaign of 18:50 (seed 7) hung twice on OFF files with a 1 MB line of
    400 000 tokens (``4 4 64 4 64 …``): the header line was read token by token (2 s of
    CPU, > 10 s under load).  Now the line is refused on the bytes at once, and with the
    line limit raised the header is still read from its first tokens only."""
    p = tmp_path / "long.off"
    p.write_bytes(b"OFF\n4 4" + b" 64 4" * 200_000 + b"\n")
    t0 = time.process_time()
    with pytest.raises(FileFormatError, match=r"long.off:2:100001: line 2 has 1000003 char"):
        read_off(p)
    with limits(max_line_chars=10**7):
        with pytest.raises(FileFormatError, match=r"long.off:2:1: .*found 400002 values"):
            read_off(p)
        p.write_bytes(b"OFF 4 4" + b" 64 4" * 200_000 + b"\n")
        with pytest.raises(FileFormatError, match=r"long.off:1:5: .*found 400002 values"):
            read_off(p)
    assert time.process_time() - t0 < 1.0
