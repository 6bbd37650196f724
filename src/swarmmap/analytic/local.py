"""Equation (1) of section 3.1 (local communication) and its building blocks, as printed.

Time is the paper's step, the time to sweep S_s (``Primitives.step_s`` seconds). Every block is
evaluated on the grid t1 = 1, ..., H at once, in O(H) with cumulative sums and first-order
recursions (``scipy.signal.lfilter``); the double sums of the paper are never formed. A direct
O(H^2) evaluation of the same formulas lives in ``tests/analytic_reference.py`` and the tests hold
the two together to 1e-9 relative.

The printed model (notation of the paper)::

    P_success(N_r, N_s, T) = 1 - (1 - P_L-success(N_s, T))^N_r
    P_L-success(N_s, T)    = sum_{t1=1}^T P_learn-object(N_s, t1) P_see-database(T - t1)
                             / sum_{t1=1}^T P_learn-object(N_s, t1)                       (1)
    P_see-database(k)      = 1 - (1 - P_db)^k
    P_learn-object(N_s,t1) = (1 - P_not-learn-object^t1)^N_s
    P_not-learn-object     = (1 - P_s) (1 - P_h)^(N_r - 1)
    P_h                    = P_Hear P_Interf
    P_Interf               = (1 - P_Hear)^(N_s N_r - 1)        (prose: N_s - 1)
    P_Hear                 = (S_c / A) (1 - P_Not-emit)
    P_Not-emit             = (1 - P_s)^t1 (1 - 1/(2 N_s) * ratio(t1))
    ratio(t1)              = sum_{to=1}^{t1} (1-(1-P_s)^to)(1-(1-P_r)^(t1-to))
                             / sum_{to=1}^{t1} (1-(1-P_s)^(t1-to))

P_Not-emit depends on t1, so P_not-learn-object does too: the printed
``P_not-learn-object^t1`` is evaluated as ``P_not-learn-object(t1)^t1``. The ratio's two sums are
empty of weight at t1 = 1 (both are 0); we take ratio(1) = 0 (no meeting can follow a sighting
within one step). docs/model.md discusses every choice.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

import numpy as np
from numpy.typing import NDArray
from scipy.signal import lfilter

__all__ = [
    "PrintedBlocks",
    "interference_power",
    "not_emit_ratio",
    "p_h",
    "p_hear",
    "p_interf",
    "p_l_success",
    "p_learn_object",
    "p_not_emit",
    "p_not_learn_object",
    "p_see_database",
    "printed_blocks",
]

Exponent = Literal["as_printed", "prose"]
FloatArray = NDArray[np.float64]


def _grid(horizon: int) -> FloatArray:
    return np.arange(1, horizon + 1, dtype=float)


def _one_minus_pow(base_log: float, t: FloatArray) -> FloatArray:
    """1 - exp(base_log)^t without cancellation: -expm1(t log base)."""
    return -np.expm1(t * base_log)


def p_see_database(k: NDArray[np.float64] | float, p_db: float) -> FloatArray:
    """P_see-database(k) = 1 - (1 - P_db)^k: at least one database meeting in k steps (eq. 1)."""
    return -np.expm1(np.asarray(k, dtype=float) * math.log1p(-p_db))


def _recursion(a: FloatArray, coef: float) -> FloatArray:
    """y[n] = coef * y[n-1] + a[n], y[-1] = 0: sum_{j<=n} a[j] coef^(n-j), in O(n)."""
    return lfilter([1.0], [1.0, -coef], a)


def not_emit_ratio(horizon: int, p_s: float, p_r: float) -> FloatArray:
    """The ratio of the two nested sums in P_Not-emit, for t1 = 1..horizon (section 3.1).

    ``ratio(t1) = N(t1) / D(t1)`` with
    ``N(t1) = sum_{to=1}^{t1} (1 - (1-P_s)^to) (1 - (1-P_r)^(t1-to))`` and
    ``D(t1) = sum_{to=1}^{t1} (1 - (1-P_s)^(t1-to))``. Both vanish at t1 = 1; we set ratio(1) = 0.

    Written a_j = 1 - (1-P_s)^j and b_k = 1 - (1-P_r)^k, b_{k+1} = b_k + P_r (1-P_r)^k gives
    N(t1+1) = N(t1) + P_r C(t1) with C(t1) = sum_{j<=t1} a_j (1-P_r)^(t1-j), a first-order
    recursion; D(t1) = sum_{k=1}^{t1-1} a_k is a cumulative sum. Every term is non-negative, so
    nothing cancels. Cost O(horizon).
    """
    t = _grid(horizon)
    a = _one_minus_pow(math.log1p(-p_s), t)  # a_1 .. a_H
    c = _recursion(a, 1.0 - p_r)  # C(1) .. C(H)
    num = np.zeros(horizon)
    den = np.zeros(horizon)
    if horizon > 1:
        num[1:] = p_r * np.cumsum(c[:-1])
        den[1:] = np.cumsum(a[:-1])
    out = np.zeros(horizon)
    pos = den > 0
    out[pos] = num[pos] / den[pos]
    return out


def p_not_emit(horizon: int, p_s: float, p_r: float, n_objects: int) -> FloatArray:
    """P_Not-emit(t1) = (1-P_s)^t1 (1 - ratio(t1) / (2 N_s)), t1 = 1..horizon (section 3.1)."""
    t = _grid(horizon)
    return np.exp(t * math.log1p(-p_s)) * (
        1.0 - not_emit_ratio(horizon, p_s, p_r) / (2 * n_objects)
    )


def _emit(horizon: int, p_s: float, p_r: float, n_objects: int) -> FloatArray:
    """1 - P_Not-emit, accurately for small t1: (1 - q^t1) + q^t1 ratio / (2 N_s)."""
    t = _grid(horizon)
    log_q = math.log1p(-p_s)
    return _one_minus_pow(log_q, t) + np.exp(t * log_q) * not_emit_ratio(horizon, p_s, p_r) / (
        2 * n_objects
    )


def p_hear(horizon: int, p_s: float, p_r: float, p_c: float, n_objects: int) -> FloatArray:
    """P_Hear(t1) = (S_c/A) (1 - P_Not-emit(t1)), t1 = 1..horizon (section 3.1)."""
    return p_c * _emit(horizon, p_s, p_r, n_objects)


def interference_power(n_robots: int, n_objects: int, exponent: Exponent) -> int:
    """The exponent of P_Interf: N_s N_r - 1 as printed, N_s - 1 as the prose says."""
    if exponent == "as_printed":
        return n_objects * n_robots - 1
    if exponent == "prose":
        return n_objects - 1
    raise ValueError(f"interference exponent {exponent!r}: expected 'as_printed' or 'prose'")


def p_interf(hear: FloatArray, n_robots: int, n_objects: int, exponent: Exponent) -> FloatArray:
    """P_Interf = (1 - P_Hear)^k, k = N_s N_r - 1 (``as_printed``) or N_s - 1 (``prose``)."""
    k = interference_power(n_robots, n_objects, exponent)
    return np.exp(k * np.log1p(-np.asarray(hear, dtype=float)))


def p_h(hear: FloatArray, n_robots: int, n_objects: int, exponent: Exponent) -> FloatArray:
    """P_h = P_Hear P_Interf: hearing an object's location from a given other robot (3.1)."""
    return np.asarray(hear, dtype=float) * p_interf(hear, n_robots, n_objects, exponent)


def p_not_learn_object(ph: FloatArray, p_s: float, n_robots: int) -> FloatArray:
    """P_not-learn-object = (1 - P_s)(1 - P_h)^(N_r - 1) (section 3.1), elementwise in t1."""
    return np.exp(math.log1p(-p_s) + (n_robots - 1) * np.log1p(-np.asarray(ph, dtype=float)))


def p_learn_object(p_not: FloatArray, n_objects: int) -> FloatArray:
    """P_learn-object(N_s, t1) = (1 - P_not-learn-object(t1)^t1)^N_s, t1 = 1..len(p_not)."""
    t = _grid(len(p_not))
    with np.errstate(divide="ignore"):
        return np.exp(n_objects * np.log(-np.expm1(t * np.log(p_not))))


@dataclass(frozen=True, eq=False)
class PrintedBlocks:
    """Every building block of equation (1) on the grid t1 = 1..H (index i is t1 = i + 1).

    ``learn_all`` is P_learn-object(N_s, t1); ``learn_one`` is the single-object version
    P_learn-object(1, t1) with the same P_h (the dynamic extension uses it).
    """

    not_emit: FloatArray
    hear: FloatArray
    interf: FloatArray
    h: FloatArray
    not_learn: FloatArray
    learn_all: FloatArray
    learn_one: FloatArray


def printed_blocks(
    horizon: int,
    p_s: float,
    p_r: float,
    p_c: float,
    n_robots: int,
    n_objects: int,
    exponent: Exponent = "as_printed",
) -> PrintedBlocks:
    """All building blocks of equation (1) as printed, t1 = 1..horizon, in O(horizon)."""
    emit = _emit(horizon, p_s, p_r, n_objects)
    hear = p_c * emit
    interf = p_interf(hear, n_robots, n_objects, exponent)
    h = hear * interf
    not_learn = p_not_learn_object(h, p_s, n_robots)
    return PrintedBlocks(
        not_emit=1.0 - emit,
        hear=hear,
        interf=interf,
        h=h,
        not_learn=not_learn,
        learn_all=p_learn_object(not_learn, n_objects),
        learn_one=p_learn_object(not_learn, 1),
    )


def p_l_success(
    learn: FloatArray, p_db: float, normalised: bool = True
) -> tuple[FloatArray, FloatArray]:
    """P_L-success(T) and 1 - P_L-success(T) for T = 0..H, given P_learn-object on t1 = 1..H.

    ``normalised=True`` is equation (1) as printed: the weighted average of P_see-database(T-t1)
    with weights P_learn-object(t1). With ``normalised=False`` the weights are replaced by the
    probability mass function of the learning time, f(t1) = F(t1) - F(t1-1) with F the running
    maximum of P_learn-object (the printed P_learn-object need not be monotone in t1), and the
    sum is not divided: P(learned at some t1 <= T and database met in (t1, T]).

    Both are O(H): y(T) = sum_{t1<=T} w(t1) (1-P_db)^(T-t1) is a first-order recursion and the
    numerator z(T) = sum w(t1) (1 - (1-P_db)^(T-t1)) obeys z(T+1) = z(T) + P_db y(T). T = 0 (an
    empty sum, 0/0 as printed) gives P_L-success = 0.
    """
    learn = np.asarray(learn, dtype=float)
    d = 1.0 - p_db
    if normalised:
        w = learn
    else:
        cdf = np.maximum.accumulate(learn)
        w = np.diff(cdf, prepend=0.0)
    y = _recursion(w, d)  # y(1) .. y(H)
    z = np.concatenate([[0.0], p_db * np.cumsum(y[:-1])])  # z(1) .. z(H)
    p = np.zeros(len(learn) + 1)
    s = np.ones(len(learn) + 1)
    if normalised:
        big_w = np.cumsum(w)
        pos = big_w > 0
        # W(T) = 0 only if every weight underflowed: the printed 0/0 is taken as P_L = 0.
        p[1:][pos] = z[pos] / big_w[pos]
        s[1:][pos] = y[pos] / big_w[pos]
    else:
        p[1:] = z
        s[1:] = (1.0 - cdf) + y
    return p, s
