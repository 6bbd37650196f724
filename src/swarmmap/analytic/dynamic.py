"""The dynamic extension: what the database knows when objects relocate every P seconds.

The paper models only the static learning time; figures 5, 7 and 8 need the dynamic case.
docs/model.md derives this in the framework of section 3; in short, per object j, relocated at
r_j0 = phase_j and then every P seconds (``swarmmap.environment.Objects``):

* **correct**: the object's current zone is known once the database has re-learned it. The
  delay after a relocation is distributed as the single-object version of the model,
  F(s) = P(database holds one given location s after it appeared)
  (:func:`~swarmmap.analytic.model.object_learning_cdf`), so
  E[correct_j(t)] = F(age_j(t)), age_j(t) the time since the object's last move (or since 0);
* **incorrect**: the zone vacated at r_jk is counted if the database knew it then, with
  probability F(stay), stay = r_j0 for the first move and P afterwards, and stays counted until
  the database forgets it, with probability R(t - r_jk) of not yet having done so:
  E[incorrect_j(t)] = sum_{k: r_jk <= t} F(stay_jk) R(t - r_jk).

Forgetting, R. Local communication: a robot crossing the vacated zone (probability a_z = S_zone/A
per step) finds no object and marks it stale (rule 2); the database forgets at its next meeting
with such a robot (the merge takes the newer tau). Per robot this is equation (1)'s structure
once more, a crossing-time pmf convolved with P_see-database, and R_z(s) = (1 - that)^N_r,
averaged over the usable zones (where objects go). Global communication (no database meetings):
``global_forgetting = "broadcast"`` (a robot that marks a zone stale broadcasts it like a
sighting; the database hears it unless another robot broadcasts in that step) gives a geometric
R with per-step rate N_r a_z (1-P_s)^(N_s (N_r-1)); ``"never"`` (only sightings are broadcast, as
printed in section 2.3) keeps every vacated zone for ever, R = 1.

Averaged over a run (a): with phases uniform on [0, P) and a run of duration D the time means
have closed forms in the integrals I_F, II_F, I_R, II_R of the step functions F and R
(:meth:`DynamicModel.mean_counts`); D = infinity gives the stationary values
N_s I_F(P)/P and N_s F(P) I_R(inf)/P (Little's law).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Literal

import numpy as np
from numpy.typing import NDArray

from swarmmap.analytic import local
from swarmmap.analytic.model import Comm, Exponent, Variant, object_learning_cdf
from swarmmap.errors import ConfigError
from swarmmap.geometry import Arena, Primitives

__all__ = [
    "GLOBAL_FORGETTING",
    "DynamicModel",
    "StepFunction",
    "dynamic_model",
    "forgetting_survival",
    "relocations",
]

GLOBAL_FORGETTING = ("broadcast", "never")
GlobalForgetting = Literal["broadcast", "never"]
FloatArray = NDArray[np.float64]

_NEGLIGIBLE = 1e-13  # R below this is taken as 0 (the tail of its integral is below 1e-10 s)
_MAX_STEPS = 1 << 22


@dataclass(frozen=True, eq=False)
class StepFunction:
    """g(x) = values[floor(x / dx)] for x >= 0, and ``after`` beyond the grid.

    Holds the integrals I(x) = int_0^x g and II(x) = int_0^x I exactly (piecewise linear and
    quadratic).
    """

    values: FloatArray
    dx: float
    after: float

    def _cells(self, x: FloatArray | float) -> tuple[FloatArray, FloatArray]:
        k = np.floor(np.asarray(x, dtype=float) / self.dx + 1e-9)
        return k, np.asarray(x, dtype=float) - k * self.dx

    def __call__(self, x: FloatArray | float) -> FloatArray:
        k, _ = self._cells(np.maximum(x, 0.0))
        n = len(self.values)
        idx = np.minimum(k, n - 1).astype(np.int64)
        return np.where(k < n, self.values[idx], self.after)

    def _prefix(self) -> tuple[FloatArray, FloatArray]:
        # c1[k] = I(k dx), c2[k] = II(k dx), k = 0..n
        v = self.values
        c1 = np.concatenate([[0.0], np.cumsum(v) * self.dx])
        cell_ii = c1[:-1] * self.dx + v * self.dx**2 / 2.0
        c2 = np.concatenate([[0.0], np.cumsum(cell_ii)])
        return c1, c2

    def integral(self, x: FloatArray | float) -> FloatArray:
        """I(x) = int_0^x g(u) du."""
        x = np.maximum(np.asarray(x, dtype=float), 0.0)
        c1, _ = self._prefix()
        n = len(self.values)
        k, frac = self._cells(x)
        inside = k < n
        ki = np.minimum(k, n - 1).astype(np.int64)
        in_val = c1[ki] + frac * self.values[ki]
        out_val = c1[n] + (x - n * self.dx) * self.after
        return np.where(inside, in_val, out_val)

    def double_integral(self, x: FloatArray | float) -> FloatArray:
        """II(x) = int_0^x I(u) du."""
        x = np.maximum(np.asarray(x, dtype=float), 0.0)
        c1, c2 = self._prefix()
        n = len(self.values)
        k, frac = self._cells(x)
        inside = k < n
        ki = np.minimum(k, n - 1).astype(np.int64)
        in_val = c2[ki] + frac * c1[ki] + frac**2 * self.values[ki] / 2.0
        rest = x - n * self.dx
        out_val = c2[n] + rest * c1[n] + rest**2 * self.after / 2.0
        return np.where(inside, in_val, out_val)


def relocations(phase_s: float, period_s: float, until_s: float) -> FloatArray:
    """Times of one object's moves in (0, until_s]: phase, phase + P, ... (as ``Objects``)."""
    first = phase_s if phase_s > 0.0 else period_s
    if first > until_s:
        return np.zeros(0, dtype=float)
    n = math.floor((until_s - first) / period_s + 1e-12) + 1
    return np.asarray(first + period_s * np.arange(n), dtype=float)


def forgetting_survival(
    primitives: Primitives,
    comm: Comm,
    n_robots: int,
    n_objects: int,
    zone_rates: Sequence[float] | FloatArray,
    horizon: int,
    global_forgetting: GlobalForgetting = "broadcast",
) -> FloatArray:
    """R(T), T = 0..horizon-1: the database still takes a vacated zone for occupied.

    ``zone_rates`` are the per-step probabilities a_z = S_zone / A of crossing each zone an
    object may leave (one entry per usable zone); R is their average.
    """
    pr = primitives
    t = np.arange(horizon, dtype=float)
    rates, counts = np.unique(np.asarray(zone_rates, dtype=float), return_counts=True)
    out = np.zeros(horizon)
    for a_z, count in zip(rates, counts, strict=True):
        a_z = min(float(a_z), 1.0)
        if comm == "local":
            crossed = -np.expm1(t[1:] * math.log1p(-a_z)) if a_z < 1 else np.ones(horizon - 1)
            _, s_l = local.p_l_success(crossed, pr.p_db, normalised=False)
            r = s_l**n_robots
        elif global_forgetting == "broadcast":
            rate = min(1.0, n_robots * a_z * (1.0 - pr.p_s) ** (n_objects * (n_robots - 1)))
            r = np.exp(t * math.log1p(-rate)) if rate < 1 else (t == 0).astype(float)
        else:
            r = np.ones(horizon)
        out += count * r
    return out / counts.sum()


@dataclass(frozen=True, eq=False)
class DynamicModel:
    """F and R of one configuration, and what follows from them (module docstring).

    Attributes
    ----------
    object_cdf
        F on the step grid, long enough to cover one period.
    forgetting
        R on the step grid; taken as 0 beyond it (below 1e-13), or as 1 when ``never_forgets``.
    """

    step_s: float
    period_s: float
    n_objects: int
    object_cdf: FloatArray
    forgetting: FloatArray
    never_forgets: bool = False

    @property
    def F(self) -> StepFunction:  # noqa: N802 - the paper-style name of the distribution
        return StepFunction(self.object_cdf, self.step_s, float(self.object_cdf[-1]))

    @property
    def R(self) -> StepFunction:  # noqa: N802
        return StepFunction(self.forgetting, self.step_s, 1.0 if self.never_forgets else 0.0)

    def mean_forgetting_delay_s(self) -> float:
        """int_0^inf R(s) ds, the mean time a known vacated zone stays counted [s]."""
        if self.never_forgets:
            return math.inf
        return float(self.forgetting.sum() * self.step_s)

    def mean_counts(self, duration_s: float | None = None) -> tuple[float, float]:
        """Expected time means of (correct, incorrect) over a run, phases uniform in [0, P).

        ``duration_s=None`` is the stationary (infinitely long run) value.
        """
        P, F, R = self.period_s, self.F, self.R
        f_p = float(F(P))
        if duration_s is None:
            correct = float(F.integral(P)) / P
            delay = self.mean_forgetting_delay_s()
            incorrect = f_p * delay / P if math.isfinite(delay) else math.inf
            return self.n_objects * correct, self.n_objects * incorrect
        D = float(duration_s)
        X = min(D, P)
        i_f = float(F.integral(X))
        correct = i_f - X * i_f / P + 2.0 * float(F.double_integral(X)) / P
        correct += max(D - P, 0.0) * float(F.integral(P)) / P
        incorrect = self._first_zone(D, X) / P + f_p / P * float(R.double_integral(max(D - P, 0)))
        return self.n_objects * correct / D, self.n_objects * incorrect / D

    def _first_zone(self, D: float, X: float) -> float:
        """int_0^X F(phi) I_R(D - phi) dphi, exactly: F is constant and I_R linear between the
        merged breakpoints k dx and D - j dx."""
        dx = self.step_s
        j = np.arange(math.ceil((D - X) / dx - 1e-9), math.floor(D / dx + 1e-9) + 1)
        pts = np.concatenate([np.arange(0.0, X, dx), D - j * dx, [0.0, X]])
        pts = np.unique(pts[(pts >= 0.0) & (pts <= X)])
        if len(pts) < 2:
            return 0.0
        lo, hi = pts[:-1], pts[1:]
        f_mid = self.F((lo + hi) / 2.0)
        i_r = self.R.integral
        return float(np.sum((hi - lo) * f_mid * (i_r(D - lo) + i_r(D - hi)) / 2.0))

    def run_means(self, phases_s: Sequence[float], duration_s: float) -> tuple[float, float]:
        """Exact time means of the expected (correct, incorrect) over [0, duration_s] given each
        object's phase: sums of I_F over the stays and of F(stay) I_R(D - r) over the moves."""
        D = float(duration_s)
        c_int = i_int = 0.0
        for phase in phases_s:
            moves = relocations(float(phase), self.period_s, D)
            edges = np.concatenate([[0.0], moves, [D]])
            c_int += float(np.sum(self.F.integral(np.diff(edges))))
            stays = np.diff(moves, prepend=0.0)
            i_int += float(np.sum(self.F(stays) * self.R.integral(D - moves))) if moves.size else 0
        return c_int / D, i_int / D

    def series(
        self, phases_s: Sequence[float], times_s: Sequence[float] | FloatArray
    ) -> tuple[FloatArray, FloatArray]:
        """Expected (correct, incorrect) at ``times_s`` given each object's phase (b)."""
        t = np.asarray(times_s, dtype=float)
        correct = np.zeros_like(t)
        incorrect = np.zeros_like(t)
        F, R = self.F, self.R
        span = np.inf if self.never_forgets else len(self.forgetting) * self.step_s
        end = float(t.max()) if t.size else 0.0
        for phase in phases_s:
            moves = relocations(float(phase), self.period_s, end)
            k = np.searchsorted(moves, t, side="right")  # moves done by time t
            last = np.where(k > 0, moves[np.maximum(k - 1, 0)], 0.0) if moves.size else 0.0
            correct += F(t - last)
            stays = np.diff(moves, prepend=0.0)
            for r_k, stay in zip(moves, stays, strict=True):
                lo = np.searchsorted(t, r_k, side="left")
                hi = np.searchsorted(t, r_k + span, side="right") if math.isfinite(span) else None
                seg = slice(lo, hi)
                incorrect[seg] += float(F(stay)) * R(t[seg] - r_k)
        return correct, incorrect


def dynamic_model(
    primitives: Primitives,
    arena: Arena,
    comm: Comm,
    n_robots: int,
    n_objects: int,
    period_s: float,
    variant: Variant = "as_printed",
    exponent: Exponent = "as_printed",
    global_forgetting: GlobalForgetting = "broadcast",
) -> DynamicModel:
    """F and R for one configuration (module docstring); R comes from the consistent framework
    under every variant, since the paper has no model of forgetting."""
    if global_forgetting not in GLOBAL_FORGETTING:
        raise ConfigError(
            "global_forgetting", global_forgetting, "one of " + ", ".join(GLOBAL_FORGETTING)
        )
    if not (math.isfinite(period_s) and period_s > 0):
        raise ConfigError("--period", period_s, "a finite number of seconds > 0")
    pr = primitives
    k_period = math.floor(period_s / pr.step_s + 1e-9) + 2
    if k_period > _MAX_STEPS:
        raise ConfigError("--period", period_s, f"at most {_MAX_STEPS * pr.step_s:.3g} s")
    f = object_learning_cdf(pr, comm, n_robots, n_objects, variant, k_period, exponent)
    zones = arena.zones
    rates = zones.areas_m2[zones.usable] / arena.area_m2
    never = comm == "global" and global_forgetting == "never"
    if never:
        r = np.ones(2)
    else:
        h = 1024
        while True:
            r = forgetting_survival(pr, comm, n_robots, n_objects, rates, h, global_forgetting)
            if r[-1] < _NEGLIGIBLE or h >= _MAX_STEPS:
                break
            h *= 2
        r = r[: int(np.searchsorted(-r, -_NEGLIGIBLE)) + 1]
    return DynamicModel(pr.step_s, float(period_s), n_objects, f, r, never)
