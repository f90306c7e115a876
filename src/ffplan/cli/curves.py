"""``ffplan curves``: every registered curve for one vehicle's park, side by side (space against smoothness)."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Annotated, Optional

import typer

from ffplan.cli.app import app
from ffplan.cli.options import (
    JsonOpt,
    MaxSteerGradientOpt,
    OffsetOpt,
    VehicleOpt,
    VehiclesDirOpt,
    load_vehicle,
    non_negative_length,
    picture_file,
    sigma_of,
)


@app.command(epilog="Example: ffplan curves --vehicle robot --max-steer-gradient inf --png curves.png")
def curves(
    vehicle: VehicleOpt = "car",
    offset: OffsetOpt = None,
    clearance: Annotated[float, typer.Option("--clearance", metavar="C", callback=non_negative_length,
                                             help="Clearance kept to both parked cars (and the kerb), m.")] = 0.05,
    kerb: Annotated[Optional[float], typer.Option("--kerb", metavar="D", callback=non_negative_length,
                                                  help="A kerb D m beyond the parked line (default: none), m.")] = None,
    max_steer_gradient: MaxSteerGradientOpt = None,
    png: Annotated[Optional[Path], typer.Option("--png", metavar="FILE", callback=picture_file, readable=False,
                                                help="Draw the paths, the steering along x and the gaps (.png, .svg or .pdf).")] = None,
    vehicles_dir: VehiclesDirOpt = None,
    json: JsonOpt = False,
) -> None:
    """Every curve's reverse park for a vehicle: X, gap_min, % above the one-move limit, steering, smoothness, time.

    One row per registered curve: the transfer length X, the smallest gap
    (whole footprint, the clearance to both cars), how far that is above the
    one-move limit, the peak steering and steering gradient |dφ/ds|, the
    standstill steering phases, whether the steering is continuous in motion,
    the time to drive the park (1 m/s, 0.5 m/s², 30 °/s), and the gap of the
    curve lengthened until its |dφ/ds| meets the bound σ (--max-steer-gradient).
    """
    from ffplan.curve_report import compare_curves

    car = load_vehicle(vehicle, vehicles_dir, offset=offset)
    sigma = sigma_of(max_steer_gradient)
    rows = compare_curves(car, offset=car.offset, clearance=clearance, kerb=kerb, sigma=sigma)
    if png is not None:
        from ffplan import plotting
        from ffplan.plotting.curves import plot_curve_comparison

        sigma_label = "none" if sigma is not None and math.isinf(sigma) else f"{max_steer_gradient or 30:g} °/m"
        plotting.save_figure(plot_curve_comparison(rows, car, car.offset, clearance, sigma_label), png)
    if json:
        from ffplan.output import dumps_json

        typer.echo(dumps_json([r.as_dict() for r in rows]))
        return
    from ffplan.output import console, fmt, table

    bound = "none" if sigma is not None and math.isinf(sigma) else f"{max_steer_gradient or 30:g} °/m"
    body = [
        [
            r.curve.name,
            fmt(r.length),
            fmt(r.gap_min) + ("" if r.feasible else " ✗"),
            f"{r.above_limit_percent + 0.0 if abs(r.above_limit_percent) >= 0.05 else 0.0:+.1f}",  # no "-0.0"
            f"{r.peak_steer_deg:.1f}",
            f"{r.peak_steer_gradient_deg_m:.0f}",
            str(r.standstill_phases),
            "yes" if r.continuous_in_motion else "no",
            f"{r.park_time:.1f}",
            fmt(r.gap_at_sigma),
        ]
        for r in rows
    ]
    title = (f"Curves for {car.name}: Y = {car.offset:g} m, clearance {clearance:g} m, one-move limit "
             f"{rows[0].one_move_limit:.3f} m, σ = {bound}" if rows else f"Curves for {car.name}")
    out = console()
    from ffplan.curves import CURVES

    refused = [r.curve.name for r in rows if not r.feasible]
    notes = [f"✗ parks at no gap here (the kerb, the clearance or the offset; see park --curve {refused[0]}): "
             + ", ".join(refused)] if refused else []
    shown = {r.curve.name for r in rows} | {"fitted"}  # the fitted row carries its fitted shape's name
    missing = [name for name in CURVES if name not in shown]
    if missing:
        why = f"; two arcs need Y below 2·R_min = {2 * car.r_min:.3f} m" if "arcs" in missing else ""
        notes.append(f"not shown: {', '.join(missing)} (no transfer of that family at Y = {car.offset:g} m{why})")
    caption = "; ".join(notes) if notes else None
    out.print(table(title, ["curve", "X", "gap_min", "% above limit", "φ peak [°]", "|dφ/ds| peak [°/m]",
                            "standstill phases", "continuous in motion", "park time [s]", "gap at σ"], body,
                    caption=caption))
