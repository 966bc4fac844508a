"""keeperlab: goalkeeper reinforcement learning in RoboCup 2D Half Field Offense, without the
C++ server: a numba simulator of a 1 attacker vs 1 keeper HFO trial, the keepers, and the
studies of the paper it reproduces."""

__version__ = "0.1.0"

from .outcomes import Outcome, outcome_counts, success_rate
from .rules import TrialRules
from .sarsa import Convergence, SarsaKeeper, SarsaParams, evaluate, train
from .simulator import KEEPERS, KeeperAction, Simulation, Trial, simulate
from .tilecoding import TileCoder

__all__ = [
    "Convergence",
    "KEEPERS",
    "SarsaKeeper",
    "SarsaParams",
    "TileCoder",
    "evaluate",
    "train",
    "KeeperAction",
    "Outcome",
    "Simulation",
    "Trial",
    "TrialRules",
    "outcome_counts",
    "simulate",
    "success_rate",
]
