"""The kernels' dispatcher: one overload per argument type, a constant included; compiled
without numba's LLVM-lock timer, which numba's own compiles keep."""

import numba
from numba.core import event
from numba.core.caching import NullCache

from keeperlab.kernels import jit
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


class _Count(event.Listener):
    def __init__(self):
        self.starts = 0

    def on_start(self, event):
        self.starts += 1

    def on_end(self, event):
        pass


def _llvm_lock_events(compile_it):
    counter = _Count()
    with event.install_listener("numba:llvm_lock", counter):
        compile_it()
    return counter.starts


def test_a_kernel_compiles_without_numbas_llvm_lock_timer_and_numba_keeps_it():
    before = jit._numbas_llvm_lock_timer()
    assert len(before) == 1  # numba's pair, registered at its import

    @_uncached
    def _kernel_cube(x):
        return x * x * x

    def _numba_cube(x):
        return x * x * x

    assert _llvm_lock_events(lambda: _kernel_cube(2.0)) == 0
    assert jit._numbas_llvm_lock_timer() == before  # put back after the compile
    assert _llvm_lock_events(lambda: numba.njit(_numba_cube)(2.0)) > 100
