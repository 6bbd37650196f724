"""What the studies' event points cost when Snakemake reads the workflow: computed, or read back.

Each round starts a fresh Python process that does what ``workflow/rules/common.smk`` and
``beyond_common.smk`` do with swarmmap when the workflow is read (their imports, in their
order, the config, the studies' points) and reports its wall and CPU time (user + system),
whole and for the points alone. ``compute`` computes the points
(:func:`swarmmap.studies.event_plan.compute_points`: imports the model, descends T(n));
``read`` reads them from a file written beforehand
(:func:`~swarmmap.studies.event_plan.study_points`).
The two alternate, so that a change in the machine's load reaches both alike.

    .venv/bin/python benchmarks/plan_cost.py [config/config.yaml ...] [--rounds 5]
"""

from __future__ import annotations

import argparse
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

from swarmmap.config import load_config
from swarmmap.studies.event_plan import study_points

CHILD = """
import sys, time
t0, c0 = time.perf_counter(), time.process_time()
import jinja2, yaml
from swarmmap.pipeline import sweeps
from swarmmap.config import validate
from swarmmap.pipeline import front, paths, provenance, tables
from swarmmap.run import io, results
from swarmmap.studies import event_plan
config = validate(yaml.safe_load(open(sys.argv[1])))
t1, c1 = time.perf_counter(), time.process_time()
if sys.argv[2] == "compute":
    event_plan.compute_points(config)
else:
    event_plan.study_points(config, sys.argv[3])
t2, c2 = time.perf_counter(), time.process_time()
from swarmmap.studies import calibration  # beyond_common.smk
print(time.perf_counter() - t0, time.process_time() - c0, t2 - t1, c2 - c1)
"""


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("configs", nargs="*", default=["config/config.yaml"])
    ap.add_argument("--rounds", type=int, default=5)
    args = ap.parse_args()
    print("config | mode | whole: wall, CPU [s] | the points: wall, CPU [s]")
    for config in args.configs:
        with tempfile.TemporaryDirectory() as tmp:
            kept = str(Path(tmp) / ".study_points.json")
            study_points(load_config(config), kept)
            times: dict[str, list[list[float]]] = {"compute": [], "read": []}
            for _ in range(args.rounds):
                for mode in times:
                    out = subprocess.run(
                        [sys.executable, "-c", CHILD, config, mode, kept],
                        capture_output=True,
                        text=True,
                        check=True,
                    ).stdout
                    times[mode].append([float(x) for x in out.split()])
        for mode, rows in times.items():
            wall, cpu, pwall, pcpu = (statistics.mean(col) for col in zip(*rows, strict=True))
            print(f"{config} | {mode} | {wall:.2f}, {cpu:.2f} | {pwall:.3f}, {pcpu:.3f}")


if __name__ == "__main__":
    main()
