"""The exercises and their checkers (``graspstab.exercises.check``): they live in :mod:`graspstab.book.exercises`."""

from .book.exercises import ALPHA, EXERCISES, NO_ANSWER, CheckResult, Exercise, check, solution_time, time_class

__all__ = ["ALPHA", "EXERCISES", "NO_ANSWER", "CheckResult", "Exercise", "check", "solution_time", "time_class"]
