"""swarmmap from Python: simulate, evaluate the model and sweep a grid, into pandas.

Three functions, re-exported at the package root:

- :func:`simulate` runs the event or sensor backend (``swarmmap run``);
- :func:`model` evaluates the paper's probabilistic model of section 3 (``swarmmap model``);
- :func:`sweep` runs either over a grid of parameters into one tidy DataFrame, in the spirit
  of Mesa's ``batch_run``.

They build the same :class:`~swarmmap.run.experiment.RunSpec` and the same validated config
as the command line and the pipeline, and call the same functions
(:func:`~swarmmap.run.experiment.run`, :func:`~swarmmap.run.experiment.run_batch`,
:func:`~swarmmap.analytic.result.model_result`): the same spec and seed give the same numbers
in all three, whatever ``jobs`` is.

Examples
--------
>>> import swarmmap
>>> sim = swarmmap.simulate("event", "local", "small", 3, runs=2, seed=1)
>>> sim.to_dataframe()[["replica", "n_robots", "learned"]]
   replica  n_robots  learned
0        0         3     True
1        1         3     True
>>> swarmmap.model("local", "small", 3).to_dataframe()["mean_time_s"].round(1).tolist()
[16.6]
"""

from __future__ import annotations

import itertools
import json
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

import pandas as pd

from swarmmap.config import load_config
from swarmmap.errors import ConfigError
from swarmmap.run.experiment import (
    RunSpec,
    object_phases,
    run,
    run_batch,
    scenario_for,
    summarise,
)

if TYPE_CHECKING:
    from matplotlib.axes import Axes

__all__ = ["ModelResult", "Simulation", "model", "simulate", "sweep"]

Overrides = Mapping[str, Any] | Sequence[str] | None

# The spec fields a row starts with (RunSpec's, in its order); outputs follow.
_SPEC_COLUMNS = tuple(RunSpec.__dataclass_fields__)


def _overrides(values: Overrides) -> tuple[str, ...]:
    """``set`` as the CLI's ``--set KEY=VALUE`` strings: a mapping's values written as JSON
    (which the config reads as YAML), or the strings themselves."""
    if values is None:
        return ()
    if isinstance(values, str):
        raise ConfigError("set", values, "a mapping of config keys to values, or KEY=VALUE strings")
    if isinstance(values, Mapping):
        return tuple(f"{key}={json.dumps(value)}" for key, value in values.items())
    return tuple(str(v) for v in values)


def _load(config: str | Path | None, reading: str | None, overrides: tuple[str, ...]) -> dict:
    """The validated config as the command line builds it: a named reading is the config's
    ``reading`` key, set first (``--reading NAME`` is a first ``--set reading=NAME``), so that
    the file and ``set`` win over its values; the run spec records ``set`` alone."""
    first = () if reading is None else (f"reading={json.dumps(reading)}",)
    return load_config(config, [*first, *overrides])


def _scalars(prefix: str, values: Mapping[str, Any]) -> dict[str, Any]:
    return {
        f"{prefix}.{k}": v
        for k, v in values.items()
        if isinstance(v, int | float | str | bool) or v is None
    }


def _row(result: Mapping[str, Any]) -> dict[str, Any]:
    """One run's row: its spec, then every scalar output (nested ones as ``part.name``).

    ``n_objects`` and ``duration_s`` are the run's resolved values (the arena's default number
    of objects; the simulated length of a static run), not the spec's ``None``.
    """
    spec = dict(result["spec"])
    spec["overrides"] = " ".join(spec["overrides"])
    row: dict[str, Any] = {k: spec[k] for k in _SPEC_COLUMNS}
    for key, value in result.items():
        if key in ("spec", "seed", "config"):
            continue
        if isinstance(value, Mapping):
            if key in ("events", "rates", "extra"):
                row.update(_scalars(key, value))
        elif not isinstance(value, list):
            row[key] = value
    return row


@dataclass(frozen=True)
class Simulation:
    """The runs of one :func:`simulate` call: the specs, the config, the JSON-ready results.

    ``results[i]`` is byte for byte what ``swarmmap run ... --replica i --json`` prints for the
    same arguments (``swarmmap.run.experiment.dumps``).
    """

    specs: tuple[RunSpec, ...]
    config: Mapping[str, Any] = field(repr=False)
    results: tuple[dict[str, Any], ...] = field(repr=False)

    def summary(self) -> dict[str, Any]:
        """The batch summary ``swarmmap run --runs R`` prints: learning time mean, std and
        median over the runs that learned, mean counts, and the runs themselves."""
        return summarise(self.specs[0], list(self.results))

    def to_dataframe(self) -> pd.DataFrame:
        """One row per run: the spec fields and every scalar output.

        Examples
        --------
        >>> sim = simulate("event", "global", "square", 4, runs=3, seed=2)
        >>> df = sim.to_dataframe()
        >>> len(df), df["learned"].all(), df["comm"].unique().tolist()
        (3, np.True_, ['global'])
        """
        return pd.DataFrame([_row(r) for r in self.results])

    def series(self, regular: bool = True) -> pd.DataFrame:
        """The database's correct and incorrect counts over time, one row per run and time.

        Parameters
        ----------
        regular
            True: the regular samples every ``run.sample_dt_s`` (the figures' curves);
            False: the change points (each time a count changed; exact).

        Examples
        --------
        >>> sim = simulate("event", "local", "small", 5, period=40.0, duration=200.0)
        >>> sim.series().head(3)
           replica  time_s  correct  incorrect
        0        0     0.0        0          0
        1        0     1.0        0          0
        2        0     2.0        0          0
        """
        frames = []
        for spec, result in zip(self.specs, self.results, strict=True):
            if regular:
                s = result["samples"]
                n = len(s["correct"])
                times = [i * s["dt_s"] for i in range(n)]
                correct, incorrect = s["correct"], s["incorrect"]
            else:
                s = result["series"]
                times, correct, incorrect = s["time_s"], s["correct"], s["incorrect"]
            frames.append(
                pd.DataFrame(
                    {
                        "replica": spec.replica,
                        "time_s": pd.Series(times, dtype=float),
                        "correct": correct,
                        "incorrect": incorrect,
                    }
                )
            )
        return pd.concat(frames, ignore_index=True)

    def plot(self, ax: Axes | None = None) -> Axes:
        """Correct and incorrect locations in the database over time: each run thin, the mean
        over the runs thick (the quantities of the paper's figures 5 to 8)."""
        return _plot_series(self.series(), self.specs[0].backend, ax)


@dataclass(frozen=True)
class ModelResult:
    """One evaluation of the analytic model (:func:`model`): the dict ``swarmmap model --json``
    prints, with the same tables as :class:`Simulation`."""

    result: dict[str, Any] = field(repr=False)

    def to_dataframe(self) -> pd.DataFrame:
        """One row: the point, the primitives (``primitives.p_s`` ...), the learning time's
        mean, median, spread and quantiles, and with a period the mean counts."""
        row: dict[str, Any] = {"backend": "analytic"}
        for key, value in self.result.items():
            if key in ("primitives", "quantiles_s"):
                row.update(_scalars(key, value))
            elif not isinstance(value, Mapping | list):
                row[key] = value
        return pd.DataFrame([row])

    def series(self) -> pd.DataFrame:
        """The expected correct and incorrect counts along the run (``series=True``)."""
        if "series" not in self.result:
            raise ConfigError("series", False, "model(..., series=True) with period and duration")
        s = self.result["series"]
        return pd.DataFrame(
            {
                "time_s": s["time_s"],
                "correct": s["correct"],
                "incorrect": s["incorrect"],
            }
        )

    def plot(self, ax: Axes | None = None) -> Axes:
        """The expected counts over time (needs ``series=True``)."""
        return _plot_series(self.series().assign(replica=0), "analytic", ax)


def _plot_series(table: pd.DataFrame, label: str, ax: Axes | None) -> Axes:
    import matplotlib.pyplot as plt

    if ax is None:  # constrained: the axis labels stay inside the saved figure
        _, ax = plt.subplots(figsize=(6, 3.5), layout="constrained")
    runs = table["replica"].nunique()
    for what, colour in (("correct", "tab:green"), ("incorrect", "tab:red")):
        if runs > 1:
            for _, one in table.groupby("replica"):
                ax.plot(one["time_s"], one[what], color=colour, alpha=0.15, lw=0.6)
        mean = table.groupby("time_s")[what].mean()
        ax.plot(mean.index, mean.to_numpy(), color=colour, lw=1.8, label=f"{label}: {what}")
    ax.set_xlabel("time [s]")
    ax.set_ylabel("locations in the database")
    ax.legend(frameon=False)
    return ax


@dataclass(frozen=True)
class _Point:
    """What :func:`simulate`, :func:`model` and a :func:`sweep` grid point name alike: the
    world, the seed and where the config comes from."""

    comm: str
    arena: str
    robots: int
    objects: int | None = None
    period: float | None = None
    duration: float | None = None
    seed: int = 0
    reading: str | None = None
    set: Overrides = None
    config: str | Path | None = None

    @property
    def overrides(self) -> tuple[str, ...]:
        return _overrides(self.set)

    def load(self) -> dict:
        """The validated config, as the command line builds it (:func:`_load`)."""
        return _load(self.config, self.reading, self.overrides)

    def specs(self, backend: str, runs: int = 1, ideal: bool = False) -> list[RunSpec]:
        """Replicas ``0 .. runs - 1`` of the point's run with ``backend``."""
        if not isinstance(runs, int) or runs < 1:
            raise ConfigError("runs", runs, "an integer >= 1")
        base = RunSpec(
            backend=backend,  # type: ignore[arg-type]
            comm=self.comm,  # type: ignore[arg-type]
            arena=self.arena,
            n_robots=self.robots,
            n_objects=self.objects,
            period_s=None if self.period is None else float(self.period),
            duration_s=None if self.duration is None else float(self.duration),
            seed=self.seed,
            ideal=ideal,
            overrides=self.overrides,
        )
        return base.replicas(runs)


def simulate(
    backend: str,
    comm: str,
    arena: str,
    robots: int,
    *,
    objects: int | None = None,
    period: float | None = None,
    duration: float | None = None,
    runs: int = 1,
    seed: int = 0,
    reading: str | None = None,
    set: Overrides = None,
    ideal: bool = False,
    config: str | Path | None = None,
    jobs: int = 1,
) -> Simulation:
    """Simulate ``runs`` replicas with the event or sensor backend, as ``swarmmap run`` does.

    Parameters
    ----------
    backend
        ``event`` (discrete events) or ``sensor`` (pymunk Khepera robots).
    comm
        ``local`` (the paper's section 4) or ``global`` (section 5).
    arena
        ``small``, ``big`` or ``square`` (section 2.1).
    robots
        N_r, the number of worker robots.
    objects
        N_s; None takes the arena's (4 / 10 / 4).
    period
        P, the period of relocation [s]; None is a static environment.
    duration
        Simulated seconds; needed with ``period``; None (static) runs until the database has
        learned every location, under ``run.static_cap_s``.
    runs, seed
        Replica i is seeded by ``SeedSequence(seed).spawn(runs)[i]``, as ``--runs``/``--seed``.
    reading
        A named preset of interpretive switches (the config's ``reading``), as ``--reading``.
    set
        Config overrides, ``{"model.p_s_scale": 1.2}`` or ``["model.p_s_scale=1.2"]``, as
        ``--set``.
    ideal
        The model's assumptions (event backend only), as ``--ideal``.
    config
        A config YAML file, as ``--config``; None: the schema's defaults.
    jobs
        Worker processes; the results do not depend on it.

    Raises
    ------
    swarmmap.errors.ConfigError
        A bad value, named with what is allowed, before any run starts.
    """
    point = _Point(comm, arena, robots, objects, period, duration, seed, reading, set, config)
    cfg = point.load()
    specs = point.specs(backend, runs, ideal)
    scenario_for(specs[0], cfg)  # every value checked before any work, as the CLI does
    results = [run(specs[0], cfg)] if runs == 1 else run_batch(specs, cfg, jobs=jobs)
    return Simulation(tuple(specs), cfg, tuple(results))


def model(
    comm: str,
    arena: str,
    robots: int,
    *,
    objects: int | None = None,
    period: float | None = None,
    duration: float | None = None,
    variant: str = "as_printed",
    series: bool = False,
    seed: int = 0,
    reading: str | None = None,
    set: Overrides = None,
    config: str | Path | None = None,
) -> ModelResult:
    """Evaluate the paper's probabilistic model (section 3), as ``swarmmap model`` does.

    The learning time's mean, median, spread and quantiles (equations (1) and (2)); with
    ``period`` the mean numbers of correctly and incorrectly learned locations (the dynamic
    extension); with ``series`` the expected counts along the run whose object phases are those
    of the simulated run with the same ``seed`` (replica 0), so that a curve of
    :func:`simulate` and this one see the same relocations.

    Parameters are :func:`simulate`'s, plus ``variant``: ``as_printed`` (the equations as
    printed), ``consistent`` (a probability model of the simulated process) or, local only,
    ``unnormalised``.

    Examples
    --------
    >>> m = model("local", "small", 5, period=40.0, duration=400.0, series=True)
    >>> m.series().shape
    (401, 3)
    """
    from swarmmap import analytic

    if variant not in analytic.VARIANTS:
        raise ConfigError("variant", variant, "one of " + ", ".join(analytic.VARIANTS))
    point = _Point(comm, arena, robots, objects, period, duration, seed, reading, set, config)
    cfg = point.load()
    phases = None
    if series:
        if period is None or duration is None:
            raise ConfigError("series", True, "together with period and duration")
        # the phases of the simulated run with the same seed (replica 0)
        spec = point.specs("event")[0]
        phases = object_phases(spec, cfg)
    out = analytic.model_result(
        cfg,
        comm=comm,
        arena=arena,
        n_robots=robots,
        n_objects=objects,
        period_s=None if period is None else float(period),
        variant=variant,
        duration_s=None if duration is None else float(duration),
        phases_s=phases,
        seed=seed if series else None,
    )
    return ModelResult(out)


# sweep's grid keys: simulate's and model's parameters that name a point
_GRID_KEYS = (
    "backend",
    "comm",
    "arena",
    "robots",
    "objects",
    "period",
    "duration",
    "ideal",
    "variant",
    "reading",
    "set",
    "config",
)
_REQUIRED = ("backend", "comm", "arena", "robots")


def _points(grid: Mapping[str, Any]) -> list[dict[str, Any]]:
    """Every combination of the grid's values, in the grid's order (the last key fastest)."""
    unknown = sorted(set(grid) - set(_GRID_KEYS))
    if unknown:
        raise ConfigError("grid", unknown[0], "one of " + ", ".join(_GRID_KEYS))
    missing = [k for k in _REQUIRED if k not in grid]
    if missing:
        raise ConfigError(
            "grid", missing[0], "a key of the grid (needed: " + ", ".join(_REQUIRED) + ")"
        )
    axes: dict[str, list[Any]] = {}
    for key, values in grid.items():
        single = isinstance(values, str | Mapping) or not isinstance(values, Iterable)
        axes[key] = [values] if single else list(values)
        if not axes[key]:
            raise ConfigError(f"grid.{key}", values, "at least one value")
    return [dict(zip(axes, combo, strict=True)) for combo in itertools.product(*axes.values())]


def sweep(
    grid: Mapping[str, Any],
    runs: int = 1,
    seed: int = 0,
    jobs: int = 1,
) -> pd.DataFrame:
    """Run every point of a parameter grid into one tidy DataFrame (Mesa's ``batch_run``).

    Parameters
    ----------
    grid
        Parameter name -> a value or a list of values; every combination is a point. The
        names are :func:`simulate`'s (``backend``, ``comm``, ``arena``, ``robots``,
        ``objects``, ``period``, ``duration``, ``ideal``, ``reading``, ``set``, ``config``)
        and :func:`model`'s ``variant``; ``backend`` may be ``analytic`` (one row per point,
        :func:`model`'s columns). ``backend``, ``comm``, ``arena`` and ``robots`` are needed.
    runs, seed
        Each simulated point runs replicas ``0 .. runs - 1`` of ``seed``: a row is the one
        :func:`simulate` gives for that point and seed (common random numbers across points).
    jobs
        Worker processes shared by all the points' runs; the frame does not depend on it.

    Returns
    -------
    pandas.DataFrame
        One row per run (per point for ``analytic``): ``point`` (the grid point's index), the
        spec fields and every scalar output.

    Examples
    --------
    >>> df = sweep({"backend": ["event", "analytic"], "comm": "local", "arena": "small",
    ...             "robots": [2, 5]}, runs=2, seed=3)
    >>> df.groupby(["backend", "n_robots"]).size().tolist()
    [1, 1, 2, 2]
    """
    if not isinstance(runs, int) or runs < 1:
        raise ConfigError("runs", runs, "an integer >= 1")
    points = _points(grid)
    # Every point checked, and every config loaded, before any run starts.
    planned: list[tuple[int, dict[str, Any], list[RunSpec] | None]] = []
    configs: dict[tuple[Any, Any, tuple[str, ...]], dict[str, Any]] = {}
    for index, point in enumerate(points):
        named = _Point(
            point["comm"],
            point["arena"],
            point["robots"],
            objects=point.get("objects"),
            period=point.get("period"),
            duration=point.get("duration"),
            seed=seed,
            reading=point.get("reading"),
            set=point.get("set"),
            config=point.get("config"),
        )
        key = (named.config, named.reading, named.overrides)
        if key not in configs:
            configs[key] = named.load()
        if point["backend"] == "analytic":
            if point.get("ideal"):
                raise ConfigError("grid.ideal", True, "only with a simulating backend")
            planned.append((index, point, None))
            continue
        if "variant" in point:
            raise ConfigError("grid.variant", point["variant"], "only with backend analytic")
        specs = named.specs(point["backend"], runs, bool(point.get("ideal", False)))
        scenario_for(specs[0], configs[key])
        planned.append((index, point, specs))
    # The simulated runs of all points with the same config share one pool of workers.
    by_config: dict[tuple[Any, Any, tuple[str, ...]], list[RunSpec]] = {}
    for _, point, planned_specs in planned:
        if planned_specs is not None:
            key = (point.get("config"), point.get("reading"), planned_specs[0].overrides)
            by_config.setdefault(key, []).extend(planned_specs)
    done: dict[RunSpec, dict[str, Any]] = {}
    for key, group in by_config.items():
        for spec, result in zip(group, run_batch(group, configs[key], jobs=jobs), strict=True):
            done[spec] = result
    rows: list[dict[str, Any]] = []
    for index, point, point_specs in planned:
        if point_specs is None:
            m = model(
                point["comm"],
                point["arena"],
                point["robots"],
                objects=point.get("objects"),
                period=point.get("period"),
                duration=point.get("duration"),
                variant=point.get("variant", "as_printed"),
                reading=point.get("reading"),
                set=point.get("set"),
                config=point.get("config"),
            )
            rows.extend({"point": index, **r} for r in m.to_dataframe().to_dict("records"))
        else:
            rows.extend({"point": index, **_row(done[s])} for s in point_specs)
    return pd.DataFrame(rows)
