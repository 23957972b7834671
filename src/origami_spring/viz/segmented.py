"""Pictures of a segmented spring: PNG views and GIF animations, drawn with ``viz.render.draw_spring``.

The whole spring comes from :func:`~origami_spring.geometry.segmented.fold_segments` (its
:meth:`~origami_spring.geometry.segmented.SegmentedFold.folded` view); the caption gives the spec and
the total signed twist and height of the series state (geometric description, the 3D model's).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from pathlib import Path

import numpy as np

from origami_spring.geometry.segmented import fold_segments
from origami_spring.geometry.segments import SpringDesign
from origami_spring.io import check_output_path
from origami_spring.mechanics.series import SeriesState, kinematic_state
from origami_spring.viz.animate import animation_z, check_fps, counted, draw_frames, write_gif_frames
from origami_spring.viz.backend import save_figure
from origami_spring.viz.render import check_size, check_views, panels_figure

__all__ = ["render_segments_png", "segments_caption", "write_segments_animation"]


def _check(views: Sequence[str], size_px: tuple[int, int]) -> tuple[int, int]:
    check_views(views)
    return check_size(size_px)


def segments_caption(state: SeriesState, index: int = 0) -> str:
    """One line: spec, total twist and height (geometric description) and the force when known."""
    force = state.force_N[index]
    f_text = "" if not np.isfinite(force) else f"  F = {force:.3g} N"
    return (
        f"{state.spring.name}  r0 = {state.spring.r0_mm:.4g} mm{f_text}  "
        f"twist = {np.degrees(state.twist_rad('geometric')[index]):.1f} deg  "
        f"height = {state.length_mm('geometric')[index]:.1f} mm (3D model)"
    )


def render_segments_png(
    state: SeriesState,
    path: str | Path,
    *,
    views: Sequence[str] = ("iso", "side", "top"),
    size_px: tuple[int, int] = (1800, 720),
) -> Path:
    """PNG of the first load state of ``state`` (colour per ribbon, creases drawn), atomic."""
    p = check_output_path(path, (".png",))
    size = _check(views, size_px)
    folded = fold_segments(state.spring, state.z[:1]).folded()
    return save_figure(panels_figure(folded, segments_caption(state), views, size), p, dpi=100)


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
