"""The vehicle: a rectangle body on a kinematic bicycle.

The reference point is the middle of the rear axle (paper §2, Fig. 1). Along
the body axis the vehicle runs from the rear bumper, ``rear_overhang`` behind
the rear axle, to the front bumper, ``front_overhang`` ahead of the front axle;
the wheelbase L separates the axles. All lengths are metres; the steering limit
is given in degrees (``max_steer_deg``) and used in radians (``max_steer``).
"""

from __future__ import annotations

import math
import os
from dataclasses import field, replace

from ffplan import validation
from ffplan.errors import FieldError
from ffplan.records import record

__all__ = ["Vehicle", "check_length", "check_distance", "check_speed", "check_steer_deg", "LENGTH_RANGE", "SPEED_RANGE"]


#: The lengths ffplan plans with, m: from a tenth of a millimetre to ten kilometres (:data:`ffplan.validation.LENGTH`).
LENGTH_RANGE = (validation.LENGTH.low, validation.LENGTH.high)
#: The speeds ffplan plans with, m/s: from a millimetre a second to a thousand metres a second.
SPEED_RANGE = (validation.SPEED.low, validation.SPEED.high)


def check_distance(value: object, name: str, *, signed: bool = False, zero: bool = True) -> float:
    """A finite distance in metres up to 10 km in size: ≥ 0 (``signed=False``) or of either sign.

    ``zero=False`` also refuses 0 (and anything under 0.1 mm in size), for a sideways move whose sign is a side.
    A thin alias of :mod:`ffplan.validation` (``DISTANCE``, ``COORDINATE``, ``SIGNED_LENGTH``).
    """
    if not signed:
        return validation.DISTANCE.check(value, name)
    return (validation.COORDINATE if zero else validation.SIGNED_LENGTH).check(value, name)


def check_speed(value: object, name: str) -> float:
    """A speed in m/s within :data:`SPEED_RANGE` (:data:`ffplan.validation.SPEED`)."""
    return validation.SPEED.check(value, name)


def check_length(value: object, name: str) -> float:
    """Return ``value`` as a float if it is a positive, finite length in metres, within :data:`LENGTH_RANGE`.

    Raises
    ------
    FieldError
        Naming ``name``, when the value is not a number, not finite, not > 0, or out of range.
    """
    return validation.LENGTH.check(value, name)


def check_steer_deg(value: object, name: str) -> float:
    """Return ``value`` as a float if it is a steering limit strictly between 0° and 90° (:data:`ffplan.validation.STEER_LIMIT_DEG`)."""
    return validation.STEER_LIMIT_DEG.check(value, name)


@record(slots=True)
class Vehicle:
    """A car-like vehicle (paper Table I, Fig. 6).

    Parameters
    ----------
    name : str
        Profile name (``car``, ``truck``, ``robot`` are built in).
    width : float
        W, body width, m.
    front_overhang : float
        TF, distance from the front axle to the front bumper, m.
    wheelbase : float
        L, distance between the axles, m.
    rear_overhang : float
        TB, distance from the rear axle to the rear bumper, m.
    max_steer_deg : float
        φmax, steering limit of the front wheels, degrees, in (0, 90).
    offset : float
        Default lateral offset Y of a parallel transfer, m (Table I).
    track : float or None
        Rear track width (between the rear wheel contact points), m. When
        None, the body width is used: the kerb-side rear wheel is then traced
        at the body's side, the conservative choice against the kerb.
    description : str
        Free text.
    source : str
        Where the profile came from ("built-in" or a file path).
    """

    name: str
    width: float
    front_overhang: float
    wheelbase: float
    rear_overhang: float
    max_steer_deg: float
    offset: float
    track: float | None = None
    description: str = ""
    source: str = field(default="", compare=False)

    def __post_init__(self) -> None:
        for name in ("width", "front_overhang", "wheelbase", "rear_overhang", "offset"):
            object.__setattr__(self, name, check_length(getattr(self, name), name))
        object.__setattr__(self, "max_steer_deg", check_steer_deg(self.max_steer_deg, "max_steer_deg"))
        if self.track is not None:
            track = check_length(self.track, "track")
            if track > self.width + 1e-9:
                raise FieldError("track", f"must not exceed the body width {self.width:g} m, got {track:g}")
            object.__setattr__(self, "track", track)

    # -- derived quantities -------------------------------------------------
    @property
    def length(self) -> float:
        """TL = TF + L + TB, the overall length, m (Table I); rounded to 1e-12 m (5.3, not 5.300000000000001)."""
        return round(self.front_overhang + self.wheelbase + self.rear_overhang, 12)

    @property
    def max_steer(self) -> float:
        """φmax in radians."""
        return math.radians(self.max_steer_deg)

    @property
    def r_min(self) -> float:
        """Minimum turning radius of the rear-axle midpoint, R_min = L / tan φmax (eq. 3), m."""
        return self.wheelbase / math.tan(self.max_steer)

    @property
    def kappa_max(self) -> float:
        """Largest path curvature the steering allows, 1 / R_min = tan φmax / L, 1/m."""
        return math.tan(self.max_steer) / self.wheelbase

    @property
    def track_width(self) -> float:
        """Rear track used for the wheel contact point: ``track``, or the body width if not given."""
        return self.width if self.track is None else self.track

    @property
    def front_reach(self) -> float:
        """L + TF, the distance from the rear axle to the front bumper, m (eq. 24)."""
        return self.wheelbase + self.front_overhang

    @classmethod
    def from_yaml(cls, path: "str | os.PathLike[str]") -> "Vehicle":
        """The vehicle of a YAML profile file (validated; :class:`~ffplan.errors.ProfileError` names the field).

        >>> from ffplan.profiles import builtin_dir
        >>> Vehicle.from_yaml(builtin_dir() / "truck.yaml").name
        'truck'
        """
        from ffplan.profiles import load_profile

        return load_profile(path)

    def with_overrides(self, *, offset: float | None = None, max_steer_deg: float | None = None) -> "Vehicle":
        """This vehicle with a different default offset Y and/or steering limit."""
        changes: dict[str, float] = {}
        if offset is not None:
            changes["offset"] = offset
        if max_steer_deg is not None:
            changes["max_steer_deg"] = max_steer_deg
        return replace(self, **changes) if changes else self

    def as_dict(self) -> dict[str, object]:
        """The profile fields and derived quantities, for JSON output."""
        return {
            "name": self.name,
            "description": self.description,
            "source": self.source,
            "width": self.width,
            "front_overhang": self.front_overhang,
            "wheelbase": self.wheelbase,
            "rear_overhang": self.rear_overhang,
            "length": self.length,
            "max_steer_deg": self.max_steer_deg,
            "offset": self.offset,
            "track": self.track_width,
            "r_min": self.r_min,
        }
