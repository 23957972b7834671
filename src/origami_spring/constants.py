"""Named tolerances and physical constants, defined once (trimesh ``constants.py`` style)."""

from __future__ import annotations

#: Newton iterations of the circumference condition (fixed count keeps it vectorised and
#: complex-step safe). From the end-exact initial guess the step after the third is < 1e-15 rad for
#: every k >= 2 and z~ in [0, 1]; the residual is checked after the loop.
RADIUS_NEWTON_ITERATIONS: int = 3
#: Largest accepted residual of the circumference condition, rad.
RADIUS_RESIDUAL_TOL: float = 1e-11
#: Complex-step size used for derivatives d/dz~ (exact to round-off for analytic functions).
COMPLEX_STEP: float = 1e-30
#: Gravitational acceleration, mm/s^2.
GRAVITY_MM_S2: float = 9806.65
#: Triangle-triangle intersection tolerance, mm (solver contact check): signed vertex-plane
#: distances within it count as "on the plane", and intersection segments / coplanar overlaps must
#: be longer than it, so touching, shared-edge and shared-vertex contacts are not interpenetration.
TRIANGLE_INTERSECTION_TOL_MM: float = 1e-6
#: Derivatives d/dz~ at z~ below this are taken at it: several folding angles have a square-root
#: point at z~ = 0 (forward mode gives 0/0 there); at 1e-9 forward mode and the complex step agree
#: to 1e-13 and differ from the one-sided limit at 0 by ~1e-9 |f''|.
DERIVATIVE_Z_FLOOR: float = 1e-9
#: z~ values evaluated per call of a differentiated kernel (bounds memory to a few dozen arrays of
#: this length; 16384 measured fastest, cache-resident, in benchmarks/bench_mechanics.py).
DERIVATIVE_CHUNK: int = 16384
