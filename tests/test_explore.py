"""The explorable companions (graspstab.book.explore): their precomputed values and drawings, checked apart from them.

The browser side (the slider moved by keyboard on the built page) is tests/test_explore_page.py.
"""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest
from numpy.testing import assert_allclose

from graspstab import paper
from graspstab.book import drawing, explore
from graspstab.core.hessians import hessian
from graspstab.errors import UsageError


def test_importing_graspstab_and_the_explore_module_does_not_import_bokeh():
    code = ("import sys, graspstab, graspstab.book.drawing, graspstab.book.explore; "
            "assert 'bokeh' not in sys.modules, 'bokeh imported'")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr[-2000:]


@pytest.mark.parametrize("case", [1, 4])
def test_readout_eigenvalues_are_those_of_the_hessian_and_the_verdict_its_positive_definiteness(case):
    """Each printed line holds, as a set, the eigenvalues of eigvalsh(H) at that kappa_co (5 digits) and says
    stable exactly when the smallest is positive."""
    data = explore.explorer_data(case)
    for kappa in (5.0, 45.0, 49.75, 52.0, 75.0):
        t = int(np.argmin(np.abs(data["kappa_co"] - kappa)))
        line = data["readout"][t]
        assert line.startswith(f"kappa_co = {kappa:.2f} 1/m;")
        printed = np.array([float(x.split(": ")[1]) for x in line.split("eigenvalues ")[1].split(";")[0].split(", ")])
        lam = np.linalg.eigvalsh(hessian(paper.example_grasp(case, kappa)))
        assert_allclose(np.sort(printed), lam, rtol=1e-4, atol=1e-9 * np.max(np.abs(lam)))
        assert ("verdict: stable;" in line) == bool(lam[0] > 1e-9 * np.max(np.abs(lam)))


def test_case_1_turns_unstable_through_kappa_co_50_in_the_readout():
    lines = explore.explorer_numbers(1, (45.0, 49.75, 52.0)).splitlines()
    assert ["verdict: stable;" in x for x in lines] == [True, True, False]


@pytest.mark.parametrize("case", [1, 3, 5])
def test_displaced_fingertips_stay_in_contact_with_their_objects(case):
    """After the mode's finite motion each fingertip circle still touches its object's circle of curvature there:
    the distance between the moved centres is 1/kappa_c + 1/kappa_f (rolling and sliding fingertips alike)."""
    g = paper.example_grasp(case, 40.0)
    vector = np.linalg.eigh(hessian(g))[1][:, 0]
    parts = explore.grasp_parts(g)
    m, _ = explore.mode_motion(g, vector, parts)
    k = 0
    for i, obj in enumerate(g.objects):
        pose = drawing.object_pose(g, i)
        for finger in obj.fingers:
            geo = drawing.finger_geometry(pose, finger)
            centre = explore._turned(geo.centre[None], m.centres[i], m.shifts[i], m.turns[i])[0]
            tip = geo.tip_centre + m.tip_shifts[k]
            assert_allclose(np.hypot(*(tip - centre)), 1 / geo.kappa_c + 1 / geo.kappa_f, rtol=1e-9)
            k += 1


def test_the_objects_move_as_drawing_moved_moves_them():
    """The rigid motion the page applies (turn about Sigma_coi, then shift) is eq (6) as drawing.moved applies it."""
    assert paper.CASES[5].objects  # friction between the objects: epsilon of eq (28), alpha_5 = -alpha_4
    g = paper.example_grasp(5, 60.0)
    eps = np.array([0.001, -0.002, 0.05, 0.003])
    parts = explore.grasp_parts(g)
    moved = explore.displaced(parts, explore.motion(g, eps))
    from graspstab.exact.displacement import alpha_from_epsilon

    alpha = alpha_from_epsilon(eps, True)
    for i in range(2):
        pose = drawing.object_pose(g, i)
        for name, line in parts.objects[i].items():
            assert_allclose(moved.objects[i][name], drawing.moved(pose, alpha, line), atol=1e-15, err_msg=name)


def test_the_mode_is_drawn_with_the_stated_amplitude():
    g = paper.example_grasp(1, 52.0)
    parts = explore.grasp_parts(g)
    vector = np.linalg.eigh(hessian(g))[1][:, 0]
    m, s = explore.mode_motion(g, vector, parts)
    assert s > 0
    assert_allclose(explore.largest_shift(parts, m), explore.MODE_AMPLITUDE, rtol=0.02)


def test_map_readout_numbers_are_the_smallest_eigenvalue_of_the_example_at_that_cell():
    for line, (kappa, phi) in zip(explore.map_numbers(2).splitlines(), ((30.0, 0.9), (70.0, 0.9)), strict=True):
        lam = np.linalg.eigvalsh(hessian(paper.example_grasp(2, kappa, phi=phi)))[0]
        value = float(line.split("lambda_min ")[1].split(",")[0])
        assert_allclose(value, lam, rtol=1e-4)
        assert line.endswith("unstable" if lam < 0 else "stable")


def test_bad_case_and_bad_axis_are_usage_errors():
    with pytest.raises(UsageError, match="case"):
        explore.explorer_data(7)
    with pytest.raises(UsageError, match="kappa_co"):
        explore.explorer_data(1, [10.0, 5.0])
    with pytest.raises(UsageError, match="KAPPA_CO"):
        explore.explorer_numbers(1, (50.1,))


def test_page_html_names_the_figure_and_loads_bokeh_from_the_site_only():
    e = explore.map_readout(2)
    html = explore.page_html(e)
    assert 'role="figure"' in html and 'aria-label="Stability map of case 2' in html
    assert "http" not in html.split('<script type="application/json"')[0]
    assert "_static/bokeh/" in html and "cdn" not in html.lower()
