"""The learned keeper: linear Sarsa(lambda) over tile-coded state variables (paper §IV).

    keeper, training = train(seed=1)             # until the 10-episode average converges
    keeper.save("keeper.npz"); keeper = SarsaKeeper.load("keeper.npz")
    result = evaluate(keeper, episodes=50, seed=2)   # greedy, learning off

Learning runs entirely in numba (:mod:`keeperlab.kernels.sarsa`) on the same simulator as
every other keeper, so a trained keeper meets the same start states as the others under the
same seed.
"""

import json
import time
from dataclasses import asdict, dataclass, field
from pathlib import Path

import numpy as np

from . import __version__
from .checks import check_int, check_unit_interval
from .convergence import Convergence
from .kernels import sarsa as ks
from .kernels.referee import OUTCOME_NAMES
from .rules import TrialRules
from .simulator import Simulation, cycles_per_second, generators
from .tilecoding import TileCoder

TRACE_KINDS = {"replacing": ks.REPLACING, "accumulating": ks.ACCUMULATING}
REPRESENTATIONS = {"tiles": ks.TILES, "table": ks.TABLE}
DISCOUNTS = {"decision": ks.PER_DECISION, "cycle": ks.PER_CYCLE}
TRACE_CUTS = {"none": ks.NO_CUT, "watkins": ks.WATKINS}
REWARDS = {"save_goal": ks.SAVE_GOAL, "hfo_defense": ks.HFO_DEFENSE}


@dataclass(frozen=True)
class SarsaParams:
    """Sarsa(lambda) settings.

    Arguments:
        alpha: step size (paper: 0.1), divided by the number of active features.
        gamma: discount (paper: 0.9), per decision or per cycle (``discount``).
        lam: trace decay lambda (not in the paper; 0.9 as the HFO Sarsa work it cites).
        epsilon: exploration rate while training (not in the paper; 0.1, likewise).
        traces: "replacing" or "accumulating".
        decision_interval: cycles each chosen action is played (1: a decision every cycle).
        trace_cutoff: traces below this are dropped (HFO's agents: 0.01).
        representation: "tiles" (a weight per tile and action) or "table" (a weight per joint
            tile code of all six variables and action).
        discount: "decision" (gamma once per decision) or "cycle" (gamma^k for a decision
            held k cycles, and the rewards inside it discounted per cycle).
        trace_cut: "none" (traces kept on exploratory actions) or "watkins" (cleared when the
            next action is not greedy).
        bias: a feature active in every state, besides the tiles or the table row.
        reward: terminal rewards, "save_goal" (+1 save, -1 goal: the paper) or "hfo_defense"
            (HFO's example defense agent: -1 goal, +1 captured or out of bounds, 0 out of
            time).
        cycle_cost: reward subtracted every cycle played (0: none).
    """

    alpha: float = 0.1
    gamma: float = 0.9
    lam: float = 0.9
    epsilon: float = 0.1
    traces: str = "replacing"
    decision_interval: int = 1
    trace_cutoff: float = 0.01
    representation: str = "tiles"
    discount: str = "decision"
    trace_cut: str = "none"
    bias: bool = False
    reward: str = "save_goal"
    cycle_cost: float = 0.0

    def __post_init__(self):
        if isinstance(self.alpha, bool) or not isinstance(self.alpha, (int, float)) or not (
            0.0 < self.alpha <= 1.0
        ):
            raise ValueError(f"alpha must be a number in (0, 1], got {self.alpha!r}")
        for name in ("gamma", "lam", "epsilon", "trace_cutoff"):
            check_unit_interval(name, getattr(self, name))
        for name, choices in (("traces", TRACE_KINDS), ("representation", REPRESENTATIONS),
                              ("discount", DISCOUNTS), ("trace_cut", TRACE_CUTS),
                              ("reward", REWARDS)):
            if getattr(self, name) not in choices:
                raise ValueError(f"{name} must be one of {sorted(choices)}, "
                                 f"got {getattr(self, name)!r}")
        check_int("decision_interval", self.decision_interval, 1)
        if not isinstance(self.bias, bool):
            raise ValueError(f"bias must be True or False, got {self.bias!r}")
        check_unit_interval("cycle_cost", self.cycle_cost)

    def to_array(self, epsilon=None):
        learner = np.zeros(ks.LEARNER_SIZE)
        learner[ks.ALPHA] = self.alpha
        learner[ks.GAMMA] = self.gamma
        learner[ks.LAMBDA] = self.lam
        learner[ks.EPSILON] = self.epsilon if epsilon is None else epsilon
        learner[ks.TRACES] = TRACE_KINDS[self.traces]
        learner[ks.INTERVAL] = self.decision_interval
        learner[ks.CUTOFF] = self.trace_cutoff
        learner[ks.REPRESENTATION] = REPRESENTATIONS[self.representation]
        learner[ks.DISCOUNT] = DISCOUNTS[self.discount]
        learner[ks.CUT] = TRACE_CUTS[self.trace_cut]
        learner[ks.BIAS] = 1.0 if self.bias else 0.0
        learner[ks.REWARD] = REWARDS[self.reward]
        learner[ks.CYCLE_COST] = self.cycle_cost
        return learner


@dataclass(eq=False)
class SarsaKeeper:
    """A Sarsa keeper: its tile coder, its settings and its weights (float64[2, features])."""

    coder: TileCoder = field(default_factory=TileCoder.paper)
    params: SarsaParams = field(default_factory=SarsaParams)
    weights: np.ndarray = None

    def __post_init__(self):
        size = self.n_weights_per_action()
        if self.weights is None:
            self.weights = np.zeros((2, size))
        self.weights = np.asarray(self.weights, dtype=float)
        if self.weights.shape != (2, size):
            raise ValueError(f"weights must have shape (2, {size}), got {self.weights.shape}")
        if not np.all(np.isfinite(self.weights)):
            raise ValueError("weights must be finite")

    def n_weights_per_action(self):
        """Tile features or joint-table rows, and the bias feature (last) if any."""
        if self.params.representation == "table":
            self.coder.require_joint_table()
            size = self.coder.n_joint_states
        else:
            size = self.coder.n_features
        return size + 1 if self.params.bias else size

    def kernel_args(self):
        low, width, offsets, ranks, radix = self.coder.arrays()
        return low, width, offsets, self.coder.tiles, ranks, radix

    def save(self, path):
        """Write weights and settings to ``path`` (.npz), atomically."""
        path = Path(path)
        meta = {"keeperlab": __version__, "coder": self.coder.to_dict(),
                "params": asdict(self.params)}
        temporary = path.with_name(path.name + ".tmp")
        with open(temporary, "wb") as handle:
            np.savez(handle, weights=self.weights, meta=json.dumps(meta))
        temporary.replace(path)

    @classmethod
    def load(cls, path):
        """Read a keeper written by :meth:`save`; anything else is a ValueError that says so.
        Never unpickles: a weights file holds only arrays and JSON."""
        not_a_keeper = (f"weights file {str(path)!r} is not a keeperlab Sarsa keeper (the .npz "
                        "that SarsaKeeper.save and `keeperlab train` write)")
        try:
            data = np.load(path, allow_pickle=False)
        except FileNotFoundError:
            raise ValueError(f"weights file {str(path)!r} does not exist") from None
        except OSError as error:
            raise ValueError(f"weights file {str(path)!r} cannot be read: "
                             f"{error.strerror or error}") from None
        except Exception:  # numpy's errors for what is not .npy/.npz advise unsafe loading
            raise ValueError(not_a_keeper) from None
        if not isinstance(data, np.lib.npyio.NpzFile):
            raise ValueError(not_a_keeper + ": it holds one bare array")
        try:
            with data:
                weights = data["weights"]
                meta = json.loads(str(data["meta"]))
                coder = TileCoder(**meta["coder"])
                params = SarsaParams(**meta["params"])
        except Exception:
            raise ValueError(not_a_keeper) from None
        return cls(coder=coder, params=params, weights=weights)


@dataclass(frozen=True)
class Training:
    """What a training run returns besides the keeper."""

    episodes: int
    converged: bool
    curve: np.ndarray  # success rate of each window of Convergence.window episodes
    outcomes: np.ndarray
    cycles: np.ndarray  # length of each training trial, in cycles
    seconds: float  # wall time of the training alone

    @property
    def cycles_per_second(self):
        return cycles_per_second(self.cycles, self.seconds)

    @property
    def final_success_rate(self):
        return float(self.curve[-1]) if self.curve.size else float("nan")

    def summary(self):
        return {"episodes": self.episodes, "converged": self.converged,
                "final_success_rate": self.final_success_rate, "curve": self.curve.tolist(),
                "cycles": int(self.cycles.sum()), "seconds": self.seconds,
                "cycles_per_second": self.cycles_per_second}


def train(seed=0, params=SarsaParams(), coder=None, convergence=Convergence(),
          rules=TrialRules()):
    """Train a fresh Sarsa keeper until :class:`Convergence` says stop."""
    if not isinstance(params, SarsaParams):
        raise ValueError(f"params must be a SarsaParams, got {type(params).__name__}")
    if not isinstance(convergence, Convergence):
        raise ValueError(f"convergence must be a Convergence, got {type(convergence).__name__}")
    if not isinstance(rules, TrialRules):
        raise ValueError(f"rules must be a TrialRules, got {type(rules).__name__}")
    keeper = SarsaKeeper(coder=coder or TileCoder.paper(), params=params)
    c = convergence
    start = time.perf_counter()
    outcomes, cycles, curve, episodes, converged = ks.sarsa_train(
        rules.to_array(), *keeper.kernel_args(), keeper.weights, params.to_array(),
        c.max_episodes, c.window, float(c.tolerance), c.patience, c.min_episodes,
        *generators(seed))
    seconds = time.perf_counter() - start
    return keeper, Training(int(episodes), bool(converged), curve, outcomes, cycles, seconds)


def evaluate(keeper, episodes=50, seed=0, rules=TrialRules(), learn=False, epsilon=0.0):
    """Play ``episodes`` trials with ``keeper``: greedy (``epsilon`` 0) and not learning by
    default. With ``learn`` the keeper's weights keep changing, in place. The result's
    ``actions`` counts the decisions taken per action (MOVE, INTERCEPT)."""
    if not isinstance(keeper, SarsaKeeper):
        raise ValueError(f"keeper must be a SarsaKeeper, got {type(keeper).__name__}")
    check_int("episodes", episodes, 1)
    check_unit_interval("epsilon", epsilon)
    if not isinstance(rules, TrialRules):
        raise ValueError(f"rules must be a TrialRules, got {type(rules).__name__}")
    start = time.perf_counter()
    outcomes, cycles, actions = ks.sarsa_run(
        rules.to_array(), *keeper.kernel_args(), keeper.weights, keeper.params.to_array(epsilon),
        int(episodes), bool(learn), *generators(seed))
    seconds = time.perf_counter() - start
    return Simulation("sarsa", outcomes, cycles, seconds, np.zeros(0, dtype=np.int64), actions)


def warm_up(training=True, evaluating=True):
    """Load (or compile) the training kernel and/or the evaluation kernel, with a one-episode
    call of each, so that timings and worker processes find them ready."""
    if training:
        train(convergence=Convergence(window=1, patience=1, min_episodes=1, max_episodes=1))
    if evaluating:
        evaluate(SarsaKeeper(), 1)


class OnlineSarsa:
    """A Sarsa keeper deciding and learning one decision at a time from observations that
    come from outside the simulator (keeperlab's learner on the real HFO server).

        learner = OnlineSarsa(keeper, learn=True, rng=np.random.default_rng(1))
        action = learner.start(obs)          # the first decision of an episode
        action = learner.step(0.0, obs)      # reward of the last decision, the next state
        learner.step(1.0, None)              # a terminal state: the episode's last update

    ``step`` takes the cycles the last decision lasted (1 by default) for a per-cycle
    discount (``SarsaParams.discount``). A keeper with a ``decision_interval`` of k holds each
    action k cycles (:attr:`interval`, fewer when the trial ends) and sums their rewards with
    a :class:`DecisionReward`, as the simulator does.

    ``obs`` are the six normalised variables (:data:`keeperlab.kernels.observation
    .VARIABLE_NAMES`); actions are 0 (MOVE) and 1 (INTERCEPT). The decisions and updates are
    the simulator's own kernels (:func:`keeperlab.kernels.sarsa.next_decision`).
    """

    def __init__(self, keeper, learn=True, epsilon=None, rng=None):
        if not isinstance(keeper, SarsaKeeper):
            raise ValueError(f"keeper must be a SarsaKeeper, got {type(keeper).__name__}")
        if epsilon is not None:
            check_unit_interval("epsilon", epsilon)
        self.keeper = keeper
        self.learn = bool(learn)
        self.rng = rng if rng is not None else np.random.default_rng()
        self._args = keeper.kernel_args()
        self._learner = keeper.params.to_array(epsilon)
        slots = self._args[2].size + 1  # a slot per variable and tiling, one for the bias
        self._active = np.zeros(slots, dtype=np.int64)
        self._next_active = np.zeros(slots, dtype=np.int64)
        self._traces = ks.new_traces(keeper.weights.size)
        self._action = None
        self._m = 0

    @property
    def interval(self):
        """Cycles each decision holds its action (``SarsaParams.decision_interval``)."""
        return self.keeper.params.decision_interval

    def reward(self):
        """A fresh :class:`DecisionReward` for the next decision of this keeper."""
        return DecisionReward(self._learner)

    def _observation(self, obs):
        obs = np.asarray(obs, dtype=float)
        if obs.shape != (6,) or not np.all(np.isfinite(obs)):
            raise ValueError(f"obs must be 6 finite numbers, got {obs!r}")
        return obs

    def start(self, obs):
        """Begin an episode in the state ``obs``; returns the first action."""
        ks.clear_traces(self._traces[0], self._traces[1], self._traces[3])
        self._action, self._m = ks.first_decision(
            self._observation(obs), *self._args, self.keeper.weights, self._learner, self.rng,
            self._active)
        return int(self._action)

    def step(self, reward, obs, cycles=1):
        """The last decision lasted ``cycles`` cycles, earned ``reward`` and led to ``obs``
        (None: a terminal state). Returns the next action, or None at a terminal state."""
        if self._action is None:
            raise RuntimeError("call start() at the beginning of an episode")
        check_int("cycles", cycles, 1)
        terminal = obs is None
        seen = np.zeros(6) if terminal else self._observation(obs)
        action, self._m = ks.next_decision(
            seen, float(reward), int(cycles), terminal, *self._args, self.keeper.weights, self._learner,
            self.learn, self.rng, self._traces, self._action, self._active, self._m,
            self._next_active)
        self._action = None if terminal else int(action)
        return self._action


class DecisionReward:
    """The reward R of one held decision, cycle by cycle: the cycles' terminal rewards less
    the per-cycle cost, each discounted by gamma^j with a per-cycle discount
    (:func:`keeperlab.kernels.sarsa.add_cycle_reward`, the simulator's own sum).

        reward = learner.reward()
        reward.add(OUTCOME_NAMES.index("IN_GAME"))   # each cycle's outcome code
        learner.step(reward.total, obs, cycles=reward.cycles)
    """

    def __init__(self, learner):
        self._learner = learner
        self.total, self._weight, self.cycles = 0.0, 1.0, 0

    def add(self, outcome):
        """A cycle that ended in ``outcome`` (a :data:`keeperlab.kernels.referee.OUTCOME_NAMES`
        index)."""
        if check_int("outcome", outcome, 0) >= len(OUTCOME_NAMES):
            raise ValueError(f"outcome must be an index of {OUTCOME_NAMES}, got {outcome!r}")
        self.total, self._weight = ks.add_cycle_reward(self.total, self._weight, int(outcome),
                                                       self._learner)
        self.cycles += 1
