"""The three fitting curves: boundary conditions (eq. 13, 15) and exact derivatives."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from ffplan.curves import COSINE, CUBIC, QUINTIC, ParallelTransfer, get_curve, paper_curves

CURVES = {c.name: c for c in paper_curves()}  # every registered curve: tests/test_curve_family.py
from ffplan.errors import FieldError

lengths = st.floats(0.5, 50.0)
offsets = st.floats(0.1, 10.0)


@pytest.mark.parametrize("name", list(CURVES))
@given(length=lengths, offset=offsets)
def test_position_and_heading_at_both_ends(name, length, offset):
    t = ParallelTransfer(CURVES[name], length, offset)
    assert t.y(0.0) == pytest.approx(0.0, abs=1e-12)
    assert t.y(length) == pytest.approx(offset, rel=1e-12)
    assert t.dy(0.0) == pytest.approx(0.0, abs=1e-12)
    assert t.dy(length) == pytest.approx(0.0, abs=1e-12)


@given(length=lengths, offset=offsets)
def test_quintic_has_zero_second_derivative_at_both_ends(length, offset):
    """Eq. 13: y'' = 0 at both ends, so the steering is straight at both ends (eq. 6)."""
    t = ParallelTransfer(QUINTIC, length, offset)
    assert t.d2y(0.0) == pytest.approx(0.0, abs=1e-12)
    assert t.d2y(length) == pytest.approx(0.0, abs=1e-12)


@given(length=lengths, offset=offsets)
def test_cubic_and_cosine_end_curvature_is_not_zero(length, offset):
    """Eq. 15 leaves y'' free; the closed forms give ±6Y/X² and ±π²Y/(2X²) (eq. 22, 23)."""
    cubic = ParallelTransfer(CUBIC, length, offset)
    cosine = ParallelTransfer(COSINE, length, offset)
    assert cubic.d2y(0.0) == pytest.approx(6 * offset / length**2)
    assert cubic.d2y(length) == pytest.approx(-6 * offset / length**2)
    assert cosine.d2y(0.0) == pytest.approx(np.pi**2 * offset / (2 * length**2))
    assert cosine.d2y(length) == pytest.approx(-np.pi**2 * offset / (2 * length**2))


@pytest.mark.parametrize("name", list(CURVES))
def test_derivatives_match_finite_differences(name):
    t = ParallelTransfer(CURVES[name], 6.0, 2.4)
    x = np.linspace(0.3, 5.7, 25)
    h = 1e-5
    assert np.allclose(t.dy(x), (t.y(x + h) - t.y(x - h)) / (2 * h), atol=1e-8)
    assert np.allclose(t.d2y(x), (t.dy(x + h) - t.dy(x - h)) / (2 * h), atol=1e-7)
    assert np.allclose(t.d3y(x), (t.d2y(x + h) - t.d2y(x - h)) / (2 * h), atol=1e-6)


@pytest.mark.parametrize("name", list(CURVES))
def test_point_symmetry_about_the_midpoint(name):
    """g(1 - u) = 1 - g(u): the peak of |curvature| on [0, ½] repeats mirrored."""
    curve = CURVES[name]
    u = np.linspace(0, 1, 41)
    assert np.allclose(curve.g(1 - u), 1 - curve.g(u))
    assert np.allclose(curve.g2(1 - u), -curve.g2(u))


def test_closed_forms_of_the_paper():
    x = np.linspace(0, 6, 13)
    X, Y = 6.0, 2.4
    assert np.allclose(ParallelTransfer(QUINTIC, X, Y).y(x), Y * (10 * (x / X) ** 3 - 15 * (x / X) ** 4 + 6 * (x / X) ** 5))
    assert np.allclose(ParallelTransfer(CUBIC, X, Y).y(x), Y * (3 * (x / X) ** 2 - 2 * (x / X) ** 3))
    assert np.allclose(ParallelTransfer(COSINE, X, Y).y(x), Y / 2 * (1 - np.cos(np.pi * x / X)))


def test_triangular_is_the_cosine():
    assert get_curve("triangular") is COSINE
    assert get_curve("Cosine") is COSINE


def test_unknown_curve_lists_the_valid_names():
    with pytest.raises(FieldError, match="quintic, cubic, cosine, .*triangular"):
        get_curve("spline")
