"""Loads libgrainkit with the declarations maturin generated for it (cffi, ABI mode).

The wheel holds `grainkit/grainkit/`: `ffi.py` (cbindgen's declarations of the C ABI, parsed
by cffi when the wheel was built) and `libgrainkit.so`. The header's integer #defines
(which cffi's generated module does not carry) are in `_constants.py`, generated from
include/grainkit.h and checked against it by tests/header.rs. GRAINKIT_LIBRARY picks another
build of the library (e.g. a fresh `cargo build --release`) with the same declarations."""
import os

from ._constants import CONSTANTS

try:
    from .grainkit import ffi, lib
except ImportError as e:  # pragma: no cover - only an incomplete install gets here
    raise ImportError("grainkit: the native module is missing; install the package with pip or "
                      "maturin (`pip install ./bindings/python`)") from e

if os.environ.get("GRAINKIT_LIBRARY"):
    lib = ffi.dlopen(os.environ["GRAINKIT_LIBRARY"])

__all__ = ["CONSTANTS", "ffi", "lib"]
