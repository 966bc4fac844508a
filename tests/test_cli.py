"""The command line, as people and our own checks use it."""

import json
import subprocess
import sys

import pytest


def keeperlab(*args):
    return subprocess.run([sys.executable, "-m", "keeperlab", *args], capture_output=True,
                          text=True, timeout=600)


def test_simulate_json():
    run = keeperlab("simulate", "--keeper", "intercept", "--episodes", "20", "--seed", "2",
                    "--json")
    assert run.returncode == 0, run.stderr
    summary = json.loads(run.stdout)
    for key in ("episodes", "outcomes", "success_rate", "mean_cycles", "median_cycles",
                "cycles_per_second"):
        assert key in summary
    assert summary["episodes"] == 20
    assert set(summary["outcomes"]) == {"GOAL", "CAPTURED_BY_DEFENSE", "OUT_OF_BOUNDS",
                                        "OUT_OF_TIME"}
    assert sum(summary["outcomes"].values()) == 20
    saves = 20 - summary["outcomes"]["GOAL"]
    assert summary["success_rate"] == pytest.approx(saves / 20)
    assert summary["cycles_per_second"] > 0


def test_simulate_text():
    run = keeperlab("simulate", "--episodes", "5")
    assert run.returncode == 0
    assert "success rate" in run.stdout


@pytest.mark.parametrize("args,word", [
    (("--episodes", "0"), "--episodes"),
    (("--episodes", "-3"), "--episodes"),
    (("--episodes", "many"), "--episodes"),
    (("--keeper", "wall"), "--keeper"),
    (("--seed", "-1"), "--seed"),
])
def test_bad_arguments_exit_non_zero_naming_the_argument(args, word):
    run = keeperlab("simulate", *args)
    assert run.returncode != 0
    assert word in run.stderr
