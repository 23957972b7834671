"""Classes 2, 4, 5, 6: limits from the help text, hostile numbers for every numeric CLI option, and hostile
Python values for public entry points give exit 2 / the project's error, never a traceback, a warning
flood or NaN in JSON."""

from __future__ import annotations

import contextlib
import io
import json
import math
import re
import subprocess
import sys
import warnings

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

import origami_spring as osp
from origami_spring.cli import EXIT_BAD_INPUT, main
from origami_spring.errors import InvalidParameterError


def _run(argv: list[str]) -> tuple[int, str, str]:
    out, err = io.StringIO(), io.StringIO()
    with warnings.catch_warnings(), contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        warnings.simplefilter("error")  # a RuntimeWarning is a failure, not a flood
        code = main(argv)
    return code, out.getvalue(), err.getvalue()


def _help_max(argv: list[str], flag: str) -> int:
    """The largest value the help text of ``flag`` states (``... N``)."""
    _, out, _ = _run([*argv, "--help"])
    text = " ".join(re.sub(r"[│╭╮╰╯─]", " ", out).split())
    m = re.search(r"\s" + re.escape(flag) + r"\s.*?\.\.\. (\d+)", text)
    assert m, text
    return int(m.group(1))


@pytest.mark.parametrize(
    ("argv", "flag", "build"),
    [
        (["crawl"], "--cycles", lambda n: ["crawl", "IOS-4", "--cycles", str(n)]),
        (["animate"], "--frames", lambda n: ["animate", "IOS-4", "--to", "0.5", "-o", "x.gif", "--frames", str(n)]),
        (["force"], "--z", lambda n: ["force", "IOS-4", "--z", f"0:0.9:{n}"]),
        (["shape"], "TYPE", lambda n: ["shape", f"IOS-{n + 2}", "--z", "0.3"]),
        (["shape"], "--cells", lambda n: ["shape", "IOS-4", "--z", "0.3", "--cells", str(n)]),
    ],
)
def test_limit_from_help_just_above_is_refused(argv: list[str], flag: str, build, tmp_path, monkeypatch) -> None:
    monkeypatch.chdir(tmp_path)
    limit = _help_max(argv, flag)
    code, _, err = _run(build(limit + 1))
    assert code == EXIT_BAD_INPUT and f"invalid {flag}" in err and str(limit) in err, err
    assert not (tmp_path / "x.gif").exists()


def test_pdf_page_limit_is_stated_and_enforced(tmp_path) -> None:
    _, out, _ = _run(["pattern", "--help"])
    pages = int(re.search(r"at most (\d+) pages", " ".join(out.split())).group(1))  # type: ignore[union-attr]
    code, _, err = _run(["pattern", "IOS-4", "-n", "300", "-o", str(tmp_path / "p.pdf")])
    assert code == EXIT_BAD_INPUT and f"at most {pages} pages" in err
    assert not (tmp_path / "p.pdf").exists()


hostile_float = st.one_of(
    st.sampled_from(["nan", "inf", "-inf", "1e308", "-1e308", "1e-320", "1e-200", "-0", "0", "1e6", "abc", ""]),
    st.floats(allow_nan=True, allow_infinity=True).map(repr),
)

#: Every numeric option of the model and robot commands, with the rest of a valid command line.
NUMERIC = [
    (["force", "IOS-4", "--z", "0.5", "--json"], ["--z0", "--k-c", "--k-f", "--k-b", "--r0", "--side"]),
    (["params", "IOS-4", "--json"], ["--z0", "--k-c", "--k-f", "--k-b"]),
    (["eject", "IOS-4", "--json"], ["--mu", "--projectile-g", "--efficiency", "--spring-mass-g", "--z0", "--k-c"]),
    (["eject", "POS", "--json"], ["--z0", "--k-c", "--side"]),
    (["crawl", "IOS-4", "--json"], ["--z0", "--recovery-ratio", "--support-mm", "--target-z", "--r0"]),
    (["transform", "--json"], ["--wheel-radius", "--box-until-z", "--car-from-z", "--side", "--z"]),
    (["shape", "IOS-6", "--json"], ["--z", "--r0"]),
]


@settings(max_examples=60)
@given(case=st.sampled_from(NUMERIC), data=st.data(), value=hostile_float)
def test_hostile_numbers_exit_2_or_give_strict_json(case, data, value: str) -> None:
    base, flags = case
    flag = data.draw(st.sampled_from(flags))
    argv = [*base, flag, value] if not (base[0] == "shape" and flag != "--z") else [*base, "--z", "0.3", flag, value]
    code, out, err = _run(argv)
    if code == 0:
        json.loads(out, parse_constant=lambda c: pytest.fail(f"{c} in JSON of {argv}"))
    else:
        assert code == EXIT_BAD_INPUT, (argv, code, err)
        assert len(err.strip().splitlines()) == 1 and err.startswith("origami-spring: error:"), err
        assert flag in err or "--z" in err or "--target-z" in err, err  # names what the user typed
        assert "Traceback" not in err


def test_fit_free_error_names_the_flag() -> None:
    code, _, err = _run(["crawl", "IOS-4", "--fit-free", "0.5"])
    assert code == EXIT_BAD_INPUT and "--fit-free" in err and "measured_free_z" not in err


HOSTILE = [None, "IOS-4", 2.5, float("nan"), 1j, np.array([[0.1, 0.2]]), np.array([0.1 + 1j]), object(), True]


@settings(max_examples=60)
@given(value=st.sampled_from(HOSTILE), entry=st.sampled_from(["fold", "kinematics", "radius_k", "radius_z", "force"]))
def test_public_api_raises_the_project_error(value, entry: str) -> None:
    design = osp.Design.from_type("IOS-4", cells=2)
    calls = {
        "fold": lambda: osp.fold(design, value),
        "kinematics": lambda: osp.kinematics(design, value),
        "radius_k": lambda: osp.radius_ratio(value, 0.3),
        "radius_z": lambda: osp.radius_ratio(2, value),
        "force": lambda: osp.force_N(design, osp.preset_params(design), value),
    }
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        try:
            calls[entry]()
        except InvalidParameterError as exc:
            assert exc.parameter and exc.allowed
        else:  # only a real z~ in [0, 1) (or a real k) may pass
            assert entry == "radius_k" and isinstance(value, int) and not isinstance(value, bool)


@settings(max_examples=30)
@given(
    name=st.sampled_from(["z0", "k_c", "k_F", "mu", "projectile_g"]),
    value=st.sampled_from([None, "0.3", float("nan"), -1.0, 1e308, 1e-320, 1j, [0.2]]),
)
def test_public_parameters_have_ranges(name: str, value) -> None:
    design = osp.Design.from_type("IOS-4")
    assume(not (value is None and name in ("z0", "k_c", "k_F")))  # None means "Table S2's value" there
    with pytest.raises(InvalidParameterError):
        if name in ("mu", "projectile_g"):
            spring = osp.ejector_spring(design)
            osp.eject(spring, **{name: value})
        else:
            osp.params_for(design, **{name: value})


def test_subprocess_hostile_values_have_no_traceback() -> None:
    for argv in (["force", "IOS-4", "--z", "0.5", "--k-c", "1e308"], ["shape", "IOS-1000000", "--z", "0.3"]):
        proc = subprocess.run(
            [sys.executable, "-W", "error", "-m", "origami_spring", *argv], capture_output=True, text=True, timeout=60
        )
        assert proc.returncode == EXIT_BAD_INPUT and "Traceback" not in proc.stderr, proc.stderr
        assert len(proc.stderr.strip().splitlines()) == 1


#: Public entry points that take a design, a folded spring or model parameters first.
OBJECT_ENTRIES = {
    "fold": lambda v: osp.fold(v, 0.3),
    "folding_angles": lambda v: osp.folding_angles(v, 0.3),
    "folding_angle_derivatives": lambda v: osp.folding_angle_derivatives(v, 0.3),
    "kinematics": lambda v: osp.kinematics(v, 0.3),
    "topology": lambda v: osp.topology(v),
    "flat_pattern": lambda v: osp.flat_pattern(v),
    "shape_record": lambda v: osp.shape_record(v, 0.3),
    "curve_columns": lambda v: osp.curve_columns(v, [0.3]),
    "build_model": lambda v: osp.build_model(v),
    "write_mesh": lambda v: osp.write_mesh(v, "unused.obj"),
    "force_N params": lambda v: osp.force_N("IOS-4", v, 0.5),
    "force_N design": lambda v: osp.force_N(v, osp.params_for("IOS-4"), 0.5),
}


@settings(max_examples=60)
@given(
    value=st.sampled_from([None, 3, 2.5, object(), np.zeros(3), {"k": 2}]),
    entry=st.sampled_from(sorted(OBJECT_ENTRIES)),
)
def test_public_api_refuses_wrong_objects_with_the_project_error(value, entry: str) -> None:
    """None, numbers, arrays or dicts where a design/folded spring/parameters belong: the project's error."""
    with pytest.raises(InvalidParameterError) as info:
        OBJECT_ENTRIES[entry](value)
    assert info.value.parameter in ("design", "folded", "params")


def test_stiffness_refuses_negative_and_non_finite_values() -> None:
    for bad in (-1.0, 0.0, float("nan"), float("inf"), "1"):
        with pytest.raises(InvalidParameterError, match="crease_N_per_rad"):
            osp.Stiffness(crease_N_per_rad=bad, bending_N_per_rad=1.0, membrane_N_per_mm=1.0, source="test")


def _public_functions() -> list[str]:
    import inspect

    out = []
    for name in osp.__all__:
        obj = getattr(osp, name)
        if callable(obj) and not isinstance(obj, type):
            params = inspect.signature(obj).parameters.values()
            if any(p.default is p.empty for p in params):
                out.append(name)
    return out


@pytest.mark.parametrize("name", _public_functions())
def test_every_public_function_refuses_none_with_the_project_error(name: str) -> None:
    """Every function of the public API, given None for each required argument: the project's error."""
    import inspect

    fn = getattr(osp, name)
    required = [p for p in inspect.signature(fn).parameters.values() if p.default is p.empty]
    args = [None for p in required if p.kind in (p.POSITIONAL_ONLY, p.POSITIONAL_OR_KEYWORD)]
    kwargs = {p.name: None for p in required if p.kind is p.KEYWORD_ONLY}
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with pytest.raises(InvalidParameterError):
            fn(*args, **kwargs)


_COUNTS = ("steps", "max_iterations", "relax_steps")
_HOSTILE_COUNTS = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True),
    st.booleans(),
    st.text(max_size=3),
    st.none(),
    st.integers(max_value=0),
    st.integers(min_value=10**9),
)


@settings(max_examples=40, deadline=None)
@given(st.sampled_from(_COUNTS), _HOSTILE_COUNTS)
def test_solver_options_refuse_hostile_counts_naming_them(name: str, value: object) -> None:
    from origami_spring.solver import SolverOptions

    with pytest.raises(InvalidParameterError, match=name):
        SolverOptions(**{name: value})  # type: ignore[arg-type]


@settings(max_examples=40, deadline=None)
@given(
    st.sampled_from(("residual_tol_N", "min_increment_ratio", "friction_mu", "contact_distance_mm")),
    st.one_of(st.just(math.nan), st.just(math.inf), st.just(-math.inf), st.floats(max_value=0.0), st.text(max_size=2)),
)
def test_solver_options_refuse_hostile_numbers_naming_them(name: str, value: object) -> None:
    from origami_spring.solver import SolverOptions

    assume(not (name == "friction_mu" and isinstance(value, float) and value == 0.0))  # 0 = frictionless
    with pytest.raises(InvalidParameterError, match=name):
        SolverOptions(**{name: value})  # type: ignore[arg-type]


@pytest.mark.parametrize("index", [2, -3, 1.0, True, None, "0"])
def test_a_state_index_out_of_the_folded_states_is_the_projects_error(tmp_path, index) -> None:
    """``index`` of a two-state fold: the mesh, solid and caption writers name ``index`` and the range instead of
    numpy's IndexError/TypeError; -1 (the last state) and 1 are the same state."""
    from origami_spring.export.solid import write_solid
    from origami_spring.viz.render import caption

    folded = osp.fold(osp.Design.from_type("IOS-4", cells=1), [0.2, 0.5])
    calls = (
        lambda: osp.write_mesh(folded, tmp_path / "a.obj", index=index),
        lambda: write_solid(folded, tmp_path / "a.stl", thickness_mm=0.3, index=index),
        lambda: caption(folded, index),
    )
    for call in calls:
        with pytest.raises(InvalidParameterError, match=r"invalid index: .*\[-2, 1\] \(one of the 2 folded states"):
            call()
    assert not list(tmp_path.iterdir())
    assert caption(folded, -1) == caption(folded, 1) != caption(folded, 0)
