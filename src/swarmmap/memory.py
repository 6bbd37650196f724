"""The associative memory of every robot and of the database (section 2.3).

A memory holds the paper's two matrices, weights w and time parameters tau, one entry per zone
(flattened: see :mod:`swarmmap.geometry`). The three learning rules, the database's merge and the
threshold H live here once; the event and sensor backends both call these methods unchanged.

Entries are kept in Python lists, not numpy arrays: the simulators touch one entry per event,
and a list write costs ~0.05 us against ~0.3 us for a numpy element (shared/notes). The
whole-matrix operations (merge, threshold) are O(n_zones) loops over at most a few hundred zones.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from typing import Final

import numpy as np

__all__ = ["SEEN", "STALE", "ArrayMemory", "Memory", "PerfectMemory", "threshold"]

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
    """Weights w and time parameters tau over ``n_zones`` zones, all zero at the start.

    Times are in the caller's unit (the event backend uses steps, the sensor backend seconds);
    only their order matters to the rules.
    """

    __slots__ = ("tau", "w")

    def __init__(self, n_zones: int) -> None:
        self.w: list[float] = [0.0] * n_zones
        self.tau: list[float] = [0.0] * n_zones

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


class ArrayMemory(Memory):
    """The same memory on numpy arrays, with vectorised whole-matrix operations.

    The per-entry rules (:meth:`see`, :meth:`forget`, :meth:`hear`) are :class:`Memory`'s own;
    the whole-matrix ones (merge, copy, threshold, known, score) are vectorised with the same
    results, entry for entry (tests/test_events_memory.py checks them against :class:`Memory`).
    The event backend merges whole matrices at every database meeting, where numpy is ~10x
    faster than a Python loop; a lone entry costs ~0.05 us against ~0.02 us in a list.
    """

    __slots__ = ()

    def __init__(self, n_zones: int) -> None:
        self.w = np.zeros(n_zones)  # type: ignore[assignment]
        self.tau = np.zeros(n_zones)  # type: ignore[assignment]

    def merge(self, other: Memory) -> bool:
        """Rule 3 entry by entry, vectorised (see :meth:`Memory.merge`)."""
        w_o = np.asarray(other.w, dtype=float)
        tau_o = np.asarray(other.tau, dtype=float)
        newer = tau_o > self.tau
        if not np.count_nonzero(newer):
            return False
        np.copyto(self.w, self._told(w_o), where=newer)  # type: ignore[arg-type]
        np.copyto(self.tau, tau_o, where=newer)  # type: ignore[arg-type]
        return True

    def _told(self, w_o: np.ndarray) -> np.ndarray:
        """The weights rule 3 gives every entry ((w + w') * 0.5 is (w + w') / 2 to the bit)."""
        return (self.w + w_o) * 0.5

    def copy_from(self, other: Memory) -> None:
        np.copyto(self.w, np.asarray(other.w, dtype=float))  # type: ignore[arg-type]
        np.copyto(self.tau, np.asarray(other.tau, dtype=float))  # type: ignore[arg-type]

    def forget_where(self, crossed: np.ndarray, t: np.ndarray | float) -> int:
        """Rule 2 at every zone of the boolean mask ``crossed`` (at times ``t``), vectorised.

        Applies only where w > 0, like :meth:`forget`; returns how many weights changed
        (entries that were not already STALE).
        """
        w = np.asarray(self.w)
        hit = np.logical_and(crossed, w > 0.0)
        changed = int(np.count_nonzero(hit)) - int(np.count_nonzero(w[hit] == STALE))
        np.copyto(w, STALE, where=hit)
        np.copyto(self.tau, t, where=hit)  # type: ignore[arg-type]
        return changed

    def known_entries(self) -> list[int]:
        return np.flatnonzero(np.asarray(self.w) > 0.0).tolist()

    def random_entry(self, rng: np.random.Generator) -> tuple[int, float, float] | None:
        known = self.known_entries()
        if not known:
            return None
        z = known[int(rng.integers(len(known)))]
        return z, float(self.w[z]), float(self.tau[z])

    def threshold(self) -> float | None:
        w = np.asarray(self.w)
        positive = w[w > 0.0]
        if positive.size == 0:
            return None
        hi = float(np.maximum.reduce(positive))
        lo = float(np.minimum.reduce(positive))
        return ((hi - lo) / 2.0 + float(np.add.reduce(positive)) / positive.size) / 2.0

    def known_mask(self) -> np.ndarray | None:
        """Boolean array of the known zones (w > H and w > STALE); None when no w > 0."""
        h = self.threshold()
        if h is None:
            return None
        return np.asarray(self.w) > max(h, STALE)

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

    def hear(self, zone: int, w_told: float, tau_told: float) -> bool:
        """Rule 3 with perfect learning: if tau' > tau then w = w', tau = tau'."""
        if tau_told > self.tau[zone]:
            self.w[zone] = w_told
            self.tau[zone] = tau_told
            return True
        return False

    def _told(self, w_o: np.ndarray) -> np.ndarray:
        return w_o
