"""The verdict: the stability conditions of the Appendix.

A grasp is stable when (1) G = 0, the equilibrium, and (2) the Hessian H is
positive definite (eq 37).  A sliding fingertip must besides sit at a
minimum of its own spring's energy, eq (17.b), which is condition (20).
:func:`analyze` says which of these fails and why.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .frames import grasp_frames
from .hessians import A, eigenvalues_of_hessian, gradient, hessian, sliding_denominator
from .model import Grasp
from .text import VECTOR_NOISE, clean

#: G_k counts as zero when ``abs(G_k) <= EQUILIBRIUM_TOL * scale_k``, with the grasp's own scale of G_k
#: (see :func:`equilibrium_scale`).
EQUILIBRIUM_TOL = 1e-9
#: An eigenvalue counts as positive when above POSITIVE_TOL times the largest ``abs(eigenvalue)``.
POSITIVE_TOL = 1e-12
#: Names of the coordinates of epsilon, eq (16).
COORDINATES = ("alpha_1", "alpha_2", "alpha_3", "alpha_4", "alpha_5")


def eigenvalues(grasp: Grasp) -> np.ndarray:
    """Eigenvalues of the Hessian, ascending, shape (..., n).

    >>> from graspstab.paper import example_grasp
    >>> eigenvalues(example_grasp(3, kappa_co=30.0)).shape
    (5,)
    """
    return eigenvalues_of_hessian(grasp)


def equilibrium_scale(grasp: Grasp) -> np.ndarray:
    """The scale G is compared with, made of the grasp's own forces and lengths, shape (..., n).

    With ``F = sum_ij norm(f_ij)`` (N) and ``L`` the longest moment arm, the
    largest of ``norm(coi c_cij) + norm(coi c_coi)`` over the fingers (m; the
    contact points seen from the centres of the objects' circles): ``F`` for
    alpha_1 and alpha_2, ``F L`` for alpha_3 (a moment), ``F L abs(kappa_coi)``
    for alpha_4 and alpha_5 (a moment per unit arc), combined by ``abs(A)``
    when the objects roll (eq 29).
    """
    shape = grasp.batch_shape
    F, L = np.zeros(shape), np.zeros(shape)
    for fr, (_, _, f) in zip(grasp_frames(grasp).fingers, grasp.fingers, strict=True):
        F = F + np.hypot(f.force[..., 0], f.force[..., 1])
        L = np.maximum(L, np.linalg.norm(fr.co_c_c, axis=-1) + np.linalg.norm(fr.obj.co_c_co, axis=-1))
    k1, k2 = (np.abs(o.contact.curvature) for o in grasp.objects)
    one = np.ones(shape)
    scale = np.stack([F * one, F * one, F * L, F * L * k1, F * L * k2], -1)
    return scale @ np.abs(A).T if grasp.object_friction else scale


def sign_fixed(vectors: np.ndarray) -> np.ndarray:
    """Eigenvectors (columns) with their first large component (at least half the largest) made positive.

    An eigenvector is defined up to its sign, which LAPACK may choose
    differently on another machine; fixing it makes printed vectors
    repeatable (the first large component, not the largest, so that two
    components of nearly equal size do not make the choice depend on rounding).
    """
    v = np.asarray(vectors, float)
    a = np.abs(v)
    idx = np.argmax(a >= 0.5 * np.max(a, axis=-2, keepdims=True), axis=-2)
    first = np.take_along_axis(v, idx[..., None, :], axis=-2)
    return v * np.where(first < 0, -1.0, 1.0)


@dataclass(frozen=True, eq=False)
class Analysis:
    """Everything the verdict rests on, for one grasp or a batch.

    Every array has the batch on its leading axes.  ``reason`` says in words
    why the grasp is, or is not, stable (an array of str for a batch).
    """

    grasp: Grasp  # the grasp analysed
    hessian: np.ndarray  # H of eq (24) or (29), (..., n, n)
    eigenvalues: np.ndarray  # ascending, (..., n); nan where H is undefined
    eigenvectors: np.ndarray  # unit columns matching the eigenvalues, largest entry > 0, (..., n, n)
    gradient: np.ndarray  # G of eq (37), (..., n)
    gradient_scale: np.ndarray  # the grasp's own scale of G, see equilibrium_scale, (..., n)
    sliding_margin: dict  # (i, j) -> k_y - kappa~ f_x of each sliding finger, condition (20)
    in_equilibrium: np.ndarray  # condition 1 of the Appendix, (...)
    sliding_ok: np.ndarray  # condition (20) at every sliding finger, (...)
    positive_definite: np.ndarray  # condition 2 of the Appendix, (...)
    stable: np.ndarray  # all three, (...)

    @property
    def reason(self):
        """Why the grasp is or is not stable: the first condition that fails, or the smallest eigenvalue."""
        shape = self.stable.shape
        if shape == ():
            return self.reason_at(())
        out = np.empty(shape, dtype=object)
        for idx in np.ndindex(shape):
            out[idx] = self.reason_at(idx)
        return out

    def reason_at(self, index) -> str:
        """The reason for one grasp of the batch (index () for a single grasp)."""
        G, scale = self.gradient[index], self.gradient_scale[index]
        lam, vec = self.eigenvalues[index], self.eigenvectors[index]
        n = lam.shape[-1]
        off = ~(np.abs(G) <= EQUILIBRIUM_TOL * scale)  # the same test as in_equilibrium
        if np.any(off):
            k = int(np.argmax(np.where(off, np.abs(G) / scale, -1.0)))
            unit = "N m" if k == 2 else "N"
            return (f"not in equilibrium: G[{COORDINATES[k]}] = {G[k]:.6g} {unit} "
                    f"(tolerance {EQUILIBRIUM_TOL * scale[k]:.3g} {unit})")
        for (i, j), d in self.sliding_margin.items():
            if not d[index] > 0:
                return (f"sliding finger {self.grasp.finger_label(i, j)} violates condition (20): "
                        f"k_y - kappa~ f_x = {d[index]:.6g} N/m <= 0 (its spring's energy is not "
                        "a minimum along the surface, eq 17.b)")
        if not self.positive_definite[index]:
            v = np.array2string(clean(vec[:, 0], 1.0, VECTOR_NOISE), precision=4, suppress_small=True,
                                separator=", ")
            return (f"Hessian not positive definite: eigenvalue 1 of {n} is {lam[0]:.6g} <= 0, "
                    f"eigenvector {v}")
        return (f"stable: G = 0 and all {n} eigenvalues of the Hessian are positive "
                f"(smallest {lam[0]:.6g})")


def analyze(grasp: Grasp) -> Analysis:
    """Hessian, eigenvalues, G and the verdict, with the reason when unstable.

    >>> from graspstab.paper import example_grasp
    >>> analyze(example_grasp(3, kappa_co=30.0)).reason[:9]
    'stable: G'
    """
    shape = grasp.batch_shape
    H = hessian(grasp)
    finite = np.all(np.isfinite(H), (-1, -2))
    lam, vec = np.linalg.eigh(np.where(finite[..., None, None], H, 0.0))
    lam = np.where(finite[..., None], lam, np.nan)
    vec = sign_fixed(vec)
    G = np.broadcast_to(gradient(grasp), shape + (grasp.n_coordinates,))
    scale = np.broadcast_to(equilibrium_scale(grasp), G.shape)
    in_eq = np.all(np.abs(G) <= EQUILIBRIUM_TOL * scale, -1)
    margin = {(i, j): np.broadcast_to(sliding_denominator(fr), shape)
              for fr, (i, j, f) in zip(grasp_frames(grasp).fingers, grasp.fingers, strict=True) if not f.friction}
    sliding_ok = np.ones(shape, bool)
    for d in margin.values():
        sliding_ok = sliding_ok & (d > 0)
    with np.errstate(invalid="ignore"):
        pos = finite & (lam[..., 0] > POSITIVE_TOL * np.max(np.abs(lam), -1))
    return Analysis(grasp=grasp, hessian=H, eigenvalues=lam, eigenvectors=vec, gradient=G,
                    gradient_scale=scale, sliding_margin=margin, in_equilibrium=in_eq,
                    sliding_ok=sliding_ok, positive_definite=pos, stable=in_eq & sliding_ok & pos)


def is_stable(grasp: Grasp):
    """True when G = 0, condition (20) holds at every sliding finger and H is positive definite.

    A bool for a single grasp, an array of bool for a batch.

    >>> from graspstab.paper import example_grasp
    >>> is_stable(example_grasp(1, kappa_co=30.0)), is_stable(example_grasp(1, kappa_co=80.0))
    (True, False)
    """
    stable = analyze(grasp).stable
    return bool(stable) if stable.shape == () else stable


def first_zero(grasps_at, lo: float, hi: float, samples: int = 2001) -> float | None:
    """The first value in [lo, hi] of a parameter at which the smallest eigenvalue reaches zero.

    ``grasps_at(values)`` builds the batch of grasps at an array of values of
    the parameter.  The smallest eigenvalue is sampled at ``samples`` points
    (one batched call); the first sign change is refined by Brent's method
    (scipy.optimize.brentq) to 1e-9 absolute.  Returns ``lo`` when it is
    already <= 0 there and None when it stays positive on [lo, hi].
    """
    from scipy.optimize import brentq

    if not (np.isfinite(lo) and np.isfinite(hi) and lo < hi):
        raise ValueError(f"need finite lo < hi (got lo={lo}, hi={hi})")
    grid = np.linspace(lo, hi, samples)
    lam = eigenvalues(grasps_at(grid))[..., 0]
    if lam[0] <= 0:
        return float(lo)
    below = np.nonzero(lam <= 0)[0]
    if below.size == 0:
        return None
    k = below[0]
    if lam[k] == 0:
        return float(grid[k])

    def f(value):
        return float(eigenvalues(grasps_at(np.array(value)))[..., 0])

    return float(brentq(f, grid[k - 1], grid[k], xtol=1e-9, rtol=4 * np.finfo(float).eps))
