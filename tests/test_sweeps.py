"""The pipeline's plan: which points each figure needs, their seeds, keys and command lines."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from swarmmap.cli import build_parser
from swarmmap.cli.run import specs_from_argv
from swarmmap.config import load_config
from swarmmap.pipeline import sweeps
from swarmmap.pipeline.paths import FIGURES, Layout, _main
from swarmmap.run import backends
from swarmmap.studies.event_plan import VARIANTS, compute_points

ROOT = Path(__file__).resolve().parents[1]
ALL = ["analytic", "event", "sensor"]


@pytest.fixture(scope="module")
def paper():
    return load_config(ROOT / "config" / "paper.yaml")


@pytest.fixture(scope="module")
def smoke():
    return load_config(ROOT / "config" / "smoke.yaml")


def test_paper_protocol_point_counts(paper):
    plans = sweeps.plan(paper, ALL)
    fig4 = plans["fig4"]
    # 10 + 15 robot counts x (event, event --ideal, sensor)
    assert len(fig4.sims) == 3 * 25
    assert {s.runs for s in fig4.sims} == {10}
    assert {s.duration_s for s in fig4.sims if s.backend == "event"} == {1000.0}
    top = [p for p in plans["fig5"].panels if p.kind == "means"]
    assert [len(p.sims) for p in top] == [2 * 3 * 15, 2 * 3 * 15]
    small = next(p for p in top if p.arena == "small")
    periods = sorted({s.period_s for s in small.sims})
    assert periods == [8.0 * k for k in range(1, 16)]
    event = [s for s in small.sims if s.backend == "event" and s.period_s == 120]
    assert {s.duration_s for s in event} == {5000 * 120.0}
    assert [p.name for p in plans["fig8"].panels] == [f"robots-{n}" for n in (1, 2, 3, 4)]
    fit = [a for a in plans["fig6"].analytic if a.overrides]
    assert {a.variant for a in fit} == {"as_printed_ps1.2"}
    assert all(a.overrides == ("model.p_s_scale=1.2",) for a in fit)


def test_sensor_cap_and_sample_interval(paper):
    plans = sweeps.plan(paper, ALL)
    cap = paper["figures"]["sensor_duration_s"]
    assert cap is not None
    top = [s for p in plans["fig5"].panels if p.kind == "means" for s in p.sims]
    for s in top:
        if s.backend == "sensor":
            assert s.duration_s == min(cap, 5000 * s.period_s)
    # long mean-only runs record at most max_samples regular samples
    long = next(s for s in top if s.backend == "event" and s.period_s == 420)
    assert long.overrides == (f"run.sample_dt_s={5000 * 420 / 2000:g}",)


def test_seed_is_shared_across_backends_and_durations(paper):
    plans = sweeps.plan(paper, ALL)
    by_point = {}
    for fig in plans.values():
        for s in fig.sims:
            by_point.setdefault((s.comm, s.arena, s.n_robots, s.period_s), set()).add(s.seed)
        for a in fig.analytic:
            if a.series:
                by_point.setdefault((a.comm, a.arena, a.n_robots, a.period_s), set()).add(a.seed)
    assert all(len(seeds) == 1 for seeds in by_point.values())
    assert len({next(iter(s)) for s in by_point.values()}) == len(by_point)


def test_shared_points_are_one_job(paper):
    plans = sweeps.plan(paper, ALL)
    jobs = sweeps.run_jobs(plans, ["sensor"])
    fig7 = {s.key for s in plans["fig7"].sims if s.backend == "event" and s.period_s == 100}
    fig8 = {s.key for s in plans["fig8"].sims if s.backend == "event"}
    assert fig8 <= fig7  # figure 8's runs are figure 7's at P = 100 s
    event_points = {s for f in plans.values() for s in f.sims if s.backend == "event"}
    assert len(jobs["event"]) == len({s.key for s in event_points})
    sensor_points = {s for f in plans.values() for s in f.sims if s.backend == "sensor"}
    assert len(jobs["sensor"]) == sum(s.runs for s in sensor_points)


def test_keys_match_the_wildcard_pattern_and_are_unique(paper, smoke):
    pattern = re.compile(sweeps.KEY_PATTERN)
    for cfg in (paper, smoke):
        plans = sweeps.plan(cfg, ALL)
        for split in ([], ["event", "sensor"]):
            jobs = sweeps.run_jobs(plans, split)
            for backend in jobs:
                for key in jobs[backend]:
                    assert pattern.fullmatch(key), key
                    assert "{" not in key


def test_command_lines_parse_and_name_the_point(smoke):
    parser = build_parser()
    jobs = sweeps.run_jobs(sweeps.plan(smoke, ALL), ["sensor"])
    for backend in jobs:
        for job in jobs[backend].values():
            args = parser.parse_args([*job.cli_args(), "--out", "x.json"])
            assert args.reading == job.point.reading
            assert (args.replica is None) == (job.replica is None)
            # the runs the command names are the point's, and its result says so
            specs = specs_from_argv(job.cli_args()[1:])
            runs = [job.replica] if job.replica is not None else range(job.point.runs)
            assert specs == [job.point.run_spec(i) for i in runs]
            batch = len(specs) > 1
            assert job.expected_spec() == specs[0].recorded(job.point.reading, batch=batch)


def test_backends_filter_and_availability(smoke):
    plans = sweeps.plan(smoke, ["analytic"])
    assert all(not f.sims for f in plans.values())
    assert all(f.analytic for f in plans.values())
    ok, skipped = sweeps.available_backends(["analytic", "sensor"])
    assert set(ok) | {line.split()[2] for line in skipped} == {"analytic", "sensor"}
    assert all(line.count("\n") == 0 for line in skipped)


def test_per_figure_backends(smoke):
    cfg = load_config(ROOT / "config" / "smoke.yaml", ["figures.fig6.backends=[analytic]"])
    plans = sweeps.plan(cfg, ALL)
    assert not plans["fig6"].sims
    assert plans["fig6"].analytic
    assert plans["fig4"].sims


def test_plan_round_trips_through_params(smoke):
    for fig in sweeps.plan(smoke, ALL).values():
        assert sweeps.FigurePlan.from_dict(fig.as_dict()) == fig


def test_layout_and_report_path(capsys):
    lay = Layout("results/x")
    assert lay.table("fig4") == "results/x/tables/fig4.csv"
    assert lay.figure("fig5", "pdf") == "results/x/figures/fig5.pdf"
    assert lay.log("runs", "event", "k") == "results/x/logs/runs/event/k.log"
    assert FIGURES == ("fig4", "fig5", "fig6", "fig7", "fig8")
    assert _main(["report", str(ROOT / "config" / "smoke.yaml")]) == 0
    assert capsys.readouterr().out.strip() == "results/smoke/report.html"
    assert _main(["report", "/nonexistent.yaml"]) == 2
    assert "--config" in capsys.readouterr().err


def test_run_configs_hold_only_what_changes_a_run(smoke):
    event = sweeps.run_config(smoke, "event")
    sensor = sweeps.run_config(smoke, "sensor")
    assert "figures" not in event
    assert "comparison" not in event
    assert "sensor" not in event
    assert "event" not in sensor
    assert sweeps.run_config(smoke, "analytic")["event"] == smoke["event"]
    changed = load_config(ROOT / "config" / "smoke.yaml", ["figures.fig4.runs=5"])
    assert sweeps.run_config(changed, "event") == event


def test_without_pymunk_the_sensor_backend_is_skipped_in_one_line(monkeypatch):
    real = backends.importlib.util.find_spec
    monkeypatch.setattr(
        backends.importlib.util,
        "find_spec",
        lambda name, *a: None if name == "pymunk" else real(name, *a),
    )
    ok, skipped = sweeps.available_backends(["analytic", "event", "sensor"])
    assert ok == ["analytic", "event"]
    assert skipped == [
        "swarmmap: backend sensor skipped: pymunk is not installed (pip install 'swarmmap[sensor]')"
    ]


def test_analytic_command_lines_parse_back_to_the_point(paper, smoke):
    parser = build_parser()
    for cfg in (paper, smoke):
        for fig in sweeps.plan(cfg, ALL).values():
            for a in fig.analytic:
                args = parser.parse_args(a.cli_args())
                assert (args.comm, args.arena, args.robots) == (a.comm, a.arena, a.n_robots)
                assert (args.variant, args.period, args.duration) == (
                    a.model_variant,
                    a.period_s,
                    a.duration_s,
                )
                assert args.series == a.series
                assert args.seed == (a.seed if a.series else 0)
                assert (args.reading, tuple(args.overrides)) == (a.reading, a.overrides)
                assert args.json


def test_the_study_and_figure_key_patterns_split_the_event_jobs(paper, smoke):
    """key_pattern(VARIANTS) takes the studies' event jobs (rule simulate_study) and, with
    ``others``, every other (rule simulate_event): each key matches exactly one."""
    study = re.compile(sweeps.key_pattern(VARIANTS))
    figure = re.compile(sweeps.key_pattern(VARIANTS, others=True))
    for cfg in (paper, smoke):
        points = [p for pts in compute_points(cfg).values() for p in pts]
        assert points
        assert {p.variant for p in points} <= set(VARIANTS)
        jobs = sweeps.run_jobs(sweeps.plan(cfg, ALL), [], points)["event"]
        studies = {j.key for p in points for j in sweeps.jobs_of(p, [])}
        for key in jobs:
            assert bool(study.fullmatch(key)) == (key in studies), key
            assert bool(figure.fullmatch(key)) == (key not in studies), key
    assert study.fullmatch("optimum/global-square/n004-static-untillearned-r10")
    assert not figure.fullmatch("boundaries/local-big/n015-P6000-d60000-r3")
    assert figure.fullmatch("default/local-big/n015-P6000-d60000-r3")
