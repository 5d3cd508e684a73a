"""The grasp file: its schema, the round trip, and every kind of bad input (API and command line)."""

import copy
import dataclasses
import json
import re
import subprocess
import sys

import jsonschema
import numpy as np
import pytest

import graspstab as gs
from graspstab import cli, paper
from graspstab.core import grasp_file
from graspstab.core.model import Grasp, GraspedObject
from graspstab.errors import GraspError, UsageError
from graspstab.verification.random_grasps import random_grasps

# The example of the issue, completed: a valid grasp file written by hand.
GOOD = {
    "object_contact": {"friction": False},
    "objects": [
        {"contact": {"position": [0.02, 0.0], "normal": [1.0, 0.0], "curvature": 30.0},
         "fingers": [
             {"name": "1", "position": [-0.01, 0.017320508], "normal": [-0.5, 0.866025404],
              "curvature": 50.0, "finger_curvature": 200.0, "stiffness": [500.0, 500.0],
              "force": [3.0, 0.0], "friction": True}]},
        {"contact": {"position": [-0.02, 0.0], "normal": [-1.0, 0.0], "curvature": 30.0},
         "fingers": [
             {"position": [0.01, 0.017320508], "normal": [0.5, 0.866025404],
              "curvature": 50.0, "finger_curvature": 200.0, "stiffness": [500.0, 500.0],
              "force": [3.0, 0.0], "friction": False}]},
    ],
}


def test_good_file_loads_and_matches_the_schema(tmp_path):
    jsonschema.validate(GOOD, grasp_file.schema())
    p = tmp_path / "g.json"
    p.write_text(json.dumps(GOOD))
    g = gs.load_grasp(p)
    assert g.n_coordinates == 5 and [len(o.fingers) for o in g.objects] == [1, 1]
    assert g.objects[0].fingers[0].name == "1" and g.objects[1].fingers[0].name == ""


@pytest.mark.parametrize("field", ["curvature", "finger_curvature"])
def test_a_flat_finger_contact_is_accepted(tmp_path, field):
    """A flat object face or a flat fingertip (one of the two) is inside the model."""
    p = tmp_path / "flat.json"
    p.write_text(json.dumps(_set(GOOD, F + (field,), 0.0)))
    g = gs.load_grasp(p)
    assert np.all(np.isfinite(gs.hessian(g)))


def test_schema_is_a_valid_draft_2020_12_schema():
    jsonschema.Draft202012Validator.check_schema(grasp_file.schema())


def test_to_dict_round_trips_through_load_grasp():
    for g in random_grasps(20, seed=5) + [paper.example_grasp(c, 30.0) for c in paper.CASES]:
        d = g.to_dict()
        jsonschema.validate(d, grasp_file.schema())
        again = gs.load_grasp(json.loads(json.dumps(d)))
        assert again.to_dict() == d
        assert np.array_equal(gs.hessian(again), gs.hessian(g))


def test_to_dict_refuses_a_batch_and_item_picks_one():
    g = paper.example_grasp(1, np.array([10.0, 20.0]))
    with pytest.raises(GraspError, match="batch of shape"):
        g.to_dict()
    assert g.item(1).to_dict()["objects"][0]["contact"]["curvature"] == 20.0


def _set(doc, path, value):
    d = copy.deepcopy(doc)
    target = d
    for key in path[:-1]:
        target = target[key]
    if value is KeyError:
        del target[path[-1]]
    else:
        target[path[-1]] = value
    return d


F = ("objects", 1, "fingers", 0)
# (name, file text or mutation, field path expected in the message, phrase expected)
BAD = [
    ("not json", "{\"objects\": [", "", "not valid JSON"),
    ("empty", "", "", "is empty"),
    ("whitespace only", "  \n", "", "is empty"),
    ("top level a list", "[1, 2]", "", "must be an object"),
    ("missing field", _set(GOOD, F + ("stiffness",), KeyError), "objects[1].fingers[0].stiffness", "missing"),
    ("missing object_contact", _set(GOOD, ("object_contact",), KeyError), "object_contact", "missing"),
    ("wrong type", _set(GOOD, F + ("stiffness",), "stiff"), "objects[1].fingers[0].stiffness", "must be a list"),
    ("wrong type in vector", _set(GOOD, F + ("position",), [0.0, "x"]),
     "objects[1].fingers[0].position[1]", "must be a number"),
    ("bool friction", _set(GOOD, F + ("friction",), "yes"), "objects[1].fingers[0].friction", "true or false"),
    ("unknown field", _set(GOOD, F + ("mu",), 0.3), "objects[1].fingers[0].mu", "unknown field"),
    ("nan", json.dumps(GOOD).replace('"curvature": 50.0', '"curvature": NaN', 1),
     "objects[0].fingers[0].curvature", "finite"),
    ("infinity", json.dumps(GOOD).replace('"finger_curvature": 200.0', '"finger_curvature": -Infinity', 1),
     "objects[0].fingers[0].finger_curvature", "finite"),
    ("vector too long", _set(GOOD, F + ("position",), [0.0, 0.1, 0.2]),
     "objects[1].fingers[0].position", "vector of 2 numbers"),
    ("vector too short", _set(GOOD, ("objects", 0, "contact", "normal"), [1.0]),
     "objects[0].contact.normal", "vector of 2 numbers"),
    ("normal not unit", _set(GOOD, F + ("normal",), [0.5, 0.9]), "objects[1].fingers[0].normal", "unit vector"),
    ("normal off by 1e-8", _set(GOOD, ("objects", 0, "contact", "normal"), [1.0 + 1e-8, 0.0]),
     "objects[0].contact.normal", "unit vector"),
    ("zero stiffness", _set(GOOD, F + ("stiffness",), [0.0, 500.0]), "objects[1].fingers[0].stiffness", "> 0"),
    ("negative stiffness", _set(GOOD, F + ("stiffness",), [500.0, -1.0]), "objects[1].fingers[0].stiffness", "> 0"),
    ("flat tip on flat face", _set(_set(GOOD, F + ("curvature",), 0), F + ("finger_curvature",), 0.0),
     "objects[1].fingers[0]", "line contact"),
    ("flat object contact", _set(GOOD, ("objects", 0, "contact", "curvature"), 0.0),
     "objects[0].contact.curvature", "flat"),
    ("objects cannot touch", _set(GOOD, ("objects", 1, "contact", "curvature"), -40.0),
     "objects[0].contact.curvature + objects[1].contact.curvature", "cannot touch"),
    ("finger cannot touch", _set(GOOD, F + ("curvature",), -300.0), "objects[1].fingers[0]", "cannot touch"),
    ("tangential force without friction", _set(GOOD, F + ("force",), [3.0, 0.5]),
     "objects[1].fingers[0].force", "frictionless finger cannot carry a tangential force"),
    ("pulling finger", _set(GOOD, F + ("force",), [-1.0, 0.0]), "objects[1].fingers[0].force", "can only press"),
    ("one object", _set(GOOD, ("objects",), GOOD["objects"][:1]), "objects", "exactly two objects"),
    ("three objects", _set(GOOD, ("objects",), GOOD["objects"] * 2 + GOOD["objects"][:1]),
     "objects", "exactly two objects"),
    # issue 10: what the JSON reader cannot take, and sizes no grasp has
    ("integer too large for a float", json.dumps(GOOD).replace('"stiffness": [500.0, 500.0]',
                                                               '"stiffness": [1' + "0" * 400 + ", 500]", 1),
     "objects[0].fingers[0].stiffness[0]", "within the float range"),
    ("integer of 5000 digits in an unknown field",
     json.dumps(GOOD).replace('"friction": false}', '"friction": false, "x": 1' + "0" * 5000 + "}", 1),
     "object_contact.x", "within the float range"),
    ("1e999", json.dumps(GOOD).replace('"curvature": 30.0', '"curvature": 1e999', 1),
     "objects[0].contact.curvature", "float range, abs() < 1.8e308 (got 1e999)"),
    ("nested 1000 deep", "[" * 1000 + "]" * 1000, "", "nested more than 16 levels deep"),
    ("nested 100000 deep", "[" * 100_000 + "]" * 100_000, "", "nested more than 16 levels deep"),
    ("a name nested 1000 deep", json.dumps(GOOD).replace('"name": "1"', '"name": ' + "[" * 1000 + "]" * 1000),
     "", "nested more than 16 levels deep"),
    ("a name nested 20 deep", json.dumps(GOOD).replace('"name": "1"', '"name": ' + "[" * 20 + "]" * 20),
     "objects[0].fingers[0].name" + "[0]" * 11, "nested more than 16 levels deep"),
    ("key given twice", json.dumps(GOOD).replace('"name": "1"', '"name": "1", "name": "2"'),
     "objects[0].fingers[0].name", "given twice"),
    ("not UTF-8", b'{"object_contact": {"friction": false}, "objects": ["\xe9"]}', "", "not UTF-8"),
    ("larger than 1 MB", " " * 1_000_001, "", "larger than 1000000 bytes"),
    ("a finger at 1e200 m", _set(GOOD, F + ("position",), [1e200, 0.0]), "objects[1].fingers[0].position",
     "within +-1000 m"),
    ("both contact curvatures 1e-200", _set(_set(GOOD, ("objects", 0, "contact", "curvature"), 1e-200),
                                            ("objects", 1, "contact", "curvature"), 1e-200),
     "objects[0].contact.curvature", "at least 1e-06 1/m"),
    ("stiffness near the float limit", _set(GOOD, F + ("stiffness",), [500.0, 1.7e308]),
     "objects[1].fingers[0].stiffness", "between 1e-06 and 1e+18 N/m"),
    ("force near the float limit", _set(GOOD, F + ("force",), [1e308, 0.0]), "objects[1].fingers[0].force",
     "within +-1e+09 N"),
    ("sharper than 1 nm", _set(GOOD, F + ("finger_curvature",), 1e10), "objects[1].fingers[0].finger_curvature",
     "within +-1e+09 1/m"),
    ("nearly a line contact", _set(_set(GOOD, F + ("curvature",), 1e-200), F + ("finger_curvature",), 1e-200),
     "objects[1].fingers[0]", "below 1e-06 1/m"),
    ("101 fingers", _set(GOOD, ("objects", 1, "fingers"), GOOD["objects"][1]["fingers"] * 101),
     "objects[1].fingers", "at most 100 fingers"),
    ("a name of 101 characters", _set(GOOD, ("objects", 0, "fingers", 0, "name"), "x" * 101),
     "objects[0].fingers[0].name", "at most 100 characters"),
    ("a mass of 1e-300 kg", _set(GOOD, ("objects", 0, "inertia"),
                                 {"mass": 1e-300, "moment_of_inertia": 1e-5, "centre_of_mass": [0.0, 0.0]}),
     "objects[0].inertia.mass", "between 1e-12 and 1e+09 kg"),
    ("a key that is not a name", _set(GOOD, ("objects", 0, "a b"), 1), "objects[0]['a b']", "unknown field"),
]


def _write(tmp_path, content):
    p = tmp_path / "grasp.json"
    if isinstance(content, bytes):
        p.write_bytes(content)
    else:
        p.write_text(content if isinstance(content, str) else json.dumps(content))
    return p


@pytest.mark.parametrize("name, content, field, phrase", BAD, ids=[b[0] for b in BAD])
def test_bad_file_raises_a_value_error_naming_file_and_field(tmp_path, name, content, field, phrase):
    p = _write(tmp_path, content)
    with pytest.raises(GraspError) as info:
        gs.load_grasp(p)
    assert isinstance(info.value, ValueError)
    msg = str(info.value)
    assert msg.startswith(str(p)) and phrase in msg and "\n" not in msg
    assert info.value.field == field


@pytest.mark.parametrize("name, content, field, phrase", BAD, ids=[b[0] for b in BAD])
def test_bad_file_on_the_command_line_exits_2_with_one_line(tmp_path, capsys, name, content, field, phrase):
    p = _write(tmp_path, content)
    assert cli.main(["analyze", str(p)]) == 2
    out, err = capsys.readouterr()
    assert out == "" and err.count("\n") == 1
    assert str(p) in err and field in err and phrase in err


def test_missing_path(tmp_path, capsys):
    p = tmp_path / "nope.json"
    with pytest.raises(GraspError, match="no such file"):
        gs.load_grasp(p)
    assert cli.main(["analyze", str(p)]) == 2
    err = capsys.readouterr().err
    assert err == f"graspstab analyze: error: {p}: no such file\n"


def test_a_directory_is_not_a_grasp_file(tmp_path, capsys):
    assert cli.main(["analyze", str(tmp_path)]) == 2
    assert "is a directory" in capsys.readouterr().err


def test_dict_input_gives_the_same_errors_without_a_file_name():
    with pytest.raises(GraspError) as info:
        gs.load_grasp(_set(GOOD, F + ("stiffness",), [0.0, 500.0]))
    assert str(info.value).startswith("objects[1].fingers[0].stiffness: must be > 0")


def test_real_process_prints_no_traceback(tmp_path):
    for content in ("{", json.dumps(_set(GOOD, F + ("normal",), [0.5, 0.9]))):
        p = _write(tmp_path, content)
        r = subprocess.run([sys.executable, "-m", "graspstab", "analyze", str(p)],
                           capture_output=True, text=True)
        assert r.returncode == 2 and "Traceback" not in r.stderr and r.stderr.count("\n") == 1
        assert r.stdout == ""


def test_api_grasps_are_checked_too():
    from graspstab.core.model import Contact, Finger, Grasp, GraspedObject

    c = Contact([0.0, 0.0], [1.0, 0.0], 10.0)
    f = Finger([0.0, 0.1], [0.0, 1.0], 10.0, 100.0, [1.0, 1.0], [1.0, 0.0], False)
    Grasp((GraspedObject(c, (f,)), GraspedObject(c, ())), False)  # fine
    bad = Finger([0.0, 0.1], [0.0, 1.0], 10.0, 100.0, [1.0, 1.0], [[1.0, 0.0], [1.0, 0.2]], False)
    with pytest.raises(GraspError, match=r"objects\[0\].fingers\[0\].force"):
        Grasp((GraspedObject(c, (bad,)), GraspedObject(c, ())), False)
    with pytest.raises(GraspError, match="number"):
        Finger("abc", [0.0, 1.0], 10.0, 100.0, [1.0, 1.0], [1.0, 0.0], False)
    with pytest.raises(GraspError, match="broadcast"):
        paper.example_grasp(1, np.ones(3), phi=np.ones(4))


# -- issue 10: no traceback, no silent non-finite number ------------------------------------------------
@pytest.mark.parametrize("arg", [[GOOD], None, 3, 2.5, b"g.json", GOOD["objects"]])
def test_load_grasp_of_neither_a_path_nor_a_dict_is_a_usage_error(arg):
    with pytest.raises(UsageError) as info:
        gs.load_grasp(arg)
    assert str(info.value).startswith("path_or_dict: must be the path of a grasp file") and "\n" not in str(info.value)


@pytest.mark.parametrize("doc, field, phrase", [
    (_set(GOOD, ("objects", 0, "contact"), {1: 2}), "objects[0].contact", "keys of an object must be strings"),
    (_set(GOOD, F + ("stiffness",), [10 ** 5000, 500.0]), "objects[1].fingers[0].stiffness[0]",
     "(got an integer of 5001 digits)"),
    (_set(GOOD, F + ("stiffness",), [10 ** 400, 500.0]), "objects[1].fingers[0].stiffness[0]", "float range"),
    (_set(GOOD, F + ("position",), np.array([0.0, 0.1])), "objects[1].fingers[0].position",
     "not a numpy.ndarray (use .tolist())"),
    (_set(GOOD, F + ("position",), (0.0, 0.1)), "objects[1].fingers[0].position", "not a tuple"),
])
def test_dicts_that_no_json_file_can_hold_are_one_line_errors(doc, field, phrase):
    with pytest.raises(GraspError) as info:
        gs.load_grasp(doc)
    assert info.value.field == field and phrase in str(info.value) and "\n" not in str(info.value)


def test_a_dict_that_holds_itself_is_reported_not_recursed_into():
    doc = copy.deepcopy(GOOD)
    doc["objects"][0]["fingers"][0]["name"] = doc["objects"]
    with pytest.raises(GraspError, match="nested more than 16 levels deep"):
        gs.load_grasp(doc)


def test_a_finger_name_with_a_newline_keeps_the_reason_one_line():
    doc = paper.example_grasp(2, 30.0).to_dict()  # in equilibrium; finger 12 slides
    finger = ("objects", 0, "fingers", 1)
    doc = _set(_set(doc, finger + ("name",), "a\nb"), finger + ("stiffness",), [500.0, 1.0])  # violates (20)
    reason = gs.analyze(gs.load_grasp(doc)).reason
    assert "('a\\nb') violates condition (20)" in reason and "\n" not in reason


def test_the_schema_states_the_models_ranges():
    from graspstab.core import model

    d = grasp_file.schema()["$defs"]
    finger = d["finger"]["properties"]
    inertia = d["object"]["properties"]["inertia"]["properties"]
    assert d["point"]["items"]["maximum"] == -d["point"]["items"]["minimum"] == model.MAX_LENGTH
    assert d["contact_curvature"]["maximum"] == d["finger_contact_curvature"]["maximum"] == model.MAX_CURVATURE
    assert d["contact_curvature"]["not"]["exclusiveMaximum"] == model.MIN_CONTACT_CURVATURE
    items = finger["stiffness"]["items"]
    assert (items["minimum"], items["maximum"]) == model.STIFFNESS_RANGE
    assert finger["force"]["prefixItems"][0]["maximum"] == finger["force"]["prefixItems"][1]["maximum"] \
        == model.MAX_FORCE
    assert (inertia["mass"]["minimum"], inertia["mass"]["maximum"]) == model.MASS_RANGE
    assert (inertia["moment_of_inertia"]["minimum"], inertia["moment_of_inertia"]["maximum"]) == model.MOMENT_RANGE
    assert d["object"]["properties"]["fingers"]["maxItems"] == model.MAX_FINGERS
    assert finger["name"]["maxLength"] == model.MAX_NAME


@pytest.mark.parametrize("field, value, phrase", [
    (("objects", 0, "contact", "position"), [1001.0, 0.0], "within +-1000 m"),
    (("objects", 0, "contact", "curvature"), 2e9, "within +-1e+09 1/m"),
    (("objects", 0, "contact", "curvature"), 5e-7, "at least 1e-06 1/m"),
    (F + ("stiffness",), [500.0, 5e-7], "between 1e-06 and 1e+18 N/m"),
    (F + ("stiffness",), [2e18, 500.0], "between 1e-06 and 1e+18 N/m"),
])
def test_the_schemas_ranges_give_the_models_messages(field, value, phrase):
    doc = _set(GOOD, field, value)
    assert list(jsonschema.Draft202012Validator(grasp_file.schema()).iter_errors(doc))  # the schema sees it too
    with pytest.raises(GraspError, match=re.escape(phrase)):
        gs.load_grasp(doc)


def test_every_grasp_of_the_paper_the_boxes_and_the_random_checks_lies_inside_the_ranges():
    """They are made (Grasp checks the ranges when made), and the ranges leave them a wide margin."""
    from graspstab.core import model
    from graspstab.design.boxes import BOX_CASES, box_pair

    grasps = ([paper.example_grasp(c, paper.KAPPA_CO) for c in paper.CASES] + [box_pair(c) for c in BOX_CASES]
              + random_grasps(500, seed=3))
    for g in grasps:
        for o in g.objects:
            assert np.all(np.abs(o.contact.position) < 1e-3 * model.MAX_LENGTH)
            assert np.all(np.abs(o.contact.curvature) >= 1e5 * model.MIN_CONTACT_CURVATURE)
            for f in o.fingers:
                assert np.all(np.abs(f.position) < 1e-3 * model.MAX_LENGTH)
                assert np.all(np.abs(f.curvature) < 1e-3 * model.MAX_CURVATURE)
                assert np.all(f.stiffness < 1e-9 * model.STIFFNESS_RANGE[1])
                assert np.all(f.stiffness > 1e6 * model.STIFFNESS_RANGE[0])
                assert np.all(np.abs(f.force) < 1e-6 * model.MAX_FORCE)


@pytest.mark.parametrize("make, phrase", [
    (lambda c, f: f(friction="yes"), "friction: must be True or False"),
    (lambda c, f: f(name=5), "name: must be a string"),
    (lambda c, f: f(position=[10 ** 400, 0.0]), "position: must be a number within the float range"),
    (lambda c, f: f(position=None), "position: must be a number or an array of numbers (got None)"),
    (lambda c, f: f(position=["0", "1"]), "position: must be a number"),
    (lambda c, f: f(curvature=1j), "curvature: must be a number"),
    (lambda c, f: Grasp(None, False), "objects: must be two GraspedObject records"),
    (lambda c, f: Grasp((GraspedObject(c, None), GraspedObject(c)), False), "fingers: must be a sequence"),
    (lambda c, f: Grasp((GraspedObject(c, (f(),)), GraspedObject(c)), np.array([True, False])),
     "object_friction: must be True or False"),
    (lambda c, f: Grasp((GraspedObject(c, ("finger",)), GraspedObject(c)), False),
     "objects[0].fingers[0]: must be a Finger"),
])
def test_records_made_in_python_with_wrong_types_are_one_line_errors(make, phrase):
    from graspstab.core.model import Contact, Finger

    c = Contact([0.0, 0.0], [1.0, 0.0], 10.0)

    def finger(**change):
        values = dict(position=[0.0, 0.1], normal=[0.0, 1.0], curvature=10.0, finger_curvature=100.0,
                      stiffness=[1.0, 1.0], force=[1.0, 0.0], friction=False, name="")
        return Finger(**{**values, **change})

    with pytest.raises(GraspError) as info:
        make(c, finger)
    assert str(info.value).startswith(phrase) and "\n" not in str(info.value)


def _mutations(doc, rng, count):
    """Documents made from ``doc`` by one random change of form each: a key removed or added, a value of
    another type, a vector of another length, a number outside the schema's range, a list emptied."""
    paths = []

    def walk(x, path):
        paths.append(path)
        if isinstance(x, dict):
            for k, v in x.items():
                walk(v, (*path, k))
        elif isinstance(x, list):
            for i, v in enumerate(x):
                walk(v, (*path, i))

    walk(doc, ())
    replacements = [None, True, "1", 1, -1.0, 0.0, 1e12, -1e12, [], [1.0], [1.0, 2.0, 3.0], {}, {"x": 1},
                    [[1.0, 2.0]], "x" * 200]
    for _ in range(count):
        d = copy.deepcopy(doc)
        path = paths[rng.integers(len(paths))]
        if not path:
            continue
        parent = d
        for p in path[:-1]:
            parent = parent[p]
        action = rng.integers(3)
        if action == 0 and isinstance(parent, dict):
            del parent[path[-1]]
        elif action == 1 and isinstance(parent, dict):
            parent["extra_field"] = 1.0
        else:
            parent[path[-1]] = replacements[rng.integers(len(replacements))]
        yield d


def test_the_fast_schema_check_agrees_with_jsonschema_on_every_document():
    """jsonschema-rs decides validity alone (a valid file skips jsonschema): both must say the same."""
    rng = np.random.default_rng(11)
    docs = [paper.example_grasp(c, 30.0).to_dict() for c in range(1, 7)]
    docs += [g.to_dict() for g in random_grasps(10, seed=5)]
    docs.append(paper.example_grasp(2, 30.0, inertia=True).to_dict())
    checked = {True: 0, False: 0}
    for doc in docs:
        for d in [doc, *_mutations(doc, rng, 150)]:
            slow = grasp_file._validator().is_valid(d)
            assert grasp_file._fast_validator().is_valid(d) == slow, json.dumps(d)[:300]
            checked[slow] += 1
    assert checked[True] > 100 and checked[False] > 1000  # both kinds seen, many times


BAD_FINGER_VALUES = [("position", [1e4, 0.0]), ("normal", [1.0, 1.0]), ("curvature", 1e10),
                     ("finger_curvature", -1e10), ("stiffness", [0.0, 500.0]), ("stiffness", [500.0, 1e19]),
                     ("force", [-1.0, 0.0]), ("force", [1.0, 1e10]), ("position", [float("nan"), 0.0])]


@pytest.mark.parametrize("field, value", BAD_FINGER_VALUES)
def test_a_bad_number_of_any_finger_is_named_with_its_finger(field, value):
    """All fingers of a single grasp are checked at once first; a failure is still named finger by finger."""
    doc = paper.example_grasp(2, 30.0).to_dict()
    for i in (0, 1):
        for j in range(len(doc["objects"][i]["fingers"])):
            d = copy.deepcopy(doc)
            d["objects"][i]["fingers"][j][field] = value
            with pytest.raises(GraspError, match=re.escape(f"objects[{i}].fingers[{j}]")):
                grasp_file.grasp_from_dict(d)
            g = paper.example_grasp(2, 30.0)  # and a grasp made in Python, not read from a file
            fingers = list(g.objects[i].fingers)
            with pytest.raises(GraspError, match=re.escape(field)):
                fingers[j] = dataclasses.replace(fingers[j], **{field: value})
                objects = list(g.objects)
                objects[i] = GraspedObject(g.objects[i].contact, tuple(fingers))
                Grasp(tuple(objects), g.object_friction)


def test_the_fast_document_check_is_never_looser_than_the_full_one():
    rng = np.random.default_rng(2)
    docs = [paper.example_grasp(c, 30.0).to_dict() for c in (1, 2, 5)]
    odd = [float("inf"), float("nan"), 10 ** 400, {1: 2}, (1, 2), b"x", object(), np.float64(1.0)]
    passed = refused = 0
    for doc in docs:
        for d in _mutations(doc, rng, 100):
            objects = d.get("objects")
            if rng.integers(2) and isinstance(objects, list) and objects and isinstance(objects[0], dict):
                objects[0]["odd"] = odd[int(rng.integers(len(odd)))]
            try:
                grasp_file._check_document(d)
                full = True
            except GraspError:
                full = False
            fast = grasp_file._document_ok(d)
            assert full or not fast
            passed, refused = passed + fast, refused + (not full)
    assert passed > 50 and refused > 50  # both kinds of document seen
