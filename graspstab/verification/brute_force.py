"""An independent Hessian: symbolic derivatives of the exact spring energy.

This module shares no formula with eqs (18)-(30) nor with the frame algebra
of eqs (2), (7)-(12) that they are built on.  It places both objects in one
world frame Sigma_c (origin at the contact point, x axis along object 1's
outward normal), moves them by finite homogeneous transforms, measures each
spring's compression, and lets sympy differentiate the energy:

1. Object i's motion, for finite alpha: a turn s_i = kappa_coi alpha_4
   (object 1) or kappa_coi alpha_5 (object 2) about the centre of its circle
   of curvature at the object contact, then the turn alpha_3 about the contact
   point and the shift (alpha_1, alpha_2): the parameters of the paper's
   Figure 2 and eq (6).
2. Finger ij's centre after the motion: on the circle of radius
   1/kappa_cij + 1/kappa_fij about the moved centre of the object's circle of
   curvature at the finger, in the direction beta_ij measured from the
   initial normal (the fingertip does not turn, assumption 6).  A flat
   contact is modelled directly, as a line, not as a circle: on a flat face
   the fingertip's centre stays one tip radius from the moved face, at an
   arc q along it; a flat fingertip is a pad whose normal stays fixed,
   tangent to the moved circle of the object, shifted by q along itself
   (:data:`MODELS`).
3. Its spring energy, 1/2 (x0 + d)^T K (x0 + d) with x0 = K^{-1} f and d the
   centre's displacement in the finger frame [n, t].
4. Gradient and Hessian in (alpha_1 .. alpha_5, q) at zero (q, in m, the
   arc or shift of :data:`MODELS`; for circles beta_ij follows from it):
   exact derivatives by sympy of the expression of steps 1-3 (``lambdify``).
5. Constraints, applied to those numbers: a rolling fingertip has
   beta = kappa_f / (kappa_c + kappa_f) x (its object's turn), the no-slip
   condition (equal arcs on both circles; the same relation as eq (21),
   written here from the arcs; :func:`rolling_ratio` for the flat models);
   a sliding fingertip's q is eliminated
   as the energy minimum, i.e. by the Schur complement
   H_aa - H_ab H_bb^{-1} H_ba; with friction between the objects,
   alpha_5 = -alpha_4 (eq 27).

The result is the Hessian of U(epsilon) (and its gradient) that the closed
forms must reproduce.  The symbols are those of :doc:`/book/notation`.
sympy comes with the extra ``graspstab[verify]``.
"""

from __future__ import annotations

from functools import cache
from typing import NamedTuple

import numpy as np

from ..core.model import Grasp
from ..errors import UsageError

MOTION = ("a1", "a2", "a3", "s", "q")  # shift, turn about contact, spin, the fingertip's free parameter
PARAMS = ("Ox", "Px", "Py", "nx", "ny", "kc", "kf", "kx", "ky", "fx", "fy")
#: The contact models of a finger and what the fingertip's free parameter q is in each.  Each
#: circle model measures q where its surface is the flatter one, so that no term 1/kappa is large.
MODELS = {
    "circle, arc on the object": "both round, the object the flatter: q = the arc slid on the object",
    "circle, arc on the tip": "both round, the fingertip the flatter: q = the arc slid on the fingertip",
    "flat face": "the object is flat there (a line): q = the arc slid along the face",
    "flat tip": "the fingertip is flat (a pad that does not turn): q = the pad's extra shift along itself",
}


@cache
def _symbolic(model: str, module: str = "numpy"):
    """Gradient and Hessian of one spring's energy in MOTION at zero, as functions of ``module``
    ("numpy", or "mpmath" for :mod:`graspstab.verification.high_precision`).

    P is the contact point, n the object's outward normal there, kc and kf
    the curvatures of the object and of the fingertip (a flat one never
    appears as a divisor: the line models take its place).
    """
    import sympy as sp  # graspstab[verify]; sympy takes seconds to import, only for the symbolic check

    a1, a2, a3, s, q = motion = sp.symbols(MOTION, real=True)
    Ox, Px, Py, nx, ny, kc, kf, kx, ky, fx, fy = params = sp.symbols(PARAMS, real=True)

    def turn(angle):
        return sp.Matrix([[sp.cos(angle), -sp.sin(angle), 0],
                          [sp.sin(angle), sp.cos(angle), 0], [0, 0, 1]])

    def rot(angle):
        return sp.Matrix([[sp.cos(angle), -sp.sin(angle)], [sp.sin(angle), sp.cos(angle)]])

    def shift(x, y):
        return sp.Matrix([[1, 0, x], [0, 1, y], [0, 0, 1]])

    # Step 1: spin about the centre (Ox, 0), then turn about the contact point, then shift.
    motion_T = shift(a1, a2) * turn(a3) * shift(Ox, 0) * turn(s) * shift(-Ox, 0)
    moved = motion_T * sp.Matrix([Px, Py, 1])
    P, P_moved = sp.Matrix([Px, Py]), sp.Matrix([moved[0], moved[1]])
    n, t = sp.Matrix([nx, ny]), sp.Matrix([-ny, nx])
    theta = a3 + s  # the object's turn
    # Step 2: the fingertip's displacement d (its centre's, or the pad's).
    if model.startswith("circle"):
        # The object's centre P - n/kc moves rigidly; the tip's centre stays 1/kc + 1/kf from it, in
        # the direction beta, which turns by kc q (arc q on the object) or by kf q (arc q on the tip).
        beta = theta + kc * q if model == "circle, arc on the object" else kf * q
        tip = P_moved + (rot(beta) - rot(theta)) * n / kc + rot(beta) * n / kf
        d = tip - (P + n / kf)
    elif model == "flat face":  # the tip's centre at 1/kf from the moved face, q along it
        d = P_moved + q * rot(theta) * t + rot(theta) * n / kf - (P + n / kf)
    elif model == "flat tip":  # the pad stays normal to n, tangent to the moved circle; q slides it
        centre_shift = P_moved - P - (rot(theta) - sp.eye(2)) * n / kc
        d = n.dot(centre_shift) * n + (t.dot(centre_shift) + q) * t
    else:
        raise UsageError("model", f"unknown contact model {model!r} (choose from {', '.join(MODELS)})")
    # Step 3: the spring, compressed by K^{-1} f at the start.
    x = sp.Matrix([fx / kx + n.dot(d), fy / ky + t.dot(d)])
    U = (kx * x[0] ** 2 + ky * x[1] ** 2) / 2
    # Step 4: exact derivatives at zero motion.
    at_zero = {m: 0 for m in motion}
    grad = [sp.diff(U, m).subs(at_zero) for m in motion]
    hess = [[sp.diff(U, m1, m2).subs(at_zero) for m2 in motion] for m1 in motion]
    return (sp.lambdify(params, grad, module), sp.lambdify(params, hess, module))


def contact_model(finger) -> str:
    """Which model of :data:`MODELS` the brute force uses for a finger (the same over its batch).

    Parameters
    ----------
    finger : Finger
        The finger; its curvatures (1/m) decide the model.

    Returns
    -------
    str
        A key of :data:`MODELS`.

    Raises
    ------
    UsageError
        When the finger's batch needs more than one model.
    """
    kc, kf = np.abs(finger.curvature), np.abs(finger.finger_curvature)
    for name, where in (("flat face", kc == 0), ("flat tip", kf == 0),
                        ("circle, arc on the object", (kc <= kf) & (kc > 0) & (kf > 0)),
                        ("circle, arc on the tip", (kc > kf) & (kc > 0) & (kf > 0))):
        if np.all(where):
            return name
        if np.any(where):
            raise UsageError("finger", "a batch whose finger needs several contact models: check it grasp by grasp")
    raise AssertionError("unreachable")


def rolling_ratio(finger) -> np.ndarray:
    """q of a rolling fingertip per unit turn of its object: the no-slip condition of each model.

    The arcs run off on the two surfaces are equal (circles: beta = kappa_f /
    (kappa_c + kappa_f) x turn, which is eq (21) written from the arcs); a
    pad moves with the object's surface, 1/kappa_c x turn further than the
    centre's own shift.

    Parameters
    ----------
    finger : Finger
        The finger (its curvatures kappa_cij, kappa_fij in 1/m).

    Returns
    -------
    numpy.ndarray
        dq / d(turn), m/rad, of the finger's batch shape.
    """
    model = contact_model(finger)
    kc, kf = finger.curvature, finger.finger_curvature
    if model == "flat tip":
        return 1.0 / kc
    if model == "circle, arc on the tip":
        return 1.0 / (kc + kf)
    return -1.0 / (kc + kf)  # arc on the object or on a flat face


class FingerCheck(NamedTuple):
    """One finger's brute-force derivatives in z = (alpha_1 .. alpha_5, q)."""

    grad: np.ndarray  # (..., 6)
    hess: np.ndarray  # (..., 6, 6)


def _world_placement(grasp: Grasp, i: int):
    """Rotation Q and origin shift taking object i's own frame to the world frame Sigma_c."""
    c = grasp.objects[i].contact
    n = c.normal
    sign = 1.0 if i == 0 else -1.0  # object 1's normal along +x, object 2's along -x
    Q = sign * np.stack([np.stack([n[..., 0], n[..., 1]], -1),
                         np.stack([-n[..., 1], n[..., 0]], -1)], -2)
    return Q, c.position


def _apply(Q, origin, point):
    return np.einsum("...ij,...j->...i", Q, point - origin)


def finger_check(grasp: Grasp, i: int, finger) -> FingerCheck:
    """Brute-force gradient and Hessian of finger ij's energy in (alpha, q).

    Parameters
    ----------
    grasp : Grasp
        The grasp (or a batch of shape ``b``) the finger belongs to.
    i : int
        The finger's object: 0 or 1.
    finger : Finger
        One of ``grasp.objects[i].fingers``.

    Returns
    -------
    FingerCheck
        ``grad`` ``(..., 6)`` and ``hess`` ``(..., 6, 6)`` at zero
        motion, in z = (alpha_1 .. alpha_5, q): q and every alpha but
        alpha_3 (rad) in m, so N and N m; N/m, N and N m.
    """
    grad_f, hess_f = _symbolic(contact_model(finger))
    Q, origin = _world_placement(grasp, i)
    kco = grasp.objects[i].contact.curvature
    Ox = (-1.0 if i == 0 else 1.0) / kco  # centre of the circle at the object contact (world)
    n = np.einsum("...ij,...j->...i", Q, finger.normal)
    P = _apply(Q, origin, finger.position)
    args = np.broadcast_arrays(Ox, P[..., 0], P[..., 1], n[..., 0], n[..., 1], finger.curvature,
                               finger.finger_curvature, finger.stiffness[..., 0], finger.stiffness[..., 1],
                               finger.force[..., 0], finger.force[..., 1])
    shape = args[0].shape
    g_m = np.stack([np.broadcast_to(v, shape) for v in grad_f(*args)], -1)
    h_m = np.stack([np.stack([np.broadcast_to(v, shape) for v in row], -1)
                    for row in hess_f(*args)], -2)
    # Motion variables (a1, a2, a3, s, q) in terms of z = (alpha_1..alpha_5, q).
    M = np.zeros(shape + (5, 6))
    M[..., 0, 0] = M[..., 1, 1] = M[..., 2, 2] = M[..., 4, 5] = 1.0
    M[..., 3, 3 if i == 0 else 4] = kco
    return FingerCheck(grad=np.einsum("...m,...mz->...z", g_m, M),
                       hess=np.swapaxes(M, -1, -2) @ h_m @ M)


def reduce_finger(check: FingerCheck, grasp: Grasp, i: int, finger):
    """Eliminate the fingertip's parameter q: rolling by the no-slip condition, sliding by the energy minimum.

    Parameters
    ----------
    check : FingerCheck
        :func:`finger_check` of that finger.
    grasp : Grasp
        The grasp (or a batch of shape ``b``) the finger belongs to.
    i : int
        The finger's object: 0 or 1.
    finger : Finger
        One of ``grasp.objects[i].fingers``.

    Returns
    -------
    tuple of numpy.ndarray
        ``(gradient, hessian, curvature)``: in alpha, ``(..., 5)`` (N,
        N m) and ``(..., 5, 5)`` (N/m, N, N m); and d^2 U_ij / dq^2,
        ``(...)``, N/m, the energy's curvature along the fingertip's
        parameter, of the sign of d^2 U_ij / d beta^2 (for a sliding
        finger eq 17.b asks that it be positive).
    """
    g, H = check.grad, check.hess
    if finger.friction:
        ratio = rolling_ratio(finger)
        kco = grasp.objects[i].contact.curvature
        P = np.zeros(np.broadcast_shapes(np.shape(ratio), np.shape(kco), g.shape[:-1]) + (6, 5))
        P[..., range(5), range(5)] = 1.0
        P[..., 5, 2] = ratio  # q follows the object's turn alpha_3 + kappa_co alpha_{4|5}
        P[..., 5, 3 if i == 0 else 4] = ratio * kco
        return (np.einsum("...z,...za->...a", g, P), np.swapaxes(P, -1, -2) @ H @ P, H[..., 5, 5])
    H_aa, H_ab, H_bb = H[..., :5, :5], H[..., :5, 5], H[..., 5, 5]
    schur = H_aa - H_ab[..., :, None] * H_ab[..., None, :] / H_bb[..., None, None]
    return g[..., :5], schur, H_bb


class BruteForce(NamedTuple):
    """The brute-force results for a whole grasp."""

    hessian: np.ndarray  # (..., n, n), n = 5 or 4
    gradient: np.ndarray  # (..., n)
    beta_curvature: dict  # (i, j) -> d^2 U_ij / d q^2 (N/m; the sign of d^2 U_ij / d beta^2), each sliding finger


#: The matrix B with alpha = B epsilon when the objects roll on each other (eq 27).
ROLLING_OBJECTS = np.array([[1.0, 0, 0, 0], [0, 1.0, 0, 0], [0, 0, 1.0, 0],
                            [0, 0, 0, 1.0], [0, 0, 0, -1.0]])


def brute_force(grasp: Grasp) -> BruteForce:
    """Hessian and gradient of U(epsilon) from the exact energy, independently of eqs (18)-(30).

    Parameters
    ----------
    grasp : Grasp
        A grasp or a batch of shape ``b``.

    Returns
    -------
    BruteForce
        ``hessian`` ``(*b, n, n)`` (n = 5, or 4 when the objects roll;
        N/m, N and N m as :func:`graspstab.core.assembly.hessian`), ``gradient``
        ``(*b, n)`` (N, N m), and ``beta_curvature``: (i, j) -> the
        curvature of :func:`reduce_finger` of each sliding finger
        (N/m).
    """
    shape = grasp.batch_shape
    H, G, curv = np.zeros(shape + (5, 5)), np.zeros(shape + (5,)), {}
    for i, j, finger in grasp.fingers:
        g_i, H_i, c = reduce_finger(finger_check(grasp, i, finger), grasp, i, finger)
        H, G = H + H_i, G + g_i
        if not finger.friction:
            curv[(i, j)] = c
    if grasp.object_friction:
        B = ROLLING_OBJECTS
        H, G = B.T @ H @ B, G @ B
    return BruteForce(hessian=H, gradient=G, beta_curvature=curv)


#: The floor of :func:`scaled_difference`, a fraction of the largest entry of the reference.
SCALE_FLOOR = 1e-4


def scaled_difference(H: np.ndarray, ref: np.ndarray, floor: float = SCALE_FLOOR) -> np.ndarray:
    """``max |H_ij - ref_ij| / (sqrt(|ref_ii ref_jj|) + floor max |ref|)`` over the last two axes.

    Each entry is measured against the size of its own row and column (the
    scaling D^-1/2 H D^-1/2 that makes entries in m and in rad comparable),
    so a small entry is not hidden by a large one; the floor keeps an
    entry whose row is exactly zero (a motion that costs no energy) from
    dividing rounding by zero.

    Parameters
    ----------
    H : numpy.ndarray
        Shape ``(..., n, n)``, the matrix checked.
    ref : numpy.ndarray
        Shape ``(..., n, n)``, the reference (its diagonal sets the
        scale), in the same units as H.
    floor : float
        A fraction of ``max |ref|``, added to every scale.

    Returns
    -------
    numpy.ndarray
        Shape ``(...)``, unit-free.
    """
    D = np.abs(np.diagonal(ref, axis1=-2, axis2=-1))
    norm = np.max(np.abs(ref), axis=(-1, -2))
    scale = np.sqrt(D[..., :, None] * D[..., None, :]) + floor * norm[..., None, None]
    return np.max(np.abs(H - ref) / scale, axis=(-1, -2))


def relative_difference(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """``max(abs(a - b)) / max(abs(b))`` over the last two axes (the last axis for vectors).

    Parameters
    ----------
    a : numpy.ndarray
        Shape ``(..., n, n)`` or ``(..., n)``.
    b : numpy.ndarray
        The reference, of a's shape and unit.

    Returns
    -------
    numpy.ndarray
        Shape ``(...)``, unit-free (inf or nan where b is 0).
    """
    axes = (-1, -2) if np.ndim(b) >= 2 else (-1,)
    return np.max(np.abs(a - b), axis=axes) / np.max(np.abs(b), axis=axes)


from ..core.args import check_module  # noqa: E402 - after the definitions it wraps

check_module(globals())
