"""Where the pipeline puts everything: the results layout of one profile (docs/pipeline.md).

Every path the Snakefile, the adapter scripts and the docs use is built here, once; a rule
passes wildcard patterns (``Layout.table("{figure}")``) and concrete paths through the same
methods. Nothing reads a value back out of a path: values travel in the rules' params.

``python -m swarmmap.pipeline.paths report CONFIG`` prints the HTML report's path for a profile
(the Makefile's ``reproduce`` target uses it); ``python -m swarmmap.pipeline.paths stale-lock``
exits 0 when a killed run left Snakemake's lock here (the Makefile then unlocks before resuming).
"""

from __future__ import annotations

import contextlib
import itertools
import os
import sys
import traceback
from collections.abc import Iterator, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

__all__ = [
    "FIGURES",
    "Layout",
    "job_log",
    "layout_for",
    "orphan_jobs",
    "put_cli_on_path",
    "stale_lock",
]

FIGURES = ("fig4", "fig5", "fig6", "fig7", "fig8")


@dataclass(frozen=True)
class Layout:
    """The files of one profile under ``results/<profile>/``.

    Parameters
    ----------
    root
        The profile's folder, ``results/<profile>`` (relative to the workflow's directory).
    """

    root: str

    def resolved_config(self) -> str:
        """The whole validated config, defaults filled in (written beside the results)."""
        return f"{self.root}/config.resolved.yaml"

    def run_config(self, backend: str) -> str:
        """The config sections a backend's runs depend on (not the sweeps, not the others')."""
        return f"{self.root}/config.{backend}.yaml"

    def run(self, backend: str, key: str) -> str:
        """A simulated run point's result (one batch, or one replica)."""
        return f"{self.root}/runs/{backend}/{key}.json"

    def analytic(self, figure: str) -> str:
        """A figure's whole analytic sweep in one JSON."""
        return f"{self.root}/analytic/{figure}.json"

    def table(self, figure: str) -> str:
        """The figure's tidy table (docs/architecture.md, the tidy-table contract)."""
        return f"{self.root}/tables/{figure}.csv"

    def runs_table(self, figure: str) -> str:
        """The per-run values behind the figure's means (for the comparison's tests)."""
        return f"{self.root}/tables/{figure}_runs.csv"

    def figure(self, figure: str, ext: str) -> str:
        return f"{self.root}/figures/{figure}.{ext}"

    def comparison_csv(self) -> str:
        return f"{self.root}/comparison.csv"

    def comparison_md(self) -> str:
        return f"{self.root}/comparison.md"

    def scorecard_csv(self) -> str:
        return f"{self.root}/scorecard.csv"

    def provenance(self) -> str:
        """What made the results: commit, packages, platform, reading, config digest."""
        return f"{self.root}/provenance.yaml"

    def front_page(self) -> str:
        """The HTML report's first page (reStructuredText, made from the results)."""
        return f"{self.root}/report/front.rst"

    def overview(self) -> str:
        """The report's overview page, linked from its first page (HTML)."""
        return f"{self.root}/report/overview.html"

    def report(self) -> str:
        return f"{self.root}/report.html"

    def checked(self) -> str:
        """The (size, mtime) of the results found sound (``results.quarantine_corrupt``)."""
        return f"{self.root}/.checked.json"

    def study_points(self) -> str:
        """The studies' event points, kept for the next reading of the workflow
        (``studies.event_plan``)."""
        return f"{self.root}/.study_points.json"

    def log(self, *parts: str) -> str:
        return f"{self.root}/logs/" + "/".join(parts) + ".log"

    def benchmark(self, *parts: str) -> str:
        """A job's measured wall and CPU time (Snakemake's ``benchmark:``; docs/pipeline.md)."""
        return f"{self.root}/benchmarks/" + "/".join(parts) + ".tsv"


def layout_for(config: Mapping[str, Any]) -> Layout:
    """The layout of a validated config's profile."""
    return Layout(f"results/{config['profile']}")


@contextlib.contextmanager
def job_log(path: str) -> Iterator[None]:
    """Send a job's stderr, and the traceback of anything it raises, to its log file.

    A swarmmap error fails the job with one line instead, in the log and on stderr (exit 1).
    For an input result that cannot be read, or no longer exists, although the pipeline checked
    every result before building its plan (:func:`swarmmap.run.results.set_aside`: a file that
    changed or vanished since, e.g. written over by a job a killed run left running), that line
    names the file and it is moved aside, so that the next run regenerates it.
    """
    from swarmmap.errors import SwarmmapError
    from swarmmap.run.results import CorruptResultError, set_aside

    with open(path, "w") as log:
        try:
            with contextlib.redirect_stderr(log):
                yield
            return
        except CorruptResultError as exc:
            line = set_aside(exc.path, exc.problem) + "; rerun the pipeline to regenerate it"
        except SwarmmapError as exc:
            line = f"swarmmap: error: {exc}"
        except BaseException:
            traceback.print_exc(file=log)
            raise
        print(line, file=log)
    raise SystemExit(line)


def put_cli_on_path() -> None:
    """Put this interpreter's scripts folder (its ``swarmmap`` command) first on ``PATH``.

    The rules call ``swarmmap``; Snakemake started as ``.venv/bin/snakemake`` from an
    unactivated shell would not find it. Shell jobs inherit the variable; a job under
    ``--software-deployment-method conda`` puts its environment's folder before it.
    """
    scripts = os.path.dirname(sys.executable)
    path = os.environ.get("PATH", "")
    if path.split(os.pathsep)[:1] != [scripts]:
        os.environ["PATH"] = os.pathsep.join([scripts, path]) if path else scripts


def stale_lock(workdir: str | os.PathLike[str] = ".") -> bool:
    """Whether Snakemake's lock in ``workdir`` was left by a run killed by SIGKILL or a power
    loss: lock files exist and no snakemake process works in that folder.

    The processes are listed with psutil (Linux, macOS, Windows); a process whose command line
    or working directory cannot be read (another user's) is skipped.
    """
    root = Path(workdir).resolve()
    if not any((root / ".snakemake" / "locks").glob("*.lock")):
        return False
    return not any(where == root for where in _snakemake_dirs())


def orphan_jobs(workdir: str | os.PathLike[str] = ".") -> list[Any]:
    """The ``swarmmap`` jobs still running in ``workdir`` (psutil processes): after a killed
    snakemake its jobs run on as orphans, each writing its result atomically. A rerun that
    started beside them would run their points twice, so the Makefile waits for them."""
    root = Path(workdir).resolve()
    return [proc for proc, where in _processes(_is_swarmmap) if where == root]


def _snakemake_dirs() -> Iterator[Path]:
    """The folder each running snakemake works in (its ``--directory``, else its cwd)."""
    for _, where in _processes(_is_snakemake):
        yield where


def _processes(named) -> Iterator[tuple[Any, Path]]:
    """(process, the folder it works in: its ``--directory``, else its cwd) for every live
    process whose program (one of its first three arguments) ``named`` accepts."""
    import psutil  # imported here: only the Makefile's stale-lock check needs it

    me = os.getpid()
    for proc in psutil.process_iter(["pid", "cmdline", "cwd", "status"]):
        info = proc.info
        argv, cwd = info.get("cmdline"), info.get("cwd")
        if info["pid"] == me or not argv or not cwd or info["status"] == psutil.STATUS_ZOMBIE:
            continue
        if not any(named(a) for a in argv[:3]):
            continue
        where = Path(cwd).resolve()
        for flag, value in itertools.pairwise([*argv, ""]):  # the last flag may be --directory=
            if flag in ("-d", "--directory"):
                where = (Path(cwd) / value).resolve()
            elif flag.startswith("--directory="):
                where = (Path(cwd) / flag.partition("=")[2]).resolve()
        yield proc, where


def _is_swarmmap(arg: str) -> bool:
    return os.path.basename(arg).lower() in ("swarmmap", "swarmmap.exe")


def _is_snakemake(arg: str) -> bool:
    """``snakemake``, ``/path/snakemake`` or ``snakemake.exe`` (Windows' launcher)."""
    name = os.path.basename(arg).lower()
    return name in ("snakemake", "snakemake.exe")


def _main(argv: list[str]) -> int:
    from swarmmap.config import load_config
    from swarmmap.errors import SwarmmapError

    if argv[:1] == ["stale-lock"] and len(argv) <= 2:
        # exit 0: a killed run's lock is left here (the Makefile then unlocks), once the jobs
        # it left running have ended; 1: none
        workdir = argv[1] if len(argv) == 2 else "."
        if not stale_lock(workdir):
            return 1
        orphans = orphan_jobs(workdir)
        if orphans:
            import psutil

            print(
                f"swarmmap: waiting for {len(orphans)} job(s) a killed snakemake left running",
                file=sys.stderr,
            )
            psutil.wait_procs(orphans)
        return 0
    if len(argv) != 2 or argv[0] != "report":
        print(
            "usage: python -m swarmmap.pipeline.paths report CONFIG | stale-lock [DIR]",
            file=sys.stderr,
        )
        return 2
    try:
        print(layout_for(load_config(argv[1])).report())
    except SwarmmapError as exc:
        print(f"swarmmap.pipeline.paths: error: {exc}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(_main(sys.argv[1:]))
