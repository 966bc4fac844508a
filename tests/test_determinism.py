"""Same seed, same numbers: cycle-by-cycle determinism, the stepping API against the compiled
trial loop, and the pure-Python kernels against the compiled ones."""

import json
import os
import subprocess
import sys

import numpy as np
import pytest

from keeperlab import KeeperAction, Outcome, Trial, simulate


def rollout(seed, cycles=50, action=KeeperAction.INTERCEPT):
    trial = Trial(seed=seed)
    states = []
    for _ in range(cycles):
        if trial.step(action) is not Outcome.IN_GAME:
            trial.reset()
        states.append(trial.state)
    return np.array(states)


def test_two_runs_with_one_seed_are_identical_cycle_by_cycle():
    np.testing.assert_array_equal(rollout(7), rollout(7))


def test_different_seeds_differ():
    assert not np.array_equal(rollout(7), rollout(8))


def test_simulate_is_reproducible():
    a = simulate("random", episodes=30, seed=11)
    b = simulate("random", episodes=30, seed=11)
    np.testing.assert_array_equal(a.outcomes, b.outcomes)
    np.testing.assert_array_equal(a.cycles, b.cycles)


@pytest.mark.parametrize("keeper,action", [("move", KeeperAction.MOVE),
                                           ("intercept", KeeperAction.INTERCEPT)])
def test_stepping_api_matches_the_compiled_trial_loop(keeper, action):
    result = simulate(keeper, episodes=8, seed=5)
    trial = Trial(seed=5)
    outcomes, cycles = [], []
    for _ in range(8):
        while trial.step(action) is Outcome.IN_GAME:
            pass
        outcomes.append(int(trial.outcome))
        cycles.append(trial.cycle)
        trial.reset()
    assert outcomes == result.outcomes.tolist()
    assert cycles == result.cycles.tolist()


PURE_PYTHON_RUN = """
import json
from keeperlab import SarsaKeeper, SarsaParams, evaluate, simulate
out = {}
for keeper in ("move", "intercept", "random", "agent2d", "noop"):
    r = simulate(keeper, episodes=2, seed=3)
    out[keeper] = [r.outcomes.tolist(), r.cycles.tolist(), r.decisions.tolist()]
for representation in ("tiles", "table"):
    keeper = SarsaKeeper(params=SarsaParams(representation=representation))
    r = evaluate(keeper, episodes=2, seed=3, learn=True, epsilon=0.1)
    out["sarsa-" + representation] = [r.outcomes.tolist(), r.cycles.tolist(),
                                      float(abs(keeper.weights).sum())]
print(json.dumps(out))
"""


def test_pure_python_kernels_match_the_compiled_run_for_every_keeper():
    compiled = subprocess.run([sys.executable, "-c", PURE_PYTHON_RUN], check=True,
                              capture_output=True, text=True, timeout=600).stdout
    env = dict(os.environ, NUMBA_DISABLE_JIT="1")
    pure = subprocess.run([sys.executable, "-c", PURE_PYTHON_RUN], env=env, check=True,
                          capture_output=True, text=True, timeout=600).stdout
    assert json.loads(pure) == json.loads(compiled)
