"""The explorer presets of chapters 04, 05 and 08 (:mod:`qanim.figures.ch04`, ``ch05``,
``ch08``) draw what their update functions give them
(``_background``, read once: the blitting test is about the cached background)."""

from __future__ import annotations

import io

import numpy as np
import pytest

from qanim import Quaternion
from qanim.figures.ch04 import TurnedPlane, axis_angle_controls, axis_from
from qanim.figures.ch05 import (
    AXES,
    DoubleCoverFigure,
    HalfAngleFigure,
    component_controls,
    double_cover_controls,
    order_controls,
)
from qanim.figures.ch08 import ArmView, ClipPlayer, arm_controls


def test_axis_from_is_a_unit_vector_with_the_given_angles():
    assert np.allclose(axis_from(0, 0), [1, 0, 0]) and np.allclose(axis_from(90, 0), [0, 1, 0])
    assert np.allclose(axis_from(123, 90), [0, 0, 1])
    axis = axis_from(30, 40)
    assert np.isclose(np.linalg.norm(axis), 1) and np.isclose(np.degrees(np.arcsin(axis[2])), 40)


def test_controls_have_the_names_the_update_functions_take():
    assert list(axis_angle_controls(1, 2, 3)) == ["azimuth", "elevation", "angle"]
    assert axis_angle_controls(1, 2, 3)["angle"].max == 360
    assert set(order_controls()) == {"angle1", "axis1", "angle2", "axis2"}
    assert all(order_controls()[f"axis{k}"].value in AXES for k in (1, 2))
    assert [c.value for c in component_controls((1, 0.5, 0, 0.5)).values()] == [1, 0.5, 0, 0.5]
    controls, player = double_cover_controls()
    assert controls["theta"].max == 720 and "qanim-play" in player.children[0]._dom_classes
    assert list(arm_controls()) == ["swing", "lift", "twist", "elbow", "wrist"]


def test_turned_plane_renders_a_frame_that_follows_q():
    view = TurnedPlane(size=(200, 150))
    view.show(Quaternion.identity(), [0, 0, 1], 0.0)
    before = view.scene.image()
    view.show(Quaternion.from_axis_angle([0, 0, 1], 2.0), [0, 0, 1], 2.0)
    after = view.scene.image()
    assert before.shape == (150, 200, 3) and before.mean() > 40
    assert np.abs(after.astype(int) - before).sum() > 0
    plain = TurnedPlane(size=(200, 150), arc=False)
    assert plain.arc is None
    plain.show(Quaternion.from_axis_angle([1, 0, 0], 1.0))  # no arc to draw: no error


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


def assert_blitting_draws_the_whole_figure(view) -> None:
    """The animated artists drawn on the cached background look like a full draw (with the
    same layout), and the figure itself (``savefig``, the lecture figures) still draws them."""
    view.draw()
    blitted = view.draw().copy()
    assert view._background is not None, "the second draw blits"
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


def test_arm_view_places_the_sensor_apart_from_the_joints():
    view = ArmView([-1, 0, 1], extent=1.0)
    view.show([[0, 0, 0], [0.3, 0, 0], [0.5, 0, 0]], [0.55, 0.02, 0], [0.5, 0, 0])
    assert np.allclose(view.sensor_point.points, [[0.55, 0.02, 0]])
    assert np.allclose(view.tie.points, [[0.5, 0, 0], [0.55, 0.02, 0]])
    assert view.scene.image().mean() > 40


def test_clip_player_shows_the_chosen_frame():
    frames = np.random.default_rng(0).normal(size=(5, 3, 3))
    player = ClipPlayer(frames, [-1, 0, 1], traced=2)
    player.show(0)
    first = player.scene.image()
    player.show(3)
    assert np.abs(player.scene.image().astype(int) - first).sum() > 0
    assert player.slider.max == 4 and player.player.max == 4
    with pytest.raises(ValueError, match="frame from 0 to 4"):
        player.show(5)
