"""The grasp file: JSON, checked against the JSON Schema shipped with the package.

The schema (``graspstab/schema/grasp.schema.json``, also :func:`schema`)
describes the form, so that editors and other tools can use it too; what it
cannot express (finite numbers, unit normals, contacts that can touch at one
point, no tangential force on a frictionless finger) is checked in code by
:class:`graspstab.core.model.Grasp`.  Every problem raises
:class:`~graspstab.errors.GraspError` with one line naming the file, the field
path and what is wrong.

For example:

>>> from graspstab.paper import example_grasp
>>> d = example_grasp(2, kappa_co=30.0).to_dict()
>>> load_grasp(d).to_dict() == d
True
"""

from __future__ import annotations

import json
import math
from functools import lru_cache
from importlib import resources
from pathlib import Path

import jsonschema

from ..errors import GraspError
from .model import Contact, Finger, Grasp, GraspedObject, Inertia


@lru_cache(maxsize=1)
def schema() -> dict:
    """The JSON Schema (draft 2020-12) of the grasp file."""
    text = resources.files("graspstab").joinpath("schema/grasp.schema.json").read_text("utf-8")
    return json.loads(text)


def _path(parts) -> str:
    out = ""
    for p in parts:
        out += f"[{p}]" if isinstance(p, int) else (f".{p}" if out else str(p))
    return out


def _short(value) -> str:
    text = json.dumps(value)
    return text if len(text) <= 40 else text[:37] + "..."


def _describe(error: jsonschema.ValidationError) -> tuple[str, str]:
    """A field path and a short message for a schema error."""
    path = list(error.absolute_path)
    v, value = error.validator, error.instance
    kinds = {"object": "an object", "array": "a list", "number": "a number",
             "boolean": "true or false", "string": "a string"}
    if v == "required":
        missing = [f for f in error.validator_value if f not in value]
        return _path(path + [missing[0]]), "missing"
    if v == "additionalProperties":
        extra = sorted(set(value) - set(error.schema.get("properties", {})))
        return _path(path + [extra[0]]), "unknown field"
    if v == "type":
        return _path(path), f"must be {kinds.get(error.validator_value, error.validator_value)} (got {_short(value)})"
    if v in ("minItems", "maxItems"):
        if path == ["objects"]:
            return "objects", f"must hold exactly two objects (got {len(value)})"
        return _path(path), f"must be a vector of 2 numbers (got {len(value)})"
    if v == "exclusiveMinimum":  # a stiffness component is named by its vector, a mass by itself
        return _path(path[:-1] if path and isinstance(path[-1], int) else path), f"must be > 0 (got {_short(value)})"
    if v == "minimum":
        return _path(path[:-1]), (f"force[0] = {_short(value)} < 0 would pull the object; "
                                  "a fingertip can only press (force[0] >= 0)")
    if v == "not":
        return _path(path), ("curvature 0 (a flat surface) at the contact between the objects is outside "
                             "the model: eq (6) moves each object about the centre of its circle of "
                             "curvature there, which a flat surface does not have")
    return _path(path), error.message


def _non_finite(value, path=()):
    """The path of the first NaN or infinity in a parsed document, or None."""
    if isinstance(value, float) and not math.isfinite(value):
        return list(path), value
    if isinstance(value, dict):
        items = value.items()
    elif isinstance(value, list):
        items = enumerate(value)
    else:
        return None
    for k, v in items:
        found = _non_finite(v, (*path, k))
        if found:
            return found
    return None


def grasp_from_dict(doc) -> Grasp:
    """A :class:`~graspstab.core.model.Grasp` from a parsed grasp file (raises GraspError on bad input)."""
    found = _non_finite(doc)
    if found:
        where, value = found
        raise GraspError(_path(where), f"must be a finite number (got {value})")
    validator = jsonschema.Draft202012Validator(schema())
    error = jsonschema.exceptions.best_match(validator.iter_errors(doc))
    if error is not None:
        raise GraspError(*_describe(error))
    objects = []
    for o in doc["objects"]:
        c = o["contact"]
        fingers = tuple(
            Finger(position=f["position"], normal=f["normal"], curvature=f["curvature"],
                   finger_curvature=f["finger_curvature"], stiffness=f["stiffness"],
                   force=f["force"], friction=f["friction"], name=f.get("name", ""))
            for f in o["fingers"])
        m = o.get("inertia")
        inertia = None if m is None else Inertia(m["mass"], m["moment_of_inertia"], m["centre_of_mass"])
        objects.append(GraspedObject(Contact(c["position"], c["normal"], c["curvature"]), fingers, inertia))
    return Grasp(tuple(objects), object_friction=doc["object_contact"]["friction"])


def load_grasp(path_or_dict) -> Grasp:
    """Read a grasp file (a path) or a grasp-file dictionary into a :class:`~graspstab.core.model.Grasp`.

    Raises :class:`~graspstab.errors.GraspError` (a ValueError) with one line
    naming the file, the field and the problem.
    """
    if isinstance(path_or_dict, dict):
        return grasp_from_dict(path_or_dict)
    path = Path(path_or_dict)
    source = str(path)
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise GraspError("", "no such file", source) from None
    except IsADirectoryError:
        raise GraspError("", "is a directory, not a grasp file", source) from None
    except (OSError, UnicodeDecodeError) as exc:
        raise GraspError("", f"cannot be read ({exc.__class__.__name__}: {exc})", source) from None
    if not text.strip():
        raise GraspError("", "is empty (a grasp file is a JSON object)", source)
    try:
        doc = json.loads(text)
    except json.JSONDecodeError as exc:
        raise GraspError("", f"not valid JSON: {exc.msg} (line {exc.lineno}, column {exc.colno})",
                         source) from None
    try:
        return grasp_from_dict(doc)
    except GraspError as exc:
        raise exc.with_source(source) from None


def dumps(grasp: Grasp) -> str:
    """The grasp as the text of a grasp file (indented JSON)."""
    return json.dumps(grasp.to_dict(), indent=2)
