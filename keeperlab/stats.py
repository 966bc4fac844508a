"""Statistics of the paper's tables: success summaries (Tables IV, V, VII) and the one-sided
Wilcoxon signed-rank test of paired experiments (Tables VI, VIII), with an effect size, a
bootstrap confidence interval and a Monte-Carlo power estimate.

Success counts tie often. ``scipy.stats.wilcoxon`` with ``method="auto"`` then silently
switches to the normal approximation, and its exact method assumes no ties. Here the p-value
is always the **exact permutation p-value**: the distribution of W+ over all 2^n sign flips of
the n non-zero differences, with tied differences given their mid-ranks, computed by dynamic
programming over the (doubled, hence integer) ranks. It equals ``scipy.stats.wilcoxon`` with
``method=PermutationMethod(n_resamples=inf)``, at a cost linear in n^3 instead of 2^n. The
two-sample counterpart for the real server's unpaired blocks, the one-sided Mann-Whitney test
(:func:`rank_sum_greater`), is exact the same way.
"""

from dataclasses import asdict, dataclass

import numpy as np
from scipy import stats

from .checks import check_int

BOOTSTRAP_RESAMPLES = 10_000
RANK_SUM_MAX_CELLS = 50_000_000  # rank_sum_greater's table, 400 MB: two samples of 230 values
EXACT_METHOD = "exact permutation (all 2^n sign flips, mid-ranks for ties, zeros dropped)"


def _counts(values, name):
    values = np.asarray(values, dtype=float)
    if values.ndim != 1 or values.size == 0 or not np.all(np.isfinite(values)):
        raise ValueError(f"{name} must be a non-empty 1-D array of finite numbers")
    return values


def success_summary(successes, episodes):
    """AVG, MAX, MIN and STD (sample, ddof 1) of successes per experiment, in counts and as
    a percentage of ``episodes``."""
    s = _counts(successes, "successes")
    check_int("episodes", episodes, 1)
    std = float(s.std(ddof=1)) if s.size > 1 else 0.0
    summary = {"AVG": float(s.mean()), "MAX": float(s.max()), "MIN": float(s.min()), "STD": std}
    return {**summary, **{f"{k}%": 100.0 * v / episodes for k, v in summary.items()}}


@dataclass(frozen=True)
class WilcoxonResult:
    """A one-sided paired comparison of ``x`` against ``y`` (alternative: x > y)."""

    mean_x: float
    mean_y: float
    mean_difference: float
    ci_low: float  # bootstrap 95 % interval of the mean difference (BCa)
    ci_high: float
    statistic: float  # W+, the sum of the ranks of positive differences
    p_value: float
    n: int  # pairs
    n_nonzero: int  # pairs left after dropping zero differences
    method: str
    rank_biserial: float  # matched-pairs rank-biserial correlation

    def to_dict(self):
        return asdict(self)


def rank_biserial(differences):
    """Matched-pairs rank-biserial correlation (W+ - W-) / (W+ + W-), zeros dropped."""
    d = np.asarray(differences, dtype=float)
    d = d[d != 0]
    if d.size == 0:
        return 0.0
    ranks = stats.rankdata(np.abs(d))
    positive = ranks[d > 0].sum()
    negative = ranks[d < 0].sum()
    return float((positive - negative) / (positive + negative))


def _sign_flip_ways(doubled, length):
    """The distribution of W+ x 2 over all sign flips of the given doubled ranks: entry s is
    the probability that the positive ranks sum to s / 2 (``length`` entries). Each rank is
    added (positive sign) or not, with probability 1/2; only the prefix that the ranks so far
    can reach is updated, in place, with the arithmetic of the plain recursion
    ``ways = 0.5 * (ways + ways shifted by r)``, so every entry has the same bits."""
    ways = np.zeros(length)
    ways[0] = 1.0
    reach = 0
    for r in doubled:
        reach += int(r)
        head = ways[: reach + 1]
        head[r:] += head[:-r].copy()
        head *= 0.5
    return ways


def signed_rank_greater(differences):
    """(W+, exact one-sided p-value P(W+ >= observed), n non-zero) for paired differences."""
    d = np.asarray(differences, dtype=float)
    d = d[d != 0]
    if d.size == 0:
        return 0.0, 1.0, 0
    doubled = np.rint(2 * stats.rankdata(np.abs(d))).astype(np.int64)  # mid-ranks x 2
    observed = int(doubled[d > 0].sum())
    ways = _sign_flip_ways(doubled, int(doubled.sum()) + 1)
    return observed / 2.0, float(min(1.0, ways[observed:].sum())), int(d.size)


def signed_rank_p_values(samples):
    """:func:`signed_rank_greater`'s p-value of each row of ``samples`` (paired differences,
    one sample per row), computed for all rows at once and equal to it bit for bit: the
    rows' sign-flip distributions are built side by side with the same arithmetic per entry
    (a zero difference, dropped there, leaves a row as it is here: 0.5 * (w + w) is w), and
    each row's tail is summed over its own distribution's length."""
    d = np.asarray(samples, dtype=float)
    if d.ndim != 2 or d.shape[1] == 0 or not np.all(np.isfinite(d)):
        raise ValueError("samples must be a 2-D array of finite numbers, one sample per row")
    zeros = (d == 0).sum(axis=1, keepdims=True)
    # the mid-ranks of |d| among a row's non-zero values are its ranks among all values less
    # the number of zeros (which tie below every non-zero value)
    ranks = stats.rankdata(np.abs(d), axis=1) - zeros
    doubled = np.where(d != 0, np.rint(2 * ranks), 0).astype(np.int64)
    observed = np.where(d > 0, doubled, 0).sum(axis=1)
    lengths = doubled.sum(axis=1) + 1
    # each row's distribution behind a margin of zeros as wide as the largest rank, so that a
    # row shifted by its rank r reads r entries to its left
    margin = int(doubled.max())
    ways = np.zeros((d.shape[0], margin + int(lengths.max())))
    ways[:, margin] = 1.0
    starts = np.arange(d.shape[0])[:, None] * ways.shape[1] + margin
    reach, longest = 0, int(lengths.max()) - 1
    for r in doubled.T:
        reach = min(reach + int(r.max()), longest)  # no row reaches beyond this yet
        span = slice(margin, margin + reach + 1)
        shifted = np.take(ways, starts + np.arange(reach + 1) - r[:, None])
        ways[:, span] = 0.5 * (ways[:, span] + shifted)
    ways = ways[:, margin:]
    return np.array([min(1.0, ways[i, observed[i]:length].sum())
                     for i, length in enumerate(lengths)])


def rank_sum_greater(x, y):
    """(U, exact one-sided p-value P(U >= observed)) of the Mann-Whitney test of H1: ``x``
    tends to exceed ``y``, for two independent samples. U is the number of pairs with x > y
    plus half the ties (``scipy.stats.mannwhitneyu``'s U1); the p-value is over all
    C(n_x + n_y, n_x) ways to split the pooled values, tied values given their mid-ranks,
    counted by dynamic programming over the (doubled, hence integer) ranks: it equals
    ``mannwhitneyu`` with ``method=PermutationMethod(n_resamples=inf)``."""
    x = _counts(x, "x")
    y = _counts(y, "y")
    doubled = np.rint(2 * stats.rankdata(np.concatenate([x, y]))).astype(np.int64)
    observed = int(doubled[: x.size].sum())
    u = observed / 2.0 - x.size * (x.size + 1) / 2.0
    # count the subsets of the smaller sample's size; y's rank sum is the total less x's
    k = min(x.size, y.size)
    total = int(doubled.sum())
    if (k + 1) * (total + 1) > RANK_SUM_MAX_CELLS:
        raise ValueError(f"x and y hold {x.size} and {y.size} values: the exact distribution "
                         f"needs a table of {(k + 1) * (total + 1):,} cells, more than "
                         f"{RANK_SUM_MAX_CELLS:,} (two samples of 230 values each)")
    # ways[j, s]: subsets of j of the values added so far whose doubled ranks sum to s
    ways = np.zeros((k + 1, total + 1))
    ways[0, 0] = 1.0
    reach = 0
    for i, r in enumerate(doubled):
        top = min(i + 1, k)
        reach += r
        ways[1:top + 1, r:reach + 1] += ways[:top, :reach + 1 - r].copy()
    counts = ways[k]
    tail = counts[observed:] if k == x.size else counts[: total - observed + 1]
    return u, float(min(1.0, tail.sum() / counts.sum()))


def wilcoxon_greater(x, y, seed=0):
    """One-sided Wilcoxon signed-rank test of H1: x tends to exceed y (zeros dropped), with
    the mean difference, its bootstrap (BCa, seeded) 95 % interval and the rank-biserial
    correlation."""
    x = _counts(x, "x")
    y = _counts(y, "y")
    if x.shape != y.shape:
        raise ValueError(f"x and y must be paired (same length), got {x.size} and {y.size}")
    d = x - y
    statistic, p_value, n_nonzero = signed_rank_greater(d)
    if d.size > 1 and np.ptp(d) > 0:
        ci = stats.bootstrap((d,), np.mean, confidence_level=0.95,
                             n_resamples=BOOTSTRAP_RESAMPLES,
                             rng=np.random.default_rng(seed)).confidence_interval
        low, high = float(ci.low), float(ci.high)
    else:
        low = high = float(d.mean())
    return WilcoxonResult(float(x.mean()), float(y.mean()), float(d.mean()), low, high,
                          statistic, p_value, int(d.size), n_nonzero, EXACT_METHOD,
                          rank_biserial(d))


def power(differences, effect, n=30, alpha=0.05, draws=2000, seed=0):
    """Probability that a one-sided signed-rank test of ``n`` pairs finds p < ``alpha`` when
    the mean paired difference is ``effect``: pairs are drawn with replacement from
    ``differences`` re-centred on ``effect`` (keeping their spread and ties)."""
    d = _counts(differences, "differences")
    shifted = np.round(d - d.mean() + effect)
    rng = np.random.default_rng(seed)
    samples = np.array([rng.choice(shifted, size=n, replace=True) for _ in range(draws)])
    return int((signed_rank_p_values(samples) < alpha).sum()) / draws
