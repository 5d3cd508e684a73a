"""Figures of the design maps: one case's map with every edge of its stable region, and the six cases side by side."""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.colors import ListedColormap, TwoSlopeNorm
from matplotlib.lines import Line2D
from matplotlib.patches import Patch, Rectangle
from matplotlib.ticker import MaxNLocator

from .. import paper
from ..errors import GraspError
from ..paper.figures import hessian_mathtext
from .maps import DEFAULT_RANGES, MEASURE_LABELS, SYMBOLS, UNITS, StabilityMap, label, map_data
from .search import Design


def _levels(values: np.ndarray):
    """Contour levels at round numbers on both sides of zero, the norm centred at zero, the colorbar's extension."""
    finite = values[np.isfinite(values)]
    zmin, zmax = (float(finite.min()), float(finite.max())) if finite.size else (-1.0, 1.0)
    scale = max(abs(zmin), abs(zmax)) or 1.0
    neg = finite[finite < 0]
    # near the edge of condition (20) the smallest eigenvalue dives to -inf: keep a few such
    # points from flattening the colours of the rest
    low = max(zmin, 1.25 * float(np.quantile(neg, 0.1))) if neg.size else 0.0
    high = zmax if zmax > 0 else 0.0
    locator = MaxNLocator(nbins=8, steps=[1, 2, 2.5, 5, 10])
    below = locator.tick_values(low, 0.0)[:-1] if low < 0 else np.empty(0)
    above = locator.tick_values(0.0, high)[1:] if high > 0 else np.empty(0)
    below = below[max(np.searchsorted(below, low, side="right") - 1, 0):]  # the first level at or below low
    above = above[:np.searchsorted(above, high) + 1]  # the last level at or above high
    levels = np.concatenate([below, [0.0], above])
    if levels.size < 2:  # a map of zeros
        levels = np.array([-scale, 0.0, scale])
    extend = {(False, False): "neither", (True, False): "min", (False, True): "max", (True, True): "both"}[
        (zmin < levels[0], zmax > levels[-1])]
    half = max(-levels[0], levels[-1])  # a one-sided map keeps the colours of a two-sided one
    vmin, vmax = (levels[0], levels[-1]) if levels[0] < 0 < levels[-1] else (-half, half)
    return levels, TwoSlopeNorm(vcenter=0.0, vmin=vmin, vmax=vmax), extend


def _fmt(value: float) -> str:
    return f"{value:.4g}"


def figure_from(data: StabilityMap, optimum: Design | None = None):
    """Draw a computed :class:`~graspstab.design.maps.StabilityMap`: :func:`map_figure` after the numbers.

    Parameters
    ----------
    data : StabilityMap
        A map of :func:`graspstab.design.maps.map_data`, 2 or more
        values on each axis.
    optimum : Design or None
        A design whose parameters ``data.x`` and ``data.y`` are marked
        with a star and its smallest eigenvalue (mixed SI units) in the
        legend.

    Returns
    -------
    matplotlib.figure.Figure
        One axes, 8 x 5.6 in, x and y in the parameters' SI units, a
        colorbar in the unit of ``data.measure``.

    Raises
    ------
    GraspError
        When an axis has fewer than 2 values.
    """
    if data.xs.size < 2 or data.ys.size < 2:
        raise GraspError("x, y", f"a map figure needs 2 or more values on each axis (got {data.xs.size} x "
                         f"{data.ys.size})")
    fig, ax = plt.subplots(figsize=(8.0, 5.6), facecolor="white", layout="constrained")
    ax.set_facecolor("white")
    xs, ys, Z = data.xs, data.ys, data.values
    handles = []
    flat_hatch, sliding_hatch = "\\\\\\", "///"
    if np.any(data.violates_20):
        handles.append(Patch(facecolor="0.9", edgecolor="0.55", hatch=sliding_hatch,
                             label="blank: a sliding finger violates condition (20), $k - \\tilde\\kappa f_x \\leq 0$"))
    if np.any(data.flat):
        handles.append(Patch(facecolor="0.9", edgecolor="0.55", hatch=flat_hatch,
                             label="blank: $\\kappa_{co} = 0$, a flat contact is outside the model"))
    if handles:  # the map is drawn over a hatched grey ground: it shows wherever the map is blank
        ax.add_patch(Rectangle((0, 0), 1, 1, transform=ax.transAxes, facecolor="0.9", edgecolor="0.55",
                               hatch=handles[0].get_hatch(), lw=0, zorder=0))
    if np.any(data.flat) and np.any(data.violates_20) and "kappa_co" in (data.x, data.y):
        span = ax.axvspan if data.x == "kappa_co" else ax.axhspan
        grid = xs if data.x == "kappa_co" else ys
        span(grid[0], grid[1], facecolor="0.9", edgecolor="0.55", hatch=flat_hatch, lw=0, zorder=0.5)
    levels, norm, extend = _levels(Z)
    filled = ax.contourf(xs, ys, Z, levels=levels, norm=norm, cmap="RdBu", extend=extend, zorder=1)
    bar = fig.colorbar(filled, ax=ax, pad=0.02)
    bar.set_label(MEASURE_LABELS[data.measure] + "\n< 0: unstable (red), > 0: stable (blue)")
    ticks = np.unique(np.concatenate([levels[levels < 0][::-2], [0.0], levels[levels > 0][1::2]]))
    bar.set_ticks(ticks, labels=[f"{t:.4g}" for t in ticks])
    if data.boundary is not None:
        # rows unstable from their first point (or after a blank gap) have no crossing to draw
        drawn = np.where(data.crossed, data.boundary, np.nan)
        text = (f"boundary: first {SYMBOLS[data.x]} where the smallest eigenvalue reaches 0" if np.any(data.crossed)
                else f"boundary: none (no change of sign from stable to unstable along {SYMBOLS[data.x]})")
        (line,) = ax.plot(drawn, ys, color="#f1a340", lw=5.0, alpha=0.8, solid_capstyle="butt", zorder=2.5,
                          label=text)
        handles.append(line)
    if data.edges:
        for edge in data.edges:
            ax.plot(edge[:, 0], edge[:, 1], color="black", lw=1.3, zorder=3)
        handles.append(Line2D([], [], color="black", lw=1.3,
                              label="every edge of the stable region: smallest eigenvalue 0 (root-found)"))
    if optimum is not None:
        px, py = optimum.parameters[data.x], optimum.parameters[data.y]
        text = f"most stable: smallest eigenvalue {_fmt(optimum.smallest_eigenvalue)}"
        (mark,) = ax.plot([px], [py], marker="*", ms=15, color="gold", mec="black", mew=1.0, ls="none",
                          zorder=4, clip_on=False, label=text)
        handles.append(mark)
    ax.set_xlim(xs[0], xs[-1])
    ax.set_ylim(ys[0], ys[-1])
    ax.set_xlabel(label(data.x))
    ax.set_ylabel(label(data.y))
    fig.legend(handles=handles, loc="outside lower center", fontsize=8, ncol=2, frameon=False)
    fixed = ", ".join(f"{SYMBOLS[n]} = {_fmt(v)} {UNITS[n]}" for n, v in data.fixed.items())
    if "kappa_c" not in data.fixed and "kappa_c" not in (data.x, data.y):
        fixed += ", $\\kappa_c = 1/r$"
    ax.set_title(f"Case {data.case} of Table 1: $H$ = {hessian_mathtext(data.case)}\n{fixed}", fontsize=10)
    return fig


def map_figure(case: int, x="kappa_co", y="phi", measure: str = "eigenvalue", optimum: Design | None = None,
               **overrides):
    """The stability map of a case as a matplotlib Figure: filled contours centred at zero, the boundary, blanks.

    Red is unstable (smallest eigenvalue < 0), blue stable, white near zero
    (a diverging colormap with ``matplotlib.colors.TwoSlopeNorm`` at
    0); every edge of the stable region (``StabilityMap.edges``: the zero lines of the map, root-found)
    is a black line, the :func:`~graspstab.design.maps.boundary` (the first loss along x, one part
    of them) an orange band beneath; points outside the model are hatched grey, with a legend
    entry saying why.  ``optimum`` (a :class:`~graspstab.design.search.Design`) is marked with a star.

    Parameters
    ----------
    case : int
        The case of Table 1, 1 to 6.
    x, y : str or (str, array_like)
        The parameters of the columns and of the rows, as in
        :func:`graspstab.design.maps.stability_map` (2 or more values
        each).
    measure : str
        "eigenvalue" (mixed SI units), "unit-free" or "verdict", as in
        :func:`graspstab.design.maps.stability_map`.
    optimum : Design or None
        A design to mark, as in :func:`figure_from`.
    \\*\\*overrides : float
        Fixed values of other parameters (SI units).

    Returns
    -------
    matplotlib.figure.Figure
        The figure of :func:`figure_from`.
    """
    return figure_from(map_data(case, x, y, measure, **overrides), optimum)


def overview_figure(x="kappa_co", y="phi", points: int = 101, **overrides):
    """Where each case of Table 1 is stable over two parameters: six small maps side by side.

    Each panel colours the grid by the sign of the smallest eigenvalue (blue
    stable, red unstable, grey where the model does not apply) and draws the
    edges of the stable region (``StabilityMap.edges``, every one in the plotted range, each point
    root-found); axes as :func:`map_figure`.  ``points`` per axis.

    Parameters
    ----------
    x, y : str or (str, array_like)
        The parameters of the columns and of the rows: a name (its
        default range at ``points`` points) or (name, values), SI units.
    points : int
        Points per axis given by its name alone.
    \\*\\*overrides : float
        Fixed values of other parameters (SI units), the same for the
        six cases.

    Returns
    -------
    matplotlib.figure.Figure
        A 2 x 3 grid of axes (cases 1-6 of Table 1), 11 x 6.6 in, with
        a shared legend.
    """
    def axis(a):
        name = a if isinstance(a, str) else a[0]
        values = np.linspace(*DEFAULT_RANGES[name], points) if isinstance(a, str) else a[1]
        return name, np.asarray(values, float)

    (xname, xs), (yname, ys) = axis(x), axis(y)
    fig, axes = plt.subplots(2, 3, figsize=(11.0, 6.6), sharex=True, sharey=True, facecolor="white",
                             layout="constrained")
    colours = ListedColormap(["#d6604d", "#4393c3"])
    for ax, case in zip(axes.flat, paper.CASES, strict=True):
        data = map_data(case, (xname, xs), (yname, ys), **overrides)
        ax.set_facecolor("0.85")  # blank points show the background
        ax.pcolormesh(xs, ys, np.where(np.isfinite(data.values), data.values > 0, np.nan), cmap=colours,
                      vmin=0, vmax=1, shading="nearest", rasterized=True)
        for edge in data.edges or ():
            ax.plot(edge[:, 0], edge[:, 1], color="black", lw=1.6)
        ax.set_title(f"case {case}: {hessian_mathtext(case)}", fontsize=8)
        ax.set_xlim(xs[0], xs[-1])
        ax.set_ylim(ys[0], ys[-1])
    for ax in axes[-1]:
        ax.set_xlabel(label(xname))
    for ax in axes[:, 0]:
        ax.set_ylabel(label(yname))
    fig.legend(handles=[Patch(color="#4393c3", label="stable"), Patch(color="#d6604d", label="unstable"),
                        Patch(color="0.85", label="outside the model (condition (20), or kappa_co = 0)"),
                        plt.Line2D([], [], color="black", lw=1.6,
                                   label="every edge of the stable region (root-found)")],
               loc="outside lower center", ncol=4, fontsize=8, frameon=False)
    return fig


from ..core.args import check_module  # noqa: E402 - after the definitions it wraps

check_module(globals())
