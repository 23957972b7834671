"""Compact binary for the page: a small JSON header followed by little-endian typed arrays.

Layout: ``uint32 n`` (header length, bytes), ``n`` bytes of UTF-8 JSON (space-padded to a multiple of
4), then the arrays back to back, each starting at a multiple of 4. The header's ``arrays`` lists
``{"name", "dtype", "shape", "offset"}`` (offset from the first array byte), so JavaScript views
each one as a ``Float32Array``/``Int32Array``/``Uint8Array`` without copying.
"""

from __future__ import annotations

import json
import struct
from typing import Any

import numpy as np
from numpy.typing import NDArray

__all__ = ["DTYPES", "pack", "unpack"]

#: numpy dtype -> the name the page maps to a typed array.
DTYPES: dict[str, str] = {"float32": "float32", "int32": "int32", "uint8": "uint8"}


def pack(header: dict[str, Any], arrays: dict[str, NDArray[Any]]) -> bytes:
    """Pack ``arrays`` (float32, int32 or uint8, any shape) after ``header`` (JSON-ready, no NaN)."""
    entries: list[dict[str, Any]] = []
    chunks: list[bytes] = []
    offset = 0
    for name, arr in arrays.items():
        a = np.ascontiguousarray(arr)
        if a.dtype.name not in DTYPES:
            raise TypeError(f"array {name} has dtype {a.dtype}; allowed: {', '.join(DTYPES)}")
        raw = a.astype(a.dtype.newbyteorder("<"), copy=False).tobytes()
        entries.append({"name": name, "dtype": a.dtype.name, "shape": list(a.shape), "offset": offset})
        pad = (-len(raw)) % 4
        chunks.append(raw + b"\0" * pad)
        offset += len(raw) + pad
    text = json.dumps({**header, "arrays": entries}, allow_nan=False, separators=(",", ":")).encode()
    text += b" " * ((-len(text)) % 4)
    return struct.pack("<I", len(text)) + text + b"".join(chunks)


def unpack(data: bytes) -> tuple[dict[str, Any], dict[str, NDArray[Any]]]:
    """Inverse of :func:`pack` (used by the tests and the benchmark)."""
    (n,) = struct.unpack_from("<I", data, 0)
    header = json.loads(data[4 : 4 + n])
    base = 4 + n
    arrays: dict[str, NDArray[Any]] = {}
    for e in header["arrays"]:
        dtype = np.dtype(e["dtype"]).newbyteorder("<")
        count = int(np.prod(e["shape"])) if e["shape"] else 1
        arrays[e["name"]] = np.frombuffer(data, dtype=dtype, count=count, offset=base + e["offset"]).reshape(e["shape"])
    return header, arrays
