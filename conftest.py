"""Shared by the tests: the built book (a session fixture), and one execution of each notebook for two checks.

The book is built once per session (``built_book``) and served locally (``site``) for every browser test.

One execution of each notebook serves two checks: nbval's, and "re-executing changes no byte".
nbval runs every notebook top to bottom in a fresh kernel and compares each cell's outputs with the
stored ones (after the sanitizers of tests/sanitize.cfg).  Each nbval cell item keeps the outputs it
produced (``test_outputs``, streams merged the way book/execute.py merges them); after the last cell
of a notebook, :class:`ByteIdentity` puts those outputs back into the notebook (a result's
execution count is its cell's: nbval runs cells without history, so it reports 0, and the test of
the stored notebooks checks that the counts are 1..n), writes it as book/execute.py would, and
asserts that the result is the committed file byte for byte.  So the
stored outputs are exactly what a fresh run of the code produces, checked from nbval's own run
rather than from a second execution.
"""

from __future__ import annotations

import functools
import http.server
import shutil
import subprocess
import sys
import threading
from pathlib import Path

import nbformat
import pytest

ROOT = Path(__file__).resolve().parent
BUILD = ROOT / "_build"
HTML = BUILD / "html"
JUPYTER_BOOK = [sys.executable, "-c", "import sys; from jupyter_book.cli.main import main; sys.exit(main())"]
#: The paper's 40 equation labels: (1)-(37) with 6.a/b, 11.a/b and 17.a/b in place of 6, 11, 17.
PAPER_LABELS = sorted([str(n) for n in range(1, 38) if n not in (6, 11, 17)]
                      + ["6.a", "6.b", "11.a", "11.b", "17.a", "17.b"])
#: Debian's chromium (.ci/run installs it), driven by playwright, and how the browser tests start it.
CHROMIUM = "/usr/bin/chromium"
CHROMIUM_ARGS = ["--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run", "--disable-background-networking",
                 "--disable-component-update", "--disable-sync"]


# -- the built book, once per test session (tests/test_book.py, tests/test_dynamics_page.py) ------------------
@pytest.fixture(scope="session")
def built_book():
    """A clean `jupyter-book build . -W -n --keep-going`, once per test session."""
    shutil.rmtree(BUILD, ignore_errors=True)
    r = subprocess.run(JUPYTER_BOOK + ["build", ".", "-W", "-n", "--keep-going"], capture_output=True,
                       text=True, cwd=ROOT)
    return r


class _Quiet(http.server.SimpleHTTPRequestHandler):
    def log_message(self, *args):
        pass


@pytest.fixture(scope="session")
def site(built_book):
    assert built_book.returncode == 0
    handler = functools.partial(_Quiet, directory=str(HTML))
    server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), handler)
    thread = threading.Thread(target=server.serve_forever, daemon=True)
    thread.start()
    yield f"http://127.0.0.1:{server.server_address[1]}"
    server.shutdown()


# -- one execution of each notebook, two checks ---------------------------------------------------------

_RUNS: dict[str, dict[int, list]] = {}  # notebook path -> code cell number -> outputs of nbval's run
_FAILED: dict[str, list[int]] = {}  # notebook path -> cells that did not run to the end under nbval


def _is_nbval_cell(item) -> bool:
    return type(item).__name__ == "IPyNbCell" and hasattr(item, "cell_num")


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_makereport(item, call):
    outcome = yield
    if not _is_nbval_cell(item) or call.when != "call":
        return
    path = str(item.parent.fspath)
    outputs = getattr(item, "test_outputs", None)
    if outcome.get_result().passed and outputs is not None:
        _RUNS.setdefault(path, {})[item.cell_num] = [nbformat.from_dict(dict(o)) for o in outputs]
    else:
        _FAILED.setdefault(path, []).append(item.cell_num)


class ByteIdentity(pytest.Item):
    """The notebook rebuilt from nbval's outputs is the committed file, byte for byte."""

    def __init__(self, *, path: str, cells: int, **kwargs):
        super().__init__(**kwargs)
        self.notebook, self.cells = path, cells

    def runtest(self):
        if _FAILED.get(self.notebook):
            pytest.fail(f"nbval could not run cells {_FAILED[self.notebook]}: see their failures above")
        runs = _RUNS.get(self.notebook, {})
        missing = [k for k in range(self.cells) if k not in runs]
        if missing:
            pytest.fail(f"cells {missing} were not run by nbval in this session (deselected?)")
        committed = Path(self.notebook).read_bytes()
        nb = nbformat.reads(committed.decode("utf-8"), as_version=4)
        code = [c for c in nb.cells if c.cell_type == "code"]
        for k, cell in enumerate(code):
            cell.outputs = runs[k]
            for out in cell.outputs:  # nbval runs cells without history: its results carry execution count 0
                if out.output_type == "execute_result":
                    out.execution_count = cell.execution_count
        text = nbformat.writes(nb)
        rebuilt = (text if text.endswith("\n") else text + "\n").encode("utf-8")
        if rebuilt != committed:
            stored = [c for c in nbformat.reads(committed.decode("utf-8"), as_version=4).cells if c.cell_type == "code"]
            changed = [k for k, (new, old) in enumerate(zip(code, stored, strict=True))
                       if nbformat.writes(nbformat.v4.new_notebook(cells=[new]))
                       != nbformat.writes(nbformat.v4.new_notebook(cells=[old]))]
            where = f"code cells {changed}" if changed else "the file's own formatting"
            pytest.fail(f"re-executing {Path(self.notebook).name} changes its bytes ({where}): run "
                        f"`python book/execute.py {Path(self.notebook).stem}` and commit")

    def reportinfo(self):
        return self.path, None, f"{Path(self.notebook).name}: byte-identical after re-execution"


def pytest_collection_modifyitems(session, config, items):
    """After the last nbval cell of each notebook, its byte-identity check."""
    out, last = [], {}
    for item in items:
        if _is_nbval_cell(item):
            last[str(item.parent.fspath)] = item
    for item in items:
        out.append(item)
        path = str(item.parent.fspath) if _is_nbval_cell(item) else None
        if path is not None and last.get(path) is item:
            out.append(ByteIdentity.from_parent(item.parent, name="byte-identity", path=path,
                                                cells=item.cell_num + 1))
    items[:] = out
