"""Does the energy criterion predict motion?  The grasp's equations of motion, beyond the paper.

The paper decides stability from the Hessian of the springs' energy.  Here the two objects get
mass and the grasp moves: Lagrange's equations in the paper's own coordinates epsilon (eq 16 or
28), with the exact finite-motion energy U(epsilon) of eqs (6)-(15) as the potential and the
objects' kinetic energy T = 1/2 eps_dot^T M(eps) eps_dot (massless fingertips, no gravity, no
damping, as in the paper).

* :mod:`.mechanics` - U(eps) - U(0), its exact gradient, M(eps), the accelerations and the contact forces;
* :mod:`.linear` - M0 eps_ddot + H eps = 0: ``omega_squared``, ``modes``, ``follow_modes`` (the modes
  followed through a sweep by their shapes, named by their motion), ``nudge_size``, and the
  relation to the unit-free margin of :mod:`graspstab.design.margin`;
* :mod:`.motion` - ``simulate`` a nudge (scipy's DOP853), ``simulate_many`` at once, and the
  ``survivable_nudge`` along each mode;
* :mod:`.spectra` - modal coordinates, their spectra, frequencies and growth rates, ``stays_small``;
* :mod:`.grasps` - inertia for any grasp, forces that balance a random grasp, the grasp after a motion.

>>> from graspstab import dynamics, paper
>>> g = paper.example_grasp(2, 30.0, inertia=True)  # disks of 0.05 kg
>>> w2 = dynamics.omega_squared(g)  # s^-2, ascending; all > 0: stable
>>> [f"{w:.5g}" for w in w2]
['1572.2', '10716', '11647', '21795', '32823']
"""

from .grasps import balanced, moved_grasp, with_inertia
from .linear import (
    MOTIONS,
    ModeBranches,
    follow_modes,
    mass_matrix,
    modes,
    nudge_size,
    omega_squared,
    omega_squared_bounds,
)
from .mechanics import System
from .motion import OUTCOMES, Motion, Outcome, Survival, Violation, simulate, simulate_many, survivable_nudge
from .spectra import growth_rate, modal_coordinates, peak_frequency, random_direction, spectrum, stays_small

__all__ = [
    "MOTIONS", "OUTCOMES", "ModeBranches", "Motion", "Outcome", "Survival", "System", "Violation", "balanced",
    "follow_modes", "growth_rate", "mass_matrix",
    "modal_coordinates", "modes", "moved_grasp", "nudge_size", "omega_squared", "omega_squared_bounds",
    "peak_frequency", "random_direction", "simulate", "simulate_many", "spectrum", "stays_small", "survivable_nudge",
    "with_inertia",
]
