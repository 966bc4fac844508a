"""The report read from three places: links rewritten for the reader's folder, the committed
Markdown's links resolving on disk, and tables printed for reading."""

import re
from pathlib import Path

import pandas as pd
import pytest

from keeperlab.markdown import rebase_links
from keeperlab.tables import to_latex, to_markdown

PAPER = Path(__file__).resolve().parent.parent / "paper"
LINK = re.compile(r"\]\(([^)\s]+)\)")


def test_links_are_rebased_for_the_reader():
    text = ("![Fig. 2](figures/fig2.png) [validation](validation.md) "
            "[choices](../docs/modelling.md#what-still-differs) [web](https://example.org/a.md) "
            "[here](#verdict) [root](/etc/x)")
    rebased = rebase_links(text, "/repo/paper", "/repo/notebooks")
    assert LINK.findall(rebased) == ["../paper/figures/fig2.png", "../paper/validation.md",
                                     "../docs/modelling.md#what-still-differs",
                                     "https://example.org/a.md", "#verdict", "/etc/x"]
    assert LINK.findall(rebase_links(text, "/repo/paper", "/repo/paper/notebooks"))[:3] == [
        "../figures/fig2.png", "../validation.md", "../../docs/modelling.md#what-still-differs"]
    assert rebase_links(text, "/repo/paper", "/repo/paper") == text


@pytest.mark.parametrize("name", ["README.md", "validation.md"])
def test_committed_reports_link_to_files_that_exist(name):
    for target in LINK.findall((PAPER / name).read_text()):
        if not re.match(r"^([a-z]+:|#)", target):
            assert (PAPER / target.partition("#")[0]).exists(), target


def test_tables_print_without_index_with_short_p_values_and_the_method_as_a_footnote():
    frame = pd.DataFrame([{"agent2d": 6.9, "random": 9.53, "p-value": 3.352761e-08,
                           "method": "exact permutation (all 2^n sign flips, mid-ranks for ties)"}])
    lines = to_markdown(frame).splitlines()
    assert lines[0] == "| agent2d | random | p-value ¹ |"
    assert lines[2] == "| 6.9 | 9.53 | 3.35e-08 |"
    assert lines[-1] == "¹ method: exact permutation (all 2^n sign flips, mid-ranks for ties)"
    latex = to_latex(frame, "caption")
    assert r"p-value $^{1}$" in latex and r"2\textasciicircum{}n" in latex
    assert r"\footnotesize $^{1}$ method" in latex


def test_a_method_that_differs_between_rows_stays_a_column():
    frame = pd.DataFrame({"p-value": [0.01, 0.2], "method": ["exact", "normal"]})
    assert to_markdown(frame).splitlines()[0] == "| p-value | method |"
