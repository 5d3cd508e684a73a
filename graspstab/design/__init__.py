"""Beyond the paper: designing a stable grasp of the paper's example, and how to measure its margin.

``maps`` (the smallest eigenvalue over two parameters and the stability
boundary), ``search`` (the most stable parameters within bounds), ``plots``
(their figures), ``margin`` (units, Sylvester's law, a unit-free margin) and
``boxes`` (a grasp of two boxes with flat contacts, which the paper's own
form cannot analyse) and ``uncertainty`` (:func:`~graspstab.design.uncertainty.robustness`: how likely a grasp
stays stable when its parameters are spread).
"""

from .maps import (
    DEFAULT_POINTS,
    DEFAULT_RANGES,
    MEASURE_LABELS,
    MEASURES,
    PARAMETERS,
    SYMBOLS,
    UNITS,
    StabilityMap,
    boundary,
    fixed_values,
    label,
    map_data,
    stability_map,
)
from .search import Design, most_stable
from .uncertainty import Robustness, robustness

#: The figures of ``plots``, imported on first use: matplotlib only when a figure is asked for (the
#: dynamics import :mod:`graspstab.design.margin`, which runs this file).
_PLOTS = ("figure_from", "map_figure", "overview_figure")


def __getattr__(name):
    if name in _PLOTS:
        from . import plots

        return getattr(plots, name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def __dir__():
    return sorted([*globals(), *_PLOTS])

__all__ = [
    "DEFAULT_POINTS", "DEFAULT_RANGES", "MEASURES", "MEASURE_LABELS", "PARAMETERS", "SYMBOLS", "UNITS", "Design",
    "Robustness", "StabilityMap", "boundary", "figure_from", "fixed_values", "label", "map_data", "map_figure",
    "most_stable", "overview_figure", "robustness", "stability_map",
]
