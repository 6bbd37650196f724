"""The primitives below the four rates (swarmmap.studies.primitives): synthetic values go into
the event backend and the calibration's measurement recovers each within its interval.

Each event run reports the counts the sensor backend reports (crossings per ring, rule 2's
triggers of free and occupied zones, broadcasting robots and those jammed); the calibration
pools them exactly as it pools sensor runs.
"""

from __future__ import annotations

import numpy as np
import pytest

from swarmmap.config import load_config
from swarmmap.events.zones import zone_rates
from swarmmap.run.experiment import RunSpec, run_batch, scenario_for, summarise
from swarmmap.studies import calibration, primitives


def _measured(comm, arena, n, overrides, runs=4, duration=1500.0, seed=3):
    cfg = load_config(overrides=["reading=literal", *overrides])  # rule 2 by zone
    specs = [
        RunSpec("event", comm, arena, n, duration_s=duration, seed=seed, replica=i)
        for i in range(runs)
    ]
    batch = summarise(specs[0], run_batch(specs, cfg))
    sc = scenario_for(specs[0], cfg)
    weights = (cfg["event"]["ring_weights"] or {}).get(arena)
    return calibration.measure([batch])[arena], zone_rates(sc, weights), sc, batch


def _inside(d, value):
    assert d["ci_low"] <= value <= d["ci_high"], (d["ci_low"], value, d["ci_high"])


def test_crossing_rates_per_ring_are_recovered():
    weights = [3.0, 1.0, 2.0, 1.0, 3.0]
    m, zr, _sc, _ = _measured(
        "local",
        "small",
        5,
        [
            "event.crossings_per_step=0.7",
            f"event.ring_weights.small=[{','.join(map(str, weights))}]",
        ],
    )
    exposure = m["crossings_per_step"]["exposure_steps"]
    rates = primitives.ring_crossing_rates(
        m["crossings_per_ring"], exposure, zr.zones_per_ring.tolist(), 0.999
    )
    for d, expected in zip(rates, zr.ring_value(zr.cross), strict=True):
        _inside(d, expected)
    total = m["crossings_per_step"]
    assert abs(total["value"] - 0.7) < 4 * np.sqrt(0.7 / total["exposure_steps"])


def test_forgetting_rates_and_see_given_crossing_are_recovered():
    """Equal crossing probability in every zone (ring weights by zones per ring): a free zone
    is forgotten at cross per step, an occupied one at cross * (1 - see_given_crossing)."""
    see = 0.55
    m, zr, _sc, _ = _measured(
        "local",
        "small",
        5,
        [
            "event.crossings_per_step=0.8",
            "event.ring_weights.small=[1,1,1,1,1]",
            f"event.see_given_crossing={see}",
        ],
    )
    cross = float(zr.cross[0])
    assert np.allclose(zr.cross, cross)
    p = {k: v.as_dict() for k, v in m["primitives"].items()}
    _inside(p["forgetting_free"], cross)
    _inside(p["forgetting_occupied"], cross * (1 - see))
    # what the calibration feeds back: 1 - occupied / free
    effective = 1 - p["forgetting_occupied"]["value"] / p["forgetting_free"]["value"]
    assert effective == pytest.approx(see, abs=0.06)


@pytest.mark.parametrize("window", [0.58, None])
def test_the_jamming_window_is_recovered(window):
    """Sightings only (no forgetting broadcast): the robots broadcast independently, as the
    window's law assumes. Broadcast forgetting makes them broadcast together (every robot that
    heard of an object forgets it, and says so, when it next crosses its zone beside the
    patch), a correlation the measured window then absorbs (about 0.77 s for 0.58 here)."""
    overrides = ["event.global_forgetting=none"]
    overrides += [] if window is None else [f"event.jamming_window_s={window}"]
    m, _, sc, _batch = _measured("global", "square", 4, overrides, runs=3, duration=600.0)
    jam = m["jamming_window_s"]
    expected = sc.primitives.step_s if window is None else window
    assert jam["count"] > 20
    _inside(jam, expected)


def test_jamming_window_law():
    # one run: 3 robots, each broadcasting in 10 % of 1 s windows over 1000 s
    runs = [(300.0, 3, 1000.0)]
    r = 300.0 / (3 * 1000.0)
    for w in (0.05, 0.5, 1.0):
        jammed = 300.0 * (1 - (1 - r * w) ** 2)
        assert primitives.jamming_window(jammed, runs) == pytest.approx(w, rel=1e-9)
    assert primitives.jamming_window(0.0, runs) == 0.0
    assert primitives.jamming_window(5.0, [(10.0, 1, 100.0)]) == 0.0  # one robot never jams


def _walk_measured(*settings):
    """The calibration's measurement of event runs of the exploration walk (2.5 moves a step;
    2 robots in the square, 4 runs of 600 s): the primitives as dicts, and the batch."""
    walk = ["event.exploration=walk", "event.crossings_per_step=2.5", *settings]
    m, _zr, _sc, batch = _measured("global", "square", 2, walk, duration=600.0)
    return {k: v.as_dict() for k, v in m["primitives"].items()}, batch


def _walk_overlay(batch, overrides):
    """The event overlay the calibration writes for ``batch`` under ``overrides``."""
    cfg = load_config(overrides=overrides)
    doc = calibration.write_rates([batch], cfg, "/dev/null")
    return calibration.calibrated_config(cfg, doc, "square", "event")["event"]


def test_the_exploration_walks_shares_are_recovered():
    """The walk's shares of going back and of entering a least crossed neighbour, fed to the
    event backend, come back from the calibration's measurement within their intervals, and
    the calibration's overlay with ``exploration: walk`` feeds them back."""
    back, follow = 0.15, 0.6
    p, batch = _walk_measured(f"event.walk_back={back}", f"event.walk_follow={follow}")
    _inside(p["walk_back"], back)
    _inside(p["walk_follow"], follow)
    see = p["see_given_crossing"]["value"]
    for mode, fed in (("walk_shares", (p["walk_back"]["value"], p["walk_follow"]["value"])),
                      ("walk", (None, 1.0))):  # fmt: skip
        event = _walk_overlay(batch, [f"beyond.calibration.exploration={mode}"])
        assert event["exploration"] == "walk"
        assert (event["walk_back"], event["walk_follow"]) == pytest.approx(fed)
        assert event["see_given_crossing"] == pytest.approx(see)


def test_the_position_errors_effects_are_recovered():
    """A wrong-zone share and a spot miss fed to the event backend's walk (spot forgetting)
    come back from the calibration's measurement within their intervals, and the calibration's
    walk overlay feeds them back as constant shares with
    ``beyond.calibration.position_error_by_time: false`` (and drops both with
    ``beyond.calibration.position_error: false``)."""
    wrong, miss = 0.2, 0.3
    p, batch = _walk_measured(
        "event.forgetting=spot",
        "event.see_given_crossing=0.5",
        f"event.wrong_zone={wrong}",
        f"event.spot_miss={miss}",
    )
    _inside(p["sighting_wrong_zone"], wrong)
    _inside(p["spot_miss"], miss)
    assert p["sighting_wrong_zone"]["exposure_steps"] > 100  # sightings made
    assert p["spot_miss"]["exposure_steps"] > 100  # unseen visits of occupied zones
    measured = {"wrong_zone": "sighting_wrong_zone", "spot_miss": "spot_miss"}
    for fed in ("true", "false"):
        event = _walk_overlay(
            batch,
            [
                "event.forgetting=spot",
                f"beyond.calibration.position_error={fed}",
                "beyond.calibration.position_error_by_time=false",  # the constant shares
            ],
        )
        for key, name in measured.items():
            expected = p[name]["value"] if fed == "true" else 0.0
            assert event[key] == pytest.approx(expected)


def test_the_position_error_by_time_is_recovered():
    """A schedule of both effects by the time since the start, fed to the event backend's walk
    (spot forgetting), comes back bin by bin from the calibration's measurement within each
    bin's interval (extra.position_error_by_time, pooled); the calibration's overlay feeds it
    back (also through its --set overrides), and leaves it out with
    ``beyond.calibration.position_error_by_time: false``."""
    edges, wrong, miss = [0, 40, 120], [0.0, 0.3, 0.1], [0.5, 0.0, 0.2]
    sched = f"{{edges_s: {edges}, wrong_zone: {wrong}, spot_miss: {miss}}}"
    _p, batch = _walk_measured(
        "event.forgetting=spot",
        "event.see_given_crossing=0.5",
        f"event.position_error_by_time={sched}",
    )
    pooled = primitives.pooled_position_error(batch["runs"], 0.95)
    assert pooled["edges_s"] == [0.0, 40.0, 120.0]
    for effect, fed in (("wrong_zone", wrong), ("spot_miss", miss)):
        d = pooled[effect]
        assert min(d["exposure"]) > 15  # sightings, unseen visits of occupied zones
        for k, share in enumerate(fed):
            _inside({"ci_low": d["ci_low"][k], "ci_high": d["ci_high"][k]}, share)
        assert pooled["schedule"][effect] == d["value"]
    on = _walk_overlay(batch, ["event.forgetting=spot"])
    assert on["position_error_by_time"] == pooled["schedule"]
    assert on["wrong_zone"] == on["spot_miss"] == 0.0  # the schedule in place of the shares
    cfg = load_config(overrides=["event.forgetting=spot"])
    doc = calibration.write_rates([batch], cfg, "/dev/null")
    via_set = load_config(overrides=doc["arenas"]["square"]["overrides"]["event"])
    got = via_set["event"]["position_error_by_time"]
    for key, want in pooled["schedule"].items():
        assert got[key] == pytest.approx(want, rel=1e-12)
    off = ["event.forgetting=spot", "beyond.calibration.position_error_by_time=false"]
    assert _walk_overlay(batch, off)["position_error_by_time"] is None


def test_a_bin_the_runs_did_not_reach_takes_the_share_before_it():
    """Pooling: a bin without exposure has no share (None) and its schedule carries the one
    before it; 0 before the first measured."""
    run = {
        "extra": {
            "position_error_by_time": {
                "edges_s": [0.0, 10.0, 20.0, 40.0],
                "wrong_zone": [[0.0, 0.0], [1.0, 4.0], [0.0, 0.0], [3.0, 6.0]],
            }
        }
    }
    pooled = primitives.pooled_position_error([run, run], 0.95)
    assert pooled["wrong_zone"]["value"] == [None, 0.25, None, 0.5]
    assert pooled["wrong_zone"]["count"] == [0.0, 2.0, 0.0, 6.0]
    assert pooled["schedule"]["wrong_zone"] == [0.0, 0.25, 0.25, 0.5]
    assert "spot_miss" not in pooled["schedule"]
    assert primitives.pooled_position_error([{"extra": {}}], 0.95) is None


def test_the_pooled_revisit_cv_and_its_geometric_reference():
    """Pooled over runs by summing counts, sums and squares, with a bootstrap interval over
    runs that holds the value and is the same on every call; the reference for independent
    crossings is a mixture of geometric laws, sqrt(1 - p) when every zone has the same p."""

    def run_of(gaps):
        g = np.asarray(gaps, dtype=float)
        return {
            "spec": {"n_robots": 1},
            "extra": {"revisit_counts": [g.size, g.sum(), (g**2).sum()], "steps": 100},
        }

    rng = np.random.default_rng(0)
    runs = [run_of(rng.exponential(5.0, 200)) for _ in range(6)]
    out = primitives.pooled_revisit_cv(runs, 0.95)
    n, s, q = np.sum([r["extra"]["revisit_counts"] for r in runs], axis=0)
    assert out["value"] == pytest.approx(np.sqrt(q / n - (s / n) ** 2) / (s / n))
    assert out["ci_low"] < out["value"] < out["ci_high"]
    assert 0.8 < out["value"] < 1.2  # exponential gaps: CV 1
    assert primitives.pooled_revisit_cv(runs, 0.95) == out
    assert primitives.pooled_revisit_cv(runs[:1], 0.95)["ci_low"] is None
    p = np.full(16, 0.1)
    assert primitives.geometric_revisit_cv(p) == pytest.approx(np.sqrt(0.9))
    # unequal rates: the pooled law is wider than any zone's own
    mixed = primitives.geometric_revisit_cv([0.01, 0.1, 0.3])
    assert mixed > max(np.sqrt(1 - x) for x in (0.01, 0.1, 0.3))
    draws = np.concatenate([rng.geometric(x, size=int(200000 * x)) for x in (0.01, 0.1, 0.3)])
    assert mixed == pytest.approx(draws.std() / draws.mean(), rel=0.03)


def _sweep_run(revisit, first, never, exposure, n_robots=1, steps=100):
    counts = {"revisit": revisit, "first": first, "never": never, "exposure_steps": exposure}
    return {"spec": {"n_robots": n_robots}, "extra": {"sweep_counts": counts, "steps": steps}}


def test_the_pooled_sweep_normalises_every_time_by_its_rings_visit_rate():
    """Two rings, by hand: ring 0 entered 4 times in 40 zone steps (rate 0.1: times x 0.1),
    ring 1 4 times in 20 (rate 0.2); the runs' counts are summed before normalising."""
    runs = [
        _sweep_run([[1, 10, 100], [2, 8, 32]], [[1, 5, 25], [0, 0, 0]], [1, 0], [20, 10]),
        _sweep_run([[1, 20, 400], [1, 4, 16]], [[1, 15, 225], [1, 2, 4]], [0, 2], [20, 10]),
    ]
    out = primitives.pooled_sweep(runs, 0.95)
    first = np.array([0.5, 1.5, 0.4])  # 5 and 15 in ring 0, 2 in ring 1
    gaps = np.array([1.0, 2.0, 0.8, 0.8, 0.8])  # 10, 20 in ring 0; 4, 4 and 4 in ring 1
    assert out["first_entry"]["value"] == pytest.approx(first.mean())
    assert out["first_entry_cv"]["value"] == pytest.approx(first.std() / first.mean())
    assert out["revisit_mean"] == pytest.approx(gaps.mean())
    assert out["revisit_cv"]["value"] == pytest.approx(gaps.std() / gaps.mean())
    assert out["censored"] == pytest.approx(3 / 6)
    assert out["first_entry"]["count"] == 3
    assert out["revisit_cv"]["count"] == 5
    assert out["first_entry"]["exposure_steps"] == 200
    for name in ("first_entry", "first_entry_cv", "revisit_cv"):
        assert out[name]["ci_low"] <= out[name]["value"] <= out[name]["ci_high"]
    assert primitives.pooled_sweep(runs, 0.95) == out
    assert primitives.pooled_sweep(runs[1:], 0.95)["first_entry"]["ci_low"] is None
    assert primitives.pooled_sweep(runs[:1], 0.95) is None  # one first entry
    assert primitives.pooled_sweep([{"spec": {"n_robots": 1}, "extra": {}}], 0.95) is None


def test_independent_crossings_sweep_like_a_memoryless_clock():
    """Zones entered at the times of independent Poisson clocks, three rings at rates 10
    times apart, long runs: the first entry takes one mean revisit time with CV 1, revisits
    have CV 1, and no pair is left unentered; without the per-ring normalisation the pooled
    revisit CV would be well above 1."""
    rng = np.random.default_rng(11)
    rates, zones, steps, robots = np.array([0.2, 0.05, 0.02]), np.array([4, 8, 12]), 3000.0, 2
    runs = []
    for _ in range(8):
        revisit, first = np.zeros((3, 3)), np.zeros((3, 3))
        never = np.zeros(3, dtype=int)
        for k, (p, m) in enumerate(zip(rates, zones, strict=True)):
            for _pair in range(robots * m):
                t = np.cumsum(rng.exponential(1 / p, size=int(3 * p * steps) + 50))
                t = t[t <= steps]
                if t.size == 0:
                    never[k] += 1
                    continue
                gaps = np.diff(t)
                first[k] += (1, t[0], t[0] ** 2)
                revisit[k] += (gaps.size, gaps.sum(), (gaps**2).sum())
        runs.append(_sweep_run(revisit.tolist(), first.tolist(), never.tolist(),
                               (robots * steps * zones).tolist(), robots, steps))  # fmt: skip
    out = primitives.pooled_sweep(runs, 0.99)
    for name in ("first_entry", "first_entry_cv", "revisit_cv"):
        _inside(out[name], 1.0)
    assert out["revisit_mean"] == pytest.approx(1.0, abs=0.02)
    assert out["censored"] == 0.0
    n, s, q = np.sum([np.asarray(r["extra"]["sweep_counts"]["revisit"]) for r in runs], (0, 1))
    assert np.sqrt(q / n - (s / n) ** 2) / (s / n) > 1.3  # the raw gaps: a mixture of rates


def test_the_calibration_writes_the_sweeps_law_into_the_event_overlay():
    """The walk's sweep, measured by the calibration (rates.yaml's ``sweep``, with intervals,
    and rates.csv's rows), goes into the event overlay as ``model.sweep``, the same in the
    overlay and in the ``--set`` overrides; the analytic overlay has none."""
    _p, batch = _walk_measured("event.walk_follow=1.0")
    cfg = load_config()
    doc = calibration.write_rates([batch], cfg, "/dev/null")
    entry = doc["arenas"]["square"]
    law = primitives.pooled_sweep(batch["runs"], float(cfg["beyond"]["calibration"]["confidence"]))
    keys = ("first_entry", "first_entry_cv", "revisit_cv")
    for k in keys:
        assert entry["sweep"][k]["value"] == law[k]["value"]
        assert entry["sweep"][k]["ci_low"] < law[k]["value"] < entry["sweep"][k]["ci_high"]
    assert entry["sweep"]["censored"] == 0.0  # 600 s: every robot entered every zone
    assert 0.4 < entry["sweep"]["first_entry"]["value"] < 0.8  # the rule: sooner than 1
    expected = {k: law[k]["value"] for k in keys}
    event = calibration.calibrated_config(cfg, doc, "square", "event")
    assert event["model"]["sweep"] == expected
    via_set = load_config(overrides=entry["overrides"]["event"])
    assert via_set["model"]["sweep"] == pytest.approx(expected, rel=1e-15)
    assert not any("sweep" in o for o in entry["overrides"]["analytic"])
    rows = {r["rate"]: r for r in calibration.rates_rows(doc) if r["arena"] == "square"}
    assert rows["sweep_first_entry"]["measured"] == expected["first_entry"]
    assert rows["sweep_revisit_cv"]["geometric"] == 1.0
