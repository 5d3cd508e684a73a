"""The motion linearised about the equilibrium: M0 eps_ddot + H eps = 0.

Expanding U(eps) to second order (eq 37, with G = 0 at the equilibrium) and T at eps = 0 gives
M0 eps_ddot + H eps = 0, M0 = M(0) the mass matrix at rest.  Its solutions are the modes
eps = v cos(omega t), H v = omega^2 M0 v: a generalized eigenvalue problem.  M0 is positive
definite, so by Sylvester's law of inertia the omega^2 have the signs of the eigenvalues of H: the
verdict is the paper's.  omega^2 > 0 is a frequency squared (s^-2); omega^2 < 0 a growth rate
squared, the motion leaving as exp(sqrt(-omega^2) t).

The unit-free margin of :mod:`graspstab.design.margin` is the same kind of problem against a
metric of the motion, Mm, in place of M0: H v = lambda Mm v.  With mu the eigenvalues of
Mm v = mu M0 v, each omega^2_k lies between mu_min lambda_k and mu_max lambda_k (the generalized
Ostrowski bounds: the Rayleigh quotients multiply), :func:`omega_squared_bounds`.

The symbols (epsilon, alpha_1 .. alpha_5, H, Sigma_c) are those of the notation page,
:doc:`/book/notation`.  Every function takes grasps whose objects have mass
properties (:func:`graspstab.dynamics.grasps.with_inertia`, or the example's
``inertia=True``).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from ..core.hessians import hessian
from ..core.metric import motion_metric, stiffness_scale, unit_free_eigenvalues
from ..core.model import Grasp
from ..core.stability import generalized_eigh, sign_fixed
from ..errors import UsageError
from ..paper.figures import follow_branches
from .mechanics import System


def mass_matrix(grasp: Grasp, eps=None) -> np.ndarray:
    """M(eps) of T = 1/2 eps_dot^T M eps_dot, shape batch + (n, n); at rest (M0) when eps is None.

    Entries in kg (two lengths), kg m (a length and alpha_3), kg m^2 (alpha_3 twice).

    Parameters
    ----------
    grasp : Grasp
        One grasp or a batch (batch shape ``b``), with inertia.
    eps : array_like or None
        epsilon, n = 5 (eq 16) or 4 (eq 28), lengths in m, alpha_3 in
        rad: shape ``(n,)`` or ``(*b, n)`` (one grasp: any
        ``(..., n)``).  None: at rest, epsilon = 0.

    Returns
    -------
    numpy.ndarray
        Shape ``(*b, n, n)`` (one grasp: ``(..., n, n)``, the leading
        shape of ``eps``); symmetric positive definite, in kg, kg m
        and kg m^2 as above.

    Examples
    --------
    >>> from graspstab import paper
    >>> M0 = mass_matrix(paper.example_grasp(3, 30.0, inertia=True))
    >>> print(f"{M0[0, 0]:.3f} kg")  # alpha_1 moves both objects: m_1 + m_2
    0.100 kg
    """
    system = System(grasp)
    n = grasp.n_coordinates
    if eps is None:
        q, shape = [0.0] * n, grasp.batch_shape
    else:  # the system holds the batch on one axis: so does eps, here
        eps = np.asarray(eps, float)
        shape = np.broadcast_shapes(grasp.batch_shape, eps.shape[:-1])
        flat = np.broadcast_to(eps, shape + (n,)).reshape(-1, n) if shape else eps
        q = [flat[..., k] for k in range(n)]
    M = system.mass_matrix(q)
    return M.reshape(shape + (n, n)) if shape else M


def omega_squared(grasp: Grasp) -> np.ndarray:
    """omega^2 of H v = omega^2 M0 v, ascending, s^-2, shape batch + (n,): batched like ``eigenvalues``.

    >0: a natural frequency squared; <0: the square of the rate at which the motion leaves,
    exp(sqrt(-omega^2) t).  Case 3 of the example has a translation mode of its own (eq 24 with
    four rolling fingers: H_11 = 4 k), so one omega^2 is 4 k / (m_1 + m_2) = 20000 s^-2.

    Parameters
    ----------
    grasp : Grasp
        One grasp or a batch (batch shape ``b``), with inertia.

    Returns
    -------
    numpy.ndarray
        Shape ``(*b, n)``, n = 5 or 4, ascending, s^-2.

    Examples
    --------
    >>> from graspstab import paper
    >>> w2 = omega_squared(paper.example_grasp(3, 30.0, inertia=True))
    >>> [f"{x:.6g}" for x in w2]
    ['11071.9', '11330.5', '20000', '39928.1', '43069.5']
    """
    return generalized_eigh(hessian(grasp), mass_matrix(grasp))


def modes(grasp: Grasp):
    """The linear modes: (omega^2 ascending, shapes as columns), one grasp or a batch.

    Each shape v is scaled so that the nudge eps = v moves the objects' mass by 1 m root mean
    square (v^T M0 v = m_1 + m_2; see :func:`nudge_size`), its first large component
    positive.

    Parameters
    ----------
    grasp : Grasp
        One grasp or a batch (batch shape ``b``), with inertia.

    Returns
    -------
    omega_squared : numpy.ndarray
        Shape ``(*b, n)``, ascending, s^-2 (as :func:`omega_squared`).
    shapes : numpy.ndarray
        Shape ``(*b, n, n)``: column k the shape of mode k, in the
        coordinates of epsilon (lengths in m, alpha_3 in rad).
    """
    H, M = hessian(grasp), mass_matrix(grasp)
    w, V = generalized_eigh(H, M, vectors=True)
    total = _total_mass(grasp)
    return w, sign_fixed(V * np.sqrt(total)[..., None, None])


def _total_mass(grasp: Grasp) -> np.ndarray:
    m1, m2 = (np.asarray(o.inertia.mass, float) for o in grasp.objects)
    return np.broadcast_to(m1 + m2, grasp.batch_shape)


def nudge_size(grasp: Grasp, eps) -> np.ndarray:
    """How far a displacement eps moves the objects: sqrt(eps^T M0 eps / (m_1 + m_2)), m.

    For rigid bodies sum_i (m_i abs(dx_gi)^2 + I_i dzeta_i^2) is the integral of abs(dx)^2 over their
    mass, so this is the root mean square displacement of the objects' material (to first order).

    Parameters
    ----------
    grasp : Grasp
        One grasp or a batch (batch shape ``b``), with inertia.
    eps : array_like
        epsilon, shape ``(n,)`` or ``(*b, n)`` (one grasp: any
        ``(..., n)``); lengths in m, alpha_3 in rad.

    Returns
    -------
    numpy.ndarray
        Shape ``b`` (one grasp: the leading shape of ``eps``), m.

    Examples
    --------
    >>> from graspstab import paper
    >>> g = paper.example_grasp(2, 30.0, inertia=True)
    >>> size = nudge_size(g, [1e-3, 0, 0, 0, 0])  # alpha_1: a shift
    >>> print(f"{float(size):.4f} m")
    0.0010 m
    """
    eps = np.asarray(eps, float)
    M = mass_matrix(grasp)
    return np.sqrt(np.einsum("...i,...ij,...j->...", eps, M, eps) / _total_mass(grasp))


def omega_squared_bounds(grasp: Grasp) -> np.ndarray:
    """Where the unit-free margin puts omega^2: per mode [low, high], s^-2, shape batch + (n, 2).

    lambda_k = k_bar x (unit-free eigenvalue k) solves H v = lambda Mm v with the motion metric Mm
    of :func:`graspstab.core.metric.motion_metric`; mu_min, mu_max are the extreme eigenvalues of
    Mm v = mu M0 v.  Then omega^2_k lies in [mu_min lambda_k, mu_max lambda_k] (for lambda_k < 0 the
    ends swap): the two problems share their signs and differ by at most the spread of mu.

    Parameters
    ----------
    grasp : Grasp
        One grasp or a batch (batch shape ``b``), with inertia.

    Returns
    -------
    numpy.ndarray
        Shape ``(*b, n, 2)``, s^-2: for mode k (in the ascending order
        of the unit-free eigenvalues) the low and the high end.
    """
    lam = unit_free_eigenvalues(grasp) * stiffness_scale(grasp)[..., None]
    mu = generalized_eigh(motion_metric(grasp), mass_matrix(grasp))
    lo, hi = mu[..., :1] * lam, mu[..., -1:] * lam
    return np.stack([np.minimum(lo, hi), np.maximum(lo, hi)], -1)


#: The motions a mode is named by (Figure 2 of the paper): Sigma_c's x axis is the normal at the contact
#: between the objects, alpha_3 turns both about Sigma_c, alpha_4 and alpha_5 are the arcs through which
#: each object turns on the other.  alpha_4 = -alpha_5 turns them oppositely, as they turn when they roll
#: (eq 27); alpha_4 = alpha_5 turns them alike, their surfaces sliding on each other.
MOTIONS = ("shift along the normal", "sideways shift", "common turn", "objects roll on each other",
           "objects slide on each other")


class ModeBranches(NamedTuple):
    """The linear modes followed through a sweep (:func:`follow_modes`), one column a branch."""

    omega_squared: np.ndarray  # (N, n) s^-2: branch m at sample t; branches numbered ascending at the first sample
    vectors: np.ndarray  # (N, n, n): vectors[t, :, m] branch m's shape at sample t, scaled as :func:`modes`
    order: np.ndarray  # (N, n) int: where branch m stands among the ascending omega^2 at t (the column of modes())
    names: tuple  # (n,) str: each branch's motion, from its kinetic energy's share per coordinate


def follow_modes(grasp: Grasp) -> ModeBranches:
    """The modes of H v = omega^2 M0 v followed through a sweep by their shapes, not their order.

    ``grasp`` is a 1-D batch (a sweep over kappa_co, say), fine enough that a shape turns little
    between neighbouring samples.  With M0 = L L^T (Cholesky), the modes are the eigenvectors
    u = L^T v of the symmetric L^-1 H L^-T, followed as Figures 5-10 follow the eigenvalues of H
    (:func:`graspstab.paper.figures.follow_branches`: the largest total overlap between the shapes
    at neighbouring samples, which is the M0 inner product of the v).  So a colour that is a
    branch keeps its motion where two omega^2 cross, instead of swapping with the other.

    Each branch is named by the motions it carries most (:data:`MOTIONS`): their shares of its
    kinetic energy, w_i (T M0 v)_i / v^T M0 v with w = T v in the coordinates alpha_1, alpha_2,
    alpha_3, (alpha_4 - alpha_5) / sqrt 2 (the roll), (alpha_4 + alpha_5) / sqrt 2 (the slide),
    averaged over the sweep; the name gives the one or two with at least a quarter, largest first.

    Parameters
    ----------
    grasp : Grasp
        A sweep: batch shape ``(N,)``, N >= 2, with inertia.

    Returns
    -------
    ModeBranches
        ``omega_squared`` ``(N, n)`` in s^-2, ``vectors`` ``(N, n, n)``
        (lengths in m, alpha_3 in rad, scaled as :func:`modes`),
        ``order`` ``(N, n)`` and ``names`` (n str).

    Raises
    ------
    UsageError
        When ``grasp`` is not a 1-D batch of 2 or more grasps.

    Examples
    --------
    >>> import numpy as np
    >>> from graspstab import paper
    >>> kappa = np.linspace(20.0, 95.0, 31)
    >>> sweep = paper.example_grasp(4, kappa, inertia=True)
    >>> b = follow_modes(sweep)
    >>> b.names[0]
    'shift along the normal'
    >>> b.order[[0, -1], 0].tolist()  # lowest at 20 1/m, 2nd at 95
    [0, 1]
    """
    shape = grasp.batch_shape
    if len(shape) != 1 or shape[0] < 2:
        raise UsageError("grasp", f"follow_modes needs a 1-D sweep of 2 or more grasps (got batch shape {shape})")
    H, M = hessian(grasp), mass_matrix(grasp)
    L = np.linalg.cholesky(M)
    eye = np.broadcast_to(np.eye(M.shape[-1]), M.shape)
    Li = np.linalg.solve(L, eye)  # L^-1
    A = Li @ H @ np.swapaxes(Li, -1, -2)
    b = follow_branches(0.5 * (A + np.swapaxes(A, -1, -2)))
    total = _total_mass(grasp)
    V = np.swapaxes(Li, -1, -2) @ b.vectors * np.sqrt(total)[:, None, None]  # v = L^-T u, v^T M0 v = m1 + m2
    order = np.argsort(np.argsort(b.values, axis=-1, kind="stable"), axis=-1)
    n = M.shape[-1]
    T = np.eye(n)  # coordinates alpha_1..3, then the roll (and the slide) of the objects on each other
    if n == 5:
        T[3:, 3:] = np.array([[1.0, -1.0], [1.0, 1.0]]) / np.sqrt(2.0)
    share = (T @ V) * (T @ M @ V) / total[:, None, None]  # (N, motion, branch): each column sums to 1
    mean = share.mean(0)  # (motions, branches)
    names = []
    for m in range(n):
        big = [k for k in np.argsort(-mean[:, m], kind="stable")[:2] if mean[k, m] >= 0.25]
        names.append(" + ".join(MOTIONS[k] for k in big) if big else "mixed")
    return ModeBranches(b.values, V, order, tuple(names))


from ..core.args import check_module  # noqa: E402 - after the definitions it wraps

check_module(globals())
