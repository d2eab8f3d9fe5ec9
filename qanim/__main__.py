"""Command line: ``python -m qanim figures [OUT_DIR] [--format png svg pdf]``."""

from __future__ import annotations

import argparse

from qanim.figures import FIGURES, render_all


def main(argv: list[str] | None = None) -> None:
    """Parse the command line and render the requested figures."""
    parser = argparse.ArgumentParser(prog="python -m qanim", description=__doc__)
    commands = parser.add_subparsers(dest="command", required=True)
    figures = commands.add_parser(
        "figures", help=f"render the book's figures ({', '.join(FIGURES)})"
    )
    figures.add_argument("out_dir", nargs="?", default="figures")
    figures.add_argument("--format", nargs="+", default=["png"], choices=["png", "svg", "pdf"])
    args = parser.parse_args(argv)
    for path in render_all(args.out_dir, tuple(args.format)):
        print(path)


if __name__ == "__main__":
    main()
