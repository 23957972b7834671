"""Animations of the stretch-twist motion: GIF (Pillow), MP4 where ffmpeg is on the PATH.

Frames are drawn by :func:`~origami_spring.viz.render.add_spring_artists` from one call of
:func:`~origami_spring.geometry.folded.fold` over all frame z~ values (the same geometry as every other
picture), with fixed axes so that the extension and the twist of the top facet (the black radius
lines) are seen. By default the spring stretches from z~ = 0 to the chosen z~ and returns.
"""

from __future__ import annotations

import shutil
from collections.abc import Callable, Iterator, Sequence
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from origami_spring.errors import invalid
from origami_spring.geometry.design import Design, check_design
from origami_spring.geometry.folded import FoldedSpring, fold
from origami_spring.geometry.kinematics import check_z
from origami_spring.io import atomic_path, check_output_path
from origami_spring.ranges import check_number
from origami_spring.viz.backend import pyplot
from origami_spring.viz.render import (
    add_spring_artists,
    caption,
    check_size,
    check_views,
    set_spring_axes,
    spring_bounds,
)

if TYPE_CHECKING:
    from matplotlib.artist import Artist
    from mpl_toolkits.mplot3d import Axes3D

__all__ = ["ANIMATION_FORMATS", "MAX_FRAMES", "animation_z", "iter_frames", "write_animation", "write_gif_frames"]

#: Supported suffixes.
ANIMATION_FORMATS: tuple[str, ...] = (".gif", ".mp4")


#: Most frames on the way up (the return adds as many): a 960x540 frame of two views is drawn and
#: encoded in ~0.15 s of CPU (benchmarks/bench_animate.py; ~0.45 s wall on a loaded machine,
#: benchmarks/bench_limits.py), so the limit is one to four minutes of drawing, with a progress
#: display; memory stays one frame (frames are streamed to the encoder).
MAX_FRAMES = 300


def animation_z(to_z: float, frames: int, *, bounce: bool = True, from_z: float = 0.0) -> NDArray[np.float64]:
    """(m,) float: z~ of each frame, ``from_z`` -> ``to_z`` (and back when ``bounce``)."""
    lo, hi = (float(v) for v in check_z([from_z, to_z], "to"))
    if isinstance(frames, bool) or not isinstance(frames, (int, np.integer)) or not 2 <= frames <= MAX_FRAMES:
        raise invalid("frames", frames, f"an integer in [2, {MAX_FRAMES}]")
    up = np.linspace(lo, hi, int(frames))
    return np.concatenate([up, up[-2:0:-1]]) if bounce else up


def iter_frames(
    design: Design,
    z: Sequence[float] | NDArray[np.float64],
    *,
    views: Sequence[str] = ("iso", "top"),
    size_px: tuple[int, int] = (960, 540),
) -> Iterator[NDArray[np.uint8]]:
    """Yield each frame as an (height, width, 3) uint8 RGB array, exactly ``size_px`` pixels."""
    folded = fold(design, np.asarray(z, dtype=np.float64))
    return draw_frames(folded, lambda i: caption(folded, i), views=views, size_px=size_px)


def draw_frames(
    folded: FoldedSpring,
    title: Callable[[int], str],
    *,
    views: Sequence[str] = ("iso", "top"),
    size_px: tuple[int, int] = (960, 540),
) -> Iterator[NDArray[np.uint8]]:
    """Frames of every state of ``folded`` (uniform or segmented) as (height, width, 3) uint8 RGB.

    One figure and its 3D axes are made once (memory of one frame) and drawn once without the spring
    (their limits are the fixed ``bounds``, so the panes, ticks and labels are the same in every frame);
    for each frame that picture is restored and only the spring's artists, drawn again at that state,
    and the caption ``title(i)`` are painted on it, in the order a full draw of the figure paints them.
    """
    from matplotlib.collections import Collection
    from matplotlib.lines import Line2D
    from mpl_toolkits.mplot3d.art3d import Line3DCollection, Poly3DCollection

    check_views(views)
    w, h = check_size(size_px)
    bounds = spring_bounds(folded)
    dpi = 100
    plt = pyplot()
    fig = plt.figure(figsize=(w / dpi, h / dpi), dpi=dpi)

    def spring_artists(ax: Axes3D) -> list[Artist]:
        """The artists add_spring_artists added to ``ax``, in the axes' drawing order (zorder, then insertion)."""
        return sorted(
            (a for a in ax.get_children() if isinstance(a, (Collection, Line2D))), key=lambda a: a.get_zorder()
        )

    try:
        axes = [fig.add_subplot(1, len(views), n + 1, projection="3d") for n in range(len(views))]
        fig.subplots_adjust(left=0.01, right=0.99, bottom=0.02, top=0.92, wspace=0.05)
        for ax, view in zip(axes, views, strict=True):
            set_spring_axes(ax, bounds, view)
        fig.canvas.draw()
        background = fig.canvas.copy_from_bbox(fig.bbox)
        renderer = fig.canvas.get_renderer()
        for i in range(folded.z.size):
            fig.canvas.restore_region(background)
            for ax in axes:
                for artist in spring_artists(ax):
                    artist.remove()
                add_spring_artists(ax, folded, i)
                for artist in spring_artists(ax):
                    if isinstance(artist, (Poly3DCollection, Line3DCollection)):
                        artist.do_3d_projection()  # what Axes3D.draw does before drawing a collection
                    artist.draw(renderer)
            fig.suptitle(title(i), fontsize=8).draw(renderer)
            rgba = np.asarray(fig.canvas.buffer_rgba())
            yield np.ascontiguousarray(rgba[:, :, :3])
    finally:
        plt.close(fig)


def check_fps(fps: float) -> float:
    """Frames per second in [0.5, 60], else :class:`InvalidParameterError`."""
    return check_number("fps", fps, (0.5, 60.0), "a number of frames per second")


def write_animation(
    design: Design,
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
    """Write the stretch from z~ = 0 to ``to_z`` as ``.gif`` or ``.mp4`` (ffmpeg needed), atomically.

    Parameters
    ----------
    frames : frames on the way up (the way back adds ``frames - 2`` when ``bounce``).
    fps : frames per second (0.5 ... 60).
    progress : ``progress(done, total)`` after each frame is encoded (a 960x540 frame takes ~0.15-0.45 s).

    Frames are streamed to the encoder (GIF: written one by one; MP4: piped to ffmpeg), so memory
    does not grow with ``frames``.
    """
    design = check_design(design)
    p = check_output_path(path, ANIMATION_FORMATS)
    check_fps(fps)
    check_views(views)
    check_size(size_px)
    ffmpeg = shutil.which("ffmpeg")
    if p.suffix.lower() == ".mp4" and ffmpeg is None:
        raise invalid("output", str(path), "a .gif file (ffmpeg is not on the PATH, so .mp4 cannot be written)")
    zs = animation_z(to_z, frames, bounce=bounce)
    images = iter_frames(design, zs, views=views, size_px=size_px)
    if progress is not None:
        images = counted(images, zs.size, progress)
    if p.suffix.lower() == ".gif":
        return write_gif_frames(images, p, round(1000.0 / fps))
    return _write_mp4(images, p, fps, size_px, str(ffmpeg))


def counted(
    images: Iterator[NDArray[np.uint8]], total: int, progress: Callable[[int, int], None]
) -> Iterator[NDArray[np.uint8]]:
    """``images`` unchanged, calling ``progress(done, total)`` after each one is consumed."""
    for i, rgb in enumerate(images):
        yield rgb
        progress(i + 1, total)


def write_gif_frames(images: Iterator[NDArray[np.uint8]], path: Path, duration_ms: int) -> Path:
    """Stream frames into an animated GIF: each frame is palettised and written as it is drawn (its
    own local colour table), so memory stays one frame whatever the frame count (Pillow's
    ``save_all`` holds every frame until the end). Uses Pillow's documented ``getheader``/``getdata``.
    """
    from PIL import GifImagePlugin, Image

    with atomic_path(path) as tmp, open(tmp, "wb") as fh:
        first = True
        for rgb in images:
            pic = Image.fromarray(rgb).convert("P", palette=Image.Palette.ADAPTIVE, colors=255)
            if first:
                header, _ = GifImagePlugin.getheader(pic, info={"loop": 0, "duration": duration_ms})
                fh.write(b"".join(header))
                first = False
            for chunk in GifImagePlugin.getdata(pic, duration=duration_ms, disposal=1, include_color_table=True):
                fh.write(chunk)
        fh.write(b";")
    return path


def _write_mp4(
    images: Iterator[NDArray[np.uint8]], path: Path, fps: float, size_px: tuple[int, int], ffmpeg: str
) -> Path:
    """Pipe raw RGB frames to ffmpeg (H.264, yuv420p so that every player opens it)."""
    import subprocess

    w, h = size_px
    with atomic_path(path) as tmp:
        cmd = [
            ffmpeg, "-y", "-loglevel", "error", "-f", "rawvideo", "-pix_fmt", "rgb24", "-s", f"{w}x{h}",
            "-r", f"{fps:g}", "-i", "-", "-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2", "-pix_fmt", "yuv420p",
            "-vcodec", "libx264", "-f", "mp4", str(tmp),
        ]  # fmt: skip
        proc = subprocess.Popen(cmd, stdin=subprocess.PIPE)
        assert proc.stdin is not None
        for rgb in images:
            proc.stdin.write(rgb.tobytes())
        proc.stdin.close()
        if proc.wait() != 0:
            raise OSError(f"ffmpeg failed with status {proc.returncode}")
    return path
