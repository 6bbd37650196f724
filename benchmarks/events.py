"""Cost of the event backend, as ratios measured within one run (docs/benchmarks.md).

    .venv/bin/python benchmarks/events.py                 # cost per event vs bare simpy
    .venv/bin/python benchmarks/events.py --profile       # and where the time goes
    .venv/bin/python benchmarks/events.py --figure5       # Figure 5 at the paper's durations
    .venv/bin/python benchmarks/events.py --global        # global communication too

1. A local-communication run, big arena, 15 robots (P = 140 s), against a bare simpy loop of
   as many geometric timeouts over as many processes, in the same process, alternated
   ``--repeat`` times (the median ratio is printed). "Events" are the simpy events the run
   processed; the run's model events (``n_events``, which counts the lazily drawn crossings
   too) give a second, lower, ratio.
2. ``--figure5``: Figure 5 at the paper's durations (3 runs of 5000 P for each of 15 periods;
   small arena P = 8..120 with 1, 3, 5 robots, big arena P = 28..420 with 5, 10, 15 robots).
   The cost of a run is its number of steps times a cost per step that depends on the arena,
   the robots and (through the relocations per step, N_s / P) the period: we measure it at the
   shortest and a middle period over a slice of the run, fit cost/step = a + b / P, and
   extrapolate every run; printed as core-seconds and as wall time on 2 cores.

Times are CPU times of this process (``time.process_time``), so that other work on the machine
disturbs them less; every figure is also given in units of a bare simpy event measured in the
same run.
"""

from __future__ import annotations

import argparse
import cProfile
import pstats
import statistics
import time

import numpy as np
import simpy

from swarmmap.config import load_config
from swarmmap.events import Simulation, clock
from swarmmap.run.experiment import RunSpec, scenario_for, seed_sequence
from swarmmap.run.scenario import Streams
from swarmmap.world.draws import Geometric


def make(arena, n_robots, period_s, duration_s, seed=1, comm="local", overrides=()):
    spec = RunSpec(
        "event", comm, arena, n_robots, period_s=period_s, duration_s=duration_s, seed=seed
    )
    sc = scenario_for(spec, load_config(overrides=list(overrides)))
    return Simulation(sc, Streams.from_seed_sequence(seed_sequence(spec)))


def warm_up():
    """Compile (or load from numba's cache) the kernels before anything is timed."""
    t0 = time.perf_counter()
    for comm in ("local", "global"):
        make("square", 2, 20.0, 200.0, comm=comm).run()
    return time.perf_counter() - t0


def processed(sim: Simulation) -> int:
    """simpy events processed (:func:`swarmmap.events.clock.processed`)."""
    return clock.processed(sim.env)


def timed_run(arena, n_robots, period_s, duration_s, seed=1, overrides=()):
    sim = make(arena, n_robots, period_s, duration_s, seed, overrides=overrides)
    t0 = time.process_time()
    out = sim.run()
    dt = time.process_time() - t0
    return dt, processed(sim), out, sim


def bare_simpy(probabilities, n_events, seed=2):
    """As many processes as the run had, each a loop of geometric timeouts, until n_events."""
    env = simpy.Environment()
    rng = np.random.default_rng(seed)
    count = [0]

    def process(draw):
        while True:
            yield env.timeout(draw())
            count[0] += 1

    for p in probabilities:
        env.process(process(Geometric(rng, p)))
    t0 = time.process_time()
    while count[0] < n_events:
        env.step()
    return time.process_time() - t0, count[0]


def chains(sim: Simulation) -> list[float]:
    """The probabilities of the run's independent timeout chains (its 'processes')."""
    sc = sim.scenario
    pr, n = sc.primitives, sim.n_robots
    out = [pr.p_s] * (n * sim.n_objects)
    if sim.local:
        out += [pr.p_r] * (n * (n - 1) // 2) + [pr.p_db] * n
    if sim.plain:  # every robot's crossings of every zone
        out += [float(p) for p in sim.rates.cross] * n
    return out


def per_event(args):
    print(f"numba kernels compiled or loaded from the cache in {warm_up():.1f} s (not timed)")
    ratios, rows = [], []
    for _ in range(args.repeat):
        dt, events, out, sim = timed_run("big", 15, args.period, args.duration)
        bare_dt, bare_events = bare_simpy(chains(sim), events)
        per, bare = dt / events, bare_dt / bare_events
        ratios.append(per / bare)
        rows.append((per, bare, events, sum(out.events.values()), out.extra["steps"], dt))
    per, bare, events, n_events, steps, dt = rows[len(rows) // 2]
    print(
        f"local, big arena, 15 robots, P = {args.period:g} s, {args.duration:.0f} s ({steps} steps)"
    )
    print(f"  processes (timeout chains): {len(chains(sim))}; simpy events {events}")
    print(f"  event run: {per * 1e6:.2f} us per simpy event; bare simpy: {bare * 1e6:.2f} us")
    print(
        f"  ratio run / bare simpy, per simpy event: median {statistics.median(ratios):.2f}"
        f" (runs: {', '.join(f'{r:.2f}' for r in ratios)})"
    )
    print(
        f"  per model event (n_events = {n_events}, lazily drawn crossings included): "
        f"{dt / n_events * 1e6:.2f} us, ratio {dt / n_events / bare:.2f}"
    )
    print(f"  per step: {dt / steps * 1e6:.1f} us = {dt / steps / bare:.1f} bare simpy events")
    plain(args, dt)
    walk(args, dt)
    if args.profile:
        sim = make("big", 15, args.period, args.duration)
        prof = cProfile.Profile(time.process_time)
        prof.runcall(sim.run)
        stats = pstats.Stats(prof)
        total = stats.total_tt
        print("  profile (cProfile, cumulative share of the run):")
        for name in ("_on_meeting", "_on_database", "_on_relocation", "_on_radio", "_on_sighting"):
            cum = sum(v[3] for k, v in stats.stats.items() if k[2] == name)
            print(f"    {name:15s} {cum / total:5.1%}")
        stats.sort_stats("tottime").print_stats(12)


def plain(args, lazy_dt):
    """The same run with every crossing a scheduled simpy event (``event.plain``)."""
    ratios, dts = [], []
    for _ in range(args.repeat):
        dt, events, _, sim = timed_run(
            "big", 15, args.period, args.duration, overrides=["event.plain=true"]
        )
        bare_dt, bare_events = bare_simpy(chains(sim), min(events, 400000))
        ratios.append(dt / events / (bare_dt / bare_events))
        dts.append(dt)
    print(
        f"  event.plain=true (every crossing scheduled): {events} simpy events, ratio per simpy"
        f" event {statistics.median(ratios):.2f} (runs: {', '.join(f'{r:.2f}' for r in ratios)});"
        f" run time {statistics.median(dts):.2f} s, {statistics.median(dts) / lazy_dt:.1f}x the"
        " lazy run's"
    )


def walk(args, lazy_dt):
    """The same run with the exploration walk (``event.exploration: walk``, every move a
    scheduled simpy event; docs/event-backend.md)."""
    dts, per = [], []
    for _ in range(args.repeat):
        dt, events, out, _ = timed_run(
            "big", 15, args.period, args.duration, overrides=["event.exploration=walk"]
        )
        dts.append(dt)
        per.append(dt / out.extra["steps"])
    print(
        f"  event.exploration=walk (every move scheduled): {events} simpy events; run time"
        f" {statistics.median(dts):.2f} s, {statistics.median(dts) / lazy_dt:.1f}x the lazy"
        f" run's; {statistics.median(per) * 1e6:.1f} us per step"
    )


def global_comm(args):
    """Cost per simpy event under global communication (broadcast forgetting), against the
    same bare loop: figures 6-8's square arena and the round arenas."""
    print(f"global communication, {args.duration:.0f} s (not a goal of the event backend):")
    for arena, n, period in (("square", 4, 100.0), ("small", 10, 100.0), ("big", 15, 140.0)):
        sim = make(arena, n, period, args.duration, comm="global")
        t0 = time.process_time()
        sim.run()
        dt = time.process_time() - t0
        events = processed(sim)
        bare_dt, bare_events = bare_simpy(chains(sim), min(events, 300000))
        ratio = dt / events / (bare_dt / bare_events)
        print(
            f"  {arena:6s} {n:2d} robots, P = {period:.0f} s: {events} simpy events,"
            f" {dt / events * 1e6:.2f} us each, ratio {ratio:.2f} to bare simpy"
        )


FIG5 = {
    "small": ([1, 3, 5], [8.0 * k for k in range(1, 16)]),
    "big": ([5, 10, 15], [28.0 * k for k in range(1, 16)]),
}


def figure5(args):
    """Measure cost per step at two periods over a slice, extrapolate the full Figure 5."""
    total, total_bare = 0.0, 0.0
    print(f"Figure 5 at the paper's durations, measured over {args.slice:.0f} steps per point")
    for arena, (robots, periods) in FIG5.items():
        step_s = make(arena, 1, periods[0], 10.0).step_s
        for n in robots:
            cost, bare = {}, []
            for p in (periods[0], periods[7]):
                dur = min(5000 * p, args.slice * step_s)
                dt, events, out, sim = timed_run(arena, n, p, dur)
                cost[p] = dt / out.extra["steps"]
                bare_dt, bare_n = bare_simpy(chains(sim), min(events, 200000))
                bare.append(bare_dt / bare_n)
            (p0, c0), (p1, c1) = cost.items()
            b = (c0 - c1) / (1 / p0 - 1 / p1)
            a = c0 - b / p0
            core_s = sum(3 * (5000 * p / step_s) * (a + b / p) for p in periods)
            unit = statistics.mean(bare)
            total += core_s
            total_bare += core_s / unit
            print(
                f"  {arena:5s} {n:2d} robots: {c0 * 1e6:6.1f} us/step at P = {p0:.0f}, "
                f"{c1 * 1e6:6.1f} at P = {p1:.0f} ({c0 / unit:5.1f} and {c1 / unit:5.1f} bare "
                f"simpy events) -> {core_s:6.0f} core-s for 45 runs"
            )
    print(
        f"  total {total:.0f} core-s = {total / 60:.1f} min on 1 core, {total / 120:.1f} min on"
        f" 2 cores (270 independent runs split evenly); = {total_bare / 1e6:.0f}e6 bare simpy"
        " events, i.e. at 1 us per bare simpy event"
        f" {total_bare * 1e-6 / 120:.1f} min on 2 cores"
    )


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--duration", type=float, default=20000.0, help="simulated seconds")
    ap.add_argument("--period", type=float, default=140.0, help="P of the cost-per-event run [s]")
    ap.add_argument("--repeat", type=int, default=3, help="alternations of run and bare loop")
    ap.add_argument("--profile", action="store_true", help="print a cProfile of one run")
    ap.add_argument("--figure5", action="store_true", help="extrapolate Figure 5's cost")
    ap.add_argument("--slice", type=float, default=40000, help="steps measured per point")
    ap.add_argument("--global", dest="global_", action="store_true", help="global comm too")
    args = ap.parse_args()
    per_event(args)
    if args.global_:
        global_comm(args)
    if args.figure5:
        figure5(args)


if __name__ == "__main__":
    main()
