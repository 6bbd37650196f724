"""The analytic ``simulated`` variant against the event backend, both fed one calibration.

    .venv/bin/python benchmarks/analytic_vs_event.py small:local:1 big:local:10 \\
        [--rates results/quick/calibration/rates.yaml] [--runs 200] [--seed 11] \\
        [--set KEY=VALUE ...] [--period P --duration D]

Each point ARENA:COMM:N_R is evaluated with the arena's calibrated event overlay (the
``config.event`` entry of rates.yaml, the one the pipeline's ``simulated_calibrated`` rows
use), plus the ``--set`` overrides, applied to both levels: the event backend's mean over
``--runs`` seeded replicas, with its standard error, and the variant's value. Static points
compare the learning time; with ``--period`` and ``--duration`` the mean correct and incorrect
counts. The ablations of docs/hierarchy.md switch a mechanism off in the event backend with
``--set`` (``event.exploration=independent``, ``model.rates.p_r=1e-9`` ...) and show whether the
gap closes.
"""

from __future__ import annotations

import argparse
import math

import numpy as np
import yaml

import swarmmap
from swarmmap.analytic import model_result
from swarmmap.config import apply_overrides, load_config, validate
from swarmmap.studies.calibration.overlays import calibrated_config


def _mean_se(values: np.ndarray) -> tuple[float, float]:
    return float(values.mean()), float(values.std(ddof=1) / math.sqrt(len(values)))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("points", nargs="+", help="ARENA:COMM:N_R, e.g. small:local:4")
    ap.add_argument("--rates", default="results/quick/calibration/rates.yaml")
    ap.add_argument("--runs", type=int, default=200)
    ap.add_argument("--seed", type=int, default=11)
    ap.add_argument("--set", action="append", default=[], help="KEY=VALUE, both levels")
    ap.add_argument("--period", type=float, default=None)
    ap.add_argument("--duration", type=float, default=None)
    ap.add_argument("--jobs", type=int, default=1)
    args = ap.parse_args()
    if (args.period is None) != (args.duration is None):
        ap.error("--period and --duration go together (the dynamic means), or neither")
    with open(args.rates) as fh:
        cal = yaml.safe_load(fh)
    metrics = ("mean_correct", "mean_incorrect") if args.period else ("learning_time_s",)
    print("| point | --set | metric | event (± SE) | analytic | error |")
    print("|---|---|---|---|---|---|")
    for point in args.points:
        arena, comm, n_text = point.split(":")
        n = int(n_text)
        base = calibrated_config(load_config(), cal, arena, "event")
        cfg = validate(apply_overrides(base, args.set))
        model = model_result(
            cfg,
            comm,
            arena,
            n,
            period_s=args.period,
            variant="simulated",
            duration_s=args.duration,
        )
        overlay = list(cal["arenas"][arena]["overrides"]["event"]) + list(args.set)
        runs = swarmmap.simulate(
            "event",
            comm,
            arena,
            n,
            period=args.period,
            duration=args.duration,
            runs=args.runs,
            seed=args.seed,
            set=overlay,
            jobs=args.jobs,
        ).to_dataframe()
        for metric in metrics:
            key = "mean_time_s" if metric == "learning_time_s" else metric
            mean, se = _mean_se(runs[metric].to_numpy(float))
            err = (model[key] - mean) / mean
            in_se = f" ({(model[key] - mean) / se:+.1f} SE)" if se > 0 else ""
            sets = " ".join(args.set) or "–"
            print(
                f"| {point} | {sets} | {metric} | {mean:.3g} ± {se:.2g} | {model[key]:.3g} | "
                f"{err:+.0%}{in_se} |",
                flush=True,
            )


if __name__ == "__main__":
    main()
