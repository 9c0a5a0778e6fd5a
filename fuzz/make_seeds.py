"""Seed corpora for the fuzz targets from tests/data (deterministic). Run from the repository
root after `cargo build --release`:  python3 fuzz/make_seeds.py
Writes fuzz/corpus/<target>/seed_*; libFuzzer adds what it finds beside them."""
import pathlib
import shutil
import struct
import subprocess
import tempfile

ROOT = pathlib.Path(__file__).resolve().parents[1]
DATA = ROOT / "tests" / "data"
BIN = ROOT / "target" / "release" / "grainkit"
CORPUS = ROOT / "fuzz" / "corpus"


def put(target, name, data):
    d = CORPUS / target
    d.mkdir(parents=True, exist_ok=True)
    (d / f"seed_{name}").write_bytes(data)


with tempfile.TemporaryDirectory() as tmp:
    tmp = pathlib.Path(tmp)
    small = DATA / "loop_input.obj"
    for ext, ascii in [("off", False), ("ply", True), ("stl", True), ("stl", False), ("ply", False)]:
        out = tmp / f"small_{'a' if ascii else 'b'}.{ext}"
        subprocess.run([BIN, "convert", small, out] + (["--ascii"] if ascii else []), check=True)
    put("read_obj", "loop_input", small.read_bytes())
    put("read_obj", "decimated_18", (DATA / "decimate_meshlab" / "00005_18.obj").read_bytes())
    put("read_obj", "polygons", b"v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nf 1 2 3 4\nf 1 2 5\no b\nf -1 -2 -3\n")
    put("read_off", "small", (tmp / "small_b.off").read_bytes())
    put("read_off", "colours", b"COFF\n4 2 0\n0 0 0 255 0 0 255\n1 0 0 0 0 0 0\n0 1 0 0 0 0 0\n0 0 1 0 0 0 0\n"
                               b"3 0 1 2\n4 0 1 2 3 1 2 3\n")
    put("read_ply_ascii", "meshlab_sphere", (DATA / "meshlab_sphere_ascii.ply").read_bytes())
    put("read_ply_ascii", "small", (tmp / "small_a.ply").read_bytes())
    # read_ply_binary: [vertices, faces, flags] then the body (the target writes the header).
    body = b"".join(struct.pack("<3f", *v) for v in [(0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1)])
    body += b"".join(struct.pack("<B3i", 3, *f) for f in [(0, 2, 1), (0, 1, 3), (0, 3, 2), (1, 2, 3)])
    put("read_ply_binary", "tetra_le", bytes([4, 4, 0]) + body)
    body = b"".join(struct.pack(">3d", *v) for v in [(0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1)])
    body += b"".join(struct.pack(">B3I", 3, *f) for f in [(0, 2, 1), (0, 1, 3), (0, 3, 2), (1, 2, 3)])
    put("read_ply_binary", "tetra_be_double", bytes([4, 4, 1 | 2 | 16]) + body)
    put("read_stl_ascii", "small", (tmp / "small_a.stl").read_bytes())
    put("read_stl_binary", "small", bytes([1]) + (tmp / "small_b.stl").read_bytes()[84:])
    put("read_stl_binary", "box", bytes([1]) + (DATA / "trimesh_box.stl").read_bytes()[84:])
    put("read_xyz", "points", b"0 0 0\n1,2,3\n# comment\n4 5 6 7\n1e-300 -1e300 0.5\n")
    for f in sorted((DATA / "nist-anm").glob("*.dat"))[:4]:
        put("read_anm", f.stem, f.read_bytes())
    subprocess.run([BIN, "synth", "--grains", "4", "--points", "0", "--resolution", "4", "--out", tmp / "pop"],
                   check=True, capture_output=True)
    subprocess.run([BIN, "pod", "fit", tmp / "pop", "--directions", "12", "--out", tmp / "m.gkpod"],
                   check=True, capture_output=True)
    put("read_pod", "four_grains", (tmp / "m.gkpod").read_bytes())
    # FFI families: a few byte strings that give small well-formed inputs.
    for t in ["ffi_mesh", "ffi_cloud", "ffi_pod", "ffi_dem"]:
        put(t, "zeros", bytes(64))
        put(t, "ramp", bytes(range(256)))
        put(t, "sevens", bytes([7, 9] * 200))
print("corpora in", CORPUS)
