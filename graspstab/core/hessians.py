"""Closed-form Hessians and gradient: eqs (16)-(30) and (37).

Eqs (18) and (22) share one shape.  With v_a = E_coi [0,0,1]^T,

    H^*_ij = E_coi M^*_ij E_coi^T + s_bij v_b v_b^T,
    M^*_ij = W^*_ij K^*_ij (W^*_ij)^T + s^*_aij [0,0,1]^T [0,0,1],

where * is "fs" (sliding fingertip: W^fs, K^fs, s^fs_a of eq 19) or "fr"
(rolling fingertip: W^fr, K_ij, s^fr_a of eq 23).  E_coi belongs to the
object, not to the finger, so the whole grasp is

    H^os = sum_i E_coi (sum_j M^*_ij) E_coi^T + (sum_ij s_bij) v_b v_b^T   (24)

and H^or of eq (29) is the same with A E_coi in place of E_coi.  The
functions named after the paper's symbols return those matrices for one
finger (batch on the leading axes), in the paper's form.

The whole grasp is assembled by :func:`assemble` in one fused pass over the
grasp records: the frame quantities each finger needs (its normal and
contact point in Sigma_coi, eqs 2, 7, 12) are computed where they are used,
each finger adds the six entries of its symmetric M_ij and its part of the
gradient, and each object then adds E M E^T written out for the form of E.
The small matrices are held with their rows and columns *first* and the
batch last, so that every operation runs over contiguous arrays, and a
large batch is assembled in chunks that fit in the processor's cache.

The paper's form puts every frame at a centre of curvature, so it divides
by the curvatures: a flat object face or a flat fingertip is out of its
reach, and a nearly flat one loses digits when large terms (the distance to
a far centre) cancel.  The assembly here therefore uses the same Hessians
rearranged around the contact point (:func:`H_finger`; derived and checked
with sympy in :mod:`graspstab.verification.contact_form`), which has no such term: with
``c`` the contact point, ``n`` and ``t`` its normal and tangent, all in
Sigma_coi, ``w_x = [n; c x n]``, ``w_t = [t; c x t]``,
``lambda = kappa_f / (kappa_c + kappa_f)`` and ``D = k_y - kappa~ f_x``,

* rolling:  ``M^fr = k_x w_x w_x^T + k_y w_t w_t^T + (f_x / (kappa_c + kappa_f) - c.f) e_3 e_3^T``;
* sliding:  ``M^fs = k_x w_x w_x^T + K w_t w_t^T + (lambda f_x k_y / D) (w_t e_3^T + e_3 w_t^T)
  + (f_x (k_y / (kappa_c + kappa_f) - lambda f_x) / D - c.f) e_3 e_3^T``, ``K = -kappa~ f_x k_y / D``;

and the two forms agree to rounding wherever both are accurate
(tests/test_flat_contacts.py).

Reading notes, each decided by the independent check of
:mod:`graspstab.verification.brute_force` (tests/test_closed_forms.py):

* "fs" is the sliding (frictionless) fingertip, although the sentence after
  eq (20) calls it "friction contact";
* in eq (18) the last term is ``E W K^fs (E W)^T``; the printed
  ``(W^fs E_coi)^T`` does not conform (W is 3 x 2, E is 5 x 3);
* ``v_bi`` of eq (22) is ``v_b`` of eq (19) (it does not depend on i);
* ``{R u_1}{f}`` of eq (23) is the dot product (R u_1) . (R f) = f_x;
* the gradient G of eq (37) is ``sum_ij E_coi W^*_ij f_ij`` (derived here:
  the first-order term of eq (15)), with ``A`` applied as in eq (29).
"""

from __future__ import annotations

from dataclasses import replace
from typing import NamedTuple

import numpy as np

from .frames import GAMMA, FingerFrame, ObjectFrame
from .model import Grasp, GraspedObject, restrict_array

#: v_b = [0, 0, 1, 0, 0]^T of eq (19).
V_B = np.array([0.0, 0.0, 1.0, 0.0, 0.0])
#: The matrix A of eq (30); with alpha_5 = -alpha_4 (eq 27), alpha = A^T epsilon^or.
A = np.array([
    [1.0, 0.0, 0.0, 0.0, 0.0],
    [0.0, 1.0, 0.0, 0.0, 0.0],
    [0.0, 0.0, 1.0, 0.0, 0.0],
    [0.0, 0.0, 0.0, 1.0, -1.0],
])
#: Grasps assembled at a time (a part of a batch that stays in the processor's cache).
CHUNK = 8192


# -- small matrices with the batch last ("component first") ----------------------------
def _cf(rows) -> np.ndarray:
    """A (r, c, *batch) array from nested lists of numbers and batch arrays."""
    shape = np.broadcast_shapes(*[np.shape(x) for row in rows for x in row])
    out = np.empty((len(rows), len(rows[0])) + shape)
    for a, row in enumerate(rows):
        for b, x in enumerate(row):
            out[a, b] = x
    return out


def _leading(m: np.ndarray) -> np.ndarray:
    """(r, c, *batch) -> (*batch, r, c)."""
    return np.moveaxis(m, (0, 1), (-2, -1))


# -- the contact-point form, assembled (the one implementation of eqs 18-24, 29, 37) -----------------------
def _filled(H: dict, n: int, shape: tuple, symmetric: bool = True) -> np.ndarray:
    """The (n, n, *shape) array of a lower triangle {(row, col): array}, the upper one copied when symmetric."""
    out = np.zeros((n, n) + shape)
    for (r, col), value in H.items():
        out[r, col] = value
        if symmetric and r != col:
            out[col, r] = value
    return out


def _add_object(H: dict, G, m, at_contact, w, gamma, kappa_co, index: int, rolling_objects: bool) -> None:
    """Add E_coi M E_coi^T to the lower triangle H {(row, col): array} and E_coi w to G, E_coi of eq (19).

    E_coi has rows [1 0 0], [0 1 0], [0, e1, 1] with e1 = -gamma / kappa_co
    (-[coi c_coi x], eq 7), then kappa_co on the row of object i's own arc
    (alpha_4 for object 1, alpha_5 for object 2); when the objects roll, A E_coi has the
    single row gamma kappa_co (eq 29).

    Row 2 (alpha_3, the turn about the objects' contact point) is the moment about that
    point: it is taken from ``at_contact`` = (m02, m12, m22, w2, sum_j s_bij kappa_co / gamma)
    with the arms measured from the contact point (o = 0), instead of e1 m11 + m12 and
    e1^2 m11 + 2 e1 m12 + m22 + s_bi (s_bi, the object's share of (sum s_b) v_b v_b^T, is in it),
    which are the same numbers in exact arithmetic but, for a flat object (1 / kappa_co
    large), differences of terms of size 1 / kappa_co^2 that cancel (eqs 19, 24 rearranged:
    E_coi row 2 moves the reference point from the centre of curvature to the contact).
    """
    m00, m01, m02, m11, m12, m22 = m
    p02, p12, p22, p_w2, sb = at_contact
    e1 = -gamma / kappa_co
    row, t = (3, gamma * kappa_co) if rolling_objects else (3 + index, kappa_co)
    q = p22 - e1 * (p12 - sb)  # (E M)[2, 2] = e1 m12 + m22 at o, about the contact point (s_bi = -e1 sb)
    for key, value in (((0, 0), m00), ((1, 0), m01), ((1, 1), m11), ((2, 0), p02), ((2, 1), p12),
                       ((2, 2), p22), ((row, 0), m02 * t), ((row, 1), m12 * t), ((row, 2), q * t),
                       ((row, row), m22 * t * t)):
        H[key] = H[key] + value if key in H else value
    if G is not None:
        w0, w1, w2 = w
        for k, value in ((0, w0), (1, w1), (2, p_w2), (row, t * w2)):
            G[k] = G[k] + value if k in G else value


def _affine(c0, cu, cv, u, v, skip_v: bool):
    """c0 + u cu + v cv (the v term left out when v is 0 throughout)."""
    return c0 + u * cu if skip_v else c0 + u * cu + v * cv


class Assembly(NamedTuple):
    """Eqs (24)/(29) and (37) for a (small) batch, rows first: what the verdict needs, in one pass."""

    H: np.ndarray  # the Hessian, (n, n, *b); only its lower triangle unless assembled symmetric
    H_bound: np.ndarray | None  # the diagonal of a bound on |H| (see assemble), (n, *b): H's rounding ~ eps H_bound
    G: np.ndarray | None  # the gradient G of eq (37), (n, *b)
    G_scale: np.ndarray | None  # the grasp's own scale of each G_k, (n, *b): see graspstab.core.stability
    sliding_margin: tuple  # k_y - kappa~ f_x of each sliding finger, in grasp.fingers order, each (*b)


class _Sums(NamedTuple):
    """One object's fingers, summed: what :func:`_combine` needs of them (arrays of the fingers' own shapes)."""

    S: dict  # m00 m01 m11, the coefficients of m02, m12 and W f in o, and sum (f_x n_x - f_y n_y)
    A: dict | None  # sums of absolute values, for the diagonal of H_bound
    arm: np.ndarray  # the longest |q| of its fingers, m
    F: np.ndarray  # sum of |f_ij| of its fingers, N
    margins: list  # k_y - kappa~ f_x of each sliding finger
    quadratic: list  # per finger (a0, au, av, b0, bu, bv, kx, la, K, lb, X0): m22 = a (kx a + la) + b (K b + lb) + X0


_KEYS = ("m00", "m01", "m11", "P0", "Pu", "Pv", "Q0", "Qu", "Qv", "w0", "w1", "W0", "Wu", "Wv", "sb")
_BOUND_KEYS = ("B00", "B11", "C0", "Cu", "Cv", "D0", "Du", "Dv", "Duu", "Duv", "Dvv", "sb")


def _object_sums(grasp: Grasp, i: int, bound: bool) -> _Sums | None:
    """The sums over object i's fingers of the coefficients of their M_ij and W_ij f_ij (None: no finger).

    The entries linear in the arms (m02, m12, W f) are summed as affine functions of o; m22, quadratic,
    is kept per finger: expanded in o it would lose the digits that cancel when an arm is short
    against the distance to the centre of curvature (radial fingers, kappa_co = 1/r).
    """
    obj = grasp.objects[i]
    if not obj.fingers:
        return None
    gamma, c = GAMMA[i], obj.contact
    ncx, ncy = c.normal[..., 0], c.normal[..., 1]
    S = dict.fromkeys(_KEYS, 0.0)
    A = dict.fromkeys(_BOUND_KEYS, 0.0) if bound else None
    arm, F, margins, quadratic = 0.0, 0.0, [], []
    for f in obj.fingers:
        nfx, nfy = f.normal[..., 0], f.normal[..., 1]
        qx, qy = f.position[..., 0] - c.position[..., 0], f.position[..., 1] - c.position[..., 1]
        nx, ny = gamma * (ncx * nfx + ncy * nfy), gamma * (ncx * nfy - ncy * nfx)  # n in Sigma_coi
        a0, b0 = qx * nfy - qy * nfx, qx * nfx + qy * nfy  # c x n and c . n at o = 0
        au, av, bu, bv = -nfy, nfx, -nfx, -nfy  # their derivatives in o
        kx, ky, fx, fy = f.stiffness[..., 0], f.stiffness[..., 1], f.force[..., 0], f.force[..., 1]
        kc, kf = f.curvature, f.finger_curvature
        ksum = kc + kf
        if f.friction:
            K, ct, X0 = ky, 0.0, fx / ksum
            w = (fx * nx - fy * ny, fx * ny + fy * nx)
            wa, wb = fx, fy
        else:
            D = ky - kc * kf / ksum * fx  # k_y - kappa~ f_x: condition (20)
            K = -(kc * kf / ksum) * fx * ky / D
            ct = (kf / ksum) * fx * ky / D  # = -K / kappa_c, finite as kappa_c -> 0
            X0 = fx * (ky / ksum - (kf / ksum) * fx) / D
            w = (fx * nx, fx * ny)  # f_x w_x: a frictionless finger carries no tangential force
            wa, wb = fx, 0.0
            margins.append(D)
        # m22 = kx a^2 + K b^2 + la a + lb b + X0, from 2 ct w_t e3 and extra = X0 - (fx b - fy a)
        la, lb = fy, 2.0 * ct - fx
        quadratic.append((a0, au, av, b0, bu, bv, kx, la, K, lb, X0))
        terms = {
            "m00": kx * nx * nx + K * ny * ny, "m01": (kx - K) * nx * ny, "m11": kx * ny * ny + K * nx * nx,
            # m02 = kx nx a - K ny b - ct ny ; m12 = kx ny a + K nx b + ct nx
            "P0": kx * nx * a0 - K * ny * b0 - ct * ny, "Pu": kx * nx * au - K * ny * bu,
            "Pv": kx * nx * av - K * ny * bv,
            "Q0": kx * ny * a0 + K * nx * b0 + ct * nx, "Qu": kx * ny * au + K * nx * bu,
            "Qv": kx * ny * av + K * nx * bv,
            "w0": w[0], "w1": w[1], "W0": wa * a0 + wb * b0, "Wu": wa * au + wb * bu, "Wv": wa * av + wb * bv,
            "sb": fx * nx - fy * ny,  # s_bij = (coi c_coi) . (coi f_ij) = (gamma / kappa_co) (this)
        }
        for key, value in terms.items():
            S[key] = S[key] + value
        if bound:  # the Gram form of M_ij with |.| everywhere, |a| <= |a0| + |o_x au| + |o_y av|
            akx, aK, act, anx, any_ = np.abs(kx), np.abs(K), np.abs(ct), np.abs(nx), np.abs(ny)
            a0_, au_, av_, b0_, bu_, bv_ = (np.abs(x) for x in (a0, au, av, b0, bu, bv))
            la_, lb_ = np.abs(la), np.abs(lb) + 2.0 * act
            for key, value in (
                    ("B00", akx * anx * anx + aK * any_ * any_), ("B11", akx * any_ * any_ + aK * anx * anx),
                    ("C0", akx * any_ * a0_ + aK * anx * b0_ + act * anx), ("Cu", akx * any_ * au_ + aK * anx * bu_),
                    ("Cv", akx * any_ * av_ + aK * anx * bv_),
                    ("D0", akx * a0_ * a0_ + aK * b0_ * b0_ + la_ * a0_ + lb_ * b0_ + np.abs(X0)),
                    ("Du", 2.0 * (akx * a0_ * au_ + aK * b0_ * bu_) + la_ * au_ + lb_ * bu_),
                    ("Dv", 2.0 * (akx * a0_ * av_ + aK * b0_ * bv_) + la_ * av_ + lb_ * bv_),
                    ("Duu", akx * au_ * au_ + aK * bu_ * bu_), ("Duv", 2.0 * (akx * au_ * av_ + aK * bu_ * bv_)),
                    ("Dvv", akx * av_ * av_ + aK * bv_ * bv_), ("sb", np.abs(terms["sb"]))):
                A[key] = A[key] + value
        F = F + np.hypot(fx, fy)
        arm = np.maximum(arm, np.hypot(qx, qy))
    return _Sums(S, A, arm, F, margins, quadratic)


def _combine(grasp: Grasp, sums: list, gradient: bool, bound: bool, symmetric: bool = True) -> Assembly:
    """H (and G, H_bound) of a small batch from its objects' finger sums, which broadcast to its shape."""
    n = grasp.n_coordinates
    shape = grasp.batch_shape
    H, G, Hb = {}, ({} if gradient else None), ({} if bound else None)
    F, L, margins = 0.0, 0.0, []
    with np.errstate(divide="ignore", invalid="ignore"):  # D = 0 (the edge of condition 20) gives inf/nan
        for i, (obj, sm) in enumerate(zip(grasp.objects, sums, strict=True)):
            if sm is None:
                continue
            gamma, c, S = GAMMA[i], obj.contact, sm.S
            kappa_co = c.curvature
            ncy = c.normal[..., 1]
            u, v = -c.normal[..., 0] / kappa_co, -ncy / kappa_co  # o: Sigma_coi seen from the contact point
            skip_v = not np.any(ncy)
            m22 = m22_p = 0.0
            for a0, au, av, b0, bu, bv, kx, la, K, lb, X0 in sm.quadratic:
                a, b = _affine(a0, au, av, u, v, skip_v), _affine(b0, bu, bv, u, v, skip_v)  # c x n, c . n
                m22 = m22 + (a * (kx * a + la) + b * (K * b + lb) + X0)
                m22_p = m22_p + (a0 * (kx * a0 + la) + b0 * (K * b0 + lb) + X0)  # the arms from the contact
            m = (S["m00"], S["m01"], _affine(S["P0"], S["Pu"], S["Pv"], u, v, skip_v), S["m11"],
                 _affine(S["Q0"], S["Qu"], S["Qv"], u, v, skip_v), m22)
            at_contact = (S["P0"], S["Q0"], m22_p, S["W0"], S["sb"])  # the arms from the contact point, o = 0
            w = (S["w0"], S["w1"], _affine(S["W0"], S["Wu"], S["Wv"], u, v, skip_v)) if gradient else None
            _add_object(H, G, m, at_contact, w, gamma, kappa_co, i, grasp.object_friction)
            if bound:
                A, uu, vv = sm.A, np.abs(u), np.abs(v)
                e1, t = np.abs(1.0 / kappa_co), np.abs(kappa_co)
                m22 = _affine(A["D0"], A["Du"], A["Dv"], uu, vv, skip_v) + uu * uu * A["Duu"] + (
                    0.0 if skip_v else uu * vv * A["Duv"] + vv * vv * A["Dvv"])
                row = 3 if grasp.object_friction else 3 + i
                # row 2 is assembled about the contact point (_add_object): its arms are those at o = 0;
                # the entry (row, 2) = t (m22 - e1 (m12 - sb)) there rounds like t (D0 + e1 (C0 + |sb|)),
                # which the diagonal covers (Gram form: |H_r2| <= sqrt(Hb_22 Hb_rr)) once Hb_22 is at
                # least its square over Hb_rr
                cross = A["D0"] + e1 * (A["C0"] + A["sb"])
                b22 = np.maximum(A["D0"], np.where(m22 > 0, cross * cross / np.where(m22 > 0, m22, 1.0), 0.0))
                for k, value in ((0, A["B00"]), (1, A["B11"]), (2, b22), (row, t * t * m22)):
                    Hb[k] = Hb[k] + value if k in Hb else value
            if gradient:  # the longest arm |c_cij| + |c_coi| <= |q| + 2 / |kappa_coi|
                F = F + sm.F
                L = np.maximum(L, sm.arm + 2.0 / np.abs(kappa_co))
            margins += [np.broadcast_to(d, shape) for d in sm.margins]
    for key in ((0, 0), (1, 0), (1, 1), (2, 0), (2, 1), (2, 2)):  # a grasp without fingers: H = 0
        H.setdefault(key, 0.0)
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
        k1, k2 = (np.abs(o.contact.curvature) for o in grasp.objects)
        one = np.ones(shape)
        FL = F * L * one
        scale = np.stack([F * one, F * one, FL, FL * (k1 + k2) if grasp.object_friction else FL * k1]
                         + ([] if grasp.object_friction else [FL * k2]))
    return Assembly(out, bound_diag, G_out, scale, tuple(margins))


def assemble(grasp: Grasp, gradient: bool = True, bound: bool = False, symmetric: bool = True) -> Assembly:
    """H, G, the scale of G and condition (20) of every sliding finger, in one pass (a small batch).

    The frames of eqs (2), (7) and (12) are written out where they are used:
    with object i's contact normal n_co and gamma_i, a vector v of Sigma_oi is
    gamma_i [n_co . v, t_co . v] in Sigma_coi (oi R_coi = gamma_i [n_co, t_co]),
    and Sigma_coi sits at o = -n_co / kappa_coi from the object contact point.
    The moment arms of the contact-point form (module docstring) are invariant
    under that rotation: with q the finger's contact point relative to the
    object contact point, c x n = (q - o) x n_f and c . n = (q - o) . n_f,
    affine in o.  So the entries of each finger's M_ij and W_ij f_ij that are
    linear in the arms are affine in o with coefficients that depend on the
    finger alone; those are summed over the object's fingers first, and only
    the sums meet the object's own numbers (m22, quadratic in the arms, is
    summed finger by finger).  ``symmetric=False`` fills the lower triangle only
    (what the eigenvalues and the verdict read).

    ``bound=True`` adds H_bound, the diagonal of abs(E) abs(M) abs(E)^T + abs(s_b) v_b v_b^T
    with every M_ij in its Gram form (abs(k) abs(w) abs(w)^T) and abs(arm) bounded by the
    sum of its terms' sizes: where terms cancel (the lever 1/kappa_co of E, a
    short arm far from the centre of curvature) H's rounding error is about
    eps H_bound, not eps abs(H); and since the bound is a Gram matrix, its
    diagonal bounds it whole (the verdict's tolerance, :mod:`graspstab.core.stability`).
    """
    with np.errstate(divide="ignore", invalid="ignore"):
        sums = [_object_sums(grasp, i, bound) for i in (0, 1)]
    return _combine(grasp, sums, gradient, bound, symmetric)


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
    """:func:`assemble` chunk by chunk: yields (index, Assembly of grasp[index]).

    When the fingers vary over a small part of the batch only (a sweep of the
    objects' curvature, say), their sums are computed once for the whole
    batch and each chunk takes its slice of them.
    """
    ndim = len(grasp.batch_shape)
    once = None
    if int(np.prod(_finger_shape(grasp))) <= 4 * CHUNK:
        with np.errstate(divide="ignore", invalid="ignore"):
            once = [_object_sums(grasp, i, bound) for i in (0, 1)]

    def part_of(x, index):
        return restrict_array(x, ndim, index)

    for index, part in grasp.chunks(CHUNK):
        if once is None:
            yield index, assemble(part, gradient, bound, symmetric)
            continue
        if index == (Ellipsis,):  # the whole batch in one part: the sums as they are
            yield index, _combine(part, once, gradient, bound, symmetric)
            continue
        sums = [None if sm is None else _Sums(
            {k: part_of(x, index) for k, x in sm.S.items()},
            None if sm.A is None else {k: part_of(x, index) for k, x in sm.A.items()},
            part_of(sm.arm, index), part_of(sm.F, index), [part_of(d, index) for d in sm.margins],
            [tuple(part_of(x, index) for x in q) for q in sm.quadratic]) for sm in once]
        yield index, _combine(part, sums, gradient, bound, symmetric)


def chunked(grasp: Grasp, block, tail: tuple, dtype=float, gradient: bool = True, bound: bool = False,
            symmetric: bool = True) -> np.ndarray:
    """``block`` (an :class:`Assembly` of shape b -> array of shape (*b, *tail)) chunk by chunk, into one array."""
    out = np.empty(grasp.batch_shape + tail, dtype=dtype)
    for index, a in assembled(grasp, gradient, bound, symmetric):
        out[index] = block(a)
    return out


def hessian(grasp: Grasp) -> np.ndarray:
    """The Hessian H of eq (37) in epsilon: H^os (eq 24) or H^or (eq 29).

    Shape (..., 5, 5) when the objects slide on each other, (..., 4, 4) when
    they roll, in the order alpha_1 .. alpha_5 of eq (16) / (28); alpha_1,
    alpha_2, alpha_4, alpha_5 are lengths (m), alpha_3 an angle (rad).  It is
    returned whether or not the grasp is in equilibrium.  Where a sliding
    finger has k_y - kappa~ f_x = 0 exactly (the edge of condition 20) the
    Hessian is undefined and holds inf or nan.

    >>> from graspstab.paper import example_grasp
    >>> hessian(example_grasp(4, kappa_co=30.0)).shape
    (4, 4)
    """
    n = grasp.n_coordinates
    return chunked(grasp, lambda a: _leading(a.H), (n, n), gradient=False)


def gradient(grasp: Grasp) -> np.ndarray:
    """G of eq (37): the gradient of U(epsilon) at epsilon = 0, same order as :func:`hessian`.

    Units: N for alpha_1, alpha_2, alpha_4, alpha_5; N m for alpha_3.  G = 0
    is the equilibrium of the Appendix (condition 1).  Written about the
    contact point: W^fr f = f_x w_x + f_y w_t, and a sliding finger has
    f_y = 0, so W^fs f = f_x w_x; finite for flat contacts.

    >>> from graspstab.paper import example_grasp
    >>> bool(np.allclose(gradient(example_grasp(1, kappa_co=30.0)), 0.0))
    True
    """
    n = grasp.n_coordinates
    return chunked(grasp, lambda a: np.moveaxis(a.G, 0, -1), (n,))


# -- the paper's symbols, one finger, in the paper's form -------------------------------------
def _E_cf(obj: ObjectFrame) -> np.ndarray:
    """E_coi of eq (19), rows and columns first."""
    c, kappa, g = obj.co_c_co, np.asarray(obj.kappa_co, float), obj.gamma
    return _cf([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [c[..., 1], -c[..., 0], 1.0],  # [I_2 0; -[c x] 1]
                [0.0, 0.0, (1 + g) * kappa / 2], [0.0, 0.0, (1 - g) * kappa / 2]])


def E_co(obj: ObjectFrame) -> np.ndarray:
    """E_coi of eq (19) for object ``obj``, shape (..., 5, 3).

    E_coi^T alpha = [delta x_coi; delta zeta_coi], eq (6) to first order.
    """
    return _leading(_E_cf(obj))


def _W_cf(frame: FingerFrame, friction: bool) -> np.ndarray:
    """W^fs_ij = [I_2; [coi p_cij x]] coi R_cij of eq (19), or W^fr_ij of eq (23)."""
    R, p = frame.co_R_c, frame.co_p_c
    r00, r01, r10, r11 = R[..., 0, 0], R[..., 0, 1], R[..., 1, 0], R[..., 1, 1]
    px, py = p[..., 0], p[..., 1]
    last = [px * r10 - py * r00, px * r11 - py * r01]  # [p x] R
    if friction:
        last[1] = last[1] + 1.0 / frame.kappa_c  # + [(kappa_cij^{-1} u_1) x] = [0, 1/kappa_cij]
    return _cf([[r00, r01], [r10, r11], last])


def W_fs(frame: FingerFrame) -> np.ndarray:
    """W^fs_ij = [I_2; [coi p_cij x]] coi R_cij of eq (19), shape (..., 3, 2)."""
    return _leading(_W_cf(frame, friction=False))


def W_fr(frame: FingerFrame) -> np.ndarray:
    """W^fr_ij = W^fs_ij + [0_{2x2}; [(kappa_cij^{-1} u_1) x]] of eq (23), shape (..., 3, 2)."""
    return _leading(_W_cf(frame, friction=True))


def s_fs(frame: FingerFrame):
    """s^fs_aij = -(coi p_cij)^T coi f_ij and s^fs_bij = (coi c_coi)^T coi f_ij of eq (19)."""
    p, c, f = frame.co_p_c, frame.obj.co_c_co, frame.co_f
    s_a = -(p[..., 0] * f[..., 0] + p[..., 1] * f[..., 1])
    s_b = c[..., 0] * f[..., 0] + c[..., 1] * f[..., 1]
    return s_a, s_b


def s_fr(frame: FingerFrame):
    """s^fr_aij = s^fs_aij - kappa~ kappa_cij^{-2} f_x and s^fr_bij = s^fs_bij of eq (23)."""
    s_a, s_b = s_fs(frame)
    return s_a - frame.kappa_t / frame.kappa_c**2 * frame.f[..., 0], s_b


def sliding_margin(frame: FingerFrame) -> np.ndarray:
    """k_yij - kappa~_ij f_xij: condition (20) asks that it be positive (N/m)."""
    return frame.K[..., 1] - frame.kappa_t * frame.f[..., 0]


def K_fs(frame: FingerFrame) -> np.ndarray:
    """The diagonal of K^fs_ij of eq (19): [k_x, -kappa~ f_x k_y / (k_y - kappa~ f_x)], (..., 2)."""
    ky = frame.K[..., 1]
    with np.errstate(divide="ignore", invalid="ignore"):
        kfs = -frame.kappa_t * frame.f[..., 0] * ky / sliding_margin(frame)
    return np.stack([np.broadcast_to(frame.K[..., 0], kfs.shape), kfs], -1)


def printed_form(E, W, k, s_a, s_b, v_b=V_B) -> np.ndarray:
    """Eqs (18) and (22) as printed: s_a v_a v_a^T + s_b v_b v_b^T + (E W) diag(k) (E W)^T, (..., 5, 5).

    ``E`` is E_coi (..., 5, 3), ``W`` W^*_ij (..., 3, 2), ``k`` the diagonal of
    K^*_ij (..., 2), v_a = E [0, 0, 1]^T (eq 19).  The paper's form of one finger;
    :func:`H_fs`, :func:`H_fr` and the other readings of
    :mod:`graspstab.verification.checks` are this with their own pieces.
    """
    v_a = E[..., :, 2]
    EW = E @ W
    with np.errstate(invalid="ignore"):  # an infinite K^fs (edge of condition 20) gives nan
        H = np.einsum("...ik,...k,...jk->...ij", EW, k, EW)
        H = H + np.asarray(s_a)[..., None, None] * v_a[..., :, None] * v_a[..., None, :]
        return H + np.asarray(s_b)[..., None, None] * v_b[..., :, None] * v_b[..., None, :]


def H_fs(frame: FingerFrame) -> np.ndarray:
    """H^fs_ij of eq (18), (..., 5, 5): a fingertip that slides on the object, in the paper's form."""
    return printed_form(E_co(frame.obj), W_fs(frame), K_fs(frame), *s_fs(frame))


def H_fr(frame: FingerFrame) -> np.ndarray:
    """H^fr_ij of eq (22), (..., 5, 5): a fingertip that rolls on the object, in the paper's form."""
    return printed_form(E_co(frame.obj), W_fr(frame), frame.K, *s_fr(frame))


def _alone(frame: FingerFrame, friction: bool) -> Assembly:
    """The assembly of a grasp of this finger alone (with the given friction) on its object.

    Made of the checked grasp's own records, so not validated again: with friction dropped, a finger
    that carries a tangential force would not be a grasp (no equilibrium), yet its H^fs is defined.
    The other object, without fingers, adds nothing.
    """
    c = frame.obj.contact
    objects = [GraspedObject(c, ()), GraspedObject(c, ())]
    objects[frame.obj.index] = GraspedObject(c, (replace(frame.finger, friction=friction),))
    return assemble(Grasp._unchecked(tuple(objects), False, frame.kappa_c.shape))


def H_finger(frame: FingerFrame, friction: bool) -> np.ndarray:
    """H^fr_ij (friction) or H^fs_ij (no friction), (..., 5, 5), in the contact-point form.

    Equal to :func:`H_fr` / :func:`H_fs` (eqs 18, 22), and finite for a flat
    object face or a flat fingertip: the assembly of :func:`hessian` for a
    grasp of this finger alone.
    """
    H = _leading(_alone(frame, friction).H)
    return np.broadcast_to(H, frame.kappa_c.shape + (5, 5))


def w_fd(frame: FingerFrame) -> np.ndarray:
    """w^fd_ij of eq (26), shape (..., 3)."""
    w = W_fs(frame)[..., :, 1].copy()
    w[..., 2] += (1.0 / frame.kappa_c) * sliding_margin(frame) / frame.K[..., 1]
    return w


def H_fd(frame: FingerFrame) -> np.ndarray:
    """H^fd_ij = H^fr_ij - H^fs_ij of eq (25), (..., 5, 5): what friction at finger ij adds.

    It is (k_y^2 / (k_y - kappa~ f_x)) (E w^fd)(E w^fd)^T, positive
    semi-definite whenever condition (20) holds.
    """
    v = np.einsum("...ij,...j->...i", E_co(frame.obj), w_fd(frame))
    weight = frame.K[..., 1] ** 2 / sliding_margin(frame)
    return weight[..., None, None] * v[..., :, None] * v[..., None, :]


def H_fd_kind(frame: FingerFrame, rtol: float = 1e-9):
    """What H^fd_ij of eq (25) is, from its eigenvalues: (rank one and positive semi-definite, with a
    negative eigenvalue), each of the batch shape; "zero" is within ``rtol`` of the largest in size."""
    lam = np.linalg.eigvalsh(H_fd(frame))
    size = np.max(np.abs(lam), axis=-1, keepdims=True)
    zero = np.abs(lam) <= rtol * size
    rank_one = np.all(zero[..., :-1], axis=-1) & (lam[..., -1] > 0)
    return rank_one, lam[..., 0] < -rtol * size[..., 0]


from .args import check_module  # noqa: E402 - after the definitions it wraps

check_module(globals())
