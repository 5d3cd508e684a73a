"""Re-execute every notebook of the book in place, top to bottom, in a fresh kernel each.

    python -m book.execute              # every chapter, and the student notebooks
    python -m book.execute examples     # only book/examples.ipynb
    python -m book.execute assignments/the_paper   # one Otter master notebook

(``python book/execute.py ...`` is the same: this script imports nothing of the book.)

The outputs are what nbval (in the tests) compares and what the book
publishes (execute_notebooks: "off" in _config.yml).  Running it twice in a
row changes no byte: timings are not recorded and every printed number has a
fixed precision.
"""

from __future__ import annotations

import sys
from pathlib import Path

import nbformat
from nbclient import NotebookClient
from nbval.plugin import coalesce_streams

BOOK = Path(__file__).resolve().parent


def merge_streams(outputs: list) -> list:
    """Every stdout (and every stderr) output of a cell as one, as nbval merges them.

    How the kernel splits a cell's printed text into messages depends on
    timing; nbval (``coalesce_streams``) merges all outputs of one stream
    into the first, so the stored outputs take the same form and the tests can
    rebuild this file from nbval's own run (conftest.py).
    """
    return coalesce_streams(outputs)


def execute(path: Path) -> None:
    nb = nbformat.read(path, as_version=4)
    client = NotebookClient(nb, timeout=600, kernel_name="python3", record_timing=False,
                            resources={"metadata": {"path": str(path.parent)}})
    client.execute()
    for cell in nb.cells:
        cell.metadata.pop("execution", None)
        if cell.cell_type == "code":
            cell.outputs = merge_streams(cell.outputs)
    nb.metadata.pop("widgets", None)
    # the kernel reports its Python's exact version; keep what does not depend on the machine
    nb.metadata["language_info"] = {"name": "python"}
    nbformat.write(nb, path)


def main(argv: list[str]) -> int:
    paths = ([BOOK / f"{name.removesuffix('.ipynb')}.ipynb" for name in argv]
             or sorted(BOOK.glob("*.ipynb")) + sorted(BOOK.glob("student/*.ipynb"))
             + sorted(BOOK.glob("assignments/*.ipynb")))
    for path in paths:
        if not path.exists():
            sys.stderr.write(f"execute.py: error: no notebook {path}\n")
            return 2
        execute(path)
        print(f"executed {path.relative_to(BOOK.parent)}", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
