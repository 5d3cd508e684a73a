"""Exercises: every checker with a right and a wrong answer; the chapter and student notebooks in step."""

import contextlib
import importlib.util
import io
import re
from pathlib import Path

import nbformat
import numpy as np
import pytest

from graspstab import exercises, paper
from graspstab.errors import UsageError
from graspstab.exercises import EXERCISES, check

ROOT = Path(__file__).resolve().parents[1]
BOOK = ROOT / "book"
_spec = importlib.util.spec_from_file_location("solutions", BOOK / "solutions.py")
solutions = importlib.util.module_from_spec(_spec)  # the worked solutions, with the book (not in the package)
_spec.loader.exec_module(solutions)
SOLUTIONS = solutions.SOLUTIONS

# A wrong answer for each exercise, of the right kind (typed here, not taken from the code).
WRONG = {
    "fingertip-distance": 0.02,
    "eq11a": [1e-3, 1e-3],
    "centre-distance": 0.05,
    "energy-at-alpha": 0.03,
    "hfd-eigenvalue": 500.0,
    "case6-mode": 3.0,
    "critical-kappa-case2": 50.0,
    "unstable-cases-phi": {1, 2, 4, 5},
    "fd-hessian": 2.2,
    "eigenvalue-mm": 1.25,
    "largest-fx-case1": 2.0,
    "one-sliding-finger": None,  # built in the test: case 3 (every finger rolls)
}


def _run_solution(e):
    """Execute an exercise's solution as the book does; return what it printed and its namespace."""
    out, namespace = io.StringIO(), {"check": check, "exercises": exercises}
    with contextlib.redirect_stdout(out):
        exec(SOLUTIONS[e.id].code, namespace)  # noqa: S102
    return out.getvalue(), namespace


def test_at_least_ten_exercises_spanning_the_chapters():
    assert len(EXERCISES) >= 10
    assert len({e.chapter for e in EXERCISES.values()}) >= 8
    for e in EXERCISES.values():
        assert (BOOK / f"{e.chapter}.ipynb").exists(), e.chapter
        assert f'check("{e.id}"' in e.starter and f'check("{e.id}"' in SOLUTIONS[e.id].code


@pytest.mark.parametrize("exercise_id", list(EXERCISES))
def test_each_solution_is_checked_correct(exercise_id):
    printed, _ = _run_solution(EXERCISES[exercise_id])
    assert printed.strip().splitlines()[-1] == "correct"


@pytest.mark.parametrize("exercise_id", list(EXERCISES))
def test_each_checker_rejects_a_wrong_answer_with_a_hint(exercise_id):
    wrong = WRONG[exercise_id] if exercise_id != "one-sliding-finger" else paper.example_grasp(3, 30.0)
    result = check(exercise_id, wrong)
    assert not result and str(result).startswith("not correct: ") and len(result.hint) > 20


@pytest.mark.parametrize("exercise_id", [k for k, e in EXERCISES.items() if e.kind == "number"])
def test_hints_do_not_give_the_answer_away(exercise_id):
    _, namespace = _run_solution(EXERCISES[exercise_id])
    answer = [v for v in namespace.values() if isinstance(v, float | np.floating)]
    for wrong in (WRONG[exercise_id], 1.5 * WRONG[exercise_id], 0.5 * WRONG[exercise_id]):
        hint = check(exercise_id, wrong).hint
        for value in answer:
            for digits in (3, 4, 6):
                assert f"{value:.{digits}g}" not in hint


def test_checkers_point_the_right_way():
    assert "look lower" in check("critical-kappa-case2", 60.0).hint
    assert "look higher" in check("critical-kappa-case2", 40.0).hint
    assert "look lower" in check("largest-fx-case1", 5.0).hint
    assert "look higher" in check("largest-fx-case1", 1.0).hint
    assert "in mm" in check("fingertip-distance", 25.0).hint


@pytest.mark.parametrize("exercise_id", list(EXERCISES))
def test_an_empty_student_cell_answers_no_answer_yet(exercise_id):
    namespace = {"check": check}
    with contextlib.redirect_stdout(io.StringIO()):
        exec(EXERCISES[exercise_id].starter.replace("check(", "result = check("), namespace)  # noqa: S102
    assert str(namespace["result"]) == f"not correct: {exercises.NO_ANSWER}"


def test_bad_answers_and_ids_are_one_line_errors():
    with pytest.raises(UsageError, match="one number"):
        check("critical-kappa-case2", "fifty")
    with pytest.raises(UsageError, match="no exercise"):
        check("nope", 1.0)
    with pytest.raises(UsageError, match="set of case numbers"):
        check("unstable-cases-phi", 3)
    assert "not a grasp" in check("one-sliding-finger", {"objects": []}).hint


def _generator():
    spec = importlib.util.spec_from_file_location("make_exercises", BOOK / "make_exercises.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def _sources(nb):
    return [(c.cell_type, c.source) for c in nb.cells]


def test_the_chapter_and_the_student_notebooks_are_written_from_the_one_source():
    gen = _generator()
    committed = nbformat.read(BOOK / "exercises.ipynb", as_version=4)
    assert _sources(committed) == _sources(gen.book_chapter()), "run python book/make_exercises.py"
    chapters = gen.by_chapter()
    assert sorted(p.stem for p in (BOOK / "student").glob("*.ipynb")) == sorted(chapters)
    for chapter, items in chapters.items():
        stored = nbformat.read(BOOK / "student" / f"{chapter}.ipynb", as_version=4)
        assert _sources(stored) == _sources(gen.student_notebook(chapter, items))


def test_student_notebooks_hold_the_empty_cells_and_no_solution():
    for path in (BOOK / "student").glob("*.ipynb"):
        nb = nbformat.read(path, as_version=4)
        code = [c.source for c in nb.cells if c.cell_type == "code"]
        text = "\n".join(c.source for c in nb.cells)
        starters = [c for c in nb.cells if c.cell_type == "code" and "check(" in c.source]
        # executed as they are: each empty cell says there is no answer yet, and nothing else
        assert all(c.outputs and c.outputs[-1].get("data", {}).get("text/plain", "").strip("'\"")
                   == f"not correct: {exercises.NO_ANSWER}" for c in starters)
        for e in EXERCISES.values():
            assert SOLUTIONS[e.id].code not in text and SOLUTIONS[e.id].text not in text
            if e.chapter == path.stem:
                assert e.starter in code
        assert "{ref}" not in text and "{doc}" not in text  # plain text for Jupyter


def test_the_book_chapter_folds_every_solution():
    nb = nbformat.read(BOOK / "exercises.ipynb", as_version=4)
    text = "\n".join(c.source for c in nb.cells if c.cell_type == "markdown")
    starts = re.findall(r"```\{solution-start\} (ex-[\w-]+)\n:class: dropdown", text)
    assert sorted(starts) == sorted(f"ex-{k}" for k in EXERCISES)
    assert text.count("{solution-end}") == len(EXERCISES)
    assert all(f"{{download}}`student/{c}.ipynb`" in text for c in {e.chapter for e in EXERCISES.values()})
