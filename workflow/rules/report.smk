# The resolved config beside the results, and the `report` target: everything the HTML
# report (`snakemake --report results/<profile>/report.html`) shows.


rule resolved_config:
    output:
        LAYOUT.resolved_config(),
    log:
        LAYOUT.log("resolved_config"),
    localrule: True
    params:
        config=dict(config),
    run:
        write_yaml(output[0], params.config)


rule report:
    input:
        LAYOUT.resolved_config(),
        get_figure_outputs(),
        get_compare_outputs(),
        get_beyond_outputs(),
    localrule: True
