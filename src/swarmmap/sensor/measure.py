"""What a sensor run measured: the model's primitive probabilities and the coverage.

The model (section 3.1) treats every step of ``step_s = S_s / (V_r D_r)`` seconds as a trial
in which a worker passes over a given object with P_s, meets a given other worker with P_r,
meets the database with P_db and is in radio range of a given broadcaster with P_c. A sensor
run measures each as events per exposure, in the same unit, so they can replace the geometric
ratios (``--set model.rates.p_db=...``; calibration):

- ``p_s``: onsets of a worker's centre (its ground sensor) entering a given patch, per
  (worker, object) step;
- ``p_r``: meetings (IR detection, :mod:`~swarmmap.sensor.kernel`) of a given pair, per pair
  step;
- ``p_db``: meetings with the database robot, per worker step;
- ``p_c``: over every local broadcast, the fraction of the other workers within radio range.

``extra`` keeps the counts of the primitives below those four, each as (count, exposure), for
the calibration to pool and give intervals (docs/hierarchy.md):

- ``crossings_per_ring``: true-zone crossings into each ring (per robot step and zone of the
  ring: ``crossing_rate_per_ring``);
- ``see_counts``: visits of an occupied zone (true zones) and those in which the robot passed
  over its patch: P(see | crossing);
- ``forgetting_counts``: exits of an estimated zone without detection (rule 2's trigger) of a
  free usable zone, per robot step and free zone (the forgetting rate of a known empty zone),
  and of an occupied zone, per robot step and object (the false forgetting of a correct one);
- ``sweep_counts``: per ring, the true-zone revisits and first entries by a crossing, with the
  (robot, zone) pairs never entered (:mod:`swarmmap.world.sweep`), for the sweep's law;
- ``jamming``: global communication, (cycle, broadcasting worker) pairs and those that shared
  their cycle with another broadcaster, for the jamming window;
- ``occupancy.database_disc``: P_db read as the fraction of time within the database's disc,
  beside ``p_db`` read as meetings;
- ``position_error_by_time``: the sightings in a wrong zone and (spot forgetting) the spot
  misses per bin of the time since the start (:class:`PositionErrorBins`).

A rate is reported only when its exposure is non-zero (e.g. no ``p_db`` without a database in
the arena, no ``p_c`` without a local broadcast). ``extra["rate_counts"]`` keeps each rate's
(count, exposure) so that runs can be pooled by summing both.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import NDArray

from swarmmap.sensor import kernel
from swarmmap.world.geometry import Arena
from swarmmap.world.position_error import EDGES_S, Tally, bin_of
from swarmmap.world.sweep import sweep_counts

__all__ = ["PositionErrorBins", "measurements", "zone_rings"]


def zone_rings(arena: Arena) -> tuple[NDArray[np.int64], NDArray[np.float64]]:
    """Ring of every zone (:meth:`~swarmmap.world.geometry.ZoneGrid.ring_index`) and each ring's
    share of the arena's area."""
    zones = arena.zones
    ring, n_rings = zones.ring_index()
    area = np.bincount(ring, weights=zones.areas_m2, minlength=n_rings) / zones.areas_m2.sum()
    return ring, area


class PositionErrorBins:
    """The position error's effects per bin of the time since the start
    (:mod:`swarmmap.world.position_error`), from the kernel's running counts: sightings in the
    right and in a wrong zone (``wrong_zone``: wrong over both), and with spot forgetting the
    rule-2 triggers of occupied zones over the unseen visits of occupied zones (``spot_miss``).
    :meth:`tick` before each cycle is sensed moves the counts so far into their bin once the
    clock reaches the next bin's start; :meth:`as_extra` closes the last one."""

    def __init__(self, spot: bool) -> None:
        self.spot = spot
        self.tally = Tally()
        self._bin = 0
        self._last = np.zeros(5)

    def _flush(self, stats: NDArray[np.float64], occupied_exits: int) -> None:
        now = np.array(
            [
                stats[kernel.ST_SIGHT_OK],
                stats[kernel.ST_SIGHT_WRONG_ZONE],
                stats[kernel.ST_OCC_VISITS],
                stats[kernel.ST_OCC_VISITS_SEEN],
                float(occupied_exits),
            ]
        )
        ok, wrong, visits, seen, exits = now - self._last
        start = EDGES_S[self._bin]
        self.tally.add("wrong_zone", start, wrong, ok + wrong)
        if self.spot:
            self.tally.add("spot_miss", start, exits, visits - seen)
        self._last = now

    def tick(self, t_s: float, stats: NDArray[np.float64], occupied_exits: int) -> None:
        while self._bin < bin_of(t_s + 1e-9):
            self._flush(stats, occupied_exits)
            self._bin += 1

    def as_extra(self, stats: NDArray[np.float64], occupied_exits: int) -> dict[str, Any]:
        self._flush(stats, occupied_exits)
        return self.tally.as_extra(self.spot)


def _rate(count: float, exposure: float) -> float | None:
    return count / exposure if exposure > 0 else None


def measurements(
    stats: NDArray[np.float64],
    ring_occ: NDArray[np.float64],
    ring_cross: NDArray[np.float64],
    ring_area: NDArray[np.float64],
    zones_per_ring: NDArray[np.int64],
    *,
    n_robots: int,
    n_objects: int,
    step_s: float,
    dt_s: float,
    simulated_s: float,
    database: bool,
    comm: str,
    broadcast_in_range: int,
    broadcast_exposed: int,
    senders: int = 0,
    jammed: int = 0,
    free_exits: int = 0,
    occupied_exits: int = 0,
    free_zones: float = 0.0,
    spot: bool = False,
    sweep: tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.int64]],
) -> tuple[dict[str, float], dict[str, Any], dict[str, int]]:
    """(rates, extra, counted events) of a finished run from the kernel's statistics.

    Exposures count the sensed cycles (the start, t = 0, included) times ``dt_s``. ``sweep``:
    the kernel's per-ring sweep sums [cycles], its ``entered`` and every zone's ring.
    """
    robot_cycles = stats[kernel.ST_ROBOT_CYCLES]
    cycles = robot_cycles / n_robots if n_robots else 0.0
    steps = cycles * dt_s / step_s  # model steps per worker
    pairs = n_robots * (n_robots - 1) / 2
    counts = {
        "p_s": (stats[kernel.ST_PATCH_ON], n_robots * n_objects * steps),
        "p_r": (stats[kernel.ST_PAIR_ON], pairs * steps),
        "p_db": (stats[kernel.ST_DB_ON], n_robots * steps if database else 0.0),
        "p_c": (float(broadcast_in_range), float(broadcast_exposed) if comm == "local" else 0.0),
    }
    rates: dict[str, float] = {}
    for name, (k, n) in counts.items():
        value = _rate(k, n)
        if value is not None:
            rates[name] = value
    # Fractions of time spent inside each model surface: the geometric S/A read as occupancy.
    occupancy = {
        "patch": _rate(stats[kernel.ST_PATCH_OCC], robot_cycles * n_objects),
        "robot_meeting_disc": _rate(stats[kernel.ST_PAIR_OCC], stats[kernel.ST_PAIR_CYCLES]),
        "radio_disc": _rate(stats[kernel.ST_RADIO_OCC], stats[kernel.ST_PAIR_CYCLES]),
        "database_disc": _rate(stats[kernel.ST_DB_OCC], robot_cycles) if database else None,
    }
    total_occ = ring_occ.sum()
    total_cross = ring_cross.sum()
    n_samples = robot_cycles
    mean_err = stats[kernel.ST_ODO_SUM] / n_samples if n_samples else 0.0
    rms_err = math.sqrt(stats[kernel.ST_ODO_SQ] / n_samples) if n_samples else 0.0
    extra: dict[str, Any] = {
        "rate_counts": {k: [float(c), float(n)] for k, (c, n) in counts.items() if n > 0},
        "occupancy": {k: v for k, v in occupancy.items() if v is not None},
        "ring_visit_frequency": (ring_occ / total_occ).tolist() if total_occ else [],
        "ring_crossing_share": (ring_cross / total_cross).tolist() if total_cross else [],
        "crossings_per_ring": [int(c) for c in ring_cross],
        "crossing_rate_per_ring": [
            c / (n_robots * steps * m) if steps else 0.0
            for c, m in zip(ring_cross, zones_per_ring, strict=True)
        ],
        "ring_area_share": ring_area.tolist(),
        "odometry": {
            "mean_error_m": mean_err,
            "rms_error_m": rms_err,
            "max_error_m": float(stats[kernel.ST_ODO_MAX]),
            "wrong_zone_fraction": stats[kernel.ST_ZONE_WRONG] / n_samples if n_samples else 0.0,
        },
        "sightings": {
            "right_zone": int(stats[kernel.ST_SIGHT_OK]),
            "wrong_zone": int(stats[kernel.ST_SIGHT_WRONG_ZONE]),
            "false_ground": int(stats[kernel.ST_SIGHT_FALSE]),
        },
        "motion": {
            "mean_speed_m_s": stats[kernel.ST_DIST] / (robot_cycles * dt_s)
            if robot_cycles
            else 0.0,
            "turning_fraction": stats[kernel.ST_TURNING] / n_samples if n_samples else 0.0,
            "avoiding_fraction": stats[kernel.ST_AVOIDING] / n_samples if n_samples else 0.0,
            "estimated_crossings_per_s": stats[kernel.ST_EST_CROSS] / (robot_cycles * dt_s)
            if robot_cycles
            else 0.0,
            "max_robot_overlap_m": max(0.0, float(stats[kernel.ST_MAX_OVERLAP])),
            "max_wall_overrun_m": max(0.0, float(stats[kernel.ST_MAX_WALL_OUT])),
        },
        "crossings_per_step": stats[kernel.ST_TRUE_CROSS] / (n_robots * steps) if steps else 0.0,
        "see_given_crossing": _rate(stats[kernel.ST_OCC_VISITS_SEEN], stats[kernel.ST_OCC_VISITS]),
        "see_counts": [float(stats[kernel.ST_OCC_VISITS_SEEN]), float(stats[kernel.ST_OCC_VISITS])],
        # the exploration walk's shares (events.walk), as (count, exposure): moves back, and
        # moves elsewhere with a choice (counts that differ) into a least crossed neighbour
        "walk_counts": {
            "back": [float(stats[kernel.ST_MOVES_BACK]), float(stats[kernel.ST_MOVES])],
            "least": [float(stats[kernel.ST_MOVES_LEAST]), float(stats[kernel.ST_MOVES_CHOICE])],
        },
        # the law of a zone's revisit times (true zones), in model steps: re-entries, the sum of
        # the gaps since the robot's previous entry of the zone, the sum of their squares
        "revisit_counts": [
            float(stats[kernel.ST_REVISITS]),
            float(stats[kernel.ST_REVISIT_SUM]) * dt_s / step_s,
            float(stats[kernel.ST_REVISIT_SQ]) * (dt_s / step_s) ** 2,
        ],
        "sweep_counts": sweep_counts(*sweep, n_robots * steps, dt_s / step_s),
        "forgetting_counts": {
            "free": [float(free_exits), float(n_robots * steps * free_zones)],
            "occupied": [float(occupied_exits), float(n_robots * steps * n_objects)],
        },
        "jamming": {"senders": int(senders), "jammed": int(jammed), "window_s": dt_s},
        "db_occupancy_counts": [float(stats[kernel.ST_DB_OCC]), float(robot_cycles)]
        if database
        else None,
        "model_steps_per_robot": steps,
        "simulated_s": simulated_s,
    }
    events = {
        "exploration_turn": int(stats[kernel.ST_TURNS]),
        "escape_turn": int(stats[kernel.ST_ESCAPES]),
        "odometry_reset_wall": int(stats[kernel.ST_WALL_RESET]),
        "odometry_reset_db": int(stats[kernel.ST_DB_RESET]),
        "crossing": int(stats[kernel.ST_TRUE_CROSS]),
    }
    if spot:  # rule 2's triggers of occupied zones, and their unseen visits (a rate per visit)
        seen, visits = extra["see_counts"]
        extra["spot_miss_counts"] = [float(occupied_exits), visits - seen]
    return rates, extra, events
