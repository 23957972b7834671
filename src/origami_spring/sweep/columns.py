"""Columns of a batch of sweep rows and their conversion to Arrow.

A batch is a dict of (m,) numpy arrays, one per column. Text columns (type, material, outcome,
message) take few distinct values, so the evaluators build them as :class:`Labels` — integer codes
into a tuple of strings — and they become Arrow dictionary arrays (pandas ``category`` columns)
without one Python string per row. Object arrays of strings are accepted too (dictionary-encoded).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

__all__ = ["Column", "Columns", "Labels", "columns_to_arrow"]


@dataclass(frozen=True)
class Labels:
    """A text column as codes (m,) int into ``labels``: row i reads ``labels[codes[i]]``."""

    codes: NDArray[np.int32]
    labels: tuple[str, ...]

    @staticmethod
    def of(values: NDArray[Any]) -> Labels:
        """The labels of an array of strings (sorted distinct values)."""
        uniq, codes = np.unique(np.asarray(values, dtype=str), return_inverse=True)
        return Labels(codes.astype(np.int32), tuple(str(u) for u in uniq))

    def repeat(self, times: int) -> Labels:
        """Each row repeated ``times`` times (designs -> design x state rows)."""
        return Labels(np.repeat(self.codes, times), self.labels)

    def __len__(self) -> int:
        return int(self.codes.shape[0])


Column = np.ndarray | Labels
Columns = dict[str, Column]


def columns_to_arrow(cols: Mapping[str, Column]) -> Any:
    """A pyarrow Table of the columns; NaN floats become nulls (JSON and Parquet never hold NaN).

    Text columns become dictionary arrays holding only the labels that occur (so counts of a
    pandas ``category`` column never list absent values).
    """
    import pyarrow as pa

    arrays = {}
    for name, v in cols.items():
        if isinstance(v, Labels):
            used, codes = np.unique(v.codes, return_inverse=True)
            arrays[name] = pa.DictionaryArray.from_arrays(
                pa.array(codes.astype(np.int32)), pa.array([v.labels[i] for i in used], type=pa.string())
            )
        elif v.dtype == object or v.dtype.kind == "U":
            arrays[name] = pa.array(np.asarray(v, dtype=object).tolist(), type=pa.string()).dictionary_encode()
        elif v.dtype.kind == "f":
            arrays[name] = pa.array(v, type=pa.float64(), from_pandas=True)
        else:
            arrays[name] = pa.array(v)
    return pa.table(arrays)
