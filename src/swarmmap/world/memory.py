"""The associative memory of every robot and of the database (section 2.3).

A memory holds the paper's two matrices, weights w and time parameters tau, one entry per zone
(flattened: see :mod:`swarmmap.world.geometry`). The three learning rules, the database's merge and
the threshold H live here once; the event and sensor backends both call these methods unchanged.

:class:`Memory` keeps its entries in Python lists: the sensor backend touches one entry per
event, and a list write costs ~0.05 us against ~0.3 us for a numpy element. It is
also the reference. :class:`ArrayMemory` holds them in numpy arrays for the event backend, whose
compiled kernels apply the same rules to rows of one array (:func:`hear_entry`,
:func:`merge_into`, :func:`known_where`); tests check every operation against :class:`Memory`.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from typing import Final

import numba
import numpy as np

__all__ = [
    "SEEN",
    "STALE",
    "ArrayMemory",
    "Memory",
    "PerfectMemory",
    "hear_entry",
    "known_where",
    "merge_into",
    "threshold",
]

SEEN: Final = 99.0
"""Weight set by rule 1, learning by seeing."""
STALE: Final = 1.0
"""Weight set by rule 2, forgetting: an entry once known never returns to zero."""


def threshold(weights: Iterable[float]) -> float | None:
    """H = ((M - m)/2 + M_A)/2 over the weights w > 0 (section 2.3); None when no w > 0.

    M, m and M_A are the maximum, minimum and arithmetic mean of the positive weights.
    """
    positive = [w for w in weights if w > 0.0]
    if not positive:
        return None
    hi, lo = max(positive), min(positive)
    return ((hi - lo) / 2.0 + sum(positive) / len(positive)) / 2.0


class Memory:
    """Weights w and time parameters tau over ``n_zones`` zones, w zero at the start.

    Times are in the caller's unit (the event backend uses steps, the sensor backend seconds);
    only their order matters to the rules. ``never``, the tau of an entry never updated, must
    come before every time of the run, or rule 3 refuses what is told at that time: 0 before
    the event backend's first step (1); the sensor backend, whose first control cycle is at
    t = 0 s, passes -1.
    """

    __slots__ = ("tau", "w")

    def __init__(self, n_zones: int, never: float = 0.0) -> None:
        self.w: list[float] = [0.0] * n_zones
        self.tau: list[float] = [never] * n_zones

    @property
    def n_zones(self) -> int:
        return len(self.w)

    def see(self, zone: int, t: float) -> None:
        """Rule 1, learning by seeing: the robot detects an object in ``zone`` at time ``t``."""
        self.w[zone] = SEEN
        self.tau[zone] = t

    def forget(self, zone: int, t: float) -> bool:
        """Rule 2, forgetting: the robot crosses ``zone`` and detects no object.

        Applies only where w > 0; returns whether the entry changed state (w, or tau, moved).
        """
        if self.w[zone] > 0.0:
            self.w[zone] = STALE
            self.tau[zone] = t
            return True
        return False

    def hear(self, zone: int, w_told: float, tau_told: float) -> bool:
        """Rule 3, learning by hearing: (zone, w', tau') told by another robot.

        If tau' > tau then w = (w + w')/2 and tau = tau'. Returns whether the entry changed.
        """
        if tau_told > self.tau[zone]:
            self.w[zone] = (self.w[zone] + w_told) / 2.0
            self.tau[zone] = tau_told
            return True
        return False

    def merge(self, other: Memory) -> bool:
        """The database's update on meeting a worker: rule 3 applied entry by entry (section 2.3).

        Returns whether any entry changed.
        """
        changed = False
        w, tau = self.w, self.tau
        for z, (w_o, tau_o) in enumerate(zip(other.w, other.tau, strict=True)):
            if tau_o > tau[z]:
                w[z] = (w[z] + w_o) / 2.0
                tau[z] = tau_o
                changed = True
        return changed

    def copy_from(self, other: Memory) -> None:
        """The worker leaves a database meeting with a copy of the database's matrices."""
        self.w[:] = other.w
        self.tau[:] = other.tau

    def known_entries(self) -> list[int]:
        """Zones with w > 0, the entries a robot may tell on meeting another (section 2.3)."""
        return [z for z, w in enumerate(self.w) if w > 0.0]

    def random_entry(self, rng: np.random.Generator) -> tuple[int, float, float] | None:
        """One (zone, w, tau) chosen uniformly among the entries with w > 0; None if none."""
        known = self.known_entries()
        if not known:
            return None
        z = known[int(rng.integers(len(known)))]
        return z, self.w[z], self.tau[z]

    def threshold(self) -> float | None:
        """H over this memory's weights; see :func:`threshold`."""
        return threshold(self.w)

    def known(self) -> set[int]:
        """Zones whose weight exceeds H and STALE: the locations this memory takes for correct.

        Section 2.3 says a weight of 1 "can never be greater than the threshold" and is "always
        discarded"; the formula for H breaks that when every positive weight is <= 1 (then
        H = w/2 < w). The text wins: a weight <= STALE is never known (docs/decisions.md).
        """
        h = self.threshold()
        if h is None:
            return set()
        bar = max(h, STALE)
        return {z for z, w in enumerate(self.w) if w > bar}

    def score(self, object_zones: Sequence[int]) -> tuple[int, int]:
        """(correct, incorrect): objects whose current zone is known, known zones with no object."""
        known = self.known()
        occupied = set(object_zones)
        correct = len(known & occupied)
        return correct, len(known) - correct

    def as_matrices(self, rings: int, sectors: int) -> tuple[np.ndarray, np.ndarray]:
        """w and tau as the paper's rings x sectors matrices."""
        return (
            np.asarray(self.w).reshape(rings, sectors),
            np.asarray(self.tau).reshape(rings, sectors),
        )


@numba.njit(cache=True, inline="always")
def hear_entry(
    w: np.ndarray, tau: np.ndarray, z: int, w_told: float, tau_told: float, perfect: bool
) -> bool:
    """:meth:`Memory.hear` (rule 3) on arrays, for the event backend's kernels; ``perfect``:
    :class:`PerfectMemory`'s rule, w = w'."""
    if tau_told > tau[z]:
        w[z] = w_told if perfect else (w[z] + w_told) / 2.0
        tau[z] = tau_told
        return True
    return False


@numba.njit(cache=True)
def merge_into(
    w: np.ndarray, tau: np.ndarray, w_o: np.ndarray, tau_o: np.ndarray, perfect: bool
) -> bool:
    """:meth:`Memory.merge` on arrays: rule 3 entry by entry; whether any entry changed."""
    changed = False
    for z in range(w.shape[0]):
        changed |= hear_entry(w, tau, z, w_o[z], tau_o[z], perfect)
    return changed


@numba.njit(cache=True)
def known_where(w: np.ndarray, mask: np.ndarray) -> int:
    """:meth:`Memory.known` on arrays: sets ``mask`` to the known zones (w > H and w > STALE)
    and returns how many there are; -1 (and no zone known) when no w > 0.

    H is :func:`threshold`'s, summed in the same order (left to right), so to the bit.
    """
    count, total, hi, lo = 0, 0.0, 0.0, np.inf
    for v in w:
        if v > 0.0:
            count += 1
            total += v
            hi = max(hi, v)
            lo = min(lo, v)
    if count == 0:
        mask[:] = False
        return -1
    bar = max(((hi - lo) / 2.0 + total / count) / 2.0, STALE)
    n = 0
    for z in range(w.shape[0]):
        mask[z] = w[z] > bar
        n += mask[z]
    return n


class ArrayMemory(Memory):
    """The same memory on numpy arrays, with compiled whole-matrix operations.

    The per-entry rules (:meth:`see`, :meth:`forget`, :meth:`hear`) are :class:`Memory`'s own;
    the whole-matrix ones (merge, copy, threshold, known, score) are the numba kernels above,
    with the same results, entry for entry (tests/test_events_memory.py checks them against
    :class:`Memory`). The event backend's kernels call the same functions on the rows of its
    arrays (:mod:`swarmmap.events.kernels`).
    """

    __slots__ = ()
    perfect = False
    """Rule 3 as in the paper; :class:`PerfectMemory` sets it."""

    def __init__(self, n_zones: int) -> None:
        self.w = np.zeros(n_zones)  # type: ignore[assignment]
        self.tau = np.zeros(n_zones)  # type: ignore[assignment]

    def merge(self, other: Memory) -> bool:
        """Rule 3 entry by entry (see :meth:`Memory.merge`)."""
        w_o = np.asarray(other.w, dtype=float)
        tau_o = np.asarray(other.tau, dtype=float)
        return bool(merge_into(self.w, self.tau, w_o, tau_o, self.perfect))  # type: ignore[arg-type]

    def copy_from(self, other: Memory) -> None:
        np.copyto(self.w, np.asarray(other.w, dtype=float))  # type: ignore[arg-type]
        np.copyto(self.tau, np.asarray(other.tau, dtype=float))  # type: ignore[arg-type]

    def known_entries(self) -> list[int]:
        return np.flatnonzero(np.asarray(self.w) > 0.0).tolist()

    def random_entry(self, rng: np.random.Generator) -> tuple[int, float, float] | None:
        known = self.known_entries()
        if not known:
            return None
        z = known[int(rng.integers(len(known)))]
        return z, float(self.w[z]), float(self.tau[z])

    def known_mask(self) -> np.ndarray | None:
        """Boolean array of the known zones (w > H and w > STALE); None when no w > 0."""
        mask = np.empty(len(self.w), dtype=bool)
        return None if known_where(self.w, mask) < 0 else mask  # type: ignore[arg-type]

    def known(self) -> set[int]:
        mask = self.known_mask()
        return set() if mask is None else set(np.flatnonzero(mask).tolist())

    def score(self, object_zones: Sequence[int]) -> tuple[int, int]:
        mask = self.known_mask()
        if mask is None:
            return 0, 0
        n_known = int(np.count_nonzero(mask))
        occupied = sorted(set(object_zones))
        correct = int(np.count_nonzero(mask[occupied])) if occupied else 0
        return correct, n_known - correct


class PerfectMemory(ArrayMemory):
    """ArrayMemory with perfect learning, the probabilistic model's assumption (section 4.1:
    "when a robot sees the object, it learns its location"): rule 3 takes a newer told entry
    as told, w = w', instead of averaging. The event backend's ideal mode uses it."""

    __slots__ = ()
    perfect = True

    def hear(self, zone: int, w_told: float, tau_told: float) -> bool:
        """Rule 3 with perfect learning: if tau' > tau then w = w', tau = tau'."""
        if tau_told > self.tau[zone]:
            self.w[zone] = w_told
            self.tau[zone] = tau_told
            return True
        return False
