"""Properties of qanim.channels that mutation testing found untested (issue 16).

Bad input names the argument the user passed; keys and tangents are read-only once a spline is
built; at an interior key the derivative is the one of the segment that starts there.
"""

from __future__ import annotations

import warnings

import numpy as np
import pytest

from qanim import channels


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
