"""Write the Otter master notebooks of the course assignments from the exercises and their solutions.

    python -m book.make_assignments

One assignment per part of the book (the captions of _toc.yml) that has exercises, e.g.
the_paper, with one question per exercise of that part, in the book's order
(graspstab.book.grading.master_notebook says what a question holds), written twice:

- book/assignments/<part>.ipynb, with the solutions of book/solutions.py, stored executed
  (book.execute), so that nbval shows every test cell passing on the model answers;
- graspstab/book/assignments/<part>.ipynb, the package's copy without any solution (each
  answer cell is the starter), from which an installed graspstab releases the assignment
  (`python -m graspstab release the_paper DIR`: the student notebook and the autograder zip)
  and grades it (`python -m graspstab grade SUBMISSIONS_DIR --out scores.csv`).

Nothing here is edited by hand: change graspstab/book/exercises.py (statements, points) or
book/solutions.py and run this again (tests/test_grading.py fails when they are out of step).
An exercise without a solution in book/solutions.py stops it with an error naming it.
"""

from __future__ import annotations

import re
import sys
from pathlib import Path

import nbformat
import yaml

from book import make_exercises, solutions
from book.execute import execute
from graspstab.book import grading
from graspstab.exercises import EXERCISES

BOOK = Path(__file__).resolve().parent
ASSIGNMENTS = BOOK / "assignments"
SHIPPED = BOOK.parent / "graspstab" / "book" / "assignments"  # the package's copies, without solutions


def parts() -> dict[str, tuple[str, list[str]]]:
    """``{name: (caption, chapters)}`` for each part of _toc.yml, the name a file stem of the caption."""
    toc = yaml.safe_load((BOOK.parent / "_toc.yml").read_text())
    return {re.sub(r"\W+", "_", part["caption"].lower()).strip("_"):
            (part["caption"], [c["file"].removeprefix("book/") for c in part["chapters"]])
            for part in toc["parts"]}


def assignments() -> dict[str, tuple[str, list]]:
    """``{name: (title, exercises)}``: the parts of the book that have exercises, each exercise in book order."""
    order = make_exercises.toc_order()
    found = {}
    for name, (caption, chapters) in parts().items():
        items = sorted((e for e in EXERCISES.values() if e.chapter in chapters), key=lambda e: order.index(e.chapter))
        if items:
            found[name] = (f"Assignment: {caption}", items)
    return found


def masters(with_solutions: bool = True) -> dict[str, nbformat.NotebookNode]:
    """The master notebook of each assignment, by name: the book's, with the solutions, or the package's, without."""
    given = solutions.checked(EXERCISES) if with_solutions else None
    return {name: grading.master_notebook(name, title, items, prose=make_exercises.plain,
                                          chapters=make_exercises.chapter_title,
                                          solutions=given)
            for name, (title, items) in assignments().items()}


def _remove_stale(folder: Path, written) -> None:
    for stale in folder.glob("*.ipynb"):
        if stale.stem not in written:
            stale.unlink()
            print(f"removed {stale.relative_to(BOOK.parent)} (no such part with exercises)")


def main() -> int:
    try:
        written, shipped = masters(), masters(with_solutions=False)
    except solutions.MissingSolution as exc:
        sys.stderr.write(f"make_assignments.py: error: {exc}\n")
        return 2
    for folder in (ASSIGNMENTS, SHIPPED):
        folder.mkdir(exist_ok=True)
        _remove_stale(folder, written)
    for name, nb in written.items():
        nbformat.write(nb, ASSIGNMENTS / f"{name}.ipynb")
        execute(ASSIGNMENTS / f"{name}.ipynb")  # with its solutions: every test cell passes (nbval keeps it so)
        print(f"wrote and executed book/assignments/{name}.ipynb")
    for name, nb in shipped.items():
        nbformat.write(nb, SHIPPED / f"{name}.ipynb")  # not executed: otter assign reads it as it is
        print(f"wrote {SHIPPED.relative_to(BOOK.parent) / name}.ipynb (without solutions)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
