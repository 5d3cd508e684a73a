"""Course assignments with Otter-Grader: master notebooks in step with the exercises, otter assign, grading.

`otter assign` runs once per test session on every master notebook (the `releases` fixture); the
folders of submissions are graded by the command line, several submissions in one run.  Expected
scores are derived from the exercises' points, never copied from a run.
"""

import csv
import importlib
import json
import os
import re
import subprocess
import sys
import time
import zipfile
from pathlib import Path

import nbformat
import numpy as np
import pytest

from graspstab import exercises
from graspstab.book import grading
from graspstab.exercises import EXERCISES, check

ROOT = Path(__file__).resolve().parents[1]
BOOK = ROOT / "book"
MASTERS = BOOK / "assignments"


def _book_module(name):
    return importlib.import_module(f"book.{name}")


def _generator():
    return _book_module("make_assignments")


solutions = _book_module("solutions")  # the worked solutions, with the book (not in the package)
SOLUTIONS = solutions.SOLUTIONS


@pytest.fixture(scope="session")
def releases(tmp_path_factory):
    """otter assign on every committed master notebook: {name: Release}."""
    out = tmp_path_factory.mktemp("releases")
    return {p.stem: grading.assign(p, out / p.stem) for p in sorted(MASTERS.glob("*.ipynb"))}


def _questions(name):
    """{question: exercise} of an assignment, from its master notebook."""
    return {q: EXERCISES[i] for q, (i, _) in grading.master_questions(MASTERS / f"{name}.ipynb").items()}


def _model_answers():
    """Each exercise's model answer: its solution code run as the book runs it."""
    return {e.id: solutions.model_answer(e.id) for e in EXERCISES.values()}


def test_master_notebooks_are_written_from_the_one_source():
    gen = _generator()
    written = gen.masters()
    assert sorted(p.stem for p in MASTERS.glob("*.ipynb")) == sorted(written), "run python -m book.make_assignments"
    for name, nb in written.items():
        stored = nbformat.read(MASTERS / f"{name}.ipynb", as_version=4)
        assert [(c.cell_type, c.source) for c in stored.cells] == [(c.cell_type, c.source) for c in nb.cells], name
    # every exercise is one question of one assignment, worth the exercise's points
    seen = [i for name in written for i, _ in grading.master_questions(MASTERS / f"{name}.ipynb").values()]
    assert sorted(seen) == sorted(EXERCISES)
    for name in written:
        for i, points in grading.master_questions(MASTERS / f"{name}.ipynb").values():
            assert points == EXERCISES[i].points
    assert {e.points for e in EXERCISES.values()} == {1, 2}  # not all equal: a lost question shows which


def test_otter_assign_writes_student_notebooks_without_any_solution(releases):
    answers = _model_answers()
    assert sorted(releases) == sorted(p.stem for p in MASTERS.glob("*.ipynb")) and len(releases) >= 2
    for name, release in releases.items():
        questions = _questions(name)
        text = release.student.read_text()  # the whole file: cells and the public tests in its metadata
        nb = nbformat.reads(text, as_version=4)
        answer_cells = [c.source for c in nb.cells if "otter_answer_cell" in c.metadata.get("tags", [])]
        assert answer_cells == [e.starter for e in questions.values()]  # the book's empty cells, as they are
        assert [c.source for c in nb.cells if c.source.startswith("grader.check(")] == [
            f'grader.check("{q}")' for q in questions]
        assert nb.metadata["otter"]["assignment_name"] == name
        for e in questions.values():
            assert SOLUTIONS[e.id].text not in text and "Solution." not in text
            lines = [line.strip() for line in SOLUTIONS[e.id].code.splitlines()]
            for line in lines[:-1]:  # the last line prints check(...), as the starter does
                if line and not line.startswith(("import ", "from ")) and line not in e.starter:
                    assert json.dumps(line)[1:-1] not in text, (name, e.id, line)
            value = answers[e.id]
            numbers = np.atleast_1d(np.asarray(value, float)) if e.kind in ("number", "vector") else []
            for v in numbers:
                for digits in (4, 6, 9):
                    assert f"{v:.{digits}g}" not in text, (name, e.id, v)
        assert "BEGIN SOLUTION" not in text and "test_full_check" not in text and "hidden=True" not in text


def test_otter_assign_writes_an_autograder_zip_with_the_hidden_tests_and_points(releases):
    for name, release in releases.items():
        with zipfile.ZipFile(release.autograder) as z:
            names = set(z.namelist())
            for q, e in _questions(name).items():
                test = z.read(f"tests/{q}.py").decode()
                assert f'check(\'{e.id}\'' in test and "hidden=True" in test and "test_full_check" in test
                assert re.search(r"^points = (\d+)$", test, re.M)[1] == str(e.points)
        assert {"run_autograder", "otter_config.json"} <= names


def test_grader_check_gives_the_checkers_hint_and_never_the_answer(releases, tmp_path, monkeypatch):
    import otter

    monkeypatch.chdir(tmp_path)  # Otter writes its log next to the notebook being checked
    release = releases["the_paper"]
    grader = otter.Notebook(str(release.student))
    questions = _questions("the_paper")
    q = next(q for q, e in questions.items() if e.id == "critical-kappa-case2")
    for wrong in (60.0, 45.0):
        result = grader.check(q, global_env={"kappa": wrong})
        hint = str(check("critical-kappa-case2", wrong))
        assert not result.passed_all and hint.startswith("not correct: ") and hint in repr(result)
    assert grader.check(q, global_env={"kappa": _model_answers()["critical-kappa-case2"]}).passed_all
    assert exercises.NO_ANSWER in repr(grader.check(q, global_env={"kappa": ...}))


def _submission(release, questions, answers, path):
    """A copy of the student notebook with each question's cell replaced by answers[q] (None: left as it is)."""
    nb = nbformat.read(release.student, as_version=4)
    cells = iter(c for c in nb.cells if "otter_answer_cell" in c.metadata.get("tags", []))
    for q, cell in zip(questions, cells, strict=True):
        if answers.get(q) is not None:
            cell.source = answers[q]
    nbformat.write(nb, path)


def _grade(folder, out, *options):
    return subprocess.run([sys.executable, "-m", "graspstab", "grade", str(folder), "--out", str(out), *options],
                          capture_output=True, text=True, timeout=600)


def test_a_folder_of_submissions_grades_to_the_expected_csv(releases, tmp_path):
    release, questions = releases["the_paper"], _questions("the_paper")
    points = {q: e.points for q, e in questions.items()}
    model = {q: SOLUTIONS[e.id].code for q, e in questions.items()}
    wrong_q = next(q for q, e in questions.items() if e.id == "critical-kappa-case2")
    # fd-hessian answers in H33, as case6-mode does, and its right answer is the same number: the cell
    # that raises must not be graded on case6-mode's H33 left over
    raise_q = next(q for q, e in questions.items() if e.id == "fd-hessian")
    shared = [q for q, e in questions.items() if grading.answer_variable(e) == "H33"]
    assert len(shared) == 2 and raise_q in shared
    subs = tmp_path / "submissions"
    subs.mkdir()
    _submission(release, questions, model, subs / "ada.ipynb")
    _submission(release, questions, {}, subs / "blank.ipynb")
    _submission(release, questions, model | {wrong_q: 'kappa = 50.0\ncheck("critical-kappa-case2", kappa)'},
                subs / "one_wrong.ipynb")
    _submission(release, questions, model | {raise_q: 'raise RuntimeError("a bug in my code")\n' + model[raise_q]},
                subs / "raises.ipynb")
    # a submission that ends its own kernel keeps what it earned before (fd-hessian is the last question),
    # is marked crashed, and the others are graded all the same
    assert list(questions)[-1] == raise_q
    _submission(release, questions, model | {raise_q: "import os\nos._exit(1)"}, subs / "crash.ipynb")
    start = time.perf_counter()
    run = _grade(subs, tmp_path / "scores.csv")
    per_submission = (time.perf_counter() - start) / 5
    assert run.returncode == 0, run.stderr
    assert [line for line in run.stderr.splitlines() if " warning: " not in line] == [
        "graspstab grade: note: crash.ipynb: crashed: its kernel died (the code ended or crashed its own process); "
        "scored what it earned before"]
    full = sum(points.values())
    expected = {"ada.ipynb": points,
                "blank.ipynb": dict.fromkeys(points, 0),
                "crash.ipynb": points | {raise_q: 0},
                "one_wrong.ipynb": points | {wrong_q: 0},
                "raises.ipynb": points | {raise_q: 0}}
    with open(tmp_path / "scores.csv", newline="") as f:
        rows = list(csv.reader(f))
    assert rows[0] == ["submission", *questions, "total", "status", "notes"]
    assert [r[0] for r in rows[1:]] == sorted(expected)
    for row in rows[1:]:
        want = expected[row[0]]
        assert [float(x) for x in row[1:-2]] == [*map(float, want.values()), float(sum(want.values()))], row[0]
        assert row[-2:] == (["crashed", "its kernel died (the code ended or crashed its own process); scored what it "
                             "earned before"] if row[0] == "crash.ipynb" else ["graded", ""]), row[0]
    assert float(rows[2][-3]) == 0 and float(rows[4][-3]) == full - points[wrong_q] < full
    assert f"graded ada.ipynb: {full} of {full} points" in run.stdout
    # each submission in a process (and a bwrap) of its own: about 1 s of CPU more than Otter alone (13.4 s against
    # 12.4 s for one); 30 s on a machine to itself, more when others share its cores (measured on 2 cores: 49 s per
    # submission at a load average of 8, 61 s at 13)
    busy = max(1.0, os.getloadavg()[0] / (os.cpu_count() or 1))
    assert per_submission < 30 * busy, f"{per_submission:.1f} s per submission (load {busy:.1f} per core)"


def test_model_answers_get_full_marks_in_every_assignment(releases, tmp_path):
    for name in releases:
        if name == "the_paper":
            continue  # graded above, with the other submissions
        questions = _questions(name)
        subs = tmp_path / name
        subs.mkdir()
        _submission(releases[name], questions, {q: SOLUTIONS[e.id].code for q, e in questions.items()},
                    subs / "model.ipynb")
        # unisolated, on purpose: the one-line warning says so, and the scores are the same
        run = _grade(subs, tmp_path / f"{name}.csv", "--isolation", "none")
        assert run.returncode == 0, run.stderr
        assert run.stderr == ("graspstab grade: warning: --isolation none: submissions run unisolated: their code can "
                              "read, change and delete your files and use the network; only the time and memory "
                              "limits apply\n")
        rows = list(csv.reader((tmp_path / f"{name}.csv").open()))
        assert rows[1][-2:] == ["graded", ""]
        assert [float(x) for x in rows[1][1:-2]] == [*(float(e.points) for e in questions.values()),
                                                   float(sum(e.points for e in questions.values()))]


def _bad_inputs(tmp_path, releases):
    empty = tmp_path / "empty"
    empty.mkdir()
    no_notebooks = tmp_path / "no_notebooks"
    no_notebooks.mkdir()
    (no_notebooks / "notes.txt").write_text("not a notebook")
    corrupt = tmp_path / "corrupt"
    corrupt.mkdir()
    (corrupt / "good.ipynb").write_bytes(releases["the_paper"].student.read_bytes())
    (corrupt / "broken.ipynb").write_text('{"cells": [')
    foreign = tmp_path / "foreign"
    foreign.mkdir()
    (foreign / "design.ipynb").write_bytes((BOOK / "student" / "design.ipynb").read_bytes())
    mixed = tmp_path / "mixed"
    mixed.mkdir()
    for name, release in releases.items():
        (mixed / f"{name}.ipynb").write_bytes(release.student.read_bytes())
    unknown = tmp_path / "unknown"
    unknown.mkdir()
    nb = nbformat.read(releases["the_paper"].student, as_version=4)
    nb.metadata["otter"]["assignment_name"] = "homework_99"
    nbformat.write(nb, unknown / "x.ipynb")
    ok = corrupt.parent / "mixed"
    return [
        (tmp_path / "missing", tmp_path / "s.csv", "no folder"),
        (tmp_path / "corrupt" / "good.ipynb", tmp_path / "s.csv", "is a file, not a folder"),
        (empty, tmp_path / "s.csv", "is empty"),
        (no_notebooks, tmp_path / "s.csv", "no notebooks (.ipynb)"),
        (corrupt, tmp_path / "s.csv", "broken.ipynb: not a readable notebook"),
        (foreign, tmp_path / "s.csv", "design.ipynb: not a notebook of an Otter assignment"),
        (mixed, tmp_path / "s.csv", "submissions of 2 assignments"),
        (unknown, tmp_path / "s.csv", "no assignment 'homework_99'"),
        (ok, tmp_path / "no_such_folder" / "s.csv", "no folder"),
        (ok, tmp_path, "is a folder; give a file name"),
    ]


def test_bad_input_is_exit_2_and_one_line_naming_the_problem(releases, tmp_path, capsys):
    from graspstab import cli

    for folder, out, message in _bad_inputs(tmp_path, releases):
        assert cli.main(["grade", str(folder), "--out", str(out)]) == 2, message
        captured = capsys.readouterr()
        assert captured.out == "" and captured.err.count("\n") == 1, captured.err
        assert captured.err.startswith("graspstab grade: error: ") and message in captured.err, captured.err
    assert not (tmp_path / "s.csv").exists()
    # and from a real process: no traceback
    run = _grade(tmp_path / "missing", tmp_path / "s.csv")
    assert run.returncode == 2 and run.stderr.count("\n") == 1 and "Traceback" not in run.stderr
