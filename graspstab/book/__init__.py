"""What only the book and the course need: tables, drawings, explorable figures, exercises, grading.

``report`` (a grasp's fingers as a table; pandas, ``graspstab[tables]``), ``drawing`` (the grasp
and its motions drawn from the model, the paper's lost Figures 1-4) and ``animation`` (a
motion as frames and GIFs; both matplotlib, ``graspstab[plot]``), ``explore`` (the explorable
companions of the figures and the Sphinx extension that ships BokehJS; ``graspstab[explore]``),
``exercises`` (the exercises and their checkers, re-exported as ``graspstab.exercises``: the
one source of the exercises chapter and the student notebooks), ``grading`` (the Otter master
notebooks, release and grade) and ``sandbox`` (each submission run in a process of its own,
limited and, where bubblewrap works, isolated; both ``graspstab[course]``); ``assignments/``
holds the master notebooks without solutions.  The scripts that write the chapters and the
masters from these are the book's own (``python -m book.make_exercises``,
``python -m book.make_assignments``), not part of the package.  Only ``graspstab.exercises``
and the command line import from this folder.
"""
