"""The ``simulated`` variant: the process the simulators run, learning rules and all (2.3, 3).

The ``consistent`` variant models the paper's assumptions (perfect learning, no false
forgetting). The simulators also run rule 2 (a robot that crosses a zone with w > 0 without
detecting an object sets w = 1, at zone or spot granularity: ``event.forgetting``), rule 3's
averaging (w = (w + w')/2 when told a newer tau, the database included) with the threshold H
deciding what is known, and a jamming window (``event.jamming_window_s``). This module derives
the learning time and the dynamic means of that process from the keys the event backend reads
(``model.rates.*`` through the primitives, ``event.ring_weights``,
``event.crossings_per_step``, ``event.forgetting``, ``event.global_forgetting``,
``event.jamming_window_s``, ``event.wrong_zone``, ``event.spot_miss``); docs/model.md,
section 11, has the derivation and the measured error of each approximation.

One zone z, per step of the paper's unit:

* a robot crosses z with probability ``cross[z]`` and then, over an object, passes over its
  patch with ``see[z]`` (the event backend's :func:`~swarmmap.events.zones.zone_rates`): a
  sighting s = cross see, and, under ``zone`` forgetting, a crossing without detection
  f = cross (1 - see); under ``spot``, f = cross (1 - see) ``spot_miss`` over an object (the
  position error's unseen visits that forget it; 0 by default) and the spot-pass rate
  ``sight[z]`` over an empty zone; a share ``wrong_zone`` of the sightings is recorded in
  another zone, so s = cross see (1 - ``wrong_zone``);
* **local**: a robot's entry since its last database meeting is N (nothing newer than its
  copy), S (a sighting, w = 99) or F (a crossing without detection, w = 1). A sighting is one
  event however many robots heard it (rule 3 takes only a newer tau), delivered at the first
  meeting of any of its k = 1 + (N_r - 1) h knowers, one that heard it with (k - 1) / k (its
  copy averaged with the 99: :attr:`LocalZones.maps`); an event is lost when a newer one of
  the zone reached the database first (:func:`acceptance`), never while the database has
  w = 0. A delivery of value v makes the database's weight (w + v) / 2. While the database
  has w = 0 the robots' entries are conditioned on no delivery yet (a robot that met it with
  an entry would have delivered it);
* **global**: the database hears a broadcast iff its robot is alone in its jamming window;
  sightings broadcast (z, 99) and, under ``broadcast`` forgetting, a robot whose entry has
  w > 1 broadcasts its forgetting (z, 1): the chain is on (j, w), j the robots with w > 1
  (:class:`GlobalZones`);
* **the sweep** (``event.exploration: walk``, the law ``model.sweep``): a robot that has not
  yet sighted a zone's object does so with the hazard of its first sighting, a phase-type law
  of the first entry and the revisits (:mod:`.sweep`), while the database has nothing of the
  zone (local: from N at copy 0; global: the robots that are no knowers at w = 0);
* what the database knows: w > H and w > 1, H = ((M - m) / 2 + M_A) / 2 over its positive
  weights. The static runs read H off four weight levels of the object zones, and "every
  object known at once" is the first passage of the chain on the counts of zones per level
  (:mod:`.known_at_once`); the dynamic means replace H by a bar theta per zone
  (:func:`dynamic_threshold`).

Approximations (measured in docs/model.md): robots independent given the database's weight,
the sweep only in the first sightings of the static runs (the dynamic means draw crossings
independently),
their copies taken at its current weight; at most one delivery per zone and sub-step; weights
on a grid of 1 (split linearly); zones independent, the kinds lumped by their shares at each
step; each level's zones at its mean weight in H (the static runs), the bar theta (the
dynamic ones); robot-robot exchanges at meetings left out; the incorrect entries that
wrong-zone sightings write elsewhere left out (they only move H).
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from dataclasses import dataclass
from functools import cached_property
from typing import Any

import numpy as np
from numpy.typing import NDArray

from swarmmap.analytic.distribution import LearningTime, Tail
from swarmmap.analytic.known_at_once import (
    SEEN,
    STALE,
    first_passage,
    level_means,
    weight_levels,
    zone_kernels,
)
from swarmmap.analytic.sweep import SweepLaw, first_sighting_hazard
from swarmmap.errors import ConfigError, SwarmmapError
from swarmmap.world.geometry import Arena, Primitives
from swarmmap.world.position_error import check_alone, mean_share

__all__ = [
    "GRID",
    "GlobalZones",
    "LocalZones",
    "Process",
    "acceptance",
    "collision_fraction",
    "dynamic_threshold",
    "local_robot_chain",
    "process_from_config",
    "simulated_dynamic_model",
    "simulated_learning_time",
    "zone_probabilities",
]

FloatArray = NDArray[Any]

MAX_GLOBAL_ROBOTS = 12
MAX_STATIC_OBJECTS = 20
"""The static learning time's count chain has C(N_s + 3, 3) states (1771 for 20 objects)."""
GRID = np.arange(0.0, 100.0)  # weights 0, 1, ..., 99: 0, STALE, SEEN and (1 + 99)/2 exactly
_SETTLED = 1e-13  # a distribution this close (L1) to the step before has settled


def collision_fraction(window_s: float | None, step_s: float) -> float:
    """omega: the probability that two broadcasts of one step fall in one jamming window.

    The step is cut into step_s / window windows (the last one shorter), each broadcaster's
    window drawn uniformly in time: omega = sum of the squared window fractions; 1 for a
    window of a step or more, or none given (the event backend's default).
    """
    if window_s is None or window_s >= step_s:
        return 1.0
    slots = step_s / window_s
    whole = math.floor(slots)
    last = slots - whole
    return (whole + last * last) / (slots * slots)


@dataclass(frozen=True)
class Process:
    """The simulated process of one point: per-zone rates and the switches that matter.

    ``cross``, ``see``, ``sight`` are per usable zone (the event backend's zone_rates);
    ``omega`` is :func:`collision_fraction`; ``wrong_zone`` and ``spot_miss`` are a robot's
    position error (``event.wrong_zone``, ``event.spot_miss``: docs/model.md, section 11);
    ``sweep`` the robots' sweep (``model.sweep``, with ``event.exploration`` walk; None:
    independent crossings); ``by_time`` the position error by the time since the start
    (``event.position_error_by_time``, in place of the two shares; :meth:`over`); ``start`` per
    usable zone the chance that a robot starts in it, its start a visit
    (``event.start_visit``; None: no start visit).
    """

    comm: str
    n_robots: int
    n_objects: int
    p_s: float
    p_db: float
    p_c: float
    step_s: float
    cross: FloatArray
    see: FloatArray
    sight: FloatArray
    forgetting: str
    global_forgetting: str
    omega: float
    wrong_zone: float = 0.0
    spot_miss: float = 0.0
    sweep: SweepLaw | None = None
    by_time: Mapping[str, Any] | None = None
    start: FloatArray | None = None

    def over(self, until_s: float) -> Process:
        """The process with the two shares of ``by_time`` averaged over [0, ``until_s``]
        (``inf``: the settled shares of the last bin); itself without ``by_time``."""
        if self.by_time is None:
            return self
        return dataclasses.replace(
            self,
            wrong_zone=mean_share(self.by_time, "wrong_zone", until_s),
            spot_miss=mean_share(self.by_time, "spot_miss", until_s),
            by_time=None,
        )

    def occupied_rates(self) -> tuple[FloatArray, FloatArray]:
        """(s, f) per usable zone holding an object: a sighting recorded in the zone (a share
        ``wrong_zone`` of them goes to a neighbour), and rule 2 there: a crossing without
        detection (zone forgetting), or an unseen visit that forgets with ``spot_miss``
        (spot)."""
        unseen = self.cross * (1.0 - self.see)
        f = unseen if self.forgetting == "zone" else unseen * self.spot_miss
        return self.sight * (1.0 - self.wrong_zone), f

    def zone_kinds(self) -> tuple[FloatArray, FloatArray]:
        """(rows s, f, cross, and with a sweep start and see, of every kind of occupied zone;
        each kind's number of usable zones): the zones lumped by every rate their chains read
        (:meth:`occupied_rates`, the crossing, and the first sighting's start chance and its
        visit's sighting)."""
        s_z, f_z = self.occupied_rates()
        rows = [s_z, f_z, self.cross]
        if self.sweep is not None:  # the first sighting's hazard reads the start's too
            rows += [self.start_shares(), self.see]
        return np.unique(np.stack(rows), axis=1, return_counts=True)

    def start_shares(self) -> FloatArray:
        """Per usable zone, the chance that a robot starts in it, its start a visit (0
        without ``start``)."""
        return np.zeros_like(self.cross) if self.start is None else self.start

    def first_hazard(self, kinds: FloatArray) -> FloatArray | None:
        """(T, K) the first sighting's hazard of the ``kinds`` (:meth:`zone_kinds`): zones
        crossed with ``cross`` and sighted with ``s`` a step, a robot starting in one with
        ``start`` and its start visit seeing with ``see``, recorded in the right zone (the
        odometry starts exact) (:func:`~swarmmap.analytic.sweep.first_sighting_hazard`), or
        None without a sweep."""
        if self.sweep is None:
            return None
        s, _, cross, start, see = kinds
        return first_sighting_hazard(self.sweep, cross, s / cross, start, see)

    def empty_rate(self) -> FloatArray:
        """Rule 2's rate on an empty zone: its crossings (zone) or spot passes (spot)."""
        return self.cross if self.forgetting == "zone" else self.sight

    def hearing(self) -> float:
        """h of the consistent variant, with broadcasts colliding only within a window."""
        if self.n_robots < 2:
            return 0.0
        q = 1.0 - self.p_s
        self_busy = self.omega * (1.0 - q ** (self.n_objects - 1))
        other = self.omega * self.p_c * (1.0 - q**self.n_objects)
        return self.p_c * (1.0 - self_busy) * (1.0 - other) ** (self.n_robots - 2)


def zone_probabilities(
    arena: Arena, primitives: Primitives, options: Mapping[str, Any]
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """(cross, see, sight) per zone, the event backend's law (docs/event-backend.md, "What
    happens"): a zone's share of the crossings, S_zone / A or its ring's weight split among the
    ring's zones (``event.ring_weights``), times ``event.crossings_per_step`` c; the chance a
    crossing of an occupied zone passes over the patch, P_s A / (c S_zone), or
    ``event.see_given_crossing`` when set; the sighting rate, P_s times the visit density, or,
    where the exploration walk schedules every crossing and each sees with
    ``see_given_crossing``, cross times that chance. The backends do not import each other, so
    the law is written here too and ``tests/test_analytic_simulated.py`` holds it equal to the
    event backend's."""
    zones = arena.zones
    ring, n_rings = zones.ring_index()
    area_share = np.asarray(zones.areas_m2) / arena.area_m2
    weights = (options.get("ring_weights") or {}).get(arena.name)
    if weights is None:
        cross, density = area_share, np.ones(zones.n_zones)
    else:
        if len(weights) != n_rings:
            raise ConfigError(
                f"event.ring_weights.{arena.name}",
                list(weights),
                f"null or a list of {n_rings} numbers > 0, one per ring",
            )
        share = np.asarray(weights, dtype=float) / float(np.sum(weights))
        per_ring = np.bincount(ring, minlength=n_rings)
        cross = share[ring] / per_ring[ring]
        density = cross / area_share
    rate = float(options.get("crossings_per_step", 1.0))
    cross = cross * rate
    if np.any(cross > 1.0):
        raise ConfigError(
            "event.crossings_per_step", rate, "a rate giving every zone a crossing probability <= 1"
        )
    see_raw = primitives.p_s * arena.area_m2 / (rate * np.asarray(zones.areas_m2))
    if np.max(see_raw[zones.usable], initial=0.0) > 1.0:
        raise ConfigError(
            "model.p_s_scale",
            primitives.p_s,
            "a P_s for which a crossing sees "
            "its zone's object with probability <= 1 (or the consistent variant)",
        )
    see = np.minimum(1.0, see_raw)
    sight = np.where(zones.usable, primitives.p_s * density, cross * see)
    given = options.get("see_given_crossing")
    if given is not None:
        see = np.where(zones.usable, float(given), see)
        if options.get("exploration", "independent") == "walk":
            sight = np.where(zones.usable, cross * see, sight)
    return cross, see, sight


def process_from_config(
    config: Mapping[str, Any],
    arena: Arena,
    primitives: Primitives,
    comm: str,
    n_robots: int,
    n_objects: int,
) -> Process:
    """The simulated process from the keys the event backend reads (module docstring)."""
    if n_objects > MAX_STATIC_OBJECTS:
        raise ConfigError(
            "n_objects",
            n_objects,
            f"at most {MAX_STATIC_OBJECTS} for the simulated variant (its chain on the counts "
            "of object zones per weight level grows as N_s^3)",
        )
    if comm == "global" and n_robots > MAX_GLOBAL_ROBOTS:
        raise ConfigError(
            "--robots",
            n_robots,
            f"at most {MAX_GLOBAL_ROBOTS} for the simulated variant under global communication "
            f"(its chain has (N_r + 1) x {len(GRID)} states)",
        )
    options = dict(config.get("event", {}))
    cross, see, sight = zone_probabilities(arena, primitives, options)
    usable = np.asarray(arena.zones.usable)
    forgetting = str(options.get("forgetting", "zone"))
    global_forgetting = str(options.get("global_forgetting", "broadcast"))
    if forgetting not in ("zone", "spot"):
        raise ConfigError("event.forgetting", forgetting, "one of zone, spot")
    if global_forgetting not in ("broadcast", "none"):
        raise ConfigError("event.global_forgetting", global_forgetting, "one of broadcast, none")
    spot_miss = float(options.get("spot_miss", 0.0))
    by_time = check_alone(options)
    misses = [spot_miss] if by_time is None else by_time["spot_miss"]
    if any(misses) and forgetting != "spot":
        raise ConfigError(
            "event.spot_miss" if by_time is None else "event.position_error_by_time.spot_miss",
            spot_miss if by_time is None else misses,
            "0 with event.forgetting zone (a miss of a spot's pass)",
        )
    sweep = _sweep_law(config, options)
    # a robot placed uniformly on the floor (events.walk); its start zone a visit
    start = (
        (np.asarray(arena.zones.areas_m2) / float(np.sum(arena.zones.areas_m2)))[usable]
        if sweep is not None and options.get("start_visit", True)
        else None
    )
    return Process(
        by_time=by_time,
        sweep=sweep,
        start=start,
        comm=comm,
        n_robots=n_robots,
        n_objects=n_objects,
        p_s=primitives.p_s,
        p_db=primitives.p_db,
        p_c=primitives.p_c,
        step_s=primitives.step_s,
        cross=cross[usable],
        see=see[usable],
        sight=sight[usable],
        forgetting=forgetting,
        global_forgetting=global_forgetting,
        omega=collision_fraction(options.get("jamming_window_s"), primitives.step_s),
        wrong_zone=float(options.get("wrong_zone", 0.0)),
        spot_miss=spot_miss,
    )


def _sweep_law(config: Mapping[str, Any], options: Mapping[str, Any]) -> SweepLaw | None:
    """``model.sweep`` when the event backend's robots walk (``event.exploration: walk``);
    None for independent crossings, whatever ``model.sweep`` says."""
    if options.get("exploration", "independent") != "walk":
        return None
    given = dict((config.get("model") or {}).get("sweep") or {})
    for key in ("first_entry", "first_entry_cv", "revisit_cv"):
        if given.get(key) is None:
            raise ConfigError(
                f"model.sweep.{key}",
                None,
                "a number > 0 with event.exploration walk (the robots' sweep, which the "
                "calibration measures), or event.exploration independent",
            )
    return SweepLaw(
        float(given["first_entry"]), float(given["first_entry_cv"]), float(given["revisit_cv"])
    )


# -- the averaging maps ---------------------------------------------------------------------


def _project(values: FloatArray) -> FloatArray:
    """Rows: the grid distribution of each value (linear split between grid neighbours)."""
    x = np.clip(np.asarray(values, dtype=float), GRID[0], GRID[-1])
    lo = np.minimum(np.floor(x).astype(int), len(GRID) - 2)
    frac = x - GRID[lo]
    out = np.zeros((x.size, len(GRID)))
    rows = np.arange(x.size)
    out[rows, lo] += 1.0 - frac
    out[rows, lo + 1] += frac
    return out


def _average_with(v: FloatArray | float) -> FloatArray:
    """A[g, g']: the database's weight after w = (w_g + v) / 2 (v may depend on w_g)."""
    v = np.broadcast_to(np.asarray(v, dtype=float), GRID.shape)
    return _project((GRID + v) / 2.0)


# -- local communication: a robot's entry since its last database meeting -----------------

N_STATE, S_STATE, F_STATE = 0, 1, 2
N_ROBOT_STATES = 3
ROBOT_VALUES = (math.nan, SEEN, STALE)
"""N: nothing newer than its copy (it delivers nothing); S: a sighting (w = 99); F: a crossing
without detection (w = 1), the last of its events."""


def local_robot_chain(
    s: float, f: float, copy_positive: bool, s_first: float | None = None
) -> FloatArray:
    """E[x, x']: one step of a robot's entry for one zone: its own sighting (s) or crossing
    without detection (f; rule 2 acts only on w > 0, so not from N when the copy is 0).
    ``s_first``: the sighting rate from N with the copy at 0, where the robot has not sighted
    the object yet (the sweep's settled hazard, :mod:`.sweep`)."""
    e = np.zeros((N_ROBOT_STATES, N_ROBOT_STATES))
    for x in range(N_ROBOT_STATES):
        s_x = s_first if s_first is not None and not copy_positive and x == N_STATE else s
        e[x, S_STATE] += s_x
        forgets = copy_positive or x != N_STATE
        e[x, F_STATE if forgets else x] += f
        e[x, x] += 1.0 - s_x - f
    return e


@dataclass(frozen=True, eq=False)
class LocalZones:
    """Occupied zones of K kinds under local communication (module docstring): per kind the
    robots' step ``e0`` (copy w = 0) and ``ep`` (copy w > 0), (K, X, X), and the probability
    ``meet`` (K, X) that a robot in state x meets the database (and resets to N), and the
    probability ``accept`` (K, X) that the database takes what it delivers (its tau is newer:
    :func:`acceptance`); ``relayed`` the share of sightings that reach the database through a
    robot that was told them (:attr:`maps`); ``first`` (T, K), the sweep's hazard of a robot's
    first sighting in steps 1..T from the start (:mod:`.sweep`), the rate from N while the
    database has nothing of the zone (``e0`` has its settled value), or None."""

    n_robots: int
    e0: FloatArray
    ep: FloatArray
    meet: FloatArray
    accept: FloatArray
    relayed: float = 0.0
    first: FloatArray | None = None

    @cached_property
    def maps(self) -> FloatArray:
        """The database's averaging maps (X, G, G) by what a robot delivers: nothing (N), a
        sighting (S) and a crossing without detection (F, w = 1). A sighting told to another
        robot reaches it averaged with that robot's copy, taken at the database's weight w
        (rule 3: (w + 99) / 2), so a relayed sighting leaves the database at
        (w + (w + 99) / 2) / 2; told at first hand, at (w + 99) / 2."""
        relay = _average_with((GRID + SEEN) / 2.0)
        told = (1.0 - self.relayed) * _MAPS[S_STATE] + self.relayed * relay
        return np.stack([_MAPS[N_STATE], told, _MAPS[F_STATE]])

    @property
    def sub(self) -> int:
        """Sub-steps per step, so that a sub-step's delivery probability stays <= 1/2."""
        return max(1, math.ceil(self.n_robots * float(np.max(self.meet)) / 0.5))

    def robots_step(self, robot: FloatArray) -> FloatArray:
        """Robots' marginals (K, 2, X) one step on: meetings reset to N, then the events.
        The marginals at copy 0 are conditioned on the database still having w = 0: there a
        robot that meets the database with an entry delivers it, and leaves (renormalised)."""
        met = robot * self.meet[:, None, :]
        after = robot - met
        back = met.sum(axis=2)
        back[:, 0] = met[:, 0, N_STATE]
        after[:, :, N_STATE] += back
        after[:, 0] /= after[:, 0].sum(axis=1, keepdims=True)
        return np.stack(
            [
                np.einsum("kx,kxy->ky", after[:, 0], self.e0),
                np.einsum("kx,kxy->ky", after[:, 1], self.ep),
            ],
            axis=1,
        )

    def stationary_robots(self) -> FloatArray:
        """The robots' settled marginals (K, 2, X), by squaring their one-step map."""
        n_k = len(self.meet)
        out = np.zeros((n_k, 2, N_ROBOT_STATES))
        for k in range(n_k):
            for c, e in enumerate((self.e0[k], self.ep[k])):
                m = (np.diag(1.0 - self.meet[k]) + np.outer(self.meet[k], np.eye(3)[N_STATE])) @ e
                out[k, c] = _settle(m)[N_STATE]
        return out

    def _deliveries(self, robot: FloatArray) -> FloatArray:
        """Per sub-step, P(a delivery of state x) (K, X, 2), for w = 0 (0) and w > 0 (1). While
        the database has nothing of the zone (w = 0) no newer event can have reached it, so
        every delivery is taken; after, with ``accept``."""
        taken = robot * np.stack([self.meet, self.meet * self.accept], axis=1)
        r_del = self.n_robots / self.sub * np.transpose(taken, (0, 2, 1))
        r_del[:, N_STATE] = 0.0
        return r_del

    def apply(self, p: FloatArray, robot: FloatArray) -> FloatArray:
        """p (K, A, G) one sub-step on, without forming the kernel: sum_x r(x) p M_x plus the
        mass that receives nothing."""
        r_del = self._deliveries(robot)  # (K, X, 2)
        by_w = np.where(np.arange(len(GRID)) == 0, r_del[:, :, None, 0], r_del[:, :, None, 1])
        maps = self.maps
        moved = (p * by_w[:, None, S_STATE]) @ maps[S_STATE] + (p * by_w[:, None, F_STATE]) @ maps[
            F_STATE
        ]
        return moved + p * (1.0 - by_w[:, 1:].sum(axis=1))[:, None, :]

    def kernel(self, robot: FloatArray, whole: bool = True) -> FloatArray:
        """The database's kernel (K, G, G) over one step (``whole``) or one sub-step, given the
        robots' marginals (first order: at most one delivery a sub-step, N_r meet r(x) / sub
        for state x)."""
        sub = self.sub
        maps = self.maps
        r_del = self._deliveries(robot)
        n_k, g = r_del.shape[0], len(GRID)
        k = np.zeros((n_k, g, g))
        k[:, 0] = np.einsum("kx,xh->kh", r_del[:, :, 0], maps[:, 0, :])
        k[:, 0, 0] += 1.0 - r_del[:, :, 0].sum(axis=1)
        k[:, 1:] = np.einsum("kx,xgh->kgh", r_del[:, :, 1], maps[:, 1:, :])
        idx = np.arange(1, g)
        k[:, idx, idx] += (1.0 - r_del[:, :, 1].sum(axis=1))[:, None]
        return np.linalg.matrix_power(k, sub) if sub > 1 and whole else k


def stationary(kernels: FloatArray) -> FloatArray:
    """The stationary distribution of each stochastic matrix of a stack (K, S, S), (K, S):
    pi (M - I) = 0 with sum pi = 1, one linear solve each (the chains here have one closed
    class; the transient states, such as w = 0, get 0)."""
    k, n = kernels.shape[0], kernels.shape[1]
    a = np.transpose(kernels, (0, 2, 1)) - np.eye(n)[None]
    a[:, -1, :] = 1.0
    b = np.zeros((k, n))
    b[:, -1] = 1.0
    pi = np.linalg.solve(a, b[..., None])[..., 0]
    return np.clip(pi, 0.0, None) / np.clip(pi, 0.0, None).sum(axis=1, keepdims=True)


def _settle(m: FloatArray, squarings: int = 40) -> FloatArray:
    """lim m^t for a stochastic matrix (or a stack of them) whose chain mixes: every row is
    the stationary distribution (2^40 steps, by squaring)."""
    for _ in range(squarings):
        m = m @ m
    return m


_MAPS = np.stack([np.eye(len(GRID))] + [_average_with(v) for v in ROBOT_VALUES[1:]])


@dataclass(frozen=True, eq=False)
class Transient:
    """Per step t and kind k, the weights lumped into levels (an int per state): P(level l)
    ``occ`` (T, K, L), P(level i at t and j at t + 1) ``flux`` (T, K, L, L) and E[w; level l]
    ``wsum`` (T, K, L), until the weights have settled. With the two levels of a known mask
    (1: known) ``pk`` is P(known)."""

    occ: FloatArray
    flux: FloatArray
    wsum: FloatArray

    @property
    def pk(self) -> FloatArray:
        return self.occ[:, :, 1]

    @property
    def mean(self) -> FloatArray:
        """E[w] per step and kind."""
        return self.wsum.sum(axis=2)


def _levels(known: NDArray[np.bool_] | NDArray[np.int64]) -> tuple[NDArray[np.int64], int]:
    """A state's level (a known mask is the two levels 0 / 1) and the number of levels."""
    given = np.asarray(known)
    lev = given.astype(np.int64)
    return lev, 2 if given.dtype == bool else int(lev.max(initial=0)) + 1


def _sparse_maps(maps: FloatArray) -> tuple[NDArray[np.int64], FloatArray]:
    """Averaging maps (X, G, G) as the columns and values of each row's non-zeros (X, G, W),
    padded with zeros: the compiled loop's form."""
    width = int((maps > 0).sum(axis=2).max())
    idx = np.zeros((*maps.shape[:2], width), dtype=np.int64)
    val = np.zeros((*maps.shape[:2], width))
    for x in range(maps.shape[0]):
        for h in range(maps.shape[1]):
            cols = np.flatnonzero(maps[x, h])
            idx[x, h, : len(cols)] = cols
            val[x, h, : len(cols)] = maps[x, h, cols]
    return idx, val


def _robots_phase_kernel():
    """The compiled loop of :func:`transient` while the robots' marginals settle (numba,
    compiled on first use and cached): the same operations as ``LocalZones.robots_step`` and
    ``LocalZones.apply`` with the averaging maps' non-zeros per row (two, four for a relayed
    sighting's mixture)."""
    import numba

    @numba.njit(cache=True)
    def run(
        e0, ep, first, meet, accept, n_robots, sub, p0, r0, lev, n_lev, grid, idx, val, steps, tol
    ):
        n_k, g = p0.shape
        x_n = e0.shape[1]
        cur = p0.copy()
        robot = r0.copy()
        occ = np.zeros((steps, n_k, n_lev))
        flux = np.zeros((steps, n_k, n_lev, n_lev))
        wsum = np.zeros((steps, n_k, n_lev))
        split = np.zeros((n_k, n_lev, g))
        new = np.zeros((n_k, n_lev, g))
        nxt_r = np.zeros_like(robot)
        after = np.zeros(x_n)
        for t in range(steps):
            # robots: meetings reset to N, then one step of their entry; at copy 0, given
            # the database still at w = 0, an entry that met it was delivered and leaves
            diff = 0.0
            for k in range(n_k):
                for c in range(2):
                    met_total = 0.0
                    kept = 0.0
                    for x in range(x_n):
                        met = robot[k, c, x] * meet[k, x]
                        after[x] = robot[k, c, x] - met
                        if c == 1 or x == 0:
                            met_total += met
                        kept += after[x]
                    after[0] += met_total
                    if c == 0:
                        for x in range(x_n):
                            after[x] /= kept + met_total
                    swept = c == 0 and t < first.shape[0]
                    for y in range(x_n):
                        acc = 0.0
                        for x in range(x_n):
                            if swept and x == 0:  # N, nothing sighted yet: the sweep's hazard
                                h = first[t, k]
                                acc += after[0] * (h if y == 1 else (1.0 - h if y == 0 else 0.0))
                            else:
                                acc += after[x] * (e0[k, x, y] if c == 0 else ep[k, x, y])
                        nxt_r[k, c, y] = acc
                        diff += abs(acc - robot[k, c, y])
            robot[:, :, :] = nxt_r
            if diff < tol and t >= first.shape[0]:
                return occ[:t], flux[:t], wsum[:t], cur, robot, t
            split[:, :, :] = 0.0
            for k in range(n_k):
                for h in range(g):
                    split[k, lev[h], h] = cur[k, h]
            for _ in range(sub):
                new[:, :, :] = 0.0
                for k in range(n_k):
                    for col in range(2):
                        # at w = 0 (col 0) nothing newer reached the database: all taken
                        a_s = accept[k, 1] if col else 1.0
                        a_f = accept[k, 2] if col else 1.0
                        r_s = n_robots / sub * robot[k, col, 1] * meet[k, 1] * a_s
                        r_f = n_robots / sub * robot[k, col, 2] * meet[k, 2] * a_f
                        for a in range(n_lev):
                            for h in range(g):
                                if (h == 0) != (col == 0):
                                    continue
                                q = split[k, a, h]
                                if q == 0.0:
                                    continue
                                new[k, a, h] += q * (1.0 - r_s - r_f)
                                for e in range(idx.shape[2]):
                                    new[k, a, idx[1, h, e]] += q * r_s * val[1, h, e]
                                    new[k, a, idx[2, h, e]] += q * r_f * val[2, h, e]
                split[:, :, :] = new
            for k in range(n_k):
                for h in range(g):
                    occ[t, k, lev[h]] += cur[k, h]
                    wsum[t, k, lev[h]] += cur[k, h] * grid[h]
                    total = 0.0
                    for a in range(n_lev):
                        flux[t, k, a, lev[h]] += split[k, a, h]
                        total += split[k, a, h]
                    cur[k, h] = total
        return occ, flux, wsum, cur, robot, -1

    return run


_COMPILED: dict[str, Any] = {}


def _settling_steps(zones: LocalZones) -> int:
    """Steps within which the robots' marginals settle to 1e-15 once the sweep's hazard has:
    at copy w > 0 every step resets a robot's entry with at least the smallest meeting
    probability m, so within log(1e-15) / log(1 - m); at copy 0, conditioned on no delivery
    (:meth:`LocalZones.robots_step`), at the ratio of the second eigenvalue of its one-step
    map to the first (none below 1: at most 2^20 steps)."""
    ratios = [1.0 - float(np.min(zones.meet))]
    reset = np.zeros(N_ROBOT_STATES)
    reset[N_STATE] = 1.0
    for k in range(len(zones.meet)):
        step = (np.diag(1.0 - zones.meet[k]) + zones.meet[k, N_STATE] * np.outer(reset, reset)) @ (
            zones.e0[k]
        )
        mod = np.sort(np.abs(np.linalg.eigvals(step)))[::-1]
        ratios.append(float(mod[1] / mod[0]) if mod[0] > 0 else 0.0)
    ratio = max(ratios)
    if ratio >= 1.0 - 1e-12:
        return 1 << 20
    return math.ceil(math.log(1e-15) / math.log(ratio)) + 16


def transient(
    zones: LocalZones,
    p0: FloatArray,
    r0: FloatArray,
    known: NDArray[np.bool_] | NDArray[np.int64],
    max_steps: int = 1 << 20,
) -> Transient:
    """Step the weights of every kind from p0 (K, G), robots from r0 (K, 2, X), until the
    robots have settled (compiled, :func:`_robots_phase_kernel`), then under the constant
    kernel until the weights are within 1e-9 (L1) of the step before (:func:`_fixed_phase`);
    lumped by ``known``, a mask or each weight's level (:class:`Transient`)."""
    if "robots" not in _COMPILED:
        _COMPILED["robots"] = _robots_phase_kernel()
    lev, n_lev = _levels(known)
    idx, val = _sparse_maps(zones.maps)
    first = zones.first if zones.first is not None else np.zeros((0, len(zones.meet)))
    max_steps = min(max_steps, len(first) + _settling_steps(zones))
    occ, flux, wsum, cur, robot, steps = _COMPILED["robots"](
        zones.e0,
        zones.ep,
        np.ascontiguousarray(first, dtype=float),
        zones.meet,
        zones.accept,
        float(zones.n_robots),
        zones.sub,
        np.array(p0, dtype=float),
        np.array(r0, dtype=float),
        lev,
        n_lev,
        GRID,
        idx,
        val,
        max_steps,
        _SETTLED,
    )
    if steps < 0:
        raise SwarmmapError(
            f"the simulated variant: the robots' entries have not settled in {max_steps} steps"
        )
    head = Transient(occ, flux, wsum)
    return _fixed_phase(zones.kernel(robot), cur, lev, n_lev, GRID, head)


# -- the threshold H --------------------------------------------------------------------------


def dynamic_threshold(mean_positive: float, top: float = SEEN) -> float:
    """theta for the dynamic runs: H with M = ``top`` (the largest weight), m = 1 (the stale
    zones), M_A the mean over every positive zone."""
    return max(STALE, ((top - STALE) / 2.0 + mean_positive) / 2.0)


def expected_max(p: FloatArray, n: int) -> float:
    """E[max] of n independent weights with distribution p on the grid."""
    cdf = np.cumsum(p)
    below = np.concatenate([[0.0], cdf[:-1]])
    return float(GRID @ (cdf**n - below**n))


# -- every object known at once: the tail of the count chain ---------------------------------


def _tail(x: FloatArray, q: FloatArray, steps: int) -> FloatArray:
    """S over ``steps`` further steps of the homogeneous count chain, from x."""
    vals, vecs = np.linalg.eig(q)
    coef = (x @ vecs) * np.linalg.solve(vecs, np.ones(len(x)))
    t = np.arange(1, steps + 1, dtype=float)
    out = np.zeros(steps)
    for c, v in zip(coef, vals, strict=True):
        out += np.real(c * np.exp(t * np.log(v + 0j)))
    return out.clip(0.0, 1.0)


_BLOCK = 32


def _fixed_phase(
    kernel: FloatArray,
    p: FloatArray,
    lev: NDArray[np.int64],
    n_lev: int,
    weights: FloatArray,
    head: Transient,
) -> Transient:
    """Continue a transient under a constant kernel (K, S, S) from p, lumped by the states'
    levels, until the distribution is within 1e-9 (L1) of the one a block before. In blocks
    of B steps: every functional needed is p_t u (for occ, flux and wsum), and
    p_(mB + tau) u = (p K^(mB)) (K^tau u), so the steps cost B products on the u side once and
    one product by K^B per block."""
    ind = (lev[None, :] == np.arange(n_lev)[:, None]).astype(float)  # (L, S)
    nxt = np.einsum("ksh,lh->kls", kernel, ind)  # P(level l next | state)
    shape = (kernel.shape[0], kernel.shape[1])
    u = np.concatenate(
        [
            np.broadcast_to(ind.T[None], (*shape, n_lev)),
            (ind[None, :, None, :] * nxt[:, None, :, :])
            .reshape(shape[0], -1, shape[1])
            .transpose(0, 2, 1),
            np.broadcast_to((ind * weights).T[None], (*shape, n_lev)),
        ],
        axis=2,
    )  # (K, S, L + L^2 + L)
    cols = [u]
    for _ in range(_BLOCK - 1):
        cols.append(kernel @ cols[-1])
    cols_a = np.stack(cols)  # (B, K, S, F)
    jump = np.linalg.matrix_power(kernel, _BLOCK)
    out = []
    cur = np.asarray(p, dtype=float)
    for _ in range((1 << 22) // _BLOCK):
        out.append((cur[None, :, None, :] @ cols_a)[:, :, 0, :])
        nxt_p = (cur[:, None, :] @ jump)[:, 0, :]
        done = np.abs(nxt_p - cur).sum() < 1e-9
        cur = nxt_p
        if done:
            break
    f = np.concatenate(out)  # (T, K, F)
    t, n_k = f.shape[0], f.shape[1]
    ll = n_lev * n_lev
    return Transient(
        np.concatenate([head.occ, f[:, :, :n_lev]]),
        np.concatenate([head.flux, f[:, :, n_lev : n_lev + ll].reshape(t, n_k, n_lev, n_lev)]),
        np.concatenate([head.wsum, f[:, :, n_lev + ll :]]),
    )


@dataclass(frozen=True, eq=False)
class GlobalZones:
    """Zones of K kinds under global communication: the chain on (j, w), j = 0..N_r robots
    whose entry has w > 1 (only they tell a forgetting), flattened j-major. Per step, first
    order: a sighting (s per robot) is heard with ``quiet`` (the robot alone in its jamming
    window): w -> (w + 99) / 2 and every robot has w > 1; jammed, only the sighter does. A
    crossing without detection by one of the j (f each) sets its w = 1 and, under ``broadcast``
    forgetting, is heard with ``quiet``: w -> (w + 1) / 2. ``first`` (T, K): the sweep's hazard
    of a robot's first sighting in steps 1..T (:mod:`.sweep`), the rate of the N_r - j robots
    that are no knowers while the database has nothing of the zone (w = 0), settled at its last
    value; None: s."""

    n_robots: int
    s: FloatArray  # (K,)
    f: FloatArray  # (K,)
    quiet: float
    tells: bool
    first: FloatArray | None = None

    @property
    def weights(self) -> FloatArray:
        return np.tile(GRID, self.n_robots + 1)

    @property
    def sub(self) -> int:
        """Sub-steps per step: one per robot. A sub-step is one robot's turn, a knower with
        probability j / N_r, at the per-step rates s and f (s + f <= 1 is a zone's crossing
        probability): the sightings of a step are then Binomial(N_r, s), as each robot's
        Bernoulli draws give them, and no first-order bound N_r (s + f) <= 1 is needed."""
        return max(1, self.n_robots)

    def kernel(self) -> FloatArray:
        """The chain's kernel (:attr:`_kernel`, built once: ``stationary`` and ``run`` both
        need it, and so does the dynamic model's phase before the move)."""
        return self._kernel

    @cached_property
    def _kernel(self) -> FloatArray:
        """The chain's kernel (K, S, S) over one step: a sub-step's kernel (:attr:`sub`, one
        robot's turn: the chain's first-order kernel at rates s / N_r and f / N_r), raised to
        the power N_r; the sweep's hazard at its settled value."""
        one = self._sub_kernel(None if self.first is None else self.first[-1])
        if self.sub == 1:
            return one
        return np.stack([np.linalg.matrix_power(m, self.sub) for m in one])

    @cached_property
    def _base(self) -> FloatArray:
        """The sub-step kernel (K, S, S) with every robot sighting at s."""
        n, g, sub = self.n_robots, len(GRID), self.sub
        up, down = _MAPS[S_STATE], _MAPS[F_STATE]
        eye = np.eye(g)
        out = np.zeros((len(self.s), (n + 1) * g, (n + 1) * g))
        for k, (s_step, f_step) in enumerate(zip(self.s, self.f, strict=True)):
            if s_step + f_step > 1.0:
                raise ConfigError("--variant", "simulated", "rates with s + f <= 1 a step")
            s, f = s_step / sub, f_step / sub
            for j in range(n + 1):
                rows = slice(j * g, (j + 1) * g)

                def add(
                    j2: int, block: FloatArray, prob: float, rows: slice = rows, k: int = k
                ) -> None:
                    out[k, rows, j2 * g : (j2 + 1) * g] += prob * block

                add(n, up, n * s * self.quiet)  # a sighting heard
                add(min(n, j + 1), eye, (n - j) * s * (1.0 - self.quiet))  # jammed, new knower
                add(j, eye, j * s * (1.0 - self.quiet))  # jammed, a knower again
                if j:
                    heard = self.quiet if self.tells else 0.0
                    add(j - 1, down, j * f * heard)
                    add(j - 1, eye, j * f * (1.0 - heard))
                add(j, eye, 1.0 - n * s - j * f)
        return out

    @cached_property
    def _first_rows(self) -> tuple[NDArray[np.int64], FloatArray]:
        """(rows, U): the states with w = 0 and j < N_r, and how their sub-step rows move per
        unit of the non-knowers' sighting rate (per step): U[j] = (N_r - j) / sub times a
        sighting heard (w -> 49.5, every robot a knower), or jammed (j + 1 knowers), less the
        mass that stayed."""
        n, g = self.n_robots, len(GRID)
        rows = np.arange(n) * g
        u = np.zeros((n, (n + 1) * g))
        for j in range(n):
            u[j, n * g : (n + 1) * g] += self.quiet * _MAPS[S_STATE][0]
            u[j, (j + 1) * g] += 1.0 - self.quiet
            u[j, j * g] -= 1.0
            u[j] *= (n - j) / self.sub
        return rows, u

    def _sub_kernel(self, s_first: FloatArray | None) -> FloatArray:
        """The sub-step kernel (K, S, S), the N_r - j robots that are no knowers sighting at
        ``s_first`` (K,) in the rows with w = 0 (None: at s)."""
        if s_first is None:
            return self._base
        rows, u = self._first_rows
        out = self._base.copy()
        for k in range(len(self.s)):
            out[k, rows] += (float(s_first[k]) - float(self.s[k])) * u
        return out

    def run(self, p0: FloatArray, known: NDArray[np.bool_] | NDArray[np.int64]) -> Transient:
        """From p0 (K, S): the sweep's steps one by one (their sub-step kernels differ from
        the one at s in the rows with w = 0 only, :attr:`_first_rows`; the one at s applied
        sparse), then :func:`_fixed_phase` under the settled kernel."""
        from scipy import sparse

        lev, n_lev = _levels(known)
        states = np.tile(lev, self.n_robots + 1)
        n_k = len(self.s)
        steps = 0 if self.first is None else len(self.first) - 1
        occ = np.zeros((steps, n_k, n_lev))
        flux = np.zeros((steps, n_k, n_lev, n_lev))
        wsum = np.zeros((steps, n_k, n_lev))
        ind = (states[None, :] == np.arange(n_lev)[:, None]).astype(float)  # (L, S)
        cur = np.asarray(p0, float)
        if steps:
            base = [sparse.csr_array(m) for m in self._base]
            rows, u = self._first_rows
        for t in range(steps):
            split = cur[:, None, :] * ind[None]  # (K, L, S): the mass in level a at t
            for k in range(n_k):
                d = float(self.first[t, k]) - float(self.s[k])  # type: ignore[index]
                for _ in range(self.sub):
                    split[k] = (base[k].T @ split[k].T).T + d * (split[k][:, rows] @ u)
            occ[t] = cur @ ind.T
            wsum[t] = (cur * self.weights) @ ind.T
            flux[t] = split @ ind.T
            cur = split.sum(axis=1)
        head = Transient(occ, flux, wsum)
        return _fixed_phase(self.kernel(), cur, states, n_lev, self.weights, head)

    def stationary(self) -> FloatArray:
        return stationary(self.kernel())


def _global_quiet(pr: Process, able_share: float, stale_beta: float = 0.0) -> float:
    """P(no other robot broadcasts in a robot's jamming window): each broadcasts in a step a
    sighting with 1 - (1 - P_s)^N_s, the forgetting of an occupied zone with beta_f =
    N_s f P(w > 1), a vacated zone's with ``stale_beta``; the windows collide with omega."""
    if pr.n_robots < 2:
        return 1.0
    _, f = pr.occupied_rates()
    beta_f = (
        pr.n_objects * float(np.mean(f)) * able_share
        if pr.global_forgetting == "broadcast"
        else 0.0
    )
    b = 1.0 - (1.0 - pr.p_s) ** pr.n_objects * (1.0 - beta_f) * (1.0 - stale_beta)
    return (1.0 - pr.omega * b) ** (pr.n_robots - 1)


def global_zones(
    pr: Process,
    s: FloatArray,
    f: FloatArray,
    stale_beta: float = 0.0,
    first: FloatArray | None = None,
) -> GlobalZones:
    """Occupied zones of each kind under global communication, the jamming share found as a
    fixed point in the robots' share with w > 1 (a few iterations, without the sweep, which
    acts before the zone is known); ``first`` the sweep's hazard (:attr:`GlobalZones.first`)."""
    tells = pr.global_forgetting == "broadcast"
    quiet = _global_quiet(pr, 1.0, stale_beta)
    for _ in range(3):
        zones = GlobalZones(pr.n_robots, s, f, quiet, tells)
        st = zones.stationary().reshape(len(s), pr.n_robots + 1, len(GRID)).sum(axis=2)
        able = float(np.mean(st @ np.arange(pr.n_robots + 1))) / pr.n_robots
        quiet = _global_quiet(pr, able, stale_beta)
    return GlobalZones(pr.n_robots, s, f, quiet, tells, first)


def static_chains(pr: Process) -> tuple[FloatArray, Any]:
    """(zone-kind shares, run(levels) -> Transient) of the occupied zones from nothing known,
    the robots sweeping from their start (:meth:`Process.first_hazard`)."""
    kinds, counts = pr.zone_kinds()
    n_k = kinds.shape[1]
    weights = counts / counts.sum()
    g = len(GRID)
    first = pr.first_hazard(kinds)
    if pr.comm == "local":
        zones = occupied_zones(pr, kinds[0], kinds[1], first)
        r0 = np.zeros((n_k, 2, N_ROBOT_STATES))
        r0[:, :, N_STATE] = 1.0
        p0 = np.zeros((n_k, g))
        p0[:, 0] = 1.0
        return weights, lambda levels: transient(zones, p0, r0, levels)
    gz = global_zones(pr, kinds[0], kinds[1], first=first)
    p0 = np.zeros((n_k, (pr.n_robots + 1) * g))
    p0[:, 0] = 1.0
    return weights, lambda levels: gz.run(p0, levels)


def simulated_learning_time(process: Process) -> LearningTime:
    """The learning time of the simulated process: the first step at which the database knows
    every object's zone, H read off the zones' weight levels (:mod:`.known_at_once`; local or
    global). With the position error by the time since the start (``Process.by_time``), its
    shares are averaged over the run until the mean learning time: the fixed point, iterated
    from the settled shares (docs/model.md, section 11)."""
    if process.by_time is None:
        return _learning_time(process)
    learned = _learning_time(process.over(math.inf))
    for _ in range(_FIXED_POINT_EVALUATIONS):
        before = learned.mean_s
        learned = _learning_time(process.over(before))
        if abs(learned.mean_s - before) <= _FIXED_POINT_TOLERANCE * learned.mean_s:
            return learned
    raise SwarmmapError(
        "the simulated variant: the learning time with event.position_error_by_time did not"
        f" settle in {_FIXED_POINT_EVALUATIONS} evaluations"
    )


_FIXED_POINT_EVALUATIONS = 30
_FIXED_POINT_TOLERANCE = 1e-4
"""E[T] with the position error by time: iterated until an evaluation moves it by less than
this, relative (the map is monotone in E[T] for a schedule that rises or falls)."""


def _learning_time(pr: Process) -> LearningTime:
    """:func:`simulated_learning_time` with constant shares."""
    n_s = pr.n_objects
    if n_s == 0:
        return LearningTime(pr.step_s, np.zeros(1), Tail("none"))
    # objects sit in uniformly drawn usable zones: the kinds weighted by their zones
    weights, run = static_chains(pr)
    tr = run(weight_levels(GRID))
    zone = zone_kernels(tr.occ, tr.flux, weights)
    surv, x, q = first_passage(zone, level_means(tr.occ, tr.wsum, weights), n_s)
    rho = float(max(abs(np.linalg.eigvals(q)), default=0.0))
    if rho >= 1.0:
        raise SwarmmapError("the simulated variant: the database never knows every object")
    extra = min(_GRID_TAIL, _steps_to(rho, float(surv[-1])))
    if extra:
        surv = np.concatenate([surv, _tail(x, q, extra)])
        x = x @ np.linalg.matrix_power(q, extra)
    eye = np.eye(len(x))
    fund = np.linalg.solve(eye - q, np.ones(len(x)))  # sum_t q^t 1
    t_end = len(surv) - 1
    m1 = float(x @ q @ fund)
    m2 = float((2 * t_end + 1) * m1 + 2.0 * x @ q @ np.linalg.solve(eye - q, fund))
    return LearningTime(pr.step_s, surv, Tail("sums", ratio=rho, a=m1, c=m2))


_GRID_TAIL = 1 << 18
"""Steps of the homogeneous tail written out on the grid; beyond, E[T] and E[T^2] are summed
exactly with the count chain's fundamental matrix and quantiles extrapolated at its ratio."""


def _steps_to(rho: float, last: float) -> int:
    """Steps until a survival ``last`` decaying at ``rho`` falls below 1e-12."""
    if last <= 1e-12 or rho <= 0.0:
        return 0
    return math.ceil(math.log(1e-12 / last) / math.log(rho))


def occupied_zones(
    pr: Process, s: FloatArray, f: FloatArray, first: FloatArray | None = None
) -> LocalZones:
    """Occupied zones of each kind (s[k], f[k]) under local communication; ``first`` the
    sweep's hazard of a robot's first sighting (:attr:`LocalZones.first`)."""
    # a sighting is one event however many robots heard it (rule 3 takes only a newer tau):
    # it reaches the database once, at the first meeting of any of its k_bar knowers, the
    # sighter or, with (k_bar - 1) / k_bar, one of the robots it told
    k_bar = 1.0 + (pr.n_robots - 1) * pr.hearing()
    pairs = list(zip(s, f, strict=True))
    settled = [None] * len(pairs) if first is None else list(first[-1])
    e0 = np.stack(
        [
            local_robot_chain(a, b, copy_positive=False, s_first=h)
            for (a, b), h in zip(pairs, settled, strict=True)
        ]
    )
    ep = np.stack([local_robot_chain(a, b, copy_positive=True) for a, b in pairs])
    meet = np.full((len(pairs), N_ROBOT_STATES), pr.p_db)
    meet[:, S_STATE] = -math.expm1(k_bar * math.log1p(-pr.p_db))
    n = pr.n_robots
    accept = np.ones_like(meet)
    for k, (a, b) in enumerate(pairs):
        # the other robots' events: a robot's own later event replaces its older one
        accept[k, S_STATE], accept[k, F_STATE] = acceptance(
            (n - 1) * a, (n - 1) * b, meet[k, S_STATE], pr.p_db
        )
    return LocalZones(n, e0, ep, meet, accept, relayed=1.0 - 1.0 / k_bar, first=first)


def acceptance(rate_s: float, rate_f: float, p_s_del: float, p_f_del: float) -> tuple[float, float]:
    """P(the database takes a sighting's / a forgetting's delivery): rule 3 takes a told entry
    only if its tau is newer, so an event is lost when a later event of the zone reached the
    database first. Events of the zone come at rate_s (sightings) and rate_f (crossings without
    detection) per step, and each is delivered after a geometric delay (per step p_s_del: the
    first of a sighting's knowers to meet the database; p_f_del = P_db). An event delivered
    after d steps survives the later events of the d - 1 steps in between with
    prod_{v=0}^{d-2} (1 - rate_s G_s(v) - rate_f G_f(v)), G(v) = P(delay <= v)."""
    d = np.arange(0, 1 << 12, dtype=float)
    g_s = -np.expm1((d + 1.0) * math.log1p(-p_s_del))
    g_f = -np.expm1((d + 1.0) * math.log1p(-p_f_del))
    hazard = np.clip(rate_s * g_s + rate_f * g_f, 0.0, 1.0 - 1e-12)
    # survive[d] = prod_{v <= d - 2} (1 - hazard[v]): a delay of d steps
    log_surv = np.concatenate([[0.0, 0.0], np.cumsum(np.log1p(-hazard))[:-2]])
    surv = np.exp(log_surv)
    pmf_s = p_s_del * np.exp(d * math.log1p(-p_s_del))
    pmf_f = p_f_del * np.exp(d * math.log1p(-p_f_del))
    return float(pmf_s @ surv), float(pmf_f @ surv)


# -- the dynamic runs (figures 5, 7, 8) -------------------------------------------------------


def _local_state_at(
    zones: LocalZones, p0: FloatArray, r0: FloatArray, steps: int
) -> tuple[FloatArray, FloatArray]:
    """(weights (K, G), robots (K, 2, X)) ``steps`` steps on from (p0, r0)."""
    p, robot = np.array(p0, dtype=float)[:, None, :], np.array(r0, dtype=float)
    for _ in range(steps):
        robot = zones.robots_step(robot)
        for _ in range(zones.sub):
            p = zones.apply(p, robot)
    return p[:, 0, :], robot


def _conditioned(p: FloatArray, mask: NDArray[np.bool_]) -> tuple[FloatArray, FloatArray]:
    """p restricted to ``mask`` and renormalised per kind (K, S), and the mass it had."""
    part = p * mask[None, :]
    mass = part.sum(axis=1)
    out = np.divide(part, mass[:, None], out=np.zeros_like(part), where=mass[:, None] > 0)
    return out, mass


def simulated_dynamic_model(pr: Process, arena: Arena, period_s: float):
    """The dynamic extension (:mod:`.dynamic`) with the simulated process's F, R and late
    deliveries, each from the weight chains (docs/model.md, section 11): an object arrives in
    a zone long vacated; after its stay of P the zone's weights, known or not, decay under the
    empty zone's rule 2 (R, and R_late for the mass the database did not know at the move).
    A position error by the time since the start takes its settled shares (the last bin's)."""
    from swarmmap.analytic.dynamic import DynamicModel, stale_quiet

    pr = pr.over(math.inf)  # runs of many periods: the settled position error
    zones = arena.zones
    n_free = float(zones.n_usable - pr.n_objects)
    dx = pr.step_s
    k_p = max(1, round(period_s / dx))
    k_grid = math.floor(period_s / dx + 1e-9) + 2
    s_z, f_z = pr.occupied_rates()
    e_z = pr.empty_rate()
    kinds, counts = np.unique(np.stack([s_z, f_z, e_z]), axis=1, return_counts=True)
    weights = counts / counts.sum()
    n_k = kinds.shape[1]
    probe = DynamicModel(dx, float(period_s), pr.n_objects, n_free, np.zeros(2), np.zeros(2))
    g = len(GRID)
    if pr.comm == "local":
        occ = occupied_zones(pr, kinds[0], kinds[1])
        emp = occupied_zones(pr, 0.0 * kinds[0], kinds[2])
        r_emp = emp.stationary_robots()
        p_emp = np.zeros((n_k, g))
        p_emp[:, 1] = 1.0  # a long-vacated zone: every robot's report of it was w = 1
        p_move, r_move = _local_state_at(occ, p_emp, r_emp, k_p)
        occ_p = stationary(occ.kernel(occ.stationary_robots()))

        def run_f(known):
            return transient(occ, p_emp, r_emp, known, max_steps=1 << 20)

        def run_r(p0, known):
            return transient(emp, p0, r_move, known)

        def mean_after(p0):
            return transient(emp, p0, r_move, GRID > SEEN).mean
    else:
        beta = 0.0
        if pr.n_robots > 1 and pr.global_forgetting == "broadcast":
            sq = stale_quiet(pr, pr.n_robots, pr.n_objects, period_s, pr.cross)  # type: ignore[arg-type]
            beta = max(0.0, 1.0 - sq ** (1.0 / (pr.n_robots - 1)) / (1.0 - pr.p_s) ** pr.n_objects)
        occ_g = global_zones(pr, kinds[0], kinds[1], beta)
        emp_g = GlobalZones(pr.n_robots, 0.0 * kinds[0], kinds[2], occ_g.quiet, occ_g.tells)
        n1 = pr.n_robots + 1
        p_emp = np.zeros((n_k, n1 * g))
        p_emp[:, 1] = 1.0  # w = 1, no robot with w > 1
        kernel = occ_g.kernel()
        p_move = p_emp[:, None, :]
        for _ in range(k_p):
            p_move = p_move @ kernel
        p_move = p_move[:, 0, :]
        occ_p = occ_g.stationary().reshape(n_k, n1, g).sum(axis=1)

        def run_f(known):
            return occ_g.run(p_emp, known)

        def run_r(p0, known):
            return emp_g.run(p0, known)

        def mean_after(p0):
            return emp_g.run(p0, GRID > SEEN).mean

    # the threshold: M = 99, m = 1, M_A over the occupied zones and the vacated ones (each
    # weighted by its time before an object moves in again)
    age = np.arange(1 << 16) * dx
    reocc = probe.theta(age)
    empty_mean = mean_after(p_move) @ weights
    empty_mean = np.concatenate(
        [empty_mean, np.full(max(0, len(age) - len(empty_mean)), empty_mean[-1])]
    )
    e_bar = float(np.sum(empty_mean[: len(age)] * reocc) / max(np.sum(reocc), 1e-300))
    occ_mix = weights @ occ_p
    mean_pos = (pr.n_objects * float(occ_mix @ GRID) + n_free * e_bar) / zones.n_usable
    theta = dynamic_threshold(mean_pos, expected_max(occ_mix, pr.n_objects))
    known = theta < GRID
    states = p_move.shape[1] // g
    known_s = np.tile(known, states)
    f_tr = run_f(known)
    f = _pad(f_tr.pk, k_grid) @ weights
    p_known, m_known = _conditioned(p_move, known_s)
    p_unknown, m_unknown = _conditioned(p_move, ~known_s)
    r_tr = run_r(p_known, known)
    late_tr = run_r(p_unknown, known)
    w_r = weights * m_known / max(float(weights @ m_known), 1e-300)
    w_l = weights * m_unknown / max(float(weights @ m_unknown), 1e-300)
    r = r_tr.pk @ w_r
    late = late_tr.pk @ w_l
    after = float(r[-1]) if r[-1] > 1e-9 else 0.0
    model = DynamicModel(dx, float(period_s), pr.n_objects, n_free, f, r, after)
    return dataclasses.replace(model, late_pi=np.clip(1.0 - f, 0.0, 1.0), late=np.append(late, 0.0))


def _pad(x: FloatArray, length: int) -> FloatArray:
    if len(x) >= length:
        return x[:length]
    return np.concatenate([x, np.repeat(x[-1:], length - len(x), axis=0)])
