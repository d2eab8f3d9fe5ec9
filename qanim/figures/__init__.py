"""What each chapter shows, one module per chapter: ``chNN`` registers the figures chapter NN
shows (:func:`qanim.book.registry.register`) and holds its explorer presets (the scenes,
controls and layout around the formula a chapter cell keeps, so the cell reads like the idea);
the chapter's notebook calls the same functions with its own data. A preset two chapters use
lives in the first one's module. ``curves`` is a line plot several of them share. The registry
finds the chapter modules by name (:func:`qanim.notebooks.chapter_modules`); the shared scene
pieces they build on are in :mod:`qanim.viz`.
"""
