"""Grasps for the motion: inertia for any grasp, forces that balance, the grasp after a motion.

* :func:`with_inertia` gives any grasp mass properties (the paper's example has its own, see
  :func:`graspstab.paper.example.example_grasp` with ``inertia=True``);
* :func:`balanced` gives a grasp fingertip forces, near its own, that put it in equilibrium (G = 0
  of eq 37) with every contact pressing, so that random grasps (in general not in equilibrium)
  can be nudged;
* :func:`moved_grasp` describes the grasp in its configuration after a finite motion epsilon, as
  a :class:`~graspstab.core.model.Grasp` of its own, for the drawings of :mod:`graspstab.book`.

The frames and symbols are those of the notation page, :doc:`/book/notation`.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
from scipy.optimize import linprog  # already loaded: graspstab.dynamics imports scipy.integrate

from ..core.frames import curvature_centre, grasp_frames, rot
from ..core.hessians import gradient
from ..core.model import Contact, Grasp, GraspedObject, Inertia
from ..core.stability import analyze
from ..errors import GraspError
from .mechanics import System


def _rotate(v, angle):
    """Rot(angle) v of eq (4), batched."""
    return np.einsum("...ij,...j->...i", rot(angle), np.asarray(v, float))


def with_inertia(grasp: Grasp, mass=0.05, moment=None, centre=None) -> Grasp:
    """The grasp with both objects given mass properties (kg, kg m^2, m in Sigma_oi).

    By default the centre of mass is the centroid of the object's contact points (its contact
    with the other object and its fingers'), and the moment of inertia that of a uniform disk
    whose radius is their root mean square distance L from it, mass L^2 / 2 (for the paper's
    example these are the disks of :func:`graspstab.paper.example.example_grasp`).  ``mass``, ``moment``
    and ``centre`` may each be one value for both objects or a pair.

    Parameters
    ----------
    grasp : Grasp
        One grasp or a batch, batch shape ``(...)``; any inertia it
        has is replaced.
    mass : float or array_like, or a pair of them
        kg, each of shape ``(...)`` or broadcasting to it.
    moment : float or array_like, or a pair of them, or None
        The moment of inertia about the centre of mass, kg m^2; None:
        mass L^2 / 2.
    centre : array_like, or a pair of them, or None
        The centre of mass in Sigma_oi, ``(..., 2)``, m; None: the
        centroid of the object's contact points.

    Returns
    -------
    Grasp
        The same grasp (contacts, fingers, friction), each object with
        an ``Inertia`` record
        (:mod:`graspstab.core.model`).

    Examples
    --------
    >>> from graspstab import paper
    >>> g = with_inertia(paper.example_grasp(2, 30.0))
    >>> m = g.objects[0].inertia  # 0.05 kg, and 0.05 r^2 / 2
    >>> [float(x) for x in (m.mass, m.moment)]
    [0.05, 1e-05]
    """
    def pair(x):
        return tuple(x) if isinstance(x, (tuple, list)) else (x, x)

    masses, moments = pair(mass), pair(moment)
    centres = (centre, centre) if centre is None or np.ndim(centre) == 1 else tuple(centre)
    objects = []
    for i, obj in enumerate(grasp.objects):
        points = np.stack([np.broadcast_to(obj.contact.position, grasp.batch_shape + (2,))]
                          + [np.broadcast_to(f.position, grasp.batch_shape + (2,)) for f in obj.fingers], -2)
        c = points.mean(-2) if centres[i] is None else np.asarray(centres[i], float)
        L2 = np.mean(np.sum((points - c[..., None, :]) ** 2, -1), -1)
        m = np.asarray(masses[i], float)
        moment_i = 0.5 * m * L2 if moments[i] is None else moments[i]
        objects.append(GraspedObject(obj.contact, obj.fingers, Inertia(m, moment_i, c)))
    return Grasp(tuple(objects), grasp.object_friction)


def balanced(grasp: Grasp, min_force: float = 0.2, max_force: float = 5.0, scale: float = 1.0):
    """The grasp with fingertip forces that put it in equilibrium (G = 0), close to its own; or None.

    G of eq (37) is linear in the forces f_ij (at rest dU/deps = sum_ij f_ij^T d delta x_fij /
    deps), and so is the force between the objects; so is condition (20), k_y - kappa~ f_x > 0.
    Two linear programs (scipy.optimize.linprog): the largest t such that some forces with G = 0
    press every fingertip and the two objects together with at least t newtons; then, pressing
    with at least t / 2, the forces nearest ``scale`` times the grasp's own in the 1-norm.  A
    sliding fingertip keeps no tangential force and condition (20) (k_y - kappa~ f_x >= 0.1 k_y);
    every force component stays within ``max_force`` N.  None when t < ``min_force`` N.

    Parameters
    ----------
    grasp : Grasp
        A single grasp (no batch).
    min_force : float
        N: the least pressing force t found that still counts (else
        None).
    max_force : float
        N: the bound on every force component.
    scale : float
        The forces sought are nearest ``scale`` times the grasp's own
        (dimensionless).

    Returns
    -------
    Grasp or None
        The grasp with the new fingertip forces f_ij (N, eq 5), in
        equilibrium and with condition (20) at every sliding fingertip;
        None when no such forces press with ``min_force``.

    Raises
    ------
    GraspError
        When ``grasp`` is a batch.
    """

    if grasp.batch_shape != ():
        raise GraspError("", "balanced() takes one grasp")
    fingers = grasp.fingers
    zero = _with_forces(grasp, {(i, j): np.zeros(2) for i, j, _ in fingers})
    G0 = gradient(zero)
    columns, normal, unknowns, bounds = [], [], [], []
    frames = grasp_frames(grasp)
    for (i, j, f), fr in zip(fingers, frames.fingers, strict=True):
        for k in ((0, 1) if f.friction else (0,)):
            unit = np.zeros(2)
            unit[k] = 1.0
            columns.append(gradient(_with_forces(zero, {(i, j): unit})) - G0)
            # the force between the objects at rest: N = -sum over object 1's fingers of (R f) . u_1
            normal.append(-float((fr.co_R_c @ unit)[0]) if i == 0 else 0.0)
            if k == 0:
                top = max_force
                kt = float(fr.kappa_t)
                if not f.friction and kt > 0:  # condition (20) with a margin
                    top = min(top, 0.9 * float(f.stiffness[1]) / kt)
                bounds.append((0.0, top))
            else:
                bounds.append((-max_force, max_force))
            unknowns.append((i, j, k))
    B = np.stack(columns, -1)  # G = B x
    m = len(unknowns)
    pressing = [u for u, (_, _, k) in enumerate(unknowns) if k == 0]
    # LP 1: maximise t
    A_ub = np.zeros((len(pressing) + 1, m + 1))
    for row, u in enumerate(pressing):
        A_ub[row, u], A_ub[row, m] = -1.0, 1.0  # t - f_x <= 0
    A_ub[-1, :m], A_ub[-1, m] = -np.asarray(normal), 1.0  # t - N <= 0
    A_eq = np.concatenate([B, np.zeros((B.shape[0], 1))], 1)
    first = linprog(np.r_[np.zeros(m), -1.0], A_ub=A_ub, b_ub=np.zeros(len(A_ub)), A_eq=A_eq,
                    b_eq=np.zeros(B.shape[0]), bounds=bounds + [(0.0, max_force)], method="highs")
    if first.status != 0 or -first.fun < min_force:
        return None
    t = 0.5 * -first.fun
    # LP 2: nearest to the grasp's own forces in the 1-norm, pressing with at least t
    x0 = scale * np.array([float(grasp.objects[i].fingers[j].force[k]) for i, j, k in unknowns])
    c = np.r_[np.zeros(m), np.ones(m)]  # variables x, e with |x - x0| <= e
    A2 = [np.r_[A_ub[r, :m], np.zeros(m)] for r in range(len(A_ub))]
    b2 = [-t] * len(A_ub)
    eye = np.eye(m)
    A2 += [np.r_[eye[u], -eye[u]] for u in range(m)] + [np.r_[-eye[u], -eye[u]] for u in range(m)]
    b2 += list(x0) + list(-x0)
    second = linprog(c, A_ub=np.array(A2), b_ub=np.array(b2), A_eq=np.concatenate([B, np.zeros_like(B)], 1),
                     b_eq=np.zeros(B.shape[0]), bounds=bounds + [(0.0, None)] * m, method="highs")
    x = second.x[:m] if second.status == 0 else first.x[:m]
    forces = {(i, j): np.zeros(2) for i, j, _ in fingers}
    for (i, j, k), value in zip(unknowns, x, strict=True):
        forces[(i, j)][k] = value
    try:
        out = _with_forces(grasp, forces)
    except GraspError:
        return None
    a = analyze(out)
    return out if (a.in_equilibrium and a.sliding_ok) else None


def _with_forces(grasp: Grasp, forces: dict) -> Grasp:
    objects = []
    for i, obj in enumerate(grasp.objects):
        fingers = tuple(replace(f, force=np.asarray(forces.get((i, j), f.force), float))
                        for j, f in enumerate(obj.fingers))
        objects.append(GraspedObject(obj.contact, fingers, obj.inertia))
    return Grasp(tuple(objects), grasp.object_friction)


def moved_grasp(grasp: Grasp, eps):
    """The grasp after the finite motion eps, described as a grasp: (grasp, origin, angle).

    Each object keeps its own frame Sigma_oi, fixed on it; what changes is where it touches.
    The objects now touch at the material points an arc kappa_coi alpha_{4|5} along their circles
    from the old ones (eq 6), and each fingertip touches its object in the direction beta - zeta_i
    from the old normal, seen on the object (eqs 13, 17.a, 21).  The new contact frame Sigma_c'
    sits at ``origin`` = (alpha_1, alpha_2) in Sigma_c (m), turned by ``angle`` = alpha_3: a
    point X' of Sigma_c' is origin + Rot(angle) X' in Sigma_c.  Forces and inertia are kept.

    Parameters
    ----------
    grasp : Grasp
        A single grasp (no batch) whose objects have mass properties
        (:func:`with_inertia`; the motion's System needs them).
    eps : array_like
        epsilon, shape ``(n,)``: n = 5 (eq 16, the objects slide) or
        4 (eq 28, they roll); alpha_1, alpha_2, alpha_4 (alpha_5) in
        m, alpha_3 in rad.

    Returns
    -------
    grasp : Grasp
        The grasp in its new configuration, each object in its own
        frame Sigma_oi (positions m, curvatures 1/m).
    origin : numpy.ndarray
        Shape ``(2,)``, m: the origin of Sigma_c' in Sigma_c.
    angle : float
        rad: the turn of Sigma_c' relative to Sigma_c.

    Raises
    ------
    GraspError
        When ``grasp`` is a batch or an object has no inertia.
    """
    if grasp.batch_shape != ():
        raise GraspError("", "moved_grasp() takes one grasp")
    eps = [float(x) for x in np.asarray(eps, float)]
    system = System(grasp)
    alpha = system.alpha(eps)
    zeta = system.turns(alpha)
    states = system.springs(eps)
    frames = grasp_frames(grasp)
    objects = []
    k = 0
    for i, (obj, frame) in enumerate(zip(grasp.objects, frames.objects, strict=True)):
        slid = zeta[i] - alpha[2]  # kappa_coi alpha_{4|5}: the turn about the object's own circle
        c = obj.contact
        contact = Contact(position=frame.o_p_co + _rotate(c.position - frame.o_p_co, -slid),
                          normal=_rotate(c.normal, -slid), curvature=c.curvature)
        fingers = []
        for f in obj.fingers:
            turn = states[k].beta - zeta[i]
            k += 1
            centre = curvature_centre(f.position, f.normal, f.curvature)
            fingers.append(replace(f, position=centre + _rotate(f.position - centre, turn),
                                   normal=_rotate(f.normal, turn)))
        objects.append(GraspedObject(contact, tuple(fingers), obj.inertia))
    return Grasp(tuple(objects), grasp.object_friction), np.stack(np.broadcast_arrays(alpha[0], alpha[1]), -1), alpha[2]


from ..core.args import check_module  # noqa: E402 - after the definitions it wraps

check_module(globals())
