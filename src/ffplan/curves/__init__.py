"""The fitting curves: one registry, read by every command, batch, plot and ``--curve all``.

A curve is a family y = f(x; X, Y) of parallel transfers from (0, 0) to
(X, Y), level at both ends, with exact derivatives up to the third
(:class:`~ffplan.curves.base.Curve`). The registry holds one instance per
curve, by canonical name, in registration order:

=========  ==================================================  ===================
curve      shape                                               module
=========  ==================================================  ===================
quintic    eq. 14, continuous steering                          :mod:`.paper`
cubic      eq. 16, steering set at standstill at both ends      :mod:`.paper`
cosine     eq. 17 ("triangular"), standstill at both ends       :mod:`.paper`
arcs       two arcs of radius R, reversed at standstill midway  :mod:`.arcs`
fitted     quintic + odd terms, or ramps; fitted to the gap    :mod:`.fitted`
=========  ==================================================  ===================

Adding a curve is one class (a subclass of :class:`Curve` with g … g''') and
one call of :func:`register`; ``--curve`` choices, batch validation,
``--curve all`` (curves with ``in_all``), plot colours and ``ffplan curves``
follow. ``table`` (Table I) lists the curves with ``paper = True``; ``--curve
auto`` chooses among the curves with ``in_auto = True`` (the paper's three, so
that its answers do not change as curves are added).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from ffplan.curves.base import Curve, ParallelTransfer
from ffplan.curves.arcs import ARCS, Arcs
from ffplan.curves.fitted import FITTED, Fitted
from ffplan.curves.paper import COSINE, CUBIC, QUINTIC, Cosine, Cubic, Quintic, quintic_k2_of_k1
from ffplan.errors import FieldError
from ffplan.validation import quote

__all__ = [
    "Curve",
    "Quintic",
    "Cubic",
    "Cosine",
    "Arcs",
    "ARCS",
    "Fitted",
    "FITTED",
    "QUINTIC",
    "CUBIC",
    "COSINE",
    "CURVES",
    "CURVE_ALIASES",
    "CURVE_CODES",
    "register",
    "get_curve",
    "curve_names",
    "accepted_names",
    "paper_curves",
    "curve_colour",
    "ParallelTransfer",
    "quintic_k2_of_k1",
]

#: The curves by canonical name, in registration order (the paper's first).
CURVES: dict[str, Curve] = {}
#: Other accepted names → canonical name.
CURVE_ALIASES: dict[str, str] = {}
#: Colours for curves that do not name one, by registration order.
_PALETTE = ("tab:red", "tab:purple", "tab:brown", "tab:pink", "tab:olive", "tab:cyan", "tab:gray")


def register(curve: Curve) -> Curve:
    """Add ``curve`` to the registry (its name and aliases must be new); returns it."""
    if not isinstance(curve, Curve):
        raise TypeError(f"register() needs a Curve instance, got {curve!r}")
    names = [curve.name, *curve.aliases]
    for name in names:
        if name != name.lower() or not name or name in ("all", "auto") or name in CURVES or name in CURVE_ALIASES:
            raise ValueError(f"curve name {name!r} is taken or not a lower-case name")
    CURVES[curve.name] = curve
    for alias in curve.aliases:
        CURVE_ALIASES[alias] = curve.name
    return curve


#: Curves made at planning time (fitted members), by their negative codes −2, −3, … (−1 is ``auto``).
_MADE: list[Curve] = []
_MADE_CODES: dict[Curve, int] = {}


class _Codes(Sequence):
    """Curves by integer code, for rows that mix curves; live, as the registry grows.

    Codes 0, 1, … are the registered curves in registration order. A curve
    instance that is not registered (a fitted member, made for one case) gets
    a negative code −2, −3, … the first time it is looked up, kept for the
    process, so that the vectorised planners can carry it like any other.
    """

    def __getitem__(self, index):  # type: ignore[override]
        if isinstance(index, (int, np.integer)) and index <= -2:
            return _MADE[-int(index) - 2]
        return list(CURVES.values())[index]

    def __len__(self) -> int:
        return len(CURVES)

    def index(self, curve: object, start: int = 0, stop: int | None = None) -> int:  # type: ignore[override]
        registered = list(CURVES.values())
        for k, known in enumerate(registered):
            if known is curve:
                return k
        if isinstance(curve, Curve):
            if curve not in _MADE_CODES:
                _MADE.append(curve)
                _MADE_CODES[curve] = -len(_MADE) - 1
            return _MADE_CODES[curve]
        return registered.index(curve)


#: Curves by integer code: ``CURVE_CODES[k]``, ``CURVE_CODES.index(curve)``.
CURVE_CODES: Sequence[Curve] = _Codes()


def get_curve(name: str | Curve) -> Curve:
    """The curve called ``name`` (a canonical name or an alias, any case)."""
    if isinstance(name, Curve):
        return name
    text = str(name).strip().lower()
    key = CURVE_ALIASES.get(text, text)
    try:
        return CURVES[key]
    except KeyError:
        raise FieldError("curve", f"unknown curve {quote(name)}; valid: {', '.join(accepted_names())}") from None


def accepted_names() -> list[str]:
    """Every name ``--curve`` accepts: canonical names, then aliases."""
    return [*CURVES, *CURVE_ALIASES]


def curve_names(*, in_all: bool | None = None, paper: bool | None = None, in_auto: bool | None = None) -> list[str]:
    """Canonical names of the registered curves, filtered by their flags (None: either)."""
    out = []
    for name, curve in CURVES.items():
        if in_all is not None and curve.in_all != in_all:
            continue
        if paper is not None and curve.paper != paper:
            continue
        if in_auto is not None and curve.in_auto != in_auto:
            continue
        out.append(name)
    return out


def paper_curves() -> list[Curve]:
    """The paper's curves (Table I), in the paper's order."""
    return [CURVES[n] for n in curve_names(paper=True)]


def curve_colour(curve: str | Curve) -> str:
    """The colour of ``curve`` in pictures: its own, or one of a palette by registration order."""
    curve = get_curve(curve)
    if curve.colour:
        return curve.colour
    unnamed = [c for c in CURVES.values() if not c.colour]
    return _PALETTE[unnamed.index(curve) % len(_PALETTE)]


for _curve in (QUINTIC, CUBIC, COSINE, ARCS, FITTED):
    register(_curve)
