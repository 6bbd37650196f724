"""Adapter: a figure's tidy table -> its PNG and PDF (swarmmap.figures)."""

import contextlib

from swarmmap.figures import draw, save
from swarmmap.tables import read_table

sm = snakemake  # noqa: F821 (injected by Snakemake's script directive)
with open(sm.log[0], "w") as log, contextlib.redirect_stderr(log):
    save(draw(sm.params.figure, read_table(sm.input[0])), sm.output.png, sm.output.pdf)
