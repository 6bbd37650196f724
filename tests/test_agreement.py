"""The model hierarchy's agreement table (swarmmap.pipeline.agreement) on constructed tables."""

from __future__ import annotations

import math

import pytest

from swarmmap.pipeline import agreement
from swarmmap.pipeline.compare import SCORECARD_COLUMNS


def _row(
    figure,
    backend,
    variant,
    n,
    mean,
    metric="learning_time_s",
    std=None,
    runs=None,
    censored=0,
    arena="small",
    period=None,
):
    return {
        "figure": figure,
        "panel": f"p-{arena}",
        "backend": backend,
        "variant": variant,
        "comm": "local",
        "arena": arena,
        "n_robots": n,
        "period_s": period,
        "time_s": None,
        "metric": metric,
        "mean": mean,
        "std": std,
        "n_runs": runs,
        "n_censored": censored,
    }


def _tables():
    a = "consistent_calibrated"
    return [
        # n = 1 (measured: in sample) and n = 3 (held out)
        _row("fig4", "sensor", "default", 1, 100.0, std=20.0, runs=4),
        _row("fig4", "event", "calibrated", 1, 110.0, std=30.0, runs=9),
        _row("fig4", "analytic", a, 1, 90.0),
        _row("fig4", "sensor", "default", 3, 50.0, std=10.0, runs=4),
        _row("fig4", "event", "calibrated", 3, 80.0, std=6.0, runs=9),
        _row("fig4", "analytic", a, 3, 60.0),
        # censored sensor point: left out
        _row("fig4", "sensor", "default", 5, 40.0, std=1.0, runs=4, censored=1),
        _row("fig4", "event", "calibrated", 5, 41.0, std=1.0, runs=4),
        # other series and the time series are ignored
        _row("fig4", "event", "default", 1, 500.0),
        {**_row("fig4", "sensor", "default", 1, 3.0), "time_s": 10.0},
        # figure 5: a zero reference gives no relative error but is still judged by SE
        _row("fig5", "sensor", "default", 1, 0.0, "mean_incorrect", 0.5, 4, period=8.0),
        _row("fig5", "event", "calibrated", 1, 0.4, "mean_incorrect", 0.5, 4, period=8.0),
    ]


def test_points_pairs_splits_and_errors():
    pts = agreement.agreement_points(_tables(), {"small": [1]})
    key = {(p["figure"], p["n_robots"], p["pair"]): p for p in pts}
    assert len(pts) == 2 * 3 + 1
    p = key[("fig4", 1, "event_vs_sensor")]
    assert p["split"] == "in_sample"
    assert p["rel_error"] == pytest.approx(0.10)
    assert p["combined_se"] == pytest.approx(math.hypot(20 / 2, 30 / 3))
    assert p["within_tolerance"]
    q = key[("fig4", 3, "event_vs_sensor")]
    assert q["split"] == "held_out"
    assert q["rel_error"] == pytest.approx(0.6)
    assert not q["within_tolerance"]  # 30 > 25 % of 50 and > 2 * hypot(5, 2)
    assert key[("fig4", 3, "analytic_vs_event")]["rel_error"] == pytest.approx(60 / 80 - 1)
    assert key[("fig4", 1, "analytic_vs_sensor")]["combined_se"] == pytest.approx(10.0)
    assert ("fig4", 5, "event_vs_sensor") not in key
    z = key[("fig5", 1, "event_vs_sensor")]
    assert z["rel_error"] is None
    assert z["within_tolerance"]


def test_the_sensors_learning_time_is_read_in_whole_steps():
    """Where the sensor's table has its learning times in whole model steps, they are its
    reference (the event backend's and the model's clock); its own row is not used."""
    rows = [
        _row("fig6", "sensor", "default", 1, 8.8, std=3.0, runs=9),
        _row("fig6", "sensor", "default", 1, 10.3, agreement.STEPS_METRIC, std=3.2, runs=9),
        _row("fig6", "event", "calibrated", 1, 12.0, std=4.0, runs=16),
    ]
    (p,) = [p for p in agreement.agreement_points(rows, {}) if p["pair"] == "event_vs_sensor"]
    assert p["metric"] == "learning_time_s"
    assert p["reference"] == pytest.approx(10.3)
    assert p["combined_se"] == pytest.approx(math.hypot(3.2 / 3, 4.0 / 4))


def test_summary_medians_and_goals():
    pts = agreement.agreement_points(_tables(), {"small": [1]})
    summary = {(s["figure"], s["pair"], s["split"]): s for s in agreement.agreement_summary(pts)}
    ev_all = summary[("fig4", "event_vs_sensor", "all")]
    assert ev_all["points"] == 2
    assert ev_all["median_abs_rel_error"] == pytest.approx((0.1 + 0.6) / 2)
    assert ev_all["max_abs_rel_error"] == pytest.approx(0.6)
    assert ev_all["points_within_tolerance"] == 1
    assert ev_all["meets_goal"] is False
    assert summary[("fig4", "event_vs_sensor", "in_sample")]["median_abs_rel_error"] == (
        pytest.approx(0.1)
    )
    an = summary[("fig4", "analytic_vs_sensor", "all")]
    assert an["median_abs_rel_error"] == pytest.approx((0.1 + 0.2) / 2)
    assert an["meets_goal"] is True  # 15 % <= 25 %
    assert summary[("fig5", "event_vs_sensor", "all")]["meets_goal"] is None  # no rel. error


def test_markdown_and_cards():
    summary = agreement.agreement_summary(agreement.agreement_points(_tables(), {"small": [1]}))
    md = agreement.agreement_markdown(summary, reading="literal")
    assert "| fig4 | event_vs_sensor | 10% | 10% (1) | 60% (1) | 35% | 1/2 | no |" in md
    assert "`literal`" in md
    cards = agreement.agreement_cards(summary)
    assert all(set(c) == set(SCORECARD_COLUMNS) for c in cards)
    verdicts = {(c["figure"], c["claim"]): c["verdict"] for c in cards}
    assert verdicts[("fig4", "H:event_vs_sensor")] == "FAIL"
    assert verdicts[("fig4", "H:analytic_vs_sensor")] == "PASS"
    assert verdicts[("fig5", "H:event_vs_sensor")] == "N/A"
    assert "<td>fig4</td><td>event_vs_sensor</td>" in agreement.agreement_html(summary)


def test_write_agreement(tmp_path):
    from swarmmap.figures.beyond import read_rows
    from swarmmap.pipeline.tables import TABLE_COLUMNS, write_table

    write_table(tmp_path / "t.csv", TABLE_COLUMNS, _tables())
    agreement.write_agreement(
        [str(tmp_path / "t.csv")],
        {"small": [1]},
        str(tmp_path / "h.csv"),
        str(tmp_path / "s.csv"),
        str(tmp_path / "h.html"),
        [str(tmp_path / "h.png")],
    )
    assert len(read_rows(tmp_path / "h.csv")) == 7
    back = read_rows(tmp_path / "s.csv")
    assert {r["split"] for r in back} == {"in_sample", "held_out", "all"}
    assert (tmp_path / "h.png").stat().st_size > 10_000


def test_the_simulated_variant_is_preferred_where_it_is_computed():
    rows = [*_tables(), _row("fig4", "analytic", "simulated_calibrated", 3, 75.0)]
    pts = agreement.agreement_points(rows, {"small": [1]})
    key = {(p["n_robots"], p["pair"]): p for p in pts}
    assert key[(3, "analytic_vs_event")]["predicted_variant"] == "simulated_calibrated"
    assert key[(3, "analytic_vs_event")]["rel_error"] == pytest.approx(75 / 80 - 1)
    assert key[(1, "analytic_vs_event")]["predicted_variant"] == "consistent_calibrated"
    summary = agreement.agreement_summary(pts)
    s = next(
        s
        for s in summary
        if (s["figure"], s["pair"], s["split"]) == ("fig4", "analytic_vs_event", "all")
    )
    assert s["predicted_variant"] == "consistent_calibrated,simulated_calibrated"
