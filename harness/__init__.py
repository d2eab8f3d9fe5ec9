"""Tools that the tests and the benchmarks share (not part of the ``qanim`` package).

:mod:`harness.browser` starts JupyterLab and Debian's Chromium and drives the chapters in them.
Found from the repository's root: pytest puts it on ``sys.path`` (the rootdir of ``tests/``),
the benchmarks insert it themselves.
"""
