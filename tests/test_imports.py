"""What starting graspstab imports: the core alone, not the plotting, table or course parts.

Each check runs a fresh interpreter (this one has imported everything already) and reads its
``sys.modules`` after the import or the command.
"""

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]

#: The top-level modules that must not load: pandas (0.35 s of analyze's 0.67 s before issue 20),
#: matplotlib, and the course tools.
HEAVY = ("pandas", "matplotlib", "otter", "nbformat")

REPORT = "\nimport json, sys\nprint(json.dumps(sorted({m.split('.')[0] for m in sys.modules})))\n"


def _loaded(code: str, cwd: Path) -> set[str]:
    """The top-level modules in sys.modules after running ``code`` in a fresh interpreter (from ``cwd``)."""
    r = subprocess.run([sys.executable, "-c", code + REPORT], capture_output=True, text=True, cwd=cwd,
                       env={**os.environ, "PYTHONPATH": str(ROOT)}, timeout=120)
    assert r.returncode == 0, r.stderr[-2000:]
    return set(json.loads(r.stdout.splitlines()[-1]))


@pytest.fixture(scope="module")
def grasp_file(tmp_path_factory):
    path = tmp_path_factory.mktemp("imports") / "grasp.json"
    r = subprocess.run([sys.executable, "-m", "graspstab", "example", "--case", "2", "--kappa-co", "30"],
                       capture_output=True, text=True, cwd=ROOT, check=True)
    path.write_text(r.stdout)
    return path


def test_import_graspstab_loads_neither_pandas_nor_matplotlib_nor_the_course_tools(tmp_path):
    loaded = _loaded("import graspstab", tmp_path)
    assert "graspstab" in loaded and "numpy" in loaded  # the probe sees what was imported
    assert not loaded & set(HEAVY), sorted(loaded & set(HEAVY))


def test_analyze_command_loads_neither_pandas_nor_matplotlib(tmp_path, grasp_file):
    code = (f"import sys, runpy\nsys.argv = ['graspstab', 'analyze', {str(grasp_file)!r}]\n"
            "try:\n    runpy.run_module('graspstab', run_name='__main__')\n"
            "except SystemExit as exc:\n    assert exc.code == 0, exc.code\n")
    loaded = _loaded(code, tmp_path)
    assert {"graspstab", "jsonschema", "numpy"} <= loaded  # the command ran: it read and validated the file
    assert not loaded & set(HEAVY), sorted(loaded & set(HEAVY))


def test_simulate_command_loads_neither_pandas_nor_matplotlib(tmp_path):
    """The dynamics follow eigenvalue branches with the figures' function, not with their drawing."""
    moving = tmp_path / "moving.json"
    r = subprocess.run([sys.executable, "-m", "graspstab", "example", "--case", "2", "--kappa-co", "70", "--inertia"],
                       capture_output=True, text=True, cwd=ROOT, check=True)
    moving.write_text(r.stdout)
    code = (f"import sys, runpy\nsys.argv = ['graspstab', 'simulate', {str(moving)!r}, '--nudge', '1e-5,0,0,0,0',"
            " '--time', '0.01', '--json']\n"
            "try:\n    runpy.run_module('graspstab', run_name='__main__')\n"
            "except SystemExit as exc:\n    assert exc.code == 0, exc.code\n")
    loaded = _loaded(code, tmp_path)
    assert "scipy" in loaded  # the motion was integrated
    assert not loaded & set(HEAVY), sorted(loaded & set(HEAVY))


def test_table1_command_does_load_pandas_so_the_probe_can_see_it(tmp_path):
    """The counter-check: the same probe on a command that needs pandas finds it."""
    code = ("import sys, runpy\nsys.argv = ['graspstab', 'table1', '--format', 'csv']\n"
            "try:\n    runpy.run_module('graspstab', run_name='__main__')\n"
            "except SystemExit as exc:\n    assert exc.code == 0, exc.code\n")
    assert "pandas" in _loaded(code, tmp_path)


@pytest.mark.parametrize(("blocked", "args", "extra"), [
    ("pandas", ["table1"], "tables"),
    ("matplotlib", ["figures", "--out", "FIGURES"], "plot"),
])
def test_a_command_whose_extra_is_missing_says_in_one_line_which_extra_to_install(tmp_path, blocked, args, extra):
    """An install without the extra, imitated by blocking its module (None in sys.modules)."""
    args = [str(tmp_path / "figures") if a == "FIGURES" else a for a in args]
    code = (f"import sys\nsys.modules[{blocked!r}] = None\nsys.argv = ['graspstab', *{args!r}]\n"
            "from graspstab.cli import main\nsys.exit(main())\n")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=tmp_path,
                       env={**os.environ, "PYTHONPATH": str(ROOT)}, timeout=300)
    assert r.returncode == 2 and r.stdout == ""
    assert r.stderr == (f"graspstab {args[0]}: error: needs {blocked}, which is not installed: "
                        f'pip install "graspstab[{extra}]"\n')
