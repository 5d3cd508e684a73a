"""What the public functions take: their arguments checked, and nothing but graspstab's errors let out.

:func:`checked` wraps a public function.  Before the call, every argument whose
annotation it knows is checked, and a wrong one raises
:class:`~graspstab.errors.UsageError` naming the argument and what it takes:

* ``Grasp``: a :class:`~graspstab.core.model.Grasp`; a grasp file's path (str or
  os.PathLike) or a grasp-file dict is read by :func:`~graspstab.core.grasp_file.load_grasp`
  (its GraspError, naming the file and the field, when it is not a grasp);
* ``np.ndarray``, ``float``: a real number or an array of real numbers (no text, bool,
  complex, None, ragged nesting); ``int``: a whole number; ``bool``; ``str``;
* a class of graspstab's (``FingerFrame``, ``Motion``, ...): an instance of it;
* ``X | None``: also None.

An argument of another value that the function cannot use (a shape it cannot
broadcast, an index out of range, an object without the attributes it reads)
makes numpy or Python raise deep inside; that too leaves as a UsageError,
naming the function and what went wrong, never as a TypeError or AttributeError.
"""

from __future__ import annotations

import functools
import inspect
import numbers
import os

import numpy as np

from ..errors import GraspstabError, UsageError, describe, one_line

#: What a call with arguments the function cannot use raises deep inside (converted to UsageError).
FOREIGN = (TypeError, ValueError, IndexError, AttributeError, KeyError, np.linalg.LinAlgError, OverflowError,
           ZeroDivisionError, RecursionError, OSError)


#: Classes of modules that import this one, looked up on first use (an import statement in a function costs
#: microseconds at every call; as_grasp is called on every public call that takes a grasp).
_LATE: dict = {}


def as_grasp(value, name: str = "grasp"):
    """``value`` as a Grasp: a Grasp as it is, a path or a grasp-file dict through load_grasp.

    Parameters
    ----------
    value : Grasp, str, os.PathLike or dict
        A grasp, a grasp file's path, or a grasp file's contents.
    name : str
        The argument the error message names.

    Returns
    -------
    Grasp
        ``value`` itself when it is a Grasp, else what
        :func:`~graspstab.core.grasp_file.load_grasp` reads.

    Raises
    ------
    UsageError
        When ``value`` is none of these.
    GraspError
        When the file or dict is not a grasp.
    """
    grasp_class = _LATE.get("Grasp")
    if grasp_class is None:
        # late: grasp_file and model wrap their functions with this module's check_module
        from .model import Grasp as grasp_class

        _LATE["Grasp"] = grasp_class
    if isinstance(value, grasp_class):
        return value
    from .grasp_file import load_grasp

    if isinstance(value, dict | str | os.PathLike):
        return load_grasp(value)
    raise UsageError(name, "must be a Grasp, or a grasp file's path or dict (read by graspstab.load_grasp) "
                     f"(got {describe(value)})")


def _real_array(value) -> bool:
    """Whether value is a real number or an array (nested sequence) of real numbers."""
    if isinstance(value, bool | np.bool_):
        return False
    if isinstance(value, numbers.Real):
        return True
    if isinstance(value, np.ndarray):
        return value.dtype.kind in "iuf" or value.dtype.kind == "O" and all(_real_array(x) for x in value.flat)
    if isinstance(value, list | tuple):
        try:
            arr = np.asarray(value)
        except (ValueError, TypeError):  # ragged
            return False
        return arr.dtype.kind in "iuf" or arr.dtype.kind == "O" and all(_real_array(x) for x in arr.flat)
    return False


def _whole(value) -> bool:
    return isinstance(value, numbers.Integral) and not isinstance(value, bool | np.bool_)


def _array(value) -> bool:
    """Whether value is a number, a bool or an array of them (an np.ndarray argument may be a mask)."""
    if isinstance(value, bool | np.bool_):
        return True
    if isinstance(value, np.ndarray) and value.dtype.kind == "b":
        return True
    return _real_array(value)


_WHAT = {
    "np.ndarray": ("a number or an array of numbers", _array),
    "float": ("a number or an array of numbers", _real_array),
    "int": ("a whole number", _whole),
    "bool": ("True or False", lambda v: isinstance(v, bool | np.bool_)),
    "str": ("a string", lambda v: isinstance(v, str)),
    "dict": ("a dict", lambda v: isinstance(v, dict)),
}


def _checker(annotation: str, namespace: dict):
    """(what it takes, test, convert) for an annotation string, or None when it is not one this knows."""
    options = [a.strip() for a in annotation.split("|")]
    optional = "None" in options
    options = [a for a in options if a != "None"]
    if options == ["Grasp"]:
        return "grasp", optional
    tests, words = [], []
    for a in options:
        if a in _WHAT:
            words.append(_WHAT[a][0])
            tests.append(_WHAT[a][1])
            continue
        cls = namespace.get(a)
        if not (isinstance(cls, type) and cls.__module__.startswith("graspstab")):
            return None  # an annotation this does not know: left to the function
        words.append(f"a {a}")
        tests.append(lambda v, cls=cls: isinstance(v, cls))
    if not tests:
        return None
    what = " or ".join(dict.fromkeys(words)) + (" or None" if optional else "")
    return (what, lambda v: (optional and v is None) or any(t(v) for t in tests)), optional


def checked(func):
    """``func`` with its arguments checked and foreign exceptions raised as UsageError.

    The checks follow the annotations, as the module docstring lists
    them; an argument whose annotation is not one of those is passed on
    unchecked.

    Parameters
    ----------
    func : function
        A plain Python function (not a class or a builtin).

    Returns
    -------
    function
        A wrapper with func's name, docstring and signature
        (``__wrapped__`` is func).  A generator function's exceptions
        are not converted (they arise after the wrapper returns).

    Raises
    ------
    UsageError
        When ``func`` is not a function.
    """
    if not inspect.isfunction(func):
        raise UsageError("func", f"must be a function (got {describe(func)})")
    sig = inspect.signature(func)
    checks = {}
    for p in sig.parameters.values():
        ann = p.annotation
        if isinstance(ann, str):
            c = _checker(ann, func.__globals__)
            if c is not None:
                checks[p.name] = c
    generator = inspect.isgeneratorfunction(func)
    params = list(sig.parameters.values())
    # The common call (no *args/**kwargs in the signature, every required argument given, no name twice)
    # is checked without Signature.bind, which costs more than many of the functions it guards; any other
    # call takes bind's route, so that what is raised, and in which order, is the same either way.
    simple = all(p.kind in (p.POSITIONAL_OR_KEYWORD, p.KEYWORD_ONLY) for p in params)
    positional = [p.name for p in params if p.kind is p.POSITIONAL_OR_KEYWORD]
    index = {name: i for i, name in enumerate(positional)}
    keyword_only = {p.name for p in params if p.kind is p.KEYWORD_ONLY}
    required = [(index.get(p.name, len(params)), p.name) for p in params if p.default is p.empty]
    slot = {name: index.get(name) for name in checks}
    needed = max((i for i, _ in required), default=-1) + 1  # the positional arguments a call without keywords needs

    def check(name, value):
        """``value`` checked for argument ``name``; the grasp it stands for, or value itself."""
        c, optional = checks[name]
        if c == "grasp":
            return value if value is None and optional else as_grasp(value, name)
        what, test = c
        values = value if sig.parameters[name].kind is inspect.Parameter.VAR_POSITIONAL else (value,)
        for v in values:
            if not test(v):
                raise UsageError(name, f"must be {what} (got {describe(v)})")
        return value

    def is_simple(args, kwargs) -> bool:
        if not simple or len(args) > len(positional):
            return False
        if not kwargs:  # every required argument given by position
            return len(args) >= needed
        for key in kwargs:
            if key not in keyword_only and index.get(key, len(args)) < len(args) or \
                    key not in keyword_only and key not in index:
                return False  # a name given twice, or unknown: bind words it
        return all(i < len(args) or name in kwargs for i, name in required)

    def call(args, kwargs):
        if generator:
            return func(*args, **kwargs)
        try:
            return func(*args, **kwargs)
        except GraspstabError:
            raise
        except FOREIGN as exc:
            raise UsageError(f"{func.__name__}()", "cannot be carried out with these arguments "
                             f"({type(exc).__name__}: {one_line(exc)[:200]})") from None

    @functools.wraps(func)
    def wrapper(*args, **kwargs):
        if is_simple(args, kwargs):
            for name, i in slot.items():
                if i is not None and i < len(args):
                    value = check(name, args[i])
                    if value is not args[i]:
                        args = args[:i] + (value,) + args[i + 1:]
                elif name in kwargs:
                    value = check(name, kwargs[name])
                    if value is not kwargs[name]:
                        kwargs = {**kwargs, name: value}
            return call(args, kwargs)
        try:
            bound = sig.bind(*args, **kwargs)
        except TypeError as exc:
            raise UsageError(f"{func.__name__}()", one_line(exc)) from None
        changed = False
        for name in checks:
            if name not in bound.arguments:
                continue
            value = bound.arguments[name]
            new = check(name, value)
            if new is not value:
                bound.arguments[name], changed = new, True
        if changed:
            args, kwargs = bound.args, bound.kwargs
        return call(args, kwargs)

    wrapper.__wrapped__ = func
    return wrapper


def check_module(namespace: dict, names=None) -> None:
    """Wrap with :func:`checked` every public function of a module: called at its end.

    Parameters
    ----------
    namespace : dict
        The module's ``globals()``; its public functions (defined in
        that module, name not starting with ``_``, not wrapped yet) are
        replaced by their wrappers in place.
    names : iterable of str or None
        Only these names (still subject to the same conditions); None:
        every name of ``namespace``.

    Raises
    ------
    UsageError
        When ``namespace`` is not a module's globals.
    """
    if not isinstance(namespace, dict) or not isinstance(namespace.get("__name__"), str):
        raise UsageError("namespace", f"must be a module's globals() (got {describe(namespace)})")
    module = namespace["__name__"]
    for name in list(names or namespace):
        f = namespace.get(name)
        if name.startswith("_") or not inspect.isfunction(f) or f.__module__ != module:
            continue
        if getattr(f, "__wrapped__", None) is not None:
            continue
        namespace[name] = checked(f)
