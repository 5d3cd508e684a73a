"""The compiled verdict (graspstab.core.kernel) against the numpy route it must equal, and the rule that picks one.

The numpy route (:func:`graspstab.core.stability._verdict` chunk by chunk) is the reference.  The
kernel repeats its arithmetic: its H, H_bound, G and G's scale are compared bit for bit, its verdicts
(in equilibrium, condition 20, decision) exactly, on the paper's six cases over kappa_co x phi grids
through their critical values and the undecided band, on random grasps (many fingers, friction or not
at each contact, objects sliding or rolling) in batches of the shapes (), (n,) and (a, b), and at the
edge of condition (20), where H holds inf and NaN.  The kernel's code runs as plain Python too (no
numba needed: those tests always run); the compiled kernel's tests are skipped when numba is not
installed (an optional extra), and only then.
"""

from __future__ import annotations

import dataclasses
import json
import math
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import graspstab as gs
from graspstab import paper
from graspstab.core import kernel, stability
from graspstab.core.assembly import _finger_shape, assemble
from graspstab.core.model import Grasp, GraspedObject
from graspstab.errors import UsageError
from graspstab.verification.random_grasps import random_grasps

ROOT = Path(__file__).resolve().parents[1]
HAS_NUMBA = kernel._available()
needs_numba = pytest.mark.skipif(not HAS_NUMBA, reason="numba is not installed (the optional extra graspstab[fast])")


def numpy_verdicts(grasp) -> np.ndarray:
    """The reference: the numpy route of stability._verdicts, (*b, 3) int8."""
    return stability.chunked(grasp, lambda a: np.moveaxis(stability._verdict(a), 0, -1), (3,), dtype=np.int8,
                             bound=True, symmetric=False)


@pytest.fixture(scope="module")
def compiled():
    if not HAS_NUMBA:
        pytest.skip("numba is not installed (the optional extra graspstab[fast])")
    return kernel._compiled()


def _assert_assembly_bit_for_bit(grasp, fn, threads=None):
    """The kernel's H (lower triangle), H_bound, G and G's scale are the numpy assembly's, bit for bit
    (the grasps cut into blocks for ``threads`` threads, by default as many as _run takes)."""
    _, H, B, G = kernel._run(fn, grasp, debug=True, threads=threads)
    n = grasp.n_coordinates
    a = assemble(grasp, bound=True, symmetric=False)
    np.testing.assert_array_equal(H, np.tril(np.moveaxis(a.H, (0, 1), (-2, -1)).reshape(-1, n, n)))
    np.testing.assert_array_equal(B, np.moveaxis(a.H_bound, 0, -1).reshape(-1, n))
    np.testing.assert_array_equal(G[:, 0], np.moveaxis(a.G, 0, -1).reshape(-1, n))
    np.testing.assert_array_equal(G[:, 1], np.moveaxis(a.G_scale, 0, -1).reshape(-1, n))


def _grid(case, n_kappa=41, n_phi=7):
    """kappa_co x phi of a case, through its critical kappa_co (and the values next to it) and the band."""
    crit = paper.critical_curvature(case)
    kappa = list(np.linspace(1.0, 100.0, n_kappa))
    if crit is not None:
        kappa += list(crit * (1.0 + np.linspace(-1e-12, 1e-12, 9))) + [np.nextafter(crit, 0), crit,
                                                                        np.nextafter(crit, 200)]
    return paper.example_grasp(case, np.array(kappa)[:, None], phi=np.linspace(0.3, 1.5, n_phi)[None, :])


def _batched(grasp: Grasp, a: int = 3, b: int = 4) -> Grasp:
    """A random grasp made a batch of shape (a, b): the contact curvatures along a, the stiffness along b."""
    scale_c = np.linspace(0.7, 1.3, a)[:, None]
    scale_k = np.linspace(0.5, 2.0, b)[:, None]

    def obj(o):
        c = dataclasses.replace(o.contact, curvature=o.contact.curvature * scale_c)
        fingers = tuple(dataclasses.replace(f, stiffness=f.stiffness * scale_k) for f in o.fingers)
        return GraspedObject(c, fingers)

    return Grasp(tuple(obj(o) for o in grasp.objects), grasp.object_friction)


def _many_fingers(grasps: list, friction: bool) -> Grasp:
    """The fingers of several random grasps put on one pair of objects (up to 9 fingers each)."""
    fingers = [[], []]
    for g in grasps:
        for i, _, f in g.fingers:
            fingers[i].append(dataclasses.replace(f, name=f"{i + 1}{len(fingers[i]) + 1}"))
    objects = tuple(GraspedObject(grasps[0].objects[i].contact, tuple(fingers[i][:9])) for i in range(2))
    return Grasp(objects, friction)


def _edge_of_condition_20(rolling: bool) -> Grasp:
    """A batch of (3,): a sliding finger with k_y - kappa~ f_x = 0 exactly (H holds inf/NaN), and either side."""
    g = paper.example_grasp(2, 30.0)
    objects = list(g.objects)
    o = objects[0]
    fingers = list(o.fingers)
    k = fingers[1]  # finger 12 slides
    assert not k.friction
    # kappa_c = kappa_f = 2: kappa~ = 1 exactly, and f_x = k_y makes the margin exactly 0
    ky = float(k.stiffness[1])
    fingers[1] = dataclasses.replace(k, curvature=2.0, finger_curvature=2.0,
                                     force=np.array([[ky * 0.5, 0.0], [ky, 0.0], [ky * 1.5, 0.0]]))
    objects[0] = GraspedObject(o.contact, tuple(fingers))
    return Grasp(tuple(objects), rolling)


# -- the kernel's code as plain Python: always run --------------------------------------------------
def test_python_kernel_assembles_the_numpy_H_G_and_bound_bit_for_bit_on_case_2():
    _assert_assembly_bit_for_bit(_grid(2, 5, 3), kernel._kernel)


def test_python_kernel_in_threads_assembles_and_decides_as_numpy_wherever_the_blocks_are_cut():
    g = _grid(2, 5, 3)  # 17 x 3 grasps: with 3 threads, 12 blocks, cut inside rows and empty ones
    for threads in (2, 3, 20):
        _assert_assembly_bit_for_bit(g, kernel._kernel, threads)
        out = kernel._run(kernel._kernel, g, threads=threads)[0]
        np.testing.assert_array_equal(out, kernel._run(kernel._kernel, g, threads=1)[0])


def test_python_kernel_gives_the_numpy_verdicts_on_a_small_grid_of_each_case():
    for case in range(1, 7):
        g = _grid(case, 4, 2)
        np.testing.assert_array_equal(kernel._verdicts_by_kernel(g, kernel._kernel), numpy_verdicts(g))


# -- the compiled kernel --------------------------------------------------------------------------
@needs_numba
@pytest.mark.parametrize("case", range(1, 7))
def test_compiled_kernel_assembles_the_numpy_H_G_and_bound_bit_for_bit(case, compiled):
    _assert_assembly_bit_for_bit(_grid(case), compiled)


@needs_numba
@pytest.mark.parametrize("case", range(1, 7))
def test_compiled_kernel_verdicts_equal_numpy_over_kappa_phi_through_the_critical_values(case, compiled):
    g = _grid(case)
    np.testing.assert_array_equal(kernel._verdicts_by_kernel(g, compiled), numpy_verdicts(g))


@needs_numba
def test_the_band_around_a_critical_value_is_handed_to_numpy_and_decided_as_numpy_decides_it(compiled):
    """Within 2 tau of the boundary the kernel decides nothing; its final verdicts there are numpy's."""
    crit = paper.critical_curvature(2)
    g = paper.example_grasp(2, crit * (1.0 + np.linspace(-1e-11, 1e-11, 401)))
    raw = kernel._run(compiled, g)[0][:, 2]
    assert np.any(raw == kernel._BAND)  # the band is reached: the hand-over is exercised
    final = kernel._verdicts_by_kernel(g, compiled)
    np.testing.assert_array_equal(final, numpy_verdicts(g))
    reference = numpy_verdicts(g)[:, 2]
    assert set(np.unique(reference)) >= {stability.POSITIVE, stability.NOT_POSITIVE}


@needs_numba
def test_compiled_kernel_equals_numpy_on_random_grasps_single_and_batched(compiled):
    for g in random_grasps(60, seed=7):
        for grasp in (g, _batched(g)):
            _assert_assembly_bit_for_bit(grasp, compiled)
            np.testing.assert_array_equal(kernel._verdicts_by_kernel(grasp, compiled), numpy_verdicts(grasp))


@needs_numba
@pytest.mark.parametrize("friction", [False, True])
def test_compiled_kernel_equals_numpy_with_many_fingers_on_sliding_and_rolling_objects(friction, compiled):
    grasps = random_grasps(12, seed=3)
    g = _many_fingers(grasps, friction)
    assert max(len(o.fingers) for o in g.objects) >= 6
    assert {f.friction for _, _, f in g.fingers} == {True, False}
    for grasp in (g, _batched(g, 5, 2)):
        _assert_assembly_bit_for_bit(grasp, compiled)
        np.testing.assert_array_equal(kernel._verdicts_by_kernel(grasp, compiled), numpy_verdicts(grasp))


@needs_numba
@pytest.mark.parametrize("rolling", [False, True])
def test_compiled_kernel_equals_numpy_at_the_edge_of_condition_20_where_H_is_not_finite(rolling, compiled):
    g = _edge_of_condition_20(rolling)
    with np.errstate(all="ignore"):
        H = assemble(g, bound=True).H
    assert not np.all(np.isfinite(H[..., 1]))  # the edge: inf or NaN in H
    out = kernel._verdicts_by_kernel(g, compiled)
    np.testing.assert_array_equal(out, numpy_verdicts(g))
    assert out[1, 1] == 0 and out[1, 2] == stability.UNDECIDED  # condition (20) fails; H cannot be decided


@needs_numba
def test_compiled_kernel_takes_batches_of_every_shape_and_chunks_fingers_that_vary_over_a_large_batch(compiled):
    g0 = paper.example_grasp(2, 30.0)
    np.testing.assert_array_equal(kernel._verdicts_by_kernel(g0, compiled), numpy_verdicts(g0))  # shape ()
    g1 = paper.example_grasp(5, np.linspace(10.0, 90.0, 17))  # (n,)
    np.testing.assert_array_equal(kernel._verdicts_by_kernel(g1, compiled), numpy_verdicts(g1))
    # fingers varying over so many grasps that their sums exceed _BUDGET numbers: made chunk by chunk
    big = paper.example_grasp(2, np.linspace(40.0, 60.0, 3)[:, None], phi=np.linspace(0.3, 1.5, 24000)[None, :])
    assert math.prod(_finger_shape(big)) * (64 + 12 * len(big.fingers)) > kernel._BUDGET
    np.testing.assert_array_equal(kernel._verdicts_by_kernel(big, compiled), numpy_verdicts(big))


@needs_numba
@pytest.mark.parametrize("threads", [1, 2, 3, 7])
def test_compiled_kernel_numbers_and_verdicts_are_numpys_for_any_number_of_threads(threads, compiled):
    """The blocks of grasps run in threads (cut anywhere in a row, the contact varying fastest or
    slowest): H, H_bound, G bit for bit and the verdicts are numpy's, whatever the count."""
    grids = [paper.example_grasp(2, np.linspace(1.0, 100.0, 45)[None, :], phi=np.linspace(0.3, 1.5, 7)[:, None]),
             paper.example_grasp(5, np.linspace(1.0, 100.0, 45)[None, :], phi=np.linspace(0.3, 1.5, 7)[:, None]),
             _grid(3), _batched(random_grasps(1, seed=4)[0], 5, 9)]
    for g in grids:
        _assert_assembly_bit_for_bit(g, compiled, threads)
        out = kernel._run(compiled, g, threads=threads)[0].reshape(g.batch_shape + (3,))
        raw = numpy_verdicts(g)
        band = out[..., 2] == kernel._BAND
        np.testing.assert_array_equal(out[~band], raw[~band])


@needs_numba
def test_numba_set_num_threads_sets_the_kernels_threads_and_its_verdicts_do_not_change(compiled):
    import numba

    count = 4 * kernel._PER_THREAD
    g = paper.example_grasp(2, np.linspace(1.0, 100.0, 512)[:, None], phi=np.linspace(0.3, 1.5, 256)[None, :])
    # and fingers varying over the whole batch: its chunks run in the threads
    chunked = paper.example_grasp(5, np.linspace(40.0, 60.0, 3)[:, None],
                                  phi=np.linspace(0.3, 1.5, 3 * 24000).reshape(3, 24000))
    assert math.prod(_finger_shape(chunked)) * (64 + 12 * len(chunked.fingers)) > kernel._BUDGET
    before = numba.get_num_threads()
    results = {}
    try:
        for threads in sorted({1, min(2, numba.config.NUMBA_NUM_THREADS)}):
            numba.set_num_threads(threads)
            assert kernel._threads(count) == threads
            results[threads] = [kernel._verdicts_by_kernel(x, compiled) for x in (g, chunked)]
    finally:
        numba.set_num_threads(before)
    assert kernel._threads(kernel.MIN_BATCH) == 1  # a small batch: no thread started
    reference = [numpy_verdicts(x) for x in (g, chunked)]
    for outs in results.values():
        for out, ref in zip(outs, reference, strict=True):
            np.testing.assert_array_equal(out, ref)


@needs_numba
def test_compiled_kernel_called_from_two_python_threads_at_once_gives_numpys_verdicts_in_each(compiled):
    """Two callers at once (each cutting its batch for two threads): nothing shared but the compiled code."""
    from concurrent.futures import ThreadPoolExecutor

    grids = [paper.example_grasp(case, np.linspace(1.0, 100.0, 300)[:, None], phi=np.linspace(0.3, 1.5, 250)[None, :])
             for case in (2, 5)]
    assert min(kernel._threads(math.prod(g.batch_shape)) for g in grids) == min(2, kernel._threads(10**9))
    with ThreadPoolExecutor(2) as pool:
        outs = list(pool.map(lambda g: kernel._verdicts_by_kernel(g, compiled), grids))
    for g, out in zip(grids, outs, strict=True):
        np.testing.assert_array_equal(out, numpy_verdicts(g))


@needs_numba
def test_is_stable_under_NUMBA_NUM_THREADS_1_and_2_gives_the_same_verdicts_as_the_numpy_route(tmp_path):
    """In fresh processes (the kernel's threads as numba counts them from the environment), on 300 x 300
    grasps: enough for two threads; the analysis's arrays equal the numpy route's, bit for bit."""
    code = ("import json, sys, numpy as np\nfrom graspstab import paper, analyze\nfrom graspstab.core import kernel\n"
            "g = paper.example_grasp(2, np.linspace(1.0, 100.0, 300)[:, None],"
            " phi=np.linspace(0.3, 1.5, 300)[None, :])\n"
            "a = analyze(g)\n"
            "np.save(sys.argv[1], np.stack([a.in_equilibrium, a.sliding_ok, a.positive_definite, a.undecided,"
            " a.stable]))\n"
            "print(json.dumps(kernel._threads(g.batch_shape[0] * g.batch_shape[1])))\n")
    env = {k: v for k, v in os.environ.items() if k not in (kernel.ENVIRONMENT, "NUMBA_NUM_THREADS")}
    saved = {}
    for route, threads in (("numpy", "1"), ("numba", "1"), ("numba", "2")):
        f = tmp_path / f"{route}{threads}.npy"
        r = subprocess.run([sys.executable, "-c", code, str(f)], capture_output=True, text=True, cwd=tmp_path,
                           env={**env, "PYTHONPATH": str(ROOT), kernel.ENVIRONMENT: route,
                                "NUMBA_NUM_THREADS": threads}, timeout=300)
        assert r.returncode == 0, r.stderr[-2000:]
        assert json.loads(r.stdout.splitlines()[-1]) == int(threads)
        saved[route, threads] = np.load(f)
    assert saved["numpy", "1"][4].any() and not saved["numpy", "1"][4].all()  # both verdicts occur
    np.testing.assert_array_equal(saved["numba", "1"], saved["numpy", "1"])
    np.testing.assert_array_equal(saved["numba", "2"], saved["numpy", "1"])


@needs_numba
def test_is_stable_and_analyze_on_the_forced_kernel_route_equal_the_numpy_route(monkeypatch, compiled):
    g = _grid(2)
    monkeypatch.setenv(kernel.ENVIRONMENT, "numpy")
    a_np, s_np = gs.analyze(g), gs.is_stable(g)
    monkeypatch.setenv(kernel.ENVIRONMENT, "numba")
    a_k, s_k = gs.analyze(g), gs.is_stable(g)
    np.testing.assert_array_equal(s_k, s_np)
    for name in ("in_equilibrium", "sliding_ok", "positive_definite", "undecided", "stable"):
        np.testing.assert_array_equal(getattr(a_k, name), getattr(a_np, name))
    assert gs.is_stable(paper.example_grasp(1, 30.0)) is True  # a single grasp on the forced route: a bool


# -- the rule that picks the route ----------------------------------------------------------------
@pytest.fixture
def fresh(monkeypatch):
    """The route's state as in a new process (nothing compiled, nothing counted), the environment unset."""
    monkeypatch.delenv(kernel.ENVIRONMENT, raising=False)
    monkeypatch.setattr(kernel, "_state", {"kernel": None, "compile_seconds": None, "numpy_grasps": 0})
    return kernel._state


def test_a_single_grasp_and_small_batches_take_numpy_even_with_the_kernel_compiled(fresh, monkeypatch):
    monkeypatch.setattr(kernel, "_available", lambda: True)
    fresh["kernel"] = object()  # as if compiled
    assert kernel.route(1) == "numpy"
    assert kernel.route(kernel.MIN_BATCH - 1) == "numpy"
    assert kernel.route(kernel.MIN_BATCH) == "numba"


def test_auto_compiles_only_once_the_numpy_grasps_of_this_process_reach_the_break_even(fresh, monkeypatch):
    monkeypatch.setattr(kernel, "_available", lambda: True)
    batch = kernel.MIN_BATCH * 10
    assert kernel.route(batch) == "numpy"
    assert kernel.route(kernel.BREAK_EVEN) == "numba"  # one batch large enough pays for the compile alone
    fresh["numpy_grasps"] = kernel.BREAK_EVEN - batch - 1
    assert kernel.route(batch) == "numpy"
    kernel._note_numpy(batch)
    assert kernel.route(batch) == "numba"
    assert fresh["kernel"] is None  # asking compiled nothing


def test_small_batches_do_not_count_towards_the_break_even(fresh):
    kernel._note_numpy(kernel.MIN_BATCH - 1)
    kernel._note_numpy(1)
    assert fresh["numpy_grasps"] == 0
    kernel._note_numpy(kernel.MIN_BATCH)
    assert fresh["numpy_grasps"] == kernel.MIN_BATCH


def test_is_stable_counts_its_numpy_grasps_and_compiles_nothing_below_the_break_even(fresh):
    g = paper.example_grasp(2, np.linspace(1.0, 100.0, 50)[:, None], phi=np.linspace(0.3, 1.5, 40)[None, :])
    gs.is_stable(g)
    gs.is_stable(paper.example_grasp(2, 30.0))
    assert fresh["numpy_grasps"] == 2000 and fresh["kernel"] is None


def test_the_environment_forces_a_route_and_a_wrong_value_is_a_one_line_error(fresh, monkeypatch):
    monkeypatch.setenv(kernel.ENVIRONMENT, "numpy")
    assert kernel.route(10**9) == "numpy"
    monkeypatch.setenv(kernel.ENVIRONMENT, "NUMBA")
    if HAS_NUMBA:
        assert kernel.route(1) == "numba"
    monkeypatch.setenv(kernel.ENVIRONMENT, "fortran")
    with pytest.raises(UsageError, match="GRASPSTAB_KERNEL") as err:
        gs.is_stable(paper.example_grasp(1, 30.0))
    assert "\n" not in str(err.value)


def test_without_numba_auto_takes_numpy_and_forcing_numba_says_what_to_install(fresh, monkeypatch):
    monkeypatch.setitem(sys.modules, "numba", None)  # an install without numba: its import fails
    assert not kernel._available()
    assert kernel.route(10**9) == "numpy"
    g = paper.example_grasp(2, np.linspace(1.0, 100.0, 2000))
    np.testing.assert_array_equal(gs.is_stable(g), numpy_verdicts(g)[..., 0].astype(bool)
                                  & numpy_verdicts(g)[..., 1].astype(bool)
                                  & (numpy_verdicts(g)[..., 2] == stability.POSITIVE))
    monkeypatch.setenv(kernel.ENVIRONMENT, "numba")
    with pytest.raises(UsageError, match=r'numba is not installed: pip install "graspstab\[fast\]"'):
        kernel.route(10)


def test_graspstab_and_a_small_is_stable_do_not_import_numba(tmp_path):
    code = ("import sys, json, graspstab\nfrom graspstab import paper\n"
            "graspstab.is_stable(paper.example_grasp(2, 30.0))\n"
            "print(json.dumps('numba' in sys.modules))\n")
    env = {k: v for k, v in os.environ.items() if k != kernel.ENVIRONMENT}
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=tmp_path,
                       env={**env, "PYTHONPATH": str(ROOT)}, timeout=120)
    assert r.returncode == 0, r.stderr[-2000:]
    assert json.loads(r.stdout.splitlines()[-1]) is False


# -- the decision alone, on matrices made to fail at each pivot ------------------------------------
def _failing_at(n: int, k: int, rng, margin: float) -> np.ndarray:
    """A symmetric n x n matrix whose leading k x k block is positive definite and whose (k + 1)-th
    leading minor has the sign of ``margin`` (its Schur complement is ``margin`` times the diagonal
    entry's size): the L D L^T's first pivot not > 0 is the k-th (counted from 0) when margin < 0."""
    B = rng.normal(size=(n, n))
    A = B @ B.T + n * np.eye(n)
    if k:
        schur = A[k, :k] @ np.linalg.solve(A[:k, :k], A[:k, k])
    else:
        schur = 0.0
    A[k, k] = schur + margin * (1.0 + abs(schur))
    scale = np.exp(rng.uniform(-8.0, 8.0, n))  # mixed units: the scaling D^-1/2 H D^-1/2 matters
    return A * np.sqrt(scale)[:, None] * np.sqrt(scale)[None, :]


def _decision_cases(n: int, seed: int = 11):
    """H (n, n, m), H_bound (n, m) and the first bad pivot meant for each matrix (None: none, or too
    near 0 to tell from the minors): for every pivot k, matrices failing first at k, far from and
    within 2 tau of the boundary, positive definite ones, and last one with an inf (undecided)."""
    rng = np.random.default_rng(seed)
    Hs, meant = [], []
    for k in range(n):
        for margin in (-0.5, -1e-3, -1e-15, 1e-15, 1e-3, 0.5):
            Hs.append(_failing_at(n, k, rng, margin))
            meant.append(k if margin <= -1e-3 else None)  # near 0 the minors' signs are rounding's
    H = np.stack(Hs, axis=-1)
    bound = np.abs(np.stack([H[r, r] for r in range(n)])) * rng.uniform(1.0, 50.0, (n, H.shape[-1]))
    H[1, 0, -1] = np.inf
    return H, bound, meant


def _decide_block(fn, H, Hb):
    """The kernel's decision (fn: kernel._decide_k, plain or compiled) on H (n, n, m), called as the kernel calls it."""
    n, m = H.shape[0], H.shape[-1]
    dec = np.zeros(m, np.int64)
    with np.errstate(invalid="ignore"):  # inf - inf, the finite test, in plain Python
        fn(np.ascontiguousarray(H), np.ascontiguousarray(Hb), n, stability.ROUNDING * stability._EPS, dec, m)
    return dec


def _numpy_decision(H, Hb):
    """stability.decide's sign-only verdict, with _BAND where it turns to the eigenvalues."""
    n = H.shape[0]
    d, tau = stability._scales(H, Hb)
    with np.errstate(all="ignore"):
        L = [[H[i, j] * (d[i] * d[j]) for j in range(i + 1)] for i in range(n)]
        finite = np.all([np.isfinite(x) for row in L for x in row], axis=0)
        pos = stability._positive_by_ldl(L, 2.0 * tau)
        neg = ~stability._positive_by_ldl(L, -2.0 * tau)
    out = np.where(pos, stability.POSITIVE, np.where(neg, stability.NOT_POSITIVE, kernel._BAND))
    return np.where(finite, out, stability.UNDECIDED)


def _check_decisions(fn, n):
    H, Hb, meant = _decision_cases(n)
    for j, k in enumerate(meant[:-1]):  # the leading minors (by eigenvalues): the first bad pivot is k
        if k is not None:
            assert np.all(np.linalg.eigvalsh(H[:k, :k, j]) > 0) and np.linalg.eigvalsh(H[:k + 1, :k + 1, j])[0] < 0
    expected = _numpy_decision(H, Hb)
    assert {stability.POSITIVE, stability.NOT_POSITIVE, kernel._BAND, stability.UNDECIDED} <= set(expected.tolist())
    np.testing.assert_array_equal(_decide_block(fn, H, Hb), expected)


@pytest.mark.parametrize("n", [4, 5])
def test_python_decision_equals_numpy_with_the_first_bad_pivot_at_every_position(n):
    _check_decisions(kernel._decide_k, n)


@needs_numba
@pytest.mark.parametrize("n", [4, 5])
def test_compiled_decision_equals_numpy_with_the_first_bad_pivot_at_every_position(n):
    import numba

    kernel._compiled()  # registers the kernel's scalar helpers with numba (_verdict5, _pd5, ...)
    _check_decisions(numba.njit(error_model="numpy")(kernel._decide_k), n)


@needs_numba
def test_compiled_kernel_equals_numpy_with_the_contact_varying_fastest_and_blocks_cut_anywhere(compiled):
    """kappa_co along the last (fastest) axis: the contact's own terms are made again at every grasp;
    45 x 7 grasps: blocks end at every place in a row.  Fingers varying along the first axis."""
    g = paper.example_grasp(2, np.linspace(1.0, 100.0, 45)[None, :], phi=np.linspace(0.3, 1.5, 7)[:, None])
    _assert_assembly_bit_for_bit(g, compiled)
    np.testing.assert_array_equal(kernel._verdicts_by_kernel(g, compiled), numpy_verdicts(g))
    g4 = paper.example_grasp(5, np.linspace(1.0, 100.0, 45)[None, :], phi=np.linspace(0.3, 1.5, 7)[:, None])
    _assert_assembly_bit_for_bit(g4, compiled)
    np.testing.assert_array_equal(kernel._verdicts_by_kernel(g4, compiled), numpy_verdicts(g4))


def _negative_diagonal_cases(n: int, seed: int = 5):
    """H (n, n, m) and H_bound: positive definite matrices but for one diagonal entry made negative, each
    position in turn (scaled by its own size, that entry of S is -1 however small it was)."""
    rng = np.random.default_rng(seed)
    Hs = []
    for r in range(n):
        for value in (-1.0, -1e-9):
            B = rng.normal(size=(n, n))
            A = B @ B.T + n * np.eye(n)
            A[r, r] = value * A[r, r]
            scale = np.exp(rng.uniform(-8.0, 8.0, n))
            Hs.append(A * np.sqrt(scale)[:, None] * np.sqrt(scale)[None, :])
    H = np.stack(Hs, axis=-1)
    bound = np.abs(np.stack([H[r, r] for r in range(n)])) * rng.uniform(1.0, 50.0, (n, H.shape[-1]))
    return H, bound


@pytest.mark.parametrize("n", [4, 5])
def test_decision_where_a_diagonal_entry_of_S_plus_2_tau_I_is_not_positive_is_numpys_not_positive(n):
    """The kernel skips the second L D L^T where a diagonal entry of S + 2 tau I is <= 0: the
    verdicts are still numpy's (both factorizations), NOT_POSITIVE, plain and compiled."""
    H, Hb = _negative_diagonal_cases(n)
    d, tau = stability._scales(H, Hb)
    diag = np.stack([H[r, r] * (d[r] * d[r]) for r in range(n)])
    assert np.all(np.any(diag + 2.0 * tau <= 0, axis=0))  # the skip is taken for every matrix
    expected = _numpy_decision(H, Hb)
    assert set(expected.tolist()) == {stability.NOT_POSITIVE}
    np.testing.assert_array_equal(_decide_block(kernel._decide_k, H, Hb), expected)
    if HAS_NUMBA:
        import numba

        kernel._compiled()  # registers the kernel's scalar helpers with numba
        np.testing.assert_array_equal(_decide_block(numba.njit(error_model="numpy")(kernel._decide_k), H, Hb),
                                      expected)


def test_an_interrupt_while_the_threads_run_cancels_what_has_not_started():
    """A signal handler's exception in the calling thread (as Ctrl-C or SIGALRM) leaves kernel._in_threads at once:
    the items not yet started are cancelled, not waited for (40 items of 0.05 s in 2 threads: 1 s in all)."""
    import signal
    import time as clock

    class Stop(Exception):
        pass

    def handler(signum, frame):
        raise Stop

    started = []

    def item(k):
        started.append(k)
        clock.sleep(0.05)

    old = signal.signal(signal.SIGALRM, handler)
    signal.setitimer(signal.ITIMER_REAL, 0.12)
    t0 = clock.perf_counter()
    try:
        with pytest.raises(Stop):
            kernel._in_threads(2, item, [(k,) for k in range(40)])
        left = clock.perf_counter() - t0
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, old)
    clock.sleep(0.2)  # the items running at the interrupt finish
    assert left < 0.5 and len(started) < 20


def test_the_threads_run_in_the_calling_thread_when_none_can_start(monkeypatch):
    """Where the pool refuses work (the interpreter shutting down), every item still runs, in turn."""
    import concurrent.futures

    def refuse(self, fn, *args, **kwargs):
        raise RuntimeError("cannot schedule new futures after interpreter shutdown")

    monkeypatch.setattr(concurrent.futures.ThreadPoolExecutor, "submit", refuse)
    seen = []
    kernel._in_threads(2, lambda k: seen.append(k), [(k,) for k in range(5)])
    assert seen == [0, 1, 2, 3, 4]
