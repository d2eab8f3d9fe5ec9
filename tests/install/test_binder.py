"""The repo2docker configuration in ``binder/``: as much of a Binder build as this machine runs.

There is no container engine here, so the image itself is never built (docs/DEVELOPING.md).
What is checked instead:

- the files follow repo2docker's rules (a local path in ``requirements.txt``, a Python in
  ``runtime.txt`` that pyproject.toml allows and these tests run on, an executable
  ``postBuild`` that stops on errors) and the README's badge opens the chapters;
- every Debian package in ``apt.txt`` exists (``apt-cache policy``), each provides a library
  that a headless render really loads, and together with their dependencies they provide
  every system library the render maps (``/proc/<pid>/maps`` of a rendering process,
  ``dpkg -S``, ``apt-cache depends --recurse``);
- the build steps, in repo2docker's order, in a clean copy of the repository: a fresh virtual
  environment, ``pip install -r binder/requirements.txt``, ``bash binder/postBuild`` with a
  fresh HOME, then every chapter's imports and nbval on two chapters that render 3D views.

The fresh environment is slow (about a minute with pip's cache, longer without) but bounded:
two chapters, not eight — the rest of the suite already runs every chapter with nbval.
"""

from __future__ import annotations

import json
import os
import re
import shutil
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
BINDER = ROOT / "binder"
# Two quick chapters with 3D explorers (chapter 05's S³ view and chapter 04's plane);
# benchmarks/bench_memory.py prints every chapter's run time.
NBVAL_CHAPTERS = ("04-quaternion-algebra.ipynb", "05-rotating-with-quaternions.ipynb")


def project(key: str) -> str:
    """A string field of pyproject.toml's [project] table (tomllib is Python ≥ 3.11 only)."""
    text = (ROOT / "pyproject.toml").read_text()
    return re.search(rf'^{re.escape(key)} = "([^"]*)"', text, re.MULTILINE).group(1)


def listed(name: str) -> list[str]:
    """The non-comment lines of a binder/ file."""
    lines = (line.split("#", 1)[0].strip() for line in (BINDER / name).read_text().splitlines())
    return [line for line in lines if line]


def need(tool: str) -> None:
    """Skip without ``tool``, except in CI (root, with apt), where the check must run."""
    if shutil.which(tool) is None:
        if os.environ.get("CI"):
            pytest.fail(f"{tool} is missing in CI: the Debian package checks must run there")
        pytest.skip(f"{tool} is not installed (not a Debian/Ubuntu machine)")


def run(command: list[str], **kwargs) -> subprocess.CompletedProcess:
    """Run a command, failing the test with its output when it fails."""
    result = subprocess.run(command, capture_output=True, text=True, **kwargs)
    if result.returncode:
        pytest.fail(f"{' '.join(command)} exited {result.returncode}:\n"
                    f"{result.stdout[-3000:]}\n{result.stderr[-3000:]}")
    return result


# --- the configuration files -------------------------------------------------------------

def test_requirements_install_this_repository() -> None:
    """A local path makes repo2docker copy the repository first; pip runs from its root."""
    assert listed("requirements.txt") == ["-e ."]
    assert not (ROOT / ".binder").exists(), "repo2docker refuses both binder/ and .binder/"
    assert project("name") == "qanim"


def test_runtime_is_a_python_the_package_allows_and_the_tests_run_on() -> None:
    (runtime,) = listed("runtime.txt")
    version = tuple(int(part) for part in re.fullmatch(r"python-(\d+)\.(\d+)", runtime).groups())
    requires = project("requires-python")
    minimum = tuple(int(part) for part in re.fullmatch(r">=(\d+)\.(\d+)", requires).groups())
    assert version >= minimum, f"{runtime} is older than requires-python {requires}"
    if version != sys.version_info[:2]:
        mismatch = (f"binder/runtime.txt pins {runtime} but these tests run on Python "
                    f"{sys.version_info.major}.{sys.version_info.minor}, so the fresh-"
                    "environment tests below do not test Binder's Python")
        if os.environ.get("CI"):
            pytest.fail(mismatch)
        pytest.skip(mismatch)


def test_postbuild_is_an_executable_bash_script_that_stops_on_errors() -> None:
    script = BINDER / "postBuild"
    assert os.access(script, os.X_OK), "repo2docker runs ./binder/postBuild"
    first, *rest = script.read_text().splitlines()
    assert first == "#!/bin/bash"
    assert "set -euo pipefail" in rest, "repo2docker does not stop a build on a failing line"


def test_readme_badge_opens_jupyterlab_on_the_chapters() -> None:
    readme = (ROOT / "README.md").read_text()
    badge = re.search(r"\[!\[Launch on Binder\]\(https://mybinder\.org/badge_logo\.svg\)\]"
                      r"\((https://mybinder\.org/v2/gh/[^)]+)\)", readme)
    assert badge, "the README has no 'Launch on Binder' badge"
    url = badge.group(1)
    assert url.endswith("?urlpath=lab/tree/chapters"), url
    assert (ROOT / "chapters").is_dir()


def code_block(readme: str, language: str) -> list[str]:
    """The command lines of the README's first ``language`` code block."""
    block = re.search(rf"```{language}\n(.*?)```", readme, re.DOTALL).group(1)
    return [line for line in block.splitlines() if line and not line.startswith("#")]


def test_readme_windows_commands_are_the_posix_ones() -> None:
    """Same two commands: ``py`` for ``python3``, ``.venv\\Scripts\\`` for ``.venv/bin/``."""
    readme = (ROOT / "README.md").read_text()
    posix = code_block(readme, "bash")
    assert len(posix) == 2 and "python3 -m venv .venv && " in posix[0]
    cmd = [line.replace("python3 -m", "py -m").replace(".venv/bin/", ".venv/Scripts/")
           .replace("/", "\\") for line in posix]
    assert code_block(readme, "bat") == cmd
    powershell = [line.replace(".venv\\Scripts", ".\\.venv\\Scripts") for line in cmd]
    assert code_block(readme, "powershell") == powershell


# --- the Debian packages -----------------------------------------------------------------

def test_every_apt_package_has_a_candidate() -> None:
    need("apt-cache")
    packages = listed("apt.txt")
    assert packages, "binder/apt.txt names no package"
    for package in packages:
        policy = run(["apt-cache", "policy", package]).stdout
        candidate = re.search(r"Candidate: (\S+)", policy)
        assert candidate and candidate.group(1) != "(none)", (
            f"apt-cache has no candidate for {package!r} (run apt-get update?):\n{policy}"
        )


RENDER_PROBE = textwrap.dedent("""
    import json
    from pathlib import Path

    from qanim.viz.scene import Scene

    def system_libraries():
        maps = Path("/proc/self/maps").read_text().splitlines()
        paths = {line.split(maxsplit=5)[-1] for line in maps if ".so" in line}
        return {p for p in paths if p.startswith(("/usr/lib", "/lib"))}

    before = system_libraries()
    scene = Scene((160, 120))
    scene.add_airplane()
    colours = len({tuple(p) for p in scene.image().reshape(-1, 3)})
    loaded = sorted(system_libraries() - before)  # before close(): it unloads the driver
    scene.close()
    print(json.dumps({"colours": colours, "loaded": loaded}))
""")


def owners(paths: list[str]) -> dict[str, str]:
    """The Debian package of each file (``dpkg -S``), trying both sides of the /usr merge."""
    result = {}
    for path in paths:
        real = os.path.realpath(path)
        for candidate in {path, real, re.sub(r"^/usr/lib/", "/lib/", real)}:
            found = subprocess.run(["dpkg", "-S", candidate], capture_output=True, text=True)
            if found.returncode == 0:
                result[path] = found.stdout.split(":", 1)[0]
                break
    return result


def depends_closure(packages: list[str]) -> set[str]:
    """The packages apt installs for ``packages``: hard dependencies, recursively."""
    exclude = ["--no-recommends", "--no-suggests", "--no-conflicts", "--no-breaks",
               "--no-replaces", "--no-enhances"]
    tree = run(["apt-cache", "depends", "--recurse", *exclude, *packages]).stdout
    return {line.split(":")[0] for line in tree.splitlines() if line and not line[0].isspace()}


def test_apt_packages_are_what_a_headless_render_loads() -> None:
    """Each package named provides a library the render loads; with their dependencies they
    provide every system library that appears in the process's map when a frame renders."""
    need("apt-cache")
    need("dpkg")
    headless = {key: value for key, value in os.environ.items()  # as in a container
                if key not in ("DISPLAY", "WAYLAND_DISPLAY")}
    probe = run([sys.executable, "-c", RENDER_PROBE], env={**headless, "PYTHONPATH": str(ROOT)})
    report = json.loads(probe.stdout.splitlines()[-1])
    assert report["colours"] > 20, f"the probe frame has {report['colours']} colours"
    loaded = report["loaded"]
    package_of = owners(loaded)
    assert set(package_of) == set(loaded), f"owned by no package: {set(loaded) - set(package_of)}"
    named = listed("apt.txt")
    direct = set(package_of.values())
    print(f"the render loaded {len(loaded)} system libraries from {len(direct)} packages")
    for package in named:
        assert package in direct, f"{package} provides nothing the render loads"
    missing = direct - depends_closure(named)
    assert not missing, f"loaded, but not installed by binder/apt.txt: {sorted(missing)}"


# --- the build steps in a clean copy -----------------------------------------------------

def clean_copy(destination: Path) -> None:
    """The repository's files (tracked, or new and not ignored) as a fresh clone has them."""
    files = run(["git", "ls-files", "-z", "--cached", "--others", "--exclude-standard"],
                cwd=ROOT).stdout.split("\0")
    for name in filter(None, files):
        source = ROOT / name
        if source.is_file():
            (destination / name).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(source, destination / name)


@pytest.fixture(scope="module")
def image(tmp_path_factory: pytest.TempPathFactory) -> dict[str, object]:
    """repo2docker's steps, here: copy, fresh venv, requirements, postBuild (fresh HOME)."""
    if not sys.platform.startswith("linux"):
        pytest.skip("repo2docker builds Linux images: its build steps are rehearsed on Linux")
    if shutil.which("git") is None or not (ROOT / ".git").exists():
        pytest.skip("needs a git checkout to make a clean copy")
    repo, home = tmp_path_factory.mktemp("repo"), tmp_path_factory.mktemp("home")
    clean_copy(repo)
    base_python = getattr(sys, "_base_executable", sys.executable)
    run([base_python, "-m", "venv", str(repo / ".venv")])
    bin_dir = repo / ".venv" / "bin"
    # as in the image: no display, and byte code written (the first process to import a module
    # compiles it once, for the others)
    outside = ("PYTHONPATH", "VIRTUAL_ENV", "PYTHONHOME", "DISPLAY", "WAYLAND_DISPLAY",
               "PYTHONDONTWRITEBYTECODE")
    env = {key: value for key, value in os.environ.items() if key not in outside}
    env["PATH"] = f"{bin_dir}{os.pathsep}{env.get('PATH', '')}"
    # --no-compile: no byte-compiling of every installed module (kernels compile what they use).
    pip = [str(bin_dir / "pip"), "install", "-q", "--no-compile", "--disable-pip-version-check"]
    run([*pip, "-r", "binder/requirements.txt"], cwd=repo, env=env)  # pip's cache: real HOME
    student = {**env, "HOME": str(home)}
    post_build = run(["bash", "binder/postBuild"], cwd=repo, env=student)
    return {"repo": repo, "home": home, "env": student, "pip": pip, "postBuild": post_build}


def test_postbuild_renders_and_caches_fonts_in_a_clean_copy(image: dict[str, object]) -> None:
    assert "postBuild: rendered a 160x120 frame" in image["postBuild"].stdout
    assert list((image["home"] / ".cache" / "matplotlib").glob("fontlist-*.json"))


def test_the_image_server_opens_kernel_websockets_without_nagle(image: dict[str, object]) -> None:
    """postBuild configures the server repo2docker starts as ``python -m qanim lab`` does."""
    code = ("from jupyter_server.serverapp import ServerApp\n"
            "app = ServerApp()\napp.load_config_file()\n"
            "print(app.kernel_websocket_connection_class.__module__,"
            " app.kernel_websocket_connection_class.__name__)")
    python = str(image["repo"] / ".venv" / "bin" / "python")
    shown = run([python, "-c", code], cwd=image["home"], env=image["env"]).stdout.split()
    assert shown == ["qanim.websocket", "NoDelayConnection"]


def test_every_chapter_import_resolves_in_the_fresh_environment(image: dict[str, object]) -> None:
    """In the fresh environment every import of every chapter (all eight) resolves."""
    modules = set()
    for chapter in sorted((image["repo"] / "chapters").glob("*.ipynb")):
        for cell in json.loads(chapter.read_text())["cells"]:
            if cell["cell_type"] == "code":
                source = "".join(cell["source"])
                modules |= set(re.findall(r"^(?:from|import) ([\w.]+)", source, re.MULTILINE))
    assert "qanim" in {name.split(".")[0] for name in modules}
    code = "import importlib, sys\nfor m in sys.argv[1:]: importlib.import_module(m)"
    python = str(image["repo"] / ".venv" / "bin" / "python")
    run([python, "-c", code, *sorted(modules)], cwd=image["home"], env=image["env"])


def test_chapters_pass_nbval_in_the_fresh_environment(image: dict[str, object]) -> None:
    repo, env = image["repo"], image["env"]
    # pytest-xdist: pyproject's addopts run the chapters in parallel (-n auto)
    tools = ["pytest", "nbval", "pytest-xdist"]
    run([*image["pip"], *tools], cwd=repo, env={**env, "HOME": os.environ["HOME"]})
    chapters = [f"chapters/{name}" for name in NBVAL_CHAPTERS]
    result = run([str(repo / ".venv" / "bin" / "python"), "-m", "pytest", "-q", *chapters],
                 cwd=repo, env=env)
    assert re.search(r"\b\d+ passed\b", result.stdout) and " failed" not in result.stdout
