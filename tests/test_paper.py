"""Section 5: the example of eqs (31)-(35), Table 1, the statements about Figures 5-10."""

import matplotlib
import numpy as np
import pytest

import graspstab as gs
from graspstab import errors as gs_errors
from graspstab import paper
from graspstab.paper import claims, figures

matplotlib.use("Agg")

KAPPA = paper.KAPPA_CO  # the axis of Figures 5-10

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


def test_section5_claims_hold_except_the_comparison_past_the_critical_curvature():
    found = claims.section5_claims()
    verdicts = {c.statement.split(" (")[0][:40]: c.held for c in found}
    assert [c.held for c in found] == [True, True, True, True, False, True], verdicts
    comparison = found[4]
    assert "more stable" in comparison.statement and comparison.partly.startswith("below each critical")
    assert str(comparison).startswith("[FAILS as stated; holds below each critical kappa_co")
    assert all(len(line) <= claims.WIDTH for c in found for line in str(c).splitlines())


@pytest.mark.parametrize("case", claims.UNSTABLE_CASES)
def test_cases_with_a_sliding_finger_lose_stability_near_kappa_co_50(case):
    """The claim's reading of "around kappa_co > 50" (claims.AROUND_50), and a sign change at the critical value."""
    lo, hi = claims.AROUND_50
    k = paper.critical_curvature(case, float(KAPPA[0]), float(KAPPA[-1]))
    assert k is not None and lo < k < hi
    lam = paper.smallest_eigenvalue(case, KAPPA)
    assert np.all(lam[KAPPA < k - 1e-6] > 0) and np.all(lam[KAPPA > k + 1e-6] < 0)


@pytest.mark.parametrize("case", [3, 6])
def test_cases_with_all_fingers_rolling_stay_stable_over_the_plotted_range(case):
    assert paper.critical_curvature(case, float(KAPPA[0]), float(KAPPA[-1])) is None
    assert np.all(gs.is_stable(paper.example_grasp(case, KAPPA)))


@pytest.mark.parametrize("without, with_", claims.PAIRS)
def test_friction_between_the_objects_is_higher_below_the_critical_curvature_and_lower_past_it(without, with_):
    """Section 5's comparison as written, on the figures' axis: where it holds and where it stops."""
    p = claims.compare_pair(without, with_)
    below = p.stable_part
    assert np.all(p.higher[below])
    if p.critical is None:
        assert np.all(below)
    else:
        past = p.kappa > p.critical + 1e-6
        assert np.sum(past) > 150 and not np.any(p.higher[past])
        # the bound of the A A^T argument: lambda_min(A H A^T) >= 2 lambda_min(H) once lambda_min(H) < 0
        assert np.all(p.lam_with[past] >= 2 * p.lam_without[past] - 1e-9 * np.abs(p.lam_without[past]))


def test_rolling_objects_are_less_stable_past_the_critical_curvature_by_the_issues_numbers():
    """At kappa_co = 55 1/m: case 4 -32.7 against case 1 -16.4 (numbers typed from the issue)."""
    p = claims.compare_pair(1, 4)
    t = int(np.argmin(np.abs(p.kappa - 55.0)))
    assert p.kappa[t] == 55.0 and p.lam_with[t] == pytest.approx(-32.7, abs=0.05)
    assert p.lam_without[t] == pytest.approx(-16.4, abs=0.05)


@pytest.mark.parametrize("without, with_, where", [(2, 5, 29.88), (3, 6, 25.86)])
def test_the_smallest_eigenvalues_touch_where_the_softest_motion_is_the_common_turn(without, with_, where):
    close = claims.closest_approach(without, with_, 0.5, 53.0)
    assert close.kappa == pytest.approx(where, abs=0.01) and abs(close.gap) < 1e-6 and close.turn_share > 0.999


def test_the_finger_curvature_sweep_agrees_with_critical_curvature_and_the_issues_numbers():
    """kappa_c = 45 1/m gives 58.8 / 78.9 / 62.2 / 78.9 for cases 1, 2, 4, 5 (typed from the issue)."""
    sweep = claims.finger_curvature_sweep([45.0, 50.0, 55.0])
    assert sweep.loc[45.0, ["case 1", "case 2", "case 4", "case 5"]].tolist() == pytest.approx(
        [58.8, 78.9, 62.2, 78.9], abs=0.05)
    for kc in (45.0, 50.0):
        for case in claims.UNSTABLE_CASES:
            assert sweep.loc[kc, f"case {case}"] == pytest.approx(
                paper.critical_curvature(case, 0.5, 100.0, kappa_c=kc), abs=1e-4)
    assert sweep.loc[55.0, "case 1"] == 0.5 and np.isnan(sweep.loc[50.0, "case 3"])  # unstable from the start


def _picture_by_critical_curvature(kappa_c: float, window=(0.5, 100.0)) -> bool:
    """Section 5's picture at one reading, from paper.critical_curvature alone (not from the sweep)."""
    crit = {c: paper.critical_curvature(c, 0.5, 100.0, kappa_c=kappa_c) for c in paper.CASES}
    lo, hi = window
    return (all(crit[c] is not None and max(lo, 0.5) < crit[c] < hi for c in claims.UNSTABLE_CASES)
            and crit[3] is None and crit[6] is None)


@pytest.mark.parametrize("window", [None, claims.AROUND_50])
def test_the_papers_picture_holds_for_one_band_of_readings_whose_edges_critical_curvature_confirms(window):
    """The band the sweep reports is one band (no holes) around 1/r = 50, and at each of its edges the
    picture holds while one step of the sweep beyond it does not, by paper.critical_curvature."""
    sweep = claims.finger_curvature_sweep()
    picture = claims.papers_picture(sweep, window)
    lo, hi = claims.band(picture)
    assert lo < 50.0 < hi and picture[(picture.index >= lo) & (picture.index <= hi)].all()
    step = float(np.diff(claims.KAPPA_C_SWEEP)[0])
    inside = (0.5, 100.0) if window is None else window
    assert _picture_by_critical_curvature(lo, inside) and _picture_by_critical_curvature(hi, inside)
    assert not _picture_by_critical_curvature(lo - step, inside)
    assert not _picture_by_critical_curvature(hi + step, inside)


def test_rolling_objects_bound_the_smallest_eigenvalue_by_one_and_two_times_on_random_grasps():
    """Why the comparison turns: A A^T = diag(1, 1, 1, 2), so for a unit v, w = A^T v has 1 <= |w|^2 <= 2 and
    v.(A H A^T).v = w.H.w >= lambda_min(H) |w|^2: at least lambda_min(H) when it is >= 0, at least
    2 lambda_min(H) when it is < 0 (an argument, checked here numerically)."""
    from graspstab.core.model import Grasp
    from graspstab.verification.random_grasps import random_grasps

    seen = {True: 0, False: 0}
    for g in random_grasps(300, seed=99):
        lam_os = gs.eigenvalues(Grasp(g.objects, False))[0]
        lam_or = gs.eigenvalues(Grasp(g.objects, True))[0]
        seen[bool(lam_os >= 0)] += 1
        bound = lam_os if lam_os >= 0 else 2 * lam_os
        assert lam_or >= bound - 1e-9 * abs(lam_os)
    assert seen[True] >= 5 and seen[False] >= 5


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


def test_case_6_smallest_eigenvalue_does_not_depend_on_kappa_co_from_1():
    """From kappa_co = 1 1/m on; below about 0.7 1/m the branch proportional to kappa_co is smaller."""
    lam = paper.smallest_eigenvalue(6, KAPPA[KAPPA >= 1.0])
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
def test_eigenvalue_figure_has_both_panels_one_zoom_and_mathtext(case):
    import matplotlib.pyplot as plt

    fig = figures.eigenvalue_figure(case)
    a, b = fig.axes
    n = 5 if case <= 3 else 4
    assert len([ln for ln in a.get_lines() if (ln.get_gid() or "").startswith("branches:")]) == n
    assert "kappa" in a.get_xlabel() and "1/m" in a.get_xlabel() and "N/m" in a.get_ylabel()
    assert fig.legends and a.get_xlim()[0] <= 0.5 <= KAPPA[0]
    assert b.get_ylim() == (-figures.ZOOM, figures.ZOOM)  # the same window in all six figures
    assert fig.get_facecolor()[:3] == (1.0, 1.0, 1.0) and a.get_facecolor()[:3] == (1.0, 1.0, 1.0)
    title = fig.texts[0].get_text()
    assert f"Figure {paper.CASES[case].figure}" in title and "H^{f" in title and "^fs" not in title
    plt.close(fig)


@pytest.mark.parametrize("case", sorted(paper.CASES))
def test_panel_b_clips_no_dip_of_a_branch_near_zero(case):
    """Every interior minimum of a branch (a dip that comes back) above -100 lies inside panel (b)."""
    values = figures.branches(case).values
    for m in range(values.shape[1]):
        v, noise = values[:, m], 1e-9 * np.max(np.abs(values))
        dips = v[1:-1][(v[1:-1] < v[:-2] - noise) & (v[1:-1] < v[2:] - noise) & (v[1:-1] > -100)]
        assert np.all(np.abs(dips[dips < 100]) < figures.ZOOM), (case, m, dips)
    assert np.all(values.min(axis=1)[values.min(axis=1) > 0] < figures.ZOOM)  # stable cases' smallest ones show


def test_case_1s_dip_below_minus_4_is_inside_panel_b():
    v = figures.branches(1).values
    dipping = [m for m in range(5) if np.min(v[(KAPPA > 55) & (KAPPA < 65), m]) < -4 and v[-1, m] > -4]
    assert len(dipping) == 1 and -figures.ZOOM < np.min(v[:, dipping[0]]) < -4


def test_follow_branches_keeps_a_branch_through_a_crossing():
    """Two eigenvalues t and 1 - t cross at t = 0.5 (a sample): sorted they swap, followed they do not."""
    t = np.linspace(0.0, 1.0, 101)
    q, _ = np.linalg.qr(np.random.default_rng(1).normal(size=(3, 3)))
    H = np.einsum("ij,tj,kj->tik", q, np.stack([t, 1.0 - t, np.full_like(t, 5.0)], -1), q)
    found = figures.follow_branches(H)
    assert np.allclose(found.values, np.stack([t, 1.0 - t, np.full_like(t, 5.0)], -1), atol=1e-12)
    assert np.allclose(np.sort(found.values, axis=1), found.sorted, atol=0)
    assert not np.allclose(found.sorted[:, 0], t)  # the sorted reading turns at the crossing


def test_follow_branches_keeps_case_4s_constant_eigenvalue_one_branch_through_kappa_co_50():
    """Case 4's eigenvalue 0.41684 is constant; sorted it is first below 50 1/m and second above."""
    found = figures.branches(4)
    constant = [m for m in range(4) if np.ptp(found.values[:, m]) < 1e-9]
    assert len(constant) == 2 and found.values[0, constant[0]] == pytest.approx(0.41684, abs=1e-5)
    assert found.sorted[KAPPA < 49, 0] == pytest.approx(0.41684, abs=1e-5)
    assert found.sorted[KAPPA > 51, 1] == pytest.approx(0.41684, abs=1e-5)
    overlap = np.abs(np.einsum("tim,tim->tm", found.vectors[1:], found.vectors[:-1]))
    assert overlap.min() > 0.97  # each branch's eigenvector turns little from one sample to the next
    for case in paper.CASES:  # the branches hold the same eigenvalues as the sorted reading
        b = figures.branches(case)
        assert np.array_equal(np.sort(b.values, axis=1), b.sorted)


def test_the_sorted_reading_stays_available():
    import matplotlib.pyplot as plt

    fig = figures.eigenvalue_figure(4, reading="sorted")
    lines = [ln for ln in fig.axes[0].get_lines() if (ln.get_gid() or "").startswith("sorted:")]
    assert np.allclose(lines[0].get_ydata(), paper.smallest_eigenvalue(4, KAPPA), rtol=1e-12, atol=1e-12)
    plt.close(fig)
    with pytest.raises(gs_errors.UsageError, match="reading"):
        figures.eigenvalue_figure(4, reading="colours")


@pytest.mark.parametrize("case", sorted(paper.CASES))
def test_batches_of_any_rank_broadcast_like_a_loop(case):
    """A scalar kappa_co with an array phi, and arrays on different axes, give what a loop gives."""
    phi, kappa, fx = np.linspace(1.0, 1.2, 3), np.linspace(10.0, 90.0, 4), np.linspace(1.0, 5.0, 2)
    one = gs.eigenvalues(paper.example_grasp(case, 30.0, phi=phi))
    assert np.allclose(one, [gs.eigenvalues(paper.example_grasp(case, 30.0, phi=p)) for p in phi], rtol=1e-12)
    two = gs.hessian(paper.example_grasp(case, kappa[None, :], f_x=fx[:, None]))
    loop = [[gs.hessian(paper.example_grasp(case, k, f_x=f)) for k in kappa] for f in fx]
    assert two.shape == (2, 4) + two.shape[-2:] and np.allclose(two, loop, rtol=1e-12, atol=1e-12)
