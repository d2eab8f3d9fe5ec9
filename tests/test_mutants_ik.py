"""Properties of qanim.ik that mutation testing found untested (issue 16).

Each test states a documented property or a hand-computed reference value.
"""

from __future__ import annotations

import numpy as np
import pytest
from numpy.testing import assert_allclose

from qanim.ik import fabrik_passes, hinge_angle


@pytest.mark.parametrize(
    ("u", "v"), [([0, 0, 2.0], [1.0, 0, 0]), ([1.0, 0, 0], [0, 0, -3.0])], ids=["u", "v"]
)
def test_the_hinge_step_is_zero_when_a_projection_vanishes(u, v):
    assert hinge_angle([0, 0, 1], u, v) == 0.0


def test_the_hinge_step_by_hand():
    # about z, (1, 0, 5) projects to x and (−1, 1, −2) to (−1, 1): 135° counter-clockwise
    assert hinge_angle([0, 0, 3], [1, 0, 5], [-1, 1, -2]) == pytest.approx(3 * np.pi / 4)
    assert hinge_angle([0, 0, -1], [1, 0, 5], [-1, 1, -2]) == pytest.approx(-3 * np.pi / 4)


def test_fabrik_passes_by_hand():
    # a straight two-bone chain along x, target straight above the root at height 2
    points = np.array([[0.0, 0, 0], [1.0, 0, 0], [2.0, 0, 0]])
    forward, backward = fabrik_passes(points, [0.0, 2.0, 0.0])
    # forward: the end on the target; the middle 1 from it toward (1, 0, 0); the root 1 further
    middle = np.array([0.0, 2.0, 0.0]) + (np.array([1.0, -2.0, 0.0]) / np.sqrt(5))
    assert_allclose(forward[2], [0.0, 2.0, 0.0])
    assert_allclose(forward[1], middle)
    assert_allclose(np.linalg.norm(forward[0] - forward[1]), 1.0)
    # backward: the root back at the origin, each bone 1 long toward the forward pass
    assert_allclose(backward[0], [0.0, 0.0, 0.0])
    assert_allclose(backward[1], middle / np.linalg.norm(middle))
    assert_allclose(np.linalg.norm(np.diff(backward, axis=0), axis=-1), [1.0, 1.0])
