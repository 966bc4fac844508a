"""Issue 11's speed targets, each as a ratio in one run: this checkout against a previous
version of keeperlab (a checkout given with ``--baseline``, e.g. a ``git worktree`` of the
commit before the speed-up) and against the minimal kernel (:mod:`minimal_kernel`).

    git worktree add --detach ../base c23282f
    python benchmarks/bench_speed.py --baseline ../base [--episodes 1500] [--rounds 3] [--json]

Each version runs in its own subprocess, with its own ``PYTHONPATH`` and numba cache (filled
by a warm-up before any timing), one core, the two versions alternating round by round so
that the machine's load falls on both alike; the best round counts. Measured per version:
cycles/s of the Agent2D and the random keeper at full fidelity (the default rules), of
Sarsa training (the paper's settings, until convergence), the time of a paper-sized study
(30 experiments x 50 episodes x five strategies, one training per experiment), and the
Gymnasium env steps/s (a single env, ``SyncVectorEnv`` of 8, and, where the version has
it, the native vector env at N = 256).

A best round moves by 5-10 % on a shared machine with the same code on both sides
(``benchmarks/README.md``), more than most single changes are worth. ``--pairs N`` adds N
paired rounds of the three cycle rates (Agent2D keeper, random keeper, Sarsa training), each
version in a fresh process each round: in round i both versions play seed i + 1, in the
order current, baseline for even i and baseline, current for odd i (so that a drift of the
machine's speed falls on both alike), and the pair's ratio is one sample. The report gives
the geometric mean of the N ratios and its 95 % interval (Student's t on the log ratios): a
change is measured where the interval excludes 1.
"""

import argparse
import hashlib
import json
import math
import os
import subprocess
import sys
import tempfile
from pathlib import Path

HERE = Path(__file__).resolve().parent

# a Sarsa training at the paper's settings until convergence, by train()'s own kernel call
# (train() returns the trials' lengths only since c246794; a baseline may be older):
# (cycles/s, episodes)
SARSA_TRAINING = r"""
import time
from keeperlab import Convergence
from keeperlab.kernels import sarsa as ks
from keeperlab.rules import TrialRules
from keeperlab.sarsa import SarsaKeeper
from keeperlab.simulator import generators

def sarsa_training(seed):
    keeper, c = SarsaKeeper(), Convergence()
    start = time.perf_counter()
    _, cycles, _, played, _ = ks.sarsa_train(
        TrialRules().to_array(), *keeper.kernel_args(), keeper.weights, keeper.params.to_array(),
        c.max_episodes, c.window, float(c.tolerance), c.patience, c.min_episodes,
        *generators(seed))
    return float(cycles.sum() / (time.perf_counter() - start)), int(played)
"""

MEASURE = SARSA_TRAINING + r"""
import json, sys
import numpy as np
from keeperlab import simulate
from keeperlab.experiments import STRATEGIES, StudySettings, run_study

episodes, study_experiments = int(sys.argv[1]), int(sys.argv[2])
out = {}
simulate("agent2d", episodes=2, seed=0)  # the trials' kernels loaded before any timing
for keeper in ("agent2d", "random"):
    r = simulate(keeper, episodes=episodes, seed=1)
    out[keeper + "_cycles_per_second"] = r.cycles_per_second
sarsa_training(1)  # loads the kernels
rate, played = sarsa_training(2)
out["sarsa_training_cycles_per_second"] = rate
out["sarsa_training_episodes"] = played
start = time.perf_counter()
run_study(StudySettings(strategies=STRATEGIES, experiments=study_experiments, episodes=50))
out["study_seconds"] = time.perf_counter() - start

import gymnasium, keeperlab.envs
def rate(envs, n, steps):
    envs.reset(seed=0)
    actions = np.ones(n, dtype=np.int64)
    envs.step(actions)
    start = time.perf_counter()
    for _ in range(steps):
        envs.step(actions)
    return steps * n / (time.perf_counter() - start)
env = gymnasium.make("keeperlab/Goalkeeper-v0")
env.reset(seed=0)
start = time.perf_counter()
for _ in range(5000):
    if env.step(1)[2]:
        env.reset()
out["single_env_steps_per_second"] = 5000 / (time.perf_counter() - start)
out["sync_vector_8_steps_per_second"] = rate(
    gymnasium.make_vec("keeperlab/Goalkeeper-v0", num_envs=8, vectorization_mode="sync"), 8, 600)
if hasattr(keeperlab.envs, "GoalkeeperVectorEnv"):
    out["native_vector_256_steps_per_second"] = rate(
        gymnasium.make_vec("keeperlab/Goalkeeper-v0", num_envs=256,
                           vectorization_mode="vector_entry_point"), 256, 40)
print(json.dumps(out))
"""

WARM = r"""
import numpy as np
from keeperlab import simulate, train, Convergence
from keeperlab.experiments import STRATEGIES, StudySettings, run_study
for keeper in ("agent2d", "random", "move", "intercept"):
    simulate(keeper, episodes=2, seed=0)
train(seed=0, convergence=Convergence(max_episodes=20, min_episodes=10))
run_study(StudySettings(strategies=STRATEGIES, experiments=1, episodes=2,
                        convergence=Convergence(max_episodes=20, min_episodes=10)))
import gymnasium, keeperlab.envs
for mode in ("sync", "vector_entry_point"):
    try:
        envs = gymnasium.make_vec("keeperlab/Goalkeeper-v0", num_envs=2, vectorization_mode=mode)
    except Exception:
        continue
    envs.reset(seed=0)
    envs.step(np.ones(2, dtype=np.int64))
print("warm")
"""

PAIRED_ROUND = SARSA_TRAINING + r"""
import json, sys
from keeperlab import simulate
from keeperlab.sarsa import warm_up

episodes, seed = int(sys.argv[1]), int(sys.argv[2])
simulate("agent2d", episodes=2, seed=0)  # the kernels loaded before any timing
warm_up(evaluating=False)
out = {keeper: simulate(keeper, episodes=episodes, seed=seed).cycles_per_second
       for keeper in ("agent2d", "random")}
out["sarsa"] = sarsa_training(seed)[0]
print(json.dumps(out))
"""
PAIRED = ("agent2d", "random", "sarsa")

COMPILE = ("import time; t = time.perf_counter(); from keeperlab.simulator import warm_up; "
           "warm_up(); print(time.perf_counter() - t)")


def _env(root, cache):
    return dict(os.environ, PYTHONPATH=str(root), NUMBA_CACHE_DIR=str(cache),
                OMP_NUM_THREADS="1", NUMBA_NUM_THREADS="1")


def _python(code, root, cache, *args):
    out = subprocess.run([sys.executable, "-c", code, *map(str, args)], env=_env(root, cache),
                         check=True, capture_output=True, text=True, cwd=tempfile.gettempdir())
    return out.stdout.strip().splitlines()[-1]


def compile_seconds(root):
    """Import + compile with an empty numba cache, then loading from the filled cache."""
    with tempfile.TemporaryDirectory() as cache:
        cold = float(_python(COMPILE, root, cache))
        warm = float(_python(COMPILE, root, cache))
    return cold, warm


def _cache(root):
    """A checkout's numba cache, kept between runs (keeperlab names its folder inside by a
    fingerprint of the kernel sources, so an edited checkout compiles afresh)."""
    return Path(tempfile.gettempdir()) / "keeperlab-bench" / hashlib.sha256(
        str(root).encode()).hexdigest()[:12]


def measure(versions, episodes, study_experiments, rounds):
    """Best of ``rounds`` alternating runs of every version (its caches warm)."""
    caches = {name: _cache(root) for name, root in versions.items()}
    best = {name: {} for name in versions}
    for _ in range(rounds):
        for name, root in versions.items():
            result = json.loads(_python(MEASURE, root, caches[name], episodes, study_experiments))
            for key, value in result.items():
                lower_is_better = key.endswith("seconds")
                old = best[name].get(key)
                if old is None or (value < old if lower_is_better else value > old):
                    best[name][key] = value
    return best


def interval(ratios):
    """The geometric mean of paired ratios and its 95 % interval (Student's t on the logs)."""
    from keeperlab.ablation import mean_ci

    mean, low, high = mean_ci([math.log(r) for r in ratios])
    return {"ratio": math.exp(mean), "low": math.exp(low), "high": math.exp(high),
            "pairs": len(ratios)}


def paired(current, baseline, episodes, pairs):
    """``pairs`` paired rounds of each of :data:`PAIRED`: the current version's rate over the
    baseline's, the same seed on both sides, the order alternating round by round, each
    version in a fresh process each round (a process's speed may carry a bias of its own
    for its lifetime, where its machine code and data lie in memory: a fresh process puts
    that into each sample, where the interval counts it). Its caches warm."""
    ratios = {what: [] for what in PAIRED}
    for i in range(pairs):
        order = (current, baseline) if i % 2 == 0 else (baseline, current)
        rates = {root: json.loads(_python(PAIRED_ROUND, root, _cache(root), episodes, 1 + i))
                 for root in order}
        for what in PAIRED:
            ratios[what].append(rates[current][what] / rates[baseline][what])
    return {what: interval(values) for what, values in ratios.items()}


def _ratios(report):
    """The current version's best rounds over the minimal kernel's and the baseline's."""
    current = report["measured"]["current"]
    ratios = {}
    for key in ("agent2d_cycles_per_second", "random_cycles_per_second"):
        ratios[f"{key} / minimal kernel"] = current[key] / report["minimal_kernel_cycles_per_second"]
    base = report["measured"].get("baseline")
    if base is not None:
        for key, value in current.items():
            if key in base and isinstance(value, float) and base[key]:
                ratios[f"{key} / baseline"] = value / base[key]
    return ratios


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--baseline", type=Path, help="checkout of the previous version")
    parser.add_argument("--episodes", type=int, default=1500)
    parser.add_argument("--study-experiments", type=int, default=30)
    parser.add_argument("--rounds", type=int, default=3, help="best-of rounds (0: none)")
    parser.add_argument("--pairs", type=int, default=0,
                        help="paired rounds of the cycle rates against --baseline (0: none)")
    parser.add_argument("--no-compile", action="store_true", help="skip the cold-cache compile")
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args()
    if args.rounds < 0 or args.pairs < 0 or not (args.rounds or args.pairs):
        parser.error("--rounds and --pairs count rounds (0 or more); one must be positive")
    if args.pairs and (args.baseline is None or args.pairs < 2):
        parser.error("--pairs needs --baseline and at least 2 pairs")
    sys.path.insert(0, str(HERE))
    from minimal_kernel import cycles_per_second as minimal_rate

    versions = {"current": HERE.parent}
    if args.baseline is not None:
        versions["baseline"] = args.baseline.resolve()
    for root in versions.values():  # filled (compiled or loaded) before any timing
        _python(WARM, root, _cache(root))
    report = {}
    if args.rounds:
        report["measured"] = measure(versions, args.episodes, args.study_experiments, args.rounds)
        report["minimal_kernel_cycles_per_second"] = max(
            minimal_rate() for _ in range(args.rounds))
        report["ratios"] = _ratios(report)
    if not args.no_compile:
        report["compile"] = {name: dict(zip(("cold_cache_seconds", "warm_cache_seconds"),
                                            compile_seconds(root), strict=True))
                             for name, root in versions.items()}
    if args.pairs:
        report["paired"] = paired(versions["current"], versions["baseline"], args.episodes,
                                  args.pairs)
    if args.json:
        print(json.dumps(report, indent=2))
        return
    for name, values in report.get("measured", {}).items():
        print(f"{name} ({versions[name]}):")
        for key, value in values.items():
            print(f"  {key:<40} {value:>14,.2f}")
    if "minimal_kernel_cycles_per_second" in report:
        print(f"minimal kernel: {report['minimal_kernel_cycles_per_second']:,.0f} cycles/s")
    for name, row in report.get("compile", {}).items():
        print(f"compile {name}: cold cache {row['cold_cache_seconds']:.1f} s, "
              f"warm cache {row['warm_cache_seconds']:.2f} s")
    for key, value in report.get("ratios", {}).items():
        print(f"{key:<60} {value:8.3f}")
    for what, row in report.get("paired", {}).items():
        print(f"paired {what:<8} current / baseline {row['ratio']:.3f} "
              f"(95 % {row['low']:.3f}-{row['high']:.3f}, {row['pairs']} pairs)")


if __name__ == "__main__":
    main()
