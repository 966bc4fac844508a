"""Where the compiled kernels spend a simulated trial's time, function by function, by Linux
``perf``: numba's machine code lives in anonymous memory, which ``perf`` cannot name, so this
script compiles the kernels on an empty cache (a kernel loaded from the cache has no object
code left to read), writes ``/tmp/perf-<pid>.map`` (the map ``perf report`` reads for such
code) with every function of every numba library of the process, then plays trials.

    pip install pyelftools
    NUMBA_CACHE_DIR=$(mktemp -d) perf record -F 4000 -o perf.data \
        python benchmarks/perf_kernels.py --keeper agent2d --seconds 40
    perf report -i perf.data --no-children --sort dso,sym | grep -E "JIT|libm"

The compile is in the profile too (Python and LLVM): read the ``[JIT]`` and ``libm`` rows
against each other. A library's functions are placed by the address the engine gives one of
its global functions; the functions a kernel calls are often run from another library's
copy (the engine resolves a linked function's name to the first library that defines it).
This reads numba's code libraries (``numba.core.codegen.CPUCodeLibrary``: their object code,
final module and engine), which are not a public API; it ran with numba 0.68.
"""

import argparse
import gc
import io
import os
import sys
import time

from elftools.elf.elffile import ELFFile
from numba.core.codegen import CPUCodeLibrary

from keeperlab import simulator


def _short(name):
    """The last two parts of an Itanium-mangled numba name (module.function)."""
    text = name[3:] if name.startswith("_ZN") else name
    parts, i = [], 0
    while i < len(text) and text[i].isdigit():
        j = i
        while text[j].isdigit():
            j += 1
        length = int(text[i:j])
        parts.append(text[j:j + length])
        i = j + length
    return ".".join(parts[-2:]) if parts else name


def _functions(library):
    """(address, size, name) of every function of a finalised library's object code."""
    try:
        code = library._get_compiled_object()
    except (RuntimeError, ValueError):  # no object kept (numba's own libraries): emit it again
        code = library._codegen._tm.emit_object(library._final_module)
    symbols = list(ELFFile(io.BytesIO(code)).get_section_by_name(".symtab").iter_symbols())
    engine = library._codegen._engine
    bases = {}
    for s in symbols:
        section = s["st_shndx"]
        if (isinstance(section, int) and section not in bases and s["st_info"]["type"] == "STT_FUNC"
                and s["st_info"]["bind"] == "STB_GLOBAL" and engine.is_symbol_defined(s.name)):
            bases[section] = library.get_pointer_to_function(s.name) - s["st_value"]
    return [(bases[s["st_shndx"]] + s["st_value"], s["st_size"], _short(s.name)) for s in symbols
            if s["st_info"]["type"] == "STT_FUNC" and s["st_size"] > 0
            and s["st_shndx"] in bases]


def write_perf_map():
    """Write /tmp/perf-<pid>.map for every finalised numba library; returns the entries."""
    entries = set()
    for library in gc.get_objects():
        if isinstance(library, CPUCodeLibrary) and getattr(library, "_finalized", False):
            entries.update(_functions(library))
    with open(f"/tmp/perf-{os.getpid()}.map", "w") as out:
        for address, size, name in sorted(entries):
            out.write(f"{address:x} {size:x} {name}\n")
    return len(entries)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--keeper", default="agent2d")
    parser.add_argument("--seconds", type=float, default=40.0)
    args = parser.parse_args()
    simulator.simulate(args.keeper, episodes=2, seed=1)  # compiles the trial kernels
    print(f"perf map: {write_perf_map()} functions", file=sys.stderr)
    start = time.perf_counter()
    while time.perf_counter() - start < args.seconds:
        simulator.simulate(args.keeper, episodes=300, seed=5)


if __name__ == "__main__":
    main()
