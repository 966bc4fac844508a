"""Importing and using keeperlab changes no process-wide state: not matplotlib's backend, not
numba's cache folder (``kernels/jit.py`` confines its cache to keeperlab's kernels)."""

import json
import os
import subprocess
import sys


def run_python(code, **env):
    """``code`` in a fresh interpreter with ``env`` added; its last line of output as JSON."""
    environment = {k: v for k, v in os.environ.items() if k not in ("MPLBACKEND",)}
    environment.update(env)
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         env=environment, timeout=600, check=True)
    return json.loads(out.stdout.strip().splitlines()[-1])


def test_figures_leave_the_matplotlib_backend_alone(tmp_path):
    result = run_python(
        "import json, matplotlib\n"
        "from keeperlab import figures\n"
        f"figures.save_figure(figures.tile_coding_example(), {str(tmp_path)!r}, 'fig4')\n"
        "print(json.dumps({'backend': matplotlib.get_backend(),\n"
        "                  'pyplot_figures': __import__('matplotlib.pyplot').pyplot.get_fignums()}))",
        MPLBACKEND="svg")
    assert result == {"backend": "svg", "pyplot_figures": []}
    assert (tmp_path / "fig4.png").stat().st_size > 0


def test_kernels_cache_in_their_own_folder_and_leave_numbas_setting_alone(tmp_path):
    result = run_python(
        "import json, numba\n"
        "before = numba.config.CACHE_DIR\n"
        "import keeperlab\n"
        "from keeperlab.kernels import jit, trial\n"
        "trial.new_state()\n"
        "print(json.dumps({'before': before, 'after': numba.config.CACHE_DIR,\n"
        "                  'keeperlab': jit.CACHE_DIR,\n"
        "                  'kernel': trial.new_state._cache._cache_path}))",
        NUMBA_CACHE_DIR=str(tmp_path))
    assert result["after"] == result["before"] == str(tmp_path)
    assert os.path.dirname(result["keeperlab"]) == str(tmp_path)
    assert result["kernel"].startswith(result["keeperlab"] + os.sep)
    assert any(name.endswith(".nbi") for name in os.listdir(result["kernel"]))
