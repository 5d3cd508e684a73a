"""Eqs (18)-(26) rearranged around the contact point, derived with sympy.

The paper puts Sigma_cij at the centre of the object's circle of curvature,
a distance 1/kappa_cij inward from the contact point c.  For a nearly flat
object that distance is huge; terms proportional to it, and to its square,
cancel in the Hessian, and in floating point their digits are lost.  For a
flat face (kappa_cij = 0) or a flat fingertip (kappa_fij = 0) the terms are
infinite.  Writing the centre as p = c - kappa_c^{-1} n and collecting
powers of 1/kappa_c removes every such term; :func:`identities` does that
with sympy and returns each rearranged piece next to the paper's.

The pieces, with w_t = [t; c x t], lambda = kappa_f / (kappa_c + kappa_f) and
D = k_y - kappa~ f_x (all in Sigma_coi):

* W^fs [0, 1]^T = w_t - kappa_c^{-1} e_3 and W^fr [0, 1]^T = w_t (eqs 19, 23);
* s^fs_a + K^fs_y kappa_c^{-2} = f_x (k_y / (kappa_c + kappa_f) - lambda f_x) / D - c.f;
* -K^fs_y kappa_c^{-1} = lambda f_x k_y / D;
* s^fr_a = f_x / (kappa_c + kappa_f) - c.f;
* w^fd = w_t - (lambda f_x / k_y) e_3 (eq 26).

:func:`graspstab.core.hessians.H_finger` and :func:`graspstab.core.assembly.hessian`
use these; each is finite for kappa_c = 0 or kappa_f = 0 (not both: that is
a line contact, outside the model) and free of cancellation near them.
"""

from __future__ import annotations

from functools import lru_cache
from typing import NamedTuple


class Identity(NamedTuple):
    """A piece of the paper's closed form, its rearrangement, and their difference."""

    name: str  # which piece, with its equation
    paper: object  # the paper's expression (sympy)
    contact_point: object  # the rearranged expression (sympy)
    difference: object  # paper - contact_point, simplified: 0 when the rearrangement is exact


@lru_cache(maxsize=1)
def identities() -> list[Identity]:
    """Each piece of eqs (19), (23), (26) in the paper's form and around the contact point.

    Symbols: kc, kf (curvatures), fx, ky (force, tangential stiffness), cx, cy
    (the contact point in Sigma_coi), the normal n = (nx, ny) with t = (-ny, nx),
    and cf = c . (coi f_ij).

    >>> all(i.difference == 0 for i in identities())
    True
    """
    import sympy as sp  # graspstab[verify]; sympy takes seconds to import, only for the derivation

    kc, kf, fx, ky, cx, cy, nx, ny, cf = sp.symbols("kappa_c kappa_f f_x k_y c_x c_y n_x n_y cf", real=True)
    c, n, t = sp.Matrix([cx, cy]), sp.Matrix([nx, ny]), sp.Matrix([-ny, nx])
    unit = {ny**2: 1 - nx**2}  # n is a unit vector

    def cross(a, b):
        return a[0] * b[1] - a[1] * b[0]

    kt = kc * kf / (kc + kf)  # kappa~ of eq (2)
    D = ky - kt * fx
    lam = kf / (kc + kf)
    p = c - n / kc  # coi p_cij: the centre of the object's circle, eq (2)
    s_a_fs = -cf + fx / kc  # s^fs_a = -p . f of eq (19), with p = c - n / kc and n . f = f_x
    K_fs_y = -kt * fx * ky / D  # eq (19)
    w_fs_y = sp.Matrix([t[0], t[1], cross(p, t)])  # W^fs [0, 1]^T, eq (19)
    w_fr_y = w_fs_y + sp.Matrix([0, 0, 1 / kc])  # eq (23)
    w_t = sp.Matrix([t[0], t[1], cross(c, t)])
    s_a_fr = s_a_fs - kt / kc**2 * fx  # eq (23)
    w_fd = w_fs_y + (D / (kc * ky)) * sp.Matrix([0, 0, 1])  # eq (26)

    def simplify(e):
        return sp.simplify(sp.expand(e).subs(unit))

    pieces = [
        ("W^fs [0,1]^T, eq (19)", w_fs_y, w_t - sp.Matrix([0, 0, 1 / kc])),
        ("W^fr [0,1]^T, eq (23)", w_fr_y, w_t),
        ("s^fs_a + K^fs_y / kappa_c^2, eqs (18)-(19)", s_a_fs + K_fs_y / kc**2,
         fx * (ky / (kc + kf) - lam * fx) / D - cf),
        ("-K^fs_y / kappa_c, eqs (18)-(19)", -K_fs_y / kc, lam * fx * ky / D),
        ("s^fr_a, eq (23)", s_a_fr, fx / (kc + kf) - cf),
        ("w^fd, eq (26)", w_fd, w_t - (lam * fx / ky) * sp.Matrix([0, 0, 1])),
    ]
    out = []
    for name, paper, rearranged in pieces:
        if hasattr(paper, "shape"):
            diff = (paper - rearranged).applyfunc(simplify)
            diff = 0 if diff == sp.zeros(*diff.shape) else diff
        else:
            diff = simplify(paper - rearranged)
        out.append(Identity(name, paper, rearranged, diff))
    return out


from ..core.args import check_module  # noqa: E402 - after the definitions it wraps

check_module(globals())
