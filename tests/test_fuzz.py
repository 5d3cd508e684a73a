"""Fuzzing: no input ends in anything but a one-line GraspstabError naming its field, or a finite, consistent result.

Grasp documents (the paper's six cases, the box grasps, random grasps, one
with inertia) are mutated: a value of another type at any field, a key taken
away or added, extreme numbers (0, the edges of the accepted ranges and just
past them, 1e-300, 1e200, the float limit), normals that are not unit
vectors, zero to three objects, up to 150 fingers, nesting up to 5000 deep,
integers of up to 5000 digits, and the text itself broken (cut short, a
character changed, NaN and 1e999 literals, keys given twice, bytes that are
not UTF-8).  Each input is read by ``load_grasp`` (a dict, or a file) and, when
it is accepted, analysed; the property (:func:`check_outcome`):

* either a :class:`~graspstab.errors.GraspError` whose message is one line and
  names its field (or, for a whole-document problem, says which);
* or a finite Hessian, eigenvalues and gradient, and a verdict that agrees with
  its own numbers: stable exactly when in equilibrium (recomputed from G and
  its scale), condition (20) holds (recomputed from the sliding margins) and H
  is decided positive definite, with a reason that says which (``undecided`` when
  float64 cannot tell).

The same inputs go through the command line (``cli.main`` in-process, and a
real process on a few): exit 2 with one stderr line naming the file, or exit 0
with only finite numbers on stdout; never ``Traceback``.  The other commands'
arguments and the exercise checkers' answers are fuzzed the same way.

The generators take a :class:`random.Random`; hypothesis drives them here with
a fixed seed (``derandomize=True``), and ``benchmarks/soak_fuzz.py`` drives them
by the ten thousand (the soak reuses this module).
"""

from __future__ import annotations

import contextlib
import copy
import io
import json
import math
import random
import re
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from graspstab import cli, paper
from graspstab.core import grasp_file
from graspstab.core.model import MAX_CURVATURE, MAX_FORCE, MAX_LENGTH, MIN_CONTACT_CURVATURE, STIFFNESS_RANGE
from graspstab.core.stability import EQUILIBRIUM_TOL, analyze
from graspstab.design.boxes import BOX_CASES, box_pair
from graspstab.errors import GraspError, GraspstabError, UsageError, one_line
from graspstab.exercises import EXERCISES, CheckResult, check
from graspstab.verification.random_grasps import random_grasps

# -- the documents mutated -----------------------------------------------------------------------------


def seed_documents() -> list[dict]:
    """Valid grasp documents to start from: every case of the paper, every box grasp, random grasps, inertia."""
    docs = [paper.example_grasp(c, 30.0).to_dict() for c in paper.CASES]
    docs += [box_pair(c).to_dict() for c in BOX_CASES]
    docs += [g.to_dict() for g in random_grasps(8, seed=10)]
    with_inertia = copy.deepcopy(docs[1])
    for o in with_inertia["objects"]:
        o["inertia"] = {"mass": 0.1, "moment_of_inertia": 2e-5, "centre_of_mass": [0.0, 0.0]}
    return docs + [with_inertia]


SEEDS = seed_documents()

#: Values of other types (and odd values of the right type) put at a field.
ODD_VALUES = [None, True, False, "x", "", "1.0", "a\nb", [], {}, [1.0], [1.0, 2.0, 3.0], {"a": 1}, 0, -1, 1.5,
              [None, None], [[0.0, 0.0]], ["0", "1"], [True, False], "\u00e9\u2028\x00"]
#: Numbers at the edges of the accepted ranges, just past them, and far outside.
EDGES = [MAX_LENGTH, MAX_CURVATURE, MIN_CONTACT_CURVATURE, *STIFFNESS_RANGE, MAX_FORCE]
EXTREMES = sorted({0.0, -0.0, 5e-324, 1e-310, 1e-300, 1e-200, 1e-100, 1e-15, 1e-12, 1e-9, 1e-7, 1.0, 1e12, 1e15,
                   1e20, 1e100, 1e200, 1e300, 1.7976931348623157e308,
                   *EDGES, *(x * (1 + 1e-9) for x in EDGES), *(x * (1 - 1e-9) for x in EDGES)})
#: Key names an extra field may get.
EXTRA_KEYS = ["mu", "name", "friction", "", "objects", "position", "inertia", "x" * 200, "\n", "fingers", "1"]
#: Depths of nesting tried (the limit is grasp_file.MAX_DEPTH = 16).
DEPTHS = [5, 10, 14, 15, 16, 17, 30, 100, 1000, 5000]
#: Numbers of decimal digits of the huge integers tried.
DIGITS = [20, 300, 308, 309, 310, 400, 4300, 4301, 5000]


def _nodes(doc, path=()):
    """Every (path, value) of a document, the document itself first."""
    out, stack = [], [(path, doc)]
    while stack:
        p, v = stack.pop()
        out.append((p, v))
        if isinstance(v, dict):
            stack.extend(((*p, k), x) for k, x in v.items())
        elif isinstance(v, list):
            stack.extend(((*p, i), x) for i, x in enumerate(v))
    return sorted(out, key=lambda pv: [str(x) for x in pv[0]])


def _set(doc, path, value):
    if not path:
        return value
    target = doc
    for key in path[:-1]:
        target = target[key]
    target[path[-1]] = value
    return doc


def _numbers(doc):
    return [p for p, v in _nodes(doc) if isinstance(v, int | float) and not isinstance(v, bool)]


def _huge(rnd: random.Random) -> tuple:
    """A marker for an integer of many digits: ("HUGE", its text); the text is made without str(int)."""
    return "HUGE", rnd.choice(["", "-"]) + "1" + "0" * (rnd.choice(DIGITS) - 2) + str(rnd.randrange(10))


def _nest(depth: int, rnd: random.Random):
    inner = rnd.choice([[], {}, 1.0, "x"])
    for _ in range(depth):
        inner = [inner] if rnd.random() < 0.7 else {"a": inner}
    return inner


# Each mutation changes a document in place (or returns a new one); a HUGE / DEEP marker is put in the text later.
def m_type(doc, rnd):
    path, _ = rnd.choice(_nodes(doc))
    return _set(doc, path, copy.deepcopy(rnd.choice(ODD_VALUES)))


def m_missing(doc, rnd):
    dicts = [v for _, v in _nodes(doc) if isinstance(v, dict) and v]
    if dicts:
        d = rnd.choice(dicts)
        del d[rnd.choice(sorted(d))]
    return doc


def m_extra(doc, rnd):
    dicts = [v for _, v in _nodes(doc) if isinstance(v, dict)]
    if dicts:
        rnd.choice(dicts)[rnd.choice(EXTRA_KEYS)] = copy.deepcopy(rnd.choice(ODD_VALUES + EXTREMES))
    return doc


def m_extreme(doc, rnd):
    for _ in range(rnd.randint(1, 3)):
        paths = _numbers(doc)
        if not paths:
            break
        path = rnd.choice(paths)
        value = rnd.choice(EXTREMES) * rnd.choice((1, -1))
        if rnd.random() < 0.3:  # a value of the document itself, scaled by a power of ten
            value = _get(doc, path) * 10.0 ** rnd.randint(-300, 300)
        _set(doc, path, value)
    return doc


#: Values inside the accepted ranges, at their edges, by the field they go in (issue 10, part 2: finite or rejected).
IN_RANGE = {
    "position": [0.0, 1e-9, -1e-9, 1e-300, MAX_LENGTH, -MAX_LENGTH, 0.5 * MAX_LENGTH],
    "centre_of_mass": [0.0, MAX_LENGTH, -MAX_LENGTH],
    "curvature": [MAX_CURVATURE, -MAX_CURVATURE, MIN_CONTACT_CURVATURE, -MIN_CONTACT_CURVATURE, 1e-300, 0.0, 1e-12],
    "finger_curvature": [MAX_CURVATURE, -MAX_CURVATURE, 1e-300, 0.0, 1e-12, 1e-6],
    "stiffness": [*STIFFNESS_RANGE, 1e15, 1e-3],
    "force": [0.0, MAX_FORCE, -MAX_FORCE, 1e-300, 1e6],
    "mass": [1e-12, 1e9], "moment_of_inertia": [1e-30, 1e15],
}


def m_edge(doc, rnd):
    """One to four numbers set to the edges of their ranges (inside): the grasp is either analysed finitely or
    rejected for a reason of its own (two edges together may break a combined rule)."""
    for _ in range(rnd.randint(1, 4)):
        paths = [p for p in _numbers(doc) if any(k in IN_RANGE for k in p if isinstance(k, str))]
        if not paths:
            break
        path = rnd.choice(paths)
        field = [k for k in path if isinstance(k, str) and k in IN_RANGE][-1]
        _set(doc, path, rnd.choice(IN_RANGE[field]))
    return doc


def _get(doc, path):
    for key in path:
        doc = doc[key]
    return doc


def m_normal(doc, rnd):
    normals = [p for p, v in _nodes(doc) if p and p[-1] == "normal" and isinstance(v, list) and len(v) == 2
               and all(isinstance(x, float) for x in v)]
    if not normals:
        return doc
    path = rnd.choice(normals)
    n = np.array(_get(doc, path), float)
    factor = rnd.choice([1 + 1e-12, 1 + 5e-10, 1 + 1e-9, 1 + 2e-9, 1 + 1e-6, 0.5, 2.0, -1.0, 0.0, 1e300, 1e-300])
    turned = rnd.random() < 0.3
    if turned:  # a unit normal turned a little: still unit
        a = rnd.uniform(-3, 3)
        n = np.array([math.cos(a) * n[0] - math.sin(a) * n[1], math.sin(a) * n[0] + math.cos(a) * n[1]])
    with np.errstate(over="ignore"):  # n * 1e300 may overflow: that is the point
        return _set(doc, path, [float(x) for x in (n if turned else n * factor)])


def m_objects(doc, rnd):
    objects = doc.get("objects") if isinstance(doc, dict) else None
    if not isinstance(objects, list) or not objects:
        return doc
    doc["objects"] = [copy.deepcopy(rnd.choice(objects)) for _ in range(rnd.choice([0, 1, 3, 4]))]
    return doc


def m_fingers(doc, rnd):
    objects = doc.get("objects", []) if isinstance(doc, dict) else []
    objects = [o for o in objects if isinstance(o, dict) and isinstance(o.get("fingers"), list)] \
        if isinstance(objects, list) else []
    if not objects:
        return doc
    o = rnd.choice(objects)
    pool = o["fingers"] or [f for x in objects for f in x["fingers"]]
    count = rnd.choice([0, 1, 2, 5, 99, 100, 101, 150])
    o["fingers"] = [copy.deepcopy(rnd.choice(pool)) for _ in range(count)] if pool else []
    return doc


def m_nesting(doc, rnd):
    path, _ = rnd.choice(_nodes(doc))
    return _set(doc, path, ("DEEP", rnd.choice(DEPTHS)))


def m_huge(doc, rnd):
    paths = _numbers(doc) + [p for p, _ in _nodes(doc) if p and p[-1] == "name"]
    path = rnd.choice(paths) if paths and rnd.random() < 0.8 else None
    if path is None and isinstance(doc, dict):  # in an unknown field
        doc["zz"] = _huge(rnd)
        return doc
    return _set(doc, path or (), _huge(rnd))


def m_name(doc, rnd):
    fingers = [v for p, v in _nodes(doc) if p and isinstance(p[-1], int) and len(p) >= 2 and p[-2] == "fingers"
               and isinstance(v, dict)]
    if fingers:
        rnd.choice(fingers)["name"] = rnd.choice(["a\nb", "\r", "x" * 100, "x" * 101, "\u00e9", "\x1b[31m", "\ud800"])
    for f in fingers:  # a reason that names a finger: condition (20) broken
        if rnd.random() < 0.3 and isinstance(f.get("stiffness"), list) and len(f["stiffness"]) == 2:
            f["stiffness"][1] = 1.0
    return doc


MUTATIONS = {"type": m_type, "missing key": m_missing, "extra key": m_extra, "extreme number": m_extreme,
             "edge of a range": m_edge,
             "non-unit normal": m_normal, "object count": m_objects, "finger count": m_fingers,
             "deep nesting": m_nesting, "huge integer": m_huge, "finger name": m_name}


@contextlib.contextmanager
def _digits_unlimited():
    """int() of a long text, for the generator only (graspstab itself never needs it)."""
    old = sys.get_int_max_str_digits()
    sys.set_int_max_str_digits(0)
    try:
        yield
    finally:
        sys.set_int_max_str_digits(old)


def _materialise(doc):
    """The markers replaced: ("HUGE", n) by the integer, ("DEEP", d) by a nest d deep (iteratively)."""
    stack = [doc]
    out = doc
    if isinstance(doc, tuple):
        return _marker(doc)
    while stack:  # (a marker holds no other marker)
        v = stack.pop()
        items = v.items() if isinstance(v, dict) else enumerate(v) if isinstance(v, list) else ()
        for k, x in list(items):
            if isinstance(x, tuple):
                v[k] = _marker(x)
            elif isinstance(x, dict | list):
                stack.append(x)
    return out


def _marker(m):
    kind, n = m
    if kind == "HUGE":
        with _digits_unlimited():
            return int(n)
    inner = []
    for _ in range(n):
        inner = [inner]
    return inner


def _text(doc) -> str:
    """The document as JSON text, with the markers written out (no recursion in json.dumps for a deep nest)."""
    marks = []

    def encode(x):
        if isinstance(x, tuple):
            marks.append(x)
            return f"@@MARK{len(marks) - 1}@@"
        raise TypeError(x)

    def walk(v):
        if isinstance(v, tuple):
            return encode(v)
        if isinstance(v, dict):
            return {k: walk(x) for k, x in v.items()}
        if isinstance(v, list):
            return [walk(x) for x in v]
        return v

    text = json.dumps(walk(doc), indent=1, allow_nan=True)
    for i, (kind, n) in enumerate(marks):
        text = text.replace(f'"@@MARK{i}@@"', n if kind == "HUGE" else "[" * n + "]" * n)
    return text


def corrupt_text(text: str, rnd: random.Random) -> bytes:
    """The text of a grasp file broken in one of several ways."""
    how = rnd.choice(["cut", "delete", "insert", "nan", "duplicate", "bom", "bytes", "empty", "top"])
    if how == "cut":
        text = text[:rnd.randrange(len(text))]
    elif how == "delete":
        k = rnd.randrange(len(text))
        text = text[:k] + text[k + 1:]
    elif how == "insert":
        k = rnd.randrange(len(text))
        text = text[:k] + rnd.choice('{}[],:"\\ \n0e-.') + text[k:]
    elif how == "nan":
        numbers = list(re.finditer(r"-?\d+\.\d+(e[-+]?\d+)?", text))
        if numbers:
            m = rnd.choice(numbers)
            text = text[:m.start()] + rnd.choice(["NaN", "Infinity", "-Infinity", "1e999", "-1e999", "1e-999"]) \
                + text[m.end():]
    elif how == "duplicate":
        k = text.find("{", rnd.randrange(len(text)))
        if k >= 0:
            text = text[:k + 1] + rnd.choice(['"name": "x", ', '"friction": true, ', '"objects": [], ']) + text[k + 1:]
    elif how == "bom":
        return b"\xef\xbb\xbf" + text.encode()
    elif how == "bytes":
        data = bytearray(text.encode())
        data[rnd.randrange(len(data))] = rnd.choice([0x80, 0xC0, 0xFF, 0xE9])
        return bytes(data)
    elif how == "empty":
        return rnd.choice([b"", b"  \n", b"null", b"[]", b"3", b'"grasp"', b"true"])
    else:
        text = rnd.choice(["[" + text + "]", '{"grasp": ' + text + "}", text + text])
    return text.encode()


def generate(rnd: random.Random):
    """One input: (category, payload); the payload is a dict (read in-process) or bytes (a file's content)."""
    doc = copy.deepcopy(rnd.choice(SEEDS))
    category = rnd.choice([*MUTATIONS, "valid", "text"])
    if category == "text":
        return category, corrupt_text(_text(doc), rnd)
    if category != "valid":
        doc = MUTATIONS[category](doc, rnd)
        for _ in range(rnd.choice([0, 0, 1, 2])):  # sometimes more than one thing is wrong
            doc = MUTATIONS[rnd.choice(list(MUTATIONS))](doc, rnd)
    if rnd.random() < 0.5:
        return category, _text(doc).encode()
    return category, _materialise(doc)


# -- the property --------------------------------------------------------------------------------------------
#: What a message says when the problem is the whole document (its field is then "").
WHOLE_DOCUMENT = ("no such file", "is a directory", "cannot be read",
                  "not valid JSON", "is empty", "nested more than", "is larger than", "is not UTF-8",
                  "must be an object", "holds more than", "must be a JSON value", "the keys of an object")


def check_error(exc: GraspstabError, source: str | None = None) -> None:
    """A one-line message that names its field (and the file, when there is one)."""
    msg = str(exc)
    assert isinstance(exc, GraspError), repr(exc)
    assert msg.isprintable() and "\n" not in msg, repr(msg)
    assert len(msg) < 1000, msg
    if source is not None:
        assert msg.startswith(source + ": "), msg
    if exc.field:
        assert one_line(exc.field) in msg
    else:
        assert exc.problem.startswith(WHOLE_DOCUMENT), msg


def check_analysis(grasp) -> str:
    """The analysis is finite and its verdict agrees with its own numbers; returns the kind of verdict."""
    a = analyze(grasp)
    H, lam, G, scale = a.hessian, a.eigenvalues, a.gradient, a.gradient_scale
    reason = a.reason
    assert isinstance(reason, str) and reason.isprintable(), repr(reason)
    if not all(np.all(np.isfinite(x)) for x in (H, lam, G, scale)):
        # only where the model itself is infinite: a sliding finger exactly at the edge of condition (20)
        assert not a.stable and np.all(np.isfinite(G)) and np.all(np.isfinite(scale)), reason
        assert any(float(d) == 0.0 for d in a.sliding_margin.values()), reason
        assert "violates condition (20): k_y - kappa~ f_x = 0 N/m" in reason, reason
        return "infinite Hessian at the edge of condition (20)"
    in_eq = bool(np.all(np.abs(G) <= EQUILIBRIUM_TOL * scale))
    sliding_ok = all(bool(d > 0) for d in a.sliding_margin.values())
    assert bool(a.in_equilibrium) == in_eq and bool(a.sliding_ok) == sliding_ok
    stable = bool(a.stable)
    assert stable == (in_eq and sliding_ok and bool(a.positive_definite))
    if stable:
        assert reason.startswith("stable: "), reason
        assert lam[0] > 0 or "below its own rounding" in reason, (lam, reason)
        return "stable"
    if not in_eq:
        assert reason.startswith("not in equilibrium"), reason
        return "not in equilibrium"
    if not sliding_ok:
        assert "violates condition (20)" in reason, reason
        return "condition (20) fails"
    if bool(a.undecided):
        assert reason.startswith("undecided: ") and "condition number" in reason, reason
        return "undecided"
    assert reason.startswith("Hessian not positive definite"), reason
    assert lam[0] <= 0 or "scaled Hessian" in reason, (lam, reason)
    return "not positive definite"


def check_outcome(payload, folder: Path) -> str:
    """load_grasp + analyze on one input; returns 'rejected' or the kind of verdict; fails on anything else."""
    if isinstance(payload, bytes):
        path = folder / "fuzz.json"
        path.write_bytes(payload)
        source, arg = str(path), path
    else:
        source, arg = None, payload
    try:
        grasp = grasp_file.load_grasp(arg)
    except UsageError as exc:  # not a path, not a dict: a bad call
        assert not isinstance(arg, dict | Path) and str(exc).startswith("path_or_dict: must be the path"), exc
        return "rejected"
    except GraspstabError as exc:
        check_error(exc, source)
        return "rejected"
    return check_analysis(grasp)


# -- the command line ---------------------------------------------------------------------------------------
_NUMBER_WORD = re.compile(r"\b(nan|inf|-inf|NaN|Infinity)\b")


def run_cli(argv) -> tuple[int, str, str]:
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        try:
            code = cli.main(list(argv))
        except SystemExit as exc:  # argparse's usage errors
            code = exc.code
    return code, out.getvalue(), err.getvalue()


def check_cli(code: int, out: str, err: str, command: str, source: str | None = None) -> str:
    """Exit 0 with finite numbers only, or exit 2 with one stderr line (naming the file); never a traceback."""
    assert "Traceback" not in out + err
    assert code in (0, 2), (code, err)
    if code == 2:
        assert out == "" and err.count("\n") == 1 and err.endswith("\n"), (out, err)
        assert err.startswith((f"graspstab {command}: error: ", "graspstab: error: ")), err
        if source is not None:
            assert f": error: {source}: " in err, err
        return "rejected"
    if command == "analyze" and out.lstrip().startswith("{"):
        result = json.loads(out)
        for key in ("hessian", "eigenvalues", "gradient"):
            assert np.all(np.isfinite(np.array(result[key], float))), (key, result[key])
        assert isinstance(result["stable"], bool)
    else:
        numbers = out.split("\nstable:")[0] if command == "analyze" else out
        assert not _NUMBER_WORD.search(numbers), out
    return "accepted"


def analyze_file_on_the_command_line(payload: bytes, folder: Path, as_json: bool) -> str:
    path = folder / "cli.json"
    path.write_bytes(payload)
    code, out, err = run_cli(["analyze", str(path)] + (["--json"] if as_json else []))
    if code == 0:
        assert err == "", err
    return check_cli(code, out, err, "analyze", str(path))


#: Values tried for the parameters of the other commands.
PARAM_VALUES = ["0", "-1", "1e-300", "1e-9", "0.02", "1", "3", "12.5", "30", "200", "500", "1e9", "1e15", "1e18",
                "1e300", "1e999", "nan", "-inf", "x", "", "1" + "0" * 5000, "0x10", "1e-7", "2e-6", "7"]


#: Values a user would plausibly give.
PLAUSIBLE = ["0.02", "0.5", "1", "1.2", "3", "10", "30", "50", "100", "200", "500", "1000"]


def _range(v, rnd) -> str:
    """LO:HI, in order more often than not."""
    lo, hi = v(), v()
    try:
        if rnd.random() < 0.7 and float(lo) > float(hi):
            lo, hi = hi, lo
    except ValueError:
        pass
    return f"{lo}:{hi}"


def other_command(rnd: random.Random, figures: bool = False) -> list[str]:
    """Arguments of example, critical, map or table1 (and figures), drawn at random (ranges, params, axes, cases)."""
    v = lambda: rnd.choice(PARAM_VALUES if rnd.random() < 0.5 else PLAUSIBLE)  # noqa: E731
    command = rnd.choice(["example", "critical", "map", "table1"] + (["figures"] if figures else []))
    if command == "table1":
        return ["table1", "--format", rnd.choice(["markdown", "csv", "xml"])]
    args = [command]
    if command == "figures":
        args += ["--out", "FIGS", "--format", rnd.choice(["png", "svg", "pdf", "bmp"])]
    if command in ("example", "map"):
        args += ["--case", rnd.choice(["1", "2", "4", "6"] * 4 + ["0", "7", "two", "1" + "0" * 5000])]
    if command == "example":
        args += ["--kappa-co", v()]
    if command == "critical" and rnd.random() < 0.7:
        args += ["--lo", *_range(v, rnd).split(":")]
    if command == "map":
        names = ["kappa_co", "phi", "f_x", "kappa_f", "k", "r", "kappa_c"] * 3 + ["mu"]
        x, y = rnd.sample(names, 2)
        args += ["--x", f"{x}:{_range(v, rnd)}:{rnd.choice(['3', '5'] * 4 + ['1', '0', '2001'])}", "--y",
                 f"{y}:{_range(v, rnd)}:{rnd.choice(['3', '4'])}", "--out", "MAP"]
        if "kappa_co" not in (x, y) and rnd.random() < 0.8:
            args += ["--param", f"kappa_co={rnd.choice(PLAUSIBLE)}"]
        params = ["kappa_co", "phi", "f_x", "k", "r", "kappa_c", "kappa_f"]
    else:
        params = list(paper.OVERRIDES) + ["mu"]
    for _ in range(rnd.choice([0, 1, 1, 2])):
        args += ["--param", f"{rnd.choice(params)}={v()}"]
    return args


def check_other_command(args: list[str], folder: Path) -> str:
    args = [str(folder / "map.png") if a == "MAP" else str(folder / "figs") if a == "FIGS" else a for a in args]
    code, out, err = run_cli(args)
    if code == 0 and args[0] != "map":
        assert err == "", err
    return check_cli(code, out, err, args[0])


#: Answers of every kind an exercise checker may be given.
ANSWERS = [None, True, "abc", "53.5", {}, {"objects": []}, set(), {1, 2}, {7}, {1.5}, [], [1.0], [1e-3, 1e-3],
           [[1.0]], 10 ** 400, -(10 ** 5000), 1e300, -1e300, 5e-324, 0, -1, float("nan"), float("inf"), 1j,
           np.float32(3.0), np.array([1.0, 2.0]), b"12", object(), "grasp.json", range(10 ** 12), 53.5, 1e9, 1e10]
#: One answer of each kind, for the test (the soak takes them all).
SOME_ANSWERS = [None, True, "abc", {"objects": []}, {1, 2}, {7}, {1.5}, [], [1e-3, 1e-3], 10 ** 400, 1e300, -1,
                float("nan"), 1j, np.array([1.0, 2.0]), b"12", object(), range(10 ** 12), 53.5]


def check_answer(exercise_id: str, answer) -> str:
    try:
        result = check(exercise_id, answer)
    except GraspstabError as exc:
        msg = str(exc)
        assert msg.isprintable() and msg.startswith("answer: "), msg
        return "error"
    assert isinstance(result, CheckResult)
    text = str(result)
    assert text.isprintable() and (text == "correct" or text.startswith("not correct: ")), text
    return "correct" if result else "not correct"


# -- the tests ------------------------------------------------------------------------------------------------
FUZZ = settings(derandomize=True, deadline=None, database=None, print_blob=True,
                suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])


def test_the_seed_documents_are_valid_and_analysed():
    with tempfile.TemporaryDirectory() as folder:
        kinds = {check_outcome(doc, Path(folder)) for doc in SEEDS}
    assert "rejected" not in kinds and "stable" in kinds


@settings(FUZZ, max_examples=600)
@given(st.randoms(use_true_random=False))
def test_fuzzed_grasp_documents_are_rejected_in_one_line_or_analysed_consistently(rnd):
    _, payload = generate(rnd)
    with tempfile.TemporaryDirectory() as folder:
        check_outcome(payload, Path(folder))


@settings(FUZZ, max_examples=120)
@given(st.randoms(use_true_random=False), st.booleans())
def test_fuzzed_grasp_files_on_the_command_line_exit_2_in_one_line_or_print_finite_numbers(rnd, as_json):
    _, payload = generate(rnd)
    if not isinstance(payload, bytes):
        payload = json.dumps(payload).encode() if not _deep(payload) else b"[" * 3000 + b"]" * 3000
    with tempfile.TemporaryDirectory() as folder:
        analyze_file_on_the_command_line(payload, Path(folder), as_json)


def _deep(doc) -> bool:
    try:
        json.dumps(doc)
    except (RecursionError, ValueError):
        return True
    return False


@settings(FUZZ, max_examples=30)
@given(st.randoms(use_true_random=False))
def test_fuzzed_arguments_of_the_other_commands_exit_0_or_2_in_one_line(rnd):
    with tempfile.TemporaryDirectory() as folder:
        check_other_command(other_command(rnd), Path(folder))


def test_every_exercise_checker_takes_answers_of_every_kind():
    outcomes = {check_answer(eid, a) for eid in EXERCISES for a in SOME_ANSWERS}
    assert outcomes == {"error", "not correct"}


def test_a_real_process_prints_no_traceback_on_fuzzed_files(tmp_path):
    rnd = random.Random(2024)
    payloads = [b"[" * 100_000 + b"]" * 100_000, ("[" * 5 + "1" + "0" * 5000 + "]" * 5).encode()]
    while len(payloads) < 4:
        _, p = generate(rnd)
        if isinstance(p, bytes):
            payloads.append(p)
    for k, payload in enumerate(payloads):
        path = tmp_path / f"f{k}.json"
        path.write_bytes(payload)
        r = subprocess.run([sys.executable, "-m", "graspstab", "analyze", str(path), "--json"],
                           capture_output=True, text=True)
        assert "Traceback" not in r.stdout + r.stderr
        kind = check_cli(r.returncode, r.stdout, r.stderr, "analyze", str(path))
        assert kind == "rejected" or r.stderr == ""


# -- the examples of issue 10, kept as regression tests ------------------------------------------------------------
def test_exercise_answers_of_the_wrong_kind_say_so_in_one_line_or_not_correct():
    from graspstab.core.model import Contact

    for exercise_id, answer in [("critical-kappa-case2", {"kappa": 53.5}), ("critical-kappa-case2", "fifty"),
                                ("fd-hessian", {1.0}), ("case6-mode", 10 ** 400), ("eigenvalue-mm", None),
                                ("unstable-cases-phi", "12"), ("unstable-cases-phi", {1.5, 2}),
                                ("unstable-cases-phi", range(10 ** 12))]:
        with pytest.raises(UsageError) as info:
            check(exercise_id, answer)
        assert str(info.value).startswith("answer: ") and "\n" not in str(info.value)
    for exercise_id, answer, hint in [
        ("critical-kappa-case2", 1e300, "outside what the model takes (1e-06 to 1e+09 1/m): look lower"),
        ("largest-fx-case1", 1e300, "more than the model takes (1e+09 N): look lower"),
        ("unstable-cases-phi", {7, 1}, "Table 1 has cases 1 to 6 (got 7)"),
        ("one-sliding-finger", None, "give a graspstab.Grasp or a grasp-file dict (got None)"),
        ("one-sliding-finger", [1, 2], "give a graspstab.Grasp or a grasp-file dict"),
        ("one-sliding-finger", Contact([0.0, 0.0], [1.0, 0.0], 1.0), "give a graspstab.Grasp"),
        ("eq11a", "ab", "delta x_c11 is a vector of two numbers"),
        ("eq11a", {"x": 1}, "delta x_c11 is a vector of two numbers"),
    ]:
        result = check(exercise_id, answer)
        assert not result and hint in result.hint, (exercise_id, result.hint)
    with pytest.raises(UsageError, match="no exercise"):
        check(["critical-kappa-case2"], 1.0)  # not even hashable


def test_design_axes_and_bounds_beyond_the_ranges_name_the_axis():
    from graspstab import design

    for call, field, kind in [
            (lambda: design.stability_map(2, ("k", [1.0, 1e300]), "phi", kappa_co=30.0), "x (k)", GraspError),
            (lambda: design.stability_map(2, "kappa_co", ("r", [0.01, 1e4])), "y (r)", GraspError),
            (lambda: design.most_stable(1, {"f_x": (1.0, 1e300)}, kappa_co=30.0), "bounds['f_x']", GraspError),
            (lambda: design.stability_map([2], "kappa_co", "phi"), "case", UsageError),  # not a case number
            (lambda: design.stability_map(2, "kappa_co", "phi", k=[[1.0], [2.0, 3.0]]), "k", GraspError)]:
        with pytest.raises(kind) as info:
            call()
        assert str(info.value).startswith(field + ":") and "\n" not in str(info.value)
