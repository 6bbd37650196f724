"""A corrupt calibrated result is named, moved aside and regenerated before the DAG is built.

The smallest profile that calibrates: figure 6 draws the sensor backend in the square arena
(figures 4, 5 and 7 do not), so the calibration measures one sensor point (2 robots, one 30 s
run) and runs figure 6's two calibrated event points. The targets are figure 6's calibrated
tables (6 jobs, about 20 s on 2 cores). Every calibrated event result is read back against
the spec its arena's overlay gives (``workflow/rules/beyond_common.smk``): a result whose
``spec.ideal`` was flipped, or that was cut short, would otherwise be tabulated, since its
table is newer than it.
"""

from __future__ import annotations

import json
import subprocess
from pathlib import Path

import pytest

from _workflow_helpers import assert_regenerated, snakemake, workdir

pytest.importorskip("pymunk")

pytestmark = [pytest.mark.workflow, pytest.mark.sensor]

CONFIG = """\
profile: calcheck
seed: 5
backends: [analytic, event, sensor]
pipeline: {split_replicas: []}
figures:
  fig4: {backends: [analytic, event], small_robots: [1], big_robots: [1], runs: 1}
  fig5: {backends: [analytic, event]}
  fig7: {backends: [analytic, event]}
  fig6: {robots: [1, 2], runs: 2, duration_s: null}
beyond:
  calibration: {square_robots: [2], runs: 1, duration_s: 30}
"""
CAL = "results/calcheck/calibration"
TABLES = [f"{CAL}/tables/fig6.csv", f"{CAL}/tables/fig6_runs.csv"]


def _snakemake(work: Path, *args: str) -> subprocess.CompletedProcess:
    return snakemake(work, "calcheck", *TABLES, "--cores", "2", *args)


def test_a_corrupt_calibrated_result_is_moved_aside_and_regenerated(tmp_path):
    workdir(tmp_path, "calcheck", CONFIG)
    _snakemake(tmp_path)
    tables = {t: (tmp_path / t).read_bytes() for t in TABLES}
    runs = sorted((tmp_path / CAL / "runs" / "event" / "fig6").rglob("*.json"))
    assert len(runs) == 2
    flipped, truncated = runs
    originals = {p: p.read_bytes() for p in runs}
    data = json.loads(originals[flipped])
    data["spec"]["ideal"] = not data["spec"]["ideal"]  # a run of the other mode
    flipped.write_text(json.dumps(data, sort_keys=True, separators=(",", ":")))
    truncated.write_bytes(originals[truncated][: len(originals[truncated]) // 2])

    dry = _snakemake(tmp_path, "-n")  # a dry run touches nothing
    assert "corrupt result" not in dry.stderr
    assert not list((tmp_path / CAL).rglob("*.corrupt"))

    again = _snakemake(tmp_path)
    named = assert_regenerated(tmp_path, again.stderr, originals)
    assert "spec.ideal is" in " ".join(named)
    assert "not JSON" in " ".join(named)
    assert {t: (tmp_path / t).read_bytes() for t in TABLES} == tables
