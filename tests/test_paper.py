"""Section 5: the example of eqs (31)-(35), Table 1, the statements about Figures 5-10."""

import matplotlib
import numpy as np
import pytest
from numpy.testing import assert_allclose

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
        assert_allclose(f.position, 0.02 * np.array([np.cos(phi), np.sin(phi)]), rtol=1e-5, atol=1e-16)
        assert f.finger_curvature == 200.0 and f.stiffness.tolist() == [500.0, 500.0]
        assert f.force.tolist() == [3.0, 0.0]
        assert f.curvature == pytest.approx(50.0)  # the reading of the lost Figure 4: the circle r


def test_case_sizes_are_five_then_four():
    for case in paper.CASES:
        assert paper.sweep(case, KAPPA).shape == (KAPPA.size, 5 if case <= 3 else 4)


def test_section5_claims_hold_except_the_comparison_past_the_critical_curvature():
    found = claims.section5_claims()
    verdicts = {c.statement.split(" (")[0][:40]: c.held for c in found}
    assert [c.held for c in found] == [True, True, True, True, False, True, True], verdicts
    comparison, free = found[4], found[5]
    assert "more stable" in comparison.statement and comparison.partly.startswith("below each critical")
    assert str(comparison).startswith("[FAILS as stated; holds below each critical kappa_co")
    assert "means little" in comparison.evidence and "observed, not implied" in comparison.evidence
    assert "free of coordinates" in free.statement and "Courant-Fischer" in free.evidence
    assert all(len(line) <= claims.WIDTH for c in found for line in str(c).splitlines())


def test_the_verdict_on_unstable_around_50_says_how_fragile_it_is():
    """Its verdict line names the nearby edges: +4.2% in f_x, +1.1% in phi, -4.0% in k (typed from the issue's
    3.125 N, 1.06 rad, 480 N/m)."""
    claim = claims.section5_claims()[2]
    first = str(claim).split("] ")[0]
    assert first.startswith("[holds, but fragile:")
    assert "+4.2% in f_x" in str(claim) and "+1.1% in phi" in str(claim) and "-4.0% in k" in str(claim)


def test_case_1_at_kappa_co_30_loses_stability_at_the_issues_parameter_values():
    """f_x = 3.125 N = k / (4 kappa~), phi = 1.06 rad, k = 480 N/m (from the issue); checked on both sides by
    is_stable, which shares no root finder with parameter_edges."""
    edges = claims.parameter_edges(1, kappa_co=30.0)
    assert edges.loc["f_x", "edge above"] == pytest.approx(500.0 / (4 * 40.0), abs=1e-8)
    assert edges.loc["phi", "edge above"] == pytest.approx(1.06, abs=0.002)
    assert edges.loc["k", "edge below"] == pytest.approx(480.0, abs=1e-6)
    for name, edge, step in [("f_x", 3.125, 1e-6), ("phi", edges.loc["phi", "edge above"], 1e-6), ("k", 480.0, -1e-4)]:
        assert gs.is_stable(paper.example_grasp(1, 30.0, **{name: edge - step}))
        assert not gs.is_stable(paper.example_grasp(1, 30.0, **{name: edge + step}))
    assert np.all(edges["alpha_1 share"] > 0.999)  # the sideways shift each time
    for k in (10.0, 45.0):  # it does not depend on kappa_co
        assert claims.parameter_edges(1, kappa_co=k).loc["f_x", "edge above"] == pytest.approx(3.125, abs=1e-8)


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
    assert_allclose(batched, looped, rtol=1e-12, atol=1e-12)


def test_batches_of_two_parameters_broadcast():
    g = paper.example_grasp(5, KAPPA[:, None], phi=np.linspace(0.3, 1.5, 7), f_x=2.5)
    assert gs.eigenvalues(g).shape == (KAPPA.size, 7, 4)
    one = g.item((10, 3))
    assert_allclose(gs.eigenvalues(one), gs.eigenvalues(g)[10, 3], rtol=1e-5, atol=1e-8)


@pytest.mark.parametrize("case", sorted(paper.CASES))
def test_eigenvalue_figure_has_a_linear_and_a_signed_log_panel_named_branches_and_marked_crossings(case):
    import matplotlib.pyplot as plt

    fig = figures.eigenvalue_figure(case)
    a, b = fig.axes
    n = 5 if case <= 3 else 4
    lines = [ln for ln in a.get_lines() if (ln.get_gid() or "").startswith("branches:")]
    assert len(lines) == n
    names = figures.branch_motions(case)
    assert [ln.get_label() for ln in lines] == [f"{m + 1}: {name}" for m, name in enumerate(names)]
    assert not any("branch" in ln.get_label() for ln in lines)
    assert "kappa" in b.get_xlabel() and "1/m" in b.get_xlabel() and "N/m" in a.get_ylabel() and "N/m" in b.get_ylabel()
    assert fig.get_size_inches()[0] <= 8.0  # readable at the width of a page (about 8 in at 78 px/in)
    assert fig.legends and a.get_xlim()[0] <= 0.5 <= KAPPA[0]
    assert a.get_yscale() == "linear" and b.get_yscale() == "symlog"
    assert b.get_yaxis().get_transform().linthresh == figures.LINTHRESH
    assert b.get_ylim() == figures.YLIM  # the same window in all six figures
    crossings = figures.zero_crossings(case)
    marks = [ln for ln in b.get_lines() if ln.get_gid() == "zero-crossings"]
    if crossings:
        assert len(marks) == 1
        assert_allclose(marks[0].get_xdata(), [c.kappa for c in crossings], rtol=1e-5, atol=1e-8)
    else:
        assert not marks
    assert fig.get_facecolor()[:3] == (1.0, 1.0, 1.0) and a.get_facecolor()[:3] == (1.0, 1.0, 1.0)
    title = fig.texts[0].get_text()
    assert f"Figure {paper.CASES[case].figure}" in title and "H^{f" in title and "^fs" not in title
    plt.close(fig)


@pytest.mark.parametrize("case", sorted(paper.CASES))
def test_panel_b_holds_every_eigenvalue_and_shows_the_smallest_outside_its_linear_band(case):
    """Every eigenvalue of the figure lies inside panel (b); away from a zero crossing (by 1 1/m) the smallest
    one is larger in size than LINTHRESH, so that the log scale shows its size and sign."""
    values = figures.branches(case).values
    assert np.all((values > figures.YLIM[0]) & (values < figures.YLIM[1]))
    far = np.ones(KAPPA.size, bool)
    for c in figures.zero_crossings(case):
        far &= np.abs(KAPPA - c.kappa) > 1.0
    assert np.all(np.abs(values.min(axis=1)[far]) > figures.LINTHRESH)


def test_case_3s_smallest_branch_falls_to_6e_4_and_case_2s_first_branch_goes_negative():
    """The issue's numbers: case 3's smallest comes down to 6e-4 at 100 1/m; case 2's branch 1 reaches about
    -0.004 near 95 1/m."""
    b3, b2 = figures.branches(3).values, figures.branches(2).values
    assert b3[-1].min() == pytest.approx(6.3e-4, abs=0.1e-4)
    t = int(np.argmin(np.abs(KAPPA - 95.0)))
    assert b2[t, 0] == pytest.approx(-0.004, abs=0.0005)


@pytest.mark.parametrize("case, expected", [
    (1, [(2, 50.0), (4, 50.0)]), (2, [(2, None), (1, None)]), (3, []), (4, [(2, 50.0)]), (5, [(2, None)]), (6, [])])
def test_zero_crossings_change_the_number_of_negative_eigenvalues(case, expected):
    """At each crossing the count of negative eigenvalues (gs.eigenvalues, no branch following) goes up by the
    number of branches crossing there; the first crossing is the critical kappa_co of critical_curvature."""
    found = figures.zero_crossings(case)
    assert [c.branch for c in found] == [b for b, _ in expected] and all(c.down for c in found)
    for c, (_, k) in zip(found, expected, strict=True):
        if k is not None:
            assert c.kappa == pytest.approx(k, abs=1e-8)
    for k in sorted({round(c.kappa, 8) for c in found}):
        n = sum(abs(c.kappa - k) < 1e-6 for c in found)
        below = int(np.sum(gs.eigenvalues(paper.example_grasp(case, k - 1e-5)) < 0))
        above = int(np.sum(gs.eigenvalues(paper.example_grasp(case, k + 1e-5)) < 0))
        assert above - below == n
    if found:
        assert found[0].kappa == pytest.approx(paper.critical_curvature(case, 0.5, 100.0), abs=1e-8)


def test_case_1_has_two_unstable_modes_from_50_and_case_2_two_from_92():
    assert figures.unstable_modes(1) == [(0.5, pytest.approx(50.0, abs=1e-8), 0),
                                         (pytest.approx(50.0, abs=1e-8), 100.0, 2)]
    modes2 = figures.unstable_modes(2)
    assert [m[2] for m in modes2] == [0, 1, 2] and 92.0 < modes2[2][0] < 92.3
    for case, k, n in [(1, 60.0, 2), (1, 99.0, 2), (2, 70.0, 1), (2, 95.0, 2), (4, 80.0, 1)]:
        assert int(np.sum(gs.eigenvalues(paper.example_grasp(case, k)) < 0)) == n


def test_constant_branches_are_the_sideways_shift_and_the_common_turn():
    """Their eigenvectors are e_1 (the shift) and e_3 (the turn) exactly, their values the closed forms:
    4 (k cos^2 phi + k_y^fs sin^2 phi) = 500/19 with sliding fingers, 4 k with rolling ones."""
    cases = {1: {3: "sideways shift"}, 4: {1: "common turn", 3: "sideways shift"}, 3: {4: "sideways shift"},
             5: {1: "common turn"}, 6: {2: "common turn", 3: "sideways shift"}}
    value = {"sideways shift": {1: 500.0 / 19, 4: 500.0 / 19, 3: 2000.0, 6: 2000.0}}
    for case, named in cases.items():
        b, names = figures.branches(case), figures.branch_motions(case)
        for m, name in named.items():
            assert names[m - 1] == name
            e = np.zeros(b.vectors.shape[1])
            e[0 if name == "sideways shift" else 2] = 1.0
            assert np.all(np.abs(np.abs(b.vectors[:, :, m - 1] @ e) - 1.0) < 1e-9)
            assert np.ptp(b.values[:, m - 1]) < 1e-9 * abs(b.values[0, m - 1])
            if name in value:
                assert b.values[0, m - 1] == pytest.approx(value[name][case], rel=1e-12)
    assert figures.branch_motions(1)[0] == "common turn, then sliding"


def test_motion_shares_of_pure_motions_and_of_a_mix():
    from graspstab.paper import modes

    M = paper.kinetic_metric(paper.example_grasp(1, 30.0, inertia=True))
    pure = np.array([[1.0, 0, 0, 0, 0], [0, 0, 1, 0, 0], [0, 0, 0, 1, -1], [0, 0, 0, 1, 1]]).T
    shares = modes.motion_shares(pure, M)
    np.testing.assert_allclose(shares[[0, 2, 3, 4], [0, 1, 2, 3]], 1.0, atol=1e-15)
    assert [modes.mode_name(shares[:, k]) for k in range(4)] == ["sideways shift", "common turn", "rolling",
                                                                 "sliding"]
    # alpha_4 alone is half rolling, half sliding: the two parts weigh the same in M
    half = modes.motion_shares(np.array([[0.0], [0], [0], [1], [0]]), M)[:, 0]
    np.testing.assert_allclose(half[3:], [0.5, 0.5], atol=1e-12)
    assert modes.mode_name(half) == "rolling + sliding"


def test_follow_branches_keeps_a_branch_through_a_crossing():
    """Two eigenvalues t and 1 - t cross at t = 0.5 (a sample): sorted they swap, followed they do not."""
    t = np.linspace(0.0, 1.0, 101)
    q, _ = np.linalg.qr(np.random.default_rng(1).normal(size=(3, 3)))
    H = np.einsum("ij,tj,kj->tik", q, np.stack([t, 1.0 - t, np.full_like(t, 5.0)], -1), q)
    found = figures.follow_branches(H)
    assert_allclose(found.values, np.stack([t, 1.0 - t, np.full_like(t, 5.0)], -1), rtol=1e-5, atol=1e-12)
    assert_allclose(np.sort(found.values, axis=1), found.sorted, rtol=1e-5, atol=0)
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
    assert_allclose(lines[0].get_ydata(), paper.smallest_eigenvalue(4, KAPPA), rtol=1e-12, atol=1e-12)
    plt.close(fig)
    with pytest.raises(gs_errors.UsageError, match="reading"):
        figures.eigenvalue_figure(4, reading="colours")


@pytest.mark.parametrize("case", sorted(paper.CASES))
def test_batches_of_any_rank_broadcast_like_a_loop(case):
    """A scalar kappa_co with an array phi, and arrays on different axes, give what a loop gives."""
    phi, kappa, fx = np.linspace(1.0, 1.2, 3), np.linspace(10.0, 90.0, 4), np.linspace(1.0, 5.0, 2)
    one = gs.eigenvalues(paper.example_grasp(case, 30.0, phi=phi))
    assert_allclose(one, [gs.eigenvalues(paper.example_grasp(case, 30.0, phi=p)) for p in phi], rtol=1e-12, atol=1e-8)
    two = gs.hessian(paper.example_grasp(case, kappa[None, :], f_x=fx[:, None]))
    loop = [[gs.hessian(paper.example_grasp(case, k, f_x=f)) for k in kappa] for f in fx]
    assert two.shape == (2, 4) + two.shape[-2:]
    assert_allclose(two, loop, rtol=1e-12, atol=1e-12)


# -- section 5's comparison in one metric ----------------------------------------------------------
def test_kinetic_metric_is_the_dynamics_mass_matrix():
    """Two routes to M0: the paper's E_coi (graspstab.paper.example) and the dynamics' own Jacobians."""
    from graspstab import dynamics

    for case in paper.CASES:
        for kw in ({}, {"r": 0.03, "phi": 1.2}):
            g = paper.example_grasp(case, KAPPA[::40], inertia=True, **kw)
            np.testing.assert_allclose(paper.kinetic_metric(g), dynamics.mass_matrix(g), rtol=1e-13, atol=1e-18)
    with pytest.raises(gs_errors.GraspError, match="inertia"):
        paper.kinetic_metric(paper.example_grasp(1, 30.0))


def test_rolling_never_lowers_the_smallest_generalized_eigenvalue_in_any_one_metric_on_random_grasps():
    """Courant-Fischer, checked with scipy.linalg.eigh(H, M): for random grasps and random metrics M,
    w_min(A H A^T, A M A^T) >= w_min(H, M), while the paper's comparison (lambda_min of H^or against H^os)
    goes either way."""
    import scipy.linalg

    from graspstab.core import hessians
    from graspstab.core.model import Grasp
    from graspstab.verification.random_grasps import random_grasps

    rng = np.random.default_rng(7)
    A = hessians.A
    reversed_ = 0
    for g in random_grasps(200, seed=5):
        H = gs.hessian(Grasp(g.objects, False))
        X = rng.normal(size=(5, 5))
        M = X @ X.T + 0.1 * np.eye(5)
        w_os = scipy.linalg.eigh(H, M, eigvals_only=True)[0]
        w_or = scipy.linalg.eigh(A @ H @ A.T, A @ M @ A.T, eigvals_only=True)[0]
        assert w_or >= w_os - 1e-9 * np.max(np.abs(scipy.linalg.eigh(H, M, eigvals_only=True)))
        reversed_ += bool(np.linalg.eigvalsh(A @ H @ A.T)[0] < np.linalg.eigvalsh(H)[0] - 1e-9)
    assert reversed_ >= 5  # in the coordinates themselves the order does turn


@pytest.mark.parametrize("without, with_", claims.PAIRS)
def test_same_metric_comparison_is_scipys_generalized_eigenvalue_and_equal_where_the_softest_mode_rolls(
        without, with_):
    import scipy.linalg

    c = claims.same_metric_comparison(without, with_)
    assert c.restricted < 1e-15 and np.all(c.at_least)
    for t in (0, 120, 250, 398):
        g_os, g_or = (paper.example_grasp(x, float(c.kappa[t]), inertia=True) for x in (without, with_))
        H_os, H_or = gs.hessian(g_os), gs.hessian(g_or)
        M = paper.kinetic_metric(g_os)
        assert c.w_without[t] == pytest.approx(scipy.linalg.eigh(H_os, M, eigvals_only=True)[0], rel=1e-9, abs=1e-9)
        assert c.w_with[t] == pytest.approx(scipy.linalg.eigh(H_or, paper.kinetic_metric(g_or),
                                                              eigvals_only=True)[0], rel=1e-9, abs=1e-9)
    simple = ~c.multiple
    assert np.all(c.outside[c.equal & simple] < 1e-9)  # equal: the softest mode is a rolling motion
    assert np.all(c.outside[~c.equal] > 1e-3)  # larger: it is not


def test_in_the_kinetic_metric_the_pairs_are_equal_where_the_issue_says():
    """Cases 1/4 equal where case 1's softest mode is the sideways shift (up to 47.75 1/m, and at 50 where it is
    double); cases 2/5 equal up to 98.5 1/m; cases 3/6 nowhere."""
    runs = {p: claims.runs(claims.same_metric_comparison(*p).equal, KAPPA) for p in claims.PAIRS}
    assert runs[(1, 4)] == [(0.5, 47.75), (50.0, 50.0)]
    assert runs[(2, 5)] == [(0.5, 98.5)]
    assert runs[(3, 6)] == []
    # past the critical kappa_co the kinetic metric does not reverse the order the coordinates reverse
    c, p = claims.same_metric_comparison(1, 4, kappa_co=[75.0]), claims.compare_pair(1, 4, [70.0, 75.0])
    assert p.lam_with[1] < p.lam_without[1] and c.w_with[0] > c.w_without[0]


def test_table1_display_typesets_the_hessian_column_and_keeps_the_dataframe():
    shown = paper.table1_display()
    md = shown._repr_markdown_()
    rows = md.splitlines()
    assert len(rows) == 8 and rows[0].startswith("| Case | between two objects")
    assert "$A(H^{fr}_{11} + H^{fs}_{12}$ ${} + H^{fs}_{23} + H^{fr}_{24})A^T$" in rows[6]  # breakable
    assert "^fs" not in md and "H11" not in md
    assert shown.frame.equals(paper.table1())  # the DataFrame API, ASCII, unchanged


@pytest.mark.parametrize("n", [3, 6, 4.0, "5"])
def test_the_named_motions_need_4_or_5_coordinates_and_say_so_in_one_line(n):
    from graspstab.errors import UsageError
    from graspstab.paper import modes

    with pytest.raises(UsageError, match=r"^n: must be") as info:
        modes.basis(n)
    assert "\n" not in str(info.value)
