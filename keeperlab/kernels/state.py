"""Layout of the flat ``float64`` state vector that every kernel reads and writes.

A trial's whole state lives in one 1-D array so that it is cheap to copy, compare and hand
across the numba boundary. Positions and velocities are in the server's **global frame**
(offense attacks +x, the defended goal is on x = +52.5), in metres and metres per cycle;
body angles are degrees in (-180, 180], 0 pointing to +x.

Players are blocks of ``PLAYER_FIELDS`` values at offsets ``ATTACKER`` and ``KEEPER``; a field
of a player is ``state[player + FIELD]``.
"""

import numpy as np

# ball block
BX, BY, BVX, BVY, BAX, BAY = 0, 1, 2, 3, 4, 5

# offsets of the fields inside a player block
PX = 0  # m
PY = 1  # m
PVX = 2  # m/cycle
PVY = 3  # m/cycle
PAX = 4  # m/cycle^2, acceleration accumulated this cycle
PAY = 5
BODY = 6  # deg
STAMINA = 7
EFFORT = 8
RECOVERY = 9
CAPACITY = 10
FROZEN = 11  # cycles left frozen after a tackle
CATCH_BAN = 12  # cycles left before the goalie may try another catch
RECOVER_MODE = 13  # 1 while Strategy::get_normal_dash_power's recover mode is on
PLAYER_FIELDS = 14

# The two block offsets are numpy integers, not Python ints: numba types a Python int it reads
# from a global as a literal and compiles every kernel taking a player argument once per
# player (and each kernel under it), where an int64 constant compiles it once. Indexing
# reads the same either way.
_ATTACKER, _KEEPER = 6, 6 + PLAYER_FIELDS
ATTACKER = np.int64(_ATTACKER)
KEEPER = np.int64(_KEEPER)

# referee block (HFORef)
_REF = _KEEPER + PLAYER_FIELDS
CYCLE = _REF + 0  # cycles since the trial started
UNTOUCHED = _REF + 1  # cycles since anybody was within kickable distance
TURNOVER = _REF + 2  # cycles a defender was within kickable distance (HFO's counter)
PREV_BX = _REF + 3  # ball position at the previous analysis (for OUT_OF_BOUNDS)
PREV_BY = _REF + 4
HOLDER = _REF + 5  # 0 nobody, 1 attacker, 2 keeper (last player within kickable distance)
OUTCOME = _REF + 6  # last outcome code (keeperlab.kernels.referee)

# The ball, player and referee blocks: what a recorded game's row holds (the real server's
# traces, keeperlab.validation.trace_states). The blocks below (intentions, beliefs, views)
# are the agents' own; a recorded row's state starts them at zero.
RECORDED_FIELDS = _REF + 7

# attacker intention block (a queued Agent2D intention: IntentionNormalDribble's turns and
# dashes toward the dribble's target, or IntentionTurnTo after a turn-to-forward kick)
_INT = RECORDED_FIELDS
INTENTION = _INT + 0  # 0 none, 1 dribble, 2 turn to a point
INT_TURNS = _INT + 1  # queued turns
INT_DASHES = _INT + 2  # queued full-power dashes
INT_TX = _INT + 3  # dribble target / point to face, m
INT_TY = _INT + 4

N_INTENTION = 5

# the keeper's world model (keeperlab.kernels.world_model): its belief of the ball and the
# attacker, and its perception's own state
_WM = _INT + N_INTENTION
WM_BX = _WM + 0  # m, believed ball
WM_BY = _WM + 1
WM_BVX = _WM + 2  # m/cycle
WM_BVY = _WM + 3
WM_AX = _WM + 4  # m, believed attacker
WM_AY = _WM + 5
WM_AVX = _WM + 6
WM_AVY = _WM + 7
WM_BALL_SEEN = _WM + 8  # 1 when the ball was seen last cycle
WM_LOOKING = _WM + 9  # 1 when the neck points at the ball this cycle
WM_VIEW = _WM + 10  # view width code (NARROW, NORMAL, WIDE)
WM_MISSES = _WM + 11  # sees in which the believed ball should have been seen and was not
WM_LOST = _WM + 12  # 1 once that happened twice: the ball is searched for
WM_BALL_COUNT = _WM + 13  # cycles since the keeper saw the ball (librcsc's posCount)
WM_ATT_COUNT = _WM + 14  # cycles since it saw the attacker
WM_NEXT_SEE = _WM + 15  # ms from the start of the previous cycle to the next see message
WM_SEE_MS = _WM + 16  # ms into its cycle at which the last see arrived (its see timing)
WM_SAW = _WM + 17  # 1 when a see arrived this cycle (the view may change only then)

# the attacker's belief of the ball (keeperlab.kernels.world_model)
_AWM = _WM + 18
AWM_BX = _AWM + 0  # m
AWM_BY = _AWM + 1
AWM_BVX = _AWM + 2  # m/cycle
AWM_BVY = _AWM + 3
AWM_MISSES = _AWM + 4  # sees in which the believed ball should have been seen and was not
AWM_LOST = _AWM + 5  # 1 once that happened twice: the ball is searched for
AWM_VIEW = _AWM + 6  # view width code

# the attacker's view and its belief of the keeper, kept only with perception "librcsc"
# (keeperlab.kernels.attacker_view; librcsc PlayerObject, counts in cycles since seen)
_AK = _AWM + 7
AK_X = _AK + 0  # m, believed keeper
AK_Y = _AK + 1
AK_VX = _AK + 2  # m/cycle
AK_VY = _AK + 3
AK_BODY = _AK + 4  # deg
AK_POS_COUNT = _AK + 5
AK_VEL_COUNT = _AK + 6
AK_BODY_COUNT = _AK + 7
AK_SEEN_X = _AK + 8  # m, where it was last seen or felt
AK_SEEN_Y = _AK + 9
AK_SEEN_COUNT = _AK + 10
AK_GHOST = _AK + 11  # sees with its believed position in view and nobody there
AK_KNOWN = _AK + 12  # 1 while the world model holds it (forgotten at posCount 30)
AV_FACE = _AK + 13  # deg, global: where the next see's cone points (body + neck)
AV_SINCE_SEE = _AK + 14  # cycles since the last see
AV_SAW = _AK + 15  # 1 when this cycle had a see
AV_BALL_COUNT = _AK + 16  # the attacker's ball posCount: cycles since it saw or felt the ball
AV_BALL_VEL_COUNT = _AK + 17  # cycles since it saw the ball's velocity (seenVelCount)
AV_SELF_MIN = _AK + 18  # its interception table of this decision: its own reach cycle
AV_OPP_MIN = _AK + 19  # and the keeper's (set by the intercept decision, read by its neck)
COUNT_CAP = 1000.0  # librcsc's counts stop here
DIR_COUNT = _AK + 20  # 72 bins of 5 deg: cycles since each direction was in the cone
N_DIR_BINS = 72

STATE_SIZE = DIR_COUNT + N_DIR_BINS

NOBODY, HOLDER_ATTACKER, HOLDER_KEEPER = 0, 1, 2
NO_INTENTION, INTENTION_DRIBBLE, INTENTION_TURN = 0, 1, 2
