"""Potential energy of the fingers' springs: eqs (5), (14), (15), (17) and (36).

The energy is evaluated exactly, at finite displacements, from the finite
rigid-body relations of :mod:`graspstab.exact.displacement`.  A rolling fingertip's
beta follows the motion by eq (21); a sliding one settles where its spring's
energy is least along the surface, eq (17.a), found here numerically.

This module holds the one implementation of U(epsilon) (:func:`potential_energy`) and the
one solver of eq (17.a) (``_sliding_beta_fast``, on complex numbers, which
:func:`sliding_beta` and the motion of :mod:`graspstab.dynamics.mechanics` both call).
The symbols are those of :doc:`/book/notation`.
"""

from __future__ import annotations

import math

import numpy as np

from ..core.frames import FingerFrame, grasp_frames, rot
from ..core.model import Grasp
from .displacement import alpha_from_epsilon, finger_contact_displacement, finger_displacement, rolling_beta


def spring_precompression(frame: FingerFrame) -> np.ndarray:
    """delta x_fij0 = K_ij^{-1} f_ij, eq (5): how far the spring is compressed initially.

    Parameters
    ----------
    frame : FingerFrame
        Finger j of object i, from :func:`graspstab.core.frames.grasp_frames`.

    Returns
    -------
    numpy.ndarray
        Shape ``(..., 2)``, m, along the axes of Sigma_fij.
    """
    return frame.f / frame.K


def finger_energy(alpha: np.ndarray, beta, frame: FingerFrame) -> np.ndarray:
    """U_ij(alpha, beta_ij) of eq (15): the energy of finger j's spring on object i.

    Parameters
    ----------
    alpha : numpy.ndarray, shape (..., 5)
        alpha of eq (16): m, m, rad, m, m.
    beta : float or numpy.ndarray, shape (...)
        The fingertip's direction on the object's circle from its initial normal (eq 13), rad.
    frame : FingerFrame
        Finger j of object i, from :func:`graspstab.core.frames.grasp_frames`.

    Returns
    -------
    numpy.ndarray, shape (...)
        U_ij, J.
    """
    x = spring_precompression(frame) + finger_displacement(alpha, beta, frame)
    return 0.5 * np.sum(frame.K * x * x, -1)


#: Newton's method for the beta of a sliding fingertip, eq (17.a), stops after a step below this (rad);
#: it converges quadratically, so the beta it returns is then within about the square of it.  The
#: motion (:mod:`graspstab.dynamics.mechanics`) uses these; :func:`sliding_beta` stops at a relative step of 1e-15.
BETA_TOL = 1e-9
BETA_ITERATIONS = 40


def _is_scalar(x) -> bool:
    return isinstance(x, (float, int))


def _expm1i(theta):
    """exp(i theta) - 1 = (cos theta - 1) + i sin theta, without cancellation: (Rot(theta) - I) as a number."""
    if _is_scalar(theta):
        s = math.sin(0.5 * theta)
        return complex(-2.0 * s * s, math.sin(theta))
    s = np.sin(0.5 * theta)
    return -2.0 * s * s + 1j * np.sin(theta)


def _cos(x):
    return math.cos(x) if _is_scalar(x) else np.cos(x)


def _beta_curvature(pf, kp, km, ew, beta):
    """d^2U_ij/dbeta^2 = pf (pf (kp - km cos 2 beta) - Re(ew)), J/rad^2: eq (17.b) (see ``_sliding_beta_fast``)."""
    return pf * (pf * (kp - km * _cos(2.0 * beta)) - ew.real)


def _largest(x) -> float:
    return abs(x) if _is_scalar(x) else float(np.max(np.abs(x)))


def _spring_in_complex(frame: FingerFrame):
    """A fingertip's spring as complex numbers: pf, kp, km and f (see ``_sliding_beta_fast``)."""
    pf = frame.c_p_f[..., 0]  # cij p_fij = kappa~^{-1} u_1 (eq 2)
    kp = 0.5 * (frame.K[..., 0] + frame.K[..., 1])
    km = 0.5 * (frame.K[..., 0] - frame.K[..., 1])
    return pf, kp, km, frame.f[..., 0] + 1j * frame.f[..., 1]


def _spring_base(alpha: np.ndarray, frame: FingerFrame):
    """pf, kp, km and base = K_ij (delta x_fij0 + delta x_cij) of eqs (5) and (11.a), complex, N."""
    pf, kp, km, f = _spring_in_complex(frame)
    dx, _ = finger_contact_displacement(alpha, frame)
    dxc = dx[..., 0] + 1j * dx[..., 1]
    return pf, kp, km, f + kp * dxc + km * np.conjugate(dxc)


def _sliding_beta_fast(pf, kp, km, base, beta, tol=BETA_TOL, iterations=BETA_ITERATIONS):
    """Newton's method on dU_ij/dbeta = 0 (eq 17.a) from ``beta``: the motion's fast form of :func:`sliding_beta`.

    Why a second form: an integration of the motion (:mod:`graspstab.dynamics.mechanics`)
    solves eq (17.a) for each sliding fingertip at every evaluation of its right-hand side, on
    Python numbers; :func:`sliding_beta` and :func:`beta_derivatives` (the one implementation,
    on numpy arrays of plane vectors) would make the integration several times slower.  Here
    the plane vectors of Sigma_fij are complex numbers x + iy: the spring's force is
    K v = kp v + km conj(v) (kp, km = (k_x +- k_y) / 2) and eq (13) adds pf (exp(i beta) - 1)
    to delta x_cij (pf = kappa~_ij^{-1}).  With w = base + K pf (exp(i beta) - 1) the spring's
    force (base = K (delta x_fij0 + delta x_cij)) and ew = exp(-i beta) w:

        dU_ij/dbeta = pf Im(ew),   d^2U_ij/dbeta^2 = pf (pf (kp - km cos 2 beta) - Re(ew)).

    It runs on Python numbers and on numpy arrays (that broadcast), is called unwrapped (no
    argument checks per step), and stops after a step of at most ``tol`` rad (at most
    ``iterations`` steps).  tests/test_energy_and_displacement.py and tests/test_dynamics.py
    check it against :func:`sliding_beta` at random states.
    """
    scalar = _is_scalar(beta)
    sin, cos = (math.sin, math.cos) if scalar else (np.sin, np.cos)
    for _ in range(iterations):
        sh, ch = sin(0.5 * beta), cos(0.5 * beta)
        sb = 2.0 * sh * ch
        ebm1 = -2.0 * sh * sh + 1j * sb  # exp(i beta) - 1
        u = pf * ebm1
        ew = (1.0 + ebm1).conjugate() * (base + kp * u + km * u.conjugate())
        step = ew.imag / (pf * (kp - km * (1.0 - 2.0 * sb * sb)) - ew.real)  # g / h, both divided by pf
        beta = beta - step
        if (abs(step) if scalar else _largest(step)) <= tol:
            break
    return beta


def beta_derivatives(alpha: np.ndarray, beta, frame: FingerFrame):
    """dU_ij/dbeta and d^2U_ij/dbeta^2 at (alpha, beta): the quantities of eq (17).

    Exact derivatives of eqs (13) and (15) in beta, for finite alpha and beta: the reference
    that the motion's fast form (``_sliding_beta_fast``, ``_beta_curvature``) is tested against.

    Parameters
    ----------
    alpha : numpy.ndarray, shape (..., 5)
        alpha of eq (16): m, m, rad, m, m.
    beta : float or numpy.ndarray, shape (...)
        The fingertip's direction on the object's circle from its initial normal (eq 13), rad.
    frame : FingerFrame
        Finger j of object i, from :func:`graspstab.core.frames.grasp_frames`.

    Returns
    -------
    dU : numpy.ndarray, shape (...)
        dU_ij/dbeta, J/rad (0 at a sliding fingertip's beta, eq 17.a).
    d2U : numpy.ndarray, shape (...)
        d^2U_ij/dbeta^2, J/rad^2 (> 0 there is eq 17.b).
    """
    x = spring_precompression(frame) + finger_displacement(alpha, beta, frame)
    d1 = np.einsum("...ij,...j->...i", rot(beta + np.pi / 2), frame.c_p_f)  # d(13)/dbeta
    d2 = -np.einsum("...ij,...j->...i", rot(beta), frame.c_p_f)  # d^2(13)/dbeta^2
    return np.sum(frame.K * x * d1, -1), np.sum(frame.K * (d1 * d1 + x * d2), -1)


def sliding_beta(alpha: np.ndarray, frame: FingerFrame, iterations: int = 50) -> np.ndarray:
    """beta_ij of a sliding fingertip: the stationary point of U_ij near beta = 0, eq (17.a).

    Newton's method on dU_ij/dbeta (:func:`beta_derivatives`), started at beta = 0 (the initial
    configuration), to a relative step below 1e-15: the one implementation of eq (17.a).  The
    motion's fast form of it is ``_sliding_beta_fast`` (tested against this one).  It is a
    minimum, eq (17.b), exactly when condition (20) holds.

    Parameters
    ----------
    alpha : numpy.ndarray, shape (..., 5)
        alpha of eq (16): m, m, rad, m, m.
    frame : FingerFrame
        Finger j of object i, from :func:`graspstab.core.frames.grasp_frames`.
    iterations : int
        At most this many Newton steps.

    Returns
    -------
    numpy.ndarray, shape (...)
        beta_ij, rad (the batch shapes of ``alpha`` and of the grasp, broadcast).
    """
    beta = np.zeros(np.broadcast_shapes(np.shape(alpha)[:-1], frame.kappa_t.shape))
    for _ in range(iterations):
        grad, curv = beta_derivatives(alpha, beta, frame)
        step = grad / curv
        beta = beta - step
        if np.all(np.abs(step) < 1e-15 * (1 + np.abs(beta))):
            break
    return beta


def potential_energy(grasp: Grasp, eps, betas=None) -> np.ndarray:
    """U(epsilon) of eqs (14) and (36): the energy of all springs.

    The one implementation of U; the motion's fast form of it,
    :meth:`graspstab.dynamics.mechanics.System.potential_fast`, is tested against it.  Rolling
    fingers follow eq (21).  Sliding fingers take ``betas[(i, j)]`` when given, otherwise the
    beta of eq (17.a) (:func:`sliding_beta`).

    Parameters
    ----------
    grasp : Grasp
        One grasp or a batch, batch shape (...).
    eps : array_like, shape (..., n)
        epsilon of eq (16) (n = 5: m, m, rad, m, m) or of eq (28) (n = 4, with friction between
        the objects); broadcasts with the grasp's batch.
    betas : dict, optional
        {(i, j): beta_ij in rad, shape (...)} for sliding fingers, i the object (0 or 1) and j
        the finger's index on it.

    Returns
    -------
    numpy.ndarray, shape (...)
        U, J.

    >>> from graspstab.paper import example_grasp
    >>> g = example_grasp(3, kappa_co=30.0)
    >>> U0 = float(potential_energy(g, np.zeros(5)))  # 4 x f_x^2 / (2 k)
    >>> print(f"{U0:.6f} J")
    0.036000 J
    """
    alpha = alpha_from_epsilon(eps, grasp.object_friction)
    total = 0.0
    for frame in grasp_frames(grasp).fingers:
        key = (frame.obj.index, frame.j)
        if frame.finger.friction:
            beta = rolling_beta(alpha, frame)
        elif betas is not None and key in betas:
            beta = np.asarray(betas[key], float)
        else:
            beta = sliding_beta(alpha, frame)
        total = total + finger_energy(alpha, beta, frame)
    return total


from ..core.args import check_module  # noqa: E402 - after the definitions it wraps

check_module(globals())
