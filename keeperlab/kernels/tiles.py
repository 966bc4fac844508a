"""Tile coding kernels (Sutton & Barto §9.5.4; the caller scales nothing: each variable has
its own range, tile width and per-tiling offsets).

Tiling t of variable v covers [low_v + offset_vt, low_v + offset_vt + tiles x width_v], closed
at its top so that a range's upper end is covered; a value there activates tile
floor((x - low_v - offset_vt) / width_v). Feature indices are v x (tilings x tiles) +
t x tiles + tile; a tiling that does not cover the value contributes no feature (index -1).
"""

import math

from .jit import kernel


@kernel
def tile_of(value, low, width, offset, tiles):
    """Tile of one tiling that covers ``value``, or -1."""
    position = (value - low - offset) / width
    if position < 0.0 or position > tiles:
        return -1
    return min(int(math.floor(position)), tiles - 1)


@kernel(inline=True)
def active_tiles(values, low, width, offsets, tiles, out):
    """Fill ``out`` (int64[variables x tilings]) with the active feature index of each
    variable and tiling, -1 where the tiling does not cover the value; returns how many are
    active."""
    variables, tilings = offsets.shape
    count = 0
    for v in range(variables):
        for t in range(tilings):
            tile = tile_of(values[v], low[v], width[v], offsets[v, t], tiles)
            k = v * tilings + t
            if tile >= 0:
                out[k] = v * tilings * tiles + t * tiles + tile
                count += 1
            else:
                out[k] = -1
    return count


@kernel
def variable_code(value, low, width, offsets, tiles):
    """The tile code of one variable: sum over tilings t of (tile_t + 1) (tiles + 1)^t."""
    code = 0
    scale = 1
    for t in range(offsets.shape[0]):
        code += (tile_of(value, low, width, offsets[t], tiles) + 1) * scale
        scale *= tiles + 1
    return code


@kernel
def joint_index(values, low, width, offsets, tiles, ranks, radix):
    """Row of the table indexed by the joint tile code of all variables (the paper's "each
    variable a binary number", read as one state): each variable's code is replaced by its
    rank among the codes it can take (``ranks[v, code]``), and the ranks combine in mixed
    radix ``radix``."""
    index = 0
    for v in range(values.shape[0]):
        index += ranks[v, variable_code(values[v], low[v], width[v], offsets[v], tiles)] * radix[v]
    return index
