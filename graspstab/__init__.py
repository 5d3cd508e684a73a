"""graspstab: grasp stability of two objects with friction and frictionless contacts in 2-D.

An executable edition of the paper

    *Grasp Stability Analysis of Two Objects with both Friction and
    Frictionless Contacts in Two Dimensions.*

The text of the paper this edition was made from names neither its
authors nor where or when it appeared, so none is given here (nor in
CITATION.cff or references.bib).  Equation numbers, Table 1 and
Figures 5-10 are the paper's; the symbols and the frame prefixes of the
names (``o_R_co``, ``co_c_c``) are explained on the book's notation
page, book/notation.md (the chapter "Notation").

One folder per part, the data flowing one way (a part imports only from
those above it)::

    core         the grasp (model, grasp_file), then two routes to H:
                 - the verdict's: assembly (eqs 19-24, 29, 37 as named terms
                   of E M E^T) -> stability (the verdict, the Appendix)
                   -> crossings (critical values of a parameter)
                 - the paper's form: frames (eqs 1-2, 7, 12) -> hessians
                   (E_co, W_fs, H_fs, ... of eqs 16-30), tested against assembly
      |-- exact  the same energy at finite motions: displacement
      |    |     (eqs 3-13, 21, 27) -> energy (eqs 14-15, 17, 36)
      |    `-- verification  brute force, random grasps, differences
      `-- paper  section 5: the example, Table 1, Figures 5-10, claims
           `-- design    maps, search, margin, boxes (beyond the paper)
                `-- dynamics  motion after a nudge (beyond the paper)
    book         tables, drawings, animations, exercises, grading
    cli          the command line, on top of everything

``is_stable``, ``analyze``, ``eigenvalues``, ``hessian`` and ``gradient`` run
:mod:`graspstab.core.assembly`; a formula corrected there changes the verdict.
:mod:`graspstab.core.hessians` states the same equations one finger at a
time as the paper prints them, and :mod:`graspstab.exact.energy` moves the
frames and measures the springs; ``verification`` and the tests check that
the three agree.  What ``import graspstab`` gives is the core's public API.
"""

from .core.assembly import gradient, hessian
from .core.grasp_file import load_grasp
from .core.model import Contact, Finger, Grasp, GraspedObject
from .core.stability import Analysis, analyze, eigenvalues, is_stable
from .errors import GraspError

__all__ = [
    "Analysis", "Contact", "Finger", "Grasp", "GraspError", "GraspedObject", "analyze",
    "eigenvalues", "gradient", "hessian", "is_stable", "load_grasp",
]
__version__ = "1.0.0"
