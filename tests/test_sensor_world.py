"""Sensor backend, world and sensors: batch state, IR against pymunk rays and geometry."""

from __future__ import annotations

import math

import numpy as np
import pytest

pytest.importorskip("pymunk")
pytest.importorskip("numba")

from swarmmap.config import load_config
from swarmmap.run.experiment import RunSpec, scenario_for, seed_sequence
from swarmmap.run.scenario import Streams
from swarmmap.sensor import kernel
from swarmmap.sensor.controller import body_velocity
from swarmmap.sensor.params import pack, params_for
from swarmmap.sensor.simulate import Simulation
from swarmmap.sensor.world import HIT_DB, HIT_NONE, HIT_WALL, World

pytestmark = pytest.mark.sensor

QUIET = [
    "sensor.ir_noise=0",
    "sensor.slip_noise=0",
    "sensor.exploration.enabled=false",
    "sensor.avoidance.escape_after_s=0",
]


def _scenario(arena="small", comm="local", n=2, overrides=(), **kw):
    spec = RunSpec("sensor", comm, arena, n, **kw)
    return spec, scenario_for(spec, load_config(overrides=list(overrides)))


def _sim(arena="small", comm="local", n=2, poses=None, overrides=QUIET, seed=0, **kw):
    spec, sc = _scenario(arena, comm, n, overrides, seed=seed, **kw)
    return Simulation(sc, Streams.from_seed_sequence(seed_sequence(spec)), poses=poses)


def test_batch_view_follows_the_bodies():
    sim = _sim("big", n=6, overrides=())
    for _ in range(40):
        sim.step()
    np.testing.assert_allclose(sim.positions(), sim.world.positions(), atol=1e-12)
    headings = np.array([b.angle for b in sim.world.robots])
    np.testing.assert_allclose(sim.headings(), headings, atol=1e-12)


def _random_cluster(arena_name, rng, n=6):
    """Poses packed near a wall (and, round arenas, near the database) so rays hit things."""
    _, sc = _scenario(arena_name, n=n)
    r = 0.0275
    wall = sc.arena.radius_m
    poses = []
    while len(poses) < n:
        if rng.random() < 0.5:
            x, y = rng.uniform(-0.12, 0.12, size=2)
        else:
            a = rng.uniform(-math.pi, math.pi)
            rho = wall - r - rng.uniform(0.001, 0.05)
            x, y = rho * math.cos(a), rho * math.sin(a)
            if sc.arena.shape == "square":
                x, y = np.clip([x, y], -(wall - r - 0.001), wall - r - 0.001)
        if math.hypot(x, y) < 2 * r + 0.002:
            continue
        if any(math.hypot(x - p[0], y - p[1]) < 2 * r + 0.002 for p in poses):
            continue
        poses.append((x, y, rng.uniform(-math.pi, math.pi)))
    return np.array(poses)


@pytest.mark.parametrize(
    ("arena", "comm"),
    [
        ("small", "local"),
        *(
            pytest.param(a, c, marks=pytest.mark.slow)
            for a, c in (("big", "local"), ("square", "local"), ("square", "global"))
        ),
    ],
)
def test_ir_kernel_matches_pymunk_rays(arena, comm):
    """Every noise-free reading equals one pymunk segment query within 0.003 (0.15 mm).

    The kernel uses the exact circular wall; pymunk a 256-gon lying outside it by at most
    R (1/cos(pi/256) - 1) = 0.08 mm (big arena), 0.0015 in reading along the normal and a
    little more along oblique rays (0.0024 measured). Square walls agree to rounding.
    """
    rng = np.random.default_rng(7)
    n_hits = {HIT_WALL: 0, HIT_DB: 0, "robot": 0}
    for _ in range(20):
        poses = _random_cluster(arena, rng, n=8)
        sim = _sim(arena, comm, n=len(poses), poses=poses)
        ir, hits = sim.ir(), sim.ir_hits()
        th = sim.headings()
        for i in range(sim.n):
            for k, a in enumerate(sim.angles):
                ref, what = sim.world.ray_reading(i, th[i] + a, walls_only=(k == 8))
                assert abs(ref - ir[i, k]) <= 0.003, (i, k, ref, ir[i, k])
                if ref > 0.01:
                    assert hits[i, k] == what
                    n_hits["robot" if what >= 0 else what] += 1
                if k == 8:
                    assert hits[i, k] in (HIT_WALL, HIT_NONE)
    assert n_hits[HIT_WALL] > 20
    assert n_hits["robot"] > 20
    if sim.database_present:
        assert n_hits[HIT_DB] > 0
    else:
        assert n_hits[HIT_DB] == 0


def test_ir_reading_is_the_analytic_distance():
    """Facing the wall at rim distance d reads 1 - d/range; a robot in front reads the same."""
    rng_m = 0.05
    d = 0.02
    wall = 0.5
    x = wall - 0.0275 - d
    sim = _sim("small", n=1, poses=np.array([[x, 0.0, 0.0]]))
    ir = sim.ir()[0]
    # sensor 8 (walls only) looks along the heading, straight at the wall
    assert ir[8] == pytest.approx(1 - d / rng_m, abs=1e-12)
    # sensors 2 and 3 (+-12 degrees): the chord to the circle
    t = -x * math.cos(math.radians(12)) + math.sqrt(
        (x * math.cos(math.radians(12))) ** 2 - (x * x - wall * wall)
    )
    assert ir[2] == pytest.approx(1 - (t - 0.0275) / rng_m, abs=1e-12)
    assert ir[3] == pytest.approx(ir[2], abs=1e-12)
    # robot 1 straight ahead of robot 0, rim to rim 0.03 m; robot 0 faces it, 9th IR ignores it
    poses = np.array([[0.2, 0.0, 0.0], [0.2 + 0.055 + 0.03, 0.0, math.pi / 2]])
    sim = _sim("small", n=2, poses=poses)
    ir = sim.ir()
    hits = sim.ir_hits()
    assert hits[0, 8] == HIT_NONE
    assert ir[0, 8] == 0.0
    # ray at +12 degrees: chord distance to a circle of radius r at centre distance D
    D, r = 0.055 + 0.03, 0.0275
    a = math.radians(12)
    t = D * math.cos(a) - math.sqrt(r * r - (D * math.sin(a)) ** 2)
    assert hits[0, 2] == 1
    assert ir[0, 2] == pytest.approx(1 - (t - r) / rng_m, abs=1e-12)
    # nothing within range behind
    assert ir[0, 6] == 0.0
    assert hits[0, 6] == HIT_NONE


def test_ground_sensor_on_and_off_a_patch():
    base = _sim("small", n=1, poses=np.array([[0.0, 0.3, 0.0]]))
    zone = base.objects.zones[0]
    cx, cy = base.scenario.arena.zones.centres_m[zone]
    half = base.scenario.arena.object_size_m / 2
    on = _sim("small", n=1, poses=np.array([[cx, cy, 0.0]]))
    assert on.objects.zones[0] == zone  # same environment stream, same world
    assert on.events["sighting"] == 1
    assert on.workers[0].w[zone] == 99.0
    # just beyond the patch's rim: bare floor
    ux, uy = cx / math.hypot(cx, cy), cy / math.hypot(cx, cy)
    off = _sim(
        "small", n=1, poses=np.array([[cx + ux * (half + 0.003), cy + uy * (half + 0.003), 0.0]])
    )
    assert off.events["sighting"] == 0
    assert max(off.workers[0].w) == 0.0


def test_zone_of_twin_matches_geometry():
    rng = np.random.default_rng(3)
    for arena in ("small", "big", "square"):
        _, sc = _scenario(arena)
        pf, pi = pack(params_for(sc), sc, True)
        pts = rng.uniform(-1.2 * sc.arena.radius_m, 1.2 * sc.arena.radius_m, size=(500, 2))
        want = sc.arena.zones.zone_of(pts[:, 0], pts[:, 1])
        got = [kernel.zone_of(x, y, pf, pi) for x, y in pts]
        assert list(want) == got


def test_body_velocity_lands_on_the_arc():
    theta, vl, vr, base, dt = 0.3, 0.05, 0.16, 0.053, 0.05
    vx, vy, w = body_velocity(theta, vl, vr, base, dt)
    v = (vl + vr) / 2
    radius = v / w
    # exact end of the arc
    x = radius * (math.sin(theta + w * dt) - math.sin(theta))
    y = -radius * (math.cos(theta + w * dt) - math.cos(theta))
    assert vx * dt == pytest.approx(x, rel=1e-12)
    assert vy * dt == pytest.approx(y, rel=1e-12)


def test_world_checks_pymunk_body_order():
    _, sc = _scenario("small")
    w = World(sc.arena, params_for(sc), np.array([[0.2, 0.0, 0.0], [-0.2, 0.0, 1.0]]), True)
    assert w.body_in.shape == (5, 5)
    np.testing.assert_allclose(w.body_in[0, 1:3], [0.2, 0.0])
    np.testing.assert_allclose(w.body_in[2, 0], 1.0)
