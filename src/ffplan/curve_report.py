"""Every registered curve side by side for one vehicle's park: space against smoothness (``ffplan curves``).

For each curve: the park limits at its own length (X_min, or the fitted X;
:func:`ffplan.manoeuvres.parking.curve_limits`), the gap above the one-move
limit, the peak steering and steering gradient |dφ/ds| along the path (exact
derivatives), the standstill steering phases it needs, and the time to drive
the park with the default trajectory limits (eq. 7). ``gap_at_sigma`` is the
gap of the same curve lengthened until its steering gradient meets σ — what
a curve that must not slow the vehicle down for the steering rate needs.
"""

from __future__ import annotations

import math

from ffplan.records import record
from ffplan.vehicle import Vehicle

__all__ = ["CurveRow", "compare_curves", "TRAJECTORY_SPEED", "TRAJECTORY_ACCEL", "TRAJECTORY_STEER_RATE_DEG_S"]

#: The default trajectory limits of the commands (speed m/s, acceleration m/s², steering rate °/s).
TRAJECTORY_SPEED, TRAJECTORY_ACCEL, TRAJECTORY_STEER_RATE_DEG_S = 1.0, 0.5, 30.0


@record
class CurveRow:
    """One curve's park, in metres, degrees and seconds (see the module docstring)."""

    curve: object
    length: float
    gap_min: float
    one_move_limit: float
    peak_steer_deg: float
    peak_steer_gradient_deg_m: float
    standstill_phases: int
    continuous_in_motion: bool
    park_time: float
    length_at_sigma: float
    gap_at_sigma: float
    feasible: bool

    @property
    def above_limit_percent(self) -> float:
        return 100.0 * (self.gap_min / self.one_move_limit - 1.0)

    def as_dict(self) -> dict[str, object]:
        return {
            "curve": self.curve.name,
            "length": self.length,
            "gap_min": self.gap_min,
            "one_move_limit": self.one_move_limit,
            "above_limit_percent": self.above_limit_percent,
            "peak_steer_deg": self.peak_steer_deg,
            "peak_steer_gradient_deg_m": self.peak_steer_gradient_deg_m,
            "standstill_phases": self.standstill_phases,
            "continuous_in_motion": self.continuous_in_motion,
            "park_time": self.park_time,
            "length_at_sigma": self.length_at_sigma,
            "gap_at_sigma": self.gap_at_sigma,
            "feasible": self.feasible,
        }


def compare_curves(vehicle: Vehicle, *, offset: float | None = None, clearance: float = 0.05,
                   kerb: float | None = None, sigma: float | None = None, parked: Vehicle | None = None) -> list[CurveRow]:
    """One :class:`CurveRow` per registered curve, in registration order (σ in rad/m; None: the default)."""
    from ffplan.curves import CURVES, ParallelTransfer
    from ffplan.manoeuvres.fitting import default_sigma, fitted_for, peak_steer_gradient, steer_bounds_length
    from ffplan.manoeuvres.parking import curve_limits
    from ffplan.route import Leg, Route
    from ffplan.trajectory import plan_trajectory

    offset = vehicle.offset if offset is None else offset
    bound = default_sigma(sigma)
    rows = []
    for curve in CURVES.values():
        length = None
        if curve.name == "fitted":
            fit = fitted_for(vehicle, offset=offset, clearance=clearance, kerb=kerb, parked=parked, sigma=bound)
            curve, length = fit.curve, fit.length
        (lim,) = curve_limits(vehicle, curve, offset=offset, clearance=clearance, kerb=kerb, length=length,
                              parked=parked)
        if lim.length is None or not math.isfinite(lim.length):
            continue  # the family cannot make this offset (two arcs: Y ≥ 2 R_min)
        gradient = peak_steer_gradient(curve, lim.length, offset, vehicle.wheelbase)[0]
        route = Route([Leg(ParallelTransfer(curve, lim.length, offset), reverse=True)])
        trajectory = plan_trajectory(route, vehicle, speed=TRAJECTORY_SPEED, accel=TRAJECTORY_ACCEL,
                                     steer_rate=math.radians(TRAJECTORY_STEER_RATE_DEG_S))
        if math.isfinite(bound):
            x_sigma = max(lim.length, steer_bounds_length(curve, offset, vehicle.wheelbase, vehicle.max_steer, bound))
            (at_sigma,) = curve_limits(vehicle, curve, offset=offset, clearance=clearance, kerb=kerb, length=x_sigma,
                                       parked=parked)
            gap_sigma = at_sigma.gap_min
        else:
            x_sigma, gap_sigma = lim.length, lim.gap_min
        rows.append(CurveRow(
            curve=curve,
            length=lim.length,
            gap_min=lim.gap_min,
            one_move_limit=lim.one_move_limit,
            peak_steer_deg=math.degrees(lim.peak_steer),
            peak_steer_gradient_deg_m=math.degrees(gradient),
            standstill_phases=curve.standstill_phases,
            continuous_in_motion=curve.steering_continuous_in_motion,
            park_time=trajectory.duration,
            length_at_sigma=x_sigma,
            gap_at_sigma=gap_sigma,
            # as park: the pose in the road must be clear of the parked line too (Y - Wp >= c)
            feasible=lim.feasible_somewhere and offset - (parked or vehicle).width >= clearance - 1e-9,
        ))
    return rows
