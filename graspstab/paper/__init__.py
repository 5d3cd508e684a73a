"""The paper's numerical example, section 5: eqs (31)-(35), Table 1, Figures 5-10, its claims.

``example`` builds the example grasp and Table 1; ``figures`` draws Figures
5-10 (imported on its own; matplotlib only when a figure is drawn: its eigenvalue branches need
numpy alone); ``modes`` names the motion of an eigenvector; ``claims`` checks every statement of
section 5 on the example (its tables are pandas DataFrames: ``graspstab[tables]``).
"""

from .example import (
    CASES,
    FIGURE_SAMPLES,
    FINGERS,
    KAPPA_CO,
    OVERRIDES,
    PARAMETERS,
    Case,
    Table1Display,
    critical_curvature,
    example_grasp,
    figure_numbers,
    hessian_expression,
    hessian_latex,
    kinetic_metric,
    smallest_eigenvalue,
    sweep,
    table1,
    table1_display,
)

__all__ = [
    "CASES", "FIGURE_SAMPLES", "FINGERS", "KAPPA_CO", "OVERRIDES", "PARAMETERS", "Case", "critical_curvature",
    "Table1Display", "example_grasp", "figure_numbers", "hessian_expression", "hessian_latex", "kinetic_metric",
    "smallest_eigenvalue", "sweep", "table1", "table1_display",
]
