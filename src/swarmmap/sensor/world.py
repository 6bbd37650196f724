"""The physical world of a sensor run: a pymunk space with walls, database robot and workers.

Section 2.1/2.2: round arenas of 1 m and 2 m with the database robot, a static Khepera, at the
centre; the 0.78 m square arena where the database is an off-arena radio station (it stands at
the centre only under local communication). Workers are 5.5 cm discs.

Each worker is a dynamic body of infinite moment (its heading changes only through the
commanded turn rate, never through contacts) driven through a kinematic *control body* and a
``PivotJoint`` with ``max_bias = 0``: the joint pulls the robot's velocity towards the control
body's with at most ``drive_max_force_n``, and contacts are solved together with it, so a robot
pushing a wall stops instead of sinking in (pymunk's tank example). State goes in
and out through :mod:`pymunk.batch` in one call each: bodies are stored robot, control, robot,
control, ..., then the space's static body, an order checked once at construction.
"""

from __future__ import annotations

import itertools
import math

import numpy as np
import pymunk
import pymunk.batch as batch
from numpy.typing import NDArray

from swarmmap.errors import ConfigError, SwarmmapError
from swarmmap.sensor.params import SensorParams
from swarmmap.world.geometry import Arena

__all__ = [
    "CAT_DB",
    "CAT_ROBOT",
    "CAT_WALL",
    "HIT_DB",
    "HIT_NONE",
    "HIT_WALL",
    "World",
    "random_poses",
]

CAT_WALL = 0b001
CAT_ROBOT = 0b010
CAT_DB = 0b100

# What an IR ray hit: a worker's index (>= 0) or one of these.
HIT_NONE = -1
HIT_DB = -2
HIT_WALL = -3

_IN_FIELDS = batch.BodyFields.ANGLE | batch.BodyFields.POSITION | batch.BodyFields.VELOCITY
_OUT_FIELDS = batch.BodyFields.VELOCITY | batch.BodyFields.ANGULAR_VELOCITY
_WALL_THICKNESS_M = 0.01


def random_poses(
    arena: Arena, n: int, radius_m: float, database: bool, rng: np.random.Generator
) -> NDArray[np.float64]:
    """Non-overlapping start poses (x, y, heading), shape (n, 3), uniform over the free floor.

    Rejection sampling: a robot keeps 5 mm from the wall, the database and the others.
    """
    gap = 0.005
    half = arena.radius_m - radius_m - gap
    # Random sequential placement jams near 55 % cover; refuse beyond half the floor at once
    # (1000 robots in the small arena searched for minutes before giving up).
    floor = math.pi * half**2 if arena.shape == "round" else (2 * half) ** 2
    most = int(0.5 * floor / (math.pi * (radius_m + gap / 2) ** 2))
    if n > most:
        raise ConfigError(
            "--robots",
            n,
            f"at most {most} in the {arena.name} arena for the sensor backend (robots placed "
            "at random without overlap cover at most half the floor)",
        )
    poses = np.zeros((n, 3))
    placed = 0
    tries = 0
    while placed < n:
        tries += 1
        if tries > 10000 * max(n, 1):
            raise SwarmmapError(
                f"cannot place {n} robots in the {arena.name} arena without overlap"
            )
        x, y = rng.uniform(-half, half, size=2)
        if arena.shape == "round" and math.hypot(x, y) > half:
            continue
        if database and math.hypot(x, y) < 2 * radius_m + gap:
            continue
        if placed and np.min(np.hypot(poses[:placed, 0] - x, poses[:placed, 1] - y)) < (
            2 * radius_m + gap
        ):
            continue
        poses[placed] = x, y, rng.uniform(-math.pi, math.pi)
        placed += 1
    return poses


class World:
    """The pymunk space of one run and its batched state.

    Parameters
    ----------
    arena
        The arena (its shape and size; zones are not physical).
    params
        The sensor parameters (robot size and mass, drive force, physics settings).
    poses
        Start poses (x, y, heading) of the workers [m, m, rad], shape (n, 3).
    database
        Whether the database robot stands at the centre as a static obstacle.

    Attributes
    ----------
    body_in
        View of the state read after each step, shape (2n + 1, 5): angle, x, y, vx, vy per body
        (row 2i worker i, row 2i + 1 its control body, last row the static body).
    body_out
        What the next :meth:`step` writes, shape (2n + 1, 3): vx, vy, angular velocity.
    """

    def __init__(
        self, arena: Arena, params: SensorParams, poses: NDArray[np.float64], database: bool
    ) -> None:
        self.arena = arena
        self.params = params
        self.database = database
        self.n = int(poses.shape[0])
        r = params.robot_radius_m
        space = pymunk.Space()
        space.collision_slop = params.collision_slop_m
        space.iterations = params.solver_iterations
        space.gravity = (0.0, 0.0)
        self.space = space
        self.walls = self._add_walls(arena, params.wall_segments)
        self.database_shape: pymunk.Circle | None = None
        if database:
            db = pymunk.Circle(space.static_body, r)
            db.filter = pymunk.ShapeFilter(categories=CAT_DB)
            db.friction = 0.0
            space.add(db)
            self.database_shape = db
        self.robots: list[pymunk.Body] = []
        self.controls: list[pymunk.Body] = []
        self.shapes: list[pymunk.Circle] = []
        for i, (x, y, heading) in enumerate(poses):
            body = pymunk.Body(params.robot_mass_kg, math.inf)
            body.position = (float(x), float(y))
            body.angle = float(heading)
            shape = pymunk.Circle(body, r)
            shape.filter = pymunk.ShapeFilter(group=self._group(i), categories=CAT_ROBOT)
            shape.friction = 0.0
            shape.elasticity = 0.0
            control = pymunk.Body(body_type=pymunk.Body.KINEMATIC)
            control.position = body.position
            joint = pymunk.PivotJoint(control, body, (0, 0), (0, 0))
            joint.max_bias = 0.0  # velocity coupling only: no positional pull
            joint.max_force = params.drive_max_force_n
            space.add(body, shape, control, joint)
            self.robots.append(body)
            self.controls.append(control)
            self.shapes.append(shape)
        self._in = batch.Buffer()
        self._out = batch.Buffer()
        self._check_order()
        batch.get_space_bodies(space, _IN_FIELDS, self._in)
        # The buffer's storage is reused by every later get (same body count), so one view
        # serves the whole run; read() refreshes its contents in place.
        self.body_in: NDArray[np.float64] = np.frombuffer(self._in.float_buf()).reshape(-1, 5)
        self.body_out: NDArray[np.float64] = np.zeros((2 * self.n + 1, 3))
        self._out.set_float_buf(self.body_out)
        self._h = params.control_dt_s / params.substeps

    def _group(self, i: int) -> int:
        """Worker i's collision group: its own (shapes of one group never collide, and a ray
        of worker i ignores its group), or one for every worker when they do not touch or see
        each other (``sensor.robot_contact: false``)."""
        return i + 1 if self.params.robot_contact else 1

    def _add_walls(self, arena: Arena, segments: int) -> list[pymunk.Segment]:
        rs = _WALL_THICKNESS_M
        body = self.space.static_body
        if arena.shape == "round":
            # Vertices outside the circle so that every chord's inner face touches radius R at
            # its middle and lies beyond it elsewhere (at most R(1/cos(pi/N) - 1) away).
            rv = (arena.radius_m + rs) / math.cos(math.pi / segments)
            angles = np.linspace(0.0, 2 * math.pi, segments + 1)
            pts = [(rv * math.cos(a), rv * math.sin(a)) for a in angles]
        else:
            h = arena.radius_m + rs
            pts = [(-h, -h), (h, -h), (h, h), (-h, h), (-h, -h)]
        walls = []
        for a, b in itertools.pairwise(pts):
            seg = pymunk.Segment(body, a, b, rs)
            seg.filter = pymunk.ShapeFilter(categories=CAT_WALL)
            seg.friction = 0.0
            seg.elasticity = 0.0
            walls.append(seg)
        self.space.add(*walls)
        return walls

    def _check_order(self) -> None:
        buf = batch.Buffer()
        batch.get_space_bodies(self.space, batch.BodyFields.BODY_ID, buf)
        got = list(memoryview(buf.int_buf()).cast("P"))
        want = [b.id for pair in zip(self.robots, self.controls, strict=True) for b in pair]
        want.append(self.space.static_body.id)
        if got != want:  # pymunk changed its iteration order: the kernel's rows would be wrong
            raise RuntimeError("pymunk.batch body order is not insertion order + static body")

    def read(self) -> None:
        """Refresh :attr:`body_in` from the space."""
        self._in.clear()
        batch.get_space_bodies(self.space, _IN_FIELDS, self._in)

    def step(self) -> None:
        """Write :attr:`body_out`, advance one control cycle in fixed substeps, read back."""
        batch.set_space_bodies(self.space, _OUT_FIELDS, self._out)
        h = self._h
        for _ in range(self.params.substeps):
            self.space.step(h)
        self.read()

    # ---- reference queries (tests, not the hot path) ----

    def positions(self) -> NDArray[np.float64]:
        """Worker centres (n, 2) read through body properties (a check on the batch view)."""
        return np.array([tuple(b.position) for b in self.robots]).reshape(-1, 2)

    def ray_reading(self, i: int, angle: float, walls_only: bool = False) -> tuple[float, int]:
        """Noise-free IR reading of worker i along ``angle`` (world frame) by a pymunk ray query.

        The slow, obviously correct reference of :func:`swarmmap.sensor.sensors.ir_readings`:
        one ``segment_query_first`` from the robot's centre, ignoring the robot itself.
        Returns (reading, what was hit: worker index, HIT_DB, HIT_WALL or HIT_NONE).
        """
        r = self.params.robot_radius_m
        reach = r + self.params.ir_range_m
        body = self.robots[i]
        start = body.position
        end = start + pymunk.Vec2d(math.cos(angle), math.sin(angle)) * reach
        mask = CAT_WALL if walls_only else CAT_WALL | CAT_ROBOT | CAT_DB
        query = pymunk.ShapeFilter(group=self._group(i), mask=mask)
        hit = self.space.segment_query_first(start, end, 0.0, query)
        if hit is None:
            return 0.0, HIT_NONE
        dist = hit.alpha * reach - r
        reading = min(1.0, max(0.0, 1.0 - dist / self.params.ir_range_m))
        filt = hit.shape.filter
        if filt.categories == CAT_WALL:
            what = HIT_WALL
        elif filt.categories == CAT_DB:
            what = HIT_DB
        else:
            what = int(filt.group) - 1  # worker i's shape is in group i + 1
        return reading, what
