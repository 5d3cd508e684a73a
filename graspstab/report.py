"""Numbers as text at a fixed, stated precision, the same on every machine.

The book prints every number it shows through these functions, so that
nbval compares what a reader sees.  Rounding noise (an entry below 1e-10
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
    """x with rounding noise (``abs(x) <= noise * scale``, scale by default the largest ``abs(x)``) set to 0."""
    x = np.array(x, dtype=float)
    if scale is None:
        scale = np.max(np.abs(x)) if x.size else 0.0
    x[np.abs(x) <= noise * scale] = 0.0
    return x + 0.0  # no negative zeros


def number(x: float, digits: int = 6, scale=None) -> str:
    """x to ``digits`` significant digits, e.g. '1.25236'; 0 for noise below ``scale``.

    >>> number(1.2523589, 4), number(-3e-17, scale=1.0)
    ('1.252', '0')
    """
    if scale is not None:
        x = float(clean([x], scale)[0])
    return f"{float(x) + 0.0:.{digits}g}"


def vector(v, digits: int = 4, scale=None, noise: float = NOISE) -> str:
    """A vector in scientific notation with ``digits`` decimals, noise printed as 0.

    >>> vector([1.0, -2.5e-17, 3.25e2], 3)
    '[ 1.000e+00  0.000e+00  3.250e+02]'
    """
    v = clean(v, scale, noise)
    return "[" + " ".join(f"{x: .{digits}e}" for x in v) + "]"


def matrix(m, digits: int = 4, scale=None) -> str:
    """A matrix, one row a line, as :func:`vector` with one scale for the whole matrix.

    >>> print(matrix([[2.0, 1e-18], [0.0, -1.0]], 2))
    [ 2.00e+00  0.00e+00]
    [ 0.00e+00 -1.00e+00]
    """
    m = np.asarray(m, float)
    scale = np.max(np.abs(m)) if scale is None else scale
    return "\n".join(vector(row, digits, scale) for row in m)


def sign_fixed(vectors: np.ndarray) -> np.ndarray:
    """Eigenvectors (columns) with their first large component (at least half the largest) made positive.

    An eigenvector is defined up to its sign, which LAPACK may choose
    differently on another machine; fixing it makes printed vectors
    repeatable (the first large component, not the largest, so that two
    components of nearly equal size do not make the choice depend on rounding).
    """
    v = np.asarray(vectors, float)
    a = np.abs(v)
    idx = np.argmax(a >= 0.5 * np.max(a, axis=-2, keepdims=True), axis=-2)
    first = np.take_along_axis(v, idx[..., None, :], axis=-2)
    return v * np.where(first < 0, -1.0, 1.0)


def fingers_table(grasp):
    """The fingers of a single grasp as a pandas DataFrame, one row a finger, SI units.

    >>> from graspstab.paper import example_grasp
    >>> fingers_table(example_grasp(2, 30.0))["friction"].tolist()
    ['rolls', 'slides', 'slides', 'rolls']
    """
    import pandas as pd

    rows = []
    for i, j, f in grasp.fingers:
        rows.append({
            "finger": f.name or f"{i + 1}{j + 1}", "object": i + 1,
            "friction": "rolls" if f.friction else "slides",
            "c_x (m)": clean(f.position)[0].round(6), "c_y (m)": clean(f.position)[1].round(6),
            "n_x": clean(f.normal)[0].round(6), "n_y": clean(f.normal)[1].round(6),
            "kappa_c (1/m)": float(f.curvature), "kappa_f (1/m)": float(f.finger_curvature),
            "k_x (N/m)": float(f.stiffness[0]), "k_y (N/m)": float(f.stiffness[1]),
            "f_x (N)": float(f.force[0]), "f_y (N)": float(f.force[1]),
        })
    return pd.DataFrame(rows).set_index("finger")
