"""The reach model against a naive pure-Python reference (model §4.5)."""

import math

import numpy as np
import pytest
from builders import make_state

from keeperlab import constants as C
from keeperlab.kernels import intercept
from keeperlab.kernels import state as S


def naive_reach(ball, vel, pos, pvel, body, radius, max_cycles):
    """Straight from the spec: smallest n with turns + dashes <= n, from inertia positions."""
    if math.dist(ball, pos) <= radius:
        return 0
    for n in range(1, max_cycles + 1):
        bf = (1 - C.BALL_DECAY**n) / (1 - C.BALL_DECAY)
        pf = (1 - C.PLAYER_DECAY**n) / (1 - C.PLAYER_DECAY)
        bx, by = ball[0] + vel[0] * bf, ball[1] + vel[1] * bf
        ix, iy = pos[0] + pvel[0] * pf, pos[1] + pvel[1] * pf
        d = math.hypot(bx - ix, by - iy)
        if d <= radius:
            return n
        dashes, covered, speed = 0, 0.0, 0.0
        while covered < d - radius:
            speed = speed * C.PLAYER_DECAY + 0.6
            covered += speed
            dashes += 1
        error = abs((math.degrees(math.atan2(by - iy, bx - ix)) - body + 180) % 360 - 180)
        tol = max(12.0, math.degrees(math.asin(min(1.0, radius / d))))
        turns = 0
        if error > tol and not (error > 180 - tol and d < 5.0):
            left, v = error - tol, math.hypot(*pvel)
            while left > 0 and turns < 3:
                left -= 180.0 / (1 + 5 * v)
                v *= C.PLAYER_DECAY
                turns += 1
        if turns + dashes <= n:
            return n
    return intercept.UNREACHABLE


def test_reach_cycles_matches_naive_reference():
    rng = np.random.default_rng(0)
    for _ in range(400):
        ball = rng.uniform([0, -30], [52, 30])
        vel = rng.uniform(-2, 2, 2)
        pos = rng.uniform([0, -30], [52, 30])
        pvel = rng.uniform(-0.5, 0.5, 2)
        body = rng.uniform(-180, 180)
        state = make_state(ball=tuple(ball), ball_vel=tuple(vel), attacker=(*pos, body),
                           attacker_vel=tuple(pvel))
        expected = naive_reach(ball, vel, pos, pvel, body, C.KICKABLE_AREA, 50)
        assert intercept.reach_cycles(state, S.ATTACKER, C.KICKABLE_AREA, 50) == expected


@pytest.mark.parametrize("distance,expected", [(0.5, 0), (1.6, 1), (3.4, 3), (10.0, 10)])
def test_reach_of_a_resting_ball_ahead(distance, expected):
    state = make_state(ball=(distance, 0.0), attacker=(0.0, 0.0, 0.0))
    # within 1.085 at once; otherwise dashes from rest: 0.6, 1.44, 2.376, ... m
    assert intercept.reach_cycles(state, S.ATTACKER, C.KICKABLE_AREA, 50) == expected


def test_a_ball_behind_costs_a_turn():
    ahead = make_state(ball=(10.0, 0.0), attacker=(0.0, 0.0, 0.0))
    behind = make_state(ball=(-10.0, 0.0), attacker=(0.0, 0.0, 0.0))
    a = intercept.reach_cycles(ahead, S.ATTACKER, C.KICKABLE_AREA, 50)
    b = intercept.reach_cycles(behind, S.ATTACKER, C.KICKABLE_AREA, 50)
    assert b == a + 1
