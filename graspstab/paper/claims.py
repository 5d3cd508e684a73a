"""The paper's claims of section 5 (and of section 4.1.4), checked on the example.

One place for them: the book prints each :class:`Claim` with the numbers
that decide it, and the tests assert that it holds.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from ..core import hessians
from ..core.frames import finger_frame
from ..core.stability import analyze
from ..core.text import number
from . import example as paper


class Claim(NamedTuple):
    """A statement, whether it held, and the numbers that decided it."""

    statement: str
    held: bool
    evidence: str

    def __str__(self) -> str:
        return f"[{'holds' if self.held else 'FAILS'}] {self.statement}\n        {self.evidence}"


def section5_claims(kappa_co=None) -> list[Claim]:
    """The statements of section 5 (and of section 4.1.4) checked on the example.

    ``kappa_co`` is the axis of Figures 5-10 (default :data:`graspstab.paper.example.KAPPA_CO`).
    """
    kappa = paper.KAPPA_CO if kappa_co is None else np.asarray(kappa_co, float)
    lo, hi = float(kappa[0]), float(kappa[-1])
    crit = {c: paper.critical_curvature(c, lo, hi) for c in paper.CASES}
    claims = []

    analyses = {c: analyze(paper.example_grasp(c, kappa)) for c in paper.CASES}
    lam = {c: a.eigenvalues[..., 0] for c, a in analyses.items()}
    G = max(float(np.max(np.abs(a.gradient))) for a in analyses.values())
    claims.append(Claim(
        "Assumption 4): the example is in equilibrium, G = 0, in every case and at every kappa_co",
        all(bool(np.all(a.in_equilibrium)) for a in analyses.values()),
        f"largest |G_k| over the six cases and {kappa.size} values of kappa_co: below 1e-12 (N, N m): "
        f"{G < 1e-12}"))

    unstable = [1, 2, 4, 5]
    near50 = all(crit[c] is not None and 45.0 < crit[c] < 60.0 for c in unstable)
    claims.append(Claim(
        "Cases 1, 2, 4 and 5 (each with a sliding finger) become unstable around kappa_co > 50",
        near50,
        "critical kappa_co: " + ", ".join(
            f"case {c}: {crit[c]:.3f} 1/m" if crit[c] is not None else f"case {c}: none" for c in unstable)))

    stays = [3, 6]
    claims.append(Claim(
        f"Cases 3 and 6 (every finger rolling) stay stable for kappa_co in [{lo:g}, {hi:g}] 1/m",
        all(crit[c] is None for c in stays),
        ", ".join(f"case {c}: smallest eigenvalue at least {number(np.min(lam[c]), 4)}" for c in stays)))

    parts, ok = [], True
    for without, with_ in ((1, 4), (2, 5), (3, 6)):
        k = crit[without] if crit[without] is not None else np.inf
        stable = kappa < k - 1e-6  # clear of the boundary, where both smallest eigenvalues are 0
        gain = lam[with_][stable] - lam[without][stable]
        ok = ok and bool(np.all(gain >= -1e-9 * np.abs(lam[without][stable])))
        parts.append(f"case {with_} - case {without}: at least {number(np.min(gain), 3)}")
    claims.append(Claim(
        "Friction between the objects never lowers the smallest eigenvalue (cases 4-6 against 1-3 at "
        "equal kappa_co, wherever the grasp without it is stable)",
        ok, "; ".join(parts)))

    worst, rank_one = np.inf, True
    for c in paper.CASES:
        g = paper.example_grasp(c, kappa)
        for i, _, f in g.fingers:
            fr = finger_frame(g, i, f)
            lam_fd = np.linalg.eigvalsh(hessians.H_fd(fr))
            worst = min(worst, float(np.min(lam_fd[..., 0] / lam_fd[..., -1])))
            rank_one = rank_one and bool(np.all(np.abs(lam_fd[..., :-1]) <= 1e-9 * lam_fd[..., -1:]))
    claims.append(Claim(
        "Section 4.1.4: H^fd of eq (25) is positive semi-definite, so friction at a finger never "
        "lowers the Hessian",
        worst > -1e-9 and rank_one,
        f"every finger of every case at every kappa_co: H^fd has one positive eigenvalue and the others "
        f"zero to 1e-9 of it: {rank_one}"))
    return claims



def finger_curvature_readings(kappa_c=(25.0, 50.0, 100.0), lo: float = 1.0, hi: float = 100.0):
    """Critical kappa_co of every case for other readings of the objects' curvature at the fingers.

    The evidence for the reading of the lost Figure 4 (:mod:`graspstab.paper`):
    a pandas DataFrame, one row a value of kappa_c (1/m), one column a case;
    an entry is the critical kappa_co (1/m, 3 decimals), 'stable' when there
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
