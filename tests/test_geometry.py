"""Vector lengths as the real server and librcsc compute them."""

import math

import numpy as np

from keeperlab.kernels.geometry import norm


def test_norm_is_the_square_root_of_the_squares():
    """rcssserver's PVector::r and librcsc's Vector2D::r: sqrt(x * x + y * y), not hypot,
    which rounds other last bits in a share of these very pairs."""
    rng = np.random.default_rng(7)
    x, y = rng.uniform(-60.0, 60.0, 20_000), rng.uniform(-40.0, 40.0, 20_000)
    ours = np.array([norm(a, b) for a, b in zip(x, y, strict=True)])
    assert np.array_equal(ours, np.sqrt(x * x + y * y))
    assert np.any(ours != np.hypot(x, y))  # the pairs tell the two apart
    assert norm(3.0, -4.0) == 5.0 and norm(0.0, -0.0) == 0.0
    assert math.isnan(norm(np.nan, 1.0)) and norm(np.inf, 1.0) == np.inf


def test_the_python_norm_is_the_compiled_one():
    """Under NUMBA_DISABLE_JIT the kernel runs as Python, with the same arithmetic."""
    rng = np.random.default_rng(9)
    for x, y in zip(rng.uniform(-60, 60, 2000), rng.uniform(-40, 40, 2000), strict=True):
        assert norm.py_func(x, y) == norm(x, y)
