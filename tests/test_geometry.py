"""Arenas, zones and primitive probabilities against hand-computed values (section 3.1)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from swarmmap.config import load_config
from swarmmap.errors import ConfigError
from swarmmap.world.geometry import ZoneGrid, arena_from_config, constants_from_config, primitives


def test_zone_areas_cover_the_arena(arena):
    assert arena.zones.areas_m2.sum() == pytest.approx(arena.area_m2, rel=1e-12)


def test_zone_counts(config):
    assert arena_from_config("small", config).zones.n_zones == 80
    assert arena_from_config("big", config).zones.n_zones == 160
    assert arena_from_config("square", config).zones.n_zones == 16


def test_zone_of_centres_round_trips(arena):
    c = arena.zones.centres_m
    np.testing.assert_array_equal(
        arena.zones.zone_of(c[:, 0], c[:, 1]), np.arange(arena.zones.n_zones)
    )


def test_zone_of_polar_layout():
    grid = ZoneGrid.polar(0.5, 5, 16, 0.035)
    # 35 cm from the centre at 30 degrees: ring 3, sector 1 (22.5..45 degrees)
    x, y = 0.35 * math.cos(math.radians(30)), 0.35 * math.sin(math.radians(30))
    assert grid.zone_of(x, y) == 3 * 16 + 1
    # negative angles wrap to the last sectors
    assert grid.zone_of(0.15, -0.001) == 1 * 16 + 15


def test_usable_zones_hold_the_whole_patch(config):
    small = arena_from_config("small", config)
    # a 3.5 cm patch fits a 22.5 degree sector only where r sin(11.25 deg) >= 3.5 cm: rings 2-4
    assert small.zones.n_usable == 3 * 16
    big = arena_from_config("big", config)
    assert big.zones.n_usable == 7 * 16  # 5 cm patches: rings 3-9
    rng = np.random.default_rng(1)
    for arena in (small, big, arena_from_config("square", config)):
        half = arena.object_size_m / 2
        for z in np.flatnonzero(arena.zones.usable):
            cx, cy = arena.zones.centres_m[z]
            ang = rng.uniform(0, 2 * math.pi, 200)
            rad = half * np.sqrt(rng.uniform(0, 1, 200)) * 0.999
            assert np.all(arena.zones.zone_of(cx + rad * np.cos(ang), cy + rad * np.sin(ang)) == z)


def test_primitives_match_section_3_1(config):
    c = constants_from_config(config)
    small = primitives(arena_from_config("small", config), c)
    A = math.pi * 0.25
    assert small.p_s == pytest.approx(0.0038 / A)
    assert small.p_db == pytest.approx(math.pi * 0.01 / A)
    assert small.p_r == pytest.approx(math.pi * 0.01 / A)
    assert small.p_c == pytest.approx(math.pi * 0.09 / A)
    assert small.step_s == pytest.approx(0.0038 / (0.16 * 0.055))
    big = primitives(arena_from_config("big", config), c)
    assert big.p_db == pytest.approx(0.15**2)
    square = primitives(arena_from_config("square", config), c)
    assert square.p_s == pytest.approx(0.35 * 0.35 / 4 / 0.78**2)


def test_scales_and_calibrated_rates():
    cfg = load_config(
        overrides=[
            "model.p_s_scale=1.2",
            "model.rates.p_db=0.05",
            "model.p_db_scale=2",
            "model.radio_area_factor=2",
        ]
    )
    p = primitives(arena_from_config("small", cfg), constants_from_config(cfg))
    assert p.p_s == pytest.approx(1.2 * 0.0038 / (math.pi * 0.25))
    assert p.p_db == pytest.approx(0.1)
    assert p.p_c == pytest.approx(2 * math.pi * 0.09 / (math.pi * 0.25))


def test_probability_above_one_is_refused():
    cfg = load_config(overrides=["model.p_db_scale=100"])
    with pytest.raises(ConfigError, match=r"model\.p_db"):
        primitives(arena_from_config("small", cfg), constants_from_config(cfg))


def test_too_many_objects_is_refused():
    cfg = load_config(overrides=["arenas.small.n_objects=49"])
    with pytest.raises(ConfigError, match=r"0\.\.48"):
        arena_from_config("small", cfg)


def test_on_patch(config):
    a = arena_from_config("square", config)
    cx, cy = a.zones.centres_m[5]
    assert a.on_patch(5, cx + 0.08, cy - 0.08)
    assert not a.on_patch(5, cx + 0.09, cy)


def test_ring_index(config):
    """Polar rings from the centre out; square shells from the central cells to the wall."""
    big = arena_from_config("big", config).zones
    ring, n = big.ring_index()
    assert n == big.rings
    assert ring.tolist() == [z // big.sectors for z in range(big.n_zones)]
    square = arena_from_config("square", config).zones
    ring, n = square.ring_index()
    assert n == 2
    assert ring.reshape(4, 4).tolist() == [[1, 1, 1, 1], [1, 0, 0, 1], [1, 0, 0, 1], [1, 1, 1, 1]]
    five = ZoneGrid.square(5 * 0.195, 5, 0.05)
    assert five.ring_index()[0].reshape(5, 5)[2].tolist() == [2, 1, 0, 1, 2]


def test_zone_neighbours_are_adjacent(config):
    nb = arena_from_config("small", config).zones.neighbours()
    # ring 0, sector 0: outer ring and the two next sectors, no inner ring
    assert sorted(z for z in nb[0] if z >= 0) == [1, 15, 16]
    assert sorted(z for z in nb[16 * 2 + 5] if z >= 0) == [
        16 + 5,
        16 * 2 + 4,
        16 * 2 + 6,
        16 * 3 + 5,
    ]
    nb = arena_from_config("square", config).zones.neighbours()
    assert sorted(z for z in nb[0] if z >= 0) == [1, 4]
    assert sorted(z for z in nb[5] if z >= 0) == [1, 4, 6, 9]
