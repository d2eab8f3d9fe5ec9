"""The explorer: controls drive the update function; redraws go through the main loop."""

from __future__ import annotations

import asyncio
import base64
import io
import threading

import ipywidgets as widgets
import numpy as np
from matplotlib.figure import Figure

from qanim import Quaternion
from qanim.viz import BodyPlot, Explorer, FigureView, TextView, angle_slider
from qanim.viz.theme import AXIS_COLORS
from tests.frontend import all_widgets, shown_text


def drag_from_a_subshell(slider: widgets.Widget, values) -> None:
    """Set ``slider`` to each value from another thread, as JupyterLab's subshell does."""

    def drag():
        for value in values:
            slider.value = value

    worker = threading.Thread(target=drag, name="subshell")
    worker.start()
    worker.join()


def make_explorer(calls: list) -> Explorer:
    fig = Figure(figsize=(2, 2))
    ax = fig.add_subplot()
    (line,) = ax.plot([0, 1], [0, 0])

    def update(slope, label):
        calls.append((slope, label, threading.current_thread().name))
        line.set_ydata([0, slope])
        return {"readout": f"{label}: {slope:.1f}"}

    controls = {"slope": widgets.FloatSlider(0.5, min=-1, max=1), "label": widgets.Text("s")}
    return Explorer(controls, update, {"figure": FigureView(fig), "readout": TextView()})


def test_builds_draws_and_updates():
    calls: list = []
    explorer = make_explorer(calls)
    assert calls == [(0.5, "s", threading.current_thread().name)]
    first = bytes(explorer.views["figure"].widget.value)
    assert first.startswith(b"\xff\xd8")  # a JPEG (the static HTML has a PNG)
    explorer.controls["slope"].value = -0.5  # no event loop is running here: redraw at once
    assert calls[-1][:2] == (-0.5, "s")
    assert explorer.views["readout"].widget.value == "s: -0.5"
    assert bytes(explorer.views["figure"].widget.value) != first


def test_static_fallback_in_the_mimebundle():
    explorer = make_explorer([])
    bundle = explorer._repr_mimebundle_()
    assert "application/vnd.jupyter.widget-view+json" in bundle
    assert bundle["text/html"].count("data:image/png;base64,") == 1
    assert "slope = 0.5" in bundle["text/html"] and "s: 0.5" in bundle["text/html"]
    assert bundle["text/plain"].startswith("Explorer(slope, label)")


def test_changes_from_another_thread_redraw_on_the_main_loop_once():
    """Events from a subshell thread are handed to the loop; a burst gives one redraw."""
    calls: list = []

    async def scenario():
        explorer = make_explorer(calls)  # built on the loop's thread, as in a kernel
        main = threading.current_thread().name

        drag_from_a_subshell(explorer.controls["slope"], [float(v) for v in np.linspace(-1, 1, 20)])
        await asyncio.sleep(0.05)
        return main

    main = asyncio.run(scenario())
    redraws = calls[1:]
    assert redraws, "a change must cause a redraw"
    assert all(thread == main for *_, thread in redraws), "every redraw runs on the main thread"
    assert len(redraws) < 20, "a burst of events collapses into fewer redraws"
    assert redraws[-1][0] == 1.0, "the last redraw shows the latest value"


def test_angle_slider_and_body_plot():
    slider = angle_slider("θ °", 30, -90, 90)
    assert (slider.min, slider.max, slider.value) == (-90, 90, 30)
    plot = BodyPlot()
    plot.set_rotation(Quaternion.from_axis_angle([0, 0, 1], np.pi / 2), axis=[0, 0, 1])
    (x_axis,) = [line for line in plot.ax.get_lines() if line.get_color() == AXIS_COLORS[0]]
    x_axis = np.array(x_axis.get_data_3d())[:, 1]  # the red line: body x
    np.testing.assert_allclose(x_axis, [0, 1.25, 0], atol=1e-12)  # body x now along world y
    assert plot._repr_png_().startswith(b"\x89PNG")


def test_a_failing_update_is_shown_in_the_explorer_not_lost():
    def update(value):
        if value > 5:
            raise ValueError("too far")
        return {}

    slider = widgets.IntSlider(0, max=10)
    explorer = Explorer({"value": slider}, update, {"text": TextView()})
    slider.value = 7
    assert "ValueError: too far" in shown_text(explorer.widget)
    slider.value = 2
    assert "too far" not in shown_text(explorer.widget)


class RecordingView:
    """A view that records every refresh."""

    def __init__(self) -> None:
        self.widget = widgets.HTML()
        self.refreshes: list[object] = []

    def refresh(self, content=None) -> None:
        self.refreshes.append(content)

    def static_html(self) -> str:
        return ""


def test_views_satisfy_the_view_protocol():
    from qanim.viz.explorer import View

    assert isinstance(TextView(), View) and isinstance(RecordingView(), View)
    assert isinstance(FigureView(Figure()), View)
    assert not isinstance(object(), View)


def test_a_drag_redraws_the_latest_values_and_nothing_after_it():
    """A burst of slider events collapses into redraws of the latest value; once the slider
    rests nothing more is drawn (no second, full-quality pass)."""
    from qanim.viz.explorer import SETTLE_SECONDS

    view = RecordingView()
    slider = widgets.IntSlider(0, max=100)

    async def scenario():
        explorer = Explorer({"v": slider}, lambda v: {"view": v}, {"view": view})
        assert view.refreshes == [0]
        drag_from_a_subshell(slider, range(1, 21))
        await asyncio.sleep(0.02)
        during = list(view.refreshes[1:])
        await asyncio.sleep(SETTLE_SECONDS + 0.1)
        return explorer, during

    _explorer, during = asyncio.run(scenario())
    assert during and during[-1] == 20, "the last redraw has the last value"
    assert during == sorted(during) and len(during) <= 20, "in order, bursts collapsed"
    assert view.refreshes[1:] == during, "nothing is redrawn once the slider rests"


def test_a_settled_readout_is_computed_only_once_the_drag_rests():
    from qanim.viz.explorer import SETTLE_SECONDS, SettledText

    searched: list[int] = []
    slider = widgets.IntSlider(0, max=100)
    text = TextView()

    def update(v):
        def search():
            searched.append(v)
            return f"v = {v}"

        return {"text": SettledText(f"v = {v}, nearest …", search)}

    async def scenario():
        explorer = Explorer({"v": slider}, update, {"text": text})
        shown = []
        text.widget.observe(lambda change: shown.append(change["new"]), names="value")
        drag_from_a_subshell(slider, range(1, 21))
        await asyncio.sleep(0.02)
        during = list(shown)
        await asyncio.sleep(SETTLE_SECONDS + 0.1)
        return explorer, during, shown

    explorer, during, shown = asyncio.run(scenario())
    assert searched == [0, 20], "built in full (the static view), then only the last value"
    assert during and all(t.endswith("nearest …") for t in during), "moving: the cheap text"
    assert shown[-1] == "v = 20" and text.widget.value == "v = 20"
    assert "v = 20" in explorer.static_html()
    assert str(SettledText("a", lambda: "b")) == "b"


def test_without_a_running_loop_every_redraw_is_immediate():
    view = RecordingView()
    slider = widgets.IntSlider(0, max=10)
    Explorer({"v": slider}, lambda v: {"view": v}, {"view": view})
    slider.value = 3
    assert view.refreshes == [0, 3]


def test_scene_view_static_html_is_a_jpeg_of_the_scene():
    """Without a live frontend a scene view's static HTML is the rendered scene (JPEG at
    quality 90, 4:4:4), and refreshing it renders nothing."""
    from PIL import Image, JpegImagePlugin

    from qanim.viz.explorer import View
    from qanim.viz.scene import Scene, SceneView

    scene = Scene((300, 200), title="t")
    gimbal, plane = scene.add_gimbal("XYZ"), scene.add_airplane(0.8)
    plane.set_pose(gimbal.set_angles((0.5, 0.7, -0.3)))
    view = SceneView(scene)
    assert isinstance(view, View)
    rendered = []
    image = scene.image
    scene.image = lambda: rendered.append(1) or image()
    view.refresh()
    assert rendered == [], "a refresh without a live view renders nothing"
    html = view.static_html()
    assert rendered == [1]
    data = base64.b64decode(html.split("base64,")[1].split('"')[0])
    picture = Image.open(io.BytesIO(data))
    assert picture.format == "JPEG" and len(data) < 60_000
    assert JpegImagePlugin.get_sampling(picture) == 0, "no chroma subsampling (4:4:4)"
    decoded = np.asarray(picture.convert("RGB")).astype(int)
    assert np.abs(decoded - image().astype(int)).mean() < 2.5, "JPEG 90 is close to the render"
    scene.close()


def test_the_layout_wraps_and_sets_no_pixel_width():
    """The layout rule (``arrange``): views and the panel in a flex row that wraps, views with
    one basis and a minimum so that side-by-side views share one size, no widget of the
    explorer given a fixed width (only caps: a view never grows past its own size)."""
    from qanim.viz.explorer import PANEL_BASIS, VIEW_BASIS

    figures = [Figure(figsize=(4, 3)), Figure(figsize=(4, 3))]
    for figure in figures:
        figure.add_subplot()
    views = {"a": FigureView(figures[0]), "b": FigureView(figures[1]), "text": TextView()}
    explorer = Explorer({"x": angle_slider("a long label for an angle °")}, lambda x: None, views)
    tree = list(all_widgets(explorer.widget))
    assert all(w.layout.width in (None, "", "auto", "100%") for w in tree if hasattr(w, "layout"))
    body = explorer.widget.children[-1]
    shown, panel = body.children
    assert body.layout.flex_flow == shown.layout.flex_flow == "row wrap"
    assert panel is explorer.panel and panel.layout.flex == f"1 1 {PANEL_BASIS}px"
    for view in ("a", "b"):
        layout = views[view].widget.layout
        assert layout.flex == "1 1 0px" and layout.min_width == f"min({VIEW_BASIS}px, 100%)"
        assert layout.max_width == "min(100%, 400px)"  # 4 in at 100 dpi: never larger
    assert views["text"].widget in panel.children
