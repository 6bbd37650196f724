"""``swarmmap run``: simulate runs with the event or sensor backend.

A run is named by a :class:`~swarmmap.run.experiment.RunSpec`; the result is the JSON of
:func:`~swarmmap.run.experiment.run` (one replica) or :func:`~swarmmap.run.experiment.summarise`
(several).
"""

from __future__ import annotations

import argparse
import functools
import json
import sys
from collections.abc import Sequence
from typing import Any

from tqdm import tqdm

from swarmmap.cli.common import (
    add_command,
    add_world_flags,
    check_out,
    config_from_args,
    nonnegative_int,
    positive_float,
    positive_int,
    spec_from_args,
)
from swarmmap.errors import ConfigError
from swarmmap.run.backends import SIMULATORS
from swarmmap.run.experiment import (
    RunSpec,
    dumps,
    run,
    run_batch,
    scenario_for,
    summarise,
    write_json,
)

__all__ = ["add_parser", "main", "specs_from_argv"]

DESCRIPTION = """\
Simulate runs with the event backend (discrete events: sightings, zone crossings,
meetings, radio) or the sensor backend (Khepera-like robots in a physics engine),
and print a summary, the result as JSON (--json), or write it to a file (--out).

Without --period the environment is static and a run stops once the database has
learned every object's location; with --period P every object relocates every P
seconds and a run lasts --duration seconds. Same flags and seed, same result, to the
byte, whatever --jobs."""

EXAMPLES = (
    "swarmmap run --backend event --comm local --arena small --robots 5 --runs 10 --seed 1",
    "swarmmap run --backend event --comm global --arena square --robots 4 --ideal --json",
    "swarmmap run --backend sensor --comm local --arena big --robots 10 --period 140 "
    "--duration 1400 --out run.json",
)


def add_parser(sub: Any) -> None:
    p = add_command(sub, "run", "simulate runs (event or sensor backend)", DESCRIPTION, EXAMPLES)
    p.add_argument(
        "--backend",
        choices=SIMULATORS,
        required=True,
        help="event: the discrete-event simulation; sensor: the sensor-level one (needs the "
        "sensor extra, pymunk)",
    )
    add_world_flags(p)
    p.add_argument(
        "--static", action="store_true", help="no relocation (the default without --period)"
    )
    p.add_argument(
        "--duration",
        type=positive_float,
        metavar="S",
        help="simulated seconds (needed with --period; static default: until the database has "
        "learned, at most run.static_cap_s)",
    )
    p.add_argument(
        "--runs",
        type=positive_int,
        default=1,
        metavar="R",
        help="replicas; replica i is seeded by SeedSequence(SEED).spawn(R)[i]",
    )
    p.add_argument(
        "--replica",
        type=nonnegative_int,
        metavar="I",
        help="run replica I alone, as the I-th of any --runs R > I (default: replicas 0 to R-1)",
    )
    p.add_argument(
        "--seed", type=nonnegative_int, default=0, metavar="SEED", help="root seed of the replicas"
    )
    p.add_argument(
        "--jobs",
        type=positive_int,
        default=1,
        metavar="J",
        help="worker processes (results do not depend on it)",
    )
    p.add_argument(
        "--ideal",
        action="store_true",
        help="the model's assumptions (event backend): P_s sightings, no false forgetting",
    )
    p.add_argument(
        "--out",
        metavar="FILE",
        help="also write the JSON result to FILE, atomically: whole or not (default: no file)",
    )
    p.set_defaults(handler=main)


def _specs(args: argparse.Namespace) -> list[RunSpec]:
    if args.static and args.period is not None:
        raise ConfigError("--static", True, "either --static or --period, not both")
    if args.replica is not None and args.runs != 1:
        raise ConfigError("--replica", args.replica, "either --replica or --runs, not both")
    base = spec_from_args(args, args.backend, replica=args.replica or 0, ideal=args.ideal)
    if args.replica is not None:
        return [base]
    return base.replicas(args.runs)


def specs_from_argv(argv: Sequence[str]) -> list[RunSpec]:
    """The runs ``swarmmap run ARGV`` names, in order; the inverse of
    :meth:`RunSpec.to_argv <swarmmap.run.experiment.RunSpec.to_argv>`:
    ``specs_from_argv(spec.to_argv()) == [spec]``."""
    return _specs(_parser().parse_args(["run", *argv]))


@functools.cache
def _parser() -> argparse.ArgumentParser:
    from swarmmap.cli import build_parser  # the package's parser, which imports this module

    return build_parser()


def _progress(it: Any, n: int) -> Any:
    # tqdm's disable=None turns the bar off when stderr is not a terminal.
    return tqdm(it, total=n, unit="run", file=sys.stderr, disable=None if n > 1 else True)


def _run_one(spec: RunSpec, config: dict[str, Any]) -> dict[str, Any]:
    """One run, with a bar of simulated seconds on stderr when it is a terminal."""
    end_s = spec.duration_s or config["run"]["static_cap_s"]
    # disable=None: no bar when stderr is not a terminal (pipeline jobs, logs, tests).
    bar = tqdm(
        total=end_s,
        unit="s",
        unit_scale=True,
        desc="simulated",
        file=sys.stderr,
        disable=None,
        leave=False,
    )

    def advance(t_s: float) -> None:
        bar.update(t_s - bar.n)

    with bar:
        return run(spec, config, progress=None if bar.disable else advance)


def main(args: argparse.Namespace) -> int:
    config = config_from_args(args)
    specs = _specs(args)
    scenario_for(specs[0], config)  # every value checked before any work
    if args.out:
        check_out(args.out)
    if len(specs) == 1:
        results = [_run_one(specs[0], config)]
    else:
        results = run_batch(specs, config, jobs=args.jobs, progress=_progress)
    out = (
        results[0]
        if len(results) == 1 and args.replica is not None
        else summarise(specs[0], results)
        if len(results) > 1
        else results[0]
    )
    if args.out:
        write_json(args.out, out)
    if args.json:
        sys.stdout.write(dumps(out))
    else:
        _print_human(out)
    return 0


def _fmt(x: float | None, unit: str = "") -> str:
    return "not reached" if x is None else f"{x:.1f}{unit}"


def _print_human(out: dict[str, Any]) -> None:
    spec = out["spec"]
    head = (
        f"{spec['backend']} {spec['comm']} {spec['arena']} arena, {spec['n_robots']} robots"
        + (f", P = {spec['period_s']} s" if spec["period_s"] else ", static")
        + f", reading {spec['reading']}"
    )
    print(head)
    if "runs" in out:
        print(f"  runs: {out['n_runs']} ({out['n_learned']} learned)")
        print(
            f"  learning time: mean {_fmt(out['mean_time_s'], ' s')}, "
            f"std {_fmt(out['std_time_s'], ' s')}"
        )
    else:
        print(
            f"  learning time: {_fmt(out['learning_time_s'], ' s')}"
            + (" (cap reached)" if out["capped"] else "")
        )
    print(
        f"  mean correct {out['mean_correct']:.3f}, mean incorrect {out['mean_incorrect']:.3f}, "
        f"events {out['n_events']}"
    )
    if "events" in out:
        print("  " + json.dumps(out["events"]))
