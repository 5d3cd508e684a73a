"""Time one simulated nudge of the paper's grasp (1 s of motion) and the execution of the chapter on motion.

The targets: ``graspstab.dynamics.simulate`` of 1 s of case 2 at kappa_co = 30 1/m (a 1 mm nudge
in a random direction, DOP853 at relative tolerance 1e-10, the contact forces at every sample)
within 2 s of wall time, best of 3; and ``book/dynamics.ipynb`` executed top to bottom in a fresh
kernel (a copy, in a temporary folder) within 60 s.

    python benchmarks/bench_simulate.py [--case 2] [--kappa-co 30] [--repeat 3] [--no-chapter]
"""

from __future__ import annotations

import argparse
import shutil
import sys
import tempfile
import time
from pathlib import Path

from bench_eigenvalues import best_of  # the same timing (benchmarks/ is on the path)

from graspstab import dynamics, paper

BOOK = Path(__file__).resolve().parents[1] / "book"


def chapter_seconds() -> float:
    """Wall time of executing a copy of book/dynamics.ipynb with book/execute.py's own function."""
    sys.path.insert(0, str(BOOK))
    from execute import execute

    with tempfile.TemporaryDirectory() as tmp:
        copy = Path(tmp) / "dynamics.ipynb"
        shutil.copy(BOOK / "dynamics.ipynb", copy)
        start = time.perf_counter()
        execute(copy)
        return time.perf_counter() - start


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--case", type=int, default=2, help="case of Table 1 (default 2)")
    ap.add_argument("--kappa-co", type=float, default=30.0, help="kappa_co, 1/m (default 30)")
    ap.add_argument("--repeat", type=int, default=3, help="best of this many runs (default 3)")
    ap.add_argument("--no-chapter", action="store_true", help="skip executing the chapter")
    args = ap.parse_args(argv)
    g = paper.example_grasp(args.case, args.kappa_co, inertia=True)
    nudge = 1e-3 * dynamics.random_direction(g, seed=1)
    seconds, motion = best_of(args.repeat, lambda: dynamics.simulate(g, nudge, 1.0))
    print(f"simulate 1 s of case {args.case}, kappa_co = {args.kappa_co:g} 1/m: {seconds:.2f} s wall "
          f"(best of {args.repeat}; {motion.evaluations} right-hand sides, {motion.t.size} samples, "
          f"T + U drift {motion.energy_drift:.1e} of the energy added); target 2 s")
    if not args.no_chapter:
        print(f"book/dynamics.ipynb executed in {chapter_seconds():.1f} s wall; target 60 s")


if __name__ == "__main__":
    main()
