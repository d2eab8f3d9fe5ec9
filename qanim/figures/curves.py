"""Labelled curves on one axes: the line plot several lecture figures share."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from numpy.typing import ArrayLike


def plot_curves(
    ax: Any, x: ArrayLike, curves: Mapping[str, ArrayLike], xlabel: str, ylabel: str,
    **legend: Any,
) -> None:  # fmt: skip
    """Each ``label: values`` of ``curves`` against ``x`` on ``ax``, the axis labels, and a
    legend (``legend`` are its keyword arguments, e.g. ``fontsize=8``)."""
    for label, values in curves.items():
        ax.plot(x, values, label=label)
    ax.set(xlabel=xlabel, ylabel=ylabel)
    ax.legend(**legend)
