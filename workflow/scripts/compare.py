"""Adapter: every figure's tables -> comparison.csv, scorecard.csv, comparison.md."""

import contextlib

from swarmmap.compare import write_comparison

sm = snakemake  # noqa: F821 (injected by Snakemake's script directive)
with open(sm.log[0], "w") as log, contextlib.redirect_stderr(log):
    write_comparison(
        list(sm.input.tables),
        list(sm.input.runs),
        sm.params.thresholds,
        sm.params.profile,
        csv_path=sm.output.csv,
        scorecard_path=sm.output.scorecard,
        md_path=sm.output.md,
    )
