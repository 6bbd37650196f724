"""The sensor backend's run loop: physics, kernel, memories and radio, cycle after cycle.

One control cycle of ``sensor.control_dt_s`` (0.05 s, figure 5): the physics advances in fixed
substeps with the wheel commands of the previous cycle, objects due to relocate move
(:class:`swarmmap.world.environment.Objects`, the same stream and code as the event backend), the
kernel senses and decides for every worker at once, and the few events it reports update the
memories (:class:`swarmmap.world.memory.Memory`, unchanged) through the radio. The database's counts
are recorded whenever its memory changes or an object moves.

Determinism: one thread, fixed substeps, every draw from the run's streams (``motion``: wheel
slip, start poses, exploration angles; ``sensing``: IR, compass, positioning and ground noise;
``radio``: the entry told on a meeting; ``environment``: objects), drawn in fixed-size blocks.
"""

from __future__ import annotations

import time
from collections import Counter
from collections.abc import Callable

import numpy as np
from numpy.typing import NDArray

from swarmmap.run.scenario import Scenario, Streams
from swarmmap.run.trace import DatabaseTrace, Outcome
from swarmmap.sensor import kernel
from swarmmap.sensor.measure import PositionErrorBins, measurements, zone_rings
from swarmmap.sensor.params import SensorParams, pack, params_for
from swarmmap.sensor.radio import Broadcast, Radio
from swarmmap.sensor.sensors import compass
from swarmmap.sensor.world import World, random_poses
from swarmmap.world.environment import Objects
from swarmmap.world.memory import SEEN, STALE, Memory
from swarmmap.world.sweep import SWEEP_COLUMNS

__all__ = ["Observer", "Simulation", "simulate", "warm_up"]

Observer = Callable[["Simulation", float, NDArray[np.int64]], None]
"""Called after every cycle with the simulation, the time [s] and that cycle's events."""

_BLOCK_DRAWS = 1 << 15  # noise drawn per block: cycles per block = this / n, at most 512


class Simulation:
    """One sensor run, advanced cycle by cycle (tests and ``swarmmap view`` drive it directly).

    Parameters
    ----------
    scenario, streams
        The run's world and random streams (:mod:`swarmmap.run.scenario`).
    poses
        Start poses (x, y, heading) of the workers, shape (n, 3); default: drawn from the
        ``motion`` stream, uniform over the free floor.
    observer
        Called after every cycle (see :data:`Observer`).

    Attributes
    ----------
    workers, database
        The memories of the workers and of the database robot.
    objects
        The objects and their relocation clock.
    trace
        The database's (correct, incorrect) counts along the run.
    """

    def __init__(
        self,
        scenario: Scenario,
        streams: Streams,
        poses: NDArray[np.float64] | None = None,
        observer: Observer | None = None,
    ) -> None:
        self.scenario = scenario
        self.streams = streams
        self.params: SensorParams = params_for(scenario)
        p = self.params
        arena = scenario.arena
        n = scenario.n_robots
        self.n = n
        self.database_present = arena.shape == "round" or scenario.comm == "local"
        # Objects first: the environment stream then places them as the event backend does.
        self.objects = Objects(arena, scenario.n_objects, scenario.period_s, streams.environment)
        if poses is None:
            poses = random_poses(arena, n, p.robot_radius_m, self.database_present, streams.motion)
        poses = np.asarray(poses, dtype=float).reshape(n, 3)
        self.world = World(arena, p, poses, self.database_present)
        self.pf, self.pi = pack(p, scenario, self.database_present)
        n_zones = arena.zones.n_zones
        n_obj = self.objects.n_objects
        s = kernel.new_state(n, n_zones, n_obj)
        self.fs, self.ist, self.pair, self.dbc, self.onp, self.cnt, self.entered = (
            s["fs"],
            s["ist"],
            s["pair"],
            s["dbc"],
            s["onp"],
            s["cnt"],
            s["entered"],
        )
        self.fs[:, kernel.FS_EX] = poses[:, 0]
        self.fs[:, kernel.FS_EY] = poses[:, 1]
        for i in range(n):
            self.fs[i, kernel.FS_PSI] = compass(poses[i, 2], 0.0, self.pf)
        self.angles = np.array([*p.ir_angles, p.wall_ir_angle])
        self.wl = np.array(p.avoidance_left)
        self.wr = np.array(p.avoidance_right)
        self.zcent = np.array(arena.zones.centres_m, dtype=float)
        self.znb = arena.zones.neighbours()
        self.zring, self.ring_area = zone_rings(arena)
        self.patch_xy = np.zeros((max(n_obj, 1), 2))
        self.patch_zone = np.full(max(n_obj, 1), -1, dtype=np.int64)
        # Usable zones without an object, and how long each was free (zone-seconds): the
        # exposure of the free-zone forgetting rate (rule 2 of a zone a robot leaves).
        self._usable = np.array(arena.zones.usable, dtype=bool)
        self.free_usable = self._usable.copy()
        self.free_exits = 0
        self.occupied_exits = 0
        self._free_zone_s = 0.0
        self._free_since = 0.0
        for o, z in enumerate(self.objects.zones):
            self._place(o, z)
        n_ir = self.angles.shape[0]
        self.scratch = np.zeros((n, n_ir + n + 3))
        self.iscratch = np.zeros((n, n_ir + n), dtype=np.int64)
        self.stats = np.zeros(kernel.N_STATS)
        n_rings = int(self.zring.max()) + 1
        self.ring_occ = np.zeros(n_rings)
        self.ring_cross = np.zeros(n_rings)
        self.sweep = np.zeros((n_rings, SWEEP_COLUMNS))
        self.events_buf = np.zeros((n * (n - 1) // 2 + 3 * n + 1, 3), dtype=np.int64)
        self._block = max(1, min(512, _BLOCK_DRAWS // max(n, 1)))
        self._b = self._block  # forces a draw on the first cycle
        # tau before the first cycle (t = 0): what a robot sees at its start is told on
        self.workers = [Memory(n_zones, never=-1.0) for _ in range(n)]
        self.database = Memory(n_zones, never=-1.0)
        self.trace = DatabaseTrace(scenario.n_objects)
        # First time every object has been known in its current zone at least once (not
        # necessarily all at the same time): the model's event "all N_s locations have been
        # transmitted" (section 3.1), beside the trace's simultaneous learning time.
        self._known_once = [False] * n_obj
        self.all_known_once_s: float | None = 0.0 if n_obj == 0 else None
        self.events: Counter[str] = Counter()
        self.radio = Radio(scenario.comm, p.radio_range_m, streams.radio, self.events)
        self._relocations = self.objects.relocation_times(scenario.end_s)
        self._next = next(self._relocations, None)
        self.observer = observer
        self._by_time = PositionErrorBins(p.forgetting == "spot")
        self.cycles = 0
        self.t = 0.0
        self._sense(0.0)

    # ---- the loop ----

    def _place(self, o: int, zone: int) -> None:
        old = int(self.patch_zone[o])
        if old >= 0:
            self.free_usable[old] = bool(self._usable[old])
        self.patch_xy[o] = self.scenario.arena.zones.centres_m[zone]
        self.patch_zone[o] = zone
        self.free_usable[zone] = False

    def _free_until(self, t: float) -> None:
        """Add the free usable zones' time up to ``t`` to their exposure."""
        self._free_zone_s += float(np.count_nonzero(self.free_usable)) * (t - self._free_since)
        self._free_since = t

    def _draw(self) -> None:
        n, b = self.n, self._block
        self._ns_gauss = self.streams.sensing.standard_normal((b, n, kernel.NS_GAUSS))
        self._ns_unif = self.streams.sensing.random((b, n, kernel.NS_UNIF))
        self._nm_gauss = self.streams.motion.standard_normal((b, n, kernel.NM_GAUSS))
        self._nm_unif = self.streams.motion.random((b, n, kernel.NM_UNIF))
        self._b = 0

    def _sense(self, t: float) -> None:
        if self._b >= self._block:
            self._draw()
        b = self._b
        self._b += 1
        n_ev = kernel.cycle(
            self.world.body_in,
            self.world.body_out,
            self.fs,
            self.ist,
            self.pair,
            self.dbc,
            self.onp,
            self.cnt,
            self.patch_xy,
            self.patch_zone,
            self.objects.n_objects,
            self._ns_gauss[b],
            self._ns_unif[b],
            self._nm_gauss[b],
            self._nm_unif[b],
            self.pf,
            self.pi,
            self.angles,
            self.wl,
            self.wr,
            self.zcent,
            self.znb,
            self.zring,
            self.scratch,
            self.iscratch,
            self.stats,
            self.ring_occ,
            self.ring_cross,
            self.entered,
            self.sweep,
            float(self.cycles),
            self.events_buf,
        )
        if n_ev:
            self._handle(self.events_buf[:n_ev], t)
        if self.observer is not None:
            self.observer(self, t, self.events_buf[:n_ev])

    def _handle(self, events: NDArray[np.int64], t: float) -> None:
        """Apply one cycle's events: own memories first, then broadcasts, then meetings."""
        workers = self.workers
        counts = self.events
        global_comm = self.scenario.comm == "global"
        forget_broadcast = global_comm and self.params.global_forgetting == "broadcast"
        messages: list[Broadcast] = []
        meetings: list[tuple[int, int]] = []
        db_meetings: list[int] = []
        for kind, a, b in events.tolist():
            if kind == kernel.EV_SIGHT:
                workers[a].see(b, t)
                counts["sighting"] += 1
                messages.append(Broadcast(a, b, SEEN, t))
            elif kind == kernel.EV_EXIT:
                before = workers[a].w[b]
                if self.free_usable[b]:
                    self.free_exits += 1
                elif self._usable[b]:  # an occupied zone left without detecting its object
                    self.occupied_exits += 1
                workers[a].forget(b, t)
                if before > 0.0 and before != STALE:  # the entry turned stale (event backend)
                    counts["forgetting"] += 1
                if forget_broadcast and before > STALE:
                    messages.append(Broadcast(a, b, STALE, t))
            elif kind == kernel.EV_PAIR:
                meetings.append((a, b))
            else:
                db_meetings.append(a)
        changed = False
        if messages:
            changed = self.radio.broadcast(messages, self.positions(), workers, self.database)
        for i, j in meetings:
            self.radio.meet(i, j, workers)
        for i in db_meetings:
            changed = self.radio.meet_database(i, workers, self.database) or changed
        if changed:
            self._record(t)

    def _record(self, t: float) -> None:
        zones = self.objects.zones
        correct, incorrect = self.database.score(zones)
        self.trace.record(t, correct, incorrect)
        if self.all_known_once_s is None and correct:
            known = self.database.known()
            for o, z in enumerate(zones):
                if z in known:
                    self._known_once[o] = True
            if all(self._known_once):
                self.all_known_once_s = t

    def step(self) -> None:
        """Advance one control cycle."""
        self.world.step()
        self.cycles += 1
        t = self.cycles * self.params.control_dt_s
        self.t = t
        while self._next is not None and self._next[0] <= t:
            t_move, o = self._next
            self._free_until(t_move)
            _, new = self.objects.relocate(o)
            self._place(o, new)
            self._known_once[o] = False
            self.events["relocation"] += 1
            self._record(t_move)
            self._next = next(self._relocations, None)
        self._by_time.tick(t, self.stats, self.occupied_exits)
        self._sense(t)

    def run(self) -> Outcome:
        """Run to the scenario's end (or, static without duration, until learned or capped)."""
        sc = self.scenario
        dt = self.params.control_dt_s
        n_cycles = int(sc.end_s / dt + 1e-9)
        until_learned = sc.duration_s is None
        progress, every = sc.progress, max(1, n_cycles // 1000)
        while self.cycles < n_cycles:
            if until_learned and self.trace.learned:
                break
            self.step()
            if progress is not None and self.cycles % every == 0:
                progress(self.t)  # a progress bar: no draw, no state
        if until_learned and self.trace.learned:
            duration = float(self.trace.learning_time_s or 0.0)
            capped = False
        else:
            duration = float(sc.end_s)
            capped = until_learned
        return self.outcome(duration, capped)

    def outcome(self, duration_s: float, capped: bool) -> Outcome:
        """The run's Outcome: the trace, the event counts and the measured rates."""
        sc = self.scenario
        self._free_until(self.t)
        rates, extra, counted = measurements(
            self.stats,
            self.ring_occ,
            self.ring_cross,
            self.ring_area,
            np.bincount(self.zring),
            n_robots=self.n,
            n_objects=self.objects.n_objects,
            step_s=sc.primitives.step_s,
            dt_s=self.params.control_dt_s,
            simulated_s=self.t,
            database=self.database_present,
            comm=sc.comm,
            broadcast_in_range=self.radio.in_range,
            broadcast_exposed=self.radio.exposed,
            senders=self.radio.senders,
            jammed=self.radio.jammed,
            free_exits=self.free_exits,
            occupied_exits=self.occupied_exits,
            free_zones=self._free_zone_s / self.t if self.t > 0 else 0.0,
            spot=self.params.forgetting == "spot",
            sweep=(self.sweep, self.entered, self.zring),
        )
        events = dict(self.events)
        events.update({k: v for k, v in counted.items() if v})
        extra["all_known_once_s"] = self.all_known_once_s
        extra["position_error_by_time"] = self._by_time.as_extra(self.stats, self.occupied_exits)
        extra["database_present"] = self.database_present
        extra["positioning"] = self.params.positioning
        return Outcome(
            trace=self.trace,
            duration_s=duration_s,
            capped=capped,
            events=events,
            rates=rates,
            extra=extra,
        )

    # ---- views of the state (tests, view) ----

    def positions(self) -> NDArray[np.float64]:
        """True worker centres (n, 2) [m]."""
        return np.ascontiguousarray(self.world.body_in[0 : 2 * self.n : 2, 1:3])

    def headings(self) -> NDArray[np.float64]:
        """True worker headings (n,) [rad]."""
        return np.array(self.world.body_in[0 : 2 * self.n : 2, 0])

    def estimates(self) -> NDArray[np.float64]:
        """Estimated worker positions (n, 2) [m]."""
        return np.array(self.fs[:, kernel.FS_EX : kernel.FS_EY + 1])

    def ir(self) -> NDArray[np.float64]:
        """The last cycle's IR readings (n, 9)."""
        return np.array(self.scratch[:, : self.angles.shape[0]])

    def ir_hits(self) -> NDArray[np.int64]:
        """What each ray hit in the last cycle (n, 9): worker index or HIT_*."""
        return np.array(self.iscratch[:, : self.angles.shape[0]])


def simulate(scenario: Scenario, streams: Streams) -> Outcome:
    """Simulate one run with the sensor backend (the run contract of
    :mod:`swarmmap.run.experiment`)."""
    return Simulation(scenario, streams).run()


def warm_up() -> float:
    """Compile (or load from numba's cache) the kernel on a tiny run; returns the seconds spent.

    The first call in a process pays numba's compilation, once; later calls are cheap. The
    tiny run (2 robots, small arena, 0.2 s, default config) is built here, not from a run spec:
    the run contract dispatches to this backend and sits above it.
    """
    from swarmmap.config import validate
    from swarmmap.world.geometry import arena_from_config, constants_from_config, primitives

    start = time.perf_counter()
    config = validate({})
    arena = arena_from_config("small", config)
    constants = constants_from_config(config)
    scenario = Scenario(
        comm="local",
        arena=arena,
        constants=constants,
        primitives=primitives(arena, constants),
        n_robots=2,
        n_objects=arena.n_objects,
        period_s=None,
        duration_s=0.2,
        cap_s=0.2,
        sample_dt_s=config["run"]["sample_dt_s"],
        ideal=False,
        options=config["sensor"],
    )
    Simulation(scenario, Streams.from_seed_sequence(np.random.SeedSequence(0))).run()
    return time.perf_counter() - start
