"""One block of real-HFO trials: one launch of ``bin/HFO`` with one Agent2D attacker against
a keeper, watched until its trials are logged.

The launcher runs, in ``HFO_HOME``::

    bin/HFO --offense-npcs=1 {--defense-npcs=1 | --defense-agents=1 --agent-play-goalie}
            --headless [--no-logging] --hfo-logging --log-dir=OUT --trials=N --seed=S
            --port=P

with every other option at HFO's default (synchronous mode, 1000 frames per trial, 100
untouched cycles, nobody placed on the ball). The Agent2D goalie (``agent2d``) is an NPC;
every other keeper is :mod:`keeperlab.reference.agent`, started once the launcher waits for
it. rcssserver gets an empty configuration folder (``RCSS_CONF_DIR``) and so always runs on
its built-in defaults. ``record`` drops ``--no-logging``: the server then writes its game log
(.rcg) and text log (.rcl) into the block's folder.

Watchdog (every 0.2 s). The real server is not robust: (1) the trainer's ``(init)`` is sent
once, 0.2 s after rcssserver starts, and a slow start leaves the launcher "waiting for
message" for ever; (2) with a Python keeper, a trial that puts the attacker a few
centimetres from the ball sometimes freezes the synchronous server (the keeper's ``step()``
waits for a status that never comes); (3) the launcher sometimes outlives its last trial.
So a launch with no trial logged for ``stall_s`` seconds is ended (its trials so far are
kept), a launch that logged no trial at all is retried on a fresh port, and a launcher
still running 10 s after its last trial is ended. Only the block's own process groups are
signalled.

Outputs in the block folder: ``trials.csv`` (trial, outcome, cycles: the server's own trial
log, ``HFORef::logEpisode``), ``block.json`` (command lines, timings, what the watchdog did,
the agent/server agreement), the launcher's and agent's logs, the agent's files, and with
``record`` the .rcg and .rcl. ``trials.csv`` and ``block.json`` are written atomically and
last, so a block folder with a ``block.json`` is finished.
"""

import os
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from ..store import write_json, write_text
from .logs import read_trial_log

AGENT2D = "agent2d"
AGENT_KEEPERS = ("move", "intercept", "random", "sarsa")
KEEPERS = (AGENT2D,) + AGENT_KEEPERS
TRIAL_LOG = "incomplete.hfo"  # HFORef's trial log in --log-dir
POLL_S = 0.2
LINGER_S = 10.0  # a launcher still running this long after its last trial is ended
WAITING_FOR_AGENT = "Waiting for player-controlled agent"
TRAINER_STUCK = "waiting for message"
GAME_STARTED = "Starting game"


def hfo_launcher(hfo_home):
    """``bin/HFO`` of an installation; a clear error when it is not one."""
    home = Path(hfo_home).expanduser().resolve()
    launcher = home / "bin" / "HFO"
    if not launcher.is_file() or not (home / "hfo" / "hfo.py").is_file():
        raise ValueError(f"hfo_home {str(home)!r} is not an HFO installation (it needs "
                         "bin/HFO and hfo/hfo.py); set HFO_HOME or pass --hfo-home")
    return home, launcher


def free_port(start=6000, stop=7000, step=10):
    """The first port P from ``start`` with P, P+1, P+2 free for UDP (player, trainer and
    coach ports of bin/HFO)."""
    for port in range(start, stop, step):
        sockets = []
        try:
            for q in (port, port + 1, port + 2):
                s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
                sockets.append(s)
                s.bind(("127.0.0.1", q))
            return port
        except OSError:
            continue
        finally:
            for s in sockets:
                s.close()
    raise RuntimeError(f"no free UDP port triple in {start}..{stop}")


def launcher_command(python, launcher, keeper, seed, trials, outdir, port, record):
    """The bin/HFO command line of a block."""
    command = [python, "-u", str(launcher), "--offense-npcs=1"]
    command += ["--defense-npcs=1"] if keeper == AGENT2D else ["--defense-agents=1",
                                                                "--agent-play-goalie"]
    command += ["--headless"] + ([] if record else ["--no-logging"])
    command += ["--hfo-logging", f"--log-dir={outdir}", f"--trials={trials}", f"--seed={seed}",
                f"--port={port}"]
    return command


def agent_command(hfo_home, keeper, seed, port, outdir, agent_options=()):
    """The keeper agent's command line (keeperlab's own Python)."""
    return [sys.executable, "-u", "-m", "keeperlab.reference.agent", "--hfo-home", str(hfo_home),
            "--port", str(port), "--policy", keeper, "--seed", str(seed),
            "--out", str(outdir / "agent.csv"), "--trace", str(outdir / "agent_trace.csv"),
            *agent_options]


def count_logged(path):
    return len(read_trial_log(path)) if Path(path).exists() else 0


def _group_alive(group):
    try:
        os.killpg(group, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


def _end_group(process, grace_s=5.0):
    """End the process group ``process`` leads (one of ours, started in its own session):
    wait up to ``grace_s`` for the group (the launcher, rcssserver, the NPCs) to exit, then
    SIGTERM, then SIGKILL. The group is waited for even when its leader has exited: the
    server writes the end of its logs as it exits."""
    if process is None:
        return
    group = process.pid
    deadline = time.time() + grace_s
    while time.time() < deadline and _group_alive(group):
        if process.poll() is None:
            break  # the leader itself still runs: end it now
        time.sleep(0.1)
    for sig in (signal.SIGTERM, signal.SIGKILL):
        if not _group_alive(group):
            break
        try:
            os.killpg(group, sig)
        except ProcessLookupError:
            break
        for _ in range(30):
            if not _group_alive(group):
                break
            time.sleep(0.1)
    process.poll()


def _read(path):
    try:
        return Path(path).read_text(errors="replace")
    except FileNotFoundError:
        return ""


def _launch(home, launcher, keeper, seed, trials, outdir, port, record, stall_s, python,
            agent_options):
    """One launch, watched; returns what happened."""
    command = launcher_command(python, launcher, keeper, seed, trials, outdir, port, record)
    conf = tempfile.mkdtemp(prefix="keeperlab-rcssconf-")
    env = dict(os.environ, RCSS_CONF_DIR=conf)
    log_path = outdir / "launcher.log"
    trial_log = outdir / TRIAL_LOG
    started = time.time()
    agent = agent_log = None
    agent_cmd = None
    with open(log_path, "w") as log:
        server = subprocess.Popen(command, cwd=home, stdout=log, stderr=subprocess.STDOUT,
                                  env=env, start_new_session=True)
        try:
            if keeper != AGENT2D:
                while time.time() - started < stall_s and server.poll() is None:
                    text = _read(log_path)
                    if WAITING_FOR_AGENT in text or TRAINER_STUCK in text:
                        break
                    time.sleep(POLL_S / 4)
                agent_cmd = agent_command(home, keeper, seed, port, outdir, agent_options)
                agent_log = open(outdir / "agent.log", "w")
                agent = subprocess.Popen(agent_cmd, cwd=home, stdout=agent_log,
                                         stderr=subprocess.STDOUT, start_new_session=True)
            watchdog, game_at, last_at = "clean", None, None
            seen, progress_at = 0, time.time()
            while True:
                time.sleep(POLL_S)
                now = time.time()
                if game_at is None:
                    text = _read(log_path)
                    if GAME_STARTED in text:
                        game_at = now
                    elif TRAINER_STUCK in text:
                        watchdog = "start-up failure"
                        break
                logged = count_logged(trial_log)
                if logged > seen:
                    seen, progress_at = logged, now
                    if logged >= trials and last_at is None:
                        last_at = now
                if server.poll() is not None:
                    break
                if last_at is not None and now - last_at > LINGER_S:
                    watchdog = "launcher lingered after its last trial"
                    break
                if now - progress_at > stall_s:
                    watchdog = f"stalled: no new trial for {stall_s:g} s"
                    break
        finally:
            _end_group(server)
            if agent is not None:
                for _ in range(50):
                    if agent.poll() is not None:
                        break
                    time.sleep(0.1)
                _end_group(agent)
            if agent_log is not None:
                agent_log.close()
            shutil.rmtree(conf, ignore_errors=True)
    ended = time.time()
    return {"command": command, "agent_command": agent_cmd, "port": port,
            "watchdog": watchdog, "launcher_rc": server.returncode,
            "agent_rc": None if agent is None else agent.returncode,
            "wall_s": round(ended - started, 3),
            "startup_s": None if game_at is None else round(game_at - started, 3),
            "in_game_s": None if (game_at is None or last_at is None)
            else round(last_at - game_at, 3)}


def _clear(outdir):
    for name in ("trials.csv", "block.json", TRIAL_LOG, "launcher.log", "agent.log",
                 "agent.csv", "agent_trace.csv"):
        (outdir / name).unlink(missing_ok=True)
    for stale in list(outdir.glob("*.rcg")) + list(outdir.glob("*.rcl")):
        stale.unlink()


def run_block(hfo_home, keeper, seed, trials, outdir, record=False, stall_s=30.0, retries=2,
              port=None, python=None, agent_options=()):
    """Play ``trials`` trials of ``keeper`` against the Agent2D attacker in one HFO launch
    (seeded with ``seed``, HFO's ``--seed``) into ``outdir``; returns the block's record (also
    written to ``outdir/block.json``). A launch that logs no trial is retried ``retries``
    times on a fresh port. ``python`` runs bin/HFO (default ``$HFO_PYTHON`` or
    /usr/bin/python3: it needs numpy); ``agent_options`` go to the keeper agent."""
    if keeper not in KEEPERS:
        raise ValueError(f"keeper must be one of {list(KEEPERS)}, got {keeper!r}")
    if isinstance(trials, bool) or not isinstance(trials, int) or trials < 1:
        raise ValueError(f"trials must be a positive integer, got {trials!r}")
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        raise ValueError(f"seed must be a non-negative integer, got {seed!r}")
    home, launcher = hfo_launcher(hfo_home)
    python = python or os.environ.get("HFO_PYTHON", "/usr/bin/python3")
    outdir = Path(outdir).resolve()
    outdir.mkdir(parents=True, exist_ok=True)
    _clear(outdir)
    failed = []
    for attempt in range(retries + 1):
        result = _launch(home, launcher, keeper, seed, trials, outdir, port or free_port(),
                         record, stall_s, python, tuple(agent_options))
        if count_logged(outdir / TRIAL_LOG) > 0 or attempt == retries:
            break
        failed.append({k: result[k] for k in ("port", "watchdog", "launcher_rc", "wall_s")})
        for name in ("launcher.log", "agent.log"):
            if (outdir / name).exists():
                (outdir / name).replace(outdir / name.replace(".log", f".failed{attempt + 1}.log"))
        for stale in list(outdir.glob("*.rcg")) + list(outdir.glob("*.rcl")):
            stale.unlink()
        time.sleep(1.0)
    rows = read_trial_log(outdir / TRIAL_LOG)
    lines = ["trial,outcome,cycles"] + [f"{r.trial},{r.outcome},{r.cycles}" for r in rows]
    write_text(outdir / "trials.csv", "\n".join(lines) + "\n")
    block = {"keeper": keeper, "seed": seed, "trials_requested": trials,
             "trials_logged": len(rows), "record": record, "failed_launches": failed,
             "total_cycles": sum(r.cycles for r in rows),
             "complete": len(rows) == trials, **result,
             "finished": time.strftime("%Y-%m-%dT%H:%M:%S%z")}
    block["command"] = " ".join(block["command"][1:])
    if block["agent_command"]:
        block["agent_command"] = " ".join(block["agent_command"][2:])
    write_json(outdir / "block.json", block)
    return block
