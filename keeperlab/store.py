"""Result files: written atomically (a temporary file in the same folder, then a rename), so
a killed run never leaves a half-written file, with a provenance record beside the data."""

import datetime as _dt
import json
import os
import platform
import subprocess
import tempfile
from importlib import metadata
from pathlib import Path

from . import __version__

_UMASK = os.umask(0)
os.umask(_UMASK)
PACKAGES = ("numpy", "numba", "scipy", "pandas", "matplotlib", "seaborn")


def write_bytes(path, data):
    """Write ``data`` to ``path`` atomically, creating the folder if needed."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    handle, temporary = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(handle, "wb") as stream:
            stream.write(data)
        os.chmod(temporary, 0o666 & ~_UMASK)  # mkstemp makes 0600 files
        os.replace(temporary, path)
    except BaseException:
        if os.path.exists(temporary):
            os.unlink(temporary)
        raise
    return path


def write_text(path, text):
    return write_bytes(path, text.encode("utf-8"))


def write_json(path, payload):
    return write_text(path, json.dumps(payload, indent=2, sort_keys=True, default=str) + "\n")


def write_csv(path, frame, float_format="%.10g"):
    """A DataFrame as CSV with fixed float formatting (byte-stable)."""
    return write_text(path, frame.to_csv(index=False, float_format=float_format,
                                         lineterminator="\n"))


def git_commit():
    """The commit of the checkout keeperlab runs from (or, when installed, of the current
    folder), or None outside a git checkout."""
    for folder in (Path(__file__).resolve().parent, Path.cwd()):
        try:
            out = subprocess.run(["git", "rev-parse", "HEAD"], cwd=folder,
                                 capture_output=True, text=True, timeout=10)
        except (OSError, subprocess.SubprocessError):
            continue
        if out.returncode == 0 and out.stdout.strip():
            return out.stdout.strip()
    return None


def package_versions():
    versions = {}
    for name in PACKAGES:
        try:
            versions[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            versions[name] = None
    return versions


def provenance(parameters, seconds, **extra):
    """What made a result: parameters, keeperlab version, git commit, package versions,
    Python, date and run time."""
    return {"parameters": parameters, "keeperlab": __version__, "git_commit": git_commit(),
            "packages": package_versions(), "python": platform.python_version(),
            "date": _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds"),
            "seconds": round(seconds, 3), **extra}


def write_with_provenance(path, frame, parameters, seconds, **extra):
    """``frame`` to ``path`` (.csv) and its provenance to the same name with .json."""
    path = Path(path)
    write_csv(path, frame)
    write_json(path.with_suffix(".json"), provenance(parameters, seconds, rows=len(frame),
                                                     **extra))
    return path
