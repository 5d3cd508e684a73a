"""Simulated nudges: the nonlinear motion, what it needs of the contacts, and how large a nudge survives.

:func:`simulate` integrates Lagrange's equations of :mod:`graspstab.dynamics.mechanics` from a
nudge (a displacement epsilon of the independent parameters of eq 16 or 28, released at rest, or
with a velocity) with scipy's ``solve_ivp`` (DOP853, an explicit Runge-Kutta method of order 8, at
relative tolerance 1e-10), and reports along the way what the model assumes and a real grasp
needs: the normal force between the objects (compressive), each fingertip's (pressing), the
friction ratio abs(f_t) / f_n at each contact with friction, and the energy T + U (conserved: no
gravity, no damping, as in the paper).  The run ends where an assumption first fails (the objects
would separate, a fingertip would lift off, a sliding fingertip would leave the minimum of its
spring's energy, eq 17.b, or a contact would need more friction than ``friction_coefficient``).

:func:`simulate_many` runs a batch of nudges at once (one integration of the stacked equations)
and says for each whether it stayed small and kept its contacts; :func:`survivable_nudge` finds,
along each mode, the largest nudge that does, by bisection.
"""

from __future__ import annotations

import math
import textwrap
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np
from scipy.integrate import solve_ivp

from ..core.model import Grasp
from ..core.stability import analyze, generalized_eigh
from ..core.text import number
from ..errors import GraspError, UsageError
from ..exact.energy import _beta_curvature
from .linear import mass_matrix, modes, nudge_size, omega_squared
from .mechanics import System

#: DOP853's relative tolerance for :func:`simulate`: T + U then drifts by some 1e-9 of the energy added.
RTOL = 1e-10
#: ... and for the batches of :func:`simulate_many` (a verdict, not a trajectory, is wanted there).
BATCH_RTOL = 1e-6
#: The longest simulation :func:`simulate` accepts, s.
MAX_TIME = 100.0
#: Output samples per period of the fastest mode (and at least MIN_SAMPLES in all).
SAMPLES_PER_PERIOD = 32
MIN_SAMPLES = 201
MAX_SAMPLES = 200_001
#: A nudge "stays small" while its size (:func:`~graspstab.dynamics.linear.nudge_size`) stays below
#: GROWTH times its initial size.
GROWTH = 2.0

#: Why a member of :func:`simulate_many` did not survive (0: it did).
OUTCOMES = ("survived", "objects separate", "a fingertip lifts off", "a sliding fingertip leaves its minimum (17.b)",
            "a contact slips", "grew", "numerical failure")


class Violation(NamedTuple):
    """The first assumption of the model that fails along a motion."""

    time: float  # s
    code: int  # index into OUTCOMES
    what: str  # in words, naming the contact


def _assumptions(system: System, friction_coefficient) -> list:
    """(code, what) of each assumption the motion checks, in the order of :func:`_margin_values`."""
    out = [(1, "the objects would separate: the normal force between them reaches 0 N")]
    out += [(2, f"finger {fp.name} would lift off: its normal force reaches 0 N") for fp in system.fingers]
    out += [(3, f"sliding finger {fp.name} would leave the minimum of its spring's energy along the "
             "surface (eq 17.b)") for fp in system.fingers if not fp.rolling]
    if friction_coefficient is not None:
        mu = friction_coefficient
        out += [(4, f"finger {fp.name} would slip: |f_t| / f_n reaches mu = {mu:g}")
                for fp in system.fingers if fp.rolling]
        if system.n == 4:
            out.append((4, f"the objects would slip on each other: |f_t| / f_n reaches mu = {mu:g}"))
    return out


def _margin_values(system: System, forces: dict, scale, friction_coefficient) -> list:
    """Each assumption's margin, > 0 while it holds, in units of the force scale (numbers or arrays)."""
    out = [forces["object_normal"] / scale]
    out += [fn / scale for fn in forces["finger_normal"]]
    out += [_beta_curvature(fp.pf, fp.kp, fp.km, s.ew, s.beta) / (fp.pf * fp.pf * (fp.kp + abs(fp.km)))
            for fp, s in zip(system.fingers, system.finger_states(forces["states"]), strict=True) if not fp.rolling]
    if friction_coefficient is not None:
        mu = friction_coefficient
        out += [(mu * fn - abs(ft)) / scale for fp, fn, ft in
                zip(system.fingers, forces["finger_normal"], forces["finger_tangential"], strict=True) if fp.rolling]
        if system.n == 4:
            out.append((mu * forces["object_normal"] - abs(forces["object_tangential"])) / scale)
    return out


def _margins(system: System, forces: dict, scale, friction_coefficient):
    """(code, what, margin) per assumption: each margin > 0 while it holds, in units of the force scale."""
    return [(code, what, value) for (code, what), value in
            zip(_assumptions(system, friction_coefficient),
                _margin_values(system, forces, scale, friction_coefficient), strict=True)]


def _force_scale(system: System):
    """The mean size of the fingertip forces at rest, N: what the margins are measured in."""
    return sum(abs(fp.f) for fp in system.fingers) / len(system.fingers)


@dataclass(frozen=True, eq=False)
class Motion:
    """A simulated nudge: samples of the motion and of what it needs of the contacts.

    Arrays have one row per sample time; finger arrays one column per finger (``finger_names``).
    """

    grasp: Grasp  # the grasp nudged
    nudge: np.ndarray  # epsilon(0), (n,): m, m, rad, m (, m)
    velocity: np.ndarray  # epsilon_dot(0), (n,)
    t: np.ndarray  # sample times, (k,), s (the last one where a violation ends the run)
    q: np.ndarray  # epsilon(t), (k, n)
    qd: np.ndarray  # epsilon_dot(t), (k, n)
    kinetic: np.ndarray  # T, (k,), J
    potential: np.ndarray  # U - U(0), (k,), J (computed without cancellation)
    rest_energy: float  # U(0), the springs' energy at the equilibrium, J
    beta: np.ndarray  # each fingertip's beta (eqs 17.a, 21), (k, F), rad
    finger_names: tuple  # F names
    finger_normal_force: np.ndarray  # (k, F), N, pressing > 0
    finger_tangential_force: np.ndarray  # (k, F), N (0 at sliding fingertips)
    object_normal_force: np.ndarray  # (k,), N, compressive > 0
    object_tangential_force: np.ndarray  # (k,), N (0 when the objects slide on each other)
    violation: Violation | None  # the first assumption that failed, or None
    omega_squared: np.ndarray  # the linear omega^2, (n,), s^-2
    stable: bool  # the paper's verdict (graspstab.analyze)
    reason: str  # and why (graspstab.analyze(grasp).reason)
    evaluations: int  # right-hand sides evaluated by the integrator
    rtol: float  # the integrator's relative tolerance

    @property
    def energy(self) -> np.ndarray:
        """T + U, J (U absolute: U(0) + (U - U(0)))."""
        return self.rest_energy + self.energy_change

    @property
    def energy_change(self) -> np.ndarray:
        """T + U - U(0), J: the energy measured from the equilibrium's."""
        return self.kinetic + self.potential

    @property
    def energy_added(self) -> float:
        """E(0) - U(0): the energy the nudge adds, J."""
        return float(self.energy_change[0])

    @property
    def energy_drift(self) -> float:
        """max abs(E(t) - E(0)) / abs(E(0) - U(0)): how well T + U is conserved, relative to the nudge's energy.

        nan when the nudge adds no energy.  For an unstable grasp the nudge may add almost none
        while the motion exchanges much more: see :attr:`energy_drift_of_motion`.
        """
        change = float(np.max(np.abs(self.energy_change - self.energy_change[0])))
        return change / abs(self.energy_added) if self.energy_added != 0 else float("nan")

    @property
    def energy_drift_of_motion(self) -> float:
        """max abs(E(t) - E(0)) / max T: the drift relative to the largest kinetic energy of the motion."""
        change = float(np.max(np.abs(self.energy_change - self.energy_change[0])))
        top = float(np.max(self.kinetic))
        return change / top if top > 0 else float("nan")

    @property
    def friction_ratio(self) -> np.ndarray:
        """abs(f_t) / f_n each rolling fingertip needs, (k, F); nan at sliding fingertips (they need none)."""
        rolling = np.array([f.friction for _, _, f in self.grasp.fingers])
        with np.errstate(divide="ignore", invalid="ignore"):
            ratio = np.abs(self.finger_tangential_force) / self.finger_normal_force
        return np.where(rolling, ratio, np.nan)

    @property
    def object_friction_ratio(self) -> np.ndarray:
        """abs(f_t) / f_n between the objects when they roll, (k,); nan when they slide."""
        if not self.grasp.object_friction:
            return np.full(self.t.shape, np.nan)
        with np.errstate(divide="ignore", invalid="ignore"):
            return np.abs(self.object_tangential_force) / self.object_normal_force

    @property
    def size(self) -> np.ndarray:
        """The motion's size at each sample, m: :func:`graspstab.dynamics.linear.nudge_size` of epsilon(t)."""
        return nudge_size(self.grasp, self.q)

    def summary(self, width: int = 74) -> str:
        """The run in a few lines, every number at a fixed precision.

        Parameters
        ----------
        width : int
            The longest line, characters (longer ones wrap, indented).

        Returns
        -------
        str
            The verdict, omega^2, the nudge, the run, the energy, the
            forces, the friction needed and the assumptions.
        """
        n = self.q.shape[1]
        w2 = self.omega_squared
        lines = [f"the paper's verdict: {self.reason}",
                 "linear motion: omega^2 = " + ", ".join(number(x, 5) for x in w2) + " s^-2",
                 f"nudge: epsilon(0) = [{', '.join(number(x, 4) for x in self.nudge)}] "
                 f"({'m, m, rad, m, m' if n == 5 else 'm, m, rad, m'}), size {number(1e3 * self.size[0], 4)} mm",
                 f"simulated: 0 to {self.t[-1]:.4f} s, {self.t.size} samples, DOP853 at rtol {self.rtol:g}"]
        added = self.energy_added
        if added == 0.0:
            lines.append("energy added: 0 J (no nudge: the grasp stays at rest)")
        else:
            lines.append(f"energy added: {number(added, 4)} J; T + U conserved to {below(self.energy_drift)} of it")
        N = self.object_normal_force
        top = float(np.max(np.abs(N)))
        lines.append(f"normal force between the objects: {number(N.min(), 4, top)} to {number(N.max(), 4, top)} N")
        top = float(np.max(np.abs(self.finger_normal_force)))
        parts = [f"{name} {number(col.min(), 4, top)} to {number(col.max(), 4, top)}"
                 for name, col in zip(self.finger_names, self.finger_normal_force.T, strict=True)]
        lines.append("fingertips' normal forces (N): " + ", ".join(parts))
        ratio = self.friction_ratio
        parts = [f"{name} {number(np.max(col), 3, 1.0)}" for name, col, (_, _, f)
                 in zip(self.finger_names, ratio.T, self.grasp.fingers, strict=True) if f.friction]
        if self.grasp.object_friction:
            parts.append(f"between the objects {number(np.max(self.object_friction_ratio), 3, 1.0)}")
        lines.append("friction needed, max |f_t| / f_n: " + (", ".join(parts) if parts else "none (no friction)"))
        v = self.violation
        lines.append("assumptions: hold throughout" if v is None else
                     f"assumptions: at t = {v.time:.4f} s {v.what}")
        return "\n".join(textwrap.fill(line, width, subsequent_indent="    ", break_on_hyphens=False)
                         for line in lines)

    def to_dict(self) -> dict:
        """The run as JSON-ready lists (nan as None).

        Returns
        -------
        dict
            ``t`` (s), ``q``, ``energy`` (J), the forces (N), the
            friction ratios, ``omega_squared`` (s^-2), the verdict and
            the violation (``time`` in s, ``what``), lists of floats.
        """
        def clean(a):
            a = np.asarray(a, float)
            return np.where(np.isfinite(a), a, np.nan).tolist() if a.ndim else float(a)

        def nan_to_none(x):
            if isinstance(x, dict):
                return {k: nan_to_none(v) for k, v in x.items()}
            if isinstance(x, list):
                return [nan_to_none(y) for y in x]
            return None if isinstance(x, float) and not math.isfinite(x) else x

        v = self.violation
        return nan_to_none({
            "t": clean(self.t), "q": clean(self.q), "energy": clean(self.energy),
            "energy_added": self.energy_added, "energy_drift": self.energy_drift,
            "object_normal_force": clean(self.object_normal_force),
            "object_tangential_force": clean(self.object_tangential_force),
            "finger_names": list(self.finger_names),
            "finger_normal_force": clean(self.finger_normal_force),
            "finger_tangential_force": clean(self.finger_tangential_force),
            "friction_ratio": clean(self.friction_ratio),
            "omega_squared": clean(self.omega_squared), "stable": bool(self.stable), "reason": self.reason,
            "violation": None if v is None else {"time": v.time, "what": v.what}})


def below(x: float) -> str:
    """'below 1e-09' for the smallest power of ten above x.

    Parameters
    ----------
    x : float
        A non-negative number (a relative drift, say).

    Returns
    -------
    str
        ``below 1e-NN``; ``exactly (0)`` for 0, ``nan`` if not finite.
    """
    if not np.isfinite(x):
        return "nan"
    if x == 0:
        return "exactly (0)"
    return f"below 1e{math.ceil(math.log10(x)):+03d}"


def _check_single(grasp: Grasp, what: str):
    if not isinstance(grasp, Grasp):
        raise UsageError("grasp", f"{what} takes a graspstab.Grasp (got {type(grasp).__name__})")
    if grasp.batch_shape != ():
        raise GraspError("", f"{what} takes one grasp; this one holds a batch of shape {grasp.batch_shape}: "
                         "pick one with grasp.item(index)")


def _as_coordinates(value, n: int, name: str) -> np.ndarray:
    try:
        v = np.array(value, dtype=float)
    except (TypeError, ValueError):
        raise UsageError(name, f"must be {n} numbers (got {value!r})") from None
    labels = "alpha_1 .. alpha_5 of eq (16)" if n == 5 else "alpha_1 .. alpha_4 of eq (28)"
    if v.shape != (n,):
        raise UsageError(name, f"this grasp has {n} independent parameters ({labels}); got shape {v.shape}")
    if not np.all(np.isfinite(v)):
        raise UsageError(name, f"must be finite (got {v.tolist()})")
    return v


def _tolerances(system: System, M0: np.ndarray, size: float, w_max: float, rtol: float) -> np.ndarray:
    """atol per component: rtol x (the amount of each coordinate that moves the mass by ``size``)."""
    total = system.mass[0] + system.mass[1]
    per = size * np.sqrt(total / np.diagonal(M0, axis1=-2, axis2=-1))
    return rtol * np.concatenate([per, per * w_max], -1)


def simulate(grasp: Grasp, nudge, t_end: float, *, velocity=None, samples: int | None = None, rtol: float = RTOL,
             friction_coefficient: float | None = None, stop: bool = True) -> Motion:
    """The motion after a nudge: Lagrange's equations of the objects in the springs' potential.

    ``nudge`` is epsilon(0) (n numbers: m, m, rad, m, m of eq 16, or the 4 of eq 28), released
    with ``velocity`` (default 0); ``t_end`` in s.  The state is sampled ``samples`` times,
    evenly from 0 to t_end (default: 32 samples per period of the fastest linear mode, at least
    201).  With ``stop`` the run ends where an assumption of the model first fails (see the
    module docstring); the last sample is then that moment.  ``friction_coefficient`` (mu):
    also stop where a contact with friction would need abs(f_t) / f_n > mu.
    The right-hand side is
    :meth:`~graspstab.dynamics.mechanics.System.accelerations_fast`,
    tested against the reference
    :meth:`~graspstab.dynamics.mechanics.System.accelerations`; the
    event, at the end of each step, reuses the sliding fingertips' betas
    of the step's last right-hand side (no Newton steps again).

    Parameters
    ----------
    grasp : Grasp
        One grasp, with inertia
        (:func:`~graspstab.dynamics.grasps.with_inertia`).
    nudge : array_like, shape (n,)
        epsilon(0): m, m, rad, m, m (eq 16) or m, m, rad, m (eq 28).
    t_end : float
        The simulated time, s (at most MAX_TIME).
    velocity : array_like, shape (n,), optional
        eps_dot(0), m/s and rad/s (default 0).
    samples : int, optional
        Samples from 0 to t_end (default from the fastest mode).
    rtol : float
        DOP853's relative tolerance (1e-14 to 1e-3).
    friction_coefficient : float, optional
        mu: stop where a contact with friction needs more.
    stop : bool
        End the run where an assumption of the model first fails.

    Returns
    -------
    Motion
        The samples (t, epsilon, forces, energy) and the violation.

    A small nudge of a stable grasp oscillates at the linear frequencies and conserves T + U:

    >>> from graspstab import paper
    >>> g = paper.example_grasp(3, 30.0, inertia=True)
    >>> m = simulate(g, [1e-4, 0, 0, 0, 0], 0.1)  # alpha_1: its own mode
    >>> m.violation is None, m.energy_drift < 1e-8
    (True, True)
    >>> print(f"{m.q[:, 0].min():.6f} m")  # omega^2 = 4 k / (m_1 + m_2)
    -0.000100 m
    """
    _check_single(grasp, "simulate")
    system = System(grasp)
    n = system.n
    q0 = _as_coordinates(nudge, n, "nudge")
    v0 = np.zeros(n) if velocity is None else _as_coordinates(velocity, n, "velocity")
    try:
        t_end = float(t_end)
    except (TypeError, ValueError):
        raise UsageError("t_end", f"must be a number of seconds (got {t_end!r})") from None
    if not (np.isfinite(t_end) and 0 < t_end <= MAX_TIME):
        raise UsageError("t_end", f"must be > 0 and at most {MAX_TIME:g} s (got {t_end:g})")
    if not (np.isfinite(rtol) and 1e-14 <= rtol <= 1e-3):
        raise UsageError("rtol", f"must be between 1e-14 and 1e-3 (got {rtol:g})")
    if friction_coefficient is not None and not (np.isfinite(friction_coefficient) and friction_coefficient > 0):
        raise UsageError("friction_coefficient", f"must be > 0 (got {friction_coefficient})")

    w2 = omega_squared(grasp)
    M0 = mass_matrix(grasp)
    w_max = math.sqrt(float(np.max(np.abs(w2))))
    if samples is None:
        samples = int(min(MAX_SAMPLES, max(MIN_SAMPLES, math.ceil(t_end * w_max / (2 * math.pi) * SAMPLES_PER_PERIOD))))
    if not (isinstance(samples, (int, np.integer)) and 2 <= samples <= MAX_SAMPLES):
        raise UsageError("samples", f"must be a whole number from 2 to {MAX_SAMPLES} (got {samples!r})")
    size = float(nudge_size(grasp, q0)) + float(nudge_size(grasp, v0)) / w_max
    if size == 0.0:
        size = 1e-12  # no nudge: the grasp stays at rest
    atol = _tolerances(system, M0, size, w_max, rtol)
    scale = _force_scale(system)

    fast = system.accelerations_fast

    def rhs(t, y):  # the fast form of System.accelerations (tested against it); solve_ivp makes the list an array
        state = y.tolist()
        return state[n:] + fast(state)

    assumptions = _assumptions(system, friction_coefficient)

    def values(y):  # at the state the last right-hand side saw: its sliding betas reused, no Newton steps
        state = y.tolist()
        forces = system.forces(state[:n], state[n:], solved=system.solved_at(state))
        return _margin_values(system, forces, scale, friction_coefficient)

    def margins(y):
        return [(code, what, v) for (code, what), v in zip(assumptions, values(y), strict=True)]

    def event(t, y):
        return min(values(y))

    event.terminal = True
    event.direction = -1
    y0 = np.concatenate([q0, v0])
    violation = None
    first = margins(y0)
    bad = [(code, what) for code, what, m in first if not m > 0]
    t_eval = np.linspace(0.0, t_end, samples)
    if bad and stop:
        violation = Violation(0.0, *bad[0])
        t_s, Y, nfev = np.zeros(1), y0[:, None], 0
    else:
        sol = solve_ivp(rhs, (0.0, t_end), y0, method="DOP853", t_eval=t_eval, rtol=rtol, atol=atol,
                        events=event if stop else None)
        if sol.status == -1:
            raise GraspError("", f"the integration failed: {sol.message}")
        t_s, Y, nfev = sol.t, sol.y, sol.nfev
        if stop and sol.status == 1 and sol.t_events[0].size:
            te, ye = float(sol.t_events[0][0]), sol.y_events[0][0]
            t_s, Y = np.append(t_s[t_s < te], te), np.concatenate([Y[:, t_s < te], ye[:, None]], 1)
            code, what, _ = min(margins(ye), key=lambda item: item[2])
            violation = Violation(te, code, what)
    return _record(grasp, system, q0, v0, t_s, Y, violation, w2, nfev, rtol)


def _record(grasp, system, q0, v0, t, Y, violation, w2, nfev, rtol) -> Motion:
    n = system.n
    q, qd = [Y[k] for k in range(n)], [Y[n + k] for k in range(n)]
    system.beta_guess = [0.0] * len(system.fingers)
    forces = system.forces(q, qd)
    states = forces["states"]
    F = len(system.fingers)
    verdict = analyze(grasp)

    def columns(values):
        return np.stack([np.broadcast_to(np.asarray(v, float), t.shape) for v in values], -1) if F else \
            np.zeros(t.shape + (0,))

    return Motion(
        grasp=grasp, nudge=q0, velocity=v0, t=t, q=Y[:n].T.copy(), qd=Y[n:].T.copy(),
        kinetic=np.broadcast_to(system.kinetic(q, qd), t.shape).copy(),
        potential=np.broadcast_to(system.potential_fast(q, states), t.shape).copy(),
        rest_energy=float(system.rest_potential()), beta=columns([s.beta for s in states]),
        finger_names=system.names, finger_normal_force=columns(forces["finger_normal"]),
        finger_tangential_force=columns(forces["finger_tangential"]),
        object_normal_force=np.broadcast_to(forces["object_normal"], t.shape).copy(),
        object_tangential_force=np.broadcast_to(forces["object_tangential"], t.shape).copy(),
        violation=violation, omega_squared=w2, stable=bool(verdict.stable), reason=str(verdict.reason),
        evaluations=int(nfev), rtol=rtol)


# -- batches ---------------------------------------------------------------------------------------------
class Outcome(NamedTuple):
    """What became of each member of a batch of nudges."""

    code: np.ndarray  # (B,) int: 0 survived, else the index into OUTCOMES of the first failure
    time: np.ndarray  # (B,) s: when it failed (t_end when it survived)
    growth: np.ndarray  # (B,): the largest size(t) / size(0) seen (up to the failure)


def simulate_many(system: System, nudges: np.ndarray, t_end: float, *, growth: float = GROWTH,
                  rtol: float = BATCH_RTOL, friction_coefficient: float | None = None, checks: int = 16) -> Outcome:
    """Many nudges of a batch system at once (members ``system.size``, nudges (B, n), released at rest).

    The stacked equations are integrated in short stretches; after each, every member is checked
    at ``checks`` samples per period of the fastest mode: the assumptions of the model (as in
    :func:`simulate`) and its size, which must stay below ``growth`` times the initial size.  A
    member that fails leaves the batch.

    Parameters
    ----------
    system : System
        A batch system of B members
        (:meth:`~graspstab.dynamics.mechanics.System.take`).
    nudges : array_like, shape (B, n)
        epsilon(0) of each member, m and rad (released at rest).
    t_end : float
        The simulated time, s.
    growth : float
        A member fails once its size exceeds this times its first.
    rtol : float
        DOP853's relative tolerance.
    friction_coefficient : float, optional
        mu: a contact with friction that needs more fails.
    checks : int
        Checks per period of the fastest linear mode.

    Returns
    -------
    Outcome
        ``code`` (B,) int (0 survived, else the index into OUTCOMES),
        ``time`` (B,) s, ``growth`` (B,).
    """
    if system.source is None:
        raise UsageError("system", "simulate_many takes a batch: System(grasp).take(index) repeats one grasp")
    n, B = system.n, system.size
    nudges = np.asarray(nudges, float).reshape(B, n)
    M0 = np.broadcast_to(system.mass_matrix([0.0] * n), (B, n, n))
    total = np.asarray(system.mass[0] + system.mass[1], float) * np.ones(B)

    def sizes(q, idx):  # q (..., members idx, n)
        return np.sqrt(np.einsum("...i,...ij,...j->...", q, M0[idx], q) / total[idx])

    size0 = sizes(nudges, np.arange(B))
    code, when, worst = np.zeros(B, int), np.full(B, float(t_end)), np.ones(B)
    alive = np.arange(B)
    # the fastest linear mode sets the stretches and the checks
    w2 = generalized_eigh(system.hessians(), M0)
    w_max = float(np.sqrt(np.max(np.abs(w2))))
    period = 2 * math.pi / w_max
    stretch = max(period, min(t_end / 8, 20 * period))
    per = size0[:, None] * np.sqrt(total[:, None] / np.diagonal(M0, axis1=-2, axis2=-1))
    atol_all = rtol * np.concatenate([per, per * w_max], 1)  # (B, 2n)
    scale = np.asarray(_force_scale(system)) * np.ones(B)
    y = np.concatenate([nudges, np.zeros((B, n))], 1)  # (B, 2n)
    t = 0.0
    while t < t_end and alive.size:
        sub = system.take(alive)
        m = alive.size
        t1 = min(t_end, t + stretch)
        k = max(2, int(math.ceil((t1 - t) / period * checks)) + 1)
        atol = atol_all[alive].ravel()

        def rhs(_, yy, sub=sub, m=m):
            Y = yy.reshape(m, 2 * n)
            qdd = sub.accelerations([Y[:, k] for k in range(n)], [Y[:, n + k] for k in range(n)])[0]
            out = np.concatenate([Y[:, n:], qdd], 1)
            return np.where(np.isfinite(out), out, 0.0).ravel()

        sol = solve_ivp(rhs, (t, t1), y[alive].ravel(), method="DOP853", t_eval=np.linspace(t, t1, k),
                        rtol=rtol, atol=atol)
        if sol.status == -1 or sol.y.shape[1] != k:
            code[alive], when[alive] = 6, t
            break
        Yk = sol.y.reshape(m, 2 * n, k)  # member, component, sample
        # check every sample: the members as a batch over (sample, member)
        samples_q = [Yk[:, c, :].T for c in range(n)]  # (k, m) each
        samples_qd = [Yk[:, n + c, :].T for c in range(n)]
        sub.beta_guess = [0.0] * len(sub.fingers)
        forces = sub.forces(samples_q, samples_qd)
        margin = np.full((k, m), np.inf)
        first_code = np.zeros((k, m), int)
        for c, _, value in _margins(sub, forces, scale[alive], friction_coefficient):
            value = np.where(np.isfinite(value), value, -np.inf)
            worse = value < margin
            first_code = np.where(worse & (value <= 0), c, first_code)
            margin = np.minimum(margin, value)
        ratio = sizes(np.moveaxis(Yk[:, :n, :], -1, 0), alive) / size0[alive]  # (k, m)
        grew = ~(ratio <= growth)
        failed_contact = margin <= 0
        failed = failed_contact | grew
        first = np.where(failed.any(0), np.argmax(failed, 0), -1)
        for idx_local, sample in enumerate(first):
            member = alive[idx_local]
            upto = ratio[: (sample + 1 if sample >= 0 else k), idx_local]
            worst[member] = max(worst[member], float(np.nanmax(np.where(np.isfinite(upto), upto, np.inf))))
            if sample >= 0:
                when[member] = sol.t[sample]
                code[member] = first_code[sample, idx_local] if failed_contact[sample, idx_local] else 5
        y[alive] = Yk[:, :, -1]
        alive = alive[first < 0]
        t = t1
    return Outcome(code, when, worst)


class Survival(NamedTuple):
    """The largest nudge along each direction that survives: :func:`survivable_nudge`."""

    size: np.ndarray  # batch + (directions,): the largest size (m, rms) up to which every nudge tried survived
    next_size: np.ndarray  # batch + (directions,): the smallest size tried that failed (inf: none did)
    failure: np.ndarray  # batch + (directions,) int: why that one failed (index into OUTCOMES; 0: none failed)
    low: float  # the smallest size tried, m (size 0: even that one failed)
    high: float  # the largest size tried, m (size == high: none failed)
    omega_squared: np.ndarray  # batch + (n,): the linear omega^2, s^-2
    directions: np.ndarray  # batch + (n, directions): as given (the default modes scaled to a size of 1 m each)


def survivable_nudge(grasp: Grasp, directions=None, *, t_end: float = 0.5, low: float = 5e-5, high: float = 1.28e-2,
                     sizes: int = 9, refine: int = 3, signs=(1.0, -1.0), growth: float = GROWTH,
                     friction_coefficient: float | None = None, rtol: float = BATCH_RTOL) -> Survival:
    """How large a nudge the grasp survives along each mode: bounded for ``t_end`` and contacts holding.

    Along each direction (by default every linear mode of :func:`graspstab.dynamics.linear.modes`, each
    scaled to a size of 1 m), a nudge of size s (m, root mean square displacement of the objects'
    mass, :func:`graspstab.dynamics.linear.nudge_size`) released at rest *survives* when, for ``t_end``
    seconds, its size stays below ``growth`` times s and every assumption of the model holds (the
    objects press on each other, every fingertip presses, every sliding fingertip stays at a
    minimum of its spring's energy, and, with ``friction_coefficient``, no contact needs more
    friction).  Both signs of each direction must survive.  Tried: ``sizes`` sizes evenly spaced
    in log s from ``low`` to ``high``, then ``refine`` more between the last one that survived (with
    every smaller one) and the first one that failed: the result is within a factor
    (high / low)^(1 / ((sizes - 1) (refine + 1))) of the boundary, 1.19 by default.  Every grasp,
    direction, sign and size of a pass is one batch (:func:`simulate_many`).  ``grasp`` may be a
    batch (a sweep over kappa_co, say).

    Parameters
    ----------
    grasp : Grasp
        A grasp or a batch of them (batch shape ``b``), with inertia.
    directions : array_like, shape (n, D), optional
        The directions tried, m and rad per m of size (default every
        linear mode, D = n).
    t_end : float
        How long each nudge must survive, s.
    low, high : float
        The smallest and the largest size tried, m.
    sizes : int
        Sizes tried first, evenly in log s.
    refine : int
        Sizes tried then between the last survivor and the first
        failure.
    signs : sequence of float
        The signs of each direction tried (all must survive).
    growth : float
        A nudge fails once its size exceeds this times its first.
    friction_coefficient : float, optional
        mu: a contact with friction that needs more fails.
    rtol : float
        DOP853's relative tolerance of each batch.

    Returns
    -------
    Survival
        ``size``, ``next_size`` (m) and ``failure`` per grasp and
        direction, shape ``(*b, D)``; ``omega_squared`` (s^-2) and
        ``directions``.

    >>> from graspstab import paper
    >>> g = paper.example_grasp(1, 60.0, inertia=True)
    >>> s = survivable_nudge(g, t_end=0.2, sizes=2, refine=0)
    >>> float(s.size[0]), OUTCOMES[s.failure[0]]  # no nudge stays small
    (0.0, 'grew')
    """
    if not (0 < low < high and sizes >= 2):
        raise UsageError("low, high, sizes", f"need 0 < low < high and sizes >= 2 (got {low:g}, {high:g}, {sizes})")
    if not refine >= 0:
        raise UsageError("refine", f"need refine >= 0 (got {refine})")
    system = System(grasp)
    n = system.n
    w2, V = modes(grasp)
    shape = grasp.batch_shape
    G = int(np.prod(shape))
    V = V.reshape((G, n, n)) if directions is None else np.broadcast_to(
        np.asarray(directions, float), (G, n, np.shape(directions)[-1]))
    D = V.shape[-1]
    signs = np.asarray(signs, float)

    def survive(log_size):
        """Per (grasp, direction) and per size column: (both signs survived, the failure code)."""
        P, L = log_size.shape
        g, d, sg, lv = np.meshgrid(np.arange(G), np.arange(D), np.arange(signs.size), np.arange(L), indexing="ij")
        pair = (g * D + d).ravel()
        amp = np.exp(log_size[pair, lv.ravel()])
        unit = V[g.ravel(), :, d.ravel()] * signs[sg.ravel(), None]
        out = simulate_many(system.take(g.ravel()), unit * amp[:, None], t_end, growth=growth, rtol=rtol,
                            friction_coefficient=friction_coefficient)
        code = out.code.reshape(G * D, signs.size, L)
        return (code == 0).all(1), code.max(1)

    grid = np.broadcast_to(np.linspace(math.log(low), math.log(high), sizes), (G * D, sizes))
    ok, code = survive(grid)
    count = np.argmin(np.concatenate([ok, np.zeros((G * D, 1), bool)], 1), 1)  # leading survivors
    size = np.where(count > 0, np.exp(grid[np.arange(G * D), np.maximum(count - 1, 0)]), 0.0)
    failed = count < sizes
    next_size = np.where(failed, np.exp(grid[np.arange(G * D), np.minimum(count, sizes - 1)]), np.inf)
    failure = np.where(failed, code[np.arange(G * D), np.minimum(count, sizes - 1)], 0)
    between = failed & (count > 0)
    if refine and between.any():
        lo, hi = np.log(size[between]), np.log(next_size[between])
        fine = lo[:, None] + (hi - lo)[:, None] * np.arange(1, refine + 1) / (refine + 1)
        full = np.zeros((G * D, refine))
        full[between] = fine
        ok2, code2 = survive(full)
        ok2, code2, fine_all = ok2[between], code2[between], full[between]
        count2 = np.argmin(np.concatenate([ok2, np.zeros((ok2.shape[0], 1), bool)], 1), 1)
        rows = np.arange(ok2.shape[0])
        new_size = np.where(count2 > 0, np.exp(fine_all[rows, np.maximum(count2 - 1, 0)]), size[between])
        new_next = np.where(count2 < refine, np.exp(fine_all[rows, np.minimum(count2, refine - 1)]), next_size[between])
        new_fail = np.where(count2 < refine, code2[rows, np.minimum(count2, refine - 1)], failure[between])
        size[between], next_size[between], failure[between] = new_size, new_next, new_fail
    out_shape = shape + (D,)
    return Survival(size=size.reshape(out_shape), next_size=next_size.reshape(out_shape),
                    failure=failure.reshape(out_shape), low=low, high=high, omega_squared=w2,
                    directions=V.reshape(shape + (n, D)))


from ..core.args import check_module  # noqa: E402 - after the definitions it wraps

check_module(globals())
