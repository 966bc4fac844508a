"""A paper-sized study's work in cycles, and the time issue 11's rate targets give it.

    python benchmarks/study_budget.py [--experiments 30] [--episodes 50] [--json]

Runs the study of issue 11's target (``--experiments`` x ``--episodes`` x the five
strategies, one Sarsa training per experiment until convergence, on one process), timed,
and counts its cycles: each training's trials (``Training.cycles``) and each evaluation's
(the study table's mean length times its episodes). From the counts it gives the time the
study would take if training ran at the Sarsa target (500,000 cycles/s) and every
evaluation at the cycle target (1,000,000 cycles/s), and the training rate that the study's
own target (under 2 s) needs with the evaluations at 1,000,000 cycles/s.
"""

import argparse
import json
import time

# issue 11's targets: cycles/s of Sarsa training, cycles/s of every other trial, study seconds
SARSA_TARGET = 500_000
CYCLE_TARGET = 1_000_000
STUDY_TARGET = 2.0


def budget(experiments, episodes):
    """The study's cycles and seconds, measured, and what the targets' rates make of them."""
    from keeperlab.experiments import STRATEGIES, StudySettings, run_study
    from keeperlab.sarsa import warm_up as warm_up_sarsa
    from keeperlab.simulator import warm_up

    warm_up()
    warm_up_sarsa()
    start = time.perf_counter()
    result = run_study(StudySettings(strategies=STRATEGIES, experiments=experiments,
                                     episodes=episodes))
    seconds = time.perf_counter() - start
    evaluation_seconds = seconds - result.training_seconds  # the study's other time
    training_cycles = int(sum(t.cycles.sum() for _, t in result.trained))
    table = result.table
    evaluation_cycles = int(round(float((table.mean_cycles * table.episodes).sum())))
    at_targets = training_cycles / SARSA_TARGET + evaluation_cycles / CYCLE_TARGET
    left = STUDY_TARGET - evaluation_cycles / CYCLE_TARGET
    return {
        "experiments": experiments,
        "episodes": episodes,
        "training_episodes": int(result.trainings.episodes.sum()),
        "training_cycles": training_cycles,
        "evaluation_cycles": evaluation_cycles,
        "seconds": seconds,
        "training_seconds": result.training_seconds,
        "evaluation_seconds": evaluation_seconds,
        "training_cycles_per_second": training_cycles / result.training_seconds,
        "evaluation_cycles_per_second": evaluation_cycles / evaluation_seconds,
        "seconds_at_the_rate_targets": at_targets,
        "training_rate_for_the_study_target": training_cycles / left if left > 0 else None,
    }


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--experiments", type=int, default=30)
    parser.add_argument("--episodes", type=int, default=50)
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args()
    for name in ("experiments", "episodes"):
        if getattr(args, name) < 1:
            parser.error(f"argument --{name}: must be at least 1, got {getattr(args, name)}")
    report = budget(args.experiments, args.episodes)
    if args.json:
        print(json.dumps(report, indent=2))
        return
    r = report
    print(f"study of {r['experiments']} x {r['episodes']} x five strategies: {r['seconds']:.1f} s")
    print(f"  trainings: {r['training_episodes']:,} episodes, {r['training_cycles']:,} cycles in "
          f"{r['training_seconds']:.1f} s ({r['training_cycles_per_second']:,.0f} cycles/s)")
    print(f"  evaluations (the study's other time): {r['evaluation_cycles']:,} cycles in "
          f"{r['evaluation_seconds']:.1f} s "
          f"({r['evaluation_cycles_per_second']:,.0f} cycles/s)")
    print(f"at the targets' rates (training {SARSA_TARGET:,}, evaluations {CYCLE_TARGET:,} "
          f"cycles/s): {r['seconds_at_the_rate_targets']:.2f} s against the study's "
          f"{STUDY_TARGET:.0f} s")
    needed = r["training_rate_for_the_study_target"]
    print("the study's target needs training at "
          + (f"{needed:,.0f} cycles/s" if needed else "more than any rate: the evaluations "
             "alone take longer"))


if __name__ == "__main__":
    main()
