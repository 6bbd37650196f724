"""The sweep's sightings alone: the exploration walk against independent phase-type clocks.

    .venv/bin/python benchmarks/sweep_clocks.py --arena square --robots 1 2 4 \\
        [--objects 4] [--law FIRST_ENTRY FIRST_ENTRY_CV REVISIT_CV] \\
        [--rates results/quick/calibration/rates.yaml] [--runs 3000] [--seed 5] \\
        [--no-start-visit]

The time [steps] until every one of ``--objects`` objects (in distinct, uniformly drawn usable
zones) has been sighted by some robot, with nothing else of the process (no database, no
threshold H, no radio): once by the event backend's exploration walk itself
(:class:`swarmmap.events.walk.Walk`, each entry of an occupied zone seeing its object with the
zone's P(see | crossing), and a robot's start zone a visit seen in step 1 unless
``--no-start-visit``: ``event.start_visit``), once by independent clocks per (robot, zone)
drawn from the phase-type laws the analytic ``simulated`` variant assumes
(:mod:`swarmmap.analytic.sweep`, ``--law``, default: the calibration's ``model.sweep`` for the
arena; a robot starting in a zone with its area share). Both read the arena's
calibrated event overlay with the position error off. The difference is what the variant's
independence of the clocks costs, apart from the rest of its chain.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np
import yaml

from swarmmap.analytic import simulated
from swarmmap.analytic.sweep import phases
from swarmmap.config import apply_overrides, load_config, validate
from swarmmap.events.walk import Walk
from swarmmap.studies.calibration.overlays import calibrated_config
from swarmmap.world.geometry import arena_from_config, constants_from_config, primitives

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
from analytic_reference import first_sighting_steps


def _walk_time(zones, n, objs, see, ev, rng) -> float:
    walk = Walk(zones, n, ev["crossings_per_step"], ev.get("walk_follow"), ev.get("walk_back"), rng)
    first = dict.fromkeys(int(z) for z in objs)
    if ev["start_visit"]:  # a start zone is a visit, seen in step 1
        for z in walk.zone:
            if z in first and first[z] is None and rng.random() < see[z]:
                first[z] = 1.0
    clock = [walk.next_time(r) for r in range(n)]
    while any(v is None for v in first.values()):
        r = int(np.argmin(clock))
        z = walk.move(r)
        if z in first and first[z] is None and rng.random() < see[z]:
            first[z] = float(np.ceil(clock[r]))
        clock[r] = walk.next_time(r)
    return max(first.values())


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--arena", default="square")
    ap.add_argument("--robots", type=int, nargs="+", default=[1, 2, 4])
    ap.add_argument("--objects", type=int, default=4)
    ap.add_argument("--law", type=float, nargs=3, default=None)
    ap.add_argument("--rates", default="results/quick/calibration/rates.yaml")
    ap.add_argument("--runs", type=int, default=3000)
    ap.add_argument("--no-start-visit", action="store_true")
    ap.add_argument("--seed", type=int, default=5)
    args = ap.parse_args()
    with open(args.rates) as fh:
        cal = yaml.safe_load(fh)
    base = calibrated_config(load_config(), cal, args.arena, "event")
    off = ["event.start_visit=false"] if args.no_start_visit else []
    no_error = ["event.wrong_zone=0", "event.spot_miss=0", "event.position_error_by_time=null"]
    cfg = validate(apply_overrides(base, [*no_error, *off]))
    ar = arena_from_config(args.arena, cfg)
    pr = primitives(ar, constants_from_config(cfg))
    proc = simulated.process_from_config(cfg, ar, pr, "global", 1, args.objects)
    law = args.law or [
        cfg["model"]["sweep"][k] for k in ("first_entry", "first_entry_cv", "revisit_cv")
    ]
    usable = np.flatnonzero(np.asarray(ar.zones.usable))
    s, _ = proc.occupied_rates()
    see = np.zeros(ar.zones.n_zones)
    cross = np.zeros(ar.zones.n_zones)
    start = np.zeros(ar.zones.n_zones)
    see[usable], cross[usable], start[usable] = s / proc.cross, proc.cross, proc.start_shares()
    rng = np.random.default_rng(args.seed)
    print(f"law: first entry {law[0]:.3f}, its CV {law[1]:.3f}, revisit CV {law[2]:.3f}")
    print("| robots | walk [steps] | independent clocks [steps] | clocks vs walk |")
    print("|---|---|---|---|")
    for n in args.robots:
        walk, clocks = [], []
        for _ in range(args.runs):
            objs = rng.choice(usable, size=args.objects, replace=False)
            walk.append(_walk_time(ar.zones, n, objs, see, cfg["event"], rng))
            per = [
                first_sighting_steps(
                    phases(law[0] / cross[z], law[1]),
                    phases(1.0 / cross[z], law[2]),
                    np.full(n, see[z]),
                    rng,
                    np.full(n, start[z]),
                ).min()
                for z in objs
            ]
            clocks.append(max(per))
        w, c = np.array(walk), np.array(clocks)
        se = np.sqrt(w.var(ddof=1) / w.size + c.var(ddof=1) / c.size)
        print(
            f"| {n} | {w.mean():.2f} ± {w.std(ddof=1) / np.sqrt(w.size):.2f} | "
            f"{c.mean():.2f} ± {c.std(ddof=1) / np.sqrt(c.size):.2f} | "
            f"{c.mean() / w.mean() - 1:+.0%} ({(c.mean() - w.mean()) / se:+.1f} SE) |",
            flush=True,
        )


if __name__ == "__main__":
    main()
