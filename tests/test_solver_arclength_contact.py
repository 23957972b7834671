"""Penalty contact in the MGDCM arc-length mode (issue 5 follow-up)."""

from __future__ import annotations

import csv

import numpy as np
import pytest

from origami_spring import Design
from origami_spring.cli import main
from origami_spring.solver import SolverOptions, stretch
from origami_spring.solver.arclength import ArcLengthOptions, arclength_stretch
from origami_spring.solver.contact import interpenetrations
from origami_spring.solver.model import build_model


@pytest.mark.slow
def test_arclength_with_contact_compresses_ios4_n2_like_displacement_control() -> None:
    """IOS-4 n = 2 from z~0 = 0.242 (Table S2) by -4.2 mm (to z~ = 0.18; its free length is 6.8 mm) under
    arc-length with contact: no
    intersecting fan triangles and no hinge through flat at any increment, the end lands on the target,
    the force agrees with displacement control + contact at the same end displacement, and the
    work of the end force equals the stored energy gained (contact included) within 1 %.

    Agreement: at every displacement-control increment, |F_arc - F_disp| <= 1 % of max |F| (the
    arc-length force linearly interpolated between its neighbouring points; the interpolation error
    dominates where the force turns over 0.2 mm near the contact snap), and within 1 % of the local
    force at 90 % of the increments.
    """
    d = Design.from_type("IOS-4", cells=2)
    m = build_model(d)
    target = d.stretch_mm(0.18, m.z0, "paper")
    arc = arclength_stretch(m, target, ArcLengthOptions(steps=20, contact=True, check_contact=True))
    disp = stretch(m, target, SolverOptions(steps=20, contact=True))
    assert arc.landed and arc.path.complete
    assert abs(arc.path.increments[-1].stretch_mm - target) < 1e-6
    for inc in arc.path.increments:
        assert inc.interpenetrations == 0 and inc.hinge_pass_through == 0
        assert interpenetrations(m, inc.x).count == 0
    assert max(i.energy.contact_mJ for i in arc.path.increments) > 0
    w_arc = np.array([i.stretch_mm for i in arc.path.increments])
    f_arc = np.array([i.force_N for i in arc.path.increments])
    assert np.all(np.diff(w_arc) < 0)  # compression traced monotonically (no snap-back)
    w_d = np.array([i.stretch_mm for i in disp.increments])
    f_d = np.array([i.force_N for i in disp.increments])
    f_i = np.interp(w_d, w_arc[::-1], f_arc[::-1])
    scale = float(np.abs(f_d).max())
    assert np.all(np.abs(f_i - f_d) <= 0.01 * scale)
    rel = np.abs(f_i - f_d) / np.maximum(np.abs(f_d), 1e-12)
    assert np.mean(rel[1:] <= 0.01) >= 0.9
    assert abs(f_arc[-1] - f_d[-1]) <= 0.01 * abs(f_d[-1])
    # each point is recorded with its own active set: work of the end force = stored energy gained,
    # contact included (no jump on this path; displacement control's snaps dissipate, so only arc)
    u = np.array([i.energy.total_mJ for i in arc.path.increments])
    assert float(np.trapezoid(f_arc, w_arc)) == pytest.approx(u[-1] - u[0], rel=0.01)
    e_c = max(i.energy.contact_mJ for i in disp.increments)
    assert max(i.energy.contact_mJ for i in arc.path.increments) < 2.0 * e_c


def test_cli_arclength_accepts_contact(tmp_path) -> None:
    """`--control arclength --contact` is no longer refused: the CSV records contact energy (and, with
    --check-contact, the interpenetration count at every row, not only at the first and last)."""
    out = tmp_path / "a.csv"
    args = ["simulate", "IOS-4", "--cells", "2", "--to", "0.16", "--steps", "8", "--contact", "--check-contact"]
    assert main([*args, "--control", "arclength", "-q", "-o", str(out)]) == 0
    rows = list(csv.DictReader(out.open()))
    assert abs(float(rows[-1]["z"]) - 0.16) < 1e-9
    assert all(r["interpenetrations"] == "0" for r in rows)
    assert max(float(r["energy_contact_mJ"]) for r in rows) > 0


@pytest.mark.slow
def test_arclength_contact_records_each_point_with_its_own_active_set() -> None:
    """IOS-4 n = 2 stretched to z~ = 0.7 with contact: the recorded contact energy (evaluated after the
    trace) stays at displacement control's scale at every increment. Recording every point with the
    final active set gave 2.9e5 mJ here (pairs whose side was taken at the far end of the path).
    Interpenetrations are counted at every point (``check_contact``; by default only start and end)."""
    d = Design.from_type("IOS-4", cells=2)
    m = build_model(d)
    lam, _ = d.lambda_for_paper_description
    target = (0.7 - m.z0) * lam * d.l_f_mm
    arc = arclength_stretch(m, target, ArcLengthOptions(steps=20, contact=True, check_contact=True)).path
    disp = stretch(m, target, SolverOptions(steps=20, contact=True))
    e_arc = max(i.energy.contact_mJ for i in arc.increments)
    e_disp = max(i.energy.contact_mJ for i in disp.increments)
    assert 0.0 < e_arc < 2.0 * e_disp
    assert all(i.interpenetrations == 0 for i in arc.increments)
