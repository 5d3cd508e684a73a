"""graspstab.dynamics: the equations of motion, checked against independent routes and against physics.

The potential against graspstab.exact (a second implementation of eqs 6-15), its gradient against
finite differences of that, the mass matrix against finite differences of the objects' poses from
graspstab.exact.displacement.object_transform (eq 8), the contact forces against Newton's third law
and the balance of moments, a frequency derived by hand, energy conservation, the linear
frequencies and growth rates in the nonlinear motion, and the command line.
"""

from __future__ import annotations

import json

import numpy as np
import pytest
import scipy.linalg
from helpers import run
from numpy.testing import assert_allclose

import graspstab as gs
from graspstab import dynamics, paper
from graspstab.core.frames import grasp_frames
from graspstab.core.text import number
from graspstab.design import boxes
from graspstab.design.margin import in_units
from graspstab.dynamics.mechanics import System
from graspstab.errors import GraspstabError
from graspstab.exact import energy
from graspstab.exact.displacement import alpha_from_epsilon, object_transform
from graspstab.exact.energy import potential_energy
from graspstab.verification.random_grasps import random_grasps

SCALE = np.array([1e-3, 1e-3, 0.05, 1e-3, 1e-3])  # m, m, rad, m, m: a finite, visible motion


def example(case, kappa_co=30.0, **kw):
    return paper.example_grasp(case, kappa_co, inertia=True, **kw)


@pytest.fixture(scope="module")
def random_equilibria():
    """Random grasps (graspstab.verification) with inertia and balanced forces: equilibria, far from symmetric."""
    found = []
    for g in random_grasps(80, seed=5):
        b = dynamics.balanced(dynamics.with_inertia(g, mass=(0.03, 0.07)))
        if b is not None:
            found.append(b)
    assert len(found) >= 6
    return found[:6]


def grasps_to_check(random_equilibria):
    return [example(c) for c in range(1, 7)] + random_equilibria[:3]


# -- the potential, its gradient, the mass matrix -----------------------------------------------------
def test_fast_potential_equals_the_one_implementation_of_U_at_random_states(random_equilibria):
    """System.potential_fast (the integrator's form) is graspstab.exact.energy.potential_energy - U(0)."""
    rng = np.random.default_rng(0)
    for g in grasps_to_check(random_equilibria):
        n = g.n_coordinates
        system = System(g)
        for _ in range(3):
            eps = rng.normal(size=n) * SCALE[:n]
            exact = float(potential_energy(g, eps) - potential_energy(g, np.zeros(n)))
            np.testing.assert_allclose(system.potential_fast(eps.tolist()), exact, rtol=1e-12, atol=1e-17)
    assert System.potential is System.potential_fast  # the old name, the same method


def test_fast_potential_of_a_batch_equals_the_one_implementation_of_U_of_each_grasp():
    g = paper.example_grasp(2, np.array([20.0, 45.0, 70.0]), inertia=True)
    rng = np.random.default_rng(11)
    eps = rng.normal(size=(4, 3, 5)) * SCALE  # 4 configurations of each of the 3 grasps
    fast = System(g).potential_fast([eps[..., k] for k in range(5)])
    exact = potential_energy(g, eps) - potential_energy(g, np.zeros(5))
    assert fast.shape == (4, 3)
    np.testing.assert_allclose(fast, exact, rtol=1e-12, atol=1e-17)


def test_rest_potential_is_the_one_implementation_of_U_at_rest(random_equilibria):
    for g in grasps_to_check(random_equilibria):
        np.testing.assert_allclose(System(g).rest_potential(), float(potential_energy(g, np.zeros(g.n_coordinates))),
                                   rtol=1e-14)


def test_motion_and_exact_energy_find_the_same_sliding_beta_at_random_states(random_equilibria):
    """One solver of eq (17.a): the motion's beta of each sliding fingertip is graspstab.exact.energy.sliding_beta."""
    rng = np.random.default_rng(12)
    checked = 0
    for g in grasps_to_check(random_equilibria):
        n = g.n_coordinates
        system, frames = System(g), grasp_frames(g).fingers
        for _ in range(3):
            eps = rng.normal(size=n) * SCALE[:n]
            alpha = alpha_from_epsilon(eps, g.object_friction)
            for fr, s in zip(frames, system.springs(eps.tolist()), strict=True):
                if not fr.finger.friction:
                    np.testing.assert_allclose(s.beta, energy.sliding_beta(alpha, fr), rtol=0, atol=1e-12)
                    checked += 1
    assert checked > 20


def test_potential_of_a_tiny_nudge_keeps_its_digits():
    """U - U(0) without cancellation: at 1e-7 it is the quadratic form of H to 1e-6 (U(0) = 0.036 J leaves none)."""
    g = example(2)
    v = np.array([1.0, -0.5, 20.0, 0.3, 0.7]) * 1e-7
    assert System(g).potential_fast(v.tolist()) == pytest.approx(0.5 * v @ gs.hessian(g) @ v, rel=1e-6)


def test_gradient_is_the_derivative_of_the_exact_energy(random_equilibria):
    rng = np.random.default_rng(1)
    for g in grasps_to_check(random_equilibria):
        n = g.n_coordinates
        eps = rng.normal(size=n) * SCALE[:n]
        grad = np.array(System(g).gradient(eps.tolist()))
        fd = []
        for k in range(n):
            e = np.zeros(n)
            e[k] = 1e-3 * SCALE[k]
            fd.append(_derivative(lambda x, g=g: float(potential_energy(g, x)), eps, e))
        err = np.abs(grad - np.array(fd)) * SCALE[:n]  # in J per typical step
        assert np.max(err) <= 1e-10 * np.max(np.abs(grad) * SCALE[:n]), (grad, fd)  # the differences reach 3e-11


def test_gradient_at_rest_is_the_closed_form_G_and_vanishes_at_equilibrium(random_equilibria):
    for g in grasps_to_check(random_equilibria):
        G = np.array(System(g).gradient([0.0] * g.n_coordinates))
        assert_allclose(G, gs.gradient(g), rtol=0, atol=1e-12)


def _poses_by_exact_displacement(g, eps):
    """(x_g1, y_g1, zeta_1, x_g2, y_g2, zeta_2) from eq (8): the object's motion in its own frame."""
    alpha = alpha_from_epsilon(eps, g.object_friction)
    out = []
    for o, obj in zip(grasp_frames(g).objects, g.objects, strict=True):
        T = object_transform(alpha, o)
        centre = T[:2, :2] @ obj.inertia.centre + T[:2, 2]  # in Sigma_oi; the metric is the same in any frame
        out += [centre[0], centre[1], np.arctan2(T[1, 0], T[0, 0])]
    return np.array(out)


def test_mass_matrix_is_symmetric_positive_definite_and_matches_the_objects_poses(random_equilibria):
    rng = np.random.default_rng(2)
    for g in grasps_to_check(random_equilibria):
        n = g.n_coordinates
        D = np.diag([g.objects[0].inertia.mass] * 2 + [g.objects[0].inertia.moment]
                    + [g.objects[1].inertia.mass] * 2 + [g.objects[1].inertia.moment]).astype(float)
        for eps in (np.zeros(n), rng.normal(size=n) * SCALE[:n]):
            M = System(g).mass_matrix(eps.tolist())
            assert np.array_equal(M, M.T)
            assert np.linalg.eigvalsh(M)[0] > 0
            J = np.stack([_derivative(lambda x, g=g: _poses_by_exact_displacement(g, x), eps, e * h)
                          for e, h in zip(np.eye(n), 1e-3 * SCALE[:n], strict=True)], -1)
            assert_allclose(M, J.T @ D @ J, rtol=0, atol=1e-10 * np.max(np.abs(M)))


def _derivative(f, x, step):
    """The derivative of f at x along step, by the 4-point central difference (error of order |step|^4)."""
    return (f(x - 2 * step) - 8 * f(x - step) + 8 * f(x + step) - f(x + 2 * step)) / (12 * np.linalg.norm(step))


def test_mass_matrix_of_the_example_by_hand():
    """Uniform disks of mass m, radius r: alpha_1 moves 2 m; alpha_3 turns both about Sigma_c, 2 (m r^2 / 2 + m r^2)."""
    m, r = 0.08, 0.03
    M0 = dynamics.mass_matrix(example(2, r=r, mass=m))
    assert M0[0, 0] == pytest.approx(2 * m, rel=1e-15)
    assert M0[2, 2] == pytest.approx(3 * m * r * r, rel=1e-14)


def test_batch_and_single_grasp_paths_agree():
    g = example(5, 40.0)
    single = System(g)
    batch = single.take(np.zeros(3, int))
    rng = np.random.default_rng(3)
    q, qd = rng.normal(size=(3, 4)) * SCALE[:4], rng.normal(size=(3, 4)) * SCALE[:4] * 50
    together = batch.accelerations(list(q.T), list(qd.T))[0]
    for k in range(3):
        alone = single.accelerations(q[k].tolist(), qd[k].tolist())[0]
        assert_allclose(together[k], alone, rtol=1e-12, atol=1e-12 * np.max(np.abs(alone)))


def test_fast_accelerations_are_the_reference_accelerations_to_rounding(random_equilibria):
    """System.accelerations_fast (simulate's form) is System.accelerations: the paper's six cases
    (objects sliding and rolling, fingers with and without friction) and random grasps of several
    fingers, at random states with nonzero velocities; each from a fresh System (the same Newton start)."""
    rng = np.random.default_rng(21)
    grasps = [example(c) for c in range(1, 7)] + random_equilibria
    kinds = {(g.n_coordinates, f.friction) for g in grasps for _, _, f in g.fingers}
    assert kinds == {(5, True), (5, False), (4, True), (4, False)}
    assert max(len(g.fingers) for g in grasps) > 4
    for g in grasps:
        n = g.n_coordinates
        for _ in range(4):
            q = (rng.normal(size=n) * SCALE[:n]).tolist()
            qd = (rng.normal(size=n) * SCALE[:n] * 30).tolist()
            reference = System(g).accelerations(q, qd)[0]
            fast = System(g).accelerations_fast(q + qd)
            assert_allclose(fast, reference, rtol=1e-15, atol=1e-15 * np.max(np.abs(reference)))


def test_forces_from_the_fast_forms_by_products_are_the_reference_forces(random_equilibria):
    """forces(q, qd, solved=solved_at(state)) reuses accelerations_fast's work and gives forces(q, qd)."""
    rng = np.random.default_rng(22)
    for g in [example(c) for c in (2, 4, 6)] + random_equilibria[:3]:
        n = g.n_coordinates
        q = (rng.normal(size=n) * SCALE[:n]).tolist()
        qd = (rng.normal(size=n) * SCALE[:n] * 30).tolist()
        reference = System(g).forces(q, qd)
        fast = System(g)
        fast.accelerations_fast(q + qd)
        solved = fast.solved_at(q + qd)  # the same state: its betas reused, no Newton steps
        assert fast.last_solved[0] == q + qd
        found = fast.forces(q, qd, solved=solved)
        for key in ("finger_normal", "finger_tangential", "object_normal", "object_tangential", "qdd"):
            scale = np.max(np.abs(reference[key]))
            assert_allclose(found[key], reference[key], rtol=1e-15, atol=1e-15 * scale, err_msg=key)


def test_by_products_at_the_last_state_reuse_its_betas_to_the_last_bit(random_equilibria):
    """solved_at right after accelerations_fast at the same state (simulate's event after a step) reuses the
    sliding betas kept in last_solved: the same numbers, to the last bit, as a System that solves that state anew
    from the same Newton start; sliding and rolling fingertips and objects."""
    rng = np.random.default_rng(23)
    grasps = [example(c) for c in (1, 2, 5)] + random_equilibria[:3]
    assert any(not f.friction for g in grasps for _, _, f in g.fingers)
    for g in grasps:
        n = g.n_coordinates
        a, b = [(rng.normal(size=2 * n) * np.concatenate([SCALE[:n], 30 * SCALE[:n]])).tolist() for _ in range(2)]
        again, anew = System(g), System(g)
        again.accelerations_fast(a)
        anew.accelerations_fast(a)  # both start Newton at b from a's betas
        qdd = again.accelerations_fast(b)
        reused = again.solved_at(b)
        fresh = anew.solved_at(b)  # b is not anew's last state: it is evaluated first
        assert reused[0] == qdd == fresh[0]
        assert reused[1] == fresh[1]


def test_the_events_margins_are_the_assumptions_of_the_reference_forces_to_rounding(random_equilibria):
    """What simulate's event evaluates (motion._margin_values of the forces from solved_at's by-products) is each
    assumption's margin written out from the reference System.forces: the objects' and the fingertips' normal
    forces, eq (17.b) at the sliding fingertips (second_derivative_in_beta), friction; all six cases and random
    grasps, with and without a friction coefficient."""
    from graspstab.dynamics import motion

    rng = np.random.default_rng(24)
    for g in [example(c) for c in range(1, 7)] + random_equilibria[:3]:
        n = g.n_coordinates
        q = (rng.normal(size=n) * SCALE[:n]).tolist()
        qd = (rng.normal(size=n) * SCALE[:n] * 30).tolist()
        ref = System(g)
        F = ref.forces(q, qd)
        scale = motion._force_scale(ref)
        curvature = ref.second_derivative_in_beta(F["states"])
        fast = System(g)
        fast.accelerations_fast(q + qd)
        for mu in (None, 0.6):
            expected = [F["object_normal"] / scale] + [fn / scale for fn in F["finger_normal"]]
            expected += [h / (fp.pf ** 2 * (fp.kp + abs(fp.km))) for fp, h in zip(ref.fingers, curvature, strict=True)
                         if not fp.rolling]
            if mu is not None:
                expected += [(mu * fn - abs(ft)) / scale for fp, fn, ft in
                             zip(ref.fingers, F["finger_normal"], F["finger_tangential"], strict=True) if fp.rolling]
                if n == 4:
                    expected.append((mu * F["object_normal"] - abs(F["object_tangential"])) / scale)
            found = motion._margin_values(fast, fast.forces(q, qd, solved=fast.solved_at(q + qd)), scale, mu)
            assert len(found) == len(expected) == len(motion._assumptions(fast, mu))
            assert_allclose(found, expected, rtol=1e-14, atol=1e-15 * np.max(np.abs(expected)))


def test_simulate_with_the_fast_form_follows_the_reference_equations(monkeypatch):
    """A run of simulate against one whose right-hand side and events are System.accelerations and
    System.forces (the reference): the same samples to rounding, sliding and rolling objects."""
    for case, nudge in ((2, [3e-4, -1e-4, 2e-3, 1e-4, -2e-4]), (5, [3e-4, -1e-4, 2e-3, 1e-4])):
        g = example(case)
        fast = dynamics.simulate(g, nudge, 0.05, velocity=[1e-3] * len(nudge))
        with monkeypatch.context() as patch:
            n = g.n_coordinates
            patch.setattr(System, "accelerations_fast",
                          lambda self, state, n=n: self.accelerations(state[:n], state[n:])[0].tolist())
            patch.setattr(System, "solved_at", lambda self, state, n=n: self.accelerations(state[:n], state[n:]))
            reference = dynamics.simulate(g, nudge, 0.05, velocity=[1e-3] * len(nudge))
        assert fast.evaluations == reference.evaluations
        # only the sliding fingertips' Newton starts differ (the reference's event solves again): 1e-17 of the
        # largest reached with Python 3.11, 1e-13 with 3.13 (the integrator carries the rounding along); a
        # right-hand side off by 1e-7 of itself moves them by some 3e-7 of the largest
        assert_allclose(fast.q, reference.q, rtol=0, atol=1e-12 * np.max(np.abs(reference.q)))
        assert_allclose(fast.object_normal_force, reference.object_normal_force, rtol=1e-11)


def test_fast_accelerations_are_for_one_grasp():
    with pytest.raises(GraspstabError, match="one grasp"):
        System(example(2)).take(np.zeros(2, int)).accelerations_fast([0.0] * 10)


def test_mass_matrix_of_a_batch_of_any_shape_is_the_mass_matrix_of_each_grasp():
    g = paper.example_grasp(2, np.array([[20.0, 30.0, 40.0], [25.0, 35.0, 45.0]]), inertia=True)
    eps = np.random.default_rng(4).normal(size=(2, 3, 5)) * SCALE
    M = dynamics.mass_matrix(g, eps)
    assert M.shape == (2, 3, 5, 5)
    for idx in np.ndindex(2, 3):
        alone = dynamics.mass_matrix(g.item(idx), eps[idx])
        assert_allclose(M[idx], alone, rtol=1e-14, atol=0.0)
        assert idx == (0, 0) or not np.allclose(alone, M[0, 0])  # each grasp and configuration its own
    assert np.array_equal(dynamics.mass_matrix(g.item((0, 1)), np.stack([eps[0, 1]] * 4)),
                          np.stack([dynamics.mass_matrix(g.item((0, 1)), eps[0, 1])] * 4))


def test_natural_frequencies_do_not_depend_on_the_unit_of_length():
    """omega^2 (s^-2) is physics: a grasp written in millimetres (in_units keeps the inertia) has the same."""
    g = paper.example_grasp(2, np.array([20.0, 60.0]), inertia=True)
    assert_allclose(dynamics.omega_squared(in_units(g, 1e-3)), dynamics.omega_squared(g), rtol=1e-10, atol=0.0)


# -- the contact forces ------------------------------------------------------------------------------------------
def _cross(r, f):
    return (np.conj(r) * f).imag


def test_contact_forces_obey_the_third_law_and_the_balance_of_moments(random_equilibria):
    rng = np.random.default_rng(4)
    for g in [example(2), example(5)] + random_equilibria[:2]:
        s = System(g)
        n = g.n_coordinates
        q, qd = (rng.normal(size=n) * SCALE[:n]).tolist(), (rng.normal(size=n) * SCALE[:n] * 30).tolist()
        F = s.forces(q, qd)
        on1, on2 = F["on_object"]
        scale = sum(abs(fp.f) for fp in s.fingers)
        assert abs(on1 + on2) <= 1e-12 * scale  # object 2 on 1 = -(object 1 on 2)
        if not g.object_friction:
            assert abs(F["object_tangential"]) <= 1e-12 * scale  # sliding objects: a normal force only
        x, _ = s.poses(q)
        alpha = s.alpha(q)
        add = s.alpha(F["qdd"].tolist())
        turn = s.turns(add)  # zeta_i''
        points, _ = s.contact_points(q)
        _, wc = s.gradient_alpha(q)
        contact = alpha[0] + 1j * alpha[1]  # the objects touch at (alpha_1, alpha_2)
        for i in (0, 1):
            moment = _cross(contact - x[i], F["on_object"][i])
            moment += sum(_cross(p - x[i], -w) for p, w, fp in zip(points, wc, s.fingers, strict=True) if fp.on == i)
            assert s.moment[i] * turn[i] == pytest.approx(moment, abs=1e-11 * scale * 0.05)


def test_a_sliding_fingertip_carries_no_tangential_force_along_the_motion():
    m = dynamics.simulate(example(1), 1e-3 * dynamics.random_direction(example(1), 7), 0.1)
    assert np.max(np.abs(m.finger_tangential_force)) <= 1e-12
    assert m.object_tangential_force.max() <= 1e-12


def test_the_run_stops_where_a_fingertip_lifts_off():
    m = dynamics.simulate(example(2), [8e-3, 0, 0, 0, 0], 0.5)
    assert m.violation is not None and m.violation.code == 2 and "finger 24 would lift off" in m.violation.what
    assert 0.0 < m.t[-1] == m.violation.time < 0.5
    assert abs(m.finger_normal_force[-1, 3]) <= 1e-9 and np.all(m.finger_normal_force[:-1] > 0)


def test_a_sliding_finger_off_its_minimum_is_refused_at_the_start():
    m = dynamics.simulate(example(1, k=100.0), [1e-4, 0, 0, 0, 0], 0.1)  # k_y - kappa~ f_x = 100 - 120 < 0
    assert m.violation.time == 0.0 and "(eq 17.b)" in m.violation.what and m.t.size == 1


# -- the linear motion ------------------------------------------------------------------------------------------
def test_omega_squared_is_scipys_generalized_eigenproblem():
    g = example(2)
    expected = scipy.linalg.eigh(gs.hessian(g), dynamics.mass_matrix(g), eigvals_only=True)
    assert_allclose(dynamics.omega_squared(g), expected, rtol=1e-12)


def test_omega_squared_has_the_signs_of_the_eigenvalues_of_H_sylvester():
    kappa = np.linspace(1.0, 100.0, 60)
    grasps = [example(c, kappa) for c in range(1, 7)]
    grasps += [dynamics.with_inertia(g) for g in random_grasps(40, seed=9)
               if not any(np.any(f.curvature == 0) for _, _, f in g.fingers)]
    counted = 0
    for g in grasps:
        lam, w2 = gs.eigenvalues(g), dynamics.omega_squared(g)
        clear = np.min(np.abs(lam), -1) > 1e-9 * np.max(np.abs(lam), -1)  # no eigenvalue at rounding level of 0
        assert np.array_equal(np.sum(lam < 0, -1)[clear], np.sum(w2 < 0, -1)[clear])
        counted += int(np.count_nonzero(clear))
    assert counted >= 300


def test_unit_free_margin_brackets_omega_squared(random_equilibria):
    for g in grasps_to_check(random_equilibria) + [example(1, np.linspace(5, 95, 10))]:
        w2 = dynamics.omega_squared(g)
        lo, hi = np.moveaxis(dynamics.omega_squared_bounds(g), -1, 0)
        slack = 1e-9 * np.max(np.abs(w2), -1, keepdims=True)
        assert np.all(lo - slack <= w2) and np.all(w2 <= hi + slack)


def test_translation_mode_of_the_symmetric_grasp_has_the_frequency_derived_by_hand():
    """Case 3 (four rolling fingers): pushing both objects along x by x stretches each spring by x, at any angle
    (k_x = k_y = k, beta = 0 since nothing turns), and by symmetry nothing else moves: U = 1/2 (4 k) x^2 exactly,
    mass m_1 + m_2, so omega^2 = 4 k / (2 m), and the nonlinear motion is x0 cos(omega t) itself."""
    k, m = 300.0, 0.08
    g = example(3, 45.0, k=k, mass=m)
    omega2 = 4 * k / (2 * m)
    assert np.min(np.abs(dynamics.omega_squared(g) - omega2)) <= 1e-12 * omega2
    x0 = 2e-3
    motion = dynamics.simulate(g, [x0, 0, 0, 0, 0], 0.5, rtol=1e-13)
    exact = x0 * np.cos(np.sqrt(omega2) * motion.t)
    assert np.max(np.abs(motion.q[:, 0] - exact)) <= 1e-11 * x0
    assert np.max(np.abs(motion.q[:, 1:])) <= 1e-12 * x0


# -- the nonlinear motion ------------------------------------------------------------------------------------
@pytest.mark.parametrize("size", [1e-4, 2e-3])
def test_energy_drifts_by_less_than_1e_minus_8_of_the_energy_the_nudge_adds(size):
    g = example(2)
    m = dynamics.simulate(g, size * dynamics.random_direction(g, 1), 1.0)
    assert m.violation is None and m.energy_added > 0
    assert m.energy_drift < 1e-8
    assert m.energy[0] == pytest.approx(float(potential_energy(g, m.nudge)), rel=1e-12)


def test_energy_is_conserved_while_an_unstable_grasp_leaves():
    g = example(1, 60.0)
    m = dynamics.simulate(g, 1e-5 * dynamics.modes(g)[1][:, 0], 0.5)
    assert np.max(m.size) > 1000 * 1e-5  # it left
    assert m.energy_drift_of_motion < 1e-8


def test_small_nudge_oscillates_at_the_linear_frequencies():
    g = example(2)
    w2, V = dynamics.modes(g)
    m = dynamics.simulate(g, 1e-6 * V.sum(1), 2.0)
    p = dynamics.modal_coordinates(m)
    measured = np.array([dynamics.peak_frequency(m.t, p[:, k]) for k in range(5)])
    assert np.max(np.abs(measured / np.sqrt(w2) - 1)) < 2e-4  # reached: 4.6e-5 (issue: 0.5%)


def test_small_nudge_of_an_unstable_grasp_grows_at_sqrt_of_minus_omega_min_squared():
    g = example(1, 60.0)
    w2, V = dynamics.modes(g)
    m = dynamics.simulate(g, 1e-9 * V[:, 0], 0.4)
    rate = dynamics.growth_rate(m.t, dynamics.modal_coordinates(m)[:, 0])
    assert rate == pytest.approx(np.sqrt(-w2[0]), rel=2e-4)  # reached: 4.2e-5 (issue: 1%)


def test_a_small_nudge_stays_small_exactly_when_H_is_positive_definite_away_from_the_boundary():
    kappa = np.linspace(30.0, 80.0, 11)
    for case in (1, 2, 4):
        g = example(case, kappa)
        clear = np.abs(dynamics.omega_squared(g)[:, 0]) > 50.0
        small = dynamics.stays_small(g, t_end=0.6)
        assert np.array_equal(small[clear], gs.is_stable(g)[clear])
        assert np.count_nonzero(clear) >= 9


def test_survivable_nudge_is_none_along_an_unstable_mode_and_millimetres_along_stable_ones():
    s = dynamics.survivable_nudge(example(2, np.array([30.0, 70.0])), t_end=0.2, low=1e-4, high=4e-3, sizes=3,
                                  refine=0)
    assert np.all(s.size[0] >= 1e-4) and s.size[1, 0] == 0.0
    assert dynamics.OUTCOMES[s.failure[1, 0]] == "grew"


def test_followed_modes_are_the_generalized_eigenpairs_at_every_kappa_co():
    """Each branch's omega^2 and shape solve H v = omega^2 M0 v (checked by the residual, with scipy's
    eigenvalues as the set), and `order` says where each branch stands among the ascending omega^2."""
    kappa = np.linspace(20.0, 95.0, 61)
    g = example(2, kappa)
    b = dynamics.follow_modes(g)
    H, M = gs.hessian(g), dynamics.mass_matrix(g)
    for t in (0, 30, 60):
        np.testing.assert_allclose(np.sort(b.omega_squared[t]), scipy.linalg.eigh(H[t], M[t], eigvals_only=True),
                                   rtol=1e-10, atol=1e-8)
        residual = H[t] @ b.vectors[t] - M[t] @ b.vectors[t] * b.omega_squared[t]
        assert np.max(np.abs(residual)) < 1e-9 * np.max(np.abs(H[t]))
        np.testing.assert_allclose(b.vectors[t].T @ M[t] @ b.vectors[t], 0.1 * np.eye(5), atol=1e-12)
        np.testing.assert_array_equal(np.sort(b.omega_squared[t])[b.order[t]], b.omega_squared[t])


def test_a_followed_mode_keeps_its_motion_where_sorted_modes_swap():
    """Case 4: the shift of both objects along the normal (alpha_1 alone) has omega^2 = 26.316 N/m / 0.1 kg
    at every kappa_co; the rolling of the objects on each other falls through it near 45 1/m and below zero
    after 50.  Sorted, the lowest mode swaps from the one to the other; followed, each keeps its motion."""
    kappa = np.linspace(20.0, 95.0, 151)
    g = example(4, kappa)
    b = dynamics.follow_modes(g)
    shift = b.names.index("shift along the normal")
    roll = b.names.index("objects roll on each other")
    H = gs.hessian(g)
    np.testing.assert_allclose(b.omega_squared[:, shift], H[:, 0, 0] / 0.1, rtol=1e-10)  # alpha_1: H_11 / (m1 + m2)
    assert np.ptp(b.omega_squared[:, shift]) < 1e-9 * b.omega_squared[0, shift]
    along = np.abs(b.vectors[:, :, shift]) / np.linalg.norm(b.vectors[:, :, shift], axis=1, keepdims=True)
    assert along[:, 0].min() > 1 - 1e-9  # its shape stays alpha_1 throughout
    assert b.order[0, shift] == 0 and b.order[-1, shift] == 1 and b.order[-1, roll] == 0
    sorted_lowest = dynamics.omega_squared(g)[:, 0]
    assert np.ptp(sorted_lowest) > 1000.0  # joined by their order, the "lowest mode" is no one motion


def test_survival_is_reordered_by_branch_not_changed():
    from graspstab.book import animation  # here: it loads matplotlib, which no other test of this file needs

    grid = np.array([30.0, 45.0, 55.0])
    s = dynamics.survivable_nudge(example(4, grid), t_end=0.05, sizes=2, refine=0)
    kappa, size, fine, w2, names = animation.survival_branches({4: (grid, s)})[4]
    np.testing.assert_array_equal(np.sort(size, 1), np.sort(s.size, 1))
    shift = names.index("shift along the normal")
    at = np.searchsorted(fine, grid)
    np.testing.assert_allclose(w2[at, shift], 263.1578947, rtol=1e-8)
    # the same branch in the survival table and in omega^2: its column's omega^2 is the branch's
    col = [int(np.argmin(np.abs(s.omega_squared[t] - w2[at[t], shift]))) for t in range(grid.size)]
    np.testing.assert_array_equal(size[:, shift], s.size[np.arange(grid.size), col])


def test_moved_grasp_puts_the_objects_and_fingertips_where_the_motion_does():
    g = example(2)
    eps = np.array([1e-3, -2e-3, 0.1, 3e-3, -1e-3])
    moved, origin, angle = dynamics.moved_grasp(g, eps)
    place = np.exp(1j * angle)
    points, _ = System(g).contact_points(eps.tolist())
    for k, (i, j, _) in enumerate(moved.fingers):
        frame = grasp_frames(moved).objects[i]
        x = frame.point_in_c(moved.objects[i].fingers[j].position)
        assert abs(complex(*origin) + place * complex(*x) - points[k]) <= 1e-15
    x_g, _ = System(g).poses(eps.tolist())
    for i in (0, 1):
        centre = grasp_frames(moved).objects[i].point_in_c(np.zeros(2))  # Sigma_oi origin = the centre of mass
        assert abs(complex(*origin) + place * complex(*centre) - x_g[i]) <= 1e-15


def test_balanced_random_grasps_are_equilibria_with_pressing_contacts(random_equilibria):
    for g in random_equilibria:
        a = gs.analyze(g)
        assert a.in_equilibrium and a.sliding_ok
        F = System(g).forces([0.0] * g.n_coordinates, [0.0] * g.n_coordinates)
        assert F["object_normal"] > 0 and min(F["finger_normal"]) > 0


def test_dynamics_needs_inertia_and_covers_round_contacts_only():
    with pytest.raises(gs.GraspError, match=r"objects\[0\]\.inertia: missing"):
        dynamics.omega_squared(paper.example_grasp(2, 30.0))
    with pytest.raises(gs.GraspError, match="covers round contacts only"):
        dynamics.simulate(dynamics.with_inertia(boxes.box_pair(2)), np.zeros(5), 0.1)
    with pytest.raises(GraspstabError, match="5 independent parameters"):
        dynamics.simulate(example(2), [0.0] * 4, 0.1)


# -- the command line -----------------------------------------------------------------------------------------
def test_example_writes_inertia_only_when_asked(capsys):
    _, plain, _ = run(capsys, "example", "--case", "2", "--kappa-co", "30")
    assert "inertia" not in plain
    _, out, _ = run(capsys, "example", "--case", "2", "--kappa-co", "30", "--param", "mass=0.1")
    obj = json.loads(out)["objects"][0]["inertia"]
    assert obj == {"mass": 0.1, "moment_of_inertia": pytest.approx(0.1 * 0.02 ** 2 / 2), "centre_of_mass": [0.0, 0.0]}
    _, out, _ = run(capsys, "example", "--case", "2", "--kappa-co", "30", "--inertia")
    assert json.loads(out)["objects"][1]["inertia"]["mass"] == paper.example.MASS


def test_simulate_prints_the_run_and_its_json_agrees_with_the_api(tmp_path, capsys):
    path = tmp_path / "g.json"
    path.write_text(json.dumps(example(2).to_dict()))
    code, out, err = run(capsys, "simulate", str(path), "--nudge", "1e-3,0,0,0,-1e-3", "--time", "0.05")
    assert code == 0 and err == ""
    lowest = number(float(dynamics.omega_squared(example(2))[0]), 5)  # the API's, as the CLI should print it
    for words in ("the paper's verdict: stable: G = 0", f"omega^2 = {lowest},", "T + U conserved to below 1e-",
                  "normal force between the objects", "friction needed", "assumptions: hold throughout"):
        assert words in out
    code, out, _ = run(capsys, "simulate", str(path), "--nudge=-1e-3,0,0,0,-1e-3", "--time", "0.05", "--json")
    d = json.loads(out)
    m = dynamics.simulate(example(2), [-1e-3, 0, 0, 0, -1e-3], 0.05)
    assert_allclose(d["q"], m.q, rtol=0, atol=1e-15)
    assert d["violation"] is None
    assert d["friction_ratio"][0][1] is None  # finger 12 slides: no friction needed, no nan printed


def test_simulate_writes_a_gif(tmp_path, capsys):
    path, gif = tmp_path / "g.json", tmp_path / "motion.gif"
    path.write_text(json.dumps(example(3).to_dict()))
    code, out, _ = run(capsys, "simulate", str(path), "--nudge", "1e-3 0 0 0 0", "--time", "0.02", "--out", str(gif))
    assert code == 0 and f"wrote {gif}" in out
    assert gif.read_bytes()[:6] == b"GIF89a"


@pytest.mark.parametrize("extra, words", [
    (["--nudge", "1e-3,0,0,0"], "--nudge: this grasp has 5 independent parameters"),
    (["--nudge", "1e-3,0,0,0,nan"], "must be finite numbers"),
    (["--nudge", "1e-3,0,0,zero,0"], "'zero' is not a number"),
    (["--nudge", "1e-3,0,0,0,0", "--time", "1e3"], "--time: must be > 0 and at most 100 s"),
    (["--nudge", "1e-3,0,0,0,0", "--out", "motion.mp4"], "--out: must end in .gif"),
    (["--nudge", "1e-3,0,0,0,0", "--out", "/no/such/folder/m.gif"], "--out: cannot write into folder"),
])
def test_simulate_bad_input_is_one_line_and_exit_2(tmp_path, capsys, extra, words):
    path = tmp_path / "g.json"
    path.write_text(json.dumps(example(2).to_dict()))
    argv = ["simulate", str(path)] + extra + ([] if "--time" in extra else ["--time", "0.01"])
    code, out, err = run(capsys, *argv)
    assert code == 2 and out == "" and err.count("\n") == 1 and words in err, err


def test_simulate_a_file_without_inertia_says_how_to_get_one(tmp_path, capsys):
    path = tmp_path / "g.json"
    path.write_text(json.dumps(paper.example_grasp(2, 30.0).to_dict()))
    code, _, err = run(capsys, "simulate", str(path), "--nudge", "0,0,0,0,0", "--time", "0.01")
    assert code == 2 and err.count("\n") == 1 and "inertia: missing" in err and "--inertia" in err
