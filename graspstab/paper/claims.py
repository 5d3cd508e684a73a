"""The paper's claims of section 5 (and of section 4.1.4), checked on the example as the paper states them.

One place for them: the book prints each :class:`Claim` with the numbers
that decide it, and the tests (tests/test_paper.py) assert on the same
objects.  Where a statement holds only on part of the plotted range, the
claim says so and where.

Everything here rests on the reading of the lost Figure 4 that
:mod:`graspstab.paper.example` makes (the objects' curvature at the finger
contacts kappa_c = 1/r); :func:`finger_curvature_sweep` shows which other
readings would give the same picture.
"""

from __future__ import annotations

import textwrap
from typing import NamedTuple

import numpy as np

from ..core import hessians
from ..core.frames import grasp_frames
from ..core.stability import analyze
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

    def __str__(self) -> str:
        """The verdict and the statement, then the evidence indented, wrapped to :data:`WIDTH` columns."""
        verdict = "holds" if self.held else (f"FAILS as stated; holds {self.partly}" if self.partly else "FAILS")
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
    """Section 5's comparison of one pair of Table 1, on ``kappa_co`` (default the axis of Figures 5-10)."""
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
    finder of the package (:func:`graspstab.core.stability.first_crossings`);
    the axis's first value when the grasp is unstable there; NaN when no
    point of the axis is decided unstable.  One batched computation per case.
    """
    import pandas as pd

    from ..core.stability import decision_of, first_crossings, smallest_scaled_eigenvalue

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
    (lo, hi) 1/m.  Returns a boolean pandas Series indexed like the sweep.
    """
    crit = sweep[[f"case {c}" for c in UNSTABLE_CASES]]
    lo, hi = (sweep.attrs["kappa_co_start"], np.inf) if window is None else window
    inside = (crit > max(lo, sweep.attrs["kappa_co_start"])) & (crit < hi)  # NaN (stable) compares False
    return inside.all(axis=1) & sweep["case 3"].isna() & sweep["case 6"].isna()


def band(picture) -> tuple[float, float] | None:
    """The smallest and largest kappa_c of a :func:`papers_picture` that hold, or None."""
    good = picture.index[picture.to_numpy()]
    return (float(good.min()), float(good.max())) if good.size else None


def section5_claims(kappa_co=None) -> list[Claim]:
    """The statements of section 5 (and of section 4.1.4) checked on the example.

    ``kappa_co`` is the axis of Figures 5-10 (default :data:`graspstab.paper.example.KAPPA_CO`).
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
        "both, not singled out"))

    stays = [3, 6]
    claims.append(Claim(
        f"(implied) Cases 3 and 6 (every finger with friction) stay stable for kappa_co in [{lo:g}, {hi:g}] 1/m",
        all(crit[c] is None for c in stays),
        ", ".join(f"case {c}: smallest eigenvalue at least {number(np.min(lam[c]), 4)}" for c in stays)
        + "; case 3 loses stability just past the range, at "
        + f"{paper.critical_curvature(3, lo, 2 * hi):.2f} 1/m"))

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
            ratio = p.lam_with[past] / p.lam_without[past]
            text += (f"; past it below at {int(np.sum(~p.higher[past]))} of {int(np.sum(past))} points "
                     f"(at {p.kappa[t]:g} 1/m: {number(p.lam_with[t], 4)} against {number(p.lam_without[t], 4)}), "
                     f"{ratio.min():.2f} to {ratio.max():.2f} times as negative")
        parts.append(text)
    claims.append(Claim(
        "By comparing the smallest eigenvalues, the grasp with friction between the two objects (cases 4-6) is "
        f"more stable than that without (cases 1-3), at equal kappa_co on [{lo:g}, {hi:g}] 1/m",
        everywhere, "\n".join(parts)
        + "\nWhy: in epsilon^or the arc alpha_4 runs on both objects at once (alpha_5 = -alpha_4), so "
        "lambda_min(A H A^T) >= lambda_min(H) while H >= 0, but only >= 2 lambda_min(H) once H has a negative "
        "eigenvalue (|A^T v|^2 lies between 1 and 2 for a unit v): past the critical kappa_co both grasps are "
        "unstable and the softening motion counts up to twice",
        "" if everywhere else ("below each critical kappa_co, where the grasps without friction are stable"
                               if below else "")))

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
    """
    import pandas as pd

    rows = {}
    for kc in kappa_c:
        row = {}
        for case in paper.CASES:
            k = paper.critical_curvature(case, lo, hi, kappa_c=kc)
            row[f"case {case}"] = ("stable" if k is None else f"unstable at {lo:g}" if k == lo else f"{k:.3f}")
        rows[f"kappa_c = {kc:g} 1/m"] = row
    return pd.DataFrame.from_dict(rows, orient="index")
