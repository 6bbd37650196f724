"""The exploration walk: each robot's zone, its crossing counts and its next move.

Section 2.3's memory-based exploration: a robot counts its crossings of every zone and, when it
reaches the border of a zone, turns towards the neighbouring zone it has crossed least often.
With ``event.exploration: walk`` the event backend replaces its independent per-zone crossing
clocks (section 3's trials) with this walk on the zone graph
(:meth:`swarmmap.world.geometry.ZoneGrid.neighbours`): a robot is in one zone at a time and
moves to a neighbour at ``event.crossings_per_step`` moves per step (exponential gaps on a
continuous clock, each move resolved in the step it falls in). A move

1. goes back to the zone the robot came from with probability ``event.walk_back`` (null: the
   zone it came from is one of the options below, like any other neighbour);
2. otherwise enters one of the other neighbours (the options): if their crossing counts differ,
   a least crossed one with probability ``event.walk_follow`` and one of the others with the
   rest, each drawn uniformly; if they are all equal, any of them. ``walk_follow`` null: any
   option, drawn uniformly (a walk without memory, like the sensor robots'
   ``sensor.exploration.memory: false``).

Both shares are what the sensor backend measures of its robots' true-zone changes
(:mod:`swarmmap.sensor.measure`, ``walk_counts``): a robot that turns towards its target by a
random angle often enters another zone, and it rarely turns back. ``Walk`` counts the same
shares of its own moves, so that a calibration can be checked against the walk it feeds. The
calibration's default feeds the rule itself (``walk_follow`` 1, ``walk_back`` null): in the
square arena its sweep matches the sensor robots' (the law of a zone's revisit times), in the
round ones it is somewhat more even (docs/hierarchy.md); the one-step shares sweep like a
robot without memory.

``Walk`` also counts its sweep as the sensor backend does (:mod:`swarmmap.world.sweep`):
per ring, the revisit gaps and the first-entry times of its moves, on its continuous clock,
and at the end the (robot, zone) pairs never entered (:meth:`Walk.sweep_counts`).

The start zone is drawn with probability proportional to its area (a robot placed uniformly on
the floor) and counts as crossed once, as a sensor robot counts the zone it starts in. With
``event.start_visit`` the simulation makes that start a visit that can see the zone's object
in the first step (docs/event-backend.md, "The exploration walk").
"""

from __future__ import annotations

import math

import numpy as np

from swarmmap.world.geometry import ZoneGrid
from swarmmap.world.sweep import SWEEP_COLUMNS, sweep_counts

__all__ = ["Walk"]


class Walk:
    """The zone walk of every robot of one run (module docstring).

    Parameters
    ----------
    zones
        The arena's zones.
    n_robots
        Robots walking.
    per_step
        Moves per robot and step (``event.crossings_per_step``).
    follow
        Chance that a move with a choice enters a least crossed neighbour
        (``event.walk_follow``); None: every option alike.
    back
        Chance that a move goes back (``event.walk_back``); None: back is an option.
    rng
        The run's ``motion`` stream: start zones, gaps and choices.
    """

    def __init__(
        self,
        zones: ZoneGrid,
        n_robots: int,
        per_step: float,
        follow: float | None,
        back: float | None,
        rng: np.random.Generator,
    ) -> None:
        self._neighbours = zones.neighbour_lists()
        self._rng = rng
        self._mean_gap = 1.0 / per_step
        self._follow = follow
        self._back = back
        area = np.asarray(zones.areas_m2, dtype=float)
        self.zone = rng.choice(zones.n_zones, size=n_robots, p=area / area.sum()).tolist()
        self.came_from = [-1] * n_robots
        self.counts = np.zeros((n_robots, zones.n_zones), dtype=np.int64)
        self.counts[np.arange(n_robots), self.zone] = 1
        self._clock = [0.0] * n_robots
        self._entered = np.full((n_robots, zones.n_zones), -1.0)
        self._entered[np.arange(n_robots), self.zone] = 0.0
        #: The shares the sensor backend measures, as (count, exposure) (module docstring).
        self.shares = {"back": [0, 0], "least": [0, 0]}
        #: The law of a zone's revisit times (how evenly section 2.3's exploration sweeps), as
        #: the sensor backend counts it: re-entries, the sum of the times since the robot's
        #: previous entry of the zone [steps], their squares.
        self.revisits = [0.0, 0.0, 0.0]
        self._ring, n_rings = zones.ring_index()
        #: The same per ring, and the first entries' times since the start
        #: (:mod:`swarmmap.world.sweep`).
        self.sweep = np.zeros((n_rings, SWEEP_COLUMNS))

    def next_time(self, r: int) -> float:
        """The time of robot r's next move [steps], on its continuous clock."""
        self._clock[r] += self._rng.standard_exponential() * self._mean_gap
        return self._clock[r]

    def next_move(self, r: int) -> int:
        """The step in which robot r's next move falls (steps are 1-based: time (k-1, k] is
        step k)."""
        return max(1, math.ceil(self.next_time(r)))

    def move(self, r: int) -> int:
        """Move robot r to a neighbour of its zone; returns the zone it entered."""
        rng = self._rng
        here, prev = self.zone[r], self.came_from[r]
        options = self._neighbours[here]
        if self._back is not None and prev >= 0:
            if rng.random() < self._back:
                return self._enter(r, here, prev)
            options = [z for z in options if z != prev] or options
        if self._follow is None:
            pick = options
        else:
            row = self.counts[r]
            low = min(int(row[z]) for z in options)
            least = [z for z in options if row[z] == low]
            others = [z for z in options if row[z] != low]
            pick = least if not others or rng.random() < self._follow else others
        return self._enter(r, here, pick[0] if len(pick) == 1 else pick[rng.integers(len(pick))])

    def _enter(self, r: int, here: int, nxt: int) -> int:
        """Count the move's shares as the sensor backend does, then make it."""
        prev = self.came_from[r]
        if prev >= 0:
            self.shares["back"][1] += 1
            if nxt == prev:
                self.shares["back"][0] += 1
            else:
                row = self.counts[r]
                counts = [int(row[z]) for z in self._neighbours[here] if z != prev]
                if min(counts) < max(counts):
                    self.shares["least"][1] += 1
                    self.shares["least"][0] += int(row[nxt]) <= min(counts)
        now, last = self._clock[r], self._entered[r, nxt]
        acc = self.sweep[self._ring[nxt]]
        if last >= 0.0:
            gap = now - last
            self.revisits[0] += 1.0
            self.revisits[1] += gap
            self.revisits[2] += gap * gap
            acc[:3] += (1.0, gap, gap * gap)
        else:  # the first entry of a zone other than the start zone
            acc[3:] += (1.0, now, now * now)
        self._entered[r, nxt] = now
        self.counts[r, nxt] += 1
        self.came_from[r] = here
        self.zone[r] = nxt
        return nxt

    def sweep_counts(self, steps: float) -> dict[str, list]:
        """``extra.sweep_counts`` (:mod:`swarmmap.world.sweep`) of a run of ``steps`` steps."""
        return sweep_counts(self.sweep, self._entered, self._ring, self._entered.shape[0] * steps)
