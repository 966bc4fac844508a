"""Series of real-HFO blocks, resumable, and their collection into ``data/reference/``.

A *series* is a folder ``ROOT/NAME/`` of blocks ``seed<N>/`` (one HFO launch each,
:func:`keeperlab.reference.launcher.run_block`). :func:`run_series` plays seeds upward from
``first_seed`` until the series holds ``blocks`` complete blocks: a finished block is never
played again, so an interrupted series goes on where it stopped, and a block the server
stalled in keeps the trials it logged while the series adds a seed to make up for it.

:func:`train_sarsa` is keeperlab's Sarsa(lambda) keeper learning on the server, block after
block from a checkpoint, until the simulator's own convergence rule
(:class:`keeperlab.convergence.Convergence`) is met on the trials the learner saw; evaluation is an
ordinary series of the ``sarsa`` keeper, greedy, learning off.

:func:`collect` reduces the run folders to the committed reference data (see
:mod:`keeperlab.reference.data` for its layout).
"""

import csv
import json
import platform
import re
import time
from pathlib import Path

import numpy as np
import pandas as pd

from ..store import write_bytes, write_csv, write_json
from . import logs
from .launcher import AGENT2D, KEEPERS, hfo_launcher, run_block

HFO_COMMITS = {"LARG/HFO": "b8b2a1d", "mhauskn/rcssserver": "82212ee", "mhauskn/librcsc": "d222758"}
AGENT_START_OFFSET = 2  # cycles from a trial's start to the agent's first action (HFO.cpp:147)
AGENT_STATUS = {"Goal": "GOAL", "CapturedByDefense": "CAPTURED_BY_DEFENSE",
                "OutOfBounds": "OUT_OF_BOUNDS", "OutOfTime": "OUT_OF_TIME"}


def _block_record(folder):
    path = Path(folder) / "block.json"
    return json.loads(path.read_text()) if path.exists() else None


def series_blocks(folder):
    """The finished blocks of a series folder, by seed, with ``trials_logged`` and
    ``complete`` counted from the server's trial log itself (the server may still be writing
    it as the launcher exits)."""
    blocks = {}
    for block in sorted(Path(folder).glob("seed*")):
        record = _block_record(block)
        match = re.fullmatch(r"seed(\d+)", block.name)
        if record is not None and match:
            logged = len(logs.read_trial_log(block / "incomplete.hfo"))
            record.update(trials_logged=logged, complete=logged == record["trials_requested"])
            blocks[int(match.group(1))] = record
    return blocks


def run_series(hfo_home, keeper, folder, blocks=30, trials=50, first_seed=1, record=False,
               stall_s=30.0, agent_options=(), log=print, max_seeds=None):
    """Play blocks of ``trials`` trials (seeds ``first_seed``, ``first_seed + 1``, ...) into
    ``folder`` until it holds ``blocks`` complete blocks. Returns the blocks by seed."""
    if keeper not in KEEPERS:
        raise ValueError(f"keeper must be one of {list(KEEPERS)}, got {keeper!r}")
    hfo_launcher(hfo_home)
    folder = Path(folder)
    max_seeds = max_seeds or 3 * blocks
    seed = first_seed
    while seed < first_seed + max_seeds:
        done = series_blocks(folder)
        complete = sum(1 for b in done.values() if b["complete"] and b["trials_requested"] == trials)
        if complete >= blocks:
            return done
        if seed not in done:
            block = run_block(hfo_home, keeper, seed, trials, folder / f"seed{seed}",
                              record=record, stall_s=stall_s, agent_options=agent_options)
            log(f"{folder.name} seed {seed}: {block['trials_logged']}/{trials} trials, "
                f"{block['wall_s']:.1f} s, watchdog: {block['watchdog']}")
        seed += 1
    raise RuntimeError(f"{folder}: fewer than {blocks} complete blocks after {max_seeds} seeds")


def agent_rows(folder):
    path = Path(folder) / "agent.csv"
    if not path.exists():
        return []
    with open(path) as handle:
        return list(csv.DictReader(handle))


def align_agent(server, agent, tolerance=3):
    """Pair the keeper agent's trials with the server's, in order: the agent can miss a
    trial of a cycle or two (it never sees its status). A pair matches when the outcomes are
    equal and the agent's steps are within ``tolerance`` of the server's cycles. Returns the
    list of (server index, agent index) pairs."""
    def same(i, j):
        return (AGENT_STATUS.get(agent[j]["status"]) == server[i].outcome
                and abs(int(agent[j]["steps"]) - server[i].cycles) <= tolerance)
    pairs, i, j = [], 0, 0
    while i < len(server) and j < len(agent):
        if same(i, j):
            pairs.append((i, j))
            i += 1
            j += 1
        elif i + 1 < len(server) and same(i + 1, j):
            i += 1
        elif j + 1 < len(agent) and same(i, j + 1):
            j += 1
        else:
            i += 1
            j += 1
    return pairs


# --- Sarsa on the real server ------------------------------------------------------------
def learner_outcomes(folder):
    """The outcomes a Sarsa learner saw, block after block of a training folder."""
    outcomes = []
    for seed in sorted(series_blocks(folder)):
        outcomes += [AGENT_STATUS[r["status"]] for r in agent_rows(Path(folder) / f"seed{seed}")
                     if r["status"] in AGENT_STATUS]
    return outcomes


def train_sarsa(hfo_home, folder, seed, convergence=None, trials=100, stall_s=30.0, log=print,
                params=None):
    """Train keeperlab's Sarsa keeper on the real server into ``folder`` (blocks of ``trials``
    trials, seeds ``1000 * seed + k``, the learner's generator seeded with ``seed``) until
    ``convergence`` holds on the trials the learner saw, or its ``max_episodes``. The keeper
    is ``folder/keeper.npz``, learning with ``params`` (SarsaParams; default the paper's).
    Returns (episodes, converged)."""
    from ..convergence import Convergence, convergence_point

    convergence = convergence or Convergence()
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    checkpoint = folder / "keeper.npz"
    block_seed = 1000 * seed
    while True:
        seen = learner_outcomes(folder)
        successes = np.array([o != "GOAL" for o in seen], dtype=bool)
        stop = convergence_point(successes, convergence)
        if stop is not None or len(seen) >= convergence.max_episodes:
            return len(seen), stop is not None
        block_seed += 1
        if block_seed in series_blocks(folder):
            continue
        block = run_block(hfo_home, "sarsa", block_seed, trials, folder / f"seed{block_seed}",
                          stall_s=stall_s, agent_options=("--checkpoint", str(checkpoint),
                                                          "--learn", *_params_option(params)))
        log(f"{folder.name} block {block_seed}: {block['trials_logged']}/{trials} trials, "
            f"{len(seen) + block['trials_logged']} so far, watchdog: {block['watchdog']}")


# --- collection -----------------------------------------------------------------------------
def series_trials(folder, keeper, series):
    """Every logged trial of a series: keeper, series, block seed, trial, outcome, cycles,
    and whether its block is complete."""
    rows = []
    for seed, block in sorted(series_blocks(folder).items()):
        for r in logs.read_trial_log(Path(folder) / f"seed{seed}" / "incomplete.hfo"):
            rows.append({"keeper": keeper, "series": series, "seed": seed, "trial": r.trial,
                         "outcome": r.outcome, "cycles": r.cycles,
                         "complete_block": bool(block["complete"])})
    return rows


def agent_actions(block_folder, server_trials, trace):
    """The keeper agent's action per cycle of a recorded block, aligned with the game log:
    agent step k of a trial is the command received at cycle start + k + d. After a trial's
    end the agent takes HFO's NOOP steps, so d = 2 for every trial but the block's first
    (``AGENT_START_OFFSET``; matching positions gives 2 for 97 % of the INTERCEPT and random
    keepers' trials, the rest being first trials, and cannot tell for a keeper standing
    still); for the first, d (0..3) is the offset at which what the agent's features say of
    its own position and of the ball best matches the server's. Returns a frame (cycle,
    keeper_action, and where the agent believed itself, the ball and the attacker, in global
    coordinates)."""
    path = Path(block_folder) / "agent_trace.csv"
    if not path.exists():
        return pd.DataFrame(columns=["cycle", "keeper_action"])
    steps = pd.read_csv(path)
    pairs = align_agent(server_trials, agent_rows(block_folder))
    true = trace.set_index("cycle")[["keeper_x", "keeper_y", "ball_x", "ball_y"]]
    parts = []
    for i, j in pairs:
        agent_trial = j + 1  # the agent numbers its trials 1, 2, ... in order
        own = steps[steps.trial == agent_trial]
        if own.empty:
            continue
        start = server_trials[i].start
        best, best_error = AGENT_START_OFFSET, np.inf
        for d in (range(4) if i == 0 else ()):
            cycles = start + own.step.to_numpy() + d
            known = true.reindex(cycles)
            self_error = np.hypot(-own.self_x.to_numpy() - known.keeper_x.to_numpy(),
                                  -own.self_y.to_numpy() - known.keeper_y.to_numpy())
            ball_error = np.hypot(-own.ball_x.to_numpy() - known.ball_x.to_numpy(),
                                  -own.ball_y.to_numpy() - known.ball_y.to_numpy())
            error = np.nanmedian(self_error + ball_error)
            if error < best_error:
                best, best_error = d, error
        parts.append(pd.DataFrame({
            "cycle": start + own.step.to_numpy() + best, "keeper_action": own.action.to_numpy(),
            "keeper_seen_x": -own.self_x.to_numpy(), "keeper_seen_y": -own.self_y.to_numpy(),
            "ball_seen_x": -own.ball_x.to_numpy(), "ball_seen_y": -own.ball_y.to_numpy(),
            "attacker_seen_x": -own.opponent_x.to_numpy(),
            "attacker_seen_y": -own.opponent_y.to_numpy()}))
    return pd.concat(parts, ignore_index=True) if parts else pd.DataFrame(
        columns=["cycle", "keeper_action"])


TRACE_COLUMNS = (
    ["seed", "trial", "t", "cycle", "ball_x", "ball_y", "ball_vx", "ball_vy"]
    + [f"{p}_{f}" for p in ("attacker", "keeper")
       for f in ("x", "y", "vx", "vy", "body", "neck", "view_width", "stamina", "effort",
                 "recovery", "command", "arg1", "arg2", "turn_neck", "body_commands")]
    + ["keeper_action", "keeper_seen_x", "keeper_seen_y", "ball_seen_x", "ball_seen_y",
       "attacker_seen_x", "attacker_seen_y"])


def block_trace_of(block_folder, seed):
    """The per-cycle trace of one recorded block (game log + text log + agent actions)."""
    block_folder = Path(block_folder)
    rcg = sorted(block_folder.glob("*.rcg"))
    rcl = sorted(block_folder.glob("*.rcl"))
    if not rcg or not rcl:
        raise ValueError(f"{block_folder}: not a recorded block (no .rcg/.rcl)")
    trials = logs.read_trial_log(block_folder / "incomplete.hfo")
    trace = logs.block_trace(logs.read_game_log(rcg[0]), logs.read_text_log(rcl[0]), trials)
    actions = agent_actions(block_folder, trials, trace)
    trace = trace.merge(actions, on="cycle", how="left")
    trace.insert(0, "seed", seed)
    return trace.reindex(columns=TRACE_COLUMNS)


def machine_description():
    """What the runs ran on: platform, CPU model and count, Python."""
    import os

    model = ""
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                model = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    return {"platform": platform.platform(), "cpu": model or platform.processor(),
            "cpus": os.cpu_count(), "python": platform.python_version()}


def collect(root, out, series, machine=None):
    """Reduce run folders to ``out`` (``data/reference``): ``series`` maps a series name to
    (keeper, folder relative to ``root``, recorded?). Writes trials.csv, blocks.csv,
    traces/<series>.csv.gz and provenance.json; returns the paths written."""
    import gzip

    root, out = Path(root), Path(out)
    trials, blocks, written = [], [], []
    for name, (keeper, relative, recorded) in series.items():
        folder = root / relative
        trials += series_trials(folder, keeper, name)
        for seed, block in series_blocks(folder).items():
            blocks.append({"series": name, "keeper": keeper, "seed": seed,
                           **{k: block.get(k) for k in ("trials_requested", "trials_logged",
                                                        "complete", "watchdog", "wall_s",
                                                        "startup_s", "in_game_s", "record",
                                                        "finished", "command",
                                                        "agent_command")},
                           "failed_launches": len(block.get("failed_launches", []))})
        if recorded:
            parts = [block_trace_of(folder / f"seed{seed}", seed)
                     for seed in sorted(series_blocks(folder))]
            frame = pd.concat(parts, ignore_index=True)
            text = frame.to_csv(index=False, float_format="%.6g", lineterminator="\n")
            path = out / "traces" / f"{name}.csv.gz"
            write_bytes(path, gzip.compress(text.encode(), compresslevel=9, mtime=0))
            written.append(path)
    written.append(write_csv(out / "trials.csv", pd.DataFrame(trials)))
    written.append(write_csv(out / "blocks.csv", pd.DataFrame(blocks)))
    written.append(write_json(out / "provenance.json", {
        "hfo_commits": HFO_COMMITS, "series": {k: list(v) for k, v in series.items()},
        "collected": time.strftime("%Y-%m-%dT%H:%M:%S%z"),
        "machine": machine or machine_description()}))
    return written


# --- the reference plan -----------------------------------------------------------------
class Series:
    """One series of the reference data: ``blocks`` complete blocks of ``trials`` trials of
    ``keeper`` from seed ``first_seed`` up, recorded (game and text logs) or not."""

    def __init__(self, name, keeper, blocks, first_seed, record=False, trials=50):
        self.name, self.keeper, self.blocks = name, keeper, blocks
        self.first_seed, self.record, self.trials = first_seed, record, trials

    def run(self, hfo_home, root, log=print, stall_s=30.0):
        return run_series(hfo_home, self.keeper, Path(root) / self.name, blocks=self.blocks,
                          trials=self.trials, first_seed=self.first_seed, record=self.record,
                          stall_s=stall_s, log=log)


SCRIPTED = ("move", "intercept", "random", AGENT2D)
PLAN = tuple(
    [Series(k, k, 60 if k in ("random", AGENT2D) else 30, 1) for k in SCRIPTED]
    + [Series(f"{k}-recorded", k, 5, 101, record=True) for k in SCRIPTED])
SARSA_TRAININGS = 3
SARSA_TRAINING_TRIALS = 100  # trials per launch while training


def _params_option(params):
    from dataclasses import asdict

    return () if params is None else ("--params", json.dumps(asdict(params), sort_keys=True))


def settings_slug(settings):
    """A folder-name form of learner settings (an ablation reading's ``settings`` dict):
    ``decision_interval-5_discount-cycle``; empty for the paper's settings."""
    slug = "_".join(f"{key}-{settings[key]}" for key in sorted(settings))
    if not re.fullmatch(r"[A-Za-z0-9_.\-]*", slug):
        raise ValueError(f"settings {settings} do not make a folder name")
    return slug


def sarsa_folders(training, settings=None):
    """The training and evaluation series (folder names) of training ``training`` with learner
    ``settings`` (SarsaParams fields; none: the paper's)."""
    slug = settings_slug(settings or {})
    stem = f"sarsa-{slug}" if slug else "sarsa"
    return f"{stem}-train-{training}", f"{stem}-eval-{training}"


def run_sarsa(hfo_home, root, training, log=print, stall_s=30.0, settings=None):
    """Training ``training`` (1, 2, ...): learn to convergence with learner ``settings``
    (SarsaParams fields; none: the paper's), then 30 greedy blocks of 50 trials with learning
    off (seeds 2000 x training + k)."""
    from ..sarsa import SarsaParams

    params = SarsaParams(**settings) if settings else None
    train_name, eval_name = sarsa_folders(training, settings)
    episodes, converged = train_sarsa(hfo_home, Path(root) / train_name, training,
                                      trials=SARSA_TRAINING_TRIALS, stall_s=stall_s, log=log,
                                      params=params)
    log(f"{train_name}: {episodes} episodes, converged: {converged}")
    checkpoint = Path(root) / train_name / "keeper.npz"
    return run_series(hfo_home, "sarsa", Path(root) / eval_name, blocks=30, trials=50,
                      first_seed=2000 * training + 1, stall_s=stall_s, log=log,
                      agent_options=("--checkpoint", str(checkpoint)))


def held_random_series(interval):
    """The series of the random keeper holding each choice ``interval`` cycles."""
    return f"random-held-{interval}"


def run_held_random(hfo_home, root, interval, log=print, stall_s=30.0):
    """The ablation's control on the server: the random keeper holding each choice
    ``interval`` cycles, as keeperlab's Sarsa agent with a fresh keeper of that decision
    interval, epsilon 1 and learning off; 30 blocks of 50 trials (seeds 9000 + k)."""
    from ..sarsa import SarsaKeeper, SarsaParams

    folder = Path(root) / held_random_series(interval)
    folder.mkdir(parents=True, exist_ok=True)
    checkpoint = folder / "keeper.npz"
    if not checkpoint.exists():
        SarsaKeeper(params=SarsaParams(decision_interval=interval)).save(checkpoint)
    return run_series(hfo_home, "sarsa", folder, blocks=30, trials=50, first_seed=9001,
                      stall_s=stall_s, log=log,
                      agent_options=("--checkpoint", str(checkpoint), "--epsilon", "1.0"))


def discover(root):
    """The series of a run root: name -> (keeper, folder name, recorded)."""
    found = {}
    for folder in sorted(Path(root).iterdir()):
        blocks = series_blocks(folder) if folder.is_dir() else {}
        if blocks:
            first = next(iter(blocks.values()))
            found[folder.name] = (first["keeper"], folder.name, bool(first["record"]))
    return found
