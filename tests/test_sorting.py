"""The kernels' stable index sort against numpy's."""

import numpy as np
import pytest

from keeperlab.kernels.sorting import stable_argsort


@pytest.mark.parametrize("n", [0, 1, 2, 3, 7, 25, 64, 65, 601])
def test_the_order_is_numpys_stable_order(n):
    rng = np.random.default_rng(n)
    for values in (rng.normal(size=n), rng.integers(0, 4, size=n).astype(float)):  # ties
        order = stable_argsort(values)
        assert order.dtype == np.int64
        np.testing.assert_array_equal(order, np.argsort(values, kind="stable"))


def test_a_strided_column_sorts_as_its_copy():
    table = np.random.default_rng(1).integers(0, 9, size=(40, 3)).astype(float)
    np.testing.assert_array_equal(stable_argsort(table[5:30, 1]),
                                  np.argsort(table[5:30, 1].copy(), kind="stable"))


def test_equal_keys_keep_their_index_order():
    np.testing.assert_array_equal(stable_argsort(np.array([2.0, 1.0, 2.0, 1.0, -0.0, 0.0])),
                                  [4, 5, 1, 3, 0, 2])
