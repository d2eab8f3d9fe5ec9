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
from qanim.interpolate import angular_velocity, bezier, lerp, nlerp, sign_consistent, squad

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


def test_an_angular_velocity_that_overflows_is_named():
    keys = Quaternion.from_axis_angle([0.0, 0.0, 1.0], np.array([0.0, 1.0]))
    with np.errstate(over="ignore"), pytest.raises(ValueError, match=r"^the angular velocity"):
        angular_velocity(keys, [0.0, 1e-310])  # 1 rad in 1e-310 s: beyond float64
