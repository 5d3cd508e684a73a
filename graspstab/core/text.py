"""Numbers as text at a fixed, stated precision, the same on every machine.

The verdict's reasons, the command line and the book print every number
through these functions, so that nbval compares what a reader sees.  Rounding noise (an entry below 1e-10
of the largest one, say 3e-16 where the exact value is 0) prints as 0, so
that a different processor, whose last bits differ, prints the same text.
"""

from __future__ import annotations

import numpy as np

#: Entries smaller than this fraction of the largest one are rounding noise.
NOISE = 1e-10
#: The same for eigenvectors, whose small entries carry the eigenvalue problem's own error.
VECTOR_NOISE = 1e-6


def clean(x, scale=None, noise: float = NOISE) -> np.ndarray:
    """x with rounding noise (``abs(x) <= noise * scale``) set to 0.

    Parameters
    ----------
    x : array_like
        Real numbers of any shape, in any one unit.
    scale : float or None
        The size noise is measured against, in x's unit; None: the
        largest ``abs(x)`` (0 for an empty x).
    noise : float
        The fraction of ``scale`` at or below which an entry is noise.

    Returns
    -------
    numpy.ndarray
        A float copy of x, same shape, noise set to 0 and no negative
        zeros.
    """
    x = np.array(x, dtype=float)
    if scale is None:
        scale = np.max(np.abs(x)) if x.size else 0.0
    x[np.abs(x) <= noise * scale] = 0.0
    return x + 0.0  # no negative zeros


def number(x: float, digits: int = 6, scale=None) -> str:
    """x to ``digits`` significant digits, e.g. '1.25236'.

    Parameters
    ----------
    x : float
        The number, in any unit.
    digits : int
        Significant digits (``%g`` format: trailing zeros dropped).
    scale : float or None
        When given, x prints as 0 if ``abs(x) <= NOISE * scale``
        (:func:`clean`); None: x as it is.

    Returns
    -------
    str

    Examples
    --------
    >>> number(1.2523589, 4), number(-3e-17, scale=1.0)
    ('1.252', '0')
    """
    if scale is not None:
        x = float(clean([x], scale)[0])
    return f"{float(x) + 0.0:.{digits}g}"


def vector(v, digits: int = 4, scale=None, noise: float = NOISE) -> str:
    """A vector in scientific notation with ``digits`` decimals, noise printed as 0.

    Parameters
    ----------
    v : array_like
        Shape (n,), real, in any one unit.
    digits : int
        Decimals of each mantissa.
    scale : float or None
        As for :func:`clean` (None: the largest ``abs(v)``).
    noise : float
        As for :func:`clean`.

    Returns
    -------
    str
        One line, ``"[ 1.000e+00 ...]"``, the entries space-separated.

    Examples
    --------
    >>> vector([1.0, -2.5e-17, 3.25e2], 3)
    '[ 1.000e+00  0.000e+00  3.250e+02]'
    """
    v = clean(v, scale, noise)
    return "[" + " ".join(f"{x: .{digits}e}" for x in v) + "]"


def matrix(m, digits: int = 4, scale=None) -> str:
    """A matrix, one row a line, as :func:`vector` with one scale for the whole matrix.

    Parameters
    ----------
    m : array_like
        Shape (r, c), real, in any one unit (a Hessian's mixed units
        share the one scale).
    digits : int
        Decimals of each mantissa.
    scale : float or None
        As for :func:`clean`; None: the largest ``abs(m)``.

    Returns
    -------
    str
        r lines, each as :func:`vector` prints a row.

    Examples
    --------
    >>> print(matrix([[2.0, 1e-18], [0.0, -1.0]], 2))
    [ 2.00e+00  0.00e+00]
    [ 0.00e+00 -1.00e+00]
    """
    m = np.asarray(m, float)
    scale = np.max(np.abs(m)) if scale is None else scale
    return "\n".join(vector(row, digits, scale) for row in m)


from .args import check_module  # noqa: E402 - after the definitions it wraps

check_module(globals())
