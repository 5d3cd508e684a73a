"""The drawings of graspstab.book.drawing (the paper's lost Figures 1-4), checked on the plotted data.

Every check reads the coordinates back from the matplotlib artists (found by
their gid) and compares them with the model: the frames of graspstab.core.frames,
the finite motions of graspstab.exact.displacement and the betas of eqs (17.a), (21).
"""

import matplotlib
import matplotlib.pyplot as plt
import numpy as np
import pytest
from matplotlib.colors import to_rgba
from numpy.testing import assert_allclose

from graspstab import paper
from graspstab.book import drawing
from graspstab.core.frames import finger_frame, rot
from graspstab.errors import GraspError, UsageError
from graspstab.exact import displacement, energy
from graspstab.verification.random_grasps import random_grasps

matplotlib.use("Agg")

MM = 1e3
GRASPS = [paper.example_grasp(case, k) for case, k in ((1, 30.0), (2, 30.0), (3, 60.0))] + random_grasps(6, seed=3)


@pytest.fixture
def figures():
    """A list to put each figure in; every one is closed after the test."""
    made = []
    yield made
    for fig in made:
        plt.close(fig)


def by_gid(ax) -> dict:
    """gid -> (N, 2) plotted points of each line and patch (and the origin of each frame arrow)."""
    found = {}
    for line in ax.get_lines():
        if line.get_gid():
            found[line.get_gid()] = np.column_stack([line.get_xdata(), line.get_ydata()]).astype(float)
    for patch in ax.patches:
        if patch.get_gid():
            found[patch.get_gid()] = patch.get_xy()[:-1]  # a closed polygon repeats its first vertex
    for text in ax.texts:
        if text.get_gid() and text.get_gid().startswith("frame:"):
            found[text.get_gid()] = np.array([text.xyann, text.xy], float)  # [origin, arrow tip]
    return found


def fit_circle(points):
    """Centre and radius of the circle through the points (least squares, exact for points on a circle)."""
    p = points[np.all(np.isfinite(points), axis=1)]
    A = np.column_stack([2 * p, np.ones(len(p))])
    (a, b, c), *_ = np.linalg.lstsq(A, np.sum(p * p, axis=1), rcond=None)
    return np.array([a, b]), np.sqrt(c + a * a + b * b)


def path_length(points):
    return float(np.sum(np.hypot(*np.diff(points, axis=0).T)))


# -- draw_grasp: Figure 1 ----------------------------------------------------------
@pytest.mark.parametrize("grasp", GRASPS)
def test_each_fingertip_touches_the_object_arc_at_the_contact(grasp, figures):
    fig = drawing.draw_grasp(grasp)
    figures.append(fig)
    drawn = by_gid(fig.axes[0])
    for i, j, finger in grasp.fingers:
        name = drawing.finger_name(grasp, i, j)
        kc, kf = float(finger.curvature), float(finger.finger_curvature)
        arc_centre, arc_radius = fit_circle(drawn[f"object_arc:{name}"])
        tip_centre, tip_radius = fit_circle(drawn[f"fingertip:{name}"])
        contact = drawn[f"contact:{name}"][0]
        assert arc_radius == pytest.approx(MM / abs(kc), rel=1e-9)
        assert tip_radius == pytest.approx(MM / abs(kf), rel=1e-9)
        # tangent: centre distance |1/kc + 1/kf| (= 1/kappa~), the contact point on both circles
        assert np.hypot(*(tip_centre - arc_centre)) == pytest.approx(MM * abs(1 / kc + 1 / kf), rel=1e-9)
        assert np.hypot(*(contact - arc_centre)) == pytest.approx(MM / abs(kc), rel=1e-9)
        assert np.hypot(*(contact - tip_centre)) == pytest.approx(MM / abs(kf), rel=1e-9)
        # and where the paper's frames put it: Sigma_cij at coi p_cij - coi c_coi, contact 1/kc along n
        frame = finger_frame(grasp, i, finger)
        sigma_c = (frame.co_p_c - frame.obj.co_c_co) * MM
        assert_allclose(arc_centre, sigma_c, rtol=1e-5, atol=1e-9 * MM)
        assert_allclose(contact, sigma_c + frame.co_R_c[:, 0] * MM / kc, rtol=1e-5, atol=1e-9 * MM)
        assert_allclose(drawn[f"frame:c{name}:x"][0], sigma_c, rtol=1e-5, atol=1e-9)
        assert_allclose(drawn[f"frame:f{name}:x"][0], sigma_c + frame.co_R_c @ frame.c_p_f * MM, rtol=1e-5, atol=1e-9)
        # the spring starts at the fingertip (its centre when convex) and runs out along the normal
        spring = drawn[f"spring:{name}"]
        out = spring[np.isfinite(spring[:, 0])] - contact
        assert np.all(out @ frame.co_R_c[:, 0] >= -1e-9)


@pytest.mark.parametrize("grasp", GRASPS)
def test_the_objects_touch_at_the_origin_of_sigma_c(grasp, figures):
    fig = drawing.draw_grasp(grasp)
    figures.append(fig)
    drawn = by_gid(fig.axes[0])
    k1, k2 = (float(o.contact.curvature) for o in grasp.objects)
    (c1, r1), (c2, r2) = fit_circle(drawn["object_arc:1"]), fit_circle(drawn["object_arc:2"])
    assert r1 == pytest.approx(MM / abs(k1), rel=1e-9) and r2 == pytest.approx(MM / abs(k2), rel=1e-9)
    assert_allclose(c1, [-MM / k1, 0.0], rtol=1e-5, atol=1e-9)
    assert_allclose(c2, [MM / k2, 0.0], rtol=1e-5, atol=1e-9)
    for arc in (drawn["object_arc:1"], drawn["object_arc:2"]):
        assert np.min(np.hypot(*arc.T)) < 1e-9  # both arcs pass through the origin
    assert_allclose(drawn["contact:objects"], 0.0, rtol=1e-5, atol=1e-8)
    assert_allclose(drawn["frame:c:x"], [[0.0, 0.0], [MM * drawing._scene_size(grasp), 0.0]], rtol=1e-5, atol=1e-8)
    assert_allclose(drawn["frame:co1:x"][0], c1, rtol=1e-5, atol=1e-8)
    assert_allclose(drawn["frame:co2:x"][0], c2, rtol=1e-5, atol=1e-8)


@pytest.mark.parametrize("grasp", GRASPS)
def test_sigma_oi_keeps_its_distances_to_the_object_contacts(grasp, figures):
    """Sigma_oi is placed by a rigid map: its distance to every contact is |oi c| of the grasp."""
    fig = drawing.draw_grasp(grasp)
    figures.append(fig)
    drawn = by_gid(fig.axes[0])
    for i, obj in enumerate(grasp.objects):
        origin, x_tip = drawn[f"frame:o{i + 1}:x"]
        y_tip = drawn[f"frame:o{i + 1}:y"][1]
        assert np.hypot(*origin) == pytest.approx(MM * np.hypot(*obj.contact.position), rel=1e-9, abs=1e-9)
        for j, finger in enumerate(obj.fingers):
            contact = drawn[f"contact:{drawing.finger_name(grasp, i, j)}"][0]
            assert np.hypot(*(contact - origin)) == pytest.approx(MM * np.hypot(*finger.position), rel=1e-9)
        # written with the drawn axes of Sigma_oi, the object's normal at the contact between the
        # objects points along +x (object 1) or -x (object 2): Sigma_c's x axis runs from 1 to 2, eq (2)
        axes = np.column_stack([x_tip - origin, y_tip - origin]) / np.hypot(*(x_tip - origin))
        assert_allclose(axes.T @ axes, np.eye(2), rtol=1e-5, atol=1e-9)
        assert_allclose(axes @ obj.contact.normal, [1.0 if i == 0 else -1.0, 0.0], rtol=1e-5, atol=1e-9)


def test_example_frames_and_virtual_circles_are_those_of_eqs_31_to_33(figures):
    fig = drawing.example_drawing(2, 30.0)
    figures.append(fig)
    ax = fig.axes[0]
    drawn = by_gid(ax)
    assert_allclose(drawn["frame:o1:x"][0], [-20.0, 0.0], rtol=1e-5, atol=1e-8)
    assert_allclose(drawn["frame:o2:x"][0], [20.0, 0.0], rtol=1e-5, atol=1e-8)
    assert_allclose(drawn["frame:co1:x"][0], [-MM / 30, 0.0], rtol=1e-5, atol=1e-8)
    assert_allclose(drawn["frame:co2:x"][0], [MM / 30, 0], rtol=1e-5, atol=1e-8)
    for i, names in ((1, ("11", "12")), (2, ("23", "24"))):
        centre, radius = fit_circle(drawn[f"virtual_circle:{i}"])
        assert_allclose(centre, drawn[f"frame:o{i}:x"][0], rtol=1e-5, atol=1e-8)
        assert radius == pytest.approx(20.0)
        for name in names:
            assert np.hypot(*(drawn[f"contact:{name}"][0] - centre)) == pytest.approx(20.0)
    assert_allclose(drawn["contact:11"][0], [-20.0 + 20 * np.cos(2 * np.pi / 3), 20 * np.sin(2 * np.pi / 3)],
                    rtol=1e-5, atol=1e-8)
    labels = {t.get_text() for t in ax.texts}
    expected = {"c", "co1", "co2", "o1", "o2"} | {f"{k}{n}" for k in "cf" for n in ("11", "12", "23", "24")}
    assert {rf"$\Sigma_{{{name}}}$" for name in expected} <= labels
    legend = [t.get_text() for t in ax.get_legend().get_texts()]
    assert "fingertip, rolling (with friction)" in legend and "fingertip, sliding (frictionless)" in legend
    # case 2: fingers 11 and 24 roll, 12 and 23 slide (Table 1), told apart by the fingertip's colour
    fill = {p.get_gid().split(":")[1]: p.get_facecolor() for p in ax.patches if p.get_gid().startswith("fingertip:")}
    assert fill["11"] == fill["24"] != fill["12"] == fill["23"]
    assert "case 2" in ax.get_title() and "to scale" in ax.get_title()


def test_example_without_sliding_fingers_has_no_sliding_legend(figures):
    fig = drawing.example_drawing(3, 30.0)
    figures.append(fig)
    legend = [t.get_text() for t in fig.axes[0].get_legend().get_texts()]
    assert "fingertip, rolling (with friction)" in legend and "fingertip, sliding (frictionless)" not in legend


def test_draw_grasp_draws_into_a_given_axes_and_can_leave_out_the_frames(figures):
    fig, ax = plt.subplots()
    figures.append(fig)
    assert drawing.draw_grasp(paper.example_grasp(1, 30.0), ax=ax, frames=False) is fig
    assert not [t for t in ax.texts if t.get_text().startswith(r"$\Sigma")]
    assert len([g for g in by_gid(ax) if g.startswith("fingertip:")]) == 4


def test_draw_grasp_refuses_a_batch():
    with pytest.raises(GraspError, match="single grasp"):
        drawing.draw_grasp(paper.example_grasp(1, np.array([30.0, 40.0])))


# -- motions_drawing: Figure 2 -------------------------------------------------------
def before_after(ax):
    drawn = by_gid(ax)
    names = [g.split(":", 1)[1] for g in drawn if g.startswith("before:")]
    assert len(names) == 10  # 5 shapes x 2 objects
    return {name: (drawn[f"before:{name}"], drawn[f"after:{name}"]) for name in names}


@pytest.mark.parametrize("k, shift", [(0, (4.0, 0.0)), (1, (0.0, 4.0))])
def test_alpha_1_and_2_shift_every_point_of_both_objects(k, shift, figures):
    fig = drawing.motions_drawing()
    figures.append(fig)
    for before, after in before_after(fig.axes[k]).values():
        assert_allclose(after - before, np.broadcast_to(shift, before.shape), rtol=1e-5, atol=1e-9)


def test_alpha_3_turns_both_objects_about_sigma_c(figures):
    fig = drawing.motions_drawing()
    figures.append(fig)
    for before, after in before_after(fig.axes[2]).values():
        assert_allclose(after, before @ rot(0.3).T, rtol=1e-5, atol=1e-9)


@pytest.mark.parametrize("k", [3, 4])
def test_alpha_4_and_5_turn_one_object_about_its_contact_circle_centre(k, figures):
    fig = drawing.motions_drawing(kappa_co=30.0)
    figures.append(fig)
    moving, still = (1, 2) if k == 3 else (2, 1)
    shapes = before_after(fig.axes[k])
    for name, (before, after) in shapes.items():
        if name.startswith(f"{still}:"):
            assert_allclose(after, before, rtol=1e-5, atol=1e-8)  # the other object did not move
    centre = shapes[f"{moving}:centre"][0][0]
    assert_allclose(shapes[f"{moving}:centre"][1][0], centre, rtol=1e-5, atol=1e-8)  # Sigma_coi stays
    assert_allclose(centre, [(-1 if moving == 1 else 1) * MM / 30.0, 0.0], rtol=1e-5, atol=1e-8)
    turn = 30.0 * 0.008  # delta zeta = kappa_co alpha_4 (6.b)
    for name, (before, after) in shapes.items():
        if name.startswith(f"{moving}:"):
            assert_allclose(after - centre, (before - centre) @ rot(turn).T, rtol=1e-5, atol=1e-9)
    marker_before, marker_after = shapes[f"{moving}:marker"]
    assert not np.allclose(marker_before, marker_after)  # the turn is visible


def test_motions_take_other_amounts_and_refuse_a_wrong_count(figures):
    fig = drawing.motions_drawing(amounts=[0.001, 0.0, 0.0, 0.0, 0.0])
    figures.append(fig)
    for before, after in before_after(fig.axes[0]).values():
        assert_allclose(after - before, np.broadcast_to((1.0, 0.0), before.shape), rtol=1e-5, atol=1e-8)
    assert "1 mm" in fig.axes[0].get_title()
    with pytest.raises(UsageError, match="alpha_1"):
        drawing.motions_drawing(amounts=[0.001, 0.0])


# -- finger_shift_drawing: Figure 3 ------------------------------------------------------
def angle_between(u, v):
    return float(np.arctan2(u[0] * v[1] - u[1] * v[0], u @ v))


@pytest.mark.parametrize("kappa_co, zeta", [(30.0, 0.5), (45.0, -0.3)])
def test_finger_shift_draws_the_beta_of_eq_21_and_of_eq_17a(kappa_co, zeta, figures):
    fig = drawing.finger_shift_drawing(kappa_co=kappa_co, zeta=zeta)
    figures.append(fig)
    rolling_ax, sliding_ax = (ax for ax in fig.axes if ax.get_title()[:3] in ("(a)", "(b)"))
    for ax, case in ((rolling_ax, 3), (sliding_ax, 1)):
        grasp = paper.example_grasp(case, kappa_co)
        finger = grasp.objects[0].fingers[0]
        frame = finger_frame(grasp, 0, finger)
        alpha = drawing.turn_about_finger_centre(zeta, frame)
        expected = displacement.rolling_beta(alpha, frame) if finger.friction else energy.sliding_beta(alpha, frame)
        drawn = by_gid(ax)
        centre = drawn["sigma_c11"][0]
        tip0, tip1 = drawn["before:tip_centre"][0], drawn["after:tip_centre"][0]
        # Sigma_c11 did not move
        assert_allclose(centre, fit_circle(drawn["before:object_circle"])[0], rtol=1e-5, atol=1e-8)
        beta = angle_between(tip0 - centre, tip1 - centre)
        assert beta == pytest.approx(float(expected), abs=1e-9)
        assert np.hypot(*(tip1 - centre)) == pytest.approx(MM / float(frame.kappa_t))  # eq (13): 1/kappa~
        arc = drawn["angle:beta"]
        assert angle_between(arc[0] - centre, arc[-1] - centre) == pytest.approx(beta, abs=1e-9)
        mark0, mark1 = drawn["before:mark"], drawn["after:mark"]
        assert angle_between(mark0[1] - centre, mark1[1] - centre) == pytest.approx(zeta)  # the object turned
        assert f"{round(float(expected), 3) + 0.0:.3f} rad" in ax.get_title()
    # rolling: beta = kappa~ zeta / kappa_c, and the arcs rolled on the object and on the fingertip are equal
    kt = 1 / (1 / 50.0 + 1 / 200.0)
    drawn = by_gid(rolling_ax)
    assert angle_between(drawn["before:tip_centre"][0] - drawn["sigma_c11"][0],
                         drawn["after:tip_centre"][0] - drawn["sigma_c11"][0]) == pytest.approx(kt / 50.0 * zeta)
    assert path_length(drawn["arc:object"]) == pytest.approx(path_length(drawn["arc:fingertip"]), rel=1e-3)
    # sliding: the turn about Sigma_c11 leaves the frictionless fingertip where it was (beta = 0)
    drawn = by_gid(sliding_ax)
    assert_allclose(drawn["before:tip_centre"], drawn["after:tip_centre"], rtol=1e-5, atol=1e-9)


@pytest.mark.parametrize("grasp", random_grasps(4, seed=5))
def test_turn_about_finger_centre_keeps_sigma_cij_and_turns_by_zeta(grasp):
    for i, _, finger in grasp.fingers:
        frame = finger_frame(grasp, i, finger)
        dx, dzeta = displacement.finger_contact_displacement(drawing.turn_about_finger_centre(0.4, frame), frame)
        assert_allclose(dx, 0.0, rtol=1e-5, atol=1e-15)
        assert dzeta == pytest.approx(0.4)


# -- all drawings: the look --------------------------------------------------------------
@pytest.mark.parametrize("make", [
    lambda: drawing.example_drawing(),
    lambda: drawing.draw_grasp(random_grasps(1, seed=2)[0]),
    lambda: drawing.motions_drawing(),
    lambda: drawing.finger_shift_drawing(),
], ids=["example", "random grasp", "motions", "finger shift"])
def test_drawings_are_white_to_scale_labelled_in_mm_and_have_a_legend(make, figures, tmp_path):
    fig = make()
    figures.append(fig)
    assert to_rgba(fig.get_facecolor()) == to_rgba("white")
    plotted = [ax for ax in fig.axes if ax.get_lines()]
    assert plotted
    for ax in plotted:
        assert to_rgba(ax.get_facecolor()) == to_rgba("white")
        assert ax.get_aspect() == 1.0
        assert "(mm)" in ax.get_xlabel() and "(mm)" in ax.get_ylabel()
    legends = [ax.get_legend() for ax in fig.axes if ax.get_legend() is not None]
    assert legends and max(len(leg.get_texts()) for leg in legends) >= 3
    width, height = fig.get_size_inches()
    assert 9.0 <= width <= 11.0 and 4.0 <= height <= 6.5
    fig.savefig(tmp_path / "drawing.png", dpi=60)
    assert (tmp_path / "drawing.png").stat().st_size > 10_000


@pytest.mark.parametrize("kappa_co", [20.0, 30.0, 50.0, 80.0])
def test_frame_labels_of_the_example_do_not_overlap(kappa_co, figures):
    fig = drawing.example_drawing(2, kappa_co)
    figures.append(fig)
    fig.canvas.draw()
    boxes = [t.get_window_extent() for t in fig.axes[0].texts if (t.get_gid() or "").startswith("label:")]
    assert len(boxes) == 13
    assert not [(a, b) for a in range(13) for b in range(a + 1, 13) if boxes[a].overlaps(boxes[b])]


# -- hand_drawing: Figure 1 ------------------------------------------------------------
@pytest.mark.parametrize("case, kappa_co", [(2, 30.0), (1, 45.0), (6, 80.0)])
def test_the_hands_fingers_hold_the_springs_and_stay_clear_of_the_objects(case, kappa_co, figures):
    fig = drawing.hand_drawing(case, kappa_co)
    figures.append(fig)
    ax = fig.axes[0]
    drawn = by_gid(ax)
    palm = drawn["palm"]
    top = palm[:, 1].max()
    grasp = paper.example_grasp(case, kappa_co)
    centres = [drawn["frame:o1:x"][0], drawn["frame:o2:x"][0]]
    for i, j, _ in grasp.fingers:
        name = drawing.finger_name(grasp, i, j)
        chain = drawn[f"finger_links:{name}"]  # palm -> knuckle -> the spring's far end
        spring = drawn[f"spring:{name}"]
        coil_end = spring[np.nonzero(np.isnan(spring[:, 0]))[0][0] - 1]
        assert_allclose(chain[-1], coil_end, rtol=1e-5, atol=1e-9)
        assert chain[0][1] == pytest.approx(top) and palm[:, 0].min() < chain[0][0] < palm[:, 0].max()
        first, second = np.hypot(*(chain[1] - chain[0])), np.hypot(*(chain[2] - chain[1]))
        assert first == pytest.approx(second, rel=1e-9) and chain[1][1] > top  # equal links, knuckle above the palm
        along = np.vstack([np.linspace(a, b, 50) for a, b in zip(chain[:-1], chain[1:], strict=True)])
        for c in centres:  # the links never enter an object (each lies within its virtual circle, r = 20 mm)
            assert np.min(np.hypot(*(along - c).T)) > 20.0
    labels = {t.get_text() for t in ax.texts}
    assert r"$\Sigma_{b}$" in labels and "Figure 1" in ax.get_title()


@pytest.mark.parametrize("make", [lambda: drawing.hand_drawing(2, 30.0), lambda: drawing.hand_drawing(5, 60.0),
                                  lambda: drawing.example_drawing(3, 45.0),
                                  lambda: drawing.draw_grasp(random_grasps(1, seed=2)[0])],
                         ids=["hand case 2", "hand case 5", "example case 3", "random grasp"])
def test_frame_labels_do_not_overlap_each_other_as_plotted(make, figures):
    fig = make()
    figures.append(fig)
    fig.canvas.draw()
    texts = [t for t in fig.axes[0].texts if (t.get_gid() or "").startswith("label:")]
    boxes = [t.get_window_extent() for t in texts]
    assert len(boxes) >= 5
    clash = [(texts[a].get_text(), texts[b].get_text()) for a in range(len(boxes)) for b in range(a + 1, len(boxes))
             if boxes[a].overlaps(boxes[b])]
    assert not clash
