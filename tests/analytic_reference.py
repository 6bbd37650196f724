"""Slow, obviously-correct evaluations of the analytic model, for the tests and the benchmark.

Every sum of section 3 is formed literally: one Python loop per summation index of the paper
(the innermost sum as a numpy sum over an explicit index array), so the cost is O(H^2) where
``swarmmap.analytic`` is O(H). Nothing here is imported by the package.
"""

from __future__ import annotations

import itertools
import math

import numpy as np


def not_emit(t1: int, p_s: float, p_r: float, n_objects: int) -> float:
    """P_Not-emit(t1) exactly as printed, pure Python; the empty-weight ratio at t1 = 1 is 0."""
    q, u = 1.0 - p_s, 1.0 - p_r
    num = sum((1 - q**to) * (1 - u ** (t1 - to)) for to in range(1, t1 + 1))
    den = sum(1 - q ** (t1 - to) for to in range(1, t1 + 1))
    ratio = num / den if den > 0 else 0.0
    return q**t1 * (1 - ratio / (2 * n_objects))


def printed_learn(
    horizon: int,
    p_s: float,
    p_r: float,
    p_c: float,
    n_robots: int,
    n_objects: int,
    exponent: str = "as_printed",
    power: int | None = None,
) -> np.ndarray:
    """P_learn-object(N_s, t1) for t1 = 1..horizon, every block literally (O(horizon^2))."""
    q, u = 1.0 - p_s, 1.0 - p_r
    k = n_objects * n_robots - 1 if exponent == "as_printed" else n_objects - 1
    power = n_objects if power is None else power
    out = np.empty(horizon)
    for t1 in range(1, horizon + 1):
        to = np.arange(1, t1 + 1, dtype=float)
        num = np.sum((1 - q**to) * (1 - u ** (t1 - to)))
        den = np.sum(1 - q ** (t1 - to))
        ratio = num / den if den > 0 else 0.0
        p_not_emit = q**t1 * (1 - ratio / (2 * n_objects))
        p_hear = p_c * (1 - p_not_emit)
        p_interf = (1 - p_hear) ** k
        p_h = p_hear * p_interf
        p_not = (1 - p_s) * (1 - p_h) ** (n_robots - 1)
        out[t1 - 1] = (1 - p_not**t1) ** power
    return out


def eq1_success(learn: np.ndarray, p_db: float, n_robots: int, normalised: bool) -> np.ndarray:
    """P_success(T), T = 0..H, from equation (1) summed literally over t1 for every T."""
    h = len(learn)
    if normalised:
        w = learn
    else:
        cdf = np.maximum.accumulate(learn)
        w = np.diff(cdf, prepend=0.0)
    out = np.zeros(h + 1)
    for T in range(1, h + 1):
        t1 = np.arange(1, T + 1)
        see = 1 - (1 - p_db) ** (T - t1)
        num = np.sum(w[:T] * see)
        p_l = num / np.sum(w[:T]) if normalised else num
        out[T] = 1 - (1 - p_l) ** n_robots
    return out


def consistent_local_survival(
    horizon: int, p_s: float, p_db: float, h: float, n_robots: int, n_objects: int
) -> np.ndarray:
    """1 - P_success(T), T = 0..horizon-1, of the consistent local model (a meeting delivers
    what was learned in its own step): the backward birth chain stepped one step at a time,
    every matrix entry from math.comb."""
    n = n_robots
    q, d = 1 - p_s, 1 - p_db
    phi = [q**a * (q + p_s * (1 - h) ** a) ** (n - a) for a in range(n + 1)]
    bm = np.zeros((n + 1, n + 1))
    for a in range(n + 1):
        for b in range(a, n + 1):
            bm[a, b] = math.comb(n - a, b - a) * p_db ** (b - a) * d ** (n - b)
    moments = np.ones((n_objects, horizon))
    for m in range(1, n_objects + 1):
        x = np.zeros(n + 1)
        x[0] = 1.0
        for T in range(1, horizon):
            x = (x @ bm) * np.array(phi) ** m
            moments[m - 1, T] = x.sum()
    out = np.zeros(horizon)
    for T in range(horizon):
        out[T] = sum(
            math.comb(n_objects, m) * (-1) ** (m + 1) * moments[m - 1, T]
            for m in range(1, n_objects + 1)
        )
    return out


def consistent_brute_force(
    T: int, p_s: float, p_db: float, h: float, n_robots: int, n_objects: int
) -> float:
    """P_success(T) of the consistent local model by enumerating every robot's last database
    meeting L_i in {0, 1, ..., T} (the definition, not the chain): a robot delivers an object
    iff it learned it at a step t <= L_i. Small N_r and T only."""
    q, d = 1 - p_s, 1 - p_db

    def p_last(L: int) -> float:
        return d**T if L == 0 else p_db * d ** (T - L)

    total = 0.0
    for lasts in itertools.product(range(T + 1), repeat=n_robots):
        weight = math.prod(p_last(L) for L in lasts)
        g = 1.0
        for t in range(1, T + 1):
            a = sum(1 for L in lasts if t <= L)
            g *= q**a * (q + p_s * (1 - h) ** a) ** (n_robots - a)
        total += weight * (1 - g) ** n_objects
    return total


def global_chain_success(horizon: int, p_s: float, n_robots: int, n_objects: int) -> np.ndarray:
    """P_success(T) of the consistent global chain, stepped literally (k missing locations)."""
    q = 1 - p_s
    lone = n_robots * q ** (n_objects * (n_robots - 1))
    x = np.zeros(n_objects + 1)
    x[n_objects] = 1.0
    out = np.zeros(horizon)
    for T in range(horizon):
        out[T] = x[0]
        new = np.zeros_like(x)
        for k in range(n_objects + 1):
            moved = 0.0
            for r in range(1, k + 1):
                pr = lone * math.comb(k, r) * p_s**r * q ** (k - r)
                new[k - r] += x[k] * pr
                moved += pr
            new[k] += x[k] * (1 - moved)
        x = new
    return out


def mc_local(
    p_s: float,
    p_r: float,
    p_db: float,
    p_c: float,
    n_robots: int,
    n_objects: int,
    replicas: int,
    rng: np.random.Generator,
    gossip: bool = False,
    max_steps: int = 100_000,
) -> np.ndarray:
    """Learning times [steps] of the idealised local process, simulated step by step.

    Per step, in the event backend's order: sightings, each broadcast to robots in range (P_c
    per pair) and lost to a listener that is broadcasting itself or in range of two
    broadcasters; with ``gossip``, robot pairs that meet (P_r) each pass one location chosen
    uniformly among those they know; then database meetings (the database takes what the robot
    knows, the robot the database's copy).
    """
    know = np.zeros((replicas, n_robots, n_objects), bool)
    db = np.zeros((replicas, n_objects), bool)
    done = np.full(replicas, -1)
    alive = np.arange(replicas)
    iu, ku = np.triu_indices(n_robots, 1)
    idx = np.arange(n_robots)
    t = 0
    while alive.size and t < max_steps:
        t += 1
        k, d, n = know[alive], db[alive], alive.size
        see = rng.random((n, n_robots, n_objects)) < p_s
        heard = np.zeros_like(see)
        if n_robots > 1:
            emit = see.any(2)
            in_range = rng.random((n, n_robots, n_robots)) < p_c
            in_range[:, idx, idx] = False
            em_in = in_range & emit[:, None, :]
            ok = (em_in.sum(2) == 1) & ~emit
            recv = em_in & ok[:, :, None]
            heard = np.einsum("nle,nej->nlj", recv.astype(np.int8), see.astype(np.int8)) > 0
        k |= see | heard
        if gossip and n_robots > 1:
            meet = rng.random((n, iu.size)) < p_r
            rr, pp = np.nonzero(meet)
            if rr.size:
                a, b = iu[pp], ku[pp]
                for src, dst in ((a, b), (b, a)):
                    kk = k[rr, src]
                    pick = (rng.random(kk.shape) * kk).argmax(1)
                    has = kk.any(1)
                    k[rr[has], dst[has], pick[has]] = True
        meet_db = rng.random((n, n_robots)) < p_db
        for i in range(n_robots):
            mi = meet_db[:, i]
            d[mi] |= k[mi, i]
            k[mi, i] |= d[mi]
        know[alive], db[alive] = k, d
        fin = d.all(1)
        done[alive[fin]] = t
        alive = alive[~fin]
    return done


def phase_type_draws(
    alpha: np.ndarray, t: np.ndarray, size, rng: np.random.Generator
) -> np.ndarray:
    """Draws of the phase-type law (alpha, T): the continuous-time chain run jump by jump (an
    exponential stay at rate -T[i, i], then the next phase or the exit)."""
    n = len(alpha)
    exit_rate = -t.sum(axis=1)
    jumps = np.concatenate([np.where(np.eye(n, dtype=bool), 0.0, t), exit_rate[:, None]], axis=1)
    jumps = jumps / jumps.sum(axis=1, keepdims=True)
    state = rng.choice(n, size=size, p=alpha)
    out = np.zeros(size)
    live = np.ones(size, dtype=bool)
    while live.any():
        i = state[live]
        out[live] += rng.standard_exponential(i.shape) / -t[i, i]
        u = rng.random(i.shape)
        nxt = (u[:, None] > np.cumsum(jumps[i], axis=1)).sum(axis=1)
        state[live] = nxt
        live[live] = nxt < n
    return out


def first_sighting_steps(
    first: tuple[np.ndarray, np.ndarray],
    revisit: tuple[np.ndarray, np.ndarray],
    see: np.ndarray,
    rng: np.random.Generator,
    start: np.ndarray | None = None,
    start_see: np.ndarray | None = None,
) -> np.ndarray:
    """The step (1-based: time (t - 1, t] is step t) of a robot's first sighting of a zone on
    a continuous clock: the first entry drawn from ``first`` (alpha, T), then revisits from
    ``revisit`` until an entry sees the object with probability ``see`` (an array: its shape is
    the draws'). ``start`` (the draws' shape): the chance that the robot starts in the zone,
    its start then a visit at time 0 (seen in step 1, with ``start_see``, default ``see``) in
    place of the first entry."""
    clock = phase_type_draws(*first, see.shape, rng)
    first_see = see
    if start is not None:
        at_start = rng.random(see.shape) < start
        clock[at_start] = 0.0
        if start_see is not None:
            first_see = np.where(at_start, start_see, see)
    seen = rng.random(see.shape) < first_see
    while not seen.all():
        miss = ~seen
        clock[miss] += phase_type_draws(*revisit, int(miss.sum()), rng)
        seen[miss] = rng.random(int(miss.sum())) < see[miss]
    return np.maximum(1, np.ceil(clock)).astype(np.int64)


def mc_simulated_local(
    s_zone: np.ndarray,
    f_zone: np.ndarray,
    accept_s: np.ndarray,
    accept_f: np.ndarray,
    meet_s: float,
    p_db: float,
    n_robots: int,
    n_objects: int,
    replicas: int,
    rng: np.random.Generator,
    max_steps: int = 200_000,
    relayed: float = 0.0,
    first_step=None,
) -> np.ndarray:
    """Learning times [steps] of the process the ``simulated`` variant assumes (local), step
    by step with exact weights: per (robot, object zone) a state N / S (a sighting, w = 99) /
    F (a crossing without detection, w = 1; from N only if the robot's copy has w > 0), met
    with P_db (a sighting: ``meet_s``, the first of its knowers), the delivery taken with
    probability ``accept`` (its tau newer; always while the database has w = 0) and averaged
    into the database, w = (w + v)/2, robot after robot (a sighting delivered by a robot it
    was told to, with probability ``relayed``: v = (w + 99)/2, that robot's copy being the
    database's weight); the robot then copies the database (state N). Objects sit in distinct
    zones drawn uniformly among the given ones. Learned: every object's w > max(H, 1), H the
    threshold of section 2.3 over the database's positive weights. ``first_step(zones, rng)``
    (the sweep): each robot's first sighting of each object's zone falls in the step it returns
    for an array of zone indices, (replicas, robots, objects); the later ones at s."""
    n_zones = len(s_zone)
    pick = np.argsort(rng.random((replicas, n_zones)), axis=1)[:, :n_objects]
    sweep = None
    if first_step is not None:
        sweep = first_step(np.broadcast_to(pick[:, None, :], (replicas, n_robots, n_objects)), rng)
    s, f = s_zone[pick][:, None, :], f_zone[pick][:, None, :]
    a_s, a_f = accept_s[pick][:, None, :], accept_f[pick][:, None, :]
    state = np.zeros((replicas, n_robots, n_objects), np.int8)
    copy_pos = np.zeros((replicas, n_robots, n_objects), bool)
    w = np.zeros((replicas, n_objects))
    done = np.full(replicas, -1)
    value = np.array([np.nan, 99.0, 1.0])
    for t in range(1, max_steps + 1):
        alive = done < 0
        if not alive.any():
            break
        u = rng.random(state.shape)
        sight = u < s if sweep is None else np.where(sweep < t, u < s, sweep == t)
        forget = ~sight & (u >= s) & (u < s + f) & ((state != 0) | copy_pos)
        state[sight] = 1
        state[forget] = 2
        p_meet = np.where(state == 1, meet_s, p_db)
        meets = rng.random(state.shape) < p_meet
        odds = rng.random(state.shape) < np.where(state == 1, a_s, a_f)
        relay = rng.random(state.shape) < relayed if relayed else np.zeros(state.shape, bool)
        for i in range(n_robots):
            # rule 3 refuses only a tau older than the database's: none while it has w = 0
            tk = meets[:, i] & (state[:, i] != 0) & (odds[:, i] | (w == 0))
            v = value[state[:, i].clip(1)]
            v = np.where(relay[:, i] & (state[:, i] == 1), (w + v) / 2.0, v)
            w = np.where(tk, (w + v) / 2.0, w)
            m = meets[:, i]
            state[:, i][m] = 0
            copy_pos[:, i] = np.where(m, w > 0, copy_pos[:, i])
        pos = w > 0
        count = pos.sum(1)
        hi = np.where(pos, w, -np.inf).max(1)
        lo = np.where(pos, w, np.inf).min(1)
        mean = np.where(count > 0, np.where(pos, w, 0).sum(1) / np.maximum(count, 1), 0)
        bar = np.maximum(((hi - lo) / 2 + mean) / 2, 1.0)
        learned = alive & (count == n_objects) & (w > bar[:, None]).all(1)
        done[learned] = t
    return done


def mc_simulated_zones(
    zones,
    s_zone: np.ndarray,
    f_zone: np.ndarray,
    p_db: float,
    n_objects: int,
    replicas: int,
    rng: np.random.Generator,
    first_step=None,
) -> np.ndarray:
    """:func:`mc_simulated_local` with the meeting, acceptance and relay values the variant
    derived for ``zones`` (a ``LocalZones`` of the zones' kinds s_zone, f_zone, one per zone):
    the process with the variant's own inputs, stepped exactly."""
    from swarmmap.analytic.simulated import F_STATE, S_STATE

    return mc_simulated_local(
        s_zone,
        f_zone,
        zones.accept[:, S_STATE],
        zones.accept[:, F_STATE],
        float(zones.meet[0, S_STATE]),
        p_db,
        zones.n_robots,
        n_objects,
        replicas,
        rng,
        relayed=zones.relayed,
        first_step=first_step,
    )


def mc_simulated_global(
    s: float,
    f: float,
    quiet: float,
    tells: bool,
    n_robots: int,
    steps: int,
    runs: int,
    rng: np.random.Generator,
    each_once: bool = False,
) -> np.ndarray:
    """The database's weight of one occupied zone under global communication, step by step,
    with exact weights (no grid): the process of the ``simulated`` variant's chain (j, w)
    (docs/model.md, section 11). A step is N_r turns; a turn's robot is drawn at random
    (a knower, w > 1, with probability j / N_r), or, with ``each_once``, every robot takes
    one turn in a random order (each robot's Bernoulli draws, as the event backend has them).
    A turn: a sighting with s, else a knower's crossing without detection with f / (1 - s) (so
    f a turn). A sighting heard (``quiet``) makes w = (w + 99) / 2 and every robot a knower;
    jammed, only the sighter. A forgetting makes the robot no knower and, when ``tells``,
    heard with ``quiet``, w = (w + 1) / 2. Returns the weights (steps + 1, runs) from w = 0,
    no knower."""
    w = np.zeros(runs)
    knows = np.zeros((runs, n_robots), dtype=bool)
    rows = np.arange(runs)
    out = [w.copy()]
    for _ in range(steps):
        if each_once:
            order = np.argsort(rng.random((runs, n_robots)), axis=1).T
        else:
            order = rng.integers(0, n_robots, (n_robots, runs))
        for r in order:
            u, heard = rng.random(runs), rng.random(runs) < quiet
            was = knows[rows, r]
            sight = u < s
            forget = ~sight & was & (u < s + f)
            told = sight & heard
            w = np.where(told, (w + 99.0) / 2.0, w)
            knows[told] = True
            knows[rows[sight], r[sight]] = True
            knows[rows[forget], r[forget]] = False
            if tells:
                w = np.where(forget & heard, (w + 1.0) / 2.0, w)
        out.append(w.copy())
    return np.stack(out)
