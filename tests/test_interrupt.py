"""The pipeline interrupted, killed and fed corrupt results.

A small profile (figures 4 and 7 from the analytic and event backends, 9 jobs) runs in a copy
of the workflow (Snakefile, workflow/, config/) under a temporary folder, as ``make reproduce``
runs it (the workflow profile: rerun-incomplete). The tests show:

- SIGINT (Ctrl-C: the whole process group) or SIGKILL in the middle of the jobs, then a rerun,
  gives tables byte-identical to an uninterrupted run, and no result file present at any
  instant is half-written (each one passes :func:`swarmmap.run.results.read_result`);
- after SIGKILL, Snakemake's lock stays and a plain rerun refuses to start: ``make reproduce``
  removes a stale lock first (``python -m swarmmap.pipeline.paths stale-lock``);
- a truncated or hand-edited result is named in one line, moved aside and regenerated, and the
  tables come out as before;
- ``--cores 1`` and ``--cores 2`` give the same bytes;
- :func:`swarmmap.run.experiment.rerun_command` reruns a result alone, byte for byte.
"""

from __future__ import annotations

import json
import os
import re
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from _workflow_helpers import assert_regenerated
from swarmmap.pipeline.tables import analytic_results, read_table
from swarmmap.run.experiment import rerun_command
from swarmmap.run.results import read_result

pytestmark = [pytest.mark.workflow, pytest.mark.slow]

ROOT = Path(__file__).resolve().parents[1]
BIN = Path(sys.executable).parent
PROFILE = "interrupt"
CONFIG = """\
profile: interrupt
seed: 11
backends: [analytic, event]
pipeline: {split_replicas: []}
figures:
  fig4: {small_robots: [2], big_robots: [3], runs: 2, duration_s: null, ideal: false,
         analytic_variants: [as_printed]}
  fig7: {robots: [2], periods_s: [50], changes: 20, runs: 1, analytic_variants: [as_printed]}
"""
RESULTS = f"results/{PROFILE}"
TABLES = [f"{RESULTS}/tables/{f}{s}.csv" for f in ("fig4", "fig7") for s in ("", "_runs")]
N_RESULTS = 5  # 3 event jobs, 2 analytic sweeps


def workflow_copy(folder: Path) -> Path:
    folder.mkdir(parents=True, exist_ok=True)
    shutil.copy(ROOT / "Snakefile", folder)
    for sub in ("workflow", "config"):
        shutil.copytree(ROOT / sub, folder / sub, symlinks=True)
    (folder / "config" / f"{PROFILE}.yaml").write_text(CONFIG)
    return folder


def snakemake_argv(*extra: str, cores: int = 2) -> list[str]:
    # as the Makefile's reproduce: the workflow profile (rerun-incomplete), then the profile
    return [
        str(BIN / "snakemake"),
        *TABLES,
        "--workflow-profile",
        "workflow/profiles/default",
        "--cores",
        str(cores),
        *extra,
        "--configfile",
        f"config/{PROFILE}.yaml",
    ]


def snakemake(folder: Path, *extra: str, cores: int = 2) -> subprocess.CompletedProcess:
    return subprocess.run(
        snakemake_argv(*extra, cores=cores),
        cwd=folder,
        capture_output=True,
        text=True,
        timeout=600,
    )


def tables_of(folder: Path) -> dict[str, bytes]:
    return {t: (folder / t).read_bytes() for t in TABLES}


def result_files(folder: Path) -> list[Path]:
    """Every result file present now. Interrupted, Snakemake can remove the empty output folder of
    a job it stops, so a folder may vanish while it is listed: it held no result."""
    root = folder / RESULTS
    files: list[Path] = []
    for sub in ("runs", "analytic"):
        try:
            files += (root / sub).rglob("*.json")
        except FileNotFoundError:
            continue
    return sorted(files)


def scan(folder: Path) -> int:
    """Read back every result and table present now: none may be half-written."""
    files = result_files(folder)
    for path in files:
        if path.parent.name == "analytic":
            analytic_results(path)
        else:
            read_result(path)
    for table in TABLES:
        if (folder / table).exists():
            read_table(folder / table)
    return len(files)


def watched(folder: Path, sig: int | None = None) -> tuple[int, int, int]:
    """Run the pipeline while reading back every result and table present every 50 ms; with
    ``sig``, send it to the pipeline's process group once the first result is written.

    Returns (results when signalled, scans, files read in all scans).
    """
    proc = subprocess.Popen(
        snakemake_argv(),
        cwd=folder,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        text=True,
        start_new_session=True,  # its own group: the signal reaches snakemake and its jobs
        # as from a terminal: a shell's background job would inherit SIGINT ignored
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL),
    )
    scans = reads = at_signal = 0
    deadline = time.monotonic() + 300
    try:
        while time.monotonic() < deadline and proc.poll() is None:
            present = scan(folder)
            scans, reads = scans + 1, reads + present
            if sig is not None and present and not at_signal:
                at_signal = present
                os.killpg(proc.pid, sig)
            time.sleep(0.05)
        _, err = proc.communicate(timeout=120)
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait()
    reads += scan(folder)
    if sig is None:
        assert proc.returncode == 0, err[-3000:]
    else:
        assert at_signal, "the pipeline ended before the first result was written"
        assert proc.returncode != 0  # stopped by the signal, not finished
        assert scan(folder) < N_RESULTS
    return at_signal, scans, reads


@pytest.fixture(scope="module")
def baseline(tmp_path_factory):
    folder = workflow_copy(tmp_path_factory.mktemp("baseline"))
    _, scans, reads = watched(folder)
    assert scan(folder) == N_RESULTS
    print(f"uninterrupted run: {scans} scans read {reads} result files back, all whole")
    return folder, tables_of(folder)


def test_sigint_in_the_middle_then_rerun_gives_the_same_tables(baseline, tmp_path):
    _, want = baseline
    folder = workflow_copy(tmp_path / "sigint")
    at_signal, _, _ = watched(folder, signal.SIGINT)
    assert at_signal < N_RESULTS  # cut short in the middle of the jobs
    scan(folder)  # what is left is whole
    assert not list((folder / RESULTS).rglob(".*.tmp"))  # SIGINT: the writers cleaned up
    again = snakemake(folder)
    assert again.returncode == 0, again.stderr[-3000:]
    assert tables_of(folder) == want


def test_sigkill_in_the_middle_then_reproduce_recovers(baseline, tmp_path):
    _, want = baseline
    folder = workflow_copy(tmp_path / "sigkill")
    at_signal, _, _ = watched(folder, signal.SIGKILL)
    assert at_signal < N_RESULTS
    scan(folder)  # written atomically: a killed writer leaves at most a hidden temp file
    # Snakemake's lock stays after SIGKILL: a plain rerun refuses to start
    locked = snakemake(folder)
    assert locked.returncode != 0
    assert "LockException" in locked.stdout + locked.stderr
    # make reproduce: the lock is stale (no snakemake works there), so it unlocks, then resumes
    stale = subprocess.run(
        [sys.executable, "-m", "swarmmap.pipeline.paths", "stale-lock"], cwd=folder, check=False
    )
    assert stale.returncode == 0
    unlock = subprocess.run(
        [str(BIN / "snakemake"), "--unlock", "--configfile", f"config/{PROFILE}.yaml"],
        cwd=folder,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert unlock.returncode == 0, unlock.stderr[-2000:]
    again = snakemake(folder)
    assert again.returncode == 0, again.stderr[-3000:]
    assert tables_of(folder) == want
    assert scan(folder) == N_RESULTS


def test_no_stale_lock_while_snakemake_works(baseline):
    folder, _ = baseline
    assert not list((folder / ".snakemake" / "locks").glob("*.lock"))
    check = subprocess.run(
        [sys.executable, "-m", "swarmmap.pipeline.paths", "stale-lock"], cwd=folder
    )
    assert check.returncode == 1


def test_corrupt_results_are_named_moved_aside_and_regenerated(baseline, tmp_path):
    base, want = baseline
    folder = tmp_path / "corrupt"
    shutil.copytree(base, folder, symlinks=True)
    runs = [p for p in result_files(folder) if p.parent.name != "analytic"]
    truncated, edited = runs[0], runs[-1]
    analytic = folder / RESULTS / "analytic" / "fig4.json"
    originals = {p: p.read_bytes() for p in (truncated, edited, analytic)}
    truncated.write_bytes(originals[truncated][: len(originals[truncated]) // 2])
    data = json.loads(originals[edited])
    data["mean_correct"] += 0.5  # a plausible number, but not what the series gives
    edited.write_text(json.dumps(data, indent=1, sort_keys=True) + "\n")
    analytic.write_bytes(originals[analytic][:-100])
    again = snakemake(folder)
    assert again.returncode == 0, again.stderr[-3000:]
    named = assert_regenerated(folder, again.stderr, originals)
    assert "not JSON" in " ".join(named)
    assert "mean_correct" in " ".join(named)
    assert tables_of(folder) == want


# A fault injected where the race lies: inside the job that reads a result, after Snakemake has
# checked that its inputs exist, just before the result is read. A job a killed run left running
# can do this to a result the rerun's DAG counted on. The injection is a sitecustomize module on
# the jobs' PYTHONPATH that wraps Path.read_text in the table job's process only.
INJECT = """\
import os, pathlib, sys

victim, fault = os.environ["SWARMMAP_FAULT_PATH"], os.environ["SWARMMAP_FAULT"]
if sys.argv and sys.argv[0].endswith(".table.py"):
    real = pathlib.Path.read_text

    def read_text(self, *args, **kwargs):
        if os.path.abspath(self) == victim and os.path.exists(victim):
            if fault == "vanished":
                os.remove(victim)
            else:
                os.truncate(victim, 100)
        return real(self, *args, **kwargs)

    pathlib.Path.read_text = read_text
"""


def _unversioned(data: bytes) -> bytes:
    """A result without its version string (the commit the test runs from may have moved)."""
    return re.sub(rb'"version": ?"[^"]*"', b"", data)


@pytest.mark.parametrize("fault", ["vanished", "cut short"])
def test_a_result_lost_while_its_table_is_made_fails_in_one_line_then_regenerates(
    baseline, tmp_path, fault
):
    base, want = baseline
    folder = tmp_path / fault.replace(" ", "-")
    shutil.copytree(base, folder, symlinks=True)
    for table in TABLES:  # the tables must be made again, from the results
        (folder / table).unlink()
    victim = next(p for p in result_files(folder) if p.parent.name != "analytic")
    good = victim.read_bytes()
    rel = str(victim.relative_to(folder))
    hook = tmp_path / "hook"
    hook.mkdir()
    (hook / "sitecustomize.py").write_text(INJECT)
    path = os.pathsep.join(p for p in (str(hook), os.environ.get("PYTHONPATH", "")) if p)
    env = {**os.environ, "PYTHONPATH": path, "SWARMMAP_FAULT_PATH": str(victim)}
    hit = subprocess.run(
        snakemake_argv(),
        cwd=folder,
        env={**env, "SWARMMAP_FAULT": fault},
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert hit.returncode != 0
    assert "Traceback" not in hit.stderr, hit.stderr[-3000:]
    named = {line for line in hit.stderr.splitlines() if line.startswith(f"swarmmap: {rel}: ")}
    assert len(named) == 1, hit.stderr[-3000:]  # one line (Snakemake shows the log again)
    line = named.pop()
    assert "corrupt result" in line
    assert ("unreadable" if fault == "vanished" else "not JSON") in line
    logs = [p.read_text() for p in (folder / RESULTS / "logs" / "tables").glob("*.log")]
    failed = [text for text in logs if rel in text]
    assert failed == [line + "\n"]  # the job's log: that one line, no traceback
    assert Path(f"{victim}.corrupt").exists() == (fault == "cut short")
    again = snakemake(folder)  # no fault now
    assert again.returncode == 0, again.stderr[-3000:]
    assert _unversioned(victim.read_bytes()) == _unversioned(good)  # regenerated
    assert tables_of(folder) == want


def test_one_and_two_cores_give_the_same_bytes(baseline, tmp_path):
    base, want = baseline
    folder = workflow_copy(tmp_path / "one-core")
    done = snakemake(folder, cores=1)
    assert done.returncode == 0, done.stderr[-3000:]
    assert tables_of(folder) == want
    for path in result_files(base):
        assert (folder / path.relative_to(base)).read_bytes() == path.read_bytes()


def test_rerun_command_reproduces_a_result_alone(baseline, tmp_path, monkeypatch):
    base, _ = baseline
    monkeypatch.chdir(base)  # the command names the run config as the pipeline does
    config = f"{RESULTS}/config.event.yaml"
    runs = [p for p in result_files(base) if p.parent.name != "analytic"]
    batch = next(p for p in runs if read_result(p)["format"] == "swarmmap-batch/2")
    single = next(p for p in runs if read_result(p)["format"] == "swarmmap-run/2")
    env = {**os.environ, "PATH": f"{BIN}{os.pathsep}{os.environ.get('PATH', '')}"}
    for path in (batch, single):
        out = tmp_path / f"{path.stem}.json"
        command = rerun_command(read_result(path), config, out=str(out))
        assert command.startswith("swarmmap run --backend event ")
        done = subprocess.run(
            command, shell=True, cwd=base, env=env, capture_output=True, text=True, timeout=120
        )
        assert done.returncode == 0, done.stderr
        assert out.read_bytes() == path.read_bytes()
    # printed by swarmmap rerun too, from the file alone
    shown = subprocess.run(
        [sys.executable, "-m", "swarmmap", "rerun", str(single), config],
        cwd=base,
        capture_output=True,
        text=True,
        check=True,
    )
    assert shown.stdout.strip() == rerun_command(read_result(single), config)
