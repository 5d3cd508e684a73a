"""Flat and nearly flat contacts: the contact-point form against the brute force with lines."""

from dataclasses import replace

import numpy as np
import pytest

import graspstab as gs
from graspstab import paper
from graspstab.book import drawing
from graspstab.core import hessians
from graspstab.core.frames import finger_frame
from graspstab.core.model import Grasp, GraspedObject
from graspstab.design import boxes
from graspstab.errors import GraspError
from graspstab.verification import brute_force, contact_form
from graspstab.verification.random_grasps import random_grasps

KAPPAS = [0.0, 1e-12, 1e-6, 1e-3, 1.0, 1e3]
RTOL = 1e-8


def _rel(g):
    return float(brute_force.relative_difference(gs.hessian(g), brute_force.brute_force(g).hessian))


@pytest.mark.parametrize("case", sorted(paper.CASES))
@pytest.mark.parametrize("kappa", KAPPAS)
@pytest.mark.parametrize("surface", ["kappa_c", "kappa_f"])
def test_flat_and_nearly_flat_example_matches_the_brute_force(case, kappa, surface):
    g = paper.example_grasp(case, 30.0, f_x=2.0, **{surface: kappa})  # f_x = 2: keep off the edge of (20)
    expected = ("flat face" if surface == "kappa_c" else "flat tip") if kappa == 0 else None
    if expected:
        assert brute_force.contact_model(g.objects[0].fingers[0]) == expected  # a line, not a circle
    assert _rel(g) < RTOL
    assert np.max(np.abs(gs.gradient(g))) < 1e-12  # still in equilibrium


def _flatten(g: Grasp, field: str, kappa: float) -> Grasp:
    """The grasp with every finger's object (or fingertip) curvature set to kappa, kept feasible."""
    objs = []
    for o in g.objects:
        fingers = []
        for f in o.fingers:
            other = f.finger_curvature if field == "curvature" else f.curvature
            other = abs(other) if kappa == 0 or other + kappa <= 0 else other  # kappa_c + kappa_f > 0
            changes = {field: kappa, ("finger_curvature" if field == "curvature" else "curvature"): other}
            fingers.append(replace(f, **changes))
        objs.append(GraspedObject(o.contact, tuple(fingers)))
    return Grasp(tuple(objs), g.object_friction)


@pytest.mark.parametrize("kappa", KAPPAS)
@pytest.mark.parametrize("field", ["curvature", "finger_curvature"])
def test_flat_and_nearly_flat_random_grasps_match_the_brute_force(kappa, field):
    checked = 0
    for g in random_grasps(40, seed=314):
        try:
            flat = _flatten(g, field, kappa)
        except GraspError:  # e.g. a concave fingertip on a now flat face
            continue
        if any(not f.friction and hessians.sliding_margin(finger_frame(flat, i, f)) <= 0.05 * f.stiffness[1]
               for i, _, f in flat.fingers):
            continue
        assert _rel(flat) < RTOL
        checked += 1
    assert checked >= 25


def test_contact_point_form_equals_the_papers_form_on_round_contacts():
    for g in random_grasps(100, seed=2):
        for i, _, f in g.fingers:
            fr = finger_frame(g, i, f)
            paper_form = hessians.H_fr(fr) if f.friction else hessians.H_fs(fr)
            ours = hessians.H_finger(fr, f.friction)
            assert np.max(np.abs(ours - paper_form)) <= 1e-10 * np.max(np.abs(paper_form))


@pytest.mark.parametrize("kappa_c, lost", [(1e-9, 1e-7), (1e-11, 1e-5)])
def test_the_papers_form_loses_digits_on_a_nearly_flat_face_and_ours_does_not(kappa_c, lost):
    """Why the rearrangement: at kappa_c = 1e-11 1/m the centre is 10^11 m away and its terms cancel."""
    g = paper.example_grasp(1, 30.0, kappa_c=kappa_c)
    ref = brute_force.brute_force(g).hessian
    paper_form = sum(hessians.H_fs(finger_frame(g, i, f)) for i, _, f in g.fingers)
    assert brute_force.relative_difference(paper_form, ref) > lost
    assert brute_force.relative_difference(gs.hessian(g), ref) < 1e-14


def test_the_line_models_are_the_limits_of_the_circle_models():
    for surface, model in (("kappa_c", "flat face"), ("kappa_f", "flat tip")):
        flat = brute_force.brute_force(paper.example_grasp(2, 30.0, **{surface: 0.0})).hessian
        near = brute_force.brute_force(paper.example_grasp(2, 30.0, **{surface: 1e-9})).hessian
        assert brute_force.contact_model(paper.example_grasp(2, 30.0, **{surface: 0.0}).objects[0].fingers[0]) == model
        assert brute_force.relative_difference(flat, near) < 1e-9


def test_the_sympy_rearrangement_is_exact():
    for identity in contact_form.identities():
        assert identity.difference == 0, identity.name


def test_a_flat_tip_on_a_flat_face_is_a_line_contact_and_an_error():
    with pytest.raises(GraspError, match="line contact"):
        paper.example_grasp(1, 30.0, kappa_c=0.0, kappa_f=0.0)


def test_the_hessian_grows_without_bound_as_both_surfaces_flatten():
    norms = [np.max(np.abs(gs.hessian(paper.example_grasp(3, 30.0, kappa_c=e, kappa_f=e)))) for e in (1e-2, 1e-4)]
    assert norms[1] > 50 * norms[0]


def test_a_flat_contact_between_the_objects_stays_an_error_that_says_why():
    with pytest.raises(GraspError, match="two flats in contact cannot roll"):
        paper.example_grasp(1, 0.0)


def test_box_pair_is_in_equilibrium_and_matches_the_brute_force_in_every_case():
    for case in boxes.BOX_CASES:
        g = boxes.box_pair(case)
        fingers = [f for _, _, f in g.fingers]
        assert sum(f.curvature == 0 for f in fingers) == 4 and sum(f.finger_curvature == 0 for f in fingers) == 4
        a = gs.analyze(g)
        assert a.in_equilibrium
        assert _rel(g) < 1e-12


def test_box_pair_loses_stability_with_a_sharper_crown_unless_friction_is_everywhere():
    crowns = {case: boxes.critical_crown(case) for case in boxes.BOX_CASES}
    assert crowns[6] is None
    assert all(crowns[c] is not None and 20 < crowns[c] < 150 for c in (1, 2, 3, 4, 5))
    assert crowns[1] < crowns[2] < crowns[3]  # each friction added at the fingers helps


def test_box_drawing_shows_outlines_pads_and_no_frames_at_infinity():
    import matplotlib.pyplot as plt

    fig = drawing.box_drawing(2)
    ax = fig.axes[0]
    gids = {a.get_gid() for a in ax.get_children() if a.get_gid()}
    assert {"outline:1", "outline:2"} <= gids
    assert {f"fingertip:{i}{j}" for i in (1, 2) for j in (1, 2, 3, 4)} <= gids
    labels = {t.get_text() for t in ax.texts}
    assert r"$\Sigma_{c13}$" in labels and r"$\Sigma_{f11}$" in labels  # round surfaces have their frames
    assert r"$\Sigma_{c11}$" not in labels and r"$\Sigma_{f13}$" not in labels  # a flat one's is at infinity
    plt.close(fig)
