"""Pictures of a segmented spring: PNG views and GIF animations, drawn with ``viz.render.draw_spring``.

The whole spring comes from :func:`~origami_spring.geometry.segmented.fold_segments` (its
:meth:`~origami_spring.geometry.segmented.SegmentedFold.folded` view); the caption gives the spec and
the total signed twist and height of the series state (geometric description, the 3D model's).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
from matplotlib.figure import Figure

from origami_spring.errors import invalid
from origami_spring.geometry.segmented import fold_segments
from origami_spring.geometry.segments import SpringDesign
from origami_spring.io import atomic_path, check_output_path
from origami_spring.mechanics.series import SeriesState, kinematic_state
from origami_spring.viz.animate import animation_z, check_fps, counted, draw_frames, write_gif_frames
from origami_spring.viz.render import VIEWS, draw_spring

__all__ = ["render_segments_png", "segments_caption", "write_segments_animation"]


def _check(views: Sequence[str], size_px: tuple[int, int]) -> tuple[int, int]:
    if not views or any(v not in VIEWS for v in views):
        raise invalid("views", list(views), "one or more of " + ", ".join(VIEWS))
    if len(size_px) != 2 or not all(isinstance(s, (int, np.integer)) and 64 <= s <= 8000 for s in size_px):
        raise invalid("size", size_px, "two integers (width, height) in pixels, each in [64, 8000]")
    return int(size_px[0]), int(size_px[1])


def segments_caption(state: SeriesState, index: int = 0) -> str:
    """One line: spec, total twist and height (geometric description) and the force when known."""
    force = state.force_N[index]
    f_text = "" if not np.isfinite(force) else f"  F = {force:.3g} N"
    return (
        f"{state.spring.name}  r0 = {state.spring.r0_mm:.4g} mm{f_text}  "
        f"twist = {np.degrees(state.twist_rad('geometric')[index]):.1f} deg  "
        f"height = {state.length_mm('geometric')[index]:.1f} mm (3D model)"
    )


def _figure(state: SeriesState, views: Sequence[str], size_px: tuple[int, int]) -> Figure:
    w, h = _check(views, size_px)
    folded = fold_segments(state.spring, state.z[:1]).folded()
    fig = plt.figure(figsize=(w / 100, h / 100), dpi=100)
    for n, view in enumerate(views):
        ax = fig.add_subplot(1, len(views), n + 1, projection="3d")
        draw_spring(ax, folded, 0, view=view)
        ax.set_title(view, fontsize=9)
    fig.suptitle(segments_caption(state), fontsize=9)
    fig.subplots_adjust(left=0.01, right=0.99, bottom=0.02, top=0.9, wspace=0.05)
    return fig


def render_segments_png(
    state: SeriesState,
    path: str | Path,
    *,
    views: Sequence[str] = ("iso", "side", "top"),
    size_px: tuple[int, int] = (1800, 720),
) -> Path:
    """PNG of the first load state of ``state`` (colour per ribbon, creases drawn), atomic."""
    p = check_output_path(path, (".png",))
    fig = _figure(state, views, size_px)
    try:
        with atomic_path(p) as tmp:
            fig.savefig(tmp, format="png", dpi=100)
    finally:
        plt.close(fig)
    return p


def write_segments_animation(
    spring: SpringDesign,
    to_z: float,
    path: str | Path,
    *,
    frames: int = 30,
    fps: float = 15.0,
    bounce: bool = True,
    views: Sequence[str] = ("iso", "top"),
    size_px: tuple[int, int] = (960, 540),
    progress: Callable[[int, int], None] | None = None,
) -> Path:
    """GIF of the kinematic stretch of ``spring`` (every segment at one z~) from 0 to ``to_z``, atomic.

    Frames are streamed to the file; ``progress(done, total)`` is called after each one.
    """
    p = check_output_path(path, (".gif",))
    check_fps(fps)
    _check(views, size_px)  # before any work (the frames are drawn lazily)
    state = kinematic_state(spring, animation_z(to_z, frames, bounce=bounce))
    folded = fold_segments(state.spring, state.z).folded()
    images = draw_frames(folded, lambda i: segments_caption(state, i), views=views, size_px=size_px)
    if progress is not None:
        images = counted(images, state.z.shape[0], progress)
    write_gif_frames(images, p, round(1000.0 / fps))  # streamed: one frame in memory
    return p
