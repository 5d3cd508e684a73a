"""The most stable design of the paper's example within bounds: :func:`most_stable`."""

from __future__ import annotations

import itertools
from typing import NamedTuple

import numpy as np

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

#: How finely :func:`most_stable` locates the optimum: the half-width of its last window, as a
#: fraction of each bound's span.
XTOL = 1e-6
#: Points a side of each window of :func:`most_stable`'s refinement (one, two parameters): a window
#: shrinks by up to (WINDOW - 1) / 2 a round.
WINDOW = {1: 33, 2: 17}
#: The most local maxima of the coarse grid that :func:`most_stable` refines.
STARTS = 3
#: A move of :func:`most_stable`'s frame keeps its size only when the measure gains more than this,
#: relative to its value (less is rounding: on a plateau the frame shrinks).
FTOL = 1e-10
#: The most rounds of refinement (a window that keeps moving along a ridge stops there).
MAX_ROUNDS = 60


def _param_property(name: str):
    return property(lambda self: self.parameters[name], doc=f"{name} at the optimum, {UNITS[name]}.")


class Design(NamedTuple):
    """The most stable grasp of a case within bounds: :func:`most_stable`.

    Every parameter is also an attribute (``design.phi``, ``design.f_x`` ...).
    """

    case: int  # the case of Table 1
    parameters: dict  # every parameter of the example at the optimum, SI units (UNITS), kappa_co included
    varied: tuple  # the names optimised within the bounds, in their order
    smallest_eigenvalue: float  # of H at the optimum, mixed SI units (N/m, N, N m): maximised with measure="eigenvalue"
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


def _peaks(score: np.ndarray, count: int) -> np.ndarray:
    """Up to ``count`` flat indices of the grid's local maxima (finite, >= every neighbour), best first."""
    padded = np.pad(score, 1, constant_values=-np.inf)
    peak = np.isfinite(score)
    for shift in itertools.product((-1, 0, 1), repeat=score.ndim):
        if any(shift):
            peak &= score >= padded[tuple(slice(1 + s, 1 + s + n) for s, n in zip(shift, score.shape, strict=True))]
    index = np.flatnonzero(peak)
    return index[np.argsort(-score.ravel()[index], kind="stable")][:count]


def _refine(objective, v: np.ndarray, f: np.ndarray, h: float, points: int):
    """Grids about each start in frames that follow the objective, all advanced together.

    ``v`` (w, d) holds the starts in [0, 1] coordinates, ``f`` (w,) their values, ``h`` the
    spacing of the grid they come from.  Each round evaluates, in one call of ``objective``
    ((p, d) -> (p,)), a grid of ``points`` a side in each start's frame (its centre plus the
    columns of B (d, d) times [-1, 1]^d; at first the axes, half-width ``h``), clipped to the
    bounds.  A start moves to the best point of its grid only when that is strictly better
    (ties keep it: a flat objective converges).  The next frame is the spread of the grid's
    ``points`` best points about the new centre: their principal axes, each half-width twice
    their standard deviation along it, at least one spacing of the grid (2 |B_k| / (points -
    1), its shortest axis) and at most a quarter of the longest.  About a smooth maximum this shrinks
    the frame round by round; along a crest where the two smallest eigenvalues cross (a kink:
    the grasp's two modes swap) the best points line up along it, and the frame turns to
    follow it, long along it and ever narrower across.  A start stops when every half-width is
    at most :data:`XTOL`; one that falls within the frame of a better one is dropped.  Never
    worse than the starts.
    """
    w, d = v.shape
    B = np.broadcast_to(np.eye(d) * float(h), (w, d, d)).copy()
    t = np.linspace(-1.0, 1.0, points)
    grid = np.stack(np.meshgrid(*[t] * d, indexing="ij"), -1).reshape(-1, d)  # (q, d), frame units
    running = np.ones(w, bool)
    for _ in range(MAX_ROUNDS):
        if not running.any():
            break
        active = np.flatnonzero(running)
        raw = v[active, None, :] + grid @ np.swapaxes(B[active], -1, -2)  # (a, q, d)
        trial = np.clip(raw, 0.0, 1.0)
        values = objective(trial.reshape(-1, d)).reshape(len(active), -1)
        for k, i in enumerate(active):
            j = int(np.argmax(values[k]))
            gain = values[k, j] - f[i]
            if gain > 0:
                v[i], f[i] = trial[k, j], values[k, j]
                edge = np.max(np.abs(grid[j])) == 1.0 and np.all((raw[k, j] > 0.0) & (raw[k, j] < 1.0))
                if edge and gain > FTOL * abs(f[i]):  # on the frame's edge, inside the bounds: the optimum
                    B[i] *= np.where(np.abs(grid[j]) == 1.0, 2.0, 1.0)  # may lie beyond; the frame moves
                    continue  # there, twice as long along the axes whose edge it reached
            lengths = np.linalg.norm(B[i], axis=0)
            elite = np.argsort(values[k])[::-1][:points]
            elite = elite[np.isfinite(values[k, elite])]
            D = trial[k, elite] - v[i]
            var, axes = np.linalg.eigh(D.T @ D / max(len(elite), 1))
            half = np.clip(2.0 * np.sqrt(np.maximum(var, 0.0)), 2.0 * lengths.min() / (points - 1),
                           0.25 * lengths.max())
            B[i] = axes * half
        for i in active:  # a start within the frame of a better one follows the same peak
            reach = np.linalg.norm(B[i], axis=0).max()
            if np.any(running & (f > f[i]) & (np.linalg.norm(v - v[i], axis=1) <= reach)):
                running[i] = False
        running &= ~np.all(np.linalg.norm(B, axis=1) <= XTOL, axis=1)
    best = int(np.argmax(f))
    return v[best], f[best]


def most_stable(case: int, bounds: dict, measure: str = "eigenvalue", **overrides) -> Design:
    """The parameters within ``bounds`` that maximise the smallest eigenvalue of H.

    A batched coarse grid (:data:`~graspstab.design.maps.DESIGN_GRID`
    points a side) gives up to :data:`STARTS` starting points, its best
    local maxima.  About each, a grid of :data:`WINDOW` points a side,
    at first spanning the neighbouring grid points, is evaluated, moved
    to its best point and shrunk, round after round, its axes turned to
    the spread of its best points (so that it follows a crest where two
    eigenvalues cross); every start is evaluated in one batched call a
    round, in coordinates scaled to [0, 1] between the bounds.  The
    optimum is located to :data:`XTOL` of each bound's span (1e-6: far
    finer than a designer sets a placement or a force, and than the
    book's printed digits; below it a smooth maximum is flat to the
    rounding of the eigenvalues, and on a crest the measure loses at
    most its slope times that).  The best point seen is returned: never
    worse than the grid.

    Parameters
    ----------
    case : int
        The case of Table 1 (1 to 6).
    bounds : dict
        One or two names of :data:`~graspstab.design.maps.PARAMETERS`,
        each mapped to (lo, hi) with lo < hi, in its SI unit
        (:data:`~graspstab.design.maps.UNITS`), e.g.
        ``{"phi": (0.3, 1.5), "f_x": (0.5, 10.0)}``.
    measure : str
        ``"eigenvalue"``: the smallest eigenvalue of H (mixed SI units:
        N/m, N, N m); ``"unit-free"``:
        :func:`graspstab.design.margin.unit_free_margin`, a pure number
        that does not depend on the units of the paper's coordinates.
    \\*\\*overrides : float
        The other parameters, fixed (SI units); those not given keep
        eq (35), and kappa_c = 1/r.  kappa_co must be given when it is
        not bounded.

    Returns
    -------
    Design
        The parameters at the optimum (every one of the example, SI
        units), the names varied, and there the smallest eigenvalue of H,
        the unit-free margin and the verdict of
        :func:`graspstab.core.stability.is_stable`.

    Points outside the model (condition (20) violated, kappa_co = 0)
    count as -inf; bad bounds or overrides raise
    :class:`~graspstab.errors.GraspError` naming them, and so do bounds
    within which the model applies nowhere.
    """
    case, measure = _check_case(case), _measure(measure)
    bounds = _bounds(bounds)
    names = tuple(bounds)
    fixed = _fixed(overrides, names)
    lo = np.array([bounds[n][0] for n in names])
    span = np.array([bounds[n][1] for n in names]) - lo
    d = len(names)
    n = DESIGN_GRID[d]
    u = np.linspace(0.0, 1.0, n)
    axes = [u[:, None], u[None, :]] if d == 2 else [u]
    grid = {name: lo[a] + span[a] * axes[a] for a, name in enumerate(names)}
    score = np.nan_to_num(_evaluate(case, {**fixed, **grid}, measure, decision=False).values, nan=-np.inf)
    score = np.broadcast_to(score, (n,) * d)
    if not np.any(np.isfinite(score)):
        raise GraspError("bounds", "the model does not apply anywhere within them (condition (20) or kappa_co = 0)")

    def objective(v):  # (p, d) in [0, 1] -> the measure, -inf outside the model
        params = {**fixed, **{name: lo[a] + span[a] * v[:, a] for a, name in enumerate(names)}}
        return np.nan_to_num(_evaluate(case, params, measure, decision=False).values, nan=-np.inf)

    starts = _peaks(score, STARTS)
    v0 = np.stack([u[i] for i in np.unravel_index(starts, score.shape)], -1)  # (starts, d)
    best_v, _ = _refine(objective, v0, score.ravel()[starts].copy(), 1.0 / (n - 1), WINDOW[d])
    best = {name: float(lo[a] + span[a] * best_v[a]) for a, name in enumerate(names)}
    values = {**paper.example.parameter_values({**fixed, **best}), **best}  # r varied: kappa_c follows it
    values = {name: values[name] for name in PARAMETERS}
    grasp = paper.example_grasp(case, values["kappa_co"], **{n: values[n] for n in paper.OVERRIDES})
    return Design(case, values, names, float(eigenvalues(grasp)[0]), float(unit_free_margin(grasp)),
                  bool(is_stable(grasp)))
