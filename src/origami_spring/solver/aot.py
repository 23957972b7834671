"""The solver's kernels compiled ahead of time: an extension module per kernel module, so that a process
calls them without numba.

Every kernel is written for numba (``@njit(cache=True)``, through this module's deferred :func:`njit`).
Numba loads a cached kernel quickly, but importing it takes 0.3-0.4 s and the first load in a process
builds its typing and target registries, about 0.4 s more, paid by every one-shot ``simulate`` and every
first path of a notebook or a sweep worker (a short stretch takes 0.5-1 s in all). :func:`build` compiles
the kernels that Python calls (:data:`ENTRIES`, one signature each, the types the solver passes) into an
extension module per kernel module with numba's ahead-of-time compiler (``numba.pycc``) for this machine's
CPU, in ``solver/__pycache__/``; ``make`` runs it (``python -m origami_spring.solver.aot``, 20-40 s on 2
cores). When a kernel module's compiled module is there and was built from the same source, numba, Python,
numpy and CPU (:func:`digest`), the kernel module binds its entries to it (:func:`install`) and numba is
not imported; otherwise, or with ``ORIGAMI_SPRING_AOT=0``, it binds the numba dispatchers, with the same
results (bit for bit: the entries call the same kernels, compiled by the same LLVM for the same CPU).

A compiled entry reads its arguments' memory as the declared types without checking them, so each call
goes through a guard that checks every argument (an ndarray, not a subclass, of the declared dtype, byte
order included, and number of dimensions, C-contiguous as numpy flags it; a scalar of the declared kind) and
hands any other call to the numba dispatcher (made then, :func:`materialize`), which compiles for what it
got (counted in :data:`fallbacks`). Read-only and unaligned arrays pass: the kernels write only into the
output buffers the solver allocates, and an unaligned float64 reads the same on the CPUs numba targets. The
guard costs about 1 us a call of eight arguments, about what numba's dispatcher costs; the flags check that
also tested alignment and writeability took twice that. The tests check the bound entries equal to the
dispatchers and that a whole path with contact runs without importing numba.
"""

from __future__ import annotations

import functools
import hashlib
import importlib.machinery
import importlib.util
import inspect
import os
import platform
import sys
import sysconfig
import tempfile
import time
import warnings
from collections import Counter
from collections.abc import Callable
from pathlib import Path
from types import ModuleType
from typing import Any

import numpy as np

__all__ = [
    "ENTRIES",
    "Kernel",
    "artifact_path",
    "build",
    "digest",
    "fallbacks",
    "install",
    "load",
    "main",
    "materialize",
    "njit",
]

_HERE = Path(__file__).resolve().parent
_F1, _F2, _F3 = "f8[::1]", "f8[:, ::1]", "f8[:, :, ::1]"
_I1, _I2, _I3 = "i8[::1]", "i8[:, ::1]", "i8[:, :, ::1]"
_J1, _B1 = "i4[::1]", "b1[::1]"
_LAW = f"({_F2}, {_I2}, {_F1}, f8, f8, f8, i8, {_F1}, {_F2}, {_F3}, {_I1})"  # node-triangle pair laws
_EDGE_LAW = f"({_F2}, {_I2}, {_F1}, f8, f8, f8, f8, i8, {_F1}, {_F2}, {_F3}, {_I1})"  # edge-edge pair laws
_ELEMENT = f"none({_F2}, {_I2}, {_F1}, {_F1}, i8, {_F1}, {_F2}, {_F3})"  # bars and hinges

#: The kernels Python calls, by kernel module (below ``origami_spring.solver``), with the one signature each
#: is compiled for (numba's notation: ``f8[:, ::1]`` a C-contiguous float64 (n, m) array, ``i4`` int32 (the
#: CSR index arrays of scipy), ``b1`` bool, ``none`` no result).
ENTRIES: dict[str, dict[str, str]] = {
    "kernels": {
        "bar_kernel": _ELEMENT,
        "hinge_kernel": _ELEMENT,
        "dihedral_kernel": f"none({_F2}, {_I2}, {_F1})",
        "cylindrical_predict": f"{_F2}({_F2}, {_F3}, {_F1}, {_F2}, f8, f8)",
        "sum_energy": f"f8({_F1})",
        "scatter_system": f"f8({_F1}, {_F2}, {_F3}, {_I1}, {_I2}, {_I1}, {_F1}, {_I3}, {_F1}, {_F1}, {_F1})",
        "block_keys": f"Tuple(({_I1}, {_I3}, {_I3}))({_I2}, {_I1}, i8)",
        "block_inverse": f"{_I3}({_I3}, {_I3}, {_I1})",
        "subset_positions": f"{_I1}({_I1}, {_I1})",
        "merge_keys": f"Tuple(({_I1}, {_I1}, {_I1}, i8))({_I1}, {_I1})",
        "remap_slots": f"{_I3}({_I3}, {_I1})",
        "fill_pattern": f"none({_I1}, i8, {_J1}, {_J1})",
    },
    "linear": {
        "_ldl_factor": f"i8({_F1}, {_I1}, {_I1}, {_F1}, {_I1}, {_I1}, {_I1}, i8)",
        "_ldl_solve": f"none({_F1}, {_I1}, {_I1}, i8, {_F2})",
        "_envelope": f"UniTuple({_I1}, 5)({_J1}, {_J1}, {_I1}, i8)",
        "_residual_max": f"f8({_F1}, {_J1}, {_J1}, {_F1}, {_F1})",
    },
    "contact.kernels": {
        "node_triangle_kernel": "i8" + _LAW,
        "node_triangle_barrier_kernel": "i8" + _LAW,
        "edge_edge_kernel": "i8" + _EDGE_LAW,
        "edge_edge_barrier_kernel": "i8" + _EDGE_LAW,
    },
    "contact.narrow": {
        "node_sides_kernel": f"none({_F2}, {_I2}, {_F1})",
        "merge_kernel": f"none({_I1}, {_F1}, {_I1}, {_F1}, {_B1}, b1)",
        "edge_sides_kernel": f"none({_F2}, {_I2}, f8, {_F1}, {_B1})",
        "edge_near_kernel": f"none({_F2}, {_I2}, {_F1}, f8, f8, f8, f8, {_B1})",
        "node_near_kernel": f"none({_F2}, {_I2}, {_F1}, f8, f8, f8, {_B1})",
    },
    "contact.sweep": {
        "_disjoint_sweep": f"{_I2}({_F2}, {_F2}, {_I1}, i8, {_I2})",
        "_node_sweep": f"{_I2}({_F2}, {_I1}, {_F1}, {_F2}, {_F2}, i8, {_I1}, i8, {_I1})",
        "least_margin": f"f8({_F2}, {_F2}, {_F1}, {_I2}, {_F1}, {_I2}, {_F1}, f8, f8)",
        "keyed_separation": f"{_F1}({_F2}, {_F2}, {_F2}, {_F2}, {_I1}, i8)",
        "keyed_rows": f"Tuple(({_I1}, {_I2}))({_I1}, {_I1}, i8, {_I2}, {_I2})",
    },
}

#: Calls of a bound entry that its guard handed to the numba dispatcher (arguments of other types), by
#: ``"module.name"``.
fallbacks: Counter[str] = Counter()

_DISABLE = "ORIGAMI_SPRING_AOT"  # "0": keep the numba dispatchers
_SCALARS = {"f8": (float, np.float64), "i8": (int, np.int64), "b1": (bool, np.bool_)}
_DTYPES = {"f8": np.dtype(np.float64), "i8": np.dtype(np.int64), "i4": np.dtype(np.int32), "b1": np.dtype(np.bool_)}


class Kernel:
    """A kernel as written (``py_func``) with its numba options; the numba dispatcher is made when first needed
    (:func:`materialize`), so that a process served by the compiled modules never imports numba. Calling it,
    or asking it for a dispatcher attribute (``signatures``, ...), makes the dispatchers of its whole module."""

    def __init__(self, py_func: Callable[..., Any], options: dict[str, Any]) -> None:
        self.py_func, self.options = py_func, options
        self.dispatcher: Any = None
        self.__doc__, self.__name__ = py_func.__doc__, py_func.__name__

    def _jit(self) -> Any:
        if self.dispatcher is None:
            materialize(self.py_func.__globals__)
        return self.dispatcher

    def __call__(self, *args: Any) -> Any:
        return self._jit()(*args)

    def __getattr__(self, name: str) -> Any:
        if name.startswith("__") or name in ("py_func", "options", "dispatcher"):
            raise AttributeError(name)  # not a dispatcher's (copying, pickling, a half-made object)
        return getattr(self._jit(), name)


def njit(**options: Any) -> Callable[[Callable[..., Any]], Any]:
    """``numba.njit(**options)``, deferred (:class:`Kernel`); the kernel modules' decorator."""
    return lambda py_func: Kernel(py_func, options)


def materialize(namespace: dict[str, Any]) -> None:
    """Make the numba dispatcher of every :class:`Kernel` of a kernel module's ``namespace`` (its globals),
    binding it in place of the kernel (an entry bound to the compiled module keeps its guard, whose ``jit``
    is the kernel). All at once: the compiled code of one kernel calls others by their global names."""
    import numba

    for name, value in list(namespace.items()):
        kernel = value if isinstance(value, Kernel) else getattr(value, "jit", None) if callable(value) else None
        if isinstance(kernel, Kernel) and kernel.dispatcher is None:
            kernel.dispatcher = numba.njit(**kernel.options)(kernel.py_func)
        if isinstance(value, Kernel):
            namespace[name] = kernel.dispatcher  # type: ignore[union-attr]


def digest(module: str, source: bytes | None = None) -> str:
    """16 hex digits naming a build of kernel module ``module`` (a key of :data:`ENTRIES`): its source
    (``source``, default the file), its entries, Python, numpy, numba and the CPU (:func:`_cpu`) the module
    is compiled for. Imports no numba."""
    import importlib.metadata

    text = _source_path(module).read_bytes() if source is None else source
    h = hashlib.sha256(text)
    versions = (sys.version, np.__version__, importlib.metadata.version("numba"), platform.machine())
    for part in (repr(ENTRIES[module]), *versions, _cpu()):
        h.update(part.encode())
    return h.hexdigest()[:16]


@functools.cache
def _cpu() -> str:
    """This CPU's model and features: the first processor's lines of ``/proc/cpuinfo`` where there is one,
    else LLVM's host CPU name and features (llvmlite, without numba)."""
    try:
        text = Path("/proc/cpuinfo").read_text()
    except OSError:
        import llvmlite.binding as llvm

        return f"{llvm.get_host_cpu_name()} {llvm.get_host_cpu_features().flatten()}"
    first = text.split("\n\n", 1)[0].splitlines()
    keep = ("vendor_id", "cpu family", "model", "model name", "flags", "Features", "CPU part", "CPU implementer")
    return "\n".join(line for line in first if line.split(":", 1)[0].strip() in keep)


def _source_path(module: str) -> Path:
    return _HERE / (module.replace(".", "/") + ".py")


def artifact_path(module: str, name: str | None = None) -> Path:
    """Where the compiled module of kernel module ``module``, build ``name`` (default: :func:`digest`), lives:
    ``solver/__pycache__/``."""
    suffix = sysconfig.get_config_var("EXT_SUFFIX") or ".so"
    return _HERE / "__pycache__" / f"{_stem(module)}_{name or digest(module)}{suffix}"


def _stem(module: str) -> str:
    return "_aot_" + module.replace(".", "_")


def load(module: str) -> ModuleType | None:
    """The compiled module of kernel module ``module`` built from its current source, or None (not built,
    built from another source, or ``ORIGAMI_SPRING_AOT=0``)."""
    path = artifact_path(module)
    if os.environ.get(_DISABLE) == "0" or not path.is_file():
        return None
    name = path.name.split(".")[0]
    loader = importlib.machinery.ExtensionFileLoader(name, str(path))
    spec = importlib.util.spec_from_loader(name, loader)
    if spec is None:  # pragma: no cover - an extension file always has a spec
        return None
    compiled = importlib.util.module_from_spec(spec)
    loader.exec_module(compiled)
    return compiled


def _arguments(signature: str) -> list[str]:
    """The argument types of a signature of :data:`ENTRIES`, e.g. ``["f8[:, ::1]", "i8"]``."""
    inner = signature[signature.rindex("(") + 1 : -1]
    out, depth, part = [], 0, ""
    for ch in inner:
        depth += (ch == "[") - (ch == "]")
        if ch == "," and depth == 0:
            out.append(part.strip())
            part = ""
        else:
            part += ch
    return [*out, part.strip()] if part.strip() else out


def _guard(compiled: Callable[..., Any], jit: Any, key: str, signature: str) -> Callable[..., Any]:
    """``compiled`` behind a check of each argument against ``signature``; other calls go to ``jit``."""
    names, tests, scope = [], [], {"nd": np.ndarray, "aot": compiled, "jit": jit}
    for k, arg in enumerate(_arguments(signature)):
        a = f"a{k}"
        names.append(a)
        kind = arg.split("[")[0]
        if "[" in arg:
            scope[f"d{k}"] = _DTYPES[kind]
            ndim = arg.count(",") + 1
            tests.append(
                f"{a}.__class__ is nd and ({a}.dtype is d{k} or {a}.dtype == d{k}) and {a}.ndim == {ndim} "
                f"and {a}.flags.c_contiguous"
            )
        else:
            scope[f"s{k}"] = _SCALARS[kind]
            tests.append(f"{a}.__class__ in s{k}")
    params = ", ".join(names)
    code = (
        f"def {key.rsplit('.', 1)[1]}({params}):\n"
        f"    if {' and '.join(tests)}:\n"
        f"        return aot({params})\n"
        f"    fallbacks[{key!r}] += 1\n"
        f"    return jit({params})\n"
    )
    scope["fallbacks"] = fallbacks
    exec(compile(code, f"<guard of {key}>", "exec"), scope)  # the checks unrolled: a loop costs 30 % more
    fn = scope[key.rsplit(".", 1)[1]]
    fn.__doc__, fn.__wrapped__, fn.jit = jit.__doc__, jit, jit
    return fn


def install(namespace: dict[str, Any], module: str) -> None:
    """Bind the entries of kernel module ``module`` (a key of :data:`ENTRIES`) in its ``namespace`` to its
    compiled module, each behind its guard (``.jit``: the numba dispatcher); nothing when :func:`load`
    finds none."""
    compiled = load(module)
    try:
        found = {name: getattr(compiled, name.lstrip("_")) for name in ENTRIES[module]} if compiled else None
    except AttributeError:  # built by another version of this file: keep the dispatchers
        found = None
    if found is None:
        materialize(namespace)
        return
    for name, signature in ENTRIES[module].items():
        namespace[name] = _guard(found[name], namespace[name], f"{module}.{name}", signature)


def _compile(module: str) -> tuple[str, float]:
    """Compile the entries of kernel module ``module`` into :func:`artifact_path` (in a worker process);
    returns the path and the seconds taken."""
    os.environ[_DISABLE] = "0"  # compile the dispatchers themselves
    t0 = time.perf_counter()
    target = artifact_path(module)
    target.parent.mkdir(parents=True, exist_ok=True)
    with warnings.catch_warnings(), tempfile.TemporaryDirectory(dir=target.parent) as tmp:
        warnings.simplefilter("ignore")  # numba.pycc is pending deprecation in numba
        tempfile.tempdir = tmp  # the compiler's probe and build folders go here, removed with it
        from numba.pycc import CC

        cc = CC(target.name.split(".")[0])
        cc.target_cpu = "host"
        cc.verbose = False
        cc.output_dir = tmp
        kernels = importlib.import_module(f"origami_spring.solver.{module}")
        for name, signature in ENTRIES[module].items():
            # a one-line function calling the dispatcher: the kernel compiles with its own options (fastmath)
            params = ", ".join(f"a{k}" for k in range(len(_arguments(signature))))
            scope = {"kernel": getattr(kernels, name)}
            exec(f"def call({params}):\n    return kernel({params})\n", scope)
            cc.export(name.lstrip("_"), signature)(scope["call"])
        cc.compile()
        os.replace(Path(tmp) / target.name, target)  # atomic: no process loads a half-written module
        tempfile.tempdir = None
    for old in target.parent.glob(_stem(module) + "_*"):
        if old != target:
            old.unlink(missing_ok=True)
    return str(target), time.perf_counter() - t0


def build(*, jobs: int | None = None, report: Callable[[str], None] | None = None) -> list[Path]:
    """Compile the kernel modules whose compiled module is missing or out of date (:func:`digest`), ``jobs``
    at a time (default: the CPU count) in worker processes; remove the modules of older builds. Returns the
    compiled modules' paths. About a minute of CPU for all; needs a C compiler. Errors of numba or of the
    compiler propagate (a module already there stays); ``report`` gets a line per module compiled."""
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor

    todo = [m for m in ENTRIES if not artifact_path(m).is_file()]
    if todo:
        # heaviest first (the contact laws), so that the workers finish together
        todo.sort(key=lambda m: -_source_path(m).stat().st_size)
        workers = min(len(todo), jobs or os.cpu_count() or 1)
        with ProcessPoolExecutor(workers, mp_context=multiprocessing.get_context("spawn")) as pool:
            for module, (path, seconds) in zip(todo, pool.map(_compile, todo), strict=True):
                if report is not None:
                    report(f"compiled {len(ENTRIES[module])} kernels of solver.{module} in {seconds:.0f} s: {path}")
    return [artifact_path(m) for m in ENTRIES]


def main(argv: list[str] | None = None) -> int:
    """``python -m origami_spring.solver.aot [--status | --help]``: compile the solver's kernels ahead of time
    where missing or out of date (exit 0), or with ``--status`` say for each kernel module whether its compiled
    module is current (exit 0 when all are, else 1); ``ORIGAMI_SPRING_AOT=0`` in the environment keeps the
    numba dispatchers.

    Used by ``make aot`` (and ``make demo``, ``make test``, ``make bench``)."""
    args = sys.argv[1:] if argv is None else argv
    if args in (["--help"], ["-h"]):
        print(inspect.cleandoc(main.__doc__ or "").split("\n\n")[0].replace("``", ""))
        return 0
    if args == ["--status"]:
        current = {m: artifact_path(m).is_file() for m in ENTRIES}
        for module, ok in current.items():
            print(f"solver.{module}: {'current' if ok else 'not built'} ({artifact_path(module).name})")
        if os.environ.get(_DISABLE) == "0":
            print(f"{_DISABLE}=0 is set: the numba dispatchers run, not these modules")
        return 0 if all(current.values()) else 1
    if args:
        print(f"invalid arguments: got {' '.join(args)!r}; allowed: none, --status or --help", file=sys.stderr)
        return 2
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            import numba.pycc  # noqa: F401
    except ImportError as exc:  # numba has announced the ahead-of-time compiler's removal
        print(f"not compiled ahead of time ({exc}): the solver runs numba's dispatchers, with the same results")
        return 0
    t0 = time.perf_counter()
    try:
        paths = build(report=print)
    except OSError as exc:  # e.g. a package folder that is not writable
        print(f"could not compile the solver kernels ahead of time: {exc}", file=sys.stderr)
        return 1
    print(f"solver kernels compiled ahead of time: {len(paths)} modules current ({time.perf_counter() - t0:.0f} s)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
