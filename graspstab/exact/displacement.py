"""Finite displacements of the frames: eqs (3), (6)-(13), (21) and (27).

The motion of the two objects is described by five parameters alpha (Figure 2
of the paper): alpha_1, alpha_2 translate Sigma_c, alpha_3 turns it, and
alpha_4, alpha_5 are arc lengths rolled or slid on object 1 and object 2.
A finger's position on its object is the angle beta_ij (Figure 3).  The
functions here are the exact rigid-body relations for *finite* alpha and
beta, not their linearisation, so that the energy of eqs (14)-(15) can be
evaluated at any displacement.

``alpha`` has shape (..., 5) and broadcasts with the batch of the grasp;
its entries are lengths (m) but alpha_3, an angle (rad).  The frame
prefixes (``co_p_c``) and the symbols are those of :doc:`/book/notation`.
"""

from __future__ import annotations

import numpy as np

from ..core.frames import FingerFrame, ObjectFrame, rot
from ..errors import UsageError


def homogeneous(R: np.ndarray, p: np.ndarray) -> np.ndarray:
    """The 3 x 3 homogeneous matrix [R p; 0 1] of eqs (1) and (3).

    Parameters
    ----------
    R : array_like
        Rotations, shape ``(..., 2, 2)``.
    p : array_like
        Translations, shape ``(..., 2)``, m (broadcast with R).

    Returns
    -------
    numpy.ndarray
        Shape ``(..., 3, 3)``, the batch shapes broadcast.

    Examples
    --------
    >>> homogeneous(np.eye(2), np.array([1.0, 2.0]))
    array([[1., 0., 1.],
           [0., 1., 2.],
           [0., 0., 1.]])
    """
    R, p = np.asarray(R, float), np.asarray(p, float)
    shape = np.broadcast_shapes(R.shape[:-2], p.shape[:-1])
    T = np.zeros(shape + (3, 3))
    T[..., :2, :2] = R
    T[..., :2, 2] = p
    T[..., 2, 2] = 1.0
    return T


def alpha_from_epsilon(eps: np.ndarray, object_friction: bool) -> np.ndarray:
    """alpha of eq (16) from the independent parameters epsilon.

    Without friction between the objects epsilon = alpha (eq 16).  With
    friction the objects roll on each other, alpha_5 = -alpha_4 (eq 27), and
    epsilon = [alpha_1 .. alpha_4] (eq 28).

    Parameters
    ----------
    eps : numpy.ndarray
        epsilon, shape ``(..., 5)`` (eq 16) or ``(..., 4)`` (eq 28):
        m, m, rad, m (, m); another length is a UsageError.
    object_friction : bool
        Friction between the objects (they roll): eps has 4 entries.

    Returns
    -------
    numpy.ndarray
        alpha, shape ``(..., 5)``, same units.

    Examples
    --------
    >>> alpha_from_epsilon(np.array([1.0, 2.0, 3.0, 4.0]), True)
    array([ 1.,  2.,  3.,  4., -4.])
    """
    eps = np.asarray(eps, float)
    if object_friction:
        if eps.shape[-1] != 4:
            raise UsageError("eps", f"epsilon of eq (28) has 4 components (got {eps.shape[-1]})")
        return np.concatenate([eps, -eps[..., 3:4]], -1)  # eq (27)
    if eps.shape[-1] != 5:
        raise UsageError("eps", f"epsilon of eq (16) has 5 components (got {eps.shape[-1]})")
    return eps


def object_contact_displacement(alpha: np.ndarray, obj: ObjectFrame):
    """delta x_coi (6.a) and delta zeta_coi (6.b): Sigma_coi of object ``obj`` after the motion alpha.

    The centre of object i's circle moves with the rigid motion (alpha_1,
    alpha_2, alpha_3) about the contact point; on top of that the object turns
    about that centre by kappa_coi alpha_4 (object 1) or kappa_coi alpha_5
    (object 2).

    Parameters
    ----------
    alpha : numpy.ndarray
        alpha of eq (16), shape ``(..., 5)``: m, m, rad, m, m
        (broadcast with the frame's batch).
    obj : ObjectFrame
        Object i's frame (:func:`~graspstab.core.frames.object_frame`).

    Returns
    -------
    tuple of numpy.ndarray
        ``(dx, dzeta)``: dx, shape ``(..., 2)``, m, in the initial
        Sigma_coi; dzeta, shape ``(...)``, rad.
    """
    alpha = np.asarray(alpha, float)
    a3 = alpha[..., 2]
    dx = alpha[..., :2] - np.einsum("...ij,...j->...i", rot(a3) - np.eye(2), obj.co_c_co)  # (6.a)
    g = obj.gamma
    arc = (1 + g) / 2 * alpha[..., 3] + (1 - g) / 2 * alpha[..., 4]
    dzeta = a3 + obj.kappa_co * arc  # (6.b)
    return dx, dzeta


def object_transform(alpha: np.ndarray, obj: ObjectFrame) -> np.ndarray:
    """oi T_oi'(delta X_oi) of eq (8): the motion of object ``obj`` in its own frame, 3 x 3.

    From eq (8) with oi'T_coi' = oi T_coi (assumption 1):
    oi T_oi' = {oi T_coi} {coi T_coi'(delta X_coi)} {oi T_coi}^{-1}.

    Parameters
    ----------
    alpha : numpy.ndarray
        alpha of eq (16), shape ``(..., 5)``: m, m, rad, m, m
        (broadcast with the frame's batch).
    obj : ObjectFrame
        Object i's frame (:func:`~graspstab.core.frames.object_frame`).

    Returns
    -------
    numpy.ndarray
        Shape ``(..., 3, 3)``; its translation column in m, in Sigma_oi.
    """
    dx_co, dzeta = object_contact_displacement(alpha, obj)
    T_o_co = homogeneous(obj.o_R_co, obj.o_p_co)
    return T_o_co @ homogeneous(rot(dzeta), dx_co) @ np.linalg.inv(T_o_co)


def finger_contact_displacement(alpha: np.ndarray, frame: FingerFrame):
    """delta x_cij (11.a) and delta zeta_cij (11.b): Sigma_cij after the motion alpha.

    dx is in the initial Sigma_cij.  Eq (11) is eq (10) multiplied out; see
    :func:`finger_contact_transform` for the product itself.

    Parameters
    ----------
    alpha : numpy.ndarray
        alpha of eq (16), shape ``(..., 5)``: m, m, rad, m, m
        (broadcast with the frame's batch).
    frame : FingerFrame
        Finger j on object i (:func:`~graspstab.core.frames.finger_frame`).

    Returns
    -------
    tuple of numpy.ndarray
        ``(dx, dzeta)``: dx, shape ``(..., 2)``, m, in the initial
        Sigma_cij; dzeta, shape ``(...)``, rad (the object's turn,
        that of Sigma_coi).
    """
    dx_co, dzeta = object_contact_displacement(alpha, frame.obj)
    moved = dx_co + np.einsum("...ij,...j->...i", rot(dzeta) - np.eye(2), frame.co_p_c)
    dx = np.einsum("...ji,...j->...i", frame.co_R_c, moved)  # (11.a): R^T [...]
    return dx, dzeta  # (11.b)


def finger_contact_transform(alpha: np.ndarray, frame: FingerFrame) -> np.ndarray:
    """cij T_cij'(delta X_cij) as the product of eq (10), a 3 x 3 matrix.

    Sigma_cij and Sigma_coi are fixed on the same rigid object (assumption 1),
    so cij'T_coi' = cijT_coi.

    Parameters
    ----------
    alpha : numpy.ndarray
        alpha of eq (16), shape ``(..., 5)``: m, m, rad, m, m
        (broadcast with the frame's batch).
    frame : FingerFrame
        Finger j on object i (:func:`~graspstab.core.frames.finger_frame`).

    Returns
    -------
    numpy.ndarray
        Shape ``(..., 3, 3)``; its translation column in m, in the
        initial Sigma_cij.
    """
    dx_co, dzeta = object_contact_displacement(alpha, frame.obj)
    T_co_c = homogeneous(frame.co_R_c, frame.co_p_c)  # coi T_cij
    T_c_co = np.linalg.inv(T_co_c)  # cij T_coi
    T_move = homogeneous(rot(dzeta), dx_co)  # coi T_coi'(delta X_coi), eq (3)
    return T_c_co @ T_move @ T_co_c  # eq (10): {cij T_coi}{coi T_coi'}{cij' T_coi'}^{-1}


def rolling_beta(alpha: np.ndarray, frame: FingerFrame) -> np.ndarray:
    """beta_ij of a rolling fingertip, eq (21): beta = kappa~ kappa_cij^{-1} delta zeta_coi.

    The fingertip does not turn (assumption 6) and does not slip, so the arcs
    it rolls on the object and on itself are equal; the relation is exact for
    finite turns.

    Parameters
    ----------
    alpha : numpy.ndarray
        alpha of eq (16), shape ``(..., 5)``: m, m, rad, m, m
        (broadcast with the frame's batch).
    frame : FingerFrame
        Finger j on object i (:func:`~graspstab.core.frames.finger_frame`).

    Returns
    -------
    numpy.ndarray
        beta_ij, shape ``(...)``, rad.
    """
    _, dzeta = object_contact_displacement(alpha, frame.obj)
    return frame.kappa_t / frame.kappa_c * dzeta


def finger_displacement(alpha: np.ndarray, beta, frame: FingerFrame) -> np.ndarray:
    """delta x_fij(alpha, beta) of eq (13), in Sigma_fij (parallel to the initial Sigma_cij).

    The fingertip's centre stays at distance kappa~^{-1} from the centre of
    the object's circle, in the direction beta (measured from the initial
    normal), and the fingertip does not turn (assumption 6).

    Parameters
    ----------
    alpha : numpy.ndarray
        alpha of eq (16), shape ``(..., 5)``: m, m, rad, m, m
        (broadcast with the frame's batch).
    beta : float or numpy.ndarray
        beta_ij, shape ``(...)``, rad: where the new contact sits on
        the fingertip (:func:`rolling_beta` for a rolling one).
    frame : FingerFrame
        Finger j on object i (:func:`~graspstab.core.frames.finger_frame`).

    Returns
    -------
    numpy.ndarray
        delta x_fij, shape ``(..., 2)``, m, in Sigma_fij.
    """
    dx_c, _ = finger_contact_displacement(alpha, frame)
    return dx_c + np.einsum("...ij,...j->...i", rot(beta) - np.eye(2), frame.c_p_f)


from ..core.args import check_module  # noqa: E402 - after the definitions it wraps

check_module(globals())
