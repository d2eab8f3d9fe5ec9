"""The lecture figures, one module per chapter: ``chNN`` registers the figures chapter NN
shows (:func:`qanim.book.registry.register`), and the chapter's notebook calls the same
functions with its own data; ``curves`` is a line plot several of them share. The registry
finds the chapter modules by name (:func:`qanim.notebooks.chapter_modules`).
"""
