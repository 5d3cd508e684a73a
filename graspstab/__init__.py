"""graspstab: grasp stability of two objects with friction and frictionless contacts in 2-D.

An executable edition of the paper *Grasp Stability Analysis of Two Objects
with both Friction and Frictionless Contacts in Two Dimensions*.  The data
flows one way, one module a stage of the paper:

``model`` (the grasp, section 2) -> ``frames`` (eqs 1-2, 7, 12) ->
``displacement`` (eqs 3-13, 21, 27) -> ``energy`` (eqs 14-15, 17, 36) ->
``hessians`` (eqs 16-30, 37) -> ``stability`` (the Appendix) ->
``paper`` (section 5) -> ``figures`` -> ``cli``.

``grasp_file`` reads and writes the JSON grasp file; ``brute_force`` is the
independent check of the closed forms and ``random_grasps`` makes grasps to
check them on.
"""

from .errors import GraspError
from .grasp_file import load_grasp
from .hessians import gradient, hessian
from .model import Contact, Finger, Grasp, GraspedObject
from .stability import Analysis, analyze, eigenvalues, is_stable

__all__ = [
    "Analysis", "Contact", "Finger", "Grasp", "GraspError", "GraspedObject", "analyze",
    "eigenvalues", "gradient", "hessian", "is_stable", "load_grasp",
]
__version__ = "1.0.0"
