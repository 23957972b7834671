"""Lines of ``src/``: v0.1.0 vs now, per folder, and the modules of v0.1.0's features vs v0.1.0's own.

Lines are physical lines of the ``.py`` files (``wc -l``: code, docstrings, comments, blank lines).
v0.1.0 is read from git (commit 441ed73), now from the working tree.

"v0.1.0's features" are every module of this version except those of the features v0.1.0 did not have,
listed in :data:`NEW_FEATURES` (segmented springs and their report part, sweeps and inverse design, the
studio, sliding and friction, the FOLD reader, printable solids, folding instructions, typed CSV reading). What remains
implements v0.1.0's commands and API (some of it also serves the new features, e.g. ``--segments``
options in the picture commands; that share is not split out).

Run: ``python benchmarks/count_lines.py``.
"""

from __future__ import annotations

import subprocess
from collections import Counter
from pathlib import Path

V010_COMMIT = "441ed73"
REPO = Path(__file__).resolve().parents[1]
PACKAGE = "src/origami_spring/"

#: Modules (paths below src/origami_spring/, a trailing / for a whole folder) of features v0.1.0 did not have.
NEW_FEATURES: tuple[str, ...] = (
    "studio/",
    "sweep/",
    "cli/studio.py",
    "cli/sweep.py",
    "cli/segments.py",
    "geometry/segments.py",
    "geometry/segmented.py",
    "mechanics/series.py",
    "mechanics/series_records.py",
    "solver/segments_model.py",
    "solver/segments_series.py",
    "solver/sliding.py",
    "solver/friction.py",
    "export/segment_patterns.py",
    "report/segments_part.py",
    "report/sliding_part.py",
    "export/fold_reader.py",
    "export/solid.py",
    "export/guide.py",
    "export/instructions.py",
    "viz/segmented.py",
    "csvio.py",
)


def is_new_feature(path: str) -> bool:
    return any(path.startswith(p) if p.endswith("/") else path == p for p in NEW_FEATURES)


def v010_lines() -> dict[str, int]:
    """Lines of each ``.py`` file of v0.1.0's package, by path below src/origami_spring/."""
    names = subprocess.run(
        ["git", "-C", str(REPO), "ls-tree", "-r", "--name-only", V010_COMMIT, PACKAGE],
        check=True,
        capture_output=True,
        text=True,
    ).stdout.split()
    out = {}
    for name in names:
        if name.endswith(".py"):
            text = subprocess.run(
                ["git", "-C", str(REPO), "show", f"{V010_COMMIT}:{name}"], check=True, capture_output=True, text=True
            ).stdout
            out[name[len(PACKAGE) :]] = len(text.splitlines())
    return out


def now_lines() -> dict[str, int]:
    """Lines of each ``.py`` file of the working tree's package, by path below src/origami_spring/."""
    root = REPO / PACKAGE
    return {str(p.relative_to(root)): len(p.read_text().splitlines()) for p in sorted(root.rglob("*.py"))}


def folder(path: str) -> str:
    return path.split("/", 1)[0] + "/" if "/" in path else "(top level)"


def main() -> dict[str, int]:
    old, new = v010_lines(), now_lines()
    old_by, new_by = Counter(), Counter()
    for path, n in old.items():
        old_by[folder(path)] += n
    for path, n in new.items():
        new_by[folder(path)] += n
    print(f"{'src/origami_spring/ folder':<28} {'v0.1.0':>8} {'now':>8} {'change':>8}")
    for name in sorted(set(old_by) | set(new_by)):
        print(f"{name:<28} {old_by[name]:>8} {new_by[name]:>8} {new_by[name] - old_by[name]:>+8}")
    total_old, total_new = sum(old.values()), sum(new.values())
    print(f"{'total':<28} {total_old:>8} {total_new:>8} {total_new - total_old:>+8}")
    same = sum(n for p, n in new.items() if not is_new_feature(p))
    extra = total_new - same
    print()
    print(f"{'v0.1.0 features':<28} {total_old:>8} {same:>8} {same - total_old:>+8}")
    print(f"{'new features (NEW_FEATURES)':<28} {0:>8} {extra:>8} {extra:>+8}")
    return {"v010": total_old, "now": total_new, "now_v010_features": same}


if __name__ == "__main__":
    main()
