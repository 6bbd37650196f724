"""The rules beyond the paper in the Snakemake DAG (dry runs, a few seconds each; ``workflow``)."""

from __future__ import annotations

import importlib.util
import re
import subprocess
from pathlib import Path

import pytest

from _workflow_helpers import snakemake, workdir

pytestmark = [pytest.mark.workflow, pytest.mark.slow]

HAS_PYMUNK = importlib.util.find_spec("pymunk") is not None

CONFIG = """
profile: tiny
seed: 3
backends: {backends}
pipeline: {{split_replicas: []}}
figures:
  fig4: {{backends: [analytic, event], small_robots: [1], big_robots: [1], runs: 1}}
  fig5: {{backends: [analytic, event]}}
  fig6: {{robots: [1, 2], runs: 1}}
  fig7: {{backends: [analytic, event]}}
beyond:
  calibration: {{square_robots: [1, 2], runs: 1, duration_s: 30}}
  boundaries: {{arenas: [square], comms: [global], max_robots: 2, n_periods: 3,
               event_robots: [2], event_n_periods: 2, event_runs: 1, event_changes: 2,
               burn_in_periods: 1}}
"""


def _dry_run(tmp_path: Path, backends: str) -> subprocess.CompletedProcess:
    workdir(tmp_path, "tiny", CONFIG.format(backends=backends))
    return snakemake(tmp_path, "tiny", "-n", timeout=120)


def _counts(text: str) -> dict[str, int]:
    stats = text.split("Job stats:", 1)[-1].split("\n\n", 1)[0]
    out = {}
    for line in stats.splitlines():
        m = re.fullmatch(r"(\w+)\s+(\d+)", line.strip())
        if m and m.group(1) != "total":
            out[m.group(1)] = int(m.group(2))
    return out


@pytest.mark.skipif(not HAS_PYMUNK, reason="the calibration needs the sensor backend")
def test_calibration_runs_only_for_figures_that_draw_the_sensor(tmp_path):
    proc = _dry_run(tmp_path, "[analytic, event, sensor]")
    counts = _counts(proc.stdout)
    # figure 4 draws no sensor here: only the square arena (figure 6) is measured, at 2 sizes
    assert counts["calibration_measure"] == 2
    assert counts["calibration_figure"] == 1
    # every calibrated event point is a job of its own (figure 6's two team sizes)
    assert counts["calibration_run"] == 2
    for rule in (
        "calibration_rates",
        "calibration_summary",
        "hierarchy",
        "boundaries_table",
        "boundaries",
    ):
        assert counts[rule] == 1, rule
    for rule in ("optimal_team_table", "optimal_team", "sensitivity"):
        assert counts[rule] == 1, rule
    assert "calibration skipped" not in proc.stderr


def _job_inputs(text: str, rule: str, field: str = "input") -> list[str]:
    """The input files (or ``field``'s) of each job of ``rule`` in a dry run's listing."""
    blocks = re.findall(rf"^rule {rule}:\n((?:    .*\n)+)", text, flags=re.M)
    return [re.search(rf"{field}: (.*)", b).group(1) for b in blocks]


@pytest.mark.skipif(not HAS_PYMUNK, reason="the calibration needs the sensor backend")
def test_the_calibrated_rows_stay_in_their_own_tables(tmp_path):
    """Figure 6's table is made from its own runs only; its figure, the comparison and the
    calibration's summary read the calibrated table beside it."""
    proc = _dry_run(tmp_path, "[analytic, event, sensor]")
    calibrated = "calibration/tables/fig6.csv"
    tables = _job_inputs(proc.stdout, "table")
    assert tables
    assert not any("calibration/" in t for t in tables)
    (fig6,) = _job_inputs(proc.stdout, "fig6")
    assert fig6.split(", ") == ["results/tiny/tables/fig6.csv", f"results/tiny/{calibrated}"]
    for rule in ("compare", "calibration_summary"):
        (inputs,) = _job_inputs(proc.stdout, rule)
        assert f"results/tiny/tables/fig6.csv, results/tiny/{calibrated}" in inputs, rule


def test_the_studies_event_points_are_jobs_of_their_own(tmp_path):
    """boundaries' coarse grid (1 team size x 2 periods) and the optimum's team sizes run as
    jobs of rule simulate_study (which a cluster profile groups), each writing its own result
    under runs/event/<study>/; the figures' event runs stay jobs of simulate_event."""
    proc = _dry_run(tmp_path, "[analytic, event]")
    boundaries = set(re.findall(r"runs/event/boundaries/\S+\.json", proc.stdout))
    optimum = set(re.findall(r"runs/event/optimum/\S+\.json", proc.stdout))
    assert len(boundaries) == 2
    assert optimum
    assert all("global-" in p for p in optimum)
    studies = _job_inputs(proc.stdout, "simulate_study", "output")
    figures = _job_inputs(proc.stdout, "simulate_event", "output")
    assert sorted(studies) == sorted(f"results/tiny/{p}" for p in boundaries | optimum)
    assert figures
    assert not any(re.search(r"runs/event/(boundaries|optimum)/", p) for p in figures)
    assert _counts(proc.stdout)["simulate_study"] == len(studies)


def test_without_the_sensor_backend_calibration_is_skipped_in_one_line(tmp_path):
    proc = _dry_run(tmp_path, "[analytic, event]")
    counts = _counts(proc.stdout)
    assert not any(rule.startswith("calibration") for rule in counts)
    assert counts["boundaries_table"] == 1
    lines = [line for line in proc.stderr.splitlines() if "calibration skipped" in line]
    assert len(lines) == 1
