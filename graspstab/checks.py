"""The book's executed checks: the paper's claims, and the closed forms against the brute force.

Each function returns what it found, so that the book prints it and the
tests assert on it:

* :func:`section5_claims`: every statement of section 5 (and the claim of
  section 4.1.4 that friction at a finger never lowers stability), each
  with the numbers that decide it;
* :func:`taylor_remainders`: eq (37) as a statement about the exact energy;
* :func:`brute_force_differences`: the closed forms against
  :mod:`graspstab.brute_force`;
* :func:`reading_alternatives`: what the brute force says of the other
  ways to read the printed equations (the reading notes of
  :mod:`graspstab.hessians`).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from . import brute_force, hessians, paper
from .energy import potential_energy
from .frames import finger_frame
from .model import Grasp
from .report import number
from .stability import analyze


class Claim(NamedTuple):
    """A statement, whether it held, and the numbers that decided it."""

    statement: str
    held: bool
    evidence: str

    def __str__(self) -> str:
        return f"[{'holds' if self.held else 'FAILS'}] {self.statement}\n        {self.evidence}"


def section5_claims(kappa_co=None) -> list[Claim]:
    """The statements of section 5 (and of section 4.1.4) checked on the example.

    ``kappa_co`` is the axis of Figures 5-10 (default :data:`graspstab.paper.KAPPA_CO`).
    """
    kappa = paper.KAPPA_CO if kappa_co is None else np.asarray(kappa_co, float)
    lo, hi = float(kappa[0]), float(kappa[-1])
    crit = {c: paper.critical_curvature(c, lo, hi) for c in paper.CASES}
    claims = []

    analyses = {c: analyze(paper.example_grasp(c, kappa)) for c in paper.CASES}
    lam = {c: a.eigenvalues[..., 0] for c, a in analyses.items()}
    G = max(float(np.max(np.abs(a.gradient))) for a in analyses.values())
    claims.append(Claim(
        "Assumption 4): the example is in equilibrium, G = 0, in every case and at every kappa_co",
        all(bool(np.all(a.in_equilibrium)) for a in analyses.values()),
        f"largest |G_k| over the six cases and {kappa.size} values of kappa_co: below 1e-12 (N, N m): "
        f"{G < 1e-12}"))

    unstable = [1, 2, 4, 5]
    near50 = all(crit[c] is not None and 45.0 < crit[c] < 60.0 for c in unstable)
    claims.append(Claim(
        "Cases 1, 2, 4 and 5 (each with a sliding finger) become unstable around kappa_co > 50",
        near50,
        "critical kappa_co: " + ", ".join(
            f"case {c}: {crit[c]:.3f} 1/m" if crit[c] is not None else f"case {c}: none" for c in unstable)))

    stays = [3, 6]
    claims.append(Claim(
        f"Cases 3 and 6 (every finger rolling) stay stable for kappa_co in [{lo:g}, {hi:g}] 1/m",
        all(crit[c] is None for c in stays),
        ", ".join(f"case {c}: smallest eigenvalue at least {number(np.min(lam[c]), 4)}" for c in stays)))

    parts, ok = [], True
    for without, with_ in ((1, 4), (2, 5), (3, 6)):
        k = crit[without] if crit[without] is not None else np.inf
        stable = kappa < k - 1e-6  # clear of the boundary, where both smallest eigenvalues are 0
        gain = lam[with_][stable] - lam[without][stable]
        ok = ok and bool(np.all(gain >= -1e-9 * np.abs(lam[without][stable])))
        parts.append(f"case {with_} - case {without}: at least {number(np.min(gain), 3)}")
    claims.append(Claim(
        "Friction between the objects never lowers the smallest eigenvalue (cases 4-6 against 1-3 at "
        "equal kappa_co, wherever the grasp without it is stable)",
        ok, "; ".join(parts)))

    worst, rank_one = np.inf, True
    for c in paper.CASES:
        g = paper.example_grasp(c, kappa)
        for i, _, f in g.fingers:
            fr = finger_frame(g, i, f)
            lam_fd = np.linalg.eigvalsh(hessians.H_fd(fr))
            worst = min(worst, float(np.min(lam_fd[..., 0] / lam_fd[..., -1])))
            rank_one = rank_one and bool(np.all(np.abs(lam_fd[..., :-1]) <= 1e-9 * lam_fd[..., -1:]))
    claims.append(Claim(
        "Section 4.1.4: H^fd of eq (25) is positive semi-definite, so friction at a finger never "
        "lowers the Hessian",
        worst > -1e-9 and rank_one,
        f"every finger of every case at every kappa_co: H^fd has one positive eigenvalue and the others "
        f"zero to 1e-9 of it: {rank_one}"))
    return claims


def taylor_remainders(grasp: Grasp, direction, steps=(1.0, 0.5, 0.25, 0.125)) -> np.ndarray:
    """``abs(U(t d) - U(0) - t d.G - t^2/2 d.H.d)`` for each t: eq (37) says it shrinks like t^3."""
    d = np.asarray(direction, float)
    G, H = hessians.gradient(grasp), hessians.hessian(grasp)
    U0 = float(potential_energy(grasp, np.zeros_like(d)))
    out = []
    for t in steps:
        U = float(potential_energy(grasp, t * d))
        out.append(abs(U - U0 - t * d @ G - 0.5 * t**2 * d @ H @ d))
    return np.array(out)


def brute_force_differences(grasps) -> np.ndarray:
    """``max(abs(H_closed - H_brute)) / max(abs(H_brute))`` for each grasp."""
    return np.array([float(np.max(brute_force.relative_difference(hessians.hessian(g),
                                                                  brute_force.brute_force(g).hessian)))
                     for g in grasps])


# -- other readings of the printed equations ----------------------------------------------
def _finger_hessian_variant(frame, friction: bool, variant: str) -> np.ndarray:
    """H^fs or H^fr of one finger, written out from eqs (18)-(23) with one reading changed."""
    E, v_b = hessians.E_co(frame), hessians.V_B
    v_a = E[..., :, 2]
    if variant == "fs is friction":  # swap the two forms
        friction = not friction
    if friction:
        W, k = hessians.W_fr(frame), frame.K
        s_a, s_b = hessians.s_fr(frame)
        if variant == "R u1 . f unrotated":  # {R u1}{f} with f left in Sigma_fij
            Ru1 = frame.R_c[..., :, 0]
            dot = np.sum(Ru1 * frame.f, -1)
            s_a = hessians.s_fs(frame)[0] - frame.kappa_t / frame.kappa_c**2 * dot
    else:
        W, k = hessians.W_fs(frame), hessians.K_fs(frame)
        s_a, s_b = hessians.s_fs(frame)
    if variant == "no force terms":  # drop s_a and s_b: a stiffness without the initial forces
        s_a, s_b = 0.0 * s_a, 0.0 * s_b
    EW = E @ W
    H = np.einsum("...ik,...k,...jk->...ij", EW, k, EW) + s_a[..., None, None] * v_a[..., :, None] * v_a[..., None, :]
    vb = v_a if (variant == "v_bi is v_ai" and friction) else v_b
    return H + s_b[..., None, None] * vb[..., :, None] * vb[..., None, :]


#: The readings compared by :func:`reading_alternatives`, with what each changes.
ALTERNATIVES = {
    "as read here": "the reading notes of graspstab.hessians",
    "fs is friction": 'eq (18) for rolling and eq (22) for sliding fingers (the words after eq (20))',
    "v_bi is v_ai": "v_bi of eq (22) read as v_ai, the vector of the s_a term",
    "R u1 . f unrotated": "{R u1}{f} of eq (23) with f_ij left in the finger frame",
    "no force terms": "s_a and s_b dropped: the springs' stiffness alone, without the initial forces",
}


def reading_alternatives(grasp: Grasp) -> dict[str, float]:
    """For each reading in :data:`ALTERNATIVES`, its relative difference from the brute force."""
    ref = brute_force.brute_force(grasp).hessian
    out = {}
    for variant in ALTERNATIVES:
        H = sum(_finger_hessian_variant(finger_frame(grasp, i, f), f.friction, variant)
                for i, _, f in grasp.fingers)
        if grasp.object_friction:
            H = hessians.A @ H @ hessians.A.T
        out[variant] = float(np.max(brute_force.relative_difference(H, ref)))
    return out



def finger_curvature_readings(kappa_c=(25.0, 50.0, 100.0), lo: float = 1.0, hi: float = 100.0):
    """Critical kappa_co of every case for other readings of the objects' curvature at the fingers.

    The evidence for the reading of the lost Figure 4 (:mod:`graspstab.paper`):
    a pandas DataFrame, one row a value of kappa_c (1/m), one column a case;
    an entry is the critical kappa_co (1/m, 3 decimals), 'stable' when there
    is none in [lo, hi], or 'unstable at lo' when the grasp is unstable from the start.
    """
    import pandas as pd

    rows = {}
    for kc in kappa_c:
        row = {}
        for case in paper.CASES:
            k = paper.critical_curvature(case, lo, hi, kappa_c=kc)
            row[f"case {case}"] = ("stable" if k is None else f"unstable at {lo:g}" if k == lo else f"{k:.3f}")
        rows[f"kappa_c = {kc:g} 1/m"] = row
    return pd.DataFrame.from_dict(rows, orient="index")


def finite_difference_hessian(grasp: Grasp, steps=None) -> np.ndarray:
    """Central second differences of the exact energy U(epsilon) of :mod:`graspstab.energy`.

    A third route to H, through the paper's frame algebra (eqs 6-13) with
    the sliding fingers' beta found numerically (eq 17.a): it checks the
    brute force's own steps.  Default steps: 2 um for lengths, 20 urad for alpha_3.
    All stencil points are evaluated in one batched call.
    """
    n = grasp.n_coordinates
    h = np.full(n, 2e-6) if steps is None else np.asarray(steps, float)
    if steps is None:
        h[2] = 2e-5
    signs = np.array([[1, 1], [1, -1], [-1, 1], [-1, -1]], float)
    points = np.zeros((n, n, 4, n))
    for a in range(n):
        for b in range(n):
            points[a, b, :, a] += signs[:, 0] * h[a]
            points[a, b, :, b] += signs[:, 1] * h[b]
    U = potential_energy(grasp, points)
    return np.einsum("abk,k->ab", U, signs[:, 0] * signs[:, 1]) / (4 * np.outer(h, h))
