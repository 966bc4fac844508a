"""Angles and vectors on the pitch. Angles in degrees, as rcssserver and librcsc use them."""

import math

import numpy as np

from .jit import kernel


@kernel
def normalize_deg(angle):
    """Angle folded into (-180, 180] degrees."""
    while angle > 180.0:
        angle -= 360.0
    while angle <= -180.0:
        angle += 360.0
    return angle


@kernel
def rcsc_normalize_deg(angle):
    """librcsc's ``AngleDeg::normalize_angle`` (rcsc/geom/angle_deg.h:363-381): into
    [-180, 180], by fmod beyond +-360, then one turn either way. An ``AngleDeg`` holds its
    angle normalised so after every operation on it."""
    if angle < -360.0 or angle > 360.0:
        angle = np.fmod(angle, 360.0)  # exact, as C fmod is
    if angle < -180.0:
        angle += 360.0
    if angle > 180.0:
        angle -= 360.0
    return angle


@kernel
def rcsc_is_left_of(a, b):
    """``AngleDeg::isLeftOf`` (angle_deg.h:253-259): ``b`` less than 180 deg
    counter-clockwise of ``a``, both normalised."""
    diff = b - a
    return (0.0 < diff < 180.0) or diff < -180.0


@kernel
def direction_deg(dx, dy):
    """Direction of the vector (dx, dy) in degrees, 0 for +x."""
    return math.degrees(math.atan2(dy, dx))


@kernel
def norm(x, y):
    """Length of the vector (x, y): sqrt(x * x + y * y), the arithmetic of rcssserver's
    ``PVector::r`` (src/object.h:128-131) and librcsc's ``Vector2D::r`` and ``dist``
    (rcsc/geom/vector_2d.h:148-152, 354-371, where ``std::hypot`` is commented out). The
    C library's ``hypot`` rounds differently in the last bit of some results and, with its
    extra correction and division, took a quarter of a simulated cycle."""
    return math.sqrt(x * x + y * y)


@kernel
def unit_deg(angle):
    """Unit vector of a direction given in degrees."""
    rad = math.radians(angle)
    return math.cos(rad), math.sin(rad)


@kernel
def polar_noise(rng, max_radius):
    """A vector of uniform length in [0, max_radius] and uniform direction (rcssserver noise)."""
    if max_radius <= 0.0:
        return 0.0, 0.0
    r = rng.uniform(0.0, max_radius)
    theta = rng.uniform(-math.pi, math.pi)
    return r * math.cos(theta), r * math.sin(theta)
