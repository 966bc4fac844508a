"""The paper's claims measured on the real HFO server, from the reference trials.

The real server is not seeded trial by trial (the players' processes are not deterministic),
so two keepers never meet the same start states and experiments cannot be paired as in
keeperlab's studies. Blocks of 50 trials (one HFO launch each) are the paper's experiments;
two keepers are compared as two independent samples:

- :func:`compare_blocks`: the paper's design, successes per block of two keepers, one-sided
  Mann-Whitney U test (the unpaired counterpart of the paper's signed-rank test), its exact
  permutation p-value (:func:`keeperlab.stats.rank_sum_greater`), with a seeded bootstrap
  interval of the difference;
- :func:`compare_trials`: every trial, one-sided Fisher exact test on the 2 x 2 table of saves
  and goals, with Newcombe's 95 % interval of the difference in success rates (the highest
  power the data allows).
"""

import math
from dataclasses import asdict, dataclass

import numpy as np
from scipy import stats

from ..stats import BOOTSTRAP_RESAMPLES, rank_sum_greater
from ..validation import wilson
from .series import sarsa_folders


def block_successes(trials, keeper, series=None, blocks=None):
    """Successes per complete block of a keeper's series, in seed order (the first
    ``blocks`` of them when given)."""
    name = series or keeper
    chosen = trials[(trials.keeper == keeper) & (trials.series == name) & trials.complete_block]
    if chosen.empty:
        raise ValueError(f"no complete blocks of keeper {keeper!r} in series {name!r}")
    per_block = chosen.groupby("seed").outcome.apply(lambda o: int((o != "GOAL").sum()))
    values = per_block.sort_index().to_numpy()
    if blocks is not None:
        if values.size < blocks:
            raise ValueError(f"series {name!r} has {values.size} complete blocks, "
                             f"fewer than {blocks}")
        values = values[:blocks]
    return values


@dataclass(frozen=True)
class BlockComparison:
    """Successes per block of ``better`` against ``worse`` (alternative: better > worse)."""

    better: str
    worse: str
    blocks_better: int
    blocks_worse: int
    mean_better: float
    mean_worse: float
    difference: float  # successes per block
    ci_low: float  # 95 % bootstrap interval of the difference (percentile)
    ci_high: float
    u_statistic: float
    p_value: float
    method: str

    def to_dict(self):
        return asdict(self)


def compare_blocks(better_blocks, worse_blocks, better, worse, seed=0):
    """One-sided Mann-Whitney U test of successes per block (exact permutation p-value), and
    the percentile bootstrap (``BOOTSTRAP_RESAMPLES`` resamples of each sample, seeded) 95 %
    interval of the difference in mean successes."""
    x = np.asarray(better_blocks, dtype=float)
    y = np.asarray(worse_blocks, dtype=float)
    u, p_value = rank_sum_greater(x, y)
    rng = np.random.default_rng(seed)
    boot = (x[rng.integers(0, x.size, (BOOTSTRAP_RESAMPLES, x.size))].mean(axis=1)
            - y[rng.integers(0, y.size, (BOOTSTRAP_RESAMPLES, y.size))].mean(axis=1))
    low, high = np.quantile(boot, [0.025, 0.975])
    return BlockComparison(better, worse, int(x.size), int(y.size), float(x.mean()),
                           float(y.mean()), float(x.mean() - y.mean()), float(low), float(high),
                           u, p_value,
                           "one-sided Mann-Whitney U, exact permutation p (every split of the "
                           "blocks, mid-ranks for ties); bootstrap 95 % interval of the "
                           "difference")


@dataclass(frozen=True)
class TrialComparison:
    """Success rates of two keepers over all their trials (alternative: better > worse)."""

    better: str
    worse: str
    trials_better: int
    trials_worse: int
    rate_better: float
    rate_worse: float
    difference: float  # rate points, 0..1
    ci_low: float  # Newcombe's hybrid score interval
    ci_high: float
    p_value: float  # one-sided Fisher exact

    def to_dict(self):
        return asdict(self)


def compare_trials(better_outcomes, worse_outcomes, better, worse):
    b = np.asarray(better_outcomes)
    w = np.asarray(worse_outcomes)
    kb, kw = int((b != "GOAL").sum()), int((w != "GOAL").sum())
    nb, nw = b.size, w.size
    p = stats.fisher_exact([[kb, nb - kb], [kw, nw - kw]], alternative="greater")[1]
    rb, rw = kb / nb, kw / nw
    lb, hb = wilson(kb, nb)
    lw, hw = wilson(kw, nw)
    d = rb - rw
    low = d - math.sqrt((rb - lb) ** 2 + (hw - rw) ** 2)
    high = d + math.sqrt((hb - rb) ** 2 + (rw - lw) ** 2)
    return TrialComparison(better, worse, nb, nw, rb, rw, d, low, high, float(p))


def study1(trials, blocks=30, seed=0):
    """Study I on the real server (random > Agent2D): the paper's design on the first
    ``blocks`` complete blocks of each, then all blocks, then all trials."""
    random = block_successes(trials, "random")
    agent2d = block_successes(trials, "agent2d")
    every = trials[trials.series.isin(["random", "agent2d"])]
    return {
        "design": compare_blocks(random[:blocks], agent2d[:blocks], "random", "agent2d", seed),
        "all_blocks": compare_blocks(random, agent2d, "random", "agent2d", seed),
        "all_trials": compare_trials(every[every.keeper == "random"].outcome,
                                     every[every.keeper == "agent2d"].outcome, "random",
                                     "agent2d")}


def sarsa_evaluations(trials, settings=None):
    """Per Sarsa training on the server with learner ``settings`` (SarsaParams fields; none:
    the paper's): its greedy evaluation's successes per block; trainings are the series
    :func:`keeperlab.reference.series.sarsa_folders` names (``sarsa-eval-<k>`` for the
    paper's settings)."""
    return {k: block_successes(trials, "sarsa", series=name)
            for k, name in _numbered(trials, sarsa_folders(0, settings)[1][:-1])}


def sarsa_trainings(trials, settings=None):
    """Per training with learner ``settings`` (as :func:`sarsa_evaluations`): the trials the
    server logged while the keeper learned (in order)."""
    return {k: trials[trials.series == name].sort_values(["seed", "trial"]).outcome.to_numpy()
            for k, name in _numbered(trials, sarsa_folders(0, settings)[0][:-1])}


def _numbered(trials, stem):
    """(k, series) for the series named ``stem`` + a training number k ("...-eval-"), in
    name order."""
    return [(int(name[len(stem):]), name) for name in sorted(trials.series.unique())
            if name.startswith(stem) and name[len(stem):].isdigit()]


def study2(trials, seed=0):
    """Study II on the real server (Sarsa > random): all greedy evaluation blocks of all
    trainings against the random keeper's blocks, and all trials."""
    evaluations = sarsa_evaluations(trials)
    if not evaluations:
        return {}
    sarsa = np.concatenate(list(evaluations.values()))
    random = block_successes(trials, "random")
    every = trials[trials.series.str.startswith("sarsa-eval-") | (trials.series == "random")]
    return {"all_blocks": compare_blocks(sarsa, random, "sarsa", "random", seed),
            "all_trials": compare_trials(every[every.keeper == "sarsa"].outcome,
                                         every[every.keeper == "random"].outcome, "sarsa",
                                         "random")}
