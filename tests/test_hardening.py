"""Bad input gets a clear error naming the parameter: a table of bad calls across the public
API and the command line."""

import pickle

import numpy as np
import pytest

from keeperlab import (
    Convergence,
    SarsaKeeper,
    SarsaParams,
    TileCoder,
    Trial,
    TrialRules,
    evaluate,
    simulate,
    train,
)
from keeperlab.experiments import StudySettings
from keeperlab.stats import success_summary, wilcoxon_greater
from keeperlab.sweep import Sweep, grid

BAD_CALLS = [
    ("episodes", lambda: simulate("random", episodes=0)),
    ("episodes", lambda: simulate("random", episodes=-5)),
    ("episodes", lambda: simulate("random", episodes=2.5)),
    ("keeper", lambda: simulate("goalpost")),
    ("seed", lambda: simulate("random", seed=-1)),
    ("seed", lambda: simulate("random", seed="one")),
    ("rules", lambda: simulate("random", rules={"trial_time": 5})),
    ("ball_x_min", lambda: TrialRules(ball_x_min=-0.5)),
    ("ball_x_min", lambda: TrialRules(ball_x_min=float("nan"))),
    ("ball_y_min", lambda: TrialRules(ball_y_min=0.9, ball_y_max=0.1)),
    ("untouched_time", lambda: TrialRules(untouched_time=0)),
    ("trial_time", lambda: TrialRules(trial_time=-10)),
    ("offense_on_ball", lambda: TrialRules(offense_on_ball=-1)),
    ("noise", lambda: TrialRules(noise="yes")),
    ("action", lambda: Trial(seed=0).step(7)),
    ("width", lambda: TileCoder(variables=1, tilings=1, tiles=1, width=0.0)),
    ("width", lambda: TileCoder(variables=2, tilings=1, tiles=1, width=[0.5, -1.0])),
    ("tilings", lambda: TileCoder(variables=1, tilings=0, tiles=1)),
    ("values", lambda: TileCoder.paper().active(np.zeros((2, 3)))),
    ("values", lambda: TileCoder.paper().active([np.nan] * 6)),
    ("alpha", lambda: SarsaParams(alpha=-0.1)),
    ("lam", lambda: SarsaParams(lam=1.5)),
    ("lam", lambda: SarsaParams(lam=float("nan"))),
    ("epsilon", lambda: SarsaParams(epsilon=-0.01)),
    ("gamma", lambda: SarsaParams(gamma=2.0)),
    ("traces", lambda: SarsaParams(traces="eligible")),
    ("window", lambda: Convergence(window=0)),
    ("tolerance", lambda: Convergence(tolerance=-1.0)),
    ("max_episodes", lambda: Convergence(max_episodes=5)),
    ("weights", lambda: SarsaKeeper(weights=np.zeros((3, 24)))),
    ("weights", lambda: SarsaKeeper(weights=np.full((2, 24), np.inf))),
    ("params", lambda: train(params={"alpha": 0.1})),
    ("keeper", lambda: evaluate("sarsa")),
    ("epsilon", lambda: evaluate(SarsaKeeper(), epsilon=2.0)),
    ("strategies", lambda: StudySettings(strategies=("agent2d", "goalpost"))),
    ("experiments", lambda: StudySettings(experiments=0)),
    ("episodes", lambda: Sweep(episodes=0)),
    ("axes", lambda: grid(["sarsa"], 2, beta=[0.1])),
    ("alpha", lambda: grid(["sarsa"], 2, alpha=[5.0])),
    ("seeds", lambda: grid(["random"], [-3])),
    ("successes", lambda: success_summary([], 50)),
    ("paired", lambda: wilcoxon_greater([1, 2, 3], [1, 2])),
]


@pytest.mark.parametrize("parameter,call", BAD_CALLS, ids=[f"{i}-{p}" for i, (p, _) in
                                                           enumerate(BAD_CALLS)])
def test_bad_input_names_the_parameter(parameter, call):
    with pytest.raises(ValueError) as error:
        call()
    assert parameter in str(error.value)


def test_unreadable_weight_file_names_the_file(tmp_path):
    path = tmp_path / "weights.npz"
    np.savez(path, something=np.zeros(3))
    with pytest.raises(ValueError, match="weights.npz"):
        SarsaKeeper.load(path)


def _not_keepers(folder):
    """Files that are not keeperlab keepers, each of a kind numpy reads its own way."""
    for name, data in {"empty": b"", "text": b"not a keeper", "zip": b"PK\x03\x04broken",
                       "pickle": pickle.dumps({"weights": [1.0]})}.items():
        (folder / f"{name}.npz").write_bytes(data)
    np.savez(folder / "objects.npz", weights=np.array([{}], dtype=object), meta="{}")
    np.savez(folder / "bad-meta.npz", weights=np.zeros(3), meta="not json")
    np.save(folder / "bare.npy", np.zeros(3))
    return sorted(folder.iterdir())


def test_a_file_that_is_not_a_keeper_says_so_and_never_advises_unpickling(tmp_path):
    for path in _not_keepers(tmp_path):
        with pytest.raises(ValueError) as error:
            SarsaKeeper.load(path)
        assert f"{path.name}' is not a keeperlab Sarsa keeper" in str(error.value)
        assert "allow_pickle" not in str(error.value) and "unsafe" not in str(error.value)


def test_a_missing_weights_file_says_so(tmp_path):
    with pytest.raises(ValueError, match="does not exist"):
        SarsaKeeper.load(tmp_path / "nowhere.npz")


@pytest.mark.parametrize("args,word", [
    (("sweep", "--experiments", "0"), "--experiments"),
    (("sweep", "--strategies", "goalpost"), "--strategies"),
    (("sweep", "--strategies", "sarsa", "--lam", "3.0", "--experiments", "1"), "lam"),
    (("render", "--seed", "1"), "--out"),
    (("render", "--keeper", "sarsa", "--out", "x.gif"), "--keeper"),
])
def test_bad_command_lines(keeperlab_cli, args, word):
    run = keeperlab_cli(*args)
    assert run.returncode != 0
    assert word in run.stderr
