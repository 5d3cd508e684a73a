"""Tables for the book: a grasp's fingers as a pandas DataFrame.

Numbers as text are :mod:`graspstab.core.text`.
"""

from __future__ import annotations

import pandas as pd

from ..core.text import clean


def fingers_table(grasp):
    """The fingers of a single grasp as a pandas DataFrame, one column a finger, SI units.

    Parameters
    ----------
    grasp : Grasp
        A single grasp (no batch).

    Returns
    -------
    pandas.DataFrame
        One column a finger (its name, or ij), one row a quantity:
        object, friction ("rolls" or "slides"), the contact point c_x,
        c_y (m, Sigma_oi, 6 decimals), the normal n_x, n_y, kappa_c and
        kappa_f (1/m), k_x and k_y (N/m), f_x and f_y (N).

    Examples
    --------
    >>> from graspstab.paper import example_grasp
    >>> fingers_table(example_grasp(2, 30.0)).loc["friction"].tolist()
    ['rolls', 'slides', 'slides', 'rolls']
    """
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
    return pd.DataFrame(rows).set_index("finger").T  # one column a finger: the table fits a page


from ..core.args import check_module  # noqa: E402 - after the definitions it wraps

check_module(globals())
