"""The paper's studies (§V): experiments of N episodes, each strategy in every experiment
meeting the same trial start states (common random numbers), as tidy tables.

Seeds: experiment i evaluates every strategy with ``SeedSequence(master_seed, spawn_key=(i, 0))``
and trains its Sarsa keeper with ``SeedSequence(master_seed, spawn_key=(i, 1))``; so any
experiment can be rerun on its own, in any order, on any worker, with identical numbers.

Study II trains **one keeper per experiment** by default, so the spread over experiments
includes the learner's variance (``StudySettings.trainings`` caps the number of trainings;
experiment i then uses keeper i mod trainings, as the high-power reruns do).
"""

import time
from concurrent.futures import Executor
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np
import pandas as pd

from .checks import check_int
from .convergence import Convergence
from .rules import TrialRules
from .sarsa import SarsaParams, evaluate, train
from .sarsa import warm_up as warm_up_sarsa
from .simulator import KEEPERS, simulate
from .simulator import warm_up as warm_up_trials
from .store import write_with_provenance

SARSA = "sarsa"
STRATEGIES = ("agent2d", "random", SARSA, "move", "intercept")


def evaluation_seed(master_seed, experiment):
    """The seed every strategy of ``experiment`` is evaluated with."""
    return np.random.SeedSequence(master_seed, spawn_key=(experiment, 0))


def training_seed(master_seed, training):
    """The seed Sarsa keeper number ``training`` is trained with."""
    return np.random.SeedSequence(master_seed, spawn_key=(training, 1))


@dataclass(frozen=True)
class StudySettings:
    """One study: which strategies, how many experiments of how many episodes, the seeds.

    Arguments:
        strategies: keeper names (:data:`keeperlab.KEEPERS`) and/or ``"sarsa"``.
        experiments: paired experiments (paper: 30).
        episodes: trials per experiment (paper: 50).
        master_seed: the one seed every other seed derives from.
        trainings: Sarsa keepers to train; None trains one per experiment.
        sarsa, convergence: the learner's settings and stopping rule.
        rules: the HFO trial rules.
    """

    strategies: tuple = ("agent2d", "random")
    experiments: int = 30
    episodes: int = 50
    master_seed: int = 0
    trainings: int | None = None
    sarsa: SarsaParams = field(default_factory=SarsaParams)
    convergence: Convergence = field(default_factory=Convergence)
    rules: TrialRules = field(default_factory=TrialRules)

    def __post_init__(self):
        strategies = tuple(self.strategies)
        object.__setattr__(self, "strategies", strategies)
        known = set(KEEPERS) | {SARSA}
        unknown = [s for s in strategies if s not in known]
        if not strategies or unknown or len(set(strategies)) != len(strategies):
            raise ValueError(f"strategies must be distinct names from {sorted(known)}, "
                             f"got {list(strategies)}")
        for name in ("experiments", "episodes"):
            check_int(name, getattr(self, name), 1)
        check_int("master_seed", self.master_seed, 0)
        if self.trainings is not None:
            check_int("trainings", self.trainings, 1)

    @property
    def n_trainings(self):
        if SARSA not in self.strategies:
            return 0
        return self.experiments if self.trainings is None else min(self.trainings, self.experiments)

    def evaluation_seed(self, experiment):
        return evaluation_seed(self.master_seed, experiment)

    def training_seed(self, training):
        return training_seed(self.master_seed, training)

    def to_dict(self):
        return {"strategies": list(self.strategies), "experiments": self.experiments,
                "episodes": self.episodes, "master_seed": self.master_seed,
                "trainings": self.trainings, "sarsa": self.sarsa.__dict__,
                "convergence": self.convergence.__dict__, "rules": self.rules.to_dict()}


@dataclass(frozen=True)
class StudyResult:
    """Tidy results: ``table`` has one row per experiment and strategy (outcome counts,
    ``successes``, ``success_rate``); ``curves`` one row per training and window;
    ``trainings`` one row per training; ``decisions`` the Agent2D flowchart paths taken.
    Wall times stay out of the tables (they go to the provenance records), so that the tables
    are byte-stable for a seed."""

    settings: StudySettings
    table: pd.DataFrame
    curves: pd.DataFrame
    trainings: pd.DataFrame
    decisions: pd.DataFrame
    training_seconds: float = 0.0
    trained: tuple = ()  # (SarsaKeeper, Training) pairs, in training order

    @property
    def keepers(self):
        """The trained Sarsa keepers, in training order (experiment i plays keeper
        i mod their number)."""
        return tuple(keeper for keeper, _ in self.trained)

    def successes(self, strategy):
        """Successes per experiment of one strategy, in experiment order."""
        rows = self.table[self.table.strategy == strategy].sort_values("experiment")
        if rows.empty:
            raise ValueError(f"strategy {strategy!r} is not in this study "
                             f"({list(self.settings.strategies)})")
        return rows.successes.to_numpy()


def experiment_row(experiment, strategy, result):
    """One tidy row: outcome counts, successes, success rate and mean length."""
    counts = result.counts
    row = {"experiment": experiment, "strategy": strategy, **counts}
    row["successes"] = result.episodes - counts["GOAL"]
    row["episodes"] = result.episodes
    row["success_rate"] = row["successes"] / result.episodes
    row["mean_cycles"] = float(result.cycles.mean())
    return row


def train_one(settings, training):
    """Train keeper number ``training`` of a study; returns (keeper, Training)."""
    return train(seed=settings.training_seed(training), params=settings.sarsa,
                 convergence=settings.convergence, rules=settings.rules)


def run_experiment(settings, experiment, keeper=None):
    """Rows of one experiment for every strategy, plus the Agent2D path counts."""
    rows = []
    decisions = None
    for strategy in settings.strategies:
        seed = settings.evaluation_seed(experiment)
        if strategy == SARSA:
            if keeper is None:
                raise ValueError("a study with 'sarsa' needs a trained keeper per experiment")
            result = evaluate(keeper, settings.episodes, seed, settings.rules)
        else:
            result = simulate(strategy, settings.episodes, seed, settings.rules)
            if strategy == "agent2d":
                decisions = result.decisions
        rows.append(experiment_row(experiment, strategy, result))
    return rows, decisions


def _train_job(args):
    settings, training = args
    return train_one(settings, training)


def _experiment_job(args):
    settings, experiment, keeper = args
    return run_experiment(settings, experiment, keeper)


def _map(executor, function, jobs):
    if executor is None:
        return [function(job) for job in jobs]
    return list(executor.map(function, jobs))


def _check_reuse(settings, reuse):
    """``reuse`` must be a study that differs from ``settings`` in nothing but the number of
    experiments and trainings: then its keeper j and its experiment i (where both studies
    give it the same keeper) are what ``settings`` would compute."""
    if not isinstance(reuse, StudyResult):
        raise ValueError(f"reuse must be a StudyResult or None, got {type(reuse).__name__}")
    if replace(reuse.settings, experiments=settings.experiments,
               trainings=settings.trainings) != settings:
        raise ValueError("reuse must be the result of a study with the same strategies, "
                         "episodes, master_seed, sarsa, convergence and rules (only "
                         "experiments and trainings may differ)")


def _can_reuse(settings, reuse, experiment):
    """Whether ``reuse`` ran ``experiment`` with the keeper ``settings`` gives it."""
    if reuse is None or experiment >= reuse.settings.experiments:
        return False
    n, n_reused = settings.n_trainings, reuse.settings.n_trainings
    return n == 0 or experiment % n == experiment % n_reused


def _reused_experiment(reuse, experiment):
    """Experiment ``experiment`` of a finished study as :func:`run_experiment` returns it."""
    table = reuse.table
    rows = table[table.experiment == experiment].to_dict("records")
    decisions = reuse.decisions[reuse.decisions.experiment == experiment].sort_values("path")
    return rows, (decisions["count"].to_numpy() if len(decisions) else None)


def _compile_first(settings, training, evaluating):
    """Load (or compile) the kernels a study calls, in this process, before its jobs go to an
    executor: worker processes forked from here inherit them, and workers that load from the
    same numba cache find them there, rather than each compiling the same kernels at once."""
    if evaluating and any(s != SARSA for s in settings.strategies):
        warm_up_trials()
    if SARSA in settings.strategies:
        warm_up_sarsa(training=training, evaluating=evaluating)


def run_study(settings, executor=None, reuse=None):
    """Train the Sarsa keepers (if any), then run every experiment; the result does not
    depend on the executor or its number of workers.

    ``reuse``: the result of a study with the same settings but for the number of
    experiments and trainings (the study that :func:`high_power` enlarges, say). Its trained
    keepers, and the experiments in which both studies play the same keeper, are taken from
    it instead of being computed again; the result is the same as without it."""
    if not isinstance(settings, StudySettings):
        raise ValueError(f"settings must be a StudySettings, got {type(settings).__name__}")
    if executor is not None and not isinstance(executor, Executor):
        raise ValueError(f"executor must be a concurrent.futures.Executor or None, "
                         f"got {type(executor).__name__}")
    if reuse is not None:
        _check_reuse(settings, reuse)
    known = list(reuse.trained[:settings.n_trainings]) if reuse is not None else []
    todo = range(len(known), settings.n_trainings)
    run = [i for i in range(settings.experiments) if not _can_reuse(settings, reuse, i)]
    if executor is not None and (todo or run):
        _compile_first(settings, training=bool(todo), evaluating=bool(run))
    trained = known + _map(executor, _train_job, [(settings, j) for j in todo])
    keepers = [keeper for keeper, _ in trained]
    computed = dict(zip(run, _map(executor, _experiment_job,
                                  [(settings, i, keepers[i % len(keepers)] if keepers else None)
                                   for i in run]), strict=True))
    outcomes = [computed[i] if i in computed else _reused_experiment(reuse, i)
                for i in range(settings.experiments)]
    table = pd.DataFrame([row for rows, _ in outcomes for row in rows])
    decision_rows = [{"experiment": i, "path": p, "count": int(c)}
                     for i, (_, d) in enumerate(outcomes) if d is not None
                     for p, c in enumerate(d)]
    curves = pd.DataFrame(
        [{"training": j, "window": k, "episodes": (k + 1) * settings.convergence.window,
          "success_rate": float(rate)}
         for j, (_, t) in enumerate(trained) for k, rate in enumerate(t.curve)],
        columns=["training", "window", "episodes", "success_rate"])
    trainings = pd.DataFrame(
        [{"training": j, "episodes": t.episodes, "converged": t.converged,
          "final_success_rate": t.final_success_rate} for j, (_, t) in enumerate(trained)],
        columns=["training", "episodes", "converged", "final_success_rate"])
    decisions = pd.DataFrame(decision_rows, columns=["experiment", "path", "count"])
    return StudyResult(settings, table, curves, trainings, decisions,
                       sum(t.seconds for _, t in trained[len(known):]), tuple(trained))


def high_power(settings, experiments):
    """The same study with more paired experiments (the trainings are capped at the
    original study's number of experiments and cycled)."""
    trainings = settings.trainings if settings.trainings is not None else settings.experiments
    return replace(settings, experiments=experiments, trainings=trainings)


DATA_FILES = {"study": "study.csv", "high_power": "study_high_power.csv",
              "curves": "training_curves.csv", "trainings": "trainings.csv",
              "decisions": "decisions.csv"}


def run_and_store(settings, high_power_experiments, data_dir, executor=None):
    """The study and its high-power rerun, written to ``data_dir`` with provenance; returns
    (result, high-power result)."""
    data_dir = Path(data_dir)
    seeds = "SeedSequence(master_seed, spawn_key=(experiment, 0)) evaluates, (training, 1) trains"
    start = time.perf_counter()
    result = run_study(settings, executor)
    seconds = time.perf_counter() - start
    frames = {"study": result.table, "curves": result.curves, "trainings": result.trainings,
              "decisions": result.decisions}
    for key, frame in frames.items():
        write_with_provenance(data_dir / DATA_FILES[key], frame, settings.to_dict(), seconds,
                              seeds=seeds, training_seconds=round(result.training_seconds, 3))
    big = high_power(settings, high_power_experiments)
    start = time.perf_counter()
    high = run_study(big, executor, reuse=result)
    write_with_provenance(data_dir / DATA_FILES["high_power"], high.table, big.to_dict(),
                          time.perf_counter() - start, seeds=seeds)
    return result, high
