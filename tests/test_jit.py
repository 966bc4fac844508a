"""The kernels' dispatcher: one overload per argument type, a constant included."""

import numba
from numba.core.caching import NullCache

from keeperlab.kernels.jit import kernel


def _uncached(function):
    """:func:`kernel` without its disk cache: an overload loaded from a warm cache would
    compile nothing below it, and the test would count no overloads at all."""
    dispatcher = kernel(function)
    dispatcher._cache = NullCache()
    return dispatcher


@_uncached
def _scaled(x, k):
    return x * k


@_uncached
def _with_a_constant(x, k, flag):
    return _scaled(x, 2) + _scaled(x, k) + (1.0 if flag else 0.0)


@_uncached
def _flagged(x):
    return _with_a_constant(x, 3, True) + _with_a_constant(x, 3, False)


def test_a_constant_argument_compiles_no_overload_of_its_own():
    assert _flagged(1.5) == 2 * 7.5 + 1.0
    # numba would type the 2 and the True as literals and compile an overload for each
    assert _scaled.signatures == [(numba.float64, numba.int64)]
    assert _with_a_constant.signatures == [(numba.float64, numba.int64, numba.boolean)]
