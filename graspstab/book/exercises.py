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
>>> model = paper.critical_curvature(2)  # the model's own value
>>> print(check("critical-kappa-case2", model))
correct

A number is judged at the precision it is given with: right to half a unit of its last
significant figure, never looser than a relative ``REQUIRED`` (four significant figures,
correctly rounded, always pass) or the precision the exercise asks for, never tighter than the
computation can reach (``ACCURACY``, or the exercise's own). An answer within ``CLOSE`` is told
it is close; one that is right in another unit is told which unit slipped:

>>> print(check("hfd-eigenvalue", 701.4283))  # as the book prints it
correct
>>> print(check("hfd-eigenvalue", 701.4291))
not correct: close, but not within the precision you gave (7 ...
>>> print(check("energy-at-alpha", 40.417588))
not correct: the number is right but in mJ: give it in J
"""

from __future__ import annotations

import copy
import decimal
import functools
import itertools
import math
import numbers
import os
import sys
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from .. import paper
from ..core.frames import finger_frame, kappa_tilde
from ..core.grasp_file import load_grasp
from ..core.hessians import H_fd, hessian
from ..core.model import Grasp
from ..core.stability import analyze, eigenvalues, first_zero
from ..design.margin import hessian_in_units
from ..dynamics import omega_squared
from ..errors import GraspstabError, UsageError, describe
from ..exact.displacement import finger_contact_displacement
from ..exact.energy import potential_energy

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


#: The loosest an answer is ever judged: it must lie within this (relative) of the right value, unless
#: the exercise asks for more. Four significant figures, correctly rounded, always pass.
REQUIRED = 5e-4
#: The tightest by default (relative): the accuracy to which the model's float64 value and a student's
#: own computation of it agree (they sum in another order); an exercise whose method is less accurate
#: (a finite difference, a bisection) sets its own.
ACCURACY = 1e-9
#: An answer within this (relative) of the right one that is not right is *close*: its hint is about
#: the precision, never about a concept.
CLOSE = 1e-2


def _number(answer, name="the answer") -> float:
    if isinstance(answer, decimal.Decimal):
        value = float(answer) if not answer.is_snan() else math.nan
        if not math.isfinite(value):
            raise UsageError("answer", f"{name} must be a finite number (got {describe(answer)})")
        return value
    if isinstance(answer, list | tuple) or (isinstance(answer, np.ndarray) and answer.ndim > 0):
        what = "an array" if isinstance(answer, np.ndarray) else f"a {type(answer).__name__}"
        size = answer.size if isinstance(answer, np.ndarray) else len(answer)
        raise UsageError("answer", f"{name} must be one number, not {what} (got {describe(answer)})"
                         + (": give the number itself, without the brackets" if size == 1 else ""))
    arr = _real_array(answer)
    if isinstance(answer, numbers.Integral) and not isinstance(answer, bool) and abs(answer) > 1.7e308:
        raise UsageError("answer", f"{name} must be a finite number (got {describe(answer)}, beyond the float range)")
    if arr is None or arr.size != 1:
        raise UsageError("answer", f"{name} must be one number (got {describe(answer)})")
    value = float(arr.reshape(()))
    if not np.isfinite(value):
        raise UsageError("answer", f"{name} must be a finite number (got {value})")
    return value


def _typed(x) -> tuple[int, float]:
    """(significant figures, half a unit of the last one) of a number as it was given.

    A float keeps no trailing zeros: its figures are those of its shortest form, the fewest that
    give the number back to a few units of its last bit (so -2.75156 * 1e-3, which prints with 17
    figures, has 6). A numpy float32 counts at its own precision. An integer's trailing zeros do not
    count; a Decimal's do. Zero has no figures to go by: (0, inf).

    >>> _typed(701.4283)
    (7, 5e-05)
    >>> _typed(-2.75156 * 1e-3)[0]
    6
    >>> _typed(2700)
    (2, 50.0)
    """
    if isinstance(x, np.ndarray):
        x = x[()]
    if isinstance(x, decimal.Decimal):  # a Decimal keeps the figures it was typed with, trailing zeros too
        sign, digits, exponent = x.as_tuple()
        figures = len("".join(map(str, digits)).lstrip("0"))
        return (figures, 0.5 * 10.0 ** exponent) if figures else (0, math.inf)
    if isinstance(x, numbers.Integral):
        text = str(abs(int(x)))
        kept = text.rstrip("0")
        return (len(kept), 0.5 * 10.0 ** (len(text) - len(kept))) if kept else (0, math.inf)
    value = float(x)
    if value == 0 or not math.isfinite(value):
        return 0, math.inf
    eps = float(np.finfo(x.dtype).eps) if isinstance(x, np.floating) else sys.float_info.epsilon
    for figures in range(1, 18):
        text = f"{value:.{figures - 1}e}"
        if abs(float(text) - value) <= 4 * eps * abs(value):
            break
    return figures, 0.5 * 10.0 ** (int(text.split("e")[1]) - figures + 1)


def _tolerance(x, required: float, accuracy: float) -> float:
    """How far from the right value ``x`` may be: half a unit of its last figure, kept within [accuracy, required]."""
    return min(required, max(_typed(x)[1], accuracy))


def _figures_needed(reference: float, required: float) -> int:
    """The fewest significant figures whose rounding stays within ``required`` for a value like ``reference``."""
    lead = math.floor(math.log10(abs(reference)))
    return max(1, math.ceil(lead + 1 - math.log10(2.0 * required) - 1e-9))


def _shown(value: float) -> str:
    """A number a hint echoes, with the figures it was given with (up to 12): 3.125002 stays 3.125002, 45.0 is 45."""
    return f"{value:.12g}"


def _close_hint(typed, reference: float, required: float, asked: str) -> str:
    figures, half = typed
    if half > required:
        return (f"close, but {figures} significant figure{'s' if figures != 1 else ''} cannot show it{asked}: "
                f"give at least {_figures_needed(reference, required)}, correctly rounded")
    return (f"close, but not within the precision you gave ({figures} significant figures): look for a small "
            "slip (a value rounded too early, a step too coarse, a constant with too few digits)")


def _judge(answer, reference: float, *, name: str = "the answer", required: float | None = None,
           accuracy: float | None = None, asked: str = "", slips=(), mistakes=(), concept=None,
           direction=None) -> CheckResult:
    """The verdict on a number: right to the precision it was given with, a unit slip named, close, or wrong.

    The tolerance is half a unit of the answer's last significant figure (:func:`_typed`), never
    looser than ``required`` nor tighter than ``accuracy`` (absolute; by default :data:`REQUIRED`
    and :data:`ACCURACY` times the right value). An answer within :data:`CLOSE` of the right one
    gets a hint about its precision. Then ``slips``, ``(convert, message)``: the answer is right
    once ``convert`` undoes a unit slip (mm for m, degrees for rad, ...), and ``message`` names it;
    ``mistakes``, ``(wrong_value, message)``: the answer is what a known mistake gives (to the figures
    it was given with, between :data:`REQUIRED` and :data:`CLOSE` of that value). Otherwise
    ``direction(value)`` says which way to look, or ``concept(value)`` what was missed.
    """
    value = _number(answer, name)
    scale = abs(reference)
    required = REQUIRED * scale if required is None else required
    accuracy = ACCURACY * scale if accuracy is None else accuracy
    off = abs(value - reference)
    if off <= _tolerance(answer, required, accuracy):
        return CheckResult(True)
    if off <= CLOSE * scale:
        hint = _close_hint(_typed(answer), reference, required, asked)
        return CheckResult(False, hint + (f"; {direction(value)}" if direction else ""))
    with np.errstate(all="ignore"):
        for convert, message in slips:
            other = float(convert(np.float64(value)))
            if np.isfinite(other) and abs(other - reference) <= CLOSE * scale:
                return CheckResult(False, message)
    for wrong, message in mistakes:  # to the figures given, between REQUIRED and CLOSE of the wrong value
        if abs(value - wrong) <= min(CLOSE * abs(wrong), max(_typed(answer)[1], REQUIRED * abs(wrong))):
            return CheckResult(False, message)
    return CheckResult(False, direction(value) if direction else concept(value))


def _components(answer) -> list | None:
    """The components of a vector answer as they were given (numpy scalars keep their precision)."""
    if isinstance(answer, np.ndarray):
        return list(answer.reshape(-1))
    if isinstance(answer, list | tuple):
        flat = np.asarray(answer, dtype=object).reshape(-1) if _real_array(answer) is not None else None
        return None if flat is None else list(flat)
    return None


def _judge_vector(answer, reference: np.ndarray, *, wrong_kind: str, slips=(), concept=None) -> CheckResult:
    """:func:`_judge` for a vector: each component to the precision it was given with.

    The scale is the vector's length.
    """
    arr = _real_array(answer)
    parts = _components(answer) if arr is not None else None
    if parts is None or arr.size != reference.size or not np.all(np.isfinite(arr)):
        return CheckResult(False, wrong_kind)
    value = arr.reshape(-1)
    scale = float(np.linalg.norm(reference))
    required, accuracy = REQUIRED * scale, ACCURACY * scale
    off = np.abs(value - reference)
    tolerance = np.array([_tolerance(p, required, accuracy) for p in parts])
    if np.all(off <= tolerance):
        return CheckResult(True)
    if np.linalg.norm(value - reference) <= CLOSE * scale:
        worst = max((k for k in range(value.size) if off[k] > tolerance[k]), key=lambda k: _typed(parts[k])[1])
        return CheckResult(False, _close_hint(_typed(parts[worst]), scale, required, ""))
    with np.errstate(all="ignore"):
        for convert, message in slips:
            other = convert(value)
            if np.all(np.isfinite(other)) and np.linalg.norm(other - reference) <= CLOSE * scale:
                return CheckResult(False, message)
    return CheckResult(False, concept(value))


# -- the checkers ----------------------------------------------------------------------------------
_DEGREE = math.pi / 180.0
_MM = np.array([1e-3, 1e-3, 1.0, 1e-3, 1e-3])  # the lengths of alpha_1 .. alpha_5 in mm: H -> D H D


def _fingertip_distance(answer) -> CheckResult:
    return _judge(answer, 1.0 / kappa_tilde(50.0, 200.0), slips=[
        (lambda v: 1.0 / v, "that is kappa~ itself (1/m); the question asks for the distance (m)"),
        (lambda v: v * 1e-3, "the number is right but in mm: give it in m"),
        (lambda v: v * 1e-2, "the number is right but in cm: give it in m")],
        concept=lambda v: "the two centres are apart by the sum of the two radii of curvature (eq 2)")


def _eq11a(answer) -> CheckResult:
    g = paper.example_grasp(2, 30.0)
    ref, _ = finger_contact_displacement(ALPHA, finger_frame(g, 0, g.objects[0].fingers[0]))

    def concept(v):
        if abs(np.linalg.norm(v) - np.linalg.norm(ref)) <= CLOSE * np.linalg.norm(ref):
            return "the length is right but not the direction: express it in Sigma_c11 (the R^T of eq 11.a)"
        return "multiply the three matrices of eq (10) and read the translation column"

    return _judge_vector(answer, ref, wrong_kind="delta x_c11 is a vector of two numbers, in m, in the initial "
                                                 "Sigma_c11",
                         slips=[(lambda v: v * 1e-3, "the vector is right but in mm: give it in m"),
                                (lambda v: -v, "the length and the line are right but it points the opposite way: "
                                               "check the sign of each term of (11.a)")], concept=concept)


def _centre_distance(answer) -> CheckResult:
    return _judge(answer, 1.0 / 30.0 + 1.0 / 45.0, slips=[
        (lambda v: v * 1e-3, "the number is right but in mm: give it in m"),
        (lambda v: v * 1e-2, "the number is right but in cm: give it in m")], mistakes=[
        (1.0 / 30.0 - 1.0 / 45.0, "that is the difference of the radii: the circles touch from outside, each centre "
                                  "on its own side of the contact"),
        (30.0 + 45.0, "that is the sum of the curvatures (1/m): a distance adds the radii, 1/kappa, in m")],
        concept=lambda v: "the distance must not depend on alpha; compute both centres with (6.a) and (7)")


def _energy_at_alpha(answer) -> CheckResult:
    g = paper.example_grasp(3, 30.0)
    ref = float(potential_energy(g, np.array([2e-3, 0.0, 0.02, 0.0, 0.0])))
    rest = float(potential_energy(g, np.zeros(5)))
    in_degrees = float(potential_energy(g, np.array([2e-3, 0.0, 0.02 * _DEGREE, 0.0, 0.0])))
    return _judge(answer, ref, slips=[
        (lambda v: v * 1e-3, "the number is right but in mJ: give it in J"),
        (lambda v: v + rest, "that is the change from the energy at rest: the question asks for the energy itself")],
        mistakes=[(in_degrees, "that is the energy after a turn of 0.02 degrees: alpha_3 = 0.02 is in rad")],
        concept=lambda v: (f"below the energy at rest ({rest:.3f} J)? This motion raises the total (two springs "
                           "lose energy, two gain more): sum (15) over all four fingers"
                           if v < rest else "sum (15) over all four fingers, each with its beta from (21), in J"))


def _hfd_eigenvalue(answer) -> CheckResult:
    g = paper.example_grasp(2, 30.0)
    H = H_fd(finger_frame(g, 0, g.objects[0].fingers[1]))
    ref = float(np.linalg.eigvalsh(H)[-1])
    in_mm = float(np.linalg.eigvalsh(H * _MM[:, None] * _MM[None, :])[-1])
    return _judge(answer, ref, mistakes=[
        (in_mm, "that is with the lengths of epsilon in mm: give it in SI units (lengths in m, alpha_3 in rad)")],
        concept=lambda v: ("H^fd has rank one: its only non-zero eigenvalue is the weight of (25) times |E w^fd|^2"
                           if v > 0 else "eq (25) is positive semi-definite: its non-zero eigenvalue cannot be "
                                         "negative"))


def _critical_case2(answer) -> CheckResult:
    lo, hi = paper.example.RANGES["kappa_co"][:2]

    def direction(value):
        if not 0 < value:
            return "kappa_co is a positive curvature, in 1/m"
        if not lo <= value <= hi:
            return (f"kappa_co = {_shown(value)} 1/m is outside what the model takes ({lo:g} to {hi:g} "
                    f"1/m): look {'lower' if value > hi else 'higher'}")
        lam = float(eigenvalues(paper.example_grasp(2, value))[0])
        where = "already negative: look lower" if not lam > 0 else "still positive: look higher"
        return f"at kappa_co = {_shown(value)} 1/m the smallest eigenvalue is {where}"

    # the exercise asks for 1e-6 1/m, and a bisection to 1e-6 is no more accurate than that
    return _judge(answer, paper.critical_curvature(2), name="kappa_co", required=1e-6, accuracy=1e-6,
                  asked=" to 1e-6 1/m as asked", direction=direction, slips=[
                      (lambda v: v * 1e3, "that is in 1/mm: give kappa_co in 1/m"),
                      (lambda v: 1.0 / v, "that is a radius of curvature (m), 1/kappa_co: give the curvature, 1/m"),
                      (lambda v: 1e3 / v, "that is a radius of curvature in mm: give the curvature, in 1/m")])


#: The most items of a set-of-cases answer that are read (a list may repeat cases; a range of 10^12 is refused).
_MOST_ITEMS = 100


@functools.lru_cache(maxsize=4)
def _losing_stability(phi: float) -> frozenset:
    """The cases of Table 1 that lose stability for some kappa_co in [1, 100] 1/m with the fingers at ``phi`` (rad)."""
    return frozenset(c for c in paper.CASES if paper.critical_curvature(c, phi=phi) is not None)


def _unstable_cases(answer) -> CheckResult:
    def integral(c) -> bool:
        return (isinstance(c, numbers.Integral) and not isinstance(c, bool | np.bool_)) or (
            isinstance(c, float | np.floating) and np.isfinite(c) and c == int(c))

    try:
        if isinstance(answer, str | bytes | dict):
            raise TypeError
        items = list(itertools.islice(iter(answer), _MOST_ITEMS + 1))  # a set, or a list with repeats
        if len(items) > _MOST_ITEMS or not all(integral(c) for c in items):
            raise TypeError
    except TypeError:
        raise UsageError("answer", f"give a set of case numbers, e.g. {{1, 2}} (got {describe(answer)})") from None
    cases = {int(c) for c in items}
    if not cases <= set(paper.CASES):
        return CheckResult(False, f"Table 1 has cases 1 to 6 (got {describe(min(cases - set(paper.CASES)))})")

    ref = _losing_stability(0.8)
    if cases == ref:
        return CheckResult(True)
    if cases == _losing_stability(0.8 * _DEGREE):
        return CheckResult(False, "that is the set for phi = 0.8 degrees: phi = 0.8 is in rad")
    missing, extra = ref - cases, cases - ref
    parts = []
    if missing:
        parts.append(f"{len(missing)} case(s) that do lose stability are missing")
    if extra:
        parts.append(f"{len(extra)} of your case(s) stay stable on [1, 100] 1/m")
    return CheckResult(False, "; ".join(parts) + " (compute each case's critical kappa_co at phi = 0.8 rad)")


def _largest_fx(answer) -> CheckResult:
    top = paper.example.RANGES["f_x"][1]

    def direction(value):
        if value <= 0:
            return "f_x is a pressing force, > 0 N"
        if value > top:
            return f"f_x = {_shown(value)} N is more than the model takes ({top:g} N): look lower"
        grasp = paper.example_grasp(1, 30.0, f_x=value)
        if not bool(analyze(grasp).sliding_ok):
            return (f"at f_x = {_shown(value)} N the sliding fingers break condition (20), so case 1 is unstable "
                    "there: look lower")
        where = "still stable there: look higher" if bool(analyze(grasp).stable) else "unstable there: look lower"
        return f"case 1 at f_x = {_shown(value)} N is {where}"

    ref = first_zero(lambda f: paper.example_grasp(1, 30.0, f_x=f), 0.01, 12.0)
    return _judge(answer, ref, name="f_x", required=1e-6, accuracy=1e-6, asked=" to 1e-6 N as asked",
                  direction=direction, slips=[(lambda v: v * 1e-3, "that is in mN: give f_x in N"),
                                              (lambda v: v * 1e3, "that is in kN: give f_x in N")])


def _grasp_in_other_units(doc, scale: dict):
    """A grasp-file dict with its positions, curvatures and stiffnesses multiplied as ``scale`` says."""
    doc = copy.deepcopy(doc)
    for obj in doc.get("objects", []):
        surfaces = [obj.get("contact", {})] + list(obj.get("fingers", []))
        for s in surfaces:
            for key, factor in scale.items():
                if key in s:
                    s[key] = [x * factor for x in s[key]] if isinstance(s[key], list) else s[key] * factor
    return doc


def _one_sliding_finger(answer) -> CheckResult:
    if not isinstance(answer, Grasp | dict | str | os.PathLike):
        return CheckResult(False, f"give a graspstab.Grasp or a grasp-file dict (got {describe(answer)})")
    if isinstance(answer, str) and answer.lstrip().startswith(("{", "[")):
        return CheckResult(False, "that is the text of a grasp file: give json.loads(text) (a dict), "
                           "or the file's path")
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
    if a.stable:
        return CheckResult(True)
    if isinstance(answer, dict):  # right once read in the units of a grasp file? Then say which unit slipped
        for scale, slip in [({"position": 1e-3}, "the positions look like mm"),
                            ({"stiffness": 1e3}, "the stiffnesses look like N/mm"),
                            ({"position": 1e-3, "stiffness": 1e3}, "the positions and stiffnesses look like mm and "
                                                                   "N/mm")]:
            try:
                if analyze(load_grasp(_grasp_in_other_units(answer, scale))).stable:
                    return CheckResult(False, f"the grasp is not stable as given: {slip}; a grasp file is in SI "
                                              "units (m, 1/m, N/m, N)")
            except (GraspstabError, TypeError, ValueError):
                pass
    return CheckResult(False, f"the grasp is not stable: {a.reason}")


#: Slips in a second derivative in alpha_3 (J/rad^2): per degree, or the energy in mJ.
_SECOND_DERIVATIVE_SLIPS = [
    (lambda v: v / _DEGREE ** 2, "that is per degree squared: alpha_3 is in rad"),
    (lambda v: v * 1e-3, "the number is right but in mJ (N mm) per rad^2: give it in J per rad^2")]


def _factor_mistakes(ref: float) -> list:
    """A second derivative with its sign flipped, or off by a factor of 2 (the 1/2 of a quadratic form)."""
    return [(-ref, "the sign is wrong: the energy rises both ways from this minimum, so H_33 > 0"),
            (2.0 * ref, "a factor of 2 too large: H_33 is the second derivative itself, not twice it "
                        "(U = H_33 a^2 / 2)"),
            (0.5 * ref, "a factor of 2 too small: H_33 is the second derivative, U = H_33 a^2 / 2 near the minimum")]


def _case6_mode(answer) -> CheckResult:
    ref = float(analyze(paper.example_grasp(6, 30.0)).hessian[2, 2])
    return _judge(answer, ref, slips=_SECOND_DERIVATIVE_SLIPS, mistakes=_factor_mistakes(ref), concept=lambda v: (
        "sum the alpha_3 entries of the four H^fr_ij of (22): the s_a and s_b terms and the springs' stiffness terms"))


def _fd_hessian(answer) -> CheckResult:
    ref = float(hessian(paper.example_grasp(3, 30.0))[2, 2])
    # asked to a relative 1e-4, which is also what a central difference reaches
    return _judge(answer, ref, required=1e-4 * abs(ref), accuracy=1e-4 * abs(ref), asked=" to a relative 1e-4 "
                  "as asked", slips=_SECOND_DERIVATIVE_SLIPS, mistakes=_factor_mistakes(ref), concept=lambda v: (
                      "too far off for any step: check the second difference (three energies, divided by the step "
                      "squared) and that alpha_3 is in rad"))


def _eigenvalue_mm(answer) -> CheckResult:
    grasp = paper.example_grasp(2, 30.0)
    ref = float(np.linalg.eigvalsh(hessian_in_units(grasp, 1e-3))[0])
    si = float(np.linalg.eigvalsh(hessian_in_units(grasp, 1.0))[0])  # the same eigenvalue with lengths in m
    # D H D spans eight orders of magnitude: its smallest eigenvalue is good to about 1e-8 of itself
    wrong_way = float(np.linalg.eigvalsh(hessian_in_units(grasp, 1e3))[0])  # lengths' rows and columns times 1e3

    def concept(v):  # called once the answer is known to be one number
        half = _typed(answer)[1]
        near = [(abs(v - w), name) for w, name in ((si, "si"), (wrong_way, "wrong way"))
                if abs(v - w) <= min(CLOSE * abs(w), max(half, REQUIRED * abs(w)))]
        if len(near) == 2 and half < abs(si - wrong_way) / 2:  # the figures given tell the two apart
            near = [min(near)]
        near = {name for _, name in near}
        if near == {"si", "wrong way"}:  # they differ in the seventh figure
            return ("that is the value with the lengths in m, or with H scaled the wrong way (the two agree to six "
                    "figures): a length of x m is 1000 x mm, so each length row and column of H is divided by 1000")
        if near == {"si"}:
            return "that is the value with the lengths in m: each length row and column of H changes with the unit"
        if near == {"wrong way"}:
            return ("H is scaled the wrong way: a length of x m is 1000 x mm, so its rows and columns are "
                    "divided by 1000")
        return "measure the lengths of epsilon in mm: how does each entry of H change with its two coordinates' units?"

    return _judge(answer, ref, accuracy=1e-8 * abs(ref), slips=[
        (lambda v: v * 1e-3, "that is with the energy in N mm too (the whole grasp in mm, stiffnesses in N/mm, as "
                             "margin.in_units writes it): keep the energy in J, only the lengths in mm")],
        concept=concept)


def _line_contact_limit(answer) -> CheckResult:
    def largest(kappa):
        H = hessian(paper.example_grasp(3, 30.0, kappa_c=kappa, kappa_f=kappa))
        return kappa * float(np.max(np.abs(H)))

    h = 1e-4  # kappa * max|H| = L + a kappa + O(kappa^2): Richardson's extrapolation leaves O(h^2)
    ref = 2.0 * largest(h) - largest(2.0 * h)
    per_finger = ref / 2.0  # two fingers hold each object
    turn = h * float(hessian(paper.example_grasp(3, 30.0, kappa_c=h, kappa_f=h))[2, 2])
    return _judge(answer, ref, name="the limit", slips=[
        (lambda v: v * 1e3, "the number is right for kappa in 1/mm: take kappa in 1/m (the limit is in N/m^2)")],
        mistakes=[(per_finger, "that is one finger's share: both fingers of the object contribute"),
                  (turn, "that is the limit of the common turn alpha_3's entry; another entry grows faster")],
        concept=lambda v: ("the largest entry is the spin of one object, alpha_4 (or alpha_5): each of its fingers "
                           "adds s^fr_a times (kappa_co)^2, and s^fr_a holds f_x / (kappa_c + kappa_f)"))


def _lowest_frequency(answer) -> CheckResult:
    g = paper.example_grasp(2, 45.0, inertia=True)
    omega2 = float(omega_squared(g)[0])
    ref = math.sqrt(omega2) / (2.0 * math.pi)
    alone = math.sqrt(float(eigenvalues(g)[0])) / (2.0 * math.pi)  # H's eigenvalue as if it were omega^2
    return _judge(answer, ref, name="the frequency", slips=[
        (lambda v: v / (2.0 * math.pi), "that is omega in rad/s: the frequency in Hz is omega / (2 pi)"),
        (lambda v: np.sqrt(v) / (2.0 * math.pi),
         "that is omega^2 (s^-2): the frequency in Hz is sqrt(omega^2) / (2 pi)"),
        (lambda v: v * math.sqrt(1e3), "that is with the masses in g: the mass matrix is in kg (kg m, kg m^2)")],
        mistakes=[(alone, "that is from the eigenvalue of H alone: the masses enter, H v = omega^2 M_0 v")],
        concept=lambda v: ("solve H v = omega^2 M_0 v (M_0 = dynamics.mass_matrix at rest) and take the smallest "
                           "omega^2; the frequency is sqrt(omega^2) / (2 pi), in Hz"))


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
        "eigenvalue in SI units (the lengths of $\\boldsymbol\\varepsilon$ in m, $\\alpha_3$ in rad).",
        "eigenvalue = ...\ncheck(\"hfd-eigenvalue\", eigenvalue)",
        _hfd_eigenvalue, "number"),
    Exercise(
        "case6-mode", "friction_objects", "Why case 6 does not care about kappa_co",
        "In case 6 one eigenvalue is the same at every $\\kappa_{co}$, and from $\\kappa_{co} = 1$ to 100 1/m it is "
        "the smallest (Figure 10; at the figure's first point, 0.5 1/m, another mode is softer). "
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
        "`graspstab.paper.critical_curvature(case, phi=0.8)`.",
        "cases = {...}  # the case numbers that lose stability\ncheck(\"unstable-cases-phi\", cases)",
        _unstable_cases, "set of cases"),
    Exercise(
        "fd-hessian", "verification", "A finite-difference Hessian of your own",
        "Write a central finite-difference second derivative of the energy `graspstab.exact.energy.potential_energy` "
        "of case 3 "
        "at $\\kappa_{co} = 30$ 1/m with respect to $\\alpha_3$, and give $H_{33}$ to a relative $10^{-4}$.",
        "H33 = ...\ncheck(\"fd-hessian\", H33)",
        _fd_hessian, "number", points=2),
    Exercise(
        "eigenvalue-mm", "eigenvalues", "The smallest eigenvalue in millimetres",
        "Give the smallest eigenvalue of case 2's Hessian at $\\kappa_{co} = 30$ 1/m with every length of "
        "$\\boldsymbol\\varepsilon$ measured in millimetres, the energy still in J. Does the verdict change?",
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
    Exercise(
        "line-contact-limit", "flat_contacts", "How fast a line contact's Hessian grows",
        "A flat fingertip on a flat face is a line contact, outside the model. The chapter lets both curvatures "
        "at every finger tend to zero together, $\\kappa_{cij} = \\kappa_{fij} = \\kappa \\to 0$ (case 3 at "
        "$\\kappa_{co} = 30$ 1/m), and the largest entry of $H$ grows like $1/\\kappa$. Which entry is it, and "
        "which motion does it belong to? From the contact-point form of $s^{fr}_a$, derive "
        "$\\lim_{\\kappa \\to 0} \\kappa \\max_{ij} |H_{ij}|$ in terms of the example's $f_x$ and $\\kappa_{co}$, "
        "and give its value in N/m$^2$. Confirm it numerically (the model takes $\\kappa_c + \\kappa_f$ down to "
        "$10^{-6}$ 1/m, so extrapolate).",
        "limit = ...  # N/m^2\ncheck(\"line-contact-limit\", limit)",
        _line_contact_limit, "number", points=2),
    Exercise(
        "lowest-frequency", "dynamics", "The lowest natural frequency",
        "Give the objects of case 2 the chapter's mass (`graspstab.paper.example_grasp(2, 45.0, inertia=True)`: "
        "uniform "
        "disks of 0.05 kg) and find the grasp's lowest natural frequency at $\\kappa_{co} = 45$ 1/m, in Hz. Build "
        "$M_0$ with `graspstab.dynamics.mass_matrix` and $H$ with `graspstab.hessian`, and solve $H\\mathbf{v} = "
        "\\omega^2 M_0\\mathbf{v}$ yourself (for example with `scipy.linalg.eigh`). Compare it with the frequency "
        "at 30 1/m: why does it fall as $\\kappa_{co}$ approaches case 2's critical curvature?",
        "frequency = ...  # Hz\ncheck(\"lowest-frequency\", frequency)",
        _lowest_frequency, "number"),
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

    Parameters
    ----------
    exercise_id : str
        A key of :data:`EXERCISES`.
    answer : object
        The student's answer, in the form and units the exercise asks
        for (a number, an array, a bool ...), or ``...``.

    Returns
    -------
    CheckResult
        ``correct`` and, when not, a ``hint``.

    Raises
    ------
    UsageError
        When ``exercise_id`` is not a key of :data:`EXERCISES`.

    Examples
    --------
    >>> print(check("fingertip-distance", ...))
    not correct: no answer yet: replace the ... with yours and run ...
    """
    if not isinstance(exercise_id, str) or exercise_id not in EXERCISES:
        raise UsageError("exercise", f"no exercise {describe(exercise_id)} (choose from {', '.join(EXERCISES)})")
    if _unanswered(answer):
        return CheckResult(False, NO_ANSWER)
    return EXERCISES[exercise_id].checker(answer)
