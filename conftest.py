"""One execution of each notebook (book/*.ipynb) for two checks.

(The built book, a session fixture for the browser tests, is in tests/conftest.py; what the tests
share besides fixtures is in tests/helpers.py.)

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

from pathlib import Path

import nbformat
import pytest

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
