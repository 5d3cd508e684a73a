"""Write the Otter master notebooks of the course assignments from graspstab.exercises (the one source).

    python book/make_assignments.py

One assignment per part of the book (the captions of _toc.yml) that has exercises:
book/assignments/<part>.ipynb, e.g. the_paper.ipynb, with one question per exercise
of that part, in the book's order (graspstab.book.grading.master_notebook says what a
question holds).  `otter assign book/assignments/the_paper.ipynb DIR` then writes the
student notebook and the autograder zip; `python -m graspstab grade SUBMISSIONS_DIR
--out scores.csv` grades a folder of submissions.  Each master notebook is stored
executed with its solutions (book/execute.py), so nbval shows that every test cell
passes on the model answers.  Nothing here is edited by hand:
change graspstab/book/exercises.py (points included) and run this again
(tests/test_grading.py fails when the two are out of step).
"""

from __future__ import annotations

import importlib.util
import re
import sys
from pathlib import Path

import nbformat

BOOK = Path(__file__).resolve().parent
ASSIGNMENTS = BOOK / "assignments"
sys.path.insert(0, str(BOOK.parent))

from graspstab.book import grading  # noqa: E402
from graspstab.exercises import EXERCISES  # noqa: E402


def _book_module(name: str):
    """book/<name>.py as a module (the book's scripts are not a package)."""
    spec = importlib.util.spec_from_file_location(name, BOOK / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def parts() -> dict[str, tuple[str, list[str]]]:
    """``{name: (caption, chapters)}`` for each part of _toc.yml, the name a file stem of the caption."""
    import yaml

    toc = yaml.safe_load((BOOK.parent / "_toc.yml").read_text())
    return {re.sub(r"\W+", "_", part["caption"].lower()).strip("_"):
            (part["caption"], [c["file"].removeprefix("book/") for c in part["chapters"]])
            for part in toc["parts"]}


def assignments() -> dict[str, tuple[str, list]]:
    """``{name: (title, exercises)}``: the parts of the book that have exercises, each exercise in book order."""
    order = _book_module("make_exercises").toc_order()
    found = {}
    for name, (caption, chapters) in parts().items():
        items = sorted((e for e in EXERCISES.values() if e.chapter in chapters), key=lambda e: order.index(e.chapter))
        if items:
            found[name] = (f"Assignment: {caption}", items)
    return found


def masters() -> dict[str, nbformat.NotebookNode]:
    """The master notebook of each assignment, by name."""
    gen = _book_module("make_exercises")
    return {name: grading.master_notebook(name, title, items, prose=gen.plain, chapters=gen.chapter_title)
            for name, (title, items) in assignments().items()}


def main() -> int:
    ASSIGNMENTS.mkdir(exist_ok=True)
    written = masters()
    for stale in ASSIGNMENTS.glob("*.ipynb"):
        if stale.stem not in written:
            stale.unlink()
            print(f"removed book/assignments/{stale.name} (no such part with exercises)")
    execute = _book_module("execute").execute
    for name, nb in written.items():
        nbformat.write(nb, ASSIGNMENTS / f"{name}.ipynb")
        execute(ASSIGNMENTS / f"{name}.ipynb")  # with its solutions: every test cell passes (nbval keeps it so)
        print(f"wrote and executed book/assignments/{name}.ipynb")
    return 0


if __name__ == "__main__":
    sys.exit(main())
