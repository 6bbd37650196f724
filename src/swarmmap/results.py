"""Read a run or batch result back, and refuse it if it is not what it claims to be (issue 7).

A result is trusted only when it parses, matches ``data/result.schema.yaml``, is internally
consistent (series lengths, counts within N_s, batch summary equal to its runs) and, when the
caller says what it expects, carries that spec. Anything else raises :class:`CorruptResultError`,
one line naming the file and the first problem, so that the pipeline regenerates the file
instead of plotting it.
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping
from functools import cache
from importlib import resources
from pathlib import Path
from typing import Any

import yaml
from jsonschema import Draft202012Validator

from swarmmap.errors import SwarmmapError

__all__ = ["CorruptResultError", "check_result", "read_result"]


class CorruptResultError(SwarmmapError):
    """A result file that is truncated, hand-edited or for another spec."""

    def __init__(self, path: str | Path, problem: str) -> None:
        self.path = str(path)
        self.problem = problem
        super().__init__(f"{path}: corrupt result ({problem}); delete it to have it regenerated")


@cache
def _validator() -> Draft202012Validator:
    text = (resources.files("swarmmap") / "data" / "result.schema.yaml").read_text()
    return Draft202012Validator(yaml.safe_load(text))


def _check_run(run: Mapping[str, Any]) -> str | None:
    series, samples = run["series"], run["samples"]
    n = run["n_objects"]
    if not len(series["time_s"]) == len(series["correct"]) == len(series["incorrect"]):
        return "series lengths differ"
    if any(b < a for a, b in zip(series["time_s"], series["time_s"][1:], strict=False)):
        return "series times go backwards"
    if len(samples["correct"]) != len(samples["incorrect"]):
        return "sample lengths differ"
    if any(c > n for c in series["correct"]):
        return f"more correct locations than the {n} objects"
    if run["learning_time_s"] is not None and run["learning_time_s"] > run["duration_s"] + 1e-9:
        return "learning time after the end of the run"
    if run["learned"] != (run["learning_time_s"] is not None):
        return "learned disagrees with learning_time_s"
    if run["n_events"] != sum(run["events"].values()):
        return "n_events is not the sum of events"
    return None


def check_result(result: Any, expected_spec: Mapping[str, Any] | None = None) -> str | None:
    """The first problem with a parsed result, or None if it can be trusted."""
    errors = sorted(_validator().iter_errors(result), key=lambda e: len(e.absolute_path))
    if errors:
        where = "/".join(str(p) for p in errors[0].absolute_path) or "top level"
        return f"schema: {where}: {errors[0].message[:120]}"
    runs = result["runs"] if result["format"] == "swarmmap-batch/1" else [result]
    for k, run in enumerate(runs):
        problem = _check_run(run)
        if problem:
            return problem if len(runs) == 1 else f"run {k}: {problem}"
    if result["format"] == "swarmmap-batch/1":
        if result["n_runs"] != len(runs):
            return "n_runs is not the number of runs"
        times = [r["learning_time_s"] for r in runs if r["learning_time_s"] is not None]
        if result["n_learned"] != len(times):
            return "n_learned disagrees with the runs"
        if times and not math.isclose(
            result["mean_time_s"], sum(times) / len(times), rel_tol=1e-9, abs_tol=1e-9
        ):
            return "mean_time_s disagrees with the runs"
    if expected_spec is not None:
        spec = dict(result["spec"])
        for key, want in expected_spec.items():
            got = spec.get(key)
            if key == "overrides":
                got, want = list(got or []), list(want or [])
            if got != want:
                return f"spec.{key} is {got!r}, expected {want!r}"
    return None


def read_result(path: str | Path, expected_spec: Mapping[str, Any] | None = None) -> dict[str, Any]:
    """Parse and check a result file; raise :class:`CorruptResultError` (naming it) if unsound.

    Parameters
    ----------
    expected_spec
        Fields the result's ``spec`` must carry (e.g. the run point the pipeline asked for);
        a batch's ``replica`` is null.
    """
    path = Path(path)
    try:
        text = path.read_text()
    except OSError as exc:
        raise CorruptResultError(path, f"unreadable: {exc.strerror}") from None
    try:
        result = json.loads(text)
    except json.JSONDecodeError as exc:
        raise CorruptResultError(path, f"not JSON: {exc.msg} at line {exc.lineno}") from None
    problem = check_result(result, expected_spec)
    if problem:
        raise CorruptResultError(path, problem)
    return result
