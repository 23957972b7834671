"""``simulate --segments``: the one-chirality multi-segment model against the uniform model and the series model."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from origami_spring import Design
from origami_spring.cli import main
from origami_spring.geometry.segments import SpringDesign
from origami_spring.solver import SolverOptions, stretch
from origami_spring.solver.model import BENDING, SECONDARY_FOLD, build_model
from origami_spring.solver.segments_model import build_segments_model, series_at_extension

STRETCH_MM = 6.0


def test_one_segment_model_is_the_uniform_model() -> None:
    a = build_segments_model(SpringDesign.from_spec("RIOS-4:2"))
    b = build_model(Design.from_type("RIOS-4", cells=2))
    np.testing.assert_allclose(a.x0, b.x0, atol=1e-12)
    np.testing.assert_allclose(a.hinges.rest_angle, b.hinges.rest_angle, atol=1e-9)
    assert np.array_equal(a.hinge_kind, b.hinge_kind) and a.z0 == b.z0


def test_secondary_fold_hinges_only_in_rios_segment_facets() -> None:
    spring = SpringDesign.from_spec("IOS-4:1,RIOS-4:1,IOS-4:1")
    m = build_segments_model(spring)
    k = spring.k
    fan = m.hinge_kind[-m.facet_nodes.shape[0] * 2 * k :].reshape(-1, 2 * k)
    rigid = np.repeat([False, True, False], 2 * k)
    assert np.all(fan[rigid][:, [0, k]] == SECONDARY_FOLD)
    assert np.all(fan[~rigid] == BENDING)
    bend = m.hinge_kind == BENDING
    assert np.all(m.hinges.stiffness_per_length[bend] == m.stiffness.bending_N_per_rad)


def _twist_error(spec: str) -> tuple[float, float, float]:
    spring = SpringDesign.from_spec(spec)
    r = stretch(build_segments_model(spring), STRETCH_MM, SolverOptions(steps=6))
    assert r.complete
    last = r.increments[-1]
    model, _ = series_at_extension(spring, last.stretch_mm)
    return abs(last.twist_rad - model) / abs(model), last.twist_rad, last.force_N


@pytest.fixture(scope="module")
def uniform_tolerance() -> float:
    """The relative twist error of the uniform solver against the model (RIOS-4 and IOS-4, n = 2, 6 mm)."""
    return max(_twist_error(spec)[0] for spec in ("RIOS-4:2", "IOS-4:2"))


def test_mixed_spring_converges_mirrors_and_follows_the_series_twist(uniform_tolerance: float) -> None:
    err, twist, force = _twist_error("RIOS-4:1,IOS-4:1")
    _, twist_left, force_left = _twist_error("RIOS-4:1:left,IOS-4:1:left")
    assert twist > 0 and twist_left == pytest.approx(-twist, rel=1e-9) and force_left == pytest.approx(force, rel=1e-9)
    # measured: uniform 0.20-0.23, mixed 0.27-0.34 (docs/segments.md): the mixed model misses the
    # series twist by more than the uniform solver misses the uniform model, so the bound is 1.6x it
    assert err < 1.6 * uniform_tolerance


def test_chirality_flip_is_refused_with_one_line(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "x.csv"
    code = main(["simulate", "--segments", "IOS-4:2:right,IOS-4:2:left", "--stretch", "5", "-o", str(out), "-q"])
    err = capsys.readouterr().err
    assert code == 2 and len(err.strip().splitlines()) == 1 and "chirality" in err and not out.exists()
