"""The cost of the attacker's features that are not ``TrialRules`` options, as ratios in one run.

    python benchmarks/bench_features.py [--episodes 1000] [--rounds 6] [--json]

Issue 9 asks for the cost of every fidelity feature. The perception, the kickable-opponent
effect and the intercept neck are options and ``bench_simulator.py`` measures them; the
dribble intention (IntentionNormalDribble) and the chain search's second step ([dribble,
shoot]) are not, because neither is a cheaper model of the same attacker (see the README of
this folder). To measure them anyway, each is switched off in a copy of this checkout (the
source line is replaced, and the run stops if the line is not found), and the copies and the
checkout itself play the same trials in subprocesses, each with its own numba cache, the
versions alternating round by round; the best round counts.
"""

import argparse
import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
ATTACKER = "keeperlab/kernels/attacker.py"
VARIANTS = {
    "without the chain search's second step": (
        ATTACKER,
        "    # depth 2: the chains pop best first; the first whose end state allows a shot wins\n",
        "    return chosen  # benchmark variant: no [dribble, shoot] chain\n",
    ),
    "without the dribble intention": (
        ATTACKER,
        "    state[INTENTION] = INTENTION_DRIBBLE\n    state[INT_TX] = out[row, C_TX]\n",
        "    state[INTENTION] = NO_INTENTION  # benchmark variant\n    state[INT_TX] = out[row, C_TX]\n",
    ),
}
KEEPERS = ("agent2d", "random", "intercept")
MEASURE = r"""
import json, sys
from keeperlab import simulate
episodes = int(sys.argv[1])
out = {}
for keeper in sys.argv[2:]:
    simulate(keeper, episodes=2, seed=0)  # compile / load
    r = simulate(keeper, episodes=episodes, seed=1)
    out[keeper] = {"cycles_per_second": r.cycles_per_second, "success": r.success_rate}
print(json.dumps(out))
"""


def make_variant(folder, path, old, new):
    """A copy of this checkout's tracked and untracked files with ``old`` replaced by ``new``
    (once) in ``path``."""
    files = subprocess.run(["git", "ls-files", "-co", "--exclude-standard"], cwd=ROOT, check=True,
                           capture_output=True, text=True).stdout.split("\n")
    for name in filter(None, files):
        source = ROOT / name
        if source.is_file():
            target = folder / name
            target.parent.mkdir(parents=True, exist_ok=True)
            target.write_bytes(source.read_bytes())
    text = (folder / path).read_text()
    if text.count(old) != 1:
        raise SystemExit(f"{path}: the line to replace for this variant is not there once; "
                         "update VARIANTS in benchmarks/bench_features.py")
    (folder / path).write_text(text.replace(old, new))


def measure(root, cache, episodes):
    env = dict(os.environ, PYTHONPATH=str(root), NUMBA_CACHE_DIR=str(cache), OMP_NUM_THREADS="1")
    out = subprocess.run([sys.executable, "-c", MEASURE, str(episodes), *KEEPERS], env=env,
                         check=True, capture_output=True, text=True, cwd=tempfile.gettempdir())
    return json.loads(out.stdout.strip().splitlines()[-1])


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--episodes", type=int, default=1000)
    parser.add_argument("--rounds", type=int, default=6, help="best of this many rounds (three "
                        "moved a row by a sixth on a shared machine)")
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as work:
        work = Path(work)
        versions = {"this checkout (default)": ROOT}
        for i, (name, change) in enumerate(VARIANTS.items()):
            folder = work / f"variant{i}"
            make_variant(folder, *change)
            versions[name] = folder
        caches = {name: work / f"cache{i}" for i, name in enumerate(versions)}
        best = {}
        for _ in range(args.rounds):
            for name, root in versions.items():
                for keeper, row in measure(root, caches[name], args.episodes).items():
                    old = best.setdefault(name, {}).get(keeper)
                    if old is None or row["cycles_per_second"] > old["cycles_per_second"]:
                        best[name][keeper] = row
    default = best["this checkout (default)"]
    for rows in best.values():
        for keeper, row in rows.items():
            row["ratio_to_default"] = row["cycles_per_second"] / default[keeper]["cycles_per_second"]
    if args.json:
        print(json.dumps(best, indent=2))
        return
    for name, rows in best.items():
        print(name)
        for keeper, row in rows.items():
            print(f"  {keeper:>10}: {row['cycles_per_second']:>10,.0f} cycles/s "
                  f"({row['ratio_to_default']:.2f} x the default), success {row['success']:.3f}")


if __name__ == "__main__":
    main()
