"""A stable index sort for the kernels.

``np.argsort(keys, kind="mergesort")`` compiled by numba brings numba's generic sort module
with it, compiled once per key layout: about 2 s of ``run_trials``' cold compile (measured),
for sorts of 25 shoot targets and a few hundred chain candidates. :func:`stable_argsort` is
the same order (ascending, ties in index order; the keys are finite) from a bottom-up merge
sort of a dozen lines.
"""

import numpy as np

from .jit import kernel


@kernel
def stable_argsort(keys):
    """Indices that sort the 1-d ``keys`` ascending, equal keys in their index order: what
    ``np.argsort(keys, kind="stable")`` returns for finite keys. Returns an int64 array."""
    n = keys.size
    src = np.arange(n)
    dst = np.empty(n, np.int64)
    width = 1
    while width < n:
        for lo in range(0, n, 2 * width):
            mid = min(lo + width, n)
            hi = min(lo + 2 * width, n)
            i, j = lo, mid
            for k in range(lo, hi):
                # the left run's key wins a tie: that keeps equal keys in index order
                if j >= hi or (i < mid and keys[src[i]] <= keys[src[j]]):
                    dst[k] = src[i]
                    i += 1
                else:
                    dst[k] = src[j]
                    j += 1
        src, dst = dst, src
        width *= 2
    return src
