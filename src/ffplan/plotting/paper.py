"""The paper's figures: Fig. 3 (the curves), Fig. 4 (heading), Fig. 5 (steering), Fig. 7 (eq. 20)."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from ffplan.curves import CURVES, ParallelTransfer, curve_colour, paper_curves, quintic_k2_of_k1
from ffplan.steering import curvature, heading, x_min_for
from ffplan.vehicle import Vehicle

from ffplan.plotting import axes_or_new as _axes

__all__ = ["plot_curves", "plot_heading", "plot_steering", "plot_k1k2"]

_SAMPLES = 601


def _transfers(vehicle: Vehicle, length: float) -> list[ParallelTransfer]:
    return [ParallelTransfer(curve, length, vehicle.offset) for curve in paper_curves()]


def _label(transfer: ParallelTransfer) -> str:
    return f"{transfer.curve.name} (eq. {transfer.curve.equation})"


def _params(vehicle: Vehicle, length: float) -> str:
    return f"{vehicle.name}: X = {length:g} m, Y = {vehicle.offset:g} m, L = {vehicle.wheelbase:g} m"


def plot_curves(vehicle: Vehicle, *, length: float, ax: Any = None) -> list[Any]:
    """Fig. 3: the three parallel-transfer curves y(x)."""
    ax = _axes(ax)
    lines = []
    for transfer in _transfers(vehicle, length):
        x = np.linspace(0.0, length, _SAMPLES)
        (line,) = ax.plot(x, transfer.y(x), color=curve_colour(transfer.curve), label=_label(transfer))
        lines.append(line)
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_title(f"Parallel transfer curves — {_params(vehicle, length)}")
    ax.set_aspect("equal", adjustable="datalim")
    ax.grid(True, alpha=0.3)
    ax.legend()
    return lines


def plot_heading(vehicle: Vehicle, *, length: float, ax: Any = None) -> list[Any]:
    """Fig. 4: heading θ = atan y' along the three curves (eq. 2)."""
    ax = _axes(ax)
    lines = []
    for transfer in _transfers(vehicle, length):
        x = np.linspace(0.0, length, _SAMPLES)
        (line,) = ax.plot(x, np.degrees(heading(transfer, x)), color=curve_colour(transfer.curve), label=_label(transfer))
        lines.append(line)
    ax.set_xlabel("x [m]")
    ax.set_ylabel("heading θ [deg]")
    ax.set_title(f"Heading along the curves — {_params(vehicle, length)}")
    ax.grid(True, alpha=0.3)
    ax.legend()
    return lines


def plot_steering(vehicle: Vehicle, *, length: float, ax: Any = None) -> list[Any]:
    """Fig. 5: steering φ = atan(L·κ) needed along the three curves (eq. 3-5), with the limit."""
    ax = _axes(ax)
    lines = []
    for transfer in _transfers(vehicle, length):
        x = np.linspace(0.0, length, _SAMPLES)
        steer = np.degrees(np.arctan(vehicle.wheelbase * curvature(transfer, x)))
        xm = x_min_for(vehicle, transfer.curve).x_min
        verdict = "feasible" if length >= xm * (1 - 1e-12) else f"exceeds limit, X_min = {xm:.2f} m"
        (line,) = ax.plot(x, steer, color=curve_colour(transfer.curve), label=f"{_label(transfer)}: {verdict}")
        lines.append(line)
    for sign in (1.0, -1.0):
        lines.append(ax.axhline(sign * vehicle.max_steer_deg, color="k", linestyle="--", linewidth=0.8))
    lines[-1].set_label(f"steering limit ±{vehicle.max_steer_deg:g}°")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("steering angle φ [deg]")
    ax.set_title(f"Steering needed — {_params(vehicle, length)}")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize="small")
    return lines


def plot_k1k2(vehicle: Vehicle, *, length: float | None = None, ax: Any = None) -> list[Any]:
    """Fig. 7: eq. 20, where along the quintic the steering peaks (k1 = x/X) against k2 = X/Y.

    Marks the vehicle's X_min point, and the point of the given length.
    """
    ax = _axes(ax)
    u0 = (3.0 - math.sqrt(3.0)) / 6.0
    k1 = np.linspace(0.0, u0 - 1e-4, 800)
    k2 = quintic_k2_of_k1(k1)
    drawn = [
        ax.plot(k1, k2, color=curve_colour("quintic"), label="eq. 20")[0],
        ax.plot(1.0 - k1, k2, color=curve_colour("quintic"))[0],
    ]
    limit = x_min_for(vehicle, "quintic")
    drawn.append(
        ax.plot(
            [limit.k1, 1 - limit.k1], [limit.k2, limit.k2], "o", color="tab:red",
            label=f"{vehicle.name} at X_min = {limit.x_min:.3f} m: k1 = {limit.k1:.4f}, k2 = {limit.k2:.4f}",
        )[0]
    )
    if length is not None:
        r = vehicle.offset / length
        at = float(CURVES["quintic"].peak_u(r))
        drawn.append(ax.plot([at, 1 - at], [1 / r, 1 / r], "s", color="tab:gray", label=f"X = {length:g} m: k1 = {at:.4f}")[0])
    ax.set_xlim(0.0, 1.0)
    ax.set_ylim(0.0, max(6.0, 1.5 * limit.k2))
    ax.set_xlabel("k1 = x / X (where the steering peaks)")
    ax.set_ylabel("k2 = X / Y")
    ax.set_title(f"Quintic: peak steering position, eq. 20 — {vehicle.name}, Y = {vehicle.offset:g} m")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize="small", loc="upper center")
    return drawn
