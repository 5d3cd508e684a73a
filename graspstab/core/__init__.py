"""The model and its closed forms: what a user of graspstab calls.

``model`` (the grasp records, section 2) and ``grasp_file`` (the JSON file
and its schema) -> ``frames`` (eqs 1-2, 7, 12) -> ``hessians`` (eqs 16-30,
37) -> ``stability`` (the verdict of the Appendix).  ``text`` prints numbers
at a fixed precision for the reasons of the verdict.

The core imports nothing from the rest of graspstab but :mod:`graspstab.errors`.
"""
