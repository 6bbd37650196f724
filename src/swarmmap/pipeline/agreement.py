"""How well each level of the model hierarchy predicts the next (the agreement stage).

The paper's thesis is that a probabilistic model whose primitive probabilities are measured in
simulation predicts the system. swarmmap has three levels: the analytic model (equations,
:mod:`swarmmap.analytic`), the event backend (the model's assumptions simulated, with its own
primitives: :mod:`swarmmap.events`) and the sensor backend (Khepera-like robots,
:mod:`swarmmap.sensor`), and a calibration that measures the primitives in the sensor backend
and feeds them to the two others (:mod:`swarmmap.studies.calibration`). This module compares,
at every figure point where both have a mean, a *predicted* series against a *reference*:

========================  ===========================================  ===========  =====
pair                      predicted                                    reference    goal
========================  ===========================================  ===========  =====
``event_vs_sensor``       event backend, calibrated                    sensor       10 %
``analytic_vs_event``     analytic model, calibrated (:data:`ANALYTIC`) event, cal.  20 %
``analytic_vs_sensor``    analytic model, calibrated                   sensor       25 %
========================  ===========================================  ===========  =====

on the learning times of figures 4 and 6 and the mean correct and incorrect counts of figures
5 and 7. The goal is on the median |relative error| of a figure; for ``event_vs_sensor`` every
point should also be within :data:`POINT_TOLERANCE` (25 %) or two combined standard errors.

*In sample* and *held out*: the calibration measures the primitives at a few team sizes per
arena (``beyond.calibration.<arena>_robots``) and pools them. A figure point whose team size
was measured is in sample; every other one is held out: the rates were never measured there.
A calibration that only works in sample is not a model.

*One clock.* The event backend and the model know a learning time only to the model step it
falls in, and count it at the step's end (section 3.1); the sensor backend knows it to its
control cycle. Counted alike, the sensor's would be half a step later on average, 1.74 s in the
square arena, where the learning times are a few steps. The sensor's reference is therefore
its learning times counted in whole steps (``learning_time_steps_s`` of the figure tables,
:func:`swarmmap.pipeline.tables.whole_steps`); figures and the comparison keep its own.
"""

from __future__ import annotations

import html
import math
from collections import defaultdict
from collections.abc import Iterable, Mapping, Sequence
from typing import Any

import numpy as np

from swarmmap.pipeline.tables import STEPS_METRIC

__all__ = [
    "AGREEMENT_COLUMNS",
    "ANALYTIC",
    "GOALS",
    "METRICS",
    "PAIRS",
    "POINT_TOLERANCE",
    "SUMMARY_COLUMNS",
    "agreement_cards",
    "agreement_html",
    "agreement_markdown",
    "agreement_points",
    "agreement_summary",
    "write_agreement",
]

ANALYTIC = ("simulated_calibrated", "consistent_calibrated")
"""The analytic variants fed the measured rates, in order of preference: the model of the
simulated process (variant ``simulated``, docs/model.md, with the event backend's calibrated
overlay), else the consistent model with the calibrated rates."""
PAIRS: dict[str, tuple[tuple[str, tuple[str, ...]], tuple[str, str]]] = {
    "event_vs_sensor": (("event", ("calibrated",)), ("sensor", "default")),
    "analytic_vs_event": (("analytic", ANALYTIC), ("event", "calibrated")),
    "analytic_vs_sensor": (("analytic", ANALYTIC), ("sensor", "default")),
}
"""pair -> ((predicted backend, its variants by preference), (reference backend, variant))."""
GOALS = {"event_vs_sensor": 0.10, "analytic_vs_event": 0.20, "analytic_vs_sensor": 0.25}
"""Largest median |relative error| of a figure that meets the goal, per pair."""
POINT_TOLERANCE = 0.25
"""event_vs_sensor: every point within this relative error, or within two combined SE."""
METRICS = {
    "fig4": ("learning_time_s",),
    "fig5": ("mean_correct", "mean_incorrect"),
    "fig6": ("learning_time_s",),
    "fig7": ("mean_correct", "mean_incorrect"),
}
SPLITS = ("in_sample", "held_out")
AGREEMENT_COLUMNS = (
    "figure",
    "panel",
    "arena",
    "comm",
    "n_robots",
    "period_s",
    "metric",
    "pair",
    "split",
    "predicted_backend",
    "predicted_variant",
    "reference_backend",
    "reference_variant",
    "predicted",
    "reference",
    "rel_error",
    "combined_se",
    "within_tolerance",
)
SUMMARY_COLUMNS = (
    "figure",
    "pair",
    "split",
    "predicted_variant",
    "points",
    "median_abs_rel_error",
    "max_abs_rel_error",
    "median_rel_error",
    "points_within_tolerance",
    "goal",
    "meets_goal",
)


def _finite(x: Any) -> float | None:
    if x is None:
        return None
    x = float(x)
    return x if math.isfinite(x) else None


def _se(row: Mapping[str, Any]) -> float:
    """Standard error of a row's mean (0 for a model's exact mean)."""
    std, n = _finite(row.get("std")), row.get("n_runs")
    if std is None or not n:
        return 0.0
    return std / math.sqrt(float(n))


def agreement_points(
    rows: Iterable[Mapping[str, Any]], in_sample: Mapping[str, Iterable[int]]
) -> list[dict[str, Any]]:
    """Every (figure point, metric, pair) where both series have a mean (module docstring).

    ``rows``: the figures' table rows (:mod:`swarmmap.pipeline.tables`); ``in_sample``: per
    arena, the team sizes the calibration measured. A point with a censored run on either side
    is left out (a mean over the runs that learned is biased low). rel_error =
    (predicted - reference) / reference, None where the reference is 0.
    """
    measured = {a: {int(n) for n in ns} for a, ns in in_sample.items()}
    index: dict[tuple, Mapping[str, Any]] = {}
    # the sensor's learning times in whole steps replace its own (module docstring)
    for r in sorted(rows, key=lambda r: r["metric"] == STEPS_METRIC):
        metric = "learning_time_s" if r["metric"] == STEPS_METRIC else r["metric"]
        if metric not in METRICS.get(r["figure"], ()) or r.get("time_s") is not None:
            continue
        key = (r["figure"], r["panel"], r["n_robots"], r.get("period_s"), metric)
        index[(*key, r["backend"], r["variant"])] = r
    points = sorted({k[:5] for k in index}, key=lambda k: (k[0], k[1], k[4], k[3] or 0, k[2]))
    out = []
    for key in points:
        for pair, ((backend, variants), ref) in PAIRS.items():
            found = [v for v in variants if (*key, backend, v) in index]
            pred = (backend, found[0] if found else variants[0])
            p, q = index.get((*key, *pred)), index.get((*key, *ref))
            if p is None or q is None or p.get("n_censored") or q.get("n_censored"):
                continue
            a, b = _finite(p["mean"]), _finite(q["mean"])
            if a is None or b is None:
                continue
            se = math.hypot(_se(p), _se(q))
            rel = (a - b) / b if b else None
            out.append(
                {
                    "figure": key[0],
                    "panel": key[1],
                    "arena": q["arena"],
                    "comm": q["comm"],
                    "n_robots": key[2],
                    "period_s": key[3],
                    "metric": key[4],
                    "pair": pair,
                    "split": "in_sample"
                    if int(key[2]) in measured.get(q["arena"], set())
                    else "held_out",
                    "predicted_backend": pred[0],
                    "predicted_variant": pred[1],
                    "reference_backend": ref[0],
                    "reference_variant": ref[1],
                    "predicted": a,
                    "reference": b,
                    "rel_error": rel,
                    "combined_se": se,
                    "within_tolerance": abs(a - b) <= max(POINT_TOLERANCE * abs(b), 2 * se),
                }
            )
    return out


def agreement_summary(points: Sequence[Mapping[str, Any]]) -> list[dict[str, Any]]:
    """Per figure, pair and split (and both splits together, ``all``): the points, the median
    and largest |rel_error|, the points within tolerance, and whether the goal is met."""
    groups: dict[tuple[str, str, str], list[Mapping[str, Any]]] = defaultdict(list)
    for p in points:
        groups[(p["figure"], p["pair"], p["split"])].append(p)
        groups[(p["figure"], p["pair"], "all")].append(p)
    order = {pair: i for i, pair in enumerate(PAIRS)}
    split_order = {s: i for i, s in enumerate((*SPLITS, "all"))}
    out = []
    for (figure, pair, split), ps in sorted(
        groups.items(), key=lambda kv: (kv[0][0], order[kv[0][1]], split_order[kv[0][2]])
    ):
        rel = np.array([p["rel_error"] for p in ps if p["rel_error"] is not None], dtype=float)
        med = float(np.median(np.abs(rel))) if rel.size else None
        out.append(
            {
                "figure": figure,
                "pair": pair,
                "split": split,
                "predicted_variant": ",".join(sorted({p["predicted_variant"] for p in ps})),
                "points": len(ps),
                "median_abs_rel_error": med,
                "max_abs_rel_error": float(np.max(np.abs(rel))) if rel.size else None,
                "median_rel_error": float(np.median(rel)) if rel.size else None,
                "points_within_tolerance": sum(bool(p["within_tolerance"]) for p in ps),
                "goal": GOALS[pair],
                "meets_goal": None if med is None else med <= GOALS[pair],
            }
        )
    return out


def _pct(x: Any, spec: str = ".0%") -> str:
    x = _finite(x)
    return "–" if x is None else format(x, spec)


def _table_rows(summary: Sequence[Mapping[str, Any]]) -> list[tuple[Any, ...]]:
    """The hierarchy table's cells, one row per figure and pair (in :data:`PAIRS` order):
    figure, pair, goal, in sample, held out, all, points within tolerance, meets goal."""
    by = {(s["figure"], s["pair"], s["split"]): s for s in summary}
    keys = sorted(
        {(s["figure"], s["pair"]) for s in summary}, key=lambda k: (k[0], list(PAIRS).index(k[1]))
    )
    rows = []
    for figure, pair in keys:
        cells = []
        for split in SPLITS:
            s = by.get((figure, pair, split))
            cells.append("–" if s is None else f"{_pct(s['median_abs_rel_error'])} ({s['points']})")
        a = by[(figure, pair, "all")]
        verdict = {True: "yes", False: "no", None: "–"}[a["meets_goal"]]
        rows.append(
            (
                figure,
                pair,
                _pct(GOALS[pair]),
                cells[0],
                cells[1],
                _pct(a["median_abs_rel_error"]),
                f"{a['points_within_tolerance']}/{a['points']}",
                verdict,
            )
        )
    return rows


def agreement_markdown(summary: Sequence[Mapping[str, Any]], reading: str | None = None) -> str:
    """The comparison's section on the model hierarchy: one row per figure and pair, the
    in-sample and held-out median |relative error| side by side."""
    lines = [
        "## The model hierarchy: how well each level predicts the next",
        "",
        "Median |relative error| of the predicted level's means against the reference's, over "
        "the figure points both have (learning times of figures 4 and 6; mean correct and "
        "incorrect counts of figures 5 and 7). In sample: team sizes at which the calibration "
        "measured the primitives; held out: the others. Goal: event vs sensor <= 10 % (and "
        "every point within 25 % or 2 combined SE), analytic vs event <= 20 %, analytic vs "
        "sensor <= 25 %. Points: `tables/hierarchy.csv`; docs/hierarchy.md explains each gap."
        + (f" Reading in force: `{reading}`." if reading else ""),
        "",
        "| figure | pair | goal | in sample (points) | held out (points) | all | within tol. "
        "| meets goal |",
        "|---|---|---|---|---|---|---|---|",
    ]
    rows = _table_rows(summary)
    lines += ["| " + " | ".join(row) + " |" for row in rows]
    if not rows:
        lines.append("| – | – | – | – | – | – | – | – |")
    lines.append("")
    return "\n".join(lines)


def agreement_cards(summary: Sequence[Mapping[str, Any]]) -> list[dict[str, Any]]:
    """Scorecard rows (:data:`swarmmap.pipeline.compare.SCORECARD_COLUMNS`): per figure and
    pair, PASS when the median |relative error| over all points meets the goal."""
    out = []
    for s in summary:
        if s["split"] != "all":
            continue
        backend, variants = PAIRS[s["pair"]][0]
        parts = [
            f"{split}: {_pct(x['median_abs_rel_error'])} over {x['points']} points"
            for split in SPLITS
            if (
                x := next(
                    (
                        t
                        for t in summary
                        if (t["figure"], t["pair"], t["split"]) == (s["figure"], s["pair"], split)
                    ),
                    None,
                )
            )
            is not None
        ]
        verdict = {True: "PASS", False: "FAIL", None: "N/A"}[s["meets_goal"]]
        out.append(
            {
                "claim": f"H:{s['pair']}",
                "section": "hierarchy",
                "figure": s["figure"],
                "panel": "all",
                "backend": backend,
                "variant": s.get("predicted_variant") or variants[0],
                "value": s["median_abs_rel_error"],
                "se": None,
                "verdict": verdict,
                "evidence": f"median |rel. error| {_pct(s['median_abs_rel_error'])} (goal <= "
                f"{_pct(s['goal'])}; " + "; ".join(parts) + f"; {s['points_within_tolerance']}/"
                f"{s['points']} within 25 % or 2 SE)",
            }
        )
    return out


def agreement_html(summary: Sequence[Mapping[str, Any]], reading: str | None = None) -> str:
    """The HTML report's section: :func:`agreement_markdown`'s table as HTML."""
    out = [
        "<h3>The model hierarchy: how well each level predicts the next</h3>",
        "<p>Median |relative error| of the predicted level's means against the reference's "
        "(learning times of figures 4 and 6; mean correct and incorrect counts of figures 5 and "
        "7). In sample: team sizes at which the calibration measured the primitives; held out: "
        "the others. Goals: event vs sensor &le; 10 % (every point within 25 % or 2 combined "
        "SE), analytic vs event &le; 20 %, analytic vs sensor &le; 25 %."
        + (f" Reading in force: <code>{html.escape(reading)}</code>." if reading else "")
        + "</p>",
        "<table><tr><th>figure</th><th>pair</th><th>goal</th><th>in sample (points)</th>"
        "<th>held out (points)</th><th>all</th><th>within tolerance</th><th>meets goal</th></tr>",
    ]
    rows = _table_rows(summary)
    out += ["<tr>" + "".join(f"<td>{cell}</td>" for cell in row) + "</tr>" for row in rows]
    if not rows:
        out.append('<tr><td colspan="8">no figure point with both means</td></tr>')
    out.append("</table>")
    return "\n".join(out) + "\n"


def write_agreement(
    table_paths: Sequence[str],
    in_sample: Mapping[str, Iterable[int]],
    points_path: str,
    summary_path: str,
    html_path: str,
    figure_paths: Sequence[str] = (),
    reading: str | None = None,
) -> None:
    """Read the figures' tables (and the calibrated ones of figures 5 and 7), write the points
    (``tables/hierarchy.csv``), their summary, the report's section and the figure."""
    from swarmmap.pipeline.tables import read_table, write_table
    from swarmmap.run.io import write_atomic

    rows = [r for p in table_paths for r in read_table(p)]
    points = agreement_points(rows, in_sample)
    summary = agreement_summary(points)
    write_table(points_path, AGREEMENT_COLUMNS, points)
    write_table(summary_path, SUMMARY_COLUMNS, summary)
    write_atomic(html_path, agreement_html(summary, reading))
    if figure_paths:
        from swarmmap.figures import save
        from swarmmap.figures.hierarchy import hierarchy

        save(hierarchy(points), *figure_paths)
