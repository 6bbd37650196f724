"""Which runs each paper figure needs: the pipeline's plan, from a validated config.

The Snakefile asks :func:`plan` for the figures' panels and :func:`run_jobs` for the simulated
run points, each one Snakemake job; a rule's params carry the values (command-line arguments,
seeds, panel membership), so nothing is parsed back out of a file name. The same point needed
by two figures (figure 7 at P = 100 s and figure 8, say) is one job.

Seeds: every point's root seed is ``derive_seed(config.seed, "comm/arena/N/P")``; it does not
depend on the backend, the variant, the duration or the number of runs, so the event and the
sensor backend, and the analytic series, see the same object phases at the same point, and
replica i of a point is the same run whatever the number of runs asked for.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from dataclasses import asdict, dataclass, field
from typing import Any, Literal

from swarmmap.run.backends import NAMES, REGISTRY, SIMULATORS, unavailable
from swarmmap.run.experiment import RunSpec, derive_seed

__all__ = [
    "KEY_PATTERN",
    "AnalyticPoint",
    "FigurePlan",
    "Panel",
    "RunJob",
    "SimPoint",
    "available_backends",
    "jobs_of",
    "key_pattern",
    "plan",
    "run_config",
    "run_jobs",
]

# What a run job's path key looks like (SimPoint.key + RunJob.key): the Snakefile's wildcard
# constraint, so that no other file under runs/ can match the simulate rules. No braces: Snakemake
# would read a regex quantifier {3,} as a wildcard.
_KEY_TAIL = (  # after the variant
    r"[a-z]+-[a-z]+/n[0-9][0-9][0-9]+-[A-Za-z0-9._-]+?"
    r"(-r[0-9]+|/replica[0-9][0-9][0-9][0-9]+)"
)
KEY_PATTERN = r"[a-z_]+/" + _KEY_TAIL
Kind = Literal["learning_time", "means", "series"]


def _num(x: float) -> str:
    """Shortest exact text of a number, without a trailing ``.0`` (for keys and labels)."""
    text = repr(float(x))
    return text[:-2] if text.endswith(".0") else text


@dataclass(frozen=True)
class SimPoint:
    """One simulated point of a figure: ``runs`` replicas of one run specification.

    ``variant`` is ``default`` (the learning algorithm as specified) or ``ideal`` (the event
    backend under the model's assumptions, ``--ideal``), or the study a point beyond the paper
    belongs to (``boundaries``, ``optimum``: :mod:`swarmmap.studies`). ``duration_s=None`` with
    ``period_s=None`` runs until the database has learned (under ``static_cap_s``). ``reading``
    is the config's reading (``--reading``; the result must record it), None leaves it to the
    config file.
    """

    backend: str
    variant: str
    comm: str
    arena: str
    n_robots: int
    period_s: float | None
    duration_s: float | None
    runs: int
    seed: int
    overrides: tuple[str, ...] = ()
    reading: str | None = None

    @property
    def key(self) -> str:
        """Path key of the point under ``runs/<backend>/`` (unique per run specification)."""
        p = "static" if self.period_s is None else f"P{_num(self.period_s)}"
        d = "untillearned" if self.duration_s is None else f"d{_num(self.duration_s)}"
        extra = "".join("-" + o.replace("=", "_") for o in self.overrides)
        return f"{self.variant}/{self.comm}-{self.arena}/n{self.n_robots:03d}-{p}-{d}{extra}"

    @classmethod
    def from_dict(cls, d: Mapping[str, Any]) -> SimPoint:
        """A point back from its fields (``dataclasses.asdict``, e.g. a rule's params)."""
        return cls(**{**d, "overrides": tuple(d["overrides"])})

    def run_spec(self, replica: int = 0) -> RunSpec:
        """Replica ``replica`` of this point, as the run contract names it."""
        return RunSpec(
            backend=self.backend,  # type: ignore[arg-type]
            comm=self.comm,  # type: ignore[arg-type]
            arena=self.arena,
            n_robots=self.n_robots,
            period_s=self.period_s,
            duration_s=self.duration_s,
            seed=self.seed,
            replica=replica,
            ideal=self.variant == "ideal",
            overrides=self.overrides,
        )

    def spec(self, replica: int | None) -> dict[str, Any]:
        """The fields a result of this point must carry (checked when it is read back):
        replica ``replica``'s, or with None those of the batch of all ``runs`` replicas."""
        return self.run_spec(replica or 0).recorded(self.reading, batch=replica is None)


@dataclass(frozen=True)
class RunJob:
    """One Snakemake job: every replica of a point (``replica=None``), or one replica."""

    point: SimPoint
    replica: int | None

    @property
    def backend(self) -> str:
        return self.point.backend

    @property
    def key(self) -> str:
        if self.replica is None:
            return f"{self.point.key}-r{self.point.runs}"
        return f"{self.point.key}/replica{self.replica:04d}"

    def cli_args(self) -> list[str]:
        """``swarmmap run`` arguments of the job, without ``--config`` and ``--out``."""
        runs = self.point.runs if self.replica is None else None
        return ["run", *self.point.run_spec(self.replica or 0).to_argv(self.point.reading, runs)]

    def expected_spec(self) -> dict[str, Any]:
        """What the job's result must say it is: a batch (replica null) or one run."""
        if self.replica is None:
            return self.point.spec(None if self.point.runs > 1 else 0)
        return self.point.spec(self.replica)


@dataclass(frozen=True)
class AnalyticPoint:
    """One point of the analytic model (``swarmmap model``).

    ``variant`` is the table's label (``as_printed``, ``consistent``, or ``as_printed_ps1.2``
    for the paper's fit of figure 6); ``model_variant`` is the equations' variant evaluated.
    With ``period_s``, ``duration_s`` makes the means those over a run of that length started
    empty, as the simulated runs are (None: the stationary means); ``series`` asks for the
    expected counts along that run with the object phases of seed ``seed`` (the simulated run
    at the same point has the same seed).
    """

    variant: str
    model_variant: str
    comm: str
    arena: str
    n_robots: int
    period_s: float | None
    duration_s: float | None = None
    series: bool = False
    seed: int = 0
    overrides: tuple[str, ...] = ()
    reading: str | None = None

    @classmethod
    def from_dict(cls, d: Mapping[str, Any]) -> AnalyticPoint:
        """A point back from its fields (``dataclasses.asdict``, e.g. a rule's params)."""
        return cls(**{**d, "overrides": tuple(d["overrides"])})

    def cli_args(self) -> list[str]:
        """``swarmmap model`` arguments for this point, without ``--config``."""
        args = ["model", "--comm", self.comm, "--arena", self.arena]
        args += ["--robots", str(self.n_robots), "--variant", self.model_variant]
        if self.period_s is not None:
            args += ["--period", repr(float(self.period_s))]
        if self.duration_s is not None:
            args += ["--duration", repr(float(self.duration_s))]
        if self.series:
            args += ["--series", "--seed", str(self.seed)]
        if self.reading is not None:
            args += ["--reading", self.reading]
        for o in self.overrides:
            args += ["--set", o]
        return [*args, "--json"]


@dataclass(frozen=True)
class Panel:
    """One panel of a figure: its name in the tables, what it shows, and its points."""

    name: str
    kind: Kind
    comm: str
    arena: str
    sims: tuple[SimPoint, ...] = ()
    analytic: tuple[AnalyticPoint, ...] = ()


@dataclass(frozen=True)
class FigurePlan:
    """The panels of one figure (``fig4`` ... ``fig8``) and the notes its caption needs."""

    name: str
    panels: tuple[Panel, ...]
    notes: tuple[str, ...] = field(default_factory=tuple)

    def as_dict(self) -> dict[str, Any]:
        return asdict(self)

    @classmethod
    def from_dict(cls, d: Mapping[str, Any]) -> FigurePlan:
        panels = []
        for p in d["panels"]:
            sims = tuple(SimPoint.from_dict(s) for s in p["sims"])
            ana = tuple(AnalyticPoint.from_dict(a) for a in p["analytic"])
            panels.append(Panel(p["name"], p["kind"], p["comm"], p["arena"], sims, ana))
        return cls(d["name"], tuple(panels), tuple(d.get("notes", ())))

    @property
    def sims(self) -> list[SimPoint]:
        """Every simulated point of the figure, in panel order, without repeats."""
        return list(dict.fromkeys(s for p in self.panels for s in p.sims))

    @property
    def analytic(self) -> list[AnalyticPoint]:
        return list(dict.fromkeys(a for p in self.panels for a in p.analytic))


def available_backends(requested: Iterable[str]) -> tuple[list[str], list[str]]:
    """The requested backends that can run here, and one line for each that cannot
    (:func:`swarmmap.run.backends.unavailable`: the sensor backend needs the optional
    ``sensor`` extra)."""
    ok, skipped = [], []
    for name in requested:
        why = unavailable(name)
        if why is None:
            ok.append(name)
        else:
            skipped.append(f"swarmmap: backend {name} skipped: {why}")
    return ok, skipped


def run_config(config: Mapping[str, Any], backend: str) -> dict[str, Any]:
    """The sections of a validated config that can change ``backend``'s output
    (:attr:`swarmmap.run.backends.Backend.sections`; a new section that changes what a backend
    computes must be named there).

    The sweeps never can, nor can one simulator's section change the other's runs: editing
    ``sensor:`` reruns no event run. The analytic backend models the database's forgetting
    under global communication as ``event.global_forgetting`` configures it. The ``reading``
    comes too: its values are in the sections, its name is recorded in every result.
    """
    sections = {k: config[k] for k in REGISTRY[backend].sections if k in config}
    return {"reading": config["reading"], **sections} if "reading" in config else sections


class _Planner:
    """Builds the points of each figure from a validated config."""

    def __init__(self, config: Mapping[str, Any], backends: Sequence[str]) -> None:
        self.config = config
        self.backends = [b for b in NAMES if b in backends]
        self.figs = config["figures"]
        self.sensor_cap = self.figs["sensor_duration_s"]
        self.sample_dt = config["run"]["sample_dt_s"]
        self.static_cap = config["run"]["static_cap_s"]
        self.max_samples = config["pipeline"]["max_samples"]

    def enabled(self, fig: Mapping[str, Any]) -> list[str]:
        return [b for b in self.backends if b in fig["backends"]]

    def seed(self, comm: str, arena: str, n: int, period_s: float | None) -> int:
        p = "static" if period_s is None else _num(period_s)
        return derive_seed(self.config["seed"], f"{comm}/{arena}/{n}/{p}")

    def sims(
        self,
        fig: Mapping[str, Any],
        comm: str,
        arena: str,
        robots: Iterable[int],
        periods: Iterable[float | None],
        duration: Any,
        runs: int,
        ideal: bool = False,
        coarse_samples: bool = False,
    ) -> tuple[SimPoint, ...]:
        """Simulated points; ``duration`` maps a period (None: static) to seconds or None."""
        out = []
        for backend in self.enabled(fig):
            if backend == "analytic":
                continue
            variants = ["default", "ideal"] if (ideal and backend == "event") else ["default"]
            for variant in variants:
                for n in robots:
                    for period in periods:
                        out.append(
                            self.point(
                                backend,
                                variant,
                                comm,
                                arena,
                                n,
                                period,
                                duration(period),
                                runs,
                                coarse_samples,
                            )
                        )
        return tuple(out)

    def point(
        self,
        backend: str,
        variant: str,
        comm: str,
        arena: str,
        n: int,
        period: float | None,
        duration: float | None,
        runs: int,
        coarse_samples: bool,
    ) -> SimPoint:
        overrides: list[str] = []
        cap = self.static_cap
        if backend == "sensor" and self.sensor_cap is not None:
            if duration is None:
                if self.sensor_cap < self.static_cap:
                    cap = self.sensor_cap
                    overrides.append(f"run.static_cap_s={_num(cap)}")
            else:
                duration = min(duration, self.sensor_cap)
        # A run that only enters a mean or a learning time (both exact whatever the sampling)
        # keeps at most max_samples regular samples; a static run's length is its cap at most.
        longest = duration if duration is not None else cap
        if coarse_samples and longest / self.max_samples > self.sample_dt:
            overrides.append(f"run.sample_dt_s={_num(longest / self.max_samples)}")
        return SimPoint(
            backend=backend,
            variant=variant,
            comm=comm,
            arena=arena,
            n_robots=n,
            period_s=None if period is None else float(period),
            duration_s=None if duration is None else float(duration),
            runs=runs,
            seed=self.seed(comm, arena, n, period),
            overrides=tuple(overrides),
            reading=self.config["reading"],
        )

    def analytic(
        self,
        fig: Mapping[str, Any],
        comm: str,
        arena: str,
        robots: Iterable[int],
        periods: Iterable[float | None],
        duration: Any = None,
        series: bool = False,
        fit: float | None = None,
    ) -> tuple[AnalyticPoint, ...]:
        """Analytic points; ``duration`` maps a period to the run's length [s] (or None)."""
        if "analytic" not in self.enabled(fig):
            return ()
        variants: list[tuple[str, str, tuple[str, ...]]] = [
            (v, v, ()) for v in fig["analytic_variants"]
        ]
        if fit is not None:
            variants.append(
                (f"as_printed_ps{_num(fit)}", "as_printed", (f"model.p_s_scale={fit}",))
            )
        out = []
        for label, model_variant, overrides in variants:
            for n in robots:
                for period in periods:
                    out.append(
                        AnalyticPoint(
                            variant=label,
                            model_variant=model_variant,
                            comm=comm,
                            arena=arena,
                            n_robots=n,
                            period_s=None if period is None else float(period),
                            duration_s=None if duration is None else float(duration(period)),
                            series=series,
                            seed=self.seed(comm, arena, n, period),
                            overrides=tuple(overrides),
                            reading=self.config["reading"],
                        )
                    )
        return tuple(out)

    def sensor_note(self, fig: Mapping[str, Any]) -> tuple[str, ...]:
        if self.sensor_cap is None or "sensor" not in self.enabled(fig):
            return ()
        return (f"sensor-backend runs are capped at {_num(self.sensor_cap)} s",)

    # One method per paper figure -----------------------------------------------------------

    def fig4(self) -> FigurePlan:
        f = self.figs["fig4"]
        panels = []
        for arena, robots in (("small", f["small_robots"]), ("big", f["big_robots"])):
            panels.append(
                Panel(
                    arena,
                    "learning_time",
                    "local",
                    arena,
                    self.sims(
                        f,
                        "local",
                        arena,
                        robots,
                        [None],
                        lambda p: f["duration_s"],
                        f["runs"],
                        ideal=f["ideal"],
                        coarse_samples=True,
                    ),
                    self.analytic(f, "local", arena, robots, [None]),
                )
            )
        return FigurePlan("fig4", tuple(panels), self.sensor_note(f))

    def fig5(self) -> FigurePlan:
        f = self.figs["fig5"]
        panels = []
        for arena in ("small", "big"):
            robots, periods = f[f"{arena}_robots"], f[f"{arena}_periods_s"]
            panels.append(
                Panel(
                    f"top-{arena}",
                    "means",
                    "local",
                    arena,
                    self.sims(
                        f,
                        "local",
                        arena,
                        robots,
                        periods,
                        lambda p: f["duration_periods"] * p,
                        f["runs"],
                        coarse_samples=True,
                    ),
                    self.analytic(
                        f, "local", arena, robots, periods, lambda p: f["duration_periods"] * p
                    ),
                )
            )
        for arena in ("small", "big"):
            n, period = f[f"series_{arena}_robots"], f[f"series_{arena}_period_s"]
            dur = lambda p: f["series_duration_periods"] * p  # noqa: E731
            panels.append(
                Panel(
                    f"bottom-{arena}",
                    "series",
                    "local",
                    arena,
                    self.sims(f, "local", arena, [n], [period], dur, f["series_runs"]),
                    self.analytic(f, "local", arena, [n], [period], dur, series=True),
                )
            )
        return FigurePlan("fig5", tuple(panels), self.sensor_note(f))

    def fig6(self) -> FigurePlan:
        f = self.figs["fig6"]
        panel = Panel(
            "square",
            "learning_time",
            "global",
            "square",
            self.sims(
                f,
                "global",
                "square",
                f["robots"],
                [None],
                lambda p: f["duration_s"],
                f["runs"],
                ideal=f["ideal"],
                coarse_samples=True,
            ),
            self.analytic(f, "global", "square", f["robots"], [None], fit=f["p_s_fit"]),
        )
        return FigurePlan("fig6", (panel,), self.sensor_note(f))

    def fig7(self) -> FigurePlan:
        f = self.figs["fig7"]
        panel = Panel(
            "square",
            "means",
            "global",
            "square",
            self.sims(
                f,
                "global",
                "square",
                f["robots"],
                f["periods_s"],
                lambda p: f["changes"] * p,
                f["runs"],
                coarse_samples=True,
            ),
            self.analytic(
                f, "global", "square", f["robots"], f["periods_s"], lambda p: f["changes"] * p
            ),
        )
        return FigurePlan("fig7", (panel,), self.sensor_note(f))

    def fig8(self) -> FigurePlan:
        f = self.figs["fig8"]
        dur = lambda p: f["changes"] * p  # noqa: E731
        panels = tuple(
            Panel(
                f"robots-{n}",
                "series",
                "global",
                "square",
                self.sims(f, "global", "square", [n], [f["period_s"]], dur, f["runs"]),
                self.analytic(f, "global", "square", [n], [f["period_s"]], dur, series=True),
            )
            for n in f["robots"]
        )
        return FigurePlan("fig8", panels, self.sensor_note(f))


def plan(config: Mapping[str, Any], backends: Sequence[str]) -> dict[str, FigurePlan]:
    """Every figure's panels and points for a validated config and the backends that can run."""
    p = _Planner(config, backends)
    return {name: getattr(p, name)() for name in ("fig4", "fig5", "fig6", "fig7", "fig8")}


def run_jobs(
    plans: Mapping[str, FigurePlan],
    split_replicas: Iterable[str],
    extra_points: Iterable[SimPoint] = (),
) -> dict[str, dict[str, RunJob]]:
    """The simulated jobs of every figure and of ``extra_points`` (the studies' runs), by
    backend then path key, without repeats.

    A backend named in ``split_replicas`` gets one job per replica; the others one per point.
    """
    split = tuple(split_replicas)
    jobs: dict[str, dict[str, RunJob]] = {b: {} for b in SIMULATORS}
    points = [p for fig in plans.values() for p in fig.sims] + list(extra_points)
    for point in points:
        for job in jobs_of(point, split):
            jobs[point.backend].setdefault(job.key, job)
    return jobs


def key_pattern(variants: Iterable[str], *, others: bool = False) -> str:
    """:data:`KEY_PATTERN` narrowed to the keys of the points of ``variants`` (a key's first
    part), or with ``others`` to those of every other variant: two rules that write one
    backend's runs with these as their wildcard constraints share no key."""
    names = "|".join(sorted(variants))
    if others:
        return f"(?!(?:{names})/)" + KEY_PATTERN
    return f"(?:{names})/" + _KEY_TAIL


def jobs_of(point: SimPoint, split_replicas: Iterable[str]) -> list[RunJob]:
    """The jobs whose results make up ``point`` (see :func:`run_jobs`)."""
    if point.backend in set(split_replicas):
        return [RunJob(point, i) for i in range(point.runs)]
    return [RunJob(point, None)]
