"""The robots' sweep in the analytic ``simulated`` variant (:mod:`swarmmap.analytic.sweep`):
the phase-type laws, the first sighting's hazard, the chains that step it, and the learning
time against a Monte Carlo of the process it assumes."""

from __future__ import annotations

import math

import numpy as np
import pytest

from analytic_reference import first_sighting_steps, mc_simulated_zones
from swarmmap.analytic import known_at_once as kao
from swarmmap.analytic import simulated as sim
from swarmmap.analytic import sweep
from swarmmap.analytic.sweep import SweepLaw, first_sighting_hazard, phases
from swarmmap.config import apply_overrides, load_config, validate
from swarmmap.errors import ConfigError
from swarmmap.world.geometry import arena_from_config, constants_from_config, primitives

LAW = SweepLaw(0.59, 0.76, 0.68)
"""About what the event backend's walk gives in the small arena (docs/hierarchy.md)."""
SWEEP = [
    "event.exploration=walk",
    f"model.sweep.first_entry={LAW.first_entry}",
    f"model.sweep.first_entry_cv={LAW.first_entry_cv}",
    f"model.sweep.revisit_cv={LAW.revisit_cv}",
]


def _process(comm, arena, n_robots, n_objects, sets=SWEEP):
    config = validate(apply_overrides(load_config(), sets))
    ar = arena_from_config(arena, config)
    pr = primitives(ar, constants_from_config(config))
    return sim.process_from_config(config, ar, pr, comm, n_robots, n_objects), pr


@pytest.mark.parametrize("cv", [0.3, 0.5, 0.68, 0.77, 1.0, 1.6])
def test_a_phase_type_law_has_the_given_mean_and_cv(cv):
    alpha, t = phases(7.0, cv)
    inv = np.linalg.inv(-t)
    mean = alpha @ inv @ np.ones(len(alpha))
    second = 2.0 * alpha @ inv @ inv @ np.ones(len(alpha))
    assert alpha.sum() == pytest.approx(1.0)
    assert mean == pytest.approx(7.0, rel=1e-12)
    assert math.sqrt(second - mean**2) / mean == pytest.approx(cv, rel=1e-9)


def test_a_memoryless_sweep_is_a_constant_hazard():
    """First entry and revisits exponential at the zone's rate: every step's hazard is
    1 - exp(-c q), a Poisson stream of crossings thinned by q."""
    cross, see = np.array([0.02, 0.17]), np.array([0.5, 0.9])
    h = first_sighting_hazard(SweepLaw(1.0, 1.0, 1.0), cross, see)
    np.testing.assert_allclose(h, np.broadcast_to(-np.expm1(-cross * see), h.shape), rtol=1e-9)


@pytest.mark.parametrize(
    ("law", "cross", "see"),
    [
        (SweepLaw(0.59, 0.2, 0.68), 0.002, 0.5),
        (SweepLaw(1.0, 0.15, 0.3), 0.001, 0.9),
        (LAW, 0.01, 1e-8),
    ],
)
def test_the_hazard_settles_at_its_chains_slowest_rate(law, cross, see):
    """A first entry of 25 or 45 Erlang phases in a zone rarely crossed: its first steps'
    hazards are below 1e-40 (1 - S(t) / S(t - 1) reads 0 there), yet the table settles at
    1 - e^lambda, lambda the generator's largest eigenvalue; as it does for a sighting rate of
    1e-10 a step."""
    h = first_sighting_hazard(law, np.array([cross]), np.array([see]))[:, 0]
    *_, q = sweep._first_sighting_chain(law, cross, see)
    settled = -math.expm1(float(np.max(np.linalg.eigvals(q).real)))
    assert (h >= 0.0).all()
    assert h[-1] == pytest.approx(settled, rel=1e-4, abs=0.0)


@pytest.mark.parametrize(
    ("cross", "see", "start", "start_see"),
    [
        (0.05, 0.5, 0.0, 0.5),
        (0.17, 0.9, 0.0, 0.9),
        (0.17, 0.9, 0.0625, 0.9),
        (0.05, 0.5, 0.3, 0.5),
        (0.05, 0.4, 0.3, 0.9),  # the start's sighting in the right zone, the entries' not all
    ],
)
def test_the_hazard_gives_the_first_sightings_law(cross, see, start, start_see):
    """S(t) = prod (1 - h) against 40 000 draws of the first sighting's step, each drawn
    jump by jump on its continuous clock (tests/analytic_reference.py), the robot starting in
    the zone with ``start`` (its start a visit, event.start_visit, seeing with ``start_see``):
    within the DKW band at level 1e-3 at every step; and step 1's hazard holds the start's
    sightings."""
    h = first_sighting_hazard(
        LAW, np.array([cross]), np.array([see]), np.array([start]), np.array([start_see])
    )[:, 0]
    n = 40_000
    steps = first_sighting_steps(
        phases(LAW.first_entry / cross, LAW.first_entry_cv),
        phases(1.0 / cross, LAW.revisit_cv),
        np.full(n, see),
        np.random.default_rng(3),
        np.full(n, start),
        np.full(n, start_see),
    )
    assert h[0] >= start * start_see
    horizon = int(np.quantile(steps, 0.999))
    hz = np.concatenate([h, np.full(max(0, horizon - len(h)), h[-1])])[:horizon]
    model = np.cumprod(1.0 - hz)
    empirical = np.array([(steps > t).mean() for t in range(1, horizon + 1)])
    band = math.sqrt(math.log(2 / 1e-3) / (2 * n))
    assert np.max(np.abs(model - empirical)) < band
    # and the sweep is faster than independent crossings at the same rate
    assert model.sum() < np.cumprod(np.full(horizon, 1.0 + np.expm1(-cross * see))).sum()


def test_the_global_chain_steps_the_sweeps_hazard():
    """GlobalZones.run with the sweep: each step's whole kernel (its sub-step kernel raised to
    N_r) applied to the distribution by hand; the non-knowers' rate moves only where w = 0."""
    proc, _ = _process("global", "square", 3, 4)
    kinds, _ = proc.zone_kinds()
    first = proc.first_hazard(kinds)
    gz = sim.global_zones(proc, kinds[0], kinds[1], first=first)
    one = gz._sub_kernel(first[0])
    np.testing.assert_allclose(one.sum(axis=2), 1.0, atol=1e-12)
    changed = np.flatnonzero(np.abs(one - gz._sub_kernel(None)).sum(axis=(0, 2)) > 0)
    assert set(changed) <= set(range(0, (gz.n_robots + 1) * len(sim.GRID), len(sim.GRID)))
    g = len(sim.GRID)
    p0 = np.zeros((kinds.shape[1], (gz.n_robots + 1) * g))
    p0[:, 0] = 1.0
    lev = kao.weight_levels(sim.GRID)
    tr = gz.run(p0, lev)
    states = np.tile(lev, gz.n_robots + 1)
    ind = (states[None, :] == np.arange(kao.N_LEVELS)[:, None]).astype(float)
    cur = p0
    for t in range(len(first) + 5):
        one = gz._sub_kernel(first[min(t, len(first) - 1)])
        whole = np.stack([np.linalg.matrix_power(m, gz.sub) for m in one])
        np.testing.assert_allclose(tr.occ[t], cur @ ind.T, atol=1e-12)
        nxt = np.einsum("ks,kst->kt", cur, whole)
        cur = nxt


@pytest.mark.parametrize("tells", [False, True])
def test_the_global_rows_at_w_0_are_the_chain_at_the_robots_rates(tells):
    """The sub-step kernel with the sweep against the chain built at the rates it gives: at
    w = 0 with no knower every robot sights at h, so the row is the one of the chain at
    s = h; with j knowers the N_r - j sight at h and the j at s, each a turn's 1 / N_r."""
    n, g, quiet = 4, len(sim.GRID), 0.8
    s, f, h = np.array([0.03, 0.05]), np.array([0.01, 0.0]), np.array([0.07, 0.002])
    gz = sim.GlobalZones(n, s, f, quiet, tells)
    got = gz._sub_kernel(h)
    np.testing.assert_allclose(got[:, 0], sim.GlobalZones(n, h, f, quiet, tells)._base[:, 0])
    heard = quiet if tells else 0.0
    for j in range(1, n + 1):
        want = np.zeros((2, (n + 1) * g))
        sights = ((n - j) * h + j * s) / n
        want[:, n * g : (n + 1) * g] += quiet * sights[:, None] * sim._MAPS[sim.S_STATE][0]
        want[:, min(n, j + 1) * g] += (1 - quiet) * (n - j) * h / n
        want[:, j * g] += (1 - quiet) * j * s / n + 1 - sights - j * f / n
        want[:, (j - 1) * g : j * g] += heard * (j * f / n)[:, None] * sim._MAPS[sim.F_STATE][0]
        want[:, (j - 1) * g] += (1 - heard) * j * f / n
        np.testing.assert_allclose(got[:, j * g], want, atol=1e-15)


def test_a_walk_needs_the_sweeps_law_and_independent_crossings_ignore_it():
    with pytest.raises(ConfigError, match=r"model\.sweep\.first_entry"):
        _process("local", "small", 2, 4, ["event.exploration=walk"])
    proc, _ = _process("local", "small", 2, 4, SWEEP[1:])
    assert proc.sweep is None
    assert _process("local", "small", 2, 4)[0].sweep == LAW


@pytest.mark.slow
@pytest.mark.parametrize(("n_robots", "bound"), [(1, 0.08), (4, 0.12)])
def test_the_learning_time_with_a_sweep_matches_its_process(n_robots, bound):
    """Four objects, small arena: the variant against the step-by-step Monte Carlo of its
    process in which each robot's first sighting of each object's zone is drawn on its
    continuous clock from the sweep's law (tests/analytic_reference.first_sighting_steps), the
    later sightings at s, a robot's start zone a visit (event.start_visit); 2000 runs, within
    the relative ``bound`` (measured -4.5 % and -7.3 %; without the sweep the levels cost
    -8.7 % at 3 robots)."""
    proc, pr = _process("local", "small", n_robots, 4)
    s, f = proc.occupied_rates()
    zones = sim.occupied_zones(proc, s, f)
    model = sim.simulated_learning_time(proc).mean_steps
    cross, see, start = proc.cross, s / proc.cross, proc.start_shares()

    def first_step(pick, rng):
        c = cross[pick]
        steps = np.zeros(pick.shape, dtype=np.int64)
        for value in np.unique(c):  # one law per crossing rate
            at = c == value
            steps[at] = first_sighting_steps(
                phases(LAW.first_entry / value, LAW.first_entry_cv),
                phases(1.0 / value, LAW.revisit_cv),
                see[pick][at],
                rng,
                start[pick][at],
            )
        return steps

    steps = mc_simulated_zones(
        zones, s, f, pr.p_db, 4, 2000, np.random.default_rng(11), first_step=first_step
    )
    assert (steps > 0).all()
    plain = sim.simulated_learning_time(_process("local", "small", n_robots, 4, [])[0]).mean_steps
    assert model < plain  # the sweep is faster than independent crossings
    assert abs(model / steps.mean() - 1.0) < bound, (model, steps.mean())


def test_the_kinds_part_zones_by_their_start_share():
    """Ring weights that give every zone one crossing rate (a ring's weight its number of
    zones), under the walk: the occupied zones' (s, f, cross) are all alike, and the kinds
    part them by their area share, a robot's chance to start in them, which the first
    sighting's hazard reads."""
    ar = arena_from_config("small", load_config())
    ring, _ = ar.zones.ring_index()
    usable = np.asarray(ar.zones.usable)
    weights = np.bincount(ring).tolist()
    flat = [f"event.ring_weights={{small: {weights}}}", "event.see_given_crossing=0.5"]
    proc, _ = _process("local", "small", 2, 4, [*SWEEP, *flat])
    s, f = proc.occupied_rates()
    assert np.unique(np.stack([s, f, proc.cross]), axis=1).shape[1] == 1
    shares = np.unique(np.asarray(ar.zones.areas_m2)[usable])
    kinds, counts = proc.zone_kinds()
    assert kinds.shape[1] == len(shares) > 1
    assert counts.sum() == usable.sum()
