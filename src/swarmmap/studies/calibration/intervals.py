"""Calibration, the statistics: per-step rates pooled over runs, with their intervals.

*Rates* (:func:`measure`): each rate is events per exposure in model steps, pooled over the runs
by summing counts and exposures (``extra.rate_counts`` of a sensor result; an event result's
counts are rebuilt from its events, for tests and cross-checks). Interval: Clopper-Pearson,
``scipy.stats.binomtest(k, n).proportion_ci(confidence, method="exact")``, with n the exposure
rounded to steps. A step is not an independent trial (a robot near the database stays near it),
so the between-run spread is reported too: the t interval of the per-run rates and the
dispersion, the ratio of their variance to the binomial one (1 for independent steps).

*Zone crossings*: the zone crossings per robot and step (exact Poisson interval), the share of
crossings per ring (Clopper-Pearson intervals from the counts), the share of time spent per ring
(``ring_visit_frequency``) and each ring's share of the area.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from swarmmap.studies import primitives as lower

RATE_NAMES = ("p_s", "p_r", "p_db", "p_c")


def rate_counts(result: Mapping[str, Any]) -> dict[str, tuple[float, float]]:
    """{rate: (count, exposure in steps)} of one run result.

    A sensor result carries them (``extra.rate_counts``). For an event result they are rebuilt
    from its events and its ``extra.steps`` as the event backend defines its rates (no ``p_c``:
    the event backend does not record the broadcasts' listeners).
    """
    extra = result.get("extra") or {}
    if "rate_counts" in extra:
        return {k: (float(c), float(n)) for k, (c, n) in extra["rate_counts"].items()}
    spec, events = result["spec"], result["events"]
    n, k, n_obj = spec["n_robots"], extra.get("steps"), result["n_objects"]
    if k is None:
        raise ValueError("a result without extra.rate_counts or extra.steps has no rate counts")
    out: dict[str, tuple[float, float]] = {}
    if n * k and n_obj:
        out["p_s"] = (float(events["sighting"]), float(n * k * n_obj))
    if n * k and spec["comm"] == "local":
        out["p_db"] = (float(events["db_meeting"]), float(n * k))
        if n > 1:
            out["p_r"] = (float(events["robot_meeting"]), float(k * n * (n - 1) / 2))
    return out


def proportion_ci(count: float, exposure: float, confidence: float) -> tuple[float, float]:
    """Clopper-Pearson interval of a per-step probability from ``count`` events in
    ``exposure`` steps (rounded to whole steps, at least ``count``)."""
    k = round(count)
    n = max(k, round(exposure), 1)
    from scipy import stats  # here, not at the top: the workflow imports this module to parse

    ci = stats.binomtest(k, n).proportion_ci(confidence_level=confidence, method="exact")
    return float(ci.low), float(ci.high)


@dataclass(frozen=True)
class RateEstimate:
    """One measured rate, pooled over runs.

    Attributes
    ----------
    value
        count / exposure, the pooled per-step probability.
    ci
        Its Clopper-Pearson interval (steps as independent trials).
    runs_ci
        The t interval of the per-run rates (None with fewer than two runs).
    dispersion
        Variance of the per-run rates over the binomial variance p(1-p)/exposure expected of
        independent steps (None with fewer than two runs); above 1, ``runs_ci`` is the honest
        interval.
    """

    name: str
    value: float
    ci: tuple[float, float]
    count: float
    exposure: float
    n_runs: int
    runs_ci: tuple[float, float] | None
    dispersion: float | None

    def as_dict(self) -> dict[str, Any]:
        return {
            "value": self.value,
            "ci_low": self.ci[0],
            "ci_high": self.ci[1],
            "count": self.count,
            "exposure_steps": self.exposure,
            "n_runs": self.n_runs,
            "runs_ci_low": None if self.runs_ci is None else self.runs_ci[0],
            "runs_ci_high": None if self.runs_ci is None else self.runs_ci[1],
            "dispersion": self.dispersion,
        }


def _estimate(name: str, per_run: Sequence[tuple[float, float]], confidence: float) -> RateEstimate:
    count = float(sum(c for c, _ in per_run))
    exposure = float(sum(n for _, n in per_run))
    value = count / exposure
    runs_ci = dispersion = None
    rates = np.array([c / n for c, n in per_run if n > 0])
    if len(rates) >= 2:
        sem = float(np.std(rates, ddof=1) / math.sqrt(len(rates)))
        from scipy import stats

        half = float(stats.t.ppf(0.5 + confidence / 2, len(rates) - 1)) * sem
        mean = float(np.mean(rates))
        runs_ci = (max(0.0, mean - half), mean + half)
        # Under independent steps Var(rate_i) = p (1 - p) / n_i; compare the weighted spread.
        expos = np.array([n for _, n in per_run if n > 0])
        chi2 = float(np.sum(expos * (rates - value) ** 2) / max(value * (1 - value), 1e-300))
        dispersion = chi2 / (len(rates) - 1)
    return RateEstimate(
        name,
        value,
        proportion_ci(count, exposure, confidence),
        count,
        exposure,
        len(per_run),
        runs_ci,
        dispersion,
    )


def _poisson_rate(count: float, exposure: float, confidence: float) -> dict[str, float]:
    """A rate that may exceed 1 per step (zone crossings): count / exposure with the exact
    (Garwood) Poisson interval."""
    lo, hi = lower.poisson_ci(count, confidence)
    return {
        "value": count / exposure,
        "ci_low": lo / exposure,
        "ci_high": hi / exposure,
        "count": count,
        "exposure_steps": exposure,
    }


def _runs_of(result: Mapping[str, Any]) -> list[Mapping[str, Any]]:
    return list(result.get("runs", [result]))


def _ring_shares(runs: Sequence[Mapping[str, Any]], confidence: float) -> dict[str, Any]:
    cross = np.zeros(0)
    visit_w = np.zeros(0)
    weight = 0.0
    area: list[float] = []
    for r in runs:
        e = r.get("extra") or {}
        c = np.asarray(e.get("crossings_per_ring", []), dtype=float)
        if c.size:
            cross = c if cross.size == 0 else cross + c
        v = np.asarray(e.get("ring_visit_frequency", []), dtype=float)
        if v.size:
            w = float(e.get("model_steps_per_robot", 1.0)) * r["spec"]["n_robots"]
            visit_w = v * w if visit_w.size == 0 else visit_w + v * w
            weight += w
        area = list(e.get("ring_area_share", area))
    out: dict[str, Any] = {}
    robot_steps = sum(lower.robot_steps(r) for r in runs)
    if cross.size and robot_steps > 0:
        out["crossings_per_step"] = _poisson_rate(float(cross.sum()), robot_steps, confidence)
    if cross.size and cross.sum() > 0:
        total = float(cross.sum())
        out["ring_crossing_share"] = (cross / total).tolist()
        cis = [proportion_ci(c, total, confidence) for c in cross]
        out["ring_crossing_share_ci"] = [list(ci) for ci in cis]
        out["crossings_per_ring"] = [int(c) for c in cross]
    if visit_w.size and weight > 0:
        out["ring_visit_frequency"] = (visit_w / weight).tolist()
    if area:
        out["ring_area_share"] = [float(a) for a in area]
    return out


def measure(
    results: Iterable[Mapping[str, Any]], confidence: float = 0.95
) -> dict[str, dict[str, Any]]:
    """Pool run results (batches or single runs) arena by arena.

    Returns ``{arena: {"comm", "robots", "n_runs", "rates": {name: RateEstimate},
    "by_robots": {n: {name: value}}, ring shares...}}``. Rates not measured in an arena (no
    database under global communication, no local broadcast) are absent.
    """
    per_arena: dict[str, list[Mapping[str, Any]]] = {}
    for res in results:
        for r in _runs_of(res):
            per_arena.setdefault(r["spec"]["arena"], []).append(r)
    out: dict[str, dict[str, Any]] = {}
    for arena, runs in sorted(per_arena.items()):
        comms = sorted({r["spec"]["comm"] for r in runs})
        counts: dict[str, list[tuple[float, float]]] = {}
        prim: dict[str, list[tuple[float, float]]] = {}
        by_n: dict[int, dict[str, list[float]]] = {}
        for r in runs:
            for name, (c, e) in lower.primitive_counts(r).items():
                prim.setdefault(name, []).append((c, e))
            n = int(r["spec"]["n_robots"])
            for name, (c, e) in rate_counts(r).items():
                if e > 0:
                    counts.setdefault(name, []).append((c, e))
                    acc = by_n.setdefault(n, {}).setdefault(name, [0.0, 0.0])
                    acc[0] += c
                    acc[1] += e
        rates = {
            name: _estimate(name, counts[name], confidence) for name in RATE_NAMES if name in counts
        }
        out[arena] = {
            "comm": comms[0] if len(comms) == 1 else comms,
            "robots": sorted(by_n),
            "n_runs": len(runs),
            "simulated_s": float(sum(r["duration_s"] for r in runs)),
            "rates": rates,
            "by_robots": {
                n: {k: c / e for k, (c, e) in sorted(v.items())} for n, v in sorted(by_n.items())
            },
            "primitives": {
                name: _estimate(name, prim[name], confidence)
                for name in lower.PROPORTIONS
                if name in prim
            },
            "jamming_window_s": lower.pooled_jamming_window(runs, confidence),
            "revisit_cv": lower.pooled_revisit_cv(runs, confidence),
            "sweep": lower.pooled_sweep(runs, confidence),
            "position_error_by_time": lower.pooled_position_error(runs, confidence),
            **_ring_shares(runs, confidence),
        }
    return out
