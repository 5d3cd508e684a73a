"""The one error type of graspstab: a grasp that cannot be analysed.

Every check on a grasp (the JSON schema, the checks in code) raises
:class:`GraspError`, a :class:`ValueError` whose message is one line naming
the source (a file, when there is one), the field path such as
``objects[1].fingers[0].stiffness`` and what is wrong with it.
"""

from __future__ import annotations


class GraspError(ValueError):
    """A grasp description that graspstab cannot analyse.

    ``field`` is the path of the offending field, e.g.
    ``objects[1].fingers[0].stiffness`` (empty for a problem with the whole
    document); ``problem`` says what is wrong, in words; ``source`` is the
    file the grasp came from, or None.

    >>> str(GraspError("objects[0].fingers[1].stiffness", "must be > 0 (got -3)", "g.json"))
    'g.json: objects[0].fingers[1].stiffness: must be > 0 (got -3)'
    """

    def __init__(self, field: str, problem: str, source: str | None = None):
        self.field = field
        self.problem = problem
        self.source = source
        parts = [p for p in (source, field, problem) if p]
        super().__init__(": ".join(parts))

    def with_source(self, source: str) -> GraspError:
        """The same error, naming the file it came from."""
        return GraspError(self.field, self.problem, source)
