"""Reading a simulated motion: its modal coordinates, their frequencies and growth rates, and whether it stayed small.

The linear modes v_k of :func:`graspstab.dynamics.linear.modes` are M0-orthogonal, so the motion's
modal coordinates are p_k(t) = v_k^T M0 eps(t) / (m_1 + m_2) (m: the nudge size along v_k).  Each
oscillates at omega_k when omega_k^2 > 0 and grows like exp(sqrt(-omega_k^2) t) when it is < 0,
as long as the motion stays small enough to be linear: :func:`peak_frequency` and
:func:`growth_rate` measure what the nonlinear simulation does.
"""

from __future__ import annotations

import numpy as np

from ..core.model import Grasp
from ..errors import UsageError
from .linear import mass_matrix, modes, nudge_size
from .mechanics import System
from .motion import BATCH_RTOL, GROWTH, Motion, simulate, simulate_many


def modal_coordinates(motion: Motion) -> np.ndarray:
    """p_k(t) = v_k^T M0 eps(t) / (m_1 + m_2), (k samples, n modes), m; the modes ascending in omega^2.

    Parameters
    ----------
    motion : Motion
        A simulated nudge of one grasp (with inertia):
        :func:`graspstab.dynamics.motion.simulate`.

    Returns
    -------
    numpy.ndarray
        Shape ``(k, n)``, m: row t the modal coordinates at
        ``motion.t[t]``, column k the mode of
        :func:`graspstab.dynamics.linear.modes` column k.
    """
    g = motion.grasp
    _, V = modes(g)
    M0 = mass_matrix(g)
    total = float(g.objects[0].inertia.mass + g.objects[1].inertia.mass)
    return motion.q @ M0 @ V / total


def spectrum(t: np.ndarray, x: np.ndarray, pad: int = 16):
    """(omega, amplitude): the spectrum of x(t), x sampled evenly in t; omega in rad/s.

    The mean is removed, a Hann window applied and the record zero-padded to the power of two at
    or above ``pad`` times its length before the FFT.

    Parameters
    ----------
    t : numpy.ndarray
        Shape ``(k,)``, s: at least 8 evenly spaced times.
    x : numpy.ndarray
        Shape ``(k,)``: the samples, in any unit.
    pad : int
        The zero padding, in multiples of the record's length.

    Returns
    -------
    omega : numpy.ndarray
        Shape ``(K // 2 + 1,)``, rad/s, K the padded length (a power
        of 2).
    amplitude : numpy.ndarray
        Same shape: the magnitude of the FFT of the windowed record,
        in the unit of x.

    Raises
    ------
    UsageError
        When t has fewer than 8 samples or they are not evenly spaced.
    """
    t, x = np.asarray(t, float), np.asarray(x, float)
    if t.size < 8 or not np.allclose(np.diff(t), t[1] - t[0], rtol=1e-6, atol=0):
        raise UsageError("t", "needs at least 8 evenly spaced samples")
    size = int(2 ** np.ceil(np.log2(x.size * pad)))
    amplitude = np.abs(np.fft.rfft((x - x.mean()) * np.hanning(x.size), size))
    return 2 * np.pi * np.fft.rfftfreq(size, t[1] - t[0]), amplitude


def peak_frequency(t: np.ndarray, x: np.ndarray, pad: int = 16) -> float:
    """The angular frequency (rad/s) of the largest peak of x(t)'s :func:`spectrum`, x sampled evenly in t.

    The peak is refined by a parabola through the logarithms of the three largest bins
    around it (for a pure tone over a few periods, within a small fraction of a bin).

    Parameters
    ----------
    t : numpy.ndarray
        Shape ``(k,)``, s, evenly spaced, as in :func:`spectrum`.
    x : numpy.ndarray
        Shape ``(k,)``, any unit.
    pad : int
        The zero padding, as in :func:`spectrum`.

    Returns
    -------
    float
        rad/s.

    Examples
    --------
    >>> t = np.linspace(0.0, 1.0, 1001)
    >>> omega = peak_frequency(t, np.cos(2 * np.pi * 12.3 * t))
    >>> print(f"{omega / (2 * np.pi):.3f} Hz")
    12.300 Hz
    """
    omega, amplitude = spectrum(t, x, pad)
    k = int(np.argmax(amplitude[1:-1])) + 1
    a, b, c = np.log(amplitude[k - 1:k + 2] + 1e-300)
    shift = 0.5 * (a - c) / (a - 2 * b + c) if (a - 2 * b + c) != 0 else 0.0
    return float(omega[k] + shift * (omega[1] - omega[0]))


def growth_rate(t: np.ndarray, x: np.ndarray, start: float = 3.0, stop: float = 9.0) -> float:
    """The rate sigma (1/s) at which abs(x) grows like exp(sigma t): a least-squares line through log abs(x).

    Fitted over the samples where log(abs(x) / abs(x(0))) lies between ``start`` and ``stop`` (for x0
    cosh(sigma t), the motion of a nudge released at rest, its slope is sigma tanh(sigma t), within
    0.25% of sigma there).

    Parameters
    ----------
    t : numpy.ndarray
        Shape ``(k,)``, s.
    x : numpy.ndarray
        Shape ``(k,)``, any unit, x[0] != 0.
    start, stop : float
        The window, in e-folds of growth (log(abs(x) / abs(x[0]))).

    Returns
    -------
    float
        sigma, 1/s.

    Raises
    ------
    UsageError
        When fewer than 3 samples lie in the window.

    Examples
    --------
    >>> t = np.linspace(0.0, 0.5, 501)
    >>> print(f"{growth_rate(t, 1e-9 * np.cosh(40.0 * t)):.2f} 1/s")
    40.00 1/s
    """
    t, x = np.asarray(t, float), np.abs(np.asarray(x, float))
    level = np.log(x / x[0])
    window = (level >= start) & (level <= stop)
    if np.count_nonzero(window) < 3:
        raise UsageError("x", f"grows by e^{start:g} to e^{stop:g} at fewer than 3 samples")
    slope, _ = np.polyfit(t[window], np.log(x[window]), 1)
    return float(slope)


def random_direction(grasp: Grasp, seed: int = 0) -> np.ndarray:
    """A direction of epsilon drawn at random (normal in each coordinate, seeded), of size 1 m.

    One draw for a whole batch, scaled to size 1 m for each of its grasps.

    Parameters
    ----------
    grasp : Grasp
        One grasp or a batch (batch shape ``b``), with inertia.
    seed : int
        The seed of numpy's default generator.

    Returns
    -------
    numpy.ndarray
        Shape ``(*b, n)``: epsilon (lengths in m, alpha_3 in rad) with
        :func:`graspstab.dynamics.linear.nudge_size` 1 m.
    """
    n = grasp.n_coordinates
    v = np.broadcast_to(np.random.default_rng(seed).normal(size=n), grasp.batch_shape + (n,))
    return v / np.asarray(nudge_size(grasp, v))[..., None]


def stays_small(grasp: Grasp, size: float = 1e-6, t_end: float = 1.0, *, seed: int = 0, growth: float = GROWTH,
                rtol: float = BATCH_RTOL):
    """Does a small nudge stay small?  A bool, or an array of bools for a batch.

    The nudge: ``size`` (m) along :func:`random_direction`, released at rest.  It stays small when
    for ``t_end`` seconds its size stays below ``growth`` times ``size`` and the assumptions of the
    model hold (the objects press on each other, every fingertip presses, every sliding fingertip
    stays at a minimum, eq 17.b).  For a batch the nudges run together
    (:func:`~graspstab.dynamics.motion.simulate_many`).

    Parameters
    ----------
    grasp : Grasp
        One grasp or a batch (batch shape ``b``), with inertia.
    size : float
        The nudge's size, m (:func:`graspstab.dynamics.linear.nudge_size`).
    t_end : float
        How long the motion is simulated, s.
    seed : int
        The seed of :func:`random_direction`.
    growth : float
        The size, in multiples of ``size``, that the motion must stay
        below (dimensionless).
    rtol : float
        The integrator's relative tolerance.

    Returns
    -------
    bool or numpy.ndarray
        One bool for one grasp; for a batch, bools of shape ``b``.

    Examples
    --------
    >>> from graspstab import paper
    >>> stays_small(paper.example_grasp(2, 30.0, inertia=True), t_end=0.2)
    True
    """
    direction = random_direction(grasp, seed)
    if grasp.batch_shape == ():
        m = simulate(grasp, size * direction, t_end, rtol=rtol)
        return m.violation is None and bool(np.max(m.size) <= growth * size)
    system = System(grasp)
    out = simulate_many(system, size * direction.reshape(-1, grasp.n_coordinates), t_end, growth=growth, rtol=rtol)
    return (out.code == 0).reshape(grasp.batch_shape)


from ..core.args import check_module  # noqa: E402 - after the definitions it wraps

check_module(globals())
