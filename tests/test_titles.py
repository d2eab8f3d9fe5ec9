"""Titles and captions that name a state follow that state, and keep the text's typography.

Every registered figure (``qanim.figures``) is made and all its text read: the typography
rules hold for every text (° not "deg", ± not "+-", − not a hyphen before a number, mathtext
that parses; in a scene, the text VTK draws reads back as the title, in glyphs the pictures'
font has). A figure whose title
names numbers must have a sweep in :data:`SWEEPS` that drives it through other states and
parses the numbers back, so a new titled figure fails here until it has one. The explorers'
captions computed in the library (the gimbal's readout, the held shoulder's title and
readout) are swept the same way; chapter cells' string literals are checked for typography.
"""

from __future__ import annotations

import ast
import json
import re
from collections.abc import Callable, Iterator
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
import pytest
from matplotlib.figure import Figure
from matplotlib.ft2font import FT2Font
from matplotlib.mathtext import MathTextParser
from matplotlib.text import Text

from qanim import constraints, euler
from qanim.book import REGISTRY, select
from qanim.book.rendering import drawable
from qanim.dualquat import DualQuaternion
from qanim.figures import ch02, ch03, ch07
from qanim.joints import Joint
from qanim.viz.scene import _FONT, Scene, vtk_text

ROOT = Path(__file__).resolve().parents[1]
_PARSER = MathTextParser("path")
_GLYPHS = FT2Font(_FONT)
NUMBER = r"(−?\d+(?:\.\d+)?)"


def _value(text: str) -> float:
    return float(text.replace("−", "-"))


def drawn_text(vtk: str) -> str:
    """What VTK draws of the string ``vtk``: its text parts as they are (``‖`` where a bare
    ``|`` splits it into table cells), its ``$…$`` parts read back from matplotlib's
    mathtext parser, glyph by glyph."""
    parts = re.split(r"(?<!\\)\$", vtk)
    return "".join(
        part.replace("|", "‖")
        if k % 2 == 0
        else "".join(chr(glyph[2]) for glyph in _PARSER.parse(f"${part}$").glyphs)
        for k, part in enumerate(parts)
    )


def typography_faults(text: str, scene: bool = False) -> list[str]:
    """What in ``text`` breaks the text's typography; for a scene title also what its picture
    would draw wrong (VTK's string read back, glyphs missing in the pictures' font)."""
    faults = []
    if re.search(r"\bdeg\b", text):
        faults.append("'deg' (write °)")
    if "+-" in text or "-+" in text:
        faults.append("'+-' (write ±)")
    if re.search(r"(?:^|[\s(,=\[])-\d", text):
        faults.append("a hyphen as a minus sign (write −)")
    parts = re.split(r"(?<!\\)\$", text)
    if len(parts) % 2 == 0:
        faults.append("an unbalanced $ (mathtext)")
    for math in parts[1::2]:
        try:
            _PARSER.parse(f"${math}$")
        except ValueError as error:
            faults.append(f"mathtext ${math}$ does not parse: {error}")
    if scene and not faults:
        drawn = drawn_text(vtk_text(text))
        if "$" not in text and drawn.replace(" ", "") != text.replace(" ", ""):
            faults.append(f"the picture would read {drawn!r}")
        missing = {c for c in text if not c.isspace() and _GLYPHS.get_char_index(ord(c)) == 0}
        if missing:
            faults.append(f"no glyph in the pictures' font for {sorted(missing)}")
    return faults


def titles(thing: object) -> list[str]:
    """The titles of a figure function's result: axes titles and suptitle, or scene title."""
    drawn = drawable(thing)
    if isinstance(drawn, Scene):
        return [drawn.title] if drawn.title else []
    found = [ax.get_title(loc) for ax in drawn.axes for loc in ("left", "center", "right")]
    found.append(drawn.get_suptitle())
    return [t for t in found if t]


def texts(thing: object) -> Iterator[tuple[str, bool]]:
    """Every text of a figure function's result, and whether a scene (VTK) draws it."""
    drawn = drawable(thing)
    if isinstance(drawn, Scene):
        yield from ((t, True) for t in [drawn.title, *(label["text"] for label in drawn.labels)])
    else:
        yield from ((t.get_text(), False) for t in drawn.findobj(Text))


def _close(thing: object) -> None:
    drawn = drawable(thing)
    if isinstance(drawn, Figure):
        plt.close(drawn)
    else:
        drawn.close()


@pytest.fixture(scope="module")
def made() -> dict[str, tuple[list[str], list[tuple[str, bool]]]]:
    """Per registered figure, made with its defaults: its titles and all its texts."""
    found = {}
    for entry in select():
        thing = entry.make()
        found[entry.name] = (titles(thing), list(texts(thing)))
        _close(thing)
    return found


def test_every_figures_text_keeps_the_typography(made):
    """Every text of every registered figure: °, ±, −, mathtext that parses, glyphs."""
    faults = {
        f"{name}: {text!r}": fault
        for name, (_, found) in made.items()
        for text, scene in found
        if (fault := typography_faults(text, scene))
    }
    assert not faults, faults


def test_a_figure_whose_title_names_numbers_has_a_sweep(made):
    """A title with a number names a state: :data:`SWEEPS` must drive it through others (or
    :data:`NEUTRAL` show that its numbers are no state)."""
    numbered = {
        name for name, (found, _) in made.items() if any(re.search(r"\d", t) for t in found)
    }
    missing = numbered - set(SWEEPS) - set(NEUTRAL)
    assert not missing, f"titles with numbers and no sweep: {missing}"


def test_the_typography_check_sees_each_fault():
    faults = {
        "cone 50 deg": "deg", "twist +-40°": "±", "at -20°": "minus", "$x": "unbalanced",
        r"$\frac{1$": "parse", "a θ b": None,
    }  # fmt: skip
    for text, fault in faults.items():
        found = " ".join(typography_faults(text))
        assert (fault in found) if fault else not found, (text, found)
    assert drawn_text("rotation of q / |q|") == "rotation of q / ‖q‖"  # VTK's cells, as before
    assert drawn_text(vtk_text("rotation of q / |q|")) == "rotation of q / |q|"
    assert "glyph" in " ".join(typography_faults("q \u4e2d", scene=True))
    assert not typography_faults("rotation of q / |q|, θ φ σ q⁻¹ −20° ±40°", scene=True)


# ---- sweeps: each drives a titled figure through states and parses its title back ---------


def _sweep_mocap_frames(rng: np.random.Generator) -> None:
    from qanim import data

    frame_time = data.cmu_01_01().frame_time
    for frames in ([0, 60], [0, 15, 45], sorted(rng.choice(240, 3, replace=False).tolist())):
        scene = REGISTRY["mocap-frames"].make(frames=frames)
        times = [_value(t) for t in re.findall(NUMBER, scene.title.split(" at ")[1])]
        assert scene.title.startswith("CMU 01_01 at ") and scene.title.endswith(" s")
        assert np.allclose(times, np.multiply(frames, frame_time), rtol=0, atol=0.005), scene.title
        scene.close()
    positions = rng.uniform(-1, 1, (5, 2, 3))
    scene = REGISTRY["mocap-frames"].make(positions, [-1, 0], frames=(1, 3))
    assert scene.title == "frames 1 and 3"  # not the CMU clip: its frames, not its times
    scene.close()


def _sweep_lock_distance_maps(rng: np.random.Generator) -> None:
    phis = [int(p) for p in rng.integers(-90, 91, 3)]
    fig = REGISTRY["lock-distance-maps"].make({phi: np.zeros((4, 4)) for phi in phis})
    read = [
        _value(re.search(r"XYZ\(θ, " + NUMBER + r"°, σ\)", ax.get_title())[1])
        for ax in fig.axes[:3]
    ]
    assert read == phis
    plt.close(fig)


def _sweep_gimbal_lock(_rng: np.random.Generator) -> None:
    gimbal = REGISTRY["gimbal-lock"].make()
    theta, phi, sigma = (_value(v) for v in re.findall(NUMBER + "°", gimbal.scene.title))
    drawn = np.array(gimbal.plane.actors[0].user_matrix)[:3, :3]
    named = euler.to_matrix([theta, phi, sigma], "XYZ", intrinsic=False, degrees=True)
    assert np.allclose(drawn, named)  # the title's fixed-axes XYZ is what is drawn
    assert "gimbal lock" in gimbal.scene.title and euler.is_gimbal_lock(
        [theta, phi, sigma], "XYZ", degrees=True
    )
    gimbal.scene.close()


def _sweep_quaternion_rotation(rng: np.random.Generator) -> None:
    axis, degrees = rng.standard_normal(3), [int(d) for d in rng.integers(-360, 361, 3)]
    fig = REGISTRY["quaternion-rotation"].make(axis, degrees)
    read = [_value(re.fullmatch("θ = " + NUMBER + "°", ax.get_title())[1]) for ax in fig.axes]
    assert read == degrees
    r = [_value(c) for c in re.findall(NUMBER, fig.get_suptitle().split("r = ")[1])]
    assert np.allclose(r, axis / np.linalg.norm(axis), atol=0.005)
    plt.close(fig)


def _sweep_held_shoulder(rng: np.random.Generator) -> None:
    for low, high in ((-40, 40), (-10, 65)):
        cone = float(rng.integers(5, 170))
        joint = Joint.cone([1, 0, 0], cone, low, high, degrees=True)
        view = REGISTRY["held-shoulder"].make(joint)
        limits, legend = view.scene.title.split("\n")
        assert legend == ch07.LEGEND
        _assert_limits(limits, cone, low, high)
        view.scene.close()


def _sweep_cone_clamp(rng: np.random.Generator) -> None:
    cone = int(rng.integers(5, 170))
    fig = REGISTRY["cone-clamp-directions"].make(cone, samples=10)
    assert re.search(r"cone of " + NUMBER + "°", fig.axes[0].get_title())[1] == str(cone)
    plt.close(fig)


def _sweep_candy_wrapper(rng: np.random.Generator) -> None:
    twist, bend = float(rng.integers(0, 181)), float(rng.integers(0, 151))
    scene = REGISTRY["candy-wrapper"].make(twist, bend)
    found = re.fullmatch(f"wrist twist {NUMBER}°, elbow bend {NUMBER}°", scene.title)
    assert (_value(found[1]), _value(found[2])) == (twist, bend)
    scene.close()


def _sweep_clip_player(rng: np.random.Generator) -> None:
    player = REGISTRY["clip-player"].make()
    assert player.scene.title == "CMU 01_01"  # the default clip, by its name
    player.scene.close()
    other = REGISTRY["clip-player"].make(rng.uniform(-1, 1, (4, 2, 3)), [-1, 0], 1, frame=2)
    assert "CMU" not in other.scene.title  # another clip is not named as the CMU one
    other.scene.close()


def _sweep_joint_reach(rng: np.random.Generator) -> None:
    names = [f"joint {k}: {int(n)} DOF" for k, n in enumerate(rng.integers(1, 4, 3))]
    turns = euler.to_matrix(rng.uniform(-90, 90, (5, 3)), "ZYX", degrees=True)
    fig = REGISTRY["joint-reach"].make(dict.fromkeys(names, turns))
    assert [ax.get_title() for ax in fig.axes] == names  # each panel is titled by its name
    plt.close(fig)


SWEEPS: dict[str, Callable[[np.random.Generator], None]] = {
    "joint-reach": _sweep_joint_reach,
    "mocap-frames": _sweep_mocap_frames,
    "lock-distance-maps": _sweep_lock_distance_maps,
    "gimbal-lock": _sweep_gimbal_lock,
    "quaternion-rotation": _sweep_quaternion_rotation,
    "held-shoulder": _sweep_held_shoulder,
    "cone-clamp-directions": _sweep_cone_clamp,
    "candy-wrapper": _sweep_candy_wrapper,
    "clip-player": _sweep_clip_player,
}
"""Per registered figure whose title names numbers: a sweep of its states."""

NEUTRAL: dict[str, Callable[[], object]] = {
    "half-angle-planes": lambda: REGISTRY["half-angle-planes"].make(-130, 70),  # "1" and "k"
    "sclerp-paths": lambda: REGISTRY["sclerp-paths"].make(  # "t from 0 to 1": the whole range
        DualQuaternion.from_translation([0.2, -0.1, 0.3])
    ),
}
"""Per registered figure whose title's numbers are no state: the figure in another state."""


@pytest.mark.parametrize("name", sorted(SWEEPS))
def test_a_titled_figure_follows_its_state(name):
    SWEEPS[name](np.random.default_rng(27))


@pytest.mark.parametrize("name", sorted(NEUTRAL))
def test_a_neutral_title_stays_the_same_in_another_state(name, made):
    other = NEUTRAL[name]()
    assert titles(other) == made[name][0]
    _close(other)


# ---- the explorers' captions ---------------------------------------------------------------


def _gimbal_states(rng: np.random.Generator) -> Iterator[tuple[str, np.ndarray]]:
    """Per order: its lock angles, just off them (inside and outside the tolerance), and
    random angles; first and third angles random (edges ±180° and −0.4° included)."""
    for order in euler.ORDERS:
        locks = [0.0, 180.0, -180.0] if order[0] == order[2] else [90.0, -90.0]
        middles = [
            *locks,
            *(b + d for b in locks for d in (0.05, -2.0)),
            *rng.uniform(-180, 180, 6),
        ]
        for b in middles:
            a, c = rng.choice([-180.0, 180.0, -0.4, *rng.uniform(-180, 180, 3)], 2)
            yield order, np.array([a, b, c])


def test_the_gimbal_caption_says_the_angles_the_order_and_the_lock():
    """For all 12 orders at their locks (Tait–Bryan: second = ±90°; proper Euler: 0°, 180°),
    near them and away: the caption's angles and det J parse back, and it says "gimbal lock"
    exactly when the order is locked there, naming where that order locks."""
    for order, angles in _gimbal_states(np.random.default_rng(3)):
        det = np.linalg.det(euler.angular_velocity_jacobian(angles, order, degrees=True))
        caption = ch03.gimbal_caption(order, angles, det)
        named = dict(re.findall(r"(first|second|third) " + NUMBER + "°", caption))
        assert list(named) == list(ch02.ANGLE_NAMES)
        read = np.array([_value(named[n]) for n in ch02.ANGLE_NAMES])
        assert np.all(np.abs(read - angles) <= 0.5 + 1e-9), caption
        shown = re.search(r"det J = ([+−]\d+\.\d{3})", caption)[1]
        assert abs(_value(shown) - det) <= 5e-4 + 1e-12, caption
        locked = euler.is_gimbal_lock(angles, order, degrees=True, tolerance=ch03.LOCKED_DET)
        assert ("gimbal lock" in caption) == bool(locked) == (abs(det) < ch03.LOCKED_DET), (
            caption
        )
        assert ("three independent axes" in caption) != bool(locked)
        where = "second = 0° or 180°" if order[0] == order[2] else "second = ±90°"
        assert caption.startswith(f"{order}, ") and where in caption, caption
        assert not typography_faults(re.sub("<[^>]+>", "", caption)), caption


def test_the_gimbal_names_its_angles_as_its_sliders_do():
    gimbal = ch02.PlaneInGimbal()
    explorer = ch02.gimbal_explorer(lambda **_: None, gimbal)
    try:
        labels = [explorer.controls[k].description for k in "abc"]
        assert labels == [f"{name} °" for name in ch02.ANGLE_NAMES]
    finally:
        gimbal.scene.close()


def _assert_limits(title: str, cone: float, low: float, high: float) -> None:
    found = re.fullmatch(f"cone {NUMBER}°, twist (?:±{NUMBER}°|{NUMBER}° to {NUMBER}°)", title)
    assert found, title
    assert _value(found[1]) == round(cone)
    if found[2] is not None:
        assert low == -high and _value(found[2]) == round(high)
    else:
        assert (_value(found[3]), _value(found[4])) == (round(low), round(high))
    assert not typography_faults(title, scene=True)


def test_the_held_shoulders_title_names_its_joints_limits():
    """Random cones and twist ranges, symmetric or not: the title parses back to them."""
    rng = np.random.default_rng(7)
    for _ in range(50):
        cone, high = rng.uniform(1, 179), rng.uniform(0, 179)
        low = -high if rng.random() < 0.5 else rng.uniform(-179, high)
        joint = Joint.cone([0, 0, 1], cone, low, high, degrees=True)
        _assert_limits(ch07.limits_title(joint), cone, low, high)


def test_the_held_shoulders_readout_names_each_drawing_and_its_angles():
    """Random asked rotations, inside and past the limits: the readout's swing and twist of
    the asked and the allowed rotation parse back, named by the legend's drawings."""
    joint = Joint.cone([1, 0, 0], 50, -40, 40, degrees=True)
    view = ch07.HeldShoulder(joint)
    rng = np.random.default_rng(11)
    legend = dict(reversed(part.split(": ")) for part in ch07.LEGEND.split("; "))
    try:
        for angles in [*rng.uniform([-180, 0, -150], [180, 150, 150], (20, 3)), [0, 0, 0]]:
            asked = joint.rotation(angles, degrees=True)
            allowed = joint.limit(asked)
            text = view.show(asked, allowed)["numbers"].moving
            for name, q in (("asked", asked), ("allowed", allowed)):
                drawing = re.search(
                    name + r" \(([^)]+)\): swing " + NUMBER + "°, twist " + NUMBER + "°", text
                )
                assert drawing and drawing[1] in legend[name], (name, text)
                swing = np.rad2deg(constraints.cone_angle(q, joint.bone))
                twist = np.rad2deg(constraints.twist_angle(q, joint.bone))
                assert abs(_value(drawing[2]) - swing) <= 0.5 + 1e-9, text
                assert abs(_value(drawing[3]) - twist) <= 0.5 + 1e-9, text
            clamp = _value(re.search(r"the clamp is " + NUMBER + "°", text)[1])
            assert abs(clamp - np.rad2deg(asked.angle_to(allowed))) <= 0.5 + 1e-9
            assert not typography_faults(re.sub("<[^>]+>", "", text))
    finally:
        view.scene.close()


def test_the_legend_names_the_drawings_of_the_held_shoulder():
    assert set(dict(reversed(p.split(": ")) for p in ch07.LEGEND.split("; "))) == {
        "asked", "allowed"
    }  # fmt: skip


# ---- string literals of the chapters and the view modules ----------------------------------


def _literals(source: str) -> Iterator[str]:
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, ast.Constant) and isinstance(node.value, str):
            yield node.value


def _chapter_sources() -> Iterator[tuple[str, str]]:
    for path in sorted((ROOT / "chapters").glob("*.ipynb")):
        for k, cell in enumerate(json.loads(path.read_text(encoding="utf-8"))["cells"]):
            if cell["cell_type"] == "code":
                yield f"{path.name} cell {k}", "".join(cell["source"])


def _titled() -> dict[str, tuple[int, bool]]:
    """Every class or function of ``qanim.viz`` and ``qanim.figures`` with a ``title``
    parameter: its position among the arguments, and whether a scene (VTK) draws it."""
    import importlib
    import inspect
    import pkgutil

    import qanim.figures
    import qanim.viz

    found = {}
    for package in (qanim.viz, qanim.figures):
        for info in pkgutil.iter_modules(package.__path__):
            module = importlib.import_module(f"{package.__name__}.{info.name}")
            for name, thing in vars(module).items():
                if getattr(thing, "__module__", None) != module.__name__ or not callable(thing):
                    continue
                try:
                    parameters = list(inspect.signature(thing).parameters)
                except (TypeError, ValueError):
                    continue
                if "title" in parameters:
                    drawn_by_vtk = info.name not in ("body_plot", "explorer")  # matplotlib, HTML
                    found[name] = (parameters.index("title"), drawn_by_vtk)
    return found


def test_every_title_a_chapter_passes_keeps_the_typography():
    """The titles chapter cells pass to the library's titled views (``title=`` or by
    position), checked as their pictures draw them."""
    titled, checked, faults = _titled(), 0, {}
    for where, source in _chapter_sources():
        for node in ast.walk(ast.parse(source)):
            if not isinstance(node, ast.Call):
                continue
            name = getattr(node.func, "id", getattr(node.func, "attr", None))
            if name not in titled:
                continue
            index, scene = titled[name]
            given = [k.value for k in node.keywords if k.arg == "title"]
            given += node.args[index : index + 1] if not given else []
            for value in given:
                if isinstance(value, ast.Constant) and isinstance(value.value, str):
                    checked += 1
                    if fault := typography_faults(value.value, scene):
                        faults[f"{where}: {value.value!r}"] = fault
    assert not faults, faults
    assert checked >= 10  # the chapters' titled scenes and players are found


def test_no_chapter_cell_or_view_module_writes_deg_or_plus_minus():
    """Titles passed by chapter cells and the views' strings: ° and ±, not "deg" and "+-"."""
    modules = [*(ROOT / "qanim" / "viz").glob("*.py"), *(ROOT / "qanim" / "figures").glob("*.py")]
    sources = [*_chapter_sources(), *((p.name, p.read_text(encoding="utf-8")) for p in modules)]
    faults = {
        f"{where}: {text!r}": fault
        for where, source in sources
        for text in _literals(source)
        if (fault := [f for f in typography_faults(text) if "deg" in f or "±" in f])
    }
    assert not faults, faults
