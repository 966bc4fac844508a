"""The ``keeperlab`` command line."""

import argparse
import json
import os
import sys
import time

from .checks import check_int
from .convergence import Convergence
from .registry import ARTEFACTS, REPOSITORY
from .registry import run as run_registry

# The kernels load only in the commands that run them, so that the parser, --help and its
# errors answer at once; the keepers' names are therefore written here
# (tests/test_cli.py checks them against keeperlab.simulator.KEEPERS).
KEEPER_NAMES = ("agent2d", "intercept", "move", "noop", "random")
JOB_EPISODES = 200  # keeperlab.sweep.JOB_EPISODES, for the parser (tests/test_sweep.py checks it)
SARSA = "sarsa"


def _integer_type(minimum):
    """An argparse type for integers of at least ``minimum``, with check_int's wording."""

    def parse(text):
        try:
            value = int(text)
        except ValueError:
            value = text  # check_int rejects it, naming what was given
        try:
            return check_int("value", value, minimum)
        except ValueError as error:
            raise argparse.ArgumentTypeError(str(error).removeprefix("value ")) from None

    return parse


_positive_int = _integer_type(1)
_non_negative_int = _integer_type(0)
SWEEP_AXES = {"alpha": float, "gamma": float, "lam": float, "epsilon": float, "width": float,
              "tilings": int}  # the sweep axes the command line takes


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
    sim.add_argument("--keeper", choices=[*KEEPER_NAMES, SARSA], default="random",
                     help="the keeper strategy")
    sim.add_argument("--weights", help="weights file of a trained keeper (--keeper sarsa)")
    sim.add_argument("--episodes", type=_positive_int, default=50, help="trials to play")
    sim.add_argument("--seed", type=_non_negative_int, default=0, help="master seed")
    sim.add_argument("--json", action="store_true", help="print one JSON object")
    sim.set_defaults(run=_simulate)

    tr = commands.add_parser(
        "train",
        help="train a Sarsa(lambda) keeper until its 10-episode average converges",
        description="Train a Sarsa(lambda) keeper with the paper's settings and save it.",
        formatter_class=argparse.ArgumentDefaultsHelpFormatter,
    )
    tr.add_argument("--seed", type=_non_negative_int, default=0, help="master seed")
    tr.add_argument("--out", required=True,
                    help="weights file to write (.npz; its folder must exist)")
    tr.add_argument("--max-episodes", type=_positive_int, default=Convergence().max_episodes,
                    help="stop after this many episodes even without convergence")
    tr.add_argument("--json", action="store_true", help="print one JSON object")
    tr.set_defaults(run=_train)

    rep = commands.add_parser(
        "reproduce",
        help="rebuild the paper's tables and figures by running the notebooks",
        description="Execute the registry's notebooks with papermill (keeperlab.registry).",
        formatter_class=argparse.ArgumentDefaultsHelpFormatter,
    )
    rep.add_argument("--smoke", action="store_true", help="small parameters, for checks")
    rep.add_argument("--only", action="append", choices=[a.id for a in ARTEFACTS],
                     help="run only this artefact's notebook (repeatable)")
    rep.add_argument("--output", default=str(REPOSITORY),
                     help="folder that receives data/ and paper/")
    rep.add_argument("--jobs", type=_positive_int, default=2,
                     help="notebooks run at once (each after those it reads from); "
                          "the outputs are the same for any number")
    rep.add_argument("--no-progress", action="store_true", help="hide the progress bar")
    rep.set_defaults(run=_reproduce)

    sw = commands.add_parser(
        "sweep",
        help="a grid of strategies, learner settings and seeds, resumable, in parallel",
        description="Run one experiment per grid point (strategy x settings x seed) through a "
                    "serial loop, a process pool (--workers) or a Dask cluster (--scheduler); "
                    "finished points are stored in --store and skipped on a rerun.",
        formatter_class=argparse.ArgumentDefaultsHelpFormatter,
    )
    sw.add_argument("--strategies", nargs="+", default=["agent2d", "random"],
                    choices=[*KEEPER_NAMES, SARSA], help="strategies to run")
    sw.add_argument("--experiments", type=_positive_int, default=30,
                    help="seed indices 0..N-1 per strategy and setting")
    sw.add_argument("--episodes", type=_positive_int, default=50, help="trials per experiment")
    sw.add_argument("--seed", type=_non_negative_int, default=0, help="master seed")
    for axis, kind in SWEEP_AXES.items():
        sw.add_argument(f"--{axis}", type=kind, nargs="+", default=None,
                        help=f"values of the Sarsa {axis} to sweep (sarsa only)")
    sw.add_argument("--store", default="data/sweeps/default",
                    help="results folder; finished points there are reused")
    sw.add_argument("--workers", type=_positive_int, default=1,
                    help="local worker processes (1: serial)")
    sw.add_argument("--scheduler", default=None,
                    help="address of a Dask distributed scheduler (overrides --workers)")
    sw.add_argument("--job-episodes", type=_positive_int, default=JOB_EPISODES,
                    help="with --workers or --scheduler: simulated episodes per task sent "
                         "(a Sarsa point is a task alone)")
    sw.add_argument("--out", default=None,
                    help="also write all rows to this CSV file (its folder must exist)")
    sw.add_argument("--no-progress", action="store_true", help="hide the progress bar")
    sw.add_argument("--json", action="store_true", help="print one JSON object")
    sw.set_defaults(run=_sweep)

    abl = commands.add_parser(
        "ablation",
        help="the ablation of the Sarsa keeper's unstated choices, resumable",
        description="Run every reading of the ablation (keeperlab.ablation) not yet in --store "
                    "and print its summary; notebooks/ablation.ipynb (keeperlab reproduce "
                    "--only ablation) draws it from the same store.",
        formatter_class=argparse.ArgumentDefaultsHelpFormatter,
    )
    abl.add_argument("--smoke", action="store_true", help="small settings, for checks")
    abl.add_argument("--store", default="data/sweeps/ablation",
                     help="results folder; finished experiments there are reused")
    abl.add_argument("--workers", type=_positive_int, default=1,
                     help="local worker processes (1: serial)")
    abl.add_argument("--real-server-points", action="store_true",
                     help="print the three readings to confirm on the real server as JSON")
    abl.add_argument("--no-progress", action="store_true", help="hide the progress bar")
    abl.set_defaults(run=_ablation)

    comp = commands.add_parser(
        "compile",
        help="compile every kernel into the cache, so that the next runs start at once",
        description="Compile (or load) every kernel of the trials, the recording, the replay, "
                    "Sarsa and the vector env into keeperlab's numba cache "
                    "(keeperlab.precompile), on two processes.",
        formatter_class=argparse.ArgumentDefaultsHelpFormatter,
    )
    comp.add_argument("--processes", type=_positive_int, default=2,
                      help="1 compiles in this process; more than 2 gain nothing")
    comp.set_defaults(run=_compile)

    ren = commands.add_parser(
        "render",
        help="draw one trial as an animated GIF",
        description="Play one trial with a keeper and write it as an animated GIF.",
        formatter_class=argparse.ArgumentDefaultsHelpFormatter,
    )
    ren.add_argument("--keeper", choices=["move", "intercept", "agent2d", "noop"],
                     default="agent2d", help="the keeper's behaviour every cycle")
    ren.add_argument("--seed", type=_non_negative_int, default=0, help="trial seed")
    ren.add_argument("--out", required=True, help="GIF file to write (its folder must exist)")
    ren.add_argument("--every", type=_positive_int, default=2, help="draw every N-th cycle")
    ren.set_defaults(run=_render)

    ref = commands.add_parser(
        "reference",
        help="measure the real HFO server (needs an HFO installation)",
        description="Play the reference series on a real HFO installation (HFO_HOME), "
                    "resumably, and collect them into data/reference/ "
                    "(keeperlab.reference).",
        formatter_class=argparse.ArgumentDefaultsHelpFormatter,
    )
    ref_commands = ref.add_subparsers(dest="reference_command", required=True)
    from .reference.series import PLAN, SARSA_TRAININGS

    names = [s.name for s in PLAN]
    for name, helptext in (("run", "play the reference series (all, or --series)"),
                           ("sarsa", "train keeperlab's Sarsa keeper on the server and "
                                     "evaluate it"),
                           ("held", "the random keeper holding each choice for --interval "
                                    "cycles (the ablation's control)"),
                           ("collect", "reduce the run folders to data/reference/")):
        sub = ref_commands.add_parser(name, help=helptext, description=helptext,
                                      formatter_class=argparse.ArgumentDefaultsHelpFormatter)
        sub.add_argument("--root", default="runs/reference",
                         help="folder of the series' block folders")
        if name == "collect":
            sub.add_argument("--out", default="data/reference", help="data folder to write")
        else:
            sub.add_argument("--hfo-home", default=os.environ.get("HFO_HOME"),
                             help="the HFO installation (default $HFO_HOME)")
            sub.add_argument("--stall-s", type=float, default=30.0,
                             help="end a launch that logs no trial for this long")
        if name == "run":
            sub.add_argument("--series", nargs="+", choices=names, default=names,
                             help="series to play")
        if name == "held":
            sub.add_argument("--interval", type=_positive_int, required=True,
                             help="cycles each random choice is held")
        if name == "sarsa":
            sub.add_argument("--trainings", nargs="+", type=_positive_int,
                             default=list(range(1, SARSA_TRAININGS + 1)),
                             help="training numbers to run")
            sub.add_argument("--settings", type=_settings, default=None,
                             help="the learner's settings as JSON, SarsaParams fields (an "
                                  "ablation reading's, as `keeperlab ablation "
                                  "--real-server-points` prints them); default the paper's")
        sub.set_defaults(run=_reference)
    return parser


def _settings(text):
    """``--settings``: a JSON object of SarsaParams fields, checked."""
    from .sarsa import SarsaParams

    try:
        settings = json.loads(text)
        if not isinstance(settings, dict):
            raise ValueError(f"a JSON object of SarsaParams fields, got {text!r}")
        SarsaParams(**settings)
    except (ValueError, TypeError) as error:
        raise argparse.ArgumentTypeError(str(error)) from None
    return settings


def _output_file(command, option, path):
    """``path`` if its folder exists: a command that writes one file makes no folders (a
    typo in the folder would otherwise create a tree), and says so before any work."""
    folder = os.path.dirname(os.path.abspath(path))
    if not os.path.isdir(folder):
        raise SystemExit(f"keeperlab {command}: error: argument {option}: folder {folder} does "
                         "not exist; create it first")
    return path


def _load_keeper(path):
    from .sarsa import SarsaKeeper

    try:
        return SarsaKeeper.load(path)
    except ValueError as error:
        raise SystemExit(f"keeperlab simulate: error: argument --weights: {error}") from None


def _simulate(args):
    if args.keeper == SARSA:
        if not args.weights:
            raise SystemExit("keeperlab simulate: error: argument --weights is required "
                             "with --keeper sarsa")
        keeper = _load_keeper(args.weights)
        from .sarsa import evaluate

        evaluate(keeper, 1, 0)
        summary = evaluate(keeper, args.episodes, args.seed).summary()
    else:
        if args.weights:
            raise SystemExit("keeperlab simulate: error: argument --weights only goes with "
                             "--keeper sarsa")
        from .simulator import simulate, warm_up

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


def _train(args):
    window = Convergence().window
    if args.max_episodes < window:
        raise SystemExit(f"keeperlab train: error: argument --max-episodes: must be at least "
                         f"{window}, got {args.max_episodes}")
    _output_file("train", "--out", args.out)
    from .sarsa import train

    convergence = Convergence(max_episodes=args.max_episodes,
                              min_episodes=min(Convergence().min_episodes, args.max_episodes))
    keeper, training = train(seed=args.seed, convergence=convergence)
    keeper.save(args.out)
    summary = training.summary()
    if args.json:
        print(json.dumps(summary))
        return 0
    state = "converged" if training.converged else "did not converge"
    print(f"trained {training.episodes} episodes ({state}) in {training.seconds:.1f} s; "
          f"last 10-episode success {training.final_success_rate:.0%}; saved {args.out}")
    return 0


def _reproduce(args):
    start = time.perf_counter()
    try:
        written = run_registry(only=args.only, smoke=args.smoke, output_dir=args.output,
                               progress=not args.no_progress, jobs=args.jobs)
    except ValueError as error:
        raise SystemExit(f"keeperlab reproduce: error: {error}") from None
    print(f"wrote {len(written)} files under {args.output} in "
          f"{time.perf_counter() - start:.0f} s")
    return 0


def _executor(args):
    if getattr(args, "scheduler", None):
        try:
            from distributed import Client
        except ImportError:
            raise SystemExit("keeperlab sweep: error: argument --scheduler needs the 'dask' "
                             "extra (pip install keeperlab[dask])") from None
        client = Client(args.scheduler)
        return client, client.get_executor()
    if args.workers > 1:
        from concurrent.futures import ProcessPoolExecutor

        pool = ProcessPoolExecutor(args.workers)
        return pool, pool
    return None, None


def _sweep(args):
    from .store import write_csv
    from .sweep import Sweep, grid, run_sweep

    axes = {a: getattr(args, a) for a in SWEEP_AXES if getattr(args, a) is not None}
    try:
        points = grid(args.strategies, args.experiments, **axes)
        sweep = Sweep(episodes=args.episodes, master_seed=args.seed)
    except ValueError as error:
        raise SystemExit(f"keeperlab sweep: error: {error}") from None
    if args.out:
        _output_file("sweep", "--out", args.out)
    owner, executor = _executor(args)
    start = time.perf_counter()
    try:
        result = run_sweep(points, sweep, store=args.store, executor=executor,
                           progress=not args.no_progress and not args.json,
                           job_episodes=args.job_episodes)
    except ValueError as error:
        raise SystemExit(f"keeperlab sweep: error: argument --store: {error}") from None
    finally:
        if owner is not None:
            owner.close() if hasattr(owner, "get_executor") else owner.shutdown()
    seconds = time.perf_counter() - start
    if args.out:
        write_csv(args.out, result.table)
    groups = ["strategy"] + [a for a in SWEEP_AXES if a in result.table.columns]
    summary = result.table.groupby(groups, dropna=False).success_rate.agg(["mean", "std", "count"])
    if args.json:
        print(json.dumps({"points": len(points), "computed": result.computed,
                          "reused": result.reused, "seconds": seconds,
                          "summary": _records(summary.reset_index())}))
        return 0
    print(f"{len(points)} experiments: {result.computed} run, {result.reused} reused from "
          f"{args.store}, {seconds:.1f} s")
    print(summary.to_string())
    return 0


def _records(frame):
    """Rows as dicts with missing values as None (JSON has no NaN)."""
    return [{k: (None if isinstance(v, float) and v != v else v) for k, v in row.items()}
            for row in frame.to_dict("records")]


def _ablation(args):
    from . import ablation

    settings = ablation.SMOKE if args.smoke else ablation.AblationSettings()
    owner, executor = _executor(args)
    start = time.perf_counter()
    try:
        result = ablation.run_ablation(settings, args.store, executor,
                                       progress=not args.no_progress)
    except ValueError as error:
        raise SystemExit(f"keeperlab ablation: error: {error}") from None
    finally:
        if owner is not None:
            owner.shutdown()
    if args.real_server_points:
        print(json.dumps(ablation.real_server_points(result.summary)))
        return 0
    print(f"{len(result.rows)} experiments: {result.computed} run, {result.reused} reused from "
          f"{args.store}, {time.perf_counter() - start:.0f} s")
    print(result.summary[["reading", "success_rate", "ci_low", "ci_high", "consistent"]]
          .to_string(index=False))
    return 0


def _compile(args):
    from .kernels.jit import CACHE_DIR
    from .precompile import precompile

    seconds = precompile(args.processes)
    print(f"kernels compiled or loaded in {seconds:.1f} s: {CACHE_DIR}")
    return 0


def _render(args):
    _output_file("render", "--out", args.out)
    from .episodes import episode_gif
    from .simulator import KeeperAction, record_trial

    states, outcome = record_trial(KeeperAction[args.keeper.upper()], seed=args.seed)
    path = episode_gif(states, outcome.name, args.out, every=args.every,
                       title=f"{args.keeper} keeper, seed {args.seed}")
    print(f"{outcome.name} after {len(states) - 1} cycles: wrote {path}")
    return 0


def _reference(args):
    from .reference import series as rs

    if args.reference_command == "collect":
        try:
            written = rs.collect(args.root, args.out, rs.discover(args.root))
        except (OSError, ValueError) as error:
            raise SystemExit(f"keeperlab reference collect: error: {error}") from None
        print(f"wrote {len(written)} files under {args.out}")
        return 0
    if not args.hfo_home:
        raise SystemExit(f"keeperlab reference {args.reference_command}: error: set HFO_HOME "
                         "or pass --hfo-home (the folder holding bin/HFO)")
    try:
        if args.reference_command == "run":
            for s in rs.PLAN:
                if s.name in args.series:
                    s.run(args.hfo_home, args.root, stall_s=args.stall_s)
        elif args.reference_command == "held":
            rs.run_held_random(args.hfo_home, args.root, args.interval, stall_s=args.stall_s)
        else:
            for training in args.trainings:
                rs.run_sarsa(args.hfo_home, args.root, training, stall_s=args.stall_s,
                             settings=args.settings)
    except ValueError as error:
        raise SystemExit(f"keeperlab reference {args.reference_command}: error: {error}") from None
    return 0


def main(argv=None):
    args = build_parser().parse_args(argv)
    return args.run(args)


if __name__ == "__main__":
    sys.exit(main())
