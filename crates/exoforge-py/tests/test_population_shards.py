"""Shards + merge equal one run; parts are the CLI's part files (either merges the other's);
a 10⁴-person run on a two-worker Dask LocalCluster equals the single-process statistics."""

from __future__ import annotations

import json

import pytest

import exoforge
from conftest import assert_same, cli_json, run_cli


def assert_same_statistics(merged: exoforge.PopulationResult, whole: exoforge.PopulationResult) -> None:
    """What the merge promises against one run: counts, minima, maxima and coverage counts
    exact; means, SDs (and paper rule max + SD) to rounding (1e-12); percentiles and the coverage
    scale exact when the merged result says so, else within its stated relative accuracy α."""
    acc = merged.percentile_accuracy
    alpha = 1e-12 if acc["method"] == "exact" else acc["relative_accuracy"]
    assert merged.subjects == whole.subjects
    assert list(merged.statistics) == list(whole.statistics)
    for group, block in whole.statistics.items():
        for stat, values in block.items():
            tol = alpha if stat.startswith("P") or stat.startswith("covering") else 1e-12
            tol = 0.0 if stat in ("N", "min", "max") else tol
            assert_same(merged.statistics[group][stat], values, f"{group}.{stat}", tol=tol)
    if whole.coverage is None:
        assert merged.coverage is None
        return
    exact = {k: v for k, v in whole.coverage.items() if k != "scale_for_target"}
    assert_same({k: merged.coverage[k] for k in exact}, exact, "coverage", tol=0.0)
    assert_same(merged.coverage["scale_for_target"], whole.coverage["scale_for_target"], "scale", tol=alpha)


def test_shards_merged_equal_one_run():
    whole = exoforge.population(sample=2500, seed=11, actuators_for=("male", 1.738, 85.0))
    shards = [exoforge.population(sample=2500, seed=11, actuators_for=("male", 1.738, 85.0), shard=(i, 3)) for i in (2, 3, 1)]
    assert sum(s.subjects for s in shards) == 2500
    merged = exoforge.population_merge(shards)
    assert merged.subjects == 2500 and merged.shard["count"] == 1
    assert_same_statistics(merged, whole)
    # The merge of the shards in another order is the same to the bit.
    assert_same(exoforge.population_merge(shards[::-1]).statistics, merged.statistics, tol=0.0)


def test_python_parts_merge_with_the_cli_and_back(tmp_path):
    paths = []
    for i in (1, 2):
        r = exoforge.population(sample=800, seed=5, shard=(i, 2))
        p = tmp_path / f"part{i}.json"
        r.save(p)
        paths.append(p)
    want = cli_json("population", "merge", *map(str, paths))
    got = exoforge.population_merge(paths)
    assert_same(got.statistics, want["metadata"]["statistics"])
    # A CLI part and a Python part of the same study merge too.
    cli_part = tmp_path / "cli2.json"
    p = run_cli("population", "--sample", "800", "--seed", "5", "--shard", "2/2", "--part", str(cli_part), "--no-progress")
    assert p.returncode == 0, p.stderr
    mixed = exoforge.population_merge([paths[0], cli_part])
    assert_same(mixed.statistics, got.statistics)


def test_merging_a_shard_twice_or_another_study_is_refused():
    a = exoforge.population(sample=300, seed=1, shard=(1, 2))
    b = exoforge.population(sample=300, seed=2, shard=(2, 2))
    with pytest.raises(exoforge.InputError):
        exoforge.population_merge([a, a])
    with pytest.raises(exoforge.InputError):
        exoforge.population_merge([a, b])


def test_ten_thousand_people_on_a_two_worker_dask_cluster_equal_one_process():
    distributed = pytest.importorskip("distributed")
    import sys
    from pathlib import Path

    sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "examples"))
    import dask_population

    single = exoforge.population(sample=10_000, seed=3)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        with distributed.Client(cluster) as client:
            merged = dask_population.run(client, people=10_000, shards=8, seed=3, threads=1)
    assert merged.subjects == 10_000
    assert_same_statistics(merged, single)
    # And it is the statistics of the same shards merged in this process, to the bit.
    local = exoforge.population_merge([exoforge.population(sample=10_000, seed=3, shard=(i, 8)) for i in range(1, 9)])
    assert_same(merged.statistics, local.statistics, tol=0.0)
