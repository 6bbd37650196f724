"""The command line's help: plain text, every flag explained, defaults shown, and example
commands at the end of each subcommand's help that parse as written."""

from __future__ import annotations

import argparse
import re
import shlex
import subprocess
import sys
from pathlib import Path

import pytest

from swarmmap.cli import COMMANDS, build_parser


def _subparsers() -> dict[str, argparse.ArgumentParser]:
    parser = build_parser()
    sub = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    return dict(sub.choices)


def _help(*args: str) -> str:
    done = subprocess.run(
        [sys.executable, "-m", "swarmmap", *args, "--help"],
        capture_output=True,
        text=True,
        check=True,
    )
    return done.stdout


ROOT = Path(__file__).resolve().parents[1]
# reST markup (a backtick, double or single; a role such as :mod:), files the repository does
# not hold, issue numbers
MARKUP = ("`", "DESIGN.md", "STYLE.md", "issue ")
ROLE = re.compile(r":[a-z]+:")
# a path the help names: a file with its extension, or a folder with its final slash
PATH = re.compile(r"[\w./-]+\.(?:md|rst|yaml|yml|py|json|csv|toml|txt)\b|[\w./-]+/(?=[\s;,)]|$)")
# what the help names that is not a file of the repository: the files a command writes, and
# what the pipeline writes under results/
WRITTEN = {"run.json", "run.png", "run.gif", "again.json", "rerun.json"}


def _check_plain(text: str) -> None:
    for markup in MARKUP:
        assert markup not in text, markup
    assert not ROLE.search(text), ROLE.search(text)
    for path in set(PATH.findall(text)) - WRITTEN:
        if path.startswith("results/"):
            continue
        assert (ROOT / path).exists(), f"the help names {path}, which the repository lacks"


@pytest.mark.slow
@pytest.mark.parametrize("command", ["", *COMMANDS])
def test_help_is_plain_text_and_self_contained(command):
    """As the command prints it, in its own process (the quick test below checks the same
    texts in this one)."""
    _check_plain(_help(*([command] if command else [])))


def test_the_help_texts_are_plain_and_self_contained():
    for parser in (build_parser(), *_subparsers().values()):
        _check_plain(parser.format_help())


def test_the_checks_catch_markup_and_missing_files():
    for bad in ("see ``x``", "see `x`", "(:mod:`swarmmap`)", "as docs/no-such.md says"):
        with pytest.raises(AssertionError):
            _check_plain(bad)
    _check_plain("a config YAML, e.g. config/config.yaml; presets of config/readings/")


def _parser(command: str) -> argparse.ArgumentParser:
    return _subparsers()[command] if command else build_parser()


@pytest.mark.parametrize("command", ["", *COMMANDS])
def test_every_flag_has_a_help_line_and_shows_its_default(command):
    parser = _parser(command)
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):  # the commands: each has its line
            assert all(a.help for a in action._choices_actions)
        else:
            assert action.help, action.option_strings
    text = " ".join(parser.format_help().split())  # as wrapped, each default on one line
    for action in parser._actions:
        default = action.default
        if default is argparse.SUPPRESS:  # --help, --version, the subcommand
            continue
        if isinstance(default, str | int | float) and not isinstance(default, bool):
            # the help line of a flag with a value by default says it
            assert f"(default: {default})" in text, action.option_strings
        elif action.option_strings and action.nargs != 0 and default is None:
            # no value by default: the help says what its absence means, or it is required
            assert action.required or "default" in action.help, action.option_strings


@pytest.mark.parametrize("command", ["", *COMMANDS])
def test_help_ends_with_two_or_three_examples_that_parse(command):
    parser = _parser(command)
    text = parser.format_help().rstrip()
    examples = text.split("examples:\n", 1)[1].splitlines()
    assert 2 <= len(examples) <= 3
    for line in examples:
        argv = shlex.split(line)
        assert argv[0] == "swarmmap"
        if command:
            assert argv[1] == command
        args = build_parser().parse_args(argv[1:])  # exits 2 on a flag the parser refuses
        assert args.command == (command or argv[1])


@pytest.mark.slow
def test_python_dash_m_swarmmap_is_the_command():
    done = subprocess.run(
        [sys.executable, "-m", "swarmmap", "--version"], capture_output=True, text=True
    )
    assert done.returncode == 0
    assert done.stdout.startswith("swarmmap ")
    bad = subprocess.run([sys.executable, "-m", "swarmmap", "run"], capture_output=True, text=True)
    assert bad.returncode == 2
    assert len(bad.stderr.strip().splitlines()) == 1
