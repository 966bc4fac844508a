"""Simulator speed: compile time, cycles/s and trials/s per keeper, a 30 x 50 study, and the
ratio against a pure-Python run of the same kernels (NUMBA_DISABLE_JIT=1).

    python benchmarks/bench_simulator.py [--episodes 1500] [--rounds 3] [--json]

All numbers come from one run on this machine; compare ratios, not absolute times. Every
cycle rate is the best of ``--rounds`` rounds that play the same trials, the keepers (and the
fidelity options) alternating within each round, so that a burst of load elsewhere on the
machine does not decide a row.
"""

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time

WARM = ("import time; t = time.perf_counter(); from keeperlab.simulator import warm_up; "
        "warm_up(); print(time.perf_counter() - t)")
PURE = """
import json, time
from keeperlab import simulate
r = simulate("random", episodes={episodes}, seed=1)
print(json.dumps({{"cycles": int(r.cycles.sum()), "seconds": r.seconds}}))
"""


def compile_seconds():
    """Import + compile time with an empty numba cache, then with the cache filled."""
    with tempfile.TemporaryDirectory() as cache:
        env = dict(os.environ, NUMBA_CACHE_DIR=cache)
        cold = float(subprocess.run([sys.executable, "-c", WARM], env=env, check=True,
                                    capture_output=True, text=True).stdout)
        warm = float(subprocess.run([sys.executable, "-c", WARM], env=env, check=True,
                                    capture_output=True, text=True).stdout)
    return cold, warm


def pure_python(episodes):
    env = dict(os.environ, NUMBA_DISABLE_JIT="1")
    out = subprocess.run([sys.executable, "-c", PURE.format(episodes=episodes)], env=env,
                         check=True, capture_output=True, text=True).stdout
    data = json.loads(out)
    return data["cycles"] / data["seconds"]


FIDELITY = {
    "full state, no agent NOOPs": {"perception": "full", "agent_start_noops": 0},
    "full state": {"perception": "full"},
    "quantised vision": {"perception": "quantised"},
    "the attacker on the keeper's true state": {"perception": "world"},
    "world models without the kickable-opponent effect": {"opponent_control": False},
    "both agents' world models (default)": {},
    "with the attacker's intercept neck (an option)": {"intercept_neck": True},
}
DEFAULT = "both agents' world models (default)"


def fidelity_costs(episodes, rounds):
    """cycles/s of the random and Agent2D keepers under each optional fidelity feature, and
    its ratio to the default rules, in one run (the best of ``rounds`` alternating rounds).
    The keeper that stands still (``noop``) decides nothing, so its rows are the attacker's
    cost alone under each option (with the full state: its decisions, the physics and the
    referee, nothing else)."""
    from keeperlab import TrialRules, simulate

    costs = {}
    for keeper in ("random", "agent2d", "noop"):
        rates = dict.fromkeys(FIDELITY, 0.0)
        for options in FIDELITY.values():
            simulate(keeper, episodes=5, seed=0, rules=TrialRules(**options))  # compile / load
        for _ in range(rounds):
            for name, options in FIDELITY.items():
                rate = simulate(keeper, episodes=episodes, seed=1,
                                rules=TrialRules(**options)).cycles_per_second
                rates[name] = max(rates[name], rate)
        default = rates[DEFAULT]
        costs[keeper] = {name: {"cycles_per_second": rate, "ratio_to_default": rate / default}
                         for name, rate in rates.items()}
    return costs


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--episodes", type=int, default=1500)
    parser.add_argument("--rounds", type=int, default=3, help="best of this many rounds")
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args()

    from keeperlab import KEEPERS, Convergence, simulate, train
    from keeperlab.simulator import warm_up

    cold, warm = compile_seconds()
    warm_up()
    report = {"compile_seconds_cold_cache": cold, "load_seconds_warm_cache": warm, "keepers": {}}
    for _ in range(args.rounds):
        for keeper in sorted(KEEPERS):
            result = simulate(keeper, episodes=args.episodes, seed=1)
            best = report["keepers"].get(keeper)
            if best is None or result.cycles_per_second > best["cycles_per_second"]:
                report["keepers"][keeper] = {
                    "cycles_per_second": result.cycles_per_second,
                    "trials_per_second": result.episodes / result.seconds,
                    "success_rate": result.success_rate,
                    "mean_cycles": float(result.cycles.mean()),
                }
    start = time.perf_counter()
    for experiment in range(30):
        simulate("random", episodes=50, seed=experiment)
    report["study_30x50_random_seconds"] = time.perf_counter() - start
    train(seed=0, convergence=Convergence(max_episodes=20, min_episodes=10))  # compile/load
    _, training = train(seed=1)
    report["training_seconds"] = training.seconds
    report["training_episodes"] = training.episodes
    report["agent2d_over_random_speed"] = (report["keepers"]["agent2d"]["cycles_per_second"]
                                           / report["keepers"]["random"]["cycles_per_second"])
    report["fidelity"] = fidelity_costs(args.episodes // 3, args.rounds)
    python_rate = pure_python(3)
    report["pure_python_cycles_per_second"] = python_rate
    report["jit_over_pure_python"] = report["keepers"]["random"]["cycles_per_second"] / python_rate
    if args.json:
        print(json.dumps(report, indent=2))
        return
    print(f"compile (cold cache) {cold:.1f} s, load (warm cache) {warm:.2f} s")
    for keeper, row in report["keepers"].items():
        print(f"{keeper:>10}: {row['cycles_per_second']:>10,.0f} cycles/s "
              f"{row['trials_per_second']:>8,.0f} trials/s  success {row['success_rate']:.3f}")
    print(f"30 x 50 study (random keeper): {report['study_30x50_random_seconds']:.2f} s")
    print(f"agent2d / random speed: {report['agent2d_over_random_speed']:.2f}")
    print(f"Sarsa training: {report['training_episodes']} episodes in "
          f"{report['training_seconds']:.2f} s")
    print(f"pure Python: {python_rate:,.0f} cycles/s; numba is {report['jit_over_pure_python']:,.0f}x faster")
    for keeper, rows in report["fidelity"].items():
        for name, row in rows.items():
            print(f"{keeper:>10} {name:<30} {row['cycles_per_second']:>10,.0f} cycles/s "
                  f"({row['ratio_to_default']:.2f} x the default)")


if __name__ == "__main__":
    main()
