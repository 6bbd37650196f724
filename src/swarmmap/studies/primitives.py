"""The primitives below the model's four rates, measured with intervals (calibration).

The model (section 3.1) reduces a robot to per-step probabilities: P_s, P_r, P_db, P_c
(:mod:`swarmmap.studies.calibration` measures those). The event backend adds what the model
leaves implicit, and the sensor backend measures each (docs/hierarchy.md):

- ``crossing_rate_ring<k>``: zone crossings per robot step into one zone of ring k (the event
  backend's ``cross[z]``; its default is S_zone / A, uniform coverage);
- ``see_given_crossing``: the fraction of crossings (true zones) of an occupied zone in which
  the robot passed over its patch (the event backend's S_s / S_zone);
- ``forgetting_free``: rule 2's triggers (leaving an estimated zone without a detection) of a
  free usable zone, per robot step and free zone: the rate at which a robot forgets a zone it
  wrongly believes occupied (the event backend's crossing probability of the zone);
- ``forgetting_occupied``: the same for an occupied zone, per robot step and object: the rate
  at which it forgets a correct location (the event backend's cross * (1 - see));
- ``p_db_occupancy``: P_db read as the fraction of time within the database's disc, beside
  ``p_db`` read as meetings (section 4.1 enlarged S_db to match its meetings);
- ``walk_back``, ``walk_follow``: of a robot's true-zone changes, the share that go back to the
  zone it came from, and of the others with a choice (neighbours crossed unequally often) the
  share that enter a least crossed neighbour: the exploration walk's ``event.walk_back`` and
  ``event.walk_follow`` (:mod:`swarmmap.events.walk`, which counts them alike);
- ``sighting_wrong_zone``: of a robot's sightings, the share it recorded in a zone other than
  the object's, because its position estimate was in another zone (odometry, section 2.1): the
  event backend's ``event.wrong_zone`` (its default 0: section 3's model locates every
  sighting exactly);
- ``spot_miss``: with spot forgetting, rule 2's triggers of an occupied zone (the robot's
  estimated position passed over its spot while the robot missed the patch) per visit (true
  zone) of an occupied zone that did not see its object. A rate, not a share: one visit may
  trigger more than once, and a trigger may come while the robot is in a neighbour. The event
  backend's ``event.spot_miss`` (its default 0: an occupied zone is never forgotten) makes each
  such visit forget with that chance, so that both forget occupied zones as often;
- ``revisit_cv``: the coefficient of variation of the time between a robot's entries of one
  (true) zone, pooled over robots and zones (:func:`pooled_revisit_cv`): how evenly the robots
  sweep the arena. Independent crossings (section 3's trials) revisit a zone after a geometric
  time (CV sqrt(1 - p), close to 1); pooled over zones crossed at unequal rates they are a
  mixture with a larger CV (:func:`geometric_revisit_cv`); a perfect sweep revisits after
  exactly one sweep (CV 0), and section 2.3's memory is what lowers it. The exploration walk
  reports the same law of its own moves (``extra.revisit_counts``);
- ``sweep_first_entry``, ``sweep_first_entry_cv``, ``sweep_revisit_cv``: the law of the sweep
  as a law of a robot's first sighting of a zone (:func:`pooled_sweep`, ``model.sweep``): the
  mean time from a robot's start until it first enters a zone by a crossing (its start zone
  excluded) and its CV, and the CV of the time between its entries of one zone, every time in
  units of its zone's mean revisit time (``extra.sweep_counts``, :mod:`swarmmap.world.sweep`).
  Independent crossings give 1, 1 and 1 (a memoryless clock's first entry takes a full mean
  revisit time); a sweep enters unseen zones sooner and more regularly;
- ``jamming_window_s``: global communication, how close two broadcasts must be to collide
  (:func:`jamming_window`; the event backend's ``event.jamming_window_s``, one step by default);
- ``position_error_by_time``: ``sighting_wrong_zone`` and ``spot_miss`` per bin of the time
  since the run's start (:func:`pooled_position_error`, ``extra.position_error_by_time``): a
  robot's odometry starts exact and drifts, so both grow over a run's first minutes (the event
  backend's ``event.position_error_by_time``).

Each run result carries its counts (``extra.see_counts``, ``extra.forgetting_counts``,
``extra.db_occupancy_counts``, ``extra.jamming``, ``extra.crossings_per_ring``,
``extra.walk_counts``: sensor runs, and
event runs where the event backend can count them); runs are pooled by summing counts and
exposures. Intervals: Clopper-Pearson for the proportions (with the between-run t interval, as
for the four rates), exact Poisson for the crossing rates, and for the jamming window the
Clopper-Pearson interval of the jammed fraction carried through :func:`jamming_window`.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from swarmmap.errors import SwarmmapError
from swarmmap.world.position_error import EFFECTS

__all__ = [
    "BOOTSTRAP_RESAMPLES",
    "BOOTSTRAP_SEED",
    "PROPORTIONS",
    "geometric_revisit_cv",
    "jamming_window",
    "mean_usable",
    "poisson_ci",
    "pooled_jamming_window",
    "pooled_position_error",
    "pooled_revisit_cv",
    "pooled_sweep",
    "primitive_counts",
    "revisit_law",
    "ring_crossing_rates",
    "robot_steps",
    "seconds",
    "sweep_law",
]

BOOTSTRAP_SEED = 20260101
"""Entropy of the seed of :func:`pooled_revisit_cv`'s and :func:`pooled_sweep`'s resamples
(numpy's SeedSequence)."""
BOOTSTRAP_RESAMPLES = 2000

PROPORTIONS = (
    "see_given_crossing",
    "forgetting_free",
    "forgetting_occupied",
    "p_db_occupancy",
    "walk_back",
    "walk_follow",
    "sighting_wrong_zone",
    "spot_miss",
)
"""The primitives measured as events per exposure (pooled like the four rates)."""


def robot_steps(result: Mapping[str, Any]) -> float:
    """Robot model steps of one run: a sensor run's ``model_steps_per_robot`` times its robots,
    an event run's ``steps`` times its robots."""
    extra = result.get("extra") or {}
    n = result["spec"]["n_robots"]
    if "model_steps_per_robot" in extra:
        return float(extra["model_steps_per_robot"]) * n
    return float(extra.get("steps", 0)) * n


def seconds(result: Mapping[str, Any]) -> float:
    """Simulated seconds of one run (its duration, or its steps times its step)."""
    extra = result.get("extra") or {}
    if "simulated_s" in extra:
        return float(extra["simulated_s"])
    if "steps" in extra and "step_s" in extra:
        return float(extra["steps"]) * float(extra["step_s"])
    return float(result["duration_s"])


def primitive_counts(result: Mapping[str, Any]) -> dict[str, tuple[float, float]]:
    """{primitive: (count, exposure)} of one run (those of :data:`PROPORTIONS` it measured).

    An event run has no true-zone visits: its P(see | crossing) is its sightings over its
    sightings and its crossings without detection of occupied zones (every crossing of an
    occupied zone is one or the other).
    """
    extra = result.get("extra") or {}
    out: dict[str, tuple[float, float]] = {}
    forgetting = extra.get("forgetting_counts") or {}
    for kind in ("free", "occupied"):
        if kind in forgetting and forgetting[kind][1] > 0:
            c, e = forgetting[kind]
            out[f"forgetting_{kind}"] = (float(c), float(e))
    see = extra.get("see_counts")
    if see is not None and see[1] > 0:
        out["see_given_crossing"] = (float(see[0]), float(see[1]))
    elif "occupied" in forgetting and "sighting" in (result.get("events") or {}):
        seen = float(result["events"]["sighting"])
        if seen + forgetting["occupied"][0] > 0:
            out["see_given_crossing"] = (seen, seen + float(forgetting["occupied"][0]))
    occ = extra.get("db_occupancy_counts")
    if occ is not None and occ[1] > 0:
        out["p_db_occupancy"] = (float(occ[0]), float(occ[1]))
    sightings = extra.get("sightings") or {}
    made = float(sightings.get("right_zone", 0)) + float(sightings.get("wrong_zone", 0))
    if made > 0:
        out["sighting_wrong_zone"] = (float(sightings["wrong_zone"]), made)
    miss = extra.get("spot_miss_counts")
    if miss is not None and miss[1] > 0:
        out["spot_miss"] = (float(miss[0]), float(miss[1]))
    walk = extra.get("walk_counts") or {}
    for share, name in (("back", "walk_back"), ("least", "walk_follow")):
        if share in walk and walk[share][1] > 0:
            out[name] = (float(walk[share][0]), float(walk[share][1]))
    return out


def poisson_ci(count: float, confidence: float) -> tuple[float, float]:
    """The exact (Garwood) interval of a Poisson count."""
    from scipy import stats  # here, not at the top: the workflow imports this module to parse

    a = 1.0 - confidence
    lo = 0.0 if count == 0 else float(stats.chi2.ppf(a / 2, 2 * count)) / 2
    hi = float(stats.chi2.ppf(1 - a / 2, 2 * count + 2)) / 2
    return lo, hi


def ring_crossing_rates(
    crossings: Sequence[float],
    robot_steps_total: float,
    zones_per_ring: Sequence[int],
    confidence: float,
) -> list[dict[str, float]]:
    """Per ring: crossings into one of its zones per robot step, exact Poisson interval."""
    out = []
    for c, m in zip(crossings, zones_per_ring, strict=True):
        exposure = robot_steps_total * m
        lo, hi = poisson_ci(float(c), confidence)
        out.append(
            {
                "value": float(c) / exposure,
                "ci_low": lo / exposure,
                "ci_high": hi / exposure,
                "count": float(c),
                "exposure_steps": exposure,
            }
        )
    return out


def jamming_window(jammed: float, runs: Sequence[tuple[float, int, float]]) -> float:
    """The window w [s] in which ``jammed`` broadcasts of ``runs`` would collide.

    ``runs``: (broadcasting robot-windows S, robots n, seconds T) of each run. A robot
    broadcasting at rate r = S / (n T) per second falls in a given window of length w with
    probability r w, so a broadcast is jammed with probability 1 - (1 - r w)^(n - 1) (some other
    robot in its window), the law of both the event backend's windows and the sensor's control
    cycles. w solves sum_i S_i (1 - (1 - r_i w)^(n_i - 1)) = jammed (monotone in w).
    """
    runs = [(s, n, t) for s, n, t in runs if n > 1 and s > 0 and t > 0]
    if not runs or jammed <= 0:
        return 0.0
    rates = [s / (n * t) for s, n, t in runs]
    top = 1.0 / max(rates)  # r w <= 1

    def expected(w: float) -> float:
        return sum(
            s * (1 - (1 - r * w) ** (n - 1)) for (s, n, _), r in zip(runs, rates, strict=True)
        )

    if expected(top) <= jammed:
        return top
    from scipy import optimize

    return float(optimize.brentq(lambda w: expected(w) - jammed, 0.0, top, xtol=1e-12))


def pooled_jamming_window(
    runs: Sequence[Mapping[str, Any]], confidence: float
) -> dict[str, float] | None:
    """The jamming window of global-communication runs with two robots or more (their
    ``extra.jamming``), with its interval; None without such a run."""
    rows = []
    jammed = 0.0
    for r in runs:
        j = (r.get("extra") or {}).get("jamming")
        n = int(r["spec"]["n_robots"])
        if not j or r["spec"]["comm"] != "global" or n < 2 or not j["senders"]:
            continue
        rows.append((float(j["senders"]), n, seconds(r)))
        jammed += float(j["jammed"])
    if not rows:
        return None
    senders = sum(s for s, _, _ in rows)
    from scipy import stats

    ci = stats.binomtest(round(jammed), round(senders)).proportion_ci(
        confidence_level=confidence, method="exact"
    )
    return {
        "value": jamming_window(jammed, rows),
        "ci_low": jamming_window(float(ci.low) * senders, rows),
        "ci_high": jamming_window(float(ci.high) * senders, rows),
        "count": jammed,
        "exposure_steps": senders,
        "jammed_fraction": jammed / senders,
    }


def revisit_law(counts: Sequence[float]) -> tuple[float, float]:
    """(mean [steps], CV) of the revisit times whose (count, sum, sum of squares) are
    ``counts`` (``extra.revisit_counts``)."""
    n, total, squares = (float(c) for c in counts)
    mean = total / n
    return mean, math.sqrt(max(0.0, squares / n - mean * mean)) / mean


def geometric_revisit_cv(cross: Sequence[float] | np.ndarray) -> float:
    """The CV of the revisit times pooled over every entry when zone z is crossed
    independently with probability p_z a step (section 3's trials): a mixture of geometric
    laws (mean 1 / p, second moment (2 - p) / p^2), each zone weighted by its share of the
    entries, p_z / sum p. Equal p gives sqrt(1 - p)."""
    p = np.asarray([x for x in cross if x > 0], dtype=float)
    w = p / p.sum()
    mean = float(np.sum(w / p))
    second = float(np.sum(w * (2.0 - p) / p**2))
    return math.sqrt(second - mean * mean) / mean


def pooled_revisit_cv(
    runs: Sequence[Mapping[str, Any]], confidence: float
) -> dict[str, Any] | None:
    """The CV of the revisit times of ``runs`` (those with ``extra.revisit_counts``: section
    2.3's sweep), pooled by summing their counts, sums and squares; None without a revisit.

    Revisits of one robot are not independent, runs are: the interval is the percentile
    interval of the same pooled CV over :data:`BOOTSTRAP_RESAMPLES` resamples of the runs
    (with replacement, from a fixed seed: the same runs give the same interval), None with one
    run.
    """
    per_run = [
        np.asarray(c, dtype=float)
        for r in runs
        if (c := (r.get("extra") or {}).get("revisit_counts")) and c[0] >= 2
    ]
    if not per_run:
        return None
    counts = np.stack(per_run)
    mean, cv = revisit_law(counts.sum(axis=0))
    low = high = None
    if len(per_run) >= 2:
        rng = np.random.default_rng(np.random.SeedSequence(BOOTSTRAP_SEED))
        picks = rng.integers(len(per_run), size=(BOOTSTRAP_RESAMPLES, len(per_run)))
        sums = counts[picks].sum(axis=1)
        n, total, squares = sums.T
        means = total / n
        cvs = np.sqrt(np.maximum(0.0, squares / n - means * means)) / means
        low, high = (
            float(q) for q in np.quantile(cvs, [(1 - confidence) / 2, (1 + confidence) / 2])
        )
    return {
        "value": cv,
        "ci_low": low,
        "ci_high": high,
        "runs_ci_low": low,
        "runs_ci_high": high,
        "count": float(counts[:, 0].sum()),
        "exposure_steps": float(
            sum(robot_steps(r) for r in runs if (r.get("extra") or {}).get("revisit_counts"))
        ),
        "mean_steps": mean,
        "n_runs": len(per_run),
    }


def sweep_law(
    revisit: np.ndarray, first: np.ndarray, never: np.ndarray, exposure: np.ndarray
) -> dict[str, np.ndarray]:
    """The sweep's law from pooled ``extra.sweep_counts`` (:mod:`swarmmap.world.sweep`).

    Arrays per ring, any leading axes (resamples): ``revisit`` and ``first`` (..., rings, 3)
    as (count, sum, sum of squares) [steps], ``never`` and ``exposure`` (..., rings). A ring's
    visit rate is its entries (revisits and first entries) per exposure; every time of a ring
    is multiplied by it (in units of the ring's mean revisit time) before pooling. Returns
    ``first_entry``, ``first_entry_cv``, ``revisit_mean`` (about 1, less when long gaps do
    not fit in the runs), ``revisit_cv`` and ``censored`` (the share of (robot, zone) pairs,
    start zones excluded, never entered).
    """
    entries = revisit[..., 0] + first[..., 0]
    with np.errstate(invalid="ignore", divide="ignore"):
        rate = np.where(exposure > 0, entries / np.where(exposure > 0, exposure, 1.0), 0.0)

        def law(c: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
            n = c[..., 0].sum(axis=-1)
            mean = (rate * c[..., 1]).sum(axis=-1) / n
            second = (rate * rate * c[..., 2]).sum(axis=-1) / n
            return mean, np.sqrt(np.maximum(0.0, second - mean * mean)) / mean

        first_mean, first_cv = law(first)
        revisit_mean, revisit_cv = law(revisit)
        left = never.sum(axis=-1)
        censored = left / (left + first[..., 0].sum(axis=-1))
    return {
        "first_entry": first_mean,
        "first_entry_cv": first_cv,
        "revisit_mean": revisit_mean,
        "revisit_cv": revisit_cv,
        "censored": censored,
    }


def pooled_sweep(runs: Sequence[Mapping[str, Any]], confidence: float) -> dict[str, Any] | None:
    """The sweep's law (:func:`sweep_law`) of ``runs`` (those with ``extra.sweep_counts``),
    pooled by summing their counts per ring; None without two first entries and two revisits.

    ``first_entry``, ``first_entry_cv`` and ``revisit_cv`` each with the percentile interval
    over resamples of the runs, as :func:`pooled_revisit_cv` (None with one run); beside them
    ``revisit_mean`` and the censored share (``censored``, ``never_entered``): a share well
    above 0 says the runs were too short for the first entries, whose law it then truncates.
    """
    swept = [r for r in runs if (r.get("extra") or {}).get("sweep_counts")]
    rows = [r["extra"]["sweep_counts"] for r in swept]
    if not rows:
        return None
    revisit = np.asarray([c["revisit"] for c in rows], dtype=float)
    first = np.asarray([c["first"] for c in rows], dtype=float)
    never = np.asarray([c["never"] for c in rows], dtype=float)
    exposure = np.asarray([c["exposure_steps"] for c in rows], dtype=float)
    if first[..., 0].sum() < 2 or revisit[..., 0].sum() < 2:
        return None
    value = sweep_law(revisit.sum(0), first.sum(0), never.sum(0), exposure.sum(0))
    bounds: dict[str, tuple[float | None, float | None]] = {}
    names = ("first_entry", "first_entry_cv", "revisit_cv")
    if len(rows) >= 2:
        rng = np.random.default_rng(np.random.SeedSequence(BOOTSTRAP_SEED))
        picks = rng.integers(len(rows), size=(BOOTSTRAP_RESAMPLES, len(rows)))
        resampled = sweep_law(
            revisit[picks].sum(1), first[picks].sum(1), never[picks].sum(1), exposure[picks].sum(1)
        )
        q = [(1 - confidence) / 2, (1 + confidence) / 2]
        for name in names:
            lo, hi = np.nanquantile(resampled[name], q)
            bounds[name] = (float(lo), float(hi))
    steps = float(sum(robot_steps(r) for r in swept))
    out: dict[str, Any] = {}
    for name in names:
        low, high = bounds.get(name, (None, None))
        out[name] = {
            "value": float(value[name]),
            "ci_low": low,
            "ci_high": high,
            "runs_ci_low": low,
            "runs_ci_high": high,
            "count": float((revisit if name == "revisit_cv" else first)[..., 0].sum()),
            "exposure_steps": steps,
        }
    return {
        **out,
        "revisit_mean": float(value["revisit_mean"]),
        "censored": float(value["censored"]),
        "never_entered": float(never.sum()),
        "n_runs": len(rows),
    }


def mean_usable(values: np.ndarray, usable: np.ndarray) -> float:
    """Mean of a per-zone array over the usable zones (where objects may lie)."""
    return float(np.mean(np.asarray(values)[np.asarray(usable, dtype=bool)]))


def pooled_position_error(
    runs: Sequence[Mapping[str, Any]], confidence: float
) -> dict[str, Any] | None:
    """The position error's effects per bin of the time since the start
    (:mod:`swarmmap.world.position_error`) of ``runs`` (those with
    ``extra.position_error_by_time``), pooled by summing counts and exposures per bin; None
    without such a run. Per effect and bin: the share (None where the runs had no exposure),
    its interval (Clopper-Pearson for the wrong-zone share, exact Poisson over the exposure for
    the spot misses, a rate), the count and the exposure; ``schedule``, the event
    backend's ``event.position_error_by_time``: each bin's share, a bin without exposure
    taking the one before it (0 before the first measured), ``spot_miss`` capped at 1 (a rate
    per visit, as ``spot_miss``)."""
    rows = [r["extra"]["position_error_by_time"] for r in runs
            if (r.get("extra") or {}).get("position_error_by_time")]  # fmt: skip
    if not rows:
        return None
    edges = rows[0]["edges_s"]
    if any(row["edges_s"] != edges for row in rows):
        other = next(row["edges_s"] for row in rows if row["edges_s"] != edges)
        raise SwarmmapError(
            "extra.position_error_by_time.edges_s: runs with different bins cannot be pooled"
            f" ({edges} and {other})"
        )
    from scipy import stats

    out: dict[str, Any] = {"edges_s": list(edges)}
    schedule: dict[str, Any] = {"edges_s": list(edges)}
    for effect in EFFECTS:
        cells = [row[effect] for row in rows if effect in row]
        if not cells:
            continue
        count, exposure = np.sum(np.asarray(cells, dtype=float), axis=0).T
        value: list[float | None] = []
        low: list[float | None] = []
        high: list[float | None] = []
        carried: list[float] = []
        last = 0.0
        for c, e in zip(count, exposure, strict=True):
            if e <= 0:
                value.append(None)
                low.append(None)
                high.append(None)
                carried.append(last)
                continue
            share = float(c / e)
            if effect == "wrong_zone":  # a share of the sightings
                ci = stats.binomtest(round(c), max(round(c), round(e))).proportion_ci(
                    confidence_level=confidence, method="exact"
                )
                lo, hi = float(ci.low), float(ci.high)
            else:  # a rate per unseen visit (one visit may trigger more than once)
                lo, hi = (float(x / e) for x in poisson_ci(float(c), confidence))
            value.append(share)
            low.append(lo)
            high.append(hi)
            last = min(1.0, share)
            carried.append(last)
        out[effect] = {
            "value": value,
            "ci_low": low,
            "ci_high": high,
            "count": count.tolist(),
            "exposure": exposure.tolist(),
        }
        schedule[effect] = carried
    out["schedule"] = schedule
    return out
