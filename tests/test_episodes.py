"""Episodes a person can watch: frame size and content, the GIF's frames, timing and size,
and the Gymnasium env's rgb_array render."""

import gymnasium
import numpy as np
import pytest
from PIL import Image

import keeperlab.envs  # noqa: F401  (registers the env)
from keeperlab import KeeperAction
from keeperlab import episodes as ep
from keeperlab.envs import ENV_ID
from keeperlab.simulator import record_trial


@pytest.fixture(scope="module")
def trial():
    return record_trial(KeeperAction.AGENT2D, seed=3)


def test_status_names_the_cycle_and_the_outcome():
    assert ep.status(12) == "cycle 12 · in play"
    assert ep.status(12.0, "IN_GAME") == "cycle 12 · in play"
    assert ep.status(87, "CAPTURED_BY_DEFENSE") == "cycle 87 · CAPTURED BY DEFENSE"


def test_frame_indices_keep_the_last_state():
    assert ep.frame_indices(7, 3) == [0, 3, 6]
    assert ep.frame_indices(8, 3) == [0, 3, 6, 7]


def test_a_frame_is_readable_size_and_shows_the_trails(trial):
    states, outcome = trial
    first = ep.render_frame(states[:1])
    last = ep.render_frame(states, outcome.name)
    assert first.shape == last.shape == (800, 640, 3) and last.dtype == np.uint8
    assert np.any(first != last)
    colour = ep.OUTCOME_COLOURS.get(outcome.name, ep.SAVE_COLOUR)
    headline = last[60:110]  # the outcome's colour is drawn in the headline only
    rgb = tuple(int(colour[k:k + 2], 16) for k in (1, 3, 5))
    assert np.all(headline == rgb, axis=-1).any()


def test_the_gif_plays_every_other_cycle_and_holds_the_outcome(trial, tmp_path):
    states, outcome = trial
    path = ep.episode_gif(states, outcome.name, tmp_path / "trial.gif", every=2, fps=10)
    with Image.open(path) as gif:
        assert gif.size == (640, 800)
        assert gif.n_frames == len(ep.frame_indices(len(states), 2))
        assert gif.info["loop"] == 0
        gif.seek(gif.n_frames - 1)
        assert gif.info["duration"] == 1000 * ep.HOLD_S
    assert path.stat().st_size < 300_000


def test_the_gif_is_byte_stable(trial, tmp_path):
    states, outcome = trial
    a = ep.episode_gif(states[:9], outcome.name, tmp_path / "a.gif")
    b = ep.episode_gif(states[:9], outcome.name, tmp_path / "b.gif")
    assert a.read_bytes() == b.read_bytes()


def test_the_env_renders_the_trial_so_far_and_its_outcome():
    env = gymnasium.make(ENV_ID, render_mode="rgb_array")
    env.reset(seed=0)
    start = env.render()
    terminated = False
    while not terminated:
        _, _, terminated, _, info = env.step(1)
    end = env.render()
    assert start.shape == end.shape == (800, 640, 3)
    assert np.any(start != end)
    rgb = ep.OUTCOME_COLOURS.get(info["outcome"], ep.SAVE_COLOUR)
    rgb = tuple(int(rgb[k:k + 2], 16) for k in (1, 3, 5))
    assert np.all(end[60:110] == rgb, axis=-1).any()
    assert not np.all(start[60:110] == rgb, axis=-1).any()
