"""The documentation site's API reference: the docstrings' Sphinx roles become cross-references
(docs/griffe_roles.py), so that no page shows a role as raw text."""

from __future__ import annotations

import importlib.util
from pathlib import Path

import griffe

ROOT = Path(__file__).resolve().parents[1]


def _extension():
    spec = importlib.util.spec_from_file_location("griffe_roles", ROOT / "docs" / "griffe_roles.py")
    assert spec is not None
    assert spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


ROLES = _extension()


def _load():
    return griffe.load(
        "swarmmap",
        search_paths=[ROOT / "src"],
        extensions=griffe.load_extensions(ROLES.SphinxRoles),
        docstring_parser="numpy",
    )


def test_a_role_becomes_a_link_to_the_object_it_names():
    api = _load()["api"]
    text = api.docstring.value
    # a name in the module's scope, written short
    assert '<autoref identifier="swarmmap.api.simulate" optional><code>simulate</code>' in text
    # a full name with ~: the last part shown
    assert (
        '<autoref identifier="swarmmap.run.experiment.RunSpec" optional><code>RunSpec</code>'
        in text
    )


def test_a_name_the_scope_cannot_resolve_is_kept_as_written():
    api = _load()["api"]
    assert ROLES.rewrite(":func:`no_such_thing`", api) == (
        '<autoref identifier="no_such_thing" optional><code>no_such_thing</code></autoref>'
    )
    assert ROLES.rewrite("``code`` and :math:`x`", api) == "``code`` and :math:`x`"


def test_no_documented_docstring_keeps_a_role():
    package = _load()
    for obj in ROLES._objects(package):
        if obj.docstring is not None:
            assert not ROLES.ROLE.search(obj.docstring.value), obj.path
