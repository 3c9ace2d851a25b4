"""A population over a Dask cluster: shards on the workers, one merge on the client.

Each task runs ``exoforge.population(…, shard=(I, N))`` — the subjects with indices
[⌊(I−1)·P/N⌋, ⌊I·P/N⌋), each drawn from its own random stream of (seed, index), so the shards
hold exactly the people of one run — and returns its mergeable statistics (the part file's
JSON, a few hundred kB). The client merges the parts (``exoforge.population_merge``): counts,
minima, maxima and coverage exact, means and SDs those of one run to rounding, percentiles as
the result's ``percentile_accuracy`` says. Dask schedules; Exoforge computes.

On this machine (a two-worker ``LocalCluster``, one thread per worker, one shard each)::

    python dask_population.py --people 1000000

On a real cluster, the scheduler's address is the only change (every worker needs
``pip install ./crates/exoforge-py``)::

    python dask_population.py --people 1000000 --scheduler tcp://scheduler.example:8786
"""

from __future__ import annotations

import argparse
import importlib
import time
from typing import Any, Dict, Optional

import exoforge


def shard_part(index: int, count: int, people: int, seed: int, threads: Optional[int], options: Dict[str, Any]) -> str:
    """Shard ``index`` of ``count`` of the population: its part (JSON text)."""
    return exoforge.population(
        sample=people, seed=seed, shard=(index, count), threads=threads, **options
    ).part


def run(client, people: int, shards: int, seed: int = 1, threads: Optional[int] = 1, **options: Any) -> exoforge.PopulationResult:
    """The population of ``people`` sampled subjects in ``shards`` tasks on ``client``'s
    cluster (``threads`` per task: 1 when each worker has one thread), merged.

    ``options`` are :func:`exoforge.population`'s (sex, source, motion, exoskeleton,
    actuators_for, coverage, …)."""
    coverage = options.get("coverage", 0.95)
    if __name__ != "__main__":
        # Imported from a folder the workers may not have: send the task function by value.
        import sys

        import cloudpickle

        cloudpickle.register_pickle_by_value(sys.modules[__name__])
    futures = client.map(
        shard_part,
        range(1, shards + 1),
        count=shards,
        people=people,
        seed=seed,
        threads=threads,
        options=options,
        pure=False,
    )
    parts = client.gather(futures)
    return exoforge.population_merge(parts, coverage=coverage)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--people", type=int, default=1_000_000)
    ap.add_argument("--shards", type=int, default=None, help="tasks (default: one per worker thread)")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--scheduler", default=None, help="address of a running scheduler (default: a LocalCluster here)")
    ap.add_argument("--workers", type=int, default=2, help="LocalCluster workers (processes, one thread each)")
    ap.add_argument("--actuators-for", default=None, metavar="SEX,STATURE_M,MASS_KG")
    args = ap.parse_args()

    from distributed import Client, LocalCluster

    cluster = None
    if args.scheduler:
        client = Client(args.scheduler)
    else:
        cluster = LocalCluster(n_workers=args.workers, threads_per_worker=1, processes=True, dashboard_address=None)
        client = Client(cluster)
    try:
        threads = sum(client.nthreads().values())
        # One shard per worker thread: a shard of fewer than 200 000 people per group keeps
        # their values for exact percentiles (exoforge_core::population::stats::EXACT_CAP),
        # which costs time the merge (sketch percentiles) does not use.
        shards = args.shards or threads
        options: Dict[str, Any] = {}
        if args.actuators_for:
            sex, h, m = args.actuators_for.split(",")
            options["actuators_for"] = (sex, float(h), float(m))
        # Each worker imports the package once (a cluster's start-up cost, timed apart).
        started = time.perf_counter()
        client.run(importlib.import_module, "exoforge")
        warm = time.perf_counter() - started
        started = time.perf_counter()
        result = run(client, args.people, shards, seed=args.seed, threads=1, **options)
        elapsed = time.perf_counter() - started
        hip = result.statistics["all"]
        print(f"{result.subjects} people in {shards} shards on {threads} worker thread(s): {elapsed:.2f} s (+ {warm:.2f} s importing exoforge on the workers)")
        print(f"percentiles: {result.percentile_accuracy}")
        for stat in ("mean", "SD", "P50", "P95", "max"):
            print(f"  hip peak torque {stat}: {hip[stat]['hip_peak_torque_Nm']:.3f} N·m")
        if result.coverage:
            print(f"coverage: {100 * result.coverage['share']:.2f} %")
    finally:
        client.close()
        if cluster is not None:
            cluster.close()


if __name__ == "__main__":
    main()
