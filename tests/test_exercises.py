"""Exercises: every checker with a right and a wrong answer; the chapter and student notebooks in step."""

import contextlib
import io
import json
import math
import re
from pathlib import Path

import nbformat
import numpy as np
import pytest

import graspstab as gs
from book import make_exercises, solutions  # the worked solutions, with the book (not in the package)
from graspstab import exercises, paper
from graspstab.core import hessians
from graspstab.core.grasp_file import dumps
from graspstab.errors import UsageError
from graspstab.exercises import EXERCISES, check

ROOT = Path(__file__).resolve().parents[1]
BOOK = ROOT / "book"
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
    "line-contact-limit": 500.0,
    "lowest-frequency": 10.0,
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


# -- the answer the book prints is accepted, a near miss is told so, a unit slip is named --------------------------
def _printed(notebook: str) -> str:
    """Everything a stored notebook printed, its code cells' text outputs one after another."""
    nb = nbformat.read(BOOK / f"{notebook}.ipynb", as_version=4)
    return "\n".join(o.get("text", "") or o.get("data", {}).get("text/plain", "")
                     for c in nb.cells if c.cell_type == "code" for o in c.outputs)


def _solution_printed(exercise_id: str) -> str:
    """What the exercise's folded solution printed in the stored exercises chapter."""
    nb = nbformat.read(BOOK / "exercises.ipynb", as_version=4)
    cell = next(c for c in nb.cells if c.cell_type == "code" and c.source == SOLUTIONS[exercise_id].code)
    return "\n".join(o.get("text", "") for o in cell.outputs)


def _found(text: str, pattern: str, convert=float) -> list:
    found = [convert(*m.groups()) for m in re.finditer(pattern, text, re.M)]
    assert found, f"{pattern!r} is no longer printed"
    return found


def _mm(*xs):
    """A vector printed in mm, as a student types it in m (a product by 1e-3, with its rounding)."""
    return [float(x) * 1e-3 for x in xs]


def _significant(x: float, figures: int) -> float:
    return float(f"{x:.{figures - 1}e}")


def _answers_printed_by_the_book(exercise_id: str) -> list:
    """Every value the book prints as this exercise's answer, read from the stored notebooks (not the checkers)."""
    solution = _solution_printed(exercise_id)
    model = solutions.model_answer(exercise_id)
    return {
        "fingertip-distance": lambda: _found(solution, r"^(\S+) m$")
        + [sum(_found(_printed("formulation"), r"1/kappa_c11 \+ 1/kappa_f11 = (\S+) mm \+ (\S+) mm", _mm)[0])],
        "eq11a": lambda: _found(_printed("displacement"), r"\(11\.a\): delta x_c11 = \[\s*(\S+)\s+(\S+)\] mm", _mm),
        "centre-distance": lambda: [_significant(model, 4)],  # printed nowhere: the model at the figures needed
        "energy-at-alpha": lambda: _found(solution, r"^U = (\S+) mJ$", lambda x: float(x) * 1e-3),
        "hfd-eigenvalue": lambda: _found(solution, r"^([-+.\de]+)$"),
        "case6-mode": lambda: _found(solution, r"^H33 = (\S+),")
        + _found(_printed("instructors"), r"case6-mode's answer: H33 = (\S+)$"),
        "critical-kappa-case2": lambda: _found(solution, r"^(\S+) 1/m$")
        + _found(_printed("examples"), r"^Figure 6, case 2: .*\n(?:.*\n)*?critical kappa_co in .*: (\S+) 1/m$")
        + _found(_printed("design"), r"^case 2: .* \| (\S+) \| at pi/3"),
        "unstable-cases-phi": lambda: _found(solution, r"^\[(.*)\]$", lambda x: {int(c) for c in x.split(",")}),
        "fd-hessian": lambda: _found(solution, r"^([-+.\de]+)$"),
        "eigenvalue-mm": lambda: _found(solution, r"^([-+.\de]+)$")
        + _found(_printed("eigenvalues"), r"lengths in mm, energy in J \(in J/mm\^2, J/mm, J\):\n\s+\[\s*(\S+)"),
        "largest-fx-case1": lambda: _found(solution, r"^(\S+) N$"),
        "one-sliding-finger": lambda: [model],  # a grasp: the solution's own
        "line-contact-limit": lambda: _found(solution, r"^limit = (\S+) N/m\^2;"),
        "lowest-frequency": lambda: _found(solution, r"^45 1/m: (\S+) Hz;"),
    }[exercise_id]()


def test_every_exercise_has_its_printed_answer_and_a_unit_slip_in_these_tests():
    assert set(EXERCISES) == set(WRONG) == set(SLIPS)


@pytest.mark.parametrize("exercise_id", list(EXERCISES))
def test_the_answer_the_book_prints_is_accepted_at_its_printed_precision(exercise_id):
    printed = _answers_printed_by_the_book(exercise_id)
    for answer in printed:
        assert check(exercise_id, answer), (answer, check(exercise_id, answer))


@pytest.mark.parametrize("exercise_id", [k for k, e in EXERCISES.items() if e.kind in ("number", "vector")])
def test_a_relative_error_of_1e_3_is_rejected_as_close_not_as_a_concept(exercise_id):
    for right in _answers_printed_by_the_book(exercise_id) + [solutions.model_answer(exercise_id)]:
        right = np.asarray(right, float)
        size = float(np.linalg.norm(right))
        for sign in (1.0, -1.0):
            wrong = right + sign * 1e-3 * size * (np.ones_like(right) / np.sqrt(right.size))
            result = check(exercise_id, wrong.tolist() if right.ndim else float(wrong))
            assert not result and result.hint.startswith("close, but"), (wrong, result)


@pytest.mark.parametrize("exercise_id", [k for k, e in EXERCISES.items() if e.kind not in ("number", "vector")])
def test_a_near_miss_of_a_set_or_a_grasp_is_rejected(exercise_id):
    if EXERCISES[exercise_id].kind == "set of cases":
        right = _answers_printed_by_the_book(exercise_id)[0]
        assert not check(exercise_id, right ^ {max(right)})  # one case short
        assert not check(exercise_id, right | {6})  # one too many
    else:
        near = json.loads(dumps(paper.example_grasp(2, 30.0)))
        near["objects"][0]["fingers"][0]["friction"] = False  # a second sliding finger on object 1
        assert "exactly one frictionless finger" in check(exercise_id, near).hint


def _grasp_in_mm():
    doc = json.loads(dumps(paper.example_grasp(2, 30.0)))
    for obj in doc["objects"]:
        for surface in [obj["contact"], *obj["fingers"]]:
            surface["position"] = [1e3 * x for x in surface["position"]]
    return doc


def _hfd_eigenvalue_in_mm(_):
    """H^fd = w u u^T (eq 25): with lengths in mm, u's length rows scale by 1e-3 (built here from the solution's u)."""
    ns = {"check": check, "exercises": exercises}
    with contextlib.redirect_stdout(io.StringIO()):
        exec(SOLUTIONS["hfd-eigenvalue"].code, ns)  # noqa: S102
    u = ns["u"] * np.array([1e-3, 1e-3, 1.0, 1e-3, 1e-3])
    return float(ns["fr"].K[1] ** 2 / hessians.sliding_margin(ns["fr"]) * (u @ u))


def _set_with_phi_in_degrees(_):
    return {c for c in paper.CASES if paper.critical_curvature(c, phi=np.deg2rad(0.8)) is not None}


PER_DEGREE = (np.pi / 180.0) ** 2
#: For each exercise, the right answer with a unit slipped, and the word the hint must name it by.
SLIPS = {
    "fingertip-distance": (lambda x: x * 1e3, "in mm"),
    "eq11a": (lambda x: (np.asarray(x) * 1e3).tolist(), "in mm"),
    "centre-distance": (lambda x: x * 1e3, "in mm"),
    "energy-at-alpha": (lambda x: x * 1e3, "in mJ"),
    "hfd-eigenvalue": (_hfd_eigenvalue_in_mm, "in mm"),
    "case6-mode": (lambda x: x * PER_DEGREE, "per degree"),
    "critical-kappa-case2": (lambda x: x * 1e-3, "in 1/mm"),
    "unstable-cases-phi": (_set_with_phi_in_degrees, "degrees"),
    "fd-hessian": (lambda x: x * PER_DEGREE, "per degree"),
    "eigenvalue-mm": (lambda x: float(gs.eigenvalues(paper.example_grasp(2, 30.0))[0]), "lengths in m"),
    "largest-fx-case1": (lambda x: x * 1e3, "in mN"),
    "one-sliding-finger": (lambda x: _grasp_in_mm(), "look like mm"),
    "line-contact-limit": (lambda x: x * 1e-3, "1/mm"),
    "lowest-frequency": (lambda x: x * 2 * np.pi, "rad/s"),
}


@pytest.mark.parametrize("exercise_id", list(EXERCISES))
def test_a_unit_slip_is_named_as_such(exercise_id):
    slip, word = SLIPS[exercise_id]
    result = check(exercise_id, slip(_answers_printed_by_the_book(exercise_id)[0]))
    assert not result and word in result.hint, result


@pytest.mark.parametrize("exercise_id", list(EXERCISES))
def test_a_list_given_for_a_number_is_refused_with_a_clear_message(exercise_id):
    e = EXERCISES[exercise_id]
    answer = _answers_printed_by_the_book(exercise_id)[0]
    if e.kind == "number":
        with pytest.raises(UsageError, match=r"^answer: .* must be one number, not a list .*without the brackets$"):
            check(exercise_id, [answer])
        with pytest.raises(UsageError, match="not an array"):
            check(exercise_id, np.array([answer]))
        assert check(exercise_id, np.float64(answer)) and check(exercise_id, np.array(answer))  # 0-d is a number
    elif e.kind == "vector":
        assert "a vector of two numbers" in check(exercise_id, answer[0]).hint
    elif e.kind == "set of cases":
        with pytest.raises(UsageError, match="set of case numbers"):
            check(exercise_id, 3)
    else:
        assert "give a graspstab.Grasp" in check(exercise_id, [answer]).hint


@pytest.mark.parametrize("exercise_id", [k for k, e in EXERCISES.items() if e.kind == "number"])
def test_the_tolerance_follows_the_figures_given(exercise_id):
    right = float(solutions.model_answer(exercise_id))
    stated = re.search(r"(?<!down )to (?:a relative )?\$10\^\{-(\d)\}\$", EXERCISES[exercise_id].statement)
    if stated is None:
        # four figures, correctly rounded, always pass; claiming seven and missing the seventh does not
        assert check(exercise_id, _significant(right, 4))
        seven = _significant(right, 7)
        assert check(exercise_id, seven)
        wrong7 = seven + 3 * 10.0 ** (math.floor(math.log10(abs(seven))) - 6)
        assert "not within the precision you gave (7 significant figures)" in check(exercise_id, wrong7).hint
        three = check(exercise_id, _significant(right, 3))
        assert three or "give at least 4" in three.hint
    else:  # the exercise asks for a precision: fewer figures than that are told how many to give
        result = check(exercise_id, _significant(right, 3))
        assert not result and re.search(r"cannot show it to .* as asked: give at least \d+", result.hint)


def test_float32_and_mm_products_keep_the_figures_they_were_typed_with():
    assert check("hfd-eigenvalue", np.float32(701.4283))
    assert check("eq11a", np.array([-2.75156, 0.435050], dtype=np.float32) * np.float32(1e-3))
    assert check("line-contact-limit", 2700)  # an integer: its trailing zeros are not figures


def test_the_new_exercises_agree_with_independent_computations():
    # the line contact: f_x kappa_co^2 from the paper's example parameters, eqs (31)-(35): 3 N, 30 1/m
    assert check("line-contact-limit", 3.0 * 30.0**2)
    # the frequency: omega^2 as the eigenvalues of M0^-1 H (a general eigensolver, not eigh)
    from graspstab import dynamics

    g = paper.example_grasp(2, 45.0, inertia=True)
    omega2 = np.sort(np.linalg.eigvals(np.linalg.solve(dynamics.mass_matrix(g), gs.hessian(g))).real)
    assert check("lowest-frequency", float(np.sqrt(omega2[0]) / (2 * np.pi)))


def test_the_books_fewer_figures_of_an_exercise_that_asks_for_more_are_told_how_many():
    for shown in _found(_printed("examples"), r"critical kappa_co: case 1: \S+ 1/m, case 2: (\S+) 1/m"):
        assert "give at least 8" in check("critical-kappa-case2", shown).hint


def _generator():
    return make_exercises


def _sources(nb):
    return [(c.cell_type, c.source) for c in nb.cells]


def test_the_chapter_and_the_student_notebooks_are_written_from_the_one_source():
    gen = _generator()
    committed = nbformat.read(BOOK / "exercises.ipynb", as_version=4)
    assert _sources(committed) == _sources(gen.book_chapter()), "run python -m book.make_exercises"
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


# -- the student reviewer's findings (issue 17), kept as regression tests -------------------------------------------
def test_hints_name_the_mistake_a_student_made():
    assert "difference of the radii" in check("centre-distance", 1 / 30 - 1 / 45).hint
    assert "sum of the curvatures" in check("centre-distance", 75.0).hint
    assert "opposite way" in check("eq11a", [2.75156e-3, -4.35050e-4]).hint  # the book's vector, negated
    below = check("energy-at-alpha", 0.03).hint
    assert "raises the total" in below and "compressed further" not in below  # two of the springs relax


def test_a_force_that_breaks_condition_20_is_told_to_look_lower():
    for f_x in (12.5, 12.5000001, 13.0, 20.0):  # k_y / kappa~ = 500 / 40 N: the sliding fingers' limit
        assert "look lower" in check("largest-fx-case1", f_x).hint


def test_a_hint_echoes_the_answer_with_the_figures_it_was_given_with():
    assert "f_x = 3.125002 N" in check("largest-fx-case1", 3.125002).hint
    assert "kappa_co = 53.497944 1/m" in check("critical-kappa-case2", 53.497944).hint


def test_case_6s_constant_eigenvalue_is_the_smallest_from_1_to_100_but_not_at_0_5():
    for kappa, smallest in ((1.0, True), (30.0, True), (100.0, True), (0.5, False)):
        a = gs.analyze(paper.example_grasp(6, kappa))
        assert bool(np.isclose(a.eigenvalues[0], a.hessian[2, 2], rtol=1e-12, atol=0)) == smallest, kappa


def test_the_eigenvalue_of_the_grasp_rewritten_in_mm_is_named_a_unit_slip():
    # the eigenvalues chapter prints the grasp rewritten in mm (energy in N mm): its smallest eigenvalue
    shown = _found(_printed("eigenvalues"), r"^paper's, mm, mJ: \[\s*(\S+)")[0]
    assert "energy in N mm" in check("eigenvalue-mm", shown).hint


def test_the_wrong_way_scaling_and_the_si_value_are_told_apart_where_the_figures_allow():
    from graspstab.design import margin

    g = paper.example_grasp(2, 30.0)
    si = float(np.linalg.eigvalsh(gs.hessian(g))[0])
    D = np.diag([1e3, 1e3, 1.0, 1e3, 1e3])  # the lengths' rows and columns multiplied instead of divided
    wrong_way = float(np.linalg.eigvalsh(D @ gs.hessian(g) @ D)[0])
    assert "scaled the wrong way" in check("eigenvalue-mm", wrong_way).hint
    assert "lengths in m:" in check("eigenvalue-mm", si).hint
    assert "or with H scaled the wrong way" in check("eigenvalue-mm", _significant(si, 5)).hint
    assert margin  # the module the checker uses is not the one this test computes with


def test_a_sign_or_a_factor_of_2_in_a_second_derivative_is_named():
    for exercise_id in ("case6-mode", "fd-hessian"):
        right = _answers_printed_by_the_book(exercise_id)[0]
        assert "sign is wrong" in check(exercise_id, -right).hint
        assert "factor of 2 too large" in check(exercise_id, 2 * right).hint
        assert "factor of 2 too small" in check(exercise_id, right / 2).hint


def test_answers_of_other_forms_that_are_right_are_accepted_or_told_what_to_give():
    from decimal import Decimal

    assert check("fingertip-distance", Decimal("0.0250")) and check("fingertip-distance", np.float32(0.025))
    with pytest.raises(UsageError, match="finite number"):
        check("fingertip-distance", Decimal("NaN"))
    assert check("unstable-cases-phi", [1, 2, 3, 4, 1, 2, 3])  # repeats are fine
    text = dumps(paper.example_grasp(2, 30.0))
    assert "text of a grasp file" in check("one-sliding-finger", text).hint
