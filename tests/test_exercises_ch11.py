"""Chapter 11's checkers accept answers written as a student would, report stubs, and name
each typical mistake (the shared rules for every checker are in test_exercises.py)."""

from __future__ import annotations

import numpy as np
import pytest

from qanim import Quaternion
from qanim.dualquat import DualQuaternion
from qanim.exercises import ch11
from tests.test_exercises import _recorded


def motion_to_dual(r, t):
    return np.r_[r, (0.5 * Quaternion(0, *t) * Quaternion(r)).array]


def translation_of(sigma):
    return 2 * (Quaternion(sigma[4:]) * Quaternion(sigma[:4]).conjugate()).vector


def blend_two(a, b, w, sign_of=slice(0, 4)):
    b = -b if a[sign_of] @ b[sign_of] < 0 else b
    blended = (1 - w) * a + w * b
    n = np.linalg.norm(blended[:4])
    r, d = blended[:4] / n, blended[4:] / n
    return np.r_[r, d - (r @ d) * r]


def stub(*args):
    raise NotImplementedError


@pytest.mark.parametrize(
    ("checker", "right", "wrongs"),
    [
        (
            ch11.check_motion_to_dual,
            motion_to_dual,
            [ch11._without_half, ch11._body_order, ch11._translation_only, ch11._conjugated],
        ),
        (
            ch11.check_translation_of,
            translation_of,
            [ch11._without_two, ch11._conjugate_first, ch11._dual_vector, ch11._times_r],
        ),
        (
            ch11.check_blend_two,
            blend_two,
            [
                ch11._no_sign_rule,
                ch11._real_only,
                ch11._unnormalised,
                ch11._all_eight,
                ch11._dual_parts,
            ],
        ),
    ],
    ids=["motion", "translation", "blend"],
)
def test_right_answers_pass_and_each_typical_mistake_is_named(checker, right, wrongs):
    assert checker(right)
    assert checker(stub).status == "unsolved"
    generic = checker(lambda *a: np.zeros(8)).hint
    # each mistake gets its own explanation, not another's: the first case it fails on tells
    # it from the others (the blend's diagnoses are wrapped, and keep the names)
    explanations = {f.__name__: text for f, text in _recorded(checker)["diagnoses"]}
    assert set(explanations) == {wrong.__name__ for wrong in wrongs}
    for wrong in wrongs:
        verdict = checker(wrong)
        assert verdict.status == "wrong"
        assert verdict.hint == explanations[wrong.__name__] != generic, wrong


def test_the_blend_may_be_either_sign_and_either_normalisation_and_nothing_else():
    # compared by where it moves three points: −σ, and d left with a part along r, are right;
    # a near miss, an unnormalised blend and swapped weights are not (so the generic near-miss
    # tests of test_exercises.py, which compare the result itself, skip this checker)
    def only_divided(a, b, w):
        b = -b if a[:4] @ b[:4] < 0 else b
        blended = (1 - w) * a + w * b
        return blended / np.linalg.norm(blended[:4])

    for other in (
        lambda *args: -blend_two(*args),
        only_divided,
        lambda *args: blend_two(*args) + np.r_[np.zeros(7), 1e-12],
    ):
        assert ch11.check_blend_two(other)
    near = ch11.check_blend_two(lambda *args: blend_two(*args) + np.r_[np.zeros(7), 1e-4])
    assert near.status == "wrong" and "off by 0.0002" in near.message
    for wrong in (
        lambda *args: 2 * blend_two(*args),
        lambda a, b, w: blend_two(b, a, w),  # the weights swapped
        lambda a, b, w: blend_two(a, b, 1 - w),
    ):
        assert ch11.check_blend_two(wrong).status == "wrong"


def test_the_blend_cases_need_the_sign_rule_and_the_dual_norm():
    """Each typical mistake fails on at least one case: some pair points away from the
    other, some blend is far from unit, and on some pair a sign rule read on the dual parts
    or on all 8 numbers (translations of metres) disagrees with the one on r."""
    cases = ch11._BLENDS
    assert any(a[:4] @ b[:4] < 0 for a, b, _ in cases)
    assert any(np.linalg.norm((1 - w) * a[:4] + w * b[:4]) < 0.99 for a, b, w in cases)
    assert any(a[:4] @ b[:4] > 0 > a[4:] @ b[4:] and a @ b > 0 for a, b, _ in cases)
    assert any(a[:4] @ b[:4] > 0 > a @ b for a, b, _ in cases)


# ---- the answers of the independent reader of chapter 11 ----------------------------------------


def _half_t_r_conjugate(r, t):
    return np.r_[r, (0.5 * Quaternion(0, *t) * Quaternion(r).conjugate()).array]


def _motion_in_float32(r, t):
    r, t = np.float32(r), np.float32(t)
    return np.r_[r, (0.5 * Quaternion(0, *t) * Quaternion(r)).array.astype(np.float32)]


def _two_d_r(sigma):
    return 2 * (Quaternion(sigma[4:]) * Quaternion(sigma[:4])).vector


def _signed_on(part):
    return lambda a, b, w: blend_two(a, b, w, sign_of=part)


def _library_blend(a, b, w):
    return DualQuaternion.blend(DualQuaternion(np.stack([a, b])), [1 - w, w]).array


READER = [  # (checker, answer, verdict, words the hint or message must have)
    (ch11.check_motion_to_dual, _half_t_r_conjugate, "wrong", "with r itself"),
    (ch11.check_motion_to_dual, _motion_in_float32, "correct", "all 3 test inputs"),
    (
        ch11.check_motion_to_dual,
        lambda r, t: DualQuaternion.from_rotation_translation(r, t).array,
        "wrong",
        "calls `DualQuaternion.from_rotation_translation`",
    ),
    (ch11.check_translation_of, _two_d_r, "wrong", "2 d r is t r r"),
    (
        ch11.check_translation_of,
        lambda sigma: DualQuaternion(sigma).to_rotation_translation()[1],
        "wrong",
        "calls `DualQuaternion.to_rotation_translation`",
    ),
    (
        ch11.check_translation_of,
        lambda sigma: DualQuaternion(sigma).transform_points([0, 0, 0]),
        "wrong",
        "calls `DualQuaternion.transform_points`",
    ),
    (ch11.check_blend_two, _signed_on(slice(0, 8)), "wrong", "the dot of all 8 numbers"),
    (ch11.check_blend_two, _signed_on(slice(4, 8)), "wrong", "not the dual parts"),
    (ch11.check_blend_two, _library_blend, "wrong", "calls `DualQuaternion.blend`"),
]


@pytest.mark.parametrize(("checker", "answer", "status", "words"), READER)
def test_the_readers_answers_get_their_verdicts_and_hints(checker, answer, status, words):
    verdict = checker(answer)
    assert verdict.status == status, verdict
    assert words in f"{verdict.message} {verdict.hint}", verdict


def test_the_sign_rule_on_all_8_numbers_fails_on_the_readers_pair():
    """a = 10° about z with t = (3, 0, 0) m, b = 20° with t = (−3, 0, 0) m, w = ½: r_a · r_b
    = 0.996 but the 8-number dot is −1.25, so b is flipped: a 165° turn with t = (0, −68.7,
    0) m instead of the blend's 15° with t = (0, 0.131, 0) m."""
    a, b, w = ch11._BLENDS[-1]
    assert np.isclose(a[:4] @ b[:4], 0.996, atol=5e-4) and np.isclose(a @ b, -1.25, atol=5e-3)
    for blend, degrees, shift in ((_signed_on(slice(0, 8)), 165, -68.7), (blend_two, 15, 0.131)):
        rotation, t = DualQuaternion(blend(a, b, w)).to_rotation_translation()
        assert np.isclose(np.degrees(2 * np.arccos(abs(rotation.w))), degrees)
        assert np.allclose(t, [0, shift, 0], atol=5e-4 * abs(shift))
