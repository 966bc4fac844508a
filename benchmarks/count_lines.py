"""How often each line of chosen kernels runs in simulated trials: the counts behind the
bounds of the searches (how many candidates a search visits, how many of its tests end
which way). The kernels run as plain Python (``NUMBA_DISABLE_JIT=1``, set here before
keeperlab is imported): the same trials as the compiled code's (20 Agent2D trials of seed 3
end after the same cycles with the same outcomes either way), at a small fraction of its
speed (those 20 trials in about 4 s with one kernel traced).

    python benchmarks/count_lines.py --episodes 20 attacker:self_passes_within \\
        intercept:player_reach_cycle_with

Each kernel is named ``module:function`` within ``keeperlab.kernels``. Printed: the
trials' cycles, then per kernel its calls and each line that ran, with its count.
"""

import os

os.environ["NUMBA_DISABLE_JIT"] = "1"

import argparse  # noqa: E402
import collections  # noqa: E402
import importlib  # noqa: E402
import linecache  # noqa: E402
import sys  # noqa: E402


def _code(spec):
    module, _, name = spec.partition(":")
    if not name:
        raise SystemExit(f"kernel {spec!r}: expected module:function, e.g. attacker:best_shot")
    function = getattr(importlib.import_module(f"keeperlab.kernels.{module}"), name)
    return getattr(function, "py_func", function).__code__


def count(specs, keeper, episodes, seed):
    """(cycles played, {spec: calls}, {(spec, line): runs}) of ``episodes`` trials."""
    from keeperlab import simulator

    codes = {_code(spec): spec for spec in specs}
    calls = collections.Counter()
    runs = collections.Counter()

    def trace(frame, event, arg):
        spec = codes.get(frame.f_code)
        if spec is None:
            return None
        calls[spec] += 1

        def line(frame, event, arg):
            if event == "line":
                runs[(spec, frame.f_lineno)] += 1
            return line
        return line

    sys.settrace(trace)
    try:
        result = simulator.simulate(keeper, episodes=episodes, seed=seed)
    finally:
        sys.settrace(None)
    return int(result.cycles.sum()), calls, runs


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("kernels", nargs="+", help="module:function within keeperlab.kernels")
    parser.add_argument("--keeper", default="agent2d")
    parser.add_argument("--episodes", type=int, default=20)
    parser.add_argument("--seed", type=int, default=3)
    args = parser.parse_args()
    codes = {spec: _code(spec) for spec in args.kernels}
    cycles, calls, runs = count(args.kernels, args.keeper, args.episodes, args.seed)
    print(f"{args.episodes} trials, {cycles} cycles ({args.keeper} keeper, seed {args.seed})")
    for spec, code in codes.items():
        print(f"{spec}: {calls[spec]} calls")
        for (s, number), n in sorted(runs.items()):
            if s == spec:
                text = linecache.getline(code.co_filename, number).rstrip()
                print(f"{n:9d}  {number:5d}: {text[:88]}")


if __name__ == "__main__":
    main()
