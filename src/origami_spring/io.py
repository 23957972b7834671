"""File-edge helpers: output-path validation, atomic writes, strict JSON and report folders.

Rules kept here once for every writer: an empty path is bad input; an output never replaces an
input of the same run; a file appears under its final name only when complete; an error names the
path the user typed, never the hidden temporary file.
"""

from __future__ import annotations

import contextlib
import json
import os
import secrets
from collections.abc import Iterable, Iterator, Mapping
from pathlib import Path
from typing import Any

from origami_spring.errors import invalid

__all__ = [
    "atomic_path",
    "atomic_write_bytes",
    "atomic_write_text",
    "check_output_path",
    "column_records",
    "csv_text",
    "json_text",
    "prepare_output_folder",
    "same_file",
]


def same_file(a: str | os.PathLike[str], b: str | os.PathLike[str]) -> bool:
    """True when two paths name the same file (after resolving links and relative parts)."""
    pa, pb = Path(a), Path(b)
    with contextlib.suppress(OSError):
        if pa.exists() and pb.exists():
            return os.path.samefile(pa, pb)
    return pa.resolve() == pb.resolve()


def check_output_path(
    path: str | os.PathLike[str],
    suffixes: tuple[str, ...] | None = None,
    *,
    name: str = "output",
    inputs: Iterable[str | os.PathLike[str] | None] = (),
) -> Path:
    """``path``, validated as a file to write: a suffix among ``suffixes`` (case-insensitive; None: any),
    inside an existing writable folder, not a folder, and none of ``inputs`` (the paths this run reads).

    Raises :class:`InvalidParameterError` naming ``name``, the parameter as the user typed it (``"-o"``,
    ``"--plot"``), for an empty path, a wrong suffix, a missing or read-only folder, a folder or an input.
    """
    if not isinstance(path, (str, os.PathLike)):
        raise invalid(name, path, "a file path")
    text = os.fspath(path)
    if not text.strip():
        raise invalid(name, text, "a file path (got an empty path)")
    p = Path(text)
    if suffixes is not None and p.suffix.lower() not in suffixes:
        raise invalid(name, text, "a file name ending in " + ", ".join(suffixes))
    if not p.parent.is_dir():
        raise invalid(name, text, "a path inside an existing folder")
    if not os.access(p.parent, os.W_OK):
        raise invalid(name, text, "a path inside a writable folder")
    if p.is_dir():
        raise invalid(name, text, "a file path, not a folder")
    for source in inputs:
        if source is not None and os.fspath(source) and same_file(p, source):
            raise invalid(name, text, f"a path other than the input {os.fspath(source)!r} (it would be overwritten)")
    return p


_UMASK = os.umask(0)
os.umask(_UMASK)


@contextlib.contextmanager
def atomic_path(path: str | os.PathLike[str]) -> Iterator[Path]:
    """Yield a temporary path beside ``path``; on success it replaces ``path`` atomically.

    On any exception the temporary file is removed and ``path`` is left untouched, so no partial
    file is ever visible under the final name. The temporary name is short (``.osp-XXXXXXXX.tmp``),
    so any legal file name can be written, and an ``OSError`` names ``path``, not the temporary file.
    """
    target = Path(path)
    tmp_path = target.parent / f".osp-{secrets.token_hex(4)}.tmp"
    try:
        os.close(os.open(tmp_path, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o600))
    except OSError as exc:
        raise OSError(exc.errno, exc.strerror, os.fspath(path)) from None
    try:
        yield tmp_path
        os.chmod(tmp_path, 0o666 & ~_UMASK)  # created 0600; give the usual new-file mode
        os.replace(tmp_path, target)
    except BaseException as exc:
        with contextlib.suppress(FileNotFoundError):
            tmp_path.unlink()
        if isinstance(exc, OSError) and exc.filename == os.fspath(tmp_path):
            raise OSError(exc.errno, exc.strerror, os.fspath(path)) from None
        raise


def atomic_write_bytes(path: str | os.PathLike[str], data: bytes) -> Path:
    """Write bytes atomically; returns the final path."""
    with atomic_path(path) as tmp:
        tmp.write_bytes(data)
    return Path(path)


def atomic_write_text(path: str | os.PathLike[str], text: str) -> Path:
    """Write UTF-8 text atomically; returns the final path."""
    return atomic_write_bytes(path, text.encode("utf-8"))


def _column_values(columns: Mapping[str, Iterable[float]]) -> list[list[float | None]]:
    """Each column (name -> values, e.g. (m,) arrays) as a list of Python floats, None for NaN: a column at a time
    (numpy scalars one by one took ~5 us a value)."""
    import math

    out: list[list[float | None]] = []
    for col in columns.values():
        values = col.tolist() if hasattr(col, "tolist") else list(col)
        out.append([None if math.isnan(v) else float(v) for v in values])
    return out


def csv_text(columns: Mapping[str, Iterable[float]]) -> str:
    """CSV text of equal-length numeric columns (name -> values, e.g. (m,) arrays): a header row, then one row per
    index, 12 significant digits, an empty cell for NaN."""
    import csv
    import io

    cells = [["" if v is None else f"{v:.12g}" for v in col] for col in _column_values(columns)]
    buf = io.StringIO()
    writer = csv.writer(buf, lineterminator="\n")
    writer.writerow(list(columns))
    writer.writerows(zip(*cells, strict=True))
    return buf.getvalue()


def column_records(columns: Mapping[str, Iterable[float]]) -> list[dict[str, float | None]]:
    """The rows of equal-length numeric columns as JSON-ready records (column -> value at full precision, None
    for NaN): the rows of :func:`csv_text`."""
    names = list(columns)
    return [dict(zip(names, row, strict=True)) for row in zip(*_column_values(columns), strict=True)]


def json_text(obj: Any, *, indent: int | None = 2, name: str = "result") -> str:
    """Strict JSON (RFC 8259): a non-finite number raises instead of printing a bare ``NaN``.

    Raises
    ------
    InvalidParameterError
        ``obj`` holds NaN or infinity (named ``name``; the inputs gave a non-finite result).
    """
    try:
        return json.dumps(obj, indent=indent, allow_nan=False)
    except ValueError:
        raise invalid(name, "a non-finite number", "inputs that give finite results") from None


#: Name of the marker file a report folder carries, so a later run recognises its own output.
REPORT_MARKER = ".origami-spring-output"


def prepare_output_folder(path: str | os.PathLike[str], *, force: bool = False, name: str = "--out") -> Path:
    """Create or reuse an output folder without ever clobbering someone else's files.

    Allowed: a new folder, an empty one, or one this toolkit wrote before (it holds
    :data:`REPORT_MARKER`). Any other non-empty folder needs ``force=True``. The marker is written
    on return.
    """
    text = os.fspath(path)
    if not text.strip():
        raise invalid(name, text, "a folder path (got an empty path)")
    folder = Path(text)
    if folder.exists() and not folder.is_dir():
        raise invalid(name, text, "a folder, not a file")
    if folder.is_dir():
        ours = (folder / REPORT_MARKER).is_file()
        if not ours and any(folder.iterdir()) and not force:
            raise invalid(
                name, text, "a new or empty folder, or one written by origami-spring before (or pass --force)"
            )
    else:
        if not folder.parent.is_dir():
            raise invalid(name, text, "a folder inside an existing folder")
        folder.mkdir()
    atomic_write_text(folder / REPORT_MARKER, "written by origami-spring; safe to reuse as an output folder\n")
    return folder
