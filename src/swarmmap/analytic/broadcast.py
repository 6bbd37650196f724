"""Equation (2) of section 3.2 (global communication), and its ``consistent`` counterpart.

As printed, with n = N_r robots::

    P_success(N_r, N_s, T) = (1 - (1 - P_s (1-P_s)^(N_s (n-1)))^(n T))^N_s          (2)

Each of the n T robot-steps gives a given object one chance P_s of being seen, and the broadcast
reaches the database if none of the other n - 1 robots sees any of the N_s objects (and so
broadcasts) in the same step. Objects are treated as independent.

The ``consistent`` variant models the same process exactly: in a step the database receives
what robot i saw iff robot i is the only robot broadcasting, and the events "robot i alone
broadcasts" are disjoint across robots, so the database never learns from two robots in one
step. With k locations still missing, the number r >= 1 it learns in a step has probability
N_r (1-P_s)^(N_s (N_r-1)) C(k, r) P_s^r (1-P_s)^(k-r): a death chain on k, evaluated for all T by
a cascade of first-order recursions, O(N_s^2 T). It differs from (2) only in replacing
1 - (1-p)^n by n p (and in the dependence between objects), a few per cent at four robots.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray
from scipy.signal import lfilter
from scipy.stats import binom

__all__ = [
    "broadcast_success",
    "chain_rates",
    "chain_survival",
    "eq2_per_step",
    "eq2_survival",
    "single_object_rate",
]

FloatArray = NDArray[np.float64]


def broadcast_success(p_s: float, n_robots: int, n_objects: int) -> float:
    """P_s (1-P_s)^(N_s (n-1)): one robot's step delivers a given object (eq. 2)."""
    return p_s * math.exp(n_objects * (n_robots - 1) * math.log1p(-p_s))


def eq2_per_step(p_s: float, n_robots: int, n_objects: int) -> float:
    """r = (1 - P_s (1-P_s)^(N_s (n-1)))^n: a given object is not delivered in one step (eq. 2)."""
    return math.exp(n_robots * math.log1p(-broadcast_success(p_s, n_robots, n_objects)))


def eq2_survival(horizon: int, p_s: float, n_robots: int, n_objects: int) -> FloatArray:
    """1 - P_success(T) of equation (2) for T = 0..horizon-1."""
    t = np.arange(horizon, dtype=float)
    log_r = math.log(eq2_per_step(p_s, n_robots, n_objects))
    miss = np.exp(t * log_r)  # r^T: one object still missing
    if n_objects == 0:
        return np.zeros(horizon)
    # 1 - (1 - r^T)^N_s; log1p(-1) = -inf at T = 0 gives S(0) = 1 exactly
    with np.errstate(divide="ignore"):
        return -np.expm1(n_objects * np.log1p(-miss))


def single_object_rate(p_s: float, n_robots: int, n_objects: int) -> float:
    """Per-step probability that the database learns one given missing location (consistent)."""
    return n_robots * broadcast_success(p_s, n_robots, n_objects)


def chain_rates(p_s: float, n_robots: int, n_objects: int) -> FloatArray:
    """P(k -> k - r) for k = 0..N_s (rows) and r = 0..N_s (columns) of the consistent chain."""
    lone = n_robots * math.exp(n_objects * (n_robots - 1) * math.log1p(-p_s))
    out = np.zeros((n_objects + 1, n_objects + 1))
    for k in range(n_objects + 1):
        r = np.arange(1, k + 1)
        out[k, 1 : k + 1] = lone * binom.pmf(r, k, p_s)
        out[k, 0] = 1.0 - out[k, 1 : k + 1].sum()
    return out


def chain_survival(horizon: int, p_s: float, n_robots: int, n_objects: int) -> FloatArray:
    """1 - P_success(T) of the consistent global model for T = 0..horizon-1.

    The occupation x_T(k) of "k locations missing" obeys
    x_T(k) = P(k->k) x_{T-1}(k) + sum_{k'>k} P(k'->k) x_{T-1}(k'), solved state by state from
    k = N_s down with ``lfilter``.
    """
    if n_objects == 0:
        return np.zeros(horizon)
    rates = chain_rates(p_s, n_robots, n_objects)
    x = np.zeros((n_objects + 1, horizon))
    stay = rates[n_objects, 0]
    x[n_objects] = (
        np.exp(np.arange(horizon) * math.log(stay)) if stay > 0 else np.eye(1, horizon)[0]
    )
    for k in range(n_objects - 1, 0, -1):
        src = np.arange(k + 1, n_objects + 1)
        drive = rates[src, src - k] @ x[k + 1 :, :-1]
        x[k, 1:] = lfilter([1.0], [1.0, -rates[k, 0]], drive)
    return np.clip(x[1:].sum(axis=0), 0.0, 1.0)
