"""The model hierarchy's ablations: the event backend fed the sensor's measured primitives, with
one mechanism switched off, against the sensor backend (docs/hierarchy.md).

Usage::

    .venv/bin/python benchmarks/hierarchy.py --arena small [--robots 1 3 5 10] [--measure 1 5]
        [--sensor-set KEY=VALUE ...] [--event-set KEY=VALUE ...] [--drop NAME ...]
        [--runs 16] [--event-runs 48] [--cal-runs 3] [--cal-seconds 600]

It does what the pipeline's calibration does for one arena (in the communication mode of its
figure: small and big local, square global): static sensor runs of ``--cal-seconds`` at the
team sizes ``--measure``, :func:`swarmmap.studies.calibration.write_rates`, the event overlay of
:func:`~swarmmap.studies.calibration.calibrated_config`; then, at every team size of
``--robots``, ``--runs`` sensor runs and ``--event-runs`` event runs until learned (the figures'
static protocol, capped at ``run.cap_s``), and prints both mean learning times, their standard
errors and the relative error, in sample (a measured team size) or held out.

- ``--sensor-set``: config overrides for every level (the event and analytic configs start from
  it too), e.g. an ablation of the lower level, ``sensor.exploration.enabled=false``, or a
  reading, ``reading=literal``;
- ``--event-set``: overrides of the event backend on top of the calibrated overlay;
- ``--drop``: leave a calibrated key out of the event overlay (``see_given_crossing``,
  ``wrong_zone``, ``spot_miss``,
  ``jamming_window_s``, ``crossings_per_step``, ``ring_weights``): what that primitive buys;
- ``--primitives-only``: print the measured primitives (rates.yaml's ``primitives``, crossings
  per step, jamming window) beside the event backend's default values, and stop;
- ``--whole-steps``: also the sensor's learning times counted in whole model steps (each
  rounded up to the end of the step it falls in, as the event backend and the model count
  theirs), and the event backend against them;
- ``--known-after K ...``: also the mean number of objects the database knows at the end of
  model step K in each backend (the first steps show the robots' start visits,
  ``event.start_visit``);
- ``--ideal``: the event runs in the ideal mode (perfect learning, no false forgetting: the
  analytic model's assumptions), for the analytic-vs-event gap.

The last column is the analytic model (``--variant``, default consistent) with the same
calibrated rates (``config.analytic`` of rates.yaml; ``--variant simulated`` reads the event
backend's overlay, as the pipeline's ``simulated_calibrated`` does), against the event backend.
"""

from __future__ import annotations

import argparse
import tempfile

import numpy as np

from swarmmap.analytic import model_result
from swarmmap.config import apply_overrides, load_config, validate
from swarmmap.pipeline.tables import whole_steps
from swarmmap.run.experiment import RunSpec, derive_seed, run_batch, summarise
from swarmmap.studies import calibration

COMM = calibration.FIGURE_COMM


def _times(specs, cfg, jobs):
    out = run_batch(specs, cfg, jobs=jobs)
    t = np.array([r["learning_time_s"] for r in out], dtype=float)
    censored = sum(bool(r.get("capped")) for r in out)
    return t, censored, out


def _known_at(runs, t_s: float) -> np.ndarray:
    """Per run, the objects the database knows at ``t_s`` (its correct count's last change
    at or before it)."""
    out = []
    for r in runs:
        times, correct = r["series"]["time_s"], r["series"]["correct"]
        out.append(correct[np.searchsorted(times, t_s + 1e-9, side="right") - 1])
    return np.asarray(out, dtype=float)


def _mean_se(x: np.ndarray) -> str:
    return f"{x.mean():.2f} +- {x.std(ddof=1) / np.sqrt(x.size):.2f}"


def _print_primitives(a, entry) -> None:
    print(
        f"# {a.arena}; measured at {a.measure} robots, {a.cal_runs} x {a.cal_seconds:g} s; "
        f"sensor {a.sensor_set or 'default'}"
    )
    print("| primitive | measured [95 % interval] | event backend's default |")
    print("|---|---|---|")
    named = sorted(entry["primitives"].items())
    named.append(("crossings_per_step", {**entry["crossings_per_step"], "geometric": 1.0}))
    for name in ("jamming_window_s", "revisit_cv"):
        if entry.get(name):
            named.append((name, entry[name]))
    for name, d in (entry.get("sweep") or {}).items():
        if isinstance(d, dict):
            named.append((f"sweep_{name}", d))
    for name, d in named:
        lo, hi, geo = (
            "-" if d[k] is None else f"{d[k]:.4g}" for k in ("ci_low", "ci_high", "geometric")
        )
        print(f"| {name} | {d['value']:.4g} [{lo}, {hi}] | {geo} |")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--arena", default="small", choices=sorted(COMM))
    ap.add_argument("--robots", type=int, nargs="+", default=[1, 3, 5, 10])
    ap.add_argument("--measure", type=int, nargs="+", default=[1, 5])
    ap.add_argument("--sensor-set", nargs="*", default=[])
    ap.add_argument("--event-set", nargs="*", default=[])
    ap.add_argument("--drop", nargs="*", default=[])
    ap.add_argument("--runs", type=int, default=16)
    ap.add_argument("--event-runs", type=int, default=48)
    ap.add_argument("--cal-runs", type=int, default=3)
    ap.add_argument("--cal-seconds", type=float, default=600.0)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--jobs", type=int, default=1)
    ap.add_argument("--ideal", action="store_true")
    ap.add_argument("--whole-steps", action="store_true")
    ap.add_argument("--primitives-only", action="store_true")
    ap.add_argument("--variant", default="consistent")
    ap.add_argument("--known-after", type=int, nargs="*", default=[])
    a = ap.parse_args()
    comm = COMM[a.arena]
    base = load_config(overrides=a.sensor_set)
    specs = [
        RunSpec(
            "sensor",
            comm,
            a.arena,
            n,
            duration_s=a.cal_seconds,
            seed=derive_seed(a.seed, f"cal/{n}"),
            replica=i,
        )
        for n in a.measure
        for i in range(a.cal_runs)
    ]
    results = [
        summarise(s, [r]) for s, r in zip(specs, run_batch(specs, base, jobs=a.jobs), strict=True)
    ]
    with tempfile.TemporaryDirectory() as tmp:
        doc = calibration.write_rates(results, base, f"{tmp}/rates.yaml")
    entry = doc["arenas"][a.arena]
    if a.primitives_only:
        _print_primitives(a, entry)
        return
    overlay = calibration.calibrated_config(base, doc, a.arena, "event")
    for key in a.drop:
        overlay["event"].pop(key, None)
    if a.ideal:  # ideal sightings do not depend on the zone: the measured P_s, unscaled
        overlay["model"]["rates"]["p_s"] = entry["config"]["analytic"]["model"]["rates"]["p_s"]
    cfg = validate(apply_overrides(overlay, a.event_set))
    ev_keys = {
        k: cfg["event"][k]
        for k in (
            "crossings_per_step",
            "see_given_crossing",
            "jamming_window_s",
            "exploration",
            "walk_back",
            "walk_follow",
            "wrong_zone",
            "spot_miss",
        )
    }
    print(
        f"# {a.arena} ({comm}); measured at {a.measure} robots, {a.cal_runs} x "
        f"{a.cal_seconds:g} s; sensor {a.sensor_set or 'default'}; event mode "
        f"{entry['event_mode']}, {ev_keys}, drop {a.drop or 'nothing'}, set "
        f"{a.event_set or 'nothing'}"
    )
    print(f"# event overlay: {entry['event_note']}")
    ana_cfg = validate(calibration.calibrated_config(base, doc, a.arena, "analytic"))
    whole = " sensor in whole steps [s] | event vs it |" if a.whole_steps else ""
    known = "".join(f" known after step {k}: sensor | event |" for k in a.known_after)
    print(
        "| robots | split | sensor mean +- SE [s] | event mean +- SE [s] | event vs sensor "
        f"| analytic [s] | analytic vs event |{whole}{known}"
    )
    print("|---|---|---|---|---|---|---|" + "---|---|" * (a.whole_steps + len(a.known_after)))
    step = entry["step_s"]
    for n in a.robots:
        s, s_cap, s_runs = _times(
            [
                RunSpec("sensor", comm, a.arena, n, seed=a.seed + 100, replica=i)
                for i in range(a.runs)
            ],
            base,
            a.jobs,
        )
        e, e_cap, e_runs = _times(
            [
                RunSpec("event", comm, a.arena, n, seed=a.seed + 200, replica=i, ideal=a.ideal)
                for i in range(a.event_runs)
            ],
            cfg,
            a.jobs,
        )
        split = "in sample" if n in a.measure else "held out"
        note = f" (censored: sensor {s_cap}, event {e_cap})" if s_cap or e_cap else ""
        # the simulated variant reads the event backend's overlay, as the pipeline feeds it
        m_cfg = cfg if a.variant == "simulated" else ana_cfg
        m = model_result(m_cfg, comm, a.arena, n, variant=a.variant)["mean_time_s"]
        row = (
            f"| {n} | {split} | {s.mean():.1f} +- {s.std(ddof=1) / np.sqrt(s.size):.1f} | "
            f"{e.mean():.1f} +- {e.std(ddof=1) / np.sqrt(e.size):.1f} | "
            f"{e.mean() / s.mean() - 1:+.0%}{note} | {m:.1f} | {m / e.mean() - 1:+.0%} |"
        )
        if a.whole_steps:
            w = np.array([whole_steps(t, step) if np.isfinite(t) else np.nan for t in s])
            row += (
                f" {w.mean():.1f} +- {w.std(ddof=1) / np.sqrt(w.size):.1f} | "
                f"{e.mean() / w.mean() - 1:+.0%} |"
            )
        for k in a.known_after:  # the event backend counts a step's sightings at its end
            row += f" {_mean_se(_known_at(s_runs, k * step))} |"
            row += f" {_mean_se(_known_at(e_runs, k * step))} |"
        print(row, flush=True)


if __name__ == "__main__":
    main()
