"""Self-checking exercises, one module per chapter; the framework is in ``framework``.

Every checker takes the student's function and returns a :class:`Verdict` that the notebook
displays: correct, not yet solved, or what went wrong on which input, with a hint.
"""

from qanim.exercises.ch04 import check_axis_angle, check_inverse, check_product
from qanim.exercises.framework import Verdict, check

__all__ = ["Verdict", "check", "check_axis_angle", "check_inverse", "check_product"]
