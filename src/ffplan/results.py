"""What every manoeuvre plan has in common: the protocol, the one-line ``repr`` and ``plot``.

A plan has ``feasible`` (bool), ``reason`` (str), ``route`` (a
:class:`~ffplan.route.Route` of legs, None when nothing could be fitted),
``trajectory`` (:class:`~ffplan.trajectory.Trajectory`), ``vehicle``,
``as_dict()`` (the command's ``--json`` object) and ``plot(ax=None)``.
"""

from __future__ import annotations

from typing import Any, Protocol, runtime_checkable

__all__ = ["Plan", "PlotMixin", "verdict"]


@runtime_checkable
class Plan(Protocol):
    """The protocol of every manoeuvre plan."""

    feasible: bool
    reason: str

    def as_dict(self) -> dict[str, object]: ...

    def plot(self, ax: Any = None) -> Any: ...


class PlotMixin:
    """``plot(ax=None)`` through the manoeuvre registry (:mod:`ffplan.manoeuvres.registry`)."""

    __slots__ = ()

    def plot(self, ax: Any = None) -> Any:
        """Draw the plan with matplotlib (imported now, not before).

        Returns the new figure when ``ax`` is None; with ``ax``, what was drawn on it (the
        route and body outlines; the parked cars and kerb for park and moveoff).
        """
        from ffplan.manoeuvres.registry import for_plan

        return for_plan(self).plot(self, ax)


def verdict(plan: Any, answer: str) -> str:
    """``feasible, <answer>`` or ``infeasible: <reason>`` for a repr."""
    if plan.feasible:
        return f"feasible, {answer}" if answer else "feasible"
    return f"infeasible: {plan.reason}"
