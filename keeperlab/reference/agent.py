"""The keeper process on a real HFO server: HFO's Python interface (``hfo/hfo.py`` of an HFO
installation), the high-level feature set, one action every cycle.

Policies (``--policy``):

- ``move``, ``intercept``: HFO's MOVE or INTERCEPT every cycle;
- ``random``: MOVE or INTERCEPT with probability 1/2 each, drawn every cycle from
  ``numpy.random.default_rng(seed)``;
- ``sarsa``: keeperlab's Sarsa(lambda) learner (:class:`keeperlab.sarsa.OnlineSarsa`) on the
  six state variables read from HFO's features, learning (``--learn``) or greedy, with the
  settings of ``--params`` (its decision interval: each action held that many cycles). Its keeper
  is checkpointed after every finished trial while learning (``--checkpoint``), so a block
  that the server stalls in loses at most the trial in progress, and the next launch goes on
  from there; without ``--learn`` the checkpoint is only read.

Files written: ``--out`` one row per finished trial (the status the agent saw, its steps and
action counts); ``--trace`` one row per step (the action and what the keeper saw: its own,
the ball's and the attacker's position in metres, in its own frame, from the features).

Run as ``python -m keeperlab.reference.agent --hfo-home HFO_HOME --port P --policy random
--seed 1 --out agent.csv`` once the HFO launcher waits for its agent
(:mod:`keeperlab.reference.launcher` does this).
"""

import argparse
import csv
import json
import sys
from pathlib import Path

import numpy as np

# High-level feature layout of a lone defender facing one attacker (LARG/HFO
# src/highlevel_feature_extractor.cpp; 10 basic + 3 per opponent + 2 features): self x, y,
# body angle, ball x, y, kickable, goal distance, goal angle, open goal angle, nearest
# opponent distance, opponent x, y, unum, last action status, stamina.
SELF_X, SELF_Y, BALL_X, BALL_Y, OPPONENT_X, OPPONENT_Y = 0, 1, 3, 4, 10, 11
# Features are normalised as f = 2 (v - lo) / (hi - lo) - 1 (src/feature_extractor.cpp);
# for the defender x spans [-57.75, 5.25] and y [-37.4, 37.4] m, in its own frame.
X_LOW, X_SPAN = -57.75, 63.0
Y_LOW, Y_SPAN = -37.4, 74.8
INVALID = -2.0  # FEAT_INVALID: an object the agent's world model does not hold
# keeperlab's six variables in their order (kernels.observation.VARIABLE_NAMES)
OBSERVATION = (BALL_X, BALL_Y, SELF_X, SELF_Y, OPPONENT_X, OPPONENT_Y)
POLICIES = ("move", "intercept", "random", "sarsa")
TRACE_COLUMNS = ("trial", "step", "action", "self_x", "self_y", "ball_x", "ball_y",
                 "opponent_x", "opponent_y", "kickable")


def metres(feature, low, span):
    """A normalised HFO position feature back in metres (None when invalid)."""
    return None if feature <= INVALID else (feature + 1.0) * 0.5 * span + low


def observation(features):
    """keeperlab's six normalised variables from HFO's high-level features.

    The features are already HFO's normalisation, which is keeperlab's
    (:mod:`keeperlab.kernels.observation`). An object the world model does not hold is
    FEAT_INVALID (-2) and stays so: no tile covers it."""
    return np.array([features[i] for i in OBSERVATION], dtype=float)


def outcome_of(status, hfo):
    """keeperlab's outcome code (:data:`keeperlab.kernels.referee.OUTCOME_NAMES`) of an HFO
    status; the learner's reward comes from it as in the simulator
    (:class:`keeperlab.sarsa.DecisionReward`)."""
    from ..kernels.referee import OUTCOME_NAMES

    names = {hfo.IN_GAME: "IN_GAME", hfo.GOAL: "GOAL",
             hfo.CAPTURED_BY_DEFENSE: "CAPTURED_BY_DEFENSE",
             hfo.OUT_OF_BOUNDS: "OUT_OF_BOUNDS", hfo.OUT_OF_TIME: "OUT_OF_TIME"}
    if status not in names:
        raise ValueError(f"status {status!r} is not the end of a cycle in play")
    return OUTCOME_NAMES.index(names[status])


def _trace_row(trial, step, action, features):
    sx = metres(features[SELF_X], X_LOW, X_SPAN)
    sy = metres(features[SELF_Y], Y_LOW, Y_SPAN)
    bx = metres(features[BALL_X], X_LOW, X_SPAN)
    by = metres(features[BALL_Y], Y_LOW, Y_SPAN)
    ox = metres(features[OPPONENT_X], X_LOW, X_SPAN)
    oy = metres(features[OPPONENT_Y], Y_LOW, Y_SPAN)
    return [trial, step, action, *(_fmt(v) for v in (sx, sy, bx, by, ox, oy)),
            int(features[5] > 0)]


def _fmt(value):
    return "" if value is None else f"{value:.3f}"


class Checkpoint:
    """A Sarsa keeper on disk with the trials it has played and its generator's state, so
    that a training can go on across HFO launches."""

    def __init__(self, path):
        self.path = Path(path)
        self.meta_path = self.path.with_name(self.path.name + ".json")

    def load(self, seed, resume, params=None):
        """The keeper, its generator and the trials played. ``resume`` (a training) goes on
        with the generator's saved state; otherwise the generator starts from ``seed``. A new
        keeper learns with ``params`` (a :class:`keeperlab.sarsa.SarsaParams`, default the
        paper's); a saved one must have been made with them."""
        from ..sarsa import SarsaKeeper, SarsaParams

        rng = np.random.default_rng(seed)
        if not self.path.exists():
            if not resume:
                raise SystemExit(f"--checkpoint {self.path}: no such keeper")
            return SarsaKeeper(params=params or SarsaParams()), rng, 0
        keeper = SarsaKeeper.load(self.path)
        if params is not None and keeper.params != params:
            raise SystemExit(f"--params: the keeper in {self.path} learns with "
                             f"{keeper.params}, not {params}")
        if not resume:
            return keeper, rng, 0
        meta = json.loads(self.meta_path.read_text())
        rng.bit_generator.state = meta["rng"]
        return keeper, rng, int(meta["trials"])

    def save(self, keeper, rng, trials):
        from ..store import write_json

        keeper.save(self.path)
        write_json(self.meta_path, {"trials": trials, "rng": rng.bit_generator.state})


def build_parser():
    ap = argparse.ArgumentParser(prog="python -m keeperlab.reference.agent",
                                 description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--hfo-home", required=True, help="HFO installation (bin/, hfo/)")
    ap.add_argument("--port", type=int, required=True)
    ap.add_argument("--policy", choices=POLICIES, required=True)
    ap.add_argument("--seed", type=int, default=0, help="seed of the keeper's own choices")
    ap.add_argument("--out", required=True, help="per-trial CSV")
    ap.add_argument("--trace", default=None, help="per-step CSV")
    ap.add_argument("--checkpoint", default=None, help="sarsa: the keeper file (.npz)")
    ap.add_argument("--learn", action="store_true", help="sarsa: learn while playing")
    ap.add_argument("--params", default=None,
                    help="sarsa: the learner's settings as JSON, SarsaParams fields (default: "
                         "the paper's; a saved keeper keeps its own)")
    ap.add_argument("--epsilon", type=float, default=None,
                    help="sarsa: exploration rate (default: the keeper's own when learning, "
                         "0 when not)")
    return ap


def _params(text):
    """``--params``: SarsaParams from JSON (None when not given)."""
    if text is None:
        return None
    from ..sarsa import SarsaParams

    try:
        return SarsaParams(**json.loads(text))
    except (ValueError, TypeError) as error:
        raise SystemExit(f"--params: {error}") from None


def main(argv=None):
    a = build_parser().parse_args(argv)
    if a.policy == "sarsa" and not a.checkpoint:
        sys.exit("--policy sarsa needs --checkpoint")
    home = Path(a.hfo_home).resolve()
    sys.path.insert(0, str(home))
    import hfo  # HFO's ctypes binding, hfo/hfo.py of the installation

    env = hfo.HFOEnvironment()
    env.connectToServer(hfo.HIGH_LEVEL_FEATURE_SET,
                        str(home / "bin" / "teams" / "base" / "config" / "formations-dt"),
                        a.port, "localhost", "base_right", True)
    actions = (hfo.MOVE, hfo.INTERCEPT)  # keeperlab's action codes 0 and 1
    names = {hfo.MOVE: "MOVE", hfo.INTERCEPT: "INTERCEPT"}
    rng = np.random.default_rng(a.seed)
    learner = checkpoint = None
    done = 0
    if a.policy == "sarsa":
        from ..sarsa import OnlineSarsa

        checkpoint = Checkpoint(a.checkpoint)
        keeper, rng, done = checkpoint.load(a.seed, resume=a.learn, params=_params(a.params))
        epsilon = a.epsilon if a.epsilon is not None else (None if a.learn else 0.0)
        learner = OnlineSarsa(keeper, learn=a.learn, epsilon=epsilon, rng=rng)

    out = open(a.out, "w", newline="")
    rows = csv.writer(out)
    rows.writerow(["trial", "status", "steps", "n_move", "n_intercept", "policy", "seed"])
    trace = open(a.trace, "w", newline="") if a.trace else None
    steps_out = csv.writer(trace) if trace else None
    if steps_out:
        steps_out.writerow(TRACE_COLUMNS)
    trial = 0
    status = hfo.IN_GAME
    while status != hfo.SERVER_DOWN:
        trial += 1
        counts = [0, 0]
        step = 0
        status = hfo.IN_GAME
        features = env.getState()
        if learner is not None:
            choice = learner.start(observation(features))
        while status == hfo.IN_GAME:
            if learner is None:
                choice = {"move": 0, "intercept": 1}.get(a.policy)
                if choice is None:
                    choice = 0 if rng.random() < 0.5 else 1
            reward = learner.reward() if learner is not None else None
            # a learner's decision holds its action for its interval (fewer at a trial's end)
            for _ in range(learner.interval if learner is not None else 1):
                counts[choice] += 1
                if steps_out:
                    steps_out.writerow(_trace_row(trial, step, names[actions[choice]],
                                                  features))
                env.act(actions[choice])
                status = env.step()
                step += 1
                if status == hfo.SERVER_DOWN:
                    break
                features = env.getState()
                if reward is not None:
                    reward.add(outcome_of(status, hfo))
                if status != hfo.IN_GAME:
                    break
            if status == hfo.SERVER_DOWN:
                break
            if learner is not None:
                terminal = status != hfo.IN_GAME
                choice = learner.step(reward.total, None if terminal else observation(features),
                                      cycles=reward.cycles)
        if status == hfo.SERVER_DOWN:
            break  # cut short by the server going away: not a finished trial
        rows.writerow([trial, env.statusToString(status), step, counts[0], counts[1], a.policy,
                       a.seed])
        out.flush()
        if checkpoint is not None and a.learn:
            checkpoint.save(learner.keeper, learner.rng, done + trial)
    out.close()
    if trace:
        trace.close()
    env.act(hfo.QUIT)
    return 0


if __name__ == "__main__":
    sys.exit(main())
