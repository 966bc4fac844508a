"""Sweeps: the same numbers with any executor (serial, processes, a local Dask cluster);
resuming after a kill; corrupt and foreign store files are reported."""

import json
import os
import signal
import subprocess
import sys
import time
from concurrent.futures import ProcessPoolExecutor

import pytest

from keeperlab.sweep import ResultStore, StoreError, Sweep, grid, jobs, run_sweep

SWEEP = Sweep(episodes=4, master_seed=5)


def small_points():
    return grid(["agent2d", "random"], 4)


def test_grid_multiplies_only_sarsa_points():
    points = grid(["random", "sarsa"], 2, alpha=[0.1, 0.2], lam=[0.5])
    assert len(points) == 2 + 2 * 2
    assert {p.settings for p in points if p.strategy == "sarsa"} == {
        (("alpha", 0.1), ("lam", 0.5)), (("alpha", 0.2), ("lam", 0.5))}


def test_jobs_hold_each_sarsa_point_alone_and_the_others_by_their_episodes():
    points = grid(["agent2d", "sarsa", "random"], 3)
    cut = jobs(points, episodes=50, job_episodes=120)
    assert [p for job in cut for p in job if p.strategy != "sarsa"] == \
        [p for p in points if p.strategy != "sarsa"]
    assert [job for job in cut if job[0].strategy == "sarsa"] == \
        [(p,) for p in points if p.strategy == "sarsa"]
    assert [len(job) for job in cut if job[0].strategy != "sarsa"] == [3, 3]
    assert [len(job) for job in jobs(points[:4], episodes=50, job_episodes=1)] == [1] * 4
    for bad in (0, 2.5, True):
        with pytest.raises(ValueError, match="job_episodes must be a positive integer"):
            run_sweep(points[:1], SWEEP, executor=None, job_episodes=bad)
        with pytest.raises(ValueError, match="^episodes must be a positive integer"):
            jobs(points, episodes=bad)


def test_process_pool_and_dask_match_serial():
    distributed = pytest.importorskip("distributed")
    serial = run_sweep(small_points(), SWEEP).table
    sizes = (4, 8, 1000)  # episodes a job: a point, two, all eight
    with ProcessPoolExecutor(2) as pool:
        for size in sizes:
            assert run_sweep(small_points(), SWEEP, executor=pool,
                             job_episodes=size).table.equals(serial)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster, \
            distributed.Client(cluster) as client:
        for size in sizes:
            assert run_sweep(small_points(), SWEEP, executor=client.get_executor(),
                             job_episodes=size).table.equals(serial)


def test_a_pool_stores_every_point_of_its_jobs(tmp_path):
    with ProcessPoolExecutor(2) as pool:
        first = run_sweep(small_points(), SWEEP, store=tmp_path, executor=pool, job_episodes=12)
    assert (first.computed, len(list(tmp_path.glob("*.json")))) == (8, 8)
    again = run_sweep(small_points(), SWEEP, store=tmp_path)
    assert (again.computed, again.reused) == (0, 8) and again.table.equals(first.table)


def test_rerun_reuses_the_store(tmp_path):
    first = run_sweep(small_points()[:3], SWEEP, store=tmp_path)
    assert (first.computed, first.reused) == (3, 0)
    second = run_sweep(small_points(), SWEEP, store=tmp_path)
    assert (second.computed, second.reused) == (5, 3)
    assert second.table.equals(run_sweep(small_points(), SWEEP).table)


def test_a_killed_run_loses_nothing_that_finished(tmp_path):
    store = tmp_path / "store"
    command = [sys.executable, "-m", "keeperlab", "sweep", "--strategies", "agent2d", "random",
               "--experiments", "40", "--episodes", "20", "--seed", "5", "--store", str(store),
               "--no-progress"]
    process = subprocess.Popen(command, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.time() + 300
    while time.time() < deadline and len(list(store.glob("*.json"))) < 5:
        time.sleep(0.1)
    os.kill(process.pid, signal.SIGKILL)
    process.wait()
    done = len(list(store.glob("*.json")))
    assert 5 <= done < 80
    resumed = subprocess.run(command + ["--json"], capture_output=True, text=True, timeout=600)
    assert resumed.returncode == 0, resumed.stderr
    summary = json.loads(resumed.stdout)
    assert summary["reused"] >= done and summary["computed"] == 80 - summary["reused"]
    full = run_sweep(grid(["agent2d", "random"], 40), Sweep(episodes=20, master_seed=5))
    again = run_sweep(grid(["agent2d", "random"], 40), Sweep(episodes=20, master_seed=5),
                      store=store)
    assert again.computed == 0 and again.table.equals(full.table)


def test_corrupt_file_is_reported(tmp_path):
    run_sweep(small_points()[:2], SWEEP, store=tmp_path)
    victim = sorted(tmp_path.glob("*.json"))[0]
    victim.write_text("{not json")
    with pytest.raises(StoreError, match=victim.name):
        run_sweep(small_points(), SWEEP, store=tmp_path)


def test_foreign_file_is_reported(tmp_path):
    run_sweep(small_points()[:1], SWEEP, store=tmp_path)
    (path,) = tmp_path.glob("*.json")
    record = json.loads(path.read_text())
    record["key"]["episodes"] = 999  # written for another sweep
    path.write_text(json.dumps(record))
    with pytest.raises(StoreError):
        run_sweep(small_points(), SWEEP, store=tmp_path)


def test_another_code_version_is_not_reused(tmp_path, monkeypatch):
    store = ResultStore(tmp_path)
    point = small_points()[0]
    key = SWEEP.key(point)
    store.save(key, {"x": 1})
    monkeypatch.setattr("keeperlab.sweep.CODE_FINGERPRINT", "another-version")
    assert store.load(SWEEP.key(point)) is None  # another file name: computed afresh


def test_the_command_line_sends_jobs_of_the_episodes_asked_for(keeperlab_cli, tmp_path):
    from keeperlab import cli, sweep

    assert cli.JOB_EPISODES == sweep.JOB_EPISODES  # the parser's default, written twice
    args = ("sweep", "--strategies", "move", "--experiments", "4", "--episodes", "3",
            "--store", str(tmp_path / "store"), "--workers", "2", "--json")
    run = keeperlab_cli(*args, "--job-episodes", "0")
    assert run.returncode != 0 and "--job-episodes" in run.stderr
    run = keeperlab_cli(*args, "--job-episodes", "6")
    assert run.returncode == 0, run.stderr
    assert json.loads(run.stdout)["computed"] == 4
    again = run_sweep(grid(["move"], 4), Sweep(episodes=3, master_seed=0), store=tmp_path / "store")
    assert again.reused == 4
