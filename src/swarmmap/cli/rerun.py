"""``swarmmap rerun``: the one command that reruns a result alone, byte for byte
(:func:`~swarmmap.run.experiment.rerun_command`)."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any

from swarmmap._version import version
from swarmmap.cli.common import add_command
from swarmmap.errors import ConfigError
from swarmmap.run.experiment import rerun_command
from swarmmap.run.results import read_result

__all__ = ["add_parser", "main"]

DESCRIPTION = """\
Print the one swarmmap run command that reruns a result file alone: its spec, seed,
replica, reading and overrides, and the config file it was given, checked against the
config the result records. Run by the same swarmmap version, the command writes the same
bytes; a result made by another version is noted on stderr."""

EXAMPLES = (
    "swarmmap rerun run.json",
    "swarmmap rerun results/smoke/runs/event/default/local-small/n002-P40-d80-r1.json "
    "results/smoke/config.event.yaml --out again.json",
)


def add_parser(sub: Any) -> None:
    p = add_command(
        sub, "rerun", "print the command that reruns a result alone", DESCRIPTION, EXAMPLES
    )
    p.add_argument(
        "result",
        metavar="RESULT",
        help="a result file (written by swarmmap run --out, or by the pipeline under "
        "results/PROFILE/runs)",
    )
    p.add_argument(
        "config",
        metavar="CONFIG",
        nargs="?",
        help="the config file the run was given; the pipeline's is "
        "results/PROFILE/config.BACKEND.yaml (default: none, the schema's defaults)",
    )
    p.add_argument(
        "--out",
        metavar="FILE",
        default="rerun.json",
        help="where the printed command writes the result",
    )
    p.set_defaults(handler=main)


def main(args: argparse.Namespace) -> int:
    if not Path(args.result).is_file():
        raise ConfigError("RESULT", args.result, "a result file")
    result = read_result(args.result)
    try:
        command = rerun_command(result, args.config, out=args.out)
    except ConfigError as exc:  # named as this command's argument, not the printed command's
        field = "CONFIG" if exc.field == "--config" else exc.field
        raise ConfigError(field, exc.value, exc.allowed) from None
    print(command)
    if result["version"] != version():
        print(
            f"swarmmap rerun: note: the result was made by swarmmap {result['version']}, "
            f"this is {version()}: the bytes may differ",
            file=sys.stderr,
        )
    return 0
