"""The layers of ``qanim/`` depend one way, and private names stay inside their module; the
tests, the benchmarks and the harness use the public package (an internal only where
:data:`INTERNALS` says why), and the benchmarks and the harness never import the tests.

The import graph is read from the source with ``ast`` (imports inside functions included), so
the test sees what a reader sees, without importing anything. Every module belongs to one
layer of :data:`LAYERS` (docs/DEVELOPING.md) and imports only from its own layer or below.
Private names (``_x``) may cross modules only out of the two bottom layers,
``qanim._kernels`` and ``qanim._validate``, which exist to be shared.
"""

from __future__ import annotations

import ast
import fnmatch
import functools
import sys
from collections.abc import Iterator
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1] / "qanim"
SHARED = {"qanim._kernels", "qanim._validate"}
LAYERS = (
    ("qanim._validate",),
    ("qanim._kernels",),
    ("qanim.euler",),
    ("qanim.quaternion", "qanim.testing", "qanim.channels"),
    ("qanim.interpolate", "qanim.constraints", "qanim.dualquat"),
    ("qanim.joints",),
    ("qanim.skeleton", "qanim.characters", "qanim.motion"),
    ("qanim.bvh", "qanim.data", "qanim.keyframes", "qanim.ik.chain", "qanim.skinning"),
    ("qanim.ik.ccd", "qanim.ik.dls", "qanim.ik.fabrik"),
    ("qanim.ik",),
    ("qanim.viz", "qanim.viz.*"),
    ("qanim.notebooks", "qanim.book.registry", "qanim.book.rendering"),
    ("qanim.figures", "qanim.figures.*", "qanim.exercises", "qanim.exercises.*"),
    ("qanim.book", "qanim.book.site", "qanim.book.handout", "qanim.book.animations",
     "qanim.websocket", "qanim.workfolder"),
    ("qanim", "qanim.__main__"),
)
"""Bottom to top: the array kernels, Euler angles (on arrays: the quaternion's door to them),
the quaternion, the ideas built on it, joints, the skeleton, what moves a skeleton (IK's chain,
its solvers, its entry point), the shared scene pieces, the chapters found by name and the figure
registry, what each chapter shows (its figures and explorer presets) and its checkers, the
book's and the lab's tooling, the package and its CLI."""


def layer(module: str) -> int:
    """The index in :data:`LAYERS` of the layer ``module`` belongs to."""
    found = [
        k for k, names in enumerate(LAYERS) if any(fnmatch.fnmatchcase(module, n) for n in names)
    ]
    assert len(found) == 1, f"{module} belongs to {len(found)} layers: list it in LAYERS once"
    return found[0]

def module_name(path: Path) -> str:
    parts = path.relative_to(ROOT.parent).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


MODULES = {module_name(p): p for p in sorted(ROOT.rglob("*.py"))}


@functools.cache
def syntax(path: Path) -> ast.Module:
    """The parsed source of ``path``, read once for all the checks (they only read it)."""
    return ast.parse(path.read_text(encoding="utf-8"))


def resolve(importer: str, node: ast.ImportFrom) -> str:
    """The absolute module of ``from <module> import ...`` (relative imports resolved)."""
    if not node.level:
        return node.module or ""
    package = importer if MODULES[importer].name == "__init__.py" else importer.rpartition(".")[0]
    base = package.rsplit(".", node.level - 1)[0] if node.level > 1 else package
    return f"{base}.{node.module}" if node.module else base


def imports(importer: str) -> Iterator[tuple[str, str | None, str]]:
    """``(module, name or None, local name)`` for every import of a qanim module."""
    tree = syntax(MODULES[importer])
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            for alias in node.names:
                if alias.name.split(".")[0] == "qanim":
                    yield alias.name, None, alias.asname or alias.name.split(".")[0]
        elif isinstance(node, ast.ImportFrom):
            source = resolve(importer, node)
            if source.split(".")[0] != "qanim":
                continue
            for alias in node.names:
                submodule = f"{source}.{alias.name}"
                if submodule in MODULES:  # ``from qanim import euler`` imports a module
                    yield submodule, None, alias.asname or alias.name
                else:
                    yield source, alias.name, alias.asname or alias.name


@functools.cache
def graph() -> dict[str, set[str]]:
    """Module → the qanim modules it imports (a package's implicit ``__init__`` not counted)."""
    return {m: {target for target, _, _ in imports(m)} - {m} for m in MODULES}


def is_private(name: str) -> bool:
    return name.startswith("_") and not name.startswith("__")


def private_uses(importer: str) -> set[str]:
    """Private names this module takes from another qanim module (outside the shared layers).

    Both ``from m import _x`` and ``imported._x`` (an attribute of an imported module or
    class, e.g. ``euler._check_order`` or ``Quaternion._wrap``) count.
    """
    found, bound = set(), {}
    for source, name, local in imports(importer):
        if source in SHARED:
            continue
        if name is None:
            if is_private(source.rpartition(".")[2]):
                found.add(source)
            bound[local] = source
        elif is_private(name):
            found.add(f"{source}.{name}")
        else:
            bound[local] = name
    tree = syntax(MODULES[importer])
    found |= {f"{name}.{attribute}" for name, attribute in private_attributes(tree, bound)}
    return found


def private_attributes(tree: ast.AST, bound: dict[str, str]) -> Iterator[tuple[str, str]]:
    """``(name, attribute)`` of every ``name._attribute`` read in ``tree`` whose ``name`` is
    an imported name (a key of ``bound``)."""
    for node in ast.walk(tree):
        if (
            isinstance(node, ast.Attribute)
            and isinstance(node.value, ast.Name)
            and node.value.id in bound
            and is_private(node.attr)
        ):
            yield node.value.id, node.attr


def find_cycle(edges: dict[str, set[str]]) -> list[str] | None:
    """One import cycle as a list of modules, or ``None`` (depth-first search)."""
    state: dict[str, int] = {}  # 1 on the current path, 2 finished
    path: list[str] = []

    def visit(m: str) -> list[str] | None:
        state[m] = 1
        path.append(m)
        for n in sorted(edges.get(m, ())):
            if state.get(n) == 1:
                return path[path.index(n) :] + [n]
            if n not in state and (cycle := visit(n)):
                return cycle
        path.pop()
        state[m] = 2
        return None

    for m in sorted(edges):
        if m not in state and (cycle := visit(m)):
            return cycle
    return None


def test_the_parser_sees_every_kind_of_import():
    edges = graph()
    assert "qanim._validate" in edges["qanim._kernels"]  # from qanim._validate import ...
    assert "qanim._kernels" in edges["qanim.quaternion"]  # from qanim import _kernels as ...
    assert "qanim.interpolate" in edges["qanim"]  # the package's own __init__
    assert edges["qanim._validate"] == set()
    assert find_cycle({"a": {"b"}, "b": {"c"}, "c": {"a"}}) == ["a", "b", "c", "a"]
    assert find_cycle({"a": {"b"}, "b": set()}) is None
    assert layer("qanim._validate") < layer("qanim.quaternion") < layer("qanim.viz.scene")
    assert layer("qanim.viz") == layer("qanim.viz.explorer") < layer("qanim.__main__")


@pytest.mark.parametrize(
    ("module", "allowed"), [("qanim._validate", set()), ("qanim._kernels", {"qanim._validate"})]
)
def test_the_kernel_layers_import_only_numpy_the_standard_library_and_validation(module, allowed):
    tree = syntax(MODULES[module])
    roots = {
        (n.module or "") if isinstance(n, ast.ImportFrom) else alias.name
        for n in ast.walk(tree)
        if isinstance(n, ast.Import | ast.ImportFrom)
        for alias in n.names
    }
    outside = {r for r in roots if r.split(".")[0] not in sys.stdlib_module_names | {"numpy"}}
    assert outside == allowed


def test_the_import_graph_has_no_cycle():
    cycle = find_cycle(graph())
    assert cycle is None, "import cycle: " + " → ".join(cycle or [])


@pytest.mark.parametrize("module", sorted(MODULES))
def test_no_private_name_crosses_modules(module):
    found = private_uses(module)
    assert not found, f"{module} uses private names of other modules: {found}"


@pytest.mark.parametrize("module", sorted(MODULES))
def test_every_module_imports_only_from_its_layer_or_below(module):
    above = {t: LAYERS[layer(t)][0] for t in graph()[module] if layer(t) > layer(module)}
    assert not above, f"{module} (layer {LAYERS[layer(module)][0]}) imports upward: {above}"


# ---- the tests and the benchmarks: the public package, or the harness --------------------------

REPOSITORY = ROOT.parent
CLIENTS = {
    str(p.relative_to(REPOSITORY)): p
    for folder in ("tests", "benchmarks", "harness")
    for p in sorted((REPOSITORY / folder).rglob("*.py"))
}
INTERNALS = {  # a private qanim name a test may use, and why the test is about that internal
    "qanim._kernels*": "the one internal door of the quaternion: the kernels' own tests",
    "qanim.exercises.ch[0-9][0-9]._*": "a checker's own references, diagnoses and cases: the "
    "tables check that each diagnosis is reached and each reference is what its chapter derives",
    "qanim.ik._attempt": "one attempt of a solver, wrapped so that every iterate of every "
    "attempt (each restart's start included) is checked to be a pose the joints allow",
    "qanim.bvh._*": "the channel names and the angle distance the parser's properties draw from",
    "qanim.interpolate._d*": "the differentials of exp and log against finite differences",
    "qanim.viz.scene._FONT": "the font pictures' text is drawn in: every glyph of a title "
    "must be in it",
    "qanim.viz.live_scene.LiveScene._actors": "the actors as the live view tracks them, with "
    "the numbers the page knows them by: the tests' mirror of the page is checked against them",
    "qanim.viz.explorer.Explorer._update": "the browser benchmark times an explorer's update "
    "function apart from its views' refreshes",
}
"""Patterns (``fnmatch``) of the private names clients may use. An attribute read on an object
the parser cannot name (an instance: ``view._actors``) is allowed by a pattern that ends in that
very attribute and names the class it belongs to (``qanim.viz.live_scene.LiveScene._actors``)."""

NESTED = (ast.FunctionDef, ast.AsyncFunctionDef, ast.Lambda, ast.ClassDef)
UNNAMED = "*"  # an object the parser cannot name: a local, an argument, a call's result
FOREIGN = "-"  # something imported from outside qanim


def client_imports(path: Path) -> Iterator[tuple[str, int]]:
    """``(module, line)`` of every import in a test, benchmark or harness file."""
    for node in ast.walk(syntax(path)):
        if isinstance(node, ast.Import):
            yield from ((alias.name, node.lineno) for alias in node.names)
        elif isinstance(node, ast.ImportFrom) and not node.level:
            yield node.module or "", node.lineno


def own_nodes(scope: ast.AST) -> Iterator[ast.AST]:
    """The nodes of a module, function or class body outside the scopes nested in it (their
    own nodes, but not what is inside them)."""
    stack = list(ast.iter_child_nodes(scope))
    while stack:
        node = stack.pop()
        yield node
        if not isinstance(node, NESTED):
            stack.extend(ast.iter_child_nodes(node))


def scope_names(scope: ast.AST) -> dict[str, str]:
    """What each name a scope binds stands for (bound anywhere in it, it is local throughout,
    as in Python): a qanim import → the qanim name in full, another import → :data:`FOREIGN`,
    anything else (an argument, an assignment, a definition) → :data:`UNNAMED`."""
    names: dict[str, str] = {}
    if isinstance(scope, ast.FunctionDef | ast.AsyncFunctionDef | ast.Lambda):
        a = scope.args
        names |= {arg.arg: UNNAMED for arg in (*a.posonlyargs, *a.args, *a.kwonlyargs,
                                               a.vararg, a.kwarg) if arg is not None}
    for node in own_nodes(scope):
        if isinstance(node, ast.Import):
            for alias in node.names:
                root = alias.name.split(".")[0]
                full = alias.name if alias.asname else root
                names[alias.asname or root] = full if root == "qanim" else FOREIGN
        elif isinstance(node, ast.ImportFrom):
            qanim = not node.level and (node.module or "").split(".")[0] == "qanim"
            for alias in node.names:
                names[alias.asname or alias.name] = (
                    f"{node.module}.{alias.name}" if qanim else FOREIGN
                )
        elif isinstance(node, ast.Name) and isinstance(node.ctx, ast.Store | ast.Del):
            names.setdefault(node.id, UNNAMED)  # an import in the same scope wins
        elif isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef | ast.ClassDef):
            names.setdefault(node.name, UNNAMED)
        elif isinstance(node, ast.ExceptHandler) and node.name:
            names.setdefault(node.name, UNNAMED)
    return names


def named(node: ast.AST, scopes: list[dict[str, str]]) -> str:
    """What an expression is: a qanim name in full (``qanim.euler.wrap``), :data:`FOREIGN` or
    :data:`UNNAMED`; a name is looked up from the innermost scope out."""
    if isinstance(node, ast.Name):
        return next((s[node.id] for s in reversed(scopes) if node.id in s), UNNAMED)
    if isinstance(node, ast.Attribute):
        owner = named(node.value, scopes)
        return f"{owner}.{node.attr}" if owner not in (UNNAMED, FOREIGN) else owner
    return UNNAMED


def attribute_used(node: ast.AST) -> tuple[ast.AST, str] | None:
    """``(object, attribute)`` of ``x.attribute`` or of ``getattr(x, "attribute")`` (and
    ``hasattr``, ``setattr``, ``delattr``, ``monkeypatch.setattr``)."""
    if isinstance(node, ast.Attribute):
        return node.value, node.attr
    calls = ("getattr", "hasattr", "setattr", "delattr")
    if not isinstance(node, ast.Call) or len(node.args) < 2:
        return None
    function = node.func
    name = function.id if isinstance(function, ast.Name) else getattr(function, "attr", "")
    attribute = node.args[1]
    if name in calls and isinstance(attribute, ast.Constant) and isinstance(attribute.value, str):
        return node.args[0], attribute.value
    return None


def private_reads(
    node: ast.AST, scopes: list[dict[str, str]], qanim_class: bool = False
) -> Iterator[str]:
    """The private attributes used under ``node``: ``qanim.ik._step`` (of a qanim module or
    class), ``*._frames`` (of an object the parser cannot name). A class's ``self._x`` is its
    own, unless the class derives from a qanim class (``qanim_class``); IPython's display
    protocol (``_repr_html_``) is public."""
    for child in ast.iter_child_nodes(node):
        if isinstance(child, ast.ClassDef):
            derives = any(named(b, scopes).startswith("qanim") for b in child.bases)
            yield from private_reads(child, [*scopes, scope_names(child)], derives)
        elif isinstance(child, NESTED):
            yield from private_reads(child, [*scopes, scope_names(child)], qanim_class)
        else:
            used = attribute_used(child)
            if used and is_private(used[1]) and not used[1].startswith("_repr_"):
                target, attribute = used
                own = isinstance(target, ast.Name) and target.id in ("self", "cls")
                owner = named(target, scopes)
                if owner != FOREIGN and (qanim_class or not own):
                    yield f"{owner}.{attribute}"
            yield from private_reads(child, scopes, qanim_class)


@functools.cache
def client_private_uses(path: Path) -> frozenset[str]:
    """The private qanim names a file uses, in full: the ones it imports (``qanim._kernels``,
    ``qanim.ik._stepper``) and private attributes it reads or sets (:func:`private_reads`)."""
    tree = syntax(path)
    found = set(private_reads(tree, [scope_names(tree)]))
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            parts = [alias.name.split(".") for alias in node.names]
            found |= {".".join(p) for p in parts if p[0] == "qanim" and any(map(is_private, p))}
        elif isinstance(node, ast.ImportFrom) and (node.module or "").split(".")[0] == "qanim":
            if any(map(is_private, node.module.split("."))):
                found.add(node.module)
            found |= {f"{node.module}.{a.name}" for a in node.names if is_private(a.name)}
    return frozenset(found)


def explains(pattern: str, name: str) -> bool:
    """Whether an :data:`INTERNALS` pattern covers a private name a client uses."""
    if name.startswith(f"{UNNAMED}."):
        return pattern.rpartition(".")[2] == name[len(UNNAMED) + 1 :]
    return fnmatch.fnmatchcase(name, pattern)


def test_the_client_parser_sees_private_names_in_full(tmp_path):
    path = tmp_path / "client.py"
    path.write_text(
        "import qanim._kernels as k\nimport numpy as np\nfrom qanim import ik\n"
        "from qanim.euler import _order, wrap\nfrom qanim.viz.slider import Slider\n"
        "ik._step(Slider._css, wrap._x, k.f, ik.solve, np._core, getattr(ik, '_jump'))\n"
        "def test(explorer):\n    ik = explorer.widget\n    return ik._frames, explorer._error\n"
        "class Own:\n    def f(self):\n        return self._mine, Own()._made\n"
        "class Derived(Slider):\n    def f(self):\n        return self._pending\n"
    )
    assert client_private_uses(path) == {
        "qanim._kernels", "qanim.euler._order", "qanim.ik._step", "qanim.viz.slider.Slider._css",
        "qanim.euler.wrap._x", "qanim.ik._jump", "*._frames", "*._error", "*._made", "*._pending",
    }
    assert explains("qanim.viz.slider.Slider._pending", "*._pending")
    assert not explains("qanim.viz.slider._*", "*._pending") and not explains("*._x", "*._xy")


@pytest.mark.parametrize("client", sorted(CLIENTS))
def test_tests_and_benchmarks_use_only_public_qanim_names_or_a_named_internal(client):
    unexplained = {
        name
        for name in client_private_uses(CLIENTS[client])
        if not any(explains(pattern, name) for pattern in INTERNALS)
    }
    assert not unexplained, f"{client} uses {unexplained}: the public API, or INTERNALS says why"


def class_attributes(module: str, cls: str) -> set[str]:
    """The attributes a class of a qanim module defines: in its body, or ``self.x = …``."""
    tree = syntax(MODULES[module])
    (body,) = [n for n in ast.walk(tree) if isinstance(n, ast.ClassDef) and n.name == cls]
    found = set()
    for node in ast.walk(body):
        if isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef | ast.ClassDef):
            found.add(node.name)
        elif isinstance(node, ast.Name) and isinstance(node.ctx, ast.Store):
            found.add(node.id)
        elif isinstance(node, ast.Attribute) and isinstance(node.ctx, ast.Store):
            if isinstance(node.value, ast.Name) and node.value.id == "self":
                found.add(node.attr)
    return found


CLASS_INTERNALS = sorted(
    p for p in INTERNALS if p.rpartition(".")[0].rpartition(".")[2][:1].isupper()
)


@pytest.mark.parametrize("pattern", CLASS_INTERNALS)
def test_every_internal_of_a_class_is_one_it_defines(pattern):
    module, cls, attribute = pattern.rsplit(".", 2)
    assert module in MODULES, f"{pattern}: no module {module}"
    defined = class_attributes(module, cls)
    assert any(fnmatch.fnmatchcase(a, attribute) for a in defined), f"{cls} has no {attribute}"


@pytest.mark.parametrize("client", sorted(c for c in CLIENTS if not c.startswith("tests/")))
def test_benchmarks_and_the_harness_do_not_import_the_tests(client):
    imported = client_imports(CLIENTS[client])
    from_tests = [(m, line) for m, line in imported if m.split(".")[0] == "tests"]
    assert not from_tests, f"{client} imports from tests/ (use harness/): {from_tests}"


def test_every_named_internal_is_still_used():
    used = set().union(*(client_private_uses(p) for p in CLIENTS.values()))
    idle = {p for p in INTERNALS if not any(explains(p, n) for n in used)}
    assert not idle, f"INTERNALS names internals no test uses: {idle}"
