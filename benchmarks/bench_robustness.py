"""design.robustness at scale: samples per second in one process and on a dask LocalCluster, memory per worker.

Case 2 of the paper with kappa_co ~ N(53.4, 0.534) (the issue's check), in one run:

* in this process (no scheduler): wall time and samples per second for ``--local`` samples, and the
  peak memory Python allocates meanwhile (tracemalloc);
* on a ``dask.distributed.LocalCluster`` of ``--workers`` processes (one thread each): wall time for
  ``--samples`` samples, and each worker's peak resident memory (``ru_maxrss``, read on the worker at
  the end): bounded by one task's blocks, not by the number of samples;
* the probability and its interval against ``scipy.stats.norm.cdf`` at the critical kappa_co, and
  whether the cluster's counts equal those of this process for the same seed (``--check`` samples).

The machine's load (``os.getloadavg``) is printed before and after: the numbers are only comparable
on an idle machine.

    python benchmarks/bench_robustness.py [--samples 100000000] [--local 1000000] [--workers 2] [--check 1000000]
"""

from __future__ import annotations

import argparse
import os
import resource
import time
import tracemalloc

from scipy import stats

from graspstab import paper
from graspstab.design import robustness

SPREAD = {"kappa_co": ("normal", 53.4, 0.534)}


def case2(**p):
    return paper.example_grasp(2, **p)


def peak_rss_mib() -> float:
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--samples", type=int, default=10**8, help="samples on the cluster (default 1e8)")
    parser.add_argument("--local", type=int, default=10**6, help="samples in this process (default 1e6)")
    parser.add_argument("--check", type=int, default=10**6, help="samples run both ways to compare (default 1e6)")
    parser.add_argument("--workers", type=int, default=2)
    args = parser.parse_args()
    print(f"load average before: {' '.join(f'{x:.2f}' for x in os.getloadavg())} on {os.cpu_count()} cores")
    critical = paper.critical_curvature(2)
    cdf = stats.norm.cdf(critical, 53.4, 0.534)

    tracemalloc.start()
    t = time.perf_counter()
    alone = robustness(case2, SPREAD, samples=args.local)
    dt = time.perf_counter() - t
    peak = tracemalloc.get_traced_memory()[1] / 2**20
    tracemalloc.stop()
    print(f"one process: {args.local:.0e} samples in {dt:.2f} s ({args.local / dt:,.0f} per s), "
          f"peak allocated {peak:.0f} MiB; P = {alone.probability:.5f} "
          f"[{alone.interval[0]:.5f}, {alone.interval[1]:.5f}], CDF {cdf:.5f}")

    import distributed

    with distributed.LocalCluster(n_workers=args.workers, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster, distributed.Client(cluster) as client:
        here = robustness(case2, SPREAD, samples=args.check, seed=1)
        there = robustness(case2, SPREAD, samples=args.check, seed=1, scheduler=client)
        print(f"{args.check:.0e} samples, seed 1: the cluster's counts equal this process's: {here == there}")
        t = time.perf_counter()
        big = robustness(case2, SPREAD, samples=args.samples, scheduler=client)
        dt = time.perf_counter() - t
        rss = client.run(peak_rss_mib)
    inside = big.interval[0] <= cdf <= big.interval[1]
    print(f"cluster of {args.workers} workers: {args.samples:.0e} samples in {dt:.1f} s "
          f"({args.samples / dt:,.0f} per s); peak resident memory per worker: "
          + ", ".join(f"{v:.0f} MiB" for v in rss.values()))
    print(f"P = {big.probability:.6f} [{big.interval[0]:.6f}, {big.interval[1]:.6f}]; the normal CDF "
          f"{cdf:.6f} is inside: {inside}; undecided {big.undecided}")
    print(f"load average after: {' '.join(f'{x:.2f}' for x in os.getloadavg())}")


if __name__ == "__main__":
    main()
