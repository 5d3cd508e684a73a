"""The command line: python -m graspstab analyze | example | table1 | critical | figures."""

import io
import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from helpers import run
from numpy.testing import assert_allclose

import graspstab as gs
from graspstab import cli, paper


def test_example_then_analyze_json_agrees_with_the_api(tmp_path, capsys):
    code, out, err = run(capsys, "example", "--case", "2", "--kappa-co", "30")
    assert code == 0 and err == ""
    p = tmp_path / "case2.json"
    p.write_text(out)
    code, out, _ = run(capsys, "analyze", str(p), "--json")
    result = json.loads(out)
    assert code == 0 and set(result) == {"hessian", "eigenvalues", "gradient", "stable", "reason"}
    g = paper.example_grasp(2, 30.0)
    assert_allclose(result["hessian"], gs.hessian(g), rtol=1e-12, atol=1e-12)
    assert_allclose(result["eigenvalues"], gs.eigenvalues(g), rtol=1e-12, atol=1e-8)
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


# -- map ------------------------------------------------------------------------------------------
def test_map_writes_the_figure_and_says_where_the_boundary_is(tmp_path, capsys):
    from graspstab import design
    out = tmp_path / "map.png"
    code, stdout, err = run(capsys, "map", "--case", "2", "--x", "kappa_co:0:100:41", "--y", "phi:0.3:1.5:9",
                            "--out", str(out))
    assert code == 0 and out.stat().st_size > 10_000 and out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert stdout.count("\n") == 1
    assert stdout.startswith(f"wrote {out} (case 2, smallest eigenvalue over kappa_co x phi, 41 x 9 points); ")
    b = design.boundary(2, ("kappa_co", np.linspace(0, 100, 41)), ("phi", np.linspace(0.3, 1.5, 9)))
    assert f"kappa_co = {b.min():.6g} to {b.max():.6g} 1/m for 9 of 9 phi values" in stdout
    assert err == "graspstab map: note: 9 of 369 grid points left blank: 9 with kappa_co = 0 (a flat contact " \
                  "is outside the model)\n"


@pytest.mark.parametrize("suffix, magic", [(".svg", b"<?xml"), (".pdf", b"%PDF")])
def test_map_format_follows_the_suffix(tmp_path, capsys, suffix, magic):
    out = tmp_path / f"m{suffix}"
    code, stdout, err = run(capsys, "map", "--case", "6", "--x", "kappa_co:1:100:11", "--y", "f_x:0.5:3:5",
                            "--out", str(out))
    assert code == 0 and out.read_bytes().startswith(magic) and err == ""
    assert "no change of sign" in stdout and "(0 unstable from the start, 5 without a zero)" in stdout


def test_map_params_measure_and_the_condition_20_note(tmp_path, capsys):
    out = tmp_path / "m.png"
    code, stdout, err = run(capsys, "map", "--case", "1", "--x", "k:100:1000:10", "--y", "f_x:1:10:10",
                            "--param", "kappa_co=30", "--param", "phi=1.0", "--measure", "unit-free",
                            "--out", str(out))
    assert code == 0 and out.exists() and "unit-free margin over k x f_x, 10 x 10 points" in stdout
    assert err.count("\n") == 1 and "where a sliding finger violates condition (20)" in err


@pytest.mark.parametrize("argv, word", [
    (["--x", "mu:0:1:10"], "NAME:LO:HI:N"),
    (["--x", "kappa_co:0:100:1"], "N >= 2"),
    (["--x", "kappa_co:0:100:ten"], "whole number"),
    (["--x", "kappa_co:50:10:10"], "LO < HI"),
    (["--x", "kappa_co:a:10:10"], "numbers"),
    (["--x", "kappa_co:0:10"], "NAME:LO:HI:N"),
    (["--y", "kappa_co:0:100:10"], "same parameter"),
    (["--x", "k:-5:100:10"], "must be > 0"),
    (["--x", "phi:0.3:1.5:10", "--y", "f_x:1:5:10"], "kappa_co"),
    (["--param", "phi=1"], "phi"),
    (["--param", "mu=1"], "NAME=VALUE"),
    (["--param", "k=soft"], "not a number"),
    (["--case", "7"], "--case"),
    (["--case", "two"], "--case"),
    (["--measure", "log"], "--measure"),
    (["--out", "map.txt"], ".png, .svg or .pdf"),
])
def test_map_bad_input_is_one_line(tmp_path, capsys, argv, word):
    base = {"--case": "2", "--x": "kappa_co:0:100:10", "--y": "phi:0.3:1.5:5", "--out": str(tmp_path / "m.png")}
    for name, value in zip(argv[::2], argv[1::2], strict=True):
        base[name] = value if name != "--out" else str(tmp_path / value)
    code, stdout, err = run(capsys, "map", *[a for pair in base.items() for a in pair])
    assert code == 2 and stdout == "" and err.count("\n") == 1 and "Traceback" not in err
    assert err.startswith("graspstab map: error:") and word in err


def test_map_into_a_missing_folder_is_one_line(tmp_path, capsys):
    code, _, err = run(capsys, "map", "--case", "1", "--x", "kappa_co:1:100:5", "--y", "phi:0.5:1:3",
                       "--out", str(tmp_path / "no" / "m.png"))
    assert code == 2 and err.count("\n") == 1 and "--out" in err


def test_map_help():
    r = subprocess.run([sys.executable, "-m", "graspstab", "map", "--help"], capture_output=True, text=True)
    assert r.returncode == 0 and r.stdout.startswith("usage: graspstab map")
    for word in ("NAME:LO:HI:N", "--measure", "--param", "condition (20)"):
        assert word in r.stdout


# -- issue 10: one line, never a traceback, never a non-finite number ----------------------------------------
def _one_error_line(code, out, err, command, *words):
    assert code == 2 and out == "" and err.count("\n") == 1 and "Traceback" not in err and "Warning" not in err
    assert err.startswith(f"graspstab {command}: error: ")
    for word in words:
        assert word in err, (word, err)


@pytest.mark.parametrize("argv, words", [
    (["critical", "--lo", "1", "--hi", "1e300"], ["--lo, --hi", "1e-06 <= lo < hi <= 1e+09 1/m"]),
    (["critical", "--param", "f_x=1e300"], ["f_x: must be between 0 and 1e+09 N"]),
    (["critical", "--param", "r=0"], ["r: must be between 1e-09 and 1000 m (got 0)"]),
    (["example", "--case", "1", "--kappa-co", "30", "--param", "r=0"], ["r: must be between"]),
    (["example", "--case", "1", "--kappa-co", "1e300"], ["kappa_co: must be between 1e-06 and 1e+09 1/m"]),
    (["example", "--case", "1", "--kappa-co", "30", "--param", "kappa_f=-50"], ["kappa_c + kappa_f"]),
    (["map", "--case", "2", "--x", "k:1:1e300:10", "--param", "kappa_co=30", "--out", "m.png"],
     ["x (k): must be between 1e-06 and 1e+18 N/m"]),
    (["map", "--case", "2", "--x", "kappa_co:1:1e300:10", "--out", "m.png"], ["x (kappa_co)", "1e+09 1/m"]),
    (["figures", "--out", "figs", "--param", "f_x=20"], ["--param: case 1: sliding finger", "condition (20)"]),
])
def test_extreme_parameters_are_rejected_in_one_line_naming_them(tmp_path, capsys, argv, words):
    argv = [str(tmp_path / a) if a in ("m.png", "figs") else a for a in argv]
    code, out, err = run(capsys, *argv)
    _one_error_line(code, out, err, argv[0], *words)


def test_r_0_in_a_real_process_is_exactly_one_line_naming_r():
    r = subprocess.run([sys.executable, "-m", "graspstab", "critical", "--param", "r=0"], capture_output=True,
                       text=True)
    assert r.returncode == 2 and r.stdout == ""
    assert r.stderr == ("graspstab critical: error: r: must be between 1e-09 and 1000 m (got 0): objects from 1 nm "
                        "to 1 km in size\n")


def test_critical_says_when_a_sliding_finger_rules_out_every_kappa_co(capsys):
    """f_x = 12.5 N puts the sliding fingers exactly on the edge of condition (20): k - kappa~ f_x = 0."""
    code, out, err = run(capsys, "critical", "--param", "f_x=12.5")
    lines = out.splitlines()
    assert code == 0 and err == "" and len(lines) == 6
    for case in (1, 2, 4, 5):  # a sliding finger each
        assert lines[case - 1].startswith(f"case {case}: not stable at kappa_co = 1 1/m already (sliding finger")
        assert "k_y - kappa~ f_x = 0 N/m <= 0" in lines[case - 1]
    assert lines[2].startswith("case 3: loses stability at kappa_co = ")


@pytest.mark.parametrize("param", ["k=1e15", "k=1e-6", "f_x=0", "kappa_f=1e9", "r=1000", "phi=6.28"])
def test_critical_at_the_edges_of_the_ranges_prints_finite_numbers(capsys, param):
    code, out, err = run(capsys, "critical", "--param", param)
    assert code == 0 and err == "" and len(out.splitlines()) == 6
    assert "nan" not in out and "inf" not in out


def test_analyze_refuses_to_print_an_infinite_hessian(tmp_path, capsys):
    """At the edge of condition (20), k_y = kappa~ f_x exactly, the Hessian is infinite: exit 2, one line, why."""
    d = paper.example_grasp(2, 30.0).to_dict()
    d["objects"][0]["fingers"][1]["stiffness"] = [500.0, 120.0]  # kappa~ f_x = 40 x 3 N
    p = tmp_path / "edge.json"
    p.write_text(json.dumps(d))
    for extra in ([], ["--json"]):
        code, out, err = run(capsys, "analyze", str(p), *extra)
        _one_error_line(code, out, err, "analyze", f"{p}: cannot be analysed: its Hessian or gradient is not finite",
                        "violates condition (20): k_y - kappa~ f_x = 0 N/m")


def _unwritable_folder(tmp_path):
    """An existing folder this process cannot write into, found by trying (root ignores permission bits)."""
    locked = tmp_path / "locked"
    locked.mkdir()
    locked.chmod(0o500)
    for folder in (locked, Path("/sys"), Path("/proc")):
        try:
            (folder / "probe.tmp").write_bytes(b"")
            (folder / "probe.tmp").unlink()
        except OSError:
            return folder
    pytest.skip("no folder here that this process cannot write into")


def test_figures_into_an_existing_unwritable_folder_is_one_line(tmp_path, capsys):
    folder = _unwritable_folder(tmp_path)
    code, out, err = run(capsys, "figures", "--out", str(folder))
    _one_error_line(code, out, err, "figures", f"--out: cannot write into folder {folder}")


def test_map_into_an_existing_unwritable_folder_is_one_line_before_computing(tmp_path, capsys):
    folder = _unwritable_folder(tmp_path)
    code, out, err = run(capsys, "map", "--case", "1", "--out", str(folder / "m.png"))
    _one_error_line(code, out, err, "map", f"--out: cannot write into folder {folder}")


def test_a_newline_in_an_argument_keeps_the_usage_error_one_line(capsys):
    code, out, err = run(capsys, "table1", "extra\nargument")
    assert code == 2 and err.count("\n") == 1 and "extra\\nargument" in err


def test_a_bug_is_one_line_with_exit_1_not_a_traceback(capsys, monkeypatch):
    def broken(args):
        raise ZeroDivisionError("division by zero")

    monkeypatch.setitem(cli.COMMANDS, "table1", broken)
    monkeypatch.delenv("GRASPSTAB_TRACEBACK", raising=False)
    code, out, err = run(capsys, "table1")
    assert code == 1 and out == "" and err.count("\n") == 1 and "Traceback" not in err
    assert err.startswith("graspstab table1: internal error (a bug in graspstab") and "ZeroDivisionError" in err


# -- issue 19: no claim float64 cannot back, no hang, the right kind of error ------------------------------
def test_critical_never_reports_stable_where_float64_cannot_decide(capsys):
    code, out, _ = run(capsys, "critical", "--param", "k=1e18")
    lines = out.splitlines()
    assert code == 0 and len(lines) == 6
    for case in (1, 4):  # undecided over [1, 100]: neither "stays stable" nor a number
        assert lines[case - 1] == (f"case {case}: undecided: float64 cannot decide the verdict for kappa_co in "
                                   "[1, 100] 1/m, and no kappa_co in [1, 100] 1/m is decided unstable")
    assert all("stays stable" not in line or "float64" not in line for line in lines)


def test_critical_gives_the_stretch_where_float64_cannot_place_the_zero(capsys):
    params = ["--param", "r=0.01385002465456269", "--param", "phi=0.8721545229616408", "--param",
              "kappa_f=205.12225483551347", "--param", "k=78461.82772266543", "--param", "f_x=0.3518480223554058",
              "--param", "kappa_c=-8.253677879683783e-06"]
    code, out, _ = run(capsys, "critical", "--lo", "1e-6", "--hi", "1e6", *params)
    line = out.splitlines()[1]
    assert code == 0 and line.startswith("case 2: loses stability at kappa_co in [52547.05")
    assert line.endswith("1/m (float64 cannot decide the verdict in between)")


def test_analyze_prints_the_eigenvalues_of_the_verdicts_computation_at_kappa_co_1e9(tmp_path, capsys):
    p = tmp_path / "g.json"
    p.write_text(grasp_file_text(3, 1e9))
    code, out, _ = run(capsys, "analyze", str(p))
    eig = next(line for line in out.splitlines() if line.startswith("eigenvalues:"))
    assert code == 0 and eig.startswith("eigenvalues: [-6.000000e-09  2.758621e+02") and "stable: no" in out
    note = next(line for line in out.splitlines() if line.startswith("note:"))
    assert "eigenvalue 1 (-6e-09 +- 2.2e-14) is not right to the 6 digits printed" in note


def test_analyze_says_nothing_of_rounding_where_every_printed_digit_holds(tmp_path, capsys):
    p = tmp_path / "g.json"
    p.write_text(grasp_file_text(3, 30.0))
    _, out, _ = run(capsys, "analyze", str(p))
    assert "note:" not in out


def grasp_file_text(case, kappa_co) -> str:
    from graspstab.core import grasp_file

    return grasp_file.dumps(paper.example_grasp(case, kappa_co))


def test_analyze_refuses_a_named_pipe_at_once(tmp_path):
    import os

    fifo = tmp_path / "p.json"
    os.mkfifo(fifo)
    r = subprocess.run([sys.executable, "-m", "graspstab", "analyze", str(fifo)], capture_output=True, text=True,
                       timeout=60)
    assert r.returncode == 2 and r.stdout == ""
    assert r.stderr == (f"graspstab analyze: error: {fifo}: is a named pipe (FIFO), not a grasp file "
                        "(graspstab reads regular files only)\n")


def test_simulate_refuses_a_device(capsys):
    code, _, err = run(capsys, "simulate", "/dev/zero", "--nudge", "1e-4,0,0,0,0", "--time", "0.1")
    assert code == 2 and err == ("graspstab simulate: error: /dev/zero: is a character device, not a grasp file "
                                 "(graspstab reads regular files only)\n")


def test_analyze_of_an_empty_path_says_the_path_is_empty(capsys):
    code, _, err = run(capsys, "analyze", "")
    assert code == 2 and err == "graspstab analyze: error: the path is empty (give the path of a grasp file)\n"


@pytest.mark.parametrize("argv", [["table1"], ["example", "--case", "1", "--kappa-co", "30"]])
def test_a_full_disk_is_one_line_exit_2_not_an_internal_error(argv):
    with open("/dev/full", "w") as full:
        r = subprocess.run([sys.executable, "-m", "graspstab", *argv], stdout=full, stderr=subprocess.PIPE,
                           text=True, timeout=120)
    assert r.returncode == 2
    assert r.stderr == f"graspstab {argv[0]}: error: cannot write the output: No space left on device\n"


def test_analyze_into_a_full_disk_is_one_line_exit_2(tmp_path):
    p = tmp_path / "g.json"
    p.write_text(grasp_file_text(1, 30.0))
    with open("/dev/full", "w") as full:
        r = subprocess.run([sys.executable, "-m", "graspstab", "analyze", str(p)], stdout=full,
                           stderr=subprocess.PIPE, text=True, timeout=120)
    assert (r.returncode, r.stderr) == (2, "graspstab analyze: error: cannot write the output: No space left on "
                                           "device\n")


def test_a_closed_pipe_or_standard_output_is_one_line_exit_2():
    r = subprocess.run([sys.executable, "-m", "graspstab", "table1"], stdout=subprocess.DEVNULL,
                       stderr=subprocess.PIPE, text=True, timeout=120, close_fds=True,
                       preexec_fn=lambda: __import__("os").close(1))
    assert (r.returncode, r.stderr) == (2, "graspstab table1: error: cannot write the output: the standard output "
                                           "is closed\n")
    reader = subprocess.Popen([sys.executable, "-c", "pass"], stdin=subprocess.PIPE)
    reader.wait()  # a pipe whose reader is gone
    r = subprocess.run([sys.executable, "-m", "graspstab", "example", "--case", "1", "--kappa-co", "30"],
                       stdout=reader.stdin, stderr=subprocess.PIPE, text=True, timeout=120)
    reader.stdin.close()
    assert (r.returncode, r.stderr) == (2, "graspstab example: error: cannot write the output: Broken pipe\n")
