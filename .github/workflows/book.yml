# The tests, the book and its PDF edition on every push and pull request; on the main branch the
# site (with the PDF in it) is published on GitHub Pages. Enable Pages once, in the repository's
# Settings -> Pages -> Source: "GitHub Actions" (the README's "Publishing" says more).
#
# The commands are the README's, run verbatim (tests/test_publish.py checks that): the tests through
# the same script the project's CI runs, .ci/run, so the two cannot drift apart.
# Actions are pinned by commit (the tag in the comment), each read at that commit before pinning.
# The tests, the book and the PDF run on each Python that scientific Python supports today (SPEC 0:
# 3.11, 3.12, 3.13); the site is published from the 3.11 run alone.
name: book

on:
  push:
  pull_request:
  workflow_dispatch:

permissions: {}  # nothing by default; each job asks for what it needs

# One run per branch or pull request at a time: a newer push cancels an older run there; on main a
# run is never cancelled (it may be deploying), and the newest push waits for it.
concurrency:
  group: ${{ github.workflow }}-${{ github.ref }}
  cancel-in-progress: ${{ github.ref != 'refs/heads/main' }}

jobs:
  build:
    name: tests, book and PDF (Python ${{ matrix.python }})
    runs-on: ubuntu-24.04
    timeout-minutes: 60
    strategy:
      fail-fast: false  # a failure on one Python does not hide how the others fare
      matrix:
        python: ["3.11", "3.12", "3.13"]
    permissions:
      contents: read  # to check out the repository
    steps:
      - name: Check out
        uses: actions/checkout@3d3c42e5aac5ba805825da76410c181273ba90b1  # v7.0.1
        with:
          persist-credentials: false

      - name: Python ${{ matrix.python }}
        uses: actions/setup-python@5fda3b95a4ea91299a34e894583c3862153e4b97  # v7.0.0
        with:
          python-version: ${{ matrix.python }}
          cache: pip  # keyed on requirements.txt

      - name: Install and run every test (the README's test command)
        run: bash .ci/run

      - name: Build the book (the README's quick start)
        run: pip install -r requirements.txt && jupyter-book build . -W -n --keep-going

      - name: Build the PDF edition into the site
        run: |
          jupyter-book build . --builder pdflatex
          cp _build/latex/graspstab.pdf _build/html/graspstab.pdf

      - name: Upload the site
        if: github.event_name != 'pull_request' && github.ref == 'refs/heads/main' && matrix.python == '3.11'
        uses: actions/upload-pages-artifact@fc324d3547104276b827a68afc52ff2a11cc49c9  # v5.0.0
        with:
          path: _build/html

  deploy:
    name: publish on GitHub Pages
    if: github.event_name != 'pull_request' && github.ref == 'refs/heads/main'
    needs: build
    runs-on: ubuntu-24.04
    timeout-minutes: 15
    permissions:
      pages: write     # to deploy to Pages
      id-token: write  # to verify that the deployment comes from this workflow
    # One deployment at a time; a queued one waits, and one in progress is never cancelled
    # (as actions/deploy-pages and GitHub's Pages starter workflows document).
    concurrency:
      group: pages
      cancel-in-progress: false
    environment:
      name: github-pages
      url: ${{ steps.deployment.outputs.page_url }}
    steps:
      - name: Deploy
        id: deployment
        uses: actions/deploy-pages@cd2ce8fcbc39b97be8ca5fce6e763baed58fa128  # v5.0.0
