"""Typed, column-wise CSV reading for measured curves, bounded in size and memory.

The header is read and checked first (named columns present, no oversized field), then the file
size against :data:`MAX_CSV_BYTES` and the row count (constant memory), and only then are the
wanted columns parsed by pyarrow, ~4 MiB of whole lines at a time, into float64 arrays allocated
once (never a list of Python rows, never the whole file in memory). Peak memory is 8 bytes per
value of each kept column plus a few 4 MB blocks (``benchmarks/bench_fit_memory.py`` prints it).
"""

from __future__ import annotations

import os
from collections.abc import Iterator
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

if TYPE_CHECKING:
    import pyarrow as pa

from origami_spring.errors import invalid

__all__ = [
    "MAX_CSV_BYTES",
    "MAX_FIELD_BYTES",
    "MAX_FIT_POINTS",
    "MAX_HEADER_BYTES",
    "count_lines",
    "read_float_columns",
    "read_header",
]

#: Largest CSV accepted, bytes: the columns are streamed (memory 8 bytes a kept value, not the file's
#: size), so this bounds only the parse time (~1 s per 100 MB); 10^7 rows of two columns at full
#: float precision (~45 bytes a row) fit.
MAX_CSV_BYTES = 512 * 1024 * 1024
#: Most points of one fit (data rows of its CSV, counted before parsing): the fit holds 32 bytes a
#: point besides the data and makes 2-4 passes of ~1.2 us a point in tension; 10^7 points take
#: ~40 s at ~2.6x the file size of peak memory on a 2-core machine (benchmarks/bench_fit_memory.py).
MAX_FIT_POINTS = 10_000_000
#: Longest header line, bytes (a header is a few column names).
MAX_HEADER_BYTES = 64 * 1024
#: Longest single field, bytes (a number is at most a few dozen characters).
MAX_FIELD_BYTES = 1024
#: Longest record line, bytes (a few fields of a few dozen characters; bounds the memory of one line).
MAX_LINE_BYTES = 1 << 20
#: Bytes parsed at a time (whole lines, ~4 MiB): the memory of the read besides the arrays.
_BLOCK_BYTES = 1 << 22


def read_header(path: Path, name: str = "data") -> list[str]:
    """The header's column names, read from at most :data:`MAX_HEADER_BYTES` of the file."""
    try:
        with open(path, "rb") as fh:
            head = fh.read(MAX_HEADER_BYTES + 1)
    except OSError as exc:
        raise OSError(exc.errno, exc.strerror, os.fspath(path)) from None
    if head.startswith(b"\xef\xbb\xbf"):
        head = head[3:]
    line, newline, _ = head.partition(b"\n")
    if not newline and len(head) > MAX_HEADER_BYTES:
        raise invalid(name, f"{path.name}: a first line over {MAX_HEADER_BYTES} bytes", "a CSV with a short header")
    try:
        text = line.decode("utf-8").rstrip("\r")
    except UnicodeDecodeError:
        raise invalid(name, str(path), "a UTF-8 text CSV file") from None
    cols = [c.strip().strip('"') for c in text.split(",")]
    if any(len(c) > MAX_FIELD_BYTES for c in cols):
        raise invalid(name, f"{path.name}: a header field over {MAX_FIELD_BYTES} bytes", "short column names")
    return cols


def count_lines(path: Path) -> int:
    """Number of line ends in ``path``, read in 1 MiB blocks (constant memory, ~0.1 s per 100 MB)."""
    n = 0
    last = b"\n"
    with path.open("rb") as fh:
        while block := fh.read(1 << 20):
            n += block.count(b"\n")
            last = block[-1:]
    return n + (last != b"\n")


def read_float_columns(
    path: str | os.PathLike[str], columns: tuple[str, ...], *, name: str = "data", max_rows: int | None = None
) -> dict[str, NDArray[np.float64]]:
    """Read the named columns of a CSV file as finite float64 arrays, shape (N,) each.

    The rows are counted first (constant memory), the arrays allocated once, and the file is then
    parsed by pyarrow in blocks of whole lines (~4 MiB, the header line prepended) straight into
    them, so the peak memory is the arrays (8 bytes a value) plus a block, whatever the file's size.

    ``path`` is a UTF-8, comma-separated file with one header row and one record per line;
    ``columns`` must all be in the header (other columns are skipped unparsed); ``name`` is the
    parameter as the user typed it, named in errors; a file with more than ``max_rows`` data lines
    is refused before anything is parsed (it costs neither the parse nor its memory).

    Raises :class:`InvalidParameterError` for missing columns, a file over :data:`MAX_CSV_BYTES`, a
    field over :data:`MAX_FIELD_BYTES` or a cell that is not a finite number (naming the line and
    column), ``OSError`` (naming ``path``) when the file cannot be read.
    """
    p = Path(path)
    if not p.is_file():
        raise invalid(name, os.fspath(path), "an existing CSV file")
    header = read_header(p, name)
    if not any(header):
        raise invalid(name, str(p), "a CSV with a header row naming " + " and ".join(columns))
    missing = [c for c in columns if c not in header]
    if missing:
        raise invalid(name, f"{p.name} with columns {','.join(header)}", "a CSV with columns " + ", ".join(columns))
    size = p.stat().st_size
    if size > MAX_CSV_BYTES:
        raise invalid(name, f"{p.name} ({size / 2**20:.0f} MiB)", f"a CSV of at most {MAX_CSV_BYTES // 2**20} MiB")
    rows = max(count_lines(p) - 1, 0)
    if max_rows is not None and rows > max_rows:
        raise invalid(name, f"{p.name} ({rows} rows)", f"at most {max_rows} points (thin the curve)")
    out = {c: np.empty(rows) for c in columns}
    at = 0
    for line, text in _blocks(p, header, name):
        n = 0
        for col, values in _parse(text, columns, p.name, name, line).items():
            n = values.size
            if at + n > rows:
                raise invalid(name, p.name, "a CSV with one record per line (newline line ends)")
            out[col][at : at + n] = values
        at += n
    return {c: out[c][:at] for c in columns}


def _blocks(p: Path, names: list[str], name: str) -> Iterator[tuple[int, bytes]]:
    """(line number of the block's first record, the header + whole lines, ~:data:`_BLOCK_BYTES`).

    The header is the names as :func:`read_header` read them (spaces and quotes trimmed).
    """
    header = (",".join(names) + "\n").encode("utf-8")
    with p.open("rb") as fh:
        fh.readline(MAX_HEADER_BYTES + 1)
        line = 2
        while block := fh.read(_BLOCK_BYTES):
            if not block.endswith(b"\n"):
                rest = fh.readline(MAX_LINE_BYTES + 1)
                if len(rest) > MAX_LINE_BYTES:
                    raise invalid(name, f"{p.name}: a line over {MAX_LINE_BYTES} bytes", "a CSV of short records")
                block += rest
            yield line, header + block
            line += block.count(b"\n")


def _parse(text: bytes, columns: tuple[str, ...], file: str, name: str, line: int) -> dict[str, NDArray[np.float64]]:
    """The named columns of one block (header + records from ``line`` on) as finite float64 arrays.

    pyarrow's typed parser first; a block it refuses (spaces, text) is read as text, trimmed and
    converted, or its first bad cell is named.
    """
    import pyarrow as pa
    from pyarrow import csv as pacsv

    def table(kind: pa.DataType) -> pa.Table:
        convert = pacsv.ConvertOptions(
            column_types={c: kind for c in columns}, include_columns=list(columns), strings_can_be_null=False
        )
        read = pacsv.ReadOptions(block_size=len(text) + 1, use_threads=False)
        parse = pacsv.ParseOptions(newlines_in_values=False)
        return pacsv.read_csv(pa.py_buffer(text), read_options=read, parse_options=parse, convert_options=convert)

    try:
        floats = table(pa.float64())
    except (pa.ArrowInvalid, pa.ArrowKeyError) as exc:
        if "CSV conversion error" not in str(exc) and "In CSV column" not in str(exc):
            first = " ".join(str(exc).split())[:200]
            raise invalid(name, file, f"a CSV with the same number of fields on every line ({first})") from None
        try:
            strings = table(pa.string())
        except pa.ArrowInvalid:  # not UTF-8 text: name the line of the first undecodable byte
            try:
                text.decode("utf-8")
                bad_line = line
            except UnicodeDecodeError as err:
                bad_line = line - 1 + text[: err.start].count(b"\n")
            raise invalid(name, f"{file} line {bad_line}", "a UTF-8 text CSV file") from None
        return {c: _diagnose(strings.column(c), file, c, name, line - 2) for c in columns}
    return {c: _typed(floats.column(c), file, c, name, line - 2) for c in columns}


def _typed(cells: pa.ChunkedArray, file: str, col: str, name: str, offset: int) -> NDArray[np.float64]:
    """A float64 block as a finite array, or raise naming the first empty or non-finite cell."""
    values = np.asarray(cells.to_numpy(zero_copy_only=False), dtype=np.float64)
    if not np.isfinite(values).all():
        bad = int(np.flatnonzero(~np.isfinite(values))[0])
        if not cells[bad].is_valid:
            raise invalid(name, f"{file} line {offset + bad + 2} column {col}: ''", "a number")
        raise invalid(name, f"{file} line {offset + bad + 2} column {col}: {float(values[bad])!r}", "a finite number")
    return values


def _diagnose(text: pa.ChunkedArray, file: str, col: str, name: str, offset: int) -> NDArray[np.float64]:
    """The slow path, for a block the typed parser refused: trim spaces and convert, or raise naming
    the first bad cell (an oversized field gives one line, never a parser traceback); ``offset`` rows
    of the file precede the block."""
    import pyarrow as pa
    import pyarrow.compute as pc

    lengths = pc.utf8_length(text).to_numpy(zero_copy_only=False)
    if lengths.size and int(lengths.max()) > MAX_FIELD_BYTES:
        row = int(np.argmax(lengths))
        raise invalid(
            name, f"{file} line {offset + row + 2} column {col}: a field of {int(lengths.max())} bytes", "a number"
        )
    trimmed = pc.utf8_trim_whitespace(text)
    blank = pc.equal(trimmed, "").to_numpy(zero_copy_only=False)
    try:
        values = pc.cast(trimmed, pa.float64()).to_numpy(zero_copy_only=False)
    except (pa.ArrowInvalid, pa.ArrowNotImplementedError):
        values = None
    if values is None or blank.any() or not np.isfinite(values).all():
        if values is not None:
            bad = int(np.flatnonzero(blank | ~np.isfinite(values))[0])
        else:
            bad = next((i for i, c in enumerate(trimmed.to_pylist()) if not _finite_number(c)), 0)
        cell = text[bad].as_py()
        what = "a number" if values is None or blank[bad] else "a finite number"
        raise invalid(name, f"{file} line {offset + bad + 2} column {col}: {cell!r}", what)
    return np.asarray(values, dtype=np.float64)


def _finite_number(cell: str) -> bool:
    """Whether a trimmed text cell is a finite number (Python's float syntax)."""
    try:
        return cell != "" and bool(np.isfinite(float(cell)))
    except ValueError:
        return False
