"""Build the student edition of the book: the same book with every solution left out.

    python -m book.student_edition              # writes _build/student/_build/html
    python -m book.student_edition --out DIR    # writes DIR/_build/html

It copies the book's sources into _build/student/source (DIR/source), without the files
that hold solutions (book/solutions.py, the master notebooks of book/assignments/) and
without the instructors' page (which shows model answers and how the grading works);
drops from the exercises chapter every solution (the cells from each
``solution-start`` to its ``solution-end``) and puts the student edition's note
(``make_exercises.STUDENT_NOTE``) in place of the sentence on folded solutions;
sets sphinx-exercise's ``hide_solutions: true`` and a title that says which
edition it is, and runs the usual ``jupyter-book build . -W -n --keep-going``
there.  The package, whose API pages and their [source] pages the edition shows,
holds no solution.  The exercises keep their checkers, so a student can still
check an answer.  tests/test_student_edition.py searches the whole built site for
every line and sentence of every solution.
"""

from __future__ import annotations

import argparse
import re
import shutil
import subprocess
import sys
from pathlib import Path

import nbformat
import yaml

from book import make_exercises

ROOT = Path(__file__).resolve().parents[1]
OUT = ROOT / "_build" / "student"
SOURCES = ("_config.yml", "_toc.yml", "references.bib", "book")
#: What holds solutions and is left out of the copy (shutil.ignore_patterns, matched against names in book/).
WITH_SOLUTIONS = ("solutions.py", "assignments", "instructors.ipynb", "__pycache__", ".ipynb_checkpoints")
#: The pages the student edition leaves out (their files are among WITH_SOLUTIONS).
LEFT_OUT = ("book/instructors",)


def without_solutions(nb, note: tuple[str, str] | None = None):
    """The notebook with each solution-start ... solution-end run of cells removed, and ``note = (old, new)``'s
    sentence replaced (in the cells kept; it must be there)."""
    kept, inside = [], False
    for cell in nb.cells:
        text = cell.source if cell.cell_type == "markdown" else ""
        if "{solution-start}" in text:
            inside = True
        if not inside:
            kept.append(cell)
        if "{solution-end}" in text:
            inside = False
    nb.cells = kept
    if note is not None:
        old, new = note
        found = [c for c in kept if c.cell_type == "markdown" and old in c.source]
        if len(found) != 1:
            raise ValueError(f"the exercises chapter has {len(found)} cells with the sentence {old!r}, not 1")
        found[0].source = found[0].source.replace(old, new)
    return nb


def without_links(text: str, left_out: tuple[str, ...] = LEFT_OUT) -> str:
    """``text`` with the listed links to left-out pages taken out (``, {doc}`instructors```, as in the
    introduction's table); any other link to one of them is an error (a new sentence needs its own wording)."""
    for page in left_out:
        name = page.rsplit("/", 1)[-1]
        text = text.replace(f", {{doc}}`{name}`", "")
        if re.search(r"\{doc\}`(?:[^`]*<)?" + re.escape(name) + r">?`", text):
            raise ValueError(f"a page links to {name!r}, which the student edition leaves out: reword it in "
                             f"student_edition.without_links")
    return text


def student_config() -> dict:
    config = yaml.safe_load((ROOT / "_config.yml").read_text())
    config["title"] = f"{config['title']} (student edition)"
    config.setdefault("sphinx", {}).setdefault("config", {})["hide_solutions"] = True
    return config


def student_toc() -> dict:
    """_toc.yml without the pages the student edition leaves out."""
    toc = yaml.safe_load((ROOT / "_toc.yml").read_text())
    for part in toc["parts"]:
        part["chapters"] = [c for c in part["chapters"] if c["file"] not in LEFT_OUT]
    return toc


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description="Build the student edition of the book (no solutions).")
    parser.add_argument("--out", type=Path, default=OUT, help=f"the folder to build in (default {OUT})")
    out = parser.parse_args(argv).out.resolve()
    source = out / "source"
    shutil.rmtree(source, ignore_errors=True)
    source.mkdir(parents=True)
    for name in SOURCES:
        if (ROOT / name).is_dir():
            shutil.copytree(ROOT / name, source / name, ignore=shutil.ignore_patterns(*WITH_SOLUTIONS))
        else:
            shutil.copy(ROOT / name, source / name)
    (source / "_config.yml").write_text(yaml.safe_dump(student_config(), sort_keys=False))
    (source / "_toc.yml").write_text(yaml.safe_dump(student_toc(), sort_keys=False))
    chapter = source / "book" / "exercises.ipynb"
    nb = without_solutions(nbformat.read(chapter, as_version=4),
                           (make_exercises.SOLUTIONS_NOTE, make_exercises.STUDENT_NOTE))
    nbformat.write(nb, chapter)
    for page in sorted((source / "book").rglob("*.ipynb")):
        text = page.read_text()
        if "{doc}" in text:
            page.write_text(without_links(text))
    build = [sys.executable, "-c", "import sys; from jupyter_book.cli.main import main; sys.exit(main())",
             "build", str(source), "--path-output", str(out), "-W", "-n", "--keep-going"]
    result = subprocess.run(build, cwd=source)
    if result.returncode == 0:
        print(f"student edition: {out / '_build' / 'html' / 'index.html'}")
    return result.returncode


if __name__ == "__main__":
    sys.exit(main())
