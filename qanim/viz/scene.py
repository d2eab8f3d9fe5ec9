"""pyvista scenes for the book: a plane, axes, rotation arcs, gimbal rings, traces, bones.

A :class:`Scene` is an offscreen pyvista plotter with the book's look (light background,
three-point lighting, anti-aliasing, z up). Builders add the pieces the chapters reuse; each
returns a small object whose ``set_...`` method moves what it drew by changing an actor's
transform or a fixed-size point array in place — never by rebuilding a mesh — so an update
of a live view (:class:`SceneView`, :mod:`qanim.viz.live_scene`) sends only matrices, colours
and the points that moved, and the page draws them.

Conventions: body axes are red/green/blue = x/y/z; the plane's nose is body +x, its left
wing (+y) orange, its fin up (+z), as in :mod:`qanim.viz.body_plot`.

Headless rendering (static pictures: figures, nbval, the book): on Linux without a display,
the first :class:`Scene` tells VTK to use EGL (Mesa's software renderer works), which also
keeps the "bad X server connection" warning out of notebooks; importing this module changes
no environment variable. Render only on the kernel's main thread.
"""

from __future__ import annotations

import io
import os
import sys
from collections.abc import Sequence
from typing import ClassVar

import numpy as np
import pyvista as pv
from matplotlib import font_manager
from numpy.typing import ArrayLike

from qanim import _kernels as kernels
from qanim import euler
from qanim._validate import as_float_array, frozen_copy
from qanim.quaternion import Quaternion
from qanim.viz.explorer import image_html
from qanim.viz.live_scene import LiveScene, page
from qanim.viz.theme import AXIS_COLORS, BACKGROUND, PLANE_COLORS

__all__ = [
    "AXIS_COLORS",
    "Body",
    "Bones",
    "Gimbal",
    "RotationArc",
    "Scene",
    "SceneView",
    "Skin",
    "Trace",
    "vtk_text",
]


def _transform(q: Quaternion | None = None, translation: ArrayLike = (0.0, 0.0, 0.0)) -> np.ndarray:
    """The 4×4 homogeneous matrix of rotation ``q`` followed by ``translation``."""
    m = np.eye(4)
    if q is not None:
        m[:3, :3] = q.to_matrix()
    m[:3, 3] = translation
    return m


class Body:
    """Actors that move together as one rigid body (its meshes are never rebuilt)."""

    def __init__(self, actors: Sequence[pv.Actor]) -> None:
        self.actors = list(actors)

    def set_pose(self, q: Quaternion, translation: ArrayLike = (0.0, 0.0, 0.0)) -> None:
        """Place the body: rotate its body frame by ``q``, then move it by ``translation``."""
        m = _transform(q, translation)
        for actor in self.actors:
            actor.user_matrix = m

    def set_visible(self, visible: bool) -> None:
        """Show or hide every actor of the body."""
        for actor in self.actors:
            actor.visibility = visible


class RotationArc:
    """A rotation's axis (a dash-dotted line) and its angle (an arc swept around the axis)."""

    def __init__(self, plotter: pv.Plotter, radius: float, color: str, resolution: int = 64):
        self.radius = radius
        self._axis = pv.Line((-1.0, 0, 0), (1.0, 0, 0))
        self._arc = pv.lines_from_points(np.zeros((resolution, 3)))
        self._axis_actor = plotter.add_mesh(self._axis, color="#222222", line_width=2)
        self._arc_actor = plotter.add_mesh(self._arc, color=color, line_width=5)

    @property
    def points(self) -> np.ndarray:
        """The arc as drawn ``(resolution, 3)``, from the start of the sweep to its end
        (read-only copy)."""
        return frozen_copy(self._arc.points)

    def set_rotation(self, axis: ArrayLike, angle: float) -> None:
        """Show the rotation by ``angle`` (radians) about ``axis``.

        Raises ``ValueError`` (before anything moves) for a zero or non-finite axis or a
        non-finite or non-scalar angle.
        """
        n = kernels.unit_vector(axis)
        angle = as_float_array(angle, "angle")
        if n.shape != (3,) or angle.ndim:
            raise ValueError(
                f"expected one axis (3,) and one angle, got shapes {n.shape} and {angle.shape}"
            )
        self._axis.points = 1.7 * np.outer([-1.0, 1.0], n)
        start = np.cross(n, [0.0, 0.0, 1.0] if abs(n[2]) < 0.9 else [1.0, 0.0, 0.0])
        start *= self.radius / np.linalg.norm(start)
        sweep = Quaternion.from_axis_angle(n, np.linspace(0.0, angle, self._arc.n_points))
        self._arc.points = sweep.rotate(start)


class Gimbal:
    """Three nested rings, one per Euler axis, each drawn perpendicular to its axis.

    The outer ring turns by the first rotation, the middle ring is carried by the outer one
    and turns by the second, the inner ring by the third (for extrinsic angles the nesting is
    reversed: intrinsic XYZ(a, b, c) = extrinsic ZYX(c, b, a)). When two rings become
    coplanar their axes are aligned: gimbal lock (chapter 03). A knob on each ring shows how
    far it has turned. Changing the order recolours and re-aims the rings; no mesh is rebuilt.
    """

    RADII = (1.75, 1.55, 1.35)

    def __init__(self, plotter: pv.Plotter, order: euler.EulerOrder = "XYZ") -> None:
        self._rings = []
        for radius in self.RADII:
            ring = pv.ParametricTorus(radius, 0.035, u_res=120, v_res=12, w_res=2)
            knob = pv.Sphere(radius=0.08, center=(radius, 0.0, 0.0))
            style = {"smooth_shading": True, "specular": 0.3}
            self._rings.append(Body([plotter.add_mesh(mesh, **style) for mesh in (ring, knob)]))
        self.set_angles((0.0, 0.0, 0.0), order)

    @property
    def rings(self) -> tuple[Body, ...]:
        """The three rings, outer to inner, each a :class:`Body` (ring and knob): to read
        how each is posed, or to hide one."""
        return tuple(self._rings)

    def set_angles(
        self, angles: ArrayLike, order: euler.EulerOrder = "XYZ", intrinsic: bool = True
    ) -> Quaternion:
        """Turn the rings to Euler angles (radians); return the orientation they carry.

        ``order`` is one of the 12 orders of :data:`qanim.euler.ORDERS` (upper case); a
        wrong order or angles that are not 3 finite numbers raise ``ValueError`` before any
        ring moves.
        """
        axes = euler.order_axes(order)
        angles = as_float_array(angles, "Euler angles", (3,))
        if angles.shape != (3,):
            raise ValueError(f"expected 3 Euler angles, got shape {angles.shape}")
        if not intrinsic:
            order, angles, axes = order[::-1], angles[::-1], axes[::-1]
        for n, (ring, k) in enumerate(zip(self._rings, axes)):
            frame = Quaternion.wrap(kernels.axes_rotation(order[: n + 1], angles[: n + 1]))
            ring.set_pose(frame * _Z_TO_AXIS[k])
            for actor in ring.actors:
                actor.prop.color = AXIS_COLORS[k]
        return frame


# Rotations taking the z axis (around which rings are built) to the x, y and z axes.
_Z_TO_AXIS = (
    Quaternion.from_axis_angle([0, 1, 0], np.pi / 2),
    Quaternion.from_axis_angle([1, 0, 0], -np.pi / 2),
    Quaternion.identity(),
)


class Trace:
    """The path of a moving point: a polyline of at most ``capacity`` points."""

    def __init__(self, plotter: pv.Plotter, capacity: int, color: str) -> None:
        self._mesh = pv.lines_from_points(np.zeros((capacity, 3)))
        self._actor = plotter.add_mesh(self._mesh, color=color, line_width=3)
        self.capacity = capacity

    @property
    def points(self) -> np.ndarray:
        """The path as drawn ``(capacity, 3)``: the points given, the last one repeated to
        fill the capacity (read-only copy)."""
        return frozen_copy(self._mesh.points)

    def set_points(self, points: ArrayLike) -> None:
        """Show the path through ``points`` ``(n, 3)``, ``n ≤ capacity`` (finite)."""
        points = as_float_array(points, "trace points", (3,)).reshape(-1, 3)
        if not 0 < len(points) <= self.capacity:
            raise ValueError(f"expected 1 to {self.capacity} points, got {len(points)}")
        padded = np.concatenate([points, np.repeat(points[-1:], self.capacity - len(points), 0)])
        self._mesh.points = padded


class Bones:
    """A skeleton drawn as joints (balls) connected to their parents by bones (tubes of lines)."""

    def __init__(self, plotter: pv.Plotter, parents: Sequence[int], color: str = "#555555") -> None:
        parents = np.asarray(parents)
        self._segments = np.array([(p, j) for j, p in enumerate(parents) if p >= 0], dtype=int)
        cells = np.column_stack([np.full(len(self._segments), 2), self._segments]).ravel()
        self._bones = pv.PolyData(np.zeros((len(parents), 3)), lines=cells)
        self._joints = pv.PolyData(np.zeros((len(parents), 3)))
        plotter.add_mesh(self._bones, color=color, line_width=6, render_lines_as_tubes=True)
        plotter.add_mesh(
            self._joints, color="#c44e52", point_size=12, render_points_as_spheres=True
        )

    @property
    def positions(self) -> np.ndarray:
        """The joints as drawn ``(J, 3)`` (read-only copy)."""
        return frozen_copy(self._joints.points)

    def set_positions(self, positions: ArrayLike) -> None:
        """Move the joints to ``positions`` ``(J, 3)`` (finite, one row per joint)."""
        positions = as_float_array(positions, "joint positions", (3,))
        expected = (self._joints.n_points, 3)
        if positions.shape != expected:
            raise ValueError(f"expected joint positions of shape {expected}, got {positions.shape}")
        self._bones.points = self._joints.points = positions


class Skin:
    """A triangle mesh whose vertices (and normals) move in place: a skinned mesh."""

    def __init__(self, plotter: pv.Plotter, vertices: ArrayLike, faces: ArrayLike, color: str):
        faces = np.asarray(faces, dtype=int)
        cells = np.column_stack([np.full(len(faces), 3), faces]).ravel()
        self._mesh = pv.PolyData(np.array(vertices, dtype=float), faces=cells)
        self._mesh.point_data["Normals"] = self._mesh.point_normals
        self._mesh.point_data.active_normals_name = "Normals"
        plotter.add_mesh(self._mesh, color=color, specular=0.3, specular_power=15)

    def set_points(self, points: ArrayLike, normals: ArrayLike) -> None:
        """Move the vertices to ``points`` ``(V, 3)`` with unit ``normals`` ``(V, 3)``."""
        points = as_float_array(points, "skin points", (3,))
        normals = as_float_array(normals, "skin normals", (3,))
        expected = (self._mesh.n_points, 3)
        if points.shape != expected or normals.shape != expected:
            raise ValueError(
                f"expected points and normals of shape {expected}, got {points.shape} and "
                f"{normals.shape}"
            )
        self._mesh.points = points
        self._mesh.point_data["Normals"] = normals


_FONT = font_manager.findfont("DejaVu Sans")
"""The font of the pictures' text (VTK's own font has no θ, φ, σ or ⁻)."""


def vtk_text(text: str) -> str:
    """``text`` as VTK draws it right in a picture (the page's view shows ``text`` itself).

    VTK sends a text with ``|`` to matplotlib's mathtext, where ``|`` splits it into table
    cells (``q / |q|`` came out ``q /`` and a raised ``q``): a bar is written ``$\\vert$``
    (``\\vert`` inside ``$…$``, which stays mathtext).
    """
    parts = text.split("$")
    bar = [r"$\vert$", r"\vert "]
    return "$".join(part.replace("|", bar[k % 2]) for k, part in enumerate(parts))


def _choose_render_window() -> None:
    """On Linux without a display, ask VTK for an EGL render window (unless the user chose).

    Done here, where the scene layer starts VTK, rather than at import: importing a module
    should not change ``os.environ``. VTK reads ``VTK_DEFAULT_OPENGL_WINDOW`` when it creates
    a render window, not when it is imported (checked with VTK 9.7: set after ``import
    pyvista``, the next ``Plotter`` gets a ``vtkEGLRenderWindow`` and no X warning), so this
    must run before the first ``pv.Plotter``; ``setdefault`` keeps a user's own choice.
    """
    headless = not (os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))
    if sys.platform.startswith("linux") and headless:
        os.environ.setdefault("VTK_DEFAULT_OPENGL_WINDOW", "vtkEGLRenderWindow")


class Scene:
    """An offscreen pyvista scene with the book's look: drawn live in the page by a
    :class:`SceneView`, or rendered to images on demand.

    Parameters
    ----------
    window_size
        Image size in pixels ``(width, height)``.
    world_axes
        Draw the world X, Y, Z axes (grey, labelled).
    title
        Text in the top-left corner.
    extent
        Half-width of the region the camera frames.
    """

    TITLE_STYLE: ClassVar[dict[str, object]] = {"color": "#333333", "size": 22}
    """The title's colour and size in pixels (in the page; VTK's font size 11)."""

    def __init__(
        self,
        window_size: tuple[int, int] = (600, 400),
        *,
        world_axes: bool = True,
        title: str = "",
        extent: float = 2.0,
    ) -> None:
        _choose_render_window()
        self.plotter = pv.Plotter(
            off_screen=True, window_size=list(window_size), lighting="three lights"
        )
        self.plotter.set_background(BACKGROUND[1], top=BACKGROUND[0])
        self.plotter.enable_anti_aliasing("msaa", multi_samples=4)
        self.title = title
        self.labels: list[dict] = []
        """Text at 3D points: ``position``, ``text``, ``color``, ``size`` (pixels)."""
        if world_axes:
            self._add_world_axes(extent)
        if title:
            self.plotter.add_text(
                vtk_text(title),
                position="upper_left",
                font_size=11,
                color=self.TITLE_STYLE["color"],
                font_file=_FONT,
            )
        self.extent = extent
        self.reset_camera()

    def reset_camera(self) -> None:
        """The book's default view: from the front-right, slightly above, z up."""
        d = 2.3 * self.extent
        self.plotter.camera_position = [(0.75 * d, -1.1 * d, 0.65 * d), (0, 0, 0), (0, 0, 1)]
        self.plotter.camera.view_angle = 30.0

    def _add_world_axes(self, extent: float) -> None:
        for k in range(3):
            end = 0.9 * extent * np.eye(3)[k]
            self.plotter.add_mesh(pv.Line(-end, end), color="#9aa0a6", line_width=1)
        self.add_point_labels(0.97 * extent * np.eye(3), list("XYZ"))

    def add_point_labels(
        self, points: ArrayLike, texts: Sequence[str], color: str = "#5f6368", size: int = 14
    ) -> None:
        """Text at 3D points (a label per point; ``size``: VTK's font size, about pixels),
        in the picture and in the live view."""
        points = np.asarray(points, float).reshape(-1, 3)
        if len(points) != len(texts):
            raise ValueError(f"expected one text per point, got {len(texts)} for {len(points)}")
        self.plotter.add_point_labels(
            points,
            [vtk_text(t) for t in texts],
            font_size=size,
            text_color=color,
            font_file=_FONT,
            shape=None,
            show_points=False,
        )
        self.labels += [
            {"position": p.tolist(), "text": t, "color": color, "size": size + 2}
            for p, t in zip(points, texts)
        ]

    # ---- builders -------------------------------------------------------------------------

    def add_airplane(self, scale: float = 1.0) -> Body:
        """A small airplane: nose along body +x, left wing (+y) orange, fin up (+z)."""
        parts = {
            "fuselage": pv.Cylinder(direction=(1, 0, 0), radius=0.11, height=1.5).merge(
                pv.Cone(center=(0.9, 0, 0), direction=(1, 0, 0), height=0.3, radius=0.11)
            ),
            "left wing": pv.Box(bounds=(-0.3, 0.15, 0.0, 1.0, -0.02, 0.02)),
            "right wing": pv.Box(bounds=(-0.3, 0.15, -1.0, 0.0, -0.02, 0.02)),
            "fin": pv.Box(bounds=(-0.75, -0.5, -0.02, 0.02, 0.05, 0.45)).merge(
                pv.Box(bounds=(-0.75, -0.55, -0.35, 0.35, -0.015, 0.015))
            ),
        }
        style = {"smooth_shading": True, "specular": 0.4, "specular_power": 20}
        actors = [
            self.plotter.add_mesh(mesh.scale(scale), color=PLANE_COLORS[name], **style)
            for name, mesh in parts.items()
        ]
        return Body(actors)

    def add_lettered_block(self, scale: float = 1.0) -> Body:
        """A box with a letter on its +x face (F: not symmetric under any rotation)."""
        block = pv.Box(bounds=(-0.5, 0.5, -0.35, 0.35, -0.25, 0.25)).scale(scale)
        letter = pv.Text3D("F", depth=0.05).scale(0.4 * scale).rotate_x(90).rotate_z(90)
        letter = letter.translate(np.array([0.5 * scale + 0.01, 0, 0]) - np.array(letter.center))
        add = self.plotter.add_mesh
        return Body([add(block, color="#b0c4de"), add(letter, color="#333333")])

    def add_body_axes(self, length: float = 1.4) -> Body:
        """Arrows along the body x, y, z axes, in red, green, blue."""
        arrows = [
            pv.Arrow(
                direction=np.eye(3)[k],
                scale=length,
                tip_length=0.12,
                tip_radius=0.035,
                shaft_radius=0.012,
            )
            for k in range(3)
        ]
        return Body([self.plotter.add_mesh(a, color=c) for a, c in zip(arrows, AXIS_COLORS)])

    def add_rotation_arc(self, radius: float = 0.8, color: str = "#7b3fa0") -> RotationArc:
        """An axis line and an arc for the rotation angle; place it with ``set_rotation``."""
        return RotationArc(self.plotter, radius, color)

    def add_gimbal(self, order: euler.EulerOrder = "XYZ") -> Gimbal:
        """Three nested gimbal rings for an Euler order (outer to inner, intrinsic)."""
        return Gimbal(self.plotter, order)

    def add_trace(self, capacity: int = 256, color: str = "#7b3fa0") -> Trace:
        """A path traced by a moving point (e.g. the tip of the body x axis)."""
        return Trace(self.plotter, capacity, color)

    def add_cone(
        self, axis: ArrayLike, half_angle: float, length: float = 1.2, color: str = "#7b3fa0"
    ) -> pv.Actor:
        """A translucent cone with its apex at the origin, opening along ``axis``.

        ``half_angle`` in radians (below π/2): a joint's cone limit (chapter 07).
        """
        a = kernels.unit_vector(axis)
        height = length * np.cos(half_angle)
        cone = pv.Cone(
            center=a * height / 2,
            direction=-a,
            height=height,
            radius=length * np.sin(half_angle),
            resolution=64,
            capping=False,
        )
        return self.plotter.add_mesh(cone, color=color, opacity=0.25, smooth_shading=True)

    def add_bones(self, parents: Sequence[int]) -> Bones:
        """A skeleton with the given parent indices (−1 for the root)."""
        return Bones(self.plotter, parents)

    def add_skin(self, vertices: ArrayLike, faces: ArrayLike, color: str = "#e0b18f") -> Skin:
        """A triangle mesh ``faces`` ``(T, 3)`` on ``vertices`` ``(V, 3)``; move it by
        ``set_points``."""
        return Skin(self.plotter, vertices, faces, color)

    # ---- output ---------------------------------------------------------------------------

    def image(self) -> np.ndarray:
        """Render and return the frame as an ``(height, width, 3)`` uint8 array."""
        self.plotter.render()
        return self.plotter.screenshot(return_img=True)

    def encode(self, fmt: str = "jpeg") -> bytes:
        """Render and encode the frame as JPEG (quality 90, no chroma subsampling: 4:2:0
        would bleed colour across thin coloured rings) or PNG (lossless)."""
        from PIL import Image

        buffer = io.BytesIO()
        options = {"quality": 90, "subsampling": 0} if fmt == "jpeg" else {}
        Image.fromarray(self.image()).save(buffer, format=fmt, **options)
        return buffer.getvalue()

    def _repr_png_(self) -> bytes:
        return self.encode("png")

    def html_page(self) -> str:
        """The scene as one self-contained HTML page that turns with the mouse: the live
        view's WebGL renderer inlined (about 0.6 MB), no network."""
        return page(self)

    def interactive(self, height: int = 420) -> object:
        """A view to turn with the mouse (the live view's renderer, embedded: works
        offline, also without a kernel). The current scene is exported once
        (:meth:`html_page`); later changes need a new call."""
        import html

        from IPython.display import HTML

        style = f"width:100%;height:{height}px;border:0"
        source = html.escape(self.html_page())
        # Wrapped in a <div>: IPython warns about a bare <iframe> in HTML.
        return HTML(f'<div><iframe srcdoc="{source}" style="{style}"></iframe></div>')

    def close(self) -> None:
        """Free the render window."""
        self.plotter.close()


class SceneView:
    """An explorer view of a :class:`Scene`, drawn live in the page (:class:`LiveScene`).

    Each refresh sends only what the update moved (matrices, colours, points: bytes, not a
    picture); the student turns the view in the page. Readers without a live frontend get a
    JPEG of the scene, rendered when the static HTML is asked for.
    """

    def __init__(self, scene: Scene) -> None:
        self.scene = scene
        self.widget = LiveScene(scene)
        width = scene.plotter.window_size[0]  # shrinks with the notebook, never grows
        self.widget.layout.max_width = f"min(100%, {width}px)"

    def refresh(self, content: object = None) -> None:
        """Send the scene's changes (``content`` is unused: the update moved the actors)."""
        self.widget.refresh()

    def static_html(self) -> str:
        """An ``<img>`` of the scene as it is now (rendered offscreen)."""
        return image_html(self.scene.encode("jpeg"), "image/jpeg")
