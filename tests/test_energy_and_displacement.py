"""The finite displacements (6)-(13), (21), the energy (14)-(15), and a check of the checker.

The brute force of graspstab.verification.brute_force and the energy of graspstab.exact.energy
are two independent routes to U: one places the objects in a world frame and
differentiates symbolically; the other follows the paper's frame algebra
(eqs 6-13) and eliminates a sliding finger's beta by minimising numerically.
Finite differences of the second agree with the first.
"""

import numpy as np
import pytest
from numpy.testing import assert_allclose

import graspstab as gs
from graspstab import paper
from graspstab.core.frames import finger_frame, rot
from graspstab.exact import displacement as dp
from graspstab.exact import energy
from graspstab.verification import brute_force as bf
from graspstab.verification import checks
from graspstab.verification.random_grasps import random_grasps


@pytest.mark.parametrize("case", sorted(paper.CASES))
def test_energy_second_differences_match_brute_force_on_the_example(case):
    g = paper.example_grasp(case, 35.0)
    H_fd = checks.finite_difference_hessian(g)
    assert bf.relative_difference(H_fd, bf.brute_force(g).hessian) < 1e-5


def test_energy_second_differences_match_brute_force_on_random_grasps():
    for k, g in enumerate(random_grasps(25, seed=7)):
        H_fd = checks.finite_difference_hessian(g)
        err = bf.relative_difference(H_fd, bf.brute_force(g).hessian)
        assert err < 1e-5, f"random grasp {k}: {err:.3g}"


def test_energy_first_differences_match_gradient_on_random_grasps():
    for g in random_grasps(25, seed=8):
        n = g.n_coordinates
        h = checks.difference_steps(n)  # m, and rad for alpha_3
        E = np.eye(n) * h
        G_fd = (energy.potential_energy(g, E) - energy.potential_energy(g, -E)) / (2 * h)
        assert np.max(np.abs(G_fd - gs.gradient(g))) <= 1e-5 * np.max(np.abs(gs.gradient(g)))


def test_energy_is_the_quadratic_model_to_third_order():
    """U(t d) - U(0) - t G.d - t^2/2 d.H.d shrinks like t^3 (eq 37)."""
    g = random_grasps(1, seed=3)[0]
    d = np.random.default_rng(0).normal(size=g.n_coordinates) * 1e-3
    rest = checks.taylor_remainders(g, d, steps=(1.0, 0.5, 0.25))
    assert 5.0 < rest[0] / rest[1] < 11.0 and 5.0 < rest[1] / rest[2] < 11.0


def test_initial_energy_is_the_springs_precompression():
    g = paper.example_grasp(1, 30.0)
    U0 = energy.potential_energy(g, np.zeros(5))
    assert U0 == pytest.approx(4 * 3.0**2 / (2 * 500.0), rel=1e-14)


# -- eqs (6)-(13) ---------------------------------------------------------------------
@pytest.fixture(scope="module")
def frames():
    out = []
    for g in random_grasps(30, seed=11):
        out += [finger_frame(g, i, f) for i, _, f in g.fingers]
    return out


def test_eq_11_is_eq_10_multiplied_out(frames):
    rng = np.random.default_rng(1)
    for fr in frames:
        alpha = rng.normal(size=5) * [0.01, 0.01, 0.5, 0.01, 0.01]
        T = dp.finger_contact_transform(alpha, fr)
        dx, dzeta = dp.finger_contact_displacement(alpha, fr)
        assert_allclose(T[:2, 2], dx, rtol=0, atol=1e-14)
        assert_allclose(T[:2, :2], rot(dzeta), rtol=0, atol=1e-14)


def test_eq_6_keeps_the_two_circles_in_contact_for_finite_alpha():
    """The centres of the two circles stay 1/kappa_co1 + 1/kappa_co2 apart: still touching."""
    g = paper.example_grasp(1, 37.0)
    f1, f2 = finger_frame(g, 0, g.objects[0].fingers[0]), finger_frame(g, 1, g.objects[1].fingers[0])
    rng = np.random.default_rng(2)
    alpha = rng.normal(size=(100, 5)) * [0.01, 0.01, 1.0, 0.02, 0.02]
    # centres in Sigma_c: object 1's at -1/kappa u1, object 2's at +1/kappa u1, both Sigma_coi parallel
    c1 = -f1.obj.co_c_co + dp.object_contact_displacement(alpha, f1.obj)[0]
    c2 = -f2.obj.co_c_co + dp.object_contact_displacement(alpha, f2.obj)[0]
    assert_allclose(np.linalg.norm(c2 - c1, axis=-1), 2 / 37.0, rtol=0, atol=1e-15)


def test_rolling_beta_rolls_without_slipping(frames):
    """Eq (21): the arc rolled on the object equals the arc rolled on the fingertip."""
    rng = np.random.default_rng(3)
    for fr in frames:
        alpha = rng.normal(size=5) * 0.3
        _, zeta = dp.object_contact_displacement(alpha, fr.obj)
        beta = dp.rolling_beta(alpha, fr)
        arc_object = (beta - zeta) / fr.kappa_c  # contact point moved on the object, relative to it
        arc_finger = -beta / fr.kappa_f  # ... and on the fingertip, which does not turn
        assert arc_object == pytest.approx(arc_finger, rel=1e-12, abs=1e-15)


def test_finger_stays_on_its_circle_for_finite_motion(frames):
    """Eq (13): the fingertip's centre stays 1/kappa~ from the moved centre of the object's circle."""
    rng = np.random.default_rng(4)
    for fr in frames:
        alpha, beta = rng.normal(size=5) * 0.02, rng.normal() * 0.5
        centre, _ = dp.finger_contact_displacement(alpha, fr)
        tip = fr.c_p_f + dp.finger_displacement(alpha, beta, fr)
        assert np.linalg.norm(tip - centre) == pytest.approx(abs(1 / fr.kappa_t), rel=1e-12)


def test_alpha_from_epsilon_imposes_eq_27():
    assert dp.alpha_from_epsilon(np.array([1.0, 2, 3, 4]), True).tolist() == [1, 2, 3, 4, -4]
    with pytest.raises(ValueError, match="4 components"):
        dp.alpha_from_epsilon(np.zeros(5), True)
    with pytest.raises(ValueError, match="5 components"):
        dp.alpha_from_epsilon(np.zeros(4), False)


def test_sliding_beta_is_the_energy_minimum():
    g = paper.example_grasp(1, 30.0)
    fr = finger_frame(g, 0, g.objects[0].fingers[0])
    alpha = np.array([0.001, -0.002, 0.05, 0.001, 0.0])
    b = energy.sliding_beta(alpha, fr)
    around = energy.finger_energy(alpha, b + np.array([-1e-4, 0.0, 1e-4]), fr)
    assert around[1] < around[0] and around[1] < around[2]


def test_beta_derivatives_match_finite_differences_of_the_finger_energy(frames):
    """The solver's complex form of dU/dbeta, d2U/dbeta2 against differences of eq (15) in vectors (finger_energy)."""
    rng = np.random.default_rng(21)
    h = 1e-4
    for fr in frames:
        alpha, beta = rng.normal(size=5) * np.array([1e-3, 1e-3, 0.05, 1e-3, 1e-3]), rng.normal() * 0.3
        U = [float(energy.finger_energy(alpha, beta + s * h, fr)) for s in (-2, -1, 0, 1, 2)]
        d1 = (U[0] - 8 * U[1] + 8 * U[3] - U[4]) / (12 * h)
        d2 = (-U[0] + 16 * U[1] - 30 * U[2] + 16 * U[3] - U[4]) / (12 * h * h)
        dU, d2U = energy.beta_derivatives(alpha, beta, fr)
        scale = abs(d2U) + abs(float(energy.spring_precompression(fr)[0] * fr.f[0])) + 1e-3
        np.testing.assert_allclose(dU, d1, rtol=0, atol=1e-7 * scale)
        np.testing.assert_allclose(d2U, d2, rtol=0, atol=1e-5 * scale)


def test_fast_sliding_beta_equals_the_one_implementation_on_numbers_and_on_arrays():
    """The motion's fast form of eq (17.a) (complex numbers; Python numbers or arrays) is sliding_beta.

    On the example's fingers, where condition (20) holds (at its edge d2U/dbeta2 -> 0 and Newton's
    method slows to a linear rate, so two stopping rules stop at different points).
    """
    rng = np.random.default_rng(22)
    frames = [finger_frame(g, i, f) for g in (paper.example_grasp(c, 30.0) for c in sorted(paper.CASES))
              for i, _, f in g.fingers]
    for fr in frames:
        alphas = rng.normal(size=(6, 5)) * np.array([1e-3, 1e-3, 0.05, 1e-3, 1e-3])
        reference = energy.sliding_beta(alphas, fr)
        pf, kp, km, base = energy._spring_base(alphas, fr)
        on_array = energy._sliding_beta_fast(pf, kp, km, base, np.zeros(6), tol=1e-15)
        on_numbers = [energy._sliding_beta_fast(float(pf), float(kp), float(km), complex(b), 0.0) for b in base]
        np.testing.assert_allclose(on_array, reference, rtol=0, atol=1e-14)
        np.testing.assert_allclose(on_numbers, reference, rtol=0, atol=1e-14)
        ew = np.conjugate(np.exp(1j * reference)) * (base + kp * pf * np.expm1(1j * reference)
                                                     + km * np.conjugate(pf * np.expm1(1j * reference)))
        np.testing.assert_allclose(energy._beta_curvature(pf, kp, km, ew, reference),
                                   energy.beta_derivatives(alphas, reference, fr)[1], rtol=1e-12)
