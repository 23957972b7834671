"""Sweep specifications: the TOML file of ``origami-spring sweep``, parsed and validated once.

A spec names parameter ranges (``[parameters]``), how they are sampled (``[sweep] sampler`` grid,
random or Latin hypercube with a seed), the states (``[states]``: z~, or stretch from the free state
z~0 in mm, or length in mm, Eq. 5), the outputs and the evaluator (``model`` or ``simulate``).
Every key is checked: an unknown key, an empty range or a non-finite number is an
:class:`~origami_spring.errors.InvalidParameterError` naming the key as written in the file.
See ``docs/sweep.md`` for the format.
"""

from __future__ import annotations

import hashlib
import json
import math
import tomllib
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

from origami_spring.errors import invalid
from origami_spring.geometry.design import DESCRIPTIONS, SIZE_RANGE_MM, Material, parse_type
from origami_spring.geometry.design import MAX_CELLS as DESIGN_MAX_CELLS

__all__ = [
    "EVALUATORS",
    "MAX_CELLS",
    "MAX_DESIGNS",
    "MAX_ROWS",
    "MAX_SIMULATE_CELLS",
    "MAX_SIMULATE_DESIGNS",
    "MAX_STATES",
    "MODEL_OUTPUTS",
    "SAMPLERS",
    "SIMULATE_OUTPUTS",
    "STATE_KINDS",
    "Interval",
    "MechanicsSpec",
    "Parameter",
    "SimulateSpec",
    "SweepSpec",
    "load_spec",
    "parse_spec",
]

EVALUATORS: tuple[str, ...] = ("model", "simulate")
SAMPLERS: tuple[str, ...] = ("grid", "random", "lhs")
#: z: extension ratio z~; stretch_mm: displacement from the free state z~0, mm; length_mm: z of Eq. 5, mm.
STATE_KINDS: tuple[str, ...] = ("z", "stretch_mm", "length_mm")

#: Outputs of the ``model`` evaluator (angles rad, lengths mm, force N, energy mJ, mass g).
MODEL_OUTPUTS: tuple[str, ...] = (
    "radius_mm",
    "diameter_mm",
    "twist_rad",
    "twist_from_free_rad",
    "length_mm",
    "stretch_mm",
    "force_N",
    "stiffness_N_per_mm",
    "energy_mJ",
    "mass_g",
)
#: Outputs of the ``simulate`` evaluator (bar-and-hinge solver; strain dimensionless).
SIMULATE_OUTPUTS: tuple[str, ...] = (
    "force_N",
    "twist_from_free_rad",
    "length_mm",
    "stretch_mm",
    "max_strain",
    "interpenetrations",
)

# Limits, from the measured cost on the 2-core reference machine (docs/sweep.md, bench_sweep.py):
#: the model evaluates ~4e5 rows/s per core with every output, so 1e7 rows take ~15 s on 2 cores
#: and ~1.5 GB of columns.
MAX_ROWS: int = 10_000_000
#: designs of one sweep (the design table itself is held in memory by the client).
MAX_DESIGNS: int = 1_000_000
#: states per design.
MAX_STATES: int = 10_000
#: cells of a model design: the design's own limit (as ``origami-spring shape --cells``).
MAX_CELLS: int = DESIGN_MAX_CELLS
#: the solver takes 0.2-0.5 s per one-cell design with 10 steps and grows with cells: 2000 designs
#: of a few cells is about an hour on 2 cores.
MAX_SIMULATE_DESIGNS: int = 2_000
#: cells of a design given to the solver.
MAX_SIMULATE_CELLS: int = 16
#: states per design of the ``simulate`` evaluator.
MAX_SIMULATE_STATES: int = 1_000
#: largest r0 / side, mm: the design's own limit (as the CLI's --r0).
MAX_SIZE_MM: float = SIZE_RANGE_MM[1]
#: largest samples of a random / LHS sampler and count of a range.
MAX_SAMPLES: int = MAX_DESIGNS

_TOP_KEYS = {"sweep", "parameters", "states", "outputs", "mechanics", "materials", "simulate"}
_SWEEP_KEYS = {"evaluator", "sampler", "seed", "samples", "description", "batch_rows"}
_PARAM_KEYS = {"type", "r0_mm", "side_mm", "cells", "material"}
_INTERVAL_KEYS = {"min", "max", "count"}
_RANGE_KEYS = {"start", "stop", "count"}
_MECH_KEYS = {"z0", "k_c", "k_F", "k_B"}
_MAT_KEYS = {"youngs_modulus_MPa", "poisson", "thickness_mm", "density_g_per_mm3"}
_SIM_KEYS = {"steps", "twist"}
#: Default rows per task of the ``model`` evaluator: ~0.1 s of work, against ~2 ms of Dask overhead.
DEFAULT_BATCH_ROWS: int = 50_000


@dataclass(frozen=True)
class Interval:
    """A continuous or integer interval [lo, hi]; ``count`` points for the grid sampler (None: not gridded)."""

    lo: float
    hi: float
    count: int | None


@dataclass(frozen=True)
class Parameter:
    """One swept parameter: either explicit ``values`` or an ``interval``."""

    name: str
    values: tuple[Any, ...] | None = None
    interval: Interval | None = None
    integer: bool = False


@dataclass(frozen=True)
class MechanicsSpec:
    """Mechanics constants given for one type (overriding or completing Table S2; params_for)."""

    z0: float | None = None
    k_c: float | None = None
    k_F: float | None = None
    k_B: float | None = None


@dataclass(frozen=True)
class SimulateSpec:
    """Options of the ``simulate`` evaluator (SolverOptions.steps, .twist)."""

    steps: int = 10
    twist: str = "free"


@dataclass(frozen=True)
class SweepSpec:
    """A validated sweep.

    Attributes
    ----------
    evaluator : "model" | "simulate"
    sampler : "grid" | "random" | "lhs"
    seed : int, seed of the random and LHS samplers.
    samples : int or None, designs drawn by the random / LHS samplers.
    description : "paper" | "geometric", twist and length description (ERRATA 5-6).
    batch_rows : int, rows per task (model evaluator; the solver runs one design per task).
    types : the ``type`` parameter (names like IOS-4).
    size : the ``r0_mm`` or ``side_mm`` parameter (``size_name`` says which), mm.
    cells : the ``cells`` parameter.
    materials : the ``material`` parameter (names of ``[materials.NAME]`` or ``paper``).
    state_kind : "z" | "stretch_mm" | "length_mm"; ``states`` the values (z~, or mm).
    outputs : names of the output columns.
    mechanics : constants per type name; material_table : materials per name.
    simulate : solver options.
    """

    evaluator: str
    sampler: str
    seed: int
    samples: int | None
    description: str
    batch_rows: int
    types: Parameter
    size_name: str
    size: Parameter
    cells: Parameter
    materials: Parameter
    state_kind: str
    states: tuple[float, ...]
    outputs: tuple[str, ...]
    mechanics: dict[str, MechanicsSpec] = field(default_factory=dict)
    material_table: dict[str, Material] = field(default_factory=dict)
    simulate: SimulateSpec = field(default_factory=SimulateSpec)

    def canonical(self) -> dict[str, Any]:
        """A JSON-ready dict of the whole spec (the manifest stores it)."""
        d = asdict(self)
        d["material_table"] = {k: asdict(v) for k, v in self.material_table.items()}
        return d

    def digest(self) -> str:
        """SHA-256 of the canonical spec: a sweep resumes only into output of the same spec."""
        text = json.dumps(self.canonical(), sort_keys=True, allow_nan=False, default=str)
        return hashlib.sha256(text.encode("utf-8")).hexdigest()

    def material(self, name: str) -> Material:
        """The :class:`Material` of a name of the ``material`` parameter."""
        return self.material_table.get(name) or Material()


# --- checks ---------------------------------------------------------------------------------


def _check_keys(where: str, table: Any, allowed: set[str]) -> dict[str, Any]:
    if not isinstance(table, dict):
        raise invalid(where, table, "a table")
    for key in table:
        if key not in allowed:
            raise invalid(
                f"{where}.{key}" if where else key, table[key], "one of the keys " + ", ".join(sorted(allowed))
            )
    return table


def _number(where: str, value: Any, *, lo: float = -math.inf, hi: float = math.inf, positive: bool = False) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise invalid(where, value, "a finite number")
    if positive and value <= 0:
        raise invalid(where, value, "a positive finite number")
    if not lo <= value <= hi:
        raise invalid(where, value, f"a finite number in [{lo:g}, {hi:g}]")
    return float(value)


def _integer(where: str, value: Any, lo: int, hi: int) -> int:
    if isinstance(value, bool) or not isinstance(value, int) or not lo <= value <= hi:
        raise invalid(where, value, f"an integer in [{lo}, {hi}]")
    return int(value)


def _count(where: str, value: Any) -> int:
    return _integer(where, value, 1, MAX_SAMPLES)


def _numeric_parameter(where: str, raw: Any, *, integer: bool, lo: float, hi: float) -> Parameter:
    name = where.split(".")[-1]
    if isinstance(raw, list):
        if not raw:
            raise invalid(where, raw, "a non-empty list or a table {min, max, count}")
        if len(raw) > MAX_SAMPLES:
            raise invalid(where, f"{len(raw)} values", f"at most {MAX_SAMPLES} values")
        vals = tuple(
            _integer(f"{where}[{i}]", v, int(lo), int(hi)) if integer else _number(f"{where}[{i}]", v, lo=lo, hi=hi)
            for i, v in enumerate(raw)
        )
        if len(set(vals)) != len(vals):
            raise invalid(where, raw, "distinct values")
        return Parameter(name, values=vals, integer=integer)
    if isinstance(raw, dict):
        t = _check_keys(where, raw, _INTERVAL_KEYS)
        if "min" not in t or "max" not in t:
            raise invalid(where, raw, "a table with min and max (and count for the grid sampler)")
        a: float
        b: float
        if integer:
            a, b = (
                _integer(f"{where}.min", t["min"], int(lo), int(hi)),
                _integer(f"{where}.max", t["max"], int(lo), int(hi)),
            )
        else:
            a, b = _number(f"{where}.min", t["min"], lo=lo, hi=hi), _number(f"{where}.max", t["max"], lo=lo, hi=hi)
        if a > b:
            raise invalid(where, raw, "min <= max (an empty range has no designs)")
        count = None if "count" not in t else _count(f"{where}.count", t["count"])
        if integer and count is not None and count > b - a + 1:
            raise invalid(f"{where}.count", count, f"at most max - min + 1 = {int(b - a + 1)} integers")
        return Parameter(name, interval=Interval(a, b, count), integer=integer)
    if isinstance(raw, (int, float)) and not isinstance(raw, bool):
        return _numeric_parameter(where, [raw], integer=integer, lo=lo, hi=hi)
    raise invalid(where, raw, "a number, a non-empty list or a table {min, max, count}")


def _states(table: dict[str, Any]) -> tuple[str, tuple[float, ...]]:
    t = _check_keys("states", table, set(STATE_KINDS))
    if len(t) != 1:
        raise invalid("states", sorted(t), "exactly one of " + ", ".join(STATE_KINDS))
    ((kind, raw),) = t.items()
    where = f"states.{kind}"
    lo, hi = (
        (0.0, 1.0) if kind == "z" else ((-MAX_SIZE_MM, MAX_SIZE_MM) if kind == "stretch_mm" else (0.0, MAX_SIZE_MM))
    )
    if isinstance(raw, dict):
        r = _check_keys(where, raw, _RANGE_KEYS)
        if set(r) != _RANGE_KEYS:
            raise invalid(where, raw, "a table {start, stop, count} (inclusive) or a list")
        a, b = _number(f"{where}.start", r["start"], lo=lo, hi=hi), _number(f"{where}.stop", r["stop"], lo=lo, hi=hi)
        n = _integer(f"{where}.count", r["count"], 1, MAX_STATES)
        vals = tuple(a + (b - a) * i / (n - 1) for i in range(n)) if n > 1 else (a,)
    elif isinstance(raw, list):
        if not raw:
            raise invalid(where, raw, "a non-empty list or a table {start, stop, count}")
        if len(raw) > MAX_STATES:
            raise invalid(where, f"{len(raw)} values", f"at most {MAX_STATES} states")
        vals = tuple(_number(f"{where}[{i}]", v, lo=lo, hi=hi) for i, v in enumerate(raw))
    elif isinstance(raw, (int, float)) and not isinstance(raw, bool):
        vals = (_number(where, raw, lo=lo, hi=hi),)
    else:
        raise invalid(where, raw, "a number, a non-empty list or a table {start, stop, count}")
    if kind == "z" and any(v >= 1.0 for v in vals):
        raise invalid(where, max(vals), "extension ratios z~ in [0, 1)")
    return kind, vals


def parse_spec(data: dict[str, Any]) -> SweepSpec:
    """Validate a spec given as the dict of a parsed TOML file; see the module docstring."""
    top = _check_keys("", data, _TOP_KEYS)
    sw = _check_keys("sweep", top.get("sweep", {}), _SWEEP_KEYS)
    evaluator = sw.get("evaluator", "model")
    if evaluator not in EVALUATORS:
        raise invalid("sweep.evaluator", evaluator, "one of " + ", ".join(EVALUATORS))
    sampler = sw.get("sampler", "grid")
    if sampler not in SAMPLERS:
        raise invalid("sweep.sampler", sampler, "one of " + ", ".join(SAMPLERS))
    seed = _integer("sweep.seed", sw.get("seed", 0), 0, 2**63 - 1)
    samples = None if "samples" not in sw else _integer("sweep.samples", sw["samples"], 1, MAX_SAMPLES)
    if sampler != "grid" and samples is None:
        raise invalid("sweep.samples", None, f"a number of designs in [1, {MAX_SAMPLES}] for the {sampler} sampler")
    if sampler == "grid" and samples is not None:
        raise invalid("sweep.samples", samples, "nothing for the grid sampler (give count in each range)")
    description = sw.get("description", "paper")
    if description not in DESCRIPTIONS:
        raise invalid("sweep.description", description, "one of " + ", ".join(DESCRIPTIONS))
    batch_rows = _integer("sweep.batch_rows", sw.get("batch_rows", DEFAULT_BATCH_ROWS), 1, MAX_ROWS)

    par = _check_keys("parameters", top.get("parameters", {}), _PARAM_KEYS)
    raw_types = par.get("type")
    if raw_types is None:
        raise invalid("parameters.type", None, 'a list of type names, e.g. ["IOS-4", "RIOS-6"]')
    if isinstance(raw_types, str):
        raw_types = [raw_types]
    if not isinstance(raw_types, list) or not raw_types:
        raise invalid("parameters.type", raw_types, 'a non-empty list of type names, e.g. ["IOS-4", "RIOS-6"]')
    names = []
    for i, t in enumerate(raw_types):
        try:
            k, rig = parse_type(t)
        except ValueError:
            raise invalid(
                f"parameters.type[{i}]", t, "a type name like IOS-4, RIOS-6, IOS-10 (sides even, >= 4)"
            ) from None
        names.append(f"{'R' if rig else ''}IOS-{2 * k}")
    if len(set(names)) != len(names):
        raise invalid("parameters.type", raw_types, "distinct type names")
    types = Parameter("type", values=tuple(names))
    if "r0_mm" in par and "side_mm" in par:
        raise invalid("parameters", "r0_mm and side_mm", "only one of r0_mm and side_mm")
    size_name = "side_mm" if "side_mm" in par else "r0_mm"
    size = _numeric_parameter(
        f"parameters.{size_name}", par.get(size_name, [10.0]), integer=False, lo=0.0, hi=MAX_SIZE_MM
    )
    if (size.values is not None and min(size.values) <= 0) or (size.interval is not None and size.interval.lo <= 0):
        raise invalid(f"parameters.{size_name}", par.get(size_name), "positive sizes, mm")
    cells_max = MAX_SIMULATE_CELLS if evaluator == "simulate" else MAX_CELLS
    cells = _numeric_parameter("parameters.cells", par.get("cells", [8]), integer=True, lo=1, hi=cells_max)

    mats_raw = _check_keys("materials", top.get("materials", {}), set(top.get("materials", {})))
    material_table: dict[str, Material] = {}
    for mname, mt in mats_raw.items():
        m = _check_keys(f"materials.{mname}", mt, _MAT_KEYS)
        base = Material()
        try:
            material_table[mname] = Material(
                youngs_modulus_MPa=_number(
                    f"materials.{mname}.youngs_modulus_MPa",
                    m.get("youngs_modulus_MPa", base.youngs_modulus_MPa),
                    positive=True,
                ),
                poisson=_number(f"materials.{mname}.poisson", m.get("poisson", base.poisson), lo=-0.999, hi=0.499),
                thickness_mm=_number(
                    f"materials.{mname}.thickness_mm", m.get("thickness_mm", base.thickness_mm), positive=True
                ),
                density_g_per_mm3=_number(
                    f"materials.{mname}.density_g_per_mm3",
                    m.get("density_g_per_mm3", base.density_g_per_mm3),
                    positive=True,
                ),
                name=mname,
            )
        except ValueError as exc:
            raise invalid(f"materials.{mname}", mt, str(exc)) from None
    raw_mat = par.get("material", ["paper"])
    if isinstance(raw_mat, str):
        raw_mat = [raw_mat]
    if not isinstance(raw_mat, list) or not raw_mat:
        raise invalid("parameters.material", raw_mat, "a non-empty list of material names")
    for i, mn in enumerate(raw_mat):
        if mn != "paper" and mn not in material_table:
            raise invalid(f"parameters.material[{i}]", mn, "paper or a name defined in a [materials.NAME] table")
    if len(set(raw_mat)) != len(raw_mat):
        raise invalid("parameters.material", raw_mat, "distinct names")
    materials = Parameter("material", values=tuple(raw_mat))

    if sampler == "grid":
        for p in (size, cells):
            if p.interval is not None and p.interval.count is None:
                raise invalid(
                    f"parameters.{p.name}", "no count", "a count in the range for the grid sampler (or a list)"
                )

    if "states" not in top:
        raise invalid("states", None, "a [states] table with one of " + ", ".join(STATE_KINDS))
    state_kind, states = _states(top["states"])
    allowed = MODEL_OUTPUTS if evaluator == "model" else SIMULATE_OUTPUTS
    out = _check_keys("outputs", top.get("outputs", {}), {"columns"})
    cols = out.get("columns", list(allowed))
    if not isinstance(cols, list) or not cols:
        raise invalid("outputs.columns", cols, "a non-empty list of " + ", ".join(allowed))
    for i, c in enumerate(cols):
        if c not in allowed:
            raise invalid(f"outputs.columns[{i}]", c, f"one of the {evaluator} outputs " + ", ".join(allowed))
    if len(set(cols)) != len(cols):
        raise invalid("outputs.columns", cols, "distinct names")

    mech_raw = top.get("mechanics", {})
    if not isinstance(mech_raw, dict):
        raise invalid("mechanics", mech_raw, 'tables [mechanics."TYPE"] with z0, k_c, k_F, k_B')
    mechanics: dict[str, MechanicsSpec] = {}
    for tname, mt in mech_raw.items():
        try:
            k, rig = parse_type(tname)
        except ValueError:
            raise invalid(f"mechanics.{tname}", tname, "a type name like IOS-10") from None
        key = f"{'R' if rig else ''}IOS-{2 * k}"
        m = _check_keys(f"mechanics.{tname}", mt, _MECH_KEYS)
        vals = {}
        for name in _MECH_KEYS & set(m):
            lo, hi = (1e-9, 1 - 1e-9) if name == "z0" else (0.0, math.inf)
            vals[name] = _number(f"mechanics.{tname}.{name}", m[name], lo=lo, hi=hi)
        if rig and "k_B" in vals:
            raise invalid(f"mechanics.{tname}.k_B", vals["k_B"], "nothing for a RIOS (no facet buckling, Eq. 7)")
        mechanics[key] = MechanicsSpec(**vals)

    sim_raw = _check_keys("simulate", top.get("simulate", {}), _SIM_KEYS)
    if sim_raw and evaluator != "simulate":
        raise invalid("simulate", sim_raw, 'a [simulate] table only with evaluator = "simulate"')
    simulate = SimulateSpec(
        steps=_integer("simulate.steps", sim_raw.get("steps", 10), 1, 1000),
        twist=sim_raw.get("twist", "free"),
    )
    if simulate.twist not in ("free", "locked"):
        raise invalid("simulate.twist", simulate.twist, "free or locked")

    spec = SweepSpec(
        evaluator=evaluator,
        sampler=sampler,
        seed=seed,
        samples=samples,
        description=description,
        batch_rows=batch_rows,
        types=types,
        size_name=size_name,
        size=size,
        cells=cells,
        materials=materials,
        state_kind=state_kind,
        states=states,
        outputs=tuple(cols),
        mechanics=mechanics,
        material_table=material_table,
        simulate=simulate,
    )
    _check_sizes(spec)
    return spec


def design_count(spec: SweepSpec) -> int:
    """Number of designs the sampler will produce."""
    if spec.sampler != "grid":
        assert spec.samples is not None
        return spec.samples
    n = 1
    for p in (spec.types, spec.size, spec.cells, spec.materials):
        if p.values is not None:
            n *= len(p.values)
        elif p.interval is not None and p.interval.count is not None:
            n *= p.interval.count
    return n


def _check_sizes(spec: SweepSpec) -> None:
    designs = design_count(spec)
    rows = designs * len(spec.states)
    max_designs = MAX_SIMULATE_DESIGNS if spec.evaluator == "simulate" else MAX_DESIGNS
    if designs > max_designs:
        raise invalid("designs", designs, f"at most {max_designs} designs for the {spec.evaluator} evaluator")
    if spec.evaluator == "simulate" and len(spec.states) > MAX_SIMULATE_STATES:
        raise invalid("states", len(spec.states), f"at most {MAX_SIMULATE_STATES} states for the simulate evaluator")
    if rows > MAX_ROWS:
        raise invalid("rows", rows, f"designs x states at most {MAX_ROWS}")


def load_spec(path: str | Path) -> SweepSpec:
    """Read and validate a TOML spec file (bad TOML or bad content: InvalidParameterError naming the file)."""
    p = Path(path)
    if not p.is_file():
        raise invalid("SPEC", str(path), "an existing TOML file")
    try:
        data = tomllib.loads(p.read_text(encoding="utf-8"))
    except (tomllib.TOMLDecodeError, UnicodeDecodeError) as exc:
        raise invalid("SPEC", str(path), f"a valid TOML file ({' '.join(str(exc).split())})") from None
    return parse_spec(data)
