# Beyond the paper (docs/beyond.md): the sensor backend's measured rates fed back to
# the other backends (calibrated variant of figures 4 and 6), where learning succeeds, the best
# team size under global communication, and the learning time's elasticities.


include: "beyond_common.smk"


wildcard_constraints:
    mkey="|".join(k.replace(".", r"\.") for k in CAL_POINTS) or "NONE",
    ckey="|".join(re.escape(k) for k in CAL_RUNS) or "NONE",


rule calibration_measure:
    input:
        config=LAYOUT.run_config("sensor"),
    output:
        cal_path("runs", "sensor", "{mkey}.json"),
    log:
        LAYOUT.log("calibration", "sensor", "{mkey}"),
    benchmark:
        LAYOUT.benchmark("calibration", "sensor", "{mkey}")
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
    benchmark:
        LAYOUT.benchmark("calibration", "rates")
    conda:
        "../envs/swarmmap.yaml"
    params:
        points=[vars(p) for p in CAL_POINTS.values()],
        config=beyond_config("calibration"),
    script:
        "../scripts/beyond.py"


# One calibrated event point (all its replicas) a job, with its arena's measured rates.
rule calibration_run:
    input:
        rates=cal_path("rates.yaml"),
    output:
        cal_path("runs", "event", "{ckey}.json"),
    log:
        LAYOUT.log("calibration", "event", "{ckey}"),
    benchmark:
        LAYOUT.benchmark("calibration", "event", "{ckey}")
    conda:
        "../envs/swarmmap.yaml"
    params:
        point=get_calibrated_point,
        config=beyond_config("calibration"),
    script:
        "../scripts/beyond.py"


rule calibration_figure:
    input:
        rates=cal_path("rates.yaml"),
        runs=get_calibrated_event_runs,
    output:
        table=cal_path("tables", "{figure}.csv"),
        runs=cal_path("tables", "{figure}_runs.csv"),
    log:
        LAYOUT.log("calibration", "{figure}"),
    benchmark:
        LAYOUT.benchmark("calibration", "{figure}")
    conda:
        "../envs/swarmmap.yaml"
    params:
        plan=lambda wildcards: PLANS[wildcards.figure].as_dict(),
        config=beyond_config("calibration"),
        burn_in_periods=config["comparison"]["burn_in_periods"],
    script:
        "../scripts/beyond.py"


rule calibration_summary:
    input:
        tables=[t for f in CAL_FIGURES for t in get_figure_tables(f)],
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
    benchmark:
        LAYOUT.benchmark("calibration", "summary")
    conda:
        "../envs/swarmmap.yaml"
    script:
        "../scripts/beyond.py"


rule hierarchy:
    input:
        tables=get_hierarchy_tables(),
        rates=cal_path("rates.yaml"),
    output:
        points=LAYOUT.table("hierarchy"),
        summary=f"{BEYOND_ROOT}/tables/hierarchy_summary.csv",
        html=report(
            f"{BEYOND_ROOT}/hierarchy.html",
            caption="../report/hierarchy.rst",
            category="Beyond the paper",
            labels={"section": "model hierarchy"},
        ),
        png=report(
            LAYOUT.figure("hierarchy", "png"),
            caption="../report/hierarchy.rst",
            category="Beyond the paper",
            labels={"figure": "model hierarchy: predicted vs simulated"},
        ),
        pdf=LAYOUT.figure("hierarchy", "pdf"),
    log:
        LAYOUT.log("beyond", "hierarchy"),
    benchmark:
        LAYOUT.benchmark("beyond", "hierarchy")
    conda:
        "../envs/swarmmap.yaml"
    params:
        reading=config.get("reading"),
    script:
        "../scripts/beyond.py"


# The studies' event runs are jobs of rule simulate_study (runs/event/boundaries/...,
# runs/event/optimum/...): their tables read them back, each checked against its spec.
rule boundaries_table:
    input:
        runs=get_study_run_files("boundaries"),
    output:
        surface=f"{BEYOND_ROOT}/tables/boundaries.csv",
        edges=f"{BEYOND_ROOT}/tables/boundaries_edges.csv",
    log:
        LAYOUT.log("beyond", "boundaries_table"),
    benchmark:
        LAYOUT.benchmark("beyond", "boundaries_table")
    conda:
        "../envs/swarmmap.yaml"
    params:
        config=beyond_config("boundaries"),
        points=get_study_points("boundaries"),
        split_replicas=SPLIT,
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
    benchmark:
        LAYOUT.benchmark("figures", "boundaries")
    conda:
        "../envs/swarmmap.yaml"
    params:
        min_correct=config["beyond"]["boundaries"]["min_correct"],
        max_wrong=config["beyond"]["boundaries"]["max_wrong"],
    script:
        "../scripts/beyond.py"


rule optimal_team_table:
    input:
        runs=get_study_run_files("optimal_team"),
    output:
        curves=f"{BEYOND_ROOT}/tables/optimal_team.csv",
        tests=f"{BEYOND_ROOT}/tables/optimal_team_tests.csv",
    log:
        LAYOUT.log("beyond", "optimal_team_table"),
    benchmark:
        LAYOUT.benchmark("beyond", "optimal_team_table")
    conda:
        "../envs/swarmmap.yaml"
    params:
        config=beyond_config("optimum"),
        points=get_study_points("optimal_team"),
        split_replicas=SPLIT,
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
    benchmark:
        LAYOUT.benchmark("figures", "optimal_team")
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
    benchmark:
        LAYOUT.benchmark("beyond", "sensitivity")
    conda:
        "../envs/swarmmap.yaml"
    params:
        config=beyond_config("sensitivity"),
    script:
        "../scripts/beyond.py"
