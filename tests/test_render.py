"""Pictures and animations: images of the requested size that show the spring; glTF colours; CLI."""

from __future__ import annotations

import io
import json
import shutil
from pathlib import Path

import numpy as np
import pytest
import trimesh
from PIL import Image

from origami_spring import Design, InvalidParameterError, fold
from origami_spring.cli import main
from origami_spring.export.mesh import ribbon_colors, write_mesh
from origami_spring.viz.animate import animation_z, draw_frames, write_animation
from origami_spring.viz.backend import pyplot
from origami_spring.viz.render import caption, draw_spring, render_png, spring_bounds


def _rgb(path: Path) -> np.ndarray:
    return np.asarray(Image.open(path).convert("RGB"), dtype=np.int64)


def _has_colour(img: np.ndarray, rgb: np.ndarray, tol: int = 40) -> bool:
    return bool(np.any(np.all(np.abs(img - rgb[None, None, :3]) < tol, axis=-1)))


@pytest.mark.parametrize("name", ["IOS-4", "RIOS-6", "IOS-8"])
def test_render_png_size_and_content(tmp_path: Path, name: str) -> None:
    d = Design.from_type(name, r0_mm=10.0, cells=3)
    out = render_png(d, 0.5, tmp_path / "r.png", size_px=(900, 400))
    img = _rgb(out)
    assert img.shape == (400, 900, 3)
    # not blank; every ribbon's colour and the crease colours appear
    assert np.mean(np.any(img < 250, axis=-1)) > 0.02
    colours = ribbon_colors(d.k).astype(np.int64)
    for c in colours:
        assert _has_colour(img, c, tol=60)
    assert _has_colour(img, np.array([255, 0, 0]), tol=30) and _has_colour(img, np.array([0, 0, 255]), tol=30)


def test_render_rejects_bad_input(tmp_path: Path) -> None:
    d = Design.from_type("IOS-4", cells=1)
    with pytest.raises(InvalidParameterError, match="views"):
        render_png(d, 0.5, tmp_path / "r.png", views=["front"])
    with pytest.raises(InvalidParameterError, match="size"):
        render_png(d, 0.5, tmp_path / "r.png", size_px=(10, 10))
    with pytest.raises(InvalidParameterError, match="z"):
        render_png(d, 1.5, tmp_path / "r.png")
    with pytest.raises(InvalidParameterError, match="output"):
        render_png(d, 0.5, tmp_path / "r.jpg")


def test_gif_frames_and_twist(tmp_path: Path) -> None:
    d = Design.from_type("IOS-6", r0_mm=10.0, cells=2)
    out = write_animation(d, 0.7, tmp_path / "a.gif", frames=4, size_px=(240, 180), views=["top"])
    im = Image.open(out)
    assert im.size == (240, 180)
    assert im.n_frames == len(animation_z(0.7, 4)) == 6  # up 4, back 2
    frames = []
    for i in (0, 3):
        im.seek(i)
        frames.append(np.asarray(im.convert("RGB"), dtype=np.int64))
    assert np.mean(np.abs(frames[0] - frames[1])) > 1.0  # the spring moved (stretched and twisted)
    np.testing.assert_allclose(animation_z(0.7, 4, bounce=False), [0.0, 0.7 / 3, 1.4 / 3, 0.7])


def test_animation_frames_equal_a_figure_drawn_afresh_for_each_state() -> None:
    """The animation keeps one figure and its axes and redraws the spring on them per frame: every
    frame is pixel for pixel the figure drawn from nothing for that state (same axes box, title)."""
    d = Design.from_type("RIOS-6", r0_mm=10.0, cells=1)
    folded = fold(d, animation_z(0.7, 3, bounce=False))
    views, (w, h) = ("iso", "top"), (240, 160)
    frames = list(draw_frames(folded, lambda i: caption(folded, i), views=views, size_px=(w, h)))
    assert len(frames) == folded.z.size == 3
    plt, bounds = pyplot(), spring_bounds(folded)
    for i, frame in enumerate(frames):
        fig = plt.figure(figsize=(w / 100, h / 100), dpi=100)
        for n, view in enumerate(views):
            draw_spring(fig.add_subplot(1, 2, n + 1, projection="3d"), folded, i, view=view, bounds=bounds)
        fig.suptitle(caption(folded, i), fontsize=8)
        fig.subplots_adjust(left=0.01, right=0.99, bottom=0.02, top=0.92, wspace=0.05)
        fig.canvas.draw()
        fresh = np.asarray(fig.canvas.buffer_rgba())[:, :, :3]
        plt.close(fig)
        assert frame.shape == (h, w, 3)
        np.testing.assert_array_equal(frame, fresh)
    assert not np.array_equal(frames[0], frames[2])  # the spring moved


@pytest.mark.skipif(shutil.which("ffmpeg") is not None, reason="ffmpeg present: mp4 is written")
def test_mp4_without_ffmpeg_is_refused(tmp_path: Path) -> None:
    d = Design.from_type("IOS-4", cells=1)
    with pytest.raises(InvalidParameterError, match="ffmpeg"):
        write_animation(d, 0.5, tmp_path / "a.mp4", frames=2)
    assert not (tmp_path / "a.mp4").exists()


@pytest.mark.skipif(shutil.which("ffmpeg") is None, reason="needs ffmpeg")
def test_mp4_with_ffmpeg(tmp_path: Path) -> None:
    d = Design.from_type("IOS-4", cells=1)
    out = write_animation(d, 0.5, tmp_path / "a.mp4", frames=3, size_px=(160, 120))
    assert out.stat().st_size > 0 and b"ftyp" in out.read_bytes()[:64]


@pytest.mark.parametrize("suffix", [".glb", ".gltf"])
def test_gltf_one_mesh_and_colour_per_ribbon(tmp_path: Path, suffix: str) -> None:
    d = Design.from_type("RIOS-8", r0_mm=10.0, cells=2)
    folded = fold(d, 0.4)
    out = write_mesh(folded, tmp_path / f"m{suffix}")
    scene = trimesh.load(out, force="scene")
    assert len(scene.geometry) == d.k
    colours = {tuple(g.visual.material.baseColorFactor[:3]) for g in scene.geometry.values()}
    assert colours == {tuple(int(v) for v in c[:3]) for c in ribbon_colors(d.k)}
    # every mesh vertex is a vertex of the folded spring (the same geometry, not re-derived)
    verts = np.concatenate([g.vertices for g in scene.geometry.values()])
    gap = np.min(np.linalg.norm(verts[:, None, :] - folded.vertices_coords[0][None, :, :], axis=-1), axis=1)
    assert np.max(gap) < 1e-4
    total = sum(len(g.faces) for g in scene.geometry.values())
    assert total == folded.topology.n_faces * (2 * d.k - 2)
    if suffix == ".gltf":
        doc = json.loads(out.read_text())
        assert len(doc["materials"]) == d.k and doc["buffers"][0]["uri"].startswith("data:")


@pytest.mark.slow
def test_cli_pattern_render_animate_plot(tmp_path: Path) -> None:
    base = ["--r0", "10", "--cells", "2"]
    for suffix in (".svg", ".dxf", ".pdf", ".fold"):
        assert main(["pattern", "RIOS-4", *base, "-o", str(tmp_path / f"p{suffix}"), "--glue-tab", "--z", "0.3"]) == 0
        assert (tmp_path / f"p{suffix}").stat().st_size > 0
    doc = json.loads((tmp_path / "p.fold").read_text())
    assert doc["ospring:z"] == 0.3 and doc["ospring:glue_tab_mm"] == pytest.approx(
        0.4 * doc["ospring:design"]["side_mm"]
    )
    assert main(["pattern", "IOS-6", *base, "-o", str(tmp_path / "l.pdf"), "--paper", "letter"]) == 0
    assert main(["render", "IOS-4", *base, "--z", "0.5", "-o", str(tmp_path / "r.png"), "--size", "500x300"]) == 0
    assert Image.open(tmp_path / "r.png").size == (500, 300)
    argv = ["animate", "IOS-4", *base, "--to", "0.6", "-o", str(tmp_path / "a.gif"), "--frames", "3"]
    assert main([*argv, "--size", "200x150", "--views", "iso"]) == 0
    assert Image.open(tmp_path / "a.gif").n_frames == 4
    plot = ["plot", "IOS-4", "RIOS-6", "-q", "radius", "-q", "twist", "-q", "omega1", "-o", str(tmp_path / "q.png")]
    assert main(plot) == 0
    assert Image.open(io.BytesIO((tmp_path / "q.png").read_bytes())).size[0] > 500


@pytest.mark.parametrize(
    "argv",
    [
        ["pattern", "IOS-4", "-o", "{t}/x.FOLD"],
        ["pattern", "IOS-4", "-o", "{t}/x.png"],
        ["pattern", "IOS-4", "-o", "{t}/x.pdf", "--paper", "a3"],
        ["pattern", "IOS-4", "-o", "{t}/x.svg", "--ribbon", "2"],
        ["pattern", "IOS-4", "-o", "{t}/x.svg", "--glue-tab", "--tab-depth", "8"],
        ["pattern", "IOS-4", "-o", "{t}/x.svg", "--tab-depth", "2"],
        ["pattern", "IOS-4", "-o", "{t}/x.fold", "--z", "1"],
        ["render", "IOS-4", "--z", "0.5", "-o", "{t}/x.png", "--views", "front"],
        ["render", "IOS-4", "--z", "0.5", "-o", "{t}/x.png", "--size", "big"],
        ["animate", "IOS-4", "--to", "-0.1", "-o", "{t}/x.gif"],
        ["animate", "IOS-4", "--to", "0.5", "-o", "{t}/x.gif", "--frames", "1"],
        ["plot", "IOS-4", "-q", "volume", "-o", "{t}/x.png"],
        ["plot", "IOS-4", "--z-max", "0", "-o", "{t}/x.png"],
    ],
)
def test_cli_bad_input_exits_2(tmp_path: Path, argv: list[str], capsys: pytest.CaptureFixture[str]) -> None:
    args = [a.format(t=tmp_path) for a in argv]
    assert main(args) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("origami-spring: error: invalid")
    assert not any(p.is_file() for p in tmp_path.iterdir())
