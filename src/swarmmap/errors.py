"""The one exception family of swarmmap: a user's mistake is a ``SwarmmapError``."""

from __future__ import annotations

from typing import Any

__all__ = ["ConfigError", "SwarmmapError"]


class SwarmmapError(Exception):
    """Base of every error swarmmap raises on purpose; the CLI prints it as one line, exit 2."""


class ConfigError(SwarmmapError):
    """A bad value for a named field (config key, CLI flag or ``--set`` override).

    Parameters
    ----------
    field
        Dotted config key or CLI flag, e.g. ``model.p_s_scale`` or ``--robots``.
    value
        The offending value, quoted in the message.
    allowed
        What is allowed, in words, e.g. ``an integer >= 1``.
    """

    def __init__(self, field: str, value: Any, allowed: str) -> None:
        self.field = field
        self.value = value
        self.allowed = allowed
        message = f"{field}: {value!r} is not allowed; expected {allowed}"
        super().__init__(message.replace("\n", "\\n"))  # one line, whatever the field holds

    def __reduce__(self) -> tuple[Any, ...]:
        # Pickle by the constructor's arguments, not ``args`` (the message): a backend's error
        # raised in a worker process of run_batch must reach the CLI as a ConfigError.
        return (type(self), (self.field, self.value, self.allowed))
