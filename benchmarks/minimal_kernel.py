"""A deliberately minimal kernel of the simulator's shape: the yardstick of the speed ratios.

One ball and two players with rcssserver's update (accelerations capped, uniform velocity
noise, move, decay; no collisions, stamina or posts), scripted agents (the attacker runs at
the ball, turning when it is more than 15 deg off, and kicks it at full power toward the goal
centre; the keeper runs at the ball and catches it within 1.25 m), and HFO's end checks (goal,
out of bounds, captured, untouched for 100 cycles, 1,000 cycles), in numba with the whole
state in local variables. It is what a cycle costs when nothing but the physics and the
referee is done: keeperlab's full-fidelity cycle does far more (perception, the attacker's
searches, the keeper's flowchart), so the ratio says how much of a cycle goes there.

    python benchmarks/minimal_kernel.py [--episodes 20000]
"""

import argparse
import math
import time

import numba
import numpy as np

from keeperlab.constants import (
    BALL_ACCEL_MAX,
    BALL_DECAY,
    BALL_RAND,
    BALL_SPEED_MAX,
    DASH_POWER_RATE,
    GOAL_HALF_WIDTH,
    GOALIE_CATCH_DISTANCE,
    KICK_POWER_RATE,
    KICKABLE_AREA,
    MAX_POWER,
    PITCH_HALF_LENGTH,
    PITCH_HALF_WIDTH,
    PLAYER_ACCEL_MAX,
    PLAYER_DECAY,
    PLAYER_RAND,
    PLAYER_SPEED_MAX,
)

UNTOUCHED = 100  # cycles, HFO --untouched-time
TRIAL = 1000  # cycles, HFO --frames-per-trial


@numba.njit(cache=True)
def _noise(rng, speed, rand):
    r = rng.uniform(0.0, speed * rand)
    a = rng.uniform(-math.pi, math.pi)
    return r * math.cos(a), r * math.sin(a)


@numba.njit(cache=True)
def _cap(vx, vy, limit):
    speed = math.hypot(vx, vy)
    if speed > limit:
        return vx * limit / speed, vy * limit / speed
    return vx, vy


@numba.njit(cache=True)
def _run_to(x, y, vx, vy, body, tx, ty):
    """A scripted player's command toward (tx, ty): (acceleration x, y, new body)."""
    target = math.degrees(math.atan2(ty - y, tx - x))
    off = (target - body + 180.0) % 360.0 - 180.0
    if abs(off) > 15.0:
        return 0.0, 0.0, body + max(-180.0, min(180.0, off * (1.0 + 5.0 * math.hypot(vx, vy))))
    rad = math.radians(body)
    accel = MAX_POWER * DASH_POWER_RATE
    return accel * math.cos(rad), accel * math.sin(rad), body


@numba.njit(cache=True)
def run_trials(episodes, rng):
    """Play ``episodes`` trials; returns (outcome codes, lengths): 1 goal, 2 captured,
    3 out of bounds, 4 out of time."""
    outcomes = np.zeros(episodes, dtype=np.int64)
    lengths = np.zeros(episodes, dtype=np.int64)
    for e in range(episodes):
        bx, by = rng.uniform(0.0, 10.5), rng.uniform(-27.2, 27.2)
        bvx = bvy = 0.0
        ax, ay, avx, avy, abody = rng.uniform(0.0, 10.5), rng.uniform(-27.2, 27.2), 0.0, 0.0, 0.0
        kx, ky, kvx, kvy, kbody = PITCH_HALF_LENGTH, 0.0, 0.0, 0.0, 180.0
        untouched = 0
        outcome = 0
        cycle = 0
        while outcome == 0:
            cycle += 1
            # decisions
            baccx = baccy = 0.0
            if math.hypot(bx - ax, by - ay) <= KICKABLE_AREA:
                untouched = 0
                direction = math.atan2(-by, PITCH_HALF_LENGTH - bx)
                accel = min(MAX_POWER * KICK_POWER_RATE, BALL_ACCEL_MAX)
                baccx, baccy = accel * math.cos(direction), accel * math.sin(direction)
                aaccx = aaccy = 0.0
            else:
                untouched += 1
                aaccx, aaccy, abody = _run_to(ax, ay, avx, avy, abody, bx, by)
            if math.hypot(bx - kx, by - ky) <= GOALIE_CATCH_DISTANCE:
                outcome = 2
                break
            kaccx, kaccy, kbody = _run_to(kx, ky, kvx, kvy, kbody, bx, by)
            # the server's update
            aaccx, aaccy = _cap(aaccx, aaccy, PLAYER_ACCEL_MAX)
            kaccx, kaccy = _cap(kaccx, kaccy, PLAYER_ACCEL_MAX)
            baccx, baccy = _cap(baccx, baccy, BALL_ACCEL_MAX)
            bvx, bvy = _cap(bvx + baccx, bvy + baccy, BALL_SPEED_MAX)
            avx, avy = _cap(avx + aaccx, avy + aaccy, PLAYER_SPEED_MAX)
            kvx, kvy = _cap(kvx + kaccx, kvy + kaccy, PLAYER_SPEED_MAX)
            nx, ny = _noise(rng, math.hypot(bvx, bvy), BALL_RAND)
            bvx, bvy = bvx + nx, bvy + ny
            nx, ny = _noise(rng, math.hypot(avx, avy), PLAYER_RAND)
            avx, avy = avx + nx, avy + ny
            nx, ny = _noise(rng, math.hypot(kvx, kvy), PLAYER_RAND)
            kvx, kvy = kvx + nx, kvy + ny
            bx, by = bx + bvx, by + bvy
            ax, ay = ax + avx, ay + avy
            kx, ky = kx + kvx, ky + kvy
            bvx, bvy = bvx * BALL_DECAY, bvy * BALL_DECAY
            avx, avy = avx * PLAYER_DECAY, avy * PLAYER_DECAY
            kvx, kvy = kvx * PLAYER_DECAY, kvy * PLAYER_DECAY
            # HFO's referee
            if bx > PITCH_HALF_LENGTH and abs(by) < GOAL_HALF_WIDTH:
                outcome = 1
            elif bx < 0.0 or bx > PITCH_HALF_LENGTH or abs(by) > PITCH_HALF_WIDTH:
                outcome = 3
            elif untouched > UNTOUCHED or cycle >= TRIAL:
                outcome = 4
        outcomes[e] = outcome
        lengths[e] = cycle
    return outcomes, lengths


def cycles_per_second(episodes=20000, seed=0):
    """Cycles per second of the minimal kernel over ``episodes`` trials (after a warm-up)."""
    run_trials(10, np.random.default_rng(seed))
    start = time.perf_counter()
    _, lengths = run_trials(episodes, np.random.default_rng(seed))
    return float(lengths.sum() / (time.perf_counter() - start))


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--episodes", type=int, default=20000)
    args = parser.parse_args()
    print(f"minimal kernel: {cycles_per_second(args.episodes):,.0f} cycles/s")


if __name__ == "__main__":
    main()
