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
import os
import subprocess
import sys
from pathlib import Path

import pytest

pytest.importorskip("pymunk")

pytestmark = [pytest.mark.workflow, pytest.mark.sensor]

ROOT = Path(__file__).resolve().parents[1]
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
    cmd = [
        sys.executable,
        "-m",
        "snakemake",
        "--snakefile",
        str(ROOT / "Snakefile"),
        "--directory",
        str(work),
        *TABLES,
        "--cores",
        "2",
        *args,
        "--configfile",
        str(work / "config" / "calcheck.yaml"),
    ]
    proc = subprocess.run(
        cmd, capture_output=True, text=True, cwd=work, env=dict(os.environ), timeout=300
    )
    assert proc.returncode == 0, proc.stderr[-3000:]
    return proc


def test_a_corrupt_calibrated_result_is_moved_aside_and_regenerated(tmp_path):
    (tmp_path / "config").mkdir()
    (tmp_path / "config" / "config.yaml").write_bytes(
        (ROOT / "config" / "config.yaml").read_bytes()
    )
    (tmp_path / "config" / "calcheck.yaml").write_text(CONFIG)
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
    named = [line for line in again.stderr.splitlines() if "corrupt result" in line]
    assert len(named) == 2, again.stderr[-3000:]
    for path in runs:
        rel = str(path.relative_to(tmp_path))
        assert any(line.startswith(f"swarmmap: {rel}: corrupt result (") for line in named)
        assert path.read_bytes() == originals[path]  # regenerated, byte for byte
        assert Path(f"{path}.corrupt").exists()  # the bad copy kept for a look
    assert "spec.ideal is" in " ".join(named)
    assert "not JSON" in " ".join(named)
    assert {t: (tmp_path / t).read_bytes() for t in TABLES} == tables
