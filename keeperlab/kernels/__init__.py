"""numba kernels: the simulator's compiled core.

Everything here is ``@njit(cache=True)`` code over flat ``float64`` arrays (layouts in
:mod:`.state`, :mod:`.params` and :mod:`.commands`). Nothing here validates input or touches
global random state: the Python API in :mod:`keeperlab.simulator` validates, and every kernel
that draws random numbers takes a ``numpy.random.Generator``.
"""
