"""Importing and using keeperlab changes no process-wide state: not matplotlib's backend, not
numba's cache folder (``kernels/jit.py`` confines its cache to keeperlab's kernels). And that
cache is one for every installation of the same code."""

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

PACKAGE = Path(__file__).resolve().parent.parent / "keeperlab"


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


def test_two_installations_of_the_same_code_share_one_compile(tmp_path):
    """A second copy of the package (another tox environment, a wheel beside a checkout),
    its files newer than the first's, loads the kernels the first compiled."""
    cache = tmp_path / "cache"
    code = ("import json, keeperlab\n"
            "from keeperlab.kernels import geometry\n"
            "geometry.norm(3.0, 4.0)\n"
            "stats = geometry.norm.stats\n"
            "print(json.dumps({'package': keeperlab.__file__, 'path': stats.cache_path,\n"
            "                  'hits': sum(stats.cache_hits.values()),\n"
            "                  'misses': sum(stats.cache_misses.values())}))")
    runs = []
    for name in ("first", "second"):
        # shutil.copy, not copy2: each copy's files get their own (later) times
        shutil.copytree(PACKAGE, tmp_path / name / "keeperlab", copy_function=shutil.copy,
                        ignore=shutil.ignore_patterns("__pycache__"))
        runs.append(run_python(code, NUMBA_CACHE_DIR=str(cache),
                               PYTHONPATH=str(tmp_path / name)))
    first, second = runs
    assert first["package"].startswith(str(tmp_path / "first"))
    assert second["package"].startswith(str(tmp_path / "second"))
    assert (first["hits"], first["misses"]) == (0, 1)
    assert (second["hits"], second["misses"]) == (1, 0)
    assert first["path"] == second["path"]
