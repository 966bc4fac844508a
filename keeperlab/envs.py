"""Gymnasium environment ``keeperlab/Goalkeeper-v0`` (needs the ``gym`` extra), single and
natively vectorised.

    import gymnasium, keeperlab.envs
    env = gymnasium.make("keeperlab/Goalkeeper-v0")
    envs = gymnasium.make_vec("keeperlab/Goalkeeper-v0", num_envs=256,
                              vectorization_mode="vector_entry_point")
"""

import math

import gymnasium
import numpy as np
from gymnasium import spaces
from gymnasium.utils import seeding
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space
from numba import typed

from . import constants as C
from .checks import check_int
from .kernels import state as S
from .kernels import trial as kt
from .kernels import vector as kv
from .kernels.goalie import N_PATHS
from .kernels.observation import N_VARIABLES
from .kernels.perception import perceive
from .kernels.referee import IN_GAME, reset_field
from .kernels.sarsa import keeper_observation, reward
from .kernels.world_model import believed_state
from .outcomes import Outcome
from .rules import TrialRules

ENV_ID = "keeperlab/Goalkeeper-v0"
OBSERVATIONS = ("paper", "hfo")
HFO_FEATURES = 15  # 10 + 6 teammates x 0 + 3 opponents x 1 + 2 (model §3.2)
MAX_R = math.hypot(C.PITCH_HALF_LENGTH, 2 * C.PITCH_HALF_WIDTH)  # 85.9 m
ATTACKER_UNUM = 11


def _scale(value, low, high):
    """HFO's feature scaling: 2 (v - lo) / (hi - lo) - 1 after clipping to [lo, hi]."""
    value = min(max(value, low), high)
    return 2.0 * (value - low) / (high - low) - 1.0


def hfo_defense_features(state):
    """HFO's high-level feature vector for a lone goalie (model §3.2), in its own frame."""
    own = lambda x, y: (-x, -y)  # noqa: E731
    kx, ky = own(state[S.KEEPER + S.PX], state[S.KEEPER + S.PY])
    bx, by = own(state[S.BX], state[S.BY])
    ax, ay = own(state[S.ATTACKER + S.PX], state[S.ATTACKER + S.PY])
    body = math.radians(((state[S.KEEPER + S.BODY] + 360.0) % 360.0) - 180.0)
    x_range, y_range = (-57.75, 5.25), (-37.4, 37.4)
    goal_dx, goal_dy = -C.PITCH_HALF_LENGTH - kx, -ky
    posts = [math.atan2(s * C.GOAL_HALF_WIDTH - ky, C.PITCH_HALF_LENGTH - kx) for s in (-1, 1)]
    kickable = math.hypot(bx - kx, by - ky) <= C.KICKABLE_AREA
    return np.array([
        _scale(kx, *x_range), _scale(ky, *y_range), _scale(body, -math.pi, math.pi),
        _scale(bx, *x_range), _scale(by, *y_range), 1.0 if kickable else -1.0,
        _scale(math.hypot(goal_dx, goal_dy), 0.0, MAX_R),
        _scale(math.atan2(goal_dy, goal_dx), -math.pi, math.pi),
        _scale(abs(posts[1] - posts[0]), 0.0, math.pi),
        _scale(math.hypot(ax - kx, ay - ky), 0.0, MAX_R),
        _scale(ax, *x_range), _scale(ay, *y_range), float(ATTACKER_UNUM),
        1.0, _scale(state[S.KEEPER + S.STAMINA], 0.0, C.STAMINA_MAX),
    ], dtype=np.float32)


class GoalkeeperEnv(gymnasium.Env):
    """A lone goalkeeper against the Agent2D attacker in a 1v1 HFO trial.

    ## Description
    keeperlab's simulator of an HFO trial (rcssserver physics, HFO's referee, the Agent2D
    attacker). The agent is the goalie and picks one of HFO's high-level defense actions.

    ## Action Space
    ``Discrete(2)``: 0 = MOVE (HFO's Bhv_BasicMove), 1 = INTERCEPT (Body_Intercept).

    ## Observation Space
    ``observation="paper"``: ``Box(-1, 1, (6,), float32)``, the ball, keeper and attacker
    x, y normalised as HFO does (the defender's own frame). ``observation="hfo"``: HFO's
    15 high-level defense features (model §3.2; feature 12 is the attacker's raw unum, 11).

    ## Rewards
    +1 when the trial ends in a save (CAPTURED_BY_DEFENSE, OUT_OF_BOUNDS, OUT_OF_TIME),
    -1 on a GOAL, 0 otherwise (the paper's Table I).

    ## Starting State
    HFO's resetField: ball x ~ U(0, 10.5), y ~ U(-27.2, 27.2) m at rest; the keeper on the
    goal-line centre; the attacker placed by ``rules.offense_on_ball``.

    ## Episode End
    ``terminated`` on HFO's four outcomes (OUT_OF_TIME includes the trial-time limit, so
    there is no truncation); ``info["outcome"]`` is the outcome's name.

    ## Arguments
    ``rules`` (:class:`~keeperlab.TrialRules`), ``observation`` ("paper" or "hfo"),
    ``decision_interval`` (cycles each action is played, default 1), ``render_mode``
    (None or "rgb_array": ``render()`` returns the trial so far as a (800, 640, 3) uint8
    frame, :func:`keeperlab.episodes.render_frame`: the half field with the trails since the
    first observation, the cycle and the outcome).

    All randomness comes from ``self.np_random``, handed to the kernels at every call. A
    seeded ``reset`` starts a fresh sequence of trials; an unseeded one carries the players'
    body angles over, as HFO does.
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 10}

    def __init__(self, rules=None, observation="paper", decision_interval=1, render_mode=None):
        self.rules = TrialRules() if rules is None else rules
        if not isinstance(self.rules, TrialRules):
            raise ValueError(f"rules must be a TrialRules, got {type(self.rules).__name__}")
        if observation not in OBSERVATIONS:
            raise ValueError(f"observation must be one of {OBSERVATIONS}, got {observation!r}")
        check_int("decision_interval", decision_interval, 1)
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode must be None or one of "
                             f"{self.metadata['render_modes']}, got {render_mode!r}")
        self.observation = observation
        self.decision_interval = decision_interval
        self.render_mode = render_mode
        self.action_space = spaces.Discrete(2)
        if observation == "paper":
            self.observation_space = spaces.Box(-1.0, 1.0, (N_VARIABLES,), np.float32)
        else:
            high = np.ones(HFO_FEATURES, dtype=np.float32)
            high[12] = ATTACKER_UNUM
            self.observation_space = spaces.Box(-2.0 * np.ones(HFO_FEATURES, np.float32), high,
                                                dtype=np.float32)
        self._rules = self.rules.to_array()
        self._state = kt.new_state()
        self._commands = np.zeros((2, 3))
        self._decisions = np.zeros(N_PATHS, dtype=np.int64)
        self._scratch = kt.new_scratch()
        self._buffer = np.zeros(N_VARIABLES)
        self._shown = []  # the states since the first observation, when rendering
        self._outcome = Outcome.IN_GAME.name

    def _observe(self):
        if self.observation == "hfo":
            state = self._state
            if self.rules.perception == "quantised":
                state = np.empty_like(self._state)
                perceive(self._state, S.KEEPER, state)
            elif self.rules.perception in ("world", "librcsc"):
                state = np.empty_like(self._state)
                believed_state(self._state, state)
            return hfo_defense_features(state)
        keeper_observation(self._state, self._rules, self._buffer)
        return self._buffer.astype(np.float32)

    def reset(self, *, seed=None, options=None):
        """A new trial. Without a seed the players keep their body angles from the last trial
        (as HFO's server does); a seed starts afresh, as a new server run would, so that a
        seeded reset depends on nothing before it."""
        super().reset(seed=seed)
        if seed is not None:
            self._state = kt.new_state()
        outcome = Outcome.IN_GAME
        while True:
            reset_field(self._state, self._rules, self.np_random)
            # HFO's NOOP steps at a trial's start (TrialRules.agent_start_noops): the agent's
            # first observation comes after them; a trial that ends during them is replaced
            # by the next one, as HFO's agent never sees it
            while outcome == IN_GAME and kt.in_agent_start(self._state, self._rules):
                outcome = kt.step_cycle(self._state, self._rules, kt.BEHAVIOUR_NOOP,
                                        self.np_random, self._commands, self._decisions,
                                        self._scratch)
            if outcome == IN_GAME:
                self._outcome = Outcome.IN_GAME.name
                self._shown = [self._state.copy()] if self.render_mode else []
                return self._observe(), {"outcome": self._outcome}
            outcome = Outcome.IN_GAME

    def step(self, action):
        if not self.action_space.contains(action):
            raise ValueError(f"action must be 0 (MOVE) or 1 (INTERCEPT), got {action!r}")
        outcome = IN_GAME
        for _ in range(self.decision_interval):
            outcome = kt.step_cycle(self._state, self._rules, int(action), self.np_random,
                                    self._commands, self._decisions, self._scratch)
            if self.render_mode:
                self._shown.append(self._state.copy())
            if outcome != IN_GAME:
                break
        terminated = outcome != IN_GAME
        self._outcome = Outcome(outcome).name
        return (self._observe(), float(reward(outcome)), terminated, False,
                {"outcome": self._outcome, "cycle": int(self._state[S.CYCLE])})

    def render(self):
        if self.render_mode == "rgb_array":
            from .episodes import render_frame

            return render_frame(self._shown or [self._state], self._outcome, title=ENV_ID)
        return None


OUTCOME_NAMES = np.array([Outcome(code).name for code in range(len(Outcome))], dtype=object)


class GoalkeeperVectorEnv(VectorEnv):
    """``num_envs`` :class:`GoalkeeperEnv` trials stepped together in one compiled call
    (:mod:`keeperlab.kernels.vector`), with the paper's observation.

    ``reset(seed=s)`` seeds trial ``i`` with ``s + i`` (a list gives each trial its seed), so
    that trial ``i`` plays what ``GoalkeeperEnv().reset(seed=s + i)`` and its steps play,
    number for number. Autoreset is Gymnasium's next-step mode: the step after a trial ends
    resets it (its action is ignored; reward 0, not terminated). ``infos`` are those of
    ``SyncVectorEnv`` over single envs: ``outcome`` (and ``cycle`` after a played step),
    each with its ``_outcome`` / ``_cycle`` mask.

    ## Arguments
    ``num_envs`` (>= 1), ``rules`` (:class:`~keeperlab.TrialRules`), ``observation`` (only
    "paper"), ``decision_interval`` (cycles each action is played, default 1).
    """

    metadata = {"autoreset_mode": AutoresetMode.NEXT_STEP, "render_modes": []}

    def __init__(self, num_envs=1, rules=None, observation="paper", decision_interval=1):
        self.num_envs = check_int("num_envs", num_envs, 1)
        self.rules = TrialRules() if rules is None else rules
        if not isinstance(self.rules, TrialRules):
            raise ValueError(f"rules must be a TrialRules, got {type(self.rules).__name__}")
        if observation != "paper":
            raise ValueError(f"observation must be 'paper' for the vector env, got {observation!r}")
        self.decision_interval = check_int("decision_interval", decision_interval, 1)
        self.single_action_space = spaces.Discrete(2)
        self.single_observation_space = spaces.Box(-1.0, 1.0, (N_VARIABLES,), np.float32)
        self.action_space = batch_space(self.single_action_space, self.num_envs)
        self.observation_space = batch_space(self.single_observation_space, self.num_envs)
        self._rules = self.rules.to_array()
        self._states = np.zeros((self.num_envs, S.STATE_SIZE))
        self._rngs = None
        self._pending = np.zeros(self.num_envs, dtype=np.bool_)
        self._obs = np.zeros((self.num_envs, N_VARIABLES), dtype=np.float32)
        self._rewards = np.zeros(self.num_envs)
        self._terminated = np.zeros(self.num_envs, dtype=np.bool_)
        self._outcomes = np.zeros(self.num_envs, dtype=np.int64)

    def _seed(self, seed):
        if seed is None:
            seeds = [None] * self.num_envs
        elif isinstance(seed, (int, np.integer)) and not isinstance(seed, bool):
            seeds = [int(seed) + i for i in range(self.num_envs)]
        elif isinstance(seed, (list, tuple)) and len(seed) == self.num_envs:
            seeds = list(seed)
        else:
            raise ValueError(f"seed must be None, an int or a list of {self.num_envs} ints, "
                             f"got {seed!r}")
        self._rngs = typed.List([seeding.np_random(s)[0] for s in seeds])

    def _step_all(self, actions):
        """One step of every trial in one compiled call (:func:`.kernels.vector.step_all`),
        into the env's buffers; a pending trial is reset instead."""
        kv.step_all(self._states, self._rules, self._rngs, actions, self.decision_interval,
                    self._pending, self._obs, self._rewards, self._terminated, self._outcomes)

    def reset(self, *, seed=None, options=None):
        """Reset every trial. With a seed each trial starts afresh (as a seeded single env);
        without one the players keep their body angles and the generators go on."""
        if seed is not None or self._rngs is None:
            self._seed(seed)
            self._states[:] = 0.0
        self._pending[:] = True  # every trial reset by one step (which clears pending)
        self._step_all(np.zeros(self.num_envs, dtype=np.int64))
        return self._obs.copy(), {"outcome": np.full(self.num_envs, Outcome.IN_GAME.name,
                                                     dtype=object),
                                  "_outcome": np.ones(self.num_envs, dtype=np.bool_)}

    def step(self, actions):
        actions = np.asarray(actions)
        if actions.shape != (self.num_envs,) or not np.isin(actions, (0, 1)).all():
            raise ValueError(f"actions must be {self.num_envs} values of 0 (MOVE) or 1 "
                             f"(INTERCEPT), got {actions!r}")
        if self._rngs is None:
            raise RuntimeError("call reset() before step()")
        self._step_all(actions.astype(np.int64))
        played = self._outcomes >= 0
        outcome = np.where(played, OUTCOME_NAMES[np.maximum(self._outcomes, 0)],
                           Outcome.IN_GAME.name).astype(object)
        cycle = np.where(played, self._states[:, S.CYCLE], 0).astype(np.int64)
        infos = {"outcome": outcome, "_outcome": np.ones(self.num_envs, dtype=np.bool_),
                 "cycle": cycle, "_cycle": played}
        return (self._obs.copy(), self._rewards.copy(), self._terminated.copy(),
                np.zeros(self.num_envs, dtype=np.bool_), infos)


def register():
    if ENV_ID not in gymnasium.registry:
        gymnasium.register(id=ENV_ID, entry_point="keeperlab.envs:GoalkeeperEnv",
                           vector_entry_point="keeperlab.envs:GoalkeeperVectorEnv")


register()
