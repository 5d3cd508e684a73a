"""Where the verdict changes along a parameter: the root finding over parameters.

:mod:`graspstab.core.stability` decides, for each grasp, whether H is positive
definite (and says when float64 cannot tell).  This module searches along a
parameter of a family of grasps for the value where that verdict changes: a
critical value (the paper's kappa_co at which a grasp stops being stable, say).

* :func:`first_crossings`: on a grid of verdicts, per row, the first value
  where the grasp is not stable, refined by Chandrupatla's method on the scaled
  smallest eigenvalue (:func:`graspstab.core.stability.smallest_scaled_eigenvalue`);
* :func:`crossing` (and :func:`first_zero`, its value alone): one parameter,
  sampled, then located on the verdict itself (:func:`refine_crossing`) to
  :data:`ROOT_XTOL` where float64 decides the sign on both sides, and
  otherwise as the stretch where it cannot, reported as undecided.

These names are also importable from :mod:`graspstab.core.stability`, where they were first.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from ..errors import UsageError
from .stability import NOT_POSITIVE, POSITIVE, decision_of, smallest_scaled_eigenvalue


class Crossings(NamedTuple):
    """Per row of a grid: where the scaled smallest eigenvalue first reaches zero."""

    value: np.ndarray  # the first x (per row) where the grasp is not stable, refined; NaN: none
    crossed: np.ndarray  # a change of sign after a decided-stable point (refined), not a start or a gap
    undecided: np.ndarray  # grid points where float64 cannot tell the sign, (rows, nx)


#: Absolute tolerance of the root finders on a zero, in the unit of the parameter (results hold to 1e-9).
ROOT_XTOL = 1e-10


def first_crossings(xs: np.ndarray, D: np.ndarray, f) -> Crossings:
    """For each row of the verdict grid D (on the x grid xs), the first x where the grasp is not stable.

    D is 1 where H is positive definite (decided stable), -1 where it is not,
    0 where float64 cannot tell, NaN where the model does not apply
    (:func:`~graspstab.core.stability.decide`, or :func:`~graspstab.core.stability.decision_of`).  In each row, j is the
    first decided-unstable point.  When a decided-stable point i precedes it
    with no NaN between (undecided points between do not break the bracket),
    the zero is bracketed on [xs[i], xs[j]] and refined by
    Chandrupatla's method (``scipy.optimize.elementwise.find_root``, every row
    at once) to :data:`ROOT_XTOL` on ``f(x, rows)`` (Z at x for those rows);
    otherwise (unstable from the first valid point, or after a NaN gap) xs[j]
    is returned as it is.  NaN when no point is
    decided unstable.

    Parameters
    ----------
    xs : numpy.ndarray
        The parameter's grid, shape (nx,), increasing, in the parameter's unit.
    D : numpy.ndarray
        The verdicts, shape (rows, nx) (or (nx,): one row).
    f : callable
        ``f(x, rows)``: the scaled smallest eigenvalue (continuous, with the sign of the
        verdict) at the values ``x`` for the rows ``rows`` (both arrays of one shape).

    Returns
    -------
    Crossings
        ``value`` (rows,), in the unit of xs; ``crossed`` (rows,) bool; ``undecided`` (rows, nx) bool.
    """
    from scipy.optimize.elementwise import find_root  # here, not at the top: scipy.optimize is slow to import

    D = np.atleast_2d(np.asarray(D, float))
    rows = D.shape[0]
    valid = np.isfinite(D)
    with np.errstate(invalid="ignore"):
        unstable, stable, undecided = valid & (D < 0), valid & (D > 0), valid & (D == 0)
    value, crossed = np.full(rows, np.nan), np.zeros(rows, bool)
    left, right = np.zeros(rows, int), np.zeros(rows, int)
    for r in np.flatnonzero(unstable.any(1)):
        j = int(np.argmax(unstable[r]))
        before = np.flatnonzero(stable[r, :j])
        value[r] = xs[j]
        if before.size and np.all(valid[r, before[-1]:j]):
            crossed[r], left[r], right[r] = True, before[-1], j
    todo = np.flatnonzero(crossed)
    if todo.size:
        res = find_root(f, (xs[left[todo]], xs[right[todo]]), args=(todo,),
                        tolerances={"xatol": ROOT_XTOL, "xrtol": 0.0, "fatol": 0.0, "frtol": 0.0})
        value[todo] = np.where(res.success, res.x, value[todo])
    return Crossings(value, crossed, undecided)


def first_zero(grasps_at, lo: float, hi: float, samples: int = 2001) -> float | None:
    """The first value in [lo, hi] of a parameter at which the grasp stops being stable (H not positive definite).

    ``grasps_at(values)`` builds the batch of grasps at an array of values of
    the parameter.  The scaled smallest eigenvalue (the sign of H's) is
    sampled at ``samples`` points (one batched call; evenly in log when lo > 0
    and hi / lo > 1000) and the first change
    from decided stable to decided unstable refined (:func:`first_crossings`)
    to :data:`ROOT_XTOL`.

    Parameters
    ----------
    grasps_at : callable
        Array of values (k,) -> the batch of k grasps at them.
    lo, hi : float
        The range searched, lo < hi, in the parameter's unit.
    samples : int
        How many values are sampled.

    Returns
    -------
    float or None
        The value (the parameter's unit): ``lo`` when the grasp is already unstable there; the
        end of the undecided stretch (located to ROOT_XTOL/4) where float64 cannot tell the sign
        around the zero; the first unstable sample when no decided-stable sample precedes it (or a
        NaN gap lies between); None when no sample is decided unstable.
    """
    return crossing(grasps_at, lo, hi, samples).value


class Crossing(NamedTuple):
    """:func:`crossing` of one parameter."""

    value: float | None  # see first_zero
    undecided: tuple  # (from, to) ranges of the parameter where float64 cannot tell the verdict


def crossing(grasps_at, lo: float, hi: float, samples: int = 2001) -> Crossing:
    """:func:`first_zero` with the ranges of the parameter where the verdict is undecided in float64.

    A change from decided stable to decided unstable between two samples is
    located by :func:`refine_crossing` to :data:`ROOT_XTOL`; where float64
    cannot tell the sign over a stretch around the zero wider than that, the
    stretch is one of the undecided ranges, and ``value`` is its end (the
    first decided-unstable value): the zero lies in it, no closer.

    Parameters
    ----------
    grasps_at : callable
        Array of values (k,) -> the batch of k grasps at them.
    lo, hi : float
        The range searched, finite, lo < hi (else UsageError), in the parameter's unit.
    samples : int
        How many values are sampled (evenly in log when lo > 0 and hi / lo > 1000).

    Returns
    -------
    Crossing
        ``value`` (float or None, as :func:`first_zero`) and ``undecided``, a tuple of
        (from, to) ranges of the parameter.
    """
    if not (np.isfinite(lo) and np.isfinite(hi) and lo < hi):
        raise UsageError("lo, hi", f"need finite lo < hi (got lo={lo}, hi={hi})")
    # over more than three decades the samples are spaced evenly in log: a range 1e-6 .. 1e9 still
    # samples every decade as finely as 1 .. 100 is sampled
    grid = np.geomspace(lo, hi, samples) if lo > 0 and hi / lo > 1e3 else np.linspace(lo, hi, samples)
    Z, T = smallest_scaled_eigenvalue(grasps_at(grid))
    D = decision_of(Z, T)

    def f(x, rows):
        return smallest_scaled_eigenvalue(grasps_at(np.asarray(x, float)))[0]

    c = first_crossings(grid, D, f)
    value = float(c.value[0]) if np.isfinite(c.value[0]) else None
    ranges = _runs(grid, c.undecided[0])
    if c.crossed[0]:
        j = int(np.argmax(D == NOT_POSITIVE))
        i = int(np.flatnonzero(D[:j] == POSITIVE)[-1])

        def decision_at(x):
            return decision_of(*smallest_scaled_eigenvalue(grasps_at(np.asarray(x, float))))

        a, b = refine_crossing(decision_at, float(grid[i]), float(grid[j]))
        if b - a <= ROOT_XTOL:
            value = 0.5 * (a + b)
        else:  # float64 cannot tell the sign between a and b: the zero lies there
            value = b
            ranges = sorted(ranges + [(a, b)])
    return Crossing(value, tuple(ranges))


def _runs(grid: np.ndarray, flags: np.ndarray) -> list:
    """The (from, to) values of each run of True in ``flags`` along ``grid``."""
    ranges, k = [], 0
    while k < flags.size:
        if flags[k]:
            start = k
            while k + 1 < flags.size and flags[k + 1]:
                k += 1
            ranges.append((float(grid[start]), float(grid[k])))
        k += 1
    return ranges


def refine_crossing(decision_at, a: float, b: float, xtol: float = ROOT_XTOL, points: int = 33):
    """Where the verdict changes between a (decided stable) and b (decided unstable): (lo, hi).

    ``decision_at(xs)`` gives the verdict (:func:`~graspstab.core.stability.decision_of`: 1, -1, 0
    undecided, NaN) at an array of values.  Bracketing by k-section: each
    round samples ``points`` values evenly in the bracket and keeps the
    last decided-stable value before the first decided-unstable one.  When
    they are neighbours the bracket shrinks; when undecided (or NaN) values
    lie between, each edge of that stretch is located the same way.  Returns
    lo (decided stable) and hi (decided unstable) with hi - lo <= xtol, or
    the edges of the stretch between them where float64 cannot tell the sign
    (each to xtol / 4).  Every value is a verdict, never an extrapolation, so the
    result holds whatever the smoothness of the eigenvalue.

    Parameters
    ----------
    decision_at : callable
        Array of values (k,) -> the verdicts (k,) there.
    a, b : float
        A decided-stable and a decided-unstable value, a < b.
    xtol : float
        The width to reach, in the parameter's unit.
    points : int
        Values sampled per round.

    Returns
    -------
    tuple of float
        (lo, hi), as above.
    """
    def edge(lo, hi, side):
        # lo has the property (stable for side 1, unstable for side -1 seen from hi), hi lacks it; each edge
        # to xtol / 4, so that a stretch of no width is found narrower than xtol
        while hi - lo > xtol / 4:
            xs = np.linspace(lo, hi, points)
            d = decision_at(xs)
            ok = d == side if side == POSITIVE else d != NOT_POSITIVE
            ok[0], ok[-1] = True, False
            k = int(np.argmin(ok))  # the first value without the property
            new = float(xs[k - 1]), float(xs[k])
            if new == (lo, hi):
                break
            lo, hi = new
        return lo, hi

    while b - a > xtol:
        xs = np.linspace(a, b, points)
        d = decision_at(xs)
        d[0], d[-1] = POSITIVE, NOT_POSITIVE
        j = int(np.argmax(d == NOT_POSITIVE))
        i = int(np.flatnonzero(d[:j] == POSITIVE)[-1])
        if j == i + 1:
            if (float(xs[i]), float(xs[j])) == (a, b):
                break
            a, b = float(xs[i]), float(xs[j])
            continue
        lo = edge(float(xs[i]), float(xs[i + 1]), POSITIVE)[0]
        hi = edge(float(xs[j - 1]), float(xs[j]), NOT_POSITIVE)[1]
        return lo, hi
    return a, b


from .args import check_module  # noqa: E402 - after the definitions it wraps

check_module(globals())
