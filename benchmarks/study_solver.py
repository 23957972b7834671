"""Findings of the open solver for docs/solver.md (issue 5). Prints tables, writes one figure.

Run: ``.venv/bin/python benchmarks/study_solver.py [--out docs/figures]``

* simulated twist vs extension against the ``paper`` (Eq. 4, Table S1 lambda) and ``geometric``
  (lattice) descriptions, RMS over z~ in [z~0, 0.8], and the lambda that best maps the simulated
  length onto each description's twist;
* end force at equal z~ for the six paper types (ordering IOS-4 < IOS-6 < IOS-8, RIOS < IOS);
* max bar strain and max facet energy density at the end of the stretch, RIOS vs IOS;
* where each tie model locks (force 10x its value at z~ = 0.5) and the snap-throughs.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

from origami_spring import Design, kinematics
from origami_spring.solver import PathResult, SolverOptions, simulate
from origami_spring.solver.model import build_model
from origami_spring.solver.results import facet_fields, path_table, snap_throughs

TYPES = ("IOS-4", "RIOS-4", "IOS-6", "RIOS-6", "IOS-8", "RIOS-8")


def run(name: str, tie: str = "vertices", z_to: float = 0.8) -> tuple[PathResult, bool]:
    d = Design.from_type(name, r0_mm=10.0, cells=8)
    m = build_model(d, tie=tie)
    r = simulate(m, d.stretch_mm(z_to, m.z0, "paper"), SolverOptions(steps=50))
    return r, r.complete


def twist_description(d: Design, z: np.ndarray, z0: float, which: str) -> np.ndarray:
    zz = np.clip(z, 0.0, 0.999)
    k = kinematics(d, np.r_[z0, zz])
    t = k.twist_paper if which == "paper" else k.twist_geometric
    return np.abs(t[1:] - t[0])


def implied_lambda(r: PathResult, which: str) -> tuple[float, float]:
    """lambda minimising the RMS between |simulated twist| and a description, with its RMS (rad)."""
    d, m = r.model.design, r.model
    cols = path_table(r)
    dl = cols["length_mm"] - cols["length_mm"][0]
    tw = np.abs(cols["twist_rad"])
    best = (np.nan, np.inf)
    for lam in np.linspace(0.3, 2.5, 441):
        z = m.z0 + dl / (lam * d.l_f_mm)
        ok = z < 0.999
        if ok.sum() < 5:
            continue
        rms = float(np.sqrt(np.mean((tw[ok] - twist_description(d, z[ok], m.z0, which)) ** 2)))
        if rms < best[1]:
            best = (float(lam), rms)
    return best


def main(out: Path | None) -> None:
    results = {name: run(name) for name in TYPES}
    print("# twist vs extension (tie vertices, twist free), r0 = 10 mm, n = 8")
    print(
        f"{'type':7} {'done':5} {'z_end':>6} {'tw_sim':>7} {'tw_pap':>7} {'tw_geo':>7} {'rms_pap':>8} {'rms_geo':>8}"
        f" {'lam_pap':>8} {'lam_geo':>8}"
    )
    for name in ("IOS-4", "IOS-6", "IOS-8"):
        r, ok = results[name]
        d = r.model.design
        c = path_table(r)
        sel = (c["z"] >= r.model.z0) & (c["z"] <= 0.8 + 1e-9)
        tw = np.abs(c["twist_rad"][sel])
        tp = twist_description(d, c["z"][sel], r.model.z0, "paper")
        zg = c["z_geometric"][sel]
        g_ok = np.isfinite(zg)
        tg = twist_description(d, zg[g_ok], r.model.z0, "geometric")
        rms_p = float(np.sqrt(np.mean((tw - tp) ** 2)))
        rms_g = float(np.sqrt(np.mean((tw[g_ok] - tg) ** 2))) if g_ok.any() else float("nan")
        lp, _ = implied_lambda(r, "paper")
        lg, _ = implied_lambda(r, "geometric")
        print(
            f"{name:7} {ok!s:5} {c['z'][-1]:6.3f} {tw[-1]:7.3f} {tp[-1]:7.3f} {tg[-1] if g_ok.any() else np.nan:7.3f}"
            f" {rms_p:8.3f} {rms_g:8.3f} {lp:8.3f} {lg:8.3f}"
        )

    print("\n# end force (N) at paper z~ (tie vertices)")
    zs = (0.4, 0.5, 0.6, 0.7)
    print(
        f"{'type':7} " + " ".join(f"{'F@' + str(z):>9}" for z in zs) + f" {'maxstrain':>9} {'maxU/A':>9} {'snaps':>5}"
    )
    for name in TYPES:
        r, ok = results[name]
        c = path_table(r)
        f = np.interp(zs, c["z"], c["force_N"], right=np.nan)
        strain, dens = facet_fields(r.model, r.increments[-1].x)
        print(
            f"{name:7} " + " ".join(f"{v:9.4f}" for v in f) + f" {strain.max():9.4f} {dens.max():9.4f}"
            f" {len(snap_throughs(r)):5d}"
        )

    print("\n# locking: stretch (mm) and z~ where the force first exceeds 10x its value at z~ = 0.5")
    for name in ("IOS-4", "RIOS-4", "IOS-8"):
        for tie in ("vertices", "creases"):
            r, ok = results[name] if tie == "vertices" else run(name, tie)
            c = path_table(r)
            f05 = float(np.interp(0.5, c["z"], c["force_N"]))
            idx = np.flatnonzero(c["force_N"] > 10 * f05)
            w = np.array([i.stretch_mm for i in r.increments])
            where = f"{w[idx[0]]:7.2f} mm, z~ {c['z'][idx[0]]:.3f}" if idx.size else "no lock up to z~ 0.8"
            snaps = snap_throughs(r)
            sn = ", ".join(f"{s.stretch_mm:.1f} mm (-{s.drop_N:.2f} N)" for s in snaps[:6])
            print(f"{name:7} {tie:8} done={ok!s:5} F(0.5)={f05:.3f} N lock at {where}; snaps: {sn or 'none'}")

    if out is not None:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        out.mkdir(parents=True, exist_ok=True)
        fig, axes = plt.subplots(1, 2, figsize=(11, 4.2))
        for name, color in zip(("IOS-4", "IOS-6", "IOS-8"), ("C0", "C1", "C2"), strict=True):
            r, _ = results[name]
            d = r.model.design
            c = path_table(r)
            zz = np.linspace(r.model.z0, 0.8, 60)
            axes[0].plot(c["z"], np.abs(c["twist_rad"]), color=color, label=f"{name} simulated")
            axes[0].plot(zz, twist_description(d, zz, r.model.z0, "paper"), "--", color=color, label=f"{name} paper")
            zg = np.linspace(r.model.z0, 0.99, 60)
            zp = d.z_from_stretch(d.stretch_mm(zg, r.model.z0, "geometric"), r.model.z0, "paper")
            axes[0].plot(
                zp, twist_description(d, zg, r.model.z0, "geometric"), ":", color=color, label=f"{name} geometric"
            )
        axes[0].set(xlabel="paper extension ratio z~ (Eq. 5)", ylabel="|twist| from free state, rad", xlim=(0.2, 0.82))
        axes[0].legend(fontsize=7)
        for name in TYPES:
            r, _ = results[name]
            c = path_table(r)
            axes[1].semilogy(c["z"], np.maximum(c["force_N"], 1e-4), label=name)
        axes[1].set(xlabel="paper extension ratio z~", ylabel="end force, N (log)")
        axes[1].legend(fontsize=7)
        fig.tight_layout()
        fig.savefig(out / "solver_twist_force.png", dpi=120)
        print(f"\nwrote {out / 'solver_twist_force.png'}")


if __name__ == "__main__":
    args = sys.argv[1:]
    main(Path(args[args.index("--out") + 1]) if "--out" in args else None)
