"""The grasp file: JSON, checked against the JSON Schema shipped with the package.

The schema (``graspstab/schema/grasp.schema.json``, also :func:`schema`)
describes the form and states the accepted ranges, so that editors and other
tools can use it too; what it cannot express (finite numbers, unit normals,
contacts that can touch at one point, no tangential force on a frictionless
finger) is checked in code by :class:`graspstab.core.model.Grasp`, which
checks the ranges too (and words their messages).  Every problem raises
:class:`~graspstab.errors.GraspError` with one line naming the file, the field
path and what is wrong.

Validity is decided by jsonschema-rs (compiled: a valid file costs a tenth
of a millisecond); a document it refuses is validated again by jsonschema,
whose errors say where and why (``tests/test_grasp_file.py`` checks that
the two agree on every document of a corpus of broken files).

Before the schema, the document itself is checked, so that no input can
upset the JSON reader or the schema validator: at most ``MAX_FILE_BYTES``
bytes of UTF-8 text, nested at most ``MAX_DEPTH`` deep, at most
``MAX_VALUES`` values, each key given once and a string, every number
finite and within the float range (an integer of 5,000 digits is reported,
not parsed).

For example:

>>> from graspstab.paper import example_grasp
>>> d = example_grasp(2, kappa_co=30.0).to_dict()
>>> load_grasp(d).to_dict() == d
True
"""

from __future__ import annotations

import json
import math
import os
import re
import stat
import sys
from functools import lru_cache
from importlib import resources
from pathlib import Path

import jsonschema
import jsonschema_rs
import numpy as np

from ..errors import GraspError, UsageError, describe
from .model import Contact, Finger, Grasp, GraspedObject, Inertia

#: The largest grasp file read, bytes (a grasp of 200 fingers, written by ``dumps``, takes about 110 kB).
MAX_FILE_BYTES = 1_000_000
#: The deepest nesting of lists and objects in a grasp file (a grasp file needs 6: objects[0].fingers[0].position).
MAX_DEPTH = 16
#: Text nested deeper than this is refused before the JSON reader sees it, naming no field: how deep that
#: reader goes differs between Python versions (3.11's stops near 1000 levels, 3.13's goes on), so that the
#: message for a deep file is the same on each.  Up to this depth the check of the document names the field.
MAX_TEXT_DEPTH = 100
#: The most values (numbers, strings, lists, objects ...) in one grasp document.
MAX_VALUES = 100_000
#: Schema keywords that state a range: checked (and worded) by the model, see :func:`grasp_from_dict`.
_RANGE_KEYWORDS = {"minimum", "maximum", "exclusiveMinimum", "exclusiveMaximum", "not"}


@lru_cache(maxsize=1)
def schema() -> dict:
    """The JSON Schema (draft 2020-12) of the grasp file."""
    text = resources.files("graspstab").joinpath("schema/grasp.schema.json").read_text("utf-8")
    return json.loads(text)


@lru_cache(maxsize=1)
def _validator() -> jsonschema.Draft202012Validator:
    return jsonschema.Draft202012Validator(schema())


@lru_cache(maxsize=1)
def _fast_validator():
    """The same schema compiled by jsonschema-rs: it only says whether a document is valid (about 20 times
    faster than jsonschema); jsonschema, which reports where and why, runs only on a document it refuses."""
    return jsonschema_rs.validator_for(schema())


def _path(parts) -> str:
    """A field path, e.g. objects[1].fingers[0].stiffness; a key that is not a name is quoted: x["a b"]."""
    out = ""
    for p in parts:
        if isinstance(p, int):
            out += f"[{p}]"
        elif p.isidentifier():
            out += f".{p}" if out else p
        else:
            out += f"[{describe(p)}]"
    return out


class _TooLarge(float):
    """A number in a grasp file's text beyond the float range: infinite, and it remembers its text."""

    text: str

    def __new__(cls, text: str):
        number = super().__new__(cls, "-inf" if text.lstrip().startswith("-") else "inf")
        number.text = text
        return number


class _Keys(dict):
    """A JSON object as read, with the keys that appeared more than once in it."""

    duplicates: tuple = ()


def _parse_float(text: str) -> float:
    value = float(text)
    return value if math.isfinite(value) else _TooLarge(text)


def _parse_int(text: str):
    if len(text) > 320:  # beyond the float range (and, past 4,300 digits, beyond what int() reads)
        return _TooLarge(text)
    value = int(text)
    return value if abs(value) <= sys.float_info.max else _TooLarge(text)


def _pairs(pairs) -> dict:
    out = _Keys(pairs)
    if len(out) < len(pairs):
        seen, twice = set(), []
        for key, _ in pairs:
            if key in seen and key not in twice:
                twice.append(key)
            seen.add(key)
        out.duplicates = tuple(twice)
    return out


_JSON_STRING = re.compile(r'"[^"\\]*(?:\\.[^"\\]*)*"')
_NOT_A_BRACKET = re.compile(r"[^][{}]+")


def _text_depth(text: str) -> int:
    """How deep the lists and objects of a JSON text nest (the brackets outside its strings)."""
    brackets = np.frombuffer(_NOT_A_BRACKET.sub("", _JSON_STRING.sub("", text)).encode(), dtype=np.uint8)
    steps = np.where((brackets == ord("[")) | (brackets == ord("{")), 1, -1)
    return int(np.cumsum(steps).max(initial=0))


def _document_ok(doc) -> bool:
    """Whether :func:`_check_document` would pass ``doc``, decided fast (no field paths are made).

    Stricter, never looser: anything it does not recognise at once (a subclass, a number out of
    range, ...) makes it say False, and the full check then names the problem or passes the document.
    """
    if type(doc) is not dict and type(doc) is not _Keys:
        return False
    stack, count, largest = [(doc, 0)], 1, sys.float_info.max
    while stack:
        value, depth = stack.pop()
        if depth >= MAX_DEPTH:
            return False
        if type(value) is list:
            items = value
        else:
            if getattr(value, "duplicates", ()) or not all(type(k) is str for k in value):
                return False
            items = value.values()
        count += len(value)
        for v in items:
            kind = type(v)
            if kind is float:
                if v - v != 0.0:  # inf or nan
                    return False
            elif kind is list or kind is dict or kind is _Keys:
                stack.append((v, depth + 1))
            elif kind is int:
                if abs(v) > largest:
                    return False
            elif not (kind is str or kind is bool or v is None):
                return False
    return count <= MAX_VALUES


def _check_document(doc) -> None:
    """What the JSON reader and the schema validator need of a document: raise GraspError at the first problem.

    Iterative (any depth, even a dict that contains itself, is reported and
    not recursed into): at most MAX_DEPTH deep and MAX_VALUES values, string
    keys given once, JSON values only, finite numbers within the float range.
    """
    stack, count = [(doc, (), 0)], 0
    while stack:
        value, path, depth = stack.pop()
        count += 1
        if count > MAX_VALUES:
            raise GraspError("", f"holds more than {MAX_VALUES} values (a grasp of 200 fingers holds about 3500)")
        if isinstance(value, dict | list):
            if depth >= MAX_DEPTH:
                raise GraspError(_path(path), f"nested more than {MAX_DEPTH} levels deep (a grasp file needs 6)")
            if isinstance(value, list):
                stack.extend((v, (*path, i), depth + 1) for i, v in reversed(list(enumerate(value))))
                continue
            for key in value:
                if not isinstance(key, str):
                    raise GraspError(_path(path), f"the keys of an object must be strings (got {describe(key)})")
            twice = getattr(value, "duplicates", ())
            if twice:
                raise GraspError(_path((*path, twice[0])), "given twice in one object (JSON would keep only the last)")
            stack.extend((v, (*path, k), depth + 1) for k, v in reversed(list(value.items())))
        elif isinstance(value, _TooLarge):
            text = value.text if len(value.text) <= 30 else f"a number of {len(value.text)} characters"
            raise GraspError(_path(path), f"must be a number within the float range, abs() < 1.8e308 (got {text})")
        elif isinstance(value, float):
            if not math.isfinite(value):
                raise GraspError(_path(path), f"must be a finite number (got {value})")
        elif isinstance(value, bool) or value is None or isinstance(value, str):
            continue
        elif isinstance(value, int):
            if abs(value) > sys.float_info.max:
                raise GraspError(_path(path), f"must be a number within the float range, abs() < 1.8e308 "
                                 f"(got {describe(value)})")
        else:
            kind = type(value).__qualname__ if type(value).__module__ == "builtins" else \
                f"{type(value).__module__}.{type(value).__qualname__}"
            raise GraspError(_path(path), "must be a JSON value (an object, a list, a string, a number, true, "
                             f"false or null), not a {kind}" + (" (use .tolist())" if hasattr(value, "tolist") else ""))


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
        return _path(path), f"must be {kinds.get(error.validator_value, error.validator_value)} (got {describe(value)})"
    if v in ("minItems", "maxItems"):
        if path == ["objects"]:
            return "objects", f"must hold exactly two objects (got {len(value)})"
        if path and path[-1] == "fingers":
            return _path(path), (f"at most {error.validator_value} fingers per object (got {len(value)}): "
                                 "a hand has at most a few dozen contacts")
        return _path(path), f"must be a vector of 2 numbers (got {len(value)})"
    if v == "maxLength":
        return _path(path), f"at most {error.validator_value} characters (got {len(value)})"
    return _path(path), describe(error.message, 200)


def grasp_from_dict(doc) -> Grasp:
    """A :class:`~graspstab.core.model.Grasp` from a parsed grasp file (raises GraspError on bad input).

    The schema's errors of form (types, fields, sizes) are reported as the
    schema finds them; its ranges are left to the model, which checks the same
    ranges and says what is accepted and why (any range error the model would
    not see is still reported).

    Parameters
    ----------
    doc : dict
        A parsed grasp file (lengths in m, curvatures in 1/m, stiffness in
        N/m, forces in N).

    Returns
    -------
    Grasp
        A single grasp (batch shape ``()``).
    """
    return _from_dict(doc)


def _from_dict(doc, screened: bool = False) -> Grasp:
    """:func:`grasp_from_dict`; ``screened``: ``_document_ok(doc)`` is known to hold already."""
    if not (screened or _document_ok(doc)):
        _check_document(doc)  # names the problem (or finds none: then the document is fine)
    errors = [] if _fast_validator().is_valid(doc) else list(_validator().iter_errors(doc))
    form = [e for e in errors if e.validator not in _RANGE_KEYWORDS]
    if form:
        raise GraspError(*_describe(jsonschema.exceptions.best_match(form)))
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
    grasp = Grasp(tuple(objects), object_friction=doc["object_contact"]["friction"])
    if errors:  # a range the model let through: the schema and the model disagree
        raise GraspError(*_describe(jsonschema.exceptions.best_match(errors)))
    return grasp


def _kind(mode: int) -> str:
    """What a file that is not a regular file is, in words."""
    for test, name in ((stat.S_ISFIFO, "a named pipe (FIFO)"), (stat.S_ISCHR, "a character device"),
                       (stat.S_ISBLK, "a block device"), (stat.S_ISSOCK, "a socket")):
        if test(mode):
            return name
    return "not a regular file"


def _read(path: Path) -> str:
    """The text of a regular file, at most MAX_FILE_BYTES + 1 bytes of it.

    Anything that is not a regular file (a named pipe, a device, a socket) is refused at once:
    reading it could wait forever or never end.  The file is opened without blocking and checked
    again once open, so that a pipe put in its place meanwhile is refused too.
    """
    source = str(path)
    try:
        mode = os.stat(path).st_mode
        if stat.S_ISDIR(mode):
            raise IsADirectoryError
        if not stat.S_ISREG(mode):
            raise GraspError("", f"is {_kind(mode)}, not a grasp file (graspstab reads regular files only)", source)
        fd = os.open(path, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0))
        with os.fdopen(fd, "rb") as fh:
            status = os.fstat(fh.fileno())
            mode = status.st_mode
            if not stat.S_ISREG(mode):
                raise GraspError("", f"is {_kind(mode)}, not a grasp file (graspstab reads regular files only)",
                                 source)
            # as many bytes as the file holds (asking for MAX_FILE_BYTES at once allocates them all), then
            # whatever it grew by since, up to one byte past the limit
            first = min(status.st_size, MAX_FILE_BYTES) + 1
            data = fh.read(first)
            if len(data) == first:
                data += fh.read(MAX_FILE_BYTES + 1 - first)
    except GraspError:
        raise
    except FileNotFoundError:
        raise GraspError("", "no such file", source) from None
    except IsADirectoryError:
        raise GraspError("", "is a directory, not a grasp file", source) from None
    except NotADirectoryError:
        raise GraspError("", "no such file (a part of the path is not a folder)", source) from None
    except PermissionError:
        raise GraspError("", "cannot be read (permission denied)", source) from None
    except (OSError, ValueError) as exc:  # ValueError: a NUL in the path
        raise GraspError("", f"cannot be read ({exc.__class__.__name__}: {exc})", source) from None
    if len(data) > MAX_FILE_BYTES:
        raise GraspError("", f"is larger than {MAX_FILE_BYTES} bytes, the largest grasp file read "
                         "(a grasp of 200 fingers takes about 110 kB)", source)
    try:
        return data.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        raise GraspError("", f"is not UTF-8 text (byte {data[exc.start]:#04x} at offset {exc.start})",
                         source) from None


def load_grasp(path_or_dict) -> Grasp:
    """Read a grasp file (a path) or a grasp-file dictionary into a :class:`~graspstab.core.model.Grasp`.

    Raises :class:`~graspstab.errors.GraspError` (a ValueError) with one line
    naming the file, the field and the problem; :class:`~graspstab.errors.UsageError`
    when ``path_or_dict`` is neither a path (str or os.PathLike) nor a dict.

    Parameters
    ----------
    path_or_dict : str, os.PathLike or dict
        The path of a grasp file (JSON, at most MAX_FILE_BYTES bytes), or
        a grasp-file dictionary.

    Returns
    -------
    Grasp
        A single grasp (batch shape ``()``).
    """
    if isinstance(path_or_dict, dict):
        return grasp_from_dict(path_or_dict)
    if not isinstance(path_or_dict, str | os.PathLike):
        raise UsageError("path_or_dict", "must be the path of a grasp file (a str or os.PathLike) or a grasp-file "
                         f"dict (got {describe(path_or_dict)})")
    if not os.fspath(path_or_dict):
        raise GraspError("", "the path is empty (give the path of a grasp file)")
    path = Path(path_or_dict)
    source = str(path)
    text = _read(path)
    if not text.strip():
        raise GraspError("", "is empty (a grasp file is a JSON object)", source)
    if text.count("[") + text.count("{") > MAX_TEXT_DEPTH and _text_depth(text) > MAX_TEXT_DEPTH:  # (few brackets
        # cannot nest deep: the count, in C, spares most files the scan)
        raise GraspError("", f"nested more than {MAX_DEPTH} levels deep (a grasp file needs 6)", source)
    try:  # plain numbers first (the usual file): a number beyond the float range sends it to the careful reading
        plain = json.loads(text, object_pairs_hook=_pairs)
    except (ValueError, RecursionError):  # bad JSON (a ValueError), an integer too long for int(): read again
        plain = None
    screened = plain is not None and _document_ok(plain)
    if screened:
        doc = plain
    else:
        try:
            doc = json.loads(text, parse_float=_parse_float, parse_int=_parse_int, object_pairs_hook=_pairs)
        except json.JSONDecodeError as exc:
            raise GraspError("", f"not valid JSON: {exc.msg} (line {exc.lineno}, column {exc.colno})",
                             source) from None
        except RecursionError:
            raise GraspError("", f"nested more than {MAX_DEPTH} levels deep (a grasp file needs 6)",
                             source) from None
    try:
        return _from_dict(doc, screened)
    except GraspError as exc:
        raise exc.with_source(source) from None


def dumps(grasp: Grasp) -> str:
    """The grasp as the text of a grasp file (indented JSON).

    Parameters
    ----------
    grasp : Grasp
        A single grasp (batch shape ``()``).

    Returns
    -------
    str
        The grasp file's text, JSON indented by 2; ``load_grasp`` reads it
        back to the same numbers, from a file (or ``load_grasp(json.loads(text))``).
    """
    return json.dumps(grasp.to_dict(), indent=2)


from .args import check_module  # noqa: E402 - after the definitions it wraps

check_module(globals())
