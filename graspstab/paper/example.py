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

The symbols are those of :doc:`/book/notation`.  Eigenvalues of H are in
its mixed units (its entries are in N/m, N and N m, by the pair of
parameters).
"""

from __future__ import annotations

from typing import TYPE_CHECKING, NamedTuple

import numpy as np

from ..core import model
from ..core.frames import grasp_frames
from ..core.hessians import A, E_co
from ..core.model import Contact, Finger, Grasp, GraspedObject
from ..core.stability import Crossing, analyze, crossing, eigenvalues
from ..errors import GraspError, UndecidedError, UsageError, describe

if TYPE_CHECKING:
    import pandas as pd

#: The parameter values of eq (35) (SI units).
PARAMETERS = {"r": 0.02, "phi": np.pi / 3, "kappa_f": 200.0, "k": 500.0, "f_x": 3.0}
#: The kappa_co axis of Figures 5-10, 1/m: from 0.5 (low enough to show the branch that falls to
#: zero with kappa_co) to 100, in steps of 0.25.  This book's choice: the paper's figures are lost and
#: its text gives no range of kappa_co (only "around kappa_co > 50").
KAPPA_CO = np.linspace(0.5, 100.0, 399)
#: The overrides example_grasp accepts besides kappa_co (eq 35, and the objects' curvature at the fingers).
OVERRIDES = ("r", "phi", "kappa_f", "k", "f_x", "kappa_c")
#: The objects' mass for ``graspstab.dynamics`` (the paper needs none), kg: each object a uniform disk of
#: radius r about Sigma_oi, the circle of eq (32) on which its contacts lie; an aluminium disk of radius 20 mm
#: and 15 mm thick weighs 2700 kg/m^3 x pi (0.02 m)^2 x 0.015 m = 0.051 kg.
MASS = 0.05
#: The overrides of the objects' inertia: ``mass`` (kg, default MASS), ``moment_of_inertia`` (kg m^2 about
#: the centre of mass, default that of the disk, mass r^2 / 2); the centre of mass is Sigma_oi's origin.
INERTIA_OVERRIDES = ("mass", "moment_of_inertia")
#: The accepted range of kappa_co and of each override (SI units): (lo, hi, unit, why), from the model's ranges
#: (:mod:`graspstab.core.model`); kappa_c + kappa_f must besides be at least ``model.MIN_CURVATURE_SUM``.
RANGES = {
    "kappa_co": (model.MIN_CONTACT_CURVATURE, model.MAX_CURVATURE, "1/m",
                 "a radius of curvature from 1 nm to 1000 km (0, a flat contact, is outside the model)"),
    "r": (1.0 / model.MAX_CURVATURE, model.MAX_LENGTH, "m", "objects from 1 nm to 1 km in size"),
    "phi": (-2.0 * np.pi, 2.0 * np.pi, "rad", "an angle within one turn either way"),
    "kappa_f": (-model.MAX_CURVATURE, model.MAX_CURVATURE, "1/m", "a radius of curvature of at least 1 nm"),
    "kappa_c": (-model.MAX_CURVATURE, model.MAX_CURVATURE, "1/m", "a radius of curvature of at least 1 nm"),
    "k": (*model.STIFFNESS_RANGE, "N/m", "from a hair spring to far stiffer than any real contact"),
    "f_x": (0.0, model.MAX_FORCE, "N", "a fingertip can only press, and never with more than a billion newtons"),
}


def check_parameter(name: str, values, what: str | None = None, flat_ok: bool = False) -> np.ndarray:
    """kappa_co or an override as a float array, checked against :data:`RANGES` (GraspError naming ``what``).

    Parameters
    ----------
    name : str
        A key of :data:`RANGES`: ``kappa_co`` or an override of
        :data:`OVERRIDES`.
    values : float or array_like
        In the unit of :data:`RANGES` (1/m, m, rad, N/m or N).
    what : str or None
        The name the error gives (None: ``name``).
    flat_ok : bool
        Let 0 through (kappa_co = 0: a stability map leaves it blank).

    Returns
    -------
    numpy.ndarray
        The values as a read-only float array, same shape.

    Raises
    ------
    GraspError
        When a value is not finite or lies outside its range.

    Examples
    --------
    >>> check_parameter("r", 0.0)
    Traceback (most recent call last):
    ...
    graspstab.errors.GraspError: r: must be between 1e-09 and 1000 m ...
    """
    what = what or name
    arr = model.as_float_array(values, what)
    if not np.all(np.isfinite(arr)):
        raise GraspError(what, f"must be finite (got {model.first_bad(~np.isfinite(arr), arr)})")
    lo, hi, unit, why = RANGES[name]
    bad = (arr < lo) | (arr > hi)
    if flat_ok:
        bad &= arr != 0
    if np.any(bad):  # the value, and its index in a batch
        raise GraspError(what, f"must be between {lo:g} and {hi:g} {unit}{' (or 0)' if flat_ok else ''} "
                         f"(got {model.first_bad(bad, arr)}): {why}")
    return arr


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
    return CASES[check_case(case)]


def check_case(case) -> int:
    """The case number of Table 1, checked (GraspError naming ``case``).

    Parameters
    ----------
    case : int
        1 to 6 (a bool, another number or another type: GraspError).

    Returns
    -------
    int

    Examples
    --------
    >>> check_case(2)
    2
    """
    if isinstance(case, bool) or not isinstance(case, int | np.integer) or case not in CASES:
        raise GraspError("case", f"must be one of 1-6 of Table 1 (got {describe(case)})")
    return int(case)


def parameter_values(overrides: dict, varied: tuple = ()) -> dict:
    """Every parameter of the example that is not ``varied``: eq (35), the overrides, and the objects'
    curvature at the fingers, kappa_c = 1/r unless given (the reading of the lost Figure 4).

    The one place the example's defaults are resolved (SI units, as given: no check here).

    Parameters
    ----------
    overrides : dict
        Name -> value replacing eq (35)'s (SI units).
    varied : tuple of str
        Names left out of the result (the parameter a sweep varies); with
        ``r`` among them, kappa_c is not filled in.

    Returns
    -------
    dict
        Name -> value: ``r`` (m), ``phi`` (rad), ``kappa_f`` (1/m),
        ``k`` (N/m), ``f_x`` (N), ``kappa_c`` (1/m), and any other
        override as given.

    Examples
    --------
    >>> parameter_values({"r": 0.025})["kappa_c"]
    40.0
    """
    values = {**PARAMETERS, **overrides}
    if "kappa_c" not in values and "r" not in varied:
        values["kappa_c"] = 1.0 / values["r"]
    return {name: value for name, value in values.items() if name not in varied}


def example_grasp(case: int, kappa_co, *, inertia: bool = False, **overrides) -> Grasp:
    """The 4-finger grasp of eqs (31)-(35) for a case of Table 1.

    ``kappa_co`` is the curvature of both objects at their contact (1/m).
    Keyword overrides replace the values of eq (35): ``r`` (m), ``phi``
    (rad), ``kappa_f`` (1/m), ``k`` (N/m), ``f_x`` (N), and ``kappa_c``, the
    objects' curvature at the finger contacts (default 1/r, see the module
    docstring).  Any of them, and kappa_co, may be arrays: they broadcast
    into a batch of grasps.  With ``inertia`` (or an override of
    :data:`INERTIA_OVERRIDES`) the objects carry the mass properties that
    ``graspstab.dynamics`` needs: uniform disks of radius r of mass
    :data:`MASS`; without, none (the statics of the paper need none).

    Parameters
    ----------
    case : int
        A case of Table 1, 1 to 6 (else GraspError).
    kappa_co : float or array_like
        kappa_co1 = kappa_co2, 1/m (0 or out of :data:`RANGES`:
        GraspError).
    inertia : bool
        Give the objects mass properties.
    \\*\\*overrides : float or array_like
        ``r`` (m), ``phi`` (rad), ``kappa_f`` (1/m), ``k`` (N/m, both
        k_x and k_y), ``f_x`` (N), ``kappa_c`` (1/m); ``mass`` (kg) and
        ``moment_of_inertia`` (kg m^2) imply inertia.

    Returns
    -------
    Grasp
        Fingers 11, 12 on object 1 and 23, 24 on object 2; batch shape
        ``b``, kappa_co and the overrides broadcast (``()`` when all
        are numbers).

    Examples
    --------
    >>> g = example_grasp(2, kappa_co=30.0)
    >>> fingers = [f for _, _, f in g.fingers]
    >>> [f.name for f in fingers], [f.friction for f in fingers]
    (['11', '12', '23', '24'], [True, False, False, True])
    >>> g.objects[0].fingers[0].position.round(4).tolist()
    [-0.01, 0.0173]
    """
    spec = _case(case)
    masses = {name: overrides.pop(name) for name in INERTIA_OVERRIDES if name in overrides}
    unknown = set(overrides) - set(OVERRIDES)
    if unknown:
        raise GraspError(", ".join(sorted(unknown)),
                         f"not a parameter of the example (choose from {', '.join(OVERRIDES + INERTIA_OVERRIDES)})")
    p = parameter_values({name: check_parameter(name, value) for name, value in {**PARAMETERS, **overrides}.items()})
    r, kappa_c = p["r"], p["kappa_c"]
    total = kappa_c + p["kappa_f"]
    if np.any((kappa_c == 0) & (p["kappa_f"] == 0)):
        raise GraspError("kappa_c, kappa_f", "both 0: a flat fingertip on a flat face is a line contact, outside "
                         "the point-contact model")
    if np.any(total < model.MIN_CURVATURE_SUM):
        bad = f"{total[total < model.MIN_CURVATURE_SUM].flat[0]:g}"
        raise GraspError("kappa_c + kappa_f", f"must be at least {model.MIN_CURVATURE_SUM:g} 1/m (got {bad}): "
                         + ("the fingertip cannot touch the object at a single point" if float(bad) <= 0 else
                            "flatter together, fingertip and object make a line contact in all but name"))
    k, f_x = p["k"], p["f_x"]
    kappa_co = check_parameter("kappa_co", kappa_co, flat_ok=True)
    if np.any(kappa_co == 0):
        raise GraspError("kappa_co", "0 (a flat contact between the objects) is outside the model: eq (6) turns "
                         "each object about its centre of curvature there, which a flat surface does not have, "
                         "and two flats in contact cannot roll on each other")
    zero = np.zeros_like(f_x)
    mass_properties = None
    if inertia or masses:  # uniform disks of radius r about Sigma_oi
        mass = model.as_float_array(masses.get("mass", MASS), "mass")
        moment = masses.get("moment_of_inertia", 0.5 * mass * r * r)
        mass_properties = model.Inertia(mass=mass, moment=moment, centre=np.zeros(2))
    objects = []
    for i, sign in ((0, 1.0), (1, -1.0)):
        contact = Contact(position=np.stack([sign * r, 0.0 * r], -1),  # eq (31)
                          normal=[sign, 0.0], curvature=kappa_co)
        fingers = []
        for (obj, name, phi_of), friction in zip(FINGERS, spec.fingers, strict=True):
            if obj != i:
                continue
            phi_ij = phi_of(p["phi"])  # eq (33)
            n = np.stack([np.cos(phi_ij), np.sin(phi_ij)], -1)
            fingers.append(Finger(
                position=np.asarray(r)[..., None] * n,  # eq (32)
                normal=n, curvature=kappa_c, finger_curvature=p["kappa_f"],
                stiffness=np.stack([k, k], -1), force=np.stack([f_x, zero], -1),  # eq (34)
                friction=friction, name=name))
        objects.append(GraspedObject(contact, tuple(fingers), mass_properties))
    return Grasp(tuple(objects), object_friction=spec.objects)


def hessian_latex(case: int) -> str:
    """The 'Hessian of the grasp' entry of Table 1 typeset, as LaTeX (also matplotlib's mathtext).

    Parameters
    ----------
    case : int
        A case of Table 1, 1 to 6 (else GraspError).

    Returns
    -------
    str
        LaTeX without the ``$`` delimiters.

    Examples
    --------
    >>> hessian_latex(5)
    'A(H^{fr}_{11} + H^{fs}_{12} + H^{fs}_{23} + H^{fr}_{24})A^T'
    """
    spec = _case(case)
    terms = " + ".join(f"H^{{{'fr' if fr else 'fs'}}}_{{{name}}}"
                       for (_, name, _), fr in zip(FINGERS, spec.fingers, strict=True))
    return f"A({terms})A^T" if spec.objects else terms


def hessian_expression(case: int) -> str:
    """The 'Hessian of the grasp' entry of Table 1, from the case's friction pattern.

    Parameters
    ----------
    case : int
        A case of Table 1, 1 to 6 (else GraspError).

    Returns
    -------
    str
        Plain text, as Table 1 prints it (``H11^fr + ...``).

    Examples
    --------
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

    Returns
    -------
    pandas.DataFrame
        Six rows (index 0-5, cases 1-6), the columns above.

    Examples
    --------
    >>> table1().loc[1, "Hessian of the grasp"]
    'H11^fr + H12^fs + H23^fs + H24^fr'
    """
    import pandas as pd  # pandas only when a table is asked for: `python -m graspstab analyze` starts without it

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


def _two_lines(latex: str) -> str:
    """``latex`` as two pieces of inline math split after its second term, so that a narrow page can
    break the line there (one piece of math never breaks): ``$a + b$ ${} + c + d$``."""
    terms = latex.split(" + ")
    return f"${' + '.join(terms[:2])}$ ${{}} + {' + '.join(terms[2:])}$"


class Table1Display:
    """Table 1 as the book shows it: a Markdown table whose Hessian column is typeset ($H^{fs}_{11} + ...$),
    in two pieces of math that a narrow page can put on two lines.

    Jupyter shows it through ``_repr_markdown_`` (the book's notebooks render that Markdown as MyST,
    so the math is typeset in the HTML and in the PDF); ``str`` gives the same Markdown.
    ``frame`` is :func:`table1`, the DataFrame, unchanged (its Hessian column in ASCII).
    """

    def __init__(self):
        self.frame = table1()

    def _repr_markdown_(self) -> str:
        t = self.frame
        head = "| " + " | ".join(t.columns) + " |"
        rule = "|" + "|".join(":---:" if c != "Hessian of the grasp" else ":---" for c in t.columns) + "|"
        rows = []
        for _, row in t.iterrows():
            cells = [_two_lines(hessian_latex(int(row['Case']))) if c == "Hessian of the grasp" else str(row[c])
                     for c in t.columns]
            rows.append("| " + " | ".join(cells) + " |")
        return "\n".join([head, rule, *rows])

    __str__ = _repr_markdown_

    def __repr__(self) -> str:
        return self.frame.to_string(index=False)


def table1_display() -> Table1Display:
    """Table 1 for display, its Hessian column typeset (see :class:`Table1Display`).

    Returns
    -------
    Table1Display

    Examples
    --------
    >>> row = str(table1_display()).splitlines()[2].split(" | ")
    >>> row[:6]
    ['| 1', 'w/o', 'w/o', 'w/o', 'w/o', 'w/o']
    >>> row[6:]
    ['$H^{fs}_{11} + H^{fs}_{12}$ ${} + H^{fs}_{23} + H^{fs}_{24}$', '5 |']
    """
    return Table1Display()


def kinetic_metric(grasp: Grasp) -> np.ndarray:
    """The objects' kinetic energy as a metric of the motion: M0 of T = 1/2 eps_dot^T M0 eps_dot, (..., n, n).

    Needs the objects' inertia (``example_grasp(..., inertia=True)``).  To first order object i
    moves by E_coi^T alpha = [delta x_coi; delta zeta_coi] (eq 6, Sigma_coi's axes), so its centre
    of mass g_i (at the arm a_i from Sigma_coi's origin) moves by delta x_coi + delta zeta_coi J a_i,
    J the quarter turn; M0 = sum_i E_coi B_i^T diag(m_i, m_i, I_i) B_i E_coi^T with B_i that map,
    and A M0 A^T when the objects roll (eq 29: the same kinetic energy on the motions left).
    Units kg (two lengths), kg m (a length and alpha_3), kg m^2 (alpha_3 twice).  One metric for
    both parameterisations: with it, eigenvalues of H v = w M0 v do not depend on the coordinates.

    Parameters
    ----------
    grasp : Grasp
        A grasp with inertia (else GraspError), batch shape ``b``.

    Returns
    -------
    numpy.ndarray
        M0, shape ``(*b, n, n)``, n = 5 or 4 (objects rolling); kg,
        kg m and kg m^2 as above.

    Examples
    --------
    >>> M0 = kinetic_metric(example_grasp(1, 30.0, inertia=True))
    >>> print(f"{M0[0, 0]:.3f} kg")  # alpha_1 moves both: m_1 + m_2
    0.100 kg
    """
    if any(o.inertia is None for o in grasp.objects):
        raise GraspError("inertia", "the objects carry no mass properties: build the grasp with inertia=True")
    batch = grasp.batch_shape
    M = np.zeros(batch + (5, 5))
    for frame, obj in zip(grasp_frames(grasp).objects, grasp.objects, strict=True):
        R_T = np.swapaxes(frame.o_R_co, -1, -2)
        arm = np.einsum("...ij,...j->...i", R_T, np.asarray(obj.inertia.centre, float) - frame.o_p_co)
        B = np.zeros(batch + (3, 3))  # rows: the centre's two velocity components, the turn
        B[..., 0, 0] = B[..., 1, 1] = B[..., 2, 2] = 1.0
        B[..., 0, 2], B[..., 1, 2] = -arm[..., 1], arm[..., 0]
        m = np.broadcast_to(obj.inertia.mass, batch)
        D = np.zeros(batch + (3, 3))
        D[..., 0, 0] = D[..., 1, 1] = m
        D[..., 2, 2] = np.broadcast_to(obj.inertia.moment, batch)
        EB = E_co(frame) @ np.swapaxes(B, -1, -2)  # (5, 3): alpha -> (velocity of g_i, turn)
        M = M + EB @ D @ np.swapaxes(EB, -1, -2)
    return A @ M @ A.T if grasp.object_friction else M


def sweep(case: int, kappa_co, **overrides) -> np.ndarray:
    """Every eigenvalue of the case's Hessian at each kappa_co: one batched call.

    Parameters
    ----------
    case : int
        A case of Table 1, 1 to 6 (else GraspError).
    kappa_co : float or array_like
        1/m.
    \\*\\*overrides : float or numpy.ndarray
        Values replacing those of eq (35), as for :func:`example_grasp`
        (``r``, ``phi``, ``kappa_f``, ``k``, ``f_x``, ``kappa_c``).

    Returns
    -------
    numpy.ndarray
        Shape ``(*b, n)``, b the batch shape of kappa_co and the
        overrides broadcast, n = 5 for cases 1-3 and 4 for cases 4-6;
        ascending along the last axis; in H's mixed units (module
        docstring); NaN where H is not finite.
    """
    return eigenvalues(example_grasp(case, np.asarray(kappa_co, float), **overrides))


def smallest_eigenvalue(case: int, kappa_co, **overrides) -> np.ndarray:
    """The smallest eigenvalue of the case's Hessian at each kappa_co.

    Parameters
    ----------
    case : int
        A case of Table 1, 1 to 6 (else GraspError).
    kappa_co : float or array_like
        1/m.
    \\*\\*overrides : float or numpy.ndarray
        Values replacing those of eq (35), as for :func:`example_grasp`
        (``r``, ``phi``, ``kappa_f``, ``k``, ``f_x``, ``kappa_c``).

    Returns
    -------
    numpy.ndarray
        Shape ``b`` (as :func:`sweep`), in H's mixed units.
    """
    return sweep(case, kappa_co, **overrides)[..., 0]


def critical_curvature(case: int, lo: float = 1.0, hi: float = 100.0, samples: int = 2001,
                       **overrides) -> float | None:
    """The kappa_co in [lo, hi] at which the smallest eigenvalue first reaches zero.

    The verdict is sampled at ``samples`` points (one batched call); the
    first change from stable to not stable is refined by
    :func:`graspstab.core.crossings.first_crossings` (Chandrupatla's bracketing
    method, scipy.optimize.elementwise.find_root) to 1e-10 1/m.  Returns ``lo`` when the
    grasp is already unstable there (also when a sliding finger violates
    condition (20), which does not depend on kappa_co: then no kappa_co is
    stable), and None when the smallest eigenvalue stays positive over
    [lo, hi] (a zero touched between two samples without a change of sign is
    not seen).  ``lo`` and ``hi`` must lie in ``RANGES["kappa_co"]``.

    Where float64 cannot decide the verdict (:func:`critical_crossing` lists
    those ranges) before the first kappa_co decided unstable, the answer is
    not known: :class:`graspstab.errors.UndecidedError` is raised, naming the
    ranges, rather than None (stable, which was not found) or a value that
    would only be an upper bound.

    Parameters
    ----------
    case : int
        A case of Table 1, 1 to 6 (else GraspError).
    lo, hi : float
        The range searched, 1/m.
    samples : int
        How many kappa_co are sampled, 2 to 1000000.
    \\*\\*overrides : float or numpy.ndarray
        Values replacing those of eq (35), as for :func:`example_grasp`
        (``r``, ``phi``, ``kappa_f``, ``k``, ``f_x``, ``kappa_c``);
        numbers here, one grasp per sampled kappa_co.

    Returns
    -------
    float or None
        The critical kappa_co, 1/m.

    Raises
    ------
    UndecidedError
        As above.
    UsageError
        For a bad range or number of samples.

    Examples
    --------
    >>> round(critical_curvature(1), 3) > 40.0
    True
    """
    c = critical_crossing(case, lo, hi, samples, **overrides)
    before = [r for r in c.undecided if c.value is None or r[0] < c.value]
    if before:
        spans = ", ".join(f"[{a:.10g}, {b:.10g}]" for a, b in before[:3]) + (", ..." if len(before) > 3 else "")
        known = (f"the first kappa_co decided unstable is {c.value:.10g} 1/m" if c.value is not None
                 else f"no kappa_co in [{float(lo):g}, {float(hi):g}] is decided unstable")
        raise UndecidedError("kappa_co", f"case {case}: float64 cannot decide the verdict for kappa_co in {spans} "
                             f"1/m, so where the grasp stops being stable is not known ({known})")
    return c.value


def critical_crossing(case: int, lo: float = 1.0, hi: float = 100.0, samples: int = 2001, **overrides):
    """:func:`critical_curvature` with the ranges of kappa_co where float64 cannot decide the verdict.

    Parameters
    ----------
    case : int
        A case of Table 1, 1 to 6 (else GraspError).
    lo, hi : float
        The range searched, 1/m, within ``RANGES["kappa_co"]`` (else
        UsageError).
    samples : int
        How many kappa_co are sampled, 2 to 1000000.
    \\*\\*overrides : float or numpy.ndarray
        Values replacing those of eq (35), as for :func:`example_grasp`
        (``r``, ``phi``, ``kappa_f``, ``k``, ``f_x``, ``kappa_c``).

    Returns
    -------
    Crossing
        A :class:`graspstab.core.crossings.Crossing`: ``value`` (as
        critical_curvature returns it, 1/m, or None) and ``undecided``,
        the (from, to) ranges of kappa_co, 1/m, where the sampled
        verdict is undecided.
    """
    k_lo, k_hi = RANGES["kappa_co"][:2]
    try:
        lo, hi = float(lo), float(hi)
    except (TypeError, ValueError, OverflowError):
        raise UsageError("lo, hi", f"must be numbers (got {describe(lo)}, {describe(hi)})") from None
    if not (np.isfinite(lo) and np.isfinite(hi) and 0 < lo < hi):
        raise UsageError("lo, hi", f"need 0 < lo < hi (got lo={lo}, hi={hi})")
    if not k_lo <= lo < hi <= k_hi:
        raise UsageError("lo, hi", f"need {k_lo:g} <= lo < hi <= {k_hi:g} 1/m (got lo={lo:g}, hi={hi:g}): "
                         f"kappa_co is {RANGES['kappa_co'][3]}")
    if isinstance(samples, bool) or not isinstance(samples, int | np.integer) or not 2 <= samples <= 10**6:
        raise UsageError("samples", f"must be a whole number from 2 to 1000000 (got {describe(samples)})")
    if not analyze(example_grasp(case, lo, **overrides)).sliding_ok:  # condition (20) does not depend on kappa_co
        return Crossing(float(lo), ())  # a sliding finger violates condition (20): not stable at any kappa_co
    return crossing(lambda kappa: example_grasp(case, kappa, **overrides), lo, hi, samples)


#: kappa_co (1/m) at which the book prints the numbers behind each figure (points of KAPPA_CO).
FIGURE_SAMPLES = (0.5, 5.0, 25.0, 45.0, 55.0, 75.0, 95.0)


def figure_numbers(case: int, kappa_co=FIGURE_SAMPLES, **overrides) -> str:
    """The numbers behind the case's figure, as text: its branches' motions and values at a few kappa_co,
    their zero crossings, the number of unstable modes where, the critical kappa_co.

    Each column is one branch of the figure (a colour: an eigenvalue followed by its
    eigenvector, :func:`graspstab.paper.figures.branches`, named by its motion), numbered
    ascending at the figure's first kappa_co; five significant digits; rounding noise (below
    1e-10 of the largest eigenvalue at that kappa_co) prints as 0.  The samples must be
    points of :data:`KAPPA_CO`.

    Parameters
    ----------
    case : int
        A case of Table 1, 1 to 6 (else GraspError).
    kappa_co : sequence of float
        The kappa_co of the rows, 1/m, points of :data:`KAPPA_CO`.
    \\*\\*overrides : float or numpy.ndarray
        Values replacing those of eq (35), as for :func:`example_grasp`
        (``r``, ``phi``, ``kappa_f``, ``k``, ``f_x``, ``kappa_c``).

    Returns
    -------
    str
        Several lines: a title, the table of
        :func:`graspstab.paper.figures.branch_numbers`, the critical
        kappa_co in [0.5, 100] 1/m.

    Examples
    --------
    >>> lines = figure_numbers(6, kappa_co=(30.0,)).splitlines()
    >>> print(lines[3]); print(lines[6])
    branch 3: sideways shift
             30.00     433.66      2.088       2000     2025.5
    """
    from .figures import branch_numbers  # figures imports this module, and matplotlib: only when asked for

    spec = _case(case)
    lo, hi = float(KAPPA_CO[0]), float(KAPPA_CO[-1])
    crit = critical_curvature(case, lo, hi, **overrides)
    return "\n".join([
        f"Figure {spec.figure}, case {case}: eigenvalues of H by branch (5 significant digits)",
        branch_numbers(case, kappa_co, **overrides),
        f"critical kappa_co in [{lo:g}, {hi:g}] 1/m: "
        + (f"{crit:.6f} 1/m" if crit is not None else "none (stable throughout)")])


from ..core.args import check_module  # noqa: E402 - after the definitions it wraps

check_module(globals())
