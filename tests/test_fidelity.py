"""The simulator stays as close to the real HFO server as the validation report records.

For each keeper, the report's simulated trials (the same count and seeds as
``notebooks/validation.ipynb``) are played again; their success rate must lie within the
real server's rate +- the larger of 3 points and the gap the committed report documents
(``data/validation/outcomes.csv``). A change to the kernels that moves a keeper further from
the real server fails here until the validation report is regenerated and explains it."""

import numpy as np
import pandas as pd
import pytest

from keeperlab import registry, simulate
from keeperlab.reference import data
from keeperlab.validation import KEEPERS

OUTCOMES = registry.REPOSITORY / "data" / "validation" / "outcomes.csv"
PARAMETERS = registry.BY_ID["validation"].full


@pytest.fixture(scope="module")
def committed():
    return pd.read_csv(OUTCOMES).set_index(["system", "keeper"])


@pytest.mark.parametrize("k,keeper", list(enumerate(KEEPERS)))
def test_each_keeper_stays_within_its_documented_gap(committed, k, keeper):
    real = data.keeper_trials(keeper)
    real_rate = 100.0 * float((real.outcome != "GOAL").mean())
    assert committed.loc[("real", keeper), "success %"] == pytest.approx(real_rate)
    recorded_gap = abs(committed.loc[("simulator", keeper), "success %"] - real_rate)
    # The CSV keeps six decimals; 1e-3 points is far below one trial (100/1500 points).
    window = max(3.0, recorded_gap) + 1e-3
    seed = np.random.SeedSequence(PARAMETERS["master_seed"], spawn_key=(k,))
    result = simulate(keeper, PARAMETERS["trials"], seed)
    assert abs(100.0 * result.success_rate - real_rate) <= window, (
        f"{keeper}: simulator {100 * result.success_rate:.1f} %, real server {real_rate:.1f} %, "
        f"allowed gap {window:.1f} points (regenerate paper/validation.md and explain the change)")
