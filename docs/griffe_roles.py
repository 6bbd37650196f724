"""The docstrings' Sphinx roles as the documentation site's cross-references.

swarmmap's docstrings are numpy-style and name other objects with Sphinx roles
(:func:`simulate`, :class:`~swarmmap.run.experiment.RunSpec`), which ``help()`` shows as
written. mkdocstrings renders the docstrings as Markdown, where a role would show as raw
text. This griffe extension (mkdocs.yml loads it) rewrites each role before rendering: a link
to the object where the site documents it, its name as code where it does not. ``~`` keeps the
last part of the name, as Sphinx does.
"""

from __future__ import annotations

import re
from collections.abc import Iterator
from typing import Any

import griffe

ROLE = re.compile(r":(?:py:)?(?:func|meth|class|mod|attr|exc|data|obj|const):`(~?)([\w.]+)`")


def _objects(obj: griffe.Object) -> Iterator[griffe.Object]:
    """``obj`` and every object defined in it (aliases, such as imports, are not)."""
    yield obj
    for member in obj.members.values():
        if not member.is_alias:
            yield from _objects(member)  # type: ignore[arg-type]


def _identifier(scope: griffe.Object, target: str) -> str:
    """The full name of ``target`` as ``scope`` sees it (itself when it cannot be resolved)."""
    head, _, rest = target.partition(".")
    try:
        resolved = scope.resolve(head)
    except griffe.NameResolutionError:
        return target
    return f"{resolved}.{rest}" if rest else resolved


def rewrite(text: str, scope: griffe.Object) -> str:
    """``text`` with every role a cross-reference that stays code when it does not resolve."""

    def one(match: re.Match[str]) -> str:
        short, target = match.groups()
        title = target.rsplit(".", 1)[-1] if short else target
        identifier = _identifier(scope, target)
        return f'<autoref identifier="{identifier}" optional><code>{title}</code></autoref>'

    return ROLE.sub(one, text)


class SphinxRoles(griffe.Extension):
    """Rewrite the roles of every docstring once the package is loaded (names resolve then)."""

    def on_package(self, *, pkg: griffe.Module, **kwargs: Any) -> None:
        for obj in _objects(pkg):
            if obj.docstring is not None:
                obj.docstring.value = rewrite(obj.docstring.value, obj)
