"""Verdicts at memory speed: the sign-only is_stable, the fused assembly and chunked analysis, side by side.

On a 1000 x 1000 grid of kappa_co x phi of the paper's case 2 (10^6 grasps), in one process,
medians of interleaved repeats:

* the assembly of H, this version against a baseline version of graspstab (by default the
  commit before the fused assembly, checked out into a temporary git worktree), both as the
  assembly pass alone (every chunk's Hessian computed, none kept) and as hessian() end to end;
* is_stable() (sign-only, L D L^T) against eigenvalues() on the same grasps;
* a 1000 x 1000 stability map of the verdict (graspstab.design.stability_map, measure="verdict");
* the bandwidth floor: reading 10^6 lower triangles of a 5 x 5 matrix (15 float64 each) from memory;
* 10^7 grasps (a 10000 x 1000 grid) through is_stable and analyze, with their peak memory (tracemalloc).

    python benchmarks/bench_verdict.py [--n 1000] [--repeat 5] [--baseline 9c73010] [--no-baseline] [--big]
"""

from __future__ import annotations

import argparse
import importlib.util
import subprocess
import sys
import tempfile
import time
import tracemalloc
from pathlib import Path

import numpy as np

import graspstab as gs
from graspstab import paper
from graspstab.core import hessians

ROOT = Path(__file__).resolve().parents[1]


def load_baseline(rev: str, where: Path):
    """graspstab as of git revision ``rev``, imported as the package ``graspstab_baseline``."""
    subprocess.run(["git", "-C", str(ROOT), "worktree", "add", "--detach", "-f", str(where), rev], check=True,
                   capture_output=True)
    path = where / "graspstab"
    spec = importlib.util.spec_from_file_location("graspstab_baseline", path / "__init__.py",
                                                  submodule_search_locations=[str(path)])
    module = importlib.util.module_from_spec(spec)
    sys.modules["graspstab_baseline"] = module
    spec.loader.exec_module(module)
    return module


def interleaved(fns: dict, repeat: int) -> dict:
    """Median wall time of each function, the functions run in turn ``repeat`` times."""
    times = {name: [] for name in fns}
    for _ in range(repeat):
        for name, fn in fns.items():
            t = time.perf_counter()
            fn()
            times[name].append(time.perf_counter() - t)
    return {name: float(np.median(t)) for name, t in times.items()}


def bandwidth_floor(count: int, repeat: int) -> float:
    """Seconds to read ``count`` lower triangles of 5 x 5 float64 matrices (15 numbers each) once."""
    data = np.random.default_rng(0).random((count, 15))
    return interleaved({"read": lambda: data.sum()}, repeat)["read"]


def peak(fn):
    """(seconds, peak traced memory in bytes) of fn()."""
    tracemalloc.start()
    t = time.perf_counter()
    fn()
    seconds = time.perf_counter() - t
    _, top = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    return seconds, top


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=1000, help="grid side: n kappa_co x n phi (default 1000)")
    ap.add_argument("--repeat", type=int, default=5, help="interleaved repeats, medians reported (default 5)")
    ap.add_argument("--baseline", default="9c73010", help="git revision to compare the assembly with")
    ap.add_argument("--no-baseline", action="store_true", help="skip the comparison with the baseline")
    ap.add_argument("--big", action="store_true", help="also run 10^7 grasps through is_stable and analyze")
    args = ap.parse_args(argv)
    kappa = np.linspace(1.0, 100.0, args.n)[:, None]
    phi = np.linspace(0.3, 1.5, args.n)[None, :]
    count = args.n * args.n
    g = paper.example_grasp(2, kappa, phi=phi)
    fns = {
        "assembly pass": lambda: [None for _ in hessians.assembled(g, gradient=False, symmetric=False)],
        "hessian()": lambda: gs.hessian(g),
        "eigenvalues()": lambda: gs.eigenvalues(g),
        "is_stable()": lambda: gs.is_stable(g),
    }
    base = None
    with tempfile.TemporaryDirectory() as tmp:
        try:
            if not args.no_baseline:
                base = load_baseline(args.baseline, Path(tmp) / "baseline")
                from graspstab_baseline import paper as base_paper

                gb = base_paper.example_grasp(2, kappa, phi=phi)
                assert np.allclose(base.hessian(gb), gs.hessian(g), rtol=1e-12, atol=1e-9), "the two versions differ"
                hb = sys.modules["graspstab_baseline.hessians"]
                fns["baseline assembly pass"] = lambda: [hb._grasp_hessian_cf(part) for _, part in gb.chunks(hb.CHUNK)]
                fns["baseline hessian()"] = lambda: base.hessian(gb)
                fns["baseline is_stable()"] = lambda: base.is_stable(gb)
            stack = np.ascontiguousarray(gs.hessian(g))
            fns["eigvalsh alone"] = lambda: np.linalg.eigvalsh(stack)
            from graspstab import design

            xs, ys = ("kappa_co", np.linspace(0.0, 100.0, args.n)), ("phi", np.linspace(0.3, 1.5, args.n))
            fns["verdict map"] = lambda: design.stability_map(2, xs, ys, measure="verdict")
            t = interleaved(fns, args.repeat)
            floor = bandwidth_floor(count, args.repeat)
        finally:  # no worktree left behind, also when a check above fails
            if not args.no_baseline:
                subprocess.run(["git", "-C", str(ROOT), "worktree", "remove", "--force", str(Path(tmp) / "baseline")],
                               capture_output=True)

    def rate(seconds):
        return f"{count / seconds / 1e6:6.2f} M grasps/s"

    print(f"{count:,} grasps (case 2, {args.n} kappa_co x {args.n} phi), medians of {args.repeat} interleaved runs")
    for name in fns:
        print(f"  {name:24s} {t[name]:7.3f} s   {rate(t[name])}")
    print(f"  {'bandwidth floor':24s} {floor:7.3f} s   {rate(floor)}  (reading 15 float64 per grasp once)")
    print(f"is_stable() against eigenvalues(): {t['eigenvalues()'] / t['is_stable()']:.1f}x faster (target >= 3)")
    print(f"is_stable() against the bandwidth floor: {t['is_stable()'] / floor:.0f}x the floor")
    if base is not None:
        print(f"assembly pass against the baseline: {t['baseline assembly pass'] / t['assembly pass']:.1f}x faster "
              f"(target >= 3); hessian() end to end {t['baseline hessian()'] / t['hessian()']:.1f}x; "
              f"is_stable() {t['baseline is_stable()'] / t['is_stable()']:.1f}x")
    print(f"verdict map {args.n} x {args.n}: {t['verdict map']:.3f} s (target <= 0.5 s)")
    if args.big:
        big = paper.example_grasp(2, np.linspace(1.0, 100.0, 10_000)[:, None], phi=phi)
        for name, fn in (("is_stable", gs.is_stable), ("analyze", gs.analyze)):
            seconds, top = peak(lambda fn=fn: fn(big))
            print(f"10^7 grasps, {name}(): {seconds:.1f} s, peak memory {top / 2**20:.0f} MiB (target < 1024)")


if __name__ == "__main__":
    main()
