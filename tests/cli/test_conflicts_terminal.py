"""`gmaprewrite conflicts` on a terminal: a progress bar over the pairs, and Ctrl-C ends it
cleanly (exit 130, one line, no traceback), in a real process on a pseudo-terminal."""

import os
import select
import signal
import struct
import subprocess
import sys
import time

import pytest

from gmaprewrite.schemes.library import load_library_file

pty = pytest.importorskip("pty")  # POSIX only
fcntl = pytest.importorskip("fcntl")
termios = pytest.importorskip("termios")


def test_progress_on_a_terminal_then_ctrl_c():
    n = len(load_library_file("paper.rules"))
    total = f"/{n * (n + 1) // 2}".encode()  # the bar counts the pairs: [k/total]
    master, slave = pty.openpty()
    # a terminal of 30 × 120 (a new pty has 0 columns, where tqdm draws nothing)
    fcntl.ioctl(slave, termios.TIOCSWINSZ, struct.pack("HHHH", 30, 120, 0, 0))
    proc = subprocess.Popen(
        # every pair of the file at a bound of many minutes: still running when interrupted
        [sys.executable, "-m", "gmaprewrite", "conflicts", "paper.rules", "--max-darts", "7"],
        stdout=subprocess.DEVNULL,
        stderr=slave,
        stdin=subprocess.DEVNULL,
    )
    os.close(slave)
    seen = b""
    deadline = time.monotonic() + 120
    try:
        while total not in seen and time.monotonic() < deadline:
            ready, _, _ = select.select([master], [], [], 1.0)
            if ready:
                try:
                    seen += os.read(master, 4096)
                except OSError:  # the process ended
                    break
        assert total in seen, seen[-500:]
        assert b"conflicts" in seen  # the bar's label
        proc.send_signal(signal.SIGINT)
        code = proc.wait(timeout=60)
        while True:
            ready, _, _ = select.select([master], [], [], 1.0)
            if not ready:
                break
            try:
                chunk = os.read(master, 4096)
            except OSError:
                break
            if not chunk:
                break
            seen += chunk
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
        os.close(master)
    text = seen.decode("utf-8", "replace")
    assert code == 130, text[-2000:]
    assert "gmaprewrite conflicts: error: interrupted" in text
    assert "Traceback" not in text
