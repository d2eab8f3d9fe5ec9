"""The static HTML book: every chapter executed and exported (``python -m qanim book``).

Each explorer shows its static view (the HTML fallback it carries), because the widget
state is not stored; the pages need no kernel and no network.
"""

from __future__ import annotations

import html
import time
from pathlib import Path

CHAPTERS = Path(__file__).resolve().parent.parent / "chapters"


def build(out_dir: str | Path, chapters: str | Path = CHAPTERS, timeout: int = 600) -> list[Path]:
    """Execute each ``NN-*.ipynb`` in ``chapters`` and write ``NN-*.html`` and an index."""
    import nbformat
    from nbconvert import HTMLExporter
    from nbconvert.preprocessors import ExecutePreprocessor

    sources = sorted(Path(chapters).glob("[0-9][0-9]-*.ipynb"))
    if not sources:
        raise FileNotFoundError(f"no chapters (NN-*.ipynb) found in {chapters}")
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    executor = ExecutePreprocessor(timeout=timeout, store_widget_state=False)
    pages = []
    for k, source in enumerate(sources, 1):
        start = time.perf_counter()
        notebook = nbformat.read(source, as_version=4)
        executor.preprocess(notebook, {"metadata": {"path": str(source.parent)}})
        body, _ = HTMLExporter().from_notebook_node(notebook)
        page = out / f"{source.stem}.html"
        page.write_text(body, encoding="utf-8")
        pages.append(page)
        print(f"[{k}/{len(sources)}] {page} ({time.perf_counter() - start:.1f} s)", flush=True)
    links = "".join(f'<li><a href="{p.name}">{html.escape(p.stem)}</a></li>' for p in pages)
    index = out / "index.html"
    index.write_text(f"<!doctype html><title>qanim</title><h1>qanim</h1><ol>{links}</ol>", "utf-8")
    return [index, *pages]
