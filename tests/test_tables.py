"""Results JSON -> tidy tables: columns, metrics per panel, statistics, refusal of wrong files."""

from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np
import pytest

from _pipeline_fakes import build_tables, fake_config
from swarmmap.pipeline import sweeps
from swarmmap.pipeline.tables import (
    RUNS_COLUMNS,
    STEPS_METRIC,
    TABLE_COLUMNS,
    figure_jobs,
    fluctuation,
    read_table,
    whole_steps,
    write_figure_tables,
)
from swarmmap.run.results import CorruptResultError
from swarmmap.world.geometry import arena_from_config, constants_from_config, primitives

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def smoke():
    return fake_config()


@pytest.fixture(scope="module")
def built(tmp_path_factory, smoke):
    mp = pytest.MonkeyPatch()
    root = tmp_path_factory.mktemp("results")
    try:
        return root, build_tables(root, smoke, monkeypatch=mp)
    finally:
        mp.undo()


def test_columns_and_metrics(built):
    _, tables = built
    expected = {
        "fig4": {"learning_time_s", STEPS_METRIC},
        "fig5": {"mean_correct", "mean_incorrect", "correct", "incorrect"},
        "fig6": {"learning_time_s", STEPS_METRIC},
        "fig7": {"mean_correct", "mean_incorrect"},
        "fig8": {"correct", "incorrect"},
    }
    for name, (table, runs) in tables.items():
        header = Path(table).read_text().splitlines()[0].split(",")
        assert tuple(header) == TABLE_COLUMNS
        assert tuple(Path(runs).read_text().splitlines()[0].split(",")) == RUNS_COLUMNS
        rows = read_table(table)
        assert {r["metric"] for r in rows} == expected[name]
        assert {r["figure"] for r in rows} == {name}
        series = [r for r in rows if r["metric"] in ("correct", "incorrect")]
        assert all(r["time_s"] is not None for r in series)
        assert all(r["time_s"] is None for r in rows if r not in series)
        assert {r["backend"] for r in rows if r["metric"] == STEPS_METRIC} <= {"sensor"}


def test_learning_time_statistics_match_the_runs(built, smoke):
    _root, tables = built
    plan = sweeps.plan(smoke, ["analytic", "event", "sensor"])["fig4"]
    rows = read_table(tables["fig4"][0])
    runs = read_table(tables["fig4"][1])
    steps = {(r["panel"], r["n_robots"]): r for r in rows if r["metric"] == STEPS_METRIC}
    for r in rows:
        if r["metric"] == STEPS_METRIC:
            continue
        if r["backend"] == "analytic":
            assert r["n_runs"] is None
            assert r["std"] is not None
            continue
        values = [
            x["value"]
            for x in runs
            if (x["backend"], x["variant"], x["panel"], x["n_robots"], x["metric"])
            == (r["backend"], r["variant"], r["panel"], r["n_robots"], "learning_time_s")
        ]
        learned = [v for v in values if v is not None]
        assert r["n_runs"] == len(learned)
        assert r["n_censored"] == len(values) - len(learned)
        if learned:
            assert r["mean"] == pytest.approx(np.mean(learned))
        if len(learned) > 1:
            assert r["std"] == pytest.approx(np.std(learned, ddof=1))
        if r["backend"] == "sensor" and learned:
            step = primitives(
                arena_from_config(r["arena"], smoke), constants_from_config(smoke)
            ).step_s
            whole = steps[(r["panel"], r["n_robots"])]
            assert whole["mean"] == pytest.approx(np.mean([whole_steps(v, step) for v in learned]))
            assert r["mean"] <= whole["mean"] <= r["mean"] + step
    assert {(r["backend"], r["variant"]) for r in rows} == {
        ("analytic", "as_printed"),
        ("analytic", "consistent"),
        ("event", "default"),
        ("event", "ideal"),
        ("sensor", "default"),
    }
    assert len(plan.sims) == len(
        {
            (r["backend"], r["variant"], r["panel"], r["n_robots"])
            for r in rows
            if r["backend"] != "analytic"
        }
    )


def test_series_panels_hold_replica_zero_and_fluctuations(built, smoke):
    _, tables = built
    rows = read_table(tables["fig8"][0])
    runs = read_table(tables["fig8"][1])
    sims = [r for r in rows if r["backend"] == "event" and r["panel"] == "robots-2"]
    assert {r["n_runs"] for r in sims} == {1}
    times = sorted({r["time_s"] for r in sims})
    assert times[0] == 0.0
    assert times[-1] == pytest.approx(200.0)
    flucts = [r for r in runs if r["metric"] == "fluctuation_correct" and r["backend"] == "event"]
    fig8 = smoke["figures"]["fig8"]
    assert len(flucts) == len(fig8["robots"]) * fig8["runs"]
    assert all(r["value"] is not None and r["value"] >= 0 for r in flucts)


def test_fluctuation_ignores_the_burn_in():
    run = {"samples": {"dt_s": 1.0, "correct": [0, 0, 0, 4, 2, 4, 2]}}
    assert fluctuation(run, 3.0) == pytest.approx(1.0)
    assert fluctuation(run, 0.0) == pytest.approx(np.std([0, 0, 0, 4, 2, 4, 2]))
    assert fluctuation(run, 6.5) is None


def test_a_misplaced_run_file_is_refused(built, smoke, tmp_path):
    root, _ = built
    plan = sweeps.plan(smoke, ["event"])["fig6"]
    split = smoke["pipeline"]["split_replicas"]
    from swarmmap.pipeline.paths import Layout

    files = [Layout(str(root)).run(j.backend, j.key) for j in figure_jobs(plan, split)]
    swapped = [files[1], files[0], *files[2:]]
    with pytest.raises(CorruptResultError, match="spec"):
        write_figure_tables(
            plan.as_dict(),
            swapped,
            split,
            None,
            1.0,
            str(tmp_path / "t.csv"),
            str(tmp_path / "r.csv"),
        )
    assert not (tmp_path / "t.csv").exists()
    with pytest.raises(ValueError, match="run files"):
        write_figure_tables(
            plan.as_dict(),
            files[:-1],
            split,
            None,
            1.0,
            str(tmp_path / "t.csv"),
            str(tmp_path / "r.csv"),
        )


def test_tables_are_byte_identical_when_rebuilt(built, smoke, tmp_path):
    root, tables = built
    copy = tmp_path / "copy"
    shutil.copytree(root / "runs", copy / "runs")
    mp = pytest.MonkeyPatch()
    try:
        again = build_tables(copy, smoke, monkeypatch=mp)
    finally:
        mp.undo()
    for name in tables:
        assert Path(again[name][0]).read_bytes() == Path(tables[name][0]).read_bytes()
        assert Path(again[name][1]).read_bytes() == Path(tables[name][1]).read_bytes()


def test_cells_are_plain_numbers_whatever_their_type(tmp_path):
    from swarmmap.pipeline.tables import write_table

    path = tmp_path / "t.csv"
    rows = [{"a": np.float64(0.1), "b": np.int64(3), "c": np.bool_(True), "d": float("nan")}]
    write_table(path, ("a", "b", "c", "d"), rows)
    assert path.read_text().splitlines()[1] == "0.1,3,true,"


def test_whole_steps_is_the_end_of_the_step_a_time_falls_in():
    """Step k is the time (k - 1, k] steps: a time on a step's end stays, one just after it goes
    to the next step's end, and 0 (known from the start) stays 0."""
    step = 3.48
    assert whole_steps(2 * step, step) == pytest.approx(2 * step)
    assert whole_steps(2 * step + 1e-6, step) == pytest.approx(3 * step)
    assert whole_steps(0.01, step) == pytest.approx(step)
    assert whole_steps(0.0, step) == 0.0
