"""The readings study: every combination of the paper's interpretive switches, measured and scored.

A *reading* fixes every switch where the paper's text allows more than one interpretation
(docs/readings.md lists them, and the ones pruned, with the reason). This script runs the
event and sensor backends at the points the paper's claims need, for every reading, and scores
each reading against each claim. Nothing here simulates: every run is the library's
``swarmmap.run.experiment.run`` on a ``RunSpec`` whose ``overrides`` are the reading's
``--set`` values (the same call ``swarmmap run --set KEY=VALUE`` makes), seeded as the pipeline
seeds its points (``derive_seed(seed, "comm/arena/N/P")``: every reading sees the same objects
and phases at a point); the tables are the pipeline's (``swarmmap.pipeline.tables``).

    .venv/bin/python benchmarks/readings.py run --jobs 2          # measure (resumable)
    .venv/bin/python benchmarks/readings.py tables                # per-reading tables, scores
    .venv/bin/python benchmarks/readings.py status                # what is done, what is left

``run`` works in rounds: each round adds replicas to every point whose standard error is still
above 10 % of its mean (learning times) or above 10 % of the mean and 0.05 locations (means
over a run), up to a cap per point; a learning-time point with a quarter or more of its runs
censored stops early (its mean is then only a lower bound, and more runs do not tighten it).
Results go to ``results/readings/cache/<backend>.jsonl``, one line per run, keyed by the run's
spec; a killed run loses only the runs in flight.

Runs depend only on the switches their backend reads in their communication mode, so a
reading's runs are shared with every reading that agrees with it there (``relevant``): the
sensor's exploration turn is not an event-backend switch; global forgetting does nothing under
local communication; the radio area does nothing under global communication.
"""

from __future__ import annotations

import argparse
import itertools
import json
import math
import os
import sys
import time
from collections import defaultdict
from collections.abc import Iterable, Mapping, Sequence
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from dataclasses import dataclass, replace
from functools import cache
from pathlib import Path

import numpy as np

from swarmmap.config import load_config, schema
from swarmmap.pipeline.sweeps import AnalyticPoint, FigurePlan, Panel, SimPoint
from swarmmap.pipeline.tables import RUNS_COLUMNS, TABLE_COLUMNS, figure_tables, write_table
from swarmmap.run.experiment import RunSpec, derive_seed, run

ROOT = Path(__file__).resolve().parent.parent
OUT = ROOT / "results" / "readings"
SEED = 20260101  # the schema's root seed: the same points, objects and phases as the profiles

# ---------------------------------------------------------------------------------------------
# The switches and the readings

#: S_c = 2 pi 0.3^2 (section 4) as a radio range: pi r^2 = 2 pi 0.3^2. The sensor backend reads
#: the range, not model.radio_area_factor; the event and analytic backends read
#: pi * radio_range_m^2 * factor, so this one value gives all three the same S_c.
RADIO_RANGE_SECTION4 = math.sqrt(2.0) * 0.3

SWITCHES: dict[str, tuple[str, ...]] = {
    "forgetting": ("zone", "spot"),  # rule 2's "location": the zone, or the object's spot
    "turn": ("aim", "side"),  # the exploration turn "towards the zone ... between 0 and pi"
    "radio": ("sc1", "sc2"),  # S_c = pi 0.3^2 (section 3.1) or 2 pi 0.3^2 (section 4)
    "gforget": ("broadcast", "none"),  # how the database forgets under global communication
    "position": ("kps", "odometry"),  # square arena: positioning system, or odometry (fn. 4)
}
#: The reading the backends were built with (today's defaults), as the switches' values.
LITERAL = {"forgetting": "zone", "turn": "aim", "radio": "sc1", "gforget": "broadcast",
           "position": "kps"}  # fmt: skip


@dataclass(frozen=True)
class Reading:
    forgetting: str
    turn: str
    radio: str
    gforget: str
    position: str

    @property
    def name(self) -> str:
        return f"{self.forgetting}-{self.turn}-{self.radio}-{self.gforget}-{self.position}"

    def relevant(self, backend: str, comm: str) -> tuple[str, ...]:
        """The ``--set`` values of this reading that a run of ``backend`` in ``comm`` reads.

        Under global communication without forgetting broadcasts the sensor's database learns
        from sightings alone, and a worker's memory steers neither its motion nor its radio:
        rule 2's granularity cannot change such a run (its runs are byte-identical under both
        values, the study's figure 6 checks it), so they are run once, under ``zone``.
        """
        forgetting = self.forgetting
        if backend == "sensor" and comm == "global" and self.gforget == "none":
            forgetting = "zone"
        out = [f"{backend}.forgetting={forgetting}"]
        if backend == "sensor":
            out.append(f"sensor.exploration.turn={self.turn}")
        if comm == "local" and self.radio == "sc2":
            out.append(f"model.radio_range_m={RADIO_RANGE_SECTION4!r}")
        if comm == "global":
            out.append(f"{backend}.global_forgetting={self.gforget}")
            if backend == "sensor" and self.position == "odometry":
                out.append("sensor.positioning=odometry")
        return tuple(out)

    def analytic(self, comm: str) -> tuple[str, ...]:
        """The ``--set`` values the analytic model reads (dynamic forgetting, S_c)."""
        out = [f"event.forgetting={self.forgetting}"]
        if comm == "local" and self.radio == "sc2":
            out.append(f"model.radio_range_m={RADIO_RANGE_SECTION4!r}")
        if comm == "global":
            out.append(f"event.global_forgetting={self.gforget}")
        return tuple(out)


READINGS = [Reading(*v) for v in itertools.product(*SWITCHES.values())]

# ---------------------------------------------------------------------------------------------
# The points every claim needs (docs/readings.md says why each)

FIG4 = {"small": (1, 4, 10), "big": (1, 6, 15)}  # the paper's range ends and a middle
FIG5 = {  # robots (the ends of the paper's three), periods (below / above 40 s, 140 s), floor [s]
    "small": ((1, 5), (16.0, 64.0, 120.0), 600.0),
    "big": ((5, 15), (56.0, 224.0, 420.0), 2000.0),
}
FIG5_PERIODS = 10  # run length max(10 P, floor): see docs/readings.md for the stability check
FIG6 = (1, 2, 3, 4)
FIG7 = ((1, 2, 3, 4), (50.0, 100.0, 200.0), 10)  # robots, periods, changes (the paper's)
FIG8_PERIOD = 100.0
STATIC_CAP = {"event": 20000.0, "sensor": 3000.0}  # run.static_cap_s per backend [s]
MAX_SAMPLES = 2000  # as the pipeline's pipeline.max_samples
#: Replicas: first round, added per round, most per point; by (backend, kind).
ROUNDS = {
    ("event", "learning_time"): (20, 20, 150),
    ("sensor", "learning_time"): (10, 10, 30),
    ("event", "means"): (4, 4, 12),
    ("sensor", "means"): (2, 2, 6),
    ("event", "series"): (12, 12, 48),
    ("sensor", "series"): (4, 4, 24),
}
#: Figure 7's means are over 10 changes only (the paper's runs): more replicas than figure 5's.
ROUNDS_FIG7 = {"event": (12, 12, 48), "sensor": (4, 4, 24)}
SE_GOAL = 0.10  # standard error at most this fraction of the mean
SE_FLOOR = 0.05  # ... or at most this many locations (means over a run near zero)


def _num(x: float) -> str:
    text = repr(float(x))
    return text[:-2] if text.endswith(".0") else text


def point_seed(comm: str, arena: str, n: int, period: float | None) -> int:
    """The pipeline's seed of a point (``swarmmap.pipeline.sweeps``)."""
    p = "static" if period is None else _num(period)
    return derive_seed(SEED, f"{comm}/{arena}/{n}/{p}")


@dataclass(frozen=True)
class Point:
    """One run point, whatever the reading: figure, panel kind, comm, arena, N_r, P, length."""

    figure: str
    panel: str
    kind: str  # learning_time | means | series
    comm: str
    arena: str
    n: int
    period: float | None
    duration: float | None

    def rounds(self, backend: str) -> tuple[int, int, int]:
        """(first round, added per round, most) replicas of this point for ``backend``."""
        if self.figure == "fig7" and self.kind == "means":
            return ROUNDS_FIG7[backend]
        return ROUNDS[(backend, self.kind)]

    def base_overrides(self, backend: str) -> tuple[str, ...]:
        out = []
        longest = self.duration if self.duration is not None else STATIC_CAP[backend]
        if self.duration is None:
            out.append(f"run.static_cap_s={_num(STATIC_CAP[backend])}")
        if self.kind != "series" and longest / MAX_SAMPLES > 1.0:
            out.append(f"run.sample_dt_s={_num(longest / MAX_SAMPLES)}")
        return tuple(out)

    def sim(self, backend: str, reading: Reading, runs: int) -> SimPoint:
        if self.n == 1 and reading.radio != "sc1":
            # one worker has nobody to broadcast to: S_c cannot change its runs (replica by
            # replica the same under both values, checked on every such point), so they are
            # shared, and so are the replicas added to them
            reading = replace(reading, radio="sc1")
        return SimPoint(
            backend=backend,
            variant="default",
            comm=self.comm,
            arena=self.arena,
            n_robots=self.n,
            period_s=self.period,
            duration_s=self.duration,
            runs=runs,
            seed=point_seed(self.comm, self.arena, self.n, self.period),
            overrides=self.base_overrides(backend) + reading.relevant(backend, self.comm),
        )


def points() -> list[Point]:
    out = []
    for arena, robots in FIG4.items():
        out += [
            Point("fig4", arena, "learning_time", "local", arena, n, None, None) for n in robots
        ]
    for arena, (robots, periods, floor) in FIG5.items():
        for n, p in itertools.product(robots, periods):
            d = max(FIG5_PERIODS * p, floor)
            out.append(Point("fig5", f"top-{arena}", "means", "local", arena, n, p, d))
    out += [
        Point("fig6", "square", "learning_time", "global", "square", n, None, None) for n in FIG6
    ]
    robots, periods, changes = FIG7
    for n, p in itertools.product(robots, periods):
        kind = "series" if p == FIG8_PERIOD else "means"
        out.append(Point("fig7", "square", kind, "global", "square", n, p, changes * p))
    return out


# ---------------------------------------------------------------------------------------------
# Running (one worker process per core; every run is the library's ``run``)


@cache
def _config(overrides: tuple[str, ...]) -> dict:
    pinned = ("reading=literal",) if "reading" in schema().get("properties", {}) else ()
    return load_config(None, [*pinned, *overrides])


def _late_mean(samples: Mapping, from_s: float) -> tuple[float | None, float | None]:
    c = np.asarray(samples["correct"], dtype=float)
    i = np.asarray(samples["incorrect"], dtype=float)
    keep = np.arange(c.size) * samples["dt_s"] >= from_s
    if keep.sum() < 2:
        return None, None
    return float(c[keep].mean()), float(i[keep].mean())


def _one(task: tuple) -> dict:
    """Run one replica and keep what the tables and the claims read (and a few diagnostics)."""
    backend, sp, replica, keep_samples = task
    spec = RunSpec(
        backend=backend,
        comm=sp["comm"],
        arena=sp["arena"],
        n_robots=sp["n_robots"],
        period_s=sp["period_s"],
        duration_s=sp["duration_s"],
        seed=sp["seed"],
        replica=replica,
        overrides=tuple(sp["overrides"]),
    )
    t0 = time.process_time()
    r = run(spec, _config(spec.overrides))
    rec = {
        "learning_time_s": r["learning_time_s"],
        "capped": r["capped"],
        "duration_s": r["duration_s"],
        "mean_correct": r["mean_correct"],
        "mean_incorrect": r["mean_incorrect"],
        "rates": {k: float(v) for k, v in r["rates"].items()},
        "cpu_s": time.process_time() - t0,
    }
    if spec.period_s is not None:
        # Means after the start-up transient (two periods, at least 10 % of the run): how far
        # the whole-run means of a run shorter than the paper's 5000 P are from stationary.
        late = max(2 * spec.period_s, 0.1 * spec.duration_s)
        rec["mean_correct_late"], rec["mean_incorrect_late"] = _late_mean(r["samples"], late)
    if keep_samples:
        rec["samples"] = r["samples"]
    extra = r["extra"]
    for k in ("rate_counts", "occupancy", "motion", "all_known_once_s", "crossings_per_step",
              "see_given_crossing"):  # fmt: skip
        if k in extra:
            rec[k] = _plain(extra[k])
    return rec


def _plain(x):
    if isinstance(x, dict):
        return {k: _plain(v) for k, v in x.items()}
    if isinstance(x, list | tuple):
        return [_plain(v) for v in x]
    if isinstance(x, np.generic):
        return x.item()
    return x


def _key(backend: str, sp: SimPoint, replica: int) -> str:
    return f"{sp.key}/{replica}"


class Cache:
    """Every finished run, per backend, in ``results/readings/cache/<backend>.jsonl``."""

    def __init__(self, root: Path = OUT / "cache", suffix: str = "") -> None:
        self.root = root
        self.suffix = suffix
        self.root.mkdir(parents=True, exist_ok=True)
        self.data: dict[str, dict[str, dict]] = {}
        for backend in ("event", "sensor"):
            d: dict[str, dict] = {}
            for path in sorted(self.root.glob(f"{backend}*.jsonl")):  # a --only run's own file
                with path.open() as fh:
                    for line in fh:
                        try:
                            entry = json.loads(line)
                        except json.JSONDecodeError:  # the line a kill cut short
                            continue
                        d[entry["key"]] = entry["run"]
            self.data[backend] = d

    @classmethod
    @cache
    def shared(cls) -> Cache:
        """One cache per process, read once (for read-only commands)."""
        return cls()

    def get(self, backend: str, key: str) -> dict | None:
        return self.data[backend].get(key)

    def put(self, backend: str, key: str, rec: dict) -> None:
        self.data[backend][key] = rec
        with (self.root / f"{backend}{self.suffix}.jsonl").open("a") as fh:
            fh.write(json.dumps({"key": key, "run": rec}, allow_nan=False) + "\n")


def _runs_of(cache: Cache, backend: str, sp: SimPoint) -> list[dict]:
    out = []
    for i in itertools.count():
        rec = cache.get(backend, _key(backend, sp, i))
        if rec is None:
            return out
        out.append(rec)


def _values(point: Point, runs: Sequence[dict], metric: str | None = None) -> list[float]:
    if point.kind == "learning_time":
        return [r["learning_time_s"] if r["learning_time_s"] is not None else r["duration_s"]
                for r in runs]  # fmt: skip
    return [r[metric] for r in runs]


def _settled(point: Point, runs: Sequence[dict]) -> bool:
    """Whether a point's replicas meet the study's precision goal (module docstring)."""
    if len(runs) < 2:
        return False
    if point.kind == "learning_time":
        censored = sum(r["learning_time_s"] is None for r in runs)
        if censored >= 0.25 * len(runs):
            return True
        x = np.asarray([r["learning_time_s"] for r in runs if r["learning_time_s"] is not None])
        return x.std(ddof=1) / math.sqrt(x.size) <= SE_GOAL * abs(x.mean())
    for metric in ("mean_correct", "mean_incorrect"):
        x = np.asarray(_values(point, runs, metric))
        se = x.std(ddof=1) / math.sqrt(x.size)
        if se > max(SE_GOAL * abs(x.mean()), SE_FLOOR):
            return False
    return True


def _todo(
    cache: Cache,
    backends: Sequence[str],
    only: str | None = None,
    figures: Sequence[str] = (),
    most: int | None = None,
) -> list[tuple]:
    """The next round's tasks: (backend, point spec, replica, keep samples), in priority order;
    ``only``: one reading's; ``figures``: those figures' points alone; ``most``: raise every
    point's most replicas to this many (a precision pass on the points the table's cap left
    short of the goal)."""
    tasks = []
    seen = set()
    readings = [r for r in READINGS if only is None or r.name == only]
    pts = [p for p in points() if not figures or p.figure in figures]
    for reading, point, backend in itertools.product(readings, pts, backends):
        sp = point.sim(backend, reading, 1)
        if (backend, sp.key) in seen:
            continue
        seen.add((backend, sp.key))
        first, step, cap = point.rounds(backend)
        cap = cap if most is None else max(cap, most)
        done = _runs_of(cache, backend, sp)
        if len(done) >= cap or (len(done) >= first and _settled(point, done)):
            continue
        spec = {
            k: v
            for k, v in sp.spec(0).items()
            if k not in ("backend", "replica", "ideal", "n_objects")
        }
        first = _first_round(backend, point, spec)
        if len(done) >= first and _settled(point, done):
            continue
        target = first if len(done) < first else min(cap, len(done) + step)
        for i in range(len(done), target):
            tasks.append((backend, spec, i, point.kind == "series"))
    tasks.sort(key=lambda t: (_priority(t[0], t[1]), t[1]["duration_s"] or 0.0))
    return tasks


def _first_round(backend: str, point: Point, spec: Mapping) -> int:
    """The first round's replicas: fewer where the docs already found the reading far slower
    (``side``: a quarter of censored runs stops such a point early anyway)."""
    first = point.rounds(backend)[0]
    if "sensor.exploration.turn=side" in spec["overrides"] and point.kind == "learning_time":
        return min(first, 6)
    return first


def _priority(backend: str, spec: Mapping) -> int:
    """The order of a round. The sensor backend decides the default, so its runs come first:
    the cheap square arena before the round ones, what every reading needs (figures 4-8 under
    each forgetting granularity and exploration turn) before the switches whose effect is
    small (the radio area, the square arena's positioning); the event backend after."""
    o = spec["overrides"]
    if backend == "event":
        return 7
    side = "sensor.exploration.turn=side" in o
    if "sensor.positioning=odometry" in o:
        return 6 if spec["period_s"] is None else 9
    if spec["comm"] == "global":
        return 0 if spec["period_s"] is None else 2
    if spec["period_s"] is None:
        return 3 if side else 1
    if any(x.startswith("model.radio_range_m") for x in o):
        return 8
    return 5 if side else 4


def cmd_run(a) -> int:
    cache = Cache(suffix="" if a.only is None else f"-{a.only}")
    backends = a.backends
    t_start = time.time()
    with ProcessPoolExecutor(max_workers=a.jobs) as pool:
        for round_no in itertools.count(1):
            tasks = _todo(cache, backends, a.only, a.figures, a.most)
            if not tasks:
                print(f"done: every point settled ({time.time() - t_start:.0f} s)", flush=True)
                return 0
            # breadth first: every point's next batch, the sensor's readings first (_priority)
            print(f"round {round_no}: {len(tasks)} runs ({time.time() - t_start:.0f} s)",
                  flush=True)  # fmt: skip
            pending = {}
            it = iter(tasks)
            for task in itertools.islice(it, 4 * a.jobs):
                pending[pool.submit(_one, task)] = task
            n_done = 0
            while pending:
                finished, _ = wait(pending, return_when=FIRST_COMPLETED)
                for f in finished:
                    backend, spec, replica, _keep = pending.pop(f)
                    sp = SimPoint(backend=backend, variant="default", runs=1, **{
                        k: (tuple(v) if k == "overrides" else v) for k, v in spec.items()
                    })  # fmt: skip
                    cache.put(backend, _key(backend, sp, replica), f.result())
                    n_done += 1
                    nxt = next(it, None)
                    if nxt is not None:
                        pending[pool.submit(_one, nxt)] = nxt
                if n_done % 200 == 0:
                    print(f"  {n_done}/{len(tasks)} ({time.time() - t_start:.0f} s)", flush=True)
    return 0


# ---------------------------------------------------------------------------------------------
# Tables (the pipeline's), per reading


def _analytic_result(ap: AnalyticPoint) -> dict:
    import contextlib
    import io

    from swarmmap.cli import main

    args = list(ap.cli_args())
    if "reading" in schema().get("properties", {}):
        args += ["--reading", "literal"]  # the switches come from the overrides alone
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        status = main(args)
    if status != 0:
        raise RuntimeError(f"swarmmap {' '.join(ap.cli_args())}: exit status {status}")
    return json.loads(out.getvalue())


@cache
def _analytic_cached(ap: AnalyticPoint) -> dict:
    return _analytic_result(ap)


def _analytic_points(point: Point, reading: Reading) -> list[AnalyticPoint]:
    """The model's points beside a static one (the claims compare the simulations with the
    model there; the dynamic claims are about the simulations alone)."""
    if point.kind != "learning_time":
        return []
    variants = [("as_printed", "as_printed", ()), ("consistent", "consistent", ())]
    if point.figure == "fig6":
        variants.append(("as_printed_ps1.2", "as_printed", ("model.p_s_scale=1.2",)))
    return [
        AnalyticPoint(
            variant=label,
            model_variant=mv,
            comm=point.comm,
            arena=point.arena,
            n_robots=point.n,
            period_s=point.period,
            duration_s=point.duration,
            seed=point_seed(point.comm, point.arena, point.n, point.period),
            overrides=reading.analytic(point.comm) + extra,
        )
        for label, mv, extra in variants
    ]


def _late(runs: list[dict]) -> list[dict]:
    """Runs whose means over the run are those after the start-up transient (``_one``)."""
    return [r | {"mean_correct": r["mean_correct_late"], "mean_incorrect": r["mean_incorrect_late"]}
            for r in runs]  # fmt: skip


def reading_tables(cache: Cache, reading: Reading, backends: Sequence[str], late: bool = False):
    """{figure: (table rows, runs rows)} for one reading, from the runs done so far; ``late``:
    figure 5's means taken after the start-up transient (the paper's runs were 5000 P)."""
    panels: dict[tuple[str, str], dict] = {}
    runs_of: dict[SimPoint, list[dict]] = {}
    analytic: dict[AnalyticPoint, dict] = {}
    for point in points():
        figs = [point.figure] + (["fig8"] if point.kind == "series" else [])
        for fig in figs:
            panel = point.panel if fig != "fig8" else f"robots-{point.n}"
            kind = point.kind if fig != "fig7" else "means"
            entry = panels.setdefault((fig, panel), {"kind": kind, "point": point, "sims": [],
                                                     "analytic": []})  # fmt: skip
            for backend in backends:
                sp0 = point.sim(backend, reading, 1)
                done = _runs_of(cache, backend, sp0)
                if not done:
                    continue
                sp = point.sim(backend, reading, len(done))
                runs_of[sp] = _late(done) if late and point.figure == "fig5" else done
                entry["sims"].append(sp)
            if fig != "fig8":
                for ap in _analytic_points(point, reading):
                    analytic[ap] = _analytic_cached(ap)
                    entry["analytic"].append(ap)
    out = {}
    for fig in ("fig4", "fig5", "fig6", "fig7", "fig8"):
        ps = []
        for (f, name), e in panels.items():
            if f != fig:
                continue
            pt = e["point"]
            ps.append(Panel(name, e["kind"], pt.comm, pt.arena, tuple(e["sims"]),
                            tuple(e["analytic"])))  # fmt: skip
        plan = FigurePlan(fig, tuple(ps))
        out[fig] = figure_tables(plan, runs_of, analytic, burn_in_periods=1.0)
    return out


def cmd_tables(a) -> int:
    cache = Cache()
    for reading in READINGS:
        folder = OUT / reading.name / "tables"
        for fig, (table, runs) in reading_tables(cache, reading, a.backends).items():
            write_table(folder / f"{fig}.csv", TABLE_COLUMNS, table)
            write_table(folder / f"{fig}_runs.csv", RUNS_COLUMNS, runs)
        print(f"{reading.name}: tables in {folder.relative_to(ROOT)}", flush=True)
    return 0


def _rate_rows(cache: Cache, reading: Reading) -> list[dict]:
    """The sensor's measured P_s, P_r, P_db per arena, pooled over this reading's fixed-length
    runs (figure 5's local runs, figure 7's global ones; the static runs stop when learned,
    which would bias a rate), as ``results/<profile>/calibration/rates.csv`` rows."""
    from swarmmap.studies.calibration import proportion_ci
    from swarmmap.world.geometry import arena_from_config, constants_from_config, primitives

    pooled: dict[tuple[str, str], list[float]] = defaultdict(lambda: [0.0, 0.0])
    comm_of = {}
    for point in points():
        if point.duration is None:
            continue
        sp = point.sim("sensor", reading, 1)
        for r in _runs_of(cache, "sensor", sp):
            for name, (count, exposure) in r.get("rate_counts", {}).items():
                if exposure > 0:
                    acc = pooled[(point.arena, name)]
                    acc[0] += count
                    acc[1] += exposure
                    comm_of[point.arena] = point.comm
    config = _config(reading.analytic("local"))
    rows = []
    for (arena, name), (count, exposure) in sorted(pooled.items()):
        prim = primitives(arena_from_config(arena, config), constants_from_config(config))
        geo = getattr(prim, name)
        lo, hi = proportion_ci(count, exposure, 0.95)
        rows.append({"arena": arena, "comm": comm_of[arena], "rate": name,
                     "measured": count / exposure, "ci_low": lo, "ci_high": hi,
                     "count": count, "exposure_steps": exposure, "geometric": geo,
                     "measured_over_geometric": count / exposure / geo})  # fmt: skip
    return rows


SCORE_COLUMNS = ("reading", "claim", "section", "figure", "panel", "backend", "variant",
                 "value", "se", "verdict", "evidence")  # fmt: skip


def score(cache: Cache, reading: Reading, backends: Sequence[str], late: bool = False):
    """Every claim of ``swarmmap.pipeline.claims`` on this reading's tables and rates; before
    that module exists, the pipeline's scorecard (claims C1-C4)."""
    figs = reading_tables(cache, reading, backends, late)
    table = [r for t, _ in figs.values() for r in t]
    runs = [r for _, rr in figs.values() for r in rr]
    try:
        from swarmmap.pipeline import claims
    except ImportError:
        from swarmmap.pipeline.compare import Thresholds, scorecard

        cards = scorecard(table, runs, Thresholds())
        return [{"reading": reading.name, "value": None, "se": None, **c} for c in cards]
    ev = claims.Evidence(tables=table, runs=runs, rates=_rate_rows(cache, reading))
    return [{"reading": reading.name, **r.as_row()} for r in claims.evaluate(ev)]


def literalness(reading: Reading) -> int:
    """How many switches sit at their literal value (docs/readings.md, "The switches"); the
    radio area has none (both values are printed), a tie there goes to today's sc1."""
    literal = {"forgetting": "zone", "turn": "side", "gforget": "none", "position": "odometry"}
    return sum(getattr(reading, k) == v for k, v in literal.items())


def _cell(r: Mapping) -> str:
    mark = {"PASS": "✓", "FAIL": "✗"}.get(r["verdict"], "–")
    if r["value"] is None:
        return mark
    v = f"{r['value']:.3g}"
    if r["se"] not in (None, 0.0):
        v += f" ± {r['se']:.2g}"
    return f"{v} {mark}"


def summary(rows: Sequence[Mapping], backend: str) -> tuple[list[str], list[tuple]]:
    """Markdown lines: reading x (claim, panel) on ``backend``'s default series, and the
    readings ranked by claims held (ties to the more literal)."""
    mine = [r for r in rows if r["backend"] == backend and r["variant"] == "default"]
    cols = list(dict.fromkeys((r["claim"], r["panel"]) for r in mine))
    by = {(r["reading"], r["claim"], r["panel"]): r for r in mine}
    names = {r.name: r for r in READINGS}
    ranked = []
    for name in dict.fromkeys(r["reading"] for r in mine):
        cells = [by.get((name, c, p)) for c, p in cols]
        held = sum(1 for x in cells if x is not None and x["verdict"] == "PASS")
        failed = sum(1 for x in cells if x is not None and x["verdict"] == "FAIL")
        ranked.append((held, literalness(names[name]), -failed, name, cells))
    ranked.sort(key=lambda t: (-t[0], -t[1], t[2], "sc2" in t[3], t[3]))
    head = "| reading | held | literal | " + " | ".join(f"{c} {p}" for c, p in cols) + " |"
    lines = [head, "|" + "---|" * (len(cols) + 3)]
    for held, lit, _, name, cells in ranked:
        txt = [_cell(x) if x is not None else "" for x in cells]
        lines.append(f"| {name} | {held} | {lit} | " + " | ".join(txt) + " |")
    return lines, ranked


def cmd_score(a) -> int:
    cache = Cache()
    t0 = time.perf_counter()
    rows = []
    for reading in READINGS:
        rows += score(cache, reading, a.backends, a.late)
    suffix = "_late" if a.late else ""
    write_table(OUT / f"scores{suffix}.csv", SCORE_COLUMNS, rows)
    out = [f"# Readings x claims ({len(READINGS)} readings, {time.perf_counter() - t0:.0f} s)"]
    for backend in a.backends:
        lines, _ranked = summary(rows, backend)
        out += ["", f"## {backend}", "", *lines]
    (OUT / f"summary{suffix}.md").write_text("\n".join(out) + "\n")
    print(
        f"{len(rows)} verdicts in results/readings/scores{suffix}.csv and summary{suffix}.md "
        f"({time.perf_counter() - t0:.0f} s)"
    )
    return 0


#: What sets the sensor robots' P_s (docs/readings.md, "The sensor robots' P_s"): each row one
#: ablation of the sensor's motion, ``--set`` values over the literal reading.
PS_ABLATIONS = {
    "aim (literal default)": (),
    "turn side": ("sensor.exploration.turn=side",),
    "no exploration (avoidance only)": ("sensor.exploration.enabled=false",),
    "cruise 0.5 V_r": ("sensor.avoidance.bias=[0.5, 0.5]",),
    "cruise 0.3 V_r": ("sensor.avoidance.bias=[0.3, 0.3]",),
    "turns at 0.3 V_r": ("sensor.exploration.turn_speed=0.3",),
    "no escape turn": ("sensor.avoidance.escape_after_s=0",),
    "spot forgetting (control)": ("sensor.forgetting=spot",),
}
PS_POINTS = (("global", "square", 1), ("global", "square", 4))


def cmd_ps(a) -> int:
    """P_s per step measured as onsets and as occupancy, under each motion ablation."""
    from swarmmap.world.geometry import arena_from_config, constants_from_config, primitives

    t0 = time.perf_counter()
    tasks, labels = [], []
    for label, extra in PS_ABLATIONS.items():
        for comm, arena, n in PS_POINTS:
            for i in range(a.runs):
                spec = {"comm": comm, "arena": arena, "n_robots": n, "period_s": None,
                        "duration_s": a.duration, "seed": point_seed(comm, arena, n, None),
                        "overrides": list(extra)}  # fmt: skip
                tasks.append(("sensor", spec, i, False))
                labels.append((label, arena, n))
    with ProcessPoolExecutor(max_workers=a.jobs) as pool:
        recs = list(pool.map(_one, tasks))
    config = _config(())
    rows: dict[tuple, list[dict]] = defaultdict(list)
    for lab, rec in zip(labels, recs, strict=True):
        rows[lab].append(rec)
    print("| motion | arena | N_r | P_s onsets / (S_s/A) | occupancy / (S_s/A) | mean speed [m/s] "
          "| turning | avoiding | P(see \\| crossing) |")  # fmt: skip
    print("|---|---|---|---|---|---|---|---|---|")
    for (label, arena, n), rs in rows.items():
        geo = primitives(arena_from_config(arena, config), constants_from_config(config)).p_s
        c = sum(r["rate_counts"]["p_s"][0] for r in rs)
        e = sum(r["rate_counts"]["p_s"][1] for r in rs)
        per_run = np.array([r["rate_counts"]["p_s"][0] / r["rate_counts"]["p_s"][1] for r in rs])
        se = per_run.std(ddof=1) / math.sqrt(len(rs)) if len(rs) > 1 else float("nan")
        occ = np.mean([r["occupancy"]["patch"] for r in rs])
        mo = {k: np.mean([r["motion"][k] for r in rs])
              for k in ("mean_speed_m_s", "turning_fraction", "avoiding_fraction")}  # fmt: skip
        see = np.mean([r["see_given_crossing"] for r in rs if r.get("see_given_crossing")])
        print(f"| {label} | {arena} | {n} | {c / e / geo:.2f} ± {se / geo:.2f} | {occ / geo:.2f} "
              f"| {mo['mean_speed_m_s']:.3f} | {mo['turning_fraction']:.2f} "
              f"| {mo['avoiding_fraction']:.2f} | {see:.2f} |")  # fmt: skip
    print(f"({len(tasks)} runs of {a.duration:g} s, {time.perf_counter() - t0:.0f} s)")
    return 0


def _known_fraction_bound(p_s: float, p_db: float, n: int, step_s: float, period: float) -> float:
    """Upper bound on the share of a period the database can know an object's new location.

    After a relocation the database learns the new zone only after a worker has seen it (the
    first sighting by any of n workers, rate n P_s per step at most) and then a worker holding
    it has met the database (rate n P_db at most: n holders at the most). With D = X + Y,
    X ~ Exp(n P_s), Y ~ Exp(n P_db) (per second), the location is known for at most
    (P - D)^+ of the period: E[(P - D)^+] / P, in closed form (hypoexponential D). A zone the
    database still believes from before (a stale location) that the object happens to move
    into counts at once; :func:`cmd_bound` adds that chance.
    """
    a, b = n * p_s / step_s, n * p_db / step_s

    def g(c: float) -> float:  # integral of (P - t) e^{-ct} over [0, P]
        return period / c - (1.0 - math.exp(-c * period)) / c**2

    if abs(a - b) < 1e-12 * max(a, b):
        b *= 1 + 1e-9
    return a * b / (b - a) * (g(a) - g(b)) / period


BOUND_POINTS = {"small": ((1, 3, 5), (8.0, 16.0, 24.0, 32.0)),
                "big": ((5, 10, 15), (28.0, 56.0, 84.0, 112.0))}  # fmt: skip


def cmd_bound(a) -> int:
    """fig5-below-known: the most of the current locations the database can know (docs)."""
    from swarmmap.world.geometry import arena_from_config, constants_from_config, primitives

    config = _config(())
    print("| arena | N_r | P [s] | bound, geometric P_s, P_db | bound, sensor-measured rates |")
    print("|---|---|---|---|---|")
    measured = {}
    if a.reading:
        reading = {r.name: r for r in READINGS}[a.reading]
        for row in _rate_rows(Cache(), reading):
            measured[(row["arena"], row["rate"])] = row["measured"]
    for arena, (robots, periods) in BOUND_POINTS.items():
        ar = arena_from_config(arena, config)
        prim = primitives(ar, constants_from_config(config))
        # the chance that the new zone is one the database still believes: at most N_s stale
        # locations (more than the "almost 50 %" the claim itself gives) among the free zones
        stale = ar.n_objects / (ar.zones.n_usable - ar.n_objects)
        for n, period in itertools.product(robots, periods):
            geo = _known_fraction_bound(prim.p_s, prim.p_db, n, prim.step_s, period)
            cells = [f"{stale + (1 - stale) * geo:.2f}"]
            if (arena, "p_s") in measured:
                m = _known_fraction_bound(measured[(arena, "p_s")], measured[(arena, "p_db")], n,
                                          prim.step_s, period)  # fmt: skip
                cells.append(f"{stale + (1 - stale) * m:.2f}")
            else:
                cells.append("–")
            print(f"| {arena} | {n} | {period:g} | " + " | ".join(cells) + " |")
    return 0


CRUISE_POINTS = (("local", "small", 10), ("local", "big", 15), ("global", "square", 1),
                 ("global", "square", 4))  # fmt: skip


def cmd_cruise(a) -> int:
    """Learning times of the default reading's motion at a slower cruise speed (the avoidance
    network's bias, a parameter the paper does not give): what setting it from the paper's
    measured P_s would do to figures 4 and 6."""
    base = ("sensor.forgetting=spot", "sensor.exploration.turn=aim", "run.static_cap_s=5000")
    t0 = time.perf_counter()
    tasks, labels = [], []
    for bias in a.bias:
        extra = () if bias == 1.0 else (f"sensor.avoidance.bias=[{bias}, {bias}]",)
        for comm, arena, n in CRUISE_POINTS:
            ov = [*base, *extra] + (["sensor.global_forgetting=none"] if comm == "global" else [])
            for i in range(a.runs):
                spec = {"comm": comm, "arena": arena, "n_robots": n, "period_s": None,
                        "duration_s": None, "seed": point_seed(comm, arena, n, None),
                        "overrides": ov}  # fmt: skip
                tasks.append(("sensor", spec, i, False))
                labels.append((bias, arena, n))
    with ProcessPoolExecutor(max_workers=a.jobs) as pool:
        recs = list(pool.map(_one, tasks))
    rows: dict[tuple, list[dict]] = defaultdict(list)
    for lab, rec in zip(labels, recs, strict=True):
        rows[lab].append(rec)
    print("| cruise (avoidance bias) | arena | N_r | learning time [s] | mean speed [m/s] |")
    print("|---|---|---|---|---|")
    for (bias, arena, n), rs in rows.items():
        t = np.array([r["learning_time_s"] or r["duration_s"] for r in rs])
        capped = sum(r["learning_time_s"] is None for r in rs)
        speed = np.mean([r["motion"]["mean_speed_m_s"] for r in rs])
        se = t.std(ddof=1) / math.sqrt(t.size)
        note = f" ({capped} capped)" if capped else ""
        print(f"| {bias:g} | {arena} | {n} | {t.mean():.1f} ± {se:.1f}{note} | {speed:.3f} |")
    print(f"({len(tasks)} runs, {time.perf_counter() - t0:.0f} s)")
    return 0


def cmd_pdb(a) -> int:
    """s41-pdb: the sensor's P_db as meetings and as occupancy of S_d, over S_d/A, per reading
    of the local switches (pooled over the figure-5 runs, fixed length)."""
    from swarmmap.world.geometry import arena_from_config, constants_from_config, primitives

    config = _config(())
    print("| forgetting, turn, S_c | arena | P_db meetings / (S_d/A) | occupancy of S_d / (S_d/A) "
          "| runs |")  # fmt: skip
    print("|---|---|---|---|---|")
    seen = set()
    for reading in READINGS:
        key = (reading.forgetting, reading.turn, reading.radio)
        if key in seen:
            continue
        seen.add(key)
        for arena in ("small", "big"):
            geo = primitives(arena_from_config(arena, config), constants_from_config(config)).p_db
            count = exposure = 0.0
            occ = []
            for point in points():
                if point.figure != "fig5" or point.arena != arena:
                    continue
                for r in _runs_of(
                    cache := Cache.shared(), "sensor", point.sim("sensor", reading, 1)
                ):
                    c, e = r["rate_counts"]["p_db"]
                    count, exposure = count + c, exposure + e
                    occ.append(r["occupancy"]["database_disc"])
            if occ:
                print(f"| {', '.join(key)} | {arena} | {count / exposure / geo:.2f} "
                      f"| {np.mean(occ) / geo:.2f} | {len(occ)} |")  # fmt: skip
    del cache
    return 0


def cmd_status(a) -> int:
    cache = Cache()
    counts: dict[tuple, list[int]] = defaultdict(lambda: [0, 0, 0, 0])
    cpu = defaultdict(float)
    for reading, point, backend in itertools.product(READINGS, points(), a.backends):
        sp = point.sim(backend, reading, 1)
        done = _runs_of(cache, backend, sp)
        c = counts[(backend, point.figure)]
        c[0] += 1
        met = bool(done) and _settled(point, done)
        c[1] += met
        c[2] += not met and len(done) >= max(point.rounds(backend)[2], a.most or 0)
        c[3] += len(done)
    for backend in a.backends:
        cpu[backend] = sum(r.get("cpu_s", 0.0) for r in cache.data[backend].values())
    for (backend, fig), (n, met, capped, runs) in sorted(counts.items()):
        print(
            f"{backend} {fig}: {met}/{n} reading-points met the goal, {capped} stopped at the"
            f" most runs, {n - met - capped} still adding rounds; {runs} runs"
        )
    for backend, s in cpu.items():
        print(f"{backend}: {len(cache.data[backend])} distinct runs, {s / 60:.1f} CPU-min")
    return 0


def main(argv: Iterable[str] | None = None) -> int:
    p = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    sub = p.add_subparsers(dest="cmd", required=True)
    for name in ("run", "tables", "score", "status", "ps", "bound", "cruise", "pdb"):
        s = sub.add_parser(name)
        s.add_argument("--backends", nargs="+", default=["sensor", "event"])
        if name in ("run", "ps", "cruise"):
            s.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
        if name == "run":
            s.add_argument("--only", metavar="READING", help="this reading's points alone")
            s.add_argument("--figures", nargs="+", default=(), help="these figures' points alone")
        if name in ("run", "status"):
            s.add_argument("--most", type=int, help="raise every point's most replicas to this")
        if name == "score":
            s.add_argument("--late", action="store_true",
                           help="figure 5's means after the start-up transient")  # fmt: skip
        if name == "bound":
            s.add_argument("--reading", help="also bound with this reading's measured rates")
        if name == "cruise":
            s.add_argument("--runs", type=int, default=10)
            s.add_argument("--bias", type=float, nargs="+", default=[1.0, 0.4])
        if name == "ps":
            s.add_argument("--runs", type=int, default=4)
            s.add_argument("--duration", type=float, default=1000.0)
    a = p.parse_args(argv)
    cmds = {"run": cmd_run, "tables": cmd_tables, "score": cmd_score, "status": cmd_status,
            "ps": cmd_ps, "bound": cmd_bound, "cruise": cmd_cruise, "pdb": cmd_pdb}  # fmt: skip
    return cmds[a.cmd](a)


if __name__ == "__main__":
    sys.exit(main())
