"""The ``keeperlab`` command line."""

import argparse
import json
import sys

from .simulator import KEEPERS, simulate, warm_up


def _positive_int(text):
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be a positive integer, got {text!r}") from None
    if value <= 0:
        raise argparse.ArgumentTypeError(f"must be a positive integer, got {value}")
    return value


def _non_negative_int(text):
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be a non-negative integer, got {text!r}") from None
    if value < 0:
        raise argparse.ArgumentTypeError(f"must be a non-negative integer, got {value}")
    return value


def build_parser():
    parser = argparse.ArgumentParser(
        prog="keeperlab",
        description="Goalkeeper reinforcement learning in RoboCup 2D Half Field Offense.",
    )
    commands = parser.add_subparsers(dest="command", required=True)
    sim = commands.add_parser(
        "simulate",
        help="play trials of one keeper against the Agent2D attacker",
        description="Play N consecutive 1v1 HFO trials and report the outcomes.",
        formatter_class=argparse.ArgumentDefaultsHelpFormatter,
    )
    sim.add_argument("--keeper", choices=sorted(KEEPERS), default="random",
                     help="the keeper strategy")
    sim.add_argument("--episodes", type=_positive_int, default=50, help="trials to play")
    sim.add_argument("--seed", type=_non_negative_int, default=0, help="master seed")
    sim.add_argument("--json", action="store_true", help="print one JSON object")
    sim.set_defaults(run=_simulate)
    return parser


def _simulate(args):
    warm_up()
    summary = simulate(args.keeper, args.episodes, args.seed).summary()
    if args.json:
        print(json.dumps(summary))
        return 0
    print(f"keeper {summary['keeper']}: {summary['episodes']} trials, seed {args.seed}")
    for name, count in summary["outcomes"].items():
        print(f"  {name:<20} {count:6d}  {count / summary['episodes']:7.2%}")
    print(f"  success rate         {summary['success_rate']:.2%}")
    print(f"  trial length         mean {summary['mean_cycles']:.1f}, "
          f"median {summary['median_cycles']:.1f} cycles")
    print(f"  speed                {summary['cycles_per_second']:,.0f} cycles/s")
    return 0


def main(argv=None):
    args = build_parser().parse_args(argv)
    return args.run(args)


if __name__ == "__main__":
    sys.exit(main())
