"""rcssserver's quantised vision (TrialRules(perception="quantised"))."""

import math

import numba
import numpy as np
import pytest
from builders import make_state
from hypothesis import given
from hypothesis import strategies as st

from keeperlab import TrialRules, simulate
from keeperlab.kernels import perception as P
from keeperlab.kernels import state as S


@given(x=st.floats(-60, 60), y=st.floats(-40, 40))
def test_seen_distance_within_5_percent_and_direction_within_half_a_degree(x, y):
    d = math.hypot(x, y)
    sx, sy = P.seen_position(0.0, 0.0, x, y)
    seen = math.hypot(sx, sy)
    if d > 1.0:
        assert abs(seen - d) <= 0.052 * d + 0.05
        error = abs((math.degrees(math.atan2(sy, sx) - math.atan2(y, x)) + 180) % 360 - 180)
        assert error <= 0.5 + 1e-9


@numba.njit
def _expression(vx, vy, x, y):
    """rcssserver's quantisation written out: q(exp(q(ln d, 0.1)), 0.1) and whole degrees."""
    dx, dy = x - vx, y - vy
    d = math.sqrt(dx * dx + dy * dy)
    seen_d = P.quantise(math.exp(P.quantise(math.log(d), 0.1)), 0.1)
    seen_dir = math.radians(P.quantise(math.degrees(math.atan2(dy, dx)), 1.0))
    return vx + seen_d * math.cos(seen_dir), vy + seen_d * math.sin(seen_dir)


@numba.njit
def _mismatches(xs, ys):
    bad = 0
    for i in range(xs.size):
        if P.seen_position(1.5, -2.0, xs[i], ys[i]) != _expression(1.5, -2.0, xs[i], ys[i]):
            bad += 1
    return bad


def test_the_tables_give_the_expressions_bits():
    """The seen distance and direction are read from tables of their own expressions: the
    same bits at every distance, in the tables' range (4.5e-5 m to 22 km) and beyond it."""
    rng = np.random.default_rng(3)
    xs = np.concatenate([rng.uniform(-60, 60, 200_000), 1.5 + rng.uniform(-1, 1, 1000) * 1e-6,
                         1.5 + np.array([3e4, -5e4, 2e-5, 1e-7])])
    ys = np.concatenate([rng.uniform(-40, 40, 200_000), -2.0 + rng.uniform(-1, 1, 1000) * 1e-6,
                         -2.0 + np.array([0.0, 1.0, 0.0, 1e-7])])
    assert _mismatches(xs, ys) == 0


def test_quantisation_is_deterministic_and_stepwise():
    assert P.seen_position(0.0, 0.0, 10.0, 0.0) == P.seen_position(0.0, 0.0, 10.0, 0.0)
    assert P.seen_position(1.0, 2.0, 1.0, 2.0) == (1.0, 2.0)
    # nearby distances fall into the same log bin
    assert P.seen_position(0, 0, 20.0, 0)[0] == P.seen_position(0, 0, 20.3, 0)[0]


def test_perceive_moves_only_what_the_viewer_sees():
    state = make_state(ball=(10.3, 4.4), attacker=(3.1, -2.2, 0.0), keeper=(40.7, 9.9, 180.0))
    seen = np.empty_like(state)
    P.perceive(state, S.ATTACKER, seen)
    changed = np.flatnonzero(seen != state)
    assert set(changed) <= {S.BX, S.BY, S.KEEPER + S.PX, S.KEEPER + S.PY}
    assert seen[S.ATTACKER + S.PX] == state[S.ATTACKER + S.PX]


@pytest.mark.parametrize("perception", ["quantised", "world"])
def test_perception_changes_play_but_stays_reproducible(perception):
    full = simulate("agent2d", episodes=40, seed=2, rules=TrialRules(perception="full"))
    seen = simulate("agent2d", episodes=40, seed=2, rules=TrialRules(perception=perception))
    again = simulate("agent2d", episodes=40, seed=2, rules=TrialRules(perception=perception))
    assert not np.array_equal(full.cycles, seen.cycles)
    np.testing.assert_array_equal(seen.cycles, again.cycles)


def test_unknown_perception_is_refused():
    with pytest.raises(ValueError, match="perception must be one of"):
        TrialRules(perception="psychic")
