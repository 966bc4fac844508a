"""Another player's reach as librcsc's world model predicts it (``PlayerIntercept``, model
§4.5) against a plain pure-Python reading of player_intercept.cpp and intercept_table.cpp."""

import math

import numba
import numpy as np
import pytest
from builders import make_state

from keeperlab import constants as C
from keeperlab.kernels import intercept
from keeperlab.kernels import state as S


def dashes_to_cover(distance):
    """PlayerType::cyclesToReachDistance: full-power dashes from rest, 1 mm tolerance."""
    if distance <= 0.001:
        return 0
    covered, speed, n = 0.0, 0.0, 0
    while covered < distance - 0.001:
        speed = min(speed + 0.6, 1.0)
        covered += speed
        speed *= C.PLAYER_DECAY
        n += 1
    return n


def ball_cache(ball, vel, observer_kickable):
    if observer_kickable:
        return [tuple(ball), tuple(ball)]
    cache = [tuple(ball)]
    (bx, by), (vx, vy) = ball, vel
    for i in range(1, 31):
        bx, by = bx + vx, by + vy
        vx, vy = vx * C.BALL_DECAY, vy * C.BALL_DECAY
        cache.append((bx, by))
        if (i >= 5 and math.hypot(vx, vy) < 0.01) or abs(bx) > 57.5 or abs(by) > 39.0:
            break
    return cache


def naive_reach(ball, vel, pos, pvel, body, observer, goalie):
    def control(x, y):
        return 1.3 if goalie and abs(x) > 36.0 and abs(y) < 20.16 else C.KICKABLE_AREA

    def inertia(n):
        f = (1 - C.PLAYER_DECAY**n) / (1 - C.PLAYER_DECAY)
        return pos[0] + pvel[0] * f, pos[1] + pvel[1] * f

    def turns(n, target, area):
        ix, iy = inertia(n)
        d = math.dist(target, (ix, iy))
        margin = max(12.0, math.degrees(math.asin(area / d)) if area < d else 180.0)
        diff = abs((math.degrees(math.atan2(target[1] - iy, target[0] - ix)) - body + 180) % 360
                   - 180)
        if d < 5.0 and diff > 90.0:
            diff = 180.0 - diff
        return 1 if diff > margin else 0

    to_observer = math.dist(pos, observer)
    error = min(0.25, 0.02 * math.dist(ball, observer)) + min(0.25, 0.02 * to_observer)
    if math.dist(ball, pos) < C.KICKABLE_AREA + error:
        return 0
    cache = ball_cache(ball, vel, math.dist(ball, observer) <= C.KICKABLE_AREA)
    heading = math.atan2(vel[1], vel[0]) if math.hypot(*vel) > 0 else 0.0
    lateral = abs(-(pos[0] - ball[0]) * math.sin(heading) + (pos[1] - ball[1]) * math.cos(heading))
    for n in range(int(lateral // 1.0), len(cache)):
        area = control(*cache[n])
        if area + n + 0.5 < math.dist(pos, cache[n]):
            continue
        t = turns(n, cache[n], area)
        gap = math.dist(cache[n], inertia(n)) - area
        if n - t >= 0 and (gap < 0 or dashes_to_cover(gap) <= n - t):
            return n
    last = cache[-1]
    area = control(*last)
    gap = math.dist(last, inertia(100)) - area - 0.03 * to_observer
    if gap < 0:
        return len(cache)
    return max(len(cache), turns(100, last, area) + max(1, dashes_to_cover(gap)))


def test_player_reach_matches_a_plain_reading_of_the_source():
    rng = np.random.default_rng(0)
    for _ in range(600):
        ball = rng.uniform([0, -30], [52, 30])
        vel = rng.uniform(-2, 2, 2) * rng.integers(0, 2)
        pos = rng.uniform([0, -30], [52, 30])
        pvel = rng.uniform(-0.5, 0.5, 2)
        body = rng.uniform(-180, 180)
        observer = rng.uniform([0, -30], [52, 30])
        goalie = bool(rng.integers(0, 2))
        state = make_state(ball=tuple(ball), ball_vel=tuple(vel), attacker=(*pos, body),
                           attacker_vel=tuple(pvel), keeper=(*observer, 0.0))
        expected = naive_reach(ball, vel, pos, pvel, body, observer, goalie)
        assert intercept.player_reach_cycle(state, S.ATTACKER, goalie, S.KEEPER) == expected


@pytest.mark.parametrize("distance,expected", [(0.5, 0), (1.6, 1), (3.4, 3), (10.0, 9)])
def test_reach_of_a_resting_ball_ahead(distance, expected):
    # within 1.085 (+ the observer's error margins) at once; otherwise dashes from rest cover
    # 0.6, 1.44, 2.376, ... m; a resting ball's cache ends at cycle 5, so 10 m away is the
    # final point's estimate: 8.915 m less 3 % of the 20 m to the observer, 9 dashes
    state = make_state(ball=(distance, 0.0), attacker=(0.0, 0.0, 0.0), keeper=(0.0, 20.0, 0.0))
    assert intercept.player_reach_cycle(state, S.ATTACKER, False, S.KEEPER) == expected


def test_a_ball_behind_costs_one_turn_at_most():
    ahead = make_state(ball=(10.0, 0.0), attacker=(0.0, 0.0, 0.0), keeper=(0.0, 20.0, 0.0))
    behind = make_state(ball=(-10.0, 0.0), attacker=(0.0, 0.0, 0.0), keeper=(0.0, 20.0, 0.0))
    side = make_state(ball=(0.0, 10.0), attacker=(0.0, 0.0, 0.0), keeper=(0.0, 20.0, 0.0))
    a = intercept.player_reach_cycle(ahead, S.ATTACKER, False, S.KEEPER)
    assert intercept.player_reach_cycle(behind, S.ATTACKER, False, S.KEEPER) == a + 1
    assert intercept.player_reach_cycle(side, S.ATTACKER, False, S.KEEPER) == a + 1


def test_a_goalie_reaches_with_its_catchable_area_in_its_penalty_area():
    box = make_state(ball=(45.0, 0.0), attacker=(46.9, 0.0, 180.0), keeper=(30.0, 0.0, 0.0))
    assert intercept.player_reach_cycle(box, S.ATTACKER, True, S.KEEPER) == 1
    assert intercept.player_reach_cycle(box, S.ATTACKER, False, S.KEEPER) == 2


@numba.njit
def _inline_powers(n):
    """The decay powers as a kernel writes them inline: to an integer and to a float power."""
    out = np.empty((3, n))
    for k in range(n):
        out[0, k] = C.PLAYER_DECAY**k
        c = float(k)
        out[1, k] = C.PLAYER_DECAY**c
        out[2, k] = C.BALL_DECAY**c
    return out


def test_decay_power_lookups_give_the_bits_of_the_inline_powers():
    n = intercept.TRAVEL_TABLE_CYCLES + 20  # past the tables too
    expected = _inline_powers(n)
    for k in range(n):
        assert intercept.player_decay_power(k) == expected[0, k]
        assert intercept.player_decay_power_of(float(k)) == expected[1, k]
        assert intercept.ball_decay_power_of(float(k)) == expected[2, k]
    # numba's integer power multiplies, pow does not: the two tables must not be mixed up
    assert not np.array_equal(expected[0], expected[1]) or numba.config.DISABLE_JIT


def test_no_turn_prediction_exceeds_the_most_turns_at_its_speed():
    # the generators skip the prediction where max_turn_cycles already decides
    rng = np.random.default_rng(11)
    for _ in range(20_000):
        speed = rng.uniform(0.0, 1.2)
        body, target = rng.uniform(-180.0, 180.0, 2)
        distance = rng.uniform(0.0, 40.0)
        dist_thr = rng.uniform(0.5, 3.0)
        turns = intercept.predict_player_turn_cycle(body, speed, distance, target, dist_thr,
                                                    bool(rng.integers(2)))
        assert turns <= intercept.max_turn_cycles(speed)
    # and the bound is reached: a target behind, far off
    assert intercept.predict_player_turn_cycle(0.0, 0.8, 30.0, 180.0, 1.0, False) == \
        intercept.max_turn_cycles(0.8)
