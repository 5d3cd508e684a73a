"""The model's fast checks answer as its full checks: a single grasp on floats, a small batch in one stack.

The last test: a small batch's fingers are checked together (model._stacked_fingers, every rule once
over all of them); a number past a limit at one grasp of one finger gets the error the
finger-by-finger checks give.  The others:

graspstab.core.model._validate passes a single grasp that ``_single_ok`` accepts without running its
numpy checks (``_validate_fully``, the reference that names every problem).  Here each number of
each record of a set of grasps is moved to each range limit and one ulp either side, and to NaN
and infinity; a normal's length and a frictionless finger's tangential force are moved either side
of their tolerances (and of the half the fast check holds them to), a name to its longest and
past it; whatever the fast check accepts, the full checks must accept too.  Both kinds of outcome
must be seen (the probe reaches the limits) and the fast check must accept the valid grasps (else it
would never be the path taken).
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from graspstab import paper
from graspstab.core import model
from graspstab.core.model import Grasp, GraspedObject, Inertia
from graspstab.errors import GraspError
from graspstab.verification.random_grasps import random_grasps

#: Values a number is moved to: each limit of the model, just inside and just outside it, and more.
_LIMITS = (model.MAX_LENGTH, model.MAX_CURVATURE, model.MIN_CONTACT_CURVATURE, model.MIN_CURVATURE_SUM,
           *model.STIFFNESS_RANGE, model.MAX_FORCE)
_PROBES = sorted({s * v for x in _LIMITS for v in (x, math.nextafter(x, 0.0), math.nextafter(x, math.inf))
                  for s in (1.0, -1.0)} | {0.0, -0.0, 1e-300, math.nan, math.inf, -math.inf, 0.5, 2.0})


#: Multiples of a tolerance (either side of it and of its half, and its sign flipped) the variants reach.
_TOLERANCE_STEPS = (0.0, 0.4, 0.499, 0.5, 0.501, 0.6, 0.999, 1.0, 1.001, 1.5, -0.5, -1.0, -1.001)


def _bases():
    out = [paper.example_grasp(c, k) for c in range(1, 7) for k in (1.0, 30.0, 80.0)]
    return out + list(random_grasps(12, seed=4))


def _full(g: Grasp) -> bool:
    try:
        model._validate_fully(g)
    except GraspError:
        return False
    return True


def _with(g: Grasp, i: int, j, record) -> Grasp:
    """g with object i's contact (j None) or finger j replaced by record, not validated."""
    o = g.objects[i]
    if j is None:
        obj = GraspedObject(record, o.fingers, o.inertia)
    else:
        fingers = list(o.fingers)
        fingers[j] = record
        obj = GraspedObject(o.contact, tuple(fingers), o.inertia)
    objects = list(g.objects)
    objects[i] = obj
    return Grasp._unchecked(tuple(objects), g.object_friction, ())


def _variants(g: Grasp):
    """g with one number moved to each probe value (vectors: each component)."""
    for i, o in enumerate(g.objects):
        for j, rec in [(None, o.contact)] + list(enumerate(o.fingers)):
            for field in [f.name for f in dataclasses.fields(rec) if f.name not in ("friction", "name")]:
                value = getattr(rec, field)
                for k in range(value.size):
                    for probe in _PROBES:
                        new = np.array(value, dtype=float)
                        new.flat[k] = probe
                        yield _with(g, i, j, dataclasses.replace(rec, **{field: new}))
            if j is not None and rec.friction:
                yield _with(g, i, j, dataclasses.replace(rec, friction=False))  # a tangential force, frictionless
            # the two tolerances the fast check holds at half their size: a normal's length, and a
            # frictionless finger's tangential force over its force's norm
            for k in _TOLERANCE_STEPS:
                yield _with(g, i, j, dataclasses.replace(rec, normal=np.asarray(rec.normal) * (
                    1.0 + k * model.UNIT_NORMAL_TOL)))
                if j is not None:
                    fx = float(np.asarray(rec.force)[0])
                    yield _with(g, i, j, dataclasses.replace(rec, friction=False, force=np.array(
                        [fx, k * model.TANGENTIAL_FORCE_TOL * fx])))
            if j is not None:  # a name at its limit and past it
                for size in (model.MAX_NAME, model.MAX_NAME + 1):
                    yield _with(g, i, j, dataclasses.replace(rec, name="x" * size))


@pytest.mark.parametrize("index", range(len(_bases())))
def test_the_fast_check_accepts_only_what_the_full_checks_accept(index):
    g = _bases()[index]
    assert model._single_ok(g) and _full(g), "a valid grasp must take the fast path"
    accepted = refused = 0
    for v in _variants(g):
        fast = model._single_ok(v)
        full = _full(v)
        assert full or not fast, "the fast check accepted a grasp the full checks refuse"
        accepted += fast
        refused += not full
    assert accepted > 20 and refused > 20  # both outcomes reached


def test_the_fast_check_leaves_the_rest_to_the_full_checks():
    """A batch, an inertia, a normal off by 0.6 of its tolerance: the fast check says False; the full ones decide."""
    g = paper.example_grasp(2, 30.0)
    batch = paper.example_grasp(2, np.array([20.0, 30.0]))
    assert not model._single_ok(batch) and model._validate(batch) == (2,)
    o = g.objects[0]
    heavy = Grasp._unchecked((GraspedObject(o.contact, o.fingers, Inertia(1.0, 1.0, [0.0, 0.0])), g.objects[1]),
                             g.object_friction, ())
    assert not model._single_ok(heavy) and model._validate(heavy) == ()
    off = 1.0 + 0.6 * model.UNIT_NORMAL_TOL
    tilted = _with(g, 0, None, dataclasses.replace(o.contact, normal=np.array(o.contact.normal) * off))
    assert not model._single_ok(tilted) and model._validate(tilted) == ()  # within the tolerance: valid
    assert not model._single_ok(Grasp._unchecked((g.objects[0],), g.object_friction, ()))
    f = o.fingers[0]
    for count in (model.MAX_FINGERS, model.MAX_FINGERS + 1):  # the most fingers an object may have, and one more
        crowded = Grasp._unchecked((GraspedObject(o.contact, (f,) * count), g.objects[1]), g.object_friction, ())
        assert model._single_ok(crowded) == _full(crowded) == (count == model.MAX_FINGERS)


def test_a_number_that_broadcasts_to_nothing_is_still_checked():
    """A finger whose curvature is an empty array and whose finger curvature is NaN or out of range: the stacked
    check must not let the bad number vanish in the broadcast (the finger-by-finger checks refuse it)."""
    g = paper.example_grasp(2, 30.0, phi=np.linspace(0.3, 1.5, 3))
    f = g.objects[0].fingers[0]
    for bad in (math.nan, 5e9):
        odd = _with(g, 0, 0, dataclasses.replace(f, curvature=np.zeros(0), finger_curvature=bad))
        with pytest.raises(GraspError, match="finger_curvature"):
            model._validate_fully(odd)


def _messages(g: Grasp):
    """What _validate_fully says of g: its batch shape, or the GraspError's words."""
    try:
        return model._validate_fully(g)
    except GraspError as exc:
        return str(exc)


def test_a_small_batch_is_checked_in_one_stack_with_the_finger_by_finger_answer(monkeypatch):
    """Each number of each finger of a batch moved past a limit at one grasp: the stacked check (the batch's
    fingers in one pass) refuses it, and the error names what the finger-by-finger checks name."""
    base = paper.example_grasp(2, 30.0, phi=np.linspace(0.3, 1.5, 7), f_x=np.linspace(1.0, 4.0, 7)[:, None])
    assert model._stacked_fingers(base.objects) is not None  # the stack is the path taken
    cases = [base]
    for i, o in enumerate(base.objects):
        for j, f in enumerate(o.fingers):
            for field in ("position", "normal", "curvature", "finger_curvature", "stiffness", "force"):
                value = np.array(getattr(f, field), dtype=float)
                for probe in (math.nan, -1.0, 2e9, 0.0):
                    new = value.copy()
                    new.flat[new.size // 2] = probe
                    cases.append(_with(base, i, j, dataclasses.replace(f, **{field: new})))
            if f.friction:  # a tangential force on a finger made frictionless, in one grasp of the batch
                force = np.array(np.broadcast_to(f.force, base.batch_shape + (2,)))
                force[3, 2, 1] = 0.5
                cases.append(_with(base, i, j, dataclasses.replace(f, force=force, friction=False)))
    stacked = [_messages(g) for g in cases]
    monkeypatch.setattr(model, "_stacked_fingers", lambda objects: None)
    by_finger = [_messages(g) for g in cases]
    assert stacked == by_finger
    assert stacked[0] == base.batch_shape and sum(isinstance(m, str) for m in stacked) > 50
