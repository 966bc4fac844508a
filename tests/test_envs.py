"""The Gymnasium environment: Gymnasium's own checker, a two-env determinism rollout,
rendering, and its arguments."""

import warnings

import gymnasium
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import keeperlab.envs  # noqa: F401  (registers keeperlab/Goalkeeper-v0)
from keeperlab.envs import ENV_ID, GoalkeeperEnv


@pytest.mark.parametrize("observation", ["paper", "hfo"])
def test_gymnasium_checker_passes_without_warnings(observation):
    env = gymnasium.make(ENV_ID, observation=observation)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        check_env(env.unwrapped)
        obs, info = env.reset(seed=3)
        for _ in range(20):  # through make()'s passive checker
            obs, reward, terminated, truncated, info = env.step(env.action_space.sample())
            assert env.observation_space.contains(obs)
            if terminated:
                env.reset()


def test_two_envs_roll_out_identically_for_50_steps():
    a, b = gymnasium.make(ENV_ID), gymnasium.make(ENV_ID)
    obs_a, _ = a.reset(seed=42)
    obs_b, _ = b.reset(seed=42)
    actions = np.random.default_rng(0).integers(0, 2, 50)
    for action in actions:
        np.testing.assert_array_equal(obs_a, obs_b)
        obs_a, r_a, t_a, _, i_a = a.step(int(action))
        obs_b, r_b, t_b, _, i_b = b.step(int(action))
        assert (r_a, t_a, i_a) == (r_b, t_b, i_b)
        if t_a:
            obs_a, _ = a.reset()
            obs_b, _ = b.reset()


def test_episode_ends_with_an_hfo_outcome_and_the_paper_reward():
    env = gymnasium.make(ENV_ID)
    env.reset(seed=1)
    terminated = False
    while not terminated:
        _, reward, terminated, truncated, info = env.step(1)
        assert not truncated
    assert info["outcome"] in {"GOAL", "CAPTURED_BY_DEFENSE", "OUT_OF_BOUNDS", "OUT_OF_TIME"}
    assert reward == (-1.0 if info["outcome"] == "GOAL" else 1.0)


def test_rgb_rendering():
    env = gymnasium.make(ENV_ID, render_mode="rgb_array")
    env.reset(seed=0)
    frame = env.render()
    assert frame.ndim == 3 and frame.shape[2] == 3 and frame.dtype == np.uint8
    assert frame.std() > 0


def test_decision_interval_plays_several_cycles():
    env = GoalkeeperEnv(decision_interval=5)
    env.reset(seed=2)
    _, _, terminated, _, info = env.step(0)
    # the first decision comes after HFO's NOOP steps at the trial's start
    assert terminated or info["cycle"] == env.rules.agent_start_noops + 5


@pytest.mark.parametrize("kwargs,word", [
    (dict(observation="pixels"), "observation"),
    (dict(decision_interval=0), "decision_interval"),
    (dict(render_mode="human"), "render_mode"),
    (dict(rules={"trial_time": 10}), "rules"),
])
def test_bad_arguments(kwargs, word):
    with pytest.raises(ValueError, match=word):
        GoalkeeperEnv(**kwargs)


def test_bad_action():
    env = GoalkeeperEnv()
    env.reset(seed=0)
    with pytest.raises(ValueError, match="action"):
        env.step(2)
