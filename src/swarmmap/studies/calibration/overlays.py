"""Calibration, the config overlays: the measured rates as the analytic and event backends'
config, and rates.yaml.

The zone crossings measured (:mod:`.intervals`) become the event backend's
``event.crossings_per_step`` and ``event.ring_weights``. With ring weights the event backend's
sighting rate of an object in zone z is P_s times z's visit density (crossing share over area
share), so the event overlay divides P_s by the mean density over the zones objects may occupy:
the mean sighting rate stays the measured one. The event backend refuses rates with which a
robot crossing a zone would see its object with probability above 1; the overlay then drops the
ring weights, then the crossings, and as a last resort its calibrated runs take ``--ideal``
(sightings at rate P_s, no false forgetting); rates.yaml says which (``event_mode``,
``event_note``).

The sweep's law measured (first entry of a zone and revisit time, over the zone's mean revisit
time: ``model.sweep``) goes into the event overlay too: the analytic simulated variant, fed
that overlay, draws each robot's first sighting of a zone from it; the event backend's walk
ignores it (its sweep follows from its own rule).

``rates.yaml`` (:func:`write_rates`) holds, per arena, the rates with their intervals, the
paper's geometric rates and hand fits beside them, and the overrides in both forms: ``--set``
strings (``overrides.analytic`` / ``overrides.event``) and config overlays (``config.*``).
"""

from __future__ import annotations

import copy
import math
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import replace
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from swarmmap._version import version
from swarmmap.config import validate
from swarmmap.errors import ConfigError
from swarmmap.pipeline.tables import (
    write_table,
)
from swarmmap.readings import deep_merge
from swarmmap.run.experiment import (
    RunSpec,
    scenario_for,
)
from swarmmap.run.io import write_atomic
from swarmmap.run.results import read_result
from swarmmap.studies import primitives as lower
from swarmmap.studies.calibration.intervals import RATE_NAMES, measure
from swarmmap.studies.calibration.plan import FIGURE_COMM, MeasurementPoint
from swarmmap.world.geometry import arena_from_config, constants_from_config, primitives

CALIBRATION_FORMAT = "swarmmap-calibration/1"

RATES_COLUMNS = (
    "arena",
    "comm",
    "rate",
    "measured",
    "ci_low",
    "ci_high",
    "runs_ci_low",
    "runs_ci_high",
    "dispersion",
    "count",
    "exposure_steps",
    "geometric",
    "measured_over_geometric",
    "paper_fit",
    "measured_over_paper_fit",
)


#: The exploration walk's event keys and the position error's, which need the walk's scheduled
#: crossings and which the ideal mode refuses (events.zones.check_exploration).
_WALK_KEYS = (
    "exploration",
    "walk_back",
    "walk_follow",
    "wrong_zone",
    "spot_miss",
    "position_error_by_time",
)

#: The sweep's law the analytic simulated variant reads from the event overlay (``model.sweep``,
#: :func:`swarmmap.studies.primitives.pooled_sweep`); the event backend ignores it.
SWEEP_KEYS = ("first_entry", "first_entry_cv", "revisit_cv")


def _num(x: float | str | None) -> str:
    if x is None:
        return "null"
    return x if isinstance(x, str) else repr(float(x))


def _overrides(overlay: Mapping[str, Any], prefix: str = "") -> list[str]:
    out = []
    for k, v in overlay.items():
        key = f"{prefix}{k}"
        if isinstance(v, Mapping):
            out += _overrides(v, key + ".")
        elif isinstance(v, list):
            out.append(f"{key}=[{','.join(_num(x) for x in v)}]")
        else:
            out.append(f"{key}={_num(v)}")
    return out


def _geometric(config: Mapping[str, Any], arena: str) -> dict[str, float]:
    """The paper's S/A rates (no scale, no calibrated rate) for an arena."""
    plain = deep_merge(
        config, {"model": {"rates": dict.fromkeys(RATE_NAMES), "p_s_scale": 1, "p_db_scale": 1}}
    )
    pr = primitives(arena_from_config(arena, plain), constants_from_config(plain))
    return {"p_s": pr.p_s, "p_r": pr.p_r, "p_db": pr.p_db, "p_c": pr.p_c, "step_s": pr.step_s}


def _density(config: Mapping[str, Any], arena: str, shares: Sequence[float]) -> np.ndarray:
    """Each zone's crossing share under ring weights over its share of the area (the event
    backend's visit density, :mod:`swarmmap.events.zones`)."""

    zones = arena_from_config(arena, config).zones
    ring, n_rings = zones.ring_index()
    share = np.asarray(shares, dtype=float) / float(np.sum(shares))
    per_ring = np.bincount(ring, minlength=n_rings)
    area_share = np.asarray(zones.areas_m2) / float(np.sum(zones.areas_m2))
    return np.asarray(share[ring] / per_ring[ring] / area_share)


def _event_overlay(
    config: Mapping[str, Any],
    arena: str,
    rates: Mapping[str, float],
    shares: Sequence[float] | None,
    crossings: float | None,
    extra_event: Mapping[str, Any] | None = None,
) -> tuple[dict[str, Any], str, str]:
    """The event backend's overlay, its mode (normal or ideal) and a note saying why.

    Candidates, the first the event backend's normal mode accepts is taken: the rates with the
    measured crossings per step and ring weights (P_s rescaled, module docstring); with the
    crossings only; the rates alone. Failing all, the ideal mode with the rates (unscaled:
    ideal sightings do not depend on the zone), the crossings and the ring weights.
    """
    from swarmmap.events.zones import zone_rates

    spec = RunSpec("event", FIGURE_COMM[arena], arena, 1, duration_s=1.0)  # type: ignore[arg-type]

    def overlay_of(p_rates, weights, per_step, extra=extra_event):
        out: dict[str, Any] = {"model": {"rates": dict(p_rates)}}
        ev: dict[str, Any] = {}
        if weights is not None:
            ev["ring_weights"] = {arena: [float(w) for w in weights]}
        if per_step is not None:
            ev["crossings_per_step"] = float(per_step)
        ev.update(extra or {})
        if ev:
            out["event"] = ev
        return out

    def refusal(overlay: Mapping[str, Any], weights, ideal: bool = False) -> str | None:
        try:
            sc = scenario_for(replace(spec, ideal=ideal), validate(deep_merge(config, overlay)))
            zone_rates(sc, weights)
        except ConfigError as exc:
            return str(exc)
        return None

    candidates: list[tuple[dict[str, Any], Sequence[float] | None, str]] = []
    if shares is not None and "p_s" in rates:
        mean_density = float(np.mean(_density(config, arena, shares)[_usable(config, arena)]))
        scaled = {**rates, "p_s": min(1.0, rates["p_s"] / mean_density)}
        candidates.append(
            (
                overlay_of(scaled, shares, crossings),
                shares,
                "the measured crossings per step and ring weights (crossing shares), P_s divided"
                f" by {mean_density:.4g}, the mean visit density over the usable zones, so that"
                " the mean sighting rate is the measured one",
            )
        )
    if crossings is not None:
        candidates.append((overlay_of(rates, None, crossings), None, "the crossings per step"))
    candidates.append((overlay_of(rates, None, None), None, "the rates alone"))
    tried: list[str] = []
    for overlay, weights, what in candidates:
        why = refusal(overlay, weights)
        if why is None:
            note = f"normal mode with {what}"
            if tried:
                note += " (refused: " + "; ".join(tried) + ")"
            return overlay, "normal", note
        tried.append(f"with {what}: {why}")
    # the ideal mode refuses the walk: its sightings do not come from crossings
    no_walk = {k: v for k, v in (extra_event or {}).items() if k not in _WALK_KEYS}
    overlay = overlay_of(rates, shares, crossings, no_walk)
    if refusal(overlay, shares, ideal=True) is not None:
        overlay = overlay_of(rates, None, None, no_walk)
    return (
        overlay,
        "ideal",
        "ideal mode (sightings at rate P_s, no false forgetting): the normal mode refuses the"
        " measured rates (" + "; ".join(tried) + ")",
    )


def _geometric_primitives(
    config: Mapping[str, Any], arena: str, geo: Mapping[str, float]
) -> dict[str, float | None]:
    """What the event backend assumes, by default, for each primitive of
    :data:`~swarmmap.studies.lower.PROPORTIONS` (means over the usable zones; None for the
    walk's shares, which its default independent crossings do not have)."""
    ar = arena_from_config(arena, config)
    zone_share = np.asarray(ar.zones.areas_m2) / ar.area_m2
    usable = _usable(config, arena)
    see = np.minimum(1.0, geo["p_s"] / zone_share)  # S_s / S_zone at the geometric P_s
    return {
        "see_given_crossing": lower.mean_usable(see, usable),
        "forgetting_free": lower.mean_usable(zone_share, usable),
        "forgetting_occupied": lower.mean_usable(zone_share * (1 - see), usable),
        "p_db_occupancy": geo["p_db"],
        "walk_back": None,
        "walk_follow": None,
        "sighting_wrong_zone": 0.0,
        "spot_miss": 0.0,
    }


def _forgetting_overlay(
    config: Mapping[str, Any],
    arena: str,
    prims: Mapping[str, Mapping[str, Any]],
    jam: Mapping[str, Any] | None,
    shares: Sequence[float] | None,
) -> tuple[float | None, dict[str, Any]]:
    """The event backend's rule-2 and radio primitives from the measured ones (rule 2's fed
    only under zone forgetting, ``event.forgetting``).

    Returns (crossings per step, other ``event`` keys). With ``beyond.calibration.crossings_from
    = forgetting`` the crossings per step are those that make the event backend's mean
    crossing probability over the usable zones the measured forgetting rate of a free zone
    (the event backend forgets a free zone on every crossing; the sensor robots on every exit
    of an estimated zone, which odometry makes more frequent than true crossings). With
    ``see_given_crossing``: 1 - (forgetting rate of an occupied zone) / (that of a free one),
    the chance that a crossing of an occupied zone does not forget it. With ``jamming_window``:
    the measured jamming window (global communication).
    """
    cal = config["beyond"]["calibration"]
    extra: dict[str, Any] = {}
    free, occ = prims.get("forgetting_free"), prims.get("forgetting_occupied")
    crossings = None
    # Only where rule 2 fires on crossings (the reading's event.forgetting, as its sensor's):
    # with spot forgetting the measured rates are spot passes, which the event backend draws
    # at its sighting rate, not from its crossings.
    by_zone = validate(copy.deepcopy(dict(config)))["event"]["forgetting"] == "zone"
    if by_zone and free is not None and free["value"] > 0:
        if cal["crossings_from"] == "forgetting":
            zones = arena_from_config(arena, config).zones
            if shares is None:
                per_zone = np.asarray(zones.areas_m2) / float(np.sum(zones.areas_m2))
            else:
                ring, n_rings = zones.ring_index()
                share = np.asarray(shares, dtype=float) / float(np.sum(shares))
                per_zone = share[ring] / np.bincount(ring, minlength=n_rings)[ring]
            crossings = free["value"] / lower.mean_usable(per_zone, _usable(config, arena))
        if cal["see_given_crossing"] and occ is not None:
            extra["see_given_crossing"] = max(0.0, 1.0 - occ["value"] / free["value"])
    if cal["jamming_window"] and jam is not None and jam["value"] > 0:
        extra["jamming_window_s"] = float(jam["value"])
    return crossings, extra


def _walk_overlay(
    config: Mapping[str, Any],
    prims: Mapping[str, Mapping[str, Any]],
    by_time: Mapping[str, Any] | None = None,
) -> dict[str, Any]:
    """The event backend's exploration walk (:mod:`swarmmap.events.walk`), by
    ``beyond.calibration.exploration``: ``walk``, section 2.3's rule; ``walk_shares``, the
    measured one-step shares; ``independent``, none (empty). The walk sees an entered object
    with the measured P(see | crossing) of true zones, so that P_s is its outcome, not an
    input (docs/hierarchy.md says why the rule is the default). With
    ``beyond.calibration.position_error`` it also has the sensor robots' position error, as
    measured: sightings recorded in a wrong zone and, when the event backend forgets by spot,
    the rule-2 triggers of occupied zones per unseen visit, as the chance that such a visit
    forgets its zone (capped at 1); with ``beyond.calibration.position_error_by_time`` both
    also per bin of the time since the start (``by_time``,
    :func:`~swarmmap.studies.primitives.pooled_position_error`), which the event backend then
    draws in place of the constant shares."""
    mode = config["beyond"]["calibration"]["exploration"]
    see = prims.get("see_given_crossing")
    if mode == "independent" or not see:
        return {}
    back, follow = prims.get("walk_back"), prims.get("walk_follow")
    if mode == "walk_shares" and back and follow:
        shares = {"walk_back": back["value"], "walk_follow": follow["value"]}
    else:  # section 2.3's rule: always a least crossed neighbour, the schema's default
        shares = {"walk_back": None, "walk_follow": 1.0}
    cal, spot = config["beyond"]["calibration"], config["event"]["forgetting"] == "spot"
    if cal["position_error"] and by_time and cal["position_error_by_time"]:
        shares["position_error_by_time"] = {  # in place of the constant shares
            k: list(v) for k, v in by_time["schedule"].items() if spot or k != "spot_miss"
        }
    elif cal["position_error"]:
        wrong = prims.get("sighting_wrong_zone")
        if wrong:
            shares["wrong_zone"] = wrong["value"]
        miss = prims.get("spot_miss")
        if miss and spot:  # a rate: at most once a visit
            shares["spot_miss"] = min(1.0, miss["value"])
    return {"exploration": "walk", "see_given_crossing": see["value"], **shares}


def _usable(config: Mapping[str, Any], arena: str) -> np.ndarray:
    return np.asarray(arena_from_config(arena, config).zones.usable)


def calibrated_config(
    config: Mapping[str, Any], calibration: Mapping[str, Any], arena: str, backend: str
) -> dict[str, Any]:
    """``config`` with the arena's calibrated overlay for ``backend`` (analytic or event)."""
    entry = calibration["arenas"].get(arena)
    if entry is None:
        raise ConfigError("calibration.arenas", arena, "an arena measured in rates.yaml")
    return deep_merge(config, entry["config"][backend])


def write_rates(
    results: Iterable[Mapping[str, Any]],
    config: Mapping[str, Any],
    path: str | Path,
) -> dict[str, Any]:
    """Measure the rates of ``results`` and write rates.yaml (module docstring); returns it."""
    cal = config["beyond"]["calibration"]
    conf = float(cal["confidence"])
    measured = measure(results, conf)
    arenas: dict[str, Any] = {}
    for arena, m in measured.items():
        geo = _geometric(config, arena)
        ar = arena_from_config(arena, config)
        # A rate never seen (count 0) cannot be a probability > 0: it keeps its geometric value.
        rates = {k: est.value for k, est in m["rates"].items() if est.value > 0}
        shares = m.get("ring_crossing_share") if cal["ring_weights"] else None
        per_step = m.get("crossings_per_step")
        crossings = per_step["value"] if (per_step and cal["crossings_per_step"]) else None
        prims = {k: est.as_dict() for k, est in m["primitives"].items()}
        jam = m.get("jamming_window_s")
        forgetting_crossings, extra_event = _forgetting_overlay(config, arena, prims, jam, shares)
        by_time = m.get("position_error_by_time")
        extra_event.update(_walk_overlay(config, prims, by_time))
        if crossings is not None and forgetting_crossings is not None:
            crossings = forgetting_crossings
        ev_overlay, mode, note = _event_overlay(
            config, arena, rates, shares, crossings, extra_event
        )
        entry: dict[str, Any] = {
            "comm": m["comm"],
            "robots": m["robots"],
            "n_runs": m["n_runs"],
            "simulated_s": m["simulated_s"],
            "step_s": geo["step_s"],
            "rates": {},
            "by_robots": {str(n): v for n, v in m["by_robots"].items()},
        }
        for name, est in m["rates"].items():
            d = est.as_dict()
            d["geometric"] = geo[name]
            d["measured_over_geometric"] = est.value / geo[name]
            entry["rates"][name] = d
        paper: dict[str, Any] = {}
        if "p_s" in rates:
            fit = 1.2 * geo["p_s"]
            paper["p_s_fit"] = fit
            paper["p_s_measured_over_fit"] = rates["p_s"] / fit
        if "p_db" in rates:
            r_eq = math.sqrt(rates["p_db"] * ar.area_m2 / math.pi)
            paper["database_radius_m"] = ar.database_radius_m
            paper["database_radius_equivalent_m"] = r_eq
            paper["database_area_factor"] = rates["p_db"] / geo["p_db"]
        entry["paper"] = paper
        for k in (
            "ring_crossing_share",
            "ring_crossing_share_ci",
            "crossings_per_ring",
            "crossings_per_step",
        ):
            if k in m:
                entry[k] = m[k]
        for k in ("ring_visit_frequency", "ring_area_share"):
            if k in m:
                entry[k] = m[k]
        geo_prims = _geometric_primitives(config, arena, geo)
        for k, d in prims.items():
            d["geometric"] = geo_prims[k]
            d["measured_over_geometric"] = d["value"] / geo_prims[k] if geo_prims[k] else None
        entry["primitives"] = prims
        if jam is not None:
            jam = {**jam, "geometric": geo["step_s"], "measured_over_geometric": None}
            jam["measured_over_geometric"] = jam["value"] / geo["step_s"]
            entry["jamming_window_s"] = jam
        if m.get("revisit_cv") is not None:
            # independent crossings at one a step, zone z at S_zone / A: pooled like the counts
            share = np.asarray(ar.zones.areas_m2) / ar.area_m2
            geometric = lower.geometric_revisit_cv(share)
            entry["revisit_cv"] = {**m["revisit_cv"], "geometric": geometric}
        if by_time is not None:
            entry["position_error_by_time"] = by_time
        sweep = m.get("sweep")
        if sweep is not None:
            entry["sweep"] = {
                k: {**v, "geometric": 1.0} if isinstance(v, Mapping) else v
                for k, v in sweep.items()
            }  # independent crossings: a memoryless clock's first entry and revisit, CV 1
            law = {k: sweep[k]["value"] for k in SWEEP_KEYS}
            if all(math.isfinite(v) and v > 0 for v in law.values()):
                ev_overlay["model"]["sweep"] = law
        if per_step is not None and "crossings_per_ring" in m:
            ring, n_rings = ar.zones.ring_index()
            per_ring = np.bincount(ring, minlength=n_rings)
            ring_rates = lower.ring_crossing_rates(
                m["crossings_per_ring"], per_step["exposure_steps"], per_ring.tolist(), conf
            )
            area = np.bincount(ring, weights=ar.zones.areas_m2, minlength=n_rings) / ar.area_m2
            for d, a, k in zip(ring_rates, area, per_ring, strict=True):
                d["geometric"] = float(a / k)  # S_zone / A: one crossing a step, uniform
            entry["crossing_rate_per_ring"] = ring_rates
        analytic_overlay = {"model": {"rates": dict(rates)}}
        entry["event_mode"] = mode
        entry["event_note"] = note
        entry["config"] = {"analytic": analytic_overlay, "event": ev_overlay}
        entry["overrides"] = {
            "analytic": _overrides(analytic_overlay),
            "event": _overrides(ev_overlay),
        }
        arenas[arena] = entry
    doc = {
        "format": CALIBRATION_FORMAT,
        "version": version(),
        "profile": config["profile"],
        "confidence": conf,
        "interval": "Clopper-Pearson: scipy.stats.binomtest(count, exposure).proportion_ci",
        "arenas": arenas,
    }
    write_atomic(path, yaml.safe_dump(doc, sort_keys=True, default_flow_style=None))
    return doc


def rates_from_files(
    run_files: Sequence[str | Path],
    points: Sequence[MeasurementPoint | Mapping[str, Any]],
    config: Mapping[str, Any],
    rates_path: str | Path,
    rates_csv_path: str | Path,
) -> dict[str, Any]:
    """Read the measurement runs (each checked against its point's spec), write rates.yaml and
    rates.csv (:func:`rates_rows`)."""
    results = []
    for path, point in zip(run_files, points, strict=True):
        p = point if isinstance(point, MeasurementPoint) else MeasurementPoint(**point)
        results.append(read_result(path, p.expected_spec()))
    doc = write_rates(results, config, rates_path)
    write_table(rates_csv_path, RATES_COLUMNS, rates_rows(doc))
    return doc


def read_rates(path: str | Path) -> dict[str, Any]:
    """rates.yaml back, checked to be one."""
    with open(path) as fh:
        doc = yaml.safe_load(fh)
    if not isinstance(doc, Mapping) or doc.get("format") != CALIBRATION_FORMAT:
        raise ConfigError("rates.yaml", str(path), f"a {CALIBRATION_FORMAT} file")
    return dict(doc)


def rates_rows(calibration: Mapping[str, Any]) -> list[dict[str, Any]]:
    """rates.csv: measured rates against the geometric ones and the paper's fit, per arena."""
    rows = []
    for arena, e in sorted(calibration["arenas"].items()):
        for name in RATE_NAMES:
            r = e["rates"].get(name)
            if r is None:
                continue
            fit = e["paper"].get("p_s_fit") if name == "p_s" else None
            rows.append(
                {
                    "arena": arena,
                    "comm": e["comm"],
                    "rate": name,
                    "measured": r["value"],
                    "ci_low": r["ci_low"],
                    "ci_high": r["ci_high"],
                    "runs_ci_low": r["runs_ci_low"],
                    "runs_ci_high": r["runs_ci_high"],
                    "dispersion": r["dispersion"],
                    "count": r["count"],
                    "exposure_steps": r["exposure_steps"],
                    "geometric": r["geometric"],
                    "measured_over_geometric": r["measured_over_geometric"],
                    "paper_fit": fit,
                    "measured_over_paper_fit": None if fit is None else r["value"] / fit,
                }
            )
        rows += _primitive_rows(arena, e)
    return rows


def _primitive_rows(arena: str, entry: Mapping[str, Any]) -> list[dict[str, Any]]:
    """rates.csv rows of the primitives below the four rates (:mod:`.primitives`)."""
    named = [(k, d) for k, d in sorted(entry.get("primitives", {}).items())]
    for name in ("jamming_window_s", "revisit_cv"):
        if entry.get(name):
            named.append((name, entry[name]))
    for name in SWEEP_KEYS:
        if entry.get("sweep"):
            named.append((f"sweep_{name}", entry["sweep"][name]))
    for j, d in enumerate(entry.get("crossing_rate_per_ring", [])):
        named.append((f"crossing_rate_ring{j}", d))
    if entry.get("crossings_per_step"):
        named.append(("crossings_per_step", {**entry["crossings_per_step"], "geometric": 1.0}))
    rows = []
    for name, d in named:
        geo = d.get("geometric")
        rows.append(
            {
                "arena": arena,
                "comm": entry["comm"],
                "rate": name,
                "measured": d["value"],
                "ci_low": d["ci_low"],
                "ci_high": d["ci_high"],
                "runs_ci_low": d.get("runs_ci_low"),
                "runs_ci_high": d.get("runs_ci_high"),
                "dispersion": d.get("dispersion"),
                "count": d["count"],
                "exposure_steps": d["exposure_steps"],
                "geometric": geo,
                "measured_over_geometric": d["value"] / geo if geo else None,
                "paper_fit": None,
                "measured_over_paper_fit": None,
            }
        )
    return rows
