"""Loads libgrainkit and its declarations.

The declarations come from the bundled grainkit.h itself (the C branch of its
`#ifdef __cplusplus` blocks, preprocessor lines dropped), so the structs Python sees are the
ones the library was built with. GRAINKIT_LIBRARY / GRAINKIT_HEADER override the bundled
files (e.g. to use a fresh `cargo build` without reinstalling)."""
import os
import pathlib

import cffi

HERE = pathlib.Path(__file__).resolve().parent / "native"


def _c_declarations(text):
    """The header as cffi's cdef accepts it: the non-C++ side of every `__cplusplus`
    conditional, without preprocessor lines (its numeric #defines are re-declared below)."""
    out, stack = [], []  # stack of "keep this branch" flags
    for line in text.splitlines():
        s = line.strip()
        if s.startswith("#ifdef __cplusplus"):
            stack.append(False)
        elif s.startswith("#ifndef __cplusplus"):
            stack.append(True)
        elif s.startswith("#if"):
            stack.append(True)
        elif s.startswith("#else") and stack:
            stack[-1] = not stack[-1]
        elif s.startswith("#endif") and stack:
            stack.pop()
        elif s.startswith("#"):
            continue
        elif all(stack):
            out.append(line)
    return "\n".join(out)


def _integer_defines(text):
    consts = {}
    for line in text.splitlines():
        p = line.split()
        if len(p) == 3 and p[0] == "#define" and p[1].startswith("GK_"):
            try:
                consts[p[1]] = int(p[2])
            except ValueError:
                pass
    return consts


def _load():
    header = pathlib.Path(os.environ.get("GRAINKIT_HEADER", HERE / "grainkit.h"))
    lib = os.environ.get("GRAINKIT_LIBRARY")
    if lib is None:
        found = sorted(HERE.glob("libgrainkit.*")) if HERE.is_dir() else []
        if not found:
            raise ImportError(f"grainkit: no shared library in {HERE}; reinstall the package after "
                              "`cargo build --release`, or set GRAINKIT_LIBRARY")
        lib = str(found[0])
    text = header.read_text()
    ffi = cffi.FFI()
    ffi.cdef(_c_declarations(text))
    return ffi, ffi.dlopen(lib), _integer_defines(text)


ffi, lib, CONSTANTS = _load()
