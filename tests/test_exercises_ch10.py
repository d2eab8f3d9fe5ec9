"""Chapter 10's checkers accept answers written as a student would, report stubs, and name
each typical mistake (the shared rules for every checker are in test_exercises.py)."""

from __future__ import annotations

import numpy as np
import pytest

from qanim.exercises import ch10


def ccd_hinge_step(axis, u, v):
    u_perp = u - (u @ axis) * axis
    v_perp = v - (v @ axis) * axis
    return np.arctan2(axis @ np.cross(u_perp, v_perp), u_perp @ v_perp)


def hinge_column(axis, joint, end):
    return np.cross(axis, end - joint)


def euler_axes(a, b):
    z = np.array([0.0, 0.0, 1.0])
    y = np.array([-np.sin(a), np.cos(a), 0.0])
    x = np.array([np.cos(a) * np.cos(b), np.sin(a) * np.cos(b), -np.sin(b)])
    return np.stack([z, y, x])


def stub(*args):
    raise NotImplementedError


@pytest.mark.parametrize(
    ("checker", "right", "wrongs"),
    [
        (ch10.check_ccd_hinge_step, ccd_hinge_step, [ch10._unprojected, ch10._unsigned]),
        (ch10.check_hinge_column, hinge_column, [ch10._reversed_cross, ch10._from_origin]),
        (ch10.check_euler_axes, euler_axes, [ch10._unturned, ch10._as_columns]),
    ],
    ids=["ccd-step", "column", "euler-axes"],
)
def test_right_answers_pass_and_each_typical_mistake_is_named(checker, right, wrongs):
    assert checker(right)
    assert checker(stub).status == "unsolved"
    for wrong in wrongs:
        verdict = checker(wrong)
        assert verdict.status == "wrong"
        assert verdict.hint and verdict.hint != checker(lambda *a: np.zeros(7)).hint, wrong


def test_the_hinge_step_may_be_any_angle_of_the_turn_and_nothing_else():
    # φ + 2πk turns u as φ does: [0, 2π) or a turn more is right; half a turn, a near miss,
    # degrees are not (compared in (−π, π], so the generic near-miss tests skip this checker)
    for other in (
        lambda *args: ccd_hinge_step(*args) % (2 * np.pi),
        lambda *args: ccd_hinge_step(*args) - 4 * np.pi,
        lambda *args: ccd_hinge_step(*args) + 5e-10,
    ):
        assert ch10.check_ccd_hinge_step(other)
    near = ch10.check_ccd_hinge_step(lambda *args: ccd_hinge_step(*args) + 1e-4)
    assert near.status == "wrong" and "off by 0.0001" in near.message
    for wrong in (
        lambda *args: ccd_hinge_step(*args) + np.pi,
        lambda *args: ccd_hinge_step(*args) + 2e-9,
        lambda *args: np.degrees(ccd_hinge_step(*args)),
    ):
        assert ch10.check_ccd_hinge_step(wrong).status == "wrong"


def test_the_euler_axes_align_exactly_at_the_lock():
    # The fact exercise 3 leads to: at b = ±90° the first and the third axis are parallel.
    for a in np.linspace(-3, 3, 13):
        for b in (np.pi / 2, -np.pi / 2):
            axes = ch10._zyx_axes(a, b)
            assert np.linalg.norm(np.cross(axes[0], axes[2])) < 1e-12
        assert np.linalg.norm(np.cross(*ch10._zyx_axes(a, 1.5)[[0, 2]])) > 0.07
