"""States built by hand in the global frame, for tests."""

from keeperlab.kernels import state as S
from keeperlab.kernels.physics import place_player
from keeperlab.kernels.trial import new_state


def make_state(ball=(0.0, 0.0), ball_vel=(0.0, 0.0), attacker=(-20.0, 0.0, 0.0),
               keeper=(52.5, 0.0, 180.0), attacker_vel=(0.0, 0.0), keeper_vel=(0.0, 0.0)):
    """A fresh state with the given ball, attacker (x, y, body) and keeper (x, y, body)."""
    state = new_state()
    state[S.BX], state[S.BY] = ball
    state[S.BVX], state[S.BVY] = ball_vel
    place_player(state, S.ATTACKER, attacker[0], attacker[1], attacker[2])
    place_player(state, S.KEEPER, keeper[0], keeper[1], keeper[2])
    state[S.ATTACKER + S.PVX], state[S.ATTACKER + S.PVY] = attacker_vel
    state[S.KEEPER + S.PVX], state[S.KEEPER + S.PVY] = keeper_vel
    state[S.PREV_BX], state[S.PREV_BY] = ball
    return state
