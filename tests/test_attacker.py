"""The Agent2D attacker: shooting, the chain search over dribbles, the dribble intention,
holding the ball, and what shots do against a passive keeper."""

import math

import numpy as np
import pytest
from builders import make_state

from keeperlab import Outcome, TrialRules, simulate
from keeperlab.kernels import attacker as att
from keeperlab.kernels import commands as cmd
from keeperlab.kernels import intercept as ki
from keeperlab.kernels import kick_table as kt
from keeperlab.kernels import state as S
from keeperlab.kernels import trial as ktrial
from keeperlab.simulator import KEEPERS, generators

A = S.ATTACKER
REACH = np.empty((att.INTERCEPT_CANDIDATES, att.N_FIELDS))  # interception candidates


def decide(state):
    command = np.zeros(3)
    decision = att.attacker_command(state, command)
    return decision, command


def search(state, queued=False, qx=0.0, qy=0.0):
    out = np.empty((att.MAX_CANDIDATES, 9))
    return att.chain_search(state, A, queued, qx, qy, out), out


def test_shoots_at_an_empty_ish_goal_from_15_m():
    state = make_state(ball=(38.2, 0.0), attacker=(37.5, 0.0, 0.0), keeper=(50.5, -6.0, 180.0))
    score, tx, ty, speed, _ = att.best_shot(state, A)
    assert score > att.NOT_FOUND
    assert tx == 52.5 and abs(ty) < 7.01 and speed >= 1.5
    assert ty > 0.0  # away from the keeper standing at the left post
    decision, command = decide(state)
    assert decision == att.DECISION_SHOOT
    assert command[0] == cmd.KICK and command[1] > 50.0


def test_no_shot_beyond_30_m_dribbles_with_an_intention():
    state = make_state(ball=(5.6, 0.0), attacker=(5.0, 0.0, 0.0))
    decision, command = decide(state)
    assert decision in (att.DECISION_SHORT_DRIBBLE, att.DECISION_SELF_PASS)
    assert command[0] == cmd.KICK
    assert state[S.INTENTION] == S.INTENTION_DRIBBLE
    assert state[S.INT_DASHES] >= 2 and state[S.INT_TX] > 5.0


def test_the_chain_takes_the_forward_self_pass_when_unopposed():
    state = make_state(ball=(10.6, 0.0), attacker=(10.0, 0.0, 0.0))
    row, out = search(state)
    assert row >= 0
    assert out[row, att.C_KIND] == att.DECISION_SELF_PASS
    assert out[row, att.C_TX] > 20.0 and abs(out[row, att.C_TY]) < 3.0


def test_the_generators_reject_what_the_keeper_reaches_first():
    state = make_state(ball=(30.6, 0.0), attacker=(30.0, 0.0, 0.0), keeper=(33.0, 0.0, 180.0))
    assert att.short_dribble_goalie_first(state, A, 33.5, 0.0, 5, att.goalie_turns_max(state))
    assert att.self_pass_goalie_first(state, A, 34.0, 0.0, 6, att.goalie_turns_max(state))
    assert not att.short_dribble_goalie_first(state, A, 31.5, -3.0, 3, att.goalie_turns_max(state))
    row, out = search(state)
    assert row >= 0  # something safe remains: it does not run at the keeper
    assert abs(out[row, att.C_TY]) > 1.0 or out[row, att.C_TX] < 32.0


def test_a_candidate_must_beat_the_current_state():
    # facing its own goal deep in the corner, with the keeper in front: nothing beats
    # standing where it is, so the chain keeps the ball (hold)
    state = make_state(ball=(10.6, 0.0), attacker=(10.0, 0.0, 0.0), keeper=(11.5, 0.0, 180.0))
    row, _ = search(state)
    assert row == -1
    decision, command = decide(state)
    assert decision == att.DECISION_HOLD and command[0] == cmd.KICK
    # the hold keeps the ball kickable next cycle, away from the keeper's side
    ball = state.copy()
    from keeperlab.kernels.physics import advance, apply_command
    apply_command(ball, A, command, np.random.default_rng(0), 0.0)
    advance(ball, np.random.default_rng(0), 0.0)
    assert math.hypot(ball[S.BX] - ball[A + S.PX], ball[S.BY] - ball[A + S.PY]) < 1.085
    assert ball[S.BX] < 11.5 - 1.0


def test_a_dribble_ending_where_it_can_shoot_beats_the_current_state():
    # within shooting distance the current state already scores the shot bonus, but a
    # dribble after which it can shoot is the chain [dribble, shoot]: it wins outright
    state = make_state(ball=(36.6, 6.0), attacker=(36.0, 6.0, 0.0), keeper=(51.0, 0.0, 180.0))
    row, out = search(state)
    assert row >= 0
    assert att.can_shoot_from(state, out[row, att.C_TX], out[row, att.C_TY])


def test_the_queued_dribble_wins_ties_and_goes_on():
    state = make_state(ball=(10.6, 0.0), attacker=(10.0, 0.0, 0.0))
    row, out = search(state)
    target = out[row, att.C_TX], out[row, att.C_TY]
    queued, _ = search(state, True, *target)
    assert queued == -2  # the same target, evaluated first: kept on the tie


def test_the_dribble_intention_is_cancelled_when_the_goalie_closes_in():
    free = make_state(ball=(20.6, 0.0), attacker=(20.0, 0.0, 0.0), keeper=(40.0, 0.0, 180.0))
    near = make_state(ball=(20.6, 0.0), attacker=(20.0, 0.0, 0.0), keeper=(21.7, 0.3, 180.0))
    assert not att.goalie_threatens_dribble(free)
    assert att.goalie_threatens_dribble(near)


def test_the_dribble_run_dashes_and_stops_when_it_would_lose_the_ball():
    state = make_state(ball=(22.0, 0.0), ball_vel=(0.5, 0.0), attacker=(20.0, 0.0, 0.0))
    state[S.INTENTION] = S.INTENTION_DRIBBLE
    state[S.INT_TX], state[S.INT_TY] = 26.0, 0.0
    state[S.INT_DASHES] = 4
    decision, command = decide(state)
    assert decision == att.DECISION_RUN and command[0] == cmd.DASH and command[1] > 0.0
    assert state[S.INT_DASHES] == 3
    sideways = make_state(ball=(20.3, 1.6), attacker=(20.0, 0.0, 0.0))
    sideways[S.INTENTION] = S.INTENTION_DRIBBLE
    sideways[S.INT_TX], sideways[S.INT_TY] = 26.0, 0.0
    sideways[S.INT_DASHES] = 4
    assert not att.dribble_step(sideways, A, np.zeros(3))  # the ball 1.6 m to the side


def test_facing_away_with_nobody_near_turns_toward_the_attack():
    state = make_state(ball=(10.6, 0.0), attacker=(10.0, 0.0, 180.0), keeper=(30.0, 0.0, 180.0))
    decision, command = decide(state)
    assert decision == att.DECISION_TURN and command[0] == cmd.TURN


def test_chases_the_ball_without_it():
    state = make_state(ball=(10.0, 0.0), attacker=(0.0, 0.0, 0.0))
    decision, command = decide(state)
    assert decision == att.DECISION_INTERCEPT
    assert command[0] == cmd.DASH and command[1] > 0.0


def test_can_shoot_from_needs_an_open_angle():
    open_goal = make_state(keeper=(52.5, -6.0, 180.0))
    blocked = make_state(keeper=(44.0, 0.0, 180.0))
    assert att.can_shoot_from(open_goal, 40.0, 0.0)
    assert not att.can_shoot_from(blocked, 42.0, 0.0)
    assert not att.can_shoot_from(open_goal, 30.0, 0.0)  # beyond 17 m


def test_the_shoot_generators_goalie_model():
    state = make_state(ball=(38.2, 0.0), attacker=(37.5, 0.0, 0.0), keeper=(50.5, 0.0, 180.0))
    assert att.maybe_goalie_catch(state, A, 0.0, 2.0, 14.3) == 2  # straight at it
    behind = make_state(ball=(38.2, 0.0), attacker=(37.5, 0.0, 0.0), keeper=(30.0, 0.0, 0.0))
    assert att.goalie_ignored_by_shot(behind, A, 0.0)
    assert att.maybe_goalie_catch(behind, A, 0.0, 2.0, 14.3) == 0
    wide = make_state(ball=(38.2, 0.0), attacker=(37.5, 0.0, 0.0), keeper=(50.5, -6.5, 90.0))
    assert att.maybe_goalie_catch(wide, A, 15.0, 3.0, 14.8) == 0  # far post, full speed


def test_the_goalie_check_counts_the_cycles_since_the_attacker_saw_it():
    # maybeGoalieCatch: a goalie not seen for n cycles gets n more cycles to dash and a bonus
    # of up to 5 in the box (up to 0 outside); a stale body needs no turn. So a count never
    # turns a catch into a miss, and over a grid of goalie positions it adds catches.
    added = 0
    for gx in np.arange(44.0, 52.5, 1.0):
        for gy in np.arange(-6.0, 6.5, 1.0):
            for body in (0.0, 90.0, 180.0):
                state = make_state(ball=(36.0, 4.0), attacker=(35.5, 4.0, 0.0),
                                   keeper=(gx, gy, body))
                fresh = att.maybe_goalie_catch(state, S.ATTACKER, -10.0, 2.7, 18.0)
                state[S.AK_POS_COUNT] = 3.0
                stale = att.maybe_goalie_catch(state, S.ATTACKER, -10.0, 2.7, 18.0)
                state[S.AK_BODY_COUNT] = 2.0
                no_body = att.maybe_goalie_catch(state, S.ATTACKER, -10.0, 2.7, 18.0)
                assert fresh <= stale <= no_body
                added += stale > fresh
    assert added > 0


def _no_turn_cases(rng, n, least):
    """Random targets for a turn prediction whose least margin is ``least`` deg, a third of
    them within 1e-7 deg of that margin or of asin(threshold / distance), off the body or
    off its back."""
    for i in range(n):
        body, speed = rng.uniform(-180.0, 180.0), rng.choice([0.0, rng.uniform(0.0, 1.0)])
        thr = rng.choice([att.KICKABLE_AREA, att.CATCHABLE_REACH]) + rng.choice([0.0, 0.1])
        distance = rng.choice([rng.uniform(0.5, 30.0), rng.uniform(0.5, 6.0)])
        seen = distance + rng.choice([0.0, rng.uniform(0.0, 0.6)])  # the noise taken off
        angle = rng.uniform(-180.0, 180.0)
        near = i % 3 == 0
        if near:
            margin = least if thr >= distance else max(
                least, math.degrees(math.asin(min(1.0, thr / distance))))
            angle = rng.choice([1.0, -1.0]) * (margin + rng.uniform(-1e-7, 1e-7)) + \
                rng.choice([0.0, 180.0])
        dx, dy = att.unit_deg(body + angle)
        yield near, body, speed, thr, distance, seen * dx, seen * dy


def _player_intercept_turns(body, dx, dy, control):
    """PlayerIntercept::predictTurnCycle's angles as the source computes them: one turn when
    the target is more than max(12 deg, asin(control / d)) off the body (off the back within
    5 m)."""
    d = math.hypot(dx, dy)
    angle = abs(att.normalize_deg(att.direction_deg(dx, dy) - body))
    if d < 5.0 and angle > 90.0:
        angle = 180.0 - angle
    margin = 180.0 if control >= d else math.degrees(math.asin(control / d))
    return int(angle > max(12.0, margin))


def test_the_no_turn_verdicts_agree_with_the_turn_predictions():
    # no_turn_verdict decides "no turn" / "some turn" from cosines; where it says either,
    # the angles of librcsc's predictions agree, and it leaves open only cases near the margin
    rng = np.random.default_rng(11)
    open_cases = 0
    for near, body, speed, thr, distance, dx, dy in _no_turn_cases(rng, 20000, 15.0):
        turns = att.predict_player_turn_cycle(body, speed, distance, att.direction_deg(dx, dy),
                                              thr, True)
        bx, by = att.unit_deg(body)
        verdict = ki.no_turn_verdict(bx, by, dx, dy, math.hypot(dx, dy), distance, thr,
                                     ki.TURN_MARGIN_MIN_COS)
        assert verdict == -1 or verdict == (turns == 0), (body, speed, thr, distance, dx, dy)
        assert turns <= att.max_turn_cycles(speed)
        open_cases += verdict == -1 and not near
    assert open_cases < 0.001 * 20000
    for _, body, _, control, _, dx, dy in _no_turn_cases(rng, 20000, 12.0):
        bx, by = att.unit_deg(body)
        assert ki._opponent_turns(0.0, 0.0, 0.0, 0.0, body, bx, by, 3, control, dx, dy) == \
            _player_intercept_turns(body, dx, dy, control), (body, control, dx, dy)


def _goalie_test_states(kickable_states, seed, count):
    """Every fourth recorded kickable state and ``count`` random ones near the goal, the
    goalie's body seen or not, the goalie seen 0-3 cycles ago."""
    rng = np.random.default_rng(seed)
    states = [s.copy() for s in kickable_states[::4]]
    for _ in range(count):
        bx, by = rng.uniform(25.0, 48.0), rng.uniform(-15.0, 15.0)
        state = make_state(ball=(bx, by), attacker=(bx - 0.5, by, 0.0),
                           keeper=(rng.uniform(40.0, 52.5), rng.uniform(-8.0, 8.0),
                                   rng.uniform(-180.0, 180.0)),
                           keeper_vel=(rng.uniform(-0.5, 0.5), rng.uniform(-0.5, 0.5)))
        state[S.AK_POS_COUNT] = rng.integers(0, 4)
        state[S.AK_BODY_COUNT] = rng.choice([0.0, 1.0, 2.0])
        states.append(state)
    return states


def _goalie_test_courses(state, every):
    """(ux, uy, length, bux, buy, turns_max) of every ``every``-th shoot target of ``state``:
    the course's unit vector and length, the goalie's body's unit vector and most turns."""
    bux, buy = att.unit_deg(state[S.KEEPER + S.BODY])
    turns_max = att.goalie_turns_max(state)
    for ty in att.shoot_targets_y(state)[::every]:
        length = math.hypot(52.5 - state[S.BX], ty - state[S.BY])
        ux, uy = (52.5 - state[S.BX]) / length, (ty - state[S.BY]) / length
        yield ux, uy, length, bux, buy, turns_max


def test_the_goalie_test_predicts_turns_only_where_their_number_decides(kickable_states):
    # every shoot course of the recorded states and of random ones near the goal: the
    # bounded test gives the full one's answer
    verdicts = set()
    for state in _goalie_test_states(kickable_states, 12, 300):
        for ux, uy, length, bux, buy, turns_max in _goalie_test_courses(state, 3):
            for speed in np.arange(1.5, 3.01, 0.3):
                args = (state, A, ux, uy, speed, length, bux, buy, turns_max)
                bounded = att.goalie_catch_with(*args, True, 0)
                assert bounded == att.goalie_catch_with(*args, False, 0)
                verdicts.add(bounded[0])
    assert verdicts == {0, 1, 2}


def test_the_goalie_test_gives_its_walk_s_verdict_whatever_cycle_it_probes_first(
        kickable_states):
    # the shoot search tests first the cycle that caught its last course: from any probe,
    # before, inside or past the course's cycles, the verdict is the walk's from the first
    # cycle, and a catch names the walk's cycle or the probe
    probed_catches = caught_later = 0
    for state in _goalie_test_states(kickable_states, 13, 200):
        for ux, uy, length, bux, buy, turns_max in _goalie_test_courses(state, 4):
            for speed in (1.5, 2.1, 3.0):
                args = (state, A, ux, uy, speed, length, bux, buy, turns_max, True)
                walked, first = att.goalie_catch_with(*args, 0)
                assert (first >= 1) == (walked == 2)
                for probe in range(0, 30):
                    verdict, cycle = att.goalie_catch_with(*args, probe)
                    assert verdict == walked
                    if verdict == 2:
                        assert cycle in (first, probe)
                        probed_catches += cycle == probe != first
                        caught_later += probe > first
    assert probed_catches > 100 and caught_later > 100


def _length_cases(rng):
    """(speed, length, cycle, drawn): random courses (drawn), and lengths within a few ulps of
    the travel."""
    for _ in range(4000):
        speed = rng.choice([rng.uniform(0.1, 3.0), rng.uniform(-0.5, 0.5), 0.0])
        cycle = int(rng.integers(1, 60))
        travelled = speed * ki.ball_travel_factor(cycle)
        yield speed, rng.choice([rng.uniform(0.0, 60.0), 0.0]), cycle, True
        for k in (-3, -1, 0, 1, 3):  # the travel within rounding of the length
            yield speed, max(0.0, travelled * (1.0 + k * 2.0**-52)), cycle, False


def test_the_shoot_courses_reach_step_is_decided_as_calc_length_geom_series_decides_it():
    # before_length_covered tells the shoot test's loop bound from the ball's travel, and
    # takes the logarithm only within its margin: the answers of the bound it replaces
    rng = np.random.default_rng(21)
    answers, near = set(), 0
    for speed, length, cycle, drawn in _length_cases(rng):
        travelled = speed * ki.ball_travel_factor(cycle)
        expected = cycle < math.ceil(att.ball_cycles_to_travel(speed, length))
        assert att.before_length_covered(travelled, speed, length, cycle) == expected, \
            (speed, length, cycle)
        answers.add((drawn, expected))
        near += drawn and (speed, length) != (0.0, 0.0) and \
            abs(travelled - length) <= att.COVERED_MARGIN * length
    assert len(answers) == 4 and near == 0  # a drawn course is decided without the logarithm


def _self_positions_stepwise(state, ux, uy, turns, max_dashes, reserve, stop_at_edges):
    """createSelfCache step by step, every dash's power from the stamina then."""
    x, y = state[A + S.PX] + state[A + S.PVX], state[A + S.PY] + state[A + S.PVY]
    vx, vy = state[A + S.PVX] * att.PLAYER_DECAY, state[A + S.PVY] * att.PLAYER_DECAY
    stamina, rows = state[A + S.STAMINA], [(x, y)]
    for _ in range(turns):
        x, y = x + vx, y + vy
        vx, vy = vx * att.PLAYER_DECAY, vy * att.PLAYER_DECAY
        rows.append((x, y))
    for _ in range(max_dashes):
        if stop_at_edges and stamina < reserve:
            break
        power = min(att.MAX_POWER, max(0.0, stamina - reserve))
        accel = power * att.DASH_POWER_RATE * state[A + S.EFFORT]
        vx, vy = vx + accel * ux, vy + accel * uy
        x, y = x + vx, y + vy
        if stop_at_edges and (x > att.PITCH_HALF_LENGTH - att.RUN_GOAL_LINE_MARGIN or (
                abs(y) > att.PITCH_HALF_WIDTH - att.RUN_TOUCHLINE_MARGIN and y * uy > 0.0)):
            break
        vx, vy = vx * att.PLAYER_DECAY, vy * att.PLAYER_DECAY
        stamina += att.STAMINA_INC_MAX * state[A + S.RECOVERY] - power
        rows.append((x, y))
    return np.array(rows)


def test_the_self_cache_dashes_at_full_power_as_long_as_stamina_allows_it():
    # self_positions takes the first dashes' power as full without reading the stamina:
    # bit for bit the positions of the step-by-step cache, with the stamina near the reserve
    # plus a whole number of full dashes, and in between
    rng = np.random.default_rng(13)
    out = np.empty((att.SELF_PASS_MAX_DASH + att.SELF_PASS_MAX_TURNS + 1, 2))
    for _ in range(3000):
        state = make_state(attacker=(rng.uniform(-20.0, 50.0), rng.uniform(-33.0, 33.0), 0.0),
                           attacker_vel=(rng.uniform(-0.6, 0.6), rng.uniform(-0.6, 0.6)))
        reserve = rng.choice([att.SELF_PASS_STAMINA_RESERVE, att.DRIBBLE_STAMINA_RESERVE])
        state[A + S.STAMINA] = reserve + rng.choice(
            [100.0 * rng.integers(0, 30) + rng.choice([0.0, 0.5, 1.0, 1.0 + 1e-9, 99.0]),
             rng.uniform(-200.0, 3000.0)])
        state[A + S.EFFORT] = rng.choice([1.0, rng.uniform(0.6, 1.0)])
        state[A + S.RECOVERY] = rng.choice([1.0, rng.uniform(0.5, 1.0)])
        ux, uy = att.unit_deg(rng.uniform(-180.0, 180.0))
        turns, edges = rng.integers(0, att.SELF_PASS_MAX_TURNS + 1), bool(rng.integers(0, 2))
        dashes = rng.integers(1, att.SELF_PASS_MAX_DASH + 1)
        rows = att.self_positions(state, A, ux, uy, turns, dashes, reserve, edges, out)
        expected = _self_positions_stepwise(state, ux, uy, turns, dashes, reserve, edges)
        assert np.array_equal(out[:rows], expected)


def test_standing_keeper_concedes_most_shots_from_inside_20_m():
    rules = TrialRules(ball_x_min=0.66, ball_x_max=0.72, ball_y_min=-0.15, ball_y_max=0.15,
                       offense_on_ball=1)
    result = simulate("noop", episodes=200, seed=4, rules=rules)
    assert result.counts[Outcome.GOAL.name] / result.episodes > 0.6


def test_shot_speed_search_is_bounded():
    state = make_state(ball=(45.0, 5.0), attacker=(44.4, 5.0, 0.0), keeper=(52.0, 0.0, 180.0))
    score, tx, ty, speed, one = att.best_shot(state, A)
    assert score == att.NOT_FOUND or speed <= 3.0
    assert 0.0 <= one <= 3.0


def test_max_speed_along_geometry():
    # at rest: the accel itself; moving along: accel + speed; perpendicular: Pythagoras
    assert kt.max_speed_along(0.0, 0.0, 2.0, 1.0, 0.0) == 2.0
    assert kt.max_speed_along(0.5, 0.0, 2.0, 1.0, 0.0) == 2.5
    assert math.isclose(kt.max_speed_along(0.0, 1.0, 2.0, 1.0, 0.0), math.sqrt(3.0))
    assert kt.max_speed_along(0.0, 3.0, 2.0, 1.0, 0.0) == 0.0


def test_the_kick_table_takes_one_kick_when_it_is_enough():
    # the ball touching the player in front: one kick gives 99.5 % of 2.7, within the
    # threshold, which beats any sequence of more kicks
    state = make_state(ball=(0.4, 0.0), attacker=(0.0, 0.0, 0.0), keeper=(40.0, 0.0, 180.0))
    _, speed, n, vx, vy = kt.plan_kicks(state, A, 52.5, 0.0, 2.7, 2.7 * 0.99, 3)
    assert n == 1 and 2.7 * 0.99 <= speed < 2.7


def test_the_kick_table_brings_a_ball_from_behind_round_first():
    # behind the player one kick gives far less: the table moves the ball in front first
    state = make_state(ball=(-0.9, 0.5), attacker=(0.0, 0.0, 0.0), keeper=(40.0, 0.0, 180.0))
    one = kt.plan_kicks(state, A, 52.5, 0.5, 2.7, 2.7 * 0.99, 1)[1]
    _, speed, n, vx, vy = kt.plan_kicks(state, A, 52.5, 0.5, 2.7, 2.7 * 0.99, 3)
    assert one < 2.0 and n >= 2 and speed == pytest.approx(2.7)
    assert math.hypot(vx - state[S.BVX], vy - state[S.BVY]) <= att.kick_accel_max(state, A) + 1e-9


def test_a_sequence_is_scored_by_its_last_kicks_power_and_its_first_kicks_miss_risk():
    # KickTable::evaluate reads the sequence's power_, which is its last kick's
    base = kt._score(2.7, 2.7, 2.67, 2, 40.0, 0.0, False)
    assert kt._score(2.7, 2.7, 2.67, 2, 60.0, 0.0, False) == pytest.approx(base - 10.0)
    assert kt._score(2.7, 2.7, 2.67, 2, 40.0, 0.0, True) == pytest.approx(base - 30.0)
    assert kt._score(2.7, 2.7, 2.67, 2, 95.0, 0.0, False) == pytest.approx(base - 27.5 - 75.0)


def test_a_three_kick_sequence_sure_to_fall_short_scores_no_more_than_its_bound():
    # plan_kicks leaves out a sequence whose last kick cannot reach the speed and whose
    # bound does not beat the best: the last kick gives at most |v| + its acceleration, and
    # a short sequence scores at most the shortfall term at that speed
    rng = np.random.default_rng(4)
    for _ in range(20000):
        vx, vy, accel = rng.uniform(-1.5, 1.5), rng.uniform(-1.5, 1.5), rng.uniform(0.0, 2.7)
        ux, uy = att.unit_deg(rng.uniform(-180.0, 180.0))
        reach = math.hypot(vx, vy) + accel + kt.REACH_MARGIN
        first = rng.uniform(0.5, 3.0)
        speed = min(kt.max_speed_along(vx, vy, accel, ux, uy), first)
        assert speed <= reach
        if reach < first - 1e-9:
            penalty = rng.choice([0.0, 500.0, 600.0, 1100.0])
            for power in (0.0, rng.uniform(0.0, 100.0), 100.0):
                for miss in (False, True):
                    score = kt._score(speed, first, 0.99 * first, 3, power, penalty, miss)
                    assert score <= kt._short_bound(reach, first, penalty)


def _norm(x, y):
    return math.sqrt(x * x + y * y)


def _every_kick_sequence(state, p, tx, ty, first_speed, allowed, max_kicks):
    """plan_kicks as the source's search reads, without its bounds or its shared terms:
    every sequence through every pair of sub-targets, each position, kick rate, goalie
    position and direction computed where it is used; the first of the highest score."""
    from keeperlab.kernels.keeper_actions import goalie_control_radius
    from keeperlab.kernels.physics import kick_rate_at

    def sub_target(i, step):
        f = 1.0 if step == 1 else 1.0 + kt.PLAYER_DECAY
        ux, uy = att.unit_deg(state[p + S.BODY] + kt._ANGLES[i])
        rate = min(kt.MAX_POWER * kick_rate_at(kt._DISTANCES[i], att.normalize_deg(kt._ANGLES[i])),
                   kt.BALL_ACCEL_MAX)
        return (state[p + S.PX] + state[p + S.PVX] * f + kt._DISTANCES[i] * ux,
                state[p + S.PY] + state[p + S.PVY] * f + kt._DISTANCES[i] * uy, rate)

    def interference(x, y, step):
        d = kt.PLAYER_DECAY
        f = 1.0 if step == 1 else (1.0 - d * d) / (1.0 - d)  # numba's d ** 2 is d * d
        gx = state[S.KEEPER + S.PX] + state[S.KEEPER + S.PVX] * f
        gy = state[S.KEEPER + S.PY] + state[S.KEEPER + S.PVY] * f
        control = goalie_control_radius(x, y)
        if _norm(x - gx, y - gy) < control + kt.INTERFERE_BUFFER:
            return -1.0
        ux, uy = att.unit_deg(state[S.KEEPER + S.BODY])
        along, across = (x - gx) * ux + (y - gy) * uy, -(x - gx) * uy + (y - gy) * ux
        if along > 0.0 and 1.0 - ((along / 2.0) ** 6 + (abs(across) / 1.25) ** 6) > 0.7:
            return 500.0
        if _norm(x - gx - kt.MAX_DASH_ACCEL * ux, y - gy - kt.MAX_DASH_ACCEL * uy) < control:
            return 600.0
        return 0.0

    def last_kick(vx, vy, rate, x, y):
        ux, uy = att.unit_deg(att.direction_deg(tx - x, ty - y))
        speed = min(kt.max_speed_along(vx, vy, rate, ux, uy), first_speed)
        return speed, kt._power(_norm(ux * speed - vx, uy * speed - vy), rate), ux, uy

    bx, by, bvx, bvy = state[S.BX], state[S.BY], state[S.BVX], state[S.BVY]
    rate_now = kt.kick_power_rate(state, p)
    accel_now = min(kt.MAX_POWER * rate_now, kt.BALL_ACCEL_MAX)
    speed, power, ux, uy = last_kick(bvx, bvy, accel_now, bx, by)
    best = (kt._score(speed, first_speed, allowed, 1, power, 0.0, False), speed, 1, ux * speed,
            uy * speed)
    if max_kicks < 2 or speed >= first_speed - 1e-9:
        return best
    my_noise, rates = kt._noise_rates(state, p)
    for i in range(kt.N_STATES):
        x1, y1, rate1 = sub_target(i, 1)
        v1x, v1y = x1 - bx, y1 - by
        a1 = _norm(v1x - bvx, v1y - bvy)
        if a1 > accel_now or _norm(v1x, v1y) > kt.BALL_SPEED_MAX:
            continue
        pen1 = interference(x1, y1, 1)
        if pen1 < 0.0:
            continue
        miss = kt._kick_miss(my_noise, rates, a1, rate_now, v1x, v1y, i)
        in_x, in_y = v1x * kt.BALL_DECAY, v1y * kt.BALL_DECAY
        speed, p2, _, _ = last_kick(in_x, in_y, rate1, x1, y1)
        score = kt._score(speed, first_speed, allowed, 2, p2, pen1, miss)
        if score > best[0]:
            best = (score, speed, 2, v1x, v1y)
        for j in range(kt.N_STATES if max_kicks >= 3 else 0):
            x2, y2, rate2 = sub_target(j, 2)
            pen2 = interference(x2, y2, 2)
            v2x, v2y = x2 - x1, y2 - y1
            if pen2 < 0.0 or _norm(v2x - in_x, v2y - in_y) > rate1 or \
                    _norm(v2x, v2y) > kt.BALL_SPEED_MAX:
                continue
            speed, p3, _, _ = last_kick(v2x * kt.BALL_DECAY, v2y * kt.BALL_DECAY, rate2, x2, y2)
            score = kt._score(speed, first_speed, allowed, 3, p3, pen1 + pen2, miss)
            if score > best[0]:
                best = (score, speed, 3, v1x, v1y)
    return best


def test_the_kick_planner_chooses_as_every_sequence_tried(kickable_states):
    # its bounds, its terms shared across sequences and its table of sub-target rates leave
    # the choice, to the last bit, as trying every sequence gives it; on the shots the
    # attacker chose and on other targets and speeds, with one, two and three kicks
    kicks = set()
    for n, state in enumerate(kickable_states[::3]):
        score, tx, ty, speed, _ = att.best_shot(state, A)
        plans = [(52.5, 6.0 - (n % 13), 0.8 + 0.17 * (n % 13), 3), (45.0, -10.0, 2.0, 2)]
        if score != att.NOT_FOUND:
            plans.append((tx, ty, speed, 3))
        for tx, ty, speed, max_kicks in plans:
            plan = kt.plan_kicks(state, A, tx, ty, speed, 0.99 * speed, max_kicks)
            assert plan == _every_kick_sequence(state, A, tx, ty, speed, 0.99 * speed, max_kicks)
            kicks.add(plan[2])
    assert kicks == {1, 2, 3}


def test_a_hard_first_kick_to_the_outer_ring_may_miss():
    # outer ring 0.875 m: 1.085 - 0.875 - 0.05 = 0.16 m of room for the noise
    outer, inner = kt.N_STATES - 1, 0
    assert kt._DISTANCES[outer] == pytest.approx(0.875) and kt._DISTANCES[inner] == pytest.approx(0.595)
    # a full-power kick (rates 1.5: kick noise 0.15) plus 1 m/cycle of ball: 0.2 m of noise
    assert kt._kick_miss(0.0, 1.5, 2.7, 0.027, 1.0, 0.0, outer)
    assert not kt._kick_miss(0.0, 1.5, 2.7, 0.027, 1.0, 0.0, inner)
    assert not kt._kick_miss(0.0, 1.0, 0.27, 0.027, 0.2, 0.0, outer)


def test_a_keep_point_on_the_goalies_body_line_behind_it_is_marked_down():
    # Body_HoldBall2008's body line is Line2D::dist: the whole line, behind the goalie too
    # (body_hold_ball2008.cpp:619-643). Goalie at (42, 0) facing +x, ball and points near it.
    state = make_state(ball=(40.6, 0.0), attacker=(40.0, 3.0, 0.0), keeper=(42.0, 0.0, 0.0))
    behind = att.keep_point_score(state, 40.1, 0.0)  # 1.9 m behind it, on its line
    aside = att.keep_point_score(state, 40.1, 1.6)  # as far behind, 1.6 m off its line
    assert aside == att.HOLD_SAFE
    assert behind == att.HOLD_SAFE - 20.0


def test_a_long_ball_move_to_the_edge_of_the_kickable_area_is_not_safe():
    # the keep distance threshold (body_hold_ball2008.cpp:718-733), with no goalie near
    state = make_state(ball=(0.9, 0.0), attacker=(0.0, 0.0, 0.0), keeper=(52.5, 0.0, 180.0))
    edge = att.keep_point_score(state, -0.945, 0.0)  # 1.845 m move, 0.945 m from the player
    near = att.keep_point_score(state, -0.665, 0.0)  # 1.565 m move: no threshold
    assert near == att.HOLD_SAFE
    rate = 1.0 - 0.5 * (0.945 - (1.085 - 0.4)) / 0.4
    assert edge == pytest.approx(att.HOLD_SAFE * rate)


def test_a_ball_at_the_edge_of_the_kickable_area_is_chased_not_kicked():
    # SelfObject::isKickable keeps a buffer inside the kickable area (self_object.cpp:992-1001):
    # 0.055 m for a ball seen this cycle, 0.155 m for one seen earlier
    state = make_state(ball=(11.05, 0.0), attacker=(10.0, 0.0, 0.0))  # 1.05 m: inside 1.085
    assert not att.believes_kickable(state, S.ATTACKER, REACH)
    command = np.zeros(3)
    assert att.attacker_command(state.copy(), command) == att.DECISION_INTERCEPT
    assert command[0] != cmd.KICK
    state[S.BX] = 11.0  # 1.0 m: kickable when just seen, not when last seen a cycle ago
    assert att.believes_kickable(state, S.ATTACKER, REACH)
    state[S.AV_BALL_COUNT] = 1.0
    assert not att.believes_kickable(state, S.ATTACKER, REACH)


def test_a_ball_about_to_leave_the_pitch_is_kickable_at_the_edge():
    # updateKickableState (self_object.cpp:1100-1110): seen this cycle just outside the
    # buffer, the ball counts as kickable when it would stop off the pitch
    state = make_state(ball=(10.0, 33.95), attacker=(10.0, 32.9, 90.0))
    assert not att.believes_kickable(state, S.ATTACKER, REACH)
    state[S.BVY] = 0.3
    assert att.believes_kickable(state, S.ATTACKER, REACH)
    state[S.AV_BALL_COUNT] = 1.0  # not seen this cycle: no forcing
    assert not att.believes_kickable(state, S.ATTACKER, REACH)


def test_the_self_pass_check_starts_from_where_the_goalie_was_last_seen():
    # SelfPassGenerator::checkOpponent takes the goalie's seenPos, not its position predicted
    # since (self_pass_generator.cpp:613-615), and widens its range by the position count
    # (:645). Believed (predicted) far off the course, last seen three cycles ago on it.
    state = make_state(ball=(30.6, 0.0), attacker=(30.0, 0.0, 0.0), keeper=(40.0, 14.0, 180.0))
    target = (40.0, 0.0)
    turns = att.goalie_turns_max(state)
    assert not att.self_pass_goalie_first(state, A, *target, 8, turns)  # seen now: far off
    state[S.AK_KNOWN] = 1.0
    state[S.AK_POS_COUNT] = 3.0
    state[S.AK_SEEN_X], state[S.AK_SEEN_Y] = 41.0, 1.0
    assert att.self_pass_goalie_first(state, A, *target, 8, turns)
    # the range grows by the count: 10.4 m from the receive point, a goalie seen 3 cycles
    # ago is within 1 m/cycle x (9 + 3) + 1.3 m, and its count bonus brings it there in time;
    # within 9 cycles alone it would have been left out as too far
    state = make_state(ball=(30.6, 0.0), attacker=(30.0, 0.0, 0.0), keeper=(50.0, 3.0, 180.0))
    state[S.AK_KNOWN] = 1.0
    state[S.AK_SEEN_X], state[S.AK_SEEN_Y] = 50.0, 3.0
    turns = att.goalie_turns_max(state)
    assert not att.self_pass_goalie_first(state, A, *target, 9, turns)
    state[S.AK_POS_COUNT] = 3.0
    assert att.self_pass_goalie_first(state, A, *target, 9, turns)


def test_turning_forward_counts_a_stale_goalie_nearer():
    # Bhv_ChainAction::doTurnToForward takes up to three cycles of the goalie's top speed
    # off its distance (bhv_chain_action.cpp:390-391): 5 m away, seen 2 cycles ago, is 3 m
    state = make_state(ball=(20.5, 0.0), attacker=(20.0, 0.0, 180.0), keeper=(15.0, 0.0, 0.0))
    command = np.zeros(3)
    assert att.turn_to_forward(state.copy(), A, command)
    state[S.AK_POS_COUNT] = 2.0
    assert not att.turn_to_forward(state.copy(), A, command)


@pytest.fixture(scope="module")
def kickable_states():
    """The states of recorded trials in which the attacker has the ball at its feet."""
    states = []
    for keeper in ("agent2d", "random"):
        rows, _, _ = ktrial.record_trials(TrialRules().to_array(), KEEPERS[keeper], 150,
                                          *generators(5))
        states += [r[:S.STATE_SIZE] for r in rows if att.self_kickable(r[:S.STATE_SIZE], A)]
    return states


def _choice(state, queued, qx, qy, prune):
    out = np.empty((att.MAX_CANDIDATES, 9))
    row = att.chain_search_with(state.copy(), A, queued, qx, qy, out, prune)
    return row, out[row].copy() if row >= 0 else None


def _same_choice(state, queued=False, qx=0.0, qy=0.0):
    row, course = _choice(state, queued, qx, qy, True)
    full_row, full_course = _choice(state, queued, qx, qy, False)
    if row < 0 or full_row < 0:
        return row == full_row
    return np.array_equal(course, full_course)


def _buffers():
    """The generators' work buffers: the player's positions and the candidate rows."""
    return (np.empty((att.SELF_PASS_MAX_DASH + att.SELF_PASS_MAX_TURNS + 1, 2)),
            np.empty((att.MAX_CANDIDATES, 9)))


def _self_pass_rows(state, best, prune):
    """The self-pass generator's rows, its bounds starting from ``best``."""
    cache, out = _buffers()
    n = att.self_passes_within(state, A, cache, out, 0, att.new_bounds(best, att.NOT_FOUND),
                               prune)
    return out[:n].copy()


def _is_subset(rows, of):
    return all(any(np.array_equal(row, other) for other in of) for row in rows)


def _generated(state, prune):
    """(rows found, the bound on the courses found without pruning) of both generators, the
    bounds starting from the current state's value."""
    cache, out = _buffers()
    bounds = att.new_bounds(att.state_value(state, state[A + S.PX], state[A + S.PY]),
                            att.NOT_FOUND)
    n = att.short_dribbles_within(state, A, cache, out, 0, bounds, prune)
    n = att.self_passes_within(state, A, cache, out, n, bounds, prune)
    return n, bounds[att.B_COURSES]


def test_the_pruned_chain_search_chooses_as_the_full_one(kickable_states):
    # the courses left out before their tests could win neither choice; the queued
    # dribble of an intention, ahead or near the goal, raises the bounds from the start
    assert len(kickable_states) > 200
    pruned = 0
    for state in kickable_states:
        assert _same_choice(state)
        assert _same_choice(state, True, state[S.BX] + 3.0, state[S.BY])
        assert _same_choice(state, True, 40.0, 5.0)
        n, courses = _generated(state, True)
        n_full, full_courses = _generated(state, False)
        # a direction's courses left out are tested only when needed, so its search may go
        # on past its tenth course: the count is a bound on the full search's
        assert courses >= full_courses >= n_full >= n
        pruned += n < n_full
        best = att.state_value(state, state[A + S.PX], state[A + S.PY])
        assert _is_subset(_self_pass_rows(state, best, True), _self_pass_rows(state, best, False))
    assert pruned > 0.5 * len(kickable_states)  # the pruning does prune


def test_a_self_pass_left_out_still_counts_toward_its_directions_ten():
    # facing away from the goal near it, the courses along the body gain value as they
    # shorten; the full search keeps ten of them (20 to 6 dashes). Below the bound, the
    # first four are left out, yet they pass the goalie tests and count: the pruned search
    # stops after the same ten
    state = make_state(ball=(44.5, 10.0), attacker=(45.0, 10.0, 180.0), keeper=(52.0, -5.0, 180.0))
    full = _self_pass_rows(state, att.NOT_FOUND, False)
    along = full[full[:, att.C_TURNS] == 0]
    assert list(along[:, att.C_DASHES]) == [20, 18, 16, 14, 12, 10, 9, 8, 7, 6]
    pruned = _self_pass_rows(state, along[4, att.C_VALUE], True)
    assert list(pruned[pruned[:, att.C_TURNS] == 0, att.C_DASHES]) == [12, 10, 9, 8, 7, 6]
    assert _is_subset(pruned, full)


@pytest.mark.parametrize("keeper", [(0.0, 30.0, 0.0), (52.0, 0.0, 180.0)])
def test_the_chain_search_generates_every_course_where_the_evaluation_limit_may_cut(keeper):
    # unopposed at x = 41 all 60 self-pass directions are open: the generators' bound on
    # their courses exceeds the 500 evaluations; with the goalie far that many pass their
    # tests (the limit cuts the candidates in the generators' order), with it on its line
    # fewer
    state = make_state(ball=(41.5, 0.0), attacker=(41.0, 0.0, 0.0), keeper=keeper)
    n, courses = _generated(state, False)
    assert courses + 1 > att.CHAIN_MAX_EVALUATIONS
    assert (n + 1 > att.CHAIN_MAX_EVALUATIONS) == (keeper[0] == 0.0)
    # the candidates the limit reads are the full search's, in its order
    cache, full = _buffers()
    att.self_passes(state, A, cache, full, att.short_dribbles(state, A, cache, full, 0))
    out = np.empty((att.MAX_CANDIDATES, 9))
    att.chain_search(state.copy(), A, False, 0.0, 0.0, out)
    assert np.array_equal(out[:n], full[:n])
    assert _same_choice(state)
    assert _same_choice(state, True, 45.0, 0.0)
