"""Chapter 04 (quaternion algebra): ``ANSWERS``, answers to the chapter's checkers, one
:class:`tests.checkers.Answer` each, run by ``tests/test_checkers.py``."""

from __future__ import annotations

import numpy as np

from qanim import Quaternion
from qanim.exercises import ch04
from qanim.figures.ch04 import TurnedPlane, axis_angle_controls, axis_from
from tests.checkers import MISTAKE, NEAR_MISS, RIGHT, Answer, near

# ---- the checkers: answers a student might write, and the verdict each gets ---------------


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


def _wrong_sqrt_halving(q):
    s = np.r_[q[0], q[1:] / 2]
    return s / np.linalg.norm(s)


def _conjugate(q):
    return np.r_[q[0], -np.asarray(q[1:])]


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


ANSWERS = [
    Answer(ch04.check_solve_left, "right", solve_left, RIGHT),
    Answer(ch04.check_solve_left, "right, as lists",
        lambda *args: np.asarray(solve_left(*args)).tolist(),
        RIGHT),
    Answer(ch04.check_solve_left, "near miss in one entry",
        near(solve_left, first_entry_only=True),
        NEAR_MISS, "on input"),
    Answer(ch04.check_left_matrix, "right", left_matrix, RIGHT),
    Answer(ch04.check_left_matrix, "right, as lists",
        lambda *args: np.asarray(left_matrix(*args)).tolist(),
        RIGHT),
    Answer(ch04.check_left_matrix, "near miss in one entry",
        near(left_matrix, first_entry_only=True),
        NEAR_MISS, "on input"),
    Answer(ch04.check_square_root, "right", square_root, RIGHT),
    Answer(ch04.check_square_root, "right, as lists",
        lambda *args: np.asarray(square_root(*args)).tolist(),
        RIGHT),
    Answer(ch04.check_square_root, "right, the other sign (1)",
        lambda *args: -np.asarray(square_root(*args)),
        RIGHT),
    Answer(ch04.check_square_root, "near miss in one entry",
        near(square_root, first_entry_only=True),
        NEAR_MISS, "on input"),
    Answer(ch04.check_solve_left, "hamilton(r, np.r_[p[0], -p[1:]] / (p @ p))",
        lambda p, r: hamilton(r, np.r_[p[0], -p[1:]] / (p @ p)),
        MISTAKE, "x p = r"),
    Answer(ch04.check_solve_left, "hamilton(np.r_[p[0], -p[1:]], r)",
        lambda p, r: hamilton(np.r_[p[0], -p[1:]], r),
        MISTAKE, "|p|²"),
    Answer(ch04.check_left_matrix, "left_matrix(p).T",
        lambda p: left_matrix(p).T,
        MISTAKE, "swapped"),
    Answer(ch04.check_left_matrix, "computes q p",
        lambda p: np.column_stack([hamilton(e, p) for e in np.eye(4)]),
        MISTAKE, "computes q p"),
    Answer(ch04.check_square_root, "q", lambda q: q, MISTAKE, "returned q itself"),
    Answer(ch04.check_square_root, "hamilton(q, q)",
        lambda q: hamilton(q, q),
        MISTAKE, "doubles the angle"),
    Answer(ch04.check_square_root, "wrong sqrt halving",
        _wrong_sqrt_halving,
        MISTAKE, "halving the vector part"),
    Answer(ch04.check_square_root, "np.sqrt(np.abs(q))",
        lambda q: np.sqrt(np.abs(q)),
        MISTAKE, "halve the angle"),
    Answer(ch04.check_solve_left, "right, as a list", lambda p, r: list(solve_left(p, r)), RIGHT),
    Answer(ch04.check_solve_left, "right, by the 4×4 matrix",
        lambda p, r: np.linalg.solve(left_matrix(p), r),
        RIGHT),
    Answer(ch04.check_solve_left, "Quaternion.inverse",
        lambda p, r: (Quaternion(p).inverse() * Quaternion(r)).array,
        MISTAKE, "inverse"),
    Answer(ch04.check_solve_left, "division by a Quaternion",
        lambda p, r: (Quaternion(r) / Quaternion(p)).array,
        MISTAKE, "__truediv__"),
    Answer(ch04.check_solve_left, "wrong side",
        lambda p, r: hamilton(r, _conjugate(p) / (p @ p)),
        MISTAKE, "x p = r"),
    Answer(ch04.check_solve_left, "conjugate only",
        lambda p, r: hamilton(_conjugate(p), r),
        MISTAKE, "|p|²"),
    Answer(ch04.check_solve_left, "the slide's q*/|q|",
        lambda p, r: hamilton(_conjugate(p) / np.linalg.norm(p), r),
        MISTAKE, "slide's first form"),
    Answer(ch04.check_solve_left, "wrong side and conjugate",
        lambda p, r: hamilton(r, _conjugate(p)),
        MISTAKE, "two slips"),
    Answer(ch04.check_solve_left, "p r", lambda p, r: hamilton(p, r), MISTAKE, "p⁻¹ p = 1"),
    Answer(ch04.check_solve_left, "r / p componentwise",
        lambda p, r: r / np.where(p == 0, 1, p),
        MISTAKE, "p⁻¹ p = 1"),
    Answer(ch04.check_left_matrix, "right, columns p e_k",
        lambda p: np.column_stack([hamilton(p, e) for e in np.eye(4)]),
        RIGHT),
    Answer(ch04.check_left_matrix, "right, rows as lists",
        lambda p: left_matrix(p).tolist(),
        RIGHT),
    Answer(ch04.check_left_matrix, "q p transposed",
        lambda p: np.column_stack([hamilton(e, p) for e in np.eye(4)]).T,
        MISTAKE, "right-multiplication"),
    Answer(ch04.check_left_matrix, "p times the identity",
        lambda p: p[0] * np.eye(4),
        MISTAKE, "basis quaternion"),
    Answer(ch04.check_left_matrix, "outer product",
        lambda p: np.outer(p, p),
        MISTAKE, "basis quaternion"),
    Answer(ch04.check_left_matrix, "the conjugate's matrix (= Lᵀ)",
        lambda p: left_matrix(_conjugate(p)),
        MISTAKE, "swapped"),
    Answer(ch04.check_left_matrix, "a 3×3 block",
        lambda p: left_matrix(p)[1:, 1:],
        MISTAKE, "shape"),
    Answer(ch04.check_square_root, "right, half of atan2", _half_angle_root, RIGHT),
    Answer(ch04.check_square_root, "right, arccos of w", _acos_root, RIGHT),
    Answer(ch04.check_square_root, "right, the other sign (2)", lambda q: -square_root(q), RIGHT),
    Answer(ch04.check_square_root, "q ** 0.5",
        lambda q: (Quaternion(q) ** 0.5).array,
        MISTAKE, "__pow__"),
    Answer(ch04.check_square_root, "the rotation's other half",
        _rotation_angle_root,
        MISTAKE, "−q"),
    Answer(ch04.check_square_root, "the root of −q",
        lambda q: square_root(-np.asarray(q)),
        MISTAKE, "other half"),
    Answer(ch04.check_square_root, "arccos of w, no guard at q = 1 (a reader's answer)",
        _acos_root_unguarded,
        MISTAKE, "no axis"),
    Answer(ch04.check_square_root, "a half turn for q = 1",
        lambda q: [0.0, 1.0, 0.0, 0.0]
            if q[0] == 1 else square_root(q),
        MISTAKE, "−q"),
]


def test_axis_from_is_a_unit_vector_with_the_given_angles():
    assert np.allclose(axis_from(0, 0), [1, 0, 0]) and np.allclose(axis_from(90, 0), [0, 1, 0])
    assert np.allclose(axis_from(123, 90), [0, 0, 1])
    axis = axis_from(30, 40)
    assert np.isclose(np.linalg.norm(axis), 1) and np.isclose(np.degrees(np.arcsin(axis[2])), 40)


def test_the_axis_angle_controls_have_the_names_the_update_function_takes():
    assert list(axis_angle_controls(1, 2, 3)) == ["azimuth", "elevation", "angle"]
    assert axis_angle_controls(1, 2, 3)["angle"].max == 360


def test_turned_plane_renders_a_frame_that_follows_q():
    view = TurnedPlane(size=(200, 150))
    view.show(Quaternion.identity(), [0, 0, 1], 0.0)
    before = view.scene.image()
    view.show(Quaternion.from_axis_angle([0, 0, 1], 2.0), [0, 0, 1], 2.0)
    after = view.scene.image()
    assert before.shape == (150, 200, 3) and before.mean() > 40
    assert np.abs(after.astype(int) - before).sum() > 0
    plain = TurnedPlane(size=(200, 150), arc=False)
    assert plain.arc is None
    plain.show(Quaternion.from_axis_angle([1, 0, 0], 1.0))  # no arc to draw: no error
