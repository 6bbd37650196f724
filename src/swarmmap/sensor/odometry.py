"""The odometry module (section 2.3, module 4): where a robot believes it is.

Round arenas (section 2.1): dead reckoning from the wheel counters (the *commanded* wheel
speeds: slip moves the robot, not the counters) along the compass heading, reset to the true
position when the robot meets the database robot or hits a wall (the 9th IR tells a wall from
a robot). Square arena (section 2.2): a positioning system of 5 mm precision instead.
"""

from __future__ import annotations

import math

import numba

__all__ = ["WALL_RESET_FULL", "WALL_RESET_NONE", "WALL_RESET_RADIAL", "dead_reckon", "wall_reset"]

WALL_RESET_NONE = 0
WALL_RESET_FULL = 1
WALL_RESET_RADIAL = 2


@numba.njit(cache=True)
def dead_reckon(
    ex: float, ey: float, psi_mid: float, vl: float, vr: float, dt: float
) -> tuple[float, float]:
    """The estimate moved by the wheel counters' distance along the mid-cycle compass heading."""
    ds = 0.5 * (vl + vr) * dt
    return ex + ds * math.cos(psi_mid), ey + ds * math.sin(psi_mid)


@numba.njit(cache=True)
def wall_reset(
    ex: float, ey: float, x: float, y: float, mode: int, square: int
) -> tuple[float, float]:
    """The estimate after touching the wall at the true position (x, y).

    ``full``: the true position. ``radial``: what touching the wall tells a robot that knows
    the arena: its distance to the centre (round) or its coordinate normal to the wall (square),
    keeping the estimated bearing (or the other coordinate).
    """
    if mode == WALL_RESET_FULL:
        return x, y
    if mode == WALL_RESET_RADIAL:
        if square:
            if abs(x) >= abs(y):
                return x, ey
            return ex, y
        rho = math.hypot(x, y)
        erho = math.hypot(ex, ey)
        if erho == 0.0:
            return x, y
        return ex * rho / erho, ey * rho / erho
    return ex, ey
