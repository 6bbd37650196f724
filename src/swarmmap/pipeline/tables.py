"""Results JSON -> the figures' tidy tables (docs/architecture.md, the run contract).

Two tables per figure:

``tables/figN.csv``
    The figure's tidy table, one row per (panel, backend, variant, point, metric[, time]):
    columns :data:`TABLE_COLUMNS`. ``mean``/``std`` are over the simulated runs (``std`` with
    ddof = 1, empty for fewer than two values); for the analytic backend they are the model's
    mean and standard deviation and ``n_runs`` is empty. Learning times average the runs that
    learned (``n_runs``); the others are censored (``n_censored``: not learned within the run).
    Time-series panels (figure 5 bottom, figure 8) hold replica 0 along the run, as the paper
    draws one run.
``tables/figN_runs.csv``
    The per-run values behind those means (columns :data:`RUNS_COLUMNS`), which the comparison's
    Welch and Kolmogorov-Smirnov tests need, the metrics the panel shows: ``learning_time_s``
    (empty when censored) in learning-time panels, ``mean_correct`` and ``mean_incorrect`` in the
    others and, in time-series panels, also ``fluctuation_correct``,
    the standard deviation along the run of the database's correct count after
    ``burn_in_periods`` periods (section 5.2). Analytic rows carry the model's value with an
    empty ``replica``.

Metric names: ``learning_time_s``, ``mean_correct``, ``mean_incorrect`` (means over a run),
``correct``, ``incorrect`` (along a run); for the sensor backend also
``learning_time_steps_s``, its learning times counted in whole model steps
(:func:`whole_steps`), the clock on which the event backend and the model count theirs.
"""

from __future__ import annotations

import csv
import json
import math
from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from swarmmap.pipeline.sweeps import AnalyticPoint, FigurePlan, Panel, RunJob, SimPoint, jobs_of
from swarmmap.run.io import open_atomic
from swarmmap.run.results import read_result

__all__ = [
    "ANALYTIC_FORMAT",
    "RUNS_COLUMNS",
    "TABLE_COLUMNS",
    "analytic_results",
    "analytic_sweep_dict",
    "figure_jobs",
    "figure_tables",
    "fluctuation",
    "point_runs",
    "read_table",
    "write_figure_tables",
    "write_table",
]

TABLE_COLUMNS = (
    "figure",
    "panel",
    "backend",
    "variant",
    "comm",
    "arena",
    "n_robots",
    "period_s",
    "time_s",
    "metric",
    "mean",
    "std",
    "n_runs",
    "n_censored",
)
RUNS_COLUMNS = (
    "figure",
    "panel",
    "backend",
    "variant",
    "comm",
    "arena",
    "n_robots",
    "period_s",
    "replica",
    "metric",
    "value",
)
ANALYTIC_FORMAT = "swarmmap-analytic-sweep/1"
_NUMERIC = {
    "n_robots",
    "period_s",
    "time_s",
    "mean",
    "std",
    "n_runs",
    "n_censored",
    "replica",
    "value",
}


def analytic_results(path: str | Path) -> dict[AnalyticPoint, dict[str, Any]]:
    """The analytic sweep file of a figure, as {point: model result}."""
    with open(path) as fh:
        data = json.load(fh)
    if data.get("format") != ANALYTIC_FORMAT:
        raise ValueError(f"{path}: not an analytic sweep ({data.get('format')!r})")
    out = {}
    for entry in data["points"]:
        p = dict(entry["point"])
        p["overrides"] = tuple(p["overrides"])
        out[AnalyticPoint(**p)] = entry["result"]
    return out


def fluctuation(run: Mapping[str, Any], burn_in_s: float) -> float | None:
    """Standard deviation (ddof = 0) of the correct count along a run, samples at t >= burn-in.

    The regular samples weigh every instant equally, so this is the time-weighted spread of the
    database's correct count around its own mean: the "fluctuations of the learning" of
    section 5.2. None when fewer than two samples lie after the burn-in.
    """
    samples = run["samples"]
    c = np.asarray(samples["correct"], dtype=float)
    t = np.arange(c.size) * samples["dt_s"]
    c = c[t >= burn_in_s - 1e-9]
    return float(np.std(c)) if c.size >= 2 else None


STEPS_METRIC = "learning_time_steps_s"
"""The sensor backend's learning time counted in whole model steps (:func:`whole_steps`)."""


def whole_steps(t: float, step_s: float) -> float:
    """A time counted in whole model steps: the end of the step it falls in (step k is the
    time (k - 1, k] step_s). The event backend and the model know a learning time only to its
    step (section 3.1: T is a number of steps times the step), the sensor backend to its control
    cycle; counted alike, the sensor's is on average half a step later."""
    return math.ceil(t / step_s - 1e-9) * step_s


def _stats(values: Sequence[float]) -> tuple[float | None, float | None]:
    if not values:
        return None, None
    mean = float(np.mean(values))
    std = float(np.std(values, ddof=1)) if len(values) > 1 else None
    return mean, std


class _Rows:
    def __init__(self, figure: str) -> None:
        self.figure = figure
        self.table: list[dict[str, Any]] = []
        self.runs: list[dict[str, Any]] = []

    def base(self, panel: Panel, backend: str, variant: str, n: int, period: float | None):
        return {
            "figure": self.figure,
            "panel": panel.name,
            "backend": backend,
            "variant": variant,
            "comm": panel.comm,
            "arena": panel.arena,
            "n_robots": n,
            "period_s": period,
        }

    def add(self, base: Mapping[str, Any], metric: str, mean, std, n_runs, n_censored=None, t=None):
        self.table.append(
            {
                **base,
                "time_s": t,
                "metric": metric,
                "mean": mean,
                "std": std,
                "n_runs": n_runs,
                "n_censored": n_censored,
            }
        )

    def add_run(self, base: Mapping[str, Any], replica: int | None, metric: str, value) -> None:
        self.runs.append({**base, "replica": replica, "metric": metric, "value": value})


def _sim_rows(rows: _Rows, panel: Panel, point: SimPoint, runs: list[dict], burn_in: float):
    base = rows.base(panel, point.backend, point.variant, point.n_robots, point.period_s)
    if panel.kind == "learning_time":
        times = [r["learning_time_s"] for r in runs if r["learning_time_s"] is not None]
        mean, std = _stats(times)
        rows.add(base, "learning_time_s", mean, std, len(times), len(runs) - len(times))
        if point.backend == "sensor":
            whole = [whole_steps(t, runs[0]["step_s"]) for t in times]  # one step a point
            mean, std = _stats(whole)
            rows.add(base, STEPS_METRIC, mean, std, len(whole), len(runs) - len(whole))
    elif panel.kind == "means":
        for metric in ("mean_correct", "mean_incorrect"):
            mean, std = _stats([r[metric] for r in runs])
            rows.add(base, metric, mean, std, len(runs), 0)
    else:
        first = runs[0]["samples"]
        for k, (c, i) in enumerate(zip(first["correct"], first["incorrect"], strict=True)):
            t = k * first["dt_s"]
            rows.add(base, "correct", float(c), None, 1, 0, t)
            rows.add(base, "incorrect", float(i), None, 1, 0, t)
    burn_in_s = burn_in * (point.period_s or 0.0)
    for k, r in enumerate(runs):
        if panel.kind == "learning_time":
            rows.add_run(base, k, "learning_time_s", r["learning_time_s"])
            continue
        rows.add_run(base, k, "mean_correct", r["mean_correct"])
        rows.add_run(base, k, "mean_incorrect", r["mean_incorrect"])
        if panel.kind == "series":
            rows.add_run(base, k, "fluctuation_correct", fluctuation(r, burn_in_s))


def _series_fluctuation(series: Mapping[str, Sequence[float]], burn_in_s: float) -> float | None:
    """The analytic counterpart of :func:`fluctuation`, on the model's time grid."""
    t = np.asarray(series["time_s"], dtype=float)
    c = np.asarray(series["correct"], dtype=float)
    keep = t >= burn_in_s - 1e-9
    if keep.sum() < 2:
        return None
    t, c = t[keep], c[keep]
    if np.allclose(np.diff(t), t[1] - t[0]):
        return float(np.std(c))
    w = np.diff(t, append=t[-1])  # held values, time-weighted
    m = np.average(c, weights=w) if w.sum() > 0 else float(np.mean(c))
    return float(math.sqrt(np.average((c - m) ** 2, weights=w))) if w.sum() > 0 else None


def _analytic_rows(rows: _Rows, panel: Panel, point: AnalyticPoint, res: Mapping, burn_in: float):
    base = rows.base(panel, "analytic", point.variant, point.n_robots, point.period_s)
    if panel.kind == "learning_time":
        rows.add(base, "learning_time_s", res["mean_time_s"], res["std_time_s"], None)
        rows.add_run(base, None, "learning_time_s", res["mean_time_s"])
    elif panel.kind == "means":
        for metric in ("mean_correct", "mean_incorrect"):
            rows.add(base, metric, res[metric], None, None)
            rows.add_run(base, None, metric, res[metric])
    else:
        s = res["series"]
        for t, c, i in zip(s["time_s"], s["correct"], s["incorrect"], strict=True):
            rows.add(base, "correct", float(c), None, None, None, float(t))
            rows.add(base, "incorrect", float(i), None, None, None, float(t))
        for metric in ("mean_correct", "mean_incorrect"):
            if metric in res:
                rows.add_run(base, None, metric, res[metric])
        burn_in_s = burn_in * (point.period_s or 0.0)
        rows.add_run(base, None, "fluctuation_correct", _series_fluctuation(s, burn_in_s))


def figure_tables(
    plan: FigurePlan,
    runs_of: Mapping[SimPoint, list[dict]],
    analytic: Mapping[AnalyticPoint, Mapping[str, Any]],
    burn_in_periods: float,
) -> tuple[list[dict[str, Any]], list[dict[str, Any]]]:
    """The figure's tidy rows and per-run rows (module docstring), panel by panel."""
    rows = _Rows(plan.name)
    for panel in plan.panels:
        for a in panel.analytic:
            _analytic_rows(rows, panel, a, analytic[a], burn_in_periods)
        for s in panel.sims:
            _sim_rows(rows, panel, s, runs_of[s], burn_in_periods)
    return rows.table, rows.runs


def _text(value: Any) -> str:
    """One cell: shortest exact text of a number (numpy scalars too), empty for None/NaN."""
    if value is None:
        return ""
    if isinstance(value, bool | np.bool_):
        return str(bool(value)).lower()
    if isinstance(value, float | np.floating):
        value = float(value)  # repr(np.float64(x)) is "np.float64(x)" in numpy 2
        return repr(value) if math.isfinite(value) else ""
    if isinstance(value, np.integer):
        return str(int(value))
    return str(value)


def write_table(path: str | Path, columns: Sequence[str], rows: Iterable[Mapping[str, Any]]):
    """Write rows as CSV atomically (:mod:`swarmmap.run.io`); None and NaN become empty cells."""
    with open_atomic(path) as fh:
        w = csv.writer(fh, lineterminator="\n")
        w.writerow(columns)
        for row in rows:
            w.writerow([_text(row.get(c)) for c in columns])


def read_table(path: str | Path) -> list[dict[str, Any]]:
    """Read a table back: numeric columns as float (int for counts), empty cells as None."""
    out = []
    with open(path, newline="") as fh:
        for row in csv.DictReader(fh):
            d: dict[str, Any] = {}
            for k, v in row.items():
                if k in _NUMERIC:
                    if v == "":
                        d[k] = None
                    elif k in ("n_robots", "n_runs", "n_censored", "replica"):
                        d[k] = int(v)
                    else:
                        d[k] = float(v)
                else:
                    d[k] = v
            out.append(d)
    return out


def figure_jobs(plan: FigurePlan, split_replicas: Iterable[str]) -> list[RunJob]:
    """The simulated jobs a figure's table reads, in the order its rule lists their files."""
    split = tuple(split_replicas)
    return [job for s in plan.sims for job in jobs_of(s, split)]


def point_runs(
    name: str,
    points: Sequence[SimPoint],
    run_files: Sequence[str],
    split_replicas: Iterable[str],
) -> dict[SimPoint, list[dict]]:
    """Every run of each point, read from the results of its jobs (:func:`jobs_of`, in
    ``points`` order: the rule's input). Each file is checked against the spec of its job, so a
    misplaced file is refused, not tabulated; ``name`` (a figure or a study) names the refusal."""
    split = tuple(split_replicas)
    jobs = [job for s in points for job in jobs_of(s, split)]
    if len(jobs) != len(run_files):
        raise ValueError(f"{name}: {len(run_files)} run files for {len(jobs)} jobs")
    runs_of: dict[SimPoint, list[dict]] = {s: [] for s in points}
    for job, path in zip(jobs, run_files, strict=True):
        result = read_result(path, job.expected_spec())
        runs_of[job.point].extend(result.get("runs", [result]))
    for s, runs in runs_of.items():
        if len(runs) != s.runs:
            raise ValueError(f"{name}: {s.key} has {len(runs)} runs, expected {s.runs}")
    return runs_of


def write_figure_tables(
    plan_dict: Mapping[str, Any],
    run_files: Sequence[str],
    split_replicas: Sequence[str],
    analytic_path: str | None,
    burn_in_periods: float,
    table_path: str,
    runs_path: str,
) -> None:
    """Read a figure's results and write its two tables.

    ``run_files`` are the results of :func:`figure_jobs`, in that order (the rule's input); each
    is checked against the spec of its job, so a misplaced file is refused, not plotted.
    The tables hold the figure's own runs and sweeps only; the calibrated variant of figures 4
    and 6 has tables of its own, with the same columns
    (``calibration/tables/figN.csv``, :mod:`swarmmap.studies.calibration`).
    """
    plan = FigurePlan.from_dict(plan_dict)
    runs_of = point_runs(plan.name, plan.sims, run_files, split_replicas)
    analytic = analytic_results(analytic_path) if analytic_path else {}
    table, runs = figure_tables(plan, runs_of, analytic, burn_in_periods)
    write_table(table_path, TABLE_COLUMNS, table)
    write_table(runs_path, RUNS_COLUMNS, runs)


def analytic_sweep_dict(results: Iterable[tuple[Mapping[str, Any], Mapping[str, Any]]]) -> dict:
    """The JSON an analytic sweep job writes: (point as a dict, model result) pairs, in order.

    Read back by :func:`analytic_results`.
    """
    return {
        "format": ANALYTIC_FORMAT,
        "points": [{"point": dict(p), "result": dict(r)} for p, r in results],
    }
