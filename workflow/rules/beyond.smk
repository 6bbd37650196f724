# Beyond the paper (issue 6, docs/beyond.md): the sensor backend's measured rates fed back to
# the other backends (calibrated variant of figures 4 and 6), where learning succeeds, the best
# team size under global communication, and the learning time's elasticities.
from swarmmap import calibration as beyond_cal

BEYOND_ROOT = LAYOUT.root
CALIBRATE = "sensor" in BACKENDS and any(b in BACKENDS for b in ("analytic", "event"))
if not CALIBRATE:
    print(
        "swarmmap: calibration skipped: it needs the sensor backend (pymunk installed, "
        "'sensor' in backends) and the analytic or event backend",
        file=sys.stderr,
    )
CAL_POINTS = (
    {p.key: p for p in beyond_cal.measurement_points(config)} if CALIBRATE else {}
)
CAL_PLANS = (
    {f: beyond_cal.calibrated_plan(PLANS[f]) for f in beyond_cal.CALIBRATED_FIGURES}
    if CALIBRATE
    else {}
)


def beyond_config(*parts):
    """The config sections an analysis reads: the world, the runs, and its own beyond parts
    (so that editing one part, or the figures, reruns nothing else)."""
    keep = ("profile", "seed", "model", "arenas", "run", "event")
    out = {k: config[k] for k in keep}
    out["beyond"] = {p: config["beyond"][p] for p in parts}
    return out


def cal_path(*parts):
    return "/".join([BEYOND_ROOT, "calibration", *parts])


def get_calibration_runs(wildcards=None):
    return [cal_path("runs", "sensor", f"{k}.json") for k in CAL_POINTS]


def get_calibrated_event_runs(wildcards):
    """The calibrated event results of a figure, in calibrated_plan order (in its folder)."""
    folder = cal_path("runs", "event", wildcards.figure)
    return [f"{folder}/{s.key}.json" for s in CAL_PLANS[wildcards.figure].sims]


def get_beyond_table_inputs(figure):
    """The calibrated rows a figure's table appends (figures 4 and 6), as table inputs."""
    if figure not in CAL_PLANS:
        return {}
    return {
        "extra_tables": [cal_path("tables", f"{figure}.csv")],
        "extra_runs": [cal_path("tables", f"{figure}_runs.csv")],
    }


def get_beyond_outputs():
    out = [
        LAYOUT.figure(f, ext)
        for f in ("boundaries", "optimal_team")
        for ext in ("png", "pdf")
    ]
    out += [f"{BEYOND_ROOT}/tables/sensitivity.csv"]
    if CALIBRATE:
        out += [
            cal_path("rates.yaml"),
            cal_path("rates.csv"),
            cal_path("summary.csv"),
            cal_path("summary.html"),
        ]
    return out


wildcard_constraints:
    mkey="|".join(k.replace(".", r"\.") for k in CAL_POINTS) or "NONE",


rule calibration_measure:
    input:
        config=LAYOUT.run_config("sensor"),
    output:
        cal_path("runs", "sensor", "{mkey}.json"),
    log:
        LAYOUT.log("calibration", "sensor", "{mkey}"),
    conda:
        "../envs/swarmmap.yaml"
    params:
        args=lambda wildcards: CAL_POINTS[wildcards.mkey].cli_args(),
    shell:
        "swarmmap {params.args:q} --config {input.config:q} --out {output:q} > {log:q} 2>&1"


rule calibration_rates:
    input:
        runs=get_calibration_runs(),
    output:
        rates=cal_path("rates.yaml"),
        csv=report(
            cal_path("rates.csv"),
            caption="../report/calibration_rates.rst",
            category="Beyond the paper",
            labels={"table": "measured rates vs the paper's"},
        ),
    log:
        LAYOUT.log("calibration", "rates"),
    conda:
        "../envs/swarmmap.yaml"
    params:
        points=[vars(p) for p in CAL_POINTS.values()],
        config=beyond_config("calibration"),
    script:
        "../scripts/beyond.py"


rule calibration_figure:
    input:
        rates=cal_path("rates.yaml"),
    output:
        table=cal_path("tables", "{figure}.csv"),
        runs=cal_path("tables", "{figure}_runs.csv"),
        results=directory(cal_path("runs", "event", "{figure}")),
    log:
        LAYOUT.log("calibration", "{figure}"),
    conda:
        "../envs/swarmmap.yaml"
    threads: 2
    params:
        plan=lambda wildcards: PLANS[wildcards.figure].as_dict(),
        run_files=get_calibrated_event_runs,
        config=beyond_config("calibration"),
        burn_in_periods=config["comparison"]["burn_in_periods"],
    script:
        "../scripts/beyond.py"


rule calibration_summary:
    input:
        tables=[LAYOUT.table(f) for f in beyond_cal.CALIBRATED_FIGURES],
        rates=cal_path("rates.yaml"),
    output:
        csv=cal_path("summary.csv"),
        html=report(
            cal_path("summary.html"),
            caption="../report/calibration.rst",
            category="Beyond the paper",
            labels={"section": "calibration"},
        ),
    log:
        LAYOUT.log("calibration", "summary"),
    conda:
        "../envs/swarmmap.yaml"
    script:
        "../scripts/beyond.py"


rule boundaries_table:
    output:
        surface=f"{BEYOND_ROOT}/tables/boundaries.csv",
        edges=f"{BEYOND_ROOT}/tables/boundaries_edges.csv",
    log:
        LAYOUT.log("beyond", "boundaries_table"),
    conda:
        "../envs/swarmmap.yaml"
    threads: 2
    params:
        config=beyond_config("boundaries"),
    script:
        "../scripts/beyond.py"


rule boundaries:
    input:
        f"{BEYOND_ROOT}/tables/boundaries.csv",
    output:
        png=report(
            LAYOUT.figure("boundaries", "png"),
            caption="../report/boundaries.rst",
            category="Beyond the paper",
            labels={"figure": "boundaries of successful learning"},
        ),
        pdf=LAYOUT.figure("boundaries", "pdf"),
    log:
        LAYOUT.log("figures", "boundaries"),
    conda:
        "../envs/swarmmap.yaml"
    params:
        min_correct=config["beyond"]["boundaries"]["min_correct"],
        max_wrong=config["beyond"]["boundaries"]["max_wrong"],
    script:
        "../scripts/beyond.py"


rule optimal_team_table:
    output:
        curves=f"{BEYOND_ROOT}/tables/optimal_team.csv",
        tests=f"{BEYOND_ROOT}/tables/optimal_team_tests.csv",
    log:
        LAYOUT.log("beyond", "optimal_team_table"),
    conda:
        "../envs/swarmmap.yaml"
    threads: 2
    params:
        config=beyond_config("optimum"),
    script:
        "../scripts/beyond.py"


rule optimal_team:
    input:
        curves=f"{BEYOND_ROOT}/tables/optimal_team.csv",
        tests=f"{BEYOND_ROOT}/tables/optimal_team_tests.csv",
    output:
        png=report(
            LAYOUT.figure("optimal_team", "png"),
            caption="../report/optimal_team.rst",
            category="Beyond the paper",
            labels={"figure": "best team size, global communication"},
        ),
        pdf=LAYOUT.figure("optimal_team", "pdf"),
    log:
        LAYOUT.log("figures", "optimal_team"),
    conda:
        "../envs/swarmmap.yaml"
    script:
        "../scripts/beyond.py"


rule sensitivity:
    output:
        report(
            f"{BEYOND_ROOT}/tables/sensitivity.csv",
            caption="../report/sensitivity.rst",
            category="Beyond the paper",
            labels={"table": "elasticities of the learning time"},
        ),
    log:
        LAYOUT.log("beyond", "sensitivity"),
    conda:
        "../envs/swarmmap.yaml"
    params:
        config=beyond_config("sensitivity"),
    script:
        "../scripts/beyond.py"
