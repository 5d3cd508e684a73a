"""design.robustness: the stable fraction of a spread grasp, against the normal and uniform CDFs where the stable
set is an interval of one parameter; the same counts however the run is cut and on a dask cluster; bad input."""

from __future__ import annotations

import functools
import subprocess
import sys

import numpy as np
import pytest
from scipy import stats

from graspstab import paper
from graspstab.design import uncertainty as rb
from graspstab.errors import GraspError, UsageError


def case2(**p):
    return paper.example_grasp(2, **p)


#: Case 2 is stable exactly below its critical kappa_co (Figure 6): the stable set of a spread kappa_co is an
#: interval, and the stable fraction is the distribution's CDF there (computed by scipy, not by graspstab).
SPREAD = {"kappa_co": ("normal", 53.4, 0.534)}


@pytest.fixture(scope="module")
def critical():
    return paper.critical_curvature(2)


def test_case2_stable_samples_are_exactly_those_below_the_critical_curvature(critical):
    n = 3 * rb.BLOCK + 17
    r = rb.robustness(case2, SPREAD, samples=n, seed=1)
    drawn = rb.draw(SPREAD, n, seed=1)["kappa_co"]
    assert drawn.shape == (n,)
    assert r.stable == np.count_nonzero(drawn < critical) and r.undecided == 0
    assert r.stable + r.unstable == r.samples == n


def test_case2_with_the_default_seed_and_samples_gives_the_normal_cdf_within_its_interval(critical):
    r = rb.robustness(case2, SPREAD)  # 10**6 samples, seed 0: the check
    expected = stats.norm.cdf(critical, 53.4, 0.534)  # scipy's CDF, not graspstab's
    low, high = r.interval
    assert low <= expected <= high, (low, expected, high)
    assert high - low < 0.0025  # Wilson's interval at 1e6 samples: about 2 x 1.96 x sqrt(p q / n) = 0.0019


def test_uniform_spread_gives_the_length_fraction_below_the_critical_curvature(critical):
    r = rb.robustness(case2, {"kappa_co": ("uniform", 50.0, 56.0)}, samples=100_000)
    low, high = r.interval
    assert low <= (critical - 50.0) / 6.0 <= high


def test_same_seed_same_counts_however_the_run_is_cut():
    a = rb.robustness(case2, SPREAD, samples=3 * rb.BLOCK + 123, seed=7, chunk=rb.BLOCK)
    b = rb.robustness(case2, SPREAD, samples=3 * rb.BLOCK + 123, seed=7, chunk=4 * rb.BLOCK)
    assert a == b
    c = rb.robustness(case2, SPREAD, samples=3 * rb.BLOCK + 123, seed=8, chunk=rb.BLOCK)
    assert c.stable != a.stable  # another seed, other samples


def test_sample_j_of_every_parameter_does_not_depend_on_how_many_are_drawn():
    two = {"kappa_co": ("normal", 53.4, 0.534), "k": ("uniform", 450.0, 550.0), "phi": ("normal", 1.0, 0.01)}
    few, many = rb.draw(two, 1000, seed=3), rb.draw(two, 2 * rb.BLOCK + 5, seed=3)
    for name in two:
        assert np.array_equal(few[name], many[name][:1000]), name
    assert not np.array_equal(few["kappa_co"], few["phi"] - 1.0 + 53.4)  # each parameter its own stream


def test_fields_joined_by_commas_share_one_draw():
    g = paper.example_grasp(2, 30.0)
    both = "objects[0].contact.curvature,objects[1].contact.curvature"
    out = rb.grasp_with(g, **{both: np.array([40.0, 60.0])})
    assert out.objects[0].contact.curvature.tolist() == out.objects[1].contact.curvature.tolist() == [40.0, 60.0]
    # both objects at one kappa_co is the paper's example: the same counts as example_grasp's kappa_co
    fromfile = rb.robustness(functools.partial(rb.grasp_with, g), {both: SPREAD["kappa_co"]}, samples=4000, seed=2)
    example = rb.robustness(case2, SPREAD, samples=4000, seed=2)
    assert (fromfile.stable, fromfile.unstable) == (example.stable, example.unstable)


def test_a_dask_local_cluster_of_two_workers_gives_exactly_the_same_result():
    distributed = pytest.importorskip("distributed", reason="graspstab[scale] (dask, distributed) not installed")
    alone = rb.robustness(case2, SPREAD, samples=5 * rb.BLOCK, seed=3, chunk=rb.BLOCK)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None,
                                  memory_limit="1GiB") as cluster, distributed.Client(cluster) as client:
        assert len(client.scheduler_info()["workers"]) == 2
        on_cluster = rb.robustness(case2, SPREAD, samples=5 * rb.BLOCK, seed=3, chunk=rb.BLOCK, scheduler=client)
    assert on_cluster == alone


def test_undecided_samples_are_counted_apart_and_the_interval_holds_them():
    # at k = 1e18 N/m float64 cannot decide case 1's verdict at any kappa_co (the 120-digit oracle decides it)
    r = rb.robustness(lambda **p: paper.example_grasp(1, k=1e18, **p), {"kappa_co": ("uniform", 40.0, 45.0)},
                      samples=2000)
    assert r.undecided == 2000 and r.stable == 0 and r.probability == 0.0
    assert r.interval[0] == 0.0 and r.interval[1] == 1.0
    assert "undecided in float64 2000" in str(r) and "(decided stable; see the undecided)" in str(r)


def test_a_spread_field_of_a_grasp_file_sets_that_number_alone():
    g = paper.example_grasp(2, 30.0)
    out = rb.grasp_with(g, **{"objects[0].fingers[1].stiffness[0]": np.array([400.0, 600.0])})
    k = out.objects[0].fingers[1].stiffness
    assert k.shape == (2, 2) and k[:, 0].tolist() == [400.0, 600.0] and k[:, 1].tolist() == [500.0, 500.0]
    assert out.objects[1].fingers[1].stiffness.tolist() == [500.0, 500.0]  # the other object's finger untouched


def test_a_tangential_force_spread_breaks_equilibrium_and_is_counted_as_such():
    g = paper.example_grasp(2, 30.0)
    r = rb.robustness(functools.partial(rb.grasp_with, g), {"objects[0].fingers[0].force[1]": ("normal", 0, 0.01)},
                      samples=500)
    assert r.stable == 0 and r.not_in_equilibrium == 500


@pytest.mark.parametrize("kwargs, field, words", [
    ({"spread": {}}, "spread", "non-empty dict"),
    ({"spread": {"kappa_co": ("gauss", 1.0, 2.0)}}, "spread['kappa_co']", "normal"),
    ({"spread": {"kappa_co": ("normal", 53.0, -1.0)}}, "spread['kappa_co']", "std"),
    ({"spread": {"kappa_co": ("uniform", 5.0, 1.0)}}, "spread['kappa_co']", "low < high"),
    ({"spread": {"kappa_co": ("normal", float("nan"), 1.0)}}, "spread['kappa_co']", "finite"),
    ({"samples": 0}, "samples", ">= 1"),
    ({"samples": 1.5}, "samples", "whole"),
    ({"seed": -1}, "seed", ">= 0"),
    ({"chunk": 1000}, "chunk", "multiple"),
    ({"scheduler": "localhost"}, "scheduler", "Client"),
])
def test_bad_arguments_are_usage_errors_naming_the_argument(kwargs, field, words):
    call = {"make": case2, "spread": SPREAD, "samples": 100, **kwargs}
    with pytest.raises(UsageError) as info:
        rb.robustness(**call)
    assert info.value.field == field and words in info.value.problem and "\n" not in str(info.value)


def test_a_spread_outside_the_models_range_names_the_field_and_the_spread():
    with pytest.raises(GraspError, match=r"k: .*in a sample of the spread of k"):
        rb.robustness(lambda **p: paper.example_grasp(2, 30.0, **p), {"k": ("normal", 10.0, 100.0)}, samples=1000)


@pytest.mark.parametrize("path, words", [
    ("objects[0].contact.curvatur", "no field 'curvatur'"),
    ("objects[2].contact.curvature", "out of range"),
    ("objects[0].contact.normal", "holds 2 numbers"),
    ("objects[0].contact", "it holds a Contact"),
    ("objects[0].fingers[0].friction", "it holds True"),
    ("objects..contact", "not a grasp-file field"),
    ("objects[0].contact.normal[2]", "components [0] and [1]"),
])
def test_a_field_that_is_not_one_number_of_the_grasp_is_named(path, words):
    with pytest.raises(UsageError, match=r"^" + path.replace("[", r"\[").replace("]", r"\]").replace(".", r"\.")
                       + ": .*" + words.replace("[", r"\[").replace("]", r"\]")):
        rb.check_fields(paper.example_grasp(2, 30.0), [path])


def graspstab(*argv):
    return subprocess.run([sys.executable, "-m", "graspstab", *argv], capture_output=True, text=True)


@pytest.fixture(scope="module")
def grasp_file(tmp_path_factory):
    f = tmp_path_factory.mktemp("robustness") / "g.json"
    f.write_text(graspstab("example", "--case", "2", "--kappa-co", "53.4").stdout)
    return f


def test_cli_robustness_of_a_grasp_file_prints_the_probability_and_counts(grasp_file):
    f = grasp_file
    # both objects carry kappa_co at their contact; spreading both alike is spreading kappa_co: compare with
    # the API on the paper's example with the same seed
    r = graspstab("robustness", str(f), "--spread", "objects[0].contact.curvature=normal:53.4:0.534",
                  "--samples", "5000", "--seed", "5")
    assert r.returncode == 0, r.stderr
    lines = r.stdout.splitlines()
    assert lines[1] == "  objects[0].contact.curvature ~ normal(53.4, 0.534)"
    stable = int(lines[2].split()[2])
    g = paper.example_grasp(2, 53.4)
    api = rb.robustness(functools.partial(rb.grasp_with, g), {"objects[0].contact.curvature": ("normal", 53.4, 0.534)},
                        samples=5000, seed=5)
    assert stable == api.stable and lines[2].startswith(f"stable in {api.stable} of 5000 samples")


@pytest.mark.parametrize("argv, message", [
    (["--spread", "objects[0].contact.curvatur=normal:1:1"], "objects[0].contact.curvatur: no field 'curvatur'"),
    (["--spread", "x=gauss:1:2"], "argument --spread: write FIELD=normal:MEAN:STD or FIELD=uniform:LOW:HIGH"),
    (["--spread", "objects[0].contact.curvature=uniform:5:1"],
     "--spread objects[0].contact.curvature: a uniform distribution needs low < high"),
    (["--spread", "objects[0].contact.curvature=normal:53:1", "--samples", "0"], "--samples: must be a whole number"),
    (["--spread", "objects[0].contact.curvature=normal:53:1", "--seed", "x"], "argument --seed: not a whole number"),
    (["--spread", "objects[0].contact.curvature=normal:53:1", "--spread", "objects[1].contact.curvature,"
      "objects[0].contact.curvature=normal:53:1"], "--spread: a field is given twice: objects[0].contact.curvature"),
])
def test_cli_bad_input_is_exit_2_and_one_line(grasp_file, argv, message):
    r = graspstab("robustness", str(grasp_file), *argv)
    assert r.returncode == 2 and r.stdout == ""
    assert r.stderr.count("\n") == 1 and message in r.stderr, r.stderr
