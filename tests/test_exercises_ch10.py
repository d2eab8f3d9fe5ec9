"""Chapter 10's checkers: right answers in the forms a careful student writes pass, every wrong
answer tried fails with a hint true for it, stubs are reported, the cases never change, and the
fallback hint never gives the answer (the shared rules for every checker are in
test_exercises.py)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy import optimize

from qanim import ik
from qanim.exercises import ch10
from qanim.joints import Joint
from qanim.quaternion import Quaternion
from qanim.skeleton import Skeleton

# ---- exercise 1: where a planar two-link arm's Jacobian is singular -----------------------------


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


ELBOW_RIGHT = [
    lambda l1, l2: [0, np.pi],
    lambda l1, l2: (np.pi, 0.0),  # another order, a tuple
    lambda l1, l2: np.array([0.0, -np.pi]),  # −π is the same turn as π
    lambda l1, l2: [2 * np.pi, np.pi],  # 2π is the straight arm again
    lambda l1, l2: [0, np.pi, -np.pi],  # π named twice
    lambda l1, l2: np.arccos([1.0, -1.0]),  # cos θ₂ = ±1
    lambda l1, l2: [0, 3 * np.pi],
    _scanned,  # numerical, within 1e-9
    lambda l1, l2: [0, np.pi + 4e-16],  # one ulp past π: the same turn
    lambda l1, l2: [0, np.pi + 1e-12],
    lambda l1, l2: [-1e-12, np.pi - 1e-12],
    lambda l1, l2: [_newton_from(l1, l2, 3.3), _newton_from(l1, l2, 0.2)],
    lambda l1, l2: [-np.pi + 1e-12, 1e-12],  # −π + ε is the turn π + ε
    _bracketed,  # a sign-change grid past π, refined by brentq
]
ELBOW_WRONG = {
    "straight only": (lambda l1, l2: [0.0], "folded back"),
    "cosine zeros": (lambda l1, l2: [-np.pi / 2, np.pi / 2], "right-angled elbow"),
    "degrees": (lambda l1, l2: [0, 180], "in degrees"),
    "folded only": (lambda l1, l2: [np.pi], None),
    "lengths matter": (lambda l1, l2: [0, np.pi] if l1 == l2 else [0], None),
    "near miss": (lambda l1, l2: [0, np.pi - 1e-4], None),
    "an extra angle": (lambda l1, l2: [0, np.pi / 2, np.pi], None),
    "nothing": (lambda l1, l2: [], None),
    "nan": (lambda l1, l2: [np.nan, np.pi], None),
    "θ₁ instead": (lambda l1, l2: [np.arctan2(l2, l1), np.pi], None),
}


# ---- exercise 2: how many damped steps close the error along a weak direction -------------------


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


STEPS_RIGHT = [
    lambda s, lam, shrink: (_left(s, lam), _count(_left(s, lam), shrink)),
    lambda s, lam, shrink: [
        1 / (1 + (s / lam) ** 2),
        -math.log(shrink) / math.log1p((s / lam) ** 2) // 1 + 1,
    ],
    lambda s, lam, shrink: np.array(
        [1 - s**2 / (s**2 + lam**2), np.ceil(np.log10(shrink) / np.log10(_left(s, lam)))]
    ),
    lambda s, lam, shrink: (np.float64(_left(s, lam)), np.int64(_count(_left(s, lam), shrink))),
    _by_loop,
    _by_simulation,  # numerical, on a real 2 × 2 Jacobian
]
STEPS_WRONG = {
    "taken off": (lambda s, lam, shrink: ch10._taken_off(s, lam, shrink), "takes off"),
    "rounded down": (
        lambda s, lam, shrink: (_left(s, lam), _count(_left(s, lam), shrink, math.floor)),
        "one step short",
    ),
    "λ unsquared": (
        lambda s, lam, shrink: (lam / (s**2 + lam), _count(lam / (s**2 + lam), shrink)),
        "enters squared",
    ),
    "undamped": (lambda s, lam, shrink: (0.0, 1), "pseudo-inverse"),
    "the gain as what is left": (lambda s, lam, shrink: (s / (s**2 + lam**2), 1), None),
    "swapped": (lambda s, lam, shrink: ch10._damped_steps(s, lam, shrink)[::-1], None),
    "steps only": (lambda s, lam, shrink: ch10._damped_steps(s, lam, shrink)[1], None),
    "one too many": (lambda s, lam, shrink: ch10._damped_steps(s, lam, shrink) + [0, 1], None),
    "σ/λ unsquared": (
        lambda s, lam, shrink: (lam / (s + lam), _count(lam / (s + lam), shrink)),
        None,
    ),
    "near miss": (lambda s, lam, shrink: ch10._damped_steps(s, lam, shrink) + [1e-4, 0], None),
    "unrounded": (
        lambda s, lam, shrink: (_left(s, lam), _count(_left(s, lam), shrink, float)),
        "whole steps",
    ),
}


# ---- exercise 3: the direction that changes nothing at a pole -----------------------------------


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


NULL_RIGHT = [
    lambda b: [1, 0, np.sign(b)],
    lambda b: -np.array([1, 0, np.sign(b)]) / np.sqrt(2),  # the other sign, unit
    lambda b: (3.0, 0.0, 3.0 * np.sin(b)),  # sin(±π/2) = ±1, a multiple
    lambda b: [np.sin(b), 0, 1],
    lambda b: np.array([[1, 0, round(np.sin(b))]]),  # a (1, 3) row
    _null_by_svd,
    _null_by_trying,
    _null_by_finite_differences,
    _null_of_the_axes,
    lambda b: [0.7071067811865475, 0, np.sign(b) * 0.7071067811865477],  # the tie |δa| = |δc|
    lambda b: [-0.7071067811865477, 0, -np.sign(b) * 0.7071067811865475],
]
NULL_WRONG = {
    "same at both poles": (lambda b: [1, 0, 1], "at b = −90°"),
    "the middle angle": (lambda b: [0, 1, 0], "lost direction mixes a and c"),
    "opposite at both poles": (lambda b: [1, 0, -1], None),
    "poles swapped": (lambda b: [1, 0, -np.sign(b)], None),
    "zero": (lambda b: [0, 0, 0], None),
    "a only": (lambda b: [1, 0, 0], None),
    "two entries": (lambda b: [1, np.sign(b)], None),
    "near miss": (lambda b: [1, 0, np.sign(b) + 1e-4], None),
    "b in degrees": (lambda b: [1, 0, np.sign(np.degrees(b)) * 0.5], None),
    "the lost output axis": (lambda b: [np.cos(0.4), np.sin(0.4), 0], None),
}


CHECKERS = {
    "elbow": (ch10.check_elbow_singularities, ELBOW_RIGHT, ELBOW_WRONG),
    "steps": (ch10.check_damped_steps, STEPS_RIGHT, STEPS_WRONG),
    "null": (ch10.check_null_direction, NULL_RIGHT, NULL_WRONG),
}
RIGHT = [(c, r) for name, (c, rights, _) in CHECKERS.items() for r in rights]
WRONG = [
    (checker, name, wrong, words)
    for checker, _, wrongs in CHECKERS.values()
    for name, (wrong, words) in wrongs.items()
]


@pytest.mark.parametrize(("checker", "right"), RIGHT)
def test_right_answers_in_the_forms_a_student_writes_pass(checker, right):
    verdict = checker(right)
    assert verdict, verdict


@pytest.mark.parametrize(("checker", "name", "wrong", "words"), WRONG, ids=[w[1] for w in WRONG])
def test_every_wrong_answer_fails_and_a_typical_mistake_gets_its_own_hint(
    checker, name, wrong, words
):
    verdict = checker(wrong)
    assert verdict.status == "wrong", (name, verdict)
    if words:
        assert words in verdict.hint, verdict


def stub(*args):
    raise NotImplementedError


@pytest.mark.parametrize("checker", [c for c, _, _ in CHECKERS.values()])
def test_a_stub_is_unsolved_and_the_verdict_is_the_same_every_call(checker):
    assert checker(stub).status == "unsolved"
    wrong = lambda *args: np.zeros(3)  # noqa: E731
    assert len({str(checker(wrong)) for _ in range(3)}) == 1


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
