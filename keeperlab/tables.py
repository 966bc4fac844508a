"""The paper's tables from study results, in its form, written as Markdown, LaTeX and CSV."""

from pathlib import Path

import pandas as pd

from .stats import success_summary, wilcoxon_greater
from .store import write_csv, write_text


def summary_table(successes, episodes):
    """Tables IV, V, VII: one row, AVG MAX MIN STD as "count (percent)"."""
    s = success_summary(successes, episodes)
    return pd.DataFrame([{k: f"{s[k]:.2f} ({s[k + '%']:.2f}%)" for k in ("AVG", "MAX", "MIN", "STD")}])


def hypothesis_table(better, worse, better_name, worse_name, seed=0):
    """Tables VI, VIII: the means, their difference and the one-sided p-value, plus what the
    paper leaves out (statistic, n without zero differences, method, CI, effect size)."""
    r = wilcoxon_greater(better, worse, seed=seed)
    return pd.DataFrame([{
        worse_name: round(r.mean_y, 2), better_name: round(r.mean_x, 2),
        "Difference": round(r.mean_difference, 2), "p-value": r.p_value,
        "W+": r.statistic, "n (non-zero)": r.n_nonzero, "n": r.n,
        "95% CI of difference": f"[{r.ci_low:.2f}, {r.ci_high:.2f}]",
        "rank-biserial r": round(r.rank_biserial, 3), "method": r.method,
    }]), r


def to_markdown(frame):
    """A small pipe table (no optional dependency)."""
    columns = [str(c) for c in frame.columns]
    lines = ["| " + " | ".join(columns) + " |", "|" + "---|" * len(columns)]
    for row in frame.itertuples(index=False):
        lines.append("| " + " | ".join(_cell(v) for v in row) + " |")
    return "\n".join(lines) + "\n"


def _cell(value):
    if isinstance(value, float):
        return f"{value:.4g}"
    return str(value)


def to_latex(frame, caption):
    columns = [str(c).replace("%", r"\%") for c in frame.columns]
    lines = [r"\begin{table}[h]", r"\centering", rf"\caption{{{caption}}}",
             r"\begin{tabular}{" + "l" * len(columns) + "}", r"\hline",
             " & ".join(columns) + r" \\", r"\hline"]
    for row in frame.itertuples(index=False):
        lines.append(" & ".join(_cell(v).replace("%", r"\%") for v in row) + r" \\")
    lines += [r"\hline", r"\end{tabular}", r"\end{table}"]
    return "\n".join(lines) + "\n"


def write_table(frame, folder, stem, caption):
    """``stem``.md, .tex and .csv in ``folder``; returns the paths."""
    folder = Path(folder)
    return [write_text(folder / f"{stem}.md", to_markdown(frame)),
            write_text(folder / f"{stem}.tex", to_latex(frame, caption)),
            write_csv(folder / f"{stem}.csv", frame)]
