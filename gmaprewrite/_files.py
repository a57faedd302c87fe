"""Atomic output files (private, bottom layer: imports nothing of gmaprewrite but errors).

Every file gmaprewrite writes by path — objects (``.gmap .off .obj .jba``), meshes through
meshio, pictures, counterexamples — is written to a temporary file in the target's
folder and renamed over the target with :func:`os.replace` only once it is complete.  A
full disk, a file-size limit (``ulimit -f``), an interrupt or a bug half-way leaves the
previous file as it was, and no temporary file behind.

A target that is a **symbolic link** is written *through* the link, as ``cp``, shell
redirection and most editors do: the file at the end of the links gets the new
contents (atomically, the temporary file beside it, in its own folder) and the link
stays a link (:func:`write_target`).  A dangling link creates its target; a loop of
links is refused.

Examples
--------
>>> import os, tempfile
>>> with tempfile.TemporaryDirectory() as tmp:
...     p = os.path.join(tmp, "a.txt")
...     write_text_atomic(p, "first\\n")
...     try:
...         with atomic_path(p) as t:
...             _ = t.write_text("half")
...             raise KeyboardInterrupt
...     except KeyboardInterrupt:
...         pass
...     open(p).read(), sorted(os.listdir(tmp))
('first\\n', ['a.txt'])
"""

from __future__ import annotations

import contextlib
import os
import tempfile
from collections.abc import Iterator
from pathlib import Path

from .errors import GmapRewriteError

__all__ = [
    "atomic_path",
    "check_output_path",
    "write_bytes_atomic",
    "write_target",
    "write_text_atomic",
]


def write_target(path: str | os.PathLike[str]) -> Path:
    """The file a write to *path* replaces: *path* itself, or, when *path* is a
    symbolic link, the file its links lead to (which need not exist yet: a dangling
    link is written through to its target).  A loop of links is refused.

    Examples
    --------
    >>> import os, tempfile
    >>> with tempfile.TemporaryDirectory() as tmp:
    ...     os.symlink("real.txt", os.path.join(tmp, "link.txt"))
    ...     write_target(os.path.join(tmp, "link.txt")).name
    'real.txt'
    >>> write_target("plain.txt") == Path("plain.txt")
    True
    """
    p = Path(path)
    if not p.is_symlink():
        return p
    try:
        return Path(os.path.realpath(p, strict=True))
    except FileNotFoundError:  # dangling: the write creates the file the link names
        t = Path(os.path.realpath(p))
    except OSError as exc:  # ELOOP
        raise GmapRewriteError(
            f"{p}: a symbolic link that leads to no file ({exc.strerror}); point it at a "
            "file or remove it"
        ) from None
    if t.is_symlink():  # realpath gives up on a loop without saying so
        raise GmapRewriteError(
            f"{p}: a symbolic link that leads to no file (a loop of links); point it at a "
            "file or remove it"
        )
    return t


def check_output_path(path: str | os.PathLike[str]) -> Path:
    """*path* as a :class:`~pathlib.Path`, refusing the empty name, folders and a
    path in a folder that does not exist (for a symbolic link: its target's,
    :func:`write_target`).

    Examples
    --------
    >>> check_output_path("")
    Traceback (most recent call last):
    ...
    gmaprewrite.errors.GmapRewriteError: the output file name is empty
    >>> check_output_path("no/such/folder/x.svg")
    Traceback (most recent call last):
    ...
    gmaprewrite.errors.GmapRewriteError: no/such/folder/x.svg: the folder no/such/folder does not exist
    """
    if not str(path).strip():
        raise GmapRewriteError("the output file name is empty")
    p = Path(path)
    if p.is_dir():
        raise GmapRewriteError(f"{p}: is a folder, not a file to write")
    t = write_target(p)
    folder = t.parent if str(t.parent) else Path(".")
    if not folder.is_dir():  # said plainly, not as the temporary file's OSError
        why = "is not a folder" if folder.exists() else "does not exist"
        link = f" (a symbolic link to {t})" if t != p else ""
        raise GmapRewriteError(f"{p}{link}: the folder {folder} {why}")
    return p


@contextlib.contextmanager
def atomic_path(path: str | os.PathLike[str]) -> Iterator[Path]:
    """A temporary path in the folder of *path* (of its target, when *path* is a
    symbolic link: :func:`write_target`); renamed over that file when the block ends
    normally, removed when anything (any :class:`BaseException`) escapes it."""
    p = check_output_path(path)
    t = write_target(p)
    folder = t.parent if str(t.parent) else Path(".")
    # the temporary name keeps the extension: writers that choose the format by it
    fd, tmp = tempfile.mkstemp(prefix=f".{t.name}.", suffix=f".part{p.suffix}", dir=folder)
    os.close(fd)
    try:
        yield Path(tmp)
        if t.exists():
            with contextlib.suppress(OSError):  # keep the target's permissions
                os.chmod(tmp, t.stat().st_mode & 0o7777)
        else:
            umask = os.umask(0)
            os.umask(umask)
            os.chmod(tmp, 0o666 & ~umask)
        os.replace(tmp, t)  # the link, if any, stays a link
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        raise


def write_text_atomic(path: str | os.PathLike[str], text: str) -> None:
    """Write *text* (UTF-8) to *path* atomically (see the module)."""
    with atomic_path(path) as tmp:
        tmp.write_text(text, encoding="utf-8")


def write_bytes_atomic(path: str | os.PathLike[str], data: bytes) -> None:
    """Write *data* to *path* atomically (see the module)."""
    with atomic_path(path) as tmp:
        tmp.write_bytes(data)
