"""Batched eigenvalues over 10^6 grasps of the paper's example, against two baselines.

A 1000 x 1000 grid of kappa_co x phi for case 2 (the issue's target: batched
assembly plus eigenvalues within 2x of numpy's eigvalsh alone on 10^6 5x5
symmetric matrices), and a per-grasp Python loop over hessian() on a sample.

    python benchmarks/bench_eigenvalues.py [--n 1000] [--loop 2000] [--repeat 3]
"""

from __future__ import annotations

import argparse
import time

import numpy as np

import graspstab as gs
from graspstab import paper


def best_of(repeat, fn):
    """The shortest of ``repeat`` wall-clock times of fn(), s, and its last result."""
    times = []
    for _ in range(repeat):
        t = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t)
    return min(times), out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=1000, help="grid side: n x n grasps (default 1000)")
    ap.add_argument("--loop", type=int, default=2000, help="grasps in the Python-loop sample")
    ap.add_argument("--repeat", type=int, default=3, help="best of this many runs")
    args = ap.parse_args(argv)
    kappa = np.linspace(1.0, 100.0, args.n)[:, None]
    phi = np.linspace(0.3, 1.5, args.n)[None, :]
    count = args.n * args.n

    t_batched, lam = best_of(args.repeat,
                             lambda: gs.eigenvalues(paper.example_grasp(2, kappa, phi=phi)))
    stack = np.ascontiguousarray(gs.hessian(paper.example_grasp(2, kappa, phi=phi)))
    t_eig, lam2 = best_of(args.repeat, lambda: np.linalg.eigvalsh(stack))
    assert np.array_equal(lam, lam2)

    rng = np.random.default_rng(0)
    ks, ps = rng.uniform(1, 100, args.loop), rng.uniform(0.3, 1.5, args.loop)
    t_loop, _ = best_of(1, lambda: [np.linalg.eigvalsh(gs.hessian(paper.example_grasp(2, k, phi=p)))
                                    for k, p in zip(ks, ps, strict=True)])
    per_loop, per_batched = t_loop / args.loop, t_batched / count

    print(f"grasps: {count:,} (case 2, {args.n} kappa_co x {args.n} phi), best of {args.repeat}")
    print(f"batched example_grasp + eigenvalues: {t_batched:8.3f} s  ({per_batched * 1e9:7.1f} ns/grasp)")
    print(f"np.linalg.eigvalsh alone:            {t_eig:8.3f} s  ({t_eig / count * 1e9:7.1f} ns/grasp)")
    print(f"Python loop over hessian(), {args.loop} grasps: {t_loop:6.3f} s  ({per_loop * 1e6:7.1f} us/grasp)")
    print(f"ratio batched / eigvalsh alone: {t_batched / t_eig:.2f}  (target <= 2)")
    print(f"speed-up of batched over the loop, per grasp: {per_loop / per_batched:,.0f}x")


if __name__ == "__main__":
    main()
