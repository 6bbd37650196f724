"""Calibration, the runs and tables: the calibrated variant of figures 4 and 6.

The event backend reruns a figure's points with its arena's overlay (:mod:`.overlays`), paired
with the default points by their seeds, and the analytic backend is evaluated with its own; both
become the rows of the calibrated tables (``calibration/tables/figN.csv``, ``figN_runs.csv``),
with the figure's columns, kept apart from the figure's own tables.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import replace
from pathlib import Path
from typing import Any

from swarmmap.config import validate
from swarmmap.errors import ConfigError
from swarmmap.pipeline.sweeps import AnalyticPoint, FigurePlan, Panel, SimPoint
from swarmmap.pipeline.tables import (
    RUNS_COLUMNS,
    TABLE_COLUMNS,
    figure_tables,
    write_table,
)
from swarmmap.run.experiment import (
    RunSpec,
    run_batch,
    summarise,
    write_json,
)
from swarmmap.run.results import read_result
from swarmmap.studies.calibration.overlays import calibrated_config, read_rates

# Table label of the calibrated version of each analytic variant.
CALIBRATED_LABEL = {"as_printed": "calibrated", "consistent": "consistent_calibrated"}

SIMULATED_LABEL = "simulated_calibrated"
"""Table label of the analytic ``simulated`` variant fed the event backend's calibrated overlay."""


def calibrated_plan(plan: FigurePlan, event_runs: int | None = None) -> FigurePlan:
    """The calibrated points of a figure's plan: its event points (default variant) and its
    analytic points (as_printed / consistent, no override) relabelled ``calibrated``, in its
    panels of learning times and of means (not in those of one run's series). ``event_runs``
    (``beyond.calibration.event_runs``): the replicas of the learning-time panels' event
    points (None: the figure's)."""
    panels = []
    for p in plan.panels:
        if p.kind not in ("learning_time", "means"):  # a run's series: neither drawn nor compared
            panels.append(Panel(p.name, p.kind, p.comm, p.arena, (), ()))
            continue
        replicas = event_runs if event_runs and p.kind == "learning_time" else None
        sims = tuple(
            replace(s, variant="calibrated", runs=replicas or s.runs)
            for s in p.sims
            if s.backend == "event" and s.variant == "default"
        )
        ana = tuple(
            replace(a, variant=CALIBRATED_LABEL[a.variant])
            for a in p.analytic
            if a.variant in CALIBRATED_LABEL and not a.overrides
        )
        # The analytic model of the simulated process, at the consistent variant's points, fed
        # the event backend's overlay (its per-zone law and rules read the same event keys).
        ana += tuple(
            replace(a, variant=SIMULATED_LABEL, model_variant="simulated")
            for a in p.analytic
            if a.variant == "consistent" and not a.overrides
        )
        panels.append(Panel(p.name, p.kind, p.comm, p.arena, sims, ana))
    return FigurePlan(plan.name, tuple(panels), plan.notes)


def _calibrated_spec(point: SimPoint, ideal: bool) -> RunSpec:
    """Replica 0 of a calibrated event point: the default point's spec and seed, ``--ideal``
    when the overlay says so."""
    return replace(point.run_spec(), backend="event", ideal=ideal)


def expected_spec(point: SimPoint, calibration: Mapping[str, Any]) -> dict[str, Any]:
    """What the result of a calibrated event point must say it is: the default point's spec,
    ``--ideal`` when its arena's overlay says so, a batch for several replicas."""
    ideal = calibration["arenas"][point.arena]["event_mode"] == "ideal"
    return _calibrated_spec(point, ideal).recorded(point.reading, batch=point.runs > 1)


def run_calibrated(
    point: SimPoint | Mapping[str, Any],
    config: Mapping[str, Any],
    calibration: Mapping[str, Any],
    out: str | Path,
    jobs: int = 1,
) -> None:
    """Run a calibrated event point (all its replicas) and write its result as ``swarmmap run``
    does: a batch for several runs, the run itself for one. Seeds are the default point's, so
    the calibrated and the as-printed runs are paired."""
    if isinstance(point, Mapping):
        point = SimPoint.from_dict(point)
    from swarmmap.config import apply_overrides

    cfg = validate(
        apply_overrides(
            calibrated_config(config, calibration, point.arena, "event"), point.overrides
        )
    )
    ideal = calibration["arenas"][point.arena]["event_mode"] == "ideal"
    specs = _calibrated_spec(point, ideal).replicas(point.runs)
    results = run_batch(specs, cfg, jobs=jobs)
    write_json(out, summarise(specs[0], results) if len(results) > 1 else results[0])


def calibrated_figure(
    plan_dict: Mapping[str, Any],
    config: Mapping[str, Any],
    rates_path: str | Path,
    run_files: Sequence[str | Path],
    burn_in_periods: float,
    table_path: str | Path,
    runs_path: str | Path,
) -> None:
    """A figure's calibrated variant: the calibrated rows of its two tables (same columns as
    the figure's own), from the results of its calibrated event points (:func:`run_calibrated`,
    one file each, in :func:`calibrated_plan` order; the pipeline runs each as its own job).
    ``plan_dict`` is the figure's pipeline plan."""
    calibration = read_rates(rates_path)
    event_runs = config["beyond"]["calibration"].get("event_runs")
    plan = calibrated_plan(FigurePlan.from_dict(plan_dict), event_runs)
    if len(plan.sims) != len(run_files):
        raise ValueError(
            f"{plan.name}: {len(run_files)} calibrated run files for {len(plan.sims)} points"
        )
    table, runs = _calibrated_rows(plan, config, calibration, run_files, burn_in_periods)
    write_table(table_path, TABLE_COLUMNS, table)
    write_table(runs_path, RUNS_COLUMNS, runs)


def _calibrated_rows(
    plan: FigurePlan,
    config: Mapping[str, Any],
    calibration: Mapping[str, Any],
    run_files: Sequence[str | Path],
    burn_in_periods: float,
) -> tuple[list[dict[str, Any]], list[dict[str, Any]]]:
    """The rows of a calibrated plan: its event results read back (each checked against its
    point's spec) and its analytic points evaluated, each with its arena's overlay."""
    from swarmmap.analytic import model_result

    runs_of = {}
    for s, path in zip(plan.sims, run_files, strict=True):
        result = read_result(path, expected_spec(s, calibration))
        runs_of[s] = list(result.get("runs", [result]))
    analytic: dict[AnalyticPoint, dict[str, Any]] = {}
    for a in plan.analytic:
        overlay = "event" if a.model_variant == "simulated" else "analytic"
        cfg = validate(calibrated_config(config, calibration, a.arena, overlay))
        try:
            analytic[a] = model_result(
                cfg,
                a.comm,
                a.arena,
                a.n_robots,
                period_s=a.period_s,
                variant=a.model_variant,
                duration_s=a.duration_s,
            )
        except ConfigError:
            if a.model_variant != "simulated":
                raise
            # The simulated process's chains refuse rates this large (the square arena's
            # calibrated crossings): no row; the consistent variant stands in for it in the
            # model hierarchy (swarmmap.pipeline.agreement.ANALYTIC).
    panels = tuple(
        replace(p, analytic=tuple(a for a in p.analytic if a in analytic)) for p in plan.panels
    )
    plan = FigurePlan(plan.name, panels, plan.notes)
    return figure_tables(plan, runs_of, analytic, burn_in_periods)
