"""Manoeuvre families built on the parallel transfer: one module each.

* :mod:`~ffplan.manoeuvres.parking`: reverse parking and moving off (§4.3).
* :mod:`~ffplan.manoeuvres.lanechange`, :mod:`~ffplan.manoeuvres.overtake`,
  :mod:`~ffplan.manoeuvres.shift` (§4.4), :mod:`~ffplan.manoeuvres.connect` (§3.1-3.2).
"""
