"""Every third-party module the package imports is declared in pyproject.toml, under the part that needs it.

The imports are read with ``ast`` from every file of ``graspstab/`` (module level and inside
functions alike), each top-level module mapped to the distribution that installs it
(``importlib.metadata.packages_distributions``), and checked against the core's
``dependencies`` or the extra of the file's part (:data:`PARTS`).
"""

import ast
import re
import sys
import tomllib
from importlib.metadata import packages_distributions
from pathlib import Path

import pytest

from graspstab import cli

ROOT = Path(__file__).resolve().parents[1]
PYPROJECT = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]

#: The extras a file of the package may import from, beyond the core's dependencies (every other file:
#: the core alone).  The command line imports each command's extra inside that command (cli.EXTRA_OF).
PARTS = {
    "graspstab/cli.py": ("plot", "tables", "course"),
    "graspstab/paper/example.py": ("tables",),
    "graspstab/paper/claims.py": ("tables",),
    "graspstab/paper/figures.py": ("plot",),
    "graspstab/core/kernel.py": ("fast",),  # numba, imported when the kernel is compiled
    "graspstab/design/boxes.py": ("tables",),
    "graspstab/design/maps.py": ("plot",),  # contourpy, for the boundary only
    "graspstab/design/plots.py": ("plot",),
    "graspstab/book/animation.py": ("plot",),
    "graspstab/book/drawing.py": ("plot",),
    "graspstab/book/explore.py": ("explore",),
    "graspstab/book/report.py": ("tables",),
    "graspstab/book/grading.py": ("course",),
    "graspstab/book/sandbox.py": ("course",),
    "graspstab/verification/brute_force.py": ("verify",),
    "graspstab/verification/contact_form.py": ("verify",),
    "graspstab/verification/high_precision.py": ("verify",),
}
#: Declared but run rather than imported by graspstab: pandas writes Markdown with tabulate (table1);
#: a submission is graded in an ipykernel kernel; design.robustness runs its tasks on the dask.distributed
#: Client a user passes (it calls the client's map and gather, and imports neither dask nor distributed).
RUN_NOT_IMPORTED = {"tabulate", "ipykernel", "dask", "distributed"}


def _canonical(name: str) -> str:
    return re.sub(r"[-_.]+", "-", name).lower()


def _name(requirement: str) -> str:
    return _canonical(re.match(r"[A-Za-z0-9][A-Za-z0-9._-]*", requirement).group(0))


def _extra(name: str, seen=()) -> set[str]:
    """The distributions an extra installs, the extras it names (graspstab[plot]) followed."""
    out = set()
    for req in PYPROJECT["optional-dependencies"][name]:
        if _name(req) == "graspstab":
            for inner in re.search(r"\[(.*)\]", req).group(1).split(","):
                assert inner.strip() not in seen, f"extra {name} names itself"
                out |= _extra(inner.strip(), (*seen, name))
        else:
            out.add(_name(req))
    return out


CORE = {_name(r) for r in PYPROJECT["dependencies"]}
EXTRAS = {name: _extra(name) for name in PYPROJECT["optional-dependencies"]}


def _imports(path: Path) -> set[str]:
    """The top-level modules ``path`` imports (absolute imports; relative ones are graspstab's own)."""
    out = set()
    for node in ast.walk(ast.parse(path.read_text(), str(path))):
        if isinstance(node, ast.Import):
            out |= {a.name.partition(".")[0] for a in node.names}
        elif isinstance(node, ast.ImportFrom) and node.level == 0:
            out.add(node.module.partition(".")[0])
    return out


def _third_party(modules) -> set[str]:
    return {m for m in modules if m not in sys.stdlib_module_names and m not in ("graspstab", "__future__")}


FILES = sorted(ROOT.glob("graspstab/**/*.py"))
DISTRIBUTIONS = packages_distributions()


def _distribution(module: str) -> str:
    found = DISTRIBUTIONS.get(module)
    assert found, f"no installed distribution provides the module {module!r}"
    return _canonical(found[0])


@pytest.mark.parametrize("path", FILES, ids=lambda p: str(p.relative_to(ROOT)))
def test_every_third_party_import_is_declared_for_its_part(path):
    rel = str(path.relative_to(ROOT))
    allowed = CORE.union(*(EXTRAS[e] for e in PARTS.get(rel, ())))
    undeclared = {m: _distribution(m) for m in _third_party(_imports(path)) if _distribution(m) not in allowed}
    assert not undeclared, (f"{rel} imports {undeclared} (module: distribution), not declared in pyproject.toml "
                            f"for its part ({', '.join(('core', *PARTS.get(rel, ())))})")


def test_the_parts_named_exist_and_every_file_named_is_in_the_package():
    assert set().union(*PARTS.values()) <= set(EXTRAS)
    assert all((ROOT / rel).is_file() for rel in PARTS)


def test_the_core_needs_numpy_scipy_and_the_schema_validators_alone():
    # jsonschema words what is wrong with a grasp file; jsonschema-rs decides fast that one is valid
    assert CORE == {"numpy", "scipy", "jsonschema", "jsonschema-rs"}
    core_files = [p for p in FILES if str(p.relative_to(ROOT)) not in PARTS]
    used = {_distribution(m) for p in core_files for m in _third_party(_imports(p))}
    assert used == CORE  # and each is used: none is declared for nothing


def test_every_declared_distribution_is_imported_by_its_part_or_named_as_run():
    imported = {_distribution(m) for p in FILES for m in _third_party(_imports(p))}
    for name, dists in EXTRAS.items():
        unused = dists - imported - RUN_NOT_IMPORTED
        assert not unused, f"extra {name} declares {sorted(unused)}, which graspstab never imports"
    for dist in RUN_NOT_IMPORTED:
        assert any(dist in d for d in EXTRAS.values()), dist


def test_the_command_lines_extra_of_each_late_module_installs_it():
    """cli.EXTRA_OF names the extra in its one-line error when a command's module is missing: it must be right."""
    late = _third_party(_imports(ROOT / "graspstab" / "cli.py")) - {"numpy"}
    assert late <= set(cli.EXTRA_OF)
    for module, extra in cli.EXTRA_OF.items():
        assert _distribution(module) in EXTRAS[extra], (module, extra)


def test_requirements_txt_pins_every_declared_distribution_exactly_and_installs_the_extras():
    lines = [line.split("#")[0].strip() for line in (ROOT / "requirements.txt").read_text().splitlines()]
    pins = dict(line.split("==") for line in lines if "==" in line)
    pins = {_canonical(k): v for k, v in pins.items()}
    for dist in CORE.union(*EXTRAS.values()):
        assert dist in pins, f"{dist} is declared in pyproject.toml but not pinned in requirements.txt"
    for req in [*PYPROJECT["dependencies"], *(r for rs in PYPROJECT["optional-dependencies"].values() for r in rs)]:
        if "==" in req:  # an exact pin in pyproject.toml is the one of requirements.txt
            assert pins[_name(req)] == req.split("==")[1].split(";")[0].strip(), req
    editable = [line for line in lines if line.startswith("-e")]
    assert editable == ['-e .[book,course,scale]'], editable
