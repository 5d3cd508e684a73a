"""Write the exercises chapter and the student notebooks from the exercises and their solutions.

    python -m book.make_exercises && python -m book.execute

The exercises (statement, starter, checker, points) are graspstab.book.exercises.EXERCISES
(re-exported as graspstab.exercises); their worked solutions are book/solutions.py, outside
the package.  book/exercises.ipynb is the book's chapter: every exercise with its solution,
folded (sphinx-exercise); book/student/<chapter>.ipynb has, for each chapter
with exercises, the statements and an empty cell per exercise to fill in and
check.  Both are then executed by ``python -m book.execute`` (the student notebooks run
as they are, each empty cell answering "no answer yet") and verified by
nbval.  Nothing here is edited by hand: change graspstab/book/exercises.py or
book/solutions.py and run this again (tests/test_exercises.py fails when they are out of
step).  An exercise without a solution in book/solutions.py stops it with an error naming it.
"""

from __future__ import annotations

import re
import sys
from pathlib import Path

import nbformat
import yaml

from graspstab.book import exercises as ex
from graspstab.exercises import EXERCISES

BOOK = Path(__file__).resolve().parent
STUDENT = BOOK / "student"

#: The exercises chapter's sentence on its solutions; the student edition (book.student_edition) puts
#: STUDENT_NOTE in its place.
SOLUTIONS_NOTE = ("Each worked solution is folded below its exercise: open it after trying. {doc}`instructors` "
                  "explains how to build a student edition without them.")
STUDENT_NOTE = "This is the student edition of the book: it holds the exercises and their checkers, no solutions."

SETUP = "from graspstab import exercises\nfrom graspstab.exercises import check"
KERNEL = {"kernelspec": {"display_name": "Python 3", "language": "python", "name": "python3"},
          "language_info": {"name": "python"}}


def repository_url() -> str:
    """The repository's address, set in one place: ``repository.url`` in _config.yml ("" while unset)."""
    config = yaml.safe_load((BOOK.parent / "_config.yml").read_text())
    return (config.get("repository") or {}).get("url") or ""


def student_setup(url: str, requirement: str | None = None) -> str:
    """The first cell of a student notebook: graspstab, installed first where it is missing.

    On Colab or a bare Jupyter the package is not there: the cell installs it with pip from the
    repository at ``url`` (``requirement`` replaces that, for a test), then imports the checker.
    Where graspstab is installed it only imports. While no repository address is set there is
    nothing to install from, and the cell says so in one line.
    """
    requirement = requirement or (f"graspstab[book] @ git+{url}" if url else None)  # the extras the chapters import
    if requirement:
        missing = f'    %pip install --quiet "{requirement}"\n'
    else:
        missing = ('    raise ModuleNotFoundError("graspstab is not installed, and this copy of the book names no '
                   'repository to install it from (see its README)") from None\n')
    return ("try:\n    import graspstab\n"
            "except ModuleNotFoundError:  # a notebook without the package (Colab, a lab machine): install it\n"
            + missing + SETUP)


def chapter_title(chapter: str) -> str:
    """The first heading of a chapter's notebook."""
    nb = nbformat.read(BOOK / f"{chapter}.ipynb", as_version=4)
    for cell in nb.cells:
        m = re.search(r"^# (.+)$", cell.source, re.M) if cell.cell_type == "markdown" else None
        if m:
            return m.group(1).strip()
    raise ValueError(f"{chapter}.ipynb has no title")


def plain(text: str) -> str:
    """MyST roles as plain text, for Jupyter: {ref}`(2) <eq-2>` -> (2), {doc}`x` -> x."""
    text = re.sub(r"\{ref\}`([^<`]+?)\s*<[^>]+>`", r"\1", text)
    return re.sub(r"\{(?:doc|ref)\}`([^`]+)`", r"\1", text)


def _notebook(cells, stem: str):
    for k, c in enumerate(cells):
        c["id"] = f"{stem}-{k:02d}"
    nb = nbformat.v4.new_notebook(cells=cells)
    nb.metadata = KERNEL
    return nb


def toc_order() -> list[str]:
    """The chapters' file names in the order of _toc.yml."""
    toc = yaml.safe_load((BOOK.parent / "_toc.yml").read_text())
    return [c["file"].removeprefix("book/") for part in toc["parts"] for c in part["chapters"]]


def by_chapter():
    """The exercises grouped by chapter, the chapters in the book's order."""
    order = toc_order()
    chapters = {}
    for e in sorted(EXERCISES.values(), key=lambda e: order.index(e.chapter)):
        chapters.setdefault(e.chapter, []).append(e)
    return chapters


def _power(x: float) -> str:
    """A tolerance as TeX: 5e-4 -> $5 \\cdot 10^{-4}$, 1e-9 -> $10^{-9}$."""
    mantissa, exponent = f"{x:.0e}".split("e")
    factor = "" if mantissa == "1" else mantissa + r" \cdot "
    return f"${factor}10^{{{int(exponent)}}}$"


def precision_paragraph() -> str:
    """What precision an answer needs and how the checkers' tolerance works (its numbers from the checkers)."""
    return (
        "**What precision an answer needs.** A checker judges a number at the precision it is given with: it\n"
        "must be right to within half a unit of its last significant figure. A float keeps no trailing zeros,\n"
        "so its figures are read from its shortest form (`3.125` has four, `2700` two). Two bounds frame this.\n"
        f"The tolerance is never looser than a relative {_power(ex.REQUIRED)}, so four significant\n"
        "figures, correctly rounded, always pass and three may not; an exercise that names a precision\n"
        "($10^{-6}$ 1/m for a bisection, a relative $10^{-4}$ for a finite difference) holds to that instead.\n"
        "And it is never tighter than the computation itself can reach (a relative\n"
        f"{_power(ex.ACCURACY)} for a closed form, the stated precision for a bisection), so the full float\n"
        f"of a right computation always passes. An answer within {ex.CLOSE:.0%} that misses is told it is\n"
        "close and how many figures to give; an answer that is right in another unit (mm for m, degrees for\n"
        "radians, mJ for J, rad/s for Hz, ...) is told which unit slipped; only an answer farther off gets a\n"
        "hint about the concept. A list or an array where one number is asked for is refused, in one line.")


def book_chapter():
    # the solutions here, not at the top: .ci/set_repository.py loads this file alone, for repository_url and
    # student_setup, from a copy of the checkout where `book` is not importable
    from book import solutions

    md, code = nbformat.v4.new_markdown_cell, nbformat.v4.new_code_cell
    given = solutions.checked(EXERCISES)
    chapters = by_chapter()
    downloads = "\n".join(f"- {chapter_title(c)}: {{download}}`student/{c}.ipynb`" for c in chapters)
    cells = [md(
        "# Exercises\n\n"
        "Exercises for each chapter, from derivations to design. Every exercise with a numeric (or set, or grasp)\n"
        "answer has a checker: `check(\"exercise-id\", answer)` says `correct`, or `not correct:` with a hint\n"
        "about where to look, without giving the answer away (a unit slip is named as such). " + SOLUTIONS_NOTE
        + "\n\n" + precision_paragraph() + "\n\n"
        "A notebook per chapter with the statements and an empty cell for each exercise, to download and fill\n"
        "in:\n\n" + downloads), code(SETUP)]
    for chapter, items in chapters.items():
        cells.append(md(f"## {chapter_title(chapter)}\n\nAfter the chapter {{doc}}`{chapter}`."))
        for e in items:
            cells.append(md(f":::{{exercise}} {e.title}\n:label: ex-{e.id}\n\n{e.statement}\n\n"
                            f"Check your answer with `{e.starter.splitlines()[-1]}`.\n:::"))
            cells.append(md(f"```{{solution-start}} ex-{e.id}\n:class: dropdown\n```\n\n{given[e.id].text}"))
            cells.append(code(given[e.id].code))
            cells.append(md("```{solution-end}\n```"))
    return _notebook(cells, "exercises")


def student_notebook(chapter: str, items):
    md, code = nbformat.v4.new_markdown_cell, nbformat.v4.new_code_cell
    cells = [md(f"# Exercises: {chapter_title(chapter)}\n\n"
                "Fill in each empty cell and run it: `check` says `correct`, or gives a hint."),
             code(student_setup(repository_url()))]
    for e in items:
        cells.append(md(f"## {e.title}\n\n{plain(e.statement)}"))
        cells.append(code(e.starter))  # runs as it is: check() answers "no answer yet"
    return _notebook(cells, f"student-{chapter}")


def write(nb, path: Path) -> None:
    """Write a notebook, keeping the stored outputs of a cell whose source did not change."""
    if path.exists():
        old = {c["id"]: c for c in nbformat.read(path, as_version=4).cells}
        for cell in nb.cells:
            previous = old.get(cell["id"])
            if cell.cell_type == "code" and previous is not None and previous.source == cell.source:
                cell.outputs, cell.execution_count = previous.outputs, previous.execution_count
    nbformat.write(nb, path)


def main() -> int:
    from book import solutions  # as in book_chapter

    try:
        chapter = book_chapter()
    except solutions.MissingSolution as exc:
        sys.stderr.write(f"make_exercises.py: error: {exc}\n")
        return 2
    STUDENT.mkdir(exist_ok=True)
    write(chapter, BOOK / "exercises.ipynb")
    print("wrote book/exercises.ipynb")
    for chapter, items in by_chapter().items():
        write(student_notebook(chapter, items), STUDENT / f"{chapter}.ipynb")
        print(f"wrote book/student/{chapter}.ipynb")
    return 0


if __name__ == "__main__":
    sys.exit(main())
