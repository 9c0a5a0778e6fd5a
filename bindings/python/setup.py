"""Bundles the grainkit shared library and its C header into the package.

Build the library first (`cargo build --release` at the repository root), then
`pip install ./bindings/python`. GRAINKIT_LIBRARY and GRAINKIT_HEADER pick other files."""
import os
import pathlib
import shutil

from setuptools import setup
from setuptools.command.build_py import build_py

HERE = pathlib.Path(__file__).resolve().parent
ROOT = HERE.parents[1]


class BuildWithNative(build_py):
    def run(self):
        super().run()
        lib = pathlib.Path(os.environ.get("GRAINKIT_LIBRARY", ROOT / "target" / "release" / "libgrainkit.so"))
        header = pathlib.Path(os.environ.get("GRAINKIT_HEADER", ROOT / "include" / "grainkit.h"))
        for f in (lib, header):
            if not f.is_file():
                raise SystemExit(f"grainkit: {f} not found; run `cargo build --release` first "
                                 "(or set GRAINKIT_LIBRARY / GRAINKIT_HEADER)")
        dest = pathlib.Path(self.build_lib) / "grainkit" / "native"
        dest.mkdir(parents=True, exist_ok=True)
        shutil.copy2(lib, dest / lib.name)
        shutil.copy2(header, dest / "grainkit.h")


setup(cmdclass={"build_py": BuildWithNative})
