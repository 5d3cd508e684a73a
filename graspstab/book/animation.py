"""Pictures of the grasp in motion: animations after a nudge, and the linear modes as before/after sketches.

Every frame is drawn by :func:`graspstab.book.drawing.draw_grasp` itself, from the grasp in its
configuration at that moment (:func:`graspstab.dynamics.grasps.moved_grasp`: where each object now
touches the other and its fingertips), placed in the fixed frame Sigma_c by the rigid motion of
the contact frame (alpha_1, alpha_2, alpha_3).  Displacements of a small nudge are too small to
see at the grasp's scale, so each picture states the factor by which they are enlarged.

* :func:`nudge_animation` - the grasps after their nudges, side by side, each with its eigenvalue
  verdict and a trace of the motion's size (matplotlib's ``FuncAnimation``);
* :func:`as_html` - that animation as interactive JavaScript HTML for a notebook (its frames
  embedded, so it plays on a static page with no kernel), with a still frame for the PDF;
* :func:`save_gif` - the same as a GIF, through Pillow;
* :func:`mode_shapes_drawing` - each linear mode before (grey) and after (colour), like the paper's
  Figure 2.

The frames and symbols are those of the notation page, :doc:`/book/notation`.
"""

from __future__ import annotations

import io
import re
import tempfile
from html import escape
from pathlib import Path
from typing import NamedTuple

import matplotlib.pyplot as plt
import numpy as np
from matplotlib import animation as mpl_animation
from matplotlib.ticker import LogLocator, MaxNLocator, NullLocator
from matplotlib.transforms import Affine2D
from PIL import Image

from .. import dynamics
from ..core.model import Grasp
from ..core.text import number
from ..errors import UsageError
from ..paper import example_grasp
from .drawing import BEFORE, MM, draw_grasp

STABLE_COLOUR, UNSTABLE_COLOUR = "#1b7837", "#b2182b"


def _draw_at(ax, grasp: Grasp, eps, virtual_radius=None, faded: bool = False) -> list:
    """Draw ``grasp`` at configuration eps with draw_grasp, in Sigma_c; returns the artists drawn."""
    moved, origin, angle = dynamics.moved_grasp(grasp, eps)
    before = set(ax.lines) | set(ax.patches) | set(ax.texts)
    limits = ax.get_xlim(), ax.get_ylim()
    draw_grasp(moved, ax=ax, virtual_radius=virtual_radius, frames=False)
    legend = ax.get_legend()
    if legend is not None:
        legend.remove()
    place = Affine2D().rotate(angle).translate(*(np.asarray(origin) * MM)) + ax.transData
    new = [a for a in list(ax.lines) + list(ax.patches) + list(ax.texts) if a not in before]
    for artist in new:
        artist.set_transform(place)
        if faded:
            artist.set_alpha(0.35)
            if hasattr(artist, "set_color"):
                artist.set_color(BEFORE)
            artist.set_label("_")
    ax.set_adjustable("box")
    ax.set_xlim(*limits[0])
    ax.set_ylim(*limits[1])
    return new


def _view(grasp: Grasp, margin: float = 1.15):
    """Fixed axes limits (mm) that hold the grasp at rest, with room to move."""
    fig, ax = plt.subplots()
    draw_grasp(grasp, ax=ax, frames=False, virtual_radius=_radius(grasp))
    xs, ys = ax.get_xlim(), ax.get_ylim()
    plt.close(fig)
    cx, cy, half = np.mean(xs), np.mean(ys), margin * max(np.ptp(xs), np.ptp(ys)) / 2
    return (cx - half, cx + half), (cy - 0.62 * half, cy + 0.62 * half)


def _radius(grasp: Grasp):
    """The example's virtual radius r (eq 32) when every contact of object 1 lies on one circle about Sigma_o1."""
    obj = grasp.objects[0]
    points = [obj.contact.position] + [f.position for f in obj.fingers]
    radii = [float(np.hypot(*p)) for p in points]
    return radii[0] if np.allclose(radii, radii[0], rtol=1e-9) and radii[0] > 0 else None


def verdict(grasp: Grasp) -> str:
    """The eigenvalue verdict in a line: stable or not, and the smallest omega^2 (s^-2).

    Parameters
    ----------
    grasp : Grasp
        A single grasp with inertia.

    Returns
    -------
    str
        matplotlib mathtext: whether H is positive definite, the
        smallest omega^2 (s^-2, 4 significant digits) and, when it is
        negative, the growth rate sqrt(-omega^2) (1/s).
    """
    w2 = dynamics.omega_squared(grasp)
    if w2[0] > 0:
        return rf"H positive definite: stable, smallest $\omega^2$ = {number(w2[0], 4)} s$^{{-2}}$"
    return (rf"H not positive definite: $\omega^2_{{min}}$ = {number(w2[0], 4)} s$^{{-2}}$, "
            rf"leaves at $e^{{{number(np.sqrt(-w2[0]), 3)}\,t}}$")


def nudge_animation(motions, titles=None, frames: int = 32, magnify=1.0, fps: int = 8, dpi: int = 70):
    """The grasps of ``motions`` (:class:`graspstab.dynamics.motion.Motion`) moving, side by side.

    One column per motion: the grasp drawn at ``frames`` moments evenly spread over its run
    (displacements enlarged ``magnify`` times, a number or one per motion; the configuration
    at rest faded behind it), titled with its eigenvalue verdict, and below it the motion's size
    (:func:`graspstab.dynamics.linear.nudge_size`) against time on a log scale, a marker at the moment
    shown.  Returns the :class:`Frames` for :func:`as_html` or :func:`save_gif`.

    Parameters
    ----------
    motions : iterable of Motion
        One or more simulated nudges
        (:func:`graspstab.dynamics.motion.simulate`).
    titles : list of str or None
        One title per motion (None: none).
    frames : int
        Moments drawn per motion (at most its number of samples).
    magnify : float or array_like
        Enlargement of the displacements (dimensionless), one number
        or one per motion.
    fps : int
        Frames per second when played.
    dpi : int
        Resolution of each frame, dots per inch.

    Returns
    -------
    Frames
        The figure (5.2 in wide per motion, 5.6 in high; positions in
        mm, time in s) and its frame-drawing function.

    Raises
    ------
    UsageError
        When ``motions`` is empty.
    """
    motions = list(motions)
    if not motions:
        raise UsageError("motions", "give at least one motion")
    magnify = np.broadcast_to(np.asarray(magnify, float), (len(motions),))
    titles = titles or [""] * len(motions)
    cols = len(motions)
    fig, axes = plt.subplots(2, cols, figsize=(5.2 * cols, 5.6), facecolor="white", squeeze=False,
                             gridspec_kw={"height_ratios": (3.2, 1.0)}, layout="constrained")
    picks, markers, grasps = [], [], []
    for c, (m, title, mag) in enumerate(zip(motions, titles, magnify, strict=True)):
        top, bottom = axes[0, c], axes[1, c]
        grasp = m.grasp
        grasps.append(grasp)
        xs, ys = _view(grasp)
        top.set_xlim(*xs)
        top.set_ylim(*ys)
        stable = m.omega_squared[0] > 0
        picks.append(np.unique(np.linspace(0, m.t.size - 1, frames).round().astype(int)))
        size = m.size * MM
        bottom.semilogy(m.t, np.maximum(size, 1e-30), color=STABLE_COLOUR if stable else UNSTABLE_COLOUR, lw=1.2)
        bottom.set_xlabel("time t (s)", fontsize=8)
        bottom.set_ylabel("size of the motion (mm)", fontsize=8)
        bottom.tick_params(labelsize=7)
        bottom.yaxis.set_major_locator(LogLocator(numticks=4))
        bottom.yaxis.set_minor_locator(NullLocator())
        bottom.xaxis.set_major_locator(MaxNLocator(5))
        bottom.grid(True, lw=0.3, alpha=0.5)
        for axis in (top.xaxis, top.yaxis):
            axis.set_major_locator(MaxNLocator(5))
        markers.append(bottom.plot([], [], "o", color="black", ms=5)[0])
        top.set_title(f"{title}\n{verdict(grasp)}\n(displacements drawn {mag:g} times enlarged)", fontsize=8.5,
                      color=STABLE_COLOUR if stable else UNSTABLE_COLOUR)
    count = max(p.size for p in picks)
    radii = [_radius(g) for g in grasps]
    for c, m in enumerate(motions):  # the configuration at rest, faded, drawn once
        _draw_at(axes[0, c], m.grasp, np.zeros(m.q.shape[1]), radii[c], faded=True)
    moving = [[] for _ in motions]

    def frame(k):
        for c, (m, mag) in enumerate(zip(motions, magnify, strict=True)):
            ax = axes[0, c]
            for artist in moving[c]:
                artist.remove()
            i = picks[c][min(k, picks[c].size - 1)]
            moving[c] = _draw_at(ax, m.grasp, mag * m.q[i], radii[c])
            label = f"t = {m.t[i]:.3f} s"
            if m.violation is not None and i == m.t.size - 1:
                label += f": {m.violation.what.split(':')[0]}"
            moving[c].append(axes[1, c].text(0.02, 0.93, label, transform=axes[1, c].transAxes, ha="left", va="top",
                                             fontsize=8, bbox={"fc": "white", "ec": "none", "alpha": 0.8}))
            markers[c].set_data([m.t[i]], [max(m.size[i] * MM, 1e-30)])
        out = [a for group in moving for a in group] + markers
        for artist in out:
            artist.set_animated(True)  # left out of the background, drawn onto it frame by frame
        return out

    fig.set_dpi(dpi)
    frame(0)
    fig.canvas.draw()
    fig.set_layout_engine("none")  # the layout of the first frame, kept for every frame
    return Frames(fig, frame, count, fps, dpi)


class Frames(NamedTuple):
    """An animation as a figure and a function that draws frame k into it (returning the artists that move)."""

    fig: object  # the matplotlib Figure, its static parts drawn once
    draw: object  # draw(k): frame k's moving artists, made and returned
    count: int  # frames
    fps: int  # frames per second when played
    dpi: int  # resolution of each frame


def render(frames: Frames) -> list[np.ndarray]:
    """Every frame as an RGB image (h, w, 3): the static figure drawn once, the moving artists onto it (blitting).

    Parameters
    ----------
    frames : Frames
        An animation, e.g. of :func:`nudge_animation`.

    Returns
    -------
    list of numpy.ndarray
        ``frames.count`` images, each of shape ``(h, w, 3)``, uint8, h
        and w in pixels.
    """
    fig = frames.fig
    canvas = fig.canvas
    frames.draw(0)
    canvas.draw()  # everything but the animated artists
    background = canvas.copy_from_bbox(fig.bbox)
    images = []
    for k in range(frames.count):
        artists = frames.draw(k)
        canvas.restore_region(background)
        for artist in artists:
            artist.axes.draw_artist(artist)
        images.append(np.asarray(canvas.buffer_rgba())[..., :3].copy())
    return images


class AnimationHTML:
    """An animation for a notebook: interactive JavaScript HTML, a still PNG for other outputs, a fixed text."""

    def __init__(self, html: str, png: bytes, frames: int):
        self.html, self.png, self.frames = html, png, frames

    def _repr_html_(self):
        return self.html

    def _repr_png_(self):
        return self.png

    def __repr__(self):
        return f"<animation: {self.frames} frames; press play>"


def _image_figure(first: np.ndarray, dpi: int):
    """A figure showing one image at its own pixel size: what the writers save, frame by frame."""
    h, w = first.shape[:2]
    fig = plt.figure(figsize=(w / dpi, h / dpi), dpi=dpi, facecolor="white")
    ax = fig.add_axes((0, 0, 1, 1))
    ax.axis("off")
    return fig, ax.imshow(first, interpolation="none", aspect="auto")


#: What a screen reader says of an animation's image (its ``alt`` text) unless the caller says more.
ANIMATION_ALT = "Animation of the grasp after a nudge, drawn frame by frame; the buttons below it play it"


def as_html(frames: Frames, name: str = "nudge", frame_format: str = "jpeg", alt: str = ANIMATION_ALT) -> AnimationHTML:
    """The animation as matplotlib's JavaScript HTML (``HTMLWriter``, frames embedded), with a fixed element id.

    ``alt`` is the image's alt text (what a screen reader reads out).  matplotlib names the
    elements with a random uuid; it is replaced by ``name`` so that running
    the notebook twice gives the same bytes.  Its link to Font Awesome on a CDN (for the buttons'
    icons) is left out: the book's theme brings Font Awesome, and the page asks no other server.

    Parameters
    ----------
    frames : Frames
        An animation, e.g. of :func:`nudge_animation` (its figure is
        closed).
    name : str
        The element id's suffix: letters, digits and _ only.
    frame_format : str
        The embedded frames' image format ("jpeg", "png" ...).
    alt : str
        The image's alt text.

    Returns
    -------
    AnimationHTML
        The HTML, a PNG of the first frame, and the number of frames.

    Raises
    ------
    UsageError
        When ``name`` has other characters.
    """
    if not re.fullmatch(r"[A-Za-z0-9_]+", name):
        raise UsageError("name", f"letters, digits and _ only (got {name!r})")
    images = render(frames)
    plt.close(frames.fig)
    fig, image = _image_figure(images[0], frames.dpi)
    with tempfile.TemporaryDirectory() as tmp, plt.rc_context({"animation.frame_format": frame_format}):
        writer = mpl_animation.HTMLWriter(fps=frames.fps, embed_frames=True, default_mode="loop", embed_limit=20)
        path = Path(tmp) / "animation.html"
        with writer.saving(fig, str(path), frames.dpi):
            for picture in images:
                image.set_data(picture)
                writer.grab_frame()
        html = path.read_text()
    plt.close(fig)
    found = re.search(r"_anim_img([0-9a-f]{32})", html)
    if found:
        html = html.replace(found.group(1), name)
    html = html.replace(f'<img id="_anim_img{name}">', f'<img id="_anim_img{name}" alt="{escape(alt)}">')
    # matplotlib links Font Awesome 4 from a CDN for its buttons' icons; the book's theme has its own,
    # and a page that works offline asks no other server
    html = re.sub(r'<link rel="stylesheet"\s+href="https://[^"]*font-awesome[^"]*">\n?', "", html)
    still = io.BytesIO()
    Image.fromarray(images[0]).save(still, format="png")
    return AnimationHTML(html, still.getvalue(), len(images))


def save_gif(frames: Frames, path) -> None:
    """Write the animation as a GIF through Pillow (no ffmpeg).

    Parameters
    ----------
    frames : Frames
        An animation (its figure is closed).
    path : str or os.PathLike
        The file written.

    Raises
    ------
    UsageError
        When the file cannot be written.
    """
    images = [Image.fromarray(picture) for picture in render(frames)]
    plt.close(frames.fig)
    try:
        images[0].save(str(path), format="GIF", save_all=True, append_images=images[1:],
                       duration=round(1000 / frames.fps), loop=0)
    except (OSError, ValueError) as exc:
        raise UsageError("path", f"cannot write {path} ({getattr(exc, 'strerror', None) or exc})") from None


def mode_shapes_drawing(grasp: Grasp, amplitude: float = 1e-3, magnify: float = 3.0, title: str = ""):
    """Each linear mode of the grasp drawn before (grey) and after (colour), like the paper's Figure 2.

    One panel per mode, ascending in omega^2: the grasp at rest (faded) and displaced along the
    mode shape v_k by ``amplitude`` (m, the size of :func:`graspstab.dynamics.linear.nudge_size`), drawn
    ``magnify`` times enlarged, titled with omega^2_k and the frequency (or the growth rate).

    Parameters
    ----------
    grasp : Grasp
        A single grasp with inertia.
    amplitude : float
        The size of each displacement, m.
    magnify : float
        Its enlargement in the drawing (dimensionless).
    title : str
        Put before the figure's title.

    Returns
    -------
    matplotlib.figure.Figure
        One panel per mode, 3 a row, 10 in wide; positions in mm,
        omega^2 in s^-2, frequencies in Hz, rates in 1/s.
    """
    w2, V = dynamics.modes(grasp)
    n = w2.size
    cols = 3
    rows = int(np.ceil(n / cols))
    fig, axes = plt.subplots(rows, cols, figsize=(10.0, 2.5 * rows + 0.3), facecolor="white", layout="constrained",
                             squeeze=False)
    xs, ys = _view(grasp, margin=1.05)
    radius = _radius(grasp)
    for k in range(rows * cols):
        ax = axes.flat[k]
        if k >= n:
            ax.axis("off")
            continue
        ax.set_xlim(*xs)
        ax.set_ylim(*ys)
        _draw_at(ax, grasp, np.zeros(n), radius, faded=True)
        _draw_at(ax, grasp, magnify * amplitude * V[:, k], radius)
        ax.set_xlim(*xs)
        ax.set_ylim(*ys)
        if w2[k] > 0:
            what = rf"$\omega^2$ = {number(w2[k], 5)} s$^{{-2}}$, {number(np.sqrt(w2[k]) / (2 * np.pi), 4)} Hz"
        else:
            what = rf"$\omega^2$ = {number(w2[k], 5)} s$^{{-2}}$: leaves at rate {number(np.sqrt(-w2[k]), 4)}/s"
        ax.set_title(f"mode {k + 1}: {what}", fontsize=9, color=STABLE_COLOUR if w2[k] > 0 else UNSTABLE_COLOUR)
        ax.tick_params(labelsize=7)
    fig.suptitle((title + ": " if title else "") + f"the modes, each {amplitude * MM:g} mm in size, drawn {magnify:g} "
                 "times enlarged (grey: at rest)", fontsize=10)
    return fig


def forces_figure(motion, title: str = ""):
    """What a motion needs of its contacts, against time: normal forces (must stay > 0) and friction ratios.

    Parameters
    ----------
    motion : Motion
        A simulated nudge (:func:`graspstab.dynamics.motion.simulate`).
    title : str
        The figure's title (none when empty).

    Returns
    -------
    matplotlib.figure.Figure
        Three panels against t (s): the normal force between the
        objects (N), each fingertip's normal force (N), and the
        friction ratio abs(f_t) / f_n (dimensionless) at each rolling
        fingertip and, with friction, between the objects.
    """
    rolling = [f.friction for _, _, f in motion.grasp.fingers]
    fig, axes = plt.subplots(1, 3, figsize=(10.0, 3.0), facecolor="white", layout="constrained")
    ax = axes[0]
    ax.plot(motion.t, motion.object_normal_force, color="black", lw=1.2)
    ax.set_title("between the objects: normal force", fontsize=9)
    ax.set_ylabel("N", fontsize=8)
    ax = axes[1]
    for name, col in zip(motion.finger_names, motion.finger_normal_force.T, strict=True):
        ax.plot(motion.t, col, lw=1.0, label=f"finger {name}")
    ax.set_title("fingertips: normal forces", fontsize=9)
    ax.set_ylabel("N", fontsize=8)
    ax.legend(fontsize=7, ncols=2, loc="lower left")
    ax = axes[2]
    ratio = motion.friction_ratio
    for name, col, roll in zip(motion.finger_names, ratio.T, rolling, strict=True):
        if roll:
            ax.plot(motion.t, col, lw=1.0, label=f"finger {name}")
    if motion.grasp.object_friction:
        ax.plot(motion.t, motion.object_friction_ratio, color="black", lw=1.0, label="between the objects")
    ax.set_title(r"friction needed: $|f_t| / f_n$", fontsize=9)
    if ax.lines:
        ax.legend(fontsize=7, loc="upper left")
    for ax in axes:
        ax.set_xlabel("time t (s)", fontsize=8)
        ax.tick_params(labelsize=7)
        ax.grid(True, lw=0.3, alpha=0.5)
        for side in ("top", "right"):
            ax.spines[side].set_visible(False)
    if title:
        fig.suptitle(title, fontsize=10)
    return fig


def survival_branches(results: dict, kappa_fine=None) -> dict:
    """Each case's survivable nudges per mode *branch*, the modes followed across kappa_co by their shapes.

    ``results`` maps a case to (kappa_co, :class:`graspstab.dynamics.motion.Survival`), whose columns
    are the modes in ascending omega^2 at each kappa_co.  The modes are followed on a fine sweep
    holding those kappa_co (:func:`graspstab.dynamics.linear.follow_modes`, by eigenvector continuity
    as Figures 5-10 follow the eigenvalues), so that column m of the result is one motion at every
    kappa_co.  Returns {case: (kappa_co, size (K, n) m per branch, fine kappa_co, omega^2 (F, n) per
    branch, the branches' names)}.

    Parameters
    ----------
    results : dict
        Case of Table 1 -> (kappa_co (K,) in 1/m, Survival with size
        ``(K, n)``).
    kappa_fine : array_like or None
        The sweep the modes are followed on, 1/m (None: 400 points
        over the range of kappa_co); the values of kappa_co are added.

    Returns
    -------
    dict
        Case -> (kappa_co ``(K,)`` 1/m, size ``(K, n)`` m, fine
        kappa_co ``(F,)`` 1/m, omega^2 ``(F, n)`` s^-2, names: n str).
    """
    out = {}
    for case, (kappa, s) in results.items():
        kappa = np.asarray(kappa, float)
        fine = np.linspace(kappa.min(), kappa.max(), 400) if kappa_fine is None else np.asarray(kappa_fine, float)
        fine = np.union1d(fine, kappa)
        b = dynamics.follow_modes(example_grasp(case, fine, inertia=True))
        at = np.searchsorted(fine, kappa)
        size = np.take_along_axis(s.size, b.order[at], axis=1)  # size[t, m]: branch m's column at kappa[t]
        out[case] = kappa, size, fine, b.omega_squared, b.names
    return out


def survival_figure(results: dict, kappa_fine=None, title: str = ""):
    """The survivable nudge against kappa_co beside each mode's omega^2, one column per case.

    ``results`` maps a case of Table 1 to (kappa_co, :class:`graspstab.dynamics.motion.Survival`).  A colour
    is one mode *branch*, followed across kappa_co by its shape (:func:`survival_branches`) and named
    by its motion in the legend under its case.  Top: the largest surviving nudge along each mode
    (mm, log scale; the smallest over the modes in black; a cross at the bottom where none
    survives, a triangle at the top where the largest size tried survived).  Bottom: each branch's
    omega^2 of H v = omega^2 M0 v (s^-2, symmetric log scale, linear within +-100), the grasp
    unstable where the smallest is below zero (shaded).

    Parameters
    ----------
    results : dict
        Case -> (kappa_co, Survival), as in :func:`survival_branches`.
    kappa_fine : array_like or None
        The sweep the modes are followed on, 1/m, as in
        :func:`survival_branches`.
    title : str
        The figure's title (none when empty).

    Returns
    -------
    matplotlib.figure.Figure
        Up to 3 cases a row, 10 in wide: nudge sizes in mm, omega^2 in
        s^-2, kappa_co in 1/m.
    """
    cases = list(results)
    cols = min(3, len(cases))
    blocks = int(np.ceil(len(cases) / cols))
    fig, grid = plt.subplots(2 * blocks, cols, figsize=(10.0, 5.6 * blocks + 0.6), facecolor="white",
                             layout="constrained", squeeze=False,
                             gridspec_kw={"height_ratios": (1.5, 1.0) * blocks})
    axes = np.empty((2, len(cases)), dtype=object)
    for c in range(len(cases)):
        axes[0, c], axes[1, c] = grid[2 * (c // cols), c % cols], grid[2 * (c // cols) + 1, c % cols]
        axes[1, c].sharex(axes[0, c])
    used = set(axes.flat)
    for ax in grid.flat:
        if ax not in used:
            ax.axis("off")
    colours = plt.get_cmap("tab10")(np.arange(5))
    tracked = survival_branches(results, kappa_fine)
    for c, case in enumerate(cases):
        _, s = results[case]
        kappa, size, fine, w2, names = tracked[case]
        top, bottom = axes[0, c], axes[1, c]
        low, high = s.low * MM, s.high * MM
        floor = low / 3
        size = size * MM
        for m in range(size.shape[1]):
            shown = np.where(size[:, m] > 0, size[:, m], np.nan)
            top.plot(kappa, shown, "-o", color=colours[m], ms=2.5, lw=0.8)
            bottom.plot(fine, w2[:, m], color=colours[m], lw=1.1, label=f"{m + 1}: {names[m]}")
        weakest = size.min(1)
        top.plot(kappa, np.where(weakest > 0, weakest, np.nan), "-", color="black", lw=1.8, label="weakest mode")
        none = weakest == 0
        if none.any():
            top.plot(kappa[none], np.full(np.count_nonzero(none), floor), "x", color=UNSTABLE_COLOUR, ms=6,
                     mew=1.5, label="no nudge survives along the weakest mode")
        capped = size.max(1) >= high
        if capped.any():
            top.plot(kappa[capped], np.full(np.count_nonzero(capped), high * 1.6), "^", color="0.4", ms=4,
                     label=f"{high:g} mm survived")
        top.set_yscale("log")
        top.set_ylim(floor / 2, high * 3)
        top.set_title(f"case {case}", fontsize=9)
        smallest = w2.min(1)
        bottom.axhline(0.0, color="0.3", lw=0.8)
        bottom.fill_between(fine, np.minimum(smallest, 0.0), 0.0, color=UNSTABLE_COLOUR, alpha=0.25, lw=0)
        bottom.set_yscale("symlog", linthresh=100.0)
        bottom.set_xlabel(r"$\kappa_{co}$ (1/m)", fontsize=8)
        bottom.legend(loc="upper center", bbox_to_anchor=(0.5, -0.32), fontsize=6.5, frameon=False,
                      title="mode (colour) and its motion", title_fontsize=7)
        for ax in (top, bottom):
            ax.tick_params(labelsize=7)
            ax.grid(True, lw=0.3, alpha=0.5)
        if c % cols == 0:
            top.set_ylabel("largest surviving\nnudge (mm)", fontsize=8)
            bottom.set_ylabel(r"$\omega^2$ of each mode (s$^{-2}$)", fontsize=8)
    seen = {}
    for ax in axes[0]:
        for handle, label in zip(*ax.get_legend_handles_labels(), strict=True):
            seen.setdefault(label, handle)
    fig.legend(list(seen.values()), list(seen), loc="outside lower center", ncols=3, fontsize=8, frameon=False)
    if title:
        fig.suptitle(title, fontsize=10)
    return fig


from ..core.args import check_module  # noqa: E402 - after the definitions it wraps

check_module(globals())
