"""Grasp design: where the paper's example is stable, how stable, and its most stable parameters.

The paper ends (section 6) with "Our results can be applied to a design
problem of the grasp parameters for making stable grasp".  This module is
that design problem for the example of section 5 (:func:`graspstab.paper.example.example_grasp`):

* :func:`stability_map`: the smallest eigenvalue of the case's Hessian (or
  the unit-free margin of :mod:`graspstab.design.margin`) over a grid of two
  parameters, one batched call;
* :func:`boundary`: for each value of the second parameter, the first value
  of the first one at which the smallest eigenvalue reaches zero, by
  vectorised root finding (not read off the grid);
* :func:`~graspstab.design.search.most_stable`: the parameters within bounds that maximise the
  smallest eigenvalue (a :class:`~graspstab.design.search.Design`);
* :func:`~graspstab.design.plots.map_figure`: the map drawn, with its boundary and the optimum.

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
  ``k_y - kappa~ f_x <= 0`` (:func:`graspstab.core.hessians.sliding_margin`):
  the fingertip then sits at a maximum of its spring's energy along the
  surface (eq 17.b), so the grasp cannot be stable and the smallest
  eigenvalue of H says nothing about it.

Values no grasp can have (k <= 0, r <= 0, f_x < 0, kappa_co < 0,
kappa_c + kappa_f <= 0, anything non-finite) raise
:class:`~graspstab.errors.GraspError`, one line naming the axis or the
parameter; anything else the model itself rejects raises its GraspError,
prefixed with the parameters given.  The symbols are those of the
notation page, :doc:`/book/notation`.

>>> x, y = ("kappa_co", [0.0, 30.0, 80.0]), ("phi", [0.8, 1.0])
>>> z = stability_map(1, x=x, y=y)
>>> z.shape, bool(np.isnan(z[0, 0])), bool(z[1, 1] > 0 > z[1, 2])
((2, 3), True, True)
"""

from __future__ import annotations

import re
from typing import NamedTuple

import numpy as np
from scipy.optimize.elementwise import find_root

from .. import paper
from ..core.hessians import assembled, chunked
from ..core.metric import motion_metric, stiffness_scale
from ..core.stability import _smallest_scaled, decide, eigvalsh_finite, first_crossings, generalized_eigh
from ..errors import GraspError, describe
from ..paper.example import check_parameter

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
MEASURES = ("eigenvalue", "unit-free", "verdict")
#: Absolute tolerance of the refined edge points of :func:`map_data` (``edges``), in the x axis' unit.
BOUNDARY_XTOL = 1e-9
#: Points per axis of the grid that starts :func:`~graspstab.design.search.most_stable` (one, two parameters).
DESIGN_GRID = {1: 1001, 2: 81}
#: Colorbar labels of the two measures.
MEASURE_LABELS = {
    "eigenvalue": "smallest eigenvalue of H (mixed SI units: N/m, N, N m)",
    "unit-free": "unit-free margin: smallest eigenvalue of H v = \u03bb M v / mean k",
    "verdict": "H positive definite (1), not (-1), undecided in float64 (0)",
}


def label(name: str) -> str:
    """The axis label of a parameter: symbol and unit, e.g. '$\\kappa_{co}$ (1/m)'.

    Parameters
    ----------
    name : str
        A name of :data:`PARAMETERS`.

    Returns
    -------
    str
        Its matplotlib mathtext symbol (:data:`SYMBOLS`) and its SI unit
        (:data:`UNITS`) in parentheses.
    """
    return f"{SYMBOLS[name]} ({UNITS[name]})"


# -- checking the input -------------------------------------------------------------------
def _check_case(case) -> int:
    return paper.example.check_case(case)


def _check_name(name, what: str) -> str:
    if not isinstance(name, str) or name not in PARAMETERS:
        raise GraspError(what, f"unknown parameter {describe(name)} (choose from {', '.join(PARAMETERS)})")
    return name


def _check_values(name: str, values, what: str | None = None) -> np.ndarray:
    """The values of a parameter as a float array, or GraspError naming it (``what``, default the name).

    Besides the rules below, each value must lie in the example's range of the parameter
    (:data:`graspstab.paper.example.RANGES`; kappa_co may also be 0, a blank point).
    """
    what = what or name
    try:
        arr = np.asarray(values, dtype=float)
    except (TypeError, ValueError, OverflowError):
        raise GraspError(what, f"must be numbers (got {describe(values)})") from None
    if not np.all(np.isfinite(arr)):
        raise GraspError(what, f"must be finite (got {arr[~np.isfinite(arr)].flat[0]})")
    rules = {"k": (arr <= 0, "must be > 0 N/m"), "r": (arr <= 0, "must be > 0 m"),
             "f_x": (arr < 0, "must be >= 0 N (a fingertip can only press)"),
             "kappa_co": (arr < 0, "must be >= 0 1/m (two concave objects cannot touch at one point)")}
    if name in rules:
        bad, rule = rules[name]
        if np.any(bad):
            raise GraspError(what, f"{rule} (got {arr[bad].flat[0]:g})")
    return check_parameter(name, arr, what, flat_ok=name == "kappa_co")


def _axis(axis, what: str) -> tuple[str, np.ndarray]:
    """(name, values) of an axis given as a name or as (name, values); values 1-D, strictly increasing."""
    if isinstance(axis, str):
        name = _check_name(axis, what)
        return name, np.linspace(*DEFAULT_RANGES[name], DEFAULT_POINTS)
    try:
        name, values = axis
    except (TypeError, ValueError):
        raise GraspError(what, f"must be a parameter name or (name, values) (got {describe(axis)})") from None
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
        try:
            shape = np.shape(value)
        except ValueError:  # ragged nesting
            shape = None
        if shape != ():
            raise GraspError(name, f"a fixed parameter must be one number (got {describe(value)})")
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
    """Every parameter not varied, with its value (eq 35, kappa_c = 1/r, or the override), SI units.

    Parameters
    ----------
    overrides : dict
        Parameter name -> value (SI units) replacing eq (35); not
        checked here.
    varied : tuple of str
        The names varied (axes or bounds): left out of the result, and
        kappa_c is not derived from r when r is varied.

    Returns
    -------
    dict
        Name -> value (SI units, :data:`UNITS`) of each name of
        :data:`PARAMETERS` that is fixed, in that order; kappa_co only
        when it is an override.
    """
    values = paper.example.parameter_values(overrides, varied)
    return {name: values[name] for name in PARAMETERS if name in values}


# -- evaluating the example on a batch ---------------------------------------------------------
class _Evaluation(NamedTuple):
    values: np.ndarray  # the measure, NaN where the model does not apply, batch shape
    decision: np.ndarray  # the verdict on H: 1 positive definite, -1 not, 0 undecided, NaN outside the model
    flat: np.ndarray  # kappa_co == 0 (bool, batch shape)
    violates_20: np.ndarray  # a sliding finger violates condition (20) (bool, batch shape)


def _grasp(case: int, kappa_co, rest: dict):
    """example_grasp, with the model's own objections said in terms of the parameters."""
    try:
        return paper.example_grasp(case, kappa_co, **rest)
    except GraspError as exc:
        names = {n.strip() for n in re.split(r"[,+]", exc.field)}
        if names <= set(PARAMETERS):  # the example already names the parameters at fault
            raise
        raise GraspError(", ".join(sorted(set(rest) | {"kappa_co"})),
                         f"these values give no grasp the model can analyse ({exc})") from None


def _example(case: int, params: dict):
    """The example grasp at a batch of parameters, kappa_co = 0 replaced by 1 (and reported)."""
    shape = np.broadcast_shapes(*(np.shape(v) for v in params.values()))
    kappa_co = np.broadcast_to(np.asarray(params["kappa_co"], float), shape)
    flat = kappa_co == 0
    if np.any(flat):  # a flat contact between the objects is outside the model: blank, computed at 1
        kappa_co = np.where(flat, 1.0, kappa_co)
    grasp = _grasp(case, kappa_co, {name: v for name, v in params.items() if name != "kappa_co"})
    return grasp, flat, shape


def _evaluate(case: int, params: dict, measure: str = "eigenvalue", decision: bool = True) -> _Evaluation:
    """The measure and the verdict at every point of a batch of parameters (arrays that broadcast together).

    ``params`` holds kappa_co and any override of :func:`graspstab.paper.example.example_grasp`, checked.
    Where the model does not apply (kappa_co = 0, condition (20) violated) both are NaN.  Without
    ``decision`` the verdict is not taken (``decision`` then holds 0 where the model applies): what
    :func:`~graspstab.design.search.most_stable` needs.

    One pass of the fused assembly (:func:`graspstab.core.hessians.assembled`) gives, chunk by chunk,
    H, its bound and condition (20) at every sliding finger; the verdict (the sign-only route of
    :func:`graspstab.core.stability.decide`), the smallest eigenvalue (as
    :func:`graspstab.core.stability.eigenvalues`) or the unit-free margin (as
    :func:`graspstab.design.margin.unit_free_margin`, against the metric of the whole batch) are
    read off it: the same numbers as those functions give, with the grasp assembled once.
    """
    grasp, flat, shape = _example(case, params)
    batch = grasp.batch_shape
    verdict = np.zeros(batch, np.int8)
    values = np.full(batch, np.nan) if measure in ("eigenvalue", "unit-free") else None
    unit_free = measure == "unit-free"
    if unit_free:  # the metric and the stiffness scale do not need H: the whole batch at once
        M, scale = motion_metric(grasp), stiffness_scale(grasp)
    take = decision or measure == "verdict"
    for index, a in assembled(grasp, gradient=False, bound=take, symmetric=unit_free):
        v = decide(a.H, a.H_bound) if take else np.zeros(a.H.shape[2:], np.int8)
        for d in a.sliding_margin:
            v[~(d > 0)] = 2
        verdict[index] = v
        if measure == "eigenvalue":
            values[index] = eigvalsh_finite(np.moveaxis(a.H, (0, 1), (-2, -1)))[..., 0]
        elif unit_free:
            H = np.moveaxis(a.H, (0, 1), (-2, -1))
            values[index] = generalized_eigh(H, M[index])[..., 0] / scale[index]
    verdict = np.broadcast_to(verdict, shape)
    blank = flat | (verdict == 2)
    decision = np.where(blank, np.nan, verdict)
    if values is None:  # "verdict": the sign-only route alone
        values = decision
    values = np.where(blank, np.nan, np.broadcast_to(values, shape))
    return _Evaluation(values, decision, flat, blank & ~flat)


def _scaled_smallest(case: int, params: dict) -> np.ndarray:
    """The smallest eigenvalue of the scaled Hessian (the sign of H's), NaN outside the model: for the roots.

    One pass of the fused assembly, as :func:`graspstab.core.stability.smallest_scaled_eigenvalue`
    with condition (20) read off the same chunks.
    """
    grasp, flat, shape = _example(case, params)

    def block(a):
        lam = _smallest_scaled(a.H, a.H_bound)[0]
        for d in a.sliding_margin:
            lam[~(d > 0)] = np.nan
        return lam

    lam = np.broadcast_to(chunked(grasp, block, (), gradient=False, bound=True, symmetric=False), shape)
    return np.where(flat, np.nan, lam)


def _grid_params(xname, xs, yname, ys, fixed) -> dict:
    return {**fixed, xname: xs[None, :], yname: ys[:, None]}


def _measure(measure) -> str:
    if measure not in MEASURES:
        raise GraspError("measure", f"must be one of {', '.join(MEASURES)} (got {describe(measure)})")
    return measure


# -- the map ---------------------------------------------------------------------------------
def stability_map(case: int, x="kappa_co", y="phi",
                  measure: str = "eigenvalue", **overrides) -> np.ndarray:
    """The smallest eigenvalue of the case's Hessian on the grid y x x, shape (len(ys), len(xs)).

    ``x`` and ``y`` are two different names of :data:`PARAMETERS`, each as
    ``(name, values)`` or a name alone (:data:`DEFAULT_RANGES`).  Rows are
    y, columns x, as ``contourf(xs, ys, Z)`` expects.  One batched call, no
    loop over the grid.  ``measure="unit-free"`` gives
    :func:`graspstab.design.margin.unit_free_margin` instead (a pure number, same
    sign).  NaN where kappa_co == 0 or a sliding finger violates condition
    (20) (see the module docstring).  Units: mixed SI (N/m, N, N m), as H.

    Parameters
    ----------
    case : int
        The case of Table 1, 1 to 6.
    x, y : str or (str, array_like)
        The parameters of the columns and of the rows: a name of
        :data:`PARAMETERS`, or (name, values) with 1-D strictly
        increasing values in its SI unit (:data:`UNITS`).
    measure : str
        One of :data:`MEASURES`: "eigenvalue" (the smallest eigenvalue
        of H), "unit-free" (the unit-free margin) or "verdict" (1 H
        positive definite, -1 not, 0 undecided in float64).
    \\*\\*overrides : float
        Fixed values of other parameters of :data:`PARAMETERS` (SI
        units), each one number; kappa_co must be an axis or one of
        them.

    Returns
    -------
    numpy.ndarray
        Shape ``(len(ys), len(xs))``; "eigenvalue" in the mixed SI
        units of H (N/m, N, N m: the number depends on the unit of
        length, its sign does not), "unit-free" and "verdict"
        dimensionless; NaN where the model does not apply.

    Raises
    ------
    GraspError
        One line naming the axis or parameter whose value no grasp can
        have, or the parameters given when the model rejects them.
    """
    return map_data(case, x, y, measure, with_boundary=False, **overrides).values


def boundary(case: int, x="kappa_co", y="phi", **overrides) -> np.ndarray:
    """The stability boundary: for each y, the first x where H stops being positive definite, shape (len(ys),).

    The verdict is taken on the x grid (one batched call, the sign-only
    route of :func:`graspstab.core.stability.decide`); in each row the first
    change from stable to unstable is refined on the scaled smallest
    eigenvalue by :func:`graspstab.core.crossings.first_crossings` (the one
    root finder of graspstab, also behind
    :func:`graspstab.paper.example.critical_curvature`) to
    :data:`graspstab.core.crossings.ROOT_XTOL` (1e-10) absolute, in the unit
    of x.  xs[j] itself when no decided-stable point precedes it (the row
    starts unstable or undecided where the model applies) or a NaN gap
    (points outside the model) separates them; NaN when no point is decided
    unstable (a zero touched between two grid points without a change of
    sign is not seen).

    Parameters
    ----------
    case : int
        The case of Table 1, 1 to 6.
    x, y : str or (str, array_like)
        The parameter searched along (x) and the one of the rows (y),
        as in :func:`stability_map`.
    \\*\\*overrides : float
        Fixed values of other parameters (SI units), as in
        :func:`stability_map`.

    Returns
    -------
    numpy.ndarray
        Shape ``(len(ys),)``, in the SI unit of x (:data:`UNITS`); NaN
        where the row has no decided unstable point.
    """
    return map_data(case, x, y, **overrides).boundary


class StabilityMap(NamedTuple):
    """A map of one case: the grid, the measure on it, why points are blank, the boundary."""

    case: int  # the case of Table 1
    x: str  # name of the x parameter (columns)
    xs: np.ndarray  # its values, (nx,), SI unit UNITS[x]
    y: str  # name of the y parameter (rows)
    ys: np.ndarray  # its values, (ny,), SI unit UNITS[y]
    measure: str  # "eigenvalue" (mixed SI units), "unit-free" (a pure number) or "verdict" (1, -1, 0)
    values: np.ndarray  # the measure, (ny, nx), NaN where the model does not apply
    flat: np.ndarray  # kappa_co == 0 there (bool, (ny, nx))
    violates_20: np.ndarray  # a sliding finger violates condition (20) there (bool, (ny, nx))
    boundary: np.ndarray | None  # first x of each row where the smallest eigenvalue reaches zero, (ny,), or None
    crossed: np.ndarray | None  # the row's boundary is a change of sign after a stable start (bool, (ny,))
    fixed: dict  # every other parameter and its value, SI units
    edges: list | None = None  # every edge of the stable region in the plotted range: polylines, each (k, 2) of (x, y)

    def edge_crossings(self, x: float | None = None, y: float | None = None) -> np.ndarray:
        """Where the edges of the stable region cross the line x = ``x`` (their y) or y = ``y`` (their x), sorted.

        Linear between the refined points of each edge; empty when the map has no edge there.

        Parameters
        ----------
        x : float or None
            The line x = ``x``, in the unit of the map's x parameter.
        y : float or None
            The line y = ``y``, in the unit of the map's y parameter;
            give exactly one of ``x`` and ``y``.

        Returns
        -------
        numpy.ndarray
            Shape ``(k,)``, ascending: the y values (unit of y) where the
            edges cross x = ``x``, or the x values (unit of x) where
            they cross y = ``y``; ``(0,)`` when :attr:`edges` is None or
            no edge crosses.

        Raises
        ------
        GraspError
            When both or neither of ``x`` and ``y`` are given.
        """
        if (x is None) == (y is None):
            raise GraspError("x, y", "give one of them: the line x = value or the line y = value")
        axis, at = (0, float(x)) if x is not None else (1, float(y))
        out = []
        for e in self.edges or ():
            a = e[:, axis] - at
            k = np.flatnonzero((a[:-1] < 0) != (a[1:] < 0))
            t = a[k] / (a[k] - a[k + 1])
            out += list(e[k, 1 - axis] + t * (e[k + 1, 1 - axis] - e[k, 1 - axis]))
        return np.sort(np.asarray(out, float))

    @property
    def blank(self) -> int:
        """The number of grid points left blank (NaN) because the model does not apply."""
        return int(np.count_nonzero(self.flat | self.violates_20))


def _edge_lines(xs: np.ndarray, ys: np.ndarray, Z: np.ndarray, f) -> list:
    """Every zero line of Z on the grid (rows ys, columns xs), each vertex refined by root finding.

    The zero lines of the map are traced on the grid (``contourpy``, the contour routine of
    matplotlib): every grid segment, along x or along y, whose two ends have opposite signs
    holds one vertex.  Each vertex is then moved to the zero of ``f(x, y)`` (arrays of points)
    on its own segment by Chandrupatla's method (``scipy.optimize.elementwise.find_root``, every
    vertex at once) to :data:`BOUNDARY_XTOL`.  So every edge of the stable region that the grid
    resolves is drawn, whichever way it runs (across the rows, along them, closed), each of its
    points an exact zero.  NaN points (outside the model) end a line.  A grid of
    one row or one column has no lines: an empty list.
    """
    import contourpy  # contourpy (graspstab[plot], with matplotlib) only when a boundary is drawn

    Zm = np.ma.masked_invalid(np.asarray(Z, float))
    if min(Zm.shape) < 2:  # one row or one column: no line to trace (the boundary of each row is still found)
        return []
    if Zm.count() == 0 or not (np.ma.max(Zm) > 0 and np.ma.min(Zm) < 0):
        return []
    lines = [ln for ln in contourpy.contour_generator(xs, ys, Zm).lines(0.0) if len(ln) >= 2]
    if not lines:
        return []
    pts = np.concatenate(lines)
    # which grid segment each vertex lies on: a row (y on the grid, x between two columns) or a column
    r = np.clip(np.searchsorted(ys, pts[:, 1]), 0, ys.size - 1)
    r = np.where((r > 0) & (np.abs(ys[r - 1] - pts[:, 1]) < np.abs(ys[r] - pts[:, 1])), r - 1, r)
    c = np.clip(np.searchsorted(xs, pts[:, 0]), 0, xs.size - 1)
    c = np.where((c > 0) & (np.abs(xs[c - 1] - pts[:, 0]) < np.abs(xs[c] - pts[:, 0])), c - 1, c)
    dy = np.abs(ys[r] - pts[:, 1]) / (np.ptp(ys) or 1.0)
    dx = np.abs(xs[c] - pts[:, 0]) / (np.ptp(xs) or 1.0)
    on_row = dy <= dx  # on a grid row: x varies between two columns
    out = pts.copy()
    for along_x in (True, False):
        sel = np.flatnonzero(on_row == along_x)
        if not sel.size:
            continue
        grid, fixed_at = (xs, ys[r[sel]]) if along_x else (ys, xs[c[sel]])
        v = pts[sel, 0] if along_x else pts[sel, 1]
        i = np.clip(np.searchsorted(grid, v, side="right") - 1, 0, grid.size - 2)
        lo, hi = grid[i], grid[i + 1]

        def g(t, which, fixed_at=fixed_at, along_x=along_x):
            a = fixed_at[which]
            return f(t, a, which) if along_x else f(a, t, which)

        which = np.arange(sel.size)
        # vertices exactly on a grid point (a zero of the map there) stay where they are
        inside = (v > lo) & (v < hi)
        if inside.any():
            res = find_root(lambda t, w: g(t, w), (lo[inside], hi[inside]), args=(which[inside],),
                            tolerances={"xatol": BOUNDARY_XTOL, "xrtol": 0.0, "fatol": 0.0, "frtol": 0.0})
            ok = res.success
            v = v.copy()
            v[np.flatnonzero(inside)[ok]] = res.x[ok]
        out[sel, 0 if along_x else 1] = v
    ends = np.cumsum([len(ln) for ln in lines])[:-1]
    return np.split(out, ends)


def map_data(case: int, x="kappa_co", y="phi", measure: str = "eigenvalue", with_boundary: bool = True,
             **overrides) -> StabilityMap:
    """The map of :func:`stability_map` with its :func:`boundary`, its edges and the reasons for blank points.

    The boundary is bracketed on the verdict of the same grid (computed
    once, with the measure) and refined on the scaled smallest eigenvalue.
    ``edges`` holds every edge of the stable region in the plotted range
    (the zero lines of the map traced on the grid, each point then refined on
    the scaled smallest eigenvalue within its grid segment); the boundary is
    one part of them.

    Parameters
    ----------
    case : int
        The case of Table 1, 1 to 6.
    x, y : str or (str, array_like)
        The parameters of the columns and of the rows, as in
        :func:`stability_map`.
    measure : str
        One of :data:`MEASURES`, as in :func:`stability_map`.
    with_boundary : bool
        Whether to compute the boundary and the edges (they need
        root finding and contourpy); without, both are None.
    \\*\\*overrides : float
        Fixed values of other parameters (SI units), as in
        :func:`stability_map`.

    Returns
    -------
    StabilityMap
        The grid (xs, ys in SI units), the measure ``(ny, nx)``, the
        blank points and why, the boundary ``(ny,)`` (unit of x) with
        ``crossed``, the fixed values, and the edges (polylines of
        shape ``(k, 2)``, points (x, y) in the axes' units).
    """
    case, measure = _check_case(case), _measure(measure)
    xname, xs, yname, ys = _two_axes(x, y)
    fixed = _fixed(overrides, (xname, yname))
    ev = _evaluate(case, _grid_params(xname, xs, yname, ys, fixed), measure)
    bnd = None, None
    if with_boundary:
        def f(x, rows):
            return _scaled_smallest(case, {**fixed, xname: x, yname: ys[rows]})

        c = first_crossings(xs, ev.decision, f)
        bnd = c.value, c.crossed

        def at(xv, yv, which):
            return _scaled_smallest(case, {**fixed, xname: xv, yname: yv})

        sign = ev.values if measure != "verdict" else ev.decision
        edges = _edge_lines(xs, ys, sign, at)
    else:
        edges = None
    return StabilityMap(case, xname, xs, yname, ys, measure, ev.values, ev.flat, ev.violates_20, *bnd,
                        fixed_values(fixed, (xname, yname)), edges)


from ..core.args import check_module  # noqa: E402 - after the definitions it wraps

check_module(globals())
