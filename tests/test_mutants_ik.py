"""Properties of qanim.ik that mutation testing found untested (issue 16).

Each test states a documented property or a hand-computed reference value.
"""

from __future__ import annotations

import numpy as np
import pytest
from numpy.testing import assert_allclose

from qanim import characters, ik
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


@pytest.mark.parametrize("bad", ["u", "v"])
def test_hinge_angle_names_the_vector_that_is_not_finite(bad):
    vectors = {"u": [1.0, 0, 0], "v": [0, 1.0, 0], bad: [np.nan, 0, 0]}
    with pytest.raises(ValueError, match=rf"^{bad} must be finite"):
        hinge_angle([0, 0, 1], vectors["u"], vectors["v"])


def test_chain_jacobian_columns_and_rows():
    # Rows: the end's position (3), with orientation=True also its rotation (3). Columns: the
    # moving joints' parameters from the root joint; the end joint's own rotation only moves
    # with an orientation (it turns the end without moving it: zero position rows, unit axes).
    arm = characters.arm()
    pose = ik.middle_pose(arm)
    position = ik.chain_jacobian(arm, pose, "wrist")
    assert position.shape == (3, 4)  # shoulder 3 (rotation vector) + elbow 1
    full = ik.chain_jacobian(arm, pose, "wrist", orientation=True)
    assert full.shape == (6, 6)  # + the wrist's two angles
    assert_allclose(full[:3, :4], position)
    assert_allclose(full[:3, 4:], 0.0, atol=1e-12)
    assert_allclose(np.linalg.norm(full[3:], axis=0), 1.0)
    body = characters.humanoid()
    arm_only = ik.chain_jacobian(body, ik.middle_pose(body), "left_hand", "left_upper_arm")
    assert arm_only.shape == (3, 4)  # cone and twist 3 + hinge 1, from the root joint given
    whole = ik.chain_jacobian(body, ik.middle_pose(body), "left_hand")
    assert whole.shape[1] > 4 and np.allclose(whole[:, -4:], arm_only)


def test_dls_drops_the_angles_held_at_a_limit():
    # The humanoid's arm from the clavicle (a universal joint with a small box): angles at a
    # limit that the step pushes further are dropped from J and the step solved again
    # (module docstring). Measured on these 10 targets: all converge, median 6 iterations;
    # without the dropping 9 converge, median 25.5.
    body = characters.humanoid()
    start = ik.middle_pose(body)
    path = body.chain("left_hand")
    chain = path[path.index(body.index("left_clavicle")) :]
    rng = np.random.default_rng(0)
    poses = [ik.random_pose(body, rng, start, chain) for _ in range(10)]
    targets = [body.forward_kinematics(p)[1][body.index("left_hand")] for p in poses]
    runs = [ik.solve(body, start, "left_hand", t, "dls", "left_clavicle") for t in targets]
    assert all(run.converged for run in runs)
    assert np.median([run.iterations for run in runs]) <= 8


def test_the_quadratic_form_is_the_rotation_matrix_of_every_unit_quaternion():
    # R(q) = (q ⊗ q) T: built once at import, so call the builder itself (mutmut switches a
    # mutant on only inside a call)
    from qanim import _kernels
    from qanim._kernels import _quadratic_form

    q = np.random.default_rng(16).normal(size=(200, 4))
    q /= np.linalg.norm(q, axis=-1, keepdims=True)
    pairs = (q[:, :, None] * q[:, None, :]).reshape(-1, 16)
    assert_allclose(pairs @ _quadratic_form(), _kernels.to_matrix(q).reshape(-1, 9), atol=1e-14)


@pytest.mark.parametrize(
    ("points", "target", "names"),
    [
        ([[0, 0], [1, 0]], [1, 0, 0], r"points must have shape \(\.\.\., 3\), got shape \(2, 2\)"),
        ([[0, 0, 0], [1, 0, 0]], [1, 0], r"target must have shape \(\.\.\., 3\), got shape \(2,\)"),
        ([[0, 0, np.nan], [1, 0, 0]], [1, 0, 0], "points must be finite"),
        ([[0, 0, 0], [1, 0, 0]], [np.inf, 0, 0], "target must be finite"),
    ],
)
def test_fabrik_passes_name_the_argument_that_is_wrong(points, target, names):
    with pytest.raises(ValueError, match=names):
        fabrik_passes(points, target)


def test_fabrik_passes_move_a_single_bone():
    # one bone of length 2 from the origin; target (0, 3, 0): forward puts the end on the
    # target and the root 2 below it, backward pins the root back and points the bone up
    forward, backward = fabrik_passes([[0, 0, 0], [2, 0, 0]], [0, 3, 0])
    assert_allclose(forward, [[0, 1, 0], [0, 3, 0]], atol=1e-15)
    assert_allclose(backward, [[0, 0, 0], [0, 2, 0]], atol=1e-15)
