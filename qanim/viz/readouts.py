"""LaTeX readouts of the numbers behind a view: quaternion components, matrices."""

from __future__ import annotations

import numpy as np

from qanim.quaternion import Quaternion


def _number(value: float, digits: int) -> str:
    return f"{round(float(value), digits) + 0.0:.{digits}f}"


def quaternion_latex(q: Quaternion, digits: int = 3, name: str = r"\mathbf q") -> str:
    """``$\\mathbf q = (w, x, y, z)$`` for one quaternion, rounded to ``digits``."""
    parts = ",\\ ".join(_number(c, digits) for c in q.array)
    return f"${name} = ({parts})$"


def matrix_latex(matrix: np.ndarray, digits: int = 3, name: str = "R") -> str:
    """A matrix as a LaTeX ``pmatrix``, rounded to ``digits`` (no ``-0.000``)."""
    rows = r" \\ ".join(" & ".join(_number(v, digits) for v in row) for row in np.asarray(matrix))
    return f"${name} = \\begin{{pmatrix}} {rows} \\end{{pmatrix}}$"
