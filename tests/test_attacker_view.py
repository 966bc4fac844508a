"""The attacker's view, neck and belief of the keeper (perception "librcsc"): librcsc's
direction bins, the belief seen, felt, predicted and forgotten, the necks' choices, and the
default perception left as it was."""

import math

import numba
import numpy as np
import pytest
from builders import make_state

from keeperlab import TrialRules, simulate
from keeperlab.kernels import attacker_view as av
from keeperlab.kernels import state as S
from keeperlab.kernels.geometry import rcsc_is_left_of, rcsc_normalize_deg

A, K = S.ATTACKER, S.KEEPER


def viewed(**kwargs):
    state = make_state(**kwargs)
    av.reset_view(state)
    return state


def test_direction_bins_are_librcscs():
    # idx = int((angle - 0.5 + 180) / 5): -180 .. -175.5 is bin 0 (world_model.h:1072-1083)
    assert av.dir_index(-179.0) == 0 and av.dir_index(0.0) == 35 and av.dir_index(1.0) == 36
    assert av.dir_index(179.9) == 71
    # truncated toward zero, not floored: -180 .. -179.5 is bin 0 too, not the last bin
    assert av.dir_index(-179.8) == 0 and av.dir_index(-180.0) == 0 and av.dir_index(180.0) == 71
    assert av.dir_index(541.0) == av.dir_index(181.0) == av.dir_index(-179.0)  # AngleDeg's turns


def test_a_grid_directions_bin_is_its_index_less_one():
    # clear_seen_directions steps the grid directions -180 + 5 m by their index m: the bin
    # it marks must be dir_index's of the direction itself, for each of the 73
    for m in range(S.N_DIR_BINS + 1):
        assert av.grid_bin(m) == av.dir_index(-180.0 + 5.0 * m), m


def test_a_felt_keeper_has_its_position_but_no_velocity():
    # unseen for three cycles, then within 3 m outside the cone: position count 0, the
    # velocity unknown (velCount 1000), the body as it was (player_object.cpp:229-306)
    state = viewed(ball=(30.6, 0.0), attacker=(30.0, 0.0, 0.0), keeper=(32.0, 2.0, -90.0),
                   keeper_vel=(0.3, -0.2))
    state[S.AK_BODY] = 45.0
    for _ in range(3):
        av.predict_keeper(state)
    av.see_keeper(state, face=-90.0, width=60.0)  # the cone looks away from it
    assert state[S.AK_POS_COUNT] == 0.0
    assert state[S.AK_VEL_COUNT] == av.COUNT_CAP and state[S.AK_VX] == state[S.AK_VY] == 0.0
    assert state[S.AK_BODY] == 45.0 and state[S.AK_BODY_COUNT] == 3.0
    assert abs(state[S.AK_X] - 32.0) < 0.2 and abs(state[S.AK_Y] - 2.0) < 0.2


def test_a_keeper_seen_in_the_cone_comes_with_velocity_and_body():
    state = viewed(attacker=(30.0, 0.0, 0.0), keeper=(40.0, 0.0, 170.0), keeper_vel=(-0.4, 0.0))
    for _ in range(4):
        av.predict_keeper(state)
    av.see_keeper(state, face=0.0, width=60.0)
    assert state[S.AK_POS_COUNT] == state[S.AK_VEL_COUNT] == state[S.AK_BODY_COUNT] == 0.0
    assert state[S.AK_VX] == -0.4 and state[S.AK_BODY] == 170.0


def test_an_unseen_keeper_moves_five_cycles_then_stands_and_is_forgotten_at_30():
    state = viewed(attacker=(0.0, 0.0, 0.0), keeper=(40.0, 0.0, 180.0), keeper_vel=(-0.5, 0.0))
    for _ in range(10):
        av.predict_keeper(state)
    assert state[S.AK_X] == pytest.approx(40.0 - 5 * 0.5)  # undecayed while velCount < 5
    for _ in range(19):
        av.predict_keeper(state)
    assert state[S.AK_KNOWN] == 1.0
    av.predict_keeper(state)
    assert state[S.AK_KNOWN] == 0.0
    seen = state.copy()
    av.believed_keeper(state, seen)
    assert seen[K + S.PX] == av.FAR_AWAY  # no goalie in the world model


def test_the_seen_directions_are_the_grid_bins_inside_the_cone():
    # updateDirCount: the grid directions -85 ... -35 lie inside [-90 + 2.5, -30 - 2.5); the
    # grid direction -180 + 5 i is in bin i - 1 (bins start 0.5 deg past the grid)
    state = viewed(ball=(0.6, 0.0), attacker=(0.0, 0.0, 0.0))
    av.clear_seen_directions(state, -60.0, 60.0)
    counts = state[S.DIR_COUNT:S.DIR_COUNT + S.N_DIR_BINS]
    assert np.flatnonzero(counts == 0.0).tolist() == list(range(18, 29))
    # the cone at -62: [-89.5, -34.5) at rest, [-88.5, -35.5) after a move of more than
    # 0.5 m (a 3.5 deg buffer), which leaves the grid direction -35 (bin 28) out
    for speed, last in ((0.19, 28), (0.21, 27)):  # sensed m/cycle: moves of 0.475, 0.525 m
        state = viewed(ball=(0.6, 0.0), attacker=(0.0, 0.0, 0.0))
        state[A + S.PVX] = speed
        av.clear_seen_directions(state, -62.0, 60.0)
        counts = state[S.DIR_COUNT:S.DIR_COUNT + S.N_DIR_BINS]
        assert np.flatnonzero(counts == 0.0).tolist() == list(range(18, last + 1))


def _cleared_stepwise(state, face, width):
    """updateDirCount's loop with its AngleDeg stepped and each bin from dir_index."""
    step = av.SENSE_SPEED_STEP
    sensed = np.rint(math.hypot(state[A + S.PVX], state[A + S.PVY]) / step) * step
    moved = sensed / av.PLAYER_DECAY > av.LAST_MOVE_FAST
    buf = av.DIR_BUFFER + (av.DIR_BUFFER_MOVING if moved else 0.0)
    face = rcsc_normalize_deg(face)
    left_dir = rcsc_normalize_deg(face - 0.5 * width)
    left_limit = rcsc_normalize_deg(left_dir + buf)
    right_limit = rcsc_normalize_deg(rcsc_normalize_deg(face + 0.5 * width) - buf)
    angle = rcsc_normalize_deg(-180.0 + 5.0 * av.dir_index(left_dir))
    while rcsc_is_left_of(angle, left_limit):
        angle = rcsc_normalize_deg(angle + 5.0)
    cleared = []
    while rcsc_is_left_of(angle, right_limit):
        cleared.append(av.dir_index(angle))
        angle = rcsc_normalize_deg(angle + 5.0)
    return sorted(cleared)


def test_the_seen_directions_across_the_back_are_those_of_the_stepped_angle():
    # every face (the cone across -180 / 180 included), each view width, at rest and moving
    rng = np.random.default_rng(15)
    for face in list(np.arange(-360.0, 360.0, 2.5)) + list(rng.uniform(-540.0, 540.0, 300)):
        for width in (60.0, 120.0, 180.0):
            state = viewed(ball=(0.6, 0.0), attacker=(0.0, 0.0, 0.0))
            state[A + S.PVX] = rng.choice([0.0, 0.3])
            av.clear_seen_directions(state, face, width)
            counts = state[S.DIR_COUNT:S.DIR_COUNT + S.N_DIR_BINS]
            assert np.flatnonzero(counts == 0.0).tolist() == _cleared_stepwise(state, face, width)


def test_scan_field_looks_where_it_has_not_looked():
    state = viewed(ball=(0.6, 0.0), attacker=(0.0, 0.0, 0.0))
    av.clear_seen_directions(state, -60.0, 60.0)  # bins 18-28 (-89.5 to -34.5 deg) were seen
    state[S.AV_FACE] = -60.0
    face = av.scan(state, 0.0, 0.0, 0.0, av.NARROW)
    # the faces are -96.25 + 5 k; the window of face k >= 11 holds the bins of the
    # directions -115 + 5 k ... -70 + 5 k (the source's window pops its first bin and pushes
    # the one after the next): the first without a seen bin is k = 17
    assert face == -11.25
    assert av.dir_range_count(state, face, 60.0) > av.dir_range_count(state, -60.0, 60.0)


def test_the_dribble_kick_near_the_goal_looks_at_the_goalie_at_the_cones_edge():
    # Neck_TurnToGoalieOrScan(-1) with the goalie seen this cycle: the goalie 7 deg inside the
    # cone's edge, the cone turned away from the attacker's y (":neck to goalie and other
    # area", neck_turn_to_goalie_or_scan.cpp:99-119)
    state = viewed(ball=(40.6, 0.0), attacker=(40.0, 0.0, 0.0), keeper=(48.0, -3.0, 180.0))
    state[S.INT_TX], state[S.INT_TY] = 44.0, 0.0  # 8.5 m from the goal's centre
    goalie = np.degrees(np.arctan2(-3.0, 8.0))
    face = av.neck_face(state, av.SHORT_DRIBBLE, 0.0, av.NARROW)
    assert face == pytest.approx(goalie - (30.0 - 7.0))  # the goalie is below: y -3 < 0


def test_the_view_changes_only_in_a_cycle_with_a_see():
    state = viewed(ball=(10.6, 0.0), attacker=(10.0, 0.0, 0.0))
    state[S.INT_TURNS], state[S.INT_DASHES] = 1.0, 4.0
    state[S.AV_SAW] = 0.0
    av.look(state, av.SELF_PASS, 0.0, av.NARROW, False)
    assert state[S.AWM_VIEW] == av.NARROW
    state[S.AV_SAW] = 1.0
    av.look(state, av.SELF_PASS, 0.0, av.NARROW, False)
    assert state[S.AWM_VIEW] == av.NORMAL


def test_the_librcsc_perception_plays_whole_trials():
    result = simulate("intercept", 20, seed=3, rules=TrialRules(perception="librcsc"))
    assert result.episodes == 20 and result.cycles.min() > 0
    again = simulate("intercept", 20, seed=3, rules=TrialRules(perception="librcsc"))
    assert (again.outcomes == result.outcomes).all() and (again.cycles == result.cycles).all()


def _intercepting(self_min, opp_min, ball=(15.0, 0.0), ball_vel=(0.0, 0.0)):
    state = viewed(ball=ball, ball_vel=ball_vel, attacker=(10.0, 0.0, 0.0),
                   keeper=(40.0, 0.0, 180.0))
    state[S.AWM_BX], state[S.AWM_BY] = ball
    state[S.AWM_BVX], state[S.AWM_BVY] = ball_vel
    state[S.AV_SELF_MIN], state[S.AV_OPP_MIN] = self_min, opp_min
    return state


@pytest.mark.parametrize("self_min, opp_min, expected", [
    (4, 3, av.WIDE),  # reaches it in 4, the keeper not before 3, the ball seen now
    (3, 2, av.NORMAL),
    (12, 20, av.NORMAL),  # beyond 10 cycles
    (5, 20, av.NARROW),  # View_Synch within 6
    (8, 20, -1),  # between: the View_Tactical width stays
])
def test_the_intercept_necks_view_follows_the_reach_cycles(self_min, opp_min, expected):
    # neck_offensive_intercept_neck.cpp:112-162, the next ball 5 m ahead in the body's line
    state = _intercepting(self_min, opp_min)
    view, visible, safe = av.intercept_view(state, 0.0, 10.0, 0.0)
    assert view == expected and not visible and safe


def test_the_intercept_neck_scans_the_field_while_the_ball_was_just_seen():
    # ball seen within a cycle, not near the goal: Neck_TurnToLowConfTeammate, which with no
    # teammate is Neck_ScanField (neck_turn_to_low_conf_teammate.cpp:55-58); the option off,
    # the neck looks at the ball (ball-or-scan with the ball seen a cycle ago)
    for count, scans in ((1.0, True), (3.0, False)):
        state = _intercepting(8, 20)
        state[S.AV_BALL_COUNT] = count
        for i in range(S.N_DIR_BINS):  # only the directions behind the body are stale
            state[S.DIR_COUNT + i] = 0.0
        state[S.DIR_COUNT + av.dir_index(100.0)] = 9.0
        av.look(state, av.INTERCEPT, 0.0, av.NARROW, True)
        assert (abs(state[S.AV_FACE]) > 40.0) == scans
        state[S.AV_BALL_COUNT] = 1.0
        av.look(state, av.INTERCEPT, 0.0, av.NARROW, False)
        assert abs(state[S.AV_FACE]) < 40.0


def test_the_intercept_neck_option_plays_whole_trials():
    rules = TrialRules(intercept_neck=True)
    result = simulate("intercept", 20, seed=3, rules=rules)
    assert (result.outcomes == simulate("intercept", 20, seed=3, rules=rules).outcomes).all()
    assert not (result.cycles == simulate("intercept", 20, seed=3).cycles).all()


@numba.njit
def _scan_by_the_source(state, next_body, mx, my, view, pitch):
    """Neck_ScanField's walk as the source writes it: every face that beats the best so far
    has its pitch tested by the full test (``_pitch_ok``)."""
    width = av.SYNCH_CONE[view]
    size = av.SCAN_WINDOW[view]
    half_range = 0.5 * (width - 7.5)
    angle = av.rcsc_normalize_deg(av.rcsc_normalize_deg(next_body) + (-90.0 - 0.5 * width))
    window = np.empty(size)
    total = 0.0
    for j in range(size):
        window[j] = av.dir_count(state, angle)
        total += window[j]
        angle = av.rcsc_normalize_deg(angle + 5.0)
    best, face = 0.0, next_body
    for k in range(av.SCAN_CANDIDATES):
        candidate = av.rcsc_normalize_deg(angle - half_range)
        if total > best and (not pitch or av._pitch_ok(mx, my, candidate, width)):
            best, face = total, candidate
        total -= window[k % size]
        angle = av.rcsc_normalize_deg(angle + 5.0)
        window[k % size] = av.dir_count(state, angle)
        total += window[k % size]
    return face


@numba.njit
def _scan_mismatches(states, bodies, xs, ys, views):
    bad = 0
    for i in range(bodies.size):
        for pitch in (False, True):
            if av.scan_field(states[i], bodies[i], xs[i], ys[i], views[i], pitch) != \
                    _scan_by_the_source(states[i], bodies[i], xs[i], ys[i], views[i], pitch):
                bad += 1
    return bad


def test_scan_field_decides_the_pitch_test_as_the_full_test_does():
    """The pitch test on turned unit vectors where it is sure: the same face, bit for bit,
    as the full test of every face that beats the best (random count tables, some sparse,
    some flat; positions over the whole pitch, next to its lines too)."""
    rng = np.random.default_rng(11)
    n = 40_000
    states = np.zeros((n, S.STATE_SIZE))
    counts = rng.integers(0, 11, size=(n, S.N_DIR_BINS)).astype(float)
    counts[: n // 4] *= rng.random((n // 4, S.N_DIR_BINS)) < 0.3
    counts[n // 4: n // 3] = 10.0
    states[:, S.DIR_COUNT:S.DIR_COUNT + S.N_DIR_BINS] = counts
    bodies = rng.uniform(-200.0, 200.0, n)
    xs, ys = rng.uniform(-56.0, 56.0, n), rng.uniform(-38.0, 38.0, n)
    assert _scan_mismatches(states, bodies, xs, ys, rng.integers(0, 3, n)) == 0
