"""The event points of the studies beyond the paper, as the pipeline plans them, kept on disk.

The pipeline runs each event point of the boundaries study
(:func:`swarmmap.studies.boundaries.event_points`) and of the optimal-team study
(:func:`swarmmap.studies.optimum.event_points`: its team sizes follow from the model's
learning time T(n), equation (2), section 3.2) as one job. Snakemake computes its plan every
time it reads the workflow, and on a cluster every job reads it again; importing the model
(scipy's signal and stats modules) and descending T(n) then cost every job about a second.

:func:`study_points` therefore keeps the points in a file (``results/<profile>/
.study_points.json``), keyed by :func:`plan_key`: a digest of the config sections the points
are made from (:data:`SECTIONS`), of swarmmap's own source and of the numerical packages'
versions. The file also holds a digest of the points it lists. A file that cannot be read, is
not a plan, holds another key (a config or the code changed) or points that do not match their
digest is never trusted: the points are computed again and the file rewritten, atomically.
"""

from __future__ import annotations

import hashlib
import json
from collections.abc import Mapping
from contextlib import suppress
from dataclasses import asdict
from importlib.metadata import PackageNotFoundError
from importlib.metadata import version as installed_version
from pathlib import Path
from typing import Any

from swarmmap.pipeline.sweeps import SimPoint
from swarmmap.run.io import write_atomic

__all__ = ["SECTIONS", "STUDIES", "VARIANTS", "compute_points", "plan_key", "study_points"]

# The studies whose event points the pipeline runs, in the order their tables list them.
STUDIES = ("boundaries", "optimal_team")
# The variant of their points (SimPoint.variant, the first part of a run's path key): the
# pipeline runs them in a rule of their own, which a cluster profile groups.
VARIANTS = ("boundaries", "optimum")
# The config sections the points are made from (a test reads every key the studies look up).
SECTIONS = (
    ("seed",),
    ("reading",),
    ("model",),
    ("arenas",),
    ("beyond", "boundaries"),
    ("beyond", "optimum"),
)
_SOURCE = Path(__file__).resolve().parents[1]  # the swarmmap package
_PACKAGES = ("numpy", "scipy")


def _canonical(data: Any) -> str:
    return json.dumps(data, sort_keys=True, separators=(",", ":"))


def _section(config: Mapping[str, Any], path: tuple[str, ...]) -> Any:
    value: Any = config
    for part in path:
        value = value.get(part) if isinstance(value, Mapping) else None
    return value


def plan_key(config: Mapping[str, Any]) -> str:
    """SHA-256 of the config's :data:`SECTIONS`, of every source file of the package and of
    the versions of :data:`_PACKAGES`: what the studies' points are computed from."""
    digest = hashlib.sha256()
    digest.update(_canonical({".".join(p): _section(config, p) for p in SECTIONS}).encode())
    for path in sorted(_SOURCE.rglob("*.py")):
        digest.update(path.relative_to(_SOURCE).as_posix().encode() + b"\0")
        digest.update(path.read_bytes() + b"\0")
    for name in _PACKAGES:
        try:
            digest.update(f"{name}={installed_version(name)}".encode())
        except PackageNotFoundError:
            digest.update(f"{name}=none".encode())
    return digest.hexdigest()


def compute_points(config: Mapping[str, Any]) -> dict[str, list[SimPoint]]:
    """Every study's event points, computed (imports the model: a second)."""
    from swarmmap.studies import boundaries, optimum

    return {
        "boundaries": boundaries.event_points(config),
        "optimal_team": optimum.event_points(config),
    }


def _as_json(points: Mapping[str, list[SimPoint]]) -> dict[str, list[dict[str, Any]]]:
    return {study: [asdict(p) for p in points[study]] for study in STUDIES}


def _read(path: Path, key: str) -> dict[str, list[SimPoint]] | None:
    """The points ``path`` holds for ``key``, or None if it holds none that can be trusted."""
    try:
        stored = json.loads(path.read_text(encoding="utf-8"))
        if stored["key"] != key:
            return None
        listed = stored["points"]
        points = {study: [SimPoint.from_dict(d) for d in listed[study]] for study in STUDIES}
        sound = _sha256(points) == stored["points_sha256"]
    except (OSError, UnicodeDecodeError, ValueError, KeyError, TypeError):
        return None
    return points if sound else None


def _sha256(points: Mapping[str, list[SimPoint]]) -> str:
    return hashlib.sha256(_canonical(_as_json(points)).encode()).hexdigest()


def study_points(config: Mapping[str, Any], path: str | Path) -> dict[str, list[SimPoint]]:
    """Every study's event points (:data:`STUDIES` -> points in table order): read from the
    file ``path`` when it holds them for this config and code (:func:`plan_key`), else
    computed and written there."""
    path = Path(path)
    key = plan_key(config)
    points = _read(path, key)
    if points is None:
        points = compute_points(config)
        record = {"key": key, "points": _as_json(points), "points_sha256": _sha256(points)}
        with suppress(OSError):  # a results folder that cannot be written (a read-only copy)
            write_atomic(path, _canonical(record) + "\n")
    return points
