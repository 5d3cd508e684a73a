"""Grasp design (graspstab.design): stability maps, their boundary, the most stable parameters, the figure."""

import matplotlib
import numpy as np
import pytest
from numpy.testing import assert_allclose

import graspstab as gs
from graspstab import design, paper
from graspstab.design.maps import DESIGN_GRID
from graspstab.design.margin import unit_free_margin
from graspstab.paper.figures import hessian_mathtext

matplotlib.use("Agg")

KAPPA = np.array([0.0, 10.0, 35.0, 60.0, 90.0])
PHI = np.array([0.4, 0.9, 1.2])
PAIRS = [("kappa_co", "phi"), ("kappa_co", "f_x"), ("kappa_co", "kappa_f"), ("kappa_co", "k")]


def condition_20_fails(case, k, f_x, kappa_c=50.0, kappa_f=200.0):
    """Condition (20) at some sliding finger, from eq (2) by hand: k - kappa~ f_x <= 0."""
    kappa_t = kappa_c * kappa_f / (kappa_c + kappa_f)
    return (not all(paper.CASES[case].fingers)) & (k - kappa_t * f_x <= 0)


def looped(case, xname, xs, yname, ys, fn=None, **fixed):
    """The measure grasp by grasp, in a Python loop, NaN outside the model: what the batched map must equal."""
    fn = fn or (lambda g: gs.eigenvalues(g)[0])
    out = np.full((len(ys), len(xs)), np.nan)
    for i, yv in enumerate(ys):
        for j, xv in enumerate(xs):
            p = {**paper.PARAMETERS, **fixed, xname: xv, yname: yv}
            p.setdefault("kappa_c", 1.0 / p["r"])
            if p["kappa_co"] == 0 or condition_20_fails(case, p["k"], p["f_x"], p["kappa_c"], p["kappa_f"]):
                continue
            kappa_co = p.pop("kappa_co")
            out[i, j] = fn(paper.example_grasp(case, kappa_co, **p))
    return out


# -- the map ------------------------------------------------------------------------------
@pytest.mark.parametrize("case", sorted(paper.CASES))
def test_map_equals_the_eigenvalues_of_each_grasp(case):
    Z = design.stability_map(case, ("kappa_co", KAPPA), ("phi", PHI))
    assert Z.shape == (PHI.size, KAPPA.size)
    assert_allclose(Z, looped(case, "kappa_co", KAPPA, "phi", PHI), rtol=1e-10, atol=1e-10, equal_nan=True)


@pytest.mark.parametrize("xname, yname, fixed", [
    ("f_x", "kappa_co", {}), ("kappa_f", "k", {"kappa_co": 30.0}), ("r", "kappa_c", {"kappa_co": 40.0}),
    ("phi", "f_x", {"kappa_co": 20.0, "k": 700.0}), ("k", "kappa_co", {"phi": 0.9})])
def test_any_two_parameters_make_a_map(xname, yname, fixed):
    lo, hi = design.DEFAULT_RANGES[xname]
    xs = np.linspace(lo, hi, 4)
    lo, hi = design.DEFAULT_RANGES[yname]
    ys = np.linspace(max(lo, 1.0) if yname == "kappa_co" else lo, hi, 3)
    for case in (2, 4):
        Z = design.stability_map(case, (xname, xs), (yname, ys), **fixed)
        assert_allclose(Z, looped(case, xname, xs, yname, ys, **fixed), rtol=1e-10, atol=1e-10, equal_nan=True)


def test_rows_are_y_and_columns_x():
    xs, ys = np.array([5.0, 40.0, 80.0, 95.0]), np.array([0.5, 1.0])
    Z = design.stability_map(5, ("kappa_co", xs), ("phi", ys))
    T = design.stability_map(5, ("phi", ys), ("kappa_co", xs))
    assert Z.shape == (2, 4) and T.shape == (4, 2)
    assert np.array_equal(Z, T.T)
    assert Z[1, 2] == pytest.approx(gs.eigenvalues(paper.example_grasp(5, 80.0, phi=1.0))[0], rel=1e-12)


def test_an_axis_by_name_takes_its_default_range():
    d = design.map_data(1, "kappa_co", "f_x", with_boundary=False)
    assert d.xs[0] == 0.0 and d.xs[-1] == 100.0 and d.ys[0] == 0.5 and d.ys[-1] == 10.0
    assert d.values.shape == (design.DEFAULT_POINTS, design.DEFAULT_POINTS)


def test_nan_exactly_where_kappa_co_is_zero_or_condition_20_fails():
    k = np.array([50.0, 100.0, 119.0, 120.0, 121.0, 500.0])  # kappa~ f_x = 40 * 3 = 120 N/m exactly
    kappa = np.array([0.0, 20.0, 70.0])
    for case in sorted(paper.CASES):
        Z = design.stability_map(case, ("k", k), ("kappa_co", kappa))
        expected = (kappa[:, None] == 0) | condition_20_fails(case, k[None, :], 3.0)
        assert np.array_equal(np.isnan(Z), expected), case
        ok = ~expected
        assert_allclose(Z[ok], looped(case, "k", k, "kappa_co", kappa)[ok], rtol=1e-10, atol=1e-8)


def test_the_edge_of_condition_20_is_blank_not_an_error():
    """k_y - kappa~ f_x = 0 exactly makes H infinite; the map leaves it blank, without warnings."""
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("error")
        Z = design.stability_map(2, ("k", [50.0, 100.0, 150.0]), ("kappa_co", [0.0, 30.0]),
                                 kappa_c=40.0, kappa_f=40.0, f_x=5.0)  # kappa~ f_x = 20 * 5 = 100
    assert np.isnan(Z).tolist() == [[True, True, True], [True, True, False]]


def test_unit_free_measure_is_the_margin_with_the_same_sign_and_blanks():
    Z = design.stability_map(2, ("kappa_co", KAPPA), ("phi", PHI), measure="unit-free")
    assert_allclose(Z, looped(2, "kappa_co", KAPPA, "phi", PHI, fn=unit_free_margin), rtol=1e-9, atol=1e-12,
                    equal_nan=True)
    lam = design.stability_map(2, ("kappa_co", KAPPA), ("phi", PHI))
    assert np.array_equal(np.isnan(Z), np.isnan(lam))
    assert np.array_equal(np.sign(Z[~np.isnan(Z)]), np.sign(lam[~np.isnan(lam)]))


@pytest.mark.parametrize("kwargs, field", [
    ({"x": ("k", [0.0, 100.0])}, "k"),
    ({"x": ("r", [-0.01, 0.02])}, "r"),
    ({"y": ("f_x", [-1.0, 2.0])}, "f_x"),
    ({"x": ("kappa_co", [-5.0, 10.0])}, "kappa_co"),
    ({"x": ("kappa_co", [1.0, np.inf])}, "kappa_co"),
    ({"y": ("phi", [0.3, np.nan])}, "phi"),
    ({"x": ("kappa_co", ["a", "b"])}, "kappa_co"),
    ({"x": ("kappa_co", [10.0, 5.0])}, "kappa_co"),
    ({"x": ("kappa_co", [[10.0, 20.0]])}, "kappa_co"),
    ({"x": "phi", "y": "phi", "kappa_co": 30.0}, "x, y"),
    ({"x": "mu"}, "x"),
    ({"k": -3.0}, "k"),
    ({"phi": 1.0}, "phi"),
    ({"mu": 1.0}, "mu"),
    ({"x": "phi", "y": "f_x"}, "kappa_co"),
    ({"kappa_f": -60.0}, "kappa_c + kappa_f"),
    ({"measure": "log"}, "measure"),
    ({"case": 7}, "case"),
])
def test_user_errors_are_one_line_naming_the_parameter(kwargs, field):
    kwargs = {"case": 2, **kwargs}
    with pytest.raises(gs.GraspError) as info:
        design.stability_map(kwargs.pop("case"), **kwargs)
    message = str(info.value)
    assert "\n" not in message and field in message.split(":")[0]


# -- the boundary -------------------------------------------------------------------------
@pytest.mark.parametrize("case", sorted(paper.CASES))
def test_boundary_along_kappa_co_is_critical_curvature_for_each_phi(case):
    """The same first zero as paper.critical_curvature (Brent's method, 2001 samples) to ~1e-8."""
    phis = np.array([0.5, 0.8, np.pi / 3, 1.2])
    b = design.boundary(case, ("kappa_co", np.linspace(1.0, 100.0, 2001)), ("phi", phis))
    expected = [paper.critical_curvature(case, 1.0, 100.0, phi=p) for p in phis]
    assert_allclose(b, [np.nan if e is None else e for e in expected], rtol=0, atol=1e-8, equal_nan=True)


@pytest.mark.parametrize("axis", ["y", "x"])
def test_boundary_of_a_grid_with_one_row_or_one_column_is_found(axis):
    """A single row (or column) has no contour lines to trace, but its boundary is the row's first zero."""
    kappas = ("kappa_co", np.linspace(1.0, 100.0, 2001))
    if axis == "y":
        d = design.map_data(2, kappas, ("phi", [0.8]))
        assert d.edges == [] and d.boundary.shape == (1,)
        assert_allclose(d.boundary[0], paper.critical_curvature(2, 1.0, 100.0, phi=0.8), rtol=0, atol=1e-8)
    else:
        d = design.map_data(2, ("phi", [0.8]), kappas)
        assert d.edges == [] and d.boundary.shape == (2001,)


@pytest.mark.parametrize("case", [1, 2, 5])
def test_boundary_along_kappa_co_is_critical_curvature_for_each_f_x(case):
    fx = np.array([1.0, 2.0, 3.0, 4.0])
    b = design.boundary(case, ("kappa_co", np.linspace(1.0, 100.0, 2001)), ("f_x", fx))
    expected = [paper.critical_curvature(case, 1.0, 100.0, f_x=f) for f in fx]
    assert_allclose(b, [np.nan if e is None else e for e in expected], rtol=0, atol=1e-8, equal_nan=True)
    assert np.count_nonzero(np.isfinite(b)) >= 2


def test_boundary_is_a_zero_of_the_smallest_eigenvalue_to_1e_9():
    ys = np.linspace(0.3, 1.5, 9)
    d = design.map_data(2, ("kappa_co", np.linspace(0.0, 100.0, 41)), ("phi", ys))
    assert np.all(d.crossed)
    below = paper.smallest_eigenvalue(2, d.boundary - 2e-9, phi=ys)
    above = paper.smallest_eigenvalue(2, d.boundary + 2e-9, phi=ys)
    assert np.all(below > 0) and np.all(above < 0)


@pytest.mark.parametrize("case, y", [(3, ("f_x", [0.5, 1.0, 2.0, 2.5])), (3, ("kappa_f", [50.0, 120.0, 200.0])),
                                     (6, ("phi", [0.7, 1.0, 1.4])), (6, ("f_x", [0.5, 3.0, 5.0]))])
def test_boundary_is_nan_where_the_case_never_crosses(case, y):
    b = design.boundary(case, ("kappa_co", np.linspace(1.0, 100.0, 101)), y)
    assert b.shape == (len(y[1]),) and np.all(np.isnan(b))
    assert np.all(design.stability_map(case, ("kappa_co", np.linspace(1.0, 100.0, 101)), y) > 0)


def test_boundary_at_the_start_when_already_unstable():
    assert design.boundary(1, ("kappa_co", np.linspace(60.0, 90.0, 7)), ("phi", [np.pi / 3])).tolist() == [60.0]
    # kappa_co = 0 is blank: the first point where the model applies is where it is already unstable
    assert design.boundary(1, ("kappa_co", [0.0, 1.0, 2.0, 3.0]), ("phi", [1.3])).tolist() == [1.0]


def test_boundary_skips_blank_points():
    """Along k the grasp of case 2 is unstable from the edge of condition (20) (k = 120 N/m) on."""
    k = np.linspace(100.0, 1000.0, 46)  # 100, 120, 140, ...: 100 and 120 are blank
    d = design.map_data(2, ("k", k), ("kappa_co", [20.0, 60.0]))
    assert np.isnan(d.values[:, :2]).all() and np.isfinite(d.values[:, 2:]).all()
    assert d.boundary.tolist() == [140.0, 140.0] and not d.crossed.any()


# -- the most stable design -------------------------------------------------------------------
def test_most_stable_phi_and_f_x_beat_a_fine_grid():
    bounds = {"phi": (0.3, 1.5), "f_x": (0.5, 10.0)}
    best = design.most_stable(2, bounds, kappa_co=30.0)
    phi, fx = np.linspace(0.3, 1.5, 241), np.linspace(0.5, 10.0, 241)
    grid = design.stability_map(2, ("phi", phi), ("f_x", fx), kappa_co=30.0)
    assert best.smallest_eigenvalue >= np.nanmax(grid) - 1e-9
    assert 0.3 <= best.phi <= 1.5 and 0.5 <= best.f_x <= 10.0
    assert best.varied == ("phi", "f_x") and best.kappa_co == 30.0 and best.k == 500.0 and best.kappa_c == 50.0
    g = paper.example_grasp(2, 30.0, phi=best.phi, f_x=best.f_x)
    assert best.smallest_eigenvalue == pytest.approx(gs.eigenvalues(g)[0], rel=1e-12)
    assert best.unit_free_margin == pytest.approx(float(unit_free_margin(g)), rel=1e-12)
    assert best.stable is True


def test_most_stable_with_kappa_co_bounded_finds_an_interior_optimum():
    best = design.most_stable(5, {"kappa_co": (1.0, 100.0), "phi": (0.3, 1.5)})
    grid = design.stability_map(5, ("kappa_co", np.linspace(1.0, 100.0, 199)), ("phi", np.linspace(0.3, 1.5, 121)))
    assert best.smallest_eigenvalue >= np.nanmax(grid) - 1e-9
    assert 1.0 <= best.kappa_co <= 100.0 and 0.3 <= best.phi <= 1.5


def test_most_stable_of_one_parameter_and_blank_points_count_as_minus_infinity():
    best = design.most_stable(1, {"k": (50.0, 1000.0)}, kappa_co=30.0, f_x=4.0)  # k <= 160 N/m: (20) fails
    k = np.linspace(50.0, 1000.0, 2001)
    lam = design.stability_map(1, ("k", k), ("phi", [np.pi / 3]), kappa_co=30.0, f_x=4.0)[0]
    assert np.isnan(lam[k <= 160.0]).all()
    assert best.smallest_eigenvalue >= np.nanmax(lam) - 1e-9 and 160.0 < best.k <= 1000.0
    assert best.varied == ("k",) and best.f_x == 4.0


def _nelder_mead_reference(case, bounds, measure="eigenvalue", **fixed):
    """The search most_stable made before its batched refinement (kept here as the reference): the three best
    points of the same coarse grid, each refined by scipy's bounded Nelder-Mead on one grasp at a time (xatol
    1e-10 in [0, 1] coordinates).  Returns (the measure at the optimum, the optimum in [0, 1] coordinates)."""
    from scipy.optimize import minimize

    from graspstab.design.maps import _evaluate

    names = list(bounds)
    lo = np.array([bounds[n][0] for n in names])
    span = np.array([bounds[n][1] for n in names]) - lo
    n = DESIGN_GRID[len(names)]
    u = np.linspace(0.0, 1.0, n)
    axes = [u[:, None], u[None, :]] if len(names) == 2 else [u]
    grid = {name: lo[a] + span[a] * axes[a] for a, name in enumerate(names)}
    score = np.nan_to_num(_evaluate(case, {**fixed, **grid}, measure).values, nan=-np.inf)
    score = np.broadcast_to(score, (n,) * len(names))

    def objective(v):
        point = {name: float(lo[a] + span[a] * np.clip(v, 0.0, 1.0)[a]) for a, name in enumerate(names)}
        lam = float(_evaluate(case, {**fixed, **point}, measure).values)
        return np.inf if np.isnan(lam) else -lam

    best_v, best_f = None, np.inf
    for flat_index in np.argsort(score, axis=None)[::-1][:3]:
        index = np.unravel_index(flat_index, score.shape)
        v0 = np.array([u[index[a]] for a in range(len(names))])
        step = 1.0 / (n - 1)
        simplex = [v0] + [v0 + np.where(np.arange(len(names)) == a, step if v0[a] + step <= 1 else -step, 0.0)
                          for a in range(len(names))]
        res = minimize(objective, v0, method="Nelder-Mead", bounds=[(0.0, 1.0)] * len(names),
                       options={"initial_simplex": np.array(simplex), "xatol": 1e-10, "fatol": 1e-12,
                                "maxiter": 300 * len(names)})
        for v, fv in ((res.x, res.fun), (v0, -score[index])):
            if fv < best_f:
                best_v, best_f = np.clip(v, 0.0, 1.0), fv
    return -best_f, best_v


def _one_d(case, grid, name, measure, fixed):
    """A 1-D map along ``name``: stability_map with a second axis of one value (phi, or f_x when phi varies)."""
    other = "phi" if name != "phi" else "f_x"
    value = fixed.get(other, paper.PARAMETERS[other])
    rest = {k: v for k, v in fixed.items() if k != other}
    return design.stability_map(case, (name, grid[name]), (other, [value]), measure=measure, **rest)[0]


def _fine_grid_best(case, bounds, measure="eigenvalue", points=401, **fixed):
    """The best of a points x points (or points) grid over the bounds, from stability_map (NaN skipped)."""
    names = list(bounds)
    axes = [(n, np.linspace(*bounds[n], points)) for n in names]
    if len(names) == 2:
        return float(np.nanmax(design.stability_map(case, *axes, measure=measure, **fixed)))
    return float(np.nanmax(_one_d(case, dict(axes), names[0], measure, fixed)))


def _unit(d, bounds):
    return np.array([(d.parameters[n] - lo) / (hi - lo) for n, (lo, hi) in bounds.items()])


#: The design chapter's problems (and the benchmark's), one on a bound of f_x, one 1-D, one unit-free, one with
#: kappa_co and k (the optimum on k's upper bound), one with blank points.
PROBLEMS = [
    (2, {"phi": (0.3, 1.5), "f_x": (0.5, 10.0)}, "eigenvalue", {"kappa_co": 30.0}),
    (2, {"phi": (0.3, 1.5), "f_x": (2.0, 10.0)}, "eigenvalue", {"kappa_co": 30.0}),
    (5, {"phi": (0.3, 1.5), "f_x": (2.0, 10.0)}, "eigenvalue", {"kappa_co": 30.0}),
    (1, {"phi": (0.3, 1.5), "f_x": (2.0, 10.0)}, "eigenvalue", {"kappa_co": 30.0}),
    (2, {"phi": (0.3, 1.5), "f_x": (2.0, 10.0)}, "unit-free", {"kappa_co": 30.0}),
    (2, {"kappa_co": (1.0, 100.0), "k": (100.0, 1000.0)}, "eigenvalue", {}),
    (3, {"phi": (0.3, 1.5)}, "eigenvalue", {"kappa_co": 30.0}),
    (1, {"k": (50.0, 1000.0)}, "unit-free", {"kappa_co": 30.0, "f_x": 4.0}),
]


@pytest.mark.parametrize("case, bounds, measure, fixed", PROBLEMS)
def test_most_stable_is_at_least_the_best_of_a_fine_grid_and_of_the_old_nelder_mead(case, bounds, measure, fixed):
    """Never below the best of a 401 x 401 grid (rounding aside, 1e-12 relative) nor above it by more than
    the grid's resolution allows; and within 1e-7 (relative) of the serial Nelder-Mead the search replaced,
    at the same point to 1e-5 of each bound's span (the search's XTOL is 1e-6; a crest where two eigenvalues
    cross falls off linearly, so the measure may lose its slope times that)."""
    d = design.most_stable(case, bounds, measure=measure, **fixed)
    found = d.smallest_eigenvalue if measure == "eigenvalue" else d.unit_free_margin
    fine = _fine_grid_best(case, bounds, measure, **fixed)
    assert found >= fine - 1e-12 * abs(fine)
    assert found <= fine + 2e-3 * abs(fine)
    old, old_v = _nelder_mead_reference(case, bounds, measure, **fixed)
    assert found >= old - 1e-7 * abs(old)
    assert_allclose(_unit(d, bounds), old_v, atol=1e-5)


def test_refinement_follows_a_narrow_diagonal_crest_to_its_top():
    """min of two planes crossing along y = 0.3 + 0.5 x, steep across (1e4) and rising gently along the crest to
    x = 0.8 (a kink ridge, like two of the grasp's modes swapping): the top is at (0.8, 0.7)."""
    from graspstab.design.search import _refine

    def objective(v):
        x, y = v[:, 0], v[:, 1]
        across = 1e4 * (y - 0.3 - 0.5 * x)
        return np.minimum(across, -across) - (x - 0.8) ** 2

    starts = np.array([[0.2, 0.4]])
    v, f = _refine(objective, starts, objective(starts), 1.0 / 80, 17)
    assert_allclose(v, [0.8, 0.7], atol=1e-5)
    assert f >= -1e-9


def test_refinement_stops_on_a_flat_measure_and_keeps_a_bound():
    """A constant measure: every point ties, the start stays and the frame shrinks to XTOL in a few rounds;
    a measure rising towards a bound ends on it exactly."""
    from graspstab.design import search

    calls = []

    def flat(v):
        calls.append(len(v))
        return np.ones(len(v))

    v, f = search._refine(flat, np.array([[0.3, 0.6]]), np.array([1.0]), 1.0 / 80, 17)
    assert v.tolist() == [0.3, 0.6] and f == 1.0 and len(calls) < 12

    def rising(v):
        return v[:, 0] - (v[:, 1] - 0.25) ** 2

    v, f = search._refine(rising, np.array([[0.9875, 0.25]]), np.array([0.9875]), 1.0 / 80, 17)
    assert v[0] == 1.0
    assert_allclose(v[1], 0.25, atol=1e-6)


@pytest.mark.parametrize("case", sorted(paper.CASES))
def test_one_pass_evaluation_equals_the_public_functions(case):
    """_evaluate assembles each chunk once; its numbers must be exactly those of eigenvalues, unit_free_margin
    and the sign-only verdict computed apart, on a grid of more than one chunk with blank points."""
    from graspstab.core.hessians import chunked
    from graspstab.core.stability import decide
    from graspstab.design.maps import _evaluate, _example, _scaled_smallest

    k, kappa = np.linspace(50.0, 1000.0, 120), np.linspace(0.0, 100.0, 80)  # 9600 grasps > one chunk
    params = {"f_x": 4.0, "k": k[None, :], "kappa_co": kappa[:, None]}
    grasp, flat, shape = _example(case, params)

    def verdicts(a):
        out = decide(a.H, a.H_bound).astype(float)
        for dm in a.sliding_margin:
            out[~(dm > 0)] = np.nan
        return out

    decision = chunked(grasp, verdicts, (), gradient=False, bound=True, symmetric=False)
    blank = flat | np.isnan(decision)
    expected = {"eigenvalue": gs.eigenvalues(grasp)[..., 0], "unit-free": unit_free_margin(grasp),
                "verdict": decision}
    for measure, values in expected.items():
        ev = _evaluate(case, params, measure)
        np.testing.assert_array_equal(ev.values, np.where(blank, np.nan, values))
        np.testing.assert_array_equal(ev.decision, np.where(blank, np.nan, decision))
        np.testing.assert_array_equal(ev.violates_20, blank & ~flat)
        if measure != "verdict":
            np.testing.assert_array_equal(_evaluate(case, params, measure, decision=False).values, ev.values)
    lam = gs.core.stability.smallest_scaled_eigenvalue(grasp)[0]
    np.testing.assert_array_equal(_scaled_smallest(case, params), np.where(blank, np.nan, lam))


@pytest.mark.parametrize("bounds, overrides, field", [
    ({}, {"kappa_co": 30.0}, "bounds"),
    ({"phi": (0.3, 1.5), "f_x": (1, 2), "k": (100, 200)}, {"kappa_co": 30.0}, "bounds"),
    ({"phi": (1.5, 0.3)}, {"kappa_co": 30.0}, "bounds['phi']"),
    ({"mu": (0, 1)}, {"kappa_co": 30.0}, "bounds"),
    ({"phi": (0.3, 1.5)}, {}, "kappa_co"),
    ({"phi": (0.3, 1.5)}, {"kappa_co": 30.0, "phi": 1.0}, "phi"),
    ({"k": (-1.0, 100.0)}, {"kappa_co": 30.0}, "bounds['k']"),
    ({"k": (50.0, 100.0)}, {"kappa_co": 30.0, "f_x": 10.0}, "bounds"),
])
def test_most_stable_bad_input(bounds, overrides, field):
    with pytest.raises(gs.GraspError) as info:
        design.most_stable(1, bounds, **overrides)
    assert str(info.value).startswith(field + ":")


# -- every edge of the stable region ---------------------------------------------------------------
def _crossings(edges, axis: int, at: float) -> np.ndarray:
    """Where the drawn polylines cross the line {coordinate ``axis`` == at}: the other coordinate, sorted."""
    out = []
    for e in edges:
        a = e[:, axis] - at
        for k in np.flatnonzero((a[:-1] < 0) != (a[1:] < 0)):
            t = a[k] / (a[k] - a[k + 1])
            out.append(e[k, 1 - axis] + t * (e[k + 1, 1 - axis] - e[k, 1 - axis]))
    return np.sort(out)


def _sign_changes_along_phi(case, kappa_co, phis):
    """The placements phi where the case turns stable <-> unstable at this kappa_co, from a dense loop of grasps
    bracketed and refined by scipy's brentq on the smallest eigenvalue (no use of the map)."""
    from scipy.optimize import brentq

    lam = gs.eigenvalues(paper.example_grasp(case, kappa_co, phi=phis))[:, 0]
    k = np.flatnonzero(np.sign(lam[:-1]) != np.sign(lam[1:]))
    f = lambda p: gs.eigenvalues(paper.example_grasp(case, kappa_co, phi=p))[0]  # noqa: E731
    return np.array([brentq(f, phis[i], phis[i + 1], xtol=1e-12) for i in k])


@pytest.mark.parametrize("case, kappa_co", [(1, 30.0), (4, 30.0), (2, 70.0), (6, 97.0)])
def test_edges_cross_a_column_of_the_map_once_per_change_of_stability_along_it(case, kappa_co):
    """Case 1's stable band (phi from 0.70 to 1.06 rad at 30 1/m) has two edges along kappa_co, which the
    first-loss boundary of each row (along kappa_co) never draws; every one must be drawn."""
    d = design.map_data(case, ("kappa_co", np.linspace(0.0, 100.0, 41)), ("phi", np.linspace(0.3, 1.5, 49)))
    expected = _sign_changes_along_phi(case, kappa_co, np.linspace(0.3, 1.5, 1201))
    found = _crossings(d.edges, 0, kappa_co)
    assert found.size == expected.size >= 1
    np.testing.assert_allclose(found, expected, atol=2e-3)  # between refined vertices 2.5 1/m apart


@pytest.mark.parametrize("case, y", [(1, "phi"), (1, "k"), (2, "phi"), (3, "f_x"), (5, "kappa_f"), (6, "phi")])
def test_every_change_of_sign_between_grid_neighbours_holds_a_point_of_an_edge(case, y):
    """Counted on the grid: every pair of neighbouring grid points (along either axis) on opposite sides
    of zero has an edge point between them, and every edge point is a zero of the smallest eigenvalue."""
    lo, hi = design.DEFAULT_RANGES[y]
    xs, ys = np.linspace(0.0, 100.0, 26), np.linspace(lo, hi, 21)
    d = design.map_data(case, ("kappa_co", xs), (y, ys))
    Z, points = d.values, np.concatenate(d.edges)
    changes = 0
    for axis in (0, 1):  # axis 0: along x within a row; axis 1: along y within a column
        A = Z if axis == 0 else Z.T
        fixed, grid = (ys, xs) if axis == 0 else (xs, ys)
        for r, c in zip(*np.nonzero(np.sign(A[:, :-1]) * np.sign(A[:, 1:]) < 0), strict=True):
            changes += 1
            on = points[(np.abs(points[:, 1 - axis] - fixed[r]) < 1e-12 * np.ptp(fixed))
                        & (points[:, axis] > grid[c]) & (points[:, axis] < grid[c + 1])]
            assert on.shape[0] == 1, (axis, fixed[r], grid[c], grid[c + 1])
    assert changes >= 3 and points.shape[0] >= changes
    lam = gs.eigenvalues(paper.example_grasp(case, points[:, 0], **{y: points[:, 1]}))[:, 0]
    assert np.max(np.abs(lam)) < 1e-6 * np.nanmax(np.abs(Z))


# -- the figure ---------------------------------------------------------------------------------
def test_map_figure_has_every_part():
    import matplotlib.colors as mcolors
    import matplotlib.pyplot as plt

    xs, ys = np.linspace(0.0, 100.0, 41), np.linspace(100.0, 1000.0, 31)
    opt = design.most_stable(2, {"kappa_co": (1.0, 100.0), "k": (100.0, 1000.0)})
    fig = design.map_figure(2, ("kappa_co", xs), ("k", ys), optimum=opt)
    ax, bar = fig.axes
    assert "eigenvalue" in bar.get_ylabel() and "SI" in bar.get_ylabel()
    assert "kappa" in ax.get_xlabel() and "(1/m)" in ax.get_xlabel() and "(N/m)" in ax.get_ylabel()
    filled = [c for c in ax.collections if isinstance(c.norm, mcolors.TwoSlopeNorm)]
    assert filled and filled[0].norm.vcenter == 0.0
    d = design.map_data(2, ("kappa_co", xs), ("k", ys))
    (line,) = [ln for ln in ax.get_lines() if ln.get_label().startswith("boundary")]
    assert np.array_equal(line.get_xdata(), np.where(d.crossed, d.boundary, np.nan), equal_nan=True)
    assert np.array_equal(line.get_ydata(), ys)
    (star,) = [ln for ln in ax.get_lines() if ln.get_label().startswith("most stable")]
    assert star.get_xdata()[0] == opt.kappa_co and star.get_ydata()[0] == opt.k
    labels = [t.get_text() for t in fig.legends[0].get_texts()]
    assert any("condition (20)" in t for t in labels) and any("kappa_{co} = 0" in t for t in labels)
    assert any(t.startswith("boundary") for t in labels) and any(t.startswith("most stable") for t in labels)
    assert fig.get_facecolor()[:3] == (1.0, 1.0, 1.0) and ax.get_facecolor()[:3] == (1.0, 1.0, 1.0)
    assert hessian_mathtext(2) in ax.get_title() and "Case 2" in ax.get_title()
    edges = [ln for ln in ax.get_lines() if ln.get_color() == "black" and ln.get_linewidth() == 1.3]
    assert len(edges) == len(d.edges) >= 1
    assert any(t.startswith("every edge of the stable region") for t in labels)
    plt.close(fig)


def test_map_figure_without_blanks_says_nothing_about_them():
    import matplotlib.pyplot as plt

    fig = design.map_figure(6, ("kappa_co", np.linspace(1.0, 100.0, 11)), ("f_x", np.linspace(0.5, 5.0, 7)),
                            measure="unit-free")
    labels = [t.get_text() for t in fig.legends[0].get_texts()]
    assert not any(t.startswith("blank") for t in labels) and any(t.startswith("boundary: none") for t in labels)
    assert "unit-free" in fig.axes[1].get_ylabel()
    assert hessian_mathtext(6) in fig.axes[0].get_title()
    plt.close(fig)


@pytest.mark.parametrize("case", sorted(paper.CASES))
@pytest.mark.parametrize("x, y", PAIRS)
def test_every_case_maps_over_every_default_pair(case, x, y):
    import matplotlib.pyplot as plt

    lo, hi = design.DEFAULT_RANGES[y]
    fig = design.map_figure(case, ("kappa_co", np.linspace(0.0, 100.0, 16)), (y, np.linspace(lo, hi, 9)))
    assert len(fig.axes) == 2 and fig.legends
    plt.close(fig)
