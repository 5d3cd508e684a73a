"""Every path a user waits on, as a ratio to an anchor measured in the same process (issue 21's table).

Each row times a graspstab path and its anchor interleaved (medians of ``--repeat`` runs), so that a
loaded machine slows both alike; the load average is printed before and after. Rows:

1. ``is_stable`` on 10^6 grasps (case 2, 1000 kappa_co x 1000 phi) on the compiled route
   (graspstab.core.kernel, GRASPSTAB_KERNEL=numba, warm) against a single-threaded numba L D L^T of the
   scaled, stacked H (H computed beforehand; both skipped without numba: ``pip install numba==0.68.1``);
   the compile times are reported apart (the kernel's cold, in a fresh process with an empty numba
   cache, numba's import included), with is_stable on the numpy route and the break-even batch: the
   grasps whose numpy time saved pays for the kernel's compile (kernel.BREAK_EVEN is set from it);
2. ``hessian(g)`` on the same 10^6 grasps against ``numpy.linalg.eigvalsh`` of its result;
3. ``analyze(g).eigenvalues`` against ``eigenvalues(g)`` (2 x 10^5 grasps);
4. one grasp: ``analyze(g).stable`` against one 5 x 5 ``eigvalsh`` (bursts of each in turn, 30 rounds: the
   median of the rounds' ratios);
5. one grasp: ``load_grasp(file)`` against one 5 x 5 ``eigvalsh`` (the same way);
6. ``python -m graspstab analyze FILE`` as a whole process against ``python -c "import numpy,
   scipy.linalg, jsonschema"`` (wall time of the processes);
7. ``design.most_stable`` on the design chapter's three problems (wall seconds, medians after a warm-up;
   no anchor);
8. ``dynamics.simulate`` of 1 s of case 2 (everything it does, the events included) per right-hand
   side evaluated, against one 5 x 5 ``eigvalsh`` (interleaved with as many eigvalsh calls).

    python benchmarks/bench_paths.py [--repeat 5] [--n 1000]
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
from bench_verdict import interleaved  # the same medians of interleaved runs (this folder)

import graspstab as gs
from graspstab import design, dynamics, paper
from graspstab.core import grasp_file

GOALS = {1: 2.0, 2: 0.35, 3: 1.3, 4: 15.0, 5: 65.0, 6: 1.15, 7: 0.1, 8: 5.0}


def per_call(fn, seconds: float = 0.3) -> float:
    """Seconds per call of a fast ``fn``, from as many calls as fit in about ``seconds``."""
    n, t0 = 0, time.perf_counter()
    while time.perf_counter() - t0 < seconds:
        fn()
        n += 1
    return (time.perf_counter() - t0) / n


def per_call_ratio(fn, anchor, rounds: int = 30, seconds: float = 0.02):
    """(ratio, fn's seconds per call, anchor's): bursts of each, about ``seconds`` long, in turn, ``rounds``
    times; the median of the rounds' ratios, and of each one's time per call (rows 4 and 5: a change of the
    machine's speed during the run slows both alike)."""
    ratios, mine, theirs = [], [], []
    for _ in range(rounds):
        a, b = per_call(fn, seconds), per_call(anchor, seconds)
        ratios.append(a / b)
        mine.append(a)
        theirs.append(b)
    return float(np.median(ratios)), float(np.median(mine)), float(np.median(theirs))


def numba_ldlt():
    """A single-threaded numba L D L^T test of positive definiteness of each scaled H, or None without numba."""
    try:
        import numba
    except ImportError:
        return None

    @numba.njit(cache=False)
    def positive(H, out):  # H: (count, n, n), scaled to unit diagonal
        count, n = H.shape[0], H.shape[1]
        L = np.empty((n, n))
        for g in range(count):
            ok = True
            for j in range(n):
                d = H[g, j, j]
                for k in range(j):
                    d -= L[j, k] * L[j, k] * L[k, k]
                if not d > 0.0:
                    ok = False
                    break
                L[j, j] = d
                for i in range(j + 1, n):
                    s = H[g, i, j]
                    for k in range(j):
                        s -= L[i, k] * L[j, k] * L[k, k]
                    L[i, j] = s / d
            out[g] = ok
        return out

    return positive


def routed(route: str, grasp):
    """is_stable(grasp) with GRASPSTAB_KERNEL=route (row 1)."""
    old = os.environ.get("GRASPSTAB_KERNEL")
    os.environ["GRASPSTAB_KERNEL"] = route
    try:
        return gs.is_stable(grasp)
    finally:
        if old is None:
            del os.environ["GRASPSTAB_KERNEL"]
        else:
            os.environ["GRASPSTAB_KERNEL"] = old


def kernel_compile_seconds() -> float:
    """graspstab.core.kernel's first-call compile time (numba's import included), in a fresh process with
    an empty numba cache (row 1)."""
    code = ("import time; t = time.perf_counter(); from graspstab.core import kernel; kernel._compiled(); "
            "print(time.perf_counter() - t)")
    with tempfile.TemporaryDirectory() as cache:
        r = subprocess.run([sys.executable, "-c", code], check=True, capture_output=True, text=True,
                           env={**os.environ, "NUMBA_CACHE_DIR": cache})
    return float(r.stdout.split()[-1])


def process_seconds(argv: list, repeat: int) -> float:
    times = []
    for _ in range(repeat):
        t = time.perf_counter()
        subprocess.run(argv, check=True, capture_output=True)
        times.append(time.perf_counter() - t)
    return float(np.median(times))


#: Row 7: the design chapter's three problems of most_stable, (bounds, case), all at kappa_co = 30 1/m.
DESIGN_PROBLEMS = [({"phi": (0.3, 1.5), "f_x": (0.5, 10.0)}, 2), ({"phi": (0.3, 1.5), "f_x": (2.0, 10.0)}, 2),
                   ({"phi": (0.3, 1.5), "f_x": (2.0, 10.0)}, 5)]


def design_seconds(repeat: int) -> list:
    """Row 7: wall seconds of ``design.most_stable`` on each of DESIGN_PROBLEMS, the median of ``repeat``
    runs interleaved across the problems, after one warm-up call (imports and first-call caches)."""
    design.most_stable(2, DESIGN_PROBLEMS[0][0], kappa_co=30.0)
    times = [[] for _ in DESIGN_PROBLEMS]
    for _ in range(repeat):
        for k, (limits, case) in enumerate(DESIGN_PROBLEMS):
            t0 = time.perf_counter()
            design.most_stable(case, limits, kappa_co=30.0)
            times[k].append(time.perf_counter() - t0)
    return [float(np.median(t)) for t in times]


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=1000, help="grid side for rows 1-2 (default 1000: 10^6 grasps)")
    ap.add_argument("--repeat", type=int, default=5)
    args = ap.parse_args(argv)
    print(f"load average before: {' '.join(f'{x:.2f}' for x in os.getloadavg())} on {os.cpu_count()} cores")
    rows = {}
    kappa = np.linspace(1.0, 100.0, args.n)[:, None]
    phi = np.linspace(0.3, 1.5, args.n)[None, :]
    g = paper.example_grasp(2, kappa, phi=phi)
    H = np.ascontiguousarray(gs.hessian(g).reshape(-1, 5, 5))
    d = 1.0 / np.sqrt(np.abs(np.einsum("gii->gi", H)))
    S = np.ascontiguousarray(H * d[:, :, None] * d[:, None, :])
    kernel = numba_ldlt()
    fns = {"hessian": lambda: gs.hessian(g), "eigvalsh of H": lambda: np.linalg.eigvalsh(H)}
    compile_s = None
    if kernel is not None:
        out = np.empty(len(S), np.bool_)
        t = time.perf_counter()
        kernel(S[:2], out[:2])
        compile_s = time.perf_counter() - t
        kernel_s = kernel_compile_seconds()
        fns["numba LDL^T"] = lambda: kernel(S, out)
        fns["is_stable"] = lambda: routed("numba", g)
        fns["is_stable numpy"] = lambda: routed("numpy", g)
        routed("numba", g)  # compiled (or loaded from numba's cache) here, outside the timing
    t = interleaved(fns, args.repeat)
    if kernel is not None:
        count = g.batch_shape[0] * g.batch_shape[1]
        saved = (t["is_stable numpy"] - t["is_stable"]) / count
        even = f"{kernel_s / saved:.3g} grasps" if saved > 0 else "never (the kernel is not faster)"
        rows[1] = (t["is_stable"] / t["numba LDL^T"],
                   f"is_stable {t['is_stable']:.3f} s (numpy route {t['is_stable numpy']:.3f} s: "
                   f"{count / t['is_stable numpy']:.3g} vs {count / t['is_stable']:.3g} grasps/s), "
                   f"numba {t['numba LDL^T']:.3f} s (+ {compile_s:.2f} s to compile once); the kernel compiles "
                   f"in {kernel_s:.2f} s cold: break-even {even}")
    else:
        rows[1] = (None, "numba not installed: anchor and kernel skipped")
    rows[2] = (t["hessian"] / t["eigvalsh of H"], f"hessian {t['hessian']:.3f} s, eigvalsh {t['eigvalsh of H']:.3f} s")

    g3 = paper.example_grasp(2, np.linspace(1.0, 100.0, 200)[:, None], phi=np.linspace(0.3, 1.5, 1000)[None, :])
    t = interleaved({"analyze": lambda: gs.analyze(g3).eigenvalues, "eigenvalues": lambda: gs.eigenvalues(g3)},
                    args.repeat)
    rows[3] = (t["analyze"] / t["eigenvalues"], f"analyze {t['analyze']:.3f} s, eigenvalues {t['eigenvalues']:.3f} s")

    one = paper.example_grasp(2, 30.0)
    H1 = gs.hessian(one)
    def eig1():
        return np.linalg.eigvalsh(H1)

    ratio, a1, e1 = per_call_ratio(lambda: bool(gs.analyze(one).stable), eig1)
    rows[4] = (ratio, f"analyze(g).stable {a1 * 1e6:.0f} us, eigvalsh 5x5 {e1 * 1e6:.1f} us (medians)")
    with tempfile.TemporaryDirectory() as tmp:
        f = Path(tmp) / "g.json"
        f.write_text(grasp_file.dumps(one))
        ratio, load, e1 = per_call_ratio(lambda: grasp_file.load_grasp(f), eig1)
        rows[5] = (ratio, f"load_grasp {load * 1e6:.0f} us, eigvalsh 5x5 {e1 * 1e6:.1f} us (medians)")
        cli = process_seconds([sys.executable, "-m", "graspstab", "analyze", str(f)], args.repeat)
        base = process_seconds([sys.executable, "-c", "import numpy, scipy.linalg, jsonschema"], args.repeat)
        rows[6] = (cli / base, f"analyze process {cli:.3f} s, the imports alone {base:.3f} s")

    secs = design_seconds(args.repeat)
    rows[7] = (max(secs), "seconds: " + ", ".join(f"{s:.3f}" for s in secs))

    g8 = paper.example_grasp(2, 30.0, inertia=True)
    nudge = np.zeros(g8.n_coordinates)
    nudge[0] = 1e-4
    m = dynamics.simulate(g8, nudge, 1.0)  # warm up, and the number of right-hand sides (the same every run)
    count = m.evaluations

    def eigvalsh_per_rhs():  # as many 5 x 5 eigvalsh as simulate evaluates right-hand sides
        for _ in range(count):
            np.linalg.eigvalsh(H1)

    t = interleaved({"simulate": lambda: dynamics.simulate(g8, nudge, 1.0), "eigvalsh": eigvalsh_per_rhs},
                    args.repeat)
    rows[8] = (t["simulate"] / t["eigvalsh"], f"simulate 1 s: {t['simulate']:.3f} s, {count} right-hand sides, "
               f"{t['simulate'] / count * 1e6:.0f} us each (eigvalsh {t['eigvalsh'] / count * 1e6:.1f} us)")

    print(f"{'row':>3}  {'ratio':>8}  {'goal':>6}  met   details")
    for k in sorted(rows):
        ratio, text = rows[k]
        met = "-" if ratio is None else ("yes" if ratio <= GOALS[k] else "no")
        shown = "-" if ratio is None else f"{ratio:8.2f}"
        print(f"{k:3d}  {shown:>8}  {GOALS[k]:6.2f}  {met:4s}  {text}")
    print(f"load average after: {' '.join(f'{x:.2f}' for x in os.getloadavg())}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
