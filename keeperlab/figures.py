"""The paper's figures, drawn from study data and from the code itself (so that explanatory
figures cannot drift from what the simulator does). Every function returns a matplotlib
Figure; :func:`save_figure` writes it byte-stably as PNG and PDF.

The figures are made outside pyplot, each with its own Agg canvas: drawing one chooses no
backend and leaves nothing in pyplot's list of open figures, whatever the process uses. A
notebook displays a returned Figure with IPython's matplotlib integration (``%matplotlib
inline``, as the notebooks in ``notebooks/`` start).
"""

import textwrap
from pathlib import Path

import numpy as np
import pandas as pd
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.patches import FancyBboxPatch, Rectangle

from . import constants as C
from .kernels import goalie as G
from .kernels.observation import VARIABLE_NAMES, X_HIGH, X_LOW, Y_HALF
from .tilecoding import TileCoder

STRATEGY_LABELS = {"agent2d": "Base team (Agent2D)", "random": "Random decision",
                   "sarsa": "Proposed approach (Sarsa)", "move": "Always Move",
                   "intercept": "Always Intercept"}
COLOURS = {"ball": "#222222", "keeper": "#2ca02c", "attacker": "#1f77b4"}


def save_figure(figure, folder, stem):
    """``stem``.png and ``stem``.pdf in ``folder`` without timestamps; returns the paths."""
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    png = folder / f"{stem}.png"
    pdf = folder / f"{stem}.pdf"
    figure.savefig(png, dpi=150, metadata={"Software": None})
    figure.savefig(pdf, metadata={"CreationDate": None, "Producer": None, "Creator": None})
    return [png, pdf]


def new_figure(figsize, dpi=None, **subplots):
    """A Figure of ``figsize`` (inches) on its own Agg canvas, outside pyplot, and its axes
    (``Figure.subplots(**subplots)``)."""
    figure = Figure(figsize=figsize, dpi=dpi)
    FigureCanvasAgg(figure)
    return figure, figure.subplots(**subplots)


def success_boxplot(table, strategies, title):
    """Figs 10 and 12: successes per experiment of each strategy, box plot and points."""
    import seaborn as sns  # here, not at the top: importing it takes about a second

    data = table[table.strategy.isin(strategies)].copy()
    data["strategy"] = pd.Categorical(data.strategy.map(STRATEGY_LABELS),
                                      [STRATEGY_LABELS[s] for s in strategies])
    figure, ax = new_figure(figsize=(max(6.0, 1.8 * len(strategies)), 4))  # labels side by side
    sns.boxplot(data=data, x="strategy", y="successes", ax=ax, color="#dddddd", width=0.5,
                fliersize=0)
    sns.swarmplot(data=data, x="strategy", y="successes", ax=ax, size=3.5, color="#444444")
    episodes = int(data.episodes.iloc[0])
    ax.set_xlabel("")
    ax.set_ylabel(f"successes per experiment of {episodes} episodes")
    ax.set_title(title)
    figure.tight_layout()
    return figure


def training_curve(curves, min_trainings=5):
    """Fig 11: success rate of each 10-episode window during training, mean over the
    trainings with the 10-90 % band; trainings that already stopped drop out, and windows
    that fewer than ``min_trainings`` (or, with fewer trainings, all of them) reached are not
    drawn."""
    grouped = curves.groupby("episodes").success_rate
    summary = pd.DataFrame({"mean": grouped.mean(), "low": grouped.quantile(0.1),
                            "high": grouped.quantile(0.9), "n": grouped.size()}).reset_index()
    summary = summary[summary.n >= min(min_trainings, curves.training.nunique())]
    figure, ax = new_figure(figsize=(7, 4))
    ax.fill_between(summary.episodes, summary.low, summary.high, color="#1f77b4", alpha=0.25,
                    linewidth=0, label="10-90 % of trainings")
    ax.plot(summary.episodes, summary["mean"], color="#1f77b4", label="mean")
    ax.set_xlabel("training episodes")
    ax.set_ylabel("success rate in 10 episodes")
    ax.set_ylim(0, 1)
    ax.set_title(f"Training of {curves.training.nunique()} Sarsa keepers")
    ax.legend(loc="lower right")
    figure.tight_layout()
    return figure


def _draw_tiles(ax, coder, variable, row_height=0.8):
    low, width, offsets, *_ = coder.arrays()
    for t, offset in enumerate(offsets[variable]):
        for k in range(coder.tiles):
            start = low[variable] + offset + k * width[variable]
            ax.add_patch(Rectangle((start, t), width[variable], row_height, fill=False,
                                   linewidth=1.2))
    ax.set_ylim(-0.5, coder.tilings + 0.5)
    ax.set_yticks(np.arange(coder.tilings) + row_height / 2,
                  [f"tiling {t + 1}" for t in range(coder.tilings)])


def tile_coding_example():
    """Fig 4: two tilings of four tiles of width 0.25 on [0, 1], the second offset by 0.15,
    and the codes of p = 0.2 and q = 0.3 (computed by the library's tile coder)."""
    coder = TileCoder(variables=1, tilings=2, tiles=4, width=0.25, low=0.0, high=1.0,
                      offsets=[0.0, 0.15])
    figure, ax = new_figure(figsize=(7, 2.8))
    _draw_tiles(ax, coder, 0)
    for name, x, colour in (("p", 0.2, "#d62728"), ("q", 0.3, "#1f77b4")):
        code = "".join(map(str, coder.encode([x])))
        ax.axvline(x, color=colour, linestyle="--")
        ax.text(x, coder.tilings + 0.1, f"{name} = {x}: ({','.join(code)})", color=colour,
                ha="center", fontsize=9)
    ax.set_xlim(-0.05, 1.2)
    ax.set_xlabel("X")
    ax.set_title("Tile coding: two tilings, offset 0.15")
    figure.tight_layout()
    return figure


def paper_tiles(coder=None):
    """Fig 7: the paper's four overlapping tiles of width 0.7 on [-1, 1] (our offsets)."""
    coder = coder or TileCoder.paper()
    figure, ax = new_figure(figsize=(7, 2.8))
    _draw_tiles(ax, coder, 0)
    low, width, offsets, *_ = coder.arrays()
    for t, offset in enumerate(offsets[0]):
        start = low[0] + offset
        ax.text(start + width[0] / 2, t + 0.4, f"[{start:.2f}, {start + width[0]:.2f}]",
                ha="center", va="center", fontsize=8)
    ax.set_xlim(-1.1, 1.1)
    ax.set_xlabel("normalised state variable")
    ax.set_title(f"{coder.tilings} tilings of one tile, width {width[0]:g}")
    figure.tight_layout()
    return figure


def draw_half_field(ax):
    """The offense half (x from 0 to 52.5 m), global frame, with the defended goal."""
    L, W = C.PITCH_HALF_LENGTH, C.PITCH_HALF_WIDTH
    ax.add_patch(Rectangle((0, -W), L, 2 * W, fill=True, color="#e8f4e8", zorder=0))
    ax.add_patch(Rectangle((0, -W), L, 2 * W, fill=False, color="black", linewidth=1))
    ax.add_patch(Rectangle((C.PENALTY_AREA_X, -C.PENALTY_AREA_HALF_WIDTH), C.PENALTY_AREA_LENGTH,
                           2 * C.PENALTY_AREA_HALF_WIDTH, fill=False, color="black",
                           linewidth=0.8))
    ax.add_patch(Rectangle((L - 5.5, -9.16), 5.5, 18.32, fill=False, color="black",
                           linewidth=0.8))
    ax.add_patch(Rectangle((L, -C.GOAL_HALF_WIDTH), 2.44, 2 * C.GOAL_HALF_WIDTH, fill=False,
                           color="black", linewidth=1.5))
    ax.set_xlim(-2, L + 4)
    ax.set_ylim(-W - 2, W + 2)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m, global frame)")
    ax.set_ylabel("y (m)")


def positions(states):
    """(states, 3, 2) array of the ball's, keeper's and attacker's (x, y) in metres (global
    frame), in the order of COLOURS."""
    from .kernels import state as S

    states = np.asarray(states, dtype=float).reshape(len(states), -1)
    columns = {"ball": [S.BX, S.BY], "keeper": [S.KEEPER + S.PX, S.KEEPER + S.PY],
               "attacker": [S.ATTACKER + S.PX, S.ATTACKER + S.PY]}
    return np.stack([states[:, columns[name]] for name in COLOURS], axis=1)


def state_variables(state):
    """Fig 5: the six state variables (ball, keeper and attacker x, y) on the half field."""
    figure, ax = new_figure(figsize=(6, 6.5))
    draw_half_field(ax)
    for name, (x, y) in zip(COLOURS, positions([state])[0], strict=True):
        ax.plot([x, x], [-C.PITCH_HALF_WIDTH - 2, y], color=COLOURS[name], linewidth=0.6,
                linestyle=":")
        ax.plot([-2, x], [y, y], color=COLOURS[name], linewidth=0.6, linestyle=":")
        ax.scatter([x], [y], s=80 if name != "ball" else 30, color=COLOURS[name], zorder=3,
                   label=f"{name} ({x:.1f}, {y:.1f})")
    ax.legend(loc="upper left", fontsize=8)
    ax.set_title("State variables: ball, keeper, attacker positions")
    figure.tight_layout()
    return figure


def normalisation():
    """Fig 6: HFO's normalisation of x and y to [-1, 1] (the defender's own frame)."""
    from .kernels.observation import normalise_x, normalise_y

    figure, (left, right) = new_figure(nrows=1, ncols=2, figsize=(9, 3.4))
    xs = np.linspace(-5.25, 57.75, 200)
    left.plot(xs, [normalise_x(x) for x in xs])
    left.set_xlabel("global x (m)")
    left.set_ylabel("normalised")
    left.set_title(f"x: own frame [{X_LOW}, {X_HIGH}] -> [-1, 1]")
    for x, label in ((0.0, "midline"), (52.5, "goal line")):
        left.axvline(x, color="grey", linestyle=":")
        left.text(x, 0.8, label, rotation=90, fontsize=8, ha="right")
    ys = np.linspace(-Y_HALF, Y_HALF, 200)
    right.plot(ys, [normalise_y(y) for y in ys])
    right.set_xlabel("global y (m)")
    right.set_title(f"y: own frame [-{Y_HALF}, {Y_HALF}] -> [-1, 1]")
    figure.suptitle("Normalisation of the " + ", ".join(VARIABLE_NAMES))
    figure.tight_layout()
    return figure


# (node, question, the paths that leave it on "yes", outcome of "yes")
FLOWCHART = (
    ("A", "ball in the penalty area?\n(next ball in the danger box)",
     (G.PATH_A_F, G.PATH_A_G, G.PATH_A_H, G.PATH_A_CHASE), None),
    ("F", "teammate closest who can reach it?", (G.PATH_A_F,), "basic move"),
    ("G", "ball too close?", (G.PATH_A_G,), "chase"),
    ("H", "opponent arrives faster?", (G.PATH_A_H,), "basic move"),
    ("shot", "shot moving toward the goal,\nkeeper faster?", (G.PATH_SHOT,), "chase"),
    ("B", "interception outside the penalty area?", (G.PATH_B,), "basic move"),
    ("C", "teammate close to the ball,\nno close opponent?", (G.PATH_C,), "basic move"),
    ("D", "opponent arrives faster?", (G.PATH_D,), "basic move"),
    ("E", "opponent closer to the ball?", (G.PATH_E,), "basic move"),
)


def flowchart_edges(path_counts):
    """(node, cycles reaching it, cycles answering yes) for every decision of FLOWCHART,
    from the counts of flowchart paths (``path_counts[PATH_*]``)."""
    counts = np.asarray(path_counts)
    total = counts.sum() - counts[G.PATH_CATCH]
    in_a = sum(counts[p] for p in FLOWCHART[0][2])
    edges = [("A", total, in_a)]
    reach = in_a
    for node, _, yes_paths, _ in FLOWCHART[1:4]:
        yes = sum(counts[p] for p in yes_paths)
        edges.append((node, reach, yes))
        reach -= yes
    reach = total - in_a
    for node, _, yes_paths, _ in FLOWCHART[4:]:
        yes = sum(counts[p] for p in yes_paths)
        edges.append((node, reach, yes))
        reach -= yes
    return edges


def flowchart(path_counts):
    """Fig 9: the goalkeeper flowchart drawn from the decision predicates of
    :mod:`keeperlab.kernels.goalie`, each answer labelled with how many keeper decisions
    (cycles) took it."""
    counts = np.asarray(path_counts)
    edges = {node: (reach, yes) for node, reach, yes in flowchart_edges(counts)}
    figure, ax = new_figure(figsize=(10, 9))
    ax.set_axis_off()
    ax.set_xlim(-0.5, 10.5)
    ax.set_ylim(0, 11)
    centres = {"A": (3.0, 10.0), "F": (3.0, 8.4), "G": (3.0, 6.8), "H": (3.0, 5.2),
                 "shot": (7.0, 8.4), "B": (7.0, 6.8), "C": (7.0, 5.2), "D": (7.0, 3.6),
                 "E": (7.0, 2.0)}
    for node, question, _, outcome in FLOWCHART:
        x, y = centres[node]
        ax.add_patch(FancyBboxPatch((x - 1.6, y - 0.45), 3.2, 0.9, boxstyle="round,pad=0.05",
                                    facecolor="#fff7e0", edgecolor="black"))
        ax.text(x, y, f"{node}: {question}", ha="center", va="center", fontsize=7.5)
        reach, yes = edges[node]
        if outcome is not None:
            left_column = x < 5.0
            ax.text(x - 1.7 if left_column else x + 1.7, y, f"yes {yes:,} -> {outcome}",
                    fontsize=7, va="center", ha="right" if left_column else "left",
                    color="#9b2222" if outcome == "chase" else "#225e9b")
    chain = (("A", "F"), ("F", "G"), ("G", "H"), ("shot", "B"), ("B", "C"), ("C", "D"),
             ("D", "E"))
    for a, b in chain:
        (xa, ya), (xb, yb) = centres[a], centres[b]
        reach, yes = edges[a]
        label = f"yes {yes:,}" if a == "A" else f"no {reach - yes:,}"
        ax.annotate("", (xb, yb + 0.5), (xa, ya - 0.5), arrowprops={"arrowstyle": "->"})
        ax.text(xa + 0.1, (ya + yb) / 2, label, fontsize=7)
    reach_a, yes_a = edges["A"]
    ax.annotate("", (centres["shot"][0] - 1.6, centres["shot"][1]),
                (centres["A"][0] + 1.6, centres["A"][1]), arrowprops={"arrowstyle": "->"})
    ax.text(5.0, 9.4, f"no {reach_a - yes_a:,}", fontsize=7)
    h_reach, h_yes = edges["H"]
    ax.text(3.0, 4.3, f"no {h_reach - h_yes:,} -> chase", ha="center", fontsize=7,
            color="#9b2222")
    e_reach, e_yes = edges["E"]
    ax.text(7.0, 1.1, f"no {e_reach - e_yes:,} -> chase", ha="center", fontsize=7,
            color="#9b2222")
    ax.text(0.2, 0.3, f"before the flowchart: catch {int(counts[G.PATH_CATCH]):,} "
                      f"(ball within 1.25 m in the box). C and F need a teammate: never true "
                      f"with a lone goalie.", fontsize=7)
    ax.set_title("Agent2D goalkeeper: is_ball_chase_situation (decisions A-H)")
    return figure


def trial_snapshot(states, outcome):
    """Fig 2-like: one trial on the half field, the trails of ball, keeper and attacker."""
    figure, ax = new_figure(figsize=(6, 6.5))
    draw_half_field(ax)
    for name, trail in zip(COLOURS, positions(states).transpose(1, 0, 2), strict=True):
        ax.plot(trail[:, 0], trail[:, 1], color=COLOURS[name], linewidth=1, alpha=0.7)
        ax.scatter(*trail[-1], s=80 if name != "ball" else 30, color=COLOURS[name], zorder=3,
                   label=name)
        ax.scatter(*trail[0], s=25, facecolors="none", edgecolors=COLOURS[name], zorder=3)
    ax.legend(loc="upper left", fontsize=8)
    ax.set_title(f"A trial of {len(states)} cycles: {outcome}")
    figure.tight_layout()
    return figure


# --- the simulator against the real server (paper/validation.md) --------------------------
SYSTEM_COLOURS = {"real": "#444444", "simulator": "#d62728"}


def validation_rates(outcomes):
    """Success rate with its 95 % interval per keeper, real server beside simulator."""
    figure, ax = new_figure(figsize=(6.5, 3.8))
    keepers = list(dict.fromkeys(outcomes.keeper))
    width = 0.38
    for k, system in enumerate(("real", "simulator")):
        rows = outcomes[outcomes.system == system].set_index("keeper").reindex(keepers)
        rate = rows["success %"].to_numpy()
        ci = np.array([[float(v) for v in str(c).strip("[]").split(",")] if isinstance(c, str)
                       else [np.nan, np.nan] for c in rows["95 % CI"]])
        x = np.arange(len(keepers)) + (k - 0.5) * width
        ax.bar(x, rate, width, color=SYSTEM_COLOURS[system], alpha=0.85,
               label="real HFO server" if system == "real" else "keeperlab simulator")
        ax.errorbar(x, rate, yerr=[rate - ci[:, 0], ci[:, 1] - rate], fmt="none", ecolor="black",
                    capsize=3, lw=1)
    ax.set_xticks(np.arange(len(keepers)), [STRATEGY_LABELS.get(k, k) for k in keepers],
                  fontsize=8)
    ax.set_ylabel("success % (captured + out of bounds + out of time)")
    ax.set_ylim(0, 100)
    ax.legend(frameon=False, fontsize=8)
    ax.set_title("Success with 95 % intervals")
    figure.tight_layout()
    return figure


def validation_lengths(trials, bins=np.arange(0, 301, 10)):
    """Trial-length histograms per keeper, real server and simulator overlaid."""
    keepers = list(dict.fromkeys(trials.keeper))
    figure, axes = new_figure(figsize=(3 * len(keepers), 3), ncols=len(keepers), sharey=True)
    for ax, keeper in zip(np.atleast_1d(axes), keepers, strict=True):
        for system in ("real", "simulator"):
            cycles = trials[(trials.keeper == keeper) & (trials.system == system)].cycles
            ax.hist(np.clip(cycles, bins[0], bins[-1] - 1), bins=bins, density=True,
                    histtype="step", lw=1.5, color=SYSTEM_COLOURS[system], label=system)
        ax.set_title(STRATEGY_LABELS.get(keeper, keeper), fontsize=9)
        ax.set_xlabel("trial length (cycles)")
    np.atleast_1d(axes)[0].set_ylabel("density")
    np.atleast_1d(axes)[0].legend(frameon=False, fontsize=8)
    figure.tight_layout()
    return figure


def validation_residuals(steps):
    """One-step residuals in units of rcssserver's noise bound, per object, against the
    uniform radius the server draws (ordinary steps only)."""
    ordinary = steps[~steps.special]
    figure, axes = new_figure(nrows=1, ncols=3, figsize=(9, 2.8), sharey=True)
    bins = np.linspace(0, 1.5, 31)
    for ax, name in zip(axes, ("ball", "attacker", "keeper"), strict=True):
        ratio = ordinary[ordinary[f"{name}_bound"] > 1e-3][f"{name}_ratio"]
        ax.hist(np.clip(ratio, 0, 1.499), bins=bins, density=True, color="#777777")
        ax.plot([0, 1, 1], [1, 1, 0], color="#d62728", lw=1.2, label="uniform radius")
        ax.set_title(f"{name} position", fontsize=9)
        ax.set_xlabel("residual / noise bound")
    axes[0].set_ylabel("density")
    axes[0].legend(frameon=False, fontsize=8)
    figure.tight_layout()
    return figure


def ablation_factor(summary, factor, baseline_x, published_rate, published_band):
    """Success rate (95 % CI) against the settings of one ablation factor, a series per
    learner variant (joined by lines where the settings are numbers), with the baseline reading
    drawn at ``baseline_x`` (its value or label in the factor) and the published rate with its
    +-2 SE band (rates as fractions)."""
    rows = summary[summary.factor == factor]
    base = summary[summary.factor == "baseline"].iloc[0]
    sarsa_series = [s for s in dict.fromkeys(rows.series) if s.startswith("Sarsa")]
    extra = [{**base.to_dict(), "series": s, "x": baseline_x} for s in sarsa_series or ["Sarsa"]]
    if factor == "decision interval":
        extra += summary[summary.series == "random, held"].to_dict("records")
    points = pd.concat([pd.DataFrame(extra), rows], ignore_index=True)
    categories = list(dict.fromkeys(points.x))
    numeric = all(isinstance(x, (int, float)) for x in categories)
    if numeric:
        categories = sorted(categories)
    position = {x: k for k, x in enumerate(categories)}
    figure, ax = new_figure(figsize=(max(5.0, 1.2 * len(categories) + 2.0), 3.6))
    ax.axhspan(100 * (published_rate - published_band), 100 * (published_rate + published_band),
               color="#d62728", alpha=0.12, lw=0)
    ax.axhline(100 * published_rate, color="#d62728", lw=1,
               label=f"paper: {100 * published_rate:.2f} % +- 2 SE")
    series = list(dict.fromkeys(points.series))
    for k, name in enumerate(series):
        mine = points[points.series == name].sort_values("x", key=lambda s: s.map(position))
        shift = (k - (len(series) - 1) / 2) * 0.08
        ax.errorbar(mine.x.map(position).to_numpy() + shift, 100 * mine.success_rate,
                    yerr=[100 * (mine.success_rate - mine.ci_low),
                          100 * (mine.ci_high - mine.success_rate)],
                    marker="o", ms=4, capsize=3, lw=1, ls="-" if numeric else "none",
                    label=name)
    ax.set_xticks(range(len(categories)), [textwrap.fill(str(c), 16) for c in categories],
                  fontsize=8)
    ax.set_xlabel(factor)
    ax.set_ylabel("success rate (%), 95 % CI")
    ax.set_title(f"Ablation: {factor}")
    ax.legend(fontsize=7, frameon=False)
    figure.tight_layout()
    return figure
