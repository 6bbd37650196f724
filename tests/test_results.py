"""Reading results back: truncated, hand-edited or mismatched files are refused."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from _pipeline_fakes import fake_backends
from swarmmap.run.experiment import RunSpec, run_batch, summarise, write_json
from swarmmap.run.results import CorruptResultError, quarantine_corrupt, read_result
from swarmmap.run.trace import DatabaseTrace, Outcome


def _fake_simulate(scenario, streams):
    tr = DatabaseTrace(scenario.n_objects)
    t = 1.0 + float(streams.motion.exponential(50.0))
    tr.record(t, scenario.n_objects, 1)
    return Outcome(trace=tr, duration_s=2 * t, capped=False, events={"sighting": 3, "db": 1})


@pytest.fixture
def results(monkeypatch, config, tmp_path):
    fake_backends(monkeypatch, _fake_simulate)
    specs = [RunSpec("event", "local", "small", 3, seed=5, replica=i) for i in range(3)]
    runs = run_batch(specs, config)
    single, batch = tmp_path / "run.json", tmp_path / "batch.json"
    write_json(single, runs[0])
    write_json(batch, summarise(specs[0], runs))
    return single, batch


def test_sound_results_read_back(results):
    single, batch = results
    assert read_result(single, {"n_robots": 3, "replica": 0})["spec"]["seed"] == 5
    assert read_result(batch, {"n_robots": 3, "replica": None})["n_runs"] == 3


def test_results_are_written_compactly_in_format_2(results):
    single, batch = results
    for path, fmt in ((single, "swarmmap-run/2"), (batch, "swarmmap-batch/2")):
        text = path.read_text()
        assert json.loads(text)["format"] == fmt
        assert text.count("\n") == 1  # one line: no indentation
        assert ", " not in text  # and no space after a separator
        assert text == json.dumps(json.loads(text), sort_keys=True, separators=(",", ":")) + "\n"


def _as_format_1(result):
    """A format-2 result as format 1 wrote it: the same keys, ``format`` /1, indented."""
    result = dict(result, format=result["format"].replace("/2", "/1"))
    if "runs" in result:
        result["runs"] = [dict(r, format="swarmmap-run/1") for r in result["runs"]]
    return json.dumps(result, sort_keys=True, indent=1) + "\n"


def test_the_previous_format_is_still_read(results, tmp_path):
    for path in results:
        now = json.loads(path.read_text())
        old = tmp_path / f"old-{path.name}"
        old.write_text(_as_format_1(now))
        back = read_result(old)
        assert back["format"].endswith("/1")
        assert back == json.loads(old.read_text())
        assert {k: v for k, v in back.items() if k not in ("format", "runs")} == {
            k: v for k, v in now.items() if k not in ("format", "runs")
        }


FORMAT_1 = Path(__file__).parent / "data" / "format1"


@pytest.mark.parametrize(
    ("name", "kind", "expected"),
    [("run.json", "run", {"replica": 0}), ("batch.json", "batch", {"replica": None})],
)
def test_files_the_format_1_code_wrote_are_still_read(name, kind, expected):
    """Written by ``swarmmap run --out`` at the last commit of format 1, indented and without
    the keys added since (the spec's reading, the event backend's extra counts)."""
    path = FORMAT_1 / name
    assert path.read_text().startswith("{\n ")  # as format 1 wrote it
    back = read_result(path, {"backend": "event", "n_robots": 3, "seed": 4, **expected})
    assert back["format"] == f"swarmmap-{kind}/1"
    assert "reading" not in back["spec"]
    if kind == "batch":
        assert back["n_runs"] == len(back["runs"]) == 2
        assert {r["format"] for r in back["runs"]} == {"swarmmap-run/1"}
    else:
        assert back["learned"]
        assert back["learning_time_s"] > 0


def test_a_format_1_file_is_still_checked(results, tmp_path):
    single, _ = results
    bad = json.loads(_as_format_1(json.loads(single.read_text())))
    bad["n_events"] = 99
    path = tmp_path / "bad.json"
    path.write_text(json.dumps(bad, indent=1))
    with pytest.raises(CorruptResultError, match="n_events"):
        read_result(path)


def test_truncated_file(results):
    single, _ = results
    text = single.read_text()
    single.write_text(text[: len(text) // 2])
    with pytest.raises(CorruptResultError, match="not JSON") as info:
        read_result(single)
    assert str(single) in str(info.value)
    assert "\n" not in str(info.value)


@pytest.mark.parametrize(
    ("edit", "needle"),
    [
        (lambda r: r.pop("series"), "schema"),
        (lambda r: r.__setitem__("mean_correct", "many"), "schema"),
        (lambda r: r["series"]["correct"].append(1), "series lengths"),
        (lambda r: r.__setitem__("n_events", 99), "n_events"),
        (lambda r: r.__setitem__("learning_time_s", 1e9), "after the end"),
        (lambda r: r["series"]["correct"].__setitem__(-1, 50), "more correct"),
        (lambda r: r.__setitem__("format", "swarmmap-run/0"), "schema"),
        # the long arrays' items, checked apart from the schema
        (lambda r: r["series"]["correct"].__setitem__(0, -1), "series/correct"),
        (lambda r: r["series"]["incorrect"].__setitem__(-1, 0.5), "series/incorrect"),
        (lambda r: r["series"]["time_s"].__setitem__(-1, "later"), "series/time_s"),
        (lambda r: r["samples"]["incorrect"].__setitem__(0, True), "samples/incorrect"),
        # derived values recomputed from the series
        (lambda r: r.__setitem__("mean_correct", r["mean_correct"] * 1.01), "mean_correct"),
        (lambda r: r.__setitem__("mean_incorrect", 0.25), "mean_incorrect"),
        (lambda r: r["samples"]["correct"].__setitem__(-1, 0), "samples disagree"),
        (lambda r: r["samples"]["correct"].pop(), "sample lengths"),
        (lambda r: r.__setitem__("learning_time_s", 0.5), "not a change point"),
        (lambda r: r.__setitem__("learning_time_s", None), "learned disagrees"),
    ],
)
def test_hand_edited_run(results, edit, needle):
    single, _ = results
    data = json.loads(single.read_text())
    edit(data)
    single.write_text(json.dumps(data))
    with pytest.raises(CorruptResultError, match=needle):
        read_result(single)


@pytest.mark.parametrize(
    ("key", "factor"),
    [
        ("mean_time_s", 0.5),
        ("std_time_s", 2.0),
        ("median_time_s", 1.1),
        ("mean_correct", 1.01),
        ("mean_incorrect", 3.0),
        ("n_events", 2),
    ],
)
def test_hand_edited_batch_summary(results, key, factor):
    _, batch = results
    data = json.loads(batch.read_text())
    data[key] = (data[key] or 1) * factor
    batch.write_text(json.dumps(data))
    with pytest.raises(CorruptResultError, match=key):
        read_result(batch)


def test_result_for_another_spec(results):
    single, _ = results
    with pytest.raises(CorruptResultError, match=r"spec\.n_robots"):
        read_result(single, {"n_robots": 4})


def test_missing_file(tmp_path):
    with pytest.raises(CorruptResultError, match="unreadable"):
        read_result(tmp_path / "none.json")


def test_quarantine_corrupt_sets_aside_what_fails_and_reads_an_unchanged_file_once(
    results, tmp_path
):
    single, batch = results
    record = tmp_path / "checked.json"
    reads: list[str] = []

    def check(path):
        reads.append(path)
        read_result(path)

    checks = {str(single): check, str(batch): check, str(tmp_path / "absent.json"): check}
    assert quarantine_corrupt(checks, record) == {}
    assert len(reads) == 2
    assert quarantine_corrupt(checks, record) == {}
    assert len(reads) == 2  # unchanged since found sound: not read again
    text = batch.read_text()
    batch.write_text(text[:-40])
    lines = quarantine_corrupt(checks, record)
    assert list(lines) == [str(batch)]
    line = lines[str(batch)]
    assert str(batch) in line
    assert "not JSON" in line
    assert "\n" not in line
    assert not batch.exists()
    assert (tmp_path / "batch.json.corrupt").read_text() == text[:-40]
    assert single.exists()
