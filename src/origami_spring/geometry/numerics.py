"""Number types for exact derivatives d/dz~: a forward-mode dual number and the complex step.

The geometry kernel (:mod:`origami_spring.geometry.kernel`) and the mechanics energy are written
once with arithmetic and the few functions of :data:`_UNARY`; evaluated at

* a float array: values;
* a :class:`Dual` ``(z~, 1)``: values and exact first derivatives (forward mode, real arithmetic);
* a complex array ``z~ + i h``: values and exact first derivatives by the complex step
  ``f'(z) = Im f(z + i h) / h`` (no cancellation for h = 1e-30);
* a :class:`Jet2` ``(z~, 1, 0)``: values, first and exact second derivatives (second-order
  forward mode; a :class:`Dual` of :class:`Dual` s ``((z~, 1), (1, 0))`` gives the same with about
  half again as many array operations, and was measured 2.7x faster than the complex step over a dual).

:func:`derivatives` evaluates forward mode and is the entry point the rest of the package uses;
the complex step is the independent check of the same code (tests).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from origami_spring.constants import DERIVATIVE_CHUNK, DERIVATIVE_Z_FLOOR

__all__ = ["Dual", "Jet2", "derivative_order", "derivatives", "in_chunks", "real_part"]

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
        if o is self:  # a square: d v + v d = 2 (v d) exactly, one product fewer
            return Dual(self.v * self.v, 2.0 * (self.v * self.d))
        if isinstance(o, Dual):
            t = self.d * o.v
            return Dual(self.v * o.v, _into(np.add, t, self.v * o.d, t))
        return Dual(self.v * o, self.d * o)

    __rmul__ = __mul__

    def __truediv__(self, o: Any) -> Dual:
        if isinstance(o, Dual):
            q = self.v / o.v
            t = q * o.d
            return Dual(q, _into(np.divide, _into(np.subtract, self.d, t, t), o.v, t))
        return Dual(self.v / o, self.d / o)

    def __rtruediv__(self, o: Any) -> Dual:
        q = o / self.v
        t = -q
        return Dual(q, _into(np.divide, _into(np.multiply, t, self.d, t), self.v, t))

    def __pow__(self, p: Any) -> Dual:
        """``self ** p`` for a constant (float or complex) exponent p."""
        vp = self.v**p
        t = p * vp
        return Dual(vp, _into(np.multiply, _into(np.divide, t, self.v, t), self.d, t))

    def cos_sin(self) -> tuple[Dual, Dual]:
        """``(cos(self), sin(self))`` from one cosine and one sine of the value."""
        c, s = np.cos(self.v), np.sin(self.v)
        t = -s
        return Dual(c, _into(np.multiply, t, self.d, t)), Dual(s, c * self.d)

    def __array_ufunc__(self, ufunc: Any, method: str, *inputs: Any, **kwargs: Any) -> Any:
        return _apply_ufunc(Dual, (_UNARY, _BINARY, _REFLECTED), ufunc, method, inputs, kwargs)


def _into(ufunc: Any, a: Any, b: Any, temp: Any) -> Any:
    """``ufunc(a, b)``, written into ``temp`` (a or b, a temporary of the caller) when that can hold it.

    That is when temp is an array and a, b are floats or arrays of temp's shape and type: the same
    values, one array fewer to allocate (the operations on Dual parts make mostly temporaries).
    """
    if isinstance(temp, np.ndarray) and _fits(a, temp) and _fits(b, temp):
        return ufunc(a, b, out=temp)
    return ufunc(a, b)


def _fits(x: Any, temp: NDArray[Any]) -> bool:
    if isinstance(x, np.ndarray):
        return x.shape == temp.shape and x.dtype == temp.dtype
    return isinstance(x, float)


def _apply_ufunc(
    kind: type,
    tables: tuple[dict[Any, Any], dict[Any, Any], dict[Any, Any]],
    ufunc: Any,
    method: str,
    inputs: tuple[Any, ...],
    kwargs: dict[str, Any],
) -> Any:
    """A numpy ufunc called on a number of type ``kind`` (:class:`Dual`, :class:`Jet2`): its own version from
    the (unary, binary, reflected binary) ``tables``, or NotImplemented for anything else."""
    unary, binary, reflected = tables
    if method != "__call__" or kwargs:
        return NotImplemented
    if ufunc in unary:
        (x,) = inputs
        return unary[ufunc](x)
    if ufunc in binary:
        a, b = inputs
        return binary[ufunc](a, b) if isinstance(a, kind) else reflected[ufunc](b, a)
    return NotImplemented


def _one_minus_square(v: Any) -> Any:
    """``1 - v v``, in the memory of the product."""
    t = v * v
    return _into(np.subtract, 1.0, t, t)


def _sqrt(x: Dual) -> Dual:
    s = np.sqrt(x.v)
    t = 0.5 * x.d
    return Dual(s, _into(np.divide, t, s, t))


def _arctan(x: Dual) -> Dual:
    t = x.v * x.v
    return Dual(np.arctan(x.v), _into(np.divide, x.d, _into(np.add, 1.0, t, t), t))


#: The unary ufuncs of a :class:`Dual` x = (v, d): ufunc -> its value and derivative, chain rule applied.
_UNARY: dict[Any, Callable[[Dual], Dual]] = {
    np.sqrt: _sqrt,
    np.sin: lambda x: Dual(np.sin(x.v), np.cos(x.v) * x.d),
    np.cos: lambda x: Dual(np.cos(x.v), -np.sin(x.v) * x.d),
    np.arcsin: lambda x: Dual(np.arcsin(x.v), x.d / np.sqrt(_one_minus_square(x.v))),
    np.arctan: _arctan,
    np.negative: Dual.__neg__,
}
_BINARY = {np.add: Dual.__add__, np.subtract: Dual.__sub__, np.multiply: Dual.__mul__, np.true_divide: Dual.__truediv__}
_REFLECTED = {np.add: Dual.__radd__, np.subtract: Dual.__rsub__, np.multiply: Dual.__rmul__}
_REFLECTED[np.true_divide] = Dual.__rtruediv__


class Jet2:
    """A value and its first and second d/dz~, arrays of one shape: the second-order forward mode.

    The same operations and ufuncs as :class:`Dual` (product rule ``(ab)'' = a''b + 2a'b' + ab''``,
    chain rule ``f(x)'' = f''(x) x'^2 + f'(x) x''``); one object and about two thirds of the array
    operations of a dual of duals, which carries the first derivative twice.
    """

    __slots__ = ("d", "dd", "v")

    def __init__(self, v: Any, d: Any, dd: Any) -> None:
        self.v = v
        self.d = d
        self.dd = dd

    def __add__(self, o: Any) -> Jet2:
        if isinstance(o, Jet2):
            return Jet2(self.v + o.v, self.d + o.d, self.dd + o.dd)
        return Jet2(self.v + o, self.d, self.dd)

    __radd__ = __add__

    def __sub__(self, o: Any) -> Jet2:
        if isinstance(o, Jet2):
            return Jet2(self.v - o.v, self.d - o.d, self.dd - o.dd)
        return Jet2(self.v - o, self.d, self.dd)

    def __rsub__(self, o: Any) -> Jet2:
        return Jet2(o - self.v, -self.d, -self.dd)

    def __neg__(self) -> Jet2:
        return Jet2(-self.v, -self.d, -self.dd)

    def __mul__(self, o: Any) -> Jet2:
        if o is self:  # a square, with the same values as the general product (v dd = dd v)
            v_dd = self.v * self.dd
            return Jet2(self.v * self.v, 2.0 * (self.v * self.d), v_dd + 2.0 * (self.d * self.d) + v_dd)
        if isinstance(o, Jet2):
            return Jet2(
                self.v * o.v,
                self.d * o.v + self.v * o.d,
                self.dd * o.v + 2.0 * (self.d * o.d) + self.v * o.dd,
            )
        return Jet2(self.v * o, self.d * o, self.dd * o)

    __rmul__ = __mul__

    def __truediv__(self, o: Any) -> Jet2:
        if isinstance(o, Jet2):
            q = self.v / o.v
            dq = (self.d - q * o.d) / o.v
            return Jet2(q, dq, (self.dd - 2.0 * (dq * o.d) - q * o.dd) / o.v)
        return Jet2(self.v / o, self.d / o, self.dd / o)

    def __rtruediv__(self, o: Any) -> Jet2:
        q = o / self.v
        dq = -q * self.d / self.v
        return Jet2(q, dq, (-2.0 * (dq * self.d) - q * self.dd) / self.v)

    def __pow__(self, p: Any) -> Jet2:
        """``self ** p`` for a constant (float or complex) exponent p."""
        vp = self.v**p
        f1 = p * vp / self.v
        return _chain(self, vp, f1, (p - 1.0) * f1 / self.v)

    def cos_sin(self) -> tuple[Jet2, Jet2]:
        """``(cos(self), sin(self))`` from one cosine and one sine of the value."""
        c, s = np.cos(self.v), np.sin(self.v)
        d2 = self.d * self.d
        return Jet2(c, -s * self.d, -c * d2 - s * self.dd), Jet2(s, c * self.d, c * self.dd - s * d2)

    def __array_ufunc__(self, ufunc: Any, method: str, *inputs: Any, **kwargs: Any) -> Any:
        return _apply_ufunc(Jet2, (_JET_UNARY, _JET_BINARY, _JET_REFLECTED), ufunc, method, inputs, kwargs)


def _chain(x: Jet2, f0: Any, f1: Any, f2: Any) -> Jet2:
    """f(x) for a :class:`Jet2` x from f, f', f'' at its value (chain rule to second order)."""
    return Jet2(f0, f1 * x.d, f2 * (x.d * x.d) + f1 * x.dd)


def _jet_sqrt(x: Jet2) -> Jet2:
    s = np.sqrt(x.v)
    f1 = 0.5 / s
    return _chain(x, s, f1, -0.5 * f1 / x.v)


def _jet_arcsin(x: Jet2) -> Jet2:
    f1 = 1.0 / np.sqrt(1.0 - x.v * x.v)
    return _chain(x, np.arcsin(x.v), f1, x.v * (f1 * f1 * f1))


def _jet_arctan(x: Jet2) -> Jet2:
    f1 = 1.0 / (1.0 + x.v * x.v)
    return _chain(x, np.arctan(x.v), f1, -2.0 * x.v * (f1 * f1))


#: The unary ufuncs of a :class:`Jet2`: ufunc -> its value and two derivatives, chain rule applied.
_JET_UNARY: dict[Any, Callable[[Jet2], Jet2]] = {
    np.sqrt: _jet_sqrt,
    np.sin: lambda x: x.cos_sin()[1],
    np.cos: lambda x: x.cos_sin()[0],
    np.arcsin: _jet_arcsin,
    np.arctan: _jet_arctan,
    np.negative: Jet2.__neg__,
}
_JET_BINARY = {np.add: Jet2.__add__, np.subtract: Jet2.__sub__, np.multiply: Jet2.__mul__}
_JET_BINARY[np.true_divide] = Jet2.__truediv__
_JET_REFLECTED = {np.add: Jet2.__radd__, np.subtract: Jet2.__rsub__, np.multiply: Jet2.__rmul__}
_JET_REFLECTED[np.true_divide] = Jet2.__rtruediv__


def real_part(x: Any) -> Any:
    """The real value carried by a float, complex, :class:`Dual` or :class:`Jet2` number (array)."""
    return real_part(x.v) if isinstance(x, (Dual, Jet2)) else np.real(x)


def derivative_order(x: Any) -> int:
    """Highest derivative a number carries: 0 real, 1 complex or :class:`Dual`, 2 a :class:`Jet2` or a dual of duals."""
    if isinstance(x, Jet2):
        return 2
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
        res = [[x.v, x.d, x.dd] for x in fn(Jet2(zd, np.ones_like(z), np.zeros_like(z)))]
    low = z < floor
    if low.any():
        for r, v in zip(res, fn(z[low]), strict=True):
            r[0][low] = v
    return res


def derivatives(
    fn: Callable[[Any], tuple[Any, ...]], z: ArrayLike, order: int = 1, *, floor: float = DERIVATIVE_Z_FLOOR
) -> list[list[FloatArray]]:
    """Values and derivatives up to ``order`` (0, 1 or 2) of a function of z~ written generically.

    ``fn`` maps z~ (float array, complex array, :class:`Dual` or :class:`Jet2`, shape (m,)) to a
    tuple of results of that type and shape, with only arithmetic and the functions :class:`Dual`
    supports (no ``abs``, comparisons or ``np.linalg``); ``z`` (m,) float, z~ >= 0. Returns, per
    output of ``fn``, ``[f, f', f'']`` up to ``order``, (m,) float each, exact to round-off
    (forward mode, a :class:`Jet2` for d2/dz~2), evaluated in chunks of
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
