"""Sweep scaling: experiments x 50 episodes with the agent2d and random keepers in one
process, on 2 worker processes, and on a local Dask cluster of 2 workers (what
``keeperlab sweep --scheduler`` runs on), in one run; the tables must be bit-identical.

    python benchmarks/bench_sweep.py [--experiments 1000] [--episodes 50] [--no-dask]
"""

import argparse
import time
from concurrent.futures import ProcessPoolExecutor

from keeperlab.simulator import warm_up
from keeperlab.sweep import Sweep, grid, run_sweep


def _timed(points, sweep, executor=None):
    start = time.perf_counter()
    table = run_sweep(points, sweep, executor=executor).table
    return table, time.perf_counter() - start


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--experiments", type=int, default=1000)
    parser.add_argument("--episodes", type=int, default=50)
    parser.add_argument("--no-dask", action="store_true")
    args = parser.parse_args()
    warm_up()
    points = grid(["agent2d", "random"], args.experiments)
    sweep = Sweep(episodes=args.episodes, master_seed=0)
    run_sweep(points[:4], sweep)  # load the kernels
    timings = {}
    serial, timings["1 process"] = _timed(points, sweep)
    tables = {}
    with ProcessPoolExecutor(2) as pool:
        run_sweep(points[:4], sweep, executor=pool)  # start and warm the workers
        tables["2 processes"], timings["2 processes"] = _timed(points, sweep, pool)
    if not args.no_dask:
        import distributed

        with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                      dashboard_address=None) as cluster, \
                distributed.Client(cluster) as client:
            executor = client.get_executor()
            run_sweep(points[:4], sweep, executor=executor)
            tables["Dask, 2 workers"], timings["Dask, 2 workers"] = _timed(points, sweep,
                                                                            executor)
    for name, seconds in timings.items():
        print(f"{name:<16} {seconds:7.1f} s for {len(points)} experiments x {args.episodes} "
              f"episodes; speed-up {timings['1 process'] / seconds:.2f}x")
    for name, table in tables.items():
        print(f"{name}: identical to one process: {table.equals(serial)}")


if __name__ == "__main__":
    main()
