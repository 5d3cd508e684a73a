"""The verdict: the stability conditions of the Appendix, decided in floating point with care.

A grasp is stable when (1) G = 0, the equilibrium, and (2) the Hessian H is
positive definite (eq 37).  A sliding fingertip must besides sit at a
minimum of its own spring's energy, eq (17.b), which is condition (20).
:func:`analyze` says which of these fails and why.

**Positive definite, in float64.**  H mixes lengths and an angle, and a stiff
spring makes some of its eigenvalues a billion times others, so a tolerance
relative to H's largest eigenvalue misfires.  The verdict is taken on the
scaled Hessian S = D^-1/2 H D^-1/2, D = diag(abs(H_kk)): a congruence, so S has
the signs of H's eigenvalues (Sylvester's law of inertia), it does not change
with the units of epsilon, and its entries are at most 1 in size.  With tau
the rounding error of S's eigenvalues, estimated from the assembly's bound on
abs(H) (:func:`scaled_hessian`):

* lambda_min(S) > tau: positive definite;
* lambda_min(S) < -tau: not positive definite;
* otherwise *undecided*: float64 cannot tell the sign, and the reason says so.

Two routes decide it, with the same semantics: the eigenvalues of S
(:func:`decide_by_eigenvalues`), and a sign-only route (:func:`decide`) that
factors S - 2 tau I and S + 2 tau I as L D L^T (all pivots positive exactly
when the matrix is positive definite), batched, and asks the eigenvalues only
for the grasps it cannot decide.  :func:`is_stable` and :func:`analyze` work
chunk by chunk, so that a batch of any size needs memory for its verdicts only.

**The numbers printed with it.**  LAPACK's eigenvalues of H are right to
about eps norm(H), which swamps the small ones of a graded H (kappa_co 1e9:
entries of 1e18 next to 2); where an eigenvalue falls below 1e-6 of the largest
they are redone by Jacobi rotations (:func:`accurate_eigh`), right to the
rounding of the same scaled matrix S (:func:`eigenvalue_error`), so that the
smallest printed has the verdict's sign.

**What it rests on.**  Every number here comes from the engine of
:mod:`graspstab.core.assembly` (H of eq 24 or 29, G of eq 37, the bound on
abs(H), condition 20 of each sliding finger), assembled chunk by chunk; the
paper-form functions of :mod:`graspstab.core.hessians` are not on this path.
Where the verdict changes along a parameter (critical values, the root
finding) is :mod:`graspstab.core.crossings`; its names are importable from
here too, as before.
"""

from __future__ import annotations

import math
from functools import cached_property
from typing import NamedTuple

import numpy as np

from .args import as_grasp
from .assembly import _assemble_one, _leading, _unchecked, assemble, chunked, condition_20, hessian
from .model import Grasp
from .text import VECTOR_NOISE, clean

#: G_k counts as zero when ``abs(G_k) <= EQUILIBRIUM_TOL * scale_k``, with the grasp's own scale of G_k
#: (see :func:`equilibrium_scale`).
EQUILIBRIUM_TOL = 1e-9
#: The rounding tolerance of the verdict, in units of eps sum_k H_bound_kk / abs(H_kk) (see :func:`scaled_hessian`).
ROUNDING = 4.0
#: Names of the coordinates of epsilon, eq (16).
COORDINATES = ("alpha_1", "alpha_2", "alpha_3", "alpha_4", "alpha_5")
#: The verdict on H's definiteness: positive definite, not, or undecided in float64.
POSITIVE, NOT_POSITIVE, UNDECIDED = 1, -1, 0
_EPS = np.finfo(float).eps


# -- the scaled Hessian and its two decisions (rows and columns first: (n, n, *b)) ----------------
def _scales(H: np.ndarray, H_bound: np.ndarray | None):
    """d = D^-1/2 (n, *b) and tau for H of shape ``(n, n, *b)`` (its lower triangle), see :func:`scaled_hessian`."""
    n = H.shape[0]
    diag = np.abs(np.stack([H[k, k] for k in range(n)]))
    big = np.max(diag, axis=0)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        d2 = 1.0 / np.where(diag > 0, diag, np.where(big > 0, big, 1.0))
        bound = diag if H_bound is None else H_bound
        tau = ROUNDING * _EPS * np.sum(bound * d2, axis=0)
    return np.sqrt(d2), tau


def _scales_one(H: list, H_bound: list | None):
    """:func:`_scales` for one H (n x n, nested lists of floats): d and tau as lists and a float, the same numbers.

    A grasp's 5 x 5 costs more in numpy calls than in arithmetic; here the same
    steps in the same order on Python floats (NaN on the diagonal makes ``big`` NaN, as np.max does).
    """
    n = len(H)
    diag = [abs(H[k][k]) for k in range(n)]
    big = math.nan if any(x != x for x in diag) else max(diag)
    d2 = [1.0 / (x if x > 0 else (big if big > 0 else 1.0)) for x in diag]
    bound = diag if H_bound is None else H_bound
    total = 0.0
    for b, x in zip(bound, d2, strict=True):
        total += b * x
    return [math.sqrt(x) for x in d2], ROUNDING * _EPS * total


def scaled_hessian(H: np.ndarray, H_bound: np.ndarray | None = None):
    """S = D^-1/2 H D^-1/2 with D = diag(abs(H_kk)), and tau, for H of shape ``(n, n, *b)`` (rows first).

    Only H's lower triangle is read (and S's is the one to read).  tau =
    ROUNDING eps sum_k (H_bound_kk / abs(H_kk)), with H_bound the diagonal of
    the assembly's bound on abs(H) (:func:`graspstab.core.assembly.assemble`,
    default abs(H_kk)): a bound of Gram form is bounded by its diagonal, so the
    sum bounds the rounding of S in norm; where terms cancel in H, its entries
    carry more rounding than their size tells, and tau grows with it.  A zero
    diagonal entry is scaled by the largest one instead (S then has a zero on
    its diagonal, and cannot be positive definite).

    Parameters
    ----------
    H : numpy.ndarray
        Hessians with rows and columns first, ``(n, n, *b)``; mixed units
        (N/m, N, N m), only the lower triangle read.
    H_bound : numpy.ndarray or None
        The diagonal of the assembly's bound on abs(H), ``(n, *b)``, same
        units as H's diagonal; None: abs(H_kk).

    Returns
    -------
    S : numpy.ndarray
        ``(n, n, *b)``, a pure number in every entry (diagonal +-1, the sign of H_kk, where
        H_kk != 0).
    tau : numpy.ndarray
        The rounding tolerance of S's eigenvalues, shape ``b``, a pure number.
    """
    d, tau = _scales(H, H_bound)
    with np.errstate(invalid="ignore", over="ignore"):
        return H * d[:, None] * d[None, :], tau


def _positive_by_ldl(L: list, shift) -> np.ndarray | bool:
    """Whether S - shift I is positive definite, S given by its lower triangle L[i][j] (j <= i), batched.

    From the pivots of its L D L^T factorisation without pivoting: in exact
    arithmetic every pivot is positive exactly when the matrix is positive
    definite (its leading minors are the pivots' products).  A batch computes
    every pivot (a bad one replaced by 1); one grasp (floats) stops at its
    first bad pivot, with the same answer.
    """
    n = len(L)
    M = [[L[i][j] - shift if i == j else L[i][j] for j in range(i + 1)] for i in range(n)]
    one = isinstance(M[0][0], float)  # one grasp, on floats: the first bad pivot makes the verdict
    ok = True
    for k in range(n):
        d = M[k][k]
        if one:
            if not d > 0:
                return False
        else:
            ok = ok & (d > 0)
            d = np.where(d > 0, d, 1.0)  # past a bad pivot the verdict is made; keep the arithmetic finite
        for i in range(k + 1, n):
            row = M[i]
            lik = row[k] / d
            for j in range(k + 1, i + 1):
                row[j] = row[j] - lik * M[j][k]
    return ok


def _smallest_scaled(H: np.ndarray, H_bound: np.ndarray | None = None):
    """lambda_min of S (NaN where S's lower triangle is not finite) and tau, each of shape ``b``."""
    S, tau = scaled_hessian(H, H_bound)
    finite = np.all(np.isfinite(np.tril(np.moveaxis(S, (0, 1), (-2, -1)))), axis=(-1, -2))
    lam = _eigvalsh(np.moveaxis(np.where(finite, S, 0.0), (0, 1), (-2, -1)))[..., 0]
    return np.where(finite, lam, np.nan), tau


def decide_by_eigenvalues(H: np.ndarray, H_bound: np.ndarray | None = None) -> np.ndarray:
    """The verdict on H ``(n, n, *b)`` from the eigenvalues of S: POSITIVE, NOT_POSITIVE or UNDECIDED (int8, ``b``).

    Parameters
    ----------
    H : numpy.ndarray
        Hessians, rows and columns first, ``(n, n, *b)`` (N/m, N, N m).
    H_bound : numpy.ndarray or None
        The diagonal of the bound on abs(H), ``(n, *b)``; None: abs(H_kk).

    Returns
    -------
    numpy.ndarray
        int8 of shape ``b``: POSITIVE (1), NOT_POSITIVE (-1) or UNDECIDED (0,
        also where H is not finite).
    """
    verdict = decision_of(*_smallest_scaled(H, H_bound))
    return np.where(np.isnan(verdict), UNDECIDED, verdict).astype(np.int8)


def decide(H: np.ndarray, H_bound: np.ndarray | None = None) -> np.ndarray:
    """The same verdict as :func:`decide_by_eigenvalues`, by the sign-only route (int8, of shape ``b``).

    S - 2 tau I positive definite: POSITIVE; S + 2 tau I not: NOT_POSITIVE;
    in between (within 2 tau of the boundary) the eigenvalues decide.  Reads
    H's lower triangle only.

    Parameters
    ----------
    H : numpy.ndarray
        Hessians, rows and columns first, ``(n, n, *b)`` (N/m, N, N m).
    H_bound : numpy.ndarray or None
        The diagonal of the bound on abs(H), ``(n, *b)``; None: abs(H_kk).

    Returns
    -------
    numpy.ndarray
        int8 of shape ``b``: POSITIVE, NOT_POSITIVE or UNDECIDED, as
        :func:`decide_by_eigenvalues` gives them.
    """
    n = H.shape[0]
    if H.ndim == 2:  # one grasp: the same steps on Python floats
        return _decide_one(H, H_bound)
    d, tau = _scales(H, H_bound)
    with np.errstate(invalid="ignore", over="ignore"):
        L = [[H[i, j] * (d[i] * d[j]) for j in range(i + 1)] for i in range(n)]
    finite = np.ones(H.shape[2:], bool)
    for row in L:
        for x in row:
            finite &= np.isfinite(x)
    out = np.full(H.shape[2:], UNDECIDED, np.int8)
    pos = finite & _positive_by_ldl(L, 2.0 * tau)
    out[pos] = POSITIVE
    rest = finite & ~pos
    if np.any(rest):
        sub = [[x[rest] for x in row] for row in L]
        neg = ~_positive_by_ldl(sub, -2.0 * tau[rest])
        idx = np.flatnonzero(rest)
        out.ravel()[idx[neg]] = NOT_POSITIVE
        near = idx[~neg]
        if near.size:
            Hn = H.reshape(n, n, -1)[:, :, near]
            Bn = None if H_bound is None else H_bound.reshape(n, -1)[:, near]
            out.ravel()[near] = decide_by_eigenvalues(Hn, Bn)
    return out


def _decide_one(H: np.ndarray, H_bound: np.ndarray | None) -> np.ndarray:
    """:func:`decide` for one H (n, n): its steps on Python floats (:func:`_scales_one`, :func:`_positive_by_ldl`)."""
    n = H.shape[0]
    h = H.tolist()
    d, tau = _scales_one(h, None if H_bound is None else H_bound.tolist())
    L = [[h[i][j] * (d[i] * d[j]) for j in range(i + 1)] for i in range(n)]
    if not all(math.isfinite(x) for row in L for x in row):
        verdict = UNDECIDED
    elif _positive_by_ldl(L, 2.0 * tau):
        verdict = POSITIVE
    elif not _positive_by_ldl(L, -2.0 * tau):
        verdict = NOT_POSITIVE
    else:  # within 2 tau of the boundary: the eigenvalues decide
        verdict = decide_by_eigenvalues(H[:, :, None], None if H_bound is None else H_bound[:, None])[0]
    return np.array(verdict, np.int8)


def eigvalsh_finite(H: np.ndarray) -> np.ndarray:
    """np.linalg.eigvalsh of a batch (..., n, n), NaN for a matrix that is not finite or that LAPACK fails on.

    One bad matrix never spoils the rest of the batch, and nothing is raised.

    Parameters
    ----------
    H : numpy.ndarray
        Symmetric matrices, ``(..., n, n)``, in any units.

    Returns
    -------
    numpy.ndarray
        Their eigenvalues, ascending, ``(..., n)``, in H's units.
    """
    finite = np.all(np.isfinite(H), axis=(-1, -2))
    if finite.all():  # the usual batch: no copies
        return _eigvalsh(H)
    return np.where(finite[..., None], _eigvalsh(np.where(finite[..., None, None], H, 0.0)), np.nan)


def generalized_eigh(H: np.ndarray, M: np.ndarray, vectors: bool = False):
    """Eigenvalues of H v = w M v, ascending, batched (..., n), for M positive definite; NaN where H is not finite.

    By Cholesky reduction, M = L L^T: the eigenvalues of L^-1 H L^-T.  With
    ``vectors``, also the eigenvectors as columns (..., n, n), M-orthonormal
    (V^T M V = I).  Used by the unit-free margin and the linearised motion.

    Parameters
    ----------
    H : numpy.ndarray
        Symmetric matrices, ``(..., n, n)`` (a Hessian: N/m, N, N m).
    M : numpy.ndarray
        Positive definite matrices broadcasting with H, ``(..., n, n)``
        (a mass matrix: kg, kg m, kg m^2).
    vectors : bool
        Also return the eigenvectors.

    Returns
    -------
    w : numpy.ndarray
        ``(..., n)``, ascending, in H's units over M's (s^-2 for a Hessian
        and a mass matrix).
    V : numpy.ndarray
        Only with ``vectors``: ``(..., n, n)``, the eigenvectors as columns.
    """
    finite = np.all(np.isfinite(H), axis=(-1, -2))
    L = np.linalg.cholesky(M)
    X = np.linalg.solve(L, np.where(finite[..., None, None], H, 0.0))  # L^-1 H
    S = np.linalg.solve(L, np.swapaxes(X, -1, -2))  # L^-1 H L^-T (H symmetric)
    S = 0.5 * (S + np.swapaxes(S, -1, -2))
    if not vectors:
        return np.where(finite[..., None], eigvalsh_finite(S), np.nan)
    w, Y = _eigh(S)
    V = np.linalg.solve(np.swapaxes(L, -1, -2), Y)  # L^-T y
    return np.where(finite[..., None], w, np.nan), np.where(finite[..., None, None], V, np.nan)


def _eigvalsh(H: np.ndarray) -> np.ndarray:
    """np.linalg.eigvalsh, batched, with NaN for any matrix LAPACK fails on (never raises)."""
    try:
        return np.linalg.eigvalsh(H)
    except np.linalg.LinAlgError:
        out = np.full(H.shape[:-1], np.nan)
        for idx in np.ndindex(H.shape[:-2]):
            try:
                out[idx] = np.linalg.eigvalsh(H[idx])
            except np.linalg.LinAlgError:
                pass
        return out


def _eigh(H: np.ndarray):
    """np.linalg.eigh, batched, NaN where LAPACK fails (never raises)."""
    try:
        return np.linalg.eigh(H)
    except np.linalg.LinAlgError:
        lam, vec = np.full(H.shape[:-1], np.nan), np.full(H.shape, np.nan)
        for idx in np.ndindex(H.shape[:-2]):
            try:
                lam[idx], vec[idx] = np.linalg.eigh(H[idx])
            except np.linalg.LinAlgError:
                pass
        return lam, vec


def jacobi_eigh(H: np.ndarray, sweeps: int = 40):
    """Eigenvalues (ascending) and unit eigenvectors (columns) of symmetric H (..., n, n), by Jacobi rotations.

    Cyclic two-sided Jacobi, every matrix of the batch at once, until each
    off-diagonal entry is below eps sqrt(abs(a_pp a_qq)) (Demmel and
    Veselic's stopping rule).  Unlike LAPACK's tridiagonal QR (absolute error
    about eps norm(H), which swamps the small eigenvalues of a graded H: a
    stiff spring next to a weak one, kappa_co 1e9), its error in each
    eigenvalue is that of the scaled matrix D^-1/2 H D^-1/2 (see
    :func:`eigenvalue_error`).  Expects finite H.

    Parameters
    ----------
    H : numpy.ndarray
        Finite symmetric matrices, ``(..., n, n)``, in any units.
    sweeps : int
        The most sweeps over all (p, q) pairs.

    Returns
    -------
    lam : numpy.ndarray
        Eigenvalues, ascending, ``(..., n)``, in H's units.
    vectors : numpy.ndarray
        Unit eigenvectors as columns, ``(..., n, n)``.
    """
    A = np.array(H, float, copy=True)
    n = A.shape[-1]
    V = np.broadcast_to(np.eye(n), A.shape).copy()
    with np.errstate(all="ignore"):
        for _ in range(sweeps):
            off = np.zeros(A.shape[:-2])
            for p in range(n - 1):
                for q in range(p + 1, n):
                    apq, app, aqq = A[..., p, q], A[..., p, p], A[..., q, q]
                    size = np.sqrt(np.abs(app * aqq))
                    off = np.maximum(off, np.where(apq == 0, 0.0, np.abs(apq) / np.where(size > 0, size, _TINY)))
                    theta = (aqq - app) / (2.0 * apq)
                    t = np.where(theta >= 0, 1.0, -1.0) / (np.abs(theta) + np.hypot(1.0, theta))
                    t = np.where(apq == 0, 0.0, t)
                    t = np.where(np.isfinite(t), t, 0.0)
                    c = 1.0 / np.sqrt(1.0 + t * t)
                    sn = t * c
                    c_, s_ = c[..., None], sn[..., None]
                    Ap, Aq = A[..., :, p].copy(), A[..., :, q].copy()
                    A[..., :, p], A[..., :, q] = c_ * Ap - s_ * Aq, s_ * Ap + c_ * Aq
                    Ap, Aq = A[..., p, :].copy(), A[..., q, :].copy()
                    A[..., p, :], A[..., q, :] = c_ * Ap - s_ * Aq, s_ * Ap + c_ * Aq
                    A[..., p, q] = A[..., q, p] = 0.0
                    Vp, Vq = V[..., :, p].copy(), V[..., :, q].copy()
                    V[..., :, p], V[..., :, q] = c_ * Vp - s_ * Vq, s_ * Vp + c_ * Vq
            if np.all(off <= _EPS):
                break
    lam = np.diagonal(A, axis1=-2, axis2=-1)
    order = np.argsort(lam, axis=-1)
    return np.take_along_axis(lam, order, -1), np.take_along_axis(V, order[..., None, :], -1)


_TINY = np.finfo(float).tiny
#: LAPACK's eigenvalues are redone by :func:`jacobi_eigh` when one is below this fraction of the largest.
GRADED = 1e-6


def accurate_eigh(H: np.ndarray):
    """Eigenvalues and eigenvectors of finite symmetric H (..., n, n): LAPACK, and Jacobi rotations for the
    matrices where an eigenvalue is below GRADED of the largest (where LAPACK's absolute error would show).

    Parameters
    ----------
    H : numpy.ndarray
        Finite symmetric matrices, ``(..., n, n)``, in any units.

    Returns
    -------
    lam : numpy.ndarray
        Eigenvalues, ascending, ``(..., n)``, in H's units.
    vectors : numpy.ndarray
        Unit eigenvectors as columns, ``(..., n, n)``.
    """
    lam, vec = _eigh(H)
    graded = _graded(lam)
    if np.any(graded):
        lam, vec = lam.copy(), vec.copy()
        lam[graded], vec[graded] = jacobi_eigh(H[graded])
    return lam, vec


def _graded(lam: np.ndarray) -> np.ndarray:
    """Where LAPACK's eigenvalues ``lam`` (..., n) are to be redone by Jacobi: one below GRADED of the largest,
    or one not finite."""
    big = np.max(np.abs(lam), axis=-1)
    return ~np.all(np.isfinite(lam), axis=-1) | np.any(np.abs(lam) < GRADED * big[..., None], axis=-1)


def eigenvalue_error(H: np.ndarray, vectors: np.ndarray, tau: np.ndarray) -> np.ndarray:
    """The rounding of each eigenvalue of H (..., n): tau sum_i abs(H_ii) v_ik^2, first order in the error of S.

    With S = D^-1/2 H D^-1/2 known to tau in norm (:func:`scaled_hessian`), an eigenvalue of H
    with unit eigenvector v moves by v^T dH v = (D^1/2 v)^T dS (D^1/2 v), at most tau norm(D^1/2 v)^2.

    Parameters
    ----------
    H : numpy.ndarray
        Symmetric matrices, ``(..., n, n)`` (N/m, N, N m).
    vectors : numpy.ndarray
        Their unit eigenvectors as columns, ``(..., n, n)``.
    tau : numpy.ndarray
        The rounding of S in norm, shape ``...`` (:func:`scaled_hessian`),
        a pure number.

    Returns
    -------
    numpy.ndarray
        The rounding of each eigenvalue, ``(..., n)``, in H's units.
    """
    diag = np.abs(np.diagonal(H, axis1=-2, axis2=-1))
    return np.asarray(tau)[..., None] * np.einsum("...i,...ik->...k", diag, vectors * vectors)


# -- what users call ---------------------------------------------------------------------------------
def eigenvalues(grasp: Grasp) -> np.ndarray:
    """Eigenvalues of the Hessian, ascending, shape (..., n); NaN for a grasp whose Hessian is not finite.

    Parameters
    ----------
    grasp : Grasp
        A grasp or a batch of shape ``b`` (a grasp file's path or dict is
        read).

    Returns
    -------
    numpy.ndarray
        ``(*b, n)``, n = 5 (eq 24) or 4 (eq 29); mixed units (N/m, N, N m:
        the coordinates of eq 16 are lengths but alpha_3, an angle).

    >>> from graspstab.paper import example_grasp
    >>> eigenvalues(example_grasp(3, kappa_co=30.0)).shape
    (5,)
    """
    def block(a):
        return eigvalsh_finite(np.moveaxis(a.H, (0, 1), (-2, -1)))

    return chunked(grasp, block, (grasp.n_coordinates,), gradient=False, symmetric=False)


def smallest_scaled_eigenvalue(grasp: Grasp):
    """lambda_min of the scaled Hessian S and its rounding tolerance tau, each of the batch shape.

    It has the sign of H's smallest eigenvalue (a congruence) and is what the
    verdict and the root finders work on; NaN where H is not finite.

    Parameters
    ----------
    grasp : Grasp
        A grasp or a batch of shape ``b``.

    Returns
    -------
    lam : numpy.ndarray
        lambda_min of S, shape ``b``, a pure number (NaN: H not finite).
    tau : numpy.ndarray
        Its rounding tolerance, shape ``b``, a pure number.
    """
    def block(a):
        return np.stack(_smallest_scaled(a.H, a.H_bound), -1)

    out = chunked(grasp, block, (2,), gradient=False, bound=True, symmetric=False)
    return out[..., 0], out[..., 1]


def equilibrium_scale(grasp: Grasp) -> np.ndarray:
    """The scale G is compared with, made of the grasp's own forces and lengths, shape (..., n).

    With ``F = sum_ij norm(f_ij)`` (N) and ``L`` a bound on the longest moment arm,
    the largest of ``norm(q_ij) + 2 / abs(kappa_coi)`` over the fingers (m; q_ij is
    the finger's contact point seen from the objects' contact point, and the bound is
    at least ``norm(coi c_cij) + norm(coi c_coi)``, the arm about the centre of object
    i's circle, so that it needs no frame): ``F`` for
    alpha_1 and alpha_2, ``F L`` for alpha_3 (a moment), ``F L abs(kappa_coi)``
    for alpha_4 and alpha_5 (a moment per unit arc), added as ``abs(A)``
    combines them when the objects roll (eq 29).

    Parameters
    ----------
    grasp : Grasp
        A grasp or a batch of shape ``b``.

    Returns
    -------
    numpy.ndarray
        ``(*b, n)``, in G's units: N for alpha_1, alpha_2, alpha_4 and
        alpha_5 (F L abs(kappa_coi), a moment per unit arc), N m for
        alpha_3.
    """
    return chunked(grasp, lambda a: np.moveaxis(a.G_scale, 0, -1), (grasp.n_coordinates,))


class _Verdict(NamedTuple):
    in_equilibrium: np.ndarray
    sliding_ok: np.ndarray
    decision: np.ndarray


def _verdict(a) -> np.ndarray:
    """(in equilibrium, condition 20 at every sliding finger, decision) of an Assembly of a batch, stacked (3, *b)
    (one grasp: :func:`_verdict_one`)."""
    decision = _unchecked(decide)(a.H, a.H_bound)
    in_eq = np.all(np.abs(a.G) <= EQUILIBRIUM_TOL * a.G_scale, axis=0)
    sliding_ok = np.ones(a.H.shape[2:], bool)
    for d in a.sliding_margin:
        sliding_ok &= d > 0
    return np.stack([in_eq, sliding_ok, decision]).astype(np.int8)


#: The kernel's scalar decisions (graspstab.core.kernel._verdict5, _verdict4, run as plain Python), once imported.
_SCALAR = {}


def _verdict_one(grasp: Grasp) -> tuple:
    """:func:`_verdict` of a single grasp, on Python floats: (in equilibrium, condition 20, decision): two bools
    and an int.

    Its assembly's numbers as floats (:func:`graspstab.core.assembly._assemble_one`), decided by the
    kernel's own scalar steps (:func:`graspstab.core.kernel._verdict5` and ``_verdict4``, the
    operations of :func:`decide` in its order, here as plain Python: no numba); within 2 tau of the
    boundary, by the eigenvalues (:func:`decide_by_eigenvalues`), as :func:`decide` does.
    """
    if not _SCALAR:
        _kernel_module()
    lower, H_bound, G, scale, margins = _assemble_one(grasp)
    n = len(H_bound)
    decision = _SCALAR[n](_SCALAR["rho"], *lower, *H_bound)  # (rho a Python float: the steps stay on floats)
    if decision == _SCALAR["band"]:  # within 2 tau of the boundary: the eigenvalues decide
        Hn = np.zeros((n, n, 1))
        Hn[np.tril_indices(n)] = np.array(lower)[:, None]
        decision = decide_by_eigenvalues(Hn, np.array(H_bound)[:, None])[0]
    in_eq = all(abs(g) <= EQUILIBRIUM_TOL * s for g, s in zip(G, scale, strict=True))
    return in_eq, all(d > 0 for d in margins), int(decision)


def _kernel_module():
    """graspstab.core.kernel, with its scalar decisions and its route in _SCALAR (imported at the first verdict, not
    with this module: it builds on this one; an import statement costs microseconds on every call)."""
    if not _SCALAR:
        from . import kernel

        _SCALAR.update({5: kernel._verdict5, 4: kernel._verdict4, "band": kernel._BAND, "rho": kernel._RHO,
                        "route": _unchecked(kernel.route), "kernel": kernel})
    return _SCALAR["kernel"]


def _verdicts(grasp: Grasp) -> _Verdict:
    """The verdicts of a batch: by the compiled kernel where it pays (:func:`graspstab.core.kernel.route`),
    else by numpy, chunk by chunk (the reference; the kernel's verdicts are the same)."""
    kernel = _kernel_module()
    count = math.prod(grasp.batch_shape)
    if _SCALAR["route"](count) == "numba":
        out = kernel._verdicts_by_kernel(grasp)
    elif grasp.batch_shape == ():  # one grasp: one assembly, on floats, no chunks
        in_eq, sliding_ok, decision = _verdict_one(grasp)
        return _Verdict(np.array(in_eq), np.array(sliding_ok), np.array(decision, np.int8))
    else:
        out = _unchecked(chunked)(grasp, lambda a: np.moveaxis(_verdict(a), 0, -1), (3,), dtype=np.int8,
                                  bound=True, symmetric=False)
        kernel._note_numpy(count)
    return _Verdict(out[..., 0].astype(bool), out[..., 1].astype(bool), out[..., 2])


def is_stable(grasp: Grasp):
    """True when G = 0, condition (20) holds at every sliding finger and H is positive definite.

    A bool for a single grasp, an array of bool for a batch; False where the
    verdict is undecided in float64 (see :func:`analyze` for the reason).
    Sign-only and chunk by chunk: no eigenvalues but near the boundary.

    Parameters
    ----------
    grasp : Grasp
        A grasp or a batch of shape ``b`` (a grasp file's path or dict is
        read).

    Returns
    -------
    bool or numpy.ndarray
        A bool for a single grasp; bool of shape ``b`` for a batch.

    >>> from graspstab.paper import example_grasp
    >>> is_stable(example_grasp(1, 30.0)), is_stable(example_grasp(1, 80.0))
    (True, False)
    """
    stable = Analysis(grasp).stable  # the verdict only: the numbers behind it are computed when asked for
    return bool(stable) if stable.shape == () else stable


def sign_fixed(vectors: np.ndarray) -> np.ndarray:
    """Eigenvectors (columns) with their first large component (at least half the largest) made positive.

    An eigenvector is defined up to its sign, which LAPACK may choose
    differently on another machine; fixing it makes printed vectors
    repeatable (the first large component, not the largest, so that two
    components of nearly equal size do not make the choice depend on rounding).

    Parameters
    ----------
    vectors : numpy.ndarray
        Eigenvectors as columns, ``(..., n, n)``.

    Returns
    -------
    numpy.ndarray
        The same vectors, some negated, ``(..., n, n)``.
    """
    v = np.asarray(vectors, float)
    a = np.abs(v)
    idx = np.argmax(a >= 0.5 * np.max(a, axis=-2, keepdims=True), axis=-2)
    first = np.take_along_axis(v, idx[..., None, :], axis=-2)
    return v * np.where(first < 0, -1.0, 1.0)


class Analysis:
    """Everything the verdict rests on, for one grasp or a batch.

    Each part is computed when first asked for, and kept: the verdict
    (``in_equilibrium``, ``sliding_ok``, ``positive_definite``, ``undecided``,
    ``stable``, in one pass chunk by chunk), and the numbers behind it
    (``hessian``, ``eigenvalues`` -- without eigenvectors --, ``eigenvectors``
    with ``eigenvalue_error``, ``gradient``, ``gradient_scale``, ``sliding_margin``).
    Every array has the batch on its leading axes.  ``reason`` says in words
    why the grasp is, or is not, stable (an array of str for a batch).
    """

    def __init__(self, grasp: Grasp):
        grasp = as_grasp(grasp)  # a path or a grasp-file dict is read; anything else is refused
        self.grasp = grasp  # the grasp analysed

    @cached_property
    def _conditions(self) -> _Verdict:
        """The three conditions, in one pass over the batch (when the first of them is asked for)."""
        return _verdicts(self.grasp)

    @cached_property
    def in_equilibrium(self) -> np.ndarray:
        """Condition 1 of the Appendix: G = 0 to within :data:`EQUILIBRIUM_TOL` of its scale, bool (...)."""
        return self._conditions.in_equilibrium

    @cached_property
    def sliding_ok(self) -> np.ndarray:
        """Condition (20) at every sliding finger, bool (...)."""
        return self._conditions.sliding_ok

    @cached_property
    def positive_definite(self) -> np.ndarray:
        """Condition 2 of the Appendix, decided: H positive definite, bool (...)."""
        return self._conditions.decision == POSITIVE

    @cached_property
    def undecided(self) -> np.ndarray:
        """Where float64 cannot tell H's definiteness, bool (...)."""
        return self._conditions.decision == UNDECIDED

    @cached_property
    def stable(self) -> np.ndarray:
        """All three: in equilibrium, condition (20), positive definite, bool (...)."""
        c = self._conditions  # (the three, without three more cached properties for one grasp)
        return c.in_equilibrium & c.sliding_ok & (c.decision == POSITIVE)

    @cached_property
    def hessian(self) -> np.ndarray:
        """H of eq (24) or (29), (..., n, n): :func:`graspstab.core.assembly.hessian`."""
        return hessian(self.grasp)

    @cached_property
    def _eigenvalues(self) -> np.ndarray:
        """The eigenvalues alone (no eigenvectors): LAPACK's, and Jacobi's where H is graded.

        LAPACK's eigenvalues alone (no eigenvectors: about a third of the work); as in
        :func:`accurate_eigh`, those of a graded H are redone by :func:`jacobi_eigh`, the graded
        matrices of all the chunks gathered and rotated in one batch at the end (Jacobi's cost
        is mostly per call, not per matrix).
        """
        n = self.grasp.n_coordinates
        graded = []  # (the flat indices, the matrices) of each chunk's graded Hessians

        def block(a):
            H = _leading(a.H)
            finite = np.all(np.isfinite(H), axis=(-1, -2))
            everywhere = finite.all()  # the usual chunk: no copies
            H0 = H if everywhere else np.where(finite[..., None, None], H, 0.0)
            lam = _eigvalsh(H0)
            flag = _graded(lam) & finite
            if np.any(flag):
                graded.append(H0[flag])
            return np.concatenate([lam if everywhere else np.where(finite[..., None], lam, np.nan), flag[..., None]],
                                  axis=-1)

        out = chunked(self.grasp, block, (n + 1,), gradient=False)
        lam, flag = out[..., :n], out[..., n] > 0
        if graded:  # chunks are visited in C order, each's graded matrices in C order: the flags' order
            lam[flag] = jacobi_eigh(np.concatenate(graded))[0]
        return lam

    @cached_property
    def _eig(self):
        n = self.grasp.n_coordinates

        def block(a):
            H = _leading(a.H)
            finite = np.all(np.isfinite(H), axis=(-1, -2))
            H0 = np.where(finite[..., None, None], H, 0.0)
            lam, vec = accurate_eigh(H0)
            err = eigenvalue_error(H0, vec, _scales(a.H, a.H_bound)[1])
            # LAPACK's eigenvalues (those not redone by Jacobi) are right to about n eps norm(H) only
            lapack = ~_graded(lam)
            floor = n * _EPS * np.max(np.abs(lam), axis=-1)
            err = np.where(lapack[..., None], np.maximum(err, floor[..., None]), err)
            out = np.concatenate([sign_fixed(vec), lam[..., None, :], err[..., None, :]], axis=-2)
            return np.where(finite[..., None, None], out, np.nan)

        out = chunked(self.grasp, block, (n + 2, n), gradient=False, bound=True)
        return out[..., n, :], out[..., :n, :], out[..., n + 1, :]

    @property
    def eigenvalues(self) -> np.ndarray:
        """Ascending, (..., n); NaN where H is not finite.

        By Jacobi rotations where H is graded (:func:`accurate_eigh`): each is right to
        :attr:`eigenvalue_error`, and the smallest has the sign of the verdict wherever
        that error is below its size.  No eigenvectors are computed for them (those of
        :attr:`eigenvectors` come with eigenvalues equal to these to rounding).
        """
        return self._eigenvalues

    @property
    def eigenvalue_error(self) -> np.ndarray:
        """The float64 rounding of each eigenvalue, (..., n): digits below it are noise.

        :func:`eigenvalue_error` where H is graded (Jacobi's eigenvalues); elsewhere at least
        n eps max(abs(eigenvalues)), the absolute error of LAPACK's.
        """
        return self._eig[2]

    @property
    def eigenvectors(self) -> np.ndarray:
        """Unit columns matching the eigenvalues, first large entry > 0, (..., n, n)."""
        return self._eig[1]

    @cached_property
    def _gradient_and_scale(self) -> np.ndarray:
        """G and its scale from one pass over the batch, (..., 2, n)."""
        return chunked(self.grasp, lambda a: np.moveaxis(np.stack([a.G, a.G_scale]), (0, 1), (-2, -1)),
                       (2, self.grasp.n_coordinates))

    @property
    def gradient(self) -> np.ndarray:
        """G of eq (37), (..., n)."""
        return self._gradient_and_scale[..., 0, :]

    @property
    def gradient_scale(self) -> np.ndarray:
        """The grasp's own scale of G, see :func:`equilibrium_scale`, (..., n)."""
        return self._gradient_and_scale[..., 1, :]

    @cached_property
    def sliding_margin(self) -> dict:
        """(i, j) -> k_y - kappa~ f_x of each sliding finger (N/m), condition (20), each of the batch shape.

        The numbers ``sliding_ok`` is decided on: both come from
        :func:`graspstab.core.assembly.condition_20`, the one computation of condition (20)
        (``sliding_ok`` is ``all(margin > 0)`` over these, exactly).
        """
        shape = self.grasp.batch_shape
        with np.errstate(divide="ignore", invalid="ignore"):
            return {(i, j): np.broadcast_to(condition_20(f), shape)
                    for i, j, f in self.grasp.fingers if not f.friction}

    @property
    def reason(self):
        """Why the grasp is or is not stable: the first condition that fails, or the smallest eigenvalue."""
        shape = self.stable.shape
        if shape == ():
            return self.reason_at(())
        out = np.empty(shape, dtype=object)
        for idx in np.ndindex(shape):
            out[idx] = self.reason_at(idx)
        return out

    def reason_at(self, index) -> str:
        """The reason for one grasp of the batch (index () for a single grasp).

        Parameters
        ----------
        index : tuple
            A numpy index of one grasp of the batch; ``()`` for a single grasp.

        Returns
        -------
        str
            One line, as :attr:`reason` gives it.
        """
        G, scale = _one(self.gradient, index), _one(self.gradient_scale, index)
        n = G.shape[-1]
        if not self.in_equilibrium[index]:
            if not np.all(np.isfinite(G)):
                return "cannot be analysed: the gradient G is not finite"
            k = int(np.argmax(np.where(np.abs(G) > EQUILIBRIUM_TOL * scale, np.abs(G) / scale, -1.0)))
            unit = "N m" if k == 2 else "N"
            return (f"not in equilibrium: G[{COORDINATES[k]}] = {G[k]:.6g} {unit} "
                    f"(tolerance {EQUILIBRIUM_TOL * scale[k]:.3g} {unit})")
        if not self.sliding_ok[index]:
            for (i, j), d in self.sliding_margin.items():
                if not d[index] > 0:
                    return (f"sliding finger {self.grasp.finger_label(i, j)} violates condition (20): "
                            f"k_y - kappa~ f_x = {d[index]:.6g} N/m <= 0 (its spring's energy is not "
                            "a minimum along the surface, eq 17.b)")
        a = assemble(self.grasp if index == () else self.grasp.item(index), gradient=False, bound=True)
        H = a.H
        if not np.all(np.isfinite(H)):
            return "cannot be analysed: the Hessian is not finite (an input far outside the model's range?)"
        lam, vec = accurate_eigh(H)
        S, tau = scaled_hessian(H, a.H_bound)  # (n, n): a batch of one
        lam_s = float(np.linalg.eigvalsh(S)[0])
        if self.undecided[index]:
            cond = np.abs(lam[-1]) / max(np.abs(lam[0]), np.finfo(float).tiny)
            return (f"undecided: the smallest eigenvalue of the scaled Hessian D^-1/2 H D^-1/2 is {lam_s:.3g}, "
                    f"within float64's rounding (+-{float(tau):.2g}); condition number of H about {cond:.2g}")
        if not self.positive_definite[index]:
            if lam[0] <= 0:
                v = np.array2string(clean(sign_fixed(vec)[:, 0], 1.0, VECTOR_NOISE), precision=4,
                                    suppress_small=True, separator=", ")
                return (f"Hessian not positive definite: eigenvalue 1 of {n} is {lam[0]:.6g} <= 0, "
                        f"eigenvector {v}")
            return (f"Hessian not positive definite: the scaled Hessian D^-1/2 H D^-1/2 has the eigenvalue "
                    f"{lam_s:.3g} < 0 (H's smallest, {lam[0]:.6g}, is below its own rounding)")
        if lam[0] > 0:
            return (f"stable: G = 0 and all {n} eigenvalues of the Hessian are positive "
                    f"(smallest {lam[0]:.6g})")
        return (f"stable: G = 0 and the Hessian is positive definite (the scaled Hessian's smallest eigenvalue "
                f"is {lam_s:.3g} > 0; H's smallest, {lam[0]:.3g}, is below its own rounding)")


def _one(array: np.ndarray, index) -> np.ndarray:
    return array if index == () else array[index]


def analyze(grasp: Grasp) -> Analysis:
    """Hessian, eigenvalues, G and the verdict, with the reason when unstable.

    Parameters
    ----------
    grasp : Grasp
        A grasp or a batch of shape ``b`` (a grasp file's path or dict is
        read).

    Returns
    -------
    Analysis
        Its attributes have the batch shape ``b`` on their leading axes.

    >>> from graspstab.paper import example_grasp
    >>> analyze(example_grasp(3, kappa_co=30.0)).reason[:9]
    'stable: G'
    """
    return Analysis(grasp)


# -- the verdict from the scaled smallest eigenvalue ------------------------------------------
def decision_of(Z: np.ndarray, T: np.ndarray) -> np.ndarray:
    """The verdict (POSITIVE, NOT_POSITIVE, UNDECIDED as floats; NaN where Z is NaN) from the scaled smallest
    eigenvalue Z and its tolerance T.

    Parameters
    ----------
    Z : numpy.ndarray
        Scaled smallest eigenvalues, any shape, pure numbers.
    T : numpy.ndarray
        Their tolerances, broadcasting with Z.

    Returns
    -------
    numpy.ndarray
        float of Z's shape: 1.0, -1.0, 0.0 (undecided) or NaN.
    """
    with np.errstate(invalid="ignore"):
        return np.where(np.isnan(Z), np.nan, np.where(Z > T, float(POSITIVE), np.where(Z < -T, float(NOT_POSITIVE),
                                                                                    float(UNDECIDED))))


# -- moved to graspstab.core.crossings, importable from here as before ------------------------
#: The root finding over a parameter, now in :mod:`graspstab.core.crossings` (re-exported here).
MOVED_TO_CROSSINGS = ("Crossing", "Crossings", "ROOT_XTOL", "crossing", "first_crossings", "first_zero",
                      "refine_crossing")


def __getattr__(name: str):
    """``graspstab.core.stability.first_crossings`` (and the other names of MOVED_TO_CROSSINGS) as before.

    Read lazily: :mod:`graspstab.core.crossings` builds on this module.
    """
    if name in MOVED_TO_CROSSINGS:
        from . import crossings

        return getattr(crossings, name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


from .args import check_module  # noqa: E402 - after the definitions it wraps

check_module(globals())
