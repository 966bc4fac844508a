"""The keeper's interception table: its own reach, the attacker's, and its own interception
candidates, each computed at most once per decision on the keeper's belief and read by every
behaviour of that decision and by its view (model §3.1).

librcsc builds one ``InterceptTable`` per cycle (``WorldModel::updateJustBeforeDecision``,
rcsc/player/intercept_table.cpp) before the player decides; its behaviours
(``Bhv_BasicMove``, ``RoleGoalie``, ``Body_Intercept2009``) and ``View_Tactical`` all read
that one table. Here it is filled lazily, so that a decision that needs no reach (the
Agent2D goalie's catch, a tackle, HFO's NOOP steps) computes none, and what it holds is
what the separate searches would return, bit for bit:

- ``self_min``: ``InterceptTable::selfReachCycle`` (0 when the ball is kickable), the first
  candidate of SelfInterceptV13 (:func:`.self_intercept.self_reach_cycle`);
- ``opp_min``: the attacker's reach as the keeper predicts it (``PlayerIntercept``);
- the candidates of SelfInterceptV13 as far as Body_Intercept2009 can use them with that
  ``opp_min`` (:func:`.self_intercept.unused_from`); their first row is ``self_min``'s, and
  a search made for ``self_min`` alone is gone on with (:func:`.self_intercept.resume_intercept`).

A table is a tuple ``(counts, rows)``: int64[4] (self_min, opp_min, candidate rows, rows of
a first-candidate search; -1 until computed) and float64[MAX_CANDIDATES, N_FIELDS]
(:mod:`.self_intercept`'s candidate rows).
"""

import numpy as np

from ..constants import PITCH_HALF_LENGTH
from .intercept import player_reach_cycle
from .jit import kernel
from .self_intercept import (
    MAX_CANDIDATES,
    N_FIELDS,
    in_kickable_area,
    reach_from,
    resume_intercept,
    self_intercept,
    self_reach_cycle,
)
from .state import ATTACKER, KEEPER

SELF_MIN, OPP_MIN, N_ROWS, N_FIRST = 0, 1, 2, 3  # slots of a table's counts (N_FIRST: the
# rows of a search for the first candidate alone)
UNKNOWN = -1


@kernel
def new_table():
    """An empty table for one decision."""
    return np.full(4, UNKNOWN, np.int64), np.empty((MAX_CANDIDATES, N_FIELDS))


@kernel
def reset_table(table):
    """Empty ``table`` for a new decision (its rows are written before they are read)."""
    table[0][:] = UNKNOWN


@kernel
def keeper_self_min(state):
    """The keeper's own reach cycle (``SelfInterceptV13``, :mod:`.self_intercept`)."""
    return self_reach_cycle(state, KEEPER, True, PITCH_HALF_LENGTH)


@kernel
def attacker_reach(state):
    """The attacker's reach cycle as the keeper predicts it (``PlayerIntercept``)."""
    return player_reach_cycle(state, ATTACKER, False, KEEPER)


@kernel
def opponent_reach(state, table):
    """The attacker's reach cycle, from ``table`` (computed the first time)."""
    counts = table[0]
    if counts[OPP_MIN] == UNKNOWN:
        counts[OPP_MIN] = attacker_reach(state)
    return counts[OPP_MIN]


@kernel
def self_reach(state, table):
    """The keeper's reach cycle (``InterceptTable::selfReachCycle``: 0 for a kickable ball,
    else the first candidate's cycle), from ``table``: its candidates' first row when they
    are there, else a search for the first candidate, kept for :func:`candidates` to go on
    with."""
    counts, rows = table
    if counts[SELF_MIN] == UNKNOWN:
        if not in_kickable_area(state, KEEPER):
            counts[N_FIRST] = self_intercept(state, KEEPER, True, PITCH_HALF_LENGTH, rows, True)
        counts[SELF_MIN] = reach_from(state, KEEPER, rows)
    return counts[SELF_MIN]


@kernel
def candidates(state, table):
    """The keeper's interception candidates as Body_Intercept2009 reads them with the
    attacker's reach: the number of rows of ``table[1]`` that hold them (a search for the
    reach alone is gone on with, not repeated)."""
    counts, rows = table
    if counts[N_ROWS] == UNKNOWN:
        opp_min = opponent_reach(state, table)
        if counts[N_FIRST] != UNKNOWN:
            counts[N_ROWS] = resume_intercept(state, KEEPER, True, PITCH_HALF_LENGTH, rows,
                                              counts[N_FIRST], opp_min)
        else:
            counts[N_ROWS] = self_intercept(state, KEEPER, True, PITCH_HALF_LENGTH, rows,
                                            False, opp_min)
            if counts[SELF_MIN] == UNKNOWN:
                counts[SELF_MIN] = reach_from(state, KEEPER, rows)
    return counts[N_ROWS]
