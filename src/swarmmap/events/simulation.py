"""One run of the event backend: robots, memories and radio on a simpy clock.

Time is discrete, in model steps of ``step_s`` seconds (section 3.1). Every event is a simpy
timeout at ``k + phase``, step k plus a fixed fraction that orders the kinds of events within
a step, so that everything falling in one step is resolved together and in a fixed order:

=====  ===========  ==============================================================
phase  kind         what happens in step k
=====  ===========  ==============================================================
0/8    relocation   objects move (their times, in seconds, fall in step k)
1/8    sighting     a robot passes over a patch: rule 1, and it broadcasts (z, 99, k)
2/8    crossing     a crossing without detection: rule 2
3/8    radio        the step's broadcasts are heard, or lost to interference
4/8    meeting      two robots exchange one entry each (local communication)
5/8    database     a robot and the database exchange matrices (local communication)
=====  ===========  ==============================================================

Waiting times are geometric (numpy ``Generator.geometric``), one chain of timeouts per
independent process: per robot and object (sightings), per pair of robots, per robot
(database). Crossings without detection are mostly not scheduled at all: their only effect is
rule 2, which matters only when someone reads the entry, so they are drawn lazily when it is
read (docs/event-backend.md explains why the distribution of every output is unchanged).
``event.plain`` schedules every crossing instead: the slow reference the tests compare with.
``event.exploration: walk`` replaces the per-zone crossing clocks with each robot's walk on the
zone graph (:mod:`swarmmap.events.walk`), every move scheduled; sightings then come from the
moves, as in the plain scheme, and (``event.start_visit``) from each robot's start zone.

``event.forgetting`` chooses where rule 2 fires (section 2.3, "crosses a location given by
theta, rho"): ``zone``, on every crossing without detection of a zone with w > 0 (an occupied
zone included, when the crossing missed its patch); ``spot``, only when the robot passes over
the patch-sized spot at the centre of an empty zone with w > 0, at the zone's sighting rate.
The lazy scheme is exact in both (the lazily drawn process is then the spot passes).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterator

import numpy as np
from simpy.core import StopSimulation

from swarmmap.events import kernels
from swarmmap.events.clock import Clock, Timer, at, stop_after_current
from swarmmap.events.walk import Walk
from swarmmap.events.zones import event_options, zone_rates
from swarmmap.run.scenario import Scenario, Streams
from swarmmap.run.trace import DatabaseTrace, Outcome
from swarmmap.world.draws import NEVER, Geometric, Uniform, inverse_rate
from swarmmap.world.environment import Objects
from swarmmap.world.memory import STALE, ArrayMemory, PerfectMemory
from swarmmap.world.position_error import EDGES_S, Tally, check_alone, share_at

__all__ = [
    "CROSSING",
    "DATABASE",
    "EVENT_TYPES",
    "MEETING",
    "RADIO",
    "RELOCATION",
    "SIGHTING",
    "Simulation",
    "accounted",
]

RELOCATION, SIGHTING, CROSSING, RADIO, MEETING, DATABASE = 0.0, 0.125, 0.25, 0.375, 0.5, 0.625
_END = 0.0625
"""Phase at which a run of K steps stops: after step K + 1's relocations, before anything else."""
_PROGRESS = 0.875
"""Phase of the progress callback (``Scenario.progress``): after every event of its step."""

EVENT_TYPES = (
    "crossing",
    "sighting",
    "forgetting",
    "robot_meeting",
    "db_meeting",
    "broadcast",
    "broadcast_lost",
    "hearing",
    "relocation",
)
"""The event counts of a run (docs/event-backend.md defines each)."""


def _count(slot: int, doc: str) -> property:
    """A read-only event count kept by the kernels in ``Simulation._counts[slot]``."""
    return property(lambda self: int(self._counts[slot]), doc=doc)


def accounted(step: int, phase: float) -> int:
    """The last step whose crossings have happened at ``step + phase``."""
    return step if phase >= CROSSING else step - 1


class Simulation:
    """The state and event handlers of one run; :meth:`run` simulates it.

    The handlers (:meth:`sight`, :meth:`meet`, :meth:`visit_database`, :meth:`relocate`,
    :meth:`resolve_radio`, :meth:`settle`) take the step they happen in, so that tests can
    call them on constructed memories.

    Attributes
    ----------
    workers, database
        The memories (:class:`~swarmmap.world.memory.ArrayMemory`), times in steps.
    objects
        The objects and their relocation clock.
    trace
        The database's (correct, incorrect) counts at their change points [s].
    """

    def __init__(self, scenario: Scenario, streams: Streams) -> None:
        opts = event_options(scenario.options)
        arena = scenario.arena
        weights = (opts["ring_weights"] or {}).get(arena.name)
        self.scenario = scenario
        self.rates = rates = zone_rates(scenario, weights)
        self.plain = bool(opts["plain"])
        self.ideal = bool(scenario.ideal)
        walk = opts["exploration"] == "walk"  # (zone_rates refused what the mode cannot run)
        # Every crossing scheduled: the plain scheme, or the walk's moves.
        self.explicit = self.plain or walk
        self.spot = opts["forgetting"] == "spot"
        # A robot's position error (docs/hierarchy.md): its zone's crossings decide both.
        self.wrong_zone = float(opts["wrong_zone"])
        self.spot_miss = float(opts["spot_miss"])
        # ... or both by the time since the start (world.position_error), and their counts
        self._by_time = check_alone(opts)
        self.position_error = Tally(EDGES_S if self._by_time is None else self._by_time["edges_s"])
        self.start_visit = walk and bool(opts["start_visit"])
        self.local = scenario.comm == "local"
        self.forget_broadcast = not self.local and opts["global_forgetting"] == "broadcast"
        prim = scenario.primitives
        self.step_s = prim.step_s
        self.n_robots = n = scenario.n_robots
        self.n_zones = nz = arena.zones.n_zones
        self.objects = Objects(arena, scenario.n_objects, scenario.period_s, streams.environment)
        self.n_objects = self.objects.n_objects
        self.obj_at = [-1] * nz
        for i, z in enumerate(self.objects.zones):
            self.obj_at[z] = i
        # The state the compiled kernels share with this class (views, not copies): see
        # swarmmap.events.kernels for the layout.
        self._mode = (
            (kernels.SPOT if self.spot else 0)
            | (kernels.IDEAL if self.ideal else 0)
            | (kernels.LOCAL if self.local else 0)
            | (kernels.TRACK if self.forget_broadcast and not self.explicit else 0)
        )
        self._wt = np.zeros((2, n, nz))
        self._w, self._tau = self._wt  # every worker's w and tau, one row per robot
        self._db = np.zeros((3, nz))  # the database's w, tau and known zones
        memory = PerfectMemory if self.ideal else ArrayMemory
        self.database = memory(nz)
        self.database.w, self.database.tau = self._db[0], self._db[1]
        self.workers = [memory(nz) for _ in range(n)]
        for r, mem in enumerate(self.workers):
            mem.w, mem.tau = self._w[r], self._tau[r]
        # Lazy crossings without detection: robot r's crossings of zone z up to step
        # base[r, z] have been applied; base = NEVER for a zone whose crossings are scheduled.
        # Per zone and kind (free, occupied), the kernels tally the crossings drawn lazily.
        self._base = np.zeros((n, nz), dtype=np.int64)
        self._zf = np.zeros((kernels.ZF_ROWS, nz))
        self._occupied = self._zf[kernels.ZF_OCCUPIED]
        self._occupied[self.objects.zones] = 1.0
        # Local communication: every worker's zones with w > 0 (a meeting tells one of them)
        # and those learned since its last database meeting; the database's (row n).
        self._lists = np.zeros((2, n + 1, nz + 1), dtype=np.int64)
        self._counts = np.zeros(kernels.N_COUNTS, dtype=np.int64)
        # The step's broadcasts: each robot sees at most every object, and (global
        # communication) forgets at most every zone, in one step.
        self._pending = np.zeros((n * (self.n_objects + nz) + 1, 4))
        self._scratch = np.zeros((kernels.S_ROWS, n), dtype=np.int64)  # the radio's work space
        self._scratch[kernels.S_PINNED] = -1
        self._inv_c = inverse_rate(prim.p_c)
        # Jamming windows per step (events.radio): 1, the whole step, unless a shorter
        # event.jamming_window_s cuts it.
        window = opts["jamming_window_s"]
        self.slots = 1.0 if window is None else max(1.0, prim.step_s / float(window))
        self._draws = np.zeros((2, max(4096, 8 * (max(n, nz) + 4))))
        self._counts[kernels.C_EXP] = self._counts[kernels.C_UNIFORM] = self._draws.shape[1]
        self.trace = DatabaseTrace(self.n_objects)
        self.env = Clock()
        self.stop_when_learned = scenario.duration_s is None
        self.steps = 0

        self._streams = streams
        self.walk = (
            Walk(arena.zones, n, float(opts["crossings_per_step"]), opts["walk_follow"],
                 opts["walk_back"], streams.motion)
            if walk
            else None
        )  # fmt: skip
        self._refill()
        self._geometric: dict[tuple[str, float], Geometric] = {}
        # Waiting times of the fixed-rate processes (a source per stream and probability).
        self._sight_src = [self._geo("sensing", p) for p in rates.sight.tolist()]
        self._ideal_sight = self._geo("sensing", prim.p_s)
        self._meet_gap = self._geo("motion", prim.p_r)
        self._visit_gap = self._geo("motion", prim.p_db)
        self._u_sense = Uniform(streams.sensing)
        self._ring = rates.ring.tolist()
        self._neighbours = arena.zones.neighbour_lists()
        self._see = rates.see.tolist()
        self._sight_p = rates.sight.tolist()

        self._lazy_p = [0.0] * nz
        for z in range(nz):
            self._set_lazy_rate(z)
        self._tick_last = [0] * (n * nz)  # scheduled spot passes: the last step accounted
        # Explicitly scheduled crossings (global communication, broadcast forgetting).
        self._active = np.zeros(n * nz, dtype=np.bool_)
        self._toggled = np.zeros(n * nz, dtype=np.int64)  # entries the global radio changed
        self._cgen = [0] * (n * nz)
        self._sgen = [0] * (n * self.n_objects)
        self._relocations: Iterator[tuple[float, int]] = iter(())
        self._stopping = False
        self._stop_step = 0

        self.n_cross_ring = [0] * rates.n_rings
        #: Scheduled crossings of occupied zones that saw the object, and all of them (normal
        #: mode): P(see | crossing) as the sensor backend counts it.
        self.see_counts = [0, 0]
        #: Visits of occupied zones without a sighting that forgot the zone, and all of them
        #: (spot forgetting, every crossing scheduled): event.spot_miss as the sensor counts it.
        self.spot_miss_counts = [0, 0]
        self.n_sighting = 0
        self.n_wrong_zone = 0  # sightings recorded in a neighbour zone (event.wrong_zone)
        self.n_meeting = 0
        self.n_db = 0
        self.n_relocation = 0

    # ------------------------------------------------------------------ helpers

    def _geo(self, stream: str, p: float) -> Geometric:
        key = (stream, p)
        src = self._geometric.get(key)
        if src is None:
            src = self._geometric[key] = Geometric(getattr(self._streams, stream), p)
        return src

    def _set_lazy_rate(self, z: int) -> None:
        if self._occupied[z]:
            p = float(self.rates.miss[z])
        else:  # spot: the lazily drawn process of a free zone is its spot passes
            p = float(self.rates.sight[z] if self.spot else self.rates.cross[z])
        self._lazy_p[z] = p
        self._zf[kernels.ZF_INV, z] = inverse_rate(p)

    def _refill(self, need: int = 0) -> None:
        """Top up the kernels' draws: the unused ones first, new ones after (exponentials from
        the motion stream, uniforms from the radio stream). ``need``: a kernel asked for that
        many; the buffers grow to twice that if they must."""
        size = max(self._draws.shape[1], 2 * need)
        fresh = np.empty((2, size))
        for row, slot, draw in (
            (0, kernels.C_EXP, self._streams.motion.standard_exponential),
            (1, kernels.C_UNIFORM, self._streams.radio.random),
        ):
            left = self._draws[row, int(self._counts[slot]) :]
            fresh[row, : left.size] = left
            fresh[row, left.size :] = draw(size - left.size)
            self._counts[slot] = 0
        self._draws = fresh

    def _timer(self, t: float, callback, value) -> None:  # type: ignore[no-untyped-def]
        at(self.env, t, value, callback)

    n_forgetting = _count(kernels.C_FORGETTING, "Rule 2 turning a weight above 1 into 1.")
    n_broadcast = _count(kernels.C_BROADCAST, "Messages broadcast.")
    n_lost = _count(kernels.C_LOST, "(listener, message) pairs lost to interference.")
    n_hearing = _count(kernels.C_HEARING, "(listener, message) pairs heard.")
    n_sending = _count(kernels.C_SENDING, "(step, broadcasting robot) pairs.")
    n_jammed = _count(kernels.C_JAMMED, "(step, broadcasting robot) pairs jammed, global radio.")
    n_in_range = _count(kernels.C_IN_RANGE, "(broadcaster, robot within range) pairs.")

    def known_zones(self, r: int, kind: int = kernels.L_KNOWN) -> list[int]:
        """Worker r's zones with w > 0 (local communication), or (``kind=L_LEARNED``) those it
        learned since its last database meeting."""
        row = self._lists[kind, r]
        return row[: row[-1]].tolist()

    def set_known_zones(self, r: int, zones: list[int], kind: int = kernels.L_KNOWN) -> None:
        """Set one of worker r's lists (tests build memories by hand)."""
        row = self._lists[kind, r]
        row[: len(zones)] = zones
        row[-1] = len(zones)

    @property
    def db_known(self) -> list[int]:
        """The database's zones with w > 0 (local communication)."""
        return self.known_zones(self.n_robots)

    @db_known.setter
    def db_known(self, zones: list[int]) -> None:
        self.set_known_zones(self.n_robots, zones)

    # ------------------------------------------------------------ lazy crossings

    def settle(self, r: int, z: int, acc: int) -> None:
        """Apply robot r's crossings of zone z without detection up to step ``acc``
        (:func:`swarmmap.events.kernels._settle`: the law, and why it is exact)."""
        if kernels.settle(
            self._wt, self._base, self._zf, self._draws, self._counts, r, z, acc, self._mode
        ):
            self._refill()

    def settle_all(self, r: int, acc: int) -> None:
        """:meth:`settle` for every zone of robot r."""
        if kernels.settle_row(
            self._wt, self._base, self._zf, self._draws, self._counts, r, acc, self._mode
        ):
            self._refill()

    def settle_zone(self, z: int, acc: int) -> None:
        """:meth:`settle` for every robot's entry of zone z."""
        if kernels.settle_column(
            self._wt, self._base, self._zf, self._draws, self._counts, z, acc, self._mode
        ):
            self._refill()

    def _spot_gap(self, idx: int, z: int, last: int) -> None:
        """Scheduled spot passes: account robot-steps ``_tick_last + 1 .. last`` of zone z,
        which held none (normal mode: crossings with the miss rate; ideal: the zone's rate)."""
        gap = last - self._tick_last[idx]
        self._tick_last[idx] = last
        kind = 1 if self._occupied[z] or not self.ideal else 0  # (normal: miss-rate trials)
        self._zf[kernels.ZF_TRIALS + kind, z] += gap

    def _update_active(self, r: int, z: int, step: int, phase: float) -> None:
        """Global communication with broadcast forgetting: schedule the crossings of a zone
        whose forgetting would be broadcast (w > 1, and not an occupied zone in the ideal
        mode), and draw the others lazily."""
        idx = r * self.n_zones + z
        occupied = self.obj_at[z] >= 0
        never = occupied if self.spot else self.ideal and occupied  # rule 2 cannot fire
        want = self.workers[r].w[z] > STALE and not never
        if want == self._active[idx]:
            return
        acc = accounted(step, phase)
        if want:
            self.settle(r, z, acc)
            self._active[idx] = True
            self._base[r, z] = NEVER
            self._tick_last[idx] = acc
            self._schedule_crossing(r, z, acc + 1)
        else:
            if self.spot:
                self._spot_gap(idx, z, acc)
            self._active[idx] = False
            self._cgen[idx] += 1
            self._base[r, z] = acc

    def _schedule_crossing(self, r: int, z: int, first_step: int) -> None:
        idx = r * self.n_zones + z
        g = self._geo("motion", self._lazy_p[z])()
        self._timer(first_step + g - 1 + CROSSING, self._on_crossing, (r, z, self._cgen[idx]))

    # ------------------------------------------------------------------ handlers

    def sight(self, r: int, z: int, step: int, crossing: bool = False) -> None:
        """Robot r passes over the patch in zone z: rule 1, and a broadcast (z, 99, step).
        ``crossing``: it is the step's lazily drawn crossing of z (:func:`kernels.sight`)."""
        mode = self._mode | kernels.CROSSING if crossing else self._mode
        out = kernels.sight(
            self._wt, self._base, self._zf, self._lists, self._draws, self._counts,
            self._pending, r, z, step, mode,
        )  # fmt: skip
        if out:
            self._after(out, step)
        self.n_sighting += 1
        if self.forget_broadcast and not self.explicit:
            self._update_active(r, z, step, SIGHTING)

    def _broadcast(self, r: int, z: int, w: float, tau: float, step: int) -> None:
        """Robot r broadcasts (z, w, tau) in ``step``; heard at the step's radio phase."""
        self._after(kernels.queue(self._pending, self._counts, r, z, w, tau), step)

    def _after(self, out: int, step: int) -> None:
        """Act on a kernel's return bits: refill the draws; schedule the step's radio."""
        if out & kernels.LOW:
            self._refill()
        if out & kernels.FIRST:
            self._timer(step + RADIO, self._on_radio, step)

    def pending_broadcasts(self) -> dict[int, list[tuple[int, float, float]]]:
        """The step's broadcasts so far: robot -> [(zone, w, tau), ...], in order."""
        out: dict[int, list[tuple[int, float, float]]] = {}
        for r, z, w, tau in self._pending[: self._counts[kernels.C_PENDING]].tolist():
            out.setdefault(int(r), []).append((int(z), w, tau))
        return out

    def resolve_radio(self, step: int) -> None:
        """Deliver the step's broadcasts, or lose them to interference (:mod:`.radio`)."""
        if self.local:
            out = kernels.NEED
            while out & kernels.NEED:
                out = kernels.radio_local(
                    self._wt, self._base, self._zf, self._lists, self._draws, self._counts,
                    self._pending, self._scratch, step, self._inv_c, self.slots, self._mode,
                )  # fmt: skip
                if out & kernels.NEED:
                    self._refill(int(self._counts[kernels.C_NEED]))
            if out & kernels.LOW:
                self._refill()
            return
        out = kernels.radio_global(
            self._wt, self._base, self._zf, self._lists, self._db, self._draws, self._counts,
            self._pending, self._scratch, self._active, self._toggled, step, self.slots,
            self._mode,
        )  # fmt: skip
        if out & kernels.LOW:
            self._refill()
        nz = self.n_zones
        for idx in self._toggled[: self._counts[kernels.C_TOGGLED]].tolist():
            self._update_active(idx // nz, idx % nz, step, RADIO)
        if out & kernels.CHANGED:
            self._record(step, step * self.step_s)

    def meet(self, i: int, j: int, step: int) -> None:
        """Robots i and j meet: each tells the other one entry chosen among its w > 0 ones
        (:func:`swarmmap.events.kernels.meet`)."""
        self.n_meeting += 1
        if kernels.meet(
            self._wt, self._base, self._zf, self._lists, self._draws, self._counts,
            i, j, step, self._mode,
        ):  # fmt: skip
            self._refill()

    def miss(self, r: int, z: int, step: int) -> bool:
        """A scheduled crossing without detection of a zone with w > 1 (global communication,
        broadcast forgetting): rule 2, and a broadcast (z, 1, step). Returns whether the zone's
        crossings stay scheduled."""
        mem = self.workers[r]
        if self.spot:  # a spot pass of a free zone (occupied ones are never scheduled)
            idx = r * self.n_zones + z
            self._spot_gap(idx, z, step - (0 if self.ideal else 1))
            self._tick_last[idx] = step
            if not self.ideal:  # (ideal: a spot pass is not a zone crossing)
                self.n_cross_ring[self._ring[z]] += 1
        elif not self.ideal and self.obj_at[z] >= 0 and mem.tau[z] == step:
            # r saw the zone's object this step (phase 1/8, the only way tau == step before
            # phase 3/8): a step holds one crossing of a zone, and that one was the sighting.
            return True
        else:
            self.n_cross_ring[self._ring[z]] += 1
        self._counts[kernels.C_FORGETTING] += 1
        mem.forget(z, float(step))
        self._broadcast(r, z, STALE, float(step), step)
        self._update_active(r, z, step, CROSSING)
        return bool(self._active[r * self.n_zones + z])

    def cross(self, r: int, z: int, step: int) -> None:
        """Robot r crosses zone z (``event.plain``, every crossing scheduled): over an object it
        sees it with probability S_s/S_zone (rule 1), else rule 2; in the ideal mode a crossing
        never sees, and never forgets an occupied zone."""
        self.n_cross_ring[self._ring[z]] += 1
        occupied = self.obj_at[z] >= 0
        seen = self.n_sighting
        if occupied and not self.ideal:
            self.see_counts[1] += 1
        if self.spot:
            # Ideal: crossings neither see nor forget (spot passes have their own clocks).
            if not self.ideal and self._u_sense() < self._see[z]:  # over the spot
                if occupied:
                    self._sight_estimated(r, z, step)
                else:
                    self._forget_plain(r, z, step)
            elif occupied and not self.ideal and self._spot_miss(step):
                self._forget_plain(r, z, step)  # the estimate over the spot, the robot not
        elif occupied and not self.ideal and self._u_sense() < self._see[z]:
            self._sight_estimated(r, z, step)
        elif not (occupied and self.ideal):
            self._forget_plain(r, z, step)
        self.see_counts[0] += self.n_sighting - seen

    def _spot_miss(self, step: int) -> bool:
        """An unseen visit of an occupied zone in ``step`` (spot forgetting): counted, and
        whether it forgets the zone, drawn with ``event.spot_miss`` or its bin's share."""
        self.spot_miss_counts[1] += 1
        miss = self._share("spot_miss", step)
        forgets = bool(miss) and self._u_sense() < miss
        self.position_error.add("spot_miss", self._mid_s(step), forgets, 1)
        self.spot_miss_counts[0] += forgets
        return forgets

    def _mid_s(self, step: int) -> float:
        """The middle of ``step`` [s], the time its position error is drawn at."""
        return (step - 0.5) * self.step_s

    def _share(self, effect: str, step: int) -> float:
        """``event.wrong_zone`` or ``event.spot_miss``, or with ``event.position_error_by_time``
        the share of the bin the step's middle falls in."""
        if self._by_time is None:
            return self.wrong_zone if effect == "wrong_zone" else self.spot_miss
        return share_at(self._by_time, effect, self._mid_s(step))

    def _sight_estimated(self, r: int, z: int, step: int) -> None:
        """Robot r sees the object of zone z and records it (rule 1, section 2.3) where it
        believes it is: with probability ``event.wrong_zone`` in a neighbour of z, drawn
        uniformly, as a robot whose odometry (section 2.1) has drifted across a border."""
        wrong = self._share("wrong_zone", step)
        wrong = bool(wrong) and self._u_sense() < wrong
        self.position_error.add("wrong_zone", self._mid_s(step), wrong, 1)
        if wrong:
            nb = self._neighbours[z]
            z = nb[min(len(nb) - 1, int(self._u_sense() * len(nb)))]
            self.n_wrong_zone += 1
        self.sight(r, z, step)

    def _forget_plain(self, r: int, z: int, step: int) -> None:
        """Rule 2 for robot r's entry of zone z, if w > 0 (``event.plain``)."""
        mem = self.workers[r]
        w = mem.w[z]
        if w > 0.0:
            if w != STALE:
                self._counts[kernels.C_FORGETTING] += 1
            mem.forget(z, float(step))
            if self.forget_broadcast and w > STALE:
                self._broadcast(r, z, STALE, float(step), step)

    def spot_pass(self, r: int, z: int, step: int) -> None:
        """Robot r passes over the spot of zone z (``event.plain``, ideal mode, spot
        forgetting; its own clock at rate P_s): rule 2 if the zone is empty."""
        if self.obj_at[z] < 0:
            self._forget_plain(r, z, step)

    def visit_database(self, r: int, step: int) -> None:
        """Robot r meets the database: it merges r's matrices with rule 3 entry by entry, and
        r leaves with a copy of the database's (section 2.3;
        :func:`swarmmap.events.kernels.visit`)."""
        self.n_db += 1
        out = kernels.visit(
            self._wt, self._base, self._zf, self._lists, self._db, self._draws, self._counts,
            r, step, self._mode,
        )  # fmt: skip
        if out & kernels.LOW:
            self._refill()
        if out & kernels.CHANGED:
            self._record(step, step * self.step_s)

    def relocate(self, i: int, t_s: float, step: int) -> None:
        """Object i moves at ``t_s`` seconds, in step ``step`` (phase 0)."""
        old, new = self.objects.relocate(i)
        self.n_relocation += 1
        if old == new:
            return
        acc = step - 1
        lazy = not self.explicit
        if lazy:
            self.settle_zone(old, acc)
            self.settle_zone(new, acc)
        self.obj_at[old], self.obj_at[new] = -1, i
        self._occupied[old], self._occupied[new] = 0.0, 1.0
        self._set_lazy_rate(old)
        self._set_lazy_rate(new)
        if lazy and self.forget_broadcast:
            for r in range(self.n_robots):
                for z in (old, new):
                    idx = r * self.n_zones + z
                    if self._active[idx]:  # the rate changed: redraw (memoryless)
                        self._cgen[idx] += 1
                        self._schedule_crossing(r, z, step)
                    self._update_active(r, z, step, RELOCATION)
        if lazy and not self.ideal and self._sight_p[new] != self._sight_p[old]:
            # The sighting rate is the new zone's (with ring weights; under uniform coverage
            # it is P_s everywhere, and the clock runs on: memoryless).
            src = self._sight_src[new]
            for r in range(self.n_robots):
                idx = r * self.n_objects + i
                self._sgen[idx] += 1
                self._timer(step + src() - 1 + SIGHTING, self._on_sighting, (r, i, self._sgen[idx]))
        t_rec = min(max(t_s, (step - 1) * self.step_s), step * self.step_s)
        self._score(step, t_rec)

    def _score(self, step: int, t_s: float) -> None:
        """Record the database's (correct, incorrect) at ``t_s``."""
        kernels.score(self._db, self._zf, self._counts)
        self._record(step, t_s)

    def _record(self, step: int, t_s: float) -> None:
        """Note the database's score (in ``_counts``) at ``t_s``; stop a static run when it
        has learned."""
        correct = int(self._counts[kernels.C_CORRECT])
        self.trace.record(t_s, correct, int(self._counts[kernels.C_KNOWN]) - correct)
        if self.stop_when_learned and self.trace.learned and not self._stopping:
            # Stop once the current event is done, before any other of this step.
            self._stopping = True
            self._stop_step = step
            stop_after_current(self.env)

    # ------------------------------------------------------------------ callbacks

    def _on_sighting(self, ev: Timer) -> None:
        r, i, gen = ev.payload
        if gen != self._sgen[r * self.n_objects + i]:
            return
        step = int(ev.due)
        z = self.objects.zones[i]
        lazy = not (self.plain or self.ideal)
        if lazy:  # the step's crossing of z is this sighting
            self.n_cross_ring[self._ring[z]] += 1
        self.sight(r, z, step, crossing=lazy)
        src = self._ideal_sight if self.ideal else self._sight_src[z]
        Timer(self.env, src(), ev.payload, self._on_sighting)

    def _on_crossing(self, ev: Timer) -> None:
        r, z, gen = ev.payload
        if gen != self._cgen[r * self.n_zones + z]:
            return
        if self.miss(r, z, int(ev.due)):
            g = self._geo("motion", self._lazy_p[z])()
            Timer(self.env, g, ev.payload, self._on_crossing)

    def _on_crossing_plain(self, ev: Timer) -> None:
        r, z = ev.payload
        self.cross(r, z, int(ev.due))
        g = self._geo("motion", float(self.rates.cross[z]))()
        Timer(self.env, g, ev.payload, self._on_crossing_plain)

    def _on_move(self, ev: Timer) -> None:
        r = ev.payload
        walk = self.walk
        assert walk is not None
        step = int(ev.due)
        self.cross(r, walk.move(r), step)
        self._timer(walk.next_move(r) + SIGHTING, self._on_move, r)

    def _on_start_visit(self, ev: Timer) -> None:
        """The walk's start zone is a visit (``event.start_visit``): over an object, robot r
        sees it with the chance an entry does, in the first step, and records it in the right
        zone (its odometry starts exact). Every robot starts at one instant, so the robots
        that see at their start broadcast in one jamming window, step 1's first: with a
        window shorter than the step, two of them jam each other as the sensor robots' first
        control cycle does."""
        r, z = ev.payload
        if self.obj_at[z] < 0 or self.ideal:
            return
        self.see_counts[1] += 1
        if self._u_sense() < self._see[z]:
            self.see_counts[0] += 1
            self.position_error.add("wrong_zone", self._mid_s(1), 0, 1)  # as the sensor counts it
            # every robot's start is one instant, the step's first jamming window
            self._scratch[kernels.S_PINNED, r] = 0
            self.sight(r, z, 1)
        elif self.spot:  # an unseen visit, counted and drawn as cross() does (nothing known yet)
            self._spot_miss(1)

    def _on_spot_plain(self, ev: Timer) -> None:
        r, z = ev.payload
        self.spot_pass(r, z, int(ev.due))
        g = self._sight_src[z]()
        Timer(self.env, g, ev.payload, self._on_spot_plain)

    def _on_radio(self, ev: Timer) -> None:
        self.resolve_radio(ev.payload)
        self._scratch[kernels.S_PINNED] = -1  # the start's window is step 1's only

    def _on_meeting(self, ev: Timer) -> None:
        i, j = ev.payload
        self.meet(i, j, int(ev.due))
        Timer(self.env, self._meet_gap(), ev.payload, self._on_meeting)

    def _on_database(self, ev: Timer) -> None:
        self.visit_database(ev.payload, int(ev.due))
        Timer(self.env, self._visit_gap(), ev.payload, self._on_database)

    def _on_relocation(self, ev: Timer) -> None:
        t_s, i, step = ev.payload
        self.relocate(i, t_s, step)
        self._next_relocation()

    def _next_relocation(self) -> None:
        nxt = next(self._relocations, None)
        if nxt is None:
            return
        t_s, i = nxt
        step = max(1, math.ceil(t_s / self.step_s - 1e-9))
        self._timer(step + RELOCATION, self._on_relocation, (t_s, i, step))

    # ---------------------------------------------------------------------- run

    def start(self) -> None:
        """Schedule the first event of every process (called by :meth:`run`)."""
        n, nz = self.n_robots, self.n_zones
        if self.plain:
            self._base.fill(NEVER)
            for r in range(n):
                for z in range(nz):
                    g = self._geo("motion", float(self.rates.cross[z]))()
                    self._timer(g + SIGHTING, self._on_crossing_plain, (r, z))
            if self.spot and self.ideal:
                for r in range(n):
                    for z in range(nz):
                        g = self._sight_src[z]()
                        self._timer(g + CROSSING, self._on_spot_plain, (r, z))
        if self.walk is not None:
            self._base.fill(NEVER)
            if self.start_visit:
                for r, z in enumerate(self.walk.zone):
                    self._timer(1 + SIGHTING, self._on_start_visit, (r, z))
            for r in range(n):
                self._timer(self.walk.next_move(r) + SIGHTING, self._on_move, r)
        if self.ideal or not self.explicit:
            for r in range(n):
                for i, z in enumerate(self.objects.zones):
                    src = self._ideal_sight if self.ideal else self._sight_src[z]
                    self._timer(src() + SIGHTING, self._on_sighting, (r, i, 0))
        if self.local:
            for i in range(n):
                for j in range(i + 1, n):
                    self._timer(self._meet_gap() + MEETING, self._on_meeting, (i, j))
            for r in range(n):
                self._timer(self._visit_gap() + DATABASE, self._on_database, r)
        self._relocations = self.objects.relocation_times(self.scenario.end_s)
        self._next_relocation()
        if self.scenario.progress is not None:
            self._last = math.floor(self.scenario.end_s / self.step_s + 1e-9)
            self._every = max(1, self._last // 1000)
            self._timer(self._every + _PROGRESS, self._on_progress, self._every)

    def _on_progress(self, ev: Timer) -> None:
        # No draw and no state: a run's outcome is the same with or without a progress bar.
        step = ev.payload
        self.scenario.progress(step * self.step_s)  # type: ignore[misc]
        if step + self._every <= self._last:
            self._timer(step + self._every + _PROGRESS, self._on_progress, step + self._every)

    def _finish_counts(self) -> list[int]:
        """Crossings per ring: scheduled ones, plus the lazily drawn ones (section: settle)."""
        if not self.explicit:
            for r in range(self.n_robots):
                self.settle_all(r, self.steps)
            if self.spot:
                nz = self.n_zones
                for idx in np.flatnonzero(self._active).tolist():
                    self._spot_gap(idx, idx % nz, self.steps)
        rates = self.rates
        p_kind = (rates.ring_value(rates.cross), rates.ring_value(rates.miss))
        rng = self._streams.motion
        out = list(self.n_cross_ring)
        for kind in (0, 1):
            ones = np.bincount(rates.ring, self._zf[kernels.ZF_ONES + kind], rates.n_rings)
            trials = np.bincount(rates.ring, self._zf[kernels.ZF_TRIALS + kind], rates.n_rings)
            for j in range(rates.n_rings):
                n = int(trials[j])
                extra = int(rng.binomial(n, p_kind[kind][j])) if n else 0
                out[j] += int(ones[j]) + extra
        return out

    def _forgetting_counts(self) -> dict[str, list[float]] | None:
        """Rule 2's triggers over the usable zones, as the sensor backend measures them
        (:mod:`swarmmap.sensor.measure`): crossings without detection of a free zone, per robot
        step and free zone, and of an occupied one, per robot step and object; as (count,
        exposure in steps). The lazily drawn crossings never realised are counted at their
        expectation (trials times the rate). Only where every such crossing is drawn lazily,
        by kind: a static run, normal mode, zone forgetting, and no crossing scheduled (global
        broadcast forgetting schedules those of the zones with w > 1)."""
        if (
            self.explicit
            or self.ideal
            or self.spot
            or self.scenario.period_s is not None
            or self.forget_broadcast
        ):
            return None
        usable = np.asarray(self.scenario.arena.zones.usable, dtype=bool)
        p = (self.rates.cross, self.rates.miss)
        zf = self._zf
        count = [
            float(np.sum((zf[kernels.ZF_ONES + k] + zf[kernels.ZF_TRIALS + k] * p[k])[usable]))
            for k in (0, 1)
        ]
        robot_steps = float(self.n_robots * self.steps)
        n_free = int(usable.sum()) - self.n_objects
        return {
            "free": [count[0], robot_steps * n_free],
            "occupied": [count[1], robot_steps * self.n_objects],
        }

    def run(self, observe: Callable[[], None] | None = None) -> Outcome:
        """Simulate until the duration, or (static, no duration) until learned or the cap.

        ``observe``, if given, is called after every simpy event (tests check invariants).
        """
        sc = self.scenario
        if self.stop_when_learned and self.trace.learned:  # no objects: known from the start
            return self._outcome(0.0, False)
        self.start()
        last = math.floor(sc.end_s / self.step_s + 1e-9)
        if observe is None:
            self.env.run(until=last + 1 + _END)
        else:
            env = self.env
            try:
                while env.peek() < last + 1 + _END:
                    env.step()
                    observe()
            except StopSimulation:
                pass
        self.steps = self._stop_step if self._stopping else last
        if sc.duration_s is not None:
            return self._outcome(sc.duration_s, False)
        if self.trace.learned:
            return self._outcome(float(self.trace.learning_time_s or 0.0), False)
        return self._outcome(sc.cap_s, True)

    def _outcome(self, duration_s: float, capped: bool) -> Outcome:
        per_ring = self._finish_counts()
        forgetting = self._forgetting_counts()
        n, k, n_obj = self.n_robots, self.steps, self.n_objects
        events = {
            "crossing": sum(per_ring),
            "sighting": self.n_sighting,
            "forgetting": self.n_forgetting,
            "robot_meeting": self.n_meeting,
            "db_meeting": self.n_db,
            "broadcast": self.n_broadcast,
            "broadcast_lost": self.n_lost,
            "hearing": self.n_hearing,
            "relocation": self.n_relocation,
        }
        rates: dict[str, float] = {}
        robot_steps = n * k
        if robot_steps:
            if n_obj:
                rates["p_s"] = self.n_sighting / (robot_steps * n_obj)
            if self.local:
                rates["p_db"] = self.n_db / robot_steps
                if n > 1:
                    rates["p_r"] = self.n_meeting / (k * n * (n - 1) / 2)
                    if self.n_sending:
                        rates["p_c"] = self.n_in_range / (self.n_sending * (n - 1))
        zones_per_ring = self.rates.zones_per_ring.tolist()
        extra: dict[str, object] = {
            "steps": k,
            "step_s": self.step_s,
            "forgetting_counts": forgetting,
            "jamming": {
                "senders": self.n_sending,
                "jammed": self.n_jammed,
                "window_s": self.step_s / self.slots,
            },
            "crossings_per_ring": per_ring,
            "walk_counts": None if self.walk is None else self.walk.shares,
            "revisit_counts": None if self.walk is None else self.walk.revisits,
            "sweep_counts": None if self.walk is None else self.walk.sweep_counts(k),
            "sightings": {
                "right_zone": self.n_sighting - self.n_wrong_zone,
                "wrong_zone": self.n_wrong_zone,
                "false_ground": 0,
            },
            "see_counts": self.see_counts if self.explicit and not self.ideal else None,
            "spot_miss_counts": self.spot_miss_counts
            if self.explicit and self.spot and not self.ideal
            else None,
            "position_error_by_time": self.position_error.as_extra(self.spot)
            if self.explicit and not self.ideal
            else None,
            "crossing_rate_per_ring": [
                c / (robot_steps * m) if robot_steps else 0.0
                for c, m in zip(per_ring, zones_per_ring, strict=True)
            ],
        }
        return Outcome(self.trace, duration_s, capped, events, rates, extra)
