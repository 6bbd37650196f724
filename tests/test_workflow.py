"""The Snakemake pipeline end to end on tiny inputs, resumption, bad config, and jobs submitted
one process each through the cluster-generic executor (marked ``workflow``; ~1 min on 2 cores).
"""

from __future__ import annotations

import csv
import importlib.util
import re
import subprocess
import textwrap
from pathlib import Path

import pytest

from _workflow_helpers import ROOT, snakemake, workdir
from swarmmap.pipeline.claims import CLAIMS
from swarmmap.pipeline.tables import RUNS_COLUMNS, TABLE_COLUMNS

pytestmark = [pytest.mark.workflow, pytest.mark.slow]

HAS_PYMUNK = importlib.util.find_spec("pymunk") is not None

TINY = """
profile: tiny
seed: 11
backends: [analytic, event, sensor]
pipeline: {split_replicas: []}
figures:
  sensor_duration_s: 60
  fig4: {backends: [analytic, event], ideal: false, small_robots: [1, 2], big_robots: [1],
         runs: 2, duration_s: null}
  fig5: {backends: [analytic, event], small_robots: [2], small_periods_s: [8],
         big_robots: [2], big_periods_s: [28], runs: 2, duration_periods: 3,
         series_small_robots: 2, series_big_robots: 2, series_duration_periods: 2}
  fig6: {robots: [1, 2], runs: 2, duration_s: null}
  fig7: {backends: [analytic, event], robots: [1, 2], periods_s: [100], changes: 2, runs: 2}
  fig8: {backends: [analytic, event], robots: [1, 2], period_s: 100, changes: 2, runs: 2}
beyond:                       # beyond the paper: tiny grids (workflow/rules/beyond.smk)
  calibration: {square_robots: [2], runs: 1, duration_s: 60}
  boundaries: {arenas: [square], comms: [global], max_robots: 2, n_periods: 3,
               event_robots: [2], event_n_periods: 2, event_runs: 1, event_changes: 2,
               burn_in_periods: 1}
  optimum: {arenas: [square], event_arenas: [square], event_runs: 5, max_robots: 30,
            variants: [as_printed]}
  sensitivity: {arenas: [square], comms: [global], robots: [2], variants: [consistent]}
"""


def _workdir(tmp: Path, text: str = TINY) -> Path:
    return workdir(tmp, "tiny", textwrap.dedent(text))


def _snakemake(work: Path, *args: str, check: bool = True) -> subprocess.CompletedProcess:
    return snakemake(work, "tiny", *args, check=check)


def _job_counts(dry_run_output: str) -> dict[str, int]:
    counts: dict[str, int] = {}
    stats = dry_run_output.split("Job stats:", 1)[-1].split("\n\n", 1)[0]
    for line in stats.splitlines():
        m = re.fullmatch(r"(\w+)\s+(\d+)", line.strip())
        if m and m.group(1) != "total":
            counts[m.group(1)] = int(m.group(2))
    return counts


@pytest.fixture(scope="module")
def tiny_run(tmp_path_factory):
    work = _workdir(tmp_path_factory.mktemp("wf"))
    _snakemake(work, "--cores", "2", "--workflow-profile", str(ROOT / "workflow/profiles/default"))
    return work


def _read(path: Path) -> list[dict[str, str]]:
    with path.open(newline="") as fh:
        return list(csv.DictReader(fh))


def test_every_figure_table_and_comparison_is_written(tiny_run):
    res = tiny_run / "results" / "tiny"
    for fig in ("fig4", "fig5", "fig6", "fig7", "fig8"):
        png, pdf = res / "figures" / f"{fig}.png", res / "figures" / f"{fig}.pdf"
        assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
        assert pdf.read_bytes()[:5] == b"%PDF-"
        table = _read(res / "tables" / f"{fig}.csv")
        assert table
        assert tuple(table[0]) == TABLE_COLUMNS
        assert tuple(_read(res / "tables" / f"{fig}_runs.csv")[0]) == RUNS_COLUMNS
        assert {"analytic", "event"} <= {r["backend"] for r in table}
    fig6 = {r["backend"] for r in _read(res / "tables" / "fig6.csv")}
    assert ("sensor" in fig6) == bool(HAS_PYMUNK)
    comparison = _read(res / "comparison.csv")
    assert comparison
    assert {r["metric"] for r in comparison} >= {"learning_time_s", "mean_correct"}
    _check_scorecard(res)
    assert "Scorecard" in (res / "comparison.md").read_text()
    resolved = (res / "config.resolved.yaml").read_text()
    assert "profile: tiny" in resolved
    assert (res / "logs" / "compare.log").exists()


def _check_scorecard(res: Path) -> None:
    """Every claim for every backend, and the verdicts that do not depend on a simulation."""
    cards = _read(res / "scorecard.csv")
    ids = {c.id for c in CLAIMS}
    assert ids <= {c["claim"] for c in cards}  # and the agreement stage's own rows
    for claim in CLAIMS:
        mine = [c for c in cards if c["claim"] == claim.id]
        assert {c["backend"] for c in mine} == {"analytic", "event", "sensor"}, claim.id
    assert {c["verdict"] for c in cards} <= {"PASS", "FAIL", "N/A"}
    by = {(c["claim"], c["panel"], c["backend"], c["variant"]): c for c in cards}
    # TINY sweeps no team of the paper's 10 and 15 robots: the minimum is not testable
    assert {c["verdict"] for c in cards if c["claim"] == "fig4-minimum"} == {"N/A"}
    # the model's own curves: T falls from 1 to 2 robots, and it is the reference
    assert by[("fig6-falls", "square", "analytic", "as_printed")]["verdict"] == "PASS"
    assert by[("fig6-eq2", "square", "analytic", "as_printed")]["verdict"] == "N/A"
    # each value is the one the tables hold
    fig6 = {
        (r["backend"], r["variant"], int(r["n_robots"])): r
        for r in _read(res / "tables" / "fig6.csv")
        if r["mean"]
    }
    event = by[("fig6-falls", "square", "event", "default")]
    if event["verdict"] != "N/A":
        one, two = fig6[("event", "default", 1)], fig6[("event", "default", 2)]
        ratio = float(two["mean"]) / float(one["mean"])
        assert float(event["value"]) == pytest.approx(ratio)
        # the claim is that T and its spread both fall (5.1)
        spread_falls = float(two["std"]) < float(one["std"])
        assert event["verdict"] == ("PASS" if ratio < 1 and spread_falls else "FAIL")
    fig5 = [
        r
        for r in _read(res / "tables" / "fig5.csv")
        if r["panel"] == "top-small" and r["metric"] == "mean_correct" and r["backend"] == "event"
    ]
    known = by[("fig5-below-known", "top-small", "event", "default")]
    assert float(known["value"]) == pytest.approx(float(fig5[0]["mean"]) / 4)  # P = 8 s, N_s = 4
    # TINY calibrates the square arena only: P_db (round arenas) is not measured
    assert by[("s41-pdb", "small", "sensor", "default")]["verdict"] == "N/A"
    if HAS_PYMUNK:
        rates = {r["rate"]: r for r in _read(res / "calibration" / "rates.csv")}
        p_s = by[("s51-ps", "square", "sensor", "default")]
        want = float(rates["p_s"]["measured"]) / float(rates["p_s"]["geometric"])
        assert float(p_s["value"]) == pytest.approx(want)
        assert p_s["verdict"] == ("PASS" if 1.1 <= want <= 1.3 else "FAIL")


def _dry_run(work: Path) -> str:
    proc = _snakemake(work, "-n")
    return proc.stdout + proc.stderr


def test_report_is_built(tiny_run):
    report = tiny_run / "results" / "tiny" / "report.html"
    _snakemake(tiny_run, "--report", str(report))
    assert "What the paper reported" in report.read_text()


def test_nothing_reruns_and_only_changed_points_do(tiny_run):
    assert "Nothing to be done" in _dry_run(tiny_run)
    # interrupted before one run point of figure 6 was written (so before its table, figure and
    # the comparison): exactly those jobs run again
    res = tiny_run / "results" / "tiny"
    victim = next(
        p
        for p in sorted((res / "runs/event").rglob("*.json"))
        if "global-square/n001-static" in str(p)
    )
    victim.unlink()
    for name in ("tables/fig6.csv", "tables/fig6_runs.csv", "figures/fig6.png", "figures/fig6.pdf"):
        (res / name).unlink()
    for name in ("comparison.csv", "comparison.md", "scorecard.csv"):
        (res / name).unlink()
    counts = _job_counts(_dry_run(tiny_run))
    assert counts["simulate_event"] == 1
    assert counts["table"] == 1
    assert counts["fig6"] == 1
    assert counts["compare"] == 1
    assert "analytic" not in counts
    assert "simulate_sensor" not in counts
    assert "fig4" not in counts
    # a changed sweep: only its new point runs (and what reads it)
    tiny = tiny_run / "config" / "tiny.yaml"
    tiny.write_text(
        tiny.read_text().replace("small_robots: [1, 2], big", "small_robots: [1, 2, 3], big")
    )
    counts = _job_counts(_dry_run(tiny_run))
    assert counts["simulate_event"] == 2  # the lost one and the new N_r = 3
    assert counts["table"] == 2  # figures 4 and 6
    assert counts["analytic"] == 1  # figure 4's sweep has a new point


def test_a_bad_config_stops_in_one_line(tmp_path):
    work = _workdir(tmp_path)
    proc = _snakemake(work, "-n", "--config", "figures={fig4: {runs: 0}}", check=False)
    assert proc.returncode != 0
    errors = [line for line in proc.stderr.splitlines() if "error" in line.lower()]
    assert len(errors) == 1
    assert errors[0].startswith("config error: figures.fig4.runs: '0' is not allowed")
    assert "Traceback" not in proc.stderr
    proc = _snakemake(work, "-n", "--config", "backends=[analytic,foo]", check=False)
    assert proc.returncode != 0
    assert "config error: backends.1: 'foo' is not allowed" in proc.stderr
    assert "Traceback" not in proc.stderr


def test_a_config_reading_reaches_every_job(tmp_path):
    work = _workdir(tmp_path)
    proc = _snakemake(work, "-n", "-p", "--config", "reading=spot")
    out = proc.stdout + proc.stderr
    # every figure's run job says so on its command line (the calibration's runs read it from
    # the backend's config file, results/<profile>/config.<backend>.yaml, as every job does)
    runs = [line for line in out.splitlines() if "swarmmap run" in line and "/runs/" in line]
    runs = [line for line in runs if "/calibration/" not in line]
    counts = _job_counts(out)
    simulated = ("simulate_event", "simulate_study", "simulate_sensor")
    assert len(runs) == sum(counts.get(rule, 0) for rule in simulated)
    assert all("--reading spot" in line for line in runs)
    proc = _snakemake(work, "-n", "--config", "reading=nope", check=False)
    assert proc.returncode != 0
    assert "config error: reading: 'nope' is not allowed; expected one of " in proc.stderr
    assert "literal" in proc.stderr  # the known presets are named
    assert "Traceback" not in proc.stderr


SUBMIT = """#!/usr/bin/env bash
# A local "cluster": every job script runs detached, in its own process; print its id.
script="${@: -1}"
echo "$script" >> "$(dirname "$0")/submitted.txt"
nohup bash "$script" > "$script.out" 2>&1 &
echo $!
"""


def test_jobs_are_self_contained_under_a_cluster_executor(tmp_path):
    pytest.importorskip("snakemake_executor_plugin_cluster_generic")
    work = _workdir(
        tmp_path,
        TINY.replace("fig6: {robots", "fig6: {backends: [analytic, event], ideal: false, robots"),
    )
    submit = tmp_path / "submit.sh"
    submit.write_text(SUBMIT)
    submit.chmod(0o755)
    target = "results/tiny/tables/fig6.csv"
    _snakemake(
        work,
        target,
        "--executor",
        "cluster-generic",
        "--cluster-generic-submit-cmd",
        str(submit),
        "--jobs",
        "4",
        "--latency-wait",
        "5",
        "--seconds-between-status-checks",
        "1",
    )
    submitted = (tmp_path / "submitted.txt").read_text().splitlines()
    # two event points, the analytic sweep and the table, each its own submitted process
    assert len(submitted) == 4
    assert len(set(submitted)) == 4
    rows = _read(work / target)
    assert {r["backend"] for r in rows} == {"analytic", "event"}
    assert {r["n_robots"] for r in rows} == {"1", "2"}
