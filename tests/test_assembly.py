"""The engine the verdict runs (graspstab.core.assembly) against the paper's form (graspstab.core.hessians).

The paper-form functions (E_co, W_fs, W_fr, K_fs, s_fs, s_fr, H_fs, H_fr) are built from the frames of
graspstab.core.frames, as the paper prints them; the engine writes the same sums about the contact point,
without the frames.  They share no formula, so agreement on random grasps checks both.  The tolerances
sit near the accuracy reached: over 500 random grasps (seed 11) the largest difference was 4.5e-15 of
the largest entry of H and 5.3e-15 of the gradient's scale (the forces times the longest arm).
"""

from __future__ import annotations

import numpy as np
import pytest
from numpy.testing import assert_allclose, assert_array_equal

from graspstab import analyze, paper
from graspstab.core import assembly, crossings, hessians, stability
from graspstab.core.frames import grasp_frames
from graspstab.verification.random_grasps import random_grasps

#: The engine's H against the paper form's, in units of the largest entry of H (reached: 4.5e-15).
HESSIAN_TOL = 5e-14
#: The engine's G against sum_ij E_coi W_ij f_ij, in units of sum_ij |f_ij| times the longest arm (reached: 5.3e-15).
GRADIENT_TOL = 5e-14

GRASPS = random_grasps(200, seed=11) + [paper.example_grasp(c, k) for c in paper.CASES for k in (20.0, 53.5, 75.0)]


def paper_form(g):
    """H of eq (24) (or eq 29, with A of eq 30) and G of eq (37), summed finger by finger in the paper's form."""
    H, G = 0.0, 0.0
    for fr in grasp_frames(g).fingers:
        if fr.finger.friction:  # eq (22): a rolling fingertip
            H = H + hessians.H_fr(fr)
            W, f = hessians.W_fr(fr), fr.f
        else:  # eq (18): a sliding fingertip, which carries no tangential force (its f_y drops out)
            H = H + hessians.H_fs(fr)
            W, f = hessians.W_fs(fr), fr.f * np.array([1.0, 0.0])
        G = G + hessians.E_co(fr.obj) @ (W @ f)
    if g.object_friction:
        return hessians.A @ H @ hessians.A.T, hessians.A @ G
    return H, G


def gradient_scale(g) -> float:
    F = sum(float(np.hypot(*f.force)) for _, _, f in g.fingers)
    L = max(float(np.hypot(*(f.position - g.objects[i].contact.position))) + 2.0 / abs(g.objects[i].contact.curvature)
            for i, _, f in g.fingers)
    return F * max(1.0, L)


@pytest.mark.parametrize("k", range(len(GRASPS)))
def test_the_engines_hessian_is_the_sum_of_the_paper_form_hessians_eq_24_29(k):
    g = GRASPS[k]
    H, _ = paper_form(g)
    assert_allclose(assembly.hessian(g), H, rtol=0, atol=HESSIAN_TOL * np.max(np.abs(H)))


@pytest.mark.parametrize("k", range(len(GRASPS)))
def test_the_engines_gradient_is_the_sum_of_E_W_f_eq_37(k):
    g = GRASPS[k]
    _, G = paper_form(g)
    assert_allclose(assembly.gradient(g), G, rtol=0, atol=GRADIENT_TOL * gradient_scale(g))


def test_the_comparison_sees_one_finger_off_by_1e9():
    """The check can fail: one sliding finger's H^fs made 1e-9 too large is seen in every grasp tried."""
    tried = 0
    for g in GRASPS[:40]:
        sliding = [fr for fr in grasp_frames(g).fingers if not fr.finger.friction]
        if g.object_friction or not sliding:
            continue
        H, _ = paper_form(g)
        wrong = H + 1e-9 * hessians.H_fs(sliding[0])
        assert np.max(np.abs(assembly.hessian(g) - wrong)) > HESSIAN_TOL * np.max(np.abs(wrong))
        tried += 1
    assert tried >= 5


def test_a_batch_is_assembled_as_its_grasps_one_by_one():
    g = paper.example_grasp(2, np.linspace(5.0, 95.0, 7)[:, None], phi=np.linspace(0.3, 1.5, 3)[None, :])
    H, G = assembly.hessian(g), assembly.gradient(g)
    for idx in np.ndindex(g.batch_shape):
        assert_allclose(H[idx], assembly.hessian(g.item(idx)), rtol=1e-15, atol=0)
        assert_allclose(G[idx], assembly.gradient(g.item(idx)), rtol=1e-15, atol=1e-12)


def test_condition_20_of_the_engine_is_the_frames_margin_exactly():
    for g in GRASPS:
        for fr in grasp_frames(g).fingers:
            assert_array_equal(np.broadcast_to(assembly.condition_20(fr.finger), fr.kappa_c.shape),
                               hessians.sliding_margin(fr))


# f_x across kappa~ f_x = k_y (kappa~ = 1 with kappa_c = kappa_f = 2, k_y = 100 N/m): margins 1, 0 (exactly),
# -1 and 1.4e-14 N/m
EDGE = paper.example_grasp(1, 30.0, kappa_c=2.0, kappa_f=2.0, k=100.0,
                           f_x=np.array([99.0, 100.0, 101.0, np.nextafter(100.0, 0.0)]))


def test_sliding_ok_and_sliding_margin_of_an_analysis_are_one_computation():
    a = analyze(EDGE)
    margins = np.stack(list(a.sliding_margin.values()))
    assert_array_equal(a.sliding_ok, np.all(margins > 0, axis=0))
    assert_array_equal(a.sliding_ok, [True, False, False, True])
    assert_allclose(margins[0], [1.0, 0.0, -1.0, 100.0 - np.nextafter(100.0, 0.0)], rtol=0, atol=0)
    # the numbers the verdict was decided on (the assembly's), in grasp.fingers order
    engine = assembly.assemble(EDGE, gradient=False).sliding_margin
    assert_array_equal(margins, np.stack(engine))
    assert list(a.sliding_margin) == [(i, j) for i, j, f in EDGE.fingers if not f.friction]


def test_the_reason_names_condition_20_exactly_where_sliding_ok_fails():
    a = analyze(EDGE)
    for k, ok in enumerate(a.sliding_ok):
        assert ("violates condition (20)" in a.reason[k]) == (not ok), a.reason[k]
    assert "k_y - kappa~ f_x = 0 N/m" in a.reason[1]


def test_the_moved_names_are_importable_where_they_were():
    for name in ("hessian", "gradient", "assemble", "assembled", "chunked", "Assembly", "CHUNK"):
        assert getattr(hessians, name) is getattr(assembly, name)
    for name in stability.MOVED_TO_CROSSINGS:
        assert getattr(stability, name) is getattr(crossings, name)
    from graspstab.core.stability import first_crossings, first_zero  # noqa: F401 - the import is the test

    with pytest.raises(AttributeError):
        stability.no_such_name  # noqa: B018
