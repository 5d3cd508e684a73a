"""Checks of the closed forms: against the brute force, the exact energy, and other readings.

Each function returns what it found, so that the book prints it and the
tests assert on it:

* :func:`finite_difference_hessian`: a third route to H, second differences
  of the exact energy of :mod:`graspstab.exact.energy`;
* :func:`taylor_remainders`: eq (37) as a statement about the exact energy;
* :func:`brute_force_differences`: the closed forms against
  :mod:`graspstab.verification.brute_force`;
* :func:`reading_alternatives`: what the brute force says of the other
  ways to read the printed equations (the reading notes of
  :mod:`graspstab.core.hessians`).

The symbols are those of :doc:`/book/notation`.
"""

from __future__ import annotations

import numpy as np

from ..core import hessians
from ..core.frames import grasp_frames
from ..core.model import Grasp
from ..exact.energy import potential_energy
from . import brute_force


def taylor_remainders(grasp: Grasp, direction, steps=(1.0, 0.5, 0.25, 0.125)) -> np.ndarray:
    """``abs(U(t d) - U(0) - t d.G - t^2/2 d.H.d)`` for each t: eq (37) says it shrinks like t^3.

    Parameters
    ----------
    grasp : Grasp
        A single grasp (batch shape ``()``).
    direction : array_like
        d, a step in epsilon, shape ``(n,)`` (n = 5 or 4): m, but rad
        for alpha_3.
    steps : sequence of float
        The multiples t of d, unit-free.

    Returns
    -------
    numpy.ndarray
        Shape ``(len(steps),)``, J.
    """
    d = np.asarray(direction, float)
    G, H = hessians.gradient(grasp), hessians.hessian(grasp)
    U0 = float(potential_energy(grasp, np.zeros_like(d)))
    out = []
    for t in steps:
        U = float(potential_energy(grasp, t * d))
        out.append(abs(U - U0 - t * d @ G - 0.5 * t**2 * d @ H @ d))
    return np.array(out)


def brute_force_differences(grasps) -> np.ndarray:
    """``max(abs(H_closed - H_brute)) / max(abs(H_brute))`` for each grasp.

    H_closed is :func:`graspstab.core.assembly.hessian`, H_brute
    :func:`~graspstab.verification.brute_force.brute_force`'s.

    Parameters
    ----------
    grasps : iterable of Grasp
        Single grasps (batch shape ``()`` each).

    Returns
    -------
    numpy.ndarray
        Shape ``(len(grasps),)``, unit-free.
    """
    return np.array([float(np.max(brute_force.relative_difference(hessians.hessian(g),
                                                                  brute_force.brute_force(g).hessian)))
                     for g in grasps])


# -- other readings of the printed equations ----------------------------------------------
def _finger_hessian_variant(frame, friction: bool, variant: str) -> np.ndarray:
    """H^fs or H^fr of one finger as printed (:func:`graspstab.core.hessians.printed_form`), one reading changed."""
    E, v_b = hessians.E_co(frame.obj), hessians.V_B
    v_a = E[..., :, 2]
    if variant == "fs is friction":  # swap the two forms
        friction = not friction
    if friction:
        W, k = hessians.W_fr(frame), frame.K
        s_a, s_b = hessians.s_fr(frame)
        if variant == "R u1 . f unrotated":  # {R u1}{f} with f left in Sigma_fij
            Ru1 = frame.co_R_c[..., :, 0]
            dot = np.sum(Ru1 * frame.f, -1)
            s_a = hessians.s_fs(frame)[0] - frame.kappa_t / frame.kappa_c**2 * dot
    else:
        W, k = hessians.W_fs(frame), hessians.K_fs(frame)
        s_a, s_b = hessians.s_fs(frame)
    if variant == "no force terms":  # drop s_a and s_b: a stiffness without the initial forces
        s_a, s_b = 0.0 * s_a, 0.0 * s_b
    vb = v_a if (variant == "v_bi is v_ai" and friction) else v_b
    return hessians.printed_form(E, W, k, s_a, s_b, vb)


#: The readings compared by :func:`reading_alternatives`, with what each changes.
ALTERNATIVES = {
    "as read here": "the reading notes of graspstab.core.hessians",
    "fs is friction": 'eq (18) for rolling and eq (22) for sliding fingers (the words after eq (19))',
    "v_bi is v_ai": "v_bi of eq (22) read as v_ai, the vector of the s_a term",
    "R u1 . f unrotated": "{R u1}{f} of eq (23) with f_ij left in the finger frame",
    "no force terms": "s_a and s_b dropped: the springs' stiffness alone, without the initial forces",
}


def reading_alternatives(grasp: Grasp) -> dict[str, float]:
    """For each reading in :data:`ALTERNATIVES`, its relative difference from the brute force.

    Each reading sums the fingers' H of eqs (18) and (22) in the paper's
    form (:func:`graspstab.core.hessians.printed_form`) with its one
    change, A H A^T when the objects roll (eq 29).

    Parameters
    ----------
    grasp : Grasp
        A single grasp (batch shape ``()``).

    Returns
    -------
    dict
        Reading (a key of :data:`ALTERNATIVES`) -> ``max(abs(H -
        H_brute)) / max(abs(H_brute))``, a float, unit-free.
    """
    ref = brute_force.brute_force(grasp).hessian
    out = {}
    for variant in ALTERNATIVES:
        H = sum(_finger_hessian_variant(fr, fr.finger.friction, variant) for fr in grasp_frames(grasp).fingers)
        if grasp.object_friction:
            H = hessians.A @ H @ hessians.A.T
        out[variant] = float(np.max(brute_force.relative_difference(H, ref)))
    return out



def difference_steps(n: int) -> np.ndarray:
    """The default steps of the finite differences of U(epsilon): 2 um for lengths, 20 urad for alpha_3.

    Parameters
    ----------
    n : int
        The number of parameters, 5 or 4 (at least 3).

    Returns
    -------
    numpy.ndarray
        Shape ``(n,)``: 2e-6 m, but 2e-5 rad for alpha_3.
    """
    h = np.full(n, 2e-6)
    h[2] = 2e-5
    return h


def finite_difference_hessian(grasp: Grasp, steps=None) -> np.ndarray:
    """Central second differences of the exact energy U(epsilon) of :mod:`graspstab.exact.energy`.

    A third route to H, through the paper's frame algebra (eqs 6-13) with
    the sliding fingers' beta found numerically (eq 17.a): it checks the
    brute force's own steps.  Default steps: :func:`difference_steps`.
    All stencil points are evaluated in one batched call.

    Parameters
    ----------
    grasp : Grasp
        A single grasp (batch shape ``()``).
    steps : array_like or None
        The step of each parameter, shape ``(n,)``: m, but rad for
        alpha_3; None: :func:`difference_steps`.

    Returns
    -------
    numpy.ndarray
        Shape ``(n, n)``, N/m, N and N m as :func:`graspstab.core.assembly.hessian`.
    """
    n = grasp.n_coordinates
    h = difference_steps(n) if steps is None else np.asarray(steps, float)
    signs = np.array([[1, 1], [1, -1], [-1, 1], [-1, -1]], float)
    points = np.zeros((n, n, 4, n))
    for a in range(n):
        for b in range(n):
            points[a, b, :, a] += signs[:, 0] * h[a]
            points[a, b, :, b] += signs[:, 1] * h[b]
    U = potential_energy(grasp, points)
    return np.einsum("abk,k->ab", U, signs[:, 0] * signs[:, 1]) / (4 * np.outer(h, h))


from ..core.args import check_module  # noqa: E402 - after the definitions it wraps

check_module(globals())
