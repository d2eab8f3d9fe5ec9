"""The reasoning exercises of chapters 04, 05 and 08: each checker accepts a right answer (also
in another form: a list, the other quaternion sign where allowed), rejects the typical wrong
answers with the matching hint, and rejects a near miss off by 1e-4. For chapters 04 and 05 the
table ``ANSWERS`` holds at least ten answers per checker, with the verdict each must get."""

from __future__ import annotations

import numpy as np
import pytest

from qanim import Quaternion
from qanim.exercises import ch04, ch05, ch08

# ---- right answers, written independently of the checkers' references ---------------------------


def hamilton(p, q):
    w1, v1, w2, v2 = p[0], np.asarray(p[1:]), q[0], np.asarray(q[1:])
    return np.r_[w1 * w2 - v1 @ v2, w1 * v2 + w2 * v1 + np.cross(v1, v2)]


def solve_left(p, r):
    return hamilton(np.r_[p[0], -p[1:]] / (p @ p), r)


def left_matrix(p):
    w, x, y, z = p
    return np.array([[w, -x, -y, -z], [x, w, -z, y], [y, z, w, -x], [z, -y, x, w]])


def square_root(q):
    s = q + np.r_[1.0, 0, 0, 0]
    return s / np.linalg.norm(s)


def turn_onto(a, b):
    a, b = a / np.linalg.norm(a), b / np.linalg.norm(b)
    axis = np.cross(a, b)
    angle = np.arctan2(np.linalg.norm(axis), a @ b)
    return np.r_[np.cos(angle / 2), np.sin(angle / 2) * axis / np.linalg.norm(axis)]


def four_q_q(R):
    """4 q qᵀ read off R (q = (w, x, y, z))."""
    (a, b, c), (d, e, f), (g, h, i) = R
    return np.array([[1 + a + e + i, h - f, c - g, d - b],
                     [h - f, 1 + a - e - i, b + d, c + g],
                     [c - g, b + d, 1 - a + e - i, f + h],
                     [d - b, c + g, f + h, 1 - a - e + i]])


def from_matrix(R):  # the largest of 4w², 4x², 4y², 4z², as Shepperd
    products = four_q_q(R)
    k = np.argmax(np.diag(products))
    return products[k] / (2 * np.sqrt(products[k, k]))


def matrix(q):
    q_inverse = np.r_[q[0], -q[1:]] / (q @ q)
    return np.column_stack([hamilton(hamilton(q, np.r_[0.0, e]), q_inverse)[1:] for e in np.eye(3)])


def compose(a, b):  # a about x, then b about the body's z: q_x q_z
    return hamilton([np.cos(a / 2), np.sin(a / 2), 0, 0], [np.cos(b / 2), 0, 0, np.sin(b / 2)])


def log(q):
    s = np.linalg.norm(q[1:])
    length = np.linalg.norm(q)
    half = np.arctan2(s, q[0]) * q[1:] / s if s else np.zeros(3)
    return np.r_[np.log(length), half]


def exp(u):
    phi = np.linalg.norm(u[1:])
    return np.exp(u[0]) * np.r_[np.cos(phi), np.sinc(phi / np.pi) * u[1:]]


def hand_rotation(local):
    return local[0] * local[1] * local[2]  # a Quaternion: accepted as an array-like


def sensor_velocity(local, rate, h=1e-6):  # by central differences
    turn = Quaternion(0, 0, h * rate / 2, 0).exp()
    ahead, behind = local.array.copy(), local.array.copy()
    ahead[1], behind[1] = (local[1] * turn).array, (local[1] * turn.inverse()).array
    arm, s = ch08.ARM, ch08.SENSOR
    sensor = [arm.sensor_position("wrist", s, Quaternion(a)) for a in (ahead, behind)]
    return (sensor[0] - sensor[1]) / (2 * h)


def local_from_world(world):
    return np.array(
        [world[j].array if p < 0 else (world[p].conjugate() * world[j]).array
         for j, p in enumerate(ch08.ARM.parents)]
    )


def unsolved(*args):
    raise NotImplementedError


RIGHT = {
    ch04.check_solve_left: solve_left,
    ch04.check_left_matrix: left_matrix,
    ch04.check_square_root: square_root,
    ch05.check_turn_onto: turn_onto,
    ch05.check_matrix: matrix,
    ch05.check_compose: compose,
    ch05.check_from_matrix: from_matrix,
    ch05.check_log: log,
    ch05.check_exp: exp,
    ch08.check_hand_rotation: hand_rotation,
    ch08.check_sensor_velocity: sensor_velocity,
    ch08.check_local_from_world: local_from_world,
}
CHECKERS = list(RIGHT)


def _name(checker):
    return checker.__name__


@pytest.mark.parametrize("checker", CHECKERS, ids=_name)
def test_accepts_a_right_answer_and_reports_a_stub(checker):
    verdict = checker(RIGHT[checker])
    assert verdict, verdict
    assert checker(unsolved).status == "unsolved"


@pytest.mark.parametrize("checker", CHECKERS, ids=_name)
def test_accepts_a_list(checker):
    right = RIGHT[checker]
    assert checker(lambda *args: np.asarray(right(*args)).tolist())


SIGNED = [
    ch04.check_square_root,
    ch05.check_turn_onto,
    ch05.check_compose,
    ch05.check_from_matrix,
    ch08.check_hand_rotation,
]


@pytest.mark.parametrize("checker", SIGNED, ids=_name)
def test_accepts_the_other_sign(checker):
    right = RIGHT[checker]
    assert checker(lambda *args: -np.asarray(right(*args)))


def test_local_from_world_accepts_a_sign_per_row():
    signs = np.array([[1.0], [-1.0], [1.0], [-1.0]])
    assert ch08.check_local_from_world(lambda world: signs * local_from_world(world))


@pytest.mark.parametrize("checker", CHECKERS, ids=_name)
def test_rejects_a_near_miss(checker):
    right = RIGHT[checker]

    def near_miss(*args):
        answer = np.array(right(*args), dtype=float)
        answer.flat[0] += 1e-4
        return answer

    verdict = checker(near_miss)
    assert verdict.status == "wrong" and "on input" in verdict.message


def test_log_and_exp_signs_are_not_free():
    assert not ch05.check_log(lambda q: -log(q))  # a logarithm has no sign freedom
    assert not ch05.check_exp(lambda u: -exp(u))


# ---- typical wrong answers, each with its explanation -------------------------------------------


def _wrong_sqrt_halving(q):
    s = np.r_[q[0], q[1:] / 2]
    return s / np.linalg.norm(s)


def _naive_from_matrix(R):
    with np.errstate(divide="ignore", invalid="ignore"):
        w = np.sqrt(1 + np.trace(R)) / 2
        vector = np.r_[R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]] / (4 * w)
        return np.r_[w, vector]


def _from_matrix_zero_based_confusion(R):  # x, y, z each read with 1-based indices as 0-based
    q = from_matrix(R)
    return np.r_[q[0], q[3], q[1], q[2]]


def _velocity(local, rate, axis_frame, pivot):
    """ω × (s − p_pivot), ω = rate · ŷ turned by joint ``axis_frame``'s world rotation
    (``None``: not turned)."""
    world, positions = ch08.ARM.forward_kinematics(local)
    y = np.array([0.0, 1.0, 0.0])
    omega = rate * (y if axis_frame is None else world[axis_frame].rotate(y))
    sensor = ch08.ARM.sensor_position("wrist", ch08.SENSOR, local)
    return np.cross(omega, sensor - positions[pivot])


def _local_from_world_right(world):
    return np.array(
        [world[j].array if p < 0 else (world[j] * world[p].conjugate()).array
         for j, p in enumerate(ch08.ARM.parents)]
    )


WRONG = [
    (ch04.check_solve_left, lambda p, r: hamilton(r, np.r_[p[0], -p[1:]] / (p @ p)), "x p = r"),
    (ch04.check_solve_left, lambda p, r: hamilton(np.r_[p[0], -p[1:]], r), "|p|²"),
    (ch04.check_left_matrix, lambda p: left_matrix(p).T, "swapped"),
    (
        ch04.check_left_matrix,
        lambda p: np.column_stack([hamilton(e, p) for e in np.eye(4)]),
        "computes q p",
    ),
    (ch04.check_square_root, lambda q: q, "returned q itself"),
    (ch04.check_square_root, lambda q: hamilton(q, q), "doubles the angle"),
    (ch04.check_square_root, _wrong_sqrt_halving, "halving the vector part"),
    (ch04.check_square_root, lambda q: np.sqrt(np.abs(q)), ""),
    (ch05.check_turn_onto, lambda a, b: turn_onto(b, a), "takes b onto a"),
    (ch05.check_turn_onto, lambda a, b: -turn_onto(b, a), "takes b onto a"),
    (
        ch05.check_turn_onto,
        lambda a, b: hamilton(turn_onto(a, b), turn_onto(a, b)),
        "half of it",
    ),
    (
        ch05.check_turn_onto,
        lambda a, b: np.r_[np.cos(np.arccos(a @ b / np.linalg.norm(a) / np.linalg.norm(b)) / 2),
                           np.sin(np.arccos(a @ b / np.linalg.norm(a) / np.linalg.norm(b)) / 2)
                           * np.cross(a / np.linalg.norm(a), b / np.linalg.norm(b))],
        "normalise the axis",
    ),
    (ch05.check_from_matrix, lambda R: from_matrix(R.T), "row-vector"),
    (ch05.check_from_matrix, lambda R: -from_matrix(R.T), "row-vector"),
    (ch05.check_from_matrix, _naive_from_matrix, "largest"),
    (ch05.check_from_matrix, _from_matrix_zero_based_confusion, ""),
    (ch05.check_log, lambda q: np.r_[0, 2 * log(q)[1:]], "half angle"),
    (
        ch05.check_log,
        lambda q: np.r_[0.0, np.arccos(np.clip(q[0], -1, 1)) * q[1:]],
        "unit axis",
    ),
    (
        ch05.check_log,
        lambda q: np.r_[0.0, np.arcsin(np.linalg.norm(q[1:])) * q[1:] / np.linalg.norm(q[1:])]
        if np.linalg.norm(q[1:]) else np.zeros(4),
        "atan2",
    ),
    (ch05.check_log, lambda q: log(q)[1:], "shape"),
    (ch05.check_exp, lambda u: exp(np.r_[u[0], 2 * u[1:]]), "do not double"),
    (
        ch05.check_exp,
        lambda u: np.exp(u[0]) * np.r_[np.cos(np.linalg.norm(u[1:])),
                                       np.sin(np.linalg.norm(u[1:])) * u[1:]],
        "unit vector",
    ),
    (ch08.check_hand_rotation, lambda local: local[2] * local[1] * local[0], "root's rotation"),
    (ch08.check_hand_rotation, lambda local: local[2], "wrist's local rotation"),
    (
        ch08.check_hand_rotation,
        lambda local: local[0] * local[1] * local[2] * local[3],
        "fingertip",
    ),
    (ch08.check_sensor_velocity, lambda q, r: _velocity(q, r, 1, 0), "not about the shoulder"),
    (ch08.check_sensor_velocity, lambda q, r: _velocity(q, r, 1, 2), "lever arm"),
    (ch08.check_sensor_velocity, lambda q, r: _velocity(q, r, 0, 1), "the elbow's rotation"),
    (ch08.check_sensor_velocity, lambda q, r: _velocity(q, r, None, 1), "into the world"),
    (ch08.check_sensor_velocity, lambda q, r: -_velocity(q, r, 1, 1), ""),
    (ch08.check_local_from_world, _local_from_world_right, "wrong order"),
    (ch08.check_local_from_world, lambda world: world.array, "unchanged"),
]


WRONG_IDS = [f"{_name(checker)}-{i}" for i, (checker, _, _) in enumerate(WRONG)]


@pytest.mark.parametrize("checker, wrong, explanation", WRONG, ids=WRONG_IDS)
def test_rejects_a_typical_wrong_answer_with_its_hint(checker, wrong, explanation):
    verdict = checker(wrong)
    assert verdict.status == "wrong" and "on input" in verdict.message
    assert verdict.hint, "a wrong answer always comes with a hint"
    assert explanation in verdict.hint or explanation in verdict.message, verdict


def test_a_crash_in_the_answer_is_one_line():
    verdict = ch08.check_local_from_world(lambda world: world[7])
    assert verdict.status == "wrong" and "raised" in verdict.message
    assert "Traceback" not in str(verdict)


# ---- chapter 08: more answers, in the forms a student writes ------------------------------------


def _sensor_at(local, rate, t):
    """The sensor's world position when the elbow has turned for ``t`` seconds."""
    turned = local.array.copy()
    turned[1] = (local[1] * Quaternion.from_axis_angle([0, 1, 0], rate * t)).array
    return ch08.ARM.sensor_position("wrist", ch08.SENSOR, Quaternion(turned))


def _velocity_by_matrices(local, rate):
    world, positions = ch08.ARM.forward_kinematics(local)
    r = world[1].to_matrix()
    y_hat = np.array([[0, 0, 1], [0, 0, 0], [-1, 0, 0]])  # [ŷ]×
    lever = ch08.ARM.sensor_position("wrist", ch08.SENSOR, local) - positions[1]
    return rate * r @ y_hat @ r.T @ lever


CH08_MORE = [
    (ch08.check_hand_rotation, lambda local: ch08.ARM.forward_kinematics(local)[0][2],
     "correct", None),
    (ch08.check_hand_rotation, lambda local: -(local[0] * local[1] * local[2]).array,
     "correct", None),
    (ch08.check_hand_rotation, lambda local: Quaternion.from_matrix(
        local[0].to_matrix() @ local[1].to_matrix() @ local[2].to_matrix()), "correct", None),
    (ch08.check_hand_rotation, lambda local: local[0] * local[1], "wrong", "compose the chain"),
    (ch08.check_hand_rotation, lambda local: (local[0] * local[1] * local[2]).inverse(), "wrong",
     "compose the chain"),
    (ch08.check_sensor_velocity, _velocity_by_matrices, "correct", None),
    (ch08.check_sensor_velocity,
     lambda q, r: (_sensor_at(q, r, 1e-5) - _sensor_at(q, r, -1e-5)) / 2e-5, "correct", None),
    (ch08.check_sensor_velocity,  # within 1e-6 m/s (the review's 5e-9 answer failed at 1e-9)
     lambda q, r: (_sensor_at(q, r, 1e-4) - _sensor_at(q, r, -1e-4)) / 2e-4, "correct", None),
    (ch08.check_sensor_velocity,
     lambda q, r: (_sensor_at(q, r, 1e-7) - _sensor_at(q, r, 0)) / 1e-7, "correct", None),
    (ch08.check_sensor_velocity, lambda q, r: (_sensor_at(q, r, 1e-2) - _sensor_at(q, r, 0)) / 1e-2,
     "wrong", "which joint is the pivot"),
    (ch08.check_sensor_velocity, lambda q, r: -_velocity(q, r, 1, 1), "wrong", "ω × r"),
    (ch08.check_sensor_velocity, lambda q, r: _velocity(q, r / 2, 1, 1), "wrong", "half the speed"),
    (ch08.check_local_from_world, lambda world: Quaternion(local_from_world(world)),
     "correct", None),
    (ch08.check_local_from_world, lambda world: local_from_world(world) * [[1], [-1], [1], [-1]],
     "correct", None),
    (ch08.check_local_from_world, lambda world: np.array(
        [world[0].array] + [(world[0].inverse() * world[j]).array for j in range(1, 4)]),
     "wrong", "solve world[j]"),
    (ch08.check_local_from_world, lambda world: local_from_world(world)[1:], "wrong",
     "solve world[j]"),
    (ch08.check_local_from_world, lambda world: np.array(
        [Quaternion.from_matrix(world[0].to_matrix()).array]
        + [Quaternion.from_matrix(world[j - 1].to_matrix().T @ world[j].to_matrix()).array
           for j in range(1, 4)]), "correct", None),
    (ch08.check_local_from_world, lambda world: np.array(
        [world[0].array] + [(world[j - 1] * world[j]).array for j in range(1, 4)]),
     "wrong", "solve world[j]"),
]


@pytest.mark.parametrize("checker, answer, status, words", CH08_MORE)
def test_chapter_08_answers_get_their_verdict_and_a_true_hint(checker, answer, status, words):
    verdict = checker(answer)
    assert verdict.status == status, verdict
    if words is not None:
        assert words in verdict.hint, verdict.hint


# ---- chapters 04 and 05: ten answers or more per checker, each with its verdict -----------------


def _conjugate(q):
    return np.r_[q[0], -np.asarray(q[1:])]


def _axis_angle(axis, angle):
    axis = np.asarray(axis, float) / np.linalg.norm(axis)
    return np.r_[np.cos(angle / 2), np.sin(angle / 2) * axis]


def _half_angle_root(q):  # θ/2 = atan2(|v|, w), halved again, same axis
    s = np.linalg.norm(q[1:])
    half = np.arctan2(s, q[0]) / 2
    return np.r_[np.cos(half), np.sin(half) * q[1:] / s] if s else np.r_[1.0, 0, 0, 0]


def _acos_root(q):  # θ = 2 arccos w, halved: right for a unit q
    s = np.linalg.norm(q[1:])
    theta = 2 * np.arccos(np.clip(q[0], -1, 1))
    return np.r_[np.cos(theta / 4), np.sin(theta / 4) * q[1:] / s] if s else np.r_[1.0, 0, 0, 0]


def _acos_root_unguarded(q):  # θ = 2 arccos w and the axis v/|v|, with no case for q = 1
    with np.errstate(invalid="ignore", divide="ignore"):
        theta = 2 * np.arccos(np.clip(q[0], -1, 1))
        return np.r_[np.cos(theta / 4), np.sin(theta / 4) * q[1:] / np.linalg.norm(q[1:])]


def _rotation_angle_root(q):  # the rotation's angle in [0, π], halved: the other half at w < 0
    s = np.linalg.norm(q[1:])
    sign = 1.0 if q[0] >= 0 else -1.0
    angle = 2 * np.arctan2(s, abs(q[0]))
    return np.r_[np.cos(angle / 4), np.sin(angle / 4) * sign * q[1:] / s]


def _turn_onto_half_vector(a, b):
    a, b = a / np.linalg.norm(a), b / np.linalg.norm(b)
    q = np.r_[1 + a @ b, np.cross(a, b)]
    return q / np.linalg.norm(q)


def _copysign_from_matrix(R):
    R = np.asarray(R)
    w, x, y, z = (np.sqrt(np.maximum(0.0, 1 + s @ np.diag(R))) / 2
                  for s in ([1, 1, 1], [1, -1, -1], [-1, 1, -1], [-1, -1, 1]))
    return np.r_[w, np.copysign(x, R[2, 1] - R[1, 2]), np.copysign(y, R[0, 2] - R[2, 0]),
                 np.copysign(z, R[1, 0] - R[0, 1])]


def _skew(R):
    return np.array([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]])


def _arccos_eigenvector_from_matrix(R):  # angle from the trace, axis: R's eigenvector for 1
    R = np.asarray(R)
    angle = np.arccos(np.clip((np.trace(R) - 1) / 2, -1, 1))
    values, vectors = np.linalg.eig(R)
    axis = np.real(vectors[:, np.argmin(abs(values - 1))])
    axis = -axis if _skew(R) @ axis < 0 else axis
    return np.r_[np.cos(angle / 2), np.sin(angle / 2) * axis]


def _arccos_skew_from_matrix(R):  # axis from the skew part; the identity when it vanishes
    R = np.asarray(R)
    angle, skew = np.arccos(np.clip((np.trace(R) - 1) / 2, -1, 1)), _skew(R)
    if not np.any(skew):
        return np.r_[1.0, 0, 0, 0]
    return np.r_[np.cos(angle / 2), np.sin(angle / 2) * skew / np.linalg.norm(skew)]


def _copysign_with_fallback(R):  # Shepperd only where all three differences are exactly 0
    return from_matrix(R) if not np.any(_skew(np.asarray(R))) else _copysign_from_matrix(R)


def _symmetric_is_a_half_turn(R):  # a symmetric R but I taken as w = 0, else the naive 4w
    R = np.asarray(R)
    if np.allclose(R, R.T) and np.trace(R) < 0:
        q = from_matrix(R) * [0, 1, 1, 1]
        return q / np.linalg.norm(q)
    w = np.sqrt(1 + np.trace(R)) / 2
    return np.r_[w, _skew(R) / (4 * w)]


def _y_branch_w_flipped(R):  # Shepperd with the sign of w wrong in the y branch only
    products = four_q_q(R)
    k = np.argmax(np.diag(products))
    return products[k] / (2 * np.sqrt(products[k, k])) * ([-1, 1, 1, 1] if k == 2 else 1)


def _w_or_x_from_matrix(R):  # handles w ≈ 0 only through x: NaN at half turns about y or z
    R = np.asarray(R)
    with np.errstate(divide="ignore", invalid="ignore"):
        w = np.sqrt(max(0.0, 1 + np.trace(R))) / 2
        if w > 1e-3:
            vector = [R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]]
            return np.r_[4 * w * w, vector] / (4 * w)
        x = np.sqrt(max(0.0, 1 + R[0, 0] - R[1, 1] - R[2, 2])) / 2
        return np.r_[R[2, 1] - R[1, 2], 4 * x * x, R[0, 1] + R[1, 0], R[0, 2] + R[2, 0]] / (4 * x)


def _log_unit_only(q):
    s = np.linalg.norm(q[1:])
    return np.r_[0.0, np.arctan2(s, q[0]) * q[1:] / s] if s else np.zeros(4)


def _exp_pure_only(u):
    phi = np.linalg.norm(u[1:])
    return np.r_[np.cos(phi), np.sinc(phi / np.pi) * u[1:]]


ANSWERS = [
    # 4.1: p x = r
    (ch04.check_solve_left, "right", solve_left, "correct", ""),
    (ch04.check_solve_left, "right, as a list", lambda p, r: list(solve_left(p, r)), "correct", ""),
    (ch04.check_solve_left, "right, by the 4×4 matrix",
     lambda p, r: np.linalg.solve(left_matrix(p), r), "correct", ""),
    (ch04.check_solve_left, "Quaternion.inverse",
     lambda p, r: (Quaternion(p).inverse() * Quaternion(r)).array, "wrong", "inverse"),
    (ch04.check_solve_left, "division by a Quaternion",
     lambda p, r: (Quaternion(r) / Quaternion(p)).array, "wrong", "__truediv__"),
    (ch04.check_solve_left, "wrong side", lambda p, r: hamilton(r, _conjugate(p) / (p @ p)),
     "wrong", "x p = r"),
    (ch04.check_solve_left, "conjugate only", lambda p, r: hamilton(_conjugate(p), r), "wrong",
     "|p|²"),
    (ch04.check_solve_left, "the slide's q*/|q|",
     lambda p, r: hamilton(_conjugate(p) / np.linalg.norm(p), r), "wrong", "slide's first form"),
    (ch04.check_solve_left, "wrong side and conjugate", lambda p, r: hamilton(r, _conjugate(p)),
     "wrong", "two slips"),
    (ch04.check_solve_left, "p r", lambda p, r: hamilton(p, r), "wrong", "p⁻¹ p = 1"),
    (ch04.check_solve_left, "r / p componentwise", lambda p, r: r / np.where(p == 0, 1, p),
     "wrong", "p⁻¹ p = 1"),
    # 4.2: the product as a matrix
    (ch04.check_left_matrix, "right, written out", left_matrix, "correct", ""),
    (ch04.check_left_matrix, "right, columns p e_k",
     lambda p: np.column_stack([hamilton(p, e) for e in np.eye(4)]), "correct", ""),
    (ch04.check_left_matrix, "right, rows as lists", lambda p: left_matrix(p).tolist(), "correct",
     ""),
    (ch04.check_left_matrix, "transposed", lambda p: left_matrix(p).T, "wrong", "swapped"),
    (ch04.check_left_matrix, "q p", lambda p: np.column_stack([hamilton(e, p) for e in np.eye(4)]),
     "wrong", "computes q p"),
    (ch04.check_left_matrix, "q p transposed",
     lambda p: np.column_stack([hamilton(e, p) for e in np.eye(4)]).T, "wrong",
     "right-multiplication"),
    (ch04.check_left_matrix, "p times the identity", lambda p: p[0] * np.eye(4), "wrong",
     "basis quaternion"),
    (ch04.check_left_matrix, "outer product", lambda p: np.outer(p, p), "wrong",
     "basis quaternion"),
    (ch04.check_left_matrix, "the conjugate's matrix (= Lᵀ)",
     lambda p: left_matrix(_conjugate(p)), "wrong", "swapped"),
    (ch04.check_left_matrix, "a 3×3 block", lambda p: left_matrix(p)[1:, 1:], "wrong", "shape"),
    # 4.3: square roots
    (ch04.check_square_root, "right, (1 + q)/|1 + q|", square_root, "correct", ""),
    (ch04.check_square_root, "right, half of atan2", _half_angle_root, "correct", ""),
    (ch04.check_square_root, "right, arccos of w", _acos_root, "correct", ""),
    (ch04.check_square_root, "right, the other sign", lambda q: -square_root(q), "correct", ""),
    (ch04.check_square_root, "q ** 0.5", lambda q: (Quaternion(q) ** 0.5).array, "wrong",
     "__pow__"),
    (ch04.check_square_root, "the rotation's other half", _rotation_angle_root, "wrong", "−q"),
    (ch04.check_square_root, "the root of −q", lambda q: square_root(-np.asarray(q)), "wrong",
     "other half"),
    (ch04.check_square_root, "arccos of w, no guard at q = 1 (a reader's answer)",
     _acos_root_unguarded, "wrong", "no axis"),
    (ch04.check_square_root, "a half turn for q = 1", lambda q: [0.0, 1.0, 0.0, 0.0]
     if q[0] == 1 else square_root(q), "wrong", "−q"),
    (ch04.check_square_root, "q itself", lambda q: q, "wrong", "returned q itself"),
    (ch04.check_square_root, "q q", lambda q: hamilton(q, q), "wrong", "doubles"),
    (ch04.check_square_root, "half the vector", _wrong_sqrt_halving, "wrong", "halving"),
    (ch04.check_square_root, "square roots of the numbers", lambda q: np.sqrt(np.abs(q)), "wrong",
     "halve the angle"),
    # 5.1: the shortest rotation onto a direction
    (ch05.check_turn_onto, "right, axis and angle", turn_onto, "correct", ""),
    (ch05.check_turn_onto, "right, the half-way vector", _turn_onto_half_vector, "correct", ""),
    (ch05.check_turn_onto, "right, the other sign", lambda a, b: -turn_onto(a, b), "correct", ""),
    (ch05.check_turn_onto, "backwards", lambda a, b: turn_onto(b, a), "wrong", "takes b onto a"),
    (ch05.check_turn_onto, "backwards, other sign", lambda a, b: -turn_onto(b, a), "wrong",
     "takes b onto a"),
    (ch05.check_turn_onto, "full angle", lambda a, b: hamilton(turn_onto(a, b), turn_onto(a, b)),
     "wrong", "half of it"),
    (ch05.check_turn_onto, "unnormalised axis", ch05._turn_onto_unnormalized_axis, "wrong",
     "normalise the axis"),
    (ch05.check_turn_onto, "a and b not normalised",
     lambda a, b: (lambda q: q / np.linalg.norm(q))(np.r_[1 + a @ b, np.cross(a, b)]),
     "wrong", "Normalise a and b"),
    (ch05.check_turn_onto, "the cross product alone", lambda a, b: np.r_[0.0, np.cross(a, b)],
     "wrong", "half angle"),
    (ch05.check_turn_onto, "three numbers", lambda a, b: turn_onto(a, b)[1:], "wrong", "shape"),
    # 5.2: the matrix of a quaternion of any length
    (ch05.check_matrix, "right, q e_k q⁻¹", matrix, "correct", ""),
    (ch05.check_matrix, "right, the normalised form",
     lambda q: (lambda w, x, y, z, n: np.array([
         [n - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
         [2 * (x * y + w * z), n - 2 * (x * x + z * z), 2 * (y * z - w * x)],
         [2 * (x * z - w * y), 2 * (y * z + w * x), n - 2 * (x * x + y * y)]]) / n)(*q, q @ q),
     "correct", ""),
    (ch05.check_matrix, "right, normalise first", lambda q: matrix(q / np.linalg.norm(q)),
     "correct", ""),
    (ch05.check_matrix, "to_matrix", lambda q: Quaternion(q).to_matrix(), "wrong", "to_matrix"),
    (ch05.check_matrix, "rotate",
     lambda q: np.column_stack([Quaternion(q).rotate(e) for e in np.eye(3)]), "wrong", "rotate"),
    (ch05.check_matrix, "q* for q⁻¹",
     lambda q: np.column_stack([hamilton(hamilton(q, np.r_[0.0, e]), _conjugate(q))[1:]
                                for e in np.eye(3)]), "wrong", "q⁻¹ = q*/|q|²"),
    (ch05.check_matrix, "the slide's row-vector matrix", lambda q: matrix(q).T, "wrong",
     "row vectors"),
    (ch05.check_matrix, "the unit formula", ch05._unit_formula, "wrong", "|q| = 1"),
    (ch05.check_matrix, "scalar last",
     lambda q: matrix(np.r_[q[3], q[0], q[1], q[2]]), "wrong", "scalar-last"),
    (ch05.check_matrix, "rows of q e_k q⁻¹ (row-vector use)",
     lambda q: np.vstack([hamilton(hamilton(q, np.r_[0.0, e]), _conjugate(q) / (q @ q))[1:]
                          for e in np.eye(3)]), "wrong", "row vectors"),
    # 5.3: composition about rotating axes
    (ch05.check_compose, "right", compose, "correct", ""),
    (ch05.check_compose, "right, the other sign", lambda a, b: -compose(a, b), "correct", ""),
    (ch05.check_compose, "right, by from_axis_angle",
     lambda a, b: (Quaternion.from_axis_angle([1, 0, 0], a)
                   * Quaternion.from_axis_angle([0, 0, 1], b)).array, "correct", ""),
    (ch05.check_compose, "right, the carried axis",
     lambda a, b: hamilton(_axis_angle(Quaternion(_axis_angle([1, 0, 0], a)).rotate([0, 0, 1]), b),
                           _axis_angle([1, 0, 0], a)), "correct", ""),
    (ch05.check_compose, "about world z", lambda a, b: hamilton(_axis_angle([0, 0, 1], b),
                                                                _axis_angle([1, 0, 0], a)),
     "wrong", "world"),
    (ch05.check_compose, "about world z, other sign",
     lambda a, b: -hamilton(_axis_angle([0, 0, 1], b), _axis_angle([1, 0, 0], a)), "wrong",
     "world"),
    (ch05.check_compose, "full angles",
     lambda a, b: hamilton([np.cos(a), np.sin(a), 0, 0], [np.cos(b), 0, 0, np.sin(b)]), "wrong",
     "q_x q_z q_x⁻¹"),
    (ch05.check_compose, "a and b swapped", lambda a, b: compose(b, a), "wrong", "q_x q_z q_x⁻¹"),
    (ch05.check_compose, "the sum of the two", lambda a, b: (_axis_angle([1, 0, 0], a)
                                                             + _axis_angle([0, 0, 1], b)) / 2,
     "wrong", "q_x q_z q_x⁻¹"),
    (ch05.check_compose, "degrees", lambda a, b: compose(np.rad2deg(a), np.rad2deg(b)), "wrong",
     "q_x q_z q_x⁻¹"),
    # 5.4: matrix → quaternion through a half turn
    (ch05.check_from_matrix, "right, the largest of 4q²", from_matrix, "correct", ""),
    (ch05.check_from_matrix, "right, the other sign", lambda R: -from_matrix(R), "correct", ""),
    (ch05.check_from_matrix, "right, the eigenvector of 4 q qᵀ",
     lambda R: np.linalg.eigh(four_q_q(R))[1][:, -1], "correct", ""),
    (ch05.check_from_matrix, "right, arccos of the trace and R's eigenvector for 1 (√eps at a "
     "float half turn)", _arccos_eigenvector_from_matrix, "correct", ""),
    (ch05.check_from_matrix, "copysign, Shepperd only where the differences are exactly 0 (a "
     "reader's answer)", _copysign_with_fallback, "wrong", "rounding noise"),
    (ch05.check_from_matrix, "a symmetric R taken as a half turn (a reader's answer)",
     _symmetric_is_a_half_turn, "wrong", "off by 4e-05"),
    (ch05.check_from_matrix, "Shepperd, w's sign wrong in the y branch (a reader's answer)",
     _y_branch_w_flipped, "wrong", "wrong sign in one branch"),
    (ch05.check_from_matrix, "arccos, the identity where the skew part vanishes (a reader's "
     "answer)", _arccos_skew_from_matrix, "wrong", "largest"),
    (ch05.check_from_matrix, "Quaternion.from_matrix", lambda R: Quaternion.from_matrix(R).array,
     "wrong", "from_matrix"),
    (ch05.check_from_matrix, "copysign", _copysign_from_matrix, "wrong", "sums"),
    (ch05.check_from_matrix, "only w or x", _w_or_x_from_matrix, "wrong", "NaN"),
    (ch05.check_from_matrix, "the naive 4w", _naive_from_matrix, "wrong", "largest"),
    (ch05.check_from_matrix, "row-vector matrix", lambda R: from_matrix(R.T), "wrong",
     "row-vector"),
    (ch05.check_from_matrix, "scalar last", lambda R: np.roll(from_matrix(R), -1), "wrong",
     "scalar-last"),
    (ch05.check_from_matrix, "1-based indices read as 0-based", _from_matrix_zero_based_confusion,
     "wrong", "largest"),
    # 5.5: the logarithm
    (ch05.check_log, "right", log, "correct", ""),
    (ch05.check_log, "right, through the unit quaternion",
     lambda q: _log_unit_only(q / np.linalg.norm(q)) + [np.log(np.linalg.norm(q)), 0, 0, 0],
     "correct", ""),
    (ch05.check_log, "Quaternion.log", lambda q: Quaternion(q).log().array, "wrong", "log"),
    (ch05.check_log, "the unit formula only", _log_unit_only, "wrong", "ln|q|"),
    (ch05.check_log, "the log of −q", lambda q: log(-np.asarray(q)), "wrong", "log(−q)"),
    (ch05.check_log, "minus the log", lambda q: -log(q), "wrong", "points against"),
    (ch05.check_log, "the full angle", lambda q: np.r_[0, 2 * log(q)[1:]], "wrong", "half angle"),
    (ch05.check_log, "ln|q|² for ln|q| (a reader's answer)",
     lambda q: log(q) + [np.log(np.linalg.norm(q)), 0, 0, 0], "wrong", "not ln|q|²"),
    (ch05.check_log, "2 log q", lambda q: 2 * log(q), "wrong", "2 log q"),
    (ch05.check_log, "arcsin", ch05._log_arcsin, "wrong", "atan2"),
    (ch05.check_log, "unit axis forgotten", ch05._log_unnormalized, "wrong", "unit axis"),
    (ch05.check_log, "three numbers", lambda q: log(q)[1:], "wrong", "shape"),
    (ch05.check_log, "half the rotation vector",
     lambda q: np.r_[np.log(np.linalg.norm(q)), Quaternion(q).to_rotvec() / 2], "wrong",
     "to_rotvec"),
    # 5.6: the exponential
    (ch05.check_exp, "right", exp, "correct", ""),
    (ch05.check_exp, "right, e^a times exp of the pure part",
     lambda u: np.exp(u[0]) * _exp_pure_only(np.r_[0.0, u[1:]]), "correct", ""),
    (ch05.check_exp, "right, the power series",
     lambda u: sum(_power(u, n) for n in range(60)), "correct", ""),
    (ch05.check_exp, "Quaternion.exp", lambda u: Quaternion(u).exp().array, "wrong", "exp"),
    (ch05.check_exp, "the pure part only", _exp_pure_only, "wrong", "real part"),
    (ch05.check_exp, "minus exp", lambda u: -exp(u), "wrong", "exp(0) = 1"),
    (ch05.check_exp, "doubled", lambda u: exp(np.r_[u[0], 2 * u[1:]]), "wrong", "do not double"),
    (ch05.check_exp, "not a unit axis", ch05._exp_unnormalized, "wrong", "unit vector"),
    (ch05.check_exp, "e^a added", lambda u: _exp_pure_only(u) + [np.exp(u[0]) - 1, 0, 0, 0],
     "wrong", "real part"),
    (ch05.check_exp, "from_axis_angle",
     lambda u: Quaternion.from_axis_angle(u[1:] if np.any(u[1:]) else [1, 0, 0],
                                          2 * np.linalg.norm(u[1:])).array, "wrong",
     "from_axis_angle"),
]
ANSWER_IDS = [f"{checker.__name__}-{what}" for checker, what, *_ in ANSWERS]


def _power(u, n):
    """uⁿ/n! by the Hamilton product."""
    term = np.r_[1.0, 0, 0, 0]
    for k in range(1, n + 1):
        term = hamilton(term, u) / k
    return term


@pytest.mark.parametrize("checker, what, answer, status, says", ANSWERS, ids=ANSWER_IDS)
def test_each_answer_gets_its_verdict(checker, what, answer, status, says):
    verdict = checker(answer)
    assert verdict.status == status, verdict
    assert says in verdict.hint or says in verdict.message, verdict


@pytest.mark.parametrize("checker", sorted({c for c, *_ in ANSWERS}, key=lambda c: c.__name__),
                         ids=lambda c: c.__name__)
def test_every_checker_of_chapters_04_and_05_has_ten_answers(checker):
    assert sum(c is checker for c, *_ in ANSWERS) >= 10
    wrong = next(a for c, _, a, status, _ in ANSWERS if c is checker and status == "wrong")
    assert str(checker(wrong)) == str(checker(wrong))  # the same cases on every call


def test_from_matrix_tries_exact_half_turns_about_y_z_and_mixed_axes():
    """The cases hold 2 r rᵀ − I about y, z and axes with mixed signs, exactly."""
    matrices = [case[0] for case in ch05._HALF_TURN_CASES]
    for axis in ([0, 1, 0], [0, 0, 1], [1, -1, 0], [0, 1, -1]):
        r = np.asarray(axis, float) / np.linalg.norm(axis)
        assert any(np.array_equal(m, 2 * np.outer(r, r) - np.eye(3))
                   or np.allclose(m, 2 * np.outer(r, r) - np.eye(3), atol=0, rtol=0)
                   or np.abs(m - (2 * np.outer(r, r) - np.eye(3))).max() < 1e-15 for m in matrices)
