"""The analytic ``simulated`` variant (docs/model.md, section 11): its pieces, its wiring, and
its learning time against a Monte Carlo of the process it assumes."""

from __future__ import annotations

import math

import numpy as np
import pytest

from analytic_reference import mc_simulated_global, mc_simulated_zones
from swarmmap.analytic import VARIANTS, learning_time, model_result
from swarmmap.analytic import known_at_once as kao
from swarmmap.analytic import simulated as sim
from swarmmap.config import apply_overrides, load_config, validate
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
        ["event.see_given_crossing=0.97"],
        ["event.see_given_crossing=0.97", "event.exploration=walk"],
    ],
)
@pytest.mark.parametrize("arena", ["small", "big", "square"])
def test_zone_probabilities_are_the_event_backends(arena, overrides):
    """The event backend's per-zone law; with the exploration walk every crossing is
    scheduled and an occupied zone's entry sees with ``see``, so its sighting rate is
    cross * see (the walk does not read the lazy scheme's ``sight``)."""
    from swarmmap.events.zones import zone_rates
    from swarmmap.run.experiment import RunSpec, scenario_for

    config = load_config(overrides=overrides)
    sc = scenario_for(RunSpec("event", "local", arena, 2), config)
    rates = zone_rates(sc, config["event"]["ring_weights"].get(arena))
    cross, see, sight = sim.zone_probabilities(sc.arena, sc.primitives, config["event"])
    assert np.array_equal(cross, rates.cross)
    assert np.array_equal(see, rates.see)
    walk = config["event"]["exploration"] == "walk" and config["event"]["see_given_crossing"]
    assert np.array_equal(sight, rates.cross * rates.see if walk else rates.sight)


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


def test_weight_levels_split_one_sighting_told_first_hand_from_one_relayed():
    w = np.array([0.0, 1.0, 24.0, 25.0, 37.0, 38.0, 49.0, 50.0, 59.0, 60.0, 99.0])
    assert kao.weight_levels(w).tolist() == [0, 0, 1, 1, 1, 2, 2, 2, 2, 3, 3]


@pytest.mark.parametrize("n", [1, 2, 4, 6])
def test_all_known_is_section_2_3s_rule_on_the_levels_means(n):
    """Every count state against the memory's own threshold H (swarmmap.world.memory) on the
    weights it stands for: each zone at its level's mean."""
    from swarmmap.world.memory import threshold

    means = np.array([0.5, 24.75, 49.5, 88.0])
    got = kao.all_known(n, means)
    for state, known in zip(kao.level_counts(n), got, strict=True):
        w = np.repeat(means, state)
        bar = threshold(w.tolist())
        expect = state[0] == 0 and bar is not None and bool(np.all(w > max(bar, 1.0)))
        assert known == expect, (state, w)


@pytest.mark.parametrize("n", [1, 2, 3, 5])
def test_the_count_kernel_lumps_independent_zones(n):
    """The count chain's kernel against the product of n zones' kernels, summed over the
    ordered targets of each count state."""
    import itertools

    rng = np.random.default_rng(3)
    zone = rng.random((kao.N_LEVELS, kao.N_LEVELS))
    zone /= zone.sum(axis=1, keepdims=True)
    states = kao.level_counts(n)
    index = {tuple(c): i for i, c in enumerate(states.tolist())}
    brute = np.zeros((len(states), len(states)))
    for i, c in enumerate(states):
        levels = np.repeat(np.arange(kao.N_LEVELS), c)
        for target in itertools.product(range(kao.N_LEVELS), repeat=n):
            to = tuple(np.bincount(target, minlength=kao.N_LEVELS).tolist())
            brute[i, index[to]] += np.prod(zone[levels, list(target)])
    np.testing.assert_allclose(kao.count_kernel(zone, n), brute, atol=1e-15)


def test_one_objects_first_passage_is_its_zones_exit_from_level_0():
    zone = np.full((kao.N_LEVELS, kao.N_LEVELS), 0.05)
    zone[np.diag_indices(kao.N_LEVELS)] = 0.85
    means = np.tile([0.0, 24.75, 49.5, 90.0], (41, 1))
    surv, x, q = kao.first_passage(np.repeat(zone[None], 40, axis=0), means, 1)
    np.testing.assert_allclose(surv, 0.85 ** np.arange(41))
    np.testing.assert_allclose(x, [0.85**40])  # the mass still at level 0: all that is left
    np.testing.assert_allclose(q, [[0.85]])


def test_a_delivery_to_an_empty_zone_is_always_taken():
    """Rule 3 refuses only a tau older than the database's, so while it has w = 0 every
    delivery is taken; after, a share ``accept``."""
    proc, _ = _process("local", "small", 5)
    s, f = proc.occupied_rates()
    zones = sim.occupied_zones(proc, s, f)
    assert np.all(zones.accept[:, sim.S_STATE] < 1.0)
    robot = np.full((len(s), 2, sim.N_ROBOT_STATES), 1.0 / sim.N_ROBOT_STATES)
    per = zones._deliveries(robot) * zones.sub / zones.n_robots / robot.transpose(0, 2, 1)
    np.testing.assert_allclose(per[:, 1:, 0], zones.meet[:, 1:])
    np.testing.assert_allclose(per[:, 1:, 1], zones.meet[:, 1:] * zones.accept[:, 1:])


def test_a_relayed_sighting_reaches_the_database_averaged_once_more():
    """The knowers beside the sighter heard its (z, 99) through rule 3, w' = (w + 99) / 2:
    one of them delivers first with (k - 1) / k, leaving the database at (w + w') / 2."""
    one, _ = _process("local", "small", 1)
    assert sim.occupied_zones(one, *one.occupied_rates()).relayed == 0.0
    proc, _ = _process("local", "small", 5)
    zones = sim.occupied_zones(proc, *proc.occupied_rates())
    k_bar = 1.0 + 4 * proc.hearing()
    assert zones.relayed == pytest.approx(1.0 - 1.0 / k_bar)
    told = zones.maps[sim.S_STATE]
    np.testing.assert_allclose(told.sum(axis=1), 1.0)
    first, relay = (sim.GRID + 99.0) / 2.0, (3.0 * sim.GRID + 99.0) / 4.0
    expect = np.clip((1.0 - zones.relayed) * first + zones.relayed * relay, 0.0, 99.0)
    np.testing.assert_allclose(told @ sim.GRID, expect, atol=1e-9)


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
    slower."""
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
@pytest.mark.parametrize(
    ("n_robots", "n_objects", "bound"),
    [(1, 1, None), (2, 1, None), (5, 1, None), (3, 4, 0.10), (5, 4, 0.12)],
)
def test_the_learning_time_matches_its_process(n_robots, n_objects, bound):
    """The variant against the step-by-step Monte Carlo of the process it assumes, with the
    exact threshold H over the objects' weights, 2000 runs. One object: H is w > 1 and the
    count chain the zone itself (the first-order kernel, the grid, copies taken at the
    database's weight), within 3 standard errors. Four: the weights lumped into levels
    (:mod:`.known_at_once`), each level's zones at its mean in H, which costs a few per cent
    (measured -8.7 % and -6.4 % at 3 and 5 robots; docs/model.md, section 11): within the
    relative ``bound``."""
    proc, pr = _process("local", "small", n_robots, n_objects)
    s, f = proc.occupied_rates()
    zones = sim.occupied_zones(proc, s, f)
    model = sim.simulated_learning_time(proc).mean_steps
    steps = mc_simulated_zones(zones, s, f, pr.p_db, n_objects, 2000, np.random.default_rng(7))
    assert (steps > 0).all()
    se = steps.std(ddof=1) / math.sqrt(steps.size)
    if bound is None:
        assert abs(model - steps.mean()) < 3 * se, (model, steps.mean(), se)
    else:
        assert abs(model / steps.mean() - 1.0) < bound, (model, steps.mean(), se)


@pytest.mark.slow
@pytest.mark.parametrize(("n_robots", "bound"), [(1, 0.10), (3, 0.08)])
def test_global_learning_time_with_four_objects_matches_its_process(n_robots, bound):
    """Global communication, four objects: the variant against the Monte Carlo of its chain's
    turns (tests/analytic_reference.mc_simulated_global) per object zone, learned at the first
    step where every object's weight clears the exact H, 3000 runs."""
    proc, _ = _process("global", "square", n_robots, 4)
    s, f = proc.occupied_rates()
    gz = sim.global_zones(proc, s, f)
    model = sim.simulated_learning_time(proc).mean_steps
    runs, steps = 3000, 1500
    rng = np.random.default_rng(5)
    pick = np.argsort(rng.random((runs, len(s))), axis=1)[:, :4]
    kinds, inv = np.unique(np.stack([s, f]), axis=1, return_inverse=True)
    w = np.zeros((steps + 1, runs, 4))
    for k in range(kinds.shape[1]):
        mask = inv[pick] == k
        if mask.any():
            w[:, mask] = mc_simulated_global(
                kinds[0, k], kinds[1, k], gz.quiet, gz.tells, n_robots, steps, int(mask.sum()), rng
            )
    pos = w > 0
    count = pos.sum(axis=2)
    hi = np.where(pos, w, -np.inf).max(axis=2)
    lo = np.where(pos, w, np.inf).min(axis=2)
    mean = np.where(pos, w, 0.0).sum(axis=2) / np.maximum(count, 1)
    bar = np.maximum(((hi - lo) / 2 + mean) / 2, 1.0)
    learned = (count == 4) & (w > bar[:, :, None]).all(axis=2)
    assert learned.any(axis=0).all()
    first = learned.argmax(axis=0)
    assert abs(model / first.mean() - 1.0) < bound, (model, first.mean())


SWEEP = [
    "event.exploration=walk",
    "model.sweep.first_entry=0.59",
    "model.sweep.first_entry_cv=0.76",
    "model.sweep.revisit_cv=0.68",
]


@pytest.mark.parametrize("sweep", [False, True])
def test_the_compiled_transient_is_the_plain_one(sweep):
    """The compiled loop of :func:`transient` (levels, the relay's four non-zeros per row,
    acceptance at w = 0, several sub-steps, the robots' entries at copy 0 conditioned on no
    delivery; with ``sweep``, robots from N at copy 0 sighting at the sweep's hazard h_t)
    against LocalZones.robots_step and apply, each step's robot chain built by hand."""
    config = validate(apply_overrides(CONFIG, SWEEP)) if sweep else CONFIG
    proc, _ = _process("local", "small", 12, 4, config=config)
    kinds, _ = proc.zone_kinds()
    first = proc.first_hazard(kinds)
    assert (first is not None) == sweep
    assert first is None or len(first) > 60  # the 60 steps below are the sweep's head
    zones = sim.occupied_zones(proc, kinds[0], kinds[1], first)
    assert zones.sub > 1
    assert zones.relayed > 0
    n_k, g = kinds.shape[1], len(sim.GRID)
    r0 = np.zeros((n_k, 2, sim.N_ROBOT_STATES))
    r0[:, :, sim.N_STATE] = 1.0
    p0 = np.zeros((n_k, g))
    p0[:, 0] = 1.0
    lev = kao.weight_levels(sim.GRID)
    tr = sim.transient(zones, p0, r0, lev)
    ind = (lev[None, :] == np.arange(kao.N_LEVELS)[:, None]).astype(float)
    cur, robot = p0, r0
    for t in range(60):
        np.testing.assert_allclose(tr.occ[t], cur @ ind.T, atol=1e-12)
        np.testing.assert_allclose(tr.wsum[t], (cur * sim.GRID) @ ind.T, atol=1e-10)
        step = zones
        if first is not None:
            e0 = np.stack(
                [
                    sim.local_robot_chain(a, b, copy_positive=False, s_first=first[t, k])
                    for k, (a, b) in enumerate(zip(kinds[0], kinds[1], strict=True))
                ]
            )
            step = sim.LocalZones(zones.n_robots, e0, zones.ep, zones.meet, zones.accept)
        robot = step.robots_step(robot)
        split = cur[:, None, :] * ind[None]
        for _ in range(zones.sub):
            split = zones.apply(split, robot)
        np.testing.assert_allclose(tr.flux[t], split @ ind.T, atol=1e-12)
        cur = split.sum(axis=1)


def test_the_tail_keeps_to_the_states_the_chain_can_reach():
    """Two objects, a level never occupied (its row carried as staying): the tail's chain
    has no such closed class (rho < 1), and S beyond the transient is the count chain's own."""
    zone = np.eye(kao.N_LEVELS)
    zone[0, :2] = [0.9, 0.1]
    zone[1, 1:3] = [0.9, 0.1]  # level 3 is never reached
    means = np.tile([0.0, 20.0, 49.5, 90.0], (31, 1))
    surv, x, q = kao.first_passage(np.repeat(zone[None], 30, axis=0), means, 2)
    assert max(abs(np.linalg.eigvals(q))) < 1.0
    full = kao.count_kernel(zone, 2)
    known = kao.all_known(2, means[0])
    y = np.zeros(len(known))
    y[np.flatnonzero(kao.level_counts(2)[:, 0] == 2)[0]] = 1.0
    expect = [1.0]
    for _ in range(80):
        y = y @ full
        y[known] = 0.0
        expect.append(y.sum())
    np.testing.assert_allclose(surv, expect[:31], atol=1e-14)
    tail = [float(x @ np.linalg.matrix_power(q, k) @ np.ones(len(x))) for k in range(1, 51)]
    np.testing.assert_allclose(tail, expect[31:], atol=1e-14)


def test_too_many_objects_for_the_count_chain_is_one_clear_error():
    many = load_config(overrides=[f"arenas.small.n_objects={sim.MAX_STATIC_OBJECTS + 1}"])
    with pytest.raises(ConfigError, match="n_objects"):
        model_result(many, "local", "small", 2, variant="simulated")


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
