"""The ``swarmmap`` command's bad-input contract: one line, exit 2, no file."""

from __future__ import annotations

import shlex

import pytest

from swarmmap.cli import main

BASE = ["run", "--backend", "event", "--comm", "local", "--arena", "small", "--robots", "2"]


@pytest.mark.parametrize(
    ("argv", "needle"),
    [
        (
            ["run", "--backend", "event", "--comm", "local", "--arena", "tiny", "--robots", "2"],
            "--arena",
        ),
        ([*BASE[:-1], "0"], "--robots"),
        ([*BASE[:-1], "two"], "--robots"),
        ([*BASE, "--period", "0", "--duration", "10"], "--period"),
        ([*BASE, "--period", "-3", "--duration", "10"], "--period"),
        ([*BASE, "--period", "nan", "--duration", "10"], "--period"),
        ([*BASE, "--period", "10"], "--duration"),
        ([*BASE, "--objects", "49"], "--objects"),
        ([*BASE, "--static", "--period", "5", "--duration", "10"], "--static"),
        ([*BASE, "--set", "model.p_s_scale=0"], "model.p_s_scale"),
        ([*BASE, "--set", "nonsense"], "--set"),
        ([*BASE, "--config", "/nonexistent/file.yaml"], "--config"),
        ([*BASE, "--backend", "sensor", "--ideal"], "--ideal"),
    ],
)
def test_bad_input_is_one_line_exit_2(argv, needle, capsys, tmp_path):
    out = tmp_path / "r.json"
    with pytest.raises(SystemExit) as info:
        raise SystemExit(main([*argv, "--out", str(out)]))
    assert info.value.code == 2
    err = capsys.readouterr().err.strip()
    assert "\n" not in err, err
    assert needle in err
    assert "Traceback" not in err
    assert not out.exists()
    assert list(tmp_path.iterdir()) == []


def test_help_lists_commands(capsys):
    with pytest.raises(SystemExit) as info:
        main(["--help"])
    assert info.value.code == 0
    assert "run" in capsys.readouterr().out


def test_rerun_prints_the_command_that_writes_the_same_bytes(capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    first = tmp_path / "first.json"
    assert (
        main([*BASE, "--period", "20", "--duration", "40", "--seed", "3", "--out", str(first)]) == 0
    )
    capsys.readouterr()
    assert main(["rerun", str(first), "--out", "again.json"]) == 0
    command = capsys.readouterr().out.strip()
    argv = shlex.split(command)
    assert argv[:2] == ["swarmmap", "run"]
    assert argv[-2:] == ["--out", "again.json"]
    assert main(argv[1:]) == 0
    assert (tmp_path / "again.json").read_bytes() == first.read_bytes()


@pytest.mark.parametrize(
    ("argv", "needle"),
    [
        (["rerun", "missing.json"], "RESULT"),
        (["rerun", "bad.json"], "bad.json"),
        # not the config the result records (its overrides are not the defaults')
        (["rerun", "first.json", "changed.yaml"], "CONFIG: 'changed.yaml'"),
    ],
)
def test_rerun_refuses_a_missing_or_corrupt_result_in_one_line(
    argv, needle, capsys, tmp_path, monkeypatch
):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "bad.json").write_text('{"format": "swarmmap-run/2"')
    assert main([*BASE, "--out", "first.json"]) == 0
    (tmp_path / "changed.yaml").write_text("model:\n  p_s_scale: 1.5\n")
    capsys.readouterr()
    assert main(argv) == 2
    captured = capsys.readouterr()
    assert captured.out == ""
    err = captured.err.strip()
    assert "\n" not in err, err
    assert needle in err
