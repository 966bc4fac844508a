"""Sweep scaling: 1,000 experiments x 50 episodes with the agent2d and random keepers, on 1
and on 2 worker processes, in one run.

    python benchmarks/bench_sweep.py [--experiments 1000] [--episodes 50]
"""

import argparse
import time
from concurrent.futures import ProcessPoolExecutor

from keeperlab.simulator import warm_up
from keeperlab.sweep import Sweep, grid, run_sweep


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--experiments", type=int, default=1000)
    parser.add_argument("--episodes", type=int, default=50)
    args = parser.parse_args()
    warm_up()
    points = grid(["agent2d", "random"], args.experiments)
    sweep = Sweep(episodes=args.episodes, master_seed=0)
    timings = {}
    tables = {}
    for workers in (1, 2):
        start = time.perf_counter()
        if workers == 1:
            tables[workers] = run_sweep(points, sweep).table
        else:
            with ProcessPoolExecutor(workers) as pool:
                tables[workers] = run_sweep(points, sweep, executor=pool).table
        timings[workers] = time.perf_counter() - start
        print(f"{workers} worker(s): {timings[workers]:.1f} s for {len(points)} experiments "
              f"x {args.episodes} episodes")
    print(f"speed-up 1 -> 2 workers: {timings[1] / timings[2]:.2f}x; identical results: "
          f"{tables[1].equals(tables[2])}")


if __name__ == "__main__":
    main()
