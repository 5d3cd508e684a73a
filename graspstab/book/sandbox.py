"""Grading one untrusted submission: its own process, a throwaway copy, limits, and bubblewrap where it works.

:func:`run_submission` grades one notebook with Otter's engine in a child process
(``python -m graspstab.book.sandbox``, the *runner*) that works in a scratch folder of its own,
which is deleted afterwards:

* **time**: the whole submission gets ``timeout`` seconds (then its processes are killed); each
  cell gets ``cell_timeout`` seconds, after which the kernel is interrupted, as pressing stop
  would, the cell's question scores 0 ("timed out") and the next cells run;
* **memory**: every process of the submission has its address space limited to ``memory``
  bytes (``RLIMIT_AS``): an allocation past it raises ``MemoryError`` in the student's cell;
  core dumps are off and no file it writes may exceed ``FILE_LIMIT``;
* **isolation** (``bwrap``): Debian's bubblewrap runs the runner and its kernel without any
  capability (also when run by root), with the whole file system read-only except the scratch
  folder, a private ``/tmp``, the submissions folder and the output's folder hidden, no network
  (a loopback of its own), its own process space (every process it started ends with it) and a
  new session (no terminal).  ``auto`` uses it
  when a trivial command actually runs inside it (:func:`probe_bwrap`), else runs unisolated
  with a warning (``none``).

The runner reports to its parent on a pipe of its own (JSON lines: the scores after each
question's check, each cell that timed out, raised ``MemoryError`` or was refused a write);
what the student's code prints goes to a log in the scratch folder, never to the terminal.
The parent reads the last scores it received, so a submission that dies or is killed keeps
what it earned before.
"""

from __future__ import annotations

import ctypes
import json
import os
import pickle
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path

from ..errors import UsageError

ISOLATIONS = ("auto", "bwrap", "none")
DEFAULT_TIMEOUT = 600.0  # s per submission (Gradescope's default is 10 minutes too)
DEFAULT_CELL_TIMEOUT = 60.0  # s per cell
DEFAULT_MEMORY = 2 * 2**30  # bytes of address space per process: a kernel grading the_paper peaked at 1.4 GiB
MIN_MEMORY = 2**30  # below this a grading kernel does not even start (measured: at 768 MiB it died at once)
FILE_LIMIT = 256 * 2**20  # the largest file a submission may write (RLIMIT_FSIZE)

#: What a submission can be marked with, in the CSV's ``status`` column.
STATUSES = ("graded", "timed out", "crashed", "out of memory", "tampered")

_CHECK = re.compile(r'^\s*grader\.check\(\s*["\'](?P<q>\w+)["\']\s*\)\s*$')
_PROGRESS = ".graspstab_progress.json"
#: What a failed connection says in a cell's output (bwrap leaves a submission a loopback of its own only).
_NO_NETWORK = ("ConnectionRefusedError", "Network is unreachable", "Temporary failure in name resolution",
               "Name or service not known", "No address associated with hostname")


# -- options -------------------------------------------------------------------------------------
def parse_memory(text: str) -> int:
    """A memory size: bytes, or a number with K, M, G (powers of 1024), e.g. ``2G``, ``1536M``.

    Parameters
    ----------
    text : str
        The size, optionally followed by ``i`` and ``B`` (``2GiB``).

    Returns
    -------
    int
        Bytes, at least ``MIN_MEMORY``.

    Raises
    ------
    UsageError
        Naming ``--memory`` when the text is not a size or is below
        1 GiB.

    Examples
    --------
    >>> parse_memory("2G"), parse_memory("1536M")
    (2147483648, 1610612736)
    >>> parse_memory("1073741824")
    1073741824
    """
    m = re.fullmatch(r"\s*(\d+(?:\.\d+)?)\s*([KMG]?)i?B?\s*", str(text), re.I)
    if m is None:
        raise UsageError("--memory", f"expected a size such as 2G or 1536M (got {text!r})")
    value = int(float(m[1]) * 1024 ** " KMG".index(m[2].upper() or " "))
    if value < MIN_MEMORY:
        raise UsageError("--memory", f"must be at least 1G, what a grading kernel needs to start (got {text})")
    return value


def check_limits(timeout: float, cell_timeout: float, memory: int, isolation: str) -> None:
    """Bad limits raise :class:`~graspstab.errors.UsageError` naming the option.

    Parameters
    ----------
    timeout : float
        Seconds per submission, finite and > 0.
    cell_timeout : float
        Seconds per cell, finite and > 0.
    memory : int
        Bytes per process, at least ``MIN_MEMORY``.
    isolation : str
        One of ``ISOLATIONS``.

    Raises
    ------
    UsageError
        Naming the first bad option (``--timeout``, ...).
    """
    for name, value in (("--timeout", timeout), ("--cell-timeout", cell_timeout)):
        if not (isinstance(value, int | float) and value == value and 0 < value < float("inf")):
            raise UsageError(name, f"must be a number of seconds > 0 (got {value})")
    if not isinstance(memory, int) or memory < MIN_MEMORY:
        raise UsageError("--memory", f"must be at least {MIN_MEMORY} bytes (got {memory})")
    if isolation not in ISOLATIONS:
        raise UsageError("--isolation", f"must be one of {', '.join(ISOLATIONS)} (got {isolation!r})")


# -- bubblewrap ----------------------------------------------------------------------------------
def bwrap_prefix(scratch: Path, hide: list[Path] = ()) -> list[str]:
    """The bwrap command line that runs a command with only ``scratch`` writable, ``hide`` hidden.

    Parameters
    ----------
    scratch : pathlib.Path
        The one folder left writable, and the working directory.
    hide : list of pathlib.Path
        Folders replaced by empty read-only ones.

    Returns
    -------
    list of str
        The arguments, ending with ``--``: the command follows.
    """
    cmd = ["bwrap", "--ro-bind", "/", "/", "--tmpfs", "/tmp", "--dev", "/dev", "--proc", "/proc",
           "--unshare-net", "--unshare-pid", "--unshare-ipc", "--unshare-uts", "--die-with-parent", "--new-session",
           "--cap-drop", "ALL"]  # run by root, bwrap keeps root's capabilities (mount, ...) unless told not to
    for folder in hide:  # an empty folder in its place, read-only: a write there is refused, and reported
        cmd += ["--tmpfs", str(folder), "--remount-ro", str(folder)]
    return [*cmd, "--bind", str(scratch), str(scratch), "--chdir", str(scratch), "--"]


def probe_bwrap() -> str | None:
    """None when bwrap runs a trivial command here (read-only root, no network), else why not (one line).

    Returns
    -------
    str or None
        None when bwrap works, else the reason in one line.
    """
    if shutil.which("bwrap") is None:
        return "bwrap (bubblewrap) is not installed"
    with tempfile.TemporaryDirectory(prefix="graspstab-probe-") as tmp:
        code = ("import os, socket\n"
                "try:\n    open('/graspstab-probe', 'w')\nexcept OSError:\n    pass\nelse:\n    raise SystemExit(3)\n"
                "caps = [line.split()[1] for line in open('/proc/self/status') if line.startswith('CapEff:')]\n"
                "if caps != ['0000000000000000']:\n    raise SystemExit(f'capabilities left: {caps}')\n"
                "print('ok', len(socket.if_nameindex()))")
        try:
            run = subprocess.run([*bwrap_prefix(Path(tmp)), sys.executable, "-c", code],
                                 capture_output=True, text=True, timeout=30, stdin=subprocess.DEVNULL)
        except (OSError, subprocess.TimeoutExpired) as exc:
            return f"bwrap does not run here ({type(exc).__name__}: {exc})"
    if run.returncode != 0 or not run.stdout.startswith("ok 1"):  # the loopback alone: no network
        lines = (run.stderr or run.stdout).strip().splitlines()
        return f"bwrap does not work here ({lines[-1] if lines else f'exit status {run.returncode}'})"
    return None


def choose_isolation(isolation: str) -> tuple[str, str | None]:
    """The isolation to use (``bwrap`` or ``none``) and the warning to show, if any.

    ``bwrap`` when it is asked for and does not work is an error.

    Parameters
    ----------
    isolation : str
        One of ``ISOLATIONS``: "auto", "bwrap" or "none".

    Returns
    -------
    mode : str
        "bwrap" or "none".
    warning : str or None
        The one-line warning when submissions will run unisolated.

    Raises
    ------
    UsageError
        When ``isolation`` is unknown, or is "bwrap" and bwrap does
        not work here.
    """
    if isolation not in ISOLATIONS:
        raise UsageError("--isolation", f"must be one of {', '.join(ISOLATIONS)} (got {isolation!r})")
    unisolated = ("submissions run unisolated: their code can read, change and delete your files and use the "
                  "network; only the time and memory limits apply")
    if isolation == "none":
        return "none", f"--isolation none: {unisolated}"
    why = probe_bwrap()
    if why is None:
        return "bwrap", None
    if isolation == "bwrap":
        raise UsageError("--isolation", f"bwrap: {why}")
    return "none", f"{why}: {unisolated}"


def _hideable(folder: Path, needed: list[Path]) -> bool:
    """A folder bwrap may hide: not the root, not holding anything the runner needs."""
    folder = folder.resolve()
    if folder == Path(folder.anchor) or not folder.is_dir():
        return False
    return not any(p == folder or folder in p.parents for p in needed)


def _needed() -> list[Path]:
    """What the runner reads: Python, its packages, graspstab."""
    paths = [Path(sys.prefix), Path(sys.base_prefix), Path(sys.executable).resolve().parent,
             Path(__file__).resolve().parents[2]]
    paths += [Path(p) for p in sys.path if p]
    return [p.resolve() for p in paths if p.exists()]


# -- the parent's side ---------------------------------------------------------------------------
@dataclass
class Outcome:
    """How one submission went: its status, the points per question, and notes (one phrase each)."""

    status: str
    scores: dict[str, float]
    notes: list[str] = field(default_factory=list)
    seconds: float = 0.0


def question_of_cells(nb) -> list[str | None]:
    """The question each cell belongs to: that of the next ``grader.check("q")`` cell (None after the last).

    Parameters
    ----------
    nb : nbformat.NotebookNode
        A student notebook.

    Returns
    -------
    list of str or None
        One entry per cell: its question's name, or None.
    """
    owner: list[str | None] = [None] * len(nb.cells)
    pending = []
    for k, cell in enumerate(nb.cells):
        pending.append(k)
        m = _CHECK.match(cell.source) if cell.cell_type == "code" else None
        if m:
            for j in pending:
                owner[j] = m["q"]
            pending = []
    return owner


def run_submission(notebook: bytes, filename: str, autograder: Path, points: dict[str, float], *,
                   timeout: float = DEFAULT_TIMEOUT, cell_timeout: float = DEFAULT_CELL_TIMEOUT,
                   memory: int = DEFAULT_MEMORY, isolation: str = "none", hide: list[Path] = ()) -> Outcome:
    """Grade one submission (the notebook's bytes, graded as ``filename``) in a runner of its own.

    ``isolation`` is ``bwrap`` or ``none`` (see :func:`choose_isolation`); ``points`` is
    ``{question: points}``.  Never raises for anything the submission does.

    Parameters
    ----------
    notebook : bytes
        The submitted notebook's content.
    filename : str
        The name it is graded under (the one its grader cell reads).
    autograder : pathlib.Path
        The assignment's autograder zip.
    points : dict
        Question name -> its points (float).
    timeout : float
        Seconds for the whole submission.
    cell_timeout : float
        Seconds per cell.
    memory : int
        Bytes of address space per process.
    isolation : str
        "bwrap" or "none".
    hide : list of pathlib.Path
        Folders bwrap hides from the submission (those the runner
        does not need).

    Returns
    -------
    Outcome
        Its status (one of :data:`STATUSES`), points per question,
        notes, and the seconds it took.
    """
    start = time.monotonic()
    with tempfile.TemporaryDirectory(prefix="graspstab-submission-") as tmp:
        scratch = Path(tmp).resolve()
        (scratch / "work").mkdir()
        (scratch / "work" / filename).write_bytes(notebook)
        shutil.copy(autograder, scratch / "autograder.zip")
        runner = [sys.executable, "-m", "graspstab.book.sandbox", str(scratch), filename,
                  repr(float(cell_timeout)), str(int(memory))]
        if isolation == "bwrap":
            needed = [*_needed(), scratch]
            runner = [*bwrap_prefix(scratch, [h for h in hide if _hideable(h, needed)]), *runner]
        env = dict(os.environ)
        env["PYTHONPATH"] = os.pathsep.join([str(Path(__file__).resolve().parents[2]),
                                             *filter(None, [env.get("PYTHONPATH")])])
        env.update(HOME=str(scratch / "home"), TMPDIR=str(scratch / "tmp"), JUPYTER_RUNTIME_DIR=str(scratch / "rt"),
                   MPLBACKEND="Agg", PYTHONDONTWRITEBYTECODE="1")
        for name in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
            env.setdefault(name, "1")  # one thread: a BLAS thread pool's reserved memory counts against --memory
        for name in ("home", "tmp", "rt"):
            (scratch / name).mkdir()
        timed_out = False
        with open(scratch / "runner.log", "wb") as log:
            proc = subprocess.Popen(runner, stdin=subprocess.DEVNULL, stdout=subprocess.PIPE, stderr=log,
                                    cwd=scratch, env=env, start_new_session=True)
            try:
                out, _ = proc.communicate(timeout=timeout)
            except subprocess.TimeoutExpired:
                timed_out = True
                _end(proc)
                out, _ = proc.communicate()
        outcome = _outcome(out.decode("utf-8", "replace"), proc.returncode, timed_out, points, timeout, cell_timeout,
                           memory, (scratch / "runner.log").read_bytes())
    outcome.seconds = time.monotonic() - start
    return outcome


def _end(proc: subprocess.Popen) -> None:
    """Stop a runner and everything it started: SIGTERM (the runner ends its kernels), then SIGKILL."""
    for sig, wait in ((signal.SIGTERM, 5), (signal.SIGKILL, 10)):
        try:
            os.killpg(proc.pid, sig)
        except ProcessLookupError:
            return
        try:
            proc.wait(timeout=wait)
            return
        except subprocess.TimeoutExpired:
            continue


def _outcome(text, returncode, timed_out, points, timeout, cell_timeout, memory, log) -> Outcome:
    scores: dict[str, float] = {}
    events: list[dict] = []
    for line in text.splitlines():
        try:
            event = json.loads(line)
        except ValueError:
            continue
        if isinstance(event, dict):
            events.append(event)
            if isinstance(event.get("scores"), dict):
                scores = event["scores"]
    kinds = {e.get("event") for e in events}
    final = {q: min(max(float(s), 0.0), float(points[q])) for q, s in scores.items()
             if q in points and isinstance(s, int | float) and s == s}
    final = {q: final.get(q, 0.0) for q in points}
    notes, status = [], "graded"
    cells = sorted({e["question"] for e in events if e.get("event") == "cell-timeout" and e.get("question") in points})
    for q in cells:
        final[q] = 0.0
    if cells:
        notes.append(f"{', '.join(cells)}: timed out (a cell ran past {cell_timeout:g} s and was interrupted)")
    if any(e.get("event") == "cell-timeout" and e.get("question") not in points for e in events):
        notes.append(f"a cell after the last question timed out (ran past {cell_timeout:g} s, interrupted)")
    memory_qs = sorted({str(e.get("question")) for e in events if e.get("event") == "memory"})
    if memory_qs:
        status = "out of memory"
        notes.append(f"{', '.join(memory_qs)}: out of memory (an allocation past {memory / 2**30:g} GiB was refused)")
    network = sorted({str(e.get("question")) for e in events if e.get("event") == "network"})
    if network:
        notes.append(f"{', '.join(network)}: a network connection failed")
    ended = sum(int(e.get("count", 0)) for e in events if e.get("event") == "processes")
    if ended:
        notes.append(f"ended {ended} process{'es' if ended > 1 else ''} it left running")
    refused = sorted({str(e.get("question")) for e in events if e.get("event") == "refused-write"})
    if refused:
        status = "tampered"
        notes.append(f"{', '.join(refused)}: a write outside its folder was refused (read-only file system)")
    if "done" not in kinds:
        if timed_out:
            status = "timed out"
            notes.append(f"ran past --timeout {timeout:g} s and was stopped; scored what it earned before")
        elif "dead-kernel" in kinds:
            status = "crashed"
            notes.append("its kernel died (the code ended or crashed its own process); scored what it earned before")
        else:
            status = "crashed"
            why = next((e.get("error") for e in events if e.get("event") == "error"), None)
            if why is None:
                lines = log.decode("utf-8", "replace").strip().splitlines()
                why = lines[-1][:200] if lines else f"exit status {returncode}"
            notes.append(f"the grading process failed ({why}); scored what it earned before")
    return Outcome(status, final, notes)


# -- the runner (the child process) --------------------------------------------------------------
class _Runner:
    """Grades ``scratch/work/FILENAME`` with Otter's engine, with a per-cell timeout; reports on ``report``."""

    def __init__(self, scratch: Path, filename: str, cell_timeout: float, report):
        self.scratch, self.filename, self.cell_timeout, self.report = scratch, filename, cell_timeout, report
        self.progress = scratch / "tmp" / _PROGRESS

    def emit(self, **event) -> None:
        self.report.write(json.dumps(event) + "\n")
        self.report.flush()

    def prepare(self, nb):
        """Mark each cell with its question, and add after each check a cell that saves the scores so far."""
        import nbformat  # the course tools only in the runner: the command line imports this module to parse --memory

        owner = question_of_cells(nb)
        cells = []
        for cell, q in zip(nb.cells, owner, strict=True):
            cell.metadata["graspstab"] = {"question": q, "student": True}
            cells.append(cell)
            if cell.cell_type == "code" and _CHECK.match(cell.source):
                dump = nbformat.v4.new_code_cell(
                    "def _graspstab_progress():\n"
                    "    import json\n"
                    "    from otter.execute import Checker\n"
                    f"    with open({str(self.progress)!r}, 'w') as f:\n"
                    "        json.dump({t.name: t.score for t in Checker.get_results()}, f)\n"
                    "_graspstab_progress()\n"
                    "del _graspstab_progress")
                dump.metadata["graspstab"] = {"question": q, "progress": True}
                cells.append(dump)
        nb.cells = cells
        return nb

    def grade_notebook(self, submission_path, **kwargs):
        """Otter 7.0.0's ``otter.execute.grade_notebook``, its executor given the per-cell timeout and our hooks."""
        import nbformat  # the course tools only in the runner (see prepare)
        from nbconvert.preprocessors import ExecutePreprocessor
        from otter.execute.logging import start_server
        from otter.execute.preprocessor import GradingPreprocessor
        from otter.test_files import GradingResults
        from traitlets.config import Config

        if kwargs.get("script") or kwargs.get("log") is not None or kwargs.get("plugin_collection") is not None:
            raise RuntimeError("only notebooks graded without a log or plugins are supported")
        nb = self.prepare(nbformat.read(submission_path, as_version=4))
        runner = self

        class Executor(ExecutePreprocessor):
            current: dict = {}

            async def _async_handle_timeout(self, timeout, cell=None):
                q = (cell or {}).get("metadata", {}).get("graspstab", {}).get("question")
                runner.emit(event="cell-timeout", question=q)
                return await super()._async_handle_timeout(timeout, cell)

        def timeout_of(cell):
            meta = cell.metadata.get("graspstab", {})
            return runner.cell_timeout if meta.get("student") else None  # Otter's own cells: the whole limit only

        def executed(cell, cell_index, execute_reply):
            meta = cell.metadata.get("graspstab", {})
            q = meta.get("question")
            if meta.get("progress"):
                try:
                    runner.emit(event="scores", scores=json.loads(runner.progress.read_text()))
                except (OSError, ValueError):
                    pass
                return
            text = json.dumps(cell.get("outputs", []))
            if "Read-only file system" in text:
                runner.emit(event="refused-write", question=q)
            if (execute_reply or {}).get("content", {}).get("ename") == "MemoryError" or "MemoryError" in text:
                runner.emit(event="memory", question=q)
            if any(s in text for s in _NO_NETWORK):
                runner.emit(event="network", question=q)

        results_handle, results_file = tempfile.mkstemp(suffix=".pkl")
        try:
            c = Config()
            (host, port), stop_server = start_server()
            try:
                c.GradingPreprocessor.cwd = kwargs.get("cwd")
                c.GradingPreprocessor.test_dir = kwargs.get("test_dir")
                c.GradingPreprocessor.tests_glob = kwargs.get("tests_glob") or []
                c.GradingPreprocessor.results_path = results_file
                c.GradingPreprocessor.seed = kwargs.get("seed")
                c.GradingPreprocessor.seed_variable = kwargs.get("seed_variable")
                c.GradingPreprocessor.otter_log = None
                c.GradingPreprocessor.variables = kwargs.get("variables")
                c.GradingPreprocessor.logging_server_host = host
                c.GradingPreprocessor.logging_server_port = port
                c.GradingPreprocessor.force_python3_kernel = kwargs.get("force_python3_kernel", True)
                c.ExecutePreprocessor.allow_errors = kwargs.get("ignore_errors", True)
                c.ExecutePreprocessor.interrupt_on_timeout = True
                gp = GradingPreprocessor(config=c)
                ep = Executor(config=c, timeout_func=timeout_of, on_cell_executed=executed)
                nb, _ = gp.preprocess(nb)
                executed_nb, _ = ep.preprocess(nb)
            finally:
                stop_server()
                gp.cleanup()
            os.close(results_handle)
            try:
                with open(results_file, "rb") as f:
                    results = pickle.load(f)  # noqa: S301 - Otter's own results file, as Otter reads it
            except Exception as e:  # noqa: BLE001 - as Otter does
                results = GradingResults.without_results(e)
            if not isinstance(results, GradingResults):
                raise TypeError("Results deserialized from grading notebook were not a GradingResults instance")
            results.notebook = executed_nb
            return results
        finally:
            os.remove(results_file)

    def run(self) -> int:
        from nbclient.exceptions import DeadKernelError  # the course tools only in the runner (see prepare)
        from otter.api import grade_submission
        from otter.run.run_autograder.runners import python_runner

        python_runner.grade_notebook = self.grade_notebook
        try:
            results = grade_submission(str(self.scratch / "work" / self.filename),
                                       str(self.scratch / "autograder.zip"), quiet=True)
        except DeadKernelError:
            self.emit(event="dead-kernel")
            return 0
        if results.catastrophic_error is not None:
            self.emit(event="error", error=f"{type(results.catastrophic_error).__name__}")
            return 0
        self.emit(event="scores", scores={q: float(results.get_score(q)) for q in results.results})
        self.emit(event="done")
        return 0


def _limit(memory: int) -> None:
    import resource  # Unix only: here, not at the top, so that the command line starts everywhere

    for what, value in ((resource.RLIMIT_AS, memory), (resource.RLIMIT_CORE, 0), (resource.RLIMIT_FSIZE, FILE_LIMIT)):
        soft, hard = resource.getrlimit(what)
        value = value if hard == resource.RLIM_INFINITY else min(value, hard)
        resource.setrlimit(what, (value, value))


def _subreaper() -> None:
    """Become the parent of every orphaned descendant (Linux), so that the runner can end them all."""
    try:
        ctypes.CDLL(None, use_errno=True).prctl(36, 1, 0, 0, 0)  # PR_SET_CHILD_SUBREAPER
    except (OSError, AttributeError):
        pass


def _end_descendants() -> int:
    """Kill every process the runner started and is still running (orphans included: it is their subreaper)."""
    import psutil  # graspstab[course]: only in the runner (see _Runner.prepare)

    try:
        children = psutil.Process().children(recursive=True)
    except psutil.Error:
        return 0
    for child in children:
        try:
            child.kill()
        except psutil.Error:
            pass
    psutil.wait_procs(children, timeout=5)
    return len(children)


def _main(argv: list[str]) -> int:
    """The runner: ``python -m graspstab.book.sandbox SCRATCH FILENAME CELL_TIMEOUT MEMORY``."""
    scratch, filename, cell_timeout, memory = Path(argv[0]), argv[1], float(argv[2]), int(argv[3])
    report = os.fdopen(os.dup(1), "w")  # not inherited by the kernel: only the runner reports
    log = os.open(scratch / "student.log", os.O_WRONLY | os.O_CREAT | os.O_APPEND)
    os.dup2(log, 1)
    os.dup2(log, 2)
    sys.stdout = sys.stderr = open(log, "w", closefd=False)  # noqa: SIM115
    _subreaper()
    signal.signal(signal.SIGTERM, lambda *_: (_end_descendants(), os._exit(143)))
    _limit(memory)
    try:
        return _Runner(scratch, filename, cell_timeout, report).run()
    except Exception as exc:  # noqa: BLE001 - reported to the parent, which marks the submission crashed
        report.write(json.dumps({"event": "error", "error": f"{type(exc).__name__}: {str(exc)[:200]}"}) + "\n")
        return 1
    finally:
        left = _end_descendants()  # the kernel has been shut down: whatever still runs, the submission left
        if left:
            report.write(json.dumps({"event": "processes", "count": left}) + "\n")
        report.flush()


from ..core.args import check_module  # noqa: E402 - after the definitions it wraps

check_module(globals())


if __name__ == "__main__":
    sys.exit(_main(sys.argv[1:]))
