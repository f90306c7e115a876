"""Commands of reverse parking and moving off (paper §4.3): ``park``, ``moveoff``, ``table``."""

import math
import sys
from pathlib import Path
from typing import Annotated, Any, Optional

import typer

from ffplan import defaults
from ffplan.cli.animate import DEFAULT_PLAYBACK, GifOpt, PlaybackOpt, write_animation
from ffplan.cli.app import app
from ffplan.cli.motion import (
    DEFAULT_ACCEL,
    DEFAULT_SPEED,
    DEFAULT_STEER_RATE_DEG_S,
    AccelOpt,
    SpeedOpt,
    SteerRateOpt,
    TrajectoryOpt,
    motion_table,
    write_trajectory,
)
from ffplan.cli.options import (
    JsonOpt,
    MaxSteerOpt,
    OffsetOpt,
    VehicleOpt,
    VehiclesDirOpt,
    finite_length,
    load_vehicle,
    non_negative_length,
    output_file,
    MaxSteerGradientOpt,
    curve_enum,
    picture_file,
    sigma_of,
    positive_length,
)
from ffplan.errors import EXIT_INFEASIBLE


#: ``--curve`` of park: auto (the paper's curves, best gap) or any registered curve.
ParkCurve = curve_enum("ParkCurve", first=("auto",))


ClearanceOpt = Annotated[
    float,
    typer.Option("--clearance", metavar="C", callback=non_negative_length,
                 help="Clearance kept to every obstacle (car 1, car 2, the kerb) throughout, m (eq. 29 uses 0.05)."),
]
KerbOpt = Annotated[
    Optional[float],
    typer.Option("--kerb", metavar="D", callback=non_negative_length,
                 help="A kerb D m beyond the parked cars' kerb-side edge (default: no kerb), m."),
]
ParkedOpt = Annotated[
    Optional[str],
    typer.Option("--parked-vehicle", metavar="NAME|FILE", help="Profile of the parked cars (default: the same as --vehicle)."),
]
LengthOpt = Annotated[
    Optional[float],
    typer.Option("--length", "-x", metavar="X", callback=positive_length,
                 help="Transfer length X, m (default: X_min, or longer where that needs a shorter gap or clears the kerb)."),
]
CsvOpt = Annotated[Optional[Path], typer.Option(
    "--csv", metavar="FILE", callback=output_file, readable=False,
    help="Write the path samples as CSV: leg, gear, s, x, y, heading_deg, curvature, steer_deg and the x, y of the six traced points; '-': stdout, the table then on stderr.")]
PngOpt = Annotated[Optional[Path], typer.Option("--png", metavar="FILE", callback=picture_file, readable=False,
                                                help="Draw the footprint sweep (.png, .svg or .pdf).")]
StepOpt = Annotated[float, typer.Option("--step", metavar="DS", callback=positive_length, help="CSV sample spacing along x, m.")]


def _vehicles(vehicle: str, parked: Optional[str], vehicles_dir: Optional[Path], offset, max_steer):
    car = load_vehicle(vehicle, vehicles_dir, max_steer_deg=max_steer)
    other = car if parked is None else load_vehicle(parked, vehicles_dir, option="--parked-vehicle")
    return car, other, offset


def _write_outputs(plan: Any, csv: Optional[Path], png: Optional[Path], step: float, title: str) -> None:
    if csv is not None:
        from ffplan.output import route_columns, write_csv

        write_csv(route_columns(plan.route, plan.vehicle, step), csv)
    if png is not None:
        from ffplan import plotting
        from ffplan.plotting.parking import plot_scene

        figure = plotting.new_figure(9.0, 5.5)
        if getattr(plan, "multi", None) is not None:
            from ffplan.plotting.tight import plot_moves

            plot_moves(plan.multi, title=title, ax=figure.gca())
        else:
            plot_scene(plan, title=title, ax=figure.gca())
        plotting.save_figure(figure, png)


def _exit_if_infeasible(plan: Any) -> None:
    """An infeasible plan is an answer: the reason also goes to stderr, and the exit code is 1."""
    if not plan.feasible:
        sys.stderr.write(f"ffplan: infeasible: {plan.reason}\n")
        raise typer.Exit(EXIT_INFEASIBLE)


def _verdict(plan: Any) -> str:
    return ("[bold green]feasible[/]" if plan.feasible else "[bold red]infeasible[/]") + f": {plan.reason}"


def _fmt(value: Optional[float], digits: int = 3) -> str:
    from ffplan.output import fmt

    return fmt(value, digits)


def _limits_table(plan: Any, gap_label: str):
    from ffplan.output import table

    rows = []
    for lim in plan.limits:
        corner = lim.corner_test_binding
        rows.append([
            lim.curve.name + (" *" if lim.curve is plan.curve else ""),
            _fmt(lim.length),
            _fmt(math.degrees(lim.peak_steer), 1),
            _fmt(lim.start_offset_max),
            _fmt(lim.start_offset_max_contact),
            _fmt(lim.start_offset_max_corner) + ("" if corner in (None, True) else " ≠"),
            _fmt(lim.gap_min),
            _fmt(lim.exit_gap_min),
            _fmt(lim.one_move_limit),
            _fmt(lim.kerb_swing),
            _fmt(lim.road_sweep),
            "yes" if lim.feasible_somewhere else ("steering" if not lim.steer_ok else "kerb"),
        ])
    return table(
        f"Limits of each curve (clearance c = {plan.clearance:g} m)",
        [("curve", "left"), "X", "φ peak [°]", "Δx1_max(c)", "Δx1_max(0)", "corner P-Q", "Δx2_min(c)",
         "Δx3_min(c)", "one-move", "kerb swing", "road sweep", ("usable", "left")],
        rows,
        caption=(f"Metres. Δx1_max(0): exact whole-footprint limit without clearance; corner P-Q: the paper's "
                 f"eq. 27-28 (≠: differs from the exact limit by more than 1 mm). one-move: best gap of any single "
                 f"reverse move with the same steering limit (Choi, Boussard and d'Andréa-Novel, IFAC 2011). * chosen for {gap_label}."),
    )


def _window(plan: Any) -> str:
    low, high = plan.start_window
    if low <= high:
        return f"feasible from {low:.3f} to {high:.3f} m"
    return f"no feasible start: car 2 needs ≥ {low:.3f} m, car 1 allows ≤ {high:.3f} m"


def _park_title(plan: Any) -> str:
    verdict = "feasible" if plan.feasible else "INFEASIBLE"
    if getattr(plan, "multi", None) is not None:
        return f"{plan.vehicle.name} parks into a {plan.gap:.2f} m gap in {plan.multi.moves} moves — {verdict}"
    return (f"{plan.vehicle.name} parks into a {plan.gap:.2f} m gap: {plan.curve.name}, X = {plan.length:.2f} m, "
            f"start Δx1 = {plan.start_offset:.2f} m — {verdict}")


def _one_move_only(ctx: typer.Context, max_moves: int, given: dict[str, object], rule: str) -> None:
    """Exit 2 when ``--max-moves N`` (N > 1, given on the command line) meets an option under which one move
    only is planned (``given``: the option as written → its value, None when not given): the two contradict."""
    source = ctx.get_parameter_source("max_moves")
    if max_moves <= 1 or source is None or source.name != "COMMANDLINE":
        return
    clash = [f"{option} {value}" for option, value in given.items() if value is not None]
    if clash:
        from ffplan.errors import OptionError

        raise OptionError("--max-moves", f"several moves are planned only {rule}; with {clash[0]} one move is "
                                         f"planned: drop --max-moves {max_moves} or {clash[0].split()[0]}")


def park(
    ctx: typer.Context,
    gap: Annotated[float, typer.Option("--gap", "-g", metavar="G", callback=positive_length,
                                       help="Length of the space Δx2, from car 1's rear to car 2's front, m.")],
    vehicle: VehicleOpt = defaults.VEHICLE,
    curve: Annotated[ParkCurve, typer.Option("--curve", "-c", case_sensitive=False,
                                             help="auto: the usable curve needing the shortest gap (continuous steering on ties).")] = ParkCurve(defaults.PARK_CURVE),
    offset: OffsetOpt = None,
    start: Annotated[Optional[float], typer.Option("--start", metavar="DX1", callback=finite_length,
                                                   help="Start offset Δx1: car 1's rear edge ahead of the rear axle at the start, m (default: middle of the feasible window).")] = None,
    length: LengthOpt = None,
    clearance: ClearanceOpt = defaults.CLEARANCE,
    kerb: KerbOpt = None,
    parked_vehicle: ParkedOpt = None,
    max_steer: MaxSteerOpt = None,
    max_steer_gradient: MaxSteerGradientOpt = None,
    csv: CsvOpt = None,
    png: PngOpt = None,
    gif: GifOpt = None,
    playback: PlaybackOpt = DEFAULT_PLAYBACK,
    step: StepOpt = defaults.PATH_STEP,
    speed: SpeedOpt = DEFAULT_SPEED,
    accel: AccelOpt = DEFAULT_ACCEL,
    steer_rate: SteerRateOpt = DEFAULT_STEER_RATE_DEG_S,
    trajectory: TrajectoryOpt = None,
    vehicles_dir: VehiclesDirOpt = None,
    json: JsonOpt = False,
    max_moves: Annotated[int, typer.Option("--max-moves", min=1, max=99, metavar="N",
                                           help="Most moves (changes of gear + 1) allowed; 1: the one-move park with the fitted curves only (--curve).")] = defaults.MAX_MOVES,
    tolerance: Annotated[Optional[str], typer.Option("--tolerance", metavar="LAT,DEG",
                                                     help="Largest final lateral error (m) and heading error (°) of a multi-move park (default 0.01,0.5).")] = None,
) -> None:
    """Reverse parking between two parked cars (paper §4.3, Fig. 8): can it park, from where, with which curve.

    Where one move does not fit, the fewest moves (forward and reverse inside the gap, up to --max-moves)
    are planned; one row per move is added to the table.

    The whole footprint is checked against both parked cars (and the kerb)
    with one clearance kept throughout; the paper's corner test (eq. 27-28)
    is reported beside the exact limit. Exit 0 feasible, 1 infeasible (the
    reason in numbers), 2 bad input.
    """
    from ffplan.cli.tight import parse_tolerance
    from ffplan.manoeuvres.moves import plan_park_moves

    _one_move_only(ctx, max_moves, {"--curve": None if curve.value == "auto" else curve.value, "--start": start,
                                    "--length": length}, "with --curve auto and without --start or --length")
    car, parked, offset = _vehicles(vehicle, parked_vehicle, vehicles_dir, offset, max_steer)
    plan = plan_park_moves(car, gap, curve=curve.value, offset=offset, start=start, length=length,
                           clearance=clearance, kerb=kerb, parked=parked, max_moves=max_moves,
                           tolerance=parse_tolerance(tolerance),
                           max_steer_gradient=sigma_of(max_steer_gradient)).with_motion(speed, accel, steer_rate)
    motion = plan.motion
    write_trajectory(plan.trajectory, trajectory)
    _write_outputs(plan, csv, png, step, _park_title(plan))
    if gif is not None:
        write_animation("park", plan, plan.trajectory, gif, playback, _park_title(plan))
    if json:
        from ffplan.output import dumps_json

        typer.echo(dumps_json(plan.as_dict()))
    else:
        from ffplan.output import console, table

        out = console()
        out.print(_verdict(plan))
        cl = plan.clearances.by_name
        rows = [
            ["vehicle", f"{car.name} (L {car.wheelbase:g}, W {car.width:g}, TF {car.front_overhang:g}, TB {car.rear_overhang:g}, φmax {car.max_steer_deg:g}°)"],
            ["parked cars", f"{parked.name} ({parked.length:g} × {parked.width:g} m)"],
            ["gap Δx2", f"{gap:.3f} m (needs {plan.chosen.gap_min:.3f} m with {plan.curve.name}; one-move limit {plan.chosen.one_move_limit:.3f} m)"],
            ["curve, length X", f"{plan.curve.name}, X = {plan.length:.3f} m (X_min {plan.chosen.x_min:.3f} m, peak steering {math.degrees(plan.chosen.peak_steer):.1f}°)"],
            ["offset Y", f"{plan.offset:.3f} m"],
            ["start Δx1", f"{plan.start_offset:.3f} m ({_window(plan)}; paper's corner test allows ≤ {_fmt(plan.chosen.start_offset_max_corner)} m)"],
            ["clearance car 1 / car 2", f"{_fmt(cl.get('car1'))} / {_fmt(cl.get('car2'))} m (required {clearance:g} m)"],
            ["clearance kerb", "no kerb" if kerb is None else f"{_fmt(cl.get('kerb'))} m (kerb {kerb:g} m beyond the parked line)"],
            ["road sweep / kerb swing", f"{plan.chosen.road_sweep:.3f} / {plan.chosen.kerb_swing:.3f} m"],
        ]
        multi = getattr(plan, "multi", None)
        if multi is not None:  # what was driven, not the one-move curve that did not fit
            from ffplan.cli.tight import multi_rows

            rows = multi_rows(rows, plan, multi, one_move=f"{plan.curve.name}, X = {plan.length:.3f} m")
        out.print(table("Plan", [("", "left"), ("", "left")], rows, show_header=False))
        if multi is not None:
            from ffplan.cli.tight import moves_table

            out.print(moves_table(multi))
        out.print(_limits_table(plan, f"a {gap:g} m gap"))
        out.print(motion_table(motion, "Trajectory (eq. 7)"))
    _exit_if_infeasible(plan)


#: ``--curve`` of moveoff: any registered curve, or auto.
MoveOffCurve = curve_enum("MoveOffCurve", last=("auto",))


def moveoff(
    ctx: typer.Context,
    vehicle: VehicleOpt = defaults.VEHICLE,
    space_ahead: Annotated[Optional[float], typer.Option("--space-ahead", metavar="D", callback=positive_length,
                                                         help="Space from the vehicle's front to the rear of the car ahead, m (default: report the space needed).")] = None,
    space_behind: Annotated[Optional[float], typer.Option("--space-behind", metavar="B", callback=non_negative_length,
                                                          help="Space from the vehicle's rear to a car behind, m (default: no car behind).")] = None,
    curve: Annotated[MoveOffCurve, typer.Option("--curve", "-c", case_sensitive=False,
                                                help="Fitting curve; quintic by default for the continuous steering that moving off needs (§4.3).")] = MoveOffCurve(defaults.MOVEOFF_CURVE),
    offset: OffsetOpt = None,
    length: LengthOpt = None,
    clearance: ClearanceOpt = defaults.CLEARANCE,
    kerb: KerbOpt = None,
    parked_vehicle: ParkedOpt = None,
    max_steer: MaxSteerOpt = None,
    max_steer_gradient: MaxSteerGradientOpt = None,
    csv: CsvOpt = None,
    png: PngOpt = None,
    gif: GifOpt = None,
    playback: PlaybackOpt = DEFAULT_PLAYBACK,
    step: StepOpt = defaults.PATH_STEP,
    speed: SpeedOpt = DEFAULT_SPEED,
    accel: AccelOpt = DEFAULT_ACCEL,
    steer_rate: SteerRateOpt = DEFAULT_STEER_RATE_DEG_S,
    trajectory: TrajectoryOpt = None,
    vehicles_dir: VehiclesDirOpt = None,
    json: JsonOpt = False,
    max_moves: Annotated[int, typer.Option("--max-moves", min=1, max=99, metavar="N",
                                           help="Most moves allowed with a car behind (--space-behind); 1: one move only.")] = defaults.MAX_MOVES,
    tolerance: Annotated[Optional[str], typer.Option("--tolerance", metavar="LAT,DEG",
                                                     help="Largest final lateral error (m) and heading error (°) of a multi-move exit (default 0.01,0.5).")] = None,
) -> None:
    """Moving off forwards from behind a parked car (paper Fig. 12): the space ahead it needs (Δx3_min, eq. 32).

    With a car behind and too little space for one move, the fewest moves (the park reversed in time).

    The same exact footprint analysis as ``park``, run forwards out of the
    space. Frame: origin at the rear axle at the start, x forwards, y towards
    the road. Exit 0 feasible, 1 infeasible, 2 bad input.
    """
    from ffplan.cli.tight import parse_tolerance
    from ffplan.manoeuvres.moves import plan_moveoff_moves

    _one_move_only(ctx, max_moves, {"--length": length}, "without --length")
    car, parked, offset = _vehicles(vehicle, parked_vehicle, vehicles_dir, offset, max_steer)
    plan = plan_moveoff_moves(car, space_ahead=space_ahead, space_behind=space_behind, curve=curve.value,
                              offset=offset, length=length, clearance=clearance, kerb=kerb, parked=parked,
                              max_moves=max_moves, tolerance=parse_tolerance(tolerance),
                              max_steer_gradient=sigma_of(max_steer_gradient)).with_motion(speed, accel, steer_rate)
    motion = plan.motion
    write_trajectory(plan.trajectory, trajectory)
    verdict = "feasible" if plan.feasible else "INFEASIBLE"
    ahead = f"{space_ahead:.2f} m ahead" if space_ahead is not None else f"needs {plan.chosen.exit_gap_min:.2f} m ahead"
    title = f"{car.name} moves off ({ahead}): {plan.curve.name}, X = {plan.length:.2f} m — {verdict}"
    if getattr(plan, "multi", None) is not None:
        title = f"{car.name} moves off ({ahead}, {space_behind:.2f} m behind) in {plan.multi.moves} moves — {verdict}"
    _write_outputs(plan, csv, png, step, title)
    if gif is not None:
        write_animation("moveoff", plan, plan.trajectory, gif, playback, title)
    if json:
        from ffplan.output import dumps_json

        typer.echo(dumps_json(plan.as_dict()))
    else:
        from ffplan.output import console, table

        out = console()
        out.print(_verdict(plan))
        cl = plan.clearances.by_name
        rows = [
            ["vehicle", car.name],
            ["space ahead", "not given" if space_ahead is None else f"{space_ahead:.3f} m"],
            ["space needed Δx3_min", f"{plan.chosen.exit_gap_min:.3f} m with {plan.curve.name} (paper's corner test: "
                                     f"{_fmt(plan.as_dict()['exit_gap_min_corner'])} m)"],
            ["curve, length X", f"{plan.curve.name}, X = {plan.length:.3f} m (X_min {plan.chosen.x_min:.3f} m)"],
            ["offset Y", f"{plan.offset:.3f} m"],
            ["clearance ahead / behind", f"{_fmt(cl.get('car_ahead'))} / {_fmt(cl.get('car_behind'))} m (required {clearance:g} m)"],
            ["clearance kerb", "no kerb" if kerb is None else f"{_fmt(cl.get('kerb'))} m"],
            ["road sweep / kerb swing", f"{plan.chosen.road_sweep:.3f} / {plan.chosen.kerb_swing:.3f} m"],
        ]
        multi = getattr(plan, "multi", None)
        if multi is not None:  # what was driven, not the one-move curve that did not fit
            from ffplan.cli.tight import multi_rows

            rows = multi_rows(rows, plan, multi, one_move=f"{plan.curve.name}, X = {plan.length:.3f} m")
        out.print(table("Plan", [("", "left"), ("", "left")], rows, show_header=False))
        if multi is not None:
            from ffplan.cli.tight import moves_table

            out.print(moves_table(multi))
        out.print(_limits_table(plan, "moving off"))
        out.print(motion_table(motion, "Trajectory (eq. 7)"))
    _exit_if_infeasible(plan)


@app.command("table", epilog="Example: ffplan table --clearance 0.05 --json")
def table_command(
    clearance: Annotated[float, typer.Option("--clearance", metavar="C", callback=non_negative_length,
                                             help="Clearance kept to both parked cars, m (default 0: the geometric limits, as the paper prints them).")] = 0.0,
    json: JsonOpt = False,
    csv: Annotated[Optional[Path], typer.Option("--csv", metavar="FILE", callback=output_file, readable=False, help="Write the table as CSV ('-' for stdout).")] = None,
) -> None:
    """The paper's Table I recomputed exactly for the built-in vehicles, beside the printed values.

    R_min, Y, X_min, Δx1_max, Δx2_min and Δx3_min at X = X_min for each
    vehicle and curve, the printed value and the difference; differences
    beyond the printed rounding are flagged.
    """
    from ffplan.paper import TABLE_ONE_NOTES
    from ffplan.table import COLUMNS, table_one

    rows = table_one(clearance)
    if json:
        from ffplan.output import dumps_json

        typer.echo(dumps_json([r.as_dict() for r in rows]))
    if csv is not None:
        from ffplan.output import write_csv

        columns: dict[str, list] = {"vehicle": [r.vehicle for r in rows], "curve": [r.curve for r in rows],
                                    "clearance": [r.clearance for r in rows]}
        for key in COLUMNS:
            columns[key] = [r.computed[key] for r in rows]
            columns[f"paper_{key}"] = [r.printed[key] for r in rows]
            columns[f"difference_{key}"] = [r.difference[key] for r in rows]
        columns["flagged"] = [" ".join(r.flagged) for r in rows]
        write_csv(columns, csv, digits=4)
    if json or csv is not None:
        return
    from ffplan.output import console, table

    notes = "; ".join(f"{COLUMNS[k]}: {v}" for k, v in TABLE_ONE_NOTES.items())
    clearance_words = ("no clearance: the geometric limits (the paper prints its columns without one)" if clearance == 0
                       else f"a clearance of {clearance:g} m to both parked cars (Δx3_min: to the car ahead)")
    out = console()
    groups = (("r_min", "offset", "x_min"), ("start_offset_max", "gap_min", "exit_gap_min"))
    for number, keys in enumerate(groups):
        body = []
        for r in rows:
            cells = [r.vehicle, r.curve]
            for key in keys:
                flag = " !" if key in r.flagged else ""
                cells += [f"{r.computed[key]:.3f}", f"{r.printed[key]:.2f}", f"{r.difference[key]:+.3f}{flag}"]
            body.append(cells)
        headers = [("vehicle", "left"), ("curve", "left")]
        for key in keys:
            headers += [COLUMNS[key], "paper", "diff"]
        last = number == len(groups) - 1
        out.print(table(
            f"Table I recomputed ({number + 1}/2): metres, φmax = 40°, X = X_min",
            headers,
            body,
            caption=(f"Δx1_max, Δx2_min, Δx3_min with {clearance_words}; exact, whole footprint. "
                     f"! = differs from the printed value beyond its rounding (±0.005). Paper notes: {notes}.")
            if last else None,
        ))
