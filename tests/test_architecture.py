"""The package's layout: which part may import which, read from the source (every import, at any depth).

The data flows one way.  The core (the model and its closed forms) imports nothing of graspstab
but ``errors``; the exact finite-motion route builds on the core; verification on both; the
paper's example on the core; design and dynamics on the paper; the book and the command line may
use everything.  Nothing imports the book's part but the command line and the ``exercises``
alias, and nothing imports the command line.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[1] / "graspstab"

#: For each part (a subpackage, or a top-level module), the parts it may import from.
ALLOWED = {
    "errors": set(),
    "core": {"errors"},
    "exact": {"errors", "core"},
    "verification": {"errors", "core", "exact"},
    "paper": {"errors", "core"},
    "design": {"errors", "core", "paper"},
    "dynamics": {"errors", "core", "exact", "paper", "design"},
    "book": {"errors", "core", "exact", "verification", "paper", "design", "dynamics"},
    "exercises": {"book"},
    "__init__": {"errors", "core"},
    "__main__": {"cli"},
    "cli": {"errors", "core", "exact", "verification", "paper", "design", "dynamics", "book"},
}


def part_of(module: str) -> str:
    """'graspstab.core.frames' -> 'core'; 'graspstab' -> '__init__'."""
    parts = module.split(".")
    return parts[1] if len(parts) > 1 else "__init__"


def module_name(path: Path) -> str:
    rel = path.relative_to(PACKAGE.parent).with_suffix("")
    parts = list(rel.parts)
    if parts[-1] == "__init__":
        parts = parts[:-1]
    return ".".join(parts)


def imported_modules(source: str, module: str, is_package: bool) -> list[str]:
    """Every graspstab module a source imports, relative imports resolved, at any depth of the code."""
    base = module.split(".") if is_package else module.split(".")[:-1]
    found = []
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, ast.Import):
            found += [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                anchor = base[: len(base) - node.level + 1]
                target = ".".join(anchor + ([node.module] if node.module else []))
            else:
                target = node.module or ""
            found.append(target)
            found += [f"{target}.{a.name}" for a in node.names]  # `from . import paper` imports a part
    return [m for m in found if m == "graspstab" or m.startswith("graspstab.")]


def violations(source: str, module: str, is_package: bool) -> list[str]:
    own = part_of(module)
    out = []
    for target in imported_modules(source, module, is_package):
        other = part_of(target)
        if other == own or target == "graspstab" and own != "__init__":
            continue
        if other not in ALLOWED:  # `from graspstab.core import x` also lists graspstab.core.x: not a part
            continue
        if other not in ALLOWED[own]:
            out.append(f"{module} imports {target} ({own} may not use {other})")
    return out


SOURCES = sorted(PACKAGE.rglob("*.py"))


def test_every_part_of_the_package_is_known():
    parts = {part_of(module_name(p)) for p in SOURCES}
    assert parts <= set(ALLOWED), parts - set(ALLOWED)
    assert {"core", "exact", "verification", "paper", "design", "book"} <= parts


@pytest.mark.parametrize("path", SOURCES, ids=[p.relative_to(PACKAGE).as_posix() for p in SOURCES])
def test_imports_follow_the_allowed_directions(path):
    found = violations(path.read_text(), module_name(path), path.name == "__init__.py")
    assert not found, "\n".join(found)


@pytest.mark.parametrize("source, module, is_package, bad", [
    ("from ..book.report import fingers_table", "graspstab.core.stability", False, True),
    ("def f():\n    from ..book import drawing", "graspstab.core.hessians", False, True),
    ("from .. import paper", "graspstab.core.frames", False, True),
    ("import graspstab.cli", "graspstab.design.maps", False, True),
    ("from ..core.frames import rot", "graspstab.exact.energy", False, False),
    ("from . import example", "graspstab.paper", True, False),
    ("from ..verification import brute_force", "graspstab.paper.claims", False, True),
])
def test_the_import_check_sees_a_wrong_direction(source, module, is_package, bad):
    """The check itself can fail: a core module importing the book part is caught, at any depth."""
    assert bool(violations(source, module, is_package)) == bad
