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
last two.  The frame prefixes of the names (``o_R_co``, ``co_c_c``, ...)
and the symbols are explained on the notation page, :doc:`/book/notation`.
"""

from __future__ import annotations

import weakref
from typing import NamedTuple

import numpy as np

from ..errors import UsageError
from .model import Contact, Finger, Grasp

#: gamma_i of eq (2), for object 1 and object 2.
GAMMA = (1.0, -1.0)
#: u_1 and u_2 of eq (2).
U1 = np.array([1.0, 0.0])
U2 = np.array([0.0, 1.0])


def rot(angle) -> np.ndarray:
    """Rot(angle) of eq (4): the rotation by ``angle``.

    Parameters
    ----------
    angle : float or numpy.ndarray
        Of any shape ``(...)``, rad.

    Returns
    -------
    numpy.ndarray
        Shape ``(..., 2, 2)``: ``[[cos, -sin], [sin, cos]]``.

    Examples
    --------
    >>> rot(np.pi / 2).round(12)
    array([[ 0., -1.],
           [ 1.,  0.]])
    """
    c, s = np.cos(angle), np.sin(angle)
    return np.stack([np.stack([c, -s], -1), np.stack([s, c], -1)], -2)


def tangent(n: np.ndarray) -> np.ndarray:
    """t = Rot(pi/2) n of eq (2): the tangent, n turned a quarter turn.

    Parameters
    ----------
    n : numpy.ndarray
        Normals, shape ``(..., 2)`` (unit vectors; any vector is
        turned).

    Returns
    -------
    numpy.ndarray
        Shape ``(..., 2)``: ``[-n_y, n_x]``.

    Examples
    --------
    >>> tangent(np.array([1.0, 0.0]))
    array([-0.,  1.])
    """
    return np.stack([-n[..., 1], n[..., 0]], -1)


def contact_rotation(n: np.ndarray, gamma: float = 1.0) -> np.ndarray:
    """oi R_cij = [n, t] and oi R_coi = gamma_i [n, t] of eq (2).

    Parameters
    ----------
    n : numpy.ndarray
        The outward unit normal in Sigma_oi, shape ``(..., 2)``.
    gamma : float
        1 for oi R_cij and object 1's oi R_coi, -1 for object 2's
        (gamma_i of eq 2).

    Returns
    -------
    numpy.ndarray
        Shape ``(..., 2, 2)``, the columns gamma n and gamma t.
    """
    return gamma * np.stack([n, tangent(n)], -1)


def curvature_centre(c: np.ndarray, n: np.ndarray, kappa) -> np.ndarray:
    """oi p = oi c - kappa^{-1} oi n of eq (2): the centre of the circle of curvature.

    Parameters
    ----------
    c : numpy.ndarray
        The contact point in Sigma_oi, shape ``(..., 2)``, m.
    n : numpy.ndarray
        The outward unit normal there, shape ``(..., 2)``.
    kappa : float or numpy.ndarray
        The curvature there, shape ``(...)``, 1/m (negative where
        concave; 0, a flat face, gives inf along the normal and NaN where a
        normal component is 0).

    Returns
    -------
    numpy.ndarray
        Shape ``(..., 2)``, m, in Sigma_oi.

    Examples
    --------
    >>> curvature_centre(np.array([0.02, 0.0]), np.array([1.0, 0.0]), 50.0)
    array([0., 0.])
    """
    return c - n / np.asarray(kappa)[..., None]


def kappa_tilde(kappa_c, kappa_f):
    """kappa~ of eq (2): 1/kappa~ = 1/kappa_c + 1/kappa_f.

    kappa~^{-1} is the distance between the centres of the object's and the
    fingertip's circles (negative when the object is concave there).

    Parameters
    ----------
    kappa_c : float or numpy.ndarray
        kappa_cij, the object's curvature at the finger, 1/m.
    kappa_f : float or numpy.ndarray
        kappa_fij, the fingertip's curvature, 1/m (broadcast with
        kappa_c).

    Returns
    -------
    float or numpy.ndarray
        kappa~_ij, 1/m, of the broadcast shape; 0 when one surface is
        flat.

    Examples
    --------
    >>> kappa_tilde(50.0, 200.0)
    40.0
    """
    return kappa_c * kappa_f / (kappa_c + kappa_f)  # 0 when one surface is flat


def c_co_in_co(kappa_co, gamma: float) -> np.ndarray:
    """coi c_coi = gamma_i kappa_coi^{-1} u_1 of eq (7): the contact point seen from Sigma_coi.

    Parameters
    ----------
    kappa_co : float or numpy.ndarray
        kappa_coi, object i's curvature at the contact between the
        objects, shape ``(...)``, 1/m.
    gamma : float
        gamma_i of eq (2): 1 (object 1) or -1 (object 2).

    Returns
    -------
    numpy.ndarray
        Shape ``(..., 2)``, m, in Sigma_coi.
    """
    return (gamma / np.asarray(kappa_co))[..., None] * U1


def _matvec(R: np.ndarray, v: np.ndarray) -> np.ndarray:
    """R v for stacks of 2 x 2 matrices and 2-vectors, written out (faster than einsum for 2 x 2)."""
    return np.stack([R[..., 0, 0] * v[..., 0] + R[..., 0, 1] * v[..., 1],
                     R[..., 1, 0] * v[..., 0] + R[..., 1, 1] * v[..., 1]], -1)


class ObjectFrame(NamedTuple):
    """What eqs (6)-(30) need of object i itself: its frame Sigma_coi at the contact between the objects.

    Names follow the paper: a left superscript becomes a prefix naming the frame a
    quantity is written in (``o_R_co`` is oi R_coi, ``co_c_co`` is coi c_coi).
    """

    index: int  # i - 1: 0 for object 1, 1 for object 2
    gamma: float  # gamma_i of eq (2)
    o_R_co: np.ndarray  # oi R_coi of eq (2), (..., 2, 2)
    o_p_co: np.ndarray  # oi p_coi of eq (2): centre of object i's circle at the object contact, (..., 2), m
    kappa_co: np.ndarray  # kappa_coi, (...), 1/m
    co_c_co: np.ndarray  # coi c_coi of eq (7): the contact point between the objects, (..., 2), m
    contact: Contact  # the record it was computed from

    def point_in_c(self, x) -> np.ndarray:
        """Points given in Sigma_oi, in Sigma_c: R_coi^T (x - p_coi) - c_coi (eqs 2, 7).

        Sigma_coi is parallel to Sigma_c, and its origin is at -coi c_coi
        from the contact point.

        Parameters
        ----------
        x : array_like
            Points in Sigma_oi, shape ``(..., 2)``, m (broadcast with
            the frame's batch).

        Returns
        -------
        numpy.ndarray
            The same points in Sigma_c, shape ``(..., 2)``, m.
        """
        return _matvec(np.swapaxes(self.o_R_co, -1, -2), np.asarray(x, float) - self.o_p_co) - self.co_c_co

    def direction_in_c(self, d) -> np.ndarray:
        """Directions given in Sigma_oi, in Sigma_c: R_coi^T d.

        Parameters
        ----------
        d : array_like
            Vectors in Sigma_oi, shape ``(..., 2)`` (any unit).

        Returns
        -------
        numpy.ndarray
            The same vectors in Sigma_c, shape ``(..., 2)``, same unit.
        """
        return _matvec(np.swapaxes(self.o_R_co, -1, -2), np.asarray(d, float))


class FingerFrame(NamedTuple):
    """Everything eqs (6)-(30) need of finger j on object i; ``obj`` is the frame of its object.

    The prefix names the frame a vector is written in, as the paper's left superscript:
    ``o_`` Sigma_oi, ``co_`` Sigma_coi, ``c_`` Sigma_cij; ``f`` and ``K`` are in Sigma_fij.
    """

    obj: ObjectFrame  # the object it holds
    j: int  # its index among the object's fingers
    o_R_c: np.ndarray  # oi R_cij of eq (2), (..., 2, 2)
    o_p_c: np.ndarray  # oi p_cij of eq (2): centre of the object's circle at finger j, (..., 2), m
    co_c_c: np.ndarray  # coi c_cij: finger j's contact point, (..., 2), m
    co_R_c: np.ndarray  # coi R_cij = (oi R_coi)^T oi R_cij, (..., 2, 2)
    co_p_c: np.ndarray  # coi p_cij of eq (12), (..., 2), m (not finite, inf or NaN, where the object is flat there)
    kappa_c: np.ndarray  # kappa_cij, (...), 1/m
    kappa_f: np.ndarray  # kappa_fij, (...), 1/m
    kappa_t: np.ndarray  # kappa~_ij of eq (2), (...), 1/m (0 where one surface is flat)
    kappa_sum: np.ndarray  # kappa_cij + kappa_fij, (...), 1/m (> 0 for a feasible contact)
    c_p_f: np.ndarray  # cij p_fij = kappa~^{-1} u_1 of eq (2), (..., 2), m ([inf, NaN] where a surface is flat)
    K: np.ndarray  # [k_xij, k_yij], (..., 2), N/m
    f: np.ndarray  # f_ij in Sigma_fij, (..., 2), N
    co_f: np.ndarray  # coi f_ij = coi R_cij f_ij of eq (19), (..., 2), N
    finger: Finger  # the record it was computed from


class GraspFrames(NamedTuple):
    """Every frame of a grasp, computed once: the two objects' and each finger's, in grasp.fingers order."""

    objects: tuple[ObjectFrame, ObjectFrame]
    fingers: tuple[FingerFrame, ...]


def _to_batch(value: np.ndarray, batch: tuple, trailing: int) -> np.ndarray:
    """A view of value with the grasp's whole batch shape (plus its own trailing axes)."""
    value = np.asarray(value)
    return np.broadcast_to(value, batch + value.shape[value.ndim - trailing:])


def _object_frame(grasp: Grasp, i: int) -> ObjectFrame:
    contact, gamma, batch = grasp.objects[i].contact, GAMMA[i], grasp.batch_shape
    return ObjectFrame(
        index=i, gamma=gamma,
        o_R_co=_to_batch(contact_rotation(contact.normal, gamma), batch, 2),
        o_p_co=_to_batch(curvature_centre(contact.position, contact.normal, contact.curvature), batch, 1),
        kappa_co=_to_batch(contact.curvature, batch, 0),
        co_c_co=_to_batch(c_co_in_co(contact.curvature, gamma), batch, 1), contact=contact)


def _finger_frame(grasp: Grasp, obj: ObjectFrame, j: int) -> FingerFrame:
    finger, batch = grasp.objects[obj.index].fingers[j], grasp.batch_shape
    R_c_o = contact_rotation(finger.normal)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):  # a flat face: its centre at infinity
        p_c_o = curvature_centre(finger.position, finger.normal, finger.curvature)
    R_co_T = np.swapaxes(obj.o_R_co, -1, -2)
    R_c = _matvec(R_co_T[..., None, :, :], np.swapaxes(R_c_o, -1, -2)).swapaxes(-1, -2)  # R_co^T R_c_o
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):  # a flat surface: the tip at infinity
        p_c = _matvec(R_co_T, p_c_o - obj.o_p_co)  # eq (12)
        kt = kappa_tilde(finger.curvature, finger.finger_curvature)
        p_f = (1.0 / kt)[..., None] * U1
    # Every array to the grasp's whole batch shape: the Hessians hold their small matrices with the
    # batch last, where arrays of fewer batch axes would misalign.
    return FingerFrame(
        obj=obj, j=j, o_R_c=_to_batch(R_c_o, batch, 2), o_p_c=_to_batch(p_c_o, batch, 1),
        co_c_c=_to_batch(_matvec(R_co_T, finger.position - obj.o_p_co), batch, 1),
        co_R_c=_to_batch(R_c, batch, 2), co_p_c=_to_batch(p_c, batch, 1),
        kappa_c=_to_batch(finger.curvature, batch, 0), kappa_f=_to_batch(finger.finger_curvature, batch, 0),
        kappa_t=_to_batch(kt, batch, 0), kappa_sum=_to_batch(finger.curvature + finger.finger_curvature, batch, 0),
        c_p_f=_to_batch(p_f, batch, 1), K=_to_batch(finger.stiffness, batch, 1), f=_to_batch(finger.force, batch, 1),
        co_f=_to_batch(_matvec(R_c, finger.force), batch, 1), finger=finger)


_FRAMES: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()


def grasp_frames(grasp: Grasp) -> GraspFrames:
    """The frames of eqs (1), (2), (7) and (12) for every object and finger of a grasp, computed once.

    The result is kept with the grasp (a Grasp never changes), so every
    stage of the analysis of one grasp shares the same frames.

    Parameters
    ----------
    grasp : Grasp
        A grasp or a batch of them, of shape ``b``.

    Returns
    -------
    GraspFrames
        ``objects``: the two :class:`ObjectFrame`; ``fingers``: a
        :class:`FingerFrame` for each finger, in ``grasp.fingers``
        order; every array of batch shape ``b`` (plus its own
        trailing axes).

    Examples
    --------
    Finger 23 of the example touches object 2 at r [cos phi, sin phi] =
    [0.01, 0.01732] m in Sigma_o2; Sigma_co2 is parallel to it, 1/kappa_co - r
    = 0.01333 m to its right, so there the contact point is at [-0.00333, 0.01732] m:

    >>> from graspstab.paper import example_grasp
    >>> frames = grasp_frames(example_grasp(2, 30.0))
    >>> f23 = frames.fingers[2]
    >>> len(frames.fingers), f23.obj.index, f23.co_c_c.round(5).tolist()
    (4, 1, [-0.00333, 0.01732])
    """
    frames = _FRAMES.get(grasp)
    if frames is None:
        objects = (_object_frame(grasp, 0), _object_frame(grasp, 1))
        fingers = tuple(_finger_frame(grasp, objects[i], j) for i, j, _ in grasp.fingers)
        frames = _FRAMES[grasp] = GraspFrames(objects, fingers)
    return frames


def object_frame(grasp: Grasp, i: int) -> ObjectFrame:
    """The frame of object i (0 or 1): Sigma_coi of eqs (2) and (7).

    Parameters
    ----------
    grasp : Grasp
        A grasp or a batch of them, of shape ``b``.
    i : int
        0 for object 1, 1 for object 2 (else UsageError).

    Returns
    -------
    ObjectFrame
        Its arrays of batch shape ``b`` (plus their trailing axes).
    """
    if i not in (0, 1):
        raise UsageError("i", f"an object index is 0 or 1 (got {i!r})")
    return grasp_frames(grasp).objects[i]


def finger_frame(grasp: Grasp, i: int, finger: Finger) -> FingerFrame:
    """The frames of eqs (1), (2), (7) and (12) for ``finger``, one of object i's fingers.

    Parameters
    ----------
    grasp : Grasp
        A grasp or a batch of them, of shape ``b``.
    i : int
        0 for object 1, 1 for object 2 (else UsageError).
    finger : Finger
        The record itself (compared by identity), one of
        ``grasp.objects[i].fingers``; UsageError when it is not.

    Returns
    -------
    FingerFrame
        Its arrays of batch shape ``b`` (plus their trailing axes).
    """
    if i not in (0, 1):
        raise UsageError("i", f"an object index is 0 or 1 (got {i!r})")
    held = [(k, oi, j) for k, (oi, j, f) in enumerate(grasp.fingers) if f is finger]
    for k, oi, _ in held:  # one Finger record may stand on both objects: the one of object i
        if oi == i:
            return grasp_frames(grasp).fingers[k]
    if held:
        _, oi, j = held[0]
        raise UsageError("finger", f"{grasp.finger_label(oi, j)} holds objects[{oi}], not objects[{i}]")
    raise UsageError("finger", f"not one of the fingers of this grasp's objects[{i}]")


from .args import check_module  # noqa: E402 - after the definitions it wraps

check_module(globals())
