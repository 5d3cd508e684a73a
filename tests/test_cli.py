"""The command line: python -m graspstab analyze | example | table1 | critical | figures."""

import io
import json
import subprocess
import sys

import numpy as np
import pandas as pd
import pytest

import graspstab as gs
from graspstab import cli, paper


def run(capsys, *argv):
    try:
        code = cli.main(list(argv))
    except SystemExit as exc:  # argparse's usage errors
        code = exc.code
    out, err = capsys.readouterr()
    return code, out, err


def test_example_then_analyze_json_agrees_with_the_api(tmp_path, capsys):
    code, out, err = run(capsys, "example", "--case", "2", "--kappa-co", "30")
    assert code == 0 and err == ""
    p = tmp_path / "case2.json"
    p.write_text(out)
    code, out, _ = run(capsys, "analyze", str(p), "--json")
    result = json.loads(out)
    assert code == 0 and set(result) == {"hessian", "eigenvalues", "gradient", "stable", "reason"}
    g = paper.example_grasp(2, 30.0)
    assert np.allclose(result["hessian"], gs.hessian(g), rtol=1e-12, atol=1e-12)
    assert np.allclose(result["eigenvalues"], gs.eigenvalues(g), rtol=1e-12)
    assert len(result["gradient"]) == 5 and result["stable"] is True
    assert result["reason"].startswith("stable")


def test_analyze_text_names_everything(tmp_path, capsys):
    p = tmp_path / "g.json"
    p.write_text(json.dumps(paper.example_grasp(4, 80.0).to_dict()))
    code, out, _ = run(capsys, "analyze", str(p))
    assert code == 0
    for word in ("Hessian H (4 x 4", "eigenvalues:", "gradient G (eq 37):", "stable: no",
                 "reason: Hessian not positive definite", "H^or of eq (29)"):
        assert word in out


def test_example_params_are_applied(capsys):
    _, out, _ = run(capsys, "example", "--case", "1", "--kappa-co", "30", "--param", "f_x=2",
                    "--param", "r=0.03")
    d = json.loads(out)
    assert d["objects"][0]["contact"]["position"] == [0.03, 0.0]
    assert d["objects"][1]["fingers"][1]["force"] == [2.0, 0.0]


def test_bad_param_is_one_line(capsys):
    code, out, err = run(capsys, "example", "--case", "1", "--kappa-co", "30", "--param", "mu=2")
    assert code == 2 and err.count("\n") == 1 and "NAME=VALUE" in err


def test_table1_markdown_and_csv(capsys):
    _, md, _ = run(capsys, "table1")
    assert md.splitlines()[0].startswith("|") and "A(H11^fr + H12^fs + H23^fs + H24^fr)A^T" in md
    assert len(md.splitlines()) == 8
    _, csv, _ = run(capsys, "table1", "--format", "csv")
    assert pd.read_csv(io.StringIO(csv)).equals(paper.table1())


def test_critical_prints_each_case(capsys):
    code, out, _ = run(capsys, "critical")
    lines = out.splitlines()
    assert code == 0 and len(lines) == 6
    assert lines[0] == "case 1: loses stability at kappa_co = 50.000000000 1/m"
    assert lines[2] == "case 3: stays stable for kappa_co in [1, 100] 1/m"
    _, out, _ = run(capsys, "critical", "--hi", "200")
    assert out.splitlines()[2].startswith("case 3: loses stability at kappa_co = 100.57")


@pytest.mark.parametrize("fmt", ["png", "svg"])
def test_figures_writes_six_files_with_a_line_each(tmp_path, capsys, fmt):
    code, out, _ = run(capsys, "figures", "--out", str(tmp_path / "figs"), "--format", fmt)
    lines = out.splitlines()
    files = sorted((tmp_path / "figs").iterdir())
    assert code == 0 and len(lines) == 6 and len(files) == 6
    assert [f.name for f in files] == [f"figure{n:02d}_case{n - 4}.{fmt}" for n in range(5, 11)]
    assert all(f.stat().st_size > 10_000 for f in files)
    assert lines[0] == f"wrote {tmp_path / 'figs' / ('figure05_case1.' + fmt)} (Figure 5, case 1)"


def test_figures_into_a_file_path_is_one_line(tmp_path, capsys):
    blocker = tmp_path / "file"
    blocker.write_text("x")
    code, _, err = run(capsys, "figures", "--out", str(blocker / "sub"))
    assert code == 2 and err.count("\n") == 1 and "--out" in err


@pytest.mark.parametrize("command", ["analyze", "example", "table1", "critical", "figures"])
def test_help_of_each_command(command):
    r = subprocess.run([sys.executable, "-m", "graspstab", command, "--help"],
                       capture_output=True, text=True)
    assert r.returncode == 0 and r.stdout.startswith(f"usage: graspstab {command}")


def test_top_level_help_and_no_command():
    r = subprocess.run([sys.executable, "-m", "graspstab", "--help"], capture_output=True, text=True)
    assert r.returncode == 0 and "analyze" in r.stdout and "figures" in r.stdout
    r = subprocess.run([sys.executable, "-m", "graspstab"], capture_output=True, text=True)
    assert r.returncode == 2 and r.stderr.count("\n") == 1 and "Traceback" not in r.stderr
