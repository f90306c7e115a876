"""The ``park`` and ``moveoff`` answers: the one-move plan when it fits, else the fewest moves.

:func:`plan_park_moves` and :func:`plan_moveoff_moves` return the one-move answer of
:mod:`ffplan.manoeuvres.parking` (paper §4.3, eq. 27-32) extended by the keys of
:data:`MOVES_KEYS`; only where one move does not fit (and several may) do they call the
multi-move planner of :mod:`ffplan.manoeuvres.tight`, which is imported then and not before,
so that a one-move answer does not pay for building it.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

from ffplan import defaults
from ffplan.records import record

if TYPE_CHECKING:
    from ffplan.footprint import Rect
    from ffplan.manoeuvres.tight import MultiMovePlan
    from ffplan.vehicle import Vehicle

__all__ = ["MOVES_KEYS", "MultiMoveOffPlan", "MultiMoveParkPlan", "moves_keys", "plan_moveoff_moves",
           "plan_park_moves", "worst_clearance"]

#: Default largest number of moves for a park or a move-off.
DEFAULT_MAX_MOVES = defaults.MAX_MOVES


def _pose_dict(pose, steer: float) -> dict[str, float]:
    x, y, h = pose
    heading = (math.degrees(h) + 180.0) % 360.0 - 180.0
    return {"x": x, "y": y, "heading_deg": 180.0 if heading == -180.0 else heading, "steer_deg": math.degrees(steer)}


# --------------------------------------------------------------------------- the park command's answer


def plan_park_moves(vehicle: Vehicle, gap: float, *, max_moves: int = DEFAULT_MAX_MOVES,
                    tolerance: tuple[float, float] = defaults.TOLERANCE, **options):
    """``park``: today's one-move answer when it fits (or ``max_moves`` is 1), else the fewest moves that do.

    Parameters
    ----------
    vehicle : Vehicle
    gap : float
        Δx2, m.
    max_moves : int
        The most moves allowed (1: the one-move park only).
    tolerance : (float, float)
        Largest final lateral error (m) and heading error (degrees) accepted.
    **options
        Those of :func:`ffplan.manoeuvres.parking.plan_park` (``offset``, ``clearance``, ``kerb``, ``parked``,
        ``curve``, ``start``, ``length``).

    Returns
    -------
    ParkPlan or MultiMoveParkPlan
    """
    from ffplan.errors import FieldError
    from ffplan.manoeuvres.parking import plan_park

    if int(max_moves) != max_moves or max_moves < 1:
        raise FieldError("max_moves", f"must be a whole number of moves >= 1, got {max_moves!r}")
    one = plan_park(vehicle, gap, **options)
    short = (not one.feasible) and float(one.gap) < float(one.gap_min) - 1e-9
    parked_width = (options.get("parked") or vehicle).width
    beside = one.offset - parked_width >= one.clearance - 1e-9
    if one.feasible or max_moves == 1 or not short or not beside or options.get("start") is not None \
            or options.get("length") is not None or options.get("curve", "auto") != "auto":
        return _extend(_plan_class("MultiMoveParkPlan"), one, {}, multi=None, max_moves=max_moves)
    from ffplan.manoeuvres.tight import build_plan, plan_escape, smallest_gap

    parked = options.get("parked") or vehicle
    offset = one.offset
    clearance = one.clearance
    kerb = options.get("kerb")
    escape = plan_escape(vehicle, gap, offset=offset, clearance=clearance, kerb=kerb, parked=parked,
                         max_moves=max_moves)
    if not escape.feasible:
        need = smallest_gap(vehicle, max_moves, offset=offset, clearance=clearance, kerb=kerb, parked=parked,
                            low=gap, high=float(one.gap_min) + 1e-6, tol=1e-3)
        longer = None if math.isfinite(need) else plan_park(vehicle, float(one.gap_min) + 1.0, **options)
        if longer is not None and not longer.feasible:  # nor one move at any gap: say why, not "up to 5.37 m"
            reason = (f"no gap parks in 1 to {max_moves} moves here (tried {_count(max_moves, 'move')}); one move "
                      f"at any gap: {longer.reason}")
        else:
            reason = (f"gap {gap:.3f} m is too short for 1 to {max_moves} moves "
                      f"(tried {_count(max_moves, 'move')}; " + (
                          f"the smallest gap with {_count(max_moves, 'move')} is {need:.3f} m)" if math.isfinite(need)
                          else f"no gap up to the one-move gap {float(one.gap_min):.3f} m parks in "
                               f"{_count(max_moves, 'move')} here: see the kerb and the clearance)"))
        return _extend(_plan_class("MultiMoveParkPlan"), one, dict(reason=reason), multi=None, max_moves=max_moves,
                       multi_move_gap_min=None if math.isinf(need) else need)
    multi = build_plan(vehicle, parked, escape, gap=gap, offset=offset, clearance=clearance, kerb=kerb,
                       reverse_in_time=True, scene="park")
    ok = multi.final_lateral_error <= tolerance[0] and multi.final_heading_error_deg <= tolerance[1]
    from ffplan.manoeuvres.parking import Clearances

    by_name = {r.name: _leg_min(vehicle, multi, r) for r in multi.obstacles}
    worst_name = min(by_name, key=by_name.get)
    updates = dict(
        feasible=ok,
        reason=(f"{_count(multi.moves, 'move')} at full lock ({_count(len(multi.legs_info), 'leg')}, "
                f"{multi.driven_distance:.2f} m driven)"
                if ok else f"the final pose misses the parked line by {multi.final_lateral_error:.3f} m / "
                           f"{multi.final_heading_error_deg:.2f}°, more than the tolerance"),
        start_offset=multi.start_offset,
        clearance_car1=by_name.get("car1"),
        clearance_car2=by_name.get("car2"),
        clearance_kerb=by_name.get("kerb", one.clearance_kerb),
        route=multi.route,
        obstacles=multi.obstacles,
        clearances=Clearances(by_name, worst_name, None),
    )
    return _extend(_plan_class("MultiMoveParkPlan"), one, updates, multi=multi, max_moves=max_moves)


def _count(n: int, noun: str) -> str:
    """'1 move', '3 moves'."""
    return f"{n} {noun}{'' if n == 1 else 's'}"


def _extend(cls, one, updates: dict[str, object], **extra: object):
    """A plan of class ``cls`` (a subclass of ``one``'s) with ``one``'s fields, ``updates`` and ``extra``."""
    from dataclasses import fields

    return cls(**{**{f.name: getattr(one, f.name) for f in fields(one)}, **updates, **extra})


def _leg_min(vehicle: Vehicle, multi: MultiMovePlan, rect: Rect) -> float:
    """Smallest clearance to one obstacle over every leg, m (from the plan's per-leg figures when it has them)."""
    from ffplan.manoeuvres.tight import _leg_clearance

    if len(multi.leg_clearances) == len(multi.route.legs):
        return min(each[rect.name] for each in multi.leg_clearances)
    return min(_leg_clearance(vehicle, leg, (rect,), multi.clearance)[0] for leg in multi.route.legs)


#: The keys every park and moveoff answer ends with (after the trajectory's), in order; see :func:`moves_keys`.
MOVES_KEYS = ("moves", "max_moves", "shape", "legs", "worst_clearance", "closest", "final_lateral_error",
              "final_heading_error_deg", "multi_move_start_offset", "multi_move_driven_distance", "multi_move_gap_min")
#: The obstacle each clearance column measures.
_CLOSEST = {"clearance_car1": "car1", "clearance_car2": "car2", "clearance_kerb": "kerb",
            "clearance_ahead": "car_ahead", "clearance_behind": "car_behind"}


def worst_clearance(values: dict[str, object], names: tuple[str, ...]) -> tuple[float | None, str | None]:
    """The smallest of the clearance columns ``names`` present in ``values`` (m) and its obstacle; (None, None)."""
    given = [(float(values[n]), _CLOSEST[n]) for n in names if values.get(n) is not None]
    if not given:
        return None, None
    return min(given, key=lambda item: item[0])


def moves_keys(plan, names: tuple[str, ...], gap_needed: float | None) -> dict[str, object]:
    """The keys :data:`MOVES_KEYS` of a park or moveoff answer (one move or several).

    ``moves``: moves driven (1 for a one-move answer, null when infeasible); ``max_moves``: the most allowed;
    ``shape``: ``"one-move"`` (one fitted curve: ``curve``, ``length``, ``x_min``, ``gap_min`` and the
    road sweep describe it) or ``"multi-move"`` (the legs in ``legs``; ``curve``, ``length`` and ``gap_min``
    then remain those of the best one-move plan, which did not fit); ``legs``: one object per leg driven;
    ``worst_clearance`` and ``closest``: the smallest clearance over everything driven (m) and to what;
    ``final_lateral_error`` (m) and ``final_heading_error_deg``: of a multi-move plan's last pose (null for
    one move, whose curve meets its end conditions exactly, eq. 9-10); ``multi_move_start_offset`` and
    ``multi_move_driven_distance`` (m); ``multi_move_gap_min``: when several moves were tried and failed,
    the smallest gap that would do with ``max_moves`` (m), else null.
    """
    values = plan.columns()
    worst, closest = worst_clearance(values, names)
    multi = plan.multi
    out: dict[str, object] = dict.fromkeys(MOVES_KEYS)
    out["max_moves"] = plan.max_moves
    out["multi_move_gap_min"] = gap_needed
    out["legs"] = []
    if multi is not None:
        out.update(moves=multi.moves, shape="multi-move", legs=list(multi.legs_info),
                   final_lateral_error=multi.final_lateral_error,
                   final_heading_error_deg=multi.final_heading_error_deg,
                   multi_move_start_offset=multi.start_offset, multi_move_driven_distance=multi.driven_distance)
    elif plan.feasible:
        leg = plan.route.legs[0]
        s = leg.sample(plan.vehicle.wheelbase, count=2)
        start, end = leg.start_pose, leg.end_pose
        out.update(moves=1, shape="one-move", legs=[{
            "move": 1, "gear": "forward" if leg.direction > 0 else "reverse", "shape": plan.curve.name,
            "length": leg.arc_length(),
            "start": _pose_dict((start.x, start.y, start.heading), float(s.steer[0])),
            "end": _pose_dict((end.x, end.y, end.heading), float(s.steer[-1])),
            "clearance": worst, "closest": closest}])
    if plan.feasible or multi is not None:
        out.update(worst_clearance=worst, closest=closest)
    return out


def _multi_park_class():
    from ffplan.manoeuvres.parking import ParkPlan

    @record(kw_only=True, repr=False)
    class MultiMoveParkPlan(ParkPlan):
        """A park answer in several moves: every key of the one-move answer, and the moves and legs."""

        multi: MultiMovePlan | None = None
        max_moves: int = DEFAULT_MAX_MOVES
        multi_move_gap_min: float | None = None

        def __repr__(self) -> str:
            if self.multi is None or not self.feasible:
                return super().__repr__()
            return (f"ParkPlan({self.vehicle.name}, gap {self.gap:.2f} m: feasible in {_count(self.multi.moves, 'move')}, "
                    f"{_count(len(self.multi.legs_info), 'leg')}, {self.multi.driven_distance:.2f} m driven)")

        @property
        def moves(self) -> int:
            return self.multi.moves if self.multi is not None else 0

        def as_dict(self) -> dict[str, object]:
            return {**super().as_dict(), **moves_keys(self, ("clearance_car1", "clearance_car2", "clearance_kerb"),
                                                      self.multi_move_gap_min)}

    return MultiMoveParkPlan



def plan_moveoff_moves(vehicle: Vehicle, *, space_ahead: float | None = None, space_behind: float | None = None,
                       max_moves: int = DEFAULT_MAX_MOVES, tolerance: tuple[float, float] = defaults.TOLERANCE, **options):
    """``moveoff``: today's one-move answer when it fits (or ``max_moves`` is 1, or no car behind), else
    the fewest moves leaving forwards between the car ahead and the car behind — the park reversed in time.

    The parked pose is fixed by the spaces: the car ahead (car 1) starts ``space_ahead`` beyond the front,
    the car behind (car 2) ends ``space_behind`` behind the rear bumper.
    """
    from ffplan.errors import FieldError
    from ffplan.manoeuvres.parking import Clearances, plan_moveoff

    if int(max_moves) != max_moves or max_moves < 1:
        raise FieldError("max_moves", f"must be a whole number of moves >= 1, got {max_moves!r}")
    one = plan_moveoff(vehicle, space_ahead=space_ahead, space_behind=space_behind, **options)
    if one.feasible or max_moves == 1 or space_ahead is None or space_behind is None \
            or options.get("length") is not None or "space" not in one.reason:
        return _extend(_plan_class("MultiMoveOffPlan"), one, {}, multi=None, max_moves=max_moves)
    from ffplan.manoeuvres.tight import build_plan, plan_escape, straight_back_escape

    parked = options.get("parked") or vehicle
    offset, clearance, kerb = one.offset, one.clearance, options.get("kerb")
    if offset - parked.width < clearance - 1e-9:
        return _extend(_plan_class("MultiMoveOffPlan"), one, {}, multi=None, max_moves=max_moves)
    car1_at = vehicle.wheelbase + vehicle.front_overhang + space_ahead
    gap = car1_at + vehicle.rear_overhang + space_behind
    escape = plan_escape(vehicle, gap, offset=offset, clearance=clearance, kerb=kerb, parked=parked,
                         max_moves=max_moves, car1_at=car1_at)
    # More room behind never makes the exit harder: a way out past a nearer car behind keeps its clearance to
    # the real one. The full-lock moves reverse until a contact, so with much room behind they turn on to the
    # heading limit and fail (1.5 m behind: 2 moves, 3 m: none); a nearer car behind, imagined, stops them.
    behind = space_behind / 2.0
    while not escape.feasible and behind >= 0.01:
        escape = plan_escape(vehicle, car1_at + vehicle.rear_overhang + behind, offset=offset, clearance=clearance,
                             kerb=kerb, parked=parked, max_moves=max_moves, car1_at=car1_at)
        behind /= 2.0
    if not escape.feasible or escape.moves > 2:
        # two moves at most, if backing up straight first lets the car out (a driver's answer to room behind)
        back = straight_back_escape(vehicle, gap, offset=offset, clearance=clearance, kerb=kerb, parked=parked,
                                    car1_at=car1_at)
        if back.feasible:
            escape = back
    if not escape.feasible:
        reason = (f"no way out within {max_moves} moves (tried 1 to {max_moves} moves; "
                  f"{space_ahead:.3f} m ahead and {space_behind:.3f} m behind)")
        return _extend(_plan_class("MultiMoveOffPlan"), one, dict(reason=reason), multi=None, max_moves=max_moves)
    multi = build_plan(vehicle, parked, escape, gap=gap, offset=offset, clearance=clearance, kerb=kerb,
                       reverse_in_time=False, scene="moveoff")
    ok = multi.final_lateral_error <= tolerance[0] and multi.final_heading_error_deg <= tolerance[1]
    by_name = {r.name: _leg_min(vehicle, multi, r) for r in multi.obstacles}
    first = escape.motions[0]
    how = f": {first.length:.2f} m straight back, then out" if first.steer == 0 else " at full lock"
    updates = dict(
        feasible=ok,
        reason=(f"{_count(multi.moves, 'move')}{how} ({_count(len(multi.legs_info), 'leg')}, "
                f"{multi.driven_distance:.2f} m driven)"
                if ok else "the final pose misses the lane line by more than the tolerance"),
        clearance_ahead=by_name.get("car_ahead"),
        clearance_behind=by_name.get("car_behind"),
        clearance_kerb=by_name.get("kerb", one.clearance_kerb),
        route=multi.route,
        obstacles=multi.obstacles,
        clearances=Clearances(by_name, min(by_name, key=by_name.get), None),
    )
    return _extend(_plan_class("MultiMoveOffPlan"), one, updates, multi=multi, max_moves=max_moves)


def _multi_moveoff_class():
    from ffplan.manoeuvres.parking import MoveOffPlan

    @record(kw_only=True, repr=False)
    class MultiMoveOffPlan(MoveOffPlan):
        """A move-off in several moves: every key of the one-move answer, and the moves and legs."""

        multi: MultiMovePlan | None = None
        max_moves: int = DEFAULT_MAX_MOVES

        def __repr__(self) -> str:
            if self.multi is None or not self.feasible:
                return super().__repr__()
            return (f"MoveOffPlan({self.vehicle.name}, {self.space_ahead:.2f} m ahead: feasible in "
                    f"{_count(self.multi.moves, 'move')}, {_count(len(self.multi.legs_info), 'leg')}, "
                    f"{self.multi.driven_distance:.2f} m driven)")

        def as_dict(self) -> dict[str, object]:
            return {**super().as_dict(), **moves_keys(self, ("clearance_ahead", "clearance_behind", "clearance_kerb"),
                                                      None)}

    return MultiMoveOffPlan


#: The answer classes, each made on first use (a park does not make the move-off's, nor a move-off the park's).
_MAKERS = {"MultiMoveParkPlan": _multi_park_class, "MultiMoveOffPlan": _multi_moveoff_class}


def _plan_class(name: str) -> type:
    """The answer class ``name`` of :data:`_MAKERS`, made once."""
    cls = globals().get(name)
    if cls is None:
        cls = globals()[name] = _MAKERS[name]()
        cls.__qualname__ = name  # pickle finds it here (by the module's __getattr__), not in its maker's locals
    return cls


def __getattr__(name: str) -> type:
    if name in _MAKERS:
        return _plan_class(name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")

