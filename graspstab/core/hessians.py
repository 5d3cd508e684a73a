"""The paper's Hessians, one finger at a time, in the paper's form: eqs (16)-(30) and (37).

The functions named after the paper's symbols (:func:`E_co`, :func:`W_fs`,
:func:`W_fr`, :func:`K_fs`, :func:`s_fs`, :func:`s_fr`, :func:`H_fs`,
:func:`H_fr`, :func:`w_fd`, :func:`H_fd`) return those matrices for one finger
(batch on the leading axes), as printed, so that each line can be read next to
the equation it states.  Eqs (18) and (22) share one shape (:func:`printed_form`):
with v_a = E_coi [0,0,1]^T,

    H^*_ij = E_coi M^*_ij E_coi^T + s_bij v_b v_b^T,
    M^*_ij = W^*_ij K^*_ij (W^*_ij)^T + s^*_aij [0,0,1]^T [0,0,1],

where * is "fs" (sliding fingertip: W^fs, K^fs, s^fs_a of eq 19) or "fr"
(rolling fingertip: W^fr, K_ij, s^fr_a of eq 23), and the whole grasp is the
sum of eq (24), or eq (29) with :data:`A`.  The symbols and the frame
prefixes (``co_p_c`` is coi p_cij) are those of :doc:`/book/notation`.

The entries of a 5 x 5 Hessian are in N/m, N or N m, by the pair of
parameters: alpha_1, alpha_2, alpha_4, alpha_5 are lengths (m), alpha_3
an angle (rad).

**These functions are not the verdict's.**  :func:`~graspstab.core.assembly.hessian`,
:func:`~graspstab.core.assembly.gradient` and the verdict of :mod:`graspstab.core.stability` run the engine of
:mod:`graspstab.core.assembly`: the same sum, written as named terms of
E_coi M E_coi^T about each contact point (finite for flat contacts, without
the cancellation of a far centre of curvature).  ``hessian``, ``gradient``,
``assemble``, ``assembled``, ``chunked``, ``Assembly`` and ``CHUNK`` are
re-exported here from there.  tests/test_assembly.py holds the two to each
other on random grasps; tests/test_closed_forms.py holds both to the brute
force.  A formula corrected here changes what the book prints in the paper's
form; a formula corrected in :mod:`graspstab.core.assembly` changes the verdict.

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

import numpy as np

# the engine, defined in graspstab.core.assembly, re-exported here where it was first (outside code imports it so)
from .assembly import CHUNK, Assembly, _leading, assemble, assembled, chunked, gradient, hessian  # noqa: F401
from .frames import FingerFrame, ObjectFrame
from .model import Grasp, GraspedObject

#: v_b = [0, 0, 1, 0, 0]^T of eq (19).
V_B = np.array([0.0, 0.0, 1.0, 0.0, 0.0])
#: The matrix A of eq (30); with alpha_5 = -alpha_4 (eq 27), alpha = A^T epsilon^or.
A = np.array([
    [1.0, 0.0, 0.0, 0.0, 0.0],
    [0.0, 1.0, 0.0, 0.0, 0.0],
    [0.0, 0.0, 1.0, 0.0, 0.0],
    [0.0, 0.0, 0.0, 1.0, -1.0],
])


# -- small matrices with the batch last ("component first") ----------------------------
def _cf(rows) -> np.ndarray:
    """A (r, c, *batch) array from nested lists of numbers and batch arrays."""
    shape = np.broadcast_shapes(*[np.shape(x) for row in rows for x in row])
    out = np.empty((len(rows), len(rows[0])) + shape)
    for a, row in enumerate(rows):
        for b, x in enumerate(row):
            out[a, b] = x
    return out


# -- the paper's symbols, one finger, in the paper's form -------------------------------------
def _E_cf(obj: ObjectFrame) -> np.ndarray:
    """E_coi of eq (19), rows and columns first."""
    c, kappa, g = obj.co_c_co, np.asarray(obj.kappa_co, float), obj.gamma
    return _cf([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [c[..., 1], -c[..., 0], 1.0],  # [I_2 0; -[c x] 1]
                [0.0, 0.0, (1 + g) * kappa / 2], [0.0, 0.0, (1 - g) * kappa / 2]])


def E_co(obj: ObjectFrame) -> np.ndarray:
    """E_coi of eq (19) for object ``obj``, shape (..., 5, 3).

    E_coi^T alpha = [delta x_coi; delta zeta_coi], eq (6) to first order.

    Parameters
    ----------
    obj : ObjectFrame
        Object i's frame (:func:`~graspstab.core.frames.object_frame`),
        batch shape ``(...)``.

    Returns
    -------
    numpy.ndarray
        Shape ``(..., 5, 3)``: rows alpha_1 .. alpha_5, columns the
        translation (m) and the turn (rad) of Sigma_coi; entries
        unit-free, in m (row 3, the lever -[coi c_coi x]) and in 1/m
        (the arcs, rows 4 and 5).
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
    """W^fs_ij = [I_2; [coi p_cij x]] coi R_cij of eq (19).

    It maps a force in Sigma_cij to the force and the moment about the
    origin of Sigma_coi of that force acting at coi p_cij.

    Parameters
    ----------
    frame : FingerFrame
        Finger j on object i (:func:`~graspstab.core.frames.finger_frame`),
        batch shape ``(...)``.

    Returns
    -------
    numpy.ndarray
        Shape ``(..., 3, 2)``; rows 1-2 unit-free, row 3 in m (N ->
        N m).  Infinite where the object is flat at the finger.
    """
    return _leading(_W_cf(frame, friction=False))


def W_fr(frame: FingerFrame) -> np.ndarray:
    """W^fr_ij = W^fs_ij + [0_{2x2}; [(kappa_cij^{-1} u_1) x]] of eq (23).

    The same map as :func:`W_fs` for a force acting at the contact
    point, kappa_cij^{-1} from the centre of curvature.

    Parameters
    ----------
    frame : FingerFrame
        Finger j on object i (:func:`~graspstab.core.frames.finger_frame`),
        batch shape ``(...)``.

    Returns
    -------
    numpy.ndarray
        Shape ``(..., 3, 2)``; rows 1-2 unit-free, row 3 in m.
        Infinite where the object is flat at the finger.
    """
    return _leading(_W_cf(frame, friction=True))


def s_fs(frame: FingerFrame):
    """s^fs_aij = -(coi p_cij)^T coi f_ij and s^fs_bij = (coi c_coi)^T coi f_ij of eq (19).

    Parameters
    ----------
    frame : FingerFrame
        Finger j on object i (:func:`~graspstab.core.frames.finger_frame`),
        batch shape ``(...)``.

    Returns
    -------
    tuple of numpy.ndarray
        ``(s_a, s_b)``, each of shape ``(...)``, N m.
    """
    p, c, f = frame.co_p_c, frame.obj.co_c_co, frame.co_f
    s_a = -(p[..., 0] * f[..., 0] + p[..., 1] * f[..., 1])
    s_b = c[..., 0] * f[..., 0] + c[..., 1] * f[..., 1]
    return s_a, s_b


def s_fr(frame: FingerFrame):
    """s^fr_aij = s^fs_aij - kappa~ kappa_cij^{-2} f_x and s^fr_bij = s^fs_bij of eq (23).

    Parameters
    ----------
    frame : FingerFrame
        Finger j on object i (:func:`~graspstab.core.frames.finger_frame`),
        batch shape ``(...)``.

    Returns
    -------
    tuple of numpy.ndarray
        ``(s_a, s_b)``, each of shape ``(...)``, N m.
    """
    s_a, s_b = s_fs(frame)
    return s_a - frame.kappa_t / frame.kappa_c**2 * frame.f[..., 0], s_b


def sliding_margin(frame: FingerFrame) -> np.ndarray:
    """k_yij - kappa~_ij f_xij: condition (20) asks that it be positive.

    The paper's form, from the frames; the verdict takes the same number
    from :func:`graspstab.core.assembly.condition_20`.

    Parameters
    ----------
    frame : FingerFrame
        Finger j on object i (:func:`~graspstab.core.frames.finger_frame`),
        batch shape ``(...)``.

    Returns
    -------
    numpy.ndarray
        Shape ``(...)``, N/m.
    """
    return frame.K[..., 1] - frame.kappa_t * frame.f[..., 0]


def K_fs(frame: FingerFrame) -> np.ndarray:
    """The diagonal of K^fs_ij of eq (19): [k_x, -kappa~ f_x k_y / (k_y - kappa~ f_x)].

    Parameters
    ----------
    frame : FingerFrame
        Finger j on object i (:func:`~graspstab.core.frames.finger_frame`),
        batch shape ``(...)``.

    Returns
    -------
    numpy.ndarray
        Shape ``(..., 2)``, N/m; the second entry is inf or nan where
        k_y - kappa~ f_x = 0 (the edge of condition 20).
    """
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

    Parameters
    ----------
    E : numpy.ndarray
        E_coi, shape ``(..., 5, 3)`` (:func:`E_co`).
    W : numpy.ndarray
        W^*_ij, shape ``(..., 3, 2)`` (:func:`W_fs`, :func:`W_fr`).
    k : numpy.ndarray
        The diagonal of K^*_ij, shape ``(..., 2)``, N/m.
    s_a, s_b : float or numpy.ndarray
        s^*_aij and s^*_bij, shape ``(...)``, N m.
    v_b : numpy.ndarray
        v_b of eq (19), shape ``(5,)`` (:data:`V_B`).

    Returns
    -------
    numpy.ndarray
        Shape ``(..., 5, 5)``: entries in N/m, N or N m, by the pair
        of parameters (alpha_3 in rad, the others in m).
    """
    v_a = E[..., :, 2]
    EW = E @ W
    with np.errstate(invalid="ignore"):  # an infinite K^fs (edge of condition 20) gives nan
        H = np.einsum("...ik,...k,...jk->...ij", EW, k, EW)
        H = H + np.asarray(s_a)[..., None, None] * v_a[..., :, None] * v_a[..., None, :]
        return H + np.asarray(s_b)[..., None, None] * v_b[..., :, None] * v_b[..., None, :]


def H_fs(frame: FingerFrame) -> np.ndarray:
    """H^fs_ij of eq (18): a fingertip that slides on the object, in the paper's form.

    Parameters
    ----------
    frame : FingerFrame
        Finger j on object i (:func:`~graspstab.core.frames.finger_frame`),
        batch shape ``(...)``.

    Returns
    -------
    numpy.ndarray
        Shape ``(..., 5, 5)``, N/m, N and N m (module docstring); not
        finite where the object is flat at the finger (kappa_cij = 0;
        :func:`H_finger` is) or at the edge of condition (20).
    """
    return printed_form(E_co(frame.obj), W_fs(frame), K_fs(frame), *s_fs(frame))


def H_fr(frame: FingerFrame) -> np.ndarray:
    """H^fr_ij of eq (22): a fingertip that rolls on the object, in the paper's form.

    Parameters
    ----------
    frame : FingerFrame
        Finger j on object i (:func:`~graspstab.core.frames.finger_frame`),
        batch shape ``(...)``.

    Returns
    -------
    numpy.ndarray
        Shape ``(..., 5, 5)``, N/m, N and N m (module docstring); not
        finite where the object is flat at the finger (kappa_cij = 0;
        :func:`H_finger` is).
    """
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
    object face or a flat fingertip: the assembly of :func:`~graspstab.core.assembly.hessian` for a
    grasp of this finger alone.

    Parameters
    ----------
    frame : FingerFrame
        Finger j on object i (:func:`~graspstab.core.frames.finger_frame`),
        batch shape ``(...)``.
    friction : bool
        True: the rolling H^fr_ij; False: the sliding H^fs_ij (the
        finger's own ``friction`` is not read).

    Returns
    -------
    numpy.ndarray
        Shape ``(..., 5, 5)``, N/m, N and N m (module docstring).
    """
    H = _leading(_alone(frame, friction).H)
    return np.broadcast_to(H, frame.kappa_c.shape + (5, 5))


def w_fd(frame: FingerFrame) -> np.ndarray:
    """w^fd_ij of eq (26).

    The second column of W^fs_ij plus kappa_cij^{-1} (k_y - kappa~ f_x)
    / k_y in its last entry.

    Parameters
    ----------
    frame : FingerFrame
        Finger j on object i (:func:`~graspstab.core.frames.finger_frame`),
        batch shape ``(...)``.

    Returns
    -------
    numpy.ndarray
        Shape ``(..., 3)``: two unit-free entries, the last in m.
    """
    w = W_fs(frame)[..., :, 1].copy()
    w[..., 2] += (1.0 / frame.kappa_c) * sliding_margin(frame) / frame.K[..., 1]
    return w


def H_fd(frame: FingerFrame) -> np.ndarray:
    """H^fd_ij = H^fr_ij - H^fs_ij of eq (25), (..., 5, 5): what friction at finger ij adds.

    It is (k_y^2 / (k_y - kappa~ f_x)) (E w^fd)(E w^fd)^T, positive
    semi-definite whenever condition (20) holds.

    Parameters
    ----------
    frame : FingerFrame
        Finger j on object i (:func:`~graspstab.core.frames.finger_frame`),
        batch shape ``(...)``.

    Returns
    -------
    numpy.ndarray
        Shape ``(..., 5, 5)``, N/m, N and N m (module docstring).
    """
    v = np.einsum("...ij,...j->...i", E_co(frame.obj), w_fd(frame))
    weight = frame.K[..., 1] ** 2 / sliding_margin(frame)
    return weight[..., None, None] * v[..., :, None] * v[..., None, :]


def H_fd_kind(frame: FingerFrame, rtol: float = 1e-9):
    """What H^fd_ij of eq (25) is, from its eigenvalues (:func:`H_fd`).

    Parameters
    ----------
    frame : FingerFrame
        Finger j on object i (:func:`~graspstab.core.frames.finger_frame`),
        batch shape ``(...)``.
    rtol : float
        An eigenvalue within ``rtol`` times the largest in size counts
        as zero.

    Returns
    -------
    tuple of numpy.ndarray
        ``(rank_one, negative)``, bool, each of shape ``(...)``:
        rank one and positive semi-definite (four zero eigenvalues
        and a positive one), and having a negative eigenvalue.
    """
    lam = np.linalg.eigvalsh(H_fd(frame))
    size = np.max(np.abs(lam), axis=-1, keepdims=True)
    zero = np.abs(lam) <= rtol * size
    rank_one = np.all(zero[..., :-1], axis=-1) & (lam[..., -1] > 0)
    return rank_one, lam[..., 0] < -rtol * size[..., 0]


from .args import check_module  # noqa: E402 - after the definitions it wraps

check_module(globals())
