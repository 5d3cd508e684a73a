"""The student edition holds no solution: every line and sentence of every worked solution is searched for in
every file of the built student site (pages, _modules, _sources, the search index, the downloads).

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

The search can fail: the same search finds every item of every solution in the full edition (built by the
``built_book`` fixture of conftest.py), so an item the normalisation could not see would show there first.
"""

from __future__ import annotations

import functools
import html
import importlib.util
import inspect
import json
import re
import subprocess
import sys
from pathlib import Path

import nbformat
import pytest

from graspstab.exercises import EXERCISES

ROOT = Path(__file__).resolve().parents[1]
BOOK = ROOT / "book"


def _book_module(name: str):
    spec = importlib.util.spec_from_file_location(name, BOOK / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


solutions = _book_module("solutions")
make_exercises = _book_module("make_exercises")

#: A code line shorter than this is too common to tell a solution (``U = 0.0``, ``lo, hi = 1.0, 100.0`` is kept).
SHORTEST_LINE = 12
#: A run of plain words of a solution's text is searched when it has at least this many words.
FEWEST_WORDS = 4

_TYPOGRAPHY = str.maketrans({"\u2019": "'", "\u2018": "'", "\u201c": '"', "\u201d": '"', "\u2013": "-",
                             "\u2014": "-", "\u00a0": " ", "\u2026": "..."})


def _normal(text: str) -> str:
    return re.sub(r"\s+", " ", text.translate(_TYPOGRAPHY)).strip()


@functools.cache
def meant_to_be_read() -> str:
    """What a student reads anyway: the chapters' sources and the checkers' code, each line normalised."""
    chapters = [p for p in sorted(BOOK.glob("*.ipynb")) if p.stem not in ("exercises", "instructors")]
    sources = [c.source for p in chapters for c in nbformat.read(p, as_version=4).cells]
    sources += [inspect.getsource(e.checker) for e in EXERCISES.values()]
    return "\n".join(_normal(line) for text in sources for line in text.splitlines())


def _shown(exercise_id: str, item: str) -> bool:
    e = EXERCISES[exercise_id]
    return item in _normal(e.starter) or item in _normal(e.statement) or item in meant_to_be_read()


def code_lines(exercise_id: str) -> list[str]:
    """The lines of a solution's code that are searched (see the module's docstring)."""
    lines = []
    for raw in solutions.SOLUTIONS[exercise_id].code.splitlines():
        line = _normal(raw)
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
            run = _normal(run).strip(" ,.;:()")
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


def readable(path: Path) -> str:
    """A file of the site as searched: as it is, and as a reader sees it (tags and JSON taken apart)."""
    raw = path.read_bytes().decode("utf-8", errors="replace")
    views = [raw]
    if path.suffix in (".html", ".htm", ".xml", ".svg"):
        views.append(html.unescape(re.sub(r"<[^>]*>", "", raw)))
    document = raw
    if path.name == "searchindex.js":
        document = raw[raw.index("(") + 1:raw.rindex(")")]
    if path.suffix in (".ipynb", ".json") or path.name == "searchindex.js":
        try:
            strings = _strings(json.loads(document))
        except ValueError:
            strings = []
        views += strings + [html.unescape(re.sub(r"<[^>]*>", "", s)) for s in strings]
    return "\n".join(_normal(v) for v in views)


def found_in(site: Path) -> dict[str, list[tuple[str, str]]]:
    """``{exercise: [(item, file), ...]}``: where in ``site`` (every file) each searched item occurs."""
    items = searched()
    hits = {k: [] for k in items}
    for path in sorted(p for p in site.rglob("*") if p.is_file()):
        text = readable(path)
        for k, lines in items.items():
            hits[k] += [(item, str(path.relative_to(site))) for item in lines if item in text]
    return hits


# -- the rule itself ------------------------------------------------------------------------------------
def test_every_solution_has_code_lines_and_sentences_to_search():
    """No solution escapes the search by the skipping rule: each has code lines, each with text has a run."""
    for k in EXERCISES:
        assert code_lines(k), k
        assert text_runs(k), k


def test_the_rule_keeps_the_telling_lines_and_skips_the_common_ones():
    lines = code_lines("critical-kappa-case2")
    assert "lo, hi = (mid, hi) if smallest(mid) > 0 else (lo, mid)" in lines
    assert not any(line.startswith(("import ", "from ")) for line in lines)
    assert "from graspstab import paper" not in code_lines("unstable-cases-phi")
    runs = text_runs("eigenvalue-mm")
    assert "their signs do not (Sylvester's law of inertia), so the verdict stays" in runs
    assert "With lengths in mm" not in runs  # three words


def test_the_search_reads_html_json_and_the_search_index(tmp_path):
    line = code_lines("critical-kappa-case2")[0]
    run = text_runs("eigenvalue-mm")[0]
    page = tmp_path / "page.html"
    page.write_text("<p>" + html.escape(line).replace(" = ", ' <span class="o">=</span> ') + "</p>"
                    + "<p>" + run.replace("'", "\u2019").replace(" ", "\n  ", 2) + "</p>")
    index = tmp_path / "searchindex.js"
    index.write_text("Search.setIndex(" + json.dumps({"alltitles": {run: [[0, "x"]]}}) + ")")
    notebook = tmp_path / "n.ipynb"
    nbformat.write(nbformat.v4.new_notebook(cells=[nbformat.v4.new_code_cell(line + "\n")]), notebook)
    for path in (page, index, notebook):
        (tmp_path / "site" / path.stem).mkdir(parents=True)
        path.rename(tmp_path / "site" / path.stem / path.name)
    hits = found_in(tmp_path / "site")
    assert sorted(hits["critical-kappa-case2"]) == [(line, "n/n.ipynb"), (line, "page/page.html")]
    assert sorted(hits["eigenvalue-mm"]) == [(run, "page/page.html"), (run, "searchindex/searchindex.js")]


# -- the editions -----------------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def student_site(built_book, tmp_path_factory):
    """``python book/student_edition.py --out DIR``, after the full edition (built_book clears _build)."""
    out = tmp_path_factory.mktemp("student")
    r = subprocess.run([sys.executable, str(BOOK / "student_edition.py"), "--out", str(out)],
                       capture_output=True, text=True, cwd=ROOT)
    assert r.returncode == 0, (r.stdout + r.stderr)[-3000:]
    assert "WARNING" not in r.stdout + r.stderr
    return out / "_build" / "html"


@pytest.mark.slow
def test_the_full_edition_shows_every_searched_item_of_every_solution(built_book):
    """The control: the search finds every item in the full edition's exercises page (so it can fail)."""
    assert built_book.returncode == 0
    site = ROOT / "_build" / "html"
    hits = found_in(site)
    for k, items in searched().items():
        on_page = {item for item, where in hits[k] if where == "book/exercises.html"}
        assert on_page == set(items), (k, set(items) - on_page)


@pytest.mark.slow
def test_the_student_site_holds_no_line_or_sentence_of_any_solution(student_site):
    files = [p for p in student_site.rglob("*") if p.is_file()]
    kinds = {p.relative_to(student_site).parts[0] for p in files}
    assert {"_modules", "_sources", "_downloads", "searchindex.js", "book"} <= kinds  # all searched
    assert (student_site / "_modules" / "graspstab" / "book" / "exercises.html").exists()  # viewcode's page
    assert found_in(student_site) == {k: [] for k in EXERCISES}


@pytest.mark.slow
def test_the_student_edition_says_what_it_is_and_keeps_the_exercises(student_site):
    page = (student_site / "book" / "exercises.html").read_text()
    assert page.count('class="exercise') >= len(EXERCISES)
    assert 'class="solution' not in page and "student edition" in page
    assert _normal(make_exercises.STUDENT_NOTE).split("{")[0] in _normal(html.unescape(re.sub(r"<[^>]*>", "",
                                                                                                page)))
    assert not (student_site / "book" / "instructors.html").exists()  # it shows model answers: left out
    # no page speaks of solutions to open: folded ones, one to open, solutions below or in the book
    pages = {p.relative_to(student_site): _normal(html.unescape(re.sub(r"<[^>]*>", "", p.read_text())))
             for p in student_site.rglob("*.html")}
    said = {str(p): m.group(0) for p, text in pages.items()
            for m in [re.search(r"[^.]*\b(fold(ed|s)?|open (one|it|a solution|the solution)|solutions? (is|are) "
                                r"(below|here|in the book))\b[^.]*", text, re.I)] if m}
    assert said == {}
    full = _normal(html.unescape(re.sub(r"<[^>]*>", "", (ROOT / "_build" / "html" / "book" / "exercises.html")
                                        .read_text())))
    assert re.search(r"\bfolded\b", full)  # the full edition's note, which the search above would see


def test_without_solutions_drops_every_solution_and_replaces_the_note():
    student_edition = _book_module("student_edition")
    nb = nbformat.read(BOOK / "exercises.ipynb", as_version=4)
    kept = student_edition.without_solutions(nb, (make_exercises.SOLUTIONS_NOTE, make_exercises.STUDENT_NOTE))
    text = "\n".join(c.source for c in kept.cells)
    assert "{solution-start}" not in text and "{solution-end}" not in text
    assert make_exercises.STUDENT_NOTE in text and make_exercises.SOLUTIONS_NOTE not in text
    for k in EXERCISES:
        assert f":label: ex-{k}" in text and solutions.SOLUTIONS[k].code not in text
    with pytest.raises(ValueError, match="sentence"):
        student_edition.without_solutions(nbformat.read(BOOK / "exercises.ipynb", as_version=4),
                                          ("no such sentence", ""))
