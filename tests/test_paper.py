"""Section 5: the example of eqs (31)-(35), Table 1, the statements about Figures 5-10."""

import matplotlib
import numpy as np
import pytest

import graspstab as gs
from graspstab import paper
from graspstab.paper import figures

matplotlib.use("Agg")

KAPPA = np.linspace(1.0, 100.0, 397)

# Table 1 as printed in the paper (typed from the paper, not from the code).
PAPER_TABLE1 = [
    (1, "w/o", "w/o", "w/o", "w/o", "w/o", "H11^fs + H12^fs + H23^fs + H24^fs", 5),
    (2, "w/o", "w/", "w/o", "w/o", "w/", "H11^fr + H12^fs + H23^fs + H24^fr", 6),
    (3, "w/o", "w/", "w/", "w/", "w/", "H11^fr + H12^fr + H23^fr + H24^fr", 7),
    (4, "w/", "w/o", "w/o", "w/o", "w/o", "A(H11^fs + H12^fs + H23^fs + H24^fs)A^T", 8),
    (5, "w/", "w/", "w/o", "w/o", "w/", "A(H11^fr + H12^fs + H23^fs + H24^fr)A^T", 9),
    (6, "w/", "w/", "w/", "w/", "w/", "A(H11^fr + H12^fr + H23^fr + H24^fr)A^T", 10),
]


def test_table1_matches_the_paper():
    t = paper.table1()
    assert list(t.columns) == ["Case", "between two objects", "Finger 1", "Finger 2", "Finger 3",
                               "Finger 4", "Hessian of the grasp", "Figure No."]
    assert [tuple(r) for r in t.itertuples(index=False)] == PAPER_TABLE1


def test_example_geometry_is_eqs_31_to_35():
    g = paper.example_grasp(1, 30.0)
    o1, o2 = g.objects
    assert o1.contact.position.tolist() == [0.02, 0.0] and o2.contact.position.tolist() == [-0.02, 0.0]
    phis = [np.pi - np.pi / 3, np.pi + np.pi / 3, np.pi / 3, -np.pi / 3]
    for (_, _, f), phi in zip(g.fingers, phis, strict=True):
        assert np.allclose(f.position, 0.02 * np.array([np.cos(phi), np.sin(phi)]), atol=1e-16)
        assert f.finger_curvature == 200.0 and f.stiffness.tolist() == [500.0, 500.0]
        assert f.force.tolist() == [3.0, 0.0]
        assert f.curvature == pytest.approx(50.0)  # the reading of the lost Figure 4: the circle r


def test_case_sizes_are_five_then_four():
    for case in paper.CASES:
        assert paper.sweep(case, KAPPA).shape == (KAPPA.size, 5 if case <= 3 else 4)


@pytest.mark.parametrize("case", [1, 2, 4, 5])
def test_cases_with_a_sliding_finger_lose_stability_near_kappa_co_50(case):
    k = paper.critical_curvature(case)
    assert k is not None and 45.0 < k < 60.0  # "around kappa_co > 50"
    lam = paper.smallest_eigenvalue(case, KAPPA)
    assert np.all(lam[KAPPA < k - 1e-6] > 0) and np.all(lam[KAPPA > k + 1e-6] < 0)


@pytest.mark.parametrize("case", [3, 6])
def test_cases_with_all_fingers_rolling_stay_stable_over_the_plotted_range(case):
    assert paper.critical_curvature(case) is None
    assert np.all(gs.is_stable(paper.example_grasp(case, KAPPA)))


@pytest.mark.parametrize("without, with_", [(1, 4), (2, 5), (3, 6)])
def test_friction_between_the_objects_never_lowers_the_smallest_eigenvalue(without, with_):
    """Section 5's comparison, at equal kappa_co wherever the grasp without friction is stable.

    On a fine axis: the two curves touch at isolated kappa_co (cases 2/5 near 29.9, 3/6 near
    25.9), where the softest motion of the sliding pair happens to be a rolling one.
    """
    kappa = np.linspace(1.0, 100.0, 20001)
    k = paper.critical_curvature(without) or kappa[-1]
    stable = kappa[kappa < k]
    lam_without, lam_with = paper.smallest_eigenvalue(without, stable), paper.smallest_eigenvalue(with_, stable)
    assert np.all(lam_with >= lam_without - 1e-9 * np.abs(lam_without))
    assert np.mean(lam_with > lam_without + 1e-6) > 0.99  # strictly higher almost everywhere


def test_rolling_objects_never_lower_a_positive_smallest_eigenvalue_on_random_grasps():
    """Why: A A^T = diag(1, 1, 1, 2) >= I, so v.(A H A^T).v = w.H.w >= lambda_min(H) |w|^2 >= lambda_min(H)
    for a unit v, w = A^T v, whenever lambda_min(H) >= 0 (an argument, checked here numerically)."""
    from graspstab.core.model import Grasp
    from graspstab.verification.random_grasps import random_grasps

    seen = 0
    for g in random_grasps(300, seed=99):
        lam_os = gs.eigenvalues(Grasp(g.objects, False))[0]
        lam_or = gs.eigenvalues(Grasp(g.objects, True))[0]
        if lam_os >= 0:
            seen += 1
            assert lam_or >= lam_os * (1 - 1e-9)
    assert seen >= 5


def test_all_fingers_sliding_loses_stability_exactly_at_one_over_r():
    """Independent of the code: at kappa_co = 1/r the object may spin about its own centre under
    frictionless fingers pressing radially, a motion that costs no energy."""
    assert paper.critical_curvature(1) == pytest.approx(50.0, abs=1e-9)
    assert paper.critical_curvature(4) == pytest.approx(50.0, abs=1e-9)
    assert paper.critical_curvature(1, r=0.025) == pytest.approx(40.0, abs=1e-9)


def test_critical_curvature_is_a_zero_to_1e_9():
    for case in (2, 5):
        k = paper.critical_curvature(case)
        assert paper.smallest_eigenvalue(case, k - 1e-8) > 0 > paper.smallest_eigenvalue(case, k + 1e-8)


def test_critical_curvature_edges():
    assert paper.critical_curvature(1, lo=60.0, hi=90.0) == 60.0  # already unstable at lo
    assert paper.critical_curvature(3, lo=1.0, hi=200.0) == pytest.approx(100.5747, abs=1e-3)
    with pytest.raises(ValueError, match="lo < hi"):
        paper.critical_curvature(1, lo=5.0, hi=2.0)


def test_case_6_smallest_eigenvalue_does_not_depend_on_kappa_co():
    lam = paper.smallest_eigenvalue(6, KAPPA)
    assert np.ptp(lam) < 1e-9 * lam[0]


def test_overrides_change_the_example():
    base = gs.eigenvalues(paper.example_grasp(2, 30.0))
    for name, value in [("r", 0.03), ("phi", 1.2), ("kappa_f", 150.0), ("k", 800.0),
                        ("f_x", 2.0), ("kappa_c", 40.0)]:
        assert not np.allclose(gs.eigenvalues(paper.example_grasp(2, 30.0, **{name: value})), base)
    with pytest.raises(ValueError, match="not a parameter"):
        paper.example_grasp(2, 30.0, mu=0.3)
    with pytest.raises(ValueError, match="case"):
        paper.example_grasp(7, 30.0)


def test_sweep_is_one_batched_call_equal_to_a_loop():
    batched = paper.sweep(2, KAPPA[::40])
    looped = np.array([gs.eigenvalues(paper.example_grasp(2, k)) for k in KAPPA[::40]])
    assert np.allclose(batched, looped, rtol=1e-12, atol=1e-12)


def test_batches_of_two_parameters_broadcast():
    g = paper.example_grasp(5, KAPPA[:, None], phi=np.linspace(0.3, 1.5, 7), f_x=2.5)
    assert gs.eigenvalues(g).shape == (KAPPA.size, 7, 4)
    one = g.item((10, 3))
    assert np.allclose(gs.eigenvalues(one), gs.eigenvalues(g)[10, 3])


@pytest.mark.parametrize("case", sorted(paper.CASES))
def test_eigenvalue_figure_has_both_panels(case):
    import matplotlib.pyplot as plt

    fig = figures.eigenvalue_figure(case)
    a, b = fig.axes
    n = 5 if case <= 3 else 4
    assert len([ln for ln in a.get_lines() if ln.get_label().startswith("$\\lambda")]) == n
    assert "kappa" in a.get_xlabel() and "1/m" in a.get_xlabel() and a.get_ylabel()
    assert b.get_legend() is not None
    lo, hi = b.get_ylim()
    assert lo == -hi and hi < 0.2 * max(a.get_ylim())  # magnified around zero
    assert fig.get_facecolor()[:3] == (1.0, 1.0, 1.0) and a.get_facecolor()[:3] == (1.0, 1.0, 1.0)
    assert f"Figure {paper.CASES[case].figure}" in fig.texts[0].get_text()
    plt.close(fig)


@pytest.mark.parametrize("case", sorted(paper.CASES))
def test_batches_of_any_rank_broadcast_like_a_loop(case):
    """A scalar kappa_co with an array phi, and arrays on different axes, give what a loop gives."""
    phi, kappa, fx = np.linspace(1.0, 1.2, 3), np.linspace(10.0, 90.0, 4), np.linspace(1.0, 5.0, 2)
    one = gs.eigenvalues(paper.example_grasp(case, 30.0, phi=phi))
    assert np.allclose(one, [gs.eigenvalues(paper.example_grasp(case, 30.0, phi=p)) for p in phi], rtol=1e-12)
    two = gs.hessian(paper.example_grasp(case, kappa[None, :], f_x=fx[:, None]))
    loop = [[gs.hessian(paper.example_grasp(case, k, f_x=f)) for k in kappa] for f in fx]
    assert two.shape == (2, 4) + two.shape[-2:] and np.allclose(two, loop, rtol=1e-12, atol=1e-12)
