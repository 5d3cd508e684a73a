"""The exact finite-motion route: the second way to the same numbers.

``displacement`` (eqs 3-13, 21, 27) moves the frames by finite motions;
``energy`` (eqs 5, 14-15, 17, 36) evaluates the springs' energy U(epsilon)
there.  The closed forms of :mod:`graspstab.core` are its second derivatives
at rest, and :mod:`graspstab.verification` checks that they are.
"""
