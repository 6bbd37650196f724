"""Who hears which broadcast of a step: radio range and interference (sections 2.3, 3.1, 5).

Every broadcast of one step is resolved together, once the step's sightings (and, under global
communication, forgettings) are known:

- local: each other robot is within range of a broadcaster with probability P_c, drawn per
  (broadcaster, robot) pair and step. A robot within range of exactly one broadcaster, and not
  broadcasting itself, hears every message of that broadcaster; within range of two or more it
  hears none of them (the model's P_Interf counts the listener among the possible emitters).
- global: every robot and the database hear every message of the step's broadcaster when
  exactly one robot broadcasts; two or more broadcasting robots jam each other and every
  message of the step is lost.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

__all__ = ["Reception", "resolve_global", "resolve_local"]


@dataclass
class Reception:
    """The outcome of one step's broadcasts.

    Attributes
    ----------
    heard
        (listener, broadcaster) pairs: the listener hears every message of the broadcaster.
    in_range
        (broadcaster, robot) pairs within radio range (local), for the measured P_c.
    jammed
        (listener, broadcaster) pairs within range whose messages were lost to interference.
    """

    heard: list[tuple[int, int]] = field(default_factory=list)
    in_range: int = 0
    jammed: list[tuple[int, int]] = field(default_factory=list)


def resolve_local(broadcasters: Sequence[int], n_robots: int, gap: Callable[[], int]) -> Reception:
    """Local radio (module docstring).

    ``gap`` draws Geometric(P_c) variates: the robots within range of a broadcaster, each
    independently with probability P_c, are found by skipping from one to the next (the gaps
    of a Bernoulli sequence are geometric), over the other robots in order 0..n-1; a few draws
    per broadcast instead of one per robot. Broadcasters are taken in the given order.
    """
    out = Reception()
    if len(broadcasters) == 1:
        b = broadcasters[0]
        k = gap() - 1
        while k < n_robots - 1:
            out.heard.append((k + (k >= b), b))
            k += gap()
        out.in_range = len(out.heard)
        return out
    sending = set(broadcasters)
    reach: dict[int, list[int]] = {}
    for b in broadcasters:
        k = gap() - 1
        while k < n_robots - 1:
            reach.setdefault(k + (k >= b), []).append(b)
            out.in_range += 1
            k += gap()
    for r in sorted(reach):
        heard_from = reach[r]
        if len(heard_from) == 1 and r not in sending:
            out.heard.append((r, heard_from[0]))
        else:
            out.jammed.extend((r, b) for b in heard_from)
    return out


def resolve_global(broadcasters: Sequence[int]) -> bool:
    """Whether the step's messages are heard: exactly one broadcasting robot (section 5)."""
    return len(broadcasters) == 1
