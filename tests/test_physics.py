"""rcssserver physics against numbers computed by hand from the spec (§1)."""

import math

import numpy as np
import pytest
from builders import make_state

from keeperlab import constants as C
from keeperlab.kernels import commands as cmd
from keeperlab.kernels import physics
from keeperlab.kernels import state as S
from keeperlab.kernels.intercept import DASH_TABLE, dash_cycles

A = S.ATTACKER
K = S.KEEPER


def step_player(state, rng, command, noise=0.0):
    physics.apply_command(state, A, np.array(command, dtype=float), rng, noise)
    physics.advance(state, rng, noise)
    physics.recover_stamina(state, A)


def test_derived_constants():
    assert C.KICKABLE_AREA == pytest.approx(1.085)
    assert C.CATCHABLE_REACH == pytest.approx(1.30, abs=1e-3)
    assert C.PLAYER_REAL_SPEED_MAX == pytest.approx(1.0)


def test_full_power_dashes_from_rest(rng):
    state = make_state(ball=(40.0, 30.0), attacker=(0.0, 0.0, 0.0))
    travelled = []
    for _ in range(6):
        step_player(state, rng, (cmd.DASH, 100.0, 0.0))
        travelled.append(state[A + S.PX])
    assert travelled == pytest.approx([0.60, 1.44, 2.376, 3.3504, 4.3402, 5.3361], abs=1e-3)
    assert DASH_TABLE[1:7] == pytest.approx(travelled, abs=1e-9)


def test_dash_cycles_inverts_the_table():
    for k in range(1, 40):
        assert dash_cycles(DASH_TABLE[k]) == k
        assert dash_cycles(DASH_TABLE[k] + 1e-6) == k + 1
    assert dash_cycles(0.0) == 0


def test_side_and_back_dash_rates():
    assert physics.dash_direction_rate(0.0) == pytest.approx(1.0)
    assert physics.dash_direction_rate(90.0) == pytest.approx(0.4)
    assert physics.dash_direction_rate(180.0) == pytest.approx(0.6)
    assert physics.dash_direction_rate(-45.0) == pytest.approx(0.7)


def test_backward_dash_costs_double_stamina(rng):
    state = make_state(attacker=(0.0, 0.0, 0.0))
    physics.dash(state, A, -100.0, 0.0)
    assert state[A + S.STAMINA] == pytest.approx(C.STAMINA_MAX - 200.0)
    assert state[A + S.PAX] == pytest.approx(-0.6)


def test_dash_direction_rounds_to_45_degrees():
    state = make_state(attacker=(0.0, 0.0, 0.0))
    physics.dash(state, A, 100.0, 30.0)  # rounds to 45
    accel = 100 * 0.006 * physics.dash_direction_rate(45.0)
    assert state[A + S.PAX] == pytest.approx(accel * math.cos(math.radians(45)))
    assert state[A + S.PAY] == pytest.approx(accel * math.sin(math.radians(45)))


def test_ball_travel_from_full_speed(rng):
    state = make_state(ball=(0.0, 0.0), ball_vel=(3.0, 0.0), attacker=(-30, 20, 0))
    for _ in range(5):
        physics.advance(state, rng, 0.0)
    assert state[S.BX] == pytest.approx(3.0 * (1 - 0.94**5) / 0.06, abs=1e-9)
    assert state[S.BX] == pytest.approx(13.3, abs=0.05)


def test_kick_rate_factor():
    # touching and dead ahead: full rate
    assert physics.kick_rate_at(0.385, 0.0) == pytest.approx(0.027)
    # at the edge of the kickable area, dead ahead: 0.75
    assert physics.kick_rate_at(C.KICKABLE_AREA, 0.0) / 0.027 == pytest.approx(0.75)
    # touching but directly behind: 0.75; edge and behind: 0.5
    assert physics.kick_rate_at(0.385, 180.0) / 0.027 == pytest.approx(0.75)
    assert physics.kick_rate_at(C.KICKABLE_AREA, 180.0) / 0.027 == pytest.approx(0.5)


def test_kickable_distance_is_1_085(rng):
    inside = make_state(ball=(1.084, 0.0), attacker=(0.0, 0.0, 0.0))
    outside = make_state(ball=(1.086, 0.0), attacker=(0.0, 0.0, 0.0))
    assert physics.kick(inside, A, 100.0, 0.0, rng, 0.0)
    assert not physics.kick(outside, A, 100.0, 0.0, rng, 0.0)
    assert outside[S.BAX] == 0.0


def test_speed_and_accel_caps(rng):
    # a full kick from touching distance on a ball already moving 2.5 m/cycle: capped at 3.0
    state = make_state(ball=(0.4, 0.0), ball_vel=(2.5, 0.0), attacker=(0.0, 0.0, 0.0))
    physics.kick(state, A, 100.0, 0.0, rng, 0.0)
    physics.advance(state, rng, 0.0)
    assert math.hypot(state[S.BVX], state[S.BVY]) == pytest.approx(3.0 * C.BALL_DECAY)
    # player accelerations above 1.0 are capped
    state = make_state(attacker=(0.0, 0.0, 0.0))
    state[A + S.PAX] = 5.0
    physics.advance(state, rng, 0.0)
    assert state[A + S.PX] == pytest.approx(1.0)


def test_turn_is_reduced_by_speed(rng):
    state = make_state(attacker=(0.0, 0.0, 0.0), attacker_vel=(1.0, 0.0))
    physics.turn(state, A, 180.0, rng, 0.0)
    assert state[A + S.BODY] == pytest.approx(30.0)


def test_velocity_noise_is_bounded(rng):
    for _ in range(200):
        state = make_state(ball=(0.0, 0.0), ball_vel=(2.0, 0.0), attacker=(-30, 20, 0))
        physics.advance(state, rng, 1.0)
        moved = np.array([state[S.BX] - 2.0, state[S.BY]])
        assert np.hypot(*moved) <= C.BALL_RAND * 2.0 + 1e-12


def test_catch_inside_and_outside_the_area():
    state = make_state(ball=(51.35, 0.0), keeper=(52.5, 0.0, 180.0))
    assert physics.catch(state, K, 0.0)
    assert math.hypot(state[S.BX] - state[K + S.PX], state[S.BY] - state[K + S.PY]) == pytest.approx(0.385)
    assert state[K + S.CATCH_BAN] == C.CATCH_BAN_CYCLE
    far = make_state(ball=(51.2, 0.0), keeper=(52.5, 0.0, 180.0))
    assert not physics.catch(far, K, 0.0)


def _server_catch_collides(ball, keeper):
    """rcssserver's arithmetic for a caught ball, written out independently: the goalie moved
    by the offset shortened by the radii (player.cpp:1468-1475), then the collision test
    distance2 < pow(0.385, 2) (stadium.cpp:1742-1745)."""
    nx, ny = ball[0] - keeper[0], ball[1] - keeper[1]
    r = math.sqrt(nx * nx + ny * ny)
    f = (r - (C.BALL_SIZE + C.PLAYER_SIZE)) / max(r, 1e-10)
    ex, ey = ball[0] - (keeper[0] + nx * f), ball[1] - (keeper[1] + ny * f)
    return ex * ex + ey * ey < (C.BALL_SIZE + C.PLAYER_SIZE) ** 2


def test_a_caught_ball_stops_exactly_when_the_servers_rounding_says_it_overlaps():
    rng = np.random.default_rng(7)
    stopped = 0
    trials = 2000
    for _ in range(trials):
        kx, ky, body = rng.uniform(44.0, 52.0), rng.uniform(-8.0, 8.0), rng.uniform(-180, 180)
        d, off = rng.uniform(0.5, 1.15), rng.uniform(-20.0, 20.0)
        a = math.radians(body + off)
        ball = (kx + d * math.cos(a), ky + d * math.sin(a))
        state = make_state(ball=ball, ball_vel=(1.8, -0.4), keeper=(kx, ky, body))
        state[A + S.PX], state[A + S.PY] = 30.0, 30.0
        assert physics.catch(state, K, off)
        collided = _server_catch_collides(ball, (kx, ky))
        expected = (-0.18, 0.04) if collided else (1.8, -0.4)
        assert (state[S.BVX], state[S.BVY]) == pytest.approx(expected, abs=1e-12)
        assert state[K + S.PVX] == state[K + S.PVY] == 0.0
        stopped += collided
    # the goalie lands at touching distance up to the last bit: about half the balls stop
    assert 0.4 < stopped / trials < 0.6


def test_catch_ban_refuses_a_second_attempt():
    state = make_state(ball=(50.0, 0.0), keeper=(52.5, 0.0, 180.0))
    assert not physics.catch(state, K, 0.0)
    state[S.BX] = 51.5
    assert not physics.catch(state, K, 0.0)  # banned for 5 cycles
    for _ in range(C.CATCH_BAN_CYCLE):
        physics.recover_stamina(state, K)
    assert physics.catch(state, K, 0.0)


def test_tackle_probability():
    state = make_state(ball=(1.0, 0.0), attacker=(0.0, 0.0, 0.0))
    assert physics.tackle_success_probability(state, A) == pytest.approx(1 - 0.5**6)
    behind = make_state(ball=(-1.0, 0.0), attacker=(0.0, 0.0, 0.0))
    assert physics.tackle_success_probability(behind, A) == 0.0


def test_the_tackle_threshold_test_agrees_with_the_probability():
    # tackle_probability_at_least skips the probability beyond the distance its bound
    # allows: the same answer as the probability itself, for balls around that distance
    # (the farthest with 0.8 lies 1.64 m away) in every direction off every body
    rng = np.random.default_rng(14)
    near = 0
    for _ in range(20000):
        d, angle = rng.uniform(1.3, 2.2), rng.uniform(-180.0, 180.0)
        ball = (d * math.cos(math.radians(angle)), d * math.sin(math.radians(angle)))
        state = make_state(ball=ball, attacker=(0.0, 0.0, rng.uniform(-180.0, 180.0)))
        for probability in (0.8, rng.uniform(0.05, 0.95)):
            expected = physics.tackle_success_probability(state, A) >= probability
            assert physics.tackle_probability_at_least(state, A, probability) == expected
            near += expected and d > 1.5
    assert near > 100


def test_collision_separates_and_reverses(rng):
    state = make_state(ball=(0.2, 0.0), ball_vel=(1.0, 0.0), attacker=(0.0, 0.0, 0.0))
    assert physics.resolve_collisions(state) == 2
    d = math.hypot(state[S.BX] - state[A + S.PX], state[S.BY] - state[A + S.PY])
    assert d == pytest.approx(C.BALL_PLAYER_COLLIDE)
    assert state[S.BVX] == pytest.approx(-0.1)


def test_post_reflects_the_ball(rng):
    # a ball rolling along y = 7.07 into the right post bounces back
    state = make_state(ball=(51.0, C.GOAL_POST_Y), ball_vel=(2.0, 0.0), attacker=(0, 0, 0))
    physics.advance(state, rng, 0.0)
    assert state[S.BVX] < 0.0
    assert state[S.BX] < C.GOAL_POST_X


def test_stamina_recovers_and_effort_drops():
    state = make_state(attacker=(0.0, 0.0, 0.0))
    state[A + S.STAMINA] = 2000.0
    physics.recover_stamina(state, A)
    assert state[A + S.EFFORT] == pytest.approx(1.0 - C.EFFORT_DEC)
    assert state[A + S.RECOVERY] == pytest.approx(1.0 - C.RECOVER_DEC)
    assert state[A + S.STAMINA] == pytest.approx(2000.0 + 45.0 * (1.0 - C.RECOVER_DEC))


def test_go_to_point_subtracts_the_speed_as_body_go_to_point2010_does():
    # doDash (body_go_to_point2010.cpp:524-620): the first speed that covers the distance
    # from the inertia point in `cycle` cycles, less the present speed. Recorded INTERCEPT
    # keeper blocking the attacker (one cycle, 1.05 m, moving 0.36 m/cycle): power 54.5.
    from keeperlab.kernels import skills

    state = make_state(keeper=(0.0, 0.0, 0.0), keeper_vel=(0.36, 0.0))
    command = np.zeros(3)
    assert skills.go_to_point(state, S.KEEPER, 1.05, 0.0, 0.1, 100.0, 15.0, 1, command)
    assert command[0] == cmd.DASH
    assert abs(command[1] - ((1.05 - 0.36) - 0.36) / 0.006) < 1e-6
    # with the default 100 cycles a player already moving toward a near target brakes
    state = make_state(keeper=(0.0, 0.0, 0.0), keeper_vel=(0.5, 0.0))
    skills.go_to_point(state, S.KEEPER, 1.5, 0.0, 0.1, 100.0, 15.0, 100, command)
    assert command[0] == cmd.DASH and command[1] < 0.0
