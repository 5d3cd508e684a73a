# Jupyter Book 1.x configuration (jupyter-book==1.0.4.post1): `jupyter-book build . -W -n --keep-going`
title: "Grasp stability of two objects, executable"
author: "The graspstab authors"
copyright: "2026"
logo: ""
description: >-
  An executable edition of "Grasp Stability Analysis of Two Objects with both Friction and
  Frictionless Contacts in Two Dimensions": every equation walked through and evaluated.
exclude_patterns: [_build, "**.ipynb_checkpoints", README.md, "tests/**", "benchmarks/**", "graspstab/**", "book/student/**"]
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

repository:
  url: https://github.com/graspstab/graspstab
  branch: main
  path_to_book: ""

launch_buttons:
  notebook_interface: classic
  binderhub_url: "https://mybinder.org"
  colab_url: "https://colab.research.google.com"

html:
  use_repository_button: true
  use_issues_button: false
  use_edit_page_button: false
  use_download_button: true
  home_page_in_navbar: true

latex:
  latex_documents:
    targetname: graspstab.tex

sphinx:
  extra_extensions:
    - sphinx.ext.autodoc
    - sphinx.ext.viewcode
    - sphinx_exercise
  config:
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
