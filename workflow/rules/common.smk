# Config validation, the pipeline's plan and every input function (no rules here).
import os
import sys
from dataclasses import asdict
from pathlib import Path

import jinja2
import yaml

from swarmmap.pipeline import sweeps
from swarmmap.config import validate
from swarmmap.errors import SwarmmapError
from swarmmap.pipeline.front import front_page as make_front_page
from swarmmap.pipeline.front import overview_html as make_overview
from swarmmap.pipeline.paths import FIGURES, layout_for, put_cli_on_path
from swarmmap.pipeline.provenance import provenance as provenance_record
from swarmmap.run.backends import NAMES
from swarmmap.studies.event_plan import VARIANTS as STUDY_VARIANTS
from swarmmap.studies.event_plan import study_points
from swarmmap.run.io import write_atomic
from swarmmap.run.results import quarantine_corrupt, read_result
from swarmmap.pipeline.tables import analytic_results, figure_jobs

try:
    config.update(validate(config))
except SwarmmapError as exc:
    raise SystemExit(f"config error: {exc}")

LAYOUT = layout_for(config)
put_cli_on_path()
BACKENDS, _skipped = sweeps.available_backends(config["backends"])
for _line in _skipped:
    print(_line, file=sys.stderr)
PLANS = sweeps.plan(config, BACKENDS)
SPLIT = config["pipeline"]["split_replicas"]
# The studies beyond the paper run their event points as the figures do, one job per point
# (workflow/rules/beyond.smk reads them back); computed once per config and code, then read
# from a file (docs/pipeline.md, the plan's cost).
STUDY_POINTS = study_points(config, LAYOUT.study_points())
JOBS = sweeps.run_jobs(
    PLANS, SPLIT, [p for points in STUDY_POINTS.values() for p in points]
)


def _analytic_check(points):
    def check(path):
        if set(analytic_results(path)) != set(points):
            raise ValueError("its points are not the plan's")

    return check


def _result_checks():
    """Every result file of the plan, with the reading that must succeed on it."""
    checks = {}
    for backend, jobs in JOBS.items():
        for key, job in jobs.items():
            spec = job.expected_spec()
            checks[LAYOUT.run(backend, key)] = lambda p, spec=spec: read_result(p, spec)
    for name, figure_plan in PLANS.items():
        if figure_plan.analytic:
            checks[LAYOUT.analytic(name)] = _analytic_check(figure_plan.analytic)
    return checks


wildcard_constraints:
    figure="|".join(FIGURES),
    backend="|".join(NAMES),
    key=sweeps.KEY_PATTERN,


# The studies' event runs (runs/event/boundaries/..., runs/event/optimum/...) are jobs of a rule
# of their own, simulate_study, that a cluster profile can group; the figures' event runs, some
# minutes long, stay jobs of simulate_event (workflow/rules/runs.smk).
STUDY_KEY = sweeps.key_pattern(STUDY_VARIANTS)
FIGURE_KEY = sweeps.key_pattern(STUDY_VARIANTS, others=True)


def get_run_args(backend):
    """The `swarmmap run` arguments of a job of `backend`, looked up by its path key."""
    return lambda wildcards: JOBS[backend][wildcards.key].cli_args()


def get_run_files(figure):
    return [LAYOUT.run(j.backend, j.key) for j in figure_jobs(PLANS[figure], SPLIT)]


def get_study_run_files(study):
    """The results of a study's event points (in STUDY_POINTS order), as its table's input."""
    return [
        LAYOUT.run("event", j.key)
        for p in STUDY_POINTS[study]
        for j in sweeps.jobs_of(p, SPLIT)
    ]


def get_study_points(study):
    """A study's event points as rule params (dicts, read back by SimPoint.from_dict)."""
    return [asdict(p) for p in STUDY_POINTS[study]]


def get_analytic_points(wildcards):
    return [a.cli_args() for a in PLANS[wildcards.figure].analytic]


def get_analytic_keys(wildcards):
    return [asdict(a) for a in PLANS[wildcards.figure].analytic]


def get_table_inputs(wildcards):
    """A figure's run results (in figure_jobs order) and, if drawn, its analytic sweep."""
    inputs = {"runs": get_run_files(wildcards.figure)}
    if PLANS[wildcards.figure].analytic:
        inputs["analytic"] = LAYOUT.analytic(wildcards.figure)
    return inputs


def get_figure_inputs(figure):
    """A figure's table and, when the profile calibrates it (figures 4 and 6), the calibrated
    variant's table (workflow/rules/beyond.smk), drawn with it."""
    inputs = {"table": LAYOUT.table(figure)}
    if figure in CAL_FIGURES:
        inputs["calibrated"] = cal_path("tables", f"{figure}.csv")
    return inputs


def get_compare_inputs(wildcards):
    """Every figure's tables (each followed by its calibrated one), with the analytic backend its config (the model's CDFs), and
    with the calibration the sensor's measured rates."""
    inputs = {
        "tables": [t for f in FIGURES for t in get_figure_tables(f)],
        "runs": [t for f in FIGURES for t in get_figure_tables(f, runs=True)],
    }
    if "analytic" in BACKENDS:
        inputs["model_config"] = LAYOUT.run_config("analytic")
    if CALIBRATE:  # the sensor's measured rates (claims s41-pdb, s51-ps)
        inputs["rates"] = cal_path("rates.csv")
        # the model hierarchy's errors (workflow/rules/beyond.smk)
        inputs["hierarchy"] = f"{BEYOND_ROOT}/tables/hierarchy_summary.csv"
    return inputs


def get_figure_outputs():
    return [LAYOUT.figure(f, ext) for f in FIGURES for ext in ("png", "pdf")]


def get_compare_outputs():
    return [LAYOUT.comparison_csv(), LAYOUT.comparison_md(), LAYOUT.scorecard_csv()]


def write_yaml(path, data):
    write_atomic(path, yaml.safe_dump(data, sort_keys=True))


def _table_inputs():
    """(name, its tables, the results they are made from) of every figure and study."""
    for name, figure_plan in PLANS.items():
        inputs = get_run_files(name) + (
            [LAYOUT.analytic(name)] if figure_plan.analytic else []
        )
        yield name, [LAYOUT.table(name), LAYOUT.runs_table(name)], inputs
    for study in STUDY_POINTS:
        yield study, get_study_tables(study), get_study_run_files(study)


def get_study_tables(study):
    """The two tables of a study beyond the paper (workflow/rules/beyond.smk)."""
    second = {"boundaries": "edges", "optimal_team": "tests"}[study]
    return [LAYOUT.table(study), LAYOUT.table(f"{study}_{second}")]


def _drop_stale_tables():
    """Remove each table some of whose results are missing (moved aside, or deleted by hand):
    Snakemake rebuilds a missing input only for an output it has to make."""
    for name, tables, inputs in _table_inputs():
        missing = [p for p in inputs if not os.path.exists(p)]
        if missing and any(os.path.exists(t) for t in tables):
            for table in tables:
                if os.path.exists(table):
                    os.remove(table)
            print(
                f"swarmmap: {name}'s tables removed: {missing[0]} is missing (to be regenerated)",
                file=sys.stderr,
            )


def _dry_run():
    """Whether this snakemake runs no job (--dry-run, --lint, --summary, --unlock...): then
    touch nothing (jobs a killed run left behind may still be writing)."""
    looks = {
        "-n",
        "--dry-run",
        "--dryrun",
        "--lint",
        "--summary",
        "-S",
        "--detailed-summary",
    }
    looks |= {
        "-D",
        "--list-rules",
        "-l",
        "--dag",
        "--rulegraph",
        "--filegraph",
        "--report",
        "--unlock",
        "--cleanup-metadata",
        "--cm",
        "--list-changes",
        "--lc",
        "--touch",
        "-t",
    }
    return any(
        a in looks or (a[:1] == "-" and a[1:2] != "-" and "n" in a[1:])
        for a in sys.argv[1:]
    )


# A truncated or hand-edited result is named and moved aside before the DAG is built, and the
# tables made from it removed, so that Snakemake regenerates it instead of tabulating it
# (docs/reliability.md).
if workflow.is_main_process and not _dry_run():
    for _line in quarantine_corrupt(_result_checks(), LAYOUT.checked()).values():
        print(_line, file=sys.stderr)
    _drop_stale_tables()


# The report: the provenance and the first page (workflow/rules/report.smk).
def get_result_files():
    """Every result file of the plan: the simulated runs' (the figures', the studies' and the
    calibrated ones) and the analytic sweeps'."""
    files = [LAYOUT.run(b, key) for b, jobs in JOBS.items() for key in jobs]
    files += [cal_path("runs", "event", f"{key}.json") for key in CAL_RUNS]
    files += [LAYOUT.analytic(name) for name, plan in PLANS.items() if plan.analytic]
    return files


def get_report_outputs():
    return [LAYOUT.provenance(), LAYOUT.front_page(), LAYOUT.overview()]


def get_agreement_table():
    """The agreement stage's points, when the profile runs it (calibration on)."""
    return (
        [LAYOUT.table("hierarchy")]
        if LAYOUT.table("hierarchy") in get_beyond_outputs()
        else []
    )


def get_report_figures():
    """The figures the report holds (their PNGs), which its first page links."""
    return [
        f for f in get_figure_outputs() + get_beyond_outputs() if f.endswith(".png")
    ]


def write_front_pages(input, output):
    """The report's first page and its overview (rule front_page)."""
    agreement = input.agreement[0] if input.agreement else None
    tables = (
        input.scorecard,
        input.comparison,
        input.provenance,
        input.figures,
        agreement,
    )
    write_atomic(output.front, make_front_page(*tables))
    # the introduction's placeholders filled, as the report fills its first page's
    intro = jinja2.Template(Path(input.intro).read_text()).render(
        snakemake={"config": config}
    )
    write_atomic(output.overview, make_overview(intro, *tables))


def report_description():
    """The report's first page once the pipeline has made it, else the introduction alone."""
    made = Path(LAYOUT.front_page())
    return str(made.resolve()) if made.is_file() else "workflow/report/workflow.rst"
