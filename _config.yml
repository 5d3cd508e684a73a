# Jupyter Book 1.x configuration (jupyter-book==1.0.4.post1): `jupyter-book build . -W -n --keep-going`
title: "Grasp stability of two objects, executable"
author: "The graspstab authors"
copyright: "2026"
logo: ""
description: >-
  An executable edition of "Grasp Stability Analysis of Two Objects with both Friction and
  Frictionless Contacts in Two Dimensions": every equation walked through and evaluated.
exclude_patterns: [_build, "**.ipynb_checkpoints", README.md, "tests/**", "benchmarks/**", "graspstab/**", "book/student/**", "book/assignments/**"]
only_build_toc_files: true

execute:
  # The book publishes the outputs committed with the notebooks; nbval (in the tests) re-runs
  # every notebook and fails when a stored output differs from what the code now produces.
  execute_notebooks: "off"

parse:
  myst_enable_extensions: [amsmath, dollarmath, colon_fence, deflist, substitution]
  myst_heading_anchors: 3

bibtex_bibfiles:
  - references.bib

# The repository's address is set here, and only here, by `python .ci/set_repository.py URL`
# (https://github.com/OWNER/REPO): it writes the address, turns on the repository, Binder and
# Colab buttons below, and updates the files that repeat it (README.md, pyproject.toml,
# CITATION.cff, the student notebooks' first cell); tests/test_publish.py checks that they agree.
# Unset ("") the book points at no repository: no repository or launch buttons.
repository:
  url: ""
  branch: main
  path_to_book: ""  # the book is at the top of the repository: a chapter is book/NAME.ipynb there

launch_buttons:
  notebook_interface: classic
  binderhub_url: ""  # "https://mybinder.org" once the address is set
  colab_url: ""  # "https://colab.research.google.com" once the address is set

html:
  use_repository_button: false  # true once the address is set
  use_issues_button: false
  use_edit_page_button: false
  use_download_button: true
  home_page_in_navbar: true

latex:
  # The PDF edition: `jupyter-book build . --builder pdflatex` -> _build/latex/graspstab.pdf.
  # Sphinx's own LaTeX (jupyter-book's class needs bbm.sty, only in Debian's texlive-fonts-extra),
  # run by xelatex (sphinx.config.latex_engine below) so that Unicode in the outputs typesets.
  use_jupyterbook_latex: false
  latex_documents:
    targetname: graspstab.tex

sphinx:
  local_extensions:
    latex_tags: book/_ext  # the PDF edition: the paper's equation numbers, one chapter per chapter, the parts
  extra_extensions:
    - sphinx.ext.autodoc
    - sphinx.ext.viewcode
    - sphinx_exercise
    - graspstab.book.explore  # copies BokehJS into _static/bokeh/ (the explorable figures; no CDN)
  config:
    latex_engine: xelatex  # the PDF edition (see latex: above); its index needs Debian's xindy
    latex_elements:
      # Glyphs that Sphinx's fonts lack (FreeMono has no U+274C, which Otter's grader prints on the
      # instructors' page, nor U+2705): typeset from FreeSerif, Sphinx's main font, which has them.
      # tests/test_pdf.py checks that xelatex's log has no "Missing character".
      preamble: |
        \usepackage{newunicodechar}
        \newfontfamily\graspstabsymbols{FreeSerif}[Extension=.otf]
        \newunicodechar{❌}{{\graspstabsymbols ❌}}
        \newunicodechar{✅}{{\graspstabsymbols ✅}}
    hide_solutions: false  # book/student_edition.py builds the edition without solutions
    html_context:
      default_mode: light
    html_show_copyright: true
    mathjax_path: https://cdn.jsdelivr.net/npm/mathjax@3/es5/tex-mml-chtml.js
    mathjax3_config:
      tex:
        tags: none
    autodoc_typehints: none
    autodoc_member_order: bysource
    bibtex_default_style: unsrt
    bibtex_reference_style: label
    suppress_warnings: ["mystnb.unknown_mime_type"]
