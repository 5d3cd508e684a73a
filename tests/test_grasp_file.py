"""The grasp file: its schema, the round trip, and every kind of bad input (API and command line)."""

import copy
import json
import subprocess
import sys

import jsonschema
import numpy as np
import pytest

import graspstab as gs
from graspstab import cli, paper
from graspstab.core import grasp_file
from graspstab.errors import GraspError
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
]


def _write(tmp_path, content):
    p = tmp_path / "grasp.json"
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
