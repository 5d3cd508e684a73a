"""The engine the verdict runs: H^os (eq 24) or H^or (eq 29) and G (eq 37) of a batch of grasps, in one pass.

:func:`hessian`, :func:`gradient` and every verdict of :mod:`graspstab.core.stability`
(``is_stable``, ``analyze``, ``eigenvalues``) come from :func:`assemble`, here.
:mod:`graspstab.core.hessians` states the same equations in the paper's form
(``E_co``, ``W_fs``, ``K_fs``, ``H_fs``, ...), one finger at a time; the tests
hold the two to each other (tests/test_assembly.py) and both to the brute force
(tests/test_closed_forms.py, tests/test_mutation.py).  A formula corrected there
changes the book's tables of the paper's form; a formula corrected here changes
the verdict.  The symbols (E_coi, W^*_ij, K^*_ij, s_aij, s_bij, ...) are
those of the notation page, :doc:`/book/notation`.

**From eq (24) to the code.**  Eqs (18) and (22) share one shape.  With
e_3 = [0, 0, 1]^T and v_a = E_coi e_3,

    H^*_ij = E_coi M_ij E_coi^T + s_bij v_b v_b^T,
    M_ij = W^*_ij K^*_ij (W^*_ij)^T + s^*_aij e_3 e_3^T          (3 x 3, in Sigma_coi)

(* is "fs" for a sliding fingertip, eq 19, or "fr" for a rolling one, eq 23).
E_coi belongs to the object, not to the finger, so eq (24) is

    H^os = sum_i E_coi (sum_j M_ij) E_coi^T + (sum_ij s_bij) v_b v_b^T,

and eq (29), H^or = A H^os A^T, is the same with A E_coi in place of E_coi and A v_b in
place of v_b.  (Eq (18) is printed as E W K (W E)^T, a product that does not conform; it is
read as E W K (E W)^T, see :mod:`graspstab.core.hessians`.)
The code follows that sum:

1. ``_object_sums`` walks object i's fingers and adds up the entries of
   ``sum_j M_ij`` (:class:`FingerTerms`: ``M_xx``, ``M_xy``, ``M_yy``, ``M_xz``,
   ``M_yz``; ``M_zz`` finger by finger, :class:`MomentTerms`), of ``sum_j W_ij f_ij``
   (``Wf_x``, ``Wf_y``, ``Wf_z``, the gradient of eq 37) and of the finger
   forces ``f_x_co`` that make up ``s_bij = (gamma_i / kappa_coi) f_x_co`` (the
   factor is applied once per object);
2. ``_add_object`` multiplies by E_coi of eq (19) on both sides (``E M E^T``,
   written out for the rows of E_coi) and adds object i's share of
   ``s_b v_b v_b^T``;
3. ``_combine`` does so for both objects and returns the :class:`Assembly`.

**The contact-point form.**  The paper puts every frame at a centre of
curvature, so it divides by the curvatures: a flat object face or a flat
fingertip is out of its reach, and a nearly flat one loses digits when large
terms (the distance to a far centre) cancel.  The engine therefore uses the
same M_ij rearranged around the finger's contact point (derived and checked
with sympy in :mod:`graspstab.verification.contact_form`): with ``c`` the
contact point, ``n`` and ``t`` its normal and tangent, all in Sigma_coi,
``w_x = [n; c x n]``, ``w_t = [t; c x t]``, ``lambda = kappa_f / (kappa_c + kappa_f)``
and ``D = k_y - kappa~ f_x`` (condition 20),

* rolling (eqs 22-23):  ``M^fr = k_x w_x w_x^T + k_y w_t w_t^T + (f_x / (kappa_c + kappa_f) - c.f) e_3 e_3^T``;
* sliding (eqs 18-19):  ``M^fs = k_x w_x w_x^T + K w_t w_t^T + (lambda f_x k_y / D) (w_t e_3^T + e_3 w_t^T)
  + (f_x (k_y / (kappa_c + kappa_f) - lambda f_x) / D - c.f) e_3 e_3^T``, with the scalar
  ``K = -kappa~ f_x k_y / D``, the second entry of K^fs_ij of eq (19) (not the spring's
  stiffness K_ij);

and the gradient of eq (37), ``G = sum_ij E_coi W^*_ij f_ij``, is ``E_coi (f_x w_x + f_y w_t)``
(``f_y = 0`` for a sliding finger).  The two forms agree to rounding wherever
both are accurate (tests/test_assembly.py, tests/test_flat_contacts.py).

**Speed.**  The small matrices are held with their rows and columns *first*
and the batch last, so that every operation runs over contiguous arrays, and
a large batch is assembled in chunks (:data:`CHUNK`) that fit in the
processor's cache.  The sums over the fingers are kept in plain variables,
one per entry, so that a single grasp runs the same code on Python floats
(its 0-d arrays are read as floats; an operation on a 0-d array costs some
twenty times one on a float), with the same IEEE results: ``_div`` keeps
numpy's inf and NaN where a float division by zero would raise, and
``_maximum`` numpy's NaN and ties (tests/test_one_grasp.py holds one grasp
to a batch of copies of it, bit for bit).  The verdict of one grasp reads
these floats as lists (``_assemble_one``: no arrays but one ``np.hypot``
per object) and decides
with the compiled kernel's own scalar steps, run as plain Python
(``_verdict5`` and ``_verdict4`` of ``graspstab.core.kernel``, in
``graspstab.core.stability._verdict_one``); :func:`graspstab.core.stability.decide`
of one H takes its steps on nested lists.
"""

from __future__ import annotations

import contextlib
from typing import NamedTuple

import numpy as np

from .frames import GAMMA
from .model import Grasp, restrict_array

# restrict_array without the argument checks of its public wrapper (graspstab.core.args.checked): the chunks
# of assembled() call it for every finger sum, where the checks would cost more than the slicing
_restrict = getattr(restrict_array, "__wrapped__", restrict_array)


def _unchecked(f):
    """A public function of the package without its argument checks (graspstab.core.args.checked), for the
    calls made inside the verdict's path (their arguments are the package's own; for one grasp the checks
    would cost more than the arithmetic)."""
    return getattr(f, "__wrapped__", f)

#: Grasps assembled at a time (a part of a batch that stays in the processor's cache).
CHUNK = 8192


# -- small matrices with the batch last ("component first") ----------------------------
def _leading(m: np.ndarray) -> np.ndarray:
    """(r, c, *batch) -> (*batch, r, c)."""
    return np.moveaxis(m, (0, 1), (-2, -1))


def _filled(H: dict, n: int, shape: tuple, symmetric: bool = True) -> np.ndarray:
    """The (n, n, *shape) array of a lower triangle {(row, col): array}, the upper one copied when symmetric."""
    out = np.zeros((n, n) + shape)
    for (r, col), value in H.items():
        out[r, col] = value
        if symmetric and r != col:
            out[col, r] = value
    return out


def _scalar(x):
    """x, but a 0-d array as a Python float (the numbers of a single grasp).

    An operation on a 0-d array costs some twenty times one on a float, and the
    IEEE arithmetic is the same; the divisions go through :func:`_div`, which
    keeps numpy's inf and NaN where a float division would raise.
    """
    return x.item() if x.ndim == 0 else x


def _parts(a: np.ndarray) -> tuple:
    """The two components of a vector field (..., 2), as floats for one vector (see :func:`_scalar`)."""
    if a.ndim == 1:
        x, y = a.tolist()
        return x, y
    return a[..., 0], a[..., 1]


def _maximum(a, b):
    """np.maximum(a, b), without a ufunc call for floats (a NaN operand is the result, a tie gives b, as in numpy)."""
    if isinstance(a, float) and isinstance(b, float):
        return a if a > b or a != a else b
    return np.maximum(a, b)


def _any(x) -> bool:
    """np.any(x), without its cost for a float (NaN counts as nonzero, as in numpy)."""
    return bool(x) if isinstance(x, float) else bool(np.any(x))


def _div(a, b):
    """a / b, with numpy's result (inf or NaN, without a warning, as every caller asks) where b is a float 0."""
    try:
        return a / b
    except ZeroDivisionError:
        with np.errstate(divide="ignore", invalid="ignore"):
            return float(np.divide(a, b))


def _affine(c0, cu, cv, u, v, skip_v: bool):
    """c0 + u cu + v cv (the v term left out when v is 0 throughout)."""
    return c0 + u * cu if skip_v else c0 + u * cu + v * cv


# -- the named terms of sum_j M_ij ---------------------------------------------------------------
class Affine(NamedTuple):
    """A number linear in the arms: ``at_contact + o_x d_ox + o_y d_oy``.

    ``o`` is the origin of Sigma_coi (the centre of curvature of object i at the
    objects' contact, eq 7) seen from the objects' contact point: ``o = -n_co /
    kappa_coi``.  A finger's arm about o is its arm about the contact point minus o,
    so every entry of M_ij that is linear in the arm is affine in o, with
    coefficients of the finger alone; they are summed over the fingers first.
    """

    at_contact: np.ndarray  # the value with the arms measured from the objects' contact point (o = 0)
    d_ox: np.ndarray  # its derivative in o_x
    d_oy: np.ndarray  # its derivative in o_y

    def at(self, u, v, skip_v: bool):
        """The value at o = (u, v).

        Parameters
        ----------
        u, v : float or numpy.ndarray
            o_x and o_y, m (broadcast with the fields).
        skip_v : bool
            Leave out the ``o_y d_oy`` term (when v is 0 throughout).

        Returns
        -------
        numpy.ndarray
            ``at_contact + u d_ox + v d_oy``, in the term's own unit.
        """
        return _affine(self.at_contact, self.d_ox, self.d_oy, u, v, skip_v)


class FingerTerms(NamedTuple):
    """The entries of M_ij, W_ij f_ij and s_bij that add up over an object's fingers (eq 24).

    ``M_ij = W^*_ij K^*_ij (W^*_ij)^T + s^*_aij e_3 e_3^T`` (eqs 18-19 and 22-23 with
    E_coi factored out), in Sigma_coi and the contact-point form (module
    docstring); rows and columns x, y (the translation of Sigma_coi) and z (its
    turn).  ``M_zz``, quadratic in the arms, is summed finger by finger
    (:class:`MomentTerms`).  Each field is of its finger's batch shape; summed
    over the fingers (field by field, in ``_object_sums``).
    """

    M_xx: np.ndarray  # [M_ij]_xx = k_x n_x^2 + K n_y^2, N/m (eqs 19, 23: W K W^T)
    M_xy: np.ndarray  # [M_ij]_xy = (k_x - K) n_x n_y, N/m
    M_yy: np.ndarray  # [M_ij]_yy = k_x n_y^2 + K n_x^2, N/m
    M_xz: Affine  # [M_ij]_xz = k_x n_x (c x n) - K n_y (c . n) - lambda f_x k_y / D n_y, N
    M_yz: Affine  # [M_ij]_yz = k_x n_y (c x n) + K n_x (c . n) + lambda f_x k_y / D n_x, N
    Wf_x: np.ndarray  # [W^*_ij f_ij]_x, N: eq (37), W^fr f = f_x w_x + f_y w_t, W^fs f = f_x w_x
    Wf_y: np.ndarray  # [W^*_ij f_ij]_y, N
    Wf_z: Affine  # [W^*_ij f_ij]_z, the moment of f_ij, N m
    f_x_co: np.ndarray  # [coi f_ij]_x, N: s_bij = (coi c_coi) . (coi f_ij) = (gamma_i / kappa_coi) f_x_co (eq 19)


class MomentTerms(NamedTuple):
    """One finger's [M_ij]_zz = cross (k_x cross + f_y) + dot (K dot + l_t) + e3 (N m), in the arms.

    ``cross = c x n`` and ``dot = c . n`` are the arms of w_x and w_t (affine in o,
    :class:`Affine`); the three terms are k_x w_x w_x^T, K w_t w_t^T with the
    cross term ``2 lambda f_x k_y / D`` of a sliding finger and the moment of f_ij,
    and the rest of the e_3 e_3^T term (eqs 19, 23 in the contact-point form).
    """

    cross: Affine  # c x n, m
    dot: Affine  # c . n, m
    k_x: np.ndarray  # k_xij, N/m
    f_y: np.ndarray  # f_yij, N (the c x f part of -c.f)
    K: np.ndarray  # k_yij (rolling) or the K^fs_y of eq (19) (sliding), N/m
    l_t: np.ndarray  # 2 lambda f_x k_y / D - f_x (sliding) or -f_x (rolling), N
    e3: np.ndarray  # f_x / (kappa_c + kappa_f) (rolling, eq 23's s^fr_a) or its eq-(19) counterpart, N m


class BoundTerms(NamedTuple):
    """The same entries with abs() everywhere (the Gram form abs(k) abs(w) abs(w)^T), for H_bound."""

    M_xx: np.ndarray
    M_yy: np.ndarray
    M_yz: Affine  # a bound on abs([M]_yz), affine in abs(o)
    M_zz: tuple  # (at o = 0, d abs(o_x), d abs(o_y), d o_x^2, d abs(o_x o_y), d o_y^2): quadratic in abs(o)
    f_x_co: np.ndarray


def _like(template: tuple, values: list) -> tuple:
    """A tuple of template's kind (a NamedTuple or a plain tuple) holding values."""
    return type(template)(*values) if hasattr(template, "_fields") else tuple(values)


def _each(fn, terms):
    """fn applied to every array of the (nested) terms."""
    if isinstance(terms, tuple):
        return _like(terms, [_each(fn, x) for x in terms])
    return fn(terms)


def condition_20(finger) -> float | np.ndarray:
    """``k_yij - kappa~_ij f_xij`` of a finger: condition (20) asks that it be positive.

    The one computation of condition (20) that the verdict uses (the sliding
    stiffness K^fs_ij of eq 19 divides by it, and :class:`graspstab.core.stability.Analysis`
    reports it); :func:`graspstab.core.hessians.sliding_margin` is the same number
    in the paper's form, from the frames.

    Parameters
    ----------
    finger : Finger
        One finger (:class:`graspstab.core.model.Finger`); its arrays broadcast.

    Returns
    -------
    float or numpy.ndarray
        The margin, N/m, of the finger's batch shape: a float when the
        finger's numbers are single values (``kappa~`` of eq 2 is 0 when
        one surface is flat).
    """
    kc, kf = _scalar(finger.curvature), _scalar(finger.finger_curvature)
    return _margin_20(_parts(finger.stiffness)[1], kc, kf, _parts(finger.force)[0])


def _margin_20(k_y, kappa_c, kappa_f, f_x):
    """:func:`condition_20`'s number from the finger's numbers (floats for one grasp): k_y - kappa~ f_x."""
    return k_y - _div(kappa_c * kappa_f, kappa_c + kappa_f) * f_x


class Assembly(NamedTuple):
    """Eqs (24)/(29) and (37) for a (small) batch, rows first: what the verdict needs, in one pass."""

    H: np.ndarray  # the Hessian, (n, n, *b); only its lower triangle unless assembled symmetric
    H_bound: np.ndarray | None  # the diagonal of a bound on |H| (see assemble), (n, *b): H's rounding ~ eps H_bound
    G: np.ndarray | None  # the gradient G of eq (37), (n, *b)
    G_scale: np.ndarray | None  # the grasp's own scale of each G_k, (n, *b): see graspstab.core.stability
    sliding_margin: tuple  # condition_20 of each sliding finger, in grasp.fingers order, each (*b)


class _Sums(NamedTuple):
    """One object's fingers, summed: what ``_combine`` needs of them (arrays of the fingers' own shapes)."""

    S: FingerTerms  # sum_j of the entries of M_ij, W_ij f_ij and s_bij
    A: BoundTerms | None  # sums of absolute values, for the diagonal of H_bound
    arm: np.ndarray  # the longest |q| of its fingers, m
    F: np.ndarray  # sum of |f_ij| of its fingers, N
    margins: list  # condition (20) of each sliding finger, N/m
    moments: list  # per finger, the MomentTerms of its [M_ij]_zz


def _object_sums(grasp: Grasp, i: int, bound: bool) -> _Sums | None:
    """Step 1 of eq (24): the sums over object i's fingers of their M_ij, W_ij f_ij and s_bij (None: no finger).

    The frames of eqs (2), (7) and (12) are written out where they are used:
    with object i's contact normal n_co and gamma_i, a vector v of Sigma_oi is
    gamma_i [n_co . v, t_co . v] in Sigma_coi (oi R_coi = gamma_i [n_co, t_co]).
    The arms of the contact-point form are invariant under that rotation: with
    q the finger's contact point relative to the objects' contact point,
    c x n = (q - o) x n_f and c . n = (q - o) . n_f, affine in o (:class:`Affine`).
    [M_ij]_zz, quadratic in the arms, is kept per finger: expanded in o it would
    lose the digits that cancel when an arm is short against the distance to
    the centre of curvature (radial fingers, kappa_co = 1/r).
    """
    obj = grasp.objects[i]
    if not obj.fingers:
        return None
    gamma, c = GAMMA[i], obj.contact
    ncx, ncy = _parts(c.normal)
    cx, cy = _parts(c.position)
    # the sums, field by field (FingerTerms, BoundTerms), from 0.0; the Affine fields as (at o = 0, d o_x, d o_y)
    M_xx = M_xy = M_yy = M_xz0 = M_xzu = M_xzv = M_yz0 = M_yzu = M_yzv = 0.0
    Wf_x = Wf_y = Wf_z0 = Wf_zu = Wf_zv = f_x_co = 0.0
    B_xx = B_yy = B_yz0 = B_yzu = B_yzv = B_zz0 = B_zzu = B_zzv = B_zzuu = B_zzuv = B_zzvv = B_f = 0.0
    arm, F, margins, moments = 0.0, 0.0, [], []
    one = grasp.batch_shape == ()  # a single grasp (every number a float): the norms at the end, in one call
    norms = ([], []) if one else None  # the (x, y) of each finger's force and arm, for np.hypot
    for f in obj.fingers:
        if one:
            (nfx, nfy), (px, py), (kx, ky), (fx, fy) = (f.normal.tolist(), f.position.tolist(),
                                                        f.stiffness.tolist(), f.force.tolist())
            kc, kf = f.curvature.item(), f.finger_curvature.item()
        else:
            (nfx, nfy), (px, py) = _parts(f.normal), _parts(f.position)
            (kx, ky), (fx, fy) = _parts(f.stiffness), _parts(f.force)
            kc, kf = _scalar(f.curvature), _scalar(f.finger_curvature)
        qx, qy = px - cx, py - cy
        nx, ny = gamma * (ncx * nfx + ncy * nfy), gamma * (ncx * nfy - ncy * nfx)  # n in Sigma_coi (eq 12)
        a0, au, av = qx * nfy - qy * nfx, -nfy, nfx  # c x n, the arm of w_x (Affine: at o = 0, d o_x, d o_y)
        b0, bu, bv = qx * nfx + qy * nfy, -nfx, -nfy  # c . n, the arm of w_t
        ksum = kc + kf
        if f.friction:  # rolling, eqs (22)-(23): K_ij = diag(k_x, k_y)
            K, cross_t, e3 = ky, 0.0, _div(fx, ksum)
            Wfx, Wfy = fx * nx - fy * ny, fx * ny + fy * nx  # f_x n + f_y t
            f_n, f_t = fx, fy  # W^fr f = f_x w_x + f_y w_t
        else:  # sliding, eqs (18)-(19)
            D = _margin_20(ky, kc, kf, fx)  # k_y - kappa~ f_x: condition (20)
            K = _div(-_div(kc * kf, ksum) * fx * ky, D)  # the second entry of K^fs_ij, eq (19)
            cross_t = _div(_div(kf, ksum) * fx * ky, D)  # lambda f_x k_y / D = -K / kappa_c, finite as kappa_c -> 0
            e3 = _div(fx * (_div(ky, ksum) - _div(kf, ksum) * fx), D)
            Wfx, Wfy = fx * nx, fx * ny  # f_x w_x: a frictionless finger carries no tangential force
            f_n, f_t = fx, 0.0  # W^fs f = f_x w_x
            margins.append(D)
        # [M]_zz = k_x (c x n)^2 + K (c . n)^2 + f_y (c x n) + l_t (c . n) + e3: 2 cross_t w_t e_3 and -c.f
        l_t = 2.0 * cross_t - fx
        moments.append(MomentTerms(Affine(a0, au, av), Affine(b0, bu, bv), kx, fy, K, l_t, e3))
        # the entries of M_ij = k_x w_x w_x^T + K w_t w_t^T + cross_t (w_t e3^T + e3 w_t^T) + ... (FingerTerms)
        M_xx = M_xx + (kx * nx * nx + K * ny * ny)
        M_xy = M_xy + (kx - K) * nx * ny
        M_yy = M_yy + (kx * ny * ny + K * nx * nx)
        M_xz0 = M_xz0 + (kx * nx * a0 - K * ny * b0 - cross_t * ny)
        M_xzu = M_xzu + (kx * nx * au - K * ny * bu)
        M_xzv = M_xzv + (kx * nx * av - K * ny * bv)
        M_yz0 = M_yz0 + (kx * ny * a0 + K * nx * b0 + cross_t * nx)
        M_yzu = M_yzu + (kx * ny * au + K * nx * bu)
        M_yzv = M_yzv + (kx * ny * av + K * nx * bv)
        Wf_x, Wf_y = Wf_x + Wfx, Wf_y + Wfy
        Wf_z0 = Wf_z0 + (f_n * a0 + f_t * b0)  # f_n (c x n) + f_t (c . n)
        Wf_zu = Wf_zu + (f_n * au + f_t * bu)
        Wf_zv = Wf_zv + (f_n * av + f_t * bv)
        fco = fx * nx - fy * ny  # [coi f]_x: s_bij = (gamma / kappa_co) times it
        f_x_co = f_x_co + fco
        if bound:  # the Gram form with abs() everywhere, abs(arm) <= abs(at_contact) + abs(o_x d_ox) + abs(o_y d_oy)
            # (BoundTerms; abs(), not np.abs: the same numbers, and for floats without a ufunc call)
            akx, aK, act, anx, any_ = abs(kx), abs(K), abs(cross_t), abs(nx), abs(ny)
            a0_, au_, av_, b0_, bu_, bv_ = abs(a0), abs(au), abs(av), abs(b0), abs(bu), abs(bv)
            la_, lb_ = abs(fy), abs(l_t) + 2.0 * act
            B_xx = B_xx + (akx * anx * anx + aK * any_ * any_)
            B_yy = B_yy + (akx * any_ * any_ + aK * anx * anx)
            B_yz0 = B_yz0 + (akx * any_ * a0_ + aK * anx * b0_ + act * anx)
            B_yzu = B_yzu + (akx * any_ * au_ + aK * anx * bu_)
            B_yzv = B_yzv + (akx * any_ * av_ + aK * anx * bv_)
            B_zz0 = B_zz0 + (akx * a0_ * a0_ + aK * b0_ * b0_ + la_ * a0_ + lb_ * b0_ + abs(e3))
            B_zzu = B_zzu + (2.0 * (akx * a0_ * au_ + aK * b0_ * bu_) + la_ * au_ + lb_ * bu_)
            B_zzv = B_zzv + (2.0 * (akx * a0_ * av_ + aK * b0_ * bv_) + la_ * av_ + lb_ * bv_)
            B_zzuu = B_zzuu + (akx * au_ * au_ + aK * bu_ * bu_)
            B_zzuv = B_zzuv + 2.0 * (akx * au_ * av_ + aK * bu_ * bv_)
            B_zzvv = B_zzvv + (akx * av_ * av_ + aK * bv_ * bv_)
            B_f = B_f + abs(fco)
        if one:
            norms[0].extend((fx, qx))
            norms[1].extend((fy, qy))
        else:
            F = F + np.hypot(fx, fy)
            arm = _maximum(arm, np.hypot(qx, qy))
    if one:  # F and arm as above, from the norms of one np.hypot call (force, arm, force, arm, ...)
        values = np.hypot(*norms).tolist()
        for k in range(0, len(values), 2):
            F = F + values[k]
            arm = _maximum(arm, values[k + 1])
    S = FingerTerms(M_xx, M_xy, M_yy, Affine(M_xz0, M_xzu, M_xzv), Affine(M_yz0, M_yzu, M_yzv), Wf_x, Wf_y,
                    Affine(Wf_z0, Wf_zu, Wf_zv), f_x_co)
    A = BoundTerms(B_xx, B_yy, Affine(B_yz0, B_yzu, B_yzv), (B_zz0, B_zzu, B_zzv, B_zzuu, B_zzuv, B_zzvv),
                   B_f) if bound else None
    return _Sums(S, A, arm, F, margins, moments)


def _add_object(H: dict, G, M: dict, at_contact: dict, Wf, gamma, kappa_co, index: int,
                rolling_objects: bool) -> None:
    """Step 2 of eq (24): add E_coi (sum_j M_ij) E_coi^T to H {(row, col): array} (lower triangle), E_coi W f to G.

    E_coi of eq (19), in Sigma_coi (where coi c_coi = gamma_i kappa_coi^-1 u_1, eq 7), has the rows
    (counted from 0, as the code indexes them; the columns x, y, z of M are the force along
    u_1, the force along u_2 and the moment, in Sigma_coi)

    * [1 0 0] and [0 1 0] (alpha_1, alpha_2: the translation);
    * [0, e1, 1] with e1 = -gamma_i / kappa_coi (-[coi c_coi x] of eq 19; alpha_3, the turn about
      the objects' contact point);
    * kappa_coi e_3^T on the row of object i's own arc (alpha_4 for object 1, alpha_5 for object 2:
      (1 +- gamma_i) kappa_coi / 2); when the objects roll, A E_coi of eq (29) has instead the
      single row gamma_i kappa_coi e_3^T (alpha_4 - alpha_5, eq 30).

    Row 2 of E M is the moment about the objects' contact point, e1 M_y. + M_z.: it is taken
    from ``at_contact`` (the entries with the arms measured from that point, o = 0) instead
    of being formed as e1 M_yz + M_zz and e1^2 M_yy + 2 e1 M_yz + M_zz + s_bi: the same
    numbers in exact arithmetic, but for a flat object (1 / kappa_co large) differences of
    terms of size 1 / kappa_co^2 that cancel.  s_bi = (gamma_i / kappa_coi) sum_j [coi f_ij]_x,
    object i's share of (sum s_b) v_b v_b^T, is in [E M E^T]_22 so written.

    ``M`` holds sum_j M_ij at o (keys "xx", "xy", "xz", "yy", "yz", "zz"), ``at_contact`` its
    row z at o = 0 ("xz", "yz", "zz"), [W f]_z there ("Wf_z") and sum_j [coi f_ij]_x ("f_x_co");
    ``Wf`` is sum_j W_ij f_ij at o.
    """
    e1 = _div(-gamma, kappa_co)  # E_coi row 2: [0, e1, 1]
    row, t = (3, gamma * kappa_co) if rolling_objects else (3 + index, kappa_co)  # the arc row of E_coi
    E_Mz = at_contact["zz"] - e1 * (at_contact["yz"] - at_contact["f_x_co"])  # (E M)[2, z] about the contact
    for key, value in (((0, 0), M["xx"]), ((1, 0), M["xy"]), ((1, 1), M["yy"]),  # I_2 M I_2
                       ((2, 0), at_contact["xz"]), ((2, 1), at_contact["yz"]),  # row 2 of E times M
                       ((2, 2), at_contact["zz"]),  # row 2 of E M E^T with s_bi
                       ((row, 0), M["xz"] * t), ((row, 1), M["yz"] * t),  # the arc row: t e_3^T M
                       ((row, 2), E_Mz * t), ((row, row), M["zz"] * t * t)):
        H[key] = H[key] + value if key in H else value
    if G is not None:  # G = E_coi sum_j W_ij f_ij (eq 37)
        Wf_x, Wf_y, Wf_z = Wf
        for k, value in ((0, Wf_x), (1, Wf_y), (2, at_contact["Wf_z"]), (row, t * Wf_z)):
            G[k] = G[k] + value if k in G else value


_AS_IS = contextlib.nullcontext()
#: The (row, col) of an n x n lower triangle, row by row (n = 5 or 4).
_LOWER = {n: tuple((r, c) for r in range(n) for c in range(r + 1)) for n in (4, 5)}
_ZEROS = (0.0,) * 15  # the default of each entry (map(dict.get, keys, _ZEROS))


def _combine(grasp: Grasp, sums: list, gradient: bool, bound: bool, symmetric: bool = True, floats: bool = False):
    """Step 3 of eq (24): H (and G, H_bound) of a small batch from its objects' sums (broadcast to its shape).

    An :class:`Assembly`; with ``floats`` (one grasp, G and the bound asked for) the same numbers as
    Python floats instead (:func:`_assemble_one`)."""
    n = grasp.n_coordinates
    shape = grasp.batch_shape
    H, G, Hb = {}, ({} if gradient else None), ({} if bound else None)
    F, L, margins = 0.0, 0.0, []
    # D = 0 (the edge of condition 20) gives inf/nan; on floats, through _div (no errstate needed)
    with _AS_IS if floats else np.errstate(divide="ignore", invalid="ignore"):
        for i, (obj, sm) in enumerate(zip(grasp.objects, sums, strict=True)):
            if sm is None:
                continue
            gamma, c, S = GAMMA[i], obj.contact, sm.S
            kappa_co = _scalar(c.curvature)
            ncx, ncy = _parts(c.normal)
            u, v = _div(-ncx, kappa_co), _div(-ncy, kappa_co)  # o: Sigma_coi seen from the contact point
            skip_v = not _any(ncy)
            M_zz = M_zz_at_contact = 0.0
            for m in sm.moments:  # [M_ij]_zz, finger by finger
                cr, dt = m.cross, m.dot  # c x n, c . n at o (Affine.at, written out: it is the hottest loop)
                a = cr.at_contact + u * cr.d_ox if skip_v else cr.at_contact + u * cr.d_ox + v * cr.d_oy
                b = dt.at_contact + u * dt.d_ox if skip_v else dt.at_contact + u * dt.d_ox + v * dt.d_oy
                M_zz = M_zz + (a * (m.k_x * a + m.f_y) + b * (m.K * b + m.l_t) + m.e3)
                a0, b0 = m.cross.at_contact, m.dot.at_contact  # the arms from the contact point
                M_zz_at_contact = M_zz_at_contact + (a0 * (m.k_x * a0 + m.f_y) + b0 * (m.K * b0 + m.l_t) + m.e3)
            M = {"xx": S.M_xx, "xy": S.M_xy, "yy": S.M_yy, "xz": S.M_xz.at(u, v, skip_v),
                 "yz": S.M_yz.at(u, v, skip_v), "zz": M_zz}
            at_contact = {"xz": S.M_xz.at_contact, "yz": S.M_yz.at_contact, "zz": M_zz_at_contact,
                          "Wf_z": S.Wf_z.at_contact, "f_x_co": S.f_x_co}
            Wf = (S.Wf_x, S.Wf_y, S.Wf_z.at(u, v, skip_v)) if gradient else None
            _add_object(H, G, M, at_contact, Wf, gamma, kappa_co, i, grasp.object_friction)
            if bound:
                A, uu, vv = sm.A, abs(u), abs(v)
                e1, t = abs(_div(1.0, kappa_co)), abs(kappa_co)
                D0, Du, Dv, Duu, Duv, Dvv = A.M_zz
                m22 = _affine(D0, Du, Dv, uu, vv, skip_v) + uu * uu * Duu + (
                    0.0 if skip_v else uu * vv * Duv + vv * vv * Dvv)
                row = 3 if grasp.object_friction else 3 + i
                # row 2 is assembled about the contact point (_add_object): its arms are those at o = 0;
                # the entry (row, 2) = t (M_zz - e1 (M_yz - f_x_co)) there rounds like t (D0 + e1 (C0 + |f_x_co|)),
                # which the diagonal covers (Gram form: |H_r2| <= sqrt(Hb_22 Hb_rr)) once Hb_22 is at
                # least its square over Hb_rr
                cross = D0 + e1 * (A.M_yz.at_contact + A.f_x_co)
                if isinstance(m22, float):  # one grasp: the same numbers without ufunc calls
                    b22 = _maximum(D0, cross * cross / m22 if m22 > 0 else 0.0)
                else:
                    b22 = np.maximum(D0, np.where(m22 > 0, cross * cross / np.where(m22 > 0, m22, 1.0), 0.0))
                for k, value in ((0, A.M_xx), (1, A.M_yy), (2, b22), (row, t * t * m22)):
                    Hb[k] = Hb[k] + value if k in Hb else value
            if gradient:  # the longest arm |c_cij| + |c_coi| <= |q| + 2 / |kappa_coi|
                F = F + sm.F
                L = _maximum(L, sm.arm + _div(2.0, abs(kappa_co)))
            margins += sm.margins if floats else [
                np.asarray(d) if shape == () else np.broadcast_to(d, shape) for d in sm.margins]
    for key in ((0, 0), (1, 0), (1, 1), (2, 0), (2, 1), (2, 2)):  # a grasp without fingers: H = 0
        H.setdefault(key, 0.0)
    if floats:  # the arrays' numbers below, as floats (x * 1.0 is x)
        k1, k2 = (abs(_scalar(o.contact.curvature)) for o in grasp.objects)
        FL = F * L * 1.0
        scale = [F * 1.0, F * 1.0, FL, FL * (k1 + k2) if grasp.object_friction else FL * k1]
        zeros = _ZEROS[:len(_LOWER[n])]
        return (list(map(H.get, _LOWER[n], zeros)), list(map(Hb.get, range(n), zeros)),
                list(map(G.get, range(n), zeros)), scale if grasp.object_friction else scale + [FL * k2], margins)
    out = _filled(H, n, shape, symmetric)
    bound_diag = None
    if bound:
        bound_diag = np.zeros((n,) + shape)
        for k, value in Hb.items():
            bound_diag[k] = value
    G_out = scale = None
    if gradient:
        G_out = np.zeros((n,) + shape)
        for k, value in G.items():
            G_out[k] = value
        k1, k2 = (abs(_scalar(o.contact.curvature)) for o in grasp.objects)
        one = np.ones(shape) if shape else 1.0  # x * 1.0 is x
        FL = F * L * one
        rows = [F * one, F * one, FL, FL * (k1 + k2) if grasp.object_friction else FL * k1]
        scale = (np.array if shape == () else np.stack)(rows + ([] if grasp.object_friction else [FL * k2]))
    return Assembly(out, bound_diag, G_out, scale, tuple(margins))


def assemble(grasp: Grasp, gradient: bool = True, bound: bool = False, symmetric: bool = True) -> Assembly:
    """H, G, the scale of G and condition (20) of every sliding finger, in one pass (a small batch).

    Eq (24) (or 29) and eq (37) as the module docstring lays them out: the
    finger sums of ``_object_sums``, then E_coi on both sides
    (``_add_object``) for each object.

    Parameters
    ----------
    grasp : Grasp
        The grasp, or a batch of them of shape ``b`` (:class:`graspstab.core.model.Grasp`).
    gradient : bool
        Also G of eq (37) and its scale.
    bound : bool
        Also ``H_bound``: the diagonal of abs(E) abs(M) abs(E)^T + abs(s_b) v_b v_b^T with every
        M_ij in its Gram form (abs(k) abs(w) abs(w)^T) and abs(arm) bounded by the sum of its
        terms' sizes.  Where terms cancel (the lever 1/kappa_co of E, a short arm far from the
        centre of curvature) H's rounding error is about eps H_bound, not eps abs(H); since the
        bound is a Gram matrix, its diagonal bounds it whole (the verdict's tolerance,
        :mod:`graspstab.core.stability`).
    symmetric : bool
        Fill both triangles of H; False fills the lower triangle only (what the eigenvalues
        and the verdict read).

    Returns
    -------
    Assembly
        ``H`` ``(n, n, *b)`` with n = 5 (eq 24) or 4 (eq 29), units as in :func:`hessian`;
        ``H_bound`` ``(n, *b)`` or None; ``G`` and ``G_scale`` ``(n, *b)`` or None, N and N m;
        ``sliding_margin``: :func:`condition_20` of each sliding finger (N/m, each of shape b).
    """
    with np.errstate(divide="ignore", invalid="ignore"):
        sums = [_object_sums(grasp, i, bound) for i in (0, 1)]
    return _combine(grasp, sums, gradient, bound, symmetric)


def _assemble_one(grasp: Grasp) -> tuple:
    """``assemble(grasp, gradient=True, bound=True, symmetric=False)`` of a single grasp, as Python floats.

    The same numbers, without the arrays (one ``np.hypot`` per object aside):
    ``(H, H_bound, G, G_scale, margins)``, lists of
    floats, H's the lower triangle row by row (the one-grasp verdict,
    :func:`graspstab.core.stability._verdict_one`, reads them).
    """
    # (no errstate: on floats the divisions by zero are _div's, which keeps numpy's quiet inf and NaN)
    return _combine(grasp, [_object_sums(grasp, i, True) for i in (0, 1)], True, True, False, floats=True)


def _finger_shape(grasp: Grasp) -> tuple:
    """The batch shape of what the finger sums depend on (every finger's numbers, the objects' contacts but
    their curvature)."""
    shapes = [np.shape(o.contact.normal)[:-1] for o in grasp.objects]
    shapes += [np.shape(o.contact.position)[:-1] for o in grasp.objects]
    for _, _, f in grasp.fingers:
        shapes += [f.position.shape[:-1], f.normal.shape[:-1], f.stiffness.shape[:-1], f.force.shape[:-1],
                   f.curvature.shape, f.finger_curvature.shape]
    return np.broadcast_shapes(*shapes)


def assembled(grasp: Grasp, gradient: bool = True, bound: bool = False, symmetric: bool = True):
    """:func:`assemble` chunk by chunk.

    When the fingers vary over a small part of the batch only (a sweep of the
    objects' curvature, say), their sums are computed once for the whole
    batch and each chunk takes its slice of them.

    Parameters
    ----------
    grasp : Grasp
        A grasp or a batch of them, of shape ``b``.
    gradient, bound, symmetric : bool
        As for :func:`assemble`.

    Yields
    ------
    tuple
        (index, Assembly of ``grasp[index]``): ``index`` selects a part of the batch (at most
        :data:`CHUNK` grasps; ``(Ellipsis,)`` for the whole of it).
    """
    ndim = len(grasp.batch_shape)
    once = None
    if ndim == 0:  # one grasp
        yield (Ellipsis,), _unchecked(assemble)(grasp, gradient, bound, symmetric)
        return
    if int(np.prod(_finger_shape(grasp))) <= 4 * CHUNK:
        with np.errstate(divide="ignore", invalid="ignore"):
            once = [_object_sums(grasp, i, bound) for i in (0, 1)]

    for index, part in grasp.chunks(CHUNK):
        if once is None:
            yield index, assemble(part, gradient, bound, symmetric)
            continue
        if index == (Ellipsis,):  # the whole batch in one part: the sums as they are
            yield index, _combine(part, once, gradient, bound, symmetric)
            continue

        def part_of(x, index=index):
            return _restrict(x, ndim, index)

        sums = [None if sm is None else _Sums(
            _each(part_of, sm.S), None if sm.A is None else _each(part_of, sm.A),
            part_of(sm.arm), part_of(sm.F), [part_of(d) for d in sm.margins],
            [_each(part_of, m) for m in sm.moments]) for sm in once]
        yield index, _combine(part, sums, gradient, bound, symmetric)


def chunked(grasp: Grasp, block, tail: tuple, dtype=float, gradient: bool = True, bound: bool = False,
            symmetric: bool = True) -> np.ndarray:
    """``block`` applied to the :class:`Assembly` of each chunk, gathered into one array.

    Parameters
    ----------
    grasp : Grasp
        A grasp or a batch of them, of shape ``b``.
    block : callable
        Assembly of a part of shape ``p`` -> array of shape ``(*p, *tail)``.
    tail : tuple
        The trailing shape of what ``block`` returns.
    dtype : numpy dtype
        Of the result.
    gradient, bound, symmetric : bool
        As for :func:`assemble`.

    Returns
    -------
    numpy.ndarray
        Shape ``(*b, *tail)``.
    """
    out = np.empty(grasp.batch_shape + tail, dtype=dtype)
    for index, a in _unchecked(assembled)(grasp, gradient, bound, symmetric):
        out[index] = block(a)
    return out


def hessian(grasp: Grasp) -> np.ndarray:
    """The Hessian H of eq (37) in epsilon: H^os (eq 24) or H^or (eq 29).

    It is returned whether or not the grasp is in equilibrium.  Where a sliding
    finger has k_y - kappa~ f_x = 0 exactly (the edge of condition 20) the
    Hessian is undefined and holds inf or nan.

    Parameters
    ----------
    grasp : Grasp
        A grasp or a batch of them (batch shape ``b``).

    Returns
    -------
    numpy.ndarray
        Shape ``(*b, 5, 5)`` when the objects slide on each other, ``(*b, 4, 4)`` when they roll, in
        the order alpha_1 .. alpha_5 of eq (16) / (28); alpha_1, alpha_2, alpha_4, alpha_5
        are lengths (m), alpha_3 an angle (rad), so the entries are in N/m, N and N m.

    >>> from graspstab.paper import example_grasp
    >>> hessian(example_grasp(4, kappa_co=30.0)).shape
    (4, 4)
    """
    n = grasp.n_coordinates
    return chunked(grasp, lambda a: _leading(a.H), (n, n), gradient=False)


def gradient(grasp: Grasp) -> np.ndarray:
    """G of eq (37): the gradient of U(epsilon) at epsilon = 0, same order as :func:`hessian`.

    G = 0 is the equilibrium of the Appendix (condition 1).  Written about the
    contact point: W^fr f = f_x w_x + f_y w_t, and a sliding finger has
    f_y = 0, so W^fs f = f_x w_x; finite for flat contacts.

    Parameters
    ----------
    grasp : Grasp
        A grasp or a batch of them (batch shape ``b``).

    Returns
    -------
    numpy.ndarray
        Shape ``(*b, n)``, n = 5 or 4; N for alpha_1, alpha_2, alpha_4, alpha_5, N m for alpha_3.

    >>> from graspstab.paper import example_grasp
    >>> bool(np.allclose(gradient(example_grasp(1, kappa_co=30.0)), 0.0))
    True
    """
    n = grasp.n_coordinates
    return chunked(grasp, lambda a: np.moveaxis(a.G, 0, -1), (n,))


from .args import check_module  # noqa: E402 - after the definitions it wraps

check_module(globals())
