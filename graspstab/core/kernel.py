"""The verdict of :func:`graspstab.core.stability.is_stable`, compiled: an optional numba kernel, fused.

The numpy route assembles H, G and the bound on abs(H) chunk by chunk, some
150 elementwise operations over the batch, then factors the scaled H.  Here
one compiled loop does, block by block of 32 grasps, what
:func:`graspstab.core.assembly.assemble` does after its finger sums (step 2
and 3 of eq 24: E_coi on both sides, G of eq 37, its scale, H_bound), and what
:func:`graspstab.core.stability.decide` does with them (D^-1/2 H D^-1/2, the
L D L^T of S - 2 tau I and of S + 2 tau I), with no array of the batch's size
but the verdicts.  The finger sums (step 1, ``_object_sums``) stay in numpy,
and so does their [M_ij]_zz at the contact point: they vary over the fingers'
own parameters only, a small part of a sweep; a contact's own terms (o, its
divisions by kappa_co) are made once for the grasps in a row that share it.
The scratch of a block holds its grasps side by side (the last index), so
that the scaling and the factorizations run as vectorised loops over the
block: every pivot of every grasp, as numpy factors, but stopped once every
grasp of the block has had a bad pivot (their verdicts made).  Stopping each
grasp at its own first bad pivot gives the same verdicts, and was slower:
the loop no longer vectorises, and the pivot that fails is mostly the 4th or
the 5th.  Numba's reference counts make a helper that takes arrays cost more
than its work when called once a grasp: the helpers are called once a block.

**The same numbers.**  The kernel repeats the numpy route's arithmetic
operation by operation, in the same order (IEEE arithmetic, no fused
multiply-add, no reassociation), so that its H, G and tau are the numpy
route's to the bit (tests/test_kernel.py compares them).  Within 2 tau of the
boundary it decides nothing: those grasps are handed back to the numpy route
(:func:`graspstab.core.stability.decide` on their own H, with the eigenvalues
deciding), so the verdicts are the numpy route's everywhere.

**When it runs** (:func:`route`).  Compiling the kernel costs seconds (9.6 s
cold on a 2-core machine at load 2.0, numba's import included; 17.8 s at
load 2.8), once per process (numba is imported then, not with graspstab: it
is slow to import, and an optional extra, ``graspstab[fast]``), and the
kernel saves about half a microsecond per grasp (0.58 against 1.16 us on the
paper's case 2 at load 2.0, is_stable on either route).  Like a JIT, the numpy route runs until the grasps verdicted
in this process (in batches of at least :data:`MIN_BATCH`) reach
:data:`BREAK_EVEN`, the count whose numpy time saved equals the compile time
(benchmarks/bench_paths.py, row 1, measures both); then the kernel is
compiled and serves every batch of at least :data:`MIN_BATCH` grasps.  A
single grasp, and the command line's small inputs, never compile it.  ``GRASPSTAB_KERNEL=numpy``
or ``=numba`` in the environment forces a route (``auto``, the default, is
the rule above).
"""

from __future__ import annotations

import importlib.util
import math
import os
import sys
import time

import numpy as np

from ..errors import UsageError
from .assembly import CHUNK, _finger_shape, _object_sums, assemble
from .stability import _EPS, EQUILIBRIUM_TOL, NOT_POSITIVE, POSITIVE, ROUNDING, UNDECIDED, decide

#: The environment variable that forces a route: ``numpy``, ``numba`` or ``auto`` (the default).
ENVIRONMENT = "GRASPSTAB_KERNEL"
#: Grasps whose numpy time saved by the kernel equals its compile time (numba's import included), measured
#: on the paper's case 2 grid by benchmarks/bench_paths.py row 1 (2 cores at load 2.0: compile 9.59 s cold,
#: 1.155 against 0.579 us per grasp: 1.66e7; at load 2.8, 17.8 s and 1.80 against 0.70 us: 1.62e7): past it,
#: the kernel has paid for itself.
BREAK_EVEN = 16_600_000
#: The smallest batch the kernel serves in ``auto`` (below it the call's overheads are the time).
MIN_BATCH = 1024
#: What the kernel returns for a grasp within 2 tau of the boundary: decided by the numpy route.
_BAND = 2
#: Fields of one object in the kernel's inputs: its contact (kappa_co, n_x, n_y), then its finger sums.
_CONTACT = 3
_SUMS = 15 + 12 + 3  # FingerTerms, BoundTerms, arm, F and [M_ij]_zz at o = 0
_MOMENT = 11  # MomentTerms of one finger

_state = {"kernel": None, "compile_seconds": None, "numpy_grasps": 0}


# -- the kernel: plain Python, compiled by numba when it pays (see route) ----------------------------
# Three functions, the helpers called once per block of grasps (register_jitable compiles them with the kernel;
# called once per grasp, a helper that takes arrays costs numba's reference counts, more than its work).
def _object_k(i, buf, off, objs, rolling, H, Hb, G, acc, nb):
    """Object i's share of H, H_bound, G and of G's scale (acc: F, L), for the grasps 0 .. nb - 1 of a block,
    as _combine and _add_object add it (H, Hb, G, acc: the grasp b at the last index; its contacts at
    buf[off[0, b]:], its finger sums at buf[off[1, b]:], see _pack).  The contact's own terms are
    made again only where its contact is not the previous grasp's."""
    gamma = 1.0 if i == 0 else -1.0
    row = 3 if rolling else 3 + i
    last = -1
    kappa = u = w = e1 = t = uu = vv = e1b = tb = arm0 = 0.0
    skip = False
    at_sums, at_moments, fingers = objs[i, 1], objs[i, 2], objs[i, 3]  # read once, not per grasp
    for b in range(nb):
        oc, p = off[0, b] + _CONTACT * i, off[1, b] + at_sums
        if oc != last:  # the terms of the contact alone, made again only when it is not the last grasp's
            last = oc
            kappa = buf[oc]
            u = -buf[oc + 1] / kappa
            w = -buf[oc + 2] / kappa
            skip = buf[oc + 2] == 0.0
            e1 = -gamma / kappa
            t = gamma * kappa if rolling else kappa
            uu = abs(u)
            vv = abs(w)
            e1b = abs(1.0 / kappa)
            tb = abs(kappa)
            arm0 = 2.0 / abs(kappa)
        M_zz = 0.0
        M_zz0 = buf[p + 29]  # [M_ij]_zz summed at o = 0: made in numpy (see _object_inputs)
        q = off[1, b] + at_moments
        for _ in range(fingers):  # [M_ij]_zz finger by finger
            c0, cu, cv, b0, bu, bv = buf[q], buf[q + 1], buf[q + 2], buf[q + 3], buf[q + 4], buf[q + 5]
            kx, fy, Kf, lt, e3 = buf[q + 6], buf[q + 7], buf[q + 8], buf[q + 9], buf[q + 10]
            ca = c0 + u * cu
            cb = b0 + u * bu
            if not skip:  # _affine: the v term only where o_y is not 0
                ca = ca + w * cv
                cb = cb + w * bv
            M_zz = M_zz + (ca * (kx * ca + fy) + cb * (Kf * cb + lt) + e3)
            q += _MOMENT
        M_xz = buf[p + 3] + u * buf[p + 4]
        M_yz = buf[p + 6] + u * buf[p + 7]
        Wf_z = buf[p + 11] + u * buf[p + 12]
        if not skip:
            M_xz = M_xz + w * buf[p + 5]
            M_yz = M_yz + w * buf[p + 8]
            Wf_z = Wf_z + w * buf[p + 13]
        E_Mz = M_zz0 - e1 * (buf[p + 6] - buf[p + 14])
        H[0, 0, b] += buf[p]
        H[1, 0, b] += buf[p + 1]
        H[1, 1, b] += buf[p + 2]
        H[2, 0, b] += buf[p + 3]
        H[2, 1, b] += buf[p + 6]
        H[2, 2, b] += M_zz0
        H[row, 0, b] += M_xz * t
        H[row, 1, b] += M_yz * t
        H[row, 2, b] += E_Mz * t
        H[row, row, b] += M_zz * t * t
        G[0, b] += buf[p + 9]
        G[1, b] += buf[p + 10]
        G[2, b] += buf[p + 11]
        G[row, b] += t * Wf_z
        p += 15  # BoundTerms: M_xx, M_yy, M_yz (3), M_zz (6), f_x_co
        D0 = buf[p + 5]
        m22 = D0 + uu * buf[p + 6]
        if not skip:
            m22 = m22 + vv * buf[p + 7]
        m22 = m22 + uu * uu * buf[p + 8] + (0.0 if skip else uu * vv * buf[p + 9] + vv * vv * buf[p + 10])
        cross = D0 + e1b * (buf[p + 2] + buf[p + 11])
        ratio = cross * cross / m22 if m22 > 0 else 0.0
        Hb[0, b] += buf[p]
        Hb[1, b] += buf[p + 1]
        Hb[2, b] += D0 if D0 >= ratio else (ratio if ratio > D0 else math.nan)  # np.maximum: NaN wins
        Hb[row, b] += tb * tb * m22
        acc[0, b] = acc[0, b] + buf[p + 13]  # F
        arm = buf[p + 12] + arm0
        acc[1, b] = acc[1, b] if acc[1, b] >= arm else (arm if arm > acc[1, b] else math.nan)  # L


def _decide_k(H, Hb, n, rho, S, M, w, dec, nb):
    """stability.decide on the H (lower triangle) of the grasps 0 .. nb - 1 of a block, into dec:
    POSITIVE, NOT_POSITIVE, UNDECIDED (S not finite) or _BAND.

    The scales of stability._scales, S = D^-1/2 H D^-1/2 and the L D L^T of _positive_by_ldl, of
    S - 2 tau I and then (where it is not positive definite) of S + 2 tau I, as numpy computes them:
    every pivot, a bad one replaced by 1, the grasps of the block side by side (the last index of
    H (n, n, nb), Hb (n, nb) and of the scratch S, M and w; rows of w: d_0 .. d_n-1, tau, pivot,
    l_ik, ok, finite, max abs(H_kk), the sum of tau), row by row so that the loops over the
    block vectorise.  (An early exit at the first bad pivot, grasp by grasp, gives the same
    verdicts but was slower: the failing pivot is mostly the 4th or 5th, and the loop no longer
    vectorises.)
    """
    tau, piv, lik, ok, fin, big, acc = n, n + 1, n + 2, n + 3, n + 4, n + 5, n + 6
    for b in range(nb):  # row by row, the grasps side by side (vectorised)
        w[big, b] = abs(H[0, 0, b])
    for r in range(1, n):
        for b in range(nb):
            x = abs(H[r, r, b])
            y = w[big, b]
            w[big, b] = y if y >= x else (x if x > y else math.nan)  # np.max: NaN wins
    for r in range(n):
        for b in range(nb):
            x = abs(H[r, r, b])
            y = w[big, b]
            d2 = 1.0 / (x if x > 0 else (y if y > 0 else 1.0))
            w[acc, b] = Hb[r, b] * d2 if r == 0 else w[acc, b] + Hb[r, b] * d2
            w[r, b] = math.sqrt(d2)
    for b in range(nb):
        w[tau, b] = rho * w[acc, b]
        w[fin, b] = 1.0
        dec[b] = UNDECIDED
    for r in range(n):
        for c in range(r + 1):
            for b in range(nb):
                x = H[r, c, b] * (w[r, b] * w[c, b])
                S[r, c, b] = x
                w[fin, b] = w[fin, b] if x - x == 0.0 else 0.0  # inf or NaN: not finite
    for attempt in range(2):
        sign = 1.0 if attempt == 0 else -1.0
        for r in range(n):
            for c in range(r + 1):
                for b in range(nb):
                    M[r, c, b] = S[r, c, b] - sign * 2.0 * w[tau, b] if r == c else S[r, c, b]
        for b in range(nb):
            w[ok, b] = 1.0
        for k in range(n):
            alive = False
            for b in range(nb):
                x = M[k, k, b]
                w[ok, b] = w[ok, b] if x > 0 else 0.0
                w[piv, b] = x if x > 0 else 1.0  # past a bad pivot the verdict is made: the arithmetic finite
            for b in range(nb):
                if w[ok, b] != 0.0:
                    alive = True
                    break
            if not alive:  # every grasp of the block has had a bad pivot: their verdicts are made
                break
            for r in range(k + 1, n):
                for b in range(nb):
                    w[lik, b] = M[r, k, b] / w[piv, b]
                for c in range(k + 1, r + 1):
                    for b in range(nb):
                        M[r, c, b] = M[r, c, b] - w[lik, b] * M[c, k, b]
        more = False
        for b in range(nb):
            if w[fin, b] == 0.0 or dec[b] != UNDECIDED:
                continue
            if attempt == 0:
                if w[ok, b] == 1.0:
                    dec[b] = POSITIVE
                else:
                    more = True
            elif w[ok, b] == 0.0:
                dec[b] = NOT_POSITIVE
            else:
                dec[b] = _BAND
        if not more:
            break


def _kernel(buf, gbase, gstr, shape, objs, marg, n, tol, rho, debug, out, H_out, B_out, G_out, idx, off, H, S, M,
            vecs, d, dec):
    """The verdicts of a batch from its packed inputs (see _pack), written to out (count, 3) int8.

    Per grasp: (in equilibrium, condition 20 at every sliding finger, decision), the decision
    POSITIVE, NOT_POSITIVE, UNDECIDED (S not finite) or _BAND.  With ``debug`` H (lower
    triangle), H_bound, G and G's scale are written to H_out, B_out, G_out.  idx, H, S, M,
    off, vecs, d and dec are scratch (no allocation in here: it would cost compile time); the
    grasps go in blocks of off.shape[1], so that the helpers are called once a block.
    """
    ngroups, ndim = gstr.shape
    block = off.shape[1]
    for a in range(ndim):
        idx[a] = 0
    Hb, G, Gs, acc = vecs[0], vecs[1], vecs[2], vecs[3]
    rolling = n == 4
    count = out.shape[0]
    for g0 in range(0, count, block):
        nb = min(block, count - g0)
        for b in range(nb):
            for q in range(ngroups):  # where the grasp's numbers are (see _pack)
                o = gbase[q]
                for a in range(ndim):
                    o += idx[a] * gstr[q, a]
                off[q, b] = o
            a = ndim - 1  # the next multi-index
            while a >= 0:
                idx[a] += 1
                if idx[a] < shape[a]:
                    break
                idx[a] = 0
                a -= 1
        for r in range(n):  # the sums, zero (row by row: contiguous)
            for b in range(nb):
                Hb[r, b] = 0.0
                G[r, b] = 0.0
            for c in range(r + 1):
                for b in range(nb):
                    H[r, c, b] = 0.0
        for b in range(nb):
            acc[0, b] = 0.0
            acc[1, b] = 0.0
        for i in range(2):
            if objs[i, 0] != 0:
                _object_k(i, buf, off, objs, rolling, H, Hb, G, acc, nb)
        _decide_k(H, Hb, n, rho, S, M, d, dec, nb)
        for b in range(nb):
            F, FL = acc[0, b], acc[0, b] * acc[1, b]
            Gs[0, b] = F
            Gs[1, b] = F
            Gs[2, b] = FL
            k1, k2 = abs(buf[off[0, b]]), abs(buf[off[0, b] + _CONTACT])
            if rolling:
                Gs[3, b] = FL * (k1 + k2)
            else:
                Gs[3, b] = FL * k1
                Gs[4, b] = FL * k2
            in_eq = 1
            for r in range(n):
                if not abs(G[r, b]) <= tol * Gs[r, b]:
                    in_eq = 0
            sliding = 1
            for r in range(marg[0], marg[0] + marg[1]):
                if not buf[off[1, b] + r] > 0:
                    sliding = 0
            g = g0 + b
            out[g, 0] = in_eq
            out[g, 1] = sliding
            out[g, 2] = dec[b]
            if debug:
                for r in range(n):
                    B_out[g, r] = Hb[r, b]
                    G_out[g, 0, r] = G[r, b]
                    G_out[g, 1, r] = Gs[r, b]
                    for c in range(r + 1):
                        H_out[g, r, c] = H[r, c, b]


_SIGNATURE = ("void(f8[::1], i8[::1], i8[:, ::1], i8[::1], i8[:, ::1], i8[::1], i8, f8, f8, b1, "
              "i1[:, ::1], f8[:, :, ::1], f8[:, ::1], f8[:, :, ::1], i8[::1], i8[:, ::1], f8[:, :, ::1], "
              "f8[:, :, ::1], f8[:, :, ::1], f8[:, :, ::1], f8[:, ::1], i8[::1])")
#: The most numbers (float64) of finger sums packed for one call of the kernel (16 MiB): past it, chunks.
_BUDGET = 2**21
#: Grasps per block of the kernel (its scratch stays in the processor's first-level caches).
_BLOCK = 32


def _available() -> bool:
    """Whether numba can be imported, without importing it (it takes a while)."""
    if "numba" in sys.modules:
        return sys.modules["numba"] is not None
    try:
        return importlib.util.find_spec("numba") is not None
    except (ImportError, ValueError):
        return False


def _compiled():
    """The kernel compiled by numba (once per process: its import and its compilation, timed)."""
    if _state["kernel"] is None:
        t = time.perf_counter()
        # here, not at the top: numba is an optional extra, and slow to import
        import numba
        from numba.extending import register_jitable

        # the kernel's calls of its helpers compile them (they stay Python functions for Python);
        # error_model="numpy": x / 0 is inf or NaN, as in numpy, not ZeroDivisionError;
        # cache=True: a later process loads the kernel from disk (numba's cache), where one can be written
        # (numba refuses cache=True with a RuntimeError where it finds no folder to write to)
        options = {"error_model": "numpy", "nogil": True}
        for helper in (_object_k, _decide_k):
            register_jitable(**options)(helper)
        try:
            _state["kernel"] = numba.njit(_SIGNATURE, cache=True, **options)(_kernel)
        except RuntimeError:
            _state["kernel"] = numba.njit(_SIGNATURE, **options)(_kernel)
        _state["compile_seconds"] = time.perf_counter() - t
    return _state["kernel"]


def route(count: int) -> str:
    """The route of the verdicts of ``count`` grasps: numba or numpy.

    ``GRASPSTAB_KERNEL`` (environment) forces one: ``numpy``; ``numba``
    (a UsageError when numba is not installed); ``auto`` or unset, the
    rule of the module docstring: numba when it can be imported and
    ``count >= MIN_BATCH`` and either the kernel is compiled already or
    the grasps verdicted by numpy in this process (batches of at least
    MIN_BATCH), these included, reach :data:`BREAK_EVEN`.  Asking does
    not compile the kernel, nor count the grasps.

    Parameters
    ----------
    count : int
        The number of grasps in the batch.

    Returns
    -------
    str
        ``"numba"`` or ``"numpy"``.
    """
    mode = os.environ.get(ENVIRONMENT, "auto").strip().lower() or "auto"
    if mode == "numpy":
        return "numpy"
    if mode == "numba":
        if not _available():
            raise UsageError(ENVIRONMENT, 'is "numba", but numba is not installed: pip install "graspstab[fast]"')
        return "numba"
    if mode != "auto":
        raise UsageError(ENVIRONMENT, f'must be "numpy", "numba" or "auto" (got {os.environ[ENVIRONMENT]!r})')
    if count < MIN_BATCH or not _available():
        return "numpy"
    if _state["kernel"] is not None or _state["numpy_grasps"] + count >= BREAK_EVEN:
        return "numba"
    return "numpy"


def _note_numpy(count: int) -> None:
    """Count a batch verdicted by numpy towards BREAK_EVEN (batches the kernel would serve only)."""
    if count >= MIN_BATCH:
        _state["numpy_grasps"] += count


# -- the inputs, packed -----------------------------------------------------------------------------
def _moment_at_contact(moments):
    """sum_j [M_ij]_zz at o = 0 (the arms from the objects' contact point), as _combine sums it: it
    varies over the fingers' parameters only, so it is made here, once per finger sums, not per grasp."""
    total = 0.0
    for m in moments:
        a0, b0 = m.cross.at_contact, m.dot.at_contact
        total = total + (a0 * (m.k_x * a0 + m.f_y) + b0 * (m.K * b0 + m.l_t) + m.e3)
    return total


def _object_inputs(grasp, sums) -> tuple[list, list, np.ndarray, np.ndarray]:
    """The kernel's inputs in its order (arrays broadcasting to the batch), the object layout and the margins'.

    The contacts: kappa_co, n_x, n_y of object 1's, then of object 2's.  The finger sums: per object
    with fingers, its FingerTerms, BoundTerms, arm, F and [M_ij]_zz at o = 0 (30 numbers, from objs[i, 1]), then the
    MomentTerms of each finger (11 each, from objs[i, 2]); last, condition (20) of each sliding finger
    (marg: where, how many).
    """
    contacts, inputs, objs, margins, moments = [], [], np.zeros((2, 4), np.int64), [], []
    for i, (obj, sm) in enumerate(zip(grasp.objects, sums, strict=True)):
        c = obj.contact
        contacts += [c.curvature, c.normal[..., 0], c.normal[..., 1]]
        if sm is None:
            continue
        S, A = sm.S, sm.A
        objs[i, 1] = len(inputs)
        inputs += [S.M_xx, S.M_xy, S.M_yy, *S.M_xz, *S.M_yz, S.Wf_x, S.Wf_y, *S.Wf_z, S.f_x_co,
                   A.M_xx, A.M_yy, *A.M_yz, *A.M_zz, A.f_x_co, sm.arm, sm.F, _moment_at_contact(sm.moments)]
        objs[i, 0] = 1
        objs[i, 3] = len(sm.moments)
        moments.append((i, sm.moments))
        margins += sm.margins
    for i, ms in moments:
        objs[i, 2] = len(inputs)
        for m in ms:
            inputs += [*m.cross, *m.dot, m.k_x, m.f_y, m.K, m.l_t, m.e3]
    marg = np.array([len(inputs), len(margins)], np.int64)
    return contacts, inputs + margins, objs, marg


def _pack(groups: list, shape: tuple):
    """One float64 buffer for groups of arrays broadcasting to ``shape``: (buf, gbase, gstr).

    The arrays of a group are broadcast to the group's own shape (the broadcast of theirs, not
    the batch's) and stored grasp by grasp, side by side: at batch index idx, group q's k-th
    value is ``buf[gbase[q] + sum_a idx[a] gstr[q, a] + k]`` (gstr 0 along a broadcast axis).
    """
    ndim = len(shape)
    parts, gbase, offset = [], [], 0
    gstr = np.zeros((len(groups), ndim), np.int64)
    for q, members in enumerate(groups):
        members = [np.asarray(x, dtype=float) for x in members] or [np.zeros(())]
        own = np.broadcast_shapes(*(x.shape for x in members))
        own = (1,) * (ndim - len(own)) + own
        block = np.stack([np.broadcast_to(x, own) for x in members], axis=-1)  # (*own, m)
        parts.append(block.ravel())
        gbase.append(offset)
        offset += block.size
        step = len(members)
        for a in range(ndim - 1, -1, -1):
            gstr[q, a] = 0 if own[a] == 1 else step
            step *= own[a]
    return np.concatenate(parts), np.array(gbase, np.int64), gstr


def _run(kernel, grasp, debug: bool = False):
    """The kernel on a (part of a) batch: verdicts (count, 3) int8, and with ``debug`` H, H_bound, G."""
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        sums = [_object_sums(grasp, i, True) for i in (0, 1)]
        contacts, inputs, objs, marg = _object_inputs(grasp, sums)
        shape = grasp.batch_shape
        packed = _pack([contacts, inputs], shape)
    count, n = math.prod(shape), grasp.n_coordinates
    out = np.empty((count, 3), np.int8)
    size = count if debug else 1
    H, B, G = np.zeros((size, n, n)), np.zeros((size, n)), np.zeros((size, 2, n))
    block = max(1, min(_BLOCK, count))
    kernel(*packed, np.array(shape, np.int64), objs, marg, n, EQUILIBRIUM_TOL, ROUNDING * _EPS, debug, out, H, B, G,
           np.zeros(len(shape), np.int64), np.zeros((2, block), np.int64), np.zeros((n, n, block)),
           np.zeros((n, n, block)), np.zeros((n, n, block)), np.zeros((4, max(n, 2), block)), np.zeros((n + 7, block)),
           np.zeros(block, np.int64))
    return out, H, B, G


def _verdicts_by_kernel(grasp, kernel=None) -> np.ndarray:
    """(in equilibrium, condition 20, decision) of every grasp of the batch, (*b, 3) int8, by the kernel.

    As :func:`graspstab.core.stability._verdicts` returns them.  The finger sums are made once for
    the whole batch when they vary over a small part of it (as :func:`~graspstab.core.assembly.assembled`
    does; packed, at most _BUDGET numbers), else chunk by chunk; the grasps within 2 tau of the boundary are decided by
    :func:`graspstab.core.stability.decide` on their numpy H.
    """
    kernel = _compiled() if kernel is None else kernel
    shape = grasp.batch_shape
    out = np.empty(shape + (3,), np.int8)
    per = 64 + 12 * len(grasp.fingers)  # numbers per grasp of the finger sums' block (_pack), at most
    if math.prod(_finger_shape(grasp)) * per <= _BUDGET:
        out.reshape(-1, 3)[:] = _run(kernel, grasp)[0]
    else:
        for index, part in grasp.chunks(max(1, min(CHUNK, _BUDGET // per))):
            out[index] = _run(kernel, part)[0].reshape(part.batch_shape + (3,))
    band = np.flatnonzero(out[..., 2] == _BAND)
    if band.size:
        at = np.unravel_index(band, shape)
        a = assemble(grasp.item(at), gradient=False, bound=True, symmetric=False)
        out.reshape(-1, 3)[band, 2] = decide(a.H, a.H_bound)
    return out


from .args import check_module  # noqa: E402 - after the definitions it wraps

check_module(globals())
