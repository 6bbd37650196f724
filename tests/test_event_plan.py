"""The studies' event points kept on disk: read back only when the file holds them for this
config and code, else computed again (and always the points the studies compute)."""

from __future__ import annotations

import json
from collections.abc import Iterator, Mapping
from pathlib import Path
from typing import Any

import pytest

from swarmmap.config import load_config
from swarmmap.studies import event_plan
from swarmmap.studies.event_plan import SECTIONS, compute_points, plan_key, study_points

SMOKE = Path(__file__).resolve().parents[1] / "config" / "smoke.yaml"


@pytest.fixture(scope="module")
def smoke():
    return load_config(SMOKE)


@pytest.fixture
def counted(monkeypatch):
    """How many times the points were computed (not read from the file)."""
    calls = []

    def compute(config):
        calls.append(1)
        return compute_points(config)

    monkeypatch.setattr(event_plan, "compute_points", compute)
    return calls


def test_written_then_read_back(tmp_path, smoke, counted):
    path = tmp_path / "plan" / ".study_points.json"
    first = study_points(smoke, path)
    assert first == compute_points(smoke)
    assert first["boundaries"]
    assert first["optimal_team"]
    assert json.loads(path.read_text())["key"] == plan_key(smoke)
    assert study_points(smoke, path) == first
    assert len(counted) == 1


def _corruptions(path: Path) -> Iterator[tuple[str, str]]:
    """(what, the file's text) for each way a kept plan can be unsound."""
    text = path.read_text()
    stored = json.loads(text)
    yield "truncated", text[: len(text) // 2]
    yield "not JSON", "\x00garbage"
    yield "not a mapping", json.dumps([1, 2])
    yield "no digest", json.dumps({k: v for k, v in stored.items() if k != "points_sha256"})
    edited = json.loads(text)
    edited["points"]["optimal_team"][0]["n_robots"] += 1  # a hand edit, digest left as it was
    yield "an edited point", json.dumps(edited)
    unknown = json.loads(text)
    unknown["points"]["boundaries"][0]["colour"] = "red"
    yield "a field SimPoint lacks", json.dumps(unknown)
    other = dict(stored, key="0" * 64)
    yield "another config's key", json.dumps(other)


def test_an_unsound_file_is_computed_again(tmp_path, smoke, counted):
    path = tmp_path / ".study_points.json"
    expected = study_points(smoke, path)
    good = path.read_text()
    cases = list(_corruptions(path))
    for what, text in cases:
        path.write_text(text)
        assert study_points(smoke, path) == expected, what
        assert path.read_text() == good, what  # rewritten
    assert len(counted) == 1 + len(cases)


def test_a_section_the_points_depend_on_changes_the_key(tmp_path, smoke, counted):
    """A stale file (beyond.optimum edited) is not trusted; an unrelated section (a figure's
    runs) keeps it."""
    path = tmp_path / ".study_points.json"
    study_points(smoke, path)
    unrelated = load_config(SMOKE, ["figures.fig4.runs=3"])
    assert study_points(unrelated, path) == compute_points(smoke)
    assert len(counted) == 1
    more = load_config(SMOKE, ["beyond.optimum.event_runs=11"])
    assert {p.runs for p in study_points(more, path)["optimal_team"]} == {11}
    assert len(counted) == 2


def test_the_code_is_part_of_the_key(tmp_path, smoke, monkeypatch):
    source = tmp_path / "swarmmap"
    source.mkdir()
    (source / "a.py").write_text("x = 1\n")
    monkeypatch.setattr(event_plan, "_SOURCE", source)
    before = plan_key(smoke)
    (source / "a.py").write_text("x = 2\n")
    assert plan_key(smoke) != before


class _Recording(Mapping):
    """A config that notes the path of every value read from it (a listing notes ``*``)."""

    def __init__(self, data: Mapping[str, Any], seen: set, path: tuple[str, ...] = ()):
        self._data, self._seen, self._path = data, seen, path

    def __getitem__(self, key):
        value = self._data[key]
        if isinstance(value, Mapping):
            return _Recording(value, self._seen, (*self._path, key))
        self._seen.add((*self._path, key))
        return value

    def __iter__(self):
        self._seen.add((*self._path, "*"))
        return iter(self._data)

    def __len__(self):
        return len(self._data)


@pytest.mark.parametrize("profile", ["smoke.yaml", "config.yaml"])
def test_the_key_covers_every_section_the_studies_read(profile):
    config = load_config(SMOKE.parent / profile)
    seen: set = set()
    assert compute_points(_Recording(config, seen)) == compute_points(config)
    outside = sorted(p for p in seen if not any(p[: len(s)] == s for s in SECTIONS))
    assert seen
    assert outside == []
