"""Set the repository's address, the one setting a publisher makes (README, "Publishing").

    python .ci/set_repository.py https://github.com/OWNER/REPO    # set it
    python .ci/set_repository.py --unset                         # back to no address

The address lives in ``_config.yml`` (``repository.url``). This writes it there, turns the book's
repository, Binder and Colab buttons on (off when unset), and rewrites every place that repeats it
or the site's address derived from it (https://OWNER.github.io/REPO/, where the workflow publishes
the book): the README's "Read it online" and install lines, ``[project.urls]`` in pyproject.toml,
``repository-code`` and ``url`` in CITATION.cff, and the first cell of the student notebooks (which
installs graspstab from the repository where it is missing). tests/test_publish.py checks that
all of them agree with ``_config.yml``. Commit the result.
"""

from __future__ import annotations

import importlib.util
import re
import sys
from pathlib import Path

import nbformat

ROOT = Path(__file__).resolve().parents[1]
ADDRESS = re.compile(r"https://github\.com/([A-Za-z0-9](?:[A-Za-z0-9-]{0,38}))/([A-Za-z0-9._-]{1,100})")
PLACEHOLDER = "https://github.com/OWNER/REPO"  # what the README's install line shows while unset
BINDER, COLAB = "https://mybinder.org", "https://colab.research.google.com"


class AddressError(ValueError):
    pass


def parse(url: str) -> tuple[str, str]:
    """(owner, repository) of a GitHub address https://github.com/OWNER/REPO, or AddressError."""
    m = ADDRESS.fullmatch(url)
    if not m or m.group(2).endswith(".git") or m.group(2) in (".", ".."):
        raise AddressError(f"not a GitHub repository address https://github.com/OWNER/REPO: {url!r}")
    return m.group(1), m.group(2)


def site(url: str) -> str:
    """The GitHub Pages address of the repository's site ("" while no address is set)."""
    if not url:
        return ""
    owner, repo = parse(url)
    if repo.lower() == f"{owner.lower()}.github.io":  # a user or organisation site
        return f"https://{owner.lower()}.github.io/"
    return f"https://{owner.lower()}.github.io/{repo}/"


def configured(root: Path = ROOT) -> str:
    """The address set in root's _config.yml ("" while unset), read as the book reads it."""
    return _make_exercises(root).repository_url()


# -- what each file says, for an address ("" = unset) ------------------------------------------------
def readme_site_line(url: str) -> str:
    if not url:
        return "Read it online: not published yet (see [Publishing](#publishing))."
    return f"Read it online: <{site(url)}>, and the PDF edition: <{site(url)}graspstab.pdf>."


def readme_install_line(url: str) -> str:
    return f'pip install "graspstab @ git+{url or PLACEHOLDER}"'


def project_urls(url: str) -> dict[str, str]:
    if not url:
        return {}
    return {"Homepage": site(url), "Documentation": site(url), "Source": url, "Issues": f"{url}/issues"}


def citation_fields(url: str) -> dict[str, str]:
    return {"repository-code": url, "url": site(url)} if url else {}


def _make_exercises(root: Path):
    spec = importlib.util.spec_from_file_location("make_exercises", root / "book" / "make_exercises.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


# -- rewriting ------------------------------------------------------------------------------------
def _replace_line(text: str, pattern: str, line: str, name: str) -> str:
    new, n = re.subn(pattern, lambda m: line, text, count=1, flags=re.M)
    if n != 1:
        raise AddressError(f"{name}: no line matching {pattern!r} to rewrite")
    return new


def _quoted(value: str) -> str:
    return f'"{value}"'


def write_config(text: str, url: str) -> str:
    q = _quoted
    text = _replace_line(text, r"^  url: .*$", f"  url: {q(url)}", "_config.yml")
    text = _replace_line(text, r"^  binderhub_url: [^#\n]*", f"  binderhub_url: {q(url and BINDER)}  ",
                         "_config.yml")
    text = _replace_line(text, r"^  colab_url: [^#\n]*", f"  colab_url: {q(url and COLAB)}  ", "_config.yml")
    return _replace_line(text, r"^  use_repository_button: [^#\n]*",
                         f"  use_repository_button: {'true' if url else 'false'}  ", "_config.yml")


def write_pyproject(text: str, url: str) -> str:
    text = re.sub(r"\n\[project\.urls\]\n(?:[^\[\n].*\n)*\n*", "\n", text)
    urls = project_urls(url)
    if urls:
        table = "[project.urls]\n" + "".join(f'{k} = "{v}"\n' for k, v in urls.items()) + "\n"
        if "\n[project.scripts]" not in text:
            raise AddressError("pyproject.toml: no [project.scripts] table to put [project.urls] before")
        text = text.replace("\n[project.scripts]", "\n" + table + "[project.scripts]", 1)
    return text


def write_citation(text: str, url: str) -> str:
    text = re.sub(r"^(?:repository-code|url): .*\n", "", text, flags=re.M)
    fields = "".join(f'{k}: "{v}"\n' for k, v in citation_fields(url).items())
    new, n = re.subn(r"^(license: .*\n)", lambda m: m.group(1) + fields, text, count=1, flags=re.M)
    if n != 1:
        raise AddressError("CITATION.cff: no license line to put the address after")
    return new


def write_readme(text: str, url: str) -> str:
    text = _replace_line(text, r"^Read it online: .*$", readme_site_line(url), "README.md")
    return _replace_line(text, r'^pip install "graspstab @ git\+.*$', readme_install_line(url), "README.md")


def write_student_notebooks(root: Path, url: str) -> None:
    """The first cell of each student notebook, for the address; its (empty) outputs stay as they are."""
    setup = _make_exercises(root).student_setup(url)
    for path in sorted((root / "book" / "student").glob("*.ipynb")):
        nb = nbformat.read(path, as_version=4)
        first = next(c for c in nb.cells if c.cell_type == "code")
        if first.source != setup:
            first.source = setup
            nbformat.write(nb, path)


def set_repository(root: Path, url: str) -> None:
    if url:
        parse(url)
    for name, write in (("_config.yml", write_config), ("pyproject.toml", write_pyproject),
                        ("CITATION.cff", write_citation), ("README.md", write_readme)):
        path = root / name
        path.write_text(write(path.read_text(), url))
    write_student_notebooks(root, url)


def main(argv: list[str]) -> int:
    if argv == ["--unset"]:
        url = ""
    elif len(argv) == 1 and not argv[0].startswith("-"):
        url = argv[0].rstrip("/")
    else:
        sys.stderr.write("usage: python .ci/set_repository.py https://github.com/OWNER/REPO | --unset\n")
        return 2
    try:
        set_repository(ROOT, url)
    except AddressError as e:
        sys.stderr.write(f"set_repository.py: error: {e}\n")
        return 2
    print(f"repository address: {url or 'unset'}" + (f"; the site: {site(url)}" if url else ""))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
