"""Sweep scaling: experiments x 50 episodes with the agent2d and random keepers in one
process, on 2 worker processes, and on a local Dask cluster of 2 workers (what
``keeperlab sweep --scheduler`` runs on), in one run; the tables must be bit-identical.
The two executors run the sweep twice: in jobs of ``keeperlab.sweep.JOB_EPISODES`` episodes
(``--job-episodes``) and in jobs of one point each (as before the jobs).

    python benchmarks/bench_sweep.py [--experiments 1000] [--episodes 50] [--no-dask]
"""

import argparse
import time
from concurrent.futures import ProcessPoolExecutor

from keeperlab.simulator import warm_up
from keeperlab.sweep import JOB_EPISODES, Sweep, grid, run_sweep


def _timed(points, sweep, executor=None, job_episodes=JOB_EPISODES):
    start = time.perf_counter()
    table = run_sweep(points, sweep, executor=executor, job_episodes=job_episodes).table
    return table, time.perf_counter() - start


def _both(name, points, sweep, executor, job_episodes, tables, timings):
    """The sweep in jobs of ``job_episodes`` episodes, then of one point each."""
    for size, label in ((job_episodes, f"{job_episodes} episodes a job"), (1, "a point a job")):
        key = f"{name}, {label}"
        tables[key], timings[key] = _timed(points, sweep, executor, size)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--experiments", type=int, default=1000)
    parser.add_argument("--episodes", type=int, default=50)
    parser.add_argument("--job-episodes", type=int, default=JOB_EPISODES)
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
        run_sweep(points[:4], sweep, executor=pool, job_episodes=1)  # start, warm the workers
        _both("2 processes", points, sweep, pool, args.job_episodes, tables, timings)
    if not args.no_dask:
        import distributed

        with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                      dashboard_address=None) as cluster, \
                distributed.Client(cluster) as client:
            executor = client.get_executor()
            run_sweep(points[:4], sweep, executor=executor, job_episodes=1)
            _both("Dask, 2 workers", points, sweep, executor, args.job_episodes, tables,
                  timings)
    for name, seconds in timings.items():
        print(f"{name:<40} {seconds:7.1f} s for {len(points)} experiments x {args.episodes} "
              f"episodes; speed-up {timings['1 process'] / seconds:.2f}x")
    for name, table in tables.items():
        print(f"{name}: identical to one process: {table.equals(serial)}")


if __name__ == "__main__":
    main()
