"""What checks the closed forms, sharing no formula with them.

``brute_force`` (symbolic derivatives of the energy of two objects moved by
finite transforms in one world frame), ``random_grasps`` (grasps far from the
paper's symmetric example), ``contact_form`` (the sympy derivation of the
contact-point form the core evaluates), ``checks`` (finite differences of the
exact energy, Taylor remainders, the other readings of the printed equations).
"""
