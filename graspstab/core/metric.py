"""A metric of the objects' motion, and the eigenvalues of the Hessian measured against it.

The Hessian is written in mixed coordinates (lengths and an angle), so its eigenvalues change with
the unit of length; the generalized problem H v = lambda M v against a metric M of the objects'
motion does not.  For each object, M adds the squared displacement of a reference point and L^2
times its squared turn.  The reference point of object i is the centroid of its contact points (the
object contact and its fingers), and L its radius of gyration: the root mean square distance of
those points from it (for an object with no finger, the radius of its circle at the object
contact).  Then lambda has the units of a stiffness (N/m); divided by the mean spring stiffness it
is a pure number, :func:`unit_free_eigenvalues`.

This is what both :mod:`graspstab.design.margin` (the unit-free margin, which re-exports these
functions) and :mod:`graspstab.dynamics.linear` (its bounds on the linear frequencies) use, so it
sits below both.
"""

from __future__ import annotations

import numpy as np

from .frames import grasp_frames
from .hessians import A, E_co, hessian
from .model import Grasp
from .stability import generalized_eigh


def reference_points(grasp: Grasp) -> list:
    """Per object, in Sigma_coi: the centroid q_i of its contact points and their radius of gyration L_i.

    Parameters
    ----------
    grasp : Grasp
        One grasp or a batch, batch shape (...).

    Returns
    -------
    list of (q, L), one per object
        q : numpy.ndarray, shape (..., 2), m: the centroid, relative to the object's contact point,
        Sigma_c axes.  L : numpy.ndarray, shape (...), m.
    """
    out, frames = [], grasp_frames(grasp)
    for obj in frames.objects:
        pts = [np.zeros(grasp.batch_shape + (2,))]  # the object contact point itself
        for fr in frames.fingers:
            if fr.obj is obj:
                pts.append(fr.co_c_c - obj.co_c_co)
        pts = np.stack(pts, -2)  # positions relative to the object contact point, Sigma_c axes
        q = pts.mean(-2)
        L = np.sqrt(np.mean(np.sum((pts - q[..., None, :]) ** 2, -1), -1))
        if pts.shape[-2] == 1:  # no finger: the radius of its circle at the object contact is its length
            L = np.broadcast_to(1.0 / np.abs(obj.kappa_co), L.shape)
        out.append((q, L))
    return out


def motion_metric(grasp: Grasp) -> np.ndarray:
    """M of the generalized problem H v = lambda M v.

    Sum over the objects of the squared displacement of q_i plus L_i^2 times
    the squared turn of object i, for the linearised motion (eq 6) of each object.

    Parameters
    ----------
    grasp : Grasp
        One grasp or a batch, batch shape (...).

    Returns
    -------
    numpy.ndarray, shape (..., n, n)
        Symmetric positive definite, n = 5 (eq 16) or 4 (eq 28); epsilon^T M epsilon is in m^2,
        so an entry is m^2 per unit of its pair of coordinates (no unit for two lengths, m / rad
        for a length and alpha_3, m^2 / rad^2 for alpha_3 twice).
    """
    n = grasp.n_coordinates
    M = np.zeros(grasp.batch_shape + (5, 5))
    for obj, (q, L) in zip(grasp_frames(grasp).objects, reference_points(grasp), strict=True):
        E = E_co(obj)
        arm = q + obj.co_c_co  # q relative to the centre of the circle at the object contact
        # displacement of q: dx_co + dzeta J arm; the turn scaled by L
        B = np.zeros(grasp.batch_shape + (3, 3))
        B[..., 0, 0] = B[..., 1, 1] = 1.0
        B[..., 0, 2], B[..., 1, 2] = -arm[..., 1], arm[..., 0]
        B[..., 2, 2] = L
        EB = E @ np.swapaxes(B, -1, -2)  # (5 x 3): alpha -> (motion of q, L turn)
        M = M + EB @ np.swapaxes(EB, -1, -2)
    return A @ M @ A.T if n == 4 else M


def stiffness_scale(grasp: Grasp) -> np.ndarray:
    """The mean of every spring's k_x and k_y: what the unit-free eigenvalues are measured in.

    Parameters
    ----------
    grasp : Grasp
        One grasp or a batch, batch shape (...).

    Returns
    -------
    numpy.ndarray, shape (...)
        N/m.
    """
    ks = [f.stiffness for _, _, f in grasp.fingers]
    return np.mean(np.stack([np.broadcast_to(k, grasp.batch_shape + (2,)) for k in ks], -2), axis=(-1, -2))


def unit_free_eigenvalues(grasp: Grasp) -> np.ndarray:
    """Eigenvalues of H v = lambda M v divided by the mean spring stiffness: pure numbers, ascending.

    They do not change with the unit of length nor with the parameterisation
    of the motion (a change of parameters changes H and M alike), and they
    have the same signs as the eigenvalues of H.

    Parameters
    ----------
    grasp : Grasp
        One grasp or a batch, batch shape (...).

    Returns
    -------
    numpy.ndarray, shape (..., n)
        Dimensionless, ascending; NaN where H is not finite (the edge of condition 20).
    """
    # M is positive definite: every object has a reference point and a length; NaN where H is not
    # finite (the edge of condition 20)
    return generalized_eigh(hessian(grasp), motion_metric(grasp)) / stiffness_scale(grasp)[..., None]


from .args import check_module  # noqa: E402 - after the definitions it wraps

check_module(globals())
