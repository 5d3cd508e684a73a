"""Every public function of the package documents its parameters and its result (numpydoc, as scipy does).

"Public" is what a user is offered: the names in a module's ``__all__`` (or, without one, the names
defined there that do not start with ``_``), and the public methods of the public classes.  A
function with parameters has a ``Parameters`` section that names each of them; a function that
returns something has a ``Returns`` (or ``Yields``) section.  The sections are found by numpydoc's
own layout (a title line, then a line of dashes), read here without numpydoc itself.
"""

from __future__ import annotations

import importlib
import inspect
import pkgutil
import re

import pytest

import graspstab

SECTION = re.compile(r"^\s*(?P<title>[A-Z][A-Za-z ]+)\n\s*-{3,}\s*$", re.M)


def all_modules() -> list[str]:
    names = []
    for info in pkgutil.walk_packages(graspstab.__path__, "graspstab."):
        if info.name.endswith("__main__") or info.ispkg:
            continue
        names.append(info.name)
    return sorted(names)


def public_callables(module):
    """(qualified name, function) of each public function and public method of a public class."""
    names = getattr(module, "__all__", None)
    if names is None:
        names = [n for n, v in vars(module).items() if not n.startswith("_")
                 and getattr(v, "__module__", None) == module.__name__]
    for name in names:
        obj = getattr(module, name)
        if getattr(obj, "__module__", None) != module.__name__:
            continue  # re-exported: documented where it is defined
        if inspect.isfunction(obj):
            yield name, obj
        elif inspect.isclass(obj):
            for attr, value in vars(obj).items():
                if inspect.isfunction(value) and not attr.startswith("_"):
                    yield f"{name}.{attr}", value


def sections(doc: str) -> dict[str, str]:
    """Each numpydoc section's title -> its text."""
    found = list(SECTION.finditer(doc))
    return {m["title"].strip(): doc[m.end():found[i + 1].start() if i + 1 < len(found) else len(doc)]
            for i, m in enumerate(found)}


def problems(name: str, fn) -> list[str]:
    doc = inspect.getdoc(fn) or ""
    out = []
    if not doc:
        return [f"{name}: no docstring"]
    parts = sections(doc)
    params = [p for p in inspect.signature(fn).parameters.values() if p.name not in ("self", "cls")]
    if params:
        text = parts.get("Parameters")
        if text is None:
            out.append(f"{name}: no Parameters section")
        else:
            for p in params:
                shown = {inspect.Parameter.VAR_POSITIONAL: f"*{p.name}",
                         inspect.Parameter.VAR_KEYWORD: f"**{p.name}"}.get(p.kind, p.name)
                if not re.search(rf"(^|[\s,]){re.escape(shown)}\b", text.replace("\\*", "*").replace("\\_", "_")):
                    out.append(f"{name}: parameter {shown} not described")
    returns_none = inspect.signature(fn).return_annotation in (None, "None")
    if not returns_none and not ({"Returns", "Yields"} & parts.keys()):
        out.append(f"{name}: no Returns section")
    return out




@pytest.mark.parametrize("module_name", all_modules())
def test_public_functions_document_parameters_and_returns(module_name):
    module = importlib.import_module(module_name)
    found = [p for name, fn in public_callables(module) for p in problems(f"{module_name}.{name}", fn)]
    assert not found, "\n".join(found)


def test_every_module_is_checked():
    assert len(all_modules()) > 40 and "graspstab.core.assembly" in all_modules()


def test_the_check_sees_a_missing_section():
    def documented(grasp, tol=1.0):
        """Summary.

        Parameters
        ----------
        grasp : Grasp
            A grasp.
        tol : float
            In N.

        Returns
        -------
        bool
        """

    def undocumented(grasp, tol=1.0):
        """Summary, with grasp and tol named in prose only."""

    def half(grasp, tol=1.0):
        """Summary.

        Parameters
        ----------
        grasp : Grasp
            A grasp.

        Returns
        -------
        bool
        """

    assert problems("documented", documented) == []
    assert problems("undocumented", undocumented) == ["undocumented: no Parameters section",
                                                      "undocumented: no Returns section"]
    assert problems("half", half) == ["half: parameter tol not described"]
