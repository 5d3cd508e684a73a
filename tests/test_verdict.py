"""The verdict in floating point: scale-aware, the same by both routes, honest where float64 cannot tell.

graspstab.core.stability decides positive definiteness on the scaled Hessian S = D^-1/2 H D^-1/2
with a rounding tolerance (the module docstring), by two routes that must agree: the eigenvalues
of S, and the sign-only L D L^T route that is_stable and analyze use.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest
from numpy.testing import assert_allclose

import graspstab as gs
from graspstab import paper
from graspstab.core import hessians, stability
from graspstab.core.model import Grasp, GraspedObject
from graspstab.design.margin import in_units
from graspstab.verification.random_grasps import random_grasps


def _both_routes(grasp: Grasp):
    """The verdict on H of every grasp of a batch by the sign-only route and by the eigenvalues."""
    sign, eig = [], []
    for _, a in hessians.assembled(grasp, gradient=False, bound=True):
        sign.append(stability.decide(a.H, a.H_bound).ravel())
        eig.append(stability.decide_by_eigenvalues(a.H, a.H_bound).ravel())
    return np.concatenate(sign), np.concatenate(eig)


def _counts(decision) -> dict:
    return {name: int(np.count_nonzero(decision == v)) for name, v in
            (("positive", stability.POSITIVE), ("not", stability.NOT_POSITIVE), ("undecided", stability.UNDECIDED))}


@pytest.mark.parametrize("case", sorted(paper.CASES))
def test_sign_only_and_eigenvalue_routes_agree_on_the_papers_grid(case):
    g = paper.example_grasp(case, np.linspace(1.0, 120.0, 600)[:, None], phi=np.linspace(0.3, 1.5, 60)[None, :])
    sign, eig = _both_routes(g)
    counts = _counts(eig)
    assert np.array_equal(sign, eig), f"{np.count_nonzero(sign != eig)} of {sign.size} differ; {counts}"
    assert counts["positive"] > 1000 and (case in (3, 6) or counts["not"] > 1000), counts


def test_sign_only_and_eigenvalue_routes_agree_on_random_grasps():
    grasps = random_grasps(400, seed=314)
    pairs = [_both_routes(g) for g in grasps]
    sign = np.concatenate([p[0] for p in pairs])
    eig = np.concatenate([p[1] for p in pairs])
    counts = _counts(eig)
    assert np.array_equal(sign, eig), f"{np.count_nonzero(sign != eig)} of {sign.size} differ; {counts}"
    assert counts["positive"] > 100 and counts["not"] > 50, counts


@pytest.mark.parametrize("case", [1, 2, 4, 5])
def test_sign_only_and_eigenvalue_routes_agree_next_to_the_boundary(case):
    """Within 1e-3 to 1e-14 of each critical kappa_co (both sides), where the smallest eigenvalue is tiny."""
    k = paper.critical_curvature(case)
    offsets = np.geomspace(1e-14, 1e-3, 400)
    g = paper.example_grasp(case, np.concatenate([k - offsets, k + offsets, [k]]))
    sign, eig = _both_routes(g)
    counts = _counts(eig)
    assert np.array_equal(sign, eig), f"{np.count_nonzero(sign != eig)} of {sign.size} differ; {counts}"
    assert counts["positive"] > 100 and counts["not"] > 100, counts


def test_the_verdict_agrees_with_the_eigenvalues_wherever_they_are_far_from_zero():
    g = paper.example_grasp(2, np.linspace(1.0, 100.0, 300)[:, None], phi=np.linspace(0.3, 1.5, 20)[None, :])
    lam = gs.eigenvalues(g)
    clear = np.abs(lam[..., 0]) > 1e-6 * np.max(np.abs(lam), -1)
    assert np.array_equal(gs.is_stable(g)[clear], lam[..., 0][clear] > 0)
    assert np.count_nonzero(clear & (lam[..., 0] > 0)) > 1000 and np.count_nonzero(clear & (lam[..., 0] < 0)) > 1000


# -- families with known answers (issue 10) ------------------------------------------------------
def _stiff_finger(case: int, kx: float) -> Grasp:
    """The example at kappa_co = 30 with finger 11 rolling and its normal stiffness raised to kx."""
    g = paper.example_grasp(case, 30.0)
    o = list(g.objects)
    f11 = replace(o[0].fingers[0], friction=True, stiffness=np.array([kx, 500.0]))
    o[0] = GraspedObject(o[0].contact, (f11,) + o[0].fingers[1:])
    return Grasp(tuple(o), g.object_friction)


@pytest.mark.parametrize("case", [1, 2, 4])
def test_raising_a_stiffness_never_makes_a_stable_grasp_unstable(case):
    """With the forces fixed, a stiffer spring can only raise the energy's quadratic form (also after a
    sliding fingertip's beta is eliminated, a minimum over beta): from a stable grasp the verdict stays
    stable, or says that float64 cannot tell; and it must tell up to 1e13 N/m, where rounding
    (1e-16 of the largest eigenvalue, about 1e13) is far below the smallest (about 1)."""
    assert gs.is_stable(_stiff_finger(case, 500.0))
    for kx in np.geomspace(500.0, 1e17, 30):
        a = gs.analyze(_stiff_finger(case, kx))
        assert a.stable or a.undecided, f"k_x = {kx:.3g}: {a.reason}"
        if kx <= 1e13:
            assert a.stable, f"k_x = {kx:.3g}: {a.reason}"
            assert a.eigenvalues[0] > 0 and "stable: G = 0 and all" in a.reason


def test_the_issues_example_says_stable_and_agrees_with_its_own_numbers():
    a = gs.analyze(_stiff_finger(2, 1e13))
    assert a.stable and a.reason.startswith("stable: G = 0 and all 5 eigenvalues of the Hessian are positive")
    smallest = float(a.reason.split("smallest ")[1].rstrip(")"))
    assert smallest == pytest.approx(a.eigenvalues[0], rel=1e-5) and smallest > 1.0


@pytest.mark.parametrize("unit", [1e-3, 1e3, 1e-2])
def test_the_verdict_does_not_depend_on_the_unit_of_length(unit):
    kappa = np.linspace(1.0, 100.0, 200)
    for case in paper.CASES:
        g = paper.example_grasp(case, kappa)
        assert np.array_equal(gs.is_stable(g), gs.is_stable(in_units(g, unit))), (case, unit)


def test_critical_curvature_with_very_stiff_springs_stays_at_one_over_r():
    """As k grows, case 1's critical kappa_co stays 1/r = 50 (the spin about the centre costs nothing there).
    Where float64 cannot tell the sign near it (springs of 1e9 N/m and more: S's eigenvalue there is
    rounding), the crossing is the stretch it cannot decide, which holds 50, ending at the value given
    (the first decided-unstable kappa_co); never a value off the zero without a word."""
    for k, width in ((500.0, 0.0), (1e9, 1e-4), (1e13, 0.5), (1e15, 20.0)):
        c = stability.crossing(lambda x, k=k: paper.example_grasp(1, x, k=k), 1.0, 100.0)
        stretch = [(a, b) for a, b in c.undecided if b == c.value]
        if not stretch:
            assert c.value == pytest.approx(50.0, abs=1e-9), k
            assert k > 1e9 or c.undecided == ()
        else:
            (a, b), = stretch
            assert a <= 50.0 <= b and b - a <= width, (k, a, b)


def test_an_undecided_grasp_is_not_stable_and_says_why():
    a = gs.analyze(_stiff_finger(2, 1e17))
    assert a.undecided and not a.stable and not gs.is_stable(_stiff_finger(2, 1e17))
    assert a.reason.startswith("undecided: ") and "rounding" in a.reason and "\n" not in a.reason


def test_an_element_that_cannot_be_analysed_leaves_the_rest_of_the_batch_alone():
    """The edge of condition (20) (f_x = 12.5 N) makes H undefined there: NaN eigenvalues, not stable, a
    reason; the other elements are analysed as on their own."""
    f_x = np.array([2.0, 12.5, 3.0])
    g = paper.example_grasp(1, 30.0, f_x=f_x)
    lam = gs.eigenvalues(g)
    assert np.all(np.isnan(lam[1])) and np.all(np.isfinite(lam[[0, 2]]))
    for k in (0, 2):
        assert_allclose(lam[k], gs.eigenvalues(paper.example_grasp(1, 30.0, f_x=f_x[k])), rtol=1e-12, atol=1e-8)
    a = gs.analyze(g)
    assert a.stable.tolist() == [True, False, True]
    assert "condition (20)" in a.reason[1]
    assert np.all(np.isnan(a.eigenvalues[1])) and np.all(np.isfinite(a.eigenvalues[[0, 2]]))


def test_frames_are_computed_once_per_grasp():
    """One analysis of a four-finger grasp computes each object's and finger's frames once."""
    from graspstab.core import frames

    calls = {"object": 0, "finger": 0}
    obj, fin = frames._object_frame, frames._finger_frame

    def count_object(*a, **k):
        calls["object"] += 1
        return obj(*a, **k)

    def count_finger(*a, **k):
        calls["finger"] += 1
        return fin(*a, **k)

    frames._object_frame, frames._finger_frame = count_object, count_finger
    try:
        g = paper.example_grasp(2, 30.0)
        a = gs.analyze(g)
        _ = a.reason, a.sliding_margin, a.eigenvalues
        for i, _, f in g.fingers:
            frames.finger_frame(g, i, f)
    finally:
        frames._object_frame, frames._finger_frame = obj, fin
    assert calls == {"object": 2, "finger": 4}
