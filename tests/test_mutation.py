"""The tests can see a wrong coefficient: each coefficient of the closed forms, perturbed by 1e-9, is caught.

Every product, quotient and added term that the fused assembly of graspstab.core.assembly
(:func:`_object_sums`, :func:`_combine`, :func:`_add_object`, :func:`_affine`, :func:`condition_20`) builds H and G
from is listed below.  For each, the module's source is rewritten with that one term
multiplied by (1 + 1e-9), executed as a module of its own, and compared with the brute force
(graspstab.verification.brute_force) on the paper's example and on random grasps, at the
tolerances of tests/test_closed_forms.py.  The unchanged source must pass, and every
mutant must fail.
"""

from __future__ import annotations

import importlib.util
import inspect
import io
import tokenize

import numpy as np
import pytest
from test_closed_forms import GRADIENT_TOL, SCALED_TOL

from graspstab import paper
from graspstab.core import assembly
from graspstab.verification import brute_force as bf
from graspstab.verification.random_grasps import random_grasps

PERTURB = "(1 + 1e-9)"

#: (name, term as written in the source, which occurrence of it); a term "A | B" means the term A
#: where it stands inside the first occurrence of B.
TERMS = [
    # one finger's numbers in Sigma_coi (eqs 2, 7, 12) and its arms
    ("n_x in Sigma_coi", "gamma * (ncx * nfx + ncy * nfy)", 1),
    ("n_y in Sigma_coi", "gamma * (ncx * nfy - ncy * nfx)", 1),
    ("c x n at o = 0", "qx * nfy - qy * nfx", 1),
    ("c . n at o = 0", "qx * nfx + qy * nfy", 1),
    # rolling and sliding stiffness, eqs (19), (23)
    ("f_x / (kappa_c + kappa_f), rolling", "_div(fx, ksum)", 1),
    ("kappa~ f_x in D, condition (20)", "_div(kappa_c * kappa_f, kappa_c + kappa_f) * f_x", 1),
    ("K^fs_y of eq (19)", "_div(-_div(kc * kf, ksum) * fx * ky, D)", 1),
    ("the cross term lambda f_x k_y / D", "_div(_div(kf, ksum) * fx * ky, D)", 1),
    ("the e3 e3 term of a sliding finger", "_div(fx * (_div(ky, ksum) - _div(kf, ksum) * fx), D)", 1),
    ("W f, rolling, x", "fx * nx - fy * ny", 1),
    ("W f, rolling, y", "fx * ny + fy * nx", 1),
    ("W f, sliding, x", "fx * nx | Wfx, Wfy = fx * nx, fx * ny", 1),
    ("W f, sliding, y", "fx * ny | Wfx, Wfy = fx * nx, fx * ny", 1),
    ("2 lambda f_x k_y / D - f_x", "2.0 * cross_t - fx", 1),
    # M_ij's entries and their coefficients in o
    ("M_xx", "kx * nx * nx + K * ny * ny", 1),
    ("M_xy", "(kx - K) * nx * ny", 1),
    ("M_yy", "kx * ny * ny + K * nx * nx", 1),
    ("M_xz at o = 0", "kx * nx * a0 - K * ny * b0 - cross_t * ny", 1),
    ("M_xz along o_x", "kx * nx * au - K * ny * bu", 1),
    ("M_xz along o_y", "kx * nx * av - K * ny * bv", 1),
    ("M_yz at o = 0", "kx * ny * a0 + K * nx * b0 + cross_t * nx", 1),
    ("M_yz along o_x", "kx * ny * au + K * nx * bu", 1),
    ("M_yz along o_y", "kx * ny * av + K * nx * bv", 1),
    ("c x n, the arm of M_zz",
     "cr.at_contact + u * cr.d_ox if skip_v else cr.at_contact + u * cr.d_ox + v * cr.d_oy", 1),
    ("c . n, the arm of M_zz",
     "dt.at_contact + u * dt.d_ox if skip_v else dt.at_contact + u * dt.d_ox + v * dt.d_oy", 1),
    ("M_zz, the k_x w_x term and f_y", "a * (m.k_x * a + m.f_y)", 1),
    ("M_zz, the K w_t term and the cross term", "b * (m.K * b + m.l_t)", 1),
    ("M_zz, the rest of the e3 e3 term", "m.e3 | + m.l_t) + m.e3)", 1),
    ("M_zz at o = 0, the k_x w_x term and f_y", "a0 * (m.k_x * a0 + m.f_y)", 1),
    ("M_zz at o = 0, the K w_t term and the cross term", "b0 * (m.K * b0 + m.l_t)", 1),
    ("M_zz at o = 0, the rest of the e3 e3 term", "m.e3 | b0 * (m.K * b0 + m.l_t) + m.e3)", 1),
    ("W f along e3 at o = 0", "f_n * a0 + f_t * b0", 1),
    ("W f along e3, o_x", "f_n * au + f_t * bu", 1),
    ("W f along e3, o_y", "f_n * av + f_t * bv", 1),
    ("s_b of eq (19)", "fx * nx - fy * ny", 2),
    # the object's numbers, eqs (2), (7)
    ("o_x = -n_x / kappa_co", "_div(-ncx, kappa_co)", 1),
    ("o_y = -n_y / kappa_co", "_div(-ncy, kappa_co)", 1),
    ("affine, o_x term (no o_y)", "u * cu", 1),
    ("affine, o_x term", "u * cu", 2),
    ("affine, o_y term", "v * cv", 1),
    # E_coi M E_coi^T and E_coi W f, eqs (19), (24), (29), (37)
    ("e1 = -gamma / kappa_co of E_coi", "_div(-gamma, kappa_co)", 1),
    ("gamma kappa_co of A E_coi (eq 29)", "gamma * kappa_co", 1),
    ("H00", 'M["xx"] | ((0, 0), M["xx"])', 1),
    ("H01", 'M["xy"] | ((1, 0), M["xy"])', 1),
    ("H11", 'M["yy"] | ((1, 1), M["yy"])', 1),
    ("H02, about the contact point", 'at_contact["xz"] | ((2, 0), at_contact["xz"])', 1),
    ("H12, about the contact point", 'at_contact["yz"] | ((2, 1), at_contact["yz"])', 1),
    ("row 2 of E M, about the contact point",
     'at_contact["zz"] - e1 * (at_contact["yz"] - at_contact["f_x_co"])', 1),
    ("s_b in row 2 of E M", 'at_contact["yz"] - at_contact["f_x_co"]', 1),
    ("H22, about the contact point", 'at_contact["zz"] | ((2, 2), at_contact["zz"])', 1),
    ("H0r", 'M["xz"] * t', 1),
    ("H1r", 'M["yz"] * t', 1),
    ("H2r", "E_Mz * t", 1),
    ("Hrr", 'M["zz"] * t * t', 1),
    ("G0", "Wf_x | (0, Wf_x)", 1),
    ("G1", "Wf_y | (1, Wf_y)", 1),
    ("G2, about the contact point", 'at_contact["Wf_z"] | (2, at_contact["Wf_z"])', 1),
    ("Gr", "t * Wf_z", 1),
]

SOURCE = inspect.getsource(assembly)


def _prose_spans(source: str) -> list[tuple[int, int]]:
    """(start, end) offsets of the strings and comments of a source: a term found there is not code."""
    lines = source.splitlines(keepends=True)
    offsets = np.cumsum([0] + [len(line) for line in lines])
    spans = []
    for tok in tokenize.generate_tokens(io.StringIO(source).readline):
        if tok.type in (tokenize.STRING, tokenize.COMMENT):
            spans.append((offsets[tok.start[0] - 1] + tok.start[1], offsets[tok.end[0] - 1] + tok.end[1]))
    return spans


PROSE = _prose_spans(SOURCE)


def _in_code(start: int) -> bool:
    return not any(a <= start < b for a, b in PROSE)


def _occurrences(text: str) -> list[int]:
    """Where text stands in the code of the source (not in its docstrings and comments)."""
    out, start = [], SOURCE.find(text)
    while start >= 0:
        if _in_code(start):
            out.append(start)
        start = SOURCE.find(text, start + 1)
    return out


def _where(term: str, occurrence: int) -> tuple[int, str]:
    """Where the term stands in the code, and the term itself."""
    term, _, context = term.partition(" | ")
    if context:
        return _occurrences(context)[0] + context.index(term), term
    return _occurrences(term)[occurrence - 1], term


def _mutated(term: str, occurrence: int) -> str:
    """The source with the given occurrence of term multiplied by PERTURB."""
    start, term = _where(term, occurrence)
    if term.startswith("+= "):  # an added term: `+= x` -> `+= (x) * PERTURB`
        new = f"+= ({term[3:].strip()}) * {PERTURB} "
    else:
        new = f"(({term}) * {PERTURB})"
    return SOURCE[:start] + new + SOURCE[start + len(term):]


def _module(source: str, name: str):
    spec = importlib.util.spec_from_loader(f"graspstab.core._mutant_{name}", loader=None)
    module = importlib.util.module_from_spec(spec)
    module.__package__ = "graspstab.core"
    exec(compile(source, f"<assembly, {name}>", "exec"), module.__dict__)  # noqa: S102
    return module


@pytest.fixture(scope="module")
def references():
    """Grasps that exercise every term, with their brute-force Hessians and gradients."""
    grasps = [paper.example_grasp(c, k) for c in paper.CASES for k in (20.0, 53.5, 75.0)]
    grasps += random_grasps(40, seed=7)
    return [(g, bf.brute_force(g)) for g in grasps]


def _force_scale(g) -> float:
    """A size for G made of the grasp's inputs: the sum of the fingertip forces (N) times the larger of 1 and
    the largest distance of a finger contact from its object's contact point (m).  G vanishes in equilibrium,
    so it cannot be its own scale."""
    F = sum(float(np.hypot(*f.force)) for _, _, f in g.fingers)
    L = max(float(np.hypot(*(f.position - g.objects[i].contact.position))) for i, _, f in g.fingers)
    return F * max(1.0, L)


def _caught(module, references) -> bool:
    for g, ref in references:
        if bf.scaled_difference(module.hessian(g), ref.hessian) >= SCALED_TOL:
            return True
        scale = max(float(np.max(np.abs(ref.gradient))), _force_scale(g))
        if np.max(np.abs(module.gradient(g) - ref.gradient)) > GRADIENT_TOL * scale:
            return True
    return False


def test_every_listed_term_is_in_the_source_as_often_as_listed():
    for name, term, occurrence in TERMS:
        bare, _, context = term.partition(" | ")
        assert len(_occurrences(context or bare)) >= occurrence, f"{name}: {term!r} is not (or no longer) in the code"
    assert len(TERMS) >= 50


def test_the_unchanged_source_passes(references):
    assert not _caught(_module(SOURCE, "control"), references)


@pytest.mark.parametrize("name, term, occurrence", TERMS, ids=[t[0] for t in TERMS])
def test_a_term_perturbed_by_1e9_is_caught(references, name, term, occurrence):
    source = _mutated(term, occurrence)
    assert source != SOURCE
    assert _caught(_module(source, name.replace(" ", "_")), references), f"{name} perturbed by 1e-9 goes unseen"
