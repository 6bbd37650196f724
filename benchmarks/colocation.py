"""Do a team's robots spread out? How often two robots are in the same zone.

Sensor robots avoid one another by IR (section 2.3's obstacle avoidance); the exploration walk's
robots are independent. If avoidance spread a team out, two sensor robots would share a zone
less often than two independent robots with the same occupancy of the zones. This script
counts, after every control cycle of static sensor runs (and after every move of the walk at
the same crossings per step), the share of robot pairs in the same true zone, and divides it
by sum_z pi_z^2, the share expected of independent robots with the measured occupancy pi:

    .venv/bin/python benchmarks/colocation.py [--arena square] [--robots 4] [--runs 4]
        [--seconds 400] [--seed 3]

once with the robots' contact (the default) and once without (``sensor.robot_contact: false``).
"""

from __future__ import annotations

import argparse

import numpy as np

from swarmmap.config import load_config
from swarmmap.events.walk import Walk
from swarmmap.run.experiment import RunSpec, scenario_for, seed_sequence
from swarmmap.run.scenario import Streams
from swarmmap.sensor import kernel
from swarmmap.sensor.simulate import Simulation
from swarmmap.studies.calibration import FIGURE_COMM


class _Pairs:
    """Occupancy of the zones and robot pairs sharing one, over the observed instants."""

    def __init__(self, n_zones: int) -> None:
        self.occupancy = np.zeros(n_zones)
        self.pairs = 0
        self.same = 0

    def add(self, zones: np.ndarray) -> None:
        np.add.at(self.occupancy, zones, 1)
        n = zones.size
        self.pairs += n * (n - 1) // 2
        _, counts = np.unique(zones, return_counts=True)
        self.same += int(np.sum(counts * (counts - 1) // 2))

    def row(self, name: str) -> str:
        share = self.same / self.pairs
        pi = self.occupancy / self.occupancy.sum()
        independent = float(np.sum(pi**2))
        return f"| {name} | {share:.4f} | {independent:.4f} | {share / independent:.2f} |"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--arena", choices=sorted(FIGURE_COMM), default="square")
    ap.add_argument("--robots", type=int, default=4)
    ap.add_argument("--runs", type=int, default=4)
    ap.add_argument("--seconds", type=float, default=400.0)
    ap.add_argument("--seed", type=int, default=3)
    a = ap.parse_args()
    comm = FIGURE_COMM[a.arena]
    print("| robots | same zone, per pair | independent (sum pi^2) | ratio |")
    print("|---|---|---|---|")
    crossings = []
    for contact in ("true", "false"):
        cfg = load_config(overrides=[f"sensor.robot_contact={contact}"])
        pairs = None
        for i in range(a.runs):
            spec = RunSpec(
                "sensor", comm, a.arena, a.robots, duration_s=a.seconds, seed=a.seed, replica=i
            )  # fmt: skip
            sc = scenario_for(spec, cfg)
            pairs = pairs or _Pairs(sc.arena.zones.n_zones)
            sim = Simulation(
                sc,
                Streams.from_seed_sequence(seed_sequence(spec)),
                observer=lambda s, _t, _e, p=pairs: p.add(s.ist[:, kernel.IS_TZONE].copy()),
            )
            out = sim.run()
            if contact == "true":
                crossings.append(
                    out.events["crossing"] / (out.extra["model_steps_per_robot"] * a.robots)
                )
        print(pairs.row(f"sensor, contact {'on' if contact == 'true' else 'off'}"), flush=True)
    zones = sc.arena.zones
    walk = Walk(
        zones, a.robots, float(np.mean(crossings)), 1.0, None, np.random.default_rng(a.seed)
    )
    clock = [walk.next_time(r) for r in range(a.robots)]
    pairs = _Pairs(zones.n_zones)
    for _ in range(40000):
        r = int(np.argmin(clock))
        walk.move(r)
        clock[r] = walk.next_time(r)
        pairs.add(np.asarray(walk.zone))
    print(pairs.row("exploration walk (section 2.3's rule), after every move"))


if __name__ == "__main__":
    main()
