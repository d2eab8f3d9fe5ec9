"""Inverse kinematics (qanim.ik): convergence per solver, limits at every iterate, the Euler
Jacobian's rank at gimbal lock, sign invariance, unreachable targets, bad input, fuzz."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from qanim import characters, ik
from qanim.joints import Joint
from qanim.quaternion import Quaternion
from qanim.skeleton import Skeleton
from tests.fuzzing import anything, attempt

FREE_ARM = Skeleton(  # the arm's bones with unlimited ball joints
    ["shoulder", "elbow", "wrist", "fingertip"],
    [-1, 0, 1, 2],
    [[0, 0, 1.4], [0.3, 0, 0], [0.25, 0, 0], [0.1, 0, 0]],
)
BENT = FREE_ARM.joints[1].rotation([0.0, -0.5, 0.0]).array
FREE_START = Quaternion(np.array([[1.0, 0, 0, 0], BENT, BENT, [1.0, 0, 0, 0]]))
FREE = Joint.ball("ZYX", (-180, -90, -180), (180, 90, 180), degrees=True)
SHOULDER = Skeleton(["shoulder", "hand"], [-1, 0], [[0, 0, 0], [0.5, 0, 0]], [FREE, Joint.fixed()])


def reachable_targets(skeleton, start, end, root, count, seed):
    """End positions of random allowed poses of the chain (the other joints as in start)."""
    chain = skeleton.chain(end)
    chain = chain[chain.index(skeleton.index(root)) if root else 0 :]
    rng = np.random.default_rng(seed)
    poses = [ik.random_pose(skeleton, rng, start, chain) for _ in range(count)]
    return [skeleton.forward_kinematics(p)[1][skeleton.index(end)] for p in poses]


def angle_to_allowed(joint: Joint, q: Quaternion) -> float:
    return float(q.angle_to(joint.limit(q)))


# ---- convergence --------------------------------------------------------------------------


@pytest.mark.parametrize("method", ["ccd", "dls", "fabrik"])
def test_free_chain_reaches_every_reachable_target_within_the_budget(method):
    # Without limits every solver but the Euler one reaches 1e-6 from a bent start: measured
    # worst cases 38 (CCD), 16 (DLS), 26 (FABRIK) iterations; budgets 200 / 100 / 100.
    for target in reachable_targets(FREE_ARM, FREE_START, "fingertip", None, 15, seed=1):
        result = ik.solve(FREE_ARM, FREE_START, "fingertip", target, method=method)
        assert result.converged and result.residual <= 1e-6, (method, result.message)
        assert result.reachable and result.iterations <= ik.BUDGETS[method]
        tip = FREE_ARM.forward_kinematics(result.rotations)[1][3]
        assert np.linalg.norm(tip - target) <= 1e-6


@pytest.mark.parametrize(
    ("skeleton", "end", "root", "method", "at_least"),
    [
        (characters.arm(), "fingertip", None, "dls", 9),
        (characters.arm(), "fingertip", None, "dls-euler", 9),
        (characters.arm(), "fingertip", None, "ccd", 7),
        (characters.humanoid(), "left_hand", "left_upper_arm", "dls", 9),
        (characters.humanoid(), "left_hand", "left_upper_arm", "ccd", 7),
    ],
    ids=["arm-dls", "arm-dls-euler", "arm-ccd", "humanoid-dls", "humanoid-ccd"],
)
def test_limited_chains_converge_on_most_targets(skeleton, end, root, method, at_least):
    # With limits the local solvers have no guarantee (a limit can block the way); the
    # honest claim, measured (benchmarks/bench_ik.py and the arm): from the middle pose DLS
    # reaches 1e-6 on 35-38 of 40 random allowed targets, CCD on 28-34 of 40; here at least
    # `at_least` of 10. Those that stop short still end below where they started.
    start = ik.middle_pose(skeleton)
    converged = 0
    for target in reachable_targets(skeleton, start, end, root, 10, seed=0):
        result = ik.solve(skeleton, start, end, target, method=method, root_joint=root)
        converged += result.converged
        assert result.residual <= result.history[0]
        assert result.iterations <= ik.BUDGETS[method]
    assert converged >= at_least


def test_fabrik_with_limits_keeps_skeleton_poses_and_improves():
    # FABRIK moves points, not joints: with hinges and limits it does not reach 1e-6 in
    # general (0 of 20 arm targets). Its guarantee here: every result is an allowed pose
    # and no farther from the target than the start.
    arm = characters.arm()
    start = ik.middle_pose(arm)
    for target in reachable_targets(arm, start, "fingertip", None, 5, seed=2):
        result = ik.solve(arm, start, "fingertip", target, method="fabrik")
        assert result.residual < result.history[0]
        for j, joint in enumerate(arm.joints):
            assert angle_to_allowed(joint, result.rotations[j]) <= 1e-6


@pytest.mark.parametrize("method", ik.METHODS)
def test_limits_hold_at_every_iteration(method):
    # The k-th iterate is the result of a run with max_iterations=k (the solvers are
    # deterministic), so every iterate can be inspected.
    arm = characters.arm()
    start = arm.rest_pose()
    target = np.array([0.1, 0.35, 1.2])  # pulls the elbow and the wrist against their limits
    for k in range(6):
        result = ik.solve(arm, start, "fingertip", target, method=method, max_iterations=k)
        assert result.iterations <= k
        for j, joint in enumerate(arm.joints):
            assert angle_to_allowed(joint, result.rotations[j]) <= 1e-6, (method, k, j)


def test_start_pose_outside_the_limits_is_made_allowed():
    arm = characters.arm()
    bad = Quaternion(
        np.array([[1.0, 0, 0, 0], [np.cos(0.5), 0, np.sin(0.5), 0], [1, 0, 0, 0], [1, 0, 0, 0]])
    )
    elbow = arm.joints[1]
    assert angle_to_allowed(elbow, bad[1]) > 0.1  # the elbow bent the wrong way
    result = ik.solve(arm, bad, "fingertip", [0.5, 0, 1.5], max_iterations=0)
    assert angle_to_allowed(elbow, result.rotations[1]) <= 1e-9


# ---- the Jacobian at gimbal lock ----------------------------------------------------------


def shoulder_pose(a: float, b: float, c: float) -> Quaternion:
    turn = Quaternion.from_euler([a, b, c], "ZYX", degrees=True).array
    return Quaternion(np.array([turn, [1.0, 0, 0, 0]]))


@pytest.mark.parametrize("b", [-90.0, 90.0])
def test_euler_jacobian_loses_rank_exactly_at_the_lock(b):
    rng = np.random.default_rng(3)
    for a, c in rng.uniform(-170, 170, (5, 2)):
        locked = ik.chain_jacobian(
            SHOULDER, shoulder_pose(a, b, c), "hand", euler=True, orientation=True
        )
        assert locked.shape == (6, 3)
        assert np.linalg.matrix_rank(locked, tol=1e-9) == 2
        rotvec = ik.chain_jacobian(SHOULDER, shoulder_pose(a, b, c), "hand", orientation=True)
        assert np.linalg.matrix_rank(rotvec, tol=1e-9) == 3


def test_euler_jacobian_has_full_rank_off_the_lock_and_rotation_vector_everywhere():
    # Sweep the middle angle up to 0.1° from the lock: the Euler Jacobian's smallest
    # singular value is positive off the lock; the rotation-vector one is ≥ 1 everywhere
    # (its orientation rows are the three orthonormal frame axes).
    for b in np.linspace(-89.9, 89.9, 41):
        pose = shoulder_pose(30.0, b, -20.0)
        s_euler = np.linalg.svd(
            ik.chain_jacobian(SHOULDER, pose, "hand", euler=True, orientation=True)
        )[1]
        s_rotvec = np.linalg.svd(ik.chain_jacobian(SHOULDER, pose, "hand", orientation=True))[1]
        assert s_euler[-1] > 1e-3
        assert s_rotvec[-1] >= 1 - 1e-12


def test_euler_solver_stalls_at_the_lock_where_the_rotation_vector_one_converges():
    goal = Quaternion.from_euler([40, 100, -30], "ZYX", degrees=True)  # 10° past the lock
    target = goal.rotate([0.5, 0, 0])
    kwargs = {"root_joint": "shoulder", "target_rotation": goal}
    rotvec = ik.solve(SHOULDER, SHOULDER.rest_pose(), "hand", target, "dls", **kwargs)
    euler = ik.solve(SHOULDER, SHOULDER.rest_pose(), "hand", target, "dls-euler", **kwargs)
    assert rotvec.converged and rotvec.iterations <= 10
    assert not euler.converged and euler.residual > 0.1
    assert euler.singular_values[-1, -1] < 1e-9  # it sits on the lock
    assert np.min(rotvec.singular_values[:, -1]) >= 1 - 1e-12


# ---- invariances, unreachable targets -----------------------------------------------------


@pytest.mark.parametrize("method", ik.METHODS)
def test_result_does_not_depend_on_the_sign_of_the_input_quaternions(method):
    arm = characters.arm()
    start = ik.middle_pose(arm)
    flipped = Quaternion(start.array * np.array([-1.0, 1.0, -1.0, -1.0])[:, None])
    target = reachable_targets(arm, start, "fingertip", None, 1, seed=4)[0]
    a = ik.solve(arm, start, "fingertip", target, method=method, max_iterations=20)
    b = ik.solve(arm, flipped, "fingertip", target, method=method, max_iterations=20)
    assert a.iterations == b.iterations
    np.testing.assert_allclose(a.history, b.history, atol=1e-9)
    np.testing.assert_allclose(
        np.abs(np.sum(a.rotations.array * b.rotations.array, -1)), 1, atol=1e-9
    )


@pytest.mark.parametrize(("method", "slack"), [("ccd", 1e-6), ("fabrik", 1e-6), ("dls", 1e-3)])
def test_unreachable_target_returns_the_chain_stretched_toward_it(method, slack):
    # CCD and FABRIK end on the straight chain; DLS creeps toward it (the straight chain is
    # singular, so its steps vanish) and ends within a millimetre of the closest reach.
    arm = characters.arm()
    target = np.array([2.0, 1.0, 2.0])
    result = ik.solve(
        arm, ik.middle_pose(arm), "fingertip", target, method=method, max_iterations=300
    )
    assert not result.reachable and not result.converged
    assert "out of reach" in result.message
    positions = arm.forward_kinematics(result.rotations)[1]
    closest = np.linalg.norm(target - positions[0]) - 0.65
    assert closest - 1e-12 <= result.residual <= closest + slack
    toward = (target - positions[0]) / np.linalg.norm(target - positions[0])
    bones = np.diff(positions, axis=0)
    assert np.all(bones @ toward >= np.linalg.norm(bones, axis=1) * (1 - 10 * slack))


def test_fabrik_passes_keep_bone_lengths_and_ends():
    points = FREE_ARM.forward_kinematics(FREE_START)[1]
    target = np.array([0.2, 0.3, 1.6])
    forward, backward = ik.fabrik_passes(points, target)
    lengths = np.linalg.norm(np.diff(points, axis=0), axis=1)
    assert np.allclose(forward[-1], target) and np.allclose(backward[0], points[0])
    for p in (forward, backward):
        assert np.allclose(np.linalg.norm(np.diff(p, axis=0), axis=1), lengths)


def test_hinge_angle_turns_u_onto_v_about_the_axis():
    rng = np.random.default_rng(5)
    for _ in range(20):
        axis = rng.normal(size=3)
        axis /= np.linalg.norm(axis)
        u, v = rng.normal(size=(2, 3))
        angle = ik.hinge_angle(axis, u, v)
        turned = Quaternion.from_axis_angle(axis, angle).rotate(u)
        sweep = np.linspace(-np.pi, np.pi, 721)
        distances = np.linalg.norm(Quaternion.from_axis_angle(axis, sweep).rotate(u) - v, axis=-1)
        assert np.linalg.norm(turned - v) <= distances.min() + 1e-12


# ---- bad input ----------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("change", "words"),
    [
        ({"end_joint": "nose"}, "no joint named 'nose'"),
        ({"end_joint": "elbow", "root_joint": "wrist"}, "is not below root joint 'wrist'"),
        ({"end_joint": "elbow", "root_joint": "elbow"}, "is not below root joint"),
        ({"target": [np.nan, 0, 1]}, "target"),
        ({"target": [0, 1]}, "target"),
        ({"local_rotations": Quaternion.identity(3)}, "local_rotations of shape (4,)"),
        ({"method": "jacobian"}, "unknown method 'jacobian'"),
        ({"tolerance": 0.0}, "tolerance"),
        ({"max_iterations": -1}, "max_iterations"),
        ({"method": "ccd", "target_rotation": Quaternion.identity()}, "target_rotation needs"),
    ],
)
def test_bad_input_raises_value_error_naming_it(change, words):
    arm = characters.arm()
    kwargs = {"local_rotations": arm.rest_pose(), "end_joint": "fingertip", "target": [0.5, 0, 1.4]}
    kwargs.update(change)
    with pytest.raises(ValueError, match=None) as error:
        ik.solve(arm, **kwargs)
    assert words in str(error.value)


def test_a_non_skeleton_is_a_type_error():
    with pytest.raises(TypeError, match="Skeleton"):
        ik.solve("arm", Quaternion.identity(4), "fingertip", [0, 0, 1])


@settings(max_examples=60, deadline=None)
@given(
    target=anything(3),
    rotations=anything(4),
    end=st.one_of(anything(), st.sampled_from(["fingertip", "wrist", 3, -1])),
    method=st.one_of(st.sampled_from(ik.METHODS), st.text(max_size=4)),
    tolerance=st.one_of(anything(), st.just(1e-6)),
)
def test_fuzz_solve(target, rotations, end, method, tolerance):
    arm = characters.arm()
    for start in (rotations, arm.rest_pose()):
        result = attempt(
            lambda *args: ik.solve(*args, max_iterations=3),
            arm,
            start,
            end,
            target,
            method,
            None,
            tolerance,
        )
        if result is not None:
            assert np.all(np.isfinite(result.rotations.array)) and np.isfinite(result.residual)
            assert result.rotations.shape == (4,)


def test_the_result_is_frozen_and_its_arrays_read_only():
    arm = characters.arm()
    result = ik.solve(arm, ik.middle_pose(arm), "fingertip", [0.4, 0.2, 1.5], "dls")
    for array in (result.history, result.singular_values, result.frames):
        with pytest.raises(ValueError, match="read-only"):
            array[0] = 0
    with pytest.raises(ValueError, match="tolerance"):
        ik.solve(arm, arm.rest_pose(), "fingertip", [0.4, 0.2, 1.5], tolerance=True)


def test_helpers_refuse_bad_input():
    arm = characters.arm()
    with pytest.raises(ValueError, match="axis"):
        ik.hinge_angle([0, 0, 0], [1, 0, 0], [0, 1, 0])
    with pytest.raises(ValueError, match="u must have shape"):
        ik.hinge_angle([0, 0, 1], [1, 0], [0, 1, 0])
    with pytest.raises(ValueError, match="3-vectors"):
        ik.hinge_angle([0, 0, 1], [[1, 0, 0]], [0, 1, 0])
    with pytest.raises(TypeError, match="Skeleton"):
        ik.middle_pose("arm")
    with pytest.raises(ValueError, match="start pose"):
        ik.random_pose(arm, 0, Quaternion.identity(3))
    with pytest.raises(ValueError, match="no joint named"):
        ik.random_pose(arm, 0, joints=["knee"])
    with pytest.raises(ValueError, match="points"):
        ik.fabrik_passes([[0, 0, 0]], [1, 0, 0])
    pose = ik.random_pose(arm, 0, joints=["elbow"])
    assert np.allclose(pose.array[[0, 2, 3]], [1, 0, 0, 0])


def test_the_live_target_caps_each_update_and_catches_up_from_there():
    # The explorer of chapter 10: at most per_update iterations per slider event, each warm
    # started from the last pose, so repeated updates on one target converge.
    from qanim.viz import ik_views

    body = characters.humanoid()
    explorer = ik_views.target_explorer(
        body, "left_hand", "left_upper_arm", start=ik.middle_pose(body), reach=0.3, per_update=2
    )
    explorer.controls["x"].value = 0.1  # an update, like a slider event
    readouts = [explorer._content["readout"]]
    for _ in range(8):
        explorer.redraw()
        readouts.append(explorer._content["readout"])
    counts = [int(text.split(": ")[1].split(" ")[0]) for text in readouts]
    assert max(counts) <= 2 and counts[0] == 2
    assert "not converged" in readouts[0] and "converged to" in readouts[-1]


@pytest.mark.parametrize("method", ik.METHODS)
def test_the_last_frame_is_the_forward_kinematics_of_the_result(method):
    # CCD and FABRIK turn the chain below a joint in place between exact refreshes: the
    # positions they report must still be those of the rotations returned (an update that
    # fed its own rounding back grew ×2.6 per sweep, 1e-6 m after 38 sweeps).
    for target in reachable_targets(FREE_ARM, FREE_START, "fingertip", None, 4, seed=1):
        result = ik.solve(FREE_ARM, FREE_START, "fingertip", target, method, tolerance=1e-12)
        positions = FREE_ARM.forward_kinematics(result.rotations)[1][list(result.chain)]
        assert np.abs(result.frames[-1] - positions).max() <= 1e-12
