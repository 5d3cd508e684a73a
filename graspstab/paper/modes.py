"""What motion each eigenvalue of the example belongs to: its eigenvector read as named motions of the objects.

The coordinates of eq (16) are motions of the pair of objects with names of their own: alpha_1 shifts
both objects together along the line through their centres (the *sideways shift*, along the contact
normal), alpha_2 shifts them together along their common tangent (the *vertical shift*), alpha_3 turns
them together about their contact point (the *common turn*), and of the arcs alpha_4, alpha_5 the
combination alpha_5 = -alpha_4 is *rolling* on each other (eq 27) and alpha_5 = alpha_4 *sliding* on
each other.  An eigenvector is a mix of these; how much of each it holds is measured by the kinetic
energy each part alone would have (:func:`graspstab.paper.example.kinetic_metric`), so that a turn
and a shift are compared in one unit and the reading does not depend on the coordinates' units.
The coordinates alpha and epsilon are those of :doc:`/book/notation`.
"""

from __future__ import annotations

import numpy as np

from ..errors import UsageError, describe

#: The named motions, in the order of the coordinates they come from.
MOTIONS = ("sideways shift", "vertical shift", "common turn", "rolling", "sliding")
#: A motion is named in a mode when it holds at least this share of it.
NAMED_SHARE = 0.3


def basis(n: int) -> np.ndarray:
    """The named motions as columns in the coordinates epsilon (n = 5: eq 16; n = 4: eq 28, no sliding).

    Parameters
    ----------
    n : int
        The number of coordinates, 5 or 4.

    Returns
    -------
    numpy.ndarray
        Shape ``(n, n)``, column k the motion ``MOTIONS[k]`` (unit
        steps of the coordinates: m, but rad for the common turn).

    Raises
    ------
    UsageError
        When n is neither 4 nor 5.
    """
    if n == 5:
        return np.array([[1.0, 0, 0, 0, 0], [0, 1, 0, 0, 0], [0, 0, 1, 0, 0],
                         [0, 0, 0, 1, -1], [0, 0, 0, 1, 1]]).T
    if n == 4:
        return np.eye(4)  # alpha_4 of eq (28) is rolling: alpha = A^T eps puts alpha_5 = -alpha_4
    raise UsageError("n", f"must be 4 or 5, the number of coordinates (got {describe(n)})")


def motion_shares(vectors: np.ndarray, metric: np.ndarray) -> np.ndarray:
    """How much of each named motion each mode holds: shares summing to 1.

    Each mode is written in the named motions, v = sum_k c_k b_k, and part
    k weighs c_k^2 b_k^T M b_k (a kinetic energy, so unit-free shares).

    Parameters
    ----------
    vectors : numpy.ndarray
        m modes as columns, shape ``(..., n, m)``, in epsilon (m, rad).
    metric : numpy.ndarray
        The kinetic metric M, shape ``(..., n, n)``, kg, kg m, kg m^2
        (:func:`graspstab.paper.example.kinetic_metric`).

    Returns
    -------
    numpy.ndarray
        Shape ``(..., n, m)``: the share of motion k in mode m, each
        column summing to 1.
    """
    v = np.asarray(vectors, float)
    n = v.shape[-2]
    B = basis(n)
    c = np.linalg.solve(B, v)  # (..., n, m): the modes in the named motions
    size = np.einsum("ik,...ij,jk->...k", B, np.asarray(metric, float), B)  # (..., n): b_k^T M b_k
    part = c * c * size[..., :, None]
    return part / np.sum(part, axis=-2, keepdims=True)


def mode_name(shares: np.ndarray) -> str:
    """The motions holding at least :data:`NAMED_SHARE` of one mode, joined by ' + '.

    Parameters
    ----------
    shares : numpy.ndarray
        One mode's shares, shape ``(n,)`` (a column of
        :func:`motion_shares`).

    Returns
    -------
    str
        Such as ``'common turn + sliding'``; empty when no motion holds
        that share.
    """
    return " + ".join(MOTIONS[k] for k in range(len(shares)) if shares[k] >= NAMED_SHARE)


def branch_name(shares: np.ndarray) -> str:
    """A branch's name from its shares along a sweep.

    Parameters
    ----------
    shares : numpy.ndarray
        Shape ``(N, n)``: the branch's shares at N samples (at least the
        first and the last).

    Returns
    -------
    str
        :func:`mode_name` at the first sample, and at the last when it
        differs (``'common turn, then sliding'``).
    """
    first, last = mode_name(shares[0]), mode_name(shares[-1])
    return first if first == last else f"{first}, then {last}"


from ..core.args import check_module  # noqa: E402 - after the definitions it wraps

check_module(globals())
