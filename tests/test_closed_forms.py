"""The closed forms (18)-(30), (37) against the independent brute-force energy Hessian.

The comparison is entry by entry, each entry against the size of its own row and column
(:func:`graspstab.verification.brute_force.scaled_difference`), at the accuracy the two
routes actually reach: at most 3.3e-13 on the 250 random grasps here, 1e-15 typically, so
that a coefficient wrong by 1e-9 shows (tests/test_mutation.py perturbs each one).
"""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from numpy.testing import assert_allclose

import graspstab as gs
from graspstab import paper
from graspstab.core import hessians
from graspstab.core.frames import finger_frame, kappa_tilde
from graspstab.core.model import Contact, Finger, Grasp, GraspedObject
from graspstab.verification import brute_force as bf
from graspstab.verification.random_grasps import random_grasp, random_grasps

#: Scaled difference allowed between the closed form and the brute force (reached: <= 3.3e-13).
SCALED_TOL = 2e-12
#: Relative difference allowed in the gradient (reached: <= 3.6e-15 on the random set).
GRADIENT_TOL = 1e-13
#: Scaled difference allowed between one finger's contact-point form and the paper's printed form of
#: eqs (18)/(22) (reached: <= 5.7e-12; the printed form, a sum of products, keeps fewer digits).
PRINTED_TOL = 2e-11
N_RANDOM = 250


@pytest.mark.parametrize("case", sorted(paper.CASES))
@pytest.mark.parametrize("kappa_co", [2.0, 20.0, 49.0, 50.0, 53.5, 75.0, 100.0])
def test_hessian_matches_brute_force_on_the_paper_example(case, kappa_co):
    g = paper.example_grasp(case, kappa_co)
    ref = bf.brute_force(g)
    assert bf.scaled_difference(gs.hessian(g), ref.hessian) < SCALED_TOL
    assert gs.hessian(g).shape == ((4, 4) if case >= 4 else (5, 5))


@pytest.fixture(scope="module")
def random_set():
    return random_grasps(N_RANDOM, seed=20261214)


def test_random_set_covers_what_the_issue_asks(random_set):
    fingers = [f for g in random_set for _, _, f in g.fingers]
    counts = {len(o.fingers) for g in random_set for o in g.objects}
    assert counts == {1, 2, 3}
    assert {g.object_friction for g in random_set} == {True, False}
    assert {f.friction for f in fingers} == {True, False}
    assert any(f.curvature < 0 for f in fingers) and any(f.finger_curvature < 0 for f in fingers)
    assert any(g.objects[0].contact.curvature < 0 or g.objects[1].contact.curvature < 0
               for g in random_set)
    assert any(f.friction and f.force[1] != 0 for f in fingers)
    not_in_equilibrium = [not gs.analyze(g).in_equilibrium for g in random_set]
    assert sum(not_in_equilibrium) > 0.9 * len(random_set)
    # some random sliding fingers violate (20): the closed forms must hold there too
    assert any(not f.friction and hessians.sliding_margin(finger_frame(g, i, f)) < 0
               for g in random_set for i, _, f in g.fingers)


def test_hessian_matches_brute_force_on_random_grasps(random_set):
    errors = [bf.scaled_difference(gs.hessian(g), bf.brute_force(g).hessian) for g in random_set]
    worst = int(np.argmax(errors))
    assert errors[worst] < SCALED_TOL, f"random grasp {worst}: scaled difference {errors[worst]:.3g}"


def test_gradient_matches_brute_force_on_random_grasps(random_set):
    for k, g in enumerate(random_set):
        ref = bf.brute_force(g).gradient
        scale = np.max(np.abs(ref))
        assert np.max(np.abs(gs.gradient(g) - ref)) <= GRADIENT_TOL * scale, f"random grasp {k}"


def test_condition_17b_is_condition_20(random_set):
    """The brute-force curvature of U_ij along beta is positive exactly when (20) holds."""
    for g in random_set:
        curv = bf.brute_force(g).beta_curvature
        for i, j, f in g.fingers:
            if not f.friction:
                d = hessians.sliding_margin(finger_frame(g, i, f))
                assert (curv[(i, j)] > 0) == (d > 0)


def test_batched_hessian_matches_brute_force_on_a_batch():
    kappa = np.linspace(5.0, 95.0, 7)[:, None]
    phi = np.linspace(0.4, 1.4, 5)[None, :]
    g = paper.example_grasp(2, kappa, phi=phi)
    assert g.batch_shape == (7, 5)
    assert np.all(bf.scaled_difference(gs.hessian(g), bf.brute_force(g).hessian) < SCALED_TOL)


def test_gradient_vanishes_for_the_paper_example():
    for case in paper.CASES:
        g = paper.example_grasp(case, np.linspace(1.0, 100.0, 50))
        G = gs.gradient(g)
        assert np.max(np.abs(G)) < 1e-12  # N and N m; the forces are 3 N, the lengths 2 cm
        assert np.all(gs.analyze(g).in_equilibrium)


def test_brute_force_gradient_vanishes_for_the_paper_example():
    g = paper.example_grasp(5, np.array([10.0, 50.0, 90.0]))
    assert np.max(np.abs(bf.brute_force(g).gradient)) < 1e-12


# -- eq (25): the effect of friction at a finger ------------------------------------------
def _one_finger_frames(random_set):
    for g in random_set:
        for i, _, f in g.fingers:
            yield g, i, f, finger_frame(g, i, f)


def test_H_fd_equals_H_fr_minus_H_fs(random_set):
    for _g, _i, _f, fr in _one_finger_frames(random_set):
        diff = hessians.H_fr(fr) - hessians.H_fs(fr)
        assert np.max(np.abs(hessians.H_fd(fr) - diff)) <= 1e-9 * np.max(np.abs(diff))


def test_contact_point_form_equals_the_papers_form_for_either_friction_of_every_finger(random_set):
    """H_finger (the assembly of a grasp of the finger alone) is H^fr / H^fs whatever the finger's own
    friction, also for a rolling finger with a tangential force, which could not slide (no grasp)."""
    from dataclasses import replace

    tangential = 0
    for _g, _i, _f, fr in _one_finger_frames(random_set):
        for friction, closed_form in ((True, hessians.H_fr), (False, hessians.H_fs)):
            assert bf.scaled_difference(hessians.H_finger(fr, friction), closed_form(fr)) < PRINTED_TOL
        tangential += bool(fr.finger.friction and np.any(fr.finger.force[..., 1] != 0))
    assert tangential > 50
    # with its index, not the first finger's: a finger of object 2 in a grasp whose first finger is elsewhere
    g = paper.example_grasp(2, 30.0, f_x=2.0)
    f = replace(g.objects[1].fingers[1], force=np.array([2.0, 0.7]))
    g = Grasp((g.objects[0], GraspedObject(g.objects[1].contact, (g.objects[1].fingers[0], f))), False)
    fr = finger_frame(g, 1, f)
    assert bf.scaled_difference(hessians.H_finger(fr, False), hessians.H_fs(fr)) < PRINTED_TOL


def test_one_finger_record_on_both_objects_has_a_frame_on_each():
    """A frozen Finger may be reused: finger_frame(g, i, f) is the frame of f on object i."""
    g = paper.example_grasp(2, 30.0)
    f = g.objects[0].fingers[0]
    both = Grasp((GraspedObject(g.objects[0].contact, (f,)), GraspedObject(g.objects[1].contact, (f,))), False)
    frames = [finger_frame(both, i, f) for i in (0, 1)]
    assert [fr.obj.index for fr in frames] == [0, 1]
    assert not np.allclose(frames[0].co_c_c, frames[1].co_c_c)
    assert bf.scaled_difference(gs.hessian(both), bf.brute_force(both).hessian) < SCALED_TOL


def test_friction_at_a_finger_adds_a_rank_one_semidefinite_term_by_the_brute_force_alone(random_set):
    """Section 4.1.4 from the brute force alone (not from the closed form of eq 25): make one finger
    rolling, then sliding; the difference of the two brute-force Hessians is positive semi-definite of
    rank one exactly when condition (20) holds, and has a negative eigenvalue when it fails.  It also
    equals the closed form H^fd of eq (25)."""
    from dataclasses import replace

    holds = fails = 0
    for k, g in enumerate(random_set):
        objs = list(g.objects)
        f = objs[0].fingers[0]
        kt = kappa_tilde(f.curvature, f.finger_curvature)
        fx = 1.5 * f.stiffness[1] / kt if (k % 4 == 0 and kt > 0) else f.force[0]  # every fourth: (20) fails
        f = replace(f, force=np.array([fx, 0.0]))
        pair = []
        for flag in (True, False):
            fingers = (replace(f, friction=flag),) + objs[0].fingers[1:]
            pair.append(Grasp((GraspedObject(objs[0].contact, fingers), objs[1]), False))
        d = bf.brute_force(pair[0]).hessian - bf.brute_force(pair[1]).hessian
        lam = np.linalg.eigvalsh(d)
        scale = np.max(np.abs(lam))
        margin = hessians.sliding_margin(finger_frame(pair[1], 0, pair[1].objects[0].fingers[0]))
        if margin > 0:
            holds += 1
            assert lam[0] >= -1e-9 * scale and np.all(np.abs(lam[:-1]) <= 1e-9 * scale)  # rank one, >= 0
        else:
            fails += 1
            assert lam[0] < -1e-6 * scale
        H_fd = hessians.H_fd(finger_frame(pair[0], 0, pair[0].objects[0].fingers[0]))
        assert bf.scaled_difference(H_fd, d) < 1e-9  # a difference of two Hessians: rounding of both
    assert holds > 150 and fails > 30


# -- invariance -----------------------------------------------------------------------------
def _move_object_frame(g: Grasp, i: int, angle: float, shift) -> Grasp:
    """The same grasp with object i described in a frame turned by angle and shifted."""
    R = np.array([[np.cos(angle), -np.sin(angle)], [np.sin(angle), np.cos(angle)]])
    shift = np.asarray(shift, float)
    o = g.objects[i]
    from dataclasses import replace

    c = Contact(R @ o.contact.position + shift, R @ o.contact.normal, o.contact.curvature)
    fingers = tuple(replace(f, position=R @ f.position + shift, normal=R @ f.normal) for f in o.fingers)
    objs = list(g.objects)
    objs[i] = GraspedObject(c, fingers)
    return Grasp(tuple(objs), g.object_friction)


@settings(max_examples=60, deadline=None)
@given(seed=st.integers(0, 2**31), angle=st.floats(-np.pi, np.pi), i=st.sampled_from([0, 1]),
       sx=st.floats(-1, 1), sy=st.floats(-1, 1))
def test_eigenvalues_unchanged_when_an_object_frame_is_rotated(seed, angle, i, sx, sy):
    g = random_grasp(np.random.default_rng(seed))
    moved = _move_object_frame(g, i, angle, [sx, sy])
    lam, lam_moved = gs.eigenvalues(g), gs.eigenvalues(moved)
    assert np.max(np.abs(lam - lam_moved)) <= 1e-9 * np.max(np.abs(lam))
    # H itself is unchanged: epsilon is measured in Sigma_c, which the objects' frames do not touch
    assert np.max(np.abs(gs.hessian(g) - gs.hessian(moved))) <= 1e-9 * np.max(np.abs(gs.hessian(g)))


def test_eigenvalues_change_when_only_the_normal_is_rotated():
    """The invariance test can fail: turning a normal without its position changes the grasp."""
    g = paper.example_grasp(3, 30.0)
    from dataclasses import replace

    o = g.objects[0]
    f = o.fingers[0]
    a = 0.2
    R = np.array([[np.cos(a), -np.sin(a)], [np.sin(a), np.cos(a)]])
    bent = Grasp((GraspedObject(o.contact, (replace(f, normal=R @ f.normal),) + o.fingers[1:]),
                  g.objects[1]), False)
    assert np.max(np.abs(gs.eigenvalues(bent) - gs.eigenvalues(g))) > 1e-3


def test_rolling_objects_hessian_is_A_H_A_T(random_set):
    """eq (29) against eq (24) of the same grasp with the objects sliding."""
    for g in random_set[:40]:
        sliding = Grasp(g.objects, object_friction=False)
        rolling = Grasp(g.objects, object_friction=True)
        expected = hessians.A @ gs.hessian(sliding) @ hessians.A.T
        assert_allclose(gs.hessian(rolling), expected, rtol=1e-12, atol=1e-12 * np.abs(expected).max())


def test_one_finger_grasp_matches_brute_force():
    f = Finger(position=[0.0, 0.03], normal=[0.0, 1.0], curvature=-20.0, finger_curvature=90.0,
               stiffness=[300.0, 800.0], force=[2.0, 0.7], friction=True)
    g = Grasp((GraspedObject(Contact([0.01, 0.0], [1.0, 0.0], 40.0), (f,)),
               GraspedObject(Contact([0.0, 0.0], [0.0, -1.0], 25.0), ())), object_friction=False)
    assert bf.scaled_difference(gs.hessian(g), bf.brute_force(g).hessian) < SCALED_TOL


# -- the critical curvatures, from the brute force alone ------------------------------------------
def _brute_force_critical(case: int, lo: float, hi: float) -> float:
    """Bisection on the smallest eigenvalue of the brute-force Hessian (no closed form, no root finder of ours)."""
    def lam(k):
        return np.linalg.eigvalsh(bf.brute_force(paper.example_grasp(case, k)).hessian)[0]

    assert lam(lo) > 0 > lam(hi)
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if lam(mid) > 0 else (lo, mid)
    return 0.5 * (lo + hi)


@pytest.mark.parametrize("case, lo, hi, quoted", [
    (1, 40.0, 60.0, 50.0),  # = 1/r: the objects spin under radial frictionless fingers at no cost
    (2, 50.0, 60.0, 53.497942387),  # quoted by the exercise "critical-kappa-case2" and the README
    (3, 100.0, 101.0, 100.5747),  # quoted in the book: just past the plotted range
    (5, 50.0, 60.0, 53.497942387),
])
def test_critical_curvatures_agree_with_the_brute_force_and_the_numbers_quoted(case, lo, hi, quoted):
    crossing = _brute_force_critical(case, lo, hi)
    assert abs(paper.critical_curvature(case, 1.0, 200.0) - crossing) < 1e-8
    assert abs(crossing - quoted) < 0.6 * 10.0 ** -(len(str(quoted).split(".")[1]))  # to the digits quoted
