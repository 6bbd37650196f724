"""Rule 2 at zone or spot granularity (event.forgetting, sensor.forgetting): measured tables.

Runs the ``swarmmap`` CLI (``run --runs R --jobs J --json`` and ``model --variant consistent
--json``) and prints the markdown tables of docs/decisions.md, "Forgetting granularity".

    .venv/bin/python benchmarks/forgetting_granularity.py static  --runs 20 --jobs 2
    .venv/bin/python benchmarks/forgetting_granularity.py dynamic --runs 20 --jobs 2

static: learning time (mean +- SE over R seeded runs, local communication, static) in the
small arena (1, 5, 10 robots) and the big arena (5, 10, 15); a run that has not learned by
``run.static_cap_s`` (``--cap``) counts at the cap, and the mean is then a lower bound (">=").
dynamic: mean correct / incorrect over a run at one figure-5 point per arena (small, 5 robots,
P = 40 s; big, 10 robots, P = 140 s; duration 50 P), beside the analytic consistent dynamic
model's. Same root seed for both modes. Prints the time each block took (not a result).
"""

from __future__ import annotations

import argparse
import json
import math
import subprocess
import sys
import time
from pathlib import Path

CLI = str(Path(sys.executable).with_name("swarmmap"))
STATIC = [("small", 1), ("small", 5), ("small", 10), ("big", 5), ("big", 10), ("big", 15)]
DYNAMIC = [("small", 5, 40.0), ("big", 10, 140.0)]
PAPER_T = {"small": 40, "big": 120}  # the paper's minimal T (sections 4.1, 4.2), seconds
MODES = ("zone", "spot")


def _json(args: list[str]) -> dict:
    out = subprocess.run([CLI, *args, "--json"], capture_output=True, text=True, check=True)
    return json.loads(out.stdout)


def _runs(backend, arena, n, mode, runs, jobs, seed, extra=()):
    args = ["run", "--backend", backend, "--comm", "local", "--arena", arena, "--robots", str(n)]
    args += ["--runs", str(runs), "--jobs", str(jobs), "--seed", str(seed)]
    args += ["--set", f"{backend}.forgetting={mode}", *extra]
    return _json(args)["runs"]


def _mean_se(xs):
    m = sum(xs) / len(xs)
    var = sum((x - m) ** 2 for x in xs) / (len(xs) - 1) if len(xs) > 1 else 0.0
    return m, math.sqrt(var / len(xs))


def static(a) -> None:
    print("| arena | N_r | consistent model [s] | paper min. [s] |", end="")
    for b in a.backends:
        for mode in MODES:
            print(f" {b} {mode} [s] |", end="")
    print()
    print("|---|---|---|---|" + "---|" * (len(a.backends) * len(MODES)))
    for arena, n in STATIC:
        args = ["--comm", "local", "--arena", arena, "--robots", str(n), "--variant", "consistent"]
        model = _json(["model", *args])
        cells = [arena, str(n), f"{model['mean_time_s']:.1f}", str(PAPER_T[arena])]
        for b in a.backends:
            for mode in MODES:
                t0 = time.perf_counter()
                runs = _runs(b, arena, n, mode, a.runs, a.jobs, a.seed, a.set_cap())
                ts = [r["learning_time_s"] if r["learned"] else r["duration_s"] for r in runs]
                capped = sum(1 for r in runs if not r["learned"])
                m, se = _mean_se(ts)
                cell = f"{'>= ' if capped else ''}{m:.0f} ± {se:.0f}"
                if capped:
                    cell += f" ({capped}/{len(runs)} capped)"
                cells.append(cell)
                print(
                    f"  [{b} {mode} {arena} {n}: {time.perf_counter() - t0:.0f} s]", file=sys.stderr
                )
        print("| " + " | ".join(cells) + " |", flush=True)


def dynamic(a) -> None:
    head = "| arena | N_r | P [s] | model correct / incorrect |"
    for b in a.backends:
        for mode in MODES:
            head += f" {b} {mode}: correct / incorrect |"
    print(head)
    print("|---|---|---|---|" + "---|" * (len(a.backends) * len(MODES)))
    for arena, n, period in DYNAMIC:
        duration = 50 * period
        base = ["--comm", "local", "--arena", arena, "--robots", str(n), "--period", str(period)]
        model = _json(["model", *base, "--variant", "consistent", "--duration", str(duration)])
        cells = [
            arena,
            str(n),
            f"{period:g}",
            f"{model['mean_correct']:.2f} / {model['mean_incorrect']:.2f}",
        ]
        for b in a.backends:
            for mode in MODES:
                t0 = time.perf_counter()
                extra = ["--period", str(period), "--duration", str(duration)]
                runs = _runs(b, arena, n, mode, a.runs, a.jobs, a.seed, extra)
                c, c_se = _mean_se([r["mean_correct"] for r in runs])
                i, i_se = _mean_se([r["mean_incorrect"] for r in runs])
                cells.append(f"{c:.2f} ± {c_se:.2f} / {i:.2f} ± {i_se:.2f}")
                print(
                    f"  [{b} {mode} {arena} {n}: {time.perf_counter() - t0:.0f} s]", file=sys.stderr
                )
        print("| " + " | ".join(cells) + " |", flush=True)


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("what", choices=["static", "dynamic"])
    p.add_argument("--runs", type=int, default=20)
    p.add_argument("--jobs", type=int, default=2)
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--cap", type=float, default=20000.0, help="run.static_cap_s")
    p.add_argument("--backends", nargs="+", default=["event", "sensor"])
    a = p.parse_args()
    a.set_cap = lambda: ["--set", f"run.static_cap_s={a.cap:g}"]
    (static if a.what == "static" else dynamic)(a)


if __name__ == "__main__":
    main()
