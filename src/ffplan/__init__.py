"""ffplan: manoeuvre planning for car-like vehicles by function fitting.

The planning problem of a nonholonomic vehicle is turned into fitting a path
y = f(x) of the rear-axle midpoint to boundary conditions on position, heading
and steering, after Y. Wang and M.P. Cartmell, "Autonomous vehicle parallel
parking design using function fitting approaches", Robotica 16 (1998).

The library's face, in the command line's names, units (metres, m/s, degrees)
and defaults (:mod:`ffplan.defaults`):

* :func:`vehicle`, :class:`Vehicle` (``Vehicle.from_yaml``): the vehicle;
* :func:`x_min`: the shortest transfer of a curve (scalars or arrays);
* :func:`park`, :func:`moveoff`, :func:`lanechange`, :func:`overtake`,
  :func:`shift`, :func:`connect`, :func:`turn`: the manoeuvres, each returning a plan with
  ``feasible``, ``reason``, ``route``, ``trajectory``, ``as_dict()`` (the
  command's ``--json``) and ``plot(ax=None)``;
* :func:`gaps`: the smallest gap for 1, 2, ... moves (``ffplan gaps --json``);
* :func:`trajectory`: a plan's trajectory with other limits;
* :func:`run_jobs`: many jobs as columns (``ffplan batch``);
* the exceptions :class:`FfplanError` ⊃ :class:`InputError` ⊃
  :class:`FieldError`, :class:`ProfileError`, :class:`OptionError`.

``import ffplan`` loads none of them until used (nor typer, rich or
matplotlib, which only the command line and the pictures need).

>>> import ffplan
>>> plan = ffplan.park("car", gap=6.2)
>>> plan.feasible
True
>>> print(plan)
ParkPlan(car, gap 6.20 m: feasible, cosine X 5.82 m, start 0.89 m)
"""

import sys as _sys
import types as _types
from importlib import import_module as _import_module

__version__ = "0.1.0"

#: Public name → the module that defines it (imported on first use). The manoeuvres (park, moveoff, ...)
#: are the facade functions of the manoeuvre registry (:mod:`ffplan.manoeuvres.registry`), looked up there.
_LAZY = {
    "vehicle": "ffplan.api",
    "x_min": "ffplan.api",
    "trajectory": "ffplan.api",
    "gaps": "ffplan.api",
    "Vehicle": "ffplan.vehicle",
    "run_jobs": "ffplan.batch",
    "FfplanError": "ffplan.errors",
    "InputError": "ffplan.errors",
    "FieldError": "ffplan.errors",
    "ProfileError": "ffplan.errors",
    "OptionError": "ffplan.errors",
}


def _manoeuvres() -> dict:
    """The manoeuvre registry (read on first use: ``import ffplan`` itself imports nothing more)."""
    return _import_module("ffplan.manoeuvres.registry").MANOEUVRES


def __getattr__(name: str) -> object:
    if name == "__all__":  # the facade's names: the ones above, then the registered manoeuvres
        return ["__version__", *_LAZY, *_manoeuvres()]
    module = _LAZY.get(name)
    if module is None:
        manoeuvre = _manoeuvres().get(name)
        if manoeuvre is None:
            raise AttributeError(f"module 'ffplan' has no attribute {name!r}")
        return manoeuvre.plan  # not cached: an entry may be registered or removed later
    value = getattr(_import_module(module), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted({*(name for name in globals() if not name.startswith("_")), *_LAZY, *_manoeuvres(),
                   "__version__"})


class _Facade(_types.ModuleType):
    """The package, whose public names stay the facade's.

    ``ffplan.vehicle`` and ``ffplan.trajectory`` are also modules of the package; importing a
    submodule binds it as an attribute of its package, which would hide the function of the same
    name. Submodules are kept in ``sys.modules`` (``from ffplan.vehicle import Vehicle`` works as
    ever); the package attribute stays the function.
    """

    def __setattr__(self, name: str, value: object) -> None:
        if name in _LAZY and isinstance(value, _types.ModuleType):
            return
        super().__setattr__(name, value)


_sys.modules[__name__].__class__ = _Facade
