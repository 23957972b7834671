"""Number types for exact derivatives d/dz~: a forward-mode dual number and the complex step.

The geometry kernel (:mod:`origami_spring.geometry.kernel`) and the mechanics energy are written
once with arithmetic and the few functions of :data:`_UNARY`; evaluated at

* a float array: values;
* a :class:`Dual` ``(z~, 1)``: values and exact first derivatives (forward mode, real arithmetic);
* a complex array ``z~ + i h``: values and exact first derivatives by the complex step
  ``f'(z) = Im f(z + i h) / h`` (no cancellation for h = 1e-30);
* a :class:`Dual` of :class:`Dual` s ``((z~, 1), (1, 0))``: values, first and exact second
  derivatives (second-order forward mode; measured 2.7x faster than the complex step over a dual).

:func:`derivatives` evaluates forward mode and is the entry point the rest of the package uses;
the complex step is the independent check of the same code (tests).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from origami_spring.constants import DERIVATIVE_CHUNK, DERIVATIVE_Z_FLOOR

__all__ = ["Dual", "derivative_order", "derivatives", "in_chunks", "real_part"]

FloatArray = NDArray[np.float64]


class Dual:
    """A value and its d/dz~, arrays of one shape (float or complex).

    Its parts may themselves be duals (second derivatives). Supports ``+ - * /``, ``**`` with a
    constant exponent, and through numpy's
    ``__array_ufunc__`` the ufuncs ``sin, cos, sqrt, arcsin, arctan`` and the four arithmetic ones
    (so ``ndarray * Dual`` works). Anything else raises ``TypeError``.
    """

    __slots__ = ("d", "v")

    def __init__(self, v: Any, d: Any) -> None:
        self.v = v
        self.d = d

    def __add__(self, o: Any) -> Dual:
        if isinstance(o, Dual):
            return Dual(self.v + o.v, self.d + o.d)
        return Dual(self.v + o, self.d)

    __radd__ = __add__

    def __sub__(self, o: Any) -> Dual:
        if isinstance(o, Dual):
            return Dual(self.v - o.v, self.d - o.d)
        return Dual(self.v - o, self.d)

    def __rsub__(self, o: Any) -> Dual:
        return Dual(o - self.v, -self.d)

    def __neg__(self) -> Dual:
        return Dual(-self.v, -self.d)

    def __mul__(self, o: Any) -> Dual:
        if isinstance(o, Dual):
            return Dual(self.v * o.v, self.d * o.v + self.v * o.d)
        return Dual(self.v * o, self.d * o)

    __rmul__ = __mul__

    def __truediv__(self, o: Any) -> Dual:
        if isinstance(o, Dual):
            q = self.v / o.v
            return Dual(q, (self.d - q * o.d) / o.v)
        return Dual(self.v / o, self.d / o)

    def __rtruediv__(self, o: Any) -> Dual:
        q = o / self.v
        return Dual(q, -q * self.d / self.v)

    def __pow__(self, p: Any) -> Dual:
        """``self ** p`` for a constant (float or complex) exponent p."""
        vp = self.v**p
        return Dual(vp, p * vp / self.v * self.d)

    def __array_ufunc__(self, ufunc: Any, method: str, *inputs: Any, **kwargs: Any) -> Any:
        if method != "__call__" or kwargs:
            return NotImplemented
        if ufunc in _UNARY:
            (x,) = inputs
            return _UNARY[ufunc](x)
        if ufunc in _BINARY:
            a, b = inputs
            return _BINARY[ufunc](a, b) if isinstance(a, Dual) else _REFLECTED[ufunc](b, a)
        return NotImplemented


def _sqrt(x: Dual) -> Dual:
    s = np.sqrt(x.v)
    return Dual(s, 0.5 * x.d / s)


#: The unary ufuncs of a :class:`Dual` x = (v, d): ufunc -> its value and derivative, chain rule applied.
_UNARY: dict[Any, Callable[[Dual], Dual]] = {
    np.sqrt: _sqrt,
    np.sin: lambda x: Dual(np.sin(x.v), np.cos(x.v) * x.d),
    np.cos: lambda x: Dual(np.cos(x.v), -np.sin(x.v) * x.d),
    np.arcsin: lambda x: Dual(np.arcsin(x.v), x.d / np.sqrt(1.0 - x.v * x.v)),
    np.arctan: lambda x: Dual(np.arctan(x.v), x.d / (1.0 + x.v * x.v)),
    np.negative: Dual.__neg__,
}
_BINARY = {np.add: Dual.__add__, np.subtract: Dual.__sub__, np.multiply: Dual.__mul__, np.true_divide: Dual.__truediv__}
_REFLECTED = {np.add: Dual.__radd__, np.subtract: Dual.__rsub__, np.multiply: Dual.__rmul__}
_REFLECTED[np.true_divide] = Dual.__rtruediv__


def real_part(x: Any) -> Any:
    """The real value carried by a float, complex or :class:`Dual` number (array)."""
    return real_part(x.v) if isinstance(x, Dual) else np.real(x)


def derivative_order(x: Any) -> int:
    """Highest derivative a number carries: 0 real, 1 complex or :class:`Dual`, 2 a dual of duals."""
    return 1 + derivative_order(x.v) if isinstance(x, Dual) else int(np.iscomplexobj(x))


def _evaluate(fn: Callable[[Any], tuple[Any, ...]], z: FloatArray, order: int, floor: float) -> list[list[FloatArray]]:
    """Per output of ``fn``, ``[f, f', f'']`` up to ``order`` at z (m,), through the number type that gives them."""
    if order == 0:
        return [[np.asarray(real_part(x), dtype=np.float64)] for x in fn(z)]
    zd = np.maximum(z, floor)
    if order == 1:
        res = [
            [np.asarray(x.v, dtype=np.float64), np.asarray(x.d, dtype=np.float64)]
            for x in fn(Dual(zd, np.ones_like(z)))
        ]
    else:
        one, zero = np.ones_like(z), np.zeros_like(z)
        res = [[x.v.v, x.v.d, x.d.d] for x in fn(Dual(Dual(zd, one), Dual(one, zero)))]
    low = z < floor
    if low.any():
        for r, v in zip(res, fn(z[low]), strict=True):
            r[0][low] = v
    return res


def derivatives(
    fn: Callable[[Any], tuple[Any, ...]], z: ArrayLike, order: int = 1, *, floor: float = DERIVATIVE_Z_FLOOR
) -> list[list[FloatArray]]:
    """Values and derivatives up to ``order`` (0, 1 or 2) of a function of z~ written generically.

    ``fn`` maps z~ (float array, complex array or :class:`Dual`, shape (m,)) to a tuple of results
    of that type and shape, with only arithmetic and the functions :class:`Dual` supports (no
    ``abs``, comparisons or ``np.linalg``); ``z`` (m,) float, z~ >= 0. Returns, per output of
    ``fn``, ``[f, f', f'']`` up to ``order``, (m,) float each, exact to round-off (forward mode, a
    dual of duals for d2/dz~2), evaluated in chunks of
    :data:`~origami_spring.constants.DERIVATIVE_CHUNK` points (cache-resident).

    Derivatives at z~ below ``floor`` are taken at it (values are not): several folding angles have
    a square-root point at z~ = 0, where forward mode gives 0/0; the default
    :data:`~origami_spring.constants.DERIVATIVE_Z_FLOOR` = 1e-9 gives the one-sided limit to within
    1e-9 |f''|. Pass 0 for a function smooth at 0.
    """
    if order not in (0, 1, 2):
        raise ValueError(f"order must be 0, 1 or 2, got {order}")
    zz = np.atleast_1d(np.asarray(z, dtype=np.float64))
    if zz.size <= DERIVATIVE_CHUNK:
        return _evaluate(fn, zz, order, floor)
    parts = [_evaluate(fn, zz[i : i + DERIVATIVE_CHUNK], order, floor) for i in range(0, zz.size, DERIVATIVE_CHUNK)]
    return [[np.concatenate([p[o][j] for p in parts]) for j in range(order + 1)] for o in range(len(parts[0]))]


def in_chunks(fn: Callable[[Any], tuple[Any, ...]], z: Any) -> tuple[Any, ...]:
    """``fn(z)`` for a function of z~ that works elementwise and returns a tuple of arrays shaped like ``z``.

    A 1-D float or complex ``z`` longer than :data:`~origami_spring.constants.DERIVATIVE_CHUNK`
    is evaluated in slices of that many points and the outputs joined: the same values, with the
    temporaries cache-resident. Anything else (a :class:`Dual`, another shape) goes to ``fn`` whole.
    """
    if not isinstance(z, np.ndarray) or z.ndim != 1 or z.size <= DERIVATIVE_CHUNK:
        return fn(z)
    parts = [fn(z[i : i + DERIVATIVE_CHUNK]) for i in range(0, z.size, DERIVATIVE_CHUNK)]
    return tuple(np.concatenate([p[j] for p in parts]) for j in range(len(parts[0])))
