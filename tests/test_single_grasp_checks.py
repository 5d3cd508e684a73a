"""The fast acceptance of a single grasp (model._single_ok) is never looser than the full checks.

graspstab.core.model._validate passes a single grasp that ``_single_ok`` accepts without running its
numpy checks (``_validate_fully``, the reference that names every problem).  Here each number of
each record of a set of grasps is moved to values on, inside and outside every limit, and NaN and
infinity; whatever the fast check accepts, the full checks must accept too.  Both kinds of outcome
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
