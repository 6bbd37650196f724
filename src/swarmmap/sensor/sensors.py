"""The robots' sensors, computed for every robot at once (section 2.1): IR, ground, compass.

Numba functions called by the per-cycle kernel (:mod:`swarmmap.sensor.kernel`). The 8 obstacle
IR sensors see walls, other workers and the database robot; the 9th sees walls only. A ray
starts at the robot's centre (a ray cast from the rim would miss an obstacle the robot already
touches) and a reading is ``1 - d / range`` clipped to [0, 1], where d is the
distance from the robot's rim to the first obstacle along the ray, plus Gaussian noise.

The walls here are the exact circle (round arenas) or the four lines (square arena); the
physics uses a polygon that lies outside the circle by at most R (1/cos(pi/N) - 1), 0.08 mm
for the big arena's 256 segments. ``World.ray_reading`` (one pymunk ray query per ray) is the
slow reference these readings are tested against.
"""

from __future__ import annotations

import math

import numba

from swarmmap.sensor.params import (
    PF_COMPASS_NOISE,
    PF_COMPASS_RES,
    PF_IR_NOISE,
    PF_IR_RANGE,
    PF_MEETING_IR,
    PF_RADIUS,
    PF_WALL,
    PI_CONTACT,
    PI_DB,
    PI_SQUARE,
)
from swarmmap.sensor.world import HIT_DB, HIT_NONE, HIT_WALL

__all__ = [
    "N_IR",
    "compass",
    "ground",
    "ir_readings",
    "on_spot",
    "ray_circle",
    "ray_wall",
    "wrap",
]

N_IR = 9
"""8 obstacle sensors and the walls-only 9th (index 8)."""

_INF = math.inf


@numba.njit(cache=True)
def wrap(a: float) -> float:
    """An angle wrapped to [-pi, pi)."""
    return (a + math.pi) % (2.0 * math.pi) - math.pi


@numba.njit(cache=True)
def ray_wall(x: float, y: float, ux: float, uy: float, square: int, wall: float) -> float:
    """Distance from (x, y) along the unit vector (ux, uy) to the arena's wall.

    ``wall`` is the radius (round) or half side (square); (x, y) is inside the arena.
    """
    if square:
        t = _INF
        if ux > 0.0:
            t = min(t, (wall - x) / ux)
        elif ux < 0.0:
            t = min(t, (-wall - x) / ux)
        if uy > 0.0:
            t = min(t, (wall - y) / uy)
        elif uy < 0.0:
            t = min(t, (-wall - y) / uy)
        return t
    b = x * ux + y * uy
    c = x * x + y * y - wall * wall
    disc = b * b - c
    if disc < 0.0:  # only when (x, y) lies outside the circle and the ray misses it
        return 0.0
    return -b + math.sqrt(disc)


@numba.njit(cache=True)
def ray_circle(dx: float, dy: float, ux: float, uy: float, r: float) -> float:
    """Distance along (ux, uy) from the origin to a circle of radius r centred at (dx, dy).

    0 when the origin lies inside the circle, infinity when the ray misses it.
    """
    c = dx * dx + dy * dy - r * r
    if c <= 0.0:
        return 0.0
    b = dx * ux + dy * uy
    if b <= 0.0:
        return _INF
    disc = b * b - c
    if disc < 0.0:
        return _INF
    return b - math.sqrt(disc)


@numba.njit(cache=True)
def ir_readings(x, y, th, angles, pf, pi, d2, noise, ir, hit, seen):
    """IR readings of every robot (section 2.1), noise included.

    Parameters
    ----------
    x, y, th
        True centres [m] and headings [rad] of the n workers, shape (n,).
    angles
        Sensor directions relative to the heading [rad], shape (9,); index 8 sees walls only.
    pf, pi
        The packed parameters (:func:`swarmmap.sensor.params.pack`).
    d2
        Squared centre distances between workers, shape (n, n).
    noise
        Standard normal draws, shape (n, >= 9); column k perturbs sensor k.
    ir, hit
        Out: readings in [0, 1] and what each ray hit (worker index, HIT_DB, HIT_WALL,
        HIT_NONE), shape (n, 9).
    seen
        Out: seen[i, j] = 1 when a ray of worker i reads worker j at or above the meeting
        threshold, else 0, shape (n, n); seen[i, i] is unused.
    """
    n = x.shape[0]
    r = pf[PF_RADIUS]
    rng = pf[PF_IR_RANGE]
    reach = r + rng
    sigma = pf[PF_IR_NOISE]
    meet = pf[PF_MEETING_IR]
    square = pi[PI_SQUARE]
    wall = pf[PF_WALL]
    db = pi[PI_DB]
    others = n if pi[PI_CONTACT] else 0  # the ablation: workers unseen by each other
    near2 = (2.0 * r + rng) ** 2
    n_ir = angles.shape[0]
    for i in range(n):
        for j in range(n):
            seen[i, j] = 0
        c0 = math.cos(th[i])
        s0 = math.sin(th[i])
        for k in range(n_ir):
            ca = math.cos(angles[k])
            sa = math.sin(angles[k])
            ux = c0 * ca - s0 * sa
            uy = s0 * ca + c0 * sa
            t = ray_wall(x[i], y[i], ux, uy, square, wall)
            what = HIT_WALL
            if k < n_ir - 1:
                if db:
                    tdb = ray_circle(-x[i], -y[i], ux, uy, r)
                    if tdb < t:
                        t = tdb
                        what = HIT_DB
                for j in range(others):
                    if j == i or d2[i, j] >= near2:
                        continue
                    tj = ray_circle(x[j] - x[i], y[j] - y[i], ux, uy, r)
                    if tj < t:
                        t = tj
                        what = j
            if t >= reach:
                value = 0.0
                what = HIT_NONE
            else:
                value = 1.0 - (t - r) / rng
                value = min(1.0, max(0.0, value))
            if sigma > 0.0:
                value = min(1.0, max(0.0, value + sigma * noise[i, k]))
            ir[i, k] = value
            hit[i, k] = what
            if what >= 0 and value >= meet:
                seen[i, what] = 1


@numba.njit(cache=True)
def ground(x: float, y: float, patch_xy, n_obj: int, square: int, half: float) -> int:
    """Index of the patch under the point (x, y) (the ground sensor at the robot's centre), or -1.

    ``half`` is a patch's radius (round arenas) or half side (square arena).
    """
    h2 = half * half
    for o in range(n_obj):
        dx = x - patch_xy[o, 0]
        dy = y - patch_xy[o, 1]
        if square:
            if abs(dx) <= half and abs(dy) <= half:
                return o
        elif dx * dx + dy * dy <= h2:
            return o
    return -1


@numba.njit(cache=True)
def on_spot(x: float, y: float, cx: float, cy: float, square: int, half: float) -> bool:
    """Whether (x, y) lies on the patch-sized spot centred at (cx, cy): the numba twin of
    :meth:`swarmmap.world.geometry.Arena.on_patch` (``half``: radius, or half side if square)."""
    dx = x - cx
    dy = y - cy
    if square:
        return abs(dx) <= half and abs(dy) <= half
    return math.hypot(dx, dy) <= half


@numba.njit(cache=True)
def compass(theta: float, z: float, pf) -> float:
    """Compass reading [rad] in [-pi, pi): the heading plus noise, quantised to the resolution."""
    a = theta + pf[PF_COMPASS_NOISE] * z
    res = pf[PF_COMPASS_RES]
    if res > 0.0:
        a = math.floor(a / res + 0.5) * res
    return wrap(a)
