"""Exercises with checkable answers: what a student works on, and the checkers that judge the answers.

Each :class:`Exercise` holds its statement, the empty cell a student starts
from, its points and a checker.  A checker computes the right answer from the
model (graspstab computes every answer anyway) and compares; none holds a
worked solution.  The worked solutions (words and code) are not part of the
package: they live with the book's sources (``book/solutions.py``), from which
``book/make_exercises.py`` writes the book's exercises chapter (with the
solutions) and the student notebooks (without them), and
``book/make_assignments.py`` the course assignments.

:func:`check` says whether an answer is correct and, when it is not, gives a
hint that points at the mistake without giving the answer away:

>>> print(check("critical-kappa-case2", 60.0))
not correct: at kappa_co = 60 1/m the smallest eigenvalue is already ...
>>> print(check("critical-kappa-case2", paper.critical_curvature(2)))  # the model's own value
correct
"""

from __future__ import annotations

import itertools
import numbers
import os
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from .. import paper
from ..errors import GraspstabError, UsageError, describe

#: The motion used by several exercises: alpha_1 .. alpha_5 in m, m, rad, m, m.
ALPHA = np.array([1e-3, -2e-3, 0.05, 1e-3, 2e-3])


@dataclass(frozen=True, repr=False)
class CheckResult:
    """What a checker says of an answer."""

    correct: bool  # the answer is right (to the exercise's tolerance)
    hint: str = ""  # when it is not: where to look

    def __str__(self) -> str:
        return "correct" if self.correct else f"not correct: {self.hint}"

    __repr__ = __str__  # what a notebook cell shows when it ends with check(...)

    def __bool__(self) -> bool:
        return self.correct


@dataclass(frozen=True)
class Exercise:
    """One exercise: where it belongs, what it asks, how it is checked (its solution is the book's, not here)."""

    id: str  # what check() is called with
    chapter: str  # the book chapter it follows (the notebook's file name)
    title: str
    statement: str  # MyST markdown
    starter: str  # the student's empty cell
    checker: Callable  # answer -> CheckResult
    kind: str  # what the answer is: number, vector, set of cases, integer, grasp
    points: int = 1  # what it is worth in a graded assignment (graspstab.book.grading)


def _real_array(answer) -> np.ndarray | None:
    """The answer as a float array when it is made of real numbers only (no text, bool, None, dict ...), else None."""
    if isinstance(answer, bool | np.bool_) or not isinstance(answer, numbers.Real | np.ndarray | np.generic
                                                                  | list | tuple):
        return None  # text, None, a dict, a set, a range or a generator (which numpy would try to fill) ...
    try:
        raw = np.asarray(answer)
        if raw.dtype.kind not in "iufO" or (raw.dtype.kind == "O" and not all(
                isinstance(x, numbers.Real) and not isinstance(x, bool | np.bool_) for x in raw.flat)):
            return None
        return np.asarray(raw, float)
    except (TypeError, ValueError, OverflowError):  # ragged, or an integer beyond the float range
        return None


def _number(answer, name="the answer") -> float:
    arr = _real_array(answer)
    if isinstance(answer, numbers.Integral) and not isinstance(answer, bool) and abs(answer) > 1.7e308:
        raise UsageError("answer", f"{name} must be a finite number (got {describe(answer)}, beyond the float range)")
    if arr is None or arr.size != 1:
        raise UsageError("answer", f"{name} must be one number (got {describe(answer)})")
    value = float(arr.reshape(()))
    if not np.isfinite(value):
        raise UsageError("answer", f"{name} must be a finite number (got {value})")
    return value


def _close(answer, reference, rtol, wrong_hint) -> CheckResult:
    value = _number(answer)
    if abs(value - reference) <= rtol * abs(reference):
        return CheckResult(True)
    return CheckResult(False, wrong_hint(value))


# -- the checkers ----------------------------------------------------------------------------------
def _fingertip_distance(answer) -> CheckResult:
    from ..core.frames import kappa_tilde

    ref = 1.0 / kappa_tilde(50.0, 200.0)

    def hint(v):
        if abs(v - 1.0 / ref) < 1e-6 * (1.0 / ref):
            return "that is kappa~ itself (1/m); the question asks for the distance (m)"
        if abs(v * 1e-3 - ref) < 1e-9:
            return "the number is right but in mm: give it in m"
        return "the two centres are apart by the sum of the two radii of curvature (eq 2)"

    return _close(answer, ref, 1e-9, hint)


def _eq11a(answer) -> CheckResult:
    from ..core.frames import finger_frame
    from ..exact.displacement import finger_contact_displacement

    g = paper.example_grasp(2, 30.0)
    ref, _ = finger_contact_displacement(ALPHA, finger_frame(g, 0, g.objects[0].fingers[0]))
    v = _real_array(answer)
    v = None if v is None else v.reshape(-1)
    if v is None or v.shape != (2,) or not np.all(np.isfinite(v)):
        return CheckResult(False, "delta x_c11 is a vector of two numbers, in m, in the initial Sigma_c11")
    if np.allclose(v, ref, rtol=0, atol=1e-12):
        return CheckResult(True)
    if np.allclose(np.linalg.norm(v), np.linalg.norm(ref), rtol=1e-9):
        return CheckResult(False, "the length is right but not the direction: express it in Sigma_c11 "
                                  "(the R^T of eq 11.a)")
    return CheckResult(False, "multiply the three matrices of eq (10) and read the translation column")


def _centre_distance(answer) -> CheckResult:
    ref = 1.0 / 30.0 + 1.0 / 45.0
    return _close(answer, ref, 1e-9,
                  lambda v: "the distance must not depend on alpha; compute both centres with (6.a) and (7)")


def _energy_at_alpha(answer) -> CheckResult:
    from ..exact.energy import potential_energy

    ref = float(potential_energy(paper.example_grasp(3, 30.0), np.array([2e-3, 0.0, 0.02, 0.0, 0.0])))
    return _close(answer, ref, 1e-9, lambda v: (
        "below the energy at rest (0.036 J)? The springs are compressed further by this motion" if v < 0.036
        else "sum (15) over all four fingers, each with its beta from (21), in J"))


def _hfd_eigenvalue(answer) -> CheckResult:
    from ..core.frames import finger_frame
    from ..core.hessians import H_fd

    g = paper.example_grasp(2, 30.0)
    lam = np.linalg.eigvalsh(H_fd(finger_frame(g, 0, g.objects[0].fingers[1])))
    ref = float(lam[-1])
    return _close(answer, ref, 1e-9, lambda v: (
        "H^fd has rank one: its only non-zero eigenvalue is the weight of (25) times |E w^fd|^2"
        if v > 0 else "eq (25) is positive semi-definite: its non-zero eigenvalue cannot be negative"))


def _critical_case2(answer) -> CheckResult:
    from ..core.stability import eigenvalues

    value = _number(answer, "kappa_co")
    ref = paper.critical_curvature(2)
    if abs(value - ref) <= 1e-6:
        return CheckResult(True)
    if not 0 < value:
        return CheckResult(False, "kappa_co is a positive curvature, in 1/m")
    lo, hi = paper.example.RANGES["kappa_co"][:2]
    if not lo <= value <= hi:
        return CheckResult(False, f"kappa_co = {value:g} 1/m is outside what the model takes ({lo:g} to {hi:g} "
                                  f"1/m): look {'lower' if value > hi else 'higher'}")
    lam = float(eigenvalues(paper.example_grasp(2, value))[0])
    where = "already negative: look lower" if lam < 0 else "still positive: look higher"
    return CheckResult(False, f"at kappa_co = {value:g} 1/m the smallest eigenvalue is {where}")


def _unstable_cases(answer) -> CheckResult:
    def integral(c) -> bool:
        return (isinstance(c, numbers.Integral) and not isinstance(c, bool | np.bool_)) or (
            isinstance(c, float | np.floating) and np.isfinite(c) and c == int(c))

    try:
        if isinstance(answer, str | bytes | dict):
            raise TypeError
        items = list(itertools.islice(iter(answer), len(paper.CASES) + 1))
        if len(items) > len(paper.CASES) or not all(integral(c) for c in items):
            raise TypeError
    except TypeError:
        raise UsageError("answer", f"give a set of case numbers, e.g. {{1, 2}} (got {describe(answer)})") from None
    cases = {int(c) for c in items}
    if not cases <= set(paper.CASES):
        return CheckResult(False, f"Table 1 has cases 1 to 6 (got {describe(min(cases - set(paper.CASES)))})")
    ref = {c for c in paper.CASES if paper.critical_curvature(c, phi=0.8) is not None}
    if cases == ref:
        return CheckResult(True)
    missing, extra = ref - cases, cases - ref
    parts = []
    if missing:
        parts.append(f"{len(missing)} case(s) that do lose stability are missing")
    if extra:
        parts.append(f"{len(extra)} of your case(s) stay stable on [1, 100] 1/m")
    return CheckResult(False, "; ".join(parts) + " (compute each case's critical kappa_co at phi = 0.8 rad)")


def _largest_fx(answer) -> CheckResult:
    from ..core.stability import eigenvalues, first_zero

    value = _number(answer, "f_x")
    ref = first_zero(lambda f: paper.example_grasp(1, 30.0, f_x=f), 0.01, 12.0)
    if abs(value - ref) <= 1e-6:
        return CheckResult(True)
    if value <= 0:
        return CheckResult(False, "f_x is a pressing force, > 0 N")
    if value > paper.example.RANGES["f_x"][1]:
        return CheckResult(False, f"f_x = {value:g} N is more than the model takes "
                                  f"({paper.example.RANGES['f_x'][1]:g} N): look lower")
    lam = float(eigenvalues(paper.example_grasp(1, 30.0, f_x=value))[0])
    where = "unstable there: look lower" if lam < 0 else "still stable there: look higher"
    return CheckResult(False, f"case 1 at f_x = {value:g} N is {where}")


def _one_sliding_finger(answer) -> CheckResult:
    from ..core.grasp_file import load_grasp
    from ..core.model import Grasp
    from ..core.stability import analyze

    if not isinstance(answer, Grasp | dict | str | os.PathLike):
        return CheckResult(False, f"give a graspstab.Grasp or a grasp-file dict (got {describe(answer)})")
    try:
        grasp = answer if isinstance(answer, Grasp) else load_grasp(answer)
    except GraspstabError as exc:
        return CheckResult(False, f"not a grasp the model takes: {exc}")
    if grasp.batch_shape != ():
        return CheckResult(False, "give one grasp, not a batch")
    sliding = [sum(not f.friction for f in o.fingers) for o in grasp.objects]
    if sliding != [1, 1]:
        return CheckResult(False, f"each object needs exactly one frictionless finger (yours have {sliding})")
    a = analyze(grasp)
    if not a.stable:
        return CheckResult(False, f"the grasp is not stable: {a.reason}")
    return CheckResult(True)


def _case6_mode(answer) -> CheckResult:
    from ..core.stability import analyze

    ref = float(analyze(paper.example_grasp(6, 30.0)).hessian[2, 2])
    return _close(answer, ref, 1e-9, lambda v: (
        "sum the alpha_3 entries of the four H^fr_ij of (22): the s_a and s_b terms and the springs'"))


def _fd_hessian(answer) -> CheckResult:
    from ..core.hessians import hessian

    ref = float(hessian(paper.example_grasp(3, 30.0))[2, 2])
    return _close(answer, ref, 1e-4, lambda v: (
        "too far off for rounding: check the step (about 1e-4 rad for alpha_3) and the central formula"))


def _eigenvalue_mm(answer) -> CheckResult:
    from ..design.margin import hessian_in_units

    grasp = paper.example_grasp(2, 30.0)
    ref = float(np.linalg.eigvalsh(hessian_in_units(grasp, 1e-3))[0])
    si = float(np.linalg.eigvalsh(hessian_in_units(grasp, 1.0))[0])  # the same eigenvalue with lengths in m
    return _close(answer, ref, 1e-6, lambda v: (
        "that is the value in SI units: scale the length rows and columns of H by 1e-3"
        if abs(v - si) <= 1e-6 * abs(si)
        else "scale H as D H D with D = diag(1e-3, 1e-3, 1, 1e-3, 1e-3) before taking eigenvalues"))


# -- the exercises ---------------------------------------------------------------------------------
#: Every exercise, by its id, in the order of the book.
#:
#: :meta hide-value:
EXERCISES = {e.id: e for e in [
    Exercise(
        "fingertip-distance", "formulation", "The fingertip frame",
        "For finger 11 of the example (the object's curvature there is $1/r = 50$ 1/m, the fingertip's "
        "$\\kappa_f = 200$ 1/m), how far is $\\Sigma_{f11}$ from $\\Sigma_{c11}$, in metres? Use {ref}`(2) <eq-2>`.",
        "distance = ...  # m\ncheck(\"fingertip-distance\", distance)",
        _fingertip_distance, "number"),
    Exercise(
        "eq11a", "displacement", "Eq. (11.a) from eq. (10)",
        "Multiply out {ref}`(10) <eq-10>` by hand to obtain {ref}`(11.a) <eq-11a>` and {ref}`(11.b) <eq-11b>`. "
        "Then check the result numerically: for finger 11 of case 2 at $\\kappa_{co} = 30$ 1/m and the motion "
        "`exercises.ALPHA`, build the three homogeneous matrices of (10) yourself with numpy and give "
        "$\\delta\\mathbf{x}_{c11}$ (m).",
        "dx_c11 = ...  # two numbers, m\ncheck(\"eq11a\", dx_c11)",
        _eq11a, "vector", points=2),
    Exercise(
        "centre-distance", "displacement", "The circles stay in contact",
        "Show that {ref}`(6.a) <eq-6a>` keeps the two circles of curvature at the objects' contact touching "
        "for any finite $\\boldsymbol\\alpha$. Then, for $\\kappa_{co1} = 30$ and $\\kappa_{co2} = 45$ 1/m and "
        "the motion `exercises.ALPHA`, compute the distance between the two centres after the motion (m).",
        "distance = ...  # m\ncheck(\"centre-distance\", distance)",
        _centre_distance, "number"),
    Exercise(
        "energy-at-alpha", "energy", "The energy after a finite motion",
        "For case 3 (every finger rolls) at $\\kappa_{co} = 30$ 1/m, evaluate the springs' energy "
        "{ref}`(14) <eq-14>`-{ref}`(15) <eq-15>` after the finite motion $\\boldsymbol\\alpha = "
        "[2, 0, 0, 0, 0]\\cdot 10^{-3}$ m plus a turn $\\alpha_3 = 0.02$ rad (J). Each rolling fingertip's "
        "$\\beta$ follows {ref}`(21) <eq-21>`.",
        "U = ...  # J\ncheck(\"energy-at-alpha\", U)",
        _energy_at_alpha, "number"),
    Exercise(
        "hfd-eigenvalue", "frictionless_objects", "Eq. (25) is positive semi-definite",
        "Show from {ref}`(25) <eq-25>` that $H^{fd}_{ij}$ is positive semi-definite of rank one whenever "
        "{ref}`(20) <eq-20>` holds. For finger 12 of case 2 at $\\kappa_{co} = 30$ 1/m, give its non-zero "
        "eigenvalue.",
        "eigenvalue = ...\ncheck(\"hfd-eigenvalue\", eigenvalue)",
        _hfd_eigenvalue, "number"),
    Exercise(
        "case6-mode", "friction_objects", "Why case 6 does not care about kappa_co",
        "In case 6 the smallest eigenvalue is the same at every $\\kappa_{co}$ below 100 1/m (Figure 10). "
        "Find its eigenvector, say which motion it is and why that motion does not feel $\\kappa_{co}$, and "
        "give the entry $H_{33}$ of $H^{or}$ at $\\kappa_{co} = 30$ 1/m.",
        "H33 = ...\ncheck(\"case6-mode\", H33)",
        _case6_mode, "number"),
    Exercise(
        "critical-kappa-case2", "examples", "Case 2's critical curvature by bisection",
        "Write your own bisection (no scipy) on $\\kappa_{co}$ for the smallest eigenvalue of case 2, and find "
        "the curvature at which it loses stability, to $10^{-6}$ 1/m.",
        "kappa = ...  # 1/m\ncheck(\"critical-kappa-case2\", kappa)",
        _critical_case2, "number", points=2),
    Exercise(
        "unstable-cases-phi", "examples", "A different finger placement",
        "Move the fingers to $\\phi = 0.8$ rad (the paper has $\\pi/3 \\approx 1.047$). First predict which cases "
        "of Table 1 lose stability for some $\\kappa_{co}$ in $[1, 100]$ 1/m; then check with "
        "`paper.critical_curvature(case, phi=0.8)`.",
        "cases = {...}  # the case numbers that lose stability\ncheck(\"unstable-cases-phi\", cases)",
        _unstable_cases, "set of cases"),
    Exercise(
        "fd-hessian", "verification", "A finite-difference Hessian of your own",
        "Write a central finite-difference second derivative of the energy `energy.potential_energy` of case 3 "
        "at $\\kappa_{co} = 30$ 1/m with respect to $\\alpha_3$, and give $H_{33}$ to a relative $10^{-4}$.",
        "H33 = ...\ncheck(\"fd-hessian\", H33)",
        _fd_hessian, "number", points=2),
    Exercise(
        "eigenvalue-mm", "eigenvalues", "The smallest eigenvalue in millimetres",
        "Give the smallest eigenvalue of case 2's Hessian at $\\kappa_{co} = 30$ 1/m with every length of "
        "$\\boldsymbol\\varepsilon$ measured in millimetres. Does the verdict change?",
        "eigenvalue = ...\ncheck(\"eigenvalue-mm\", eigenvalue)",
        _eigenvalue_mm, "number"),
    Exercise(
        "largest-fx-case1", "design", "How hard may case 1 press?",
        "At $\\kappa_{co} = 30$ 1/m, case 1 is stable for small fingertip forces. Find the largest $f_x$ (N) "
        "that keeps it stable, to $10^{-6}$ N.",
        "f_x = ...  # N\ncheck(\"largest-fx-case1\", f_x)",
        _largest_fx, "number"),
    Exercise(
        "one-sliding-finger", "design", "Design a grasp with one frictionless finger on each object",
        "Design a stable grasp (any geometry, as a `Grasp` or a grasp-file dictionary) in which each object has "
        "exactly one frictionless finger; its other fingers may roll.",
        "grasp = ...  # a graspstab.Grasp or a grasp-file dict\ncheck(\"one-sliding-finger\", grasp)",
        _one_sliding_finger, "grasp", points=2),
]}


#: What check() says of an empty cell of a student notebook (``...`` still in the answer).
NO_ANSWER = "no answer yet: replace the ... with yours and run the cell again"


def _unanswered(answer) -> bool:
    """The answer is still the ``...`` of a student notebook's empty cell (alone or inside a set/list)."""
    if answer is Ellipsis:
        return True
    return isinstance(answer, set | frozenset | list | tuple) and any(a is Ellipsis for a in answer)


def check(exercise_id: str, answer) -> CheckResult:
    """Whether ``answer`` solves the exercise ``exercise_id``; when not, a hint (see :data:`EXERCISES`).

    A student notebook runs top to bottom before it is filled in: an answer
    that is still ``...`` gets :data:`NO_ANSWER`, not an error.

    >>> print(check("fingertip-distance", ...))
    not correct: no answer yet: replace the ... with yours and run ...
    """
    if not isinstance(exercise_id, str) or exercise_id not in EXERCISES:
        raise UsageError("exercise", f"no exercise {describe(exercise_id)} (choose from {', '.join(EXERCISES)})")
    if _unanswered(answer):
        return CheckResult(False, NO_ANSWER)
    return EXERCISES[exercise_id].checker(answer)
