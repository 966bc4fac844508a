"""Tile coding: a function from real values to the indices of their active tiles.

    coder = TileCoder.paper()            # or TileCoder(variables, tilings, tiles, width, ...)
    coder.active(x) -> int array of active feature indices (one per covering tiling)
    coder.encode(x) -> binary feature vector of length coder.n_features

Each variable is tiled on its own (one-dimensional tilings, as in HFO's example Sarsa agents);
the paper's setting is six variables in [-1, 1], four tilings of one tile of width 0.7.
"""

from dataclasses import dataclass, field

import numpy as np

from .checks import check_int
from .kernels import tiles as kernels

MAX_CODES_PER_VARIABLE = 2**16


def even_offsets(tilings, tiles, width, low, high):
    """Offsets that spread the tilings evenly: the first starts at ``low`` and the last ends
    at ``high``, t x (high - low - tiles x width) / (tilings - 1). A single tiling gets 0."""
    if tilings == 1:
        return np.zeros(1)
    return np.arange(tilings) * ((high - low) - tiles * width) / (tilings - 1)


def tiles3_offsets(tilings, tiles, width, low, high, variable):
    """Offsets displaced asymmetrically as tiles3 does (Sutton's tile coding software): tiling t
    of variable v starts at ((2v + 1) t mod tilings) / tilings of the free span
    high - low - tiles x width, the span playing the tile width's role in tiles3's grid."""
    span = (high - low) - tiles * width
    return ((2 * variable + 1) * np.arange(tilings) % tilings) / tilings * span


def random_offsets(tilings, tiles, width, low, high, rng):
    """Offsets drawn uniformly over the free span high - low - tiles x width, from ``rng``."""
    return rng.uniform(0.0, max((high - low) - tiles * width, 0.0), tilings)


OFFSET_RULES = ("even", "random", "tiles3")


def paper_offsets(rule, tilings=4, width=0.7, rng=None):
    """Offsets of the paper's coder (one tile of ``width`` over [-1, 1], six variables) by
    ``rule``: None for "even" (the coder's own :func:`even_offsets`), else a (6, tilings)
    array, "random" (:func:`random_offsets`, drawn from ``rng``, a numpy Generator) or
    "tiles3" (:func:`tiles3_offsets`)."""
    if rule not in OFFSET_RULES:
        raise ValueError(f"offsets must be one of {list(OFFSET_RULES)}, got {rule!r}")
    if rule == "even":
        return None
    if rule == "random":
        if not isinstance(rng, np.random.Generator):
            raise ValueError("random offsets need rng, a numpy.random.Generator")
        return np.stack([random_offsets(tilings, 1, width, -1.0, 1.0, rng) for _ in range(6)])
    return np.stack([tiles3_offsets(tilings, 1, width, -1.0, 1.0, v) for v in range(6)])


def _per_variable(name, value, variables):
    array = np.broadcast_to(np.asarray(value, dtype=float), (variables,)).copy() if np.ndim(
        value) == 0 else np.asarray(value, dtype=float)
    if array.shape != (variables,):
        raise ValueError(f"{name} must be a number or {variables} numbers, got shape {array.shape}")
    if not np.all(np.isfinite(array)):
        raise ValueError(f"{name} must be finite, got {array.tolist()}")
    return array


@dataclass(frozen=True, eq=False)
class TileCoder:
    """One-dimensional tilings of each of ``variables`` inputs.

    Arguments:
        variables: number of input variables.
        tilings: tilings per variable.
        tiles: tiles per tiling.
        width: tile width, one number or one per variable (in the variable's units).
        low, high: value range, one number or one per variable; values are not clipped.
        offsets: start of each tiling relative to ``low``: None spreads them evenly
            (:func:`even_offsets`), else ``tilings`` numbers or a (variables, tilings) array.
    """

    variables: int
    tilings: int
    tiles: int
    width: object = 0.7
    low: object = -1.0
    high: object = 1.0
    offsets: object = None
    _arrays: dict = field(init=False, repr=False, compare=False)

    def __post_init__(self):
        v = check_int("variables", self.variables, 1)
        t = check_int("tilings", self.tilings, 1)
        n = check_int("tiles", self.tiles, 1)
        width = _per_variable("width", self.width, v)
        if np.any(width <= 0):
            raise ValueError(f"width must be > 0, got {width.tolist()}")
        low = _per_variable("low", self.low, v)
        high = _per_variable("high", self.high, v)
        if np.any(high <= low):
            raise ValueError(f"high must exceed low for every variable, got {low} and {high}")
        if self.offsets is None:
            offsets = np.stack([even_offsets(t, n, width[i], low[i], high[i]) for i in range(v)])
        else:
            offsets = np.asarray(self.offsets, dtype=float)
            if offsets.shape == (t,):
                offsets = np.tile(offsets, (v, 1))
            if offsets.shape != (v, t) or not np.all(np.isfinite(offsets)):
                raise ValueError(
                    f"offsets must be {t} finite numbers or a ({v}, {t}) array, got shape "
                    f"{offsets.shape}"
                )
        arrays = {"width": width, "low": low, "high": high, "offsets": offsets}
        arrays.update(self._joint_tables(offsets, width, low, high, n))
        object.__setattr__(self, "_arrays", arrays)

    @classmethod
    def paper(cls, width=0.7, tilings=4, offsets=None):
        """The paper's coder: six variables in [-1, 1], four tilings of one tile, width 0.7,
        offsets spreading the tiles evenly (0, 0.433, 0.867, 1.3; the paper gives none)."""
        return cls(variables=6, tilings=tilings, tiles=1, width=width, low=-1.0, high=1.0,
                   offsets=offsets)

    @property
    def n_features(self):
        return self.variables * self.tilings * self.tiles

    @property
    def n_joint_states(self):
        """Size of the table indexed by the joint code of all variables (0 when the coder is
        too fine for one)."""
        return int(np.prod(self._arrays["codes_per_variable"]))

    def arrays(self):
        """The arrays the kernels take: low, width, offsets, ranks, radix."""
        a = self._arrays
        return a["low"], a["width"], a["offsets"], a["ranks"], a["radix"]

    def _check(self, values):
        values = np.asarray(values, dtype=float)
        if values.shape != (self.variables,):
            raise ValueError(f"values must have shape ({self.variables},), got {values.shape}")
        if not np.all(np.isfinite(values)):
            raise ValueError(f"values must be finite, got {values.tolist()}")
        return values

    def active(self, values):
        """Indices of the active features (one per tiling that covers its variable)."""
        out = np.empty(self.variables * self.tilings, dtype=np.int64)
        low, width, offsets, *_ = self.arrays()
        kernels.active_tiles(self._check(values), low, width, offsets, self.tiles, out)
        return out[out >= 0]

    def encode(self, values):
        """Binary feature vector (length :attr:`n_features`)."""
        bits = np.zeros(self.n_features, dtype=np.int8)
        bits[self.active(values)] = 1
        return bits

    def joint_index(self, values):
        """Row of the joint-code table for these values (in [0, n_joint_states))."""
        self.require_joint_table()
        low, width, offsets, ranks, radix = self.arrays()
        return int(kernels.joint_index(self._check(values), low, width, offsets, self.tiles,
                                       ranks, radix))

    def require_joint_table(self):
        if self.n_joint_states == 0:
            raise ValueError(
                f"a joint-code table needs (tiles + 1) ** tilings <= {MAX_CODES_PER_VARIABLE} "
                f"codes per variable, got {(self.tiles + 1) ** self.tilings}"
            )

    def to_dict(self):
        a = self._arrays
        return {"variables": self.variables, "tilings": self.tilings, "tiles": self.tiles,
                "width": a["width"].tolist(), "low": a["low"].tolist(),
                "high": a["high"].tolist(), "offsets": a["offsets"].tolist()}

    @staticmethod
    def _joint_tables(offsets, width, low, high, tiles):
        """Per variable, the rank of every tile code it can take (probed at every tile edge,
        between edges and outside the range), and the mixed radix of the joint index."""
        variables, tilings = offsets.shape
        n_codes = (tiles + 1) ** tilings
        if n_codes > MAX_CODES_PER_VARIABLE:
            return {"ranks": np.zeros((variables, 1), dtype=np.int64),
                    "radix": np.zeros(variables, dtype=np.int64),
                    "codes_per_variable": np.full(variables, 0, dtype=np.int64)}
        ranks = np.zeros((variables, n_codes), dtype=np.int64)
        per_variable = np.zeros(variables, dtype=np.int64)
        for v in range(variables):
            edges = np.unique((low[v] + offsets[v][:, None]
                               + width[v] * np.arange(tiles + 1)[None, :]).ravel())
            probes = np.concatenate([edges, (edges[:-1] + edges[1:]) / 2,
                                     [edges[0] - 1.0, edges[-1] + 1.0]])
            codes = sorted({int(kernels.variable_code(x, low[v], width[v], offsets[v], tiles))
                            for x in probes})
            ranks[v, codes] = np.arange(len(codes))
            per_variable[v] = len(codes)
        radix = np.concatenate([[1], np.cumprod(per_variable[:-1])]).astype(np.int64)
        return {"ranks": ranks, "radix": radix, "codes_per_variable": per_variable}
