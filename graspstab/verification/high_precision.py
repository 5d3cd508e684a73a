"""A high-precision oracle: the brute-force Hessian of :mod:`~graspstab.verification.brute_force` in mpmath.

The same independent derivation (symbolic derivatives of the exact spring
energy of objects moved by finite transforms in one world frame), evaluated
with ``dps`` significant digits (120 by default) from the grasp's float64
records taken exactly (every float64 is an mpf exactly).  It shares no
formula and no rounding with :mod:`graspstab.core.hessians`, so it tells how
far float64 is from the true Hessian of the grasp as stored, and the sign of
its smallest eigenvalue where float64 cannot.  One grasp at a time (slow:
a fraction of a second per grasp).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from ..core.model import Grasp
from ..errors import UsageError
from .brute_force import _symbolic, contact_model

#: Significant digits of the oracle.
DIGITS = 120


class Oracle(NamedTuple):
    """The Hessian of one grasp, its eigenvalues and those of its scaled form, at ``DIGITS`` digits."""

    hessian: object  # mpmath matrix (n x n)
    eigenvalues: list  # ascending, mpf
    scaled_eigenvalues: list  # of D^-1/2 H D^-1/2, D = diag(abs(H_kk)), ascending, mpf

    def smallest_scaled(self) -> float:
        """lambda_min of the scaled Hessian, rounded to float64.

        Returns
        -------
        float
            The smallest eigenvalue of D^-1/2 H D^-1/2, unit-free.
        """
        return float(self.scaled_eigenvalues[0])


def _vec(mp, a) -> list:
    return [mp.mpf(float(x)) for x in np.asarray(a, float).reshape(-1)]


def hessian_mp(grasp: Grasp, dps: int = DIGITS):
    """The Hessian of U(epsilon) of one grasp, an mpmath matrix, from the exact energy.

    Parameters
    ----------
    grasp : Grasp
        One grasp, batch shape ``()`` (else UsageError).
    dps : int
        Significant decimal digits of the arithmetic.

    Returns
    -------
    mpmath.matrix
        n x n, n = 5 or 4 (objects rolling, eq 28), entries of ``dps``
        digits in N/m, N and N m as :func:`graspstab.core.assembly.hessian`.
    """
    import mpmath  # graspstab[verify], only when the oracle is asked for

    if not isinstance(grasp, Grasp) or grasp.batch_shape != ():
        raise UsageError("grasp", "the oracle takes one Grasp (batch shape ()), "
                         f"got {type(grasp).__name__}{'' if not isinstance(grasp, Grasp) else grasp.batch_shape}")
    with mpmath.workdps(dps):
        mpf = mpmath.mpf
        H = mpmath.zeros(5, 5)
        for i, _, f in grasp.fingers:
            c = grasp.objects[i].contact
            nc = _vec(mpmath, c.normal)
            sign = 1 if i == 0 else -1
            Q = [[sign * nc[0], sign * nc[1]], [-sign * nc[1], sign * nc[0]]]
            kco = mpf(float(c.curvature))
            Ox = (-1 if i == 0 else 1) / kco
            nf, pf, pc = _vec(mpmath, f.normal), _vec(mpmath, f.position), _vec(mpmath, c.position)
            n = [Q[0][0] * nf[0] + Q[0][1] * nf[1], Q[1][0] * nf[0] + Q[1][1] * nf[1]]
            d = [pf[0] - pc[0], pf[1] - pc[1]]
            P = [Q[0][0] * d[0] + Q[0][1] * d[1], Q[1][0] * d[0] + Q[1][1] * d[1]]
            kc, kf = mpf(float(f.curvature)), mpf(float(f.finger_curvature))
            k, fo = _vec(mpmath, f.stiffness), _vec(mpmath, f.force)
            model = contact_model(f)
            _, hess_f = _symbolic(model, "mpmath")
            h = mpmath.matrix(hess_f(Ox, P[0], P[1], n[0], n[1], kc, kf, k[0], k[1], fo[0], fo[1]))
            M = mpmath.zeros(5, 6)  # motion (a1, a2, a3, s, q) in z = (alpha_1..alpha_5, q)
            M[0, 0] = M[1, 1] = M[2, 2] = M[4, 5] = 1
            M[3, 3 if i == 0 else 4] = kco
            Hz = M.T * h * M
            if f.friction:  # q follows the object's turn: the no-slip condition of the model
                if model == "flat tip":
                    ratio = 1 / kc
                elif model == "circle, arc on the tip":
                    ratio = 1 / (kc + kf)
                else:
                    ratio = -1 / (kc + kf)
                Pm = mpmath.zeros(6, 5)
                for a in range(5):
                    Pm[a, a] = 1
                Pm[5, 2] = ratio
                Pm[5, 3 if i == 0 else 4] = ratio * kco
                Hi = Pm.T * Hz * Pm
            else:  # q at the energy minimum: the Schur complement
                Hi = mpmath.zeros(5, 5)
                for a in range(5):
                    for b in range(5):
                        Hi[a, b] = Hz[a, b] - Hz[a, 5] * Hz[5, b] / Hz[5, 5]
            H += Hi
        if grasp.object_friction:  # alpha_5 = -alpha_4 (eq 27)
            B = mpmath.zeros(5, 4)
            for a in range(4):
                B[a, a] = 1
            B[4, 3] = -1
            H = B.T * H * B
        return H


def oracle(grasp: Grasp, dps: int = DIGITS) -> Oracle:
    """:func:`hessian_mp` with its eigenvalues and those of its scaled form (the verdict's S).

    The scaled form is D^-1/2 H D^-1/2 with D = diag(abs(H_kk)) (a zero
    diagonal entry is left unscaled).

    Parameters
    ----------
    grasp : Grasp
        One grasp, batch shape ``()`` (else UsageError).
    dps : int
        Significant decimal digits of the arithmetic.

    Returns
    -------
    Oracle
        ``hessian`` (mpmath matrix, n x n), ``eigenvalues`` (list of
        mpf, ascending, in H's mixed units) and ``scaled_eigenvalues``
        (list of mpf, ascending, unit-free).
    """
    import mpmath  # graspstab[verify], only when the oracle is asked for

    H = hessian_mp(grasp, dps)
    with mpmath.workdps(dps):
        n = H.rows
        lam = sorted(mpmath.eigsy(H, eigvals_only=True, overwrite_a=False))
        d = [1 / mpmath.sqrt(abs(H[k, k])) if H[k, k] != 0 else 1 for k in range(n)]
        S = mpmath.matrix(n, n)
        for a in range(n):
            for b in range(n):
                S[a, b] = H[a, b] * d[a] * d[b]
        lam_s = sorted(mpmath.eigsy(S, eigvals_only=True, overwrite_a=False))
    return Oracle(H, list(lam), list(lam_s))


from ..core.args import check_module  # noqa: E402 - after the definitions it wraps

check_module(globals())
