"""The event backend's exploration walk (event.exploration: walk, swarmmap.events.walk).

A robot is in one zone and moves to a neighbour at event.crossings_per_step per step: back to
the zone it came from with probability walk_back, else into a least crossed neighbour with
probability walk_follow (when the neighbours' counts differ). Sightings come from the moves: an
entered occupied zone is seen with probability event.see_given_crossing.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy import stats

from _events_helpers import scenario, simulation, spec
from swarmmap.config import load_config
from swarmmap.errors import ConfigError
from swarmmap.events import kernels
from swarmmap.events.walk import Walk
from swarmmap.events.zones import zone_rates
from swarmmap.run.experiment import RunSpec, run
from swarmmap.world.geometry import arena_from_config


def _square():
    return arena_from_config("square", load_config()).zones


def test_moves_enter_neighbours_and_are_counted():
    zones = _square()
    nb = zones.neighbours()
    walk = Walk(zones, 3, 2.0, 0.5, 0.2, np.random.default_rng(1))
    for _ in range(600):
        for r in range(3):
            here = walk.zone[r]
            assert walk.move(r) in nb[here]
    # every move counted once, plus the start zone
    assert walk.counts.sum() == 3 * 600 + 3
    assert walk.shares["back"][1] == 3 * 599


def test_the_gaps_give_the_crossings_per_step():
    walk = Walk(_square(), 1, 2.5, 1.0, None, np.random.default_rng(2))
    moves = 20000
    last = [walk.next_move(0) for _ in range(moves)][-1]
    # a Poisson process at 2.5 a step: 20000 moves in 8000 steps, sd sqrt(20000) / 2.5
    assert abs(last - moves / 2.5) < 4 * np.sqrt(moves) / 2.5


def test_following_the_least_crossed_neighbour_sweeps_the_arena_sooner():
    """Section 2.3's memory: a walk that always enters a least crossed neighbour has visited
    all 16 zones of the square after fewer moves than a walk without memory (follow None:
    any neighbour alike)."""

    def cover(follow: float | None, seed: int) -> int:
        walk = Walk(_square(), 1, 1.0, follow, None, np.random.default_rng(seed))
        seen = {walk.zone[0]}
        moves = 0
        while len(seen) < 16:
            seen.add(walk.move(0))
            moves += 1
        return moves

    memory = [cover(1.0, s) for s in range(200)]
    memoryless = [cover(None, s) for s in range(200)]
    assert stats.mannwhitneyu(memory, memoryless, alternative="less").pvalue < 1e-6
    assert min(memory) >= 15


def test_sightings_come_from_the_moves():
    """One robot, four objects in the square (16 equal zones), see_given_crossing s: the walk
    visits the zones evenly, so each object is seen at crossings_per_step / 16 * s per step;
    the run's sighting rate P_s is within 4 standard errors of it."""
    per_step, see = 2.0, 0.5
    cfg = load_config(
        overrides=[
            "event.exploration=walk",
            f"event.crossings_per_step={per_step}",
            f"event.see_given_crossing={see}",
            "event.walk_back=0.1",
            "event.walk_follow=0.5",
        ]
    )
    spec = RunSpec("event", "global", "square", 1, duration_s=3000.0, seed=5)
    out = run(spec, cfg)
    steps = out["extra"]["steps"]
    expected = per_step / 16 * see
    se = np.sqrt(expected / (steps * 4))
    assert abs(out["rates"]["p_s"] - expected) < 4 * se
    seen, entries = out["extra"]["see_counts"]
    assert stats.binomtest(int(seen), int(entries), see).pvalue > 1e-3


STILL = (
    "event.exploration=walk",
    "event.crossings_per_step=0.000001",  # no move in the first steps
    "model.p_s_scale=0.000001",  # a crossing's P_s A / (c S_zone) <= 1 (unused: see_given)
    "event.see_given_crossing=1",
)
"""Walking robots that stay in their start zone and see every object they visit."""


@pytest.mark.parametrize("start_visit", [True, False])
def test_a_robots_start_zone_is_a_visit(start_visit):
    """event.start_visit: with see_given_crossing 1 and no move in the first step, every robot
    placed in an occupied zone has sighted its object after step 1, recorded in that zone at
    w = 99 (as a sensor robot placed there passes over its patch before it leaves; its
    odometry starts exact, so wrong_zone 1 does not move it); counted as an entry of an
    occupied zone. Without it no robot has seen anything yet."""
    over = (
        *STILL,
        "event.wrong_zone=1",  # every later sighting in a wrong zone, not the start's
        f"event.start_visit={str(start_visit).lower()}",
    )
    placed = 0
    for seed in range(12):
        sim = simulation(overrides=over, comm="global", arena="square", n=4, seed=seed)
        start = list(sim.walk.zone)
        sim.start()
        sim.env.run(until=1.99)
        assert sim.walk.zone == start  # nobody moved
        on = [z for z in start if sim.obj_at[z] >= 0]
        placed += len(on)
        for r, z in enumerate(start):
            w = sim.workers[r].w
            if start_visit and sim.obj_at[z] >= 0:
                assert w[z] == 99.0
            elif not start_visit:
                assert not w.any()
        assert sim.see_counts == ([len(on), len(on)] if start_visit else [0, 0])
        assert sim.n_sighting == (len(on) if start_visit else 0)
    assert placed >= 4


def test_the_robots_that_see_at_their_start_jam_each_other():
    """Every robot starts at one instant: under global communication with a jamming window
    shorter than the step, the robots that see at their start broadcast in step 1's first
    window, so that the database hears a start sighting only when it is the only one (as
    the sensor robots' first control cycle), and later windows are drawn again."""
    over = (
        *STILL,
        "event.jamming_window_s=0.01",
        "event.global_forgetting=none",
    )
    seen = {0: 0, 1: 0, 2: 0}
    for seed in range(40):
        sim = simulation(overrides=over, comm="global", arena="square", n=2, seed=seed)
        start = list(sim.walk.zone)
        sim.start()
        sim.env.run(until=1.99)
        sighters = sum(sim.obj_at[z] >= 0 for z in start)
        seen[min(sighters, 2)] += 1
        heard = int((sim.database.w > 0).sum())
        assert heard == (1 if sighters == 1 else 0), (seed, start, sighters, heard)
        assert sim.n_jammed == (2 if sighters == 2 else 0)
        assert (sim._scratch[kernels.S_PINNED] == -1).all()
    assert seen[1] > 0
    assert seen[2] > 0


def test_the_start_window_is_pinned_under_local_communication_too():
    """Local communication, every robot within range (P_c = 1), no meeting: a robot that does
    not see at its start hears a start sighting only when it is the only one (the two
    sighters broadcast in one window), and the sighters never hear each other."""
    over = (
        *STILL,
        "event.jamming_window_s=0.01",
        "model.rates.p_c=1",
        "model.rates.p_r=0.000000001",
        "model.rates.p_db=0.000000001",
    )
    cases = set()
    for seed in range(60):
        sim = simulation(overrides=over, comm="local", arena="square", n=3, seed=seed)
        start = list(sim.walk.zone)
        sim.start()
        sim.env.run(until=1.99)
        sighters = [r for r, z in enumerate(start) if sim.obj_at[z] >= 0]
        cases.add(min(len(sighters), 2))
        for r in range(3):
            told = int((sim.workers[r].w > 0).sum()) - (r in sighters)
            assert told == (1 if len(sighters) == 1 and r not in sighters else 0), (seed, r)
    assert cases == {0, 1, 2}


def test_a_walk_run_is_reproducible():
    cfg = load_config(overrides=["event.exploration=walk", "event.crossings_per_step=2.0"])
    spec = RunSpec("event", "local", "small", 3, seed=11, replica=2)
    first, second = run(spec, cfg), run(spec, cfg)
    for out in (first, second):
        out.pop("cpu_s", None)
    assert first == second
    assert first["extra"]["walk_counts"]["back"][1] > 0


def _refused(overrides, ideal, key):
    """The simulation refuses ``key``, and its rates alone already do (zone_rates: what the
    calibration's overlay search checks before any run), with the same line."""
    with pytest.raises(ConfigError, match=rf"event\.{key}") as by_rates:
        zone_rates(scenario(spec(ideal=ideal), overrides))
    with pytest.raises(ConfigError, match=rf"event\.{key}") as by_simulation:
        simulation(overrides=overrides, ideal=ideal)
    assert str(by_rates.value) == str(by_simulation.value)


@pytest.mark.parametrize(
    ("overrides", "ideal"),
    [(("event.exploration=walk",), True), (("event.exploration=walk", "event.plain=true"), False)],
)
def test_the_walk_refuses_the_ideal_and_plain_schemes(overrides, ideal):
    _refused(overrides, ideal, "exploration")


def test_the_revisit_law_of_a_walk_without_memory_is_kacs():
    """A walk without memory is a simple random walk on the zone graph: its stationary law
    puts a zone of degree d at d / 2|E|, so the mean number of moves between two entries of a
    zone is 2|E| / d (Kac), which differs between the square's corner, edge and inner cells.
    The walk's own counts (``revisits``, on its clock) equal those recomputed from its
    entries."""
    zones = _square()
    degree = np.array([len(row) for row in zones.neighbour_lists()])
    walk = Walk(zones, 1, 2.0, None, None, np.random.default_rng(4))
    entries = [(walk.zone[0], 0.0, 0)]
    for k in range(1, 60001):
        t = walk.next_time(0)
        entries.append((walk.move(0), t, k))
    last: dict[int, tuple[float, int]] = {}
    gaps, moves = [], {z: [] for z in range(zones.n_zones)}
    for z, t, k in entries:
        if z in last:
            gaps.append(t - last[z][0])
            moves[z].append(k - last[z][1])
        last[z] = (t, k)
    count, total, squares = walk.revisits
    assert count == len(gaps)
    assert total == pytest.approx(sum(gaps))
    assert squares == pytest.approx(np.sum(np.square(gaps)))
    for z in range(zones.n_zones):
        m = np.asarray(moves[z], dtype=float)
        kac = degree.sum() / degree[z]
        assert abs(m.mean() - kac) < 4 * m.std() / np.sqrt(m.size), (z, m.mean(), kac)
    assert len({degree.sum() / d for d in degree}) == 3  # corner, edge and inner cells


def test_the_rule_sweeps_more_evenly_than_a_walk_without_memory():
    """Section 2.3's rule revisits a zone at more regular times: the CV of its revisit times is
    below the memoryless walk's (whose geometric-like law has CV near 1)."""

    def cv(follow: float | None) -> float:
        walk = Walk(_square(), 2, 2.0, follow, None, np.random.default_rng(6))
        for _ in range(3000):
            for r in range(2):
                walk.next_time(r)
                walk.move(r)
        n, s, q = walk.revisits
        return float(np.sqrt(q / n - (s / n) ** 2) / (s / n))

    rule, memoryless = cv(1.0), cv(None)
    assert rule < 0.8 < 0.9 < memoryless


def test_a_sighting_in_a_wrong_zone_writes_an_incorrect_entry():
    """With event.wrong_zone 1 every sighting is recorded in a neighbour of the object's zone.
    With one object no neighbour holds another, so every entry the database gets is incorrect
    and it never learns; the run reports every sighting as a wrong-zone one."""
    cfg = load_config(
        overrides=["event.exploration=walk", "event.crossings_per_step=2.0", "event.wrong_zone=1"]
    )
    spec = RunSpec("event", "global", "square", 2, n_objects=1, duration_s=300.0, seed=3)
    out = run(spec, cfg)
    made = out["extra"]["sightings"]
    assert made["wrong_zone"] > 5
    assert made["right_zone"] == 0
    assert max(out["series"]["correct"]) == 0
    assert max(out["series"]["incorrect"]) > 0


@pytest.mark.parametrize(
    ("overrides", "ideal", "key"),
    [
        (("event.wrong_zone=0.1",), False, "wrong_zone"),
        (("event.plain=true", "event.wrong_zone=0.1"), True, "wrong_zone"),
        (("event.forgetting=spot", "event.spot_miss=0.1"), False, "spot_miss"),
        (("event.forgetting=zone", "event.exploration=walk", "event.spot_miss=0.1"), False,
         "spot_miss"),
    ],
)  # fmt: skip
def test_the_position_errors_effects_need_scheduled_crossings(overrides, ideal, key):
    _refused(overrides, ideal, key)


def test_the_sweep_counts_are_a_recount_of_the_walks_entries():
    """``Walk.sweep_counts`` (extra.sweep_counts) per ring: the revisit gaps, the first-entry
    times since the start (the start zone's first entry by a move is a revisit) and the (robot,
    zone) pairs never entered, equal a recount from the walk's log of entries; a short walk
    leaves pairs never entered, and the run's extra carries the same layout."""
    zones = _square()
    ring, n_rings = zones.ring_index()
    walk = Walk(zones, 2, 2.0, 1.0, None, np.random.default_rng(8))
    log = [[(walk.zone[r], 0.0)] for r in range(2)]
    for _ in range(12):
        for r in range(2):
            t = walk.next_time(r)
            log[r].append((walk.move(r), t))
    revisit = np.zeros((n_rings, 3))
    first = np.zeros((n_rings, 3))
    never = np.zeros(n_rings, dtype=int)
    for entries in log:
        start, _ = entries[0]
        last = {start: 0.0}  # the start zone counts as entered at the start
        for z, t in entries[1:]:
            row, x = (revisit, t - last[z]) if z in last else (first, t)
            row[ring[z]] += (1.0, x, x * x)
            last[z] = t
        for z in set(range(zones.n_zones)) - set(last):
            never[ring[z]] += 1
    out = walk.sweep_counts(steps=40.0)
    assert np.allclose(out["revisit"], revisit)
    assert np.allclose(out["first"], first)
    assert out["never"] == never.tolist()
    assert sum(out["never"]) > 0 < revisit[:, 0].sum()
    assert sum(out["never"]) + first[:, 0].sum() == 2 * (zones.n_zones - 1)
    assert np.asarray(out["revisit"])[:, 0].sum() == walk.revisits[0]
    per_ring = np.bincount(ring, minlength=n_rings)
    assert out["exposure_steps"] == (2 * 40.0 * per_ring).tolist()
    cfg = load_config(overrides=["event.exploration=walk", "event.crossings_per_step=2.0"])
    extra = run(RunSpec("event", "global", "square", 2, duration_s=100.0, seed=3), cfg)["extra"]
    counts = extra["sweep_counts"]
    assert np.asarray(counts["revisit"])[:, 0].sum() == extra["revisit_counts"][0]
    assert len(counts["first"]) == len(counts["never"]) == n_rings
    assert counts["exposure_steps"][0] == 2 * extra["steps"] * per_ring[0]
