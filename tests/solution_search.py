"""What the tests search for when they look for a solution (tests/test_student_edition.py, tests/test_release.py,
tests/test_publish.py): every code line and sentence of every worked solution of book/solutions.py, and where
they occur in a folder of files (a built site, a release, an unpacked wheel).

What is searched (the rule), for each solution of book/solutions.py:

* its code, line by line, whitespace collapsed; skipped: blank lines, comments, imports (``import ...``,
  ``from ... import ...``), lines shorter than 12 characters (``U = 0.0``, ``)``);
* its text (MyST markdown), sentence by sentence: the runs of plain words between math (``$...$``), roles
  (``{ref}`...```) and inline code, of at least 4 words, quotes and dashes normalised (Sphinx renders ``'`` as
  a typographic apostrophe);
* skipped in both: what a student is meant to read anyway, i.e. what also occurs in the exercise's starter or
  statement, in a chapter of the book (the sources of book/*.ipynb but the exercises chapter and the
  instructors' page), or in a checker's own code (the model computing its reference answer, e.g.
  ``g = paper.example_grasp(2, 30.0)``: the package shows it on purpose).  A solution's text kept in the
  package (as it was, in the exercise records) is none of these, and is found.

Each file of the site is searched as it is and, after normalising, as the text a reader sees: an HTML file with
its tags removed and its entities decoded, a JSON file (notebooks, the search index) as the strings it holds.
"""

from __future__ import annotations

import functools
import html
import importlib
import inspect
import io
import json
import re
import zipfile
from pathlib import Path

import nbformat

from graspstab.exercises import EXERCISES

ROOT = Path(__file__).resolve().parents[1]
BOOK = ROOT / "book"


def book_module(name: str):
    """The module ``book.<name>`` (book/<name>.py: the book's scripts are a package, run with python -m)."""
    return importlib.import_module(f"book.{name}")


solutions = book_module("solutions")
#: A code line shorter than this is too common to tell a solution (``U = 0.0``, ``lo, hi = 1.0, 100.0`` is kept).
SHORTEST_LINE = 12
#: A run of plain words of a solution's text is searched when it has at least this many words.
FEWEST_WORDS = 4

_TYPOGRAPHY = str.maketrans({"\u2019": "'", "\u2018": "'", "\u201c": '"', "\u201d": '"', "\u2013": "-",
                             "\u2014": "-", "\u00a0": " ", "\u2026": "..."})


def normal(text: str) -> str:
    """Whitespace collapsed, typographic quotes and dashes as typed."""
    return re.sub(r"\s+", " ", text.translate(_TYPOGRAPHY)).strip()


@functools.cache
def meant_to_be_read() -> str:
    """What a student reads anyway: the chapters' sources and the checkers' code, each line normalised."""
    chapters = [p for p in sorted(BOOK.glob("*.ipynb")) if p.stem not in ("exercises", "instructors")]
    sources = [c.source for p in chapters for c in nbformat.read(p, as_version=4).cells]
    sources += [inspect.getsource(e.checker) for e in EXERCISES.values()]
    return "\n".join(normal(line) for text in sources for line in text.splitlines())


def _shown(exercise_id: str, item: str) -> bool:
    e = EXERCISES[exercise_id]
    return item in normal(e.starter) or item in normal(e.statement) or item in meant_to_be_read()


def code_lines(exercise_id: str) -> list[str]:
    """The lines of a solution's code that are searched (see the module's docstring)."""
    lines = []
    for raw in solutions.SOLUTIONS[exercise_id].code.splitlines():
        line = normal(raw)
        if (len(line) < SHORTEST_LINE or line.startswith("#") or re.match(r"(import|from) \S+", line)
                or _shown(exercise_id, line)):
            continue
        lines.append(line)
    return lines


def text_runs(exercise_id: str) -> list[str]:
    """The runs of plain words of a solution's text that are searched (see the module's docstring)."""
    text = solutions.SOLUTIONS[exercise_id].text
    runs = []
    for sentence in re.split(r"(?<=[.;:])\s+", text):
        plain = re.split(r"\$[^$]*\$|\{\w+\}`[^`]*`|`[^`]*`", sentence)
        for run in plain:
            run = normal(run).strip(" ,.;:()")
            if len(run.split()) >= FEWEST_WORDS and not _shown(exercise_id, run):
                runs.append(run)
    return runs


def searched() -> dict[str, list[str]]:
    """Every item searched, by exercise."""
    return {k: code_lines(k) + text_runs(k) for k in EXERCISES}


def _strings(value) -> list[str]:
    """Every string a parsed JSON document holds, its keys included."""
    if isinstance(value, str):
        return [value]
    if isinstance(value, dict):
        return [s for k, v in value.items() for s in [k, *_strings(v)]]
    if isinstance(value, list):
        return [s for v in value for s in _strings(v)]
    return []


def _views(name: str, raw: str) -> list[str]:
    """A file's text as searched: as it is, and as a reader sees it (tags and JSON taken apart)."""
    suffix = Path(name).suffix
    views = [raw]
    if suffix in (".html", ".htm", ".xml", ".svg"):
        views.append(html.unescape(re.sub(r"<[^>]*>", "", raw)))
    document = raw
    if Path(name).name == "searchindex.js":
        document = raw[raw.index("(") + 1:raw.rindex(")")]
    if suffix in (".ipynb", ".json") or Path(name).name == "searchindex.js":
        try:
            strings = _strings(json.loads(document))
        except ValueError:
            strings = []
        views += strings + [html.unescape(re.sub(r"<[^>]*>", "", s)) for s in strings]
    return views


def readable(path: Path) -> str:
    """A file as searched (see _views); a zip (a wheel, an autograder) as each of its files."""
    data = path.read_bytes()
    if path.suffix in (".zip", ".whl"):
        with zipfile.ZipFile(io.BytesIO(data)) as z:
            views = [v for info in z.infolist() if not info.is_dir()
                     for v in _views(info.filename, z.read(info).decode("utf-8", errors="replace"))]
    else:
        views = _views(path.name, data.decode("utf-8", errors="replace"))
    return "\n".join(normal(v) for v in views)


def found_in(site: Path) -> dict[str, list[tuple[str, str]]]:
    """``{exercise: [(item, file), ...]}``: where in the folder ``site`` (every file, zips opened) each searched
    item occurs."""
    items = searched()
    hits = {k: [] for k in items}
    for path in sorted(p for p in site.rglob("*") if p.is_file()):
        text = readable(path)
        for k, lines in items.items():
            hits[k] += [(item, str(path.relative_to(site))) for item in lines if item in text]
    return hits
