"""One grasp goes through the engine on Python floats: the same numbers, to the bit, as in a batch.

For a single grasp the engine (graspstab.core.assembly) works on floats instead of 0-d arrays;
the verdict takes them as lists (assembly._assemble_one) to the kernel's scalar decision run as plain
Python (kernel._verdict5, _verdict4; within 2 tau of the boundary the eigenvalues decide), and
stability.decide of one H works on nested lists; a division by zero still gives
numpy's inf or NaN (assembly._div), np.maximum keeps its NaN and ties (assembly._maximum), and the
L D L^T of one grasp stops at its first bad pivot.  Each test puts the grasp into a batch of three
copies, which the engine computes on arrays, and compares the bytes.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from graspstab import paper
from graspstab.core import assembly, stability
from graspstab.core.model import Grasp, GraspedObject
from graspstab.verification.random_grasps import random_grasps

COPIES = 3


def _batched(g: Grasp) -> Grasp:
    """g as a batch of COPIES equal grasps (every array gains a leading axis)."""

    def stack(x):
        return np.stack([np.asarray(x, dtype=float)] * COPIES)

    def contact(c):
        return dataclasses.replace(c, position=stack(c.position), normal=stack(c.normal), curvature=stack(c.curvature))

    def finger(f):
        return dataclasses.replace(f, position=stack(f.position), normal=stack(f.normal),
                                   curvature=stack(f.curvature), finger_curvature=stack(f.finger_curvature),
                                   stiffness=stack(f.stiffness), force=stack(f.force))

    objects = tuple(GraspedObject(contact(o.contact), tuple(finger(f) for f in o.fingers)) for o in g.objects)
    return Grasp(objects, g.object_friction)


def _edge_of_condition_20(force_factor: float, rolling: bool) -> Grasp:
    """Case 2 with finger 12 at k_y - kappa~ f_x = 0 exactly (factor 1), or either side of it."""
    g = paper.example_grasp(2, 30.0)
    o = g.objects[0]
    fingers = list(o.fingers)
    k = fingers[1]
    ky = float(k.stiffness[1])
    fingers[1] = dataclasses.replace(k, curvature=2.0, finger_curvature=2.0, force=np.array([ky * force_factor, 0.0]))
    return Grasp((GraspedObject(o.contact, tuple(fingers)), g.objects[1]), rolling)


def _grasps():
    out = [(f"case {c}, kappa_co {k}", paper.example_grasp(c, k)) for c in range(1, 7)
           for k in (1.0, 30.0, 78.76, 500.0)]
    out += [(f"case {c}, {s} = {v}", paper.example_grasp(c, 30.0, f_x=2.0, **{s: v}))
            for c in (1, 2, 5) for s in ("kappa_c", "kappa_f") for v in (0.0, 1e-9)]
    out += [(f"edge of (20) x {f}, rolling {r}", _edge_of_condition_20(f, r)) for f in (0.5, 1.0, 1.5)
            for r in (False, True)]
    out += [(f"random {i}", g) for i, g in enumerate(random_grasps(60, seed=11))]
    return out


GRASPS = _grasps()


def _bytes(x) -> bytes:
    return np.ascontiguousarray(x).tobytes()


@pytest.mark.parametrize(("name", "g"), GRASPS, ids=[n for n, _ in GRASPS])
def test_one_grasp_assembles_the_batchs_numbers_bit_for_bit(name, g):
    with np.errstate(all="ignore"):
        one = assembly.assemble(g, gradient=True, bound=True, symmetric=False)
        many = assembly.assemble(_batched(g), gradient=True, bound=True, symmetric=False)
    for field in ("H", "H_bound", "G", "G_scale"):
        mine, theirs = getattr(one, field), getattr(many, field)
        for k in range(COPIES):
            assert _bytes(mine) == _bytes(theirs[..., k]), f"{name}: {field} differs from the batch's"
    assert len(one.sliding_margin) == len(many.sliding_margin)
    for mine, theirs in zip(one.sliding_margin, many.sliding_margin, strict=True):
        assert _bytes(mine) == _bytes(theirs[0]), f"{name}: condition (20) differs"


@pytest.mark.parametrize(("name", "g"), GRASPS, ids=[n for n, _ in GRASPS])
def test_one_grasp_gets_the_batchs_verdict_and_scales(name, g):
    with np.errstate(all="ignore"):
        a = assembly.assemble(g, gradient=True, bound=True, symmetric=False)
        d, tau = stability._scales_one(a.H.tolist(), a.H_bound.tolist())
        D, T = stability._scales(a.H[:, :, None], a.H_bound[:, None])
        verdicts = stability._verdicts(_batched(g))
    assert _bytes(np.array(d)) == _bytes(D[:, 0]) and _bytes(np.float64(tau)) == _bytes(T[0]), name
    one = stability._verdicts(g)
    for field in ("in_equilibrium", "sliding_ok", "decision"):
        assert (getattr(one, field) == getattr(verdicts, field)).all(), f"{name}: {field}"
    assert stability.decide(a.H, a.H_bound) == stability.decide(a.H[:, :, None], a.H_bound[:, None])[0], name


def test_the_decision_of_one_grasp_matches_the_batch_at_each_pivot_that_fails():
    """S - shift I with its first bad pivot at each position (and none): the early exit answers as the batch."""
    rng = np.random.default_rng(5)
    for n in (4, 5):
        for bad in range(n + 1):
            for _ in range(20):
                Q, _r = np.linalg.qr(rng.standard_normal((n, n)))
                lam = rng.uniform(0.5, 2.0, n)
                S = Q @ np.diag(lam) @ Q.T
                if bad < n:  # pivot k is det(S[:k+1, :k+1]) / det(S[:k, :k]): make pivot `bad` -0.1
                    pivot = np.linalg.det(S[:bad + 1, :bad + 1]) / (np.linalg.det(S[:bad, :bad]) if bad else 1.0)
                    S[bad, bad] -= pivot + 0.1
                L = [[float(S[i, j]) for j in range(i + 1)] for i in range(n)]
                Lb = [[np.array([S[i, j]] * 2) for j in range(i + 1)] for i in range(n)]
                one = stability._positive_by_ldl(L, 0.0)
                many = stability._positive_by_ldl(Lb, np.zeros(2))
                assert one == bool(many[0]) == (bad == n)


def test_the_float_helpers_give_numpys_numbers():
    nan, inf = float("nan"), float("inf")
    values = [0.0, -0.0, 1.0, -2.5, inf, -inf, nan, 1e-300, 3.0]
    with np.errstate(all="ignore"):
        for a in values:
            for b in values:
                assert _bytes(np.float64(assembly._maximum(a, b))) == _bytes(np.maximum(a, b)), (a, b)
                assert _bytes(np.float64(assembly._div(a, b))) == _bytes(np.divide(a, b)), (a, b)
        x = np.array([1.0, -0.0, nan])
        assert _bytes(assembly._maximum(x, 0.0)) == _bytes(np.maximum(x, 0.0))
    assert assembly._any(nan) and not assembly._any(0.0) and assembly._any(np.array([0.0, 2.0]))


@pytest.mark.parametrize(("name", "g"), GRASPS, ids=[n for n, _ in GRASPS])
def test_the_float_assembly_of_one_grasp_holds_the_batchs_numbers(name, g):
    """_assemble_one (the verdict's lists of floats) against the batch's arrays, bit for bit."""
    with np.errstate(all="ignore"):
        many = assembly.assemble(_batched(g), gradient=True, bound=True, symmetric=False)
    lower, H_bound, G, scale, margins = assembly._assemble_one(g)
    rows, cols = np.tril_indices(g.n_coordinates)
    assert _bytes(np.array(lower)) == _bytes(many.H[rows, cols, 0]), f"{name}: H"
    for mine, theirs, field in ((H_bound, many.H_bound, "H_bound"), (G, many.G, "G"), (scale, many.G_scale, "G_scale")):
        assert _bytes(np.array(mine, dtype=float)) == _bytes(theirs[:, 0]), f"{name}: {field}"
    assert _bytes(np.array(margins, dtype=float)) == _bytes(np.array([m[0] for m in many.sliding_margin])), name


def _at_the_boundary(case: int) -> Grasp:
    """The paper's case at its critical kappa_co to the last bit (bisection on the sign of lambda_min of S)."""
    def stable(k):
        return bool(stability.smallest_scaled_eigenvalue(paper.example_grasp(case, k))[0] > 0)

    lo, hi = 1.0, 500.0
    first = stable(lo)
    for _ in range(80):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if stable(mid) == first else (lo, mid)
    return paper.example_grasp(case, lo)


@pytest.mark.parametrize("case", [1, 2, 3, 4, 5])
def test_one_grasp_within_2_tau_of_the_boundary_is_decided_as_in_a_batch(case):
    """The scalar decision hands such a grasp to the eigenvalues (the kernel's _BAND), as decide does."""
    from graspstab.core import kernel

    g = _at_the_boundary(case)
    lower, H_bound, *_ = assembly._assemble_one(g)
    scalar = kernel._verdict5 if g.n_coordinates == 5 else kernel._verdict4
    assert scalar(stability.ROUNDING * stability._EPS, *lower, *H_bound) == kernel._BAND  # the band is reached
    one, many = stability._verdicts(g), stability._verdicts(_batched(g))
    for field in ("in_equilibrium", "sliding_ok", "decision"):
        assert (getattr(one, field) == getattr(many, field)).all(), f"case {case}: {field}"
    a = assembly.assemble(g, gradient=False, bound=True, symmetric=False)
    assert one.decision == stability.decide(a.H, a.H_bound)
