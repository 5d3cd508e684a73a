"""Random grasps to check the closed forms on, far from the paper's symmetric example.

Each grasp has 1-3 fingers per object, friction or not at every contact
(between the objects too), convex and concave surfaces, fingertip forces
with tangential parts where there is friction, and each object described in
a frame of its own, turned and shifted at random.  Such grasps are in
general not in equilibrium, which the closed-form Hessian must not care
about.  The symbols are those of :doc:`/book/notation`.
"""

from __future__ import annotations

import numpy as np

from ..core.model import Contact, Finger, Grasp, GraspedObject
from ..errors import UsageError, describe

#: The most grasps random_grasps makes in one call (a list of Python records: about 10 kB each).
MAX_GRASPS = 10**6


def _unit(rng) -> np.ndarray:
    a = rng.uniform(0, 2 * np.pi)
    return np.array([np.cos(a), np.sin(a)])


def _curvature(rng, lo=5.0, hi=200.0) -> float:
    return float(np.exp(rng.uniform(np.log(lo), np.log(hi))))


def _pair_curvatures(rng, concave_probability):
    """Two curvatures that can touch at one point: sum > 0 with a margin."""
    a, b = _curvature(rng), _curvature(rng)
    if rng.uniform() < concave_probability:  # one of them concave, less curved than the other
        big, small = max(a, b), min(a, b) * rng.uniform(0.1, 0.7)
        a, b = (big, -small) if rng.uniform() < 0.5 else (-small, big)
    return a, b


def random_grasp(rng: np.random.Generator, concave_probability: float = 0.3) -> Grasp:
    """One random grasp (see the module docstring).

    Condition (20) is kept away from its edge, ``abs(k_y - kappa~ f_x) >= 0.05 k_y``,
    so that the Hessian is well conditioned; it may fail, on purpose.
    Positions lie within 0.05 m of each object's origin (each
    coordinate), curvatures are 5 to 200 1/m (a concave one -0.1 to -0.7
    times the smaller of its pair), stiffnesses 100 to 2000 N/m, forces
    f_x 0 to 5 N and, with friction, f_y within 2 N.

    Parameters
    ----------
    rng : numpy.random.Generator
        The random stream (advanced by the draws).
    concave_probability : float
        The chance, per pair of touching surfaces, that one is concave.

    Returns
    -------
    Grasp
        A single grasp (batch shape ``()``), fingers named "11", "12",
        ..., "21", ...

    Examples
    --------
    >>> g = random_grasp(np.random.default_rng(0))
    >>> 1 <= len(g.objects[0].fingers) <= 3
    True
    """
    k_co = _pair_curvatures(rng, concave_probability)
    objects = []
    for i in range(2):
        contact = Contact(position=rng.uniform(-0.05, 0.05, 2), normal=_unit(rng), curvature=k_co[i])
        fingers = []
        for j in range(int(rng.integers(1, 4))):
            while True:
                kc, kf = _pair_curvatures(rng, concave_probability)
                k = np.exp(rng.uniform(np.log(100.0), np.log(2000.0), 2))
                friction = bool(rng.uniform() < 0.5)
                f = np.array([rng.uniform(0.0, 5.0), rng.uniform(-2.0, 2.0) if friction else 0.0])
                kt = kc * kf / (kc + kf)
                if abs(k[1] - kt * f[0]) >= 0.05 * k[1]:
                    break
            fingers.append(Finger(position=rng.uniform(-0.05, 0.05, 2), normal=_unit(rng),
                                  curvature=kc, finger_curvature=kf, stiffness=k, force=f,
                                  friction=friction, name=f"{i + 1}{j + 1}"))
        objects.append(GraspedObject(contact, tuple(fingers)))
    return Grasp(tuple(objects), object_friction=bool(rng.uniform() < 0.5))


def random_grasps(n: int, seed: int = 0, concave_probability: float = 0.3) -> list[Grasp]:
    """n random grasps from a seeded generator (reproducible).

    Parameters
    ----------
    n : int
        How many.
    seed : int
        The seed of ``numpy.random.default_rng``.
    concave_probability : float
        As for :func:`random_grasp`.

    Returns
    -------
    list of Grasp
        n single grasps; the first k are the same whatever n.
    """
    if not 0 <= n <= MAX_GRASPS:  # (a huge n would fill the memory, one record at a time, uninterruptibly slowly)
        raise UsageError("n", f"must be from 0 to {MAX_GRASPS} (got {describe(n)})")
    rng = np.random.default_rng(seed)
    return [random_grasp(rng, concave_probability) for _ in range(n)]


from ..core.args import check_module  # noqa: E402 - after the definitions it wraps

check_module(globals())
