"""graspstab.core.args.checked: the fast route (no Signature.bind) behaves exactly as bind's route.

Each call is made through the wrapper and through a reference that binds first (the route every
call took before the fast one): both must return the same, or raise the same error with the
same message.
"""

from __future__ import annotations

import inspect
import itertools

import numpy as np
import pytest

from graspstab import paper
from graspstab.core import args
from graspstab.core.model import Grasp
from graspstab.errors import GraspstabError


def sample(grasp: Grasp, scale: float = 1.0, *, count: int = 2, label: str | None = None):
    """A function with checked arguments of each kind (positional, keyword-only, defaults)."""
    return (grasp.n_coordinates, float(np.sum(scale)), count, label)


def reference(func, *a, **k):
    """The call as bind's route makes it: bind (its TypeError as UsageError), check, then call."""
    sig = inspect.signature(func)
    try:
        bound = sig.bind(*a, **k)
    except TypeError as exc:
        raise args.UsageError(f"{func.__name__}()", args.one_line(exc)) from None
    wrapped = args.checked(func)
    return wrapped(*bound.args, **bound.kwargs)


def outcome(fn, *a, **k):
    try:
        return ("ok", fn(*a, **k))
    except GraspstabError as exc:
        return (type(exc).__name__, str(exc))


GRASP = paper.example_grasp(2, 30.0)
VALUES = [GRASP, GRASP.to_dict(), 1.5, "text", None, [1.0, 2.0], True, 3]
CALLS = (
    [((v,), {}) for v in VALUES]
    + [((GRASP, v), {}) for v in VALUES]
    + [((GRASP,), {"scale": v}) for v in VALUES]
    + [((GRASP,), {"count": v}) for v in VALUES]
    + [((GRASP,), {"label": v}) for v in VALUES]
    + [((), {"grasp": v}) for v in VALUES]
    + [((), {}), ((GRASP, 1.0, 3), {}), ((GRASP,), {"grasp": GRASP}), ((GRASP,), {"nope": 1}),
       ((), {"scale": 2.0}), (("text",), {"nope": 1}), (("text",), {"grasp": GRASP}),
       ((GRASP, "text"), {"scale": 1.0})]
)


@pytest.mark.parametrize("index", range(len(CALLS)))
def test_the_fast_route_gives_what_binding_gives(index):
    a, k = CALLS[index]
    fast = outcome(args.checked(sample), *a, **k)
    assert fast == outcome(reference, sample, *a, **k)


def test_every_kind_of_outcome_is_exercised():
    kinds = {outcome(args.checked(sample), *a, **k)[0] for a, k in CALLS}
    assert kinds == {"ok", "UsageError", "GraspError"} or kinds == {"ok", "UsageError"}
    messages = [outcome(args.checked(sample), *a, **k)[1] for a, k in CALLS]
    assert any("got an unexpected keyword" in str(m) for m in messages)
    assert any("multiple values" in str(m) for m in messages)
    assert any("missing" in str(m) for m in messages)


def test_a_grasp_file_dict_is_read_on_either_route():
    for a, k in itertools.product([(GRASP.to_dict(),)], [{}, {"scale": 2.0}]):
        assert args.checked(sample)(*a, **k)[0] == 5
    assert args.checked(sample)(grasp=GRASP.to_dict(), count=4)[2] == 4
