"""Figures 5-10 of the paper: the eigenvalues of each case against kappa_co.

Each figure has the paper's two panels: (a) every eigenvalue of the case's
Hessian against kappa_co, (b) the same with the vertical axis magnified
around zero, where the smallest eigenvalue decides stability.  The sweep is
one batched call of :func:`graspstab.core.hessians.hessian`.

A colour is one *branch*: an eigenvalue followed through the sweep by its
eigenvector (:func:`follow_branches`), so that two eigenvalues that cross
keep their colours.  The sorted reading of the paper's sweep (the smallest,
the second smallest, ...), in which colours swap at a crossing, stays
available with ``reading="sorted"``.
"""

from __future__ import annotations

from typing import NamedTuple

import matplotlib.pyplot as plt
import numpy as np
from scipy.optimize import linear_sum_assignment

from ..core.hessians import hessian
from ..errors import UsageError
from . import example as paper

#: The kappa_co axis of Figures 5-10, 1/m (:data:`graspstab.paper.example.KAPPA_CO`).
KAPPA_CO = paper.KAPPA_CO
#: The y label: an eigenvalue is a stiffness along its eigenvector, whose kind sets its unit
#: (the book's chapter on the eigenvalues explains it).
EIGENVALUE_LABEL = "eigenvalue of the Hessian $H$\n(N/m along shifts, N m along a turn)"
#: Panel (b), the same for all six figures: the vertical axis from -ZOOM to +ZOOM.  Wide enough
#: for every dip of a branch near zero (the deepest, case 1's second branch, reaches -11.2 at
#: kappa_co = 57.5 1/m and comes back), narrow enough to tell the smallest eigenvalues of the
#: stable cases apart (0.42, 1.25 and 2.09 in cases 4, 5, 6).
ZOOM = 15.0
#: Eigenvalues closer than this fraction of the largest absolute eigenvalue count as equal (one subspace).
DEGENERATE = 1e-9


class Branches(NamedTuple):
    """Eigenvalues followed through a sweep, one column a branch, and the sorted reading."""

    values: np.ndarray  # (N, n): branch m at sample t; branches numbered ascending at the first sample
    vectors: np.ndarray  # (N, n, n): vectors[t, :, m] is branch m's unit eigenvector at sample t
    sorted: np.ndarray  # (N, n): the same eigenvalues ascending at each sample (the paper's reading)


def _align_degenerate(lam: np.ndarray, vec: np.ndarray, previous: np.ndarray) -> np.ndarray:
    """Within each group of equal eigenvalues, the orthonormal basis closest to the previous vectors.

    At an exact crossing the eigenvectors of equal eigenvalues are any basis of their
    subspace; each group's basis is turned (orthogonal Procrustes) to match the previous
    sample's vectors projected into it, those of the branches that lie most in it.
    """
    vec = vec.copy()
    scale = max(float(np.max(np.abs(lam))), np.finfo(float).tiny)
    start = 0
    for stop in range(1, lam.size + 1):
        if stop < lam.size and lam[stop] - lam[stop - 1] <= DEGENERATE * scale:
            continue
        if stop - start > 1:
            basis = vec[:, start:stop]  # (n, d)
            into = basis.T @ previous  # (d, n): the previous vectors in this subspace
            chosen = np.argsort(-np.linalg.norm(into, axis=0))[: stop - start]
            u, _, wt = np.linalg.svd(into[:, chosen])
            vec[:, start:stop] = basis @ (u @ wt)
        start = stop
    return vec


def follow_branches(hessians) -> Branches:
    """Follow each eigenvalue of a sweep of symmetric matrices (N, n, n) through crossings.

    At each sample the eigenvectors are matched one to one with those of the
    previous sample by the largest total overlap abs(v_prev . v) (an assignment
    problem, scipy.optimize.linear_sum_assignment), so that a branch keeps
    its eigenvector's character where two eigenvalues cross; at an exact tie
    the basis of the tied subspace is first turned towards the previous
    vectors.  The sweep must be fine enough that an eigenvector turns little
    between neighbouring samples away from crossings.

    >>> t = np.linspace(0.0, 1.0, 11)
    >>> H = np.zeros((11, 2, 2)); H[:, 0, 0], H[:, 1, 1] = t, 1.0 - t
    >>> follow_branches(H).values[[0, -1]].tolist()  # sorted: [[0, 1]] x 2
    [[0.0, 1.0], [1.0, 0.0]]
    """
    H = np.asarray(hessians, float)
    lam, vec = np.linalg.eigh(H)
    values, vectors = np.empty_like(lam), np.empty_like(vec)
    values[0], vectors[0] = lam[0], vec[0]
    for t in range(1, lam.shape[0]):
        v = _align_degenerate(lam[t], vec[t], vectors[t - 1])
        _, match = linear_sum_assignment(-np.abs(vectors[t - 1].T @ v))  # branch m -> sorted index
        v = v[:, match]
        v *= np.where(np.sum(v * vectors[t - 1], axis=0) < 0, -1.0, 1.0)  # keep each vector's sign
        values[t], vectors[t] = lam[t, match], v
    return Branches(values, vectors, lam)


def branches(case: int, kappa_co=None, **overrides) -> Branches:
    """The eigenvalue branches of a case of Table 1 over kappa_co (default :data:`KAPPA_CO`)."""
    kappa = KAPPA_CO if kappa_co is None else np.asarray(kappa_co, float)
    return follow_branches(hessian(paper.example_grasp(case, kappa, **overrides)))


def hessian_mathtext(case: int) -> str:
    """The 'Hessian of the grasp' entry of Table 1 as mathtext, e.g. ``$H^{fs}_{11} + ...$``.

    >>> hessian_mathtext(5)
    '$A(H^{fr}_{11} + H^{fs}_{12} + H^{fs}_{23} + H^{fr}_{24})A^T$'
    """
    spec = paper.CASES[case]
    terms = " + ".join(f"H^{{{'fr' if fr else 'fs'}}}_{{{name}}}"
                       for (_, name, _), fr in zip(paper.FINGERS, spec.fingers, strict=True))
    return f"$A({terms})A^T$" if spec.objects else f"${terms}$"


def eigenvalue_figure(case: int, kappa_co=None, reading: str = "branches", **overrides):
    """Figure 5-10 for a case of Table 1: panels (a) all eigenvalues, (b) around zero.

    ``kappa_co`` defaults to :data:`KAPPA_CO`; ``reading`` is "branches" (a
    colour is one eigenvalue followed by its eigenvector, :func:`branches`)
    or "sorted" (a colour is the m-th smallest); overrides are those of
    :func:`graspstab.paper.example.example_grasp`.  Panel (b) spans
    [-ZOOM, ZOOM] in every figure.  Returns the matplotlib Figure.
    """
    if reading not in ("branches", "sorted"):
        raise UsageError("reading", f"must be 'branches' or 'sorted' (got {reading!r})")
    kappa = KAPPA_CO if kappa_co is None else np.asarray(kappa_co, float)
    found = branches(case, kappa, **overrides)
    eigs = found.values if reading == "branches" else found.sorted
    critical = paper.critical_curvature(case, float(kappa[0]), float(kappa[-1]), **overrides)
    fig, axes = plt.subplots(1, 2, figsize=(10.5, 4.2), facecolor="white", layout="constrained")
    for ax, panel in zip(axes, "ab", strict=True):
        ax.set_facecolor("white")
        for m in range(eigs.shape[-1]):
            label = f"branch {m + 1}" if reading == "branches" else rf"$\lambda_{m + 1}$ ({m + 1}. smallest)"
            ax.plot(kappa, eigs[:, m], lw=1.6, label=label, gid=f"{reading}:{m + 1}")
        ax.axhline(0.0, color="black", lw=0.8)
        if critical is not None:
            ax.axvline(critical, color="grey", ls="--", lw=1.0,
                       label=rf"critical $\kappa_{{co}}$ = {critical:.2f} 1/m")
        ax.set_xlabel(r"$\kappa_{co}$, curvature of the objects at their contact (1/m)")
        ax.set_ylabel(EIGENVALUE_LABEL)
        ax.set_xlim(0.0, kappa[-1])
        ax.set_title(f"({panel})" + (f" magnified: {-ZOOM:g} to {ZOOM:g}" if panel == "b" else " all eigenvalues"))
        ax.grid(True, lw=0.4, alpha=0.5)
    axes[1].set_ylim(-ZOOM, ZOOM)
    fig.legend(*axes[0].get_legend_handles_labels(), loc="outside right center", fontsize=8)
    spec = paper.CASES[case]
    fig.suptitle(f"Figure {spec.figure}: case {case}, {hessian_mathtext(case)}")
    return fig


def branch_numbers(case: int, kappa_co, **overrides) -> str:
    """The branches of the case's figure at the given kappa_co (points of :data:`KAPPA_CO`), as text.

    One line per kappa_co, one column per branch in the figure's order
    (colours), five significant digits; rounding noise (below 1e-10 of the
    largest eigenvalue at that kappa_co) prints as 0.
    """
    from ..core.text import number

    kappa = np.asarray(kappa_co, float)
    index = [int(np.argmin(np.abs(KAPPA_CO - k))) for k in kappa]
    if not np.allclose(KAPPA_CO[index], kappa, rtol=0, atol=1e-12):
        raise UsageError("kappa_co", "each must be a point of KAPPA_CO (the figures' grid)")
    found = branches(case, KAPPA_CO, **overrides)
    n = found.values.shape[-1]
    lines = ["kappa_co (1/m)  " + "  ".join(f"{f'branch {m + 1}':>9}" for m in range(n))]
    for k, t in zip(kappa, index, strict=True):
        row = found.values[t]
        scale = float(np.max(np.abs(row)))
        lines.append(f"{k:14.2f}  " + "  ".join(f"{number(x, 5, scale):>9}" for x in row))
    return "\n".join(lines)


def finger_curvature_figure(sweep, bands=()):
    """Each case's critical kappa_co against the reading kappa_c of the lost Figure 4.

    ``sweep`` is a :func:`graspstab.paper.claims.finger_curvature_sweep`; each of
    ``bands`` is (lo, hi, label), a range of kappa_c shaded.  Returns the Figure.
    """
    fig, ax = plt.subplots(figsize=(9.0, 4.2), facecolor="white", layout="constrained")
    ax.set_facecolor("white")
    for (lo, hi, label), shade in zip(bands, ("0.85", "0.7"), strict=False):
        ax.axvspan(lo, hi, color=shade, zorder=0, label=label)
    styles = {1: "-", 2: "-", 3: ":", 4: "--", 5: "--", 6: ":"}
    stable = [c for c in paper.CASES if sweep[f"case {c}"].isna().all()]
    for case in (c for c in paper.CASES if c not in stable):
        ax.plot(sweep.index, sweep[f"case {case}"], styles[case], lw=1.6, label=f"case {case}")
    ax.axvline(50.0, color="black", lw=0.9, label=r"$\kappa_c = 1/r$ = 50 1/m (this book)")
    ax.axhline(50.0, color="grey", lw=0.8, ls="-.")
    ax.set_xlabel(r"$\kappa_c$, the objects' curvature at the finger contacts (1/m)")
    ax.set_ylabel(r"critical $\kappa_{co}$ (1/m)")
    ax.set_ylim(0.0, float(KAPPA_CO[-1]))
    ax.set_xlim(float(sweep.index[0]), float(sweep.index[-1]))
    ax.set_title("Critical curvature against the reading of the lost Figure 4"
                 + (f" (case {', '.join(map(str, stable))}: stable throughout)" if stable else ""), fontsize=10)
    ax.grid(True, lw=0.4, alpha=0.5)
    fig.legend(loc="outside right center", fontsize=8)
    return fig
