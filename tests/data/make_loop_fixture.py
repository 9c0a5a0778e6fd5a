"""Writes tests/data/loop_input.obj (a closed, irregular 80-face mesh: a subdivided
icosahedron with radii varied per vertex) and tests/data/loop_meshlab.obj, MeshLab's Loop
subdivision of it (pymeshlab meshing_surface_subdivision_loop, weights 'Loop', 2 iterations,
threshold 0 = uniform) and tests/data/loop_meshlab_threshold.obj (threshold 0.5, an absolute
edge length). Coordinates are written with 17 significant digits.
Run: python3 tests/data/make_loop_fixture.py (needs pymeshlab, numpy)."""
import math
import os

import numpy as np
import pymeshlab

here = os.path.dirname(os.path.abspath(__file__))


def write_obj(path, v, f):
    with open(path, "w") as out:
        for p in v:
            out.write("v %.17g %.17g %.17g\n" % tuple(p))
        for t in f:
            out.write("f %d %d %d\n" % tuple(int(i) + 1 for i in t))


ms = pymeshlab.MeshSet()
ms.create_sphere(subdiv=1)  # 42 vertices, 80 faces
m = ms.current_mesh()
v = m.vertex_matrix().copy()
f = m.face_matrix().copy()
for i in range(len(v)):
    v[i] *= 1.0 + 0.2 * math.sin(1.7 * i) + 0.1 * math.cos(0.9 * i * i)
ms = pymeshlab.MeshSet()
ms.add_mesh(pymeshlab.Mesh(vertex_matrix=v, face_matrix=f))
write_obj(os.path.join(here, "loop_input.obj"), v, f)
ms.meshing_surface_subdivision_loop(
    loopweight="Loop", iterations=2, threshold=pymeshlab.PercentageValue(0.0)
)
s = ms.current_mesh()
write_obj(os.path.join(here, "loop_meshlab.obj"), s.vertex_matrix(), s.face_matrix())
print("input", len(v), len(f), "-> meshlab", s.vertex_number(), s.face_number())

# Selective Loop: only edges longer than 0.5 (absolute) split, 2 iterations ->
# loop_meshlab_threshold.obj.
ms = pymeshlab.MeshSet()
ms.add_mesh(pymeshlab.Mesh(vertex_matrix=v, face_matrix=f))
ms.meshing_surface_subdivision_loop(
    loopweight="Loop", iterations=2, threshold=pymeshlab.PureValue(0.5)
)
s = ms.current_mesh()
write_obj(os.path.join(here, "loop_meshlab_threshold.obj"), s.vertex_matrix(), s.face_matrix())
print("threshold 0.5:", s.vertex_number(), s.face_number())
