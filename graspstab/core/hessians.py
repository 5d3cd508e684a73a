"""Closed-form Hessians and gradient: eqs (16)-(30) and (37).

Eqs (18) and (22) share one shape.  With v_a = E_coi [0,0,1]^T,

    H^*_ij = E_coi M^*_ij E_coi^T + s_bij v_b v_b^T,
    M^*_ij = W^*_ij K^*_ij (W^*_ij)^T + s^*_aij [0,0,1]^T [0,0,1],

where * is "fs" (sliding fingertip: W^fs, K^fs, s^fs_a of eq 19) or "fr"
(rolling fingertip: W^fr, K_ij, s^fr_a of eq 23).  E_coi belongs to the
object, not to the finger, so the whole grasp is

    H^os = sum_i E_coi (sum_j M^*_ij) E_coi^T + (sum_ij s_bij) v_b v_b^T   (24)

and H^or of eq (29) is the same with A E_coi in place of E_coi.  The
functions named after the paper's symbols return those matrices (batch on
the leading axes).  Internally the small matrices are held with their rows
and columns *first* and the batch last (``_cf`` below), so that every
operation runs over contiguous arrays; :func:`hessian` assembles a large
batch in chunks that fit in the processor's cache.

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

import numpy as np

from .frames import FingerFrame, ObjectFrame, grasp_frames
from .model import Grasp

#: v_b = [0, 0, 1, 0, 0]^T of eq (19).
V_B = np.array([0.0, 0.0, 1.0, 0.0, 0.0])
#: The matrix A of eq (30); with alpha_5 = -alpha_4 (eq 27), alpha = A^T epsilon^or.
A = np.array([
    [1.0, 0.0, 0.0, 0.0, 0.0],
    [0.0, 1.0, 0.0, 0.0, 0.0],
    [0.0, 0.0, 1.0, 0.0, 0.0],
    [0.0, 0.0, 0.0, 1.0, -1.0],
])
#: Grasps assembled at a time by hessian() and eigenvalues().
CHUNK = 16384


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


def _sandwich(E: np.ndarray, M: np.ndarray) -> np.ndarray:
    """E M E^T for an E of the form of eq (19), (n, 3, *b), and a symmetric (3, 3, *b) M.

    E_coi (and A E_coi) has rows [1 0 0], [0 1 0], [e_0 e_1 1] and then only
    multiples t_k of [0 0 1]; the product is written out for that form, from
    the upper triangle of M, which keeps a batch of grasps cheap and makes the
    result symmetric to the last bit.
    """
    n, e0, e1, tail = E.shape[0], E[2, 0], E[2, 1], E[3:, 2]
    m00, m01, m02, m11, m12, m22 = M[0, 0], M[0, 1], M[0, 2], M[1, 1], M[1, 2], M[2, 2]
    h02 = e0 * m00 + e1 * m01 + m02  # row 0 of M against row 2 of E
    h12 = e0 * m01 + e1 * m11 + m12
    q = e0 * m02 + e1 * m12 + m22  # row 2 of E M, last column
    H = np.empty((n, n) + np.broadcast_shapes(M.shape[2:], E.shape[2:]))
    H[0, 0], H[0, 1], H[1, 0], H[1, 1] = m00, m01, m01, m11
    H[0, 2] = H[2, 0] = h02
    H[1, 2] = H[2, 1] = h12
    H[2, 2] = e0 * h02 + e1 * h12 + q
    for k in range(n - 3):
        t = tail[k]
        H[0, 3 + k] = H[3 + k, 0] = m02 * t
        H[1, 3 + k] = H[3 + k, 1] = m12 * t
        H[2, 3 + k] = H[3 + k, 2] = q * t
        for j in range(k, n - 3):
            H[3 + k, 3 + j] = H[3 + j, 3 + k] = m22 * t * tail[j]
    return H


def _E_cf(obj: ObjectFrame, rolling_objects: bool = False) -> np.ndarray:
    """E_coi of eq (19) (or A E_coi when the objects roll, eq 29), rows and columns first."""
    c, kappa, g = obj.co_c_co, np.asarray(obj.kappa_co, float), obj.gamma
    rows = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [c[..., 1], -c[..., 0], 1.0]]  # [I_2 0; -[c x] 1]
    if rolling_objects:  # A E_coi: the last row is row 4 minus row 5 of E_coi
        rows.append([0.0, 0.0, g * kappa])
    else:
        rows += [[0.0, 0.0, (1 + g) * kappa / 2], [0.0, 0.0, (1 - g) * kappa / 2]]
    return _cf(rows)


def _W_cf(frame: FingerFrame, friction: bool) -> np.ndarray:
    """W^fs_ij = [I_2; [coi p_cij x]] coi R_cij of eq (19), or W^fr_ij of eq (23)."""
    R, p = frame.co_R_c, frame.co_p_c
    r00, r01, r10, r11 = R[..., 0, 0], R[..., 0, 1], R[..., 1, 0], R[..., 1, 1]
    px, py = p[..., 0], p[..., 1]
    last = [px * r10 - py * r00, px * r11 - py * r01]  # [p x] R
    if friction:
        last[1] = last[1] + 1.0 / frame.kappa_c  # + [(kappa_cij^{-1} u_1) x] = [0, 1/kappa_cij]
    return _cf([[r00, r01], [r10, r11], last])


def _cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]


def _W_contact_cf(frame: FingerFrame) -> np.ndarray:
    """[w_x, w_t]: W^fs_ij written about the contact point, rows and columns first, (3, 2, *b).

    w_x = [n; c x n] is the first column of W^fs (eq 19) and of W^fr (eq 23);
    w_t = [t; c x t] is the second column of W^fr, and W^fs's second column is
    w_t - kappa_cij^{-1} e_3.  c, n, t: the contact point, normal and tangent in Sigma_coi.
    """
    c, n, t = frame.co_c_c, frame.co_R_c[..., :, 0], frame.co_R_c[..., :, 1]
    return _cf([[n[..., 0], t[..., 0]], [n[..., 1], t[..., 1]], [_cross(c, n), _cross(c, t)]])


def _M_contact_cf(frame: FingerFrame, friction: bool):
    """M^*_ij of eq (18) or (22) rearranged about the contact point (3, 3, *b), and s_bij.

    Finite for a flat object face (kappa_cij = 0) or a flat fingertip
    (kappa_fij = 0), and free of cancellation when either is nearly flat.
    """
    W = _W_contact_cf(frame)
    wx, wt = W[:, 0], W[:, 1]
    fx, kx, ky = frame.f[..., 0], frame.K[..., 0], frame.K[..., 1]
    c, cco, f = frame.co_c_c, frame.obj.co_c_co, frame.co_f
    c_dot_f = c[..., 0] * f[..., 0] + c[..., 1] * f[..., 1]
    s_b = cco[..., 0] * f[..., 0] + cco[..., 1] * f[..., 1]
    with np.errstate(divide="ignore", invalid="ignore"):  # D = 0: the edge of condition (20) gives inf/nan
        if friction:
            M = (kx * wx)[:, None] * wx[None, :] + (ky * wt)[:, None] * wt[None, :]
            M[2, 2] = M[2, 2] + fx / frame.kappa_sum - c_dot_f
        else:
            lam = frame.kappa_f / frame.kappa_sum
            D = ky - frame.kappa_t * fx
            K = -frame.kappa_t * fx * ky / D
            M = (kx * wx)[:, None] * wx[None, :] + (K * wt)[:, None] * wt[None, :]
            cross_term = lam * fx * ky / D  # = -K / kappa_c, finite as kappa_c -> 0
            M[2, :] = M[2, :] + cross_term * wt
            M[:, 2] = M[:, 2] + cross_term * wt
            M[2, 2] = M[2, 2] + fx * (ky / frame.kappa_sum - lam * fx) / D - c_dot_f
    return M, s_b


def _M_cf(frame: FingerFrame, friction: bool):
    """M^*_ij = W K W^T + s_a e_3 e_3^T (3, 3, *b) in the paper's form (eqs 19, 23), and s_bij."""
    W = _W_cf(frame, friction)
    s_a, s_b = s_fr(frame) if friction else s_fs(frame)
    k = frame.K if friction else K_fs(frame)
    with np.errstate(invalid="ignore"):  # an infinite K^fs (edge of condition 20) gives nan
        M = (W[:, 0] * k[..., 0])[:, None] * W[None, :, 0] + (W[:, 1] * k[..., 1])[:, None] * W[None, :, 1]
    M[2, 2] = M[2, 2] + s_a
    return M, s_b


# -- the paper's symbols, one finger ------------------------------------------------------
def E_co(obj: ObjectFrame) -> np.ndarray:
    """E_coi of eq (19) for object ``obj``, shape (..., 5, 3): E_coi^T alpha = [delta x_coi; delta zeta_coi] (eq 6,
    linear)."""
    return _leading(_E_cf(obj))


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


def sliding_denominator(frame: FingerFrame) -> np.ndarray:
    """k_yij - kappa~_ij f_xij: condition (20) asks that it be positive."""
    return frame.K[..., 1] - frame.kappa_t * frame.f[..., 0]


def K_fs(frame: FingerFrame) -> np.ndarray:
    """The diagonal of K^fs_ij of eq (19): [k_x, -kappa~ f_x k_y / (k_y - kappa~ f_x)], (..., 2)."""
    ky = frame.K[..., 1]
    with np.errstate(divide="ignore", invalid="ignore"):
        kfs = -frame.kappa_t * frame.f[..., 0] * ky / sliding_denominator(frame)
    return np.stack([np.broadcast_to(frame.K[..., 0], kfs.shape), kfs], -1)


def _finger_hessian(frame: FingerFrame, friction: bool) -> np.ndarray:
    M, s_b = _M_cf(frame, friction)
    with np.errstate(invalid="ignore"):
        H = _sandwich(_E_cf(frame.obj), M)
    H[2, 2] = H[2, 2] + s_b  # s_b v_b v_b^T
    return _leading(H)


def H_finger(frame: FingerFrame, friction: bool) -> np.ndarray:
    """H^fr_ij (friction) or H^fs_ij (no friction), (..., 5, 5), in the contact-point form.

    Equal to :func:`H_fr` / :func:`H_fs` (eqs 18, 22), and finite for a flat
    object face or a flat fingertip; this is what :func:`hessian` sums.
    """
    M, s_b = _M_contact_cf(frame, friction)
    with np.errstate(invalid="ignore"):
        H = _sandwich(_E_cf(frame.obj), M)
    H[2, 2] = H[2, 2] + s_b
    return _leading(H)


def H_fs(frame: FingerFrame) -> np.ndarray:
    """H^fs_ij of eq (18), (..., 5, 5): a fingertip that slides on the object."""
    return _finger_hessian(frame, friction=False)


def H_fr(frame: FingerFrame) -> np.ndarray:
    """H^fr_ij of eq (22), (..., 5, 5): a fingertip that rolls on the object."""
    return _finger_hessian(frame, friction=True)


def w_fd(frame: FingerFrame) -> np.ndarray:
    """w^fd_ij of eq (26), shape (..., 3)."""
    w = W_fs(frame)[..., :, 1].copy()
    w[..., 2] += (1.0 / frame.kappa_c) * sliding_denominator(frame) / frame.K[..., 1]
    return w


def H_fd(frame: FingerFrame) -> np.ndarray:
    """H^fd_ij = H^fr_ij - H^fs_ij of eq (25), (..., 5, 5): what friction at finger ij adds.

    It is (k_y^2 / (k_y - kappa~ f_x)) (E w^fd)(E w^fd)^T, positive
    semi-definite whenever condition (20) holds.
    """
    v = np.einsum("...ij,...j->...i", E_co(frame.obj), w_fd(frame))
    weight = frame.K[..., 1] ** 2 / sliding_denominator(frame)
    return weight[..., None, None] * v[..., :, None] * v[..., None, :]


def finger_gradient(frame: FingerFrame, friction: bool) -> np.ndarray:
    """Finger ij's part of G in eq (37): E_coi W^*_ij f_ij, shape (..., 5).

    Written about the contact point: W^fr f = f_x w_x + f_y w_t, and a sliding
    finger has f_y = 0, so W^fs f = f_x w_x; finite for flat contacts.
    """
    W = _leading(_W_contact_cf(frame))
    f = frame.f if friction else frame.f * np.array([1.0, 0.0])
    return np.einsum("...ij,...jk,...k->...i", E_co(frame.obj), W, f)


# -- the whole grasp ------------------------------------------------------------------------
def _grasp_hessian_cf(grasp: Grasp) -> np.ndarray:
    """Eq (24) or (29) for a (small) batch, rows and columns first: (n, n, *batch)."""
    n = grasp.n_coordinates
    H = np.zeros((n, n) + grasp.batch_shape)
    s_b = 0.0
    frames = grasp_frames(grasp)
    with np.errstate(invalid="ignore"):  # nan where condition (20) is at its edge
        for obj in frames.objects:
            M = 0.0
            for frame, (_, _, finger) in zip(frames.fingers, grasp.fingers, strict=True):
                if frame.obj is obj:
                    M_ij, s_bij = _M_contact_cf(frame, finger.friction)
                    M, s_b = M + M_ij, s_b + s_bij
            if not np.isscalar(M):  # an object with no finger adds nothing
                H += _sandwich(_E_cf(obj, grasp.object_friction), M)
    H[2, 2] += s_b  # (sum s_b) v_b v_b^T; A v_b = v_b's first four entries
    return H


def _assemble(grasp: Grasp, block, tail) -> np.ndarray:
    """Apply ``block`` (sub-grasp -> (*b, *tail)) chunk by chunk into one output array."""
    out = np.empty(grasp.batch_shape + tail)
    for index, part in grasp.chunks(CHUNK):
        out[index] = block(part)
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
    return _assemble(grasp, lambda g: _leading(_grasp_hessian_cf(g)), (n, n))


def H_os(grasp: Grasp) -> np.ndarray:
    """H^os = sum_ij H^*_ij of eq (24), (..., 5, 5): the objects slide on each other."""
    return hessian(Grasp(grasp.objects, object_friction=False))


def H_or(grasp: Grasp) -> np.ndarray:
    """H^or = A (sum_ij H^*_ij) A^T of eq (29), (..., 4, 4): the objects roll on each other."""
    return hessian(Grasp(grasp.objects, object_friction=True))


def eigenvalues_of_hessian(grasp: Grasp) -> np.ndarray:
    """Eigenvalues of :func:`hessian`, ascending, assembled and solved chunk by chunk."""
    n = grasp.n_coordinates
    return _assemble(grasp, lambda g: np.linalg.eigvalsh(_leading(_grasp_hessian_cf(g))), (n,))


def gradient(grasp: Grasp) -> np.ndarray:
    """G of eq (37): the gradient of U(epsilon) at epsilon = 0, same order as :func:`hessian`.

    Units: N for alpha_1, alpha_2, alpha_4, alpha_5; N m for alpha_3.  G = 0
    is the equilibrium of the Appendix (condition 1).

    >>> from graspstab.paper import example_grasp
    >>> bool(np.allclose(gradient(example_grasp(1, kappa_co=30.0)), 0.0))
    True
    """
    G = np.zeros(grasp.batch_shape + (5,))
    for frame, (_, _, f) in zip(grasp_frames(grasp).fingers, grasp.fingers, strict=True):
        G = G + finger_gradient(frame, f.friction)
    return G @ A.T if grasp.object_friction else G
