"""The PDF edition: `jupyter-book build . --builder pdflatex`, read back with poppler's tools.

One PDF of the whole book: every one of the paper's 40 equation labels typeset as the paper
numbers it (not LaTeX's own numbering), Table 1, Figures 5-10 and every other figure of the
chapters, the bibliography; no unresolved reference ("??") and no raw MyST, HTML or TeX left in
the text; each chapter of the book one chapter of the PDF, the toc's parts its parts. Two pages
are rendered to PNG (_build/screenshots/pdf-*.png) for a person to look at.

The build goes to a temporary folder (--path-output), so it does not touch _build/html.
"""

from __future__ import annotations

import re
import shutil
import subprocess
from pathlib import Path

import nbformat
import pytest
import yaml
from helpers import JUPYTER_BOOK, PAPER_LABELS

ROOT = Path(__file__).resolve().parents[1]

pytestmark = pytest.mark.slow


def _toc() -> tuple[str, list[tuple[str, list[str]]]]:
    toc = yaml.safe_load((ROOT / "_toc.yml").read_text())
    return toc["root"], [(part["caption"], [c["file"] for c in part["chapters"]]) for part in toc["parts"]]


def _title(docname: str) -> str:
    """The first top-level heading of a chapter (a notebook or a MyST page)."""
    path = ROOT / f"{docname}.ipynb"
    if path.exists():
        text = "\n".join(c.source for c in nbformat.read(path, as_version=4).cells if c.cell_type == "markdown")
    else:
        text = (ROOT / f"{docname}.md").read_text()
    return re.search(r"^# (.+)$", text, re.M).group(1).strip()


@pytest.fixture(scope="module")
def pdf(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("pdf")
    for tool in ("xelatex", "latexmk", "xindy", "pdftotext", "pdfimages", "pdftoppm"):
        assert shutil.which(tool), f"{tool} is missing: bash .ci/run installs TeX and poppler-utils"
    r = subprocess.run(JUPYTER_BOOK + ["build", ".", "--builder", "pdflatex", "--path-output", str(out)],
                       capture_output=True, text=True, cwd=ROOT)
    path = out / "_build" / "latex" / "graspstab.pdf"
    assert r.returncode == 0 and path.exists(), (r.stdout + r.stderr)[-4000:]
    return path


@pytest.fixture(scope="module")
def pages(pdf) -> list[str]:
    """The text of each page, as laid out (pdftotext -layout; pages end with a form feed)."""
    text = subprocess.run(["pdftotext", "-layout", str(pdf), "-"], capture_output=True, text=True, check=True).stdout
    return text.split("\f")


TAG = re.compile(r" {4,}\(([0-9]+(?:\.[0-9a-z]+)?)\)[ \t]*$", re.M)


def _notation_pages(pages) -> range:
    """The pages of the notation chapter: from its opening page (CHAPTER ... Notation) to the next opening."""
    starts = [i for i, p in enumerate(pages) if p.lstrip().startswith(("CHAPTER", "Part "))]
    first = next(i for i in starts if "NOTATION" in pages[i].upper()[:1000])
    return range(first, next(i for i in starts if i > first))


def test_every_equation_label_of_the_paper_is_typeset_once_as_the_paper_numbers_it(pages):
    """A display equation's tag sits alone at the right end of its line: "(6.a)" after wide space.

    The notation chapter's tables end their rows with the number of an equation, in the same form:
    its pages are read apart (each number there is one of the paper's)."""
    notation = _notation_pages(pages)
    assert len(notation) >= 2
    tags = TAG.findall("\n".join(p for i, p in enumerate(pages) if i not in notation))
    assert sorted(tags) == PAPER_LABELS  # each once, and no (3.1)-style numbers of LaTeX's own
    listed = TAG.findall("\n".join(pages[i] for i in notation))
    assert listed and set(listed) <= set(PAPER_LABELS), listed


def test_table_1_is_in_the_pdf_with_the_hessian_of_every_case(pages):
    from graspstab import paper

    page = next(p for p in pages if re.search(r"^\s*[0-9.]+\s+Table 1$", p, re.M))
    table = paper.table1()
    assert "Table 1" in page and len(table) == 6
    # the Hessian column is typeset (H^{fs}_{11} + ...): pdftotext sets each row's subscripts on its line
    # (a long row wraps its last term) and the superscripts fs / fr on the line above
    for case in table["Case"]:
        row = next(line for line in page.splitlines() if re.match(rf"^\s*{case}\s+w/", line))
        assert "H11" in row and "H12" in row, row
    assert len(re.findall(r"\bf[sr]\b", page)) >= 4 * len(table)
    assert page.count("A(H11") == 3


def _images_by_page(pdf) -> dict[int, int]:
    listing = subprocess.run(["pdfimages", "-list", str(pdf)], capture_output=True, text=True, check=True).stdout
    counts: dict[int, int] = {}
    for line in listing.splitlines()[2:]:
        fields = line.split()
        if fields[2] == "image":  # not the transparency masks (smask)
            counts[int(fields[0])] = counts.get(int(fields[0]), 0) + 1
    return counts


def test_figures_5_to_10_have_their_heading_caption_and_image(pdf, pages):
    images = _images_by_page(pdf)
    for figure in range(5, 11):
        case = figure - 4
        heading = [k + 1 for k, p in enumerate(pages) if re.search(rf"Figure {figure}: case {case}\b", p)]
        assert heading, f"no heading of Figure {figure}"
        # the numbers printed under the figure open with its caption line
        assert any(f"Figure {figure}, case {case}: eigenvalues" in pages[k - 1] + pages[k] for k in heading)
        assert any(images.get(k, 0) + images.get(k + 1, 0) for k in heading), f"no image near Figure {figure}"


def test_every_figure_of_the_chapters_is_an_image_of_the_pdf(pdf):
    """As many images in the PDF as PNG outputs in the book's notebooks (drawings, Figures 5-10, maps)."""
    root, parts = _toc()
    expected = 0
    for docname in [root] + [d for _, docs in parts for d in docs]:
        path = ROOT / f"{docname}.ipynb"
        if path.exists():
            expected += sum("image/png" in o.get("data", {}) for c in nbformat.read(path, as_version=4).cells
                            if c.cell_type == "code" for o in c.outputs)
    assert expected >= 10 and sum(_images_by_page(pdf).values()) == expected


def test_no_unresolved_reference_and_no_raw_markup(pages):
    leftovers = ["??", "\\tag", "$$", "\\begin{", "{ref}`", "{doc}`", "{cite}`", "{eq}`", ":::", "```",
                 "<p>", "</a>", "<a href", "</div>", "<img"]
    found = {s: [k + 1 for k, p in enumerate(pages) if s in p] for s in leftovers}
    assert {s: ks for s, ks in found.items() if ks} == {}


def test_the_bibliography_is_in_the_pdf(pages):
    titles = re.findall(r"^\s*title = \{([^}]*)\}", (ROOT / "references.bib").read_text(), re.M)
    flat = " ".join(" ".join(pages).split()).lower()
    assert len(titles) >= 2 and [t for t in titles if " ".join(t.split()).lower() not in flat] == []


def test_each_chapter_of_the_book_is_one_chapter_of_the_pdf_in_its_part(pdf):
    """Read from the LaTeX the PDF is made of: \\part per toc part, \\chapter per toc entry, in order."""
    tex = (pdf.parent / "graspstab.tex").read_text()
    root, parts = _toc()
    expected = [("chapter", "Introduction")]
    for caption, docs in parts:
        expected += [("part", caption)] + [("chapter", _title(d)) for d in docs]

    def norm(s):
        return re.sub(r"[^a-z0-9]+", "", s.lower())

    found = re.findall(r"^\\(part|chapter)\{(.*)\}$", tex, re.M)
    assert [(kind, norm(title)) for kind, title in found] == [(kind, norm(title)) for kind, title in expected]


def test_xelatex_typesets_every_character_no_missing_glyph(pdf):
    """xelatex writes "Missing character: There is no X (U+...) in font ..." to its log for a glyph the
    font lacks, and leaves a blank in the PDF (U+274C, printed by Otter's grader on the instructors'
    page, was one: FreeMono has none; _config.yml's latex_elements take it from FreeSerif)."""
    log = (pdf.parent / "graspstab.log").read_text(errors="replace")
    assert "Output written on graspstab.pdf" in log  # the log of the run that made the PDF
    missing = sorted({line.strip() for line in log.splitlines() if line.startswith("Missing character")})
    assert missing == []


def test_no_line_of_the_pdf_runs_far_into_the_margin(pdf):
    """No overfull box wider than 10 pt (the widest left is 8.6 pt, a long word of a chapter): a formula
    read as a list item (raw TeX) once made a line 510 pt too wide."""
    log = (pdf.parent / "graspstab.log").read_text(errors="replace")
    widths = [float(w) for w in re.findall(r"^Overfull \\hbox \(([0-9.]+)pt too wide\)", log, re.M)]
    assert widths and max(widths) < 10.0, sorted(widths)[-5:]


def test_the_table_of_contents_is_headed_contents(pages):
    """Not "The paper" (Sphinx's default: the first toctree's caption)."""
    toc = next(k for k, p in enumerate(pages) if re.search(r"^\s*1\.1\s+What the paper studies\s*\.", p, re.M))
    first = next(line.strip() for line in pages[toc].splitlines() if line.strip())
    assert first.lower() == "contents", first


def test_two_pages_render_for_a_person_to_look_at(pdf, pages):
    """The page with Table 1's Hessians and the one with Figure 5's plot, as PNG under
    _build/screenshots/ (pdf-table1.png, pdf-figure5.png), and not blank."""
    from PIL import Image, ImageStat

    shots = ROOT / "_build" / "screenshots"
    shots.mkdir(parents=True, exist_ok=True)
    images = _images_by_page(pdf)
    heading = next(k + 1 for k, p in enumerate(pages) if re.search(r"Figure 5: case 1\b", p))
    wanted = {"table1": next(k + 1 for k, p in enumerate(pages) if re.search(r"^\s*[0-9.]+\s+Table 1$", p, re.M)),
              "figure5": next(k for k in (heading, heading + 1) if images.get(k))}
    for name, number in wanted.items():
        stem = shots / f"pdf-{name}"
        subprocess.run(["pdftoppm", "-png", "-r", "80", "-singlefile", "-f", str(number), "-l", str(number),
                        str(pdf), str(stem)], check=True)
        image = Image.open(f"{stem}.png").convert("L")
        assert image.size[1] > 800 and ImageStat.Stat(image).stddev[0] > 20  # text and drawings, not a blank page
