"""How a sensor robot's position error grows with the time since its run started.

A robot's odometry starts exact and drifts (reset at walls, and at the database in the round
arenas), so the two effects the calibration measures (sightings recorded in a wrong zone, spot
misses: docs/hierarchy.md) depend on the window they are measured over. For each duration this
script makes static sensor runs (as many as make ``--total`` seconds, at least 2; seed
``--seed``) and prints, pooled over them: the mean odometry error, the share of time in a wrong
zone, and the two shares with their counts.

    .venv/bin/python benchmarks/position_error.py --arena square --robots 4
        --durations 25 50 100 200 400 800
"""

from __future__ import annotations

import argparse

import numpy as np

from swarmmap.config import load_config
from swarmmap.run.experiment import RunSpec, run_batch
from swarmmap.studies import primitives
from swarmmap.studies.calibration import FIGURE_COMM


def _share(pooled: dict[str, list[float]], name: str) -> str:
    count, exposure = pooled.get(name, (0.0, 0.0))
    return f"{count / exposure:.3f} ({count:.0f}/{exposure:.0f})" if exposure else "-"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--arena", choices=sorted(FIGURE_COMM), default="square")
    ap.add_argument("--robots", type=int, default=4)
    ap.add_argument("--durations", type=float, nargs="+", default=[25, 100, 400])
    ap.add_argument("--total", type=float, default=3200.0)
    ap.add_argument("--seed", type=int, default=7)
    ap.add_argument("--jobs", type=int, default=2)
    a = ap.parse_args()
    cfg = load_config()
    comm = FIGURE_COMM[a.arena]
    print(
        "| run length [s] | runs | odometry error [mm] | time in a wrong zone "
        "| sightings in a wrong zone | spot misses |"
    )
    print("|---|---|---|---|---|---|")
    for d in a.durations:
        n_runs = max(2, round(a.total / d))
        specs = [
            RunSpec("sensor", comm, a.arena, a.robots, duration_s=d, seed=a.seed, replica=i)
            for i in range(n_runs)
        ]
        out = run_batch(specs, cfg, jobs=a.jobs)
        pooled: dict[str, list[float]] = {}
        for r in out:
            for name, (count, exposure) in primitives.primitive_counts(r).items():
                acc = pooled.setdefault(name, [0.0, 0.0])
                acc[0] += count
                acc[1] += exposure

        error = np.mean([r["extra"]["odometry"]["mean_error_m"] for r in out]) * 1000
        wrong = np.mean([r["extra"]["odometry"]["wrong_zone_fraction"] for r in out])
        print(
            f"| {d:g} | {n_runs} | {error:.1f} | {wrong:.3f} "
            f"| {_share(pooled, 'sighting_wrong_zone')} | {_share(pooled, 'spot_miss')} |",
            flush=True,
        )


if __name__ == "__main__":
    main()
