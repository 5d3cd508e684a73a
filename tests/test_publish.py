"""Publishing: the workflow that tests and deploys the book, the one repository address, the
citation metadata, and a package that installs and works without the repository.

Offline throughout: check-jsonschema's bundled schemas (GitHub workflows, CFF 1.2.0), zizmor's
offline audits, and pip from its cache or the package index only. The PDF edition is tested in
tests/test_pdf.py.
"""

from __future__ import annotations

import csv
import importlib.util
import json
import os
import posixpath
import re
import shutil
import subprocess
import sys
import sysconfig
import tomllib
import zipfile
from pathlib import Path

import nbformat
import pytest
import solution_search
import yaml
from helpers import JUPYTER_BOOK

from graspstab.book import grading

ROOT = Path(__file__).resolve().parents[1]
WORKFLOW = ROOT / ".github" / "workflows" / "book.yml"
SCRIPTS = Path(sysconfig.get_path("scripts"))
EXAMPLE_URL = "https://github.com/example-owner/example-book"  # an address for the tests to set in a copy


def _load(name: str, path: Path):
    spec = importlib.util.spec_from_file_location(name, path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


repo = _load("set_repository", ROOT / ".ci" / "set_repository.py")
make_exercises = _load("make_exercises", ROOT / "book" / "make_exercises.py")


def _workflow() -> dict:
    return yaml.safe_load(WORKFLOW.read_text())


def _run_lines(job: dict) -> list[str]:
    return [line.strip() for step in job["steps"] for line in step.get("run", "").splitlines() if line.strip()]


def _bash_blocks(markdown: str) -> list[list[str]]:
    return [[line for line in block.splitlines() if line.strip()]
            for block in re.findall(r"^```bash\n(.*?)^```", markdown, re.S | re.M)]


def _readme_section(title: str) -> str:
    text = (ROOT / "README.md").read_text()
    m = re.search(rf"^## {re.escape(title)}\n(.*?)(?=^## |\Z)", text, re.S | re.M)
    assert m, f"README has no section {title!r}"
    return m.group(1)


# -- the workflow ---------------------------------------------------------------------------------
def _check_jsonschema(schema: str, path: Path) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "check_jsonschema", "--builtin-schema", schema, str(path)],
                          capture_output=True, text=True)


def test_workflow_is_valid_by_the_github_workflows_schema():
    r = _check_jsonschema("vendor.github-workflows", WORKFLOW)
    assert r.returncode == 0, r.stdout + r.stderr


def test_the_schema_check_rejects_a_workflow_without_a_runner(tmp_path):
    broken = tmp_path / "book.yml"
    broken.write_text(WORKFLOW.read_text().replace("    runs-on: ubuntu-24.04\n", "", 1))
    r = _check_jsonschema("vendor.github-workflows", broken)
    assert r.returncode == 1 and "runs-on" in r.stdout


def _zizmor(path: Path) -> list[dict]:
    """zizmor's offline findings on a workflow, as JSON (an empty list when it finds nothing)."""
    zizmor = shutil.which("zizmor", path=str(SCRIPTS)) or shutil.which("zizmor")
    assert zizmor, "zizmor (pinned in requirements.txt) is not installed"
    r = subprocess.run([zizmor, "--offline", "--format=json", str(path)], capture_output=True, text=True)
    assert r.stdout.strip().startswith("["), r.stderr[-2000:]
    return json.loads(r.stdout)


def test_zizmor_finds_nothing_of_medium_severity_or_above_in_the_workflow():
    findings = _zizmor(WORKFLOW)
    serious = [(f["ident"], f["determinations"]["severity"]) for f in findings
               if f["determinations"]["severity"] in ("Medium", "High")]
    assert serious == []


@pytest.mark.parametrize("mistake, edits", [
    ("artipacked", [("        with:\n          persist-credentials: false\n", "")]),
    ("unpinned-uses", [("actions/checkout@3d3c42e5aac5ba805825da76410c181273ba90b1", "actions/checkout@v7")]),
    ("excessive-permissions", [("permissions: {}  #", "permissions: write-all  #"),
                               ("    permissions:\n      contents: read  # to check out the repository\n", "")]),
])
def test_zizmor_sees_the_mistake_it_guards_against(tmp_path, mistake, edits):
    """The audit above can fail: the same workflow with one guard removed is reported."""
    text = WORKFLOW.read_text()
    for before, after in edits:
        assert before in text
        text = text.replace(before, after, 1)
    (tmp_path / ".github" / "workflows").mkdir(parents=True)
    variant = tmp_path / ".github" / "workflows" / "book.yml"
    variant.write_text(text)
    assert mistake in {f["ident"] for f in _zizmor(variant)}


def test_workflow_runs_the_readmes_commands():
    """The quick start's two commands and the PDF command, verbatim; .ci/run installs and runs pytest."""
    quick_start = _bash_blocks(_readme_section("Quick start"))[0]
    assert len(quick_start) == 2
    pdf = [b for b in _bash_blocks(_readme_section("Publishing")) if any("--builder pdflatex" in c for c in b)]
    assert pdf == [["jupyter-book build . --builder pdflatex"]]
    lines = _run_lines(_workflow()["jobs"]["build"])
    for command in quick_start + pdf[0]:
        assert command in lines, f"the workflow does not run the README's {command!r}"
    assert quick_start[1] == "bash .ci/run"
    ci = (ROOT / ".ci" / "run").read_text()
    assert "python3 -m pip install --quiet --disable-pip-version-check -r requirements.txt" in ci
    assert ci.rstrip().splitlines()[-1] == "python3 -m pytest"


def test_workflow_publishes_the_site_with_the_pdf_from_main_only():
    jobs = _workflow()["jobs"]
    build, deploy = jobs["build"], jobs["deploy"]
    lines = _run_lines(build)
    # the PDF lands in the site where the introduction's link points (book/intro.html -> ../graspstab.pdf)
    assert "cp _build/latex/graspstab.pdf _build/html/graspstab.pdf" in lines
    assert lines.index("jupyter-book build . --builder pdflatex") < lines.index(
        "cp _build/latex/graspstab.pdf _build/html/graspstab.pdf")
    upload = next(s for s in build["steps"] if s.get("uses", "").startswith("actions/upload-pages-artifact@"))
    on_main = "github.event_name != 'pull_request' && github.ref == 'refs/heads/main'"
    assert build["strategy"]["matrix"]["python"] == ["3.11", "3.12", "3.13"]  # SPEC 0; the site from one of them
    assert upload["with"]["path"] == "_build/html" and deploy["if"] == on_main
    assert upload["if"] == f"{on_main} && matrix.python == '3.11'"
    assert deploy["needs"] == "build" and deploy["environment"]["name"] == "github-pages"
    assert [s["uses"].split("@")[0] for s in deploy["steps"]] == ["actions/deploy-pages"]


def test_workflow_permissions_are_least_privilege_and_as_the_pages_actions_document():
    wf = _workflow()
    assert wf["permissions"] == {}
    assert wf["jobs"]["build"]["permissions"] == {"contents": "read"}
    assert wf["jobs"]["deploy"]["permissions"] == {"pages": "write", "id-token": "write"}
    assert wf["jobs"]["deploy"]["concurrency"] == {"group": "pages", "cancel-in-progress": False}
    checkout = next(s for s in wf["jobs"]["build"]["steps"] if s.get("uses", "").startswith("actions/checkout@"))
    assert checkout["with"]["persist-credentials"] is False
    uses = re.findall(r"uses: (\S+)@(\S+)  # (v\d+\.\d+\.\d+)$", WORKFLOW.read_text(), re.M)
    assert len(uses) == WORKFLOW.read_text().count("uses:") == 4
    assert all(re.fullmatch(r"[0-9a-f]{40}", sha) and action.startswith("actions/") for action, sha, _ in uses)


# -- the one repository address -------------------------------------------------------------------
def _disagreements(root: Path) -> list[str]:
    """Every place that repeats the address (or the site's) and says something else than _config.yml."""
    url, problems = repo.configured(root), []
    config = yaml.safe_load((root / "_config.yml").read_text())
    buttons = {"repository button": config["html"]["use_repository_button"],
               "Binder": bool(config["launch_buttons"]["binderhub_url"]),
               "Colab": bool(config["launch_buttons"]["colab_url"])}
    problems += [f"_config.yml: {name} {'off' if url else 'on'}" for name, on in buttons.items() if on != bool(url)]
    readme = (root / "README.md").read_text().splitlines()
    for line in (repo.readme_site_line(url), repo.readme_install_line(url)):
        if line not in readme:
            problems.append(f"README.md: no line {line!r}")
    project = tomllib.loads((root / "pyproject.toml").read_text())["project"]
    if project.get("urls", {}) != repo.project_urls(url):
        problems.append(f"pyproject.toml: urls {project.get('urls')}")
    cff = yaml.safe_load((root / "CITATION.cff").read_text())
    if {k: cff[k] for k in ("repository-code", "url") if k in cff} != repo.citation_fields(url):
        problems.append("CITATION.cff: repository-code/url")
    setup = _load("make_exercises_copy", root / "book" / "make_exercises.py").student_setup(url)
    for path in sorted((root / "book" / "student").glob("*.ipynb")):
        first = next(c for c in nbformat.read(path, as_version=4).cells if c.cell_type == "code")
        if first.source != setup:
            problems.append(f"{path.name}: first cell")
    return problems


def test_every_copy_of_the_repository_address_agrees_with_config():
    assert _disagreements(ROOT) == [], "run python .ci/set_repository.py (see the README's Publishing)"


def test_no_file_names_another_repository_or_site():
    """The address appears nowhere but as configured (or as the README's OWNER/REPO placeholder)."""
    url = repo.configured(ROOT)
    allowed = {repo.PLACEHOLDER, "https://OWNER.github.io/REPO/"} | ({url, f"{url}/issues", repo.site(url)} - {""})
    files = [ROOT / n for n in ("README.md", "pyproject.toml", "CITATION.cff", "_config.yml", "_toc.yml")]
    files += sorted(ROOT.glob("book/**/*.ipynb")) + sorted(ROOT.glob("book/*.md"))
    found = set()
    for path in files:
        for m in re.finditer(r"https?://(?:github\.com/[\w.-]+/[\w.-]+|[\w-]+\.github\.io(?:/[\w.-]*)?/?)",
                             path.read_text()):
            address = m.group(0).rstrip(".")
            if address not in allowed:
                found.add(f"{path.relative_to(ROOT)}: {address}")
    assert sorted(found) == []


def test_the_address_is_checked_and_the_site_derived_from_it():
    assert repo.parse(EXAMPLE_URL) == ("example-owner", "example-book")
    assert repo.site("https://github.com/Some-Org/Book") == "https://some-org.github.io/Book/"
    assert repo.site("https://github.com/some-org/some-org.github.io") == "https://some-org.github.io/"
    for bad in ("http://github.com/o/r", "https://gitlab.com/o/r", "https://github.com/o", "https://github.com/o/r.git",
                "https://github.com/o/r/tree/main"):
        with pytest.raises(repo.AddressError):
            repo.parse(bad)
    r = subprocess.run([sys.executable, str(ROOT / ".ci" / "set_repository.py"), "github.com/o/r"],
                       capture_output=True, text=True, cwd=ROOT)
    assert r.returncode == 2 and len(r.stderr.strip().splitlines()) == 1 and "github.com/o/r" in r.stderr


def test_the_student_setup_cell_installs_only_what_is_missing():
    unset = make_exercises.student_setup("")
    assert unset.startswith("try:\n    import graspstab\nexcept ModuleNotFoundError:") and "%pip" not in unset
    set_ = make_exercises.student_setup(EXAMPLE_URL)
    assert f'    %pip install --quiet "graspstab[book] @ git+{EXAMPLE_URL}"\n' in set_
    assert set_.endswith(make_exercises.SETUP)


def _copy_book(dest: Path) -> Path:
    """The sources of the book, and the files that repeat the address, copied for a build."""
    for name in ("_config.yml", "references.bib", "README.md", "pyproject.toml", "CITATION.cff"):
        shutil.copy(ROOT / name, dest / name)
    shutil.copytree(ROOT / "book", dest / "book", ignore=shutil.ignore_patterns("__pycache__", ".ipynb_checkpoints"))
    (dest / ".ci").mkdir()
    shutil.copy(ROOT / ".ci" / "set_repository.py", dest / ".ci" / "set_repository.py")
    # a small book: the root page and one chapter are enough to see the buttons
    toc = {"format": "jb-book", "root": "book/intro", "chapters": [{"file": "book/examples"}]}
    (dest / "_toc.yml").write_text(yaml.safe_dump(toc))
    return dest


def _build_html(source: Path) -> dict[str, str]:
    r = subprocess.run(JUPYTER_BOOK + ["build", str(source), "--path-output", str(source)],
                       capture_output=True, text=True, cwd=source)
    assert r.returncode == 0, (r.stdout + r.stderr)[-3000:]
    html = source / "_build" / "html" / "book"
    return {p.stem: p.read_text() for p in html.glob("*.html")}


def _hrefs(page: str, host: str) -> set[str]:
    return {h.replace("&amp;", "&") for h in re.findall(r'href="([^"]+)"', page) if host in h}


@pytest.mark.slow
def test_buttons_are_hidden_while_unset_and_lead_to_the_notebook_once_set(tmp_path):
    source = _copy_book(tmp_path)
    unset = _build_html(source)
    assert set(unset) == {"intro", "examples"}
    for name, page in unset.items():
        assert not _hrefs(page, "colab.research") and not _hrefs(page, "mybinder") and not _hrefs(page, "github"), name
    assert 'href="../graspstab.pdf"' in unset["intro"]  # the PDF, which the workflow copies to the site's top
    assert posixpath.normpath(posixpath.join("book", "../graspstab.pdf")) == "graspstab.pdf"

    r = subprocess.run([sys.executable, str(source / ".ci" / "set_repository.py"), EXAMPLE_URL],
                       capture_output=True, text=True, cwd=source)
    assert r.returncode == 0, r.stderr
    assert _disagreements(source) == []
    shown = _build_html(source)
    for name in ("intro", "examples"):
        notebook = f"book/{name}.ipynb"
        assert (ROOT / notebook).exists()  # the path the buttons carry is where the notebook is
        page = shown[name]
        assert _hrefs(page, "colab.research") == {
            f"https://colab.research.google.com/github/example-owner/example-book/blob/main/{notebook}"}
        assert _hrefs(page, "mybinder") == {
            f"https://mybinder.org/v2/gh/example-owner/example-book/main?urlpath=tree/{notebook}"}
        assert EXAMPLE_URL in _hrefs(page, "github.com/example-owner")


# -- citation and package metadata ------------------------------------------------------------------
def test_citation_cff_is_valid_citation_file_format():
    r = _check_jsonschema("vendor.citation-file-format", ROOT / "CITATION.cff")
    assert r.returncode == 0, r.stdout + r.stderr


def test_the_cff_check_rejects_a_citation_without_authors(tmp_path):
    cff = yaml.safe_load((ROOT / "CITATION.cff").read_text())
    del cff["preferred-citation"]["authors"]
    (tmp_path / "CITATION.cff").write_text(yaml.safe_dump(cff))
    r = _check_jsonschema("vendor.citation-file-format", tmp_path / "CITATION.cff")
    assert r.returncode == 1 and "authors" in r.stdout


def test_citation_describes_this_edition_and_prefers_the_paper_inventing_nothing():
    cff = yaml.safe_load((ROOT / "CITATION.cff").read_text())
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    config = yaml.safe_load((ROOT / "_config.yml").read_text())
    assert cff["type"] == "software"
    assert (cff["version"], cff["license"]) == (project["version"], project["license"])
    assert cff["authors"] == [{"name": config["author"]}] == [{"name": a["name"]} for a in project["authors"]]
    paper = cff["preferred-citation"]
    bib = re.search(r"@misc\{paper,\s*title = \{([^}]*)\}", (ROOT / "references.bib").read_text()).group(1)
    assert paper["title"] == bib
    # the paper's text gives no authors, venue or year: one entity named after the work, and no
    # person, journal, conference, year, DOI or publisher
    assert paper["authors"] == [{"name": f"The authors of {bib}"}]
    assert not set(paper) & {"journal", "conference", "year", "date-published", "doi", "publisher", "volume",
                              "pages", "collection-title"}


def test_pyproject_metadata_is_complete():
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    assert project["readme"] == "README.md" and (ROOT / project["readme"]).exists()
    assert project["license"] == "MIT" and all((ROOT / f).exists() for f in project["license-files"])
    assert "Programming Language :: Python :: 3.11" in project["classifiers"]
    assert any(c.startswith("Intended Audience ::") for c in project["classifiers"])
    assert project.get("urls", {}) == repo.project_urls(repo.configured(ROOT))  # none while the address is unset


# -- the package without the repository -----------------------------------------------------------------
@pytest.fixture(scope="module")
def dist(tmp_path_factory):
    """`python -m build`: the sdist, and the wheel built from it."""
    out = tmp_path_factory.mktemp("dist")
    r = subprocess.run([sys.executable, "-m", "build", "--outdir", str(out), str(ROOT)],
                       capture_output=True, text=True, cwd=ROOT)
    assert r.returncode == 0, (r.stdout + r.stderr)[-3000:]
    return out


@pytest.mark.slow
def test_build_makes_an_sdist_and_a_wheel_with_the_schema_and_the_metadata(dist):
    version = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]["version"]
    wheel, sdist = dist / f"graspstab-{version}-py3-none-any.whl", dist / f"graspstab-{version}.tar.gz"
    assert wheel.exists() and sdist.exists()
    with zipfile.ZipFile(wheel) as z:
        names = set(z.namelist())
        metadata = z.read(f"graspstab-{version}.dist-info/METADATA").decode()
    assert "graspstab/schema/grasp.schema.json" in names and "graspstab/cli.py" in names
    assert not [n for n in names if n.startswith(("tests/", "book/"))]
    # the assignments the package releases and grades, and no solution anywhere in it
    assert {f"graspstab/book/assignments/{n}.ipynb" for n in grading.shipped()} <= names
    assert "Provides-Extra: course" in metadata
    assert 'Requires-Dist: otter-grader==7.0.0; extra == "course"' in metadata
    only_the_wheel = dist / "wheel"
    only_the_wheel.mkdir(exist_ok=True)
    shutil.copy(wheel, only_the_wheel / wheel.name)
    assert solution_search.found_in(only_the_wheel) == {k: [] for k in solution_search.EXERCISES}
    assert "License-Expression: MIT" in metadata and "Classifier: Programming Language :: Python :: 3.11" in metadata
    assert metadata.count("Project-URL:") == len(repo.project_urls(repo.configured(ROOT)))


def _constraints(path: Path) -> Path:
    """requirements.txt without the checkout itself: pins for every pip run in the fresh environment."""
    lines = [line for line in (ROOT / "requirements.txt").read_text().splitlines()
             if line.strip() and not line.startswith(("#", "-e"))]
    path.write_text("\n".join(lines) + "\n")
    return path


RUN_NOTEBOOK = """
import sys, nbformat
from nbclient import NotebookClient
nb = nbformat.read(sys.argv[1], as_version=4)
NotebookClient(nb, timeout=300, kernel_name="python3").execute()
nbformat.write(nb, sys.argv[2])
"""


@pytest.mark.slow
def test_the_wheel_installs_and_works_in_a_fresh_venv_outside_the_checkout(dist, tmp_path):
    """A fresh virtual environment (no system site-packages) in a temporary folder, pip's pins as
    constraints. The student notebook's first cell installs the wheel where graspstab is missing
    (as on Colab, with the wheel in place of the repository), then the notebook runs top to bottom
    and prints what it stores; the installed package loads its schema and analyses a grasp file
    from the command line exactly as the checkout does."""
    wheel = next(dist.glob("graspstab-*.whl"))
    venv, work = tmp_path / "venv", tmp_path / "work"
    work.mkdir()
    subprocess.run([sys.executable, "-m", "venv", str(venv)], check=True)
    python = str(venv / "bin" / "python")
    env = {k: v for k, v in os.environ.items() if not k.startswith(("PYTHON", "PIP_", "JUPYTER", "VIRTUAL_ENV"))}
    env |= {"PIP_CONSTRAINT": str(_constraints(tmp_path / "constraints.txt")), "PIP_DISABLE_PIP_VERSION_CHECK": "1",
            "PIP_COMPILE": "0",  # pip --no-compile: no .pyc ahead of time (halves the install time)
            "PYTHONNOUSERSITE": "1", "JUPYTER_DATA_DIR": str(tmp_path / "jupyter"),
            "JUPYTER_CONFIG_DIR": str(tmp_path / "jupyter-config"), "PATH": f"{venv / 'bin'}:{env['PATH']}"}

    def run(*args, **kw):
        r = subprocess.run([python, *args], capture_output=True, text=True, cwd=work, env=env, **kw)
        assert r.returncode == 0, (r.stdout + r.stderr)[-3000:]
        return r.stdout

    run("-m", "pip", "install", "--quiet", "nbclient", "ipykernel")  # a bare Jupyter: no graspstab
    r = subprocess.run([python, "-c", "import graspstab"], capture_output=True, text=True, cwd=work, env=env)
    assert r.returncode == 1 and "ModuleNotFoundError" in r.stderr  # the checkout is not visible from here

    stored = nbformat.read(ROOT / "book" / "student" / "examples.ipynb", as_version=4)
    nb = nbformat.read(ROOT / "book" / "student" / "examples.ipynb", as_version=4)
    first = next(c for c in nb.cells if c.cell_type == "code")
    first.source = make_exercises.student_setup(repo.configured(ROOT), requirement=f"{wheel}[book]")
    nb.cells.append(nbformat.v4.new_code_cell("import sys, graspstab\nprint(graspstab.__file__)\nprint(sys.prefix)"))
    nbformat.write(nb, work / "in.ipynb")
    run("-c", RUN_NOTEBOOK, "in.ipynb", "out.ipynb")
    ran = nbformat.read(work / "out.ipynb", as_version=4)
    where, prefix = ran.cells[-1].outputs[0]["text"].split()
    assert Path(prefix) == venv and Path(where).is_relative_to(venv / "lib") and not Path(where).is_relative_to(ROOT)

    def texts(cells):
        return [[o.get("text") or o.get("data", {}).get("text/plain") for o in c.outputs]
                for c in cells if c.cell_type == "code"]

    assert texts(ran.cells[:len(stored.cells)])[1:] == texts(stored.cells)[1:]  # the same results, past the setup

    where = run("-c", "import graspstab; print(graspstab.__file__)").strip()
    assert Path(where).is_relative_to(venv) and not Path(where).is_relative_to(ROOT)
    schema = json.loads(run("-c", "import json; from graspstab.core import grasp_file; "
                                  "print(json.dumps(grasp_file.schema()))"))
    assert schema == json.loads((ROOT / "graspstab" / "schema" / "grasp.schema.json").read_text())

    (work / "grasp.json").write_text(run("-m", "graspstab", "example", "--case", "2", "--kappa-co", "30"))
    installed = json.loads(run("-m", "graspstab", "analyze", "grasp.json", "--json"))
    here = subprocess.run([sys.executable, "-m", "graspstab", "analyze", str(work / "grasp.json"), "--json"],
                          capture_output=True, text=True, cwd=ROOT)
    assert installed == json.loads(here.stdout)
    assert installed["stable"] is True
    assert subprocess.run([str(venv / "bin" / "graspstab"), "analyze", "grasp.json"], cwd=work, env=env,
                          capture_output=True, text=True).stdout == run("-m", "graspstab", "analyze", "grasp.json")


@pytest.mark.slow
def test_an_installed_course_package_releases_and_grades_outside_the_checkout(dist, tmp_path):
    """Issue 18's contract: in a fresh virtual environment with only the wheel installed with its course extra
    (`pip install "graspstab[course]"`, here the wheel's file with [course]) and no checkout, `release` writes
    both assignments, holding no solution, and `grade` scores a model-answer submission of what it released
    full marks and a blank one nothing."""
    wheel = next(dist.glob("graspstab-*.whl"))
    venv, work = tmp_path / "venv", tmp_path / "work"
    work.mkdir()
    subprocess.run([sys.executable, "-m", "venv", str(venv)], check=True)
    python = str(venv / "bin" / "python")
    env = {k: v for k, v in os.environ.items() if not k.startswith(("PYTHON", "PIP_", "JUPYTER", "VIRTUAL_ENV"))}
    env |= {"PIP_CONSTRAINT": str(_constraints(tmp_path / "constraints.txt")), "PIP_DISABLE_PIP_VERSION_CHECK": "1",
            "PIP_COMPILE": "0", "PYTHONNOUSERSITE": "1", "JUPYTER_DATA_DIR": str(tmp_path / "jupyter"),
            "JUPYTER_CONFIG_DIR": str(tmp_path / "jupyter-config"), "PATH": f"{venv / 'bin'}:{env['PATH']}"}

    def run(*args, code=0):
        r = subprocess.run([python, *args], capture_output=True, text=True, cwd=work, env=env, timeout=1800)
        assert r.returncode == code, (r.stdout + r.stderr)[-3000:]
        return r

    run("-m", "pip", "install", "--quiet", f"{wheel}[course]")
    where = Path(run("-c", "import graspstab; print(graspstab.__file__)").stdout.strip())
    assert where.is_relative_to(venv) and not where.is_relative_to(ROOT)
    assert solution_search.found_in(where.parent) == {k: [] for k in solution_search.EXERCISES}  # what it holds

    assert run("-m", "graspstab", "release", "--list").stdout.splitlines() == grading.shipped()
    for name in grading.shipped():
        run("-m", "graspstab", "release", name, "handout")
    assert sorted(p.name for p in (work / "handout").iterdir()) == sorted(
        f"{n}{end}" for n in grading.shipped() for end in (".ipynb", "-autograder.zip"))
    assert solution_search.found_in(work / "handout") == {k: [] for k in solution_search.EXERCISES}
    r = run("-m", "graspstab", "release", "nope", "handout", code=2)
    assert r.stderr == ("graspstab release: error: ASSIGNMENT: no assignment 'nope' (choose from "
                        f"{', '.join(grading.shipped())})\n")

    name = "the_paper"
    student = work / "handout" / f"{name}.ipynb"
    qs = grading.master_questions(grading.MASTERS / f"{name}.ipynb")  # the checkout's, of the same version
    exercises = [solution_search.EXERCISES[i] for i, _ in qs.values()]
    (work / "submissions").mkdir()
    for who, answers in (("model", [solution_search.solutions.SOLUTIONS[e.id].code for e in exercises]),
                         ("blank", [None] * len(exercises))):
        nb = nbformat.read(student, as_version=4)
        cells = [c for c in nb.cells if "otter_answer_cell" in c.metadata.get("tags", [])]
        for cell, answer in zip(cells, answers, strict=True):
            cell.source = answer or cell.source
        nbformat.write(nb, work / "submissions" / f"{who}.ipynb")
    run("-m", "graspstab", "grade", "submissions", "--out", "scores.csv")
    with open(work / "scores.csv", newline="") as f:
        rows = {row[0]: row[1:] for row in csv.reader(f)}
    points = [float(e.points) for e in exercises]
    assert rows["submission"] == [*qs, "total", "status", "notes"]
    n = len(points) + 1
    assert [float(x) for x in rows["model.ipynb"][:n]] == [*points, sum(points)]
    assert [float(x) for x in rows["blank.ipynb"][:n]] == [0.0] * n
    assert rows["model.ipynb"][n] == rows["blank.ipynb"][n] == "graded"
