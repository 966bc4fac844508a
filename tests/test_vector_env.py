"""The native vector env: what ``gymnasium.make_vec`` returns, the same trajectories as N
single envs with the same seeds (Gymnasium's SyncVectorEnv), and Gymnasium's vector-env
conventions (spaces, seeding, next-step autoreset, bad arguments)."""

import gymnasium
import numpy as np
import pytest
from gymnasium.utils.env_checker import data_equivalence
from gymnasium.vector import AutoresetMode, SyncVectorEnv

import keeperlab.envs  # noqa: F401  (registers keeperlab/Goalkeeper-v0)
from keeperlab import TrialRules
from keeperlab.envs import ENV_ID, GoalkeeperEnv, GoalkeeperVectorEnv


def make(num_envs, **kwargs):
    return gymnasium.make_vec(ENV_ID, num_envs=num_envs, vectorization_mode="vector_entry_point",
                              **kwargs)


def test_make_vec_returns_the_native_vector_env():
    envs = make(4)
    assert isinstance(envs.unwrapped, GoalkeeperVectorEnv)
    assert envs.num_envs == 4
    assert envs.metadata["autoreset_mode"] == AutoresetMode.NEXT_STEP


@pytest.mark.parametrize("rules,interval", [(TrialRules(), 1), (TrialRules(perception="full"), 3)])
def test_trajectories_are_those_of_single_envs_with_the_same_seeds(rules, interval):
    n, steps = 6, 400
    native = GoalkeeperVectorEnv(n, rules=rules, decision_interval=interval)
    single = SyncVectorEnv([lambda: GoalkeeperEnv(rules=rules, decision_interval=interval)] * n)
    actions = np.random.default_rng(0).integers(0, 2, (steps, n))
    assert data_equivalence(native.reset(seed=42), single.reset(seed=42), exact=True)
    ended = 0
    for action in actions:
        a, b = native.step(action), single.step(action)
        assert data_equivalence(a, b, exact=True)
        ended += int(a[2].sum())
    assert ended > n  # the run went through autoresets
    assert data_equivalence(native.reset(), single.reset(), exact=True)  # unseeded: carries on


def test_spaces_hold_what_the_env_returns():
    envs = GoalkeeperVectorEnv(3)
    obs, info = envs.reset(seed=0)
    assert envs.observation_space.contains(obs)
    for _ in range(100):
        obs, reward, terminated, truncated, info = envs.step(envs.action_space.sample())
        assert envs.observation_space.contains(obs)
        assert reward.shape == terminated.shape == truncated.shape == (3,)
        assert set(np.unique(reward)) <= {-1.0, 0.0, 1.0}


def test_seeded_resets_are_reproducible_and_seeds_differ():
    a, b = GoalkeeperVectorEnv(4), GoalkeeperVectorEnv(4)
    obs_a, _ = a.reset(seed=7)
    obs_b, _ = b.reset(seed=7)
    np.testing.assert_array_equal(obs_a, obs_b)
    assert len({tuple(row) for row in obs_a}) == 4  # seed + i differs per trial
    np.testing.assert_array_equal(a.reset(seed=[7, 8, 9, 10])[0], obs_a)


def test_the_step_after_an_end_resets_that_trial_only():
    envs = GoalkeeperVectorEnv(2)
    envs.reset(seed=3)
    terminated = np.zeros(2, dtype=bool)
    while not terminated.any():
        _, _, terminated, _, _ = envs.step(np.array([1, 1]))
    obs, reward, again, _, info = envs.step(np.array([1, 1]))
    done = int(np.argmax(terminated))
    assert reward[done] == 0.0 and not again[done] and info["outcome"][done] == "IN_GAME"
    assert not info["_cycle"][done] and info["_cycle"][1 - done]


@pytest.mark.parametrize("kwargs", [{"num_envs": 0}, {"observation": "hfo"},
                                    {"decision_interval": 0}, {"rules": "paper"}])
def test_bad_arguments_are_refused(kwargs):
    with pytest.raises(ValueError):
        GoalkeeperVectorEnv(**{"num_envs": 2, **kwargs})


def test_bad_actions_and_seeds_are_refused():
    envs = GoalkeeperVectorEnv(2)
    with pytest.raises(ValueError, match="seed"):
        envs.reset(seed=[1])
    envs.reset(seed=0)
    for actions in (np.array([0, 2]), np.array([0]), np.array([[0, 1]])):
        with pytest.raises(ValueError, match="actions"):
            envs.step(actions)
