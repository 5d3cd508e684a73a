"""Frames from contact position, normal and curvature: eqs (1), (2), (4), (7), (12).

Each contact is replaced by its circle of curvature.  The frame Sigma_coi sits
at the centre of object i's circle at the contact between the objects, and
Sigma_cij at the centre of its circle at finger j; Sigma_fij sits at the
centre of the fingertip's circle.  Everything the Hessians need is expressed
in Sigma_coi, which is parallel to Sigma_c for both objects (the factor
gamma_i of eq (2) turns object 2's frame by pi so that both x axes point from
object 1 to object 2).

All functions take numpy arrays with the batch on the leading axes; vectors
carry their two components on the last axis, rotations their 2 x 2 on the
last two.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from .model import Finger, Grasp

#: gamma_i of eq (2), for object 1 and object 2.
GAMMA = (1.0, -1.0)
#: u_1 and u_2 of eq (2).
U1 = np.array([1.0, 0.0])
U2 = np.array([0.0, 1.0])


def rot(angle) -> np.ndarray:
    """Rot(angle) of eq (4), shape (..., 2, 2).

    >>> rot(np.pi / 2).round(12)
    array([[ 0., -1.],
           [ 1.,  0.]])
    """
    c, s = np.cos(angle), np.sin(angle)
    return np.stack([np.stack([c, -s], -1), np.stack([s, c], -1)], -2)


def tangent(n: np.ndarray) -> np.ndarray:
    """t = Rot(pi/2) n of eq (2).

    >>> tangent(np.array([1.0, 0.0]))
    array([-0.,  1.])
    """
    return np.stack([-n[..., 1], n[..., 0]], -1)


def cross_row(p: np.ndarray) -> np.ndarray:
    """The row [p x] = [-p_y, p_x] of eq (19), so that [p x] q = p_x q_y - p_y q_x.

    >>> cross_row(np.array([2.0, 3.0]))
    array([-3.,  2.])
    """
    return np.stack([-p[..., 1], p[..., 0]], -1)


def contact_rotation(n: np.ndarray, gamma: float = 1.0) -> np.ndarray:
    """oi R_cij = [n, t] and oi R_coi = gamma_i [n, t] of eq (2), shape (..., 2, 2)."""
    return gamma * np.stack([n, tangent(n)], -1)


def curvature_centre(c: np.ndarray, n: np.ndarray, kappa) -> np.ndarray:
    """oi p = oi c - kappa^{-1} oi n of eq (2): the centre of the circle of curvature.

    >>> curvature_centre(np.array([0.02, 0.0]), np.array([1.0, 0.0]), 50.0)
    array([0., 0.])
    """
    return c - n / np.asarray(kappa)[..., None]


def kappa_tilde(kappa_c, kappa_f):
    """kappa~ of eq (2): 1/kappa~ = 1/kappa_c + 1/kappa_f.

    kappa~^{-1} is the distance between the centres of the object's and the
    fingertip's circles (negative when the object is concave there).

    >>> kappa_tilde(50.0, 200.0)
    40.0
    """
    return kappa_c * kappa_f / (kappa_c + kappa_f)  # 0 when one surface is flat


def c_co_in_co(kappa_co, gamma: float) -> np.ndarray:
    """coi c_coi = gamma_i kappa_coi^{-1} u_1 of eq (7): the contact point seen from Sigma_coi."""
    return (gamma / np.asarray(kappa_co))[..., None] * U1


def _matvec(R: np.ndarray, v: np.ndarray) -> np.ndarray:
    """R v for stacks of 2 x 2 matrices and 2-vectors, written out (faster than einsum for 2 x 2)."""
    return np.stack([R[..., 0, 0] * v[..., 0] + R[..., 0, 1] * v[..., 1],
                     R[..., 1, 0] * v[..., 0] + R[..., 1, 1] * v[..., 1]], -1)


class FingerFrame(NamedTuple):
    """Everything eqs (6)-(30) need of finger j on object i, in Sigma_coi."""

    gamma: float  # gamma_i of eq (2)
    R_co: np.ndarray  # oi R_coi of eq (2), (..., 2, 2)
    p_co: np.ndarray  # oi p_coi of eq (2): centre of object i's circle at the object contact, (..., 2), m
    R_c_o: np.ndarray  # oi R_cij of eq (2), (..., 2, 2)
    p_c_o: np.ndarray  # oi p_cij of eq (2): centre of the object's circle at finger j, (..., 2), m
    kappa_co: np.ndarray  # kappa_coi, (...), 1/m
    c_co: np.ndarray  # coi c_coi of eq (7), (..., 2), m
    c_c: np.ndarray  # coi c_cij: finger j's contact point in Sigma_coi, (..., 2), m
    R_c: np.ndarray  # coi R_cij = (oi R_coi)^T oi R_cij, (..., 2, 2)
    p_c: np.ndarray  # coi p_cij of eq (12), (..., 2), m (infinite where the object is flat there)
    kappa_c: np.ndarray  # kappa_cij, (...), 1/m
    kappa_f: np.ndarray  # kappa_fij, (...), 1/m
    kappa_t: np.ndarray  # kappa~_ij of eq (2), (...), 1/m (0 where one surface is flat)
    kappa_sum: np.ndarray  # kappa_cij + kappa_fij, (...), 1/m (> 0 for a feasible contact)
    p_f: np.ndarray  # cij p_fij = kappa~^{-1} u_1 of eq (2), (..., 2), m (infinite where a surface is flat)
    K: np.ndarray  # [k_xij, k_yij], (..., 2), N/m
    f: np.ndarray  # f_ij in Sigma_fij, (..., 2), N
    f_co: np.ndarray  # coi f_ij = coi R_cij f_ij of eq (19), (..., 2), N


def finger_frame(grasp: Grasp, i: int, finger: Finger) -> FingerFrame:
    """The frames of eqs (1), (2), (7) and (12) for a finger on object i (0 or 1)."""
    contact = grasp.objects[i].contact
    gamma = GAMMA[i]
    R_co = contact_rotation(contact.normal, gamma)
    p_co = curvature_centre(contact.position, contact.normal, contact.curvature)
    R_c_o = contact_rotation(finger.normal)
    with np.errstate(divide="ignore", invalid="ignore"):  # a flat face has its centre at infinity
        p_c_o = curvature_centre(finger.position, finger.normal, finger.curvature)
    R_co_T = np.swapaxes(R_co, -1, -2)
    R_c = _matvec(R_co_T[..., None, :, :], np.swapaxes(R_c_o, -1, -2)).swapaxes(-1, -2)  # R_co^T R_c_o
    with np.errstate(invalid="ignore"):
        p_c = _matvec(R_co_T, p_c_o - p_co)  # eq (12)
    c_c = _matvec(R_co_T, finger.position - p_co)
    kt = kappa_tilde(finger.curvature, finger.finger_curvature)
    f_co = _matvec(R_c, finger.force)
    with np.errstate(divide="ignore", invalid="ignore"):  # a flat surface: the tip's centre is at infinity
        p_f = (1.0 / kt)[..., None] * U1
    frame = FingerFrame(
        gamma=gamma, R_co=R_co, p_co=p_co, R_c_o=R_c_o, p_c_o=p_c_o, kappa_co=contact.curvature,
        c_co=c_co_in_co(contact.curvature, gamma), c_c=c_c, R_c=R_c, p_c=p_c, kappa_c=finger.curvature,
        kappa_f=finger.finger_curvature,
        kappa_t=kt, kappa_sum=finger.curvature + finger.finger_curvature, p_f=p_f, K=finger.stiffness,
        f=finger.force, f_co=f_co)
    # Every array to the grasp's whole batch shape (plus its own trailing axes): the Hessians hold
    # their small matrices with the batch last, where arrays of fewer batch axes would misalign.
    batch = grasp.batch_shape
    trailing = {"R_co": 2, "p_co": 1, "R_c_o": 2, "p_c_o": 1, "c_co": 1, "c_c": 1, "R_c": 2, "p_c": 1,
                "p_f": 1, "K": 1, "f": 1, "f_co": 1}
    return frame._replace(**{
        name: np.broadcast_to(value, batch + np.shape(value)[np.ndim(value) - trailing.get(name, 0):])
        for name, value in frame._asdict().items() if name != "gamma"})
