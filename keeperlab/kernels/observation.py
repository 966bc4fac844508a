"""The learning keeper's state variables: ball, keeper and attacker positions normalised to
[-1, 1] as HFO's high-level defense features do (model §3.2): in the defender's own frame,
x' = -x over [-57.75, 5.25] (the defended half with a 10 % margin), y' = -y over
[-37.4, 37.4], clipped."""

from .jit import kernel
from .state import ATTACKER, BX, BY, KEEPER, PX, PY

X_LOW = -57.75  # m, own frame
X_HIGH = 5.25
Y_HALF = 37.4
N_VARIABLES = 6
VARIABLE_NAMES = ("ball x", "ball y", "keeper x", "keeper y", "attacker x", "attacker y")


@kernel
def _clip(value):
    return min(max(value, -1.0), 1.0)


@kernel
def normalise_x(x):
    """Global x (m) -> HFO's normalised own-frame x."""
    return _clip(2.0 * (-x - X_LOW) / (X_HIGH - X_LOW) - 1.0)


@kernel
def normalise_y(y):
    """Global y (m) -> HFO's normalised own-frame y."""
    return _clip(-y / Y_HALF)


@kernel(inline=True)
def observe(state, out):
    """Write the six normalised variables (order of ``VARIABLE_NAMES``) into ``out``."""
    observe_positions(state[BX], state[BY], state[KEEPER + PX], state[KEEPER + PY],
                      state[ATTACKER + PX], state[ATTACKER + PY], out)


@kernel(inline=True)
def observe_positions(bx, by, kx, ky, ax, ay, out):
    """:func:`observe` of the ball at (bx, by), the keeper at (kx, ky) and the attacker at
    (ax, ay) (global frame, m)."""
    out[0] = normalise_x(bx)
    out[1] = normalise_y(by)
    out[2] = normalise_x(kx)
    out[3] = normalise_y(ky)
    out[4] = normalise_x(ax)
    out[5] = normalise_y(ay)
