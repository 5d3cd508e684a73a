"""Sphinx extension for the PDF edition (LaTeX builder only; the HTML site is not touched).

1. The paper's equation numbers. Sphinx's LaTeX writer wraps every display formula ``$$ ... $$``
   in ``\\begin{split}``, where amsmath forbids ``\\tag`` ("\\tag not allowed here"; the HTML
   writer wraps only formulas with ``\\\\``). The tag is moved out of the split, to the
   ``equation*`` around it, where amsmath allows it:

       $$ f = K x \\tag{5} $$  ->  \\begin{equation*}\\begin{split}f = K x\\end{split}\\tag{5}\\end{equation*}

   so the PDF shows the paper's number, not one of LaTeX's own. Top-level amsmath environments
   (``\\begin{equation*} ... \\tag{1} \\end{equation*}``) are left as they are.
2. One book chapter, one PDF chapter. Sphinx takes the root page's title for the book's title and
   makes each of its sections a chapter; here the root page (the introduction) becomes one
   chapter, "Introduction", its sections the chapter's sections.
3. The parts of ``_toc.yml`` (their captions) become LaTeX parts; Sphinx would drop them, and name
   the table of contents after the first one.
4. The list of references goes into the book's Bibliography chapter instead of opening a second,
   unnumbered chapter of the same name after it.
5. The site links the PDF: the role ``{pdf-edition}`text``` is, on an HTML page, a link to
   ``graspstab.pdf`` at the top of the site (the CI workflow copies ``_build/latex/graspstab.pdf``
   there after both builds); in the PDF itself, plain text.
"""

from __future__ import annotations

import re

from docutils import nodes
from sphinx import addnodes
from sphinx.transforms.post_transforms import SphinxPostTransform

TAG = re.compile(r"\\tag\{([^{}]*)\}")
INTRODUCTION = "Introduction"


def untangle(tex: str) -> str | None:
    """The formula with its one \\tag outside the split, or None when there is nothing to move."""
    tags = TAG.findall(tex)
    body = TAG.sub("", tex).strip()
    if len(tags) != 1 or "\n\n" in body:  # no tag, several tags, or several equations: as Sphinx does
        return None
    return f"\\begin{{equation*}}\\begin{{split}}{body}\\end{{split}}\\tag{{{tags[0]}}}\\end{{equation*}}"


class TagOutsideSplit(SphinxPostTransform):
    default_priority = 200
    builders = ("latex",)

    def run(self, **kwargs) -> None:
        for node in self.document.findall(nodes.math_block):
            if node.get("nowrap"):
                continue
            tex = untangle(node.astext())
            if tex is not None:
                node.children = [nodes.Text(tex)]
                node["nowrap"] = True


def _holds_a_chapter(node: nodes.Node) -> bool:
    return isinstance(node, addnodes.start_of_file) or any(node.findall(addnodes.start_of_file))


class BookStructure(SphinxPostTransform):
    """The root page as one chapter, and the toc's parts as LaTeX parts (on the assembled book)."""

    default_priority = 210
    builders = ("latex",)

    def run(self, **kwargs) -> None:
        root = self.env.config.root_doc
        if self.document.get("docname") != root:  # only the whole book, as the LaTeX builder assembles it
            return
        top = next(iter(self.document.findall(nodes.section)), None)
        if top is None:
            return
        # 2. everything of the root page before the first included chapter -> one chapter
        body = top.children[1:]
        first = next((k for k, child in enumerate(body) if _holds_a_chapter(child)), len(body))
        if first:
            chapter = nodes.section(ids=["pdf-introduction"], names=["pdf introduction"])
            chapter["docname"] = root
            chapter += nodes.title(INTRODUCTION, INTRODUCTION)
            for child in body[:first]:
                top.remove(child)
                chapter += child
            top.insert(1, chapter)
        # 3. a \part before the first chapter of each captioned toctree of the root page
        starts = {n["docname"]: n for n in self.document.findall(addnodes.start_of_file)}
        for toctree in self.env.get_doctree(root).findall(addnodes.toctree):
            caption, files = toctree.get("caption"), toctree.get("includefiles") or []
            if caption and files and files[0] in starts:
                sof = starts[files[0]]
                text = caption.replace("\\", "").replace("{", "").replace("}", "")
                sof.parent.insert(sof.parent.index(sof), nodes.raw("", f"\\part{{{text}}}\n", format="latex"))


# 3. Sphinx names the table of contents after the first toctree's caption ("The paper"), by adding
# \renewcommand{\contentsname}{The paper} to polyglossia's \captionsenglish, which runs at
# \begin{document}.  The table of contents comes after that: renaming it right there wins (adding to
# \captionsenglish there, as before, changed nothing: the hook had already run).
CONTENTS = "\\renewcommand{\\contentsname}{Contents}\\sphinxtableofcontents"
# 4. thebibliography opens with \chapter*{\bibname}: swallow that one call inside the environment.
BIBLIOGRAPHY = ("\\renewenvironment{sphinxthebibliography}[1]"
                "{\\def\\chapter*##1{}\\begin{thebibliography}{#1}}{\\end{thebibliography}}\n")


def _latex_elements(app, config) -> None:
    config.latex_elements.setdefault("tableofcontents", CONTENTS)
    config.latex_elements["preamble"] = config.latex_elements.get("preamble", "") + BIBLIOGRAPHY


class pdf_edition(nodes.Inline, nodes.TextElement):  # noqa: N801 (a docutils node class)
    """The text of a link to the PDF edition, resolved per builder."""


def pdf_edition_role(name, rawtext, text, lineno, inliner, options=None, content=None):
    return [pdf_edition(rawtext, text)], []


PDF_NAME = "graspstab.pdf"


class PdfLink(SphinxPostTransform):
    """``{pdf-edition}``: a link to the PDF at the site's top in HTML, its text elsewhere."""

    default_priority = 200

    def run(self, **kwargs) -> None:
        from sphinx.util.osutil import relative_uri

        for node in list(self.document.findall(pdf_edition)):
            if self.app.builder.format == "html":
                base = self.app.builder.get_target_uri(self.env.docname)
                new = nodes.reference("", node.astext(), refuri=relative_uri(base, PDF_NAME), internal=False)
            else:
                new = nodes.Text(node.astext())
            node.replace_self(new)


def setup(app):
    app.add_node(pdf_edition)
    app.add_role("pdf-edition", pdf_edition_role)
    app.add_post_transform(PdfLink)
    app.add_post_transform(TagOutsideSplit)
    app.add_post_transform(BookStructure)
    app.connect("config-inited", _latex_elements)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
