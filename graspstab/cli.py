"""The command line: ``python -m graspstab COMMAND ...`` (or ``graspstab COMMAND ...``).

Commands: ``analyze`` a grasp file, print the paper's ``example`` as a grasp
file, ``table1``, the ``critical`` kappa_co of each case, write the
``figures`` 5-10, draw a stability ``map`` over two parameters, ``simulate``
a grasp's motion after a nudge, ``release`` a course assignment and
``grade`` a folder of its submissions.  ``analyze``, ``example``,
``critical`` and ``simulate`` need the core alone; ``table1`` needs the
``tables`` extra (pandas), ``figures``, ``map`` and ``simulate --out`` the
``plot`` extra (matplotlib), ``release`` and ``grade`` the ``course`` extra.
Bad input, or a command whose extra is not installed, ends with exit status 2
and one line on stderr, never a traceback.
"""

from __future__ import annotations

import argparse
import errno
import functools
import json
import os
import sys
import warnings
from pathlib import Path

import numpy as np

from . import paper
from .book import sandbox
from .core import grasp_file
from .core.stability import analyze
from .errors import GraspError, GraspstabError, UsageError, check_writable_folder, one_line

PROG = "graspstab"


class _Parser(argparse.ArgumentParser):
    """An ArgumentParser whose usage errors are one line, exit status 2."""

    def error(self, message):
        sys.stderr.write(f"{self.prog}: error: {one_line(message)} (see {self.prog} --help)\n")
        sys.exit(2)


def _name_value(names):
    """The parser of NAME=VALUE for --param, NAME one of ``names`` (a function: some lists import late)."""

    def parse(text: str):
        allowed = names()
        name, sep, value = text.partition("=")
        if not sep or name not in allowed:
            raise argparse.ArgumentTypeError(
                f"expected NAME=VALUE with NAME one of {', '.join(allowed)} (got {text!r})")
        return name, _number(name, value)

    return parse


def _design_parameters():
    from . import design  # design draws with matplotlib: imported only by `map`

    return design.PARAMETERS


#: --param of analyze's siblings: a value of eq (35); of example: also the objects' mass or moment of
#: inertia; of map: any parameter of a map, kappa_co included.
_param = _name_value(lambda: paper.OVERRIDES)
_example_param = _name_value(lambda: paper.OVERRIDES + paper.example.INERTIA_OVERRIDES)
_map_param = _name_value(_design_parameters)


def _numbers(text: str) -> list[float]:
    """Finite numbers separated by commas or spaces, e.g. '1e-4,0,0,0,0'."""
    parts = [t for t in text.replace(",", " ").split() if t]
    values = [_finite(t, f"{t!r} is not a number (give numbers separated by commas)",
                      f"must be finite numbers (got {t})") for t in parts]
    if not values:
        raise argparse.ArgumentTypeError("give numbers separated by commas, e.g. 1e-4,0,0,0,0")
    return values


def _positive(text: str) -> float:
    value = _finite(text, f"{text!r} is not a number", f"must be a finite number > 0 (got {text})")
    if not value > 0:
        raise argparse.ArgumentTypeError(f"must be a finite number > 0 (got {text})")
    return value


def _memory(text: str) -> int:
    try:
        return sandbox.parse_memory(text)
    except UsageError as exc:
        raise argparse.ArgumentTypeError(exc.problem) from None


#: The most points an axis of ``map`` may have (a 2000 x 2000 map takes some 10 s).
MAP_POINTS = 2000


def _map_axis(text: str):
    """NAME:LO:HI:N (or NAME alone, for its default range and 400 points) -> (name, values)."""
    from . import design  # matplotlib only for `map`

    name, *rest = text.split(":")
    if name not in design.PARAMETERS:
        raise argparse.ArgumentTypeError(
            f"expected NAME:LO:HI:N with NAME one of {', '.join(design.PARAMETERS)} (got {text!r})")
    if not rest:
        return name, np.linspace(*design.DEFAULT_RANGES[name], 400)
    if len(rest) != 3:
        lo, hi = design.DEFAULT_RANGES[name]
        raise argparse.ArgumentTypeError(f"expected NAME:LO:HI:N, e.g. {name}:{lo:g}:{hi:g}:400 (got {text!r})")
    try:
        lo, hi = float(rest[0]), float(rest[1])
    except ValueError:
        raise argparse.ArgumentTypeError(f"{name}: LO and HI must be numbers (got {text!r})") from None
    try:
        n = int(rest[2])
    except ValueError:
        raise argparse.ArgumentTypeError(f"{name}: N must be a whole number (got {rest[2]!r})") from None
    if not (np.isfinite(lo) and np.isfinite(hi) and lo < hi):
        raise argparse.ArgumentTypeError(f"{name}: need finite LO < HI (got {rest[0]}, {rest[1]})")
    if not 2 <= n <= MAP_POINTS:
        raise argparse.ArgumentTypeError(f"{name}: need N >= 2 points, at most {MAP_POINTS} (got {n})")
    return name, np.linspace(lo, hi, n)


def _number(name: str, value: str) -> float:
    return _finite(value, f"{name}: {value!r} is not a number", f"{name}: must be a finite number (got {value})")


def _finite(text: str, not_a_number: str, not_finite: str) -> float:
    """float(text), or the argument error that says which of the two is wrong."""
    try:
        number = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(not_a_number) from None
    if not np.isfinite(number):
        raise argparse.ArgumentTypeError(not_finite)
    return number


def _add_params(p: argparse.ArgumentParser):
    p.add_argument("--param", type=_param, action="append", default=[], metavar="NAME=VALUE",
                   help="override a value of eq (35): " + ", ".join(paper.OVERRIDES)
                   + " (SI units; repeatable), e.g. --param phi=1.2")


def build_parser() -> argparse.ArgumentParser:
    """The parser of every command and its options (``graspstab --help``).

    Returns
    -------
    argparse.ArgumentParser
        Its usage errors print one line and exit with status 2.
    """
    parser = _Parser(prog=PROG, description=(
        "Grasp stability of two objects with friction and frictionless contacts in 2-D: "
        "Hessian of the springs' energy, its eigenvalues, the paper's example, Table 1 and "
        "Figures 5-10."))
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser,
                                metavar="COMMAND")

    p = sub.add_parser("analyze", help="Hessian, eigenvalues, G and verdict of a grasp file",
                       description="Analyse a grasp file (JSON, SI units; see `graspstab "
                       "example` for one): Hessian (eq 24 or 29), eigenvalues, gradient G "
                       "(eq 37), stable or not, and why.")
    p.add_argument("grasp", metavar="GRASP.json", help="the grasp file")
    p.add_argument("--json", action="store_true",
                   help="print one JSON object with keys hessian, eigenvalues, gradient, stable, reason")

    p = sub.add_parser("example", help="print the paper's example grasp as a grasp file",
                       description="Print the 4-finger grasp of eqs (31)-(35) for a case of "
                       "Table 1 as a grasp file: a starting point for your own grasps.")
    p.add_argument("--case", type=int, required=True, choices=range(1, 7), metavar="N",
                   help="case 1-6 of Table 1")
    p.add_argument("--kappa-co", type=_positive, required=True, metavar="K",
                   help="curvature of the objects at their contact, 1/m")
    p.add_argument("--param", type=_example_param, action="append", default=[], metavar="NAME=VALUE",
                   help="override a value of eq (35): " + ", ".join(paper.OVERRIDES) + "; or the objects' "
                   + " or ".join(paper.example.INERTIA_OVERRIDES) + " (SI units; repeatable; either of these "
                   "two gives the objects inertia), e.g. --param phi=1.2")
    p.add_argument("--inertia", action="store_true",
                   help=f"give the objects the inertia `simulate` needs: uniform disks of radius r and "
                   f"{paper.example.MASS:g} kg")

    p = sub.add_parser("table1", help="print Table 1", description="Print Table 1 of the paper, "
                       "built from the case definitions.")
    p.add_argument("--format", choices=("markdown", "csv"), default="markdown")

    p = sub.add_parser("critical", help="each case's critical kappa_co",
                       description="For each case of Table 1, the kappa_co in [lo, hi] at which "
                       "the smallest eigenvalue first reaches zero (to 1e-9 1/m).")
    p.add_argument("--lo", type=_positive, default=1.0, help="lower end, 1/m (default 1)")
    p.add_argument("--hi", type=_positive, default=100.0, help="upper end, 1/m (default 100)")
    _add_params(p)

    p = sub.add_parser("figures", help="write Figures 5-10",
                       description="Write Figures 5-10 (eigenvalues against kappa_co, panels "
                       "(a) and (b)), one file per figure, one progress line per figure.")
    p.add_argument("--out", required=True, metavar="DIR", help="folder to write into (made if missing)")
    p.add_argument("--format", choices=("png", "svg", "pdf"), default="png")
    _add_params(p)

    p = sub.add_parser("map", help="write a stability map of a case over two parameters",
                       description="Write a map of the smallest eigenvalue of a case's Hessian over a grid of "
                       "two parameters (filled contours, red unstable, blue stable), with the stability "
                       "boundary: for each y, the first x where the smallest eigenvalue reaches zero (to "
                       "1e-9). Grid points where the model does not apply (kappa_co = 0, or a sliding finger "
                       "violating condition (20)) are left blank, with a note on stderr. Parameters: "
                       "kappa_co (1/m), phi (rad), f_x (N), kappa_f (1/m), k (N/m), r (m), kappa_c (1/m).")
    p.add_argument("--case", type=int, required=True, choices=range(1, 7), metavar="N",
                   help="case 1-6 of Table 1")
    p.add_argument("--x", type=_map_axis, default="kappa_co:0:100:400", metavar="NAME:LO:HI:N",
                   help=f"the horizontal axis: N points (2 to {MAP_POINTS}) from LO to HI, SI units; NAME alone "
                   "takes its default range and 400 points (default kappa_co:0:100:400)")
    p.add_argument("--y", type=_map_axis, default="phi:0.3:1.5:400", metavar="NAME:LO:HI:N",
                   help="the vertical axis (default phi:0.3:1.5:400)")
    p.add_argument("--out", required=True, metavar="FILE",
                   help="the file to write: .png, .svg or .pdf (by its suffix)")
    p.add_argument("--measure", choices=("eigenvalue", "unit-free"), default="eigenvalue",
                   help="the smallest eigenvalue of H (mixed SI units, default) or the unit-free margin")
    p.add_argument("--param", type=_map_param, action="append", default=[], metavar="NAME=VALUE",
                   help="fix a parameter that is not an axis (SI units; repeatable), e.g. --param kappa_co=30")

    p = sub.add_parser("release", help="write a course assignment's student notebook and autograder zip (Otter-Grader)",
                       description="Release a course assignment that this graspstab ships (`--list` names them): "
                       "write OUTDIR/ASSIGNMENT.ipynb, the student notebook to hand out (statements, empty answer "
                       "cells, public tests), and OUTDIR/ASSIGNMENT-autograder.zip, the autograder with every test "
                       "(otter run, Gradescope). OUTDIR is made if missing; existing files are not overwritten. "
                       "Needs graspstab[course].")
    p.add_argument("assignment", nargs="?", metavar="ASSIGNMENT", help="the assignment, e.g. the_paper")
    p.add_argument("outdir", nargs="?", metavar="OUTDIR", help="the folder to write into")
    p.add_argument("--list", action="store_true", help="print the names of the assignments, one per line")

    p = sub.add_parser("grade", help="grade a folder of course-assignment submissions (Otter-Grader)",
                       description="Grade every notebook (.ipynb) in SUBMISSIONS_DIR, all of one assignment "
                       "(one that `release` wrote, from this version of graspstab), with its Otter autograder, "
                       "locally (otter run, no Docker), and write "
                       "a CSV: one row per submission file, one column per question (points earned) and the total.",
                       epilog="Each submission runs in a process of its own on a throwaway copy, within --timeout, "
                       "--cell-timeout and --memory, isolated by bubblewrap where it works; the CSV's status column "
                       "says how it went (graded, timed out, crashed, out of memory, tampered) and notes what "
                       "happened.")
    p.add_argument("submissions", metavar="SUBMISSIONS_DIR", help="the folder of submitted notebooks")
    p.add_argument("--out", required=True, metavar="FILE", help="the CSV file to write, e.g. scores.csv "
                   "(also a status column: graded, timed out, crashed, out of memory, tampered; and notes)")
    p.add_argument("--timeout", type=_positive, default=600.0, metavar="SECONDS",
                   help="the time a submission may take in all; past it, it is stopped and keeps the points "
                   "earned so far (default 600)")
    p.add_argument("--cell-timeout", type=_positive, default=60.0, metavar="SECONDS",
                   help="the time one cell may take; past it, the kernel is interrupted, the cell's question "
                   "scores 0 (timed out) and grading goes on with the next cells (default 60)")
    p.add_argument("--memory", type=_memory, default="2G", metavar="SIZE",
                   help="the address space each process of a submission may use, at least 1G, e.g. 2G or 1536M "
                   "(default 2G; a kernel grading the book's assignments peaks at about 1.4G)")
    p.add_argument("--isolation", choices=("auto", "bwrap", "none"), default="auto",
                   help="run each submission in bubblewrap (bwrap: read-only files but its scratch folder, no "
                   "network, its own /tmp and processes); auto (default) uses it when it works here, else "
                   "warns and runs unisolated; none never uses it")

    p = sub.add_parser("simulate", help="simulate a nudge of a grasp file: the motion, its energy, the contact forces",
                       description="Nudge a grasp file's grasp and let it move (graspstab.dynamics): Lagrange's "
                       "equations in the paper's epsilon with the exact spring energy U(epsilon) of eqs (6)-(15) and "
                       "the objects' inertia from the file (`graspstab example ... --inertia` writes one); no "
                       "gravity, no damping. Prints the paper's verdict, the linear omega^2, how well T + U is "
                       "conserved, the contact forces the motion needs, and where an assumption of the model first "
                       "fails (the run stops there).")
    p.add_argument("grasp", metavar="GRASP.json", help="the grasp file, with each object's inertia")
    p.add_argument("--nudge", type=_numbers, required=True, metavar="X,X,...",
                   help="epsilon at t = 0, released at rest, as numbers separated by commas: alpha_1 .. alpha_5 of "
                   "eq (16) (m, m, rad, m, m), or alpha_1 .. alpha_4 of eq (28) when the objects roll on each other; "
                   "e.g. --nudge 1e-4,0,0,0,0 (--nudge=-1e-4,0,0,0,0 when the first is negative)")
    p.add_argument("--time", type=_positive, required=True, metavar="T",
                   help="how long to simulate, s (at most 100)")
    p.add_argument("--out", metavar="FILE.gif", help="also write an animation of the motion (a GIF, through Pillow)")
    p.add_argument("--json", action="store_true",
                   help="print one JSON object: t, q, energy, the contact forces, friction_ratio, violation, ...")

    p = sub.add_parser("robustness", help="how likely a grasp file's grasp stays stable when fields are spread",
                       description="Draw chosen numbers of a grasp file from distributions (a stiffness or a "
                       "curvature known to a few percent) and count how many of the samples are stable "
                       "(graspstab.design.robustness): the probability, its 95% interval, the counts. A sample "
                       "whose verdict float64 cannot decide is counted apart (the interval holds it either way). "
                       "Fields joined by commas share one draw: both objects' contact curvature is the paper's "
                       "kappa_co. A single finger's force or position spread alone breaks equilibrium (counted "
                       "as such): spread what the grasp keeps balanced under, a stiffness or a curvature.")
    p.add_argument("grasp", metavar="GRASP.json", help="the grasp file")
    p.add_argument("--spread", type=_spread, action="append", required=True, metavar="FIELD=DIST",
                   help="a field of the file (or several joined by commas: one draw for all) and its "
                   "distribution, normal:MEAN:STD or uniform:LOW:HIGH (SI units; repeatable), e.g. --spread "
                   "'objects[0].contact.curvature,objects[1].contact.curvature=normal:53.4:0.534' (kappa_co)")
    p.add_argument("--samples", type=_whole, default=100_000, metavar="N",
                   help="how many samples (default 100000)")
    p.add_argument("--seed", type=_whole, default=0, metavar="S",
                   help="the seed (default 0): the same seed gives the same answer")
    return parser


def _whole(text: str) -> int:
    """A whole number >= 0 (--samples is also checked >= 1 by robustness)."""
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a whole number: {text!r}") from None
    if value < 0:
        raise argparse.ArgumentTypeError(f"must be >= 0 (got {value})")
    return value


def _spread(text: str):
    """FIELD=normal:MEAN:STD or FIELD=uniform:LOW:HIGH -> (FIELD, (kind, a, b))."""
    field, eq, dist = text.partition("=")
    parts = dist.split(":")
    if not eq or not field or len(parts) != 3 or parts[0] not in ("normal", "uniform"):
        raise argparse.ArgumentTypeError(f"write FIELD=normal:MEAN:STD or FIELD=uniform:LOW:HIGH (got {text!r})")
    try:
        a, b = float(parts[1]), float(parts[2])
    except ValueError:
        raise argparse.ArgumentTypeError(f"{parts[0]} takes two numbers (got {dist!r})") from None
    return field, (parts[0], a, b)


def cmd_robustness(args) -> int:
    """The ``robustness`` command: how likely a grasp file's grasp stays
    stable when its fields are spread; prints the counts and the interval.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed options of ``graspstab robustness``: ``grasp``
        (a path), ``spread`` (list of (field, (kind, a, b)), SI units),
        ``samples`` and ``seed`` (int).

    Returns
    -------
    int
        The exit status, 0; bad input raises a
        :class:`~graspstab.errors.GraspstabError`, which :func:`main`
        turns into status 2 and one line on stderr.
    """
    from .design import uncertainty as rb

    grasp = grasp_file.load_grasp(args.grasp)
    if grasp.batch_shape != ():
        raise GraspError("", "holds a batch: robustness spreads a single grasp", args.grasp)
    spread = dict(args.spread)
    fields = [p.strip() for key, _ in args.spread for p in key.split(",")]
    twice = sorted({p for p in fields if fields.count(p) > 1})
    if twice:
        raise UsageError("--spread", f"a field is given twice: {', '.join(twice)}")
    rb.check_fields(grasp, spread)  # a field that is not a number of the grasp, named before any sample
    try:
        result = rb.robustness(functools.partial(rb.grasp_with, grasp), spread, samples=args.samples,
                               seed=args.seed)
    except UsageError as exc:
        field = f"--{exc.field}" if exc.field in ("samples", "seed") else exc.field
        raise UsageError(f"--spread {exc.field[8:-2]}" if exc.field.startswith("spread[") else field,
                         exc.problem) from None
    print(f"grasp: {args.grasp}")
    for field, (kind, a, b) in spread.items():
        print(f"  {field} ~ {kind}({a:g}, {b:g})")
    print(result)
    return 0


def cmd_analyze(args) -> int:
    """The ``analyze`` command: a grasp file's Hessian (SI units: N/m,
    N, N m), eigenvalues, gradient G (N, N m) and verdict, printed.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed options of ``graspstab analyze``: ``grasp``
        (a path) and ``json`` (bool).

    Returns
    -------
    int
        The exit status, 0; bad input raises a
        :class:`~graspstab.errors.GraspstabError`, which :func:`main`
        turns into status 2 and one line on stderr.
    """
    grasp = grasp_file.load_grasp(args.grasp)
    a = analyze(grasp)
    if not all(np.all(np.isfinite(x)) for x in (a.hessian, a.eigenvalues, a.gradient)):  # never printed as a result
        raise GraspError("", f"cannot be analysed: its Hessian or gradient is not finite ({a.reason})", args.grasp)
    if args.json:
        print(json.dumps({"hessian": a.hessian.tolist(), "eigenvalues": a.eigenvalues.tolist(),
                          "gradient": a.gradient.tolist(),
                          "stable": bool(a.stable), "reason": a.reason}, indent=2))
        return 0
    n = grasp.n_coordinates
    kind = ("the objects roll on each other: epsilon = alpha_1..alpha_4, eq (28), H = H^or of eq (29)"
            if grasp.object_friction else
            "the objects may slide on each other: epsilon = alpha_1..alpha_5, eq (16), H = H^os of eq (24)")
    with np.printoptions(precision=6, suppress=False, linewidth=120, floatmode="maxprec"):
        print(f"grasp: {args.grasp} ({kind})")
        print(f"Hessian H ({n} x {n}, SI units):")
        print(a.hessian)
        print(f"eigenvalues: {a.eigenvalues}")
        err = a.eigenvalue_error
        loose = [k for k in range(n) if not err[k] <= PRINTED_DIGITS * abs(a.eigenvalues[k])]
        if loose:  # digits float64 cannot back are said to be so
            print(f"note: float64 rounding bounds the eigenvalues to +- {err}: "
                  + ", ".join(f"eigenvalue {k + 1} ({a.eigenvalues[k]:.3g} +- {err[k]:.2g})" for k in loose)
                  + (" is" if len(loose) == 1 else " are") + " not right to the 6 digits printed")
        print(f"gradient G (eq 37): {a.gradient}")
    print(f"stable: {'yes' if a.stable else 'no'}")
    print(f"reason: {a.reason}")
    return 0


#: An eigenvalue printed to 6 significant digits is right to them when its rounding is below this fraction of it.
PRINTED_DIGITS = 5e-7


def cmd_example(args) -> int:
    """The ``example`` command: the paper's example grasp printed as a
    grasp file.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed options of ``graspstab example``: ``case``
        (int), ``kappa_co`` (1/m), ``param`` (list of (name, value), SI
        units) and ``inertia`` (bool).

    Returns
    -------
    int
        The exit status, 0; bad input raises a
        :class:`~graspstab.errors.GraspstabError`, which :func:`main`
        turns into status 2 and one line on stderr.
    """
    print(grasp_file.dumps(paper.example_grasp(args.case, args.kappa_co, inertia=args.inertia, **dict(args.param))))
    return 0


def cmd_table1(args) -> int:
    """The ``table1`` command: Table 1 printed as markdown or CSV.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed options of ``graspstab table1``: ``format``
        ("markdown" or "csv").

    Returns
    -------
    int
        The exit status, 0; bad input raises a
        :class:`~graspstab.errors.GraspstabError`, which :func:`main`
        turns into status 2 and one line on stderr.
    """
    table = paper.table1()
    print(table.to_csv(index=False) if args.format == "csv" else table.to_markdown(index=False),
          end="" if args.format == "csv" else "\n")
    return 0


def cmd_critical(args) -> int:
    """The ``critical`` command: each case's critical kappa_co (1/m),
    printed one line a case.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed options of ``graspstab critical``: ``lo`` and
        ``hi`` (1/m) and ``param`` (list of (name, value), SI units).

    Returns
    -------
    int
        The exit status, 0; bad input raises a
        :class:`~graspstab.errors.GraspstabError`, which :func:`main`
        turns into status 2 and one line on stderr.
    """
    params = dict(args.param)
    for case in paper.CASES:
        try:
            c = paper.example.critical_crossing(case, args.lo, args.hi, **params)
        except UsageError as exc:  # name the options, not the function's arguments
            raise UsageError("--lo, --hi" if exc.field == "lo, hi" else exc.field, exc.problem) from None
        k = c.value
        spans = ", ".join(f"[{a:.10g}, {b:.10g}]" for a, b in c.undecided[:3]) + (
            ", ..." if len(c.undecided) > 3 else "")
        before = [r for r in c.undecided if k is None or r[0] < k]
        if k is None and c.undecided:  # nothing decided unstable, but not all decided stable: no claim
            where = (f"undecided: float64 cannot decide the verdict for kappa_co in {spans} 1/m, and no kappa_co "
                     f"in [{args.lo:g}, {args.hi:g}] 1/m is decided unstable")
        elif k is None:
            where = f"stays stable for kappa_co in [{args.lo:g}, {args.hi:g}] 1/m"
        elif k == args.lo:  # not a loss of stability: unstable from the start (why, in one phrase)
            a = analyze(paper.example_grasp(case, args.lo, **params))
            where = f"not stable at kappa_co = {args.lo:g} 1/m already ({a.reason})"
        elif len(before) == 1 and before[0][1] == k:  # the zero, located only to a stretch float64 cannot decide
            where = (f"loses stability at kappa_co in [{before[0][0]:.9f}, {k:.9f}] 1/m (float64 cannot decide "
                     "the verdict in between)")
        elif before:  # the loss lies in (or before) a stretch float64 cannot decide: only a bound is known
            where = (f"not stable at kappa_co = {k:.9f} 1/m; float64 cannot decide the verdict for kappa_co in "
                     f"{spans} 1/m, so stability may be lost there already")
        else:
            where = f"loses stability at kappa_co = {k:.9f} 1/m"
        if c.undecided and k is not None and not before:  # say where the verdict could not be told
            where += f"; float64 cannot decide the verdict for kappa_co in {spans} 1/m"
        print(f"case {case}: {where}")
    return 0


def cmd_figures(args) -> int:
    """The ``figures`` command: Figures 5-10 written, one file each.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed options of ``graspstab figures``: ``out``
        (a folder), ``format`` (png, svg or pdf) and ``param``.

    Returns
    -------
    int
        The exit status, 0; bad input raises a
        :class:`~graspstab.errors.GraspstabError`, which :func:`main`
        turns into status 2 and one line on stderr.
    """
    from .paper.figures import eigenvalue_figure  # matplotlib only when a figure is asked for

    out = Path(args.out)
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise UsageError("--out", f"cannot make folder {out} ({exc.strerror})") from None
    check_writable_folder(out)
    params = dict(args.param)
    for case in paper.CASES:  # condition (20) does not depend on kappa_co: one grasp per case tells
        a = analyze(paper.example_grasp(case, float(paper.KAPPA_CO[0]), **params))
        if not a.sliding_ok:
            raise GraspError("--param", f"case {case}: {a.reason}; the eigenvalues of a figure would say nothing "
                             "of stability")
    for case, spec in paper.CASES.items():
        fig = eigenvalue_figure(case, **params)
        path = out / f"figure{spec.figure:02d}_case{case}.{args.format}"
        _save(fig, path)
        print(f"wrote {path} (Figure {spec.figure}, case {case})", flush=True)
    return 0


def _boundary_summary(data) -> str:
    """One phrase: where the map's boundary lies."""
    from . import design  # matplotlib only for `map`

    unit, n = design.UNITS[data.x], data.boundary.size
    crossed = data.crossed
    start = np.isfinite(data.boundary) & ~crossed
    none = n - np.count_nonzero(crossed) - np.count_nonzero(start)
    where = (f"{data.x} = {np.min(data.boundary[crossed]):.6g} to {np.max(data.boundary[crossed]):.6g} {unit} "
             f"for {np.count_nonzero(crossed)} of {n} {data.y} values" if np.any(crossed)
             else f"no change of sign from stable to unstable along {data.x} for any of {n} {data.y} values")
    return f"boundary: {where} ({np.count_nonzero(start)} unstable from the start, {none} without a zero)"


def _save(fig, path: Path) -> None:
    """The figure written to ``path`` (white, 150 dpi) and closed; UsageError when it cannot be written."""
    import matplotlib.pyplot as plt  # matplotlib only when a figure is asked for

    try:
        fig.savefig(path, dpi=150, facecolor="white")
    except OSError as exc:
        raise UsageError("--out", f"cannot write {path} ({exc.strerror or exc})") from None
    finally:
        plt.close(fig)


def cmd_map(args) -> int:
    """The ``map`` command: a stability map of a case written to a file.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed options of ``graspstab map``: ``case``,
        ``x`` and ``y`` (axes, SI units), ``out`` (a path), ``measure``
        and ``param``.

    Returns
    -------
    int
        The exit status, 0; bad input raises a
        :class:`~graspstab.errors.GraspstabError`, which :func:`main`
        turns into status 2 and one line on stderr.
    """
    import matplotlib  # matplotlib only when a figure is asked for

    matplotlib.use("Agg")

    from . import design  # after the backend is chosen: design draws with matplotlib

    out = Path(args.out)
    if out.suffix.lower() not in (".png", ".svg", ".pdf"):
        raise UsageError("--out", f"must end in .png, .svg or .pdf (got {str(out)!r})")
    check_writable_folder(out.parent)
    data = design.map_data(args.case, args.x, args.y, args.measure, **dict(args.param))
    fig = design.figure_from(data)
    _save(fig, out)
    what = "smallest eigenvalue" if data.measure == "eigenvalue" else "unit-free margin"
    print(f"wrote {out} (case {data.case}, {what} over {data.x} x {data.y}, {data.xs.size} x {data.ys.size} "
          f"points); {_boundary_summary(data)}")
    if data.blank:
        parts = []
        if np.any(data.flat):
            parts.append(f"{np.count_nonzero(data.flat)} with kappa_co = 0 (a flat contact is outside the model)")
        if np.any(data.violates_20):
            parts.append(f"{np.count_nonzero(data.violates_20)} where a sliding finger violates condition (20) "
                         "(k - kappa~ f_x <= 0: no energy minimum)")
        sys.stderr.write(f"{PROG} map: note: {data.blank} of {data.values.size} grid points left blank: "
                         + ", ".join(parts) + "\n")
    return 0


def cmd_release(args) -> int:
    """The ``release`` command: a shipped assignment's student notebook
    and autograder zip written (or, with ``--list``, their names).

    Parameters
    ----------
    args : argparse.Namespace
        The parsed options of ``graspstab release``: ``assignment``,
        ``outdir`` and ``list``.

    Returns
    -------
    int
        The exit status, 0; bad input raises a
        :class:`~graspstab.errors.GraspstabError`, which :func:`main`
        turns into status 2 and one line on stderr.
    """
    try:
        import otter  # noqa: F401 - what release runs; only in graspstab[course]

        from .book import grading  # the course tools (nbformat, yaml, otter): only for release and grade
    except ModuleNotFoundError as exc:
        raise UsageError("release", f"needs the course tools, which are not installed (no module {exc.name!r}): "
                         "pip install \"graspstab[course]\"") from None
    if args.list:
        if args.assignment is not None:
            raise UsageError("--list", "takes no ASSIGNMENT or OUTDIR")
        print("\n".join(grading.shipped()))
        return 0
    if args.outdir is None:
        raise UsageError("ASSIGNMENT OUTDIR", "give an assignment and a folder, e.g. `release the_paper handout` "
                         "(`release --list` names the assignments)")
    handout = grading.release(args.assignment, args.outdir)
    print(f"wrote {handout.student} (the student notebook: hand it out under this name)")
    print(f"wrote {handout.autograder} (the autograder: otter run or Gradescope)")
    return 0


def cmd_grade(args) -> int:
    """The ``grade`` command: a folder of submissions graded, the scores
    written as CSV.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed options of ``graspstab grade``: ``submissions``,
        ``out``, ``timeout`` and ``cell_timeout`` (s), ``memory``
        (bytes) and ``isolation``.

    Returns
    -------
    int
        The exit status, 0; bad input raises a
        :class:`~graspstab.errors.GraspstabError`, which :func:`main`
        turns into status 2 and one line on stderr.
    """
    from .book import grading  # the course tools (nbformat, yaml, otter): only for release and grade

    table = grading.grade_folder(args.submissions, args.out, progress=lambda line: print(line, flush=True),
                                 note=lambda line: sys.stderr.write(f"{PROG} grade: note: {line}\n"),
                                 timeout=args.timeout, cell_timeout=args.cell_timeout, memory=args.memory,
                                 isolation=args.isolation,
                                 warn=lambda line: sys.stderr.write(f"{PROG} grade: warning: {line}\n"))
    n = len(table)
    print(f"wrote {args.out} ({n} submission{'' if n == 1 else 's'}, {len(table.columns) - 3} questions)")
    return 0


def cmd_simulate(args) -> int:
    """The ``simulate`` command: a grasp file's motion after a nudge,
    summarised (or as JSON), optionally written as a GIF.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed options of ``graspstab simulate``: ``grasp``,
        ``nudge`` (epsilon: m, m, rad, m (, m)), ``time`` (s), ``out``
        and ``json``.

    Returns
    -------
    int
        The exit status, 0; bad input raises a
        :class:`~graspstab.errors.GraspstabError`, which :func:`main`
        turns into status 2 and one line on stderr.
    """
    from . import dynamics  # scipy.integrate only for `simulate`

    out = Path(args.out) if args.out else None
    if out is not None:
        if out.suffix.lower() != ".gif":
            raise UsageError("--out", f"must end in .gif (got {str(out)!r})")
        check_writable_folder(out.parent)
    grasp = grasp_file.load_grasp(args.grasp)
    try:
        motion = dynamics.simulate(grasp, args.nudge, args.time)
    except GraspstabError as exc:  # name the options, not the function's arguments
        field = {"nudge": "--nudge", "t_end": "--time"}.get(exc.field, exc.field)
        raise type(exc)(field, exc.problem, args.grasp) from None
    if out is not None:
        import matplotlib  # matplotlib only when an animation is asked for

        matplotlib.use("Agg")
        from .book import animation  # after the backend is chosen: it draws with matplotlib

        size = float(np.max(motion.size))
        magnify = max(1.0, float(np.round(2e-3 / size))) if size > 0 else 1.0
        try:
            animation.save_gif(animation.nudge_animation([motion], [Path(args.grasp).name], magnify=magnify), out)
        except UsageError as exc:
            raise UsageError("--out", exc.problem) from None
    if args.json:
        print(json.dumps(motion.to_dict()))
    else:
        print(f"grasp: {args.grasp}")
        print(motion.summary())
    if out is not None:
        print(f"wrote {out}", file=sys.stderr if args.json else sys.stdout)
    return 0


COMMANDS = {"analyze": cmd_analyze, "example": cmd_example, "table1": cmd_table1,
            "critical": cmd_critical, "figures": cmd_figures, "map": cmd_map,
            "release": cmd_release, "grade": cmd_grade, "simulate": cmd_simulate,
            "robustness": cmd_robustness}


def main(argv=None) -> int:
    """Run one command: exit status 0, or 2 with one line on stderr for bad input (1 for a bug, also one line).

    numpy's floating-point warnings never reach stderr: every result printed is
    checked to be finite instead.  ``GRASPSTAB_TRACEBACK=1`` shows a bug's traceback.

    Parameters
    ----------
    argv : list of str or None
        The arguments after the program's name (None: ``sys.argv``).

    Returns
    -------
    int
        The exit status: 0 done, 2 bad input, an output that cannot
        be written or a part not installed, 1 a bug in graspstab.
    """
    try:
        args = build_parser().parse_args(argv)
    except ModuleNotFoundError as exc:  # an option's values come from a part that is not installed (map)
        return _missing_part(PROG, exc)
    try:
        with np.errstate(all="ignore"), warnings.catch_warnings():
            warnings.simplefilter("ignore", RuntimeWarning)
            code = COMMANDS[args.command](args)
        if sys.stdout is None:  # started with its standard output closed: print() wrote nowhere
            raise OSError(errno.EBADF, "the standard output is closed")
        sys.stdout.flush()  # a full disk or a closed pipe shows here, not at exit
        return code
    except GraspstabError as exc:
        sys.stderr.write(f"{PROG} {args.command}: error: {exc}\n")
        return 2
    except OSError as exc:
        if not _output_error(exc):
            return _internal_error(args, exc)
        _silence_stdout()
        sys.stderr.write(f"{PROG} {args.command}: error: cannot write the output: "
                         f"{exc.strerror or type(exc).__name__}\n")
        return 2
    except ModuleNotFoundError as exc:
        return _missing_part(f"{PROG} {args.command}", exc, args)
    except Exception as exc:  # noqa: BLE001 - a bug in graspstab, not bad input: one line all the same
        return _internal_error(args, exc)


#: The extra of pyproject.toml that installs a module the commands import late (tests/test_dependencies.py
#: checks these against pyproject.toml): ``pip install "graspstab[EXTRA]"``.
EXTRA_OF = {"matplotlib": "plot", "PIL": "plot", "contourpy": "plot", "pandas": "tables",
            "otter": "course", "nbformat": "course", "nbclient": "course", "nbconvert": "course",
            "traitlets": "course", "yaml": "course", "psutil": "course"}


def _missing_part(who: str, exc: ModuleNotFoundError, args=None) -> int:
    """A command that needs an optional part which is not installed: one line naming the extra to install."""
    module = (exc.name or "").partition(".")[0]
    extra = EXTRA_OF.get(module)
    if extra is None:  # not an optional part: graspstab itself is broken
        if args is None:
            raise exc
        return _internal_error(args, exc)
    sys.stderr.write(f"{who}: error: needs {module}, which is not installed: "
                     f"pip install \"graspstab[{extra}]\"\n")
    return 2


#: errno values of a write that failed for the user's reasons: a full disk or quota, a closed pipe, a
#: file too large, a device error.
_OUTPUT_ERRNOS = {errno.ENOSPC, errno.EPIPE, errno.EDQUOT, errno.EFBIG, errno.EIO, errno.EBADF}


def _output_error(exc: OSError) -> bool:
    """Whether an OSError that reached main is the standard output failing (nothing else writes unchecked)."""
    return isinstance(exc, BrokenPipeError) or exc.errno in _OUTPUT_ERRNOS


def _silence_stdout() -> None:
    """Point the standard output at os.devnull, so that flushing what is left at exit cannot fail again."""
    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        os.close(devnull)
    except (OSError, ValueError, AttributeError):  # no real file behind sys.stdout (a test's capture)
        pass


def _internal_error(args, exc: Exception) -> int:
    """A bug in graspstab, not bad input: one line all the same (the traceback with GRASPSTAB_TRACEBACK=1)."""
    if os.environ.get("GRASPSTAB_TRACEBACK"):
        raise exc
    try:
        text = one_line(exc)[:300]
    except Exception:  # noqa: BLE001 - an exception whose text cannot be made
        text = ""
    sys.stderr.write(f"{PROG} {args.command}: internal error (a bug in graspstab, please report it; "
                     f"GRASPSTAB_TRACEBACK=1 shows where): {type(exc).__name__}: {text}\n")
    return 1
