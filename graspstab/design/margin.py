"""What the eigenvalues mean: units, Sylvester's law of inertia, and a unit-free margin.

The Hessian is written in mixed coordinates: alpha_1, alpha_2, alpha_4 and
alpha_5 are lengths, alpha_3 an angle.  Its eigenvalues therefore change
with the unit of length (and with any other choice of parameters), while
the number of negative, zero and positive ones does not (Sylvester's law of
inertia): the verdict is unit-free, the numbers are not.

A margin that does not depend on the parameters chosen is the generalized
eigenvalue problem H v = lambda M v against a metric M of the objects'
motion: for each object, the squared displacement of a reference point plus
L^2 times its squared turn.  The reference point of object i is the centroid
of its contact points (the object contact and its fingers), and L its radius
of gyration: the root mean square distance of those points from it (for an
object with no finger, the radius of its circle at the object contact).  Then
lambda has the units of a stiffness (N/m); divided by the mean spring
stiffness it is a pure number, :func:`unit_free_eigenvalues`.  The
symbols (epsilon, alpha_1 .. alpha_5, H) are those of the notation page,
:doc:`/book/notation`.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from ..core.hessians import hessian
from ..core.metric import motion_metric, reference_points, stiffness_scale, unit_free_eigenvalues
from ..core.model import Contact, Grasp, GraspedObject

# reference_points, motion_metric, stiffness_scale and unit_free_eigenvalues live in graspstab.core.metric (the
# dynamics uses them too); they stay importable from here.
__all__ = ["LENGTHS", "hessian_in_units", "in_units", "inertia", "motion_metric", "reference_points",
           "stiffness_scale", "unit_free_eigenvalues", "unit_free_margin"]

#: Which entries of epsilon are lengths (the rest, alpha_3, is an angle).
LENGTHS = {5: np.array([1.0, 1.0, 0.0, 1.0, 1.0]), 4: np.array([1.0, 1.0, 0.0, 1.0])}


def hessian_in_units(grasp: Grasp, metres_per_unit: float) -> np.ndarray:
    """The Hessian with the lengths of epsilon measured in another unit (1e-3 for mm).

    If a length is x m = x / u units, H becomes D H D with D = diag(u or 1).

    Parameters
    ----------
    grasp : Grasp
        One grasp or a batch, batch shape ``(...)``.
    metres_per_unit : float
        The new unit of length u, in m (1e-3 for mm).

    Returns
    -------
    numpy.ndarray
        Shape ``(..., n, n)``, n = 5 or 4, in the order of
        :func:`graspstab.core.assembly.hessian`; the energy U (J = N m)
        per unit of each pair of coordinates: J/unit^2 for two lengths,
        J/unit for a length and alpha_3, N m for alpha_3 twice (with
        u = 1 m: N/m, N and N m).

    Examples
    --------
    >>> from graspstab.paper import example_grasp
    >>> H = hessian_in_units(example_grasp(1, 30.0), 1e-3)
    >>> round(float(H[0, 0] / hessian(example_grasp(1, 30.0))[0, 0]), 12)
    1e-06
    """
    n = grasp.n_coordinates
    d = np.where(LENGTHS[n] > 0, metres_per_unit, 1.0)
    return hessian(grasp) * d[:, None] * d[None, :]


def inertia(H: np.ndarray, tol: float = 1e-12) -> np.ndarray:
    """(negative, zero, positive) eigenvalue counts of symmetric H, batched: Sylvester's inertia.

    An eigenvalue counts as zero below tol times the largest one in magnitude.

    Parameters
    ----------
    H : numpy.ndarray
        Shape ``(..., n, n)``, symmetric (any units: the counts do not
        depend on them).
    tol : float
        Relative threshold (dimensionless) below which an eigenvalue
        counts as zero.

    Returns
    -------
    numpy.ndarray
        Shape ``(..., 3)``, integers: the numbers of negative, zero and
        positive eigenvalues.
    """
    lam = np.linalg.eigvalsh(H)
    scale = tol * np.max(np.abs(lam), axis=-1, keepdims=True)
    return np.stack([np.sum(lam < -scale, -1), np.sum(np.abs(lam) <= scale, -1), np.sum(lam > scale, -1)], -1)


def unit_free_margin(grasp: Grasp) -> np.ndarray:
    """The smallest unit-free eigenvalue: > 0 exactly when H is positive definite.

    Parameters
    ----------
    grasp : Grasp
        One grasp or a batch, batch shape ``(...)``.

    Returns
    -------
    numpy.ndarray
        Shape ``(...)``, dimensionless (the first of
        :func:`unit_free_eigenvalues`); NaN where H is not finite (the
        edge of condition 20).

    Examples
    --------
    >>> from graspstab.paper import example_grasp
    >>> [bool(unit_free_margin(example_grasp(1, k)) > 0) for k in (30, 80)]
    [True, False]
    """
    return unit_free_eigenvalues(grasp)[..., 0]


def in_units(grasp: Grasp, metres_per_unit: float) -> Grasp:
    """The same grasp with every length in another unit (1e-3: millimetres); forces stay in N, time in s.

    Positions are divided by the unit, curvatures multiplied by it, and
    stiffnesses (N per unit of length) multiplied by it.  An object's inertia
    follows in the matching unit of mass, N s^2 per unit of length (kg / u):
    its mass is multiplied by u, its moment of inertia divided by u, and its
    centre of mass divided by u, so the natural frequencies do not change.
    The unit-free eigenvalues do not change either; the paper's eigenvalues do.

    Parameters
    ----------
    grasp : Grasp
        One grasp or a batch, in SI units.
    metres_per_unit : float
        The new unit of length u, in m (1e-3: millimetres).

    Returns
    -------
    Grasp
        The same grasp (same batch shape, same friction), positions in
        units of u, curvatures in 1/unit, stiffnesses in N/unit, the
        masses in N s^2/unit, the moments of inertia in N s^2 unit.
    """
    u = float(metres_per_unit)
    objects = []
    for o in grasp.objects:
        fingers = tuple(replace(f, position=f.position / u, curvature=f.curvature * u,
                                finger_curvature=f.finger_curvature * u, stiffness=f.stiffness * u)
                        for f in o.fingers)
        contact = Contact(o.contact.position / u, o.contact.normal, o.contact.curvature * u)
        inertia = None if o.inertia is None else replace(o.inertia, mass=o.inertia.mass * u,
                                                          moment=o.inertia.moment / u, centre=o.inertia.centre / u)
        objects.append(GraspedObject(contact, fingers, inertia))
    return Grasp(tuple(objects), grasp.object_friction)
