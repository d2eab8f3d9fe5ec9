"""The live 3D view: a :class:`qanim.viz.scene.Scene` drawn in the page with WebGL.

pyvista stays where scenes are made; this module reads what its actors are and sends it to
the page. When a view is shown, the page asks for the scene and gets every actor's geometry
(triangles, lines or points, as float32/uint32 binary buffers), material (colour, opacity,
specular, line width, point size, points as balls) and pose, the camera, the title and the
point labels, once. After each update :meth:`LiveScene.refresh` diffs the actors against
what it last sent and sends only what changed: 4×4 matrices (float32, one per distinct
matrix, with the actors it places), colours, visibility, opacity, and the points of the few
meshes whose points move in place (a rotation arc, a trace, bones). No render, no encoding:
the page draws (``live_scene.src.js``, three.js) at display rate and turns the camera itself.
The updates are numbered and, while the player plays, the page acknowledges each one it drew
(:mod:`qanim.viz.flow`), so the player knows when the page is behind.

The page renderer (``live_scene.bundle.js``, about 0.6 MB) reaches the page once per page:
it is the state of one shared :class:`_Renderer` widget, and each view's module is a stub
that imports it from there and caches it on ``globalThis`` (anywidget sends a widget's
``_esm`` with every instance). The same bundle, inlined, makes the self-contained page of
:func:`page` (the book's rotatable scenes).

Without a live frontend no view says hello, so :meth:`LiveScene.refresh` sends nothing;
:class:`qanim.viz.scene.SceneView` then shows a picture rendered offscreen on request.
"""

from __future__ import annotations

import base64
import hashlib
import html
import json
import threading
from pathlib import Path
from typing import Any

import anywidget
import numpy as np
import traitlets
from ipywidgets import widget_serialization

from qanim.viz import flow

__all__ = ["BUNDLE", "LiveScene", "page", "scene_message"]

_HERE = Path(__file__).parent
BUNDLE = (_HERE / "live_scene.bundle.js").read_text(encoding="utf-8")
"""The page renderer: ``live_scene.src.js`` with three.js, one minified ES module."""
_KEY = "qanimLiveScene_" + hashlib.sha1(BUNDLE.encode()).hexdigest()[:12]

_FLAT = 0  # vtkProperty interpolation: flat (0), Gouraud (1), Phong (2)


class _Renderer(anywidget.AnyWidget):
    """Carries the page renderer's source, once per page, for every :class:`LiveScene`."""

    _esm = "export default {};"
    source = traitlets.Unicode(BUNDLE).tag(sync=True)


_shared: list[_Renderer] = []


def _renderer() -> _Renderer:
    """The shared renderer widget (a new one if it was closed, e.g. by ``close_all``)."""
    if not _shared or _shared[0].comm is None:
        _shared[:] = [_Renderer()]
    return _shared[0]


def _hex(rgb: tuple[float, float, float]) -> str:
    return "#" + "".join(f"{round(255 * c):02x}" for c in rgb)


class _Actor:
    """One pyvista actor as the page knows it, and what was last sent of it."""

    def __init__(self, number: int, actor: Any) -> None:
        from vtkmodules.vtkCommonDataModel import vtkPolyData

        self.number, self.actor = number, actor
        self.data = actor.GetMapper().GetInput()
        if not isinstance(self.data, vtkPolyData):
            raise TypeError(
                f"the live view draws meshes (pyvista.PolyData); an actor draws "
                f"{type(self.data).__name__}: extract its surface before adding it"
            )
        self.prop = actor.GetProperty()
        self.sent: dict[str, Any] = {}
        self.time = -1  # the actor's (and its property's) VTK modification time when sent
        self.points_time = -1  # its dataset's

    def matrix(self) -> np.ndarray:
        """The actor's 4×4 matrix (position, orientation, scale and ``user_matrix``), float32
        in column-major order (three.js's ``Matrix4.fromArray``)."""
        values = [0.0] * 16
        self.actor.GetMatrix().DeepCopy(values, self.actor.GetMatrix())
        return np.asarray(values, np.float32).reshape(4, 4).T.ravel()

    def state(self) -> dict[str, Any]:
        """The properties an update may change (besides the matrix and the points)."""
        return {
            "color": _hex(self.prop.GetColor()),
            "opacity": round(self.prop.GetOpacity(), 4),
            "visible": bool(self.actor.GetVisibility()),
        }

    def points(self) -> np.ndarray:
        return _points(self.data)

    def spec(self, buffers: list[bytes]) -> dict[str, Any]:
        """The actor's geometry (its arrays appended to ``buffers``) and material."""
        from pyvista import wrap

        mesh = wrap(self.data)
        prop = self.prop
        flat = prop.GetInterpolation() == _FLAT
        spec: dict[str, Any] = {"id": self.number, "normals": None, "index": None,
                                "closed": False}
        if self.data.GetNumberOfPolys() or self.data.GetNumberOfStrips():
            triangles = mesh.triangulate()
            index = triangles.faces.reshape(-1, 4)[:, 1:]
            points = np.asarray(triangles.points)
            # A closed surface is drawn front faces only (half the work), wound outwards.
            spec["closed"] = triangles.n_open_edges == 0 and len(index) > 0
            if spec["closed"] and _signed_volume(points, index) < 0:
                index = index[:, ::-1]
            spec["kind"] = "triangles"
            spec["index"] = _append(buffers, index, np.uint32)
            normals = triangles.point_data.get("Normals")
            if normals is not None and not flat:
                spec["normals"] = _append(buffers, normals, np.float32)
        elif self.data.GetNumberOfLines():
            spec["kind"] = "lines"
            spec["index"] = _append(buffers, _line_pairs(mesh.lines), np.uint32)
            points = self.points()
        else:
            spec["kind"] = "points"
            points = self.points()
        spec["points"] = _append(buffers, points, np.float32)
        spec.update(
            flat=flat,
            specular=round(prop.GetSpecular(), 4),
            specular_power=round(prop.GetSpecularPower(), 4),
            width=round(prop.GetLineWidth(), 3),
            tubes=bool(prop.GetRenderLinesAsTubes()),
            size=round(prop.GetPointSize(), 3),
            spheres=bool(prop.GetRenderPointsAsSpheres()),
            matrix=self.matrix().tolist(),
            **self.state(),
        )
        self.sent = {"matrix": self.matrix(), **self.state()}
        self.time, self.points_time = self.actor.GetMTime(), self.data.GetMTime()
        return spec


def _points(data: Any) -> np.ndarray:
    from vtkmodules.util.numpy_support import vtk_to_numpy

    return vtk_to_numpy(data.GetPoints().GetData())


def _signed_volume(points: np.ndarray, triangles: np.ndarray) -> float:
    """The volume a closed triangle mesh encloses, positive when its triangles wind
    counter-clockwise seen from outside: ``Σ p0 · (p1 × p2) / 6``."""
    p0, p1, p2 = (points[triangles[:, k]] for k in range(3))
    return float(np.einsum("ij,ij->", p0, np.cross(p1, p2)) / 6)


def _append(buffers: list[bytes], array: Any, dtype: type) -> int:
    buffers.append(np.ascontiguousarray(array, dtype).tobytes())
    return len(buffers) - 1


def _line_pairs(lines: np.ndarray) -> np.ndarray:
    """The segments ``(k, 2)`` of VTK line cells ``[n, i0, …, i(n−1), n, …]``."""
    pairs, k = [], 0
    while k < len(lines):
        n = int(lines[k])
        cell = lines[k + 1 : k + 1 + n]
        pairs.append(np.column_stack([cell[:-1], cell[1:]]))
        k += n + 1
    return np.concatenate(pairs) if pairs else np.zeros((0, 2), int)


def _mesh_actors(plotter: Any) -> list[Any]:
    """The plotter's 3D actors that draw a dataset (text and labels are 2D actors)."""
    from vtkmodules.vtkRenderingCore import vtkActor

    return [
        actor
        for actor in plotter.renderer.actors.values()
        if isinstance(actor, vtkActor)
        and actor.GetMapper() is not None
        and actor.GetMapper().GetInput() is not None
    ]


def scene_message(scene: Any, actors: list[_Actor]) -> tuple[dict[str, Any], list[bytes]]:
    """The whole scene for the page: a JSON-able description and its binary buffers."""
    plotter, buffers = scene.plotter, []
    renderer, camera = plotter.renderer, plotter.camera
    specs = [actor.spec(buffers) for actor in actors]
    description = {
        "size": list(plotter.window_size),
        "background": [_hex(renderer.GetBackground2()), _hex(renderer.GetBackground())],
        "camera": {
            "position": list(camera.position),
            "target": list(camera.focal_point),
            "up": list(camera.up),
            "fov": camera.view_angle,
        },
        "title": {"text": scene.title, **scene.TITLE_STYLE} if scene.title else None,
        "labels": scene.labels,
        "actors": specs,
    }
    return description, buffers


class LiveScene(anywidget.AnyWidget):
    """A :class:`~qanim.viz.scene.Scene` drawn in the page, updated by what changed.

    Parameters
    ----------
    scene
        The scene (its plotter's actors, its title and labels).

    Call :meth:`refresh` after moving the scene's actors: it sends the changes to every view
    of this widget, numbered by :attr:`stream` (the page shows the number of the last update it
    drew in ``data-qanim-update``, and acknowledges it).
    """

    _esm = (_HERE / "live_scene.js").read_text(encoding="utf-8")
    renderer = traitlets.Instance(_Renderer).tag(sync=True, **widget_serialization)
    bundle_key = traitlets.Unicode(_KEY).tag(sync=True)
    camera = traitlets.Dict().tag(sync=True)
    """The view's camera (``position``, ``target``, ``up``) once the student turned it."""

    def __init__(self, scene: Any, **kwargs: Any) -> None:
        if not all(hasattr(scene, name) for name in ("plotter", "title", "labels")):
            raise TypeError(f"scene must be a qanim.viz.scene.Scene, got {type(scene).__name__}")
        super().__init__(renderer=_renderer(), **kwargs)
        self.scene = scene
        self.stream = flow.Stream()
        """The updates' flow control (:mod:`qanim.viz.flow`); the scene itself counts as one."""
        self.live = False
        """Whether a view has asked for the scene (a live frontend shows this widget)."""
        self._actors: list[_Actor] = []
        self._count = 0
        self._props_time = -1
        self._lock = threading.Lock()
        self.on_msg(self._receive)

    @property
    def number(self) -> int:
        """The number of the last update sent."""
        return self.stream.sent

    def _receive(self, _widget: Any, content: Any, _buffers: Any) -> None:
        """A view's hello: send it the whole scene at once, on whichever thread the message
        came (a subshell's, in JupyterLab, while the main thread may still run cells: reading
        the actors renders nothing); the lock keeps it apart from a refresh. Or a view's
        acknowledgement of the updates it drew."""
        if isinstance(content, dict) and content.get("kind") == "hello":
            self.send_scene()
        drawn = flow.acknowledged(content)
        if drawn is not None:
            self.stream.acknowledge(drawn)

    def _track(self) -> bool:
        """Bring the tracked actors in line with the plotter's; whether they changed."""
        time = self.scene.plotter.renderer.GetViewProps().GetMTime()  # actors added, removed
        if time == self._props_time:
            return False
        self._props_time = time
        current = _mesh_actors(self.scene.plotter)
        if [a.actor for a in self._actors] == current:
            return False
        known = {id(a.actor): a for a in self._actors}
        tracked = []
        for actor in current:
            if id(actor) not in known:
                self._count += 1
                known[id(actor)] = _Actor(self._count, actor)
            tracked.append(known[id(actor)])
        self._actors = tracked
        return True

    def send_scene(self) -> int:
        """Send the whole scene to every view; returns the bytes sent (JSON and buffers)."""
        with self._lock:
            return self._send_scene()

    def _send_scene(self) -> int:
        self._track()
        self.live = True
        description, buffers = scene_message(self.scene, self._actors)
        content = {"kind": "scene", "number": self.stream.number(),
                   "acknowledge": self.stream.asking, "scene": description}
        self.send(content, buffers)
        return _size(content, buffers)

    def _changes(self) -> tuple[dict[str, Any], list[bytes]]:
        """What changed since the last message: ``(content, buffers)``, and marks it sent.

        ``content["matrices"]`` lists, per distinct new matrix (``buffers[0]``, float32,
        16 per matrix), the actors it places; ``content["changes"]`` the actors' new
        colour, opacity or visibility; ``content["points"]`` the actors whose points moved,
        with the index of the buffer holding them.
        """
        matrices: dict[bytes, list[int]] = {}
        changes, points, buffers = [], [], [b""]
        for actor in self._actors:
            time = actor.actor.GetMTime()  # moved, recoloured, shown or hidden since?
            if time != actor.time:
                actor.time = time
                matrix = actor.matrix()
                if not np.array_equal(matrix, actor.sent["matrix"]):
                    actor.sent["matrix"] = matrix
                    matrices.setdefault(matrix.tobytes(), []).append(actor.number)
                state = actor.state()
                changed = {k: v for k, v in state.items() if actor.sent[k] != v}
                if changed:
                    actor.sent.update(changed)
                    changes.append([actor.number, changed])
            time = actor.data.GetMTime()
            if time != actor.points_time:
                actor.points_time = time
                points.append([actor.number, _append(buffers, actor.points(), np.float32)])
        buffers[0] = b"".join(matrices)
        content = {"kind": "update", "matrices": list(matrices.values()), "changes": changes,
                   "points": points}
        return content, buffers

    def refresh(self) -> int:
        """Send what changed since the last update (nothing without a live view); returns
        the bytes sent (JSON and buffers, 0 if nothing was sent)."""
        with self._lock:
            if not self.live:
                return 0
            if self._track():
                return self._send_scene()
            return self._send_changes()

    def _send_changes(self) -> int:
        content, buffers = self._changes()
        content.update(number=self.stream.number(), acknowledge=self.stream.asking)
        self.send(content, buffers)
        return _size(content, buffers)


def _size(content: dict[str, Any], buffers: list[bytes]) -> int:
    return len(json.dumps(content, separators=(",", ":"))) + sum(len(b) for b in buffers)


def page(scene: Any, height: int | None = None) -> str:
    """The scene as one self-contained HTML page that turns with the mouse (no network): the
    page renderer inlined, the scene's geometry in base64."""
    plotter_actors = [_Actor(k, a) for k, a in enumerate(_mesh_actors(scene.plotter), 1)]
    description, buffers = scene_message(scene, plotter_actors)
    data = {
        "number": 1,
        "scene": description,
        "buffers": [base64.b64encode(b).decode() for b in buffers],
    }
    script = BUNDLE.replace("</script", "<\\/script")
    style = f"height:{height}px;" if height else ""
    return f"""<!DOCTYPE html>
<html><head><meta charset="utf-8"><title>{html.escape(scene.title or "scene")}</title>
<style>body{{margin:0;{style}}}</style></head>
<body><div id="scene"></div>
<script type="module">{script}</script>
<script type="module">
const data = {json.dumps(data)};
const buffers = data.buffers.map((text) => Uint8Array.from(atob(text), (c) => c.charCodeAt(0)));
const view = globalThis.qanimLiveScene.mount(document.getElementById("scene"));
view.setScene(data.scene, data.number, buffers);
</script></body></html>
"""
