"""What only the book and the course need: tables, drawings, exercises and their checkers.

``report`` (a grasp's fingers as a table), ``drawing`` (the grasp and its
motions drawn from the model, the paper's lost Figures 1-4) and
``exercises`` (the exercises, their checkers, the one source of the
exercises chapter and the student notebooks).  Nothing outside this folder
(but the command line) imports from it.
"""
