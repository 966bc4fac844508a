"""The one numba decorator the kernels use: compiled once, cached on disk.

numba invalidates a cached function only when *its own* file changes, yet a compiled kernel
embeds the code of every kernel it calls, and every global it reads is frozen at compile
time. So the cache lives in a folder named by a fingerprint of all kernel sources, the
constants and the numba version: any edit to any of them starts a fresh cache. The base
folder is ``$NUMBA_CACHE_DIR`` when set, else ``~/.cache/keeperlab/numba``.

The folder is the same for every installation of the same code. It is not named by where the
sources lie, as numba's own locators name theirs, and a kernel file's freshness stamp is a
hash of its contents, not its modification time, as numba's own stamp was until its latest
versions (a copy of the package is a new file with the same contents). numba keys each cached
overload by the function's bytecode, its argument types and the machine
(``Cache._index_key``), so tox's test and reproduce environments, each with its own copy of
the package, load what the other compiled (the README's two commands compile once between
them), and so does a checkout beside its wheel.

The folder is keeperlab's alone: numba has no public way to give one library its own cache
folder (its ``NUMBA_CACHE_DIR``, ``numba.config.CACHE_DIR``, is one setting for every numba
user in the process; numba issue #9350), so :func:`kernel` gives each keeperlab dispatcher a
cache whose locator points there, as ``Dispatcher.enable_caching`` would with numba's own
locators. Importing keeperlab changes no numba setting. This leans on ``numba.core.caching``
(``FunctionCache``, ``_CacheLocator``, ``_SourceFileBackedLocatorMixin``), unchanged from
numba 0.59 to 0.68; ``tests/test_process_state.py`` checks where the cache goes.

A kernel is compiled once per argument *type*, never once per constant value. numba types a
constant argument in a call from compiled code (``f(state, True)``, ``f(x, 2)``) as a
literal, and a dispatcher compiles a new overload, with its whole call tree, for every
literal it meets: the keeper's behaviour constants compiled ``step_cycle`` and three levels
below it twice, the goalie flag every interception search twice or more (312 overloads, 261
types). :class:`_Kernel` drops the literal before it looks the overload up; no kernel needs
a constant argument to type (none indexes a tuple or sizes a type with one), and the golden
fingerprint says the results are the same.

A kernel compiles without numba's LLVM-lock timer. numba registers with llvmlite a callback
pair that fires on every call into LLVM and sends an event to a timer of each compile in
progress, nested as deep as the call tree, to fill ``get_metadata(...)["timers"]
["llvm_lock"]``: 345,000 calls, 7.6 s of an 85.5 s cold compile of the trials
(``benchmarks/README.md``). :func:`_llvm_lock_timer_off` takes the pair out, with llvmlite's
public (un)registration, for the outermost kernel's compile only, under numba's compiler lock
(no other compile runs meanwhile), and puts it back after: numba's own compiles keep their
timer, and the code compiled is the same.
"""

import contextlib
import functools
import hashlib
import os
from pathlib import Path

import numba
from llvmlite.binding import ffi
from numba.core import caching, types
from numba.core.compiler_lock import global_compiler_lock
from numba.core.registry import CPUDispatcher

_PACKAGE = Path(__file__).resolve().parent.parent


def source_fingerprint():
    """Hash of the kernel sources, the constants module and the numba version."""
    digest = hashlib.sha256(numba.__version__.encode())
    for path in sorted((_PACKAGE / "kernels").glob("*.py")) + [_PACKAGE / "constants.py"]:
        digest.update(path.name.encode())
        digest.update(path.read_bytes())
    return digest.hexdigest()[:16]


def cache_dir():
    """The folder of keeperlab's compiled kernels (read once, at import)."""
    base = os.environ.get("NUMBA_CACHE_DIR") or os.path.join(
        os.environ.get("XDG_CACHE_HOME") or os.path.expanduser("~/.cache"), "keeperlab", "numba"
    )
    return os.path.join(base, source_fingerprint())


CACHE_DIR = cache_dir()


@functools.cache
def _contents_digest(path, mtime_ns, size):
    """sha256 of a file's contents, read once per version of the file (its time and size)."""
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


class _KernelLocator(caching._SourceFileBackedLocatorMixin, caching._CacheLocator):
    """numba's cache locator for keeperlab's kernels: one subfolder of CACHE_DIR per source
    folder, named by the folder's name alone (numba's own NUMBA_CACHE_DIR locator adds a hash
    of its absolute path), so that every installation of the same code shares it."""

    def __init__(self, py_func, py_file):
        self._py_file = py_file
        self._lineno = py_func.__code__.co_firstlineno
        folder = os.path.basename(os.path.dirname(os.path.abspath(py_file)))  # "kernels"
        self._cache_path = os.path.join(CACHE_DIR, folder)

    def get_source_stamp(self):
        st = os.stat(self._py_file)
        return _contents_digest(self._py_file, st.st_mtime_ns, st.st_size)

    def get_cache_path(self):
        return self._cache_path


class _KernelCacheImpl(caching.FunctionCache._impl_class):
    # numba's own locators stay as the fallback when CACHE_DIR cannot be written
    _locator_classes = [_KernelLocator, *caching.FunctionCache._impl_class._locator_classes]


class _KernelCache(caching.FunctionCache):
    _impl_class = _KernelCacheImpl


def _numbas_llvm_lock_timer():
    """numba's callback pair on llvmlite's lock (``numba.core.base._initialize_llvm_lock_event``),
    as registered: a list of the pairs, empty when none is (taken out already, or another
    llvmlite keeping its callbacks elsewhere)."""
    registered = getattr(getattr(ffi.lib, "_lock", None), "_cblist", ())
    return [pair for pair in registered
            if getattr(pair[0], "__qualname__", "").startswith("_initialize_llvm_lock_event.")]


@contextlib.contextmanager
def _llvm_lock_timer_off():
    """numba's LLVM-lock callbacks unregistered for the block, under the compiler lock."""
    with global_compiler_lock:
        pairs = _numbas_llvm_lock_timer()
        for pair in pairs:
            ffi.unregister_lock_callback(*pair)
        try:
            yield
        finally:
            for pair in pairs:
                ffi.register_lock_callback(*pair)


class _Kernel(CPUDispatcher):
    """numba's CPU dispatcher, typing every call from compiled code by its arguments' types
    (a literal argument as its type: ``Literal[int](2)`` as ``int64``), compiling without
    numba's LLVM-lock timer."""

    def compile(self, sig):
        with _llvm_lock_timer_off():
            return super().compile(sig)

    def get_call_template(self, args, kws):
        args = tuple(types.unliteral(a) for a in args)
        kws = {name: types.unliteral(t) for name, t in kws.items()}
        return super().get_call_template(args, kws)


def kernel(function=None, *, inline=False):
    """``numba.njit(function)`` compiled per argument type (:class:`_Kernel`) and cached in
    :data:`CACHE_DIR`; ``function`` itself under ``NUMBA_DISABLE_JIT``.

    ``@kernel(inline=True)`` marks a kernel whose body numba copies into each kernel that
    calls it (``njit(inline="always")``), so that it is no library of its own: every
    library is optimised and turned into machine code with its whole call tree, so a wrapper
    around the cycle costs a compile of the whole cycle (``benchmarks/README.md``); and a
    small helper called from a hot loop is no call LLVM may keep. Called from Python, it
    compiles as any kernel."""
    if function is None:
        return lambda f: kernel(f, inline=inline)
    if numba.config.DISABLE_JIT:
        return function
    options = {"nopython": True}
    if inline:
        options["inline"] = "always"
    dispatcher = _Kernel(py_func=function, locals={}, targetoptions=options)
    dispatcher._cache = _KernelCache(function)  # what Dispatcher.enable_caching does
    return dispatcher
