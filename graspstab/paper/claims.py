"""The paper's claims of section 5 (and of section 4.1.4), checked on the example as the paper states them.

One place for them: the book prints each :class:`Claim` with the numbers
that decide it, and the tests (tests/test_paper.py) assert on the same
objects.  Where a statement holds only on part of the plotted range, the
claim says so and where.

Everything here rests on the reading of the lost Figure 4 that
:mod:`graspstab.paper.example` makes (the objects' curvature at the finger
contacts kappa_c = 1/r); :func:`finger_curvature_sweep` shows which other
readings would give the same picture.  Eigenvalues of H are in its mixed
units (N/m along shifts, N m along a turn); the symbols are those of
:doc:`/book/notation`.
"""

from __future__ import annotations

import textwrap
from typing import NamedTuple

import numpy as np
import pandas as pd

from ..core import hessians
from ..core.crossings import _runs
from ..core.frames import grasp_frames
from ..core.stability import (
    analyze,
    decision_of,
    first_crossings,
    first_zero,
    generalized_eigh,
    smallest_scaled_eigenvalue,
)
from ..core.text import number
from . import example as paper

#: The pairs of Table 1 that differ only by friction between the objects: (without, with).
PAIRS = ((1, 4), (2, 5), (3, 6))
#: The cases that section 5 says become unstable "around kappa_co > 50" (those with a sliding finger).
UNSTABLE_CASES = (1, 2, 4, 5)
#: "Around kappa_co > 50", read as a window for the critical kappa_co (1/m).
AROUND_50 = (45.0, 60.0)
#: The readings of the objects' curvature at the finger contacts swept by :func:`finger_curvature_sweep` (1/m).
KAPPA_C_SWEEP = np.arange(10.0, 150.0 + 0.25, 0.5)
#: Claims print wrapped to this many columns (the book's page width).
WIDTH = 76


class Claim(NamedTuple):
    """A statement, whether it held, the numbers that decided it, and where it holds if only in part."""

    statement: str
    held: bool
    evidence: str
    partly: str = ""  # where the statement holds, when it does not hold everywhere it claims
    caveat: str = ""  # what a statement that holds rests on, said in its verdict

    def __str__(self) -> str:
        """The verdict and the statement, then the evidence indented, wrapped to :data:`WIDTH` columns."""
        verdict = "holds" if self.held else (f"FAILS as stated; holds {self.partly}" if self.partly else "FAILS")
        if self.caveat:
            verdict += f", but {self.caveat}"
        lines = textwrap.wrap(f"[{verdict}] {self.statement}", WIDTH, subsequent_indent="    ")
        for paragraph in self.evidence.split("\n"):
            lines += textwrap.wrap(paragraph, WIDTH, initial_indent="      ", subsequent_indent="      ")
        return "\n".join(lines)


class PairComparison(NamedTuple):
    """Smallest eigenvalues of a case without and with friction between the objects, on a kappa_co axis."""

    without: int  # the case of Table 1 without friction between the objects
    with_: int  # the same fingers, with it
    kappa: np.ndarray  # the kappa_co axis, 1/m
    lam_without: np.ndarray  # smallest eigenvalue of H^os along it
    lam_with: np.ndarray  # smallest eigenvalue of H^or along it
    critical: float | None  # the case without friction's critical kappa_co on the axis (None: stable throughout)

    @property
    def higher(self) -> np.ndarray:
        """Where friction between the objects gives the larger smallest eigenvalue (beyond rounding)."""
        return self.lam_with - self.lam_without > 1e-9 * np.maximum(np.abs(self.lam_without), 1e-3)

    @property
    def stable_part(self) -> np.ndarray:
        """The part of the axis below the critical kappa_co, clear of it by 1e-6 1/m (where both are 0)."""
        return self.kappa < (np.inf if self.critical is None else self.critical - 1e-6)


def compare_pair(without: int, with_: int, kappa_co=None) -> PairComparison:
    """Section 5's comparison of one pair of Table 1, on ``kappa_co`` (default the axis of Figures 5-10).

    Parameters
    ----------
    without : int
        The case of Table 1 without friction between the objects (1-3).
    with\\_ : int
        The case with it and the same fingers (4-6).
    kappa_co : array_like or None
        The kappa_co axis, shape ``(N,)``, 1/m, increasing; None: that
        of Figures 5-10 (:data:`graspstab.paper.example.KAPPA_CO`).

    Returns
    -------
    PairComparison
        The smallest eigenvalues of both cases along the axis, shape
        ``(N,)`` each (H's mixed units), and the critical kappa_co of
        the case without (1/m, or None).
    """
    kappa = paper.KAPPA_CO if kappa_co is None else np.asarray(kappa_co, float)
    return PairComparison(without, with_, kappa, paper.smallest_eigenvalue(without, kappa),
                          paper.smallest_eigenvalue(with_, kappa),
                          paper.critical_curvature(without, float(kappa[0]), float(kappa[-1])))


class Approach(NamedTuple):
    """Where the smallest eigenvalues of a pair come closest below the critical kappa_co."""

    kappa: float  # 1/m
    gap: float  # smallest eigenvalue with friction between the objects minus without, there
    turn_share: float  # alpha_3's share v_3^2 of the unit eigenvector of the smallest eigenvalue without
    step: float  # the spacing of the axis searched, 1/m


def closest_approach(without: int, with_: int, lo: float, hi: float, step: float = 0.005) -> Approach:
    """The kappa_co in [lo, hi) where the case with friction between the objects comes closest to the one without.

    The gap is lambda_min(with) - lambda_min(without), on an axis of ``step`` (one batched call per case).

    Parameters
    ----------
    without : int
        The case of Table 1 without friction between the objects (1-3).
    with\\_ : int
        The case with it and the same fingers (4-6).
    lo, hi : float
        The range searched, 1/m.
    step : float
        The spacing of the axis, 1/m.

    Returns
    -------
    Approach
        ``kappa`` (1/m), ``gap`` (H's mixed units), ``turn_share``
        (unit-free) and ``step`` (1/m).
    """
    kappa = np.arange(lo, hi - 1e-6, step)
    gap = paper.smallest_eigenvalue(with_, kappa) - paper.smallest_eigenvalue(without, kappa)
    t = int(np.argmin(gap))
    v = analyze(paper.example_grasp(without, kappa[t])).eigenvectors[:, 0]
    return Approach(float(kappa[t]), float(gap[t]), float(v[2] ** 2), step)


def finger_curvature_sweep(kappa_c=None, kappa_co=None):
    """Each case's critical kappa_co for each reading kappa_c of the objects' curvature at the fingers.

    The evidence for the reading of the lost Figure 4: a pandas DataFrame
    indexed by kappa_c (1/m, default :data:`KAPPA_C_SWEEP`), one column a
    case, an entry the first kappa_co of the axis (default that of Figures
    5-10) at which the grasp is decided not stable, refined by the one root
    finder of the package (:func:`graspstab.core.crossings.first_crossings`);
    the axis's first value when the grasp is unstable there; NaN when no
    point of the axis is decided unstable.  One batched computation per case.

    Parameters
    ----------
    kappa_c : array_like or None
        The readings, shape ``(R,)``, 1/m; None: :data:`KAPPA_C_SWEEP`.
    kappa_co : array_like or None
        The kappa_co axis, shape ``(N,)``, 1/m, increasing; None: that
        of Figures 5-10 (:data:`graspstab.paper.example.KAPPA_CO`).

    Returns
    -------
    pandas.DataFrame
        R rows, columns ``"case 1"`` .. ``"case 6"`` (1/m or NaN);
        ``attrs["kappa_co_start"]`` the axis's first value, 1/m.
    """
    kc = KAPPA_C_SWEEP if kappa_c is None else np.asarray(kappa_c, float)
    k = paper.KAPPA_CO if kappa_co is None else np.asarray(kappa_co, float)
    table = {}
    for case in paper.CASES:
        Z, T = smallest_scaled_eigenvalue(paper.example_grasp(case, k[None, :], kappa_c=kc[:, None]))

        def f(x, rows, case=case):
            return smallest_scaled_eigenvalue(paper.example_grasp(case, x, kappa_c=kc[rows]))[0]

        table[f"case {case}"] = first_crossings(k, decision_of(Z, T), f).value
    sweep = pd.DataFrame(table, index=pd.Index(kc, name="kappa_c (1/m)"))
    sweep.attrs["kappa_co_start"] = float(k[0])
    return sweep


def papers_picture(sweep, window=None):
    """For each reading in a :func:`finger_curvature_sweep`, whether it gives section 5's picture.

    The picture: cases 1, 2, 4 and 5 lose stability inside the axis (stable at
    its first value, unstable later) and cases 3 and 6 stay stable; with
    ``window`` = (lo, hi) the four critical values must moreover lie in
    (lo, hi) 1/m.

    Parameters
    ----------
    sweep : pandas.DataFrame
        A :func:`finger_curvature_sweep`.
    window : tuple of float or None
        ``(lo, hi)``, 1/m; None: no window.

    Returns
    -------
    pandas.Series
        Bool, indexed like the sweep (kappa_c, 1/m).
    """
    crit = sweep[[f"case {c}" for c in UNSTABLE_CASES]]
    lo, hi = (sweep.attrs["kappa_co_start"], np.inf) if window is None else window
    inside = (crit > max(lo, sweep.attrs["kappa_co_start"])) & (crit < hi)  # NaN (stable) compares False
    return inside.all(axis=1) & sweep["case 3"].isna() & sweep["case 6"].isna()


def band(picture) -> tuple[float, float] | None:
    """The smallest and largest kappa_c of a :func:`papers_picture` that hold, or None.

    Parameters
    ----------
    picture : pandas.Series
        A :func:`papers_picture`.

    Returns
    -------
    tuple of float or None
        ``(lowest, highest)`` kappa_c (1/m) where it holds (not
        necessarily one unbroken stretch); None: nowhere.
    """
    good = picture.index[picture.to_numpy()]
    return (float(good.min()), float(good.max())) if good.size else None


def alpha_metric(grasp) -> np.ndarray:
    """The Euclidean metric of alpha (eq 16) as a metric of the motion: I_5, or A A^T once the objects roll.

    Not a physical metric (it adds metres to radians), but one metric for both parameterisations:
    eps^or = A alpha on the motions alpha = A^T eps^or that rolling leaves, and the squared length of
    A^T eps^or is eps^T A A^T eps.

    Parameters
    ----------
    grasp : Grasp
        A grasp or a batch of shape ``b``.

    Returns
    -------
    numpy.ndarray
        Shape ``(*b, n, n)``, n = 5 or 4 (a read-only broadcast view),
        unit-free.
    """
    n = grasp.n_coordinates
    one = np.eye(5) if n == 5 else hessians.A @ hessians.A.T
    return np.broadcast_to(one, grasp.batch_shape + (n, n))


class MetricComparison(NamedTuple):
    """Section 5's comparison of one pair in one metric M for both: the smallest w of H v = w M v."""

    without: int  # the case of Table 1 without friction between the objects (eps^os, 5 coordinates)
    with_: int  # the same fingers, with it (eps^or, 4 coordinates)
    kappa: np.ndarray  # the kappa_co axis, 1/m
    w_without: np.ndarray  # smallest w with the sliding objects (unit of H over unit of M)
    w_with: np.ndarray  # smallest w with the rolling objects
    outside: np.ndarray  # the share (in M) of the sliding pair's softest mode outside the rolling motions
    multiple: np.ndarray  # where the sliding pair's smallest w is multiple (its modes then include a rolling one)
    mode: np.ndarray  # the sliding pair's softest mode in alpha, (..., 5), v^T M v = 1
    restricted: float  # largest abs(M_or - A M_os A^T) / abs(M_or): 0 when M_or is M_os on the rolling motions
    scale: np.ndarray  # the largest abs(w) of the sliding pair at each kappa_co: what "equal" is relative to

    @property
    def equal(self) -> np.ndarray:
        """Where the two smallest values agree to 1e-9 of the spectrum's scale (rounding)."""
        return np.abs(self.w_with - self.w_without) <= 1e-9 * self.scale

    @property
    def at_least(self) -> np.ndarray:
        """Where the rolling pair's smallest value is at least the sliding pair's (to rounding)."""
        return self.w_with >= self.w_without - 1e-9 * self.scale


def same_metric_comparison(without: int, with_: int, metric=None, kappa_co=None) -> MetricComparison:
    """Compare a pair of Table 1 in one metric: the smallest generalized eigenvalue of H v = w M v for both.

    ``metric(grasp)`` gives M (..., n, n) for a grasp of the example built with inertia, of either
    parameterisation (default :func:`graspstab.paper.example.kinetic_metric`, the objects' kinetic
    energy; :func:`alpha_metric`, or the design chapter's ``graspstab.design.margin.motion_metric``,
    also serve).  The rolling pair's motions are the sliding pair's with alpha_5 = -alpha_4,
    alpha = A^T eps^or; if M_or = A M_os A^T (``restricted`` says how far it is from that), w_with is the
    minimum of the same Rayleigh quotient v^T H v / v^T M v over a subspace, so it is at least w_without
    (Courant-Fischer).  It is equal exactly when a softest mode of the sliding pair lies in that
    subspace: ``outside`` is that mode's share, in M, off it (M-orthogonal projection onto the range
    of A^T), and 0 where the smallest w is ``multiple`` (to 1e-9 of the spectrum's scale): then its
    modes span a plane or more, which always meets the rolling motions (a hyperplane).

    Parameters
    ----------
    without : int
        The case of Table 1 without friction between the objects (1-3).
    with\\_ : int
        The case with it and the same fingers (4-6).
    metric : callable or None
        Grasp -> M, shape ``(..., n, n)``; None:
        :func:`graspstab.paper.example.kinetic_metric` (kg, kg m,
        kg m^2).
    kappa_co : array_like or None
        The kappa_co axis, shape ``(N,)``, 1/m, increasing; None: that
        of Figures 5-10 (:data:`graspstab.paper.example.KAPPA_CO`).

    Returns
    -------
    MetricComparison
        Its arrays along the axis of shape ``(N,)`` (``mode`` ``(N,
        5)``), ``restricted`` a float; ``w_without`` and ``w_with`` in
        the unit of H over that of M (s^-2 for the kinetic metric).
    """
    kappa = paper.KAPPA_CO if kappa_co is None else np.asarray(kappa_co, float)
    metric = paper.kinetic_metric if metric is None else metric
    g_os, g_or = (paper.example_grasp(c, kappa, inertia=True) for c in (without, with_))
    M_os, M_or = metric(g_os), metric(g_or)
    A = hessians.A
    restricted = float(np.max(np.abs(M_or - A @ M_os @ A.T)) / np.max(np.abs(M_or)))
    w_os, V = generalized_eigh(hessians.hessian(g_os), M_os, vectors=True)  # V^T M V = I
    w_or = generalized_eigh(hessians.hessian(g_or), M_or)
    v = V[..., :, 0]
    Mv = np.einsum("...ij,...j->...i", M_os, v)
    AMv = np.einsum("ij,...j->...i", A, Mv)
    inside = np.einsum("...i,...i->...", AMv, np.linalg.solve(A @ M_os @ A.T, AMv[..., None])[..., 0])
    scale = np.max(np.abs(w_os), axis=-1)
    multiple = w_os[..., 1] - w_os[..., 0] <= 1e-9 * scale
    outside = np.where(multiple, 0.0, np.clip(1.0 - inside, 0.0, 1.0))
    return MetricComparison(without, with_, kappa, w_os[..., 0], w_or[..., 0], outside, multiple, v, restricted,
                            scale)


def runs(mask: np.ndarray, x: np.ndarray) -> list[tuple[float, float]]:
    """The stretches of x where mask holds, as (first, last) values (the runs the root finder reports).

    Parameters
    ----------
    mask : numpy.ndarray
        Bool, shape ``(N,)``.
    x : numpy.ndarray
        The axis, shape ``(N,)``, in its own unit.

    Returns
    -------
    list of tuple of float
        ``(first, last)`` values of x of each stretch, in order.
    """
    return _runs(np.asarray(x), np.asarray(mask))


#: The parameters whose stability edges :func:`parameter_edges` looks for: (name, unit, searched from, to).
EDGE_SEARCH = (("f_x", "N", 0.05, 12.0), ("phi", "rad", 0.2, 1.5), ("k", "N/m", 125.0, 5000.0),
               ("kappa_f", "1/m", 20.0, 2000.0))


def parameter_edges(case: int, kappa_co: float = 30.0, search=EDGE_SEARCH):
    """The nearest values of eq (35)'s parameters, one at a time, at which the case stops being stable.

    For each (name, unit, lo, hi) of ``search``, the grasp at ``kappa_co`` is followed from the value
    of eq (35) up to hi and down to lo, and the first value at which H stops being positive
    definite is found by the package's root finder
    (:func:`graspstab.core.crossings.first_zero`, to 1e-10).  Returns a pandas DataFrame, one row a
    parameter: its eq (35) value, the edge below and above (NaN: none in the range searched), the
    nearer one's change relative to eq (35), and the share of the sideways shift alpha_1 in the
    mode that goes soft there (the eigenvector of the smallest eigenvalue at the edge).

    Parameters
    ----------
    case : int
        A case of Table 1, 1 to 6.
    kappa_co : float
        1/m.
    search : sequence of tuple
        ``(name, unit, lo, hi)``: a parameter of eq (35) and the range
        searched, in its unit (default :data:`EDGE_SEARCH`).

    Returns
    -------
    pandas.DataFrame
        Indexed by name; columns ``unit``, ``eq (35)``, ``edge below``,
        ``edge above`` (in the parameter's unit), ``nearest change``
        and ``alpha_1 share`` (unit-free).
    """
    rows = {}
    for name, unit, lo, hi in search:
        p0 = float(paper.PARAMETERS[name])

        def at(values, name=name, sign=1.0):
            return paper.example_grasp(case, kappa_co, **{name: sign * np.asarray(values, float)})

        up = first_zero(at, p0, hi)
        down = first_zero(lambda v, at=at: at(v, sign=-1.0), -p0, -lo)
        down = None if down is None else -down
        edges = [e for e in (down, up) if e is not None and e != p0]
        near = min(edges, key=lambda e: abs(e - p0)) if edges else None
        share = np.nan
        if near is not None:
            v = analyze(at(near)).eigenvectors[:, 0]
            share = float(v[0] ** 2)
        rows[name] = {"unit": unit, "eq (35)": p0, "edge below": np.nan if down is None else down,
                      "edge above": np.nan if up is None else up,
                      "nearest change": np.nan if near is None else (near - p0) / p0, "alpha_1 share": share}
    return pd.DataFrame.from_dict(rows, orient="index")


#: kappa_co (1/m) at which the claims report case 1's nearest edges in the other parameters (stable there).
FRAGILITY_KAPPA = 30.0
_SYMBOL = {"f_x": "f_x", "phi": "phi", "k": "k", "kappa_f": "kappa_f"}


def fragility_text(edges) -> str:
    """The evidence sentence of :func:`parameter_edges` (case 1) for the claim 'unstable around 50'.

    Parameters
    ----------
    edges : pandas.DataFrame
        :func:`parameter_edges` of case 1.

    Returns
    -------
    str
        One sentence, each edge in its parameter's unit.
    """
    parts = []
    for name, row in edges.iterrows():
        if np.isfinite(row["nearest change"]):
            edge = row["eq (35)"] * (1.0 + row["nearest change"])
            parts.append(f"{_SYMBOL[name]} = {edge:.4g} {row['unit']} (eq 35: {row['eq (35)']:.4g}, "
                         f"{100 * row['nearest change']:+.1f}%)")
    shift = bool(np.all(edges["alpha_1 share"].dropna() > 0.999))
    return (f"Fragile: at kappa_co = {FRAGILITY_KAPPA:g} 1/m case 1 (and case 4, the same sliding fingers) also "
            "loses stability, one parameter at a time, at " + ", ".join(parts)
            + (": each time the sideways shift alpha_1 (its share of the softest mode above 0.999), whose "
               "stiffness does not depend on kappa_co, so that past those values no kappa_co is stable"
               if shift else ""))


def fragility_verdict(edges) -> str:
    """The verdict's caveat: how close eq (35) lies to other edges of case 1's stability.

    Parameters
    ----------
    edges : pandas.DataFrame
        :func:`parameter_edges` of case 1.

    Returns
    -------
    str
        The edges within 5% of eq (35) as relative changes; empty when
        there is none.
    """
    near = edges.dropna(subset=["nearest change"])
    near = near[np.abs(near["nearest change"]) <= 0.05]
    moves = ", ".join(f"{'+' if row['nearest change'] > 0 else '-'}{100 * abs(row['nearest change']):.1f}% in "
                      f"{_SYMBOL[name]}" for name, row in near.iterrows())
    return (f"fragile: {moves} from eq (35) make cases 1 and 4 unstable at every kappa_co" if moves else "")


def section5_claims(kappa_co=None) -> list[Claim]:
    """The statements of section 5 (and of section 4.1.4) checked on the example.

    Parameters
    ----------
    kappa_co : array_like or None
        The kappa_co axis, shape ``(N,)``, 1/m, increasing; None: that
        of Figures 5-10 (:data:`graspstab.paper.example.KAPPA_CO`).

    Returns
    -------
    list of Claim
        In the order of the text; each prints (``str``) as its
        verdict, the statement and the numbers that decide it.
    """
    kappa = paper.KAPPA_CO if kappa_co is None else np.asarray(kappa_co, float)
    lo, hi = float(kappa[0]), float(kappa[-1])
    crit = {c: paper.critical_curvature(c, lo, hi) for c in paper.CASES}
    claims = []

    analyses = {c: analyze(paper.example_grasp(c, kappa)) for c in paper.CASES}
    G = max(float(np.max(np.abs(a.gradient))) for a in analyses.values())
    claims.append(Claim(
        "Assumption 4): the example is in equilibrium, G = 0, in every case and at every kappa_co",
        all(bool(np.all(a.in_equilibrium)) for a in analyses.values()),
        f"largest |G_k| over the six cases and {kappa.size} values of kappa_co: below 1e-12 (N, N m): "
        f"{G < 1e-12}"))

    sizes = {c: analyses[c].eigenvalues.shape[-1] for c in paper.CASES}
    lam = {c: a.eigenvalues[..., 0] for c, a in analyses.items()}  # each case's smallest on the axis
    claims.append(Claim(
        "The first 3 cases have 5 eigenvalues (frictionless contact between the objects), the last 3 have 4",
        [sizes[c] for c in paper.CASES] == [5, 5, 5, 4, 4, 4],
        "eigenvalues per case: " + ", ".join(f"case {c}: {n}" for c, n in sizes.items())))

    sweep = finger_curvature_sweep(kappa_co=kappa)
    loose, tight = band(papers_picture(sweep)), band(papers_picture(sweep, AROUND_50))

    def span(b):
        return "none" if b is None else f"{b[0]:g} to {b[1]:g} 1/m"

    edges = parameter_edges(1, FRAGILITY_KAPPA)
    near50 = all(crit[c] is not None and AROUND_50[0] < crit[c] < AROUND_50[1] for c in UNSTABLE_CASES)
    claims.append(Claim(
        "In cases 1, 2, 4 and 5 (each with a frictionless finger) the grasp becomes unstable around kappa_co > 50",
        near50,
        "critical kappa_co: " + ", ".join(
            f"case {c}: {crit[c]:.3f} 1/m" if crit[c] is not None else f"case {c}: none" for c in UNSTABLE_CASES)
        + f" (read as between {AROUND_50[0]:g} and {AROUND_50[1]:g} 1/m).\nThis rests on the reading of "
        "the lost Figure 4, kappa_c = 1/r = 50 1/m, chosen because it reproduces it. A sweep of kappa_c over "
        f"{sweep.index[0]:g}-{sweep.index[-1]:g} 1/m in steps of {sweep.index[1] - sweep.index[0]:g}: these four "
        f"lose stability and cases 3, 6 do not for kappa_c from {span(loose)}, with the four critical values "
        f"between {AROUND_50[0]:g} and {AROUND_50[1]:g} 1/m for kappa_c from {span(tight)}: 1/r is inside "
        "both, not singled out.\n" + fragility_text(edges),
        caveat=fragility_verdict(edges)))

    stays = [3, 6]
    past3 = paper.critical_curvature(3, lo, 2 * hi)
    claims.append(Claim(
        f"(implied) Cases 3 and 6 (every finger with friction) stay stable for kappa_co in [{lo:g}, {hi:g}] 1/m",
        all(crit[c] is None for c in stays),
        ", ".join(f"case {c}: smallest eigenvalue at least {number(np.min(lam[c]), 4)}" for c in stays)
        + ("" if past3 is None else f"; case 3 loses stability just past the range, at {past3:.2f} 1/m")
        + ". The paper states no range of kappa_co (its figures are lost): this axis is the book's"
        + ("" if past3 is None else f", and on one reaching {past3:.2f} 1/m the verdict would be FAILS"),
        caveat="" if past3 is None else f"only on this book's axis: case 3 loses stability at {past3:.2f} 1/m"))

    pairs = [PairComparison(a, b, kappa, lam[a], lam[b], crit[a]) for a, b in PAIRS]  # compare_pair's, computed above
    everywhere = all(bool(np.all(p.higher)) for p in pairs)
    below = all(bool(np.all(p.higher[p.stable_part])) for p in pairs)
    parts = []
    for p in pairs:
        gain, s = p.lam_with - p.lam_without, p.stable_part
        where = "on the whole range" if p.critical is None else f"for kappa_co < {p.critical:.3f} 1/m"
        text = f"case {p.with_} above case {p.without} {where}, by at least {number(np.min(gain[s]), 3)}"
        close = closest_approach(p.without, p.with_, lo, p.critical if p.critical is not None else hi)
        if close.gap < 1e-6 * max(abs(float(np.min(p.lam_without))), 1.0):
            text += (f" on the axis; on a {close.step:g} 1/m axis the two touch at {close.kappa:.2f} 1/m "
                     f"(difference below 1e-6), where the softest motion of both is the common turn alpha_3 "
                     f"(its share of the eigenvector above 0.999: {close.turn_share > 0.999})")
        if p.critical is not None:
            past = p.kappa > p.critical + 1e-6
            t = int(np.argmin(np.abs(p.kappa - 55.0)))
            text += (f"; past it below at {int(np.sum(~p.higher[past]))} of {int(np.sum(past))} points "
                     f"(at {p.kappa[t]:g} 1/m: {number(p.lam_with[t], 4)} against {number(p.lam_without[t], 4)})")
        parts.append(text)
    claims.append(Claim(
        "By comparing the smallest eigenvalues, the grasp with friction between the two objects (cases 4-6) is "
        f"more stable than that without (cases 1-3), at equal kappa_co on [{lo:g}, {hi:g}] 1/m",
        everywhere, "\n".join(parts)
        + "\nWhat this comparison shows: the signs, which decide stability and do not depend on the "
        "coordinates (Sylvester's law of inertia). What it does not: the sizes. The smallest eigenvalue of "
        "H^os is that of v^T H v over unit v in alpha (5 coordinates), that of H^or over unit v in eps^or (4): "
        "two different metrics, for |A^T v|^2 = v^T A A^T v with A A^T = diag(1, 1, 1, 2). Proved from that: "
        "lambda_min(H^or) >= lambda_min(H^os) while H^os >= 0, and only lambda_min(H^or) >= 2 lambda_min(H^os) "
        "once it has a negative eigenvalue; that the order then reverses is observed, not implied, and it is "
        "the coordinates' doing: how much more negative one unstable grasp's eigenvalue is than another's "
        "means little (in one metric for both the order does not reverse, next claim)",
        "" if everywhere else ("below each critical kappa_co, where the grasps without friction are stable"
                               if below else "")))

    same = [same_metric_comparison(a, b, kappa_co=kappa) for a, b in PAIRS]
    parts = []
    for c in same:
        eq, gain = c.equal, c.w_with - c.w_without
        text = f"cases {c.without}/{c.with_}: "
        text += ("equal on " + ", ".join(f"[{a:g}, {b:g}]" if a != b else f"{a:g}" for a, b in runs(eq, c.kappa))
                 + " 1/m, where the sliding pair's softest mode is a rolling motion (its share off them: at most "
                 f"{number(np.max(c.outside[eq]), 2)})" if np.any(eq) else "nowhere equal")
        if np.any(~eq):
            text += (f"; elsewhere larger by at least {number(np.min(gain[~eq]), 3)} s^-2, the softest mode's share "
                     f"off the rolling motions there at least {number(np.min(c.outside[~eq]), 2)}")
        k_os, k_or = (paper.critical_curvature(x, lo, 2 * hi) for x in (c.without, c.with_))
        text += (f"; critical kappa_co on [{lo:g}, {2 * hi:g}] 1/m: "
                 + " and ".join("none" if k is None else f"{k:.3f}" for k in (k_os, k_or)))
        parts.append(text)
    claims.append(Claim(
        "(the same statement, free of coordinates) With one metric for both, the objects' kinetic energy, "
        "the smallest omega^2 of H v = omega^2 M0 v with friction between the objects is at least that without, "
        f"at every kappa_co on [{lo:g}, {hi:g}] 1/m",
        all(bool(np.all(c.at_least)) for c in same) and max(c.restricted for c in same) < 1e-12,
        "Proved: the rolling motions are the sliding ones with alpha_5 = -alpha_4, M0 of the rolling pair is "
        "A M0 A^T (largest relative difference "
        f"{max(c.restricted for c in same):.1e}), and a minimum over a subspace is at least the minimum over "
        "the whole space (Courant-Fischer), in any one metric; equal exactly where a softest mode of the sliding "
        "pair is a rolling motion, which depends on the metric.\n" + "\n".join(parts)
        + "\nSo friction between the objects never lowers the smallest omega^2, but for cases 1/4 and 2/5 it "
        "does not move the critical kappa_co either: there it widens no stable range; only for 3/6 it does"))

    rank_one = all(bool(np.all(hessians.H_fd_kind(fr)[0]))
                   for c in paper.CASES for fr in grasp_frames(paper.example_grasp(c, kappa)).fingers)
    claims.append(Claim(
        "Section 4.1.4: H^fd of eq (25) is positive semi-definite, so friction between a finger and its object "
        "never lowers the Hessian",
        rank_one,
        f"every finger of every case at every kappa_co: H^fd has one positive eigenvalue and the others "
        f"zero to 1e-9 of it: {rank_one}"))
    return claims


def finger_curvature_readings(kappa_c=(45.0, 50.0, 55.0), lo: float = 0.5, hi: float = 100.0):
    """Critical kappa_co of every case for a few readings of the objects' curvature at the fingers.

    A pandas DataFrame, one row a value of kappa_c (1/m), one column a case;
    an entry is the critical kappa_co (1/m, 3 decimals, by
    :func:`graspstab.paper.example.critical_curvature`), 'stable' when there
    is none in [lo, hi], or 'unstable at lo' when the grasp is unstable from the start.

    Parameters
    ----------
    kappa_c : sequence of float
        The readings, 1/m.
    lo, hi : float
        The kappa_co range searched, 1/m.

    Returns
    -------
    pandas.DataFrame
        Rows ``"kappa_c = 50 1/m"``, ..., columns ``"case 1"`` ..
        ``"case 6"``, entries text.
    """
    rows = {}
    for kc in kappa_c:
        row = {}
        for case in paper.CASES:
            k = paper.critical_curvature(case, lo, hi, kappa_c=kc)
            row[f"case {case}"] = ("stable" if k is None else f"unstable at {lo:g}" if k == lo else f"{k:.3f}")
        rows[f"kappa_c = {kc:g} 1/m"] = row
    return pd.DataFrame.from_dict(rows, orient="index")
