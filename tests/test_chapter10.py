"""Chapter 10's claims, each checked as the chapter states it (the sentence quoted in the test's
docstring): the sweeps behind the short cells of the chapter.

The Euler-angle claims are re-computed here with scipy's rotations and a DLS written
independently of the chapter's cells (the orientation error as a rotation vector, as
``ik.solve``'s)."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from qanim import characters, ik
from qanim.joints import Joint
from qanim.quaternion import Quaternion
from qanim.skeleton import Skeleton

ARM = characters.arm()
START = ik.middle_pose(ARM)
TARGETS = [ARM.forward_kinematics(ik.random_pose(ARM, rng=s))[1][-1] for s in range(11)]
FREE_ARM = Skeleton(ARM.names, ARM.parents, ARM.offsets)
BODY = characters.humanoid()
BODY_START = ik.middle_pose(BODY)
HAND = np.array([0.5, 0.0, 0.0])
BALL = Joint.ball("ZYX", (-180, -90, -180), (180, 90, 180), degrees=True)
SHOULDER = Skeleton(["shoulder", "hand"], [-1, 0], [[0, 0, 0], HAND], [BALL, Joint.fixed()])


def humanoid_goals(root: str, count: int = 40) -> list[np.ndarray]:
    """The chapter's random reachable targets of the humanoid's left hand from ``root``."""
    chain = BODY.chain("left_hand")
    joints = chain[chain.index(BODY.index(root)) :]
    rng = np.random.default_rng(10)
    poses = [ik.random_pose(BODY, rng, BODY_START, joints) for _ in range(count)]
    return [BODY.forward_kinematics(p)[1][BODY.index("left_hand")] for p in poses]


def tally(method, extensions, on_body=None):
    """Single runs: (reached, median iterations of those reached) on the arm's 11 targets, or
    on the humanoid's 40 from ``on_body`` (the root joint)."""
    if on_body is None:
        runs = [
            ik.solve(ARM, START, "fingertip", t, method, restarts=0, extensions=extensions)
            for t in TARGETS
        ]
    else:
        runs = [
            ik.solve(BODY, BODY_START, "left_hand", g, method, on_body, restarts=0,
                     extensions=extensions)
            for g in humanoid_goals(on_body)
        ]  # fmt: skip
    done = [r.iterations for r in runs if r.converged]
    return len(done), float(np.median(done)) if done else None


# ---- CCD ----------------------------------------------------------------------------------------


def test_plain_ccd_never_moves_the_fingertip_away_and_its_last_stretch_is_geometric():
    """The chapter says:

    "… with limits that is not guaranteed … but on the chapter's 11 targets it never
    happened (… with the arm's joints and with free ball joints). … once within 1 cm, each
    sweep takes off about the same share of what is left, sweep after sweep — a nearly fixed
    factor within a run, and from run to run anything up to 0.98 or more, which would take
    hundreds of sweeps to 1e-6 m.\""""
    largest, spreads = [], []
    for skeleton in (ARM, FREE_ARM):
        for t in TARGETS:
            run = ik.solve(skeleton, START, "fingertip", t, "ccd", restarts=0, extensions=False)
            gaps = np.linalg.norm(run.frames[:, -1] - t, axis=-1)
            assert np.all(np.diff(gaps) <= 1e-12)
            h = run.history
            factors = (h[1:] / h[:-1])[h[:-1] <= 0.01]
            largest.append(factors.max() if factors.size else 0)
            if factors.size > 2:
                spreads.append(np.ptp(factors[1:]))
    assert max(largest) > 0.98
    assert np.log(1e-6 / 1e-2) / np.log(max(largest)) > 100  # sweeps from 1 cm at that factor
    assert max(spreads) < 0.03


def test_aitken_jumps_for_ccd():
    """The chapter says:

    "The jumps cut the median sweeps by 40 % or more (20 → 12 on the arm, 13.5 → 7.5 on
    the humanoid) and let more single runs arrive (8 → 9 of 11, 32 → 38 of 40).\""""
    assert tally("ccd", []) == (8, 20.0)
    assert tally("ccd", ["aitken"]) == (9, 12.0)
    assert tally("ccd", [], "left_upper_arm") == (32, 13.5)
    assert tally("ccd", ["aitken"], "left_upper_arm") == (38, 7.5)


# ---- DLS ----------------------------------------------------------------------------------------


def test_the_damped_step_never_exceeds_the_error_over_twice_lambda():
    """The chapter says:

    "In a direction of singular value σ the step is σ/(σ² + λ²) times the error's
    component … and never more than 1/(2λ), reached at σ = λ.\" Over random Jacobians,
    errors and λ, the SVD form equals Jᵀ(JJᵀ + λ²I)⁻¹e and |Δθ| ≤ |e|/(2λ)."""
    rng = np.random.default_rng(0)
    for _ in range(500):
        J = rng.normal(size=(3, 6)) * rng.uniform(0, 2, size=(3, 1))
        e, lam = rng.normal(size=3), rng.uniform(1e-3, 1)
        step = J.T @ np.linalg.solve(J @ J.T + lam**2 * np.eye(3), e)
        U, s, Vt = np.linalg.svd(J, full_matrices=False)
        assert np.allclose(step, Vt.T @ (s / (s**2 + lam**2) * (U.T @ e)))
        assert np.linalg.norm(step) <= np.linalg.norm(e) / (2 * lam) * (1 + 1e-12)
    sigma = np.linspace(0, 10, 100001)
    assert np.argmax(sigma / (sigma**2 + 0.5**2)) == 5000  # σ = λ = 0.5


def test_the_active_set_for_dls():
    """The chapter's table "DLS [] … DLS ['active-set'] …" from the clavicle: the active set
    brings single runs from 37 to 40 of 40 and the median iterations from 32 to 7."""
    assert tally("dls", [], "left_clavicle") == (37, 32.0)
    assert tally("dls", ["active-set"], "left_clavicle") == (40, 7.0)


# ---- Euler angles -------------------------------------------------------------------------------


def test_the_euler_jacobian_at_both_poles_and_the_rotation_vector_everywhere():
    """The chapter says:

    "At b = ±90° … J loses rank"; "the rotation rows alone have singular values 1 and
    σ_min ≥ 1 everywhere" (100 random shoulder rotations)."""
    for b in (-90, 90):
        q = Quaternion.from_euler([30, b, -20], "ZYX", degrees=True).array
        pose = Quaternion(np.array([q, [1, 0, 0, 0]]))
        J = ik.chain_jacobian(SHOULDER, pose, "hand", euler=True, orientation=True)
        assert np.linalg.svd(J, compute_uv=False)[-1] < 1e-12
    for q in Quaternion.random(100, rng=1):
        pose = Quaternion(np.array([q.array, [1, 0, 0, 0]]))
        J = ik.chain_jacobian(SHOULDER, pose, "hand", orientation=True)
        assert np.linalg.svd(J, compute_uv=False)[-1] >= 1 - 1e-12


def _error(x, goal: Rotation) -> np.ndarray:
    """Hand error and the rotation vector from ZYX angles x (radians) to ``goal``."""
    R = Rotation.from_euler("ZYX", x)
    return np.concatenate([goal.apply(HAND) - R.apply(HAND), (goal * R.inv()).as_rotvec()])


def _jacobian(x) -> np.ndarray:
    """Columns a_k × p over a_k for the ZYX axes e_z, R_Z(a) e_y, R_Z(a) R_Y(b) e_x."""
    axes = [
        np.array([0.0, 0.0, 1.0]),
        Rotation.from_euler("Z", x[0]).apply([0.0, 1.0, 0.0]),
        Rotation.from_euler("ZY", x[:2]).apply([1.0, 0.0, 0.0]),
    ]
    p = Rotation.from_euler("ZYX", x).apply(HAND)
    return np.column_stack([np.concatenate([np.cross(a, p), a]) for a in axes])


def _euler_dls(goal: Rotation, b_max: float, wrap: str, start=(0.0, 0.0, 0.0)):
    """Iterations to 1e-6 of a ZYX DLS (λ = 0.02 scaled below 1 cm, at most 0.5 rad per
    angle), the angles in ``wrap`` on circles, the others held in a, c ∈ [−π, π],
    b ∈ [−b_max, b_max] (degrees); ``None`` when 50 iterations do not reach it."""
    x, high = np.radians(start), np.radians([180.0, b_max, 180.0])
    circle = np.array([n in wrap for n in "abc"])
    for k in range(50):
        e = _error(x, goal)
        r = np.linalg.norm(e)
        if r <= 1e-6:
            return k
        J = _jacobian(x)
        lam = 0.02 * min(1.0, r / 0.01)
        step = np.linalg.solve(J.T @ J + lam**2 * np.eye(3), J.T @ e)  # = Jᵀ(JJᵀ + λ²I)⁻¹e
        step *= min(1.0, 0.5 / np.max(np.abs(step)))
        x = np.where(
            circle, (x + step + np.pi) % (2 * np.pi) - np.pi, np.clip(x + step, -high, high)
        )
    return None


def _goals(b_max: float) -> list[Rotation]:
    """The chapter's 100 random goal rotations (``Quaternion.random(100, rng=5)``) whose
    middle ZYX angle lies in [−b_max, b_max]."""
    goals = [Rotation.from_quat(np.roll(q.array, -1)) for q in Quaternion.random(100, rng=5)]
    return [g for g in goals if abs(g.as_euler("ZYX", degrees=True)[1]) <= b_max]


@pytest.mark.parametrize(
    ("b_max", "wrap", "reached", "of"),
    [(180, "abc", 100, 100), (90, "ac", 97, 100), (90, "", 87, 100), (60, "", 75, 85),
     (60, "ac", 85, 85)],
)  # fmt: skip
def test_the_stalls_come_from_the_walls_of_the_angle_box(b_max, wrap, reached, of):
    """The chapter says:

    "With no walls every goal is reached … Hold a and c in [−180°, 180°] and 13 of the 100
    stall — and they stall just the same with b held in ±60°, where there is no lock anywhere
    (10 of 85). Wrapping a and c takes those stalls away: with b's wall at ±60° no run
    stalls. … The one wall a one-to-one ZYX box cannot do without is b's, at ±90° … there
    it costs 3 of 100\""""
    goals = _goals(b_max)
    assert len(goals) == of
    assert sum(_euler_dls(g, b_max, wrap) is not None for g in goals) == reached


def test_without_walls_the_goal_exactly_at_the_lock_is_reached():
    """The chapter says:

    "With no walls every goal is reached, even one exactly at the lock, where σ_min is 0";
    and 10° and 89° past the pole."""
    for b in (90, 100, 179):
        goal = Rotation.from_euler("ZYX", [40, b, -30], degrees=True)
        assert _euler_dls(goal, 180, "abc") is not None
    lock = np.radians([40, 90, -30])
    assert np.linalg.svd(_jacobian(lock), compute_uv=False)[-1] < 1e-12


def test_at_the_chapters_stall_the_bound_blocks_a_well_conditioned_step():
    """The chapter says:

    "None of the error lies in the lost direction (a share of about 10⁻¹⁴: rounding) … The
    step asks b for about +10° — to the goal's 100° — through a column with σ = 1.12 … with
    b's column taken out … no useful step is left." And "the Euler solver restarted gets to
    (40°, 100°, −30°) too"; the single run stops at (40°, 90°, −30°)."""
    goal = Rotation.from_euler("ZYX", [40, 100, -30], degrees=True)
    stop = np.radians([40, 90, -30])
    e, J = _error(stop, goal), _jacobian(stop)
    _, s, Vt = np.linalg.svd(J, full_matrices=False)
    assert np.allclose(s, [np.sqrt(2), np.sqrt(1.25), 0], atol=1e-9)
    for off in (1e-3, 1e-5, 1e-7):  # the output direction whose σ → 0 as b → 90°
        lost = np.linalg.svd(_jacobian(stop - [0, np.radians(off), 0]))[0][:, 2]
        assert abs(lost @ e) < 1e-9 * np.linalg.norm(e)
        if off == 1e-3:  # the chapter's 0.001° off the lock
            assert 1e-15 < abs(lost @ e) / np.linalg.norm(e) < 1e-13
    step = np.degrees(np.linalg.pinv(J, rcond=1e-9) @ e)
    assert np.allclose(step, [0, 10, 0], atol=0.05)
    assert np.allclose(np.abs(Vt[1]), [0, 1, 0], atol=1e-9)  # σ = 1.118 is b's column
    held = J.copy()
    held[:, 1] = 0
    assert np.allclose(np.linalg.pinv(held, rcond=1e-9) @ e, 0, atol=1e-9)
    q = Quaternion.from_euler([40, 100, -30], "ZYX", degrees=True)
    single = ik.solve(SHOULDER, SHOULDER.rest_pose(), "hand", q.rotate(HAND), "dls-euler",
                      target_rotation=q, restarts=0)  # fmt: skip
    locked = Quaternion.from_euler([40, 90, -30], "ZYX", degrees=True)
    assert not single.converged and float(single.rotations[0].angle_to(locked)) < 1e-6
    again = ik.solve(SHOULDER, SHOULDER.rest_pose(), "hand", q.rotate(HAND), "dls-euler",
                     target_rotation=q)  # fmt: skip
    assert again.converged and again.restarts >= 1


def test_near_the_lock_the_steps_blow_up_and_the_damped_solver_slows_down():
    """The chapter says:

    "As b₀ → 90°, σ_min falls in proportion to cos b₀ and the undamped step for the same
    10° turn grows like 1/σ_min: tens, hundreds, thousands of degrees … Damping caps the
    step … and the solver still gets there, in more iterations.\""""
    rows, counts = [], []
    for b0 in (0, 60, 80, 89, 89.9, 89.99):
        x0 = np.radians([20, b0, -10])
        U, s, _ = np.linalg.svd(_jacobian(x0)[3:])
        goal = Rotation.from_rotvec(np.radians(10) * U[:, -1]) * Rotation.from_euler("ZYX", x0)
        undamped = np.degrees(np.max(np.abs(np.linalg.pinv(_jacobian(x0)) @ _error(x0, goal))))
        rows.append((s[-1], undamped))
        counts.append(_euler_dls(goal, 180, "abc", (20, b0, -10)))
    sigma, undamped = np.array(rows).T
    near = np.cos(np.radians([89, 89.9, 89.99]))
    assert np.allclose(sigma[3:] / near, sigma[3] / near[0], rtol=1e-3)  # ∝ cos b₀
    assert np.allclose(undamped[1:] * sigma[1:], undamped[1] * sigma[1], rtol=0.05)  # ∝ 1/σ_min
    assert 50 < undamped[2] < 100 and 500 < undamped[3] < 1000 and undamped[4] > 5000
    assert None not in counts and counts == sorted(counts) and counts[-1] > counts[0]


def test_more_joints_do_not_take_the_lock_away():
    """The chapter says:

    "with the arm's shoulder at the lock its three Euler columns span only two directions,
    and the arm's whole 6 × 6 Jacobian (position and orientation) has rank 5 (… 20 such
    poses); a position target alone … keeps rank 3.\""""
    low, high = ARM.joints[0].box()
    assert low[1] < np.pi / 2 < high[1]  # the arm's shoulder has the lock inside its range
    for k, (a, c) in enumerate(np.random.default_rng(4).uniform(-1.2, 1.2, (20, 2))):
        pose = ik.random_pose(ARM, rng=k).array.copy()
        pose[0] = ARM.joints[0].rotation([a, np.pi / 2, c]).array
        J = ik.chain_jacobian(ARM, Quaternion(pose), "fingertip", euler=True, orientation=True)
        ranks = [np.linalg.matrix_rank(m, tol=1e-9) for m in (J[:, :3], J, J[:3])]
        assert ranks == [2, 5, 3]


# ---- FABRIK -------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("extensions", "arm", "humanoid"),
    [
        ([], (1, 12.0), (0, None)),
        (["hinge-twist"], (5, 14.0), (32, 8.0)),
        (["hinge-twist", "lay-blocked"], (10, 12.0), (35, 8.0)),
        (list(ik.EXTENSIONS), (10, 8.0), (39, 6.0)),
    ],
)
def test_what_each_fabrik_extension_buys(extensions, arm, humanoid):
    """The chapter says:

    "Plain FABRIK on the hinged arms almost never arrives (1 of 11, 0 of 40 …). The twist
    helps both, most on the humanoid (1 → 5 of 11, 0 → 32 of 40); laying blocked bones then
    brings 5 of the arm's 6 left (10 of 11) and 3 of the humanoid's 8 (35 of 40); and the
    Aitken jumps cut the iterations (12 → 8 and 8 → 6) and reach 4 more of the humanoid's.\""""
    assert tally("fabrik", extensions) == arm
    assert tally("fabrik", extensions, "left_upper_arm") == humanoid


def test_plain_fabrik_on_free_ball_joints():
    """The chapter says:

    "(… on free ball joints 10 of 11)\""""
    runs = [ik.solve(FREE_ARM, START, "fingertip", t, "fabrik", restarts=0, extensions=False)
            for t in TARGETS]  # fmt: skip
    assert sum(r.converged for r in runs) == 10


def test_the_way_round_starts_along_the_null_direction_and_the_lock_wall_leaves_one_turn():
    """The chapter says:

    "… starts along the null direction (δa, δb, δc) ∝ (1, 0, 1): at b = 90°, a and c
    turning together change nothing"; "On that wall a and c turn the shoulder about the same
    axis, so a run held against it can turn the shoulder in one direction only, where a wall
    at ±60° leaves it two.\""""
    stop = np.radians([40, 90, -30])
    null = np.linalg.svd(_jacobian(stop))[2][-1]
    assert np.allclose(np.abs(null), [1 / np.sqrt(2), 0, 1 / np.sqrt(2)], atol=1e-12)
    assert null[0] * null[2] > 0
    turned = Rotation.from_euler("ZYX", stop + np.radians(180) * np.array([1, 0, 1]))
    other = Rotation.from_euler("ZYX", [-140, 90, 150], degrees=True)
    assert (turned * other.inv()).magnitude() < 1e-12
    for b, rank in ((90, 1), (-90, 1), (60, 2), (-60, 2)):
        orientation_columns = _jacobian(np.radians([40, b, -30]))[3:, [0, 2]]
        assert np.linalg.matrix_rank(orientation_columns, tol=1e-9) == rank


def test_fabrik_without_the_jumps_takes_more_than_1000_iterations_on_the_nearly_straight_arm():
    """The chapter says:

    "… the whole reach takes under 30 iterations (without the jumps it is
    still 1e-5 m away after 1000)." The humanoid's arm, the elbow bent 3°."""
    pose = ik.random_pose(BODY, 0, BODY_START, ["left_upper_arm"]).array.copy()
    elbow = BODY.index("left_forearm")
    pose[elbow] = BODY.joints[elbow].rotation([3.0], degrees=True).array
    nearly = BODY.forward_kinematics(Quaternion(pose))[1][BODY.index("left_hand")]
    kw = {"restarts": 0, "max_iterations": 1000}
    with_jumps = ik.solve(BODY, BODY_START, "left_hand", nearly, "fabrik", "left_upper_arm", **kw)
    without = ik.solve(BODY, BODY_START, "left_hand", nearly, "fabrik", "left_upper_arm",
                       extensions=["hinge-twist", "lay-blocked"], **kw)  # fmt: skip
    assert with_jumps.converged and with_jumps.iterations < 30
    assert without.iterations == 1000 and 1e-5 <= without.residual < 2e-5


# ---- limits, restarts, and the humanoid's two DLS -----------------------------------------------


def _single(skeleton, start, end, target, method, root=None, extensions=True):
    return ik.solve(skeleton, start, end, target, method, root, restarts=0, extensions=extensions)


def test_some_runs_that_stop_short_are_slow_and_some_are_stuck():
    """The chapter says:

    "Some were only slow, still closing in when their budget ran out: plain CCD on the arm's
    target 1 was 7.2 × 10⁻⁴ m away after 200 sweeps, its last ten taking off 13 % of that.
    Others were stuck: CCD, with or without the Aitken jumps, on the arm's targets 5 and 7
    and the humanoid's goals 20 and 24 ended every sweep after the first at the same
    distance.\""""
    slow = _single(ARM, START, "fingertip", TARGETS[1], "ccd", extensions=False)
    assert not slow.converged and slow.iterations == ik.BUDGETS["ccd"]
    assert round(slow.residual, 5) == 7.2e-4
    assert round(1 - slow.history[-1] / slow.history[-11], 2) == 0.13
    assert np.all(np.diff(slow.history[-11:]) < 0)  # still closing in, sweep after sweep
    goals = humanoid_goals("left_upper_arm")
    stuck = [(ARM, START, "fingertip", TARGETS[k], None) for k in (5, 7)]
    stuck += [(BODY, BODY_START, "left_hand", goals[k], "left_upper_arm") for k in (20, 24)]
    for skeleton, start, end, target, root in stuck:
        for extensions in ([], ["aitken"]):
            run = _single(skeleton, start, end, target, "ccd", root, extensions)
            assert not run.converged and run.iterations < 20
            assert np.ptp(run.history[1:]) < 1e-12  # metres: the same distance, to rounding


def test_restarts_reach_every_target_the_single_runs_miss():
    """The chapter says:

    "Single runs miss 6 of the 240; with restarts every one of these 80 targets is reached by
    every solver within its budget, after at most 2 restarts.\""""
    missed, most = 0, 0
    for root in ("left_upper_arm", "left_clavicle"):
        for goal in humanoid_goals(root):
            for method in ("ccd", "dls", "fabrik"):
                missed += not _single(BODY, BODY_START, "left_hand", goal, method, root).converged
                again = ik.solve(BODY, BODY_START, "left_hand", goal, method, root)
                assert again.converged and again.iterations <= ik.BUDGETS[method]
                most = max(most, again.restarts)
    assert (missed, most) == (6, 2)


def test_on_the_humanoids_arm_dls_euler_is_dls():
    """The chapter says:

    "on this arm it computes exactly what "dls" does, since the two differ only on ball
    joints and the arm has none": bit for bit, single runs and with restarts, from both roots."""
    chain = BODY.chain("left_hand")
    arm_joints = chain[chain.index(BODY.index("left_clavicle")) :]
    assert not any(BODY.joints[j].kind == "ball" for j in arm_joints)
    for root in ("left_upper_arm", "left_clavicle"):
        for goal in humanoid_goals(root, 20):
            for options in ({"restarts": 0}, {}):  # single runs, and with the default restarts
                runs = [ik.solve(BODY, BODY_START, "left_hand", goal, m, root, **options)
                        for m in ("dls", "dls-euler")]  # fmt: skip
                assert np.array_equal(runs[0].rotations.array, runs[1].rotations.array)
                assert np.array_equal(runs[0].history, runs[1].history)
