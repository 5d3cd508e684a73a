"""The student edition holds no solution: every line and sentence of every worked solution is searched for in
every file of the built student site (pages, _modules, _sources, the search index, the downloads).

What is searched, and how (the rule, stated once): tests/solution_search.py.

The search can fail: the same search finds every item of every solution in the full edition (built by the
``built_book`` fixture of conftest.py), so an item the normalisation could not see would show there first.
"""

from __future__ import annotations

import html
import json
import re
import subprocess
import sys

import nbformat
import pytest
from solution_search import BOOK, ROOT, book_module, code_lines, found_in, normal, searched, solutions, text_runs

from graspstab.exercises import EXERCISES

make_exercises = book_module("make_exercises")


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
    assert "With lengths in mm" in runs and "becomes" not in runs  # four words, one (between $H$ and $DHD$)


def test_solutions_kept_in_the_package_as_they_were_would_be_found(tmp_path):
    """The leak of issue 18 (the records held each solution's text and code): every solution would be found."""
    records = "".join(f"    Exercise({k!r}, ..., {s.text!r},\n        {s.code!r}),\n"
                      for k, s in solutions.SOLUTIONS.items())
    (tmp_path / "exercises.py").write_text(f"EXERCISES = [\n{records}]\n")
    hits = found_in(tmp_path)
    assert [k for k in EXERCISES if not hits[k]] == []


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
    """``python -m book.student_edition --out DIR``, after the full edition (built_book clears _build)."""
    out = tmp_path_factory.mktemp("student")
    r = subprocess.run([sys.executable, "-m", "book.student_edition", "--out", str(out)],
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
    assert normal(make_exercises.STUDENT_NOTE).split("{")[0] in normal(html.unescape(re.sub(r"<[^>]*>", "",
                                                                                                page)))
    assert not (student_site / "book" / "instructors.html").exists()  # it shows model answers: left out
    # no page speaks of solutions to open: folded ones, one to open, solutions below or in the book
    pages = {p.relative_to(student_site): normal(html.unescape(re.sub(r"<[^>]*>", "", p.read_text())))
             for p in student_site.rglob("*.html")}
    words = re.compile(r"\b(folded|open (one|it) (on purpose|after)|open (a|the) (folded )?solutions?|"
                       r"solutions? (is|are) (below|here|in the book))\b", re.I)
    said = {str(p): text[text.rfind(".", 0, m.start()) + 1:text.find(".", m.end())].strip()  # the sentence
            for p, text in pages.items() for m in [words.search(text)] if m}
    assert said == {}
    full = normal(html.unescape(re.sub(r"<[^>]*>", "", (ROOT / "_build" / "html" / "book" / "exercises.html")
                                        .read_text())))
    assert re.search(r"\bfolded\b", full)  # the full edition's note, which the search above would see


def test_without_solutions_drops_every_solution_and_replaces_the_note():
    student_edition = book_module("student_edition")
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
