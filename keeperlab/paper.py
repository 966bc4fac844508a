"""The reproduced paper: its published numbers, our versions of its tables and claims, and the
reproduction report (``paper/README.md``).

Verdicts. A summary value (AVG of successes per experiment) is *reproduced* when ours lies
within two standard errors of the published one (published STD / sqrt(30)), i.e. the two are
statistically indistinguishable at about 95 %; otherwise *not reproduced*. A claim (strategy X
beats Y, one-sided Wilcoxon p < 0.05) is *reproduced* when our paired test finds the same
direction with p < 0.05, *partly* when the direction agrees but p >= 0.05, and *not
reproduced* when the direction is reversed.
"""

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from .stats import power, success_summary, wilcoxon_greater
from .tables import hypothesis_table, summary_table, to_markdown

ALPHA = 0.05
ROMAN = {"table4": "IV", "table5": "V", "table6": "VI", "table7": "VII", "table8": "VIII"}

# Published values (paper §VI, Tables IV-VIII): successes per experiment of 50 episodes.
PUBLISHED_SUMMARIES = {
    "table4": {"strategy": "agent2d", "AVG": 8.03, "MAX": 13, "MIN": 3, "STD": 2.31},
    "table5": {"strategy": "random", "AVG": 9.30, "MAX": 15, "MIN": 5, "STD": 2.58},
    "table7": {"strategy": "sarsa", "AVG": 18.73, "MAX": 27, "MIN": 11, "STD": 3.81},
}
PUBLISHED_TESTS = {
    "table6": {"better": "random", "worse": "agent2d", "better_mean": 9.30, "worse_mean": 8.03,
               "difference": 1.27, "p": 0.04128},
    "table8": {"better": "sarsa", "worse": "random", "better_mean": 18.73, "worse_mean": 9.30,
               "difference": 9.43, "p": 0.0001},
}
PUBLISHED_EXPERIMENTS = 30
PUBLISHED_EPISODES = 50
CAPTIONS = {
    "table4": "Success rate of base team (Agent2D goalkeeper), Study I",
    "table5": "Success rate of random decision, Study I",
    "table6": "Hypothesis test of Study I (random > base team)",
    "table7": "Success rate of the proposed approach (Sarsa), Study II",
    "table8": "Hypothesis test of Study II (proposed approach > random)",
}
CLAIMS = {
    "table6": "Study I: the Agent2D base goalkeeper is worse than a keeper choosing Move or "
              "Intercept at random",
    "table8": "Study II: the Sarsa(lambda) keeper with tile coding beats the random keeper",
}


def successes(table, strategy):
    rows = table[table.strategy == strategy].sort_values("experiment")
    if rows.empty:
        raise ValueError(f"strategy {strategy!r} is not in the table")
    return rows.successes.to_numpy()


def episodes_of(table):
    return int(table.episodes.iloc[0])


def summary_verdict(table_id, ours_avg):
    published = PUBLISHED_SUMMARIES[table_id]
    se = published["STD"] / math.sqrt(PUBLISHED_EXPERIMENTS)
    return "reproduced" if abs(ours_avg - published["AVG"]) <= 2 * se else "not reproduced"


def claim_verdict(result):
    if result.mean_difference <= 0:
        return "not reproduced"
    return "reproduced" if result.p_value < ALPHA else "partly"


def summary_tables(table):
    """Tables IV, V, VII as the paper prints them, from a study table."""
    out = {}
    for table_id, published in PUBLISHED_SUMMARIES.items():
        if published["strategy"] in set(table.strategy):
            out[table_id] = summary_table(successes(table, published["strategy"]),
                                          episodes_of(table))
    return out


def hypothesis_tables(table, seed=0):
    """Tables VI, VIII (and their WilcoxonResult), from a study table."""
    out = {}
    for table_id, t in PUBLISHED_TESTS.items():
        if {t["better"], t["worse"]} <= set(table.strategy):
            out[table_id] = hypothesis_table(successes(table, t["better"]),
                                             successes(table, t["worse"]), t["better"],
                                             t["worse"], seed=seed)
    return out


def baselines_table(table):
    """Every strategy of a study: summary of successes per experiment (beyond the paper)."""
    rows = []
    for strategy in table.strategy.unique():
        s = success_summary(successes(table, strategy), episodes_of(table))
        sub = table[table.strategy == strategy]
        rows.append({"strategy": strategy, "AVG": round(s["AVG"], 2), "STD": round(s["STD"], 2),
                     "success %": round(s["AVG%"], 2),
                     **{k: int(sub[k].sum()) for k in
                        ("GOAL", "CAPTURED_BY_DEFENSE", "OUT_OF_BOUNDS", "OUT_OF_TIME")}})
    return pd.DataFrame(rows)


@dataclass(frozen=True)
class PowerCheck:
    """A claim rerun with many paired experiments, and the power the paper's design had."""

    table_id: str
    experiments: int
    result: object  # WilcoxonResult on the high-power run
    power_at_published_effect: float
    power_at_our_effect: float


def power_checks(high_power_table, seed=0):
    """Each claim on the high-power run; the power of a 30-pair one-sided test at the
    published effect and at ours, with our paired differences' spread."""
    checks = {}
    for table_id, t in PUBLISHED_TESTS.items():
        if not {t["better"], t["worse"]} <= set(high_power_table.strategy):
            continue
        d = successes(high_power_table, t["better"]) - successes(high_power_table, t["worse"])
        result = wilcoxon_greater(successes(high_power_table, t["better"]),
                                  successes(high_power_table, t["worse"]), seed=seed)
        checks[table_id] = PowerCheck(
            table_id, int(d.size), result,
            power(d, t["difference"], n=PUBLISHED_EXPERIMENTS, seed=seed),
            power(d, float(d.mean()), n=PUBLISHED_EXPERIMENTS, seed=seed))
    return checks


def _fmt(value, digits=2):
    return f"{value:.{digits}f}"


def real_blocks(real_trials, strategy, blocks=PUBLISHED_EXPERIMENTS):
    """Successes per block of 50 trials of a strategy on the real server: the paper's design
    takes ``blocks`` blocks (for Sarsa, the same number of blocks from each training's
    evaluation in turn), ``None`` takes all."""
    from .reference.study import block_successes, sarsa_evaluations

    if strategy == "sarsa":
        evaluations = list(sarsa_evaluations(real_trials).values())
        if not evaluations:
            return None
        if blocks is None:
            return np.concatenate(evaluations)
        per = -(-blocks // len(evaluations))
        return np.concatenate([e[:per] for e in evaluations])[:blocks]
    values = block_successes(real_trials, strategy)
    return values if blocks is None else values[:blocks]


def real_claims(real_trials, seed=0):
    """Tables VI and VIII on the real server: the paper's design (30 blocks each, one-sided
    Mann-Whitney U) and every trial (one-sided Fisher exact test)."""
    from .reference.study import compare_blocks, compare_trials

    out = {}
    for table_id, t in PUBLISHED_TESTS.items():
        better, worse = real_blocks(real_trials, t["better"]), real_blocks(real_trials, t["worse"])
        if better is None or worse is None:
            continue
        design = compare_blocks(better, worse, t["better"], t["worse"], seed)

        def outcomes(strategy):
            series = [n for n in real_trials.series.unique() if n.startswith("sarsa-eval-")] \
                if strategy == "sarsa" else [strategy]
            return real_trials[real_trials.series.isin(series)].outcome

        every = compare_trials(outcomes(t["better"]), outcomes(t["worse"]), t["better"],
                               t["worse"])
        out[table_id] = (design, every)
    return out


def real_verdict(comparison):
    if comparison.difference <= 0:
        return "not reproduced"
    return "reproduced" if comparison.p_value < ALPHA else "partly"


def _summary_cell(values, episodes):
    s = success_summary(values, episodes)
    return f"{_fmt(s['AVG'])} ({_fmt(s['STD'])}) = {s['AVG%']:.2f} %", s


def report_markdown(table, high_power_table, trainings, curves=None, real_trials=None,
                    choices_path="../docs/modelling.md"):
    """The reproduction report: every published number beside the real HFO server's
    (measured by ``keeperlab reference``; ``real_trials`` is its trial table) and the
    simulator's, with a verdict on each system."""
    episodes = episodes_of(table)
    experiments = table.experiment.nunique()
    real = real_trials is not None and len(real_trials) > 0
    lines = ["# Reproduction report", "",
             "*A Baseline Approach for Goalkeeper Strategy using Sarsa with Tile Coding on the "
             "Half Field Offense Environment*, measured twice: on the **real HFO server** "
             "(LARG/HFO b8b2a1d with its rcssserver 82212ee and librcsc d222758, built from "
             "source; `HFO_HOME=... keeperlab reference run` and `... sarsa`, committed in "
             "`data/reference/`) and on **keeperlab's simulator** (`tox -e reproduce`). "
             "Generated by `notebooks/report.ipynb`; do not edit.", "",
             f"Simulator protocol: {experiments} paired experiments of {episodes} episodes; in "
             "each experiment every strategy meets the same trial start states. Real-server "
             "protocol: blocks of 50 trials, one HFO launch each (its `--seed` is the block "
             "number); the server cannot replay a trial, so blocks are independent samples "
             "and the claims are tested unpaired. Success = (captured + out of bounds + out "
             "of time) / episodes. How far the simulator is from the real server, keeper by "
             "keeper: [validation.md](validation.md).", ""]
    tests = hypothesis_tables(table)
    claims = real_claims(real_trials) if real else {}
    if tests:
        lines += ["## Verdict", ""]
        for table_id, (_, r) in tests.items():
            p = PUBLISHED_TESTS[table_id]
            text = (f"- **{CLAIMS[table_id]}** (Table {ROMAN[table_id]}; published difference "
                    f"{p['difference']:.2f} successes per 50 episodes, p = {p['p']:g}).")
            if table_id in claims:
                design, every = claims[table_id]
                text += (f" Real server: **{real_verdict(design)}** — 30 blocks each, "
                         f"difference {design.difference:.2f} (p = {design.p_value:.3g}); all "
                         f"{every.trials_better:,} + {every.trials_worse:,} trials, "
                         f"{100 * every.difference:+.1f} points [{100 * every.ci_low:.1f}, "
                         f"{100 * every.ci_high:.1f}] (p = {every.p_value:.3g}).")
            text += (f" Simulator: **{claim_verdict(r)}** — difference "
                     f"{r.mean_difference:.2f} (p = {r.p_value:.3g}).")
            lines.append(text)
        lines.append("")
    lines += ["## The paper's tables (successes per experiment of 50 episodes)", "",
              "| table | strategy | paper AVG (STD) | real server AVG (STD) | simulator AVG (STD) "
              "| paper / real / simulator MAX–MIN | real server verdict | simulator verdict |",
              "|---|---|---|---|---|---|---|---|"]
    for table_id, p in PUBLISHED_SUMMARIES.items():
        if p["strategy"] not in set(table.strategy):
            continue
        sim_cell, s = _summary_cell(successes(table, p["strategy"]), episodes)
        real_cell, real_range, real_v = "not measured", "–", "–"
        values = real_blocks(real_trials, p["strategy"]) if real else None
        if values is not None:
            real_cell, r = _summary_cell(values, PUBLISHED_EPISODES)
            real_cell += f" ({len(values)} blocks)"
            real_range = f"{r['MAX']:.0f}–{r['MIN']:.0f}"
            real_v = summary_verdict(table_id, r["AVG"])
        lines.append(
            f"| {ROMAN[table_id]} | {p['strategy']} | {_fmt(p['AVG'])} ({_fmt(p['STD'])}) = "
            f"{100 * p['AVG'] / PUBLISHED_EPISODES:.2f} % | {real_cell} | {sim_cell} | "
            f"{p['MAX']}–{p['MIN']} / {real_range} / {s['MAX']:.0f}–{s['MIN']:.0f} | {real_v} | "
            f"{summary_verdict(table_id, s['AVG'])} |")
    if real:
        lines += ["", "All real blocks of each strategy:", "",
                  "| strategy | blocks | AVG (STD) |", "|---|---|---|"]
        for strategy in ("agent2d", "random", "sarsa"):
            values = real_blocks(real_trials, strategy, blocks=None)
            if values is not None:
                lines.append(f"| {strategy} | {len(values)} | "
                             f"{_summary_cell(values, PUBLISHED_EPISODES)[0]} |")
    lines += ["", "## The paper's claims", "",
              "| table | claim | paper diff, p | real server: 30 blocks each, diff [95 % CI], "
              "p | real server: all trials, points [95 % CI], p | simulator: diff [95 % CI], p "
              "(W+, n non-zero) | real server verdict | simulator verdict |",
              "|---|---|---|---|---|---|---|---|"]
    for table_id, (_, r) in tests.items():
        p = PUBLISHED_TESTS[table_id]
        real_design, real_all, real_v = "not measured", "not measured", "–"
        if table_id in claims:
            design, every = claims[table_id]
            real_design = (f"{_fmt(design.difference)} [{_fmt(design.ci_low)}, "
                           f"{_fmt(design.ci_high)}], {design.p_value:.3g}")
            real_all = (f"{100 * every.difference:+.1f} [{100 * every.ci_low:.1f}, "
                        f"{100 * every.ci_high:.1f}], {every.p_value:.3g}")
            real_v = real_verdict(design)
        lines.append(
            f"| {ROMAN[table_id]} | {CLAIMS[table_id]} | {_fmt(p['difference'])}, {p['p']:g} | "
            f"{real_design} | {real_all} | {_fmt(r.mean_difference)} [{_fmt(r.ci_low)}, "
            f"{_fmt(r.ci_high)}], {r.p_value:.3g} ({r.statistic:g}, {r.n_nonzero}) | {real_v} "
            f"| {claim_verdict(r)} |")
    if tests:
        lines += ["", f"Simulator p-values: one-sided Wilcoxon signed-rank, "
                  f"{next(iter(tests.values()))[1].method}."]
        if claims:
            lines.append(f"Real-server p-values: {next(iter(claims.values()))[0].method}; "
                         "all trials: one-sided Fisher exact test, Newcombe interval.")
        lines.append("")
    checks = power_checks(high_power_table)
    if checks:
        n = next(iter(checks.values())).experiments
        lines += [f"## Beyond the paper: {n} paired experiments on the simulator", "",
                  "| claim | diff [95 % CI] | p | verdict | power of 30 pairs at the published "
                  "effect | at our effect |", "|---|---|---|---|---|---|"]
        for table_id, c in checks.items():
            r = c.result
            lines.append(f"| {ROMAN[table_id]} | {_fmt(r.mean_difference)} [{_fmt(r.ci_low)}, "
                         f"{_fmt(r.ci_high)}] | {r.p_value:.3g} | {claim_verdict(r)} | "
                         f"{c.power_at_published_effect:.2f} | {c.power_at_our_effect:.2f} |")
        lines += ["", "Power: the share of 2,000 simulated 30-pair studies whose one-sided test "
                  "gives p < 0.05, drawing pairs from our high-power paired differences "
                  "re-centred on the effect.", ""]
    lines += ["## All strategies on the simulator, including the trivial keepers", "",
              to_markdown(baselines_table(table))]
    if high_power_table is not None and len(high_power_table):
        lines += [f"With {high_power_table.experiment.nunique()} experiments:", "",
                  to_markdown(baselines_table(high_power_table))]
    if trainings is not None and len(trainings):
        lines += ["## Training", "",
                  f"{len(trainings)} Sarsa keepers, one per experiment; episodes to convergence "
                  f"mean {trainings.episodes.mean():.0f} (min {trainings.episodes.min()}, max "
                  f"{trainings.episodes.max()}); {int(trainings.converged.sum())} converged "
                  "(training times are in `data/trainings.json`)."]
        if curves is not None and len(curves):
            first = curves[curves.window == 0].success_rate.mean()
            last = curves.loc[curves.groupby("training").window.idxmax()].success_rate.mean()
            lines.append(f"The success rate in the first 10-episode window averaged {first:.2f} "
                         f"over the trainings, in the last one {last:.2f} (exploring with "
                         "epsilon = 0.1): with a decision every cycle and gamma = 0.9, the "
                         "reward at a trial's end reaches back only a few dozen cycles.")
        lines.append("")
    if real:
        from .reference.study import sarsa_evaluations, sarsa_trainings

        learned = sarsa_trainings(real_trials)
        evaluated = sarsa_evaluations(real_trials)
        if learned:
            lines += ["On the real server, keeperlab's learner (the same kernels, fed HFO's "
                      "features; `keeperlab reference sarsa`) trained "
                      f"{len(learned)} keepers to the same convergence rule:", "",
                      "| training | episodes | success while learning | greedy evaluation: "
                      "blocks, success % |", "|---|---|---|---|"]
            for k, outcomes in learned.items():
                ev = evaluated.get(k)
                ev_cell = (f"{len(ev)}, {100 * ev.sum() / (PUBLISHED_EPISODES * len(ev)):.2f} %"
                           if ev is not None else "–")
                lines.append(f"| {k} | {len(outcomes)} | "
                             f"{100 * float((outcomes != 'GOAL').mean()):.1f} % | {ev_cell} |")
            lines.append("")
    lines += ["## Figures", ""]
    for stem, caption in FIGURES.items():
        lines += [f"*{caption}* ([PDF](figures/{stem}.pdf))", "",
                  f"![{caption}](figures/{stem}.png)", ""]
    lines += ["Episodes, animated: [a goal](figures/episode-goal.gif), "
              "[a save](figures/episode-save.gif)"]
    lines += ["", "## Choices where the paper is silent", "",
              "- Sarsa(lambda): lambda = 0.9 and epsilon = 0.1 (the HFO Sarsa work the paper "
              "cites), replacing traces, alpha divided by the active features, a decision "
              "every cycle, the greedy policy with learning off during evaluation.",
              "- Tile offsets: the four tiles of width 0.7 spread evenly over [-1, 1] "
              "(starts -1, -0.567, -0.133, 0.3); each variable tiled on its own (24 features "
              "per action).",
              "- Convergence: the cumulative mean of the 10-episode success rates moves by "
              "less than 0.002 for 20 consecutive windows, after at least 200 episodes "
              "(at most 5,000).",
              "- One keeper trained per experiment (captures the learner's variance); the "
              "high-power reruns cycle through those keepers.",
              "- STD is the sample standard deviation (ddof 1).", "",
              "## What differs between HFO and this simulator", "",
              "Measured keeper by keeper in [validation.md](validation.md); the model and "
              f"every choice where the sources are silent in [{choices_path}]({choices_path}).",
              ""]
    return "\n".join(lines)


FIGURES = {
    "fig2-trial-snapshot": "Fig. 2: a trial on the half field",
    "fig4-tile-coding": "Fig. 4: tile coding of p and q",
    "fig5-state-variables": "Fig. 5: the six state variables",
    "fig6-normalisation": "Fig. 6: normalisation of the state variables",
    "fig7-paper-tiles": "Fig. 7: four overlapping tiles of width 0.7",
    "fig9-goalie-flowchart": "Fig. 9: the goalkeeper flowchart with decision counts",
    "fig10-study1-boxplot": "Fig. 10: Study I box plot",
    "fig11-training-curve": "Fig. 11: training curve",
    "fig12-study2-boxplot": "Fig. 12: Study II box plot",
}


def load_frame(path):
    path = Path(path)
    if not path.exists():
        raise ValueError(f"{path} does not exist: run the experiments notebook first")
    return pd.read_csv(path)

