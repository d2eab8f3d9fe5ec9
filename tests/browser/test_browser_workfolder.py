"""``python -m qanim lab`` in a real browser: a student runs and saves a chapter, and the
book's own ``chapters/`` stays as it was (their copy, in the working folder, has the outputs).
"""

from __future__ import annotations

import hashlib

import pytest

from harness.browser import CHAPTERS, REASON, Page, jupyter_lab

pytestmark = [pytest.mark.browser, pytest.mark.skipif(bool(REASON), reason=REASON)]


def digests() -> dict[str, str]:
    return {p.name: hashlib.sha256(p.read_bytes()).hexdigest() for p in CHAPTERS}


def test_running_and_saving_a_chapter_leaves_the_book_untouched(browser, tmp_path):
    before = digests()
    chapter = next(p for p in CHAPTERS if p.name.startswith("04-"))
    with jupyter_lab(tmp_path / "home", work=True) as (url, work):
        assert (work / chapter.name).read_bytes() == chapter.read_bytes(), "copied as it is"
        view = Page(browser, (url, work), work / chapter.name)
        try:
            saved = view.run_all()
        finally:
            view.close()
    assert any(cell["outputs"] for cell in saved["cells"]), "the student's copy has the outputs"
    assert digests() == before, "the book's chapters/ was written"
