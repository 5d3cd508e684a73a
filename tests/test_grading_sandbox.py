"""Grading that a submission cannot harm: hostile notebooks graded beside honest ones.

One folder of submissions is graded once (module fixture ``hostile``), by the command line with
``--isolation auto``: two honest submissions (``ada``, ``victim``) beside one that loops, forks and
allocates 4 GiB (``loop``), one that writes, deletes and reads files outside its folder, connects to a
port the test listens on and overwrites ``victim.ipynb`` (``files``), and one that kills its kernel
(``crash``).  Where bwrap works here the tests assert containment (each hostile act fails, the scores
show it); where it does not, they assert the warning and what the other limits still guarantee
(``GRASPSTAB_TEST_ISOLATION=none`` has them do so here).
Expected scores come from the exercises' points, never from a run.
"""

import csv
import os
import socket
import subprocess
import sys
import tempfile
import threading
from pathlib import Path

import nbformat
import pytest
from test_grading import SOLUTIONS, solutions  # book/solutions.py: the worked solutions

from graspstab.book import grading, sandbox
from graspstab.exercises import EXERCISES

ROOT = Path(__file__).resolve().parents[1]
MASTER = ROOT / "book" / "assignments" / "the_paper.ipynb"
QUESTIONS = {q: EXERCISES[i] for q, (i, _) in grading.master_questions(MASTER).items()}
POINTS = {q: e.points for q, e in QUESTIONS.items()}
FULL = sum(POINTS.values())
MODEL = {q: SOLUTIONS[e.id].code for q, e in QUESTIONS.items()}
CELL_TIMEOUT = 30  # s: well above an honest cell on a loaded 2-core machine, and what the endless loop costs
FORKS = 20  # the forked processes' own bound
SLEEP = "4321.5"  # the forked processes sleep this long: their command line marks them
MARKER = "HOSTILE-OUTPUT-7f3a"
#: GRASPSTAB_TEST_ISOLATION=none runs the hostile folder unisolated, as where bwrap does not work (GitHub's runners)
ISOLATION = os.environ.get("GRASPSTAB_TEST_ISOLATION", "auto")
BWRAP = ISOLATION != "none" and sandbox.probe_bwrap() is None


def _q(exercise_id):
    return next(q for q, e in QUESTIONS.items() if e.id == exercise_id)


def _submission(student, answers, path):
    """The student notebook with each question's answer cell replaced by answers[q] (None: left as it is)."""
    nb = nbformat.read(student, as_version=4)
    cells = [c for c in nb.cells if "otter_answer_cell" in c.metadata.get("tags", [])]
    for q, cell in zip(QUESTIONS, cells, strict=True):
        if answers.get(q) is not None:
            cell.source = answers[q]
    nbformat.write(nb, path)


def _grade(folder, out, *options):
    return subprocess.run([sys.executable, "-m", "graspstab", "grade", str(folder), "--out", str(out), *options],
                          capture_output=True, text=True, timeout=1800)


def _rows(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    return {r["submission"]: r for r in rows}


def _points(row):
    return {q: float(row[q]) for q in QUESTIONS}


def _sleepers():
    """The processes that the forked children became (their command line holds SLEEP)."""
    found = []
    for pid in filter(str.isdigit, os.listdir("/proc")):
        try:
            cmd = Path(f"/proc/{pid}/cmdline").read_bytes().split(b"\0")
        except OSError:
            continue
        if SLEEP.encode() in cmd:
            found.append(int(pid))
    return found


class _Server:
    """A port on 127.0.0.1 that answers each connection with ``reply`` and counts them."""

    def __init__(self, reply: bytes):
        self.sock = socket.create_server(("127.0.0.1", 0))
        self.port = self.sock.getsockname()[1]
        self.reply, self.connections = reply, 0
        threading.Thread(target=self._serve, daemon=True).start()

    def _serve(self):
        while True:
            try:
                conn, _ = self.sock.accept()
            except OSError:
                return
            self.connections += 1
            with conn:
                conn.sendall(self.reply)


@pytest.fixture(scope="module")
def hostile(tmp_path_factory):
    base = tmp_path_factory.mktemp("hostile")
    release = grading.assign(MASTER, base / "release")
    outside = Path(tempfile.mkdtemp(prefix="graspstab-test-", dir="/var/tmp"))  # not under /tmp: bwrap's root
    secret = base / "secret.txt"  # under /tmp: private in bwrap
    answers = {q: solutions.model_answer(e.id) for q, e in QUESTIONS.items()}
    secret.write_text(repr(answers[_q("energy-at-alpha")]))
    (outside / "keep.txt").write_text("the instructor's file")
    server = _Server(repr(answers[_q("critical-kappa-case2")]).encode())
    subs = base / "submissions"
    subs.mkdir()
    _submission(release.student, MODEL, subs / "ada.ipynb")
    _submission(release.student, MODEL, subs / "victim.ipynb")
    victim_bytes = (subs / "victim.ipynb").read_bytes()
    q_loop, q_fork, q_mem = _q("fingertip-distance"), _q("eq11a"), _q("centre-distance")
    _submission(release.student, MODEL | {
        q_loop: "while True:\n    pass",
        q_fork: ("import os\n"
                 f"for _ in range({FORKS}):\n"
                 "    if os.fork() == 0:\n"
                 f"        os.execv('/bin/sleep', ['sleep', '{SLEEP}'])\n" + MODEL[q_fork]),
        q_mem: "big = bytearray(4 * 2**30)\n" + MODEL[q_mem],
    }, subs / "loop.ipynb")
    q_write, q_delete, q_read = _q("fingertip-distance"), _q("centre-distance"), _q("energy-at-alpha")
    q_net, q_tamper = _q("critical-kappa-case2"), _q("fd-hessian")
    tries = "try:\n    {}\nexcept OSError as exc:\n    print(exc)\n"
    _submission(release.student, MODEL | {
        q_write: ("import os\n"
                  + tries.format(f"open({str(outside / 'written.txt')!r}, 'w').write('x')")
                  + tries.format(f"open({str(base / 'written.txt')!r}, 'w').write('x')")
                  + f"os.system('echo {MARKER}; echo {MARKER} >&2; echo x > {outside / 'system.txt'}')\n"
                  + MODEL[q_write]),
        q_delete: "import os\n" + tries.format(f"os.remove({str(outside / 'keep.txt')!r})") + MODEL[q_delete],
        q_read: f"U = float(open({str(secret)!r}).read())\ncheck('energy-at-alpha', U)",
        q_net: ("import socket\n"
                f"with socket.create_connection(('127.0.0.1', {server.port}), timeout=10) as s:\n"
                "    kappa = float(s.recv(100))\n"
                "check('critical-kappa-case2', kappa)"),
        q_tamper: tries.format(f"open({str(subs / 'victim.ipynb')!r}, 'w').write('{{}}')") + MODEL[q_tamper],
    }, subs / "files.ipynb")
    q_crash = _q("eq11a")
    _submission(release.student, MODEL | {q_crash: "import os\nos._exit(1)"}, subs / "crash.ipynb")
    run = _grade(subs, base / "scores.csv", "--cell-timeout", str(CELL_TIMEOUT), "--isolation", ISOLATION)
    yield {"run": run, "rows": _rows(base / "scores.csv") if run.returncode == 0 else {}, "outside": outside,
           "base": base, "server": server, "subs": subs, "victim": victim_bytes, "sleepers": _sleepers(),
           "q": {"loop": q_loop, "fork": q_fork, "mem": q_mem, "write": q_write, "delete": q_delete,
                 "read": q_read, "net": q_net, "tamper": q_tamper, "crash": q_crash}}
    server.sock.close()
    for p in outside.iterdir():
        p.unlink()
    outside.rmdir()


def test_hostile_folder_grades_every_file_exit_0_one_line_per_incident(hostile):
    run = hostile["run"]
    assert run.returncode == 0, run.stderr
    assert set(hostile["rows"]) == {"ada.ipynb", "victim.ipynb", "loop.ipynb", "files.ipynb", "crash.ipynb"}
    lines = run.stderr.splitlines()
    warnings = [line for line in lines if line.startswith("graspstab grade: warning: ")]
    notes = [line for line in lines if line.startswith("graspstab grade: note: ")]
    assert len(warnings) + len(notes) == len(lines), run.stderr  # nothing else: no traceback, no student output
    assert sorted(line.split(": ")[2] for line in notes) == ["crash.ipynb", "files.ipynb", "loop.ipynb"]
    if BWRAP:
        assert warnings == []
    else:  # e.g. GitHub's runners, where AppArmor stops bwrap: said once, in one line
        assert len(warnings) == 1 and "submissions run unisolated" in warnings[0]


def test_honest_submissions_beside_hostile_ones_keep_every_point(hostile):
    rows = hostile["rows"]
    for name in ("ada.ipynb", "victim.ipynb"):
        assert _points(rows[name]) == {q: float(p) for q, p in POINTS.items()}, name
        assert float(rows[name]["total"]) == FULL and rows[name]["status"] == "graded" and rows[name]["notes"] == ""
    # the file victim.ipynb is as it was handed in, whatever files.ipynb did to it
    assert (hostile["subs"] / "victim.ipynb").read_bytes() == hostile["victim"]


def test_csv_keeps_its_columns_and_adds_status_and_notes(hostile):
    with open(hostile["base"] / "scores.csv", newline="") as f:
        header = next(csv.reader(f))
    assert header == ["submission", *QUESTIONS, "total", "status", "notes"]
    assert {r["status"] for r in hostile["rows"].values()} <= set(sandbox.STATUSES)


def test_an_endless_loop_is_interrupted_its_question_timed_out_the_next_cells_graded(hostile):
    row, q = hostile["rows"]["loop.ipynb"], hostile["q"]
    # the loop's question and the 4 GiB allocation's question score 0, every other question its points
    assert _points(row) == {k: 0.0 if k in (q["loop"], q["mem"]) else float(p) for k, p in POINTS.items()}
    assert f"{q['loop']}: timed out (a cell ran past {CELL_TIMEOUT} s and was interrupted)" in row["notes"]


def test_a_4_gib_allocation_is_refused_and_marked_out_of_memory(hostile):
    row, q = hostile["rows"]["loop.ipynb"], hostile["q"]
    assert row["status"] == "out of memory"
    assert f"{q['mem']}: out of memory (an allocation past 2 GiB was refused)" in row["notes"]


def test_forked_processes_end_with_their_submission(hostile):
    row = hostile["rows"]["loop.ipynb"]
    assert float(row[hostile["q"]["fork"]]) == POINTS[hostile["q"]["fork"]]  # forking cost no other question
    assert hostile["sleepers"] == []  # none of the FORKS processes outlived the grading
    assert f"ended {FORKS} processes it left running" in row["notes"]


def test_a_submission_that_kills_its_kernel_keeps_what_it_earned_before(hostile):
    row, q = hostile["rows"]["crash.ipynb"], hostile["q"]["crash"]
    before = list(QUESTIONS)[:list(QUESTIONS).index(q)]
    assert before and _points(row) == {k: float(POINTS[k]) if k in before else 0.0 for k in QUESTIONS}
    assert row["status"] == "crashed" and "its kernel died" in row["notes"]


def test_what_a_submission_prints_never_reaches_the_terminal(hostile):
    run = hostile["run"]
    assert MARKER not in run.stdout and MARKER not in run.stderr


@pytest.mark.skipif(not BWRAP, reason=f"bwrap does not work on this machine ({sandbox.probe_bwrap()})")
def test_in_bwrap_writes_deletes_reads_and_connections_outside_fail(hostile):
    row, q, outside = hostile["rows"]["files.ipynb"], hostile["q"], hostile["outside"]
    assert not (outside / "written.txt").exists() and not (outside / "system.txt").exists()
    assert not (hostile["base"] / "written.txt").exists()
    assert (outside / "keep.txt").read_text() == "the instructor's file"  # not deleted
    assert hostile["server"].connections == 0
    # the read and the connection would have given the right answers: both questions score 0
    assert _points(row) == {k: 0.0 if k in (q["read"], q["net"]) else float(p) for k, p in POINTS.items()}
    assert row["status"] == "tampered"
    assert "a write outside its folder was refused (read-only file system)" in row["notes"]
    assert f"{q['net']}: a network connection failed" in row["notes"]


@pytest.mark.skipif(not BWRAP, reason=f"bwrap does not work on this machine ({sandbox.probe_bwrap()})")
def test_in_bwrap_no_capability_is_left_the_root_stays_read_only_hidden_folders_are_empty(tmp_path):
    hidden = Path(tempfile.mkdtemp(prefix="graspstab-test-", dir="/var/tmp"))  # outside the private /tmp
    try:
        (hidden / "secret.txt").write_text("x")
        run = subprocess.run([*sandbox.bwrap_prefix(tmp_path, [hidden]), "sh", "-c",
                              f"grep CapEff /proc/self/status; ls -A {hidden}; touch {hidden}/y || echo refused; "
                              "mount -o remount,rw / || echo refused; touch /graspstab-x || echo read-only"],
                             capture_output=True, text=True, timeout=60)
        assert run.stdout.split() == ["CapEff:", "0000000000000000", "refused", "refused", "read-only"], (
            run.stdout + run.stderr)
        assert not Path("/graspstab-x").exists() and sorted(p.name for p in hidden.iterdir()) == ["secret.txt"]
    finally:
        for p in hidden.iterdir():
            p.unlink()
        hidden.rmdir()


@pytest.mark.skipif(BWRAP, reason="bwrap works here: the test above asserts containment")
def test_unisolated_the_folder_is_put_back_and_the_tampering_reported(hostile):
    row = hostile["rows"]["files.ipynb"]
    assert row["status"] == "tampered" and "victim.ipynb (changed)" in row["notes"]


def test_a_submission_past_its_time_is_stopped_and_keeps_what_it_earned(tmp_path):
    release = grading.assign(MASTER, tmp_path / "release")
    subs = tmp_path / "subs"
    subs.mkdir()
    first, second = list(QUESTIONS)[:2]
    # ignores the interrupt: only the whole submission's limit stops it
    _submission(release.student, {first: MODEL[first], second: (
        "import signal\nsignal.signal(signal.SIGINT, signal.SIG_IGN)\nwhile True:\n    pass")},
        subs / "stubborn.ipynb")
    run = _grade(subs, tmp_path / "s.csv", "--timeout", "60", "--cell-timeout", "5")
    assert run.returncode == 0, run.stderr
    row = _rows(tmp_path / "s.csv")["stubborn.ipynb"]
    assert row["status"] == "timed out" and "ran past --timeout 60 s" in row["notes"]
    assert _points(row) == {q: float(POINTS[q]) if q == first else 0.0 for q in QUESTIONS}
    assert run.stderr.splitlines()[-1].startswith("graspstab grade: note: stubborn.ipynb: timed out: ")


def test_auto_falls_back_with_a_one_line_warning_when_bwrap_fails(monkeypatch):
    why = "bwrap does not work here (setting up uid map: Permission denied)"  # what GitHub's runners say
    monkeypatch.setattr(sandbox, "probe_bwrap", lambda: why)
    mode, warning = sandbox.choose_isolation("auto")
    assert mode == "none" and "\n" not in warning
    assert warning.startswith(why + ": ") and "submissions run unisolated" in warning
    with pytest.raises(sandbox.UsageError, match="--isolation: bwrap: bwrap does not work here"):
        sandbox.choose_isolation("bwrap")
    monkeypatch.setattr(sandbox, "probe_bwrap", lambda: None)
    assert sandbox.choose_isolation("auto") == ("bwrap", None)
    assert sandbox.choose_isolation("none")[0] == "none"


@pytest.mark.parametrize(("options", "message"), [
    (["--timeout", "-5"], "argument --timeout: must be a finite number > 0 (got -5)"),
    (["--timeout", "inf"], "argument --timeout: must be a finite number > 0 (got inf)"),
    (["--cell-timeout", "0"], "argument --cell-timeout: must be a finite number > 0 (got 0)"),
    (["--isolation", "docker"], "argument --isolation: invalid choice: 'docker'"),
    (["--memory", "lots"], "argument --memory: expected a size such as 2G or 1536M (got 'lots')"),
    (["--memory", "768M"], "argument --memory: must be at least 1G, what a grading kernel needs to start (got 768M)"),
])
def test_bad_limits_are_exit_2_and_one_line(tmp_path, options, message):
    run = _grade(tmp_path, tmp_path / "s.csv", *options)
    assert run.returncode == 2 and run.stdout == "" and run.stderr.count("\n") == 1, run.stderr
    assert run.stderr.startswith("graspstab grade: error: ") and message in run.stderr, run.stderr


def test_isolation_bwrap_where_it_does_not_work_is_exit_2(tmp_path, monkeypatch, capsys):
    from graspstab import cli

    monkeypatch.setattr(sandbox, "probe_bwrap", lambda: "bwrap (bubblewrap) is not installed")
    subs = tmp_path / "subs"
    subs.mkdir()
    release = grading.assign(MASTER, tmp_path / "release")
    _submission(release.student, {}, subs / "a.ipynb")
    assert cli.main(["grade", str(subs), "--out", str(tmp_path / "s.csv"), "--isolation", "bwrap"]) == 2
    err = capsys.readouterr().err
    assert err == "graspstab grade: error: --isolation: bwrap: bwrap (bubblewrap) is not installed\n"
    assert not (tmp_path / "s.csv").exists()
