"""The event backend's hot paths, compiled: lazy crossings, sightings, hearings, robot meetings,
database meetings and the local radio.

A Python handler pays ~0.1 us per attribute or numpy element it touches, and these handlers
touch dozens (a database meeting settles, merges and copies whole matrices): in Python they
cost 5-20 bare simpy events each (docs/benchmarks.md). Here each is one numba call on arrays
that :class:`~swarmmap.events.simulation.Simulation` shares with its Python code (views, not
copies), so the simpy handler around it is most of an event's cost. A call costs ~60 ns per
array or flag passed, hence the few, packed arrays:

- ``wt[0]``, ``wt[1]``: every worker's weights w and times tau, shape (robots, zones); the
  workers' :class:`~swarmmap.world.memory.ArrayMemory` rows are views of them. ``db[0]``, ``db[1]``:
  the database's; ``db[2]``: its known zones (1.0) at its last :func:`score`.
- ``base[r, z]``: the last step whose crossings of z by robot r have been applied (``NEVER``
  for a zone whose crossings are scheduled as events).
- ``zf[ZF_INV]``: per zone, 1 / -log(1 - p) of its lazy crossing probability p;
  ``zf[ZF_ONES + kind]``, ``zf[ZF_TRIALS + kind]``: the lazily drawn crossings' tallies, by the
  zone's kind (0 free, 1 occupied) when they happened (:func:`_settle`); ``zf[ZF_OCCUPIED]``:
  1.0 where a zone holds an object.
- ``lists[L_KNOWN, r, :lists[L_KNOWN, r, -1]]``: worker r's zones with w > 0 (local
  communication: the entries a meeting may tell); ``lists[L_LEARNED, r, ...]``: those it
  learned since its last database meeting; ``lists[L_KNOWN, n_robots, ...]``: the database's.
- ``draws[0]``, ``draws[1]``: standard exponential and uniform variates, consumed from
  ``counts[C_EXP]`` and ``counts[C_UNIFORM]`` on; every kernel returns (bit ``LOW``) when fewer
  than one call's worth are left, and the simulation then refills them from its streams.
- ``pending[:counts[C_PENDING]]``: the step's broadcasts, one row (robot, zone, w, tau) each.
- ``counts[C_FORGETTING]`` and ``C_BROADCAST``, ``C_SENDING`` (step, broadcasting robot)
  pairs, ``C_JAMMED`` (those jammed, global radio), ``C_IN_RANGE``, ``C_HEARING``,
  ``C_LOST``: event counts so far; ``counts[C_KNOWN]``, ``counts[C_CORRECT]``: the database's
  known zones and correct ones at its last :func:`score`.
- ``mode``: the run's switches as bits, ``SPOT`` (``event.forgetting=spot``), ``IDEAL``,
  ``LOCAL`` (local communication), and per call ``CROSSING`` (:func:`sight`).
"""

from __future__ import annotations

import numba
import numpy as np

from swarmmap.events.radio import reach, slot_of, sole_broadcaster
from swarmmap.world.draws import NEVER
from swarmmap.world.memory import SEEN, STALE, hear_entry, known_where, merge_into

__all__ = [
    "CHANGED",
    "CROSSING",
    "C_BROADCAST",
    "C_CORRECT",
    "C_EXP",
    "C_FORGETTING",
    "C_HEARING",
    "C_IN_RANGE",
    "C_JAMMED",
    "C_KNOWN",
    "C_LOST",
    "C_NEED",
    "C_PENDING",
    "C_SENDING",
    "C_TOGGLED",
    "C_UNIFORM",
    "FIRST",
    "IDEAL",
    "LOCAL",
    "LOW",
    "L_KNOWN",
    "L_LEARNED",
    "NEED",
    "N_COUNTS",
    "P_ROBOT",
    "P_TAU",
    "P_W",
    "P_ZONE",
    "SPOT",
    "TRACK",
    "ZF_INV",
    "ZF_OCCUPIED",
    "ZF_ONES",
    "ZF_ROWS",
    "ZF_TRIALS",
    "meet",
    "queue",
    "radio_global",
    "radio_local",
    "score",
    "settle",
    "settle_column",
    "settle_row",
    "sight",
    "visit",
]

ZF_INV, ZF_ONES, ZF_TRIALS, ZF_OCCUPIED, ZF_ROWS = 0, 1, 3, 5, 6
"""Rows of ``zf``: inverse rates; last crossings (free, occupied); trials (free, occupied);
occupied zones; how many rows."""
L_KNOWN, L_LEARNED = 0, 1
C_FORGETTING, C_EXP, C_UNIFORM, C_KNOWN, C_CORRECT = 0, 1, 2, 3, 4
C_PENDING, C_BROADCAST, C_SENDING, C_IN_RANGE, C_HEARING, C_LOST, C_NEED = 5, 6, 7, 8, 9, 10, 11
C_TOGGLED, C_JAMMED = 12, 13
N_COUNTS = 14
SPOT, IDEAL, LOCAL, CROSSING, TRACK = 1, 2, 4, 8, 16
"""Bits of ``mode``; ``TRACK``: global broadcast forgetting, whose entries with w > 1 have
scheduled crossings (:func:`radio_global` reports the entries that must change)."""
LOW, CHANGED, FIRST, NEED = 1, 2, 4, 8
"""Bits of a kernel's return value: refill the draws; the database's weights changed; the
step's first broadcast was queued; too few draws left to start (``counts[C_NEED]`` are needed,
and nothing was done)."""
P_ROBOT, P_ZONE, P_W, P_TAU = 0, 1, 2, 3
"""Columns of ``pending``: the step's broadcasts (robot, zone, w, tau), in order."""
S_PINNED, S_ROWS = 8, 9
"""Row of the radio's ``scratch`` holding each robot's pinned jamming window of the step (-1:
drawn; the robots that see at their start broadcast at one instant, ``event.start_visit``),
and the rows of ``scratch``."""


@numba.njit(cache=True, inline="always")
def _low(wt, draws, counts) -> int:
    """LOW when a call could run out of draws (at most max(robots, zones) + 4 per call, but
    for :func:`radio_local`, which asks for what it needs)."""
    margin = max(wt.shape[1], wt.shape[2]) + 4
    left = draws.shape[1] - max(counts[C_EXP], counts[C_UNIFORM])
    return LOW if left < margin else 0


@numba.njit(cache=True, inline="always")
def _draw(draws, counts, row, slot) -> float:
    k = counts[slot]
    counts[slot] = k + 1
    return draws[row, k]


@numba.njit(cache=True)
def _settle(wt, base, zf, draws, counts, r0, r1, z0, z1, acc, mode) -> None:
    """Apply robot r's crossings of zone z without detection up to step ``acc``, for every r in
    r0..r1-1 and z in z0..z1-1 (one loop: an inlined call per entry would cost ~60 ns).

    Steps base+1..acc each held one with probability p (the zone's lazy rate), independently;
    looking back from ``acc``, the last one is G - 1 steps before it, G ~ Geometric(p), if
    G <= acc - base (G = 1 + floor(E / -log(1 - p)), E standard exponential). Only the last
    matters: rule 2 sets w = 1 and tau = t whatever w was (if w > 0). The crossings before it,
    and those of an interval in which a crossing changes nothing, are each a Bernoulli(p) trial
    (``ZF_TRIALS``), counted binomially at the end of the run; ``ZF_ONES`` counts the intervals'
    last crossings. Both are tallied by the zone's kind when they happened (row + 0: free, the
    zone's crossing rate; row + 1: occupied, its miss rate).

    ``event.forgetting=zone``: a crossing changes nothing where w = 0, or (ideal mode) over an
    occupied zone. ``spot``: the lazy process of a free zone with w > 0 is its spot passes
    (rate ``sight``); an occupied zone, or w = 0, has no effect. In the normal mode a spot pass
    is a crossing: the steps before the last one are crossings with the zone's rate, the
    ``back`` steps after it hold no spot pass and are crossings with the miss rate (tallied as
    occupied-kind trials); in the ideal mode spot passes are independent of crossings (as the ideal
    sightings are), so every step is a crossing trial with the zone's rate.
    """
    spot, ideal = (mode & SPOT) != 0, (mode & IDEAL) != 0
    for r in range(r0, r1):
        for z in range(z0, z1):
            span = acc - base[r, z]
            if span <= 0:
                continue
            base[r, z] = acc
            w = wt[0, r, z]
            kind = 1 if zf[ZF_OCCUPIED, z] else 0
            if w == 0.0 or ((spot or ideal) and kind):
                zf[ZF_TRIALS + kind, z] += span
                continue
            x = _draw(draws, counts, 0, C_EXP) * zf[ZF_INV, z]
            if x < span:
                back = int(x)
                if w != STALE:
                    counts[C_FORGETTING] += 1
                wt[0, r, z] = STALE  # rule 2
                wt[1, r, z] = acc - back
                if spot and ideal:
                    zf[ZF_TRIALS + kind, z] += span
                else:
                    zf[ZF_ONES + kind, z] += 1
                    zf[ZF_TRIALS + kind, z] += span - 1 - back
                    if spot:
                        zf[ZF_TRIALS + 1, z] += back
            elif spot and ideal:
                zf[ZF_TRIALS + kind, z] += span
            elif spot:
                zf[ZF_TRIALS + 1, z] += span


@numba.njit(cache=True)
def settle(wt, base, zf, draws, counts, r, z, acc, mode) -> int:
    """:func:`_settle` for one entry; returns ``LOW`` or 0."""
    _settle(wt, base, zf, draws, counts, r, r + 1, z, z + 1, acc, mode)
    return _low(wt, draws, counts)


@numba.njit(cache=True)
def settle_row(wt, base, zf, draws, counts, r, acc, mode) -> int:
    """:func:`_settle` for every zone of robot r."""
    _settle(wt, base, zf, draws, counts, r, r + 1, 0, wt.shape[2], acc, mode)
    return _low(wt, draws, counts)


@numba.njit(cache=True)
def settle_column(wt, base, zf, draws, counts, z, acc, mode) -> int:
    """:func:`_settle` for every robot's entry of zone z (before an object moves in or out)."""
    _settle(wt, base, zf, draws, counts, 0, wt.shape[1], z, z + 1, acc, mode)
    return _low(wt, draws, counts)


@numba.njit(cache=True, inline="always")
def _note(lists, r, z) -> None:
    """Zone z, new to worker r (its w was 0), joins r's lists (local communication)."""
    for kind in (L_KNOWN, L_LEARNED):
        lists[kind, r, lists[kind, r, -1]] = z
        lists[kind, r, -1] += 1


@numba.njit(cache=True, inline="always")
def _hear(wt, lists, r, z, w_told, tau_told, mode) -> None:
    """Rule 3 for robot r, told (z, w', tau') (perfect learning in the ideal mode); under local
    communication z joins its lists if new to it."""
    if (mode & LOCAL) and wt[0, r, z] == 0.0:  # tau' >= 1 > 0 = tau: the entry will change
        _note(lists, r, z)
    hear_entry(wt[0, r], wt[1, r], z, w_told, tau_told, (mode & IDEAL) != 0)


@numba.njit(cache=True, inline="always")
def _queue(pending, counts, r, z, w, tau) -> int:
    """Queue the broadcast (z, w, tau) of robot r; ``FIRST`` if it is the step's first."""
    k = counts[C_PENDING]
    pending[k, P_ROBOT] = r
    pending[k, P_ZONE] = z
    pending[k, P_W] = w
    pending[k, P_TAU] = tau
    counts[C_PENDING] = k + 1
    counts[C_BROADCAST] += 1
    return FIRST if k == 0 else 0


@numba.njit(cache=True)
def queue(pending, counts, r, z, w, tau) -> int:
    """:func:`_queue`, for the broadcasts made in Python (global forgetting)."""
    return _queue(pending, counts, r, z, w, tau)


@numba.njit(cache=True)
def sight(wt, base, zf, lists, draws, counts, pending, r, z, step, mode) -> int:
    """Robot r passes over the patch in zone z at ``step``: rule 1, and it broadcasts
    (z, 99, step). ``CROSSING`` in ``mode``: the sighting is the step's crossing of z (lazy
    crossings, normal mode), so the misses before it are settled first and the zone's lazy
    crossings go on from this step. Returns ``LOW`` | ``FIRST`` bits."""
    if mode & CROSSING:
        _settle(wt, base, zf, draws, counts, r, r + 1, z, z + 1, step - 1, mode)
        if base[r, z] != NEVER:  # (NEVER: the zone's crossings are scheduled events)
            base[r, z] = step
    if (mode & LOCAL) and wt[0, r, z] == 0.0:
        _note(lists, r, z)
    wt[0, r, z] = SEEN
    wt[1, r, z] = step
    return _low(wt, draws, counts) | _queue(pending, counts, r, z, SEEN, step)


@numba.njit(cache=True)
def meet(wt, base, zf, lists, draws, counts, i, j, step, mode) -> int:
    """Robots i and j meet (section 2.3, local communication): each tells the other one entry
    chosen uniformly among its w > 0 ones (point to point, never lost); both are chosen, and
    settled, before either is heard. Returns ``LOW`` or 0."""
    tau = wt[1]
    n_i, n_j = lists[L_KNOWN, i, -1], lists[L_KNOWN, j, -1]
    zi = zj = -1
    wi = ti = wj = tj = 0.0
    if n_i:
        zi = lists[L_KNOWN, i, int(_draw(draws, counts, 1, C_UNIFORM) * n_i)]
        _settle(wt, base, zf, draws, counts, i, i + 1, zi, zi + 1, step, mode)
        wi, ti = wt[0, i, zi], tau[i, zi]
    if n_j:
        zj = lists[L_KNOWN, j, int(_draw(draws, counts, 1, C_UNIFORM) * n_j)]
        _settle(wt, base, zf, draws, counts, j, j + 1, zj, zj + 1, step, mode)
        wj, tj = wt[0, j, zj], tau[j, zj]
    # A hearer's lazy crossings only raise its tau: if the told tau is not above the stored
    # one, the news is old whatever they were, and the entry need not be settled yet.
    if n_i and ti > tau[j, zi]:
        _settle(wt, base, zf, draws, counts, j, j + 1, zi, zi + 1, step, mode)
        _hear(wt, lists, j, zi, wi, ti, mode)
    if n_j and tj > tau[i, zj]:
        _settle(wt, base, zf, draws, counts, i, i + 1, zj, zj + 1, step, mode)
        _hear(wt, lists, i, zj, wj, tj, mode)
    return _low(wt, draws, counts)


@numba.njit(cache=True)
def score(db, zf, counts) -> None:
    """The database's known zones (``db[2]``), their number and the correct ones among them
    (``counts[C_KNOWN]``, ``counts[C_CORRECT]``): objects whose current zone is known."""
    n_known = known_where(db[0], db[2])
    correct = 0
    if n_known > 0:
        for z in range(db.shape[1]):
            if db[2, z] and zf[ZF_OCCUPIED, z]:
                correct += 1
    counts[C_KNOWN] = max(n_known, 0)
    counts[C_CORRECT] = correct


@numba.njit(cache=True)
def visit(wt, base, zf, lists, db, draws, counts, r, step, mode) -> int:
    """Robot r meets the database (section 2.3, local communication): the database merges r's
    matrices with rule 3 entry by entry (perfect learning in the ideal mode), and r leaves with
    a copy of the database's, and of its known zones. Returns ``LOW`` | ``CHANGED`` bits; when
    the database changed its :func:`score` is in ``counts``."""
    _settle(wt, base, zf, draws, counts, r, r + 1, 0, wt.shape[2], step, mode)
    # The worker's w > 0 zones are the database's at its last visit (a subset of the database's
    # now) and those it learned since: only these can be new to the database. They are written
    # after its list, and kept if the merge changes anything.
    db_list = lists[L_KNOWN, wt.shape[1]]
    n_db = db_list[-1]
    k = n_db
    for m in range(lists[L_LEARNED, r, -1]):
        z = lists[L_LEARNED, r, m]
        if db[0, z] == 0.0:
            db_list[k] = z
            k += 1
    changed = merge_into(db[0], db[1], wt[0, r], wt[1, r], (mode & IDEAL) != 0)
    out = _low(wt, draws, counts)
    if changed:
        n_db = k
        db_list[-1] = k
        score(db, zf, counts)
        out |= CHANGED
    wt[0, r, :] = db[0]
    wt[1, r, :] = db[1]
    lists[L_KNOWN, r, :n_db] = db_list[:n_db]
    lists[L_KNOWN, r, -1] = n_db
    lists[L_LEARNED, r, -1] = 0
    return out


@numba.njit(cache=True)
def radio_local(
    wt, base, zf, lists, draws, counts, pending, scratch, step, inv_c, slots, mode
) -> int:
    """Deliver the step's broadcasts under local communication, or lose them to interference
    (:mod:`swarmmap.events.radio`): a robot within range of exactly one broadcaster of a jamming
    window, and not broadcasting itself in that window, hears its messages in order (settle,
    then rule 3); the others within range lose them. ``slots``: the step's jamming windows
    (1: the whole step is one, and no draw is made). ``scratch`` is (9, robots) of work space,
    its last row each robot's pinned window (-1: drawn; :data:`S_PINNED`).
    Returns ``LOW`` or ``NEED``."""
    n = wt.shape[1]
    m = counts[C_PENDING]
    senders, n_msgs, reach_n, reach_from, reach_msgs, slot, group, window = scratch[:S_PINNED]
    pinned = scratch[S_PINNED]
    n_msgs[:] = 0
    n_senders = 0
    for k in range(m):
        b = int(pending[k, P_ROBOT])
        if n_msgs[b] == 0:
            senders[n_senders] = b
            n_senders += 1
        n_msgs[b] += 1
    windowed = slots > 1.0
    if draws.shape[1] - counts[C_EXP] < n_senders * n or (
        windowed and draws.shape[1] - counts[C_UNIFORM] < n_senders
    ):
        counts[C_NEED] = n_senders * n
        return NEED
    counts[C_PENDING] = 0
    counts[C_SENDING] += n_senders
    slot[:] = -1
    for s in range(n_senders):
        if not windowed:
            window[s] = 0
        elif pinned[senders[s]] >= 0:
            window[s] = pinned[senders[s]]
        else:
            window[s] = slot_of(_draw(draws, counts, 1, C_UNIFORM), slots)
        slot[senders[s]] = window[s]
    order = np.argsort(window[:n_senders], kind="mergesort")  # by window, stable
    i = 0
    while i < n_senders:
        now = window[order[i]]
        g = 0
        while i < n_senders and window[order[i]] == now:
            group[g] = senders[order[i]]
            g += 1
            i += 1
        in_range, at = reach(
            group, g, n, n_msgs, inv_c, draws[0], counts[C_EXP], reach_n, reach_from, reach_msgs
        )
        counts[C_EXP] = at
        counts[C_IN_RANGE] += in_range
        for r in range(n):
            if reach_n[r] == 1 and slot[r] != now:
                b = reach_from[r]
                for k in range(m):
                    if int(pending[k, P_ROBOT]) == b:
                        z = int(pending[k, P_ZONE])
                        _settle(wt, base, zf, draws, counts, r, r + 1, z, z + 1, step, mode)
                        _hear(wt, lists, r, z, pending[k, P_W], pending[k, P_TAU], mode)
                        counts[C_HEARING] += 1
            elif reach_n[r]:
                counts[C_LOST] += reach_msgs[r]
    return _low(wt, draws, counts)


@numba.njit(cache=True, inline="always")
def _listed(values, start, stop, x) -> bool:
    """Whether x is among ``values[start:stop]``."""
    for k in range(start, stop):  # noqa: SIM110 - a loop numba compiles, not a generator
        if values[k] == x:
            return True
    return False


@numba.njit(cache=True)
def _heard_global(draws, counts, pending, scratch, m, slots):
    """The step's messages that are heard under global communication, in the order they are
    heard, and how many broadcasting robots were jammed: with one jamming window (``slots``
    <= 1, no draw) all of them if exactly one robot broadcasts, else none; with several, each
    broadcasting robot's window is drawn, and a robot alone in its window is heard, window after
    window (a pinned window, ``scratch[S_PINNED]``, is not drawn)."""
    slot = scratch[5]
    pinned = scratch[S_PINNED]
    slot[:] = -1
    if slots <= 1.0:
        if sole_broadcaster(pending[:, P_ROBOT], m) >= 0:
            return np.arange(m), 1, 0
        n_senders = 0
        for k in range(m):
            b = int(pending[k, P_ROBOT])
            if slot[b] < 0:
                slot[b] = 0
                n_senders += 1
        return np.arange(0), n_senders, n_senders
    n_senders = 0
    for k in range(m):
        b = int(pending[k, P_ROBOT])
        if slot[b] < 0:
            slot[b] = (
                pinned[b] if pinned[b] >= 0 else slot_of(_draw(draws, counts, 1, C_UNIFORM), slots)
            )
            n_senders += 1
    n_robots = slot.shape[0]
    jammed = 0
    for b in range(n_robots):
        if slot[b] >= 0:
            for c in range(n_robots):
                if c != b and slot[c] == slot[b]:
                    jammed += 1
                    break
    key = np.empty(m, dtype=np.int64)
    n_heard = 0
    for k in range(m):
        b = int(pending[k, P_ROBOT])
        alone = True
        for c in range(n_robots):
            if c != b and slot[c] == slot[b]:
                alone = False
                break
        if alone:
            key[n_heard] = slot[b] * m + k
            n_heard += 1
    keys = np.sort(key[:n_heard])
    return keys % m, n_senders, jammed


@numba.njit(cache=True)
def radio_global(
    wt, base, zf, lists, db, draws, counts, pending, scratch, active, toggled, step, slots, mode
) -> int:
    """Deliver the step's broadcasts under global communication (:mod:`swarmmap.events.radio`):
    a robot that broadcasts alone in its jamming window (``slots`` windows a step; 1: the whole
    step) is heard by every other robot, its messages in order (settle, then rule 3), and by the
    database; two or more in one window jam each other and their messages are lost. ``TRACK``
    in ``mode`` (broadcast forgetting): ``toggled[:counts[C_TOGGLED]]`` lists the entries
    r * zones + z whose scheduled-crossing state (``active``: w > 1 and rule 2 can fire) no
    longer matches, for the simulation to reschedule. Returns ``LOW`` | ``CHANGED`` bits (the
    database's score is then in ``counts``)."""
    n, nz = wt.shape[1], wt.shape[2]
    m = counts[C_PENDING]
    counts[C_PENDING] = 0
    counts[C_TOGGLED] = 0
    heard, n_senders, jammed = _heard_global(draws, counts, pending, scratch, m, slots)
    counts[C_SENDING] += n_senders
    counts[C_JAMMED] += jammed
    h = heard.shape[0]
    counts[C_LOST] += (m - h) * n  # n - 1 robots and the database
    if h == 0:
        return _low(wt, draws, counts)
    spot, ideal = (mode & SPOT) != 0, (mode & IDEAL) != 0
    n_toggled = 0
    for r in range(n):
        first = n_toggled
        for j in range(h):
            k = heard[j]
            if int(pending[k, P_ROBOT]) == r:
                continue
            z = int(pending[k, P_ZONE])
            _settle(wt, base, zf, draws, counts, r, r + 1, z, z + 1, step, mode)
            _hear(wt, lists, r, z, pending[k, P_W], pending[k, P_TAU], mode)
            if mode & TRACK:
                never = zf[ZF_OCCUPIED, z] != 0.0 and (spot or ideal)  # rule 2 cannot fire
                want = wt[0, r, z] > STALE and not never
                idx = r * nz + z
                if want != active[idx] and not _listed(toggled, first, n_toggled, idx):
                    toggled[n_toggled] = idx
                    n_toggled += 1
    counts[C_TOGGLED] = n_toggled
    changed = False
    for j in range(h):
        k = heard[j]
        changed |= hear_entry(
            db[0], db[1], int(pending[k, P_ZONE]), pending[k, P_W], pending[k, P_TAU], ideal
        )
    counts[C_HEARING] += h * n
    out = _low(wt, draws, counts)
    if changed:
        score(db, zf, counts)
        out |= CHANGED
    return out
