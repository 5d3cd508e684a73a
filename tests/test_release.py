"""Release and grade from the package: its master notebooks hold no solution, `release` writes the student
notebook and the autograder zip from them, and `grade` scores a model-answer submission so released full marks.

The same from an installed wheel outside the checkout: tests/test_publish.py.  Expected scores come from the
exercises' points; the model answers from book/solutions.py, which the package does not hold.
"""

from __future__ import annotations

import csv
import subprocess
import sys
import zipfile
from pathlib import Path

import nbformat
import numpy as np
import pytest
from solution_search import BOOK, book_module, found_in, solutions

from graspstab import cli
from graspstab.book import grading
from graspstab.exercises import EXERCISES

make_assignments = book_module("make_assignments")


def graspstab(*args, cwd) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "graspstab", *args], capture_output=True, text=True, cwd=cwd,
                          timeout=900)


def questions(name: str) -> dict:
    """{question: exercise} of a shipped assignment."""
    return {q: EXERCISES[i] for q, (i, _) in grading.master_questions(grading.MASTERS / f"{name}.ipynb").items()}


def submission(student: Path, answers: list, path: Path) -> None:
    """The released student notebook with its k-th answer cell replaced by answers[k] (all left as they are: [])."""
    nb = nbformat.read(student, as_version=4)
    cells = [c for c in nb.cells if "otter_answer_cell" in c.metadata.get("tags", [])]
    for cell, answer in zip(cells, answers or [None] * len(cells), strict=True):
        if answer is not None:
            cell.source = answer
    nbformat.write(nb, path)


def model_submission(student: Path, name: str, path: Path) -> None:
    submission(student, [solutions.SOLUTIONS[e.id].code for e in questions(name).values()], path)


# -- the shipped masters ---------------------------------------------------------------------------------
def test_the_shipped_masters_are_written_from_the_one_source_and_hold_no_solution():
    written = make_assignments.masters(with_solutions=False)
    assert grading.shipped() == sorted(written) == ["beyond_the_paper", "the_paper"], \
        "run python -m book.make_assignments"
    for name, nb in written.items():
        stored = nbformat.read(grading.MASTERS / f"{name}.ipynb", as_version=4)
        assert [(c.cell_type, c.source) for c in stored.cells] == [(c.cell_type, c.source) for c in nb.cells], name
        # the same questions, points and tests as the book's master, which holds the solutions
        assert grading.master_questions(grading.MASTERS / f"{name}.ipynb") == grading.master_questions(
            BOOK / "assignments" / f"{name}.ipynb")
    assert found_in(grading.MASTERS) == {k: [] for k in EXERCISES}
    # the control: the book's masters show every solution to the same search
    book = found_in(BOOK / "assignments")
    assert [k for k in EXERCISES if not book[k]] == []


def test_an_exercise_without_a_solution_stops_the_generators_naming_it(monkeypatch, capsys):
    with monkeypatch.context() as m:  # both generators read the one module book.solutions
        m.delitem(solutions.SOLUTIONS, "eq11a")
        assert book_module("make_assignments").main() == 2
    err = capsys.readouterr().err
    assert err == "make_assignments.py: error: no solution in book/solutions.py for exercise(s) eq11a\n"
    ex = book_module("make_exercises")
    monkeypatch.delitem(solutions.SOLUTIONS, "fd-hessian")
    monkeypatch.setitem(solutions.SOLUTIONS, "no-such-exercise", solutions.SOLUTIONS["eq11a"])
    assert ex.main() == 2
    assert capsys.readouterr().err == (
        "make_exercises.py: error: no solution in book/solutions.py for exercise(s) fd-hessian; "
        "solution(s) of no exercise in book/solutions.py: no-such-exercise\n")


# -- release ------------------------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def released(tmp_path_factory):
    """`python -m graspstab release NAME OUT` for every shipped assignment, from a folder outside the checkout."""
    out = tmp_path_factory.mktemp("handout")
    for name in grading.shipped():
        r = graspstab("release", name, str(out), cwd=out.parent)
        assert r.returncode == 0 and r.stderr == "", r.stderr
        assert r.stdout.splitlines() == [
            f"wrote {out / name}.ipynb (the student notebook: hand it out under this name)",
            f"wrote {out / name}-autograder.zip (the autograder: otter run or Gradescope)"]
    return out


def test_release_list_names_the_shipped_assignments(tmp_path):
    r = graspstab("release", "--list", cwd=tmp_path)
    assert r.returncode == 0 and r.stdout.splitlines() == grading.shipped()


def test_release_writes_the_book_masters_student_notebook_and_an_autograder_zip(released, tmp_path):
    names = grading.shipped()
    assert sorted(p.name for p in released.iterdir()) == sorted(
        [f"{n}.ipynb" for n in names] + [f"{n}-autograder.zip" for n in names])
    for name in names:
        # what otter assign writes from the book's master, with the solutions, is what the student gets
        book = grading.assign(BOOK / "assignments" / f"{name}.ipynb", tmp_path / name)
        ours = nbformat.read(released / f"{name}.ipynb", as_version=4)
        theirs = nbformat.read(book.student, as_version=4)
        assert [(c.cell_type, c.source, c.metadata) for c in ours.cells] == [
            (c.cell_type, c.source, c.metadata) for c in theirs.cells]
        assert ours.metadata == theirs.metadata and ours.metadata["otter"]["assignment_name"] == name
        answer_cells = [c.source for c in ours.cells if "otter_answer_cell" in c.metadata.get("tags", [])]
        assert answer_cells == [e.starter for e in questions(name).values()]
        with zipfile.ZipFile(released / f"{name}-autograder.zip") as z, zipfile.ZipFile(book.autograder) as y:
            assert sorted(z.namelist()) == sorted(y.namelist())
            for member in z.namelist():
                assert z.read(member) == y.read(member), member  # the same tests, hidden ones and points
            for q, e in questions(name).items():
                test = z.read(f"tests/{q}.py").decode()
                assert f"check('{e.id}'" in test and "hidden=True" in test and f"points = {e.points}\n" in test


def test_a_release_holds_no_solution_nor_any_model_answer(released):
    assert found_in(released) == {k: [] for k in EXERCISES}
    for name in grading.shipped():
        texts = [(released / f"{name}.ipynb").read_text()]
        with zipfile.ZipFile(released / f"{name}-autograder.zip") as z:
            texts += [z.read(n).decode() for n in z.namelist()]
        text = "\n".join(texts)
        assert "BEGIN SOLUTION" not in text and "Solution." not in text
        for e in questions(name).values():
            if e.kind in ("number", "vector"):
                for v in np.atleast_1d(np.asarray(solutions.model_answer(e.id), float)):
                    for digits in (4, 6, 9):
                        assert f"{v:.{digits}g}" not in text, (name, e.id, v)


def test_release_writes_the_same_bytes_each_time(released, tmp_path):
    r = graspstab("release", "beyond_the_paper", str(tmp_path), cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    for name in ("beyond_the_paper.ipynb", "beyond_the_paper-autograder.zip"):
        assert (tmp_path / name).read_bytes() == (released / name).read_bytes(), name


def test_model_answer_submissions_released_so_get_full_marks_and_blank_ones_none(released, tmp_path):
    for name in grading.shipped():
        qs = questions(name)
        folder = tmp_path / name
        folder.mkdir()
        model_submission(released / f"{name}.ipynb", name, folder / "model.ipynb")
        submission(released / f"{name}.ipynb", [], folder / "blank.ipynb")
        r = graspstab("grade", str(folder), "--out", str(tmp_path / f"{name}.csv"), cwd=tmp_path)
        assert r.returncode == 0, r.stderr
        rows = {row[0]: row[1:] for row in csv.reader((tmp_path / f"{name}.csv").open())}
        points = [float(e.points) for e in qs.values()]
        assert rows["submission"] == [*qs, "total", "status", "notes"]
        n = len(points) + 1
        assert [float(x) for x in rows["model.ipynb"][:n]] == [*points, sum(points)]
        assert rows["model.ipynb"][n:] == ["graded", ""]
        assert [float(x) for x in rows["blank.ipynb"][:n]] == [0.0] * n
        assert rows["blank.ipynb"][n] == "graded"


@pytest.mark.parametrize("argv, message", [
    (["release", "homework_9", "{tmp}/out"], "ASSIGNMENT: no assignment 'homework_9' (choose from beyond_the_paper, "
                                             "the_paper)"),
    (["release", "the_paper", "{tmp}/taken"], "OUTDIR: {tmp}/taken/the_paper.ipynb exists already"),
    (["release", "the_paper", "{tmp}/a_file/out"], "OUTDIR: cannot make folder {tmp}/a_file/out (Not a directory)"),
    (["release", "the_paper", "{tmp}/a_file"], "OUTDIR: {tmp}/a_file is a file, not a folder"),
    (["release", "the_paper"], "give an assignment and a folder"),
    (["release"], "give an assignment and a folder"),
    (["release", "--list", "the_paper"], "--list: takes no ASSIGNMENT or OUTDIR"),
])
def test_bad_input_to_release_is_exit_2_one_line_and_writes_nothing(argv, message, tmp_path, capsys):
    (tmp_path / "a_file").write_text("not a folder")
    (tmp_path / "taken").mkdir()
    (tmp_path / "taken" / "the_paper.ipynb").write_text("an earlier release")
    before = sorted(p.relative_to(tmp_path) for p in tmp_path.rglob("*"))
    assert cli.main([a.format(tmp=tmp_path) for a in argv]) == 2
    captured = capsys.readouterr()
    assert captured.out == "" and captured.err.count("\n") == 1
    assert captured.err.startswith("graspstab release: error: ") and message.format(tmp=tmp_path) in captured.err
    assert sorted(p.relative_to(tmp_path) for p in tmp_path.rglob("*")) == before
    assert (tmp_path / "taken" / "the_paper.ipynb").read_text() == "an earlier release"
