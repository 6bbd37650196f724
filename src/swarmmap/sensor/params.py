"""The sensor backend's parameters: the validated ``sensor`` config section as one frozen object.

The schema (``sensor:`` in ``data/config.schema.yaml``) is the one source of defaults; this
module only turns the validated mapping (``Scenario.options``) into a dataclass, derives the
values the kernel needs and packs them into the flat arrays the numba kernel reads. Index names
(``PF_*``, ``PI_*``) keep the packing readable on both sides.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any, Literal

import numpy as np
from numpy.typing import NDArray

from swarmmap.config import validate
from swarmmap.errors import ConfigError
from swarmmap.run.scenario import Scenario

__all__ = ["SensorParams", "pack", "params_for"]


@dataclass(frozen=True)
class SensorParams:
    """Every number of the sensor world and controller (see the schema for each key's meaning).

    Lengths in metres, times in seconds, angles in radians (converted from the config's
    degrees), speeds in m/s.
    """

    control_dt_s: float
    substeps: int
    solver_iterations: int
    collision_slop_m: float
    wall_segments: int
    robot_mass_kg: float
    wheel_base_m: float
    drive_max_force_n: float
    slip_noise: float
    ir_range_m: float
    ir_noise: float
    ir_angles: tuple[float, ...]
    wall_ir_angle: float
    ground_error: float
    compass_resolution: float
    compass_noise: float
    positioning: Literal["odometry", "kps"]
    kps_noise_m: float
    wall_reset: Literal["full", "radial", "none"]
    wall_reset_ir: float
    database_reset: bool
    meeting_ir: float
    meeting_release_m: float
    avoidance_bias: tuple[float, float]
    avoidance_left: tuple[float, ...]
    avoidance_right: tuple[float, ...]
    escape_after_s: float
    escape_speed: float
    exploration: bool
    exploration_turn: Literal["side", "aim"]
    exploration_memory: bool
    robot_contact: bool
    turn_speed: float
    global_forgetting: Literal["none", "broadcast"]
    forgetting: Literal["zone", "spot"]
    # from the scenario's constants (section 3.1)
    robot_radius_m: float
    top_speed_m_s: float
    radio_range_m: float
    robot_meeting_radius_m: float


def _options(scenario: Scenario) -> Mapping[str, Any]:
    """The validated ``sensor`` section; an empty mapping (e.g. a hand-built scenario) means
    every default, taken from the schema rather than repeated here."""
    opts = scenario.options
    if not opts:
        return validate({"sensor": {}})["sensor"]
    return opts


def params_for(scenario: Scenario) -> SensorParams:
    """The sensor parameters of a scenario (its ``options`` are the ``sensor`` config section)."""
    o = _options(scenario)
    c = scenario.constants
    arena = scenario.arena
    positioning = o["positioning"]
    if positioning == "auto":
        positioning = "kps" if arena.shape == "square" else "odometry"
    robot_radius = c.robot_diameter_m / 2
    if arena.shape == "round" and arena.radius_m <= 4 * robot_radius:
        raise ConfigError(
            f"arenas.{arena.name}",
            arena.size_m,
            "an arena much wider than a robot (sensor backend)",
        )
    dt = float(o["control_dt_s"])
    if dt * c.robot_speed_m_s > robot_radius:
        raise ConfigError(
            "sensor.control_dt_s",
            dt,
            "a cycle in which a robot moves less than its radius"
            f" (<= {robot_radius / c.robot_speed_m_s:.3g} s)",
        )
    return SensorParams(
        control_dt_s=dt,
        substeps=int(o["substeps"]),
        solver_iterations=int(o["solver_iterations"]),
        collision_slop_m=float(o["collision_slop_m"]),
        wall_segments=int(o["wall_segments"]),
        robot_mass_kg=float(o["robot_mass_kg"]),
        wheel_base_m=float(o["wheel_base_m"]),
        drive_max_force_n=float(o["drive_max_force_n"]),
        slip_noise=float(o["slip_noise"]),
        ir_range_m=float(o["ir_range_m"]),
        ir_noise=float(o["ir_noise"]),
        ir_angles=tuple(math.radians(a) for a in o["ir_angles_deg"]),
        wall_ir_angle=math.radians(o["wall_ir_angle_deg"]),
        ground_error=float(o["ground_error"]),
        compass_resolution=math.radians(o["compass_resolution_deg"]),
        compass_noise=math.radians(o["compass_noise_deg"]),
        positioning=positioning,
        kps_noise_m=float(o["kps_noise_m"]),
        wall_reset=o["wall_reset"],
        wall_reset_ir=float(o["wall_reset_ir"]),
        database_reset=bool(o["database_reset"]),
        meeting_ir=float(o["meeting_ir"]),
        meeting_release_m=float(o["meeting_release_m"]),
        avoidance_bias=(float(o["avoidance"]["bias"][0]), float(o["avoidance"]["bias"][1])),
        avoidance_left=tuple(float(w) for w in o["avoidance"]["left"]),
        avoidance_right=tuple(float(w) for w in o["avoidance"]["right"]),
        escape_after_s=float(o["avoidance"]["escape_after_s"]),
        escape_speed=float(o["avoidance"]["escape_speed"]),
        exploration=bool(o["exploration"]["enabled"]),
        exploration_turn=o["exploration"]["turn"],
        # an ablation key with no schema default, so that every run's spec stays as it was
        exploration_memory=bool(o["exploration"].get("memory", True)),
        robot_contact=bool(o.get("robot_contact", True)),  # an ablation key, likewise
        turn_speed=float(o["exploration"]["turn_speed"]),
        global_forgetting=o["global_forgetting"],
        forgetting=o["forgetting"],
        robot_radius_m=robot_radius,
        top_speed_m_s=c.robot_speed_m_s,
        # the radius of S_c = radio_area_factor pi r^2 (3.1; section 4 prints 2 pi 0.3^2)
        radio_range_m=c.radio_range_m * math.sqrt(c.radio_area_factor),
        robot_meeting_radius_m=c.robot_meeting_radius_m,
    )


# Indices of the kernel's float parameter vector.
PF_RADIUS = 0  # robot radius [m]
PF_WALL = 1  # arena radius (round) or half side (square) [m]
PF_IR_RANGE = 2
PF_IR_NOISE = 3
PF_WALL_RESET_IR = 4
PF_MEETING_IR = 5
PF_RELEASE = 6  # centre distance beyond which a meeting ends [m]
PF_VMAX = 7
PF_WHEEL_BASE = 8
PF_DT = 9
PF_SLIP = 10
PF_COMPASS_RES = 11
PF_COMPASS_NOISE = 12
PF_KPS_NOISE = 13
PF_RING_WIDTH = 14
PF_CELL = 15
PF_PATCH_HALF = 16  # patch radius (round) or half side (square) [m]
PF_DB_RADIUS = 17  # radius of S_d [m], for the occupancy statistics
PF_MEET_RADIUS = 18  # radius of S_r [m], for the occupancy statistics
PF_RADIO_RANGE = 19
PF_TURN_SPEED = 20  # fraction of top speed
PF_GROUND_ERROR = 21
PF_BIAS_L = 22
PF_BIAS_R = 23
PF_ESCAPE_AFTER = 24  # [s], 0: never
PF_ESCAPE_SPEED = 25  # fraction of top speed
N_PF = 26

# Indices of the kernel's integer parameter vector.
PI_SQUARE = 0  # 1 in the square arena
PI_RINGS = 1  # rings (round) or cells per side (square)
PI_SECTORS = 2
PI_DB = 3  # 1 when the database robot stands at the centre
PI_KPS = 4  # 1: positioning system instead of odometry
PI_WALL_RESET = 5  # 0 none, 1 full, 2 radial
PI_EXPLORE = 6  # 0 off, 1 side, 2 aim
PI_DB_RESET = 7  # 1: odometry reset on meeting the database
PI_FORGET_SPOT = 8  # 1: rule 2 on a pass over a zone's empty spot (sensor.forgetting: spot)
PI_MEMORY = 9  # 1: turn towards the least crossed neighbour; 0: a random one (an ablation)
PI_CONTACT = 10  # 1: workers collide and see each other; 0: they do not (an ablation)
N_PI = 11

_WALL_RESET = {"none": 0, "full": 1, "radial": 2}


def pack(
    p: SensorParams, scenario: Scenario, database_present: bool
) -> tuple[NDArray[np.float64], NDArray[np.int64]]:
    """The float and integer parameter vectors of the kernel."""
    arena = scenario.arena
    zones = arena.zones
    pf = np.zeros(N_PF)
    pf[PF_RADIUS] = p.robot_radius_m
    pf[PF_WALL] = arena.radius_m
    pf[PF_IR_RANGE] = p.ir_range_m
    pf[PF_IR_NOISE] = p.ir_noise
    pf[PF_WALL_RESET_IR] = p.wall_reset_ir
    pf[PF_MEETING_IR] = p.meeting_ir
    pf[PF_RELEASE] = 2 * p.robot_radius_m + p.ir_range_m + p.meeting_release_m
    pf[PF_VMAX] = p.top_speed_m_s
    pf[PF_WHEEL_BASE] = p.wheel_base_m
    pf[PF_DT] = p.control_dt_s
    pf[PF_SLIP] = p.slip_noise
    pf[PF_COMPASS_RES] = p.compass_resolution
    pf[PF_COMPASS_NOISE] = p.compass_noise
    pf[PF_KPS_NOISE] = p.kps_noise_m
    pf[PF_RING_WIDTH] = zones.ring_width_m
    pf[PF_CELL] = zones.cell_m
    pf[PF_PATCH_HALF] = arena.object_size_m / 2
    pf[PF_DB_RADIUS] = arena.database_radius_m
    pf[PF_MEET_RADIUS] = p.robot_meeting_radius_m
    pf[PF_RADIO_RANGE] = p.radio_range_m
    pf[PF_TURN_SPEED] = p.turn_speed
    pf[PF_GROUND_ERROR] = p.ground_error
    pf[PF_BIAS_L], pf[PF_BIAS_R] = p.avoidance_bias
    pf[PF_ESCAPE_AFTER] = p.escape_after_s
    pf[PF_ESCAPE_SPEED] = p.escape_speed
    pi = np.zeros(N_PI, dtype=np.int64)
    pi[PI_SQUARE] = int(arena.shape == "square")
    pi[PI_RINGS] = zones.rings
    pi[PI_SECTORS] = zones.sectors
    pi[PI_DB] = int(database_present)
    pi[PI_KPS] = int(p.positioning == "kps")
    pi[PI_WALL_RESET] = _WALL_RESET[p.wall_reset]
    pi[PI_EXPLORE] = 0 if not p.exploration else (1 if p.exploration_turn == "side" else 2)
    pi[PI_DB_RESET] = int(p.database_reset)
    pi[PI_FORGET_SPOT] = int(p.forgetting == "spot")
    pi[PI_MEMORY] = int(p.exploration_memory)
    pi[PI_CONTACT] = int(p.robot_contact)
    return pf, pi
