"""float64 against a 120-digit oracle: no verdict, eigenvalue or critical value that float64 cannot back.

The oracle (graspstab.verification.high_precision) is the brute-force Hessian of the exact spring
energy (objects moved by finite transforms in one world frame, sympy's derivatives), evaluated in
mpmath from the grasp's float64 records taken exactly: it shares no formula with the closed forms
of graspstab.core and none of their rounding.
"""

from __future__ import annotations

from dataclasses import replace

import mpmath
import numpy as np
import pytest

from graspstab import paper
from graspstab.core.model import Grasp, GraspedObject
from graspstab.core.stability import analyze, smallest_scaled_eigenvalue
from graspstab.errors import UndecidedError
from graspstab.verification.high_precision import hessian_mp, oracle
from graspstab.verification.random_grasps import random_grasps

#: The issue's grasp whose critical kappa_co float64 placed 1.9e-5 1/m off, and its root at 120 digits.
ISSUE_GRASP = dict(r=0.01385002465456269, phi=0.8721545229616408, kappa_f=205.12225483551347, k=78461.82772266543,
                   f_x=0.3518480223554058, kappa_c=-8.253677879683783e-06)
ISSUE_ROOT = 52547.057098500


def _positive_definite_mp(grasp, dps: int = 40) -> bool:
    """H positive definite, by the oracle's Cholesky factorisation at ``dps`` digits."""
    with mpmath.workdps(dps):
        H = hessian_mp(grasp, dps)
        try:
            mpmath.cholesky(H)
        except ValueError:  # mpmath: "matrix is not positive-definite"
            return False
        return True


@pytest.mark.parametrize("kappa_co", [1e-6, 1e-5])
@pytest.mark.parametrize("case", sorted(paper.CASES))
def test_the_verdict_at_the_lower_limit_of_kappa_co_is_decided_and_matches_the_oracle(case, kappa_co):
    g = paper.example_grasp(case, kappa_co)
    a, o = analyze(g), oracle(g)
    assert not a.undecided
    assert bool(a.positive_definite) == (o.smallest_scaled() > 0)
    z, tau = smallest_scaled_eigenvalue(g)
    assert abs(float(z) - o.smallest_scaled()) <= tau  # the rounding bound holds
    assert tau < 1e-12  # and is near float64's accuracy, far below lambda_min(S) ~ 1e-9


@pytest.mark.parametrize("kappa_co", [1e-6, 1e-3, 1e6])
def test_the_rounding_bound_covers_the_true_error_on_random_grasps_far_from_unit_curvature(kappa_co):
    """Random grasps with their objects' contact curvature set to kappa_co (signs kept): |z - z_true| <= tau."""
    for g in random_grasps(6, seed=19):
        objects = tuple(GraspedObject(replace(o.contact, curvature=np.sign(o.contact.curvature) * kappa_co),
                                      o.fingers) for o in g.objects)
        try:
            g = Grasp(objects, g.object_friction)
        except ValueError:  # two concave objects cannot touch at one point: not a grasp
            continue
        z, tau = smallest_scaled_eigenvalue(g)
        assert abs(float(z) - oracle(g).smallest_scaled()) <= tau


@pytest.mark.parametrize("case", [1, 2, 3])
def test_the_eigenvalues_analyze_prints_at_kappa_co_1e9_match_the_oracle_to_their_error(case):
    g = paper.example_grasp(case, 1e9)
    a, o = analyze(g), oracle(g)
    true = np.array([float(x) for x in o.eigenvalues])
    assert np.all(np.abs(a.eigenvalues - true) <= a.eigenvalue_error)
    assert (a.eigenvalues[0] > 0) == bool(a.positive_definite)  # the printed sign is the verdict's
    np.testing.assert_allclose(a.eigenvalues[0], true[0], rtol=1e-6)  # case 3: -6.0e-9, not 149.17


def test_the_critical_curvature_of_the_issues_grasp_is_undecided_where_float64_cannot_place_it():
    with pytest.raises(UndecidedError, match=r"case 2: float64 cannot decide the verdict for kappa_co in \[52547\.0"):
        paper.critical_curvature(2, 1e-6, 1e6, **ISSUE_GRASP)
    c = paper.example.critical_crossing(2, 1e-6, 1e6, **ISSUE_GRASP)
    lo, hi = next(r for r in c.undecided if r[1] == c.value)
    assert lo < ISSUE_ROOT < hi and hi - lo < 0.01
    # the stretch's ends are decided, and the oracle agrees with both
    assert _positive_definite_mp(paper.example_grasp(2, lo, **ISSUE_GRASP))
    assert not _positive_definite_mp(paper.example_grasp(2, hi, **ISSUE_GRASP))


def test_critical_curvature_is_within_1e_10_of_a_brute_force_bisection_at_high_precision():
    """Case 2 (53.498 1/m): bisection on the oracle's verdict at 40 digits, to 2e-11."""
    k = paper.critical_curvature(2)
    lo, hi = 53.3, 53.7
    while hi - lo > 2e-11:
        mid = 0.5 * (lo + hi)
        if _positive_definite_mp(paper.example_grasp(2, mid)):
            lo = mid
        else:
            hi = mid
    assert abs(k - 0.5 * (lo + hi)) <= 1e-10


@pytest.mark.parametrize("case, overrides", [(5, {}), (1, {"r": 0.025}), (2, {"phi": 1.2, "k": 800.0})])
def test_critical_curvature_brackets_the_oracles_change_of_sign_to_1e_10(case, overrides):
    k = paper.critical_curvature(case, 1.0, 200.0, **overrides)
    assert _positive_definite_mp(paper.example_grasp(case, k - 1e-10, **overrides))
    assert not _positive_definite_mp(paper.example_grasp(case, k + 1e-10, **overrides))


def test_an_undecided_range_is_never_reported_stable_with_stiff_springs():
    """k = 1e18 N/m: float64 cannot tell the verdict of case 1 over [1, 100]; at 120 digits it is unstable at 51."""
    c = paper.example.critical_crossing(1, k=1e18)
    assert c.value is None and c.undecided == ((1.0, 100.0),)
    with pytest.raises(UndecidedError, match=r"no kappa_co in \[1, 100\] is decided unstable"):
        paper.critical_curvature(1, k=1e18)
    assert oracle(paper.example_grasp(1, 51.0, k=1e18)).eigenvalues[0] < -3.0


@pytest.mark.parametrize("case, kappa_co", [(2, 78.76478841497037), (1, 50.0001), (4, 30.0), (6, 1e4), (3, 1e9)])
def test_eigenvalues_with_and_without_vectors_are_right_to_their_stated_error(case, kappa_co):
    """Near a critical value an eigenvalue is small but not graded (LAPACK's, not redone): its error is
    LAPACK's n eps norm(H), which eigenvalue_error must cover too; graded ones are Jacobi's."""
    g = paper.example_grasp(case, kappa_co)
    a, o = analyze(g), oracle(g)
    true = np.array([float(x) for x in o.eigenvalues])
    assert np.all(np.abs(a.eigenvalues - true) <= a.eigenvalue_error)  # without eigenvectors
    assert np.all(np.abs(a._eig[0] - true) <= a.eigenvalue_error)  # with them
