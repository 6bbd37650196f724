"""A robot's position error by the time since the start (swarmmap.world.position_error): the
schedule's checks, the bins both backends count in, the sensor's counts against its totals,
and the simulated variant's averaging of the shares."""

from __future__ import annotations

import math

import pytest

from _events_helpers import scenario, simulation, spec
from swarmmap.analytic import simulated as sim
from swarmmap.config import apply_overrides, load_config, validate
from swarmmap.errors import ConfigError
from swarmmap.events.zones import zone_rates
from swarmmap.run.experiment import RunSpec, run
from swarmmap.world.geometry import arena_from_config, constants_from_config, primitives
from swarmmap.world.position_error import EDGES_S, Tally, bin_of, check_schedule, mean_share

SCHEDULE = {"edges_s": [0.0, 10.0, 30.0], "wrong_zone": [0.0, 0.2, 0.1], "spot_miss": [0.3]}


def test_a_time_falls_in_the_last_bin_that_has_begun():
    assert [bin_of(t) for t in (0.0, 9.99, 10.0, 319.0, 320.0, 1e6)] == [0, 0, 1, 5, 6, 6]
    tally = Tally()
    tally.add("wrong_zone", 12.0, 1, 1)
    tally.add("wrong_zone", 15.0, 0, 1)
    out = tally.as_extra(spot=True)
    assert out["edges_s"] == list(EDGES_S)
    assert out["wrong_zone"][1] == [1.0, 2.0]
    assert sum(c[1] for c in out["spot_miss"]) == 0.0
    assert "spot_miss" not in tally.as_extra(spot=False)


def test_the_schedule_is_checked_and_one_share_fills_every_bin():
    got = check_schedule(SCHEDULE)
    assert got["spot_miss"] == [0.3, 0.3, 0.3]
    assert got["wrong_zone"] == [0.0, 0.2, 0.1]
    for bad, field in (
        ({**SCHEDULE, "edges_s": [5.0, 10.0, 30.0]}, "edges_s"),
        ({**SCHEDULE, "edges_s": [0.0, 30.0, 10.0]}, "edges_s"),
        ({**SCHEDULE, "wrong_zone": [0.0, 0.2]}, "wrong_zone"),
        ({**SCHEDULE, "spot_miss": [0.3, 1.5, 0.0]}, "spot_miss"),
        ({**SCHEDULE, "edges_s": [0.0, float("nan"), 30.0]}, "edges_s"),
    ):
        with pytest.raises(ConfigError, match=rf"event\.position_error_by_time\.{field}"):
            check_schedule(bad)


def test_the_mean_share_is_the_time_average_of_the_bins():
    s = check_schedule(SCHEDULE)
    assert mean_share(s, "wrong_zone", 10.0) == 0.0
    assert mean_share(s, "wrong_zone", 20.0) == pytest.approx(0.1)  # (0 * 10 + 0.2 * 10) / 20
    assert mean_share(s, "wrong_zone", 50.0) == pytest.approx((0.2 * 20 + 0.1 * 20) / 50)
    assert mean_share(s, "wrong_zone", math.inf) == 0.1


def test_the_schedule_needs_scheduled_crossings_and_spot_misses_spot_forgetting():
    sched = "{edges_s: [0, 10], wrong_zone: [0, 0.1]}"
    with pytest.raises(ConfigError, match=r"event\.position_error_by_time\.wrong_zone"):
        zone_rates(scenario(spec(), (f"event.position_error_by_time={sched}",)))
    miss = "{edges_s: [0, 10], spot_miss: [0.1, 0.2]}"
    walk = ("event.exploration=walk", "event.forgetting=zone")
    with pytest.raises(ConfigError, match=r"event\.position_error_by_time\.spot_miss"):
        simulation(overrides=(*walk, f"event.position_error_by_time={miss}"))


def test_the_sensors_bins_add_up_to_its_totals():
    """Per run, the bins' wrong-zone sightings and spot misses sum to the run's own counts
    (extra.sightings, extra.spot_miss_counts), and their exposures to the sightings made and
    the unseen visits of occupied zones."""
    out = run(RunSpec("sensor", "global", "square", 4, duration_s=200.0, seed=2), load_config())
    extra = out["extra"]
    bins = extra["position_error_by_time"]
    assert bins["edges_s"] == list(EDGES_S)
    made = extra["sightings"]["right_zone"] + extra["sightings"]["wrong_zone"]
    assert sum(c for c, _ in bins["wrong_zone"]) == extra["sightings"]["wrong_zone"]
    assert sum(e for _, e in bins["wrong_zone"]) == made
    assert [sum(c for c, _ in bins["spot_miss"]), sum(e for _, e in bins["spot_miss"])] == (
        extra["spot_miss_counts"]
    )
    assert sum(e for _, e in bins["wrong_zone"][5:]) > 0  # the run reached 160 s
    assert bins["wrong_zone"][6] == [0.0, 0.0]  # and not 320 s


def _variant(sets):
    base = [
        "event.exploration=independent",
        "event.forgetting=spot",
        "event.plain=true",
    ]
    config = validate(apply_overrides(load_config(), [*base, *sets]))
    ar = arena_from_config("square", config)
    pr = primitives(ar, constants_from_config(config))
    return sim.process_from_config(config, ar, pr, "global", 2, 4)


def test_the_variant_averages_the_shares_over_its_learning_time():
    """A schedule of one share per effect is the constant shares exactly; a schedule that
    rises after the run's first seconds gives a learning time between the constant shares of
    its first and of its last bin, and the fixed point sits on its own mean: the shares
    averaged over [0, E[T]] give E[T] again."""
    const = sim.simulated_learning_time(
        _variant(["event.wrong_zone=0.1", "event.spot_miss=0.2"])
    ).mean_s
    one = sim.simulated_learning_time(
        _variant(
            ["event.position_error_by_time={edges_s: [0], wrong_zone: [0.1], spot_miss: [0.2]}"]
        )
    ).mean_s
    assert one == pytest.approx(const, rel=1e-12)
    rising = "{edges_s: [0, 20], wrong_zone: [0, 0.4], spot_miss: [0, 0.6]}"
    proc = _variant([f"event.position_error_by_time={rising}"])
    got = sim.simulated_learning_time(proc).mean_s
    low = sim.simulated_learning_time(_variant([])).mean_s
    high = sim.simulated_learning_time(
        _variant(["event.wrong_zone=0.4", "event.spot_miss=0.6"])
    ).mean_s
    assert low < got < high
    again = sim.simulated_learning_time(proc.over(got)).mean_s
    assert again == pytest.approx(got, rel=1e-3)
    steep = (
        "{edges_s: [0, 10, 20, 40], wrong_zone: [0, 0.1, 0.5, 0.9], spot_miss: [0, 0.2, 0.8, 1]}"
    )
    proc = _variant([f"event.position_error_by_time={steep}"])
    got = sim.simulated_learning_time(proc).mean_s
    assert sim.simulated_learning_time(proc.over(got)).mean_s == pytest.approx(got, rel=1e-3)
    with pytest.raises(ConfigError, match=r"event\.wrong_zone"):
        _variant(["event.wrong_zone=0.1", f"event.position_error_by_time={rising}"])
    with pytest.raises(ConfigError, match=r"event\.position_error_by_time\.spot_miss"):
        _variant(["event.forgetting=zone", f"event.position_error_by_time={rising}"])
