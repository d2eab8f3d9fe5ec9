"""The live 3D view's messages: the scene once, then only what changed (qanim.viz.live_scene).

A *mirror* here plays the page: it applies every message the kernel sends, as
``live_scene.src.js`` does, so the tests can check that what the page holds after each
update is the scene as it is in the kernel: the actors as the widget tracks them
(``LiveScene._actors``, an internal: the numbers they have on the page are the widget's own).
"""

from __future__ import annotations

import numpy as np
import pytest
import pyvista as pv

from qanim import Quaternion
from qanim.viz.flow import WINDOW
from qanim.viz.live_scene import BUNDLE, LiveScene, page
from qanim.viz.scene import Scene, SceneView
from tests.frontend import from_page


class Mirror:
    """What a page holds: per actor its kind, matrix, colour, opacity, visibility, points."""

    def __init__(self, widget: LiveScene) -> None:
        self.messages: list[tuple[dict, list[bytes]]] = []
        self.actors: dict[int, dict] = {}
        widget.send = self.receive  # the messages go here instead of to a frontend

    def receive(self, content: dict, buffers: list[bytes] | None = None) -> None:
        buffers = buffers or []
        self.messages.append((content, buffers))
        if content["kind"] == "scene":
            self.actors = {}
            for spec in content["scene"]["actors"]:
                points = np.frombuffer(buffers[spec["points"]], np.float32).reshape(-1, 3)
                matrix = np.asarray(spec["matrix"], np.float32)
                self.actors[spec["id"]] = {
                    "kind": spec["kind"], "matrix": matrix, "points": points,
                    **{k: spec[k] for k in ("color", "opacity", "visible")},
                }
            return
        matrices = np.frombuffer(buffers[0], np.float32).reshape(-1, 16)
        for ids, matrix in zip(content["matrices"], matrices):
            for k in ids:
                self.actors[k]["matrix"] = matrix
        for k, change in content["changes"]:
            self.actors[k].update(change)
        for k, index in content["points"]:
            self.actors[k]["points"] = np.frombuffer(buffers[index], np.float32).reshape(-1, 3)


def hello(widget: LiveScene) -> None:
    """A view of the widget asks for the scene (as the page does when it is shown)."""
    from_page(widget, {"kind": "hello"})


def truth(widget: LiveScene) -> dict[int, dict]:
    """The scene as the kernel has it, in the mirror's terms."""
    return {
        a.number: {
            "matrix": a.matrix(), "points": a.points().astype(np.float32), **a.state()
        }
        for a in widget._actors
    }


def assert_mirrored(mirror: Mirror, widget: LiveScene) -> None:
    held, actual = mirror.actors, truth(widget)
    assert held.keys() == actual.keys()
    for k, want in actual.items():
        np.testing.assert_array_equal(held[k]["matrix"], want["matrix"])
        if held[k]["kind"] != "triangles":  # a mesh's points are its triangulation's
            np.testing.assert_array_equal(held[k]["points"], want["points"])
        assert {n: held[k][n] for n in ("color", "opacity", "visible")} == {
            n: want[n] for n in ("color", "opacity", "visible")
        }


@pytest.fixture
def gimbal_scene():
    scene = Scene((300, 200), title="gimbal")
    gimbal, plane = scene.add_gimbal("XYZ"), scene.add_airplane(0.8)
    yield scene, gimbal, plane
    scene.close()


def test_nothing_is_sent_before_a_view_asks_and_the_scene_once_when_it_does(gimbal_scene):
    scene, gimbal, plane = gimbal_scene
    widget = LiveScene(scene)
    mirror = Mirror(widget)
    plane.set_pose(gimbal.set_angles((0.1, 0.2, 0.3)))
    assert widget.refresh() == 0 and mirror.messages == [], "no live view: nothing sent"
    hello(widget)
    (content, buffers), = mirror.messages
    assert content["kind"] == "scene" and content["number"] == widget.number == 1
    description = content["scene"]
    assert len(description["actors"]) == 13  # 3 axes, 3 rings + 3 knobs, 4 plane parts
    assert {a["kind"] for a in description["actors"]} == {"lines", "triangles"}
    for spec in description["actors"]:
        index = np.frombuffer(buffers[spec["index"]], np.uint32)
        points = len(buffers[spec["points"]]) // 12
        assert len(index) % (3 if spec["kind"] == "triangles" else 2) == 0
        assert index.max() < points  # every index names a point sent
    assert description["title"]["text"] == "gimbal"
    assert [label["text"] for label in description["labels"]] == list("XYZ")
    assert description["background"] == ["#ffffff", "#dde3ea"]  # top, bottom
    assert_mirrored(mirror, widget)


def test_every_update_carries_only_what_changed_and_the_page_follows(gimbal_scene):
    """Over random poses and orders: after each update the mirror holds the kernel's scene;
    no geometry is sent again; an update that moves only transforms is ≤ 2 KB (≤ 400 B of
    JSON and one float32 matrix per distinct new matrix)."""
    scene, gimbal, plane = gimbal_scene
    widget = LiveScene(scene)
    mirror = Mirror(widget)
    hello(widget)
    rng = np.random.default_rng(7)
    orders = ["XYZ", "ZYX", "XYX", "YZX"]
    for step in range(40):
        order = orders[step // 10]
        before = {k: a["color"] for k, a in truth(widget).items()}
        plane.set_pose(gimbal.set_angles(rng.uniform(-np.pi, np.pi, 3), order))
        after = {k: a["color"] for k, a in truth(widget).items()}
        size = widget.refresh()
        content, buffers = mirror.messages[-1]
        assert content["kind"] == "update" and content["number"] == widget.number
        assert content["points"] == [], "no mesh's points moved"
        assert len(buffers[0]) == 64 * len(content["matrices"])
        moved = sorted(k for ids in content["matrices"] for k in ids)
        assert moved == list(range(4, 14)), "the rings, knobs and plane moved; the axes not"
        distinct = {truth(widget)[k]["matrix"].tobytes() for k in moved}
        assert len(content["matrices"]) == len(distinct) <= 4, "each distinct matrix once"
        recoloured = {k for k, change in content["changes"] if "color" in change}
        assert recoloured == {k for k in after if after[k] != before[k]}
        assert bool(recoloured) == (step in (10, 20, 30)), "recoloured when the order changes"
        assert size <= 2048
        assert_mirrored(mirror, widget)
    assert widget.refresh() < 200 and mirror.messages[-1][0]["matrices"] == []  # unchanged


def test_updates_are_numbered_and_the_page_acknowledges_what_it_drew(gimbal_scene):
    """qanim.viz.flow on the live view: every message is numbered, one up from the last, and
    asks for an acknowledgement while the stream asks (the player plays); a page's
    acknowledgement is heard (the player waits while the stream is full), and an update is
    never held back (a drag's pace is its slider's)."""
    scene, gimbal, plane = gimbal_scene
    widget = LiveScene(scene)
    mirror = Mirror(widget)
    hello(widget)
    from_page(widget, {"drawn": 1})
    widget.stream.asking = True
    rng = np.random.default_rng(11)
    for step in range(2 * WINDOW):
        plane.set_pose(gimbal.set_angles(rng.uniform(-np.pi, np.pi, 3)))
        assert widget.refresh() > 0, "an update is sent however far behind the page is"
        assert widget.stream.full() == (step + 1 >= WINDOW)
        assert_mirrored(mirror, widget)
    from_page(widget, {"drawn": widget.number})
    assert widget.stream.drawn == widget.number and not widget.stream.full()
    numbers = [content["number"] for content, _ in mirror.messages]
    assert numbers == list(range(1, 2 * WINDOW + 2))
    asked = [content["acknowledge"] for content, _ in mirror.messages]
    assert asked == [False] + [True] * 2 * WINDOW


def test_moved_points_visibility_and_opacity_are_sent(gimbal_scene):
    scene, _, plane = gimbal_scene
    arc, trace = scene.add_rotation_arc(), scene.add_trace(50)
    bones = scene.add_bones([-1, 0, 1])
    cone = scene.add_cone([1, 0, 0], 0.5)
    widget = LiveScene(scene)
    mirror = Mirror(widget)
    hello(widget)
    rng = np.random.default_rng(3)
    for _ in range(10):
        arc.set_rotation(rng.normal(size=3), rng.uniform(-3, 3))
        trace.set_points(rng.normal(size=(int(rng.integers(1, 50)), 3)))
        bones.set_positions(rng.normal(size=(3, 3)))
        widget.refresh()
        content, buffers = mirror.messages[-1]
        assert len(content["points"]) == 5  # arc axis and arc, trace, bones and joints
        assert sum(len(b) for b in buffers) <= 2048 + 50 * 12, "points: float32"
        assert_mirrored(mirror, widget)
    plane.set_visible(False)
    cone.prop.opacity = 0.5
    widget.refresh()
    content, _ = mirror.messages[-1]
    assert sorted(content["changes"]) == sorted(
        [[k, {"visible": False}] for k in range(10, 14)] + [[mirror_id(widget, cone),
                                                             {"opacity": 0.5}]]
    )
    assert content["points"] == [] and content["matrices"] == []
    assert_mirrored(mirror, widget)


def mirror_id(widget: LiveScene, actor) -> int:
    return next(a.number for a in widget._actors if a.actor is actor)


def test_an_actor_added_after_the_scene_was_sent_resends_the_scene(gimbal_scene):
    scene, _, _ = gimbal_scene
    widget = LiveScene(scene)
    mirror = Mirror(widget)
    hello(widget)
    marker = scene.plotter.add_mesh(pv.Sphere(radius=0.1), color="#2a9d8f")
    marker.position = (1.0, 0.5, 0.0)
    widget.refresh()
    content, _ = mirror.messages[-1]
    assert content["kind"] == "scene" and len(content["scene"]["actors"]) == 14
    assert_mirrored(mirror, widget)
    marker.position = (0.0, 0.5, 0.0)  # a position (not a user matrix) moves it too
    widget.refresh()
    assert mirror.messages[-1][0]["matrices"] == [[mirror_id(widget, marker)]]
    assert_mirrored(mirror, widget)


def test_a_second_view_gets_the_current_scene():
    scene = Scene((200, 150))
    body = scene.add_airplane()
    widget = LiveScene(scene)
    mirror = Mirror(widget)
    hello(widget)
    body.set_pose(Quaternion.from_axis_angle([0, 0, 1], 1.0))
    widget.refresh()
    late = Mirror(widget)  # e.g. the page was reloaded: a new view says hello
    hello(widget)
    assert late.messages[0][0]["kind"] == "scene"
    assert_mirrored(late, widget)
    assert mirror.actors.keys() == late.actors.keys()
    scene.close()


def test_the_renderer_reaches_the_page_once():
    """Every view's own module is a small stub; the bundle is the state of one shared
    widget, whatever the number of views."""
    scenes = [Scene((100, 80)) for _ in range(3)]
    widgets = [SceneView(s).widget for s in scenes]
    assert len({id(w.renderer) for w in widgets}) == 1
    assert all(len(w.get_state()["_esm"]) < 2000 for w in widgets)  # what each view gets
    assert widgets[0].renderer.source == BUNDLE and len(BUNDLE) > 100_000
    assert widgets[0].get_state()["bundle_key"].startswith("qanimLiveScene_")
    for s in scenes:
        s.close()


def test_the_static_page_is_self_contained(gimbal_scene):
    scene, _, _ = gimbal_scene
    html = page(scene)
    assert html.startswith("<!DOCTYPE html>") and "qanimLiveScene.mount" in html
    assert html.count("</script>") == 2, "the inlined bundle closes no script early"
    assert "https://" not in html and "http://" not in html.replace("http://www.w3.org", "")


def test_bad_input_is_refused_with_a_clear_error(gimbal_scene):
    scene, _, _ = gimbal_scene
    with pytest.raises(TypeError, match=r"scene must be a qanim\.viz\.scene\.Scene, got int"):
        LiveScene(3)
    scene.plotter.add_mesh(pv.ImageData(dimensions=(3, 3, 3)))
    widget = LiveScene(scene)
    with pytest.raises(TypeError, match=r"meshes \(pyvista\.PolyData\); an actor draws ImageData"):
        hello(widget)
    for message in (None, "hello", {"kind": "other"}, {}, {"drawn": "1"}, {"drawn": True}):
        from_page(widget, message)  # not a view's hello or acknowledgement: ignored
    assert widget.number == 0 and not widget.live
