"""Shared fixtures."""

import numpy as np
import pytest

from keeperlab import TrialRules


@pytest.fixture
def rules():
    return TrialRules().to_array()


@pytest.fixture
def quiet_rules():
    """HFO --deterministic: no noise."""
    return TrialRules(noise=False).to_array()


@pytest.fixture
def rng():
    return np.random.default_rng(12345)
