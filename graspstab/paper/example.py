"""The numerical example of section 5: eqs (31)-(35), Table 1, Figures 5-10.

Two objects of the same shape, side by side: object 1 on the left, object 2
on the right, each held by two fingers (fingers 11, 12 on object 1 and 23,
24 on object 2).  Sigma_oi is at the centre of object i; every contact point
lies on the circle of radius r about it (eqs 31-33).

The text does not give the objects' normals and curvature at the finger
contacts: its Figure 4, which drew the objects, is lost.  This module reads
the objects there as the circle of radius r itself: radial outward normals
n_cij = [cos phi_ij, sin phi_ij] and curvature kappa_cij = 1/r (override it
with ``kappa_c``).  With that reading the example reproduces every statement
of section 5: G = 0; cases 1, 2, 4 and 5 lose stability near kappa_co = 50;
cases 3 and 6 stay stable; friction between the objects raises the smallest
eigenvalue (tests/test_paper.py, and the book's chapter 7).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
import pandas as pd

from ..core.model import Contact, Finger, Grasp, GraspedObject
from ..core.text import number
from ..errors import GraspError

#: The parameter values of eq (35) (SI units).
PARAMETERS = {"r": 0.02, "phi": np.pi / 3, "kappa_f": 200.0, "k": 500.0, "f_x": 3.0}
#: The kappa_co axis of Figures 5-10, 1/m (the paper's curves end near 100).
KAPPA_CO = np.linspace(1.0, 100.0, 397)
#: The overrides example_grasp accepts besides kappa_co (eq 35, and the objects' curvature at the fingers).
OVERRIDES = ("r", "phi", "kappa_f", "k", "f_x", "kappa_c")


class Case(NamedTuple):
    """One row of Table 1: where there is friction."""

    objects: bool  # friction between the two objects
    fingers: tuple[bool, bool, bool, bool]  # friction at fingers 11, 12, 23, 24
    figure: int  # the paper's figure of its eigenvalues


#: Table 1 of the paper.
CASES = {
    1: Case(False, (False, False, False, False), 5),
    2: Case(False, (True, False, False, True), 6),
    3: Case(False, (True, True, True, True), 7),
    4: Case(True, (False, False, False, False), 8),
    5: Case(True, (True, False, False, True), 9),
    6: Case(True, (True, True, True, True), 10),
}
#: The fingers of eq (33), each as (object index, name, phi_ij as a function of phi).
FINGERS = (
    (0, "11", lambda phi: np.pi - phi),
    (0, "12", lambda phi: np.pi + phi),
    (1, "23", lambda phi: phi),
    (1, "24", lambda phi: -phi),
)


def _case(case) -> Case:
    if case not in CASES:
        raise GraspError("case", f"must be one of 1-6 of Table 1 (got {case!r})")
    return CASES[case]


def example_grasp(case: int, kappa_co, **overrides) -> Grasp:
    """The 4-finger grasp of eqs (31)-(35) for a case of Table 1.

    ``kappa_co`` is the curvature of both objects at their contact (1/m).
    Keyword overrides replace the values of eq (35): ``r`` (m), ``phi``
    (rad), ``kappa_f`` (1/m), ``k`` (N/m), ``f_x`` (N), and ``kappa_c``, the
    objects' curvature at the finger contacts (default 1/r, see the module
    docstring).  Any of them, and kappa_co, may be arrays: they broadcast
    into a batch of grasps.

    >>> g = example_grasp(2, kappa_co=30.0)
    >>> [f.name for _, _, f in g.fingers], [f.friction for _, _, f in g.fingers]
    (['11', '12', '23', '24'], [True, False, False, True])
    >>> g.objects[0].fingers[0].position.round(4).tolist()
    [-0.01, 0.0173]
    """
    spec = _case(case)
    unknown = set(overrides) - set(OVERRIDES)
    if unknown:
        raise GraspError(", ".join(sorted(unknown)),
                         f"not a parameter of the example (choose from {', '.join(OVERRIDES)})")
    p = {**PARAMETERS, **overrides}
    r = np.asarray(p["r"], float)
    kappa_c = np.asarray(p.get("kappa_c", 1.0 / r), float)
    k, f_x = np.asarray(p["k"], float), np.asarray(p["f_x"], float)
    kappa_co = np.asarray(kappa_co, float)
    zero = np.zeros_like(f_x)
    objects = []
    for i, sign in ((0, 1.0), (1, -1.0)):
        contact = Contact(position=np.stack([sign * r, 0.0 * r], -1),  # eq (31)
                          normal=[sign, 0.0], curvature=kappa_co)
        fingers = []
        for (obj, name, phi_of), friction in zip(FINGERS, spec.fingers, strict=True):
            if obj != i:
                continue
            phi_ij = phi_of(np.asarray(p["phi"], float))  # eq (33)
            n = np.stack([np.cos(phi_ij), np.sin(phi_ij)], -1)
            fingers.append(Finger(
                position=np.asarray(r)[..., None] * n,  # eq (32)
                normal=n, curvature=kappa_c, finger_curvature=p["kappa_f"],
                stiffness=np.stack([k, k], -1), force=np.stack([f_x, zero], -1),  # eq (34)
                friction=friction, name=name))
        objects.append(GraspedObject(contact, tuple(fingers)))
    return Grasp(tuple(objects), object_friction=spec.objects)


def hessian_expression(case: int) -> str:
    """The 'Hessian of the grasp' entry of Table 1, from the case's friction pattern.

    >>> hessian_expression(5)
    'A(H11^fr + H12^fs + H23^fs + H24^fr)A^T'
    """
    spec = _case(case)
    terms = " + ".join(f"H{name}^{'fr' if fr else 'fs'}"
                       for (_, name, _), fr in zip(FINGERS, spec.fingers, strict=True))
    return f"A({terms})A^T" if spec.objects else terms


def table1() -> pd.DataFrame:
    """Table 1 of the paper, built from :data:`CASES`.

    Columns: Case, between two objects, Finger 1-4 (between object and
    finger), Hessian of the grasp, Figure No.; 'w/' is with friction, 'w/o'
    without.

    >>> table1().loc[1, "Hessian of the grasp"]
    'H11^fr + H12^fs + H23^fs + H24^fr'
    """
    def w(flag):
        return "w/" if flag else "w/o"

    rows = []
    for n, spec in CASES.items():
        row = {"Case": n, "between two objects": w(spec.objects)}
        row.update({f"Finger {j + 1}": w(fr) for j, fr in enumerate(spec.fingers)})
        row["Hessian of the grasp"] = hessian_expression(n)
        row["Figure No."] = spec.figure
        rows.append(row)
    return pd.DataFrame(rows)


def sweep(case: int, kappa_co, **overrides) -> np.ndarray:
    """Every eigenvalue of the case's Hessian at each kappa_co: one batched call.

    Returns shape kappa_co.shape + (n,), ascending along the last axis
    (n = 5 for cases 1-3, 4 for cases 4-6).
    """
    from ..core.stability import eigenvalues

    return eigenvalues(example_grasp(case, np.asarray(kappa_co, float), **overrides))


def smallest_eigenvalue(case: int, kappa_co, **overrides) -> np.ndarray:
    """The smallest eigenvalue of the case's Hessian at each kappa_co."""
    return sweep(case, kappa_co, **overrides)[..., 0]


def critical_curvature(case: int, lo: float = 1.0, hi: float = 100.0, samples: int = 2001,
                       **overrides) -> float | None:
    """The kappa_co in [lo, hi] at which the smallest eigenvalue first reaches zero.

    The smallest eigenvalue is sampled at ``samples`` points (one batched
    call); the first sign change found is refined by Brent's bracketing
    method (scipy.optimize.brentq) to 1e-9 1/m.  Returns ``lo`` when the
    grasp is already unstable there, and None when the smallest eigenvalue
    stays positive over [lo, hi] (a zero touched between two samples
    without a change of sign is not seen).

    >>> round(critical_curvature(1), 3) > 40.0
    True
    """
    from ..core.stability import first_zero

    if not (np.isfinite(lo) and np.isfinite(hi) and 0 < lo < hi):
        raise GraspError("lo, hi", f"need 0 < lo < hi (got lo={lo}, hi={hi})")
    return first_zero(lambda kappa: example_grasp(case, kappa, **overrides), lo, hi, samples)


#: kappa_co (1/m) at which the book prints the numbers behind each figure.
FIGURE_SAMPLES = (5.0, 25.0, 45.0, 55.0, 75.0, 95.0)


def figure_numbers(case: int, kappa_co=FIGURE_SAMPLES, **overrides) -> str:
    """The numbers behind the case's figure, as text: eigenvalues at a few kappa_co, the critical one.

    Five significant digits; rounding noise (below 1e-10 of the largest
    eigenvalue at that kappa_co) prints as 0.

    >>> print(figure_numbers(6, kappa_co=(30.0,)).splitlines()[1])
    kappa_co =  30.0 1/m: 2.088  433.66  2000  2025.5
    """
    spec = _case(case)
    kappa = np.asarray(kappa_co, float)
    lam = sweep(case, kappa, **overrides)
    lines = [f"Figure {spec.figure}, case {case}: eigenvalues of H, ascending (5 significant digits)"]
    for k, row in zip(kappa, lam, strict=True):
        scale = float(np.max(np.abs(row)))
        lines.append(f"kappa_co = {k:5.1f} 1/m: " + "  ".join(number(x, 5, scale) for x in row))
    crit = critical_curvature(case, **overrides)
    lines.append("critical kappa_co in [1, 100] 1/m: "
                 + (f"{crit:.6f} 1/m" if crit is not None else "none (stable throughout)"))
    return "\n".join(lines)
