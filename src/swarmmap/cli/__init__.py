"""The ``swarmmap`` command: one subcommand per module of this package.

Each subcommand module has ``add_parser(subparsers)`` and ``main(args) -> int``. A user's mistake
(a :class:`~swarmmap.errors.SwarmmapError`, or a flag argparse refuses) prints one line on
stderr and exits 2 before any file is written.
"""

from __future__ import annotations

import os
import sys
from collections.abc import Sequence
from importlib import import_module

from swarmmap._version import version
from swarmmap.cli.common import HelpFormatter, Parser
from swarmmap.errors import SwarmmapError

__all__ = ["main"]

COMMANDS = ("run", "model", "view", "rerun")

EPILOG = """\
examples:
  swarmmap model --comm local --arena small --robots 5
  swarmmap run --backend event --comm local --arena small --robots 5 --runs 10 --jobs 2
  swarmmap view --comm local --arena big --robots 10 --period 100 --duration 120 --out run.gif"""


def build_parser() -> Parser:
    parser = Parser(
        prog="swarmmap",
        description="Reproduce Billard, Ijspeert & Martinoli's adaptive multi-robot exploration.\n"
        "Each command has its own help: swarmmap COMMAND --help.",
        epilog=EPILOG,
        formatter_class=HelpFormatter,
    )
    parser.add_argument(
        "--version",
        action="version",
        version=f"swarmmap {version()}",
        help="print the version (with the git commit it runs) and exit",
    )
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    for name in COMMANDS:
        import_module(f"swarmmap.cli.{name}").add_parser(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point; returns the exit status (0 ok, 2 bad input)."""
    try:
        args = build_parser().parse_args(argv)
    except KeyboardInterrupt:  # interrupted while the subcommands' modules were importing
        print("swarmmap: interrupted", file=sys.stderr)
        return 130
    try:
        return int(args.handler(args))
    except SwarmmapError as exc:
        message = str(exc).replace("\n", "\\n")  # one line, whatever the value holds
        print(f"swarmmap {args.command}: error: {message}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f"swarmmap {args.command}: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:
        # stdout closed early (`swarmmap model ... | head`): stop quietly, as `cat` does;
        # point stdout at /dev/null so that the interpreter's final flush does not fail again
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 141
