"""Inverse kinematics (qanim.ik): convergence per solver, limits at every iterate, the Euler
Jacobian's rank at gimbal lock, sign invariance, unreachable targets, bad input, hostile input."""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path
from typing import ClassVar

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from numpy.testing import assert_allclose

from qanim import _kernels as kernels
from qanim import characters, constraints, ik
from qanim.ik import chain as ik_chain
from qanim.ik import fabrik as ik_fabrik
from qanim.ik import fabrik_passes, hinge_angle
from qanim.ik.ccd import CCD
from qanim.joints import Joint
from qanim.quaternion import Quaternion
from qanim.skeleton import Skeleton
from tests.hostile import anything, attempt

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


# ---- convergence --------------------------------------------------------------------------------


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


HUMANOID, ARM = characters.humanoid(), characters.arm()
CHAINS = {  # issue 14's chains: the humanoid's arm from the shoulder and from the clavicle
    "shoulder": (HUMANOID, "left_hand", "left_upper_arm"),
    "clavicle": (HUMANOID, "left_hand", "left_clavicle"),
    "arm": (ARM, "fingertip", None),  # chapter 10's arm: ball shoulder, hinge, universal
}


@pytest.mark.parametrize("method", ik.METHODS)
@pytest.mark.parametrize(
    ("chain", "seeds"), [("shoulder", (0, 1)), ("clavicle", (0, 1)), ("arm", (0,))]
)
def test_every_solver_reaches_every_reachable_target_within_the_budget(chain, seeds, method):
    # Issue 14: reachable targets (forward kinematics of random allowed poses) converge to
    # 1e-6 within the stated budget (ik.BUDGETS: 200 CCD sweeps, 100 iterations otherwise)
    # for every solver, cold from the middle pose: 80 targets per humanoid chain (seed 0 is
    # benchmarks/bench_ik.py's set), 40 for the arm. The iterations of every restart count.
    skeleton, end, root = CHAINS[chain]
    start = ik.middle_pose(skeleton)
    for seed in seeds:
        for target in reachable_targets(skeleton, start, end, root, 40, seed):
            result = ik.solve(skeleton, start, end, target, method=method, root_joint=root)
            assert result.converged and result.residual <= 1e-6, (chain, method, result.message)
            assert result.iterations <= ik.BUDGETS[method]
            assert len(result.history) == result.iterations + 1
            if method.startswith("dls"):
                assert len(result.singular_values) == result.iterations
            tip = skeleton.forward_kinematics(result.rotations)[1][skeleton.index(end)]
            assert np.linalg.norm(tip - target) <= 1e-6
            np.testing.assert_allclose(result.frames[-1, -1], tip, atol=1e-12)


@pytest.mark.parametrize(
    ("chain", "method", "at_least"),
    [
        ("shoulder", "ccd", 34),
        ("shoulder", "dls", 40),
        ("shoulder", "fabrik", 37),
        ("clavicle", "ccd", 37),
        ("clavicle", "dls", 39),
        ("clavicle", "fabrik", 37),
    ],
)
def test_single_runs_converge_on_most_targets(chain, method, at_least):
    # One run from the middle pose (restarts=0) has no guarantee with limits: a limit can
    # block the way (a local minimum). Measured on benchmarks/bench_ik.py's 40 targets: DLS
    # 40 and 39 (with its active set at the cone's edge; 35 and 38 without), CCD 34 and 37
    # (with Aitken's jumps; 28 and 34 without), FABRIK 37 and 37. Those that stop short
    # still end no farther than they started.
    skeleton, end, root = CHAINS[chain]
    start = ik.middle_pose(skeleton)
    converged = 0
    for target in reachable_targets(skeleton, start, end, root, 40, seed=0):
        result = ik.solve(skeleton, start, end, target, method, root, restarts=0)
        converged += result.converged
        assert result.residual <= result.history[0] and result.restarts == 0
    assert converged >= at_least


@pytest.mark.parametrize("method", ik.METHODS)
def test_limits_hold_at_every_iterate_across_restarts(method, monkeypatch):
    # Every iterate of every attempt — each start included — is a pose the joints allow:
    # each step is wrapped to check the chain's local rotations with joint.limit. 40 of the
    # clavicle chain's targets, where restarts happen for every method.
    skeleton, end, root = CHAINS["clavicle"]
    start, single = ik.middle_pose(skeleton), ik._attempt
    checked = []

    def check(run):
        off = [angle_to_allowed(j, Quaternion(q)) for j, q in zip(run.chain.joints, run.local)]
        assert max(off) <= 1e-9
        checked.append(run)

    def attempt(run, *args):
        step = run.iterate
        check(run)

        def checked_step():
            step()
            check(run)

        run.iterate = checked_step
        return single(run, *args)

    monkeypatch.setattr(ik, "_attempt", attempt)
    restarts = 0
    for target in reachable_targets(skeleton, start, end, root, 40, seed=0):
        checked.clear()
        result = ik.solve(skeleton, start, end, target, method=method, root_joint=root)
        assert len(checked) == result.iterations + result.restarts + 1  # each start, each step
        restarts += result.restarts
    assert restarts >= 1


def test_restarts_are_reproducible_and_zero_is_the_single_run():
    # The start poses of restarts come from a generator with a fixed seed: the same call
    # gives the same result; restarts=0 is the run from the given pose alone.
    skeleton, end, root = CHAINS["shoulder"]
    start = ik.middle_pose(skeleton)
    target = reachable_targets(skeleton, start, end, root, 16, seed=0)[15]  # a local minimum
    a, b = (ik.solve(skeleton, start, end, target, "fabrik", root) for _ in range(2))
    single = ik.solve(skeleton, start, end, target, "fabrik", root, restarts=0)
    assert a.converged and a.restarts >= 1 and not single.converged
    np.testing.assert_array_equal(a.rotations.array, b.rotations.array)
    np.testing.assert_array_equal(a.history, b.history)
    assert a.message == b.message and f"({a.restarts} restart" in a.message
    for restarts in (1, 2, 3):  # fewer restarts: the best attempt, whichever it was
        fewer = ik.solve(skeleton, start, end, target, "fabrik", root, restarts=restarts)
        assert fewer.restarts <= restarts and fewer.residual <= single.residual
        assert len(fewer.history) == fewer.iterations + 1 and fewer.residual <= fewer.history[-1]
        tip = skeleton.forward_kinematics(fewer.rotations)[1][skeleton.index(end)]
        assert np.linalg.norm(tip - target) == pytest.approx(fewer.residual, abs=1e-12)
        np.testing.assert_allclose(fewer.frames[-1, -1], tip, atol=1e-12)


def test_fabrik_with_limits_keeps_skeleton_poses_and_improves():
    # FABRIK with the limits built into its backward pass: every result is an allowed pose,
    # no farther from the target than the start (here 4 of these 5 arm targets reach 1e-6).
    arm = characters.arm()
    start = ik.middle_pose(arm)
    converged = 0
    for target in reachable_targets(arm, start, "fingertip", None, 5, seed=2):
        result = ik.solve(arm, start, "fingertip", target, method="fabrik")
        assert result.residual < result.history[0]
        converged += result.converged
        for j, joint in enumerate(arm.joints):
            assert angle_to_allowed(joint, result.rotations[j]) <= 1e-6
    assert converged >= 4


def test_fabrik_moves_the_points_as_free_fabrik_when_no_limit_binds():
    # Constraining the backward pass changes nothing where the joints can follow the points:
    # chapter 10's arm target, with the arm's joints and with free ball joints.
    arm = characters.arm()
    free = Skeleton(arm.names, arm.parents, arm.offsets)
    start = ik.middle_pose(arm)
    target = arm.forward_kinematics(ik.random_pose(arm, rng=0))[1][arm.index("fingertip")]
    limited = ik.solve(arm, start, "fingertip", target, method="fabrik")
    unlimited = ik.solve(free, start, "fingertip", target, method="fabrik")
    assert limited.converged and unlimited.converged
    assert limited.frames.shape == unlimited.frames.shape
    np.testing.assert_allclose(limited.frames, unlimited.frames, atol=1e-9)


def test_fabrik_turns_the_hinge_plane_toward_the_target():
    # The elbow's plane starts away from the target (a twist of the upper arm is needed): the
    # joint above the hinge turns about its own bone, so one backward pass puts the hinge's
    # plane through the target (the shortest arc alone never twists the bone).
    body = characters.humanoid()
    start = ik.middle_pose(body)
    chain = ["left_upper_arm", "left_forearm"]
    pose = ik.random_pose(body, 3, start, chain)
    target = body.forward_kinematics(pose)[1][body.index("left_hand")]
    one = ik.solve(body, start, "left_hand", target, "fabrik", "left_upper_arm", max_iterations=1)
    world, positions = body.forward_kinematics(one.rotations)
    upper, elbow = body.index("left_upper_arm"), body.index("left_forearm")
    axis = world[upper].rotate([0.0, 0.0, 1.0])  # the forearm's hinge axis (Z) in the world
    assert abs(axis @ (target - positions[elbow])) <= 1e-9 * np.linalg.norm(target)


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


# ---- the Jacobian at gimbal lock ----------------------------------------------------------------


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
    # One run from the identity (restarts=0): the restarts would start elsewhere.
    euler = ik.solve(
        SHOULDER, SHOULDER.rest_pose(), "hand", target, "dls-euler", **kwargs, restarts=0
    )
    assert rotvec.converged and rotvec.iterations <= 10 and rotvec.restarts == 0
    assert not euler.converged and euler.residual > 0.1
    assert euler.singular_values[-1, -1] < 1e-9  # it sits on the lock
    assert np.min(rotvec.singular_values[:, -1]) >= 1 - 1e-12
    # With restarts the Euler solver gets around the lock from another start pose, but only
    # after its first run stalled on it: the lock is still in its coordinates.
    around = ik.solve(SHOULDER, SHOULDER.rest_pose(), "hand", target, "dls-euler", **kwargs)
    assert around.converged and around.restarts >= 1
    stalled = int(np.argmax(euler.history < 0.2))  # the single run reaches its stall here
    np.testing.assert_array_equal(around.history[: stalled + 1], euler.history[: stalled + 1])


# ---- invariances, unreachable targets -----------------------------------------------------------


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
    assert not result.reachable and not result.converged and result.restarts == 0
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


# ---- bad input ----------------------------------------------------------------------------------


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
        ({"restarts": -1}, "restarts must be a non-negative integer"),
        ({"restarts": 1.5}, "restarts must be a non-negative integer"),
        ({"restarts": True}, "restarts must be a non-negative integer"),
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
def test_solve_on_hostile_input_gives_a_pose_or_a_clear_error(
    target, rotations, end, method, tolerance
):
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
    from qanim.figures import ch10

    body = characters.humanoid()
    explorer = ch10.target_explorer(
        body, "left_hand", "left_upper_arm", start=ik.middle_pose(body), reach=0.3, per_update=2
    )
    explorer.controls["x"].value = 0.1  # an update, like a slider event
    readout = explorer.views["readout"].widget
    readouts = [readout.value]
    for _ in range(8):
        explorer.redraw()
        readouts.append(readout.value)
    counts = [int(text.split(": ")[1].split(" ")[0]) for text in readouts]
    assert max(counts) <= 2 and counts[0] == 2
    assert "not converged" in readouts[0] and "converged to" in readouts[-1]


@pytest.mark.parametrize("root", ["left_upper_arm", "chest"])
def test_the_live_target_draws_the_forward_kinematics_of_each_result(root):
    # The explorer draws the chain from the solver's last frame when nothing else hangs below
    # the root joint (the upper arm), and by forward kinematics otherwise (the chest, which
    # carries the neck and the other arm): either way the pose's forward kinematics.
    from unittest import mock

    from qanim.figures import ch10
    from qanim.viz.scene import Bones

    body = characters.humanoid()
    start = ik.middle_pose(body)
    drawn, results = [], []
    draw, solve = Bones.set_positions, ik.solve

    def record_drawing(bones, positions):
        drawn.append(np.array(positions))
        draw(bones, positions)

    def record_solve(*args, **kwargs):
        results.append(solve(*args, **kwargs))
        return results[-1]

    with (
        mock.patch.object(Bones, "set_positions", record_drawing),
        mock.patch.object(ch10.ik, "solve", record_solve),
    ):
        explorer = ch10.target_explorer(body, "left_hand", root, start=start, reach=0.3)
        for k, method in enumerate(ik.METHODS):
            explorer.controls["method"].value = method
            explorer.controls["y"].value = 0.02 * (k + 1)
    centre = body.forward_kinematics(start)[1][body.index(root)]
    assert len(results) >= 4 and len(drawn) >= len(results)
    for result, points in zip(results, drawn[-len(results) :]):
        expected = body.forward_kinematics(result.rotations)[1] - centre
        np.testing.assert_allclose(points, expected, atol=1e-12)


@pytest.mark.parametrize("method", ik.METHODS)
def test_the_last_frame_is_the_forward_kinematics_of_the_result(method):
    # CCD and FABRIK turn the chain below a joint in place between exact refreshes: the
    # positions they report must still be those of the rotations returned (an update that
    # fed its own rounding back grew ×2.6 per sweep, 1e-6 m after 38 sweeps).
    for target in reachable_targets(FREE_ARM, FREE_START, "fingertip", None, 4, seed=1):
        result = ik.solve(FREE_ARM, FREE_START, "fingertip", target, method, tolerance=1e-12)
        positions = FREE_ARM.forward_kinematics(result.rotations)[1][list(result.chain)]
        assert np.abs(result.frames[-1] - positions).max() <= 1e-12


# ---- FABRIK's geometry and the float helpers of the hot paths -----------------------------------


def test_float_helpers_match_the_kernels():
    # The hot paths compute one quaternion product, one joint rotation, one turn about an
    # axis, one circle clamp, one matrix and one cross product in floats (a kernel call costs
    # more than the arithmetic); they must equal the kernels.
    rng = np.random.default_rng(8)
    for p, q in rng.normal(size=(50, 2, 4)):
        np.testing.assert_allclose(ik_chain.product(p, q), kernels.multiply(p, q), atol=1e-15)
    for letters in ("Y", "ZX", "ZYX"):
        for angles in rng.uniform(-4, 4, (30, len(letters))):
            found = ik_chain.axes_quaternion(letters, angles)
            np.testing.assert_allclose(found, kernels.axes_rotation(letters, angles), atol=1e-15)
    for axis, angle in zip(rng.normal(size=(50, 3)), rng.uniform(-7, 7, 50)):
        axis = kernels.unit_vector(axis)
        expected = kernels.to_matrix(kernels.axis_angle(axis, angle))
        np.testing.assert_allclose(ik_chain.axis_turn(axis, float(angle)), expected, atol=1e-15)
    for low, high in ((0.0, 2.6), (-0.5, 0.5), (1.7, 4.4), (-np.pi, np.pi), (0.3, 0.3)):
        for angle in np.linspace(-10, 10, 401):
            expected = float(constraints.clamp_angle(angle, low, high))
            assert ik_chain.clamped(float(angle), low, high) == pytest.approx(expected, abs=1e-12)
    for q, (u, v) in zip(rng.normal(size=(50, 4)), rng.normal(size=(50, 2, 3))):
        q = q / np.linalg.norm(q)
        np.testing.assert_allclose(ik_chain.matrix(q), kernels.to_matrix(q), atol=1e-15)
        np.testing.assert_array_equal(ik_chain.cross(u, v), np.cross(u, v))
    for letter, angle in zip("XYZ" * 10, rng.uniform(-7, 7, 30)):
        expected = kernels.to_matrix(kernels.axes_rotation(letter, [angle]))
        np.testing.assert_allclose(kernels.axis_matrix(letter, angle), expected, atol=1e-15)


def test_circle_solutions_solve_their_equation_and_rotated_is_a_rotation():
    rng = np.random.default_rng(9)
    for _ in range(100):
        axis = kernels.unit_vector(rng.normal(size=3))
        g, d = rng.normal(size=(2, 3))
        angle = rng.uniform(-np.pi, np.pi)
        turned = kernels.rotate(kernels.axis_angle(axis, angle), g)
        np.testing.assert_allclose(ik_chain.rotated(axis, angle, g), turned, atol=1e-12)
        solutions = ik_fabrik.circle_solutions(axis, g, d, turned @ d)
        assert min(abs(np.angle(np.exp(1j * (s - angle)))) for s in solutions) < 1e-6
        for s in solutions:
            assert -np.pi <= s <= np.pi
            assert ik_chain.rotated(axis, s, g) @ d == pytest.approx(turned @ d, abs=1e-9)


@pytest.mark.parametrize(
    ("skeleton", "joint"),
    [
        (characters.arm(), "wrist"),
        (characters.arm(), "elbow"),
        (characters.humanoid(), "left_clavicle"),
        (characters.humanoid(), "left_forearm"),
    ],
)
def test_aim_angles_find_every_direction_the_joint_allows(skeleton, joint):
    # For a direction the joint allows (its bone turned by angles from its box, any length),
    # FABRIK's aim gives angles in the box that point the bone exactly there.
    index = skeleton.index(joint)
    kind = skeleton.joints[index]
    bone = skeleton.offsets[list(skeleton.parents).index(index)]  # to the joint's child
    low, high = kind.box()
    rng = np.random.default_rng(10)
    for angles in rng.uniform(low, high, (30, kind.dof)):
        wanted = 2.5 * kernels.rotate(kernels.axes_rotation(kind.axes, angles), bone)
        found = ik_fabrik.aim_angles(kind, bone, wanted)
        assert np.all(found >= low - 1e-12) and np.all(found <= high + 1e-12)
        aimed = kernels.rotate(kernels.axes_rotation(kind.axes, found), bone)
        unit = wanted / np.linalg.norm(wanted)
        np.testing.assert_allclose(aimed / np.linalg.norm(aimed), unit, atol=1e-9)


def test_aitken_extrapolates_a_geometric_sequence_every_third_iteration():
    rng = np.random.default_rng(11)
    limit, away = rng.normal(size=(2, 4, 3))
    frames = [limit + 0.9**k * away for k in range(4)]
    np.testing.assert_allclose(ik_fabrik.aitken(frames[:3]), limit, atol=1e-12)
    assert ik_fabrik.aitken(frames) is frames[-1]  # 4 frames: not a third iteration
    assert ik_fabrik.aitken(frames[:2]) is frames[1]
    growing = [limit + 1.1**k * away for k in range(3)]  # ratio ≥ 1: no limit to jump to
    assert ik_fabrik.aitken(growing) is growing[-1]


# ---- the DLS active set, CCD's jumps, restarts in the live target -------------------------------


def _turned(q: np.ndarray, delta: np.ndarray) -> np.ndarray:
    """``q · exp(δ/2)``: the rotation-vector update of DLS."""
    return kernels.multiply(q, kernels.rotvec_to_quaternion(delta))


def _swing_and_twist(joint, q: np.ndarray) -> tuple[float, float]:
    swing, twist = constraints.swing_twist(Quaternion(q), joint.bone)
    twist = twist.array if twist.array[0] >= 0 else -twist.array
    along = twist[1:] @ np.array(joint.bone)
    swing_angle = 2 * float(np.arccos(min(1.0, abs(swing.array[0]))))
    return swing_angle, 2 * float(np.arctan2(along, twist[0]))


def test_cone_normals_point_out_of_the_limit_they_lie_on():
    # On the cone's edge (and at the twist limit) a step with a positive component along the
    # returned normal leaves the allowed set, to first order by exactly that component; a step
    # into the cone returns no normal. Finite differences of constraints.swing_twist.
    body = characters.humanoid()
    joint = body.joints[body.index("left_upper_arm")]
    rng = np.random.default_rng(3)
    low, high = [-np.pi, joint.twist_low], [np.pi, joint.twist_high]
    for direction, twist in rng.uniform(low, high, (20, 2)):
        edges = [([direction, joint.cone_angle, twist], 0), ([direction, 1.0, joint.twist_high], 1)]
        for angles, which in edges:
            q = joint.rotation(angles).array
            delta = rng.normal(size=3)
            normals = joint.limit_normals(q, delta)
            before = _swing_and_twist(joint, q)[which]
            after = _swing_and_twist(joint, _turned(q, 1e-7 * delta))[which]
            rate = (after - before) / 1e-7
            if rate > 1e-6:
                assert len(normals) == 1
                scale = np.sin(before) if which == 0 else 1.0  # d swing = d(−cos swing) / sin
                assert normals[0] @ delta / scale == pytest.approx(rate, rel=1e-4)
            elif rate < -1e-6:
                assert normals == []


def test_ball_normals_are_the_rates_of_the_euler_angles_at_a_face():
    # A ball joint with one Euler angle at an end of its box: a step pushing that angle out
    # gets one normal, that angle's rate per unit rotation vector (a finite difference of
    # the joint's own decomposition, taken inward); a step pushing it in gets none.
    joint = characters.arm().joints[0]  # ZYX, box (−90, −60, −80)° … (90, 170, 80)°
    low, high = joint.box()
    rng = np.random.default_rng(4)
    outward = 0
    for k in range(3):
        for end, sign in ((high, 1.0), (low, -1.0)):
            for _ in range(5):
                angles = rng.uniform(low + 0.2, high - 0.2)
                angles[k] = end[k]
                q = joint.rotation(angles).array
                delta = rng.normal(size=3)
                normals = joint.limit_normals(q, delta)
                inward = joint.allowed_angles(_turned(q, -1e-7 * delta))
                if inward is None:  # −δ leaves the box: δ pushes angle k in
                    assert normals == []
                    continue
                rate = (angles[k] - inward[k]) / 1e-7
                assert sign * rate > 0 and len(normals) == 1
                assert normals[0] @ delta == pytest.approx(rate, rel=1e-4)
                outward += 1
    assert outward >= 5


def test_ccd_jumps_never_move_the_end_away_and_speed_up_the_last_stretch():
    # Every third sweep CCD jumps to Aitken's extrapolation of its parameters, kept only if
    # the end ends nearer: on the free arm (no limits) and the arm, over 20 targets each, the
    # distance never grows from frame to frame (joint steps and jumps) within a run.
    for skeleton in (FREE_ARM, characters.arm()):
        start = FREE_START if skeleton is FREE_ARM else ik.middle_pose(skeleton)
        jumps = 0
        for target in reachable_targets(skeleton, start, "fingertip", None, 20, seed=6):
            run = ik.solve(skeleton, start, "fingertip", target, "ccd", restarts=0)
            gaps = np.linalg.norm(run.frames[:, -1] - target, axis=-1)
            assert np.all(np.diff(gaps) <= 1e-12)
            moving = sum(j.dof > 0 for j in skeleton.joints[:-1])
            extra = len(run.frames) - 1 - moving * run.iterations
            assert 0 <= extra <= run.iterations // 3
            jumps += extra
        assert jumps >= 10


def test_the_parameter_step_is_what_the_dls_update_applies():
    # CCD.parameter_step(before, after) recovers the step δ that ChainPose.stepped applied (angle
    # differences, and rotation vectors with q_after = q_before · exp(δ/2)): CCD's jumps move
    # along the same parameters DLS steps in. The arm's middle pose, steps too small to meet
    # a limit.
    arm = characters.arm()
    chain, indices, pose = ik_chain.chain_of(arm, ik.middle_pose(arm), "fingertip", None)
    run = CCD(chain, pose[indices], np.zeros(3), None, False, frozenset())
    sizes = run.sizes()
    assert sizes == [3, 1, 2] and 0 not in run.angles  # the ball shoulder by rotation vector
    for delta in np.random.default_rng(9).normal(scale=0.05, size=(20, 6)):
        after = run.stepped(run.local, run.angles, sizes, delta)
        step = run.parameter_step(run.parameters(), after)
        np.testing.assert_allclose(step, delta, atol=1e-12)


def test_the_live_target_never_restarts(monkeypatch):
    # A restart would jump the arm to another start pose mid-drag: the explorer solves with
    # restarts=0, even where its 12 iterations end short of the target.
    from qanim.figures import ch10

    calls, solve = [], ik.solve

    def spy(*args, **kwargs):
        calls.append(kwargs.get("restarts"))
        return solve(*args, **kwargs)

    monkeypatch.setattr(ik, "solve", spy)
    body = characters.humanoid()
    explorer = ch10.target_explorer(
        body, "left_hand", "left_upper_arm", start=ik.middle_pose(body), reach=0.3, per_update=2
    )
    for method in ik.METHODS:
        explorer.controls["method"].value = method
        explorer.controls["x"].value = 0.1 if explorer.controls["x"].value != 0.1 else -0.1
    assert calls and set(calls) == {0}


# ---- the textbook methods and qanim's extensions ------------------------------------------------


@pytest.mark.parametrize("method", ik.METHODS)
def test_extensions_true_is_the_default_and_false_runs_none(method):
    arm = characters.arm()
    target = reachable_targets(arm, ik.middle_pose(arm), "fingertip", None, 1, seed=3)[0]
    run = {
        name: ik.solve(arm, ik.middle_pose(arm), "fingertip", target, method, restarts=0, **kw)
        for name, kw in (
            ("default", {}),
            ("all", {"extensions": True}),
            ("named", {"extensions": ik.EXTENSIONS}),
            ("none", {"extensions": False}),
            ("empty", {"extensions": ()}),
        )
    }
    for same in ("all", "named"):
        np.testing.assert_array_equal(run[same].history, run["default"].history)
    np.testing.assert_array_equal(run["empty"].history, run["none"].history)


def test_plain_ccd_never_jumps_and_every_frame_is_one_joint_step():
    # Without "aitken" a CCD run has exactly one frame per joint step: 3 per sweep on the arm
    arm = characters.arm()
    for seed in range(6):
        target = reachable_targets(arm, ik.middle_pose(arm), "fingertip", None, 1, seed)[0]
        plain = ik.solve(
            arm, ik.middle_pose(arm), "fingertip", target, "ccd", restarts=0, extensions=False
        )
        assert len(plain.frames) == 1 + 3 * plain.iterations


def test_each_extension_buys_what_the_docstring_says():
    # The module docstring: Aitken's jumps speed up CCD; the twist toward the hinge's plane is
    # what lets FABRIK on a hinged arm converge at all; the active set speeds up DLS with a
    # joint on its limit (the humanoid's arm from the clavicle).
    arm = characters.arm()
    start = ik.middle_pose(arm)
    targets = reachable_targets(arm, start, "fingertip", None, 11, seed=0)

    def solved(method, extensions, skeleton=arm, begin=start, end="fingertip", root=None,
               goals=targets):  # fmt: skip
        runs = [ik.solve(skeleton, begin, end, g, method, root, restarts=0,
                         extensions=extensions) for g in goals]  # fmt: skip
        done = [r.iterations for r in runs if r.converged]
        return len(done), np.median(done) if done else np.inf

    assert solved("ccd", ["aitken"])[1] < solved("ccd", [])[1]
    assert solved("fabrik", ["hinge-twist"])[0] >= solved("fabrik", [])[0] + 5
    body = characters.humanoid()
    goals = reachable_targets(body, ik.middle_pose(body), "left_hand", "left_clavicle", 20, 10)
    kw = {"skeleton": body, "begin": ik.middle_pose(body), "end": "left_hand",
          "root": "left_clavicle", "goals": goals}  # fmt: skip
    assert solved("dls", ["active-set"], **kw)[1] < solved("dls", [], **kw)[1]


@pytest.mark.parametrize(
    ("extensions", "error", "words"),
    [
        ("aitken", TypeError, "collection of names"),
        (1, TypeError, "collection of names"),
        (["aitken", "jumps"], ValueError, "unknown extensions ['jumps']"),
        ([3], ValueError, "expected names from aitken"),
    ],
)
def test_bad_extensions_are_refused_naming_them(extensions, error, words):
    arm = characters.arm()
    with pytest.raises(error) as raised:
        ik.solve(arm, arm.rest_pose(), "fingertip", [0.3, 0, 1.4], extensions=extensions)
    assert "extensions" in str(raised.value) and words in str(raised.value)


# ---- symmetric starts (issue 25) ----------------------------------------------------------------

STRAIGHT = Skeleton(
    ["a", "b", "c", "end"], [-1, 0, 1, 2], [[0, 0, 0], [1, 0, 0], [1, 0, 0], [1, 0, 0]]
)


@pytest.mark.parametrize("method", ["ccd", "dls", "fabrik"])
@pytest.mark.parametrize("restarts", [0, 20])
@pytest.mark.parametrize("extensions", [True, False])
def test_a_straight_chain_with_the_target_straight_behind_its_root_moves(
    method, restarts, extensions
):
    # Straight along +x, target at −x: every column of J is ⊥ the error and every shortest arc
    # undefined, so no first-order step leaves the start; the nudge does. Unreachable (10 m,
    # chain 3 m): the chain is stretched toward it, residual 7 (it stayed at 13 before).
    kw = {"restarts": restarts, "extensions": extensions, "max_iterations": 300}
    far = ik.solve(STRAIGHT, STRAIGHT.rest_pose(), "end", [-10, 0, 0], method, **kw)
    assert not far.reachable and far.residual == pytest.approx(7, abs=1e-3)
    assert "stretched toward it" in far.message
    # Reachable straight behind (1 m): a single run gets there too (it stayed 4 m away)
    near = ik.solve(STRAIGHT, STRAIGHT.rest_pose(), "end", [-1, 0, 0], method, **kw)
    assert near.residual < 1e-5, near.message


def test_the_nudge_is_reproducible_and_only_for_a_start_that_does_not_move():
    one, two = (ik.solve(STRAIGHT, STRAIGHT.rest_pose(), "end", [-2, 0, 0], "dls", restarts=0)
                for _ in range(2))  # fmt: skip
    np.testing.assert_array_equal(one.frames, two.frames)
    assert np.max(np.abs(one.frames[1] - one.frames[0])) > 1e-3  # the nudge moved it
    # a start the first iteration moves is not nudged: its first frame is the plain step's
    arm = characters.arm()
    target = reachable_targets(arm, ik.middle_pose(arm), "fingertip", None, 1, seed=2)[0]
    run = ik.solve(arm, ik.middle_pose(arm), "fingertip", target, "dls", max_iterations=1,
                   restarts=0)  # fmt: skip
    assert run.history[1] < run.history[0]


def converged_within_limits(arm: Skeleton, method: str) -> int:
    """How many of 10 targets of random allowed poses ``method`` reaches with the "tip" from
    the middle pose, each result checked to be allowed by every joint."""
    start = ik.middle_pose(arm)
    converged = 0
    for target in reachable_targets(arm, start, "tip", None, 10, seed=0):
        result = ik.solve(arm, start, "tip", target, method)
        converged += result.converged
        for joint, q in zip(arm.joints, result.rotations):
            assert angle_to_allowed(joint, q) <= 1e-9
    return converged


@pytest.mark.parametrize("method", ik.METHODS)
def test_a_ball_joint_of_a_proper_euler_order_is_solved(method):
    # A ZXZ shoulder: its Euler order is its own (no letter is added to complete it, as for a
    # hinge or a universal joint). 10 targets of random allowed poses, each result allowed.
    shoulder = Joint.ball("ZXZ", (-170, 10, -90), (170, 120, 90), degrees=True)
    joints = [shoulder, Joint.hinge("Y", 0, 150, degrees=True), Joint.fixed()]
    arm = Skeleton(["shoulder", "elbow", "tip"], [-1, 0, 1], [[0, 0, 0], [0.3, 0, 0],
                   [0.25, 0, 0]], joints)  # fmt: skip
    assert converged_within_limits(arm, method) == 10


# ---- a joint kind qanim.ik has never seen -------------------------------------------------


@dataclass(frozen=True)
class AxisHinge(Joint):
    """1 DOF about any unit axis, the angle in ``[low, high]``: only :class:`Joint`'s
    interface, moved by a rotation vector (the default of :attr:`Joint.ik_motions`)."""

    kind: ClassVar[str] = "axis hinge"
    axis: tuple[float, float, float]
    low: float
    high: float

    @property
    def dof(self) -> int:
        return 1

    def rotation(self, angles, degrees=False):
        return Quaternion.from_axis_angle(self.axis, np.asarray(angles, float)[..., 0])

    def box(self):
        return np.array([self.low]), np.array([self.high])

    def limit(self, q):
        twist = constraints.swing_twist(Quaternion(q).normalized(), self.axis)[1].array
        angle = 2 * np.arctan2(twist[..., 1:] @ np.array(self.axis), twist[..., 0])
        return self.rotation(constraints.clamp_angle(angle, self.low, self.high)[..., None])


@pytest.mark.parametrize("method", ik.METHODS)
def test_a_joint_kind_defined_outside_qanim_is_moved_within_its_limits(method):
    # A new kind is one class with the Joint interface: every solver moves it and keeps it
    # allowed; CCD and DLS reach the targets of 10 random allowed poses (measured 10 and 8).
    # FABRIK aims a rotation-vector joint by the shortest arc, which never turns the hinge's
    # plane (its hinge-twist is for joints moved through their own angles), and "dls-euler"
    # moves the ball shoulder through its Euler angles: fewer of these converge.
    elbow = AxisHinge((np.sqrt(0.5), np.sqrt(0.5), 0.0), 0.0, 2.5)
    shoulder = Joint.ball("ZYX", (-90, -60, -80), (90, 80, 80), degrees=True)
    joints = [shoulder, elbow, Joint.fixed()]
    offsets = [[0, 0, 0], [0.3, 0, 0], [0.25, 0, 0]]
    arm = Skeleton(["shoulder", "elbow", "tip"], [-1, 0, 1], offsets, joints)
    assert converged_within_limits(arm, method) >= {"ccd": 9, "dls": 7}.get(method, 0)


# ---- recorded results of fixed problems ---------------------------------------------------

RECORDED = Path(__file__).parent / "data" / "ik_results.json"


def fixed_problems() -> dict[str, tuple]:
    """About 60 solves, ``label → (skeleton, start, end, target, method, root, options)``:
    every solver on chapter 10's arm, the humanoid's arm from the shoulder and the clavicle
    and the free arm, with all extensions and with none (``restarts=0``), unreachable
    targets, each extension alone, orientation targets at and off the lock, the straight
    start, other damping, step and budget."""
    body, arm = characters.humanoid(), characters.arm()
    chains = {
        "arm": (arm, ik.middle_pose(arm), "fingertip", None),
        "shoulder": (body, ik.middle_pose(body), "left_hand", "left_upper_arm"),
        "clavicle": (body, ik.middle_pose(body), "left_hand", "left_clavicle"),
        "free": (FREE_ARM, FREE_START, "fingertip", None),
        "lock": (SHOULDER, SHOULDER.rest_pose(), "hand", None),
        "straight": (FREE_ARM, FREE_ARM.rest_pose(), "fingertip", None),
    }
    rng = np.random.default_rng(2026)

    def reachable(name):
        skeleton, start, end, root = chains[name]
        path = skeleton.chain(end)
        pose = ik.random_pose(skeleton, rng, start, path[path.index(skeleton.index(root or 0)) :])
        return skeleton.forward_kinematics(pose)[1][skeleton.index(end)]

    none = {"extensions": False, "restarts": 0}
    goal = Quaternion.from_euler([40, 100, -30], "ZYX", degrees=True)
    turn = Quaternion.from_euler([10, 20, 30], "ZYX", degrees=True)
    cases = [(n, m, reachable(n), o) for n in list(chains)[:4] for m in ik.METHODS
             for o in ({}, none)]  # fmt: skip
    cases += [(n, m, np.array([3.0, -2.0, 4.0]), {}) for n in ("arm", "shoulder")
              for m in ik.METHODS]  # fmt: skip
    for method, alone in (("ccd", ["aitken"]), ("fabrik", ["hinge-twist"]),
                          ("fabrik", ["lay-blocked"]), ("fabrik", ["aitken", "lay-blocked"]),
                          ("dls", ["active-set"])):  # fmt: skip
        cases.append(("clavicle", method, reachable("clavicle"), {"extensions": alone,
                                                                  "restarts": 2}))  # fmt: skip
    for method in ("dls", "dls-euler"):
        lock = {"target_rotation": goal, "restarts": 0}
        cases.append(("lock", method, goal.rotate([0.5, 0, 0]), lock))
    cases.append(("arm", "dls", reachable("arm"), {"target_rotation": turn, "max_iterations": 30}))
    cases += [("straight", m, np.array([-0.4, 0.0, 1.4]), {}) for m in ik.METHODS]
    cases.append(("arm", "dls", reachable("arm"), {"damping": 0.1, "max_step": 0.1,
                                                   "tolerance": 1e-9}))  # fmt: skip
    cases.append(("shoulder", "ccd", reachable("shoulder"), {"max_iterations": 5, "restarts": 3}))
    problems = {}
    for k, (name, method, target, options) in enumerate(cases):
        skeleton, start, end, root = chains[name]
        label = f"{k:02d} {name} {method} {sorted(options)}"
        problems[label] = (skeleton, start, end, target, method, root, options)
    return problems


def _summary(result: ik.Result) -> dict:
    """What a solve returned: everything, but the frames and singular values only by their
    count, the last frame and a weighted sum."""
    weights = np.arange(1, len(result.frames) + 1)[:, None, None]
    out = {
        "rotations": result.rotations.array[list(result.chain)].tolist(),
        "iterations": result.iterations,
        "residual": result.residual,
        "converged": result.converged,
        "reachable": result.reachable,
        "message": result.message,
        "history": result.history.tolist(),
        "restarts": result.restarts,
        "frame_count": len(result.frames),
        "last_frame": result.frames[-1].tolist(),
        "frames_sum": float(np.sum(weights * result.frames)),
    }
    if result.singular_values is not None:
        values = result.singular_values
        out["singular_count"] = len(values)
        out["singular_sum"] = float(np.sum(values * weights[: len(values), 0]))
    return out


def record_results() -> None:
    """Write :data:`RECORDED` anew: the summary of each fixed problem whose result a start
    moved by 1e-12 rad leaves within 1e-9 (a few runs amplify rounding: a result that
    another machine's rounding could change is left out)."""
    recorded = {}
    for label, (skeleton, start, end, target, method, root, options) in fixed_problems().items():
        result = ik.solve(skeleton, start, end, target, method, root, **options)
        moved = Quaternion(start.array * (1 + 1e-12 * np.arange(len(skeleton)))[:, None])
        again = ik.solve(skeleton, moved.normalized(), end, target, method, root, **options)
        change = np.max(np.abs(result.rotations.array - again.rotations.array))
        if change <= 1e-9 and result.iterations == again.iterations:
            recorded[label] = _summary(result)
    RECORDED.write_text(json.dumps(recorded, indent=0) + "\n", encoding="utf-8")


def test_solve_gives_the_recorded_results_of_fixed_problems():
    # The results of about 50 fixed problems (every solver, extensions, limits, unreachable
    # and orientation targets, restarts) as recorded: a change to the solvers that alters a
    # result must say so here (record_results() writes the file anew).
    recorded = json.loads(RECORDED.read_text(encoding="utf-8"))
    problems = fixed_problems()
    assert len(recorded) >= 45 and set(recorded) <= set(problems)
    for label, expected in recorded.items():
        skeleton, start, end, target, method, root, options = problems[label]
        found = _summary(ik.solve(skeleton, start, end, target, method, root, **options))
        assert found.keys() == expected.keys(), label
        for key, value in expected.items():
            if isinstance(value, (str, bool, int)):
                assert found[key] == value, (label, key)
            else:
                np.testing.assert_allclose(found[key], value, rtol=0, atol=1e-9, err_msg=label)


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
