"""The batch entries of ``xmin``, ``park`` and ``moveoff``: vectorised over rows.

Each answer function maps the options exactly as the command line does
(:mod:`ffplan.cli.core`, :mod:`ffplan.cli.parking`) and calls the same row
functions as the one-case planners (``x_min_array``, ``park_rows``,
``moveoff_rows``), so a batch row holds the numbers of the single command's
``--json`` output.

To add a command, append a :func:`~ffplan.batch.registry.register` call here
(see :mod:`ffplan.batch.registry` for the row-by-row adapter).
"""

from __future__ import annotations

import math

import numpy as np

from ffplan.batch.registry import (
    Cases,
    Command,
    CommandOutput,
    Option,
    register,
    results_of,
    vehicle_fields,
)

__all__ = ["VEHICLE", "OFFSET", "MAX_STEER", "VEHICLES_DIR", "CLEARANCE", "KERB", "LENGTH", "PARKED_VEHICLE",
           "XMIN", "PARK", "MOVEOFF"]

# Options shared by several commands (the same names and rules as the command line's).
VEHICLE = Option("vehicle", "vehicle", default="car", help="profile name or YAML file (default car)")
OFFSET = Option("offset", "length", help="lateral offset Y, m (default: the profile's)")
MAX_STEER = Option("max_steer", "angle", help="steering limit, degrees in (0, 90) (default: the profile's)")
VEHICLES_DIR = Option("vehicles_dir", "directory",
                      help="directory of profiles for this row (default: ffplan batch --vehicles-dir, or $FFPLAN_VEHICLES)")
CLEARANCE = Option("clearance", "distance", default=0.05, help="clearance kept to every obstacle, m (default 0.05)")
KERB = Option("kerb", "distance", help="kerb beyond the parked cars' kerb-side edge, m (default: none)")
LENGTH = Option("length", "length", help="transfer length X, m (default: X_min or longer where better)")
PARKED_VEHICLE = Option("parked_vehicle", "vehicle", help="profile of the parked cars (default: the vehicle)")


def _names(vehicles: np.ndarray) -> list[str]:
    return [v.name for v in vehicles]


def _curves() -> tuple:
    from ffplan.manoeuvres.geometry import CURVE_CODES

    return CURVE_CODES


def _xmin(cases: Cases) -> CommandOutput:
    from ffplan.steering import x_min_array

    vehicles = cases["vehicle"]
    L, profile_steer, profile_offset = vehicle_fields(vehicles, "wheelbase", "max_steer_deg", "offset")
    steer_deg = np.where(np.isnan(cases["max_steer"]), profile_steer, cases["max_steer"])
    offset = np.where(np.isnan(cases["offset"]), profile_offset, cases["offset"])
    max_steer = np.radians(steer_deg)
    codes = cases["curve"]
    x_min, k1, k2 = (np.empty(cases.size) for _ in range(3))
    curves = _curves()
    for code in np.unique(codes):
        rows = codes == code
        x_min[rows], k1[rows], k2[rows] = x_min_array(curves[int(code)], L[rows], offset[rows], max_steer[rows])
    chosen = [curves[int(k)] for k in codes]
    return CommandOutput({
        "vehicle": _names(vehicles),
        "curve": [c.name for c in chosen],
        "offset": offset,
        "wheelbase": L,
        "max_steer_deg": steer_deg,
        # as XMin does, with math.tan, so that the figure is the single command's to the last bit
        "r_min": [w / math.tan(s) for w, s in zip(L.tolist(), max_steer.tolist())],
        "x_min": x_min,
        "k1": k1,
        "k2": k2,
        "equation": [c.x_min_equation for c in chosen],
        "continuous_steering": [c.continuous_steering for c in chosen],
    })


XMIN = register(Command(
    name="xmin",
    summary="X_min of one curve for a vehicle and offset (paper §4.2)",
    options=(
        VEHICLE,
        Option("curve", "curve", default="quintic",
               help="quintic (default), cubic, cosine or triangular; one curve per row"),
        OFFSET,
        MAX_STEER,
        VEHICLES_DIR,
    ),
    results=results_of(
        "vehicle:str curve:str offset:float wheelbase:float max_steer_deg:float r_min:float x_min:float k1:float "
        "k2:float equation:str continuous_steering:bool"),
    answer=_xmin,
))


def _scene(cases: Cases) -> dict[str, np.ndarray]:
    """The vehicle arrays of park_rows / moveoff_rows, as the command line builds them (``_vehicle_rows``)."""
    vehicles = cases["vehicle"]
    parked = np.array([p if p is not None else v for v, p in zip(vehicles, cases["parked_vehicle"])], dtype=object)
    L, TF, TB, W, profile_steer, profile_offset = vehicle_fields(
        vehicles, "wheelbase", "front_overhang", "rear_overhang", "width", "max_steer_deg", "offset")
    parked_width, parked_length = vehicle_fields(parked, "width", "length")
    steer_deg = np.where(np.isnan(cases["max_steer"]), profile_steer, cases["max_steer"])
    return dict(
        vehicle=vehicles, parked=parked,
        arrays=dict(wheelbase=L, front_overhang=TF, rear_overhang=TB, width=W, max_steer=np.radians(steer_deg),
                    parked_width=parked_width, parked_length=parked_length,
                    offset=np.where(np.isnan(cases["offset"]), profile_offset, cases["offset"])),
    )


def _with_names(rows, scene) -> CommandOutput:
    columns = dict(rows.columns)
    feasible = np.asarray(columns["feasible"], dtype=bool)
    ordered = {"feasible": feasible, "reason": columns.pop("reason"), "vehicle": _names(scene["vehicle"]),
               "parked_vehicle": _names(scene["parked"])}
    columns.pop("feasible")
    ordered.update(columns)
    return CommandOutput(ordered, feasible)


def _park(cases: Cases) -> CommandOutput:
    from ffplan.manoeuvres.parking import park_rows

    scene = _scene(cases)
    rows = park_rows(**scene["arrays"], gap=cases["gap"], clearance=cases["clearance"], kerb=cases["kerb"],
                     start=cases["start"], length=cases["length"], curve=cases["curve"])
    return _with_names(rows, scene)


_PLAN_RESULTS = "feasible:bool reason:str vehicle:str parked_vehicle:str curve:str offset:float"

PARK = register(Command(
    name="park",
    summary="reverse parking between two parked cars (paper §4.3, Fig. 8)",
    options=(
        VEHICLE,
        Option("gap", "length", required=True, help="the space from car 1's rear to car 2's front, m (required)"),
        Option("curve", "curve", default="auto", auto=True, help="auto (default) or a curve"),
        OFFSET,
        Option("start", "coordinate", help="start offset, m (default: the middle of the feasible window)"),
        LENGTH,
        CLEARANCE,
        KERB,
        PARKED_VEHICLE,
        MAX_STEER,
        VEHICLES_DIR,
    ),
    results=results_of(
        f"{_PLAN_RESULTS} gap clearance kerb length x_min peak_steer_deg max_steer_deg start_offset "
        "start_offset_min start_offset_max start_offset_max_contact start_offset_max_corner corner_test_binding:bool "
        "gap_min one_move_limit clearance_car1 clearance_car2 clearance_kerb road_sweep kerb_swing"),
    answer=_park,
))


def _moveoff(cases: Cases) -> CommandOutput:
    from ffplan.manoeuvres.parking import moveoff_rows

    scene = _scene(cases)
    rows = moveoff_rows(**scene["arrays"], clearance=cases["clearance"], space_ahead=cases["space_ahead"],
                        space_behind=cases["space_behind"], kerb=cases["kerb"], length=cases["length"],
                        curve=cases["curve"])
    return _with_names(rows, scene)


MOVEOFF = register(Command(
    name="moveoff",
    summary="moving off from behind a parked car (paper Fig. 12)",
    options=(
        VEHICLE,
        Option("space_ahead", "length", help="space to the car ahead, m (default: report the space needed)"),
        Option("space_behind", "distance", help="space to a car behind, m (default: none)"),
        Option("curve", "curve", default="quintic", auto=True, help="quintic (default), another curve, or auto"),
        OFFSET,
        LENGTH,
        CLEARANCE,
        KERB,
        PARKED_VEHICLE,
        MAX_STEER,
        VEHICLES_DIR,
    ),
    results=results_of(
        f"{_PLAN_RESULTS} space_ahead space_behind clearance kerb length x_min peak_steer_deg max_steer_deg "
        "exit_gap_min exit_gap_min_corner space_behind_min gap_min clearance_ahead clearance_behind clearance_kerb "
        "road_sweep kerb_swing"),
    answer=_moveoff,
))
