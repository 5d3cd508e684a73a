"""Grasp design: where the paper's example is stable, how stable, and its most stable parameters.

The paper ends (section 6) with "Our results can be applied to a design
problem of the grasp parameters for making stable grasp".  This module is
that design problem for the example of section 5 (:func:`graspstab.paper.example_grasp`):

* :func:`stability_map`: the smallest eigenvalue of the case's Hessian (or
  the unit-free margin of :mod:`graspstab.margin`) over a grid of two
  parameters, one batched call;
* :func:`boundary`: for each value of the second parameter, the first value
  of the first one at which the smallest eigenvalue reaches zero, by
  vectorised root finding (not read off the grid);
* :func:`most_stable`: the parameters within bounds that maximise the
  smallest eigenvalue (a :class:`Design`);
* :func:`map_figure`: the map drawn, with its boundary and the optimum.

The parameters are those of eq (35) and the objects' curvatures:
:data:`PARAMETERS`, in SI units (:data:`UNITS`).  An axis is given as
``(name, values)`` with strictly increasing values (1-D), or as a name alone for
its :data:`DEFAULT_RANGES` at :data:`DEFAULT_POINTS` points; every other
parameter keeps its value of eq (35) unless fixed by a keyword override
(kappa_co has no default: give it as an axis or an override).

Where the model does not apply the map holds NaN, not an error:

* ``kappa_co == 0``: a flat contact between the objects is outside the
  model (eq 6 turns each object about the centre of its circle of curvature
  there, which a flat surface does not have);
* a sliding (frictionless) finger violating condition (20),
  ``k_y - kappa~ f_x <= 0`` (:func:`graspstab.hessians.sliding_denominator`):
  the fingertip then sits at a maximum of its spring's energy along the
  surface (eq 17.b), so the grasp cannot be stable and the smallest
  eigenvalue of H says nothing about it.

Values no grasp can have (k <= 0, r <= 0, f_x < 0, kappa_co < 0,
kappa_c + kappa_f <= 0, anything non-finite) raise
:class:`~graspstab.errors.GraspError`, one line naming the axis or the
parameter; anything else the model itself rejects raises its GraspError,
prefixed with the parameters given.

>>> z = stability_map(1, x=("kappa_co", [0.0, 30.0, 80.0]), y=("phi", [0.8, 1.0]))
>>> z.shape, bool(np.isnan(z[0, 0])), bool(z[1, 1] > 0 > z[1, 2])
((2, 3), True, True)
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from . import paper
from .errors import GraspError
from .frames import finger_frame
from .hessians import sliding_denominator
from .stability import eigenvalues

#: The parameters a map, a boundary or a design may vary (eq 35, kappa_co and the objects' curvature kappa_c).
PARAMETERS = ("kappa_co", "phi", "f_x", "kappa_f", "k", "r", "kappa_c")
#: The SI unit of each parameter.
UNITS = {"kappa_co": "1/m", "phi": "rad", "f_x": "N", "kappa_f": "1/m", "k": "N/m", "r": "m", "kappa_c": "1/m"}
#: How figures write each parameter (matplotlib mathtext).
SYMBOLS = {"kappa_co": r"$\kappa_{co}$", "phi": r"$\phi$", "f_x": r"$f_x$", "kappa_f": r"$\kappa_f$",
           "k": r"$k$", "r": r"$r$", "kappa_c": r"$\kappa_c$"}
#: The range of each parameter when an axis is given by its name alone (SI units).
DEFAULT_RANGES = {"kappa_co": (0.0, 100.0), "phi": (0.3, 1.5), "f_x": (0.5, 10.0), "kappa_f": (50.0, 500.0),
                  "k": (100.0, 1000.0), "r": (0.01, 0.05), "kappa_c": (10.0, 200.0)}
#: The number of points of an axis given by its name alone.
DEFAULT_POINTS = 201
#: The measures a map can show.
MEASURES = ("eigenvalue", "unit-free")
#: Absolute tolerance of :func:`boundary` on the zero, in the x axis' unit.
BOUNDARY_XTOL = 1e-9
#: Points per axis of the coarse grid that starts :func:`most_stable` (one parameter, two parameters).
DESIGN_GRID = {1: 1001, 2: 81}
#: Colorbar labels of the two measures.
MEASURE_LABELS = {
    "eigenvalue": "smallest eigenvalue of H (mixed SI units: N/m, N, N m)",
    "unit-free": "unit-free margin: smallest eigenvalue of H v = \u03bb M v / mean k",
}


def label(name: str) -> str:
    """The axis label of a parameter: symbol and unit, e.g. '$\\kappa_{co}$ (1/m)'."""
    return f"{SYMBOLS[name]} ({UNITS[name]})"


# -- checking the input -------------------------------------------------------------------
def _check_case(case) -> int:
    if isinstance(case, bool) or case not in paper.CASES:
        raise GraspError("case", f"must be one of 1-6 of Table 1 (got {case!r})")
    return int(case)


def _check_name(name, what: str) -> str:
    if not isinstance(name, str) or name not in PARAMETERS:
        raise GraspError(what, f"unknown parameter {name!r} (choose from {', '.join(PARAMETERS)})")
    return name


def _check_values(name: str, values, what: str | None = None) -> np.ndarray:
    """The values of a parameter as a float array, or GraspError naming it (``what``, default the name)."""
    what = what or name
    try:
        arr = np.asarray(values, dtype=float)
    except (TypeError, ValueError):
        raise GraspError(what, f"must be numbers (got {values!r})") from None
    if not np.all(np.isfinite(arr)):
        raise GraspError(what, f"must be finite (got {arr[~np.isfinite(arr)].flat[0]})")
    rules = {"k": (arr <= 0, "must be > 0 N/m"), "r": (arr <= 0, "must be > 0 m"),
             "f_x": (arr < 0, "must be >= 0 N (a fingertip can only press)"),
             "kappa_co": (arr < 0, "must be >= 0 1/m (two concave objects cannot touch at one point)")}
    if name in rules:
        bad, rule = rules[name]
        if np.any(bad):
            raise GraspError(what, f"{rule} (got {arr[bad].flat[0]:g})")
    return arr


def _axis(axis, what: str) -> tuple[str, np.ndarray]:
    """(name, values) of an axis given as a name or as (name, values); values 1-D, strictly increasing."""
    if isinstance(axis, str):
        name = _check_name(axis, what)
        return name, np.linspace(*DEFAULT_RANGES[name], DEFAULT_POINTS)
    try:
        name, values = axis
    except (TypeError, ValueError):
        raise GraspError(what, f"must be a parameter name or (name, values) (got {axis!r})") from None
    name = _check_name(name, what)
    values = _check_values(name, values, f"{what} ({name})")
    if values.ndim != 1 or values.size < 1 or np.any(np.diff(values) <= 0):
        raise GraspError(f"{what} ({name})", "must be a 1-D array of strictly increasing values")
    return name, values


def _fixed(overrides: dict, varied: tuple[str, ...]) -> dict:
    """The overrides checked: known names, not also varied, finite scalars."""
    for name, value in overrides.items():
        _check_name(name, name)
        if name in varied:
            raise GraspError(name, "is varied (an axis or a bound): it cannot also be fixed")
        if np.ndim(value) != 0:
            raise GraspError(name, f"a fixed parameter must be one number (got shape {np.shape(value)})")
    if "kappa_co" not in varied and "kappa_co" not in overrides:
        raise GraspError("kappa_co", "not given: vary it or fix it, e.g. kappa_co=30")
    return {name: float(_check_values(name, value)) for name, value in overrides.items()}


def _two_axes(x, y) -> tuple[str, np.ndarray, str, np.ndarray]:
    xname, xs = _axis(x, "x")
    yname, ys = _axis(y, "y")
    if xname == yname:
        raise GraspError("x, y", f"the same parameter {xname!r} on both axes")
    return xname, xs, yname, ys


def fixed_values(overrides: dict, varied: tuple[str, ...] = ()) -> dict:
    """Every parameter not varied, with its value (eq 35, kappa_c = 1/r, or the override), SI units."""
    values = {**paper.PARAMETERS, **overrides}
    if "kappa_c" not in values and "r" not in varied:
        values["kappa_c"] = 1.0 / values["r"]
    return {name: values[name] for name in PARAMETERS if name in values and name not in varied}


# -- evaluating the example on a batch ---------------------------------------------------------
class _Evaluation(NamedTuple):
    values: np.ndarray  # the measure, NaN where the model does not apply, batch shape
    flat: np.ndarray  # kappa_co == 0 (bool, batch shape)
    sliding: np.ndarray  # a sliding finger violates condition (20) (bool, batch shape)


def _grasp(case: int, kappa_co, rest: dict):
    """example_grasp, with the model's own objections said in terms of the parameters."""
    try:
        return paper.example_grasp(case, kappa_co, **rest)
    except GraspError as exc:
        raise GraspError(", ".join(sorted(set(rest) | {"kappa_co"})),
                         f"these values give no grasp the model can analyse ({exc})") from None


def _evaluate(case: int, params: dict, measure: str = "eigenvalue") -> _Evaluation:
    """The measure at every point of a batch of parameters (arrays that broadcast together).

    ``params`` holds kappa_co and any override of :func:`graspstab.paper.example_grasp`, checked.
    Points outside the model are computed at a substitute (kappa_co = 1, f_x = 0), then set to NaN.
    """
    r = params.get("r", paper.PARAMETERS["r"])
    kappa_c = params.get("kappa_c", 1.0 / np.asarray(r))
    kappa_f = params.get("kappa_f", paper.PARAMETERS["kappa_f"])
    total = np.asarray(kappa_c + kappa_f)
    if np.any(total <= 0):
        raise GraspError("kappa_c + kappa_f", f"must be > 0 (got {total[total <= 0].flat[0]:g}): "
                         "the fingertip cannot touch the object at a single point")
    shape = np.broadcast_shapes(*(np.shape(v) for v in params.values()))
    # kappa_co takes the whole batch shape: graspstab.hessians assembles M_ij in the shape of the
    # finger's geometry and cannot add a force term of a larger shape (f_x on an axis of its own)
    kappa_co = np.broadcast_to(np.asarray(params["kappa_co"], float), shape)
    flat = kappa_co == 0
    if np.any(flat):
        kappa_co = np.where(flat, 1.0, kappa_co)
    rest = {name: v for name, v in params.items() if name != "kappa_co"}
    grasp = _grasp(case, kappa_co, rest)
    sliding = np.zeros(shape, bool)
    for i, _, f in grasp.fingers:
        if not f.friction:
            sliding = sliding | ~(sliding_denominator(finger_frame(grasp, i, f)) > 0)
    if np.any(sliding):  # f_x = 0 satisfies condition (20): k_y > 0
        f_x = np.asarray(rest.get("f_x", paper.PARAMETERS["f_x"]), float)
        grasp = _grasp(case, kappa_co, {**rest, "f_x": np.where(sliding, 0.0, f_x)})
    if measure == "eigenvalue":
        values = eigenvalues(grasp)[..., 0]
    else:
        from .margin import unit_free_margin

        values = unit_free_margin(grasp)
    values = np.where(flat | sliding, np.nan, np.broadcast_to(values, shape))
    return _Evaluation(values, flat, sliding)


def _grid_params(xname, xs, yname, ys, fixed) -> dict:
    return {**fixed, xname: xs[None, :], yname: ys[:, None]}


def _measure(measure) -> str:
    if measure not in MEASURES:
        raise GraspError("measure", f"must be one of {', '.join(MEASURES)} (got {measure!r})")
    return measure


# -- the map ---------------------------------------------------------------------------------
def stability_map(case: int, x="kappa_co", y="phi",
                  measure: str = "eigenvalue", **overrides) -> np.ndarray:
    """The smallest eigenvalue of the case's Hessian on the grid y x x, shape (len(ys), len(xs)).

    ``x`` and ``y`` are two different names of :data:`PARAMETERS`, each as
    ``(name, values)`` or a name alone (:data:`DEFAULT_RANGES`).  Rows are
    y, columns x, as ``contourf(xs, ys, Z)`` expects.  One batched call, no
    loop over the grid.  ``measure="unit-free"`` gives
    :func:`graspstab.margin.unit_free_margin` instead (a pure number, same
    sign).  NaN where kappa_co == 0 or a sliding finger violates condition
    (20) (see the module docstring).  Units: mixed SI (N/m, N, N m), as H.
    """
    return map_data(case, x, y, measure, with_boundary=False, **overrides).values


def _first_zero_rows(xs: np.ndarray, Z: np.ndarray, root):
    """For each row of Z (on the x grid xs), the first x where Z reaches zero; see :func:`boundary`.

    ``root(lo, hi, rows)`` refines brackets [lo, hi] of the given rows at once.  Returns the
    boundary (ny,) and whether each row's is a change of sign after a stable start (ny,).
    """
    n = Z.shape[0]
    valid = np.isfinite(Z)
    with np.errstate(invalid="ignore"):
        nonpos = valid & (Z <= 0)
    out, crossed = np.full(n, np.nan), np.zeros(n, bool)
    rows = np.flatnonzero(nonpos.any(1))
    if rows.size == 0:
        return out, crossed
    j = np.argmax(nonpos[rows], 1)
    first = np.argmax(valid[rows], 1)
    after_stable = (j > first) & valid[rows, np.maximum(j - 1, 0)]  # else at the start or after a NaN gap
    crossed[rows] = after_stable
    exact = ~after_stable | (Z[rows, j] == 0)
    out[rows[exact]] = xs[j[exact]]
    refine = ~exact
    if np.any(refine):
        out[rows[refine]] = root(xs[j[refine] - 1], xs[j[refine]], rows[refine])
    return out, crossed


def _refine(case: int, xname: str, yname: str, ys: np.ndarray, fixed: dict):
    """The root finder of :func:`boundary`: Chandrupatla's method on every bracket at once."""
    from scipy.optimize.elementwise import find_root

    def f(x, y):
        return _evaluate(case, {**fixed, xname: x, yname: y}).values

    def root(lo, hi, rows):
        res = find_root(f, (lo, hi), args=(ys[rows],),
                        tolerances={"xatol": BOUNDARY_XTOL, "xrtol": 0.0, "fatol": 0.0, "frtol": 0.0})
        return np.where(res.success, res.x, np.nan)

    return root


def boundary(case: int, x="kappa_co", y="phi", **overrides) -> np.ndarray:
    """The stability boundary: for each y, the first x where the smallest eigenvalue reaches zero, shape (len(ys),).

    The smallest eigenvalue is evaluated on the x grid (one batched call
    with :func:`stability_map`); in each row the first sign change is
    refined by Chandrupatla's bracketing method
    (``scipy.optimize.elementwise.find_root``, every row at once) to
    :data:`BOUNDARY_XTOL` absolute, in the unit of x.  As
    :func:`graspstab.paper.critical_curvature`: the first x where the model
    applies when the smallest eigenvalue is already <= 0 there (xs[0] unless
    it is NaN), NaN when it stays positive (a zero touched between two grid
    points without a change of sign is not seen).  NaN points (outside the
    model) are skipped: a zero is only bracketed between two neighbouring
    points where the model applies; after a NaN gap the first point <= 0 is
    returned as it is.
    """
    return map_data(case, x, y, **overrides).boundary


class StabilityMap(NamedTuple):
    """A map of one case: the grid, the measure on it, why points are blank, the boundary."""

    case: int  # the case of Table 1
    x: str  # name of the x parameter (columns)
    xs: np.ndarray  # its values, (nx,), SI unit UNITS[x]
    y: str  # name of the y parameter (rows)
    ys: np.ndarray  # its values, (ny,), SI unit UNITS[y]
    measure: str  # "eigenvalue" (mixed SI units) or "unit-free" (a pure number)
    values: np.ndarray  # the measure, (ny, nx), NaN where the model does not apply
    flat: np.ndarray  # kappa_co == 0 there (bool, (ny, nx))
    sliding: np.ndarray  # a sliding finger violates condition (20) there (bool, (ny, nx))
    boundary: np.ndarray | None  # first x of each row where the smallest eigenvalue reaches zero, (ny,), or None
    crossed: np.ndarray | None  # the row's boundary is a change of sign after a stable start (bool, (ny,))
    fixed: dict  # every other parameter and its value, SI units

    @property
    def blank(self) -> int:
        """The number of grid points left blank (NaN) because the model does not apply."""
        return int(np.count_nonzero(self.flat | self.sliding))


def map_data(case: int, x="kappa_co", y="phi", measure: str = "eigenvalue", with_boundary: bool = True,
             **overrides) -> StabilityMap:
    """The map of :func:`stability_map` with its :func:`boundary` and the reasons for blank points, in one go.

    The boundary is bracketed on the smallest eigenvalue of the same grid
    (computed once; for ``measure="unit-free"`` the eigenvalues are
    computed besides the margin).
    """
    case, measure = _check_case(case), _measure(measure)
    xname, xs, yname, ys = _two_axes(x, y)
    fixed = _fixed(overrides, (xname, yname))
    ev = _evaluate(case, _grid_params(xname, xs, yname, ys, fixed), measure)
    bnd = None, None
    if with_boundary:
        lam = ev.values if measure == "eigenvalue" else _evaluate(
            case, _grid_params(xname, xs, yname, ys, fixed)).values
        bnd = _first_zero_rows(xs, lam, _refine(case, xname, yname, ys, fixed))
    return StabilityMap(case, xname, xs, yname, ys, measure, ev.values, ev.flat, ev.sliding, *bnd,
                        fixed_values(fixed, (xname, yname)))


# -- the most stable design --------------------------------------------------------------------
def _param_property(name: str):
    return property(lambda self: self.parameters[name], doc=f"{name} at the optimum, {UNITS[name]}.")


class Design(NamedTuple):
    """The most stable grasp of a case within bounds: :func:`most_stable`.

    Every parameter is also an attribute (``design.phi``, ``design.f_x`` ...).
    """

    case: int  # the case of Table 1
    parameters: dict  # every parameter of the example at the optimum, SI units (UNITS), kappa_co included
    varied: tuple  # the names optimised within the bounds, in their order
    smallest_eigenvalue: float  # of H at the optimum, mixed SI units (N/m, N, N m): what is maximised
    unit_free_margin: float  # graspstab.margin.unit_free_margin at the optimum, a pure number
    stable: bool  # graspstab.is_stable at the optimum: G = 0, condition (20), H positive definite

    kappa_co = _param_property("kappa_co")
    phi = _param_property("phi")
    f_x = _param_property("f_x")
    kappa_f = _param_property("kappa_f")
    k = _param_property("k")
    r = _param_property("r")
    kappa_c = _param_property("kappa_c")


def _bounds(bounds) -> dict:
    try:
        items = list(dict(bounds).items())
    except (TypeError, ValueError):
        raise GraspError("bounds", f"must be a dict NAME: (lo, hi) (got {bounds!r})") from None
    if not 1 <= len(items) <= 2:
        raise GraspError("bounds", f"must name one or two parameters (got {len(items)})")
    out = {}
    for name, pair in items:
        _check_name(name, "bounds")
        lohi = _check_values(name, pair, f"bounds[{name!r}]")
        if lohi.shape != (2,) or not lohi[0] < lohi[1]:
            raise GraspError(f"bounds[{name!r}]", f"must be (lo, hi) with lo < hi (got {pair!r})")
        out[name] = (float(lohi[0]), float(lohi[1]))
    return out


def most_stable(case: int, bounds: dict, measure: str = "eigenvalue", **overrides) -> Design:
    """The parameters within ``bounds`` that maximise the smallest eigenvalue of H, as a :class:`Design`.

    ``measure="unit-free"`` maximises :func:`graspstab.margin.unit_free_margin`
    instead, which does not depend on the units of the paper's coordinates.

    ``bounds`` maps one or two names of :data:`PARAMETERS` to (lo, hi), e.g.
    ``{"phi": (0.3, 1.5), "f_x": (0.5, 10.0)}``; the other parameters keep
    eq (35) or the overrides (kappa_co, when not bounded, must be given).
    Points outside the model (condition (20) violated, kappa_co = 0) count
    as -inf.  A batched coarse grid (:data:`DESIGN_GRID` points a side)
    picks the three best starting points; bounded Nelder-Mead
    (``scipy.optimize.minimize``, in coordinates scaled to [0, 1]) refines
    each, and the best point seen is returned: never worse than the grid.
    """
    from scipy.optimize import minimize

    from .margin import unit_free_margin
    from .stability import eigenvalues, is_stable

    case, measure = _check_case(case), _measure(measure)
    bounds = _bounds(bounds)
    names = tuple(bounds)
    fixed = _fixed(overrides, names)
    lo = np.array([bounds[n][0] for n in names])
    span = np.array([bounds[n][1] for n in names]) - lo
    n = DESIGN_GRID[len(names)]
    u = np.linspace(0.0, 1.0, n)
    axes = [u[:, None], u[None, :]] if len(names) == 2 else [u]
    grid = {name: lo[a] + span[a] * axes[a] for a, name in enumerate(names)}
    score = np.nan_to_num(_evaluate(case, {**fixed, **grid}, measure).values, nan=-np.inf)
    score = np.broadcast_to(score, (n,) * len(names))
    if not np.any(np.isfinite(score)):
        raise GraspError("bounds", "the model does not apply anywhere within them (condition (20) or kappa_co = 0)")

    def point(v):
        return {name: float(lo[a] + span[a] * v[a]) for a, name in enumerate(names)}

    def objective(v):
        lam = float(_evaluate(case, {**fixed, **point(np.clip(v, 0.0, 1.0))}, measure).values)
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
    values = {**fixed_values(fixed, names), **point(best_v)}
    if "kappa_c" not in values:  # r was varied: kappa_c follows it
        values["kappa_c"] = 1.0 / values["r"]
    values = {name: values[name] for name in PARAMETERS}
    grasp = paper.example_grasp(case, values["kappa_co"], **{n: values[n] for n in paper.OVERRIDES})
    return Design(case, values, names, float(eigenvalues(grasp)[0]), float(unit_free_margin(grasp)),
                  bool(is_stable(grasp)))


# -- the figure ------------------------------------------------------------------------------------
def _levels(values: np.ndarray):
    """Contour levels at round numbers on both sides of zero, the norm centred at zero, the colorbar's extension."""
    from matplotlib.colors import TwoSlopeNorm
    from matplotlib.ticker import MaxNLocator

    finite = values[np.isfinite(values)]
    zmin, zmax = (float(finite.min()), float(finite.max())) if finite.size else (-1.0, 1.0)
    scale = max(abs(zmin), abs(zmax)) or 1.0
    neg = finite[finite < 0]
    # near the edge of condition (20) the smallest eigenvalue dives to -inf: keep a few such
    # points from flattening the colours of the rest
    low = max(zmin, 1.25 * float(np.quantile(neg, 0.1))) if neg.size else 0.0
    high = zmax if zmax > 0 else 0.0
    locator = MaxNLocator(nbins=8, steps=[1, 2, 2.5, 5, 10])
    below = locator.tick_values(low, 0.0)[:-1] if low < 0 else np.empty(0)
    above = locator.tick_values(0.0, high)[1:] if high > 0 else np.empty(0)
    below = below[max(np.searchsorted(below, low, side="right") - 1, 0):]  # the first level at or below low
    above = above[:np.searchsorted(above, high) + 1]  # the last level at or above high
    levels = np.concatenate([below, [0.0], above])
    if levels.size < 2:  # a map of zeros
        levels = np.array([-scale, 0.0, scale])
    extend = {(False, False): "neither", (True, False): "min", (False, True): "max", (True, True): "both"}[
        (zmin < levels[0], zmax > levels[-1])]
    half = max(-levels[0], levels[-1])  # a one-sided map keeps the colours of a two-sided one
    vmin, vmax = (levels[0], levels[-1]) if levels[0] < 0 < levels[-1] else (-half, half)
    return levels, TwoSlopeNorm(vcenter=0.0, vmin=vmin, vmax=vmax), extend


def _fmt(value: float) -> str:
    return f"{value:.4g}"


def figure_from(data: StabilityMap, optimum: Design | None = None):
    """Draw a computed :class:`StabilityMap`: the work of :func:`map_figure` after the numbers."""
    import matplotlib.pyplot as plt
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch, Rectangle

    if data.xs.size < 2 or data.ys.size < 2:
        raise GraspError("x, y", f"a map figure needs 2 or more values on each axis (got {data.xs.size} x "
                         f"{data.ys.size})")
    fig, ax = plt.subplots(figsize=(8.0, 5.6), facecolor="white", layout="constrained")
    ax.set_facecolor("white")
    xs, ys, Z = data.xs, data.ys, data.values
    handles = []
    flat_hatch, sliding_hatch = "\\\\\\", "///"
    if np.any(data.sliding):
        handles.append(Patch(facecolor="0.9", edgecolor="0.55", hatch=sliding_hatch,
                             label="blank: a sliding finger violates condition (20), $k - \\tilde\\kappa f_x \\leq 0$"))
    if np.any(data.flat):
        handles.append(Patch(facecolor="0.9", edgecolor="0.55", hatch=flat_hatch,
                             label="blank: $\\kappa_{co} = 0$, a flat contact is outside the model"))
    if handles:  # the map is drawn over a hatched grey ground: it shows wherever the map is blank
        ax.add_patch(Rectangle((0, 0), 1, 1, transform=ax.transAxes, facecolor="0.9", edgecolor="0.55",
                               hatch=handles[0].get_hatch(), lw=0, zorder=0))
    if np.any(data.flat) and np.any(data.sliding) and "kappa_co" in (data.x, data.y):
        span = ax.axvspan if data.x == "kappa_co" else ax.axhspan
        grid = xs if data.x == "kappa_co" else ys
        span(grid[0], grid[1], facecolor="0.9", edgecolor="0.55", hatch=flat_hatch, lw=0, zorder=0.5)
    levels, norm, extend = _levels(Z)
    filled = ax.contourf(xs, ys, Z, levels=levels, norm=norm, cmap="RdBu", extend=extend, zorder=1)
    bar = fig.colorbar(filled, ax=ax, pad=0.02)
    bar.set_label(MEASURE_LABELS[data.measure] + "\n< 0: unstable (red), > 0: stable (blue)")
    ticks = np.unique(np.concatenate([levels[levels < 0][::-2], [0.0], levels[levels > 0][1::2]]))
    bar.set_ticks(ticks, labels=[f"{t:.4g}" for t in ticks])
    if np.any(Z[np.isfinite(Z)] > 0) and np.any(Z[np.isfinite(Z)] < 0):
        ax.contour(xs, ys, Z, levels=[0.0], colors="0.25", linewidths=0.8, linestyles=":", zorder=2)
        handles.append(Line2D([], [], color="0.25", lw=0.8, ls=":", label="zero of the map on the grid"))
    if data.boundary is not None:
        # rows unstable from their first point (or after a blank gap) have no crossing to draw
        drawn = np.where(data.crossed, data.boundary, np.nan)
        text = (f"boundary: first {SYMBOLS[data.x]} where the smallest eigenvalue reaches 0" if np.any(data.crossed)
                else f"boundary: none (no change of sign from stable to unstable along {SYMBOLS[data.x]})")
        (line,) = ax.plot(drawn, ys, color="black", lw=2.0, zorder=3, label=text)
        handles.append(line)
    if optimum is not None:
        px, py = optimum.parameters[data.x], optimum.parameters[data.y]
        text = f"most stable: smallest eigenvalue {_fmt(optimum.smallest_eigenvalue)}"
        (mark,) = ax.plot([px], [py], marker="*", ms=15, color="gold", mec="black", mew=1.0, ls="none",
                          zorder=4, clip_on=False, label=text)
        handles.append(mark)
    ax.set_xlim(xs[0], xs[-1])
    ax.set_ylim(ys[0], ys[-1])
    ax.set_xlabel(label(data.x))
    ax.set_ylabel(label(data.y))
    fig.legend(handles=handles, loc="outside lower center", fontsize=8, ncol=2, frameon=False)
    fixed = ", ".join(f"{SYMBOLS[n]} = {_fmt(v)} {UNITS[n]}" for n, v in data.fixed.items())
    if "kappa_c" not in data.fixed and "kappa_c" not in (data.x, data.y):
        fixed += ", $\\kappa_c = 1/r$"
    ax.set_title(f"Case {data.case} of Table 1: H = {paper.hessian_expression(data.case)}\n{fixed}", fontsize=10)
    return fig


def map_figure(case: int, x="kappa_co", y="phi", measure: str = "eigenvalue", optimum: Design | None = None,
               **overrides):
    """The stability map of a case as a matplotlib Figure: filled contours centred at zero, the boundary, blanks.

    Red is unstable (smallest eigenvalue < 0), blue stable, white near zero
    (a diverging colormap with ``matplotlib.colors.TwoSlopeNorm`` at
    0); the :func:`boundary` is the black line, the grid's zero contour a
    dotted one; points outside the model are hatched grey, with a legend
    entry saying why.  ``optimum`` (a :class:`Design`) is marked with a star.
    """
    return figure_from(map_data(case, x, y, measure, **overrides), optimum)


def overview_figure(x="kappa_co", y="phi", points: int = 101, **overrides):
    """Where each case of Table 1 is stable over two parameters: six small maps side by side.

    Each panel colours the grid by the sign of the smallest eigenvalue (blue
    stable, red unstable, grey where the model does not apply) and draws the
    computed :func:`boundary`; axes as :func:`map_figure`.  ``points`` per axis.
    """
    import matplotlib.pyplot as plt
    from matplotlib.colors import ListedColormap
    from matplotlib.patches import Patch

    def axis(a):
        name = a if isinstance(a, str) else a[0]
        values = np.linspace(*DEFAULT_RANGES[name], points) if isinstance(a, str) else a[1]
        return name, np.asarray(values, float)

    (xname, xs), (yname, ys) = axis(x), axis(y)
    fig, axes = plt.subplots(2, 3, figsize=(11.0, 6.6), sharex=True, sharey=True, facecolor="white",
                             layout="constrained")
    colours = ListedColormap(["#d6604d", "#4393c3"])
    for ax, case in zip(axes.flat, paper.CASES, strict=True):
        data = map_data(case, (xname, xs), (yname, ys), **overrides)
        ax.set_facecolor("0.85")  # blank points show the background
        ax.pcolormesh(xs, ys, np.where(np.isfinite(data.values), data.values > 0, np.nan), cmap=colours,
                      vmin=0, vmax=1, shading="nearest", rasterized=True)
        if data.boundary is not None and np.any(data.crossed):
            ax.plot(np.where(data.crossed, data.boundary, np.nan), ys, color="black", lw=1.6)
        ax.set_title(f"case {case}: {paper.hessian_expression(case)}", fontsize=8)
        ax.set_xlim(xs[0], xs[-1])
        ax.set_ylim(ys[0], ys[-1])
    for ax in axes[-1]:
        ax.set_xlabel(label(xname))
    for ax in axes[:, 0]:
        ax.set_ylabel(label(yname))
    fig.legend(handles=[Patch(color="#4393c3", label="stable"), Patch(color="#d6604d", label="unstable"),
                        Patch(color="0.85", label="outside the model (condition (20), or kappa_co = 0)"),
                        plt.Line2D([], [], color="black", lw=1.6, label="computed boundary")],
               loc="outside lower center", ncol=4, fontsize=8, frameon=False)
    return fig
