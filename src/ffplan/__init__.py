"""ffplan: manoeuvre planning for car-like vehicles by function fitting.

The planning problem of a nonholonomic vehicle is turned into fitting a path
y = f(x) of the rear-axle midpoint to boundary conditions on position, heading
and steering, after Y. Wang and M.P. Cartmell, "Autonomous vehicle parallel
parking design using function fitting approaches", Robotica 16 (1998).

The core (``vehicle``, ``curves``, ``steering``, ...) is pure numpy: arrays and
value objects in, result objects out. The command line lives in ``ffplan.cli``.
"""

__version__ = "0.1.0"

__all__ = ["__version__"]
