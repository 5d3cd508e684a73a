"""The verdict of :func:`graspstab.core.stability.is_stable`, compiled: an optional numba kernel, fused.

The numpy route assembles H, G and the bound on abs(H) chunk by chunk, some
150 elementwise operations over the batch, then factors the scaled H.  Here
one compiled loop does, grasp by grasp, what
:func:`graspstab.core.assembly.assemble` does after its finger sums (step 2
and 3 of eq 24: E_coi on both sides, G of eq 37, its scale, H_bound), and what
:func:`graspstab.core.stability.decide` does with them (D^-1/2 H D^-1/2, the
L D L^T of S - 2 tau I and of S + 2 tau I), with no array of the batch's size
but the verdicts.  The finger sums (step 1, ``_object_sums``) stay in numpy,
and so does their [M_ij]_zz at the contact point: they vary over the fingers'
own parameters only, a small part of a sweep; a contact's own terms (o, its
divisions by kappa_co) are made once for the grasps in a row that share it.
A grasp's H (its lower triangle), H_bound and G are plain local variables,
not arrays, and so are its scaled S and the L D L^T of each shift
(``_verdict5``, ``_verdict4``: 5 coordinates when the objects slide,
4 when they roll), which stops at the first pivot that is not > 0 (the
verdict is made there).  The second factorization, of S + 2 tau I, runs
only where the first fails, and not where a diagonal entry of S + 2 tau I
is already <= 0 (a pivot of it would be: L D L^T subtracts l_ik^2 d_k >= 0
from a diagonal entry).  The offsets into the finger sums, the moments and
the margins are unsigned integers, so that numba checks no negative index
on those reads (the contact's few reads keep signed offsets).  (A first
version held 32 grasps side by side in scratch arrays and factored them as
vectorised loops over the block, every pivot, as numpy does: 1.9-2.3 times as
slow.  Inlining the decision into the loop at numba's level, rather than
calling it, saved a further ~9% of the loop but doubled the compile time
when it was tried; it was not kept.)

**The same numbers.**  The kernel repeats the numpy route's arithmetic
operation by operation, in the same order (IEEE arithmetic, no fused
multiply-add, no reassociation), so that its H, G and tau are the numpy
route's to the bit (tests/test_kernel.py compares them).  Within 2 tau of the
boundary it decides nothing: those grasps are handed back to the numpy route
(:func:`graspstab.core.stability.decide` on their own H, with the eigenvalues
deciding), so the verdicts are the numpy route's everywhere.

**Threads.**  The kernel is compiled single-threaded and releases the GIL; a
batch of at least 2 x :data:`_PER_THREAD` grasps is cut into contiguous
blocks (:data:`_BLOCKS` per thread, handed out in turn, each block with its
own scratch), run by Python threads, as many as numba's thread count
(``NUMBA_NUM_THREADS``, ``numba.set_num_threads``; the cores by default).  A
grasp's numbers depend on its own inputs alone, so H, G, tau and the
verdicts are the same for any count and cut (tests/test_kernel.py: 1, 2, 3
and 7 threads, and 1 and 2 from the environment).  An interrupt in the
calling thread cancels the blocks not yet started.  (numba's ``prange`` over the
same blocks, ``parallel=True``, was tried: no faster, up to 6 s more to
compile cold (10.3-17.7 s against 8.7-14.8 s, run in turn), and its
threading layers are not safe everywhere: the built-in workqueue terminates
the process when two Python threads call it at once, GNU OpenMP when a
forked child calls it; it was not kept.)

**When it runs** (:func:`route`).  Compiling the kernel costs seconds (6.9-14.4
s cold on a 2-core machine at load 0.9-2.1, median 7.9 s, numba's import
included), once per process (numba is imported then, not with graspstab: it
is slow to import, and an optional extra, ``graspstab[fast]``), and the
kernel saves most of a microsecond per grasp (median 0.88 us: 0.13-0.18
against 0.89-1.17 us on the paper's case 2 at load 0.9-1.5, two threads,
0.31 against 1.16-1.23 at load 1.5-2.1, where the other core is busy;
is_stable on either route; nine runs of benchmarks/bench_paths.py row 1
while the threads were written; three runs on the code released with them:
0.142-0.162 against 1.01-1.15 us at load 1.1-1.6, compile 7.9-12.3 s,
break-even 0.92-1.35e7).  Like a JIT, the numpy route runs until
the grasps verdicted in this process (in batches of at least
:data:`MIN_BATCH`) reach :data:`BREAK_EVEN`, the count whose numpy time
saved equals the compile time (benchmarks/bench_paths.py, row 1, measures
both); then the kernel is compiled and serves every batch of at least
:data:`MIN_BATCH` grasps.  A single grasp, and the command line's small
inputs, never compile it.  ``GRASPSTAB_KERNEL=numpy`` or ``=numba`` in the
environment forces a route (``auto``, the default, is
the rule above).  The decisions ``_verdict5`` and ``_verdict4`` also run
uncompiled, as plain Python, for a single grasp on the numpy route
(``graspstab.core.stability._verdict_one``, on the floats of
``graspstab.core.assembly._assemble_one``).
"""

from __future__ import annotations

import importlib.util
import math
import os
import sys
import time
from concurrent.futures import ThreadPoolExecutor

import numpy as np

from ..errors import UsageError
from .assembly import CHUNK, _finger_shape, _object_sums, assemble
from .stability import _EPS, EQUILIBRIUM_TOL, NOT_POSITIVE, POSITIVE, ROUNDING, UNDECIDED, decide

#: The environment variable that forces a route: ``numpy``, ``numba`` or ``auto`` (the default).
ENVIRONMENT = "GRASPSTAB_KERNEL"
#: Grasps whose numpy time saved by the kernel equals its compile time (numba's import included), measured
#: on the paper's case 2 grid by benchmarks/bench_paths.py row 1 (2 cores at load 0.9-2.1, the kernel in two
#: threads, 9 runs: compile 6.9-14.4 s cold, saved 0.74-1.00 us per grasp, break-even 7.4e6-1.7e7, median
#: 1.02e7; the kernel in one thread, 1.04e7; the block kernel before it, 1.66e7): past it, the kernel has paid
#: for itself.
BREAK_EVEN = 10_200_000
#: ROUNDING eps, the scale of tau, as a Python float (the scalar decisions also run as plain Python).
_RHO = float(ROUNDING * _EPS)
#: The smallest batch the kernel serves in ``auto`` (below it the call's overheads are the time).
MIN_BATCH = 1024
#: What the kernel returns for a grasp within 2 tau of the boundary: decided by the numpy route.
_BAND = 2
#: Fields of one object in the kernel's inputs: its contact (kappa_co, n_x, n_y), then its finger sums.
_CONTACT = 3
_SUMS = 15 + 12 + 3  # FingerTerms, BoundTerms, arm, F and [M_ij]_zz at o = 0
_MOMENT = 11  # MomentTerms of one finger

#: Offsets into the kernel's buffer are made unsigned: numba then checks no negative index (wraparound).
_u = np.uint64

_state = {"kernel": None, "compile_seconds": None, "numpy_grasps": 0}


# -- the kernel: plain Python, compiled by numba when it pays (see route) ----------------------------
def _pd5(shift, a00, a10, a11, a20, a21, a22, a30, a31, a32, a33, a40, a41, a42, a43, a44):
    """Whether the L D L^T of the 5 x 5 A - shift I (lower triangle, row by row) has every pivot > 0,
    stopping at the first that is not: _positive_by_ldl's operations, in its order, in scalars."""
    a00 = a00 - shift
    if not a00 > 0:
        return False
    a11 = a11 - shift
    a22 = a22 - shift
    a33 = a33 - shift
    a44 = a44 - shift
    lik = a10 / a00
    a11 = a11 - lik * a10
    lik = a20 / a00
    a21 = a21 - lik * a10
    a22 = a22 - lik * a20
    lik = a30 / a00
    a31 = a31 - lik * a10
    a32 = a32 - lik * a20
    a33 = a33 - lik * a30
    lik = a40 / a00
    a41 = a41 - lik * a10
    a42 = a42 - lik * a20
    a43 = a43 - lik * a30
    a44 = a44 - lik * a40
    if not a11 > 0:
        return False
    lik = a21 / a11
    a22 = a22 - lik * a21
    lik = a31 / a11
    a32 = a32 - lik * a21
    a33 = a33 - lik * a31
    lik = a41 / a11
    a42 = a42 - lik * a21
    a43 = a43 - lik * a31
    a44 = a44 - lik * a41
    if not a22 > 0:
        return False
    lik = a32 / a22
    a33 = a33 - lik * a32
    lik = a42 / a22
    a43 = a43 - lik * a32
    a44 = a44 - lik * a42
    if not a33 > 0:
        return False
    lik = a43 / a33
    a44 = a44 - lik * a43
    return a44 > 0


def _pd4(shift, a00, a10, a11, a20, a21, a22, a30, a31, a32, a33):
    """_pd5 for a 4 x 4 A."""
    a00 = a00 - shift
    if not a00 > 0:
        return False
    a11 = a11 - shift
    a22 = a22 - shift
    a33 = a33 - shift
    lik = a10 / a00
    a11 = a11 - lik * a10
    lik = a20 / a00
    a21 = a21 - lik * a10
    a22 = a22 - lik * a20
    lik = a30 / a00
    a31 = a31 - lik * a10
    a32 = a32 - lik * a20
    a33 = a33 - lik * a30
    if not a11 > 0:
        return False
    lik = a21 / a11
    a22 = a22 - lik * a21
    lik = a31 / a11
    a32 = a32 - lik * a21
    a33 = a33 - lik * a31
    if not a22 > 0:
        return False
    lik = a32 / a22
    a33 = a33 - lik * a32
    return a33 > 0


def _verdict5(rho, h00, h10, h11, h20, h21, h22, h30, h31, h32, h33, h40, h41, h42, h43, h44, g0, g1, g2, g3, g4):
    """stability.decide on one 5 x 5 H (lower triangle h_rc, row by row) and its H_bound g_r, in
    scalars: POSITIVE, NOT_POSITIVE, UNDECIDED (S not finite) or _BAND; the scales of
    stability._scales, S = D^-1/2 H D^-1/2, then _pd5 of S - 2 tau I and, where it fails and
    no diagonal entry of S + 2 tau I is <= 0 (its pivot would be: what L D L^T subtracts from
    a diagonal entry, l_ik^2 d_k, is >= 0), of S + 2 tau I, as numpy computes them."""
    x0 = abs(h00)
    x1 = abs(h11)
    x2 = abs(h22)
    x3 = abs(h33)
    x4 = abs(h44)
    y = x0
    y = y if y >= x1 else (x1 if x1 > y else math.nan)  # np.max: NaN wins
    y = y if y >= x2 else (x2 if x2 > y else math.nan)  # np.max: NaN wins
    y = y if y >= x3 else (x3 if x3 > y else math.nan)  # np.max: NaN wins
    y = y if y >= x4 else (x4 if x4 > y else math.nan)  # np.max: NaN wins
    e0 = 1.0 / (x0 if x0 > 0 else (y if y > 0 else 1.0))
    e1 = 1.0 / (x1 if x1 > 0 else (y if y > 0 else 1.0))
    e2 = 1.0 / (x2 if x2 > 0 else (y if y > 0 else 1.0))
    e3 = 1.0 / (x3 if x3 > 0 else (y if y > 0 else 1.0))
    e4 = 1.0 / (x4 if x4 > 0 else (y if y > 0 else 1.0))
    acc = g0 * e0
    acc = acc + g1 * e1
    acc = acc + g2 * e2
    acc = acc + g3 * e3
    acc = acc + g4 * e4
    d0 = math.sqrt(e0)
    d1 = math.sqrt(e1)
    d2 = math.sqrt(e2)
    d3 = math.sqrt(e3)
    d4 = math.sqrt(e4)
    s00 = h00 * (d0 * d0)
    s10 = h10 * (d1 * d0)
    s11 = h11 * (d1 * d1)
    s20 = h20 * (d2 * d0)
    s21 = h21 * (d2 * d1)
    s22 = h22 * (d2 * d2)
    s30 = h30 * (d3 * d0)
    s31 = h31 * (d3 * d1)
    s32 = h32 * (d3 * d2)
    s33 = h33 * (d3 * d3)
    s40 = h40 * (d4 * d0)
    s41 = h41 * (d4 * d1)
    s42 = h42 * (d4 * d2)
    s43 = h43 * (d4 * d3)
    s44 = h44 * (d4 * d4)
    zero = ((s00 - s00) + (s10 - s10) + (s11 - s11) + (s20 - s20) + (s21 - s21) + (s22 - s22) + (s30 - s30) +
            (s31 - s31) + (s32 - s32) + (s33 - s33) + (s40 - s40) + (s41 - s41) + (s42 - s42) + (s43 - s43) +
            (s44 - s44))  # 0 where every entry is finite, NaN where one is inf or NaN
    if not zero == 0.0:
        return UNDECIDED  # inf or NaN: not finite
    two = 2.0 * (rho * acc)  # sign * 2.0 * tau with sign 1; with sign -1, its negation (exact)
    if _pd5(two, s00, s10, s11, s20, s21, s22, s30, s31, s32, s33, s40, s41, s42, s43, s44):
        return POSITIVE
    if not (s00 + two > 0 and s11 + two > 0 and s22 + two > 0 and s33 + two > 0 and s44 + two > 0):
        return NOT_POSITIVE
    band = _pd5(-two, s00, s10, s11, s20, s21, s22, s30, s31, s32, s33, s40, s41, s42, s43, s44)
    return _BAND if band else NOT_POSITIVE


def _verdict4(rho, h00, h10, h11, h20, h21, h22, h30, h31, h32, h33, g0, g1, g2, g3):
    """stability.decide on one 4 x 4 H (lower triangle h_rc, row by row) and its H_bound g_r, in
    scalars: POSITIVE, NOT_POSITIVE, UNDECIDED (S not finite) or _BAND; the scales of
    stability._scales, S = D^-1/2 H D^-1/2, then _pd4 of S - 2 tau I and, where it fails and
    no diagonal entry of S + 2 tau I is <= 0 (its pivot would be: what L D L^T subtracts from
    a diagonal entry, l_ik^2 d_k, is >= 0), of S + 2 tau I, as numpy computes them."""
    x0 = abs(h00)
    x1 = abs(h11)
    x2 = abs(h22)
    x3 = abs(h33)
    y = x0
    y = y if y >= x1 else (x1 if x1 > y else math.nan)  # np.max: NaN wins
    y = y if y >= x2 else (x2 if x2 > y else math.nan)  # np.max: NaN wins
    y = y if y >= x3 else (x3 if x3 > y else math.nan)  # np.max: NaN wins
    e0 = 1.0 / (x0 if x0 > 0 else (y if y > 0 else 1.0))
    e1 = 1.0 / (x1 if x1 > 0 else (y if y > 0 else 1.0))
    e2 = 1.0 / (x2 if x2 > 0 else (y if y > 0 else 1.0))
    e3 = 1.0 / (x3 if x3 > 0 else (y if y > 0 else 1.0))
    acc = g0 * e0
    acc = acc + g1 * e1
    acc = acc + g2 * e2
    acc = acc + g3 * e3
    d0 = math.sqrt(e0)
    d1 = math.sqrt(e1)
    d2 = math.sqrt(e2)
    d3 = math.sqrt(e3)
    s00 = h00 * (d0 * d0)
    s10 = h10 * (d1 * d0)
    s11 = h11 * (d1 * d1)
    s20 = h20 * (d2 * d0)
    s21 = h21 * (d2 * d1)
    s22 = h22 * (d2 * d2)
    s30 = h30 * (d3 * d0)
    s31 = h31 * (d3 * d1)
    s32 = h32 * (d3 * d2)
    s33 = h33 * (d3 * d3)
    zero = ((s00 - s00) + (s10 - s10) + (s11 - s11) + (s20 - s20) + (s21 - s21) + (s22 - s22) + (s30 - s30) +
            (s31 - s31) + (s32 - s32) + (s33 - s33))  # 0 where every entry is finite, NaN where one is inf or NaN
    if not zero == 0.0:
        return UNDECIDED  # inf or NaN: not finite
    two = 2.0 * (rho * acc)  # sign * 2.0 * tau with sign 1; with sign -1, its negation (exact)
    if _pd4(two, s00, s10, s11, s20, s21, s22, s30, s31, s32, s33):
        return POSITIVE
    if not (s00 + two > 0 and s11 + two > 0 and s22 + two > 0 and s33 + two > 0):
        return NOT_POSITIVE
    band = _pd4(-two, s00, s10, s11, s20, s21, s22, s30, s31, s32, s33)
    return _BAND if band else NOT_POSITIVE



def _decide_k(H, Hb, n, rho, dec, nb):
    """stability.decide on a stack of H (lower triangle; H (n, n, nb), Hb (n, nb): the grasp at the last
    index), into dec: POSITIVE, NOT_POSITIVE, UNDECIDED (S not finite) or _BAND, grasp by grasp as the
    kernel decides each (_verdict5, _verdict4)."""
    for b in range(nb):
        if n == 5:
            dec[b] = _verdict5(rho, H[0, 0, b], H[1, 0, b], H[1, 1, b], H[2, 0, b], H[2, 1, b], H[2, 2, b],
                               H[3, 0, b], H[3, 1, b], H[3, 2, b], H[3, 3, b], H[4, 0, b], H[4, 1, b],
                               H[4, 2, b], H[4, 3, b], H[4, 4, b], Hb[0, b], Hb[1, b], Hb[2, b], Hb[3, b], Hb[4, b])
        else:
            dec[b] = _verdict4(rho, H[0, 0, b], H[1, 0, b], H[1, 1, b], H[2, 0, b], H[2, 1, b], H[2, 2, b],
                               H[3, 0, b], H[3, 1, b], H[3, 2, b], H[3, 3, b], Hb[0, b], Hb[1, b], Hb[2, b], Hb[3, b])


def _kernel(buf, gbase, gstr, shape, objs, marg, n, tol, rho, debug, out, H_out, B_out, G_out, idx, cst, last,
            start, stop):
    """The verdicts of grasps start to stop - 1 of a batch from its packed inputs (see _pack), written to
    out (count, 3) int8.

    Per grasp: (in equilibrium, condition 20 at every sliding finger, decision), the decision
    POSITIVE, NOT_POSITIVE, UNDECIDED (S not finite) or _BAND.  With ``debug`` H (lower
    triangle), H_bound, G and G's scale are written to H_out, B_out, G_out.  Grasp by grasp,
    H, H_bound and G in scalars (what _combine and _add_object add, object by object: rows 0-2
    shared, the row of object i, 3 + i, or 3 for both when rolling), then _verdict5 or
    _verdict4.  idx (ndim,), cst (2, 14) and last (2,) are scratch (no allocation in here: it
    would cost compile time), the caller's own (calls on other grasps may run at the same time,
    in other threads: they share only the inputs, read, and out, written at their own rows):
    a contact's own terms (cst[i]) are made again only where its contact (last[i]) is not the
    previous grasp's.  The grasps' numbers do not depend on start and stop.
    """
    ngroups, ndim = gstr.shape
    rest = start  # the multi-index of grasp start (C order)
    for a in range(ndim - 1, -1, -1):
        idx[a] = rest % shape[a] if shape[a] > 0 else 0
        rest = rest // shape[a] if shape[a] > 0 else 0
    last[0] = -1
    last[1] = -1
    rolling = n == 4
    for g in range(start, stop):
        oc, of = gbase[0], gbase[1]  # where the grasp's numbers are (see _pack)
        for a in range(ndim):
            oc += idx[a] * gstr[0, a]
            of += idx[a] * gstr[1, a]
        a = ndim - 1  # the next multi-index
        while a >= 0:
            idx[a] += 1
            if idx[a] < shape[a]:
                break
            idx[a] = 0
            a -= 1
        h00 = h10 = h11 = h20 = h21 = h22 = 0.0  # rows 0-2 of H, both objects'
        p0 = p1 = p2 = pp = 0.0  # row 3 of H (object 1's; both objects' when rolling)
        q0 = q1 = q2 = qq = 0.0  # row 4 of H (object 2's, sliding)
        g0 = g1 = g2 = gp = gq = 0.0  # G
        b0 = b1 = b2 = bp = bq = 0.0  # H_bound
        F = Lm = 0.0  # G's scale: F, L
        for i in range(2):
            if objs[i, 0] == 0:
                continue
            c = oc + _CONTACT * i
            if c != last[i]:  # the terms of the contact alone, made again only when it is not the last grasp's
                last[i] = c
                gamma = 1.0 if i == 0 else -1.0
                kappa = buf[c]
                cst[i, 0] = -buf[c + 1] / kappa  # u
                cst[i, 1] = -buf[c + 2] / kappa  # w
                cst[i, 2] = 1.0 if buf[c + 2] == 0.0 else 0.0  # skip
                cst[i, 3] = -gamma / kappa  # e1
                cst[i, 4] = gamma * kappa if rolling else kappa  # t
                cst[i, 5] = abs(cst[i, 0])  # uu
                cst[i, 6] = abs(cst[i, 1])  # vv
                cst[i, 7] = abs(1.0 / kappa)  # e1b
                cst[i, 8] = abs(kappa)  # tb
                cst[i, 9] = 2.0 / abs(kappa)  # arm0
                cst[i, 10] = cst[i, 5] * cst[i, 5]  # uu * uu, tb * tb, ...: as (uu * uu) * x multiplies
                cst[i, 11] = cst[i, 5] * cst[i, 6]
                cst[i, 12] = cst[i, 6] * cst[i, 6]
                cst[i, 13] = cst[i, 8] * cst[i, 8]
            u, w, skip, e1, t = cst[i, 0], cst[i, 1], cst[i, 2] != 0.0, cst[i, 3], cst[i, 4]
            uu, vv, e1b, arm0 = cst[i, 5], cst[i, 6], cst[i, 7], cst[i, 9]
            uuuu, uuvv, vvvv, tbtb = cst[i, 10], cst[i, 11], cst[i, 12], cst[i, 13]
            p = _u(of + objs[i, 1])  # unsigned: numba checks no wraparound
            M_zz = 0.0
            M_zz0 = buf[p + _u(29)]  # [M_ij]_zz summed at o = 0: made in numpy (see _object_inputs)
            q = _u(of + objs[i, 2])
            for _ in range(objs[i, 3]):  # [M_ij]_zz finger by finger
                c0, cu, cv = buf[q], buf[q + _u(1)], buf[q + _u(2)]
                f0, fu, fv = buf[q + _u(3)], buf[q + _u(4)], buf[q + _u(5)]
                kx, fy, Kf, lt, e3 = buf[q + _u(6)], buf[q + _u(7)], buf[q + _u(8)], buf[q + _u(9)], buf[q + _u(10)]
                ca = c0 + u * cu
                cb = f0 + u * fu
                if not skip:  # _affine: the v term only where o_y is not 0
                    ca = ca + w * cv
                    cb = cb + w * fv
                M_zz = M_zz + (ca * (kx * ca + fy) + cb * (Kf * cb + lt) + e3)
                q += _u(_MOMENT)
            M_xz = buf[p + _u(3)] + u * buf[p + _u(4)]
            M_yz = buf[p + _u(6)] + u * buf[p + _u(7)]
            Wf_z = buf[p + _u(11)] + u * buf[p + _u(12)]
            if not skip:
                M_xz = M_xz + w * buf[p + _u(5)]
                M_yz = M_yz + w * buf[p + _u(8)]
                Wf_z = Wf_z + w * buf[p + _u(13)]
            E_Mz = M_zz0 - e1 * (buf[p + _u(6)] - buf[p + _u(14)])
            h00 += buf[p]
            h10 += buf[p + _u(1)]
            h11 += buf[p + _u(2)]
            h20 += buf[p + _u(3)]
            h21 += buf[p + _u(6)]
            h22 += M_zz0
            g0 += buf[p + _u(9)]
            g1 += buf[p + _u(10)]
            g2 += buf[p + _u(11)]
            p += _u(15)  # BoundTerms: M_xx, M_yy, M_yz (3), M_zz (6), f_x_co
            D0 = buf[p + _u(5)]
            m22 = D0 + uu * buf[p + _u(6)]
            if not skip:
                m22 = m22 + vv * buf[p + _u(7)]
            m22 = m22 + uuuu * buf[p + _u(8)] + (0.0 if skip else uuvv * buf[p + _u(9)] + vvvv * buf[p + _u(10)])
            cross = D0 + e1b * (buf[p + _u(2)] + buf[p + _u(11)])
            ratio = cross * cross / m22 if m22 > 0 else 0.0
            b0 += buf[p]
            b1 += buf[p + _u(1)]
            b2 += D0 if D0 >= ratio else (ratio if ratio > D0 else math.nan)  # np.maximum: NaN wins
            F = F + buf[p + _u(13)]
            arm = buf[p + _u(12)] + arm0
            Lm = Lm if Lm >= arm else (arm if arm > Lm else math.nan)  # L
            if i == 0 or rolling:  # the object's row: 3 (both, rolling), else 3 + i
                p0 += M_xz * t
                p1 += M_yz * t
                p2 += E_Mz * t
                pp += M_zz * t * t
                gp += t * Wf_z
                bp += tbtb * m22
            else:
                q0 += M_xz * t
                q1 += M_yz * t
                q2 += E_Mz * t
                qq += M_zz * t * t
                gq += t * Wf_z
                bq += tbtb * m22
        if rolling:
            dec = _verdict4(rho, h00, h10, h11, h20, h21, h22, p0, p1, p2, pp, b0, b1, b2, bp)
        else:
            dec = _verdict5(rho, h00, h10, h11, h20, h21, h22, p0, p1, p2, pp, q0, q1, q2, 0.0, qq,
                            b0, b1, b2, bp, bq)
        FL = F * Lm
        k1, k2 = abs(buf[oc]), abs(buf[oc + _CONTACT])
        s3 = FL * (k1 + k2) if rolling else FL * k1
        s4 = FL * k2
        in_eq = (abs(g0) <= tol * F) & (abs(g1) <= tol * F) & (abs(g2) <= tol * FL) & (abs(gp) <= tol * s3)
        if not rolling:
            in_eq = in_eq & (abs(gq) <= tol * s4)
        sliding = 1  # (no short-circuit above: no branches)
        m = _u(of + marg[0])
        for _ in range(marg[1]):
            if not buf[m] > 0:
                sliding = 0
            m += _u(1)
        out[g, 0] = 1 if in_eq else 0
        out[g, 1] = sliding
        out[g, 2] = dec
        if debug:
            H_out[g, 0, 0], H_out[g, 1, 0], H_out[g, 1, 1] = h00, h10, h11
            H_out[g, 2, 0], H_out[g, 2, 1], H_out[g, 2, 2] = h20, h21, h22
            H_out[g, 3, 0], H_out[g, 3, 1], H_out[g, 3, 2], H_out[g, 3, 3] = p0, p1, p2, pp
            B_out[g, 0], B_out[g, 1], B_out[g, 2], B_out[g, 3] = b0, b1, b2, bp
            G_out[g, 0, 0], G_out[g, 0, 1], G_out[g, 0, 2], G_out[g, 0, 3] = g0, g1, g2, gp
            G_out[g, 1, 0], G_out[g, 1, 1], G_out[g, 1, 2], G_out[g, 1, 3] = F, F, FL, s3
            if not rolling:
                H_out[g, 4, 0], H_out[g, 4, 1], H_out[g, 4, 2], H_out[g, 4, 3], H_out[g, 4, 4] = q0, q1, q2, 0.0, qq
                B_out[g, 4] = bq
                G_out[g, 0, 4] = gq
                G_out[g, 1, 4] = s4


_SIGNATURE = ("void(f8[::1], i8[::1], i8[:, ::1], i8[::1], i8[:, ::1], i8[::1], i8, f8, f8, b1, "
              "i1[:, ::1], f8[:, :, ::1], f8[:, ::1], f8[:, :, ::1], i8[::1], f8[:, ::1], i8[::1], i8, i8)")
#: The most numbers (float64) of finger sums packed for one call of the kernel (16 MiB): past it, chunks.
_BUDGET = 2**21
#: The fewest grasps per thread (and per block) when the kernel runs in several threads.
_PER_THREAD = 2**15
#: Blocks of grasps per thread (handed out in turn: a thread slowed by other work takes fewer).
_BLOCKS = 4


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
        for helper in (_decide_k, _verdict5, _verdict4, _pd5, _pd4):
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


def _threads(count: int) -> int:
    """How many threads run the kernel on ``count`` grasps: numba's number of threads
    (NUMBA_NUM_THREADS, numba.set_num_threads; by default the cores), at most one per
    _PER_THREAD grasps (starting a thread costs more than a few grasps)."""
    if count < 2 * _PER_THREAD:
        return 1
    import numba

    return max(1, min(numba.get_num_threads(), count // _PER_THREAD))


def _run(kernel, grasp, debug: bool = False, threads: int | None = None):
    """The kernel on a (part of a) batch: verdicts (count, 3) int8, and with ``debug`` H, H_bound, G.

    The grasps are cut into contiguous blocks, _BLOCKS per thread (``threads``, by default
    :func:`_threads`), run by Python threads (the compiled kernel releases the GIL), each with
    its own scratch: the verdicts and numbers do not depend on the cut.
    """
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        sums = [_object_sums(grasp, i, True) for i in (0, 1)]
        contacts, inputs, objs, marg = _object_inputs(grasp, sums)
        shape = grasp.batch_shape
        packed = _pack([contacts, inputs], shape)
    count, n = math.prod(shape), grasp.n_coordinates
    out = np.empty((count, 3), np.int8)
    size = count if debug else 1
    H, B, G = np.zeros((size, n, n)), np.zeros((size, n)), np.zeros((size, 2, n))
    args = (*packed, np.array(shape, np.int64), objs, marg, n, EQUILIBRIUM_TOL, _RHO, debug, out, H, B, G)

    def block(start, stop):
        kernel(*args, np.zeros(len(shape), np.int64), np.zeros((2, 14)), np.zeros(2, np.int64), start, stop)

    threads = _threads(count) if threads is None else threads
    if threads <= 1:
        block(0, count)
    else:
        blocks = min(threads * _BLOCKS, max(threads, count // _PER_THREAD))
        cut = [count * k // blocks for k in range(blocks + 1)]
        _in_threads(threads, block, list(zip(cut[:-1], cut[1:], strict=True)))
    return out, H, B, G


def _in_threads(threads: int, fn, items: list) -> None:
    """fn(*item) for every item, in a pool of ``threads`` threads; an error in one is raised here.

    An exception in the calling thread (KeyboardInterrupt, a signal handler's) cancels the items not
    yet started instead of waiting for them all; where no thread can be started (the interpreter
    shutting down), the items run here, in turn.
    """
    try:
        pool = ThreadPoolExecutor(threads)
        futures = [pool.submit(fn, *item) for item in items]
    except RuntimeError:  # "cannot schedule new futures after interpreter shutdown"
        for item in items:
            fn(*item)
        return
    try:
        for done in futures:
            done.result()
    except BaseException:
        pool.shutdown(wait=False, cancel_futures=True)
        raise
    pool.shutdown(wait=True)


def _verdicts_by_kernel(grasp, kernel=None) -> np.ndarray:
    """(in equilibrium, condition 20, decision) of every grasp of the batch, (*b, 3) int8, by the kernel.

    As :func:`graspstab.core.stability._verdicts` returns them.  The finger sums are made once for
    the whole batch when they vary over a small part of it (as :func:`~graspstab.core.assembly.assembled`
    does; packed, at most _BUDGET numbers) and its grasps cut into blocks for threads (:func:`_run`), else
    chunk by chunk, the chunks in threads (each chunk's finger sums, numpy's, then the kernel on it); the grasps
    within 2 tau of the boundary are decided by :func:`graspstab.core.stability.decide` on their numpy H.
    """
    kernel = _compiled() if kernel is None else kernel
    shape = grasp.batch_shape
    out = np.empty(shape + (3,), np.int8)
    per = 64 + 12 * len(grasp.fingers)  # numbers per grasp of the finger sums' block (_pack), at most
    if math.prod(_finger_shape(grasp)) * per <= _BUDGET:
        out.reshape(-1, 3)[:] = _run(kernel, grasp)[0]
    else:
        size = max(1, min(CHUNK, _BUDGET // per))  # below _PER_THREAD: at most as many threads as chunks
        threads = _threads(math.prod(shape))

        def chunk(index, part):
            out[index] = _run(kernel, part, threads=1)[0].reshape(part.batch_shape + (3,))

        if threads <= 1:
            for index, part in grasp.chunks(size):
                chunk(index, part)
        else:
            _in_threads(threads, chunk, list(grasp.chunks(size)))
    band = np.flatnonzero(out[..., 2] == _BAND)
    if band.size:
        at = np.unravel_index(band, shape)
        a = assemble(grasp.item(at), gradient=False, bound=True, symmetric=False)
        out.reshape(-1, 3)[band, 2] = decide(a.H, a.H_bound)
    return out


from .args import check_module  # noqa: E402 - after the definitions it wraps

check_module(globals())
