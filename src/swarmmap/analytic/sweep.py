"""The robots' sweep: the law of a robot's first sighting of an object's zone (section 2.3).

Section 2.3's memory-based exploration makes a robot sweep the arena: it turns towards the
neighbour zone it has crossed least often, so it enters every zone within about one mean
revisit time of its start and revisits each more evenly than independent crossings (section
3's trials) do. ``model.sweep`` gives that law relative to a zone's mean revisit time 1 / c
(c the zone's crossing probability per step), so one law serves every zone: the mean time to
the first entry of a zone (``first_entry``) with its CV, and the revisit time's CV.

The simulated variant keeps its per-step chains and changes one rate: a robot that has not yet
sighted a zone's object does so in step t with its first sighting's hazard
h_t = 1 - S(t) / S(t - 1). S is the survival of a phase-type time on a continuous clock: the
first entry, then, until a crossing sees the object (probability q per crossing), revisits.
Each of the two times is a phase-type law with the given mean and CV (:func:`phases`). The
event backend's walk moves on a continuous clock and resolves each move in the step it falls
in, so S at whole steps is its law. Every other rate of the chains stays the per-step one.

Approximations (docs/model.md, section 11): the revisit times of one zone independent of
each other and of the other zones' (the sweep also orders the zones: a robot that has just
swept one part of the arena goes on to another); the hazard applies until the robot's first
sighting of the zone and, after it, the independent crossings' rates.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray
from scipy.linalg import expm

from swarmmap.errors import SwarmmapError

__all__ = ["SweepLaw", "first_sighting_hazard", "phases"]

FloatArray = NDArray[Any]

_SETTLED = 1e-9
"""The hazard has settled once a step changes it by less than this, relative."""
_MAX_STEPS = 1 << 20
"""Steps of the hazard's table at most."""


@dataclass(frozen=True)
class SweepLaw:
    """``model.sweep``: the first-entry time's mean (over the zone's mean revisit time) and
    CV, and the revisit time's CV."""

    first_entry: float
    first_entry_cv: float
    revisit_cv: float


def phases(mean: float, cv: float) -> tuple[FloatArray, FloatArray]:
    """(alpha, T): a phase-type law with this mean and coefficient of variation, as the
    initial distribution and sub-generator of a continuous-time chain. CV < 1: a mixture of
    Erlang laws of k - 1 and k phases at one rate, k = ceil(1 / CV^2) (Tijms, *A First Course
    in Stochastic Models*, 2003, appendix B); CV = 1: the exponential; CV > 1: two exponential
    phases with balanced means."""
    c2 = cv * cv
    if c2 < 1.0 - 1e-12:
        k = math.ceil(1.0 / c2 - 1e-12)
        p = (k * c2 - math.sqrt(k * (1.0 + c2) - k * k * c2)) / (1.0 + c2)
        rate = (k - p) / mean
        alpha = np.zeros(k)
        alpha[0] = 1.0 - p
        alpha[min(1, k - 1)] += p  # k - 1 phases: start in the second
        t = np.diag(np.full(k, -rate)) + np.diag(np.full(k - 1, rate), 1)
        return alpha, t
    if c2 <= 1.0 + 1e-12:
        return np.ones(1), np.full((1, 1), -1.0 / mean)
    p1 = 0.5 * (1.0 + math.sqrt((c2 - 1.0) / (c2 + 1.0)))
    rates = np.array([2.0 * p1 / mean, 2.0 * (1.0 - p1) / mean])
    return np.array([p1, 1.0 - p1]), np.diag(-rates)


def _first_sighting_chain(
    law: SweepLaw, cross: float, see: float
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """(initial distribution, a revisit's initial distribution, generator) of a robot's clock
    until it sights the object of a zone crossed with probability ``cross`` a step, each
    crossing seeing it with ``see``; the sighting is the chain's only exit (the generator's
    rows sum to minus its rate)."""
    revisit = 1.0 / cross
    a_first, t_first = phases(law.first_entry * revisit, law.first_entry_cv)
    a_re, t_re = phases(revisit, law.revisit_cv)
    n1, n2 = len(a_first), len(a_re)
    q = np.zeros((n1 + n2, n1 + n2))
    q[:n1, :n1] = t_first
    q[n1:, n1:] = t_re
    # an entry that does not see the object starts the next revisit
    q[:n1, n1:] += (1.0 - see) * np.outer(-t_first.sum(axis=1), a_re)
    q[n1:, n1:] += (1.0 - see) * np.outer(-t_re.sum(axis=1), a_re)
    return np.concatenate([a_first, np.zeros(n2)]), np.concatenate([np.zeros(n1), a_re]), q


def first_sighting_hazard(
    law: SweepLaw,
    cross: FloatArray,
    see: FloatArray,
    start: FloatArray | None = None,
    start_see: FloatArray | None = None,
) -> FloatArray:
    """(T, K): per step t = 1..T and kind k, P(a robot sights the object in step t | it has
    not before), for zones crossed with ``cross`` [k] a step and seen with ``see`` [k] a
    crossing; from step T on the chains take it at its last value.

    ``start`` [k]: the chance that the robot starts in the zone (``event.start_visit``). Its
    start is then a visit, which sights the object in step 1 with ``start_see`` [k] (default
    ``see``); if it does not, the robot's next entry of the zone is a revisit. The first
    entry's law is that of the other zones (the calibration measures it over first entries by
    a crossing).

    A step's hazard is the mass the step's transition moves into the sighting (the generator
    with the sighting as an absorbing state), not 1 - S(t) / S(t - 1), which cancels to 0
    while an Erlang first entry has hardly begun; the hazard has settled once it is positive
    and two successive steps changed it by less than 1e-9 relative (one could be a turn of
    the oscillation that even revisits give it)."""
    see = np.atleast_1d(see)
    start = np.zeros_like(see) if start is None else np.atleast_1d(start)
    start_see = see if start_see is None else np.atleast_1d(start_see)
    out = []
    for c, s, a, a_see in zip(np.atleast_1d(cross), see, start, start_see, strict=True):
        alpha, again, q = _first_sighting_chain(law, float(c), float(s))
        n = len(alpha)
        full = np.zeros((n + 1, n + 1))
        full[:n, :n] = q
        full[:n, n] = -q.sum(axis=1)
        step = expm(full)
        stay, sighted = step[:n, :n], step[:n, n]
        # mass: the start's visit sights (step 1), misses (a revisit next), or no start here
        v = (1.0 - a) * alpha + a * (1.0 - a_see) * again
        at_start, calm = a * a_see, 0
        rows: list[float] = []
        while True:
            h = at_start + float(v @ sighted)
            at_start = 0.0
            if rows:
                calm = calm + 1 if h > 0.0 and abs(h - rows[-1]) <= _SETTLED * h else 0
            rows.append(h)
            if calm == 2:
                break
            if len(rows) >= _MAX_STEPS:
                raise SwarmmapError(
                    f"model.sweep: the first sighting's hazard has not settled in {_MAX_STEPS}"
                    f" steps (crossing probability {c:g}, seen with {s:g})"
                )
            nxt = v @ stay
            v = nxt / nxt.sum()
        out.append(np.array(rows))
    t = max(len(r) for r in out)
    return np.stack([np.concatenate([r, np.full(t - len(r), r[-1])]) for r in out], axis=1)
