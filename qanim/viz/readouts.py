"""Readouts of the numbers behind a view: quaternion components, matrices, as HTML.

A readout changes on every frame of a drag, so it is plain HTML with Unicode symbols, not
LaTeX: MathJax re-typesets an ``HTMLMath`` widget on every change (8–35 ms in the browser
per frame, ``benchmarks/bench_browser.py``). Digits are tabular (equal widths), so a readout
keeps its size while the numbers change and the page around it is not laid out again.
"""

from __future__ import annotations

import numpy as np

from qanim.quaternion import Quaternion

__all__ = ["degrees_text", "matrix_html", "number_text", "quaternion_html"]

_TABULAR = "font-variant-numeric: tabular-nums"


def number_text(value: float, digits: int, signed: bool = False) -> str:
    """``value`` rounded to ``digits``, with a real minus sign and no ``-0.000`` (and a ``+``
    before a positive value if ``signed``)."""
    spec = f"{'+' if signed else ''}.{digits}f"
    return f"{round(float(value), digits) + 0.0:{spec}}".replace("-", "−")


def degrees_text(value: float, digits: int = 0) -> str:
    """An angle given in degrees, as the text writes it: ``−20°``."""
    return number_text(value, digits) + "°"


def quaternion_html(q: Quaternion, digits: int = 3, name: str = "<b>q</b>") -> str:
    """``q = (w, x, y, z)`` for one quaternion, rounded to ``digits``."""
    parts = ", ".join(number_text(c, digits) for c in q.array)
    return f'<span style="{_TABULAR}">{name} = ({parts})</span>'


def matrix_html(matrix: np.ndarray, digits: int = 3, name: str = "<i>R</i>") -> str:
    """A matrix as an HTML table between brackets, rounded to ``digits`` (no ``−0.000``)."""
    rows = "".join(
        "<tr>" + "".join(f'<td style="padding: 0 0.4em">{number_text(v, digits)}</td>' for v in row)
        + "</tr>"
        for row in np.asarray(matrix)
    )
    table = (
        f'<table style="display: inline-table; vertical-align: middle; text-align: right; '
        f'border-left: 1px solid; border-right: 1px solid; {_TABULAR}">{rows}</table>'
    )
    return f"{name} = {table}"
