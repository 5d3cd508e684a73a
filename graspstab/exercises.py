"""The exercises and their checkers (``graspstab.exercises.check``): they live in :mod:`graspstab.book.exercises`."""

from .book.exercises import ALPHA, EXERCISES, NO_ANSWER, CheckResult, Exercise, check

__all__ = ["ALPHA", "EXERCISES", "NO_ANSWER", "CheckResult", "Exercise", "check"]
