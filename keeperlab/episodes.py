"""Episodes a person can watch: a trial drawn cycle by cycle on the half field (global frame,
metres), as RGB frames (the Gymnasium env's ``rgb_array`` render) and as an animated GIF.

A frame is 640 × 800 px: the half field with the trails of ball, keeper and attacker so far,
a legend under it, and above it the cycle and the outcome (``in play`` until the trial ends,
then HFO's outcome in red for a goal, green for a save). Text is 12-15 pt at 100 dpi
(17-21 px), legible at 100 % zoom. The GIF holds one frame every ``every`` cycles plus the
last, which stays up for ``HOLD_S``; its 64 colours are shared by all frames, so each frame
stores only what changed and a trial of 150 cycles takes about 100-200 kB.
"""

import io

import numpy as np
from PIL import Image

from .figures import COLOURS, draw_half_field, new_figure, positions
from .kernels import state as S

FRAME_INCHES = (6.4, 8.0)
DPI = 100  # with FRAME_INCHES: 640 x 800 px
GIF_COLOURS = 64
HOLD_S = 2.0  # seconds the last frame of a GIF stays up
GOAL = "GOAL"
OUTCOME_COLOURS = {GOAL: "#c0392b"}  # any other outcome ends the trial with a save
SAVE_COLOUR = "#1e8449"
MARKER_SIZES = {"ball": 8, "keeper": 13, "attacker": 13}  # points


def status(cycle, outcome=None):
    """The frame's headline: ``cycle 42 · in play`` or ``cycle 87 · GOAL``."""
    return f"cycle {int(cycle)} · " + ("in play" if outcome in (None, "IN_GAME")
                                       else outcome.replace("_", " "))


class _Pitch:
    """One figure whose trail, marker and headline artists are updated frame by frame."""

    def __init__(self, title):
        self.figure, ax = new_figure(FRAME_INCHES, dpi=DPI)
        draw_half_field(ax)
        ax.set_axis_off()
        self.figure.subplots_adjust(left=0.02, right=0.98, top=0.88, bottom=0.07)
        self.trails, self.markers = {}, {}
        for name, colour in COLOURS.items():
            self.trails[name], = ax.plot([], [], color=colour, linewidth=2, alpha=0.55)
            self.markers[name], = ax.plot([], [], "o", color=colour, markersize=MARKER_SIZES[name],
                                          markeredgecolor="white", label=name, zorder=3)
        self.figure.legend(handles=list(self.markers.values()), loc="lower center", ncol=3,
                           fontsize=13, frameon=False, handletextpad=0.3, columnspacing=1.8)
        self.figure.text(0.5, 0.965, title, ha="center", va="center", fontsize=13)
        self.headline = self.figure.text(0.5, 0.915, "", ha="center", va="center", fontsize=15,
                                         fontweight="bold")

    def draw(self, xy, upto, cycle, outcome=None):
        """The frame with the trails of ``xy[: upto + 1]``, as (height, width, 3) uint8."""
        for k, name in enumerate(COLOURS):
            self.trails[name].set_data(xy[: upto + 1, k, 0], xy[: upto + 1, k, 1])
            self.markers[name].set_data(xy[upto, k, :1], xy[upto, k, 1:])
        ended = outcome not in (None, "IN_GAME")
        self.headline.set_text(status(cycle, outcome))
        self.headline.set_color(OUTCOME_COLOURS.get(outcome, SAVE_COLOUR) if ended else "black")
        self.figure.canvas.draw()
        return np.asarray(self.figure.canvas.buffer_rgba())[..., :3].copy()


def render_frame(states, outcome=None, title="keeperlab: 1 attacker vs 1 keeper"):
    """The last of ``states`` (one state, or a trial so far) with the trails before it, as an
    RGB array (800, 640, 3) of uint8; ``outcome`` is HFO's outcome name once the trial ended."""
    states = np.atleast_2d(np.asarray(states, dtype=float))
    return _Pitch(title).draw(positions(states), len(states) - 1, states[-1][S.CYCLE], outcome)


def frame_indices(cycles, every):
    """Every ``every``-th of ``cycles`` states, and always the last."""
    frames = list(range(0, cycles, every))
    if frames[-1] != cycles - 1:
        frames.append(cycles - 1)
    return frames


def gif_bytes(frames, fps, hold_s=HOLD_S):
    """RGB frames as an animated GIF (looping, the last frame held ``hold_s``), on one palette
    taken from the last frame, which holds every trail."""
    images = [Image.fromarray(frame) for frame in frames]
    palette = images[-1].quantize(GIF_COLOURS, method=Image.Quantize.MEDIANCUT,
                                  dither=Image.Dither.NONE)
    paletted = [image.quantize(palette=palette, dither=Image.Dither.NONE) for image in images]
    durations = [round(1000 / fps)] * (len(paletted) - 1) + [round(1000 * hold_s)]
    buffer = io.BytesIO()
    paletted[0].save(buffer, format="GIF", save_all=True, append_images=paletted[1:],
                     duration=durations, loop=0)
    return buffer.getvalue()


def episode_gif(states, outcome, path, every=2, fps=10, title="keeperlab: 1 attacker vs 1 keeper"):
    """An animated GIF of a trial (``states`` from ``simulator.record_trial``, every
    ``every``-th cycle at ``fps`` frames per second), written atomically to ``path`` (its
    folder is created if needed); returns the path."""
    from .store import write_bytes

    xy = positions(states)
    pitch = _Pitch(title)
    indices = frame_indices(len(states), every)
    frames = [pitch.draw(xy, k, states[k][S.CYCLE], outcome if k == len(states) - 1 else None)
              for k in indices]
    return write_bytes(path, gif_bytes(frames, fps))
