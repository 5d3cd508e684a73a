"""A grasp the paper's formulation could not analyse: two boxes, flat faces, flat-tipped fingers.

Two rectangular boxes side by side (box 1 on the left), each 2a wide and 2b
high with corners rounded to a radius rho, touch each other on slightly
crowned faces (curvature kappa_co, so that the contact between the boxes is a
point: two flat faces in contact would be a line).  Each box is held by four
fingers, the same way up and down:

* two round-tipped fingers (curvature kappa_f) press on its top and bottom
  faces, which are flat there (kappa_c = 0);
* two flat-tipped fingers (kappa_f = 0, pads) press on its two outer rounded
  corners (kappa_c = 1/rho), along the diagonals.

The fingers of box i are named i1 (top face), i2 (bottom face), i3 (upper
corner) and i4 (lower corner).

Every finger presses with f_x along the normal.  The grasp is symmetric
about the x axis and the pair is mirror-symmetric, so it is in equilibrium.
Frames: Sigma_oi at the centre of box i.  The symbols and frame names
are those of the notation page, :doc:`/book/notation`.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
import pandas as pd

from ..core.model import Contact, Finger, Grasp, GraspedObject
from ..core.stability import analyze, first_zero
from ..core.text import number
from ..errors import GraspError

#: The boxes' values (SI): half-width a, half-height b, corner radius, the crowned faces' curvature,
#: the round tips' curvature, the springs' stiffness and the fingers' force.
BOX = {"a": 0.02, "b": 0.015, "corner": 0.003, "kappa_co": 5.0, "kappa_f": 200.0, "k": 500.0, "f_x": 3.0}


class BoxCase(NamedTuple):
    """Where there is friction in a box grasp."""

    objects: bool  # friction between the boxes
    round_tips: bool  # friction at the round-tipped fingers (on the flat faces)
    flat_tips: bool  # friction at the flat-tipped fingers (on the rounded corners)


#: The friction cases analysed in the book, in the order of the paper's Table 1.
BOX_CASES = {
    1: BoxCase(False, False, False),
    2: BoxCase(False, True, False),
    3: BoxCase(False, True, True),
    4: BoxCase(True, False, False),
    5: BoxCase(True, True, False),
    6: BoxCase(True, True, True),
}


def box_pair(case: int, **overrides) -> Grasp:
    """The two-box grasp for a friction case of :data:`BOX_CASES`; overrides replace :data:`BOX`.

    Parameters
    ----------
    case : int
        The friction case, a key of :data:`BOX_CASES` (1 to 6).
    \\*\\*overrides : float
        Values of :data:`BOX` to replace, in SI units: ``a``, ``b`` and
        ``corner`` in m, ``kappa_co`` and ``kappa_f`` in 1/m, ``k`` in
        N/m, ``f_x`` in N.  ``kappa_co`` and ``kappa_f`` may also be
        arrays of one shape ``b``, which give a batch of grasps.

    Returns
    -------
    Grasp
        Box 1 and box 2, four fingers each (i1 top, i2 bottom, i3 upper
        corner, i4 lower corner); batch shape ``b`` when an override is
        an array, otherwise one grasp.

    Raises
    ------
    GraspError
        When ``case`` is not a key of :data:`BOX_CASES` or an override
        is not a key of :data:`BOX`.

    Examples
    --------
    >>> g = box_pair(2)
    >>> top, bottom = g.objects[0].fingers[:2]
    >>> [(f.name, float(f.curvature), float(f.finger_curvature))
    ...  for f in (top, bottom)]
    [('11', 0.0, 200.0), ('12', 0.0, 200.0)]
    """
    if case not in BOX_CASES:
        raise GraspError("case", f"must be one of {sorted(BOX_CASES)} (got {case!r})")
    unknown = set(overrides) - set(BOX)
    if unknown:
        raise GraspError(", ".join(sorted(unknown)), f"not a value of the box grasp (choose from {', '.join(BOX)})")
    p = {**BOX, **overrides}
    spec = BOX_CASES[case]
    a, b, rho = p["a"], p["b"], p["corner"]
    stiffness, force = [p["k"], p["k"]], [p["f_x"], 0.0]
    objects = []
    for i, side in ((0, -1.0), (1, 1.0)):  # box 1 is held from the left, box 2 from the right
        contact = Contact(position=[-side * a, 0.0], normal=[-side, 0.0], curvature=p["kappa_co"])
        fingers = []
        for name, y in (("1", 1.0), ("2", -1.0)):  # top and bottom faces
            fingers.append(Finger(position=[side * a / 2, y * b], normal=[0.0, y], curvature=0.0,
                                  finger_curvature=p["kappa_f"], stiffness=stiffness, force=force,
                                  friction=spec.round_tips, name=f"{i + 1}{name}"))
        for name, y in (("3", 1.0), ("4", -1.0)):  # upper and lower corners
            n = np.array([side, y]) / np.sqrt(2.0)
            centre = np.array([side * (a - rho), y * (b - rho)])
            fingers.append(Finger(position=centre + rho * n, normal=n, curvature=1.0 / rho,
                                  finger_curvature=0.0, stiffness=stiffness, force=force,
                                  friction=spec.flat_tips, name=f"{i + 1}{name}"))
        objects.append(GraspedObject(contact, tuple(fingers)))
    return Grasp(tuple(objects), object_friction=spec.objects)


def box_table(**overrides):
    """Every friction case of the box grasp: its verdict and its eigenvalues (a pandas DataFrame).

    Parameters
    ----------
    \\*\\*overrides : float
        Values of :data:`BOX` to replace, as in :func:`box_pair` (one
        grasp per case: floats, not arrays).

    Returns
    -------
    pandas.DataFrame
        One row per case of :data:`BOX_CASES`, indexed by ``case``:
        "w/" or "w/o" friction between the boxes, at the round tips and
        at the flat tips; the eigenvalues of H as text (4 significant
        digits each, rounding noise relative to the largest in
        magnitude printed as 0; mixed units N/m, N, N m); and
        ``stable`` (bool).
    """
    rows = []
    for case, spec in BOX_CASES.items():
        a = analyze(box_pair(case, **overrides))
        lam = a.eigenvalues
        scale = float(np.max(np.abs(lam)))
        rows.append({
            "case": case,
            "between the boxes": "w/" if spec.objects else "w/o",
            "round tips (faces)": "w/" if spec.round_tips else "w/o",
            "flat tips (corners)": "w/" if spec.flat_tips else "w/o",
            "eigenvalues of H": "  ".join(number(x, 4, scale) for x in lam),
            "stable": bool(a.stable),
        })
    return pd.DataFrame(rows).set_index("case")


def critical_crown(case: int, lo: float = 1.0, hi: float = 200.0, **overrides) -> float | None:
    """The crown curvature kappa_co (1/m) in [lo, hi] at which the box grasp first loses stability.

    Parameters
    ----------
    case : int
        The friction case, a key of :data:`BOX_CASES`.
    lo, hi : float
        The range of kappa_co searched, 1/m.
    \\*\\*overrides : float
        Other values of :data:`BOX`, as in :func:`box_pair` (a given
        ``kappa_co`` is replaced by the values searched).

    Returns
    -------
    float or None
        kappa_co in 1/m (refined to 1e-9 by
        :func:`graspstab.core.crossings.first_zero`): ``lo`` when the
        grasp is already unstable there, None when it stays stable on
        the whole range.
    """
    return first_zero(lambda k: box_pair(case, **{**overrides, "kappa_co": k}), lo, hi)


def box_outline(**overrides) -> np.ndarray:
    """The outline of a box in its own frame (m): a rectangle 2a x 2b with rounded corners, (k, 2).

    Parameters
    ----------
    \\*\\*overrides : float
        Values of :data:`BOX` to replace; ``a``, ``b`` and ``corner``
        (m) are used.

    Returns
    -------
    numpy.ndarray
        Shape ``(65, 2)``, m, in Sigma_oi: 16 points on each rounded
        corner, counterclockwise from the right edge's top end, and
        the first point again to close the curve.
    """
    p = {**BOX, **overrides}
    a, b, rho = p["a"], p["b"], p["corner"]
    pieces = []
    for cx, cy, start in ((a - rho, b - rho, 0.0), (-a + rho, b - rho, 0.5), (-a + rho, -b + rho, 1.0),
                          (a - rho, -b + rho, 1.5)):
        angle = np.pi * (start + np.linspace(0.0, 0.5, 16))
        pieces.append(np.stack([cx + rho * np.cos(angle), cy + rho * np.sin(angle)], -1))
    outline = np.concatenate(pieces)
    return np.vstack([outline, outline[:1]])
