"""Chapter 10's claims, each checked as the chapter states it (the sentence quoted in the test's
docstring): the sweeps behind the short cells of the chapter.

The Euler-angle claims are re-computed here with scipy's rotations and a DLS written
independently of the chapter's cells (the orientation error as a rotation vector, as
``ik.solve``'s).

``ANSWERS``: answers to the chapter's checkers, one :class:`tests.checkers.Answer` each, run by
``tests/test_checkers.py``; below the table, the checkers' own tests."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy import optimize
from scipy.spatial.transform import Rotation

from qanim import Quaternion, characters, ik
from qanim.exercises import ch10
from qanim.joints import Joint
from qanim.skeleton import Skeleton
from tests.checkers import MISTAKE, NEAR_MISS, RIGHT, Answer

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


# ---- the checkers: answers a student might write, and the verdict each gets ---------------


def _det_by_finite_differences(l1, l2, theta2, h=1e-6):
    def p(t1, t2):
        return np.array(
            [l1 * np.cos(t1) + l2 * np.cos(t1 + t2), l1 * np.sin(t1) + l2 * np.sin(t1 + t2)]
        )

    J = np.column_stack(
        [(p(h, theta2) - p(-h, theta2)) / (2 * h), (p(0, theta2 + h) - p(0, theta2 - h)) / (2 * h)]
    )
    return np.linalg.det(J)


def _scanned(l1, l2):
    """A numerical student: the sign changes of det J over a grid, refined by bisection."""
    grid = np.linspace(-np.pi + 0.1, np.pi + 0.1, 64)
    det = [_det_by_finite_differences(l1, l2, t) for t in grid]
    roots = []
    for a, b, da, db in zip(grid, grid[1:], det, det[1:]):
        if da * db < 0:
            for _ in range(60):
                m = 0.5 * (a + b)
                a, b = (m, b) if _det_by_finite_differences(l1, l2, m) * da > 0 else (a, m)
            roots.append(0.5 * (a + b))
    return roots


def _newton_from(l1, l2, guess):
    """A numerical student: Newton on det J = l₁ l₂ sin θ₂ (scipy's, from a guess past π)."""
    return optimize.newton(lambda t: l1 * l2 * np.sin(t), guess, tol=1e-14)


def _bracketed(l1, l2):
    """A numerical student: the sign changes of sin θ₂ on a grid past π, refined by brentq."""
    grid = np.linspace(-0.1, 3.3, 35)
    det = l1 * l2 * np.sin(grid)
    return [
        optimize.brentq(lambda t: l1 * l2 * np.sin(t), lo, hi, xtol=1e-15)
        for lo, hi, dlo, dhi in zip(grid, grid[1:], det, det[1:])
        if dlo * dhi < 0
    ]


def _by_simulation(sigma, lam, shrink):
    """A numerical student: damped steps on a 2 × 2 Jacobian with singular values σ and 1,
    counted until the error's component along σ's output direction is at most ``shrink``."""

    def turn(angle):
        return np.array([[np.cos(angle), -np.sin(angle)], [np.sin(angle), np.cos(angle)]])

    J = turn(0.3) @ np.diag([sigma, 1.0]) @ turn(1.1).T
    u = turn(0.3)[:, 0]  # the output direction of σ

    def step(e):
        return e - J @ (J.T @ np.linalg.solve(J @ J.T + lam**2 * np.eye(2), e))

    e, steps = u.copy(), 0
    while u @ e > shrink:
        e, steps = step(e), steps + 1
    return u @ step(u), steps


def _by_loop(sigma, lam, shrink):
    left, share, steps = 1 - sigma * sigma / (sigma**2 + lam**2), 1.0, 0
    while share > shrink:
        share, steps = share * left, steps + 1
    return left, steps


def _left(s, lam):
    return lam**2 / (s**2 + lam**2)


def _count(left, shrink, rounding=math.ceil):
    return rounding(math.log(shrink) / math.log(left))


def _null_by_svd(b):
    """A numerical student: the null space of the Euler Jacobian's rotation rows at the pole."""
    ball = Joint.ball("ZYX", (-180, -90, -180), (180, 90, 180), degrees=True)
    shoulder = Skeleton(["s", "h"], [-1, 0], [[0, 0, 0], [0.5, 0, 0]], [ball, Joint.fixed()])
    q = Quaternion.from_euler([0.4, b, -0.3], "ZYX").array
    J = ik.chain_jacobian(
        shoulder, Quaternion(np.array([q, [1, 0, 0, 0]])), "h", euler=True, orientation=True
    )
    return np.linalg.svd(J)[2][-1]


def _null_by_finite_differences(b, a=2.5, c=-1.2, h=1e-6):
    """A numerical student: the null space of a finite-difference Jacobian of R's entries."""

    def entries(x):
        return Quaternion.from_euler(x, "ZYX").to_matrix().ravel()

    x = np.array([a, b, c])
    J = np.column_stack([(entries(x + h * d) - entries(x - h * d)) / (2 * h) for d in np.eye(3)])
    return np.linalg.svd(J)[2][-1]


def _null_of_the_axes(b, a=0.4, c=-0.3):
    """A numerical student: the null space of the three Euler axes stacked as columns."""
    last = [np.cos(a) * np.cos(b), np.sin(a) * np.cos(b), -np.sin(b)]  # R_Z(a) R_Y(b) e_x
    axes = [[0, 0, 1], [-np.sin(a), np.cos(a), 0], last]
    return np.linalg.svd(np.column_stack(axes))[2][-1]


def _null_by_trying(b):
    """A student who turns a by t and c by ±t and keeps the sign that changes nothing."""
    base = Quaternion.from_euler([0.4, b, -0.3], "ZYX")
    for sign in (1, -1):
        turned = Quaternion.from_euler([0.4 + 0.2, b, -0.3 + sign * 0.2], "ZYX")
        if float(base.angle_to(turned)) < 1e-9:
            return [1, 0, sign]
    return [0, 0, 0]


ANSWERS = [
    Answer(ch10.check_elbow_singularities, "[0, np.pi]", lambda l1, l2: [0, np.pi], RIGHT),
    Answer(ch10.check_elbow_singularities, "another order, a tuple",
        lambda l1, l2: (np.pi, 0.0),
        RIGHT),
    Answer(ch10.check_elbow_singularities, "−π is the same turn as π",
        lambda l1, l2: np.array([0.0, -np.pi]),
        RIGHT),
    Answer(ch10.check_elbow_singularities, "2π is the straight arm again",
        lambda l1, l2: [2 * np.pi, np.pi],
        RIGHT),
    Answer(ch10.check_elbow_singularities, "π named twice",
        lambda l1, l2: [0, np.pi, -np.pi],
        RIGHT),
    Answer(ch10.check_elbow_singularities, "cos θ₂ = ±1",
        lambda l1, l2: np.arccos([1.0, -1.0]),
        RIGHT),
    Answer(ch10.check_elbow_singularities, "[0, 3 * np.pi]", lambda l1, l2: [0, 3 * np.pi], RIGHT),
    Answer(ch10.check_elbow_singularities, "numerical, within 1e-9", _scanned, RIGHT),
    Answer(ch10.check_elbow_singularities, "one ulp past π: the same turn",
        lambda l1, l2: [0, np.pi + 4e-16],
        RIGHT),
    Answer(ch10.check_elbow_singularities, "[0, np.pi + 1e-12]",
        lambda l1, l2: [0, np.pi + 1e-12],
        RIGHT),
    Answer(ch10.check_elbow_singularities, "[-1e-12, np.pi - 1e-12]",
        lambda l1, l2: [-1e-12, np.pi - 1e-12],
        RIGHT),
    Answer(ch10.check_elbow_singularities, "right",
        lambda l1, l2: [_newton_from(l1, l2, 3.3), _newton_from(l1, l2, 0.2)],
        RIGHT),
    Answer(ch10.check_elbow_singularities, "−π + ε is the turn π + ε",
        lambda l1, l2: [-np.pi + 1e-12, 1e-12],
        RIGHT),
    Answer(ch10.check_elbow_singularities, "a sign-change grid past π, refined by brentq",
        _bracketed,
        RIGHT),
    Answer(ch10.check_elbow_singularities, "straight only",
        lambda l1, l2: [0.0],
        MISTAKE, "folded back"),
    Answer(ch10.check_elbow_singularities, "cosine zeros",
        lambda l1, l2: [-np.pi / 2, np.pi / 2],
        MISTAKE, "right-angled elbow"),
    Answer(ch10.check_elbow_singularities, "degrees",
        lambda l1, l2: [0, 180],
        MISTAKE, "in degrees"),
    Answer(ch10.check_elbow_singularities, "folded only", lambda l1, l2: [np.pi], MISTAKE),
    Answer(ch10.check_elbow_singularities, "lengths matter",
        lambda l1, l2: [0, np.pi] if l1 == l2 else [0],
        MISTAKE),
    Answer(ch10.check_elbow_singularities, "near miss",
        lambda l1, l2: [0, np.pi - 1e-4],
        NEAR_MISS),
    Answer(ch10.check_elbow_singularities, "an extra angle",
        lambda l1, l2: [0, np.pi / 2, np.pi],
        MISTAKE),
    Answer(ch10.check_elbow_singularities, "nothing", lambda l1, l2: [], MISTAKE),
    Answer(ch10.check_elbow_singularities, "nan", lambda l1, l2: [np.nan, np.pi], MISTAKE),
    Answer(ch10.check_elbow_singularities, "θ₁ instead",
        lambda l1, l2: [np.arctan2(l2, l1), np.pi],
        MISTAKE),
    Answer(ch10.check_damped_steps, "(_left(s, lam), _count(_left(s, lam), shrink))",
        lambda s, lam, shrink: (_left(s, lam), _count(_left(s, lam), shrink)),
        RIGHT),
    Answer(ch10.check_damped_steps, "right (1)",
        lambda s, lam, shrink: [
            1 / (1 + (s / lam) ** 2),
            -math.log(shrink) / math.log1p((s / lam) ** 2) // 1 + 1,
        ],
        RIGHT),
    Answer(ch10.check_damped_steps, "right (2)",
        lambda s, lam, shrink: np.array(
            [1 - s**2 / (s**2 + lam**2), np.ceil(np.log10(shrink) / np.log10(_left(s, lam)))]
        ),
        RIGHT),
    Answer(ch10.check_damped_steps, "right (3)",
        lambda s, lam, shrink: (np.float64(_left(s, lam)), np.int64(_count(_left(s, lam), shrink))),
        RIGHT),
    Answer(ch10.check_damped_steps, "by loop", _by_loop, RIGHT),
    Answer(ch10.check_damped_steps, "numerical, on a real 2 × 2 Jacobian", _by_simulation, RIGHT),
    Answer(ch10.check_damped_steps, "taken off",
        lambda s, lam, shrink: ch10._taken_off(s, lam, shrink),
        MISTAKE, "takes off"),
    Answer(ch10.check_damped_steps, "rounded down",
        lambda s, lam, shrink: (_left(s, lam), _count(_left(s, lam), shrink, math.floor)),
        MISTAKE, "one step short"),
    Answer(ch10.check_damped_steps, "λ unsquared",
        lambda s, lam, shrink: (lam / (s**2 + lam), _count(lam / (s**2 + lam), shrink)),
        MISTAKE, "enters squared"),
    Answer(ch10.check_damped_steps, "undamped",
        lambda s, lam, shrink: (0.0, 1),
        MISTAKE, "pseudo-inverse"),
    Answer(ch10.check_damped_steps, "the gain as what is left",
        lambda s, lam, shrink: (s / (s**2 + lam**2), 1),
        MISTAKE),
    Answer(ch10.check_damped_steps, "swapped",
        lambda s, lam, shrink: ch10._damped_steps(s, lam, shrink)[::-1],
        MISTAKE),
    Answer(ch10.check_damped_steps, "steps only",
        lambda s, lam, shrink: ch10._damped_steps(s, lam, shrink)[1],
        MISTAKE),
    Answer(ch10.check_damped_steps, "one too many",
        lambda s, lam, shrink: ch10._damped_steps(s, lam, shrink) + [0, 1],
        MISTAKE),
    Answer(ch10.check_damped_steps, "σ/λ unsquared",
        lambda s, lam, shrink: (lam / (s + lam), _count(lam / (s + lam), shrink)),
        MISTAKE),
    Answer(ch10.check_damped_steps, "near miss",
        lambda s, lam, shrink: ch10._damped_steps(s, lam, shrink) + [1e-4, 0],
        NEAR_MISS),
    Answer(ch10.check_damped_steps, "unrounded",
        lambda s, lam, shrink: (_left(s, lam), _count(_left(s, lam), shrink, float)),
        MISTAKE, "whole steps"),
    Answer(ch10.check_null_direction, "[1, 0, np.sign(b)]", lambda b: [1, 0, np.sign(b)], RIGHT),
    Answer(ch10.check_null_direction, "the other sign, unit",
        lambda b: -np.array([1, 0, np.sign(b)]) / np.sqrt(2),
        RIGHT),
    Answer(ch10.check_null_direction, "sin(±π/2) = ±1, a multiple",
        lambda b: (3.0, 0.0, 3.0 * np.sin(b)),
        RIGHT),
    Answer(ch10.check_null_direction, "[np.sin(b), 0, 1]", lambda b: [np.sin(b), 0, 1], RIGHT),
    Answer(ch10.check_null_direction, "a (1, 3) row",
        lambda b: np.array([[1, 0, round(np.sin(b))]]),
        RIGHT),
    Answer(ch10.check_null_direction, "null by svd", _null_by_svd, RIGHT),
    Answer(ch10.check_null_direction, "null by trying", _null_by_trying, RIGHT),
    Answer(ch10.check_null_direction, "null by finite differences",
        _null_by_finite_differences,
        RIGHT),
    Answer(ch10.check_null_direction, "null of the axes", _null_of_the_axes, RIGHT),
    Answer(ch10.check_null_direction, "the tie |δa| = |δc|",
        lambda b: [0.7071067811865475, 0, np.sign(b) * 0.7071067811865477],
        RIGHT),
    Answer(ch10.check_null_direction, "right",
        lambda b: [-0.7071067811865477, 0, -np.sign(b) * 0.7071067811865475],
        RIGHT),
    Answer(ch10.check_null_direction, "same at both poles",
        lambda b: [1, 0, 1],
        MISTAKE, "at b = −90°", own_hint=True),
    Answer(ch10.check_null_direction, "the middle angle",
        lambda b: [0, 1, 0],
        MISTAKE, "lost direction mixes a and c"),
    Answer(ch10.check_null_direction, "opposite at both poles", lambda b: [1, 0, -1], MISTAKE),
    Answer(ch10.check_null_direction, "poles swapped", lambda b: [1, 0, -np.sign(b)], MISTAKE),
    Answer(ch10.check_null_direction, "zero", lambda b: [0, 0, 0], MISTAKE),
    Answer(ch10.check_null_direction, "a only", lambda b: [1, 0, 0], MISTAKE),
    Answer(ch10.check_null_direction, "two entries", lambda b: [1, np.sign(b)], MISTAKE),
    Answer(ch10.check_null_direction, "near miss", lambda b: [1, 0, np.sign(b) + 1e-4], NEAR_MISS),
    Answer(ch10.check_null_direction, "b in degrees",
        lambda b: [1, 0, np.sign(np.degrees(b)) * 0.5],
        MISTAKE),
    Answer(ch10.check_null_direction, "the lost output axis",
        lambda b: [np.cos(0.4), np.sin(0.4), 0],
        MISTAKE),
    Answer(ch10.check_elbow_singularities, "[0]",
        lambda l1, l2: [0],
        MISTAKE, "folded back", own_hint=True),
    Answer(ch10.check_damped_steps, "(lam**2 / (s**2 + lam**2), 61)",
        lambda s, lam, shrink: (lam**2 / (s**2 + lam**2), 61),
        MISTAKE, "short", own_hint=True),
]


@pytest.mark.parametrize(
    ("checker", "answer"),
    [
        (ch10.check_elbow_singularities, ("0", "π", "pi")),
        (ch10.check_damped_steps, ("λ²/(σ² + λ²)", "λ² /", "ceil", "log")),
        (ch10.check_null_direction, ("(1, 0, 1)", "(1, 0, −1)", "a − c", "a + c")),
    ],
)
def test_the_fallback_hint_never_states_the_answer(checker, answer):
    hint = checker(lambda *args: [7.0, 7.0, 7.0]).hint
    assert hint and not any(piece in hint for piece in answer), hint


def test_numerical_answers_pass_at_every_pose_and_right_answers_past_pi_pass():
    # the null space of the Euler axes or of a finite-difference Jacobian, at random (a, c):
    # |δa| = |δc| at the pole, so rounding picks either sign, and either is right
    rng = np.random.default_rng(3)
    for a, c in rng.uniform(-np.pi, np.pi, (40, 2)):
        assert ch10.check_null_direction(lambda b, a=a, c=c: _null_of_the_axes(b, a, c))
        assert ch10.check_null_direction(lambda b, a=a, c=c: _null_by_finite_differences(b, a, c))
    for past in (4e-16, 1e-12, 1e-10):
        assert ch10.check_elbow_singularities(lambda l1, l2, past=past: [0, np.pi + past])
        assert ch10.check_elbow_singularities(lambda l1, l2, past=past: [-past, -np.pi - past])


def test_the_stated_tolerances_are_the_checkers():
    # the chapter's texts: every exercise within 1e-9 (3 once a unit vector)
    assert ch10.check_elbow_singularities(lambda l1, l2: [0.5e-9, np.pi - 0.5e-9])
    assert not ch10.check_elbow_singularities(lambda l1, l2: [0, np.pi - 2e-9])
    assert ch10.check_null_direction(lambda b: [2, 0, 2 * np.sign(b) + 1e-9])
    assert not ch10.check_null_direction(lambda b: [1, 0, np.sign(b) + 4e-9])
    assert ch10.check_damped_steps(lambda *case: ch10._damped_steps(*case) + [0.9e-9, 0])
    assert not ch10.check_damped_steps(lambda *case: ch10._damped_steps(*case) + [1.1e-9, 0])


def test_the_references_are_right():
    # det J of the planar arm vanishes exactly at the reference's elbow angles, nowhere else
    for l1, l2 in ((1.0, 1.0), (0.3, 0.25), (2.0, 0.5)):
        for t in ch10._singular_elbows(l1, l2):
            assert abs(_det_by_finite_differences(l1, l2, t)) < 1e-9
        for t in np.linspace(0.1, np.pi - 0.1, 20):
            assert abs(_det_by_finite_differences(l1, l2, t)) > 1e-3 * l1 * l2
    # damped steps on a real Jacobian leave the reference's share each step, and the
    # reference's count is the first to leave at most `shrink`
    for case in ((0.01, 0.02, 1e-6), (0.5, 0.02, 1e-6), (0.002, 0.02, 1e-3), (0.05, 0.02, 1e-6)):
        left, steps = ch10._damped_steps(*case)
        assert np.allclose(_by_simulation(*case), (left, steps), rtol=0, atol=1e-12)
        assert left ** (steps - 1) > case[2] >= left**steps
    # along the null direction the rotation stays the same at both poles, for any t
    for b in (-np.pi / 2, np.pi / 2):
        d = ch10._null_direction(b)
        base = Quaternion.from_euler([0.4, b, -0.3], "ZYX")
        for t in np.linspace(-3, 3, 13):
            turned = Quaternion.from_euler(np.array([0.4, b, -0.3]) + t * d, "ZYX")
            assert float(base.angle_to(turned)) < 1e-7
