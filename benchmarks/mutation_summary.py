"""Markdown summary of the mutmut runs made by ``benchmarks/mutation.sh``.

Usage (``benchmarks/mutation.sh`` does it):
``python benchmarks/mutation_summary.py /tmp/qanim-mutation > benchmarks/mutation-summary.md``.
Reads each module's scratch directory (``mutmut results --all true`` and ``mutmut show``) and
prints, per module, the numbers of mutants, killed, survived, timeouts and not run, the run time,
and every survivor's diff. Survivors listed in ``EQUIVALENT`` are counted apart with the reason.
"""

from __future__ import annotations

import json
import re
import subprocess
import sys
from collections import Counter
from pathlib import Path

# mutant name -> one-line reason it behaves exactly like the original (an equivalent mutant)
EQUIVALENT: dict[str, str] = {
    # bvh (bvhmut)
    "qanim.bvh.x__axes_rotation__mutmut_3": "angles is always (F, 0) here: shape[:+1] is "
    "shape[:-1]",
    "qanim.bvh.x__axes_rotation__mutmut_4": "angles is always (F, 0) here: the () identity "
    "broadcasts over the F frames like the (F,) one",
    "qanim.bvh.x__check_structure__mutmut_11": "has_children as floats holds 1.0 where the "
    "bools hold True: the same truth value",
    "qanim.bvh.x__check_structure__mutmut_13": "has_children as floats holds 1.0 where the "
    "bools hold True: the same truth value",
    "qanim.bvh.x__check_structure__mutmut_15": "parents[1] is always 0 (parents come first), "
    "and a root End Site is refused by j == 0 anyway",
    "qanim.bvh.x__joint_angles__mutmut_36": "a + 180° and a − 180° are the same angle; the "
    "file differs only when frame 0 takes the second solution (k < 3): its channel shifted "
    "by 360°, the same rotations",
    "qanim.bvh.x__joint_angles__mutmut_42": "a, b, c are (F,): axis +1 of their stack is "
    "axis -1",
    "qanim.bvh.x__joint_angles__mutmut_78": "a tie never decides: for k = 1, 2 the two "
    "k-angle rotations are a half turn apart, so equal errors are ≥ 90° and the save is "
    "refused; for k = 0 both are the identity and no angle is written",
    "qanim.bvh.x__joint_angles__mutmut_82": "differs only at an error of exactly the "
    "tolerance, 1e-8 rad, where either verdict is right",
    "qanim.bvh.x__joint_columns__mutmut_52": "the columns are (F,): axis +1 of their stack "
    "is axis -1",
    "qanim.bvh.x__open_joint__mutmut_51": "joint 0 is the ROOT, never an End Site, so "
    "parent 0 never has end set",
    "qanim.bvh.x__open_joint__mutmut_52": "joint 0 is the ROOT, never an End Site, so "
    "parent 0 never has end set",
    "qanim.bvh.x__parse_motion__mutmut_73": "only turns the numpy fast path off: the "
    "line-by-line reader gives the same values, slower (benchmarks/bench_bvh.py)",
    "qanim.bvh.x__parse_motion__mutmut_74": "only turns the numpy fast path off: the "
    "line-by-line reader gives the same values, slower (benchmarks/bench_bvh.py)",
    "qanim.bvh.x__parse_motion__mutmut_76": "a 1-D loadtxt result (one frame or one channel) "
    "only falls back to the line-by-line reader: the same values, slower",
    "qanim.bvh.x__parse_motion__mutmut_78": "only turns the numpy fast path off: the "
    "line-by-line reader gives the same values, slower (benchmarks/bench_bvh.py)",
    "qanim.bvh.x__parse_motion__mutmut_79": "only turns the numpy fast path off: the "
    "line-by-line reader gives the same values, slower (benchmarks/bench_bvh.py)",
    "qanim.bvh.x__parse_motion__mutmut_82": "only turns the numpy fast path off: the "
    "line-by-line reader gives the same values, slower (benchmarks/bench_bvh.py)",
    "qanim.bvh.x__parse_motion__mutmut_84": "None and False are both false: the fallback runs "
    "either way",
    "qanim.bvh.xǁMotionǁsample__mutmut_37": "changes only the last frame: slerp(r[F-2], "
    "r[F-1], 1) becomes slerp(r[F-1], r[F-1], 0), the same rotation (to rounding, maybe "
    "the other sign) and the same translation",
    "qanim.bvh.xǁMotionǁsample__mutmut_39": "changes only the last frame of a 2-frame clip: "
    "slerp(r0, r1, 1) becomes slerp(r1, r1, 0), the same rotation (to rounding, maybe the "
    "other sign) and the same translation",
    "qanim.bvh.xǁ_Namesǁend_site__mutmut_3": "the search then always starts at _end: the same "
    "name, in more steps when one joint has many End Sites",
    # mutation-a (_kernels, quaternion, euler, skeleton, bvh)
    "qanim._kernels.x_exp__mutmut_25": "astype(None) is astype(float64)",
    "qanim._kernels.x_log__mutmut_34": "the divisor is used only where the outer np.where "
    "already picks 0",
    "qanim._kernels.x_log__mutmut_35": "without an axis the vector part it scales is exactly 0",
    "qanim._kernels.x_log__mutmut_42": "w == 0 with no axis is the zero quaternion, refused above",
    "qanim._kernels.x_power__mutmut_4": "t is float64 from the callers and every product with "
    "it has an extended-precision operand",
    "qanim._kernels.x_power__mutmut_70": "the divisor is used only where the outer np.where "
    "already picks 0",
    "qanim._kernels.x_power__mutmut_71": "without an axis the vector part it scales is exactly 0",
    "qanim.quaternion.xǁQuaternionǁ__getitem____mutmut_10": "a trailing full slice after the "
    "key is the same index as (..., :), and too long a key fails either way",
    "qanim.quaternion.xǁQuaternionǁ__array____mutmut_2": "numpy casts what __array__ returns "
    "to the requested dtype",
    "qanim.quaternion.xǁQuaternionǁ__array____mutmut_5": "numpy casts what __array__ returns "
    "to the requested dtype",
    "qanim.quaternion.xǁQuaternionǁcanonical__mutmut_8": "take_along_axis defaults to "
    "axis=-1 (numpy ≥ 2.3; 2.4.6 here; older numpy would raise TypeError)",
    "qanim.quaternion.xǁQuaternionǁfrom_matrix__mutmut_34": "blockwise then only blocks "
    "differently; kernels.from_matrix takes any leading axes",
    "qanim.quaternion.xǁQuaternionǁto_axis_angle__mutmut_22": "the divisor is used only where "
    "the outer np.where already picks the x axis",
    "qanim.quaternion.xǁQuaternionǁto_rotvec__mutmut_12": "at s == 0 the vector part is 0, so "
    "any ratio gives the zero rotvec",
    "qanim.quaternion.xǁQuaternionǁto_rotvec__mutmut_30": "the divisor is used only where the "
    "outer np.where already picks 2",
    "qanim.quaternion.xǁQuaternionǁto_rotvec__mutmut_31": "at s == 0 the vector part it "
    "scales is exactly 0",
    "qanim.quaternion.xǁQuaternionǁdot__mutmut_12": "einsum never raises on overflow (the "
    "explicit check after it does), so this name is never shown",
    "qanim.quaternion.xǁQuaternionǁdot__mutmut_13": "einsum never raises on overflow (the "
    "explicit check after it does), so this name is never shown",
    "qanim.quaternion.xǁQuaternionǁdot__mutmut_14": "einsum never raises on overflow (the "
    "explicit check after it does), so this name is never shown",
    "qanim.quaternion.xǁQuaternionǁexp__mutmut_1": "after the e^w check every component is at "
    "most e^w ≤ the float64 maximum, so this name is never shown",
    "qanim.quaternion.xǁQuaternionǁexp__mutmut_2": "after the e^w check every component is at "
    "most e^w ≤ the float64 maximum, so this name is never shown",
    "qanim.quaternion.xǁQuaternionǁexp__mutmut_3": "after the e^w check every component is at "
    "most e^w ≤ the float64 maximum, so this name is never shown",
    "qanim.quaternion.xǁQuaternionǁ__array____mutmut_6": "np.array copies by default",
    "qanim.quaternion.xǁQuaternionǁto_matrix__mutmut_10": "blockwise then only blocks "
    "differently; kernels.to_matrix takes any leading axes",
    "qanim.bvh.x_load__mutmut_8": "codec names are case-insensitive: UTF-8 is utf-8",
    "qanim.bvh.x_save__mutmut_9": "codec names are case-insensitive: UTF-8 is utf-8",
    "qanim.bvh.x_load__mutmut_2": "the locale's encoding is UTF-8 here (elsewhere the 'Épaule' "
    "test kills it)",
    "qanim.bvh.x_load__mutmut_4": "the locale's encoding is UTF-8 here (elsewhere the 'Épaule' "
    "test kills it)",
    "qanim.bvh.x_save__mutmut_4": "the locale's encoding is UTF-8 here (elsewhere the 'Épaule' "
    "test kills it)",
    "qanim.bvh.x_save__mutmut_6": "the locale's encoding is UTF-8 here (elsewhere the 'Épaule' "
    "test kills it)",
    "qanim.bvh.x__circle_distance__mutmut_5": "(d − 180) mod 360 = (d + 180) mod 360",
    "qanim.bvh.x__joint_angles__mutmut_12": "the block's only warning is to_euler's "
    "GimbalLockWarning, which both ignore",
    "qanim.bvh.x__joint_angles__mutmut_28": "first is always (F, 3), where axis +1 is -1",
    "qanim._kernels.x_power__mutmut_75": "astype(None) is astype(float64)",
    "qanim._kernels.x_power__mutmut_91": "astype(None) is astype(float64)",
    "qanim._kernels.x_power__mutmut_81": "a[0] == 0 with no axis is the zero quaternion, "
    "refused above",
    "qanim._kernels.x_power__mutmut_82": "for a positive real q, phi = t·atan2(0, w) = 0, so "
    "along = 0, the x it replaces (up to the sign of 0)",
    "qanim._kernels.x_from_matrix__mutmut_9": "numpy reads any negative size in reshape as 'infer'",
    "qanim._kernels.x_from_matrix__mutmut_18": "einsum subscripts in upper case mean the same",
    "qanim._kernels.x_from_matrix__mutmut_21": "diagonal is always (n, 3): axis +1 is -1",
    "qanim._kernels.x_from_matrix__mutmut_29": "the stacked array is always (n, 4): axis +1 is -1",
    "qanim._kernels.x_from_matrix__mutmut_55": "out is always (n, 4): axis +1 is -1",
    "qanim._kernels.x_from_matrix__mutmut_36": "argmax over four columns never gives case 4",
    "qanim._kernels.x_from_matrix__mutmut_59": "dividing by ±1 is multiplying by it",
    "qanim._kernels.x_euler_from_matrix__mutmut_10": "mirror=None is falsy like False",
    # mutation-a end
    "qanim.constraints.x_swing_twist__mutmut_40": "differs only when |(w, (v·a)a)| is "
    "exactly 1e-12",
    "qanim.constraints.x_swing_twist__mutmut_60": "the divisor is used only where the outer "
    "np.where already picks the identity",
    "qanim.constraints.x_clamp_cone__mutmut_28": "at angle == limit the scale is limit/angle = 1",
    "qanim.constraints.x_clamp_cone__mutmut_38": "the fallback divisor is used only at angle 0, "
    "which is never > limit ≥ 0",
    "qanim.constraints.x_clamp_angle__mutmut_60": "at offset == width both branches give high",
    "qanim.constraints.x_clamp_angle__mutmut_69": "at angle == low, low + mod(0, 2π) is "
    "low exactly",
    # mutation-b's modules (interpolate, channels, joints, keyframes, ik, exercises)
    "qanim.interpolate.x__require_not_opposite__mutmut_4": "differs only when |a + b| is "
    "exactly 1e-9",
    "qanim.interpolate.x__bisect__mutmut_21": "the divisor is used only where the outer "
    "np.where already picks the fallback",
    "qanim.interpolate.x__dexp__mutmut_4": "at θ == 1e-2 exactly the series and the closed "
    "form agree to rounding",
    "qanim.interpolate.x__dexp__mutmut_15": "safe is used only in the closed-form branch, "
    "which np.where drops where θ is small",
    "qanim.interpolate.x__dexp__mutmut_41": "θ⁴/5040 → θ⁴/5041 changes c2 by < 1e-12·θ⁴ "
    "(< 1e-20 at θ < 1e-2): below float64 rounding",
    "qanim.interpolate.x__dlog__mutmut_4": "at θ == 1e-2 exactly the series and the closed "
    "form agree to rounding",
    "qanim.interpolate.x__dlog__mutmut_15": "safe is used only in the closed-form branch, "
    "which np.where drops where θ is small",
    "qanim.interpolate.x__dlog__mutmut_23": "the sign of the θ⁴/30240 term moves the result "
    "by < 1e-16 at θ < 1e-2 (tested against 80-bit closed forms)",
    "qanim.interpolate.x__dlog__mutmut_32": "θ⁴/30240 → θ⁴/30241 changes c3 by < 1e-17: "
    "below float64 rounding",
    "qanim.interpolate.x__bisect__mutmut_14": "the midpoint only feeds the vector part of "
    "log (axis and angle), which a positive scale leaves unchanged",
    "qanim.interpolate.x__bisect__mutmut_15": "the divisor matters only where the outer "
    "np.where already picks the fallback",
    "qanim.interpolate.x__dexp__mutmut_32": "the sign of the θ⁴/5040 term moves the result "
    "by < 1e-16 at θ < 1e-2 (tested against 80-bit closed forms)",
    "qanim.channels.xǁKeyTimesǁlocate__mutmut_21": "searchsorted(right) of a time clamped to "
    "≥ times[0] is ≥ 1, so the lower clip at 0 never binds",
    "qanim.channels.xǁKeyTimesǁ__init____mutmut_4": "as_float_array makes the integer default "
    "times float64 next",
    "qanim.channels.xǁKeyTimesǁ__init____mutmut_6": "as_float_array makes the integer default "
    "times float64 next",
    "qanim.joints.x__check_range__mutmut_9": "np.array of a tuple of floats is float64 "
    "without the dtype argument too; ints compare the same",
    "qanim.joints.xǁFixedǁrotation__mutmut_1": "the identity does not depend on the units of "
    "its zero angles",
    "qanim.joints.x__check_range__mutmut_3": "np.array of a tuple of floats is float64 "
    "without the dtype argument too; ints compare the same",
    "qanim.joints.x__check_range__mutmut_5": "np.array of a tuple of floats is float64 "
    "without the dtype argument too; ints compare the same",
    "qanim.joints.x__check_range__mutmut_7": "np.array of a tuple of floats is float64 "
    "without the dtype argument too; ints compare the same",
    "qanim.joints.x__check_range__mutmut_27": "differs only when |low| is exactly 2π + 1e-12",
    "qanim.joints.x__check_range__mutmut_32": "differs only when |high| is exactly 2π + 1e-12",
    "qanim.joints.xǁJointǁcone__mutmut_41": "ConeTwist.__post_init__ checks the bone's shape "
    "again, with the same message",
    # ik (lead): the Jacobian reads only whether an orientation target exists, not its value
    **{
        f"qanim.ik.x_chain_jacobian__mutmut_{n}": "the Jacobian never reads the target or the "
        "target rotation's value, only whether one is given"
        for n in (13, 14, 15, 16, 17, 21, 32)
    },
    "qanim.ik.fabrik.x__passes__mutmut_14": "axis=+1 and axis=-1 are the same axis of the (n, 3) "
    "positions",
    # others (mutants branch)
    "qanim.channels.x__keys__mutmut_12": "flags.writeable = None sets it false, like False",
    "qanim.channels.xǁHermiteSplineǁ__init____mutmut_25": "flags.writeable = None sets it "
    "false, like False",
    "qanim.channels.xǁKeyTimesǁ__init____mutmut_34": "flags.writeable = None sets it false, "
    "like False",
    "qanim.quaternion.xǁQuaternionǁ__pow____mutmut_8": "since q ** t's fix (65b1a44) "
    "kernels.power refuses every overflow itself, naming q ** t, before the arithmetic "
    "(20 000 random q, t: 5317 overflows, none reached finite_result): this name is never shown",
    "qanim.quaternion.xǁQuaternionǁ__pow____mutmut_9": "since q ** t's fix (65b1a44) "
    "kernels.power refuses every overflow itself, naming q ** t, before the arithmetic "
    "(20 000 random q, t: 5317 overflows, none reached finite_result): this name is never shown",
    "qanim.quaternion.xǁQuaternionǁ__pow____mutmut_10": "since q ** t's fix (65b1a44) "
    "kernels.power refuses every overflow itself, naming q ** t, before the arithmetic "
    "(20 000 random q, t: 5317 overflows, none reached finite_result): this name is never shown",
    # keyframes (mutants branch)
    "qanim.keyframes.x__one_sided__mutmut_6": "numpy reads any negative size in reshape as "
    "'infer'",
    "qanim.keyframes.x_tcb_tangents__mutmut_35": "numpy reads any negative size in reshape as "
    "'infer'",
    "qanim.keyframes.xǁValueTrackǁhandles__mutmut_8": "numpy reads any negative size in "
    "reshape as 'infer'",
    "qanim.keyframes.xǁBlendǁ_sample__mutmut_6": "the weight is a number (np.full of a float) "
    "or a ValueTrack's float64 values: already float",
    "qanim.keyframes.xǁBlendǁ_sample__mutmut_8": "the weight is a number (np.full of a float) "
    "or a ValueTrack's float64 values: already float",
    "qanim.keyframes.xǁTrackǁmove_key__mutmut_15": "the key times are distinct (a duplicate is "
    "refused with the same message either way): every sort gives the same order",
    "qanim.keyframes.xǁTrackǁmove_key__mutmut_17": "the key times are distinct (a duplicate is "
    "refused with the same message either way): every sort gives the same order",
    "qanim.keyframes.xǁTrackǁmove_key__mutmut_19": "numpy reads sort kinds case-insensitively",
    "qanim.keyframes.xǁValueTrackǁ_new_row__mutmut_4": "np.insert broadcasts zeros_like(None), "
    "an object 0, to a zero row in the column's float dtype (and a replaced key keeps its row)",
    "qanim.keyframes.x__key_times__mutmut_26": "equal neighbouring times are refused just "
    "above (two keys at one time), so < 0 and <= 0 see the same differences",
    "qanim.keyframes.x__key_times__mutmut_29": "flags.writeable = None sets it false, like False",
    "qanim.keyframes.x__step_index__mutmut_3": "searchsorted gives at most len(times), so the "
    "index is at most len(times) − 1 and the upper clip never binds",
    "qanim.keyframes.x__step_index__mutmut_18": "searchsorted gives at most len(times), so the "
    "index is at most len(times) − 1 and the upper clip never binds",
    "qanim.keyframes.xǁRotationTrackǁ__init____mutmut_18": "flags.writeable = None sets it "
    "false, like False",
    "qanim.keyframes.xǁRotationTrackǁ__init____mutmut_19": "the keys leave the track only "
    "through Quaternion.wrap (keys, evaluate, the spline), which makes the array read-only",
    "qanim.keyframes.xǁRotationTrackǁ_segments__mutmut_1": "without segments the clip "
    "evaluates the track by itself: the same rotations (tested), one call more",
    # exercises/framework (mutants branch)
    "qanim.exercises.framework.x__natural__mutmut_16": "astype(None) is astype(float64)",
    "qanim.exercises.framework.x__numbers__mutmut_36": "astype(None) is astype(float64)",
    "qanim.exercises.framework.x__real_objects__mutmut_5": "astype(None) is astype(float64), "
    "also for an object array",
    "qanim.exercises.framework.x__natural__mutmut_9": "no NumPy dtype kind is 'X', so the "
    "membership test is the same",
    "qanim.exercises.framework.x__numbers__mutmut_32": "no NumPy dtype kind is 'X', so the "
    "membership test is the same",
}
# the chapter checkers (qanim/exercises/ch*.py), grouped by reason (mutants branch)
_CHAPTERS: dict[str, list[str]] = {
    "the checker hands every number list or array to its references and diagnoses as a float "
    "ndarray and a float as a Python float (framework._natural): already float64": [
        "ch01.x__elbow_for_reach__mutmut_7", "ch01.x__elbow_for_reach__mutmut_9",
        "ch01.x__held__mutmut_22", "ch01.x__held__mutmut_24",
        "ch04.x__half_vector__mutmut_3", "ch04.x__half_vector__mutmut_5",
        "ch04.x__same__mutmut_2", "ch04.x__same__mutmut_4",
        "ch04.x__square_root__mutmut_4", "ch04.x__square_root__mutmut_6",
        "ch05.x__exp_double__mutmut_5", "ch05.x__exp_double__mutmut_7",
        "ch05.x__exp_unnormalized__mutmut_3", "ch05.x__exp_unnormalized__mutmut_5",
        "ch05.x__log_arcsin__mutmut_3", "ch05.x__log_arcsin__mutmut_5",
        "ch05.x__log_unnormalized__mutmut_3", "ch05.x__log_unnormalized__mutmut_5",
        "ch06.x_check_nlerp_speed__mutmut_32", "ch06.x_check_nlerp_speed__mutmut_34",
    ],
    "import time: mutmut cannot switch it (it builds a case list when the module loads)": [
        "ch06.x__about__mutmut_1", "ch06.x__about__mutmut_2", "ch06.x__about__mutmut_3",
        "ch06.x__about__mutmut_4", "ch06.x__keys__mutmut_1", "ch06.x__keys__mutmut_2",
        "ch06.x__keys__mutmut_3", "ch07.x__swing_twist_q__mutmut_1",
        "ch07.x__swing_twist_q__mutmut_2", "ch07.x__swing_twist_q__mutmut_3",
        "ch07.x__swing_twist_q__mutmut_4", "ch07.x__swing_twist_q__mutmut_5",
    ],
    "a + π and a − π differ by 2π, which _wrap removes (up to 1e-15, far inside the 1e-9 a "
    "diagnosis is matched with)": [
        "ch07.x__other__mutmut_4", "ch07.x__other__mutmut_6",
        "ch07.x__proper_rule__mutmut_4", "ch07.x__proper_rule__mutmut_6",
    ],
    "a private diagnosis, called only on the checker's cases, whose unit directions have "
    "|â·b̂| ≤ 0.78: the clip never binds": [
        "ch05.x__turn_onto_full_angle__mutmut_7", "ch05.x__turn_onto_full_angle__mutmut_8",
        "ch05.x__turn_onto_full_angle__mutmut_13", "ch05.x__turn_onto_full_angle__mutmut_14",
        "ch05.x__turn_onto_unnormalized_axis__mutmut_8",
        "ch05.x__turn_onto_unnormalized_axis__mutmut_9",
        "ch05.x__turn_onto_unnormalized_axis__mutmut_14",
        "ch05.x__turn_onto_unnormalized_axis__mutmut_15",
    ],
    "a private diagnosis, called only on the checker's unit quaternions, whose w lies in "
    "[−1, 1]: the clip never binds": [
        "ch05.x__log_unnormalized__mutmut_10", "ch05.x__log_unnormalized__mutmut_11",
        "ch05.x__log_unnormalized__mutmut_17", "ch05.x__log_unnormalized__mutmut_18",
    ],
    "the checker's unit quaternions have |v| ≤ 0.87, so min(s, 1) and min(s, 2) are s": [
        "ch05.x__log_arcsin__mutmut_19",
    ],
    "at |v| = 0 (the identity) the zeros it returns are the right answer, which a failing "
    "result never is: neither zeros(4) nor zeros(5) is ever matched": [
        "ch05.x__log_arcsin__mutmut_22",
    ],
    "slerp reads shortest=None as false, like False": ["ch06.x__long_way__mutmut_4"],
}
EQUIVALENT.update(
    {f"qanim.exercises.{name}": reason for reason, names in _CHAPTERS.items() for name in names}
)
_STRING = re.compile(r"[rbfu]*(\"[^\"]*\"|'[^']*')|\bNone\b")


def _in_a_message(diff: str) -> bool:
    """Whether the mutant only changes a string (an error message or a name in it)."""
    removed = [line[1:] for line in diff.splitlines() if line.startswith("- ")]
    added = [line[1:] for line in diff.splitlines() if line.startswith("+ ")]
    strip = [_STRING.sub("", line).replace(" ", "") for line in removed + added]
    return bool(removed) and strip[: len(removed)] == strip[len(removed) :]


def _mutmut(directory: Path, *args: str) -> str:
    mutmut = Path(sys.executable).with_name("mutmut")
    done = subprocess.run(
        [str(mutmut), *args], cwd=directory, capture_output=True, text=True, check=False
    )
    return done.stdout


_DIFFS = """import json, sys
from mutmut.__main__ import find_mutant, get_diff_for_mutant
def diff(name):
    try:
        return get_diff_for_mutant(name, path=find_mutant(name).path)
    except Exception as error:  # a mutants/ file out of step with its .meta
        return f"(no diff: {type(error).__name__}: {error})"
print(json.dumps({n: diff(n) for n in sys.argv[1:]}))
"""


def _diffs(directory: Path, names: list[str]) -> dict[str, str]:
    """Each mutant's diff, from one interpreter per module (``mutmut show`` per name is slow)."""
    done = subprocess.run(
        [sys.executable, "-c", _DIFFS, *names], cwd=directory, capture_output=True, text=True,
        check=True,
    )
    diffs = json.loads(done.stdout.splitlines()[-1]) if names else {}
    return {n: f"# {n}: survived\n{diffs[n].strip()}" for n in names}


def _statuses(directory: Path) -> dict[str, str]:
    lines = _mutmut(directory, "results", "--all", "true").splitlines()
    pairs = (line.strip().rsplit(": ", 1) for line in lines if ": " in line)
    # "segfault" is mutmut's word for a child stopped by SIGKILL: here only forked children
    # that deadlocked on a lock taken before the fork (no CPU used), stopped by hand
    return {name: "not checked" if status == "segfault" else status for name, status in pairs}


def _seconds(directory: Path) -> int | str:
    timing = directory / "seconds"  # one line per run: a resumed module adds its runs
    runs = timing.read_text().splitlines() if timing.exists() else []
    return sum(int(run.split()[0]) for run in runs) if runs else "running"


def _wilson(killed: int, tested: int, z: float = 1.96) -> tuple[float, float]:
    """95 % Wilson interval of a killed fraction ``killed / tested``."""
    p = killed / tested
    centre = (p + z * z / (2 * tested)) / (1 + z * z / tested)
    half = z * (p * (1 - p) / tested + z * z / (4 * tested * tested)) ** 0.5 / (1 + z * z / tested)
    return max(centre - half, 0.0), min(centre + half, 1.0)


def _estimate(statuses: dict[str, str], sample: set[str]) -> str:
    """Killed share of ALL non-equivalent mutants: exact where known, sampled where not.

    Two strata: the mutants whose verdict did not come from the random sample (exact), and the
    mutants that were unchecked when the sample was drawn (``sample`` ∪ still unchecked), whose
    killed share is the sample's, with its 95 % Wilson interval carried through.
    """
    alive = {"killed": 1, "timeout": 1, "survived": 0, "no tests": 0}
    value = {n: alive.get(s) for n, s in statuses.items() if n not in EQUIVALENT}
    unknown = sum(s == "not checked" for s in statuses.values())
    done = [n for n in sample if statuses.get(n, "not checked") != "not checked"]
    drawn = [value[n] for n in done if n in value]
    known = [v for n, v in value.items() if v is not None and n not in sample]
    if not unknown:
        return f"{100 * sum(known + drawn) / len(known + drawn):.0f} % (exact)"
    if not drawn:
        return "–"
    rest = len(drawn) / len(done) * (len(done) + unknown)  # non-equivalent, unchecked at draw

    def score(p: float) -> float:
        return 100 * (sum(known) + p * rest) / (len(known) + rest)

    low, high = _wilson(sum(drawn), len(drawn))
    return f"{score(sum(drawn) / len(drawn)):.0f} % ({score(low):.0f}–{score(high):.0f})"


def _row(directory: Path, details: list[str]) -> str:
    module = directory.name.replace("_framework", "/framework")
    statuses = _statuses(directory)
    sample_file = directory / "sample"  # names drawn by MUTATION_SAMPLE runs
    sample = set(sample_file.read_text().split()) if sample_file.exists() else set()
    counts = Counter(statuses.values())
    survivors = sorted(n for n, s in statuses.items() if s == "survived")
    diffs = _diffs(directory, survivors)
    equivalent = [n for n in survivors if n in EQUIVALENT]
    messages = sum(_in_a_message(diffs[n]) for n in survivors if n not in EQUIVALENT)
    tested = len(statuses) - counts["not checked"] - len(equivalent)  # "no tests" count as alive
    killed = counts["killed"] + counts["timeout"]
    score = f"{100 * killed / tested:.0f} %" if tested else "–"
    strict = f"{100 * killed / (tested - messages):.0f} %" if tested > messages else "–"
    for name in survivors:
        reason = f"equivalent: {EQUIVALENT[name]}\n\n" if name in EQUIVALENT else ""
        details.append(f"### `{name}`\n\n{reason}```diff\n{diffs[name]}\n```\n")
    return (
        f"| {module} | {len(statuses)} | {counts['killed']} | {counts['survived']} "
        f"| {len(equivalent)} | {counts['timeout']} | {counts['no tests']} "
        f"| {counts['not checked']} | {score} | {_estimate(statuses, sample)} | {messages} "
        f"| {strict} | {_seconds(directory)} |"
    )


def main(work: Path) -> None:
    details: list[str] = []
    rows = [_row(d, details) for d in sorted(work.iterdir()) if (d / "mutants").is_dir()]
    print("# Mutation testing of qanim (mutmut 3, `benchmarks/mutation.sh`)\n")
    print("Score = (killed + timeout) / (mutants − not checked − equivalent): a mutant that no")
    print("selected test reaches (*no tests*) counts as alive. *Estimated score*: the same share")
    print("over every mutant, with the not-checked ones estimated from the random sample that")
    print("`MUTATION_SAMPLE` ran (95 % Wilson interval; *exact* once all are checked).")
    print("*Survivors in strings* only change a string literal (an error message, or the name it")
    print("quotes); the last score leaves them out. Seconds: wall time under `nice -n 19`.\n")
    print("| module | mutants | killed | survived | equivalent | timeout | no tests | not checked "
          "| score | estimated score | survivors in strings | score without them | seconds |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    print("\n".join(rows))
    print("\n## Survivors\n")
    print("\n".join(details))


if __name__ == "__main__":
    main(Path(sys.argv[1]))
