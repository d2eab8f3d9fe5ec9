"""Sweeps behind sentences of chapter 05 (rotating with quaternions), each quoted in its test.

``ANSWERS``: answers to the chapter's checkers, one :class:`tests.checkers.Answer` each, run by
``tests/test_checkers.py``; below the table, the checkers' own tests."""

from __future__ import annotations

import io

import numpy as np
from matplotlib.colors import to_hex
from scipy.spatial.transform import Rotation

from qanim import Quaternion
from qanim.exercises import (
    ch05,
)
from qanim.figures.ch05 import (
    AXES,
    DoubleCoverFigure,
    HalfAngleFigure,
    component_controls,
    double_cover_controls,
    order_controls,
)
from tests.checkers import MISTAKE, NEAR_MISS, RIGHT, Answer, near, nudged, recorded
from tests.test_chapter04 import _conjugate, hamilton


def _unit(x):
    return x / np.linalg.norm(x, axis=-1, keepdims=True)


def test_two_rotations_commute_exactly_by_the_rule_on_random_axes():
    """"two rotations commute exactly when their axes are parallel, or one of them is the
    identity (a multiple of 360°), or both are half turns about perpendicular axes. In
    quaternions, … `q₁ q₂ = −q₂ q₁` — the same rotation — exactly for two half turns about
    perpendicular axes\""""
    rng = np.random.default_rng(51)
    angles = np.arange(-360, 361, 15.0)
    base = rng.standard_normal((4000, 3))
    # random axes, with parallel and perpendicular pairs mixed in on purpose
    other = np.where(rng.uniform(size=(4000, 1)) < 0.2, -2 * base, rng.standard_normal((4000, 3)))
    perpendicular = np.cross(base, rng.standard_normal((4000, 3)))
    other = np.where(rng.uniform(size=(4000, 1)) < 0.2, perpendicular, other)
    a1, a2 = (np.where(rng.uniform(size=4000) < 0.3, rng.choice([-180.0, 180.0], 4000),
                       rng.choice(angles, 4000)) for _ in range(2))  # many half turns
    r1, r2 = (Rotation.from_rotvec(_unit(x) * np.deg2rad(a)[:, None]) for x, a in ((base, a1),
                                                                                   (other, a2)))
    commute = ((r1 * r2) * (r2 * r1).inv()).magnitude() < 1e-9  # scipy, not qanim
    a, b = _unit(base), _unit(other)
    is_identity = [np.isclose(np.cos(np.deg2rad(x)), 1) for x in (a1, a2)]
    half = [np.isclose(np.cos(np.deg2rad(x)), -1) for x in (a1, a2)]
    is_parallel = np.linalg.norm(np.cross(a, b), axis=-1) < 1e-9
    is_perpendicular = np.abs((a * b).sum(-1)) < 1e-9
    rule = is_parallel | is_identity[0] | is_identity[1] | (half[0] & half[1] & is_perpendicular)
    assert np.array_equal(rule, commute) and 100 < rule.sum() < 3900
    q1, q2 = (Quaternion.from_axis_angle(x, turn, degrees=True)
              for x, turn in ((base, a1), (other, a2)))
    anti = np.abs((q1 * q2 + q2 * q1).array).max(axis=-1) < 1e-9
    assert np.array_equal(anti, half[0] & half[1] & is_perpendicular) and anti.sum() > 5


def test_q_is_pure_only_at_180_and_540_degrees():
    """"at which angles θ in [0°, 720°] is `q(θ)` a *pure* quaternion (`w = 0`)? … Both pure
    points are the same half turn, reached once per turn of the plane, with opposite
    quaternions\""""
    rng = np.random.default_rng(52)
    thetas = np.arange(0, 721)
    for axis in rng.standard_normal((50, 3)):
        q = Quaternion.from_axis_angle(axis, np.deg2rad(thetas))
        pure = thetas[np.abs(q.w) < 1e-12]
        assert pure.tolist() == [180, 540]
        halves = q[pure]
        assert np.allclose(halves[0].array, -halves[1].array)
        r = _unit(axis)
        assert np.allclose(halves[0].to_matrix(), 2 * np.outer(r, r) - np.eye(3))


def _products(a, b):
    """Hamilton's product of the rows of ``a`` and ``b``."""
    w1, v1, w2, v2 = a[:, :1], a[:, 1:], b[:, :1], b[:, 1:]
    return np.c_[w1 * w2 - np.sum(v1 * v2, axis=1, keepdims=True),
                 w1 * v2 + w2 * v1 + np.cross(v1, v2)]


def test_q_p_turns_by_half_the_angle_in_both_planes_and_q_p_q_inverse_by_the_whole():
    """"Watch `q p` (red) turn by θ/2 in **both** panels, counter-clockwise from where `p`
    (grey) is — its `w` is −sin(θ/2) sin(elevation), non-zero unless `p` lies in the x–y plane
    or θ is 0 or ±360° — while `q p q⁻¹` (blue) turns by θ in the x–y plane and, in the left
    panel, stays where `p` is, on the `z` line." Over the explorer's whole range (θ from −360°
    to 360°, elevation from −90° to 90°), by Hamilton's product written out here."""
    theta, elevation = np.meshgrid(np.arange(-360, 361, 5.0), np.arange(-90, 91, 5.0))
    t, e = np.deg2rad(theta).ravel(), np.deg2rad(elevation).ravel()
    q = np.c_[np.cos(t / 2), 0 * t, 0 * t, np.sin(t / 2)]  # θ about z
    p = np.c_[0 * e, np.cos(e), 0 * e, np.sin(e)]
    qp = _products(q, p)
    qpq = _products(qp, q * [1, -1, -1, -1])  # q⁻¹ = q̄ for a unit q
    half, whole = np.c_[np.cos(t / 2), np.sin(t / 2)], np.c_[np.cos(t), np.sin(t)]  # (1, 0) turned
    assert np.allclose(qp[:, 1:3], np.cos(e)[:, None] * half)  # x–y: p's (cos e, 0) by θ/2
    turned_z = np.c_[-np.sin(t / 2), np.cos(t / 2)]  # (0, 1) of the w–z plane, turned by θ/2
    assert np.allclose(qp[:, [0, 3]], np.sin(e)[:, None] * turned_z)
    assert np.allclose(qp[:, 0], -np.sin(t / 2) * np.sin(e))
    zero = (elevation.ravel() == 0) | (theta.ravel() % 360 == 0)
    assert np.all(np.abs(qp[zero, 0]) < 1e-12) and np.all(np.abs(qp[~zero, 0]) > 1e-3)
    assert np.allclose(qpq[:, 1:3], np.cos(e)[:, None] * whole)
    assert np.allclose(qpq[:, [0, 3]], np.c_[0 * e, np.sin(e)])  # on the z line


def test_the_rotation_formula_takes_two_cross_products():
    """"the form the library uses (two cross products, `v × p` and then `v × (v × p)`, and no
    matrix): p' = p + 2w(v×p) + 2v×(v×p)\""""
    rng = np.random.default_rng(53)
    q = Quaternion.random(2000, rng=rng)
    p = rng.standard_normal((2000, 3))
    w, v = q.w[:, None], q.vector
    first = np.cross(v, p)
    second = np.cross(v, first)  # the second and last cross product
    expected = Rotation.from_quat(np.c_[q.vector, q.w]).apply(p)  # scipy: scalar last
    assert np.allclose(p + 2 * w * first + 2 * second, expected)
    assert np.allclose(q.rotate(p), expected)


def _unit_formula(q):
    w, x, y, z = q
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                     [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                     [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])


def test_the_unit_formula_is_a_rotation_only_for_a_real_or_a_unit_q():
    """"The unit formula applied to a non-unit `q` is a rotation only when `q` is real (`v = 0`,
    where it is `I` whatever `w`): it keeps the direction of `v`, but scales the plane
    perpendicular to `v` by `√((1 − 2s)² + 4w²s)`, `s = |v|²`, which is 1 only if
    `s (s + w² − 1) = 0`, i.e. `v = 0` or `|q| = 1`.\""""
    rng = np.random.default_rng(51)
    general = rng.standard_normal((300, 4)) * rng.uniform(0.1, 3, (300, 1))
    real = np.c_[rng.uniform(-5, 5, 100), np.zeros((100, 3))]
    unit = general[:100] / np.linalg.norm(general[:100], axis=1, keepdims=True)
    for q in np.r_[general, real, unit]:
        M, w, v = _unit_formula(q), q[0], q[1:]
        s = v @ v
        is_rotation = np.allclose(M.T @ M, np.eye(3)) and np.isclose(np.linalg.det(M), 1)
        assert is_rotation == (s == 0 or np.isclose(q @ q, 1)), q
        if s == 0:
            assert np.array_equal(M, np.eye(3))
            continue
        across = np.cross(v, rng.standard_normal(3))
        assert np.allclose(M @ v, v)  # the direction of v is kept
        assert np.isclose(np.linalg.norm(M @ across) / np.linalg.norm(across),
                          np.sqrt((1 - 2 * s) ** 2 + 4 * w * w * s))


# ---- the checkers: answers a student might write, and the verdict each gets ---------------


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


def _naive_from_matrix(R):
    with np.errstate(divide="ignore", invalid="ignore"):
        w = np.sqrt(1 + np.trace(R)) / 2
        vector = np.r_[R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]] / (4 * w)
        return np.r_[w, vector]


def _from_matrix_zero_based_confusion(R):  # x, y, z each read with 1-based indices as 0-based
    q = from_matrix(R)
    return np.r_[q[0], q[3], q[1], q[2]]


def _axis_angle(axis, angle):
    axis = np.asarray(axis, float) / np.linalg.norm(axis)
    return np.r_[np.cos(angle / 2), np.sin(angle / 2) * axis]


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


def _power(u, n):
    """uⁿ/n! by the Hamilton product."""
    term = np.r_[1.0, 0, 0, 0]
    for k in range(1, n + 1):
        term = hamilton(term, u) / k
    return term


def _matrix_by_products(q):
    """Columns q e_k q⁻¹ as lists, from Quaternion products (not ``to_matrix``/``rotate``)."""
    q = Quaternion(q)
    columns = [(q * Quaternion(0, *e) * q.inverse()).vector for e in np.eye(3)]
    return [list(row) for row in zip(*columns)]


def _compose_quaternion(a, b):
    """A ``Quaternion`` (not its array), and the other sign: x, then the body's z."""
    qx = Quaternion.from_axis_angle([1, 0, 0], a)
    return -(qx * Quaternion.from_axis_angle([0, 0, 1], b))


def _log_by_arcsin(q):
    v = np.asarray(q[1:], float)
    s = np.linalg.norm(v)
    return np.r_[0.0, np.arcsin(s) * v / s] if s else np.zeros(4)


ANSWERS = [
    Answer(ch05.check_turn_onto, "right", turn_onto, RIGHT),
    Answer(ch05.check_turn_onto, "right, as lists",
        lambda *args: np.asarray(turn_onto(*args)).tolist(),
        RIGHT),
    Answer(ch05.check_turn_onto, "right, the other sign (1)",
        lambda *args: -np.asarray(turn_onto(*args)),
        RIGHT),
    Answer(ch05.check_turn_onto, "near miss in one entry",
        near(turn_onto, first_entry_only=True),
        NEAR_MISS, "on input"),
    Answer(ch05.check_matrix, "right", matrix, RIGHT),
    Answer(ch05.check_matrix, "right, as lists",
        lambda *args: np.asarray(matrix(*args)).tolist(),
        RIGHT),
    Answer(ch05.check_matrix, "near miss in one entry",
        near(matrix, first_entry_only=True),
        NEAR_MISS, "on input"),
    Answer(ch05.check_compose, "right", compose, RIGHT),
    Answer(ch05.check_compose, "right, as lists",
        lambda *args: np.asarray(compose(*args)).tolist(),
        RIGHT),
    Answer(ch05.check_compose, "right, the other sign (1)",
        lambda *args: -np.asarray(compose(*args)),
        RIGHT),
    Answer(ch05.check_compose, "near miss in one entry",
        near(compose, first_entry_only=True),
        NEAR_MISS, "on input"),
    Answer(ch05.check_from_matrix, "right", from_matrix, RIGHT),
    Answer(ch05.check_from_matrix, "right, as lists",
        lambda *args: np.asarray(from_matrix(*args)).tolist(),
        RIGHT),
    Answer(ch05.check_from_matrix, "right, the other sign (1)",
        lambda *args: -np.asarray(from_matrix(*args)),
        RIGHT),
    Answer(ch05.check_from_matrix, "near miss in one entry",
        near(from_matrix, first_entry_only=True),
        NEAR_MISS, "on input"),
    Answer(ch05.check_log, "right", log, RIGHT),
    Answer(ch05.check_log, "right, as lists", lambda *args: np.asarray(log(*args)).tolist(), RIGHT),
    Answer(ch05.check_log, "near miss in one entry",
        near(log, first_entry_only=True),
        NEAR_MISS, "on input"),
    Answer(ch05.check_exp, "right", exp, RIGHT),
    Answer(ch05.check_exp, "right, as lists", lambda *args: np.asarray(exp(*args)).tolist(), RIGHT),
    Answer(ch05.check_exp, "near miss in one entry",
        near(exp, first_entry_only=True),
        NEAR_MISS, "on input"),
    Answer(ch05.check_turn_onto, "turn_onto(b, a)",
        lambda a, b: turn_onto(b, a),
        MISTAKE, "takes b onto a"),
    Answer(ch05.check_turn_onto, "-turn_onto(b, a)",
        lambda a, b: -turn_onto(b, a),
        MISTAKE, "takes b onto a"),
    Answer(ch05.check_turn_onto, "hamilton(turn_onto(a, b), turn_onto(a, b))",
        lambda a, b: hamilton(turn_onto(a, b), turn_onto(a, b)),
        MISTAKE, "half of it"),
    Answer(ch05.check_turn_onto, "normalise the axis",
        lambda a, b: np.r_[np.cos(np.arccos(a @ b / np.linalg.norm(a) / np.linalg.norm(b)) / 2),
                           np.sin(np.arccos(a @ b / np.linalg.norm(a) / np.linalg.norm(b)) / 2)
                           * np.cross(a / np.linalg.norm(a), b / np.linalg.norm(b))],
        MISTAKE, "normalise the axis"),
    Answer(ch05.check_from_matrix, "from_matrix(R.T)",
        lambda R: from_matrix(R.T),
        MISTAKE, "row-vector"),
    Answer(ch05.check_from_matrix, "-from_matrix(R.T)",
        lambda R: -from_matrix(R.T),
        MISTAKE, "row-vector"),
    Answer(ch05.check_from_matrix, "naive from matrix", _naive_from_matrix, MISTAKE, "largest"),
    Answer(ch05.check_from_matrix, "from matrix zero based confusion",
        _from_matrix_zero_based_confusion,
        MISTAKE, "largest"),
    Answer(ch05.check_log, "np.r_[0, 2 * log(q)[1:]]",
        lambda q: np.r_[0, 2 * log(q)[1:]],
        MISTAKE, "half angle"),
    Answer(ch05.check_log, "unit axis",
        lambda q: np.r_[0.0, np.arccos(np.clip(q[0], -1, 1)) * q[1:]],
        MISTAKE, "unit axis"),
    Answer(ch05.check_log, "atan2",
        lambda q: np.r_[0.0, np.arcsin(np.linalg.norm(q[1:])) * q[1:] / np.linalg.norm(q[1:])]
        if np.linalg.norm(q[1:]) else np.zeros(4),
        MISTAKE, "atan2"),
    Answer(ch05.check_log, "log(q)[1:]", lambda q: log(q)[1:], MISTAKE, "shape"),
    Answer(ch05.check_exp, "exp(np.r_[u[0], 2 * u[1:]])",
        lambda u: exp(np.r_[u[0], 2 * u[1:]]),
        MISTAKE, "do not double"),
    Answer(ch05.check_exp, "unit vector",
        lambda u: np.exp(u[0]) * np.r_[np.cos(np.linalg.norm(u[1:])),
                                       np.sin(np.linalg.norm(u[1:])) * u[1:]],
        MISTAKE, "unit vector"),
    Answer(ch05.check_turn_onto, "right, the half-way vector", _turn_onto_half_vector, RIGHT),
    Answer(ch05.check_turn_onto, "right, the other sign (2)", lambda a, b: -turn_onto(a, b), RIGHT),
    Answer(ch05.check_turn_onto, "unnormalised axis",
        ch05._turn_onto_unnormalized_axis,
        MISTAKE, "normalise the axis"),
    Answer(ch05.check_turn_onto, "a and b not normalised",
        lambda a, b: (lambda q: q / np.linalg.norm(q))(np.r_[1 + a @ b, np.cross(a, b)]),
        MISTAKE, "Normalise a and b"),
    Answer(ch05.check_turn_onto, "the cross product alone",
        lambda a, b: np.r_[0.0, np.cross(a, b)],
        MISTAKE, "half angle"),
    Answer(ch05.check_turn_onto, "three numbers",
        lambda a, b: turn_onto(a, b)[1:],
        MISTAKE, "shape"),
    Answer(ch05.check_matrix, "right, the normalised form",
        lambda q: (lambda w, x, y, z, n: np.array([
            [n - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), n - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), n - 2 * (x * x + y * y)]]) / n)(*q, q @ q),
        RIGHT),
    Answer(ch05.check_matrix, "right, normalise first",
        lambda q: matrix(q / np.linalg.norm(q)),
        RIGHT),
    Answer(ch05.check_matrix, "to_matrix",
        lambda q: Quaternion(q).to_matrix(),
        MISTAKE, "to_matrix"),
    Answer(ch05.check_matrix, "rotate",
        lambda q: np.column_stack([Quaternion(q).rotate(e) for e in np.eye(3)]),
        MISTAKE, "rotate"),
    Answer(ch05.check_matrix, "q* for q⁻¹",
        lambda q: np.column_stack([hamilton(hamilton(q, np.r_[0.0, e]), _conjugate(q))[1:]
                                   for e in np.eye(3)]),
        MISTAKE, "q⁻¹ = q*/|q|²"),
    Answer(ch05.check_matrix, "the slide's row-vector matrix",
        lambda q: matrix(q).T,
        MISTAKE, "row vectors"),
    Answer(ch05.check_matrix, "the unit formula", ch05._unit_formula, MISTAKE, "|q| = 1"),
    Answer(ch05.check_matrix, "scalar last",
        lambda q: matrix(np.r_[q[3], q[0], q[1], q[2]]),
        MISTAKE, "scalar-last"),
    Answer(ch05.check_matrix, "rows of q e_k q⁻¹ (row-vector use)",
        lambda q: np.vstack([hamilton(hamilton(q, np.r_[0.0, e]), _conjugate(q) / (q @ q))[1:]
                             for e in np.eye(3)]),
        MISTAKE, "row vectors"),
    Answer(ch05.check_compose, "right, the other sign (2)", lambda a, b: -compose(a, b), RIGHT),
    Answer(ch05.check_compose, "right, by from_axis_angle",
        lambda a, b: (Quaternion.from_axis_angle([1, 0, 0], a)
                      * Quaternion.from_axis_angle([0, 0, 1], b)).array,
        RIGHT),
    Answer(ch05.check_compose, "right, the carried axis",
        lambda a, b: hamilton(
            _axis_angle(Quaternion(_axis_angle([1, 0, 0], a)).rotate([0, 0, 1]), b),
            _axis_angle([1, 0, 0], a)),
        RIGHT),
    Answer(ch05.check_compose, "about world z",
        lambda a, b: hamilton(_axis_angle([0, 0, 1], b),
                              _axis_angle([1, 0, 0], a)),
        MISTAKE, "world"),
    Answer(ch05.check_compose, "about world z, other sign",
        lambda a, b: -hamilton(_axis_angle([0, 0, 1], b), _axis_angle([1, 0, 0], a)),
        MISTAKE, "world"),
    Answer(ch05.check_compose, "full angles",
        lambda a, b: hamilton([np.cos(a), np.sin(a), 0, 0], [np.cos(b), 0, 0, np.sin(b)]),
        MISTAKE, "q_x q_z q_x⁻¹"),
    Answer(ch05.check_compose, "angles read as degrees",
        lambda a, b: compose(np.deg2rad(a), np.deg2rad(b)),
        MISTAKE, "in radians", own_hint=True),
    Answer(ch05.check_compose, "a and b swapped",
        lambda a, b: compose(b, a),
        MISTAKE, "q_x q_z q_x⁻¹"),
    Answer(ch05.check_compose, "the sum of the two",
        lambda a, b: (_axis_angle([1, 0, 0], a)
                      + _axis_angle([0, 0, 1], b)) / 2,
        MISTAKE, "q_x q_z q_x⁻¹"),
    Answer(ch05.check_compose, "degrees",
        lambda a, b: compose(np.rad2deg(a), np.rad2deg(b)),
        MISTAKE, "q_x q_z q_x⁻¹"),
    Answer(ch05.check_from_matrix, "right, the other sign (2)", lambda R: -from_matrix(R), RIGHT),
    Answer(ch05.check_from_matrix, "right, the eigenvector of 4 q qᵀ",
        lambda R: np.linalg.eigh(four_q_q(R))[1][:, -1],
        RIGHT),
    Answer(
        ch05.check_from_matrix,
        "right, arccos of the trace and R's eigenvector for 1 (√eps at a float half turn)",
        _arccos_eigenvector_from_matrix,
        RIGHT),
    Answer(
        ch05.check_from_matrix,
        "copysign, Shepperd only where the differences are exactly 0 (a reader's answer)",
        _copysign_with_fallback,
        MISTAKE, "rounding noise"),
    Answer(ch05.check_from_matrix, "a symmetric R taken as a half turn (a reader's answer)",
        _symmetric_is_a_half_turn,
        MISTAKE, "off by 4e-05"),
    Answer(ch05.check_from_matrix, "Shepperd, w's sign wrong in the y branch (a reader's answer)",
        _y_branch_w_flipped,
        MISTAKE, "wrong sign in one branch"),
    Answer(
        ch05.check_from_matrix,
        "arccos, the identity where the skew part vanishes (a reader's answer)",
        _arccos_skew_from_matrix,
        MISTAKE, "largest"),
    Answer(ch05.check_from_matrix, "Quaternion.from_matrix",
        lambda R: Quaternion.from_matrix(R).array,
        MISTAKE, "from_matrix"),
    Answer(ch05.check_from_matrix, "copysign", _copysign_from_matrix, MISTAKE, "sums"),
    Answer(ch05.check_from_matrix, "only w or x", _w_or_x_from_matrix, MISTAKE, "NaN"),
    Answer(ch05.check_from_matrix, "scalar last",
        lambda R: np.roll(from_matrix(R), -1),
        MISTAKE, "scalar-last"),
    Answer(ch05.check_log, "right, through the unit quaternion",
        lambda q: _log_unit_only(q / np.linalg.norm(q)) + [np.log(np.linalg.norm(q)), 0, 0, 0],
        RIGHT),
    Answer(ch05.check_log, "Quaternion.log", lambda q: Quaternion(q).log().array, MISTAKE, "log"),
    Answer(ch05.check_log, "the unit formula only", _log_unit_only, MISTAKE, "ln|q|"),
    Answer(ch05.check_log, "the log of −q", lambda q: log(-np.asarray(q)), MISTAKE, "log(−q)"),
    Answer(ch05.check_log, "minus the log", lambda q: -log(q), MISTAKE, "points against"),
    Answer(ch05.check_log, "ln|q|² for ln|q| (a reader's answer)",
        lambda q: log(q) + [np.log(np.linalg.norm(q)), 0, 0, 0],
        MISTAKE, "not ln|q|²"),
    Answer(ch05.check_log, "2 log q", lambda q: 2 * log(q), MISTAKE, "2 log q"),
    Answer(ch05.check_log, "arcsin", ch05._log_arcsin, MISTAKE, "atan2"),
    Answer(ch05.check_log, "unit axis forgotten", ch05._log_unnormalized, MISTAKE, "unit axis"),
    Answer(ch05.check_log, "half the rotation vector",
        lambda q: np.r_[np.log(np.linalg.norm(q)), Quaternion(q).to_rotvec() / 2],
        MISTAKE, "to_rotvec"),
    Answer(ch05.check_exp, "right, e^a times exp of the pure part",
        lambda u: np.exp(u[0]) * _exp_pure_only(np.r_[0.0, u[1:]]),
        RIGHT),
    Answer(ch05.check_exp, "right, the power series",
        lambda u: sum(_power(u, n) for n in range(60)),
        RIGHT),
    Answer(ch05.check_exp, "Quaternion.exp", lambda u: Quaternion(u).exp().array, MISTAKE, "exp"),
    Answer(ch05.check_exp, "the pure part only", _exp_pure_only, MISTAKE, "real part"),
    Answer(ch05.check_exp, "minus exp", lambda u: -exp(u), MISTAKE, "exp(0) = 1"),
    Answer(ch05.check_exp, "not a unit axis", ch05._exp_unnormalized, MISTAKE, "unit vector"),
    Answer(ch05.check_exp, "e^a added",
        lambda u: _exp_pure_only(u) + [np.exp(u[0]) - 1, 0, 0, 0],
        MISTAKE, "real part"),
    Answer(ch05.check_exp, "from_axis_angle",
        lambda u: Quaternion.from_axis_angle(u[1:] if np.any(u[1:]) else [1, 0, 0],
                                             2 * np.linalg.norm(u[1:])).array,
        MISTAKE, "from_axis_angle"),
    Answer(ch05.check_matrix, "matrix by products", _matrix_by_products, RIGHT),
    Answer(ch05.check_matrix, "np.transpose(_matrix_by_products(q))",
        lambda q: np.transpose(_matrix_by_products(q)),
        MISTAKE, "row vectors"),
    Answer(ch05.check_compose, "x then body z", ch05._x_then_body_z, RIGHT),
    Answer(ch05.check_compose, "x then world z", ch05._x_then_world_z, MISTAKE, "world"),
    Answer(ch05.check_compose, "a Quaternion, the other sign", _compose_quaternion, RIGHT),
    Answer(ch05.check_compose, "world",
        lambda a, b: (Quaternion.from_axis_angle([0, 0, 1], b)
                      * Quaternion.from_axis_angle([1, 0, 0], a)).array,
        MISTAKE, "world", own_hint=True),
    Answer(ch05.check_log, "_log_by_arcsin(q)",
        lambda q: _log_by_arcsin(q),
        MISTAKE, "use atan2(|v|, w)", own_hint=True),
]


def test_log_and_exp_signs_are_not_free():
    assert not ch05.check_log(lambda q: -log(q))  # a logarithm has no sign freedom
    assert not ch05.check_exp(lambda u: -exp(u))


def test_from_matrix_tries_exact_half_turns_about_y_z_and_mixed_axes():
    """The cases hold 2 r rᵀ − I about y, z and axes with mixed signs, exactly."""
    matrices = [case[0] for case in ch05._HALF_TURN_CASES]
    for axis in ([0, 1, 0], [0, 0, 1], [1, -1, 0], [0, 1, -1]):
        r = np.asarray(axis, float) / np.linalg.norm(axis)
        assert any(np.array_equal(m, 2 * np.outer(r, r) - np.eye(3))
                   or np.allclose(m, 2 * np.outer(r, r) - np.eye(3), atol=0, rtol=0)
                   or np.abs(m - (2 * np.outer(r, r) - np.eye(3))).max() < 1e-15 for m in matrices)


def test_a_wrong_answer_where_either_sign_is_right_says_so():
    reference = recorded(ch05.check_compose)["reference"]
    verdict = ch05.check_compose(lambda a, b: -nudged(reference(a, b), 1e-4))
    assert "(or its negative), got" in verdict.message and "off by 0.0001" in verdict.message


# ---- the chapter's explorer presets -------------------------------------------------------


def test_the_controls_have_the_names_the_update_functions_take():
    assert set(order_controls()) == {"angle1", "axis1", "angle2", "axis2"}
    assert all(order_controls()[f"axis{k}"].value in AXES for k in (1, 2))
    assert [c.value for c in component_controls((1, 0.5, 0, 0.5)).values()] == [1, 0.5, 0, 0.5]
    controls, player = double_cover_controls()
    assert controls["theta"].max == 720
    assert "qanim-play" in player.children[0].get_state()["_dom_classes"]  # the page's classes


def test_half_angle_figure_draws_three_arrows_in_each_plane():
    figure = HalfAngleFigure()
    q = Quaternion.from_axis_angle([0, 0, 1], np.pi / 2)
    p = Quaternion(0, 0.8, 0, 0.6)
    figure.show(p, q * p, q * p * q.inverse())
    first = figure.view.png()
    assert all(len(ax.patches) == 3 for ax in figure.panels)
    figure.show(p, p, p)  # redrawing moves the arrows, it does not add to them
    assert all(len(ax.patches) == 3 for ax in figure.panels)
    assert figure.view.png() != first
    assert_blitting_draws_the_whole_figure(figure.view)


def test_half_angle_figure_draws_q_p_red_and_q_p_q_inverse_blue_where_they_are():
    """What the sentence asks the student to watch is what the figure draws: `q p` red and
    `q p q⁻¹` blue (`p` grey), at their (w, z) in the left panel and (x, y) in the right,
    at the explorer's edge values too; an arrow of zero length (the left panel at elevation
    0, the right one at ±90°) is not drawn."""
    figure = HalfAngleFigure()
    for theta, elevation in [(90, 35), (300, 90), (-180, 0), (0, -90), (360, 35), (45, -60)]:
        t, e = np.deg2rad(theta), np.deg2rad(elevation)
        q = Quaternion.from_axis_angle([0, 0, 1], t)
        p = Quaternion(0, np.cos(e), 0, np.sin(e))
        figure.show(p, q * p, q * p * q.inverse())
        c, s = np.cos(t / 2), np.sin(t / 2)
        expected = {
            "#9aa0a6": p.array,
            "#d62728": [-s * np.sin(e), c * np.cos(e), s * np.cos(e), c * np.sin(e)],
            "#1f77b4": [0, np.cos(e) * np.cos(t), np.cos(e) * np.sin(t), np.sin(e)],
        }
        for ax, (i, j) in zip(figure.panels, [(0, 3), (1, 2)]):
            assert sorted(to_hex(a.get_facecolor()) for a in ax.patches) == sorted(expected)
            for arrow in ax.patches:
                tip = np.array(expected[to_hex(arrow.get_facecolor())])[[i, j]]
                assert arrow.get_visible() == (np.hypot(*tip) > 1e-9), (theta, elevation)
                if arrow.get_visible():
                    assert np.min(np.hypot(*(arrow.get_xy() - tip).T)) < 1e-9


def assert_blitting_draws_the_whole_figure(view) -> None:
    """The animated artists drawn on the cached background look like a full draw (with the
    same layout), and the figure itself (``savefig``, the lecture figures) still draws them."""
    view.draw()
    full_draws = []
    draw = view.canvas.draw
    view.canvas.draw = lambda: full_draws.append(1) or draw()
    blitted = view.draw().copy()
    view.canvas.draw = draw
    assert full_draws == [], "the second draw blits: the figure is not drawn again"
    engine = view.figure.get_layout_engine()
    view.figure.set_layout_engine("none")
    view.canvas.draw()
    full = np.asarray(view.canvas.buffer_rgba()).astype(int)
    view.figure.set_layout_engine(engine)
    # (the animated artists come last: lines at zorder 2 no longer cross the arrows)
    assert np.abs(full - blitted).mean() < 0.3, "blitting shows the same picture"
    for artist in view.animated:
        assert artist.get_visible() and not artist.get_animated()
    view.figure.savefig(io.BytesIO(), format="png")  # runs the layout again: a new background
    assert np.abs(view.draw().astype(int) - view.draw()).max() == 0


def test_double_cover_figure_marks_the_current_point_on_the_path():
    figure = DoubleCoverFigure()
    path = np.c_[np.cos(np.linspace(0, 2 * np.pi, 145)), np.sin(np.linspace(0, 2 * np.pi, 145)),
                 np.zeros(145)]
    figure.show(path, 360.0, {"1": path[0], "−1": path[72]})
    point = np.array([axis[0] for axis in figure.point.get_data_3d()])
    assert np.allclose(point, path[72]) and figure.cursor.get_xdata()[0] == 360.0
    assert len(figure.labels) == 2
    assert_blitting_draws_the_whole_figure(figure.view)
    labels = list(figure.labels)
    figure.show(path, 180.0, {"1": path[1], "−1": path[73]})
    assert figure.labels == labels, "the same landmarks: moved, not made again"
    assert_blitting_draws_the_whole_figure(figure.view)
    figure.show(path, 0.0, {})
    assert not figure.labels and len(figure.done.get_data_3d()[0]) == 1
