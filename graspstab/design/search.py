"""The most stable design of the paper's example within bounds: :func:`most_stable`."""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from scipy.optimize import minimize

from .. import paper
from ..core.stability import eigenvalues, is_stable
from ..errors import GraspError, describe
from .maps import (
    DESIGN_GRID,
    PARAMETERS,
    UNITS,
    _check_case,
    _check_name,
    _check_values,
    _evaluate,
    _fixed,
    _measure,
)
from .margin import unit_free_margin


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
    unit_free_margin: float  # graspstab.design.margin.unit_free_margin at the optimum, a pure number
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
        raise GraspError("bounds", f"must be a dict NAME: (lo, hi) (got {describe(bounds)})") from None
    if not 1 <= len(items) <= 2:
        raise GraspError("bounds", f"must name one or two parameters (got {len(items)})")
    out = {}
    for name, pair in items:
        _check_name(name, "bounds")
        lohi = _check_values(name, pair, f"bounds[{name!r}]")
        if lohi.shape != (2,) or not lohi[0] < lohi[1]:
            raise GraspError(f"bounds[{name!r}]", f"must be (lo, hi) with lo < hi (got {describe(pair)})")
        out[name] = (float(lohi[0]), float(lohi[1]))
    return out


def most_stable(case: int, bounds: dict, measure: str = "eigenvalue", **overrides) -> Design:
    """The parameters within ``bounds`` that maximise the smallest eigenvalue of H, as a :class:`Design`.

    ``measure="unit-free"`` maximises :func:`graspstab.design.margin.unit_free_margin`
    instead, which does not depend on the units of the paper's coordinates.

    ``bounds`` maps one or two names of :data:`~graspstab.design.maps.PARAMETERS` to (lo, hi), e.g.
    ``{"phi": (0.3, 1.5), "f_x": (0.5, 10.0)}``; the other parameters keep
    eq (35) or the overrides (kappa_co, when not bounded, must be given).
    Points outside the model (condition (20) violated, kappa_co = 0) count
    as -inf.  A batched coarse grid (:data:`~graspstab.design.maps.DESIGN_GRID` points a side)
    picks the three best starting points; bounded Nelder-Mead
    (``scipy.optimize.minimize``, in coordinates scaled to [0, 1]) refines
    each, and the best point seen is returned: never worse than the grid.
    """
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
    best = point(best_v)
    values = {**paper.example.parameter_values({**fixed, **best}), **best}  # r varied: kappa_c follows it
    values = {name: values[name] for name in PARAMETERS}
    grasp = paper.example_grasp(case, values["kappa_co"], **{n: values[n] for n in paper.OVERRIDES})
    return Design(case, values, names, float(eigenvalues(grasp)[0]), float(unit_free_margin(grasp)),
                  bool(is_stable(grasp)))


