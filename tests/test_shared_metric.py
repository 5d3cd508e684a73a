"""The motion metric lives below design and dynamics (graspstab.core.metric); design.margin re-exports it."""

from __future__ import annotations

import ast
from pathlib import Path

import numpy as np
import scipy.linalg

from graspstab import dynamics, paper
from graspstab.core import metric
from graspstab.design import margin

PACKAGE = Path(__file__).resolve().parents[1] / "graspstab"
SHARED = ("reference_points", "motion_metric", "stiffness_scale", "unit_free_eigenvalues")


def test_design_margin_re_exports_the_shared_metric_functions_themselves():
    for name in SHARED:
        assert getattr(margin, name) is getattr(metric, name)
        assert name in margin.__all__


def test_dynamics_imports_nothing_of_design():
    for path in sorted((PACKAGE / "dynamics").glob("*.py")):
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.ImportFrom):
                target = "." * node.level + (node.module or "")
                assert "design" not in target.split("."), f"{path.name} imports {target}"
            elif isinstance(node, ast.Import):
                assert not any(a.name.startswith("graspstab.design") for a in node.names), path.name


def test_the_linear_frequencies_lie_within_the_bounds_of_the_shared_metric():
    """omega^2 of H v = omega^2 M0 v (scipy) lies in dynamics.omega_squared_bounds, built on core.metric."""
    g = paper.example_grasp(3, np.array([20.0, 30.0, 45.0]), inertia=True)
    H, M0 = dynamics.linear.hessian(g), dynamics.mass_matrix(g)
    bounds = dynamics.omega_squared_bounds(g)
    for k in range(3):
        w2 = scipy.linalg.eigh(H[k], M0[k], eigvals_only=True)
        low, high = np.sort(bounds[k, :, 0]), np.sort(bounds[k, :, 1])  # the k-th smallest of each end
        assert np.all(low <= w2 * (1 + 1e-9) + 1e-9) and np.all(w2 <= high * (1 + 1e-9) + 1e-9), (low, w2, high)
