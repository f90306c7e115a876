"""The default of every option, declared once: the library's keywords, the CLI's options and batch's columns.

Units are those of the command line: metres, m/s, m/s², degrees and deg/s.
The core converts degrees to radians where it takes them.

>>> from ffplan import defaults
>>> defaults.CLEARANCE, defaults.SPEED, defaults.ACCEL, defaults.STEER_RATE_DEG_S
(0.05, 1.0, 0.5, 30.0)
"""

from __future__ import annotations

__all__ = [
    "VEHICLE",
    "CLEARANCE",
    "MAX_MOVES",
    "TOLERANCE",
    "KERB_DEPTH",
    "PATH_STEP",
    "SPEED",
    "ACCEL",
    "STEER_RATE_DEG_S",
    "LANE_WIDTH",
    "MAX_LAT_ACCEL",
    "MAX_STEER_IN_MOTION_DEG",
    "OVERTAKE_OFFSET",
    "OVERTAKE_SPEED",
    "OBSTACLE_SPEED",
    "OVERTAKE_CLEARANCE",
    "GAP_AHEAD",
    "PARK_CURVE",
    "MOVEOFF_CURVE",
    "XMIN_CURVE",
]

#: The vehicle profile used when none is named.
VEHICLE = "car"

# --------------------------------------------------------------------------- parking (paper §4.3)

#: Clearance c kept to the parked cars and the kerb, m (paper eq. 29).
CLEARANCE = 0.05
#: The most moves (drives between two changes of gear) a park, a move-off or a turn may take (issue 8).
MAX_MOVES = 15
#: Largest final lateral error (m) and heading error (degrees) of a multi-move park or move-off.
TOLERANCE = (0.01, 0.5)
#: Depth of the pavement drawn (and reported as a rectangle) beyond the kerb line, m.
KERB_DEPTH = 0.3
#: Curve of ``park`` (the usable curve with the shortest gap_min; continuous steering on ties).
PARK_CURVE = "auto"
#: Curve of ``moveoff`` (the paper advises the quintic for moving off).
MOVEOFF_CURVE = "quintic"
#: Curve of ``xmin``.
XMIN_CURVE = "quintic"

#: Spacing of the samples of a path written as CSV or drawn, m.
PATH_STEP = 0.05

# --------------------------------------------------------------------------- trajectories (paper §2, eq. 7)

#: Speed limit of manoeuvres from rest (park, moveoff, shift, connect), m/s: walking pace, a careful
#: parking speed (automated parking systems stay below about 2 m/s).
SPEED = 1.0
#: Acceleration and braking limit, m/s²: gentle, below the 1-2 m/s² passengers find comfortable,
#: so that starting and stopping take about 2 s each.
ACCEL = 0.5
#: Steering-rate limit of the road wheels, deg/s: about 450 deg/s at the steering wheel with a 15:1
#: ratio, a brisk driver or a power-steering actuator; lock to lock (80°) takes 2.7 s.
STEER_RATE_DEG_S = 30.0

# --------------------------------------------------------------------------- manoeuvres in motion (paper §4.4)

#: Lane width, m: the usual width of a motorway or trunk-road lane (3.5-3.75 m in Europe, 12 ft in the US).
LANE_WIDTH = 3.5
#: Lateral acceleration limit, m/s²: about 0.2 g, what drivers use in ordinary lane changes
#: (comfortable for passengers; 3-4 m/s² is brisk, 8 m/s² the limit of grip).
MAX_LAT_ACCEL = 2.0
#: Steering limit for manoeuvres in motion, degrees (paper §4.4: "φ does not exceed 15°").
MAX_STEER_IN_MOTION_DEG = 15.0
#: Lateral offset of the passing lane of ``overtake``, m (one lane).
OVERTAKE_OFFSET = LANE_WIDTH
#: Speed of the overtaking vehicle, m/s (36 km/h: passing a stopped vehicle in town).
OVERTAKE_SPEED = 10.0
#: Speed of the obstacle being overtaken, m/s (stationary).
OBSTACLE_SPEED = 0.0
#: Clearance kept between the bodies during both transfers of an overtake, m. Larger than the
#: paper's 5 cm for parking (eq. 29): the vehicle is moving at speed.
OVERTAKE_CLEARANCE = 0.5
#: Gap between the obstacle's front edge and the vehicle's rear bumper before the return begins, m.
GAP_AHEAD = 1.0
