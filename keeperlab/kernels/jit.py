"""The one numba decorator the kernels use: compiled once, cached on disk.

numba invalidates a cached function only when *its own* file changes, yet a compiled kernel
embeds the code of every kernel it calls, and every global it reads is frozen at compile
time. So the cache lives in a folder named by a fingerprint of all kernel sources, the
constants and the numba version: any edit to any of them starts a fresh cache. The base
folder is ``$NUMBA_CACHE_DIR`` when set, else ``~/.cache/keeperlab/numba``.
"""

import hashlib
import os
from pathlib import Path

import numba

_PACKAGE = Path(__file__).resolve().parent.parent


def source_fingerprint():
    """Hash of the kernel sources, the constants module and the numba version."""
    digest = hashlib.sha256(numba.__version__.encode())
    for path in sorted((_PACKAGE / "kernels").glob("*.py")) + [_PACKAGE / "constants.py"]:
        digest.update(path.name.encode())
        digest.update(path.read_bytes())
    return digest.hexdigest()[:16]


def _cache_dir():
    base = os.environ.get("NUMBA_CACHE_DIR") or os.path.join(
        os.environ.get("XDG_CACHE_HOME") or os.path.expanduser("~/.cache"), "keeperlab", "numba"
    )
    return os.path.join(base, source_fingerprint())


numba.config.CACHE_DIR = _cache_dir()

kernel = numba.njit(cache=True)
