"""The built book, once per test session (``built_book``), served locally (``site``) for every browser test."""

from __future__ import annotations

import functools
import http.server
import shutil
import subprocess
import threading

import pytest
from helpers import BUILD, HTML, JUPYTER_BOOK, ROOT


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
