"""How likely a grasp is to stay stable when its parameters are known only to within a spread.

:func:`robustness` draws the parameters of a grasp from distributions (a stiffness or a curvature
known to a few percent; for the paper's example also the fingers' force f_x or placement phi, which
move all four fingers together and keep them balanced), builds each batch of grasps at once with the
caller's ``make``, and counts the verdicts of :class:`graspstab.core.stability.Analysis`: stable,
unstable (by any of the three conditions: equilibrium, condition (20) at the sliding fingers, H
positive definite) and undecided (in equilibrium, (20) holds, but float64 cannot tell H's
definiteness). The fraction of stable samples comes with a 95% interval (Wilson's score
interval, ``scipy.stats.binomtest``), widened to hold every undecided sample on either side.

The samples are drawn in blocks of :data:`BLOCK`: in block ``b`` the ``p``-th parameter (in the
order of their names) has its own random stream (``numpy.random.SeedSequence(seed, spawn_key=(b, p))``),
so sample ``j`` of each parameter is the same number however many samples are drawn, however the
run is cut into tasks (``chunk``) and wherever a task runs. With ``scheduler`` (a
``dask.distributed.Client``, from the optional extra ``graspstab[scale]``) the tasks run on that
cluster; the counts are integers summed, so the result is exactly the one without it.

>>> from graspstab import paper
>>> r = robustness(lambda **p: paper.example_grasp(2, **p),
...                {"kappa_co": ("normal", 53.4, 0.534)}, samples=20000)
>>> r.samples, r.stable + r.unstable + r.undecided
(20000, 20000)
>>> 0.55 < r.probability < 0.60  # the normal CDF at 53.4979: 0.5728
True
"""

from __future__ import annotations

import numbers
import re
from dataclasses import dataclass, fields, is_dataclass, replace

import numpy as np
from scipy import stats

from ..core.model import Grasp
from ..core.stability import Analysis
from ..errors import GraspError, UsageError, describe

#: Samples per block of the random stream (the unit a run is cut into; see the module docstring).
BLOCK = 1 << 16
#: The distributions a parameter may follow, and what each takes.
DISTRIBUTIONS = {"normal": ("mean", "std"), "uniform": ("low", "high")}
#: The confidence of the interval of a :class:`Robustness`.
CONFIDENCE = 0.95


@dataclass(frozen=True)
class Robustness:
    """What :func:`robustness` found.

    ``probability``: the fraction of samples that are stable; ``interval``: its 95% interval
    (Wilson's, its upper end counting every undecided sample as stable); ``samples``, ``stable``,
    ``unstable``, ``undecided``: the counts (they add up to ``samples``); ``not_in_equilibrium`` and
    ``sliding_broken``: how many of the unstable ones fail equilibrium, or condition (20) at a sliding
    finger (a sample may fail both); ``seed``: the seed it was drawn with.
    """

    probability: float
    interval: tuple[float, float]
    samples: int
    stable: int
    unstable: int
    undecided: int
    not_in_equilibrium: int
    sliding_broken: int
    seed: int

    def __str__(self) -> str:
        low, high = self.interval
        lines = [f"stable in {self.stable} of {self.samples} samples: probability {self.probability:.4f}"
                 + (" (decided stable; see the undecided)" if self.undecided else ""),
                 f"95% interval {low:.4f} to {high:.4f}; unstable {self.unstable}, "
                 f"undecided in float64 {self.undecided}"]
        if self.not_in_equilibrium or self.sliding_broken:
            lines.append(f"of the unstable: {self.not_in_equilibrium} not in equilibrium, "
                         f"{self.sliding_broken} break condition (20)")
        return "\n".join(lines)


def _spread_items(spread) -> tuple:
    """``spread`` checked, as a sorted tuple of (name, kind, a, b): the order the parameters are drawn in."""
    if not isinstance(spread, dict) or not spread:
        raise UsageError("spread", "must be a non-empty dict of parameter name -> (\"normal\", mean, std) or "
                                   f"(\"uniform\", low, high) (got {describe(spread)})")
    items = []
    for name, dist in spread.items():
        field = f"spread[{name!r}]"
        if not isinstance(name, str) or not name:
            raise UsageError("spread", f"a parameter name must be a non-empty str (got {describe(name)})")
        if not isinstance(dist, tuple | list) or len(dist) != 3 or dist[0] not in DISTRIBUTIONS:
            raise UsageError(field, "must be (\"normal\", mean, std) or (\"uniform\", low, high) "
                                    f"(got {describe(dist)})")
        kind, a, b = dist
        if not all(isinstance(v, numbers.Real) and not isinstance(v, bool) and np.isfinite(v) for v in (a, b)):
            raise UsageError(field, f"{kind} takes two finite numbers, {' and '.join(DISTRIBUTIONS[kind])} "
                                    f"(got {describe(a)}, {describe(b)})")
        if kind == "normal" and not b >= 0:
            raise UsageError(field, f"the std of a normal distribution must be >= 0 (got {b:g})")
        if kind == "uniform" and not a < b:
            raise UsageError(field, f"a uniform distribution needs low < high (got {a:g}, {b:g})")
        items.append((name, kind, float(a), float(b)))
    return tuple(sorted(items))


def _draw(items: tuple, seed: int, block: int, n: int) -> dict:
    """The first ``n`` samples of block ``block``: {name: array (n,)}, each parameter from its own stream."""
    out = {}
    for p, (name, kind, a, b) in enumerate(items):
        rng = np.random.default_rng(np.random.SeedSequence(seed, spawn_key=(block, p)))
        out[name] = rng.normal(a, b, n) if kind == "normal" else rng.uniform(a, b, n)
    return out


def _count(make, items: tuple, seed: int, blocks: tuple, samples: int) -> np.ndarray:
    """The counts (stable, undecided, not in equilibrium, (20) broken) over ``blocks`` (a range of block
    numbers): one task, run here or on a worker."""
    total = np.zeros(4, np.int64)
    for b in range(*blocks):
        n = min(BLOCK, samples - b * BLOCK)
        params = _draw(items, seed, b, n)
        try:
            grasps = make(**params)
        except GraspError as exc:  # a sample outside the model's ranges (a UsageError passes as it is)
            names = ", ".join(name for name, *_ in items)
            raise type(exc)(exc.field, f"{exc.problem} (in a sample of the spread of {names}: keep the spread "
                                       "inside the model's ranges)", exc.source) from None
        a = Analysis(grasps)
        if a.stable.shape != (n,):
            raise UsageError("make", f"must return a batch of one grasp per sample, shape ({n},) "
                                     f"(got batch shape {a.stable.shape})")
        rest = a.in_equilibrium & a.sliding_ok
        total += [np.count_nonzero(a.stable), np.count_nonzero(rest & a.undecided),
                  np.count_nonzero(~a.in_equilibrium), np.count_nonzero(~a.sliding_ok)]
    return total


def robustness(make, spread: dict, samples: int = 10**6, seed: int = 0, scheduler=None,
               chunk: int = 4 * BLOCK) -> Robustness:
    """The probability that a grasp stays stable when its parameters follow ``spread``.

    Parameters
    ----------
    make : callable
        ``make(**params)`` returns a :class:`~graspstab.core.model.Grasp`
        holding a batch of one grasp per sample, shape ``(n,)``, from
        arrays ``params[name]`` of shape ``(n,)``; for example
        ``lambda **p: paper.example_grasp(2, **p)``. With a scheduler it
        must pickle (cloudpickle: a lambda does).
    spread : dict
        Parameter name -> ``("normal", mean, std)`` or
        ``("uniform", low, high)``, in the units ``make`` takes them in
        (SI for the paper's example: kappa_co in 1/m, f_x in N, k in
        N/m, phi in rad).
    samples : int
        How many samples to draw (>= 1).
    seed : int
        The seed (>= 0): the same seed gives the same samples and the
        same counts, however the run is cut.
    scheduler : dask.distributed.Client, optional
        Run the tasks on that cluster (``client.map``); None runs them
        here, one after the other.
    chunk : int
        Samples per task, a multiple of :data:`BLOCK`: the unit a
        scheduler distributes (a task works one BLOCK at a time, some
        0.2-0.7 kB per sample for the paper's example). It changes no
        number.

    Returns
    -------
    Robustness
        The probability (a fraction, 0 to 1), its 95% interval and the
        counts.

    Raises
    ------
    UsageError
        Naming the argument (``spread``, ``make``, ``samples``,
        ``seed``, ``chunk``, ``scheduler``) that is not of that form.
    GraspError
        When a drawn sample lies outside the model's ranges (keep the
        spread inside them).
    """
    items = _spread_items(spread)
    if not callable(make):
        raise UsageError("make", f"must be a function of the parameters returning a batch of grasps "
                                 f"(got {describe(make)})")
    if isinstance(samples, bool) or not isinstance(samples, numbers.Integral) or samples < 1:
        raise UsageError("samples", f"must be a whole number >= 1 (got {describe(samples)})")
    if isinstance(seed, bool) or not isinstance(seed, numbers.Integral) or seed < 0:
        raise UsageError("seed", f"must be a whole number >= 0 (got {describe(seed)})")
    if isinstance(chunk, bool) or not isinstance(chunk, numbers.Integral) or chunk < BLOCK or chunk % BLOCK:
        raise UsageError("chunk", f"must be a positive multiple of BLOCK = {BLOCK} (got {describe(chunk)})")
    samples, seed, per_task = int(samples), int(seed), int(chunk) // BLOCK
    n_blocks = -(-samples // BLOCK)
    tasks = [(b, min(b + per_task, n_blocks)) for b in range(0, n_blocks, per_task)]
    if scheduler is None:
        parts = [_count(make, items, seed, t, samples) for t in tasks]
    else:
        if not (callable(getattr(scheduler, "map", None)) and callable(getattr(scheduler, "gather", None))):
            raise UsageError("scheduler", f"must be a dask.distributed.Client, or None (got {describe(scheduler)})")
        futures = scheduler.map(_count, [make] * len(tasks), [items] * len(tasks), [seed] * len(tasks), tasks,
                                [samples] * len(tasks), pure=False)
        parts = scheduler.gather(futures)
    stable, undecided, no_eq, broken = (int(x) for x in np.sum(parts, axis=0))
    unstable = samples - stable - undecided
    low = stats.binomtest(stable, samples).proportion_ci(CONFIDENCE, method="wilson").low
    high = stats.binomtest(stable + undecided, samples).proportion_ci(CONFIDENCE, method="wilson").high
    return Robustness(probability=stable / samples, interval=(float(low), float(high)), samples=samples,
                      stable=stable, unstable=unstable, undecided=undecided, not_in_equilibrium=no_eq,
                      sliding_broken=broken, seed=seed)


#: Grasp-file names of fields whose record attribute is named otherwise (graspstab.core.model.Inertia).
_RECORD_NAMES = {"moment_of_inertia": "moment", "centre_of_mass": "centre"}
_FILE_NAMES = {record: name for name, record in _RECORD_NAMES.items()} | {"object_friction": "object_contact"}
_TOKEN = re.compile(r"\.?([A-Za-z_][A-Za-z_0-9]*)|\[(\d+)\]")


def field_path(path: str) -> tuple:
    """A grasp-file field such as ``objects[0].fingers[1].stiffness[0]`` as its parts
    (``("objects", 0, "fingers", 1, "stiffness", 0)``); UsageError when it is not of that form.

    Parameters
    ----------
    path : str
        A field of the grasp file: names joined by dots, indices in
        brackets.

    Returns
    -------
    tuple of str and int
        The names (str) and indices (int), in order.

    Raises
    ------
    UsageError
        When ``path`` is not a str, is empty or is not of that form.

    Examples
    --------
    >>> field_path("objects[1].contact.curvature")
    ('objects', 1, 'contact', 'curvature')
    """
    if not isinstance(path, str):
        raise UsageError("field", f"must be a grasp-file field such as objects[0].fingers[1].stiffness[0] "
                                  f"(got {describe(path)})")
    parts, at = [], 0
    while at < len(path):
        m = _TOKEN.match(path, at)
        if m is None or (at == 0 and m.group(0).startswith(".")):
            raise UsageError(path, "not a grasp-file field (write it as objects[0].fingers[1].stiffness[0])")
        parts.append(m.group(1) if m.group(1) is not None else int(m.group(2)))
        at = m.end()
    if not parts:
        raise UsageError("field", "empty: give a grasp-file field such as objects[0].contact.curvature")
    return tuple(parts)


def _set(node, parts: tuple, value, path: str):
    """``node`` (a record, a tuple of records, or an array) with the field ``parts`` set to ``value``."""
    if not parts:
        if isinstance(node, bool | str | tuple) or node is None or is_dataclass(node):
            held = (f"a {type(node).__name__}" if is_dataclass(node) else
                    f"{len(node)} records" if isinstance(node, tuple) else describe(node))
            raise UsageError(path, f"not a number of the grasp (it holds {held}): spread a number")
        if np.ndim(node) != 0:
            raise UsageError(path, f"holds {np.shape(node)[-1]} numbers: spread one of them, e.g. {path}[0]")
        return value
    key, rest = parts[0], parts[1:]
    if is_dataclass(node) and isinstance(key, str):
        names = {f.name for f in fields(node)}
        attr = _RECORD_NAMES.get(key, key)
        if attr not in names or attr.startswith("_"):
            shown = sorted(_FILE_NAMES.get(n, n) for n in names)
            raise UsageError(path, f"no field {key!r} there (it has {', '.join(shown)})")
        return replace(node, **{attr: _set(getattr(node, attr), rest, value, path)})
    if isinstance(node, tuple) and isinstance(key, int):
        if key >= len(node):
            raise UsageError(path, f"index {key} out of range (there are {len(node)})")
        return node[:key] + (_set(node[key], rest, value, path),) + node[key + 1:]
    if isinstance(node, np.ndarray) and node.shape[-1:] == (2,) and isinstance(key, int) and not rest:
        if key > 1:
            raise UsageError(path, "a vector has components [0] and [1]")
        comps = [np.broadcast_to(node[..., i], np.broadcast_shapes(node.shape[:-1], np.shape(value)))
                 for i in (0, 1)]
        comps[key] = np.broadcast_to(value, comps[key].shape)
        return np.stack(comps, axis=-1)
    raise UsageError(path, "not a field of the grasp (write it as objects[0].fingers[1].stiffness[0])")


def grasp_with(grasp: Grasp, **values) -> Grasp:
    """``grasp`` with each grasp-file field of ``values`` (``"objects[0].fingers[1].stiffness[0]"``:
    an array) set, a batch over the arrays (the ``make`` of :func:`robustness` for a grasp file:
    ``functools.partial(grasp_with, grasp)``).  A key of fields joined by commas sets each of them
    to the same values: ``"objects[0].contact.curvature,objects[1].contact.curvature"`` is the
    paper's kappa_co, one number for both objects.  A single finger's force or position, spread
    alone, breaks equilibrium (the fingers no longer balance): such samples are unstable, counted as
    ``not_in_equilibrium``.

    Parameters
    ----------
    grasp : Grasp
        The grasp whose fields are set.
    \\*\\*values : array_like
        Field path (or paths joined by commas) -> the values, in the
        field's SI unit (m, 1/m, N/m, N, kg, kg m^2); the arrays
        broadcast together into the batch.

    Returns
    -------
    Grasp
        ``grasp`` with those fields replaced, batch shape the
        broadcast of the arrays' shapes with the grasp's own.

    Raises
    ------
    UsageError
        When a key is not a field holding one number of the grasp.

    Examples
    --------
    >>> from graspstab import paper
    >>> field = {"objects[0].contact.curvature": np.array([30.0, 60.0])}
    >>> g = grasp_with(paper.example_grasp(2, 30.0), **field)
    >>> g.batch_shape
    (2,)
    """
    out = grasp
    for key, value in values.items():
        for path in key.split(","):  # "a,b": both fields take the same values (one draw)
            out = _set(out, field_path(path.strip()), np.asarray(value, float), path.strip())
    return out


def draw(spread: dict, samples: int, seed: int = 0) -> dict:
    """The parameter values :func:`robustness` draws for ``spread``, ``samples`` and ``seed``:
    {name: array (samples,)}, sample j the same number as in any run with that seed.

    Parameters
    ----------
    spread : dict
        Parameter name -> ``("normal", mean, std)`` or
        ``("uniform", low, high)``, as in :func:`robustness`.
    samples : int
        How many samples (>= 1).
    seed : int
        The seed (>= 0).

    Returns
    -------
    dict
        Name -> numpy.ndarray of shape ``(samples,)``, in the units of
        the spread.

    Examples
    --------
    >>> spread = {"kappa_co": ("normal", 53.4, 0.534)}
    >>> k = draw(spread, 5, seed=0)["kappa_co"]
    >>> k.shape
    (5,)
    """
    items = _spread_items(spread)
    if isinstance(samples, bool) or not isinstance(samples, numbers.Integral) or samples < 1:
        raise UsageError("samples", f"must be a whole number >= 1 (got {describe(samples)})")
    if isinstance(seed, bool) or not isinstance(seed, numbers.Integral) or seed < 0:
        raise UsageError("seed", f"must be a whole number >= 0 (got {describe(seed)})")
    blocks = [_draw(items, int(seed), b, min(BLOCK, samples - b * BLOCK)) for b in range(-(-samples // BLOCK))]
    return {name: np.concatenate([blk[name] for blk in blocks]) for name, *_ in items}


def check_fields(grasp: Grasp, names) -> None:
    """UsageError naming the first of ``names`` that is not one number of ``grasp`` (see :func:`field_path`).

    Parameters
    ----------
    grasp : Grasp
        The grasp the fields belong to.
    names : iterable of str
        Field paths, or paths joined by commas (as the keys of
        :func:`grasp_with`).

    Raises
    ------
    UsageError
        Naming the first path that is not a field holding one number.
    """
    for key in names:
        for path in (p.strip() for p in key.split(",")):
            try:
                _set(grasp, field_path(path), np.float64(1.0), path)
            except GraspError:  # the path is right; 1.0 is only not a value the model takes there
                pass


from ..core.args import check_module  # noqa: E402 - after the definitions it wraps

check_module(globals())
