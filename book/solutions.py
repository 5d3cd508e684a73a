"""The worked solutions of the exercises: what the book's exercises chapter shows, folded, and nothing else.

The exercises themselves (statement, starter, checker, points) are the package's
:data:`graspstab.exercises.EXERCISES`; their solutions live here, with what the book is
built from, so that neither the installed package nor the student edition holds them.
``SOLUTIONS[id]`` is the solution of exercise ``id``: its ``text`` (MyST markdown) and its
``code``, which ends by printing ``check(id, answer)`` and runs with ``check`` and
``exercises`` (graspstab.exercises) defined, as the chapter's setup cell defines them.

Read by book.make_exercises (the chapter), book.make_assignments (the Otter master
notebooks), book/instructors.ipynb and the tests.  :func:`checked` fails, naming them, when an
exercise has no solution here or a solution names no exercise.
"""

from __future__ import annotations

import contextlib
import io
from typing import NamedTuple


class Solution(NamedTuple):
    """The worked solution of one exercise."""

    text: str  # MyST markdown
    code: str  # ends by printing check(id, answer)


#: The solution of each exercise, by its id.
SOLUTIONS = {
    "fingertip-distance": Solution(
        text=(
            r"By {ref}`(2) <eq-2>` the distance is $\tilde\kappa^{-1} = \kappa_c^{-1} + \kappa_f^{-1}$, the sum "
            r"of the two radii: the object's circle and the fingertip's touch from outside."),
        code='''\
from graspstab.core import frames

distance = 1.0 / frames.kappa_tilde(50.0, 200.0)
print(f"{distance:.4f} m")
print(check("fingertip-distance", distance))'''),
    "eq11a": Solution(
        text=(
            r"${}^{cij}T_{coi} = ({}^{coi}T_{cij})^{-1}$ has rotation $R^T$ and translation $-R^T\mathbf{p}$; the "
            r"product's translation is $R^T(\mathrm{Rot}(\delta\zeta)\mathbf{p} + \delta\mathbf{x}) - "
            r"R^T\mathbf{p}$, which is (11.a), and its rotation $R^T\mathrm{Rot}(\delta\zeta)R = "
            r"\mathrm{Rot}(\delta\zeta)$ in the plane, which is (11.b)."),
        code='''\
import numpy as np

from graspstab import paper
from graspstab.core import frames
from graspstab.exact import displacement

g = paper.example_grasp(2, 30.0)
fr = frames.finger_frame(g, 0, g.objects[0].fingers[0])
dx_co, dzeta = displacement.object_contact_displacement(
    exercises.ALPHA, fr.obj)
T_co_c = np.eye(3)
T_co_c[:2, :2], T_co_c[:2, 2] = fr.co_R_c, fr.co_p_c  # coi T_cij
T_move = np.eye(3)
T_move[:2, :2] = frames.rot(dzeta)  # coi T_coi'
T_move[:2, 2] = dx_co
dx_c11 = (np.linalg.inv(T_co_c) @ T_move @ T_co_c)[:2, 2]
print(check("eq11a", dx_c11))'''),
    "centre-distance": Solution(
        text=(
            r"Both centres undergo the same rigid motion (a turn $\alpha_3$ about the contact point, then the "
            r"shift $[\alpha_1, \alpha_2]$), which keeps distances: the centres stay $1/\kappa_{co1} + "
            r"1/\kappa_{co2}$ apart and the circles touch. The turns $\kappa_{coi}\alpha_{4,5}$ spin each object "
            r"about its own centre and do not move it."),
        code='''\
import numpy as np

from graspstab.core import frames


def centre_after(kappa, gamma):
    """(6.a) and (7), in Sigma_c (contact point at 0)."""
    c = frames.c_co_in_co(kappa, gamma)
    turn = frames.rot(exercises.ALPHA[2]) - np.eye(2)
    return -c + exercises.ALPHA[:2] - turn @ c

one, two = centre_after(30.0, 1.0), centre_after(45.0, -1.0)
distance = np.linalg.norm(two - one)
print(check("centre-distance", distance))'''),
    "energy-at-alpha": Solution(
        text=(
            r"Sum $U_{ij}$ of (15) over the four fingers, with $\delta\mathbf{x}_{fij}$ from (13) and "
            r"$\beta_{ij}$ from (21); `graspstab.exact.energy` does exactly that, step by step."),
        code='''\
import numpy as np

from graspstab import paper
from graspstab.core import frames
from graspstab.exact import displacement, energy

g = paper.example_grasp(3, 30.0)
alpha = np.array([2e-3, 0.0, 0.02, 0.0, 0.0])
U = 0.0
for i, _, f in g.fingers:
    fr = frames.finger_frame(g, i, f)
    beta = displacement.rolling_beta(alpha, fr)
    U += energy.finger_energy(alpha, beta, fr)
print(f"U = {U * 1000:.6f} mJ")
print(check("energy-at-alpha", U))'''),
    "hfd-eigenvalue": Solution(
        text=(
            r"(25) is $w\,\mathbf{u}\mathbf{u}^T$ with $\mathbf{u} = E\mathbf{w}^{fd}$ and the weight $w = "
            r"k_y^2/(k_y - \tilde\kappa f_x) > 0$ under (20): for any $\mathbf{v}$, $\mathbf{v}^T "
            r"H^{fd}\mathbf{v} = w(\mathbf{u}\cdot\mathbf{v})^2 \ge 0$, zero on the four directions orthogonal to "
            r"$\mathbf{u}$. Its one non-zero eigenvalue is $w|\mathbf{u}|^2$."),
        code='''\
import numpy as np

from graspstab import paper
from graspstab.core import frames, hessians

g = paper.example_grasp(2, 30.0)
fr = frames.finger_frame(g, 0, g.objects[0].fingers[1])
u = hessians.E_co(fr.obj) @ hessians.w_fd(fr)
eigenvalue = fr.K[1] ** 2 / hessians.sliding_margin(fr) * (u @ u)
print(f"{eigenvalue:.4f}")
print(check("hfd-eigenvalue", eigenvalue))'''),
    "case6-mode": Solution(
        text=(
            r"The eigenvector is $[0, 0, 1, 0]$: a rigid turn $\alpha_3$ of both objects together about their "
            r"contact point. That motion does not depend on where the centres of curvature at the contact are, "
            r"and by the symmetry of the example it does not couple to the other coordinates, so its eigenvalue "
            r"is $H_{33}$, made of the fingers' geometry and forces alone."),
        code='''\
import numpy as np

import graspstab as gs
from graspstab import paper
from graspstab.core import text

a = gs.analyze(paper.example_grasp(6, 30.0))
v = a.eigenvectors[:, 0]
print("eigenvector:", text.vector(v, 3, noise=text.VECTOR_NOISE))
H33 = a.hessian[2, 2]
print(f"H33 = {H33:.4f}, "
      f"smallest eigenvalue = {a.eigenvalues[0]:.4f}")
print(check("case6-mode", H33))'''),
    "critical-kappa-case2": Solution(
        text=(
            r"The smallest eigenvalue is positive at 1 1/m and negative at 100 1/m; halve the bracket until it is "
            r"narrower than the tolerance."),
        code='''\
import graspstab as gs
from graspstab import paper


def smallest(k):
    return gs.eigenvalues(paper.example_grasp(2, k))[0]

lo, hi = 1.0, 100.0
while hi - lo > 1e-8:
    mid = 0.5 * (lo + hi)
    lo, hi = (mid, hi) if smallest(mid) > 0 else (lo, mid)
kappa = 0.5 * (lo + hi)
print(f"{kappa:.6f} 1/m")
print(check("critical-kappa-case2", kappa))'''),
    "unstable-cases-phi": Solution(
        text=(
            r"Case 3 now loses stability and case 5 no longer does: a smaller $\phi$ moves the fingers away from "
            r"the objects' contact (finger 11 from $x$ = -30 mm to -33.9 mm in $\Sigma_c$); case 3, whose objects "
            r"slide, loses stability at 59.4 1/m, and case 5, whose objects roll, stays stable up to 100 1/m."),
        code='''\
from graspstab import paper

cases = {c for c in paper.CASES
         if paper.critical_curvature(c, phi=0.8) is not None}
print(sorted(cases))
print(check("unstable-cases-phi", cases))'''),
    "fd-hessian": Solution(
        text=(
            r"$H_{33} \approx (U(h e_3) - 2U(0) + U(-h e_3))/h^2$ with a step $h$ of about $10^{-4}$ rad: small "
            r"enough for the truncation error, large enough for rounding."),
        code='''\
import numpy as np

from graspstab import paper
from graspstab.exact import energy

g = paper.example_grasp(3, 30.0)
h, e3 = 1e-4, np.array([0.0, 0.0, 1.0, 0.0, 0.0])
U = [float(energy.potential_energy(g, s * h * e3))
     for s in (1, 0, -1)]
H33 = (U[0] - 2 * U[1] + U[2]) / h**2
print(f"{H33:.4f}")
print(check("fd-hessian", H33))'''),
    "eigenvalue-mm": Solution(
        text=(
            r"With lengths in mm, $H$ becomes $DHD$, $D = \mathrm{diag}(10^{-3}, 10^{-3}, 1, 10^{-3}, 10^{-3})$. "
            r"The eigenvalues change, not by one factor; their signs do not (Sylvester's law of inertia), so the "
            r"verdict stays."),
        code='''\
import numpy as np

import graspstab as gs
from graspstab import paper

D = np.diag([1e-3, 1e-3, 1.0, 1e-3, 1e-3])
H = gs.hessian(paper.example_grasp(2, 30.0))
eigenvalue = np.linalg.eigvalsh(D @ H @ D)[0]
print(f"{eigenvalue:.4e}")
print(check("eigenvalue-mm", eigenvalue))'''),
    "largest-fx-case1": Solution(
        text=(
            r"Scan $f_x$ in one batched call, bracket the first sign change of the smallest eigenvalue, and "
            r"refine it; `graspstab.core.stability.first_zero` does both."),
        code='''\
from graspstab import paper
from graspstab.core import stability

f_x = stability.first_zero(
    lambda f: paper.example_grasp(1, 30.0, f_x=f), 0.01, 12.0)
print(f"{f_x:.6f} N")
print(check("largest-fx-case1", f_x))'''),
    "one-sliding-finger": Solution(
        text=(
            r"Case 2 of the paper already is one: fingers 12 and 23 slide, 11 and 24 roll, and it is stable at "
            r"$\kappa_{co} = 30$ 1/m. Any grasp that passes the checker will do."),
        code='''\
from graspstab import paper

grasp = paper.example_grasp(2, 30.0)
print(check("one-sliding-finger", grasp))'''),
    "line-contact-limit": Solution(
        text=(
            r"The largest entries are $H_{44}$ and $H_{55}$: $\alpha_4$ spins object 1 about the centre of its "
            r"circle at the objects' contact, turning it, and with it both its fingertips' contact frames, by "
            r"$\kappa_{co}\alpha_4$ ({ref}`(6.b) <eq-6b>`). Each of the two fingers then adds "
            r"$s^{fr}_a\kappa_{co}^2$ to $H_{44}$, plus terms that stay finite. With $\kappa_c = \kappa_f = "
            r"\kappa$, $s^{fr}_a = f_x/(2\kappa) - \mathbf{c}\cdot\mathbf{f}$, so $\kappa H_{44} \to "
            r"2\cdot\tfrac{f_x}{2}\kappa_{co}^2 = f_x\kappa_{co}^2$. The common turn $\alpha_3$ turns every "
            r"fingertip by 1 per unit, not by $\kappa_{co}$: its entry grows only like $4\cdot f_x/(2\kappa)$. "
            r"Numerically, $\kappa\max|H|$ is linear in $\kappa$ near zero, so two values extrapolate to the limit"
            r" (Richardson: $2F(h) - F(2h)$)."),
        code='''\
import numpy as np

import graspstab as gs
from graspstab import paper


def scaled_largest(kappa):
    g = paper.example_grasp(3, 30.0, kappa_c=kappa, kappa_f=kappa)
    H = gs.hessian(g)
    where = np.unravel_index(np.argmax(np.abs(H)), H.shape)
    return kappa * np.max(np.abs(H)), where


for kappa in (1e-2, 1e-3, 1e-4):
    value, (i, j) = scaled_largest(kappa)
    print(f"kappa = {kappa:.0e} 1/m: kappa max|H| =",
          f"{value:.6f} N/m^2 at H_{i + 1}{j + 1}")
h = 1e-4
# the linear term cancels
limit = 2 * scaled_largest(h)[0] - scaled_largest(2 * h)[0]
f_x = paper.example_grasp(3, 30.0).objects[0].fingers[0].force[0]
print(f"limit = {limit:.4f} N/m^2;",
      f"f_x kappa_co^2 = {f_x * 30.0**2:.4f} N/m^2")
print(check("line-contact-limit", limit))'''),
    "lowest-frequency": Solution(
        text=(
            r"$M_0$ is symmetric positive definite, so `scipy.linalg.eigh(H, M0)` returns the real $\omega^2$ in "
            r"increasing order, and the lowest frequency is $\sqrt{\omega^2_{min}}/(2\pi)$ (Hz; $\omega$ itself is"
            r" in rad/s). By Sylvester's law of inertia $\omega^2_{min}$ has the sign of the smallest eigenvalue "
            r"of $H$: as that eigenvalue falls towards zero at the critical curvature, so does the frequency, and "
            r"past it the mode no longer oscillates but grows."),
        code='''\
import numpy as np
import scipy.linalg

import graspstab as gs
from graspstab import dynamics, paper


def lowest_frequency(kappa_co):
    g = paper.example_grasp(2, kappa_co, inertia=True)
    H, M = gs.hessian(g), dynamics.mass_matrix(g)
    omega2 = scipy.linalg.eigh(H, M, eigvals_only=True)
    return np.sqrt(omega2[0]) / (2 * np.pi)


frequency = lowest_frequency(45.0)
print(f"45 1/m: {frequency:.4f} Hz;",
      f"30 1/m: {lowest_frequency(30.0):.4f} Hz")
critical = paper.critical_curvature(2)
print(f"omega^2_min reaches 0 at kappa_co = {critical:.4f} 1/m")
print(check("lowest-frequency", frequency))'''),
}


class MissingSolution(LookupError):
    """An exercise without a solution here, or a solution of no exercise."""


def checked(exercises) -> dict[str, Solution]:
    """``{id: Solution}`` for the exercises given (a dict by id), in their order; fails when one has none.

    Raises :class:`MissingSolution` naming every exercise without a solution in this file and every
    solution whose exercise does not exist, so that no chapter or assignment is written without one.
    """
    missing = [k for k in exercises if k not in SOLUTIONS]
    orphans = [k for k in SOLUTIONS if k not in exercises]
    if missing or orphans:
        parts = ([f"no solution in book/solutions.py for exercise(s) {', '.join(missing)}"] if missing else []) + (
            [f"solution(s) of no exercise in book/solutions.py: {', '.join(orphans)}"] if orphans else [])
        raise MissingSolution("; ".join(parts))
    return {k: SOLUTIONS[k] for k in exercises}


def model_answer(exercise_id: str):
    """The exercise's answer as its solution code computes it (what the code prints is swallowed)."""
    from graspstab import exercises
    from graspstab.book.grading import answer_variable

    namespace = {"check": exercises.check, "exercises": exercises}
    with contextlib.redirect_stdout(io.StringIO()):
        exec(SOLUTIONS[exercise_id].code, namespace)  # noqa: S102
    return namespace[answer_variable(exercises.EXERCISES[exercise_id])]
