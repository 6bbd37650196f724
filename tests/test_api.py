"""The Python API (swarmmap.simulate, model, sweep): the same numbers as the command line and
the pipeline for the same spec and seed, whatever ``jobs`` is; tables shaped as documented."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import matplotlib
import pandas as pd
import pytest
import yaml

import swarmmap
from swarmmap.cli import main as cli_main
from swarmmap.config import load_config
from swarmmap.errors import ConfigError
from swarmmap.pipeline import sweeps
from swarmmap.run.experiment import dumps

matplotlib.use("Agg")

CLI = [sys.executable, "-m", "swarmmap"]
SCRIPT = str(Path(sys.executable).parent / "swarmmap")
POINT = ("event", "local", "small", 3)


def _cli_json(*args: str) -> str:
    done = subprocess.run([*CLI, *args, "--json"], capture_output=True, text=True, check=True)
    return done.stdout


def _main_json(capsys, *args: str) -> str:
    """What ``swarmmap ARGS --json`` prints, from the command's entry point in this process
    (the command as its own process: the slow tests)."""
    capsys.readouterr()
    assert cli_main([*args, "--json"]) == 0
    return capsys.readouterr().out


@pytest.mark.slow
def test_simulate_gives_the_bytes_swarmmap_run_prints():
    sim = swarmmap.simulate(*POINT, runs=2, seed=7, set={"model.p_s_scale": 1.1})
    cli = _cli_json(
        *["run", "--backend", "event", "--comm", "local", "--arena", "small", "--robots", "3"],
        *["--seed", "7", "--runs", "2", "--set", "model.p_s_scale=1.1"],
    )
    assert dumps(sim.summary()) == cli
    one = _cli_json(
        *["run", "--backend", "event", "--comm", "local", "--arena", "small", "--robots", "3"],
        *["--seed", "7", "--replica", "1", "--set", "model.p_s_scale=1.1"],
    )
    assert dumps(sim.results[1]) == one


@pytest.mark.slow
def test_simulate_gives_the_bytes_of_a_pipeline_job(tmp_path):
    """A smoke-profile run job, run as the pipeline's rule runs it (its command line, its
    config file): the API given the job's spec and that config writes the same bytes."""
    config = load_config("config/smoke.yaml")
    plans = sweeps.plan(config, ["event"])
    jobs = sweeps.run_jobs(plans, config["pipeline"]["split_replicas"])["event"]
    job = min(
        (j for j in jobs.values() if j.point.duration_s is not None),
        key=lambda j: (j.point.duration_s * j.point.n_robots * j.point.runs, j.key),
    )
    run_config = tmp_path / "config.event.yaml"
    with open(run_config, "w") as fh:  # as the rule run_config writes it
        yaml.safe_dump(sweeps.run_config(config, "event"), fh, sort_keys=True)
    out = tmp_path / "job.json"
    subprocess.run(
        # the rule's command: this interpreter's swarmmap script, as put_cli_on_path finds it
        [SCRIPT, *job.cli_args(), "--config", str(run_config), "--out", str(out)],
        check=True,
        capture_output=True,
    )
    p = job.point
    sim = swarmmap.simulate(
        p.backend,
        p.comm,
        p.arena,
        p.n_robots,
        period=p.period_s,
        duration=p.duration_s,
        runs=p.runs,
        seed=p.seed,
        ideal=p.variant == "ideal",
        set=list(p.overrides),
        config=run_config,
    )
    if job.replica is not None:
        got = sim.results[job.replica]
    else:
        got = sim.results[0] if p.runs == 1 else sim.summary()
    assert dumps(got) == out.read_text()


def test_model_gives_what_swarmmap_model_prints(capsys):
    m = swarmmap.model("local", "small", 5, period=40.0, duration=400.0, series=True, seed=3)
    cli = _main_json(
        capsys,
        *["model", "--comm", "local", "--arena", "small", "--robots", "5"],
        *["--period", "40", "--duration", "400", "--series", "--seed", "3"],
    )
    assert dumps(m.result) == cli
    assert m.series().shape == (401, 3)
    row = m.to_dataframe().iloc[0]
    assert row["mean_correct"] == m.result["mean_correct"]
    assert row["primitives.p_s"] == m.result["primitives"]["p_s"]
    ax = m.plot()
    assert [line.get_label() for line in ax.lines] == ["analytic: correct", "analytic: incorrect"]
    _assert_labels_inside(ax)


def test_the_frames_hold_every_run_and_its_outputs():
    sim = swarmmap.simulate(*POINT, period=30.0, duration=120.0, runs=3, seed=2)
    df = sim.to_dataframe()
    assert len(df) == 3
    assert df["replica"].tolist() == [0, 1, 2]
    for i, r in enumerate(sim.results):
        assert df.loc[i, "mean_correct"] == r["mean_correct"]
        assert df.loc[i, "n_events"] == r["n_events"]
        for name, count in r["events"].items():
            assert df.loc[i, f"events.{name}"] == count
    assert (df["n_objects"] == 4).all()  # resolved from the arena's default, not None
    series = sim.series()
    assert list(series.columns) == ["replica", "time_s", "correct", "incorrect"]
    assert series.groupby("replica").size().tolist() == [121, 121, 121]
    for spec, r in zip(sim.specs, sim.results, strict=True):
        one = series[series["replica"] == spec.replica]
        assert one["correct"].tolist() == r["samples"]["correct"]
    points = sim.series(regular=False)
    assert points[points["replica"] == 0]["time_s"].tolist() == sim.results[0]["series"]["time_s"]
    ax = sim.plot()
    assert ax.get_xlabel() == "time [s]"
    assert len(ax.lines) == 2 * 3 + 2  # each run thin, the mean thick, for both counts
    _assert_labels_inside(ax)


def _assert_labels_inside(ax):
    """The axis labels are drawn inside the figure (a saved PNG shows them whole)."""
    ax.figure.canvas.draw()
    inside = ax.figure.bbox
    for label in (ax.xaxis.label, ax.yaxis.label):
        box = label.get_window_extent()
        assert box.y0 >= inside.y0
        assert box.x0 >= inside.x0, label.get_text()


GRID = {
    "backend": ["event", "analytic"],
    "comm": "local",
    "arena": "small",
    "robots": [2, 4],
    "period": [20.0],
    "duration": [60.0],
}


def _records(frame):
    """The rows as dicts, a missing value (None or NaN) as None."""
    return [
        {k: (None if pd.isna(v) else v) for k, v in r.items()} for r in frame.to_dict("records")
    ]


def test_sweep_rows_are_the_simulations_and_models_of_its_points():
    df = swarmmap.sweep(GRID, runs=2, seed=5)
    assert df["point"].tolist() == [0, 0, 1, 1, 2, 3]
    for robots in (2, 4):
        sim = swarmmap.simulate(
            "event", "local", "small", robots, period=20.0, duration=60.0, runs=2, seed=5
        )
        rows = df[(df["backend"] == "event") & (df["n_robots"] == robots)]
        want = sim.to_dataframe()
        got = rows[list(want.columns)].reset_index(drop=True)
        assert _records(got) == _records(want)
        m = swarmmap.model("local", "small", robots, period=20.0, duration=60.0)
        row = df[(df["backend"] == "analytic") & (df["n_robots"] == robots)].iloc[0]
        assert row["mean_correct"] == m.result["mean_correct"]


def test_sweep_does_not_depend_on_jobs():
    grid = {k: v for k, v in GRID.items() if k != "backend"} | {"backend": "event"}
    one = swarmmap.sweep(grid, runs=2, seed=1, jobs=1)
    two = swarmmap.sweep(grid, runs=2, seed=1, jobs=2)
    pd.testing.assert_frame_equal(one, two)


@pytest.mark.parametrize(
    ("call", "field"),
    [
        (lambda: swarmmap.simulate("event", "local", "small", 0), "--robots"),
        (lambda: swarmmap.simulate("events", "local", "small", 3), "--backend"),
        (lambda: swarmmap.simulate(*POINT, period=10.0), "--duration"),
        (lambda: swarmmap.simulate(*POINT, runs=0), "runs"),
        (lambda: swarmmap.simulate(*POINT, set={"model.nope": 1}), "model.nope"),
        (lambda: swarmmap.simulate(*POINT, set="model.p_s_scale=2"), "set"),
        (lambda: swarmmap.model("local", "small", 3, variant="printed"), "variant"),
        (lambda: swarmmap.model("local", "small", 3, series=True), "series"),
        (lambda: swarmmap.sweep({"comm": "local"}), "grid"),
        (lambda: swarmmap.sweep(GRID | {"colour": ["red"]}), "grid"),
        (lambda: swarmmap.sweep(GRID | {"robots": []}), "grid.robots"),
    ],
)
def test_bad_input_is_one_error_naming_the_field(call, field):
    with pytest.raises(ConfigError) as info:
        call()
    assert field in str(info.value)


def test_the_package_root_exposes_the_api():
    assert {"simulate", "model", "sweep", "__version__"} <= set(dir(swarmmap))
    assert swarmmap.simulate is swarmmap.api.simulate
    with pytest.raises(AttributeError):
        _ = swarmmap.no_such_thing
    assert json.loads(dumps(swarmmap.simulate(*POINT).results[0]))["version"] == (
        swarmmap.__version__
    )


def test_a_reading_is_passed_as_the_command_line_passes_it(capsys):
    readings = pytest.importorskip("swarmmap.readings", reason="named readings not built yet")
    name = next(n for n in readings.names() if n != "literal")
    sim = swarmmap.simulate(*POINT, seed=3, reading=name)
    cli = _main_json(
        capsys,
        *["run", "--backend", "event", "--comm", "local", "--arena", "small", "--robots", "3"],
        *["--seed", "3", "--reading", name],
    )
    assert dumps(sim.results[0]) == cli
    assert sim.specs[0].overrides == ()  # the reading is the config's, not an override
