"""Per-zone probabilities of the event backend: crossings, sightings and misses.

A robot crosses zone z in a step with probability ``cross[z]``: the zone's share of the arena,
S_zone / A (docs/architecture.md, the event semantics), unless ``event.ring_weights`` gives
each ring its own share of the crossings and ``event.crossings_per_step`` their total
(calibrations from the sensor backend). Over a zone holding an object the robot passes over the
patch, and sees it (rule 1), with probability ``see[z]`` = P_s * A / (crossings_per_step *
S_zone) (S_s / S_zone for the geometric P_s and rate), so that an object is seen at rate cross
* see = P_s per step under uniform coverage whatever its zone; otherwise the crossing is one
without detection (rule 2). ``event.see_given_crossing``, if set, replaces that chance in rule 2
only: a crossing of an occupied zone misses its patch with probability 1 - see_given_crossing
(e.g. the sensor backend's measured rate of leaving an occupied zone without detecting its
object), while the sighting rate stays P_s. In the ideal mode sightings do not come from
crossings: each object is seen at rate P_s per step (section 3) and a crossing never forgets an
occupied zone.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from functools import cache
from typing import Any

import numpy as np
from numpy.typing import NDArray

from swarmmap.config import validate
from swarmmap.errors import ConfigError
from swarmmap.run.scenario import Scenario
from swarmmap.world.geometry import ZoneGrid
from swarmmap.world.position_error import check_alone

__all__ = ["ZoneRates", "check_exploration", "event_options", "zone_rates"]


@cache
def _defaults() -> dict[str, Any]:
    return validate({})["event"]


def event_options(options: Mapping[str, Any]) -> dict[str, Any]:
    """The ``event`` config section with the defaults under any key it lacks.

    A scenario built by :func:`swarmmap.run.experiment.scenario_for` carries the validated section;
    one built by hand may carry less. The defaults are a validated empty config's: the schema's,
    under the default reading's preset (:mod:`swarmmap.readings`), as the sensor backend's.
    """
    return {**_defaults(), **options}


@dataclass(frozen=True, eq=False)
class ZoneRates:
    """Per-step probabilities of the events of one robot in each zone, shape (n_zones,).

    Attributes
    ----------
    ring
        Ring of each zone (:meth:`swarmmap.world.geometry.ZoneGrid.ring_index`).
    cross
        Probability of crossing the zone in a step.
    see
        Probability of passing over the zone's patch given a crossing (normal mode).
    sight
        Probability of seeing the zone's object in a step: ``cross * see``, or P_s (ideal).
    miss
        Probability of a crossing without detection of an occupied zone in a step without a
        sighting: ``cross * (1 - see) / (1 - sight)`` (a step holds at most one crossing of a
        zone), or ``cross`` in the ideal mode, where sightings are independent of crossings.
    """

    ring: NDArray[np.int64]
    n_rings: int
    cross: NDArray[np.float64]
    see: NDArray[np.float64]
    sight: NDArray[np.float64]
    miss: NDArray[np.float64]

    @property
    def zones_per_ring(self) -> NDArray[np.int64]:
        return np.bincount(self.ring, minlength=self.n_rings)

    def ring_value(self, values: NDArray[np.float64]) -> list[float]:
        """The value of a per-zone array in each ring (constant over a ring's zones)."""
        first = [int(np.flatnonzero(self.ring == j)[0]) for j in range(self.n_rings)]
        return [float(values[z]) for z in first]


def _crossing(zones: ZoneGrid, area_m2: float, weights: Sequence[float] | None, field: str):
    """Ring of each zone, number of rings, crossing probability, and the visit density
    (crossing probability over the zone's share of the area: exactly 1 for uniform coverage)."""
    ring, n_rings = zones.ring_index()
    area_share = np.asarray(zones.areas_m2) / area_m2
    if weights is None:
        return ring, n_rings, area_share, np.ones(zones.n_zones)
    if len(weights) != n_rings:
        raise ConfigError(
            field, list(weights), f"null or a list of {n_rings} numbers > 0, one per ring"
        )
    share = np.asarray(weights, dtype=float) / float(np.sum(weights))
    per_ring = np.bincount(ring, minlength=n_rings)
    cross = share[ring] / per_ring[ring]
    return ring, n_rings, cross, cross / area_share


def check_exploration(scenario: Scenario) -> None:
    """Refuse an exploration scheme the scenario's mode cannot run.

    The exploration walk (``event.exploration: walk``, :mod:`swarmmap.events.walk`) schedules
    every move: the ideal mode's sightings do not come from crossings (section 3), and
    ``event.plain`` schedules its own crossings. A robot's position error
    (``event.wrong_zone``, ``event.spot_miss``, or by the time since the start
    ``event.position_error_by_time``) acts on a zone's crossings: it needs them
    scheduled (the walk or ``event.plain``), not the ideal mode, and ``spot_miss`` needs
    ``event.forgetting: spot``. :func:`zone_rates` calls it, so that whoever checks a
    scenario's rates (the calibration's overlays, before any run) meets every refusal the
    simulation would.

    Raises
    ------
    ConfigError
        Naming the first key refused, its value and what is allowed.
    """
    opts = event_options(scenario.options)
    walk = opts["exploration"] == "walk"
    if walk and (scenario.ideal or opts["plain"]):
        raise ConfigError(
            "event.exploration",
            "walk",
            "independent with --ideal (its sightings do not come from crossings) or with"
            " event.plain (its own scheduled crossings)",
        )
    explicit = bool(opts["plain"]) or walk
    schedule = check_alone(opts)
    for key, allowed in (("wrong_zone", True), ("spot_miss", opts["forgetting"] == "spot")):
        values = [float(opts[key])]
        name = f"event.{key}"
        if schedule is not None:
            values, name = schedule[key], f"event.position_error_by_time.{key}"
        if any(values) and (scenario.ideal or not explicit or not allowed):
            raise ConfigError(
                name,
                values[0] if len(values) == 1 else values,
                "0 with --ideal, with independent crossings (it acts on a zone's crossings:"
                " event.exploration walk or event.plain)"
                + ("" if key == "wrong_zone" else " or with event.forgetting zone"),
            )


def zone_rates(scenario: Scenario, ring_weights: Sequence[float] | None = None) -> ZoneRates:
    """The per-zone probabilities of a scenario (module docstring).

    Raises
    ------
    ConfigError
        If the scenario's exploration scheme is refused (:func:`check_exploration`),
        ring_weights has the wrong length, or (normal mode) P_s is so large that a crossing
        would see an object with probability above 1 in some usable zone.
    """
    check_exploration(scenario)
    arena = scenario.arena
    zones = arena.zones
    field = f"event.ring_weights.{arena.name}"
    ring, n_rings, cross, density = _crossing(zones, arena.area_m2, ring_weights, field)
    rate = float(event_options(scenario.options)["crossings_per_step"])
    cross = cross * rate
    if np.any(cross > 1.0):
        raise ConfigError(
            "event.crossings_per_step",
            rate,
            f"a rate giving every zone a crossing probability <= 1 (<= {rate / cross.max():.3g})",
        )
    p_s = scenario.primitives.p_s
    see_raw = p_s * arena.area_m2 / (rate * np.asarray(zones.areas_m2))
    see = np.minimum(1.0, see_raw)
    if scenario.ideal:
        sight = np.full(zones.n_zones, p_s)
        miss = cross.copy()
    else:
        worst = float(np.max(see_raw[zones.usable], initial=0))
        if scenario.n_objects and worst > 1.0:
            rates_p_s = scenario.constants.rates.p_s
            key = "model.p_s_scale" if rates_p_s is None else "model.rates.p_s"
            limit = p_s / worst
            raise ConfigError(
                key,
                rates_p_s if rates_p_s is not None else scenario.constants.p_s_scale,
                f"a value giving P_s <= {limit:.4g} in the {arena.name} arena (P_s = {p_s:.4g}"
                " now): a robot crossing a zone sees its object with probability"
                " P_s * A / (event.crossings_per_step * S_zone) <= 1; or use --ideal",
            )
        # cross * see, written P_s * density so that every zone of a uniformly covered arena
        # has the same sighting rate, P_s, to the last bit (a relocated object's sighting
        # clock then runs on, memoryless, instead of being redrawn).
        sight = np.where(zones.usable, p_s * density, cross * see)
        given = event_options(scenario.options)["see_given_crossing"]
        if given is not None:
            if event_options(scenario.options)["plain"]:
                raise ConfigError(
                    "event.see_given_crossing",
                    given,
                    "null with event.plain (the plain scheme sees on a crossing with S_s/S_zone)",
                )
            see = np.where(zones.usable, float(given), see)
        with np.errstate(divide="ignore", invalid="ignore"):
            miss = np.where(sight < 1.0, cross * (1.0 - see) / (1.0 - sight), 0.0)
        if given is not None and np.any(miss[zones.usable] > 1.0):
            raise ConfigError(
                "event.see_given_crossing",
                given,
                f"a value >= {1 - float(np.min((1 - sight) / cross)):.4g} here: a crossing that"
                " misses the patch must have a probability <= 1 in a step without a sighting",
            )
    ro = [np.ascontiguousarray(a) for a in (ring, cross, see, sight, miss)]
    for a in ro:
        a.setflags(write=False)
    return ZoneRates(ro[0], n_rings, ro[1], ro[2], ro[3], ro[4])
