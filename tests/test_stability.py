"""The verdict of the Appendix and the reasons it gives."""

import numpy as np
import pytest
from numpy.testing import assert_allclose

import graspstab as gs
from graspstab import paper
from graspstab.core.model import Grasp, GraspedObject
from graspstab.verification import brute_force as bf


def _with_force(g: Grasp, i: int, j: int, fx: float) -> Grasp:
    from dataclasses import replace

    objs = list(g.objects)
    fingers = list(objs[i].fingers)
    fingers[j] = replace(fingers[j], force=np.array([fx, fingers[j].force[1]]))
    objs[i] = GraspedObject(objs[i].contact, tuple(fingers))
    return Grasp(tuple(objs), g.object_friction)


def test_stable_grasp_says_so():
    a = gs.analyze(paper.example_grasp(3, 30.0))
    assert a.stable and gs.is_stable(paper.example_grasp(3, 30.0)) is True
    assert a.reason.startswith("stable: G = 0 and all 5 eigenvalues")


def test_not_in_equilibrium_names_the_coordinate_and_still_returns_the_hessian():
    g = _with_force(paper.example_grasp(3, 30.0), 0, 0, 4.0)
    a = gs.analyze(g)
    assert not a.stable and not a.in_equilibrium and a.positive_definite
    assert a.reason.startswith("not in equilibrium: G[alpha_")
    k = int(a.reason.split("G[alpha_")[1][0]) - 1
    assert abs(a.gradient[k]) > 1e-3  # the named coordinate really is off balance
    assert bf.relative_difference(gs.hessian(g), bf.brute_force(g).hessian) < 1e-7


def test_equilibrium_tolerance_is_relative_to_the_grasp():
    g = paper.example_grasp(1, 30.0)
    assert not gs.analyze(_with_force(g, 1, 0, 3.0 * (1 + 1e-7))).in_equilibrium
    assert gs.analyze(_with_force(g, 1, 0, 3.0 * (1 + 1e-13))).in_equilibrium
    # the same grasp a thousand times smaller, with forces a million times smaller
    small = paper.example_grasp(1, 30e3, r=2e-5, f_x=3e-6, k=0.5, kappa_f=2e5)
    assert gs.analyze(small).in_equilibrium
    assert not gs.analyze(_with_force(small, 1, 0, 3e-6 * (1 + 1e-7))).in_equilibrium


def test_sliding_finger_violating_condition_20_is_named():
    g = paper.example_grasp(2, 30.0, f_x=13.0)  # kappa~ = 40 1/m, k_y = 500 N/m: 500 - 40 * 13 < 0
    a = gs.analyze(g)
    assert a.in_equilibrium and not a.sliding_ok and not a.stable
    assert "sliding finger objects[0].fingers[1] ('12') violates condition (20)" in a.reason
    assert "-20 N/m" in a.reason


def test_non_positive_eigenvalue_gives_its_eigenvector():
    g = paper.example_grasp(1, 80.0)
    a = gs.analyze(g)
    assert a.in_equilibrium and a.sliding_ok and not a.positive_definite
    assert a.reason.startswith("Hessian not positive definite: eigenvalue 1 of 5 is -")
    v = a.eigenvectors[:, 0]
    assert_allclose(a.hessian @ v, a.eigenvalues[0] * v, rtol=1e-5, atol=1e-9)
    assert f"{v[0]:.4f}"[:5] in a.reason or f"{v[1]:.4f}"[:5] in a.reason


def test_batched_verdicts_match_single_ones():
    kappa = np.array([10.0, 49.0, 51.0, 90.0])
    g = paper.example_grasp(2, kappa)
    a = gs.analyze(g)
    assert a.stable.tolist() == [gs.is_stable(paper.example_grasp(2, k)) for k in kappa]
    assert a.reason.shape == (4,) and a.reason[0].startswith("stable") and "not positive" in a.reason[3]
    assert gs.is_stable(g).dtype == bool


def test_zero_margin_of_condition_20_gives_nan_not_a_number():
    g = paper.example_grasp(1, 30.0, f_x=12.5)  # k_y - kappa~ f_x = 0 exactly
    assert np.isnan(gs.hessian(g)).any() or np.isinf(gs.hessian(g)).any()
    a = gs.analyze(g)
    assert not a.stable and "condition (20)" in a.reason


def test_eigenvalues_are_ascending():
    lam = gs.eigenvalues(paper.example_grasp(6, np.linspace(1, 100, 20)))
    assert np.all(np.diff(lam, axis=-1) >= 0)


@pytest.mark.parametrize("case", [1, 6])
def test_sweep_of_is_stable_agrees_with_critical_curvature(case):
    kappa = np.linspace(1.0, 100.0, 200)
    k = paper.critical_curvature(case)
    expected = kappa < k if k is not None else np.ones_like(kappa, bool)
    assert np.array_equal(gs.is_stable(paper.example_grasp(case, kappa)), expected)


def test_a_rejected_batch_names_the_bad_elements_index():
    """Issue 19: the value and where it is in the batch (components last), for the records and the example."""
    from dataclasses import replace

    from graspstab.errors import GraspError

    g = paper.example_grasp(1, 30.0)
    f = g.objects[0].fingers[0]
    bad = replace(f, stiffness=np.array([[500.0, 500.0], [500.0, 500.0], [500.0, -4.0]]))
    with pytest.raises(GraspError, match=r"^objects\[0\]\.fingers\[0\]\.stiffness: must be > 0 \(got -4 at index "
                                         r"\[2, 1\]\)$"):
        Grasp((GraspedObject(g.objects[0].contact, (bad,) + g.objects[0].fingers[1:]), g.objects[1]), False)
    with pytest.raises(GraspError, match=r"^kappa_co: must be between 1e-06 and 1e\+09 1/m \(or 0\) "
                                         r"\(got -1 at index \[2\]\)"):
        paper.example_grasp(1, np.array([30.0, 40.0, -1.0]))
    with pytest.raises(GraspError, match=r"^kappa_co: must be finite \(got nan at index \[1, 0\]\)"):
        paper.example_grasp(1, np.array([[30.0], [np.nan]]))
    with pytest.raises(GraspError, match=r"^kappa_co: must be between .* \(got -1\)"):  # a single value: no index
        paper.example_grasp(1, -1.0)


def test_eigenvalues_without_vectors_equal_those_with_vectors_to_rounding():
    """Analysis.eigenvalues (no eigenvectors) against the eigenvalues that come with the eigenvectors."""
    from graspstab.verification.random_grasps import random_grasps

    grasps = random_grasps(40, seed=3) + [paper.example_grasp(c, k) for c in range(1, 7) for k in (1.0, 30.0, 80.0)]
    for g in grasps:
        a = gs.analyze(g)
        lam, vec = a.eigenvalues, a.eigenvectors
        rayleigh = np.einsum("ik,ij,jk->k", vec, gs.hessian(g), vec)
        scale = np.max(np.abs(lam))
        assert_allclose(lam, rayleigh, rtol=0, atol=1e-12 * scale)
        assert_allclose(lam, np.linalg.eigvalsh(gs.hessian(g)), rtol=0, atol=1e-12 * scale)


def test_graded_hessians_of_every_chunk_get_jacobi_eigenvalues_without_vectors_too():
    """kappa_co up to 1e9 (a graded H: LAPACK's absolute error would swamp its small eigenvalue), over
    more grasps than one chunk holds: the graded ones, gathered from every chunk and rotated in one
    batch, are put back in their places, with the eigenvalues that come with the eigenvectors."""
    from graspstab.core.assembly import CHUNK
    from graspstab.core.stability import _graded

    kappa = np.logspace(0.0, 9.0, 3 * CHUNK + 17)
    a = gs.analyze(paper.example_grasp(3, kappa))
    lam = a.eigenvalues
    graded = _graded(lam)
    assert graded.sum() > 100 and not graded[: CHUNK // 2].all()  # graded ones in several chunks, not all
    assert np.all(np.abs(lam - a._eig[0]) <= a.eigenvalue_error)
