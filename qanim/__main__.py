"""Command line for instructors.

python -m qanim figures [--out DIR] [--format png svg pdf] [--chapter N ...] [--only NAME ...]
                        [--dpi N] [--size WxH] [--style book|slides] [--list]
                                                          lecture figures, with an index
python -m qanim animation slerp OUT.gif [--frames N]      an animation (GIF or MP4)
python -m qanim animation CLIP.bvh OUT.mp4 [--fps 30]     a BVH file's motion (GIF or MP4)
python -m qanim book [--chapters DIR] [--chapter N ...] [--out DIR] [--no-solutions]
                                                          the book as an offline website
python -m qanim handout [--chapter N ...] [--out DIR]     student and instructor notebooks
python -m qanim lab [FOLDER] [--work DIR] [JupyterLab options]
                                                          the book in JupyterLab (for students),
                                                          on their own copies (qanim.workfolder)

A wrong argument (an unknown name or format, a number past its stated limit, an output
path that cannot be written, a malformed BVH file or notebook, MP4 without imageio-ffmpeg)
exits with status 2 and one line on stderr, before any work starts; a failure while running
(e.g. a chapter that fails to execute) exits with status 1 and one line.
"""

from __future__ import annotations

import argparse
import sys
import tempfile
from pathlib import Path
from typing import NoReturn

from qanim import notebooks
from qanim.book import FORMATS, STYLES, animations, build, render, select, write_handouts
from qanim.book.registry import MAX_DPI, MAX_PIXELS, MAX_SIDE, check_size


class _Parser(argparse.ArgumentParser):
    """An argument parser whose errors are one line on stderr (status 2), no usage block."""

    def error(self, message: str) -> NoReturn:
        self.exit(2, f"{self.prog}: error: {' '.join(message.split())} (see --help)\n")


_CHAPTERS_HELP = "folder of NN-*.ipynb (default: a clone's chapters/, or the wheel's copy)"


def _frame_count(text: str) -> int:
    """``--frames``: an integer from 1 to ``animations.MAX_FRAMES``."""
    try:
        frames = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected an integer, got {text!r}") from None
    if not 1 <= frames <= animations.MAX_FRAMES:
        raise argparse.ArgumentTypeError(
            f"expected 1 to {animations.MAX_FRAMES} frames, got {frames}"
        )
    return frames


def _animation_name(text: str) -> str:
    """An animation's name, or the path of an existing ``.bvh`` file."""
    if text in animations.ANIMATIONS:
        return text
    if text.lower().endswith(".bvh"):
        if not Path(text).is_file():
            raise argparse.ArgumentTypeError(f"no BVH file {text!r}")
        return text
    raise argparse.ArgumentTypeError(
        f"invalid choice: {text!r} (choose from {', '.join(animations.ANIMATIONS)} or a .bvh file)"
    )


def _frame_rate(text: str) -> int:
    """``--fps``: an integer from 1 to 1000."""
    try:
        fps = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected an integer, got {text!r}") from None
    if not 1 <= fps <= 1000:
        raise argparse.ArgumentTypeError(f"expected 1 to 1000 frames per second, got {fps}")
    return fps


def _size(text: str) -> tuple[int, int]:
    """``--size``: ``WxH`` in pixels, e.g. ``1600x900``, within the limits of
    :func:`qanim.book.registry.check_size`."""
    width, x, height = text.lower().partition("x")
    if not (x and width.isdigit() and height.isdigit()):
        raise argparse.ArgumentTypeError(f"expected WIDTHxHEIGHT in pixels, got {text!r}")
    try:
        check_size(1, (int(width), int(height)))
    except ValueError as error:
        raise argparse.ArgumentTypeError(str(error)) from None
    return int(width), int(height)


def _dpi(text: str) -> int:
    """``--dpi``: an integer from 1 to ``MAX_DPI``."""
    if not text.isdigit() or not 1 <= int(text) <= MAX_DPI:
        raise argparse.ArgumentTypeError(f"expected an integer from 1 to {MAX_DPI}, got {text!r}")
    return int(text)


def _chapter(text: str) -> int:
    """``--chapter``: a chapter number (``4`` or ``04``)."""
    if not text.isdigit():
        raise argparse.ArgumentTypeError(f"expected a chapter number, got {text!r}")
    return int(text)


def _check_folder(parser: argparse.ArgumentParser, folder: Path, create: bool) -> None:
    """``parser.error`` unless files can be written into ``folder`` (made if ``create``)."""
    try:
        if create:
            folder.mkdir(parents=True, exist_ok=True)
        with tempfile.TemporaryFile(dir=folder):
            pass
    except OSError as error:
        parser.error(f"cannot write into {str(folder)!r}: {error.strerror or error}")


def _parser() -> tuple[argparse.ArgumentParser, dict[str, argparse.ArgumentParser]]:
    parser = _Parser(
        prog="python -m qanim",
        description=__doc__,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    commands = parser.add_subparsers(dest="command", required=True)
    figures = commands.add_parser(
        "figures",
        help="render the chapters' lecture figures",
        description="Render the chapters' lecture figures (all, or those picked with "
        "--chapter and --only) and write an index (index.md, index.html) with their "
        "captions. 2D figures are vectors in SVG and PDF; 3D scenes are PNG images "
        "(embedded in SVG and PDF). Offline and deterministic.",
    )
    figures.add_argument(
        "--out", default="figures", metavar="DIR", help="output folder (default: %(default)s)"
    )
    figures.add_argument(
        "--format", nargs="+", default=["png"], choices=FORMATS, help="one or more (default: png)"
    )
    figures.add_argument(
        "--chapter",
        nargs="+",
        type=_chapter,
        default=[],
        metavar="N",
        help="these chapters' figures",
    )
    figures.add_argument(
        "--only", nargs="+", default=[], metavar="NAME", help="these figures (see --list)"
    )
    figures.add_argument(
        "--dpi",
        type=_dpi,
        default=110,
        help=f"pixels per inch, 1 to {MAX_DPI} (default: %(default)s)",
    )
    figures.add_argument(
        "--size",
        type=_size,
        default=None,
        metavar="WxH",
        help=f"size in pixels, at most {MAX_SIDE} a side and {MAX_PIXELS:,} in all (e.g. "
        f"{MAX_SIDE}x{MAX_PIXELS // MAX_SIDE}) (default: each figure's own)",
    )
    figures.add_argument(
        "--style",
        choices=list(STYLES),
        default="book",
        help="book, or slides: large type and thick lines for a projector (2D figures; "
        "for 3D scenes use --size) (default: book)",
    )
    figures.add_argument(
        "--list", action="store_true", help="list the figures (name, chapter, caption) and stop"
    )
    animation = commands.add_parser("animation", help="render an animation to .gif or .mp4")
    animation.add_argument(
        "name", type=_animation_name, help=f"{', '.join(animations.ANIMATIONS)} or a .bvh file"
    )
    animation.add_argument("path", help=f"output file ({' or '.join(animations.FORMATS)})")
    animation.add_argument(
        "--frames",
        type=_frame_count,
        default=48,
        help=f"1 to {animations.MAX_FRAMES} (default: %(default)s)",
    )
    animation.add_argument(
        "--fps",
        type=_frame_rate,
        default=None,
        help=f"frames per second, 1 to 1000 (default: 24; BVH 30); a BVH clip makes at most "
        f"{animations.MAX_FRAMES} frames (held in memory): a long clip needs a lower --fps",
    )
    book = commands.add_parser(
        "book",
        help="build the book as an offline website",
        description="Execute the chapters (cached: a rebuild re-runs only changed chapters) "
        "and build a website with Sphinx, myst-nb and sphinx-book-theme: table of contents, "
        "navigation, search, math typeset offline. Open OUT/index.html, or serve OUT.",
    )
    book.add_argument("--chapters", default=None, metavar="DIR", help=_CHAPTERS_HELP)
    book.add_argument(
        "--chapter", nargs="+", type=_chapter, default=[], metavar="N", help="these chapters"
    )
    book.add_argument("--out", default="book", metavar="DIR", help="output (default: %(default)s)")
    book.add_argument(
        "--no-solutions", action="store_true", help="leave out the reference solutions"
    )
    handout = commands.add_parser(
        "handout",
        help="write student notebooks (no solutions) and instructor notebooks",
        description="Write OUT/student/NN-*.ipynb without the hidden reference solutions (the "
        "checkers then say 'Not yet solved') and OUT/instructor/NN-*.ipynb with them.",
    )
    handout.add_argument(
        "--chapter", nargs="+", type=_chapter, default=[], metavar="N", help="these chapters"
    )
    handout.add_argument(
        "--out", default="handouts", metavar="DIR", help="output (default: %(default)s)"
    )
    handout.add_argument("--chapters", default=None, metavar="DIR", help=_CHAPTERS_HELP)
    lab = commands.add_parser(
        "lab",
        help="open the book in JupyterLab",
        description="Start JupyterLab on your working copies of the chapters (or on FOLDER "
        "itself), its kernel websockets with TCP_NODELAY (qanim.websocket: an explorer's "
        "updates reach the page without a 40-ms hold). The working folder is made on first "
        "run by copying the book's chapters; at each start a chapter the book has corrected "
        "replaces your copy if you have not edited it, or is put beside it as "
        "NN-topic.new.ipynb. Other options go to JupyterLab, e.g. --no-browser --port=8890.",
    )
    lab.add_argument(
        "folder", nargs="?", default=None, help="open this folder itself (no copies made)"
    )
    lab.add_argument(
        "--work",
        default=None,
        metavar="DIR",
        help="the working folder (default: $QANIM_WORK, else ~/qanim-work)",
    )
    return parser, {
        "figures": figures, "animation": animation, "book": book, "handout": handout, "lab": lab
    }


def _figures(args: argparse.Namespace, parser: argparse.ArgumentParser) -> list[Path]:
    """The ``figures`` command: check the choice, then list or render."""
    try:
        chosen = select(args.chapter, args.only)
    except ValueError as error:
        parser.error(str(error))
    if args.list:
        for entry in chosen:
            print(f"{entry.chapter:02d}  {entry.name:24s}  {entry.caption}")
        return []
    _check_folder(parser, Path(args.out), create=True)
    options = {"dpi": args.dpi, "size": args.size, "style": args.style}
    return render(chosen, args.out, tuple(dict.fromkeys(args.format)), **options)


def _lab(args: argparse.Namespace, parser: argparse.ArgumentParser, options: list[str]) -> None:
    """The ``lab`` command: JupyterLab on FOLDER, or on the student's working copies."""
    from qanim import websocket, workfolder

    given = [o for o in options if o.split("=")[0] in ("--chapters", "--chapter", "--out")]
    if given:  # the book's and handout's options: JupyterLab refuses them with a page of usage
        parser.error(f"lab takes no {given[0].split('=')[0]}: python -m qanim lab [FOLDER]")
    if args.folder is not None:
        folder = Path(args.folder)
        if not folder.is_dir():
            parser.error(f"expected a folder to open, got {str(folder)!r}")
    else:
        folder = Path(args.work).expanduser() if args.work else workfolder.default_folder()
        if folder.exists() and not folder.is_dir():
            parser.error(f"expected a working folder, got the file {str(folder)!r}")
        try:
            said = workfolder.sync(folder)
        except (OSError, ValueError) as error:
            parser.error(f"cannot prepare the working folder {str(folder)!r}: {error}")
        for line in said:
            print(line)
        print(f"your copies of the chapters: {folder} (the book's own stay untouched)")
    websocket.lab([str(folder), *options])


def _mp4_writer(parser: argparse.ArgumentParser) -> None:
    """``parser.error`` unless imageio-ffmpeg, which writes MP4, is installed."""
    from qanim.viz.player import require_ffmpeg

    try:
        require_ffmpeg()
    except RuntimeError as error:
        parser.error(str(error))


def _bvh_animation(args: argparse.Namespace, parser: argparse.ArgumentParser, path: Path) -> Path:
    """The ``animation`` command on a BVH file: read and checked (``parser.error``), then
    rendered by the player's :func:`~qanim.viz.player.export`."""
    from qanim import bvh
    from qanim.viz.player import check_export, export

    fps = args.fps or 30
    try:
        motion = bvh.load(args.name)
        check_export(motion, path, fps, (480, 360), limit=animations.MAX_FRAMES)
    except (OSError, ValueError, RuntimeError) as error:
        parser.error(f"{args.name}: {error}")
    return export(motion, path, fps=fps, size=(480, 360))


def _run(args: argparse.Namespace, parser: argparse.ArgumentParser) -> list[Path]:
    """Check the paths of a parsed command line (``parser.error``), then run the command."""
    if args.command == "figures":
        return _figures(args, parser)
    if args.command == "animation":
        path = Path(args.path)
        if path.suffix not in animations.FORMATS:
            parser.error(
                f"expected a {' or '.join(animations.FORMATS)} file name, got {path.name!r}"
            )
        if path.is_dir():
            parser.error(f"{args.path!r} is a folder: expected a file name")
        _check_folder(parser, path.parent, create=False)
        if args.name.lower().endswith(".bvh"):
            return [_bvh_animation(args, parser, path)]
        if path.suffix == ".mp4":
            _mp4_writer(parser)
        fps = {} if args.fps is None else {"fps": args.fps}
        return [animations.write(args.name, path, frames=args.frames, **fps)]
    try:
        chapters = notebooks.find_chapters(args.chapters)
    except FileNotFoundError as error:
        parser.error(str(error))
    try:
        for source in notebooks.choose(notebooks.chapter_sources(chapters), args.chapter):
            notebooks.read_notebook(source)
    except (OSError, ValueError) as error:
        parser.error(str(error))
    _check_folder(parser, Path(args.out), create=True)
    if args.command == "handout":
        return write_handouts(chapters, args.out, args.chapter)
    return build(args.out, chapters, not args.no_solutions, args.chapter)


def main(argv: list[str] | None = None) -> None:
    """Parse the command line and run the command."""
    parser, commands = _parser()
    args, options = parser.parse_known_args(argv)
    command = commands[args.command]
    if args.command == "lab":  # its other options are JupyterLab's
        _lab(args, command, options)
        return
    if options:
        command.error(f"unrecognized arguments: {' '.join(options)}")
    try:
        written = _run(args, command)
    except (ImportError, RuntimeError, OSError, ValueError) as error:  # one line, status 1
        command.exit(1, f"{command.prog}: {' '.join(str(error).split())}\n")
    for path in written:
        print(path)


if __name__ == "__main__":
    main(sys.argv[1:])
