"""The run contract between backends and pipeline (docs/architecture.md, the run contract).

A run is named by a :class:`RunSpec`. :func:`run` builds its
:class:`~swarmmap.run.scenario.Scenario` from a validated config, seeds it, calls the backend and
returns the JSON-ready result; :func:`write_json` writes it atomically. Same spec, same config,
same bytes, on any machine and with any number of worker processes: seeds come from the spec
alone, results hold no clock.
"""

from __future__ import annotations

import hashlib
import json
import math
import shlex
from collections.abc import Callable, Iterable, Mapping, Sequence
from concurrent.futures import ProcessPoolExecutor
from dataclasses import asdict, dataclass, field, replace
from pathlib import Path
from typing import Any, Literal

import numpy as np

from swarmmap import readings
from swarmmap._version import version
from swarmmap.errors import ConfigError
from swarmmap.run import backends
from swarmmap.run.io import open_atomic
from swarmmap.run.scenario import Scenario, Streams
from swarmmap.world.environment import Objects
from swarmmap.world.geometry import (
    arena_from_config,
    check_objects,
    constants_from_config,
    primitives,
)

__all__ = [
    "MAX_RELOCATIONS",
    "MAX_SAMPLES",
    "MAX_STEPS",
    "RunSpec",
    "derive_seed",
    "object_phases",
    "rerun_command",
    "run",
    "run_batch",
    "scenario_for",
    "seed_sequence",
    "summarise",
    "write_json",
]

# Format 2 is format 1 written compactly (no indentation): a paper-length run's JSON is under
# half the size. The reader (run/results.py) reads both.
RUN_FORMAT = "swarmmap-run/2"
# A run's size, refused up front beyond these (a finite-looking flag such as
# --duration 1e300 or --period 1e-300 must not hang or exhaust memory). The paper's longest run
# (big arena, 5000 P at P = 420 s) is 2.4e6 steps, 2.1e6 samples and 2.1e5 relocations.
MAX_STEPS = 10**9
MAX_SAMPLES = 10**7
MAX_RELOCATIONS = 10**8
BATCH_FORMAT = "swarmmap-batch/2"
BATCH_FORMATS = ("swarmmap-batch/1", BATCH_FORMAT)  # the formats a reader accepts


@dataclass(frozen=True)
class RunSpec:
    """The full name of one run (docs/architecture.md): change any field and it is another run.

    ``n_objects=None`` takes the arena's default; ``period_s=None`` is a static environment;
    ``duration_s=None`` stops a static run once the database has learned (under the cap).
    ``replica`` i of seed s is seeded by ``SeedSequence(s).spawn(R)[i]`` for any R > i.
    """

    backend: Literal["event", "sensor"]
    comm: Literal["local", "global"]
    arena: str
    n_robots: int
    n_objects: int | None = None
    period_s: float | None = None
    duration_s: float | None = None
    seed: int = 0
    replica: int = 0
    ideal: bool = False
    overrides: tuple[str, ...] = field(default_factory=tuple)

    def __post_init__(self) -> None:
        if self.backend not in backends.SIMULATORS:
            raise ConfigError("--backend", self.backend, "one of " + ", ".join(backends.SIMULATORS))
        comms = backends.REGISTRY[self.backend].comms
        if self.comm not in comms:
            raise ConfigError("--comm", self.comm, "one of " + ", ".join(comms))
        if not isinstance(self.n_robots, int) or not 1 <= self.n_robots <= 1000:
            raise ConfigError("--robots", self.n_robots, "an integer from 1 to 1000")
        if self.n_objects is not None and (
            not isinstance(self.n_objects, int) or self.n_objects < 0
        ):
            raise ConfigError("--objects", self.n_objects, "an integer >= 0")
        for flag, value in (("--period", self.period_s), ("--duration", self.duration_s)):
            if value is not None and not (math.isfinite(value) and value > 0):
                raise ConfigError(flag, value, "a finite number of seconds > 0")
        if not 0 <= self.seed < 2**64:
            raise ConfigError("--seed", self.seed, "an integer from 0 to 2**64 - 1")
        if self.replica < 0:
            raise ConfigError("--replica", self.replica, "an integer >= 0")
        if self.ideal and not backends.REGISTRY[self.backend].ideal:
            able = [n for n in backends.SIMULATORS if backends.REGISTRY[n].ideal]
            raise ConfigError(
                "--ideal", True, f"only with --backend {'/'.join(able)} (the model's assumptions)"
            )
        if self.period_s is not None and self.duration_s is None:
            raise ConfigError(
                "--duration", None, "a duration in seconds for a dynamic run (--period given)"
            )

    def as_dict(self) -> dict[str, Any]:
        """The spec's fields, JSON-ready (``overrides`` a list)."""
        d = asdict(self)
        d["overrides"] = list(self.overrides)
        return d

    def recorded(self, reading: str | None = None, batch: bool = False) -> dict[str, Any]:
        """What a result of this run says it is (its ``spec``): :meth:`as_dict` with the
        config's ``reading`` (left out when None) and, for a batch of replicas (``swarmmap run
        --runs R``, R > 1), ``replica`` null."""
        d = self.as_dict() | ({} if reading is None else {"reading": reading})
        return (d | {"replica": None}) if batch else d

    def replicas(self, runs: int) -> list[RunSpec]:
        """Replicas ``0 .. runs - 1`` of this spec (``swarmmap run --runs R``)."""
        return [replace(self, replica=i) for i in range(runs)]

    def to_argv(self, reading: str | None = None, runs: int | None = None) -> list[str]:
        """The ``swarmmap run`` arguments naming this run (the exact inverse of that command's
        parser, :func:`swarmmap.cli.run.specs_from_argv`), without ``--config``, ``--out``,
        ``--jobs``.

        ``reading`` adds ``--reading NAME``; ``runs`` asks for replicas ``0 .. runs - 1``
        (``--runs R``, this spec being replica 0) instead of this replica alone
        (``--replica I``). Numbers are written exactly (``repr``), so the command names this
        very spec.
        """
        args = ["--backend", self.backend, "--comm", self.comm, "--arena", self.arena]
        args += ["--robots", str(self.n_robots)]
        if self.n_objects is not None:
            args += ["--objects", str(self.n_objects)]
        args += ["--static"] if self.period_s is None else ["--period", repr(float(self.period_s))]
        if self.duration_s is not None:
            args += ["--duration", repr(float(self.duration_s))]
        args += ["--seed", str(self.seed)]
        if self.ideal:
            args.append("--ideal")
        if reading is not None:
            args += ["--reading", reading]
        for o in self.overrides:
            args += ["--set", o]
        if runs is None:
            return [*args, "--replica", str(self.replica)]
        if self.replica != 0:
            raise ValueError(f"--runs {runs} starts at replica 0, not {self.replica}")
        return [*args, "--runs", str(runs)]


def seed_sequence(spec: RunSpec) -> np.random.SeedSequence:
    """The run's root SeedSequence: ``SeedSequence(seed).spawn(R)[replica]``, for any R."""
    return np.random.SeedSequence(spec.seed, spawn_key=(spec.replica,))


def derive_seed(root_seed: int, key: str) -> int:
    """A 64-bit seed for a named part of a sweep (e.g. a figure point), from the root seed.

    Uses SHA-256 of ``key``, never Python's ``hash`` (salted per process), so every machine
    derives the same seed.
    """
    digest = hashlib.sha256(key.encode()).digest()
    words = tuple(int.from_bytes(digest[i : i + 4], "little") for i in range(0, 16, 4))
    ss = np.random.SeedSequence(root_seed, spawn_key=words)
    return int(ss.generate_state(1, np.uint64)[0])


def scenario_for(spec: RunSpec, config: Mapping[str, Any]) -> Scenario:
    """Build a run's scenario from its spec and a validated config (overrides already applied)."""
    arena = arena_from_config(spec.arena, config)
    n_objects = arena.n_objects if spec.n_objects is None else spec.n_objects
    check_objects(arena, n_objects)
    constants = constants_from_config(config)
    run_cfg = config["run"]
    prim = primitives(arena, constants)
    _check_size(spec, prim.step_s, n_objects, run_cfg)
    return Scenario(
        comm=spec.comm,
        arena=arena,
        constants=constants,
        primitives=prim,
        n_robots=spec.n_robots,
        n_objects=n_objects,
        period_s=spec.period_s,
        duration_s=spec.duration_s,
        cap_s=run_cfg["static_cap_s"] if spec.duration_s is None else spec.duration_s,
        sample_dt_s=run_cfg["sample_dt_s"],
        ideal=spec.ideal,
        options=config.get(spec.backend, {}),
    )


def _check_size(spec: RunSpec, step_s: float, n_objects: int, run_cfg: Mapping[str, Any]) -> None:
    """Refuse a run too long to finish: model steps, regular samples, relocations (MAX_*)."""
    end_s = run_cfg["static_cap_s"] if spec.duration_s is None else spec.duration_s
    flag = "run.static_cap_s" if spec.duration_s is None else "--duration"
    if end_s / step_s > MAX_STEPS:
        raise ConfigError(
            flag,
            end_s,
            f"at most {MAX_STEPS:.0e} model steps of {step_s:.3g} s, i.e. "
            f"<= {MAX_STEPS * step_s:.3g} s",
        )
    dt = run_cfg["sample_dt_s"]
    if end_s / dt > MAX_SAMPLES:
        raise ConfigError(
            flag,
            end_s,
            f"at most {MAX_SAMPLES:.0e} samples of run.sample_dt_s = {dt:g} s, i.e. "
            f"<= {MAX_SAMPLES * dt:.3g} s (or a larger run.sample_dt_s)",
        )
    if spec.period_s is not None and n_objects * end_s / spec.period_s > MAX_RELOCATIONS:
        raise ConfigError(
            "--period",
            spec.period_s,
            f"at least {n_objects * end_s / MAX_RELOCATIONS:.3g} s "
            f"({MAX_RELOCATIONS:.0e} relocations of {n_objects} objects over {end_s:g} s at most)",
        )


def object_phases(spec: RunSpec, config: Mapping[str, Any]) -> list[float]:
    """Each object's first relocation time [s] in the run ``spec`` names (``period_s`` set).

    Drawn as the simulating backends draw them: ``Objects`` built first from the run's
    ``environment`` stream. The analytic backend's series uses it so that its expected curve
    and a simulated run of the same spec see the same relocations.
    """
    if spec.period_s is None:
        raise ConfigError("--period", None, "a period in seconds (the phases need one)")
    scenario = scenario_for(spec, config)
    streams = Streams.from_seed_sequence(seed_sequence(spec))
    objects = Objects(scenario.arena, scenario.n_objects, spec.period_s, streams.environment)
    return list(objects.phase_s)


def run(
    spec: RunSpec,
    config: Mapping[str, Any],
    progress: Callable[[float], None] | None = None,
) -> dict[str, Any]:
    """Simulate one run and return its result (the run contract, docs/architecture.md).

    ``progress``, if given, is called now and then with the simulated seconds reached (the
    CLI's progress bar of a single run); the result does not depend on it.
    """
    scenario = scenario_for(spec, config)
    if progress is not None:
        scenario = replace(scenario, progress=progress)
    ss = seed_sequence(spec)
    outcome = backends.simulator(spec.backend)(scenario, Streams.from_seed_sequence(ss))
    trace = outcome.trace
    mean_c, mean_i = trace.means(outcome.duration_s)
    s_correct, s_incorrect = trace.samples(scenario.sample_dt_s, outcome.duration_s)
    return {
        "format": RUN_FORMAT,
        "version": version(),
        "spec": spec.recorded(config["reading"]),
        "config": _relevant_config(spec, config),
        "seed": {"entropy": spec.seed, "spawn_key": [spec.replica]},
        "step_s": scenario.primitives.step_s,
        "n_objects": scenario.n_objects,
        "learned": trace.learned,
        "learning_time_s": trace.learning_time_s,
        "capped": outcome.capped,
        "duration_s": outcome.duration_s,
        "mean_correct": mean_c,
        "mean_incorrect": mean_i,
        "series": {"time_s": trace.time_s, "correct": trace.correct, "incorrect": trace.incorrect},
        "samples": {"dt_s": scenario.sample_dt_s, "correct": s_correct, "incorrect": s_incorrect},
        "events": dict(sorted(outcome.events.items())),
        "n_events": int(sum(outcome.events.values())),
        "rates": dict(sorted(outcome.rates.items())),
        "extra": outcome.extra,
    }


def _relevant_config(spec: RunSpec, config: Mapping[str, Any]) -> dict[str, Any]:
    """The parts of the resolved config that can change this run's output, and the reading
    (its name and the values its preset sets; the sections hold the values in force)."""
    return {
        "model": config["model"],
        "arena": config["arenas"][spec.arena],
        "run": config["run"],
        spec.backend: config.get(spec.backend, {}),
        "reading": readings.record(config["reading"]),
    }


def _run_one(args: tuple[RunSpec, Mapping[str, Any]]) -> dict[str, Any]:
    return run(*args)


def run_batch(
    specs: Sequence[RunSpec],
    config: Mapping[str, Any],
    jobs: int = 1,
    progress: Callable[[Iterable[Any], int], Iterable[Any]] | None = None,
) -> list[dict[str, Any]]:
    """Run several specs, in order, on ``jobs`` worker processes; results in ``specs`` order.

    Seeds come from each spec alone, so the results do not depend on ``jobs``.
    """
    tasks = [(s, config) for s in specs]
    wrap = progress or (lambda it, n: it)
    if jobs <= 1 or len(specs) <= 1:
        return [_run_one(t) for t in wrap(tasks, len(tasks))]
    with ProcessPoolExecutor(max_workers=jobs) as pool:
        return list(wrap(pool.map(_run_one, tasks), len(tasks)))


def summarise(spec: RunSpec, results: Sequence[dict[str, Any]]) -> dict[str, Any]:
    """The summary of R replicas: mean/std of learning time over the runs that learned."""
    times = [r["learning_time_s"] for r in results if r["learning_time_s"] is not None]
    n = len(times)
    return {
        "format": BATCH_FORMAT,
        "version": version(),
        "spec": replace(spec, replica=0).recorded(results[0]["spec"]["reading"], batch=True),
        "n_runs": len(results),
        "n_learned": n,
        "mean_time_s": float(np.mean(times)) if n else None,
        "std_time_s": float(np.std(times, ddof=1)) if n > 1 else None,
        "median_time_s": float(np.median(times)) if n else None,
        "mean_correct": float(np.mean([r["mean_correct"] for r in results])),
        "mean_incorrect": float(np.mean([r["mean_incorrect"] for r in results])),
        "n_events": int(sum(r["n_events"] for r in results)),
        "runs": list(results),
    }


# Canonical JSON: sorted keys, compact separators, no NaN (same result, same bytes).
_JSON: dict[str, Any] = {"sort_keys": True, "separators": (",", ":"), "allow_nan": False}


def dumps(result: Mapping[str, Any]) -> str:
    """Canonical JSON: sorted keys, compact separators, a final newline (same result, same
    bytes)."""
    return json.dumps(result, **_JSON) + "\n"


def write_json(path: str | Path, result: Mapping[str, Any]) -> None:
    """Write ``result`` to ``path`` atomically (:mod:`swarmmap.run.io`).

    The bytes are :func:`dumps`'s, streamed to the file: a paper-length run's 2e6 samples
    would otherwise be held a second time as one string and its pieces (~300 MiB).
    """
    with open_atomic(path) as fh:
        json.dump(result, fh, **_JSON)
        fh.write("\n")


def rerun_command(
    result: Mapping[str, Any], config_path: str | None = None, out: str = "rerun.json"
) -> str:
    """The one shell command that reruns a run or batch result alone, byte for byte.

    A result records its spec (seed, replica, overrides, reading) and the config sections it
    depends on; with the same swarmmap version (``result["version"]``) the command writes the
    same bytes to ``out``. ``config_path`` is the config file the run was given (the pipeline's
    ``results/<profile>/config.<backend>.yaml``); it may be left out when the recorded config is
    the schema's defaults with the spec's overrides.

    Raises
    ------
    ConfigError
        When the config (file or defaults, with the overrides) is not the one recorded.
    """
    from swarmmap.config import load_config  # config sits beside, not below, the run contract

    spec = result["spec"]
    batch = result.get("format") in BATCH_FORMATS
    overrides = [str(o) for o in spec["overrides"]]
    reading = spec.get("reading")
    first = [] if reading is None else [f"reading={reading}"]
    config = load_config(config_path, [*first, *overrides])
    fields = {k: spec[k] for k in RunSpec.__dataclass_fields__ if k != "overrides"}
    fields["replica"] = fields["replica"] or 0
    rs = RunSpec(**fields, overrides=tuple(overrides))
    recorded = (result["runs"][0] if batch else result)["config"]
    if json.loads(json.dumps(_relevant_config(rs, config))) != recorded:
        where = "the defaults" if config_path is None else config_path
        raise ConfigError(
            "--config",
            config_path,
            f"the config this result was run with ({where} with its overrides differs; "
            f"the pipeline's is results/<profile>/config.{rs.backend}.yaml)",
        )
    args = ["swarmmap", "run", *rs.to_argv(reading, result["n_runs"] if batch else None)]
    if config_path is not None:
        args += ["--config", str(config_path)]
    return shlex.join([*args, "--out", out])
