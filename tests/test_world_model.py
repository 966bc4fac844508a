"""The keeper's world model (TrialRules(perception="world")): when it sees, what it sees,
and what it believes in between."""

import math

import numpy as np
from builders import make_state

from keeperlab.constants import KICKABLE_AREA
from keeperlab.kernels import state as S
from keeperlab.kernels import view as V
from keeperlab.kernels import world_model as W
from keeperlab.kernels.intercept_table import new_table

K = S.KEEPER


def stepped(state, cycles, synch=False, rng=None):
    """Beliefs after ``cycles`` perception updates, the true state moving the ball on."""
    rng = rng or np.random.default_rng(0)
    seen = []
    for t in range(cycles):
        W.update_beliefs(state, t, synch, rng)
        seen.append(state[S.WM_BALL_SEEN] > 0.0)
        state[S.BX] += state[S.BVX]
        state[S.BY] += state[S.BVY]
        state[S.BVX] *= 0.94
        state[S.BVY] *= 0.94
    return seen


def _sees(width, synch, cycles):
    state = make_state()
    W.reset_beliefs(state, True)
    state[S.WM_VIEW] = width
    return [W.next_see(state, synch) for _ in range(cycles)]


def test_see_timing_of_the_agent_and_the_npc():
    # a fresh run's first see 50 ms into the first cycle, then one period after the last
    assert _sees(W.NORMAL, False, 6) == [True, False, True, True, False, True]  # 150 ms
    assert all(_sees(W.NARROW, False, 6))  # every 75 ms
    assert _sees(W.WIDE, True, 6) == [True, False, False, True, False, False]  # 3 cycles
    assert _sees(W.NORMAL, True, 4) == [True, False, True, False]


def test_the_agents_neck_scans_every_other_cycle_beyond_3_m():
    state = make_state(ball=(40.0, 2.0), keeper=(50.0, 0.0, 180.0))
    W.reset_beliefs(state, True)
    seen = stepped(state, 8)
    assert seen == [True, False] * 4  # looks at the ball, then scans
    close = make_state(ball=(48.0, 0.5), keeper=(50.0, 0.0, 180.0))
    W.reset_beliefs(close, True)
    assert all(stepped(close, 6))  # within 3 m it is sensed with every see


def test_the_goalie_npc_keeps_looking_at_a_central_ball():
    state = make_state(ball=(40.0, 2.0), keeper=(50.0, 0.0, 180.0))
    W.reset_beliefs(state, True)
    assert all(stepped(state, 6, synch=True))


def test_a_ball_behind_the_body_is_out_of_the_necks_reach():
    state = make_state(ball=(40.0, 0.0), keeper=(50.0, 0.0, 0.0))  # facing away
    W.reset_beliefs(state, True)
    assert not any(stepped(state, 4))


def test_sightings_are_quantised_and_unseen_balls_are_predicted():
    state = make_state(ball=(30.0, 5.0), ball_vel=(1.0, 0.0), keeper=(50.0, 0.0, 180.0))
    W.reset_beliefs(state, True)
    state[S.WM_BVX] = 0.0  # it believes the ball at rest: only a sighting corrects that
    W.update_beliefs(state, 0, True, np.random.default_rng(0))
    d = math.hypot(30.0 - 50.0, 5.0)
    error = math.hypot(state[S.WM_BX] - 30.0, state[S.WM_BY] - 5.0)
    assert 0.0 < error <= 0.055 * d
    assert abs(state[S.WM_BVX] - 1.0) <= 0.02 * 21.0 + 1e-9  # dist_chg quantisation
    # now unseen (a scan): the belief moves on with its velocity and decays it
    state[S.WM_LOOKING] = 0.0
    x, vx = state[S.WM_BX], state[S.WM_BVX]
    W.update_beliefs(state, 1, False, np.random.default_rng(0))
    assert state[S.WM_BX] == x + vx and state[S.WM_BVX] == vx * 0.94


def test_the_keeper_decides_on_its_beliefs():
    state = make_state(ball=(30.0, 5.0), keeper=(50.0, 0.0, 180.0))
    W.reset_beliefs(state, True)
    state[S.WM_BX] = 28.0
    seen = np.empty_like(state)
    W.believed_state(state, seen)
    assert seen[S.BX] == 28.0 and state[S.BX] == 30.0
    assert seen[K + S.PX] == state[K + S.PX]  # its own state is its own


def test_after_a_reset_the_attacker_searches_for_the_ball():
    from keeperlab.kernels.referee import reset_field
    from keeperlab.rules import TrialRules

    state = make_state(ball=(52.8, 1.0), attacker=(45.0, 0.0, 0.0))  # a goal was just scored
    W.reset_attacker_belief(state, True)
    state[S.CYCLE] = 60.0  # a trial was played: the next reset keeps the belief
    reset_field(state, TrialRules().to_array(), np.random.default_rng(3))
    assert (state[S.AWM_BX], state[S.AWM_BY]) == (52.8, 1.0)
    lost_at = found_at = None
    for t in range(12):
        W.update_attacker_belief(state, t)
        if state[S.AWM_LOST] > 0.0 and lost_at is None:
            lost_at = t
        if lost_at is not None and state[S.AWM_LOST] == 0.0:
            found_at = t
            break
        if state[S.AWM_LOST] > 0.0:  # searching: it turns toward the other side
            state[S.ATTACKER + S.BODY] = W.normalize_deg(state[S.ATTACKER + S.BODY] + 90.0)
    assert lost_at is not None and found_at is not None and found_at > lost_at
    assert math.hypot(state[S.AWM_BX] - state[S.BX], state[S.AWM_BY] - state[S.BY]) < 2.0


def test_a_fresh_runs_first_reset_shows_both_agents_the_placed_layout():
    from keeperlab.kernels.referee import reset_field
    from keeperlab.kernels.trial import new_state
    from keeperlab.rules import TrialRules

    state = new_state()  # a run's first trial: nothing placed yet
    reset_field(state, TrialRules().to_array(), np.random.default_rng(5))
    a = S.ATTACKER
    assert (state[S.WM_AX], state[S.WM_AY]) == (state[a + S.PX], state[a + S.PY])
    assert (state[S.AWM_BX], state[S.AWM_BY]) == (state[S.BX], state[S.BY])
    assert state[a + S.PX] != 0.0


def test_a_fresh_run_starts_with_the_ball_seen():
    state = make_state(ball=(5.0, 1.0), attacker=(0.0, 0.0, 0.0))
    W.reset_attacker_belief(state, True)
    assert (state[S.AWM_BX], state[S.AWM_BY]) == (5.0, 1.0) and state[S.AWM_LOST] == 0.0


def test_the_keeper_forgets_a_ghost_and_finds_the_ball():
    # after a goal the keeper still believes the ball in its net; the new ball is elsewhere
    state = make_state(ball=(8.0, -10.0), keeper=(50.0, 0.0, 0.0))
    W.reset_beliefs(state, True)
    state[S.WM_BX], state[S.WM_BY] = 53.0, 1.0
    W.reset_beliefs(state, False)  # a later trial's reset keeps the belief
    assert (state[S.WM_BX], state[S.WM_BY]) == (53.0, 1.0)
    lost = found = None
    seen = np.empty_like(state)
    for t in range(20):
        W.update_beliefs(state, t, False, np.random.default_rng(0))
        W.believed_state(state, seen)
        V.choose_view(state, seen, np.zeros(3), False, new_table())  # a lost ball: WIDE, as soon as it may
        if state[S.WM_LOST] > 0.0 and lost is None:
            lost = t
        if lost is not None and state[S.WM_LOST] == 0.0:
            found = t
            break
    assert lost is not None and found is not None
    assert math.hypot(state[S.WM_BX] - 8.0, state[S.WM_BY] + 10.0) < 3.0


def _dribbling(keeper=(45.0, 0.0, 180.0), attacker=(38.0, 0.0), ball=(38.6, 0.0)):
    state = make_state(ball=ball, ball_vel=(0.5, 0.0), attacker=(*attacker, 0.0),
                       keeper=keeper)
    W.reset_beliefs(state, True)
    return state


def test_a_kickable_attacker_stops_the_keepers_believed_ball():
    # librcsc's setOpponentControlEffect: the ball at the attacker's feet is believed at rest
    state = _dribbling()
    W.update_beliefs(state, 0, False, np.random.default_rng(0))
    assert state[S.WM_BVX] != 0.0  # seen with its velocity
    W.keeper_opponent_control(state)
    assert state[S.WM_BVX] == 0.0 and state[S.WM_BVY] == 0.0
    # and the zero is what it predicts with: unseen, the believed ball stays where it was
    state[S.WM_LOOKING] = 0.0
    x = state[S.WM_BX]
    state[S.BX] += 3.0  # kicked away, out of the cone
    W.update_beliefs(state, 1, False, np.random.default_rng(0))
    assert state[S.WM_BX] == x


def test_the_kickable_test_has_librcscs_margins():
    # 2 % of each distance from the keeper, at most 0.25 m each, beyond the kickable area
    far = _dribbling(keeper=(52.0, 0.0, 180.0), ball=(38.0 + 1.085 + 0.4, 0.0))
    W.update_beliefs(far, 0, False, np.random.default_rng(0))
    ball_d = math.hypot(far[S.WM_BX] - 52.0, far[S.WM_BY])
    att_d = math.hypot(far[S.WM_AX] - 52.0, far[S.WM_AY])
    gap = math.hypot(far[S.WM_AX] - far[S.WM_BX], far[S.WM_AY] - far[S.WM_BY])
    margin = min(0.25, 0.02 * ball_d) + min(0.25, 0.02 * att_d)
    W.keeper_opponent_control(far)
    assert (far[S.WM_BVX] == 0.0) == (gap < 1.085 + margin)
    assert W.believes_opponent_kickable(0.0, 0.0, 10.0, 0.0, 0.0, 11.3, 0.0, 0.0, False)
    assert not W.believes_opponent_kickable(0.0, 0.0, 10.0, 0.0, 0.0, 11.6, 0.0, 0.0, False)


def test_the_kickable_test_is_librcscs_formula_at_its_widest_margin():
    # an opponent the ball is at least the kickable area plus 0.5 m (two 0.25 m caps) from
    # is passed over before the two distances are taken: the verdict is the formula's, for
    # a player far enough for both caps (40 m) and one nearer (10-30 m)
    def dist(dx, dy):
        return math.sqrt(dx * dx + dy * dy)

    rng = np.random.default_rng(3)
    widest = KICKABLE_AREA + 0.5
    gaps = [widest, np.nextafter(widest, 0.0), np.nextafter(widest, 2.0),
            *rng.uniform(widest - 0.05, widest + 0.05, 200)]
    verdicts = set()
    for g in gaps:
        for sx, sy in ((0.0, 0.0), (30.0 - 20.0 * rng.random(), 5.0)):
            angle = rng.uniform(-math.pi, math.pi)
            bx, by = 40.0, 2.0
            ox, oy = bx + g * math.cos(angle), by + g * math.sin(angle)
            margin = min(0.25, 0.02 * dist(bx - sx, by - sy)) + \
                min(0.25, 0.02 * dist(ox - sx, oy - sy))
            expected = dist(ox - bx, oy - by) < KICKABLE_AREA + margin
            assert W.believes_opponent_kickable(sx, sy, ox, oy, 0.0, bx, by, 0.0, False) == expected
            verdicts.add(expected)
    assert verdicts == {True, False}


def test_no_effect_for_a_stale_or_tackling_opponent_or_when_the_keeper_can_kick():
    assert not W.believes_opponent_kickable(0.0, 0.0, 10.0, 0.0, 3.0, 10.5, 0.0, 1.0, False)
    assert W.believes_opponent_kickable(0.0, 0.0, 10.0, 0.0, 2.0, 10.5, 0.0, 1.0, False)
    assert not W.believes_opponent_kickable(0.0, 0.0, 10.0, 0.0, 0.0, 10.5, 0.0, 0.0, True)
    state = _dribbling(keeper=(39.4, 0.5, 180.0))  # the keeper too can kick it
    W.update_beliefs(state, 0, False, np.random.default_rng(0))
    vx = state[S.WM_BVX]
    W.keeper_opponent_control(state)
    assert state[S.WM_BVX] == vx


def test_the_attacker_believes_the_ball_stopped_by_a_kickable_keeper():
    state = make_state(ball=(45.0, 0.0), ball_vel=(0.5, 0.0), attacker=(42.0, 0.0, 0.0),
                       keeper=(45.9, 0.0, 180.0))
    W.reset_attacker_belief(state, True)
    W.update_attacker_belief(state, 0)
    assert state[S.AWM_BVX] != 0.0
    W.attacker_opponent_control(state, False)
    assert state[S.AWM_BVX] == 0.0 and state[S.AWM_BVY] == 0.0


def test_the_effect_is_a_rule():
    from keeperlab.rules import TrialRules
    from keeperlab.simulator import simulate

    on = simulate("intercept", 20, 3)
    off = simulate("intercept", 20, 3, TrialRules(opponent_control=False))
    assert TrialRules().opponent_control
    assert (on.cycles != off.cycles).any()


def test_the_replayed_keeper_decides_with_the_ball_at_rest_by_a_kickable_attacker():
    # the validation report replays the real keeper's states as its world model holds them
    from keeperlab.kernels.keeper_actions import INTERCEPT
    from keeperlab.kernels.replay import keeper_commands

    state = make_state(ball=(40.0, 0.0), ball_vel=(0.8, 0.3), attacker=(39.2, 0.0, 0.0),
                       keeper=(46.0, 2.0, 180.0))
    states = state[None, :].copy()
    behaviours = np.array([INTERCEPT])
    still = states.copy()
    still[0, S.BVX] = still[0, S.BVY] = 0.0
    assert np.array_equal(keeper_commands(states, behaviours, True),
                          keeper_commands(still, behaviours, False))
    assert not np.array_equal(keeper_commands(states, behaviours, False),
                              keeper_commands(still, behaviours, False))
