"""Sweep output on disk: a folder of Parquet parts (one per batch) and a manifest, written atomically.

``OUT/_manifest.json`` names the format, the spec (and its SHA-256) and the batch plan;
``OUT/part-NNNNNN.parquet`` holds the rows of batch NNNNNN and, in its Parquet metadata, the spec
digest and the batch number. A part is written to a temporary name and renamed, so a part either
exists complete or not at all: on a rerun the batches that have a valid part are skipped and the
others evaluated, so no row is lost or duplicated. A part is written by whoever evaluated it — a
Dask worker that sees the folder (:func:`write_part_if_visible`), else the client — and written
again, identically, if its task is retried; the client only records which batches are done. The
folder is a Parquet dataset (``pandas.read_parquet(OUT)`` reads it; names starting with ``_`` or ``.``
are ignored by readers).

Anything else at the output path — a file, a folder that is not a sweep output, a manifest that
does not parse, a sweep of another spec, a part that does not read — is refused, never overwritten.
"""

from __future__ import annotations

import json
import re
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from origami_spring.errors import invalid
from origami_spring.io import atomic_path, atomic_write_text
from origami_spring.sweep.spec import SweepSpec

__all__ = ["FORMAT", "Store", "open_store", "ordered", "write_part", "write_part_if_visible"]

FORMAT = "origami-spring sweep 1"
MANIFEST = "_manifest.json"
_PART_RE = re.compile(r"^part-(\d{6})\.parquet$")
#: files of ours besides the parts (summary and plot written at the end).
_OWN = {MANIFEST, "_summary.json", "_tradeoff.png"}
_META_KEY = b"origami_spring.sweep"
#: temporaries of :func:`origami_spring.io.atomic_path` (a writer killed before its rename leaves one).
_TMP_RE = re.compile(r"^\.osp-[0-9a-f]{8}\.tmp$")


def part_path(folder: Path, batch: int) -> Path:
    """The part file of a batch."""
    return folder / f"part-{batch:06d}.parquet"


def write_part(folder: Path, digest: str, batch: int, table: Any) -> None:
    """Write one batch's rows atomically (the rename commits the batch; a rewrite replaces it identically)."""
    import pyarrow.parquet as pq

    meta = dict(table.schema.metadata or {})
    meta[_META_KEY] = json.dumps({"digest": digest, "batch": batch, "rows": table.num_rows}).encode()
    table = table.replace_schema_metadata(meta)
    with atomic_path(part_path(folder, batch)) as tmp:
        pq.write_table(table, tmp)


def write_part_if_visible(folder: str, digest: str, batch: int, table: Any) -> bool:
    """On a worker: write the part when ``folder`` holds this sweep's manifest (shared file system).

    Returns False (nothing written) when the folder is not visible here — a worker on another
    machine — so the caller returns the rows to the client instead.
    """
    try:
        m = json.loads((Path(folder) / MANIFEST).read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, json.JSONDecodeError):
        return False
    if not isinstance(m, dict) or m.get("format") != FORMAT or m.get("spec_digest") != digest:
        return False
    write_part(Path(folder), digest, batch, table)
    return True


def ordered(df: Any) -> Any:
    """Rows ordered by (design_id, state_id) with a fresh index (no sort when already in order)."""
    d = df["design_id"].to_numpy()
    st = df["state_id"].to_numpy()
    if len(df) < 2 or bool(np.all((d[1:] > d[:-1]) | ((d[1:] == d[:-1]) & (st[1:] > st[:-1])))):
        return df.reset_index(drop=True)
    return df.sort_values(["design_id", "state_id"], kind="stable").reset_index(drop=True)


def _refuse(path: Path, why: str) -> Exception:
    return invalid(
        "output", str(path), f"a new path or the folder of an interrupted run of the same spec ({why}; left untouched)"
    )


@dataclass
class Store:
    """An open sweep output folder; ``done`` the batches already written."""

    path: Path
    digest: str
    batches: int
    done: set[int]

    def part_path(self, batch: int) -> Path:
        return part_path(self.path, batch)

    def write_part(self, batch: int, table: Any) -> None:
        """Write one batch's rows atomically and record it done."""
        write_part(self.path, self.digest, batch, table)
        self.done.add(batch)

    def written(self, batch: int) -> None:
        """Record a batch whose part a worker wrote (checked: it exists under its final name)."""
        if not self.part_path(batch).is_file():
            raise OSError(f"part of batch {batch} missing after its task reported it written")
        self.done.add(batch)

    def read(self) -> Any:
        """All rows of the written parts as a pandas DataFrame, ordered by (design_id, state_id)."""
        import pandas as pd
        import pyarrow as pa
        import pyarrow.parquet as pq

        tables = [pq.read_table(self.part_path(b), use_threads=False) for b in sorted(self.done)]
        if not tables:
            return pd.DataFrame()
        return ordered(pa.concat_tables([t.replace_schema_metadata(None) for t in tables]).to_pandas())

    def finish(self, summary: dict[str, Any]) -> None:
        """Mark complete and write the summary (both atomically)."""
        m = json.loads((self.path / MANIFEST).read_text(encoding="utf-8"))
        m["complete"] = True
        atomic_write_text(self.path / MANIFEST, json.dumps(m, indent=2, allow_nan=False))
        atomic_write_text(self.path / "_summary.json", json.dumps(summary, indent=2, allow_nan=False))


def open_store(path: str | Path, spec: SweepSpec, batches: int, rows: int) -> Store:
    """Create the output folder, or reopen an interrupted one of the same spec (see module docstring)."""
    import pyarrow.parquet as pq

    p = Path(path)
    digest = spec.digest()
    if p.exists() and not p.is_dir():
        raise _refuse(p, "it is a file, not a sweep output folder")
    if not p.exists():
        parent = p.parent if str(p.parent) else Path(".")
        if not parent.is_dir():
            raise invalid("output", str(path), "a path inside an existing folder")
        p.mkdir()
    names = {q.name for q in p.iterdir()}
    if MANIFEST not in names:
        if names:
            raise _refuse(p, "the folder is not empty and has no sweep manifest")
        manifest = {
            "format": FORMAT,
            "spec_digest": digest,
            "spec": spec.canonical(),
            "batches": batches,
            "rows": rows,
            "complete": False,
        }
        atomic_write_text(p / MANIFEST, json.dumps(manifest, indent=2, allow_nan=False))
        return Store(p, digest, batches, set())
    try:
        m = json.loads((p / MANIFEST).read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, json.JSONDecodeError):
        raise _refuse(p, "its manifest does not parse") from None
    if not isinstance(m, dict) or m.get("format") != FORMAT:
        raise _refuse(p, "its manifest is not an origami-spring sweep manifest")
    if m.get("spec_digest") != digest or m.get("batches") != batches or m.get("rows") != rows:
        raise _refuse(p, "it holds a sweep of another spec")
    done: set[int] = set()
    for name in sorted(names - _OWN):
        match = _PART_RE.match(name)
        if name.startswith(".part-") or _TMP_RE.match(name):  # a temporary of a writer killed before its rename
            (p / name).unlink(missing_ok=True)
            continue
        if match is None:
            raise _refuse(p, f"it holds a file that is not ours ({name})")
        batch = int(match.group(1))
        try:
            meta = pq.read_metadata(p / name)
            info = json.loads((meta.metadata or {})[_META_KEY])
        except (OSError, KeyError, ValueError):
            raise _refuse(p, f"part {name} does not read as a part of this sweep") from None
        if info.get("digest") != digest or info.get("batch") != batch or info.get("rows") != meta.num_rows:
            raise _refuse(p, f"part {name} does not belong to this sweep")
        if batch >= batches:
            raise _refuse(p, f"part {name} is beyond the {batches} batches of this sweep")
        done.add(batch)
    return Store(p, digest, batches, done)
