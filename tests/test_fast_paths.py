"""Fast paths give the bits of the reference computations they replace (issue 12)."""

from __future__ import annotations

import numpy as np

from ffplan.curves.paper import _BLOCK, QUINTIC


def _limits() -> np.ndarray:
    """t = Y·tan φmax / L over vehicles, offsets and limits, plus extremes outside the table."""
    rng = np.random.default_rng(12)
    y = rng.uniform(0.3, 4.5, 20_000)
    wheelbase = rng.uniform(0.5, 7.0, y.size)
    phi = np.radians(rng.uniform(15.0, 55.0, y.size))
    return np.concatenate([y * np.tan(phi) / wheelbase, np.geomspace(1e-8, 1e12, 2_000)])


def test_quintic_k1_equals_the_bisection_bit_for_bit():
    t = _limits()
    assert t.size > 2 * _BLOCK  # solved in blocks, the last one partial
    reference = QUINTIC._k1_by_bisection(t)
    k2, k1 = QUINTIC.k2_at_limit(t)
    assert np.array_equal(k1.view(np.int64), reference.view(np.int64))
    with np.errstate(divide="ignore", invalid="ignore"):
        from ffplan.curves.paper import quintic_k2_of_k1

        assert np.array_equal(k2, quintic_k2_of_k1(reference), equal_nan=True)


def test_the_newton_route_answers_most_rows_and_leaves_the_rest_to_the_bisection():
    t = _limits()
    newton = QUINTIC._k1_by_newton(t)
    vouched = ~np.isnan(newton)
    assert vouched[:20_000].mean() > 0.9  # vehicles as they come: otherwise the fast path is no faster
    assert np.isnan(newton[t > 1e9]).all()  # k1 below 2^-10: 64 halvings do not reach one ulp there
    assert np.array_equal(newton[vouched], QUINTIC._k1_by_bisection(t[vouched]))


def test_scalar_and_shaped_limits_keep_their_shape():
    k2, k1 = QUINTIC.k2_at_limit(1.3)
    assert np.ndim(k1) == 0 and np.ndim(k2) == 0
    assert float(k1) == float(QUINTIC._k1_by_bisection(np.array([1.3]))[0])
    k2, k1 = QUINTIC.k2_at_limit(np.full((2, 3), 1.3))
    assert k1.shape == (2, 3) and k2.shape == (2, 3)


def test_rows_whose_predicate_wobbles_are_replayed_with_the_bisections_bits():
    """Rows Newton cannot vouch for (the predicate flips more than once between adjacent floats) take the replay."""
    t = _limits()[:20_000]
    unvouched = t[np.isnan(QUINTIC._k1_by_newton(t))]
    assert unvouched.size > 100  # the case exists among vehicles as they come
    replay = QUINTIC._k1_by_replay(unvouched)
    assert not np.isnan(replay).any()  # inside the table every such row is answered without the bisection
    assert np.array_equal(replay.view(np.int64), QUINTIC._k1_by_bisection(unvouched).view(np.int64))


def test_the_replay_leaves_rows_outside_its_reach_to_the_bisection():
    t = np.geomspace(1e9, 1e12, 50)  # k1 below 2^-10: 64 halvings do not reach one ulp there
    assert np.isnan(QUINTIC._k1_by_replay(t)).all()
    k2, k1 = QUINTIC.k2_at_limit(t)
    assert np.array_equal(k1.view(np.int64), QUINTIC._k1_by_bisection(t).view(np.int64))


def test_batch_r_min_is_math_tan_to_the_last_bit_for_every_limit():
    """R_min = L / tan φmax in batch is the single command's (math.tan), whatever np.tan would round to."""
    import csv
    import io
    import math

    from ffplan.batch.runner import run_batch

    rng = np.random.default_rng(40)
    # the first six: limits where numpy's tan (SIMD) and the C library's differ in the last bit on x86-64
    where_they_differ = ["24.913898", "31.625172", "9.339054", "78.971101", "78.930249", "16.107109"]
    limits = where_they_differ + [f"{d:.6f}" for d in rng.uniform(5.0, 80.0, 300)] + ["", "40"]
    source = io.StringIO("command,vehicle,max_steer\n" + "".join(f"xmin,truck,{d}\n" for d in limits))
    sink = io.StringIO()
    run_batch(source, sink)
    rows = list(csv.DictReader(io.StringIO(sink.getvalue())))
    assert [r["status"] for r in rows] == ["ok"] * len(limits)
    expected = [repr(6.2 / math.tan(math.radians(float(d or 40.0)))) for d in limits]
    assert [r["r_min"] for r in rows] == expected
    assert rows[-1]["r_min"] == rows[-2]["r_min"] == repr(6.2 / math.tan(math.radians(40.0)))  # 7.389 (Table I)
