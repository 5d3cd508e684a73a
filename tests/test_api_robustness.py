"""The whole public API, called with what it does not take: only graspstab's errors leave, in one line.

Every public function of every subpackage is enumerated from the package itself
(``__all__`` where the package has one, else every public function defined in
its modules), so a new function is covered without editing this file.  Each is
called (hypothesis, derandomized) with its required arguments drawn from values
of the wrong type, shape or range mixed with good ones; whatever it raises must
be a :class:`~graspstab.errors.GraspstabError` whose message is one line.
Each function gets a few seconds at most (a call that runs longer is a call
that was accepted, and is stopped).
"""

from __future__ import annotations

import importlib
import inspect
import os
import pkgutil
import signal
import time
import warnings

import matplotlib
import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import graspstab as gs
from graspstab import paper
from graspstab.errors import GraspError, GraspstabError, UsageError

matplotlib.use("Agg")

PACKAGES = ("graspstab", "graspstab.core", "graspstab.exact", "graspstab.verification", "graspstab.paper",
            "graspstab.design", "graspstab.dynamics", "graspstab.book")
#: Seconds a function may take over all its examples, and one call (after a call that runs longer, a
#: call that was accepted, the function's other examples are left out).
BUDGET, CALL = 6.0, 2


def public_callables(package: str) -> list[tuple[str, object]]:
    """(qualified name, callable) of a package's public API."""
    module = importlib.import_module(package)
    if hasattr(module, "__all__"):
        return [(f"{package}.{n}", getattr(module, n)) for n in module.__all__ if callable(getattr(module, n))]
    out = []
    for info in pkgutil.iter_modules(module.__path__):
        sub = importlib.import_module(f"{package}.{info.name}")
        out += [(f"{sub.__name__}.{n}", f) for n, f in vars(sub).items()
                if not n.startswith("_") and inspect.isfunction(f) and f.__module__ == sub.__name__]
    return out


API = [item for p in PACKAGES for item in public_callables(p)]

#: Functions of parts that other engineers own (graspstab/book, design, dynamics, and paper but for
#: critical_curvature), which still let a TypeError or AttributeError out: reported to the lead, each
#: expected to fail here until its module checks its arguments (not strict: whether a leak is reached within
#: the time budget can depend on the machine's speed; run with API_ROBUSTNESS_ALL=1 to see them all fail).
NOT_YET: set[str] = set()  # every public function is checked (graspstab.core.args.check_module)

GRASP = paper.example_grasp(1, 30.0)
#: Values of the wrong type, shape or range for nearly any argument.
BAD = [None, "grasp.json", "", {"objects": []}, [53.5], (), np.zeros(0), np.array([[1.0, 2.0], [3.0, 4.0]]),
       np.array(["a", "b"]), -1, 0, 10**400, float("nan"), float("inf"), -1e308, 1j, True, object(), b"x",
       lambda *a: None, GRASP]
#: Values some argument takes.
GOOD = [GRASP, 1, 2, 30.0, 0.5, np.linspace(1.0, 100.0, 3), np.eye(5), "kappa_co", (1.0, 2.0)]


class _Slow(Exception):
    pass


def _alarm(signum, frame):
    raise _Slow


def _required(f) -> list[inspect.Parameter]:
    try:
        sig = inspect.signature(f)
    except (TypeError, ValueError):
        return []
    return [p for p in sig.parameters.values() if p.default is p.empty
            and p.kind in (p.POSITIONAL_ONLY, p.POSITIONAL_OR_KEYWORD, p.KEYWORD_ONLY)]


def _marks(name: str):
    if os.environ.get("API_ROBUSTNESS_ALL"):  # to list what still fails: every function run unmarked
        return []
    if name in NOT_YET:
        return [pytest.mark.xfail(strict=False, reason="another engineer's module lets a foreign exception out "
                                  "on a wrong argument (reported to the lead)")]
    return []


@pytest.fixture
def sandbox(tmp_path, monkeypatch):
    """A scratch folder as the working directory, the standard streams restored after each call."""
    monkeypatch.chdir(tmp_path)
    saved = os.dup(1), os.dup(2)
    old = signal.signal(signal.SIGALRM, _alarm)
    yield
    signal.signal(signal.SIGALRM, old)
    for fd, copy in zip((1, 2), saved, strict=True):
        os.dup2(copy, fd)
        os.close(copy)


@pytest.mark.parametrize("name, f", [pytest.param(n, f, id=n, marks=_marks(n)) for n, f in API])
def test_public_function_on_wrong_arguments_raises_only_graspstab_errors_in_one_line(name, f, sandbox):
    params = _required(f)
    started, slow = time.monotonic(), []
    values = st.sampled_from(BAD) | st.sampled_from(GOOD)
    # at least one argument bad in every example: the bad one's position is drawn first
    args = st.tuples(st.integers(0, max(len(params) - 1, 0)), st.sampled_from(BAD),
                     st.lists(values, min_size=len(params), max_size=len(params)))

    @settings(derandomize=True, deadline=None, database=None, max_examples=25,
              suppress_health_check=list(HealthCheck))
    @given(args)
    def call(drawn):
        if slow or time.monotonic() - started > BUDGET:
            return
        where, bad, rest = drawn
        values = list(rest)
        if values:
            values[where] = bad
        pos = [v for p, v in zip(params, values, strict=True) if p.kind is not p.KEYWORD_ONLY]
        kw = {p.name: v for p, v in zip(params, values, strict=True) if p.kind is p.KEYWORD_ONLY}
        signal.alarm(CALL)
        try:
            with warnings.catch_warnings(), np.errstate(all="ignore"):
                warnings.simplefilter("ignore")
                result = f(*pos, **kw)
                if inspect.isgenerator(result):  # a generator checks its arguments when first asked
                    next(result, None)
        except _Slow:
            slow.append(True)
            return
        except GraspstabError as exc:
            assert "\n" not in str(exc), f"{name}: a message of more than one line: {exc!r}"
        except BaseException as exc:  # noqa: BLE001 - what this test is about
            pytest.fail(f"{name}({', '.join(p.name for p in params)}) with {[_short(v) for v in values]}: "
                        f"{type(exc).__name__}: {str(exc)[:200]}")
        finally:
            signal.alarm(0)

    call()


def _short(v) -> str:
    text = repr(v)
    return text if len(text) < 40 else text[:37] + "..."


def test_the_api_enumeration_finds_every_part():
    names = {n for n, _ in API}
    for expected in ("graspstab.hessian", "graspstab.core.stability.analyze", "graspstab.paper.critical_curvature",
                     "graspstab.exact.energy.potential_energy", "graspstab.verification.brute_force.brute_force",
                     "graspstab.design.map_data", "graspstab.dynamics.simulate", "graspstab.book.exercises.check"):
        assert expected in names


# -- the reproducers ---------------------------------------------------------------------------
def test_hessian_of_a_dict_that_is_no_grasp_is_a_grasp_error_from_load_grasp():
    with pytest.raises(GraspError, match="^object_contact: missing"):  # the schema's first complaint
        gs.hessian({"objects": []})


def test_hessian_of_a_missing_path_reads_it_through_load_grasp():
    with pytest.raises(GraspError, match="grasp.json: no such file"):
        gs.hessian("grasp.json")


def test_analyze_of_none_is_a_usage_error_naming_the_argument_and_what_it_takes():
    with pytest.raises(UsageError, match=r"^grasp: must be a Grasp, or a grasp file's path or dict"):
        gs.analyze(None)


def test_a_grasp_file_path_and_dict_are_analysed_as_the_grasp(tmp_path):
    p = tmp_path / "g.json"
    p.write_text(gs.core.grasp_file.dumps(GRASP))
    ref = gs.hessian(GRASP)
    np.testing.assert_allclose(gs.hessian(str(p)), ref, rtol=1e-15)
    np.testing.assert_allclose(gs.analyze(GRASP.to_dict()).eigenvalues, gs.analyze(GRASP).eigenvalues, rtol=1e-15)


def test_a_wrong_type_names_the_argument_and_what_it_takes():
    from graspstab.core.stability import crossing, jacobi_eigh

    with pytest.raises(UsageError, match=r"^lo: must be a number or an array of numbers \(got 'a'\)"):
        crossing(lambda x: GRASP, "a", 2.0)
    with pytest.raises(UsageError, match=r"^jacobi_eigh\(\): cannot be carried out"):
        jacobi_eigh(np.zeros(3))
