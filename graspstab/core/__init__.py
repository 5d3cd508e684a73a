"""The model and its closed forms: what a user of graspstab calls.

``model`` (the grasp records, section 2) and ``grasp_file`` (the JSON file
and its schema) -> ``assembly`` (H of eqs 24/29 and G of eq 37, in named
terms of E M E^T: the numbers the verdict uses) -> ``stability`` (the verdict
of the Appendix) -> ``crossings`` (where it changes along a parameter).
``frames`` (eqs 1-2, 7, 12) -> ``hessians`` (eqs 16-30) state the same
equations in the paper's form, tested against ``assembly``.  ``text`` prints
numbers at a fixed precision for the reasons of the verdict.

The core imports nothing from the rest of graspstab but :mod:`graspstab.errors`.
"""
