"""Channel splines: through the keys, derivatives, continuity, shapes, the end policy; bad input
named by the argument the user passed; keys and tangents read-only once a spline is built."""

from __future__ import annotations

import warnings

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from numpy.testing import assert_allclose

from qanim import channels
from tests.hostile import (
    BAD_NUMBERS,
    anything,
    assert_keeps_copies,
    assert_names,
    attempt,
    caller_arrays,
)

TIMES = np.array([0.0, 1.0, 3.0, 4.0])
VALUES = np.array([[0.0, 1.0], [2.0, 0.0], [1.0, 5.0], [4.0, 4.0]])
INTERPOLATING = [channels.LinearSpline, channels.HermiteSpline, channels.CatmullRomSpline]


@pytest.mark.parametrize("cls", INTERPOLATING)
def test_interpolating_splines_pass_through_keys_and_hold_outside(cls):
    spline = cls(VALUES, TIMES)
    assert_allclose(spline.evaluate(TIMES), VALUES, atol=1e-14)
    assert_allclose(spline.evaluate([-2.0, 9.0]), VALUES[[0, -1]])
    assert_allclose(spline.evaluate([-2.0, 9.0], nu=1), 0.0)
    assert spline.evaluate(np.zeros((3, 5))).shape == (3, 5, 2)
    assert spline.evaluate(0.5, nu=1).shape == (2,)
    assert_allclose(spline.times, TIMES)


@pytest.mark.parametrize("cls", INTERPOLATING)
def test_derivative_matches_finite_differences(cls):
    spline = cls(VALUES, TIMES)
    inside = np.array([0.3, 0.8, 1.5, 2.9, 3.2, 3.95])  # not at a key, where kinks are
    h = 1e-6
    numeric = (spline.evaluate(inside + h) - spline.evaluate(inside - h)) / (2 * h)
    assert_allclose(spline.evaluate(inside, nu=1), numeric, atol=1e-7)


def test_catmull_rom_reproduces_lines_and_is_c1():
    line = channels.CatmullRomSpline(3.0 * TIMES - 1.0, TIMES)  # even on uneven keys
    t = np.linspace(0, 4, 81)
    assert_allclose(line.evaluate(t), 3.0 * t - 1.0, atol=1e-12)
    assert_allclose(line.evaluate(t, nu=1), 3.0, atol=1e-12)
    spline = channels.CatmullRomSpline([0.0, 1.0, -1.0, 2.0], [0.0, 0.5, 2.0, 2.5])
    h = 1e-7
    for k in (0.5, 2.0):
        left, right = spline.evaluate([k - h, k + h], nu=1)
        assert_allclose(left, right, atol=1e-5)
    linear = channels.LinearSpline([0.0, 1.0, -1.0, 2.0], [0.0, 0.5, 2.0, 2.5])
    left, right = linear.evaluate([0.5 - h, 0.5 + h], nu=1)
    assert abs(left - right) > 1.0  # linear: a kink


def test_hermite_tangents():
    eased = channels.HermiteSpline(VALUES, TIMES)
    assert_allclose(eased.evaluate(TIMES, nu=1), 0.0, atol=1e-12)  # default: ease in and out
    slopes = np.array([[1.0, 0.0], [0.0, 2.0], [-1.0, 1.0], [3.0, 0.0]])
    given = channels.HermiteSpline(VALUES, TIMES, tangents=slopes)
    assert_allclose(given.evaluate(TIMES[:-1] + 1e-12, nu=1), slopes[:-1], atol=1e-9)


def test_bezier_curve():
    curve = channels.BezierCurve([0, 1, 3])
    assert_allclose(curve.evaluate([0, 1, 2]), [0, 1.25, 3])
    assert_allclose(curve.evaluate([0, 1, 2], nu=1), [1, 1.5, 2])
    stretched = channels.BezierCurve([0, 1, 3], interval=(10.0, 14.0))
    assert_allclose(stretched.evaluate([10.0, 12.0, 14.0]), [0, 1.25, 3])
    assert_allclose(stretched.evaluate(12.0, nu=1), 0.75)
    points = channels.BezierCurve(np.arange(12.0).reshape(4, 3))  # a straight line in 3-D
    assert_allclose(points.evaluate([0.0, 1.5, 3.0]), [[0, 1, 2], [4.5, 5.5, 6.5], [9, 10, 11]])


def test_vector_and_array_valued_keys_are_independent_channels():
    values = np.random.default_rng(0).standard_normal((5, 2, 3))
    t = np.linspace(-1, 5, 31)
    for cls in INTERPOLATING:
        together = cls(values)
        alone = cls(values[:, 1, 2])
        assert_allclose(together.evaluate(t)[:, 1, 2], alone.evaluate(t), atol=1e-15)
        assert_allclose(together.evaluate(t, nu=1)[:, 1, 2], alone.evaluate(t, nu=1), atol=1e-15)


@pytest.mark.parametrize(
    "call, message",
    [
        (lambda: channels.LinearSpline([1.0]), "N ≥ 2"),
        (lambda: channels.CatmullRomSpline(3.0), "N ≥ 2"),
        (lambda: channels.LinearSpline([0, 1]).evaluate(0.5, nu=2), "nu must be"),
        (lambda: channels.LinearSpline([0, 1]).evaluate(0.5, nu=True), "nu must be"),
        (lambda: channels.HermiteSpline([0, 1], tangents=[0, 1, 2]), "tangents must"),
        (lambda: channels.LinearSpline([0, 1], [1, 1]), "increasing"),
        (lambda: channels.LinearSpline([0, 1], [-1e308, 1e308]), "overflow"),
        (lambda: channels.LinearSpline([0, 1e300], [0, 1e-300]).evaluate(0.5, nu=1), "overflows"),
        (lambda: channels.LinearSpline([0, np.nan]), "finite"),
        (lambda: channels.LinearSpline([0, 1]).evaluate("soon"), "t must be"),
        (lambda: channels.BezierCurve([0, 1], interval=(1, 0)), "increasing"),
    ],
)
def test_bad_input(call, message):
    with pytest.raises(ValueError, match=message):
        call()


# ---- hostile input ------------------------------------------------------------------------------

ORDERS = st.sampled_from([0, 1, 2, -1, True, 0.5, "1", None])
BUILT = [
    ("LinearSpline", lambda v, times: channels.LinearSpline(v, times), True),
    ("HermiteSpline", lambda v, times: channels.HermiteSpline(v, times, tangents=None), False),
    ("CatmullRomSpline", lambda v, times: channels.CatmullRomSpline(v, times), False),
    ("BezierCurve", lambda v, interval: channels.BezierCurve(v, interval), True),
]


@pytest.mark.parametrize("name, build, in_hull", BUILT, ids=[b[0] for b in BUILT])
@given(data=st.data())
def test_channel_splines_on_hostile_input_are_finite_or_a_clear_error(name, build, in_hull, data):
    """Random shapes, dtypes, NaN, inf, 1e±300, empty, strings, complex: a clear
    ValueError/TypeError, or a finite result (inside the keys' range where promised)."""
    values, times = data.draw(anything()), data.draw(st.none() | anything())
    t, nu = data.draw(anything()), data.draw(ORDERS)
    result = attempt(lambda: build(values, times).evaluate(t, nu))
    if result is None:
        return
    out = np.asarray(result, dtype=float)
    keys = np.asarray(values, dtype=float)
    assert out.shape == np.shape(t) + keys.shape[1:]
    if in_hull and nu == 0 and out.size:  # linear and Bézier: convex combinations of keys
        slack = 1e-12 * np.max(np.abs(keys))
        assert np.all(out >= keys.min(axis=0) - slack) and np.all(out <= keys.max(axis=0) + slack)


# ---- the caller's arrays ------------------------------------------------------------------------

BUILDS = {
    "LinearSpline": lambda t, v: channels.LinearSpline(v, t),
    "HermiteSpline": lambda t, v, m: channels.HermiteSpline(v, t, m),
    "CatmullRomSpline": lambda t, v: channels.CatmullRomSpline(v, t),
    "BezierCurve": lambda t, v: channels.BezierCurve(v, t[[0, -1]].copy()),
}


@pytest.mark.parametrize("name", BUILDS)
@given(caller_arrays())
def test_splines_keep_copies_of_the_callers_arrays(name, arrays):
    """Issue 25: a spline froze the caller's own times and values (their next assignment
    failed) and kept them, so editing them later changed the curve. Any caller array: it
    stays writable, and editing it changes nothing in the spline."""
    times, values = arrays
    t = np.linspace(times[0] - 1, times[-1] + 1, 17)
    extra = (values[::-1].copy(),) if name == "HermiteSpline" else ()
    assert_keeps_copies(
        BUILDS[name], lambda s: (s.times, s.evaluate(t), s.evaluate(t, nu=1)), times, values, *extra
    )
    assert_keeps_copies(
        lambda k: channels.KeyTimes(k, len(k)), lambda k: (k.times, k.locate(t)), times.copy()
    )


@given(BAD_NUMBERS | st.sampled_from([1, 0, -3, 2.0, [2, 3]]))
def test_key_times_refuse_a_bad_number_of_keys_by_name(n):
    """``KeyTimes(times, n)`` takes n ≥ 2 keys: n = 1 used to pass and then fail in
    ``locate``; NaN, floats, booleans and the rest name n."""
    assert_names(lambda: channels.KeyTimes(None, n), "the number of keys")


@pytest.mark.parametrize(
    ("call", "name"),
    [
        (lambda: channels.LinearSpline(["a", "b"]), "values"),
        (lambda: channels.HermiteSpline(["a", "b"]), "values"),
        (lambda: channels.HermiteSpline([0, 1], tangents=["a", "b"]), "tangents"),
        (lambda: channels.CatmullRomSpline(["a", "b"]), "values"),
        (lambda: channels.BezierCurve(["a", "b"]), "controls"),
        (lambda: channels.BezierCurve([0.0]), "controls"),
    ],
)
def test_bad_input_is_named_in_the_message(call, name):
    with pytest.raises(ValueError, match=rf"^{name} must"):
        call()


def test_a_catmull_rom_tangent_that_overflows_is_named():
    # (p2 − p0) / (t2 − t0) = −2e308 / 2 overflows even though every key is finite
    with np.errstate(over="ignore"), pytest.raises(ValueError, match=r"^the tangent overflows"):
        channels.CatmullRomSpline([1e308, 0.0, -1e308])


@pytest.mark.parametrize(
    "spline",
    [
        lambda: channels.HermiteSpline([0.0, 1.0], tangents=[0.5, 0.5]),
        lambda: channels.CatmullRomSpline([0.0, 2.0, 1.0]),
    ],
    ids=["hermite", "catmull-rom"],
)
def test_tangents_are_read_only(spline):
    with pytest.raises(ValueError, match="read-only"):
        spline().tangents[0] = 9.0


def test_at_an_interior_key_the_slope_is_the_one_of_the_segment_that_starts_there():
    # right-continuous, like the segment lookup: slopes 2 on [0, 1], −0.5 on [1, 3]
    spline = channels.LinearSpline([0.0, 2.0, 1.0], times=[0.0, 1.0, 3.0])
    assert spline.evaluate(1.0, nu=1) == pytest.approx(-0.5)
    assert spline.evaluate(0.0, nu=1) == pytest.approx(2.0)
    segments = spline.knots.locate([0.0, 1.0, 3.0])
    assert segments.index.tolist() == [0, 1, 1] and segments.local.tolist() == [0.0, 0.0, 1.0]


@pytest.mark.parametrize(
    ("call", "message"),
    [
        (lambda: channels.LinearSpline([0, 1], [1, 1]), "key times must be strictly increasing"),
        (
            lambda: channels.LinearSpline([0, 1], [-1e308, 1e308]),
            "key times are too far apart: their differences overflow float64",
        ),
        (
            lambda: channels.LinearSpline([0, 1, 2], [0, 1]),
            r"expected 3 key times \(one per key\), got shape \(2,\)",
        ),
        (lambda: channels.LinearSpline([0, 1], ["a", "b"]), "times must be real numbers.*"),
        (
            lambda: channels.LinearSpline([-1e308, 1e308]).evaluate(0.5),
            "the value overflows float64.*",
        ),
        (
            lambda: channels.LinearSpline([0, 1e300], [0, 1e-300]).evaluate(0.5e-300, nu=1),
            "the derivative overflows float64.*",
        ),
    ],
)
def test_key_time_and_overflow_messages_say_what_is_wrong_without_warnings(call, message):
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with pytest.raises(ValueError, match=rf"^{message}$"):
            call()


def test_keys_and_key_times_are_read_only():
    spline = channels.LinearSpline([0.0, 1.0])
    for array in (spline.values, spline.times):
        with pytest.raises(ValueError, match="read-only"):
            array[0] = 9.0
