# The figures: one tidy table per figure, then one rule per paper figure, named after it.


rule table:
    input:
        unpack(get_table_inputs),
    output:
        table=LAYOUT.table("{figure}"),
        runs=LAYOUT.runs_table("{figure}"),
    log:
        LAYOUT.log("tables", "{figure}"),
    benchmark:
        LAYOUT.benchmark("tables", "{figure}")
    conda:
        "../envs/swarmmap.yaml"
    params:
        plan=lambda wildcards: PLANS[wildcards.figure].as_dict(),
        split_replicas=SPLIT,
        burn_in_periods=config["comparison"]["burn_in_periods"],
    script:
        "../scripts/table.py"


rule fig4:
    input:
        LAYOUT.table("fig4"),
    output:
        png=report(
            LAYOUT.figure("fig4", "png"),
            caption="../report/fig4.rst",
            category="Figures",
            labels={"figure": "4", "section": "4.1"},
        ),
        pdf=LAYOUT.figure("fig4", "pdf"),
    log:
        LAYOUT.log("figures", "fig4"),
    benchmark:
        LAYOUT.benchmark("figures", "fig4")
    conda:
        "../envs/swarmmap.yaml"
    params:
        figure="fig4",
    script:
        "../scripts/figure.py"


rule fig5:
    input:
        LAYOUT.table("fig5"),
    output:
        png=report(
            LAYOUT.figure("fig5", "png"),
            caption="../report/fig5.rst",
            category="Figures",
            labels={"figure": "5", "section": "4.2"},
        ),
        pdf=LAYOUT.figure("fig5", "pdf"),
    log:
        LAYOUT.log("figures", "fig5"),
    benchmark:
        LAYOUT.benchmark("figures", "fig5")
    conda:
        "../envs/swarmmap.yaml"
    params:
        figure="fig5",
    script:
        "../scripts/figure.py"


rule fig6:
    input:
        LAYOUT.table("fig6"),
    output:
        png=report(
            LAYOUT.figure("fig6", "png"),
            caption="../report/fig6.rst",
            category="Figures",
            labels={"figure": "6", "section": "5.1"},
        ),
        pdf=LAYOUT.figure("fig6", "pdf"),
    log:
        LAYOUT.log("figures", "fig6"),
    benchmark:
        LAYOUT.benchmark("figures", "fig6")
    conda:
        "../envs/swarmmap.yaml"
    params:
        figure="fig6",
    script:
        "../scripts/figure.py"


rule fig7:
    input:
        LAYOUT.table("fig7"),
    output:
        png=report(
            LAYOUT.figure("fig7", "png"),
            caption="../report/fig7.rst",
            category="Figures",
            labels={"figure": "7", "section": "5.2"},
        ),
        pdf=LAYOUT.figure("fig7", "pdf"),
    log:
        LAYOUT.log("figures", "fig7"),
    benchmark:
        LAYOUT.benchmark("figures", "fig7")
    conda:
        "../envs/swarmmap.yaml"
    params:
        figure="fig7",
    script:
        "../scripts/figure.py"


rule fig8:
    input:
        LAYOUT.table("fig8"),
    output:
        png=report(
            LAYOUT.figure("fig8", "png"),
            caption="../report/fig8.rst",
            category="Figures",
            labels={"figure": "8", "section": "5.2"},
        ),
        pdf=LAYOUT.figure("fig8", "pdf"),
    log:
        LAYOUT.log("figures", "fig8"),
    benchmark:
        LAYOUT.benchmark("figures", "fig8")
    conda:
        "../envs/swarmmap.yaml"
    params:
        figure="fig8",
    script:
        "../scripts/figure.py"
