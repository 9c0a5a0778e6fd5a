#!/usr/bin/env bash
# What grainkit's tests need beyond a Rust toolchain, installed when missing and nothing
# else: apt (compilers, CMake, valgrind, CGAL, OpenMesh, Chromium), pip (the reference
# Python tools and the binding's build and type checkers) and rustup (the nightly
# toolchain's rust-src, for the ThreadSanitizer build). tests/run-all.sh runs it first.
set -euo pipefail
missing=()
command -v cmake >/dev/null || missing+=(cmake)
command -v g++ >/dev/null || missing+=(g++)
command -v make >/dev/null || missing+=(make)
command -v valgrind >/dev/null || missing+=(valgrind)
command -v pkg-config >/dev/null || missing+=(pkg-config)
[ -f /usr/include/CGAL/convex_hull_3.h ] || missing+=(libcgal-dev)
[ -d /usr/include/OpenMesh ] || missing+=(libopenmesh-dev)
command -v chromium >/dev/null || missing+=(chromium)
command -v gfortran >/dev/null || missing+=(gfortran)
python3 -c "import ensurepip, venv" 2>/dev/null || missing+=(python3-venv)
if [ ${#missing[@]} -gt 0 ]; then
  echo "installing: ${missing[*]}"
  sudo=""
  [ "$(id -u)" -ne 0 ] && sudo=sudo
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq "${missing[@]}" >/dev/null
fi
if ! python3 -c "import pymeshlab, trimesh, pytest, numpy, scipy, cffi, vtk, maturin, mypy" 2>/dev/null; then
  echo "installing Python packages: pymeshlab trimesh pytest numpy scipy cffi vtk maturin mypy"
  python3 -m pip install -q pymeshlab trimesh pytest numpy scipy cffi vtk maturin mypy
fi
# Pinned: tests/python/compas_lmgc90_scene.py switches 0.1.11's detection method by address.
if [ "$(python3 -c "import importlib.metadata as m; print(m.version('compas_lmgc90'))" 2>/dev/null)" != "0.1.11" ]; then
  echo "installing compas_lmgc90 0.1.11 (LMGC90's Fortran core, for the LMGC90 cross-checks)"
  python3 -m pip install -q compas_lmgc90==0.1.11
fi
rustup toolchain list | grep -q '^nightly' || rustup toolchain install nightly --profile minimal
rustup component list --toolchain nightly | grep -q 'rust-src (installed)' ||
  rustup component add rust-src --toolchain nightly
echo "cmake $(cmake --version | head -1 | awk '{print $3}'), g++ $(g++ -dumpversion), CGAL $(grep -m1 'define CGAL_VERSION ' /usr/include/CGAL/version.h | awk '{print $3}')"
