"""The tile coder: the paper's Fig. 4 example, its setting, and properties (hypothesis)."""

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from keeperlab import TileCoder


def test_paper_fig4_example():
    coder = TileCoder(variables=1, tilings=2, tiles=4, width=0.25, low=0.0, high=1.0,
                      offsets=[0.0, 0.15])
    assert coder.encode([0.2]).tolist() == [1, 0, 0, 0, 1, 0, 0, 0]
    assert coder.encode([0.3]).tolist() == [0, 1, 0, 0, 1, 0, 0, 0]


def test_paper_setting():
    coder = TileCoder.paper()
    assert coder.n_features == 24
    assert coder.arrays()[2][0] == pytest.approx([0.0, 1.3 / 3, 2.6 / 3, 1.3])
    # -1 is in the first tile only, 0 in the middle two, 1 in the last one
    bits = coder.encode(np.array([-1.0, 0.0, 1.0, -0.4, 0.2, 0.9]))
    assert bits.reshape(6, 4).tolist() == [[1, 0, 0, 0], [0, 1, 1, 0], [0, 0, 0, 1],
                                           [1, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]


def test_joint_table_indexes_every_code_combination():
    coder = TileCoder.paper()
    # 7 codes inside [-1, 1] plus "no tile" outside, per variable
    assert coder.n_joint_states == 8**6
    rng = np.random.default_rng(0)
    seen = {}
    for _ in range(2000):
        x = rng.uniform(-1, 1, 6)
        index = coder.joint_index(x)
        assert 0 <= index < coder.n_joint_states
        code = tuple(coder.encode(x))
        assert seen.setdefault(index, code) == code  # one index, one code


@pytest.mark.parametrize("bad", [
    dict(variables=0, tilings=1, tiles=1),
    dict(variables=1, tilings=-1, tiles=1),
    dict(variables=1, tilings=1, tiles=1, width=0.0),
    dict(variables=1, tilings=1, tiles=1, width=-0.5),
    dict(variables=1, tilings=1, tiles=1, low=1.0, high=0.0),
    dict(variables=2, tilings=2, tiles=1, offsets=[[0.0, 0.1, 0.2]]),
    dict(variables=1, tilings=1, tiles=1, width=float("nan")),
])
def test_bad_settings_name_the_parameter(bad):
    with pytest.raises(ValueError) as error:
        TileCoder(**bad)
    assert any(name in str(error.value) for name in bad)


def test_bad_values():
    coder = TileCoder.paper()
    with pytest.raises(ValueError, match="values"):
        coder.active([0.0] * 5)
    with pytest.raises(ValueError, match="values"):
        coder.active([np.nan] * 6)


coders = st.builds(
    lambda tilings, tiles, width: TileCoder(variables=1, tilings=tilings, tiles=tiles,
                                            width=width, low=-1.0, high=1.0),
    st.integers(1, 8), st.integers(1, 6), st.floats(0.05, 1.0),
)


@given(coder=coders, x=st.floats(-1.0, 1.0))
def test_one_active_tile_per_covering_tiling(coder, x):
    low, width, offsets, *_ = coder.arrays()
    positions = [(x - low[0] - o) / width[0] for o in offsets[0]]
    covering = [0.0 <= position <= coder.tiles for position in positions]
    active = coder.active([x])
    assert len(active) == sum(covering)
    assert np.all((active >= 0) & (active < coder.n_features))
    tilings_hit = active // coder.tiles
    assert len(set(tilings_hit.tolist())) == len(active)


@given(x=st.floats(-1.0, 1.0), shift=st.floats(0.0, 1.0))
def test_a_small_shift_changes_at_most_one_tiling(x, shift):
    coder = TileCoder(variables=1, tilings=4, tiles=8, width=0.25, low=-1.0, high=1.0,
                      offsets=[0.0, 0.0625, 0.125, 0.1875])
    step = 0.0625 * shift * 0.999
    y = min(x + step, 1.0)
    before = coder.encode([x]).reshape(4, 8)
    after = coder.encode([y]).reshape(4, 8)
    changed = sum(not np.array_equal(a, b) for a, b in zip(before, after, strict=True))
    assert changed <= 1
