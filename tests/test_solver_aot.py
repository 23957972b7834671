"""The solver's kernels compiled ahead of time (solver/aot.py): the same numbers as the numba dispatchers, a
guard that hands any other argument types to numba, and a whole path that needs no numba compilation.

``make`` builds the compiled modules (``python -m origami_spring.solver.aot``); without them these tests
skip, or fail under ``ORIGAMI_SPRING_REQUIRE_AOT=1`` (set by ``.ci/run``).
"""

from __future__ import annotations

import inspect
import json
import os
import subprocess
import sys

import numpy as np
import pytest
from numba.core.errors import TypingError

from origami_spring.solver import aot, kernels, linear
from origami_spring.solver.contact import kernels as contact_kernels
from origami_spring.solver.contact import narrow, sweep

MODULES = {
    "kernels": kernels,
    "linear": linear,
    "contact.kernels": contact_kernels,
    "contact.narrow": narrow,
    "contact.sweep": sweep,
}


def _require_built() -> None:
    missing = [m for m in aot.ENTRIES if not hasattr(getattr(MODULES[m], next(iter(aot.ENTRIES[m]))), "jit")]
    if missing:
        message = f"the compiled kernel modules are not loaded ({', '.join(missing)}): run `make` or " + (
            "`python -m origami_spring.solver.aot`"
        )
        if os.environ.get("ORIGAMI_SPRING_REQUIRE_AOT") == "1":
            pytest.fail(message, pytrace=False)
        pytest.skip(message)


def test_entries_match_the_kernels_parameters() -> None:
    """Every entry exists in its module and its signature has one type per parameter of the kernel."""
    for module, entries in aot.ENTRIES.items():
        for name, signature in entries.items():
            fn = getattr(MODULES[module], name)
            dispatcher = getattr(fn, "jit", fn)
            params = inspect.signature(dispatcher.py_func).parameters
            assert len(aot._arguments(signature)) == len(params), f"{module}.{name}"


def test_digest_names_the_source_and_the_artifact() -> None:
    source = aot._source_path("linear").read_bytes()
    assert aot.digest("linear", source) == aot.digest("linear")
    assert aot.digest("linear", source + b"\n# edited\n") != aot.digest("linear")
    assert aot.digest("kernels", source) != aot.digest("linear", source)  # the entries differ
    assert aot.artifact_path("linear").name.startswith(f"_aot_linear_{aot.digest('linear')}.")


def _bar_args(rng: np.random.Generator) -> tuple:
    x = rng.standard_normal((6, 3))
    nodes = np.array([[0, 1], [1, 2], [2, 3], [3, 4], [4, 5], [5, 0]], dtype=np.int64)
    rest = 1.0 + rng.random(6)
    ea = 10.0 + rng.random(6)
    return x, nodes, rest, ea


def _evaluate(fn, x, nodes, rest, ea, order=2):  # type: ignore[no-untyped-def]
    e, g, h = np.zeros(nodes.shape[0]), np.zeros((nodes.shape[0], 6)), np.zeros((nodes.shape[0], 6, 6))
    fn(x, nodes, rest, ea, order, e, g, h)
    return e, g, h


def test_compiled_entry_equals_the_dispatcher_bitwise() -> None:
    _require_built()
    rng = np.random.default_rng(3)
    before = aot.fallbacks["kernels.bar_kernel"]
    args = _bar_args(rng)
    compiled = _evaluate(kernels.bar_kernel, *args)
    assert aot.fallbacks["kernels.bar_kernel"] == before  # the compiled module ran
    reference = _evaluate(kernels.bar_kernel.jit, *args)
    for a, b in zip(compiled, reference, strict=True):
        assert np.array_equal(a, b)
    assert np.any(compiled[2] != 0.0)


@pytest.mark.parametrize(
    "spoil",
    [
        "int32 nodes",
        "strided x",
        "big-endian x",
        "x of another ndim",
        "float order",
        "array subclass",
        "unaligned x",
        "read-only x",
    ],
)
def test_guard_hands_other_types_to_numba(spoil: str) -> None:
    """Arguments the compiled entry would misread go to the dispatcher: the same numbers, or numba's typing
    error where numba has no kernel for them either; never a crash or a misread."""
    _require_built()
    rng = np.random.default_rng(5)
    x, nodes, rest, ea = _bar_args(rng)
    order: object = 2
    expected = _evaluate(kernels.bar_kernel.jit, x, nodes, rest, ea)
    if spoil == "int32 nodes":
        nodes = nodes.astype(np.int32)
    elif spoil == "strided x":
        x = np.repeat(x, 2, axis=0)[::2]
    elif spoil == "big-endian x":
        x = x.astype(">f8")
    elif spoil == "x of another ndim":
        x = x[None]
    elif spoil == "float order":
        order = 2.0
    elif spoil == "array subclass":
        x = x.view(np.matrix)
    elif spoil == "unaligned x":
        buf = np.zeros(x.size * 8 + 1, dtype=np.uint8)[1:].view(np.float64).reshape(x.shape)
        buf[:] = x
        x = buf
    elif spoil == "read-only x":
        x = x.copy()
        x.setflags(write=False)
    before = aot.fallbacks["kernels.bar_kernel"]
    if spoil in ("unaligned x", "read-only x"):  # read as they are (an input; unaligned reads are exact)
        got = _evaluate(kernels.bar_kernel, x, nodes, rest, ea, order)
        for a, b in zip(got, expected, strict=True):
            assert np.array_equal(a, b)
        assert aot.fallbacks["kernels.bar_kernel"] == before
        return
    if spoil in ("x of another ndim", "big-endian x"):
        with pytest.raises(TypingError):  # numba's own error: no law for a 3-D x, no big-endian arrays
            _evaluate(kernels.bar_kernel, x, nodes, rest, ea, order)
    else:
        got = _evaluate(kernels.bar_kernel, x, nodes, rest, ea, order)
        for a, b in zip(got, expected, strict=True):
            assert np.array_equal(a, b)
    assert aot.fallbacks["kernels.bar_kernel"] == before + 1


_PATHS = r"""
import hashlib, json, sys
import numpy as np
from origami_spring import Design
from origami_spring.solver import SolverOptions, aot, simulate
from origami_spring.solver.model import build_model

out = {}
for name, tie, opts in [("IOS-4", "vertices", {"contact": True, "check_contact": True}),
                        ("IOS-4", "ends", {"contact": True, "friction_mu": 0.2}),
                        ("RIOS-6", "vertices", {"twist": "locked", "linear_solver": "dense"})]:
    d = Design.from_type(name, r0_mm=10.0, cells=2)
    m = build_model(d, tie=tie)
    r = simulate(m, d.stretch_mm(0.5, m.z0, "paper"), SolverOptions(steps=8, **opts))
    h = hashlib.sha256()
    for inc in r.increments:
        h.update(np.float64([inc.stretch_mm, inc.force_N, inc.twist_rad, inc.torque_Nmm]).tobytes())
        h.update(np.ascontiguousarray(inc.x).tobytes())
    out[f"{name} {tie}"] = [r.outcome.value, len(r.increments), h.hexdigest()]
numba_imported = "numba" in sys.modules
from numba.core.registry import CPUDispatcher
jitted = sorted(
    f"{mod.__name__}.{k}"
    for mod in [sys.modules[n] for n in list(sys.modules) if n.startswith("origami_spring.solver")]
    for k, v in vars(mod).items()
    if isinstance(v, CPUDispatcher) and v.signatures
)
print(json.dumps({"paths": out, "fallbacks": dict(aot.fallbacks), "jitted": jitted, "numba": numba_imported}))
"""


def _run_paths(compiled: bool) -> dict:
    env = dict(os.environ)
    env.pop("ORIGAMI_SPRING_AOT", None)
    if not compiled:
        env["ORIGAMI_SPRING_AOT"] = "0"
    out = subprocess.run([sys.executable, "-c", _PATHS], capture_output=True, text=True, check=True, env=env)
    return dict(json.loads(out.stdout.strip().splitlines()[-1]))


def test_paths_on_compiled_kernels_equal_numba_and_compile_nothing() -> None:
    """Contact (with the interpenetration check), the sliding ends with friction, locked twist with the
    dense solver: the same increments and final state bit for bit, and with the compiled modules no kernel
    is left to numba (no fallback, no dispatcher made, numba not imported)."""
    _require_built()
    compiled, reference = _run_paths(True), _run_paths(False)
    assert compiled["paths"] == reference["paths"]
    assert {v[0] for v in compiled["paths"].values()} == {"completed"}
    assert compiled["fallbacks"] == {}
    assert compiled["jitted"] == [] and not compiled["numba"]  # numba not even imported
    assert reference["jitted"] and reference["numba"]  # without them numba serves the same calls


def test_status_and_bad_arguments(capsys: pytest.CaptureFixture[str]) -> None:
    assert aot.main(["--bogus"]) == 2
    assert "invalid arguments: got '--bogus'; allowed: none, --status or --help" in capsys.readouterr().err
    assert aot.main(["--help"]) == 0
    assert "python -m origami_spring.solver.aot" in capsys.readouterr().out
    status = aot.main(["--status"])
    text = capsys.readouterr().out
    assert len(text.strip().splitlines()) == len(aot.ENTRIES)
    assert status == (0 if all(aot.artifact_path(m).is_file() for m in aot.ENTRIES) else 1)


def test_a_kernel_makes_its_modules_dispatchers_on_first_need() -> None:
    """A deferred kernel (the ``jit`` of a bound entry, or a helper) makes the numba dispatchers of its whole
    module on its first call, helpers included, and answers the dispatcher's attributes. (Without the
    compiled modules every kernel module binds the dispatchers at import: the reference run of the path test
    above has them.)"""
    _require_built()
    deferred = kernels.sum_energy.jit
    assert isinstance(deferred, aot.Kernel)
    assert deferred(np.arange(4.0)) == 6.0
    from numba.core.registry import CPUDispatcher

    assert isinstance(deferred.dispatcher, CPUDispatcher) and len(deferred.signatures) >= 1
    assert not any(isinstance(f, aot.Kernel) for f in vars(kernels).values())  # helpers made too
    assert kernels.sum_energy(np.arange(4.0)) == 6.0  # the entry itself still runs compiled
