"""graspstab's errors: a grasp that cannot be analysed, and a call that cannot be carried out.

Both are :class:`GraspstabError` (a :class:`ValueError`) whose message is
one line naming the source (a file, when there is one), the field or
argument, and what is wrong with it:

* :class:`GraspError`: this grasp cannot be analysed (the grasp file, the
  records, the parameters of the paper's example);
* :class:`UsageError`: the call itself is wrong: an unknown exercise id or
  parameter name, a range with lo >= hi, a path that cannot be written.

The command line turns either into exit status 2 and that one line on stderr.
"""

from __future__ import annotations


class GraspstabError(ValueError):
    """Base of graspstab's errors: ``field`` (a path such as ``objects[1].fingers[0].stiffness``, or an
    argument name; empty for the whole document), ``problem`` (in words) and ``source`` (a file, or None).

    The message is one line: line breaks in any part are shown as ``\\n``.

    >>> str(GraspError("objects[0].fingers[1].stiffness", "must be > 0 (got -3)", "g.json"))
    'g.json: objects[0].fingers[1].stiffness: must be > 0 (got -3)'
    """

    def __init__(self, field: str, problem: str, source: str | None = None):
        self.field = field
        self.problem = problem
        self.source = source
        parts = [one_line(p) for p in (source, field, problem) if p]
        super().__init__(": ".join(parts))

    def with_source(self, source: str):
        """The same error, naming the file it came from."""
        return type(self)(self.field, self.problem, source)


class GraspError(GraspstabError):
    """A grasp description that graspstab cannot analyse."""


class UsageError(GraspstabError):
    """A call graspstab cannot carry out: an unknown name, a bad range, a path that cannot be used.

    >>> str(UsageError("--lo, --hi", "need lo < hi (got 5, 2)"))
    '--lo, --hi: need lo < hi (got 5, 2)'
    """


def one_line(text) -> str:
    """``text`` as one line: control characters (a newline in a finger's name, say) escaped.

    >>> one_line("finger\\n11")
    'finger\\\\n11'
    """
    text = str(text)
    if text.isprintable():
        return text
    return "".join(c if c.isprintable() else c.encode("unicode_escape").decode("ascii") for c in text)
