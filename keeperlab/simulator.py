"""The simulator's Python API: one trial stepped cycle by cycle, or many trials at once.

Description:
    One Agent2D attacker (left team, attacking +x) against a lone keeper defending the goal on
    x = +52.5, with rcssserver physics and HFO's referee, all compiled with numba
    (:mod:`keeperlab.kernels`). Every agent sees the true state (full state): this simplifies
    HFO, where players see through noisy, limited vision; the server's actuator and movement
    noise is kept.

Keeper actions:
    ``KeeperAction.MOVE`` and ``KeeperAction.INTERCEPT`` are HFO's high-level defense actions
    (``Bhv_BasicMove`` and ``Body_Intercept``); ``KeeperAction.NOOP`` sends no command.

Starting state:
    HFO's ``resetField``: ball x ~ U(0, 10.5), y ~ U(-27.2, 27.2) m at rest, the keeper on the
    goal-line centre, the attacker placed by ``TrialRules.offense_on_ball``.

Episode end:
    HFO's outcomes :class:`~keeperlab.outcomes.Outcome` (GOAL, CAPTURED_BY_DEFENSE,
    OUT_OF_BOUNDS, OUT_OF_TIME) as the referee decides them.

Randomness:
    A seed (an int or a ``numpy.random.SeedSequence``) is split into three generators:
    ``placement`` draws the start states, ``world`` the server noise and ``policy`` the keeper's
    own random choices, so that two keepers run with one seed meet the same start states.
"""

import time
from dataclasses import dataclass
from enum import IntEnum

import numpy as np

from .checks import check_int
from .kernels import state as layout
from .kernels import trial as kt
from .kernels.goalie import N_PATHS
from .kernels.referee import reset_field
from .outcomes import Outcome, outcome_counts, success_rate
from .rules import TrialRules


class KeeperAction(IntEnum):
    """What the keeper plays in one cycle."""

    MOVE = kt.BEHAVIOUR_MOVE
    INTERCEPT = kt.BEHAVIOUR_INTERCEPT
    NOOP = kt.BEHAVIOUR_NOOP
    AGENT2D = kt.BEHAVIOUR_AGENT2D  # the whole Agent2D goalkeeper, not an HFO action


# Keepers playing a fixed policy for whole trials, by name: the policy code of the kernels.
KEEPERS = {
    "move": int(KeeperAction.MOVE),
    "intercept": int(KeeperAction.INTERCEPT),
    "random": kt.POLICY_RANDOM,
    "noop": int(KeeperAction.NOOP),
    "agent2d": int(KeeperAction.AGENT2D),
}


def generators(seed):
    """The (placement, world, policy) generators of a seed (int >= 0 or SeedSequence)."""
    if isinstance(seed, np.random.SeedSequence):
        sequence = seed
    elif isinstance(seed, (int, np.integer)) and not isinstance(seed, bool) and seed >= 0:
        sequence = np.random.SeedSequence(int(seed))
    else:
        raise ValueError(f"seed must be a non-negative integer or a SeedSequence, got {seed!r}")
    # The children spawn() would give a fresh sequence, derived without mutating ``seed``, so
    # that one SeedSequence always yields the same three streams.
    children = (np.random.SeedSequence(sequence.entropy, spawn_key=sequence.spawn_key + (k,),
                                       pool_size=sequence.pool_size) for k in range(3))
    return tuple(np.random.default_rng(child) for child in children)


def _check_rules(rules):
    if not isinstance(rules, TrialRules):
        raise ValueError(f"rules must be a TrialRules, got {type(rules).__name__}")
    return rules


def _keeper_policy(keeper):
    if keeper not in KEEPERS:
        raise ValueError(f"keeper must be one of {sorted(KEEPERS)}, got {keeper!r}")
    return KEEPERS[keeper]


def cycles_per_second(cycles, seconds):
    """The cycles of trials whose lengths are ``cycles``, played in ``seconds`` of wall time,
    per second (infinite for no time)."""
    return float(cycles.sum() / seconds) if seconds > 0 else float("inf")


@dataclass(frozen=True)
class Simulation:
    """Trials of one keeper: outcome codes and lengths (cycles) per trial, in order."""

    keeper: str
    outcomes: np.ndarray
    cycles: np.ndarray
    seconds: float  # wall time of the simulation alone
    decisions: np.ndarray  # Agent2D flowchart paths taken, by PATH_* code (agent2d keeper)
    actions: np.ndarray = None  # decisions per action (MOVE, INTERCEPT) of a Sarsa keeper

    @property
    def episodes(self):
        return int(self.outcomes.size)

    @property
    def counts(self):
        return outcome_counts(self.outcomes)

    @property
    def success_rate(self):
        return success_rate(self.outcomes)

    @property
    def cycles_per_second(self):
        return cycles_per_second(self.cycles, self.seconds)

    def summary(self):
        """The numbers ``keeperlab simulate --json`` prints."""
        return {
            "keeper": self.keeper,
            "episodes": self.episodes,
            "outcomes": self.counts,
            "success_rate": self.success_rate,
            "mean_cycles": float(self.cycles.mean()),
            "median_cycles": float(np.median(self.cycles)),
            "cycles_per_second": self.cycles_per_second,
        }


def warm_up():
    """Load (or compile) the trial kernels so that timings exclude compilation."""
    kt.run_trials(TrialRules().to_array(), kt.POLICY_RANDOM, 1, *generators(0))


def simulate(keeper="random", episodes=50, seed=0, rules=TrialRules()):
    """Play ``episodes`` consecutive trials of ``keeper`` (a name in :data:`KEEPERS`)."""
    policy = _keeper_policy(keeper)
    episodes = check_int("episodes", episodes, 1)
    rules = _check_rules(rules)
    placement, world, policy_rng = generators(seed)
    start = time.perf_counter()
    outcomes, cycles, decisions = kt.run_trials(rules.to_array(), policy, episodes, placement,
                                                world, policy_rng)
    seconds = time.perf_counter() - start
    return Simulation(keeper, outcomes, cycles, seconds, decisions)


class Trial:
    """One HFO trial at a time, stepped cycle by cycle with the same kernels as
    :func:`simulate`.

    >>> trial = Trial(seed=1)
    >>> while trial.step(KeeperAction.INTERCEPT) is Outcome.IN_GAME:
    ...     pass

    Positions (:attr:`ball`, :attr:`keeper`, :attr:`attacker`) are global-frame metres.
    MOVE and INTERCEPT are HFO agent actions: in the first ``rules.agent_start_noops``
    cycles of a trial the keeper sends nothing, as HFO's agent is still taking its NOOP
    steps then; AGENT2D is the goalie NPC, which acts from the first cycle.
    """

    def __init__(self, rules=TrialRules(), seed=0):
        self.rules = _check_rules(rules)
        self._rules = rules.to_array()
        self._placement, self._world, self._policy = generators(seed)
        self._state = kt.new_state()
        self._commands = np.zeros((2, 3))
        self._decisions = np.zeros(N_PATHS, dtype=np.int64)
        self._scratch = kt.new_scratch()
        self.reset()

    def reset(self):
        """Start a new trial (HFO's resetField); body angles carry over as in HFO."""
        reset_field(self._state, self._rules, self._placement)
        self.outcome = Outcome.IN_GAME

    def step(self, action):
        """Play one cycle with the keeper doing ``action``; returns the outcome so far."""
        if self.outcome is not Outcome.IN_GAME:
            raise RuntimeError("the trial is over: call reset() first")
        try:
            action = KeeperAction(action)
        except ValueError:
            raise ValueError(
                f"action must be one of {[a.name for a in KeeperAction]}, got {action!r}"
            ) from None
        code = kt.step_cycle(self._state, self._rules, int(action), self._world, self._commands,
                             self._decisions, self._scratch)
        self.outcome = Outcome(code)
        return self.outcome

    @property
    def state(self):
        """A copy of the full state vector (layout in :mod:`keeperlab.kernels.state`)."""
        return self._state.copy()

    @property
    def commands(self):
        """The attacker's (row 0) and keeper's (row 1) body commands of the last cycle."""
        return self._commands.copy()

    @property
    def cycle(self):
        return int(self._state[layout.CYCLE])

    @property
    def ball(self):
        return self._state[[layout.BX, layout.BY]].copy()

    @property
    def keeper(self):
        return self._state[[layout.KEEPER + layout.PX, layout.KEEPER + layout.PY]].copy()

    @property
    def attacker(self):
        return self._state[[layout.ATTACKER + layout.PX, layout.ATTACKER + layout.PY]].copy()


def record_trial(action=KeeperAction.MOVE, seed=0, rules=TrialRules()):
    """Play one trial with the keeper doing ``action`` every cycle; returns the list of
    states (the start state first) and the outcome."""
    trial = Trial(rules, seed)
    states = [trial.state]
    while trial.step(action) is Outcome.IN_GAME:
        states.append(trial.state)
    states.append(trial.state)
    return states, trial.outcome


COMMAND_NAMES = ("", "dash", "turn", "kick", "catch", "tackle")  # kernels.commands codes
BEHAVIOUR_NAMES = {kt.BEHAVIOUR_MOVE: "MOVE", kt.BEHAVIOUR_INTERCEPT: "INTERCEPT"}


def trace(keeper="random", episodes=50, seed=0, rules=TrialRules()):
    """Play trials as :func:`simulate` does (the same trials for the same seed) and return
    every cycle as a DataFrame with the columns of the real server's traces
    (:mod:`keeperlab.reference.data`): ``trial`` (1, 2, ...), ``t`` (cycles since the start),
    the ball's and both players' state at the start of the cycle (global frame, metres,
    metres per cycle, degrees), the body command each sent in that cycle (``*_command``,
    ``*_arg1``, ``*_arg2``; empty at the terminal state), and for the HFO keepers the action
    played (``keeper_action``). Also returns the trials' outcome codes and lengths."""
    import pandas as pd

    policy = _keeper_policy(keeper)
    episodes = check_int("episodes", episodes, 1)
    rules = _check_rules(rules)
    rows, outcomes, cycles = kt.record_trials(rules.to_array(), policy, episodes,
                                              *generators(seed))
    size = layout.STATE_SIZE
    frame = {"trial": rows[:, size + 7].astype(np.int64) + 1,
             "t": rows[:, layout.CYCLE].astype(np.int64)}
    for name, index in (("x", layout.BX), ("y", layout.BY), ("vx", layout.BVX),
                        ("vy", layout.BVY)):
        frame[f"ball_{name}"] = rows[:, index]
    for prefix, block, column in (("attacker", layout.ATTACKER, size),
                                  ("keeper", layout.KEEPER, size + 3)):
        for name, field in (("x", layout.PX), ("y", layout.PY), ("vx", layout.PVX),
                            ("vy", layout.PVY), ("body", layout.BODY),
                            ("stamina", layout.STAMINA), ("effort", layout.EFFORT),
                            ("recovery", layout.RECOVERY)):
            frame[f"{prefix}_{name}"] = rows[:, block + field]
        kinds = rows[:, column].astype(np.int64)
        frame[f"{prefix}_command"] = np.array(COMMAND_NAMES, dtype=object)[kinds]
        frame[f"{prefix}_arg1"] = np.where(kinds > 0, rows[:, column + 1], np.nan)
        frame[f"{prefix}_arg2"] = np.where(kinds > 0, rows[:, column + 2], np.nan)
    played = rows[:, size + 6].astype(np.int64)
    frame["keeper_action"] = [BEHAVIOUR_NAMES.get(b, "") if k > 0 else "" for b, k in
                              zip(played, rows[:, size + 3].astype(np.int64), strict=True)]
    return pd.DataFrame(frame), outcomes, cycles
