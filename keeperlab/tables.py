"""The paper's tables from study results, in its form, written as Markdown, LaTeX and CSV, and
shown in notebooks as the same Markdown (no row index).

For reading, p-values print with three significant digits, other floats with four; a long
text that every row shares (the test's method) leaves its column for a footnote under the
table, marked on the column it explains. The CSV keeps every column at full precision.
"""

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


P_VALUES = ("p-value",)  # columns printed with three significant digits
FOOTNOTES = {"method": "p-value"}  # column -> the column whose header carries its footnote
MARKS = "¹²³⁴⁵"


def layout(frame):
    """What a printed table shows: its header, its rows as text, and its footnotes. A
    FOOTNOTES column whose value is the same in every row becomes a numbered footnote."""
    notes = {}
    for column, target in FOOTNOTES.items():
        if column in frame.columns and target in frame.columns and frame[column].nunique() == 1:
            notes[target] = f"{column}: {frame[column].iloc[0]}"
            frame = frame.drop(columns=column)
    marks = dict(zip(notes, MARKS, strict=False))
    header = [f"{c} {marks[c]}" if c in marks else str(c) for c in frame.columns]
    rows = [[_cell(v, c) for v, c in zip(row, frame.columns, strict=True)]
            for row in frame.itertuples(index=False)]
    return header, rows, [f"{marks[c]} {text}" for c, text in notes.items()]


def _cell(value, column=None):
    if isinstance(value, float):
        return f"{value:.3g}" if column in P_VALUES else f"{value:.4g}"
    return str(value)


def to_markdown(frame):
    """A small pipe table (no optional dependency), its footnotes below it."""
    header, rows, notes = layout(frame)
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(row) + " |" for row in rows]
    if notes:
        lines += [""] + [note + "  " for note in notes[:-1]] + notes[-1:]
    return "\n".join(lines) + "\n"


def show(frame):
    """``frame`` for a notebook to display: its Markdown table (needs IPython)."""
    from IPython.display import Markdown

    return Markdown(to_markdown(frame))


def to_latex(frame, caption):
    header, rows, notes = layout(frame)

    def tex(text):
        text = text.replace("%", r"\%").replace("^", r"\textasciicircum{}")
        for k, mark in enumerate(MARKS, 1):
            text = text.replace(mark, f"$^{{{k}}}$")
        return text

    lines = [r"\begin{table}[h]", r"\centering", rf"\caption{{{caption}}}",
             r"\begin{tabular}{" + "l" * len(header) + "}", r"\hline",
             " & ".join(map(tex, header)) + r" \\", r"\hline"]
    lines += [" & ".join(map(tex, row)) + r" \\" for row in rows]
    lines += [r"\hline", r"\end{tabular}"]
    lines += [r"\par\footnotesize " + tex(note) for note in notes]
    lines += [r"\end{table}"]
    return "\n".join(lines) + "\n"


def write_table(frame, folder, stem, caption):
    """``stem``.md, .tex and .csv in ``folder``; returns the paths."""
    folder = Path(folder)
    return [write_text(folder / f"{stem}.md", to_markdown(frame)),
            write_text(folder / f"{stem}.tex", to_latex(frame, caption)),
            write_csv(folder / f"{stem}.csv", frame)]
