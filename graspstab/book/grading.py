"""Course assignments graded with Otter-Grader, written from the exercises (the one source).

An *assignment* is a list of exercises of :data:`graspstab.book.exercises.EXERCISES`
(``book/make_assignments.py`` makes one per part of the book).  :func:`master_notebook`
writes it as an Otter master notebook: per exercise one question ``q1``, ``q2``, ...
worth the exercise's ``points``, with

* the statement;
* the answer cell, marked as Otter's solution: in the book's master notebooks
  (``book/assignments/``) the solution's text and code, which ``otter assign`` removes, turning
  the cell into the exercise's starter, the empty cell of the book's student notebooks; in the
  masters this package ships (``graspstab/book/assignments/``, what ``release`` and ``grade`` use)
  the starter itself, for the package holds no solution;
* a public test, the one ``grader.check("q1")`` runs in the student's notebook: it calls
  the exercise's checker and, when the answer is not right, fails with the checker's hint
  (``not correct: ...``), never the answer; it carries no points;
* a hidden test, only in the autograder: the same full check, carrying the points.

Nothing of an exercise is written here: statements, starters, checkers and points come from
:mod:`graspstab.book.exercises`, the solutions from the book (``book/solutions.py``, given to
:func:`master_notebook` by ``book/make_assignments.py``).

:func:`assign` runs ``otter assign`` (the student notebook and the autograder zip);
:func:`release` does it on a shipped master, as ``python -m graspstab release NAME OUTDIR``;
:func:`grade_folder` grades every notebook of a folder with ``otter run``'s engine
(locally, no Docker), each submission in a process of its own (:mod:`graspstab.book.sandbox`), and
returns one row per submission, one column per question, the total, the status and notes, as the
command ``python -m graspstab grade SUBMISSIONS_DIR --out scores.csv`` writes.
"""

from __future__ import annotations

import contextlib
import io
import logging
import os
import re
import sys
import tempfile
import zipfile
from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass
from pathlib import Path

import nbformat
import pandas as pd
import yaml

from ..errors import UsageError, check_writable_folder, describe
from . import sandbox
from .exercises import Exercise

#: The folder of the master notebooks this package ships, without solutions (written by book/make_assignments.py).
#:
#: :meta hide-value:
MASTERS = Path(__file__).resolve().parent / "assignments"

#: The first code cell of every assignment (after Otter's own ``grader = otter.Notebook(...)``).
SETUP = "from graspstab import exercises\nfrom graspstab.exercises import check"

KERNEL = {"kernelspec": {"display_name": "Python 3", "language": "python", "name": "python3"},
          "language_info": {"name": "python"}}

_CHECK_LINE = re.compile(r'^check\("(?P<id>[\w-]+)", (?P<var>\w+)\)$')


def question_names(exercises: Iterable[Exercise]) -> dict[str, Exercise]:
    """The questions of an assignment, ``q1``, ``q2``, ..., in the order given.

    Parameters
    ----------
    exercises : iterable of Exercise
        The assignment's exercises, in order.

    Returns
    -------
    dict
        Question name (``q1``, ``q2``, ...) -> its exercise.

    Examples
    --------
    >>> from graspstab.book.exercises import EXERCISES
    >>> chosen = [EXERCISES["eq11a"], EXERCISES["fd-hessian"]]
    >>> {q: e.id for q, e in question_names(chosen).items()}
    {'q1': 'eq11a', 'q2': 'fd-hessian'}
    """
    return {f"q{k}": e for k, e in enumerate(exercises, start=1)}


def answer_variable(exercise: Exercise) -> str:
    """The name the student's answer is stored in: the one the starter's last line checks.

    Parameters
    ----------
    exercise : Exercise
        An exercise whose starter ends with ``check("ID", NAME)``.

    Returns
    -------
    str
        NAME, the answer's variable.

    Raises
    ------
    UsageError
        When the starter does not end with that line for this
        exercise's id.

    Examples
    --------
    >>> from graspstab.book.exercises import EXERCISES
    >>> answer_variable(EXERCISES["critical-kappa-case2"])
    'kappa'
    """
    m = _CHECK_LINE.match(exercise.starter.splitlines()[-1])
    if m is None or m["id"] != exercise.id:
        raise UsageError(f"exercises[{exercise.id!r}].starter",
                         f'must end with check("{exercise.id}", ANSWER) (got {exercise.starter.splitlines()[-1]!r})')
    return m["var"]


def _solution_cell(e: Exercise, solution_code: str | None) -> str:
    """The master's answer cell: the starter as Otter's prompt, the solution code (or, without one, the
    starter again: an answer cell that runs and answers "no answer yet") as Otter's solution."""
    *prompt, check_line = e.starter.splitlines()
    code = (solution_code or "\n".join([*prompt, f"print({check_line})"])).splitlines()
    if code[-1] != f"print({check_line})":
        raise UsageError(f"solutions[{e.id!r}].code", f"must end with print({check_line})")
    if '"""' in e.starter or any(re.search(r"#\s*(BEGIN|END)\b|#\s*SOLUTION\b|#\s*PROMPT\b", line)
                                 for line in e.starter.splitlines() + code):
        raise UsageError(f"exercises[{e.id!r}]", "holds an Otter marker (a '#' BEGIN/END/SOLUTION/PROMPT comment)")
    return "\n".join(['""" # BEGIN PROMPT', *prompt, '"""  # END PROMPT',
                      "# BEGIN SOLUTION NO PROMPT", *code[:-1], "# END SOLUTION", check_line])


def public_test(e: Exercise) -> str:
    """The test ``grader.check`` runs: the checker's verdict, its hint when the answer is wrong; no points.

    Parameters
    ----------
    e : Exercise
        The question's exercise.

    Returns
    -------
    str
        The test cell's Python source, with Otter's test config.
    """
    var = answer_variable(e)
    return (f'""" # BEGIN TEST CONFIG\npoints: 0\nsuccess_message: correct\n""" # END TEST CONFIG\n'
            f"def test_hint({var}):\n"
            f"    from graspstab.exercises import check\n\n"
            f'    assert {var} is not None, "no {var} yet: run the answer cell above (it assigns {var})"\n'
            f'    result = check("{e.id}", {var})\n'
            f"    assert result, str(result)\n\n\n"
            f"test_hint({var})")


def hidden_test(e: Exercise, question: str) -> str:
    """The autograder's test of ``question``: the exercise's full check, from graspstab's own module.

    It carries the question's points.  Two exercises of an assignment may answer in variables of
    the same name (``distance``; ``H33``, where one's answer passes the other's check): the test notes in the
    graded notebook's namespace which answer it graded, and fails a later question whose variable
    still holds that very object, i.e. whose own cell did not assign it.

    Parameters
    ----------
    e : Exercise
        The question's exercise.
    question : str
        The question's name (``q1`` ...).

    Returns
    -------
    str
        The hidden test cell's Python source, with Otter's config.
    """
    var = answer_variable(e)
    return (f'""" # BEGIN TEST CONFIG\nhidden: true\n""" # END TEST CONFIG\n'
            f"def test_full_check(env, {var}):\n"
            f"    from graspstab.book import exercises\n\n"
            f'    graded = env.setdefault("_graspstab_graded", {{}})\n'
            f'    earlier = graded.setdefault("{var}", {{}})\n'
            f'    assert not any(q != "{question}" and a is {var} for q, a in earlier.items()), (\n'
            f'        "{var} still holds the answer of " + ", ".join(q for q, a in earlier.items() if a is {var}))\n'
            f'    earlier["{question}"] = {var}\n'
            f'    assert exercises.check("{e.id}", {var}).correct\n\n\n'
            f"test_full_check(globals(), {var})")


def master_notebook(name: str, title: str, exercises: Iterable[Exercise],
                    prose: Callable[[str], str] = str, chapters: Callable[[str], str] = str,
                    solutions: Mapping[str, tuple[str, str]] | None = None):
    """The Otter master notebook of an assignment called ``name`` (a file stem: letters, digits, ``_``).

    ``prose`` turns the exercises' MyST markdown into what Jupyter shows (e.g. ``{ref}`` roles into
    plain text); ``chapters`` turns a chapter's file name into its title.  ``solutions`` gives each
    exercise's solution, ``{id: (text, code)}`` (book/solutions.py); without it the master holds none:
    each answer cell is the starter, and the student notebook ``otter assign`` writes is the same.

    Parameters
    ----------
    name : str
        The assignment's name: lower-case letters, digits and _.
    title : str
        The notebook's title.
    exercises : iterable of Exercise
        One question each, in order (at least one).
    prose : callable
        MyST markdown (str) -> the markdown Jupyter shows (str).
    chapters : callable
        A chapter's file name (str) -> its title (str).
    solutions : mapping or None
        Exercise id -> (solution text, solution code); None: none.

    Returns
    -------
    nbformat.NotebookNode
        The master notebook (nbformat 4), cell ids ``NAME-000`` ...

    Raises
    ------
    UsageError
        On a bad name, no exercise, a solution code not ending with
        the check line, or an Otter marker in an exercise.
    """
    if not re.fullmatch(r"[a-z][a-z0-9_]*", name):
        raise UsageError("name", f"an assignment name is lower-case letters, digits and _ (got {name!r})")
    questions = question_names(exercises)
    if not questions:
        raise UsageError("exercises", f"assignment {name!r} has no exercise")
    md, code, raw = nbformat.v4.new_markdown_cell, nbformat.v4.new_code_cell, nbformat.v4.new_raw_cell
    total = sum(e.points for e in questions.values())
    config = {"name": name, "init_cell": True, "check_all_cell": False, "export_cell": False,
              "show_question_points": True, "run_tests": True, "tests": {"files": False, "ok_format": False},
              "generate": {"show_hidden": False}}
    cells = [raw("# ASSIGNMENT CONFIG\n" + yaml.safe_dump(config, sort_keys=False).strip()),
             md(f"# {title}\n\n"
                f"{len(questions)} questions, {total} points. Fill in each answer cell and run it, then run the "
                "`grader.check` cell below it: it says whether the answer is correct, or gives a hint that points at "
                "the mistake without giving the answer away. Submit this notebook (the .ipynb file), saved after "
                "running every cell."),
             code(SETUP)]
    for q, e in questions.items():
        text, solution_code = solutions[e.id] if solutions is not None else (None, None)
        cells += [raw(f"# BEGIN QUESTION\nname: {q}\npoints: {e.points}"),
                  md(f"## Question {q[1:]}: {e.title}\n\nAfter the chapter *{chapters(e.chapter)}*.\n\n"
                     f"{prose(e.statement)}"),
                  raw("# BEGIN SOLUTION"),
                  *([md(f"**Solution.** {prose(text)}")] if text is not None else []),
                  code(_solution_cell(e, solution_code)),
                  raw("# END SOLUTION"),
                  raw("# BEGIN TESTS"),
                  code(public_test(e)),
                  code(hidden_test(e, q)),
                  raw("# END TESTS"),
                  raw("# END QUESTION")]
    for k, c in enumerate(cells):
        c["id"] = f"{name}-{k:03d}"
    nb = nbformat.v4.new_notebook(cells=cells)
    nb.metadata = dict(KERNEL)
    return nb


def master_questions(master: Path) -> dict[str, tuple[str, int]]:
    """``{question: (exercise id, points)}`` of a master notebook, read from its cells.

    Parameters
    ----------
    master : pathlib.Path
        A master notebook, e.g. of :func:`master_notebook`.

    Returns
    -------
    dict
        Question name -> (exercise id, points), in the notebook's
        order.

    Examples
    --------
    >>> questions = master_questions(MASTERS / "beyond_the_paper.ipynb")
    >>> sorted(questions.items())[0]
    ('q1', ('eigenvalue-mm', 1))
    """
    nb = nbformat.read(master, as_version=4)
    found, name = {}, None
    for cell in nb.cells:
        if cell.cell_type == "raw" and cell.source.startswith("# BEGIN QUESTION"):
            fields = dict(line.split(": ", 1) for line in cell.source.splitlines()[1:])
            name, points = fields["name"], int(fields["points"])
        elif name and cell.cell_type == "code" and "test_full_check(" in cell.source:
            found[name] = (re.search(r'check\("([\w-]+)"', cell.source)[1], points)
            name = None
    return found


@dataclass(frozen=True)
class Release:
    """What ``otter assign`` wrote for one assignment."""

    student: Path  # the notebook to hand out (no solutions, the public tests in its metadata)
    solutions: Path  # the notebook with the solutions (the autograder's copy of the master)
    autograder: Path  # the zip ``otter run`` (or Gradescope) grades with: all tests, hidden ones too


@contextlib.contextmanager
def _quiet():
    """Otter's progress messages (print, logging, and what its kernels write to stderr) kept off the terminal."""
    loggers = [logging.getLogger(n) for n in ("otter", "")]
    levels = [lg.level for lg in loggers]
    for lg in loggers:
        lg.setLevel(logging.ERROR)
    sys.stdout.flush()
    sys.stderr.flush()
    saved = os.dup(2)
    try:
        with open(os.devnull, "w") as devnull:
            os.dup2(devnull.fileno(), 2)  # the kernels Otter starts inherit file descriptor 2
            with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(io.StringIO()):
                yield
    finally:
        os.dup2(saved, 2)
        os.close(saved)
        for lg, level in zip(loggers, levels, strict=True):
            lg.setLevel(level)


def assign(master: Path | str, out: Path | str, run_tests: bool = False) -> Release:
    """Run ``otter assign`` on a master notebook, writing ``out/student`` and ``out/autograder``.

    ``run_tests`` has Otter run every test on the solutions first (a few seconds more).

    Parameters
    ----------
    master : pathlib.Path or str
        The master notebook.
    out : pathlib.Path or str
        The folder Otter writes into.
    run_tests : bool
        Whether Otter runs the tests on the solutions.

    Returns
    -------
    Release
        The paths of the student notebook, the solutions notebook and
        the autograder zip.

    Raises
    ------
    UsageError
        When ``master`` is not a file, or Otter did not write exactly
        one autograder zip.
    """
    from otter.assign import main as otter_assign  # otter takes seconds to import: only when assigning

    master, out = Path(master).resolve(), Path(out).resolve()
    if not master.is_file():
        raise UsageError("master", f"no master notebook {master}")
    with _quiet():
        otter_assign(str(master), str(out), no_pdfs=True, no_run_tests=not run_tests)
    zips = sorted((out / "autograder").glob("*.zip"))
    if len(zips) != 1:
        raise UsageError(str(out / "autograder"), f"expected one autograder zip, found {len(zips)}")
    return Release(out / "student" / master.name, out / "autograder" / master.name, zips[0])


def shipped() -> list[str]:
    """The assignments this package releases and grades: the names of the master notebooks it ships.

    Returns
    -------
    list of str
        The names (file stems), sorted.

    Examples
    --------
    >>> shipped()
    ['beyond_the_paper', 'the_paper']
    """
    return sorted(p.stem for p in MASTERS.glob("*.ipynb"))


@dataclass(frozen=True)
class Handout:
    """What ``release`` wrote for one assignment."""

    student: Path  # OUTDIR/NAME.ipynb: the notebook to hand out, under the name its grader cell reads
    autograder: Path  # OUTDIR/NAME-autograder.zip: the tests, hidden ones too (``otter run``, Gradescope)


#: The time stamp of every file in a released autograder zip (zip's earliest): the same release, the same bytes.
ZIP_TIME = (1980, 1, 1, 0, 0, 0)


def _copy_zip(source: Path, target: Path) -> None:
    """``source`` rewritten to ``target`` with its files in name order and one fixed time stamp."""
    with zipfile.ZipFile(source) as z, zipfile.ZipFile(target, "x", zipfile.ZIP_DEFLATED) as out:
        for info in sorted(z.infolist(), key=lambda i: i.filename):
            fixed = zipfile.ZipInfo(info.filename, ZIP_TIME)
            fixed.external_attr, fixed.compress_type = info.external_attr, zipfile.ZIP_DEFLATED
            out.writestr(fixed, z.read(info))


def release(name: str, outdir: Path | str) -> Handout:
    """Release the shipped assignment ``name`` into ``outdir``: its student notebook and its autograder zip.

    Runs ``otter assign`` (without running the tests: the shipped master holds no solution to run
    them on) on ``MASTERS/NAME.ipynb``.  ``outdir`` is made when missing; a file it would overwrite,
    an unknown ``name`` or a folder that cannot be written is a :class:`~graspstab.errors.UsageError`,
    raised before anything is written.

    Parameters
    ----------
    name : str
        A shipped assignment (:func:`shipped`).
    outdir : pathlib.Path or str
        The folder written into.

    Returns
    -------
    Handout
        The paths of ``OUTDIR/NAME.ipynb`` and
        ``OUTDIR/NAME-autograder.zip``.

    Raises
    ------
    UsageError
        As above.
    """
    names = shipped()
    if name not in names:
        raise UsageError("ASSIGNMENT", f"no assignment {name!r} (choose from {', '.join(names)})")
    outdir = Path(outdir)
    handout = Handout(outdir / f"{name}.ipynb", outdir / f"{name}-autograder.zip")
    for path in (handout.student, handout.autograder):
        if path.exists() or path.is_symlink():
            raise UsageError("OUTDIR", f"{path} exists already (remove it, or release into another folder)")
    if outdir.exists() and not outdir.is_dir():
        raise UsageError("OUTDIR", f"{outdir} is a file, not a folder")
    try:
        outdir.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise UsageError("OUTDIR", f"cannot make folder {outdir} ({exc.strerror or exc})") from None
    check_writable_folder(outdir, "OUTDIR")
    with tempfile.TemporaryDirectory(prefix="graspstab-release-") as tmp:
        made = assign(MASTERS / f"{name}.ipynb", Path(tmp) / "release")
        student = nbformat.read(made.student, as_version=4)
        for k, cell in enumerate(student.cells):  # Otter draws random ids for the cells it adds
            cell["id"] = f"{name}-{k:03d}"
        nbformat.write(student, handout.student)
        _copy_zip(made.autograder, handout.autograder)
    return handout


def student_feedback(student: Path | str, question: str, **answers) -> str:
    """What ``grader.check(question)`` prints in the student notebook ``student`` when its namespace holds ``answers``.

    Runs the question's public tests, as the student's notebook does (in a scratch folder, where
    Otter writes its log).

    Parameters
    ----------
    student : pathlib.Path or str
        The student notebook (of :func:`release` or :func:`assign`).
    question : str
        The question checked (``q1`` ...).
    \\*\\*answers : object
        The student's namespace: answer variable -> value.

    Returns
    -------
    str
        What the check cell shows (the repr of Otter's result).
    """
    import otter  # otter takes seconds to import: only when a check is run

    student = Path(student).resolve()
    with tempfile.TemporaryDirectory(prefix="graspstab-check-") as tmp, contextlib.chdir(tmp), _quiet():
        return repr(otter.Notebook(str(student)).check(question, global_env=dict(answers)))


# -- grading a folder ------------------------------------------------------------------------------
def _submissions(folder: Path) -> list[Path]:
    if not folder.exists():
        raise UsageError("SUBMISSIONS_DIR", f"no folder {folder}")
    if not folder.is_dir():
        raise UsageError("SUBMISSIONS_DIR", f"{folder} is a file, not a folder of submissions")
    entries = [p for p in folder.iterdir() if not p.name.startswith(".")]
    if not entries:
        raise UsageError("SUBMISSIONS_DIR", f"{folder} is empty")
    notebooks = sorted(p for p in entries if p.suffix == ".ipynb" and p.is_file())
    if not notebooks:
        raise UsageError("SUBMISSIONS_DIR", f"no notebooks (.ipynb) in {folder}")
    return notebooks


def _assignment_of(path: Path) -> str:
    """The Otter assignment name stored in a submission, checking that it is a readable notebook."""
    try:
        nb = nbformat.read(path, as_version=4)
    except Exception as exc:  # nbformat raises JSON, Unicode, validation and OS errors alike
        raise UsageError("", f"not a readable notebook ({type(exc).__name__}: {exc})", str(path)) from None
    name = (nb.get("metadata", {}).get("otter") or {}).get("assignment_name")
    if not isinstance(name, str):
        raise UsageError("", "not a notebook of an Otter assignment (no assignment name in its metadata; "
                         "hand out the student notebooks `graspstab release` writes)", str(path))
    return name


def _check_out(out: Path) -> None:
    if out.is_dir():
        raise UsageError("--out", f"{out} is a folder; give a file name such as scores.csv")
    if not out.parent.is_dir():
        raise UsageError("--out", f"cannot write {out}: no folder {out.parent}")
    check_writable_folder(out.parent)  # tried, not read off the permission bits (which do not bind root)
    if out.exists() and not os.access(out, os.W_OK):
        raise UsageError("--out", f"cannot write {out}: permission denied")


def _score(value: float) -> str:
    """A score as the CSV shows it: whole points without a decimal point."""
    return f"{value:g}"


def scores_table(rows: list[dict], questions):
    """The table of scores: one row per submission (``{"submission": name, question: points, ...}``,
    optionally ``status`` and ``notes``), one column per question in the given order, ``total``, then
    ``status`` (``graded`` unless given: see :data:`graspstab.book.sandbox.STATUSES`) and ``notes``
    (what happened, when anything did); a pandas DataFrame indexed by submission.

    Parameters
    ----------
    rows : list of dict
        One per submission: ``submission`` (its file name), each
        question's points, and optionally ``status`` and ``notes``.
    questions : iterable of str
        The question names, in column order (a dict by name will do).

    Returns
    -------
    pandas.DataFrame
        Indexed by submission; columns the questions, ``total`` (the
        sum of the points), ``status`` and ``notes``.

    Raises
    ------
    UsageError
        When ``rows`` is not a list of dicts or ``questions`` not
        names.
    """
    if not isinstance(rows, list | tuple) or not all(isinstance(r, dict) for r in rows):
        raise UsageError("rows", f"must be a list of dicts, one a submission (got {describe(rows)})")
    if isinstance(questions, str) or not isinstance(questions, Iterable) or not all(
            isinstance(q, str) for q in questions):
        raise UsageError("questions", "must be the question names, a list or a dict by name "
                         f"(got {describe(questions)})")
    questions = list(questions)
    rows = [{"status": "graded", "notes": "", **row, "total": sum(row[q] for q in questions)} for row in rows]
    return pd.DataFrame(rows, columns=["submission", *questions, "total", "status", "notes"]).set_index("submission")


def scores_csv(table) -> str:
    """The CSV that ``grade --out`` writes: whole points without a decimal point.

    Parameters
    ----------
    table : pandas.DataFrame
        A table of :func:`scores_table`.

    Returns
    -------
    str
        The CSV text, a header line and one line per submission.
    """
    return table.to_csv(float_format="%g")


def _snapshot(folder: Path) -> dict[str, bytes]:
    """Every file directly in ``folder`` and its content (to see what a submission changed)."""
    found = {}
    for p in folder.iterdir():
        try:
            if p.is_file() and not p.is_symlink():
                found[p.name] = p.read_bytes()
        except OSError:
            found[p.name] = b""
    return found


def _changes(before: dict[str, bytes], after: dict[str, bytes]) -> list[str]:
    return ([f"{n} (changed)" for n in sorted(before) if n in after and after[n] != before[n]]
            + [f"{n} (deleted)" for n in sorted(set(before) - set(after))]
            + [f"{n} (created)" for n in sorted(set(after) - set(before))])


def grade_folder(folder: Path | str, out: Path | str | None = None, masters: Path | str = MASTERS,
                 progress: Callable[[str], None] | None = None, note: Callable[[str], None] | None = None, *,
                 timeout: float = sandbox.DEFAULT_TIMEOUT, cell_timeout: float = sandbox.DEFAULT_CELL_TIMEOUT,
                 memory: int = sandbox.DEFAULT_MEMORY, isolation: str = "auto",
                 warn: Callable[[str], None] | None = None):
    """Grade every notebook in ``folder`` with the autograder of its assignment.

    All submissions must belong to one assignment (a master notebook ``masters/NAME.ipynb``).
    Returns a pandas DataFrame, one row per submission file (by name), one column per question
    (the points earned), ``total``, ``status`` and ``notes`` (:func:`scores_table`); writes it to
    ``out`` as CSV when given.  Bad input (no folder, no notebooks, an unreadable one, two
    assignments mixed, an unwritable ``out``, a bad limit, ``isolation="bwrap"`` where bwrap does
    not work) raises :class:`~graspstab.errors.UsageError` before anything is graded.

    Each submission is graded by :func:`graspstab.book.sandbox.run_submission`: in a process of its
    own, on a copy read before any submission ran, within ``timeout`` seconds (``cell_timeout`` per
    cell) and ``memory`` bytes, isolated by bwrap (``isolation``: ``auto``, ``bwrap`` or ``none``;
    ``warn`` gets the one-line warning when it runs unisolated).  ``note`` gets one line per
    submission that did not simply run to the end (its status and what happened).

    Parameters
    ----------
    folder : pathlib.Path or str
        The folder of submitted notebooks (.ipynb).
    out : pathlib.Path or str or None
        The CSV file written (None: none).
    masters : pathlib.Path or str
        The folder of master notebooks (default :data:`MASTERS`).
    progress : callable or None
        Gets one line (str) per submission graded.
    note : callable or None
        Gets one line (str) per submission with a status or notes.
    timeout : float
        Seconds a submission may run in all.
    cell_timeout : float
        Seconds a cell may run.
    memory : int
        Bytes a submission may use.
    isolation : str
        "auto", "bwrap" or "none".
    warn : callable or None
        Gets the warning (str) when submissions run unisolated.

    Returns
    -------
    pandas.DataFrame
        The table of :func:`scores_table`, points per question.

    Raises
    ------
    UsageError
        As above.
    """
    folder, masters = Path(folder), Path(masters)
    sandbox.check_limits(timeout, cell_timeout, memory, isolation)
    if out is not None:
        out = Path(out)
        _check_out(out)
    notebooks = _submissions(folder)
    names = {p: _assignment_of(p) for p in notebooks}
    assignments = sorted(set(names.values()))
    if len(assignments) > 1:
        first = {a: next(p.name for p, n in names.items() if n == a) for a in assignments}
        raise UsageError("SUBMISSIONS_DIR", f"submissions of {len(assignments)} assignments ("
                         + ", ".join(f"{a}: e.g. {f}" for a, f in first.items()) + "); grade each in its own folder")
    master = masters / f"{assignments[0]}.ipynb"
    if not master.is_file():
        raise UsageError("", f"no assignment {assignments[0]!r} (no master notebook {master})",
                         str(notebooks[0]))
    questions = master_questions(master)
    points = {q: float(p) for q, (_, p) in questions.items()}
    mode, warning = sandbox.choose_isolation(isolation)
    if warning and warn:
        warn(warning)
    # every submission as it was handed in, read before any runs: one cannot change what another is graded on
    copies = {}
    for path in notebooks:
        nb = nbformat.read(path, as_version=4)
        nb.metadata["kernelspec"] = dict(KERNEL["kernelspec"])  # this machine's Python, whatever the student's was
        copies[path] = nbformat.writes(nb).encode()
    originals = {p: p.read_bytes() for p in notebooks}
    # what bwrap hides from a submission (where none of what grading needs lies inside): the submissions,
    # the scores' folder, your home
    hide = [folder.resolve(), *([out.resolve().parent] if out is not None else []), Path.home()]
    rows = []
    with tempfile.TemporaryDirectory(prefix="graspstab-grade-") as tmp:
        release = assign(master, Path(tmp) / "release")
        for path in notebooks:
            before = _snapshot(folder)
            # under the name the student notebook had: its first cell, grader = otter.Notebook("NAME.ipynb"),
            # reads that file, and each grader.check cell then grades its question right after the answer
            outcome = sandbox.run_submission(copies[path], master.name, release.autograder, points,
                                             timeout=timeout, cell_timeout=cell_timeout, memory=memory,
                                             isolation=mode, hide=hide)
            changed = _changes(before, _snapshot(folder))
            if changed:
                for p in notebooks:  # put the submissions back as they were handed in
                    with contextlib.suppress(OSError):
                        if not p.is_file() or p.read_bytes() != originals[p]:
                            p.write_bytes(originals[p])
                outcome.notes.append(f"changed files of the submissions folder: {', '.join(changed)} "
                                     "(submissions put back as handed in)")
                if outcome.status == "graded":
                    outcome.status = "tampered"
            row = {"submission": path.name, **outcome.scores, "status": outcome.status,
                   "notes": "; ".join(outcome.notes)}
            rows.append(row)
            total = _score(sum(row[q] for q in questions))
            if progress:
                progress(f"graded {path.name}: {total} of {_score(sum(points.values()))} points"
                         + ("" if outcome.status == "graded" else f" ({outcome.status})"))
            if note and (outcome.status != "graded" or outcome.notes):
                note(f"{path.name}: {outcome.status}: {'; '.join(outcome.notes)}")
    table = scores_table(rows, questions)
    if out is not None:
        try:
            out.write_text(scores_csv(table))
        except OSError as exc:
            raise UsageError("--out", f"cannot write {out} ({exc.strerror or exc})") from None
    return table


from ..core.args import check_module  # noqa: E402 - after the definitions it wraps

check_module(globals())
