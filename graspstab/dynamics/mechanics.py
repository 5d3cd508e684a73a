"""The equations of motion: the exact potential U(epsilon), its gradient, the objects' kinetic energy.

The configuration is the paper's epsilon: alpha_1 .. alpha_5 of eq (16) when the objects slide on
each other, alpha_1 .. alpha_4 of eq (28) when they roll (alpha_5 = -alpha_4, eq 27).  The
fingertips are massless, as in the paper: a rolling one follows eq (21), a sliding one sits where
its spring's energy is stationary along the surface, eq (17.a).  So the potential is the springs'
energy of eqs (14)-(15) at the finite motion, and the kinetic energy is the two objects',

    T = 1/2 eps_dot^T M(eps) eps_dot,  M = sum_i m_i J_i^T J_i + I_i z_i z_i^T,

where J_i = d x_gi / d eps is the Jacobian of object i's centre of mass and z_i = d zeta_i / d eps
that of its turn (both from eq 6).  Lagrange's equations are then

    M(eps) eps_ddot = -dU/deps - sum_i m_i J_i^T (dJ_i/dt eps_dot),

with no gravity (the paper has none).

Where eq (6) puts object i, in the fixed frame Sigma_c (the contact point before the motion, x
axis from object 1 to object 2): a point X of the object goes to

    a - Rot(alpha_3) c_coi + Rot(zeta_i) (X + c_coi),  a = (alpha_1, alpha_2),
    zeta_i = alpha_3 + kappa_coi alpha_{4 or 5}                                    (6.b)

(the centre -c_coi of its circle at the contact between the objects moves by delta x_coi of
6.a, and the object turns by zeta_i = delta zeta_coi about it).

Everything is written out by hand for finite motions, with plane vectors as complex numbers
(x + iy: Rot(theta) v is exp(i theta) v, and (Rot(theta) - I) v is expm1(i theta) v, exact for
small theta).  The same code runs on Python numbers (one grasp, one configuration: the fast path
of an integration) and on numpy arrays (a batch of grasps, or every sample of a trajectory at
once), which broadcast.  U has one implementation, :func:`graspstab.exact.energy.potential_energy`;
the integrator's fast form of it, :meth:`System.potential_fast`, is evaluated relative to the
equilibrium, U - U(0) = sum_ij f_ij^T d_ij + 1/2 d_ij^T K_ij d_ij with d_ij = delta x_fij of eq
(13), so that a nudge's energy is not lost in the rounding of U(0).  Likewise eq (17.a) has one
implementation, :func:`graspstab.exact.energy.sliding_beta`; the beta of a sliding fingertip here
comes from its fast form on these complex numbers, which sits next to it in graspstab.exact.energy
(``_sliding_beta_fast``) and is tested against it; simulate's right-hand side,
:meth:`~graspstab.dynamics.mechanics.System.accelerations_fast`, writes the same Newton steps out
on floats, checked against :meth:`~graspstab.dynamics.mechanics.System.accelerations`, which calls
it.  tests/test_dynamics.py checks the fast U against :func:`graspstab.exact.energy.potential_energy`,
dU/deps against finite differences of it, M against finite differences of the objects' poses from
:func:`graspstab.exact.displacement.object_transform`, and the contact forces against Newton's
third law and the balance of moments.
"""

from __future__ import annotations

import copy
import math
from typing import NamedTuple

import numpy as np

from ..core.frames import grasp_frames
from ..core.hessians import hessian
from ..core.model import Grasp
from ..errors import GraspError, UsageError
from ..exact.energy import (  # eq (17)'s fast form, unwrapped: no argument checks per step
    BETA_ITERATIONS,  # noqa: F401 - importable from here, where it was defined
    BETA_TOL,  # noqa: F401 - importable from here, where it was defined
    _beta_curvature,
    _expm1i,
    _is_scalar,
    _sliding_beta_fast,
)


def as_complex(v):
    """Plane vectors as complex numbers x + iy.

    Parameters
    ----------
    v : array_like, shape (..., 2)
        Plane vectors (any unit).

    Returns
    -------
    numpy.ndarray, shape (...)
        complex, x + iy.
    """
    v = np.asarray(v, float)
    return v[..., 0] + 1j * v[..., 1]


def as_vector(z) -> np.ndarray:
    """Complex numbers as plane vectors: the inverse of :func:`as_complex`.

    Parameters
    ----------
    z : array_like, shape (...)
        complex, x + iy.

    Returns
    -------
    numpy.ndarray, shape (..., 2)
        (x, y).
    """
    z = np.asarray(z)
    return np.stack([z.real, z.imag], -1)


def check_dynamics_grasp(grasp: Grasp) -> None:
    """Raise GraspError unless the grasp has what the motion needs.

    That is each object's inertia, round contacts only (no curvature 0)
    and at least one finger.

    Parameters
    ----------
    grasp : Grasp
        A grasp or a batch of them.
    """
    for i, obj in enumerate(grasp.objects):
        if obj.inertia is None:
            raise GraspError(
                f"objects[{i}].inertia",
                "missing: the motion needs each object's mass, moment_of_inertia and centre_of_mass "
                "(the grasp file's \"inertia\"; `graspstab example ... --inertia` writes the example's)")
        for j, f in enumerate(obj.fingers):
            if np.any(np.asarray(f.curvature) == 0) or np.any(np.asarray(f.finger_curvature) == 0):
                raise GraspError(
                    grasp.finger_label(i, j),
                    "a flat contact (curvature or finger_curvature 0): graspstab.dynamics covers round "
                    "contacts only; the exact energy it is built on (graspstab.exact) turns each fingertip "
                    "about the centres of curvature, which a flat surface has at infinity")
    if not any(obj.fingers for obj in grasp.objects):
        raise GraspError("objects", "no finger holds either object: there is no potential to move in")


class FingerParameters(NamedTuple):
    """What the motion needs of finger j on object i (numbers, or arrays over a batch)."""

    on: int  # its object, 0 or 1
    rolling: bool  # friction at the fingertip: it rolls (eq 21); otherwise it slides (eq 17.a)
    name: str  # e.g. "11"
    r: complex  # coi R_cij as a unit complex number
    p: complex  # coi p_cij of eq (12), m
    pf: float  # 1 / kappa~_ij: cij p_fij = pf u_1 (eq 2), m
    rc: float  # 1 / kappa_cij, m
    rho: float  # kappa~ / kappa_cij of eq (21)
    kp: float  # (k_x + k_y) / 2: K v = kp v + km conj(v), N/m
    km: float  # (k_x - k_y) / 2, N/m
    f: complex  # f_ij of eq (5) in Sigma_fij, N
    rp: float  # rho pf of a rolling fingertip (d beta / d zeta times pf, eq 21), 0 for a sliding one, m


_ARRAY_FIELDS = ("r", "p", "pf", "rc", "rho", "kp", "km", "f", "rp")


class Stack(NamedTuple):
    """A batch's fingers stacked on a last axis: every field (B, F), ``rolling`` and ``sel1`` (F,)."""

    fingers: FingerParameters  # fields (B, F); ``on``, ``rolling`` (F,)
    fc: np.ndarray  # c_coi of each finger's object, (B, F) complex
    fkappa: np.ndarray  # kappa_coi of each finger's object, (B, F)
    sel1: np.ndarray  # 1.0 where the finger holds object 2, (F,)
    rolling: tuple | bool  # True / False when all fingers agree, else (the sliding fingers' indices, their parameters)


class Configuration(NamedTuple):
    """The objects at one configuration: alpha (5), each object's turn and the rotations of eq (6)."""

    alpha: list  # alpha_1 .. alpha_5 of eq (16)
    zeta: tuple  # zeta_1, zeta_2 of eq (6.b), rad
    e3m1: complex  # exp(i alpha_3) - 1: Rot(alpha_3) - I
    ezm1: tuple  # exp(i zeta_i) - 1: Rot(zeta_i) - I
    stacked: tuple | None = None  # for a batch: a, e3m1, zeta and ezm1 of each finger's object, (..., B, F)


class FingerState(NamedTuple):
    """A fingertip at one configuration (numbers, or arrays)."""

    beta: float  # its direction on the object's circle, from the initial normal (eq 13), rad
    ebm1: complex  # exp(i beta) - 1
    moved: complex  # Sigma_cij after the motion, seen from the initial Sigma_coi (eq 11.a before R^T), m
    dxf: complex  # delta x_fij of eq (13), in Sigma_fij, m
    w: complex  # the spring's force K (x0 + dxf), pressing positive, in Sigma_fij, N
    ew: complex  # w in the current normal frame exp(-i beta) w: real part normal, imaginary tangential, N


def _finger_state(fp: FingerParameters, rolling, a, e3m1, fc, zeta_f, ezm1_f, guess) -> FingerState:
    """One fingertip (or a stack of them): eqs (6.a), (11.a), (13), beta of (21) or (17.a).

    ``rolling``: True, False, or for a stack (the indices of its sliding fingers, their parameters).
    """
    moved = a - e3m1 * fc + ezm1_f * fp.p  # (6.a) and (11.a)
    dxc = fp.r.conjugate() * moved  # (11.a): R^T [...]
    base = fp.f + fp.kp * dxc + fp.km * dxc.conjugate()  # K (x0 + dxc)
    if rolling is True:
        beta = fp.rho * zeta_f  # (21)
    elif rolling is False:
        beta = _sliding_beta_fast(fp.pf, fp.kp, fp.km, base, guess)  # (17.a)
    else:  # a stack with both kinds: Newton on the sliding columns only
        sl, part = rolling
        beta = fp.rho * zeta_f
        beta[..., sl] = _sliding_beta_fast(part.pf, part.kp, part.km, base[..., sl], guess[..., sl])
    ebm1 = _expm1i(beta)
    u = fp.pf * ebm1
    w = base + fp.kp * u + fp.km * u.conjugate()
    return FingerState(beta, ebm1, moved, dxc + u, w, (1.0 + ebm1).conjugate() * w)


def _finger_gradient(fp: FingerParameters, s: FingerState, e3, fc, ez_f):
    """A fingertip's share of dU/dalpha: its force R w (Sigma_c axes), dU/dzeta_i, and dU/dalpha_3.

    Re(conj(i X) Y) = Im(conj(X) Y) turns each derivative of Rot(theta) X along theta into one product.
    """
    wc = fp.r * s.w  # R w: the spring's force in Sigma_c axes
    g_zeta = ((ez_f * fp.p).conjugate() * wc).imag + fp.rp * s.ew.imag  # + (dU/dbeta) (dbeta/dzeta), eq (21)
    return wc, g_zeta, g_zeta - ((e3 * fc).conjugate() * wc).imag


class System:
    """One grasp, or a batch of grasps of the same structure, ready for the equations of motion.

    For a single grasp every parameter is a Python number (fast scalar arithmetic, a loop over
    the fingers); for a batch, a numpy array over the batch (flattened to one axis), and the
    fingers are stacked on a last axis.  Configurations are sequences of n coordinates, each a
    number or an array that broadcasts with the parameters (for a batch, its last axis the batch).
    """

    def __init__(self, grasp: Grasp):
        check_dynamics_grasp(grasp)
        self.grasp = grasp
        self.n = grasp.n_coordinates
        shape = grasp.batch_shape
        self.shape = shape
        self.size = int(np.prod(shape))
        frames = grasp_frames(grasp)

        def num(x, complex_=False):
            x = np.asarray(x, float)
            if complex_:
                x = as_complex(x)
            if shape == ():
                return complex(x) if complex_ else float(x)
            return np.broadcast_to(x, shape).reshape(-1).copy()

        self.c = tuple(num(o.co_c_co, complex_=True) for o in frames.objects)  # c_coi of eq (7)
        self.kappa = tuple(num(o.kappa_co) for o in frames.objects)
        # the centre of mass seen from Sigma_coi's origin -c_coi, Sigma_c axes
        self.d = tuple(num(o.point_in_c(obj.inertia.centre) + o.co_c_co, complex_=True)
                       for o, obj in zip(frames.objects, grasp.objects, strict=True))
        self.mass = tuple(num(obj.inertia.mass) for obj in grasp.objects)
        self.moment = tuple(num(obj.inertia.moment) for obj in grasp.objects)
        self.fingers = tuple(
            FingerParameters(
                on=i, rolling=finger.friction, name=finger.name or f"{i + 1}{j + 1}",
                r=num(fr.co_R_c[..., :, 0], complex_=True), p=num(fr.co_p_c, complex_=True),
                pf=num(1.0 / fr.kappa_t), rc=num(1.0 / fr.kappa_c), rho=num(fr.kappa_t / fr.kappa_c),
                kp=num(0.5 * (fr.K[..., 0] + fr.K[..., 1])), km=num(0.5 * (fr.K[..., 0] - fr.K[..., 1])),
                f=num(fr.f, complex_=True),
                rp=num(1.0 / fr.kappa_c if finger.friction else 0.0 * fr.kappa_c))
            for fr, (i, j, finger) in zip(frames.fingers, grasp.fingers, strict=True))
        self.names = tuple(fp.name for fp in self.fingers)
        self.source = None if shape == () else np.arange(self.size)  # each member's index in grasp's flat batch
        self._restack()

    def _restack(self):
        self.beta_guess = [0.0] * len(self.fingers)  # the last sliding betas: Newton's start
        self.stack_guess = 0.0
        self.last_solved = None  # accelerations_fast's last state and sliding betas (see there)
        if self.source is None:
            self.stack = None
            self._fast_constants()
            return
        self._fast = None  # accelerations_fast is for one grasp
        fs = self.fingers
        stacked = {name: np.stack([getattr(fp, name) for fp in fs], -1) for name in _ARRAY_FIELDS}
        on = np.array([fp.on for fp in fs])
        rolling = np.array([fp.rolling for fp in fs])
        sel1 = (on == 1).astype(float)
        fp = FingerParameters(on=on, rolling=rolling, name="", **stacked)
        fc = self.c[0][:, None] + sel1 * (self.c[1] - self.c[0])[:, None]
        fkappa = self.kappa[0][:, None] + sel1 * (self.kappa[1] - self.kappa[0])[:, None]
        if np.all(rolling == rolling[0]):
            flag = bool(rolling[0])
        else:  # the sliding fingers' indices and their parameters
            sl = np.flatnonzero(~rolling)
            flag = (sl, FingerParameters(*(x[..., sl] if np.ndim(x) else x for x in fp)))
        self.stack = Stack(fp, fc, fkappa, sel1, flag)

    def take(self, index) -> System:
        """A batch system of the members ``index``.

        A single grasp's numbers are repeated, a batch's picked.

        Parameters
        ----------
        index : array_like of int, shape (B,)
            Members of this system's flattened batch (0 for one grasp).

        Returns
        -------
        System
            A batch of B members (``source`` maps each to the grasp's batch).
        """
        index = np.asarray(index, int).ravel()

        def pick(x):
            return np.full(index.shape, x) if np.ndim(x) == 0 else np.asarray(x)[index]

        out = copy.copy(self)
        out.c, out.kappa, out.d = (tuple(pick(x) for x in getattr(self, name)) for name in ("c", "kappa", "d"))
        out.mass, out.moment = (tuple(pick(x) for x in getattr(self, name)) for name in ("mass", "moment"))
        out.fingers = tuple(fp._replace(**{name: pick(getattr(fp, name)) for name in _ARRAY_FIELDS})
                            for fp in self.fingers)
        out.size, out.shape = int(index.size), index.shape
        out.source = np.zeros(index.shape, int) if self.source is None else self.source[index]
        out._restack()
        return out

    def hessians(self) -> np.ndarray:
        """H of eq (24) or (29) at rest for each member.

        Returns
        -------
        numpy.ndarray, shape (n, n) or (B, n, n)
            The units of :func:`graspstab.core.assembly.hessian`
            (N/m, N, N m); (n, n) for one grasp, (B, n, n) for a batch.
        """
        H = hessian(self.grasp)
        return H if self.source is None else H.reshape((-1, self.n, self.n))[self.source]

    # -- coordinates ---------------------------------------------------------------------------
    def alpha(self, q) -> list:
        """alpha of eq (16) from epsilon: eq (27) when the objects roll.

        Parameters
        ----------
        q : sequence of n float or numpy.ndarray
            epsilon (or its rate): n = 5 is alpha itself; n = 4 (eq 28)
            gets alpha_5 = -alpha_4.

        Returns
        -------
        list of 5 float or numpy.ndarray
            alpha_1 .. alpha_5: m, m, rad, m, m.
        """
        q = list(q)
        return q if self.n == 5 else q + [-q[3]]

    def to_epsilon(self, g_alpha: list) -> list:
        """A gradient in alpha as one in epsilon: A g (eq 29).

        Parameters
        ----------
        g_alpha : list of 5 float or numpy.ndarray
            d/dalpha_1 .. d/dalpha_5 (N, N, N m, N, N).

        Returns
        -------
        list of n float or numpy.ndarray
            d/deps: unchanged for n = 5, the last two combined for n = 4.
        """
        return g_alpha if self.n == 5 else g_alpha[:3] + [g_alpha[3] - g_alpha[4]]

    def turns(self, alpha):
        """zeta_i = delta zeta_coi of eq (6.b), for both objects.

        Parameters
        ----------
        alpha : sequence of 5 float or numpy.ndarray
            alpha of eq (16) (or its rate).

        Returns
        -------
        tuple of 2 float or numpy.ndarray
            zeta_1, zeta_2, rad (or rad/s).
        """
        return (alpha[2] + self.kappa[0] * alpha[3], alpha[2] + self.kappa[1] * alpha[4])

    def configuration(self, q) -> Configuration:
        """alpha, the objects' turns and the rotations of eq (6) at epsilon = q.

        Parameters
        ----------
        q : sequence of n float or numpy.ndarray
            epsilon (n = 5: m, m, rad, m, m of eq 16; n = 4: eq 28); for a
            batch each entry an array whose last axis is the batch.

        Returns
        -------
        Configuration
            alpha, zeta, exp(i alpha_3) - 1, exp(i zeta_i) - 1 (and, for a
            batch, the stacked quantities of each finger's object).
        """
        alpha = self.alpha(q)
        zeta = self.turns(alpha)
        cfg = Configuration(alpha, zeta, _expm1i(alpha[2]), (_expm1i(zeta[0]), _expm1i(zeta[1])))
        return cfg if self.stack is None else cfg._replace(stacked=self._stacked(cfg))

    def _stacked(self, cfg: Configuration):
        """The object quantities each stacked finger needs: a, e3m1, zeta and ezm1 of its object, (..., B, F)."""
        sel1 = self.stack.sel1
        z0, z1 = np.asarray(cfg.zeta[0])[..., None], np.asarray(cfg.zeta[1])[..., None]
        e0, e1 = np.asarray(cfg.ezm1[0])[..., None], np.asarray(cfg.ezm1[1])[..., None]
        a = np.asarray(cfg.alpha[0] + 1j * cfg.alpha[1])[..., None]
        return a, np.asarray(cfg.e3m1)[..., None], z0 + sel1 * (z1 - z0), e0 + sel1 * (e1 - e0)

    # -- the potential, eqs (6), (11), (13), (15), (17.a), (21) -------------------------------------
    def springs(self, q, cfg: Configuration | None = None):
        """Every fingertip at configuration q: eqs (6.a), (11.a), (13), (21), (17.a).

        beta follows eq (21) at a rolling fingertip; at a sliding one it is
        the stationary point of eq (17.a), by Newton's method from the last
        beta found.

        Parameters
        ----------
        q : sequence of n float or numpy.ndarray
            epsilon (n = 5: m, m, rad, m, m of eq 16; n = 4: eq 28); for a
            batch each entry an array whose last axis is the batch.
        cfg : Configuration, optional
            :meth:`configuration` at q (computed when not given).

        Returns
        -------
        list of FingerState or FingerState
            One per finger for one grasp; for a batch one FingerState of
            arrays (..., B, F).
        """
        cfg = self.configuration(q) if cfg is None else cfg
        if self.stack is not None:
            st = self.stack
            a, e3m1, zf, ezf = cfg.stacked
            guess = self.stack_guess if np.shape(self.stack_guess) == np.shape(zf) else np.zeros(np.shape(zf))
            s = _finger_state(st.fingers, st.rolling, a, e3m1, st.fc, zf, ezf, guess)
            if st.rolling is not True:
                self.stack_guess = s.beta
            return s
        alpha, zeta, e3m1, ez, _ = cfg
        a = alpha[0] + 1j * alpha[1]
        states = []
        for k, fp in enumerate(self.fingers):
            i = fp.on
            guess = self.beta_guess[k]
            if np.shape(guess) != np.shape(zeta[i]):  # a new shape of configurations: start at rest
                guess = 0.0 if np.ndim(zeta[i]) == 0 else np.zeros(np.shape(zeta[i]))
            s = _finger_state(fp, fp.rolling, a, e3m1, self.c[i], zeta[i], ez[i], guess)
            if not fp.rolling:
                self.beta_guess[k] = s.beta
            states.append(s)
        return states

    def finger_states(self, states) -> list[FingerState]:
        """The states of :meth:`springs` as one FingerState per finger.

        Parameters
        ----------
        states : list of FingerState or FingerState
            What :meth:`springs` returns.

        Returns
        -------
        list of FingerState
            One per finger (a batch's stack split on its last axis).
        """
        if self.stack is None:
            return states
        return [FingerState(*(np.asarray(x)[..., k] for x in states)) for k in range(len(self.fingers))]

    def second_derivative_in_beta(self, states) -> list:
        """d^2 U_ij / dbeta^2 at each fingertip: > 0 is eq (17.b).

        At rest it is condition (20).

        Parameters
        ----------
        states : list of FingerState or FingerState
            What :meth:`springs` returns.

        Returns
        -------
        list of float or numpy.ndarray
            One per finger, J/rad^2.
        """
        return [_beta_curvature(fp.pf, fp.kp, fp.km, s.ew, s.beta)
                for fp, s in zip(self.fingers, self.finger_states(states), strict=True)]

    def potential_fast(self, q, states=None):
        """U(eps) - U(0), the springs' energy above the equilibrium: the integrator's fast form of U.

        The one implementation of U(epsilon), eqs (14)-(15) and (36), is
        :func:`graspstab.exact.energy.potential_energy`.  This second form exists for the
        motion: it takes the fingertip states that the integration step computes anyway for the
        forces (:meth:`springs`, Python numbers for one grasp, so no numpy call per finger), and it
        gives U relative to the equilibrium without cancellation, per finger
        f^T d + 1/2 d^T K d = 1/2 Re(conj(d) (f + w)), d = delta x_fij, w = f + K d, so that a
        nudge's energy (1e-12 J) is not lost in the rounding of U(0) (0.036 J).  tests/test_dynamics.py
        checks it against potential_energy at random states, for one grasp and for a batch.

        Parameters
        ----------
        q : sequence of n numbers or arrays
            epsilon of eq (16) (n = 5: m, m, rad, m, m) or of eq (28) (n = 4); for a batch each
            entry an array whose last axis is the batch.
        states : optional
            The fingertip states of :meth:`springs` at q (computed when not given).

        Returns
        -------
        float or numpy.ndarray, shape (...)
            U(eps) - U(0), J.
        """
        states = self.springs(q) if states is None else states
        if self.stack is not None:
            return np.sum(0.5 * (states.dxf.conjugate() * (self.stack.fingers.f + states.w)).real, -1)
        return sum(0.5 * (s.dxf.conjugate() * (fp.f + s.w)).real for fp, s in zip(self.fingers, states, strict=True))

    #: The name :meth:`potential_fast` had before it said what it is; kept for callers.
    potential = potential_fast

    def rest_potential(self):
        """U(0) = sum_ij 1/2 f_ij^T K_ij^{-1} f_ij, J: eq (15) at the equilibrium (eq 5: x_0 = K^{-1} f).

        Returns
        -------
        float or numpy.ndarray, shape (B,)
            J; tests/test_dynamics.py checks it against :func:`graspstab.exact.energy.potential_energy` at 0.
        """
        return sum(0.5 * (fp.f.real ** 2 / (fp.kp + fp.km) + fp.f.imag ** 2 / (fp.kp - fp.km))
                   for fp in self.fingers)

    def gradient_alpha(self, q, states=None, cfg: Configuration | None = None):
        """dU/dalpha and each finger's force in Sigma_c axes, R w.

        dU/dalpha = sum_ij (d delta x_fij / dalpha)^T w_ij.  A rolling
        fingertip's beta follows eq (21), so its beta derivative counts; a
        sliding one's does not, since dU_ij/dbeta = 0 there (eq 17.a: the
        envelope theorem).

        Parameters
        ----------
        q : sequence of n float or numpy.ndarray
            epsilon (n = 5: m, m, rad, m, m of eq 16; n = 4: eq 28); for a
            batch each entry an array whose last axis is the batch.
        states : list of FingerState or FingerState, optional
            :meth:`springs` at q (computed when not given).
        cfg : Configuration, optional
            :meth:`configuration` at q (computed when not given).

        Returns
        -------
        gradient : list of 5 float or numpy.ndarray
            dU/dalpha_1 .. dU/dalpha_5: N, N, N m, N, N.
        forces : list of complex or numpy.ndarray
            R w per finger, N, complex in Sigma_c (for a batch one array
            (..., B, F)).
        """
        cfg = self.configuration(q) if cfg is None else cfg
        states = self.springs(q, cfg) if states is None else states
        e3 = 1.0 + cfg.e3m1
        if self.stack is not None:
            st = self.stack
            a, e3m1, zf, ezf = cfg.stacked
            wc, g_zeta, g3 = _finger_gradient(st.fingers, states, 1.0 + e3m1, st.fc, 1.0 + ezf)
            total = np.sum(wc, -1)
            gk = st.fkappa * g_zeta
            gs1 = np.sum(gk * st.sel1, -1)
            return [total.real, total.imag, np.sum(g3, -1), np.sum(gk, -1) - gs1, gs1], wc
        ez = (1.0 + cfg.ezm1[0], 1.0 + cfg.ezm1[1])
        total, g3, gs = 0.0, 0.0, [0.0, 0.0]
        forces = []
        for fp, s in zip(self.fingers, states, strict=True):
            i = fp.on
            wc, g_zeta, g3_f = _finger_gradient(fp, s, e3, self.c[i], ez[i])
            forces.append(wc)
            total = total + wc
            g3 = g3 + g3_f
            gs[i] = gs[i] + self.kappa[i] * g_zeta
        return [total.real, total.imag, g3, gs[0], gs[1]], forces

    def gradient(self, q, states=None) -> list:
        """dU/deps at q: the exact gradient of :meth:`potential_fast`.

        Parameters
        ----------
        q : sequence of n float or numpy.ndarray
            epsilon (n = 5: m, m, rad, m, m of eq 16; n = 4: eq 28); for a
            batch each entry an array whose last axis is the batch.
        states : list of FingerState or FingerState, optional
            :meth:`springs` at q (computed when not given).

        Returns
        -------
        list of n float or numpy.ndarray
            N, N, N m, N (, N).
        """
        return self.to_epsilon(self.gradient_alpha(q, states)[0])

    def _finger_forces(self, forces):
        """The fingers' forces R w as a list per finger, and their sum on each object (with the minus sign)."""
        if self.stack is not None:
            on1 = np.sum(forces * self.stack.sel1, -1)
            return [forces[..., k] for k in range(forces.shape[-1])], (-(np.sum(forces, -1) - on1), -on1)
        push = [0.0, 0.0]
        for fp, wc in zip(self.fingers, forces, strict=True):
            push[fp.on] = push[fp.on] - wc
        return forces, tuple(push)

    # -- the kinetic energy -----------------------------------------------------------------------
    def poses(self, q):
        """The objects' centres of mass and turns at q.

        Parameters
        ----------
        q : sequence of n float or numpy.ndarray
            epsilon (n = 5: m, m, rad, m, m of eq 16; n = 4: eq 28); for a
            batch each entry an array whose last axis is the batch.

        Returns
        -------
        x : tuple of 2 complex or numpy.ndarray
            x_g1, x_g2 in Sigma_c, m (complex x + iy).
        zeta : tuple of 2 float or numpy.ndarray
            zeta_1, zeta_2, rad.
        """
        alpha = self.alpha(q)
        zeta = self.turns(alpha)
        a = alpha[0] + 1j * alpha[1]
        e3 = 1.0 + _expm1i(alpha[2])
        x = tuple(a - e3 * self.c[i] + (1.0 + _expm1i(zeta[i])) * self.d[i] for i in (0, 1))
        return x, zeta

    def jacobians(self, cfg: Configuration):
        """Per object: the Jacobians of its centre of mass and of its turn.

        Parameters
        ----------
        cfg : Configuration
            :meth:`configuration` at the configuration wanted.

        Returns
        -------
        list of 2 tuple
            Per object (J_i, z_i, Rot(alpha_3) c_coi, Rot(zeta_i) d_i):
            J_i = d x_gi / d alpha, 5 complex (m per m, m per rad);
            z_i = d zeta_i / d alpha, 5 numbers (rad per m, rad per rad);
            the two rotated vectors complex, m.
        """
        e3 = 1.0 + cfg.e3m1
        out = []
        for i in (0, 1):
            Rc = e3 * self.c[i]
            Rd = (1.0 + cfg.ezm1[i]) * self.d[i]
            iRd = 1j * Rd
            J = [1.0, 1j, iRd - 1j * Rc, self.kappa[0] * iRd if i == 0 else 0.0,
                 self.kappa[1] * iRd if i == 1 else 0.0]
            z = [0.0, 0.0, 1.0, self.kappa[0] if i == 0 else 0.0, self.kappa[1] if i == 1 else 0.0]
            out.append((J, z, Rc, Rd))
        return out

    def _mass_alpha(self, jac) -> list:
        """M in alpha (5 x 5, nested lists): sum_i m_i Re(conj(J_il) J_im) + I_i z_il z_im.

        J_i1 = 1 and J_i2 = i (alpha_1, alpha_2 translate both objects), J_i3 the turn about
        Sigma_c, J_i4 or J_i5 object i's own roll or slide (the other 0); z_i = e_3 + kappa_coi e_{4|5}.
        """
        m0, m1 = self.mass
        (J0, _, _, _), (J1, _, _, _) = jac
        k0, k1 = self.kappa
        I0, I1 = self.moment
        a, b = J0[2], J1[2]  # d x_g / d alpha_3
        c0, c1 = J0[3], J1[4]  # d x_g / d alpha_{4|5}
        total = m0 + m1
        M02 = m0 * a.real + m1 * b.real
        M12 = m0 * a.imag + m1 * b.imag
        M22 = m0 * (a.conjugate() * a).real + m1 * (b.conjugate() * b).real + I0 + I1
        M33 = m0 * (c0.conjugate() * c0).real + I0 * k0 * k0
        M44 = m1 * (c1.conjugate() * c1).real + I1 * k1 * k1
        M23 = m0 * (a.conjugate() * c0).real + I0 * k0
        M24 = m1 * (b.conjugate() * c1).real + I1 * k1
        M03, M13 = m0 * c0.real, m0 * c0.imag
        M04, M14 = m1 * c1.real, m1 * c1.imag
        return [[total, 0.0, M02, M03, M04],
                [0.0, total, M12, M13, M14],
                [M02, M12, M22, M23, M24],
                [M03, M13, M23, M33, 0.0],
                [M04, M14, M24, 0.0, M44]]

    def _to_eps_matrix(self, M: list) -> list:
        """A M A^T (eq 29) on nested lists, for the rolling objects."""
        if self.n == 5:
            return M
        rows = [M[0], M[1], M[2], [M[3][k] - M[4][k] for k in range(5)]]
        return [[r[0], r[1], r[2], r[3] - r[4]] for r in rows]

    def mass_matrix(self, q) -> np.ndarray:
        """M(eps): T = 1/2 eps_dot^T M eps_dot.

        Parameters
        ----------
        q : sequence of n float or numpy.ndarray
            epsilon (n = 5: m, m, rad, m, m of eq 16; n = 4: eq 28); for a
            batch each entry an array whose last axis is the batch.

        Returns
        -------
        numpy.ndarray, shape (..., n, n)
            kg for the lengths, kg m for length and angle, kg m^2 for
            alpha_3.
        """
        return _as_matrix(self._to_eps_matrix(self._mass_alpha(self.jacobians(self.configuration(q)))))

    def kinetic(self, q, qd):
        """The objects' kinetic energy T = 1/2 eps_dot^T M(eps) eps_dot.

        Parameters
        ----------
        q : sequence of n float or numpy.ndarray
            epsilon (n = 5: m, m, rad, m, m of eq 16; n = 4: eq 28); for a
            batch each entry an array whose last axis is the batch.
        qd : sequence of n float or numpy.ndarray
            eps_dot, the same shapes (m/s, rad/s).

        Returns
        -------
        float or numpy.ndarray, shape (...)
            T, J.
        """
        ad = self.alpha(qd)
        jac = self.jacobians(self.configuration(q))
        T = 0.0
        for i, (J, z, _, _) in enumerate(jac):
            v = sum(J[k] * ad[k] for k in range(5))
            om = sum(z[k] * ad[k] for k in range(5))
            T = T + 0.5 * (self.mass[i] * (v.conjugate() * v).real + self.moment[i] * om * om)
        return T

    def accelerations(self, q, qd, states=None):
        """eps_ddot from Lagrange's equations at (q, qd): the reference form.

        M(eps) eps_ddot = -dU/deps - sum_i m_i J_i^T (dJ_i/dt eps_dot), for
        one grasp or a batch (:meth:`accelerations_fast` is simulate's form
        of it for one grasp).

        Parameters
        ----------
        q : sequence of n float or numpy.ndarray
            epsilon (n = 5: m, m, rad, m, m of eq 16; n = 4: eq 28); for a
            batch each entry an array whose last axis is the batch.
        qd : sequence of n float or numpy.ndarray
            eps_dot, the same shapes (m/s, rad/s).
        states : list of FingerState or FingerState, optional
            :meth:`springs` at q (computed when not given).

        Returns
        -------
        qdd : numpy.ndarray, shape (..., n)
            eps_ddot, m/s^2 and rad/s^2.
        solved : tuple
            What :meth:`forces` needs: the Jacobians, the velocity terms
            (dJ_i/dt) alpha_dot, the fingertip states, the fingers' forces
            and the configuration.
        """
        cfg = self.configuration(q)
        states = self.springs(q, cfg) if states is None else states
        grad, forces = self.gradient_alpha(q, states, cfg)
        jac = self.jacobians(cfg)
        ad = self.alpha(qd)
        zeta_d = self.turns(ad)
        inertial = [0.0] * 5
        convs = []
        for i, (J, _, Rc, Rd) in enumerate(jac):
            conv = Rc * (ad[2] * ad[2]) - Rd * (zeta_d[i] * zeta_d[i])  # (dJ_i/dt) alpha_dot
            convs.append(conv)
            mc = self.mass[i] * conv
            for k in range(2, 5):
                inertial[k] = inertial[k] + (J[k].conjugate() * mc).real
            inertial[0] = inertial[0] + mc.real
            inertial[1] = inertial[1] + mc.imag
        rhs = self.to_epsilon([-(g + c) for g, c in zip(grad, inertial, strict=True)])
        qdd = _as_vector(_solve_mass(self._to_eps_matrix(self._mass_alpha(jac)), rhs))
        return qdd, (jac, convs, states, forces, cfg)

    # -- the integrator's fast form of accelerations, for one grasp ------------------------------
    def _fast_constants(self):
        """What :meth:`accelerations_fast` reads, as real numbers, once per System.

        The fingers in runs of the same object, in their order (the sums keep it), each
        finger's numbers in one tuple; complex constants as their real and imaginary parts.
        """
        runs = []
        for k, fp in enumerate(self.fingers):
            numbers = (k, bool(fp.rolling), fp.r.real, fp.r.imag, fp.p.real, fp.p.imag, fp.f.real, fp.f.imag,
                       fp.kp, fp.km, fp.pf, fp.rho, fp.rp)
            if runs and runs[-1][0] == fp.on:
                runs[-1][1].append(numbers)
            else:
                runs.append((fp.on, [numbers]))
        (c0, c1), (d0, d1), (k0, k1), (I0, I1) = self.c, self.d, self.kappa, self.moment
        self._fast = (tuple((i, tuple(group)) for i, group in runs), c0.real, c0.imag, c1.real, c1.imag,
                      d0.real, d0.imag, d1.real, d1.imag, k0, k1, *self.mass, I0, I1,
                      I0 * k0 * k0, I1 * k1 * k1, I0 * k0, I1 * k1, self.mass[0] + self.mass[1])

    def accelerations_fast(self, state) -> list:
        """eps_ddot at one state of one grasp: simulate's fast form of accelerations.

        The one implementation of the equations of motion is
        :meth:`accelerations` (with :meth:`springs`, :meth:`gradient_alpha`,
        :meth:`jacobians`, ``_mass_alpha`` and :func:`solve_mass`), written
        once for one grasp and for a batch.  This second form exists for
        :func:`graspstab.dynamics.motion.simulate`, which evaluates it some 7000
        times per simulated second: the same equations, term by term in
        the same order, on Python floats in one function (each complex
        product written out as the real products and sums Python's
        complex arithmetic does, so the result is the same to the last
        bit, up to the sign of a zero; each finger's constants read once
        per System, complex ones as their two parts; the mass
        matrix's two translations eliminated and the rest, 3 x 3 or 2 x 2,
        solved by L D L^T written out).  A sliding fingertip's beta is
        eq (17.a) solved by ``_sliding_beta_fast``'s Newton steps, written
        out the same way, started from the last one (as :meth:`springs`
        does).  The state and the betas found are kept in
        ``last_solved``, so that :meth:`solved_at` gives what
        :meth:`forces` needs at the same state without solving again.
        tests/test_dynamics.py checks it against :meth:`accelerations` on
        the paper's six cases and on random grasps, rolling and sliding,
        at nonzero velocities.

        Parameters
        ----------
        state : list of 2 n float
            epsilon (n = 5: m, m, rad, m, m of eq 16; n = 4: eq 28), then
            eps_dot (m/s, rad/s).

        Returns
        -------
        list of n float
            eps_ddot, m/s^2 and rad/s^2.
        """
        return self._evaluate(state, None)

    def _evaluate(self, state, betas):
        """accelerations_fast at ``state``; with ``betas`` also its by-products.

        ``betas`` None: each sliding fingertip's beta by Newton's method from
        ``beta_guess`` (updated), the state and the betas kept in
        ``last_solved``, and eps_ddot returned.  ``betas`` a list (what
        ``last_solved`` keeps at this state): those betas, no Newton, and
        (eps_ddot, by-products) returned as :meth:`solved_at` describes.
        Complex numbers z are carried as (z_r, z_i): x + iy times u + iv is
        (x u - y v, x v + y u) and a float t times z is (t z_r, t z_i), the
        numbers Python's complex arithmetic computes (its t z_r - 0 z_i is
        t z_r but for the sign of a zero); tests/test_dynamics.py compares
        the results with :meth:`accelerations`'s.
        """
        fast = self._fast
        if fast is None:
            raise UsageError("state", "accelerations_fast is for one grasp; a batch takes accelerations")
        runs, c0r, c0i, c1r, c1i, d0r, d0i, d1r, d1i, k0, k1, m0, m1, I0, I1, I0kk, I1kk, I0k, I1k, mt = fast
        n = self.n
        if n == 5:
            a1, a2, a3, a4, a5, v1, v2, v3, v4, v5 = state
        else:
            a1, a2, a3, a4, v1, v2, v3, v4 = state
            a5, v5 = -a4, -v4
        sin, cos, tol = math.sin, math.cos, BETA_TOL
        # eq (6.b): the turns, and the rotations as exp(i theta) - 1 = (x, y), exp(i theta) = (1 + x, y)
        z0 = a3 + k0 * a4
        z1 = a3 + k1 * a5
        h = sin(0.5 * a3)
        e3x, e3y = -2.0 * h * h, sin(a3)
        h = sin(0.5 * z0)
        f0x, f0y = -2.0 * h * h, sin(z0)
        h = sin(0.5 * z1)
        f1x, f1y = -2.0 * h * h, sin(z1)
        e3r, e0r, e1r = 1.0 + e3x, 1.0 + f0x, 1.0 + f1x
        Rc0r, Rc0i = e3r * c0r - e3y * c0i, e3r * c0i + e3y * c0r  # Rot(alpha_3) c_co1
        Rc1r, Rc1i = e3r * c1r - e3y * c1i, e3r * c1i + e3y * c1r
        # the fingertips: eqs (6.a), (11.a), (13), beta of (21) or (17.a), and dU/dalpha
        keep = betas is not None
        guesses = self.beta_guess
        total_r, total_i, g3 = 0.0, 0.0, 0.0
        gs = [0.0, 0.0]
        states, forces = [], []
        for i, group in runs:
            if i == 0:  # a - (Rot(alpha_3) - I) c_coi, Rot(zeta_i) - I, Rot(zeta_i), zeta_i, kappa_coi
                atr, ati = a1 - (e3x * c0r - e3y * c0i), a2 - (e3x * c0i + e3y * c0r)
                emx, emy, er, zi, ki, Rcr, Rci = f0x, f0y, e0r, z0, k0, Rc0r, Rc0i
            else:
                atr, ati = a1 - (e3x * c1r - e3y * c1i), a2 - (e3x * c1i + e3y * c1r)
                emx, emy, er, zi, ki, Rcr, Rci = f1x, f1y, e1r, z1, k1, Rc1r, Rc1i
            g = gs[i]
            for k, rolling, rr, ri, pr, pi, fr, fi, kp, km, pf, rho, rp in group:
                mr = atr + (emx * pr - emy * pi)  # moved: (6.a) and (11.a)
                mi = ati + (emx * pi + emy * pr)
                dr = rr * mr + ri * mi  # dxc = R^T moved (11.a)
                di = rr * mi - ri * mr
                br = fr + kp * dr + km * dr  # base = K (x0 + dxc), K v = kp v + km conj(v)
                bi = fi + kp * di - km * di
                if rolling:
                    beta = rho * zi  # (21)
                elif keep:
                    beta = betas[k]
                else:  # (17.a): Newton on dU/dbeta = pf Im(ew), as _sliding_beta_fast
                    beta = guesses[k]
                    if type(beta) is not float:
                        beta = 0.0
                    for _ in range(BETA_ITERATIONS):
                        h = 0.5 * beta
                        sh = sin(h)
                        ch = cos(h)
                        sb = 2.0 * sh * ch
                        x = -2.0 * sh * sh
                        ux, uy = pf * x, pf * sb
                        wr = br + kp * ux + km * ux
                        wi = bi + kp * uy - km * uy
                        cb = 1.0 + x
                        step = (cb * wi - sb * wr) / (pf * (kp - km * (1.0 - 2.0 * sb * sb)) - (cb * wr + sb * wi))
                        beta = beta - step
                        if -tol <= step <= tol:
                            break
                    guesses[k] = beta
                h = sin(0.5 * beta)
                bx, by = -2.0 * h * h, sin(beta)  # exp(i beta) - 1
                ux, uy = pf * bx, pf * by
                wr = br + kp * ux + km * ux  # w = base + K pf (exp(i beta) - 1)
                wi = bi + kp * uy - km * uy
                wcr, wci = rr * wr - ri * wi, rr * wi + ri * wr  # R w: the spring's force in Sigma_c axes
                g_zeta = (er * pr - emy * pi) * wci - (er * pi + emy * pr) * wcr  # Im(conj(Rot(zeta_i) p) R w)
                if rolling:  # + (dU/dbeta)(dbeta/dzeta), eq (21): dU/dbeta = pf Im(ew), ew = exp(-i beta) w
                    g_zeta = g_zeta + rp * ((1.0 + bx) * wi - by * wr)  # (rp = 0 at a sliding fingertip)
                total_r, total_i = total_r + wcr, total_i + wci
                g3 = g3 + (g_zeta - (Rcr * wci - Rci * wcr))
                g = g + ki * g_zeta
                if keep:
                    cb = 1.0 + bx
                    states.append(FingerState(beta, complex(bx, by), complex(mr, mi), complex(dr + ux, di + uy),
                                              complex(wr, wi), complex(cb * wr + by * wi, cb * wi - by * wr)))
                    forces.append(complex(wcr, wci))
            gs[i] = g
        gs0, gs1 = gs
        # the objects' Jacobians (eq 6) and the velocity terms (dJ_i/dt) alpha_dot
        Rd0r, Rd0i = e0r * d0r - f0y * d0i, e0r * d0i + f0y * d0r  # Rot(zeta_1) d_1
        Rd1r, Rd1i = e1r * d1r - f1y * d1i, e1r * d1i + f1y * d1r
        J02r, J02i = Rc0i - Rd0i, Rd0r - Rc0r  # i Rd - i Rc
        J12r, J12i = Rc1i - Rd1i, Rd1r - Rc1r
        J03r, J03i = -(k0 * Rd0i), k0 * Rd0r  # kappa i Rd
        J14r, J14i = -(k1 * Rd1i), k1 * Rd1r
        zd0, zd1 = v3 + k0 * v4, v3 + k1 * v5
        vv = v3 * v3
        zz0, zz1 = zd0 * zd0, zd1 * zd1
        cv0r, cv0i = Rc0r * vv - Rd0r * zz0, Rc0i * vv - Rd0i * zz0
        cv1r, cv1i = Rc1r * vv - Rd1r * zz1, Rc1i * vv - Rd1i * zz1
        mc0r, mc0i, mc1r, mc1i = m0 * cv0r, m0 * cv0i, m1 * cv1r, m1 * cv1i
        r1 = -(total_r + (mc0r + mc1r))
        r2 = -(total_i + (mc0i + mc1i))
        r3 = -(g3 + ((J02r * mc0r + J02i * mc0i) + (J12r * mc1r + J12i * mc1i)))
        r4 = -(gs0 + (J03r * mc0r + J03i * mc0i))
        r5 = -(gs1 + (J14r * mc1r + J14i * mc1i))
        # M in alpha (_mass_alpha): Re(conj(J_l) J_m) = J_lr J_mr + J_li J_mi
        M02 = m0 * J02r + m1 * J12r
        M12 = m0 * J02i + m1 * J12i
        M22 = m0 * (J02r * J02r + J02i * J02i) + m1 * (J12r * J12r + J12i * J12i) + I0 + I1
        M33 = m0 * (J03r * J03r + J03i * J03i) + I0kk
        M44 = m1 * (J14r * J14r + J14i * J14i) + I1kk
        M23 = m0 * (J02r * J03r + J02i * J03i) + I0k
        M24 = m1 * (J12r * J14r + J12i * J14i) + I1k
        M03, M13 = m0 * J03r, m0 * J03i
        M04, M14 = m1 * J14r, m1 * J14i
        # solve_mass: the translations eliminated (M_11 = M_22 = mt, M_12 = 0), then L D L^T
        if n == 5:
            S22 = M22 - (M02 * M02 + M12 * M12) / mt
            S32 = M23 - (M03 * M02 + M13 * M12) / mt
            S42 = M24 - (M04 * M02 + M14 * M12) / mt
            S33 = M33 - (M03 * M03 + M13 * M13) / mt
            S43 = 0.0 - (M04 * M03 + M14 * M13) / mt
            S44 = M44 - (M04 * M04 + M14 * M14) / mt
            b2 = r3 - (M02 * r1 + M12 * r2) / mt
            b3 = r4 - (M03 * r1 + M13 * r2) / mt
            b4 = r5 - (M04 * r1 + M14 * r2) / mt
            D0 = S22
            L10 = S32 / D0
            L20 = S42 / D0
            D1 = S33 - L10 * L10 * D0
            L21 = (S43 - L20 * L10 * D0) / D1
            D2 = S44 - (L20 * L20 * D0 + L21 * L21 * D1)
            w1 = b3 - L10 * b2
            w2 = b4 - (L20 * b2 + L21 * w1)
            y2 = w2 / D2
            y1 = w1 / D1 - L21 * y2
            y0 = b2 / D0 - (L10 * y1 + L20 * y2)
            x0 = (r1 - (M02 * y0 + M03 * y1 + M04 * y2)) / mt
            x1 = (r2 - (M12 * y0 + M13 * y1 + M14 * y2)) / mt
            qdd = [x0, x1, y0, y1, y2]
        else:  # the rolling objects: A M A^T and A (rhs) of eq (29), alpha_5 = -alpha_4
            N03, N13, N23, N33 = M03 - M04, M13 - M14, M23 - M24, M33 + M44
            r4 = r4 - r5
            S22 = M22 - (M02 * M02 + M12 * M12) / mt
            S32 = N23 - (N03 * M02 + N13 * M12) / mt
            S33 = N33 - (N03 * N03 + N13 * N13) / mt
            b2 = r3 - (M02 * r1 + M12 * r2) / mt
            b3 = r4 - (N03 * r1 + N13 * r2) / mt
            D0 = S22
            L10 = S32 / D0
            D1 = S33 - L10 * L10 * D0
            w1 = b3 - L10 * b2
            y1 = w1 / D1
            y0 = b2 / D0 - L10 * y1
            x0 = (r1 - (M02 * y0 + N03 * y1)) / mt
            x1 = (r2 - (M12 * y0 + N13 * y1)) / mt
            qdd = [x0, x1, y0, y1]
        if not keep:
            self.last_solved = (state, guesses[:])
            return qdd
        Rc0, Rc1, Rd0, Rd1 = complex(Rc0r, Rc0i), complex(Rc1r, Rc1i), complex(Rd0r, Rd0i), complex(Rd1r, Rd1i)
        return qdd, ([a1, a2, a3, a4, a5], (z0, z1), complex(e3x, e3y), (complex(f0x, f0y), complex(f1x, f1y)),
                     states, forces, (complex(J02r, J02i), complex(J03r, J03i), Rc0, Rd0),
                     (complex(J12r, J12i), complex(J14r, J14i), Rc1, Rd1),
                     (complex(cv0r, cv0i), complex(cv1r, cv1i)))

    def solved_at(self, state):
        """What :meth:`forces` needs at ``state``, from the fast form.

        When the last :meth:`accelerations_fast` was at this very state (as
        the integrator's event is, right after the step's last right-hand
        side), its sliding betas are reused (no Newton steps); else it is
        evaluated first.  The by-products are then the fast form's own
        numbers at those betas.

        Parameters
        ----------
        state : list of 2 n float
            epsilon then eps_dot, as for :meth:`accelerations_fast`.

        Returns
        -------
        tuple
            (eps_ddot as a list of n float, then the Jacobians, the
            velocity terms, the fingertip states, the fingers' forces and
            the configuration), as :meth:`accelerations` returns them.
        """
        last = self.last_solved
        if last is None or last[0] != state:
            self.accelerations_fast(state)
            last = self.last_solved
        qdd, (alpha, zeta, e3m1, ezm1, states, forces, (J02, J03, Rc0, Rd0), (J12, J14, Rc1, Rd1), convs) = \
            self._evaluate(state, last[1])
        k0, k1 = self.kappa
        jac = [([1.0, 1j, J02, J03, 0.0], [0.0, 0.0, 1.0, k0, 0.0], Rc0, Rd0),
               ([1.0, 1j, J12, 0.0, J14], [0.0, 0.0, 1.0, 0.0, k1], Rc1, Rd1)]
        cfg = Configuration(alpha, zeta, e3m1, ezm1)  # alpha: all 5 (eq 27 when they roll)
        return qdd, (jac, list(convs), states, forces, cfg)

    # -- the contact forces ----------------------------------------------------------------------
    def forces(self, q, qd, solved=None) -> dict:
        """The contact forces the motion needs at (q, qd), N.

        ``finger_normal`` (list per finger): each fingertip's pressing force
        along its current normal Rot(beta) u_1 (must stay > 0);
        ``finger_tangential``: along Rot(beta) u_2 (0 at a sliding
        fingertip, eq 17.a); ``object_normal``: the compression between the
        objects along Rot(alpha_3) u_1 (must stay > 0);
        ``object_tangential``: the friction force there (0 when they slide);
        ``on_object``: the force of the other object on each object
        (complex, Sigma_c).  The fingertips are massless, so each passes its
        spring's force on to its object; object i's Newton equation
        m_i x_gi'' = (its fingers' forces) + (the other object's) gives the
        force between the objects, from either object (a test checks
        Newton's third law).

        Parameters
        ----------
        q : sequence of n float or numpy.ndarray
            epsilon (n = 5: m, m, rad, m, m of eq 16; n = 4: eq 28); for a
            batch each entry an array whose last axis is the batch.
        qd : sequence of n float or numpy.ndarray
            eps_dot, the same shapes (m/s, rad/s).
        solved : tuple, optional
            (qdd, by-products) at (q, qd), as :meth:`accelerations` or
            :meth:`solved_at` return them (computed when not given).

        Returns
        -------
        dict
            ``finger_normal``, ``finger_tangential`` (lists per finger, N),
            ``object_normal``, ``object_tangential`` (N), ``on_object`` and
            ``by_fingers`` (per object, complex, N), ``acc`` (x_gi'', complex,
            m/s^2), ``qdd`` (eps_ddot) and ``states`` (the fingertips).
        """
        qdd, (jac, convs, states, wc, cfg) = self.accelerations(q, qd) if solved is None else solved
        add = self.alpha(qdd if isinstance(qdd, list) else [qdd[..., k] for k in range(self.n)])
        _, push = self._finger_forces(wc)  # the fingers' force on each object
        on_object, acc = [], []
        for i, (J, _, _, _) in enumerate(jac):
            a_i = J[0] * add[0] + J[1] * add[1] + J[2] * add[2] + J[3] * add[3] + J[4] * add[4] + convs[i]  # x_gi''
            acc.append(a_i)
            on_object.append(self.mass[i] * a_i - push[i])
        normal = 1.0 + cfg.e3m1  # Rot(alpha_3) u_1: from object 1 to object 2
        f21 = on_object[0] * normal.conjugate()  # in the current contact frame
        split = self.finger_states(states)
        return {"finger_normal": [s.ew.real for s in split], "finger_tangential": [s.ew.imag for s in split],
                "object_normal": -f21.real, "object_tangential": f21.imag, "on_object": on_object,
                "by_fingers": push, "acc": acc, "qdd": qdd, "states": states}

    def contact_points(self, q, states=None):
        """Each fingertip's contact point and the object's outward normal there.

        The contact is on the object's circle at finger j, in the direction
        beta from its initial normal: (Sigma_cij after the motion) +
        kappa_cij^{-1} R Rot(beta) u_1 (eqs 2, 13).

        Parameters
        ----------
        q : sequence of n float or numpy.ndarray
            epsilon (n = 5: m, m, rad, m, m of eq 16; n = 4: eq 28); for a
            batch each entry an array whose last axis is the batch.
        states : list of FingerState or FingerState, optional
            :meth:`springs` at q (computed when not given).

        Returns
        -------
        points : list of complex or numpy.ndarray
            Per finger, in Sigma_c, m (complex x + iy).
        normals : list of complex or numpy.ndarray
            Per finger, unit, complex.
        """
        states = self.finger_states(self.springs(q) if states is None else states)
        points, normals = [], []
        for fp, s in zip(self.fingers, states, strict=True):
            centre = -self.c[fp.on] + fp.p + s.moved
            n = fp.r * (1.0 + s.ebm1)
            points.append(centre + fp.rc * n)
            normals.append(n)
        return points, normals


def solve_mass(M: list, b: list) -> list:
    """x with M x = b for a mass matrix M.

    In both parameterisations M_11 = M_22 = m_1 + m_2 and M_12 = 0
    (alpha_1, alpha_2 translate both objects alike), so the two
    translations are eliminated first (a Schur complement); the rest,
    symmetric positive definite, is solved by L D L^T elimination.

    Parameters
    ----------
    M : list of n lists of n float or numpy.ndarray
        The mass matrix (:meth:`System.mass_matrix`'s entries), kg,
        kg m, kg m^2.
    b : list of n float or numpy.ndarray
        The generalized forces, N and N m.

    Returns
    -------
    list of n float or numpy.ndarray
        x, m/s^2 and rad/s^2.
    """
    n = len(b)
    mt = M[0][0]
    # the remaining coordinates 2 .. n-1: S y = c
    S = [[M[i][j] - (M[i][0] * M[0][j] + M[i][1] * M[1][j]) / mt for j in range(2, n)] for i in range(2, n)]
    c = [b[i] - (M[i][0] * b[0] + M[i][1] * b[1]) / mt for i in range(2, n)]
    m = n - 2
    L = [[0.0] * m for _ in range(m)]
    D = [0.0] * m
    for j in range(m):
        D[j] = S[j][j] - sum(L[j][k] * L[j][k] * D[k] for k in range(j))
        for i in range(j + 1, m):
            L[i][j] = (S[i][j] - sum(L[i][k] * L[j][k] * D[k] for k in range(j))) / D[j]
    z = []
    for i in range(m):
        z.append(c[i] - sum(L[i][k] * z[k] for k in range(i)))
    y = [0.0] * m
    for i in reversed(range(m)):
        y[i] = z[i] / D[i] - sum(L[k][i] * y[k] for k in range(i + 1, m))
    x0 = (b[0] - sum(M[0][j + 2] * y[j] for j in range(m))) / mt
    x1 = (b[1] - sum(M[1][j + 2] * y[j] for j in range(m))) / mt
    return [x0, x1] + y


_solve_mass = solve_mass  # as defined: the right-hand sides call it without check_module's argument checks


def _as_matrix(M: list) -> np.ndarray:
    """Nested lists of numbers or arrays as an array (..., n, n)."""
    if all(_is_scalar(x) for row in M for x in row):
        return np.array(M, float)
    shape = np.broadcast_shapes(*(np.shape(x) for row in M for x in row))
    out = np.empty(shape + (len(M), len(M[0])))
    for i, row in enumerate(M):
        for k, x in enumerate(row):
            out[..., i, k] = x
    return out


def _as_vector(v: list) -> np.ndarray:
    if all(_is_scalar(x) for x in v):
        return np.array(v, float)
    shape = np.broadcast_shapes(*(np.shape(x) for x in v))
    out = np.empty(shape + (len(v),))
    for k, x in enumerate(v):
        out[..., k] = x
    return out


from ..core.args import check_module  # noqa: E402 - after the definitions it wraps

check_module(globals())
