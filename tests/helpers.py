"""What several test files share, imported as ``helpers`` (pytest puts tests/ on ``sys.path``).

The fixtures live in the conftest files (``built_book`` and ``site`` in tests/conftest.py; the
notebooks' byte-identity check in the top-level conftest.py); this module holds plain names and
functions, so that no test imports a conftest as a module.
"""

from __future__ import annotations

import sys
from pathlib import Path

from graspstab import cli

ROOT = Path(__file__).resolve().parent.parent
BUILD = ROOT / "_build"
HTML = BUILD / "html"
#: jupyter-book's command line, run by this interpreter (so the tests' packages are the book's).
JUPYTER_BOOK = [sys.executable, "-c", "import sys; from jupyter_book.cli.main import main; sys.exit(main())"]
#: The paper's 40 equation labels: (1)-(37) with 6.a/b, 11.a/b and 17.a/b in place of 6, 11, 17.
PAPER_LABELS = sorted([str(n) for n in range(1, 38) if n not in (6, 11, 17)]
                      + ["6.a", "6.b", "11.a", "11.b", "17.a", "17.b"])
#: Debian's chromium (.ci/run installs it), driven by playwright, and how the browser tests start it.
CHROMIUM = "/usr/bin/chromium"
CHROMIUM_ARGS = ["--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run", "--disable-background-networking",
                 "--disable-component-update", "--disable-sync"]


def run(capsys, *argv) -> tuple[int, str, str]:
    """``graspstab ARGV...`` in this process: its exit code, stdout and stderr (argparse's exits included)."""
    try:
        code = cli.main(list(argv))
    except SystemExit as exc:  # argparse's usage errors
        code = exc.code
    out, err = capsys.readouterr()
    return code, out, err
