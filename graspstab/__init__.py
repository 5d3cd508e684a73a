"""graspstab: grasp stability of two objects with friction and frictionless contacts in 2-D.

An executable edition of the paper *Grasp Stability Analysis of Two Objects
with both Friction and Frictionless Contacts in Two Dimensions*.  One folder
per part, the data flowing one way (a part imports only from those above it)::

    core         the grasp (model, grasp_file) -> frames (eqs 1-2, 7, 12)
                 -> hessians (eqs 16-30, 37) -> stability (the verdict)
      |-- exact  the same energy at finite motions: displacement
      |    |     (eqs 3-13, 21, 27) -> energy (eqs 14-15, 17, 36)
      |    `-- verification  brute force, random grasps, differences
      `-- paper  section 5: the example, Table 1, Figures 5-10, claims
           `-- design    maps, search, margin, boxes (beyond the paper)
                `-- dynamics  motion after a nudge (beyond the paper)
    book         tables, drawings, animations, exercises, grading
    cli          the command line, on top of everything

The closed forms (``core``) and the exact energy (``exact``) are two routes
to the same Hessian: ``hessians`` evaluates the paper's formulas, ``energy``
moves the frames and measures the springs, and ``verification`` checks that
the two agree.  What ``import graspstab`` gives is the core's public API.
"""

from .core.grasp_file import load_grasp
from .core.hessians import gradient, hessian
from .core.model import Contact, Finger, Grasp, GraspedObject
from .core.stability import Analysis, analyze, eigenvalues, is_stable
from .errors import GraspError

__all__ = [
    "Analysis", "Contact", "Finger", "Grasp", "GraspError", "GraspedObject", "analyze",
    "eigenvalues", "gradient", "hessian", "is_stable", "load_grasp",
]
__version__ = "1.0.0"
