"""What a pipeline run cost, rule by rule, from Snakemake's per-job benchmark files.

Every compute rule writes ``results/<profile>/benchmarks/**.tsv`` (wall seconds ``s`` and
``cpu_time``, user + system, of the job's processes). CPU time does not depend on how loaded
the machine is; the wall time of the whole run does, so both are printed, with the ideal wall
time on N cores (CPU / N) beside the measured one.

    .venv/bin/python benchmarks/pipeline.py results/quick [--cores 2] [--wall SECONDS]

``--wall`` is the measured wall time of the whole run (e.g. from ``time snakemake ...``);
``--scale`` multiplies the CPU times, to extrapolate a subset of a sweep to the whole one.
"""

from __future__ import annotations

import argparse
import csv
from collections import defaultdict
from pathlib import Path


def read(root: Path) -> dict[str, list[tuple[float, float]]]:
    """{rule-ish group: [(wall s, cpu s), ...]} from every benchmark file under root."""
    out: dict[str, list[tuple[float, float]]] = defaultdict(list)
    for path in sorted((root / "benchmarks").rglob("*.tsv")):
        rel = path.relative_to(root / "benchmarks").parts
        group = "/".join(rel[:2]) if rel[0] == "runs" else rel[0]
        with path.open(newline="") as fh:
            for row in csv.DictReader(fh, delimiter="\t"):
                out[group].append((float(row["s"]), float(row["cpu_time"])))
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("root", type=Path, help="results/<profile>")
    ap.add_argument("--cores", type=int, default=2)
    ap.add_argument("--wall", type=float, help="measured wall time of the whole run [s]")
    ap.add_argument("--scale", type=float, default=1.0, help="multiply CPU times by this")
    args = ap.parse_args()
    groups = read(args.root)
    total_cpu = total_wall = 0.0
    n_jobs = 0
    print(f"{'group':<16}{'jobs':>6}{'wall s':>10}{'cpu s':>10}{'max cpu s':>11}")
    for name, rows in sorted(groups.items()):
        wall = sum(r[0] for r in rows)
        cpu = sum(r[1] for r in rows) * args.scale
        total_cpu += cpu
        total_wall += wall
        n_jobs += len(rows)
        print(f"{name:<16}{len(rows):>6}{wall:>10.1f}{cpu:>10.1f}{max(r[1] for r in rows):>11.1f}")
    print(f"{'total':<16}{n_jobs:>6}{total_wall:>10.1f}{total_cpu:>10.1f}")
    print(f"ideal wall time on {args.cores} cores: {total_cpu / args.cores:.0f} s (CPU / cores)")
    if args.wall:
        print(f"measured wall time: {args.wall:.0f} s")


if __name__ == "__main__":
    main()
