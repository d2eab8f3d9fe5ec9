"""Properties of qanim.interpolate that mutation testing found untested (issue 16).

Each test states a documented property or a reference value; together they kill the mutmut
survivors listed in benchmarks/mutation-summary.md.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from qanim import Quaternion
from qanim.interpolate import (
    _dexp,
    _dlog,
    angular_velocity,
    bezier,
    bezier_controls,
    lerp,
    nlerp,
    sign_consistent,
    slerp,
    squad,
)

from .conftest import rotations


@given(rotations(), rotations(), st.floats(0.0, 1.0))
def test_nlerp_is_the_normalised_chord_the_short_way_unless_told(q0, q1, t):
    far = q1 if q0.dot(q1) < 0 else -q1  # the sign representative on the far side of q0
    near = -far
    chord = (1 - t) * q0.array + t * far.array
    if np.linalg.norm(chord) > 1e-3:
        np.testing.assert_allclose(
            nlerp(q0, far, t, shortest=False).array, chord / np.linalg.norm(chord), atol=1e-12
        )
    short = (1 - t) * q0.array + t * near.array
    if abs(q0.dot(q1)) > 1e-9:  # at q0 · q1 = 0 neither way is shorter
        short /= np.linalg.norm(short)
        np.testing.assert_allclose(nlerp(q0, far, t).array, short, atol=1e-12)


def test_opposite_bezier_controls_are_named_and_the_way_out_given():
    q = Quaternion.from_axis_angle([0.0, 0.0, 1.0], 0.5)
    with pytest.raises(ValueError, match=r"^a Bézier level between opposite.*pass shortest=True"):
        bezier(Quaternion(np.stack([q.array, -q.array])), 0.5)


@given(st.lists(rotations(), min_size=3, max_size=5))
def test_world_angular_velocity_is_the_body_one_turned_by_the_rotation(keys):
    q = Quaternion(np.stack([k.array for k in keys]))
    times = np.arange(len(keys), dtype=float)
    world = angular_velocity(q, times)
    body = angular_velocity(q, times, frame="body")
    consistent = angular_velocity(q, times, frame="world")  # the same sign choice as q
    np.testing.assert_allclose(world, consistent)
    # ω_world = R(q_i) ω_body, with the keys made sign-consistent as angular_velocity does
    signs = np.cumprod(np.r_[1.0, np.sign(np.sum(q.array[1:] * q.array[:-1], axis=-1))])
    signs[signs == 0] = 1.0
    turned = Quaternion(q.array[:-1] * signs[:-1, None]).rotate(body)
    np.testing.assert_allclose(world, turned, atol=1e-9)


def test_an_unknown_frame_is_refused_by_name():
    with pytest.raises(ValueError, match=r"^frame must be 'world' or 'body', got 'space'"):
        angular_velocity(Quaternion.identity(2), [0.0, 1.0], frame="space")


def test_a_single_key_is_its_own_sign_consistent_sequence():
    # one key has no neighbour to agree with: it is returned as it is (normalised)
    keys = sign_consistent([[-2.0, 0.0, 0.0, 0.0]])
    assert keys.shape == (1,)
    np.testing.assert_array_equal(keys.array, [[-1.0, 0.0, 0.0, 0.0]])
    batch = sign_consistent(np.array([[[0.0, 1.0, 0.0, 0.0], [0.0, 0.0, -1.0, 0.0]]]))
    assert batch.shape == (1, 2)


@given(rotations(), rotations(), st.floats(0.0, 1.0))
def test_lerp_goes_the_short_way_by_default(q0, q1, t):
    near = q1 if q0.dot(q1) >= 0 else -q1
    if abs(q0.dot(q1)) > 1e-9:  # at q0 · q1 = 0 neither way is shorter
        expected = (1 - t) * q0.array + t * near.array
        np.testing.assert_allclose(lerp(q0, -near, t).array, expected, atol=1e-12)


def test_squad_refuses_only_parameters_beyond_its_stated_bound():
    q = [Quaternion.from_axis_angle([0.0, 0.0, 1.0], a) for a in (0.1, 0.5, 0.3, 0.9)]
    at_the_bound = squad(*q, 1e150)  # "overflows for |t| > 1e150": the bound itself is fine
    assert np.isclose(at_the_bound.norm(), 1.0)
    with pytest.raises(ValueError, match=r"overflows for \|t\| > 1e\+150.*got 1e\+150"):
        squad(*q, np.nextafter(1e150, np.inf))
    with pytest.raises(ValueError, match=r"got 2e\+150$"):  # the value past the bound
        squad(*q, [0.5, 1e150, 2e150])


def test_an_angular_velocity_that_overflows_is_named():
    keys = Quaternion.from_axis_angle([0.0, 0.0, 1.0], np.array([0.0, 1.0]))
    with np.errstate(over="ignore"), pytest.raises(ValueError, match=r"^the angular velocity"):
        angular_velocity(keys, [0.0, 1e-310])  # 1 rad in 1e-310 s: beyond float64


def test_a_half_turn_key_between_equal_keys_has_the_key_as_its_bezier_controls():
    # the mirrored previous key is opposite the next one: no arc midpoint, no tangent
    a, b = bezier_controls([[1.0, 0, 0, 0], [0.0, 0, 0, 1], [1.0, 0, 0, 0]])
    np.testing.assert_array_equal(a.array[1], [0.0, 0, 0, 1])
    np.testing.assert_array_equal(b.array[1], [0.0, 0, 0, 1])


def _long_cross(a, b):
    return np.array(
        [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
    )


def _closed_forms(phi, rate):
    """The left Jacobian of SO(3) and its inverse applied to ``rate``, in 80-bit floats (where
    the closed forms' cancellation costs about 1e-14 relative at θ = 1e-3)."""
    phi, rate = np.asarray(phi, np.longdouble), np.asarray(rate, np.longdouble)
    theta = np.sqrt(np.sum(phi * phi))
    cross = _long_cross(phi, rate)
    twice = _long_cross(phi, cross)
    c1 = (1 - np.cos(theta)) / theta**2
    c2 = (theta - np.sin(theta)) / theta**3
    c3 = 1 / theta**2 - np.cos(theta / 2) / (2 * theta * np.sin(theta / 2))
    return rate + c1 * cross + c2 * twice, rate - cross / 2 + c3 * twice


@pytest.mark.parametrize("theta", [1e-3, 5e-3, 9.9e-3, 1.1e-2, 0.5, 3.0])
def test_the_series_and_the_closed_forms_of_the_so3_jacobians_agree(theta):
    # the small-angle branches (θ < 1e-2) are Taylor series: they must match the closed forms
    axis = np.array([2.0, -1.0, 2.0]) / 3.0
    phi, rate = theta * axis, np.array([0.3, 1.0, -0.7])
    dexp, dlog = _closed_forms(phi, rate)
    np.testing.assert_allclose(_dexp(phi, rate), dexp.astype(float), rtol=0, atol=2e-15)
    np.testing.assert_allclose(_dlog(phi, rate), dlog.astype(float), rtol=0, atol=2e-15)
    np.testing.assert_allclose(_dlog(phi, _dexp(phi, rate)), rate, rtol=0, atol=4e-15)


def test_the_so3_jacobians_are_the_identity_at_no_rotation():
    rate = np.array([0.3, 1.0, -0.7])
    np.testing.assert_array_equal(_dexp(np.zeros(3), rate), rate)
    np.testing.assert_array_equal(_dlog(np.zeros(3), rate), rate)


def test_opposite_slerp_keys_are_refused_with_the_way_out():
    q = Quaternion.from_axis_angle([0.0, 0.0, 1.0], 0.5)
    with pytest.raises(ValueError, match=r"^slerp between opposite quaternions .* or other keys$"):
        slerp(q, -q, 0.5, shortest=False)
