"""Figures 5-10 of the paper: the eigenvalues of each case against kappa_co.

Each figure has the paper's two panels: (a) every eigenvalue of the case's
Hessian against kappa_co, (b) the same with the vertical axis magnified
around zero, where the smallest eigenvalue decides stability.  The sweep is
one batched call of :func:`graspstab.paper.example.sweep`.
"""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np

from . import example as paper

#: The kappa_co axis of Figures 5-10, 1/m (:data:`graspstab.paper.example.KAPPA_CO`).
KAPPA_CO = paper.KAPPA_CO
#: The eigenvalues carry mixed units, because epsilon mixes lengths and an angle.
EIGENVALUE_LABEL = "eigenvalue of H (SI: N/m, N, N m mixed)"


def zoom_limit(eigs: np.ndarray) -> float:
    """Half-height of panel (b): 1.5 x the largest smallest-eigenvalue on the stable part."""
    smallest = eigs[..., 0]
    top = np.max(smallest) if np.any(smallest > 0) else np.max(np.abs(smallest))
    return 1.5 * float(top)


def eigenvalue_figure(case: int, kappa_co=None, **overrides):
    """Figure 5-10 for a case of Table 1: panels (a) all eigenvalues, (b) around zero.

    ``kappa_co`` defaults to :data:`KAPPA_CO`; overrides are those of
    :func:`graspstab.paper.example.example_grasp`.  Returns the matplotlib Figure.
    """
    kappa = KAPPA_CO if kappa_co is None else np.asarray(kappa_co, float)
    eigs = paper.sweep(case, kappa, **overrides)
    critical = paper.critical_curvature(case, float(kappa[0]), float(kappa[-1]), **overrides)
    fig, axes = plt.subplots(1, 2, figsize=(10.0, 4.0), facecolor="white", layout="constrained")
    limit = zoom_limit(eigs)
    for ax, panel in zip(axes, "ab", strict=True):
        ax.set_facecolor("white")
        for m in range(eigs.shape[-1]):
            ax.plot(kappa, eigs[:, m], lw=1.6, label=rf"$\lambda_{m + 1}$")
        ax.axhline(0.0, color="black", lw=0.8)
        if critical is not None:
            ax.axvline(critical, color="grey", ls="--", lw=1.0,
                       label=rf"$\kappa_{{co}}^* = {critical:.2f}$ 1/m")
        ax.set_xlabel(r"$\kappa_{co}$ (1/m)")
        ax.set_ylabel(EIGENVALUE_LABEL)
        ax.set_xlim(kappa[0], kappa[-1])
        ax.set_title(f"({panel})" + (" magnified around zero" if panel == "b" else " all eigenvalues"))
        ax.grid(True, lw=0.4, alpha=0.5)
    axes[1].set_ylim(-limit, limit)
    axes[1].legend(loc="lower left", fontsize=8)
    spec = paper.CASES[case]
    fig.suptitle(f"Figure {spec.figure}: case {case}, {paper.hessian_expression(case)}")
    return fig
