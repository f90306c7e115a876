"""Commands and renderers of tight spaces: the rows of a multi-move park, ``ffplan gaps``."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Annotated, Any, Optional

import typer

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
)
from ffplan.cli.options import (
    JsonOpt,
    MaxSteerOpt,
    VehicleOpt,
    VehiclesDirOpt,
    load_vehicle,
    non_negative_length,
    output_file,
    picture_file,
    positive_length,
)



def _signed(value: float, digits: int = 1) -> str:
    """A signed number without a negative zero (a straight's steering prints +0.0, not -0.0)."""
    return f"{round(float(value), digits) + 0.0:+.{digits}f}"


def parse_tolerance(text: Optional[str]) -> tuple[float, float]:
    """``--tolerance LAT,DEG`` → (m, degrees); the default 0.01 m, 0.5°."""
    from ffplan.validation import quote

    if text is None:
        return 0.01, 0.5
    try:
        lateral, heading = (float(part) for part in text.split(","))
    except ValueError:
        raise typer.BadParameter(f"expected two numbers LAT,DEG (metres, degrees), got {quote(text)}",
                                 param_hint="'--tolerance'") from None
    if not (math.isfinite(lateral) and math.isfinite(heading)) or lateral <= 0 or heading <= 0:
        raise typer.BadParameter(f"both tolerances must be positive finite numbers, got {quote(text)}",
                                 param_hint="'--tolerance'")
    return lateral, heading


def multi_rows(rows: list[list[str]], plan: Any, multi: Any, *, one_move: str) -> list[list[str]]:
    """The "Plan" rows of a multi-move answer: the rows about the one-move curve say so; what was driven is added."""
    out = []
    for label, text in rows:
        if label.startswith("curve"):
            out.append(["moves driven", f"{multi.moves} moves, {len(multi.legs_info)} legs of full-lock arcs and "
                                        f"straights, {multi.driven_distance:.3f} m driven"])
            out.append(["one move (did not fit)", f"{one_move}: curve, length and gap_min in --json describe it"])
        elif label.startswith("start"):
            out.append([label, f"{plan.start_offset:.3f} m (the start of move 1)"])
        elif label.startswith("road sweep"):
            out.append([f"{label} (one move)", text])
        else:
            out.append([label, text])
    out.append(["final pose", f"off by {multi.final_lateral_error:.4f} m and {multi.final_heading_error_deg:.3f}°"])
    return out


def moves_table(multi: Any):
    """One row per leg of a multi-move plan: move, gear, shape, length, steering, closest obstacle, clearance."""
    from ffplan.output import fmt, obstacle_words, table

    rows = []
    for leg in multi.legs_info:
        rows.append([str(leg["move"]), leg["gear"], leg["shape"], fmt(leg["length"]),
                     _signed(leg['start']['steer_deg']), obstacle_words(str(leg["closest"])),
                     fmt(leg["clearance"])])
    return table(
        f"Moves ({multi.moves}; final pose off by {multi.final_lateral_error:.4f} m, "
        f"{multi.final_heading_error_deg:.3f}°)",
        ["move", ("gear", "left"), ("shape", "left"), "length [m]", "steer [°]", ("closest", "left"),
         "clearance [m]"],
        rows,
        caption="Arcs at full lock (R = L / tan φmax) and straights; steering changes at standstill between legs.",
    )


@app.command(epilog="Example: ffplan gaps --vehicle car --max-moves 5 --clearance 0")
def gaps(
    vehicle: VehicleOpt = "car",
    max_moves: Annotated[int, typer.Option("--max-moves", min=1, max=30, metavar="N",
                                           help="Largest number of moves tabulated.")] = 11,
    clearance: Annotated[float, typer.Option("--clearance", metavar="C", callback=non_negative_length,
                                             help="Clearance kept to car 1, car 2 and the kerb, m.")] = 0.05,
    kerb: Annotated[Optional[float], typer.Option("--kerb", metavar="D", callback=non_negative_length,
                                                  help="A kerb D m beyond the parked line, m.")] = None,
    vehicles_dir: VehiclesDirOpt = None,
    json: JsonOpt = False,
) -> None:
    """The smallest parallel-parking gap for 1, 2, ..., N moves, beside the one-move limit and the length.

    Row n: the smallest gap that park (default --max-moves) parks in with at most n moves, bisected to 1 mm.

    One move: full-lock arcs and a straight, at the one-move limit; the fitted curves' own one-move gap (park --max-moves 1) is in the caption and in --json as paper_curve_gap_min.
    """  # noqa: E501
    from ffplan.manoeuvres.tight import gaps_answer

    car = load_vehicle(vehicle, vehicles_dir)
    answer = gaps_answer(car, max_moves, clearance=clearance, kerb=kerb)
    rows, limit = answer["rows"], answer["one_move_limit"]
    if json:
        from ffplan.output import dumps_json

        typer.echo(dumps_json(answer))
        return
    from ffplan.output import console, fmt, table

    body = [[str(r["moves"]), fmt(r["gap_min"]), fmt(r["ratio_to_length"]), fmt(r["driven_distance"])] for r in rows]
    console().print(table(
        f"Smallest gaps for {car.name} (clearance {clearance:g} m)", ["moves", "gap_min [m]", "gap / length",
                                                                      "driven [m]"], body,
        caption=f"One-move limit (arcs of R_min) {limit:.3f} m; fitted curves in one move "
                + (f"({answer['paper_curve']}, --max-moves 1) {answer['paper_curve_gap_min']:.3f} m; "
                   if answer["paper_curve"] else "(--max-moves 1): none parks here, at any gap; ") +
                f"vehicle length {car.length:.3f} m (the limit as the moves grow, not attained)."))


def turn(
    road_width: Annotated[float, typer.Option("--road-width", metavar="W", callback=positive_length,
                                              help="Kerb to kerb, m.")],
    vehicle: VehicleOpt = "car",
    max_moves: Annotated[int, typer.Option("--max-moves", min=1, max=99, metavar="N",
                                           help="Most moves allowed.")] = 15,
    clearance: Annotated[float, typer.Option("--clearance", metavar="C", callback=non_negative_length,
                                             help="Clearance kept to both kerbs by the whole footprint, m.")] = 0.0,
    max_steer: MaxSteerOpt = None,
    csv: Annotated[Optional[Path], typer.Option(
        "--csv", metavar="FILE", callback=output_file, readable=False,
        help="Write every move's path samples as CSV (leg, gear, s, x, y, heading_deg, ...); '-': stdout, the table then on stderr.")] = None,
    png: Annotated[Optional[Path], typer.Option("--png", metavar="FILE", callback=picture_file, readable=False,
                                                help="Draw the moves (.png, .svg or .pdf).")] = None,
    gif: GifOpt = None,
    playback: PlaybackOpt = DEFAULT_PLAYBACK,
    step: Annotated[float, typer.Option("--step", metavar="DS", callback=positive_length,
                                        help="CSV sample spacing along x, m.")] = 0.05,
    speed: SpeedOpt = DEFAULT_SPEED,
    accel: AccelOpt = DEFAULT_ACCEL,
    steer_rate: SteerRateOpt = DEFAULT_STEER_RATE_DEG_S,
    trajectory: TrajectoryOpt = None,
    vehicles_dir: VehiclesDirOpt = None,
    json: JsonOpt = False,
) -> None:
    """Turn round (heading +180°) between two kerbs: a U-turn where it fits, else three or more moves at full lock.

    Exit 0 feasible, 1 infeasible (the reason says how many moves were tried), 2 bad input.
    """
    import sys

    from ffplan.errors import EXIT_INFEASIBLE
    from ffplan.manoeuvres.turn import plan_turn
    from ffplan.motion import write_trajectory

    if not (math.isfinite(road_width) and road_width > 0):
        raise typer.BadParameter(f"must be a positive number of metres, got {road_width!r}", param_hint="'--road-width'")
    car = load_vehicle(vehicle, vehicles_dir, max_steer_deg=max_steer)
    plan = plan_turn(car, road_width, clearance=clearance, max_moves=max_moves).with_motion(speed, accel, steer_rate)
    # an infeasible turn writes every output too, of the moves tried (drawn to show why), as park and shift do
    path = plan.trajectory
    write_trajectory(path, trajectory)
    if csv is not None:
        from ffplan.output import route_columns, write_csv

        write_csv(route_columns(plan.route, car, step), csv)
    if plan.feasible:
        title = f"{car.name} turns round in a {road_width:.2f} m road: {plan.moves} moves"
    else:
        tried = f"{plan.moves} move{'' if plan.moves == 1 else 's'} driven" if plan.moves else "no move fits"
        title = f"infeasible: {car.name} cannot turn round in a {road_width:.2f} m road ({tried})"
    if png is not None:
        from ffplan import plotting
        from ffplan.plotting.tight import plot_moves

        figure = plotting.new_figure(8.0, 6.0)
        plot_moves(plan, title=title, ax=figure.gca())
        plotting.save_figure(figure, png)
    if gif is not None:
        write_animation("turn", plan, path, gif, playback, title)
    data = plan.as_dict()
    if json:
        from ffplan.output import dumps_json

        typer.echo(dumps_json(data))
    else:
        from ffplan.output import console

        out = console()
        out.print(("[bold green]feasible[/]" if plan.feasible else "[bold red]infeasible[/]") + f": {plan.reason}")
        if plan.feasible:
            out.print(moves_table_turn(plan))
            out.print(motion_table(plan.motion, "Trajectory (eq. 7)"))
        elif plan.legs_info:
            out.print(moves_table_turn(plan))
    if not plan.feasible:
        sys.stderr.write(f"ffplan: infeasible: {plan.reason}\n")
        raise typer.Exit(EXIT_INFEASIBLE)


def moves_table_turn(plan: Any):
    from ffplan.output import fmt, table

    rows = [[str(leg["move"]), leg["gear"], leg["shape"], fmt(leg["length"]), _signed(leg['start']['steer_deg']),
             str(leg["closest"]).replace("_", " "), fmt(leg["clearance"])] for leg in plan.legs_info]
    title = (f"Moves ({plan.moves}; final heading off by {plan.final_heading_error_deg:.3f}°)" if plan.feasible
             else f"Moves tried ({plan.moves}; the turn stopped there)")
    return table(title,
                 ["move", ("gear", "left"), ("shape", "left"), "length [m]", "steer [°]", ("closest", "left"),
                  "clearance [m]"], rows)
