"""The command line, as people and our own checks use it."""

import json
import pickle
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
def test_bad_arguments_exit_non_zero_naming_the_argument(keeperlab_cli, args, word):
    run = keeperlab_cli("simulate", *args)
    assert run.returncode != 0
    assert word in run.stderr


def test_the_entry_point_exits_with_argparses_status_and_message():
    # the in-process runs above stand for this: argparse's exit status 2 and its message
    run = keeperlab("simulate", "--episodes", "0")
    assert run.returncode == 2 and "--episodes" in run.stderr, run.stderr


def test_reproduce_refuses_no_jobs(keeperlab_cli):
    run = keeperlab_cli("reproduce", "--jobs", "0")
    assert run.returncode != 0 and "--jobs" in run.stderr


def test_compile_fills_the_cache_and_refuses_no_processes(keeperlab_cli):
    run = keeperlab("compile")
    assert run.returncode == 0, run.stderr
    assert "kernels compiled or loaded in" in run.stdout
    run = keeperlab_cli("compile", "--processes", "0")
    assert run.returncode != 0 and "--processes" in run.stderr


def test_train_then_simulate_sarsa(tmp_path):
    weights = tmp_path / "keeper.npz"
    run = keeperlab("train", "--seed", "1", "--out", str(weights), "--max-episodes", "40",
                    "--json")
    assert run.returncode == 0, run.stderr
    summary = json.loads(run.stdout)
    for key in ("episodes", "converged", "final_success_rate", "curve", "cycles", "seconds",
                "cycles_per_second"):
        assert key in summary
    assert summary["episodes"] == 40 and len(summary["curve"]) == 4
    assert weights.exists()
    run = keeperlab("simulate", "--keeper", "sarsa", "--weights", str(weights), "--episodes",
                    "10", "--json")
    assert run.returncode == 0, run.stderr
    assert json.loads(run.stdout)["episodes"] == 10


def test_simulate_agent2d():
    run = keeperlab("simulate", "--keeper", "agent2d", "--episodes", "10", "--json")
    assert run.returncode == 0, run.stderr
    assert sum(json.loads(run.stdout)["outcomes"].values()) == 10


@pytest.mark.parametrize("args,word", [
    (("simulate", "--keeper", "sarsa"), "--weights"),
    (("simulate", "--keeper", "sarsa", "--weights", "/nonexistent.npz"), "--weights"),
    (("simulate", "--keeper", "move", "--weights", "x.npz"), "--weights"),
    (("train", "--out", "x.npz", "--max-episodes", "5"), "--max-episodes"),
    (("train",), "--out"),
])
def test_bad_sarsa_arguments(keeperlab_cli, args, word):
    run = keeperlab_cli(*args)
    assert run.returncode != 0
    assert word in run.stderr


@pytest.mark.parametrize("args", [
    ("render", "--seed", "1"),
    ("train", "--max-episodes", "10"),
    ("sweep", "--experiments", "1", "--episodes", "1", "--strategies", "move", "--store", "{tmp}"),
], ids=lambda args: args[0])
def test_an_output_file_in_a_missing_folder_is_refused(keeperlab_cli, tmp_path, args):
    missing = tmp_path / "missing" / "folder" / "out.file"
    run = keeperlab_cli(*(a.format(tmp=tmp_path / "store") for a in args), "--out", str(missing))
    assert run.returncode != 0
    assert "--out" in run.stderr and "does not exist" in run.stderr, run.stderr
    assert not (tmp_path / "missing").exists() and not (tmp_path / "store").exists()


def test_a_pickle_as_weights_is_not_a_keeper_and_gets_no_unsafe_advice(tmp_path):
    path = tmp_path / "weights.npz"
    path.write_bytes(pickle.dumps({"weights": [1.0]}))
    run = keeperlab("simulate", "--keeper", "sarsa", "--weights", str(path))  # the real exit
    assert run.returncode != 0
    assert "weights.npz' is not a keeperlab Sarsa keeper" in run.stderr, run.stderr
    assert "allow_pickle" not in run.stderr and "unsafe" not in run.stderr
    assert "Traceback" not in run.stderr


def test_ablation_smoke_resumes_and_names_the_real_server_points(tmp_path):
    store = tmp_path / "ablation"
    run = keeperlab("ablation", "--smoke", "--store", str(store), "--no-progress")
    assert run.returncode == 0, run.stderr
    assert " 0 reused" in run.stdout and "the report's reading" in run.stdout
    again = keeperlab("ablation", "--smoke", "--store", str(store), "--no-progress",
                      "--real-server-points")
    assert again.returncode == 0, again.stderr
    points = json.loads(again.stdout)
    assert len(points) == 3 and points[0] == ["baseline: the report's reading", {}]


def test_the_parser_names_every_keeper_the_simulator_plays():
    from keeperlab.cli import KEEPER_NAMES
    from keeperlab.simulator import KEEPERS

    assert sorted(KEEPER_NAMES) == sorted(KEEPERS)


def test_the_parser_answers_without_loading_the_kernels():
    code = ("import sys; from keeperlab.cli import build_parser; build_parser(); "
            "print(sorted(m for m in sys.modules if m.startswith(('numba', 'keeperlab.kernels'))))")
    run = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         timeout=120, check=True)
    assert run.stdout.strip() == "[]"
