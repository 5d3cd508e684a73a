"""The scripts that build the book from the package, run from the top of the checkout with ``python -m``.

    python -m book.make_exercises     # the exercises chapter and the student notebooks
    python -m book.make_assignments   # the Otter master notebooks, with and without solutions
    python -m book.execute [NAME ...] # re-execute notebooks in place (also: python book/execute.py)
    python -m book.student_edition    # the student edition, built without solutions

``solutions`` holds the exercises' worked solutions, which the installed package does not.
None of this is installed (pyproject.toml packages ``graspstab*`` alone); the chapters themselves
are the notebooks beside these files, which jupyter-book builds (a ``.py`` file is never a page).
"""
