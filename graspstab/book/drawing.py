"""Drawings of the grasp: the book's stand-ins for the paper's lost Figures 1-4.

The paper's Figure 1 (two objects held by a multi-fingered hand, with its
frames), Figure 2 (the five types of object motion), Figure 3 (the
displacement of the finger position, beta) and Figure 4 (the numerical
example) did not survive.  The drawings here are not copies of them: every
line is computed from a :class:`~graspstab.core.model.Grasp` with the frames of
:mod:`graspstab.core.frames` (eqs 1-2, 7, 12) and the finite motions of
:mod:`graspstab.exact.displacement` (eqs 6, 11, 13, 21) and
:mod:`graspstab.exact.energy` (eq 17.a).

* :func:`draw_grasp` - any single grasp with its frames (Figure 1);
* :func:`example_drawing` - the example of eqs (31)-(35) to scale (Figures 1 and 4);
* :func:`motions_drawing` - the motions alpha_1 .. alpha_5 (Figure 2);
* :func:`finger_shift_drawing` - the fingertip's shift beta on the object (Figure 3).

Everything is drawn in the world frame Sigma_c (origin at the contact point
between the objects, x axis from object 1 to object 2), in millimetres.  A
point x of object i, given in Sigma_oi, is at R_coi^T (x - p_coi) - c_coi
(eqs 2, 7); Sigma_coi is at -c_coi, parallel to Sigma_c.  Each artist carries
a ``gid`` naming what it is (e.g. ``"fingertip:11"``), so that a test can find
it again.  The frame names and symbols are those of the notation page,
:doc:`/book/notation`.
"""

from __future__ import annotations

from typing import NamedTuple

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.lines import Line2D
from matplotlib.patches import Polygon

from .. import paper
from ..core.frames import ObjectFrame, curvature_centre, finger_frame, object_frame, rot, tangent
from ..core.model import Finger, Grasp
from ..errors import GraspError, UsageError
from ..exact import displacement, energy

#: Plot coordinates are millimetres.
MM = 1e3
OBJECT_COLOURS = ("#1f3b73", "#8c1c13")  # object 1, object 2
TIP_COLOURS = {True: ("#f6c177", "#a0601a"), False: ("#9fd8cb", "#23766a")}  # friction: (fill, edge)
TIP_LABELS = {True: "fingertip, rolling (with friction)", False: "fingertip, sliding (frictionless)"}
AXIS_COLOURS = ("#d62728", "#2ca02c")  # frame x axis, y axis
BEFORE = "0.72"  # light grey: the configuration before a motion
ARC_HALF_WIDTH = np.pi / 4  # the bold arcs: +-45 degrees about each contact point
LEGEND_ORDER = ("object 1", "object 2", "fingertip, rolling", "fingertip, sliding", "spring", "contact", "virtual",
                "frame x", "frame y", "")


def moved(obj: ObjectFrame, alpha, x) -> np.ndarray:
    """Points x (..., 2) of object ``obj``, given in Sigma_c (m), after the finite motion alpha of eq (6).

    The centre -c_coi of the contact circle moves by delta x_coi and the
    object turns by delta zeta_coi about it:
    X -> (-c_coi + delta x_coi) + Rot(delta zeta_coi) (X + c_coi).

    Parameters
    ----------
    obj : ObjectFrame
        The object's frames, e.g. of :func:`object_pose`.
    alpha : array_like
        alpha_1 .. alpha_5 of eq (6), shape ``(5,)``: m, m, rad, m, m.
    x : array_like
        Points of the object in Sigma_c, shape ``(..., 2)``, m.

    Returns
    -------
    numpy.ndarray
        The points moved, shape ``(..., 2)``, m, in Sigma_c.
    """
    dx, dzeta = displacement.object_contact_displacement(alpha, obj)
    return -obj.co_c_co + dx + np.einsum("ij,...j->...i", rot(dzeta), np.asarray(x, float) + obj.co_c_co)


def object_pose(grasp: Grasp, i: int) -> ObjectFrame:
    """Where object i (0 or 1) of a single grasp sits in Sigma_c: its frame (eqs 2, 7).

    Parameters
    ----------
    grasp : Grasp
        A single grasp (no batch).
    i : int
        The object, 0 or 1.

    Returns
    -------
    ObjectFrame
        Its frames (:func:`graspstab.core.frames.object_frame`).

    Raises
    ------
    GraspError
        When ``grasp`` is a batch.
    """
    if grasp.batch_shape != ():
        raise GraspError("", f"a drawing shows one grasp; this one is a batch of shape {grasp.batch_shape}")
    return object_frame(grasp, i)


class FingerGeometry(NamedTuple):
    """Finger j on object i in Sigma_c (m): its contact, Sigma_cij and Sigma_fij (eqs 1-2)."""

    contact: np.ndarray  # the contact point
    normal: np.ndarray  # the object's outward normal there
    axes: np.ndarray  # columns: x, y axes of Sigma_cij and Sigma_fij, R_coi^T [n, t]
    centre: np.ndarray  # Sigma_cij: centre of the object's circle of curvature there
    tip_centre: np.ndarray  # Sigma_fij: centre of the fingertip's circle
    kappa_c: float  # the object's curvature there, 1/m
    kappa_f: float  # the fingertip's curvature, 1/m


#: A flat fingertip's pad is this thick, and a spring this long, in units of the scene's size.
PAD, SPRING = 0.6, 2.5


def spring_ends(g: FingerGeometry, size: float):
    """Where finger g's spring starts (on the fingertip, away from the contact) and ends (at the hand).

    Parameters
    ----------
    g : FingerGeometry
        The finger, of :func:`finger_geometry`.
    size : float
        The scene's decoration length, m (a tenth of the grasp's
        extent): a flat tip's pad is 0.6 of it thick, the spring 2.5
        long.

    Returns
    -------
    start, end : numpy.ndarray
        Shape ``(2,)`` each, m, in Sigma_c: the fingertip's centre (a
        flat tip: its pad's back; a concave tip: the contact), then
        the spring's far end along the normal.
    """
    start = g.contact + g.normal * (PAD * size if g.kappa_f == 0 else max(1 / g.kappa_f, 0.0))
    return start, start + SPRING * size * g.normal


def finger_geometry(pose: ObjectFrame, finger: Finger) -> FingerGeometry:
    """Where a finger and its frames are, in Sigma_c.

    Parameters
    ----------
    pose : ObjectFrame
        The frames of the finger's object (:func:`object_pose`).
    finger : Finger
        A finger of that object (one grasp, no batch).

    Returns
    -------
    FingerGeometry
        The contact, normal, axes and the two centres in Sigma_c (m;
        a centre of a flat surface at infinity), the curvatures 1/m.
    """
    n = pose.direction_in_c(finger.normal)
    kc, kf = float(finger.curvature), float(finger.finger_curvature)
    contact = pose.point_in_c(finger.position)
    far = np.full(2, np.inf)  # a flat surface has its centre of curvature at infinity
    centre = pose.point_in_c(curvature_centre(finger.position, finger.normal, kc)) if kc != 0 else far
    return FingerGeometry(contact=contact, normal=n, axes=np.stack([n, tangent(n)], -1), centre=centre,
                          tip_centre=contact + n / kf if kf != 0 else far, kappa_c=kc, kappa_f=kf)


def finger_name(grasp: Grasp, i: int, j: int) -> str:
    """The finger's name, or "{i+1}{j+1}" when it has none.

    Parameters
    ----------
    grasp : Grasp
        The grasp.
    i, j : int
        The object (0 or 1) and the finger's index on it, from 0.

    Returns
    -------
    str
        The name.
    """
    return grasp.objects[i].fingers[j].name or f"{i + 1}{j + 1}"


# -- small geometric pieces (m) ------------------------------------------------
def _angle(v) -> float:
    return float(np.arctan2(v[1], v[0]))


def _arc(centre, radius, a0, a1, n=61) -> np.ndarray:
    """Points of the circle arc about centre from angle a0 to a1."""
    a = np.linspace(a0, a1, n)
    return np.asarray(centre) + abs(radius) * np.stack([np.cos(a), np.sin(a)], -1)


def _contact_arc(centre, point, half_width=ARC_HALF_WIDTH) -> np.ndarray:
    """The arc about centre through point, +-half_width about it (concave contacts alike)."""
    d = np.asarray(point) - centre
    a = _angle(d)
    return _arc(centre, np.hypot(*d), a - half_width, a + half_width)


def _circle(centre, radius, n=241) -> np.ndarray:
    return _arc(centre, radius, 0.0, 2 * np.pi, n)


def _spring(start, direction, length, width, teeth=6) -> np.ndarray:
    """A zig-zag spring from start along the unit direction, with a base bar at its far end."""
    s = np.concatenate([[0.0, 0.2], np.linspace(0.2, 0.85, 2 * teeth + 1)[1:-1], [0.85, 1.0]])
    side = np.zeros_like(s)
    side[2:-2] = width * np.resize([1.0, -1.0], s.size - 4)
    d = np.asarray(direction)
    t = tangent(d)
    coil = start + np.outer(s * length, d) + np.outer(side, t)
    end = start + length * d
    bar = end + np.outer([-1.6 * width, 1.6 * width], t)
    return np.concatenate([coil, [[np.nan, np.nan]], bar])


def _mm(points) -> tuple[np.ndarray, np.ndarray]:
    p = np.asarray(points) * MM
    return p[..., 0], p[..., 1]


def _style(ax, title=None, fontsize=9):
    ax.set_facecolor("white")
    ax.set_aspect("equal")
    ax.set_xlabel(r"$x$ in $\Sigma_c$ (mm)", fontsize=fontsize)
    ax.set_ylabel(r"$y$ in $\Sigma_c$ (mm)", fontsize=fontsize)
    ax.tick_params(labelsize=fontsize - 1)
    ax.grid(True, lw=0.3, alpha=0.4)
    if title:
        ax.set_title(title, fontsize=fontsize + 1)


class _Frame(NamedTuple):
    """A frame to draw: origin (m), axes (columns x, y), name, where its label would like to be."""

    origin: np.ndarray
    axes: np.ndarray
    name: str
    away: tuple | None = None  # preferred label direction (default: between the negative axes)
    distance: float | None = None  # label distance from the origin, m (default 1.3 arrow lengths)


def _draw_frames(ax, frames: list[_Frame], length: float, points=(), fontsize=8, label_scale=1.0):
    """Frame arrows (x red, y green, ``length`` m) and their labels Sigma_name.

    Each label goes at its distance from the frame's origin, in the one of 24
    directions that keeps it clearest of every arrow, of the given ``points``
    (m) and of the labels placed before it, its preferred direction first
    among nearly equal ones (a label is taken to be about 0.9 x 0.45 arrow
    lengths: the decorations scale with the grasp, the text does not; times
    ``label_scale`` in a drawing that shows more than the grasp).
    """
    tips = [f.origin + f.axes.T * length for f in frames]
    along = np.linspace(0.0, 1.0, 5)[:, None, None]
    obstacles = [np.reshape(f.origin + along * (t - f.origin), (-1, 2)) for f, t in zip(frames, tips, strict=True)]
    obstacles = np.vstack(obstacles + [np.reshape(points, (-1, 2))])
    placed = np.empty((0, 2))
    directions = np.linspace(0.0, 2 * np.pi, 24, endpoint=False)
    ring = np.stack([np.cos(directions), np.sin(directions)], -1)

    def clearance(candidates, others, box):  # > 1: a label box (about 0.9 x 0.45 arrow lengths) stays clear
        if not len(others):
            return np.full(len(candidates), np.inf)
        d = np.abs(candidates[:, None, :] - others[None, :, :]) / (np.asarray(box) * length)
        return np.min(np.max(d, axis=-1), axis=1)

    for f, t in zip(frames, tips, strict=True):
        o = f.origin * MM
        for k, colour in enumerate(AXIS_COLOURS):
            ax.annotate("", xy=t[k] * MM, xytext=o, gid=f"frame:{f.name}:{'xy'[k]}",
                        arrowprops={"arrowstyle": "-|>", "color": colour, "lw": 1.1, "shrinkA": 0,
                                    "shrinkB": 0, "mutation_scale": 7})
        away = -(f.axes[:, 0] + f.axes[:, 1]) if f.away is None else np.asarray(f.away, float)
        away = away / np.hypot(*away)
        candidates = f.origin + ring * (1.3 * length if f.distance is None else f.distance)
        score = np.minimum(clearance(candidates, obstacles, (0.5 * label_scale, 0.25 * label_scale)),
                           clearance(candidates, placed, (0.95 * label_scale, 0.5 * label_scale)))
        best = candidates[np.argmax(np.minimum(score, 1.3) + 0.25 * (ring @ away))]
        placed = np.vstack([placed, best])
        ax.text(*(best * MM), rf"$\Sigma_{{{f.name}}}$", fontsize=fontsize, ha="center", va="center",
                gid=f"label:{f.name}", bbox={"boxstyle": "round,pad=0.1", "fc": "white", "ec": "none", "alpha": 0.75})
        ax.update_datalim(np.vstack([o, t * MM, best * MM]))  # annotations and texts do not widen the view


def _extent(grasp: Grasp) -> float:
    """How far the grasp's contacts, fingertips and object frames reach from Sigma_c (m)."""
    points = [np.zeros(2)]
    for i, obj in enumerate(grasp.objects):
        pose = object_pose(grasp, i)
        points.append(pose.point_in_c(np.zeros(2)))
        points += [finger_geometry(pose, f).tip_centre for f in obj.fingers if f.finger_curvature != 0]
        points += [finger_geometry(pose, f).contact for f in obj.fingers]
    extent = float(np.max(np.abs(np.array(points))))
    return extent if extent > 0 else 1e-2


def _scene_size(grasp: Grasp) -> float:
    """A length (m) for the decorations: a tenth of the grasp's extent about Sigma_c."""
    return 0.1 * _extent(grasp)


def draw_grasp(grasp: Grasp, ax=None, virtual_radius=None, frames=True, outlines=None, extra_frames=(),
               extra_points=(), label_scale=1.0):
    """Draw a single grasp in Sigma_c, to scale, in mm (the paper's Figure 1); returns the Figure.

    For each object: bold arcs (+-45 degrees) of its circles of curvature at
    every contact (a straight piece where the object is flat), centred at oi p_coi and oi p_cij of eq (2) and placed in
    Sigma_c by R_coi^T (x - p_coi) - c_coi (eqs 2, 7).  For each finger: the
    fingertip's circle, radius 1/kappa_fij about Sigma_fij = Sigma_cij +
    kappa~_ij^{-1} n (eq 2), tangent to the object's circle at the contact;
    a flat fingertip as a pad tangent at the contact; a zig-zag spring (eq 5)
    from the fingertip's centre (or the pad) along the normal; the contact
    point.  Frames whose origin is a centre of curvature at infinity (a flat
    surface's) are left out.  Fingertips with friction (rolling) and without (sliding)
    have their own colours.  With ``frames`` the frames of section 2.2 are
    drawn (x axis red, y axis green): Sigma_c, Sigma_coi, Sigma_oi, Sigma_cij,
    Sigma_fij.  ``virtual_radius`` (m) adds for each object the dashed circle
    of that radius about Sigma_oi on which the example's contacts lie (eq 32).
    ``outlines`` maps an object index (0, 1) to a polyline (k, 2) in that
    object's own frame, drawn as its outline (the model itself knows each body
    only at its contacts).  The circle of curvature at the contact between the
    objects is drawn only as far as the grasp reaches, and its centre's frame
    Sigma_coi only when it lies within three times that reach.
    ``ax`` is an existing Axes to draw in (otherwise a new 10 x 5.5 inch figure).
    ``extra_frames`` (``_Frame`` records) are drawn and labelled with the others, and
    ``extra_points`` (m) kept clear of the labels: what a caller adds around the grasp
    (``label_scale`` > 1 when that widens the view, so that the text takes more of it).

    Parameters
    ----------
    grasp : Grasp
        A single grasp (no batch), SI units.
    ax : matplotlib.axes.Axes or None
        The axes drawn in (None: a new figure).
    virtual_radius : float or None
        The radius of the virtual circles, m (None: none drawn).
    frames : bool
        Whether to draw the frames.
    outlines : dict or None
        Object index (0, 1) -> its outline, shape ``(k, 2)``, m, in
        Sigma_oi.
    extra_frames : sequence of _Frame
        More frames, drawn and labelled with the others.
    extra_points : array_like
        Points (m, Sigma_c), shape ``(..., 2)``, kept clear of labels.
    label_scale : float
        Enlargement of the frame labels' room (dimensionless).

    Returns
    -------
    matplotlib.figure.Figure
        The figure of ``ax``; axes in mm, in Sigma_c.

    Raises
    ------
    GraspError
        When ``grasp`` is a batch.
    """
    if grasp.batch_shape != ():
        raise GraspError("", f"draw_grasp needs a single grasp; this one holds a batch of shape "
                         f"{grasp.batch_shape}: pick one with grasp.item(index)")
    if ax is None:
        _, ax = plt.subplots(figsize=(10.0, 5.5), facecolor="white", layout="constrained")
    size = _scene_size(grasp)
    used, frame_list, points = set(), [], [np.zeros(2)]

    def once(label):  # each kind of line once in the legend
        if label in used:
            return None
        used.add(label)
        return label

    for i, obj in enumerate(grasp.objects):
        pose = object_pose(grasp, i)
        colour = OBJECT_COLOURS[i]
        label = f"object {i + 1}: its circles of curvature"
        reach = _extent(grasp)
        radius = abs(1.0 / float(pose.kappa_co))
        arc = _contact_arc(-pose.co_c_co, np.zeros(2), half_width=min(ARC_HALF_WIDTH, 0.8 * reach / radius))
        if outlines is not None and i in outlines:
            ax.plot(*_mm(pose.point_in_c(np.asarray(outlines[i], float))), color=colour, lw=1.0, alpha=0.7,
                    label=once(f"object {i + 1}: outline"), gid=f"outline:{i + 1}")
        ax.plot(*_mm(arc), color=colour, lw=2.6, solid_capstyle="round", label=once(label), gid=f"object_arc:{i + 1}")
        if virtual_radius is not None:
            ax.plot(*_mm(_circle(pose.point_in_c(np.zeros(2)), virtual_radius)), color="0.6", lw=0.9, ls="--", zorder=1,
                    label=once(rf"virtual circle, radius $r$ = {virtual_radius * MM:g} mm (eq 32)"),
                    gid=f"virtual_circle:{i + 1}")
        for j, finger in enumerate(obj.fingers):
            name = finger_name(grasp, i, j)
            g = finger_geometry(pose, finger)
            t = g.axes[:, 1]
            if g.kappa_c != 0:
                surface = _contact_arc(g.centre, g.contact)
            else:  # a flat face: a straight piece of it
                surface = g.contact + np.outer(np.linspace(-1.0, 1.0, 3) * 1.8 * size, t)
            ax.plot(*_mm(surface), color=colour, lw=2.6, solid_capstyle="round", label=once(label),
                    gid=f"object_arc:{name}")
            fill, edge = TIP_COLOURS[finger.friction]
            pad = PAD * size  # thickness of a flat fingertip's pad
            if g.kappa_f == 0:  # a flat fingertip: a pad, tangent to the object at the contact
                corners = g.contact + np.array([[-1.2, 0.0], [1.2, 0.0], [1.2, 1.0], [-1.2, 1.0]]) @ np.stack(
                    [t * size, g.normal * pad])
                ax.add_patch(Polygon(np.column_stack(_mm(corners)), closed=True, fc=fill, ec=edge, lw=1.0,
                                     zorder=1.5, label=once(TIP_LABELS[finger.friction]), gid=f"fingertip:{name}"))
            elif g.kappa_f > 0:
                ax.add_patch(Polygon(np.column_stack(_mm(_circle(g.tip_centre, 1 / g.kappa_f))), closed=True,
                                     fc=fill, ec=edge, lw=1.0, zorder=1.5, label=once(TIP_LABELS[finger.friction]),
                                     gid=f"fingertip:{name}"))
            else:  # a concave fingertip: its arc only
                ax.plot(*_mm(_contact_arc(g.tip_centre, g.contact)), color=edge, lw=2.0,
                        label=once(TIP_LABELS[finger.friction]), gid=f"fingertip:{name}")
            start, _ = spring_ends(g, size)
            ax.plot(*_mm(_spring(start, g.normal, SPRING * size, 0.25 * size)), color="0.35", lw=0.9,
                    label=once("spring (eq 5)"), gid=f"spring:{name}")
            ax.plot(*_mm(g.contact), "o", color="black", ms=3.5, zorder=4, label=once("contact point"),
                    gid=f"contact:{name}")
            points.append(g.contact)
            if g.kappa_c != 0:  # a flat face has no Sigma_cij (its centre is at infinity)
                frame_list.append(_Frame(g.centre, g.axes, f"c{name}"))
            if g.kappa_f != 0:  # nor has a flat fingertip a Sigma_fij
                frame_list.append(_Frame(g.tip_centre, g.axes, f"f{name}", away=-g.axes[:, 1],
                                         distance=abs(1 / g.kappa_f) + 0.9 * size))  # beside the fingertip
        if radius <= 3 * reach:
            frame_list.append(_Frame(-pose.co_c_co, np.eye(2), f"co{i + 1}", away=(-pose.gamma, 1.0)))
        frame_list.append(_Frame(pose.point_in_c(np.zeros(2)), pose.o_R_co.T, f"o{i + 1}"))
    ax.plot(0.0, 0.0, "o", color="black", ms=3.5, zorder=4, label=once("contact point"), gid="contact:objects")
    if frames:
        frame_list += list(extra_frames)
        points = points + [np.asarray(p, float) for p in np.reshape(extra_points, (-1, 2))]
        _draw_frames(ax, [_Frame(np.zeros(2), np.eye(2), "c", away=(0.3, -1.0)), *frame_list], size, points,
                     label_scale=label_scale)
        for k, colour in enumerate(AXIS_COLOURS):
            ax.plot([], [], color=colour, marker=">", ms=4, lw=1.1, label=f"frame {'xy'[k]} axis")
    _style(ax)
    ax.set_adjustable("datalim")
    ax.margins(0.06)
    ax.autoscale_view()
    handles, labels = ax.get_legend_handles_labels()
    order = sorted(range(len(labels)), key=lambda k: [labels[k].startswith(w) for w in LEGEND_ORDER].index(True))
    ax.legend([handles[k] for k in order], [labels[k] for k in order], loc="upper left", bbox_to_anchor=(1.01, 1.0),
              fontsize=8, frameon=False)
    return ax.figure


def example_drawing(case: int = 2, kappa_co: float = 30.0, **overrides):
    """The example of eqs (31)-(35) to scale: the paper's Figures 1 and 4; returns the Figure.

    :func:`draw_grasp` of :func:`graspstab.paper.example.example_grasp` (case of
    Table 1, ``kappa_co`` in 1/m, overrides of eq 35) with the virtual circle
    of radius r of eq (32); fingers with friction (rolling) and without
    (sliding) are told apart by the fingertip's colour.

    Parameters
    ----------
    case : int
        The case of Table 1, 1 to 6.
    kappa_co : float
        The objects' curvature at their contact, 1/m.
    \\*\\*overrides : float
        Values of eq (35) to replace (SI units), as in
        :func:`graspstab.paper.example.example_grasp`.

    Returns
    -------
    matplotlib.figure.Figure
        The drawing, 10 x 5.5 in, axes in mm.
    """
    grasp = paper.example_grasp(case, kappa_co, **overrides)
    r = float(overrides.get("r", paper.PARAMETERS["r"]))
    fig = draw_grasp(grasp, virtual_radius=r)
    between = "with friction" if grasp.object_friction else "frictionless"
    fig.axes[0].set_title(f"The example of eqs (31)-(35), case {case}, to scale: "
                          rf"$\kappa_{{co}}$ = {kappa_co:g} 1/m, contact between the objects {between}",
                          fontsize=10)
    return fig


# -- Figure 1: the hand -----------------------------------------------------------
class HandGeometry(NamedTuple):
    """A planar hand for :func:`hand_drawing`, in Sigma_c (m): a palm and a two-link finger per spring."""

    palm: np.ndarray  # (4, 2) corners of the palm
    base: np.ndarray  # Sigma_b: the palm's centre
    finger_bases: np.ndarray  # (F, 2) where each finger leaves the palm
    knuckles: np.ndarray  # (F, 2) the joint between each finger's two links
    wrists: np.ndarray  # (F, 2) the far end of each finger's spring, where its links hold it
    names: tuple  # the fingers' names, in the order of grasp.fingers


def hand_geometry(grasp: Grasp) -> HandGeometry:
    """A hand that holds the grasp: its fingers end at the springs of :func:`draw_grasp`.

    Each finger's spring runs from the fingertip's centre (Sigma_fij, eq 2) along
    the object's outward normal, 2.5 decoration sizes long (as drawn by
    :func:`draw_grasp`); two links of equal length join its far end to the palm,
    which lies below everything, the fingers leaving it from left to right, a
    higher spring further out so that no finger crosses another.  Each knuckle
    is above the palm and, of the two places the two-link chain allows, the
    one away from the contact between the objects.  Only the
    fingertips and springs come from the model; the links show how a hand could
    hold them.

    Parameters
    ----------
    grasp : Grasp
        A single grasp (no batch).

    Returns
    -------
    HandGeometry
        The palm ``(4, 2)``, its centre ``(2,)``, and per finger (F in
        all) its base, knuckle and wrist ``(F, 2)``: m, in Sigma_c;
        and the F names.
    """
    size = _scene_size(grasp)
    wrists, names = [], []
    for i, j, finger in ((i, j, f) for i, obj in enumerate(grasp.objects) for j, f in enumerate(obj.fingers)):
        g = finger_geometry(object_pose(grasp, i), finger)
        wrists.append(spring_ends(g, size)[1])
        names.append(finger_name(grasp, i, j))
    wrists = np.array(wrists)
    reach = _extent(grasp)
    bottom = min(float(np.min(wrists[:, 1])), -reach) - 3.0 * size
    width = max(float(np.ptp(wrists[:, 0])) + 4.0 * size, 8.0 * size)
    centre_x = float(np.mean(wrists[:, 0]))
    # left to right along the palm, higher wrists further out, so that no finger crosses another
    order = np.argsort(wrists[:, 0] + np.sign(wrists[:, 0] - centre_x) * (wrists[:, 1] - bottom), kind="stable")
    xs = np.empty(len(wrists))
    xs[order] = centre_x + np.linspace(-0.4, 0.4, len(wrists)) * width if len(wrists) > 1 else centre_x
    bases = np.column_stack([xs, np.full(len(wrists), bottom)])
    knuckles = []
    for b, w in zip(bases, wrists, strict=True):
        d = w - b
        length = np.hypot(*d)
        half = 0.5 * length
        link = 0.62 * length  # each link a little longer than half the distance: the finger bends
        side = np.array([-d[1], d[0]]) / length
        mid = b + 0.5 * d
        h = np.sqrt(max(link**2 - half**2, 0.0))
        k1, k2 = mid + h * side, mid - h * side
        above = [k for k in (k1, k2) if k[1] > bottom + 0.5 * size]  # a knuckle clear of the palm
        knuckles.append(max(above or [k1, k2], key=lambda k: np.hypot(*k)))  # then the one away from Sigma_c
    palm = np.array([[centre_x - 0.55 * width, bottom - 2.5 * size], [centre_x + 0.55 * width, bottom - 2.5 * size],
                     [centre_x + 0.55 * width, bottom], [centre_x - 0.55 * width, bottom]])
    return HandGeometry(palm, np.array([centre_x, bottom - 1.25 * size]), bases, np.array(knuckles), wrists,
                        tuple(names))


def hand_drawing(case: int = 2, kappa_co: float = 30.0, **overrides):
    """The paper's Figure 1: two objects held by a multi-fingered hand, with the frames of section 2.2.

    The example of eqs (31)-(35) (a case of Table 1, ``kappa_co`` in 1/m,
    overrides of eq 35) drawn by :func:`draw_grasp`, held by the hand of
    :func:`hand_geometry` with the base frame Sigma_b at its palm.  Returns the Figure.

    Parameters
    ----------
    case : int
        The case of Table 1, 1 to 6.
    kappa_co : float
        The objects' curvature at their contact, 1/m.
    \\*\\*overrides : float
        Values of eq (35) to replace (SI units).

    Returns
    -------
    matplotlib.figure.Figure
        The drawing, 10 x 6.2 in, axes in mm.
    """
    grasp = paper.example_grasp(case, kappa_co, **overrides)
    hand = hand_geometry(grasp)
    links = [np.linspace(a, b, 9) for a, b in zip(hand.finger_bases, hand.knuckles, strict=True)]
    links += [np.linspace(a, b, 9) for a, b in zip(hand.knuckles, hand.wrists, strict=True)]
    size = _scene_size(grasp)
    base = _Frame(hand.base, np.eye(2), "b", away=(1.0, 0.0), distance=2.0 * size)
    _, ax = plt.subplots(figsize=(10.0, 6.2), facecolor="white", layout="constrained")
    ax.add_patch(Polygon(hand.palm * MM, closed=True, fc="#e9e4dc", ec="#7a6f60", lw=1.2, zorder=1,
                         label="palm of the hand", gid="palm"))
    for k, name in enumerate(hand.names):
        chain = np.array([hand.finger_bases[k], hand.knuckles[k], hand.wrists[k]])
        ax.plot(*_mm(chain), color="#7a6f60", lw=5.0, solid_capstyle="round", zorder=1.2, alpha=0.85,
                label="finger links (not in the model)" if k == 0 else None, gid=f"finger_links:{name}")
        ax.plot(*_mm(chain[:2]), "o", color="#5b5247", ms=5, zorder=1.3, gid=f"joints:{name}")
    draw_grasp(grasp, ax=ax, virtual_radius=float(overrides.get("r", paper.PARAMETERS["r"])),
               extra_frames=[base], extra_points=np.vstack(links + [hand.palm]), label_scale=2.0)
    ax.set_title("Figure 1: two objects held by a four-fingered hand (the example of eqs (31)-(35), case "
                 rf"{case}, $\kappa_{{co}}$ = {kappa_co:g} 1/m), to scale", fontsize=10)
    return ax.figure


# -- Figure 2 ----------------------------------------------------------------------
#: alpha_k = amount e_k of motions_drawing: m, m, rad, m, m.
MOTION_AMOUNTS = (0.004, 0.004, 0.3, 0.008, 0.008)
MOTION_TITLES = (r"$\alpha_1$: shift along x", r"$\alpha_2$: shift along y", r"$\alpha_3$: turn about $\Sigma_c$",
                 r"$\alpha_4$: arc rolled/slid on object 1", r"$\alpha_5$: arc rolled/slid on object 2")


def motions_drawing(kappa_co: float = 30.0, amounts=None):
    """The five motion parameters alpha_1 .. alpha_5 (the paper's Figure 2); returns the Figure.

    Five panels, each the two objects of the example (eqs 31-35) before (grey)
    and after (colour) the finite motion alpha = amount_k e_k: each object's
    circle of curvature at the contact between the objects (centre Sigma_coi),
    its virtual circle of radius r, its finger contacts and a marker line from
    Sigma_oi to its first finger contact, all moved rigidly by eq (6) from
    :func:`graspstab.exact.displacement.object_contact_displacement`:
    X -> (-c_coi + delta x_coi) + Rot(delta zeta_coi) (X + c_coi).
    ``amounts`` (5 numbers: m, m, rad, m, m) default to :data:`MOTION_AMOUNTS`.

    Parameters
    ----------
    kappa_co : float
        The objects' curvature at their contact, 1/m.
    amounts : array_like or None
        Shape ``(5,)``: the amount of each alpha_k, m, m, rad, m, m.

    Returns
    -------
    matplotlib.figure.Figure
        A 2 x 3 grid (five panels and a legend), 10 x 5 in, axes in
        mm.

    Raises
    ------
    UsageError
        When ``amounts`` is not 5 numbers.
    """
    amounts = np.asarray(MOTION_AMOUNTS if amounts is None else amounts, float)
    if amounts.shape != (5,):
        raise UsageError("amounts", f"one number per alpha_1 .. alpha_5 (got shape {amounts.shape})")
    grasp = paper.example_grasp(1, kappa_co)
    r = paper.PARAMETERS["r"]
    fig, axes = plt.subplots(2, 3, figsize=(10.0, 5.0), facecolor="white", layout="constrained",
                             sharex=True, sharey=True)
    parts = []  # per object: name -> (points in Sigma_c, plot style)
    for i, obj in enumerate(grasp.objects):
        pose = object_pose(grasp, i)
        centre, origin = -pose.co_c_co, pose.point_in_c(np.zeros(2))
        contacts = np.array([pose.point_in_c(f.position) for f in obj.fingers])
        parts.append((pose, {
            "contact_circle": (_circle(centre, 1 / float(pose.kappa_co)), {"lw": 1.6}),
            "virtual_circle": (_circle(origin, r), {"lw": 0.9, "ls": "--"}),
            "marker": (np.array([origin, contacts[0]]), {"lw": 2.0}),
            "finger_contacts": (contacts, {"ls": "none", "marker": "o", "ms": 4}),
            "centre": (centre[None], {"ls": "none", "marker": "+", "ms": 7, "mew": 1.4}),
        }))
    for k, (ax, amount) in enumerate(zip(axes.flat[:5], amounts, strict=True)):
        alpha = np.zeros(5)
        alpha[k] = amount
        for i, (pose, shapes) in enumerate(parts):
            for name, (points, style) in shapes.items():
                ax.plot(*_mm(points), color=BEFORE, gid=f"before:{i + 1}:{name}", **style)
                ax.plot(*_mm(moved(pose, alpha, points)), color=OBJECT_COLOURS[i], gid=f"after:{i + 1}:{name}",
                        **style)
        ax.plot(0.0, 0.0, "x", color="black", ms=6, gid="sigma_c")
        unit = "rad" if k == 2 else "mm"
        value = amount if k == 2 else amount * MM
        _style(ax, f"{MOTION_TITLES[k]} = {value:g} {unit}", fontsize=8)
        ax.tick_params(labelbottom=True, labelleft=True)
    legend_ax = axes.flat[5]
    legend_ax.axis("off")
    axes.flat[0].margins(0.04)
    handles = [Line2D([], [], color=BEFORE, lw=1.6, label="before the motion"),
               Line2D([], [], color=OBJECT_COLOURS[0], lw=1.6, label="after: object 1"),
               Line2D([], [], color=OBJECT_COLOURS[1], lw=1.6, label="after: object 2"),
               Line2D([], [], color="0.3", lw=1.6, label=r"circle of curvature at the objects' contact"),
               Line2D([], [], color="0.3", lw=0.9, ls="--", label=rf"virtual circle, radius $r$ = {r * MM:g} mm"),
               Line2D([], [], color="0.3", lw=2.0, label=r"marker: $\Sigma_{oi}$ to the first finger contact"),
               Line2D([], [], color="0.3", ls="none", marker="o", ms=4, label="finger contact points"),
               Line2D([], [], color="0.3", ls="none", marker="+", ms=7, mew=1.4,
                      label=r"$\Sigma_{coi}$: centre of that circle"),
               Line2D([], [], color="black", ls="none", marker="x", ms=6, label=r"$\Sigma_c$ (fixed)")]
    legend_ax.legend(handles=handles, loc="center", fontsize=8, frameon=False)
    fig.suptitle(rf"The five motion parameters of eq (6), example of eqs (31)-(35), $\kappa_{{co}}$ = {kappa_co:g} 1/m")
    return fig


# -- Figure 3 ----------------------------------------------------------------------
def turn_about_finger_centre(zeta: float, frame) -> np.ndarray:
    """The alpha (eq 6) that turns object i by zeta about Sigma_cij and leaves Sigma_cij in place.

    alpha = [(Rot(zeta) - I)(c_coi - p_cij), zeta, 0, 0]: then delta zeta_coi
    = zeta (6.b) and delta x_cij = 0 (11.a).

    Parameters
    ----------
    zeta : float
        The turn, rad.
    frame : FingerFrame
        The finger's frames
        (:func:`graspstab.core.frames.finger_frame`), one grasp.

    Returns
    -------
    numpy.ndarray
        alpha, shape ``(5,)``: m, m, rad, m, m (the last two 0).
    """
    shift = (rot(zeta) - np.eye(2)) @ (frame.obj.co_c_co - frame.co_p_c)
    return np.array([shift[0], shift[1], zeta, 0.0, 0.0])


def _finger_shift_panel(ax, case: int, kappa_co: float, zeta: float) -> np.ndarray:
    """Panel of :func:`finger_shift_drawing` for finger 11 of a case; returns the points (mm) to keep in view."""
    grasp = paper.example_grasp(case, kappa_co)
    pose, finger = object_pose(grasp, 0), grasp.objects[0].fingers[0]
    frame, g = finger_frame(grasp, 0, finger), finger_geometry(pose, finger)
    alpha = turn_about_finger_centre(zeta, frame)
    rolling = finger.friction
    beta = float(displacement.rolling_beta(alpha, frame) if rolling else energy.sliding_beta(alpha, frame))
    dx_c, dzeta = displacement.finger_contact_displacement(alpha, frame)
    centre = g.centre + g.axes @ dx_c  # Sigma_c11 after the motion (eq 11.a)
    tip = g.tip_centre + g.axes @ displacement.finger_displacement(alpha, beta, frame)  # eq (13)
    rc, rf, a0 = 1 / g.kappa_c, 1 / g.kappa_f, _angle(g.normal)
    contact = centre + (tip - centre) * rc / (rc + rf)
    fill, edge = TIP_COLOURS[rolling]
    # the object: its circle at the finger and a mark on it, before and after
    mark = np.array([g.centre, g.contact])
    ax.plot(*_mm(_circle(g.centre, rc)), color=BEFORE, lw=1.4, gid="before:object_circle")
    ax.plot(*_mm(mark), color=BEFORE, lw=1.6, gid="before:mark")
    ax.plot(*_mm(moved(pose, alpha, _circle(g.centre, rc))), color=OBJECT_COLOURS[0], lw=1.8,
            label="object 1: its circle of curvature at finger 11", gid="after:object_circle")
    ax.plot(*_mm(moved(pose, alpha, mark)), color=OBJECT_COLOURS[0], lw=1.6, ls=":",
            label=r"mark on the object (turns by $\zeta$)", gid="after:mark")
    # the fingertip before and after, and its direction from Sigma_c11
    ax.add_patch(Polygon(np.column_stack(_mm(_circle(g.tip_centre, rf))), closed=True, fc="0.93", ec=BEFORE,
                         lw=1.2, label="fingertip before", gid="before:fingertip"))
    ax.add_patch(Polygon(np.column_stack(_mm(_circle(tip, rf))), closed=True, fc=fill, ec=edge, lw=1.2, alpha=0.9,
                         label=TIP_LABELS[rolling] + ", after", gid="after:fingertip"))
    for p, colour, gid in ((g.tip_centre, BEFORE, "before:tip_centre"), (tip, edge, "after:tip_centre")):
        ax.plot(*_mm(np.array([centre, p])), color=colour, lw=0.9, ls="--")
        ax.plot(*_mm(p), "o", color=colour, ms=3.5, gid=gid)
    ax.plot(*_mm(centre), "+", color="black", ms=9, mew=1.5, gid="sigma_c11")
    ax.annotate(r"$\Sigma_{c11}$", centre * MM, xytext=(6, -12), textcoords="offset points", fontsize=9)
    ax.plot(*_mm(contact), "o", color="black", ms=4, zorder=5, label="contact point after", gid="after:contact")
    # the arcs between the old and the new contact point, on the object and on the fingertip
    lengths = rc * abs(float(dzeta) - beta) * MM, rf * abs(beta) * MM
    for arc, gid in ((_arc(centre, rc, a0 + beta, a0 + float(dzeta)), "arc:object"),
                     (_arc(tip, rf, a0 + np.pi, a0 + beta + np.pi), "arc:fingertip")):
        ax.plot(*_mm(arc), color="#e8590c", lw=3.2, solid_capstyle="butt", gid=gid,
                label="arcs from the old to the new contact point" if gid == "arc:object" else None)
    ax.text(0.98, 0.98, f"arc on the object: {lengths[0]:.2f} mm\narc on the fingertip: {lengths[1]:.2f} mm",
            transform=ax.transAxes, ha="right", va="top", fontsize=8, color="#b3440a", gid="arc_lengths")
    # the angles zeta (the object's turn) and beta (the fingertip's direction)
    for angle, radius, text, gid in ((float(dzeta), 0.3 * rc, r"$\zeta$", "angle:zeta"),
                                     (beta, 0.6 * rc, r"$\beta$", "angle:beta")):
        ax.plot(*_mm(_arc(centre, radius, a0, a0 + angle)), color="black", lw=1.0, gid=gid)
        mid = centre + 1.18 * radius * np.array([np.cos(a0 + angle / 2), np.sin(a0 + angle / 2)])
        ax.text(*(mid * MM), text, fontsize=11, ha="center", va="center")
    how = (rf"rolling (case {case}): eq (21), $\beta = \tilde\kappa\,\zeta/\kappa_c$" if rolling
           else rf"sliding (case {case}): $\beta$ of eq (17.a)")
    _style(ax, f"{how} = {round(beta, 3) + 0.0:.3f} rad")
    return np.vstack([centre + 0.2 * rc, centre - 0.2 * rc, _circle(g.tip_centre, 1.4 * rf), _circle(tip, 1.4 * rf),
                      moved(pose, alpha, g.contact)]) * MM


def finger_shift_drawing(kappa_co: float = 30.0, zeta: float = 0.5):
    """The fingertip's shift on the object and the angle beta (the paper's Figure 3); returns the Figure.

    Finger 11 of the example, with the object's circle of curvature at it
    (centre Sigma_c11) and the fingertip's circle, before (grey) and after the
    object turns by ``zeta`` (rad) about Sigma_c11 (alpha of
    :func:`turn_about_finger_centre`).  The fingertip's centre moves to the
    direction beta from the initial normal, at distance kappa~^{-1} from
    Sigma_c11 (eq 13, :func:`graspstab.exact.displacement.finger_displacement`):
    panel (a) a rolling fingertip (case 3), beta of eq (21); panel (b) a
    sliding fingertip (case 1), beta of eq (17.a)
    (:func:`graspstab.exact.energy.sliding_beta`).  The arcs between the old and the
    new contact point are marked on the object and on the fingertip: equal
    when it rolls, beta / kappa_f = (zeta - beta) / kappa_c.

    Parameters
    ----------
    kappa_co : float
        The objects' curvature at their contact, 1/m.
    zeta : float
        The object's turn about Sigma_c11, rad.

    Returns
    -------
    matplotlib.figure.Figure
        Panels (a) and (b) and a legend, 10 x 5.8 in, axes in mm.
    """
    fig, axes = plt.subplot_mosaic([["a", "b"], ["legend", "legend"]], figsize=(10.0, 5.8), facecolor="white",
                                   layout="constrained", height_ratios=(5.0, 0.75))
    view = np.vstack([_finger_shift_panel(axes[panel], case, kappa_co, zeta) for panel, case in (("a", 3), ("b", 1))])
    for panel in "ab":
        axes[panel].set_xlim(view[:, 0].min(), view[:, 0].max())
        axes[panel].set_ylim(view[:, 1].min(), view[:, 1].max())
        axes[panel].set_title(f"({panel}) " + axes[panel].get_title(), fontsize=10)
    handles, labels = axes["a"].get_legend_handles_labels()
    extra = [(h, lab) for h, lab in zip(*axes["b"].get_legend_handles_labels(), strict=True) if lab not in labels]
    order = [2, 3, len(labels)] + [k for k in range(len(labels)) if k not in (2, 3)]  # fingertips first
    pairs = list(zip(handles, labels, strict=True)) + extra
    axes["legend"].axis("off")
    axes["legend"].legend(*zip(*[pairs[k] for k in order], strict=True), loc="center", ncols=3, fontsize=8,
                          frameon=False)
    fig.suptitle(rf"The fingertip's shift on the object: finger 11, the object turned by $\zeta$ = {zeta:g} rad "
                 rf"about $\Sigma_{{c11}}$, $\kappa_{{co}}$ = {kappa_co:g} 1/m")
    return fig


def box_drawing(case: int = 2, **overrides):
    """The box grasp drawn to scale with the boxes' outlines (graspstab.book.drawing.draw_grasp).

    Parameters
    ----------
    case : int
        A friction case of :data:`graspstab.design.boxes.BOX_CASES`.
    \\*\\*overrides : float
        Values of :data:`graspstab.design.boxes.BOX` to replace (SI
        units), floats.

    Returns
    -------
    matplotlib.figure.Figure
        The drawing of :func:`draw_grasp`, axes in mm.
    """
    from ..design.boxes import BOX_CASES, box_outline, box_pair  # boxes imports pandas: only for this drawing

    outline = box_outline(**overrides)
    fig = draw_grasp(box_pair(case, **overrides), outlines={0: outline, 1: outline})
    spec = BOX_CASES[case]
    fig.axes[0].set_title(f"Two boxes, case {case}: friction between the boxes {'w/' if spec.objects else 'w/o'},"
                          f" at the round tips {'w/' if spec.round_tips else 'w/o'},"
                          f" at the flat tips {'w/' if spec.flat_tips else 'w/o'}", fontsize=10)
    return fig


from ..core.args import check_module  # noqa: E402 - after the definitions it wraps

check_module(globals())
