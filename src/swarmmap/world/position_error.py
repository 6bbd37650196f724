"""A robot's position error by the time since the run's start (docs/hierarchy.md, "The
position error grows").

A sensor robot's odometry (section 2.1) starts exact and drifts until a reset, so two of the
error's effects grow over a run's first minutes: the share of sightings recorded in a wrong
zone (``wrong_zone``) and, with spot forgetting, the share of unseen visits of an occupied zone
that forget it (``spot_miss``). Both backends count them per bin of the time since the start,
the bins starting at :data:`EDGES_S` (the last one open), as (count, exposure) pairs
(``extra.position_error_by_time``); the calibration pools the counts into a schedule, and the
event backend draws each effect with its bin's share (``event.position_error_by_time``).
"""

from __future__ import annotations

import bisect
import math
from collections.abc import Mapping, Sequence
from itertools import pairwise
from typing import Any

from swarmmap.errors import ConfigError

__all__ = [
    "EDGES_S",
    "EFFECTS",
    "Tally",
    "bin_of",
    "check_alone",
    "check_schedule",
    "mean_share",
    "share_at",
]

EDGES_S: tuple[float, ...] = (0.0, 10.0, 20.0, 40.0, 80.0, 160.0, 320.0)
"""The bins' starts [s]: doubling from 10 s, so that a learning run of 10-30 s (the square
arena's) has bins of its own, and the last one from 320 s holds the settled error."""

EFFECTS = ("wrong_zone", "spot_miss")


def bin_of(t_s: float, edges: Sequence[float] = EDGES_S) -> int:
    """The bin of time ``t_s`` (the last bin whose start is at or before it; 0 before 0)."""
    return max(0, bisect.bisect_right(edges, t_s) - 1)


class Tally:
    """Per bin, the (count, exposure) of each effect (module docstring)."""

    def __init__(self, edges: Sequence[float] = EDGES_S) -> None:
        self.edges = tuple(float(e) for e in edges)
        self.counts = {name: [[0.0, 0.0] for _ in self.edges] for name in EFFECTS}

    def add(self, name: str, t_s: float, count: float, exposure: float) -> None:
        cell = self.counts[name][bin_of(t_s, self.edges)]
        cell[0] += count
        cell[1] += exposure

    def as_extra(self, spot: bool) -> dict[str, Any]:
        """``extra.position_error_by_time``: the bins' starts and each effect's pairs (the
        spot misses only with ``spot`` forgetting)."""
        return {
            "edges_s": list(self.edges),
            **{k: [list(c) for c in v] for k, v in self.counts.items() if spot or k != "spot_miss"},
        }


def share_at(schedule: Mapping[str, Any], name: str, t_s: float) -> float:
    """The share of effect ``name`` at time ``t_s`` of ``event.position_error_by_time``."""
    return float(schedule[name][bin_of(t_s, schedule["edges_s"])])


def check_schedule(schedule: Mapping[str, Any] | None) -> dict[str, list[float]] | None:
    """``event.position_error_by_time`` checked (:mod:`swarmmap.world.position_error`): bins
    starting at 0 s in increasing order, and a share in [0, 1] per bin for each effect (one
    share, or none: the same in every bin), returned with a share per bin.

    Raises
    ------
    ConfigError
        Naming the first field refused, its value and what is allowed.
    """
    if schedule is None:
        return None
    given = list(schedule.get("edges_s", [0.0]))
    edges = [float(e) for e in given]
    if (
        not edges
        or edges[0] != 0.0
        or not all(math.isfinite(e) for e in edges)
        or any(b <= a for a, b in pairwise(edges))
    ):
        raise ConfigError(
            "event.position_error_by_time.edges_s",
            given,
            "the bins' starts in seconds: 0 first, then increasing, finite",
        )
    out = {"edges_s": edges}
    for key in EFFECTS:
        raw = schedule.get(key)
        shares = [0.0] if raw is None else [float(v) for v in raw]
        if len(shares) == 1:  # one share: every bin alike
            shares *= len(edges)
        if len(shares) != len(edges) or not all(0.0 <= v <= 1.0 for v in shares):
            raise ConfigError(
                f"event.position_error_by_time.{key}",
                raw,
                f"one share, or {len(edges)} (one per bin of edges_s), each in [0, 1]",
            )
        out[key] = shares
    return out


def check_alone(options: Mapping[str, Any]) -> dict[str, list[float]] | None:
    """``event.position_error_by_time`` checked (:func:`check_schedule`), refused beside a
    non-zero ``event.wrong_zone`` or ``event.spot_miss``: the schedule gives both effects."""
    schedule = check_schedule(options.get("position_error_by_time"))
    if schedule is not None:
        for key in EFFECTS:
            value = float(options.get(key) or 0.0)
            if value:
                raise ConfigError(
                    f"event.{key}",
                    value,
                    "0 with event.position_error_by_time set (the schedule gives both"
                    " effects; event.position_error_by_time=null for the constant shares)",
                )
    return schedule


def mean_share(schedule: Mapping[str, Any], name: str, until_s: float) -> float:
    """The mean share of effect ``name`` over [0, ``until_s``] (``inf``: the last bin's)."""
    edges, shares = list(schedule["edges_s"]), list(schedule[name])
    if until_s == float("inf") or until_s <= 0.0:
        return float(shares[-1] if until_s > 0.0 else shares[0])
    total = 0.0
    for start, end, share in zip(edges, [*edges[1:], float("inf")], shares, strict=True):
        total += share * max(0.0, min(end, until_s) - start)
    return total / until_s
