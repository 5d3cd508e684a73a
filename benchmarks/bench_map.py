"""Time a 400 x 400 stability map of case 2 (kappa_co x phi): computed, then drawn to a PNG.

The target: computing the map and its boundary (graspstab.design.stability_map
and graspstab.design.boundary) and drawing it (graspstab.design.map_figure,
rendered to a PNG in memory) within 2 s, best of 3.

    python benchmarks/bench_map.py [--n 400] [--case 2] [--repeat 3] [--target 2.0]
"""

from __future__ import annotations

import argparse
import io

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from bench_eigenvalues import best_of  # noqa: E402  (the same timing, benchmarks/ is on the path)

from graspstab import design  # noqa: E402


def png(fig) -> int:
    """Render a figure to a PNG in memory (150 dpi, as the command line writes it); its size in bytes."""
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=150, facecolor="white")
    plt.close(fig)
    return buf.getbuffer().nbytes


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=400, help="grid side: n kappa_co x n phi (default 400)")
    ap.add_argument("--case", type=int, default=2, help="case of Table 1 (default 2)")
    ap.add_argument("--repeat", type=int, default=3, help="best of this many runs (default 3)")
    ap.add_argument("--target", type=float, default=2.0, help="target for compute + draw, s (default 2)")
    args = ap.parse_args(argv)
    x = ("kappa_co", np.linspace(*design.DEFAULT_RANGES["kappa_co"], args.n))
    y = ("phi", np.linspace(*design.DEFAULT_RANGES["phi"], args.n))

    t_map, Z = best_of(args.repeat, lambda: design.stability_map(args.case, x, y))
    t_boundary, b = best_of(args.repeat, lambda: design.boundary(args.case, x, y))
    t_data, data = best_of(args.repeat, lambda: design.map_data(args.case, x, y))
    t_draw, size = best_of(args.repeat, lambda: png(design.figure_from(data)))
    t_figure, _ = best_of(args.repeat, lambda: png(design.map_figure(args.case, x, y)))
    assert np.array_equal(Z, data.values, equal_nan=True) and np.array_equal(b, data.boundary, equal_nan=True)

    print(f"case {args.case}: {args.n} kappa_co x {args.n} phi = {args.n * args.n:,} grasps, best of {args.repeat}")
    print(f"stability_map:                          {t_map:6.3f} s")
    print(f"boundary (its own map + root finding):  {t_boundary:6.3f} s  ({np.count_nonzero(np.isfinite(b))} "
          f"of {b.size} rows cross)")
    print(f"stability_map + boundary:               {t_map + t_boundary:6.3f} s  (as two separate calls)")
    print(f"map_data (map and boundary, one grid):  {t_data:6.3f} s")
    print(f"{f'draw (figure_from + PNG, {size / 1e3:.0f} kB):':40s}{t_draw:6.3f} s")
    print(f"map_figure + PNG, end to end:           {t_figure:6.3f} s")
    total = t_map + t_boundary + t_draw
    for what, t in (("stability_map + boundary + draw", total), ("map_figure + PNG end to end", t_figure)):
        verdict = "met" if t <= args.target else "NOT met"
        print(f"target {args.target:g} s for {what}: {verdict} ({t:.3f} s)")


if __name__ == "__main__":
    main()
