"""Which reading of the paper's Sarsa keeper reaches its 37 %? An ablation of the choices the
paper leaves unstated (the issue "An ablation of its unstated choices").

    settings = AblationSettings()                       # 30 trainings x (30 x 50) per point
    result = run_ablation(settings, store="data/sweeps/ablation", executor=None)
    result.summary                                      # one row per reading, with CIs and tests

The reading of the reproduction report is the baseline (:data:`BASELINE`: ``SarsaParams()``,
evenly spread offsets, greedy scoring with learning off). Each factor changes one choice of
it (:data:`FACTORS`); then the best settings of the factors that raised the success rate the
most are combined (:func:`combinations`), with the settings of HFO's own example defense agent
(:data:`HFO_DEFENSE_AGENT`). Controls: the random keeper holding each random choice for the
same intervals (so that the gain from learning is told apart from the gain from holding an
action), the random keeper of the paper (a choice every cycle), always Move, always Intercept.

Every point runs on the sweep machinery (:mod:`keeperlab.sweep`): experiment i of every point
trains keeper i on ``training_seed(master_seed, i)`` and scores it on the episodes of
``evaluation_seed(master_seed, i)``, the seeds of :mod:`keeperlab.experiments`, so points are
compared on common random numbers (and the baseline is the study's Sarsa keeper). Each finished
experiment is kept in the resumable store, keyed by what the code decides
(:func:`decision_fingerprint`): a change that leaves every decision as it was (speed work, a
refactor) keeps the store; one that changes any decision of the probe recomputes it all.

A reading is *consistent* with the published success when its mean successes per 50 episodes
lie within two standard errors of the published 18.73 (:func:`keeperlab.paper.summary_verdict`,
the report's rule); the Study II claim (Sarsa beats random) is judged as in the report
(:func:`keeperlab.paper.claim_verdict`).
"""

import hashlib
import itertools
import json
import math
from dataclasses import asdict, dataclass, replace
from pathlib import Path

import numpy as np
import pandas as pd
from scipy import stats

from .checks import check_int
from .convergence import Convergence
from .experiments import SARSA
from .paper import PUBLISHED_EXPERIMENTS, PUBLISHED_SUMMARIES, claim_verdict, real_verdict, summary_verdict
from .stats import wilcoxon_greater
from .store import write_text, write_with_provenance
from .sweep import (
    LEARNER_AXES,
    Point,
    ResultStore,
    Sweep,
    check_settings,
    run_point,
    run_sweep,
)
from .tables import to_markdown

PUBLISHED = PUBLISHED_SUMMARIES["table7"]  # successes per experiment of 50 episodes
PUBLISHED_RATE = PUBLISHED["AVG"] / 50  # 37.46 % (the paper's text: 37.47 %)
PUBLISHED_BAND = 2 * PUBLISHED["STD"] / math.sqrt(PUBLISHED_EXPERIMENTS) / 50  # +-2 SE, rate
CYCLE_COST = 0.001  # reward per cycle: a 100-cycle trial costs a tenth of a save
HFO_DEFENSE_AGENT = {  # LARG/HFO example/sarsa_defense/high_level_sarsa_defense_agent.cpp
    "decision_interval": 11,  # an action, then --step (10) more cycles of it
    "lam": 0.9375, "epsilon": 0.01, "reward": "hfo_defense",
}
INTERVALS = (1, 2, 3, 5, 10, 20)
HELD_INTERVALS = tuple(sorted(INTERVALS + (HFO_DEFENSE_AGENT["decision_interval"],)))
BASELINE = {}  # SarsaParams() and the coder of TileCoder.paper(): the report's reading


@dataclass(frozen=True)
class Reading:
    """One point of the ablation: a factor, a label, the series and x it is drawn at in the
    factor's figure, and the strategy and settings that make it."""

    factor: str
    label: str
    series: str
    x: object
    strategy: str = SARSA
    settings: tuple = ()  # sorted (axis, value) pairs, as in sweep.Point

    @property
    def name(self):
        return f"{self.factor}: {self.label}"


def reading(factor, label, series="Sarsa", x=None, strategy=SARSA, **settings):
    check_settings(strategy, settings)
    return Reading(factor, label, series, label if x is None else x, strategy,
                   tuple(sorted(settings.items())))


def _one_factor(factor, axis, values, label=str):
    return [reading(factor, label(v), x=label(v), **{axis: v}) for v in values]


def factor_readings():
    """The one-factor readings, the baseline first, then factor by factor."""
    readings = [reading("baseline", "the report's reading")]
    for k in INTERVALS[1:]:
        for discount in ("decision", "cycle"):
            readings.append(reading("decision interval", f"{k} cycles, gamma per {discount}",
                                    f"Sarsa, gamma per {discount}", k, decision_interval=k,
                                    discount=discount))
    readings += _one_factor("lambda", "lam", (0.0, 0.5, 0.95))
    readings += _one_factor("epsilon", "epsilon", (0.0, 0.01, 0.05, 0.2))
    readings += _one_factor("gamma", "gamma", (0.99, 1.0))
    readings += _one_factor("alpha", "alpha", (0.01, 0.05, 0.2))
    readings += [reading("traces", "accumulating", traces="accumulating"),
                 reading("traces", "Watkins cut", trace_cut="watkins"),
                 reading("representation", "joint table", representation="table"),
                 reading("representation", "random offsets", offsets="random"),
                 reading("representation", "tiles3 offsets", offsets="tiles3"),
                 reading("representation", "bias feature", bias=True),
                 reading("reward", f"cost {CYCLE_COST} per cycle", cycle_cost=CYCLE_COST),
                 reading("reward", "HFO defense reward", reward="hfo_defense"),
                 reading("scoring", "epsilon-greedy, learning off", scoring="epsilon"),
                 reading("scoring", "still learning", scoring="learning")]
    return readings


def control_readings():
    """The keepers that do not learn: random holding its choice, random, Move, Intercept."""
    held = [reading("control", f"random held {k} cycles", "random, held", k, "random",
                    decision_interval=k) for k in HELD_INTERVALS]
    return held + [reading("control", "random (a choice every cycle)", "random", 1, "random"),
                   reading("control", "always Move", "move", 1, "move"),
                   reading("control", "always Intercept", "intercept", 1, "intercept")]


# the baseline's value of each factor, where its figure draws it
BASELINE_VALUES = {"decision interval": 1, "lambda": 0.9, "epsilon": 0.1, "gamma": 0.9,
                   "alpha": 0.1, "traces": "replacing, kept",
                   "representation": "each variable alone, even offsets",
                   "reward": "+1 / -1 only", "scoring": "greedy, learning off"}
COMBINABLE = tuple(BASELINE_VALUES)  # the factors, in the report's order


def combinations(summary, n_factors=3):
    """The promising combinations: the best setting (highest mean success) of each factor that
    beat the baseline, for the ``n_factors`` factors that gained the most, combined in pairs
    and all together; and HFO's example defense agent's settings (:data:`HFO_DEFENSE_AGENT`)
    with the paper's gamma and alpha."""
    base = summary.loc[summary.factor == "baseline", "success_rate"].iloc[0]
    best = []
    for factor in COMBINABLE:
        rows = summary[summary.factor == factor]
        if rows.empty:
            continue
        top = rows.loc[rows.success_rate.idxmax()]
        if top.success_rate > base:
            best.append((top.success_rate - base, factor, f"{factor} {top['label']}",
                         top["settings"]))
    best = sorted(best, key=lambda b: (-b[0], b[1]))[:n_factors]
    readings = []
    for size in range(2, len(best) + 1):
        for group in itertools.combinations(best, size):
            settings = {}
            for _, _, _, s in group:
                settings.update(dict(s))
            label = " + ".join(g[2] for g in group)
            readings.append(reading("combination", label, x=label, **settings))
    label = "HFO's sarsa_defense agent (interval 11, lambda 0.9375, epsilon 0.01, its reward)"
    readings.append(reading("combination", label, x=label, **HFO_DEFENSE_AGENT))
    return readings


@dataclass(frozen=True)
class AblationSettings:
    """The size of the ablation: ``experiments`` trainings per reading, each scored on
    ``episodes`` episodes, on seeds derived from ``master_seed`` (the study's 2021); the
    convergence rule's bounds; how many factors :func:`combinations` combines."""

    experiments: int = 30
    episodes: int = 50
    master_seed: int = 2021
    max_episodes: int = 5000
    min_episodes: int = 200
    combined_factors: int = 3

    def __post_init__(self):
        for name in ("experiments", "episodes", "max_episodes", "min_episodes",
                     "combined_factors"):
            check_int(name, getattr(self, name), 1)
        check_int("master_seed", self.master_seed, 0)

    @property
    def sweep(self):
        return Sweep(episodes=self.episodes, master_seed=self.master_seed,
                     convergence=Convergence(max_episodes=self.max_episodes,
                                             min_episodes=self.min_episodes))


SMOKE = AblationSettings(experiments=3, episodes=5, max_episodes=40, min_episodes=20)
# the probe of decision_fingerprint: every first-round reading trained and scored small
PROBE = AblationSettings(experiments=1, episodes=20, max_episodes=40, min_episodes=20)


def decision_fingerprint(readings=None):
    """What the code decides, as a digest: the rows of every reading in ``readings`` (default
    the first round, :func:`factor_readings` and :func:`control_readings`) trained and scored
    at :data:`PROBE`'s size (about 2,500 episodes, every learner setting and control). The
    store's keys carry it instead of the source fingerprint of :mod:`keeperlab.sweep`, so
    that code changes that change no decision keep the finished experiments. A change that
    alters decisions only outside the probe's episodes goes unseen: delete the store to
    recompute."""
    readings = readings if readings is not None else factor_readings() + control_readings()
    rows = [run_point(PROBE.sweep, point) for point in _points(readings, PROBE.experiments)]
    text = json.dumps(rows, sort_keys=True, default=float)
    return "decisions:" + hashlib.sha256(text.encode()).hexdigest()[:16]


@dataclass(frozen=True)
class AblationResult:
    """``rows``: one row per reading and experiment; ``summary``: one row per reading."""

    settings: AblationSettings
    rows: pd.DataFrame
    summary: pd.DataFrame
    computed: int
    reused: int


def _points(readings, experiments):
    return [Point(r.strategy, i, r.settings) for r in readings for i in range(experiments)]


def _run(readings, settings, sweep, store, executor, progress):
    points = _points(readings, settings.experiments)
    result = run_sweep(points, sweep, store, executor, progress)
    names = [r.name for r in readings for _ in range(settings.experiments)]
    return result.table.assign(reading=names), result.computed, result.reused, points


def run_ablation(settings=AblationSettings(), store=None, executor=None, progress=False):
    """Run every reading (reusing the finished experiments in ``store``), then the
    combinations its one-factor results call for; prunes the store of other code's or other
    readings' files. Returns an :class:`AblationResult`."""
    if not isinstance(settings, AblationSettings):
        raise ValueError(f"settings must be an AblationSettings, got {type(settings).__name__}")
    store = ResultStore(store) if store is not None and not isinstance(store, ResultStore) \
        else store
    first = factor_readings() + control_readings()
    sweep = settings.sweep if store is None else replace(settings.sweep,
                                                         code=decision_fingerprint(first))
    rows, computed, reused, points = _run(first, settings, sweep, store, executor, progress)
    combined = combinations(summarise(rows, first), settings.combined_factors)
    more, computed_more, reused_more, points_more = _run(combined, settings, sweep, store,
                                                         executor, progress)
    readings = first + combined
    rows = pd.concat([rows, more], ignore_index=True)
    if store is not None:
        store.prune([sweep.key(p) for p in points + points_more])
    return AblationResult(settings, rows, summarise(rows, readings), computed + computed_more,
                          reused + reused_more)


def mean_ci(rates, confidence=0.95):
    """Mean of per-experiment success rates and its t interval."""
    rates = np.asarray(rates, dtype=float)
    mean = float(rates.mean())
    if rates.size < 2 or np.ptp(rates) == 0:
        return mean, mean, mean
    half = stats.t.ppf(0.5 + confidence / 2, rates.size - 1) * rates.std(ddof=1) / math.sqrt(
        rates.size)
    return mean, mean - half, mean + half


def _successes(rows, name):
    return rows[rows.reading == name].sort_values("seed").successes.to_numpy()


def summarise(rows, readings):
    """One row per reading: success rate and its 95 % CI over the experiments, whether it is
    consistent with the published rate, the Study II test against the paper's random keeper
    and against the random keeper holding its choice for the same interval, training episodes
    to convergence, and the Move share of the scored decisions."""
    random = _successes(rows, "control: random (a choice every cycle)")
    out = []
    for r in readings:
        mine = rows[rows.reading == r.name].sort_values("seed")
        episodes = int(mine.episodes.iloc[0])
        mean, low, high = mean_ci(mine.success_rate)
        per_50 = mean * 50  # successes per 50 episodes, the paper's unit
        row = {"factor": r.factor, "label": r.label, "series": r.series, "x": r.x,
               "strategy": r.strategy, "settings": r.settings, "reading": r.name,
               "experiments": len(mine), "episodes": episodes, "success_rate": mean,
               "ci_low": low, "ci_high": high,
               "consistent": summary_verdict("table7", per_50) == "reproduced"}
        if r.strategy == SARSA:
            test = wilcoxon_greater(mine.successes.to_numpy(), random)
            interval = dict(r.settings).get("decision_interval", 1)
            held = wilcoxon_greater(mine.successes.to_numpy(),
                                    _successes(rows, f"control: random held {interval} cycles"))
            row.update({"vs_random": test.mean_difference, "vs_random_p": test.p_value,
                        "study2_claim": claim_verdict(test),
                        "vs_held_random": held.mean_difference, "vs_held_random_p": held.p_value,
                        "learning_gain": claim_verdict(held),
                        "training_episodes": float(mine.training_episodes.mean()),
                        "converged": int(mine.converged.sum())})
        if "move_share" in mine and mine.move_share.notna().all():
            row["move_share"] = float(mine.move_share.mean())
        out.append(row)
    return pd.DataFrame(out)


def real_server_points(summary):
    """The three readings most worth confirming on the real HFO server: the baseline, the
    other Sarsa reading closest to the published rate, and the best of the rest. Each as
    (reading, settings)."""
    sarsa = summary[summary.strategy == SARSA]
    base = sarsa[sarsa.factor == "baseline"].iloc[0]
    others = sarsa[sarsa.reading != base.reading]
    closest = others.iloc[int(np.argmin(np.abs(others.success_rate.to_numpy() - PUBLISHED_RATE)))]
    rest = others[others.reading != closest.reading]
    best = rest.loc[rest.success_rate.idxmax()]
    return [(r.reading, dict(r.settings)) for r in (base, closest, best)]


def real_server(summary, trials, seed=0):
    """The real HFO server's results for every Sarsa reading of ``summary`` it has
    trainings of in ``trials`` (the reference data, :func:`keeperlab.reference.data.trials`):
    reading -> trainings, training episodes (mean), greedy evaluation blocks, success rate,
    and the Study II test against the server's random keeper (one-sided Mann-Whitney U of
    successes per block, as the reproduction report's real-server column)."""
    from .reference import study as real
    from .reference.series import held_random_series

    out = {}
    random = real.block_successes(trials, "random")
    sarsa = summary[summary.strategy == SARSA]
    for name, settings in zip(sarsa.reading, sarsa.settings, strict=True):
        settings = dict(settings)
        if not set(settings) <= set(LEARNER_AXES):
            continue  # the server's learner: SarsaParams only, even tiles, greedy scoring
        evaluations = real.sarsa_evaluations(trials, settings)
        if not evaluations:
            continue
        trainings = real.sarsa_trainings(trials, settings)
        episodes = (float(np.mean([t.size for t in trainings.values()])) if trainings
                    else float("nan"))
        out[name] = _real_result(np.concatenate(list(evaluations.values())), random, SARSA,
                                 seed, len(evaluations), episodes)
    held = summary[(summary.strategy == "random") & (summary.factor == "control")]
    for name, settings in zip(held.reading, held.settings, strict=True):
        settings = dict(settings)
        series = held_random_series(settings.get("decision_interval", 0))
        if set(settings) != {"decision_interval"} or series not in set(trials.series):
            continue
        out[name] = _real_result(real.block_successes(trials, "sarsa", series=series), random,
                                 "random held", seed, 0, float("nan"))
    return out


def _real_result(blocks, random, keeper, seed, trainings, training_episodes):
    """One reading on the real server from its successes per block of 50: its rate, whether
    it is consistent with the published one, its test against the server's random keeper."""
    from .reference import study as real

    test = real.compare_blocks(blocks, random, keeper, "random", seed)
    return {"trainings": trainings, "training_episodes": training_episodes,
            "blocks": int(blocks.size), "success_rate": float(blocks.mean() / 50),
            "consistent": summary_verdict("table7", float(blocks.mean())) == "reproduced",
            "vs_random": test.difference, "vs_random_p": test.p_value,
            "study2_claim": real_verdict(test)}


def real_server_answer(summary, real):
    """One paragraph: what the real server says of the readings it has played, and how far
    the simulator's rates are from its."""
    if not real:
        return "No reading has been played on the real HFO server yet."
    played = "; ".join(f"*{name}* {_pct(r['success_rate'])} %" for name, r in real.items())
    agree = _consistent_on_server(real)
    verdict = ("consistent with the published number: " + agree if agree
               else "none is consistent with the published number")
    rates = summary.set_index("reading").success_rate
    gaps = [100 * (rates[name] - r["success_rate"]) for name, r in real.items()]
    return (f"On the real HFO server (keeperlab's learner driving it; *The real server* below): "
            f"{played}; {verdict}. The simulator's rates minus the server's: "
            f"{min(gaps):+.1f} to {max(gaps):+.1f} points.")


def _consistent_on_server(real, with_rates=False):
    """The readings the server finds consistent with the published rate, as a phrase ("" if
    none); ``with_rates`` adds each one's rate and the verb ("is" / "are")."""
    names = [(name, r) for name, r in real.items() if r["consistent"]]
    if not names:
        return ""
    if not with_rates:
        return "; ".join(f"*{name}*" for name, _ in names)
    return ("; ".join(f"*{name}* ({_pct(r['success_rate'])} %)" for name, r in names)
            + (" is" if len(names) == 1 else " are"))


def real_server_table(summary, real):
    """The readings measured on the real server beside the simulator's, a row each."""
    rows = []
    for name in summary.reading:
        if name not in real:
            continue
        mine, theirs = summary[summary.reading == name].iloc[0], real[name]
        rows.append({"reading": name,
                     "simulator success % [95 % CI]": _rate_cell(mine),
                     "real server success %": _pct(theirs["success_rate"]),
                     "real: consistent with 37.46 %": "yes" if theirs["consistent"] else "no",
                     "real trainings (mean episodes)": (
                         f"{theirs['trainings']} ({theirs['training_episodes']:.0f})"
                         if theirs["trainings"] else "none (does not learn)"),
                     "real: Sarsa > random (diff per 50, p)": _test_cell(
                         theirs["vs_random"], theirs["vs_random_p"], theirs["study2_claim"])})
    return pd.DataFrame(rows)


def figure_stem(factor):
    return "ablation-" + factor.replace(" ", "-")


def _pct(x):
    return f"{100 * x:.1f}"


def _rate_cell(row):
    return f"{_pct(row.success_rate)} [{_pct(row.ci_low)}, {_pct(row.ci_high)}]"


def _test_cell(difference, p, verdict):
    return f"{difference:+.2f}, p = {p:.2g}: {verdict}"


def closing_table(summary, real=None):
    """Every reading: success [95 % CI], consistency with the published rate, the Study II
    claim against the paper's random keeper and against random holding for the same interval,
    training, Move share, and the real server's success where ``real`` (reading -> rate) has
    it."""
    real = real or {}
    out = []
    for row in summary.itertuples():
        sarsa = row.strategy == SARSA
        out.append({
            "reading": row.reading,
            "success % [95 % CI]": _rate_cell(row),
            "consistent with 37.46 %": "yes" if row.consistent else "no",
            "Study II: Sarsa > random (diff per 50, p)": _test_cell(
                row.vs_random, row.vs_random_p, row.study2_claim) if sarsa else "",
            "learning beyond holding: Sarsa > random held as long": _test_cell(
                row.vs_held_random, row.vs_held_random_p, row.learning_gain) if sarsa else "",
            "training episodes (converged)": f"{row.training_episodes:.0f} "
                                             f"({int(row.converged)}/{row.experiments})"
                                             if sarsa else "",
            "Move share %": _pct(row.move_share) if not math.isnan(
                getattr(row, "move_share", float("nan"))) else "",
            "real server %": _pct(real[row.reading]) if row.reading in real else "",
        })
    return pd.DataFrame(out)


def _same_as_baseline(rows, summary):
    """The Sarsa readings whose every experiment ended as the baseline's did."""
    base = rows[rows.reading == summary.reading.iloc[0]].sort_values("seed")
    same = []
    for r in summary[(summary.strategy == SARSA) & (summary.factor != "baseline")].itertuples():
        mine = rows[rows.reading == r.reading].sort_values("seed")
        if (mine.successes.to_numpy() == base.successes.to_numpy()).all() and (
                mine.training_episodes.to_numpy() == base.training_episodes.to_numpy()).all():
            same.append(r.reading)
    return same


def _list(frame):
    return "; ".join(f"*{r.reading}* ({_rate_cell(r)} %)" for r in frame.itertuples())


def answer(summary, rows=None):
    """The report's answer: which Sarsa readings reach the published rate, whether learning
    beats holding an action under them, which keepers reach it without learning, and (given
    the ``rows``) which readings played exactly as the baseline."""
    sarsa = summary[summary.strategy == SARSA]
    base = sarsa[sarsa.factor == "baseline"].iloc[0]
    consistent = sarsa[sarsa.consistent]
    best = sarsa.loc[sarsa.success_rate.idxmax()]
    text = (f"The report's reading reaches {_rate_cell(base)} % against the published "
            f"{100 * PUBLISHED_RATE:.2f} % (+-2 SE: {_pct(PUBLISHED_RATE - PUBLISHED_BAND)}-"
            f"{_pct(PUBLISHED_RATE + PUBLISHED_BAND)} %). ")
    if consistent.empty:
        closest = sarsa.iloc[int(np.argmin(np.abs(sarsa.success_rate.to_numpy()
                                                  - PUBLISHED_RATE)))]
        text += (f"**No reading of the {len(sarsa)} tried reaches it**; the closest is "
                 f"*{closest.reading}*, {_rate_cell(closest)} %. ")
    else:
        text += (f"**{len(consistent)} of the {len(sarsa)} readings tried are consistent with "
                 f"the published number**: {_list(consistent)}. Against the random keeper "
                 "holding its choice as long: " + "; ".join(
                     f"*{r.reading}* {_test_cell(r.vs_held_random, r.vs_held_random_p, r.learning_gain)}"
                     for r in consistent.itertuples()) + ". ")
    text += f"The highest is *{best.reading}*, {_rate_cell(best)} %. "
    controls = summary[summary.factor == "control"]
    if controls.consistent.any():
        text += f"Without learning, {_list(controls[controls.consistent])} reach it too. "
    top = controls.loc[controls.success_rate.idxmax()]
    text += f"The best keeper that does not learn is *{top.reading}*, {_rate_cell(top)} %."
    same = _same_as_baseline(rows, summary) if rows is not None else []
    if same:
        text += (" Identical to the baseline in every experiment (the setting never came into "
                 "play): " + "; ".join(f"*{name}*" for name in same) + ".")
    return text


def report_markdown(result, real=None, seconds=None):
    """``paper/ablation.md``: the answer, a figure and a table per factor, the controls, the
    combinations, the closing table and the choices made where the paper is silent."""
    s, summary = result.settings, result.summary
    real = real or {}
    rates = {name: r["success_rate"] for name, r in real.items()}
    lines = ["# Which reading of the paper's Sarsa keeper reaches 37 %?", "",
             "An ablation of the choices the paper leaves unstated, on keeperlab's simulator. "
             "Generated by `notebooks/ablation.ipynb` (`keeperlab.ablation`); do not edit.", "",
             "## Answer", "", answer(summary, result.rows), "", real_server_answer(summary, real), "",
             "## Design", "",
             f"Every reading is {s.experiments} trainings, each to the convergence rule of the "
             f"study (at least {s.min_episodes}, at most {s.max_episodes} episodes) and scored on "
             f"{s.episodes} episodes: keeper i is trained on `training_seed({s.master_seed}, i)` "
             f"and scored on the episodes of `evaluation_seed({s.master_seed}, i)`, the seeds of "
             "the study, so every reading meets the same start states and noise (common random "
             "numbers) and the baseline is the study's Sarsa keeper (Table VII). The baseline "
             "is the report's reading: a decision every cycle, gamma 0.9, lambda 0.9, epsilon "
             "0.1, alpha 0.1 divided by the active features, replacing traces kept on "
             "exploratory actions, each variable tiled alone with four evenly spread tilings "
             "of one tile of width 0.7, no bias feature, +1 for a save and -1 for a goal, "
             "scored greedily with learning off. Each factor changes one choice; the "
             "combinations join the best settings of the factors that gained most.", "",
             "A reading is *consistent* with the paper when its mean successes per 50 episodes "
             "lie within two standard errors of the published 18.73 (3.81 / sqrt(30)), the "
             "report's rule. The Study II claim (Sarsa beats random) is the report's "
             "one-sided exact signed-rank test against the paper's random keeper (a choice "
             "every cycle) on the same episodes: *reproduced* at p < 0.05, *partly* when only "
             "the direction agrees. The same test against the random keeper holding each "
             "choice as long as the reading does separates learning from holding. CIs are t "
             "intervals over the experiments' success rates.", ""]
    if seconds is not None:
        lines += [f"This build computed {result.computed} experiments and reused "
                  f"{result.reused} from the store in {seconds:.0f} s.", ""]
    lines += ["## Factors", ""]
    for factor in COMBINABLE:
        rows = summary[summary.factor == factor]
        lines += [f"### {factor}", "", f"![{factor}](figures/{figure_stem(factor)}.png)", "",
                  to_markdown(closing_table(rows).iloc[:, :7]), ""]
    lines += ["## Controls", "",
              "Keepers that do not learn, on the same episodes; the random keeper holding its "
              "choice is drawn in the decision interval's figure.", "",
              to_markdown(closing_table(summary[summary.factor == "control"]).iloc[
                  :, [0, 1, 2, 6]]), "",
              "## Combinations", "",
              to_markdown(closing_table(summary[summary.factor == "combination"]).iloc[:, :7]),
              "", "## Closing table", "",
              "Which readings are consistent with the published number, and which of the "
              "paper's claims survive under each (Study I, the Agent2D keeper against random, "
              "does not depend on the learner's reading: see the reproduction report).", "",
              to_markdown(closing_table(summary[summary.strategy == SARSA], rates)), "",
              "## The real server", ""]
    points = real_server_points(summary)
    missing = [name for name, _ in points if name not in real]
    lines += ["The three readings most worth confirming on the real HFO server (the baseline, "
              "the reading closest to the published rate, the best of the rest): "
              + "; ".join(f"*{name}* (`{settings}`)" for name, settings in points) + ". "
              "On the server keeperlab's own learner (`keeperlab.reference.agent`, the "
              "simulator's decision and update kernels) trains to the same convergence rule "
              "in launches of 100 trials (`keeperlab reference sarsa --settings ...`) and is "
              "then scored greedily on 30 blocks of 50 trials; each training is one keeper, "
              "so a point's real-server rate pools its trainings' blocks. Study II there is "
              "the reproduction report's real-server test: one-sided Mann-Whitney U of "
              "successes per block against the server's random keeper. The random keeper "
              "holding its choice as long is played there by the same agent with a keeper "
              "that does not learn, epsilon 1 (`keeperlab reference held --interval k`).", ""]
    if real:
        agree = _consistent_on_server(real, with_rates=True)
        lines += [to_markdown(real_server_table(summary, real)), "",
                  f"On the real server {agree} consistent with the published number." if agree
                  else "On the real server no reading measured is consistent with the "
                       "published number.", ""]
    if missing:
        lines += ["**Pending**: " + "; ".join(f"*{name}*" for name in missing)
                  + " (`keeperlab ablation --real-server-points` prints their settings).", ""]
    lines += ["## Choices where the paper and the issue are silent", "",
              "- A decision held k cycles ends early when the trial ends; with gamma per cycle "
              "it discounts the next value by gamma^k and traces by gamma^k lambda, and sums "
              "its cycles' rewards discounted by gamma^j.",
              "- The Watkins cut clears the traces after the update when the next action is "
              "not greedy (its value below the other's).",
              "- Random offsets are uniform over the free span (2 - 0.7) per variable and "
              "tiling, drawn anew for each training (`offsets_seed`); tiles3 offsets displace "
              "tiling t of variable v by ((2v + 1) t mod 4) / 4 of that span.",
              "- The bias feature is one more weight per action, active in every state "
              "(alpha is divided by the active features, the bias included).",
              f"- The per-cycle cost is {CYCLE_COST} per cycle played; HFO's defense reward is "
              "that of LARG/HFO's example defense agent (-1 goal, +1 captured or out of "
              "bounds, 0 out of time).",
              "- 'While still learning' scores the trained keeper on the experiment's "
              "episodes epsilon-greedily with learning on (the paper's 30 x 50 episodes as a "
              "continuation of training), so it shares the other readings' episodes.",
              "- The combinations take, for the factors whose best setting beat the baseline "
              f"by the most ({s.combined_factors} at most), that setting, in pairs and all "
              "together; HFO's example defense agent adds its interval (an action, then "
              "--step 10 more cycles), lambda 0.9375, epsilon 0.01 and reward, with the "
              "paper's gamma and alpha.", ""]
    return "\n".join(lines)


def write_outputs(result, output_dir, seconds, real=None):
    """``data/ablation.csv`` (one row per reading, with provenance), a figure per factor in
    ``paper/figures/`` and ``paper/ablation.md`` under ``output_dir``; returns the paths."""
    from .figures import ablation_factor, save_figure

    out = Path(output_dir)
    table = result.summary.assign(settings=result.summary.settings.map(
        lambda pairs: json.dumps(dict(pairs))))
    written = [write_with_provenance(out / "data" / "ablation.csv", table,
                                     asdict(result.settings), seconds,
                                     computed=result.computed, reused=result.reused)]
    for factor in COMBINABLE:
        written += save_figure(ablation_factor(result.summary, factor, BASELINE_VALUES[factor],
                                               PUBLISHED_RATE, PUBLISHED_BAND),
                               out / "paper" / "figures", figure_stem(factor))
    written.append(write_text(out / "paper" / "ablation.md",
                              report_markdown(result, real, seconds)))
    return written
