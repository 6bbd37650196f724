"""The example notebook (examples/quickstart.py, jupytext) runs top to bottom in a kernel."""

from __future__ import annotations

import os
from pathlib import Path

import jupytext
import pytest
from nbclient import NotebookClient

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
# nbclient's timeout is per cell: one cell taking longer fails the test. The whole notebook
# took 17.3 s here with numba's cache cleared and 4.9 s with it warm (pytest --durations=1
# tests/test_examples.py, on the shared 2-core machine).
CELL_BUDGET_S = 120


@pytest.mark.slow
def test_quickstart_runs_and_draws_its_figures(tmp_path, monkeypatch):
    nb = jupytext.read(EXAMPLES / "quickstart.py")
    # the kernel imports this checkout's swarmmap, as the tests do
    src = str(Path(__file__).resolve().parents[1] / "src")
    monkeypatch.setenv("PYTHONPATH", os.pathsep.join([src, os.environ.get("PYTHONPATH", "")]))
    monkeypatch.setenv("MPLBACKEND", "module://matplotlib_inline.backend_inline")
    client = NotebookClient(
        nb, timeout=CELL_BUDGET_S, kernel_name="python3", resources={"metadata": {"path": tmp_path}}
    )
    try:
        client.execute()
    except Exception as exc:  # the failing cell's traceback, in one message
        pytest.fail(f"examples/quickstart.py failed: {exc}")
    outputs = [o for cell in nb.cells if cell.cell_type == "code" for o in cell.get("outputs", [])]
    assert not [o for o in outputs if o.get("output_type") == "error"]
    pictures = [o for o in outputs if "image/png" in o.get("data", {})]
    assert len(pictures) == 2  # the simulation's counts, the sweep against the model
    tables = [o for o in outputs if "text/html" in o.get("data", {})]
    assert len(tables) >= 4  # the runs, the series, the sweep, the comparison
