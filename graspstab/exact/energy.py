"""Potential energy of the fingers' springs: eqs (5), (14), (15), (17) and (36).

The energy is evaluated exactly, at finite displacements, from the finite
rigid-body relations of :mod:`graspstab.exact.displacement`.  A rolling fingertip's
beta follows the motion by eq (21); a sliding one settles where its spring's
energy is least along the surface, eq (17.a), found here numerically.
"""

from __future__ import annotations

import numpy as np

from ..core.frames import FingerFrame, grasp_frames, rot
from ..core.model import Grasp
from .displacement import alpha_from_epsilon, finger_displacement, rolling_beta


def spring_precompression(frame: FingerFrame) -> np.ndarray:
    """delta x_fij0 = K_ij^{-1} f_ij, eq (5): how far the spring is compressed initially."""
    return frame.f / frame.K


def finger_energy(alpha: np.ndarray, beta, frame: FingerFrame) -> np.ndarray:
    """U_ij(alpha, beta_ij) of eq (15), J."""
    x = spring_precompression(frame) + finger_displacement(alpha, beta, frame)
    return 0.5 * np.sum(frame.K * x * x, -1)


def beta_derivatives(alpha: np.ndarray, beta, frame: FingerFrame):
    """dU_ij/dbeta and d^2U_ij/dbeta^2 at (alpha, beta): the quantities of eq (17).

    Exact derivatives of eqs (13) and (15) in beta, for finite alpha and beta.
    """
    x = spring_precompression(frame) + finger_displacement(alpha, beta, frame)
    d1 = np.einsum("...ij,...j->...i", rot(beta + np.pi / 2), frame.c_p_f)  # d(13)/dbeta
    d2 = -np.einsum("...ij,...j->...i", rot(beta), frame.c_p_f)  # d^2(13)/dbeta^2
    return np.sum(frame.K * x * d1, -1), np.sum(frame.K * (d1 * d1 + x * d2), -1)


def sliding_beta(alpha: np.ndarray, frame: FingerFrame, iterations: int = 50) -> np.ndarray:
    """beta_ij of a sliding fingertip: the stationary point of U_ij near beta = 0, eq (17.a).

    Newton's method on dU_ij/dbeta (:func:`beta_derivatives`), started at
    beta = 0 (the initial configuration).  It is a minimum, eq (17.b),
    exactly when condition (20) holds.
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
    """U(epsilon) of eqs (14) and (36): the energy of all springs, J.

    ``eps`` is epsilon of eq (16) (5 components) or of eq (28) (4, with
    friction between the objects), shape (..., n).  Rolling fingers follow
    eq (21).  Sliding fingers take ``betas[(i, j)]`` when given (i the object
    0/1, j the finger's index on it), otherwise the beta of eq (17.a).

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
