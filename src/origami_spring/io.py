"""File-edge helpers: atomic writes and output-path validation."""

from __future__ import annotations

import contextlib
import os
import tempfile
from collections.abc import Iterator
from pathlib import Path

from origami_spring.errors import invalid

__all__ = ["atomic_path", "atomic_write_bytes", "atomic_write_text", "check_output_path"]


def check_output_path(path: str | os.PathLike[str], suffixes: tuple[str, ...] | None = None) -> Path:
    """Validate an output path: a supported suffix (case-insensitive) and a writable folder."""
    p = Path(path)
    if suffixes is not None and p.suffix.lower() not in suffixes:
        raise invalid("output", str(path), "a file name ending in " + ", ".join(suffixes))
    folder = p.parent if str(p.parent) else Path(".")
    if not folder.is_dir():
        raise invalid("output", str(path), "a path inside an existing folder")
    if not os.access(folder, os.W_OK):
        raise invalid("output", str(path), "a path inside a writable folder")
    if p.is_dir():
        raise invalid("output", str(path), "a file path, not a folder")
    return p


_UMASK = os.umask(0)
os.umask(_UMASK)


@contextlib.contextmanager
def atomic_path(path: str | os.PathLike[str]) -> Iterator[Path]:
    """Yield a temporary path beside ``path``; on success it replaces ``path`` atomically.

    On any exception the temporary file is removed and ``path`` is left untouched, so no partial
    file is ever visible under the final name.
    """
    target = Path(path)
    fd, tmp = tempfile.mkstemp(prefix=f".{target.name}.", suffix=target.suffix, dir=target.parent or ".")
    os.close(fd)
    tmp_path = Path(tmp)
    try:
        yield tmp_path
        os.chmod(tmp_path, 0o666 & ~_UMASK)  # mkstemp makes 0600; give the usual new-file mode
        os.replace(tmp_path, target)
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            tmp_path.unlink()
        raise


def atomic_write_bytes(path: str | os.PathLike[str], data: bytes) -> Path:
    """Write bytes atomically; returns the final path."""
    with atomic_path(path) as tmp:
        tmp.write_bytes(data)
    return Path(path)


def atomic_write_text(path: str | os.PathLike[str], text: str) -> Path:
    """Write UTF-8 text atomically; returns the final path."""
    return atomic_write_bytes(path, text.encode("utf-8"))
