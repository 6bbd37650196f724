"""Sensor backend, whole runs: physics bounds, odometry, exploration, meetings, radio, determinism.

Every run here is seeded; the long ones simulate minutes in about a second.
"""

from __future__ import annotations

import math
import os
import subprocess
import sys
from collections import Counter

import numpy as np
import pytest

pytest.importorskip("pymunk")
pytest.importorskip("numba")

from swarmmap.config import load_config
from swarmmap.run.experiment import RunSpec, dumps, run, scenario_for, seed_sequence
from swarmmap.run.scenario import Streams
from swarmmap.sensor import kernel
from swarmmap.sensor.controller import exploration_turn, least_crossed_neighbour
from swarmmap.sensor.radio import Broadcast, Radio
from swarmmap.sensor.simulate import Simulation
from swarmmap.studies import primitives
from swarmmap.world.memory import Memory

pytestmark = pytest.mark.sensor


def _sim(arena="small", comm="local", n=2, poses=None, overrides=(), seed=0, **kw):
    spec = RunSpec("sensor", comm, arena, n, seed=seed, **kw)
    # the literal reading (the positioning system in the square arena, rule 2 by zone)
    sc = scenario_for(spec, load_config(overrides=["reading=literal", *overrides]))
    return Simulation(sc, Streams.from_seed_sequence(seed_sequence(spec)), poses=poses)


def _run_for(sim, seconds):
    while sim.t < seconds - 1e-9:
        sim.step()
    return sim.outcome(sim.t, False)


# ---- physics ----


@pytest.mark.slow
@pytest.mark.parametrize(
    ("arena", "comm", "n", "seconds"),
    [("big", "local", 15, 600.0), ("small", "local", 10, 600.0), ("square", "global", 4, 600.0)],
)
def test_robots_stay_inside_and_apart(arena, comm, n, seconds):
    """Over 10 simulated minutes no robot leaves the arena by more than 1 mm or overlaps
    another (or the database) by more than 5 mm, and every robot keeps moving."""
    sim = _sim(arena, comm, n, seed=11)
    r = sim.params.robot_radius_m
    wall = sim.scenario.arena.radius_m
    worst_db = 0.0
    crossings = np.zeros(n)
    last = sim.ist[:, kernel.IS_TZONE].copy()
    while sim.t < seconds:
        sim.step()
        if sim.cycles % 10 == 0:
            xy = sim.positions()
            rho = np.hypot(xy[:, 0], xy[:, 1])
            if sim.database_present:
                worst_db = max(worst_db, float(np.max(2 * r - rho)))
            if arena == "square":
                assert np.all(np.max(np.abs(xy), axis=1) + r <= wall + 0.001)
            else:
                assert np.all(rho + r <= wall + 0.001)
        tz = sim.ist[:, kernel.IS_TZONE]
        crossings += tz != last
        last = tz.copy()
    motion = sim.outcome(sim.t, False).extra["motion"]
    assert motion["max_wall_overrun_m"] <= 0.001
    assert motion["max_robot_overlap_m"] <= 0.005
    assert worst_db <= 0.005
    # nobody got stuck for good: every robot crossed zones steadily (several per minute)
    assert crossings.min() >= seconds / 60 * 5


# ---- odometry ----


@pytest.mark.slow
def test_odometry_error_bounded_with_resets():
    """Dead reckoning drifts; resets at walls and the database keep it to a few centimetres."""
    reset = _run_for(_sim("big", n=5, seed=4), 600.0).extra["odometry"]
    no_reset = ["sensor.wall_reset=none", "sensor.database_reset=false"]
    drift = _run_for(_sim("big", n=5, seed=4, overrides=no_reset), 600.0).extra["odometry"]
    assert reset["max_error_m"] < 0.1
    assert reset["mean_error_m"] < 0.025
    assert drift["mean_error_m"] > 2 * reset["mean_error_m"]
    assert drift["max_error_m"] > 1.5 * reset["max_error_m"]
    assert drift["wrong_zone_fraction"] > reset["wrong_zone_fraction"]


def test_positioning_system_in_the_square_arena():
    out = _run_for(_sim("square", "global", n=2, seed=2), 60.0).extra
    assert out["positioning"] == "kps"
    # 5 mm per coordinate: |error| is Rayleigh with mean 5 mm * sqrt(pi/2)
    assert out["odometry"]["mean_error_m"] == pytest.approx(0.005 * math.sqrt(math.pi / 2), rel=0.1)


def test_database_meeting_resets_odometry():
    sim = _sim(
        "small",
        n=1,
        poses=np.array([[0.12, 0.0, math.pi]]),
        overrides=["sensor.exploration.enabled=false"],
    )
    sim.fs[0, kernel.FS_EX] += 0.05  # a wrong estimate
    for _ in range(40):
        sim.step()
        if sim.events["db_meeting"]:
            break
    assert sim.events["db_meeting"] == 1
    assert np.hypot(*(sim.estimates()[0] - sim.positions()[0])) < 0.002


# ---- exploration ----


def test_least_crossed_neighbour_and_turn_direction():
    counts = np.array([5, 3, 3, 9, 1, 7])
    assert least_crossed_neighbour(counts, np.array([0, 3, 5, -1]), 0.0) == 0
    assert least_crossed_neighbour(counts, np.array([1, 2, 3, -1]), 0.0) == 1
    assert least_crossed_neighbour(counts, np.array([1, 2, 3, -1]), 0.99) == 2
    assert least_crossed_neighbour(counts, np.array([-1, -1, -1, -1]), 0.5) == -1
    # a target to the left turns left (+1), to the right turns right (-1), never past it
    angle, d = exploration_turn(0.0, 0.0, 0.0, 1.0, 1.0, 2, 0.999)
    assert d == 1.0
    assert angle == pytest.approx(math.pi / 4, rel=1e-2)
    angle, d = exploration_turn(0.0, 0.0, 0.0, 1.0, -1.0, 2, 0.5)
    assert d == -1.0
    assert angle == pytest.approx(math.pi / 8)
    angle, d = exploration_turn(0.0, 0.0, 0.0, 1.0, -1.0, 1, 0.5)  # side: U[0, pi]
    assert d == -1.0
    assert angle == pytest.approx(math.pi / 2)


def test_exploration_prefers_less_visited_zones():
    """With the exploration module the robots cover the rings; without, obstacle avoidance
    alone follows the wall (the paper's reason for the module)."""
    on = _run_for(_sim("small", n=3, seed=5), 400.0).extra["ring_visit_frequency"]
    off = _run_for(
        _sim("small", n=3, seed=5, overrides=["sensor.exploration.enabled=false"]), 400.0
    ).extra["ring_visit_frequency"]
    area = _sim("small", n=1).ring_area
    assert off[-1] > 0.8
    assert on[-1] < 0.5
    # closer to uniform coverage of the floor
    assert np.abs(np.array(on) - area).sum() < 0.5 * np.abs(np.array(off) - area).sum()


def test_exploration_without_memory_turns_at_random_neighbours():
    """The memory ablation keeps the turns, so the robots still leave the wall, but picks the
    neighbour at random: another motion from the same draws; ``memory: true`` is the default."""
    base = _run_for(_sim("small", n=3, seed=5), 200.0)
    same = _run_for(_sim("small", n=3, seed=5, overrides=["sensor.exploration.memory=true"]), 200.0)
    free = _run_for(
        _sim("small", n=3, seed=5, overrides=["sensor.exploration.memory=false"]), 200.0
    )
    assert same.extra["ring_visit_frequency"] == base.extra["ring_visit_frequency"]
    assert free.extra["ring_visit_frequency"] != base.extra["ring_visit_frequency"]
    assert free.events["exploration_turn"] > 0
    assert free.extra["ring_visit_frequency"][-1] < 0.8


def test_the_revisit_counts_are_every_robots_true_zone_reentries():
    """The kernel's revisit law (``extra.revisit_counts``: re-entries, the sum of the steps
    since the robot's previous entry of the zone, the sum of their squares) and its sweep's
    counts per ring (``extra.sweep_counts``) equal a recount from every robot's true zone
    observed after each control cycle; with spot forgetting the spot-miss exposure is the
    unseen visits of occupied zones."""
    spec = RunSpec("sensor", "local", "small", 3, duration_s=150.0, seed=9)
    sc = scenario_for(spec, load_config())
    zone = [-1] * 3
    entries: list[list[tuple[int, float]]] = [[], [], []]

    def observe(sim, t, _events):
        for i, z in enumerate(sim.ist[:, kernel.IS_TZONE].tolist()):
            if z != zone[i]:
                zone[i] = z
                entries[i].append((z, t / sc.primitives.step_s))

    sim = Simulation(sc, Streams.from_seed_sequence(seed_sequence(spec)), observer=observe)
    extra = sim.run().extra
    gaps = []
    for seq in entries:
        last: dict[int, float] = {}
        for z, t in seq:
            if z in last:
                gaps.append(t - last[z])
            last[z] = t
    count, total, squares = extra["revisit_counts"]
    assert count == len(gaps) > 100
    assert total == pytest.approx(sum(gaps), rel=1e-9)
    assert squares == pytest.approx(float(np.sum(np.square(gaps))), rel=1e-9)
    # the sweep's counts per ring: revisits, first entries by a crossing (the start zone at
    # t = 0 excluded, counted once per robot and zone) and the pairs never entered
    ring, n_rings = sc.arena.zones.ring_index()
    revisit, first = np.zeros((n_rings, 3)), np.zeros((n_rings, 3))
    never = np.zeros(n_rings, dtype=int)
    for seq in entries:
        assert seq[0][1] == 0.0
        last = {seq[0][0]: 0.0}
        for z, t in seq[1:]:
            row, x = (revisit, t - last[z]) if z in last else (first, t)
            row[ring[z]] += (1.0, x, x * x)
            last[z] = t
        for z in set(range(sc.arena.zones.n_zones)) - set(last):
            never[ring[z]] += 1
    sweep = extra["sweep_counts"]
    assert np.allclose(sweep["revisit"], revisit, rtol=1e-9)
    assert np.allclose(sweep["first"], first, rtol=1e-9)
    assert sweep["never"] == never.tolist()
    assert first[:, 0].sum() + never.sum() == 3 * (sc.arena.zones.n_zones - 1)
    assert np.sum(sweep["revisit"], axis=0)[0] == count
    assert np.sum(sweep["revisit"], axis=0)[0] + first[:, 0].sum() == sum(
        extra["crossings_per_ring"]
    )
    # normalised by the rings' visit rates: a sweep between a perfect one (0) and
    # independent crossings (1)
    law = primitives.pooled_sweep([{"spec": {"n_robots": 3}, "extra": extra}], 0.95)
    assert 0.4 < law["revisit_cv"]["value"] < 0.95
    assert 0.3 < law["first_entry"]["value"] < 0.95
    assert law["censored"] < 0.05
    seen, visits = extra["see_counts"]
    assert extra["spot_miss_counts"][1] == visits - seen


def test_workers_without_contact_pass_through_each_other():
    """The contact ablation (``sensor.robot_contact: false``): eight workers crowded in the
    small arena overlap and never meet by IR, where with contact (the default) they keep apart
    within the physics' slop and meet; walls still stop them."""
    crowd = {}
    for contact in ("true", "false"):
        sim = _sim("small", n=8, seed=2, overrides=[f"sensor.robot_contact={contact}"])
        crowd[contact] = _run_for(sim, 120.0)
    touching, ghosts = crowd["true"].extra["motion"], crowd["false"].extra["motion"]
    assert touching["max_robot_overlap_m"] < 0.01
    assert ghosts["max_robot_overlap_m"] > 0.03  # two 5.5 cm robots half through each other
    assert crowd["true"].rates["p_r"] > 0
    assert crowd["false"].rates["p_r"] == 0
    assert ghosts["max_wall_overrun_m"] < 0.01


def test_exploration_turns_towards_the_chosen_zone():
    """Each exploration turn starts towards the least crossed neighbour (sign of the turn)."""
    sim = _sim("small", n=1, seed=8)
    checked = 0
    for _ in range(4000):
        before = sim.fs[0, kernel.FS_TURN]
        counts = sim.cnt[0].copy()
        ez_before = sim.ist[0, kernel.IS_EZONE]
        sim.step()
        ez = sim.ist[0, kernel.IS_EZONE]
        if before == 0.0 and sim.fs[0, kernel.FS_TURN] > 0.0 and ez != ez_before:
            nb = sim.znb[ez]
            counts[ez] += 1
            low = min(counts[z] for z in nb if z >= 0)
            ex, ey = sim.estimates()[0]
            psi = sim.fs[0, kernel.FS_PSI]
            sides = set()
            for z in nb:
                if z >= 0 and counts[z] == low:
                    cx, cy = sim.zcent[z]
                    delta = (math.atan2(cy - ey, cx - ex) - psi + math.pi) % (2 * math.pi) - math.pi
                    sides.add(1.0 if delta >= 0 else -1.0)
            assert sim.fs[0, kernel.FS_TDIR] in sides
            checked += 1
    assert checked > 50


# ---- meetings and radio ----


def test_hand_placed_meeting_transfers_one_entry_each_way():
    quiet = ["sensor.exploration.enabled=false", "sensor.slip_noise=0", "sensor.ir_noise=0"]
    poses = np.array([[0.25, 0.0, 0.0], [0.40, 0.0, math.pi]])
    sim = _sim("small", n=2, poses=poses, overrides=quiet)
    sim.workers[0].see(40, 1.0)
    sim.workers[1].see(41, 2.0)
    for _ in range(40):
        sim.step()
        if sim.events["robot_meeting"]:
            break
    assert sim.events["robot_meeting"] == 1
    assert sim.events["transfer"] == 2
    assert sim.workers[1].w[40] == pytest.approx(49.5)
    assert sim.workers[0].w[41] == pytest.approx(49.5)
    # the pair stays in one meeting while close
    for _ in range(10):
        sim.step()
    assert sim.events["robot_meeting"] == 1


def test_database_meeting_merges_and_copies_back():
    sim = _sim(
        "small",
        n=1,
        poses=np.array([[0.15, 0.0, math.pi]]),
        overrides=["sensor.exploration.enabled=false"],
    )
    sim.workers[0].see(50, 3.0)
    sim.database.see(60, 2.0)
    for _ in range(40):
        sim.step()
        if sim.events["db_meeting"]:
            break
    assert sim.events["db_meeting"] == 1
    assert sim.database.w[50] == pytest.approx(49.5)
    assert sim.workers[0].w == sim.database.w
    assert sim.workers[0].tau == sim.database.tau
    assert sim.trace.incorrect[-1] + sim.trace.correct[-1] >= 1


def _memories(n, zones=160):
    return [Memory(zones) for _ in range(n)]


def test_local_broadcast_range_and_interference():
    events: Counter[str] = Counter()
    radio = Radio("local", 0.3, np.random.default_rng(0), events)
    xy = np.array([[0.0, 0.0], [0.2, 0.0], [0.45, 0.0], [0.7, 0.0]])
    mems, db = _memories(4), Memory(160)
    # one broadcaster: robot 1 is in range (0.2 m), 2 and 3 are not
    radio.broadcast([Broadcast(0, 7, 99.0, 1.0)], xy, mems, db)
    assert mems[1].w[7] == pytest.approx(49.5)
    assert mems[2].w[7] == 0.0
    assert mems[3].w[7] == 0.0
    assert max(db.w) == 0.0  # the database learns only by meetings under local comm
    # two broadcasters in the same cycle: robot 1 hears both, so neither; robot 3 only robot 2
    radio.broadcast([Broadcast(0, 8, 99.0, 2.0), Broadcast(2, 9, 99.0, 2.0)], xy, mems, db)
    assert mems[1].w[8] == 0.0
    assert mems[1].w[9] == 0.0
    assert mems[3].w[9] == pytest.approx(49.5)
    assert events["broadcast_lost"] == 2  # robot 1 loses both messages
    # P_c bookkeeping: per broadcaster, the other workers within range
    assert radio.exposed == 3 * 3
    assert radio.in_range == 1 + 1 + 2


def test_radio_range_is_the_radius_of_s_c():
    """The sensor's radio reaches the radius of S_c = radio_area_factor pi r^2, as P_c = S_c / A
    has it in the event and analytic backends: section 4's 2 pi 0.3^2 is a range of 0.3 sqrt 2."""
    assert _sim().params.radio_range_m == pytest.approx(0.3)
    doubled = _sim(overrides=["model.radio_area_factor=2"])
    assert doubled.params.radio_range_m == pytest.approx(0.3 * math.sqrt(2.0))
    assert doubled.radio.range2 == pytest.approx(2 * 0.3**2)


def test_global_broadcast_heard_by_all_unless_two_at_once():
    events: Counter[str] = Counter()
    radio = Radio("global", 0.3, np.random.default_rng(0), events)
    xy = np.array([[0.0, 0.0], [5.0, 0.0], [9.0, 0.0]])
    mems, db = _memories(3), Memory(160)
    assert radio.broadcast([Broadcast(0, 7, 99.0, 1.0)], xy, mems, db)
    assert mems[2].w[7] == pytest.approx(49.5)
    assert db.w[7] == pytest.approx(49.5)
    assert not radio.broadcast(
        [Broadcast(0, 8, 99.0, 2.0), Broadcast(1, 9, 99.0, 2.0)], xy, mems, db
    )
    assert db.w[8] == 0.0
    assert mems[2].w[9] == 0.0
    # one sender with two messages in a cycle is one broadcaster: both heard
    radio.broadcast([Broadcast(1, 10, 99.0, 3.0), Broadcast(1, 11, 1.0, 3.0)], xy, mems, db)
    assert db.w[10] == pytest.approx(49.5)
    assert db.w[11] == pytest.approx(0.5)
    # no meetings exchange under global communication
    radio.meet(0, 1, mems)
    assert events["transfer"] == 0


# ---- runs ----


def test_same_seed_same_bytes_other_seed_other_bytes():
    cfg = load_config()
    spec = RunSpec("sensor", "local", "small", 4, period_s=20.0, duration_s=60.0, seed=9)
    a = dumps(run(spec, cfg))
    b = dumps(run(spec, cfg))
    assert a == b
    other = dumps(run(RunSpec(**{**spec.__dict__, "seed": 10}), cfg))
    assert other != a


def test_run_contract_and_measured_rates():
    cfg = load_config()
    out = run(RunSpec("sensor", "local", "small", 5, duration_s=300.0, seed=3), cfg)
    assert out["duration_s"] == 300.0
    assert set(out["rates"]) == {"p_s", "p_r", "p_db", "p_c"}
    for name, (k, n) in out["extra"]["rate_counts"].items():
        assert out["rates"][name] == pytest.approx(k / n)
    # the same unit as the model's primitives: within an order of magnitude of S/A
    prim = scenario_for(RunSpec("sensor", "local", "small", 5), cfg).primitives
    for name in ("p_s", "p_r", "p_db"):
        assert prim.__dict__[name] / 10 < out["rates"][name] < prim.__dict__[name] * 10
    freq = out["extra"]["ring_visit_frequency"]
    assert len(freq) == 5
    assert sum(freq) == pytest.approx(1.0)
    assert out["events"]["sighting"] > 0
    assert out["events"]["db_meeting"] > 0
    # global, square arena: no database robot in the arena, so no P_db; no P_c (infinite range)
    g = run(RunSpec("sensor", "global", "square", 2, duration_s=60.0, seed=3), cfg)
    assert "p_db" not in g["rates"]
    assert "p_c" not in g["rates"]
    assert g["extra"]["database_present"] is False


def test_static_run_stops_when_learned():
    cfg = load_config()
    out = run(RunSpec("sensor", "global", "square", 4, seed=1), cfg)
    assert out["learned"]
    assert out["duration_s"] == out["learning_time_s"]
    assert out["series"]["correct"][-1] == out["n_objects"]


@pytest.mark.slow
def test_missing_pymunk_is_one_line_exit_2():
    code = (
        "import sys; sys.modules['pymunk'] = None\n"
        "from swarmmap.cli import main\n"
        "sys.exit(main(['run', '--backend', 'sensor', '--comm', 'local', '--arena', 'small',"
        " '--robots', '2', '--duration', '1']))\n"
    )
    proc = subprocess.run(
        [sys.executable, "-c", code],
        capture_output=True,
        text=True,
        env={**os.environ, "PYTHONWARNINGS": "ignore"},
        check=False,
    )
    assert proc.returncode == 2
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1
    assert "pymunk" in lines[0]
    assert "pip install" in lines[0]
    assert proc.stdout == ""


def test_a_sighting_in_the_first_control_cycle_reaches_the_database():
    """A robot placed on a patch sees it in the first cycle, at t = 0; rule 3 takes what is
    told only when it is newer than the entry, so the memories start before it (tau = -1):
    one robot under global communication, every right-zone sighting of a run of two cycles is
    known to the database (a Memory started at tau = 0 refuses a message of t = 0)."""
    assert not Memory(4).hear(1, 99.0, 0.0)
    assert Memory(4, never=-1.0).hear(1, 99.0, 0.0)
    cfg = load_config()
    started = 0
    for i in range(40):
        out = run(RunSpec("sensor", "global", "square", 1, duration_s=0.05, seed=8, replica=i), cfg)
        seen = out["extra"]["sightings"]["right_zone"]
        started += seen
        assert out["series"]["correct"][-1] == seen
    assert started >= 4
