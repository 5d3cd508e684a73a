"""Explorable companions of the book's figures: Bokeh figures with every value precomputed by graspstab.

The published book is a static site: no kernel runs behind it.  So each
companion is a Bokeh layout whose data were all computed here, in the notebook
cell that shows it (nbval re-runs that cell and compares its output), and whose
only code in the browser picks the precomputed values for the slider's
position (a :class:`bokeh.models.CustomJS`, a few lines, no model).

* :func:`eigen_explorer` - Figures 5-10: a kappa_co slider over the figures' axis
  (:data:`graspstab.paper.example.KAPPA_CO`) moves a marker along every eigenvalue
  branch (:func:`graspstab.figures.branches`, the branches the figures draw),
  prints the branches' eigenvalues and the verdict
  (:func:`graspstab.core.stability.is_stable`), and draws the grasp displaced
  along the eigenvector of the smallest eigenvalue, exaggerated (the amplitude
  is stated), blue when the grasp is stable and red when it is not.
* :func:`map_readout` - the design chapter's stability map
  (:func:`graspstab.design.maps.map_data`): pointing at a cell shows its
  parameters, its smallest eigenvalue and the verdict.
* :func:`show` - displays a layout in a notebook as HTML that loads BokehJS from
  the book's own ``_static/bokeh/`` (no network), and a plain-text line for the
  PDF edition, which keeps the matplotlib figures alone.
* :func:`setup` - the Sphinx extension (``_config.yml``) that copies BokehJS from the
  installed ``bokeh`` package into the built site's ``_static/bokeh/``.

Bokeh is imported only inside these functions: ``import graspstab`` does not
need it (it is the optional ``explore`` part of the package).  The frames
and symbols are those of the notation page, :doc:`/book/notation`.
"""

from __future__ import annotations

import functools
import html
import json
import shutil
from pathlib import Path
from typing import NamedTuple

import numpy as np

from .. import paper
from ..core.frames import finger_frame, object_frame
from ..core.stability import is_stable
from ..core.text import number
from ..design import maps
from ..errors import UsageError
from ..exact import displacement, energy
from ..paper import figures
from . import drawing

#: The BokehJS files a page needs (the core and the widgets: the slider), copied into ``_static/bokeh/``.
BOKEH_FILES = ("bokeh.min.js", "bokeh-widgets.min.js")
#: Colours of the displaced grasp: stable, unstable (those of the design chapter's maps).
VERDICT_COLOURS = {True: "#2166ac", False: "#b2182b"}
#: The mode is drawn so that the point of the drawing that moves most moves this far, m (exaggerated:
#: the grasp is about 90 mm across, and an eigenvector has no size of its own).
MODE_AMPLITUDE = 0.006
#: Points on a circle and on an arc of the drawing (enough for a 300 px figure).
CIRCLE_POINTS, ARC_POINTS = 49, 13


# -- the grasp as polylines ---------------------------------------------------------------
class GraspParts(NamedTuple):
    """The drawing of a single grasp as polylines in Sigma_c (m), grouped by how each part moves.

    ``objects[i]`` move rigidly with object i (eq 6), ``tips[k]`` translate with
    fingertip k (eq 13; a fingertip does not turn, assumption 6), ``springs[k]``
    run from the fingertip to the hand, whose end stays; ``contact_arcs[i]`` is
    object i's circle of curvature at the contact between the objects (it moves
    with object i).  The finger order is that of ``grasp.fingers``.
    """

    objects: tuple  # per object: {name: (k, 2)}
    contact_arcs: tuple  # per object: (k, 2)
    tips: tuple  # per finger: (k, 2)
    springs: tuple  # per finger: (2, 2) start (on the fingertip), end (at the hand)
    names: tuple  # the fingers' names
    friction: tuple  # per finger: rolling (True) or sliding (False)


#: Panel (b)'s window (a linear one: Bokeh has no signed log scale); the readout prints every value.
ZOOM = 15.0

def contact_arc(pose, reach: float) -> np.ndarray:
    """Object ``pose``'s circle of curvature at the contact between the objects, as draw_grasp draws it (m).

    Parameters
    ----------
    pose : ObjectFrame
        The object's frames (one grasp).
    reach : float
        How far the grasp reaches from Sigma_c, m: the arc spans at
        most +-45 degrees and 0.8 reach on each side.

    Returns
    -------
    numpy.ndarray
        Shape ``(ARC_POINTS, 2)``, m, in Sigma_c.
    """
    radius = abs(1.0 / float(pose.kappa_co))
    half = min(drawing.ARC_HALF_WIDTH, 0.8 * reach / radius)
    return drawing._contact_arc(-pose.co_c_co, np.zeros(2), half_width=half)[:: 60 // (ARC_POINTS - 1)]


def grasp_parts(grasp) -> GraspParts:
    """The polylines of a single grasp, from the geometry of :mod:`graspstab.book.drawing`.

    For each object its virtual circle of radius r (eq 32), the arcs of its
    circles of curvature at its finger contacts and at the other object, and a
    marker from Sigma_oi to its first finger contact (it shows the object's
    turn); for each finger its fingertip circle (a flat fingertip: its pad) and
    its spring, as :func:`graspstab.book.drawing.draw_grasp` places them.

    Parameters
    ----------
    grasp : Grasp
        A single grasp (no batch).  The virtual circles have the
        example's radius r of eq (35), whatever the grasp.

    Returns
    -------
    GraspParts
        The polylines, each of shape ``(k, 2)``, m, in Sigma_c.
    """
    size = drawing._scene_size(grasp)
    reach = drawing._extent(grasp)
    objects, arcs, tips, springs, names, friction = [], [], [], [], [], []
    r = paper.PARAMETERS["r"]
    for i, obj in enumerate(grasp.objects):
        pose = drawing.object_pose(grasp, i)
        origin = pose.point_in_c(np.zeros(2))
        arcs.append(contact_arc(pose, reach))
        parts = {"virtual circle": drawing._circle(origin, r, CIRCLE_POINTS)}
        for j, finger in enumerate(obj.fingers):
            g = drawing.finger_geometry(pose, finger)
            name = drawing.finger_name(grasp, i, j)
            if g.kappa_c != 0:
                parts[f"surface {name}"] = drawing._contact_arc(g.centre, g.contact)[:: 60 // (ARC_POINTS - 1)]
            else:
                parts[f"surface {name}"] = g.contact + np.outer(np.linspace(-1.0, 1.0, 3) * 1.8 * size, g.axes[:, 1])
            if g.kappa_f > 0:
                tips.append(drawing._circle(g.tip_centre, 1 / g.kappa_f, CIRCLE_POINTS))
            else:  # flat or concave: the pad's outline, as in draw_grasp
                t = g.axes[:, 1]
                tips.append(g.contact + np.array([[-1.2, 0], [1.2, 0], [1.2, 1], [-1.2, 1], [-1.2, 0]])
                            @ np.stack([t * size, g.normal * drawing.PAD * size]))
            springs.append(np.array(drawing.spring_ends(g, size)))
            names.append(name)
            friction.append(bool(finger.friction))
        first = drawing.finger_geometry(pose, obj.fingers[0]).contact if obj.fingers else origin
        parts["marker"] = np.array([origin, first])
        objects.append(parts)
    return GraspParts(tuple(objects), tuple(arcs), tuple(tips), tuple(springs), tuple(names), tuple(friction))


class Motion(NamedTuple):
    """A finite motion of a grasp as what moves each part: per object a turn about a centre and a shift, per finger
    a shift.  Each field has the grasp's batch shape in front (one motion per grasp of a batch)."""

    centres: np.ndarray  # (..., 2, 2): Sigma_coi, the centre each object turns about, m
    shifts: np.ndarray  # (..., 2, 2): delta x_coi of eq (6.a), m
    turns: np.ndarray  # (..., 2): delta zeta_coi of eq (6.b), rad
    tip_shifts: np.ndarray  # (..., F, 2): each fingertip's centre shift delta x_fij of eq (13), in Sigma_c, m


def motion(grasp, eps) -> Motion:
    """What the finite motion epsilon (eq 16 or 28; (..., n) with the grasp's batch) does to each part.

    The objects move by eq (6) (:func:`graspstab.exact.displacement.object_contact_displacement`,
    as :func:`graspstab.book.drawing.moved`); a rolling fingertip by eq (21), a sliding one
    with the beta of eq (17.a) (:func:`graspstab.exact.energy.sliding_beta`), both by eq (13),
    turned into Sigma_c by the axes of :func:`graspstab.book.drawing.finger_geometry`.

    Parameters
    ----------
    grasp : Grasp
        One grasp or a batch (batch shape ``b``).
    eps : array_like
        epsilon, shape ``(*b, n)``, n = 5 (eq 16) or 4 (eq 28);
        lengths in m, alpha_3 in rad.

    Returns
    -------
    Motion
        Per object the centre ``(*b, 2, 2)`` and shift ``(*b, 2, 2)``
        in m and the turn ``(*b, 2)`` in rad; per fingertip the shift
        ``(*b, F, 2)``, m; all in Sigma_c.
    """
    alpha = displacement.alpha_from_epsilon(np.asarray(eps, float), bool(grasp.object_friction))
    centres, shifts, turns, tips = [], [], [], []
    for i, obj in enumerate(grasp.objects):
        pose = object_frame(grasp, i)
        dx, dzeta = displacement.object_contact_displacement(alpha, pose)
        centres.append(np.broadcast_to(-pose.co_c_co, np.shape(dx)))
        shifts.append(dx)
        turns.append(dzeta)
        for finger in obj.fingers:
            frame = finger_frame(grasp, i, finger)
            beta = (displacement.rolling_beta(alpha, frame) if finger.friction
                    else energy.sliding_beta(alpha, frame))
            axes = drawing.finger_geometry(pose, finger).axes  # Sigma_fij's axes in Sigma_c
            tips.append(np.einsum("...ij,...j->...i", axes, displacement.finger_displacement(alpha, beta, frame)))
    return Motion(np.stack(centres, -2), np.stack(shifts, -2), np.stack(turns, -1), np.stack(tips, -2))


def _turned(points, centre, shift, turn) -> np.ndarray:
    """points (k, 2) turned by ``turn`` about ``centre`` and shifted by ``shift`` (batch in front of each)."""
    c, s = np.cos(turn)[..., None], np.sin(turn)[..., None]
    p = np.asarray(points) - centre[..., None, :]
    return (centre + shift)[..., None, :] + np.stack([c * p[..., 0] - s * p[..., 1], s * p[..., 0] + c * p[..., 1]],
                                                      -1)


def displaced(parts: GraspParts, m: Motion) -> GraspParts:
    """The polylines of ``parts`` after the motion ``m`` (what the page's script does, in numpy; a batch of
    motions gives polylines with the batch in front).

    Parameters
    ----------
    parts : GraspParts
        The polylines at rest (:func:`grasp_parts`), m.
    m : Motion
        The motion (:func:`motion`), batch shape ``b``.

    Returns
    -------
    GraspParts
        The same parts moved, each polyline of shape ``(*b, k, 2)``,
        m, in Sigma_c (names and friction unchanged).
    """
    def obj(i, v):
        return _turned(v, m.centres[..., i, :], m.shifts[..., i, :], m.turns[..., i])

    objects = tuple({k: obj(i, v) for k, v in o.items()} for i, o in enumerate(parts.objects))
    arcs = tuple(obj(i, a) for i, a in enumerate(parts.contact_arcs))
    tips = tuple(t + m.tip_shifts[..., k, None, :] for k, t in enumerate(parts.tips))
    springs = tuple(np.stack(np.broadcast_arrays(s[0] + m.tip_shifts[..., k, :], s[1]), -2)
                    for k, s in enumerate(parts.springs))
    return parts._replace(objects=objects, contact_arcs=arcs, tips=tips, springs=springs)


def largest_shift(parts: GraspParts, m: Motion) -> np.ndarray:
    """How far the point of the drawing that moves most moves under ``m``, m (one number per motion).

    Parameters
    ----------
    parts : GraspParts
        The polylines at rest, m.
    m : Motion
        The motion, batch shape ``b``.

    Returns
    -------
    numpy.ndarray
        Shape ``b``, m: the largest displacement over the objects'
        and fingertips' points (springs left out).
    """
    moved = displaced(parts, m)
    before = np.concatenate([*(v for o in parts.objects for v in o.values()), *parts.tips], -2)
    after = np.concatenate([*(v for o in moved.objects for v in o.values()), *moved.tips], -2)
    return np.max(np.linalg.norm(after - before, axis=-1), axis=-1)


def mode_motion(grasp, vectors, parts: GraspParts, amplitude: float = MODE_AMPLITUDE):
    """The motions along eigenvectors (epsilon coordinates, (..., n) with the grasp's batch), each scaled so that
    the drawing's farthest point moves ``amplitude`` m; returns them and the scales s (epsilon = s * vector).

    The scale is found at a probe size of 1e-6 and taken as linear.

    Parameters
    ----------
    grasp : Grasp
        One grasp or a batch (batch shape ``b``).
    vectors : array_like
        Shape ``(*b, n)``: the eigenvectors, in epsilon coordinates.
    parts : GraspParts
        The polylines at rest (:func:`grasp_parts`), m.
    amplitude : float
        How far the farthest point moves, m.

    Returns
    -------
    motion : Motion
        The motions along ``s * vectors``, batch shape ``b``.
    s : numpy.ndarray
        Shape ``b``: the factors, epsilon = s * vector.
    """
    vectors = np.asarray(vectors, float)
    probe = 1e-6
    s = amplitude * probe / np.maximum(largest_shift(parts, motion(grasp, probe * vectors)), 1e-300)
    return motion(grasp, s[..., None] * vectors), s


# -- Figures 5-10 -------------------------------------------------------------------------
class Explorer(NamedTuple):
    """An explorable companion: its Bokeh layout, the name of its HTML element, what a screen reader says."""

    layout: object
    name: str
    label: str
    readout: tuple  # the text printed for each position of the slider (or empty)
    kappa_co: np.ndarray  # the slider's positions, 1/m (or empty)
    slider_label: str = ""  # the accessible name of its slider's handle (none: no slider)


def verdict_text(stable) -> str:
    """The verdict as a word.

    Parameters
    ----------
    stable : bool
        Whether the grasp is stable.

    Returns
    -------
    str
        "stable" or "unstable".
    """
    return "stable" if stable else "unstable"


def readout_line(kappa_co: float, values, stable: bool, mode: int) -> str:
    """The line the page prints at one kappa_co: every branch's eigenvalue, the verdict, the mode drawn.

    Parameters
    ----------
    kappa_co : float
        1/m (printed to 2 decimals).
    values : array_like
        Shape ``(n,)``: the eigenvalue of each branch, mixed SI units
        (N/m, N, N m), printed to 5 significant digits.
    stable : bool
        The verdict.
    mode : int
        The branch drawn (from 0; printed from 1).

    Returns
    -------
    str
        One line of text.
    """
    scale = float(np.max(np.abs(values)))
    eigs = ", ".join(f"branch {m + 1}: {number(x, 5, scale)}" for m, x in enumerate(values))
    return (f"kappa_co = {kappa_co:.2f} 1/m; eigenvalues {eigs}; verdict: {verdict_text(stable)}; "
            f"drawn: the mode of branch {mode + 1}, the smallest")


def explorer_data(case: int, kappa_co=None, amplitude: float = MODE_AMPLITUDE) -> dict:
    """Every value the companion of a case's figure shows, per kappa_co (default :data:`paper.KAPPA_CO`).

    Parameters
    ----------
    case : int
        The case of Table 1, 1 to 6.
    kappa_co : array_like or None
        Shape ``(N,)``, increasing, N >= 2, 1/m (None: the figures'
        axis).
    amplitude : float
        How far the drawing's farthest point moves, m.

    Returns
    -------
    dict
        ``kappa_co`` ``(N,)`` 1/m; ``values`` ``(N, n)`` the branches'
        eigenvalues (mixed SI units, N/m, N, N m); ``stable`` ``(N,)``
        bool; ``modes`` ``(N,)`` the branch of the smallest;
        ``motions`` (a Motion of batch ``(N,)``, m and rad);
        ``scales`` ``(N,)``; ``arcs`` ``(N, 2, k, 2)`` m; ``readout``
        (N lines); ``parts`` (the GraspParts at rest, m).

    Raises
    ------
    UsageError
        When ``case`` is not a case of Table 1, ``kappa_co`` is not
        increasing with 2 or more values, or it moves the grasp at
        rest.
    """
    if case not in paper.CASES:
        raise UsageError("case", f"must be one of the cases of Table 1, {list(paper.CASES)} (got {case!r})")
    kappa = paper.KAPPA_CO if kappa_co is None else np.asarray(kappa_co, float)
    if kappa.ndim != 1 or kappa.size < 2 or np.any(np.diff(kappa) <= 0):
        raise UsageError("kappa_co", "must be an increasing sequence of at least two values (1/m)")
    found = figures.branches(case, kappa)
    grasps = paper.example_grasp(case, kappa)
    stable = np.asarray(is_stable(grasps), bool)
    modes = np.argmin(found.values, axis=1)
    parts = grasp_parts(paper.example_grasp(case, float(kappa[0])))
    last = grasp_parts(paper.example_grasp(case, float(kappa[-1])))
    first_lines = [*(v for o in parts.objects for v in o.values()), *parts.tips, *parts.springs]
    last_lines = [*(v for o in last.objects for v in o.values()), *last.tips, *last.springs]
    same = [np.allclose(a, b, rtol=0, atol=1e-12) for a, b in zip(first_lines, last_lines, strict=True)]
    if not all(same):  # the drawing keeps one rest configuration: kappa_co must change only the contact's curvature
        raise UsageError("kappa_co", "moves the objects or fingers at rest: the companion cannot draw it")
    vectors = found.vectors[np.arange(kappa.size), :, modes]
    motions, scales = mode_motion(grasps, vectors, parts, amplitude)
    reach = drawing._extent(paper.example_grasp(case, float(kappa[0])))
    arcs = np.array([[contact_arc(object_frame(grasps.item(t), i), reach) for i in range(2)]
                     for t in range(kappa.size)])
    lines = tuple(readout_line(float(k), found.values[t], bool(stable[t]), int(modes[t])) for t, k in enumerate(kappa))
    return {"kappa_co": kappa, "values": found.values, "stable": stable, "modes": modes, "motions": motions,
            "scales": scales, "arcs": arcs, "readout": lines, "parts": parts}


@functools.lru_cache(maxsize=8)
def _figure_data(case: int, amplitude: float) -> dict:
    """:func:`explorer_data` on the figures' axis, once per case (the companion and its printed line share it)."""
    return explorer_data(case, None, amplitude)


def _nearest(kappa: np.ndarray, value: float) -> int:
    return int(np.argmin(np.abs(kappa - value)))


def eigen_explorer(case: int, kappa_co: float = 45.0, amplitude: float = MODE_AMPLITUDE) -> Explorer:
    """The explorable companion of a case's Figure 5-10, starting at ``kappa_co`` (1/m).

    Left: the branches of the figure (panel a all eigenvalues, panel b from -ZOOM to ZOOM, linear:
    the printed values below show the sign near zero),
    a marker on each at the slider's kappa_co; right: the grasp at rest (grey) and displaced
    along the eigenvector of the smallest eigenvalue, its farthest point by ``amplitude`` m,
    blue when stable and red when not; below, the slider and the printed values.

    Parameters
    ----------
    case : int
        The case of Table 1, 1 to 6.
    kappa_co : float
        The slider's first position, 1/m (the nearest point of the
        figures' axis).
    amplitude : float
        How far the drawing's farthest point moves, m.

    Returns
    -------
    Explorer
        The Bokeh layout (plots in the mixed SI units of H, the
        drawing in mm), its element name ``explore-case<case>``, its
        label, the readout lines and the slider's kappa_co (1/m).
    """
    from bokeh.layouts import column, row  # bokeh takes seconds to import: only when an explorer is drawn
    from bokeh.models import ColumnDataSource, CustomJS, Div, Slider, Span
    from bokeh.plotting import figure

    data = _figure_data(case, float(amplitude))
    kappa, values, stable = data["kappa_co"], data["values"], data["stable"]
    step = float(kappa[1] - kappa[0])
    if not np.allclose(np.diff(kappa), step):
        raise UsageError("kappa_co", "the slider needs evenly spaced kappa_co")
    t0 = _nearest(kappa, kappa_co)
    n = values.shape[1]
    spec = paper.CASES[case]
    palette = ("#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd")
    zoom = ZOOM
    names = figures.branch_motions(case, kappa)
    plots = []
    for panel, lo_hi in (("a", None), ("b", (-zoom, zoom))):
        title = "(a) all eigenvalues" if panel == "a" else f"(b) magnified: {-zoom:g} to {zoom:g}"
        p = figure(width=330, height=220, title=title, x_axis_label="kappa_co (1/m)",
                   y_axis_label="eigenvalue of H", tools="", toolbar_location=None,
                   **({"y_range": lo_hi} if lo_hi else {}))
        for m in range(n):
            p.line(kappa, values[:, m], color=palette[m], line_width=1.6, legend_label=f"{m + 1}: {names[m]}")
        p.add_layout(Span(location=0.0, dimension="width", line_color="black", line_width=0.8))
        p.legend.label_text_font_size = "8pt"
        p.legend.location = "top_left" if panel == "a" else "bottom_left"
        p.legend.background_fill_alpha = 0.6
        plots.append(p)
    plots[1].x_range = plots[0].x_range
    marker = ColumnDataSource({"x": [float(kappa[t0])] * n, "y": [float(v) for v in values[t0]],
                               "colour": list(palette[:n])})
    spans = []
    for p in plots:
        p.scatter("x", "y", source=marker, size=9, fill_color="colour", line_color="black")
        span = Span(location=float(kappa[t0]), dimension="height", line_color="grey", line_dash="dashed")
        p.add_layout(span)
        spans.append(span)

    # the grasp: the rest configuration (grey) and the displaced one
    parts = data["parts"]
    mo = data["motions"]
    mm = drawing.MM

    def listed(x):  # a float32 array: Bokeh sends it as binary (base64), a typed array in the page
        return np.ascontiguousarray(x, np.float32)

    rigid = [{"cx": listed(mo.centres[:, i, 0] * mm), "cy": listed(mo.centres[:, i, 1] * mm),
              "dx": listed(mo.shifts[:, i, 0] * mm), "dy": listed(mo.shifts[:, i, 1] * mm),
              "turn": listed(mo.turns[:, i])} for i in range(2)]
    tips = [{"dx": listed(mo.tip_shifts[:, k, 0] * mm), "dy": listed(mo.tip_shifts[:, k, 1] * mm)}
            for k in range(len(parts.tips))]
    ends = data["arcs"]  # (N, 2, k, 2): each object's contact arc at rest, as a centre, a radius and two angles
    arcs = [{"cx": listed(mo.centres[:, i, 0] * mm),
             "cy": listed(mo.centres[:, i, 1] * mm),
             "r": listed(np.hypot(*(ends[:, i, 0] - mo.centres[:, i]).T) * mm),
             "a0": listed(np.arctan2(*(ends[:, i, 0] - mo.centres[:, i])[:, ::-1].T)),
             "a1": listed(np.arctan2(*(ends[:, i, -1] - mo.centres[:, i])[:, ::-1].T)),
             "n": ends.shape[2]} for i in range(2)]

    def lines(polylines):
        return {"xs": [np.round(p[:, 0] * mm, 4).tolist() for p in polylines],
                "ys": [np.round(p[:, 1] * mm, 4).tolist() for p in polylines]}

    obj_lines = [list(o.values()) for o in parts.objects]
    base = {"objects": [lines(o) for o in obj_lines], "tips": lines(list(parts.tips)),
            "springs": lines(list(parts.springs))}
    rest = figure(width=360, height=440, match_aspect=True, tools="", toolbar_location=None,
                  x_axis_label="x in Sigma_c (mm)", y_axis_label="y in Sigma_c (mm)", title="")
    ghost = lines([*obj_lines[0], *obj_lines[1], *parts.tips, *parts.springs])
    rest.multi_line("xs", "ys", source=ColumnDataSource(ghost), color="#bbbbbb", line_width=1.0,
                    legend_label="at rest")
    colour = VERDICT_COLOURS[bool(stable[t0])]
    sources = {}
    for key in ("object1", "object2", "tips", "springs", "arcs"):
        sources[key] = ColumnDataSource({"xs": [], "ys": []})
    styles = {"object1": 2.2, "object2": 2.2, "arcs": 2.6, "tips": 1.4, "springs": 1.0}
    glyphs = {}
    for key, width in styles.items():
        legend = {"legend_label": "displaced along the mode"} if key == "object1" else {}
        glyphs[key] = rest.multi_line("xs", "ys", source=sources[key], line_color=colour, line_width=width,
                                      line_dash="solid" if key != "springs" else "dashed", **legend)
    rest.legend.location = "top_left"
    rest.legend.label_text_font_size = "8pt"
    rest.legend.background_fill_alpha = 0.6
    readout = Div(text="", width=690, styles={"font-family": "monospace", "font-size": "12px"})
    caption = Div(text="", width=690, styles={"font-size": "13px"})
    slider = Slider(start=float(kappa[0]), end=float(kappa[-1]), step=step, value=float(kappa[t0]),
                    title="kappa_co (1/m)", width=690, format="0[.]00")
    payload = {"k0": float(kappa[0]), "step": step, "values": np.round(values, 6).tolist(),
               "stable": [bool(s) for s in stable], "rigid": rigid, "tips": tips, "arcs": arcs, "base": base,
               "readout": list(data["readout"]),
               "colours": {"stable": VERDICT_COLOURS[True], "unstable": VERDICT_COLOURS[False]},
               "amplitude_mm": amplitude * mm, "modes": [int(m) for m in data["modes"]]}
    code = """
const d = data, t = Math.max(0, Math.min(d.values.length - 1, Math.round((slider.value - d.k0) / d.step)));
const k = d.k0 + t * d.step;
marker.data = {x: d.values[t].map(() => k), y: d.values[t], colour: marker.data.colour};
for (const s of spans) { s.location = k; }
const turn = (b, r) => { const c = Math.cos(r.turn[t]), s = Math.sin(r.turn[t]);
  const cx = r.cx[t], cy = r.cy[t], dx = r.dx[t], dy = r.dy[t];
  return {xs: b.xs.map((xs, j) => xs.map((x, q) => cx + dx + c * (x - cx) - s * (b.ys[j][q] - cy))),
          ys: b.ys.map((ys, j) => ys.map((y, q) => cy + dy + s * (b.xs[j][q] - cx) + c * (y - cy)))}; };
sources.object1.data = turn(d.base.objects[0], d.rigid[0]);
sources.object2.data = turn(d.base.objects[1], d.rigid[1]);
const arc = i => { const a = d.arcs[i], xs = [], ys = [];
  for (let q = 0; q < a.n; q++) { const w = a.a0[t] + (a.a1[t] - a.a0[t]) * q / (a.n - 1);
    xs.push(a.cx[t] + a.r[t] * Math.cos(w)); ys.push(a.cy[t] + a.r[t] * Math.sin(w)); }
  return turn({xs: [xs], ys: [ys]}, d.rigid[i]); };
const a1 = arc(0), a2 = arc(1);
sources.arcs.data = {xs: [a1.xs[0], a2.xs[0]], ys: [a1.ys[0], a2.ys[0]]};
sources.tips.data = {xs: d.base.tips.xs.map((xs, j) => xs.map(x => x + d.tips[j].dx[t])),
                     ys: d.base.tips.ys.map((ys, j) => ys.map(y => y + d.tips[j].dy[t]))};
sources.springs.data = {xs: d.base.springs.xs.map((xs, j) => [xs[0] + d.tips[j].dx[t], xs[1]]),
                        ys: d.base.springs.ys.map((ys, j) => [ys[0] + d.tips[j].dy[t], ys[1]])};
const colour = d.stable[t] ? d.colours.stable : d.colours.unstable;
for (const g of glyphs) { g.glyph.line_color = colour; }
readout.text = d.readout[t];
caption.text = 'The grasp at kappa_co = ' + k.toFixed(2) + ' 1/m is <b>' + (d.stable[t] ? 'stable' : 'unstable')
  + '</b> (' + (d.stable[t] ? 'blue' : 'red') + '): drawn displaced along the eigenvector of branch '
  + (d.modes[t] + 1) + ', its smallest eigenvalue, exaggerated so that its farthest point moves '
  + d.amplitude_mm.toFixed(0) + ' mm (grey: at rest).';
"""
    callback = CustomJS(args={"data": payload, "slider": slider, "marker": marker, "spans": spans,
                              "sources": sources, "glyphs": list(glyphs.values()), "readout": readout,
                              "caption": caption}, code=code)
    slider.js_on_change("value", callback)
    # the first state is the one Python computes (the page shows it before any script runs the callback)
    first = displaced(parts._replace(contact_arcs=tuple(data["arcs"][t0])), Motion(*(f[t0] for f in mo)))
    sources["object1"].data = lines(list(first.objects[0].values()))
    sources["object2"].data = lines(list(first.objects[1].values()))
    sources["arcs"].data = lines(list(first.contact_arcs))
    sources["tips"].data = lines(list(first.tips))
    sources["springs"].data = lines(list(first.springs))
    readout.text = data["readout"][t0]
    k = float(kappa[t0])
    caption.text = (f"The grasp at kappa_co = {k:.2f} 1/m is <b>{verdict_text(stable[t0])}</b> "
                    f"({'blue' if stable[t0] else 'red'}): drawn displaced along the eigenvector of branch "
                    f"{int(data['modes'][t0]) + 1}, its smallest eigenvalue, exaggerated so that its farthest point "
                    f"moves {amplitude * mm:.0f} mm (grey: at rest).")
    rest.title.text = f"Case {case}: the grasp and its softest mode"
    layout = column(row(column(*plots), rest), slider, readout, caption)
    label = (f"Explorable companion of Figure {spec.figure} (case {case}): a kappa_co slider from "
             f"{kappa[0]:g} to {kappa[-1]:g} 1/m moves a marker along each eigenvalue branch, prints the "
             f"eigenvalues and the verdict, and draws the grasp displaced along the mode of the smallest eigenvalue")
    return Explorer(layout, f"explore-case{case}", label, data["readout"], kappa,
                    f"kappa_co, the curvature of the objects at their contact, 1/m (Figure {spec.figure})")


def explorer_numbers(case: int, kappa_co=(45.0, 50.0, 52.0)) -> str:
    """What the companion prints at the given kappa_co (points of its slider, :data:`paper.KAPPA_CO`), one line each.

    Parameters
    ----------
    case : int
        The case of Table 1, 1 to 6.
    kappa_co : sequence of float
        Points of :data:`graspstab.paper.example.KAPPA_CO`, 1/m.

    Returns
    -------
    str
        One :func:`readout_line` per value, joined by newlines.

    Raises
    ------
    UsageError
        When a value is not a point of KAPPA_CO.
    """
    readout = _figure_data(case, MODE_AMPLITUDE)["readout"]
    index = [_nearest(paper.KAPPA_CO, k) for k in kappa_co]
    if not np.allclose(paper.KAPPA_CO[index], kappa_co, rtol=0, atol=1e-12):
        raise UsageError("kappa_co", "each must be a point of KAPPA_CO (the slider's positions)")
    return "\n".join(readout[t] for t in index)


# -- the design chapter's stability map -----------------------------------------------------
#: The readout's grid: coarser than the chapter's matplotlib map, one cell per 1 1/m and per 0.02 rad.
MAP_X, MAP_Y = ("kappa_co", np.linspace(0.0, 100.0, 101)), ("phi", np.linspace(0.3, 1.5, 61))


def map_readout(case: int = 2, x=MAP_X, y=MAP_Y, **overrides) -> Explorer:
    """The stability map of a case with a readout: pointing at a cell shows its parameters, smallest eigenvalue
    and verdict (a Bokeh HoverTool on the values of :func:`graspstab.design.maps.map_data`).

    Parameters
    ----------
    case : int
        The case of Table 1, 1 to 6.
    x, y : str or (str, array_like)
        The map's axes, as in
        :func:`graspstab.design.maps.stability_map` (evenly spaced
        values, 2 or more each); SI units.
    \\*\\*overrides : float
        Fixed values of other parameters (SI units).

    Returns
    -------
    Explorer
        The Bokeh figure (axes in the parameters' SI units, the
        smallest eigenvalue in mixed SI units), its element name
        ``map-case<case>`` and its label; no readout, no slider.
    """
    from bokeh.models import ColumnDataSource, HoverTool  # bokeh only when an explorer is drawn
    from bokeh.plotting import figure

    data = maps.map_data(case, x, y, with_boundary=False, **overrides)
    X, Y = np.meshgrid(data.xs, data.ys)
    lam = data.values
    why = np.where(data.flat, "outside the model: a flat contact (kappa_co = 0)",
                   np.where(data.violates_20, "outside the model: a sliding finger violates condition (20)", ""))
    verdict = np.where(why != "", why, np.where(lam > 0, "stable", "unstable"))
    colour = np.where(why != "", "#d9d9d9", np.where(lam > 0, "#4393c3", "#d6604d"))
    ux, uy = maps.UNITS[data.x], maps.UNITS[data.y]
    text = np.array([number(v, 5) if np.isfinite(v) else "none" for v in lam.ravel()])
    src = ColumnDataSource({"x": X.ravel(), "y": Y.ravel(), "lam": text, "verdict": verdict.ravel(),
                            "colour": colour.ravel()})
    dx, dy = float(data.xs[1] - data.xs[0]), float(data.ys[1] - data.ys[0])
    p = figure(width=690, height=420, title=f"Case {case}: where it is stable (point at a cell for its values)",
               x_axis_label=f"{data.x} ({ux})", y_axis_label=f"{data.y} ({uy})", tools="", toolbar_location=None,
               x_range=(float(data.xs[0]) - dx / 2, float(data.xs[-1]) + dx / 2),
               y_range=(float(data.ys[0]) - dy / 2, float(data.ys[-1]) + dy / 2))
    cells = p.rect("x", "y", width=dx, height=dy, source=src, fill_color="colour", line_color=None)
    fixed = ", ".join(f"{k} = {v:g} {maps.UNITS.get(k, '')}".strip() for k, v in data.fixed.items())
    p.add_tools(HoverTool(renderers=[cells], tooltips=[(data.x, f"@x{{0.00}} {ux}"), (data.y, f"@y{{0.000}} {uy}"),
                                                       ("smallest eigenvalue", "@lam"), ("verdict", "@verdict")]))
    label = (f"Stability map of case {case} over {data.x} and {data.y} ({fixed}): blue stable, red unstable, grey "
             f"outside the model; pointing at a cell shows its parameters, smallest eigenvalue and verdict")
    return Explorer(p, f"map-case{case}", label, (), np.empty(0))


def map_numbers(case: int = 2, points=((30.0, 0.9), (70.0, 0.9)), **overrides) -> str:
    """What the readout shows at a few cells (kappa_co, phi) of :func:`map_readout`'s default grid.

    Parameters
    ----------
    case : int
        The case of Table 1, 1 to 6.
    points : sequence of (float, float)
        (kappa_co in 1/m, phi in rad): each read at the nearest cell
        of :data:`MAP_X` x :data:`MAP_Y`.
    \\*\\*overrides : float
        Fixed values of other parameters (SI units).

    Returns
    -------
    str
        One line per point: the cell's kappa_co and phi, its smallest
        eigenvalue (5 significant digits, mixed SI units) and verdict.
    """
    data = maps.map_data(case, MAP_X, MAP_Y, with_boundary=False, **overrides)
    out = []
    for kx, py in points:
        c, r = _nearest(data.xs, kx), _nearest(data.ys, py)
        v = data.values[r, c]
        out.append(f"kappa_co = {data.xs[c]:.2f} 1/m, phi = {data.ys[r]:.3f} rad: lambda_min "
                   f"{number(v, 5)}, {verdict_text(v > 0)}")
    return "\n".join(out)


# -- in the notebook and on the page ------------------------------------------------------------
LOADER = """(function () {
  var root = document.documentElement.getAttribute('data-content_root') || '../';
  if (!window.graspstabBokeh) {
    window.graspstabBokeh = %s.reduce(function (ready, file) {
      return ready.then(function () { return new Promise(function (ok, fail) {
        var s = document.createElement('script'); s.src = root + '_static/bokeh/' + file;
        s.onload = ok; s.onerror = function () { fail(new Error('cannot load ' + s.src)); };
        document.head.appendChild(s); }); });
    }, Promise.resolve());
  }
  window.graspstabBokeh.then(function () {
    var item = JSON.parse(document.getElementById('%s-data').textContent);
    return Bokeh.embed.embed_item(item, '%s-plot');
  }).then(function () {  // name each slider handle (noUiSlider gives it a role and a value, not a name)
    var name = %s, tries = 0;
    (function label() {
      var found = [], walk = function (n) { if (n.shadowRoot) walk(n.shadowRoot);
        for (var c = n.firstElementChild; c; c = c.nextElementSibling) {
          if (c.getAttribute('role') === 'slider') found.push(c); walk(c); } };
      walk(document.getElementById('%s'));
      found.forEach(function (h) { h.setAttribute('aria-label', name); });
      if (!found.length && name && tries++ < 50) setTimeout(label, 100);
    })();
  });
})();"""


def page_html(explorer: Explorer) -> str:
    """The HTML of a companion: a labelled figure element, its precomputed document, and the loader of BokehJS.

    Parameters
    ----------
    explorer : Explorer
        A companion (:func:`eigen_explorer`, :func:`map_readout`).

    Returns
    -------
    str
        A ``<div>`` with role "figure", holding the Bokeh document as
        JSON and the script that loads ``_static/bokeh/`` and embeds
        it.
    """
    from bokeh.embed import json_item  # bokeh only when an explorer is drawn

    item = json_item(explorer.layout, f"{explorer.name}-plot")
    text = json.dumps(item, separators=(",", ":")).replace("</", "<\\/")
    loader = LOADER % (json.dumps(list(BOKEH_FILES)), explorer.name, explorer.name, json.dumps(explorer.slider_label),
                       explorer.name)
    return (f'<div class="graspstab-explorer" id="{explorer.name}" role="figure" '
            f'aria-label="{html.escape(explorer.label)}">\n<div id="{explorer.name}-plot"></div>\n'
            f'<script type="application/json" id="{explorer.name}-data">{text}</script>\n'
            f"<script>{loader}</script>\n</div>")


def show(explorer: Explorer) -> None:
    """Display a companion in the notebook: HTML for the web edition, one plain line for the PDF edition.

    Parameters
    ----------
    explorer : Explorer
        A companion (:func:`eigen_explorer`, :func:`map_readout`).
    """
    from IPython.display import display  # IPython only in a notebook

    display({"text/html": page_html(explorer),
             "text/plain": "(an explorable figure: in the web edition of the book)"}, raw=True)


# -- the Sphinx extension ---------------------------------------------------------------------
def _copy_bokeh(app, exception) -> None:
    if exception is not None or app.builder.format != "html":
        return
    import bokeh  # bokeh only when the HTML book is built

    source = Path(bokeh.__file__).parent / "server" / "static" / "js"
    target = Path(app.outdir) / "_static" / "bokeh"
    target.mkdir(parents=True, exist_ok=True)
    for name in BOKEH_FILES:
        shutil.copyfile(source / name, target / name)


def setup(app):
    """Sphinx: copy BokehJS (:data:`BOKEH_FILES`) of the installed bokeh into the HTML build's _static/bokeh/.

    Parameters
    ----------
    app : sphinx.application.Sphinx
        The Sphinx application.

    Returns
    -------
    dict
        The extension's metadata: safe for parallel reading and
        writing.
    """
    app.connect("build-finished", _copy_bokeh)
    return {"parallel_read_safe": True, "parallel_write_safe": True}


from ..core.args import check_module  # noqa: E402 - after the definitions it wraps

check_module(globals())
