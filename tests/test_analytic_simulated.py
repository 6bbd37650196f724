"""The analytic ``simulated`` variant (docs/model.md, section 11): its pieces, its wiring, and
its learning time against a Monte Carlo of the process it assumes."""

from __future__ import annotations

import math

import numpy as np
import pytest

from analytic_reference import mc_simulated_global, mc_simulated_local
from swarmmap.analytic import VARIANTS, learning_time, model_result
from swarmmap.analytic import simulated as sim
from swarmmap.config import load_config
from swarmmap.errors import ConfigError
from swarmmap.world.geometry import arena_from_config, constants_from_config, primitives

CONFIG = load_config()


def _process(comm, arena, n_robots, n_objects=None, config=CONFIG):
    ar = arena_from_config(arena, config)
    pr = primitives(ar, constants_from_config(config))
    n_obj = ar.n_objects if n_objects is None else n_objects
    return sim.process_from_config(config, ar, pr, comm, n_robots, n_obj), pr


@pytest.mark.parametrize(
    "overrides",
    [
        [],
        ["event.crossings_per_step=1.5"],
        ["event.ring_weights.small=[1,2,3,4,5]", "event.ring_weights.big=[1,1,1,1,1,1,1,1,1,2]"],
    ],
)
@pytest.mark.parametrize("arena", ["small", "big", "square"])
def test_zone_probabilities_are_the_event_backends(arena, overrides):
    from swarmmap.events.zones import zone_rates
    from swarmmap.run.experiment import RunSpec, scenario_for

    config = load_config(overrides=overrides)
    sc = scenario_for(RunSpec("event", "local", arena, 2), config)
    rates = zone_rates(sc, config["event"]["ring_weights"].get(arena))
    cross, see, sight = sim.zone_probabilities(sc.arena, sc.primitives, config["event"])
    assert np.array_equal(cross, rates.cross)
    assert np.array_equal(see, rates.see)
    assert np.array_equal(sight, rates.sight)


def test_collision_fraction():
    assert sim.collision_fraction(None, 0.43) == 1.0
    assert sim.collision_fraction(1.0, 0.43) == 1.0
    assert sim.collision_fraction(0.1, 0.5) == pytest.approx(0.2)  # five whole windows
    # 2.5 windows: two of 0.4 and one of 0.2 of the step
    assert sim.collision_fraction(0.2, 0.5) == pytest.approx(0.4**2 * 2 + 0.2**2)


def test_acceptance_is_one_without_other_events_and_falls_with_them():
    assert sim.acceptance(0.0, 0.0, 0.1, 0.04) == pytest.approx((1.0, 1.0))
    a_s, a_f = sim.acceptance(0.02, 0.05, 0.15, 0.04)
    assert 0 < a_f < a_s < 1  # a sighting, delivered sooner by its knowers, is lost less often
    b_s, b_f = sim.acceptance(0.04, 0.10, 0.15, 0.04)
    assert b_s < a_s
    assert b_f < a_f


def test_robot_chain_is_stochastic_and_forgets_only_a_known_entry():
    for positive in (False, True):
        e = sim.local_robot_chain(0.01, 0.02, positive)
        assert np.allclose(e.sum(axis=1), 1.0)
        assert (e[sim.N_STATE, sim.F_STATE] > 0) == positive


def test_averaging_maps_preserve_mass_and_mean():
    a = sim._average_with(99.0)
    assert np.allclose(a.sum(axis=1), 1.0)
    assert np.allclose(a @ sim.GRID, (sim.GRID + 99.0) / 2.0)


def test_static_threshold_is_the_bar_beside_zones_at_their_mean_known_weight():
    p = np.zeros(len(sim.GRID))
    p[99] = 1.0  # every zone at 99: theta = 99 (3 N - 2) / (5 N - 2)
    assert sim.static_threshold(p, 4) == pytest.approx(99 * 10 / 18)
    assert sim.static_threshold(p, 1) == 1.0
    # zones at 50 and 99: w_bar = 89.2 gives a bar of 49.6, below 50, so both count
    p[50], p[99] = 0.2, 0.8
    assert sim.static_threshold(p, 4) == pytest.approx((0.2 * 50 + 0.8 * 99) * 10 / 18)


def test_the_variant_is_wired_through_model_result_and_refused_by_learning_time():
    assert "simulated" in VARIANTS
    out = model_result(CONFIG, "global", "square", 2, variant="simulated")
    assert out["variant"] == "simulated"
    assert out["tail_method"] == "fundamental_matrix"
    assert 0 < out["quantiles_s"]["0.1"] < out["median_time_s"] < out["quantiles_s"]["0.9"]
    _, pr = _process("local", "small", 2)
    with pytest.raises(ConfigError, match="from the config"):
        learning_time(pr, "local", 2, 4, "simulated")


def test_the_position_error_lowers_the_sightings_and_forgets_occupied_zones():
    """event.wrong_zone q and event.spot_miss m (spot forgetting) enter the occupied zones'
    rates as s (1 - q) and f = cross (1 - see) m; fewer sightings make the local learning
    slower. (A spot miss need not: through the bar for H the variant's response to much
    forgetting is not the event backend's, docs/model.md, section 11.)"""
    spot = load_config(overrides=["event.forgetting=spot"])
    base, _ = _process("local", "small", 3, config=spot)
    s0, f0 = base.occupied_rates()
    assert np.all(f0 == 0.0)
    error = load_config(overrides=["event.forgetting=spot", "event.wrong_zone=0.1",
                                   "event.spot_miss=0.2"])  # fmt: skip
    proc, _ = _process("local", "small", 3, config=error)
    s, f = proc.occupied_rates()
    np.testing.assert_allclose(s, 0.9 * s0)
    np.testing.assert_allclose(f, base.cross * (1.0 - base.see) * 0.2)
    times = [
        sim.simulated_learning_time(sim.Process(**{**base.__dict__, "wrong_zone": q})).mean_s
        for q in (0.0, 0.1, 0.3)
    ]
    assert times[0] < times[1] < times[2]


@pytest.mark.parametrize(
    ("n_robots", "duration_s"), [(2, 400), pytest.param(5, 800, marks=pytest.mark.slow)]
)
def test_dynamic_means_are_counts_of_the_right_size(n_robots, duration_s):
    out = model_result(
        CONFIG, "local", "small", n_robots, period_s=40, variant="simulated", duration_s=duration_s
    )
    assert 0 < out["mean_correct"] < 4
    assert 0 < out["mean_incorrect"] < 44


@pytest.mark.slow
def test_a_shorter_jamming_window_speeds_global_learning_with_several_robots():
    proc, _ = _process("global", "square", 4)
    full = sim.simulated_learning_time(proc).mean_s
    short = sim.simulated_learning_time(
        sim.Process(**{**proc.__dict__, "omega": sim.collision_fraction(0.05, proc.step_s)})
    ).mean_s
    assert short < full
    one, _ = _process("global", "square", 1)
    assert sim.simulated_learning_time(one).mean_s == pytest.approx(
        sim.simulated_learning_time(sim.Process(**{**one.__dict__, "omega": 0.1})).mean_s
    )


@pytest.mark.slow
@pytest.mark.parametrize("n_robots", [2, 5])
def test_one_object_learning_time_matches_its_process(n_robots):
    """With one object the threshold is w > 1 and the count chain is the zone itself: the
    weight chain (first-order kernel, the grid, copies taken at the database's weight) against
    the step-by-step Monte Carlo of the same process, 2000 runs, within 3 standard errors."""
    proc, pr = _process("local", "small", n_robots, 1)
    s, f = proc.occupied_rates()
    zones = sim.occupied_zones(proc, s, f)
    model = sim.simulated_learning_time(proc).mean_steps
    steps = mc_simulated_local(
        s,
        f,
        zones.accept[:, sim.S_STATE],
        zones.accept[:, sim.F_STATE],
        float(zones.meet[0, sim.S_STATE]),
        pr.p_db,
        n_robots,
        1,
        2000,
        np.random.default_rng(7),
    )
    assert (steps > 0).all()
    se = steps.std(ddof=1) / math.sqrt(steps.size)
    assert abs(model - steps.mean()) < 3 * se, (model, steps.mean(), se)


def test_too_many_robots_for_the_global_chain_is_one_clear_error():
    with pytest.raises(ConfigError, match="--robots"):
        model_result(CONFIG, "global", "square", sim.MAX_GLOBAL_ROBOTS + 1, variant="simulated")


def _global_chain_weights(zones, steps):
    """The chain's E[w] and P(w > 1) per step from nothing known, one kind."""
    kernel = zones.kernel()[0]
    p = np.zeros(kernel.shape[0])
    p[0] = 1.0
    above = np.tile(sim.GRID > 1.0, zones.n_robots + 1).astype(float)
    mean, share = [], []
    for _ in range(steps + 1):
        mean.append(p @ zones.weights)
        share.append(p @ above)
        p = p @ kernel
    return np.array(mean), np.array(share)


@pytest.mark.parametrize(
    ("s", "f", "tells"), [(0.05, 0.04, True), (0.3, 0.2, True), (0.3, 0.2, False)]
)
def test_global_chain_matches_its_process(s, f, tells):
    """The global chain (j, w), a step as N_r robot turns, against a Monte Carlo of that
    process with exact weights: E[w] and P(w > 1) over 40 steps, 3000 runs, within 4 standard
    errors at every step. (0.3, 0.2) gives N_r (s + f) = 2 a step, beyond a first-order step."""
    n, quiet, steps = 4, 0.7, 40
    mean, share = _global_chain_weights(
        sim.GlobalZones(n, np.array([s]), np.array([f]), quiet, tells), steps
    )
    w = mc_simulated_global(s, f, quiet, tells, n, steps, 3000, np.random.default_rng(11))
    se_mean = w.std(axis=1, ddof=1) / math.sqrt(w.shape[1])
    mc_share = (w > 1.0).mean(axis=1)
    edge = np.clip(mc_share, 1.0 / w.shape[1], 1.0 - 1.0 / w.shape[1])  # no zero SE when saturated
    se_share = np.sqrt(edge * (1.0 - edge) / w.shape[1])
    assert np.all(np.abs(mean - w.mean(axis=1)) <= 4 * se_mean + 1e-3)
    assert np.all(np.abs(share - mc_share) <= 4 * se_share)


@pytest.mark.slow
def test_global_chain_is_near_each_robots_own_draws():
    """The chain's turns are drawn with replacement; in the event backend each robot draws once
    a step. At s = 0.3, f = 0.2, 4 robots, the two differ by about 1.3 % in the database's
    steady E[w] (docs/model.md, section 11): 6000 runs of each robot once a step, within 3 %."""
    n, quiet, steps = 4, 0.7, 40
    mean, _ = _global_chain_weights(
        sim.GlobalZones(n, np.array([0.3]), np.array([0.2]), quiet, True), steps
    )
    w = mc_simulated_global(
        0.3, 0.2, quiet, True, n, steps, 6000, np.random.default_rng(5), each_once=True
    )
    rel = np.abs(mean[10:] - w.mean(axis=1)[10:]) / w.mean(axis=1)[10:]
    assert rel.max() < 0.03, rel.max()
