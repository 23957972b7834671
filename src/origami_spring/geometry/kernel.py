"""The geometry kernel, written once and generic over the number type: radius solve, vertices, angles.

Every function here takes z~ as a float array, a complex array (complex step) or a
:class:`~origami_spring.geometry.numerics.Dual` (forward mode) and returns the same type, so values
and exact derivatives d/dz~ (and d2/dz~2) all come from this one code
(:func:`~origami_spring.geometry.numerics.derivatives`).

* Circumference condition (S5, S9, S13; ERRATA 1) of :mod:`~origami_spring.geometry.kinematics`.
* Vertex lattice (ERRATA, "How the whole spring is assembled"; S15, S18, S21 generalised)::

      P(s, j) = (r cos(s beta - j alpha), r sin(s beta - j alpha), s a sin(phi') + j a sin(phi))

  ``s`` counts small-pitch steps (H_s = P(s, 0)), ``j`` large-pitch steps up from H_s.
* Folding angles of the unit cell (Notes S2.4-S2.6 generalised, ERRATA 8), see :func:`cell_angles`.

Vectors are tuples of three coordinate arrays so that only elementwise operations are used.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

import numpy as np

from origami_spring.constants import RADIUS_NEWTON_ITERATIONS, RADIUS_RESIDUAL_TOL
from origami_spring.errors import ConvergenceError
from origami_spring.geometry.numerics import Dual, Jet2, derivative_order, in_chunks, real_part

__all__ = ["ANGLE_NAMES", "Lattice", "arc_angles", "cell_angles", "lattice_point", "sin_phi_prime"]

Num = Any  # float/complex ndarray or Dual, one shape throughout a computation
Vec = tuple[Num, Num, Num]

#: The folding angles :func:`cell_angles` can form (fields of ``folded.FoldAngles``).
ANGLE_NAMES: tuple[str, ...] = ("omega1", "omega1_dihedral", "omega_b", "omega2", "omega2_dihedral")


def _num(z: Any) -> Num:
    return z if isinstance(z, (Dual, Jet2)) else np.asarray(z)


def sin_phi_prime(k: int, z: Any) -> Num:
    """sin(phi') = (k-1)/(k+1) z~ (S2, S8, S12; ERRATA 1)."""
    return (k - 1) / (k + 1) * _num(z)


def _newton_step(k: int, x: Num, rho: Num, rho_v: Any) -> Num:
    """One Newton step on ``h(x) = (k-1) asin(rho x) + (k+1) asin(x) - pi``; ``rho_v`` the real part of rho.

    The slope dh/dx is taken in real arithmetic, at the real parts of x and rho: the value is that of
    a full Newton step, and for a number carrying derivatives the step (a chord step) makes the root
    right to one more derivative order, since the slope's own derivatives would enter only
    multiplied by h, which is of the order being corrected.
    """
    y = rho * x
    h = (k - 1) * np.arcsin(y) + (k + 1) * np.arcsin(x) - math.pi
    x_v, y_v = real_part(x), real_part(y)
    dh = (k - 1) * rho_v / np.sqrt(1.0 - y_v * y_v) + (k + 1) / np.sqrt(1.0 - x_v * x_v)
    return x - h / dh


def arc_angles(k: int, z: Any) -> tuple[Num, Num, Num]:
    """Solve the circumference condition of k ribbons at z~ ((m,) float, complex or Dual).

    Returns ``alpha, beta`` ((m,) rad, the arc angles of a large- and a small-pitch edge seen from
    the axis) and ``r_over_a`` ((m,), the cylinder radius over the side a).

    With ``x = sin(beta/2)`` and ``rho = cos(phi)/cos(phi')`` the condition reads
    ``h(x) = (k-1) asin(rho x) + (k+1) asin(x) - pi = 0``, increasing and smooth for x <= sin(pi/3).
    Newton in real arithmetic from ``x0 = sin(pi / ((k-1) rho + k + 1))`` (exact at z~ = 0 and 1)
    converges to round-off in three steps for every z~ in [0, 1] and k >= 2. For a number carrying
    derivatives, Newton steps in that number type follow, one per derivative order, each with the
    real slope dh/dx (each step adds one order to which the root is right: the first gives the
    implicit function theorem's ``dx = -h_rho drho / h_x`` at the real root, the second the exact
    second derivative). The residual is checked in every case. Long float arrays are solved in
    cache-resident slices (:func:`~origami_spring.geometry.numerics.in_chunks`).
    """
    return in_chunks(lambda x: _arc_angles(k, x), _num(z))


def _arc_angles(k: int, z: Num) -> tuple[Num, Num, Num]:
    """:func:`arc_angles` for z~ of one number type, solved whole."""
    zz = z * z
    cp2 = 1.0 - ((k - 1) / (k + 1)) ** 2 * zz  # cos^2(phi')
    rho = np.sqrt((1.0 - zz) / cp2)  # cos(phi) / cos(phi')
    rho_v = real_part(rho)
    x = np.sin(math.pi / ((k - 1) * rho_v + (k + 1)))
    for _ in range(RADIUS_NEWTON_ITERATIONS):
        x = _newton_step(k, x, rho_v, rho_v)
    for _ in range(derivative_order(z)):
        x = _newton_step(k, x, rho, rho_v)
    half_alpha, half_beta = np.arcsin(rho * x), np.arcsin(x)
    res = (k - 1) * real_part(half_alpha) + (k + 1) * real_part(half_beta) - math.pi
    if not (np.abs(res) <= RADIUS_RESIDUAL_TOL).all():  # NaN fails too
        raise ConvergenceError(f"circumference condition not solved: max residual {np.max(np.abs(res)):.3e} rad")
    return 2.0 * half_alpha, 2.0 * half_beta, np.sqrt(cp2) / (2.0 * x)


class Lattice:
    """Vertex lattice of a 2k-gon spring of side ``a`` (mm) at z~ (any number type).

    Holds alpha, beta, beta/2 (rad), the radius r (mm) and sin(phi') in that number type.
    """

    __slots__ = ("_xy", "a", "alpha", "beta", "half_beta", "k", "r", "sp", "z")

    def __init__(self, k: int, a: float, z: Any) -> None:
        self.k, self.a, self.z = k, a, _num(z)
        self.alpha, self.beta, r_over_a = arc_angles(k, self.z)
        self.half_beta = 0.5 * self.beta
        self.r = a * r_over_a
        self.sp = sin_phi_prime(k, self.z)
        self._xy: dict[tuple[int, int], tuple[Num, Num]] = {}

    def column(self) -> Lattice:
        """This lattice with every (m,) array (float or complex) as a column (m, 1), to broadcast with (V,) indices."""
        out = Lattice.__new__(Lattice)
        out.k, out.a, out._xy = self.k, self.a, {}
        out.z, out.alpha, out.beta = self.z[:, None], self.alpha[:, None], self.beta[:, None]
        out.half_beta, out.r, out.sp = self.half_beta[:, None], self.r[:, None], self.sp[:, None]
        return out

    def xy(self, m: int, j: int) -> tuple[Num, Num]:
        """``(r cos t, r sin t)``, mm, at the lattice angle ``t = m beta/2 - j alpha`` (ints m, j), each formed once.

        The angle 0 needs no cosine and sine, and the negative of a formed angle reuses it (cos even,
        sin odd): the same values as forming them.
        """
        if (m, j) not in self._xy:
            if (-m, -j) in self._xy:
                x, y = self._xy[-m, -j]
                self._xy[m, j] = (x, -y)
            elif m == 0 and j == 0:
                self._xy[m, j] = (self.r, 0.0 * self.r)
            else:
                self._xy[m, j] = _polar(self, m, j)
        return self._xy[m, j]


def _polar(lat: Lattice, m: Any, j: Any) -> tuple[Num, Num]:
    """``(r cos t, r sin t)``, mm, at ``t = m beta/2 - j alpha`` (ints or integer arrays)."""
    t = _combination(m, lat.half_beta, -j, lat.alpha)
    c, si = t.cos_sin() if isinstance(t, (Dual, Jet2)) else (np.cos(t), np.sin(t))
    return lat.r * c, lat.r * si


def lattice_point(lat: Lattice, s: Any, j: Any, turn: int = 0) -> Vec:
    """Vertex P(s, j) (module docstring), mm; ``s``, ``j`` ints or integer arrays broadcasting with z~.

    With ``turn`` the frame is turned about the axis by ``turn`` beta/2 (the angle of P becomes
    ``(2s - turn) beta/2 - j alpha``, the same as ``s beta - j alpha`` for turn 0). For int s, j the
    x and y come from :meth:`Lattice.xy` (formed once per angle).
    """
    x, y = lat.xy(2 * s - turn, j) if isinstance(s, int) and isinstance(j, int) else _polar(lat, 2 * s - turn, j)
    return x, y, lat.a * _combination(s, lat.sp, j, lat.z)


def _combination(s: Any, u: Num, j: Any, w: Num) -> Num:
    """``s u + j w`` for integer factors s, j (ints or arrays); a term whose factor is the int 0 is left out.

    Exactly the same values (``x + 0 w = x``), without the array operations on zeros that most
    vertices of a facet (``P(i, 0)``, ``P(0, j)``) would cost.
    """
    if isinstance(j, int) and j == 0:
        return s * u
    if isinstance(s, int) and s == 0:
        return j * w
    return s * u + j * w


def _sub(u: Vec, w: Vec) -> Vec:
    return u[0] - w[0], u[1] - w[1], u[2] - w[2]


def _add(u: Vec, w: Vec) -> Vec:
    return u[0] + w[0], u[1] + w[1], u[2] + w[2]


def _scale(u: Vec, c: Num) -> Vec:
    return u[0] * c, u[1] * c, u[2] * c


def _dot(u: Vec, w: Vec) -> Num:
    return u[0] * w[0] + u[1] * w[1] + u[2] * w[2]


def _mean(points: list[Vec]) -> Vec:
    n = float(len(points))
    sx, sy, sz = (sum((p[i] for p in points[1:]), points[0][i]) for i in range(3))
    return sx / n, sy / n, sz / n


def _angle(u: Vec, w: Vec) -> Num:
    """Angle in [0, pi] between u and w as ``2 atan(|u^ - w^| / |u^ + w^|)``.

    Keeps full precision where ``arccos`` of a dot product loses half the digits; uses no ``abs``
    so that it is complex-step safe.
    """
    # divide/over: s = 0 means the angle is exactly pi (arctan(inf)); subnormal lengths near z~ = 0
    with np.errstate(divide="ignore", over="ignore", invalid="ignore"):
        un = _scale(u, 1.0 / np.sqrt(_dot(u, u)))
        wn = _scale(w, 1.0 / np.sqrt(_dot(w, w)))
        d, s = _sub(un, wn), _add(un, wn)
        return 2.0 * np.arctan(np.sqrt(_dot(d, d) / _dot(s, s)))


def _half_plane_angle(p: Vec, q: Vec, x: Vec, y: Vec) -> Num:
    """Dihedral angle at the line pq between the half-planes through x and through y."""
    e = _sub(q, p)
    with np.errstate(divide="ignore", invalid="ignore"):
        e = _scale(e, 1.0 / np.sqrt(_dot(e, e)))
    u, w = _sub(x, p), _sub(y, p)
    return _angle(_sub(u, _scale(e, _dot(u, e))), _sub(w, _scale(e, _dot(w, e))))


def _facet_0_vertex(k: int, i: int) -> tuple[int, int]:
    """Lattice indices (s, j) of vertex w_i of facet 0 (see :func:`cell_angles`), 0 <= i < 2k."""
    return (i, 0) if i <= k + 1 else (0, 2 * k - i)


def _centring_turn(k: int, vertices: list[int]) -> int:
    """The turn, k or k + 1, of the frame in which the facet-0 vertices w_i (i in ``vertices``) need the
    fewest cosine-sine pairs (:meth:`Lattice.xy`: one per angle up to sign, none for the angle 0)."""

    def pairs(turn: int) -> int:
        angles = {(2 * s - turn, j) for s, j in (_facet_0_vertex(k, i) for i in vertices)}
        return len({max(t, (-t[0], -t[1])) for t in angles} - {(0, 0)})

    return min((k, k + 1), key=pairs)


def cell_angles(k: int, a: float, z: Any, names: tuple[str, ...] = ANGLE_NAMES) -> dict[str, Num]:
    """The requested folding angles (rad) at z~ (any number type), from the lattice vertices.

    Facet 0 has vertices ``w_i = P(i, 0)`` for i = 0 … k+1 and ``P(0, 2k - i)`` for i = k+2 … 2k-1
    (k-1 large-pitch steps up from H_0, then k+1 small-pitch steps); facet k, the next facet of
    ribbon 0, has the same vertices with s shifted by k. They share the primary crease w_k w_{k+1}.
    (Its centroid is formed from its own vertices, not by rotating facet 0's: at z~ = 0 the rotation's
    round-off, 1e-16, would swamp the complex step's 1e-30.) The angles are defined in
    :class:`~origami_spring.geometry.folded.FoldAngles` (S16-S23 generalised, Fig. S3, ERRATA 8).
    """
    lat = Lattice(k, a, z)
    cache: dict[tuple[int, int], Vec] = {}

    def facet_0(turn: int) -> Callable[[int], Vec]:
        """``w(i)``, vertex i of facet 0, in the frame turned by ``turn`` beta/2 (each formed once)."""

        def w(i: int) -> Vec:
            i %= 2 * k
            if (i, turn) not in cache:
                cache[i, turn] = lattice_point(lat, *_facet_0_vertex(k, i), turn)
            return cache[i, turn]

        return w

    # The angles do not depend on the frame. With the dihedral angles (all vertices of facet 0) all
    # are formed in the lattice frame, sharing vertices; otherwise omega_b and omega2 each in the
    # frame turned to centre its vertices, where they lie in mirror pairs w_i, w_(turn-i) that share
    # a cosine and sine (Lattice.xy).
    w = facet_0(0)
    lattice_frame = "omega1_dihedral" in names or "omega2_dihedral" in names
    out: dict[str, Num] = {}
    if "omega1" in names:
        out["omega1"] = np.arcsin(lat.z) + np.arcsin(lat.sp)
    if "omega1_dihedral" in names:
        m0 = _mean([w(i) for i in range(2 * k)])
        facet_k = [lattice_point(lat, k + i, 0) for i in range(k + 2)]
        facet_k += [lattice_point(lat, k, 2 * k - i) for i in range(k + 2, 2 * k)]
        out["omega1_dihedral"] = _half_plane_angle(w(k), w(k + 1), m0, _mean(facet_k))
    if "omega_b" in names:
        wb = w if lattice_frame else facet_0(_centring_turn(k, [0, 1, k, k + 1]))
        o = _mean([wb(0), wb(1), wb(k), wb(k + 1)])
        out["omega_b"] = math.pi - _angle(_sub(wb(0), o), _sub(wb(k), o))
    if "omega2" in names:
        ends = [s2 // 2 + i for s2 in (k, 3 * k) for i in range(1 + s2 % 2)]  # of point(k), point(3k)
        wd = w if lattice_frame else facet_0(_centring_turn(k, [0, k, *ends]))

        def point(s2: int) -> Vec:
            return wd(s2 // 2) if s2 % 2 == 0 else _scale(_add(wd(s2 // 2), wd(s2 // 2 + 1)), 0.5)

        od = _scale(_add(wd(0), wd(k)), 0.5)
        out["omega2"] = math.pi - _angle(_sub(point(k), od), _sub(point(3 * k), od))
    if "omega2_dihedral" in names:
        half_small = _mean([w(i) for i in range(k + 1)])
        half_large = _mean([w(i) for i in range(k, 2 * k)] + [w(0)])
        out["omega2_dihedral"] = math.pi - _half_plane_angle(w(0), w(k), half_small, half_large)
    return out
