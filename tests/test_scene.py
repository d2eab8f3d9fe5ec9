"""The pyvista scene layer: builders, updates without rebuilding meshes, real frames; what a
piece draws is read through its read-only properties (``rings``, ``points``, ``positions``)."""

from __future__ import annotations

import numpy as np
import pytest
from numpy.testing import assert_allclose

from qanim import Quaternion, euler
from qanim.viz.scene import Scene, SceneView


@pytest.fixture(scope="module")
def scene():
    s = Scene((300, 200), title="test")
    yield s
    s.close()


def real_frame(image: np.ndarray) -> bool:
    """Mostly background, but with a drawn object in it."""
    flat = image.reshape(-1, 3).astype(int)
    colours, counts = np.unique(flat, axis=0, return_counts=True)
    near = np.abs(flat - colours[np.argmax(counts)]).max(axis=1) <= 12
    return 0.3 < near.mean() < 0.99 and flat.mean() > 40


def test_a_rendered_frame_is_a_real_picture(scene):
    plane = scene.add_airplane()
    image = scene.image()
    assert image.shape == (200, 300, 3) and real_frame(image)
    plane.set_pose(Quaternion.from_axis_angle([0, 0, 1], 1.0))
    assert not np.array_equal(scene.image(), image)  # the pose shows


def test_updates_move_actors_and_never_rebuild_meshes(scene):
    body = scene.add_body_axes()
    meshes = [actor.mapper.dataset for actor in body.actors]
    points = [mesh.points.copy() for mesh in meshes]
    q = Quaternion.from_axis_angle([1, 1, 0], 0.8)
    body.set_pose(q, translation=[0.1, 0.2, 0.3])
    for actor, mesh, before in zip(body.actors, meshes, points):
        assert actor.mapper.dataset is mesh and np.array_equal(mesh.points, before)
        expected = np.eye(4)
        expected[:3, :3], expected[:3, 3] = q.to_matrix(), [0.1, 0.2, 0.3]
        assert_allclose(np.asarray(actor.user_matrix), expected, atol=1e-12)


def test_gimbal_carries_the_euler_rotation_and_aligns_at_the_lock(scene):
    gimbal = scene.add_gimbal("XYZ")
    angles = np.deg2rad([20, 35, -50])
    for intrinsic in (True, False):
        frame = gimbal.set_angles(angles, "XYZ", intrinsic=intrinsic)
        expected = Quaternion.from_euler(angles, "XYZ", intrinsic=intrinsic)
        assert frame.angle_to(expected) < 1e-12
    gimbal.set_angles(np.deg2rad([20, 90, -50]), "XYZ")
    normals = [np.asarray(ring.actors[0].user_matrix)[:3, 2] for ring in gimbal.rings]
    assert abs(abs(normals[0] @ normals[2]) - 1) < 1e-12  # outer and inner rings coplanar
    gimbal.set_angles(angles, "ZXZ")  # another order recolours the rings in place
    assert tuple(gimbal.rings[0].actors[0].prop.color)[:3] == pytest.approx(
        (0.1216, 0.4667, 0.7059), abs=1e-3
    )


def test_arc_trace_and_bones(scene):
    arc = scene.add_rotation_arc(radius=0.5)
    arc.set_rotation([0, 0, 1], np.pi / 2)
    ends = arc.points[[0, -1]]
    assert_allclose(np.linalg.norm(ends, axis=1), 0.5)
    assert_allclose(ends[0] @ ends[1], 0, atol=1e-12)  # a quarter turn apart
    trace = scene.add_trace(capacity=10)
    trace.set_points(np.eye(3))
    with pytest.raises(ValueError, match="1 to 10 points"):
        trace.set_points(np.zeros((11, 3)))
    bones = scene.add_bones([-1, 0, 1])
    bones.set_positions([[0, 0, 0], [0, 0, 1], [0, 1, 1]])
    assert_allclose(bones.positions[2], [0, 1, 1])
    assert real_frame(scene.image())


def test_what_a_piece_draws_is_read_only(scene):
    """``rings``, ``points`` and ``positions`` show what is drawn: copies that cannot be
    written, and that move only with the piece's ``set_...`` method."""
    gimbal, arc, trace = scene.add_gimbal(), scene.add_rotation_arc(), scene.add_trace(4)
    bones = scene.add_bones([-1, 0])
    assert len(gimbal.rings) == 3 and all(len(ring.actors) == 2 for ring in gimbal.rings)
    trace.set_points([[1, 2, 3], [4, 5, 6]])
    assert_allclose(trace.points, [[1, 2, 3], [4, 5, 6], [4, 5, 6], [4, 5, 6]])
    bones.set_positions([[0, 0, 0], [1, 0, 0]])
    for piece, name in ((arc, "points"), (trace, "points"), (bones, "positions")):
        drawn = getattr(piece, name)
        with pytest.raises(ValueError, match="read-only"):
            drawn[0] = 9.0
        with pytest.raises(AttributeError):
            setattr(piece, name, drawn)
        assert_allclose(getattr(piece, name), drawn)


def test_scene_view_and_static_outputs(scene):
    view = SceneView(scene)
    view.refresh()  # no live view: nothing sent, nothing rendered
    assert view.widget.number == 0
    assert view.static_html().startswith('<img src="data:image/jpeg;base64,')
    assert scene._repr_png_().startswith(b"\x89PNG")


def test_interactive_view_is_self_contained(scene):
    page = scene.interactive().data
    assert page.startswith("<div><iframe srcdoc=") and "qanimLiveScene" in page
    assert "https://" not in page and "http://" not in page.replace("http://www.w3.org", "")


def test_scene_rotation_matches_the_euler_module():
    r = euler.to_matrix([0.1, 0.2, 0.3], "XYZ")
    s = Scene((120, 80), world_axes=False)
    body = s.add_lettered_block()
    body.set_pose(Quaternion.from_matrix(r))
    assert_allclose(np.asarray(body.actors[0].user_matrix)[:3, :3], r, atol=1e-12)
    s.close()


def test_bad_updates_raise_before_anything_moves(scene):
    arc = scene.add_rotation_arc()
    arc.set_rotation([0, 0, 1], 0.5)
    arc_points = arc.points
    bad = [([0, 0, 0], 1), ([np.nan, 0, 0], 1), ([0, 0, 1], np.nan), ([0, 0, 1], [1, 2])]
    for axis, angle in bad:
        with pytest.raises(ValueError):
            arc.set_rotation(axis, angle)
    assert_allclose(arc.points, arc_points)  # no NaN left in the mesh
    gimbal = scene.add_gimbal("XYZ")
    before = [np.asarray(ring.actors[0].user_matrix).copy() for ring in gimbal.rings]
    for order in ("XXY", "XY", "xyz", "XYZX", "", 3):
        with pytest.raises(ValueError, match="one of XYZ, XZY"):
            gimbal.set_angles([0.1, 0.2, 0.3], order)
    with pytest.raises(ValueError, match="finite"):
        gimbal.set_angles([0.1, np.nan, 0.3], "ZYX")
    with pytest.raises(ValueError, match="3 Euler angles"):
        gimbal.set_angles([[0.1, 0.2, 0.3]] * 2, "ZYX")
    after = [np.asarray(ring.actors[0].user_matrix) for ring in gimbal.rings]
    assert all(np.array_equal(a, b) for a, b in zip(before, after))
    trace = scene.add_trace(capacity=4)
    trace.set_points(np.eye(3))
    trace_points = trace.points
    with pytest.raises(ValueError, match="finite"):
        trace.set_points([[0, 0, 0], [np.nan, 0, 0]])
    with pytest.raises(ValueError, match=r"shape \(\.\.\., 3\)"):
        trace.set_points([[0, 0], [1, 1]])
    assert_allclose(trace.points, trace_points)
    bones = scene.add_bones([-1, 0, 1])
    bones.set_positions([[0, 0, 0], [0, 0, 1], [0, 1, 1]])
    joints = bones.positions
    with pytest.raises(ValueError, match=r"shape \(3, 3\), got \(2, 3\)"):
        bones.set_positions([[0, 0, 0], [0, 0, 1]])
    with pytest.raises(ValueError, match="finite"):
        bones.set_positions([[0, 0, 0], [0, 0, np.inf], [0, 1, 1]])
    assert_allclose(bones.positions, joints)
