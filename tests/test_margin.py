"""What the eigenvalues mean: units, inertia, the unit-free margin, the kappa_co -> 0 limit."""

from dataclasses import replace

import numpy as np
import pytest
import scipy.linalg
from numpy.testing import assert_allclose

import graspstab as gs
from graspstab import paper
from graspstab.core.model import Contact, Grasp, GraspedObject
from graspstab.design import margin
from graspstab.verification.random_grasps import random_grasps

KAPPA = np.array([1.0, 20.0, 45.0, 55.0, 80.0, 99.0])


def _in_other_units(g: Grasp, s: float) -> Grasp:
    """The same grasp with every length in units of 1/s metres (s = 1000: millimetres)."""
    objs = []
    for o in g.objects:
        c = o.contact
        fingers = tuple(replace(f, position=f.position * s, curvature=f.curvature / s,
                                finger_curvature=f.finger_curvature / s, stiffness=f.stiffness / s)
                        for f in o.fingers)
        objs.append(GraspedObject(Contact(c.position * s, c.normal, c.curvature / s), fingers))
    return Grasp(tuple(objs), g.object_friction)


@pytest.mark.parametrize("case", sorted(paper.CASES))
def test_eigenvalues_change_with_the_unit_of_length_but_the_verdict_does_not(case):
    g = paper.example_grasp(case, KAPPA)
    lam_m = np.linalg.eigvalsh(gs.hessian(g))
    lam_mm = np.linalg.eigvalsh(margin.hessian_in_units(g, 1e-3))
    ratio = lam_mm / lam_m
    assert np.max(ratio) > 10 * np.min(ratio)  # not one common factor: the units are mixed
    assert np.array_equal(margin.inertia(gs.hessian(g)), margin.inertia(margin.hessian_in_units(g, 1e-3)))
    assert np.array_equal(np.sign(lam_m[..., 0]), np.sign(lam_mm[..., 0]))


def test_the_whole_grasp_in_millimetres_has_the_same_unit_free_eigenvalues():
    for g in [paper.example_grasp(2, 30.0), paper.example_grasp(5, 70.0)] + random_grasps(10, seed=6):
        a, b = margin.unit_free_eigenvalues(g), margin.unit_free_eigenvalues(_in_other_units(g, 1000.0))
        assert_allclose(a, b, rtol=1e-9, atol=1e-12 * np.max(np.abs(a)))
        # while the paper's eigenvalues do change
        assert not np.allclose(gs.eigenvalues(g), gs.eigenvalues(_in_other_units(g, 1000.0)), rtol=1e-3)


def test_unit_free_eigenvalues_solve_the_generalized_problem():
    for g in [paper.example_grasp(c, 30.0) for c in paper.CASES] + random_grasps(10, seed=8):
        H, M = gs.hessian(g), margin.motion_metric(g)
        expected = scipy.linalg.eigh(H, M, eigvals_only=True) / margin.stiffness_scale(g)
        assert_allclose(margin.unit_free_eigenvalues(g), expected, rtol=1e-9, atol=1e-12)


def test_unit_free_eigenvalues_have_the_signs_of_the_hessian():
    for g in random_grasps(60, seed=9):
        assert np.array_equal(margin.inertia(gs.hessian(g)),
                              margin.inertia(np.diag(margin.unit_free_eigenvalues(g)), tol=1e-9))


def test_the_unit_free_margin_changes_sign_at_the_critical_curvature():
    k = paper.critical_curvature(2)
    assert margin.unit_free_margin(paper.example_grasp(2, k - 1e-6)) > 0
    assert margin.unit_free_margin(paper.example_grasp(2, k + 1e-6)) < 0


@pytest.mark.parametrize("case", sorted(paper.CASES))
def test_as_kappa_co_tends_to_zero_the_parameterisation_degenerates_not_the_grasp(case):
    small = [1e-2, 1e-3, 1e-4]
    lam = [gs.eigenvalues(paper.example_grasp(case, k))[0] for k in small]
    assert lam[2] < 1e-3 and lam[0] / lam[2] > 50  # the paper's smallest eigenvalue goes to zero ...
    free = [margin.unit_free_margin(paper.example_grasp(case, k)) for k in small]
    assert min(free) > 1e-2 and np.ptp(free) < 1e-2 * max(free)  # ... the unit-free margin does not
    a = gs.analyze(paper.example_grasp(case, 1e-4))
    v = a.eigenvectors[:, 0]  # alpha_2 against alpha_4 (and alpha_5): one motion, named twice
    assert abs(v[1]) > 0.5 and abs(v[3]) > 0.5 and abs(v[0]) < 1e-3 and abs(v[2]) < 1e-3
    assert v @ margin.motion_metric(paper.example_grasp(case, 1e-4)) @ v < 1e-10  # it barely moves the objects


def test_in_units_rewrites_every_length():
    g = random_grasps(1, seed=12)[0]
    mine, theirs = _in_other_units(g, 1000.0), margin.in_units(g, 1e-3)
    if mine.to_dict() != theirs.to_dict():
        assert_allclose(gs.hessian(mine), gs.hessian(theirs), rtol=1e-12, atol=1e-8)
    assert_allclose(margin.unit_free_eigenvalues(theirs), margin.unit_free_eigenvalues(g), rtol=1e-9, atol=1e-8)
