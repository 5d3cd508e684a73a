"""Build the student edition of the book: the same book with every solution left out.

    python book/student_edition.py        # writes _build/student/_build/html

It copies the book's sources into _build/student/source, drops from the
exercises chapter every solution (the cells from each ``solution-start`` to its
``solution-end``), sets sphinx-exercise's ``hide_solutions: true`` and a title
that says which edition it is, and runs the usual
``jupyter-book build . -W -n --keep-going`` there.  The exercises keep their
checkers, so a student can still check an answer.
"""

from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path

import nbformat
import yaml

ROOT = Path(__file__).resolve().parents[1]
OUT = ROOT / "_build" / "student"
SOURCES = ("_config.yml", "_toc.yml", "references.bib", "book")


def without_solutions(nb):
    """The notebook with each solution-start ... solution-end run of cells removed."""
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
    return nb


def student_config() -> dict:
    config = yaml.safe_load((ROOT / "_config.yml").read_text())
    config["title"] = f"{config['title']} (student edition)"
    config.setdefault("sphinx", {}).setdefault("config", {})["hide_solutions"] = True
    return config


def main() -> int:
    source = OUT / "source"
    shutil.rmtree(source, ignore_errors=True)
    source.mkdir(parents=True)
    for name in SOURCES:
        (shutil.copytree if (ROOT / name).is_dir() else shutil.copy)(ROOT / name, source / name)
    (source / "_config.yml").write_text(yaml.safe_dump(student_config(), sort_keys=False))
    chapter = source / "book" / "exercises.ipynb"
    nbformat.write(without_solutions(nbformat.read(chapter, as_version=4)), chapter)
    build = [sys.executable, "-c", "import sys; from jupyter_book.cli.main import main; sys.exit(main())",
             "build", str(source), "--path-output", str(OUT), "-W", "-n", "--keep-going"]
    result = subprocess.run(build, cwd=source)
    if result.returncode == 0:
        print(f"student edition: {OUT / '_build' / 'html' / 'index.html'}")
    return result.returncode


if __name__ == "__main__":
    sys.exit(main())
