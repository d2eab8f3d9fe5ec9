"""Figures, 3D views and widget explorers for the chapters (the plumbing, not the teaching).

* :mod:`qanim.viz.explorer` — the generic explorer: controls → an update function → views.
* :mod:`qanim.viz.body_plot` — a matplotlib 3D view of an oriented body (paper plane + axes).
"""

from qanim.viz.body_plot import BodyPlot
from qanim.viz.explorer import Explorer, FigureView, TextView, angle_slider

__all__ = ["BodyPlot", "Explorer", "FigureView", "TextView", "angle_slider"]
