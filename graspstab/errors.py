"""graspstab's errors: a grasp that cannot be analysed, and a call that cannot be carried out.

Both are :class:`GraspstabError` (a :class:`ValueError`) whose message is
one line naming the source (a file, when there is one), the field or
argument, and what is wrong with it:

* :class:`GraspError`: this grasp cannot be analysed (the grasp file, the
  records, the parameters of the paper's example);
* :class:`UsageError`: the call itself is wrong: an unknown exercise id or
  parameter name, a range with lo >= hi, a path that cannot be written, an
  argument of the wrong type;
* :class:`UndecidedError`: float64 cannot decide the answer (a critical value
  over a range where the verdict is within rounding).

The command line turns either into exit status 2 and that one line on stderr.
"""

from __future__ import annotations

import tempfile


class GraspstabError(ValueError):
    """Base of graspstab's errors: ``field`` (a path such as ``objects[1].fingers[0].stiffness``, or an
    argument name; empty for the whole document), ``problem`` (in words) and ``source`` (a file, or None).

    The message is one line: line breaks in any part are shown as ``\\n``.

    >>> where = "objects[0].fingers[1].stiffness"
    >>> str(GraspError(where, "must be > 0 (got -3)", "g.json"))
    'g.json: objects[0].fingers[1].stiffness: must be > 0 (got -3)'
    """

    def __init__(self, field: str, problem: str, source: str | None = None):
        self.field = field
        self.problem = problem
        self.source = source
        parts = [text for text in (one_line(p) if p is not None else "" for p in (source, field, problem)) if text]
        super().__init__(": ".join(parts))

    def with_source(self, source: str):
        """The same error, naming the file it came from.

        Parameters
        ----------
        source : str
            The file (its path as the message should show it).

        Returns
        -------
        GraspstabError
            A new error of this one's class, with the same field and
            problem.
        """
        return type(self)(self.field, self.problem, source)


class GraspError(GraspstabError):
    """A grasp description that graspstab cannot analyse."""


class UndecidedError(GraspstabError):
    """float64 cannot decide what was asked: the verdict's sign lies within its rounding (see
    :mod:`graspstab.core.stability`), so no answer is given rather than a guess.

    >>> why = "float64 cannot decide [1, 100] 1/m"
    >>> str(UndecidedError("kappa_co", why))
    'kappa_co: float64 cannot decide [1, 100] 1/m'
    """


class UsageError(GraspstabError):
    """A call graspstab cannot carry out: an unknown name, a bad range, a path that cannot be used.

    >>> str(UsageError("--lo, --hi", "need lo < hi (got 5, 2)"))
    '--lo, --hi: need lo < hi (got 5, 2)'
    """


def describe(value, limit: int = 40) -> str:
    """A short text of any value for a message: never fails, never long, one line.

    An integer too long to print (Python refuses more than 4,300 digits) is
    described by its number of digits; a long text is cut with "...".

    Parameters
    ----------
    value : object
        Anything.
    limit : int
        The longest text returned, in characters.

    Returns
    -------
    str
        Its repr on one line (:func:`one_line`), at most ``limit``
        characters.

    Examples
    --------
    >>> describe(10 ** 5000)
    'an integer of 5001 digits'
    >>> describe("x" * 100)
    "'xxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxx..."
    """
    if isinstance(value, int) and not isinstance(value, bool) and value.bit_length() > 1000:
        return f"an integer of {_digits(value)} digits"
    try:
        text = repr(value)
    except Exception:  # noqa: BLE001 - a value whose repr fails is still described
        text = f"a {type(value).__name__}"
    text = one_line(text)
    return text if len(text) <= limit else text[:limit - 3] + "..."


def _digits(value: int) -> int:
    """The number of decimal digits of an integer, without printing it."""
    n = abs(value)
    digits = int((n.bit_length() - 1) * 0.30102999566398120) + 1 if n else 1  # exact or one short
    return digits + 1 if n >= 10 ** digits else digits


def one_line(text) -> str:
    """``text`` as one line: control characters (a newline in a finger's name, say) escaped.

    Parameters
    ----------
    text : object
        Turned into ``str`` first.

    Returns
    -------
    str
        The text with every non-printable character written as its
        Python escape (``\\n``, ``\\x00``, ...).

    Examples
    --------
    >>> one_line("finger\\n11")
    'finger\\\\n11'
    """
    text = str(text)
    if text.isprintable():
        return text
    return "".join(c if c.isprintable() else c.encode("unicode_escape").decode("ascii") for c in text)


def check_writable_folder(folder, field: str = "--out") -> None:
    """UsageError (naming ``field``) unless a file can be made in ``folder``.

    Tried (a temporary file made and removed), since permission bits do
    not bind root.

    Parameters
    ----------
    folder : str or os.PathLike
        The folder to write into.
    field : str
        The option or argument the message names.

    Raises
    ------
    UsageError
        When no file can be made there.
    """
    try:
        with tempfile.NamedTemporaryFile(dir=folder, prefix=".graspstab-probe-"):
            pass
    except OSError as exc:
        raise UsageError(field, f"cannot write into folder {folder} ({exc.strerror or exc})") from None
