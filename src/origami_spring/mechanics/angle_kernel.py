"""Fast kernel: folding angles and their exact d/dz~ in real forward-mode arithmetic (issue 3).

Same geometry and the same operations as :func:`origami_spring.geometry.folded._fold_angles_raw` (vertex
positions of the ERRATA assembly, S15-S23 generalised, ERRATA 8), but

* every quantity is a dual number ``(value, d/dz~)`` of real (m,) arrays instead of a complex
  number ``value + i h d/dz~`` (real transcendental functions are several times cheaper than
  complex ones);
* only the facet vertices an angle needs are formed, one (m,) array per coordinate, and the
  second facet's centroid is the first's rotated by ``k beta`` about the axis and raised by
  ``k a sin(phi')`` (facet t = k is facet 0 moved along the helix);
* the arc angles come from the same Newton solve in real arithmetic, and their derivative from
  the implicit function theorem on ``h(x, rho) = (k-1) asin(rho x) + (k+1) asin(x) - pi = 0``:
  ``dx/dz~ = -(dh/drho) (drho/dz~) / (dh/dx)``.

Values and first derivatives agree with the complex-step path of
:func:`~folded.folding_angles` / :func:`~folded.folding_angle_derivatives`
to round-off (tests/test_mechanics_angle_kernel.py). At z~ below :data:`_SMALL_Z` (where several
angles have a square-root point at z~ = 0 and the dual ``0/0`` of the complex step's limit is not
reproduced) the entries are taken from the complex-step kernel itself.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import NDArray

from origami_spring.constants import COMPLEX_STEP, RADIUS_NEWTON_ITERATIONS
from origami_spring.geometry.folded import _fold_angles_raw

FloatArray = NDArray[np.float64]

#: z~ below this are evaluated by the complex-step kernel (a handful of points in practice).
_SMALL_Z = 1e-6


class _Dual:
    """A value and its d/dz~, both (m,) float arrays (forward-mode automatic differentiation)."""

    __slots__ = ("d", "v")

    def __init__(self, v: Any, d: Any) -> None:
        self.v = v
        self.d = d

    def __add__(self, o: _Dual | float) -> _Dual:
        if isinstance(o, _Dual):
            return _Dual(self.v + o.v, self.d + o.d)
        return _Dual(self.v + o, self.d)

    __radd__ = __add__

    def __sub__(self, o: _Dual | float) -> _Dual:
        if isinstance(o, _Dual):
            return _Dual(self.v - o.v, self.d - o.d)
        return _Dual(self.v - o, self.d)

    def __rsub__(self, o: float) -> _Dual:
        return _Dual(o - self.v, -self.d)

    def __neg__(self) -> _Dual:
        return _Dual(-self.v, -self.d)

    def __mul__(self, o: _Dual | float) -> _Dual:
        if isinstance(o, _Dual):
            return _Dual(self.v * o.v, self.d * o.v + self.v * o.d)
        return _Dual(self.v * o, self.d * o)

    __rmul__ = __mul__

    def __truediv__(self, o: _Dual | float) -> _Dual:
        if isinstance(o, _Dual):
            q = self.v / o.v
            return _Dual(q, (self.d - q * o.d) / o.v)
        return _Dual(self.v / o, self.d / o)


def _sqrt(x: _Dual) -> _Dual:
    s = np.sqrt(x.v)
    return _Dual(s, 0.5 * x.d / s)


def _atan(x: _Dual) -> _Dual:
    return _Dual(np.arctan(x.v), x.d / (1.0 + x.v * x.v))


def _asin(x: _Dual) -> _Dual:
    return _Dual(np.arcsin(x.v), x.d / np.sqrt(1.0 - x.v * x.v))


Vec = tuple[_Dual, _Dual, _Dual]


def _vsub(u: Vec, w: Vec) -> Vec:
    return (u[0] - w[0], u[1] - w[1], u[2] - w[2])


def _vadd(u: Vec, w: Vec) -> Vec:
    return (u[0] + w[0], u[1] + w[1], u[2] + w[2])


def _vscale(u: Vec, c: _Dual | float) -> Vec:
    return (u[0] * c, u[1] * c, u[2] * c)


def _dot(u: Vec, w: Vec) -> _Dual:
    return u[0] * w[0] + u[1] * w[1] + u[2] * w[2]


def _mean(points: list[Vec]) -> Vec:
    n = float(len(points))
    sx, sy, sz = points[0]
    for p in points[1:]:
        sx, sy, sz = sx + p[0], sy + p[1], sz + p[2]
    return (sx / n, sy / n, sz / n)


def _angle(u: Vec, w: Vec) -> _Dual:
    """Angle in [0, pi) between u and w, ``2 atan(|u^ - w^| / |u^ + w^|)`` (as folded._angle)."""
    with np.errstate(divide="ignore", over="ignore", invalid="ignore"):
        un = _vscale(u, _inv(_sqrt(_dot(u, u))))
        wn = _vscale(w, _inv(_sqrt(_dot(w, w))))
        d, s = _vsub(un, wn), _vadd(un, wn)
        return 2.0 * _atan(_sqrt(_dot(d, d) / _dot(s, s)))


def _inv(x: _Dual) -> _Dual:
    q = 1.0 / x.v
    return _Dual(q, -x.d * q * q)


def _half_plane_angle(p: Vec, q: Vec, x: Vec, y: Vec) -> _Dual:
    """Dihedral angle at line pq between the half-planes through x and y (as folded._half_plane_angle)."""
    e = _vsub(q, p)
    e = _vscale(e, _inv(_sqrt(_dot(e, e))))
    u = _vsub(x, p)
    w = _vsub(y, p)
    u = _vsub(u, _vscale(e, _dot(u, e)))
    w = _vsub(w, _vscale(e, _dot(w, e)))
    return _angle(u, w)


def _arc(k: int, z: FloatArray) -> tuple[_Dual, _Dual, _Dual]:
    """alpha, beta (rad) and r/a as duals; the solve of kinematics.arc_angles in real arithmetic."""
    c2 = ((k - 1) / (k + 1)) ** 2
    zz = z * z
    cp2 = 1.0 - c2 * zz
    rho2 = (1.0 - zz) / cp2
    rho = np.sqrt(rho2)
    # d(rho^2)/dz = (-2z cp2 + 2 c2 z (1 - z^2)) / cp2^2 = 2 z (c2 - 1) / cp2^2
    drho = z * (c2 - 1.0) / (cp2 * cp2 * rho)
    x = np.sin(math.pi / ((k - 1) * rho + (k + 1)))
    for _ in range(RADIUS_NEWTON_ITERATIONS):
        y = rho * x
        h = (k - 1) * np.arcsin(y) + (k + 1) * np.arcsin(x) - math.pi
        dh = (k - 1) * rho / np.sqrt(1.0 - y * y) + (k + 1) / np.sqrt(1.0 - x * x)
        x = x - h / dh
    y = rho * x
    sy = np.sqrt(1.0 - y * y)
    dh_dx = (k - 1) * rho / sy + (k + 1) / np.sqrt(1.0 - x * x)
    dx = -((k - 1) * x / sy) * drho / dh_dx
    xd = _Dual(x, dx)
    half_alpha = _asin(_Dual(y, drho * x + rho * dx))
    half_beta = _asin(xd)
    scp = np.sqrt(cp2)
    r_over_a = _Dual(scp, -c2 * z / scp) / (2.0 * xd)
    return 2.0 * half_alpha, 2.0 * half_beta, r_over_a


def _dual_angles(k: int, a: float, z: FloatArray, names: tuple[str, ...]) -> dict[str, _Dual]:
    """The requested FoldAngles fields (``omega1`` ...) as duals at z of shape (m,) float."""
    alpha, beta, r_over_a = _arc(k, z)
    r = r_over_a * a
    sp = _Dual((k - 1) / (k + 1) * z, np.full_like(z, (k - 1) / (k + 1)))
    zd = _Dual(z, np.ones_like(z))
    cache: dict[tuple[int, int], Vec] = {}

    def vertex(s: int, j: int) -> Vec:
        key = (s, j)
        if key not in cache:
            ang = beta * float(s) - alpha * float(j)
            c, si = np.cos(ang.v), np.sin(ang.v)
            cache[key] = (
                _Dual(r.v * c, r.d * c - r.v * si * ang.d),
                _Dual(r.v * si, r.d * si + r.v * c * ang.d),
                (sp * float(s) + zd * float(j)) * a,
            )
        return cache[key]

    def f0(i: int) -> Vec:
        """Vertex i of facet 0 (ordering of folded._cell_facets)."""
        i %= 2 * k
        return vertex(i, 0) if i <= k + 1 else vertex(0, 2 * k - i)

    def point(s2: int) -> Vec:
        if s2 % 2 == 0:
            return f0(s2 // 2)
        return _vscale(_vadd(f0(s2 // 2), f0(s2 // 2 + 1)), 0.5)

    out: dict[str, _Dual] = {}
    if "omega1" in names:
        out["omega1"] = _asin(zd) + _asin(sp)
    if "omega1_dihedral" in names:
        m0 = _mean([f0(i) for i in range(2 * k)])
        kb = beta * float(k)
        c, s = _Dual(np.cos(kb.v), -np.sin(kb.v) * kb.d), _Dual(np.sin(kb.v), np.cos(kb.v) * kb.d)
        mk = (c * m0[0] - s * m0[1], s * m0[0] + c * m0[1], m0[2] + sp * (k * a))
        out["omega1_dihedral"] = _half_plane_angle(f0(k), f0(k + 1), m0, mk)
    if "omega_b" in names:
        o = _mean([f0(0), f0(1), f0(k), f0(k + 1)])
        out["omega_b"] = math.pi - _angle(_vsub(f0(0), o), _vsub(f0(k), o))
    od = _vscale(_vadd(f0(0), f0(k)), 0.5)
    if "omega2" in names:
        out["omega2"] = math.pi - _angle(_vsub(point(k), od), _vsub(point(3 * k), od))
    if "omega2_dihedral" in names:
        half_small = _mean([f0(i) for i in range(k + 1)])
        half_large = _mean([f0(i) for i in range(k, 2 * k)] + [f0(0)])
        out["omega2_dihedral"] = math.pi - _half_plane_angle(f0(0), f0(k), half_small, half_large)
    return out


_FIELDS = ("omega1", "omega1_dihedral", "omega_b", "omega2", "omega2_dihedral")


def angles_and_derivatives(
    k: int, a: float, z: FloatArray, names: tuple[str, ...]
) -> dict[str, tuple[FloatArray, FloatArray]]:
    """Requested folding angles (rad) and their d/dz~ at z~ of shape (m,), as (value, derivative).

    ``names`` are :class:`~origami_spring.geometry.folded.FoldAngles` field names; ``a`` is the side, mm.
    Identical to round-off to the complex-step kernel, which it falls back to for z~ < 1e-6.
    """
    z = np.asarray(z, dtype=np.float64)
    small = z < _SMALL_Z
    duals = _dual_angles(k, a, np.where(small, 0.5, z), names)
    out = {n: (np.asarray(duals[n].v, dtype=np.float64), np.asarray(duals[n].d, dtype=np.float64)) for n in names}
    if np.any(small):
        raw = _fold_angles_raw(k, a, z[small] + 1j * COMPLEX_STEP)
        for n in names:
            v = raw[_FIELDS.index(n)]
            out[n][0][small] = np.real(v)
            out[n][1][small] = np.imag(v) / COMPLEX_STEP
    return out
