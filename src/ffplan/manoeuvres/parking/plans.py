"""The plan objects of one park or one move-off: route, obstacles, clearances and the JSON answer."""

from __future__ import annotations

import math
from dataclasses import field, fields, replace
from functools import cached_property
from typing import TYPE_CHECKING

import numpy as np

from ffplan import defaults
from ffplan.curves import Curve, ParallelTransfer, get_curve
from ffplan.errors import FieldError
from ffplan.footprint import Rect, body_corners
from ffplan.jsonable import to_jsonable
from ffplan.manoeuvres.geometry import CURVE_CODES
from ffplan.manoeuvres.parking.limits import CurveLimits
from ffplan.manoeuvres.parking.rows import AUTO, Rows, moveoff_rows, park_rows
from ffplan.records import record
from ffplan.results import PlotMixin, verdict
from ffplan.route import Leg, Route
from ffplan.steering import x_min_array
from ffplan.vehicle import Vehicle

if TYPE_CHECKING:
    from ffplan.trajectory import Trajectory

#: Depth of the pavement drawn (and reported as a rectangle) beyond the kerb line, m.
KERB_DEPTH = defaults.KERB_DEPTH


_json_value = to_jsonable  # one JSON conversion (ffplan.jsonable)


def _row(rows: Rows, i: int = 0) -> dict[str, object]:
    return {k: _json_value(a[i]) for k, a in rows.columns.items()}


@record
class Clearances:
    """Shortest distances from the body to each obstacle over the manoeuvre, m (negative: overlap)."""

    by_name: dict[str, float]
    worst_name: str | None
    worst_u: float | None  # where along the leg (0 start, 1 end) the smallest clearance occurs


def column(**kw: object):
    """A field that is a column of the command's answer (a scalar key of its ``--json``, in this order)."""
    return field(metadata={"column": True}, **kw)


@record
class _Plan(PlotMixin):
    """Common to the plans: the vehicles, the curves' limits, the route, the obstacles and the trajectory.

    The answer's scalar columns are the subclasses' keyword fields, in the order of the ``--json`` keys.
    """

    vehicle: Vehicle
    parked: Vehicle
    limits: tuple[CurveLimits, ...]
    route: Route
    obstacles: tuple[Rect, ...]
    clearances: Clearances
    #: The trajectory's limits in command-line units (m/s, m/s², deg/s; None or inf: none), ffplan.defaults'.
    speed: float = defaults.SPEED
    accel: float | None = defaults.ACCEL
    steer_rate_deg_s: float | None = defaults.STEER_RATE_DEG_S

    @cached_property
    def trajectory(self) -> Trajectory:
        """The trajectory along :attr:`route` with this plan's limits (computed on first use, then kept)."""
        from ffplan.motion import plan_motion

        return plan_motion(self.route, self.vehicle, self.speed, self.accel, self.steer_rate_deg_s)

    def with_motion(self, speed: float = defaults.SPEED, accel: float | None = defaults.ACCEL,
                    steer_rate_deg_s: float | None = defaults.STEER_RATE_DEG_S) -> "_Plan":
        """The same plan with other trajectory limits (m/s, m/s², deg/s; None or inf: none)."""
        return replace(self, speed=speed, accel=accel, steer_rate_deg_s=steer_rate_deg_s)

    @property
    def motion(self) -> dict[str, object]:
        """The trajectory's summary (:meth:`ffplan.trajectory.Trajectory.summary`), as merged into the JSON."""
        return self.trajectory.summary()

    @property
    def chosen(self) -> CurveLimits:
        """The limits of the curve used."""
        return next(lim for lim in self.limits if lim.curve is self.curve)  # type: ignore[attr-defined]

    def columns(self) -> dict[str, object]:
        """The answer's scalar columns (those of ``park_rows`` / ``moveoff_rows``), in order."""
        out: dict[str, object] = {}
        for f in fields(self):
            if f.metadata.get("column"):
                value = getattr(self, f.name)
                out[f.name] = value.name if isinstance(value, Curve) else value
        return out

    def as_dict(self) -> dict[str, object]:
        """The command's ``--json`` object."""
        values = self.columns()
        return {
            "feasible": values.pop("feasible"),
            "reason": values.pop("reason"),
            "vehicle": self.vehicle.name,
            "parked_vehicle": self.parked.name,
            **values,
            "obstacles": [r.as_dict() for r in self.obstacles],
            "curves": [lim.as_dict() for lim in self.limits],
            **self.motion,
        }

    @classmethod
    def _from_row(cls, values: dict[str, object], *, curve: Curve, **common: object) -> "_Plan":
        """The plan of one row's columns; ``curve`` is the curve driven (for ``fitted``, the member fitted to the case)."""
        names = [f.name for f in fields(cls) if f.metadata.get("column")]
        if list(values) != names:
            raise AssertionError(f"{cls.__name__}: the rows' columns {list(values)} are not its fields {names}")
        return cls(**common, **{**values, "curve": curve})


@record(kw_only=True, repr=False)
class ParkPlan(_Plan):
    """The answer to "can this vehicle park in this gap, and how" (see :mod:`ffplan.manoeuvres.parking` for terms).

    ``route`` is the reverse transfer in the scene frame; ``obstacles`` the parked cars (and kerb) in that
    frame; ``limits`` every curve considered. The other fields are the ``park --json`` keys (metres,
    degrees; None where not applicable, as null in the JSON).
    """

    feasible: bool = column()
    reason: str = column()
    curve: Curve = column()
    offset: float = column()
    gap: float = column()
    clearance: float = column()
    kerb: float | None = column()
    length: float = column()
    x_min: float = column()
    peak_steer_deg: float = column()
    max_steer_deg: float = column()
    start_offset: float = column()
    start_offset_min: float = column()
    start_offset_max: float = column()
    start_offset_max_contact: float | None = column()
    start_offset_max_corner: float | None = column()
    corner_test_binding: bool | None = column()
    gap_min: float = column()
    one_move_limit: float = column()
    clearance_car1: float | None = column()
    clearance_car2: float | None = column()
    clearance_kerb: float | None = column()
    road_sweep: float = column()
    kerb_swing: float = column()

    def __repr__(self) -> str:
        answer = f"{self.curve.name} X {self.length:.2f} m, start {self.start_offset:.2f} m"
        return f"ParkPlan({self.vehicle.name}, gap {self.gap:.2f} m: {verdict(self, answer)})"

    @property
    def start_window(self) -> tuple[float, float]:
        """The start offsets Δx1 that keep the clearance to both cars, m."""
        return self.start_offset_min, self.start_offset_max


@record(kw_only=True, repr=False)
class MoveOffPlan(_Plan):
    """Moving off forwards from behind a parked car (Fig. 12), the time reverse of a park.

    Frame: the origin at the start position of the rear-axle midpoint, x
    forwards, y towards the road; the transfer goes from (0, 0) to (X, Y).
    The car ahead spans x ≥ L + TF + space_ahead; the kerb is on the right (−y).
    The other fields are the ``moveoff --json`` keys.
    """

    feasible: bool = column()
    reason: str = column()
    curve: Curve = column()
    offset: float = column()
    space_ahead: float | None = column()
    space_behind: float | None = column()
    clearance: float = column()
    kerb: float | None = column()
    length: float = column()
    x_min: float = column()
    peak_steer_deg: float = column()
    max_steer_deg: float = column()
    exit_gap_min: float = column()
    exit_gap_min_corner: float | None = column()
    space_behind_min: float = column()
    gap_min: float = column()
    clearance_ahead: float | None = column()
    clearance_behind: float | None = column()
    clearance_kerb: float | None = column()
    road_sweep: float = column()
    kerb_swing: float = column()

    def __repr__(self) -> str:
        given = "" if self.space_ahead is None else f", {self.space_ahead:.2f} m ahead"
        answer = f"{self.curve.name} X {self.length:.2f} m, needs {self.exit_gap_min:.2f} m ahead"
        return f"MoveOffPlan({self.vehicle.name}{given}: {verdict(self, answer)})"


def _vehicle_rows(vehicle: Vehicle, parked: Vehicle) -> dict[str, float]:
    return dict(wheelbase=vehicle.wheelbase, front_overhang=vehicle.front_overhang,
                rear_overhang=vehicle.rear_overhang, width=vehicle.width, max_steer=vehicle.max_steer,
                parked_width=parked.width, parked_length=parked.length)


def _curve_code(curve: str | Curve) -> int:
    if not isinstance(curve, Curve) and str(curve).lower() == "auto":
        return AUTO
    return CURVE_CODES.index(get_curve(curve))


def _nan(value: float | None) -> float:
    return np.nan if value is None else value


def _check_inputs(**values: float | None) -> None:
    positive = ("gap", "offset", "length", "space_ahead")
    non_negative = ("clearance", "kerb", "space_behind")
    for name, value in values.items():
        if value is None:
            continue
        if not math.isfinite(value):
            raise FieldError(name, f"must be a finite number of metres, got {value!r}")
        if name in positive and value <= 0:
            raise FieldError(name, f"must be a positive number of metres, got {value!r}")
        if name in non_negative and value < 0:
            raise FieldError(name, f"must be a number of metres >= 0, got {value!r}")


def _check_family(curve: str | Curve, vehicle: Vehicle, offset: float, length: float | None) -> None:
    """A curve that exists only for some X/Y (two arcs: X > Y, Y < 2 R_min): bad input outside it."""
    if not isinstance(curve, Curve) and str(curve).lower() == "auto":
        return
    fit = get_curve(curve)
    if not math.isfinite(fit.max_ratio):
        return
    if length is not None:
        ParallelTransfer(fit, length, offset)  # raises FieldError outside the family
    elif not math.isfinite(float(x_min_array(fit, vehicle.wheelbase, offset, vehicle.max_steer)[0])):
        raise FieldError("offset", f"the {fit.name} curve needs an offset below 2·R_min = {2 * vehicle.r_min:.3f} m "
                                   f"for {vehicle.name}, got {offset:g} m")


def _worst(rows: Rows, names: list[str]) -> tuple[str | None, float | None]:
    k = int(rows.worst_obstacle[0])
    return (names[k], float(rows.worst_u[0])) if k < len(names) else (None, None)


def plan_park(
    vehicle: Vehicle,
    gap: float,
    *,
    curve: str | Curve = "auto",
    offset: float | None = None,
    start: float | None = None,
    length: float | None = None,
    clearance: float = defaults.CLEARANCE,
    kerb: float | None = None,
    parked: Vehicle | None = None,
    max_steer_gradient: float | None = None,
) -> ParkPlan:
    """Plan a reverse park into ``gap`` (Fig. 8): curve, length, start, clearances, or why not.

    Parameters
    ----------
    vehicle : Vehicle
    gap : float
        Δx2, from car 1's rear edge to car 2's front edge, m.
    curve : str or Curve
        ``auto`` (the usable curve with the shortest gap_min; continuous
        steering on ties), or a curve name.
    offset : float, optional
        Y, m (default: the vehicle's).
    start : float, optional
        Δx1, m (default: the middle of the feasible window).
    length : float, optional
        X, m (default: X_min, or longer where that is better).
    clearance : float
        c, kept to car 1, car 2 and the kerb, m (eq. 29's 0.05 by default).
    kerb : float, optional
        Distance of the kerb beyond the parked cars' kerb-side edge, m.
    parked : Vehicle, optional
        The parked cars (default: the same as ``vehicle``).
    max_steer_gradient : float, optional
        σ, the bound on |dφ/ds| the ``fitted`` curve is fitted to, rad/m (default: the trajectory's
        steering-rate limit over its speed limit; inf: none).
    """
    parked = vehicle if parked is None else parked
    offset = vehicle.offset if offset is None else offset
    _check_inputs(gap=gap, offset=offset, start=start, length=length, clearance=clearance, kerb=kerb)
    _check_family(curve, vehicle, offset, length)
    rows = park_rows(**_vehicle_rows(vehicle, parked), offset=offset, gap=gap, clearance=clearance, kerb=_nan(kerb),
                     start=_nan(start), length=_nan(length), curve=_curve_code(curve),
                     max_steer_gradient=_nan(max_steer_gradient))
    values = _row(rows)
    limits = tuple(rows.limits_of(0))
    chosen = CURVE_CODES[int(rows.pair_code[rows.chosen[0]])]  # the fitted member itself, for ``fitted``
    X, at = float(values["length"]), float(values["start_offset"])
    route = Route([Leg(ParallelTransfer(chosen, X, offset), reverse=True, label="reverse transfer")])
    extent = (at - parked.length - vehicle.length, at + gap + parked.length + vehicle.length)
    obstacles = _parked_rects(vehicle, parked, offset, at, gap, kerb, extent)
    names = [r.name for r in obstacles]
    by_name = {"car1": values["clearance_car1"], "car2": values["clearance_car2"]}
    if kerb is not None:
        by_name["kerb"] = values["clearance_kerb"]
    worst_name, worst_u = _worst(rows, names)
    if worst_name == "kerb":
        worst_u = _highest_point_u(route.legs[0], vehicle)
    return ParkPlan._from_row(values, curve=chosen, vehicle=vehicle, parked=parked, limits=limits, route=route,
                              obstacles=tuple(obstacles), clearances=Clearances(by_name, worst_name, worst_u))


def _highest_point_u(leg: Leg, vehicle: Vehicle) -> float:
    """Where along the leg the body reaches highest (towards the kerb of a park), u in [0, 1]."""
    u = np.linspace(0.0, 1.0, 2001)
    x, y, heading = leg.poses(leg.shape.x_start + (leg.shape.x_end - leg.shape.x_start) * u)
    top = body_corners(vehicle, x, y, heading)[..., 1].max(axis=-1)
    return float(u[int(np.argmax(top))])


def _parked_rects(vehicle: Vehicle, parked: Vehicle, offset: float, car1_rear: float, gap: float,
                  kerb: float | None, extent: tuple[float, float]) -> list[Rect]:
    top = offset + 0.5 * vehicle.width
    bottom = top - parked.width
    rects = [
        Rect("car1", car1_rear - parked.length, car1_rear, bottom, top),
        Rect("car2", car1_rear + gap, car1_rear + gap + parked.length, bottom, top),
    ]
    if kerb is not None:
        rects.append(Rect("kerb", extent[0], extent[1], top + kerb, top + kerb + KERB_DEPTH))
    return rects


def plan_moveoff(
    vehicle: Vehicle,
    *,
    space_ahead: float | None = None,
    space_behind: float | None = None,
    curve: str | Curve = "quintic",
    offset: float | None = None,
    length: float | None = None,
    clearance: float = defaults.CLEARANCE,
    kerb: float | None = None,
    parked: Vehicle | None = None,
    max_steer_gradient: float | None = None,
) -> MoveOffPlan:
    """Plan moving off from behind a parked car (Fig. 12); quintic by default, as the paper advises.

    Without ``space_ahead``, the answer is the space needed (``exit_gap_min``).
    ``space_behind`` places a car behind (none when not given).
    """
    parked = vehicle if parked is None else parked
    offset = vehicle.offset if offset is None else offset
    _check_inputs(space_ahead=space_ahead, space_behind=space_behind, offset=offset, length=length,
                  clearance=clearance, kerb=kerb)
    _check_family(curve, vehicle, offset, length)
    rows = moveoff_rows(**_vehicle_rows(vehicle, parked), offset=offset, clearance=clearance,
                        space_ahead=_nan(space_ahead), space_behind=_nan(space_behind), kerb=_nan(kerb),
                        length=_nan(length), curve=_curve_code(curve),
                        max_steer_gradient=_nan(max_steer_gradient))
    values = _row(rows)
    limits = tuple(rows.limits_of(0))
    chosen = CURVE_CODES[int(rows.pair_code[rows.chosen[0]])]  # the fitted member itself, for ``fitted``
    X = float(values["length"])
    route = Route([Leg(ParallelTransfer(chosen, X, offset), label="forward transfer")])
    ahead = float(values["exit_gap_min"]) if space_ahead is None else space_ahead
    front = vehicle.front_reach + ahead
    kerb_side = -0.5 * vehicle.width
    obstacles = [Rect("car_ahead", front, front + parked.length, kerb_side, kerb_side + parked.width)]
    by_name = {"car_ahead": values["clearance_ahead"]}
    names = ["car_ahead", "car_behind", "kerb"]
    if space_behind is not None:
        rear = -vehicle.rear_overhang - space_behind
        obstacles.append(Rect("car_behind", rear - parked.length, rear, kerb_side, kerb_side + parked.width))
        by_name["car_behind"] = values["clearance_behind"]
    if kerb is not None:
        obstacles.append(Rect("kerb", -vehicle.length - parked.length, front + parked.length + vehicle.length,
                              kerb_side - kerb - KERB_DEPTH, kerb_side - kerb))
        by_name["kerb"] = values["clearance_kerb"]
    worst_name, worst_u = _worst(rows, names)
    if worst_name == "kerb":
        worst_u = 1.0 - _highest_point_u(Leg(ParallelTransfer(chosen, X, offset), reverse=True), vehicle)
    return MoveOffPlan._from_row(values, curve=chosen, vehicle=vehicle, parked=parked, limits=limits, route=route,
                                 obstacles=tuple(obstacles), clearances=Clearances(by_name, worst_name, worst_u))
