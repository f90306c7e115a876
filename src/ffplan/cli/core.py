"""Commands of the core: ``xmin``, ``path``, ``plot``, ``vehicles``."""

from __future__ import annotations

import math
import os

from enum import Enum
from pathlib import Path
from typing import Annotated, Optional

import typer

from ffplan import defaults
from ffplan.cli.app import app, fail
from ffplan.cli.options import (
    CurveName,
    CurveOrAll,
    JsonOpt,
    MaxSteerOpt,
    OffsetOpt,
    VehicleOpt,
    VehiclesDirOpt,
    curve_names,
    load_vehicle,
    output_file,
    picture_file,
    positive_length,
)
from ffplan.errors import EXIT_INFEASIBLE


@app.command(epilog="Example: ffplan xmin --vehicle truck --curve all --json")
def xmin(
    vehicle: VehicleOpt = defaults.VEHICLE,
    curve: Annotated[
        CurveOrAll, typer.Option("--curve", "-c", case_sensitive=False, help="Fitting curve, or all (every curve listed by --curve all).")
    ] = CurveOrAll.all,
    offset: OffsetOpt = None,
    max_steer: MaxSteerOpt = None,
    vehicles_dir: VehiclesDirOpt = None,
    json: JsonOpt = False,
) -> None:
    """Minimum transfer length X_min of each curve for a vehicle's steering limit (paper §4.2, eq. 19-23).

    X_min is the length at which the largest steering angle along the parallel
    transfer equals the limit: eq. 22 (cubic) and eq. 23 (cosine) in closed
    form, the exact threshold for the quintic. k1 = x/X is where the steering
    peaks, k2 = X_min/Y.
    """
    from ffplan.output import dumps_json
    from ffplan.steering import x_min_for

    car = load_vehicle(vehicle, vehicles_dir, offset=offset, max_steer_deg=max_steer)
    results = [x_min_for(car, _case_curve(car, name)) for name in curve_names(curve)]
    for r in results:
        if r.x_min is None or not math.isfinite(r.x_min):  # a family that cannot make this offset
            raise typer.BadParameter(
                f"the {r.curve.name} curve has no transfer at Y = {r.offset:g} m: it needs an offset below "
                f"2·R_min = {2 * car.r_min:.3f} m for {car.name}", param_hint="'--offset'")
    if json:
        typer.echo(dumps_json([r.as_dict() for r in results]))
        return
    from ffplan.output import console, fmt, table

    rows = [
        [
            r.curve.name,
            r.curve.x_min_equation.split(" ")[0],
            fmt(r.r_min),
            fmt(r.x_min),
            fmt(r.k1, 4),
            fmt(r.k2, 4),
            "continuous" if r.curve.continuous_steering else "set at standstill (eq. 8)",
        ]
        for r in results
    ]
    title = (
        f"X_min for {car.name}: L = {car.wheelbase:g} m, φmax = {car.max_steer_deg:g}°, "
        f"Y = {results[0].offset:g} m, R_min = {car.r_min:.3f} m"
    )
    console().print(
        table(
            title,
            [("curve", "left"), "eq.", "R_min [m]", "X_min [m]", "k1 = x/X", "k2 = X/Y", ("end steering", "left")],
            rows,
            caption="k1: where the steering peaks (0 = at both ends); steering at X_min equals the limit.",
        )
    )


@app.command(epilog="Example: ffplan path --curve quintic --length 6.5 --offset 2.4 -o path.csv")
def path(
    curve: Annotated[CurveName, typer.Option("--curve", "-c", case_sensitive=False, help="Fitting curve.")] = CurveName.quintic,
    length: Annotated[
        Optional[float],
        typer.Option("--length", "-x", metavar="X", callback=positive_length, help="Transfer length X, m (default: X_min of the curve; fitted: the length park drives, "
                                   "within the default steering gradient too)."),
    ] = None,
    offset: OffsetOpt = None,
    vehicle: VehicleOpt = defaults.VEHICLE,
    max_steer: MaxSteerOpt = None,
    step: Annotated[
        float, typer.Option("--step", metavar="DS", callback=positive_length,
                            help="Largest sample spacing along x, m: the samples are evenly spaced, both ends included.")
    ] = 0.1,
    output: Annotated[
        Optional[Path], typer.Option("--output", "-o", metavar="FILE", callback=output_file, readable=False,
                                     help="Write the CSV here (default: stdout).")
    ] = None,
    vehicles_dir: VehiclesDirOpt = None,
) -> None:
    """The sampled path of a parallel transfer as CSV: x, y, heading_deg, curvature, radius, steer_deg.

    Heading θ = atan y' (eq. 2), curvature κ = y''/(1+y'²)^1.5 (eq. 4), steering
    φ = atan(L·κ) (eq. 3, 5), for forward travel. If the path needs more
    steering than the vehicle has, the path is still written and the command
    says so on stderr and exits 1.
    """
    import numpy as np

    from ffplan.curves import ParallelTransfer
    from ffplan.output import write_csv
    from ffplan.steering import peak_steer, sample_path, x_min_for

    car = load_vehicle(vehicle, vehicles_dir, offset=offset, max_steer_deg=max_steer)
    fit = _case_curve(car, curve.value)
    limit = x_min_for(car, fit)
    if length is None and not math.isfinite(limit.x_min):
        raise fail(f"option --offset: the {fit.name} curve has no member at the offset {car.offset:g} m for "
                   f"{car.name} (two arcs need an offset below 2·R_min = {2 * car.r_min:.3f} m)")
    if length is None and fit.name == "fitted":
        # the length park drives: the shortest meeting both |φ| ≤ φmax and |dφ/ds| ≤ σ (the default σ)
        from ffplan.manoeuvres.fitting import fitted_for

        length = fitted_for(car).length
    transfer = ParallelTransfer(fit, limit.x_min if length is None else length, car.offset)
    if transfer.length / step > 1e6:
        raise fail(f"option --step: {step:g} m gives more than a million samples over {transfer.length:g} m; use a larger step")
    samples = sample_path(transfer, car.wheelbase, step)
    with np.errstate(divide="ignore"):
        radius = np.where(samples.curvature == 0.0, np.inf, 1.0 / samples.curvature)
    write_csv(
        {
            "x": samples.x,
            "y": samples.y,
            "heading_deg": np.degrees(samples.heading),
            "curvature": samples.curvature,
            "radius": radius,
            "steer_deg": np.degrees(samples.steer),
        },
        output,
    )
    peak = peak_steer(transfer, car.wheelbase)
    if peak.steer > car.max_steer * (1.0 + 1e-12):
        import sys

        sys.stderr.write(
            f"ffplan: infeasible: the {fit.name} path of length {transfer.length:.3f} m and offset "
            f"{transfer.offset:.3f} m needs {peak.steer_deg:.2f}° of steering at x = {peak.x:.3f} m; "
            f"{car.name} allows {car.max_steer_deg:g}° (X_min = {limit.x_min:.3f} m)\n"
        )
        raise typer.Exit(EXIT_INFEASIBLE)


def _case_curve(car, name: str):
    """The curve called ``name``; for ``fitted``, the member fitted to the vehicle's park (c = 0.05, default σ)."""
    from ffplan.curves import get_curve

    fit = get_curve(name)
    if fit.name == "fitted":
        from ffplan.manoeuvres.fitting import fitted_for

        return fitted_for(car).curve
    return fit


class PlotKind(str, Enum):
    curves = "curves"
    heading = "heading"
    steering = "steering"
    k1k2 = "k1k2"


@app.command(epilog="Example: ffplan plot steering --vehicle car --length 6 -o fig5.png")
def plot(
    kind: Annotated[PlotKind, typer.Argument(case_sensitive=False, help="curves (Fig. 3), heading (Fig. 4), steering (Fig. 5) or k1k2 (Fig. 7).")],
    output: Annotated[Path, typer.Option("--output", "-o", metavar="FILE", callback=picture_file, readable=False,
                                         help="Output file: .png, .svg or .pdf.")],
    vehicle: VehicleOpt = defaults.VEHICLE,
    length: Annotated[
        float, typer.Option("--length", "-x", metavar="X", callback=positive_length, help="Transfer length X, m (the paper's figures use 6).")
    ] = 6.0,
    offset: OffsetOpt = None,
    max_steer: MaxSteerOpt = None,
    vehicles_dir: VehiclesDirOpt = None,
) -> None:
    """Draw the paper's Figures 3, 4, 5 and 7 for a vehicle: the three curves, their heading, the steering they need, and eq. 20.

    The defaults reproduce the paper's figures: X = 6 m, Y = 2.4 m, L = 2.4 m (the car).

    These are the paper's figures of its three curves at one X, so plot takes no --curve; every curve (arcs and fitted too, each at its own X) is drawn by ffplan curves --png.
    """
    car = load_vehicle(vehicle, vehicles_dir, offset=offset, max_steer_deg=max_steer)
    from ffplan import plotting
    from ffplan.plotting import paper

    drawers = {
        PlotKind.curves: paper.plot_curves,
        PlotKind.heading: paper.plot_heading,
        PlotKind.steering: paper.plot_steering,
        PlotKind.k1k2: paper.plot_k1k2,
    }
    figure = plotting.new_figure()
    drawers[kind](car, length=length, ax=figure.gca())
    plotting.save_figure(figure, output)


vehicles_app = typer.Typer(
    help="List the vehicle profiles found, show one, or import a vehicle file of Autoware, CommonRoad or MATLAB.",
    invoke_without_command=True,
    no_args_is_help=False,
    context_settings={"help_option_names": ["-h", "--help"]},
)
app.add_typer(vehicles_app, name="vehicles")


def _safe(text: str) -> str:
    """Text from a profile for a rich table: terminal control characters escaped, rich markup shown literally."""
    from rich.markup import escape as markup_escape

    from ffplan.validation import escape

    return markup_escape(escape(text))


@vehicles_app.callback(invoke_without_command=True, epilog="Example: ffplan vehicles --vehicles-dir ./my-vehicles")
def vehicles_list(
    ctx: typer.Context,
    vehicles_dir: VehiclesDirOpt = None,
    json: JsonOpt = False,
) -> None:
    """List the vehicle profiles found: built-in, in --vehicles-dir or in $FFPLAN_VEHICLES."""
    if ctx.invoked_subcommand is not None:
        ctx.obj = {"vehicles_dir": vehicles_dir}
        return
    import sys

    from ffplan.output import console, dumps_json, fmt, table
    from ffplan.profiles import list_profiles

    found, errors = list_profiles(vehicles_dir)
    if errors:  # bad input like any other: one line naming the (first) file and field, nothing on stdout
        more = f" (and {len(errors) - 1} more invalid profile{'s' if len(errors) > 2 else ''})" if len(errors) > 1 else ""
        sys.stderr.write(f"ffplan: error: {errors[0]}{more}\n")
        raise typer.Exit(2)
    if json:
        typer.echo(dumps_json([v.as_dict() for v in found]))
    else:
        rows = [
            [
                _safe(v.name),
                _safe(v.source),
                fmt(v.width, 2),
                fmt(v.wheelbase, 2),
                fmt(v.front_overhang, 2),
                fmt(v.rear_overhang, 2),
                fmt(v.length, 2),
                fmt(v.max_steer_deg, 1),
                fmt(v.r_min),
                fmt(v.offset, 2),
            ]
            for v in found
        ]
        console().print(
            table(
                "Vehicle profiles",
                [("name", "left"), ("source", "left"), "W", "L", "TF", "TB", "TL", "φmax [°]", "R_min", "Y"],
                rows,
                caption="Lengths in metres; R_min = L / tan φmax.",
            )
        )


@vehicles_app.command("show", epilog="Example: ffplan vehicles show truck --json")
def vehicles_show(
    ctx: typer.Context,
    name: Annotated[str, typer.Argument(metavar="NAME|FILE", help="Profile name or YAML file.")],
    vehicles_dir: VehiclesDirOpt = None,
    json: JsonOpt = False,
) -> None:
    """Print one vehicle profile with its derived quantities."""
    from ffplan.output import console, dumps_json, fmt, table

    parent_dir = (ctx.obj or {}).get("vehicles_dir")
    car = load_vehicle(name, vehicles_dir or parent_dir, option="NAME")
    imported = _imported(name, car)
    if json:
        typer.echo(dumps_json(car.as_dict() if imported is None else {**car.as_dict(), "import": imported.as_dict()}))
        return
    rows = [
        ["description", _safe(car.description) or "—", ""],
        ["source", _safe(car.source), ""],
        ["width", fmt(car.width), "W, m"],
        ["front_overhang", fmt(car.front_overhang), "TF, m"],
        ["wheelbase", fmt(car.wheelbase), "L, m"],
        ["rear_overhang", fmt(car.rear_overhang), "TB, m"],
        ["length", fmt(car.length), "TL = TF + L + TB, m"],
        ["max_steer_deg", fmt(car.max_steer_deg, 2), "φmax, degrees"],
        ["offset", fmt(car.offset), "default lateral offset Y, m"],
        ["track", fmt(car.track_width), "rear track, m" + (" (= width: not given)" if car.track is None else "")],
        ["r_min", fmt(car.r_min), "R_min = L / tan φmax, m (eq. 3)"],
    ]
    if imported is None:
        console().print(table(f"Vehicle {car.name}", [("field", "left"), "value", ("meaning", "left")], rows))
        return
    for row in rows:
        row.append(imported.notes.get(row[0], "derived" if row[0] in ("length", "r_min") else ""))
    console().print(table(
        f"Vehicle {car.name}, mapped from {imported.format_name}",
        [("field", "left"), "value", ("meaning", "left"), ("where the value comes from", "left")], rows,
        caption=f"Defaulted or assumed (not in the file): {', '.join(imported.defaulted)}. "
                + "".join(f"Ignored: {part}, {why}. " for part, why in imported.ignored)
                + "Lengths in metres, angles in degrees"
                + (" (the file's radians converted)." if imported.format != "matlab" else "."),
    ))


def _imported(spec: str, car):  # -> ffplan.formats.Imported | None
    """How a foreign vehicle file (Autoware, CommonRoad, MATLAB) was mapped, or None for a profile."""
    if car.source == "built-in" or not car.source:
        return None
    from ffplan.profiles import import_file

    return import_file(car.source)[1]


@vehicles_app.command("import", epilog="Example: ffplan vehicles import vehicle_info.param.yaml --name ego -o ego.yaml")
def vehicles_import(
    file: Annotated[Path, typer.Argument(metavar="FILE", readable=False, help="An Autoware vehicle_info.param.yaml, a CommonRoad "
                                         "vehicle parameter YAML, a MATLAB vehicleDimensions table (YAML or JSON) or a "
                                         "script with a literal vehicleDimensions(...) call, "
                                         "or an ffplan profile.")],
    name: Annotated[Optional[str], typer.Option("--name", metavar="N",
                                                help="Profile name (default: the name of the -o file, else of FILE, without extension).")] = None,
    output: Annotated[Optional[Path], typer.Option("--output", "-o", metavar="PROFILE.yaml", callback=output_file, readable=False,
                                                   help="Write the profile here (default: stdout).")] = None,
) -> None:
    """Write a vehicle file of another tool as an ffplan profile (YAML), each value commented with its origin.

    The profile loads back to the same vehicle. Defaults: the name from the file name, the transfer offset 1.5 × the width; CommonRoad's overhangs are assumed equal, (l − a − b) / 2; a MATLAB vehicleDimensions table has no steering limit: 40°.
    """
    from ffplan.errors import OptionError, ProfileError
    from ffplan.formats import profile_text
    from ffplan.output import write_text
    from ffplan.profiles import import_file

    from ffplan.validation import show_path

    try:
        kind = "directory" if file.is_dir() else "file" if file.exists() else None
    except OSError as exc:
        raise fail(f"argument FILE: cannot read {show_path(file)} ({exc.strerror or exc})") from None
    if kind is None:
        raise fail(f"argument FILE: no such file {show_path(file)}")
    if kind == "directory":
        raise fail(f"argument FILE: {show_path(file)} is a directory; give a vehicle file")
    if output is not None and str(output) != "-" and output.exists() and os.path.samefile(file, output):
        raise OptionError("--output", f"{show_path(output)} is the input file {show_path(file)}; the profile would "
                                      "replace it: write it to another file")
    option, note = "--name", None
    if name is None and output is not None and str(output) != "-":  # a profile is found by its file name: <name>.yaml
        name, option, note = output.stem, "--output", "from the --output file name (profiles are found as <name>.yaml)"
    try:
        car, imported = import_file(file, name=name, name_note=note)
    except ProfileError as exc:
        if name is not None and exc.field == "name":
            raise OptionError(option, exc.message) from None
        raise
    write_text(profile_text(car, imported, file.name), output)
