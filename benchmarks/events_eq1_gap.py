"""The gap between the event backend's ideal mode and equation (1), local communication.

    .venv/bin/python benchmarks/events_eq1_gap.py [--runs 300]

For the settings of figure 4 (static, small arena 1..10 robots, big arena 1..15), the mean
learning time of ``--runs`` seeded ideal-mode runs (the model's assumptions: sightings at P_s,
no false forgetting, perfect learning) with its standard error, against the analytic backend's
equation (1) as printed and its ``consistent`` variant (a probability model of the process the
simulation runs). Printed as a Markdown table for docs/event-backend.md; nothing is asserted.
Also the default (non-ideal) event backend for comparison.
"""

from __future__ import annotations

import argparse

import numpy as np

from swarmmap.analytic import learning_time
from swarmmap.config import load_config
from swarmmap.events import simulate
from swarmmap.experiment import RunSpec, scenario_for, seed_sequence
from swarmmap.scenario import Streams

POINTS = {"small": [1, 2, 3, 5, 10], "big": [1, 3, 5, 10, 15]}


def simulated(arena, n, runs, ideal, config):
    spec = RunSpec("event", "local", arena, n, ideal=ideal, seed=2026)
    sc = scenario_for(spec, config)
    times = []
    for i in range(runs):
        rep = RunSpec("event", "local", arena, n, ideal=ideal, seed=2026, replica=i)
        out = simulate(sc, Streams.from_seed_sequence(seed_sequence(rep)))
        times.append(np.nan if out.capped else out.trace.learning_time_s)
    t = np.array(times)
    ok = t[~np.isnan(t)]
    return ok.mean(), ok.std(ddof=1) / np.sqrt(ok.size), int(np.isnan(t).sum()), sc


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--runs", type=int, default=300)
    ap.add_argument("--normal-runs", type=int, default=40)
    args = ap.parse_args()
    config = load_config()
    print(
        "| arena | N_r | ideal T [s] (± SE) | eq. (1) as printed [s] | gap | "
        "consistent [s] | gap | default event T [s] (± SE) |"
    )
    print("|---|---|---|---|---|---|---|---|")
    for arena, robots in POINTS.items():
        for n in robots:
            mean, se, capped, sc = simulated(arena, n, args.runs, True, config)
            printed = learning_time(sc.primitives, "local", n, sc.n_objects, "as_printed").mean_s
            consistent = learning_time(sc.primitives, "local", n, sc.n_objects, "consistent")
            m_n, se_n, capped_n, _ = simulated(arena, n, args.normal_runs, False, config)
            print(
                f"| {arena} | {n} | {mean:.1f} ± {se:.1f} | {printed:.1f} | "
                f"{(printed - mean) / mean:+.0%} | {consistent.mean_s:.1f} | "
                f"{(consistent.mean_s - mean) / mean:+.0%} | {m_n:.0f} ± {se_n:.0f}"
                + (f" ({capped_n} capped)" if capped_n else "")
                + " |"
            )
            assert capped == 0


if __name__ == "__main__":
    main()
