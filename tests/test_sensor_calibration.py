"""The event backend fed the pipeline's own calibration agrees with the sensor backend.

The calibration (:func:`swarmmap.studies.calibration.write_rates`, what the pipeline's
``calibration_rates`` rule runs) measures the primitives in static sensor runs of the small
arena; :func:`~swarmmap.studies.calibration.calibrated_config` gives the event backend its
overlay (docs/hierarchy.md). Then:

- the primitives reached the event backend: its own rule-2 triggers (forgetting rates of a free
  and of an occupied zone) and its sighting rate lie within the sensor's measured intervals;
- its mean learning time agrees with the sensor backend's at the goal's tolerance: the ratio
  of means within 10 % and Welch's t-test not rejecting equality (5 %);
- where it does not, the documented cause is asserted: the sensor robots' true-zone
  P(see | crossing) and crossings per step (binomial and Poisson intervals) against what the
  event backend assumes.
"""

from __future__ import annotations

from functools import cache

import numpy as np
import pytest
from scipy import stats

pytest.importorskip("pymunk")

from swarmmap.config import load_config, validate
from swarmmap.pipeline.tables import whole_steps
from swarmmap.run.experiment import RunSpec, run, run_batch, scenario_for, summarise
from swarmmap.studies import calibration

pytestmark = [pytest.mark.sensor, pytest.mark.slow]

TOLERANCE = 0.10  # the goal: event vs sensor within 10 %
# rule 2 by zone, and the independent crossings whose forgetting rates the calibration feeds
LITERAL = ["reading=literal", "beyond.calibration.exploration=independent"]
N_SENSOR, N_EVENT = 32, 96


@cache
def _calibration(tmp: str) -> dict:
    cfg = load_config(overrides=LITERAL)
    specs = [
        RunSpec("sensor", "local", "small", n, duration_s=600.0, seed=41, replica=i)
        for n in (1, 5)
        for i in range(2)
    ]
    results = [summarise(s, [r]) for s, r in zip(specs, run_batch(specs, cfg), strict=True)]
    return calibration.write_rates(results, cfg, f"{tmp}/rates.yaml")


@pytest.fixture(scope="module")
def doc(tmp_path_factory):
    return _calibration(str(tmp_path_factory.mktemp("calibration")))


@pytest.fixture(scope="module")
def event_cfg(doc):
    return validate(
        calibration.calibrated_config(load_config(overrides=LITERAL), doc, "small", "event")
    )


@pytest.fixture(scope="module")
def times(event_cfg):
    cfg = load_config(overrides=LITERAL)
    sensor = [
        run(RunSpec("sensor", "local", "small", 5, seed=2, replica=i), cfg)["learning_time_s"]
        for i in range(N_SENSOR)
    ]
    event = [
        run(RunSpec("event", "local", "small", 5, seed=102, replica=i), event_cfg)[
            "learning_time_s"
        ]
        for i in range(N_EVENT)
    ]
    assert None not in sensor
    assert None not in event
    return np.array(sensor), np.array(event)


def test_the_measured_primitives_reach_the_event_backend(doc, event_cfg):
    entry = doc["arenas"]["small"]
    assert entry["event_mode"] == "normal"
    specs = [
        RunSpec("event", "local", "small", 5, duration_s=600.0, seed=7, replica=i) for i in range(3)
    ]
    measured = calibration.measure([summarise(specs[0], run_batch(specs, event_cfg))])["small"]
    for name in ("forgetting_free", "forgetting_occupied"):
        sensor = entry["primitives"][name]
        event = measured["primitives"][name]
        # the sensor's interval and the event's overlap: same rate within sampling error
        assert event.ci[0] <= sensor["ci_high"], name
        assert sensor["ci_low"] <= event.ci[1], name
    p_s = measured["rates"]["p_s"]
    assert p_s.ci[0] <= entry["rates"]["p_s"]["ci_high"]
    assert entry["rates"]["p_s"]["ci_low"] <= p_s.ci[1]


def test_the_causes_the_calibration_corrects_are_measured(doc):
    """Without calibration the event backend crosses one zone a step and sees a crossed
    occupied zone's object with S_s / S_zone; the sensor robots cross fewer zones per step and
    see the object more often: both outside their intervals (binomial, Poisson)."""
    entry = doc["arenas"]["small"]
    per_step = entry["crossings_per_step"]
    assert per_step["ci_high"] < 1.0
    see = entry["primitives"]["see_given_crossing"]
    assert see["ci_low"] > see["geometric"]


@pytest.mark.xfail(
    strict=True,
    reason="a gap remains after calibration (docs/hierarchy.md, 'The gaps left'): the event "
    "backend is slower than the sensor backend in the small arena",
)
def test_event_learning_time_agrees_with_the_sensor_within_the_goal(times):
    """Within the goal (|mean ratio - 1| <= 10 %) and not told apart by Welch's t-test."""
    sensor, event = times
    ratio = event.mean() / sensor.mean()
    assert abs(ratio - 1) <= TOLERANCE, ratio
    assert stats.ttest_ind(event, sensor, equal_var=False).pvalue > 0.05


# ---- the square arena's gap, and its cause: the exploration's memory ----------------------


def _square_calibration(n: int, seed: int) -> dict:
    """The calibration's measurement in the square arena, global communication: 2 sensor runs
    of 400 s with n robots, summarised as the pipeline's calibration reads them."""
    specs = [
        RunSpec("sensor", "global", "square", n, duration_s=400.0, seed=seed, replica=i)
        for i in range(2)
    ]
    return summarise(specs[0], run_batch(specs, load_config()))


def _calibrated_event(
    batches: list[dict], config: dict, path: str, arena: str = "square"
) -> tuple[dict, dict]:
    """rates.yaml of ``batches`` under ``config``, and the event backend's calibrated config."""
    doc = calibration.write_rates(batches, config, path)
    return doc, validate(calibration.calibrated_config(config, doc, arena, "event"))


@cache
def _square(tmp: str) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Learning times with 1 robot, square arena, global communication (figure 6's first point,
    where nothing can jam): the sensor backend (default), the sensor backend with the memory
    ablation (a random neighbour zone, not the least crossed), and the event backend calibrated
    on the default sensor (2 runs of 400 s) with independent crossings and with the exploration
    walk (the calibration's default), all under the default reading."""
    cfg = load_config()
    batch = _square_calibration(1, 43)  # the calibration's switch does not touch the sensor
    _, walk_cfg = _calibrated_event([batch], cfg, f"{tmp}/r.yaml")
    assert walk_cfg["event"]["exploration"] == "walk"
    independent = load_config(overrides=["beyond.calibration.exploration=independent"])
    _, event_cfg = _calibrated_event([batch], independent, f"{tmp}/i.yaml")
    free = load_config(overrides=["sensor.exploration.memory=false"])

    def times(backend, config, seed, n):
        out = run_batch(
            [RunSpec(backend, "global", "square", 1, seed=seed, replica=i) for i in range(n)],
            config,
        )
        return np.array([r["learning_time_s"] for r in out], dtype=float)

    return (
        times("sensor", cfg, 3, 24),
        times("sensor", free, 4, 24),
        times("event", event_cfg, 5, 72),
        times("event", walk_cfg, 6, 72),
    )


@pytest.fixture(scope="module")
def square(tmp_path_factory):
    return _square(str(tmp_path_factory.mktemp("square")))


def _agree(a: np.ndarray, b: np.ndarray) -> bool:
    """The goal's per-point rule: means within 25 % or within 2 combined standard errors."""
    se = np.hypot(a.std(ddof=1) / np.sqrt(a.size), b.std(ddof=1) / np.sqrt(b.size))
    return abs(a.mean() / b.mean() - 1.0) <= 0.25 or abs(a.mean() - b.mean()) <= 2 * se


def test_the_exploration_memory_is_the_square_arenas_gap(square):
    """The sensor robots' memory-based exploration (2.3) covers the zones more evenly than
    memoryless crossings: without it one robot learns the square arena about twice as slowly,
    and the event backend calibrated with independent crossings agrees with it."""
    sensor, memoryless, event, _ = square
    assert memoryless.mean() > 1.4 * sensor.mean()
    assert stats.ttest_ind(memoryless, sensor, equal_var=False).pvalue < 0.01
    assert _agree(event, memoryless)


def test_the_exploration_walk_closes_most_of_the_square_arenas_gap(square):
    """The event backend calibrated with the exploration walk (section 2.3's rule: always a
    least crossed neighbour) is faster than with independent crossings (Welch), and closes more
    than half of their gap to the sensor backend."""
    sensor, _, independent, walk = square
    assert stats.ttest_ind(walk, independent, equal_var=False).pvalue < 0.01
    assert walk.mean() - sensor.mean() < 0.5 * (independent.mean() - sensor.mean())


def test_event_agrees_with_the_sensor_in_the_square_arena(square):
    """One robot, calibrated on one robot, on one clock: the sensor's learning times counted
    in whole steps, as the event backend counts its own (the agreement stage's rule). With
    the start (the sensor's first-cycle sightings heard, the walk's start visit) and the
    position error by time, +17 % (1.4 combined SE) at these seeds; without them it was
    +25 % (2.3 combined SE), and this test an expected failure."""
    sensor, _, _, walk = square
    step = scenario_for(RunSpec("sensor", "global", "square", 1), load_config()).primitives.step_s
    assert _agree(walk, np.array([whole_steps(t, step) for t in sensor]))


def _walk_shares(memory: bool) -> dict[str, tuple[float, float]]:
    """The sensor robots' walk shares (back; least crossed, of the moves with a choice) over 2
    runs of 300 s, 4 robots, square arena, global communication."""
    cfg = load_config(overrides=[f"sensor.exploration.memory={str(memory).lower()}"])
    specs = [
        RunSpec("sensor", "global", "square", 4, duration_s=300.0, seed=44, replica=i)
        for i in range(2)
    ]
    total = {"back": [0.0, 0.0], "least": [0.0, 0.0]}
    for out in run_batch(specs, cfg):
        for k, (count, exposure) in out["extra"]["walk_counts"].items():
            total[k][0] += count
            total[k][1] += exposure
    return {k: (c, n) for k, (c, n) in total.items()}


def _z(a: tuple[float, float], b: tuple[float, float]) -> float:
    """Two-proportion z statistic of a over b."""
    pa, pb = a[0] / a[1], b[0] / b[1]
    pool = (a[0] + b[0]) / (a[1] + b[1])
    return (pa - pb) / np.sqrt(pool * (1 - pool) * (1 / a[1] + 1 / b[1]))


def test_the_walk_shares_measure_the_exploration_memory():
    """With its memory a sensor robot enters a least crossed neighbour more often and turns
    back less often than without it (the shares the calibration feeds the event backend's
    exploration walk, docs/hierarchy.md)."""
    memory, none = _walk_shares(True), _walk_shares(False)
    assert _z(memory["least"], none["least"]) > 3
    assert _z(none["back"], memory["back"]) > 3


def test_the_walks_sighting_rate_is_the_sensors(tmp_path):
    """Fed the measured crossings per step and P(see | crossing), the exploration walk's
    sighting rate P_s is an outcome, not an input: it lies within 10 % of the sensor's measured
    P_s (square arena, 4 robots; 2 sensor runs of 400 s, 4 event runs of 600 s)."""
    doc, walk_cfg = _calibrated_event(
        [_square_calibration(4, 45)], load_config(), f"{tmp_path}/r.yaml"
    )
    assert walk_cfg["event"]["exploration"] == "walk"
    events = [
        RunSpec("event", "global", "square", 4, duration_s=600.0, seed=46, replica=i)
        for i in range(4)
    ]
    p_s = np.mean([r["rates"]["p_s"] for r in run_batch(events, walk_cfg)])
    assert p_s == pytest.approx(doc["arenas"]["square"]["rates"]["p_s"]["value"], rel=0.10)


# ---- the big arena's gap, and its cause: the robots' position error -----------------------


@cache
def _big(tmp: str) -> dict:
    """The big arena under local communication (figure 4b): the calibration's measurement (2
    sensor runs of 600 s with 5 and with 10 robots), the primitives it measures, and learning
    times with 10 robots: the sensor backend, the event backend calibrated with the measured
    position error (the default) and without it (the walk alone)."""
    cfg = load_config()
    batches = [
        summarise(
            RunSpec("sensor", "local", "big", n, duration_s=600.0, seed=47),
            run_batch(
                [
                    RunSpec("sensor", "local", "big", n, duration_s=600.0, seed=47, replica=i)
                    for i in range(2)
                ],
                cfg,
            ),
        )
        for n in (5, 10)
    ]
    doc, default = _calibrated_event(batches, cfg, f"{tmp}/r.yaml", "big")
    alone = load_config(overrides=["beyond.calibration.position_error=false"])
    _, walk = _calibrated_event(batches, alone, f"{tmp}/w.yaml", "big")

    def times(backend, config, seed, n):
        out = run_batch(
            [RunSpec(backend, "local", "big", 10, seed=seed, replica=i) for i in range(n)],
            config,
        )
        return np.array([r["learning_time_s"] for r in out], dtype=float)

    return {
        "primitives": doc["arenas"]["big"]["primitives"],
        "overlay": default["event"],
        "sensor": times("sensor", cfg, 48, 24),
        "event": times("event", default, 49, 72),
        "walk": times("event", walk, 50, 72),
    }


@pytest.fixture(scope="module")
def big(tmp_path_factory):
    return _big(str(tmp_path_factory.mktemp("big")))


def test_the_big_arenas_position_error_is_measured_and_fed(big):
    """The cause, asserted: the sensor robots' odometry records a share of their sightings in a
    wrong zone and forgets occupied zones at unseen visits (Clopper-Pearson lower bounds above
    3 %), and the calibration gives both to the event backend's walk, by the time since the
    start (its schedule in place of the two shares; docs/hierarchy.md)."""
    schedule = big["overlay"]["position_error_by_time"]
    for name, key in (("sighting_wrong_zone", "wrong_zone"), ("spot_miss", "spot_miss")):
        assert big["primitives"][name]["ci_low"] > 0.03, name
        assert big["overlay"][key] == 0.0
        assert max(schedule[key]) > 0.03, key


def test_the_position_error_closes_the_big_arenas_gap(big):
    """With 10 robots the walk alone learns faster than the sensor robots (Welch p < 0.05, at
    24 sensor runs); fed the measured position error, the event backend agrees with them (25 %
    or 2 combined SE, the goal's per-point rule) and is slower than the walk alone (Welch
    p < 0.01; docs/hierarchy.md)."""
    sensor, event, walk = big["sensor"], big["event"], big["walk"]
    assert not np.isnan(sensor).any()
    assert walk.mean() < sensor.mean()
    assert stats.ttest_ind(walk, sensor, equal_var=False).pvalue < 0.05
    assert _agree(event, sensor)
    assert stats.ttest_ind(event, walk, equal_var=False).pvalue < 0.01
