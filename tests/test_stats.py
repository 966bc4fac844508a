"""Statistics against scipy and hand-computed values."""

import numpy as np
import pytest
from scipy import stats as st

from keeperlab import stats as S


def test_signed_rank_matches_scipy_exhaustive_permutation():
    rng = np.random.default_rng(0)
    for n in (5, 9, 12):  # scipy enumerates the 2^n flips one by one: 2^16 takes half a minute
        x = rng.integers(3, 12, n)
        y = rng.integers(2, 11, n)
        ref = st.wilcoxon(x, y, alternative="greater", zero_method="wilcox",
                          method=st.PermutationMethod(n_resamples=np.inf))
        statistic, p, n_nonzero = S.signed_rank_greater(x - y)
        assert statistic == pytest.approx(ref.statistic)
        assert p == pytest.approx(ref.pvalue)
        assert n_nonzero == np.count_nonzero(x - y)


def test_rank_sum_matches_scipy_exhaustive_permutation():
    rng = np.random.default_rng(1)
    for nx, ny in ((5, 7), (8, 3), (2, 9), (7, 7)):
        x = rng.integers(0, 6, nx).astype(float)  # few values: many ties
        y = rng.integers(0, 5, ny).astype(float)
        ref = st.mannwhitneyu(x, y, alternative="greater",
                              method=st.PermutationMethod(n_resamples=np.inf))
        u, p = S.rank_sum_greater(x, y)
        assert u == ref.statistic
        assert p == pytest.approx(ref.pvalue, rel=1e-12)


def test_rank_sum_by_hand_and_against_scipy_exact():
    # x = (3,), y = (1, 2): x's rank 3 is the largest of the 3 splits
    assert S.rank_sum_greater([3.0], [1.0, 2.0]) == (2.0, pytest.approx(1 / 3))
    # a tie (1 against 1, 0): mid-rank 2.5 for x; splits give x ranks 1, 2.5, 2.5
    assert S.rank_sum_greater([1.0], [1.0, 0.0]) == (1.5, pytest.approx(2 / 3))
    x = np.array([2.1, 3.3, 0.4, 5.6, 4.2, 1.9, 6.1, 3.8, 2.7])
    y = np.array([1.2, 0.8, 2.5, 1.7, 3.1, 0.3, 2.2, 1.1])
    ref = st.mannwhitneyu(x, y, alternative="greater", method="exact")
    assert S.rank_sum_greater(x, y) == (ref.statistic, pytest.approx(ref.pvalue, rel=1e-12))
    assert S.rank_sum_greater(y, x)[1] == pytest.approx(
        st.mannwhitneyu(y, x, alternative="greater", method="exact").pvalue, rel=1e-12)


def test_rank_sum_refuses_samples_too_large_for_the_exact_table():
    with pytest.raises(ValueError, match="x and y hold 300 and 300 values"):
        S.rank_sum_greater(np.arange(300.0), np.arange(300.0))
    with pytest.raises(ValueError, match="x must be a non-empty"):
        S.rank_sum_greater([], [1.0])


def _plain_signed_rank_p(d):
    """The signed-rank p-value by the plain recursion over whole arrays, as first written."""
    d = np.asarray(d, dtype=float)
    d = d[d != 0]
    if d.size == 0:
        return 1.0
    doubled = np.rint(2 * st.rankdata(np.abs(d))).astype(np.int64)
    observed = int(doubled[d > 0].sum())
    ways = np.zeros(int(doubled.sum()) + 1)
    ways[0] = 1.0
    for r in doubled:
        shifted = np.zeros_like(ways)
        shifted[r:] = ways[:-r]
        ways = 0.5 * (ways + shifted)
    return float(min(1.0, ways[observed:].sum()))


def test_the_signed_rank_p_values_have_the_bits_of_the_plain_recursion():
    rng = np.random.default_rng(4)
    samples = [rng.integers(-4, 5, n) for n in (1, 2, 7, 30, 61, 400)]  # ties and zeros
    samples += [np.zeros(5), np.arange(1.0, 9.0), -np.arange(1.0, 9.0), [0.5, -0.25, 0.5]]
    for d in samples:
        assert S.signed_rank_greater(d)[1] == _plain_signed_rank_p(d)
    # all rows at once, as power draws them: rows with zeros, all zeros, one value
    rows = rng.integers(-3, 4, (500, 30)).astype(float)
    rows[:3] = 0.0
    rows[3] = 2.0
    rows[4, :29] = 0.0
    assert S.signed_rank_p_values(rows).tolist() == [_plain_signed_rank_p(d) for d in rows]
    assert S.signed_rank_p_values(rows[5:6] * 1e3).tolist() == [_plain_signed_rank_p(rows[5])]
    with pytest.raises(ValueError, match="samples must be a 2-D array"):
        S.signed_rank_p_values(rows[0])


def test_signed_rank_by_hand():
    # differences 1, 2, 3 all positive: W+ = 6 is the largest of 2^3 = 8 sign patterns
    assert S.signed_rank_greater([1, 2, 3]) == (6.0, 1 / 8, 3)
    # zeros are dropped; differences (1, -1): ranks tie at 1.5; W+ = 1.5, P(W+ >= 1.5) = 3/4
    assert S.signed_rank_greater([0, 1, -1]) == (1.5, 0.75, 2)
    assert S.signed_rank_greater([0, 0]) == (0.0, 1.0, 0)


def test_signed_rank_matches_scipy_exact_without_ties():
    d = np.array([1.5, -0.3, 2.2, 3.1, 0.7, -1.1, 4.0, 2.9, 0.2, 1.8])
    ref = st.wilcoxon(d, alternative="greater", method="exact")
    assert S.signed_rank_greater(d)[1] == pytest.approx(ref.pvalue)


def test_rank_biserial_by_hand():
    assert S.rank_biserial([1, 2, 3]) == 1.0
    assert S.rank_biserial([-1, -2]) == -1.0
    # ranks 1, 2, 3 with signs +, -, +: (1 + 3 - 2) / 6
    assert S.rank_biserial([1, -2, 3]) == pytest.approx(2 / 6)


def test_wilcoxon_greater_reports_everything():
    x = [10, 12, 9, 11, 13, 12, 10, 11]
    y = [9, 10, 9, 8, 12, 11, 10, 9]
    r = S.wilcoxon_greater(x, y)
    assert r.mean_difference == pytest.approx(np.mean(np.subtract(x, y)))
    assert r.n == 8 and r.n_nonzero == 6
    assert r.ci_low <= r.mean_difference <= r.ci_high
    assert 0 < r.p_value < 0.05
    assert "exact" in r.method
    assert S.wilcoxon_greater(x, y) == r  # seeded bootstrap


def test_success_summary_by_hand():
    s = S.success_summary([8, 10, 12], 50)
    assert (s["AVG"], s["MAX"], s["MIN"], s["STD"]) == (10.0, 12.0, 8.0, 2.0)
    assert (s["AVG%"], s["STD%"]) == (20.0, 4.0)


def test_power_grows_with_the_effect():
    rng = np.random.default_rng(1)
    d = rng.integers(-4, 5, 500)
    small = S.power(d, 0.2, draws=300)
    large = S.power(d, 3.0, draws=300)
    assert 0.0 <= small < large <= 1.0
    assert large > 0.95


@pytest.mark.parametrize("call", [
    lambda: S.success_summary([], 50),
    lambda: S.success_summary([1, 2], 0),
    lambda: S.wilcoxon_greater([1, 2], [1]),
    lambda: S.wilcoxon_greater([1, np.nan], [1, 2]),
    lambda: S.power([], 1.0),
])
def test_bad_inputs(call):
    with pytest.raises(ValueError):
        call()
