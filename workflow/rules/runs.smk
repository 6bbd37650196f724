# The runs: one job per simulated run point (or replica), one per figure's analytic sweep.


rule run_config:
    output:
        LAYOUT.run_config("{backend}"),
    log:
        LAYOUT.log("run_config", "{backend}"),
    localrule: True
    params:
        sections=lambda wildcards: sweeps.run_config(config, wildcards.backend),
    run:
        write_yaml(output[0], params.sections)


rule simulate_event:
    input:
        config=LAYOUT.run_config("event"),
    output:
        LAYOUT.run("event", "{key}"),
    log:
        LAYOUT.log("runs", "event", "{key}"),
    benchmark:
        LAYOUT.benchmark("runs", "event", "{key}")
    wildcard_constraints:
        key=FIGURE_KEY,
    conda:
        "../envs/swarmmap.yaml"
    params:
        args=get_run_args("event"),
    shell:
        "swarmmap {params.args:q} --config {input.config:q} --out {output:q} > {log:q} 2>&1"


# The studies' event points: the same job, in a rule of their own (common.smk, STUDY_KEY).
use rule simulate_event as simulate_study with:
    wildcard_constraints:
        key=STUDY_KEY,


rule simulate_sensor:
    input:
        config=LAYOUT.run_config("sensor"),
    output:
        LAYOUT.run("sensor", "{key}"),
    log:
        LAYOUT.log("runs", "sensor", "{key}"),
    benchmark:
        LAYOUT.benchmark("runs", "sensor", "{key}")
    conda:
        "../envs/swarmmap.yaml"
    params:
        args=get_run_args("sensor"),
    shell:
        "swarmmap {params.args:q} --config {input.config:q} --out {output:q} > {log:q} 2>&1"


rule analytic:
    input:
        config=LAYOUT.run_config("analytic"),
    output:
        LAYOUT.analytic("{figure}"),
    log:
        LAYOUT.log("analytic", "{figure}"),
    benchmark:
        LAYOUT.benchmark("analytic", "{figure}")
    conda:
        "../envs/swarmmap.yaml"
    params:
        points=get_analytic_points,
        point_dicts=get_analytic_keys,
    script:
        "../scripts/analytic_sweep.py"
