"""Figures 5-10 of the paper: the eigenvalues of each case against kappa_co.

Each figure has two panels: (a) every eigenvalue of the case's Hessian against kappa_co on a
linear axis, as the paper draws it, (b) the same on a signed logarithmic axis (linear within
+-:data:`LINTHRESH` of zero), which shows the sign and the size of the eigenvalues that decide
stability however close to zero they come.  Every zero crossing of a branch in the plotted range
is marked.  The sweep is one batched call of :func:`graspstab.core.assembly.hessian`.

A colour is one *branch*: an eigenvalue followed through the sweep by its eigenvector
(:func:`follow_branches`), so that two eigenvalues that cross keep their colours; the legend
names each branch by its motion (:mod:`graspstab.paper.modes`).  The sorted reading of the
paper's sweep (the smallest, the second smallest, ...), in which colours swap at a crossing,
stays available with ``reading="sorted"``.  An eigenvalue is in N/m along
shifts and in N m along a turn (:data:`EIGENVALUE_LABEL`); the symbols are
those of :doc:`/book/notation`.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from scipy.optimize import brentq, linear_sum_assignment

from ..core.hessians import hessian
from ..core.text import number
from ..errors import UsageError
from . import example as paper
from . import modes

#: The kappa_co axis of Figures 5-10, 1/m (:data:`graspstab.paper.example.KAPPA_CO`).
KAPPA_CO = paper.KAPPA_CO
#: The y label: an eigenvalue is a stiffness along its eigenvector, whose kind sets its unit
#: (the book's chapter on the eigenvalues explains it).
EIGENVALUE_LABEL = "eigenvalue of the Hessian $H$\n(N/m along shifts, N m along a turn)"
#: Panel (b), the same for all six figures: a signed logarithmic axis, linear within +-LINTHRESH of zero
#: (in N/m or N m), from YLIM[0] to YLIM[1].  LINTHRESH is below every value that decides in the plotted
#: range (case 3's smallest branch comes down to 6.3e-4 at 100 1/m, case 2's first reaches -0.0096);
#: YLIM holds every eigenvalue of the six figures (-333 to 1.3e4).
LINTHRESH = 1e-4
YLIM = (-1e3, 1e5)
#: Panel (b)'s labelled ticks: every second decade, and zero.
YTICKS = (-1e3, -1e1, -1e-1, -1e-3, 0.0, 1e-3, 1e-1, 1e1, 1e3, 1e5)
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

    Parameters
    ----------
    hessians : array_like
        Shape ``(N, n, n)``, symmetric, N samples of a sweep (any one
        unit, or H's mixed units).

    Returns
    -------
    Branches
        ``values`` ``(N, n)`` and ``vectors`` ``(N, n, n)`` of the
        branches (numbered ascending at the first sample), ``sorted``
        ``(N, n)``; eigenvalues in the unit of the matrices.

    Examples
    --------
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
    """The eigenvalue branches of a case of Table 1 over kappa_co (default :data:`KAPPA_CO`).

    Parameters
    ----------
    case : int
        A case of Table 1, 1 to 6.
    kappa_co : array_like or None
        The sweep, shape ``(N,)``, 1/m, increasing; None:
        :data:`KAPPA_CO`.
    \\*\\*overrides : float
        Those of :func:`graspstab.paper.example.example_grasp`.

    Returns
    -------
    Branches
        :func:`follow_branches` of the case's Hessians: ``values``
        ``(N, n)``, n = 5 (cases 1-3) or 4 (cases 4-6).
    """
    kappa = KAPPA_CO if kappa_co is None else np.asarray(kappa_co, float)
    return follow_branches(hessian(paper.example_grasp(case, kappa, **overrides)))


def hessian_mathtext(case: int) -> str:
    """The 'Hessian of the grasp' entry of Table 1 as mathtext, e.g. ``$H^{fs}_{11} + ...$``.

    Parameters
    ----------
    case : int
        A case of Table 1, 1 to 6.

    Returns
    -------
    str
        :func:`graspstab.paper.example.hessian_latex` between ``$``.

    Examples
    --------
    >>> hessian_mathtext(5)
    '$A(H^{fr}_{11} + H^{fs}_{12} + H^{fs}_{23} + H^{fr}_{24})A^T$'
    """
    return f"${paper.hessian_latex(case)}$"


def branch_motions(case: int, kappa_co=None, found: Branches | None = None, **overrides) -> list[str]:
    """The motion of each branch of the case's figure, by name (:func:`graspstab.paper.modes.branch_name`).

    Read from the branch's eigenvector at the first and the last kappa_co of the sweep, in the
    objects' kinetic metric (:func:`graspstab.paper.example.kinetic_metric`).  ``found``: the
    :func:`branches` of the same sweep, when already computed.

    Parameters
    ----------
    case : int
        A case of Table 1, 1 to 6.
    kappa_co : array_like or None
        The sweep, shape ``(N,)``, 1/m, increasing; None:
        :data:`KAPPA_CO`.
    found : Branches or None
        :func:`branches` of the same sweep, when already computed.
    \\*\\*overrides : float
        Those of :func:`graspstab.paper.example.example_grasp`.

    Returns
    -------
    list of str
        One name per branch, in the branches' order.

    Examples
    --------
    >>> for name in branch_motions(4):
    ...     print(name)
    common turn
    vertical shift + rolling, then rolling
    sideways shift
    vertical shift + rolling
    """
    kappa = KAPPA_CO if kappa_co is None else np.asarray(kappa_co, float)
    found = branches(case, kappa, **overrides) if found is None else found
    ends = np.array([kappa[0], kappa[-1]])
    metric = paper.kinetic_metric(paper.example_grasp(case, ends, inertia=True, **overrides))
    shares = modes.motion_shares(found.vectors[[0, -1]], metric)  # (2, motions, branches)
    return [modes.branch_name(shares[:, :, m]) for m in range(found.values.shape[1])]


class ZeroCrossing(NamedTuple):
    """Where a branch of a figure changes sign."""

    branch: int  # the branch, numbered from 1 as in the figure
    kappa: float  # kappa_co of the crossing, 1/m (to 1e-10)
    down: bool  # True: from positive to negative (the grasp gains an unstable mode)


def zero_crossings(case: int, kappa_co=None, found: Branches | None = None, **overrides) -> list[ZeroCrossing]:
    """Every change of sign of a branch of the case's figure on the sweep, refined, in order of kappa_co.

    On the sweep a branch changes sign between two samples (an eigenvalue within 1e-12 of the
    largest of its sample counts as zero, and the change is taken across it); there the
    eigenvalue of H whose eigenvector lies closest to the branch's at the left sample is refined
    to its zero by Brent's method (scipy.optimize.brentq, xtol 1e-10 1/m).

    Parameters
    ----------
    case : int
        A case of Table 1, 1 to 6.
    kappa_co : array_like or None
        The sweep, shape ``(N,)``, 1/m, increasing; None:
        :data:`KAPPA_CO`.
    found : Branches or None
        :func:`branches` of the same sweep, when already computed.
    \\*\\*overrides : float
        Those of :func:`graspstab.paper.example.example_grasp`.

    Returns
    -------
    list of ZeroCrossing
        ``(branch, kappa, down)``: the branch numbered from 1, kappa_co
        in 1/m, True for a fall below zero; sorted by kappa_co.

    Examples
    --------
    >>> [f"{c.kappa:.4f}" for c in zero_crossings(4)]
    ['50.0000']
    """
    kappa = KAPPA_CO if kappa_co is None else np.asarray(kappa_co, float)
    found = branches(case, kappa, **overrides) if found is None else found
    noise = 1e-12 * np.max(np.abs(found.values), axis=1, keepdims=True)
    sign = np.where(np.abs(found.values) <= noise, 0.0, np.sign(found.values))
    out = []
    for m in range(sign.shape[1]):
        seen = np.flatnonzero(sign[:, m])  # samples with a sign
        for a, b in zip(seen[:-1], seen[1:], strict=True):
            if sign[a, m] == sign[b, m]:
                continue
            v = found.vectors[a, :, m]

            def f(x, v=v):
                lam, vec = np.linalg.eigh(hessian(paper.example_grasp(case, float(x), **overrides)))
                return float(lam[int(np.argmax(np.abs(v @ vec)))])

            x = brentq(f, float(kappa[a]), float(kappa[b]), xtol=1e-10, rtol=4 * np.finfo(float).eps)
            out.append(ZeroCrossing(m + 1, float(x), bool(sign[a, m] > 0)))
    return sorted(out, key=lambda c: (c.kappa, c.branch))


def unstable_modes(case: int, kappa_co=None, found: Branches | None = None, **overrides) -> list[tuple]:
    """How many branches are negative where, over the sweep, split at the zero crossings.

    Parameters
    ----------
    case : int
        A case of Table 1, 1 to 6.
    kappa_co : array_like or None
        The sweep, shape ``(N,)``, 1/m, increasing; None:
        :data:`KAPPA_CO`.
    found : Branches or None
        :func:`branches` of the same sweep, when already computed.
    \\*\\*overrides : float
        Those of :func:`graspstab.paper.example.example_grasp`.

    Returns
    -------
    list of tuple
        ``(from, to, count)``: a range of kappa_co (1/m) and the number
        of negative branches in it (the unstable modes); neighbouring
        ranges of one count merged.
    """
    kappa = KAPPA_CO if kappa_co is None else np.asarray(kappa_co, float)
    found = branches(case, kappa, **overrides) if found is None else found
    cuts = [float(kappa[0])] + [c.kappa for c in zero_crossings(case, kappa, found, **overrides)]
    cuts.append(float(kappa[-1]))
    out = []
    for lo, hi in zip(cuts[:-1], cuts[1:], strict=True):
        inside = (kappa > lo + 1e-9) & (kappa < hi - 1e-9)
        if not np.any(inside):
            continue
        count = int(np.sum(found.values[np.flatnonzero(inside)[0]] < 0))
        if out and out[-1][2] == count:
            out[-1] = (out[-1][0], hi, count)
        else:
            out.append((lo, hi, count))
    return out


def eigenvalue_figure(case: int, kappa_co=None, reading: str = "branches", **overrides):
    """Figure 5-10 for a case of Table 1: panels (a) all eigenvalues, (b) the same, signed log scale.

    ``kappa_co`` defaults to :data:`KAPPA_CO`; ``reading`` is "branches" (a colour is one
    eigenvalue followed by its eigenvector, :func:`branches`, named by its motion,
    :func:`branch_motions`) or "sorted" (a colour is the m-th smallest); overrides are those of
    :func:`graspstab.paper.example.example_grasp`.  Panel (b) is symmetric-logarithmic, linear
    within +-:data:`LINTHRESH`, from YLIM[0] to YLIM[1] in every figure; each zero crossing of a
    branch (:func:`zero_crossings`) is marked in both panels.

    Parameters
    ----------
    case : int
        A case of Table 1, 1 to 6.
    kappa_co : array_like or None
        The sweep, shape ``(N,)``, 1/m, increasing; None:
        :data:`KAPPA_CO`.
    reading : str
        ``"branches"`` or ``"sorted"`` (else UsageError).
    \\*\\*overrides : float
        Those of :func:`graspstab.paper.example.example_grasp`.

    Returns
    -------
    matplotlib.figure.Figure
        8 x 8.6 inches; x axis kappa_co in 1/m, y the eigenvalues (N/m
        along shifts, N m along a turn).
    """
    if reading not in ("branches", "sorted"):
        raise UsageError("reading", f"must be 'branches' or 'sorted' (got {reading!r})")
    kappa = KAPPA_CO if kappa_co is None else np.asarray(kappa_co, float)
    found = branches(case, kappa, **overrides)
    eigs = found.values if reading == "branches" else found.sorted
    names = branch_motions(case, kappa, found, **overrides) if reading == "branches" else None
    crossings = zero_crossings(case, kappa, found, **overrides)
    lo, hi = float(kappa[0]), float(kappa[-1])
    critical = paper.critical_curvature(case, lo, hi, **overrides)
    # the panels one above the other, so that the figure reads at the width of a page
    import matplotlib.pyplot as plt  # matplotlib only when a figure is drawn: the branches need numpy alone

    fig, axes = plt.subplots(2, 1, figsize=(8.0, 8.6), facecolor="white", layout="constrained", sharex=True)
    for ax, panel in zip(axes, "ab", strict=True):
        ax.set_facecolor("white")
        if panel == "b":
            ax.set_yscale("symlog", linthresh=LINTHRESH, linscale=1.0)
            ax.axhspan(-LINTHRESH, LINTHRESH, color="0.92", zorder=0,
                       label=rf"linear within $\pm${LINTHRESH:g} (panel b)")
        for m in range(eigs.shape[-1]):
            label = (f"{m + 1}: {names[m]}" if reading == "branches"
                     else rf"$\lambda_{m + 1}$ ({m + 1}. smallest)")
            ax.plot(kappa, eigs[:, m], lw=1.6, label=label, gid=f"{reading}:{m + 1}")
        ax.axhline(0.0, color="black", lw=0.8)
        if critical is not None:
            ax.axvline(critical, color="grey", ls="--", lw=1.0,
                       label=rf"critical $\kappa_{{co}}$ = {critical:.2f} 1/m")
        if crossings:
            where = ", ".join(f"{c.kappa:.2f} (branch {c.branch})" for c in crossings)
            ax.plot([c.kappa for c in crossings], [0.0] * len(crossings), "o", ms=7, mfc="none", mec="black",
                    mew=1.4, ls="none", label=f"zero crossings at {where} 1/m", gid="zero-crossings")
        if panel == "b":
            ax.set_xlabel(r"$\kappa_{co}$, curvature of the objects at their contact (1/m)")
        ax.set_ylabel(EIGENVALUE_LABEL)
        ax.set_xlim(0.0, kappa[-1])
        ax.set_title("(a) all eigenvalues, linear scale" if panel == "a"
                     else f"(b) the same, signed log scale (linear within $\\pm${LINTHRESH:g})", fontsize=10)
        ax.grid(True, lw=0.4, alpha=0.5)
    axes[1].set_ylim(*YLIM)
    axes[1].set_yticks(YTICKS)
    if critical is None:  # say where the smallest eigenvalue, still positive, reaches zero beyond the axis
        beyond = paper.critical_curvature(case, hi, 2.0 * hi, **overrides)
        note = (f"stable on the whole axis; the smallest eigenvalue\nreaches zero beyond it, "
                f"at {beyond:.2f} 1/m" if beyond is not None else
                f"stable on the whole axis and up to {2.0 * hi:g} 1/m")
        axes[1].text(0.02, 0.04, note, transform=axes[1].transAxes, fontsize=8, va="bottom",
                     bbox={"facecolor": "white", "edgecolor": "0.7", "alpha": 0.9})
    handles, labels = axes[1].get_legend_handles_labels()
    fig.legend(handles, labels, loc="outside lower center", ncols=2, fontsize=9, frameon=False)
    spec = paper.CASES[case]
    fig.suptitle(f"Figure {spec.figure}: case {case}, {hessian_mathtext(case)}")
    return fig


def branch_numbers(case: int, kappa_co, **overrides) -> str:
    """The branches of the case's figure at the given kappa_co (points of :data:`KAPPA_CO`), as text.

    First each branch's motion (:func:`branch_motions`), then one line per kappa_co, one column
    per branch in the figure's order (colours), five significant digits; rounding noise (below
    1e-10 of the largest eigenvalue at that kappa_co) prints as 0; then the zero crossings and
    how many branches are negative where (:func:`unstable_modes`), kappa_co to 4 decimals.

    Parameters
    ----------
    case : int
        A case of Table 1, 1 to 6.
    kappa_co : array_like
        The rows, 1/m: points of :data:`KAPPA_CO` (else UsageError).
    \\*\\*overrides : float
        Those of :func:`graspstab.paper.example.example_grasp`.

    Returns
    -------
    str
        The lines above, joined by newlines.
    """
    kappa = np.asarray(kappa_co, float)
    index = [int(np.argmin(np.abs(KAPPA_CO - k))) for k in kappa]
    if not np.allclose(KAPPA_CO[index], kappa, rtol=0, atol=1e-12):
        raise UsageError("kappa_co", "each must be a point of KAPPA_CO (the figures' grid)")
    found = branches(case, KAPPA_CO, **overrides)
    n = found.values.shape[-1]
    names = branch_motions(case, KAPPA_CO, found, **overrides)
    lines = [f"branch {m + 1}: {name}" for m, name in enumerate(names)]
    lines.append("kappa_co (1/m)  " + "  ".join(f"{f'branch {m + 1}':>9}" for m in range(n)))
    for k, t in zip(kappa, index, strict=True):
        row = found.values[t]
        scale = float(np.max(np.abs(row)))
        lines.append(f"{k:14.2f}  " + "  ".join(f"{number(x, 5, scale):>9}" for x in row))
    crossings = zero_crossings(case, KAPPA_CO, found, **overrides)
    lines += [f"zero crossing: branch {c.branch} {'falls below' if c.down else 'rises above'} 0 at {c.kappa:.4f} 1/m"
              for c in crossings] or [f"zero crossings: none on [{KAPPA_CO[0]:g}, {KAPPA_CO[-1]:g}] 1/m"]
    lines += [f"negative branches (unstable modes) on [{lo:.4f}, {hi:.4f}] 1/m: {count}"
              for lo, hi, count in unstable_modes(case, KAPPA_CO, found, **overrides)]
    return "\n".join(lines)


def finger_curvature_figure(sweep, bands=()):
    """Each case's critical kappa_co against the reading kappa_c of the lost Figure 4.

    ``sweep`` is a :func:`graspstab.paper.claims.finger_curvature_sweep`; each of
    ``bands`` is (lo, hi, label), a range of kappa_c shaded.

    Parameters
    ----------
    sweep : pandas.DataFrame
        Indexed by kappa_c (1/m), a column ``"case N"`` per case of
        Table 1 holding its critical kappa_co (1/m; NaN: stable).
    bands : sequence of tuple
        ``(lo, hi, label)``, kappa_c in 1/m; the first two are drawn.

    Returns
    -------
    matplotlib.figure.Figure
        Critical kappa_co (1/m) against kappa_c (1/m).
    """
    import matplotlib.pyplot as plt  # as in eigenvalue_figure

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
